/* raycast.c — one ray through one block: the sample lattice, classification,
 * shading, front-to-back compositing (paper eqs. 4, 5) with early termination and
 * empty-space skipping, and the isosurface first hit.
 *
 * Everything here is a function of (ray, lattice index k) and the block's copy, and
 * the copy is read at global voxel coordinates, so a sample has the same position
 * and value in every block decomposition (see sf_render.h, "global sample lattice").
 */
#include <limits.h>
#include <math.h>
#include <string.h>

/* GCC on x86-64 Linux: functions built for AVX2 beside the baseline, chosen at
 * run time (target attributes, target_clones). */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
#define SF_HAVE_AVX2_FN 1
#include <immintrin.h>
#else
#define SF_HAVE_AVX2_FN 0
#endif

#include "render_internal.h"
#include "sf_sample.h"
#include "sf_shade.h"

/* The block owns p: lo <= p < hi, and p inside the data hull p <= N-1 (bounds
 * kept as doubles in the block: converting them per sample cost 6% of a frame). */
static inline int owns(const sf_block_data *b, const double p[3])
{
    for (int a = 0; a < 3; a++)
        if (!(p[a] >= b->dlo[a] && p[a] < b->dhi[a] && p[a] <= b->dtop[a]))
            return 0;
    return 1;
}

static inline int in_volume(const int dims[3], const double p[3])
{
    for (int a = 0; a < 3; a++)
        if (!(p[a] >= 0.0 && p[a] <= (double)(dims[a] - 1)))
            return 0;
    return 1;
}

/* The value at p (used by the isosurface search). */
static inline double sample_value(const sf_renderer *r, const sf_block_data *b, const double p[3])
{
    if (r->o.interp == SF_INTERP_NEAREST)
        return sf_sample_nearest(b, r->dims, p);
    return sf_sample_trilinear(b, r->dims, p);
}

static inline void sample_gradient(const sf_renderer *r, const sf_block_data *b, const sf_cellq *q, const double p[3],
                                   double g[3])
{
    if (r->o.interp == SF_INTERP_NEAREST)
        sf_nearest_gradient(b, r->dims, p, g);
    else
        sf_cellq_gradient(b, q, g);
}

/* Post-classification of the value val: its opacity (uncorrected, per step0) and
 * colour; 0 means nothing to composite (rgb is then not set). */
static inline double lut_classify(const sf_tf_lut *lut, double val, double rgb[3])
{
    int i;
    double f;
    sf_lut_index(lut, val, &i, &f);
    const double *t = lut->rgba + 4 * (size_t)i;
    if (f == 0.0) { /* on an entry (or clamped at an end) */
        rgb[0] = t[0];
        rgb[1] = t[1];
        rgb[2] = t[2];
        return t[3];
    }
    double a = t[3] + f * (t[7] - t[3]);
    if (!(a > 0.0))
        return 0.0;
    rgb[0] = t[0] + f * (t[4] - t[0]);
    rgb[1] = t[1] + f * (t[5] - t[1]);
    rgb[2] = t[2] + f * (t[6] - t[2]);
    return a;
}

/* Classify the sample at p (cell q): returns its opacity (uncorrected, per step0)
 * and its colour; 0 means nothing to composite. */
static inline double classify(const sf_renderer *r, const sf_block_data *b, const sf_cellq *q, const double p[3],
                              double rgb[3])
{
    double e[4];
    if (r->o.interp == SF_INTERP_NEAREST || r->o.classify == SF_CLASSIFY_POST)
        return lut_classify(&r->lut, r->o.interp == SF_INTERP_NEAREST ? sf_sample_nearest(b, r->dims, p)
                                                                      : sf_cellq_value(b, q),
                            rgb);
    /* Pre-classification: classify the corner voxels, interpolate opacity and
     * opacity-weighted colour (no colour bleeding from transparent voxels). */
    double c[8], ca[8], cr[8], cg[8], cb[8];
    sf_cellq_corners(b, q, c);
    for (int k = 0; k < 8; k++) {
        sf_lut_rgba(&r->lut, c[k], e);
        ca[k] = e[3];
        cr[k] = e[0] * e[3];
        cg[k] = e[1] * e[3];
        cb[k] = e[2] * e[3];
    }
    double a = sf_trilerp(ca, q->f);
    if (!(a > 0.0))
        return 0.0;
    rgb[0] = fmin(1.0, sf_trilerp(cr, q->f) / a);
    rgb[1] = fmin(1.0, sf_trilerp(cg, q->f) / a);
    rgb[2] = fmin(1.0, sf_trilerp(cb, q->f) / a);
    return a;
}

/* Slab test of the ray (voxel coordinates) against the closed box [lo, shi]. */
static int clip_box(const sf_block_data *b, const double ov[3], const double dv[3], double *t0, double *t1)
{
    double lo = -INFINITY, hi = INFINITY;
    for (int a = 0; a < 3; a++) {
        if (dv[a] == 0.0) {
            if (ov[a] < (double)b->lo[a] || ov[a] > (double)b->shi[a])
                return 0;
            continue;
        }
        double ta = ((double)b->lo[a] - ov[a]) / dv[a], tb = ((double)b->shi[a] - ov[a]) / dv[a];
        if (ta > tb) {
            double s = ta;
            ta = tb;
            tb = s;
        }
        lo = ta > lo ? ta : lo;
        hi = tb < hi ? tb : hi;
    }
    *t0 = lo;
    *t1 = hi;
    return lo <= hi;
}

/* The leap target and floor are shared with the single-precision march
 * (render_internal.h). */
