/* render_blocks.c — the renderer context (options, tables, block copies) and
 * rendering blocks in parallel with pthreads.
 *
 * Work is cut into items of (block, 16x16 tile of its rectangle) — square tiles
 * because neighbouring rays then walk the same few cache lines of the block — and
 * handed out by an atomic
 * counter. A pixel's value depends only on its ray and its block's copy, never on
 * which thread computed it or in which order, so any thread count gives the same
 * bits.
 */
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "render_internal.h"
#include "sf_sample.h"

#define TILE 16

void sf_render_opts_default(sf_render_opts *o)
{
    memset(o, 0, sizeof *o);
    o->width = 256;
    o->height = 256;
    o->grid[0] = o->grid[1] = o->grid[2] = 1;
    o->mode = SF_MODE_VOLUME;
    o->step = 0.0;
    o->et_threshold = 0.002;
    o->interp = SF_INTERP_TRILINEAR;
    o->classify = SF_CLASSIFY_POST;
    o->lut_size = 4096;
    o->gradient_opacity = 0;
    o->gradient_ref = 0.0;
    o->shading = 1;
    o->ka = 0.3;
    o->kd = 0.6;
    o->ks = 0.3;
    o->shininess = 24.0;
    o->empty_skip = 1;
    o->brick = 8;
    o->threads = 0;
}

int sf_fframe_init(sf_fframe *f, int width, int height, sf_mode mode, sf_err *err)
{
    memset(f, 0, sizeof *f);
    if (width < 1 || height < 1 || width > SF_FRAME_MAX_DIM || height > SF_FRAME_MAX_DIM)
        return sf_err_set(err, "image size %dx%d: each side must be 1..%d", width, height, SF_FRAME_MAX_DIM);
    size_t n = (size_t)width * (size_t)height;
    f->px = malloc(n * SF_LANES * sizeof *f->px);
    if (!f->px)
        return sf_err_set(err, "image size %dx%d: out of memory", width, height);
    f->width = width;
    f->height = height;
    f->mode = mode;
    f->block = -1;
    f->rect[2] = width;
    f->rect[3] = height;
    for (size_t i = 0; i < n; i++) {
        double *p = f->px + i * SF_LANES;
        p[0] = p[1] = p[2] = 0.0;
        p[3] = 1.0;
    }
    return 0;
}

void sf_fframe_free(sf_fframe *f)
{
    free(f->px);
    memset(f, 0, sizeof *f);
}

