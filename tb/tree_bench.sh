#!/usr/bin/env bash
# tree_bench.sh — `make bench-tree`: how fast Verilator simulates the chip tree.
#
# For 8 leaves (2x2x2) and 64 leaves (4x4x4) at 1024x1024 pixels, W=16: the Verilator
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
# FLOOR (unset: the chip of rtl/; "minimal": tb/floor/minimal, the least chip with the
# same results and a registered ready; "comb": tb/floor/comb, the same without the skids,
# i.e. a combinational ready; "null": tb/floor/null, a register per chip, whose beats
# mismatch by design, so that for it mismatches are counted but not an error).
set -euo pipefail
BUILD=${BUILD:-build}
REPEATS=${REPEATS:-3}
SIZE=${SIZE:-1024x1024}
GRIDS=${GRIDS:-2x2x2 4x4x4}
MUL_LEVELS=${MUL_LEVELS:-1}
MUL_DSP=${MUL_DSP:-0}
FLOOR=${FLOOR:-}
floor=()
case $FLOOR in
  '') ;;
  null|minimal|comb) floor=(--rtl "tb/floor/$FLOOR" --tag "floor-$FLOOR") ;;
  *) echo "tree_bench: FLOOR=$FLOOR: expected minimal, comb or null" >&2; exit 2 ;;
esac

median() { sort -g | awk '{a[NR]=$1} END {print (NR%2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
field() { awk -v k="$2" '{for (i = 1; i < NF; i++) if ($i == k) {print $(i + 1); exit}}' <<<"$1"; }

printf '%-8s %6s %5s %9s %11s %12s %9s %9s %12s %9s\n' grid leaves chips "build s" "root px/s" "chip-px/s" "s/frame" \
  "cpu px/s" "cpu s/frame" "model s"
for g in $GRIDS; do
  mkdir -p "$BUILD/tree"
  bin=$(tb/tree_build.sh --grid "$g" --opt fast --mul-levels "$MUL_LEVELS" --mul-dsp "$MUL_DSP" "${floor[@]}" 2>"$BUILD/tree/bench-build.err") ||
    { cat "$BUILD/tree/bench-build.err" >&2; exit 1; }
  dir=$(dirname "$bin")
  bsec=$(cat "$dir/build_seconds" 2>/dev/null || echo "?")
  grep -q "built" "$BUILD/tree/bench-build.err" || bsec="$bsec*"
  sims=() cpus=() models=() line=
  for ((r = 0; r < REPEATS; r++)); do
    if [[ $FLOOR == null ]]; then
      line=$("$bin" --random "$SIZE" --no-stall --seed $((r + 1)) --quiet --print-pixels 0) || true
    else
      line=$("$bin" --random "$SIZE" --no-stall --seed $((r + 1)) --quiet)
    fi
    [[ $(field "$line" mismatches) == 0 || $FLOOR == null ]] || { echo "tree_bench: mismatch: $line" >&2; exit 1; }
    sims+=("$(field "$line" sim_ms)")
    cpus+=("$(field "$line" sim_cpu_ms)")
    models+=("$(field "$line" model_ms)")
  done
  sim=$(printf '%s\n' "${sims[@]}" | median)
  cpu=$(printf '%s\n' "${cpus[@]}" | median)
  model=$(printf '%s\n' "${models[@]}" | median)
  px=$(field "$line" pixels) chips=$(field "$line" chips) leaves=$(field "$line" leaves)
  awk -v g="$g" -v l="$leaves" -v c="$chips" -v b="$bsec" -v px="$px" -v ms="$sim" -v cm="$cpu" -v mm="$model" 'BEGIN {
    pps = px / (ms / 1000); cps = px / (cm / 1000); f = 1024 * 1024
    printf "%-8s %6d %5d %9s %11.0f %12.0f %9.3f %9.0f %12.3f %9.3f\n", g, l, c, b, pps, pps * c, f / pps, cps, f / cps, mm / 1000 }'
done
echo "(median of $REPEATS runs, $SIZE, W=16, MUL_LEVELS=$MUL_LEVELS, MUL_DSP=$MUL_DSP${FLOOR:+, FLOOR=$FLOOR}, no stalls; * = build time of the cached"
echo " build, not redone; $(nproc) cores, load average $(cut -d' ' -f1 /proc/loadavg))"
