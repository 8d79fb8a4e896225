/* sf_sample.h — reconstruction inside a block's copy: nearest and trilinear
 * interpolation of the value, and central-difference gradients (paper eq. 3)
 * interpolated trilinearly. Inline because the ray caster calls them per sample.
 *
 * Positions are GLOBAL voxel coordinates inside [0, N-1]; indices are clamped to
 * the volume's edge (not the block's), then offset into the copy, so a block and
 * the single-block render compute bit-identical values: floor(p) and p - floor(p)
 * are exact, and nothing depends on where the copy starts. (floor is (int)p: p is
 * never negative here, and the cast avoids a libm call on baseline x86-64.)
 *
 * Gradients: central differences at the voxels (block.c computes them into the
 * copy, see make_gradients there), interpolated trilinearly to the sample.
 */
#ifndef SF_SAMPLE_H
#define SF_SAMPLE_H

#include <math.h>
#include <stddef.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "render_internal.h"

/* One sample position's cell: the interpolation weights, and for each axis the
 * copy offsets of indices i0 = floor(p) and i1 = i0 + 1 (clamped at N-1). */
typedef struct sf_cellq {
    double f[3];
    ptrdiff_t o[3][2];
} sf_cellq;

/* The cell of p from the cells' entries (global index i[a] = floor(p[a])). */
static inline void sf_cellq_from(const sf_cell_ent *const e[3], const int i[3], const double p[3], sf_cellq *q)
{
    for (int a = 0; a < 3; a++) {
        q->f[a] = p[a] - (double)i[a];
        q->o[a][0] = e[a]->o0;
        q->o[a][1] = e[a]->o0 + e[a]->d1;
    }
}

static inline void sf_cellq_make(const sf_block_data *b, const int dims[3], const double p[3], sf_cellq *q)
{
    (void)dims; /* the entries' i1 is already clamped at the volume's edge */
    int i[3];
    const sf_cell_ent *e[3];
    for (int a = 0; a < 3; a++) {
        i[a] = (int)p[a];
        e[a] = b->cell[a] + (i[a] - b->clo[a]);
    }
    sf_cellq_from(e, i, p, q);
}

static inline double sf_lerp(double a, double b, double f) { return a + f * (b - a); }

static inline double sf_trilerp(const double c[8], const double f[3])
{
    double x00 = sf_lerp(c[0], c[1], f[0]), x10 = sf_lerp(c[2], c[3], f[0]);
    double x01 = sf_lerp(c[4], c[5], f[0]), x11 = sf_lerp(c[6], c[7], f[0]);
    return sf_lerp(sf_lerp(x00, x10, f[1]), sf_lerp(x01, x11, f[1]), f[2]);
}

/* The eight corner offsets, order x fastest: k = ix + 2*iy + 4*iz. */
static inline void sf_cellq_offsets(const sf_cellq *q, ptrdiff_t c[8])
{
    ptrdiff_t x0 = q->o[0][0], x1 = q->o[0][1], y0 = q->o[1][0], y1 = q->o[1][1], z0 = q->o[2][0], z1 = q->o[2][1];
    c[0] = x0 + y0 + z0;
    c[1] = x1 + y0 + z0;
    c[2] = x0 + y1 + z0;
    c[3] = x1 + y1 + z0;
    c[4] = x0 + y0 + z1;
    c[5] = x1 + y0 + z1;
    c[6] = x0 + y1 + z1;
    c[7] = x1 + y1 + z1;
}

/* The eight corner values. */
static inline void sf_cellq_corners(const sf_block_data *b, const sf_cellq *q, double c[8])
{
    ptrdiff_t o[8];
    sf_cellq_offsets(q, o);
    for (int k = 0; k < 8; k++)
        c[k] = b->vox[o[k]];
}

static inline double sf_cellq_value(const sf_block_data *b, const sf_cellq *q)
{
    double c[8];
    sf_cellq_corners(b, q, c);
    return sf_trilerp(c, q->f);
}

/* Gradient at the sample: the corners' central differences (stored with the
 * voxels, block.c) interpolated trilinearly. Only for a copy with vstride 4. */
static inline void sf_cellq_gradient(const sf_block_data *b, const sf_cellq *q, double g[3])
{
    ptrdiff_t o[8];
    sf_cellq_offsets(q, o);
    double gx[8], gy[8], gz[8];
    for (int k = 0; k < 8; k++) {
        const float *v = b->vox + o[k];
        gx[k] = v[1];
        gy[k] = v[2];
        gz[k] = v[3];
    }
    g[0] = sf_trilerp(gx, q->f);
    g[1] = sf_trilerp(gy, q->f);
    g[2] = sf_trilerp(gz, q->f);
}

