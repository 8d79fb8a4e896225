/* chip_tb.c — the chip bench: every output beat of rtl/sf_comp.v against the C model
 * (docs/chip.md, "Verification").
 *
 * All instances of tb/chip_top.v (every W x ROUND, plus pipeline variants) run side by
 * side, each with its own sources and sink. A phase is one scenario — random valid
 * semiframes, arbitrary values, directed extremes, exhaustive W=8 pairs, full rate,
 * mid-frame resets, framing mismatches — run on every instance at once. Each source
 * offers beats with random gaps (and never withdraws one); each sink applies random
 * backpressure. Every handshaked input beat goes into the stream-level C model
 * (cmodel/sf_chip.h, which calls sf_chip_pixel of sf_arith.h), and every output
 * handshake is compared with the model's next expected beat: lanes, tuser, tlast, in
 * order, none missing, none extra. The model joins as soon as it has both beats, so it
 * runs ahead of the RTL; the RTL's sticky flags may therefore lag the model's but
 * never lead them, and must equal them once the phase has drained.
 *
 * Configuration travels with the frame: every SOF beat carries its frame's mode, front
 * bit and tag (and, on the instances with PASS_W > 0, header bits to pass on) in tuser;
 * the other beats carry random bits there, so any sampling other than "from a's SOF
 * beat" is caught. Framing phases break the pairing on purpose (tags a frame apart,
 * mid-frame resets while the sources go on, a source that never sets tuser, frames of
 * different lengths): the chip must drop exactly the beats the model drops and flag it.
 *
 * Checks that could pass vacuously are shown to fail: the same comparison is run
 * against deliberately wrong models (truncating vs rounding, the configuration read from
 * every beat instead of the SOF, no tag compare, one expected beat skipped) and must
 * report mismatches; the identity
 * property must fail on the truncating instances; the full-rate check must fail on
 * the instance whose output FIFO is below full-rate depth.
 *
 * Protocol monitors: every instance is sf_comp_checked (tb/chip_top.v), its monitors
 * non-fatal. The bench watches their sticky err outputs every cycle: a monitor that
 * fires on the correct traffic of a phase stops that phase and gives a FAIL line
 * naming the instance, the monitor and the cycle (the monitor's own line above it
 * names the signal). The last phase, "monitors", shows they can fire: each instance's
 * sources break the protocol once (tvalid dropped or tdata changed while stalled, a
 * frame with one line too many on b) and exactly the expected monitor must report it,
 * while the models still agree with the chip.
 */
#include "chip_tb.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "sf_check.h"
#include "sf_opt.h"
#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_randframe.h"

/* ------------------------------------------------------------------ random */

/* the project's generator (splitmix64, cmodel/sf_randframe.c): one output for state x */
static uint64_t mix64(uint64_t x) { return sf_rand_next(&x); }

typedef struct rng {
    uint64_t s;
} rng;

static uint64_t rng_next(rng *r) { return sf_rand_next(&r->s); }

/* Uniform in [0, n], n < 2^32. */
static uint32_t rng_upto(rng *r, uint32_t n) { return (uint32_t)(rng_next(r) % ((uint64_t)n + 1)); }

static int rng_chance(rng *r, double p) { return p > 0 && (double)(rng_next(r) >> 11) * 0x1p-53 < p; }

/* A lane value in [0, lim], biased towards the ends where arithmetic breaks. */
static uint32_t pick(rng *r, uint32_t lim)
{
    uint32_t k = (uint32_t)(rng_next(r) % 20);
    switch (k) {
    case 0: case 1: return 0;
    case 2: case 3: return lim;
    case 4: return lim ? 1 : 0;
    case 5: return lim ? lim - 1 : 0;
    case 6: return lim / 2;
    case 7: return lim / 2 + (lim > 0);
    default: return rng_upto(r, lim);
    }
}

/* ------------------------------------------------------------------ bus packing */

static int bit_of(uint32_t m, int i) { return (int)((m >> i) & 1u); }
static void set_bit(uint32_t *m, int i, int v) { *m = (*m & ~(1u << i)) | ((uint32_t)(v != 0) << i); }

/* n <= 24 bits at bit position pos of a word array; a field may straddle two words. */
static void put_bits(uint32_t *words, int pos, int n, uint32_t v)
{
    int i = pos / 32, sh = pos % 32;
    uint64_t mask = (((uint64_t)1 << n) - 1) << sh, val = ((uint64_t)v << sh) & mask;
    words[i] = (uint32_t)((words[i] & ~(uint32_t)mask) | (uint32_t)val);
    if (sh + n > 32)
        words[i + 1] = (uint32_t)((words[i + 1] & ~(uint32_t)(mask >> 32)) | (uint32_t)(val >> 32));
}

static uint32_t get_bits(const uint32_t *words, int pos, int n)
{
    int i = pos / 32, sh = pos % 32;
    uint64_t v = words[i];
    if (sh + n > 32)
        v |= (uint64_t)words[i + 1] << 32;
    return (uint32_t)((v >> sh) & (((uint64_t)1 << n) - 1));
}

static void put_user(uint32_t *words, int inst, uint64_t u)
{
    put_bits(words, inst * CHIP_TB_USLOT, CHIP_TB_USLOT, (uint32_t)u);
}

static uint64_t get_user(const uint32_t *words, int inst)
{
    return get_bits(words, inst * CHIP_TB_USLOT, CHIP_TB_USLOT);
}

static void put_px(uint32_t *words, int inst, int w, const uint32_t px[SF_LANES])
{
    for (int l = 0; l < SF_LANES; l++)
        put_bits(words, inst * CHIP_TB_SLOT + l * w, w, px[l]);
}

static void get_px(const uint32_t *words, int inst, int w, uint32_t px[SF_LANES])
{
    for (int l = 0; l < SF_LANES; l++)
        px[l] = get_bits(words, inst * CHIP_TB_SLOT + l * w, w);
}

/* ------------------------------------------------------------------ phases */

typedef enum { GEN_VALID, GEN_ANY, GEN_DIRECTED, GEN_EXH8 } gen_kind;
typedef enum { CFG_CONST, CFG_FRAME } cfg_kind;
typedef enum { WRONG_NONE, WRONG_ROUND, WRONG_LIVE_CFG, WRONG_NO_TAG, WRONG_SKIP } wrong_kind;
/* Framing broken on purpose: b's tags one frame ahead of a's; a reset while a has just
 * started its third frame and b is one beat short of finishing its second (the sources
 * go on); a source b that never sets tuser. */
typedef enum { FRAMING_OK, FRAMING_TAG_SKEW, FRAMING_RESET_SKEW, FRAMING_NO_SOF } framing_kind;

typedef struct phase {
    const char *name;
    gen_kind gen;
    cfg_kind cfg;
    long beats;          /* per input per instance */
    double gap_a, gap_b; /* probability a source idles a cycle */
    double bp;           /* probability the sink drops tready a cycle */
    int fw, fh;          /* frame size; 0 = random per frame */
    int sync_mismatch;   /* b's frames differ from a's every third frame */
    int resets;          /* reset each instance a few times mid-frame */
    int w8_only;         /* only the W=8 instances take part */
    wrong_kind wrong;    /* the model is deliberately wrong: expect mismatches */
    int rate;            /* measure latency and bubbles (needs no gaps, no bp) */
    int props;           /* check identity / absorption / Z-min on the outputs */
    int faults;          /* each source breaks the protocol once: its monitor must fire */
    framing_kind framing;
} phase;

/* ------------------------------------------------------------------ protocol monitors */

/* The monitors of each sf_comp_checked instance, in the order of the mon_err_* buses. */
enum { MON_A, MON_B, MON_M, MON_AB, NMON };
static const char *const mon_name[NMON] = {"chk_a", "chk_b", "chk_m", "g_pair.chk_ab"};

