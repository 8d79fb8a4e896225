#!/usr/bin/env bash
# run_axis_check.sh ICARUS_IMG ICARUS_FATAL_IMG VERILATOR_BIN VERILATOR_FATAL_BIN —
# runs tb/reliab/axis_check_tb.v with every fault and checks that the right monitor
# fires on the right signal, with the cycle and the instance in its message, and
# that correct traffic (several seeds, with a mid-frame reset) leaves all silent.
# A FATAL build must end the simulation with a non-zero exit on a violation.
# Prints one PASS/FAIL line per check (tests/run_all.sh counts them).
set -uo pipefail
ivl=$1 ivl_fatal=$2 vl=$3 vl_fatal=$4
log=build/reliab/axis_check.log
: >"$log"
. "$(dirname "$0")/../../scripts/lib.sh"

# fault  monitor-that-must-fire  signal-in-its-message  problem-text
cases=(
  "drop_valid   chk_a    tvalid  dropped before the handshake"
  "data_stall   chk_a    tdata   changed while tvalid"
  "user_stall   chk_a    tuser   changed while tvalid"
  "cfg_stall    chk_a    tdata   changed while tvalid"
  "last_stall   chk_a    tlast   changed while tvalid"
  "reset_accept chk_a    tready  beat accepted while rst is high"
  "sof_midline  chk_a    tuser   start of frame in the middle of a line"
  "ragged       chk_a    tlast   line length differs"
  "frame_len    chk_pair tlast   EOL count per frame differs"
  "x_data       chk_a    tdata   X or Z while tvalid"
  "x_valid      chk_a    tvalid  X or Z after reset"
)

run() { # sim image args... -> output in $out, exit code in $rc
  local sim=$1 img=$2; shift 2
  if [[ $sim == icarus ]]; then out=$(vvp -n "$img" "$@" 2>&1); else out=$("$img" "$@" 2>&1); fi
  rc=$?
  printf '=== %s %s %s (rc=%d)\n%s\n' "$sim" "$img" "$*" "$rc" "$out" >>"$log"
}

for sim in icarus verilator; do
  img=$ivl fimg=$ivl_fatal
  [[ $sim == verilator ]] && img=$vl fimg=$vl_fatal
  # Correct traffic: silent, and the frame comparison really ran.
  for seed in 1 2 3; do
    run $sim "$img" +fault=none +seed=$seed
    if [[ $out =~ RESULT\ fault=none\ err_a=0\ err_b=0\ err_pair=0\ beats_a=([0-9]+)\ frames_compared=([0-9]+) ]] &&
       ((BASH_REMATCH[2] > 10)) && ! grep -q 'sf_axis' <<<"$out"; then
      pass "axis-check-$sim-silent-seed$seed" "correct traffic with random gaps, backpressure and a mid-frame reset: ${BASH_REMATCH[1]} beats, ${BASH_REMATCH[2]} frames compared, no report"
    else
      fail "axis-check-$sim-silent-seed$seed" "a monitor fired on correct traffic (or the bench did not run); see $log"
    fi
  done
  for c in "${cases[@]}"; do
    read -r fault mon sig problem <<<"$c"
    # Verilator is two-state: the X faults are Icarus-only.
    [[ $sim == verilator && $fault == x_* ]] && continue
    run $sim "$img" +fault=$fault
    line=$(grep -m1 -E "^sf_axis_(pair_)?check: [A-Za-z_.]*\\.$mon: cycle [0-9]+ \\(t=[0-9]+\\): $sig: $problem" <<<"$out")
    if [[ -n $line ]]; then
      pass "axis-check-$sim-$fault" "$line"
    else
      fail "axis-check-$sim-$fault" "expected $mon to report '$sig: $problem'; got: $(grep -m1 sf_axis <<<"$out")"
    fi
  done
  # FATAL=1: a violation ends the simulation with a failing exit status; none does not.
  run $sim "$fimg" +fault=data_stall
  if ((rc != 0)) && grep -q 'sf_axis_check: .*chk_a: cycle' <<<"$out"; then
    pass "axis-check-$sim-fatal" "with FATAL=1 a violation stops the simulation, exit status $rc"
  else
    fail "axis-check-$sim-fatal" "with FATAL=1 a violation did not fail the simulation (exit $rc)"
  fi
  run $sim "$fimg" +fault=none
  if ((rc == 0)); then
    pass "axis-check-$sim-fatal-silent" "with FATAL=1 correct traffic runs to the end, exit status 0"
  else
    fail "axis-check-$sim-fatal-silent" "with FATAL=1 correct traffic failed (exit $rc); see $log"
  fi
done
finish
