/* sf_arith.h — THE definition of the chip's arithmetic (docs/chip.md, "Arithmetic").
 *
 * Everything that composites — the C model of one chip, the C model of the tree,
 * the renderer's quantized output, the test benches' expected values — calls these
 * functions; the Verilog in rtl/sf_comp.v implements the same formulas under the
 * same names (sf_mul). Nothing else in the project writes a unorm multiply.
 *
 * Lane values are W-bit unorm, value x means x / (2^W - 1), 8 <= W <= 24, held in
 * uint32_t. A pixel is four lanes: [0]=R [1]=G [2]=B [3]=A, where A is the
 * transparency T in volume mode and the depth Z in Z mode.
 */
#ifndef SF_ARITH_H
#define SF_ARITH_H

#include <stdint.h>

#define SF_W_MIN 8
#define SF_W_MAX 24
/* The chip's parameter defaults, as rtl/sf_comp.v declares them (W, ROUND): what a scene,
 * a tool or a bench uses when it is not told (test-params checks the two agree). */
#define SF_W_DEFAULT 16
#define SF_ROUND_DEFAULT 1
#define SF_LANES 4
#define SF_LANE_T 3 /* volume mode: transparency lane */
#define SF_LANE_Z 3 /* Z mode: depth lane */

typedef enum { SF_MODE_VOLUME = 0, SF_MODE_Z = 1 } sf_mode;

/* The configuration of one chip instance (its Verilog parameters). */
typedef struct sf_chip_cfg {
    int w;     /* lane width W, SF_W_MIN..SF_W_MAX */
    int round; /* 1 = correctly rounded multiply (default), 0 = truncating */
} sf_chip_cfg;

static inline uint32_t sf_max(int w) { return (uint32_t)((1u << w) - 1u); }

/* sf_mul: unorm product of two W-bit lanes.
 *   ROUND=1: round(x*y / (2^W-1)), exact for every pair, computed as
 *            t = x*y + 2^(W-1);  mul = (t + (t >> W)) >> W
 *   ROUND=0: (x*y) >> W  (truncating; kept to measure what rounding buys)
 * x*y needs 2W bits (48 at W=24) and t one more; uint64_t holds both. */
static inline uint32_t sf_mul(uint32_t x, uint32_t y, int w, int round)
{
    uint64_t p = (uint64_t)x * (uint64_t)y;
    if (!round)
        return (uint32_t)(p >> w);
    uint64_t t = p + ((uint64_t)1 << (w - 1));
    return (uint32_t)((t + (t >> w)) >> w);
}

/* Saturating add of two W-bit lanes; *sat is set (sticky) when the sum clipped. */
static inline uint32_t sf_add_sat(uint32_t x, uint32_t y, int w, int *sat)
{
    uint32_t s = x + y, m = sf_max(w);
    if (s > m) {
        *sat = 1;
        return m;
    }
    return s;
}

/* Volume mode, one pixel: f in front, k behind (4 multiplies, 3 adds).
 *   T_out = mul(F.T, K.T);  C_out = sat(F.C + mul(K.C, F.T)) per colour lane. */
static inline void sf_over(const uint32_t f[SF_LANES], const uint32_t k[SF_LANES],
                           uint32_t out[SF_LANES], sf_chip_cfg cfg, int *sat)
{
    uint32_t ft = f[SF_LANE_T];
    for (int c = 0; c < 3; c++)
        out[c] = sf_add_sat(f[c], sf_mul(k[c], ft, cfg.w, cfg.round), cfg.w, sat);
    out[SF_LANE_T] = sf_mul(ft, k[SF_LANE_T], cfg.w, cfg.round);
}

/* Z mode, one pixel: the input with the smaller Z passes all four lanes; a tie
 * goes to the front input f. */
static inline void sf_zmin(const uint32_t f[SF_LANES], const uint32_t k[SF_LANES],
                           uint32_t out[SF_LANES])
{
    const uint32_t *src = (k[SF_LANE_Z] < f[SF_LANE_Z]) ? k : f;
    for (int c = 0; c < SF_LANES; c++)
        out[c] = src[c];
}

/* One chip, one pixel: a = low-coordinate child, b = high-coordinate child,
 * b_front = 1 when b is in front. Returns nothing; *sat is sticky. */
static inline void sf_chip_pixel(const uint32_t a[SF_LANES], const uint32_t b[SF_LANES],
                                 int b_front, sf_mode mode, sf_chip_cfg cfg,
                                 uint32_t out[SF_LANES], int *sat)
{
    const uint32_t *f = b_front ? b : a, *k = b_front ? a : b;
    if (mode == SF_MODE_Z)
        sf_zmin(f, k, out);
    else
        sf_over(f, k, out, cfg, sat);
}

/* Double-precision reference of the same operator (no quantization), for
 * measuring the fixed-point error. Lanes are in [0, 1]. */
static inline void sf_over_ref(const double f[SF_LANES], const double k[SF_LANES],
                               double out[SF_LANES])
{
    for (int c = 0; c < 3; c++)
        out[c] = f[c] + k[c] * f[SF_LANE_T];
    out[SF_LANE_T] = f[SF_LANE_T] * k[SF_LANE_T];
}

/* Quantize a float in [0,1] to W-bit unorm: round to nearest, half away from
 * zero. The caller rejects NaN (see sf_quantize_pixel in sf_quant.h). */
static inline uint32_t sf_unorm(double v, int w)
{
    double m = (double)sf_max(w);
    if (!(v > 0.0))
        return 0;
    if (v >= 1.0)
        return sf_max(w);
    return (uint32_t)(v * m + 0.5);
}

static inline double sf_unorm_to_double(uint32_t x, int w) { return (double)x / (double)sf_max(w); }

#endif
