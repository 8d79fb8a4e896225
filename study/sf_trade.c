/* sf_trade.c — the speed-for-accuracy study of one scene (`semiframe trade`;
 * DESIGN.md "Speed for accuracy", docs/trade.md).
 *
 * Every knob is measured against one ground truth: a double-precision, single-block
 * render with a step 1/8 of the scene's, post-classification, no early termination,
 * no quantization, fine classification tables. Each measured point is an image of
 * the scene rendered with one knob changed from the scene's settings (the "default"
 * point); its error is that of the display image (root over the background) against
 * the ground truth's display image: PSNR over R,G,B with peak 1.0, and the largest
 * absolute error in 8-bit display LSBs (1/255). Times are medians of --reps renders
 * after one warm-up render (which builds the block copies, as a first frame would).
 *
 * Studies (tables written as TSV into --out, plus a markdown section, trade.md):
 *   renderer  step, early-termination threshold, nearest/trilinear, pre/post
 *             classification, image resolution (1/4, 1/2 rendered and upsampled
 *             bilinearly, as a progressive refinement shows them), thread count;
 *             one block, float composite: the renderer's error alone.
 *   chip      W in 8 10 12 16 24 x ROUND 0/1 on the scene's blocks: quantize, the
 *             C model of the tree, background — against the float composite of the
 *             same blocks (the chip's own error) and against the ground truth.
 *   blocks    1..512 blocks: render time of all blocks, C-model tree time, error of
 *             the W/ROUND display against the single-block float render.
 *   levels    the float reference tree and the bit-exact C model: time per frame
 *             (the RTL levels are timed by scripts/trade/levels.sh).
 * Figures are deterministic (same scene, same code => same numbers); times are not.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sf_file.h"
#include "sf_clock.h"
#include "sf_chip.h"
#include "sf_err.h"
#include "sf_frame.h"
#include "sf_png.h"
#include "sf_render.h"
#include "sf_scene.h"
#include "sf_pipeline.h"
#include "sf_metrics.h"
#include "sf_trade.h"
#include "sf_tree.h"

#define GT_LUT 65536 /* classification table entries of the ground truth */
#define MAX_SETS 64

typedef struct trade {
    sf_scene sc;
    sf_pipeline run;       /* the scene as `semiframe render` sees it (volume, TF, camera, opts) */
    sf_render_opts base;    /* the scene's renderer options, grid 1x1x1 */
    int reps;
    int progress;
    int gt_div;             /* ground truth step = scene step / gt_div */
    const char *out;        /* output directory */
    const char *only;       /* comma list of studies, NULL = all */
    double *gt;             /* ground truth display, width*height*SF_LANES (lane 3 unused) */
    double gt_ms;
    long long gt_samples;
    FILE *md;
} trade;

static int want(const trade *t, const char *study)
{
    if (!t->only)
        return 1;
    size_t n = strlen(study);
    for (const char *p = t->only; *p;) {
        const char *e = strchr(p, ',');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && !strncmp(p, study, n))
            return 1;
        if (!e)
            break;
        p = e + 1;
    }
    return 0;
}

static void progress(const trade *t, const char *fmt, const char *what)
{
    if (t->progress) {
        fprintf(stderr, fmt, what);
        fflush(stderr);
    }
}

/* CPU time of the whole process, every thread, in ms: much less sensitive than the
 * wall clock to other jobs on a shared machine (but blind to thread speed-up). */
static double cpu_now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* Error of display a against display b (both width*height*SF_LANES doubles, lane 3
 * ignored): PSNR (peak 1, capped at 999 for identical images) and max |error|. */
static void disp_error(const double *a, const double *b, size_t npx, double *psnr, double *maxabs)
{
    double sq = 0.0, m = 0.0;
    for (size_t i = 0; i < npx; i++)
        for (int c = 0; c < 3; c++) {
            double e = a[i * SF_LANES + (size_t)c] - b[i * SF_LANES + (size_t)c];
            sq += e * e;
            if (fabs(e) > m || e != e)
                m = fabs(e);
        }
    double mse = sq / (3.0 * (double)npx);
    *psnr = mse > 0.0 ? -10.0 * log10(mse) : SF_METRICS_PSNR_CAP;
    if (*psnr > SF_METRICS_PSNR_CAP)
        *psnr = SF_METRICS_PSNR_CAP;
    *maxabs = m;
}

/* A rendered point: the float root (composite of every block over the k-d tree) and
 * its display image, the blocks' float frames (kept when want_frames), timings. */
typedef struct point {
    sf_kd kd;
    unsigned char *front;
    sf_fframe *frames;      /* nblocks, when kept */
    int nblocks;
    sf_fframe root;
    double *disp;           /* display, width*height*SF_LANES */
    double ms;              /* median render time of all blocks (wall clock) */
    double cpu_ms;          /* median CPU time of the same renders (all threads) */
    double comp_ms;         /* median float composite time */
    sf_render_stats st;
} point;