#define brick_exit sf_brick_exit
#define fast_floor sf_fast_floor
typedef sf_ray_span ray_span;

enum { MARCH_GENERIC, MARCH_VALUE, MARCH_VALUE_GRADIENT };

/* Volume mode: front-to-back compositing (paper eqs. 4, 5) along the run, with
 * early termination and empty-space leaps. `kind` is a constant at each call, so
 * each kind compiles to its own loop with only the state it needs. */
static inline __attribute__((always_inline)) void march(const sf_renderer *r, const sf_block_data *b,
                                                        const ray_span *rs, double out[4], sf_render_stats *st,
                                                        const int kind)
{
    const double ov0 = rs->ov[0], ov1 = rs->ov[1], ov2 = rs->ov[2], dv0 = rs->dv[0], dv1 = rs->dv[1],
                 dv2 = rs->dv[2], tb = rs->tb, step = rs->step, thr = r->o.et_threshold;
    const long long k0 = rs->k0, k1 = rs->k1;
    const sf_cell_ent *cell0 = b->cell[0] - b->clo[0], *cell1 = b->cell[1] - b->clo[1],
                      *cell2 = b->cell[2] - b->clo[2];
    const unsigned char *bempty = b->bempty;
    const float *vox = b->vox;
    const sf_tf_lut *lut = &r->lut;
    const int skip = r->o.empty_skip, shading = r->o.shading;
    const double alpha_exp = r->alpha_exp;
    sf_shade_ray sr;
    sf_shade_ray_init(&r->shade, rs->d, &sr);
    double C0 = 0.0, C1 = 0.0, C2 = 0.0, T = 1.0;
    long long k = k0, ncls = 0;
    for (; k <= k1; k++) {
        double t = tb + (double)k * step;
        double p[3] = {ov0 + t * dv0, ov1 + t * dv1, ov2 + t * dv2};
        int c[3] = {(int)p[0], (int)p[1], (int)p[2]}; /* floor: p >= 0 */
        const sf_cell_ent *e[3] = {cell0 + c[0], cell1 + c[1], cell2 + c[2]};
        if (skip) {
            size_t brick = (size_t)(e[0]->brick + e[1]->brick + e[2]->brick);
            if (bempty[brick]) {
                /* Jump to the first lattice point at or after the exit from the
                 * cube of empty bricks around this one, less a margin far above
                 * rounding (1e-6 step): every point skipped lies in an empty brick,
                 * and the point at the exit is tested again, so skipping never
                 * changes the result. */
                st->skipped += r->test_leap_count;
                double te = brick_exit(b, c, brick, rs->ov, rs->dv, rs->idv, r->test_skip_extra);
                double u = (te - tb) / step - 1e-6;
                if (!(u < (double)k1)) { /* the brick reaches past the box */
                    k = k1 + 1;
                    break;
                }
                double kk = -fast_floor(-u); /* ceil */
                if (kk > (double)(k + 1))
                    k = (long long)kk - 1;
                continue;
            }
        }
        ncls++;
        sf_cellq q;
        sf_cellq_from(e, c, p, &q); /* (nearest mode reads none of it) */
        double rgb[3], g[3] = {0.0, 0.0, 0.0}, alpha;
        if (kind == MARCH_VALUE_GRADIENT) {
            double vg[4];
            sf_cellq_value_gradient(b, &q, vg);
            alpha = lut_classify(lut, vg[0], rgb);
            if (!(alpha > 0.0))
                continue;
            g[0] = vg[1];
            g[1] = vg[2];
            g[2] = vg[3];
        } else if (kind == MARCH_VALUE) {
            alpha = lut_classify(lut, sf_cellq_value_at(vox, &q), rgb);
            if (!(alpha > 0.0))
                continue;
        } else {
            alpha = classify(r, b, &q, p, rgb);
            if (!(alpha > 0.0))
                continue;
            if (r->need_grad)
                sample_gradient(r, b, &q, p, g);
            if (r->o.gradient_opacity) {
                double m = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) * r->gref_inv;
                alpha *= m < 1.0 ? m : 1.0;
                if (!(alpha > 0.0))
                    continue;
            }
        }
        if (alpha_exp != 1.0) /* a' = 1 - (1-a)^(step/step0) */
            alpha = alpha >= 1.0 ? 1.0 : -expm1(alpha_exp * log1p(-alpha));
        if (shading)
            sf_shade_sample(&r->shade, &sr, g, rs->d, rgb);
        double w = T * alpha;
        C0 += w * rgb[0];
        C1 += w * rgb[1];
        C2 += w * rgb[2];
        T *= 1.0 - alpha;
        if (T < thr) {
            st->terminated++;
            break;
        }
    }
    /* Lattice points of the run up to where the ray stopped early (or all of
     * them), and of those the ones in empty bricks: whatever the leaps took. */
    long long nsmp = (k > k1 ? k1 : k) - k0 + 1;
    st->samples += nsmp;
    st->skipped += nsmp - ncls;
    st->classified += ncls;
    out[0] = C0;
    out[1] = C1;
    out[2] = C2;
    out[3] = T;
}

/* A ray's set-up: its origin and direction in voxel coordinates, the slab clip
 * against the block's box and the lattice indices around it with one point of
 * margin each end. 0: the ray misses the box (out stays the identity). */
