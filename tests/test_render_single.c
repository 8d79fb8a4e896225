/* test_render_single.c — precision single (renderer/raycast_single.c,
 * docs/error-model.md "Precision single").
 *
 * Within precision single, bit for bit: thread counts 1/2/3/7; empty-space skipping
 * on and off (and leaping two bricks too far is caught); the AVX2 build and the
 * baseline build; a block whose neighbours hold no content equals the single-block
 * render (its rays are grouped into other 4x2 lanes there); a block rendered from a
 * sub-box volume equals the whole-volume render. The float composite of N blocks
 * over the k-d tree equals the single-block render within the compositing
 * rounding bound. Against precision double: every pixel within the a-priori bound
 * of docs/error-model.md (unshaded, without and with early termination), and a
 * variant whose trilinear weights are rounded to 1/256 breaks that bound (the
 * check can fail); shaded, the measured difference stays below 1/4 display LSB
 * (not a proved bound: a normal's direction has none where the gradient vanishes).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"
#include "sf_check.h"
#include "sf_render.h"
#include "sf_synth.h"
#include "render_fixture.h"
#include "render_subbox.h"

static const double U = 0x1p-24, UD = 0x1p-53; /* unit roundoffs: float, double */

static int make_volume(int kind, sf_volume *v) { return fixture_volume(kind, v, "single_volume"); }

static void make_tf(sf_tf *tf) { fixture_tf(tf); }

static void opts_single(sf_render_opts *o, int shade)
{
    sf_render_opts_default(o);
    o->width = 37; /* odd: groups cut at the image and rectangle edges */
    o->height = 29;
    o->threads = 1;
    o->shading = shade;
    o->precision = SF_PRECISION_SINGLE;
}

/* Render every block; frames[] allocated (nblocks entries). */
static sf_fframe *render(sf_renderer *r, const sf_camera *cam)
{
    sf_err err;
    int nb = sf_renderer_nblocks(r);
    sf_fframe *ff = calloc((size_t)nb, sizeof *ff);
    if (!ff || sf_render_blocks(r, cam, NULL, ff, &err)) {
        check(0, "single_render", "%s", ff ? err.msg : "out of memory");
        free(ff);
        return NULL;
    }
    return ff;
}

static void free_frames(sf_fframe *ff, int nb)
{
    for (int b = 0; ff && b < nb; b++)
        sf_fframe_free(&ff[b]);
    free(ff);
}

static long differ(const sf_fframe *a, const sf_fframe *b)
{
    long n = 0;
    for (int i = 0; i < a->width * a->height; i++)
        n += memcmp(a->px + 4 * (size_t)i, b->px + 4 * (size_t)i, 4 * sizeof(double)) != 0;
    return n;
}

static sf_renderer *renderer(const sf_volume *v, const sf_tf *tf, const sf_render_opts *o)
{
    sf_renderer *r;
    sf_err err;
    if (sf_renderer_new(v, tf, o, &r, &err)) {
        check(0, "single_renderer", "%s", err.msg);
        return NULL;
    }
    return r;
}

