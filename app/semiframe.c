/* semiframe.c — `semiframe CMD [ARGS...]`: run the program semiframe-CMD (git-style
 * dispatch). The programs sit beside this one in a source tree's build/bin, or in
 * PREFIX/libexec/semiframe when installed (docs/install.md). */
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_opt.h"
#include "sf_paths.h"
#include "sf_version.h"

/* The directory holding the semiframe-* programs, into dir. */
static int programs_dir(char *dir, size_t len, sf_err *err)
{
    char exe[4096], p[4300];
    if (sf_paths_exe_dir(exe, sizeof exe, err))
        return -1;
    snprintf(p, sizeof p, "%s/../libexec/semiframe", exe);
    if (access(p, X_OK) == 0) {
        snprintf(dir, len, "%s", p);
        return 0;
    }
    snprintf(dir, len, "%s", exe);
    return 0;
}

static const sf_opt no_opts[] = {{0}};
static const sf_cmd cmd = {"", "CMD [ARGS...]   (semiframe CMD --help for each)",
                           "semiframe: the compositing chip of Malzbender's hierarchically composited ray-cast\n"
                           "volume rendering (HP Labs 1990), its bit-exact C model and its ray caster.\n",
                           no_opts, 0, 0, NULL, "semiframe"};

static void list(const char *dir)
{
    sf_opt_usage(&cmd, stdout);
    printf("\ncommands:\n");
    DIR *d = opendir(dir);
    if (!d)
        return;
    struct dirent *e;
    char *names[256];
    int n = 0;
    while ((e = readdir(d)) && n < 256) {
        size_t l = strlen(e->d_name);
        if (strncmp(e->d_name, "semiframe-", 10) || (l > 4 && !strcmp(e->d_name + l - 4, "-san")))
            continue;
        names[n++] = strdup(e->d_name + 10);
    }
    closedir(d);
    for (int i = 1; i < n; i++) /* insertion sort: a handful of names */
        for (int j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
            char *t = names[j];
            names[j] = names[j - 1];
            names[j - 1] = t;
        }
    for (int i = 0; i < n; i++) {
        printf("  %s\n", names[i]);
        free(names[i]);
    }
}

int main(int argc, char **argv)
{
    char dir[4400];
    sf_err err = {{0}};
    if (programs_dir(dir, sizeof dir, &err))
        return sf_opt_fail(&cmd, &err);
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        list(dir);
        return argc < 2 ? SF_EXIT_USAGE : SF_EXIT_OK;
    }
    if (!strcmp(argv[1], "--version")) {
        printf("%s %s\n", sf_opt_program, sf_version());
        return SF_EXIT_OK;
    }
    if (argv[1][0] == '-')
        return sf_opt_usage_error(&cmd, "unknown option '%s' (semiframe --help)", argv[1]);
    char prog[4700];
    snprintf(prog, sizeof prog, "%s/semiframe-%s", dir, argv[1]);
    if (strchr(argv[1], '/') || access(prog, X_OK))
        return sf_opt_usage_error(&cmd, "unknown command '%s' (semiframe --help lists them)", argv[1]);
    argv[1] = prog;
    execv(prog, argv + 1);
    sf_err_set(&err, "%s: cannot run: %s", prog, strerror(errno));
    return sf_opt_fail(&cmd, &err);
}
