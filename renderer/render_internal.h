/* render_internal.h — what the ray caster's files share and nothing else sees:
 * the classification tables, a block's copy of its voxels, the renderer context
 * and the per-ray set-up. The public API is sf_render.h.
 */
#ifndef SF_RENDER_INTERNAL_H
#define SF_RENDER_INTERNAL_H

#include <math.h>
#include <pthread.h>
#include <stddef.h>

#include "sf_render.h"
#include "sf_shade.h"

/* Classification tables sampled from the piecewise-linear transfer function over
 * [d0, d1] (the span of all control points); a lookup interpolates linearly
 * between neighbouring entries, so a value range [lo, hi] touches entries
 * floor(x(lo)) .. floor(x(hi))+1 only — which makes the zero-opacity test of a
 * brick exact. Entries are double: a float table would limit every opacity to
 * 6e-8 relative, one LSB at W = 24, and the ground truth must be finer than that. */
typedef struct sf_tf_lut {
    int n;
    double d0, d1, scale;   /* x = (v - d0) * scale, scale = (n-1)/(d1-d0) */
    double *rgba;           /* (n+1) * 4: r, g, b, opacity (uncorrected, per step0);
                               entry n repeats entry n-1, so a lookup may always
                               read entries i and i+1 */
    int *nonzero;           /* n+1 prefix counts of entries with opacity > 0 */
    float *frgba;           /* the same entries rounded to float (precision single) */
    float d0f, scalef;      /* d0 and scale rounded to float (precision single) */
    float zero_below_f;     /* precision single: a float index x < this reads only entries
                               of opacity 0 (the transparent prefix of the table; -inf when
                               entry 0 is not transparent) */
} sf_tf_lut;

int sf_tf_lut_build(const sf_tf *tf, int n, sf_tf_lut *lut, sf_err *err);
void sf_tf_lut_free(sf_tf_lut *lut);
/* 1 when every value in [lo, hi] classifies to zero opacity. */
int sf_tf_lut_range_empty(const sf_tf_lut *lut, double lo, double hi);
/* The same test for precision single's lookup (x = (v - d0f) * scalef in float). A
 * single-precision renderer judges its bricks and blocks with it. */
int sf_tf_lut_range_empty_single(const sf_tf_lut *lut, float lo, float hi);

static inline void sf_lut_index(const sf_tf_lut *lut, double v, int *i, double *f)
{
    double x = (v - lut->d0) * lut->scale;
    if (!(x > 0.0)) { /* also NaN */
        *i = 0;
        *f = 0.0;
        return;
    }
    if (x >= (double)(lut->n - 1)) {
        *i = lut->n - 1;
        *f = 0.0;
        return;
    }
    *i = (int)x; /* x > 0: truncation is floor, without a libm call */
    *f = x - (double)*i;
}

static inline double sf_lut_alpha(const sf_tf_lut *lut, double v)
{
    int i;
    double f;
    sf_lut_index(lut, v, &i, &f);
    const double *e = lut->rgba + 4 * (size_t)i;
    if (f == 0.0)
        return e[3];
    return e[3] + f * (e[7] - e[3]);
}

static inline void sf_lut_rgba(const sf_tf_lut *lut, double v, double out[4])
{
    int i;
    double f;
    sf_lut_index(lut, v, &i, &f);
    const double *e = lut->rgba + 4 * (size_t)i;
    for (int c = 0; c < 4; c++)
        out[c] = f == 0.0 ? e[c] : e[c] + f * (e[c + 4] - e[c]);
}

#define SF_VOX_BRICK 4

/* What a sample needs to know about its cell's index i0 = floor(p) along one axis,
 * in one 16-byte entry: the copy offsets of i0 and i1 = min(i0 + 1, N-1), and the
 * cell's brick index part (brick index along the axis times the brick grid's
 * stride). */
typedef struct sf_cell_ent {
    ptrdiff_t o0;           /* offset of i0 */
    int d1;                 /* offset of i1 minus that of i0 */
    int brick;
} sf_cell_ent;

/* One block's own voxels plus ghosts, copied out of the volume, with per-brick
 * value ranges and their zero-opacity flags for this renderer's transfer function. */
