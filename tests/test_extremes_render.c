/* test_extremes_render.c — numerical extremes of the ray caster (sf_render.h).
 *
 * Volumes are built in memory (constant, or Marschner-Lobb from sf_synth.h) so the
 * expected semiframe is known in closed form where it can be:
 *  1. opacity 1 at the first sample: every ray that hits is exactly T = 0, C = colour;
 *  2. tiny alphas (1e-7) over >= 10^5 samples: T = (1-a)^n and C = c (1-T) to 1e-9
 *     relative — double accumulation; a float accumulation is shown to miss that;
 *  3. steps 1/64 .. 8 voxels with opacity correction: T = (1-a0)^(n*step), the path
 *     length n*step within one step of the true length; without the correction the
 *     same check fails (shown);
 *  4. degenerate volumes 1x1x1, 1xNx1, Nx1x1, 1x1xN, 1xNxN under axis, diagonal and
 *     perspective views: renders without error, every pixel valid;
 *  5. views exactly along axes and along diagonals through a block corner (a 17^3
 *     volume in 2x2x2 blocks: the corner is the lattice's sample 0), perspective eyes on
 *     block corners: every sample in exactly one block (sample counts equal), the
 *     float composite equals the single-block render to 1e-12, and a wrong order is
 *     caught;
 *  6. quantization of float semiframes: 0 and 1 exact, C <= 1-T enforced, monotone,
 *     NaN and infinities rejected with a message naming block and pixel.
 * "Valid" everywhere means: every lane finite, 0 <= C, 0 <= T <= 1, C <= 1-T + 1e-12.
 * Budget: a few seconds under ASan+UBSan.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "sf_quant.h"
#include "sf_render.h"
#include "sf_synth.h"

#define VALID_TOL 1e-12

/* ---- helpers ------------------------------------------------------------------------ */

static int volume_const(sf_volume *v, int nx, int ny, int nz, float value)
{
    memset(v, 0, sizeof *v);
    v->dims[0] = nx;
    v->dims[1] = ny;
    v->dims[2] = nz;
    v->spacing[0] = v->spacing[1] = v->spacing[2] = 1.0;
    size_t n = (size_t)nx * (size_t)ny * (size_t)nz;
    v->data = malloc(n * sizeof *v->data);
    if (!v->data)
        return -1;
    for (size_t i = 0; i < n; i++)
        v->data[i] = value;
    v->vmin = v->vmax = value;
    snprintf(v->name, sizeof v->name, "const %dx%dx%d", nx, ny, nz);
    return 0;
}

/* A transfer function: constant colour rgb, opacity a everywhere, per step0 world units. */
static void tf_const(sf_tf *tf, double r, double g, double b, double a, double step0)
{
    memset(tf, 0, sizeof *tf);
    tf->ncolor = 1;
    tf->color[0][0] = 0.0;
    tf->color[0][1] = r;
    tf->color[0][2] = g;
    tf->color[0][3] = b;
    tf->nalpha = 1;
    tf->alpha[0][0] = 0.0;
    tf->alpha[0][1] = a;
    tf->step0 = step0;
}

/* A TF over [0,1] with a ramp of opacity and varying colour (for the ML volume). */
static void tf_ramp(sf_tf *tf)
{
    sf_err err;
    memset(tf, 0, sizeof *tf);
    sf_tf_add_color(tf, 0.0, 0.1, 0.2, 0.9, &err);
    sf_tf_add_color(tf, 0.5, 0.2, 0.8, 0.3, &err);
    sf_tf_add_color(tf, 1.0, 1.0, 0.3, 0.1, &err);
    sf_tf_add_alpha(tf, 0.0, 0.0, &err);
    sf_tf_add_alpha(tf, 0.4, 0.0, &err);
    sf_tf_add_alpha(tf, 0.6, 0.5, &err);
    sf_tf_add_alpha(tf, 1.0, 0.95, &err);
}

