/* fuzz_stil.c — libFuzzer target for the STIL reader (vectors/sf_stil.c).
 *
 * The input is a STIL file. Beyond "no crash, no leak, no UB", it checks the reader's
 * contract: failure leaves one line naming the file; success gives a set whose figures
 * are in range (it has passed the set reader too) and whose timing is ordered.
 * A violated contract aborts, which libFuzzer reports as a crash with the input saved.
 */
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "fuzz_common.h"
#include "sf_stil.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    sf_vec_info v;
    sf_err err;
    err.msg[0] = '\0';
    if (sf_stil_parse("fuzz.stil", (const char *)data, size, NULL, &v, &err) != 0) {
        fuzz_check_message(&err, "fuzz.stil");
        return 0;
    }
    fuzz_require(v.w >= 8 && v.w <= 24 && v.cycles >= 1 && v.beats_out <= v.cycles, "figures out of range");
    const sf_vec_timing *t = &v.timing;
    fuzz_require(t->drive_ps < t->strobe_ps && t->strobe_ps < t->clk_rise_ps && t->clk_rise_ps < t->period_ps,
                 "timing out of order");
    return 0;
}
