/* test_render.c — the ray caster as a whole: the object-space decomposition is
 * exact (the float composite of N block semiframes over the k-d tree equals the
 * single-block render), for parallel and perspective views, along an axis, on a
 * diagonal and from inside the volume, in volume and isosurface mode; thread count
 * changes no bit; empty-space skipping changes no bit; early termination stays
 * within its threshold; empty blocks render to the identity; a block rendered from
 * a sub-box read of its own voxels and ghosts equals the whole-volume render.
 *
 * Every comparison is also run once against a deliberately wrong variant (reversed
 * front bits, a per-block lattice offset, a perturbed pixel) to show it can fail.
 * Volumes are made here in memory (small: 32^3, images 48x48) so the test needs
 * no reader and runs in seconds under the sanitizers.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "render_internal.h"
#include "sf_render.h"

#include "render_subbox.h"

#define IMG 48

/* The deliberately wrong skipping of the skip test's negative control. */
static int g_skip_extra;

/* ------------------------------------------------------------------ volumes */

typedef double (*field_fn)(const int dims[3], double x, double y, double z);

/* Marschner-Lobb over [-1,1]^3 (fM = 6, alpha = 0.25). */
static double f_ml(const int dims[3], double i, double j, double k)
{
    double x = -1.0 + 2.0 * i / (dims[0] - 1), y = -1.0 + 2.0 * j / (dims[1] - 1), z = -1.0 + 2.0 * k / (dims[2] - 1);
    double r = sqrt(x * x + y * y), a = 0.25;
    return (1.0 - sin(M_PI * z / 2.0) + a * (1.0 + cos(2.0 * M_PI * 6.0 * cos(M_PI * r / 2.0)))) / (2.0 * (1.0 + a));
}

/* Concentric shells, 3 of them, 0 outside the unit ball. */
static double f_shells(const int dims[3], double i, double j, double k)
{
    double x = -1.0 + 2.0 * i / (dims[0] - 1), y = -1.0 + 2.0 * j / (dims[1] - 1), z = -1.0 + 2.0 * k / (dims[2] - 1);
    double rho = sqrt(x * x + y * y + z * z);
    return rho < 1.0 ? 0.5 - 0.5 * cos(2.0 * M_PI * 3.0 * rho) : 0.0;
}

/* A ball of value 1 in the low-x corner, 0 elsewhere: most blocks are empty. */
static double f_corner(const int dims[3], double i, double j, double k)
{
    (void)dims;
    double d = sqrt((i - 5) * (i - 5) + (j - 6) * (j - 6) + (k - 7) * (k - 7));
    return d < 5.0 ? 1.0 - d / 5.0 : 0.0;
}

static void make_vol(sf_volume *v, const int dims[3], const double sp[3], field_fn f)
{
    memset(v, 0, sizeof *v);
    memcpy(v->dims, dims, sizeof v->dims);
    memcpy(v->spacing, sp, sizeof v->spacing);
    v->data = malloc((size_t)dims[0] * dims[1] * dims[2] * sizeof *v->data);
    v->vmin = 1e300;
    v->vmax = -1e300;
    for (int z = 0; z < dims[2]; z++)
        for (int y = 0; y < dims[1]; y++)
            for (int x = 0; x < dims[0]; x++) {
                float val = (float)f(dims, x, y, z);
                v->data[(size_t)x + (size_t)dims[0] * ((size_t)y + (size_t)dims[1] * (size_t)z)] = val;
                v->vmin = fmin(v->vmin, val);
                v->vmax = fmax(v->vmax, val);
            }
    snprintf(v->name, sizeof v->name, "test volume %dx%dx%d", dims[0], dims[1], dims[2]);
}