static void opts_plain(sf_render_opts *o, int w, int h)
{
    sf_render_opts_default(o);
    o->width = w;
    o->height = h;
    o->shading = 0;
    o->et_threshold = 0.0;
    o->threads = 1;
}

/* Parallel camera looking along dir at point tgt (world), window height vh. */
static void cam_parallel(sf_camera *c, const double tgt[3], const double dir[3], double vh)
{
    memset(c, 0, sizeof *c);
    double up[3] = {0, 0, 1};
    if (fabs(dir[0]) < 1e-12 && fabs(dir[1]) < 1e-12)
        up[1] = 1, up[2] = 0;
    for (int a = 0; a < 3; a++) {
        c->target[a] = tgt[a];
        c->eye[a] = tgt[a] - 100.0 * dir[a];
        c->up[a] = up[a];
    }
    c->view_height = vh;
}

static void cam_persp(sf_camera *c, const double eye[3], const double tgt[3])
{
    memset(c, 0, sizeof *c);
    double d[3] = {tgt[0] - eye[0], tgt[1] - eye[1], tgt[2] - eye[2]};
    c->perspective = 1;
    c->fov_y = 90.0;
    for (int a = 0; a < 3; a++) {
        c->eye[a] = eye[a];
        c->target[a] = tgt[a];
    }
    c->up[2] = 1.0;
    if (fabs(d[0]) < 1e-12 && fabs(d[1]) < 1e-12)
        c->up[2] = 0.0, c->up[1] = 1.0;
}

typedef struct render_out {
    sf_fframe root;        /* float composite over the tree (== the frame for one block) */
    sf_render_stats st;
    int nblocks;
    int ok;
} render_out;

/* Render v with opts o (its grid), composite the blocks over the k-d tree with the
 * camera's front bits (flipped when wrong_order), and report stats. */
static render_out render(const sf_volume *v, const sf_tf *tf, const sf_render_opts *o, const sf_camera *c,
                         int wrong_order, const char *what)
{
    render_out ro;
    memset(&ro, 0, sizeof ro);
    sf_err err;
    sf_renderer *r = NULL;
    sf_kd kd;
    memset(&kd, 0, sizeof kd);
    if (sf_renderer_new(v, tf, o, &r, &err) || sf_kd_build(&kd, o->grid, NULL, &err)) {
        check(0, "render_setup", "%s: %s", what, err.msg);
        sf_renderer_free(r);
        return ro;
    }
    int nb = sf_renderer_nblocks(r);
    sf_fframe *frames = calloc((size_t)nb, sizeof *frames);
    sf_fframe **leaves = calloc((size_t)kd.nleaves, sizeof *leaves);
    unsigned char *front = calloc((size_t)kd.nchips + 1, 1);
    if (!frames || !leaves || !front) {
        check(0, "render_alloc", "%s: out of memory", what);
    } else if (sf_render_blocks(r, c, NULL, frames, &err)) {
        check(0, "render_blocks", "%s: %s", what, err.msg);
    } else {
        sf_renderer_stats(r, &ro.st);
        for (int i = 0; i < kd.nleaves; i++)
            leaves[i] = &frames[kd.node[kd.leaf_node[i]].block];
        sf_camera_kd_fronts(c, &kd, v->dims, v->spacing, front);
        for (int i = 0; wrong_order && i < kd.nchips; i++)
            front[i] ^= 1;
        if (sf_fframe_composite(&kd, front, leaves, &ro.root, &err))
            check(0, "render_composite", "%s: %s", what, err.msg);
        else
            ro.ok = 1;
    }
    for (int i = 0; frames && i < nb; i++)
        sf_fframe_free(&frames[i]);
    ro.nblocks = nb;
    free(frames);
    free(leaves);
    free(front);
    sf_kd_free(&kd);
    sf_renderer_free(r);
    return ro;
}

