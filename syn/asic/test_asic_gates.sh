#!/usr/bin/env bash
# test_asic_gates.sh VECGEN — the fast gate-level check of `make test` (test-asic-gates, a
# minute or two): the first 400 cycles of a chip vector set (reset, then the directed
# extremes in volume mode at full rate, saturation; syn/asic/vec_head.sh) replayed
# four-state on qflow's synthesized OSU 0.35 um netlist with the cells' Verilog models
# (syn/asic/gate_sim.sh: gates as the chip with +xcheck, then the RTL beside the gates in
# lockstep, X included), with its canaries (a flipped expected bit; a flip-flop left
# unreset). Then the reset rule on the RTL: +xcheck passes on the chip's RTL, and fails
# on a copy of it with one flag's reset removed.
# The netlist is test-asic-smoke's (build/asic-smoke/osu035) when it is newer than the
# RTL, else this script runs the flow's synthesis stage itself.
set -uo pipefail
cd "$(dirname "$0")/../.."
vecgen=${1:-build/chip/chip_vecgen}
. scripts/lib.sh
out=build/asic-gates-test
rm -rf "$out"; mkdir -p "$out"
mapfile -t rtl < <(rtl_files sf_comp.files)

net=build/asic-smoke/osu035/synthesis/sf_comp.rtlnopwr.v
fresh=1
[[ -s $net ]] || fresh=0
for f in "${rtl[@]}"; do [[ $fresh == 1 && $f -nt $net ]] && fresh=0; done
if ((!fresh)); then
  net=$out/osu035/synthesis/sf_comp.rtlnopwr.v
  syn/asic/sf_asic_flow.sh osu035 "$out/osu035" synth >"$out/synth.log" 2>&1 ||
    { fail asic-gates-synth "$(tail -n 1 "$out/synth.log")"; finish; }
fi

"$vecgen" --w 16 --round 1 --seed 5 --out "$out/full" >/dev/null &&
  syn/asic/vec_head.sh "$out/full" "$out/head400" 400 ||
  { fail asic-gates-set "chip_vecgen / vec_head.sh failed"; finish; }

syn/asic/gate_sim.sh osu035 "$net" "$out/gates" osu035-synth --lockstep "$out/head400" --canaries "$out/head400" \
  2>"$out/gate_sim.err" || fails=$((fails + 1))

# the reset rule (+xcheck) on the RTL, and a copy of the RTL with stat_sync_err's reset removed
if log=$(iverilog -g2005 -Wall -o "$out/rtl.vvp" tb/icarus/replay_tb.v "${rtl[@]}" 2>&1) && [[ -z $log ]]; then
  res=$(vvp -n "$out/rtl.vvp" +vec="$out/full" +name="asic-gates-rtl-xcheck $(basename "$out/full")" +xcheck | grep -E '^(PASS|FAIL|    )')
  echo "$res"
  grep -q '^FAIL' <<<"$res" && fails=$((fails + 1))
else
  fail asic-gates-rtl-xcheck "iverilog: $log"
fi
mkdir -p "$out/rtl-noreset"
cp "${rtl[@]}" "$out/rtl-noreset/"
sed -i '/^ *sync_err_reg <= 1.b0;$/d' "$out/rtl-noreset/sf_comp.v"
if cmp -s rtl/sf_comp.v "$out/rtl-noreset/sf_comp.v"; then
  fail asic-gates-rtl-canary-x-reset "could not remove sync_err_reg's reset from a copy of rtl/sf_comp.v"
elif iverilog -g2005 -o "$out/rtl-noreset.vvp" tb/icarus/replay_tb.v "$out"/rtl-noreset/*.v 2>/dev/null; then
  res=$(vvp -n "$out/rtl-noreset.vvp" +vec="$out/head400" +name="rtl no-reset" +xcheck)
  if grep -q '^FAIL rtl no-reset xcheck: ' <<<"$res" && grep -q '^FAIL rtl no-reset: ' <<<"$res" &&
     grep -q 'stat_sync_err = x' <<<"$res"; then
    pass asic-gates-rtl-canary-x-reset "the RTL with stat_sync_err's flip-flop never reset -> the replay FAILs (stat_sync_err = x) and so does +xcheck"
  else
    fail asic-gates-rtl-canary-x-reset "a flag left unreset in the RTL was not caught: $(grep -E '^(PASS|FAIL)' <<<"$res" | tr '\n' ' ')"
  fi
else
  fail asic-gates-rtl-canary-x-reset "iverilog failed on the mutated RTL"
fi
finish
