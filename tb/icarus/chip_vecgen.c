/* chip_vecgen.c — make a cycle-by-cycle vector set for one chip from the C model
 * (docs/vectors.md); tb/icarus/replay_tb.v replays it under Icarus.
 *
 * Every frame carries its configuration in-band: its SOF beats' tuser holds the
 * frame's mode, front bit and tag (the frame number mod 2^TAG_W, one more each frame)
 * and random PASS_W header bits; every other beat has random bits above tuser[0]
 * (which the chip passes on but must not read), so the vectors also test "taken from
 * the start of frame". Default scenario, in this order, as one continuous run:
 *   reset; the 625 directed extreme pairs in each mode x front (no stalls: full rate);
 *   tiny frames back to back at full rate, each with another configuration than the
 *   one before;
 *   random valid semiframes with random gaps on both inputs and backpressure;
 *   arbitrary values (saturation fires) under heavier stalls;
 *   a reset in the middle of a frame, then more frames (the chip must drop the rest of
 *   the interrupted frame and resume at the next SOF);
 * and, each after a reset of its own so that its flags rise inside it:
 *   frames whose lines differ in length on the two inputs (stat_sync_err);
 *   a tag skew: input b one frame behind (its extra, older frame dropped: stat_drop),
 *   then the same with a behind;
 *   a frame started without SOF after reset on input a (dropped; b's frame of that
 *   tag, now the older, dropped too).
 * With --a/--b the two inputs are instead the pixels of two stream files (e.g.
 * rendered blocks), one frame, random stalls.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chip_vec.h"
#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_frame.h"
#include "sf_opt.h"
#include "sf_randframe.h"

/* the project's generator (splitmix64, cmodel/sf_randframe.c) */
static uint64_t rng_next(uint64_t *s) { return sf_rand_next(s); }
static uint32_t rng_upto(uint64_t *s, uint32_t n) { return (uint32_t)(rng_next(s) % ((uint64_t)n + 1)); }
static int chance(uint64_t *s, double p) { return p > 0 && (double)(rng_next(s) >> 11) * 0x1p-53 < p; }

/* Lane value in [0, lim] leaning on the ends. */
static uint32_t pick(uint64_t *s, uint32_t lim)
{
    switch (rng_next(s) % 10) {
    case 0: return 0;
    case 1: return lim;
    case 2: return lim ? lim - 1 : 0;
    case 3: return lim / 2;
    default: return rng_upto(s, lim);
    }
}

typedef enum { SEG_DIRECTED, SEG_TINY, SEG_VALID, SEG_ANY, SEG_FILES } seg_kind;

typedef struct segment {
    seg_kind kind;
    int frames;            /* frames in the segment */
    int fw, fh;            /* 0: random per frame */
    double gap_a, gap_b, bp;
    int reset_after;       /* reset once this many a-beats of the segment are offered (-1: no) */
    int sync_mismatch;     /* b's lines one pixel longer / shorter in alternate frames */
    int behind;            /* 1 + the input that starts one frame behind (an extra, older frame), 0 none */
    int no_sof;            /* 1 + the input whose first frame has no SOF, 0 none */
    int reset_before;      /* drain and reset before the segment (its flags rise inside it) */
} segment;

typedef struct source {
    uint64_t rng;
    int offering;
    sf_chip_beat cur;
    long frame;            /* frame number of the next beat (global): its tag mod 2^TAG_W */
    long no_sof_frame;     /* this frame is sent without SOF (-1: none) */
    int x, y, fw, fh, frames_left;
    long made;
} source;

typedef struct gen {
    chip_vec v;
    uint64_t rng;
    int w, tag_w;
    uint32_t max;
    long frame_base;       /* first global frame number of the segment */
    const sf_frame *fa, *fb;
    int b_front_files;
    long x_inject;         /* canary: the a-beat (counted over the run) sent with an x digit */
    long a_made_total;
    long x_beat_cur;       /* a's current beat is the x one */
    int reset_n;           /* --reset-cycles: every reset this many cycles (0: 3, 2 before a framing segment) */
} gen;

