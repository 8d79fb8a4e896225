#!/usr/bin/env bash
# gate_tree.sh TECH OUT DEFAULT_NETLIST TREESET... — four-state gate-level replay of tree
# vector sets (make vectors: tree_*; docs/vectors.md "Tree sets") with every chip of the
# tree a gate-level netlist of the standard-cell flow (OSU cell models, Icarus, zero
# delay). Prints PASS/FAIL lines (tests/run_all.sh format).
#
# A tree's chips differ in their parameters (TAG_W of the set; PASS_W = the chip's depth
# in the tree: the header bits it passes on), and a netlist has its parameters built in.
# DEFAULT_NETLIST serves the chips with the default ones (TAG_W 4, PASS_W 0: the root of
# a TAG_W 4 tree); for every other (TAG_W, PASS_W) the flow's synthesis stage
# (sf_asic_flow.sh TECH DIR synth) runs once on a copy of rtl/ whose sf_comp defaults are
# those values, into OUT/tTpP/, and the netlist's module is renamed sf_comp_tTpP. The
# tree netlist of the set (SET/sf_tree.v, semiframe treegen) then instantiates those
# modules in place of sf_comp #(...), and tb/icarus/replay_tb.v -DSF_TREE replays the set;
# the set's canary SET.flipped (one expected root bit flipped, written by make vectors)
# must fail with exactly that mismatch.
set -uo pipefail
cd "$(dirname "$0")/../.."
[[ $# -ge 4 ]] || { sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
tech=$1 out=$2 defnet=$3; shift 3
. scripts/lib.sh
cells=/usr/share/qflow/tech/$tech/${tech}_stdcells.v
IVFLAGS=(-g2005 -Wall -Wno-implicit -Wno-timescale -Ttyp)
mkdir -p "$out"
out=$(cd "$out" && pwd)
meta() { awk -v k="$2" '$1 == k { print $2 }' "$1/meta.txt"; }

# netlist T P: the path of a gate-level sf_comp_tTpP (synthesized on first use)
netlist() {
  local t=$1 p=$2 m=sf_comp_t${1}p$2 d=$out/t${1}p$2
  if [[ ! -s $d/$m.v ]]; then
    if [[ $t == 4 && $p == 0 ]]; then
      mkdir -p "$d" && sed "s/^module sf_comp (/module $m (/" "$defnet" >"$d/$m.v"
    else
      rm -rf "$d" && mkdir -p "$d/rtl"
      cp rtl/sf_comp.files rtl/sf_mul.v rtl/sf_skid.v "$d/rtl/"
      sed -e "s/^\( *parameter TAG_W = \)[0-9]*/\1$t/" -e "s/^\( *parameter PASS_W = \)[0-9]*/\1$p/" rtl/sf_comp.v >"$d/rtl/sf_comp.v"
      grep -Eq "parameter TAG_W = $t(,|$)" "$d/rtl/sf_comp.v" && grep -Eq "parameter PASS_W = $p(,|$)" "$d/rtl/sf_comp.v" ||
        { echo "gate_tree.sh: cannot set TAG_W=$t PASS_W=$p in a copy of rtl/sf_comp.v" >&2; return 1; }
      SF_RTL=$d/rtl syn/asic/sf_asic_flow.sh "$tech" "$d/flow" synth >"$d/synth.log" 2>&1 ||
        { echo "gate_tree.sh: synthesis of TAG_W=$t PASS_W=$p failed: $(tail -n 1 "$d/synth.log")" >&2; return 1; }
      sed "s/^module sf_comp (/module $m (/" "$d/flow/synthesis/sf_comp.rtlnopwr.v" >"$d/$m.v"
    fi
    grep -q "^module $m (" "$d/$m.v" || { echo "gate_tree.sh: no module $m in $d/$m.v" >&2; return 1; }
  fi
  echo "$d/$m.v"
}

for set in "$@"; do
  n=$(basename "$set")
  t0=$SECONDS
  tag=$(meta "$set" TAG_W)
  [[ $(meta "$set" W) == 16 && $(meta "$set" ROUND) == 1 ]] ||
    { fail "asic-gates-tree-$n" "the netlists are W=16 ROUND=1, the set is W=$(meta "$set" W) ROUND=$(meta "$set" ROUND)"; continue; }
  [[ -s $set/sf_tree.v ]] || { fail "asic-gates-tree-$n" "no $set/sf_tree.v"; continue; }
  d=$out/$n
  mkdir -p "$d"
  # every chip instance: sf_comp #(... .PASS_W(P)) u_chipK ( -> sf_comp_tTpP u_chipK (
  nets=() ok=1
  for p in $(sed -n 's/^sf_comp #(.*\.PASS_W(\([0-9]*\)).*) u_chip[0-9]* ($/\1/p' "$set/sf_tree.v" | sort -u); do
    f=$(netlist "$tag" "$p") || { fail "asic-gates-tree-$n" "no netlist for TAG_W=$tag PASS_W=$p"; ok=0; break; }
    nets+=("$f")
  done
  ((ok)) || continue
  sed -E "s/^sf_comp #\(.*\.PASS_W\(([0-9]+)\).*\) (u_chip[0-9]+) \($/sf_comp_t${tag}p\1 \2 (/" "$set/sf_tree.v" >"$d/sf_tree_gates.v"
  if grep -q '^sf_comp #' "$d/sf_tree_gates.v"; then
    fail "asic-gates-tree-$n" "a chip instance of $set/sf_tree.v was not replaced"; continue
  fi
  chips=$(grep -c '^sf_comp_t[0-9]*p[0-9]* u_chip' "$d/sf_tree_gates.v")
  tp=()
  for k in W ROUND N NC TAG_W LEAF_TU; do tp+=(-P "replay_tb.$k=$(meta "$set" "$k")"); done
  if ! log=$(iverilog "${IVFLAGS[@]}" "${tp[@]}" -o "$d/replay.vvp" -DSF_TREE tb/icarus/replay_tb.v "$d/sf_tree_gates.v" \
               "${nets[@]}" "$cells" 2>&1) || [[ -n $log ]]; then
    fail "asic-gates-tree-$n" "iverilog: $(head -c 300 <<<"${log:-failed}")"; continue
  fi
  res=$(nice vvp -n "$d/replay.vvp" +vec="$set" +name="asic-gates-$tech-tree $n ($chips gate-level chips)" | grep -E '^(PASS|FAIL|    )')
  echo "$res"
  grep -q '^FAIL' <<<"$res" && fails=$((fails + 1))
  if [[ -d $set.flipped ]]; then
    res=$(nice vvp -n "$d/replay.vvp" +vec="$set.flipped" +name="tree flipped" | grep -E '^(PASS|FAIL|    )')
    if grep -q '^FAIL tree flipped' <<<"$res" && [[ $(grep -c 'm_axis_tdata' <<<"$res") == 1 ]]; then
      pass "asic-gates-$tech-tree-canary-flip $n" "one flipped expected root bit ($n.flipped) -> the gate-level tree replay FAILs with exactly that mismatch"
    else
      fail "asic-gates-$tech-tree-canary-flip $n" "the flipped bit was not reported exactly once: $(head -3 <<<"$res" | tr '\n' ' ')"
    fi
  fi
  echo "gate_tree.sh: $n: $((SECONDS - t0)) s" >&2
done
((fails == 0))
