/* test_extremes_arith.c — numerical extremes of the chip arithmetic alone (sf_arith.h).
 *
 * What it establishes (docs/error-model.md states the same, with the proofs):
 *  1. sf_mul with ROUND=1 is correctly rounded (exhaustively for W = 8, 10, 12; 10^6
 *     random pairs for W = 16, 20, 24), and x*1.0 = x, x*0 = 0 exactly for every x.
 *     With ROUND=0 (truncation) the same checks must fail, and the test shows they do.
 *  2. The invariant lemma mul(Kc,Ft) + mul(Kt,Ft) <= Ft whenever Kc + Kt <= M, which
 *     together with monotonicity of mul gives C <= 1-T after every chip and no
 *     saturation on valid input. Exhaustive for W <= 12 (so for those widths it is a
 *     proof by exhaustion, for both ROUND values), and tight: Kc one LSB over the bound
 *     breaks it.
 *  3. The C <= 1-T invariant and "saturation never fires" on 10^7 random valid chip
 *     inputs per ROUND value, half of them node outputs fed back as inputs (deep
 *     chains), over W in {8, 10, 12, 16, 24}; the checker is shown to catch invalid input
 *     and a wrong operator.
 *  4. Quantization sf_unorm: 0 and 1 exact, round trip q -> q/M -> q exact, error at
 *     most 1/2 LSB, monotone, clamps out-of-range; a truncating quantizer fails it.
 * Budget: about 2 s under ASan+UBSan on one core.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "extremes.h"
#include "sf_arith.h"

/* The mathematical definition of the rounded product, round(x*y/M), written with
 * integer division. It is never exactly halfway: 2*x*y = (2n+1)*M would need an even
 * number to equal a product of two odd ones (M = 2^W-1 is odd). */
static uint32_t ref_round_mul(uint32_t x, uint32_t y, int w)
{
    uint64_t m = sf_max(w);
    return (uint32_t)((2u * (uint64_t)x * y + m) / (2u * m));
}

/* ---- 1. the multiply ------------------------------------------------------------ */

/* Mismatches of sf_mul(.,.,w,round) against round(x*y/M): exhaustive for small W. */
static uint64_t mul_mismatches(int w, int round, int exhaustive, xr_rng *r, uint64_t n)
{
    uint32_t m = sf_max(w);
    uint64_t bad = 0;
    if (exhaustive) {
        for (uint32_t x = 0; x <= m; x++)
            for (uint32_t y = 0; y <= m; y++)
                bad += sf_mul(x, y, w, round) != ref_round_mul(x, y, w);
    } else {
        for (uint64_t i = 0; i < n; i++) {
            uint32_t x = xr_lane(r, m), y = xr_lane(r, m);
            bad += sf_mul(x, y, w, round) != ref_round_mul(x, y, w);
        }
    }
    return bad;
}

/* Violations of x*1.0 = x and x*0 = 0 (both operand orders), every x. */
static uint64_t identity_violations(int w, int round)
{
    uint32_t m = sf_max(w);
    uint64_t bad = 0;
    for (uint32_t x = 0; x <= m; x++) {
        bad += sf_mul(x, m, w, round) != x;
        bad += sf_mul(m, x, w, round) != x;
        bad += sf_mul(x, 0, w, round) != 0;
        bad += sf_mul(0, x, w, round) != 0;
    }
    return bad;
}

static void test_mul(void)
{
    xr_rng r = {1};
    static const int small[] = {8, 10, 12}, big[] = {16, 20, 24};
    for (int i = 0; i < 3; i++) {
        uint64_t b1 = mul_mismatches(small[i], 1, 1, &r, 0);
        check(b1 == 0, "mul_round1_exhaustive", "W=%d: %llu of %llu pairs differ from round(x*y/M)",
              small[i], (unsigned long long)b1,
              ((unsigned long long)sf_max(small[i]) + 1) * ((unsigned long long)sf_max(small[i]) + 1));
        uint64_t b0 = mul_mismatches(small[i], 0, 1, &r, 0);
        check(b0 > 0, "mul_round0_detected", "W=%d: truncation differs from round(x*y/M) on %llu pairs "
              "(the check can fail)", small[i], (unsigned long long)b0);
    }
    for (int i = 0; i < 3; i++) {
        uint64_t b1 = mul_mismatches(big[i], 1, 0, &r, 1000000);
        check(b1 == 0, "mul_round1_random", "W=%d: %llu of 10^6 random pairs differ from round(x*y/M)",
              big[i], (unsigned long long)b1);
    }
    static const int ws[] = {8, 10, 12, 16, 24};
    for (int i = 0; i < 5; i++) {
        uint64_t v1 = identity_violations(ws[i], 1), v0 = identity_violations(ws[i], 0);
        check(v1 == 0, "mul_identity_absorb", "W=%d ROUND=1: x*1=x, x*0=0 violated %llu times over all x",
              ws[i], (unsigned long long)v1);
        /* Truncation: x*1.0 = (x*M)>>W = x-1 for every x > 0, so 2*M violations. */
        check(v0 == 2ull * sf_max(ws[i]), "mul_identity_round0_fails",
              "W=%d ROUND=0: %llu violations, expected 2*M=%llu (x*1.0 = x-1 for x>0)", ws[i],
              (unsigned long long)v0, 2ull * sf_max(ws[i]));
    }
}