static int ray_begin(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, ray_span *rs,
                     sf_render_stats *st)
{
    if (!b->nonempty_box)
        return 0;
    double o[3];
    sf_view_ray(v, x, y, o, rs->d);
    for (int a = 0; a < 3; a++) {
        rs->ov[a] = o[a] / r->sp[a];
        rs->dv[a] = rs->d[a] / r->sp[a];
        rs->idv[a] = rs->dv[a] != 0.0 ? 1.0 / rs->dv[a] : 0.0;
    }
    double t0, t1;
    if (!clip_box(b, rs->ov, rs->dv, &t0, &t1))
        return 0;
    double step = r->o.step, tb = v->t_base + (r->nblocks > 1 ? r->test_lattice_offset * (double)(b->block + 1) : 0.0);
    /* One lattice point of margin each end: membership is decided by owns(), on the
     * exact sample position, not by the clip. */
    double kf0 = ceil((t0 - tb) / step) - 1.0, kf1 = floor((t1 - tb) / step) + 1.0;
    if (v->perspective) {
        double kpos = floor(-tb / step); /* t_k > 0 needs k > -tb/step */
        kf0 = kf0 > kpos ? kf0 : kpos;
    }
    if (!(kf0 <= kf1))
        return 0;
    rs->tb = tb;
    rs->step = step;
    rs->k0 = (long long)kf0;
    rs->k1 = (long long)kf1;
    st->rays++;
    return 1;
}

/* The lattice points the block owns are one run [k0, k1]: along each axis the
 * sample position o + (tb + k step) d is a monotone function of k (every rounding
 * step is monotone), so each bound of owns() (and t > 0) holds on an interval of
 * k. Narrowing the margin's ends to it decides membership exactly as testing every
 * point would, once a ray instead of once a sample. 0: the block owns none. */
static int ray_narrow(const sf_block_data *b, const sf_view *v, ray_span *rs)
{
    long long k0 = rs->k0, k1 = rs->k1;
    for (;; k0++) {
        if (k0 > k1)
            return 0;
        double t = rs->tb + (double)k0 * rs->step, p[3];
        for (int a = 0; a < 3; a++)
            p[a] = rs->ov[a] + t * rs->dv[a];
        if ((!v->perspective || t > 0.0) && owns(b, p))
            break;
    }
    for (;; k1--) {
        double t = rs->tb + (double)k1 * rs->step, p[3];
        for (int a = 0; a < 3; a++)
            p[a] = rs->ov[a] + t * rs->dv[a];
        if ((!v->perspective || t > 0.0) && owns(b, p))
            break;
    }
    rs->k0 = k0;
    rs->k1 = k1;
    return 1;
}

int sf_ray_span_make(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, sf_ray_span *rs,
                     sf_render_stats *st)
{
    return ray_begin(r, b, v, x, y, rs, st) && ray_narrow(b, v, rs);
}

int sf_ray_span_narrow(const sf_block_data *b, const sf_view *v, sf_ray_span *rs) { return ray_narrow(b, v, rs); }

/* Isosurface mode: the first lattice interval whose values straddle the isovalue. */
static void cast_iso(const sf_renderer *r, const sf_block_data *b, const sf_view *v, const ray_span *rs,
                     double out[4], sf_render_stats *st)
{
    const double *ov = rs->ov, *dv = rs->dv, *d = rs->d;
    const double tb = rs->tb, step = rs->step;
    const long long k0 = rs->k0, k1 = rs->k1;
    double iv = r->o.isovalue, vprev = 0.0;
    long long kprev = k0 - 2;
    int have_prev = 0;
    for (long long k = k0; k <= k1; k++) {
        double t = tb + (double)k * step, p[3];
        if (v->perspective && !(t > 0.0))
            continue;
        for (int a = 0; a < 3; a++)
            p[a] = ov[a] + t * dv[a];
        if (!owns(b, p))
            continue;
        st->samples++;
        st->classified++;
        double val = sample_value(r, b, p);
        double tp = tb + (double)(k - 1) * step, pp[3];
        for (int a = 0; a < 3; a++)
            pp[a] = ov[a] + tp * dv[a];
        if (!(have_prev && kprev == k - 1)) {
            /* The sample before the block (or before the volume): the interval
             * [k-1, k] belongs to the block owning k, whose copy holds k-1. */
            have_prev = (!v->perspective || tp > 0.0) && in_volume(r->dims, pp);
            if (have_prev)
                vprev = sample_value(r, b, pp);
        }
        if (have_prev && ((vprev < iv) != (val < iv))) {
            double fr = (iv - vprev) / (val - vprev);
            double ts = tp + fr * step, ps[3];
            for (int a = 0; a < 3; a++) { /* stay on the segment despite rounding */
                double lo = pp[a] < p[a] ? pp[a] : p[a], hi = pp[a] < p[a] ? p[a] : pp[a];
                ps[a] = ov[a] + ts * dv[a];
                ps[a] = ps[a] < lo ? lo : ps[a] > hi ? hi : ps[a];
            }
            double rgb[3] = {r->iso_rgb[0], r->iso_rgb[1], r->iso_rgb[2]};
            if (r->o.shading) {
                double g[3];
                sf_cellq q;
                sf_cellq_make(b, r->dims, ps, &q);
                sample_gradient(r, b, &q, ps, g);
                sf_shade(&r->shade, g, d, rgb);
            }
            double z = (ts - v->znear) / (v->zfar - v->znear);
            z = z > 0.0 ? z : 0.0;
            if (!(z < 1.0)) /* Z = 1 means "no hit" */
                z = nextafter(1.0, 0.0);
            out[0] = rgb[0];
            out[1] = rgb[1];
            out[2] = rgb[2];
            out[3] = z;
            return;
        }
        vprev = val;
        kprev = k;
        have_prev = 1;
    }
}

