/* soak_tb.c — the soak run: a long stream of frames through the Verilated chip tree
 * under random stalls, every root beat checked against the C model (docs/reliability.md,
 * "Soak").
 *
 * It replaces the logic of the tree harness (tb/tree_tb.c) behind the same thin
 * Verilator layer (tb/tree_main.cpp, unchanged): this file defines tree_tb_main, and
 * tree_tb.c's definition is linked weakened (mk/reliab.mk), so the port I/O code
 * (tree_tb_io_init) is shared rather than copied. The difference from the tree
 * harness is memory: the tree harness holds every frame's expected stream, a soak
 * of 10^8 beats cannot, so frames cycle through a few leaf sets and view
 * configurations whose expected root streams are computed once (3 leaf sets x 10
 * configurations = 30 distinct frames, in an order with period 30).
 *
 * Counted: beats accepted at every leaf (each must take exactly as many beats as
 * the root must give) and at the root; lost, duplicated, extra and mismatched root
 * beats; the status flags against the model. Chips are sf_comp_checked, so every
 * stream port of every chip is under a protocol monitor for the whole soak.
 * Self-checks (--fault-model, --fault-drop): a deliberately wrong model bit must
 * give exactly one mismatch; a leaf that skips one beat must fail the run.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_opt.h"
#include "sf_randframe.h"
#include "sf_tree.h"
#include "tree_bus.h"
#include "tree_tb.h"

#define NSETS 3  /* leaf sets: two in volume mode, one in Z mode */
#define NCFGS 10 /* 8 parallel view octants, 2 perspective (random node_front) */

typedef struct soak_opts {
    long long beats;      /* root beats to run */
    int width, height;
    double p_gap, p_bp;
    long long seed;
    int progress, quiet;
    long long fault_model; /* root beat whose expected value is wrong, -1: none */
    long long fault_drop;  /* leaf 0 skips its beat with this index, -1: none */
    const char *json;
} soak_opts;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static soak_opts so;

/* A count: a whole number, 1e8 style accepted. */
static int opt_count(void *dst, const char *s, sf_err *err)
{
    char *end;
    errno = 0;
    double d = strtod(s, &end);
    if (errno || *end || end == s || d < 0 || d > 9e18 || d != (double)(long long)d)
        return sf_err_set(err, "'%s': expected a whole number", s);
    *(long long *)dst = (long long)d;
    return 0;
}

static int opt_size(void *dst, const char *s, sf_err *err)
{
    (void)dst;
    char tail;
    if (sscanf(s, "%dx%d%c", &so.width, &so.height, &tail) != 2 || so.width < 1 || so.height < 1 ||
        so.width > 4096 || so.height > 4096)
        return sf_err_set(err, "'%s': expected WIDTHxHEIGHT, each 1..4096", s);
    return 0;
}

static const sf_opt soak_table[] = {
    {"beats", 0, SF_OPT_CALL, &so.beats, "N", "root beats to run (100000000; 1e8 style accepted)", 0, 0, opt_count},
    {"size", 0, SF_OPT_CALL, NULL, "WxH", "frame size (128x64)", 0, 0, opt_size},
    {"stall", 0, SF_OPT_DOUBLE, &so.p_gap, "P", "probability a leaf inserts a gap before a beat (0.25)", 0, 0.999999,
     NULL},
    {"backpressure", 0, SF_OPT_DOUBLE, &so.p_bp, "P", "probability the root's tready is low in a cycle (0.25)", 0,
     0.999999, NULL},
    {"seed", 0, SF_OPT_CALL, &so.seed, "S", "random seed (1)", 0, 0, opt_count},
    {"json", 0, SF_OPT_STR, &so.json, "FILE", "write the figures as JSON", 0, 0, NULL},
    {"progress", 0, SF_OPT_FLAG, &so.progress, NULL, "progress line on stderr even when it is not a terminal", 0, 0,
     NULL},
    {"quiet", 'q', SF_OPT_FLAG, &so.quiet, NULL, "only the summary line", 0, 0, NULL},
    {"fault-model", 0, SF_OPT_CALL, &so.fault_model, "K", "corrupt the expected value of root beat K (1 mismatch)",
     0, 0, opt_count},
    {"fault-drop", 0, SF_OPT_CALL, &so.fault_drop, "K", "leaf 0 silently skips its beat K (the run must fail)", 0, 0,
     opt_count},
    {0},
};