/* Threads, skipping and the two builds, one block and four. */
static void bits_within_single(void)
{
    long bad_threads = 0, bad_skip = 0, bad_build = 0, runs = 0;
    long long skipped = 0, samples = 0;
    long wrong_skip = 0;
    int have_avx2 = sf_cpu_avx2();
    for (int kind = 0; kind < 2; kind++) {
        sf_volume v;
        if (make_volume(kind, &v))
            return;
        sf_tf tf;
        make_tf(&tf);
        for (int cfg = 0; cfg < 8; cfg++) {
            sf_render_opts o;
            opts_single(&o, cfg & 1);
            o.step = cfg & 2 ? 0.7 : 0.0;
            o.et_threshold = cfg & 4 ? 0.0 : 0.02;
            o.grid[0] = o.grid[1] = kind ? 2 : 1;
            for (int persp = 0; persp < 2; persp++) {
                sf_camera cam;
                sf_camera_orbit(v.dims, v.spacing, 3 + cfg, 17, 25.0, persp, &cam);
                sf_renderer *r = renderer(&v, &tf, &o);
                if (!r)
                    return;
                int nb = sf_renderer_nblocks(r);
                sf_fframe *ref = render(r, &cam);
                sf_render_stats st;
                sf_renderer_stats(r, &st);
                skipped += st.skipped;
                samples += st.samples;
                r->simd_avx2 = !r->simd_avx2 && have_avx2; /* the other build */
                sf_fframe *other = render(r, &cam);
                for (int b = 0; ref && other && b < nb; b++)
                    bad_build += differ(&ref[b], &other[b]);
                free_frames(other, nb);
                sf_renderer_free(r);
                int th[2] = {2, 7};
                for (int i = 0; i < 2; i++) {
                    sf_render_opts ot = o;
                    ot.threads = th[i];
                    r = renderer(&v, &tf, &ot);
                    sf_fframe *f = r ? render(r, &cam) : NULL;
                    for (int b = 0; ref && f && b < nb; b++)
                        bad_threads += differ(&ref[b], &f[b]);
                    free_frames(f, nb);
                    sf_renderer_free(r);
                }
                sf_render_opts os = o;
                os.empty_skip = 0;
                r = renderer(&v, &tf, &os);
                sf_fframe *f = r ? render(r, &cam) : NULL;
                for (int b = 0; ref && f && b < nb; b++)
                    bad_skip += differ(&ref[b], &f[b]);
                free_frames(f, nb);
                sf_renderer_free(r);
                r = renderer(&v, &tf, &o); /* leaping two bricks too far must show */
                if (r) {
                    r->test_skip_extra = 2;
                    f = render(r, &cam);
                    for (int b = 0; ref && f && b < nb; b++)
                        wrong_skip += differ(&ref[b], &f[b]);
                    free_frames(f, nb);
                    sf_renderer_free(r);
                }
                free_frames(ref, nb);
                runs++;
            }
        }
        sf_volume_free(&v);
    }
    check(bad_threads == 0, "single_threads", "%ld renders at 1 thread against 2 and 7: %ld pixels differ in any bit",
          runs, bad_threads);
    check(bad_skip == 0 && skipped > 0, "single_skipping",
          "%ld renders with empty-space skipping on and off: %ld pixels differ in any bit (%lld of %lld lattice "
          "points skipped)",
          runs, bad_skip, skipped, samples);
    check(wrong_skip > 0, "single_skipping_detects", "leaping two bricks too far: %ld pixels differ (the check can fail)",
          wrong_skip);
    check(bad_build == 0, "single_avx2_baseline", "%ld renders, the %s: %ld pixels differ in any bit", runs,
          have_avx2 ? "AVX2 build against the baseline build" : "baseline build twice (no AVX2 on this CPU)",
          bad_build);
}

/* Blocks: a block whose neighbours are transparent equals the single-block render
 * bit for bit (0; -1: a renderer could not be made, the rest of blocks() skipped). */
