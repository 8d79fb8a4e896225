#!/usr/bin/env bash
# test_install.sh — the installed tool works from anywhere (docs/install.md):
#   make install DESTDIR=$tmp PREFIX=/usr, then, from an unrelated directory, with only
#   PATH and HOME set: `semiframe --version`; `semiframe sim` on the default scene and on
#   a scene file in another folder whose volume is named relative to it (0 mismatches,
#   outputs under the current directory, the tree built in ~/.cache); the shipped scenes
#   render from the installed sample volumes (and fail with them moved away); a scene printed
#   with --print-scene, saved elsewhere, reads back and renders the same image; a
#   program given a bad option exits 2 and one naming a missing scene exits 1.
set -uo pipefail
. "$(dirname "$0")/../scripts/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
make -s --no-print-directory install DESTDIR="$tmp/root" PREFIX=/usr >"$tmp/install.log" 2>&1 ||
  { fail install "make install failed: $(tail -3 "$tmp/install.log")"; finish; }
mkdir -p "$tmp/home" "$tmp/run" "$tmp/data/scenes" "$tmp/data/vol" "$tmp/other"
run() { (cd "$1" && shift && env -i PATH="$tmp/root/usr/bin:/usr/bin:/bin" HOME="$tmp/home" "$@"); }

v=$(run "$tmp/run" semiframe --version)
check version $([[ $v == "semiframe $(cat VERSION)" ]]; echo $?) "semiframe --version: '$v'"

run "$tmp/run" semiframe sim --default --set image.width=24 --set image.height=24 --quiet >"$tmp/d.log" 2>&1
rc=$?
m=$(sed -n 's/.*"mismatches": \([0-9]*\).*/\1/p' "$tmp/run/sim/out/default/report.json" 2>/dev/null)
check sim-default-anywhere $([[ $rc == 0 && $m == 0 && -f $tmp/run/sim/out/default/image.png ]]; echo $?) \
  "exit $rc, mismatches '$m', image under the current directory; tree cached in ~/.cache: $(ls "$tmp/home/.cache/semiframe/tree" 2>/dev/null | head -1)"

# a scene in another folder, its volume named relative to the scene file
run "$tmp/run" semiframe volume_info --synth marschner-lobb --size 24x24x24 --write-nrrd "$tmp/data/vol/ml.nrrd" >/dev/null 2>&1
cat >"$tmp/data/scenes/elsewhere.ini" <<'EOS'
[volume]
file = ../vol/ml.nrrd
[transfer]
color = 0 1 1 1
color = 1 1 0.5 0.2
alpha = 0 0
alpha = 0.5 0.6
alpha = 1 0
[image]
width = 24
height = 24
[blocks]
grid = 2 2 2
EOS
run "$tmp/run" semiframe sim "$tmp/data/scenes/elsewhere.ini" --quiet >"$tmp/e.log" 2>&1
rc=$?
m=$(sed -n 's/.*"mismatches": \([0-9]*\).*/\1/p' "$tmp/run/sim/out/elsewhere/report.json" 2>/dev/null)
check sim-scene-elsewhere $([[ $rc == 0 && $m == 0 ]]; echo $?) "exit $rc, mismatches '$m' ($(head -c 200 "$tmp/e.log"))"

# --print-scene: the printed scene reads back from another folder
run "$tmp/data/scenes" semiframe render elsewhere.ini --print-scene >"$tmp/other/printed.ini" 2>"$tmp/p.err"
run "$tmp/other" semiframe render printed.ini --out a >/dev/null 2>&1 &&
  run "$tmp/data/scenes" semiframe render elsewhere.ini --out "$tmp/other/b" >/dev/null 2>&1
check print-scene-reads-back $(cmp -s "$tmp/other/a/render.png" "$tmp/other/b/render.png"; echo $?) \
  "a printed scene saved in another folder renders the same image"

# the shipped scenes read the installed sample volumes (no SHARED_DATA, no source tree)
ok=0 n=0
for sc in ct_head mr_head iron_protein; do
  n=$((n + 1))
  run "$tmp/other" semiframe render "$tmp/root/usr/share/semiframe/scenes/$sc.ini" --set image.width=24 \
    --set image.height=24 --out "$tmp/other/$sc" >"$tmp/$sc.log" 2>&1 && [[ -s $tmp/other/$sc/render.png ]] && ok=$((ok + 1))
done
check installed-scenes-find-data $([[ $ok == "$n" ]]; echo $?) \
  "$ok of $n shipped scenes render from the installed share/semiframe/data ($(head -c 200 "$tmp/ct_head.log"))"
# ... and the check can fail: without the data folder the same scene does not render
mv "$tmp/root/usr/share/semiframe/data" "$tmp/root/usr/share/semiframe/data.away"
run "$tmp/other" semiframe render "$tmp/root/usr/share/semiframe/scenes/ct_head.ini" --set image.width=24 \
  --set image.height=24 --out "$tmp/other/nodata" >/dev/null 2>"$tmp/nodata.err"; rnd=$?
mv "$tmp/root/usr/share/semiframe/data.away" "$tmp/root/usr/share/semiframe/data"
check installed-scenes-canary $([[ $rnd == 1 ]] && grep -q "headsq.nrrd" "$tmp/nodata.err"; echo $?) \
  "with data/ moved away the installed ct_head scene fails (exit $rnd: $(cat "$tmp/nodata.err"))"

run "$tmp/run" semiframe sim --no-such-option >/dev/null 2>&1; r2=$?
run "$tmp/run" semiframe sim missing.ini >/dev/null 2>"$tmp/m.err"; r1=$?
check exit-codes $([[ $r2 == 2 && $r1 == 1 ]] && grep -q "^semiframe sim: missing.ini: " "$tmp/m.err"; echo $?) \
  "bad option exit $r2 (want 2), missing scene exit $r1 (want 1): $(cat "$tmp/m.err")"
finish
