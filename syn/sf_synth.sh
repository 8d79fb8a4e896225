#!/usr/bin/env bash
# sf_synth.sh — one synthesis run of the chip, results written as key=value lines.
#
#   sf_synth.sh generic W ROUND OUT [PARAM=VALUE ...]
#       Yosys generic synthesis of sf_comp: cell counts by type, flip-flops, a NAND2-equivalent
#       estimate, the logic depth of the slowest stage; fails if any latch is inferred.
#   sf_synth.sh ice40 DEV W ROUND OUT [PARAM=VALUE ...]      DEV = hx8k | up5k
#       synth_ice40 of sf_comp alone (LUTs, carries, FFs, DSPs: the chip's cost), then the
#       pin-fitting wrapper syn/sf_ice40_top.v through synth_ice40 + nextpnr-ice40 (post-route
#       Fmax, device utilisation). up5k uses the SB_MAC16 DSPs (synth_ice40 -dsp), hx8k has none.
#   sf_synth.sh latency W ROUND OUT [PARAM=VALUE ...]
#       Icarus simulation of syn/sf_latency_tb.v: measured cycles from the joined input
#       handshake to the output beat (and the chip's declared LATENCY).
#
# PARAM=VALUE pairs are extra sf_comp parameters (e.g. a multiplier pipeline depth); they are
# set with Yosys chparam on sf_comp, so the wrapper needs no knowledge of them.
# Logs and netlists go beside OUT (OUT.d/). Environment: SF_RTL (directory of the chip's
# Verilog, default rtl), SF_SEEDS (nextpnr seeds, default "1 2 3"; the best Fmax is kept),
# SF_FREQ (nextpnr target MHz, default 100), SF_PNR_TIMEOUT (seconds per nextpnr run, default
# 1200; a run that does not finish is recorded as fit=no, "not routed").
set -euo pipefail

