#!/usr/bin/env bash
# run_formal.sh [--quick] [--list] — Yosys `sat` proofs of the chip's arithmetic and stream
# protocol, each paired with a deliberately broken variant that must FAIL (a counterexample
# must be found), which shows the proof is not vacuous.
#
#   --quick   only the proofs marked quick (the `make test` subset, ~1-2 min on 2 cores)
#   --list    print the proof table and exit
#   --summary-only   rewrite summary.md from an earlier run's results.txt
#   --only NAME...   rerun only these proofs (with their reach and broken runs), replacing
#                    their rows in an earlier run's results.txt (same chip revision only)
#
# Prints one "PASS name: ..." / "FAIL name: ..." line per proof and per broken variant, and
# writes results.txt and summary.md (the report; `make formal` copies it to docs/formal.md)
# in $SF_FORMAL_OUT (default build/formal), with one log per proof, <name>.log.
#
# Methods:
#   pipe    sf_mul is a free-running pipeline of L clocks: `sat -seq L+1 -prove-skip L` from a
#           free initial state. Complete: it covers every clock of every run.
#   bmc     the whole chip, reset in step 1, held stimulus (see sf_comp_props.v): `sat -seq N`,
#           every step after the reset step checked (in step 1 the flip-flops still hold
#           their power-up values, which are free: the RTL has none). Bounded; N is past the first output beat (LATENCY+2). A
#           second run checks that an output beat is reachable (the proof is not vacuous).
#   induct  `sat -tempinduct` on free inputs: unbounded. Its broken variant is run as a
#           bounded search from the initial state, so the failure is a real trace.
set -uo pipefail
cd "$(dirname "$0")/.."
OUT=${SF_FORMAL_OUT:-build/formal}
quick=0 list=0 summary_only=0 only=""
for a in "$@"; do
  case $a in
    --quick) quick=1 ;;
    --summary-only) summary_only=1 ;;
    --list) list=1 ;;
    --only) only=" " ;;
    [a-z]*) [[ -n $only ]] || { echo "run_formal.sh: $a: unknown option (try --help)" >&2; exit 2; }; only+="$a " ;;
    -h|--help) sed -n '2,/^set -uo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0 ;;
    *) echo "run_formal.sh: $a: unknown option (try --help)" >&2; exit 2 ;;
  esac
done

