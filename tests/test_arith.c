/* test_arith.c — sf_mul (cmodel/sf_arith.h) against exact integer arithmetic, for
 * every operand pair (docs/chip.md, "Arithmetic: sf_mul").
 *
 *   test_arith            W = 8..12, both ROUND values, every (x, y): ~2.2e7 pairs each
 *   test_arith --w 16     W = 16 only (4.3e9 pairs a mode; `make test-arith-long`)
 *
 * The references are written independently of sf_mul's shift-and-add formula:
 *   ROUND=1: round(x*y / M), M = 2^W-1, as floor((2*x*y + M) / (2*M)) by division,
 *            and, as a second criterion that needs no division, sf_mul is checked to
 *            be the nearest integer to x*y/M: 2|mul*M - x*y| <= M. A tie
 *            (2*x*y = odd * M) would make "round" ambiguous; the test counts pairs
 *            that are exactly halfway and requires none (M is odd, so there are none).
 *   ROUND=0: floor(x*y / 2^W) by division.
 * Plus mul(x, M) = x and mul(x, 0) = 0 for every x under ROUND=1, and symmetry.
 * Each comparison also runs once against a deliberately wrong multiply (the popular
 * (x*y + 2^(W-1)) >> W, which is off for some pairs, and the truncating one against
 * the rounding reference) and must report mismatches.
 */
#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_check.h"
#include "sf_arith.h"

typedef uint32_t (*mul_fn)(uint32_t x, uint32_t y, int w, int round);

static uint32_t mul_sf(uint32_t x, uint32_t y, int w, int round) { return sf_mul(x, y, w, round); }

/* Wrong on purpose: rounds x*y / 2^W instead of x*y / (2^W-1). */
static uint32_t mul_wrong_shift(uint32_t x, uint32_t y, int w, int round)
{
    (void)round;
    return (uint32_t)(((uint64_t)x * y + (1ull << (w - 1))) >> w);
}

/* Wrong on purpose: the truncating multiply whatever ROUND says. */
static uint32_t mul_wrong_trunc(uint32_t x, uint32_t y, int w, int round)
{
    (void)round;
    return sf_mul(x, y, w, 0);
}

typedef struct result {
    uint64_t pairs, mism, not_nearest, ties, asym;
    uint32_t ex, ey, got, want; /* first mismatch */
} result;

/* Every pair (x, y) at width w: candidate vs the exact reference of `round`. */
static result sweep(int w, int round, mul_fn mul, int progress)
{
    result r;
    memset(&r, 0, sizeof r);
    const uint64_t m = sf_max(w);
    for (uint64_t x = 0; x <= m; x++) {
        if (progress && (x & 1023) == 0)
            fprintf(stderr, "\rtest_arith: W=%d ROUND=%d x=%llu/%llu", w, round, (unsigned long long)x,
                    (unsigned long long)m);
        for (uint64_t y = 0; y <= m; y++) {
            uint64_t p = x * y, want;
            uint32_t got = mul((uint32_t)x, (uint32_t)y, w, round);
            if (round) {
                want = (2 * p + m) / (2 * m);
                /* Independently of the division: the candidate is the nearest integer
                 * to p/M, i.e. 2|got*M - p| <= M; and p/M is never exactly halfway. */
                uint64_t gm = (uint64_t)got * m, d = gm > p ? gm - p : p - gm;
                if (2 * d > m)
                    r.not_nearest++;
                if (2 * (p % m) == m)
                    r.ties++;
            } else {
                want = p / (1ull << w);
            }
            if (got != want) {
                if (!r.mism) {
                    r.ex = (uint32_t)x;
                    r.ey = (uint32_t)y;
                    r.got = got;
                    r.want = (uint32_t)want;
                }
                r.mism++;
            }
            if (y < x && got != mul((uint32_t)y, (uint32_t)x, w, round))
                r.asym++;
            r.pairs++;
        }
    }
    if (progress)
        fprintf(stderr, "\n");
    return r;
}

