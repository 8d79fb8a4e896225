/* test_render_stats.c — the renderer's counters (sf_renderer_stats: rays, lattice
 * points visited, skipped, classified, rays stopped early) against an independent
 * count.
 *
 * The independent count walks, for every pixel of the image and every block, every
 * lattice index k over the whole volume's depth (no slab clip, no owned run, no
 * leaps): sample k of ray (x, y) sits at o/sp + (t_base + k step) d/sp (the global
 * lattice, docs/renderer.md "Geometry"), a block owns it when lo <= p < hi and
 * p <= N-1 on every axis (and t > 0 in perspective). An owned point is skipped when
 * its cell's brick (8^3 cells from the block's lo, read with the +1 voxel) holds no
 * voxel of non-zero opacity, otherwise classified; its opacity comes from this
 * file's own trilinear interpolation and transfer function, composited front to
 * back, and the ray stops at the first T < threshold. A block whose voxels, ghosts
 * included, are all transparent is not cast when skipping is on. A ray is counted
 * when its line meets the block's closed box [lo, min(hi, N-1)].
 *
 * The volume is binary (0 or 4095) with known empty regions: two boxes and one
 * voxel of content, so that with a 2x2x1 grid one block is empty, bricks are
 * empty or not by construction, and an interior sample's opacity is exactly 0.5
 * (T = 2^-n). The early-termination threshold is chosen from a list so that no
 * ray's T comes within 0.1 % of it (so that the float arithmetic of precision
 * single, or the tables' rounding, cannot move a stop); the test reports which.
 *
 * Compared exactly, in precision double (the 2x2 quad march and, with nearest
 * interpolation and pre-classification, the one-ray loop) and precision single
 * (the 4x2 float march), shading on and off, skipping on and off, early
 * termination on and off, parallel and perspective, steps with and without opacity
 * correction, 1 and 4 blocks, 1 and 2 threads. The check can fail: with the
 * renderer's test hook test_leap_count = 1 (one more `skipped` at every leap, the
 * mutant of raycast.c's leap that passed every other test) each of the three
 * marches disagrees with the independent count (counts_detect_* below).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"
#include "sf_check.h"
#include "sf_render.h"

#define NX 43
#define NY 38
#define NZ 46
#define VMAX 4095.0f
#define BRICK 8

static float vol_data[NX * NY * NZ];

static float voxel(int x, int y, int z) { return vol_data[x + NX * (y + NY * z)]; }

static void fill_box(int x0, int x1, int y0, int y1, int z0, int z1)
{
    for (int z = z0; z <= z1; z++)
        for (int y = y0; y <= y1; y++)
            for (int x = x0; x <= x1; x++)
                vol_data[x + NX * (y + NY * z)] = VMAX;
}

static void make_volume(sf_volume *v)
{
    memset(vol_data, 0, sizeof vol_data);
    fill_box(10, 16, 8, 14, 12, 20);  /* block (x low, y low) of a 2x2x1 grid */
    fill_box(28, 34, 24, 30, 30, 38); /* block (x high, y high) */
    fill_box(5, 5, 30, 30, 5, 5);     /* one voxel in block (x low, y high) */
    memset(v, 0, sizeof *v);
    v->dims[0] = NX;
    v->dims[1] = NY;
    v->dims[2] = NZ;
    v->spacing[0] = 1.0;
    v->spacing[1] = 1.2;
    v->spacing[2] = 0.9;
    v->data = vol_data;
    v->vmin = 0.0;
    v->vmax = VMAX;
    snprintf(v->name, sizeof v->name, "binary boxes %dx%dx%d", NX, NY, NZ);
}

/* Opacity per step0: 0 at 0, rising linearly to 0.5 at 256, 0.5 above. */
static double tf_alpha(double v) { return v <= 0.0 ? 0.0 : v >= 256.0 ? 0.5 : 0.5 * v / 256.0; }

static void make_tf(sf_tf *tf)
{
    memset(tf, 0, sizeof *tf);
    sf_tf_add_color(tf, 0.0, 0.2, 0.4, 0.9, NULL);
    sf_tf_add_color(tf, VMAX, 1.0, 0.9, 0.3, NULL);
    sf_tf_add_alpha(tf, 0.0, 0.0, NULL);
    sf_tf_add_alpha(tf, 256.0, 0.5, NULL);
    sf_tf_add_alpha(tf, VMAX, 0.5, NULL);
}

