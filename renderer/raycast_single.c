/* raycast_single.c — precision single: the rays of a 4x2 pixel group in eight
 * float lanes (docs/renderer.md "Precision single", docs/error-model.md for the
 * bound against precision double).
 *
 * What stays as in precision double: the lattice (t = t_base + k step and the
 * sample position o + t d are computed in double, with the same operations, so
 * every sample sits where it sits in double and belongs to the same block), each
 * ray's owned run, the empty-brick test and the leaps. What is float: the
 * trilinear weights (the double fraction p - floor(p) rounded once), the
 * reconstruction of the value and the gradient, the table entries and their
 * interpolation, Blinn-Phong, and the compositing C += T a c, T *= 1 - a.
 *
 * Every lane is one ray and does the same float operations whatever the other
 * lanes do: a lane that does not take part at k, or whose point lies in an empty
 * brick, is composited with opacity 0 and colour 0 (exact: C + (T 0) 0 = C,
 * T (1 - 0) = T) and reads the cell of a lane that does, so a ray's bits depend
 * on that ray alone — not on its neighbours, the tile, the block's rectangle or
 * the thread. The table index is taken in double from the float value clamped to
 * its cell's corner range (the trilinear value lies in that range exactly), so a
 * sample in a brick the exact empty test calls empty reads only zero-opacity
 * entries and gets opacity exactly 0: skipping never changes a bit here either.
 *
 * Built twice, for AVX2 (the gathers of corner pairs and table entries with AVX
 * loads and transposes) and for the baseline (plain C element moves); the
 * arithmetic is the same C vector code in both, no FMA, no contraction (the C
 * standard mode), sqrt and division correctly rounded: the same bits.
 */
#include <limits.h>
#include <math.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#define SF_HAVE_AVX2_FN 1
#include <immintrin.h>
#else
#define SF_HAVE_AVX2_FN 0
#endif

#include "render_internal.h"
#include "sf_shade.h"

/* Every function here is static: the note that AVX vectors are passed differently
 * with and without AVX concerns no interface. */
#pragma GCC diagnostic ignored "-Wpsabi"

typedef float sf_f8 __attribute__((vector_size(32)));
typedef int sf_i8 __attribute__((vector_size(32)));
typedef double sf_d4 __attribute__((vector_size(32)));
typedef long long sf_l4 __attribute__((vector_size(32)));
typedef int sf_i4 __attribute__((vector_size(16)));
typedef float sf_f4 __attribute__((vector_size(16)));

#define F8(x) ((sf_f8){(x), (x), (x), (x), (x), (x), (x), (x)})
#define I8(x) ((sf_i8){(x), (x), (x), (x), (x), (x), (x), (x)})
#define D4(x) ((sf_d4){(x), (x), (x), (x)})
#define F8SEL(m, a, b) ((sf_f8)((((sf_i8)(a)) & (m)) | (((sf_i8)(b)) & ~(m))))
#define D4SEL(m, a, b) ((sf_d4)((((sf_l4)(a)) & (m)) | (((sf_l4)(b)) & ~(m))))

static const sf_i8 LANEBIT = {1, 2, 4, 8, 16, 32, 64, 128};
static inline sf_i8 mask8(unsigned bits) { return (I8((int)bits) & LANEBIT) != I8(0); }
static inline sf_l4 mask4(unsigned bits)
{
    const sf_l4 bit = {1, 2, 4, 8};
    sf_l4 m = {(long long)bits, (long long)bits, (long long)bits, (long long)bits};
    return (m & bit) != (sf_l4){0, 0, 0, 0};
}

static inline sf_f8 f8_join(sf_d4 lo, sf_d4 hi)
{
    sf_f4 a = __builtin_convertvector(lo, sf_f4), b = __builtin_convertvector(hi, sf_f4);
    return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
}

static inline sf_i8 i8_join(sf_i4 a, sf_i4 b) { return __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7); }

/* ------------------------------------------------------------ lane gathers
 * Pure data moves (the same values in both builds), lane j reading at p[j] + d.
 * pairs8: X0[j] = p[j][d], X1[j] = p[j][d + 1]. rows8: the eight floats at
 * p[j] + d, transposed: out[m][j] = p[j][d + m]. */
static inline __attribute__((always_inline)) void pairs8_c(const float *const p[8], ptrdiff_t d, sf_f8 *X0,
                                                           sf_f8 *X1)
{
    for (int j = 0; j < 8; j++) {
        (*X0)[j] = p[j][d];
        (*X1)[j] = p[j][d + 1];
    }
}

static inline __attribute__((always_inline)) void rows8_c(const float *const p[8], ptrdiff_t d, sf_f8 out[8])
{
    for (int j = 0; j < 8; j++)
        for (int m = 0; m < 8; m++)
            out[m][j] = p[j][d + m];
}

/* the lanes of a mask as bits */
static inline __attribute__((always_inline)) unsigned bits8_c(sf_i8 m)
{
    unsigned r = 0;
    for (int j = 0; j < 8; j++)
        r |= (unsigned)(m[j] != 0) << j;
    return r;
}

#if SF_HAVE_AVX2_FN
__attribute__((target("avx2"))) static inline __m128 pair2(const float *a, const float *b)
{
    __m128 x = _mm_loadl_pi(_mm_setzero_ps(), (const __m64 *)(const void *)a);
    return _mm_loadh_pi(x, (const __m64 *)(const void *)b);
}

