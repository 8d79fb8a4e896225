/* sf_chip.h — the C model of one chip at the stream level (docs/chip.md).
 *
 * sf_arith.h says what a chip computes for one pixel pair; this file says which
 * pairs it joins and what it reports, so that a bench can predict every beat of
 * rtl/sf_comp.v from the beats it handed in, in order, without modelling cycles:
 *   - a beat's tuser (sf_tuser): [0] start of frame; on a SOF beat [1] Z mode, [2] b in
 *     front, [3 +: tag_w] the frame tag, the bits above passed on unread;
 *   - the configuration of a frame is the one on input a's SOF beat;
 *   - a SOF pairs only with a SOF of the same tag; otherwise the chip drops beats to
 *     realign: after reset each input drops beats until its first SOF; an input in
 *     mid-frame while the other is at a SOF drops the rest of its frame; of two SOFs
 *     with different tags the older frame (by the tags mod 2^tag_w) is dropped;
 *   - a joined pair's output takes tuser/tlast from input a;
 *   - stat_sat: a colour add clipped (volume mode only); stat_sync_err: a
 *     resynchronisation, or a joined pair's tlast disagreed; stat_drop: a beat was
 *     dropped. All sticky until reset.
 * Plus the chip's pipeline figures (latency, output FIFO depth) as functions of its
 * Verilog parameters, the same formulas as the localparams in rtl/sf_comp.v.
 *
 * And a cycle-accurate model (sf_chip_cyc): the same registers as rtl/sf_comp.v (two
 * skid buffers, credit counter, pipeline, output FIFO and register), so that every
 * port can be predicted clock by clock. It is what test vectors for a gate-array
 * tester are made from (tb/icarus/chip_vecgen.c, docs/vectors.md); the Verilator
 * bench checks it against the RTL on every cycle of every instance.
 */
#ifndef SF_CHIP_H
#define SF_CHIP_H

#include <stdint.h>

#include "sf_arith.h"
#include "sf_err.h"

/* One stream beat: four lanes plus the AXI4-Stream video sideband. */
typedef struct sf_chip_beat {
    uint32_t px[SF_LANES];
    uint64_t user; /* tuser (sf_tuser): SOF, and a SOF beat's configuration, tag, header */
    int last;      /* tlast: end of line */
} sf_chip_beat;

/* The chip's default frame tag width (rtl/sf_comp.v TAG_W), and the largest tuser the
 * C models hold (3 + TAG_W + PASS_W bits). */
#define SF_TAG_W_DEFAULT 4
#define SF_TUSER_MAX_BITS 64

/* A tuser word: sof, the SOF beat's configuration (zmode, b_front), its tag (tag_w bits)
 * and the bits passed on above them. */
static inline uint64_t sf_tuser(int sof, int zmode, int b_front, unsigned tag, int tag_w, uint64_t pass)
{
    return (uint64_t)(sof & 1) | (uint64_t)(zmode & 1) << 1 | (uint64_t)(b_front & 1) << 2 |
           ((uint64_t)tag & ((1ull << tag_w) - 1)) << 3 | pass << (3 + tag_w);
}
static inline int sf_tuser_sof(uint64_t u) { return (int)(u & 1); }
static inline int sf_tuser_zmode(uint64_t u) { return (int)(u >> 1 & 1); }
static inline int sf_tuser_b_front(uint64_t u) { return (int)(u >> 2 & 1); }
static inline unsigned sf_tuser_tag(uint64_t u, int tag_w)
{
    return tag_w < 1 ? 0u : (unsigned)(u >> 3 & ((1ull << tag_w) - 1));
}

/* Of two SOF tags that differ, 1 when a's frame is the newer: (a - b) mod 2^tag_w in
 * [1, 2^(tag_w-1)] (an equal split counts as a newer). */
static inline int sf_tag_newer(unsigned a, unsigned b, int tag_w)
{
    if (tag_w < 1)
        return 0;
    unsigned d = (a - b) & ((1u << tag_w) - 1);
    return d != 0 && d <= (1u << (tag_w - 1));
}

/* The chip's control state, as the RTL holds it. */
typedef struct sf_chip_state {
    sf_chip_cfg cfg;     /* W, ROUND of the instance */
    int tag_w;           /* its TAG_W */
    int drop[2];         /* input a / b drops beats until its next SOF */
    sf_mode mode;        /* configuration captured at the last SOF */
    int b_front;
    int sat, sync_err, dropped; /* sticky status flags */
} sf_chip_state;