/* Trilinear value at p (voxel coordinates, inside [0, N-1]), i1 clamped to N-1. */
static double trilinear(const double p[3])
{
    const int n[3] = {NX, NY, NZ};
    int i0[3], i1[3];
    double f[3];
    for (int a = 0; a < 3; a++) {
        i0[a] = (int)floor(p[a]);
        if (i0[a] > n[a] - 1)
            i0[a] = n[a] - 1;
        i1[a] = i0[a] + 1 < n[a] ? i0[a] + 1 : n[a] - 1;
        f[a] = p[a] - (double)i0[a];
    }
    double acc = 0.0;
    for (int c = 0; c < 8; c++) {
        double w = 1.0;
        int q[3];
        for (int a = 0; a < 3; a++) {
            int hi = c >> a & 1;
            q[a] = hi ? i1[a] : i0[a];
            w *= hi ? f[a] : 1.0 - f[a];
        }
        acc += w * (double)voxel(q[0], q[1], q[2]);
    }
    return acc;
}

/* 1 when every voxel of [a0, a1] (per axis, clamped to the volume) is 0. */
static int region_zero(const int a0[3], const int a1[3])
{
    const int n[3] = {NX, NY, NZ};
    int lo[3], hi[3];
    for (int a = 0; a < 3; a++) {
        lo[a] = a0[a] < 0 ? 0 : a0[a];
        hi[a] = a1[a] > n[a] - 1 ? n[a] - 1 : a1[a];
    }
    for (int z = lo[2]; z <= hi[2]; z++)
        for (int y = lo[1]; y <= hi[1]; y++)
            for (int x = lo[0]; x <= hi[0]; x++)
                if (voxel(x, y, z) != 0.0f)
                    return 0;
    return 1;
}

typedef struct {
    long long rays, samples, classified, skipped, terminated;
    long long near_threshold; /* composited samples whose T lies within 0.1 % of the threshold */
    long long blocks_not_cast; /* empty blocks (skipping on) */
} counts;

/* What every ray of one block's count needs. */
typedef struct walk {
    const sf_render_opts *o;
    sf_view v;
    double sp[3], step, aexp, thr;
    long long kmin, kmax;
    int lo[3], hi[3], shi[3], nb[3];
    const unsigned char *bempty; /* per brick of the block: empty */
} walk;

/* The block's bricks: empty when the brick's cells plus the +1 voxel are all 0. */
static unsigned char *brick_emptiness(const walk *w)
{
    const int *lo = w->lo, *hi = w->hi, *nb = w->nb;
    unsigned char *bempty = calloc((size_t)nb[0] * (size_t)nb[1] * (size_t)nb[2], 1);
    if (!bempty)
        return NULL;
    for (int bz = 0; bz < nb[2]; bz++)
        for (int by = 0; by < nb[1]; by++)
            for (int bx = 0; bx < nb[0]; bx++) {
                int bb[3] = {bx, by, bz}, a0[3], a1[3];
                for (int a = 0; a < 3; a++) {
                    a0[a] = lo[a] + BRICK * bb[a];
                    int last_cell = lo[a] + BRICK * bb[a] + BRICK - 1;
                    last_cell = last_cell < hi[a] - 1 ? last_cell : hi[a] - 1;
                    a1[a] = last_cell + 1;
                }
                bempty[bx + nb[0] * (by + nb[1] * bz)] = (unsigned char)region_zero(a0, a1);
            }
    return bempty;
}

/* The ray's line meets the block's closed box. */
static int meets_box(const walk *w, const double ov[3], const double dv[3])
{
    double t0 = -INFINITY, t1 = INFINITY;
    for (int a = 0; a < 3; a++) {
        if (dv[a] == 0.0) {
            if (!(ov[a] >= (double)w->lo[a] && ov[a] <= (double)w->shi[a]))
                return 0;
            continue;
        }
        double ta = ((double)w->lo[a] - ov[a]) / dv[a], tb = ((double)w->shi[a] - ov[a]) / dv[a];
        t0 = fmax(t0, fmin(ta, tb));
        t1 = fmin(t1, fmax(ta, tb));
    }
    return t0 <= t1;
}

