/* chip_topup.c — top-up vectors for the stuck-at faults the production set leaves
 * undetected (docs/fault.md, "Top-up"): legal stimulus, expected outputs from the
 * cycle-accurate C model (tb/icarus/chip_vec.h), one vector set of segments, each after a
 * reset of its own.
 *
 *   chip_topup --out DIR --recipe FILE [--w W] [--round R] [--tag-w T]
 *
 * Each recipe line (after '#' comments) is one segment, KEY=VALUE words:
 *   beats=N        beats on each input (frames of FWxFH until N beats are sent)
 *   frame=WxH      frame size (default 8x4)
 *   mode=vol|z|mix volume mode, Z mode, or a random mode per frame (default mix)
 *   values=uniform|ends|valid|edge   lanes: uniform bits, leaning on 0 / max / max-1 /
 *                  max/2, valid semiframes (C <= 1 - T), or edge: in volume mode each of
 *                  the four products (K.C x F.T, F.T x K.T) lands within 2^s (s = 3..12) of
 *                  sf_mul's rounding boundary, so that a fault that moves a low product
 *                  bit moves the result; in Z mode the two Z share all but their s low
 *                  bits (the compare's low carries) (default uniform)
 *   gap=P bp=P     a source idles a cycle with probability P; the sink withdraws
 *                  m_axis_tready with probability P (defaults 0)
 *   stall=N        every 64 cycles the sink stalls N cycles in a row (fills the FIFO)
 *   skew=P         a frame of input b carries another tag (random distance) with
 *                  probability P: the chip resynchronises, dropping the older frame
 *   reset_at=N     a two-cycle reset N cycles into the traffic (beats in flight are lost,
 *                  the sources go on: the chip drops up to the next start of frame)
 *   seed=S         the segment's random seed
 * Sources obey AXI4-Stream (a beat offered stays until taken); a segment ends when both
 * sources are done and the chip has drained, or after a reset when a beat can no
 * longer be taken (the sources reset with the chip).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chip_vec.h"
#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_err.h"
#include "sf_randframe.h"

typedef struct seg {
    long beats;
    int fw, fh, mode, values;
    double gap, bp, skew;
    int stall;
    long reset_at;
    unsigned long seed;
} seg;

typedef struct src {
    uint64_t rng;
    long sent;   /* beats made */
    long frame;
    int x, y;
    int offering;
    int tag_off; /* this frame's tag offset (skew) */
    sf_chip_beat cur;
} src;

static uint64_t rnd(uint64_t *s) { return sf_rand_next(s); }
static double unit(uint64_t *s) { return (double)(rnd(s) >> 11) * 0x1p-53; }

static uint32_t lane(uint64_t *s, int values, uint32_t max)
{
    if (values == 1) {
        switch (rnd(s) % 6) {
        case 0: return 0;
        case 1: return max;
        case 2: return max - 1;
        case 3: return max / 2;
        default: return (uint32_t)(rnd(s) & max);
        }
    }
    return (uint32_t)(rnd(s) & max);
}

/* frame f's configuration: the same on both inputs (a hash of the frame and the seed) */
static void frame_cfg(const seg *sg, long f, int *z, int *bf)
{
    uint64_t h = ((uint64_t)f + 1) * 0x9e3779b97f4a7c15ull ^ sg->seed * 0xd1b54a32d192ed03ull;
    h ^= h >> 29;
    *z = sg->mode == 0 ? 0 : sg->mode == 1 ? 1 : (int)(h & 1);
    *bf = (int)(h >> 7 & 1);
}

/* sf_mul's rounding residue of x * y (ROUND = 1): how far the product is from moving
 * the rounded result, as the low W bits of t + (t >> W), t = x y + 2^(W-1). */
static uint32_t residue(uint32_t x, uint32_t y, int w)
{
    uint64_t t = (uint64_t)x * y + (1ull << (w - 1));
    return (uint32_t)((t + (t >> w)) & ((1ull << w) - 1));
}