static int check_opts(const sf_render_opts *o, sf_err *err)
{
    if (o->width < 1 || o->height < 1 || o->width > SF_FRAME_MAX_DIM || o->height > SF_FRAME_MAX_DIM)
        return sf_err_set(err, "image size %dx%d: each side must be 1..%d", o->width, o->height, SF_FRAME_MAX_DIM);
    long long nb = 1;
    for (int a = 0; a < 3; a++) {
        if (o->grid[a] < 1)
            return sf_err_set(err, "block grid %dx%dx%d: every count must be at least 1", o->grid[0], o->grid[1],
                              o->grid[2]);
        nb *= o->grid[a];
    }
    if (nb > SF_KD_MAX_BLOCKS)
        return sf_err_set(err, "block grid %dx%dx%d: more than %d blocks", o->grid[0], o->grid[1], o->grid[2],
                          SF_KD_MAX_BLOCKS);
    if (o->mode != SF_MODE_VOLUME && o->mode != SF_MODE_Z)
        return sf_err_set(err, "mode %d: must be volume (0) or isosurface (1)", (int)o->mode);
    if (!isfinite(o->step) || o->step < 0.0)
        return sf_err_set(err, "step %g: must be > 0 (or 0 for one voxel)", o->step);
    if (!(o->et_threshold >= 0.0 && o->et_threshold < 1.0))
        return sf_err_set(err, "early-termination threshold %g: must be in [0, 1)", o->et_threshold);
    if (o->interp != SF_INTERP_TRILINEAR && o->interp != SF_INTERP_NEAREST)
        return sf_err_set(err, "interpolation %d: must be trilinear (0) or nearest (1)", (int)o->interp);
    if (o->classify != SF_CLASSIFY_POST && o->classify != SF_CLASSIFY_PRE)
        return sf_err_set(err, "classification %d: must be post (0) or pre (1)", (int)o->classify);
    if (!isfinite(o->gradient_ref) || o->gradient_ref < 0.0)
        return sf_err_set(err, "gradient_ref %g: must be >= 0 (0 = auto)", o->gradient_ref);
    for (int a = 0; a < 3; a++)
        if (!isfinite(o->light[a]))
            return sf_err_set(err, "light direction: must be finite");
    if (!(o->ka >= 0.0 && o->kd >= 0.0 && o->ks >= 0.0 && o->shininess >= 0.0) || !isfinite(o->ka + o->kd + o->ks + o->shininess))
        return sf_err_set(err, "shading coefficients ka %g kd %g ks %g shininess %g: must be finite and >= 0", o->ka,
                          o->kd, o->ks, o->shininess);
    if (!isfinite(o->isovalue))
        return sf_err_set(err, "isovalue: must be finite");
    if (!isfinite(o->znear) || !isfinite(o->zfar) || ((o->znear != 0.0 || o->zfar != 0.0) && !(o->zfar > o->znear)))
        return sf_err_set(err, "znear %g zfar %g: need zfar > znear (or both 0 for auto)", o->znear, o->zfar);
    if (o->brick < 1 || o->brick > 1024)
        return sf_err_set(err, "brick %d: must be 1..1024 voxels", o->brick);
    if (o->precision != SF_PRECISION_DOUBLE && o->precision != SF_PRECISION_SINGLE)
        return sf_err_set(err, "precision %d: must be double (0) or single (1)", (int)o->precision);
    if (o->threads < 0 || o->threads > 1024)
        return sf_err_set(err, "threads %d: must be 0..1024 (0 = all CPUs)", o->threads);
    for (int a = 0; a < 3; a++)
        if (o->volume_dims[a] < 0)
            return sf_err_set(err, "volume_dims: must be >= 0");
    return 0;
}

