/* sf_chip.h — the C model of one chip at the stream level (docs/chip.md).
 *
 * sf_arith.h says what a chip computes for one pixel pair; this file says which
 * pairs it joins and what it reports, so that a bench can predict every beat of
 * rtl/sf_comp.v from the beats it handed in, in order, without modelling cycles:
 *   - after reset an input drops beats until it presents tuser=1 (start of frame);
 *   - a joined pair's output takes tuser/tlast from input a;
 *   - the configuration (mode, front bit) is the one sampled with a's SOF beat;
 *   - stat_sat: a colour add clipped (volume mode only); stat_sync_err: a joined
 *     pair's tuser or tlast disagreed. Both sticky until reset.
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
    int user; /* tuser: start of frame */
    int last; /* tlast: end of line */
} sf_chip_beat;

/* The chip's control state, as the RTL holds it. */
typedef struct sf_chip_state {
    sf_chip_cfg cfg;     /* W, ROUND of the instance */
    int in_frame[2];     /* input a / b has presented a SOF since reset */
    sf_mode mode;        /* configuration captured at the last SOF */
    int b_front;
    int sat, sync_err;   /* sticky status flags */
} sf_chip_state;

void sf_chip_reset(sf_chip_state *s, sf_chip_cfg cfg);

/* 1 when the chip drops beat `b` offered at the head of input `in` (0 = a, 1 = b):
 * that input has not yet seen a SOF and `b` is not one. */
int sf_chip_drops(const sf_chip_state *s, int in, const sf_chip_beat *b);

/* Join the heads of both inputs (neither dropped). cfg_zmode/cfg_b_front are the
 * configuration inputs as sampled with this beat; they are captured only when a
 * carries tuser=1. */
void sf_chip_join(sf_chip_state *s, const sf_chip_beat *a, const sf_chip_beat *b, int cfg_zmode,
                  int cfg_b_front, sf_chip_beat *out);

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
    int rst, cfg_zmode, cfg_b_front;
    sf_chip_beat a, b;   /* s_axis_a/b tdata, tuser, tlast */
    int a_valid, b_valid; /* s_axis_a/b tvalid */
    int m_ready;          /* m_axis_tready */
} sf_chip_in;

/* The chip's output ports in one cycle. m is meaningful only while m_valid. */
typedef struct sf_chip_out {
    int a_ready, b_ready; /* s_axis_a/b tready */
    int m_valid;
    sf_chip_beat m;
    int stat_sat, stat_sync_err;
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
    int pipe_stages, out_depth, cap;
    sf_chip_skid skid[2];
    int in_frame[2], occ, cfg_zmode, cfg_b_front, sat, sync_err;
    int sat_pending; /* sat_lanes_reg: the last stage's beat clipped, flag set next edge */
    sf_chip_stage pipe[SF_CHIP_CYC_MAX]; /* [0] = S0 ... [pipe_stages-1] = FIFO write */
    sf_chip_beat fifo[SF_CHIP_CYC_MAX];
    int fifo_head, fifo_count;
    int m_valid;
    sf_chip_beat m;
} sf_chip_cyc;

/* A chip with parameters W, ROUND (cfg), MUL_LEVELS, OUT_DEPTH (0 = the default),
 * in its power-up state (control registers zero, as their initial values in the RTL). */
int sf_chip_cyc_init(sf_chip_cyc *c, sf_chip_cfg cfg, int mul_levels, int out_depth, sf_err *err);
/* The outputs in a cycle with inputs `in` (they depend on rst combinationally). */
void sf_chip_cyc_eval(const sf_chip_cyc *c, const sf_chip_in *in, sf_chip_out *out);
/* The rising clock edge at the end of that cycle. */
void sf_chip_cyc_step(sf_chip_cyc *c, const sf_chip_in *in);

#endif