static uint32_t mon_mask(const chip_tb_bus *bus, int k)
{
    return k == MON_A ? bus->mon_err_a : k == MON_B ? bus->mon_err_b : k == MON_M ? bus->mon_err_m : bus->mon_err_ab;
}

/* The faults of the "monitors" phase: instance i breaks the protocol in way i % NFAULT,
 * once, and exactly the monitor fault_mon[] must fire. */
enum { FAULT_A_DROP_VALID, FAULT_B_DROP_VALID, FAULT_A_DATA, FAULT_B_DATA, FAULT_B_EXTRA_LINE, NFAULT };
static const char *const fault_what[NFAULT] = {
    "source a drops tvalid while stalled", "source b drops tvalid while stalled",
    "source a changes tdata while stalled", "source b changes tdata while stalled",
    "source b sends frame 1 with one line more than a"};
static const int fault_mon[NFAULT] = {MON_A, MON_B, MON_A, MON_B, MON_AB};
static const int fault_input[NFAULT] = {0, 1, 0, 1, 1};

/* ------------------------------------------------------------------ per instance */

typedef struct rec {
    sf_chip_beat beat;
    long frame;
} rec;

typedef struct exp_rec {
    sf_chip_beat out, f, k; /* expected output; the front and back inputs */
    int mode;
} exp_rec;

#define QN 256 /* far above what can be in flight (skids + pipeline + FIFO) */

typedef struct recq {
    rec r[QN];
    int head, n;
} recq;

typedef struct expq {
    exp_rec r[QN];
    int head, n;
} expq;

typedef struct src {
    rng r;
    long made;       /* beats generated so far */
    int offering;    /* tvalid is up with cur */
    rec cur;
    long frame;      /* position of the next beat to make */
    int x, y, fw, fh;
} src;

typedef struct inst {
    int id, w, round, ml, od, dsp, tag_w, pass_w;
    uint32_t max;
    int active;
    long beats; /* per input this phase: a throttled instance (small OUT_DEPTH) takes fewer */
    src sa, sb;
    recq qa, qb;
    expq qe;
    sf_chip_state st;
    rng r;
    uint64_t seed;
    int cz, cbf; /* constant configuration of CFG_CONST phases */
    /* counters */
    long in_a, in_b, out, joined, mism, extra, overflow, flag_early;
    long prop_checked, prop_viol, lost_exp, lost_in, out_after_reset, dropped;
    int skipped;
    long first_in, last_in, first_out, last_out, in_both;
    long reset_at[3];
    int reset_len[3], reset_left, resets_done;
    int skew_reset;    /* FRAMING_RESET_SKEW: 0 before, 1 in, 2 after the reset */
    long first_tag;    /* tag of the first SOF out (after the reset under FRAMING_RESET_SKEW), -1 none */
    int extra_frame;   /* FRAMING_TAG_SKEW: the input (0 a, 1 b) that makes one frame more, -1 none */
    long last_take;    /* cycle of the last input handshake */
    char first_err[320];
    int done_at_cycle;
    sf_chip_cyc cm;  /* cycle-accurate model, compared on every port every cycle */
    long cyc_cmp, cyc_diff;
    char cyc_err[200];
    int fault;         /* faults phases: this instance's FAULT_* */
    long fault_cycle;  /* bench cycle it was injected, -1 not yet */
} inst;

typedef struct bench {
    chip_tb_bus *bus;
    const chip_tb_model *model;
    int ninst;
    inst in[CHIP_TB_NINST];
    long cycle;   /* cycles since the start of the phase */
    long total_cycles;
    uint64_t seed;
    int verbose;
    /* Monitors: the mon_err_* masks when the phase began (sticky from time 0), and the
     * bench cycle each instance's monitor first fired in this phase (-1 silent). */
    uint32_t mon_before[NMON];
    long mon_cycle[CHIP_TB_NINST][NMON];
    int mon_fired;      /* some monitor fired in this phase */
    int mon_ignore[NMON]; /* monitors this phase may set: a broken input framing gives a
                           * truncated output frame, which chk_m rightly reports */
} bench;

static void q_push(recq *q, const rec *r, long *overflow)
{
    if (q->n == QN) {
        (*overflow)++;
        return;
    }
    q->r[(q->head + q->n) % QN] = *r;
    q->n++;
}

static void q_pop(recq *q)
{
    q->head = (q->head + 1) % QN;
    q->n--;
}

static void e_push(expq *q, const exp_rec *r, long *overflow)
{
    if (q->n == QN) {
        (*overflow)++;
        return;
    }
    q->r[(q->head + q->n) % QN] = *r;
    q->n++;
}

static exp_rec e_pop(expq *q)
{
    exp_rec r = q->r[q->head];
    q->head = (q->head + 1) % QN;
    q->n--;
    return r;
}

/* The phase's frame size, or a random one (the same on both inputs). */
static void frame_size(const phase *ph, const inst *it, long f, int *fw, int *fh)
{
    if (ph->fw < 0) {
        *fw = *fh = 1 + (int)(f & 1);
    } else if (ph->fw) {
        *fw = ph->fw;
        *fh = ph->fh;
    } else {
        uint64_t h = mix64(it->seed ^ ((uint64_t)f * 0x51ed27ull));
        *fw = 1 + (int)(h % 40);
        *fh = 1 + (int)((h >> 16) % 5);
    }
}

/* Frame geometry of frame `f` on input `in` (a=0, b=1). */
static void frame_geom(const phase *ph, const inst *it, long f, int in, int *fw, int *fh)
{
    frame_size(ph, it, f, fw, fh);
    if (ph->sync_mismatch && in == 1 && f % 3 == 2)
        *fw += 1; /* b's lines one pixel longer: tlast and then tuser disagree */
    if (ph->sync_mismatch && f % 3 == 0 && f > 0) {
        /* The next frame has as many lines, and b's are one pixel shorter: b gives
         * back the beats it took, and the inputs realign at the frame after. (Left
         * to drift, b would fall whole frames behind a, which the pair check of
         * sf_comp_checked rightly reports.) */
        int pw;
        frame_size(ph, it, f - 1, &pw, fh);
        if (*fw < 2)
            *fw = 2;
        *fw -= in;
    }
    if (ph->faults && it->fault == FAULT_B_EXTRA_LINE && in == 1 && f == 1)
        *fh += 1; /* b's frame 1 one line longer: the pair check must see it */
}

/* The configuration of frame f. */
static void frame_cfg(const phase *ph, const inst *it, long f, int *zmode, int *bf)
{
    if (ph->gen == GEN_DIRECTED || ph->gen == GEN_EXH8) {
        *zmode = (int)((f >> 1) & 1);
        *bf = (int)(f & 1);
    } else if (ph->cfg == CFG_CONST) {
        *zmode = it->cz;
        *bf = it->cbf;
    } else {
        uint64_t h = mix64(it->seed ^ 0xc0f1ull ^ ((uint64_t)f << 20));
        *zmode = (int)(h & 1);
        *bf = (int)((h >> 1) & 1);
    }
}

/* Lanes of beat k for a source; `front` says whether this input is F this frame. */
static void gen_px(const phase *ph, inst *it, src *s, long k, int front, uint32_t px[SF_LANES])
{
    uint32_t m = it->max;
    switch (ph->gen) {
    case GEN_VALID: /* a valid semiframe pixel: C <= 1 - T per channel */
        px[SF_LANE_T] = pick(&s->r, m);
        for (int c = 0; c < 3; c++)
            px[c] = pick(&s->r, m - px[SF_LANE_T]);
        break;
    case GEN_ANY:
        for (int c = 0; c < SF_LANES; c++)
            px[c] = pick(&s->r, m);
        break;
    case GEN_DIRECTED: /* 5^4 combinations of the extremes (sf_chip.h) */
        sf_chip_directed_px(m, k, front, px);
        break;
    case GEN_EXH8: {
        /* Pair k: lane 0 is sf_mul(K.C = j, F.T = i) alone (F.C = 0), lane 3 is
         * sf_mul(F.T = i, K.T = j): every (C, T) pair at W=8 once a frame. */
        uint32_t i = (uint32_t)(k & 255), j = (uint32_t)((k >> 8) & 255);
        if (front) {
            px[0] = 0; px[1] = m - i; px[2] = pick(&s->r, m); px[3] = i;
        } else {
            px[0] = j; px[1] = j; px[2] = pick(&s->r, m); px[3] = j;
        }
        break;
    }
    }
}

