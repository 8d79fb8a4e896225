/* tree_tb.c — the tree harness's logic: everything but the Verilator calls (docs/tree.md).
 *
 * Feeds N leaf streams into a Verilated chip tree (tb/tree_main.cpp) and checks the
 * root stream, beat by beat, against the C model of the same tree (cmodel/sf_tree.c):
 *   - leaves come from stream files (the arguments) or are random valid semiframes made
 *     in-process (--random WxH), one or more frames back to back;
 *   - every leaf has its own random gaps and the root its own random backpressure
 *     (--stall, --backpressure; --no-stall for the full-rate cycle count);
 *   - each frame has its own configuration (mode, view sign bits or per-node front
 *     bits), applied the way a host would: after the root has emitted the previous
 *     frame's start-of-frame beat, i.e. once every chip has captured it;
 *   - it reports pixels, cycles, pixels per cycle, latency, mismatches, lost,
 *     duplicated and extra beats, and the status flags against the model's.
 *
 * Cycle protocol: the C side sets the inputs for a cycle, settle() evaluates with clk
 * low (so the outputs, including any tready that depends on a tvalid, are final), the
 * handshakes of the coming edge are read off, and tick() evaluates the rising edge. */
#include "tree_tb.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_err.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_opt.h"
#include "sf_randframe.h"
#include "sf_tree.h"
#include "tree_bus.h"

/* ------------------------------------------------------------------ io buffers */

int tree_tb_io_init(tree_tb_io *io, int nleaves, int nchips, int w, int round, int leaf_tu, int tag_w)
{
    memset(io, 0, sizeof *io);
    io->nleaves = nleaves;
    io->nchips = nchips;
    io->w = w;
    io->round = round;
    io->leaf_tu = leaf_tu;
    io->tag_w = tag_w;
    io->words_data = (nleaves * 4 * w + 31) / 32;
    io->words_user = (nleaves * leaf_tu + 31) / 32;
    io->words_leaf = (nleaves + 31) / 32;
    io->words_chip = ((nchips > 0 ? nchips : 1) + 31) / 32;
    /* one spare word each, so a bit field may always be read as 64 bits */
    io->s_tdata = calloc((size_t)io->words_data + 1, 4);
    io->s_tvalid = calloc((size_t)io->words_leaf + 1, 4);
    io->s_tuser = calloc((size_t)io->words_user + 1, 4);
    io->s_tlast = calloc((size_t)io->words_leaf + 1, 4);
    io->s_tready = calloc((size_t)io->words_leaf + 1, 4);
    io->node_stat_sat = calloc((size_t)io->words_chip + 1, 4);
    io->node_stat_sync_err = calloc((size_t)io->words_chip + 1, 4);
    io->node_stat_drop = calloc((size_t)io->words_chip + 1, 4);
    if (!io->s_tdata || !io->s_tvalid || !io->s_tuser || !io->s_tlast || !io->s_tready || !io->node_stat_sat ||
        !io->node_stat_sync_err || !io->node_stat_drop) {
        tree_tb_io_free(io);
        return -1;
    }
    return 0;
}

void tree_tb_io_free(tree_tb_io *io)
{
    free(io->s_tdata);
    free(io->s_tvalid);
    free(io->s_tuser);
    free(io->s_tlast);
    free(io->s_tready);
    free(io->node_stat_sat);
    free(io->node_stat_sync_err);
    free(io->node_stat_drop);
    memset(io, 0, sizeof *io);
}

/* Leaf i's pixel into the tdata bus; W = 8 and 16 fill whole words. */
static inline void pack_pixel(uint32_t *v, int i, int w, int lane_bits, const uint32_t *q)
{
    if (w == 16) {
        v[2 * i] = q[0] | q[1] << 16;
        v[2 * i + 1] = q[2] | q[3] << 16;
    } else if (w == 8) {
        v[i] = q[0] | q[1] << 8 | q[2] << 16 | q[3] << 24;
    } else {
        unsigned off = (unsigned)(i * lane_bits);
        for (int l = 0; l < 4; l++)
            put_bits(v, off + (unsigned)(l * w), (unsigned)w, q[l]);
    }
}


/* ------------------------------------------------------------------ options */

typedef struct frame_cfg {
    sf_mode mode;
    int view_sign[3];
    int persp_en;
    unsigned char *node_front; /* nchips */
    char label[80];
    int width, height;         /* this frame's size (--tiny: 1x1 and 2x2 by turns) */
    int root_front;            /* the root chip's front bit (what the root's tuser[2] says) */
} frame_cfg;

typedef struct opts {
    const char **leaf_files; /* the positional arguments */
    int nleaf_files;
    int rand_w, rand_h;
    int frames;
    int sweep;
    int tiny;  /* frames of 1x1 and 2x2 pixels by turns, each with its own configuration */
    int mode; /* -1: from the leaves */
    int have_view_dir, have_view_sign, have_eye, have_front_bits;
    double view_dir[3], eye[3];
    int view_sign[3];
    const char *front_bits;
    int dims[3], have_dims;
    double p_gap, p_bp;
    long seed;
    int wrong_front; /* -1 none */
    int wrong_round;
    long inject_drop, inject_dup; /* -1 none */
    int inject_valid_drop, inject_data_change; /* leaf, -1 none */
    const char *out, *json, *trace;
    long trace_first, trace_last;
    int print_pixels;
    int progress, quiet;
    long long max_idle;
} opts;

/* Value parsers of the options (SF_OPT_CALL): each fills its field of opts. */
static int parse_vec3(const char *s, double v[3], sf_err *err)
{
    char *end;
    const char *p = s;
    for (int i = 0; i < 3; i++) {
        errno = 0;
        v[i] = strtod(p, &end);
        if (errno || end == p || !isfinite(v[i]) || (i < 2 && *end != ',') || (i == 2 && *end))
            return sf_err_set(err, "'%s': expected X,Y,Z", s);
        p = end + 1;
    }
    return 0;
}

static opts *O; /* the options being parsed (the callbacks' destination) */

static int opt_random(void *dst, const char *s, sf_err *err)
{
    (void)dst;
    char tail;
    if (sscanf(s, "%dx%d%c", &O->rand_w, &O->rand_h, &tail) != 2 || O->rand_w < 1 || O->rand_h < 1 ||
        O->rand_w > SF_FRAME_MAX_DIM || O->rand_h > SF_FRAME_MAX_DIM)
        return sf_err_set(err, "'%s': expected WIDTHxHEIGHT, each 1..%d", s, SF_FRAME_MAX_DIM);
    return 0;
}

static int opt_view_dir(void *dst, const char *s, sf_err *err)
{
    (void)dst;
    O->have_view_dir = 1;
    return parse_vec3(s, O->view_dir, err);
}

static int opt_eye(void *dst, const char *s, sf_err *err)
{
    (void)dst;
    O->have_eye = 1;
    return parse_vec3(s, O->eye, err);
}

static int opt_view_sign(void *dst, const char *s, sf_err *err)
{
    (void)dst;
    if (strlen(s) != 3 || strspn(s, "01") != 3)
        return sf_err_set(err, "'%s': expected 3 bits, x first, e.g. 101", s);
    for (int k = 0; k < 3; k++)
        O->view_sign[k] = s[k] == '1';
    O->have_view_sign = 1;
    return 0;
}

static int opt_front_bits(void *dst, const char *s, sf_err *err)
{
    (void)dst, (void)err;
    O->front_bits = s;
    O->have_front_bits = 1;
    return 0;
}

