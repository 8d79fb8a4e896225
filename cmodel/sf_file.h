/* sf_file.h — reading a whole input file into memory, with the checks every reader
 * needs (a directory opens on Linux; a size must be known before reading). */
#ifndef SF_FILE_H
#define SF_FILE_H

#include <stddef.h>

#include "sf_err.h"

/* Read the regular file at path into a malloc'ed buffer *buf of *len bytes plus a
 * terminating NUL (so text parsers may treat it as a string; an embedded NUL is the
 * parser's to reject). On failure -1 with "<path>: <problem>" in err and *buf NULL. */
int sf_file_read(const char *path, unsigned char **buf, size_t *len, sf_err *err);

#endif