__attribute__((target("avx2"))) static inline void pairs8_avx(const float *const p[8], ptrdiff_t d,
                                                                             sf_f8 *X0, sf_f8 *X1)
{
    __m128 a = pair2(p[0] + d, p[1] + d), bb = pair2(p[2] + d, p[3] + d), c = pair2(p[4] + d, p[5] + d),
           e = pair2(p[6] + d, p[7] + d);
    __m256 ac = _mm256_insertf128_ps(_mm256_castps128_ps256(a), c, 1);
    __m256 bd = _mm256_insertf128_ps(_mm256_castps128_ps256(bb), e, 1);
    *X0 = (sf_f8)_mm256_shuffle_ps(ac, bd, 0x88);
    *X1 = (sf_f8)_mm256_shuffle_ps(ac, bd, 0xDD);
}

/* Each lane's two 128-bit halves paired with those of the lane four further on
 * as they are loaded (lane j low, lane j + 4 high), then two 4x4 transposes
 * within the 128-bit halves: no cross-half shuffle. */
__attribute__((target("avx2"))) static inline void rows8_avx(const float *const p[8], ptrdiff_t d, sf_f8 out[8])
{
    __m256 lo[4], hi[4];
    for (int j = 0; j < 4; j++) {
        lo[j] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p[j] + d)), _mm_loadu_ps(p[j + 4] + d), 1);
        hi[j] = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(p[j] + d + 4)), _mm_loadu_ps(p[j + 4] + d + 4),
                                     1);
    }
    for (int h = 0; h < 2; h++) {
        const __m256 *r = h ? hi : lo;
        __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
        __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
        out[4 * h + 0] = (sf_f8)_mm256_shuffle_ps(t0, t2, 0x44);
        out[4 * h + 1] = (sf_f8)_mm256_shuffle_ps(t0, t2, 0xEE);
        out[4 * h + 2] = (sf_f8)_mm256_shuffle_ps(t1, t3, 0x44);
        out[4 * h + 3] = (sf_f8)_mm256_shuffle_ps(t1, t3, 0xEE);
    }
}

__attribute__((target("avx2"))) static inline unsigned bits8_avx(sf_i8 m)
{
    return (unsigned)_mm256_movemask_ps((__m256)m);
}
#else
static inline void pairs8_avx(const float *const p[8], ptrdiff_t d, sf_f8 *X0, sf_f8 *X1) { pairs8_c(p, d, X0, X1); }
static inline void rows8_avx(const float *const p[8], ptrdiff_t d, sf_f8 out[8]) { rows8_c(p, d, out); }
static inline unsigned bits8_avx(sf_i8 m) { return bits8_c(m); }
#endif

#define PAIRS8(p, d, X0, X1) (avx ? pairs8_avx((p), (d), (X0), (X1)) : pairs8_c((p), (d), (X0), (X1)))
#define ROWS8(p, d, out) (avx ? rows8_avx((p), (d), (out)) : rows8_c((p), (d), (out)))
#define BITS8(m) (avx ? bits8_avx(m) : bits8_c(m))

static inline __attribute__((always_inline)) sf_f8 lerp8(sf_f8 a, sf_f8 b, sf_f8 f) { return a + f * (b - a); }

static inline __attribute__((always_inline)) sf_f8 min8(sf_f8 a, sf_f8 b) { return F8SEL(a < b, a, b); }
static inline __attribute__((always_inline)) sf_f8 max8(sf_f8 a, sf_f8 b) { return F8SEL(a > b, a, b); }

/* ------------------------------------------------------------ the march
 * march_oct walks the lattice index k of a group of 8 rays; each step is one
 * helper per stage (always inlined: the compiled march is one loop), data in and
 * out by value. */
#define SF_AI static inline __attribute__((always_inline))

/* What the march reads of the group's rays and the block, fixed for the whole walk. */
typedef struct {
    sf_d4 ov[2][3], dv[2][3], idv[2][3]; /* voxel-space origin, direction, 1/direction: lanes 0-3, 4-7 */
    sf_l4 dpos[2][3], dzero[2][3];        /* direction > 0, == 0 */
    sf_f8 d[3], l[3], h[3], hn;           /* view direction, light, half vector, |h| (shading) */
    sf_i8 spon;                           /* lanes with a specular term */
    int ipow;                             /* the shininess as an integer power, or -1 */
    long long k0[8], k1[8];               /* each ray's owned run of k */
    sf_i8 lo[3], nb0, nb1;                /* the block's first cell, its bricks along x and y */
    int B, E0, E1, vs;                    /* brick edge (cells), stored edge (voxels), values a voxel */
    float invB;
    ptrdiff_t DY, DZ, DY1, DZ1;           /* corner strides: with gradients, values only */
} oct_lanes;