int sf_renderer_new(const sf_volume *v, const sf_tf *tf, const sf_render_opts *o, sf_renderer **out, sf_err *err)
{
    *out = NULL;
    if (check_opts(o, err) || sf_tf_check(tf, err))
        return -1;
    if (!v || !v->data)
        return sf_err_set(err, "volume: no data");
    sf_renderer *r = calloc(1, sizeof *r);
    if (!r)
        return sf_err_set(err, "renderer: out of memory");
    r->vol = v;
    r->o = *o;
    r->tf = *tf;
    int whole = o->volume_dims[0] == 0 && o->volume_dims[1] == 0 && o->volume_dims[2] == 0;
    r->minsp = INFINITY;
    for (int a = 0; a < 3; a++) {
        r->dims[a] = whole ? v->dims[a] : o->volume_dims[a];
        r->sp[a] = v->spacing[a];
        if (r->dims[a] < 1 || !(r->sp[a] > 0.0) || !isfinite(r->sp[a])) {
            int d = r->dims[a];
            free(r);
            return sf_err_set(err, "%s: %c: %d voxels, spacing %g: need >= 1 voxel and spacing > 0", v->name,
                              "xyz"[a], d, v->spacing[a]);
        }
        if (whole && v->lo[a] != 0) {
            free(r);
            return sf_err_set(err, "%s: a sub-box volume (lo %d %d %d) needs opts.volume_dims", v->name, v->lo[0],
                              v->lo[1], v->lo[2]);
        }
        r->minsp = r->sp[a] < r->minsp ? r->sp[a] : r->minsp;
    }
    sf_inv_spacing(r->sp, r->inv_sp);
    if (r->o.step == 0.0)
        r->o.step = r->minsp;
    if (r->o.threads == 0) {
        long n = sysconf(_SC_NPROCESSORS_ONLN);
        r->o.threads = n > 0 ? (int)(n < 64 ? n : 64) : 1;
    }
    double step0 = tf->step0 > 0.0 ? tf->step0 : r->minsp;
    r->alpha_exp = r->o.step / step0;
    if (sf_tf_lut_build(tf, r->o.lut_size, &r->lut, err)) {
        free(r);
        return -1;
    }
    if (r->o.gradient_ref == 0.0)
        r->o.gradient_ref = (r->lut.d1 - r->lut.d0) / (8.0 * r->minsp);
    r->gref_inv = 1.0 / r->o.gradient_ref;
    r->need_grad = r->o.shading || r->o.gradient_opacity;
    r->simd_avx2 = sf_cpu_avx2() && !getenv("SF_RENDER_NO_AVX2");
    r->tile[0] = r->tile[1] = TILE;
    /* precision single covers the lean volume-mode march (raycast_single.c) */
    r->single = r->o.precision == SF_PRECISION_SINGLE && r->o.mode == SF_MODE_VOLUME &&
                r->o.interp == SF_INTERP_TRILINEAR && r->o.classify == SF_CLASSIFY_POST && !r->o.gradient_opacity;
    sf_tf_color(tf, r->o.isovalue, r->iso_rgb);
    r->shade.ka = r->o.ka;
    r->shade.kd = r->o.kd;
    r->shade.ks = r->o.ks;
    r->shade.shininess = r->o.shininess;
    double ln = sqrt(o->light[0] * o->light[0] + o->light[1] * o->light[1] + o->light[2] * o->light[2]);
    r->shade.headlight = !(ln > 0.0);
    for (int a = 0; a < 3; a++)
        r->shade.light[a] = ln > 0.0 ? o->light[a] / ln : 0.0;
    /* Ghosts (sf_render.h): the +1 voxel of trilinear above; gradients need one more
     * each side; isosurface mode reaches back one step for the sample before. */
    int need_grad = r->need_grad || (r->o.mode == SF_MODE_Z && r->o.shading);
    for (int a = 0; a < 3; a++) {
        r->ghost_lo[a] = need_grad ? 1 : 0;
        r->ghost_hi[a] = need_grad ? 2 : 1;
        if (r->o.mode == SF_MODE_Z) {
            int s = (int)ceil(r->o.step / r->sp[a]);
            r->ghost_lo[a] += s + 1;
            r->ghost_hi[a] += s + 1;
        }
    }
    r->nblocks = r->o.grid[0] * r->o.grid[1] * r->o.grid[2];
    r->bd = calloc((size_t)r->nblocks, sizeof *r->bd);
    if (!r->bd || pthread_mutex_init(&r->lock, NULL)) {
        sf_tf_lut_free(&r->lut);
        free(r->bd);
        free(r);
        return sf_err_set(err, "renderer: out of memory");
    }
    *out = r;
    return 0;
}

void sf_renderer_free(sf_renderer *r)
{
    if (!r)
        return;
    for (int i = 0; i < r->nblocks; i++)
        sf_block_data_free(r->bd[i]);
    free(r->bd);
    sf_tf_lut_free(&r->lut);
    pthread_mutex_destroy(&r->lock);
    free(r);
}

const sf_render_opts *sf_renderer_opts(const sf_renderer *r) { return &r->o; }
int sf_renderer_nblocks(const sf_renderer *r) { return r->nblocks; }
void sf_renderer_stats(const sf_renderer *r, sf_render_stats *s) { *s = r->stats; }

void sf_render_ghost(const sf_renderer *r, int below[3], int above[3])
{
    for (int a = 0; a < 3; a++) {
        below[a] = r->ghost_lo[a];
        above[a] = r->ghost_hi[a];
    }
}

int sf_render_block_is_empty(sf_renderer *r, int block)
{
    sf_block_data *b;
    if (sf_block_data_get(r, block, &b, NULL))
        return -1;
    return b->empty;
}

/* ------------------------------------------------------------------ parallel work */

/* One thread's counters, on cache lines of their own: the march adds to them at every
 * ray and every leap over empty space, and counters of two threads on one line would
 * make the cores pass the line back and forth. */