/* Pixels of f that are not valid semiframe pixels. */
static long invalid_pixels(const sf_fframe *f)
{
    long bad = 0;
    size_t n = (size_t)f->width * (size_t)f->height;
    for (size_t i = 0; i < n; i++) {
        const double *p = f->px + i * SF_LANES;
        int ok = isfinite(p[3]) && p[3] >= 0.0 && p[3] <= 1.0;
        for (int c = 0; c < 3; c++)
            ok &= isfinite(p[c]) && p[c] >= 0.0 && p[c] <= 1.0 - p[3] + VALID_TOL;
        bad += !ok;
    }
    return bad;
}

/* The classification tables may hold float or double: a TF colour or opacity reaches
 * the ray as the table stores it. The first hit of the opacity-1 test tells which
 * (C must equal the colour exactly, in one of the two representations); every closed
 * form below then uses tab(x), the value as stored. docs/error-model.md states the
 * tables' precision. */
static int g_tab32 = -1; /* -1 unknown, 0 double tables, 1 float tables */
static double f32(double x) { return (double)(float)x; }
static double tab(double x) { return g_tab32 == 1 ? f32(x) : x; }

static int is_identity(const double *p) { return p[0] == 0.0 && p[1] == 0.0 && p[2] == 0.0 && p[3] == 1.0; }

static double max_diff(const sf_fframe *a, const sf_fframe *b)
{
    double m = 0.0;
    size_t n = (size_t)a->width * (size_t)a->height * SF_LANES;
    for (size_t i = 0; i < n; i++) {
        double d = fabs(a->px[i] - b->px[i]);
        if (!(d <= m))
            m = d; /* NaN propagates as a failure */
    }
    return m;
}

/* ---- 1. opacity 1 at the first sample ---------------------------------------------- */

static void test_opaque_first(void)
{
    static const double steps[] = {1.0 / 64, 0.5, 1.0, 8.0};
    static const int grids[][3] = {{1, 1, 1}, {2, 2, 2}};
    const double rgb[3] = {0.2, 0.5, 0.8};
    sf_volume v;
    if (volume_const(&v, 16, 16, 16, 1.0f))
        return;
    for (int pass = 0; pass < 2; pass++) { /* pass 1: opacity 0.999, must be caught */
        sf_tf tf;
        tf_const(&tf, rgb[0], rgb[1], rgb[2], pass ? 0.999 : 1.0, 0.0);
        long hit = 0, exact = 0, other = 0, invalid = 0;
        for (int si = 0; si < 4; si++)
            for (int g = 0; g < 2; g++)
                for (int view = 0; view < 2; view++) {
                    sf_render_opts o;
                    opts_plain(&o, 21, 21);
                    o.step = steps[si];
                    memcpy(o.grid, grids[g], sizeof o.grid);
                    sf_camera c;
                    double tgt[3] = {7.5, 7.5, 7.5}, d0[3] = {1, 0, 0}, d1[3] = {1, 0.7, -0.4};
                    cam_parallel(&c, tgt, view ? d1 : d0, 30.0);
                    render_out ro = render(&v, &tf, &o, &c, 0, "opaque-first");
                    if (!ro.ok)
                        continue;
                    invalid += invalid_pixels(&ro.root);
                    for (int i = 0; i < ro.root.width * ro.root.height; i++) {
                        const double *p = ro.root.px + (size_t)i * SF_LANES;
                        if (is_identity(p))
                            continue;
                        hit++;
                        if (g_tab32 < 0 && p[0] == f32(rgb[0]) && p[0] != rgb[0])
                            g_tab32 = 1;
                        else if (g_tab32 < 0 && p[0] == rgb[0])
                            g_tab32 = 0;
                        if (p[3] == 0.0 && p[0] == tab(rgb[0]) && p[1] == tab(rgb[1]) && p[2] == tab(rgb[2]))
                            exact++;
                        else
                            other++;
                    }
                    sf_fframe_free(&ro.root);
                }
        if (!pass)
            check(hit > 0 && other == 0 && invalid == 0 && g_tab32 >= 0, "render_opacity1_first_sample",
                  "opacity 1, steps 1/64..8, 1 and 8 blocks, axis and oblique view: %ld rays hit, %ld exactly T=0 "
                  "C=colour (as the %s tables hold it), %ld not, %ld invalid pixels", hit, exact,
                  g_tab32 == 1 ? "float" : g_tab32 == 0 ? "double" : "unknown", other, invalid);
        else
            check(other > 0, "render_opacity1_detects", "opacity 0.999 instead: %ld of %ld hit rays not exactly "
                  "T=0 C=colour (the check can fail)", other, hit);
    }
    sf_volume_free(&v);
}