/* A lane x whose product with y lies near the rounding boundary (values=edge). */
static uint32_t edge_lane(uint64_t *r, uint32_t y, int w, uint32_t max)
{
    int sh = 3 + (int)(rnd(r) % 10);
    uint32_t lim = 1u << sh, m = (uint32_t)((1ull << w) - 1), x = 0;
    for (int i = 0; i < 20000; i++) {
        x = (uint32_t)(rnd(r) & max);
        uint32_t u = residue(x, y, w);
        if (u < lim || u > m - lim)
            break;
    }
    return x;
}

/* values=edge: the pair (front F, back K) of frame f's beat k, the same on both inputs */
static void edge_pair(const seg *sg, long f, long k, int z, int w, uint32_t max, uint32_t F[4], uint32_t K[4])
{
    uint64_t r = ((uint64_t)f * 0x9e3779b97f4a7c15ull) ^ ((uint64_t)k * 0xd1b54a32d192ed03ull) ^ sg->seed * 0x2545f4914f6cdd1dull;
    rnd(&r);
    for (int c = 0; c < 4; c++) {
        F[c] = (uint32_t)(rnd(&r) & max);
        K[c] = (uint32_t)(rnd(&r) & max);
    }
    if (z) {
        int sh = (int)(rnd(&r) % (unsigned)(w + 1));
        K[3] = F[3] ^ (uint32_t)(rnd(&r) & ((1ull << sh) - 1));
        return;
    }
    uint32_t ft = F[3] ? F[3] : 1;
    F[3] = ft;
    for (int c = 0; c < 3; c++)
        K[c] = edge_lane(&r, ft, w, max);
    K[3] = edge_lane(&r, ft, w, max);
}

static void make(const seg *sg, src *s, int in, int tag_w, uint32_t max)
{
    int sof = s->x == 0 && s->y == 0;
    int z, bf;
    frame_cfg(sg, s->frame, &z, &bf);
    if (sof && in == 1)
        s->tag_off = sg->skew > 0 && unit(&s->rng) < sg->skew ? 1 + (int)(rnd(&s->rng) % ((1u << tag_w) - 1)) : 0;
    uint32_t *px = s->cur.px;
    if (sg->values == 3) {
        uint32_t F[4], K[4];
        int w = 0;
        while ((1u << w) - 1u < max)
            w++;
        edge_pair(sg, s->frame, (long)s->y * sg->fw + s->x, z, w, max, F, K);
        memcpy(px, ((in == 1) == (bf != 0)) ? F : K, sizeof F);
    } else if (sg->values == 2) {
        px[3] = lane(&s->rng, 1, max);
        for (int c = 0; c < 3; c++)
            px[c] = (uint32_t)(rnd(&s->rng) % ((uint64_t)(max - px[3]) + 1));
    } else {
        for (int c = 0; c < 4; c++)
            px[c] = lane(&s->rng, sg->values, max);
    }
    uint64_t h = rnd(&s->rng);
    unsigned tag = (unsigned)((s->frame + s->tag_off) & ((1L << tag_w) - 1));
    s->cur.user = sof ? sf_tuser(1, z, bf, tag, tag_w, h >> 8) : h & ~1ull;
    s->cur.last = s->x == sg->fw - 1;
    s->sent++;
    if (++s->x == sg->fw) {
        s->x = 0;
        if (++s->y == sg->fh) {
            s->y = 0;
            s->frame++;
        }
    }
}

static int cycle(chip_vec *v, sf_chip_in *in, sf_chip_out *out, sf_err *err)
{
    return chip_vec_cycle(v, in, 0, out, err);
}

