/* sf_render.h — the ray caster's public API (docs/renderer.md).
 *
 * Turns a volume into one float semiframe per k-d block (DESIGN.md "The renderer"):
 * Levoy-style ray casting, classification by lookup tables built from
 * piecewise-linear control points, trilinear (or nearest) reconstruction,
 * central-difference gradients (paper eq. 3), Blinn-Phong shading, optional
 * gradient-magnitude opacity modulation, opacity correction for the step size,
 * front-to-back compositing (paper eqs. 4, 5) with early termination, empty-space
 * skipping by per-brick min/max, and an isosurface mode for the chip's Z mode.
 *
 * Coordinates. Voxel (i,j,k) sits at voxel coordinate (i,j,k); world position =
 * voxel coordinate * spacing (no origin offset). The camera lives in world
 * coordinates. Samples exist only inside the volume's data hull [0, N-1] per axis
 * (where trilinear reconstruction needs no extrapolation); a sample belongs to the
 * block whose half-open voxel box [lo, hi) contains it, so every sample belongs to
 * exactly one block.
 *
 * The global sample lattice. Ray (x, y) samples at t_k = t_base + k*step (world
 * units along the unit ray direction, k any integer), where t_base does not depend
 * on the block: parallel projection, t_base = depth of the plane through the
 * volume centre perpendicular to the view; perspective, t_base = distance from the
 * eye to the volume centre (samples on spheres around the eye, t_k > 0 only). The
 * position of sample k is computed by one formula from (ray, k), so the single-block
 * render and every block see bit-identical sample positions and values; the float
 * composite of the blocks over the k-d tree equals the single-block render up to
 * the rounding of the composite itself.
 *
 * Blocks read only their own voxels plus ghost layers (sf_render_ghost()), copied
 * out of the volume when the block is first rendered; the volume passed in may
 * itself be a sub-box read with sf_volume_load_box (opts.volume_dims then gives the
 * full volume's dims) as long as it covers the block and its ghosts.
 *
 * Every fallible call returns 0 / -1 and fills an sf_err with one line.
 */
#ifndef SF_RENDER_H
#define SF_RENDER_H

#include <stdint.h>

#include "sf_arith.h"
#include "sf_err.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_volume.h"

/* ---------------------------------------------------------------- transfer function */

#define SF_TF_MAX_POINTS 64

/* Piecewise-linear maps from the scalar value (the volume's own units) to colour
 * and to opacity. Control points are sorted by strictly increasing value; outside
 * the first/last point the end value holds. Opacities are per step0 world units of
 * ray length; the renderer corrects them for its step: a' = 1-(1-a)^(step/step0). */
typedef struct sf_tf {
    int ncolor;                             /* >= 1 */
    double color[SF_TF_MAX_POINTS][4];      /* value, r, g, b (each in [0,1]) */
    int nalpha;                             /* >= 1 */
    double alpha[SF_TF_MAX_POINTS][2];      /* value, opacity in [0,1] */
    double step0;                           /* world units the opacities refer to; 0 = the
                                               volume's smallest spacing (one voxel) */
} sf_tf;

/* Check ranges and ordering; the message names "transfer function" and the point. */
int sf_tf_check(const sf_tf *tf, sf_err *err);
/* Exact piecewise-linear evaluation (the lookup tables sample these). */
double sf_tf_opacity(const sf_tf *tf, double v);
void sf_tf_color(const sf_tf *tf, double v, double rgb[3]);
/* Convenience builders: append a control point (fail when full or out of order). */
int sf_tf_add_color(sf_tf *tf, double v, double r, double g, double b, sf_err *err);
int sf_tf_add_alpha(sf_tf *tf, double v, double a, sf_err *err);

/* ---------------------------------------------------------------- camera */

typedef struct sf_camera {
    int perspective;     /* 0 = parallel (orthographic), 1 = perspective */
    double eye[3];       /* world coordinates */
    double target[3];    /* looked-at point; view direction = target - eye */
    double up[3];        /* need not be orthogonal to the view, must not be parallel */
    double fov_y;        /* perspective: full vertical field of view, degrees, (0,180) */
    double view_height;  /* parallel: world height of the image window, > 0 */
} sf_camera;

int sf_camera_check(const sf_camera *c, sf_err *err);
/* A camera looking at the centre of a volume of dims/spacing from direction dir
 * (from the centre towards the eye), framing the whole volume with a margin:
 * perspective at fov_y 30 degrees, the eye at a distance that fits the bounding
 * sphere; parallel with view_height = the bounding sphere's diameter. */