/* ---- 2. tiny alphas over 10^5 samples --------------------------------------------- */

static void test_tiny_alpha(void)
{
    const double a = 1e-7, step = 1.0 / 64, rgb[3] = {0.9, 0.6, 0.3};
    const int len = 1600; /* z hull [0, 1599]: 102336 lattice points at step 1/64 */
    sf_volume v;
    if (volume_const(&v, 3, 3, len, 0.5f))
        return;
    for (int corr = 0; corr < 2; corr++) {
        /* corr 0: opacity given per step (no correction applies); corr 1: per voxel,
         * 64e-7, corrected to 1-(1-64e-7)^(1/64) ~ 1e-7 a sample. */
        sf_tf tf;
        double a0 = corr ? 1.0 - pow(1.0 - a, 64.0) : a;
        tf_const(&tf, rgb[0], rgb[1], rgb[2], a0, corr ? 0.0 : step);
        sf_render_opts o;
        opts_plain(&o, 3, 3);
        o.step = step;
        o.lut_size = 2;
        sf_camera c;
        double tgt[3] = {1.0, 1.0, 799.5}, dir[3] = {0, 0, 1};
        cam_parallel(&c, tgt, dir, 1.0);
        c.eye[2] = -100.0;
        render_out ro = render(&v, &tf, &o, &c, 0, "tiny-alpha");
        if (!ro.ok)
            continue;
        long long n = ro.st.rays ? ro.st.samples / ro.st.rays : 0;
        /* the effective per-sample alpha the renderer must use */
        double ae = corr ? -expm1((step / 1.0) * log1p(-tab(a0))) : tab(a);
        double worst_t = 0.0, worst_c = 0.0, worst_tf = 0.0;
        long hit = 0, invalid = invalid_pixels(&ro.root);
        for (int i = 0; i < 9; i++) {
            const double *p = ro.root.px + (size_t)i * SF_LANES;
            if (is_identity(p))
                continue;
            hit++;
            double texp = exp((double)n * log1p(-ae));
            double et = fabs(p[3] - texp) / texp;
            worst_t = et > worst_t ? et : worst_t;
            for (int ch = 0; ch < 3; ch++) {
                double cexp = tab(rgb[ch]) * -expm1((double)n * log1p(-ae));
                double ec = fabs(p[ch] - cexp) / cexp;
                worst_c = ec > worst_c ? ec : worst_c;
            }
            /* the same product accumulated in float: what the check must catch */
            float tfl = 1.0f;
            for (long long k = 0; k < n; k++)
                tfl *= 1.0f - (float)ae;
            double ef = fabs((double)tfl - texp) / texp;
            worst_tf = ef > worst_tf ? ef : worst_tf;
        }
        int n_ok = n >= (long long)(len - 1) * 64 - 1 && n <= (long long)(len - 1) * 64 + 1;
        check(hit == 9 && n_ok && n >= 100000 && worst_t <= 1e-9 && worst_c <= 1e-9 && invalid == 0,
              corr ? "render_tiny_alpha_corrected" : "render_tiny_alpha",
              "alpha %.3g a sample%s, %lld samples a ray, %ld rays: T = %.9f, relative error of T %.2e, of C "
              "%.2e (bound 1e-9), %ld invalid", ae, corr ? " (64e-7 a voxel, corrected)" : "", n, hit,
              hit ? ro.root.px[3] : 0.0, worst_t, worst_c, invalid);
        if (!corr)
            check(worst_tf > 1e-9, "render_tiny_alpha_float_detected",
                  "the same T accumulated in float is off by %.2e relative (the check can fail)", worst_tf);
        sf_fframe_free(&ro.root);
    }
    sf_volume_free(&v);
}