typedef struct thread_stats {
    _Alignas(64) sf_render_stats s;
} thread_stats;

typedef struct job {
    sf_renderer *r;
    const sf_view *view;
    int nitems;
    int *item_block;        /* per item: block */
    int *item_x0, *item_y0; /* per item: top-left pixel of its tile */
    sf_fframe *frames;      /* indexed by block */
    sf_block_data **bds;    /* indexed by block */
    atomic_int next;
    atomic_int done;
    pthread_mutex_t plock;  /* progress printing */
    struct timespec t0, last;
    thread_stats *tstats;   /* per thread */
    int prep;               /* 1: the items are blocks whose copies to make */
    int *prep_rc;           /* per item: sf_block_data_get's result */
    sf_err *prep_err;       /* per item: its message */
} job;

static double since(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + 1e-9 * (double)(b->tv_nsec - a->tv_nsec);
}

static void progress(job *j, int force)
{
    if (!j->r->o.progress)
        return;
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    pthread_mutex_lock(&j->plock);
    if (force || since(&j->last, &now) >= 0.25) {
        j->last = now;
        int d = atomic_load(&j->done);
        fprintf(stderr, "\rrender: %d/%d tiles, %.1f s%s", d, j->nitems, since(&j->t0, &now), force ? "\n" : "");
        fflush(stderr);
    }
    pthread_mutex_unlock(&j->plock);
}

typedef struct worker_arg {
    job *j;
    int tid;
} worker_arg;

static void *worker(void *p)
{
    worker_arg *wa = p;
    job *j = wa->j;
    sf_render_stats *st = &j->tstats[wa->tid].s;
    for (;;) {
        int it = atomic_fetch_add(&j->next, 1);
        if (it >= j->nitems)
            break;
        int blk = j->item_block[it];
        if (j->prep) {
            j->prep_rc[it] = sf_block_data_get(j->r, blk, &j->bds[blk], &j->prep_err[it]);
            continue;
        }
        sf_fframe *f = &j->frames[blk];
        const sf_block_data *b = j->bds[blk];
        int x0 = j->item_x0[it], y0 = j->item_y0[it];
        const int TW = j->r->tile[0], TH = j->r->tile[1];
        int x1 = x0 + TW < f->rect[2] ? x0 + TW : f->rect[2];
        int y1 = y0 + TH < f->rect[3] ? y0 + TH : f->rect[3];
        if (j->r->single) { /* 4x2 groups of pixels, eight rays a vector */
            for (int y = y0; y < y1; y += 2)
                for (int x = x0; x < x1; x += 4) {
                    int nx = x1 - x < 4 ? x1 - x : 4, ny = y + 1 < y1 ? 2 : 1;
                    double *px[8];
                    for (int q = 0; q < 8; q++)
                        px[q] = q % 4 < nx && q / 4 < ny ? sf_fframe_pixel(f, x + q % 4, y + q / 4) : NULL;
                    sf_cast_oct(j->r, b, j->view, x, y, nx, ny, px, st);
                }
            atomic_fetch_add(&j->done, 1);
            progress(j, 0);
            continue;
        }
        for (int y = y0; y < y1; y += 2)
            for (int x = x0; x < x1; x += 2) {
                int nx = x + 1 < x1 ? 2 : 1, ny = y + 1 < y1 ? 2 : 1;
                double *px[4];
                for (int q = 0; q < 4; q++)
                    px[q] = q % 2 < nx && q / 2 < ny ? sf_fframe_pixel(f, x + q % 2, y + q / 2) : NULL;
                sf_cast_quad(j->r, b, j->view, x, y, nx, ny, px, st);
            }
        atomic_fetch_add(&j->done, 1);
        progress(j, 0);
    }
    return NULL;
}

