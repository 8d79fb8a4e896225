/* sf_run.h — running a child program and capturing its output. */
#ifndef SF_RUN_H
#define SF_RUN_H

#include <stddef.h>

/* Run argv (argv[0] found on PATH or by path) with the environment variables env
 * ("NAME=VALUE", NULL-terminated) added, stdout captured into out (NUL-terminated,
 * truncated to len), stderr passed through. Returns the exit status, or -1 when it
 * could not be started or was killed. */
int sf_run_cmd(char *const argv[], char *const env[], char *out, size_t len);

#endif
