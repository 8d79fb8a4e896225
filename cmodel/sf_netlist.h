/* sf_netlist.h — the compositing tree as hardware: the Verilog-2005 netlist of the chip
 * tree for a block grid (and keep-mask), one sf_comp instance per chip, named u_chip<c>
 * after its preorder chip number, with the topology of sf_kd_build, the one k-d
 * hierarchy function (docs/tree.md, "The RTL tree"); and the topology as text.
 *
 * A frame's configuration travels with it: a leaf's SOF beat carries the front bits of
 * the chips on its way to the root (sf_tree_leaf_path), the frame's mode and tag.
 *
 * The netlist is flat and explicit rather than a recursive generate: the topology of a
 * non-power-of-two or culled grid is irregular, and one source of truth (sf_kd.c) is
 * better than a second implementation of the split rule in Verilog.
 */
#ifndef SF_NETLIST_H
#define SF_NETLIST_H

#include <stdio.h>

#include "sf_kd.h"

typedef struct sf_netlist_opts {
    const char *module;  /* module name */
    int w, round, mul_levels, mul_dsp, tag_w; /* the parameters' defaults in the netlist */
    int checked;         /* 0 plain sf_comp chips; 1 sf_comp_checked; 2 the same without framing checks */
    const char *cmdline; /* the command that regenerates the file (its first comment) */
} sf_netlist_opts;

void sf_netlist_write(FILE *fp, const sf_kd *kd, const sf_netlist_opts *o);

/* The topology: grid, key, leaves (block, position, depth), chips (axis, split,
 * region, depth), the tag width and the leaves' tuser width, one line each. */
void sf_netlist_info(FILE *fp, const sf_kd *kd, const char *key, int tag_w);

#endif
