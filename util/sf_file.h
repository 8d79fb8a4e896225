/* sf_file.h — files: reading a whole input file into memory with the checks every
 * reader needs (a directory opens on Linux; a size must be known before reading),
 * and making directories. */
#ifndef SF_FILE_H
#define SF_FILE_H

#include <stddef.h>

#include "sf_err.h"

/* Read the regular file at path into a malloc'ed buffer *buf of *len bytes plus a
 * terminating NUL (so text parsers may treat it as a string; an embedded NUL is the
 * parser's to reject). On failure -1 with "<path>: <problem>" in err and *buf NULL. */
int sf_file_read(const char *path, unsigned char **buf, size_t *len, sf_err *err);

/* mkdir -p: every missing directory of path, mode 0777 less the umask; fails
 * naming the directory it could not create. */
int sf_mkdir_p(const char *path, sf_err *err);

#endif