/* Every lattice point of one ray that the block owns, in order, counted. */
static void walk_ray(const walk *w, const double ov[3], const double dv[3], counts *out)
{
    const int n[3] = {NX, NY, NZ};
    double T = 1.0;
    for (long long k = w->kmin; k <= w->kmax; k++) {
        double t = w->v.t_base + (double)k * w->step, p[3];
        if (w->v.perspective && !(t > 0.0))
            continue;
        int own = 1;
        for (int a = 0; a < 3; a++) {
            p[a] = ov[a] + t * dv[a];
            own &= p[a] >= (double)w->lo[a] && p[a] < (double)w->hi[a] && p[a] <= (double)(n[a] - 1);
        }
        if (!own)
            continue;
        out->samples++;
        int bb[3];
        for (int a = 0; a < 3; a++)
            bb[a] = ((int)floor(p[a]) - w->lo[a]) / BRICK;
        if (w->o->empty_skip && w->bempty[bb[0] + w->nb[0] * (bb[1] + w->nb[1] * bb[2])]) {
            out->skipped++;
            continue;
        }
        out->classified++;
        double a = tf_alpha(trilinear(p));
        if (a > 0.0 && w->aexp != 1.0)
            a = -expm1(w->aexp * log1p(-a));
        T *= 1.0 - a;
        if (w->thr > 0.0 && fabs(T - w->thr) <= 1e-3 * w->thr)
            out->near_threshold++;
        if (T < w->thr) {
            out->terminated++;
            break;
        }
    }
}

/* One block's count: every pixel's ray. Returns -1 on a failure (reported). */
static int count_block(walk *w, const sf_block_data *b, const int below[3], const int above[3], counts *out)
{
    const int n[3] = {NX, NY, NZ};
    int glo[3], ghi[3];
    for (int a = 0; a < 3; a++) {
        w->lo[a] = b->lo[a];
        w->hi[a] = b->hi[a];
        w->shi[a] = w->hi[a] < n[a] - 1 ? w->hi[a] : n[a] - 1;
        glo[a] = w->lo[a] - below[a];
        ghi[a] = w->hi[a] - 1 + above[a];
        w->nb[a] = (w->hi[a] - w->lo[a] + BRICK - 1) / BRICK;
    }
    if (w->o->empty_skip && region_zero(glo, ghi)) { /* an empty block is not cast */
        out->blocks_not_cast++;
        return 0;
    }
    unsigned char *bempty = brick_emptiness(w);
    if (!bempty) {
        check(0, "counts_alloc", "out of memory");
        return -1;
    }
    w->bempty = bempty;
    for (int y = 0; y < w->o->height; y++)
        for (int x = 0; x < w->o->width; x++) {
            double ow[3], dw[3], ov[3], dv[3];
            sf_view_ray(&w->v, x, y, ow, dw);
            for (int a = 0; a < 3; a++) {
                ov[a] = ow[a] / w->sp[a];
                dv[a] = dw[a] / w->sp[a];
            }
            if (!meets_box(w, ov, dv))
                continue;
            out->rays++;
            walk_ray(w, ov, dv, out);
        }
    free(bempty);
    return 0;
}

/* The independent count of one render: renderer r (for its resolved options, its
 * blocks' boxes and its view of cam), threshold thr (0 = none). */
static void count_independent(sf_renderer *r, const sf_camera *cam, double thr, counts *out)
{
    memset(out, 0, sizeof *out);
    walk w;
    memset(&w, 0, sizeof w);
    w.o = sf_renderer_opts(r);
    w.thr = thr;
    sf_err err;
    if (sf_view_make(cam, r, &w.v, &err)) {
        check(0, "counts_view", "%s", err.msg);
        return;
    }
    for (int a = 0; a < 3; a++)
        w.sp[a] = r->sp[a];
    w.step = w.o->step;
    double minsp = fmin(w.sp[0], fmin(w.sp[1], w.sp[2]));
    w.aexp = w.step / minsp;
    /* the lattice indices that can reach the volume: t_base is at the centre's depth
     * (parallel) or distance (perspective), so |t - t_base| < the diagonal covers it,
     * and in perspective every t > 0 before the centre */
    double diam = sqrt(pow((NX - 1) * w.sp[0], 2) + pow((NY - 1) * w.sp[1], 2) + pow((NZ - 1) * w.sp[2], 2));
    w.kmin = (long long)floor((-diam - (w.v.perspective ? w.v.t_base : 0.0)) / w.step) - 2;
    w.kmax = (long long)ceil(diam / w.step) + 2;
    int below[3], above[3];
    sf_render_ghost(r, below, above);
    for (int bi = 0; bi < sf_renderer_nblocks(r); bi++) {
        const sf_block_data *b = r->bd[bi];
        if (!b) {
            check(0, "counts_blocks", "block %d has no copy after the render", bi);
            return;
        }
        if (count_block(&w, b, below, above, out))
            return;
    }
}

static int counts_equal(const counts *c, const sf_render_stats *s)
{
    return c->rays == s->rays && c->samples == s->samples && c->classified == s->classified &&
           c->skipped == s->skipped && c->terminated == s->terminated;
}

