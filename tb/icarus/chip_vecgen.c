/* chip_vecgen.c — make a cycle-by-cycle vector set for one chip from the C model
 * (docs/vectors.md); tb/icarus/chip_replay_tb.v replays it under Icarus.
 *
 * Default scenario, in this order, as one continuous run:
 *   reset; the 625 directed extreme pairs in each mode x front (no stalls: full rate);
 *   random valid semiframes with random gaps on both inputs and backpressure;
 *   arbitrary values (saturation fires) under heavier stalls;
 *   a reset in the middle of a frame, then more frames (the chip must drop the rest of
 *   the interrupted frame and resume at the next SOF);
 *   frames whose lines differ in length on the two inputs (stat_sync_err).
 * Configuration pins carry a frame's mode and front bit from its first SOF offer until
 * its output SOF beat, and random values at every other cycle, so the vectors also
 * test "captured with the start of frame". With --a/--b the two inputs are instead the
 * pixels of two stream files (e.g. rendered blocks), one frame, random stalls.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chip_vec.h"
#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_frame.h"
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

typedef enum { SEG_DIRECTED, SEG_VALID, SEG_ANY, SEG_FILES } seg_kind;

typedef struct segment {
    seg_kind kind;
    int frames;            /* frames in the segment */
    int fw, fh;            /* 0: random per frame */
    double gap_a, gap_b, bp;
    int reset_after;       /* reset once this many a-beats of the segment are offered (-1: no) */
    int sync_mismatch;     /* every other frame of b has longer lines */
} segment;

typedef struct source {
    uint64_t rng;
    int offering;
    sf_chip_beat cur;
    long frame;            /* frame number of the next beat (global) */
    int x, y, fw, fh, frames_left;
    long made;
} source;

typedef struct gen {
    chip_vec v;
    uint64_t rng;
    int w;
    uint32_t max;
    long window;           /* frame whose SOF configuration window is open, -1 none */
    long frame_base;       /* first global frame number of the segment */
    const sf_frame *fa, *fb;
    int b_front_files;
    long x_inject;         /* canary: the a-beat (counted over the run) sent with an x digit */
    long a_made_total;
    long x_beat_cur;       /* a's current beat is the x one */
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
    } else {
        uint64_t h = (uint64_t)(f + 17) * 0xd1b54a32d192ed03ull;
        h ^= h >> 31;
        *fw = 1 + (int)(h % 24);
        *fh = 1 + (int)((h >> 8) % 4);
    }
    /* b's lines one pixel longer in odd frames and shorter in the even ones after
     * the first: tlast and tuser disagree, yet with an odd frame count both inputs
     * carry the same number of beats, so the run ends with nothing left over. */
    long k = f - g->frame_base;
    if (sg->sync_mismatch && in == 1 && k > 0)
        *fw += k % 2 ? 1 : -1;
}

static void source_start(gen *g, const segment *sg, source *s, int in)
{
    s->frame = g->frame_base;
    s->x = s->y = 0;
    s->frames_left = sg->frames;
    frame_geom(g, sg, s->frame, in, &s->fw, &s->fh);
}

