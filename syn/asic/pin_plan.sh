#!/usr/bin/env bash
# pin_plan.sh NETLIST — the chip's I/O pin plan as GrayWolf pad groups (qflow appends
# layout/TOP.cel2 to the placement's cell file): each stream on its own side of the die,
# its pins in a fixed order, so that the die (and the package pin-out of docs/chip.md)
# has every bus in bit order:
#   left    s_axis_a: tvalid tready tlast tuser[0..] tdata[0..63]
#   bottom  s_axis_b: the same
#   right   m_axis: the same, then stat_sat stat_sync_err stat_drop
#   top     clk rst
# Ports come from the synthesized netlist's declarations; a port this plan does not name
# stops it (the plan must be updated with the chip's interface).
set -euo pipefail
[[ $# -eq 1 && -s $1 ]] || { echo "usage: pin_plan.sh NETLIST" >&2; exit 2; }
awk '
  /^(input|output|inout) / { sub(/;.*/, ""); if ($2 ~ /^\[/) { split(substr($2, 2), r, ":"); w[$3] = r[1] + 1 } else w[$2] = 0 }
  function bits(p,    i) { if (!(p in w)) { print "pin_plan.sh: no port " p > "/dev/stderr"; bad = 1; return }
                           used[p] = 1
                           if (w[p] == 0) print "twpin_" p " fixed"
                           else for (i = 0; i < w[p]; i++) print "twpin_" p "[" i "] fixed" }
  function stream(pre) { bits(pre "tvalid"); bits(pre "tready"); bits(pre "tlast"); bits(pre "tuser"); bits(pre "tdata") }
  END {
    print "padgroup pins_a nopermute"; stream("s_axis_a_"); print "restrict side L"; print ""
    print "padgroup pins_b nopermute"; stream("s_axis_b_"); print "restrict side B"; print ""
    print "padgroup pins_m nopermute"; stream("m_axis_"); bits("stat_sat"); bits("stat_sync_err"); bits("stat_drop")
    print "restrict side R"; print ""
    print "padgroup pins_ctl nopermute"; bits("clk"); bits("rst"); print "restrict side T"
    for (p in w) if (!(p in used)) { print "pin_plan.sh: port " p " is in no group" > "/dev/stderr"; bad = 1 }
    exit bad
  }' "$1"
