#!/usr/bin/env bash
# cut_set.sh SRC DST N — the first N cycles of chip vector set SRC as set DST (meta.txt's
# CYCLES and BEATS_OUT recounted; the layout of docs/vectors.md: m_axis_tready is the
# sixth digit of an in.hex line, m_axis_tvalid the third of an exp.hex line). Checked
# with semiframe vec (VECCHECK, default build/bin/semiframe-vec).
set -euo pipefail
src=$1 dst=$2 n=$3
mkdir -p "$dst"
for f in in exp; do awk -v n="$n" '/^\/\// { print; next } ++k <= n' "$src/$f.hex" >"$dst/$f.hex"; done
c=$(grep -vc '^//' "$dst/in.hex")
b=$(paste -d' ' <(grep -v '^//' "$dst/in.hex") <(grep -v '^//' "$dst/exp.hex") |
    awk '{ if (substr($1, 6, 1) == "1" && substr($2, 3, 1) == "1") k++ } END { print k + 0 }')
grep -v -e '^CYCLES ' -e '^BEATS_OUT ' "$src/meta.txt" >"$dst/meta.txt"
printf 'CYCLES %d\nBEATS_OUT %d\n' "$c" "$b" >>"$dst/meta.txt"
"${VECCHECK:-build/bin/semiframe-vec}" --quiet "$dst"
