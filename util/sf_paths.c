/* sf_paths.c — the run-time directories (see sf_paths.h). */
#include "sf_paths.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int is_file(const char *dir, const char *rel)
{
    char p[PATH_MAX + 64];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", dir, rel);
    return stat(p, &st) == 0 && S_ISREG(st.st_mode);
}

/* A share directory holds the chip's file list. */
static int is_share(const char *dir) { return is_file(dir, "rtl/sf_comp.files"); }

int sf_paths_in_tree(const char *share) { return is_file(share, "Makefile") && is_file(share, "mk/layers.mk"); }

int sf_paths_exe_dir(char *buf, size_t len, sf_err *err)
{
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0)
        return sf_err_set(err, "/proc/self/exe: cannot find the running program: %s", strerror(errno));
    exe[n] = 0;
    char *sl = strrchr(exe, '/');
    if (sl)
        *sl = 0;
    if (snprintf(buf, len, "%s", exe) >= (int)len)
        return sf_err_set(err, "%s: path too long", exe);
    return 0;
}

static int resolved(char *buf, size_t len, const char *path)
{
    char real[PATH_MAX];
    if (!realpath(path, real) || !is_share(real))
        return 0;
    return snprintf(buf, len, "%s", real) < (int)len;
}

int sf_paths_share(char *buf, size_t len, sf_err *err)
{
    const char *env = getenv("SEMIFRAME_SHARE");
    if (env && *env) {
        if (resolved(buf, len, env))
            return 0;
        return sf_err_set(err, "SEMIFRAME_SHARE=%s: not a semiframe share directory (no rtl/sf_comp.files)", env);
    }
    char exe[PATH_MAX], p[PATH_MAX + 64];
    if (sf_paths_exe_dir(exe, sizeof exe, err))
        return -1;
    static const char *const rel[] = {"../share/semiframe", "../../share/semiframe", "../.."};
    for (size_t i = 0; i < sizeof rel / sizeof rel[0]; i++) {
        snprintf(p, sizeof p, "%s/%s", exe, rel[i]);
        if (resolved(buf, len, p))
            return 0;
    }
    return sf_err_set(err, "%s: no share directory beside the program (looked for ../share/semiframe and the source "
                      "tree; set SEMIFRAME_SHARE)", exe);
}

int sf_paths_cache(char *buf, size_t len, sf_err *err)
{
    char share[PATH_MAX];
    if (sf_paths_share(share, sizeof share, err))
        return -1;
    int n;
    if (sf_paths_in_tree(share)) {
        n = snprintf(buf, len, "%s/build", share);
    } else {
        const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
        if (xdg && *xdg)
            n = snprintf(buf, len, "%s/semiframe", xdg);
        else if (home && *home)
            n = snprintf(buf, len, "%s/.cache/semiframe", home);
        else
            return sf_err_set(err, "neither XDG_CACHE_HOME nor HOME is set: no cache directory for the tree builds");
    }
    if (n >= (int)len)
        return sf_err_set(err, "cache directory: path too long");
    return 0;
}