SF_AI void oct_lanes_init(const sf_renderer *r, const sf_block_data *b, const sf_ray_span rs[8], int shading,
                          oct_lanes *ln)
{
    const sf_shade_params *sp = &r->shade;
    sf_shade_ray sr[8];
    memset(sr, 0, sizeof sr);
    for (int j = 0; shading && j < 8; j++)
        sf_shade_ray_init(sp, rs[j].d, &sr[j]);
    for (int a = 0; a < 3; a++) {
        for (int h = 0; h < 2; h++) {
            ln->ov[h][a] = (sf_d4){rs[4 * h].ov[a], rs[4 * h + 1].ov[a], rs[4 * h + 2].ov[a], rs[4 * h + 3].ov[a]};
            ln->dv[h][a] = (sf_d4){rs[4 * h].dv[a], rs[4 * h + 1].dv[a], rs[4 * h + 2].dv[a], rs[4 * h + 3].dv[a]};
            ln->idv[h][a] =
                (sf_d4){rs[4 * h].idv[a], rs[4 * h + 1].idv[a], rs[4 * h + 2].idv[a], rs[4 * h + 3].idv[a]};
            ln->dpos[h][a] = ln->dv[h][a] > D4(0.0);
            ln->dzero[h][a] = ln->dv[h][a] == D4(0.0);
        }
        for (int j = 0; j < 8; j++) {
            ln->d[a][j] = (float)rs[j].d[a];
            ln->l[a][j] = (float)sr[j].l[a];
            ln->h[a][j] = (float)sr[j].h[a];
        }
        ln->lo[a] = I8(b->lo[a]);
    }
    for (int j = 0; j < 8; j++) {
        ln->hn[j] = (float)sr[j].hn;
        ln->k0[j] = rs[j].k0;
        ln->k1[j] = rs[j].k1;
    }
    ln->ipow = sr[0].ipow; /* the renderer's shininess: the same in every lane */
    ln->spon = sp->ks > 0.0 ? (ln->hn > F8(0.0f)) : I8(0);
    ln->nb0 = I8(b->bdims[0]);
    ln->nb1 = I8(b->bdims[1]);
    ln->B = b->bsize;
    ln->E0 = b->sedge[0];
    ln->E1 = b->sedge[1];
    ln->vs = b->vstride;
    ln->invB = 1.0f / (float)ln->B;
    ln->DY = (ptrdiff_t)ln->E0 * ln->vs;
    ln->DZ = (ptrdiff_t)ln->E0 * ln->E1 * ln->vs;
    ln->DY1 = ln->E0;
    ln->DZ1 = (ptrdiff_t)ln->E0 * ln->E1;
}

/* The lanes taking part at k (k in their run, not done); *kev: the next k at which
 * that set can change (a run's start or end). */
SF_AI unsigned oct_active(const oct_lanes *ln, unsigned done, long long k, long long *kev)
{
    unsigned am = 0;
    *kev = LLONG_MAX;
    for (int j = 0; j < 8; j++) {
        if (done >> j & 1)
            continue;
        am |= (unsigned)(k >= ln->k0[j] && k <= ln->k1[j]) << j;
        long long e = k < ln->k0[j] ? ln->k0[j] : k <= ln->k1[j] ? ln->k1[j] + 1 : LLONG_MAX;
        *kev = e < *kev ? e : *kev;
    }
    return am;
}

/* The smallest run start after k among the lanes in mask, or LLONG_MAX. */
SF_AI long long oct_next_start(const oct_lanes *ln, unsigned mask, long long k)
{
    long long kn = LLONG_MAX;
    for (int j = 0; j < 8; j++)
        if ((mask >> j & 1) && ln->k0[j] > k && ln->k0[j] < kn)
            kn = ln->k0[j];
    return kn;
}

/* Each lane's cell and trilinear weights at parameter t: positions in double
 * (precision double's formula), lanes not taking part at the first one's. */
typedef struct {
    sf_i8 c[3];
    sf_f8 f[3];
} oct_cell;

/* (ov, dv not const-qualified: ISO C before C23 does not convert a pointer to arrays to a
 * pointer to const arrays) */
SF_AI oct_cell oct_cells(sf_d4 ov[2][3], sf_d4 dv[2][3], double t, unsigned am, int coarse)
{
    oct_cell o;
    const int ref = __builtin_ctz(am);
    const sf_l4 ACT0 = mask4(am & 15u), ACT1 = mask4(am >> 4);
    for (int a = 0; a < 3; a++) {
        sf_d4 P0 = ov[0][a] + D4(t) * dv[0][a], P1 = ov[1][a] + D4(t) * dv[1][a];
        if (am != 0xffu) {
            double pr = ref < 4 ? P0[ref] : P1[ref - 4];
            P0 = D4SEL(ACT0, P0, D4(pr));
            P1 = D4SEL(ACT1, P1, D4(pr));
        }
        sf_i4 c0 = __builtin_convertvector(P0, sf_i4), c1 = __builtin_convertvector(P1, sf_i4); /* floor */
        o.c[a] = i8_join(c0, c1);
        o.f[a] = f8_join(P0 - __builtin_convertvector(c0, sf_d4), P1 - __builtin_convertvector(c1, sf_d4));
    }
    if (coarse)
        for (int a = 0; a < 3; a++)
            o.f[a] = __builtin_convertvector(__builtin_convertvector(o.f[a] * F8(256.0f), sf_i8), sf_f8) *
                     F8(1.0f / 256.0f);
    return o;
}

/* Each lane's stored brick (sb along each axis, bid its number) and the cell's
 * offset in it, in voxels: q = l mod B, l / B exactly (l < 2^20: (l + 1/2) / B is
 * at least 1/(2B) from an integer, the float product's error below 2^-3 / B). */
typedef struct {
    sf_i8 bid, ioff, sb[3];
} oct_brick;