typedef struct sf_block_data {
    int block;
    int lo[3], hi[3];       /* the block's half-open voxel box */
    int shi[3];             /* closed upper bound of sample positions: min(hi, N-1) */
    int nonempty_box;       /* lo <= shi on every axis (a block can hold no voxel) */
    double dlo[3], dhi[3], dtop[3]; /* lo, hi and N-1 as doubles, for the ownership test */
    int clo[3], cdims[3];   /* copy: global voxel of its first voxel, and its size */
    /* The copy is stored in bricks of SF_VOX_BRICK^3 voxels (cache locality for rays
     * in any direction); the layout is separable, so voxel (x,y,z) of the copy is
     * vox[off[0][x] + off[1][y] + off[2][z]] and the samplers never see bricks. */
    ptrdiff_t *off[3];
    float *vox;
    int vstride;            /* floats per voxel: 1 (value), or 4 (value, gradient x y z)
                               when the renderer needs gradients */
    int bsize;              /* brick edge */
    int bdims[3];
    unsigned char *bempty;  /* per brick: 1 = every sample in it has zero opacity */
    int *bx, *by, *bz;      /* per cell (from lo) along each axis: brick index part of
                               bempty (already times the brick strides), so the ray
                               loop never divides */
    int *bix[3];            /* per cell (from lo): its brick index along the axis */
    sf_cell_ent *cell[3];   /* per copy index (from clo) along each axis: sf_cell_ent;
                               the brick part is set for the block's own cells */
    unsigned char *bdist;   /* per brick: Chebyshev distance (in bricks, capped at 255) to
                               the nearest non-empty brick; 0 = non-empty. An empty brick at
                               distance d sits in a cube of 2d-1 bricks a side that are all
                               empty, which a ray may leap across in one jump */
    double fmin, fmax;      /* value range of the footprint of the whole block */
    int empty;              /* sf_render_block_is_empty */
    /* Precision single: the copy again, in bricks of the skipping bricks' cells (edge
     * bsize, aligned at lo) each stored with one more voxel a side (E = sedge
     * voxels an axis, x fastest, vstride floats a voxel), so the eight corners of any
     * cell of the brick sit at fixed displacements from its first corner and (x0, x1)
     * are adjacent. sbrick[brick] is the float offset of a brick's data, or -1 for a
     * brick with skipping on that is empty (never read: the emptiness test and the
     * base offset are one load). Voxels past the volume's edge hold the edge's value
     * (the clamp i1 = min(i0 + 1, N-1)). */
    float *svox;
    float *sval;            /* the values alone (vstride 1, offsets sbrick / vstride): the
                               same as svox without gradients */
    ptrdiff_t *sbrick;
    int sedge[3];           /* E per axis: min(bsize, the block's cells) + 1 */
} sf_block_data;

struct sf_renderer {
    const sf_volume *vol;
    int dims[3];            /* the full volume */
    double sp[3];
    double minsp;
    double inv_sp[3][3];    /* 1/(d*spacing) for the central differences (sf_sample.h) */
    sf_render_opts o;       /* auto values resolved */
    sf_tf tf;
    sf_tf_lut lut;
    double alpha_exp;       /* step / step0: opacity correction exponent */
    double gref_inv;        /* 1 / gradient_ref */
    double iso_rgb[3];      /* TF colour at the isovalue */
    sf_shade_params shade;
    int need_grad;
    int ghost_lo[3], ghost_hi[3];
    int nblocks;
    sf_block_data **bd;     /* per block, made on first use */
    pthread_mutex_t lock;   /* guards bd[] creation */
    sf_render_stats stats;
    double test_lattice_offset; /* tests only: with more than one block, shifts block
                                   b's lattice by (b+1) times this,
                                   the deliberately wrong variant of the decomposition test */
    int test_skip_extra;        /* tests only: leap this many bricks too far (wrong skipping) */
    int test_leap_count;        /* tests only: add this to `skipped` at every leap (a wrong
                                   count, the deliberately wrong variant of the counters' test) */
    int tile[2];                /* work items: tiles of this many pixels (x, y) */
    int single;                 /* precision single and a setting it covers: sf_cast_oct */
    int test_coarse_weights;    /* tests only: single precision with the trilinear weights
                                   rounded to 1/256 (a variant that breaks the error bound) */
    int simd_avx2;              /* the quad march's AVX2 build may run here: the CPU has AVX2
                                   and SF_RENDER_NO_AVX2 is not set in the environment (the
                                   baseline build gives the same bits; the switch is there to
                                   test it on any machine) */
};