/* The value from a copy's voxel array (sf_cellq_value without the corner array). */
static inline double sf_cellq_value_at(const float *v, const sf_cellq *q)
{
    ptrdiff_t x0 = q->o[0][0], x1 = q->o[0][1], a00 = q->o[1][0] + q->o[2][0], a10 = q->o[1][1] + q->o[2][0],
              a01 = q->o[1][0] + q->o[2][1], a11 = q->o[1][1] + q->o[2][1];
    double c[8] = {v[x0 + a00], v[x1 + a00], v[x0 + a10], v[x1 + a10],
                   v[x0 + a01], v[x1 + a01], v[x0 + a11], v[x1 + a11]};
    return sf_trilerp(c, q->f);
}

/* The value and the gradient at once, for a copy with vstride 4: each corner's
 * (value, gx, gy, gz) is one 16-byte load, and the trilinear weights apply to the
 * four lanes together. Each lane is the same sequence of operations as
 * sf_trilerp (IEEE double, no contraction: the C standard mode), so lane 0 equals
 * sf_cellq_value and lanes 1..3 sf_cellq_gradient bit for bit. */
#if defined(__SSE2__)
/* x86-64: the four lanes as two SSE2 pairs (value, gx) and (gy, gz); in a file
 * compiled for AVX the compiler may fuse them. */
static inline void sf_cellq_value_gradient(const sf_block_data *b, const sf_cellq *q, double out[4])
{
    ptrdiff_t o[8];
    sf_cellq_offsets(q, o);
    __m128d lo[8], hi[8];
    for (int k = 0; k < 8; k++) {
        __m128 x = _mm_loadu_ps(b->vox + o[k]);
        lo[k] = _mm_cvtps_pd(x);
        hi[k] = _mm_cvtps_pd(_mm_movehl_ps(x, x));
    }
    __m128d fx = _mm_set1_pd(q->f[0]), fy = _mm_set1_pd(q->f[1]), fz = _mm_set1_pd(q->f[2]);
#define SF_LERP2(a, b, f) _mm_add_pd((a), _mm_mul_pd((f), _mm_sub_pd((b), (a))))
    __m128d r[2];
    for (int h = 0; h < 2; h++) {
        const __m128d *c = h ? hi : lo;
        __m128d x00 = SF_LERP2(c[0], c[1], fx), x10 = SF_LERP2(c[2], c[3], fx), x01 = SF_LERP2(c[4], c[5], fx),
                x11 = SF_LERP2(c[6], c[7], fx);
        r[h] = SF_LERP2(SF_LERP2(x00, x10, fy), SF_LERP2(x01, x11, fy), fz);
    }
#undef SF_LERP2
    _mm_storeu_pd(out, r[0]);
    _mm_storeu_pd(out + 2, r[1]);
}
#else
static inline void sf_cellq_value_gradient(const sf_block_data *b, const sf_cellq *q, double out[4])
{
    double c[4][8];
    ptrdiff_t o[8];
    sf_cellq_offsets(q, o);
    for (int k = 0; k < 8; k++)
        for (int l = 0; l < 4; l++)
            c[l][k] = b->vox[o[k] + l];
    for (int l = 0; l < 4; l++)
        out[l] = sf_trilerp(c[l], q->f);
}
#endif

/* Nearest voxel: round half up, clamped at the volume edge. */
static inline const float *sf_nearest_ptr(const sf_block_data *b, const int dims[3], const double p[3], int idx[3])
{
    for (int a = 0; a < 3; a++) {
        int i = (int)(p[a] + 0.5);
        idx[a] = i < dims[a] ? i : dims[a] - 1;
    }
    return b->vox + b->off[0][idx[0] - b->clo[0]] + b->off[1][idx[1] - b->clo[1]] + b->off[2][idx[2] - b->clo[2]];
}

static inline double sf_sample_nearest(const sf_block_data *b, const int dims[3], const double p[3])
{
    int idx[3];
    return *sf_nearest_ptr(b, dims, p, idx);
}

/* Gradient at the nearest voxel (nearest mode). */
static inline void sf_nearest_gradient(const sf_block_data *b, const int dims[3], const double p[3], double g[3])
{
    int idx[3];
    const float *v = sf_nearest_ptr(b, dims, p, idx);
    g[0] = v[1];
    g[1] = v[2];
    g[2] = v[3];
}

/* Convenience forms for tests and tools. */
static inline double sf_sample_trilinear(const sf_block_data *b, const int dims[3], const double p[3])
{
    sf_cellq q;
    sf_cellq_make(b, dims, p, &q);
    return sf_cellq_value(b, &q);
}

static inline void sf_sample_gradient(const sf_block_data *b, const int dims[3], const double p[3], double g[3])
{
    sf_cellq q;
    sf_cellq_make(b, dims, p, &q);
    sf_cellq_gradient(b, &q, g);
}

/* inv_sp[a][d] = 1 / (d * spacing[a]) for d = 1, 2; 0 for d = 0 (a one-voxel axis). */
static inline void sf_inv_spacing(const double sp[3], double inv_sp[3][3])
{
    for (int a = 0; a < 3; a++) {
        inv_sp[a][0] = 0.0;
        inv_sp[a][1] = 1.0 / sp[a];
        inv_sp[a][2] = 1.0 / (2.0 * sp[a]);
    }
}

#endif