static void frame_cfg(const gen *g, const segment *sg, long f, int *z, int *bf)
{
    if (sg->kind == SEG_FILES) {
        *z = g->fa->mode == SF_MODE_Z;
        *bf = g->b_front_files;
    } else if (sg->kind == SEG_DIRECTED) {
        long k = f - g->frame_base;
        *z = (int)((k >> 1) & 1);
        *bf = (int)(k & 1);
    } else if (sg->kind == SEG_TINY) {
        /* configuration c(k) = (k + sum_{j<=k} j mod 3) mod 4: c(k) - c(k-1) = 1 + k mod 3
         * is 1, 2 or 3, so every frame's differs from the one before */
        long k = f - g->frame_base, r = k % 3;
        long c = (k + (k / 3) * 3 + (r == 1 ? 1 : r == 2 ? 3 : 0)) % 4;
        *z = (int)(c >> 1);
        *bf = (int)(c & 1);
    } else {
        uint64_t h = (uint64_t)f * 0x9e3779b97f4a7c15ull;
        h ^= h >> 29;
        *z = (int)(h & 1);
        *bf = (int)((h >> 7) & 1);
    }
}

static void frame_geom(const gen *g, const segment *sg, long f, int in, int *fw, int *fh)
{
    if (sg->kind == SEG_FILES) {
        *fw = g->fa->width;
        *fh = g->fa->height;
        return;
    }
    if (sg->fw) {
        *fw = sg->fw;
        *fh = sg->fh;
    } else if (sg->kind == SEG_TINY) {
        uint64_t h = (uint64_t)(f + 5) * 0xd1b54a32d192ed03ull;
        h ^= h >> 31;
        *fw = 1 + (int)(h % 4);
        *fh = 1 + (int)((h >> 8) % 2);
    } else {
        uint64_t h = (uint64_t)(f + 17) * 0xd1b54a32d192ed03ull;
        h ^= h >> 31;
        *fw = 1 + (int)(h % 24);
        *fh = 1 + (int)((h >> 8) % 4);
    }
    /* b's lines one pixel longer in odd frames and shorter in the even ones, but for
     * the first and the last: tlast disagrees, the longer frame's rest is dropped at
     * the next SOF, and the last frame leaves no beat waiting for a partner. */
    long k = f - g->frame_base;
    if (sg->sync_mismatch && in == 1 && k > 0 && k < sg->frames - 1)
        *fw += k % 2 ? 1 : -1;
}

/* The input that starts a frame behind: the segment's, but b when a's tag would count
 * as the newer (TAG_W = 1, where tags a frame apart split the range equally). */
static int behind_input(const gen *g, const segment *sg)
{
    if (sg->behind == 1 && sf_tag_newer(0, 1, g->tag_w))
        return 2;
    return sg->behind;
}

static void source_start(gen *g, const segment *sg, source *s, int in)
{
    int behind = behind_input(g, sg) == in + 1;
    s->frame = g->frame_base - behind;
    s->x = s->y = 0;
    s->frames_left = sg->frames + behind;
    s->no_sof_frame = sg->no_sof == in + 1 ? g->frame_base : -1;
    frame_geom(g, sg, s->frame, in, &s->fw, &s->fh);
}

/* Next beat of a source into s->cur; 0 when it may not (or has nothing left to) offer. */
static int source_make(gen *g, const segment *sg, source *s, int in)
{
    if (s->frames_left <= 0)
        return 0;
    int sof = s->x == 0 && s->y == 0;
    int z, bf;
    frame_cfg(g, sg, s->frame, &z, &bf);
    int front = (in == 1) == (bf != 0);
    uint32_t m = g->max, *px = s->cur.px;
    long k = (long)s->y * s->fw + s->x;
    switch (sg->kind) {
    case SEG_DIRECTED:
        sf_chip_directed_px(m, k, front, px);
        break;
    case SEG_TINY:
        sf_chip_directed_px(m, (long)rng_upto(&s->rng, 624), front, px);
        break;
    case SEG_VALID:
        px[3] = pick(&s->rng, m);
        for (int c = 0; c < 3; c++)
            px[c] = pick(&s->rng, m - px[3]);
        break;
    case SEG_ANY:
        for (int c = 0; c < 4; c++)
            px[c] = pick(&s->rng, m);
        break;
    case SEG_FILES: {
        const sf_frame *f = in ? g->fb : g->fa;
        memcpy(px, sf_frame_pixel(f, s->x, s->y), sizeof s->cur.px);
        break;
    }
    }
    uint64_t h = rng_next(&s->rng);
    if (sof && s->frame != s->no_sof_frame)
        s->cur.user = sf_tuser(1, z, bf, (unsigned)(s->frame & ((1L << g->tag_w) - 1)), g->tag_w, h >> 8);
    else
        s->cur.user = h & ~1ull; /* not read by the chip, passed on */
    s->cur.last = s->x == s->fw - 1;
    s->made++;
    if (in == 0)
        g->x_beat_cur = g->a_made_total++ == g->x_inject;
    if (++s->x == s->fw) {
        s->x = 0;
        if (++s->y == s->fh) {
            s->y = 0;
            s->frame++;
            s->frames_left--;
            frame_geom(g, sg, s->frame, in, &s->fw, &s->fh);
        }
    }
    return 1;
}

