#!/usr/bin/env bash
# test_params.sh — the chip's parameters (target test-params):
#   1. every illegal value of every sf_comp and sf_mul parameter stops elaboration, with a
#      message naming the rule, and a non-zero exit, in Verilator, Icarus and Yosys alike
#      (the RTL instantiates a module that does not exist, named after the rule); the same
#      tools accept the legal bounds (so a tool that rejects everything would fail here);
#   2. the RTL's defaults are the C model's (W, ROUND, TAG_W): one value, two spellings,
#      compared, so that neither can drift.
set -uo pipefail
cd "$(dirname "$0")/.."
. scripts/lib.sh
T=${OUT:-build/test-params}
rm -rf "$T" && mkdir -p "$T"
mapfile -t rtl < <(sed -e '/^#/d' -e '/^$/d' -e 's|^|rtl/|' rtl/sf_comp.files)

# elab TOOL TOP PARAM VALUE -> exit status of elaborating TOP with PARAM=VALUE; log in $T
elab() {
  local tool=$1 top=$2 p=$3 v=$4 log=$T/$1-$2-$3-${4//-/m}.log
  case $tool in
    verilator) verilator --lint-only -Wno-fatal -Irtl --top-module "$top" "-G$p=$v" "${rtl[@]}" >"$log" 2>&1 ;;
    icarus) iverilog -g2005 -o "$T/a.vvp" -s "$top" "-P$top.$p=$v" "${rtl[@]}" >"$log" 2>&1 ;;
    yosys) # a wrapper top sets the value: chparam cannot take a negative one
      printf 'module wrap_top; %s #(.%s(%s)) u(); endmodule\n' "$top" "$p" "$v" >"$T/wrap.v"
      yosys -q -p "read_verilog -Irtl ${rtl[*]} $T/wrap.v; hierarchy -check -top wrap_top" >"$log" 2>&1 ;;
  esac
}

# module parameter bad-values legal-values rule (the message's module name)
rows=(
  "sf_comp W 7,25 8,24 sf_comp_parameter_W_must_be_8_to_24"
  "sf_comp ROUND 2,-1 0,1 sf_comp_parameter_ROUND_must_be_0_or_1"
  "sf_comp MUL_LEVELS 0 1,5 sf_comp_parameter_MUL_LEVELS_must_be_at_least_1"
  "sf_comp OUT_DEPTH -1 0,3 sf_comp_parameter_OUT_DEPTH_must_be_0_or_more"
  "sf_comp MUL_DSP 2 0,1 sf_comp_parameter_MUL_DSP_must_be_0_or_1"
  "sf_comp TAG_W 0,17 1,16 sf_comp_parameter_TAG_W_must_be_1_to_16"
  "sf_comp PASS_W -1 0,3 sf_comp_parameter_PASS_W_must_be_0_or_more"
  "sf_mul W 7,25 8,24 sf_mul_parameter_W_must_be_8_to_24"
  "sf_mul ROUND 2 0,1 sf_mul_parameter_ROUND_must_be_0_or_1"
  "sf_mul MUL_LEVELS 0 1,5 sf_mul_parameter_MUL_LEVELS_must_be_at_least_1"
  "sf_mul MUL_DSP 2 0,1 sf_mul_parameter_MUL_DSP_must_be_0_or_1"
)
for row in "${rows[@]}"; do
  read -r top p bad good rule <<<"$row"
  for tool in verilator icarus yosys; do
    ok=1 why=""
    for v in ${bad//,/ }; do
      elab "$tool" "$top" "$p" "$v"; rc=$?
      log=$T/$tool-$top-$p-${v//-/m}.log
      if ((rc == 0)) || ! grep -q "$rule" "$log"; then ok=0; why+=" $p=$v: exit $rc, $(grep -m1 -i 'error' "$log" | cut -c1-100)"; fi
    done
    for v in ${good//,/ }; do
      elab "$tool" "$top" "$p" "$v"; rc=$?
      ((rc == 0)) || { ok=0; why+=" legal $p=$v refused: $(grep -m1 -i error "$T/$tool-$top-$p-${v//-/m}.log" | cut -c1-100)"; }
    done
    if ((ok)); then pass "param-$tool-$top-$p" "$p=${bad//,/ and } stop $tool naming $rule; ${good//,/ and } elaborate"
    else fail "param-$tool-$top-$p" "$why"; fi
  done
done

# 2. the defaults
rdef() { sed -n "s/^ *parameter $1 *= *\([0-9]*\).*/\1/p" "${2:-rtl/sf_comp.v}" | head -1; }
cdef() { sed -n "s/^#define $1 \([0-9]*\)$/\1/p" cmodel/sf_arith.h cmodel/sf_chip.h | head -1; }
for pair in W:SF_W_DEFAULT ROUND:SF_ROUND_DEFAULT TAG_W:SF_TAG_W_DEFAULT; do
  r=$(rdef "${pair%%:*}") c=$(cdef "${pair#*:}")
  if [[ -n $r && $r == "$c" ]]; then pass "param-default-${pair%%:*}" "rtl/sf_comp.v ${pair%%:*} = $r = ${pair#*:}"
  else fail "param-default-${pair%%:*}" "rtl/sf_comp.v says '${r:-?}', the C model's ${pair#*:} '${c:-?}'"; fi
done
# the comparison can fail: a copy of the RTL with another default W does not match
sed 's/^\( *parameter W *= *\)16/\112/' rtl/sf_comp.v >"$T/sf_comp_w12.v"
if [[ $(rdef W "$T/sf_comp_w12.v") == 12 && $(rdef W "$T/sf_comp_w12.v") != "$(cdef SF_W_DEFAULT)" ]]; then
  pass param-default-check-fails "an RTL whose default W is 12 disagrees with SF_W_DEFAULT $(cdef SF_W_DEFAULT)"
else fail param-default-check-fails "the changed default was not seen"; fi
((fails == 0))