static void point_free(point *p)
{
    for (int i = 0; p->frames && i < p->nblocks; i++)
        sf_fframe_free(&p->frames[i]);
    free(p->frames);
    free(p->front);
    free(p->disp);
    sf_fframe_free(&p->root);
    sf_kd_free(&p->kd);
    memset(p, 0, sizeof *p);
}

/* Render with options o: one warm-up render, then reps timed ones (reps 0: time the
 * warm-up itself). */
static int render_point(const trade *t, const sf_render_opts *o, int reps, int want_frames, point *p, sf_err *err)
{
    memset(p, 0, sizeof *p);
    sf_renderer *r = NULL;
    if (sf_renderer_new(&t->run.vol, &t->run.tf, o, &r, err))
        return -1;
    int nb = sf_renderer_nblocks(r), rc = -1;
    double times[64], ctimes[64], cpus[64];
    if (reps > 64)
        reps = 64;
    p->nblocks = nb;
    p->frames = calloc((size_t)nb, sizeof *p->frames);
    p->front = calloc((size_t)nb + 1, 1);
    sf_fframe **leaves = calloc((size_t)nb, sizeof *leaves);
    if (!p->frames || !p->front || !leaves) {
        sf_err_set(err, "trade: out of memory");
        goto done;
    }
    if (sf_kd_build(&p->kd, o->grid, NULL, err))
        goto done;
    sf_camera_kd_fronts(&t->run.cam, &p->kd, t->run.vol.dims, t->run.vol.spacing, p->front);
    for (int rep = 0; rep <= reps; rep++) {
        for (int i = 0; i < nb; i++)
            sf_fframe_free(&p->frames[i]);
        double t0 = sf_now_ms(), c0 = cpu_now_ms();
        if (sf_render_blocks(r, &t->run.cam, NULL, p->frames, err))
            goto done;
        double t1 = sf_now_ms(), c1 = cpu_now_ms();
        for (int i = 0; i < p->kd.nleaves; i++)
            leaves[i] = &p->frames[p->kd.node[p->kd.leaf_node[i]].block];
        sf_fframe_free(&p->root);
        if (sf_fframe_composite(&p->kd, p->front, leaves, &p->root, err))
            goto done;
        double t2 = sf_now_ms();
        if (rep > 0 || reps == 0) {
            int k = reps == 0 ? 0 : rep - 1;
            times[k] = t1 - t0;
            cpus[k] = c1 - c0;
            ctimes[k] = t2 - t1;
        }
    }
    p->ms = median(times, reps ? reps : 1);
    p->comp_ms = median(ctimes, reps ? reps : 1);
    p->cpu_ms = median(cpus, reps ? reps : 1);
    sf_renderer_stats(r, &p->st);
    sf_fframe bgd;
    if (sf_fframe_background(&p->root, t->run.sc.background, &bgd, err))
        goto done;
    size_t n = (size_t)bgd.width * (size_t)bgd.height * SF_LANES;
    p->disp = malloc(n * sizeof *p->disp);
    if (!p->disp) {
        sf_fframe_free(&bgd);
        sf_err_set(err, "trade: out of memory");
        goto done;
    }
    memcpy(p->disp, bgd.px, n * sizeof *p->disp);
    sf_fframe_free(&bgd);
    if (!want_frames) {
        for (int i = 0; i < nb; i++)
            sf_fframe_free(&p->frames[i]);
        free(p->frames);
        p->frames = NULL;
    }
    rc = 0;
done:
    free(leaves);
    sf_renderer_free(r);
    if (rc)
        point_free(p);
    return rc;
}

/* Bilinear upsampling of a low-resolution display (lw x lh) to w x h: the low pixel
 * centre (i+1/2) lands at full-resolution coordinate (i+1/2)*w/lw. */
static void upsample(const double *lo, int lw, int lh, double *hi, int w, int h)
{
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double fx = ((double)x + 0.5) * lw / w - 0.5, fy = ((double)y + 0.5) * lh / h - 0.5;
            fx = fx < 0 ? 0 : fx > lw - 1 ? lw - 1 : fx;
            fy = fy < 0 ? 0 : fy > lh - 1 ? lh - 1 : fy;
            int x0 = (int)fx, y0 = (int)fy, x1 = x0 + 1 < lw ? x0 + 1 : x0, y1 = y0 + 1 < lh ? y0 + 1 : y0;
            double ax = fx - x0, ay = fy - y0;
            for (int c = 0; c < SF_LANES; c++) {
                double a = lo[((size_t)y0 * lw + x0) * SF_LANES + c], b = lo[((size_t)y0 * lw + x1) * SF_LANES + c];
                double d = lo[((size_t)y1 * lw + x0) * SF_LANES + c], e = lo[((size_t)y1 * lw + x1) * SF_LANES + c];
                hi[((size_t)y * w + x) * SF_LANES + c] =
                    (1 - ay) * ((1 - ax) * a + ax * b) + ay * ((1 - ax) * d + ax * e);
            }
        }
}

