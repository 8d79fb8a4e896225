#!/usr/bin/env bash
# vectors.sh — test vectors for a gate-array prototype of one chip (make vectors,
# docs/sim.md "Vectors"; file format: docs/vectors.md).
#
#   sim/vectors.sh VECGEN SIM OUTDIR [--no-cover]
#
# Vector sets (one folder each: in.hex, exp.hex, meta.txt; $readmemh-readable, one
# cycle a line, every input port and every expected output, 'x' = don't care):
#   chip_w<W>r<R>/     tb/icarus/chip_vecgen's scenario: reset, directed extremes in
#                      both modes and both front orders at full rate, tiny frames back
#                      to back each with its own configuration, random valid
#                      semiframes with gaps on both inputs and output backpressure,
#                      arbitrary values (saturation), a reset mid-frame, lines of
#                      unequal length (stat_sync_err), a tag skew either way and a
#                      frame without SOF (stat_drop)
#   scene_<name>/      beats from a rendered scene: the root chip's two inputs (the
#                      C-model composites of its low and high subtrees, semiframe-sim
#                      --root-inputs) with the scene's front bit, under random stalls
#   all_w<W>r<R>/      the two back to back, each after its own reset
#   topup_w<W>r<R>/    the stuck-at top-up segments (tb/icarus/chip_topup, sim/topup.txt)
#   prod_w<W>r<R>/     all_w<W>r<R> followed by the top-up: the production set
#   tree_3x1x1/        a small tree (3 leaves, 2 chips; the default scene's blocks at
#                      32x24, two frames, tags 0 and 1): tb/icarus/treevec.c, replayed by
#                      tb/icarus/replay_tb.v -DSF_TREE
#   tree_2x2x2_culled/ 6 of 8 blocks (5 chips), perspective front bits per chip, TAG_W 2,
#                      three frames
# Each set is first checked by `semiframe vec` (the format: fields, digits, cycle and
# beat counts; vectors/sf_vec.h), then replayed four-state under Icarus
# (tb/icarus/replay_tb.v: an X on a checked output fails; the bench takes the field
# order, parameters, cycle and beat counts from meta.txt and checks them), a copy with one expected
# bit flipped must fail, and (unless
# --no-cover) the sets' toggle coverage of the chip is measured with Verilator
# (--coverage-toggle over the same bench, tb/icarus/vec_cov_main.cpp) into OUTDIR/coverage.txt.
#
# Environment: VEC_W (16), VEC_ROUND (1), VEC_SCALE (4: length of the random segments),
# VEC_SCENE (scene file; default the built-in scene), VEC_SIZE (96x64: its image).
# Prints PASS/FAIL lines (tests/run_all.sh format); exit status 1 on any FAIL.
set -uo pipefail
vecgen=$1 sim=$2 out=$3
cover=1
[[ ${4:-} == --no-cover ]] && cover=0
W=${VEC_W:-16} R=${VEC_ROUND:-1} SCALE=${VEC_SCALE:-4} SIZE=${VEC_SIZE:-96x64}
BUILD=${BUILD:-build}
. "$(dirname "$0")/../scripts/lib.sh"
mapfile -t rtl < <(rtl_files sf_comp.files)
mkdir -p "$out"
meta() { awk -v k="$2" '$1 == k { print $2 }' "$1/meta.txt"; }
progress() { [[ -t 2 || -n ${VEC_PROGRESS:-} ]] && echo "vectors: $*" >&2; return 0; }

# 1. the vector sets
sets=()
d=$out/chip_w${W}r$R
progress "directed + random set -> $d"
if "$vecgen" --w "$W" --round "$R" --seed 5 --scale "$SCALE" --out "$d" >/dev/null; then
  sets+=("$d")
else
  fail vectors-gen "chip_vecgen --w $W --round $R failed"
fi
scene_arg=--default
[[ -n ${VEC_SCENE:-} ]] && scene_arg=$VEC_SCENE
sname=$(basename "${VEC_SCENE:-default}" .ini)
ri=$out/scene_$sname.inputs
progress "rendering $sname at $SIZE for the root chip's inputs"
if "$sim" "$scene_arg" --model-only --quiet --set "chip.W=$W" --set "chip.round=$R" \
     --set "image.width=${SIZE%x*}" --set "image.height=${SIZE#*x}" --root-inputs "$ri" --out "$ri/run" >/dev/null; then
  bf=$(awk '$1 == "b_front" { print $2 }' "$ri/root.txt")
  d=$out/scene_$sname
  if "$vecgen" --w "$W" --round "$R" --seed 7 --a "$ri/a.sfs" --b "$ri/b.sfs" --b-front "$bf" --out "$d" >/dev/null; then
    sets+=("$d")
  else
    fail vectors-gen-scene "chip_vecgen --a/--b on $ri failed"
  fi
