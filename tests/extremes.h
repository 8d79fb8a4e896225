/* extremes.h — shared pieces of the numerical-extremes tests (tests/test_extremes_*.c):
 * a deterministic random generator (so every figure the tests print reproduces on a
 * rerun) and generators of valid semiframe pixels (C <= 1-T per channel) with the
 * distributions that matter at the extremes: uniform, tight (C = 1-T exactly, the
 * case where the invariant has no slack) and edge values (T in {0, 1, M-1, M}).
 */
#ifndef SF_EXTREMES_H
#define SF_EXTREMES_H

#include <stdint.h>

#include "sf_arith.h"

/* splitmix64: tiny, fast, good enough for test inputs, and identical everywhere. */
typedef struct xr_rng {
    uint64_t s;
} xr_rng;

static inline uint64_t xr_next(xr_rng *r)
{
    uint64_t z = (r->s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Uniform integer in [0, n] (n < 2^32); the modulo bias is irrelevant for tests. */
static inline uint32_t xr_upto(xr_rng *r, uint32_t n) { return (uint32_t)(xr_next(r) % ((uint64_t)n + 1u)); }

/* Uniform double in [0, 1). */
static inline double xr_unit(xr_rng *r) { return (double)(xr_next(r) >> 11) * (1.0 / 9007199254740992.0); }

/* A value in [0, m] drawn from a mix: mostly uniform, often an edge value, so the
 * corners 0, 1, m-1, m are exercised millions of times in 10^7 draws. */
static inline uint32_t xr_lane(xr_rng *r, uint32_t m)
{
    uint32_t k = (uint32_t)(xr_next(r) & 15u);
    switch (k) {
    case 0: return 0;
    case 1: return m;
    case 2: return m - 1u;
    case 3: return 1;
    case 4: return m - xr_upto(r, 7); /* just below opaque-to-transparent top */
    case 5: return xr_upto(r, 7);
    default: return xr_upto(r, m);
    }
}

/* A random valid volume-mode pixel: T from xr_lane, each C in [0, M-T]; with
 * probability 1/4 per channel C sits exactly on the bound C = M - T. */
static inline void xr_pixel(xr_rng *r, int w, uint32_t px[SF_LANES])
{
    uint32_t m = sf_max(w);
    uint32_t t = xr_lane(r, m);
    px[SF_LANE_T] = t;
    for (int c = 0; c < 3; c++)
        px[c] = (xr_next(r) & 3u) == 0 ? m - t : xr_upto(r, m - t);
}

/* 1 when every colour lane satisfies C <= M - T. */
static inline int xr_valid(const uint32_t px[SF_LANES], int w)
{
    uint32_t m = sf_max(w);
    if (px[SF_LANE_T] > m)
        return 0;
    for (int c = 0; c < 3; c++)
        if (px[c] > m - px[SF_LANE_T])
            return 0;
    return 1;
}

#endif