static int write_png(const trade *t, const char *name, const double *disp, int w, int h, sf_err *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", t->out, name);
    unsigned char *rgb = malloc((size_t)w * h * 3);
    if (!rgb)
        return sf_err_set(err, "trade: out of memory");
    for (size_t i = 0; i < (size_t)w * h; i++)
        for (int c = 0; c < 3; c++)
            rgb[i * 3 + c] = (unsigned char)sf_unorm(disp[i * SF_LANES + c], 8);
    int rc = sf_png_write_rgb8(path, w, h, rgb, err);
    free(rgb);
    return rc;
}

static FILE *open_tsv(const trade *t, const char *name, const char *header, sf_err *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", t->out, name);
    FILE *f = fopen(path, "w");
    if (!f) {
        sf_err_set(err, "%s: cannot write", path);
        return NULL;
    }
    fprintf(f, "%s\n", header);
    return f;
}

/* ---------------------------------------------------------------- ground truth */

static int ground_truth(trade *t, sf_err *err)
{
    sf_render_opts o = t->base;
    o.step = t->base.step / t->gt_div;
    o.classify = SF_CLASSIFY_POST;
    o.interp = SF_INTERP_TRILINEAR;
    o.et_threshold = 0.0;
    o.lut_size = GT_LUT;
    o.grid[0] = o.grid[1] = o.grid[2] = 1;
    progress(t, "trade: %s: ground truth render...\n", t->sc.name);
    point p;
    if (render_point(t, &o, 0, 0, &p, err))
        return -1;
    t->gt = p.disp;
    p.disp = NULL;
    t->gt_ms = p.ms;
    t->gt_samples = p.st.samples;
    point_free(&p);
    return write_png(t, "gt.png", t->gt, o.width, o.height, err);
}

/* ---------------------------------------------------------------- renderer knobs */

typedef struct knob {
    const char *study, *label;
    sf_render_opts o;
    int scale;    /* image resolution divisor (1 = full) */
    int is_default;
} knob;

static int add_knob(knob *k, int *n, const char *study, const char *label, const sf_render_opts *o, int scale,
                    int is_default)
{
    if (*n >= 64)
        return -1;
    k[*n].study = study;
    k[*n].label = label;
    k[*n].o = *o;
    k[*n].scale = scale;
    k[*n].is_default = is_default;
    (*n)++;
    return 0;
}

/* The renderer knobs: the scene's settings, then each knob's values one at a time; returns
 * how many it wrote into k (at most 64). */
static int renderer_knobs(const trade *t, knob *k)
{
    int n = 0;
    const sf_render_opts *b = &t->base;
    sf_render_opts o;
    double minsp = t->run.vol.spacing[0];
    for (int a = 1; a < 3; a++)
        minsp = t->run.vol.spacing[a] < minsp ? t->run.vol.spacing[a] : minsp;
    double sc_step = t->sc.step;
    add_knob(k, &n, "default", "scene settings", b, 1, 1);
    static const double steps[] = {0.125, 0.25, 0.5, 1.0, 2.0};
    static const char *step_l[] = {"0.125", "0.25", "0.5", "1", "2"};
    for (int i = 0; i < 5; i++) {
        o = *b;
        o.step = steps[i] * minsp;
        add_knob(k, &n, "step", step_l[i], &o, 1, steps[i] == sc_step);
    }
    static const double ets[] = {0.0, 1.0 / 4096, 1.0 / 1024, 0.002, 0.01, 0.05, 0.1, 0.25};
    static const char *et_l[] = {"0", "1/4096", "1/1024", "0.002", "0.01", "0.05", "0.1", "0.25"};
    for (int i = 0; i < 8; i++) {
        o = *b;
        o.et_threshold = ets[i];
        add_knob(k, &n, "early_termination", et_l[i], &o, 1, ets[i] == b->et_threshold);
    }
    o = *b;
    o.interp = SF_INTERP_TRILINEAR;
    add_knob(k, &n, "interpolation", "trilinear", &o, 1, b->interp == SF_INTERP_TRILINEAR);
    o.interp = SF_INTERP_NEAREST;
    add_knob(k, &n, "interpolation", "nearest", &o, 1, b->interp == SF_INTERP_NEAREST);
    o = *b;
    o.classify = SF_CLASSIFY_POST;
    add_knob(k, &n, "classification", "post", &o, 1, b->classify == SF_CLASSIFY_POST);
    o.classify = SF_CLASSIFY_PRE;
    add_knob(k, &n, "classification", "pre", &o, 1, b->classify == SF_CLASSIFY_PRE);
    o = *b;
    o.precision = SF_PRECISION_DOUBLE;
    add_knob(k, &n, "precision", "double", &o, 1, b->precision == SF_PRECISION_DOUBLE);
    o.precision = SF_PRECISION_SINGLE;
    add_knob(k, &n, "precision", "single", &o, 1, b->precision == SF_PRECISION_SINGLE);
    static const int scales[] = {4, 2, 1};
    static const char *scale_l[] = {"1/4", "1/2", "full"};
    for (int i = 0; i < 3; i++) {
        o = *b;
        o.width = b->width / scales[i] > 0 ? b->width / scales[i] : 1;
        o.height = b->height / scales[i] > 0 ? b->height / scales[i] : 1;
        add_knob(k, &n, "resolution", scale_l[i], &o, scales[i], scales[i] == 1);
    }
    static const int threads[] = {1, 2, 4};
    static const char *thr_l[] = {"1", "2", "4"};
    for (int i = 0; i < 3; i++) {
        o = *b;
        o.threads = threads[i];
        add_knob(k, &n, "threads", thr_l[i], &o, 1, threads[i] == b->threads);
    }
    return n;
}