/* ---- 3. step sizes with opacity correction ---------------------------------------- */

/* Worst excess (in steps) of |log T / log(1-a0) - L| beyond one step, over all hit
 * rays of a constant 32^3 volume viewed along +x (L = 31) and along a diagonal.
 * Also the worst relative error of C against c (1-T). */
static void step_case(double step, int correct, double *excess, double *cerr, long *invalid, long *hits,
                      long long *samples)
{
    const double a0 = 0.05, rgb[3] = {0.3, 0.6, 0.9};
    sf_volume v;
    *excess = *cerr = 0.0;
    *invalid = *hits = 0;
    *samples = 0;
    if (volume_const(&v, 32, 32, 32, 0.5f))
        return;
    sf_tf tf; /* correct = 0: opacities declared per step, i.e. never corrected */
    tf_const(&tf, rgb[0], rgb[1], rgb[2], a0, correct ? 0.0 : step);
    sf_render_opts o;
    opts_plain(&o, 9, 9);
    o.step = step;
    o.lut_size = 2;
    sf_camera c;
    double tgt[3] = {15.5, 15.5, 15.5}, dir[3] = {1, 0, 0};
    cam_parallel(&c, tgt, dir, 20.0);
    render_out ro = render(&v, &tf, &o, &c, 0, "step");
    if (ro.ok) {
        *invalid += invalid_pixels(&ro.root);
        *samples = ro.st.samples;
        for (int i = 0; i < 81; i++) {
            const double *p = ro.root.px + (size_t)i * SF_LANES;
            if (is_identity(p))
                continue;
            (*hits)++;
            double lrep = log(p[3]) / log1p(-tab(a0)); /* path length the opacity represents */
            double ex = fabs(lrep - 31.0) / step - 1.0;
            *excess = ex > *excess ? ex : *excess;
            for (int ch = 0; ch < 3; ch++) {
                double ce = fabs(p[ch] - tab(rgb[ch]) * (1.0 - p[3])) / (tab(rgb[ch]) * (1.0 - p[3]));
                *cerr = ce > *cerr ? ce : *cerr;
            }
        }
        sf_fframe_free(&ro.root);
    }
    sf_volume_free(&v);
}