/* Beats a source may make in this phase: FRAMING_RESET_SKEW holds each source at its
 * point of the reset (a: one beat into its third frame; b: one beat short of the end
 * of its second) until the reset has been applied. */
static long src_limit(const phase *ph, const inst *it, int in)
{
    long p = (long)ph->fw * ph->fh;
    if (ph->framing == FRAMING_TAG_SKEW && in == it->extra_frame)
        return it->beats + p;
    if (ph->framing != FRAMING_RESET_SKEW || it->skew_reset == 2)
        return it->beats;
    return in ? 2 * p - 1 : 2 * p + 1;
}

/* Make the next beat of a source, if it may: returns 0 to idle this cycle. Its SOF
 * beats carry their frame's configuration, its tag (the frame number, one ahead on b
 * under FRAMING_TAG_SKEW) and random header bits; its other beats random bits above
 * tuser[0]. Under FRAMING_NO_SOF, source b never sets tuser[0]. */
static int src_make(const phase *ph, inst *it, src *s, int in)
{
    if (s->made >= src_limit(ph, it, in))
        return 0;
    int sof = s->x == 0 && s->y == 0;
    rec *r = &s->cur;
    memset(r, 0, sizeof *r);
    r->frame = s->frame;
    int zmode, bf;
    frame_cfg(ph, it, s->frame, &zmode, &bf);
    int front = (in == 1) == (bf != 0);
    gen_px(ph, it, s, s->made, front, r->beat.px);
    uint64_t tumask = (1ull << (3 + it->tag_w + it->pass_w)) - 1, h = rng_next(&s->r);
    long tag = s->frame + (ph->framing == FRAMING_TAG_SKEW && in == 1);
    if (sof && !(ph->framing == FRAMING_NO_SOF && in == 1))
        r->beat.user = sf_tuser(1, zmode, bf, (unsigned)tag, it->tag_w, h >> 8) & tumask;
    else
        r->beat.user = h & tumask & ~1ull;
    r->beat.last = s->x == s->fw - 1;
    s->made++;
    if (++s->x == s->fw) {
        s->x = 0;
        if (++s->y == s->fh) {
            s->y = 0;
            s->frame++;
            frame_geom(ph, it, s->frame, in, &s->fw, &s->fh);
        }
    }
    return 1;
}

static void inst_start(bench *b, inst *it, const phase *ph, int pidx)
{
    int id = it->id, w = it->w, round = it->round, ml = it->ml, od = it->od, dsp = it->dsp, tag_w = it->tag_w,
        pass_w = it->pass_w;
    memset(it, 0, sizeof *it);
    it->id = id; it->w = w; it->round = round; it->ml = ml; it->od = od; it->dsp = dsp;
    it->tag_w = tag_w; it->pass_w = pass_w;
    it->max = sf_max(w);
    it->active = !(ph->w8_only && w != 8);
    /* An instance whose FIFO is below full-rate depth runs at a fraction of a pixel per
     * clock; a quarter of the beats keeps it from setting the length of every phase. */
    it->beats = ph->beats;
    it->extra_frame = -1;
    if (ph->framing == FRAMING_TAG_SKEW) /* the input whose first frame is dropped makes one frame more */
        it->extra_frame = sf_tag_newer(0, 1, tag_w) ? 1 : 0;
    if (od > 0 && od < sf_chip_out_depth_min(w, ml) && ph->beats >= 4000)
        it->beats = ph->beats / 4;
    it->seed = mix64(b->seed ^ ((uint64_t)pidx << 40) ^ ((uint64_t)id << 32));
    it->r.s = it->seed ^ 0x1111;
    it->sa.r.s = it->seed ^ 0x2222;
    it->sb.r.s = it->seed ^ 0x3333;
    it->cz = (int)(mix64(it->seed) & 1);
    it->cbf = (int)((mix64(it->seed) >> 1) & 1);
    it->fault = id % NFAULT;
    it->first_tag = -1;
    it->fault_cycle = -1;
    frame_geom(ph, it, 0, 0, &it->sa.fw, &it->sa.fh);
    frame_geom(ph, it, 0, 1, &it->sb.fw, &it->sb.fh);
    sf_chip_cfg cfg = {w, round};
    if (ph->wrong == WRONG_ROUND)
        cfg.round = !round;
    sf_chip_reset(&it->st, cfg, ph->wrong == WRONG_NO_TAG ? 0 : tag_w); /* tag_w 0: no tag compare */
    it->first_in = it->first_out = -1;
    if (ph->resets) {
        /* Mid-frame (frames are 37 wide, odd offsets), lengths 1..3 cycles. */
        it->reset_at[0] = 1500 + 97 * id;
        it->reset_at[1] = 4100 + 31 * id;
        it->reset_at[2] = 7000 + 13 * id;
        it->reset_len[0] = 1; it->reset_len[1] = 3; it->reset_len[2] = 2;
    }
    it->done_at_cycle = -1;
    sf_err err;
    if (sf_chip_cyc_init(&it->cm, (sf_chip_cfg){w, round}, ml, od, tag_w, &err)) {
        fprintf(stderr, "chip_top instance %d: %s\n", id, err.msg);
        exit(2);
    }
    if (ph->wrong == WRONG_SKIP)
        it->cm.pipe_stages++; /* wrong on purpose: one pipeline stage too many */
}

/* Inputs of one instance for this cycle. */
static void inst_drive(bench *b, inst *it, const phase *ph)
{
    chip_tb_bus *bus = b->bus;
    int i = it->id;
    int rst = 0;
    if (ph->resets && it->resets_done < 3 && b->cycle >= it->reset_at[it->resets_done]) {
        if (it->reset_left == 0)
            it->reset_left = it->reset_len[it->resets_done];
        rst = 1;
    }
    if (ph->framing == FRAMING_RESET_SKEW && it->skew_reset == 0 && it->in_a == src_limit(ph, it, 0) &&
        it->in_b == src_limit(ph, it, 1)) {
        it->skew_reset = 1; /* both sources at their point: two cycles of reset */
        it->reset_left = 2;
    }
    if (it->skew_reset == 1)
        rst = 1;
    set_bit(&bus->rst, i, rst);

    src *ss[2] = {&it->sa, &it->sb};
    double gap[2] = {ph->gap_a, ph->gap_b};
    for (int in = 0; in < 2; in++) {
        src *s = ss[in];
        int stalled = s->offering; /* offered last cycle and not taken */
        if (it->active && !s->offering && !rng_chance(&s->r, gap[in]))
            s->offering = src_make(ph, it, s, in);
        int valid = s->offering;
        if (ph->faults && it->fault_cycle < 0 && fault_input[it->fault] == in) {
            /* Break the protocol once, on purpose (the "monitors" phase). A dropped
             * beat is offered again next cycle; a changed one is what the sink takes,
             * so the models still agree with the chip: only the monitor may notice. */
            int now = 0;
            if (it->fault == FAULT_B_EXTRA_LINE)
                now = s->offering && s->cur.frame == 1 && sf_tuser_sof(s->cur.beat.user);
            else if (stalled && b->cycle >= 200) {
                now = 1;
                if (it->fault == FAULT_A_DROP_VALID || it->fault == FAULT_B_DROP_VALID)
                    valid = 0;
                else
                    s->cur.beat.px[0] ^= 1u;
            }
            if (now)
                it->fault_cycle = b->total_cycles;
        }
        uint32_t *td = in ? bus->b_tdata : bus->a_tdata;
        put_px(td, i, it->w, s->cur.beat.px);
        set_bit(in ? &bus->b_tvalid : &bus->a_tvalid, i, valid);
        put_user(in ? bus->b_tuser : bus->a_tuser, i, s->cur.beat.user);
        set_bit(in ? &bus->b_tlast : &bus->a_tlast, i, s->cur.beat.last);
    }
    set_bit(&bus->m_tready, i, !rng_chance(&it->r, ph->bp));
}