/* Returns 0 to go on, else the exit code + 1. */
static int parse_opts(int argc, char **argv, const tree_tb_build *b)
{
    memset(&so, 0, sizeof so);
    so.beats = 100000000LL;
    so.width = 128;
    so.height = 64;
    so.p_gap = so.p_bp = 0.25;
    so.seed = 1;
    so.fault_model = so.fault_drop = -1;
    so.progress = isatty(2);
    char about[256];
    snprintf(about, sizeof about,
             "Stream frames through the Verilated chip tree of this soak build (grid %s, key %s;\n"
             "with --checked builds, protocol monitors on every port) under random stalls; check\n"
             "every root beat against the C model.\n",
             b->grid, b->key);
    sf_cmd cmd = {"soak", "[options]", about, soak_table, 0, 0,
                  "Exit status: 0 no lost, duplicated, extra or mismatched beat; 1 otherwise; 2 bad usage.\n", "Vtree"};
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    return rc ? sf_opt_exit(rc) + 1 : 0;
}

/* One view configuration of the tree's inputs. */
typedef struct soak_cfg {
    int view_sign[3];
    int persp_en;
    unsigned char *node_front; /* nchips */
    int root_front;            /* the root chip's front bit */
} soak_cfg;

typedef struct soak {
    soak_opts o;
    sf_kd kd;
    int n, nchips, w;
    size_t P;
    sf_frame *leaves;       /* NSETS * n */
    soak_cfg cfg[NCFGS];
    sf_frame expect[NSETS * NCFGS];
    uint64_t *sof_user;     /* (set * NCFGS + cfg) * n + leaf: a leaf's SOF tuser, tag 0 */
    int exp_sat;
} soak;

static sf_mode set_mode(int set) { return set == NSETS - 1 ? SF_MODE_Z : SF_MODE_VOLUME; }
/* Frame f uses leaf set f % NSETS and configuration f % NCFGS (coprime: period 30). */
static int frame_set(long long f) { return (int)(f % NSETS); }
static int frame_cfg(long long f) { return (int)(f % NCFGS); }

static int setup(soak *s, const tree_tb_build *b, tree_tb_io *io)
{
    sf_err err;
    int grid[3];
    if (sf_kd_parse_grid(b->grid, grid, &err) || sf_kd_build(&s->kd, grid, NULL, &err)) {
        fprintf(stderr, "soak: %s\n", err.msg);
        return -1;
    }
    if (strcmp(b->keep, "all") != 0) {
        fprintf(stderr, "soak: this build has a keep-mask (%s); the soak runs full trees only\n", b->keep);
        return -1;
    }
    s->n = s->kd.nleaves;
    s->nchips = s->kd.nchips;
    s->w = io->w;
    if (s->n != io->nleaves || s->nchips != io->nchips) {
        fprintf(stderr, "soak: grid %s gives %d leaves, the model has %d\n", b->grid, s->n, io->nleaves);
        return -1;
    }
    s->P = (size_t)s->o.width * (size_t)s->o.height;
    s->leaves = calloc((size_t)NSETS * (size_t)s->n, sizeof *s->leaves);
    if (!s->leaves)
        return -1;
    for (int set = 0; set < NSETS; set++)
        for (int i = 0; i < s->n; i++) {
            uint64_t seed = s->o.seed * 0x9E3779B97F4A7C15ull + (uint64_t)(set * s->n + i) * 0xD1B54A32D192ED03ull + 7;
            if (sf_frame_random(&s->leaves[set * s->n + i], s->o.width, s->o.height, s->w, set_mode(set), seed,
                                s->kd.node[s->kd.leaf_node[i]].block, &err)) {
                fprintf(stderr, "soak: %s\n", err.msg);
                return -1;
            }
        }
    uint64_t rng = s->o.seed ^ 0x5DEECE66Dull;
    for (int c = 0; c < NCFGS; c++) {
        soak_cfg *k = &s->cfg[c];
        k->node_front = calloc((size_t)(s->nchips > 0 ? s->nchips : 1), 1);
        if (!k->node_front)
            return -1;
        if (c < 8) {
            for (int a = 0; a < 3; a++)
                k->view_sign[a] = (c >> a) & 1;
        } else {
            k->persp_en = 1;
            for (int ch = 0; ch < s->nchips; ch++)
                k->node_front[ch] = (unsigned char)(sf_rand_next(&rng) & 1u);
        }
    }
    unsigned char *front = calloc((size_t)(s->nchips > 0 ? s->nchips : 1), 1);
    const sf_frame **lv = calloc((size_t)s->n, sizeof *lv);
    if (!front || !lv)
        return -1;
    sf_chip_cfg cc = {s->w, io->round};
    s->sof_user = calloc((size_t)NSETS * NCFGS * (size_t)s->n, sizeof *s->sof_user);
    if (!s->sof_user)
        return -1;
    for (int set = 0; set < NSETS; set++)
        for (int c = 0; c < NCFGS; c++) {
            for (int i = 0; i < s->n; i++)
                lv[i] = &s->leaves[set * s->n + i];
            sf_tree_fronts(&s->kd, s->cfg[c].view_sign, s->cfg[c].persp_en, s->cfg[c].node_front, front);
            s->cfg[c].root_front = s->nchips ? front[0] : 0;
            for (int i = 0; i < s->n; i++) {
                uint64_t path;
                sf_tree_leaf_path(&s->kd, i, front, &path);
                s->sof_user[((size_t)set * NCFGS + (size_t)c) * (size_t)s->n + (size_t)i] =
                    sf_tuser(1, set_mode(set) == SF_MODE_Z, 0, 0, io->tag_w, path);
            }
            int any = 0;
            if (sf_tree_composite(&s->kd, lv, front, set_mode(set), cc, &s->expect[set * NCFGS + c], NULL, &any,
                                  &err)) {
                fprintf(stderr, "soak: %s\n", err.msg);
                return -1;
            }
            s->exp_sat |= any;
        }
    free(front);
    free(lv);
    return 0;
}

