#!/usr/bin/env bash
# vec_flip.sh SRC_SET DST_SET N — the canary of a vector set: DST_SET (made anew) is SRC_SET
# with bit 0 of m_axis_tdata flipped on the line of the Nth output beat of exp.hex (a line
# whose m_axis_tvalid digit, the third of the first group, is 1: its tdata is compared);
# in.hex and meta.txt are copied. Prints the number of the line flipped. A replay of
# DST_SET must fail with exactly that mismatch (sim/vectors.sh, syn/asic/gate_sim.sh).
set -euo pipefail
[[ $# -eq 3 && $3 =~ ^[1-9][0-9]*$ ]] || { echo "usage: vec_flip.sh SRC_SET DST_SET N (N >= 1)" >&2; exit 2; }
src=$1 dst=$2 n=$3
for f in in.hex exp.hex meta.txt; do
  [[ -s $src/$f ]] || { echo "vec_flip.sh: $src/$f: missing or empty" >&2; exit 1; }
done
rm -rf "$dst" && mkdir -p "$dst" && cp "$src/in.hex" "$src/meta.txt" "$dst/"
# (exp.hex: fields joined by "_", the last field m_axis_tdata in hex)
awk -v want="$n" 'BEGIN { n = 0; line = 0 }
     /^\/\// { print; next }
     { k = split($0, f, "_"); if (substr(f[1], 3, 1) == "1" && ++n == want) {
         t = f[k]; last = substr(t, length(t), 1)
         v = index("0123456789abcdef", last) - 1; v = (v % 2) ? v - 1 : v + 1
         f[k] = substr(t, 1, length(t) - 1) substr("0123456789abcdef", v + 1, 1)
         $0 = f[1]; for (i = 2; i <= k; i++) $0 = $0 "_" f[i]; line = NR }
       print }
     END { if (!line) { print "vec_flip.sh: " FILENAME ": fewer than " want " output beats" > "/dev/stderr"; exit 1 }
           print line > "/dev/stderr" }' "$src/exp.hex" >"$dst/exp.hex" 2>"$dst/flipped_line" \
  || { cat "$dst/flipped_line" >&2; exit 1; }
cat "$dst/flipped_line"