static void tf_ramp(sf_tf *tf, double lo, double hi, double amax)
{
    memset(tf, 0, sizeof *tf);
    sf_tf_add_color(tf, lo, 0.9, 0.3, 0.1, NULL);
    sf_tf_add_color(tf, 0.5 * (lo + hi), 0.2, 0.8, 0.3, NULL);
    sf_tf_add_color(tf, hi, 0.95, 0.95, 1.0, NULL);
    sf_tf_add_alpha(tf, lo, 0.0, NULL);
    sf_tf_add_alpha(tf, hi, amax, NULL);
}

/* ------------------------------------------------------------------ helpers */

typedef struct scene {
    const char *name;
    sf_volume vol;
    sf_tf tf;
    sf_render_opts o;
} scene;

static void camera_of(const scene *s, int which, sf_camera *c, const char **name)
{
    static const double axis[3] = {0.0, -1.0, 0.0}, diag[3] = {0.8, -0.55, 0.35};
    double up[3] = {0.0, 0.0, 1.0};
    switch (which) {
    case 0:
        sf_camera_fit(s->vol.dims, s->vol.spacing, axis, up, 0, c);
        *name = "parallel-axis";
        break;
    case 1:
        sf_camera_fit(s->vol.dims, s->vol.spacing, diag, up, 0, c);
        *name = "parallel-diagonal";
        break;
    case 2:
        sf_camera_fit(s->vol.dims, s->vol.spacing, diag, up, 1, c);
        *name = "perspective-diagonal";
        break;
    case 4:
        /* Perspective along +y with the eye exactly on the x and z split planes of the
         * even grids (voxel 16 of 32): rays in those planes sample points on them, and
         * either order is right (the k-d front bit says low-in-front). */
        sf_camera_fit(s->vol.dims, s->vol.spacing, axis, up, 1, c);
        c->eye[0] = c->target[0] = 16.0 * s->vol.spacing[0];
        c->eye[2] = c->target[2] = 16.0 * s->vol.spacing[2];
        *name = "perspective-axis-eye-on-planes";
        break;
    default: /* 3 */
        /* Eye inside the volume, looking across it. */
        sf_camera_fit(s->vol.dims, s->vol.spacing, diag, up, 1, c);
        for (int a = 0; a < 3; a++) {
            double ext = (s->vol.dims[a] - 1) * s->vol.spacing[a];
            c->eye[a] = 0.3 * ext;
            c->target[a] = 0.8 * ext;
        }
        c->target[2] = 0.6 * (s->vol.dims[2] - 1) * s->vol.spacing[2];
        c->fov_y = 70.0;
        *name = "perspective-inside";
        break;
    }
}

/* Render the grid of s and composite it over the k-d tree; fronts_flip reverses
 * every front bit (a deliberately wrong order). Returns 0 on success. */
static int render_composite(const scene *s, const int grid[3], const sf_camera *c, int flip, double lattice_offset,
                            int threads, sf_fframe *out, sf_render_stats *st)
{
    sf_err err;
    sf_render_opts o = s->o;
    memcpy(o.grid, grid, sizeof o.grid);
    o.threads = threads;
    sf_renderer *r;
    if (sf_renderer_new(&s->vol, &s->tf, &o, &r, &err)) {
        printf("renderer: %s\n", err.msg);
        return -1;
    }
    r->test_lattice_offset = lattice_offset;
    r->test_skip_extra = g_skip_extra;
    int nb = sf_renderer_nblocks(r);
    sf_fframe *frames = calloc((size_t)nb, sizeof *frames);
    if (sf_render_blocks(r, c, NULL, frames, &err)) {
        printf("render: %s\n", err.msg);
        sf_renderer_free(r);
        free(frames);
        return -1;
    }
    if (st)
        sf_renderer_stats(r, st);
    sf_kd kd;
    sf_kd_build(&kd, grid, NULL, &err);
    unsigned char *front = calloc((size_t)(kd.nchips + 1), 1);
    sf_camera_kd_fronts(c, &kd, s->vol.dims, s->vol.spacing, front);
    for (int i = 0; flip && i < kd.nchips; i++)
        front[i] ^= 1;
    sf_fframe **leaves = calloc((size_t)kd.nleaves, sizeof *leaves);
    for (int i = 0; i < kd.nleaves; i++)
        leaves[i] = &frames[kd.node[kd.leaf_node[i]].block];
    int rc = sf_fframe_composite(&kd, front, leaves, out, &err);
    if (rc)
        printf("composite: %s\n", err.msg);
    for (int b = 0; b < nb; b++)
        sf_fframe_free(&frames[b]);
    free(frames);
    free(leaves);
    free(front);
    sf_kd_free(&kd);
    sf_renderer_free(r);
    return rc;
}

