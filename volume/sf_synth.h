/* sf_synth.h — synthetic volumes generated in code, each also an analytic function
 * so interpolation and gradients can be checked against the exact value.
 *
 * Every volume is a function f(x,y,z) on the normalized cube [-1,1]^3, sampled at
 * the voxels: voxel i of n along an axis sits at x = -1 + 2i/(n-1) (x = 0 when
 * n = 1), so voxel 0 and voxel n-1 are the cube's faces, as in Marschner and Lobb's
 * 41^3 lattice. The volume's spacing is 1 (world = voxel coordinates, the scene's
 * convention); a non-cubic size stretches the cube.
 *
 *  - Marschner-Lobb (Marschner & Lobb, "An evaluation of reconstruction filters for
 *    volume rendering", Vis '94): f = (1 - sin(pi z/2) + alpha (1 + cos(2 pi fM
 *    cos(pi r/2)))) / (2 (1 + alpha)), r = sqrt(x^2+y^2); fM = 6, alpha = 0.25 by
 *    default. Values in [0,1].
 *  - 3-D Shepp-Logan: the 10 ellipsoids of Schabel's phantom3d geometry (Kak & Slaney
 *    semi-axes extended to 3-D) with the MODIFIED high-contrast intensities of Toft
 *    (1, -0.8, -0.2, -0.2, 0.1 x6) and rotations about z only (psi = 0, as ODL):
 *    values 0 outside, 0.2 brain, 0 ventricles, up to 0.4 where blobs overlap.
 *    Piecewise constant, so it has no gradient.
 *  - Concentric shells: f = 0.5 - 0.5 cos(2 pi n rho) for rho = |(x,y,z)| < 1, else 0;
 *    n shells (default 4), continuous, maxima 1 at rho = (k+0.5)/n.
 *  - Linear ramp: f = a x + b y + c z + d (default 1, 2, 3, 0): trilinear
 *    interpolation reproduces it and central differences give (a, b, c) * 2/(n-1)
 *    per voxel step, both exact up to float rounding — and exact to the bit when
 *    n-1 is a power of two (n = 17, 33, 65, 129, 257, ...) and a..d are small
 *    integers, since every sample is then a short binary fraction.
 */
#ifndef SF_SYNTH_H
#define SF_SYNTH_H

#include "sf_err.h"
#include "sf_volume.h"

typedef enum { SF_SYNTH_ML, SF_SYNTH_SHEPP_LOGAN, SF_SYNTH_SHELLS, SF_SYNTH_RAMP } sf_synth_kind;

typedef struct sf_synth {
    sf_synth_kind kind;
    double ml_fm, ml_alpha; /* Marschner-Lobb: 6, 0.25 */
    int shells;             /* concentric shells: count, >= 1 (4) */
    double ramp[4];         /* a, b, c, d of a x + b y + c z + d (1, 2, 3, 0) */
} sf_synth;

void sf_synth_defaults(sf_synth *s, sf_synth_kind kind);
/* "marschner-lobb" (or "ml"), "shepp-logan" (or "shepp"), "shells", "ramp", each
 * optionally followed by ":key=value,..." — fm, alpha; n; a, b, c, d. */
int sf_synth_parse(const char *spec, sf_synth *s, sf_err *err);
const char *sf_synth_name(sf_synth_kind kind); /* "marschner-lobb", ... */

/* The analytic function at a point of [-1,1]^3 (defined everywhere, 0 outside
 * shells/phantom). */
double sf_synth_eval(const sf_synth *s, double x, double y, double z);
/* Its gradient d f / d(x,y,z); returns -1 (g zeroed) for Shepp-Logan, which is
 * piecewise constant. */
int sf_synth_gradient(const sf_synth *s, double x, double y, double z, double g[3]);

/* Normalized coordinate of continuous voxel coordinate i along an axis of n voxels. */
double sf_synth_coord(int n, double i);
/* f and its gradient per voxel step at continuous voxel coordinates (i, j, k) of a
 * volume of the given dims: what a reconstruction of the sampled volume approximates. */
double sf_synth_eval_voxel(const sf_synth *s, const int dims[3], double i, double j, double k);
int sf_synth_gradient_voxel(const sf_synth *s, const int dims[3], double i, double j, double k,
                            double g[3]);

/* Sample into a volume of the given dims (each 1..SF_SYNTH_MAX_DIM); spacing 1. */
#define SF_SYNTH_MAX_DIM 4096
int sf_synth_make(const sf_synth *s, const int dims[3], sf_volume *v, sf_err *err);

#endif