static int study_renderer(trade *t, sf_err *err)
{
    static knob k[64];
    const int n = renderer_knobs(t, k);
    const sf_render_opts *b = &t->base;
    FILE *f = open_tsv(t, "renderer.tsv", "study\tvalue\tdefault\tms\tpsnr_db\tmax_err_lsb8\tsamples\tclassified\tterminated\tcpu_ms",
                       err);
    if (!f)
        return -1;
    fprintf(t->md, "\n### Renderer knobs\n\nOne block, float composite, display over the background; each row changes "
                   "one knob from the scene's settings (marked *). Error against the ground truth; time = median of %d "
                   "renders (wall clock; CPU = the process's CPU time over all threads, steadier on a loaded machine)."
                   "\n\n| knob | value | ms/frame | CPU ms | PSNR dB | max err (1/255) | samples | classified | rays "
                   "terminated |\n|---|---|---:|---:|---:|---:|---:|---:|---:|\n",
            t->reps);
    int w = b->width, h = b->height;
    double *up = malloc((size_t)w * h * SF_LANES * sizeof *up);
    if (!up) {
        fclose(f);
        return sf_err_set(err, "trade: out of memory");
    }
    for (int i = 0; i < n; i++) {
        progress(t, "trade: renderer knob %s...\n", k[i].study);
        point p;
        if (render_point(t, &k[i].o, t->reps, 0, &p, err)) {
            free(up);
            fclose(f);
            return -1;
        }
        const double *img = p.disp;
        if (k[i].scale != 1) {
            upsample(p.disp, k[i].o.width, k[i].o.height, up, w, h);
            img = up;
        }
        double psnr, mx;
        disp_error(img, t->gt, (size_t)w * h, &psnr, &mx);
        fprintf(f, "%s\t%s\t%d\t%.3f\t%.3f\t%.4f\t%lld\t%lld\t%lld\t%.3f\n", k[i].study, k[i].label, k[i].is_default,
                p.ms, psnr, mx * 255.0, p.st.samples, p.st.classified, p.st.terminated, p.cpu_ms);
        fprintf(t->md, "| %s | %s%s | %.1f | %.1f | %.2f | %.2f | %lld | %lld | %lld |\n", k[i].study, k[i].label,
                k[i].is_default ? " *" : "", p.ms, p.cpu_ms, psnr, mx * 255.0, p.st.samples, p.st.classified,
                p.st.terminated);
        if (!strcmp(k[i].study, "default") && write_png(t, "default.png", img, w, h, err)) {
            point_free(&p);
            free(up);
            fclose(f);
            return -1;
        }
        point_free(&p);
    }
    free(up);
    fclose(f);
    return 0;
}

/* ---------------------------------------------------------------- chip: W x ROUND */

/* Quantize every block of p at W, composite with the C model of the tree, put the
 * background behind; the display in double (lane 3 unused) and the composite's time. */