/* Which march a block's samples take (all of a renderer's rays take the same). */
static int march_kind(const sf_renderer *r, const sf_block_data *b)
{
    /* Post-classified trilinear samples take the lean paths: the value alone, or
     * with gradients the value and the gradient in one (sf_cellq_value_gradient);
     * nearest, pre-classification and gradient opacity go through classify(). */
    int lean = r->o.interp == SF_INTERP_TRILINEAR && r->o.classify == SF_CLASSIFY_POST && !r->o.gradient_opacity;
    if (lean && b->vstride == 4)
        return MARCH_VALUE_GRADIENT;
    if (lean && !r->need_grad)
        return MARCH_VALUE;
    return MARCH_GENERIC;
}

static inline __attribute__((always_inline)) void march_any(const sf_renderer *r, const sf_block_data *b,
                                                            const ray_span *rs, double out[4], sf_render_stats *st,
                                                            int kind)
{
    if (kind == MARCH_VALUE_GRADIENT)
        march(r, b, rs, out, st, MARCH_VALUE_GRADIENT);
    else if (kind == MARCH_VALUE)
        march(r, b, rs, out, st, MARCH_VALUE);
    else
        march(r, b, rs, out, st, MARCH_GENERIC);
}

/* ---------------------------------------------------------------- four rays at once
 *
 * The lean kinds again, for the four rays of a 2x2 pixel quad in lockstep: the
 * rays of a block share the lattice origin tb and the step, so at lattice index
 * k all four sample at the same t, and every per-sample quantity becomes a
 * 4-lane vector — one lane a ray, each lane the same IEEE operations march()
 * does for that ray (no contraction: the C standard mode), so each ray gets the
 * same bits as it would alone. Only the voxel and table reads are per lane.
 *
 * A lane takes part at k when k is in its own run and it has not stopped early;
 * a lane whose point lies in an empty brick, or that does not take part, is
 * composited with opacity 0 and colour 0, which leaves its C and T exactly as
 * they were (C + (T 0) 0 = C, T (1 - 0) = T), and reads the cell of a lane that
 * takes part so that every read stays inside the copy. When no lane has a
 * non-empty point the quad leaps to the nearest of the lanes' leap targets (and
 * of the runs not started yet): every point a lane skips lies in its empty cube.
 * Transparent samples (opacity 0 from the table) are composited with weight 0 as
 * well: the same C and T as march()'s skip. Counters are per lane as march()
 * counts them. */
typedef double sf_v4 __attribute__((vector_size(32)));
typedef long long sf_m4 __attribute__((vector_size(32)));
typedef int sf_i4 __attribute__((vector_size(16)));
#define V4(x) ((sf_v4){(x), (x), (x), (x)})
#define V4SEL(m, a, b) ((sf_v4)((((sf_m4)(a)) & (m)) | (((sf_m4)(b)) & ~(m))))
#define V4LANES(arr, f) ((sf_v4){(arr)[0] f, (arr)[1] f, (arr)[2] f, (arr)[3] f})

#if SF_HAVE_AVX2_FN
/* sf_cellq_value_gradient of four cells with AVX (lane j: corner offsets o[j],
 * weights lane j of F), transposed to lane vectors: V the four values, G the
 * gradients' components. One 4-lane double register a corner and the same
 * operations per lane (so the same bits). */
__attribute__((target("avx2"))) static inline void value_gradient4_avx(const float *vox, const ptrdiff_t o[4][8],
                                                                       const sf_v4 F[3], sf_v4 *V, sf_v4 G[3])
{
    __m256d res[4], FX = (__m256d)F[0], FY = (__m256d)F[1], FZ = (__m256d)F[2];
#define SF_LERP4(a, b, f) _mm256_add_pd((a), _mm256_mul_pd((f), _mm256_sub_pd((b), (a))))
#define SF_LANE(j)                                                                                                    \
    do {                                                                                                              \
        __m256d c[8];                                                                                                 \
        for (int m = 0; m < 8; m++)                                                                                   \
            c[m] = _mm256_cvtps_pd(_mm_loadu_ps(vox + o[j][m]));                                                      \
        __m256d fx = _mm256_permute4x64_pd(FX, 0x55 * (j)), fy = _mm256_permute4x64_pd(FY, 0x55 * (j)),              \
                fz = _mm256_permute4x64_pd(FZ, 0x55 * (j));                                                           \
        __m256d x00 = SF_LERP4(c[0], c[1], fx), x10 = SF_LERP4(c[2], c[3], fx), x01 = SF_LERP4(c[4], c[5], fx),      \
                x11 = SF_LERP4(c[6], c[7], fx);                                                                       \
        res[j] = SF_LERP4(SF_LERP4(x00, x10, fy), SF_LERP4(x01, x11, fy), fz);                                        \
    } while (0)
    SF_LANE(0);
    SF_LANE(1);
    SF_LANE(2);
    SF_LANE(3);
#undef SF_LANE
#undef SF_LERP4
    __m256d t0 = _mm256_unpacklo_pd(res[0], res[1]), t1 = _mm256_unpackhi_pd(res[0], res[1]);
    __m256d t2 = _mm256_unpacklo_pd(res[2], res[3]), t3 = _mm256_unpackhi_pd(res[2], res[3]);
    *V = (sf_v4)_mm256_permute2f128_pd(t0, t2, 0x20);
    G[0] = (sf_v4)_mm256_permute2f128_pd(t1, t3, 0x20);
    G[1] = (sf_v4)_mm256_permute2f128_pd(t0, t2, 0x31);
    G[2] = (sf_v4)_mm256_permute2f128_pd(t1, t3, 0x31);
}
#else
static inline void value_gradient4_avx(const float *vox, const ptrdiff_t o[4][8], const sf_v4 F[3], sf_v4 *V,
                                       sf_v4 G[3])
{
    (void)vox, (void)o, (void)F, (void)V, (void)G; /* never called: no AVX2 build here */
}
#endif

