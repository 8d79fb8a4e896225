/* sf_file.h — files: reading a whole input file into memory with the checks every
 * reader needs (a directory opens on Linux; a size must be known before reading),
 * and making directories. */
#ifndef SF_FILE_H
#define SF_FILE_H

#include <stddef.h>
#include <stdio.h>

#include "sf_err.h"

/* Open the regular file at path for reading ("<what>" names it in messages: "scene",
 * "keep-mask", ...). The open does not block: a FIFO, a device, a socket or a
 * directory is refused ("<path>: <what> is not a regular file") without waiting for a
 * writer. NULL with the message in err on failure. */
FILE *sf_file_open(const char *path, const char *what, sf_err *err);

/* The same as a descriptor (O_RDONLY, blocking again once it is known to be regular);
 * *size = the file's size. -1 on failure. */
int sf_file_open_fd(const char *path, const char *what, long long *size, sf_err *err);

/* Read the regular file at path into a malloc'ed buffer *buf of *len bytes plus a
 * terminating NUL (so text parsers may treat it as a string; an embedded NUL is the
 * parser's to reject). On failure -1 with "<path>: <problem>" in err and *buf NULL. */
int sf_file_read(const char *path, unsigned char **buf, size_t *len, sf_err *err);

/* mkdir -p: every missing directory of path, mode 0777 less the umask; fails
 * naming the directory it could not create. */
int sf_mkdir_p(const char *path, sf_err *err);

#endif
