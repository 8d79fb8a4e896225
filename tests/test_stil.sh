#!/usr/bin/env bash
# test_stil.sh VECGEN VEC — vector sets as STIL (target test-stil; docs/vectors.md, "STIL"):
#   1. a chip set written as STIL and read back is the same set, file for file;
#   2. the set read back from the STIL replays four-state under Icarus (the chip's RTL,
#      tb/icarus/replay_tb.v): every compared bit and the handshake count;
#   3. the STIL of a set with a flipped expected bit, read back, fails that replay on the
#      flipped beat (the STIL carries what it is given);
#   4. a damaged STIL is refused with one line naming the file, the line and the problem:
#      a missing Period, a waveform character the table lacks, a short vector, a strobe
#      that disagrees with the set's timing, a file cut in the middle, an unknown signal.
set -uo pipefail
vecgen=${1:?usage: test_stil.sh VECGEN VEC} vec=${2:?usage: test_stil.sh VECGEN VEC}
cd "$(dirname "$0")/.."
. scripts/lib.sh
T=${OUT:-build/test-stil}
rm -rf "$T" && mkdir -p "$T"
rtl=$(rtl_files sf_comp.files | tr '\n' ' ')
meta() { awk -v k="$2" '$1 == k { print $2 }' "$1/meta.txt"; }

"$vecgen" --w 16 --round 1 --seed 7 --out "$T/set" >/dev/null
if "$vec" --quiet --stil "$T/set.stil" "$T/set" && "$vec" --quiet --from-stil "$T/back" "$T/set.stil" &&
  for f in meta.txt in.hex exp.hex; do cmp -s <(grep -v '^//' "$T/set/$f") "$T/back/$f" || exit 1; done; then
  pass stil-round-trip "$(meta "$T/set" CYCLES) cycles, $(stat -c %s "$T/set.stil") bytes of STIL, read back file for file"
else
  fail stil-round-trip "the set read back from $T/set.stil differs"
fi

# 2. replay of the read-back set
params=""
for k in W ROUND MUL_LEVELS OUT_DEPTH TAG_W PASS_W; do params+=" -Preplay_tb.$k=$(meta "$T/back" "$k")"; done
# shellcheck disable=SC2086
if iverilog -g2005 $params -o "$T/tb.vvp" tb/icarus/replay_tb.v $rtl 2>"$T/iverilog.log"; then
  res=$(vvp -n "$T/tb.vvp" +vec="$T/back" +name=stil-replay | grep -E '^(PASS|FAIL)')
  if [[ $res == PASS* ]]; then pass stil-replay "the set read back from STIL: ${res#PASS stil-replay: }"
  else fail stil-replay "$res"; fi
else
  fail stil-replay "iverilog: $(head -3 "$T/iverilog.log")"
fi

# 3. a flipped expected bit survives the trip and fails the replay
"$vecgen" --w 16 --round 1 --seed 7 --flip-beat 333 --out "$T/flip" >/dev/null
"$vec" --quiet --stil "$T/flip.stil" "$T/flip" && "$vec" --quiet --from-stil "$T/flipback" "$T/flip.stil"
res=$(vvp -n "$T/tb.vvp" +vec="$T/flipback" +name=stil-flip | grep -E '^(PASS|FAIL)')
if [[ $res == FAIL* ]]; then pass stil-replay-canary "one flipped expected bit, through STIL: the replay fails"
else fail stil-replay-canary "a flipped bit went through STIL unnoticed: $res"; fi

# 4. damaged files
# damage NAME SED-EXPR WANT: the STIL edited by SED-EXPR must be refused with WANT
damage() {
  local n=$1 ed=$2 want=$3 f=$T/bad-$1.stil
  sed "$ed" "$T/set.stil" >"$f"
  out=$("$vec" --quiet "$f" 2>&1 >/dev/null); rc=$?
  if ((rc == 1)) && (($(grep -c . <<<"$out") == 1)) && [[ $out == *"$f:"[0-9]*": "*"$want"* ]]; then
    pass "stil-refuses-$n" "$out"
  else
    fail "stil-refuses-$n" "exit $rc: '$out' (want file:line and '$want')"
  fi
}
damage no-period "/Period '/d" 'expected Period'
damage bad-wfc '0,/"rst" = 1;/s//"rst" = Z;/' "'Z' is not a waveform character of the inputs"
damage short-vector '0,/"m_axis_tdata" = \([LHX]\)/s//"m_axis_tdata" = /' '63 waveform characters, the field has 64 bits'
damage strobe "s/'40000ps' L\/H\/X/'45000ps' L\/H\/X/" "output strobe: expected '40000ps'"
damage unknown-signal 's/"s_axis_a_tvalid" In;/"s_axis_a_tvalld" In;/' "signal 's_axis_a_tvalld' where the set has"
head -c $(( $(stat -c %s "$T/set.stil") / 2 )) "$T/set.stil" >"$T/bad-cut.stil"
out=$("$vec" --quiet "$T/bad-cut.stil" 2>&1 >/dev/null); rc=$?
if ((rc == 1)) && [[ $out == *"$T/bad-cut.stil:"[0-9]*": "* ]]; then pass stil-refuses-cut "$out"
else fail stil-refuses-cut "exit $rc: '$out'"; fi
((fails == 0))