/* The quad's rays as lane vectors: origins and directions in voxels, and for
 * shading the view direction, light and half vectors. */
typedef struct {
    sf_v4 OV[3], DV[3], D[3], L[3], H[3], HN;
    sf_m4 SPON; /* lanes with a specular term */
    int ipow;   /* the renderer's shininess: the same in every lane */
} quad_rays;

static inline __attribute__((always_inline)) void quad_rays_make(const sf_shade_params *sp, const ray_span rs[4],
                                                                 quad_rays *q)
{
    sf_shade_ray sr[4];
    for (int j = 0; j < 4; j++)
        sf_shade_ray_init(sp, rs[j].d, &sr[j]);
    for (int a = 0; a < 3; a++) {
        q->OV[a] = (sf_v4){rs[0].ov[a], rs[1].ov[a], rs[2].ov[a], rs[3].ov[a]};
        q->DV[a] = (sf_v4){rs[0].dv[a], rs[1].dv[a], rs[2].dv[a], rs[3].dv[a]};
        q->D[a] = (sf_v4){rs[0].d[a], rs[1].d[a], rs[2].d[a], rs[3].d[a]};
        q->L[a] = (sf_v4){sr[0].l[a], sr[1].l[a], sr[2].l[a], sr[3].l[a]};
        q->H[a] = (sf_v4){sr[0].h[a], sr[1].h[a], sr[2].h[a], sr[3].h[a]};
    }
    q->HN = (sf_v4){sr[0].hn, sr[1].hn, sr[2].hn, sr[3].hn};
    q->ipow = sr[0].ipow;
    const sf_m4 NONE = {0, 0, 0, 0};
    q->SPON = sp->ks > 0.0 ? (sf_m4)(q->HN > V4(0.0)) : NONE;
}

/* The first start of a lane's run after k (LLONG_MAX: none). */
static inline __attribute__((always_inline)) long long quad_next_start(long long k, const long long k0[4],
                                                                       unsigned done)
{
    long long kn = LLONG_MAX;
    for (int j = 0; j < 4; j++)
        if (!(done >> j & 1) && k0[j] > k && k0[j] < kn)
            kn = k0[j];
    return kn;
}

/* The lanes' cells at t (a lane not taking part, not in ACT, reads the first one's,
 * ref): the weights F, the cell coordinates ci, the bricks and, per lane, the eight
 * corner offsets in sf_cellq_offsets' order. */
static inline __attribute__((always_inline)) void quad_cells(const sf_cell_ent *const cell[3], const quad_rays *q,
                                                             double t, sf_m4 ACT, int ref, sf_v4 F[3],
                                                             int ci[3][4], size_t brick[4], ptrdiff_t o[4][8])
{
    sf_i4 c[3];
    for (int a = 0; a < 3; a++) {
        sf_v4 P = q->OV[a] + V4(t) * q->DV[a];
        P = V4SEL(ACT, P, V4(P[ref]));
        c[a] = __builtin_convertvector(P, sf_i4); /* floor: p >= 0 */
        F[a] = P - __builtin_convertvector(c[a], sf_v4);
    }
    for (int a = 0; a < 3; a++)
        memcpy(ci[a], &c[a], sizeof ci[a]);
    for (int j = 0; j < 4; j++) {
        const sf_cell_ent *ex = cell[0] + ci[0][j], *ey = cell[1] + ci[1][j], *ez = cell[2] + ci[2][j];
        brick[j] = (size_t)(ex->brick + ey->brick + ez->brick);
        ptrdiff_t x0 = ex->o0, x1 = x0 + ex->d1, y0 = ey->o0, y1 = y0 + ey->d1, z0 = ez->o0, z1 = z0 + ez->d1;
        o[j][0] = x0 + y0 + z0;
        o[j][1] = x1 + y0 + z0;
        o[j][2] = x0 + y1 + z0;
        o[j][3] = x1 + y1 + z0;
        o[j][4] = x0 + y0 + z1;
        o[j][5] = x1 + y0 + z1;
        o[j][6] = x0 + y1 + z1;
        o[j][7] = x1 + y1 + z1;
    }
}

/* Every lane taking part (am) is in an empty brick: the leap to the nearest of the
 * lanes' leap targets and of the runs not started yet. Lanes whose rest of the run
 * is empty join *done; the result is the next k (LLONG_MAX: none). */
static inline __attribute__((always_inline)) long long quad_leap(const sf_renderer *r, const sf_block_data *b,
                                                                 const ray_span rs[4], const int ci[3][4],
                                                                 const size_t brick[4], long long k, unsigned am,
                                                                 const long long k0[4], const long long k1[4],
                                                                 unsigned *done)
{
    const double tb = rs[0].tb, step = rs[0].step;
    long long kn = LLONG_MAX;
    for (int j = 0; j < 4; j++) {
        if (am >> j & 1) {
            int cj[3] = {ci[0][j], ci[1][j], ci[2][j]};
            double te = brick_exit(b, cj, brick[j], rs[j].ov, rs[j].dv, rs[j].idv, r->test_skip_extra);
            double u = (te - tb) / step - 1e-6;
            if (!(u < (double)k1[j])) { /* the rest of the run is empty */
                *done |= 1u << j;
                continue;
            }
            double kk = -fast_floor(-u); /* ceil */
            long long kt = kk > (double)(k + 1) ? (long long)kk : k + 1;
            kn = kt < kn ? kt : kn;
        } else if (!(*done >> j & 1) && k0[j] > k && k0[j] < kn) {
            kn = k0[j];
        }
    }
    return kn;
}

