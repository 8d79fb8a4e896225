/* sf_sample.h — reconstruction inside a block's copy: nearest and trilinear
 * interpolation of the value, and central-difference gradients (paper eq. 3)
 * interpolated trilinearly. Inline because the ray caster calls them per sample.
 *
 * Positions are GLOBAL voxel coordinates inside [0, N-1]; indices are clamped to
 * the volume's edge (not the block's), then offset into the copy, so a block and
 * the single-block render compute bit-identical values: floor() and p - floor(p)
 * are exact, and nothing depends on where the copy starts.
 */
#ifndef SF_SAMPLE_H
#define SF_SAMPLE_H

#include <math.h>

#include "render_internal.h"

static inline float sf_bd_at(const sf_block_data *b, int x, int y, int z)
{
    return b->vox[(size_t)(x - b->clo[0]) + (size_t)(y - b->clo[1]) * b->sy + (size_t)(z - b->clo[2]) * b->sz];
}

/* Corner cells of position p: i0 = floor(p), i1 = i0+1 clipped at N-1, f = p - i0. */
static inline void sf_cell(const double p[3], const int dims[3], int i0[3], int i1[3], double f[3])
{
    for (int a = 0; a < 3; a++) {
        double fl = floor(p[a]);
        i0[a] = (int)fl;
        f[a] = p[a] - fl;
        i1[a] = i0[a] + 1 < dims[a] ? i0[a] + 1 : dims[a] - 1;
    }
}

static inline double sf_lerp(double a, double b, double f) { return a + f * (b - a); }

static inline double sf_trilerp(const double c[8], const double f[3])
{
    double x00 = sf_lerp(c[0], c[1], f[0]), x10 = sf_lerp(c[2], c[3], f[0]);
    double x01 = sf_lerp(c[4], c[5], f[0]), x11 = sf_lerp(c[6], c[7], f[0]);
    return sf_lerp(sf_lerp(x00, x10, f[1]), sf_lerp(x01, x11, f[1]), f[2]);
}

/* The eight corner values, order x fastest: c[ix + 2*iy + 4*iz]. */
static inline void sf_corners(const sf_block_data *b, const int i0[3], const int i1[3], double c[8])
{
    for (int k = 0; k < 8; k++)
        c[k] = sf_bd_at(b, (k & 1) ? i1[0] : i0[0], (k & 2) ? i1[1] : i0[1], (k & 4) ? i1[2] : i0[2]);
}

static inline double sf_sample_nearest(const sf_block_data *b, const int dims[3], const double p[3])
{
    int i[3];
    for (int a = 0; a < 3; a++) {
        i[a] = (int)floor(p[a] + 0.5);
        i[a] = i[a] < dims[a] ? i[a] : dims[a] - 1;
    }
    return sf_bd_at(b, i[0], i[1], i[2]);
}

static inline double sf_sample_trilinear(const sf_block_data *b, const int dims[3], const double p[3])
{
    int i0[3], i1[3];
    double f[3], c[8];
    sf_cell(p, dims, i0, i1, f);
    sf_corners(b, i0, i1, c);
    return sf_trilerp(c, f);
}

/* Central difference at voxel (x,y,z), world units: (v[i+1] - v[i-1]) / (2 h),
 * one-sided at the volume edge (the neighbour index clamps and the divisor is the
 * true distance), zero along an axis of one voxel. Exact for a linear field. */
static inline void sf_grad_voxel(const sf_block_data *b, const int dims[3], const double sp[3], int x, int y, int z,
                                 double g[3])
{
    int q[3] = {x, y, z};
    for (int a = 0; a < 3; a++) {
        int lo = q[a] > 0 ? q[a] - 1 : 0, hi = q[a] + 1 < dims[a] ? q[a] + 1 : dims[a] - 1;
        if (hi == lo) {
            g[a] = 0.0;
            continue;
        }
        int ql[3] = {x, y, z}, qh[3] = {x, y, z};
        ql[a] = lo;
        qh[a] = hi;
        g[a] = ((double)sf_bd_at(b, qh[0], qh[1], qh[2]) - (double)sf_bd_at(b, ql[0], ql[1], ql[2])) /
               ((double)(hi - lo) * sp[a]);
    }
}

/* Gradient at p: central differences at the 8 corner voxels, interpolated
 * trilinearly (nearest mode takes the nearest voxel's). */
static inline void sf_sample_gradient(const sf_block_data *b, const int dims[3], const double sp[3], const double p[3],
                                      int nearest, double g[3])
{
    if (nearest) {
        int i[3];
        for (int a = 0; a < 3; a++) {
            i[a] = (int)floor(p[a] + 0.5);
            i[a] = i[a] < dims[a] ? i[a] : dims[a] - 1;
        }
        sf_grad_voxel(b, dims, sp, i[0], i[1], i[2], g);
        return;
    }
    int i0[3], i1[3];
    double f[3], gx[8], gy[8], gz[8];
    sf_cell(p, dims, i0, i1, f);
    for (int k = 0; k < 8; k++) {
        double gk[3];
        sf_grad_voxel(b, dims, sp, (k & 1) ? i1[0] : i0[0], (k & 2) ? i1[1] : i0[1], (k & 4) ? i1[2] : i0[2], gk);
        gx[k] = gk[0];
        gy[k] = gk[1];
        gz[k] = gk[2];
    }
    g[0] = sf_trilerp(gx, f);
    g[1] = sf_trilerp(gy, f);
    g[2] = sf_trilerp(gz, f);
}

#endif