static int chip_display(const trade *t, const point *p, int w, int round, double *disp, double *tree_ms, int *sat,
                        sf_err *err)
{
    int nb = p->nblocks, rc = -1;
    sf_frame *q = calloc((size_t)nb, sizeof *q), root, d;
    const sf_frame **leaves = calloc((size_t)p->kd.nleaves, sizeof *leaves);
    memset(&root, 0, sizeof root);
    memset(&d, 0, sizeof d);
    if (!q || !leaves) {
        sf_err_set(err, "trade: out of memory");
        goto done;
    }
    for (int i = 0; i < nb; i++)
        if (sf_fframe_quantize(&p->frames[i], w, &q[i], err))
            goto done;
    for (int i = 0; i < p->kd.nleaves; i++)
        leaves[i] = &q[p->kd.node[p->kd.leaf_node[i]].block];
    sf_chip_cfg cfg = {w, round};
    double times[64];
    int reps = t->reps > 64 ? 64 : t->reps;
    int any = 0;
    for (int rep = 0; rep < reps; rep++) {
        sf_frame_free(&root);
        double t0 = sf_now_ms();
        if (sf_tree_composite(&p->kd, leaves, p->front, SF_MODE_VOLUME, cfg, &root, NULL, &any, err))
            goto done;
        times[rep] = sf_now_ms() - t0;
    }
    *tree_ms = median(times, reps);
    int bsat = 0;
    if (sf_frame_background(&root, t->run.sc.background, round, &d, &bsat, err))
        goto done;
    *sat = any || bsat;
    sf_frame_to_double(&d, disp);
    rc = 0;
done:
    for (int i = 0; q && i < nb; i++)
        sf_frame_free(&q[i]);
    free(q);
    free(leaves);
    sf_frame_free(&root);
    sf_frame_free(&d);
    return rc;
}

static int study_chip(trade *t, sf_err *err)
{
    sf_render_opts o = t->base;
    memcpy(o.grid, t->sc.grid, sizeof o.grid);
    progress(t, "trade: %s: chip study (W x ROUND)...\n", t->sc.name);
    point p;
    if (render_point(t, &o, 0, 1, &p, err))
        return -1;
    size_t npx = (size_t)o.width * o.height;
    double *disp = malloc(npx * SF_LANES * sizeof *disp);
    FILE *f = open_tsv(t, "chip.tsv", "w\tround\tpsnr_chip_db\tmax_err_chip_lsb8\tmax_err_chip_lsbw\tpsnr_gt_db\t"
                                      "max_err_gt_lsb8\tsaturated\ttree_ms", err);
    if (!disp || !f) {
        free(disp);
        if (f)
            fclose(f);
        point_free(&p);
        return disp ? -1 : sf_err_set(err, "trade: out of memory");
    }
    double psnr_f, mx_f;
    disp_error(p.disp, t->gt, npx, &psnr_f, &mx_f);
    fprintf(t->md, "\n### Chip: lane width W and rounding\n\nThe scene's %dx%dx%d blocks rendered once in float "
                   "(scene settings); each block quantized to W bits, composited by the C model of the tree (bit-exact "
                   "with the RTL), background behind. *chip* = against the float composite of the same blocks (what "
                   "the chip alone adds); *total* = against the ground truth (the float composite itself is at %.2f dB, "
                   "max %.2f/255). Tree time: C model, median of %d.\n\n| W | ROUND | PSNR chip dB | max err chip "
                   "(1/255) | max err chip (W LSB) | PSNR total dB | max err total (1/255) | saturated | C-model tree "
                   "ms |\n|---:|---:|---:|---:|---:|---:|---:|---|---:|\n",
            o.grid[0], o.grid[1], o.grid[2], psnr_f, mx_f * 255, t->reps);
    static const int ws[] = {8, 10, 12, 16, 24};
    for (int wi = 0; wi < 5; wi++)
        for (int round = 1; round >= 0; round--) {
            double tree_ms = 0, pc, mc, pg, mg;
            int sat = 0;
            if (chip_display(t, &p, ws[wi], round, disp, &tree_ms, &sat, err)) {
                free(disp);
                fclose(f);
                point_free(&p);
                return -1;
            }
            disp_error(disp, p.disp, npx, &pc, &mc);
            disp_error(disp, t->gt, npx, &pg, &mg);
            double lsbw = mc * (double)sf_max(ws[wi]);
            fprintf(f, "%d\t%d\t%.3f\t%.4f\t%.3f\t%.3f\t%.4f\t%d\t%.3f\n", ws[wi], round, pc, mc * 255, lsbw, pg,
                    mg * 255, sat, tree_ms);
            fprintf(t->md, "| %d | %d | %.2f | %.3f | %.1f | %.2f | %.3f | %s | %.1f |\n", ws[wi], round, pc, mc * 255,
                    lsbw, pg, mg * 255, sat ? "YES" : "no", tree_ms);
        }
    free(disp);
    fclose(f);
    point_free(&p);
    return 0;
}

/* ---------------------------------------------------------------- block count */