/* The value and the gradient of the four cells (sf_cellq_value_gradient's bits). */
static inline __attribute__((always_inline)) void quad_value_gradient(const sf_block_data *b, const ptrdiff_t o[4][8],
                                                                      const sf_v4 F[3], sf_v4 *V, sf_v4 G[3],
                                                                      const int avx)
{
    if (avx) {
        value_gradient4_avx(b->vox, o, F, V, G);
        return;
    }
    double vg[4][4];
    for (int j = 0; j < 4; j++) {
        sf_cellq q;
        for (int a = 0; a < 3; a++)
            q.f[a] = F[a][j];
        q.o[0][0] = o[j][0]; /* so that sf_cellq_offsets gives o[j] back */
        q.o[0][1] = o[j][1];
        q.o[1][0] = 0;
        q.o[1][1] = o[j][2] - o[j][0];
        q.o[2][0] = 0;
        q.o[2][1] = o[j][4] - o[j][0];
        sf_cellq_value_gradient(b, &q, vg[j]);
    }
    *V = (sf_v4){vg[0][0], vg[1][0], vg[2][0], vg[3][0]};
    for (int a = 0; a < 3; a++)
        G[a] = (sf_v4){vg[0][a + 1], vg[1][a + 1], vg[2][a + 1], vg[3][a + 1]};
}

/* The trilinear value of the four cells. */
static inline __attribute__((always_inline)) void quad_value(const float *vox, const ptrdiff_t o[4][8],
                                                             const sf_v4 F[3], sf_v4 *V)
{
#define CORNER(m) ((sf_v4){vox[o[0][m]], vox[o[1][m]], vox[o[2][m]], vox[o[3][m]]})
    sf_v4 c0 = CORNER(0), c1 = CORNER(1), c2 = CORNER(2), c3 = CORNER(3), c4 = CORNER(4), c5 = CORNER(5),
          c6 = CORNER(6), c7 = CORNER(7);
#undef CORNER
    sf_v4 x00 = c0 + F[0] * (c1 - c0), x10 = c2 + F[0] * (c3 - c2);
    sf_v4 x01 = c4 + F[0] * (c5 - c4), x11 = c6 + F[0] * (c7 - c6);
    sf_v4 y0 = x00 + F[1] * (x10 - x00), y1 = x01 + F[1] * (x11 - x01);
    *V = y0 + F[2] * (y1 - y0);
}

/* Classification: lut_classify's entry and weight, both entries read; the opacity
 * *A and colour R of the live lanes (0 elsewhere). */
static inline __attribute__((always_inline)) void quad_classify(const sf_tf_lut *lut, sf_v4 V, sf_m4 LIVE, sf_v4 *A,
                                                                sf_v4 R[3])
{
    const double d0 = lut->d0, scale = lut->scale, top = (double)(lut->n - 1);
    sf_v4 X = (V - V4(d0)) * V4(scale);
    /* per lane as sf_lut_index: inside (0, n-1) entry floor(x) and weight x - floor(x);
     * at or below 0 (and NaN) entry 0, at or above n-1 entry n-1, weight 0 */
    const sf_m4 IN = (X > V4(0.0)) & (X < V4(top)), HI = X >= V4(top);
    const sf_v4 XI = V4SEL(IN, X, V4(0.0));
    const sf_i4 I = __builtin_convertvector(XI, sf_i4);
    const sf_v4 FR = V4SEL(IN, XI - __builtin_convertvector(I, sf_v4), V4(0.0));
    sf_v4 rgba[4];
    for (int j = 0; j < 4; j++) {
        size_t idx = (size_t)(IN[j] ? I[j] : HI[j] ? lut->n - 1 : 0);
        sf_v4 e0, e1; /* entries idx and idx+1, the four channels as one vector */
        memcpy(&e0, lut->rgba + 4 * idx, sizeof e0);
        memcpy(&e1, lut->rgba + 4 * idx + 4, sizeof e1);
        rgba[j] = e0 + V4(FR[j]) * (e1 - e0);
    }
    *A = V4SEL(LIVE, ((sf_v4){rgba[0][3], rgba[1][3], rgba[2][3], rgba[3][3]}), V4(0.0));
    for (int ch = 0; ch < 3; ch++)
        R[ch] = V4SEL(LIVE, ((sf_v4){rgba[0][ch], rgba[1][ch], rgba[2][ch], rgba[3][ch]}), V4(0.0));
}

