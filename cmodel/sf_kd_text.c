/* sf_kd_text.c — the text forms of a block grid and a keep-mask (see sf_kd.h), so that
 * every tool (treegen, the tree harness, the stream tool, scripts) spells a topology
 * the same way and names its build folder the same way. */
#include "sf_kd.h"

#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_file.h"

int sf_kd_parse_grid(const char *s, int grid[3], sf_err *err)
{
    if (!s || !*s)
        return sf_err_set(err, "grid '': expected GXxGYxGZ such as 2x3x5");
    int n = 0;
    const char *p = s;
    while (n < 3) {
        char *end;
        errno = 0;
        if (!isdigit((unsigned char)*p))
            return sf_err_set(err, "grid '%s': expected GXxGYxGZ such as 2x3x5", s);
        long v = strtol(p, &end, 10);
        if (errno || v < 1 || v > SF_KD_MAX_BLOCKS)
            return sf_err_set(err, "grid '%s': every count must be 1..%d", s, SF_KD_MAX_BLOCKS);
        grid[n++] = (int)v;
        p = end;
        if (*p == '\0')
            break;
        if (*p != 'x' || n == 3)
            return sf_err_set(err, "grid '%s': expected GXxGYxGZ such as 2x3x5", s);
        p++;
    }
    if (n == 2)
        return sf_err_set(err, "grid '%s': expected GXxGYxGZ such as 2x3x5 (or one count N for Nx1x1)", s);
    for (; n < 3; n++)
        grid[n] = 1;
    if ((long long)grid[0] * grid[1] * grid[2] > SF_KD_MAX_BLOCKS)
        return sf_err_set(err, "grid '%s': more than %d blocks", s, SF_KD_MAX_BLOCKS);
    return 0;
}

/* Read a mask file into a fresh string (the caller frees it). */
static char *slurp(const char *path, sf_err *err)
{
    FILE *fp = sf_file_open(path, "keep-mask", err);
    if (!fp)
        return NULL;
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap + 1);
    while (buf) {
        size_t got = fread(buf + len, 1, cap - len, fp);
        len += got;
        if (len < cap)
            break;
        if (cap > 16 * SF_KD_MAX_BLOCKS) {
            free(buf);
            fclose(fp);
            sf_err_set(err, "%s: keep-mask file is too long", path);
            return NULL;
        }
        cap *= 2;
        char *nb = realloc(buf, cap + 1);
        if (!nb)
            free(buf);
        buf = nb;
    }
    fclose(fp);
    if (!buf) {
        sf_err_set(err, "%s: out of memory", path);
        return NULL;
    }
    buf[len] = '\0';
    return buf;
}

int sf_kd_parse_keep(const char *s, int nblocks, unsigned char *keep, int *have_mask, sf_err *err)
{
    *have_mask = 0;
    if (!s || strcmp(s, "all") == 0) {
        memset(keep, 1, (size_t)nblocks);
        return 0;
    }
    char *owned = NULL;
    const char *name = "keep-mask";
    if (s[0] == '@') {
        name = s + 1;
        owned = slurp(s + 1, err);
        if (!owned)
            return -1;
        s = owned;
    }
    int n = 0, kept = 0, rc = 0;
    for (const char *p = s; *p; p++) {
        if (isspace((unsigned char)*p))
            continue;
        if (*p != '0' && *p != '1') {
            rc = sf_err_set(err, "%s: character '%c' is neither 0 nor 1", name, *p);
            break;
        }
        if (n == nblocks) {
            rc = sf_err_set(err, "%s: more than the grid's %d blocks", name, nblocks);
            break;
        }
        kept += *p == '1';
        keep[n++] = (unsigned char)(*p == '1');
    }
    if (!rc && n != nblocks)
        rc = sf_err_set(err, "%s: %d entries, but the grid has %d blocks", name, n, nblocks);
    if (!rc && kept == 0)
        rc = sf_err_set(err, "%s: keeps no block", name);
    free(owned);
    if (!rc)
        *have_mask = 1;
    return rc;
}

void sf_kd_key(const int grid[3], const unsigned char *keep, char *buf, size_t len)
{
    int nb = grid[0] * grid[1] * grid[2], all = 1;
    for (int i = 0; keep && i < nb; i++)
        all &= keep[i] != 0;
    if (!keep || all) {
        snprintf(buf, len, "g%dx%dx%d", grid[0], grid[1], grid[2]);
        return;
    }
    uint64_t h = 0xcbf29ce484222325ull; /* FNV-1a over the mask */
    for (int i = 0; i < nb; i++) {
        h ^= (uint64_t)(keep[i] != 0);
        h *= 0x100000001b3ull;
    }
    snprintf(buf, len, "g%dx%dx%d-k%016llx", grid[0], grid[1], grid[2], (unsigned long long)h);
}