static int blocks_one_of_two(const sf_volume *v, const sf_tf *tf)
{
    /* content only in x < 20: block 0 of a 2x1x1 grid holds all of it (its
     * neighbour's copy reaches one voxel back, to x = 19) */
    sf_volume half = *v;
    half.data = malloc(sizeof *half.data * (size_t)v->dims[0] * (size_t)v->dims[1] * (size_t)v->dims[2]);
    for (int z = 0; z < v->dims[2]; z++)
        for (int y = 0; y < v->dims[1]; y++)
            for (int x = 0; x < v->dims[0]; x++) {
                size_t i = (size_t)x + (size_t)v->dims[0] * ((size_t)y + (size_t)v->dims[1] * (size_t)z);
                half.data[i] = x < 19 ? v->data[i] : 0.0f;
            }
    long bad = 0, pixels = 0, nonempty = 0;
    for (int shade = 0; shade < 2; shade++)
        for (int persp = 0; persp < 2; persp++) {
            sf_render_opts o;
            opts_single(&o, shade);
            sf_camera cam;
            sf_camera_orbit(v->dims, v->spacing, 5, 17, 25.0, persp, &cam);
            sf_renderer *one = renderer(&half, tf, &o);
            o.grid[0] = 2;
            sf_renderer *two = renderer(&half, tf, &o);
            if (!one || !two)
                return -1;
            sf_fframe *a = render(one, &cam), *b = render(two, &cam);
            if (a && b) {
                nonempty += sf_render_block_is_empty(two, 1) != 1;
                bad += differ(&a[0], &b[0]);
                pixels += a[0].width * a[0].height;
            }
            free_frames(a, 1);
            free_frames(b, 2);
            sf_renderer_free(one);
            sf_renderer_free(two);
        }
    free(half.data);
    check(bad == 0 && pixels > 0 && nonempty == 0, "single_block_equals_one",
          "block 0 of 2 (block 1 transparent) against the single-block render, its rays in other lane groups: "
          "%ld of %ld pixels differ in any bit",
          bad, pixels);
    return 0;
}

/* Blocks: a block from a sub-box volume equals the whole-volume render (0; -1: the
 * renderer could not be made, the rest of blocks() skipped). */
static int blocks_subbox(const sf_volume *v, const sf_tf *tf)
{
    sf_render_opts o;
    opts_single(&o, 1);
    o.grid[0] = 3;
    o.grid[1] = o.grid[2] = 2;
    sf_camera cam;
    sf_camera_orbit(v->dims, v->spacing, 2, 17, 25.0, 0, &cam);
    sf_renderer *r = renderer(v, tf, &o);
    if (!r)
        return -1;
    int blk = 1 + 3 * 1 + 6 * 1;
    sf_fframe whole, part;
    sf_err err;
    int below[3], above[3];
    sf_volume sub;
    int ok = render_subbox(r, o.grid, v, blk, &sub, below, above) == 0;
    if (!ok)
        sf_err_set(&err, "sub-box: out of memory");
    ok = ok && sf_render_block(r, &cam, blk, &whole, &err) == 0;
    sf_renderer_free(r);
    memcpy(o.volume_dims, v->dims, sizeof o.volume_dims);
    if (ok && sf_renderer_new(&sub, tf, &o, &r, &err) == 0 && sf_render_block(r, &cam, blk, &part, &err) == 0) {
        check(differ(&whole, &part) == 0, "single_subbox", "block %d from a %dx%dx%d sub-box == whole volume", blk,
              sub.dims[0], sub.dims[1], sub.dims[2]);
        sf_fframe_free(&part);
    } else {
        check(0, "single_subbox", "%s", err.msg);
    }
    sf_renderer_free(r);
    if (ok)
        sf_fframe_free(&whole);
    free(sub.data);
    return 0;
}

/* Blocks: the composite of N blocks is within the compositing rounding of one block
 * (0; -1: a renderer could not be made). */
