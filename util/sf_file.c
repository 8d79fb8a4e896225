/* sf_file.c — reading a whole input file (see sf_file.h). */
#include "sf_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

int sf_file_open_fd(const char *path, const char *what, long long *size, sf_err *err)
{
    /* O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer. A
     * directory opens on Linux: the type is checked on the descriptor, so that what is
     * checked is what is read. */
    int fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0)
        return sf_err_set(err, "%s: cannot open %s: %s", path, what, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        return sf_err_set(err, "%s: %s is not a regular file", path, what);
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) < 0) {
        close(fd);
        return sf_err_set(err, "%s: cannot read %s: %s", path, what, strerror(errno));
    }
    *size = (long long)st.st_size;
    return fd;
}

FILE *sf_file_open(const char *path, const char *what, sf_err *err)
{
    long long size;
    int fd = sf_file_open_fd(path, what, &size, err);
    if (fd < 0)
        return NULL;
    FILE *fp = fdopen(fd, "rb");
    if (!fp) {
        sf_err_set(err, "%s: cannot read %s: %s", path, what, strerror(errno));
        close(fd);
    }
    return fp;
}

int sf_file_read(const char *path, unsigned char **buf, size_t *len, sf_err *err)
{
    *buf = NULL;
    *len = 0;
    FILE *fp = sf_file_open(path, "input", err);
    if (!fp)
        return -1;
    long sz = fseek(fp, 0, SEEK_END) == 0 ? ftell(fp) : -1;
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