/* Run the job's items on nthreads threads (the caller's thread is one of them). */
static int run_job(job *j, int nthreads, sf_err *err)
{
    if (nthreads > j->nitems)
        nthreads = j->nitems > 0 ? j->nitems : 1;
    j->tstats = aligned_alloc(_Alignof(thread_stats), (size_t)nthreads * sizeof *j->tstats);
    pthread_t *th = calloc((size_t)nthreads, sizeof *th);
    worker_arg *wa = calloc((size_t)nthreads, sizeof *wa);
    if (!j->tstats || !th || !wa) {
        free(j->tstats);
        free(th);
        free(wa);
        return sf_err_set(err, "render: out of memory for %d threads", nthreads);
    }
    memset(j->tstats, 0, (size_t)nthreads * sizeof *j->tstats);
    int started = 1;
    for (int i = 0; i < nthreads; i++) {
        wa[i].j = j;
        wa[i].tid = i;
    }
    for (int i = 1; i < nthreads; i++) {
        if (pthread_create(&th[i], NULL, worker, &wa[i]))
            break; /* fewer threads still finish every item */
        started++;
    }
    worker(&wa[0]);
    for (int i = 1; i < started; i++)
        pthread_join(th[i], NULL);
    for (int i = 0; i < nthreads; i++)
        sf_render_stats_add(&j->r->stats, &j->tstats[i].s);
    free(j->tstats);
    free(th);
    free(wa);
    return 0;
}

/* Phase 1: make the block copies of the blocks kept (once per renderer), in
 * parallel too; the lowest failing block's message, whatever the threads. */
static int prepare_blocks(job *j, const unsigned char *keep, sf_err *err)
{
    sf_renderer *r = j->r;
    int rc = 0;
    j->item_block = malloc((size_t)r->nblocks * sizeof *j->item_block);
    j->prep_rc = calloc((size_t)r->nblocks, sizeof *j->prep_rc);
    j->prep_err = calloc((size_t)r->nblocks, sizeof *j->prep_err);
    if (!j->item_block || !j->prep_rc || !j->prep_err) {
        rc = sf_err_set(err, "render: out of memory");
    } else {
        for (int b = 0; b < r->nblocks; b++)
            if (!keep || keep[b])
                j->item_block[j->nitems++] = b;
        j->prep = 1;
        atomic_init(&j->next, 0);
        atomic_init(&j->done, 0);
        rc = run_job(j, r->o.threads, err);
        for (int i = 0; rc == 0 && i < j->nitems; i++)
            if (j->prep_rc[i]) {
                *err = j->prep_err[i];
                rc = -1;
            }
        memset(&r->stats, 0, sizeof r->stats);
    }
    free(j->item_block);
    free(j->prep_rc);
    free(j->prep_err);
    j->item_block = NULL;
    j->prep = 0;
    j->nitems = 0;
    return rc;
}

/* Each kept block's frame: cleared, its box and its screen rectangle (none when
 * there is nothing to cast); *nitems: the tiles of all the rectangles. */
static int frames_begin(job *j, const unsigned char *keep, int *nitems, sf_err *err)
{
    sf_renderer *r = j->r;
    sf_fframe *frames = j->frames;
    *nitems = 0;
    for (int b = 0; b < r->nblocks; b++) {
        memset(&frames[b], 0, sizeof frames[b]);
        if (keep && !keep[b])
            continue;
        if (sf_block_data_get(r, b, &j->bds[b], err) ||
            sf_fframe_init(&frames[b], r->o.width, r->o.height, r->o.mode, err))
            return -1;
        sf_fframe *f = &frames[b];
        const sf_block_data *bd = j->bds[b];
        f->block = b;
        memcpy(f->lo, bd->lo, sizeof f->lo);
        memcpy(f->hi, bd->hi, sizeof f->hi);
        if (!bd->nonempty_box || (bd->empty && r->o.empty_skip)) {
            /* Nothing to cast: the frame stays the identity (exactly what casting would
             * give, since every sample would have zero opacity). */
            f->rect[0] = f->rect[1] = f->rect[2] = f->rect[3] = 0;
            continue;
        }
        double wa[3], wb[3];
        for (int a = 0; a < 3; a++) {
            wa[a] = (double)bd->lo[a] * r->sp[a];
            wb[a] = (double)bd->shi[a] * r->sp[a];
        }
        sf_view_rect(j->view, wa, wb, f->rect);
        *nitems += ((f->rect[3] - f->rect[1] + r->tile[1] - 1) / r->tile[1]) *
                   ((f->rect[2] - f->rect[0] + r->tile[0] - 1) / r->tile[0]);
    }
    return 0;
}