SF_AI oct_brick oct_bricks(const oct_lanes *ln, const oct_cell cl)
{
    oct_brick o;
    sf_i8 Lc[3] = {cl.c[0] - ln->lo[0], cl.c[1] - ln->lo[1], cl.c[2] - ln->lo[2]}, Q[3];
    for (int a = 0; a < 3; a++) {
        o.sb[a] = __builtin_convertvector((__builtin_convertvector(Lc[a], sf_f8) + F8(0.5f)) * F8(ln->invB), sf_i8);
        Q[a] = Lc[a] - o.sb[a] * I8(ln->B);
    }
    o.bid = o.sb[0] + ln->nb0 * (o.sb[1] + ln->nb1 * o.sb[2]);
    o.ioff = Q[0] + I8(ln->E0) * (Q[1] + I8(ln->E1) * Q[2]);
    return o;
}

/* Every lane taking part (am) is in an empty brick: the leap (sf_brick_exit, lane by
 * lane in vectors) to the nearest of the lanes' targets, or LLONG_MAX when no lane
 * has a sample left; lanes whose run is empty from here on join *done. */
SF_AI long long oct_leap(const sf_renderer *r, const sf_block_data *b, const oct_lanes *ln, const oct_brick br,
                         double tb, double step, long long k, unsigned am, unsigned *done)
{
    const unsigned char *bd = b->bdist;
    const sf_i8 BID = br.bid;
    const sf_i8 REACH =
        (sf_i8){bd[BID[0]], bd[BID[1]], bd[BID[2]], bd[BID[3]], bd[BID[4]], bd[BID[5]], bd[BID[6]], bd[BID[7]]} +
        I8(r->test_skip_extra - 1);
    sf_d4 TE[2] = {D4(INFINITY), D4(INFINITY)};
    for (int a = 0; a < 3; a++) {
        const sf_i8 LOa = I8(b->lo[a]), HIa = I8(b->hi[a]);
        sf_i8 up = LOa + (br.sb[a] + REACH + I8(1)) * I8(ln->B), dn = LOa + (br.sb[a] - REACH) * I8(ln->B);
        up = (sf_i8)F8SEL(up < HIa, (sf_f8)up, (sf_f8)HIa);
        dn = (sf_i8)F8SEL(dn > LOa, (sf_f8)dn, (sf_f8)LOa);
        for (int h = 0; h < 2; h++) {
            sf_i4 u4 = h ? __builtin_shufflevector(up, up, 4, 5, 6, 7) : __builtin_shufflevector(up, up, 0, 1, 2, 3);
            sf_i4 d4 = h ? __builtin_shufflevector(dn, dn, 4, 5, 6, 7) : __builtin_shufflevector(dn, dn, 0, 1, 2, 3);
            sf_d4 plane =
                D4SEL(ln->dpos[h][a], __builtin_convertvector(u4, sf_d4), __builtin_convertvector(d4, sf_d4));
            sf_d4 tt = D4SEL(ln->dzero[h][a], D4(INFINITY), (plane - ln->ov[h][a]) * ln->idv[h][a]);
            TE[h] = D4SEL(tt < TE[h], tt, TE[h]);
        }
    }
    long long kn = LLONG_MAX;
    for (int j = 0; j < 8; j++) {
        if (am >> j & 1) {
            double u = (TE[j >> 2][j & 3] - tb) / step - 1e-6;
            if (!(u < (double)ln->k1[j])) { /* the rest of the run is empty */
                *done |= 1u << j;
                continue;
            }
            double kk = -sf_fast_floor(-u); /* ceil */
            long long kt = kk > (double)(k + 1) ? (long long)kk : k + 1;
            kn = kt < kn ? kt : kn;
        } else if (!(*done >> j & 1) && ln->k0[j] > k && ln->k0[j] < kn) {
            kn = ln->k0[j];
        }
    }
    return kn;
}

/* Each lane's first corner in the values (pv) and in the values with gradients
 * (pg); lanes outside lm (in empty bricks) read a live lane's cell. */
SF_AI void oct_corners(const sf_block_data *b, const oct_lanes *ln, sf_l4 EN0, sf_l4 EN1, sf_i8 IOFF, unsigned am,
                       unsigned lm, int shading, const float *pv[8], const float *pg[8])
{
    const sf_l4 E0L = __builtin_convertvector(__builtin_shufflevector(IOFF, IOFF, 0, 1, 2, 3), sf_l4),
                E1L = __builtin_convertvector(__builtin_shufflevector(IOFF, IOFF, 4, 5, 6, 7), sf_l4);
    const sf_l4 VS = {ln->vs, ln->vs, ln->vs, ln->vs}, FOUR = {4, 4, 4, 4};
    const int vsh = ln->vs == 4 ? 2 : 0; /* vstride 1 or 4: the values' offset is the entry's >> vsh */
    const sf_l4 SV = {(long long)(size_t)b->sval, (long long)(size_t)b->sval, (long long)(size_t)b->sval,
                      (long long)(size_t)b->sval};
    const sf_l4 PV[2] = {SV + ((EN0 >> vsh) + E0L) * FOUR, SV + ((EN1 >> vsh) + E1L) * FOUR};
    memcpy(pv, PV, 8 * sizeof pv[0]);
    if (shading) {
        const sf_l4 SG = {(long long)(size_t)b->svox, (long long)(size_t)b->svox, (long long)(size_t)b->svox,
                          (long long)(size_t)b->svox};
        const sf_l4 PG[2] = {SG + (EN0 + E0L * VS) * FOUR, SG + (EN1 + E1L * VS) * FOUR};
        memcpy(pg, PG, 8 * sizeof pg[0]);
    }
    if (lm != am) {
        const int rl = __builtin_ctz(lm);
        for (int j = 0; j < 8; j++)
            if (!(lm >> j & 1)) {
                pv[j] = pv[rl];
                if (shading)
                    pg[j] = pg[rl];
            }
    }
}