/* Render once with renderer r; its stats. 0 on success. */
static int render_stats(sf_renderer *r, const sf_camera *cam, sf_render_stats *st)
{
    sf_err err;
    int nb = sf_renderer_nblocks(r);
    sf_fframe *ff = calloc((size_t)nb, sizeof *ff);
    int rc = !ff || sf_render_blocks(r, cam, NULL, ff, &err);
    if (rc)
        check(0, "counts_render", "%s", ff ? err.msg : "out of memory");
    for (int b = 0; ff && b < nb; b++)
        sf_fframe_free(&ff[b]);
    free(ff);
    if (!rc)
        sf_renderer_stats(r, st);
    return rc;
}

/* The first threshold of the list at which no ray's T comes within 0.1 % of it. */
static double pick_threshold(sf_renderer *r, const sf_camera *cam)
{
    static const double cand[] = {0.1, 0.09, 0.11, 0.13, 0.07, 0.17, 0.21, 0.3};
    for (size_t i = 0; i < sizeof cand / sizeof cand[0]; i++) {
        counts c;
        count_independent(r, cam, cand[i], &c);
        if (c.near_threshold == 0)
            return cand[i];
    }
    return -1.0;
}

enum { PATH_QUAD, PATH_ONE_RAY, PATH_SINGLE, NPATHS };
static const char *const path_name[NPATHS] = {"precision double, quad march", "precision double, one-ray loop",
                                              "precision single, 4x2 float march"};

/* The tally of every render of one path. */
typedef struct tally {
    long runs[NPATHS], bad[NPATHS], leap_runs[NPATHS], caught[NPATHS];
    long no_threshold;
    counts tot[NPATHS];
    char first_bad[NPATHS][300];
    double thresholds_used[8];
    int nthr;
} tally;

/* Run RUN's options: its path and bits of its configuration. */
static void run_opts(int run, sf_render_opts *o, int *et, int *persp)
{
    int path = run / 64, cfg = run % 64;
    int shade = cfg & 1, skip = !(cfg >> 2 & 1), grid = cfg >> 4 & 1, corrected = cfg >> 5 & 1;
    *et = cfg >> 1 & 1;
    *persp = cfg >> 3 & 1;
    if (path == PATH_ONE_RAY)
        *et = 0; /* nearest / pre-classification: the opacities are not this file's model */
    sf_render_opts_default(o);
    o->width = 48;
    o->height = 40;
    o->threads = 1 + ((cfg ^ cfg >> 3) & 1);
    o->shading = shade;
    o->empty_skip = skip;
    o->step = corrected ? 0.7 : 0.0; /* 0.7: not step0, with opacity correction; 0: one voxel */
    o->grid[0] = o->grid[1] = grid ? 2 : 1;
    o->precision = path == PATH_SINGLE ? SF_PRECISION_SINGLE : SF_PRECISION_DOUBLE;
    if (path == PATH_ONE_RAY) {
        if (cfg & 2)
            o->classify = SF_CLASSIFY_PRE;
        else
            o->interp = SF_INTERP_NEAREST;
    }
    o->et_threshold = 0.0;
}

/* The renderer of options o, rendered once (which makes its block copies); with early
 * termination, again at a threshold no ray's T comes close to (*thr; 0 without). Returns
 * 1 when no such threshold was found (r freed), -1 on a failure (reported). */
static int renderer_for(const sf_volume *vol, const sf_tf *tf, sf_render_opts *o, int et, const sf_camera *cam,
                        sf_renderer **r, sf_render_stats *st, double *thr, tally *t)
{
    sf_err err;
    if (sf_renderer_new(vol, tf, o, r, &err))
        return check(0, "counts_renderer", "%s", err.msg), -1;
    if (render_stats(*r, cam, st))
        return -1;
    *thr = 0.0;
    if (!et)
        return 0;
    *thr = pick_threshold(*r, cam);
    sf_renderer_free(*r);
    if (*thr < 0.0) {
        t->no_threshold++;
        return 1;
    }
    o->et_threshold = *thr;
    if (sf_renderer_new(vol, tf, o, r, &err))
        return check(0, "counts_renderer", "%s", err.msg), -1;
    if (render_stats(*r, cam, st))
        return -1;
    int seen = 0;
    for (int i = 0; i < t->nthr; i++)
        seen |= t->thresholds_used[i] == *thr;
    if (!seen && t->nthr < 8)
        t->thresholds_used[t->nthr++] = *thr;
    return 0;
}

