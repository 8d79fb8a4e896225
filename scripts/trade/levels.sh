#!/usr/bin/env bash
# levels.sh SCENE OUTDIR — the "modelling level" row of the trade study for one scene:
# time per frame of the same scene (at LEVEL_SIZE x LEVEL_SIZE pixels, default 128) in
#   the float reference tree and the bit-exact C model   (semiframe trade --only levels)
#   Verilator RTL, through `semiframe sim --no-cull`       (median of REPS runs of the
#                                                          cached -O1 test build)
#   Icarus RTL, scripts/trade/icarus_run.sh               (one run; it is slow)
# and writes OUTDIR/levels_rtl.tsv: level, ms_per_frame, pixels, chips, mismatches, note.
# A level whose tools are missing gets a row saying so instead of a time.
set -euo pipefail
scene=${1:?usage: levels.sh SCENE OUTDIR}
out=${2:?usage: levels.sh SCENE OUTDIR}
BUILD=${BUILD:-build}
REPS=${REPS:-3}
size=${LEVEL_SIZE:-128}
here=$(cd "$(dirname "$0")" && pwd)
bin=$BUILD/bin
mkdir -p "$out"
src=(--default)
[[ $scene == default ]] || src=("$scene")
sets=(--set "image.width=$size" --set "image.height=$size")

nice "$bin/semiframe-trade" "${src[@]}" "${sets[@]}" --only levels --reps "$REPS" --out "$out/levels"
tsv=$out/levels_rtl.tsv
echo -e "level\tms_per_frame\tpixels\tchips\tmismatches\tnote" >"$tsv"

median() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else print (a[NR/2]+a[NR/2+1])/2}'; }
jget() { sed -n "s/^ *\"$2\": *\"\{0,1\}\([^\",]*\)\"\{0,1\},\{0,1\}$/\1/p" "$1" | head -n1; }

if command -v verilator >/dev/null 2>&1; then
  times=()
  for ((i = 0; i < REPS + 1; i++)); do   # the first run may build the tree (cached after)
    nice "$bin/semiframe-sim" "${src[@]}" "${sets[@]}" --no-cull --quiet --out "$out/sim" >/dev/null
    if ((i == 0)); then
      b0=$(jget "$out/sim/report.json" build_ms) c0=$(jget "$out/sim/report.json" build_cached)
    else
      times+=("$(jget "$out/sim/report.json" sim_ms)")
    fi
  done
  if [[ $c0 == true ]]; then bnote="Verilator build was cached"; else bnote="Verilator build $b0 ms (not included)"; fi
  ms=$(printf '%s\n' "${times[@]}" | median)
  r=$out/sim/report.json
  echo -e "Verilator RTL (tree harness, -O1 test build)\t$ms\t$(jget "$r" pixels)\t$(jget "$r" chips)\t$(jget "$r" mismatches)\t$bnote; $(jget "$r" cycles) cycles" >>"$tsv"
else
  echo -e "Verilator RTL\t-\t-\t-\t-\tverilator not installed" >>"$tsv"
fi

if command -v iverilog >/dev/null 2>&1; then
  nice "$bin/semiframe-trade" "${src[@]}" "${sets[@]}" --icarus "$out/icarus" >/dev/null
  line=$(nice "$here/icarus_run.sh" "$out/icarus") || true
  get() { sed -n "s/.*$1=\([0-9]*\).*/\1/p" <<<"$line"; }
  if [[ -n $(get icarus_ms) ]]; then
    echo -e "Icarus RTL (four-state, event-driven)\t$(get icarus_ms)\t$(get pixels)\t$(get chips)\t$(get mismatches)\t$(get cycles) cycles; compile not included" >>"$tsv"
  else
    echo -e "Icarus RTL\t-\t-\t-\t-\tthe bench failed: see $out/icarus/vvp.log" >>"$tsv"
  fi
else
  echo -e "Icarus RTL\t-\t-\t-\t-\ticarus not installed" >>"$tsv"
fi
cat "$tsv"