static void note_err(inst *it, const char *fmt, long n, const uint32_t *got, const uint32_t *exp)
{
    if (it->first_err[0])
        return;
    snprintf(it->first_err, sizeof it->first_err, fmt, n, (unsigned)got[0], (unsigned)got[1],
             (unsigned)got[2], (unsigned)got[3], (unsigned)exp[0], (unsigned)exp[1], (unsigned)exp[2],
             (unsigned)exp[3]);
}

/* The identity / absorption / Z-min properties, straight from the inputs. */
static void check_props(inst *it, const exp_rec *e, const uint32_t got[SF_LANES])
{
    const uint32_t *f = e->f.px, *k = e->k.px, m = it->max;
    int bad = 0;
    it->prop_checked++;
    if (e->mode == SF_MODE_Z) {
        const uint32_t *win = k[3] < f[3] ? k : f;
        for (int c = 0; c < SF_LANES; c++)
            bad |= got[c] != win[c];
    } else {
        for (int c = 0; c < 3; c++) {
            if (f[3] == m && f[c] == 0)
                bad |= got[c] != k[c]; /* transparent empty front passes the back */
            if (f[3] == 0)
                bad |= got[c] != f[c]; /* opaque front hides the back */
            if (k[3] == m && k[c] == 0)
                bad |= got[c] != f[c]; /* transparent empty back adds nothing */
        }
        if (f[3] == m)
            bad |= got[3] != k[3];
        if (k[3] == m)
            bad |= got[3] != f[3];
        if (f[3] == 0 || k[3] == 0)
            bad |= got[3] != 0;
    }
    if (bad)
        it->prop_viol++;
}

/* Run the model over what the inputs have delivered: drops, resynchronisations, joins. */
static void model_advance(inst *it, const phase *ph)
{
    for (;;) {
        const rec *ra = it->qa.n ? &it->qa.r[it->qa.head] : NULL, *rb = it->qb.n ? &it->qb.r[it->qb.head] : NULL;
        if (ph->wrong == WRONG_LIVE_CFG && ra && rb && !sf_tuser_sof(ra->beat.user)) {
            /* Wrong on purpose: a chip that read the configuration bits of every beat. */
            it->st.mode = sf_tuser_zmode(ra->beat.user) ? SF_MODE_Z : SF_MODE_VOLUME;
            it->st.b_front = sf_tuser_b_front(ra->beat.user);
        }
        exp_rec e;
        memset(&e, 0, sizeof e);
        int act = sf_chip_step(&it->st, ra ? &ra->beat : NULL, rb ? &rb->beat : NULL, &e.out);
        if (!act)
            return;
        if (act & SF_CHIP_JOINED) {
            e.f = it->st.b_front ? rb->beat : ra->beat;
            e.k = it->st.b_front ? ra->beat : rb->beat;
            e.mode = it->st.mode;
            e_push(&it->qe, &e, &it->overflow);
            it->joined++;
        } else {
            it->dropped += ((act & SF_CHIP_POP_A) != 0) + ((act & SF_CHIP_POP_B) != 0);
        }
        if (act & SF_CHIP_POP_A)
            q_pop(&it->qa);
        if (act & SF_CHIP_POP_B)
            q_pop(&it->qb);
    }
}

/* Every output port against the cycle-accurate model, then its clock edge. */
static void cyc_compare(inst *it, const chip_tb_bus *bus)
{
    int i = it->id;
    sf_chip_in in;
    memset(&in, 0, sizeof in);
    in.rst = bit_of(bus->rst, i);
    get_px(bus->a_tdata, i, it->w, in.a.px);
    in.a.user = get_user(bus->a_tuser, i);
    in.a.last = bit_of(bus->a_tlast, i);
    in.a_valid = bit_of(bus->a_tvalid, i);
    get_px(bus->b_tdata, i, it->w, in.b.px);
    in.b.user = get_user(bus->b_tuser, i);
    in.b.last = bit_of(bus->b_tlast, i);
    in.b_valid = bit_of(bus->b_tvalid, i);
    in.m_ready = bit_of(bus->m_tready, i);
    sf_chip_out o;
    sf_chip_cyc_eval(&it->cm, &in, &o);
    int bad = o.a_ready != bit_of(bus->a_tready, i) || o.b_ready != bit_of(bus->b_tready, i) ||
              o.m_valid != bit_of(bus->m_tvalid, i) || o.stat_sat != bit_of(bus->stat_sat, i) ||
              o.stat_sync_err != bit_of(bus->stat_sync_err, i) || o.stat_drop != bit_of(bus->stat_drop, i);
    if (o.m_valid) {
        uint32_t got[SF_LANES];
        get_px(bus->m_tdata, i, it->w, got);
        bad |= o.m.user != get_user(bus->m_tuser, i) || o.m.last != bit_of(bus->m_tlast, i);
        for (int c = 0; c < SF_LANES; c++)
            bad |= got[c] != o.m.px[c];
    }
    it->cyc_cmp++;
    if (bad) {
        if (!it->cyc_diff)
            snprintf(it->cyc_err, sizeof it->cyc_err,
                     "cycle %ld: rtl ready %d%d valid %d sat %d sync %d drop %d, model %d%d %d %d %d %d",
                     it->cyc_cmp, bit_of(bus->a_tready, i), bit_of(bus->b_tready, i), bit_of(bus->m_tvalid, i),
                     bit_of(bus->stat_sat, i), bit_of(bus->stat_sync_err, i), bit_of(bus->stat_drop, i),
                     o.a_ready, o.b_ready, o.m_valid, o.stat_sat, o.stat_sync_err, o.stat_drop);
        it->cyc_diff++;
    }
    sf_chip_cyc_step(&it->cm, &in);
}

