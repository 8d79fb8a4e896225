/* check.h — the one way a semiframe test reports a check.
 *
 * Every check prints exactly one line, "PASS <name>: ..." or "FAIL <name>: ...";
 * tests/run_all.sh counts them. A test program returns check_exit(), which is
 * non-zero when any check failed.
 *
 * Tests must be able to fail: where a check compares against a model, the test
 * also runs the comparison once against a deliberately wrong variant and checks
 * that it *does* report a difference (CHECK with the expectation inverted).
 */
#ifndef SF_CHECK_H
#define SF_CHECK_H

#include <stdarg.h>
#include <stdio.h>

static int check_failures;

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4), unused))
#endif
static int check(int ok, const char *name, const char *fmt, ...)
{
    va_list ap;
    printf("%s %s: ", ok ? "PASS" : "FAIL", name);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
    putchar('\n');
    fflush(stdout);
    if (!ok)
        check_failures++;
    return ok;
}

#if defined(__GNUC__)
__attribute__((unused))
#endif
static int check_exit(void) { return check_failures ? 1 : 0; }

#endif
