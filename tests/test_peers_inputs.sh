#!/usr/bin/env bash
# test_peers_inputs.sh SF_PEER — the peer harness's case and frame checks (target
# test-peers-inputs; bench/peers/sf_peer.c under ASan and UBSan): a tiny case renders;
# more timed frames than the case has cameras, no timed frame, a camera line that is not
# ten numbers and more cameras than a case holds each stop it with one line naming the
# input and a non-zero exit, and no sanitizer report.
set -uo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
peer=${1:?usage: test_peers_inputs.sh SF_PEER}
T=${OUT:-build/test-peers-inputs}
rm -rf "$T" && mkdir -p "$T"

# case NAME CAMERA_LINES...: a 16^3 8-bit ramp volume with these cameras
case_of() {
  local n=$1; shift
  echo "dims 16 16 16 spacing 1 1 1" >"$T/$n.txt"
  awk 'BEGIN { for (i = 0; i < 4096; i++) printf "%c", (i * 7) % 256 }' </dev/null >"$T/$n.raw"
  printf '%s\n' "$@" >"$T/$n.cam"
}
cam="40 8 8 8 8 8 0 0 1 24"
case_of good "$cam" "$cam" "$cam"
case_of bad "$cam" "1 2 3 x"
mapfile -t many < <(for ((i = 0; i < 401; i++)); do echo "$cam"; done)
case_of many "${many[@]}"

# run NAME STATUS PATTERN CASE FRAMES: exit STATUS, one stderr line matching PATTERN, no
# sanitizer report
run() {
  local name=$1 want=$2 pat=$3 c=$4 f=$5 st
  "$peer" render --case "$T/$c" --shade 0 --threads 1 --frames "$f" >"$T/$name.out" 2>"$T/$name.err"
  st=$?
  if grep -q 'runtime error\|AddressSanitizer\|LeakSanitizer' "$T/$name.err"; then
    fail "$name" "sanitizer report: $(grep -m1 'runtime error\|Sanitizer' "$T/$name.err")"
  elif [[ $st != "$want" ]]; then
    fail "$name" "exit $st, expected $want: $(head -c 300 "$T/$name.err")"
  elif [[ $want == 0 ]]; then
    if grep -q '^ms_per_frame [0-9]' "$T/$name.out"; then
      pass "$name" "$c with --frames $f: $(head -1 "$T/$name.out")"
    else
      fail "$name" "no ms_per_frame line: $(head -c 300 "$T/$name.out")"
    fi
  elif [[ $(wc -l <"$T/$name.err") == 1 ]] && grep -q -- "$pat" "$T/$name.err"; then
    pass "$name" "exit $st: $(cat "$T/$name.err")"
  else
    fail "$name" "stderr is not one line matching '$pat': $(head -c 300 "$T/$name.err")"
  fi
}
run peers-case-renders 0 "" good 2
run peers-frames-beyond-cameras 2 "good.cam has 3 cameras" good 3
run peers-frames-none 2 "frames 0: .*good.cam" good 0
run peers-camera-malformed 1 "bad.cam: camera 2: not 10 numbers" bad 1
run peers-cameras-too-many 1 "many.cam: camera 401: more cameras" many 1
finish