else
  fail vectors-gen-scene "semiframe-sim $scene_arg --root-inputs failed"
fi

# The sets back to back as one (each starts with its own reset): the prototype's whole
# run, and the one the coverage is measured on (a sticky flag set in the first set is
# cleared by the second's reset, so it is seen going both ways).
if ((${#sets[@]} == 2)); then
  all=$out/all_w${W}r$R
  mkdir -p "$all"
  for f in in exp; do
    { grep '^//' "${sets[0]}/$f.hex"; grep -hv '^//' "${sets[0]}/$f.hex" "${sets[1]}/$f.hex"; } >"$all/$f.hex"
  done
  c0=$(meta "${sets[0]}" CYCLES) c1=$(meta "${sets[1]}" CYCLES)
  b0=$(meta "${sets[0]}" BEATS_OUT) b1=$(meta "${sets[1]}" BEATS_OUT)
  grep -v -e '^CYCLES' -e '^BEATS_OUT' "${sets[0]}/meta.txt" >"$all/meta.txt"
  printf 'CYCLES %d\nBEATS_OUT %d\n' $((c0 + c1)) $((b0 + b1)) >>"$all/meta.txt"
  sets+=("$all")
fi

# The top-up (docs/fault.md, "Top-up"): directed segments for the stuck-at faults the
# sets above leave undetected, from the committed recipe (TOPUP: tb/icarus/chip_topup,
# TOPUP_RECIPE: sim/topup.txt), alone (topup_w<W>r<R>) and appended to the combined set
# (prod_w<W>r<R>, the production set make faultsim grades).
TOPUP=${TOPUP:-$BUILD/chip/chip_topup} TOPUP_RECIPE=${TOPUP_RECIPE:-sim/topup.txt}
if [[ -x $TOPUP && -f $TOPUP_RECIPE && -n ${all:-} ]]; then
  tu=$out/topup_w${W}r$R
  progress "top-up segments ($TOPUP_RECIPE) -> $tu"
  if "$TOPUP" --w "$W" --round "$R" --recipe "$TOPUP_RECIPE" --out "$tu" >/dev/null; then
    sets+=("$tu")
    pd=$out/prod_w${W}r$R
    mkdir -p "$pd"
    for f in in exp; do
      { grep '^//' "$all/$f.hex"; grep -hv '^//' "$all/$f.hex" "$tu/$f.hex"; } >"$pd/$f.hex"
    done
    grep -v -e '^CYCLES' -e '^BEATS_OUT' "$all/meta.txt" >"$pd/meta.txt"
    printf 'CYCLES %d\nBEATS_OUT %d\n' $(($(meta "$all" CYCLES) + $(meta "$tu" CYCLES))) \
      $(($(meta "$all" BEATS_OUT) + $(meta "$tu" BEATS_OUT))) >>"$pd/meta.txt"
    sets+=("$pd")
  else
    fail vectors-gen-topup "chip_topup --recipe $TOPUP_RECIPE failed"
  fi
fi

# vec_check DIR: the set is well-formed (semiframe vec), as a PASS/FAIL line
VECCHECK=${VECCHECK:-$BUILD/bin/semiframe-vec}
vec_check() {
  local msg
  if msg=$("$VECCHECK" "$1" 2>&1); then pass "vectors-format $(basename "$1")" "${msg#"$1": }"
  else fail "vectors-format $(basename "$1")" "$msg"; fi
}

# 2. four-state replay under Icarus
vvp=$out/replay_w${W}r$R.vvp
log=$(iverilog -g2005 -Wall -P replay_tb.W="$W" -P replay_tb.ROUND="$R" -o "$vvp" \
      tb/icarus/replay_tb.v "${rtl[@]}" 2>&1)
if [[ $? -ne 0 || -n $log ]]; then
  fail vectors-icarus-build "iverilog: ${log:-failed}"
  exit 1
fi
replay() { vvp -n "$vvp" +vec="$1" +name="$2"; } # cycles and beats from the set's meta.txt
for d in "${sets[@]}"; do
  vec_check "$d"
  progress "Icarus replay of $d ($(meta "$d" CYCLES) cycles)"
  res=$(replay "$d" "vectors-icarus $(basename "$d")")
  grep -E '^(PASS|FAIL|    )' <<<"$res"
  grep -q '^FAIL' <<<"$res" && fails=$((fails + 1))
done

# 3. one flipped expected bit must fail: bit 0 of m_tdata on the line of the 100th
# output beat of the scene set (a line whose m_tvalid digit is 1: tdata is checked)
if ((${#sets[@]} >= 2)); then
  src=${sets[1]} fl=$out/flipped
  flipped_line=$("$(dirname "$0")/../scripts/vec_flip.sh" "$src" "$fl" 100)
  res=$(replay "$fl" "vectors-icarus flipped")
  n=$(grep -c 'm_axis_tdata' <<<"$res")
  if grep -q '^FAIL vectors-icarus flipped' <<<"$res" && [[ $n == 1 ]]; then
    pass vectors-flipped-bit-fails "one flipped expected bit (exp.hex line $flipped_line) -> replay FAILs with exactly that mismatch"
  else
    fail vectors-flipped-bit-fails "a flipped expected bit was not reported exactly once: $(head -3 <<<"$res")"
  fi
fi

# 4. small trees: the default scene cut into blocks, the netlist from semiframe treegen,
# vectors from tb/icarus/treevec.c, replayed by tb/icarus/replay_tb.v -DSF_TREE, each with its
# own flipped-bit canary:
#   3x1x1 (leaves 1 | 2: an uneven split, 2 chips), the scene's own front bits, 2 frames;
#   2x2x2 culled to 6 leaves (5 chips, leaves of depth 2 and 3), perspective front bits
#   given per chip (the path bits in the leaves' tuser), TAG_W 2, 3 frames (a tag wrap)
TREEVEC=${TREEVEC:-$BUILD/chip/treevec} TREEGEN=${TREEGEN:-$BUILD/bin/semiframe-treegen}
RENDER=${RENDER:-$BUILD/bin/semiframe-render}
# tree_case NAME GRID KEEP|scene WxH TREEVEC-ARGS...: one tree set and its canary
tree_case() {
  local name=$1 tg=$2 keep=$3 size=$4; shift 4
  local td=$out/tree_$name
  progress "small tree $name: render, netlist, vectors, Icarus replay"
  if ! "$RENDER" --default --set "blocks.grid=${tg//x/,}" --set "chip.W=$W" --set "chip.round=$R" \
       --set "image.width=${size%x*}" --set "image.height=${size#*x}" --out "$td.inputs" >/dev/null; then
    fail "vectors-tree-gen $name" "semiframe-render of the default scene at grid $tg failed"; return
  fi
  tv() { awk -v k="$1" '$1 == k { print $2 }' "$td.inputs/tree.txt"; }
  local fargs=()
  if [[ $keep == scene ]]; then
    keep=$(tv keep)
    fargs=(--view-sign "$(tv view_sign)")
    [[ $(tv persp_en) == 1 ]] && fargs+=(--persp-en 1 --front-bits "$(tv node_front)")
  fi
  mkdir -p "$td"
  if ! "$TREEGEN" --grid "$tg" --keep "$keep" --w "$W" --round "$R" --out "$td/sf_tree.v" ||
     ! "$TREEVEC" --grid "$tg" --keep "$keep" --round "$R" --leaves "$td.inputs/semiframes" "${fargs[@]}" "$@" \
         --seed 9 --out "$td" >/dev/null ||
     ! "$TREEVEC" --grid "$tg" --keep "$keep" --round "$R" --leaves "$td.inputs/semiframes" "${fargs[@]}" "$@" \
         --seed 9 --flip-beat 100 --out "$td.flipped" >/dev/null; then
    fail "vectors-tree-gen $name" "treegen/treevec for $tg keep $keep failed"; return
  fi
  local tvvp=$td/replay.vvp tp=() k log res
  for k in W ROUND N NC TAG_W LEAF_TU; do tp+=(-P "replay_tb.$k=$(meta "$td" "$k")"); done
  log=$(iverilog -g2005 -Wall "${tp[@]}" -o "$tvvp" -DSF_TREE tb/icarus/replay_tb.v "$td/sf_tree.v" "${rtl[@]}" 2>&1)
  if [[ $? -ne 0 || -n $log ]]; then
    fail "vectors-tree-build $name" "iverilog: ${log:-failed}"; return
  fi
  vec_check "$td"
  res=$(vvp -n "$tvvp" +vec="$td" +name="vectors-icarus tree_$name")
  grep -E '^(PASS|FAIL|    )' <<<"$res"
  grep -q '^FAIL' <<<"$res" && fails=$((fails + 1))
  res=$(vvp -n "$tvvp" +vec="$td.flipped" +name="tree flipped")
  if grep -q '^FAIL tree flipped' <<<"$res" && [[ $(grep -c 'm_axis_tdata' <<<"$res") == 1 ]]; then
    pass "vectors-tree-flipped-bit-fails $name" "tree $name: one flipped expected bit (root beat 100) -> replay FAILs with exactly that mismatch"
  else
    fail "vectors-tree-flipped-bit-fails $name" "tree $name: a flipped expected bit was not reported exactly once: $(head -3 <<<"$res")"
  fi
}
tg=${VEC_TREE_GRID:-3x1x1}
tree_case "$tg" "$tg" scene 32x24 --frames 2
tree_case 2x2x2_culled 2x2x2 10110111 16x12 --persp-en 1 --front-bits 10110 --tag-w 2 --frames 3

# 4b. every set as STIL (vectors.stil beside its files), read back file for file
for d in "$out"/*/; do
  d=${d%/}
  [[ -f $d/meta.txt ]] || continue
  if "$VECCHECK" --quiet --stil "$d/vectors.stil" "$d" && "$VECCHECK" --quiet --from-stil "$d/stil-back" "$d/vectors.stil" &&
    for f in meta.txt in.hex exp.hex; do cmp -s <(grep -v '^//' "$d/$f") "$d/stil-back/$f" || exit 1; done; then
    pass "vectors-stil $(basename "$d")" "$d/vectors.stil ($(stat -c %s "$d/vectors.stil") bytes) read back file for file"
  else
    fail "vectors-stil $(basename "$d")" "the set read back from $d/vectors.stil differs"
  fi
  rm -rf "$d/stil-back"
done

# 5. toggle coverage of the chip by the chip sets (Verilator, same bench)
if ((cover)); then
  cdir=$BUILD/sim-vectors/cov-w${W}r$R
  bin=$cdir/Vreplay
  stale=0
  [[ -x $bin ]] || stale=1
  for s in "${rtl[@]}" tb/icarus/replay_tb.v tb/icarus/vec_check.vh tb/icarus/vec_cov_main.cpp "$0"; do [[ $s -nt $bin ]] && stale=1; done
  if ((stale)); then
    progress "Verilator coverage build of the replay bench (W=$W ROUND=$R), once"
    mkdir -p "$cdir"
    top=$(pwd)
    if ! nice verilator --cc --exe --build --timing --coverage-toggle -j 2 -Wno-fatal -Wno-lint -Wno-style \
         --top-module replay_tb -GW="$W" -GROUND="$R" -Irtl --Mdir "$cdir/obj" -o "$top/$bin" \
         -MAKEFLAGS "OPT_FAST=-O1 OPT_SLOW=-O1 OPT_GLOBAL=-O1" \
         tb/icarus/replay_tb.v "${rtl[@]}" "$top/tb/icarus/vec_cov_main.cpp" >"$cdir/build.log" 2>&1; then
      fail vectors-coverage "Verilator build failed, see $cdir/build.log"
      exit 1
    fi
  fi
  d=${all:-${sets[${#sets[@]} - 1]}} # the combined set
  "$bin" +vec="$d" +name=cov +cov="$d/coverage.dat" >"$cdir/run.log" 2>&1
  dats=("$d/coverage.dat")
  # Each toggle point is one bit of one signal of the chip (page v_toggle/..., "h" =
  # an instance under TOP.replay_tb.dut): its count is the number of times it
  # changed, so >= 2 means it went both ways.
  awk -v out="$out/coverage.txt" '
    BEGIN { A = sprintf("%c", 1); B = sprintf("%c", 2) }
    /^C / {
      q1 = index($0, "\047"); rest = substr($0, q1 + 1); q2 = index(rest, "\047")
      key = substr(rest, 1, q2 - 1); cnt = substr(rest, q2 + 2) + 0
      if (!index(key, A "page" B "v_toggle/")) next
      if (!index(key, A "h" B "TOP.replay_tb.dut")) next
      sum[key] += cnt
    }
    END {
      for (k in sum) {
        tot++; if (sum[k] >= 1) one++; if (sum[k] >= 2) two++
        else { n = split(k, p, A); nm = ""; h = ""
               for (i = 1; i <= n; i++) { split(p[i], kv, B); if (kv[1] == "o") nm = kv[2]; if (kv[1] == "h") h = kv[2] }
               miss[h "." nm] = sum[k] }
      }
      printf "toggle points (signal bits) of the chip: %d\n", tot > out
      printf "toggled at least once: %d (%.2f%%)\n", one, 100 * one / tot > out
      printf "toggled both ways (>= 2 changes): %d (%.2f%%)\n", two, 100 * two / tot > out
      printf "bits not toggled both ways (changes):\n" > out
      for (m in miss) printf "  %s %d\n", m, miss[m] > out
      printf "%d %d %d\n", tot, one, two
    }' "${dats[@]}" >"$out/coverage.sum"
  read -r tot one two <"$out/coverage.sum"
  if [[ -n ${tot:-} ]] && ((tot > 0)); then
    pass vectors-coverage "toggle coverage of sf_comp (W=$W ROUND=$R) over $(basename "$d") ($(meta "$d" CYCLES) cycles): $two of $tot bits both ways ($(awk -v a="$two" -v b="$tot" 'BEGIN{printf "%.1f", 100*a/b}')%), $one at least once; details $out/coverage.txt"
  else
    fail vectors-coverage "no toggle points found (see ${dats[*]})"
  fi
fi
((fails == 0))
