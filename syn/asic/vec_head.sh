#!/usr/bin/env bash
# vec_head.sh SRC DST N — the first N cycles of the chip vector set SRC as a set of its
# own in DST (docs/vectors.md): in.hex and exp.hex cut after N lines, meta.txt with
# CYCLES N and BEATS_OUT the output handshakes of those lines (m_axis_tvalid expected 1
# and m_axis_tready driven 1). The fast gate-level check (test-asic-gates) replays such
# a head of a full set.
set -euo pipefail
[[ $# -eq 3 ]] || { echo "usage: vec_head.sh SRC DST N" >&2; exit 2; }
src=$1 dst=$2 n=$3
[[ -f $src/meta.txt ]] || { echo "vec_head.sh: $src: no meta.txt" >&2; exit 1; }
grep -q '^KIND chip' "$src/meta.txt" || { echo "vec_head.sh: $src: not a chip set" >&2; exit 1; }
# the fields this cut relies on: m_axis_tready the 6th IN field, m_axis_tvalid the 3rd OUT one
grep -q '^IN rst:1 s_axis_a_tvalid:1 s_axis_a_tlast:1 s_axis_b_tvalid:1 s_axis_b_tlast:1 m_axis_tready:1 ' "$src/meta.txt" &&
  grep -q '^OUT s_axis_a_tready:1 s_axis_b_tready:1 m_axis_tvalid:1 ' "$src/meta.txt" ||
  { echo "vec_head.sh: $src: unexpected field order in meta.txt" >&2; exit 1; }
mkdir -p "$dst"
head1() { awk -v n="$n" '/^\/\// { print; next } ++k <= n' "$1"; }
head1 "$src/in.hex" >"$dst/in.hex"
head1 "$src/exp.hex" >"$dst/exp.hex"
have=$(grep -vc '^//' "$dst/in.hex")
[[ $have == "$n" ]] || { echo "vec_head.sh: $src has $have cycles, fewer than $n" >&2; exit 1; }
beats=$(paste -d' ' <(grep -v '^//' "$dst/in.hex") <(grep -v '^//' "$dst/exp.hex") |
  awk '{ if (substr($1, 6, 1) == "1" && substr($2, 3, 1) == "1") b++ } END { print b + 0 }')
sed -e "s/^CYCLES .*/CYCLES $n/" -e "s/^BEATS_OUT .*/BEATS_OUT $beats/" "$src/meta.txt" >"$dst/meta.txt"
