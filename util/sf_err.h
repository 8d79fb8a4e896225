/* sf_err.h — how every semiframe library call reports a failure.
 *
 * A call that can fail takes an `sf_err *` last and returns 0 on success or -1 on
 * failure, having written one line into err->msg of the form
 * "<input>: <problem>" (the file, option or parameter, then what is wrong).
 * Programs print that line to stderr and exit non-zero. err may be NULL.
 */
#ifndef SF_ERR_H
#define SF_ERR_H

#include <stddef.h>

typedef struct sf_err {
    char msg[512];
} sf_err;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
int sf_err_set(sf_err *err, const char *fmt, ...); /* always returns -1 */

/* An integer option value: s (strtol base 0: decimal, 0x hex, leading 0 octal) for the
 * option opt, whole and in [lo, hi], into *out; else -1 with
 * "<opt>: expected an integer in [lo, hi], got '<s>'" in err and *out untouched. */
int sf_parse_long(const char *opt, const char *s, long lo, long hi, long *out, sf_err *err);

#endif