/* Run one cycle with these inputs, write it, return the outputs. */
static int step(gen *g, sf_chip_in *in, sf_chip_out *out, sf_err *err)
{
    return chip_vec_cycle(&g->v, in, in->a_valid && g->x_beat_cur, out, err);
}

static int run_segment(gen *g, const segment *sg, source *sa, source *sb, sf_err *err)
{
    source_start(g, sg, sa, 0);
    source_start(g, sg, sb, 1);
    int reset_left = 0, reset_done = sg->reset_after < 0;
    long made0 = sa->made;
    long idle = 0; /* cycles without a handshake on either input */
    for (;;) {
        sf_chip_in in;
        memset(&in, 0, sizeof in);
        if (!reset_done && sa->made - made0 >= sg->reset_after && reset_left == 0)
            reset_left = g->reset_n ? g->reset_n : 3;
        in.rst = reset_left > 0;
        source *ss[2] = {sa, sb};
        double gap[2] = {sg->gap_a, sg->gap_b};
        for (int i = 0; i < 2; i++)
            if (!ss[i]->offering && !chance(&g->rng, gap[i]))
                ss[i]->offering = source_make(g, sg, ss[i], i);
        in.a = sa->cur;
        in.b = sb->cur;
        in.a_valid = sa->offering;
        in.b_valid = sb->offering;
        in.m_ready = !chance(&g->rng, sg->bp);
        sf_chip_out out;
        if (step(g, &in, &out, err))
            return -1;
        idle++;
        if (in.a_valid && out.a_ready)
            sa->offering = 0, idle = 0;
        if (in.b_valid && out.b_ready)
            sb->offering = 0, idle = 0;
        if (reset_left > 0 && --reset_left == 0)
            reset_done = 1;
        if (sa->frames_left <= 0 && sb->frames_left <= 0 && !sa->offering && !sb->offering)
            break;
        if (idle > 10000)
            return sf_err_set(err,
                              "vecgen: segment %d did not finish (stuck source: a frame %ld left %d offering %d, "
                              "b frame %ld left %d offering %d)",
                              sg->kind, sa->frame, sa->frames_left, sa->offering, sb->frame, sb->frames_left,
                              sb->offering);
    }
    long last = sa->frame > sb->frame ? sa->frame : sb->frame;
    g->frame_base = last;
    return 0;
}

/* The scenario does what it says (read from the model's sticky flags): a segment
 * without a reset or broken framing drops nothing; a mid-frame reset drops the rest of
 * the frame; lines of unequal length and a tag skew are flagged and dropped; a frame
 * without SOF is dropped. */
static int check_segment(gen *g, const segment *sg, int i, sf_err *err)
{
    const sf_chip_cyc *c = &g->v.cm;
    int framing = sg->reset_after >= 0 || sg->sync_mismatch || sg->behind || sg->no_sof;
    int want_sync = sg->sync_mismatch || sg->behind || sg->no_sof;
    if (!framing && (c->dropped || c->sync_err))
        return sf_err_set(err, "vecgen: segment %d: stat_drop %d stat_sync_err %d on clean framing", i, c->dropped,
                          c->sync_err);
    if (framing && (!c->dropped || (want_sync && !c->sync_err)))
        return sf_err_set(err, "vecgen: segment %d: stat_drop %d stat_sync_err %d: the framing fault did not show", i,
                          c->dropped, c->sync_err);
    return 0;
}

/* Let the chip drain: sinks ready, sources idle, until nothing has come out for a while. */
static int drain(gen *g, int idle_cycles, sf_err *err)
{
    int idle = 0;
    while (idle < idle_cycles) {
        sf_chip_in in;
        memset(&in, 0, sizeof in);
        in.m_ready = 1;
        sf_chip_out out;
        if (step(g, &in, &out, err))
            return -1;
        idle = out.m_valid ? 0 : idle + 1;
    }
    return 0;
}

