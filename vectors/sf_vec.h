/* sf_vec.h — vector sets: their port lists, reading and checking them
 * (docs/vectors.md).
 *
 * A vector set is a directory: meta.txt (KEY VALUE lines, each key once), in.hex (every
 * input port, one clock cycle a line) and exp.hex (every output port as it must be
 * that cycle, 'x' = don't care). meta.txt describes the lines itself: its IN and OUT
 * keys list the fields of in.hex and exp.hex, in order, as NAME:WIDTH. A field of width
 * 1 is one digit (0, 1 or x); a wider one is ceil(WIDTH/4) hex digits (0-9, a-f, x),
 * most significant first, the unused top bits 0. Consecutive 1-bit fields stand
 * together; every other pair of neighbours is separated by '_'. '//' comment lines only
 * before the first vector line. Two kinds (KIND):
 *   chip (tb/icarus/chip_vec.c): W ROUND MUL_LEVELS OUT_DEPTH TAG_W PASS_W CYCLES
 *     BEATS_OUT IN OUT; the fields are sf_comp's ports (sf_vec_chip_ports);
 *   tree (tb/icarus/treevec.c): W ROUND N NC GRID KEEP TAG_W LEAF_TU CYCLES BEATS_OUT
 *     IN OUT (N leaves, NC chips); the fields are the generated sf_tree netlist's ports,
 *     NAME[i] being leaf i's (or chip i's) part of a per-leaf (per-chip) port
 *     (sf_vec_tree_ports).
 * The IN and OUT lists must name exactly the ports of the kind, each once, with its
 * width; the writers use the order of sf_vec_chip_ports / sf_vec_tree_ports, which the
 * replay benches require. BEATS_OUT is the number of output handshakes: lines whose
 * exp.hex m_axis_tvalid is 1 and whose in.hex m_axis_tready is 1. The replayers
 * (Icarus benches reading the .hex files with $readmemh) cannot say what is wrong with
 * a malformed file; this reader can: every rule breaks with one line naming the file
 * (and line) and the problem.
 */
#ifndef SF_VEC_H
#define SF_VEC_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "sf_err.h"

#define SF_VEC_MAX_CYCLES 100000000L
#define SF_VEC_MAX_LEAVES 4096
#define SF_VEC_MAX_WIDTH 128 /* widest field (tree tdata of a leaf: 4W <= 96) */
#define SF_VEC_MAX_PS 1000000000L /* longest tester period: 1 ms */

/* A set's tester timing, every cycle the same (meta.txt PERIOD_PS, CLK_RISE_PS,
 * DRIVE_PS, STROBE_PS; docs/vectors.md, "Tester timing"): a cycle starts with the
 * inputs driven at drive_ps, the outputs are strobed at strobe_ps, the clock rises at
 * clk_rise_ps and falls at the end of the period; 0 <= drive < strobe < clk_rise < period.
 * Outputs change after the rising edge (clock-to-out), so they are stable from
 * clk_rise - period + tco_max to clk_rise + tco_min; inputs hold from drive until the
 * next drive: setup clk_rise - drive, hold period - clk_rise + drive. */
typedef struct sf_vec_timing {
    long period_ps, clk_rise_ps, drive_ps, strobe_ps;
} sf_vec_timing;

/* The writers' timing: a 10 MHz tester cycle, clock rising at 50 ns, inputs driven at 0,
 * outputs strobed at 40 ns (docs/vectors.md derives it from the chip's STA). */
extern const sf_vec_timing SF_VEC_TIMING_DEFAULT;

typedef struct sf_vec_info {
    int tree;       /* 0 = chip set, 1 = tree set */
    int w, round;
    int tag_w;
    int mul_levels, out_depth, pass_w; /* chip sets */
    int n, nc, leaf_tu;                /* tree sets: leaves, chips, tuser bits a leaf */
    int in_fields, out_fields;         /* fields of an in.hex / exp.hex line */
    long cycles;    /* vector lines in each .hex file = meta.txt's CYCLES */
    long beats_out; /* output handshakes = meta.txt's BEATS_OUT */
    long dont_care; /* 'x' digits in exp.hex (not compared) */
    long x_inputs;  /* 'x' digits in in.hex (X driven into the design) */
    sf_vec_timing timing;
} sf_vec_info;

/* One field of a vector line: a port (or a leaf's / chip's part of one) and its bits. */
typedef struct sf_vec_port {
    char name[40];
    int width;
} sf_vec_port;

/* The fields of a chip set's in.hex (out = 0) or exp.hex (out = 1) line, in order, for
 * sf_comp with W, TAG_W, PASS_W; p may be NULL to count them. Returns the count. */