static int study_blocks(trade *t, sf_err *err)
{
    static const int grids[][3] = {{1, 1, 1}, {2, 1, 1}, {2, 2, 1}, {2, 2, 2}, {4, 2, 2},
                                   {4, 4, 2}, {4, 4, 4}, {8, 4, 4}, {8, 8, 4}, {8, 8, 8}};
    FILE *f = open_tsv(t, "blocks.tsv", "blocks\tgrid\tdepth\trender_ms\tfloat_tree_ms\tctree_ms\tempty\tfloat_vs_single\t"
                                        "psnr_tree_db\tmax_err_tree_lsb8\tmax_err_tree_lsbw\tpsnr_chip_db\t"
                                        "max_err_chip_lsbw\trender_cpu_ms", err);
    if (!f)
        return -1;
    fprintf(t->md, "\n### Block count\n\nScene settings, every block rendered (no culling); *render* = all blocks, "
                   "median of %d. *float vs single* = max difference of the float composite over the blocks from the "
                   "single-block float render (rounding only without early termination; with it, each block stops on "
                   "its own T, so the difference can reach the threshold). *tree* = the W=%d ROUND=%d display (C model) "
                   "against the single-block float render; *chip* = the same display against the float composite of "
                   "the same blocks (the fixed-point tree alone).\n\n| blocks | grid | tree depth | render ms | float "
                   "tree ms | C-model tree ms | empty blocks | float vs single | PSNR tree dB | max err tree (1/255) | "
                   "max err tree (W LSB) | PSNR chip dB | max err chip (W LSB) | render CPU ms |\n"
                   "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
            t->reps, t->sc.w, t->sc.round);
    point single;
    sf_render_opts o = t->base;
    if (render_point(t, &o, 0, 0, &single, err)) {
        fclose(f);
        return -1;
    }
    size_t npx = (size_t)o.width * o.height;
    double *disp = malloc(npx * SF_LANES * sizeof *disp);
    if (!disp) {
        point_free(&single);
        fclose(f);
        return sf_err_set(err, "trade: out of memory");
    }
    for (int g = 0; g < 10; g++) {
        int ok = 1;
        for (int a = 0; a < 3; a++)
            ok &= grids[g][a] <= t->run.vol.dims[a];
        if (!ok)
            continue;
        memcpy(o.grid, grids[g], sizeof o.grid);
        char label[32];
        snprintf(label, sizeof label, "%dx%dx%d", o.grid[0], o.grid[1], o.grid[2]);
        progress(t, "trade: blocks %s...\n", label);
        point p;
        if (render_point(t, &o, t->reps, 1, &p, err)) {
            free(disp);
            point_free(&single);
            fclose(f);
            return -1;
        }
        sf_renderer *r = NULL;
        int empty = 0;
        if (sf_renderer_new(&t->run.vol, &t->run.tf, &o, &r, err) == 0) {
            for (int b = 0; b < p.nblocks; b++)
                empty += sf_render_block_is_empty(r, b) == 1;
            sf_renderer_free(r);
        }
        double ctree_ms = 0, pt, mt, dmax = 0.0;
        int sat = 0;
        if (chip_display(t, &p, t->sc.w, t->sc.round, disp, &ctree_ms, &sat, err)) {
            point_free(&p);
            free(disp);
            point_free(&single);
            fclose(f);
            return -1;
        }
        for (size_t i = 0; i < npx * SF_LANES; i++) {
            double d = fabs(p.root.px[i] - single.root.px[i]);
            dmax = d > dmax || d != d ? d : dmax;
        }
        double pc, mc;
        disp_error(disp, single.disp, npx, &pt, &mt);
        disp_error(disp, p.disp, npx, &pc, &mc);
        fprintf(f, "%d\t%s\t%d\t%.3f\t%.3f\t%.3f\t%d\t%.3g\t%.3f\t%.4f\t%.3f\t%.3f\t%.3f\t%.3f\n", p.nblocks,
                label, p.kd.depth, p.ms, p.comp_ms, ctree_ms, empty, dmax, pt, mt * 255, mt * sf_max(t->sc.w), pc,
                mc * sf_max(t->sc.w), p.cpu_ms);
        fprintf(t->md, "| %d | %s | %d | %.1f | %.1f | %.1f | %d | %.2g | %.2f | %.3f | %.1f | %.2f | %.2f | %.1f |\n",
                p.nblocks, label, p.kd.depth, p.ms, p.comp_ms, ctree_ms, empty, dmax, pt, mt * 255,
                mt * sf_max(t->sc.w), pc, mc * sf_max(t->sc.w), p.cpu_ms);
        point_free(&p);
    }
    free(disp);
    point_free(&single);
    fclose(f);
    return 0;
}

/* ---------------------------------------------------------------- modelling levels (C part) */