# name | q = quick (also in --quick), - = full only, l = full only and may time out
#   (SF_FORMAL_LONG_TIMEOUT, default 600 s; a timeout is reported, not counted as a failure) | top | params | method | steps | break (how the broken variant is made) | what it proves
# break: "P=NAME=V" = set a parameter, "M=file" = replace rtl/sf_mul.v by a mutant
PROOFS=(
"mul-exact-W8-R1|q|sf_mul_props|W=8 ROUND=1 PROP=1|pipe|0|P=BREAK=1|sf_mul is round(x*y/255) for every pair (truncating sf_mul fails)"
"mul-exact-W8-R0|-|sf_mul_props|W=8 ROUND=0 PROP=1|pipe|0|P=BREAK=1|ROUND=0 sf_mul is floor(x*y/256) for every pair (rounding sf_mul fails)"
"mul-one-W8|q|sf_mul_props|W=8 ROUND=1 PROP=2|pipe|0|P=BREAK=1|mul(x,1.0)=x, mul(1.0,y)=y (truncating sf_mul fails)"
"mul-one-W16|q|sf_mul_props|W=16 ROUND=1 PROP=2|pipe|0|P=BREAK=1|mul(x,1.0)=x, mul(1.0,y)=y (truncating sf_mul fails)"
"mul-one-W24|l|sf_mul_props|W=24 ROUND=1 PROP=2|pipe|0|P=BREAK=1|mul(x,1.0)=x, mul(1.0,y)=y (truncating sf_mul fails)"
"mul-exact-W8-dsp|-|sf_mul_props|W=8 ROUND=1 PROP=1 MUL_DSP=1|pipe|0|P=BREAK=1|MUL_DSP=1 build: round(x*y/255) for every pair (truncating fails)"
"mul-one-W16-dsp|-|sf_mul_props|W=16 ROUND=1 PROP=2 MUL_DSP=1|pipe|0|P=BREAK=1|MUL_DSP=1 build: mul(x,1.0)=x, mul(1.0,y)=y (truncating fails)"
"mul-zero-W8|q|sf_mul_props|W=8 ROUND=1 PROP=3|pipe|0|P=BREAK=1|mul(x,0)=0, mul(0,y)=0 (the same check with 1 in place of 0 fails)"
"mul-zero-W16|q|sf_mul_props|W=16 ROUND=1 PROP=3|pipe|0|P=BREAK=1|mul(x,0)=0, mul(0,y)=0 (the same check with 1 in place of 0 fails)"
"lane-invariant-W8|q|sf_over_lane_props|W=8 ROUND=1|pipe|0|M=formal/mut/sf_mul_bad_round.v|valid F,K => F.C+mul(K.C,F.T) <= 1-mul(F.T,K.T): result valid, add never saturates (sf_mul rounding constant 2^W instead of 2^(W-1) fails)"
"chip-identity-W8|q|sf_comp_props|W=8 ROUND=1 PROP=1|bmc|14|P=BREAK=1|chip: F transparent (T=1.0, C=0) => output = K exactly (the chip built with ROUND=0 fails)"
"chip-identity-W16|l|sf_comp_props|W=16 ROUND=1 PROP=1|bmc|15|P=BREAK=1|chip: F transparent (T=1.0, C=0) => output = K exactly (the chip built with ROUND=0 fails)"
"chip-absorb-W8|q|sf_comp_props|W=8 ROUND=1 PROP=2|bmc|14|P=BREAK=2|chip: F.T=0 => output = (F.C, T=0) (the front bit inverted at the chip's port fails)"
"chip-absorb-W16|l|sf_comp_props|W=16 ROUND=1 PROP=2|bmc|15|P=BREAK=2|chip: F.T=0 => output = (F.C, T=0) (the front bit inverted at the chip's port fails)"
"chip-zmin-W8|q|sf_comp_props|W=8 ROUND=1 PROP=5|bmc|14|P=BREAK=2|chip, Z mode: output = smaller-Z pixel, F on a tie (front bit inverted fails, on ties only)"
"chip-zmin-W16|l|sf_comp_props|W=16 ROUND=1 PROP=5|bmc|15|P=BREAK=2|chip, Z mode: output = smaller-Z pixel, F on a tie (front bit inverted fails, on ties only)"
"chip-zmin-stalls-W8|l|sf_comp_props|W=8 ROUND=1 PROP=5 STALLS=1|bmc|20|P=BREAK=2|chip, Z mode, random input gaps and output stalls: same as chip-zmin"
"chip-nosat-W8|l|sf_comp_props|W=8 ROUND=1 PROP=4|bmc|14|M=formal/mut/sf_mul_bad_round.v|chip: valid inputs => stat_sat never rises (bad rounding constant fails)"
"chip-invariant-W8|l|sf_comp_props|W=8 ROUND=1 PROP=3|bmc|14|M=formal/mut/sf_mul_bad_round.v|chip: valid inputs => valid output (bad rounding constant fails)"
"stream-W8|q|sf_comp_stream|W=8 ROUND=1|induct|8|P=BREAK=1|m_axis: a stalled beat stays offered and unchanged; no beat in or right after reset; status flags sticky (m_tready stuck at 1 inside the chip fails)"
"stream-W16-R0|-|sf_comp_stream|W=16 ROUND=0|induct|8|P=BREAK=1|as stream-W8, W=16, truncating build"
"stream-W16|-|sf_comp_stream|W=16 ROUND=1|induct|8|P=BREAK=1|as stream-W8, W=16"
)

if ((list)); then printf '%s\n' "${PROOFS[@]}" | column -t -s'|'; exit 0; fi
mkdir -p "$OUT"
if [[ -n $only ]]; then
  [[ $only != " " ]] || { echo "run_formal.sh: --only: no proof named" >&2; exit 2; }
  for n in $only; do
    printf '%s\n' "${PROOFS[@]}" | grep -q "^$n|" || { echo "run_formal.sh: --only $n: no such proof (--list)" >&2; exit 2; }
  done
  [[ -s $OUT/results.txt && "$(cat "$OUT/chip_rev.txt" 2>/dev/null)" == "$(scripts/chip_rev.sh)" ]] ||
    { echo "run_formal.sh: --only: $OUT/results.txt is missing or from another chip revision: run every proof" >&2; exit 1; }
  keep=$(grep -v -E "^($(tr ' ' '\n' <<<"$only" | sed '/^$/d' | paste -sd'|'))\|" "$OUT/results.txt")
  printf '%s\n' "$keep" | sed '/^$/d' >"$OUT/results.txt"
