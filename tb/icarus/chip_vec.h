/* chip_vec.h — writing cycle-by-cycle test vectors for one chip (docs/vectors.md).
 *
 * A vector set is a directory: in.hex (every input port, one cycle a line),
 * exp.hex (every output port as the chip must drive it that cycle, 'x' where it is
 * undefined) and meta.txt (parameters, cycle count, and the IN / OUT lists of the
 * lines' fields: vectors/sf_vec.h, sf_vec_chip_ports). The expected outputs come from
 * the cycle-accurate C model (cmodel/sf_chip.h, sf_chip_cyc), so a writer only supplies
 * the inputs, cycle by cycle: chip_vec_cycle() returns the outputs of that cycle, which
 * a source needs to know whether its beat was taken. tb/icarus/chip_vecgen.c is one
 * driver (directed + random scenario, or two stream files); others (make vectors)
 * reuse this writer.
 */
#ifndef CHIP_VEC_H
#define CHIP_VEC_H

#include <stdio.h>

#include "sf_chip.h"
#include "sf_err.h"
#include "sf_vec.h"

typedef struct chip_vec {
    sf_chip_cyc cm;
    int w, round, mul_levels, out_depth, tag_w, pass_w;
    uint64_t tumask;  /* the tuser bits of the chip: 3 + TAG_W + PASS_W */
    sf_vec_port pin[16], pout[16];
    int nin, nout;
    FILE *fin, *fexp;
    char dir[3072];
    long cycles, checked_lines;
    long offers;      /* exp.hex lines expecting m_tvalid = 1 so far */
    long beats_out;   /* output handshakes (m_tvalid and m_tready) so far: meta.txt's BEATS_OUT */
    int reset_seen;   /* a reset edge has happened: the status flags are defined */
    long flip_beat;   /* canary: flip m_tdata bit 0 of the line with this offer count (-1: none) */
} chip_vec;

/* Create dir (if needed) and its in.hex / exp.hex for a chip with these parameters
 * (W, ROUND, MUL_LEVELS, OUT_DEPTH, TAG_W, PASS_W; 3 + TAG_W + PASS_W <= 64). */
int chip_vec_open(chip_vec *v, const char *dir, int w, int round, int mul_levels, int out_depth, int tag_w,
                  int pass_w, sf_err *err);

/* One cycle: write `in` (tuser bits above the chip's 3 + TAG_W + PASS_W are not written;
 * x_a_lane0: write input a's lane R low nibble as 'x', an X-injection canary), compute and write the expected outputs into *out, advance the
 * model past the clock edge. */
int chip_vec_cycle(chip_vec *v, const sf_chip_in *in, int x_a_lane0, sf_chip_out *out, sf_err *err);

/* Write meta.txt and close the files. */
int chip_vec_close(chip_vec *v, sf_err *err);

#endif