static int study_levels(trade *t, sf_err *err)
{
    sf_render_opts o = t->base;
    memcpy(o.grid, t->sc.grid, sizeof o.grid);
    progress(t, "trade: %s: modelling levels (C)...\n", t->sc.name);
    point p;
    if (render_point(t, &o, t->reps, 1, &p, err))
        return -1;
    double tree_ms = 0;
    int sat = 0;
    size_t npx = (size_t)o.width * o.height;
    double *disp = malloc(npx * SF_LANES * sizeof *disp);
    if (!disp || chip_display(t, &p, t->sc.w, t->sc.round, disp, &tree_ms, &sat, err)) {
        free(disp);
        point_free(&p);
        return disp ? -1 : sf_err_set(err, "trade: out of memory");
    }
    FILE *f = open_tsv(t, "levels.tsv", "level\tms_per_frame\tpixels\tchips", err);
    if (!f) {
        free(disp);
        point_free(&p);
        return -1;
    }
    fprintf(f, "render (float, all blocks)\t%.3f\t%zu\t%d\n", p.ms, npx, p.kd.nchips);
    fprintf(f, "float reference tree\t%.3f\t%zu\t%d\n", p.comp_ms, npx, p.kd.nchips);
    fprintf(f, "bit-exact C model tree\t%.3f\t%zu\t%d\n", tree_ms, npx, p.kd.nchips);
    fclose(f);
    free(disp);
    point_free(&p);
    return 0;
}

/* ---------------------------------------------------------------- Icarus vectors */

/* Print the low nbits of a little-endian bit buffer as hex, most significant first. */
static void put_hex(FILE *f, const unsigned char *bits, int nbits)
{
    for (int d = (nbits + 3) / 4 - 1; d >= 0; d--) {
        int v = 0;
        for (int b = 3; b >= 0; b--) {
            int i = d * 4 + b;
            v = v * 2 + (i < nbits ? bits[i] : 0);
        }
        fputc("0123456789abcdef"[v], f);
    }
    fputc('\n', f);
}

static void set_lane(unsigned char *bits, int at, uint32_t v, int w)
{
    for (int b = 0; b < w; b++)
        bits[at + b] = (unsigned char)((v >> b) & 1u);
}

/* The scene's quantized leaves as $readmemh lines for scripts/trade/icarus_tree_tb.v,
 * the C model's root beats to compare with, the front bits and the bench parameters. */
static int write_icarus(trade *t, const char *dir, sf_err *err)
{
    sf_render_opts o = t->base;
    memcpy(o.grid, t->sc.grid, sizeof o.grid);
    point p;
    if (sf_mkdir_p(dir, err) || render_point(t, &o, 0, 1, &p, err))
        return -1;
    int nb = p.nblocks, w = t->sc.w, nl = p.kd.nleaves, rc = -1;
    sf_frame *q = calloc((size_t)nb, sizeof *q), root;
    const sf_frame **leaves = calloc((size_t)nl, sizeof *leaves);
    unsigned char *bits = calloc((size_t)nl * 4 * (size_t)w, 1);
    FILE *fl = NULL, *fe = NULL, *fp = NULL;
    char path[4096];
    memset(&root, 0, sizeof root);
    if (!q || !leaves || !bits) {
        sf_err_set(err, "trade: out of memory");
        goto done;
    }
    for (int i = 0; i < nb; i++)
        if (sf_fframe_quantize(&p.frames[i], w, &q[i], err))
            goto done;
    for (int i = 0; i < nl; i++)
        leaves[i] = &q[p.kd.node[p.kd.leaf_node[i]].block];
    sf_chip_cfg cfg = {w, t->sc.round};
    double t0 = sf_now_ms();
    if (sf_tree_composite(&p.kd, leaves, p.front, SF_MODE_VOLUME, cfg, &root, NULL, NULL, err))
        goto done;
    double model_ms = sf_now_ms() - t0;
    snprintf(path, sizeof path, "%s/leaves.hex", dir);
    fl = fopen(path, "w");
    snprintf(path, sizeof path, "%s/expected.hex", dir);
    fe = fopen(path, "w");
    snprintf(path, sizeof path, "%s/params.sh", dir);
    fp = fopen(path, "w");
    if (!fl || !fe || !fp) {
        sf_err_set(err, "%s: cannot write the Icarus vectors", dir);
        goto done;
    }
    size_t npx = sf_frame_pixels(&root);
    for (size_t px = 0; px < npx; px++) {
        for (int i = 0; i < nl; i++)
            for (int l = 0; l < SF_LANES; l++)
                set_lane(bits, (i * 4 + l) * w, leaves[i]->px[px * SF_LANES + (size_t)l], w);
        put_hex(fl, bits, nl * 4 * w);
        for (int l = 0; l < SF_LANES; l++)
            set_lane(bits, l * w, root.px[px * SF_LANES + (size_t)l], w);
        put_hex(fe, bits, 4 * w);
    }
    int leaf_tu = 3 + SF_TAG_W_DEFAULT + p.kd.depth;
    fprintf(fp, "N=%d\nNC=%d\nW=%d\nROUND=%d\nWIDTH=%d\nHEIGHT=%d\nPIX=%zu\nGRID=%dx%dx%d\nMODEL_MS=%.3f\n"
            "TAG_W=%d\nLEAF_TU=%d\nSOF_USER=", nl, p.kd.nchips, w, t->sc.round, root.width, root.height, npx, o.grid[0],
            o.grid[1], o.grid[2], model_ms, SF_TAG_W_DEFAULT, leaf_tu);
    /* every leaf's SOF tuser (volume mode, tag 0, its path of front bits), leaf 0 in the
     * low bits, as one hex number */
    memset(bits, 0, (size_t)nl * 4 * (size_t)w);
    for (int i = 0; i < nl; i++) {
        uint64_t up;
        sf_tree_leaf_path(&p.kd, i, p.front, &up);
        uint64_t u = sf_tuser(1, 0, 0, 0, SF_TAG_W_DEFAULT, up);
        for (int b = 0; b < leaf_tu; b++)
            bits[i * leaf_tu + b] = (unsigned char)(u >> b & 1);
    }
    put_hex(fp, bits, nl * leaf_tu);
    rc = 0;
done:
    if (fl)
        fclose(fl);
    if (fe)
        fclose(fe);
    if (fp)
        fclose(fp);
    for (int i = 0; q && i < nb; i++)
        sf_frame_free(&q[i]);
    free(q);
    free(leaves);
    free(bits);
    sf_frame_free(&root);
    point_free(&p);
    return rc;
}

