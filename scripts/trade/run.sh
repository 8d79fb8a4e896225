#!/usr/bin/env bash
# run.sh [SCENE...] — `make trade`: the whole speed-for-accuracy study. For each scene
# (default: the built-in scene, the CT head and the iron protein — one synthetic and two
# real volumes), `semiframe trade` measures every knob against the ground truth and
# scripts/trade/levels.sh times the modelling levels; the synthesis results of the
# chip for every W x ROUND are brought up to date (generic Yosys runs, via make); then
# scripts/trade/report.sh writes docs/trade.md and docs/trade/*.png.
# Environment: REPS (timed renders per point, 3), TRADE_SETS (extra "--set S.K=V"
# words for every scene, e.g. to shrink images), LEVEL_SIZE (128), TRADE_SYNTH
# (1: run the generic synthesis for missing W x ROUND points, default 1), BUILD,
# SHARED_DATA. Run from the repository root (the Makefile does).
set -euo pipefail
BUILD=${BUILD:-build}
# the drift figures of the W justification come from the tree extremes test
${MAKE:-make} --no-print-directory -s "$BUILD/tests/test_extremes_tree" >&2
export BUILD REPS=${REPS:-3} SHARED_DATA=${SHARED_DATA:-../shared/data}
here=$(cd "$(dirname "$0")" && pwd)
scenes=("$@")
((${#scenes[@]})) || scenes=(default scenes/ct_head.ini scenes/iron_protein.ini)
export TRADE_LOAD="$(cut -d' ' -f1-3 /proc/loadavg)"
mkdir -p "$BUILD/trade"
printf 'TRADE_LOAD="%s"\nREPS=%s\n' "$TRADE_LOAD" "$REPS" >"$BUILD/trade/run.env"  # report.sh reads it on a rerun
read -r -a sets <<<"${TRADE_SETS:-}"
dirs=()
for s in "${scenes[@]}"; do
  if [[ $s == default ]]; then src=(--default); name=default
  else src=("$s"); name=$(basename "$s" .ini); fi
  out=$BUILD/trade/$name
  echo "trade: $name -> $out" >&2
  nice "$BUILD/bin/semiframe-trade" "${src[@]}" "${sets[@]}" --reps "$REPS" --out "$out" ${PROGRESS:+--progress}
  "$here/levels.sh" "$s" "$out" >/dev/null
  dirs+=("$out")
done
if [[ ${TRADE_SYNTH:-1} == 1 ]]; then
  targets=()
  for w in 8 10 12 16 24; do for r in 0 1; do targets+=("$BUILD/synth/generic-W$w-R$r.txt"); done; done
  nice ${MAKE:-make} --no-print-directory -s "${targets[@]}" >&2 || echo "trade: generic synthesis failed; the cost table has gaps" >&2
fi
"$here/report.sh" docs/trade.md docs/trade "${dirs[@]}"
