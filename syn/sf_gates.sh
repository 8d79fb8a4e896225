#!/usr/bin/env bash
# sf_gates.sh — the chip's gate-level netlist for fault simulation (docs/fault.md).
#
#   syn/sf_gates.sh W ROUND OUT.json [PARAM=VALUE ...]
#
# Yosys generic synthesis of sf_comp (every sf_comp.files source), flattened, its
# flip-flops made plain positive-edge D flip-flops (the synchronous resets and enables
# become logic in front of D), the logic mapped by ABC to the simple gates
#   AND NAND OR NOR XOR XNOR ANDNOT ORNOT MUX (and NOT, BUF)
# and written as JSON (write_json). semiframe faultsim reads it (fault/sf_net.h). The
# cell counts go to OUT.stat. Run from the source tree's root (the sources are named
# relative to it, so the netlist names no machine path). Environment: SF_RTL (rtl).
set -euo pipefail
die() { echo "sf_gates.sh: $*" >&2; exit 1; }
[[ ${1:-} == --help || ${1:-} == -h ]] && { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0; }
[[ $# -ge 3 ]] || die "usage: sf_gates.sh W ROUND OUT.json [PARAM=VALUE ...]"
W=$1 ROUND=$2 OUT=$3; shift 3
[[ $W =~ ^[0-9]+$ ]] && ((W >= 8 && W <= 24)) || die "W=$W: lane width must be 8..24"
[[ $ROUND == 0 || $ROUND == 1 ]] || die "ROUND=$ROUND: must be 0 or 1"
RTL=${SF_RTL:-rtl}
[[ -f $RTL/sf_comp.files ]] || die "$RTL/sf_comp.files: missing (the chip's file list)"
mapfile -t srcs < <(sed -e '/^#/d' -e '/^$/d' -e "s|^|$RTL/|" "$RTL/sf_comp.files")
chp="chparam -set W $W -set ROUND $ROUND"
for p in "$@"; do
  [[ $p =~ ^[A-Z_][A-Z0-9_]*=[0-9]+$ ]] || die "$p: extra parameters are NAME=integer"
  chp+=" -set ${p%%=*} ${p#*=}"
done
mkdir -p "$(dirname "$OUT")"
script="read_verilog -I$RTL ${srcs[*]}; $chp sf_comp; synth -flatten -top sf_comp; \
dfflegalize -cell \$_DFF_P_ x; abc -g AND,NAND,OR,NOR,XOR,XNOR,ANDNOT,ORNOT,MUX; opt_clean; \
select -assert-none t:\$dlatch t:\$adlatch t:\$_DLATCH_* t:\$_DLATCHSR_* t:\$_SR_*; \
tee -q -o $OUT.stat stat; write_json $OUT.tmp"
yosys -q -l "$OUT.log" -p "$script" >/dev/null 2>&1 \
  || { grep -iE 'error|assertion' "$OUT.log" | head -n 5 >&2; die "yosys failed (log $OUT.log)"; }
mv "$OUT.tmp" "$OUT"