/* The trilinear value from the corners (x, y, z) at pv + x + y DY1 + z DZ1, kept
 * inside its cell's corner range (where the exact one lies). */
SF_AI sf_f8 oct_value(const oct_lanes *ln, const float *const pv[8], const oct_cell cl, const int avx)
{
    const sf_f8 *F = cl.f;
    sf_f8 c[8]; /* c[x + 2y + 4z] */
    PAIRS8(pv, 0, &c[0], &c[1]);
    PAIRS8(pv, ln->DY1, &c[2], &c[3]);
    PAIRS8(pv, ln->DZ1, &c[4], &c[5]);
    PAIRS8(pv, ln->DY1 + ln->DZ1, &c[6], &c[7]);
    sf_f8 x00 = lerp8(c[0], c[1], F[0]), x10 = lerp8(c[2], c[3], F[0]);
    sf_f8 x01 = lerp8(c[4], c[5], F[0]), x11 = lerp8(c[6], c[7], F[0]);
    sf_f8 V = lerp8(lerp8(x00, x10, F[1]), lerp8(x01, x11, F[1]), F[2]);
    sf_f8 VMIN = min8(min8(min8(c[0], c[1]), min8(c[2], c[3])), min8(min8(c[4], c[5]), min8(c[6], c[7])));
    sf_f8 VMAX = max8(max8(max8(c[0], c[1]), max8(c[2], c[3])), max8(max8(c[4], c[5]), max8(c[6], c[7])));
    return min8(max8(V, VMIN), VMAX);
}

/* Classification of the values V: opacity a and colour r of the live lanes (0 in
 * the others), the table index and weight in float, the function a single-precision
 * renderer's empty test uses (sf_tf_lut_range_empty_single). prefix: every live
 * lane's index is in the table's transparent prefix, its opacity exactly 0 (entries
 * floor(x) and floor(x)+1 of opacity 0, or entry 0), decided without reading the
 * entries (a and r are then not set). */
typedef struct {
    sf_f8 a, r[3];
    int prefix;
} oct_class;

SF_AI oct_class oct_classify(const sf_tf_lut *lut, sf_f8 V, sf_i8 LIVE, const int avx)
{
    oct_class o;
    const float d0f = lut->d0f, scalef = lut->scalef, topf = (float)(lut->n - 1), zerof = lut->zero_below_f;
    const sf_f8 X = (V - F8(d0f)) * F8(scalef);
    o.prefix = BITS8((X < F8(zerof)) | ~LIVE) == 0xffu;
    if (o.prefix)
        return o;
    /* as sf_lut_index: inside (0, n-1) entry floor(x) and weight x - floor(x);
     * at or below 0 (and NaN) entry 0, at or above n-1 entry n-1, weight 0 */
    const sf_i8 IN = (X > F8(0.0f)) & (X < F8(topf)), HI = X >= F8(topf);
    const sf_f8 XI = F8SEL(IN, X, F8(0.0f));
    const sf_i8 I = __builtin_convertvector(XI, sf_i8);
    const sf_f8 FR = F8SEL(IN, XI - __builtin_convertvector(I, sf_f8), F8(0.0f));
    const sf_i8 IDX = ((I & IN) | (I8(lut->n - 1) & HI & ~IN)) * I8(4);
    const float *pe[8];
    for (int j = 0; j < 8; j++)
        pe[j] = lut->frgba + IDX[j];
    sf_f8 e[8]; /* r, g, b, a of entry idx, then of idx + 1 */
    ROWS8(pe, 0, e);
    o.a = F8SEL(LIVE, lerp8(e[3], e[7], FR), F8(0.0f));
    for (int ch = 0; ch < 3; ch++)
        o.r[ch] = F8SEL(LIVE, lerp8(e[ch], e[ch + 4], FR), F8(0.0f));
    return o;
}

/* The gradient: corners (x, y, z) at pg + x vs + y DY + z DZ, each holding
 * (v, gx, gy, gz). */
typedef struct {
    sf_f8 g[3];
} oct_grad;

SF_AI oct_grad oct_gradient(const oct_lanes *ln, const float *const pg[8], const oct_cell cl, const int avx)
{
    const sf_f8 *F = cl.f;
    oct_grad o;
    sf_f8 y[2][3]; /* gx, gy, gz lerped in x and y, at z0 and z1 */
    for (int z = 0; z < 2; z++) {
        sf_f8 m0[8], m1[8]; /* (v, gx, gy, gz) at x0, then at x1; at y0 and y1 */
        ROWS8(pg, z ? ln->DZ : 0, m0);
        ROWS8(pg, (z ? ln->DZ : 0) + ln->DY, m1);
        for (int l = 0; l < 3; l++)
            y[z][l] = lerp8(lerp8(m0[l + 1], m0[l + 5], F[0]), lerp8(m1[l + 1], m1[l + 5], F[0]), F[1]);
    }
    for (int a = 0; a < 3; a++)
        o.g[a] = lerp8(y[0][a], y[1][a], F[2]);
    return o;
}