/* sf_shade_sample, lane by lane in vectors: the colour R shaded with the gradient G. */
static inline __attribute__((always_inline)) void quad_shade(const quad_rays *q, const sf_shade_params *sp,
                                                             const sf_v4 G[3], sf_v4 R[3])
{
    sf_v4 GG = G[0] * G[0] + G[1] * G[1] + G[2] * G[2];
    sf_m4 HAS = GG > V4(0.0);
    sf_v4 GS = V4SEL(HAS, GG, V4(1.0));
    sf_v4 INV = V4(1.0) / (sf_v4){sqrt(GS[0]), sqrt(GS[1]), sqrt(GS[2]), sqrt(GS[3])};
    sf_v4 N[3] = {G[0] * INV, G[1] * INV, G[2] * INV};
    sf_m4 FLIP = N[0] * q->D[0] + N[1] * q->D[1] + N[2] * q->D[2] > V4(0.0); /* face the viewer */
    for (int a = 0; a < 3; a++)
        N[a] = V4SEL(FLIP, -N[a], N[a]);
    sf_v4 NDL = N[0] * q->L[0] + N[1] * q->L[1] + N[2] * q->L[2];
    sf_v4 LIT = V4SEL(HAS, V4(sp->ka) + V4(sp->kd) * V4SEL(NDL > V4(0.0), NDL, V4(0.0)), V4(sp->ka + sp->kd));
    sf_v4 NDH = (N[0] * q->H[0] + N[1] * q->H[1] + N[2] * q->H[2]) / V4SEL(q->SPON, q->HN, V4(1.0));
    sf_m4 SP = HAS & q->SPON & (NDH > V4(0.0));
    sf_v4 SPEC = V4(0.0);
    if (q->ipow >= 0) { /* sf_shade_powi's sequence */
        sf_v4 RR = V4(1.0), BB = NDH;
        for (int n = q->ipow; n; n >>= 1) {
            if (n & 1)
                RR = RR * BB;
            BB = BB * BB;
        }
        SPEC = V4SEL(SP, V4(sp->ks) * RR, V4(0.0));
    } else {
        for (int j = 0; j < 4; j++)
            SPEC[j] = SP[j] ? sp->ks * pow(NDH[j], sp->shininess) : 0.0;
    }
    for (int ch = 0; ch < 3; ch++) {
        sf_v4 v = R[ch] * LIT + SPEC;
        R[ch] = V4SEL(v < V4(1.0), V4SEL(v > V4(0.0), v, V4(0.0)), V4(1.0));
    }
}

/* The live lanes' results and their counts. */
static inline __attribute__((always_inline)) void quad_finish(const int alive[4], sf_v4 C0, sf_v4 C1, sf_v4 C2,
                                                              sf_v4 T, const long long ncls[4],
                                                              const long long k0[4], const long long stop[4],
                                                              double *out[4], sf_render_stats *st)
{
    for (int j = 0; j < 4; j++) {
        if (!alive[j])
            continue;
        out[j][0] = C0[j];
        out[j][1] = C1[j];
        out[j][2] = C2[j];
        out[j][3] = T[j];
        long long nsmp = stop[j] - k0[j] + 1;
        st->samples += nsmp;
        st->skipped += nsmp - ncls[j];
        st->classified += ncls[j];
    }
}

static inline __attribute__((always_inline)) void march_quad(const sf_renderer *r, const sf_block_data *b,
                                                             const ray_span rs[4], const int alive[4], double *out[4],
                                                             sf_render_stats *st, const int kind, const int avx)
{
    const double tb = rs[0].tb, step = rs[0].step, thr = r->o.et_threshold;
    const sf_cell_ent *const cell[3] = {b->cell[0] - b->clo[0], b->cell[1] - b->clo[1], b->cell[2] - b->clo[2]};
    const unsigned char *bempty = b->bempty;
    /* the lean kinds: with gradients exactly when shading (gradient opacity is generic) */
    const int skip = r->o.empty_skip, shading = kind == MARCH_VALUE_GRADIENT;
    const double alpha_exp = r->alpha_exp;
    quad_rays q;
    quad_rays_make(&r->shade, rs, &q);
    sf_v4 C0 = V4(0.0), C1 = V4(0.0), C2 = V4(0.0), T = V4(1.0);
    long long k0[4], k1[4], stop[4], k = LLONG_MAX, kend = LLONG_MIN;
    for (int j = 0; j < 4; j++) {
        k0[j] = rs[j].k0;
        k1[j] = rs[j].k1;
        stop[j] = k1[j];
        if (alive[j]) {
            k = k0[j] < k ? k0[j] : k;
            kend = k1[j] > kend ? k1[j] : kend;
        }
    }
    /* lane sets as bits (lane j = bit j), and as vector masks of -1 / 0 lanes */
    static const sf_m4 MASK[16] = {
        {0, 0, 0, 0},     {-1, 0, 0, 0},   {0, -1, 0, 0},   {-1, -1, 0, 0},  {0, 0, -1, 0},    {-1, 0, -1, 0},
        {0, -1, -1, 0},   {-1, -1, -1, 0}, {0, 0, 0, -1},   {-1, 0, 0, -1},  {0, -1, 0, -1},   {-1, -1, 0, -1},
        {0, 0, -1, -1},   {-1, 0, -1, -1}, {0, -1, -1, -1}, {-1, -1, -1, -1}};
    unsigned done = 0;
    long long ncls[4] = {0, 0, 0, 0};
    for (int j = 0; j < 4; j++)
        done |= alive[j] ? 0u : 1u << j;
    while (k <= kend) {
        unsigned am = 0;
        for (int j = 0; j < 4; j++)
            am |= (unsigned)(k >= k0[j] && k <= k1[j]) << j;
        am &= ~done;
        if (!am) { /* between runs: on to the next one that starts */
            long long kn = quad_next_start(k, k0, done);
            if (kn == LLONG_MAX)
                break;
            k = kn;
            continue;
        }
        sf_v4 F[3];
        int ci[3][4];
        size_t brick[4];
        ptrdiff_t o[4][8]; /* per lane: the eight corner offsets, sf_cellq_offsets' order */
        quad_cells(cell, &q, tb + (double)k * step, MASK[am], __builtin_ctz(am), F, ci, brick, o);
        unsigned lm = am;
        if (skip)
            for (int j = 0; j < 4; j++)
                lm &= ~((unsigned)bempty[brick[j]] << j);
        const sf_m4 LIVE = MASK[lm];
        if (!lm) { /* every lane taking part is in an empty brick: leap */
            st->skipped += r->test_leap_count;
            long long kn = quad_leap(r, b, rs, (const int(*)[4])ci, brick, k, am, k0, k1, &done);
            if (kn == LLONG_MAX)
                break;
            k = kn;
            continue;
        }
        /* reconstruction */
        sf_v4 V, A, R[3], G[3] = {V4(0.0), V4(0.0), V4(0.0)};
        if (kind == MARCH_VALUE_GRADIENT)
            quad_value_gradient(b, (const ptrdiff_t(*)[8])o, F, &V, G, avx);
        else
            quad_value(b->vox, (const ptrdiff_t(*)[8])o, F, &V);
        quad_classify(&r->lut, V, LIVE, &A, R);
        if (alpha_exp != 1.0) /* a' = 1 - (1-a)^(step/step0) */
            for (int j = 0; j < 4; j++)
                if (A[j] > 0.0)
                    A[j] = A[j] >= 1.0 ? 1.0 : -expm1(alpha_exp * log1p(-A[j]));
        if (shading)
            quad_shade(&q, &r->shade, G, R);
        /* compositing, eqs. 4 and 5 */
        sf_v4 W = T * A;
        C0 += W * R[0];
        C1 += W * R[1];
        C2 += W * R[2];
        T = T * (V4(1.0) - A);
        for (int j = 0; j < 4; j++)
            if (lm >> j & 1) {
                ncls[j]++;
                if (T[j] < thr) {
                    stop[j] = k;
                    st->terminated++;
                    done |= 1u << j;
                }
            }
        k++;
    }
    quad_finish(alive, C0, C1, C2, T, ncls, k0, stop, out, st);
}

