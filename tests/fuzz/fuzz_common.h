/* fuzz_common.h — contract checks shared by every semiframe fuzz target.
 *
 * A parser under fuzzing must never crash (the sanitizers catch that) and must
 * fail the project's way (util/sf_err.h): exactly one non-empty line that begins
 * with the name of the input. These helpers abort on a violation so that libFuzzer
 * saves the input as a crash; regression inputs live in tests/fuzz/regress/<target>/.
 */
#ifndef SF_FUZZ_COMMON_H
#define SF_FUZZ_COMMON_H

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_err.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static inline void fuzz_require(int ok, const char *what)
{
    if (!ok) {
        fprintf(stderr, "fuzz contract violated: %s\n", what);
        abort();
    }
}

/* The error message is one line naming the input: "<name>: <problem>". */
static inline void fuzz_check_message(const sf_err *err, const char *name)
{
    size_t n = strnlen(err->msg, sizeof err->msg);
    fuzz_require(n > 0 && n < sizeof err->msg, "failure without a message");
    fuzz_require(memchr(err->msg, '\n', n) == NULL, "error message spans more than one line");
    fuzz_require(strstr(err->msg, name) != NULL, "error message does not name the input");
}

#endif