/* sf_shade_sample in float, lane by lane in vectors: the colour of cs lit at gradient gr. */
SF_AI oct_class oct_shade(const sf_shade_params *sp, const oct_lanes *ln, const oct_grad gr, oct_class cs)
{
    const sf_f8 *G = gr.g;
    const float ka = (float)sp->ka, kd = (float)sp->kd, ks = (float)sp->ks, kakd = (float)(sp->ka + sp->kd);
    sf_f8 GG = G[0] * G[0] + G[1] * G[1] + G[2] * G[2];
    sf_i8 HAS = GG > F8(0.0f);
    sf_f8 GS = F8SEL(HAS, GG, F8(1.0f)), SQ;
    for (int j = 0; j < 8; j++)
        SQ[j] = __builtin_sqrtf(GS[j]);
    sf_f8 INV = F8(1.0f) / SQ;
    sf_f8 N[3] = {G[0] * INV, G[1] * INV, G[2] * INV};
    sf_i8 FLIP = N[0] * ln->d[0] + N[1] * ln->d[1] + N[2] * ln->d[2] > F8(0.0f); /* face the viewer */
    for (int a = 0; a < 3; a++)
        N[a] = F8SEL(FLIP, -N[a], N[a]);
    sf_f8 NDL = N[0] * ln->l[0] + N[1] * ln->l[1] + N[2] * ln->l[2];
    sf_f8 LIT = F8SEL(HAS, F8(ka) + F8(kd) * F8SEL(NDL > F8(0.0f), NDL, F8(0.0f)), F8(kakd));
    sf_f8 NDH = (N[0] * ln->h[0] + N[1] * ln->h[1] + N[2] * ln->h[2]) / F8SEL(ln->spon, ln->hn, F8(1.0f));
    sf_i8 SP = HAS & ln->spon & (NDH > F8(0.0f));
    sf_f8 SPEC = F8(0.0f);
    if (ln->ipow >= 0) { /* sf_shade_powi's sequence */
        sf_f8 RR = F8(1.0f), BB = NDH;
        for (int n = ln->ipow; n; n >>= 1) {
            if (n & 1)
                RR = RR * BB;
            BB = BB * BB;
        }
        SPEC = F8SEL(SP, F8(ks) * RR, F8(0.0f));
    } else {
        for (int j = 0; j < 8; j++)
            SPEC[j] = SP[j] ? ks * (float)pow((double)NDH[j], sp->shininess) : 0.0f;
    }
    for (int ch = 0; ch < 3; ch++) {
        sf_f8 v = cs.r[ch] * LIT + SPEC;
        cs.r[ch] = F8SEL(v < F8(1.0f), F8SEL(v > F8(0.0f), v, F8(0.0f)), F8(1.0f));
    }
    return cs;
}

/* Each live lane's colour and transparency into its pixel, and its samples, skipped
 * and classified ones into the statistics (a lane's samples end at its stop). */
SF_AI void oct_write(const oct_lanes *ln, unsigned alive, sf_f8 C0, sf_f8 C1, sf_f8 C2, sf_f8 T, sf_i8 NCLS,
                     const long long stop[8], double *out[8], sf_render_stats *st)
{
    for (int j = 0; j < 8; j++) {
        if (!(alive >> j & 1))
            continue;
        out[j][0] = (double)C0[j];
        out[j][1] = (double)C1[j];
        out[j][2] = (double)C2[j];
        out[j][3] = (double)T[j];
        long long nsmp = stop[j] - ln->k0[j] + 1;
        st->samples += nsmp;
        st->skipped += nsmp - NCLS[j];
        st->classified += NCLS[j];
    }
}

/* The march of one group: the lattice steps k from the first run's start to the
 * last run's end, each lane compositing its own samples (see the file's head). */
