#!/usr/bin/env bash
# gtkw_check.sh [--gtkwave-only] SAVEFILE [PNG] — check a GTKWave save file against the dump it names:
#   1. every signal it references (a trace, or a bus a lane is built from) is in the
#      dump's own variable list (read with fst2vcd for an FST);
#   2. GTKWave, run headless (xvfb-run), displays every trace: it silently leaves out
#      a trace whose signal is missing, so the traces it lists (scripts/gtkw_traces.tcl)
#      are compared one by one with the save file's.
# --gtkwave-only skips check 1 (to show that check 2 fails on its own).
# With PNG, also writes a screenshot of the window. Prints one line; exit 0 when every
# trace resolved, 1 when one did not (naming it), 2 when GTKWave could not run.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
only_gtkwave=0
[[ ${1:-} == --gtkwave-only ]] && { only_gtkwave=1; shift; }
case ${1:-} in
  -h|--help) sed -n '2,/^set -uo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
  '') echo "gtkw_check.sh: usage: gtkw_check.sh [--gtkwave-only] SAVEFILE [PNG]" >&2; exit 2 ;;
esac
save=$1 png=${2:-}
[[ -r $save ]] || { echo "gtkw_check.sh: $save: cannot read" >&2; exit 2; }
for t in gtkwave xvfb-run; do
  command -v "$t" >/dev/null || { echo "gtkw_check.sh: $t not found (make deps-waves installs it)" >&2; exit 2; }
done
[[ -n $png ]] && png=$(cd "$(dirname "$png")" && pwd)/$(basename "$png")
# The save file's traces as GTKWave names them on screen: the last component of a
# signal ("TOP.a.b_x[3:0]" -> "b_x[3:0]"), an alias as given, a group label as is.
expect() {
  awk '/^\[/ || /^@/ || /^\*/ {next}
       /^-/ {print substr($0, 2); next}
       /^#\{/ {s=$0; sub(/^#\{/, "", s); sub(/\}.*/, "", s); n=split(s, p, "."); print p[n]; next}
       {n=split($1, p, "."); print p[n]}' "$1"
}
dump=$(sed -n 's/^\[dumpfile\] "\(.*\)"$/\1/p' "$save")
[[ -r $dump ]] || { echo "gtkw_check.sh: $save: its dump '$dump' cannot be read" >&2; exit 2; }
vars=$(mktemp) && trap 'rm -f "$vars"' EXIT
# the dump's signals as GTKWave names them: scope.scope.name[range]
case $dump in
  *.fst) fst2vcd -f "$dump" 2>/dev/null ;;
  *) cat "$dump" ;;
esac | awk '$1=="$scope"{s[++d]=$3} $1=="$upscope"{d--}
            $1=="$var"{p=s[1]; for(i=2;i<=d;i++) p=p"."s[i]; n=$5; if ($6 ~ /^\[/) n=n$6; print p"."n}
            $1=="$enddefinitions"{exit}' | sort -u >"$vars"
refs() {
  awk '/^\[/ || /^@/ || /^\*/ || /^-/ {next}
       /^#\{/ {for (i = 2; i <= NF; i++) {t=$i; sub(/^\([0-9]+\)/, "", t); print t}; next}
       {print $1}' "$1" | sort -u
}
absent=$(comm -23 <(refs "$save") "$vars" | paste -sd' ')
if [[ -n $absent ]] && ((!only_gtkwave)); then
  echo "$save: signals not in the dump $dump: $absent"
  exit 1
fi
got=$(SF_GRAB=$png timeout 120 xvfb-run -a -s "-screen 0 1440x1000x24" gtkwave -S "$here/gtkw_traces.tcl" "$save" 2>&1)
rc=$?
if ((rc != 0)) || ! grep -q '^window ' <<<"$got"; then
  echo "gtkw_check.sh: $save: GTKWave failed (exit $rc): $(grep -i -m1 'error\|cannot' <<<"$got")" >&2
  exit 2
fi
shown=$(sed -n 's/^trace //p' <<<"$got")
want=$(expect "$save")
missing=$(diff <(echo "$want") <(echo "$shown") | sed -n 's/^< //p' | paste -sd' ')
nw=$(grep -c . <<<"$want") ns=$(grep -c . <<<"$shown")
win=$(sed -n 's/^window //p' <<<"$got")
if [[ -n $missing ]] || ((nw != ns)); then
  echo "$save: $ns of $nw traces resolved; not in the dump: ${missing:-?}"
  exit 1
fi
echo "$save: all $nw traces resolved, window $win${png:+, screenshot $png}"
