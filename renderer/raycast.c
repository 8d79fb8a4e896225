/* raycast.c — one ray through one block: the sample lattice, classification,
 * shading, front-to-back compositing (paper eqs. 4, 5) with early termination and
 * empty-space skipping, and the isosurface first hit.
 *
 * Everything here is a function of (ray, lattice index k) and the block's copy, and
 * the copy is read at global voxel coordinates, so a sample has the same position
 * and value in every block decomposition (see sf_render.h, "global sample lattice").
 */
#include <math.h>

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

/* Ray parameter where the ray leaves the cube of empty bricks around the brick
 * holding cell c (the brick itself and every brick within bdist-1 of it, clipped to
 * the block; idv = 1/dv, 0 for an axis the ray does not move along). */
static inline double brick_exit(const sf_block_data *b, const int c[3], size_t brick, const double ov[3],
                                const double dv[3], const double idv[3], int extra)
{
    double te = INFINITY;
    int reach = b->bdist[brick] - 1 + extra, B = b->bsize;
    for (int a = 0; a < 3; a++) {
        if (dv[a] == 0.0)
            continue;
        int bi = b->bix[a][c[a] - b->lo[a]], plane;
        if (dv[a] > 0.0) {
            plane = b->lo[a] + (bi + reach + 1) * B;
            plane = plane < b->hi[a] ? plane : b->hi[a];
        } else {
            plane = b->lo[a] + (bi - reach) * B;
            plane = plane > b->lo[a] ? plane : b->lo[a];
        }
        double t = ((double)plane - ov[a]) * idv[a];
        te = t < te ? t : te;
    }
    return te;
}

/* floor() without the libm call (x may be negative; |x| < 2^62 here). */
static inline double fast_floor(double x)
{
    double t = (double)(long long)x;
    return t > x ? t - 1.0 : t;
}

/* One ray's owned run of lattice points [k0, k1] through a block, in voxel
 * coordinates (idv = 1/dv, 0 for an axis the ray does not move along). */
typedef struct ray_span {
    double ov[3], dv[3], idv[3];
    double d[3]; /* unit direction, world */
    double tb, step;
    long long k0, k1;
} ray_span;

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

/* Compiled twice where the compiler and the C library can pick a clone at load
 * time: for AVX2 (the 4-lane double vectors in one register) and for the
 * baseline. No FMA in either (and no contraction: the C standard mode), so both
 * give the same bits. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && defined(__linux__)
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
    if (r->o.mode == SF_RENDER_ISO) {
        cast_iso(r, b, v, &rs, out, st);
        return;
    }
    if (ray_narrow(b, v, &rs))
        march_any(r, b, &rs, out, st, march_kind(r, b));
}
