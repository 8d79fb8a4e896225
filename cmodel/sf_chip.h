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
 */
#ifndef SF_CHIP_H
#define SF_CHIP_H

#include <stdint.h>

#include "sf_arith.h"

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

#endif