static int opt_dims(void *dst, const char *s, sf_err *err)
{
    (void)dst;
    double d[3];
    if (parse_vec3(s, d, err))
        return -1;
    for (int k = 0; k < 3; k++) {
        if (d[k] < 1 || d[k] > 1e6 || d[k] != floor(d[k]))
            return sf_err_set(err, "'%s': expected three positive integers", s);
        O->dims[k] = (int)d[k];
    }
    O->have_dims = 1;
    return 0;
}

static int opt_mode(void *dst, const char *s, sf_err *err)
{
    (void)dst;
    if (!strcmp(s, "volume"))
        O->mode = SF_MODE_VOLUME;
    else if (!strcmp(s, "z") || !strcmp(s, "Z"))
        O->mode = SF_MODE_Z;
    else
        return sf_err_set(err, "'%s': expected volume or z", s);
    return 0;
}

static int opt_no_stall(void *dst, const char *s, sf_err *err)
{
    (void)dst, (void)s, (void)err;
    O->p_gap = O->p_bp = 0.0;
    return 0;
}

static int opt_trace_window(void *dst, const char *s, sf_err *err)
{
    (void)dst;
    char tail;
    if (sscanf(s, "%ld:%ld%c", &O->trace_first, &O->trace_last, &tail) != 2 || O->trace_first < 0 ||
        O->trace_last < O->trace_first)
        return sf_err_set(err, "'%s': expected FIRST:LAST root pixel indices", s);
    return 0;
}

static opts tree_opts;
#define TO(f) (&tree_opts.f)
static const sf_opt opt_table[] = {
    {"random", 0, SF_OPT_CALL, NULL, "WxH", "leaves: random valid semiframes made in-process", 0, 0, opt_random},
    {"sweep", 0, SF_OPT_FLAG, TO(sweep), NULL,
     "leaves: random, one frame per configuration: the 8 view octants, the 6 axis\n"
     "views, perspective eyes outside, inside and on split planes, each in volume\n"
     "and Z mode (implies --random 16x8 unless given)", 0, 0, NULL},
    {"tiny", 0, SF_OPT_INT, TO(tiny), "K",
     "leaves: random, K frames of 1x1 and 2x2 pixels by turns, each with the next\n"
     "configuration of the sweep (views, eyes, modes)", 1, 1000000, NULL},
    {"view-dir", 0, SF_OPT_CALL, NULL, "X,Y,Z", "parallel view direction (voxel coordinates)", 0, 0, opt_view_dir},
    {"view-sign", 0, SF_OPT_CALL, NULL, "BITS", "the 3 broadcast bits, x first, e.g. 101", 0, 0, opt_view_sign},
    {"eye", 0, SF_OPT_CALL, NULL, "X,Y,Z", "perspective eye (voxel coordinates; needs the volume --dims)", 0, 0,
     opt_eye},
    {"front-bits", 0, SF_OPT_CALL, NULL, "BITS", "perspective with explicit node_front bits, chip 0 first", 0, 0,
     opt_front_bits},
    {"dims", 0, SF_OPT_CALL, NULL, "X,Y,Z",
     "volume size in voxels (default: from the leaves' block boxes, else 8 per block)", 0, 0, opt_dims},
    {"mode", 0, SF_OPT_CALL, NULL, "volume|z", "(default: the leaves' mode; volume for random leaves)", 0, 0,
     opt_mode},
    {"frames", 0, SF_OPT_INT, TO(frames), "K", "repeat the frame K times back to back (1)", 1, 1000000, NULL},
    {"stall", 0, SF_OPT_DOUBLE, TO(p_gap), "P", "probability a leaf inserts a gap before a beat (0.25)", 0, 0.999999,
     NULL},
    {"backpressure", 0, SF_OPT_DOUBLE, TO(p_bp), "P", "probability the root's tready is low in a cycle (0.25)", 0,
     0.999999, NULL},
    {"no-stall", 0, SF_OPT_CALL0, NULL, NULL, "both 0: full rate, for cycle counts", 0, 0, opt_no_stall},
    {"seed", 0, SF_OPT_LONG, TO(seed), "S", "random seed (1)", 0, 2147483647.0, NULL},
    {"wrong-front", 0, SF_OPT_INT, TO(wrong_front), "C", "flip chip C's front bit in the C model only (must mismatch)",
     0, SF_KD_MAX_BLOCKS, NULL},
    {"wrong-round", 0, SF_OPT_FLAG, TO(wrong_round), NULL, "use the other ROUND in the C model only (must mismatch)",
     0, 0, NULL},
    {"inject-drop", 0, SF_OPT_LONG, TO(inject_drop), "K", "discard the K-th root beat before checking (one lost)", 0,
     2147483647.0, NULL},
    {"inject-dup", 0, SF_OPT_LONG, TO(inject_dup), "K", "check the K-th root beat twice (one duplicated)", 0,
     2147483647.0, NULL},
    {"inject-valid-drop", 0, SF_OPT_INT, TO(inject_valid_drop), "L",
     "leaf L lowers tvalid once while stalled, before its handshake (an\n"
     "AXI4-Stream violation: a --checked build must stop with it)", 0, 2147483647.0, NULL},
    {"inject-data-change", 0, SF_OPT_INT, TO(inject_data_change), "L", "leaf L changes tdata once while stalled", 0,
     2147483647.0, NULL},
    {"out", 'o', SF_OPT_STR, TO(out), "FILE", "write the root stream of frame 0 as received from the RTL", 0, 0, NULL},
    {"json", 0, SF_OPT_STR, TO(json), "FILE", "write the figures as JSON", 0, 0, NULL},
    {"trace", 0, SF_OPT_STR, TO(trace), "FILE", "dump waves (FST; needs a build with --trace)", 0, 0, NULL},
    {"trace-window", 0, SF_OPT_CALL, NULL, "A:B", "dump only from the first leaf beat of root pixel A to root pixel B",
     0, 0, opt_trace_window},
    {"print-pixels", 0, SF_OPT_INT, TO(print_pixels), "N", "print the first N mismatching beats (8)", 0, 1000000,
     NULL},
    {"progress", 0, SF_OPT_FLAG, TO(progress), NULL, "progress line on stderr even when it is not a terminal", 0, 0,
     NULL},
    {"quiet", 'q', SF_OPT_FLAG, TO(quiet), NULL, "only the summary line", 0, 0, NULL},
    {0},
};
#undef TO