static int run_seg(chip_vec *v, const seg *sg, int tag_w, uint32_t max, sf_err *err)
{
    sf_chip_in in;
    sf_chip_out out;
    for (int i = 0; i < 2; i++) {
        memset(&in, 0, sizeof in);
        in.rst = 1;
        if (cycle(v, &in, &out, err))
            return -1;
    }
    src s[2];
    memset(s, 0, sizeof s);
    uint64_t rng = sg->seed * 0x2545f4914f6cdd1dull + 11;
    s[0].rng = rng ^ 0xaaaa;
    s[1].rng = rng ^ 0xbbbb;
    long total = (sg->beats + sg->fw * sg->fh - 1) / (sg->fw * sg->fh) * sg->fw * sg->fh, idle = 0, t = 0;
    for (;; t++) {
        memset(&in, 0, sizeof in);
        for (int i = 0; i < 2; i++)
            if (!s[i].offering && s[i].sent < total && unit(&s[i].rng) >= sg->gap) {
                make(sg, &s[i], i, tag_w, max);
                s[i].offering = 1;
            }
        in.a = s[0].cur;
        in.b = s[1].cur;
        in.a_valid = s[0].offering;
        in.b_valid = s[1].offering;
        in.m_ready = !(sg->stall && t % 64 < sg->stall) && unit(&rng) >= sg->bp;
        in.rst = sg->reset_at > 0 && (t == sg->reset_at || t == sg->reset_at + 1);
        if (cycle(v, &in, &out, err))
            return -1;
        idle++;
        if (in.a_valid && out.a_ready)
            s[0].offering = 0, idle = 0;
        if (in.b_valid && out.b_ready)
            s[1].offering = 0, idle = 0;
        int done = s[0].sent >= total && s[1].sent >= total && !s[0].offering && !s[1].offering;
        if (done || idle > 200)
            break;
    }
    if (s[0].offering || s[1].offering) /* a beat that will not be taken: reset with the sources */
        for (int i = 0; i < 2; i++) {
            memset(&in, 0, sizeof in);
            in.rst = 1;
            if (cycle(v, &in, &out, err))
                return -1;
        }
    for (int idle_out = 0; idle_out < 16;) {
        memset(&in, 0, sizeof in);
        in.m_ready = 1;
        if (cycle(v, &in, &out, err))
            return -1;
        idle_out = out.m_valid ? 0 : idle_out + 1;
    }
    return 0;
}

static int parse_seg(const char *line, int ln, const char *path, seg *sg, sf_err *err)
{
    memset(sg, 0, sizeof *sg);
    sg->fw = 8, sg->fh = 4, sg->mode = 2, sg->beats = 256, sg->seed = (unsigned long)ln;
    char buf[512];
    snprintf(buf, sizeof buf, "%s", line);
    for (char *tok = strtok(buf, " \t\r\n"); tok; tok = strtok(NULL, " \t\r\n")) {
        char *eq = strchr(tok, '=');
        if (!eq)
            return sf_err_set(err, "%s:%d: '%s': expected KEY=VALUE", path, ln, tok);
        *eq = '\0';
        const char *k = tok, *v = eq + 1;
        char *e = NULL;
        if (!strcmp(k, "beats"))
            sg->beats = strtol(v, &e, 10);
        else if (!strcmp(k, "frame")) {
            if (sscanf(v, "%dx%d", &sg->fw, &sg->fh) != 2 || sg->fw < 1 || sg->fh < 1 || sg->fw > 4096 || sg->fh > 4096)
                return sf_err_set(err, "%s:%d: frame=%s: expected WxH", path, ln, v);
            continue;
        } else if (!strcmp(k, "mode")) {
            sg->mode = !strcmp(v, "vol") ? 0 : !strcmp(v, "z") ? 1 : !strcmp(v, "mix") ? 2 : -1;
            if (sg->mode < 0)
                return sf_err_set(err, "%s:%d: mode=%s: expected vol, z or mix", path, ln, v);
            continue;
        } else if (!strcmp(k, "values")) {
            sg->values = !strcmp(v, "uniform") ? 0 : !strcmp(v, "ends") ? 1 : !strcmp(v, "valid") ? 2
                         : !strcmp(v, "edge") ? 3 : -1;
            if (sg->values < 0)
                return sf_err_set(err, "%s:%d: values=%s: expected uniform, ends, valid or edge", path, ln, v);
            continue;
        } else if (!strcmp(k, "gap"))
            sg->gap = strtod(v, &e);
        else if (!strcmp(k, "bp"))
            sg->bp = strtod(v, &e);
        else if (!strcmp(k, "skew"))
            sg->skew = strtod(v, &e);
        else if (!strcmp(k, "stall"))
            sg->stall = (int)strtol(v, &e, 10);
        else if (!strcmp(k, "reset_at"))
            sg->reset_at = strtol(v, &e, 10);
        else if (!strcmp(k, "seed"))
            sg->seed = strtoul(v, &e, 10);
        else
            return sf_err_set(err, "%s:%d: unknown key '%s'", path, ln, k);
        if (!e || *e || e == v)
            return sf_err_set(err, "%s:%d: %s=%s: not a number", path, ln, k, v);
    }
    if (sg->beats < 1 || sg->beats > 10000000 || sg->gap < 0 || sg->gap > 0.95 || sg->bp < 0 || sg->bp > 0.95 ||
        sg->skew < 0 || sg->skew > 1 || sg->stall < 0 || sg->stall > 63)
        return sf_err_set(err, "%s:%d: a value out of range (beats 1..1e7, gap/bp 0..0.95, skew 0..1, stall 0..63)",
                          path, ln);
    return 0;
}