void sf_camera_fit(const int dims[3], const double spacing[3], const double dir[3], const double up[3],
                   int perspective, sf_camera *c);
/* Frame i of k of an orbit around the volume centre: the eye turns about the
 * up axis (world +z is "up" by default, so the orbit circles in x-y), starting on
 * the -y side, raised by elevation_deg, framed as sf_camera_fit does. */
void sf_camera_orbit(const int dims[3], const double spacing[3], int i, int k, double elevation_deg,
                     int perspective, sf_camera *c);
/* Front bits of every chip of kd for this camera (sf_kd_fronts in voxel
 * coordinates): the order that makes the tree composite front to back. */
void sf_camera_kd_fronts(const sf_camera *c, const sf_kd *kd, const int dims[3], const double spacing[3],
                         unsigned char *front);

/* ---------------------------------------------------------------- options */

typedef enum { SF_INTERP_TRILINEAR = 0, SF_INTERP_NEAREST = 1 } sf_interp;
typedef enum { SF_CLASSIFY_POST = 0, SF_CLASSIFY_PRE = 1 } sf_classify;
typedef enum { SF_PRECISION_DOUBLE = 0, SF_PRECISION_SINGLE = 1 } sf_precision;

/* Every knob of the renderer. sf_render_opts_default() fills the defaults given here;
 * a scene's keys default to them (scene/sf_scene.c). */
typedef struct sf_render_opts {
    int width, height;        /* image size in pixels (256 x 256) */
    int grid[3];              /* block grid gx, gy, gz (1 1 1) */
    sf_mode mode;             /* volume (semiframes C,T) or isosurface (colour, Z) */
    double step;              /* world units between samples along a ray; 0 = the
                                 volume's smallest spacing (one voxel) (0) */
    double et_threshold;      /* early termination: stop a ray when T < this; 0 = never
                                 (0.002: what is left behind weighs about half an
                                 8-bit display LSB) */
    sf_interp interp;         /* trilinear */
    sf_classify classify;     /* post: classify the interpolated value (default);
                                 pre: classify the 8 corner voxels, interpolate
                                 opacity and opacity-weighted colour */
    int lut_size;             /* entries of the classification tables (4096) */
    int gradient_opacity;     /* Levoy modulation: a *= min(1, |grad| / gradient_ref) (0) */
    double gradient_ref;      /* |grad| (value units per world unit) giving full
                                 opacity; 0 = auto: TF value span / (8 * smallest spacing) */
    int shading;              /* Blinn-Phong on (1) */
    double light[3];          /* direction towards the light, world; all zero = headlight
                                 (light from the eye along each ray) (0 0 0) */
    double ka, kd, ks, shininess; /* ambient, diffuse, specular, exponent (0.3 0.6 0.3 24) */
    double isovalue;          /* isosurface mode: the surface value (0) */
    double znear, zfar;       /* isosurface mode: ray distance mapped to Z = 0 and 1;
                                 both 0 = auto from the volume's bounding sphere (0 0) */
    int empty_skip;           /* skip bricks whose value range has zero opacity (1) */
    int brick;                /* brick edge in voxels for empty-space skipping (8); the
                                 brick grid's distance transform lets rays leap across
                                 cubes of empty bricks */
    int threads;              /* worker threads; 0 = number of online CPUs (0) */
    int volume_dims[3];       /* the full volume's dims when the sf_volume passed in is a
                                 sub-box (v->lo != 0); zeros = the volume is whole */
    int progress;             /* print a progress line to stderr (the program decides) */
    sf_precision precision;   /* double (default): IEEE double sampling, classification and
                                 compositing, the ground truth's arithmetic. single: float
                                 weights, reconstruction, tables, shading and compositing,
                                 eight rays a vector (docs/error-model.md bounds the
                                 difference); applies to trilinear post-classified volume
                                 mode without gradient opacity, every other setting renders
                                 in double. Thread count, blocks and skipping never change a
                                 bit in either precision (double) */
} sf_render_opts;

void sf_render_opts_default(sf_render_opts *o);

/* ---------------------------------------------------------------- float semiframes */

/* A float semiframe: width x height pixels, raster order, row 0 on top, four
 * doubles a pixel in the lane order of sf_frame: volume mode R,G,B = Cgen
 * (premultiplied), [3] = T; Z mode R,G,B = colour, [3] = Z in [0,1] (1 = no hit).
 * rect is the pixel rectangle [x0,x1) x [y0,y1) where rays were cast; every pixel
 * outside it is the identity (C = 0, T = 1 or Z = 1). */