/* Handshakes of one instance in this cycle (inputs settled, before the edge). */
static void inst_sample(bench *b, inst *it, const phase *ph)
{
    chip_tb_bus *bus = b->bus;
    int i = it->id;
    int rst = bit_of(bus->rst, i);
    cyc_compare(it, bus);

    if (bit_of(bus->m_tvalid, i) && bit_of(bus->m_tready, i)) {
        uint32_t got[SF_LANES];
        get_px(bus->m_tdata, i, it->w, got);
        uint64_t gu = get_user(bus->m_tuser, i);
        int gl = bit_of(bus->m_tlast, i);
        it->out++;
        if (it->first_out < 0)
            it->first_out = b->cycle;
        it->last_out = b->cycle;
        if (it->resets_done > 0)
            it->out_after_reset++;
        if (ph->wrong == WRONG_SKIP && it->out == 100 && it->qe.n > 1) {
            e_pop(&it->qe); /* wrong on purpose: lose one expected beat */
            it->skipped = 1;
        }
        if (sf_tuser_sof(gu) && it->first_tag < 0 && (ph->framing != FRAMING_RESET_SKEW || it->skew_reset == 2))
            it->first_tag = sf_tuser_tag(gu, it->tag_w);
        if (!it->qe.n) {
            it->extra++;
            if (!it->first_err[0])
                snprintf(it->first_err, sizeof it->first_err, "beat %ld: output with none expected",
                         it->out);
        } else {
            exp_rec e = e_pop(&it->qe);
            int bad = gu != e.out.user || gl != e.out.last;
            for (int c = 0; c < SF_LANES; c++)
                bad |= got[c] != e.out.px[c];
            if (bad) {
                it->mism++;
                note_err(it, "beat %ld: got %x %x %x %x, model %x %x %x %x", it->out, got, e.out.px);
            }
            if (ph->props)
                check_props(it, &e, got);
        }
    }

    src *ss[2] = {&it->sa, &it->sb};
    recq *qs[2] = {&it->qa, &it->qb};
    int hs[2];
    for (int in = 0; in < 2; in++) {
        src *s = ss[in];
        hs[in] = bit_of(in ? bus->b_tvalid : bus->a_tvalid, i) &&
                 bit_of(in ? bus->b_tready : bus->a_tready, i);
        if (hs[in]) {
            it->last_take = b->cycle;
            q_push(qs[in], &s->cur, &it->overflow);
            s->offering = 0;
            if (in)
                it->in_b++;
            else
                it->in_a++;
        }
    }
    if (hs[0] && hs[1]) {
        it->in_both++;
        if (it->first_in < 0)
            it->first_in = b->cycle;
        it->last_in = b->cycle;
    }

    /* The RTL's sticky flags may lag the (eager) model's, never lead them. */
    if ((bit_of(bus->stat_sat, i) && !it->st.sat) || (bit_of(bus->stat_sync_err, i) && !it->st.sync_err) ||
        (bit_of(bus->stat_drop, i) && !it->st.dropped))
        it->flag_early++;

    if (rst) {
        /* Synchronous reset at this edge: everything inside the chip is gone. */
        it->lost_exp += it->qe.n;
        it->lost_in += it->qa.n + it->qb.n;
        it->qa.n = it->qb.n = it->qe.n = 0;
        sf_chip_reset(&it->st, it->st.cfg, it->st.tag_w);
        if (--it->reset_left == 0) {
            it->resets_done += ph->resets != 0;
            it->skew_reset += it->skew_reset == 1;
        }
        return;
    }
    model_advance(it, ph);
}

static int inst_drained(const inst *it, const phase *ph, long cycle)
{
    if (!it->active)
        return 1;
    if (ph->framing == FRAMING_NO_SOF) /* a waits for a SOF that never comes: run a while */
        return cycle >= 20 * ph->beats && it->qe.n == 0;
    /* Where framing is broken on purpose, the last frame of one input may wait inside the
     * chip for a start of frame that never comes: done when both sources are. */
    int broken = ph->sync_mismatch || ph->faults;
    if (broken && cycle - it->last_take > 2000 && it->qe.n == 0)
        return 1; /* nothing taken for 2000 cycles: the rest waits for a SOF */
    if (it->sa.made < src_limit(ph, it, 0) || it->sb.made < src_limit(ph, it, 1) || it->sa.offering ||
        it->sb.offering)
        return 0;
    return it->qe.n == 0 && (!ph->resets || it->resets_done == 3);
}

/* Note the bench cycle of every monitor that fired since the phase began. The masks
 * are sticky, so only bits that were clear at the start of the phase are news. */
static void mon_poll(bench *b)
{
    for (int k = 0; k < NMON; k++) {
        uint32_t fresh = mon_mask(b->bus, k) & ~b->mon_before[k];
        if (!fresh || b->mon_ignore[k])
            continue;
        for (int i = 0; i < b->ninst; i++)
            if (bit_of(fresh, i) && b->mon_cycle[i][k] < 0) {
                /* the edge just evaluated: the monitor's own "cycle N" */
                b->mon_cycle[i][k] = b->total_cycles - 1;
                b->mon_fired = 1;
            }
    }
}

/* The rising edge (inputs already settled): evaluate, count, watch the monitors. */
static void clock_edge(bench *b)
{
    b->model->tick(b->model->ctx, b->bus);
    b->cycle++;
    b->total_cycles++;
    mon_poll(b);
}

static void cycle(bench *b)
{
    b->model->settle(b->model->ctx, b->bus);
    clock_edge(b);
}

/* Reset every instance for a few cycles with all sources idle. */
static void reset_all(bench *b)
{
    chip_tb_bus *bus = b->bus;
    bus->rst = (1u << b->ninst) - 1u;
    bus->a_tvalid = bus->b_tvalid = 0;
    bus->m_tready = 0;
    for (int k = 0; k < 4; k++)
        cycle(b);
    bus->rst = 0;
}

static void inst_name(const inst *it, const phase *ph, char *nm, size_t n)
{
    snprintf(nm, n, "chip %s W=%d R=%d ML=%d D=%d%s", ph->name, it->w, it->round, it->ml, it->od,
             it->dsp ? " DSP" : "");
}

/* Correct traffic: no monitor of any instance fired in this phase. One PASS line, or
 * a FAIL line per instance with the monitor and the cycle (the monitor's own line
 * above it gives the signal and the problem). */
static int mon_report(const bench *b, const phase *ph, int stopped)
{
    int fired = 0, stale = 0;
    for (int i = 0; i < b->ninst; i++) {
        char nm[120];
        inst_name(&b->in[i], ph, nm, sizeof nm - 9);
        strcat(nm, " monitors");
        for (int k = 0; k < NMON; k++) {
            stale += bit_of(b->mon_before[k], i);
            if (b->mon_cycle[i][k] < 0)
                continue;
            fired = 1;
            check(0, nm, "chip_top.g_inst[%d].dut.%s fired at cycle %ld (its line above names the signal)%s", i,
                  mon_name[k], b->mon_cycle[i][k], stopped ? "; phase stopped there" : "");
        }
    }
    if (!fired) {
        char nm[64];
        snprintf(nm, sizeof nm, "chip %s monitors", ph->name);
        check(1, nm, "%d instances x (3 stream ports + pair check), no protocol violation in %ld cycles%s", b->ninst,
              b->cycle, stale ? " (some had fired in an earlier phase: sticky, not watched)" : "");
    }
    return !fired;
}

/* The phase's instance i under injected faults: the injected fault, and only it, is
 * reported; the models still agree. */
static int report_fault(const bench *b, int i, const char *nm, int timeout)
{
    const inst *it = &b->in[i];
    int rtl_sync = bit_of(b->bus->stat_sync_err, i);
    /* The injected fault, and only it, is reported; the models still agree. */
    int want = fault_mon[it->fault];
    int ok = it->fault_cycle >= 0 && b->mon_cycle[i][want] >= it->fault_cycle;
    char seen[96];
    if (b->mon_cycle[i][want] >= 0)
        snprintf(seen, sizeof seen, "fired at cycle %ld", b->mon_cycle[i][want]);
    else
        snprintf(seen, sizeof seen, "%s", bit_of(b->mon_before[want], i)
                                              ? "had fired in an earlier phase (sticky): cannot tell"
                                              : "silent");
    char others[80] = "";
    for (int k = 0; k < NMON; k++)
        if (k != want && b->mon_cycle[i][k] >= 0) {
            ok = 0;
            snprintf(others + strlen(others), sizeof others - strlen(others), " %s", mon_name[k]);
        }
    ok &= !timeout && it->mism == 0 && it->extra == 0 && it->overflow == 0 &&
          it->out + it->lost_exp == it->joined && it->qe.n == 0 && it->cyc_diff == 0 &&
          rtl_sync == it->st.sync_err;
    return check(ok, nm,
                    "%s (cycle %ld): %s %s, other monitors: %s; %ld beats out, %ld "
                    "mismatches, %ld cycles differ from the cycle model%s",
                    fault_what[it->fault], it->fault_cycle, mon_name[want], seen,
                    others[0] ? others + 1 : "silent", it->out, it->mism, it->cyc_diff,
                    timeout ? ", TIMEOUT" : "");
}