die() { echo "sf_synth.sh: $*" >&2; exit 1; }
[[ $# -ge 1 ]] || die "usage: sf_synth.sh generic|ice40|latency ... (see the header of this file)"
[[ ${1:-} == --help || ${1:-} == -h ]] && { sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'; exit 0; }

RTL=${SF_RTL:-rtl}
SYN=$(dirname "$0")   # relative, so that the commands recorded in the report carry no machine path
# the chip's sources: the one file list, rtl/sf_comp.files
[[ -f $RTL/sf_comp.files ]] || die "$RTL/sf_comp.files: missing (the chip's file list)"
mapfile -t srcs < <(sed -e '/^#/d' -e '/^$/d' -e "s|^|$RTL/|" "$RTL/sf_comp.files")
((${#srcs[@]})) || die "$RTL/sf_comp.files: no Verilog sources"
read_rtl="read_verilog -I$RTL ${srcs[*]}"

mode=$1; shift
if [[ $mode == ice40 ]]; then dev=${1:-}; shift || true; fi
[[ $# -ge 3 ]] || die "usage: sf_synth.sh $mode${dev:+ $dev} W ROUND OUT [PARAM=VALUE ...]"
W=$1 ROUND=$2 OUT=$3; shift 3
[[ $W =~ ^[0-9]+$ ]] && ((W >= 8 && W <= 24)) || die "W=$W: lane width must be 8..24"
[[ $ROUND == 0 || $ROUND == 1 ]] || die "ROUND=$ROUND: must be 0 or 1"
chp="chparam -set W $W -set ROUND $ROUND"
extra=""
for p in "$@"; do
  [[ $p =~ ^[A-Z_][A-Z0-9_]*=[0-9]+$ ]] || die "$p: extra parameters are NAME=integer"
  chp+=" -set ${p%%=*} ${p#*=}"; extra+=" $p"
done
D=$OUT.d
mkdir -p "$D"
: >"$OUT.tmp"
emit() { echo "$1=$2" >>"$OUT.tmp"; }
emit mode "$mode"; emit W "$W"; emit ROUND "$ROUND"; emit params "${extra# }"
# Which chip was measured: the last commit touching its sources, "+" if the tree differs.
emit rtl_rev "$("$SYN/../scripts/chip_rev.sh" "$RTL")"

# Yosys stat lines "     $_AND_    123" -> "cell.$_AND_=123"
stat_cells() { awk '/Number of cells:/{on=1; next} on && NF==2 && $1 ~ /^[$A-Za-z]/ {print "cell." $1 "=" $2} on && NF==0 {on=0}' "$1"; }

case $mode in
generic)
  # Flatten so that one module holds every gate; ltp -noff then measures the deepest
  # combinational path between flip-flops/ports (the slowest pipeline stage), in gates.
  script="$read_rtl; $chp sf_comp; synth -flatten -top sf_comp; \
select -assert-none t:\$dlatch t:\$adlatch t:\$dlatchsr t:\$_DLATCH_* t:\$_DLATCHSR_*; \
tee -o $D/stat.txt stat; tee -o $D/ltp.txt ltp -noff"
  emit yosys_cmd "yosys -p '${script//$D/OUT.d}'"
  yosys -q -l "$D/yosys.log" -p "$script" >/dev/null 2>&1 \
    || { grep -iE 'error|assertion' "$D/yosys.log" | head -n 5 >&2; die "yosys generic W=$W ROUND=$ROUND failed (log $D/yosys.log)"; }
  stat_cells "$D/stat.txt" >>"$OUT.tmp"
  depth=$(sed -n 's/.*Longest topological path in .* (length=\([0-9]*\)).*/\1/p' "$D/ltp.txt" | head -n 1)
  emit depth "${depth:-?}"
  emit latches 0
  ;;
ice40)
  case $dev in
    hx8k) dsp="" pnrdev="--hx8k --package ct256" pcf=$SYN/hx8k_ct256.pcf ;;
    up5k) dsp="-dsp" pnrdev="--up5k --package sg48" pcf=$SYN/up5k_sg48.pcf ;;
    *) die "$dev: device must be hx8k or up5k" ;;
  esac
  emit dev "$dev"
  rm -f "$D"/pnr-seed*.log "$D"/top-seed*.asc   # no stale seeds from an earlier run
  # 1) the chip alone: what one compositing node costs in this fabric.
  s1="$read_rtl; $chp sf_comp; synth_ice40 $dsp -top sf_comp; tee -o $D/chip_stat.txt stat"
  rc=0; yosys -q -l "$D/chip.log" -p "$s1" >/dev/null 2>&1 || rc=$?
  if ((rc >= 128)); then
    # A crash of the tool (Yosys 0.23's ice40_dsp segfaults on some small multipliers) is
    # recorded as the result of this configuration rather than stopping the whole flow.
    emit fit no; emit fit_error "Yosys crashed (signal $((rc - 128))) in synth_ice40 $dsp; see $D/chip.log"
    emit yosys_cmd "yosys -p '${s1//$D/OUT.d}'"
    mv "$OUT.tmp" "$OUT"; exit 0
  fi
  ((rc == 0)) || die "synth_ice40 of sf_comp failed (log $D/chip.log)"
  stat_cells "$D/chip_stat.txt" | sed 's/^cell\./chip./' >>"$OUT.tmp"
  # 2) the wrapper, placed and routed.
  s2="$read_rtl; read_verilog $SYN/sf_ice40_top.v; $chp sf_comp; chparam -set W $W -set ROUND $ROUND sf_ice40_top; \
synth_ice40 $dsp -top sf_ice40_top -json $D/top.json; tee -o $D/top_stat.txt stat"
  emit yosys_cmd "yosys -p '${s2//$D/OUT.d}'"
  yosys -q -l "$D/top.log" -p "$s2" >/dev/null 2>&1 || die "synth_ice40 of the wrapper failed (log $D/top.log)"
  stat_cells "$D/top_stat.txt" | sed 's/^cell\./top./' >>"$OUT.tmp"
  freq=${SF_FREQ:-100}
  best="" bestseed=""
  for seed in ${SF_SEEDS:-1 2 3}; do
    log=$D/pnr-seed$seed.log
    cmd="nextpnr-ice40 $pnrdev --json $D/top.json --pcf $pcf --freq $freq --seed $seed --timing-allow-fail --asc $D/top-seed$seed.asc"
    if ! timeout "${SF_PNR_TIMEOUT:-1200}" nice nextpnr-ice40 $pnrdev --json "$D/top.json" --pcf "$pcf" --freq "$freq" --seed "$seed" \
      --timing-allow-fail --asc "$D/top-seed$seed.asc" >"$log" 2>&1; then
      # A design larger than the device, or one too congested to route within
      # SF_PNR_TIMEOUT seconds, is a result (recorded), not a broken flow.
      if ! grep -q '^ERROR' "$log"; then
        grep -E "^Info:[[:space:]]+ICESTORM_LC:" "$log" | tail -n 1 | awk '{print "util.ICESTORM_LC=" $3 $4}' >>"$OUT.tmp"
        emit fit no
        emit fit_error "not routed within ${SF_PNR_TIMEOUT:-1200} s (seed $seed)"
        emit pnr_cmd "${cmd//$D/OUT.d}"
        mv "$OUT.tmp" "$OUT"
        exit 0
      fi
      if grep -qE 'Unable to place|no BELs remaining|too many|exceeds|Failed to expand region' "$log"; then
        grep -E "^Info:[[:space:]]+ICESTORM_LC:" "$log" | tail -n 1 | awk '{print "util.ICESTORM_LC=" $3 $4}' >>"$OUT.tmp"
        emit fit no
        emit fit_error "$(grep -m1 -E '^ERROR' "$log" | cut -c1-160)"
        emit pnr_cmd "${cmd//$D/OUT.d}"
        mv "$OUT.tmp" "$OUT"
        exit 0
      fi
      die "nextpnr failed (log $log)"
    fi
    # The last "Max frequency" line is the post-route figure (earlier ones are pre-route).
    f=$(grep -o "Max frequency for clock '[^']*': [0-9.]* MHz" "$log" | tail -n 1 | sed 's/.*: \([0-9.]*\) MHz/\1/')
    [[ -n $f ]] || die "no Max frequency line in $log"
    emit "fmax_seed$seed" "$f"
    if [[ -z $best ]] || awk -v a="$f" -v b="$best" 'BEGIN{exit !(a>b)}'; then best=$f bestseed=$seed; fi
  done
  emit fit yes
  emit pnr_cmd "${cmd//$D/OUT.d}"
  emit fmax "$best"; emit fmax_seed "$bestseed"
  log=$D/pnr-seed$bestseed.log
  for k in ICESTORM_LC ICESTORM_DSP ICESTORM_RAM SB_IO; do
    v=$(grep -E "^Info:[[:space:]]+$k:" "$log" | tail -n 1 | awk '{print $3 $4}' | tr -d ' ' || true)
    emit "util.$k" "${v:-0/0}"
  done
  # The critical register-to-register path of the best run: first source, setup endpoint,
  # and nextpnr's logic/routing split (cell names are Yosys's, derived from the RTL names).
  crit=$(awk '/Critical path report for clock/{on=1; next} on && /Critical path report/{exit}
    on && /Source / && !src {src=$NF} on && /Setup /{dst=$NF} on && /ns logic/{split($0, a, "Info: "); lr=a[2]}
    END {if (src != "") print src " -> " dst " (" lr ")"}' "$log" | sed 's/\.\(Q\|O\|COUT\|RDATA[^ ]*\)\( \|$\)/\2/')
  [[ -n $crit ]] || die "no critical path in nextpnr's log $log"
  emit crit_path "$crit"
  # Second opinion from IceStorm's own timing analyser on the best routed design.
  icetime -d "$dev" -m -t "$D/top-seed$bestseed.asc" >"$D/icetime.log" 2>&1 ||
    die "icetime failed (log $D/icetime.log): $(grep -m1 -i "error\|can't" "$D/icetime.log")"
  ic=$(sed -n 's/^Total path delay: \([0-9.]*\) ns (\([0-9.]*\) MHz).*/\2/p' "$D/icetime.log" | tail -n 1)
  [[ -n $ic ]] || die "icetime printed no path delay (log $D/icetime.log)"
  emit icetime_mhz "$ic"
  ;;
latency)
  vvp_out=$D/latency.vvp
  # Extra sf_comp parameters reach the instance through one macro of named overrides.
  ov=""
  for p in "$@"; do ov+=",.${p%%=*}(${p#*=})"; done
  iverilog -g2005 -o "$vvp_out" -I"$RTL" -s sf_latency_tb -Psf_latency_tb.W="$W" -Psf_latency_tb.ROUND="$ROUND" \
    "-DSF_COMP_EXTRA=$ov" "${srcs[@]}" "$SYN/sf_latency_tb.v" >"$D/iverilog.log" 2>&1 \
    || die "iverilog failed (log $D/iverilog.log)"
  vvp -n "$vvp_out" >"$D/latency.log" 2>&1 || die "latency simulation failed (log $D/latency.log)"
  grep -E '^(latency|declared|beats_per_clock)=' "$D/latency.log" >>"$OUT.tmp" || die "no latency line in $D/latency.log"
  ;;
*) die "$mode: mode must be generic, ice40 or latency" ;;
esac
mv "$OUT.tmp" "$OUT"