static void check_width(int w, int progress)
{
    char nm[64];
    for (int round = 1; round >= 0; round--) {
        result r = sweep(w, round, mul_sf, progress);
        snprintf(nm, sizeof nm, "arith sf_mul W=%d ROUND=%d", w, round);
        check(r.mism == 0 && r.asym == 0, nm,
              "%llu pairs vs %s: %llu mismatches, %llu asymmetric%s", (unsigned long long)r.pairs,
              round ? "floor((2xy+M)/(2M))" : "floor(xy/2^W)", (unsigned long long)r.mism,
              (unsigned long long)r.asym, r.mism ? " (first shown below)" : "");
        if (r.mism)
            printf("    x=%u y=%u: sf_mul %u, exact %u\n", r.ex, r.ey, r.got, r.want);
        if (round) {
            snprintf(nm, sizeof nm, "arith nearest W=%d", w);
            check(r.not_nearest == 0 && r.ties == 0, nm,
                  "sf_mul is the nearest integer to xy/M for every pair (%llu not); %llu exactly-halfway "
                  "pairs (M odd: none)",
                  (unsigned long long)r.not_nearest, (unsigned long long)r.ties);
        }
    }

    /* Identity and absorption, every x. */
    uint32_t m = sf_max(w);
    uint64_t bad_id = 0, bad_zero = 0, bad_id_trunc = 0;
    for (uint32_t x = 0; x <= m; x++) {
        bad_id += sf_mul(x, m, w, 1) != x || sf_mul(m, x, w, 1) != x;
        bad_zero += sf_mul(x, 0, w, 1) != 0 || sf_mul(0, x, w, 1) != 0 || sf_mul(x, 0, w, 0) != 0;
        bad_id_trunc += sf_mul(x, m, w, 0) != x;
    }
    snprintf(nm, sizeof nm, "arith identity W=%d", w);
    check(bad_id == 0 && bad_zero == 0, nm, "mul(x,1.0)=x and mul(x,0)=0 for all %u x: %llu, %llu failures",
          m + 1, (unsigned long long)bad_id, (unsigned long long)bad_zero);
    snprintf(nm, sizeof nm, "arith identity canary W=%d", w);
    check(bad_id_trunc == m, nm, "ROUND=0 breaks mul(x,1.0)=x for every x > 0: %llu of %u (must be %u)",
          (unsigned long long)bad_id_trunc, m + 1, m);
}

/* The comparison can fail: wrong multiplies must be caught at this width. */
static void check_canaries(int w)
{
    char nm[64];
    result r = sweep(w, 1, mul_wrong_shift, 0);
    snprintf(nm, sizeof nm, "arith canary shift W=%d", w);
    check(r.mism > 0, nm, "(x*y + 2^(W-1)) >> W against the exact reference: %llu mismatches (must be > 0)",
          (unsigned long long)r.mism);
    r = sweep(w, 1, mul_wrong_trunc, 0);
    snprintf(nm, sizeof nm, "arith canary trunc W=%d", w);
    check(r.mism > 0 && r.not_nearest > 0, nm,
          "truncating multiply against the rounding reference: %llu mismatches, %llu not nearest (must be > 0)",
          (unsigned long long)r.mism, (unsigned long long)r.not_nearest);
}

static void usage(FILE *f)
{
    fprintf(f, "usage: test_arith [--w W] [--progress]\n"
               "Compares sf_mul with exact integer division for every operand pair;\n"
               "default W = 8..12, --w W checks only that width (W = 16: 4.3e9 pairs a mode).\n");
}

int main(int argc, char **argv)
{
    int only = 0, progress = isatty(2);
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(argv[i], "--progress")) {
            progress = 1;
        } else if (!strcmp(argv[i], "--w") && i + 1 < argc) {
            char *end;
            errno = 0;
            long v = strtol(argv[++i], &end, 10);
            if (errno || *end || v < SF_W_MIN || v > 16) {
                fprintf(stderr, "--w: expected %d..16, got '%s'\n", SF_W_MIN, argv[i]);
                return 2;
            }
            only = (int)v;
        } else {
            fprintf(stderr, "%s: unknown option (try --help)\n", argv[i]);
            return 2;
        }
    }
    if (only) {
        check_width(only, progress);
    } else {
        for (int w = 8; w <= 12; w++)
            check_width(w, progress);
        check_canaries(8);
        check_canaries(12);
    }
    return check_exit();
}