static double max_diff(const sf_fframe *a, const sf_fframe *b)
{
    double m = 0.0;
    size_t n = (size_t)a->width * a->height * SF_LANES;
    for (size_t i = 0; i < n; i++) {
        double d = fabs(a->px[i] - b->px[i]);
        if (!(d <= m)) /* NaN counts as a difference */
            m = isnan(d) ? INFINITY : d;
    }
    return m;
}

/* How much of the image the scene covers: pixels with T below 0.99 (or any hit). */
static int covered(const sf_fframe *f)
{
    int n = 0;
    double lim = f->mode == SF_MODE_Z ? 1.0 : 0.99;
    for (int i = 0; i < f->width * f->height; i++)
        n += f->px[(size_t)i * SF_LANES + 3] < lim;
    return n;
}

static int same_bits(const sf_fframe *a, const sf_fframe *b)
{
    return a->width == b->width && a->height == b->height &&
           memcmp(a->px, b->px, (size_t)a->width * a->height * SF_LANES * sizeof *a->px) == 0;
}

/* ------------------------------------------------------------------ tests */

static const int grids[][3] = {{2, 1, 1}, {2, 2, 2}, {3, 3, 3}, {4, 4, 4}, {3, 2, 1}, {5, 1, 3}};
#define NGRIDS (int)(sizeof grids / sizeof grids[0])

static void test_decomposition(const scene *s)
{
    for (int cam = 0; cam < 5; cam++) {
        sf_camera c;
        const char *cname;
        camera_of(s, cam, &c, &cname);
        sf_fframe single;
        int one[3] = {1, 1, 1};
        if (render_composite(s, one, &c, 0, 0.0, 2, &single, NULL)) {
            check(0, "decomp-single", "%s %s: single-block render failed", s->name, cname);
            continue;
        }
        int cov = covered(&single);
        check(cov > IMG * IMG / 20, "decomp-scene-visible", "%s %s: %d of %d pixels covered", s->name, cname, cov,
              IMG * IMG);
        for (int g = 0; g < NGRIDS; g++) {
            sf_fframe comp;
            if (render_composite(s, grids[g], &c, 0, 0.0, 2, &comp, NULL)) {
                check(0, "decomp", "%s %s %dx%dx%d: render failed", s->name, cname, grids[g][0], grids[g][1],
                      grids[g][2]);
                continue;
            }
            double d = max_diff(&single, &comp);
            check(d <= 1e-5, "decomp", "%s %s grid %dx%dx%d: max |composite - single| = %.3g (<= 1e-5)", s->name,
                  cname, grids[g][0], grids[g][1], grids[g][2], d);
            sf_fframe_free(&comp);
        }
        /* The check can fail: the reversed order, and a lattice that depends on the
         * block (offset by 0.3 step per block id), both break the equality. */
        sf_fframe bad;
        int g8[3] = {2, 2, 2};
        /* (Z mode's min is symmetric but for ties, so order cannot show there.) */
        if (s->o.mode == SF_MODE_VOLUME && !render_composite(s, g8, &c, 1, 0.0, 2, &bad, NULL)) {
            double d = max_diff(&single, &bad);
            check(d > 1e-5, "decomp-negative-order", "%s %s: reversed front bits differ by %.3g (> 1e-5)", s->name,
                  cname, d);
            sf_fframe_free(&bad);
        }
        if (!render_composite(s, g8, &c, 0, 0.3 * s->o.step, 2, &bad, NULL)) {
            double d = max_diff(&single, &bad);
            check(d > 1e-5, "decomp-negative-lattice", "%s %s: a per-block lattice offset differs by %.3g (> 1e-5)",
                  s->name, cname, d);
            sf_fframe_free(&bad);
        }
        sf_fframe_free(&single);
    }
}