/* Returns 0 to go on, else the exit code + 1. */
static int parse_opts(int argc, char **argv, const tree_tb_build *b)
{
    opts *o = &tree_opts;
    memset(o, 0, sizeof *o);
    O = o;
    o->frames = 1;
    o->mode = -1;
    o->p_gap = 0.25;
    o->p_bp = 0.25;
    o->seed = 1;
    o->wrong_front = -1;
    o->inject_drop = o->inject_dup = -1;
    o->inject_valid_drop = o->inject_data_change = -1;
    o->trace_first = 0;
    o->trace_last = -1;
    o->print_pixels = 8;
    o->progress = isatty(2);
    o->max_idle = 200000;
    char about[512];
    snprintf(about, sizeof about,
             "Run the Verilated chip tree of this build (grid %s, keep %s, key %s, %s) on leaf\n"
             "streams and compare every root beat with the C model. LEAF.sfs: one stream file per\n"
             "leaf (matched to leaves by the block id in each header, or taken in leaf order when\n"
             "the ids are -1); or --random / --sweep.\n",
             b->grid, b->keep, b->key, b->opt);
    sf_cmd cmd = {"tree harness", "[options] [LEAF.sfs...]", about, opt_table, 0, -1,
                  "Exit status: 0 all beats matched, 1 a mismatch, a lost or extra beat, or a failed run,\n"
                  "2 bad usage.\n",
                  "Vtree"};
    o->leaf_files = calloc((size_t)(argc > 0 ? argc : 1), sizeof *o->leaf_files);
    if (!o->leaf_files)
        return SF_EXIT_FAIL + 1;
    int rc = sf_opt_parse(&cmd, argc, argv, o->leaf_files, &o->nleaf_files);
    if (rc)
        return sf_opt_exit(rc) + 1;
    int nsrc = (o->nleaf_files > 0) + (o->rand_w > 0 && !o->sweep && !o->tiny) + o->sweep + (o->tiny > 0);
    if (nsrc == 0)
        return sf_opt_usage_error(&cmd, "no leaves: give LEAF.sfs..., --random WxH, --sweep or --tiny K (--help)") + 1;
    if (nsrc > 1)
        return sf_opt_usage_error(&cmd, "give one of leaf files, --random, --sweep, --tiny") + 1;
    int ncfg = o->have_view_dir + o->have_view_sign + o->have_eye + o->have_front_bits;
    if (ncfg > 1 || (ncfg && (o->sweep || o->tiny)))
        return sf_opt_usage_error(&cmd, "give at most one of --view-dir, --view-sign, --eye, --front-bits (none "
                                        "with --sweep or --tiny)") + 1;
    if (o->tiny)
        o->rand_w = o->rand_h = 2;
    if (o->sweep && !o->rand_w) {
        o->rand_w = 16;
        o->rand_h = 8;
    }
    return 0;
}

/* ------------------------------------------------------------------ the run */

typedef struct tb {
    opts o;
    sf_kd kd;
    int n, nchips, w, round;
    int width, height;     /* frame 0's size (every frame's, but with --tiny) */
    size_t P;              /* frame 0's pixels */
    int nframes;
    size_t *foff;          /* nframes + 1: the first root beat of each frame, then the total */
    uint64_t *sof_user;    /* nframes * n: leaf i's SOF tuser in frame f (mode, tag, path) */
    frame_cfg *cfg;
    sf_frame *pool;
    int npool;
    const sf_frame **leaf; /* nframes * n */
    sf_frame *expect;      /* nframes */
    unsigned char *exp_chip_sat;
    int exp_sat;
    double model_ms;
} tb;

static double now_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/* CPU time of this process: on a shared machine, the figure that does not depend on
 * what else is running. */
