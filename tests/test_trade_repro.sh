#!/usr/bin/env bash
# test_trade_repro.sh — the trade study's figures reproduce: `semiframe trade` run twice
# on the same small scene gives identical tables once the timing columns are blanked,
# and a run with one knob changed (the scene's step) does not (so the comparison can
# fail). Prints PASS/FAIL lines for tests/run_all.sh. Small: a 24^3 volume into 24x24.
set -uo pipefail
BUILD=${BUILD:-build}
bin=${TRADE_BIN:-$BUILD/bin/semiframe-trade}
out=$BUILD/trade/repro
rm -rf "$out"
small=(--default --set "volume.size=24 24 24" --set image.width=24 --set image.height=24 --reps 1)
# timing columns per table (1-based), blanked before comparing
declare -A timecols=([renderer.tsv]="4 10" [chip.tsv]="9" [blocks.tsv]="4 5 6 14")
strip() { awk -F'\t' -v c="${timecols[$(basename "$1")]}" 'BEGIN { OFS = "\t"; n = split(c, k, " ") }
  { for (i = 1; i <= n; i++) $k[i] = "-"; print }' "$1"; }
mkdir -p "$out"
fail=0
for r in a b; do
  if ! "$bin" "${small[@]}" --out "$out/$r" --only renderer,chip,blocks >/dev/null 2>"$out/$r.err"; then
    echo "FAIL trade_repro_run: run $r failed: $(tail -n1 "$out/$r.err")"; exit 1
  fi
done
"$bin" "${small[@]}" --set render.step=1 --out "$out/c" --only renderer,chip,blocks >/dev/null 2>"$out/c.err" ||
  { echo "FAIL trade_repro_run: run c failed: $(tail -n1 "$out/c.err")"; exit 1; }
for t in renderer.tsv chip.tsv blocks.tsv; do
  rows=$(($(wc -l <"$out/a/$t") - 1))
  if diff <(strip "$out/a/$t") <(strip "$out/b/$t") >/dev/null; then
    echo "PASS trade_repro_$t: two runs agree on every figure ($rows rows, timings excluded)"
  else
    echo "FAIL trade_repro_$t: two runs of the same scene differ: $(diff <(strip "$out/a/$t") <(strip "$out/b/$t") | head -n 3 | tr '\n' ' ')"
    fail=1
  fi
  if diff <(strip "$out/a/$t") <(strip "$out/c/$t") >/dev/null; then
    echo "FAIL trade_repro_${t}_detects: a run with step 1 instead of 0.5 gives the same $t (the comparison cannot fail)"
    fail=1
  else
    echo "PASS trade_repro_${t}_detects: a run with step 1 instead of 0.5 differs (the comparison can fail)"
  fi
done
exit $fail