static void test_threads(const scene *s)
{
    sf_camera c;
    const char *cname;
    camera_of(s, 2, &c, &cname);
    int grid[3] = {3, 2, 2};
    sf_fframe ref;
    if (render_composite(s, grid, &c, 0, 0.0, 1, &ref, NULL)) {
        check(0, "threads", "render failed");
        return;
    }
    static const int nt[] = {2, 3, 7};
    for (int i = 0; i < 3; i++) {
        sf_fframe f;
        if (render_composite(s, grid, &c, 0, 0.0, nt[i], &f, NULL)) {
            check(0, "threads", "render failed");
            continue;
        }
        check(same_bits(&ref, &f), "threads-bit-identical", "%s: %d threads vs 1: %s", s->name, nt[i],
              same_bits(&ref, &f) ? "same bits" : "DIFFERENT");
        if (i == 0) { /* the comparison can fail: one pixel moved by one ulp */
            size_t k = (size_t)(IMG / 2 * IMG + IMG / 2) * SF_LANES + 3;
            f.px[k] = nextafter(f.px[k], 0.0);
            check(!same_bits(&ref, &f), "threads-negative", "a one-ulp change is detected");
        }
        sf_fframe_free(&f);
    }
    sf_fframe_free(&ref);
}

/* Empty-space skipping is exact, and early termination stays within its threshold. */
static void test_skip_and_et(const scene *s0, int negative)
{
    scene s = *s0;
    sf_camera c;
    const char *cname;
    camera_of(&s, 1, &c, &cname);
    int grid[3] = {2, 2, 1};
    s.o.empty_skip = 0;
    s.o.et_threshold = 0.0;
    sf_fframe noskip, skip, et;
    sf_render_stats st0, st1, st2;
    if (render_composite(&s, grid, &c, 0, 0.0, 2, &noskip, &st0))
        return;
    s.o.empty_skip = 1;
    if (render_composite(&s, grid, &c, 0, 0.0, 2, &skip, &st1))
        return;
    check(same_bits(&noskip, &skip), "skip-exact", "%s: empty-space skipping gives the same bits (%lld of %lld samples skipped)",
          s.name, st1.skipped, st1.samples);
    /* The comparison can fail: leaping two bricks too far changes the image (shown
     * on scenes with room to leap: several bricks per block along each axis). */
    sf_fframe wrong;
    g_skip_extra = 2;
    if (negative && render_composite(&s, grid, &c, 0, 0.0, 2, &wrong, NULL) == 0) {
        check(!same_bits(&noskip, &wrong), "skip-exact-negative", "%s: skipping two bricks too far: max change %.3g",
              s.name, max_diff(&noskip, &wrong));
        sf_fframe_free(&wrong);
    }
    g_skip_extra = 0;
    check(st1.skipped > 0 && st1.classified < st0.classified, "skip-effective",
          "%s: %lld skipped, classified %lld -> %lld", s.name, st1.skipped, st0.classified, st1.classified);
    double thr = 0.2;
    s.o.et_threshold = thr;
    if (render_composite(&s, grid, &c, 0, 0.0, 2, &et, &st2))
        return;
    double d = max_diff(&noskip, &et);
    /* A block stops when its T < thr: what it misses weighs less than thr, and the
     * blocks behind are attenuated by it, so the composite moves by less than thr. */
    check(st2.terminated > 0 && d < thr, "early-termination", "%s: %lld rays stopped early, max change %.3g (< %g)",
          s.name, st2.terminated, d, thr);
    check(d > 0.0, "early-termination-negative", "stopping early does change the image (by %.3g)", d);
    sf_fframe_free(&noskip);
    sf_fframe_free(&skip);
    sf_fframe_free(&et);
}