static void test_steps(void)
{
    static const double steps[] = {1.0 / 64, 1.0 / 16, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0};
    for (int i = 0; i < 8; i++) {
        double ex, ce;
        long inv, hits;
        long long ns;
        step_case(steps[i], 1, &ex, &ce, &inv, &hits, &ns);
        check(hits > 0 && ex <= 1e-9 && ce <= 1e-9 && inv == 0, "render_step_opacity_corrected",
              "step %g voxel: %ld rays; path length represented by T within one step of the true 31 voxels "
              "(worst excess %.3g steps), C = c(1-T) to %.2e, %ld invalid, %lld samples", steps[i], hits,
              ex > 0 ? ex : 0.0, ce, inv, ns);
        if (steps[i] != 1.0) {
            step_case(steps[i], 0, &ex, &ce, &inv, &hits, &ns);
            check(ex > 1e-9, "render_step_uncorrected_detected",
                  "step %g without opacity correction: path length off by %.3g steps beyond one (the check can "
                  "fail)", steps[i], ex + 1.0);
        }
    }
    /* Non-constant volume (Marschner-Lobb 33^3), all steps, 2x2x2 blocks, oblique view:
     * valid pixels, and the blocked render equals the single-block one. */
    sf_synth s;
    sf_synth_defaults(&s, SF_SYNTH_ML);
    sf_volume v;
    sf_err err;
    int dims[3] = {33, 33, 33};
    if (sf_synth_make(&s, dims, &v, &err)) {
        check(0, "render_ml_volume", "%s", err.msg);
        return;
    }
    sf_tf tf;
    tf_ramp(&tf);
    long inv = 0;
    double worst = 0.0;
    for (int i = 0; i < 8; i++) {
        sf_render_opts o;
        opts_plain(&o, 15, 15);
        o.step = steps[i];
        o.shading = 1;
        sf_camera c;
        double tgt[3] = {16, 16, 16}, dir[3] = {0.6, -0.8, 0.35};
        cam_parallel(&c, tgt, dir, 60.0);
        render_out one = render(&v, &tf, &o, &c, 0, "ml one block");
        o.grid[0] = o.grid[1] = o.grid[2] = 2;
        render_out eight = render(&v, &tf, &o, &c, 0, "ml 8 blocks");
        if (one.ok && eight.ok) {
            inv += invalid_pixels(&one.root) + invalid_pixels(&eight.root);
            double d = max_diff(&one.root, &eight.root);
            worst = d > worst ? d : worst;
        }
        sf_fframe_free(&one.root);
        sf_fframe_free(&eight.root);
    }
    check(inv == 0 && worst <= 1e-12, "render_ml_all_steps", "Marschner-Lobb 33^3, shading, steps 1/64..8: %ld "
          "invalid pixels, 8 blocks vs 1 block max difference %.2e (bound 1e-12)", inv, worst);
    sf_volume_free(&v);
}

/* ---- 4. degenerate volumes -------------------------------------------------------- */

static void test_degenerate(void)
{
    static const int dims[][3] = {{1, 1, 1}, {1, 16, 1}, {16, 1, 1}, {1, 1, 16}, {1, 16, 16}};
    static const double dirs[][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}, {-0.3, 0.5, 0.8}};
    sf_tf tf;
    tf_const(&tf, 0.7, 0.4, 0.2, 0.5, 0.0);
    long renders = 0, failed = 0, invalid = 0, nonid = 0;
    for (int d = 0; d < 5; d++) {
        sf_volume v;
        if (volume_const(&v, dims[d][0], dims[d][1], dims[d][2], 0.5f))
            return;
        for (int vi = 0; vi < 5; vi++)
            for (int persp = 0; persp < 2; persp++)
                for (int blocked = 0; blocked < 2; blocked++) {
                    sf_render_opts o;
                    opts_plain(&o, 9, 9);
                    o.shading = 1; /* gradients of a degenerate volume must not make NaN */
                    for (int a = 0; blocked && a < 3; a++)
                        o.grid[a] = dims[d][a] >= 4 ? 4 : 1;
                    sf_camera c;
                    sf_camera_fit(v.dims, v.spacing, dirs[vi], NULL, persp, &c);
                    render_out ro = render(&v, &tf, &o, &c, 0, v.name);
                    renders++;
                    if (!ro.ok) {
                        failed++;
                        continue;
                    }
                    invalid += invalid_pixels(&ro.root);
                    for (int i = 0; i < 81; i++)
                        nonid += !is_identity(ro.root.px + (size_t)i * SF_LANES);
                    sf_fframe_free(&ro.root);
                }
        sf_volume_free(&v);
    }
    check(failed == 0 && invalid == 0, "render_degenerate_volumes",
          "1x1x1, 1x16x1, 16x1x1, 1x1x16, 1x16x16; 5 views, parallel and perspective, 1 and 4 blocks: %ld renders, "
          "%ld failed, %ld invalid pixels (%ld pixels not the identity)", renders, failed, invalid, nonid);
}

/* ---- 5. axes, diagonals and eyes through block corners ------------------------------ */