static double cpu_ms(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

static void cfg_parallel(frame_cfg *c, int nchips, const int sign[3], sf_mode mode, const char *label)
{
    c->mode = mode;
    memcpy(c->view_sign, sign, sizeof c->view_sign);
    c->persp_en = 0;
    memset(c->node_front, 0, (size_t)(nchips > 0 ? nchips : 1));
    snprintf(c->label, sizeof c->label, "%s", label);
}

static void cfg_eye(const tb *t, frame_cfg *c, const int dims[3], const double eye[3], sf_mode mode,
                    const char *what)
{
    c->mode = mode;
    c->view_sign[0] = c->view_sign[1] = c->view_sign[2] = 0;
    c->persp_en = 1;
    memset(c->node_front, 0, (size_t)(t->nchips > 0 ? t->nchips : 1));
    sf_kd_fronts(&t->kd, dims, NULL, eye, c->node_front);
    snprintf(c->label, sizeof c->label, "eye %s (%.1f,%.1f,%.1f)", what, eye[0], eye[1], eye[2]);
}

/* The sweep's configurations, each once per mode. Returns the count written. */
static int sweep_cfgs(tb *t, const int dims[3], frame_cfg *out, int cap)
{
    frame_cfg base[64];
    int nb = 0;
    unsigned char *store = calloc(64, (size_t)(t->nchips > 0 ? t->nchips : 1));
    if (!store)
        return -1;
    for (int i = 0; i < 64; i++)
        base[i].node_front = store + (size_t)i * (size_t)(t->nchips > 0 ? t->nchips : 1);
    for (int s = 0; s < 8; s++) {
        int sign[3] = {s & 1, (s >> 1) & 1, (s >> 2) & 1};
        char l[40];
        snprintf(l, sizeof l, "octant %cx%cy%cz", sign[0] ? '-' : '+', sign[1] ? '-' : '+', sign[2] ? '-' : '+');
        cfg_parallel(&base[nb++], t->nchips, sign, SF_MODE_VOLUME, l);
    }
    for (int a = 0; a < 3; a++)
        for (int neg = 0; neg < 2; neg++) {
            double d[3] = {0, 0, 0};
            d[a] = neg ? -1.0 : 1.0;
            int sign[3];
            sf_kd_view_signs(d, sign);
            char l[40];
            snprintf(l, sizeof l, "axis %c%c", neg ? '-' : '+', "xyz"[a]);
            cfg_parallel(&base[nb++], t->nchips, sign, SF_MODE_VOLUME, l);
        }
    double c[3] = {dims[0] / 2.0, dims[1] / 2.0, dims[2] / 2.0};
    double outside[3][3] = {{-0.5 * dims[0], -0.5 * dims[1], -0.5 * dims[2]},
                            {1.5 * dims[0], 1.5 * dims[1], 1.5 * dims[2]},
                            {1.5 * dims[0], -0.5 * dims[1], c[2] + 0.3}};
    for (int k = 0; k < 3; k++)
        cfg_eye(t, &base[nb++], dims, outside[k], SF_MODE_VOLUME, "outside");
    uint64_t rs = t->o.seed * 7919u + 17u;
    double inside[3][3] = {{c[0] + 0.37, c[1] - 0.29, c[2] + 0.11}, {0}, {0}};
    for (int k = 1; k < 3; k++)
        for (int a = 0; a < 3; a++)
            inside[k][a] = (sf_rand_below(&rs, 1000) + 0.5) / 1000.0 * dims[a];
    for (int k = 0; k < 3; k++)
        cfg_eye(t, &base[nb++], dims, inside[k], SF_MODE_VOLUME, "inside");
    /* exactly on the split plane of the root, of a middle chip and of the last chip */
    int on[3] = {0, t->nchips / 2, t->nchips - 1};
    for (int k = 0; k < 3 && t->nchips > 0; k++) {
        const sf_kd_node *nd = &t->kd.node[t->kd.chip_node[on[k]]];
        double eye[3] = {inside[k][0], inside[k][1], inside[k][2]};
        eye[nd->axis] = (double)sf_kd_split_plane(&t->kd, nd, dims);
        char what[40];
        snprintf(what, sizeof what, "on plane of chip %d", on[k]);
        cfg_eye(t, &base[nb++], dims, eye, SF_MODE_VOLUME, what);
    }
    int n = 0;
    for (int m = 0; m < 2; m++)
        for (int i = 0; i < nb && n < cap; i++) {
            frame_cfg *d = &out[n++];
            unsigned char *nf = d->node_front;
            *d = base[i];
            d->node_front = nf;
            memcpy(nf, base[i].node_front, (size_t)(t->nchips > 0 ? t->nchips : 1));
            d->mode = m ? SF_MODE_Z : SF_MODE_VOLUME;
            size_t L = strlen(d->label);
            snprintf(d->label + L, sizeof d->label - L, "%s", m ? ", Z" : ", volume");
        }
    free(store);
    return n;
}

/* Volume size for perspective eyes and split planes. */
static void pick_dims(tb *t, int dims[3])
{
    if (t->o.have_dims) {
        memcpy(dims, t->o.dims, 3 * sizeof *dims);
        return;
    }
    int any = 0;
    for (int a = 0; a < 3; a++)
        dims[a] = 0;
    for (int i = 0; t->npool && i < t->n; i++) {
        const sf_frame *f = t->leaf[i];
        for (int a = 0; a < 3; a++)
            if (f->hi[a] > dims[a]) {
                dims[a] = f->hi[a];
                any = 1;
            }
    }
    if (!any || t->o.rand_w)
        for (int a = 0; a < 3; a++)
            dims[a] = 8 * t->kd.grid[a];
}

/* The tree of the build (grid, keep-mask) and the options that depend on its size. */
static int setup_tree(tb *t, const tree_tb_build *b, const tree_tb_io *io)
{
    sf_err err;
    int grid[3], have_mask;
    if (sf_kd_parse_grid(b->grid, grid, &err)) {
        fprintf(stderr, "tree: build: %s\n", err.msg);
        return -1;
    }
    int nb = grid[0] * grid[1] * grid[2];
    unsigned char *keep = malloc((size_t)nb);
    if (!keep || sf_kd_parse_keep(b->keep, nb, keep, &have_mask, &err) ||
        sf_kd_build(&t->kd, grid, have_mask ? keep : NULL, &err)) {
        fprintf(stderr, "tree: build: %s\n", keep ? err.msg : "out of memory");
        free(keep);
        return -1;
    }
    free(keep);
    t->n = t->kd.nleaves;
    t->nchips = t->kd.nchips;
    t->w = io->w;
    t->round = io->round;
    if (t->n != io->nleaves || t->nchips != io->nchips) {
        fprintf(stderr, "tree: build: model has %d leaves and %d chips, but grid %s gives %d and %d\n", io->nleaves,
                io->nchips, b->grid, t->n, t->nchips);
        return -1;
    }
    opts *o = &t->o;
    if (o->wrong_front >= 0 && o->wrong_front >= t->nchips) {
        fprintf(stderr, "tree: --wrong-front %d: this tree has %d chips\n", o->wrong_front, t->nchips);
        return -1;
    }
    if (o->inject_valid_drop >= t->n || o->inject_data_change >= t->n) {
        fprintf(stderr, "tree: --inject-%s %d: this tree has %d leaves\n",
                o->inject_valid_drop >= t->n ? "valid-drop" : "data-change",
                o->inject_valid_drop >= t->n ? o->inject_valid_drop : o->inject_data_change, t->n);
        return -1;
    }
    /* a one-leaf tree has no chips; its node_front port is one unused bit, so "0" is fine too */
    if (o->have_front_bits &&
        (((int)strlen(o->front_bits) != t->nchips && !(t->nchips == 0 && strlen(o->front_bits) <= 1)) ||
         strspn(o->front_bits, "01") != strlen(o->front_bits))) {
        fprintf(stderr, "tree: --front-bits '%s': expected %d bits (one per chip, chip 0 first)\n", o->front_bits,
                t->nchips);
        return -1;
    }

    return 0;
}

/* The leaf stream files, read (they are matched to leaves by setup_match). */
static int setup_files(tb *t)
{
    const opts *o = &t->o;
    sf_err err;
    if (o->nleaf_files) {
        if (o->nleaf_files != t->n) {
            fprintf(stderr, "tree: %d leaf files, but this tree has %d leaves\n", o->nleaf_files, t->n);
            return -1;
        }
        t->npool = t->n;
        t->pool = calloc((size_t)t->n, sizeof *t->pool);
        if (!t->pool)
            return -1;
        for (int i = 0; i < t->n; i++)
            if (sf_stream_read(o->leaf_files[i], &t->pool[i], &err)) {
                fprintf(stderr, "tree: %s\n", err.msg);
                return -1;
            }
        t->nframes = o->frames;
    } else {
        t->nframes = o->frames;
    }

    return 0;
}

/* Leaf files to leaves: by block id when every id is a leaf's, else by order; their
 * size, W and mode checked. Fills dims (the volume's, for eyes and split planes). */
static int setup_match(tb *t, int dims[3])
{
    const opts *o = &t->o;
    if (o->nleaf_files) {
        t->leaf = calloc((size_t)t->n * (size_t)(o->frames), sizeof *t->leaf);
        if (!t->leaf)
            return -1;
        /* match files to leaves by block id when every id is a leaf's, else by order */
        int by_id = 1;
        for (int i = 0; i < t->n && by_id; i++) {
            int found = 0;
            for (int j = 0; j < t->n; j++)
                found += t->pool[j].block == t->kd.node[t->kd.leaf_node[i]].block;
            by_id = found == 1;
        }
        if (!by_id) {
            for (int j = 0; j < t->n; j++)
                if (t->pool[j].block != -1) {
                    int ok = 0;
                    for (int i = 0; i < t->n; i++)
                        ok |= t->kd.node[t->kd.leaf_node[i]].block == t->pool[j].block;
                    fprintf(stderr, "tree: %s: block id %d %s\n", o->leaf_files[j], t->pool[j].block,
                            ok ? "appears twice among the leaves (or another leaf's is missing)"
                               : "is not a leaf of this tree");
                    return -1;
                }
        }
        for (int i = 0; i < t->n; i++) {
            int j = i;
            if (by_id)
                for (j = 0; j < t->n; j++)
                    if (t->pool[j].block == t->kd.node[t->kd.leaf_node[i]].block)
                        break;
            for (int f = 0; f < o->frames; f++)
                t->leaf[(size_t)f * (size_t)t->n + (size_t)i] = &t->pool[j];
        }
        /* W is the build's; size and mode must agree with leaf 0's (the first file
         * named), and a message says which leaf differs from what */
        const sf_frame *f0 = t->leaf[0];
        const char *name0 = o->leaf_files[t->leaf[0] - t->pool];
        for (int i = 0; i < t->n; i++) {
            const sf_frame *f = t->leaf[i];
            const char *name = o->leaf_files[f - t->pool];
            if (f->w != t->w) {
                fprintf(stderr, "tree: %s (leaf %d): W=%d, but this tree was built for W=%d\n", name, i, f->w, t->w);
                return -1;
            }
            if (f->width != f0->width || f->height != f0->height || f->mode != f0->mode) {
                fprintf(stderr, "tree: %s (leaf %d): %dx%d %s stream, but leaf 0 (%s) is %dx%d %s\n", name, i,
                        f->width, f->height, f->mode ? "Z" : "volume", name0, f0->width, f0->height,
                        f0->mode ? "Z" : "volume");
                return -1;
            }
        }
        t->width = f0->width;
        t->height = f0->height;
        if (o->mode >= 0 && o->mode != (int)f0->mode) {
            fprintf(stderr, "tree: --mode %s, but the leaves are %s-mode streams\n", o->mode ? "z" : "volume",
                    f0->mode ? "Z" : "volume");
            return -1;
        }
        pick_dims(t, dims);
    } else {
        t->width = o->rand_w;
        t->height = o->rand_h;
        pick_dims(t, dims);
    }
    return 0;
}

/* Every frame's configuration: the sweep, the tiny frames' turns, or the one given. */
static int setup_cfgs(tb *t, const int dims[3], int cap)
{
    const opts *o = &t->o;
    if (o->sweep) {
        t->nframes = sweep_cfgs(t, dims, t->cfg, cap);
        if (t->nframes < 0)
            return -1;
    } else if (o->tiny) {
        /* the sweep's configurations in turn, on frames of 1x1 and 2x2 pixels by turns */
        frame_cfg sw[128];
        unsigned char *swf = calloc(128, (size_t)(t->nchips > 0 ? t->nchips : 1));
        if (!swf)
            return -1;
        for (int f = 0; f < 128; f++)
            sw[f].node_front = swf + (size_t)f * (size_t)(t->nchips > 0 ? t->nchips : 1);
        int ns = sweep_cfgs(t, dims, sw, 128);
        if (ns <= 0) {
            free(swf);
            return -1;
        }
        t->nframes = o->tiny;
        for (int f = 0; f < t->nframes; f++) {
            unsigned char *nf = t->cfg[f].node_front;
            t->cfg[f] = sw[f % ns];
            t->cfg[f].node_front = nf;
            memcpy(nf, sw[f % ns].node_front, (size_t)(t->nchips > 0 ? t->nchips : 1));
        }
        free(swf);
    } else {
        sf_mode mode = o->nleaf_files ? t->leaf[0]->mode : (o->mode >= 0 ? (sf_mode)o->mode : SF_MODE_VOLUME);
        frame_cfg *c = &t->cfg[0];
        if (o->have_eye) {
            cfg_eye(t, c, dims, o->eye, mode, "given");
        } else if (o->have_front_bits) {
            c->mode = mode;
            c->persp_en = 1;
            for (int k = 0; k < t->nchips; k++)
                c->node_front[k] = o->front_bits[k] == '1';
            snprintf(c->label, sizeof c->label, "front bits %s", o->front_bits);
        } else {
            int sign[3] = {0, 0, 0};
            if (o->have_view_dir)
                sf_kd_view_signs(o->view_dir, sign);
            else if (o->have_view_sign)
                memcpy(sign, o->view_sign, sizeof sign);
            char l[40];
            snprintf(l, sizeof l, "view sign %d%d%d", sign[0], sign[1], sign[2]);
            cfg_parallel(c, t->nchips, sign, mode, l);
        }
        for (int f = 1; f < t->nframes; f++) {
            unsigned char *nf = t->cfg[f].node_front;
            t->cfg[f] = *c;
            t->cfg[f].node_front = nf;
            memcpy(nf, c->node_front, (size_t)(t->nchips > 0 ? t->nchips : 1));
        }
    }
    return 0;
}

/* Frame sizes, where each frame starts in the root stream. */
static int setup_sizes(tb *t)
{
    const opts *o = &t->o;
    t->foff = calloc((size_t)t->nframes + 1, sizeof *t->foff);
    if (!t->foff)
        return -1;
    for (int f = 0; f < t->nframes; f++) {
        t->cfg[f].width = o->tiny ? 1 + (f & 1) : t->width;
        t->cfg[f].height = o->tiny ? 1 + (f & 1) : t->height;
        t->foff[f + 1] = t->foff[f] + (size_t)t->cfg[f].width * (size_t)t->cfg[f].height;
    }
    t->width = t->cfg[0].width;
    t->height = t->cfg[0].height;
    t->P = (size_t)t->width * (size_t)t->height;

    return 0;
}

/* Random leaves: one frame per (frame, leaf), capped at 256 MiB of pixels; past the
 * cap leaves share frames round-robin (the benchmark's 64 x 1024x1024 case). */
static int setup_random(tb *t)
{
    const opts *o = &t->o;
    sf_err err;
    if (!o->nleaf_files) {
        size_t per = (t->P > 4 ? t->P : 4) * SF_LANES * sizeof(uint32_t);
        size_t want = (size_t)t->nframes * (size_t)t->n;
        size_t capn = ((size_t)256 << 20) / per;
        if (capn < 1)
            capn = 1;
        t->npool = (int)(want < capn ? want : capn);
        if ((size_t)t->npool < want)
            for (int f = 1; f < t->nframes; f++)
                if (t->cfg[f].mode != t->cfg[0].mode || t->cfg[f].width != t->cfg[0].width) {
                    fprintf(stderr, "tree: --random %dx%d: too large to vary the mode per frame\n", t->width,
                            t->height);
                    return -1;
                }
        t->pool = calloc((size_t)t->npool, sizeof *t->pool);
        t->leaf = calloc(want, sizeof *t->leaf);
        if (!t->pool || !t->leaf)
            return -1;
        for (size_t k = 0; k < want; k++) {
            int f = (int)(k / (size_t)t->n), i = (int)(k % (size_t)t->n);
            size_t pk = k % (size_t)t->npool;
            if (k < (size_t)t->npool) {
                uint64_t s = o->seed * 0x9E3779B97F4A7C15ull + k * 0xD1B54A32D192ED03ull + 1;
                if (sf_frame_random(&t->pool[pk], t->cfg[f].width, t->cfg[f].height, t->w, t->cfg[f].mode, s,
                                    t->kd.node[t->kd.leaf_node[i]].block, &err)) {
                    fprintf(stderr, "tree: %s\n", err.msg);
                    return -1;
                }
            }
            t->leaf[k] = &t->pool[pk];
        }
    }

    return 0;
}

/* The C model's root stream, frame by frame, and every leaf's SOF tuser. */
static int setup_model(tb *t)
{
    const opts *o = &t->o;
    sf_err err;
    double t0 = now_ms();
    t->expect = calloc((size_t)t->nframes, sizeof *t->expect);
    t->exp_chip_sat = calloc((size_t)(t->nchips > 0 ? t->nchips : 1), 1);
    unsigned char *front = calloc((size_t)(t->nchips > 0 ? t->nchips : 1), 1);
    unsigned char *csat = calloc((size_t)(t->nchips > 0 ? t->nchips : 1), 1);
    t->sof_user = calloc((size_t)t->nframes * (size_t)t->n, sizeof *t->sof_user);
    if (!t->expect || !t->exp_chip_sat || !front || !csat || !t->sof_user)
        return -1;
    sf_chip_cfg cc = {t->w, o->wrong_round ? !t->round : t->round};
    for (int f = 0; f < t->nframes; f++) {
        frame_cfg *c = &t->cfg[f];
        const sf_frame **lv = t->leaf + (size_t)f * (size_t)t->n;
        sf_tree_fronts(&t->kd, c->view_sign, c->persp_en, c->node_front, front);
        c->root_front = t->nchips ? front[0] : 0;
        /* every leaf's SOF: the frame's mode, its tag, the front bits on its way up */
        for (int i = 0; i < t->n; i++) {
            uint64_t path;
            sf_tree_leaf_path(&t->kd, i, front, &path);
            t->sof_user[(size_t)f * (size_t)t->n + (size_t)i] =
                sf_tuser(1, c->mode == SF_MODE_Z, 0, (unsigned)f, SF_TAG_W_DEFAULT, path);
        }
        /* identical leaves and configuration: reuse the previous frame's result */
        if (f > 0 && !memcmp(lv, lv - t->n, (size_t)t->n * sizeof *lv) && c->mode == t->cfg[f - 1].mode &&
            c->persp_en == t->cfg[f - 1].persp_en &&
            !memcmp(c->view_sign, t->cfg[f - 1].view_sign, sizeof c->view_sign) &&
            !memcmp(c->node_front, t->cfg[f - 1].node_front, (size_t)t->nchips)) {
            t->expect[f] = t->expect[f - 1];
            t->expect[f].px = NULL; /* shared: see expect_px() */
            continue;
        }
        if (o->wrong_front >= 0)
            front[o->wrong_front] ^= 1;
        int any = 0;
        if (sf_tree_composite(&t->kd, lv, front, c->mode, cc, &t->expect[f], csat, &any, &err)) {
            fprintf(stderr, "tree: %s\n", err.msg);
            return -1;
        }
        for (int k = 0; k < t->nchips; k++)
            t->exp_chip_sat[k] |= csat[k];
        t->exp_sat |= any;
    }
    free(front);
    free(csat);
    t->model_ms = now_ms() - t0;
    return 0;
}

static int setup(tb *t, const tree_tb_build *b, const tree_tb_io *io)
{
    if (setup_tree(t, b, io) || setup_files(t))
        return -1;
    const opts *o = &t->o;
    /* per-frame configuration */
    int cap = o->sweep ? 128 : o->tiny ? o->tiny : t->nframes;
    t->cfg = calloc((size_t)cap, sizeof *t->cfg);
    unsigned char *fstore = calloc((size_t)cap, (size_t)(t->nchips > 0 ? t->nchips : 1));
    if (!t->cfg || !fstore)
        return -1;
    for (int f = 0; f < cap; f++)
        t->cfg[f].node_front = fstore + (size_t)f * (size_t)(t->nchips > 0 ? t->nchips : 1);
    t->leaf = NULL;
    int dims[3];
    return setup_match(t, dims) || setup_cfgs(t, dims, cap) || setup_sizes(t) || setup_random(t) || setup_model(t);
}

/* Expected root lanes of global beat idx (frames that repeat their predecessor
 * share its pixels). */
static int frame_of(const tb *t, size_t idx)
{
    int lo = 0, hi = t->nframes - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (t->foff[mid] <= idx)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

static const uint32_t *expect_px(const tb *t, size_t idx)
{
    int f = frame_of(t, idx), g = f;
    while (g > 0 && !t->expect[g].px)
        g--;
    return t->expect[g].px + (idx - t->foff[f]) * SF_LANES;
}

typedef struct run_stats {
    long long cycles, beats_out, mismatches, dup, skip, extra, lost, bad_user_last;
    long long latency, first_in, first_out, last_out;
    long long leaf_short;
    long long trace_start, trace_root; /* cycles: the dump's first, the window's first root beat */
    int flags_bad;
    double sim_ms, sim_cpu_ms;
    int hang;
} run_stats;

static void progress_line(const tb *t, long long cycle, long long got, size_t total, double t0)
{
    fprintf(stderr, "\rtree: %lld cycles, root pixel %lld/%zu (%.0f%%), %.1f s", cycle, got, total,
            100.0 * (double)got / (double)total, (now_ms() - t0) / 1e3);
    (void)t;
}

void tree_tb_reset(tree_tb_io *io, tree_tb_model *m)
{
    io->rst = 1;
    io->m_tready = 1;
    for (int k = 0; k < TREE_TB_RESET_CYCLES; k++) {
        m->settle(m->ctx, io);
        m->tick(m->ctx);
    }
    io->rst = 0;
}

/* One leaf's place in its streams. Kept by increments: the divisions a global pixel
 * index would need cost more than the rest of a cycle. */
typedef struct leaf_state {
    const uint32_t *base; /* the current frame's pixels */
    size_t pos;           /* beats delivered */
    size_t px;            /* pixel of the current frame */
    size_t P;             /* the current frame's pixels */
    int fr, x, width;     /* frame, column, the current frame's width */
    long long first_fire; /* cycle of the first handshake, -1 before */
} leaf_state;

typedef struct decide_ctx {
    const tb *t;
    tree_tb_io *io;
    const leaf_state *ls;
    int lane_bits;
    uint32_t gap_th;
    uint64_t *rng;
} decide_ctx;

/* Every leaf without a beat on offer (except `skip`, -1 for none) presents its next beat
 * this cycle, or a gap: none is left, or the gap draw says stall. Leaves in ascending
 * order, one draw per leaf that could go, so a seed gives the same run as ever. A word of
 * 32 leaves at a time: tvalid and tlast are set as masks; a leaf's tuser is its frame's
 * SOF word (mode, tag, path) on the first beat and 0 on the others. */
static void decide_leaves(const decide_ctx *c, int skip)
{
    const tb *t = c->t;
    tree_tb_io *io = c->io;
    for (int k = 0; k < io->words_leaf; k++) {
        int left = t->n - 32 * k;
        uint32_t todo = ~io->s_tvalid[k] & (left >= 32 ? 0xffffffffu : (1u << left) - 1u);
        if (skip >= 0 && skip >> 5 == k)
            todo &= ~(1u << (skip & 31));
        uint32_t v = 0, l = 0;
        while (todo) {
            int b = __builtin_ctz(todo), i = 32 * k + b;
            todo &= todo - 1;
            const leaf_state *L = &c->ls[i];
            if (L->fr >= t->nframes)
                continue;
            if (c->gap_th && (uint32_t)(sf_rand_next(c->rng) >> 32) < c->gap_th)
                continue;
            pack_pixel(io->s_tdata, i, t->w, c->lane_bits, L->base + L->px * SF_LANES);
            v |= 1u << b;
            l |= (uint32_t)(L->x == L->width - 1) << b;
            uint64_t user = L->px == 0 ? t->sof_user[(size_t)L->fr * (size_t)t->n + (size_t)i] : 0;
            unsigned off = (unsigned)(i * io->leaf_tu);
            for (int r = 0; r < io->leaf_tu; r += 32) {
                int nb = io->leaf_tu - r < 32 ? io->leaf_tu - r : 32;
                put_bits(io->s_tuser, off + (unsigned)r, (unsigned)nb, (uint32_t)(user >> r));
            }
        }
        io->s_tvalid[k] |= v;
        io->s_tlast[k] = (io->s_tlast[k] & ~v) | l;
    }
}

/* The leaf handshakes of the coming edge (tvalid and tready both high): advance those
 * leaves and clear their tvalid for decide_leaves. Returns how many finished their
 * last frame. */
static int take_leaves(const tb *t, tree_tb_io *io, leaf_state *ls, long long cycle)
{
    int done = 0;
    for (int k = 0; k < io->words_leaf; k++) {
        uint32_t taken = io->s_tvalid[k] & io->s_tready[k];
        io->s_tvalid[k] &= ~taken;
        while (taken) {
            int i = 32 * k + __builtin_ctz(taken);
            taken &= taken - 1;
            leaf_state *L = &ls[i];
            if (L->pos++ == 0)
                L->first_fire = cycle;
            if (++L->x == L->width)
                L->x = 0;
            if (++L->px == L->P) {
                L->px = 0;
                if (++L->fr == t->nframes) {
                    done++;
                } else {
                    L->base = t->leaf[(size_t)L->fr * (size_t)t->n + (size_t)i]->px;
                    L->width = t->cfg[L->fr].width;
                    L->P = t->foff[L->fr + 1] - t->foff[L->fr];
                }
            }
        }
    }
    return done;
}

/* Where the root stream is: beats got, and the frame, pixel and column of the next. */
typedef struct root_cursor {
    size_t got, px, P;
    int frame, x, width, printed, ok_run;
    const uint32_t *base;
} root_cursor;

/* One root beat against the model: lanes, tuser (its frame's SOF word {tag, root's
 * front bit, zmode, 1} on the first beat, 0 on the others: what the leaves send there)
 * and tlast; mismatches counted, the first few printed, the onset of a misalignment
 * (a repeated or a skipped beat) told apart. */
static void check_root_beat(tb *t, const tree_tb_io *io, run_stats *rs, root_cursor *rc, sf_frame *root_out)
{
    const opts *o = &t->o;
    int w = t->w;
    size_t total = t->foff[t->nframes];
    if (rc->got >= total) {
        rs->extra++;
        return;
    }
    const uint32_t tmask = (1u << SF_TAG_W_DEFAULT) - 1, mask = sf_max(w);
    size_t px = rc->px;
    const uint32_t *e = rc->base + px * SF_LANES;
    uint32_t g[4];
    for (int l = 0; l < 4; l++)
        g[l] = get_bits(io->m_tdata, (unsigned)(l * w), (unsigned)w) & mask;
    uint32_t user = io->m_tuser, last = io->m_tlast;
    const frame_cfg *fc = &t->cfg[rc->frame];
    uint32_t eu = px == 0 ? (uint32_t)sf_tuser(1, fc->mode == SF_MODE_Z, fc->root_front,
                                               (unsigned)rc->frame & tmask, SF_TAG_W_DEFAULT, 0)
                          : 0u;
    uint32_t el = rc->x == rc->width - 1;
    int data_ok = !memcmp(g, e, sizeof g);
    if (!data_ok || user != eu || last != el) {
        rs->mismatches++;
        if (data_ok)
            rs->bad_user_last++;
        /* the onset of a misalignment (after at least 4 good beats, so that pixels equal
         * by chance inside a shifted run do not count twice) */
        const char *why = "";
        if (!data_ok && rc->got > 0 && !memcmp(g, expect_px(t, rc->got - 1), sizeof g)) {
            rs->dup += rc->ok_run >= 4;
            why = " (equals the previous beat: duplicated?)";
        } else if (!data_ok && rc->got + 1 < total && !memcmp(g, expect_px(t, rc->got + 1), sizeof g)) {
            rs->skip += rc->ok_run >= 4;
            why = " (equals the next beat: one lost?)";
        }
        rc->ok_run = 0;
        if (rc->printed < o->print_pixels) {
            rc->printed++;
            fprintf(stderr,
                    "tree: mismatch at frame %d pixel %zu (x=%zu y=%zu) [%s]: rtl %x %x %x %x user %x last %u, "
                    "model %x %x %x %x user %x last %u%s\n",
                    rc->frame, px, px % (size_t)rc->width, px / (size_t)rc->width, fc->label, g[0], g[1], g[2], g[3],
                    user, last, e[0], e[1], e[2], e[3], eu, el, why);
        }
    } else {
        rc->ok_run++;
    }
    if (root_out && rc->got < t->P)
        memcpy(root_out->px + px * SF_LANES, g, sizeof g);
    if (++rc->x == rc->width)
        rc->x = 0;
    if (++rc->px == rc->P) {
        rc->px = 0;
        if (++rc->frame < t->nframes) {
            rc->base = expect_px(t, t->foff[rc->frame]);
            rc->width = t->cfg[rc->frame].width;
            rc->P = t->foff[rc->frame + 1] - t->foff[rc->frame];
        }
    }
}

/* The protocol faults (--inject-valid-drop, --inject-data-change), once each, on a leaf
 * whose beat was not taken at this edge; returns the leaf held low, or -1. */
static int inject_faults(tb *t, tree_tb_io *io, long long cycle)
{
    opts *o = &t->o;
    int held_low = -1;
    if (o->inject_valid_drop >= 0 && get_bit(io->s_tvalid, o->inject_valid_drop)) {
        held_low = o->inject_valid_drop;
        put_bit(io->s_tvalid, held_low, 0);
        fprintf(stderr, "tree: injected: leaf %d lowers tvalid before its handshake at cycle %lld\n", held_low, cycle);
        o->inject_valid_drop = -1;
    }
    if (o->inject_data_change >= 0 && get_bit(io->s_tvalid, o->inject_data_change)) {
        int L = o->inject_data_change, lane_bits = 4 * t->w;
        put_bit(io->s_tdata, L * lane_bits, !get_bit(io->s_tdata, L * lane_bits));
        fprintf(stderr, "tree: injected: leaf %d changes tdata while stalled at cycle %lld\n", L, cycle);
        o->inject_data_change = -1;
    }
    return held_low;
}

/* After the run: latency, cycles, lost beats, short leaves, the status flags against the
 * model (whole frames, in step, nothing dropped). */
static void finish_stats(const tb *t, const tree_tb_io *io, const leaf_state *ls, size_t got, run_stats *rs)
{
    size_t total = t->foff[t->nframes];
    rs->cycles = rs->last_out + 1;
    long long in0 = -1;
    for (int i = 0; i < t->n; i++) {
        if (ls[i].first_fire > in0)
            in0 = ls[i].first_fire;
        if (ls[i].pos != total)
            rs->leaf_short++;
    }
    rs->first_in = in0;
    rs->latency = rs->first_out >= 0 && in0 >= 0 ? rs->first_out - in0 : -1;
    rs->lost = got < total ? (long long)(total - got) : 0;
    if ((int)io->stat_sat != t->exp_sat || io->stat_sync_err != 0 || io->stat_drop != 0)
        rs->flags_bad++;
    for (int k = 0; k < t->nchips; k++)
        if (get_bit(io->node_stat_sat, k) != t->exp_chip_sat[k] || get_bit(io->node_stat_sync_err, k) ||
            get_bit(io->node_stat_drop, k))
            rs->flags_bad++;
}

/* --trace: open the dump; with --trace-window it starts switched off. */
static int trace_begin(const opts *o, tree_tb_model *m, int *tracing, int *trace_on)
{
    if (!m->trace_open) {
        fprintf(stderr, "tree: --trace: this model was built without tracing (tb/tree_build.sh --trace)\n");
        return -1;
    }
    if (m->trace_open(m->ctx, o->trace))
        return -1;
    *tracing = 1;
    *trace_on = o->trace_last < 0;
    m->trace_enable(m->ctx, *trace_on);
    return 0;
}

/* The leaves' states before the first cycle (NULL when out of memory). */
static leaf_state *leaf_states(const tb *t)
{
    leaf_state *ls = calloc((size_t)t->n, sizeof *ls);
    if (!ls)
        return NULL;
    for (int i = 0; i < t->n; i++) {
        ls[i].first_fire = -1;
        ls[i].base = t->leaf[i]->px;
        ls[i].width = t->cfg[0].width;
        ls[i].P = t->foff[1];
    }
    return ls;
}

/* The statistics of a run before its first cycle: nothing counted, no cycle seen. */
static void stats_begin(run_stats *rs)
{
    memset(rs, 0, sizeof *rs);
    rs->first_out = rs->last_out = -1;
    rs->trace_start = rs->trace_root = -1;
}

static int run(tb *t, tree_tb_io *io, tree_tb_model *m, run_stats *rs, sf_frame *root_out)
{
    opts *o = &t->o;
    int n = t->n;
    size_t total = t->foff[t->nframes];
    leaf_state *ls = leaf_states(t);
    if (!ls)
        return -1;
    stats_begin(rs);
    uint64_t rng = o->seed * 0xA24BAED4963EE407ull + 12345u;
    /* probabilities as 32-bit thresholds: a draw below the threshold means "stall" */
    uint32_t gap_th = (uint32_t)(o->p_gap * 4294967296.0), bp_th = (uint32_t)(o->p_bp * 4294967296.0);
    int tracing = 0, trace_on = 0;
    if (o->trace && trace_begin(o, m, &tracing, &trace_on)) {
        free(ls);
        return -1;
    }

    tree_tb_reset(io, m);

    decide_ctx dc = {t, io, ls, 4 * t->w, gap_th, &rng};
    decide_leaves(&dc, -1);

    double t0 = now_ms(), last_prog = t0, c0 = cpu_ms();
    long long cycle = 0, idle = 0, drain = -1;
    int leaves_done = 0;
    root_cursor rc = {0, 0, t->foff[1], 0, 0, t->cfg[0].width, 0, 4, expect_px(t, 0)};
    for (;;) {
        int bp = drain < 0 && bp_th && (uint32_t)(sf_rand_next(&rng) >> 32) < bp_th;
        io->m_tready = !bp;
        if (tracing && !trace_on && o->trace_last >= 0) {
            for (int i = 0; i < n && !trace_on; i++)
                trace_on = get_bit(io->s_tvalid, i) && ls[i].pos >= (size_t)o->trace_first;
            if (trace_on) {
                m->trace_enable(m->ctx, 1);
                rs->trace_start = cycle;
            }
        }
        m->settle(m->ctx, io);

        /* the root's beat at this edge (checked 0 or 2 times when a fault is injected) */
        int reps = 0;
        if (io->m_tvalid && io->m_tready) {
            idle = 0;
            reps = o->inject_drop == rs->beats_out ? 0 : o->inject_dup == rs->beats_out ? 2 : 1;
            if (tracing && trace_on && rs->trace_root < 0 && (long)rc.got >= o->trace_first)
                rs->trace_root = cycle;
            rs->beats_out++;
            if (rs->first_out < 0)
                rs->first_out = cycle;
            rs->last_out = cycle;
        } else {
            idle++;
        }
        for (int rep = 0; rep < reps; rep++) {
            check_root_beat(t, io, rs, &rc, root_out);
            if (tracing && o->trace_last >= 0 && trace_on && (long)rc.got >= o->trace_last) {
                trace_on = 0;
                tracing = 0;
                m->trace_enable(m->ctx, 0);
            }
            rc.got++;
        }
        /* the leaves' beats at this edge */
        leaves_done += take_leaves(t, io, ls, cycle);
        m->tick(m->ctx);
        cycle++;
        decide_leaves(&dc, inject_faults(t, io, cycle));

        if (drain < 0 && rc.got >= total)
            drain = 64 + 32LL * t->kd.depth; /* time for any extra beat to surface */
        if (drain >= 0 && drain-- == 0)
            break;
        /* every leaf has delivered everything: what has not come out by now is lost */
        if (leaves_done == n && idle > 1000 + 100LL * t->kd.depth)
            break;
        if (idle > o->max_idle) {
            rs->hang = 1;
            break;
        }
        if (o->progress && (cycle & 0xffff) == 0 && now_ms() - last_prog > 500) {
            last_prog = now_ms();
            progress_line(t, cycle, (long long)rc.got, total, t0);
        }
    }
    rs->sim_ms = now_ms() - t0;
    rs->sim_cpu_ms = cpu_ms() - c0;
    if (o->progress && rs->sim_ms > 500)
        fprintf(stderr, "\n");
    finish_stats(t, io, ls, rc.got, rs);
    if (tracing || o->trace)
        m->trace_enable(m->ctx, 0);
    free(ls);
    return 0;
}

int tree_tb_main(int argc, char **argv, const tree_tb_build *build, tree_tb_io *io, tree_tb_model *model)
{
    tb t;
    memset(&t, 0, sizeof t);
    int pr = parse_opts(argc, argv, build);
    if (pr)
        return pr - 1;
    t.o = tree_opts;
    if (setup(&t, build, io))
        return 2;
    sf_frame root;
    memset(&root, 0, sizeof root);
    sf_err err;
    if (t.o.out && sf_frame_init(&root, t.width, t.height, t.w, t.cfg[0].mode, &err)) {
        fprintf(stderr, "tree: %s\n", err.msg);
        return 2;
    }
    run_stats rs;
    if (run(&t, io, model, &rs, t.o.out ? &root : NULL))
        return 2;
    if (model->finish)
        model->finish(model->ctx);
    size_t total = t.foff[t.nframes];
    int ok = rs.mismatches == 0 && rs.lost == 0 && rs.extra == 0 && !rs.hang && rs.flags_bad == 0 &&
             rs.leaf_short == 0;
    double ppc = rs.cycles > 0 ? (double)rs.beats_out / (double)rs.cycles : 0.0;
    double pps = rs.sim_ms > 0 ? (double)rs.beats_out / (rs.sim_ms / 1e3) : 0.0;
    if (!t.o.quiet)
        for (int f = 0; f < t.nframes && t.o.sweep; f++)
            fprintf(stderr, "tree: frame %d: %s\n", f, t.cfg[f].label);
    printf("tree %s: leaves %d chips %d depth %d frames %d pixels %zu cycles %lld pixels/cycle %.4f latency %lld "
           "mismatches %lld lost %lld skipped %lld duplicated %lld extra %lld flags_bad %d sim_ms %.1f sim_cpu_ms %.1f "
           "model_ms %.1f "
           "pixels/s %.0f chip-pixels/s %.0f stall %.2f backpressure %.2f%s -> %s\n",
           build->key, t.n, t.nchips, t.kd.depth, t.nframes, total, rs.cycles, ppc, rs.latency, rs.mismatches,
           rs.lost, rs.skip, rs.dup, rs.extra, rs.flags_bad, rs.sim_ms, rs.sim_cpu_ms, t.model_ms, pps, pps * t.nchips, t.o.p_gap,
           t.o.p_bp, rs.hang ? " HANG" : "", ok ? "ok" : "MISMATCH");
    if (t.o.json) {
        FILE *fp = fopen(t.o.json, "w");
        if (!fp) {
            fprintf(stderr, "tree: %s: cannot create: %s\n", t.o.json, strerror(errno));
            return 2;
        }
        fprintf(fp,
                "{\"key\": \"%s\", \"grid\": \"%s\", \"leaves\": %d, \"chips\": %d, \"depth\": %d, \"frames\": %d, "
                "\"width\": %d, \"height\": %d, \"W\": %d, \"round\": %d, \"pixels\": %zu, \"cycles\": %lld, "
                "\"pixels_per_cycle\": %.6f, \"latency_cycles\": %lld, \"mismatches\": %lld, \"lost\": %lld, "
                "\"skipped\": %lld, "
                "\"duplicated\": %lld, \"extra\": %lld, \"flags_bad\": %d, \"stat_sat\": %u, "
                "\"stat_sync_err\": %u, \"stat_drop\": %u, \"hang\": %d, \"sim_ms\": %.3f, \"sim_cpu_ms\": %.3f, "
                "\"model_ms\": %.3f, "
                "\"pixels_per_s\": %.1f, \"chip_pixels_per_s\": %.1f, \"trace_start_time\": %lld, "
                "\"trace_root_time\": %lld, \"ok\": %s}\n",
                build->key, build->grid, t.n, t.nchips, t.kd.depth, t.nframes, t.width, t.height, t.w, t.round,
                total, rs.cycles, ppc, rs.latency, rs.mismatches, rs.lost, rs.skip, rs.dup, rs.extra, rs.flags_bad,
                io->stat_sat, io->stat_sync_err, io->stat_drop, rs.hang, rs.sim_ms, rs.sim_cpu_ms, t.model_ms, pps, pps * t.nchips,
                tree_tb_dump_time(rs.trace_start), tree_tb_dump_time(rs.trace_root), ok ? "true" : "false");
        if (fclose(fp) != 0) {
            fprintf(stderr, "tree: %s: write failed\n", t.o.json);
            return 2;
        }
    }
    if (t.o.out) {
        if (sf_stream_write(t.o.out, &root, &err)) {
            fprintf(stderr, "tree: %s\n", err.msg);
            return 2;
        }
        sf_frame_free(&root);
    }
    for (int f = 0; f < t.nframes; f++)
        if (t.expect[f].px)
            sf_frame_free(&t.expect[f]);
    for (int k = 0; k < t.npool; k++)
        sf_frame_free(&t.pool[k]);
    free(t.pool);
    free(t.leaf);
    free(t.expect);
    free(t.exp_chip_sat);
    free(t.foff);
    free(t.sof_user);
    if (t.cfg)
        free(t.cfg[0].node_front);
    free(t.cfg);
    sf_kd_free(&t.kd);
    return ok ? 0 : 1;
}
