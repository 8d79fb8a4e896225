/* sf_err.c — filling an sf_err (see sf_err.h). */
#include "sf_err.h"

#include <stdarg.h>
#include <stdio.h>

int sf_err_set(sf_err *err, const char *fmt, ...)
{
    if (err) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err->msg, sizeof err->msg, fmt, ap);
        va_end(ap);
    }
    return -1;
}