/* The independent count beside the renderer's, and the wrong variant's. */
static int compare_run(sf_renderer *r, const sf_camera *cam, double thr, int path, int cfg,
                       const sf_render_stats *st, tally *t)
{
    counts c;
    count_independent(r, cam, thr, &c);
    t->runs[path]++;
    t->tot[path].rays += c.rays;
    t->tot[path].samples += c.samples;
    t->tot[path].classified += c.classified;
    t->tot[path].skipped += c.skipped;
    t->tot[path].terminated += c.terminated;
    t->tot[path].blocks_not_cast += c.blocks_not_cast;
    if (!counts_equal(&c, st) && !t->bad[path]++)
        snprintf(t->first_bad[path], sizeof t->first_bad[path],
                 "cfg %d: rays %lld/%lld samples %lld/%lld classified %lld/%lld skipped %lld/%lld "
                 "terminated %lld/%lld (renderer/independent)",
                 cfg, st->rays, c.rays, st->samples, c.samples, st->classified, c.classified, st->skipped,
                 c.skipped, st->terminated, c.terminated);
    if (sf_renderer_opts(r)->empty_skip) { /* the wrong variant: one more `skipped` at every leap */
        r->test_leap_count = 1;
        sf_render_stats sm;
        if (render_stats(r, cam, &sm))
            return -1;
        t->leap_runs[path]++;
        t->caught[path] += !counts_equal(&c, &sm);
    }
    return 0;
}

static void report(const tally *t)
{
    const char *names[NPATHS] = {"counts_quad", "counts_one_ray", "counts_single"};
    const char *detect[NPATHS] = {"counts_detect_quad", "counts_detect_one_ray", "counts_detect_single"};
    for (int p = 0; p < NPATHS; p++) {
        const counts *tot = &t->tot[p];
        check(t->runs[p] > 0 && t->bad[p] == 0 && tot->skipped > 0 && tot->classified > 0 &&
                  tot->blocks_not_cast > 0 && (p == PATH_ONE_RAY || tot->terminated > 0),
              names[p],
              "%s: %ld renders, every counter equals the independent count in %ld (totals: %lld rays, %lld "
              "points visited, %lld skipped, %lld classified, %lld stopped early; %lld empty blocks not cast)%s%s",
              path_name[p], t->runs[p], t->runs[p] - t->bad[p], tot->rays, tot->samples, tot->skipped,
              tot->classified, tot->terminated, tot->blocks_not_cast, t->bad[p] ? "; first difference: " : "",
              t->first_bad[p]);
        check(t->leap_runs[p] > 0 && t->caught[p] == t->leap_runs[p], detect[p],
              "%s with one more `skipped` a leap: %ld of %ld renders differ from the independent count (the "
              "check can fail)",
              path_name[p], t->caught[p], t->leap_runs[p]);
    }
    char thl[128] = "";
    for (int i = 0; i < t->nthr; i++)
        snprintf(thl + strlen(thl), sizeof thl - strlen(thl), "%s%g", i ? ", " : "", t->thresholds_used[i]);
    check(t->no_threshold == 0 && t->nthr > 0, "counts_threshold",
          "early termination at %s: no ray's T within 0.1 %% of the threshold (%ld renders without such a "
          "threshold)",
          thl, t->no_threshold);
}

int main(void)
{
    sf_volume vol;
    make_volume(&vol);
    sf_tf tf;
    make_tf(&tf);
    static tally t;
    for (int run = 0; run < 64 * NPATHS; run++) {
        int path = run / 64, cfg = run % 64, et, persp;
        sf_render_opts o;
        run_opts(run, &o, &et, &persp);
        sf_camera cam;
        sf_camera_orbit(vol.dims, vol.spacing, 2 + run % 7, 13, 20.0 + (double)(run % 5) * 7.0, persp, &cam);
        sf_renderer *r;
        sf_render_stats st;
        double thr;
        int rc = renderer_for(&vol, &tf, &o, et, &cam, &r, &st, &thr, &t);
        if (rc < 0)
            return check_exit();
        if (rc > 0)
            continue;
        if ((path == PATH_SINGLE) != (r->single != 0)) {
            check(0, "counts_path", "cfg %d: precision single's march %s", cfg, r->single ? "taken" : "not taken");
            sf_renderer_free(r);
            continue;
        }
        if (compare_run(r, &cam, thr, path, cfg, &st, &t))
            return check_exit();
        sf_renderer_free(r);
    }
    report(&t);
    return check_exit();
}
