#!/usr/bin/env bash
# signoff_parse.sh REPORT PERIOD_NS — key=value figures from the output of signoff.tcl
# (the sections between its "@@ name" lines). Fails naming the figure it cannot find.
set -euo pipefail
[[ $# -eq 2 ]] || { echo "usage: signoff_parse.sh REPORT PERIOD_NS" >&2; exit 2; }
rep=$1 period=$2
[[ -s $rep ]] || { echo "signoff_parse.sh: $rep: missing or empty" >&2; exit 1; }
grep -q '^@@ end' "$rep" || { echo "signoff_parse.sh: $rep: report incomplete (no '@@ end')" >&2; exit 1; }
if grep -q '^Error' "$rep"; then
  echo "signoff_parse.sh: $rep: OpenSTA reported: $(grep -m1 '^Error' "$rep")" >&2; exit 1
fi
# section NAME: the lines of one section
section() { awk -v s="@@ $1" '$0 == s { on = 1; next } /^@@ / { on = 0 } on' "$rep"; }
need() { [[ -n $2 ]] || { echo "signoff_parse.sh: $rep: no $1" >&2; exit 1; }; echo "$1=$2"; }
# path slack (full report) / endpoint columns (-format end): required actual slack
path_slack() { section "$1" | awk '/slack \((MET|VIOLATED)\)/ { print $1; exit }'; }
end_col() { section "$1" | awk -v c="$2" '/\((MET|VIOLATED)\)$/ { print $(NF - 4 + c); exit }'; }

wns=$(path_slack worst_setup)
need wns_ns "$wns"
need wns_reg2reg_ns "$(path_slack worst_reg2reg)"
need whs_reg2reg_ns "$(path_slack worst_hold_reg2reg)"
need whs_ns "$(path_slack worst_hold)"
need tns_ns "$(section summary | awk '$1 == "tns" { print $2 }')"
need fmax_mhz "$(awk -v p="$period" -v s="$wns" 'BEGIN { printf "%.1f", 1000 / (p - s) }')"
need endpoints "$(section endpoints_setup | grep -cE '\((MET|VIOLATED)\)$')"
need endpoints_violated "$(section endpoints_setup | grep -cE '\(VIOLATED\)$' || true)"
# the worst path's start and end
need worst_start "$(section worst_setup | awk '/^Startpoint:/ { print $2; exit }')"
need worst_end "$(section worst_setup | awk '/^Endpoint:/ { print $2; exit }')"
for g in rst s_axis_a_tdata s_axis_a_tvalid s_axis_a_tuser s_axis_a_tlast \
         s_axis_b_tdata s_axis_b_tvalid s_axis_b_tuser s_axis_b_tlast m_axis_tready; do
  s=$(end_col "in_setup $g" 3) h=$(end_col "in_hold $g" 3)
  need "pin_setup_ns.$g" "$(awk -v p="$period" -v s="$s" 'BEGIN { if (s != "") printf "%.3f", p - s }')"
  need "pin_hold_ns.$g" "$(awk -v s="$h" 'BEGIN { if (s != "") printf "%.3f", -s }')"
done
for g in m_axis_tdata m_axis_tvalid m_axis_tuser m_axis_tlast s_axis_a_tready s_axis_b_tready \
         stat_sat stat_sync_err stat_drop; do
  need "pin_cq_max_ns.$g" "$(end_col "out_max $g" 2)"
  need "pin_cq_min_ns.$g" "$(end_col "out_min $g" 2)"
done
lat_col() { section "$1" | awk '/INF/ && /\/CLK/ { print $(NF - 2); exit }'; }
lmax=$(lat_col clock_latency_max) lmin=$(lat_col clock_latency_min)
need clock_latency_max_ns "$lmax"
need clock_latency_min_ns "$lmin"
need clock_skew_ns "$(awk -v a="$lmax" -v b="$lmin" 'BEGIN { printf "%.3f", a - b }')"
need pin_rst_pd_max_ns "$(end_col rst_pd_max 2)"
need pin_rst_pd_min_ns "$(end_col rst_pd_min 2)"