/* Phase 2: the nitems tiles of the frames' rectangles cast by the threads. */
static int cast_tiles(job *j, int nitems, sf_err *err)
{
    sf_renderer *r = j->r;
    const sf_fframe *frames = j->frames;
    int rc = 0;
    j->item_block = malloc((size_t)(nitems > 0 ? nitems : 1) * sizeof *j->item_block);
    j->item_x0 = malloc((size_t)(nitems > 0 ? nitems : 1) * sizeof *j->item_x0);
    j->item_y0 = malloc((size_t)(nitems > 0 ? nitems : 1) * sizeof *j->item_y0);
    if (!j->item_block || !j->item_x0 || !j->item_y0) {
        rc = sf_err_set(err, "render: out of memory");
    } else {
        int it = 0;
        for (int b = 0; b < r->nblocks; b++) {
            if (!frames[b].px)
                continue;
            for (int y = frames[b].rect[1]; y < frames[b].rect[3]; y += r->tile[1])
                for (int x = frames[b].rect[0]; x < frames[b].rect[2]; x += r->tile[0]) {
                    j->item_block[it] = b;
                    j->item_x0[it] = x;
                    j->item_y0[it++] = y;
                }
        }
        j->nitems = nitems;
        atomic_init(&j->next, 0);
        atomic_init(&j->done, 0);
        rc = run_job(j, r->o.threads, err);
        if (r->o.progress && since(&j->t0, &j->last) > 0.0)
            progress(j, 1);
    }
    free(j->item_block);
    free(j->item_x0);
    free(j->item_y0);
    return rc;
}

int sf_render_blocks(sf_renderer *r, const sf_camera *c, const unsigned char *keep, sf_fframe *frames, sf_err *err)
{
    sf_view view;
    memset(&r->stats, 0, sizeof r->stats);
    if (sf_view_make(c, r, &view, err))
        return -1;
    job j;
    memset(&j, 0, sizeof j);
    j.r = r;
    j.view = &view;
    j.frames = frames;
    j.bds = calloc((size_t)r->nblocks, sizeof *j.bds);
    if (!j.bds)
        return sf_err_set(err, "render: out of memory");
    int nitems = 0, rc = 0;
    pthread_mutex_init(&j.plock, NULL);
    clock_gettime(CLOCK_MONOTONIC, &j.t0);
    j.last = j.t0;
    if (prepare_blocks(&j, keep, err)) {
        pthread_mutex_destroy(&j.plock);
        free(j.bds);
        return -1;
    }
    if (frames_begin(&j, keep, &nitems, err)) {
        for (int b = 0; b < r->nblocks; b++)
            sf_fframe_free(&frames[b]);
        pthread_mutex_destroy(&j.plock);
        free(j.bds);
        return -1;
    }
    rc = cast_tiles(&j, nitems, err);
    pthread_mutex_destroy(&j.plock);
    free(j.bds);
    if (rc)
        for (int b = 0; b < r->nblocks; b++)
            sf_fframe_free(&frames[b]);
    return rc;
}

int sf_render_block(sf_renderer *r, const sf_camera *c, int block, sf_fframe *f, sf_err *err)
{
    if (block < 0 || block >= r->nblocks)
        return sf_err_set(err, "block %d: no such block (grid has %d)", block, r->nblocks);
    unsigned char *keep = calloc((size_t)r->nblocks, 1);
    sf_fframe *frames = calloc((size_t)r->nblocks, sizeof *frames);
    if (!keep || !frames) {
        free(keep);
        free(frames);
        return sf_err_set(err, "render: out of memory");
    }
    keep[block] = 1;
    int rc = sf_render_blocks(r, c, keep, frames, err);
    if (rc == 0)
        *f = frames[block];
    free(keep);
    free(frames);
    return rc;
}