/* The phase's instance i against a deliberately wrong model: the comparison must fail. */
static int report_wrong(const bench *b, const phase *ph, int i, const char *nm, int timeout)
{
    const inst *it = &b->in[i];
    int ok_all = 1;
        const char *what = ph->wrong == WRONG_ROUND      ? "a model with the other rounding"
                           : ph->wrong == WRONG_LIVE_CFG ? "a model reading the configuration of every beat"
                           : ph->wrong == WRONG_NO_TAG   ? "a model pairing SOFs without their tags"
                                                         : "a model missing one beat";
        ok_all &= check(!timeout && (it->mism > 0 || it->extra > 0), nm,
                        "comparison against %s reports %ld mismatched or unexpected beats in %ld (must be > 0)",
                        what, it->mism + it->extra, it->out);
        if (ph->wrong == WRONG_SKIP) {
            char cn[120];
            snprintf(cn, sizeof cn, "%s cycles", nm);
            ok_all &= check(it->cyc_diff > 0, cn,
                            "a cycle model one stage too long differs on %ld of %ld cycles (must be > 0)",
                            it->cyc_diff, it->cyc_cmp);
        }
    return ok_all;
}

/* The phase's instance i on correct traffic: beats, cycles, flags, and what the phase
 * is about (framing, realignment, resets, properties, rate). */
static int report_inst(const bench *b, const phase *ph, int i, const char *nm, int timeout)
{
    const inst *it = &b->in[i];
    int ok_all = 1;
    int rtl_sat = bit_of(b->bus->stat_sat, i), rtl_sync = bit_of(b->bus->stat_sync_err, i),
        rtl_drop = bit_of(b->bus->stat_drop, i);
    /* Every joined beat came out once, except those a reset destroyed inside the chip. */
    int ok = !timeout && it->mism == 0 && it->extra == 0 && it->overflow == 0 &&
             it->out + it->lost_exp == it->joined && it->qe.n == 0;
    ok_all &= check(ok, nm,
                    "%ld+%ld beats in, %ld joined, %ld out, %ld mismatches, %ld extra%s%s%s",
                    it->in_a, it->in_b, it->joined, it->out, it->mism, it->extra,
                    timeout ? ", TIMEOUT" : "", it->first_err[0] ? "; first: " : "", it->first_err);
    char fn[120];
    snprintf(fn, sizeof fn, "%s cycles", nm);
    ok_all &= check(it->cyc_diff == 0, fn, "%ld cycles, every port equals the cycle-accurate model: "
                    "%ld differ%s%s", it->cyc_cmp, it->cyc_diff, it->cyc_diff ? "; first: " : "",
                    it->cyc_err);
    snprintf(fn, sizeof fn, "%s flags", nm);
    ok = it->flag_early == 0 && rtl_sat == it->st.sat && rtl_sync == it->st.sync_err &&
         rtl_drop == it->st.dropped;
    if (ph->gen == GEN_VALID)
        ok &= rtl_sat == 0; /* the C <= 1-T invariant: valid input never saturates */
    if (ph->gen == GEN_DIRECTED)
        ok &= rtl_sat == 1; /* the directed set has C > 1-T pairs */
    /* Framing: sync_err and drop as each phase must set them (resets: as the model says). */
    int want_sync = ph->sync_mismatch || ph->framing == FRAMING_TAG_SKEW || ph->framing == FRAMING_RESET_SKEW;
    int want_drop = ph->sync_mismatch || ph->framing != FRAMING_OK;
    if (!ph->resets)
        ok &= rtl_sync == want_sync && rtl_drop == want_drop;
    ok_all &= check(ok, fn, "stat_sat %d (model %d), stat_sync_err %d (model %d), stat_drop %d (model %d; %ld beats "
                    "dropped), %ld early", rtl_sat, it->st.sat, rtl_sync, it->st.sync_err, rtl_drop,
                    it->st.dropped, it->dropped, it->flag_early);
    if (ph->framing == FRAMING_NO_SOF) {
        snprintf(fn, sizeof fn, "%s no-sof", nm);
        ok_all &= check(it->out == 0 && it->joined == 0 && rtl_drop && it->dropped > 0, fn,
                        "a source that never sets tuser: %ld of its beats dropped, stat_drop %d, %ld beats out",
                        it->dropped, rtl_drop, it->out);
    }
    if (ph->framing == FRAMING_RESET_SKEW || ph->framing == FRAMING_TAG_SKEW) {
        snprintf(fn, sizeof fn, "%s realign", nm);
        /* reset-skew: a's frame 3 (tag 3) meets b's frame 2 (tag 2), b's is the older;
         * tag-skew: a's frame 0 (tag 0) meets b's frame 0 (tag 1), a's the older unless
         * a 1-bit tag cannot tell (then b's, by the rule) */
        unsigned want_tag = ph->framing == FRAMING_RESET_SKEW ? 3u : sf_tag_newer(0, 1, it->tag_w) ? 0u : 1u;
        want_tag &= (1u << it->tag_w) - 1;
        ok_all &= check(it->mism == 0 && it->out > 0 && it->first_tag == (long)want_tag && rtl_sync, fn,
                        "%s: flagged (stat_sync_err %d), first frame out has tag %ld (want %u: the first "
                        "frame both inputs hold whole), %ld beats out, all paired as the model pairs them",
                        ph->framing == FRAMING_RESET_SKEW
                            ? "reset while a had just started its third frame, b one beat short of its second"
                            : "b's tags one frame ahead of a's",
                        rtl_sync, it->first_tag, want_tag, it->out);
    }
    if (ph->resets) {
        snprintf(fn, sizeof fn, "%s recovery", nm);
        ok_all &= check(it->resets_done == 3 && it->out_after_reset > 0 && it->mism == 0, fn,
                        "3 mid-frame resets, %ld joined + %ld unjoined beats lost inside the chip, "
                        "%ld matched beats after the first",
                        it->lost_exp, it->lost_in, it->out_after_reset);
    }
    if (ph->props) {
        snprintf(fn, sizeof fn, "%s properties", nm);
        if (it->round)
            ok_all &= check(it->prop_viol == 0 && it->prop_checked > 0, fn,
                            "identity, absorption, Z-min: %ld beats, %ld violations", it->prop_checked,
                            it->prop_viol);
        else
            ok_all &= check(it->prop_viol > 0, fn,
                            "truncating sf_mul breaks identity: %ld violations in %ld beats (must be > 0)",
                            it->prop_viol, it->prop_checked);
    }
    if (ph->rate) {
        snprintf(fn, sizeof fn, "%s rate", nm);
        long span = it->last_out - it->first_out + 1;
        int lat = (int)(it->first_out - it->first_in);
        int want = sf_chip_latency(it->w, it->ml);
        int full = it->od == 0 || it->od >= sf_chip_out_depth_min(it->w, it->ml);
        int no_bubble = span == it->out && it->in_both == it->last_in - it->first_in + 1;
        double ppc = (double)it->out / (double)(it->last_out - it->first_in + 1 - lat);
        ok = lat == want && it->out == it->beats && (full ? no_bubble : !no_bubble);
        ok_all &= check(ok, fn,
                        "latency %d (LATENCY %d), %ld beats in %ld output cycles: %.4f pixels/clock%s",
                        lat, want, it->out, span, ppc,
                        full ? "" : " (FIFO below full-rate depth: must throttle)");
    }
    return ok_all;
}