/* ---- 2. the invariant lemma, exhaustively ---------------------------------------- */

/* Count (Ft, Kt) with mul(M-Kt+over, Ft) + mul(Kt, Ft) > Ft, and non-monotone steps of
 * mul in its first operand. over = 0 is the lemma at its tightest point. */
static void lemma_counts(int w, int round, uint32_t over, uint64_t *viol, uint64_t *nonmono)
{
    uint32_t m = sf_max(w);
    *viol = 0;
    *nonmono = 0;
    for (uint32_t ft = 0; ft <= m; ft++) {
        uint32_t prev = 0;
        for (uint32_t kt = 0; kt <= m; kt++) {
            uint32_t kc = m - kt + over;
            if (kc > m)
                continue;
            *viol += sf_mul(kc, ft, w, round) + sf_mul(kt, ft, w, round) > ft;
            uint32_t p = sf_mul(kt, ft, w, round);
            *nonmono += p < prev;
            prev = p;
        }
    }
}

static void test_lemma(void)
{
    static const int ws[] = {8, 10, 12};
    for (int i = 0; i < 3; i++) {
        for (int round = 1; round >= 0; round--) {
            uint64_t v, nm;
            lemma_counts(ws[i], round, 0, &v, &nm);
            check(v == 0 && nm == 0, "invariant_lemma_exhaustive",
                  "W=%d ROUND=%d: mul(M-Kt,Ft)+mul(Kt,Ft) > Ft in %llu of all (Ft,Kt); mul non-monotone "
                  "%llu times => C<=1-T kept and no saturation for every valid input", ws[i], round,
                  (unsigned long long)v, (unsigned long long)nm);
        }
        uint64_t v, nm;
        lemma_counts(ws[i], 1, 1, &v, &nm);
        check(v > 0, "invariant_lemma_tight", "W=%d: with Kc one LSB over M-Kt the lemma fails %llu times "
              "(the check can fail; the bound has no slack)", ws[i], (unsigned long long)v);
    }
}

/* ---- 3. the invariant on 10^7 random inputs --------------------------------------- */

typedef enum { OP_CHIP, OP_WRONG_FACTOR } op_kind;

/* A deliberately wrong operator for the fail-demo: the back colour is attenuated by
 * its own T instead of the front's. Built from the project's sf_mul/sf_add_sat. */
static void wrong_over(const uint32_t f[SF_LANES], const uint32_t k[SF_LANES], uint32_t out[SF_LANES],
                       sf_chip_cfg cfg, int *sat)
{
    for (int c = 0; c < 3; c++)
        out[c] = sf_add_sat(f[c], sf_mul(k[c], k[SF_LANE_T], cfg.w, cfg.round), cfg.w, sat);
    out[SF_LANE_T] = sf_mul(f[SF_LANE_T], k[SF_LANE_T], cfg.w, cfg.round);
}

typedef struct inv_result {
    uint64_t n, violations, saturations;
} inv_result;

/* n chip evaluations; each step's input a is the previous step's output with
 * probability 1/2 (so inputs are node outputs of chains up to 1024 deep), b is fresh.
 * invalid != 0 feeds inputs one LSB over the bound instead (fail-demo). */