typedef struct sf_fframe {
    int width, height;
    sf_mode mode;
    int block;                /* block id, -1 for a composite */
    int lo[3], hi[3];         /* the block's voxel box */
    int rect[4];              /* x0, y0, x1, y1 */
    double *px;
} sf_fframe;

int sf_fframe_init(sf_fframe *f, int width, int height, sf_mode mode, sf_err *err);
void sf_fframe_free(sf_fframe *f);
static inline double *sf_fframe_pixel(const sf_fframe *f, int x, int y)
{
    return f->px + ((size_t)y * (size_t)f->width + (size_t)x) * SF_LANES;
}

/* Quantize to W-bit unorm (sf_unorm: round to nearest; finite values outside [0,1]
 * clamp). Volume mode keeps C <= 1-T per channel exactly: T is rounded first and a
 * colour lane above max-T is lowered to max-T. Z mode: a Z below 1 (a hit) never
 * reaches the "no hit" code max; it is capped at max-1. NaN or infinity is an error
 * naming the block and pixel. out is allocated (sf_frame_init) and carries the
 * block id and box. */
int sf_fframe_quantize(const sf_fframe *f, int w, sf_frame *out, sf_err *err);

/* Float composite over the k-d tree with sf_over_ref (volume) or the Z-min rule
 * (Z mode; a tie goes to the front child): leaves[i] is the frame of kd's leaf i
 * (in leaf order, low to high), front[c] the front bit of chip c. */
int sf_fframe_composite(const sf_kd *kd, const unsigned char *front, sf_fframe *const *leaves, sf_fframe *out,
                        sf_err *err);

/* The display image in double (the reference of sf_frame_background in sf_tree.h):
 * the background behind the root with sf_over_ref, or the Z-min rule. */
int sf_fframe_background(const sf_fframe *root, const double bg[3], sf_fframe *out, sf_err *err);

/* ---------------------------------------------------------------- rendering */

/* A renderer holds the volume reference, the tables and the block copies (made on
 * first use, kept for later frames). One render call at a time per renderer (the
 * call itself is multi-threaded); sf_render_block_is_empty may be called any time. */
typedef struct sf_renderer sf_renderer;

/* Prepare a renderer: checks the options, transfer function and volume, builds the
 * classification tables. v must outlive the renderer (block copies are made from
 * it on first use and cached). */
int sf_renderer_new(const sf_volume *v, const sf_tf *tf, const sf_render_opts *o, sf_renderer **out,
                    sf_err *err);
void sf_renderer_free(sf_renderer *r);
const sf_render_opts *sf_renderer_opts(const sf_renderer *r); /* with 0 = auto resolved */
int sf_renderer_nblocks(const sf_renderer *r);
/* Ghost layers a block copy carries below and above its box (clipped at the volume
 * edge): trilinear/nearest only, 0 below and 1 above; with gradients (shading or
 * gradient opacity) 1 below and 2 above; isosurface mode adds ceil(step/spacing)+1
 * on both sides for the sample before the block. A sub-box volume handed to
 * sf_renderer_new must hold a block's box plus these to render that block. */
void sf_render_ghost(const sf_renderer *r, int below[3], int above[3]);

/* 1 when block b's voxels, ghosts included, all classify to zero opacity (volume
 * mode) or cannot cross the isovalue (isosurface mode): its semiframe is then the
 * identity and the tree may cull it. -1 on a bad block id. */
int sf_render_block_is_empty(sf_renderer *r, int block);

/* Render one block into f (allocated here; free with sf_fframe_free), using
 * opts.threads workers over rows. The camera is checked. */
int sf_render_block(sf_renderer *r, const sf_camera *c, int block, sf_fframe *f, sf_err *err);
/* Render every block b with keep == NULL or keep[b] != 0 into frames[b]
 * (frames has nblocks entries; skipped ones are left zeroed). Work items are
 * (block, band of rows) shared by opts.threads workers; every pixel is computed
 * by the same code whatever the thread count, so the output is bit-identical. */
int sf_render_blocks(sf_renderer *r, const sf_camera *c, const unsigned char *keep, sf_fframe *frames,
                     sf_err *err);

/* Counters of the last render call (summed over blocks), for benchmarks. */
typedef struct sf_render_stats {
    long long rays;           /* rays cast (pixels inside block rectangles that hit a box) */
    long long samples;        /* lattice points inside block boxes that were visited */
    long long classified;     /* samples that were reconstructed and classified */
    long long skipped;        /* samples skipped by empty-space skipping */
    long long terminated;     /* rays stopped early */
} sf_render_stats;
void sf_renderer_stats(const sf_renderer *r, sf_render_stats *s);

#endif
