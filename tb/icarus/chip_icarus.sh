#!/usr/bin/env bash
# chip_icarus.sh VECGEN OUTDIR [VECCHECK] — the Icarus (four-state) replay of C-model vectors for
# the chip, every W x ROUND, plus the canaries that show the replay can fail
# (docs/vectors.md). Prints PASS/FAIL lines (tests/run_all.sh format).
#
#   for W in 8 12 16 24, ROUND in 0 1: chip_vecgen -> (VECCHECK: semiframe vec, the
#   set's format) -> iverilog -g2005 -Wall -> vvp
#   W=16 with -DSF_CHECKED: the same vectors with the protocol monitors on every port
#   canary: one expected tdata bit flipped -> the bench must report exactly that beat
#   canary: an x digit on one input beat -> the bench must report X on m_axis_tdata
set -uo pipefail
vecgen=$1 out=$2 veccheck=${3:-}
. "$(dirname "$0")/../../scripts/lib.sh"
rtl=$(rtl_files sf_comp.files | tr '\n' ' ')
mkdir -p "$out"
fails=0

meta() { awk -v k="$2" '$1 == k { print $2 }' "$1/meta.txt"; }

# build W ROUND VVP [extra iverilog args]: compile the bench; warnings fail it.
build() {
  local w=$1 r=$2 vvp=$3; shift 3
  local log
  if ! log=$(iverilog -g2005 -Wall -P chip_replay_tb.W="$w" -P chip_replay_tb.ROUND="$r" \
        -o "$vvp" tb/icarus/chip_replay_tb.v $rtl "$@" 2>&1) || [[ -n $log ]]; then
    echo "FAIL chip-icarus W=$w ROUND=$r: iverilog: ${log:-failed}"
    return 1
  fi
}

# replay DIR VVP NAME [BEATS]: run the bench, print its output; it counts the output
# handshakes and fails unless they are BEATS (default: the set's BEATS_OUT).
replay() {
  vvp -n "$2" +vec="$1" +cycles="$(meta "$1" CYCLES)" +beats="${4:-$(meta "$1" BEATS_OUT)}" +name="$3"
}

for w in 8 12 16 24; do
  for r in 0 1; do
    dir=$out/w${w}r$r
    "$vecgen" --w "$w" --round "$r" --seed $((w * 10 + r)) --out "$dir" >/dev/null || {
      echo "FAIL chip-icarus W=$w ROUND=$r: chip_vecgen failed"; fails=$((fails + 1)); continue; }
    if [[ -n $veccheck ]] && ! msg=$("$veccheck" --quiet "$dir" 2>&1); then
      echo "FAIL chip-icarus W=$w ROUND=$r: the vector set is malformed: $msg"; fails=$((fails + 1)); continue
    fi
    build "$w" "$r" "$dir/tb.vvp" || { fails=$((fails + 1)); continue; }
    replay "$dir" "$dir/tb.vvp" "chip-icarus W=$w ROUND=$r" | grep -E '^(PASS|FAIL|    )'
  done
done

# The same W=16 vectors with the reliability monitors (rtl/sf_comp_checked.v): they
# must stay silent on legal traffic.
dir=$out/w16r1
if build 16 1 "$out/checked.vvp" -DSF_CHECKED rtl/sf_axis_check.v rtl/sf_axis_pair_check.v rtl/sf_comp_checked.v; then
  res=$(replay "$dir" "$out/checked.vvp" "chip-icarus W=16 ROUND=1 monitors")
  if grep -q 'sf_axis_check:' <<<"$res"; then
    echo "FAIL chip-icarus W=16 ROUND=1 monitors: a protocol monitor fired:"
    grep 'sf_axis_check:' <<<"$res" | head -5 | sed 's/^/    /'
  else
    grep -E '^(PASS|FAIL|    )' <<<"$res"
  fi
fi

# Canary 1: flip one expected bit (output beat 777); the bench must fail on it.
cdir=$out/flip
"$vecgen" --w 16 --round 1 --seed 161 --flip-beat 777 --out "$cdir" >/dev/null
res=$(replay "$cdir" "$out/w16r1/tb.vvp" "chip-icarus flipped")
n=$(grep -c 'm_axis_tdata' <<<"$res")
if grep -q '^FAIL chip-icarus flipped' <<<"$res" && [[ $n == 1 ]]; then
  echo "PASS chip-icarus canary flip: one flipped expected bit -> bench FAILs, 1 mismatch reported"
else
  echo "FAIL chip-icarus canary flip: expected exactly one reported mismatch, got:"
  head -5 <<<"$res" | sed 's/^/    /'
fi

# Canary 2: an x digit on input a's beat 500: the output built from it is X, which
# must fail the four-state comparison.
cdir=$out/xinj
"$vecgen" --w 16 --round 1 --seed 161 --inject-x 500 --out "$cdir" >/dev/null
res=$(replay "$cdir" "$out/w16r1/tb.vvp" "chip-icarus x-injected")
if grep -q '^FAIL chip-icarus x-injected' <<<"$res" && grep -q 'm_axis_tdata = [0-9a-f]*[xX]' <<<"$res"; then
  echo "PASS chip-icarus canary X: an x input digit -> X on m_axis_tdata -> bench FAILs"
else
  echo "FAIL chip-icarus canary X: the bench did not report X on m_axis_tdata:"
  head -5 <<<"$res" | sed 's/^/    /'
fi
# Canary 3: the bench counts the handshakes: told one more than the set has, it fails.
want=$(( $(meta "$dir" BEATS_OUT) + 1 ))
res=$(replay "$dir" "$out/w16r1/tb.vvp" "chip-icarus count" "$want")
if grep -q "^FAIL chip-icarus count: $((want - 1)) output beats handed over, the set's meta.txt promises $want" <<<"$res"; then
  echo "PASS chip-icarus canary count: +beats=BEATS_OUT+1 -> bench FAILs with the handshake count"
else
  echo "FAIL chip-icarus canary count: a wrong handshake count was not caught:"
  head -5 <<<"$res" | sed 's/^/    /'
fi
exit 0