static int blocks_composite(const sf_volume *v, const sf_tf *tf)
{
    /* N blocks composited against one block: ET off, so only the float rounding of
     * the compositing differs, at most 10 u a composited sample (error-model.md) */
    int grids[4][3] = {{2, 1, 1}, {2, 2, 2}, {3, 2, 1}, {4, 4, 4}};
    double worst = 0.0, worst_ratio = 0.0;
    for (int gi = 0; gi < 4; gi++)
        for (int persp = 0; persp < 2; persp++) {
            sf_render_opts o;
            opts_single(&o, 1);
            o.et_threshold = 0.0;
            sf_camera cam;
            sf_camera_orbit(v->dims, v->spacing, 1 + gi, 17, 25.0, persp, &cam);
            sf_renderer *one = renderer(v, tf, &o);
            memcpy(o.grid, grids[gi], sizeof o.grid);
            sf_renderer *many = renderer(v, tf, &o);
            if (!one || !many)
                return -1;
            sf_fframe *a = render(one, &cam), *f = render(many, &cam);
            sf_render_stats st;
            sf_renderer_stats(one, &st);
            sf_kd kd;
            sf_err err;
            sf_kd_build(&kd, o.grid, NULL, &err);
            unsigned char *front = calloc((size_t)kd.nchips + 1, 1);
            sf_camera_kd_fronts(&cam, &kd, v->dims, v->spacing, front);
            sf_fframe **leaves = calloc((size_t)kd.nleaves, sizeof *leaves);
            for (int i = 0; i < kd.nleaves; i++)
                leaves[i] = &f[kd.node[kd.leaf_node[i]].block];
            sf_fframe comp;
            double nmax = 0.0; /* the longest run: the volume's diagonal in steps */
            for (int ax = 0; ax < 3; ax++)
                nmax += (double)(v->dims[ax] * v->dims[ax]) * v->spacing[ax] * v->spacing[ax];
            nmax = sqrt(nmax) / sf_renderer_opts(one)->step + 2.0;
            double bound = 10.0 * U * nmax;
            if (a && f && sf_fframe_composite(&kd, front, leaves, &comp, &err) == 0) {
                for (int i = 0; i < comp.width * comp.height * 4; i++) {
                    double d = fabs(comp.px[i] - a[0].px[i]);
                    worst = d > worst ? d : worst;
                    worst_ratio = d / bound > worst_ratio ? d / bound : worst_ratio;
                }
                sf_fframe_free(&comp);
            }
            free(leaves);
            free(front);
            sf_kd_free(&kd);
            free_frames(a, 1);
            free_frames(f, sf_renderer_nblocks(many));
            sf_renderer_free(one);
            sf_renderer_free(many);
        }
    check(worst_ratio <= 1.0, "single_blocks_composite",
          "grids 2x1x1 2x2x2 3x2x1 4x4x4, parallel and perspective: composite vs one block max %.3g, %.3g of the "
          "bound 10 u n",
          worst, worst_ratio);
    return 0;
}

/* Blocks: a block whose neighbours are transparent equals the single-block render
 * bit for bit; a block from a sub-box volume equals the whole-volume render; the
 * composite of N blocks is within the compositing rounding of one block. */
static void blocks(void)
{
    sf_volume v;
    if (make_volume(0, &v))
        return;
    sf_tf tf;
    make_tf(&tf);
    if (blocks_one_of_two(&v, &tf) || blocks_subbox(&v, &tf) || blocks_composite(&v, &tf))
        return;
    sf_volume_free(&v);
}

/* The a-priori bound of docs/error-model.md ("Precision single") on |single - double|
 * per pixel and lane, unshaded, post-classified trilinear: n composited samples
 * (at most the ray's run), each with opacity error ea and colour error ec, give
 * |dC| + |dT| <= n (2 ea + ec + 5 u). */
typedef struct bound_in {
    double M;         /* max |voxel| */
    double scale, d0; /* table x = (v - d0) * scale */
    double La, Lc;    /* largest step between neighbouring entries: opacity, colour */
    double amax, cmax;
    int n;            /* entries */
    double Lcorr;     /* Lipschitz constant of the opacity correction (1 without) */
} bound_in;

static double sample_bound(const bound_in *b, double *ea_out, double *ec_out)
{
    double dv = 21.0 * (U + UD) * b->M * (1.0 + 1e-6);
    double dx = b->scale * (dv + fabs(b->d0) * U) + 3.0 * U * (double)(b->n - 1) * (1.0 + 1e-6);
    double ea = b->Lcorr * (b->La * dx + 8.0 * U * b->amax) + (b->Lcorr != 1.0 ? U : 0.0);
    double ec = b->Lc * dx + 8.0 * U * b->cmax;
    if (ea_out)
        *ea_out = ea;
    if (ec_out)
        *ec_out = ec;
    return 2.0 * ea + ec + 5.0 * U;
}