/* A soak run's moving parts: the leaves' positions and offers, the random stream, the
 * root's tally. */
typedef struct soak_run {
    soak *s;
    tree_tb_io *io;
    long long beats;     /* root beats checked: whole frames */
    long long *pos;      /* leaf i's next beat */
    unsigned char *valid;
    uint64_t rng;
    uint32_t gap_th;
    long long got, mismatches, dup, skip, extra;
    int printed;
} soak_run;

/* Leaf i presents its beat pos[i] (or a gap); its SOF beat carries the frame's
 * configuration (mode, tag, the front bits on its way up). */
static void decide(soak_run *r, int i)
{
    const soak *s = r->s;
    const soak_opts *o = &s->o;
    tree_tb_io *io = r->io;
    int n = s->n, w = s->w;
    long long p = r->pos[i];
    if (o->fault_drop >= 0 && i == 0 && p == o->fault_drop)
        r->pos[0] = ++p; /* the injected fault: this beat is never sent */
    int ok = p < r->beats;
    long long f = ok ? p / (long long)s->P : 0;
    size_t px = ok ? (size_t)(p % (long long)s->P) : 0;
    if (ok && r->gap_th && (uint32_t)(sf_rand_next(&r->rng) >> 32) < r->gap_th)
        ok = 0;
    r->valid[i] = (unsigned char)ok;
    put_bit(io->s_tvalid, i, ok);
    if (!ok)
        return;
    const sf_frame *lf = &s->leaves[frame_set(f) * n + i];
    const uint32_t *q = lf->px + px * SF_LANES;
    unsigned off = (unsigned)(i * 4 * w);
    for (int l = 0; l < 4; l++)
        put_bits(io->s_tdata, off + (unsigned)(l * w), (unsigned)w, q[l]);
    const uint64_t tmask = (1ull << io->tag_w) - 1;
    uint64_t u = px ? 0
                    : s->sof_user[((size_t)frame_set(f) * NCFGS + (size_t)frame_cfg(f)) * (size_t)n + (size_t)i] |
                          ((uint64_t)f & tmask) << 3;
    for (int k = 0; k < io->leaf_tu; k += 32)
        put_bits(io->s_tuser, (unsigned)(i * io->leaf_tu + k), (unsigned)(io->leaf_tu - k < 32 ? io->leaf_tu - k : 32),
                 (uint32_t)(u >> k));
    put_bit(io->s_tlast, i, (int)(px % (size_t)o->width) == o->width - 1);
}