static inv_result run_invariant(uint64_t n, int round, op_kind op, int invalid, uint64_t seed)
{
    static const int ws[] = {8, 10, 12, 16, 24};
    xr_rng r = {seed};
    inv_result res = {0, 0, 0};
    for (int wi = 0; wi < 5; wi++) {
        sf_chip_cfg cfg = {ws[wi], round};
        uint32_t m = sf_max(cfg.w), acc[SF_LANES];
        xr_pixel(&r, cfg.w, acc);
        for (uint64_t i = 0; i < n / 5; i++) {
            uint32_t a[SF_LANES], b[SF_LANES], out[SF_LANES];
            if ((i & 1023) == 0 || (xr_next(&r) & 1))
                xr_pixel(&r, cfg.w, a);
            else
                memcpy(a, acc, sizeof a);
            xr_pixel(&r, cfg.w, b);
            if (invalid) { /* push one colour lane of b one LSB past C = M - T */
                b[SF_LANE_T] = xr_upto(&r, m - 1);
                b[0] = m - b[SF_LANE_T] + 1;
            }
            int b_front = (int)(xr_next(&r) & 1), sat = 0;
            if (op == OP_CHIP)
                sf_chip_pixel(a, b, b_front, SF_MODE_VOLUME, cfg, out, &sat);
            else
                wrong_over(b_front ? b : a, b_front ? a : b, out, cfg, &sat);
            res.n++;
            res.violations += !xr_valid(out, cfg.w);
            res.saturations += (uint64_t)sat;
            memcpy(acc, out, sizeof acc);
            if (!xr_valid(acc, cfg.w)) /* keep the chain valid so later steps test valid input */
                xr_pixel(&r, cfg.w, acc);
        }
    }
    return res;
}

static void test_invariant(uint64_t n)
{
    for (int round = 1; round >= 0; round--) {
        inv_result r = run_invariant(n, round, OP_CHIP, 0, 42 + (uint64_t)round);
        check(r.violations == 0 && r.saturations == 0, round ? "invariant_random_round1" : "invariant_random_round0",
              "ROUND=%d: %llu valid chip inputs (W 8,10,12,16,24; half are node outputs): %llu outputs with "
              "C > 1-T, %llu saturations", round, (unsigned long long)r.n, (unsigned long long)r.violations,
              (unsigned long long)r.saturations);
    }
    inv_result bad = run_invariant(100000, 1, OP_CHIP, 1, 7);
    check(bad.violations > 0 && bad.saturations > 0, "invariant_detects_invalid_input",
          "inputs one LSB over C = 1-T: %llu violations, %llu saturations flagged in %llu (the check can fail)",
          (unsigned long long)bad.violations, (unsigned long long)bad.saturations, (unsigned long long)bad.n);
    inv_result wrong = run_invariant(100000, 1, OP_WRONG_FACTOR, 0, 7);
    check(wrong.violations > 0, "invariant_detects_wrong_operator",
          "back colour attenuated by the wrong T: %llu violations in %llu (the check can fail)",
          (unsigned long long)wrong.violations, (unsigned long long)wrong.n);
}

/* ---- 4. quantization ------------------------------------------------------------------ */

typedef uint32_t (*quant_fn)(double v, int w);
static uint32_t q_project(double v, int w) { return sf_unorm(v, w); }
/* Wrong on purpose: truncation instead of round to nearest (fail-demo). */
static uint32_t q_truncate(double v, int w)
{
    if (!(v > 0.0))
        return 0;
    if (v >= 1.0)
        return sf_max(w);
    return (uint32_t)(v * (double)sf_max(w));
}

typedef struct quant_result {
    uint64_t roundtrip_bad, err_bad, mono_bad, boundary_bad;
    double max_err_lsb;
} quant_result;

static quant_result run_quant(quant_fn q, int w, xr_rng *r, uint64_t nrand)
{
    quant_result res = {0, 0, 0, 0, 0.0};
    uint32_t m = sf_max(w);
    double md = (double)m;
    for (uint32_t k = 0; k <= m; k++) /* every code survives code -> float -> code */
        res.roundtrip_bad += q(sf_unorm_to_double(k, w), w) != k;
    for (uint64_t i = 0; i < nrand; i++) {
        double u = xr_unit(r), v = xr_unit(r);
        if (u > v) {
            double t = u;
            u = v;
            v = t;
        }
        res.mono_bad += q(u, w) > q(v, w);
        double e = fabs((double)q(u, w) / md - u) * md;
        if (e > res.max_err_lsb)
            res.max_err_lsb = e;
        /* 1/2 LSB plus the rounding of v*M (a few ulps of a number below 2^24). */
        res.err_bad += e > 0.5 + 1e-9;
    }
    /* Around every decision point b = (k+1/2)/M the code steps from k to k+1, monotonically.
     * The step sits at b to within the rounding of v*M: one ulp either side of b may
     * already round up (seen at W=8, k=131: nextafter(b,0)*255 rounds to 131.5), so the
     * codes are required to be k at b(1-4eps) and k+1 at b(1+4eps). */
    uint32_t step = m > 70000 ? 97 : 1;
    for (uint32_t k = 0; k < m; k += step) {
        double b = ((double)k + 0.5) / md;
        uint32_t below = q(b * (1.0 - 4 * DBL_EPSILON), w), lo = q(nextafter(b, 0.0), w), mid = q(b, w),
                 hi = q(nextafter(b, 1.0), w), above = q(b * (1.0 + 4 * DBL_EPSILON), w);
        res.boundary_bad += !(below == k && below <= lo && lo <= mid && mid <= hi && hi <= above &&
                              above == k + 1);
    }
    return res;
}