int main(int argc, char **argv)
{
    const char *out = NULL, *recipe = NULL;
    long w = 16, round = 1, tag_w = SF_TAG_W_DEFAULT;
    sf_err err;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int bad = 0;
        if (!strcmp(a, "--help")) {
            printf("usage: chip_topup --out DIR --recipe FILE [--w W] [--round R] [--tag-w T]\n"
                   "Top-up vectors of one chip from a recipe (one segment a line; tb/icarus/chip_topup.c).\n");
            return 0;
        }
        if (!v) {
            fprintf(stderr, "%s: unknown option or missing value (try --help)\n", a);
            return 2;
        }
        if (!strcmp(a, "--out"))
            out = v;
        else if (!strcmp(a, "--recipe"))
            recipe = v;
        else if (!strcmp(a, "--w"))
            bad = sf_parse_long(a, v, SF_W_MIN, SF_W_MAX, &w, &err);
        else if (!strcmp(a, "--round"))
            bad = sf_parse_long(a, v, 0, 1, &round, &err);
        else if (!strcmp(a, "--tag-w"))
            bad = sf_parse_long(a, v, 1, 16, &tag_w, &err);
        else {
            fprintf(stderr, "%s: unknown option (try --help)\n", a);
            return 2;
        }
        if (bad) {
            fprintf(stderr, "%s\n", err.msg);
            return 2;
        }
        i++;
    }
    if (!out || !recipe) {
        fprintf(stderr, "--out and --recipe: required (try --help)\n");
        return 2;
    }
    FILE *f = fopen(recipe, "r");
    if (!f) {
        fprintf(stderr, "%s: cannot open\n", recipe);
        return 1;
    }
    static chip_vec v;
    if (chip_vec_open(&v, out, (int)w, (int)round, 1, 0, (int)tag_w, 0, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        fclose(f);
        return 1;
    }
    char line[512];
    int ln = 0, nseg = 0, rc = 0;
    while (!rc && fgets(line, sizeof line, f)) {
        ln++;
        char *hash = strchr(line, '#');
        if (hash)
            *hash = '\0';
        if (strspn(line, " \t\r\n") == strlen(line))
            continue;
        seg sg;
        rc = parse_seg(line, ln, recipe, &sg, &err) || run_seg(&v, &sg, (int)tag_w, sf_max((int)w), &err);
        nseg++;
    }
    fclose(f);
    if (!rc && !nseg)
        rc = sf_err_set(&err, "%s: no segment", recipe);
    rc = rc ? rc : chip_vec_close(&v, &err);
    if (rc) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    printf("chip_topup: %s: %d segments, %ld cycles, %ld output beats\n", out, nseg, v.cycles, v.beats_out);
    return 0;
}
