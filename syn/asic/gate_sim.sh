#!/usr/bin/env bash
# gate_sim.sh TECH NETLIST OUT LABEL [--lockstep SET] [--canaries] SET... — four-state
# gate-level replay of chip vector sets (docs/vectors.md) on a netlist of the
# standard-cell flow, under Icarus with the OSU cells' own Verilog models
# (/usr/share/qflow/tech/TECH/TECH_stdcells.v; zero delay: functional replay, the timing is
# the sign-off STA's). Prints PASS/FAIL lines (tests/run_all.sh format), label LABEL.
#
#   TECH      osu035 | osu018 (the cell models)
#   NETLIST   a gate-level sf_comp of the flow (default parameters: W=16, ROUND=1,
#             TAG_W=4, PASS_W=0), e.g. synthesis/sf_comp_synth.rtlnopwr.v (qflow's
#             synthesis) or synthesis/sf_comp.rtlnopwr.v (the routed, LVS-checked one)
#   SET...    vector set folders (meta.txt, in.hex, exp.hex) of those parameters
#
# Every SET is replayed with the netlist as the chip (tb/icarus/replay_tb.v
# -DSF_GATE_LEVEL) and +xcheck (no output X after reset). --lockstep SET also runs the
# RTL with the netlist beside it on SET (-DSF_LOCKSTEP, +xcheck: the RTL's outputs against
# exp.hex and the netlist's against the RTL's, every output of every cycle, X included;
# the RTL has no initial values, so both start all X). --canaries adds, on
# the first SET, the checks that the replay can fail:
#   flip     one expected m_axis_tdata bit flipped -> FAIL with exactly that mismatch;
#   x-reset  the netlist with the flip-flop behind stat_drop holding its own value (it is
#            then never reset) -> the replay FAILs (stat_drop X after reset), and so do
#            +xcheck and the lockstep comparison with the RTL.
set -uo pipefail
cd "$(dirname "$0")/../.."
[[ $# -ge 5 ]] || { sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
tech=$1 net=$2 out=$3 label=$4; shift 4
lock= canaries=0 sets=()
while (($#)); do
  case $1 in
    --lockstep) lock=$2; shift 2 ;;
    --canaries) canaries=1; shift ;;
    *) sets+=("$1"); shift ;;
  esac
done
. scripts/lib.sh
cells=/usr/share/qflow/tech/$tech/${tech}_stdcells.v
[[ -s $cells ]] || { fail "asic-gates-$label" "no cell models $cells (package qflow-tech-$tech)"; exit 1; }
[[ -s $net ]] || { fail "asic-gates-$label" "no netlist $net"; exit 1; }
((${#sets[@]})) || { fail "asic-gates-$label" "no vector set given"; exit 1; }
mkdir -p "$out"
mapfile -t rtl < <(rtl_files sf_comp.files)
fails=0
# The netlists declare no wires (blif2Verilog) and have no timescale: those two warnings
# are off; the cell models' own (implicit wires in the UDP wrappers) are off with them.
# Anything else iverilog says fails the build.
IVFLAGS=(-g2005 -Wall -Wno-implicit -Wno-timescale -Ttyp)

# build VVP DEFINE FILE...: one bench; any message fails it
build() {
  local vvp=$1 def=$2 log; shift 2
  if ! log=$(iverilog "${IVFLAGS[@]}" "$def" -o "$vvp" tb/icarus/replay_tb.v "$@" "$cells" 2>&1) || [[ -n $log ]]; then
    fail "asic-gates-$label-build" "iverilog $def: $(head -c 300 <<<"${log:-failed}")"
    return 1
  fi
}
# run VVP SET NAME [plusargs]: the bench's PASS/FAIL and mismatch lines
run() { local vvp=$1 set=$2 name=$3; shift 3; nice vvp -n "$vvp" +vec="$set" +name="$name" "$@" | grep -E '^(PASS|FAIL|    )'; }
# lockstep netlist: the same module renamed sf_comp_gate, beside the RTL's sf_comp
rename() { sed 's/^module sf_comp (/module sf_comp_gate (/' "$1" >"$2"; grep -q '^module sf_comp_gate (' "$2"; }

t0=$SECONDS
gl=$out/gates.vvp
build "$gl" -DSF_GATE_LEVEL "$net" || exit 1
ncells=$(grep -cE '^[A-Z][A-Za-z0-9_]* +[A-Za-z_][A-Za-z0-9_]* *\(' "$net")
for s in "${sets[@]}"; do
  res=$(run "$gl" "$s" "asic-gates-$label $(basename "$s")" +xcheck)
  echo "$res"
  grep -q '^FAIL' <<<"$res" && fails=$((fails + 1))
done

if [[ -n $lock ]]; then
  rename "$net" "$out/gate_renamed.v" || { fail "asic-gates-$label-lockstep" "cannot rename the module of $net"; exit 1; }
  if build "$out/lockstep.vvp" -DSF_LOCKSTEP "${rtl[@]}" "$out/gate_renamed.v"; then
    res=$(run "$out/lockstep.vvp" "$lock" "asic-gates-$label $(basename "$lock") RTL" +xcheck)
    echo "$res"
    grep -q '^FAIL' <<<"$res" && fails=$((fails + 1))
  fi
fi

if ((canaries)); then
  src=${sets[0]}
  fl=$out/flipped
  flipped_line=$(scripts/vec_flip.sh "$src" "$fl" 20)
  res=$(run "$gl" "$fl" "gates flipped")
  if grep -q '^FAIL gates flipped' <<<"$res" && [[ $(grep -c 'm_axis_tdata' <<<"$res") == 1 ]]; then
    pass "asic-gates-$label-canary-flip" "one flipped expected bit (exp.hex line $flipped_line of $(basename "$src")) -> the gate-level replay FAILs with exactly that mismatch"
  else
    fail "asic-gates-$label-canary-flip" "a flipped expected bit was not reported exactly once: $(head -3 <<<"$res" | tr '\n' ' ')"
  fi

  # x-reset: follow stat_drop back through buffers to its flip-flop, feed that flop its
  # own output
  mut=$out/no_reset.v
  if awk -v port=stat_drop '
      function pin(line, p,    m) { if (match(line, "\\." p "\\([^)]*\\)")) return substr(line, RSTART + length(p) + 2, RLENGTH - length(p) - 3); return "" }
      FNR == NR { if ($0 ~ /^[A-Z][A-Za-z0-9_]* +[A-Za-z_][A-Za-z0-9_]* *\(/) {
                    y = pin($0, "Y"); q = pin($0, "Q")
                    if (y != "") { drv[y] = FNR; kind[y] = $1; a[y] = pin($0, "A") }
                    if (q != "") { drv[q] = FNR; kind[q] = $1 } }
                  next }
      FNR == 1 { n = port
                 while ((n in drv) && kind[n] ~ /^(BUF|CLKBUF)/) n = a[n]
                 if (!(n in drv) || kind[n] !~ /^DFF/) { print "no flip-flop behind " port > "/dev/stderr"; exit 1 }
                 target = drv[n]; self = n }
      FNR == target { sub(/\.D\([^)]*\)/, ".D(" self ")"); found = 1 }
      { print }
      END { if (!found) exit 1 }' "$net" "$net" >"$mut" 2>"$out/mutate.err" && ! cmp -s "$net" "$mut"; then
    ok=1
    if build "$out/no_reset.vvp" -DSF_GATE_LEVEL "$mut"; then
      res=$(run "$out/no_reset.vvp" "$src" "gates no-reset" +xcheck)
      grep -q '^FAIL gates no-reset: ' <<<"$res" && grep -q 'stat_drop = x' <<<"$res" || ok=0
      grep -q '^FAIL gates no-reset xcheck: ' <<<"$res" || ok=0
    else ok=0; fi
    if [[ -n $lock ]]; then
      rename "$mut" "$out/no_reset_renamed.v" && build "$out/no_reset_ls.vvp" -DSF_LOCKSTEP "${rtl[@]}" "$out/no_reset_renamed.v" || ok=0
      res2=$(run "$out/no_reset_ls.vvp" "$src" "gates no-reset")
      grep -q '^FAIL gates no-reset lockstep' <<<"$res2" || ok=0
    fi
    if ((ok)); then
      pass "asic-gates-$label-canary-x-reset" "stat_drop's flip-flop never reset -> the replay FAILs (stat_drop = x), so do +xcheck${lock:+ and the lockstep comparison}"
    else
      fail "asic-gates-$label-canary-x-reset" "a flip-flop left unreset was not caught: $(head -4 <<<"$res"$'\n'"${res2:-}" | tr '\n' ' ')"
    fi
  else
    fail "asic-gates-$label-canary-x-reset" "could not mutate $net: $(cat "$out/mutate.err")"
  fi
fi
echo "gate_sim.sh: $label: $ncells cells, $((SECONDS - t0)) s" >&2
((fails == 0))