static void test_quant(void)
{
    for (int w = SF_W_MIN; w <= SF_W_MAX; w++) {
        uint32_t m = sf_max(w);
        int ok = sf_unorm(0.0, w) == 0 && sf_unorm(1.0, w) == m && sf_unorm_to_double(0, w) == 0.0 &&
                 sf_unorm_to_double(m, w) == 1.0 && sf_unorm(-0.0, w) == 0 && sf_unorm(-1e-300, w) == 0 &&
                 sf_unorm(-INFINITY, w) == 0 && sf_unorm(1.0 + DBL_EPSILON, w) == m &&
                 sf_unorm(INFINITY, w) == m && sf_unorm(1.0 - DBL_EPSILON / 2, w) == m &&
                 sf_unorm(DBL_MIN, w) == 0;
        if (!ok || w == SF_W_MIN || w == SF_W_MAX || w == 16)
            check(ok, "quant_ends_exact", "W=%d: 0 -> 0, 1 -> M, M -> 1.0, 0 -> 0.0 exact; out of range clamps",
                  w);
    }
    xr_rng r = {99};
    static const int ws[] = {8, 10, 12, 16, 24};
    for (int i = 0; i < 5; i++) {
        quant_result a = run_quant(q_project, ws[i], &r, ws[i] == 24 ? 200000 : 100000);
        check(a.roundtrip_bad == 0 && a.err_bad == 0 && a.mono_bad == 0 && a.boundary_bad == 0, "quant_unorm",
              "W=%d: round trip bad %llu, |error|>1/2 LSB %llu (max %.6f LSB), non-monotone %llu, "
              "decision points bad %llu", ws[i], (unsigned long long)a.roundtrip_bad,
              (unsigned long long)a.err_bad, a.max_err_lsb, (unsigned long long)a.mono_bad,
              (unsigned long long)a.boundary_bad);
    }
    quant_result t = run_quant(q_truncate, 16, &r, 100000);
    check(t.err_bad > 0 && t.boundary_bad > 0, "quant_truncation_detected",
          "truncating quantizer at W=16: %llu errors > 1/2 LSB (max %.3f LSB), %llu bad decision points, "
          "round trip bad %llu (the check can fail)", (unsigned long long)t.err_bad, t.max_err_lsb,
          (unsigned long long)t.boundary_bad, (unsigned long long)t.roundtrip_bad);
    /* sf_unorm itself maps NaN to 0 (it never reads garbage); rejecting NaN with an
     * error is the renderer's quantizer's job, tested in test_extremes_render. */
    check(sf_unorm(NAN, 16) == 0, "quant_nan_primitive", "sf_unorm(NaN) = %u (documented: 0; the quantizer "
          "above it rejects NaN)", sf_unorm(NAN, 16));
}

int main(int argc, char **argv)
{
    uint64_t n = 10000000; /* 10^7 per ROUND value, as the issue asks */
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--help")) {
            printf("usage: test_extremes_arith [--n COUNT]\n"
                   "Numerical extremes of the chip arithmetic: exact rounding, the C <= 1-T\n"
                   "invariant (COUNT random chip inputs per ROUND value, default 10^7), quantization.\n"
                   "Prints PASS/FAIL lines; exits non-zero on any failure.\n");
            return 0;
        } else if (!strcmp(argv[i], "--n") && i + 1 < argc) {
            char *end;
            n = strtoull(argv[++i], &end, 10);
            if (*end || n == 0) {
                fprintf(stderr, "--n: '%s' is not a positive count\n", argv[i]);
                return 2;
            }
        } else {
            fprintf(stderr, "%s: unknown argument (try --help)\n", argv[i]);
            return 2;
        }
    }
    test_mul();
    test_lemma();
    test_invariant(n);
    test_quant();
    return check_exit();
}