int sf_vec_chip_ports(int out, int w, int tag_w, int pass_w, sf_vec_port *p);
/* The same for a tree of n leaves and nc chips (leaf tuser leaf_tu bits, root tuser
 * 3 + tag_w bits). */
int sf_vec_tree_ports(int out, int w, int n, int nc, int tag_w, int leaf_tu, sf_vec_port *p);

/* The set's in.hex (out = 0) or exp.hex (out = 1) fields, allocated into *p (free it);
 * returns how many, or -1 when out of memory. */
int sf_vec_fields(const sf_vec_info *v, int out, sf_vec_port **p);

/* meta.txt's four timing lines. */
void sf_vec_write_timing(FILE *f, const sf_vec_timing *t);

/* The bits of a checked vector line (s: its characters, fields p[0..nf-1]) as characters
 * '0', '1', 'x', every field most significant bit first, one after another (no
 * separators; the unused top bits of a hex digit left out): sum of the widths in all. */
void sf_vec_line_bits(const char *s, const sf_vec_port *p, int nf, char *bits);

/* The inverse: a vector line (and "\n") from such bits. Returns -1, or the index of the
 * first field where one hex digit would hold both 'x' and 0/1 bits (nothing sensible
 * is then written for it). */
int sf_vec_bits_line(FILE *f, const sf_vec_port *p, int nf, const char *bits);

/* "KEY name:width name:width ...\n" (KEY = "IN" or "OUT"). */
void sf_vec_write_list(FILE *f, const char *key, const sf_vec_port *p, int n);

/* One field's value for sf_vec_put_line: bits v[0] (0..63), v[1] (64..127); xd: digit d
 * (from the least significant, 0) is written 'x' when bit d is set (~0u: all). */
typedef struct sf_vec_val {
    uint64_t v[2];
    uint32_t xd;
} sf_vec_val;

/* A vector line of these fields ('_' where the format puts one) and "\n". */
void sf_vec_put_line(FILE *f, const sf_vec_port *p, int n, const sf_vec_val *val);

/* tdata of a pixel (4 lanes of w bits, lane 0 lowest) as a field value. */
sf_vec_val sf_vec_tdata(const uint32_t px[4], int w);

/* Check a vector set given as its three files' bytes; dir names the set in messages
 * ("<dir>/in.hex:12: ..."). 0 and *info filled, or -1 with the message in err. */
int sf_vec_parse(const char *dir, const char *meta, size_t meta_len, const char *in, size_t in_len,
                 const char *exp, size_t exp_len, sf_vec_info *info, sf_err *err);

/* Check meta.txt alone (its keys, ranges, timing and field lists) and fill *info from
 * it (cycles and beats_out as meta.txt states them; dont_care and x_inputs 0). */
int sf_vec_parse_meta(const char *dir, const char *meta, size_t meta_len, sf_vec_info *info, sf_err *err);

/* Read dir/meta.txt, dir/in.hex and dir/exp.hex and check them (sf_vec_parse). */
int sf_vec_read(const char *dir, sf_vec_info *info, sf_err *err);

/* A checked set held in memory, for reading it cycle by cycle (fault simulation,
 * replays in C). The reader above is the one source of the format: sf_vec_load checks
 * the set exactly as sf_vec_read does, then keeps the fields and the lines. */
typedef struct sf_vec_set {
    sf_vec_info info;
    sf_vec_port *field[2];  /* in.hex (0) and exp.hex (1) fields, in order */
    int nfield[2];          /* info.in_fields, info.out_fields */
    unsigned char *buf[3];  /* meta.txt, in.hex, exp.hex */
    const char **line[2];   /* line[f][c]: the first character of cycle c's line */
    size_t *col[2];         /* col[f][i]: the column of field i's first digit */
} sf_vec_set;

/* Read and check dir (as sf_vec_read); 0 and *s filled (sf_vec_free it), or -1 + err. */
int sf_vec_load(const char *dir, sf_vec_set *s, sf_err *err);
void sf_vec_free(sf_vec_set *s);

/* The fields of cycle c (0 <= c < info.cycles) of in.hex (out = 0) or exp.hex (out = 1)
 * into val[0 .. nfield[out]-1]: bits in v[], and in xd bit d set when digit d (from the
 * least significant) is 'x'. */
void sf_vec_get(const sf_vec_set *s, int out, long c, sf_vec_val *val);
/* Field index of a port name in in.hex (out = 0) or exp.hex (out = 1), -1 if none. */
int sf_vec_field(const sf_vec_set *s, int out, const char *name);

#endif