static void bound_of(const sf_renderer *r, const sf_volume *v, bound_in *b)
{
    const sf_tf_lut *l = &r->lut;
    memset(b, 0, sizeof *b);
    size_t n = (size_t)v->dims[0] * (size_t)v->dims[1] * (size_t)v->dims[2];
    for (size_t i = 0; i < n; i++)
        b->M = fabs((double)v->data[i]) > b->M ? fabs((double)v->data[i]) : b->M;
    b->scale = l->scale;
    b->d0 = l->d0;
    b->n = l->n;
    for (int i = 0; i < l->n; i++)
        for (int c = 0; c < 4; c++) {
            double e = l->rgba[4 * i + c], d = fabs(l->rgba[4 * i + 4 + c] - e);
            if (c == 3) {
                b->La = d > b->La ? d : b->La;
                b->amax = e > b->amax ? e : b->amax;
            } else {
                b->Lc = d > b->Lc ? d : b->Lc;
                b->cmax = e > b->cmax ? e : b->cmax;
            }
        }
    double rr = r->alpha_exp;
    b->Lcorr = rr == 1.0 ? 1.0 : rr >= 1.0 ? rr : rr * pow(1.0 - b->amax, rr - 1.0);
}

typedef struct vs_result {
    double worst, worst_ratio; /* max |single - double|, and its largest ratio to the pixel's bound */
    long pixels;
    int same_runs;             /* rays and lattice points counted alike (the same runs without
                                  early termination) */
} vs_result;

/* single (possibly coarse) against double, one block: per pixel the bound from its
 * run length (2B + theta with early termination at theta). */
static void versus(const sf_volume *v, const sf_tf *tf, const sf_render_opts *os, const sf_camera *cam, int coarse,
                   vs_result *res)
{
    memset(res, 0, sizeof *res);
    sf_render_opts od = *os;
    od.precision = SF_PRECISION_DOUBLE;
    sf_renderer *rs = renderer(v, tf, os), *rd = renderer(v, tf, &od);
    if (!rs || !rd)
        return;
    rs->test_coarse_weights = coarse;
    sf_fframe *fs = render(rs, cam), *fd = render(rd, cam);
    sf_render_stats ss, sd;
    sf_renderer_stats(rs, &ss);
    sf_renderer_stats(rd, &sd);
    res->same_runs = ss.rays == sd.rays && (os->et_threshold > 0.0 || ss.samples == sd.samples);
    bound_in bi;
    bound_of(rs, v, &bi);
    double per = sample_bound(&bi, NULL, NULL);
    sf_view view;
    sf_err err;
    sf_block_data *bd;
    if (fs && fd && sf_view_make(cam, rs, &view, &err) == 0 && sf_block_data_get(rs, 0, &bd, &err) == 0) {
        for (int y = 0; y < fs[0].height; y++)
            for (int x = 0; x < fs[0].width; x++) {
                sf_ray_span span;
                sf_render_stats st;
                memset(&st, 0, sizeof st);
                double n = sf_ray_span_make(rs, bd, &view, x, y, &span, &st) ? (double)(span.k1 - span.k0 + 1) : 0.0;
                double B = n * per, theta = os->et_threshold, bound = theta > 0.0 ? 2.0 * B + theta : B;
                const double *a = sf_fframe_pixel(&fs[0], x, y), *b = sf_fframe_pixel(&fd[0], x, y);
                double d = 0.0;
                for (int c = 0; c < 4; c++)
                    d = fmax(d, fabs(a[c] - b[c]));
                res->worst = fmax(res->worst, d);
                if (bound > 0.0)
                    res->worst_ratio = fmax(res->worst_ratio, d / bound);
                else if (d > 0.0)
                    res->worst_ratio = INFINITY;
                res->pixels++;
            }
    }
    free_frames(fs, 1);
    free_frames(fd, 1);
    sf_renderer_free(rs);
    sf_renderer_free(rd);
}