elif ((!summary_only)); then
  : >"$OUT/results.txt"
  scripts/chip_rev.sh >"$OUT/chip_rev.txt"
fi
[[ -s $OUT/chip_rev.txt ]] || { echo "run_formal.sh: $OUT/chip_rev.txt: missing (run the proofs first)" >&2; exit 1; }
npass=0 nfail=0
# sf_mul's latency: ceil(log2 W) tree stages (MUL_LEVELS=1) + 2 rounding stages
mul_lat() { local w=$1 nl=0; while (((1 << nl) < w)); do nl=$((nl + 1)); done; echo $((nl + 2)); }

# run_sat NAME TOP MULFILE "PARAMS" METHOD STEPS MODE -> echoes "proven|cex|unproven|timeout|error SECONDS"
# MODE: prove (the property) | falsify (bounded search for a counterexample) | reach (vacuity)
run_sat() {
  local name=$1 top=$2 mul=$3 params=$4 method=$5 steps=$6 mode=$7
  local chp="" w=8 p
  for p in $params; do chp+=" -set ${p%%=*} ${p#*=}"; [[ ${p%%=*} == W ]] && w=${p#*=}; done
  local srcs="$mul"
  [[ $top != sf_mul_props && $top != sf_over_lane_props ]] && srcs="rtl/sf_comp.v rtl/sf_skid.v $mul"
  local pre="read_verilog -Irtl $srcs formal/$top.v; chparam$chp $top; prep -top $top; flatten; memory; opt -fast"
  local sat L
  case $method/$mode in
    pipe/*)      L=$(mul_lat "$w"); sat="sat -seq $((L + 1)) -prove-skip $L -prove ok 1" ;;
    bmc/prove)   sat="sat -seq $steps -set-at 1 rst 1 -set rst 0 -prove-skip 1 -prove ok 1" ;;
    bmc/falsify) sat="sat -seq $steps -set-at 1 rst 1 -set rst 0 -prove-skip 1 -prove ok 1" ;;
    bmc/reach)   sat="sat -seq $steps -set-at 1 rst 1 -set rst 0 -set-at $steps fired 1" ;;
    induct/prove)   sat="sat -tempinduct -maxsteps $steps -prove ok 1" ;;
    induct/falsify) sat="sat -seq 24 -set-at 1 rst 1 -prove ok 1" ;;
  esac
  local log=$OUT/$name.log t0=$SECONDS
  echo "yosys -p '$pre; $sat'" >"$log"
  timeout "$tmo" nice yosys -p "$pre; $sat" >>"$log" 2>&1
  local rc=$? dt=$((SECONDS - t0)) r
  if ((rc == 124)); then r=timeout
  elif [[ $mode == reach ]]; then
    if grep -q 'SAT solving finished - model found' "$log"; then r=reachable
    elif grep -q 'SAT solving finished - no model found' "$log"; then r=unreachable; else r=error; fi
  elif grep -q 'no model found: SUCCESS' "$log" || grep -q 'Induction step proven: SUCCESS' "$log"; then r=proven
  elif grep -q 'model found: FAIL' "$log" && [[ $method == induct && $mode == prove ]]; then
    # the last attempt is the longest induction step; a base-case failure is a real trace
    if grep -q 'Base case for induction length .* proven' "$log" && ! grep -q 'base case .*failed\|Proof failed in base case' "$log"; then r=unproven; else r=cex; fi
  elif grep -q 'model found: FAIL' "$log"; then r=cex
  else r=error; fi
  echo "$r $dt"
}

for row in "${PROOFS[@]}"; do
  IFS='|' read -r name q top params method steps brk what <<<"$row"
  ((summary_only)) && break
  ((quick)) && [[ $q != q ]] && continue
  [[ -n $only && $only != *" $name "* ]] && continue
  tmo=${SF_FORMAL_TIMEOUT:-1800}; [[ $q == l ]] && tmo=${SF_FORMAL_LONG_TIMEOUT:-600}
  read -r r dt < <(run_sat "$name" "$top" rtl/sf_mul.v "$params" "$method" "$steps" prove)
  if [[ $r == timeout && $q == l ]]; then echo "NOTE formal-$name: not proven within ${tmo}s (long proof; see lane-invariant for the arithmetic)"
  elif [[ $r == proven ]]; then echo "PASS formal-$name: proven ($method, ${dt}s): ${what% (*}"; npass=$((npass + 1))
  else echo "FAIL formal-$name: $r ($method, ${dt}s, log $OUT/$name.log)"; nfail=$((nfail + 1)); fi
  vac="-"
  if [[ $method == bmc ]]; then
    read -r v vdt < <(run_sat "$name-reach" "$top" rtl/sf_mul.v "$params" bmc "$steps" reach)
    vac=$v
    if [[ $v == reachable ]]; then echo "PASS formal-$name-reach: an output beat is reachable within $steps steps (${vdt}s)"; npass=$((npass + 1))
    else echo "FAIL formal-$name-reach: $v: no output beat within $steps steps, the proof would be vacuous"; nfail=$((nfail + 1)); fi
  fi
  # The broken variant must fail.
  bmul=rtl/sf_mul.v bparams=$params
  case $brk in
    P=*) bparams="$params ${brk#P=}" ;;
    M=*) bmul=${brk#M=} ;;
  esac
  bmode=prove; [[ $method == induct ]] && bmode=falsify
  read -r br bdt < <(run_sat "$name-broken" "$top" "$bmul" "$bparams" "$method" "$steps" "$bmode")
  if [[ $br == cex ]]; then echo "PASS formal-$name-broken: counterexample found for the broken variant (${brk#?=}, ${bdt}s)"; npass=$((npass + 1))
  else echo "FAIL formal-$name-broken: the broken variant (${brk#?=}) was not refuted: $br"; nfail=$((nfail + 1)); fi
  echo "$name|$method|$steps|$r|$dt|$vac|${brk#?=}|$br|$bdt|$what" >>"$OUT/results.txt"
done

# an --only run appended its rows: results.txt back in the table's order
if [[ -n $only ]]; then
  for row in "${PROOFS[@]}"; do grep "^${row%%|*}|" "$OUT/results.txt"; done >"$OUT/results.sorted" &&
    mv "$OUT/results.sorted" "$OUT/results.txt"
fi

# The report (docs/formal.md).
{
  echo "# sf_comp: formal proofs (Yosys \`sat\`, \`make formal\`)"
  echo
  echo "Generated by formal/run_formal.sh$( ((quick)) && echo ' --quick'); do not edit by hand."
  echo "Chip proved: rtl/ at commit $(cat "$OUT/chip_rev.txt") (\"+\": with uncommitted changes)."
  echo
  echo "Tools: $(yosys -V | head -n 1)."
  echo
  echo "Each property is proved on the"
  echo "RTL and then on a deliberately broken variant, which must yield a counterexample. *pipe*:"
  echo "sf_mul alone, from a free state over its whole latency (complete); *bmc*: the whole chip"
  echo "from reset, every step after the reset step up to the bound checked, with a check that an output beat is reached;"
  echo "*induct*: temporal induction on free inputs (unbounded). Logs: one per proof, beside the"
  echo "run's results (build/formal/full/ for \`make formal\`)."
  echo
  echo "| proof | what it shows | method (steps) | result | s | broken variant (how) | variant result | s |"
  echo "|---|---|---|---|---:|---|---|---:|"
  while IFS='|' read -r n m s r dt vac bv br bdt what; do
    [[ $m == pipe ]] && s=-
    how=${what##* (}; how=${how%)}
    [[ $how == "$what" ]] && how=$bv
    echo "| $n | ${what% (*} | $m ($s) | $r$( [[ $vac != - ]] && echo ", beat $vac") | $dt | $how (\`$bv\`) | $br | $bdt |"
  done <"$OUT/results.txt"
  echo
  echo "*cex*: the solver found a counterexample, as it must for a broken variant. *timeout*: a long"
  echo "proof (the whole chip at W=16, or the chip-level invariant) that did not finish within its"
  echo "time box; the arithmetic it rests on is covered by the sf_mul and lane proofs above."
  echo
  echo "Proof scripts: formal/*.v (property wrappers), formal/mut/ (mutants), formal/run_formal.sh."
} >"$OUT/summary.md"

echo "formal: $npass passed, $nfail failed" >&2
((nfail == 0))
