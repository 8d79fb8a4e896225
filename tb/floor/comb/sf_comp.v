/*
 * tb/floor/comb/sf_comp.v — the straightforward chip, for `CHIPS=comb make bench-tree`
 * only (docs/tree.md, "Performance").
 *
 * Language: Verilog-2005.
 *
 * tb/floor/minimal/sf_comp.v without its input skids: the join reads the inputs
 * directly and s_axis_*_tready is combinational (the join fires when both inputs are
 * valid and the output register is free or being read), so a stall at the root
 * reaches every leaf in the same clock through the whole tree. Same results, checked
 * beat by beat; latency 1. It breaks the tree's "registered ready at every node"
 * (Fmax would fall with depth): a reference point for what the skids cost in
 * simulation, not a candidate.
 *
 * The include is found through this directory on the include path (-I, as
 * tb/tree_build.sh --rtl and make lint-rtl give it).
 */

`define SF_FLOOR_NO_SKIDS
`include "../minimal/sf_comp.v"
`undef SF_FLOOR_NO_SKIDS