static int run_phase(bench *b, const phase *ph, int pidx, int report)
{
    for (int k = 0; k < NMON; k++) {
        b->mon_before[k] = mon_mask(b->bus, k);
        b->mon_ignore[k] = k == MON_M && (ph->sync_mismatch || ph->framing != FRAMING_OK);
    }
    for (int i = 0; i < CHIP_TB_NINST; i++)
        for (int k = 0; k < NMON; k++)
            b->mon_cycle[i][k] = -1;
    b->mon_fired = 0;
    if (ph->faults && report)
        printf("chip %s: every instance's sources break the protocol once, on purpose: the "
               "sf_axis_check lines up to the next PASS/FAIL line are expected\n", ph->name);
    reset_all(b);
    for (int i = 0; i < b->ninst; i++)
        inst_start(b, &b->in[i], ph, pidx);
    b->cycle = 0;
    long limit = 40 * ph->beats + 20000, tail = -1;
    int timeout = 0, stopped = 0;
    for (;;) {
        for (int i = 0; i < b->ninst; i++)
            inst_drive(b, &b->in[i], ph);
        b->model->settle(b->model->ctx, b->bus);
        for (int i = 0; i < b->ninst; i++)
            inst_sample(b, &b->in[i], ph);
        clock_edge(b);
        if (b->mon_fired && !ph->faults) {
            stopped = 1; /* a protocol violation on correct traffic: report it, go on */
            break;
        }
        if (tail < 0) {
            int all = 1;
            for (int i = 0; i < b->ninst; i++) {
                all &= inst_drained(&b->in[i], ph, b->cycle);
                if (inst_drained(&b->in[i], ph, b->cycle) && b->in[i].done_at_cycle < 0)
                    b->in[i].done_at_cycle = (int)b->cycle;
            }
            if (all)
                tail = b->cycle + 64; /* keep the sinks open: any extra beat shows up */
        } else if (b->cycle >= tail) {
            break;
        }
        if (b->cycle > limit) {
            timeout = 1;
            break;
        }
    }
    if (!report)
        return 0;
    if (!ph->faults && !mon_report(b, ph, stopped))
        return 0; /* the phase did not run to its end: its other checks would only add noise */
    int ok_all = 1;
    for (int i = 0; i < b->ninst; i++) {
        if (!b->in[i].active)
            continue;
        char nm[96];
        inst_name(&b->in[i], ph, nm, sizeof nm);
        ok_all &= ph->faults                 ? report_fault(b, i, nm, timeout)
                  : ph->wrong != WRONG_NONE ? report_wrong(b, ph, i, nm, timeout)
                                            : report_inst(b, ph, i, nm, timeout);
    }
    return ok_all;
}

/* ------------------------------------------------------------------ benchmark */

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Process CPU time: the machine is shared, so wall-clock rates would measure the
 * neighbours; the benchmark reports beats per CPU second. */
static double cpu_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_d(const void *x, const void *y)
{
    double a = *(const double *)x, c = *(const double *)y;
    return (a > c) - (a < c);
}

/* The Verilator model alone: every source always valid (new data after each
 * handshake), the sink always ready, no model, no checks. */
static double bench_raw(bench *b, long beats, long *cycles)
{
    chip_tb_bus *bus = b->bus;
    uint32_t pat[256][SF_LANES];
    rng r = {b->seed};
    for (int k = 0; k < 256; k++)
        for (int l = 0; l < SF_LANES; l++)
            pat[k][l] = (uint32_t)rng_next(&r);
    reset_all(b);
    uint32_t all = (1u << b->ninst) - 1u;
    long out = 0, cyc = 0, na = 0, nb = 0;
    bus->a_tvalid = bus->b_tvalid = bus->m_tready = all;
    for (int i = 0; i < b->ninst; i++) { /* one frame: SOF (tag 0) on the first beat only */
        put_user(bus->a_tuser, i, 1);
        put_user(bus->b_tuser, i, 1);
    }
    bus->a_tlast = bus->b_tlast = 0;
    double t0 = cpu_s();
    while (out < beats) {
        b->model->settle(b->model->ctx, bus);
        int a_hs = bus->a_tready & 1, b_hs = bus->b_tready & 1;
        if (bus->m_tvalid & 1)
            out++;
        b->model->tick(b->model->ctx, bus);
        cyc++;
        for (int i = 0; i < b->ninst; i++) {
            uint32_t px[SF_LANES];
            int w = b->in[i].w;
            if (a_hs) {
                for (int l = 0; l < SF_LANES; l++)
                    px[l] = pat[na & 255][l] & sf_max(w);
                put_px(bus->a_tdata, i, w, px);
            }
            if (b_hs) {
                for (int l = 0; l < SF_LANES; l++)
                    px[l] = pat[(nb + 77) & 255][l] & sf_max(w);
                put_px(bus->b_tdata, i, w, px);
            }
        }
        if (a_hs) {
            na++;
            memset(bus->a_tuser, 0, sizeof bus->a_tuser);
        }
        if (b_hs) {
            nb++;
            memset(bus->b_tuser, 0, sizeof bus->b_tuser);
        }
    }
    *cycles = cyc;
    return (double)out / (cpu_s() - t0);
}

static int run_bench(bench *b, long beats, int reps)
{
    phase ph = {"bench", GEN_ANY, CFG_CONST, beats, 0, 0, 0, 256, 256, 0, 0, 0, WRONG_NONE, 1, 0, 0, FRAMING_OK};
    double rate[32];
    if (reps > 32)
        reps = 32;
    long cyc = 0;
    for (int r = 0; r < reps; r++) {
        long c0 = b->total_cycles;
        double t0 = cpu_s();
        run_phase(b, &ph, 1000 + r, 0);
        double t = cpu_s() - t0;
        cyc = b->total_cycles - c0;
        rate[r] = (double)beats / t;
    }
    qsort(rate, (size_t)reps, sizeof rate[0], cmp_d);
    for (int i = 0; i < b->ninst; i++) {
        inst *it = &b->in[i];
        printf("bench-chip: W=%d ROUND=%d MUL_LEVELS=%d: %ld beats in %ld cycles, latency %ld cycles "
               "(LATENCY %d), %.4f pixels/clock\n",
               it->w, it->round, it->ml, it->out, cyc, it->first_out - it->first_in,
               sf_chip_latency(it->w, it->ml),
               (double)it->out / (double)(it->last_out - it->first_out + 1));
    }
    printf("bench-chip: full bench (sources, sink, stream and cycle models, checks), median of %d runs: "
           "%.3g beats per CPU second (min %.3g, max %.3g)\n",
           reps, rate[reps / 2], rate[0], rate[reps - 1]);
    long rc = 0;
    for (int r = 0; r < reps; r++)
        rate[r] = bench_raw(b, beats, &rc);
    qsort(rate, (size_t)reps, sizeof rate[0], cmp_d);
    printf("bench-chip: Verilator model alone (always valid, always ready), median of %d runs: "
           "%.3g beats per CPU second = %.3g cycles/s (min %.3g, max %.3g)\n",
           reps, rate[reps / 2], rate[reps / 2] * (double)rc / (double)beats, rate[0], rate[reps - 1]);
    if (b->ninst > 1)
        printf("bench-chip: note: the model holds %d instances; the rates are for all of them together\n",
               b->ninst);
    return 0;
}

/* ------------------------------------------------------------------ main */

static struct {
    int quick, bench, list, progress;
    long seed, beats, reps;
    const char *only;
} co = {.seed = 1, .beats = 1L << 20, .reps = 5};

static const sf_opt chip_opts[] = {
    {"quick", 0, SF_OPT_FLAG, &co.quick, NULL, "a tenth of the random beats", 0, 0, NULL},
    {"seed", 0, SF_OPT_LONG, &co.seed, "N", "random seed (1)", 0, 2147483647.0, NULL},
    {"only", 0, SF_OPT_STR, &co.only, "NAME", "run only the phase NAME (see --list)", 0, 0, NULL},
    {"list", 0, SF_OPT_FLAG, &co.list, NULL, "print the phases' names", 0, 0, NULL},
    {"progress", 0, SF_OPT_FLAG, &co.progress, NULL, "progress line on stderr (default: when it is a terminal)", 0,
     0, NULL},
    {"bench", 0, SF_OPT_FLAG, &co.bench, NULL, "no checks: time full-rate runs, print beats/s (median) and latency",
     0, 0, NULL},
    {"beats", 0, SF_OPT_LONG, &co.beats, "N", "with --bench: beats a run (2^20)", 1, 1073741824.0, NULL},
    {"reps", 0, SF_OPT_LONG, &co.reps, "N", "with --bench: runs, the median reported (5)", 1, 32, NULL},
    {0},
};