/* Next beat of a source into s->cur; 0 when it may not (or has nothing left to) offer. */
static int source_make(gen *g, const segment *sg, source *s, int in)
{
    if (s->frames_left <= 0)
        return 0;
    int sof = s->x == 0 && s->y == 0;
    if (sof && !sg->sync_mismatch) {
        if (g->window < 0)
            g->window = s->frame;
        else if (g->window != s->frame)
            return 0;
    }
    int z, bf;
    frame_cfg(g, sg, s->frame, &z, &bf);
    int front = (in == 1) == (bf != 0);
    uint32_t m = g->max, *px = s->cur.px;
    long k = (long)s->y * s->fw + s->x;
    switch (sg->kind) {
    case SEG_DIRECTED:
        sf_chip_directed_px(m, k, front, px);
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
    s->cur.user = sof;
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

/* The source has offered (made) frame f's first beat. */
static int past_sof(const source *s, long f) { return s->frame > f || (s->frame == f && (s->x || s->y)); }

/* Run one cycle with these inputs, write it, return the outputs. */
static int step(gen *g, sf_chip_in *in, sf_chip_out *out, sf_err *err)
{
    return chip_vec_cycle(&g->v, in, in->a_valid && g->x_beat_cur, out, err);
}

static int run_segment(gen *g, const segment *sg, source *sa, source *sb, sf_err *err)
{
    source_start(g, sg, sa, 0);
    source_start(g, sg, sb, 1);
    g->window = -1;
    int reset_left = 0, reset_done = sg->reset_after < 0;
    long made0 = sa->made;
    long guard = 0;
    for (;;) {
        sf_chip_in in;
        memset(&in, 0, sizeof in);
        if (!reset_done && sa->made - made0 >= sg->reset_after && reset_left == 0)
            reset_left = 3;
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
        if (sg->sync_mismatch) {
            /* Constant: with unequal frames the windows would wait on each other. */
            frame_cfg(g, sg, g->frame_base, &in.cfg_zmode, &in.cfg_b_front);
        } else if (g->window >= 0) {
            frame_cfg(g, sg, g->window, &in.cfg_zmode, &in.cfg_b_front);
        } else {
            uint64_t r = rng_next(&g->rng);
            in.cfg_zmode = (int)(r & 1);
            in.cfg_b_front = (int)((r >> 1) & 1);
        }
        sf_chip_out out;
        if (step(g, &in, &out, err))
            return -1;
        if (in.a_valid && out.a_ready)
            sa->offering = 0;
        if (in.b_valid && out.b_ready)
            sb->offering = 0;
        /* An output SOF ends the window, but only once both inputs have offered the
         * window frame's SOF: the SOF of the previous segment's last frame may come
         * out late, and must not let one source open the next window early. */
        if (out.m_valid && in.m_ready && out.m.user && g->window >= 0 && past_sof(sa, g->window) &&
            past_sof(sb, g->window))
            g->window = -1;
        if (reset_left > 0 && --reset_left == 0) {
            reset_done = 1;
            g->window = -1;
        }
        if (sa->frames_left <= 0 && sb->frames_left <= 0 && !sa->offering && !sb->offering)
            break;
        if (++guard > 10000000)
            return sf_err_set(err, "vecgen: segment %d did not finish (stuck source: a frame %ld left %d offering %d, b frame %ld left %d offering %d, window %ld)", sg->kind, sa->frame, sa->frames_left, sa->offering, sb->frame, sb->frames_left, sb->offering, g->window);
    }
    long last = sa->frame > sb->frame ? sa->frame : sb->frame;
    g->frame_base = last;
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

static void usage(FILE *f)
{
    fprintf(f,
            "usage: chip_vecgen --out DIR [--w W] [--round R] [--mul-levels M] [--out-depth D]\n"
            "                   [--seed N] [--scale K] [--a A.sfs --b B.sfs [--b-front 0|1]]\n"
            "                   [--flip-beat N] [--inject-x N]\n"
            "Writes DIR/in.hex, DIR/exp.hex, DIR/meta.txt: every input and expected output of one\n"
            "chip, one cycle a line, from the cycle-accurate C model (docs/vectors.md).\n"
            "  --scale K      random segments K times longer (default 1: ~10^4 cycles)\n"
            "  --a/--b        the two input streams from stream files instead of the built-in scenario\n"
            "  --flip-beat N  canary: flip bit 0 of the expected tdata of the N-th line expecting m_tvalid\n"
            "  --inject-x N   canary: input a's beat N carries an x digit (its output must be X)\n");
}

int main(int argc, char **argv)
{
    long w = 16, round = 1, ml = 1, od = 0, seed = 1, scale = 1, flip = -1, xinj = -1, bfront = 0;
    const char *out = NULL, *pa = NULL, *pb = NULL;
    sf_err err;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (!strcmp(a, "--help")) {
            usage(stdout);
            return 0;
        } else if (!v) {
            fprintf(stderr, "%s: unknown option or missing value (try --help)\n", a);
            return 2;
        } else if (!strcmp(a, "--out")) {
            out = v;
        } else if (!strcmp(a, "--a")) {
            pa = v;
        } else if (!strcmp(a, "--b")) {
            pb = v;
        } else if (!strcmp(a, "--w")) {
            bad = sf_parse_long(a, v, SF_W_MIN, SF_W_MAX, &w, &err);
        } else if (!strcmp(a, "--round")) {
            bad = sf_parse_long(a, v, 0, 1, &round, &err);
        } else if (!strcmp(a, "--mul-levels")) {
            bad = sf_parse_long(a, v, 1, 8, &ml, &err);
        } else if (!strcmp(a, "--out-depth")) {
            bad = sf_parse_long(a, v, 0, SF_CHIP_CYC_MAX, &od, &err);
        } else if (!strcmp(a, "--seed")) {
            bad = sf_parse_long(a, v, 0, 0x7fffffff, &seed, &err);
        } else if (!strcmp(a, "--scale")) {
            bad = sf_parse_long(a, v, 1, 1000, &scale, &err);
        } else if (!strcmp(a, "--flip-beat")) {
            bad = sf_parse_long(a, v, 0, 1L << 30, &flip, &err);
        } else if (!strcmp(a, "--inject-x")) {
            bad = sf_parse_long(a, v, 0, 1L << 30, &xinj, &err);
        } else if (!strcmp(a, "--b-front")) {
            bad = sf_parse_long(a, v, 0, 1, &bfront, &err);
        } else {
            fprintf(stderr, "%s: unknown option (try --help)\n", a);
            return 2;
        }
        if (bad) {
            fprintf(stderr, "%s\n", err.msg);
            return 2;
        }
        i++;
    }
    if (!out) {
        fprintf(stderr, "--out: required (try --help)\n");
        return 2;
    }
    if (!pa != !pb) {
        fprintf(stderr, "%s: --a and --b go together\n", pa ? "--b" : "--a");
        return 2;
    }

    static gen g;
    sf_frame fa, fb;
    memset(&fa, 0, sizeof fa);
    memset(&fb, 0, sizeof fb);
    if (pa) {
        if (sf_stream_read(pa, &fa, &err) || sf_stream_read(pb, &fb, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
        if (fa.width != fb.width || fa.height != fb.height || fa.w != fb.w || fa.mode != fb.mode) {
            fprintf(stderr, "%s: %dx%d W=%d mode %d does not match %s (%dx%d W=%d mode %d)\n", pb, fb.width,
                    fb.height, fb.w, fb.mode, pa, fa.width, fa.height, fa.w, fa.mode);
            return 1;
        }
        w = fa.w;
    }
    if (chip_vec_open(&g.v, out, (int)w, (int)round, (int)ml, (int)od, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    g.v.flip_beat = flip;
    g.x_inject = xinj;
    g.w = (int)w;
    g.max = sf_max((int)w);
    g.rng = (uint64_t)seed * 0x2545f4914f6cdd1dull + 7;
    g.fa = &fa;
    g.fb = &fb;
    g.b_front_files = (int)bfront;

    source sa, sb;
    memset(&sa, 0, sizeof sa);
    memset(&sb, 0, sizeof sb);
    sa.rng = g.rng ^ 0xaaaa;
    sb.rng = g.rng ^ 0xbbbb;
    int k = (int)scale;
    /*  kind          frames  fw  fh  gap_a gap_b bp    reset  sync */
    const segment scen[] = {
        {SEG_DIRECTED, 4, 25, 25, 0.0, 0.0, 0.0, -1, 0},
        {SEG_VALID, 30 * k, 0, 0, 0.3, 0.2, 0.3, -1, 0},
        {SEG_ANY, 30 * k, 0, 0, 0.5, 0.1, 0.5, -1, 0},
        {SEG_VALID, 6, 13, 3, 0.2, 0.2, 0.2, 50, 0},
        {SEG_ANY, 9, 7, 2, 0.2, 0.2, 0.2, -1, 1},
    };
    const segment files = {SEG_FILES, 1, 0, 0, 0.2, 0.2, 0.2, -1, 0};
    int rc = reset_cycles(&g, 3, &err);
    if (pa) {
        rc = rc ? rc : run_segment(&g, &files, &sa, &sb, &err);
    } else {
        for (size_t i = 0; !rc && i < sizeof scen / sizeof scen[0]; i++) {
            /* The sync-mismatch segment starts from a reset, so that its stat_sync_err
             * rises inside it, and so do the framing of both inputs. */
            if (scen[i].sync_mismatch)
                rc = drain(&g, 8, &err) || reset_cycles(&g, 2, &err);
            rc = rc ? rc : run_segment(&g, &scen[i], &sa, &sb, &err);
        }
    }
    rc = rc ? rc : drain(&g, 16, &err);
    rc = rc ? rc : chip_vec_close(&g.v, &err);
    sf_frame_free(&fa);
    sf_frame_free(&fb);
    if (rc) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    printf("chip_vecgen: %s: W=%ld ROUND=%ld MUL_LEVELS=%ld OUT_DEPTH=%ld, %ld cycles, %ld output beats\n", out,
           w, round, ml, od, g.v.cycles, g.v.beats_out);
    return 0;
}