/* Blocks empty under the TF: flagged, their frames the identity; others not flagged. */
static void test_empty_blocks(void)
{
    scene s;
    int dims[3] = {32, 32, 32};
    double sp[3] = {1, 1, 1};
    make_vol(&s.vol, dims, sp, f_corner);
    memset(&s.tf, 0, sizeof s.tf);
    sf_tf_add_color(&s.tf, 0.0, 1, 1, 1, NULL);
    sf_tf_add_alpha(&s.tf, 0.0, 0.0, NULL);
    sf_tf_add_alpha(&s.tf, 0.2, 0.0, NULL);
    sf_tf_add_alpha(&s.tf, 1.0, 0.5, NULL);
    sf_render_opts_default(&s.o);
    s.o.width = s.o.height = IMG;
    s.o.grid[0] = s.o.grid[1] = s.o.grid[2] = 4;
    s.o.empty_skip = 0; /* cast every block, so the identity is measured, not assumed */
    s.o.et_threshold = 0.0;
    sf_err err;
    sf_renderer *r;
    if (sf_renderer_new(&s.vol, &s.tf, &s.o, &r, &err)) {
        check(0, "empty-blocks", "%s", err.msg);
        return;
    }
    sf_camera c;
    double dir[3] = {0.7, -0.6, 0.4}, up[3] = {0, 0, 1};
    sf_camera_fit(dims, sp, dir, up, 0, &c);
    sf_fframe *fr = calloc(64, sizeof *fr);
    sf_render_blocks(r, &c, NULL, fr, &err);
    int nempty = 0, wrong = 0, nonid_nonempty = 0;
    for (int b = 0; b < 64; b++) {
        int e = sf_render_block_is_empty(r, b);
        int ident = 1;
        for (int i = 0; i < IMG * IMG; i++) {
            const double *p = fr[b].px + (size_t)i * 4;
            if (p[0] != 0.0 || p[1] != 0.0 || p[2] != 0.0 || p[3] != 1.0)
                ident = 0;
        }
        nempty += e == 1;
        if (e == 1 && !ident)
            wrong++;
        if (e == 0 && !ident)
            nonid_nonempty++;
        sf_fframe_free(&fr[b]);
    }
    check(nempty >= 56 && wrong == 0, "empty-blocks-identity",
          "%d of 64 blocks empty under the TF, %d of them not the identity", nempty, wrong);
    check(nonid_nonempty >= 1, "empty-blocks-negative", "%d non-empty blocks do render something (not flagged)",
          nonid_nonempty);
    check(sf_render_block_is_empty(r, 64) == -1, "empty-blocks-bad-id", "block 64 of 64 is an error");
    free(fr);
    sf_renderer_free(r);
    free(s.vol.data);
}

/* One block rendered from a sub-box volume holding only its voxels and ghosts (as
 * an MPI rank would read it) equals the same block rendered from the whole volume. */
