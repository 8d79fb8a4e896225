/* sf_file.c — reading a whole input file (see sf_file.h). */
#include "sf_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int sf_file_read(const char *path, unsigned char **buf, size_t *len, sf_err *err)
{
    *buf = NULL;
    *len = 0;
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return sf_err_set(err, "%s: cannot open: %s", path, strerror(errno));
    /* A directory opens and seeks on Linux, and ftell then says LONG_MAX: check the
     * file type first (found by tests/reliab/bad_inputs.sh). */
    struct stat st;
    if (fstat(fileno(fp), &st) != 0 || !S_ISREG(st.st_mode) || fseek(fp, 0, SEEK_END) != 0) {
        fclose(fp);
        return sf_err_set(err, "%s: not a regular file", path);
    }
    long sz = ftell(fp);
    if (sz < 0 || fseek(fp, 0, SEEK_SET) != 0) {
        fclose(fp);
        return sf_err_set(err, "%s: cannot determine its size", path);
    }
    unsigned char *b = malloc((size_t)sz + 1);
    if (!b) {
        fclose(fp);
        return sf_err_set(err, "%s: out of memory for %ld bytes", path, sz);
    }
    size_t got = fread(b, 1, (size_t)sz, fp);
    fclose(fp);
    if (got != (size_t)sz) {
        free(b);
        return sf_err_set(err, "%s: read failed", path);
    }
    b[got] = '\0';
    *buf = b;
    *len = got;
    return 0;
}

int sf_mkdir_p(const char *path, sf_err *err)
{
    char buf[8192];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
        return sf_err_set(err, "%.100s...: path too long", path);
    for (char *p = buf + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = 0;
        if (mkdir(buf, 0777) && errno != EEXIST)
            return sf_err_set(err, "%s: cannot create directory: %s", buf, strerror(errno));
        *p = '/';
    }
    if (mkdir(buf, 0777) && errno != EEXIST)
        return sf_err_set(err, "%s: cannot create directory: %s", buf, strerror(errno));
    return 0;
}