static int reset_cycles(gen *g, int n, sf_err *err)
{
    for (int i = 0; i < n; i++) {
        sf_chip_in in;
        memset(&in, 0, sizeof in);
        in.rst = 1;
        sf_chip_out out;
        if (step(g, &in, &out, err))
            return -1;
    }
    return 0;
}

static struct {
    long w, round, ml, od, seed, scale, flip, xinj, bfront, tag_w, pass_w, rstn;
    const char *out, *pa, *pb;
} o = {16, 1, 1, 0, 1, 1, -1, -1, 0, SF_TAG_W_DEFAULT, 0, 0, NULL, NULL, NULL};

static const sf_opt opts[] = {
    {"out", 'o', SF_OPT_STR, &o.out, "DIR", "where the set goes (required)", 0, 0, NULL},
    {"w", 0, SF_OPT_LONG, &o.w, "W", "lane width (16)", SF_W_MIN, SF_W_MAX, NULL},
    {"round", 0, SF_OPT_LONG, &o.round, "0|1", "the chip's ROUND (1)", 0, 1, NULL},
    {"mul-levels", 0, SF_OPT_LONG, &o.ml, "M", "the chip's MUL_LEVELS (1)", 1, 8, NULL},
    {"out-depth", 0, SF_OPT_LONG, &o.od, "D", "the chip's OUT_DEPTH (0: the minimum for full rate)", 0,
     SF_CHIP_CYC_MAX, NULL},
    {"tag-w", 0, SF_OPT_LONG, &o.tag_w, "T", "the chip's TAG_W, frame tag bits (4)", 1, 16, NULL},
    {"pass-w", 0, SF_OPT_LONG, &o.pass_w, "P", "the chip's PASS_W, tuser bits passed on (0)", 0, 44, NULL},
    {"seed", 0, SF_OPT_LONG, &o.seed, "N", "random seed (1)", 0, 0x7fffffff, NULL},
    {"scale", 0, SF_OPT_LONG, &o.scale, "K", "random segments K times longer (1: ~10^4 cycles)", 1, 1000, NULL},
    {"a", 0, SF_OPT_STR, &o.pa, "A.sfs", "input a's stream from a file (with --b) instead of the scenario", 0, 0,
     NULL},
    {"b", 0, SF_OPT_STR, &o.pb, "B.sfs", "input b's stream from a file (with --a)", 0, 0, NULL},
    {"b-front", 0, SF_OPT_LONG, &o.bfront, "0|1", "with --a/--b: the frame's front bit (0)", 0, 1, NULL},
    {"flip-beat", 0, SF_OPT_LONG, &o.flip, "N",
     "canary: flip bit 0 of the expected tdata of the N-th line expecting m_tvalid", 0, 1L << 30, NULL},
    {"inject-x", 0, SF_OPT_LONG, &o.xinj, "N", "canary: input a's beat N carries an x digit (its output must be X)",
     0, 1L << 30, NULL},
    {"reset-cycles", 0, SF_OPT_LONG, &o.rstn, "N",
     "every reset N cycles long (default: 3 at the start and mid-frame, 2 before a framing segment)", 1, 64, NULL},
    {0},
};

static const sf_cmd cmd = {"chip_vecgen", "--out DIR [options]",
                           "Writes DIR/in.hex, DIR/exp.hex, DIR/meta.txt: every input and expected output of one\n"
                           "chip, one cycle a line, from the cycle-accurate C model (docs/vectors.md).\n",
                           opts, 0, 0, NULL, "chip_vecgen"};

/* The two input streams from files (--a, --b): the same size, W and mode. */
static int read_inputs(sf_frame *fa, sf_frame *fb)
{
    sf_err err;
    if (sf_stream_read(o.pa, fa, &err) || sf_stream_read(o.pb, fb, &err))
        return sf_opt_fail(&cmd, &err);
    if (fa->width != fb->width || fa->height != fb->height || fa->w != fb->w || fa->mode != fb->mode) {
        fprintf(stderr, "chip_vecgen: %s: %dx%d W=%d mode %d does not match %s (%dx%d W=%d mode %d)\n", o.pb,
                fb->width, fb->height, fb->w, fb->mode, o.pa, fa->width, fa->height, fa->w, fa->mode);
        return SF_EXIT_FAIL;
    }
    o.w = fa->w;
    return 0;
}