SF_AI void march_oct(const sf_renderer *r, const sf_block_data *b, const sf_ray_span rs[8], unsigned alive,
                     double *out[8], sf_render_stats *st, const int shading, const int avx)
{
    const double tb = rs[0].tb, step = rs[0].step, thr = r->o.et_threshold;
    /* T < thr as a float comparison: the smallest float >= thr (no float lies
     * between thr and it) */
    float thrf = (float)thr;
    if ((double)thrf < thr)
        thrf = nextafterf(thrf, INFINITY);
    const int skip = r->o.empty_skip, coarse = r->test_coarse_weights;
    const double alpha_exp = r->alpha_exp;
    oct_lanes ln;
    oct_lanes_init(r, b, rs, shading, &ln);
    /* the per-step positions' operands as locals: read from ln they cost 2 % more
     * instructions (GCC reloads the struct's members each step) */
    sf_d4 OV[2][3], DV[2][3];
    memcpy(OV, ln.ov, sizeof OV);
    memcpy(DV, ln.dv, sizeof DV);
    sf_f8 C0 = F8(0.0f), C1 = F8(0.0f), C2 = F8(0.0f), T = F8(1.0f);
    sf_i8 NCLS = I8(0);
    long long stop[8], k = LLONG_MAX, kend = LLONG_MIN;
    for (int j = 0; j < 8; j++) {
        stop[j] = ln.k1[j];
        if (alive >> j & 1) {
            k = ln.k0[j] < k ? ln.k0[j] : k;
            kend = ln.k1[j] > kend ? ln.k1[j] : kend;
        }
    }
    unsigned done = ~alive & 0xffu, am = 0;
    /* the lanes taking part (k in their run, not stopped) change only at a run's
     * ends, a stop or a leap: am is recomputed when k reaches kev, the next end */
    long long kev = LLONG_MIN;
    while (k <= kend) {
        if (k >= kev)
            am = oct_active(&ln, done, k, &kev);
        if (!am) { /* between runs: on to the next one that starts */
            const long long kn = oct_next_start(&ln, ~done, k);
            if (kn == LLONG_MAX)
                break;
            k = kn;
            kev = LLONG_MIN;
            continue;
        }
        const oct_cell cl = oct_cells(OV, DV, tb + (double)k * step, am, coarse);
        const oct_brick br = oct_bricks(&ln, cl);
        /* each lane's brick entry (offset of its data, or -1: empty) */
        sf_l4 EN0, EN1;
        if (BITS8(br.bid == I8(br.bid[0])) == 0xffu) { /* one brick (the usual case) */
            const long long e = b->sbrick[br.bid[0]];
            EN0 = EN1 = (sf_l4){e, e, e, e};
        } else {
            const ptrdiff_t *sb = b->sbrick;
            EN0 = (sf_l4){sb[br.bid[0]], sb[br.bid[1]], sb[br.bid[2]], sb[br.bid[3]]};
            EN1 = (sf_l4){sb[br.bid[4]], sb[br.bid[5]], sb[br.bid[6]], sb[br.bid[7]]};
        }
        unsigned lm = am;
        if (skip)
            lm &= ~(BITS8(i8_join(__builtin_convertvector(EN0 < (sf_l4){0, 0, 0, 0}, sf_i4),
                                  __builtin_convertvector(EN1 < (sf_l4){0, 0, 0, 0}, sf_i4))));
        if (!lm) {
            st->skipped += r->test_leap_count;
            const long long kn = oct_leap(r, b, &ln, br, tb, step, k, am, &done);
            if (kn == LLONG_MAX)
                break;
            k = kn;
            kev = LLONG_MIN;
            continue;
        }
        const float *pv[8], *pg[8];
        oct_corners(b, &ln, EN0, EN1, br.ioff, am, lm, shading, pv, pg);
        const sf_i8 LIVE = lm == 0xffu ? I8(-1) : mask8(lm);
        oct_class cs = oct_classify(&r->lut, oct_value(&ln, pv, cl, avx), LIVE, avx);
        NCLS -= LIVE;
        if (cs.prefix || !BITS8(cs.a > F8(0.0f))) { /* every lane transparent: C and T stay as they are */
            k++;
            continue;
        }
        if (alpha_exp != 1.0) /* a' = 1 - (1-a)^(step/step0), in double from the float a */
            for (int j = 0; j < 8; j++)
                if (cs.a[j] > 0.0f)
                    cs.a[j] = cs.a[j] >= 1.0f ? 1.0f : (float)-expm1(alpha_exp * log1p(-(double)cs.a[j]));
        if (shading)
            cs = oct_shade(&r->shade, &ln, oct_gradient(&ln, pg, cl, avx), cs);
        /* compositing, eqs. 4 and 5 */
        sf_f8 W = T * cs.a;
        C0 += W * cs.r[0];
        C1 += W * cs.r[1];
        C2 += W * cs.r[2];
        T = T * (F8(1.0f) - cs.a);
        const unsigned stopm = BITS8(T < F8(thrf)) & lm;
        if (stopm) {
            for (int j = 0; j < 8; j++)
                if (stopm >> j & 1) {
                    stop[j] = k;
                    st->terminated++;
                }
            done |= stopm;
            am &= ~stopm;
        }
        k++;
    }
    oct_write(&ln, alive, C0, C1, C2, T, NCLS, stop, out, st);
}

/* Parallel views: ray_begin for the group's rays, the origins, voxel coordinates
 * and the slab clip four lanes a vector with its operations (so the same spans;
 * the direction is the view's, the same in every lane), then each lane's run
 * narrowed as sf_ray_span_make narrows it. */