/* The study's scene paragraph at the top of trade.md. */
static void write_header(trade *t)
{
    const sf_volume *v = &t->run.vol;
    fprintf(t->md, "## Scene `%s`\n\nVolume %s, %dx%dx%d voxels, spacing %g %g %g; image %dx%d; scene step %g voxel, "
                  "early termination %g, %s, %s classification, %d thread(s), blocks %dx%dx%d, W=%d ROUND=%d.\n\n"
                  "Ground truth: one block, step %g voxel (scene step / %d), post-classification, trilinear, no early "
                  "termination, %d-entry tables, double accumulation, no quantization: %.0f ms, %lld samples.\n",
            t->sc.name, v->name, v->dims[0], v->dims[1], v->dims[2], v->spacing[0], v->spacing[1], v->spacing[2],
            t->base.width, t->base.height, t->sc.step, t->base.et_threshold,
            t->base.interp == SF_INTERP_NEAREST ? "nearest" : "trilinear",
            t->base.classify == SF_CLASSIFY_PRE ? "pre" : "post", t->base.threads, t->sc.grid[0], t->sc.grid[1],
            t->sc.grid[2], t->sc.w, t->sc.round, t->sc.step / t->gt_div, t->gt_div, GT_LUT, t->gt_ms, t->gt_samples);
}

/* ---------------------------------------------------------------- the study */

int sf_trade_run(const sf_trade_opts *o, sf_err *err)
{
    trade t;
    memset(&t, 0, sizeof t);
    t.sc = *o->sc;
    t.reps = o->reps;
    t.gt_div = o->gt_div;
    t.progress = o->progress;
    t.out = o->out;
    t.only = o->only;
    int rc = -1;
    if (t.sc.mode != SF_MODE_VOLUME) {
        sf_err_set(err, "%s: isosurface scene: the trade study measures volume-mode scenes", t.sc.source);
        goto done;
    }
    if (sf_mkdir_p(t.out, err))
        goto done;
    progress(&t, "trade: %s: loading and rendering the scene once...\n", t.sc.name);
    if (sf_pipeline_render(&t.sc, 0, 0, &t.run, err))
        goto done;
    t.base = t.run.opts;
    t.base.grid[0] = t.base.grid[1] = t.base.grid[2] = 1;
    t.base.progress = 0;
    if (o->icarus) {
        rc = write_icarus(&t, o->icarus, err);
        goto done;
    }
    char mdpath[4096];
    snprintf(mdpath, sizeof mdpath, "%.4000s/trade.md", t.out);
    t.md = fopen(mdpath, "w");
    if (!t.md) {
        sf_err_set(err, "%s: cannot write", mdpath);
        goto done;
    }
    if (ground_truth(&t, err))
        goto done;
    write_header(&t);
    if ((want(&t, "renderer") && study_renderer(&t, err)) || (want(&t, "chip") && study_chip(&t, err)) ||
        (want(&t, "blocks") && study_blocks(&t, err)) || (want(&t, "levels") && study_levels(&t, err)))
        goto done;
    rc = 0;
done:
    if (t.md)
        fclose(t.md);
    free(t.gt);
    if (t.run.ff || t.run.vol.data)
        sf_pipeline_free(&t.run);
    return rc;
}
