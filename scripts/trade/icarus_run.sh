#!/usr/bin/env bash
# icarus_run.sh DIR — run the chip tree under Icarus Verilog on the vectors that
# `semiframe trade --icarus DIR` wrote (leaves.hex, expected.hex, params.sh), compare the
# root beats with the C model's, and print one line "icarus_ms=<wall ms> cycles=<n>
# mismatches=<n>" (the line scripts/trade/levels.sh reads). Exit 1 on a mismatch.
# Needs: BUILD (default build), iverilog/vvp, build/bin/semiframe-treegen.
set -euo pipefail
dir=${1:?usage: icarus_run.sh DIR}
BUILD=${BUILD:-build}
here=$(cd "$(dirname "$0")" && pwd)
# shellcheck disable=SC1091
source "$dir/params.sh"
"$BUILD/bin/semiframe-treegen" --grid "$GRID" --w "$W" --round "$ROUND" --out "$dir/sf_tree.v"
iverilog -g2005 -o "$dir/tree.vvp" -s icarus_tree_tb \
  -P icarus_tree_tb.N="$N" -P icarus_tree_tb.NC="$NC" -P icarus_tree_tb.W="$W" \
  -P icarus_tree_tb.ROUND="$ROUND" -P icarus_tree_tb.WIDTH="$WIDTH" -P icarus_tree_tb.PIX="$PIX" \
  -P icarus_tree_tb.TAG_W="$TAG_W" -P icarus_tree_tb.LEAF_TU="$LEAF_TU" \
  -Irtl $(sed -e '/^#/d' -e 's|^|rtl/|' rtl/sf_comp.files) "$dir/sf_tree.v" "$here/icarus_tree_tb.v"
t0=$(date +%s%N)
log=$(vvp -n "$dir/tree.vvp" +leaves="$dir/leaves.hex" +out="$dir/root.hex" +sofuser="$SOF_USER")
t1=$(date +%s%N)
echo "$log" >"$dir/vvp.log"
cycles=$(sed -n 's/.* in \([0-9]*\) cycles.*/\1/p' <<<"$log")
if [[ -z $cycles ]]; then
  echo "icarus_run.sh: $dir: the bench did not finish: $log" >&2
  exit 1
fi
mism=$(diff <(tr 'A-F' 'a-f' <"$dir/root.hex") "$dir/expected.hex" | grep -c '^>' || true)
echo "icarus_ms=$(( (t1 - t0) / 1000000 )) cycles=$cycles mismatches=$mism pixels=$PIX chips=$NC"
((mism == 0))