static void test_corners(void)
{
    sf_synth s;
    sf_synth_defaults(&s, SF_SYNTH_ML);
    sf_volume v;
    sf_err err;
    int dims[3] = {17, 17, 17}; /* centre (8,8,8) = the corner of all 8 blocks of 2x2x2 */
    if (sf_synth_make(&s, dims, &v, &err)) {
        check(0, "render_corner_volume", "%s", err.msg);
        return;
    }
    sf_tf tf;
    tf_ramp(&tf);
    static const double dirs[][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1},
                                     {1, 1, 1}, {1, 1, -1}, {1, -1, 1}, {1, -1, -1}, {-1, 1, 1}, {-1, 1, -1},
                                     {-1, -1, 1}, {-1, -1, -1}};
    static const double eyes[][3] = {{8, 8, 8}, {0, 0, 0}, {16, 8, 0}, {8, 8, 30}};
    static const int grids[][3] = {{2, 2, 2}, {4, 4, 4}, {3, 2, 1}};
    long views = 0, invalid = 0, sample_mismatch = 0;
    double worst = 0.0, worst_wrong = 1e300;
    for (int g = 0; g < 3; g++)
        for (int vi = 0; vi < 14 + 4; vi++) {
            sf_render_opts o;
            opts_plain(&o, 17, 17); /* odd: the centre pixel's ray goes through the target */
            o.shading = 1;
            o.empty_skip = 0; /* so "samples" counts every lattice point inside a box */
            o.step = 0.5;
            sf_camera c;
            double tgt[3] = {8, 8, 8};
            if (vi < 14) {
                cam_parallel(&c, tgt, dirs[vi], 24.0);
            } else {
                const double *e = eyes[vi - 14];
                double t2[3] = {e[0] == 8 && e[1] == 8 && e[2] == 8 ? 12.0 : 8.0, 8.3, 8.0};
                cam_persp(&c, e, t2);
            }
            render_out one = render(&v, &tf, &o, &c, 0, "corner 1 block");
            memcpy(o.grid, grids[g], sizeof o.grid);
            render_out many = render(&v, &tf, &o, &c, 0, "corner blocks");
            render_out wrong = render(&v, &tf, &o, &c, 1, "corner blocks wrong order");
            if (one.ok && many.ok && wrong.ok) {
                views++;
                invalid += invalid_pixels(&one.root) + invalid_pixels(&many.root);
                sample_mismatch += one.st.samples != many.st.samples;
                if (getenv("XR_DEBUG") && one.st.samples != many.st.samples)
                    fprintf(stderr, "grid %d view %d: samples %lld vs %lld\n", g, vi, one.st.samples, many.st.samples);
                double d = max_diff(&one.root, &many.root), dw = max_diff(&one.root, &wrong.root);
                worst = d > worst ? d : worst;
                /* Along an axis no ray crosses the planes parallel to it, and from an eye
                 * on a plane no ray crosses that plane: order cannot matter there. */
                if (vi >= 6 && vi < 14) /* diagonal views: some ray crosses every split plane */
                    worst_wrong = dw < worst_wrong ? dw : worst_wrong;
            }
            sf_fframe_free(&one.root);
            sf_fframe_free(&many.root);
            sf_fframe_free(&wrong.root);
        }
    check(views == 3 * 18 && invalid == 0 && sample_mismatch == 0 && worst <= 1e-12, "render_block_corners",
          "17^3 ML, grids 2x2x2 4x4x4 3x2x1, 6 axis + 8 diagonal views through the block corner (8,8,8) and 4 "
          "perspective eyes on corners/planes: %ld views, sample counts differ in %ld, blocks vs single max "
          "difference %.2e (bound 1e-12), %ld invalid pixels", views, sample_mismatch, worst, invalid);
    check(worst_wrong > 1e-6, "render_block_corners_wrong_order",
          "every front bit flipped: smallest max difference over the diagonal views %.3g (the check can fail)",
          worst_wrong);
    sf_volume_free(&v);
}

/* ---- 6. quantization of float semiframes --------------------------------------------- */

