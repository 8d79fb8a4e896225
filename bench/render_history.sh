#!/usr/bin/env bash
# render_history.sh REV [SCENE...] — `make bench-render-history`: the shipped scenes'
# renders (what `make sim` and `make render` run first) by this tree's `semiframe render`
# and by the one of commit REV, interleaved, REPS times each (5), and the median of
# each: the render's own wall ms (the figure the program prints) and the process's CPU
# seconds (user + system, all threads; it includes start-up and writing the files).
# REV is built once in a scratch worktree under BUILD/render-history/REV.
# Environment: BUILD (build), REPS (5), SHARED_DATA (../shared/data).
set -euo pipefail
rev=${1:?usage: render_history.sh REV [SCENE...]}
shift
BUILD=${BUILD:-build}
REPS=${REPS:-5}
export SHARED_DATA
SHARED_DATA=$(cd "${SHARED_DATA:-../shared/data}" && pwd)
scenes=("$@")
((${#scenes[@]})) || scenes=(default ct_head mr_head iron_protein)
top=$(pwd)
old=$top/$BUILD/render-history/$rev
if [[ ! -x $old/build/bin/semiframe-render ]]; then
  echo "render_history.sh: building semiframe render at $rev in $old" >&2
  rm -rf "$old"
  git worktree prune # a scratch worktree removed with build/ (make clean) is forgotten first
  git worktree add -q --detach "$old" "$rev"
  make -C "$old" --no-print-directory -s -j2 build/bin/semiframe-render >&2
fi
make --no-print-directory -s "$BUILD/bin/semiframe-render" >&2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# one RUN_DIR SCENE: "render_ms cpu_s" of one render
one() {
  local r
  r=$(cd "$1" && /usr/bin/time -f "cpu %U %S" build/bin/semiframe-render "scenes/$2.ini" --out "$out/$2" 2>&1) || {
    echo "render_history.sh: $1: semiframe render scenes/$2.ini failed: $r" >&2
    exit 1
  }
  awk '/ ms; wrote / { for (i = 1; i <= NF; i++) if ($(i + 1) == "ms;") ms = $i } /^cpu / { c = $2 + $3 }
       END { print ms, c }' <<<"$r"
}
# median of the numbers on stdin
median() { sort -g | awk '{ v[NR] = $1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

tsv=$out/times.tsv
for ((i = 1; i <= REPS; i++)); do
  echo "render_history.sh: repeat $i of $REPS" >&2
  for s in "${scenes[@]}"; do
    printf '%s\told\t%s\n' "$s" "$(one "$old" "$s" | tr ' ' '\t')" >>"$tsv"
    printf '%s\tnew\t%s\n' "$s" "$(one "$top" "$s" | tr ' ' '\t')" >>"$tsv"
  done
done
echo "| scene | render ms at $rev | render ms now | ratio | CPU s at $rev | CPU s now | ratio |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for s in "${scenes[@]}"; do
  mo=$(awk -F'\t' -v s="$s" '$1 == s && $2 == "old" { print $3 }' "$tsv" | median)
  mn=$(awk -F'\t' -v s="$s" '$1 == s && $2 == "new" { print $3 }' "$tsv" | median)
  co=$(awk -F'\t' -v s="$s" '$1 == s && $2 == "old" { print $4 }' "$tsv" | median)
  cn=$(awk -F'\t' -v s="$s" '$1 == s && $2 == "new" { print $4 }' "$tsv" | median)
  awk -v s="$s" -v mo="$mo" -v mn="$mn" -v co="$co" -v cn="$cn" \
    'BEGIN { printf "| %s | %.0f | %.0f | %.2f | %.2f | %.2f | %.2f |\n", s, mo, mn, mn / mo, co, cn, cn / co }'
done