static const sf_cmd chip_cmd = {"chip bench", "[options] [+verilator+...]",
                                "Runs every chip instance of tb/chip_top.v against the C model (cmodel/sf_chip.h)\n"
                                "and prints one PASS/FAIL line per check (docs/chip.md, \"Verification\").\n",
                                chip_opts, 0, -1, NULL, "Vchip_top"};

int chip_tb_run(int argc, char **argv, chip_tb_bus *bus, const chip_tb_model *model)
{
    static bench b; /* large; one per process */
    memset(&b, 0, sizeof b);
    b.bus = bus;
    b.model = model;
    co.progress = isatty(2);
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&chip_cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    for (int i = 0; i < nargs; i++)
        if (args[i][0] != '+') /* +verilator+... plusargs are Verilator's */
            return sf_opt_usage_error(&chip_cmd, "unexpected argument '%s'", args[i]);
    b.seed = (uint64_t)co.seed;
    int quick = co.quick, do_bench = co.bench, list = co.list, progress = co.progress;
    long beats = co.beats, reps = co.reps;
    const char *only = co.only;

    /* How many instances the model holds, and their parameters, from chip_top. */
    model->settle(model->ctx, bus);
    for (int i = 0; i < CHIP_TB_NINST && bus->info_w[i]; i++) {
        inst *it = &b.in[i];
        it->id = i;
        it->w = (int)bus->info_w[i];
        it->round = (int)bus->info_round[i];
        it->ml = (int)bus->info_mul_levels[i];
        it->od = (int)bus->info_out_depth[i];
        it->dsp = (int)bus->info_mul_dsp[i];
        it->tag_w = (int)bus->info_tag_w[i];
        it->pass_w = (int)bus->info_pass_w[i];
        b.ninst = i + 1;
    }
    if (b.ninst == 0 || b.ninst > 31) {
        fprintf(stderr, "Vchip_top: the model reports %d instances\n", b.ninst);
        return SF_EXIT_FAIL;
    }
    if (do_bench)
        return run_bench(&b, beats, (int)reps);

    long k = quick ? 10 : 1;
    /*   name         gen           cfg         beats/input    gap_a gap_b bp   fw  fh sync rst w8 wrong rate props faults
     *   framing (fw = fh = -1: 1x1 and 2x2 frames by turns)
     * ("monitors" last: the monitors' err is sticky, so a fault would hide later firings) */
    const phase phases[] = {
        {"valid", GEN_VALID, CFG_FRAME, 600000 / k, 0.3, 0.3, 0.3, 0, 0, 0, 0, 0, WRONG_NONE, 0, 0, 0, FRAMING_OK},
        {"any", GEN_ANY, CFG_FRAME, 400000 / k, 0.5, 0.1, 0.5, 0, 0, 0, 0, 0, WRONG_NONE, 0, 0, 0, FRAMING_OK},
        {"directed", GEN_DIRECTED, CFG_FRAME, 4 * 625, 0.2, 0.2, 0.2, 25, 25, 0, 0, 0, WRONG_NONE, 0, 1, 0,
         FRAMING_OK},
        {"exhaustive8", GEN_EXH8, CFG_FRAME, 4 * 65536, 0.1, 0.1, 0.1, 256, 256, 0, 0, 1, WRONG_NONE, 0, 1, 0,
         FRAMING_OK},
        {"fullrate", GEN_ANY, CFG_CONST, 65536, 0, 0, 0, 256, 256, 0, 0, 0, WRONG_NONE, 1, 0, 0, FRAMING_OK},
        {"fullrate-frames", GEN_ANY, CFG_CONST, 8192, 0, 0, 0, 16, 4, 0, 0, 0, WRONG_NONE, 1, 0, 0, FRAMING_OK},
        /* 1x1 and 2x2 frames by turns, each with its own mode and front bit: still full rate */
        {"fullrate-tiny", GEN_ANY, CFG_FRAME, 8000, 0, 0, 0, -1, -1, 0, 0, 0, WRONG_NONE, 1, 0, 0, FRAMING_OK},
        {"reset", GEN_VALID, CFG_CONST, 12000, 0.2, 0.2, 0.2, 37, 3, 0, 1, 0, WRONG_NONE, 0, 0, 0, FRAMING_OK},
        {"sync", GEN_ANY, CFG_CONST, 20000, 0.2, 0.3, 0.2, 0, 0, 1, 0, 0, WRONG_NONE, 0, 0, 0, FRAMING_OK},
        {"tag-skew", GEN_ANY, CFG_FRAME, 6000, 0.2, 0.2, 0.2, 7, 3, 0, 0, 0, WRONG_NONE, 0, 0, 0, FRAMING_TAG_SKEW},
        {"reset-skew", GEN_ANY, CFG_FRAME, 6000, 0.2, 0.2, 0.2, 6, 3, 0, 0, 0, WRONG_NONE, 0, 0, 0,
         FRAMING_RESET_SKEW},
        {"no-sof", GEN_ANY, CFG_FRAME, 400, 0.2, 0.2, 0.2, 5, 2, 0, 0, 0, WRONG_NONE, 0, 0, 0, FRAMING_NO_SOF},
        {"wrong-round", GEN_ANY, CFG_FRAME, 20000, 0.2, 0.2, 0.2, 0, 0, 0, 0, 0, WRONG_ROUND, 0, 0, 0, FRAMING_OK},
        {"wrong-cfg", GEN_ANY, CFG_FRAME, 20000, 0.2, 0.2, 0.2, 0, 0, 0, 0, 0, WRONG_LIVE_CFG, 0, 0, 0,
         FRAMING_OK},
        {"wrong-tag", GEN_ANY, CFG_FRAME, 6000, 0.2, 0.2, 0.2, 6, 3, 0, 0, 0, WRONG_NO_TAG, 0, 0, 0,
         FRAMING_RESET_SKEW},
        {"wrong-skip", GEN_ANY, CFG_FRAME, 20000, 0.2, 0.2, 0.2, 0, 0, 0, 0, 0, WRONG_SKIP, 0, 0, 0, FRAMING_OK},
        {"monitors", GEN_ANY, CFG_CONST, 3000, 0.3, 0.3, 0.4, 0, 0, 0, 0, 0, WRONG_NONE, 0, 0, 1, FRAMING_OK},
    };
    int nph = (int)(sizeof phases / sizeof phases[0]);
    if (list) {
        for (int p = 0; p < nph; p++)
            printf("%s\n", phases[p].name);
        return 0;
    }
    int ran = 0;
    double t0 = now_s();
    for (int p = 0; p < nph; p++) {
        if (only && strcmp(only, phases[p].name))
            continue;
        if (progress)
            fprintf(stderr, "\rchip bench: phase %d/%d %-16s (%.0f s)   ", p + 1, nph, phases[p].name,
                    now_s() - t0);
        run_phase(&b, &phases[p], p, 1);
        ran++;
    }
    if (progress)
        fprintf(stderr, "\n");
    if (!ran)
        return sf_opt_usage_error(&chip_cmd, "--only %s: no such phase (try --list)", only);
    printf("chip bench: %d instances, %d phases, %ld cycles, %.1f s\n", b.ninst, ran, b.total_cycles,
           now_s() - t0);
    return check_exit();
}