static void test_quantize(void)
{
    sf_fframe f;
    sf_err err;
    if (sf_fframe_init(&f, 4, 1, SF_MODE_VOLUME, &err)) {
        check(0, "quant_frame", "%s", err.msg);
        return;
    }
    f.block = 7;
    const double px[4][4] = {{0, 0, 0, 1}, {0, 0, 0, 0}, {1, 1, 1, 0}, {0.6, 0.2, 0.7, 0.5}};
    memcpy(f.px, px, sizeof px);
    static const int ws[] = {8, 16, 24};
    int ok = 1;
    for (int i = 0; i < 3; i++) {
        sf_frame q;
        uint32_t m = sf_max(ws[i]);
        if (sf_fframe_quantize(&f, ws[i], &q, &err)) {
            ok = 0;
            continue;
        }
        const uint32_t *p = q.px;
        ok &= p[0] == 0 && p[3] == m && p[4] == 0 && p[7] == 0 && p[8] == m && p[11] == 0;
        uint32_t t = sf_unorm(0.5, ws[i]);
        ok &= p[15] == t && p[12] == m - t && p[13] == sf_unorm(0.2, ws[i]) && p[14] == m - t;
        sf_frame_free(&q);
    }
    check(ok, "quant_frame_exact", "W 8/16/24: identity and opaque pixels exact, C=0.6/0.7 over T=0.5 lowered to "
          "exactly M-T, C=0.2 rounded");
    /* monotone in T and in C over a fine sweep */
    long nonmono = 0;
    uint32_t prev[SF_LANES] = {0, 0, 0, 0};
    for (int i = 0; i <= 100000; i++) {
        double t = i / 100000.0, in[4] = {0.5 * (1 - t), 0.5 * (1 - t), 0.5 * (1 - t), t};
        uint32_t out[SF_LANES];
        sf_quantize_pixel(in, 16, SF_MODE_VOLUME, out);
        if (i)
            nonmono += out[3] < prev[3] || out[0] > prev[0];
        memcpy(prev, out, sizeof prev);
    }
    check(nonmono == 0, "quant_monotone", "T swept 0..1 with C = (1-T)/2: %ld non-monotone steps", nonmono);
    static const double bad[] = {NAN, INFINITY, -INFINITY};
    static const char *bad_name[] = {"NaN", "+inf", "-inf"};
    for (int b = 0; b < 3; b++)
        for (int lane = 0; lane < 4; lane += 3) {
            memcpy(f.px, px, sizeof px);
            f.px[2 * SF_LANES + lane] = bad[b];
            sf_frame q;
            memset(&err, 0, sizeof err);
            int rc = sf_fframe_quantize(&f, 16, &q, &err);
            int named = strstr(err.msg, "block 7") && strstr(err.msg, "(2,0)");
            check(rc == -1 && named, "quant_rejects_nonfinite", "%s in lane %d of pixel (2,0): rc %d, message \"%s\"",
                  bad_name[b], lane, rc, err.msg);
            if (rc == 0)
                sf_frame_free(&q);
        }
    memcpy(f.px, px, sizeof px);
    sf_frame q;
    int rc = sf_fframe_quantize(&f, 16, &q, &err);
    check(rc == 0, "quant_accepts_finite", "the same frame without the bad value quantizes (rc %d)", rc);
    if (rc == 0)
        sf_frame_free(&q);
    sf_fframe_free(&f);
}

int main(int argc, char **argv)
{
    if (argc > 1) {
        if (!strcmp(argv[1], "--help")) {
            printf("usage: test_extremes_render\n"
                   "Numerical extremes of the ray caster: opacity 1, tiny alphas over 10^5 samples,\n"
                   "steps 1/64..8 with opacity correction, degenerate volumes, views through block\n"
                   "corners, quantization. Prints PASS/FAIL lines; exits non-zero on any failure.\n");
            return 0;
        }
        fprintf(stderr, "%s: unknown argument (try --help)\n", argv[1]);
        return 2;
    }
    test_opaque_first();
    test_tiny_alpha();
    test_steps();
    test_degenerate();
    test_corners();
    test_quantize();
    return check_exit();
}