/* The built-in scenario, segment after segment (docs/vectors.md, "Making vectors"). */
static int run_scenario(gen *g, source *sa, source *sb, sf_err *err)
{
    int k = (int)o.scale;
    /*  kind          frames  fw  fh  gap_a gap_b bp   reset sync behind no_sof reset_before */
    const segment scen[] = {
        {SEG_DIRECTED, 4, 25, 25, 0.0, 0.0, 0.0, -1, 0, 0, 0, 0},
        {SEG_TINY, 24, 0, 0, 0.0, 0.0, 0.0, -1, 0, 0, 0, 0},
        {SEG_VALID, 30 * k, 0, 0, 0.3, 0.2, 0.3, -1, 0, 0, 0, 0},
        {SEG_ANY, 30 * k, 0, 0, 0.5, 0.1, 0.5, -1, 0, 0, 0, 0},
        {SEG_VALID, 6, 13, 3, 0.2, 0.2, 0.2, 50, 0, 0, 0, 0},
        {SEG_ANY, 9, 7, 2, 0.2, 0.2, 0.2, -1, 1, 0, 0, 1},
        {SEG_VALID, 4, 5, 2, 0.2, 0.2, 0.2, -1, 0, 2, 0, 1},
        {SEG_VALID, 4, 5, 2, 0.2, 0.2, 0.2, -1, 0, 1, 0, 1},
        {SEG_VALID, 4, 6, 2, 0.2, 0.2, 0.2, -1, 0, 0, 1, 1},
    };
    int rc = 0;
    for (size_t i = 0; !rc && i < sizeof scen / sizeof scen[0]; i++) {
        /* The framing segments start from a reset, so that their stat_sync_err and
         * stat_drop rise inside them. */
        if (scen[i].reset_before)
            rc = drain(g, 8, err) || reset_cycles(g, g->reset_n ? g->reset_n : 2, err);
        rc = rc ? rc : run_segment(g, &scen[i], sa, sb, err);
        rc = rc ? rc : check_segment(g, &scen[i], (int)i, err);
    }
    return rc;
}

int main(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    if (!o.out)
        return sf_opt_usage_error(&cmd, "--out: required (--help)");
    if (!o.pa != !o.pb)
        return sf_opt_usage_error(&cmd, "--a and --b go together");
    static gen g;
    sf_frame fa, fb;
    sf_err err;
    memset(&fa, 0, sizeof fa);
    memset(&fb, 0, sizeof fb);
    if (o.pa && (rc = read_inputs(&fa, &fb)))
        return rc;
    if (chip_vec_open(&g.v, o.out, (int)o.w, (int)o.round, (int)o.ml, (int)o.od, (int)o.tag_w, (int)o.pass_w, &err))
        return sf_opt_fail(&cmd, &err);
    g.v.flip_beat = o.flip;
    g.x_inject = o.xinj;
    g.w = (int)o.w;
    g.tag_w = (int)o.tag_w;
    g.max = sf_max((int)o.w);
    g.rng = (uint64_t)o.seed * 0x2545f4914f6cdd1dull + 7;
    g.fa = &fa;
    g.fb = &fb;
    g.b_front_files = (int)o.bfront;
    g.reset_n = (int)o.rstn;

    source sa, sb;
    memset(&sa, 0, sizeof sa);
    memset(&sb, 0, sizeof sb);
    sa.rng = g.rng ^ 0xaaaa;
    sb.rng = g.rng ^ 0xbbbb;
    const segment files = {SEG_FILES, 1, 0, 0, 0.2, 0.2, 0.2, -1, 0, 0, 0, 0};
    rc = reset_cycles(&g, g.reset_n ? g.reset_n : 3, &err);
    rc = rc ? rc : o.pa ? run_segment(&g, &files, &sa, &sb, &err) : run_scenario(&g, &sa, &sb, &err);
    rc = rc ? rc : drain(&g, 16, &err);
    rc = rc ? rc : chip_vec_close(&g.v, &err);
    sf_frame_free(&fa);
    sf_frame_free(&fb);
    if (rc)
        return sf_opt_fail(&cmd, &err);
    printf("chip_vecgen: %s: W=%ld ROUND=%ld MUL_LEVELS=%ld OUT_DEPTH=%ld TAG_W=%ld PASS_W=%ld, %ld cycles, %ld "
           "output beats\n", o.out, o.w, o.round, o.ml, o.od, o.tag_w, o.pass_w, g.v.cycles, g.v.beats_out);
    return 0;
}