static void against_double(void)
{
    double worst_ratio[2] = {0, 0}, worst[2] = {0, 0}, coarse_ratio = INFINITY, shaded = 0.0, coarse_shaded = 0.0;
    long pixels = 0, runs_differ = 0, runs = 0;
    double per_sample = 0.0, ea = 0.0, ec = 0.0;
    for (int kind = 0; kind < 2; kind++) {
        sf_volume v;
        if (make_volume(kind, &v))
            return;
        sf_tf tf;
        make_tf(&tf);
        for (int cfg = 0; cfg < 4; cfg++) {
            sf_render_opts o;
            opts_single(&o, 0);
            o.step = cfg & 1 ? 0.7 : 0.0;
            int et = cfg >> 1 & 1;
            o.et_threshold = et ? 0.02 : 0.0;
            for (int persp = 0; persp < 2; persp++) {
                sf_camera cam;
                sf_camera_orbit(v.dims, v.spacing, 3 + cfg, 17, 25.0, persp, &cam);
                vs_result res;
                versus(&v, &tf, &o, &cam, 0, &res);
                worst_ratio[et] = fmax(worst_ratio[et], res.worst_ratio);
                worst[et] = fmax(worst[et], res.worst);
                pixels += res.pixels;
                runs_differ += !res.same_runs;
                runs++;
                if (!et) { /* the coarse variant: its largest ratio over the same renders */
                    vs_result c;
                    versus(&v, &tf, &o, &cam, 1, &c);
                    coarse_ratio = coarse_ratio == INFINITY ? c.worst_ratio : fmax(coarse_ratio, c.worst_ratio);
                }
                if (cfg == 0 && kind == 0 && persp == 0) {
                    sf_renderer *r = renderer(&v, &tf, &o);
                    bound_in bi;
                    bound_of(r, &v, &bi);
                    per_sample = sample_bound(&bi, &ea, &ec);
                    sf_renderer_free(r);
                }
                sf_render_opts os = o; /* shaded: measured only */
                os.shading = 1;
                vs_result s, sc;
                versus(&v, &tf, &os, &cam, 0, &s);
                versus(&v, &tf, &os, &cam, 1, &sc);
                shaded = fmax(shaded, s.worst);
                coarse_shaded = fmax(coarse_shaded, sc.worst);
            }
        }
        sf_volume_free(&v);
    }
    check(worst_ratio[0] <= 1.0 && pixels > 0, "single_bound",
          "unshaded, no early termination, %ld pixels over 2 volumes x 2 steps x 2 projections: max |single - double| "
          "%.3g, at most %.3g of the pixel's bound n (2 ea + ec + 5u) (ML: ea %.3g, ec %.3g, %.3g a sample)",
          pixels, worst[0], worst_ratio[0], ea, ec, per_sample);
    check(runs_differ == 0, "single_runs", "%ld renders: the rays and their runs of lattice points are precision "
          "double's in %ld", runs, runs - runs_differ);
    check(worst_ratio[1] <= 1.0, "single_bound_et",
          "unshaded, early termination at 0.02: max |single - double| %.3g, at most %.3g of 2B + theta", worst[1],
          worst_ratio[1]);
    check(coarse_ratio > 1.0, "single_bound_detects",
          "weights rounded to 1/256: the difference reaches %.3g times the bound (the check can fail)", coarse_ratio);
    check(shaded < 0.25 / 255.0 && coarse_shaded >= 0.25 / 255.0, "single_shaded",
          "shaded (measured, no a-priori bound): max |single - double| %.3g (< 1/4 display LSB = %.3g); weights "
          "rounded to 1/256 give %.3g",
          shaded, 0.25 / 255.0, coarse_shaded);
}

int main(void)
{
    bits_within_single();
    blocks();
    against_double();
    return check_exit();
}