void sf_chip_reset(sf_chip_state *s, sf_chip_cfg cfg, int tag_w);

/* What the chip does next with the heads of its inputs (NULL: that input has no beat
 * waiting): SF_CHIP_POP_A / _B when it takes (joins or drops) a's / b's head, and
 * SF_CHIP_JOINED when it joined them into *out. 0: it waits for a beat. Call again
 * after popping, until it returns 0. */
enum { SF_CHIP_POP_A = 1, SF_CHIP_POP_B = 2, SF_CHIP_JOINED = 4 };
int sf_chip_step(sf_chip_state *s, const sf_chip_beat *a, const sf_chip_beat *b, sf_chip_beat *out);

/* Pipeline figures of rtl/sf_comp.v for parameters W, MUL_LEVELS:
 * clocks from a pair accepted on both inputs to its output beat when nothing
 * stalls (the localparam LATENCY), and the smallest OUT_DEPTH that sustains one
 * pixel per clock (the default, OUT_DEPTH=0). */
int sf_chip_latency(int w, int mul_levels);
int sf_chip_out_depth_min(int w, int mul_levels);

/* Directed stimulus shared by the chip benches (tb/chip_tb.c, tb/icarus/chip_vecgen.c):
 * beat k's lanes on one input, max = 2^W - 1, front = this input is F this frame.
 * k mod 625 walks the 5^4 combinations of the extremes {0, 1, max/2, max-1, max} for
 * (F.C, F.T, K.C, K.T); lane 1 swaps the colours, lane 2 sits exactly on C = 1 - T. */
void sf_chip_directed_px(uint32_t max, long k, int front, uint32_t px[SF_LANES]);

/* ---- cycle-accurate model -------------------------------------------------- */

#define SF_CHIP_CYC_MAX 64 /* largest PIPE_STAGES and OUT_DEPTH the model holds */

/* The chip's input ports in one cycle. */
typedef struct sf_chip_in {
    int rst;
    sf_chip_beat a, b;   /* s_axis_a/b tdata, tuser, tlast */
    int a_valid, b_valid; /* s_axis_a/b tvalid */
    int m_ready;          /* m_axis_tready */
} sf_chip_in;

/* The chip's output ports in one cycle. m is meaningful only while m_valid. */
typedef struct sf_chip_out {
    int a_ready, b_ready; /* s_axis_a/b tready */
    int m_valid;
    sf_chip_beat m;
    int stat_sat, stat_sync_err, stat_drop;
} sf_chip_out;

typedef struct sf_chip_skid {
    int s_ready, m_valid, t_valid;
    sf_chip_beat m, t;
} sf_chip_skid;

typedef struct sf_chip_stage {
    int valid, sat; /* sat: this beat clipped a colour add */
    sf_chip_beat px;
} sf_chip_stage;

typedef struct sf_chip_cyc {
    sf_chip_cfg cfg;
    int tag_w;
    int pipe_stages, out_depth, cap;
    sf_chip_skid skid[2];
    int drop[2], occ, cfg_zmode, cfg_b_front, sat, sync_err, dropped;
    int sat_pending; /* sat_lanes_reg: the last stage's beat clipped, flag set next edge */
    sf_chip_stage pipe[SF_CHIP_CYC_MAX]; /* [0] = S0 ... [pipe_stages-1] = FIFO write */
    sf_chip_beat fifo[SF_CHIP_CYC_MAX];
    int fifo_head, fifo_count;
    int m_valid;
    sf_chip_beat m;
} sf_chip_cyc;

/* A chip with parameters W, ROUND (cfg), MUL_LEVELS, OUT_DEPTH (0 = the default), TAG_W.
 * The RTL has no power-up values: nothing is defined until the first reset (the model
 * starts with zeroed registers, which a bench must not compare before a reset). */
int sf_chip_cyc_init(sf_chip_cyc *c, sf_chip_cfg cfg, int mul_levels, int out_depth, int tag_w, sf_err *err);
/* The outputs in a cycle with inputs `in` (they depend on rst combinationally). */
void sf_chip_cyc_eval(const sf_chip_cyc *c, const sf_chip_in *in, sf_chip_out *out);
/* The rising clock edge at the end of that cycle. */
void sf_chip_cyc_step(sf_chip_cyc *c, const sf_chip_in *in);

#endif
