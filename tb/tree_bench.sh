#!/usr/bin/env bash
# tree_bench.sh — `make bench-tree`: how fast Verilator simulates the chip tree.
#
# For 8 leaves (2x2x2) and 64 leaves (4x4x4) at 1024x1024 pixels, the chip's default W and
# ROUND (or W=, ROUND=): the Verilator
# build time of the benchmark flavour (tb/tree_build.sh --opt fast: -O3, -march=native,
# one thread), then REPEATS full-rate runs (no stalls, random valid leaves, every beat
# still checked against the C model); prints the median simulated root pixels per
# second, chip-pixels per second and the seconds for one 1024x1024 frame, from wall
# time and from the process's CPU time (the figure that holds on a shared machine).
# The C model's own time (computing the expected root) is reported apart, not counted.
#
# Environment: REPEATS (default 3), SIZE (default 1024x1024), GRIDS (default
# "2x2x2 4x4x4"), MUL_LEVELS (default 1, the chip's default pipeline), MUL_DSP (default
# 0; 1 = the chip's x*y multiplier for hard-multiplier FPGAs, same bits and latency),
# CHIPS (default "rtl"): the chips to compare, in one run. "rtl" is the chip of rtl/;
# the others are the floor chips of tb/floor (docs/tree.md, "Performance"):
# "minimal", the least chip with the same results and a registered ready; "comb", the
# same without its skids, i.e. a combinational ready; "null", a register per chip, whose
# beats mismatch by design (for it mismatches are counted, not an error). With several
# chips the repeats are interleaved (run 1 of every chip, then run 2, ...), so that a
# change in the machine's load falls on all of them, and "x rtl" is each one's CPU time
# per frame over the rtl chip's on the same grid.
set -euo pipefail
. "$(dirname "$0")/../scripts/lib.sh"
REPEATS=${REPEATS:-3}
SIZE=${SIZE:-1024x1024}
GRIDS=${GRIDS:-2x2x2 4x4x4}
MUL_LEVELS=${MUL_LEVELS:-1}
MUL_DSP=${MUL_DSP:-0}
CHIPS=${CHIPS:-rtl}
W=${W:-$(chip_default W)} ROUND=${ROUND:-$(chip_default round)}
for c in $CHIPS; do
  case $c in
    rtl|minimal|comb|null) ;;
    *) echo "tree_bench: CHIPS: '$c': expected rtl, minimal, comb or null" >&2; exit 2 ;;
  esac
done

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
field() { awk -v k="$2" '{for (i = 1; i < NF; i++) if ($i == k) {print $(i + 1); exit}}' <<<"$1"; }

printf '%-8s %-8s %6s %5s %9s %11s %12s %9s %9s %12s %7s %9s\n' grid chip leaves chips "build s" "root px/s" "chip-px/s" \
  "s/frame" "cpu px/s" "cpu s/frame" "x rtl" "model s"
mkdir -p "$BUILD/tree"
for g in $GRIDS; do
  declare -A bin=() bsec=() sims=() cpus=() models=() line=()
  for c in $CHIPS; do
    extra=()
    [[ $c == rtl ]] || extra=(--rtl "tb/floor/$c" --tag "floor-$c")
    bin[$c]=$(tb/tree_build.sh --grid "$g" --w "$W" --round "$ROUND" --opt fast --mul-levels "$MUL_LEVELS" --mul-dsp "$MUL_DSP" "${extra[@]}" \
      2>"$BUILD/tree/bench-build.err") || { cat "$BUILD/tree/bench-build.err" >&2; exit 1; }
    b=$(cat "$(dirname "${bin[$c]}")/build_seconds" 2>/dev/null || echo "?")
    grep -q "built" "$BUILD/tree/bench-build.err" || b="$b*"
    bsec[$c]=$b
  done
  for ((r = 0; r < REPEATS; r++)); do
    for c in $CHIPS; do
      if [[ $c == null ]]; then
        l=$("${bin[$c]}" --random "$SIZE" --no-stall --seed $((r + 1)) --quiet --print-pixels 0) || true
      else
        l=$("${bin[$c]}" --random "$SIZE" --no-stall --seed $((r + 1)) --quiet)
      fi
      [[ $(field "$l" mismatches) == 0 || $c == null ]] || { echo "tree_bench: $c: mismatch: $l" >&2; exit 1; }
      sims[$c]+=" $(field "$l" sim_ms)"
      cpus[$c]+=" $(field "$l" sim_cpu_ms)"
      models[$c]+=" $(field "$l" model_ms)"
      line[$c]=$l
    done
  done
  ref=
  for c in $CHIPS; do
    sim=$(tr ' ' '\n' <<<"${sims[$c]}" | grep . | median)
    cpu=$(tr ' ' '\n' <<<"${cpus[$c]}" | grep . | median)
    model=$(tr ' ' '\n' <<<"${models[$c]}" | grep . | median)
    [[ $c == rtl ]] && ref=$cpu
    l=${line[$c]}
    px=$(field "$l" pixels) chips=$(field "$l" chips) leaves=$(field "$l" leaves)
    awk -v g="$g" -v n="$c" -v l="$leaves" -v c="$chips" -v b="${bsec[$c]}" -v px="$px" -v ms="$sim" -v cm="$cpu" \
      -v mm="$model" -v ref="$ref" 'BEGIN {
      pps = px / (ms / 1000); cps = px / (cm / 1000); f = 1024 * 1024
      rel = ref != "" ? sprintf("%.2f", cm / ref) : "-"
      printf "%-8s %-8s %6d %5d %9s %11.0f %12.0f %9.3f %9.0f %12.3f %7s %9.3f\n", g, n, l, c, b, pps, pps * c, f / pps, cps,
        f / cps, rel, mm / 1000 }'
  done
  unset bin bsec sims cpus models line
done
echo "(median of $REPEATS runs, $SIZE, W=$W ROUND=$ROUND, MUL_LEVELS=$MUL_LEVELS, MUL_DSP=$MUL_DSP, no stalls; * = build time of the cached"
echo " build, not redone; $(nproc) cores, load average $(cut -d' ' -f1 /proc/loadavg))"