/* The root's beat against the model: lanes, tuser, tlast; a repeat or a skip told apart. */
static void check_root(soak_run *r)
{
    const soak *s = r->s;
    const soak_opts *o = &s->o;
    const tree_tb_io *io = r->io;
    int w = s->w;
    if (r->got >= r->beats) {
        r->extra++;
        return;
    }
    long long f = r->got / (long long)s->P;
    size_t px = (size_t)(r->got % (long long)s->P);
    const sf_frame *ef = &s->expect[frame_set(f) * NCFGS + frame_cfg(f)];
    uint32_t e[4], g[4], mask = sf_max(w);
    memcpy(e, ef->px + px * SF_LANES, sizeof e);
    if (r->got == o->fault_model)
        e[0] ^= 1u; /* the injected fault: the model is wrong here */
    for (int l = 0; l < 4; l++)
        g[l] = get_bits(io->m_tdata, (unsigned)(l * w), (unsigned)w) & mask;
    uint32_t eu = px ? 0u
                     : (uint32_t)sf_tuser(1, set_mode(frame_set(f)) == SF_MODE_Z, s->cfg[frame_cfg(f)].root_front,
                                          (unsigned)f, io->tag_w, 0);
    int el = (int)(px % (size_t)o->width) == o->width - 1;
    if (!memcmp(g, e, sizeof g) && io->m_tuser == eu && (int)io->m_tlast == el)
        return;
    r->mismatches++;
    const char *why = "";
    if (px > 0 && !memcmp(g, ef->px + (px - 1) * SF_LANES, sizeof g)) {
        r->dup++;
        why = " (equals the previous beat: duplicated?)";
    } else if (px + 1 < s->P && !memcmp(g, ef->px + (px + 1) * SF_LANES, sizeof g)) {
        r->skip++;
        why = " (equals the next beat: one lost?)";
    }
    if (r->printed++ < 8)
        fprintf(stderr,
                "soak: mismatch at root beat %lld (frame %lld pixel %zu): rtl %x %x %x %x user %x last %d, model %x %x "
                "%x %x user %x last %d%s\n",
                r->got, f, px, g[0], g[1], g[2], g[3], io->m_tuser, (int)io->m_tlast, e[0], e[1], e[2], e[3], eu, el,
                why);
}

/* The summary line and the optional JSON; returns the exit status. */
static int report(const soak_run *r, const tree_tb_build *b, long long cycle, int hang, double secs)
{
    const soak *s = r->s;
    const soak_opts *o = &s->o;
    const tree_tb_io *io = r->io;
    long long beats = r->beats, nframes = beats / (long long)s->P;
    long long lost = r->got < beats ? beats - r->got : 0, leaf_bad = 0, leaf_min = beats, leaf_max = 0;
    for (int i = 0; i < s->n; i++) {
        if (r->pos[i] != beats)
            leaf_bad++;
        if (r->pos[i] < leaf_min)
            leaf_min = r->pos[i];
        if (r->pos[i] > leaf_max)
            leaf_max = r->pos[i];
    }
    int flags_bad = (int)io->stat_sat != s->exp_sat || io->stat_sync_err != 0 || io->stat_drop != 0;
    int ok = !r->mismatches && !lost && !r->extra && !leaf_bad && !hang && !flags_bad;
    double bps = secs > 0 ? (double)r->got / secs : 0.0;
    printf("soak %s: leaves %d chips %d depth %d frames %lld (%dx%d, %d distinct) root beats %lld/%lld "
           "leaf beats %lld..%lld of %lld each (%lld leaves short) cycles %lld mismatches %lld lost %lld "
           "duplicated %lld extra %lld flags_bad %d hang %d sim_s %.1f beats/s %.0f chip-beats/s %.0f "
           "stall %.2f backpressure %.2f seed %llu -> %s\n",
           b->key, s->n, s->nchips, s->kd.depth, nframes, o->width, o->height, NSETS * NCFGS, r->got, beats, leaf_min,
           leaf_max, beats, leaf_bad, cycle, r->mismatches, lost + r->skip, r->dup, r->extra, flags_bad, hang, secs,
           bps, bps * s->nchips, o->p_gap, o->p_bp, (unsigned long long)o->seed, ok ? "ok" : "FAILED");
    if (o->json) {
        FILE *fp = fopen(o->json, "w");
        if (!fp) {
            fprintf(stderr, "soak: %s: cannot create\n", o->json);
            return 1;
        }
        fprintf(fp,
                "{\"key\": \"%s\", \"leaves\": %d, \"chips\": %d, \"depth\": %d, \"frames\": %lld, \"width\": %d, "
                "\"height\": %d, \"root_beats\": %lld, \"expected_beats\": %lld, \"leaf_beats_min\": %lld, "
                "\"leaf_beats_max\": %lld, \"leaves_short\": %lld, \"cycles\": %lld, \"mismatches\": %lld, "
                "\"lost\": %lld, \"duplicated\": %lld, \"extra\": %lld, \"flags_bad\": %d, \"hang\": %d, "
                "\"sim_s\": %.3f, \"beats_per_s\": %.1f, \"stall\": %.3f, \"backpressure\": %.3f, \"seed\": %llu, "
                "\"ok\": %s}\n",
                b->key, s->n, s->nchips, s->kd.depth, nframes, o->width, o->height, r->got, beats, leaf_min, leaf_max,
                leaf_bad, cycle, r->mismatches, lost + r->skip, r->dup, r->extra, flags_bad, hang, secs, bps, o->p_gap,
                o->p_bp, (unsigned long long)o->seed, ok ? "true" : "false");
        fclose(fp);
    }
    return ok ? 0 : 1;
}