/* Compiled twice where the compiler and the C library can pick a clone at load
 * time: for AVX2 (the 4-lane double vectors in one register) and for the
 * baseline. No FMA in either (and no contraction: the C standard mode), so both
 * give the same bits. */
#if SF_HAVE_AVX2_FN
#define SF_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define SF_CLONES
#endif

SF_CLONES
void sf_cast_ray(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, double out[4],
                 sf_render_stats *st)
{
    out[0] = out[1] = out[2] = 0.0;
    out[3] = 1.0; /* volume: T = 1; Z mode: Z = 1 (no hit) */
    ray_span rs;
    if (!ray_begin(r, b, v, x, y, &rs, st))
        return;
    if (r->o.mode == SF_MODE_Z) {
        cast_iso(r, b, v, &rs, out, st);
        return;
    }
    if (ray_narrow(b, v, &rs))
        march_any(r, b, &rs, out, st, march_kind(r, b));
}

/* The quad march built twice: for AVX2 (its value-and-gradient reads with AVX
 * intrinsics) and for the baseline; sf_cast_quad picks one at run time. */
static inline __attribute__((always_inline)) void quad_march(const sf_renderer *r, const sf_block_data *b,
                                                             const ray_span rs[4], const int alive[4],
                                                             double *out[4], sf_render_stats *st, int kind,
                                                             const int avx)
{
    if (kind == MARCH_VALUE_GRADIENT)
        march_quad(r, b, rs, alive, out, st, MARCH_VALUE_GRADIENT, avx);
    else
        march_quad(r, b, rs, alive, out, st, MARCH_VALUE, avx);
}

static void quad_base(const sf_renderer *r, const sf_block_data *b, const ray_span rs[4], const int alive[4],
                      double *out[4], sf_render_stats *st, int kind)
{
    quad_march(r, b, rs, alive, out, st, kind, 0);
}

#if SF_HAVE_AVX2_FN
__attribute__((target("avx2"))) static void quad_avx2(const sf_renderer *r, const sf_block_data *b,
                                                      const ray_span rs[4], const int alive[4], double *out[4],
                                                      sf_render_stats *st, int kind)
{
    quad_march(r, b, rs, alive, out, st, kind, 1);
}
#endif

void sf_cast_quad(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, int nx, int ny,
                  double *out[4], sf_render_stats *st)
{
    int kind = march_kind(r, b);
    if (r->o.mode == SF_MODE_Z || kind == MARCH_GENERIC) {
        for (int j = 0; j < 4; j++)
            if (j % 2 < nx && j / 2 < ny)
                sf_cast_ray(r, b, v, x + j % 2, y + j / 2, out[j], st);
        return;
    }
    ray_span rs[4];
    int alive[4], any = 0;
    for (int j = 0; j < 4; j++) {
        alive[j] = 0;
        if (!(j % 2 < nx && j / 2 < ny))
            continue;
        out[j][0] = out[j][1] = out[j][2] = 0.0;
        out[j][3] = 1.0;
        alive[j] = ray_begin(r, b, v, x + j % 2, y + j / 2, &rs[j], st) && ray_narrow(b, v, &rs[j]);
        any |= alive[j];
    }
    if (!any)
        return;
    for (int j = 0; j < 4; j++) /* lanes without a run still read valid (unused) values */
        if (!alive[j])
            for (int i = 0; i < 4; i++)
                if (alive[i]) {
                    rs[j] = rs[i];
                    break;
                }
#if SF_HAVE_AVX2_FN
    if (r->simd_avx2) {
        quad_avx2(r, b, rs, alive, out, st, kind);
        return;
    }
#endif
    quad_base(r, b, rs, alive, out, st, kind);
}

int sf_cpu_avx2(void)
{
#if SF_HAVE_AVX2_FN
    return __builtin_cpu_supports("avx2") != 0;
#else
    return 0;
#endif
}