/* Make (or return the cached) copy of block b. Thread-safe. */
int sf_block_data_get(sf_renderer *r, int block, sf_block_data **out, sf_err *err);
void sf_block_data_free(sf_block_data *b);

/* The camera resolved into an orthonormal frame and a pixel size. */
typedef struct sf_view {
    int perspective;
    int width, height;
    double eye[3], fwd[3], right[3], upv[3];
    double pix;             /* world (parallel) or tangent (perspective) units per pixel */
    double t_base;          /* lattice origin along each ray (see sf_render.h) */
    double znear, zfar;
} sf_view;

int sf_view_make(const sf_camera *c, const sf_renderer *r, sf_view *v, sf_err *err);
/* Ray through the centre of pixel (x, y): origin and unit direction, world. */
void sf_view_ray(const sf_view *v, int x, int y, double o[3], double d[3]);
/* Pixel rectangle covering the projection of a closed world box [a, b]; the
 * whole image when part of the box is not in front of a perspective eye. */
void sf_view_rect(const sf_view *v, const double a[3], const double b[3], int rect[4]);

/* One ray's owned run of lattice points [k0, k1] through a block, in voxel
 * coordinates (idv = 1/dv, 0 for an axis the ray does not move along). */
typedef struct sf_ray_span {
    double ov[3], dv[3], idv[3];
    double d[3]; /* unit direction, world */
    double tb, step;
    long long k0, k1;
} sf_ray_span;

/* The ray of pixel (x, y) against block b: its set-up and its owned run (raycast.c,
 * ray_begin and ray_narrow). 0: the block owns none of its lattice points. */
int sf_ray_span_make(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, sf_ray_span *rs,
                     sf_render_stats *st);
/* The narrowing alone, for a span set up as ray_begin sets it up. */
int sf_ray_span_narrow(const sf_block_data *b, const sf_view *v, sf_ray_span *rs);

/* floor() without the libm call (x may be negative; |x| < 2^62 here). */
static inline double sf_fast_floor(double x)
{
    double t = (double)(long long)x;
    return t > x ? t - 1.0 : t;
}

/* Ray parameter where the ray leaves the cube of empty bricks around the brick
 * holding cell c (the brick itself and every brick within bdist-1 of it, clipped to
 * the block; idv = 1/dv, 0 for an axis the ray does not move along). */
static inline double sf_brick_exit(const sf_block_data *b, const int c[3], size_t brick, const double ov[3],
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

/* Cast the ray of pixel (x, y) through block b; out gets the four lanes. */
void sf_cast_ray(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, double out[4],
                 sf_render_stats *st);

/* The same for the 2x2 quad of pixels (x, y) .. (x+nx-1, y+ny-1), nx, ny in 1..2:
 * out[j] is pixel (x + j % 2, y + j / 2); every ray gets the bits sf_cast_ray
 * gives it. */
/* 1 when the quad march's AVX2 build can run on this CPU. */
int sf_cpu_avx2(void);
void sf_cast_quad(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, int nx, int ny,
                  double *out[4], sf_render_stats *st);

/* Precision single (r->single): the 4x2 pixels (x, y) .. (x+nx-1, y+ny-1), nx in
 * 1..4, ny in 1..2, in 8 float lanes; out[j] is pixel (x + j % 4, y + j / 4). Each
 * ray's result depends on that ray alone (raycast_single.c). */
void sf_cast_oct(const sf_renderer *r, const sf_block_data *b, const sf_view *v, int x, int y, int nx, int ny,
                 double *out[8], sf_render_stats *st);
/* Make the single-precision copy of block b (svox, sbrick) from its copy. */
int sf_block_single_make(const sf_renderer *r, sf_block_data *b);

static inline void sf_render_stats_add(sf_render_stats *a, const sf_render_stats *b)
{
    a->rays += b->rays;
    a->samples += b->samples;
    a->classified += b->classified;
    a->skipped += b->skipped;
    a->terminated += b->terminated;
}

#endif