static inline __attribute__((always_inline)) unsigned oct_spans_parallel(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y,
                                   int nx, int ny, sf_ray_span rs[8], sf_render_stats *st)
{
    if (!b->nonempty_box)
        return 0;
    double dv[3], idv[3];
    for (int a = 0; a < 3; a++) {
        dv[a] = v->fwd[a] / r->sp[a];
        idv[a] = dv[a] != 0.0 ? 1.0 / dv[a] : 0.0;
    }
    const double step = r->o.step,
                 tb = v->t_base + (r->nblocks > 1 ? r->test_lattice_offset * (double)(b->block + 1) : 0.0);
    unsigned alive = 0;
    const sf_d4 XS = {(double)x, (double)(x + 1), (double)(x + 2), (double)(x + 3)};
    const sf_d4 SX = (XS + D4(0.5) - D4(0.5 * (double)v->width)) * D4(v->pix);
    for (int h = 0; h < ny; h++) {
        const double sy = (0.5 * (double)v->height - ((double)(y + h) + 0.5)) * v->pix;
        sf_d4 OV[3], LO = D4(-INFINITY), HI = D4(INFINITY);
        sf_l4 OK = {-1, -1, -1, -1};
        for (int a = 0; a < 3; a++) {
            OV[a] = (D4(v->eye[a]) + SX * D4(v->right[a]) + D4(sy) * D4(v->upv[a])) / D4(r->sp[a]);
            const sf_d4 BL = D4((double)b->lo[a]), BH = D4((double)b->shi[a]);
            if (dv[a] == 0.0) {
                OK &= (OV[a] >= BL) & (OV[a] <= BH);
                continue;
            }
            sf_d4 ta = (BL - OV[a]) / D4(dv[a]), tc = (BH - OV[a]) / D4(dv[a]);
            const sf_l4 SW = ta > tc;
            const sf_d4 TA = D4SEL(SW, tc, ta), TC = D4SEL(SW, ta, tc);
            LO = D4SEL(TA > LO, TA, LO);
            HI = D4SEL(TC < HI, TC, HI);
        }
        OK &= LO <= HI;
        /* ray_begin's margin: ceil and floor without the libm call (|x| < 2^62) */
        sf_d4 KF0, KF1;
        for (int l = 0; l < 4; l++) {
            KF0[l] = -sf_fast_floor(-((LO[l] - tb) / step)) - 1.0;
            KF1[l] = sf_fast_floor((HI[l] - tb) / step) + 1.0;
        }
        OK &= KF0 <= KF1;
        /* ray_narrow's first tests, four lanes at once: whether the block owns the
         * points k0, k0 + 1, k1 - 1 and k1 (positions as sf_ray_span_make computes
         * them); a lane owning none of the two at an end is narrowed one point at a
         * time as ray_narrow does */
        sf_l4 OWN[4];
        {
            const sf_d4 KS[4] = {KF0, KF0 + D4(1.0), KF1 - D4(1.0), KF1};
            for (int q = 0; q < 4; q++) {
                const sf_d4 TQ = D4(tb) + KS[q] * D4(step);
                sf_l4 own = OK;
                for (int a = 0; a < 3; a++) {
                    const sf_d4 P = OV[a] + TQ * D4(dv[a]);
                    own &= (P >= D4(b->dlo[a])) & (P < D4(b->dhi[a])) & (P <= D4(b->dtop[a]));
                }
                OWN[q] = own;
            }
        }
        for (int l = 0; l < nx; l++) {
            const int j = 4 * h + l;
            if (!OK[l])
                continue;
            sf_ray_span *q = &rs[j];
            for (int a = 0; a < 3; a++) {
                q->ov[a] = OV[a][l];
                q->dv[a] = dv[a];
                q->idv[a] = idv[a];
                q->d[a] = v->fwd[a];
            }
            q->tb = tb;
            q->step = step;
            long long k0 = (long long)KF0[l], k1 = (long long)KF1[l];
            st->rays++;
            long long n0 = OWN[0][l] ? k0 : OWN[1][l] && k0 + 1 <= k1 ? k0 + 1 : LLONG_MIN;
            long long n1 = OWN[3][l] ? k1 : OWN[2][l] && k1 - 1 >= k0 ? k1 - 1 : LLONG_MIN;
            if (n0 != LLONG_MIN && n1 != LLONG_MIN) {
                q->k0 = n0;
                q->k1 = n1;
                alive |= 1u << j;
                continue;
            }
            q->k0 = k0;
            q->k1 = k1;
            if (sf_ray_span_narrow(b, v, q))
                alive |= 1u << j;
        }
    }
    return alive;
}

/* One group: the spans, then the march; compiled for AVX2 and for the baseline. */
static inline __attribute__((always_inline)) void oct_cast(const sf_renderer *r, const sf_block_data *b,
                                                           const sf_view *v, int x, int y, int nx, int ny,
                                                           double *out[8], sf_render_stats *st, const int avx)
{
    sf_ray_span rs[8];
    unsigned alive = 0;
    for (int j = 0; j < 8; j++)
        if (j % 4 < nx && j / 4 < ny) {
            out[j][0] = out[j][1] = out[j][2] = 0.0;
            out[j][3] = 1.0;
        }
    if (!v->perspective)
        alive = oct_spans_parallel(r, b, v, x, y, nx, ny, rs, st);
    else
        for (int j = 0; j < 8; j++)
            if (j % 4 < nx && j / 4 < ny && sf_ray_span_make(r, b, v, x + j % 4, y + j / 4, &rs[j], st))
                alive |= 1u << j;
    if (!alive)
        return;
    const int first = __builtin_ctz(alive);
    for (int j = 0; j < 8; j++) /* lanes without a run still read valid (unused) values */
        if (!(alive >> j & 1))
            rs[j] = rs[first];
    if (b->vstride == 4)
        march_oct(r, b, rs, alive, out, st, 1, avx);
    else
        march_oct(r, b, rs, alive, out, st, 0, avx);
}

static void oct_base(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, int nx, int ny,
                     double *out[8], sf_render_stats *st)
{
    oct_cast(r, b, v, x, y, nx, ny, out, st, 0);
}

#if SF_HAVE_AVX2_FN
__attribute__((target("avx2"))) static void oct_avx2(const sf_renderer *r, const sf_block_data *b, const sf_view *v,
                                                     int x, int y, int nx, int ny, double *out[8],
                                                     sf_render_stats *st)
{
    oct_cast(r, b, v, x, y, nx, ny, out, st, 1);
}
#endif

void sf_cast_oct(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, int nx, int ny,
                 double *out[8], sf_render_stats *st)
{
#if SF_HAVE_AVX2_FN
    if (r->simd_avx2) {
        oct_avx2(r, b, v, x, y, nx, ny, out, st);
        return;
    }
#endif
    oct_base(r, b, v, x, y, nx, ny, out, st);
}
