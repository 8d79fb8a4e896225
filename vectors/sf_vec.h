/* sf_vec.h — reading and checking a vector set (docs/vectors.md, "Files").
 *
 * A vector set is a directory: meta.txt (KEY VALUE lines, each key once), in.hex (every
 * input port, one clock cycle a line) and exp.hex (every output port as it must be
 * that cycle, 'x' = don't care): fields of one-bit digits (0, 1, x) and of hex digits
 * (0-9, a-f, x) separated by '_', '//' comment lines only before the first vector
 * line. Two kinds:
 *   chip (tb/icarus/chip_vec.c): meta W ROUND MUL_LEVELS OUT_DEPTH CYCLES BEATS_OUT;
 *     in.hex  10 bits _ a_tdata (W digits) _ b_tdata (W digits)
 *     exp.hex 7 bits _ m_tdata (W digits)
 *   tree (sim/treevec.c): meta W ROUND N NC GRID KEEP CYCLES BEATS_OUT (N leaves, NC
 *   chips);
 *     in.hex  6 bits _ NC bits _ 3N bits _ 1 bit (m_tready) _ s_axis_tdata (N*W digits)
 *     exp.hex N bits _ 5 bits (m_tvalid first) _ NC bits _ NC bits _ m_tdata (W digits)
 * BEATS_OUT is the number of output handshakes: cycles whose exp.hex line expects
 * m_tvalid = 1 and whose in.hex line has m_tready = 1. The replayers (Icarus benches
 * reading the .hex files with $readmemh) cannot say what is wrong with a malformed
 * file; this reader can: every rule breaks with one line naming the file (and line)
 * and the problem.
 */
#ifndef SF_VEC_H
#define SF_VEC_H

#include <stddef.h>

#include "sf_err.h"

#define SF_VEC_MAX_CYCLES 100000000L
#define SF_VEC_MAX_LEAVES 4096

typedef struct sf_vec_info {
    int tree;       /* 0 = chip set, 1 = tree set */
    int w, round;
    int mul_levels, out_depth; /* chip sets */
    int n, nc;                 /* tree sets: leaves, chips */
    long cycles;    /* vector lines in each .hex file = meta.txt's CYCLES */
    long beats_out; /* output handshakes = meta.txt's BEATS_OUT */
    long dont_care; /* 'x' digits in exp.hex (not compared) */
    long x_inputs;  /* 'x' digits in in.hex (X driven into the design) */
} sf_vec_info;

/* Check a vector set given as its three files' bytes; dir names the set in messages
 * ("<dir>/in.hex:12: ..."). 0 and *info filled, or -1 with the message in err. */
int sf_vec_parse(const char *dir, const char *meta, size_t meta_len, const char *in, size_t in_len,
                 const char *exp, size_t exp_len, sf_vec_info *info, sf_err *err);

/* Read dir/meta.txt, dir/in.hex and dir/exp.hex and check them (sf_vec_parse). */
int sf_vec_read(const char *dir, sf_vec_info *info, sf_err *err);

#endif