int tree_tb_main(int argc, char **argv, const tree_tb_build *b, tree_tb_io *io, tree_tb_model *m)
{
    static soak s;
    int pr = parse_opts(argc, argv, b);
    if (pr)
        return pr - 1;
    s.o = so;
    if (setup(&s, b, io))
        return 2;
    const soak_opts *o = &s.o;
    const int n = s.n;
    /* The last frame may be partial in the count but is sent whole: a frame is the
     * unit of the protocol. The beats actually checked are nframes * P. */
    const long long nframes = (o->beats + (long long)s.P - 1) / (long long)s.P;
    soak_run r = {&s, io, nframes * (long long)s.P, calloc((size_t)n, sizeof(long long)), calloc((size_t)n, 1),
                  o->seed * 0xA24BAED4963EE407ull + 99991u, (uint32_t)(o->p_gap * 4294967296.0), 0, 0, 0, 0, 0, 0};
    if (!r.pos || !r.valid)
        return 2;
    uint32_t bp_th = (uint32_t)(o->p_bp * 4294967296.0);

    tree_tb_reset(io, m);
    for (int i = 0; i < n; i++)
        decide(&r, i);

    long long cycle = 0, idle = 0, drain = -1;
    int hang = 0;
    double t0 = now_s(), last_prog = t0;
    for (;;) {
        io->m_tready = !(drain < 0 && bp_th && (uint32_t)(sf_rand_next(&r.rng) >> 32) < bp_th);
        m->settle(m->ctx, io);
        if (io->m_tvalid && io->m_tready) {
            idle = 0;
            check_root(&r);
            r.got++;
        } else {
            idle++;
        }
        for (int i = 0; i < n; i++)
            if (r.valid[i] && get_bit(io->s_tready, i)) {
                r.pos[i]++;
                r.valid[i] = 0;
            }
        m->tick(m->ctx);
        cycle++;
        for (int i = 0; i < n; i++)
            if (!r.valid[i])
                decide(&r, i);
        if (drain < 0 && r.got >= r.beats)
            drain = 64 + 32LL * s.kd.depth; /* time for any extra beat to surface */
        if (drain >= 0 && drain-- == 0)
            break;
        if (idle > 100000) {
            hang = 1;
            break;
        }
        if (o->progress && (cycle & 0xfffff) == 0 && now_s() - last_prog > 1.0) {
            last_prog = now_s();
            double el = last_prog - t0;
            fprintf(stderr, "\rsoak: %lld/%lld root beats (%.1f%%), %.0f beats/s, %lld mismatches, %.0f s left   ",
                    r.got, r.beats, 100.0 * (double)r.got / (double)r.beats, (double)r.got / el, r.mismatches,
                    r.got ? el * (double)(r.beats - r.got) / (double)r.got : 0.0);
        }
    }
    double secs = now_s() - t0;
    if (o->progress && secs > 1.0)
        fprintf(stderr, "\n");
    m->finish(m->ctx);
    int rc = report(&r, b, cycle, hang, secs);
    free(r.pos);
    free(r.valid);
    return rc;
}
