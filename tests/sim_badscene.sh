#!/usr/bin/env bash
# sim_badscene.sh — bad scene files make `semiframe render` and `semiframe sim`
# exit non-zero with one line naming the file, the line and the problem
# (target test-scene-errors). Every bad file is one edit of a good file, and the
# good file is shown to render (exit 0), so each check can tell good from bad.
set -uo pipefail
BIN=${BIN:-build/bin}
D=${OUT:-build/sim-test-bad}
rm -rf "$D"
mkdir -p "$D"
. "$(dirname "$0")/../scripts/lib.sh"

good() {
  cat <<'EOF'
[volume]
synthetic = shells
size = 16 16 16
[transfer]
color = 0 1 0.5 0.2
alpha = 0 0
alpha = 1 0.4
[image]
width = 24
height = 16
[blocks]
grid = 2 1 1
[chip]
W = 16
EOF
}
good >"$D/good.ini"
if "$BIN/semiframe-render" "$D/good.ini" --out "$D/good" >"$D/good.log" 2>&1; then
  pass scene-good-renders "the unedited scene renders (exit 0)"
else
  fail scene-good-renders "$(cat "$D/good.log")"
fi

# case NAME 'sed edit' 'expected message part' [program]
case_() {
  local name=$1 edit=$2 want=$3 prog=${4:-render}
  good | sed "$edit" >"$D/$name.ini"
  if cmp -s "$D/good.ini" "$D/$name.ini"; then
    fail "scene-$name" "the edit '$edit' changed nothing"
    return
  fi
  local out rc
  out=$("$BIN/semiframe-$prog" "$D/$name.ini" --out "$D/$name" 2>&1 >/dev/null)
  rc=$?
  local lines
  lines=$(printf '%s\n' "$out" | grep -c .)
  if ((rc != 0)) && [[ $out == *"$D/$name.ini"* && $out == *"$want"* ]] && ((lines == 1)); then
    pass "scene-$name" "exit $rc: $out"
  else
    fail "scene-$name" "exit $rc, $lines lines: '$out' (want the file name and '$want')"
  fi
}
case_ unknown-key   's/^height = 16/heigth = 16/'   ":10: unknown key 'heigth' in [image]"
case_ unknown-sect  's/^\[blocks\]/[blokcs]/'       ":11: unknown section [blokcs]"
case_ w-too-big     's/^W = 16/W = 30/'             ":14: W = '30': lane width W must be in 8..24"
case_ w-too-small   's/^W = 16/W = 4/'              ":14: W = '4': lane width W must be in 8..24"
case_ grid-zero     's/^grid = 2 1 1/grid = 0 1 1/' ":12: grid = '0 1 1': block grid count must be in 1..64"
case_ grid-zero-sim 's/^grid = 2 1 1/grid = 2 0 1/' ":12: grid = '2 0 1': block grid count must be in 1..64" sim
case_ not-a-number  's/^width = 24/width = wide/'   ":9: width = 'wide': not an integer"
case_ no-volume     '/^synthetic/d; /^size/d'       "no volume"

# warn NAME 'sed edit' 'expected message part' — the scene renders (exit 0) but says what
# it will silently get wrong, naming the file and the volume's value range
warn() {
  local name=$1 edit=$2 want=$3
  good | sed "$edit" >"$D/$name.ini"
  local out rc
  out=$("$BIN/semiframe-render" "$D/$name.ini" --out "$D/$name" 2>&1 >/dev/null)
  rc=$?
  if ((rc == 0)) && [[ $out == *"warning: $D/$name.ini: "*"$want"* ]] &&
    grep -qE "$want.*[0-9.e+-]+\.\.[0-9.e+-]+|range [0-9.e+-]+\.\.[0-9.e+-]+" <<<"$out"; then
    pass "scene-warn-$name" "exit 0: $(head -1 <<<"$out")"
  else
    fail "scene-warn-$name" "exit $rc: '$out' (want a warning with '$want' and the value range)"
  fi
}
if ! grep -q warning "$D/good.log"; then pass scene-good-no-warning "the unedited scene renders without a warning"
else fail scene-good-no-warning "$(cat "$D/good.log")"; fi
warn tf-misses   's/^alpha = 0 0/alpha = 2 0/; s/^alpha = 1 0.4/alpha = 3 0.4/' "opacity is non-zero only for values in (2, inf)"
warn tf-zero     's/^alpha = 1 0.4/alpha = 1 0/' "opacity is 0 everywhere"
warn all-empty   's/^alpha = 1 0.4/alpha = 1 0/' "every block is empty"
warn iso-outside 's/^W = 16/W = 16\n[render]\nmode = isosurface\nisovalue = 7/' "isovalue 7 is outside the volume's value range"

# a volume file that does not exist: caught when the volume is opened
good | sed 's/^synthetic = shells/file = no_such_volume.nrrd/; /^size/d' >"$D/missing.ini"
out=$("$BIN/semiframe-render" "$D/missing.ini" --out "$D/missing" 2>&1 >/dev/null)
rc=$?
if ((rc != 0)) && [[ $out == *"$D/no_such_volume.nrrd"* ]] && (($(printf '%s\n' "$out" | grep -c .) == 1)) &&
  [[ ! -e $D/missing ]]; then
  pass scene-missing-volume "exit $rc, no output folder left: $out"
else
  fail scene-missing-volume "exit $rc: '$out' (want the missing file's path)"
fi
out=$("$BIN/semiframe-sim" "$D/missing.ini" --out "$D/missing-sim" 2>&1 >/dev/null)
rc=$?
if ((rc != 0)) && [[ $out == *"no_such_volume.nrrd"* ]] && [[ ! -e $D/missing-sim ]]; then
  pass scene-missing-volume-sim "exit $rc, no output folder left: $out"
else
  fail scene-missing-volume-sim "exit $rc: '$out'"
fi
# a scene file that does not exist
out=$("$BIN/semiframe-sim" "$D/nope.ini" 2>&1 >/dev/null)
rc=$?
if ((rc != 0)) && [[ $out == *"$D/nope.ini"*"cannot open"* ]]; then
  pass scene-file-missing "exit $rc: $out"
else
  fail scene-file-missing "exit $rc: '$out'"
fi
# a bad command-line override
out=$("$BIN/semiframe-render" "$D/good.ini" --set chip.W=99 --out "$D/ov" 2>&1 >/dev/null)
rc=$?
if ((rc != 0)) && [[ $out == *"--set chip.W=99"*"8..24"* ]]; then
  pass scene-bad-override "exit $rc: $out"
else
  fail scene-bad-override "exit $rc: '$out'"
fi
((fails == 0))
