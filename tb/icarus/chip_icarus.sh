#!/usr/bin/env bash
# chip_icarus.sh VECGEN OUTDIR [VECCHECK] — the Icarus (four-state) replay of C-model vectors for
# the chip, every W x ROUND and some TAG_W / PASS_W / pipeline variants, plus the canaries
# that show the replay can fail (docs/vectors.md). Prints PASS/FAIL lines
# (tests/run_all.sh format).
#
#   for each variant: chip_vecgen -> (VECCHECK: semiframe vec, the set's format) ->
#   iverilog -g2005 -Wall with the set's parameters (from its meta.txt) -> vvp (+xcheck:
#   no output X after reset); one variant with every reset a single cycle
#   W=16 with -DSF_CHECKED: the same vectors with the protocol monitors on every port
#   canary: one expected tdata bit flipped -> the bench must report exactly that beat
#   canary: an x digit on one input beat -> the bench must report X on m_axis_tdata
#   canary: +beats one above the set's BEATS_OUT -> a wrong handshake count
#   canary: meta.txt's IN list in another order -> the bench refuses the set
#   canary: a set of W=16 on the bench built for W=24 -> the bench refuses the set
set -uo pipefail
vecgen=$1 out=$2 veccheck=${3:-}
. "$(dirname "$0")/../../scripts/lib.sh"
rtl=$(rtl_files sf_comp.files | tr '\n' ' ')
mkdir -p "$out"
fails=0

meta() { awk -v k="$2" '$1 == k { print $2 }' "$1/meta.txt"; }
# the bench's -P flags for a set: its parameters from meta.txt
params() {
  local k
  for k in W ROUND MUL_LEVELS OUT_DEPTH TAG_W PASS_W; do printf -- '-Preplay_tb.%s=%s ' "$k" "$(meta "$1" "$k")"; done
}

# build NAME DIR VVP [extra iverilog args]: compile the bench for DIR's parameters;
# warnings fail it.
build() {
  local n=$1 dir=$2 vvp=$3; shift 3
  local log
  # shellcheck disable=SC2046
  if ! log=$(iverilog -g2005 -Wall $(params "$dir") -o "$vvp" tb/icarus/replay_tb.v $rtl "$@" 2>&1) ||
     [[ -n $log ]]; then
    echo "FAIL chip-icarus $n: iverilog: ${log:-failed}"
    return 1
  fi
}

# replay DIR VVP NAME [BEATS [PLUSARG...]]: run the bench, print its output; it counts the
# output handshakes and fails unless they are the set's BEATS_OUT (or BEATS, if not empty).
replay() {
  local d=$1 v=$2 n=$3 b=${4:-}
  shift $(($# < 4 ? $# : 4))
  vvp -n "$v" +vec="$d" +name="$n" ${b:++beats=$b} "$@"
}

# variant NAME VECGEN-ARGS...: generate, check, build, replay
variant() {
  local n=$1; shift
  local dir=$out/$n
  "$vecgen" "$@" --out "$dir" >/dev/null || { echo "FAIL chip-icarus $n: chip_vecgen $* failed"; return; }
  if [[ -n $veccheck ]] && ! msg=$("$veccheck" --quiet "$dir" 2>&1); then
    echo "FAIL chip-icarus $n: the vector set is malformed: $msg"; return
  fi
  build "$n" "$dir" "$dir/tb.vvp" || return
  # +xcheck: also no output X or Z after the first reset edge (payload from the first beat)
  replay "$dir" "$dir/tb.vvp" "chip-icarus $n" "" +xcheck | grep -E '^(PASS|FAIL|    )'
}

for w in 8 12 16 24; do
  for r in 0 1; do
    variant "w${w}r$r" --w "$w" --round "$r" --seed $((w * 10 + r))
  done
done
# tags of 1 and 16 bits, header bits passed on (63-bit tuser), a deeper pipeline
variant w12r1-tag1-pass5 --w 12 --round 1 --tag-w 1 --pass-w 5 --seed 121
variant w24r0-tag16-pass44 --w 24 --round 0 --tag-w 16 --pass-w 44 --seed 240
variant w8r1-ml3-od20-tag2-pass3 --w 8 --round 1 --mul-levels 3 --out-depth 20 --tag-w 2 --pass-w 3 --seed 81
# every reset a single cycle (the datasheet's minimum, docs/chip.md "Reset")
variant w16r1-reset1 --w 16 --round 1 --reset-cycles 1 --seed 163

# The same W=16 vectors with the reliability monitors (rtl/sf_comp_checked.v): they
# must stay silent on legal traffic.
dir=$out/w16r1
if build "w16r1 monitors" "$dir" "$out/checked.vvp" -DSF_CHECKED rtl/sf_axis_check.v rtl/sf_axis_pair_check.v \
     rtl/sf_comp_checked.v; then
  res=$(replay "$dir" "$out/checked.vvp" "chip-icarus w16r1 monitors")
  if grep -q 'sf_axis_check:' <<<"$res"; then
    echo "FAIL chip-icarus w16r1 monitors: a protocol monitor fired:"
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
if grep -q "^FAIL chip-icarus count: $((want - 1)) output beats handed over, the set promises $want" <<<"$res"; then
  echo "PASS chip-icarus canary count: +beats=BEATS_OUT+1 -> bench FAILs with the handshake count"
else
  echo "FAIL chip-icarus canary count: a wrong handshake count was not caught:"
  head -5 <<<"$res" | sed 's/^/    /'
fi

# Canary 4: the bench reads the set's field list: with two IN fields swapped in
# meta.txt it refuses the set (the lines would mean something else).
cdir=$out/swapped
rm -rf "$cdir" && cp -r "$dir" "$cdir" && rm -f "$cdir/tb.vvp"
sed -i '/^IN /s/s_axis_a_tlast:1 s_axis_b_tvalid:1/s_axis_b_tvalid:1 s_axis_a_tlast:1/' "$cdir/meta.txt"
res=$(replay "$cdir" "$out/w16r1/tb.vvp" "chip-icarus swapped")
if grep -q "^FAIL chip-icarus swapped: .*meta.txt: IN field 3 is 's_axis_b_tvalid:1', this bench has 's_axis_a_tlast:1' there" <<<"$res"; then
  echo "PASS chip-icarus canary layout: meta.txt's IN list in another order -> bench refuses the set, naming the field"
else
  echo "FAIL chip-icarus canary layout: a set with another field order was replayed:"
  head -5 <<<"$res" | sed 's/^/    /'
fi

# Canary 5: a set for another W on this bench: refused with both values.
res=$(replay "$dir" "$out/w24r1/tb.vvp" "chip-icarus other-w")
if grep -q "^FAIL chip-icarus other-w: .*meta.txt: W 16, but this bench was built with 24" <<<"$res"; then
  echo "PASS chip-icarus canary parameters: a W=16 set on the W=24 bench -> refused, both values named"
else
  echo "FAIL chip-icarus canary parameters: a set for another W was replayed:"
  head -5 <<<"$res" | sed 's/^/    /'
fi
exit 0