static void test_subbox(const scene *s)
{
    sf_camera c;
    const char *cname;
    camera_of(s, 2, &c, &cname);
    sf_render_opts o = s->o;
    o.grid[0] = 3;
    o.grid[1] = 2;
    o.grid[2] = 2;
    sf_err err;
    sf_renderer *r;
    if (sf_renderer_new(&s->vol, &s->tf, &o, &r, &err))
        return;
    int blk = 1 + 3 * 1 + 6 * 1; /* an interior-ish block (1,1,1) */
    sf_fframe whole, part;
    sf_render_block(r, &c, blk, &whole, &err);
    int below[3], above[3];
    sf_volume sub;
    int sub_rc = render_subbox(r, o.grid, &s->vol, blk, &sub, below, above);
    sf_renderer_free(r);
    if (sub_rc)
        sf_err_set(&err, "sub-box: out of memory");
    memcpy(o.volume_dims, s->vol.dims, sizeof o.volume_dims);
    if (sub_rc || sf_renderer_new(&sub, &s->tf, &o, &r, &err) || sf_render_block(r, &c, blk, &part, &err)) {
        check(0, "subbox", "%s", err.msg);
    } else {
        check(same_bits(&whole, &part), "subbox-own-voxels",
              "%s block %d from a %dx%dx%d sub-box (ghosts %d,%d,%d below, %d,%d,%d above) == whole volume",
              s->name, blk, sub.dims[0], sub.dims[1], sub.dims[2], below[0], below[1], below[2], above[0], above[1],
              above[2]);
        sf_fframe_free(&part);
        /* Too small a sub-box is refused with a message, not read past its end. */
        int other = 0;
        int rc = sf_render_block(r, &c, other, &part, &err);
        check(rc == -1 && strstr(err.msg, "sub-box") != NULL, "subbox-too-small", "block 0 from that sub-box: %s",
              rc ? err.msg : "accepted");
        if (rc == 0)
            sf_fframe_free(&part);
    }
    sf_renderer_free(r);
    sf_fframe_free(&whole);
    free(sub.data);
}

int main(void)
{
    int dims[3] = {32, 32, 32}, dims2[3] = {30, 27, 33};
    double sp1[3] = {1, 1, 1}, sp2[3] = {1.0, 1.2, 0.8};
    scene s[3];

    s[0].name = "ml-post-shaded";
    make_vol(&s[0].vol, dims, sp1, f_ml);
    tf_ramp(&s[0].tf, 0.2, 0.9, 0.25);
    sf_render_opts_default(&s[0].o);
    s[0].o.width = s[0].o.height = IMG;
    s[0].o.step = 0.5;
    s[0].o.et_threshold = 0.0;

    s[1].name = "shells-pre-gradopacity-aniso";
    make_vol(&s[1].vol, dims2, sp2, f_shells);
    tf_ramp(&s[1].tf, 0.3, 1.0, 0.4);
    sf_render_opts_default(&s[1].o);
    s[1].o.width = s[1].o.height = IMG;
    s[1].o.step = 0.7;
    s[1].o.et_threshold = 0.0;
    s[1].o.classify = SF_CLASSIFY_PRE;
    s[1].o.gradient_opacity = 1;
    s[1].o.light[0] = 1.0;
    s[1].o.light[1] = -1.0;
    s[1].o.light[2] = 2.0;

    s[2].name = "shells-isosurface";
    make_vol(&s[2].vol, dims, sp1, f_shells);
    tf_ramp(&s[2].tf, 0.0, 1.0, 1.0);
    sf_render_opts_default(&s[2].o);
    s[2].o.width = s[2].o.height = IMG;
    s[2].o.step = 0.6;
    s[2].o.mode = SF_MODE_Z;
    s[2].o.isovalue = 0.5;

    for (int i = 0; i < 3; i++)
        test_decomposition(&s[i]);
    test_threads(&s[0]);
    test_threads(&s[2]);
    test_skip_and_et(&s[1], 1);
    /* Mostly empty space: a small ball in one corner, so most bricks are skipped. */
    scene sparse = s[0];
    sparse.name = "corner-ball-sparse";
    make_vol(&sparse.vol, dims, sp1, f_corner);
    tf_ramp(&sparse.tf, 0.1, 1.0, 0.6);
    test_skip_and_et(&sparse, 0);
    sparse.name = "corner-ball-sparse-brick2"; /* 16^3 bricks: long leaps across empty cubes */
    sparse.o.brick = 2;
    test_skip_and_et(&sparse, 1);
    free(sparse.vol.data);
    test_empty_blocks();
    test_subbox(&s[1]);
    test_subbox(&s[2]);
    for (int i = 0; i < 3; i++)
        free(s[i].vol.data);
    return check_exit();
}
