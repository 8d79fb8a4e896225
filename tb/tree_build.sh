#!/usr/bin/env bash
# tree_build.sh — generate and Verilate the chip tree for one topology, cached.
#
#   tb/tree_build.sh --grid GXxGYxGZ [--keep MASK|@FILE] --w W --round R
#                    [--mul-levels L] [--mul-dsp 0|1] [--checked [--check-frame 0]]
#                    [--opt test|fast] [--trace] [--harness LIB --tag NAME]
#                    [--rtl DIR --tag NAME] [--quiet]
#
# Prints the harness binary's path (build/tree/<key>/Vtree) on standard output; its
# options are in `Vtree --help` and docs/tree.md. <key> names the topology and the
# build: g<grid>[-k<mask hash>]-w<W>-r<ROUND>[-m<L>][-dsp][-chk[-noframe]]-<opt>[-trace].
# --checked builds every chip as sf_comp_checked (AXI4-Stream monitors on its three
# ports; a violation prints the cycle, instance and signal and ends the run with $fatal);
# --check-frame 0 leaves out the framing checks, for runs that break framing on purpose.
# --harness LIB links the C archive LIB (which defines tree_tb_main) instead of the
# tree harness's own; --tag NAME adds -NAME to the key (the soak: tb/reliab/soak_build.sh).
# --rtl DIR: modules in DIR replace rtl/'s of the same name (the benchmark's floor
# chips, tb/floor/*; docs/tree.md, "Performance").
# A build is
# redone only when the netlist, the RTL, the harness or the C model changed (only
# relinked when just the C changed); a fresh one prints its wall time on stderr ("built",
# or "relinked" when Verilator had nothing new to write).
# --opt test (default) compiles the C++ at -O1 for the
# tests' many small builds; --opt fast at -O3 -march=native for the benchmark.
# Environment: TREE_VFLAGS, extra Verilator options for an experiment (e.g. "--threads
# 2"); they are not part of the cache key, so give such a build its own BUILD folder.
# Environment: BUILD, the cache folder (default the source tree's build/; an installed
# semiframe sim passes its cache directory); BIN, where semiframe-treegen is (default
# $BUILD/bin); TREE_LIB_DIR, where the harness archives libtree-OPT.a are (default
# $BUILD/tree; installed: the share directory's lib/). Runs from any directory: the
# chip and the harness sources are found beside this script.
set -euo pipefail

grid= keep=all w= round= opt=test trace=0 quiet=0 mul=1 dsp=0 chk=() harness= tag= rtl_over=
while (($#)); do
  case $1 in
    --grid) grid=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    --w) w=$2; shift 2 ;;
    --round) round=$2; shift 2 ;;
    --mul-levels) mul=$2; shift 2 ;;
    --mul-dsp) dsp=$2; shift 2 ;;
    --checked) chk+=(--checked); shift ;;
    --check-frame) chk+=(--check-frame "$2"); shift 2 ;;
    --opt) opt=$2; shift 2 ;;
    --trace) trace=1; shift ;;
    --harness) harness=$2; shift 2 ;;
    --tag) tag=$2; shift 2 ;;
    --rtl) rtl_over=$2; shift 2 ;;
    --quiet) quiet=1; shift ;;
    -h|--help) sed -n '2,/^set -e/p' "$0" | grep '^#' | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "tree_build.sh: $1: unknown option (--help)" >&2; exit 2 ;;
  esac
done
[[ -n $grid ]] || { echo "tree_build.sh: --grid is required (--help)" >&2; exit 2; }
[[ -n $w && -n $round ]] || { echo "tree_build.sh: --w and --round are required (the scene's W and ROUND; --help)" >&2; exit 2; }
if [[ -n $rtl_over ]]; then
  [[ -d $rtl_over ]] || { echo "tree_build.sh: --rtl $rtl_over: not a directory" >&2; exit 2; }
  [[ -n $tag ]] || { echo "tree_build.sh: --rtl needs --tag (the build must not share the real chip's key)" >&2; exit 2; }
fi
case $opt in
  test) opt_c="-O1"; arch=""; vl_opt="" ;;
  fast) opt_c="-O3"; arch="-march=native"; vl_opt="-O3" ;;
  *) echo "tree_build.sh: --opt '$opt': expected test or fast" >&2; exit 2 ;;
esac

top=$(cd "$(dirname "$0")/.." && pwd)   # the source tree, or the installed share folder
in_tree=0
[[ -f $top/Makefile && -f $top/mk/layers.mk ]] && in_tree=1
if [[ -n $rtl_over ]]; then rtl_over=$(cd "$rtl_over" && pwd); fi
if [[ -n $harness ]]; then harness=$(cd "$(dirname "$harness")" && pwd)/$(basename "$harness"); fi
BUILD=${BUILD:-$top/build}
mkdir -p "$BUILD"
BUILD=$(cd "$BUILD" && pwd)
BIN=${BIN:-$BUILD/bin}
TREE_LIB_DIR=${TREE_LIB_DIR:-$BUILD/tree}
# The chip's RTL, searched after --rtl's directory when there is one.
RTL=$top/rtl
rtl_dirs=(${rtl_over:+"$rtl_over"} "$RTL")
# The tree's tools and its C archive (the harness logic and the layers it uses), built
# by mk/tb.mk in a source tree.
if ((in_tree)) && [[ -z ${TREE_NO_MAKE:-} ]]; then
  ${MAKE:-make} -C "$top" -s --no-print-directory tree-tools >&2
fi
treegen=$BIN/semiframe-treegen
lib=${harness:-$TREE_LIB_DIR/libtree-$opt.a}

base=$("$treegen" --grid "$grid" --keep "$keep" --w "$w" --round "$round" --mul-levels "$mul" --mul-dsp "$dsp" "${chk[@]}" --key)
key=$base${tag:+-$tag}-$opt
((trace)) && key=$key-trace
dir=$BUILD/tree/$key
mkdir -p "$dir"
# One build of a key at a time (tests and `make sim` may ask for the same one at once).
exec 9>"$dir/.lock"
flock 9

# Netlist: rewrite only when it changes, so the cache survives re-generation.
"$treegen" --grid "$grid" --keep "$keep" --w "$w" --round "$round" --mul-levels "$mul" --mul-dsp "$dsp" "${chk[@]}" --out "$dir/sf_tree.v.new"
if cmp -s "$dir/sf_tree.v.new" "$dir/sf_tree.v"; then rm "$dir/sf_tree.v.new"; else mv "$dir/sf_tree.v.new" "$dir/sf_tree.v"; fi
info=$("$treegen" --grid "$grid" --keep "$keep" --info)
nleaves=$(awk '$1=="leaves"{print $2}' <<<"$info")
nchips=$(awk '$1=="chips"{print $2}' <<<"$info")
grid_n=$(awk '$1=="grid"{print $2}' <<<"$info")
leaf_tu=$(awk '$1=="leaf_tuser"{print $2}' <<<"$info")
tag_w=$(awk '$1=="tag_w"{print $2}' <<<"$info")
keep_s=all
if [[ $keep != all ]]; then
  if [[ $keep == @* ]]; then keep_s=$(tr -d ' \t\n\r' <"${keep#@}"); else keep_s=$(tr -d ' \t\n\r' <<<"$keep"); fi
fi
cat >"$dir/tree_config.h.new" <<EOC
/* generated by tb/tree_build.sh: the topology compiled into this harness */
#define TREE_GRID "$grid_n"
#define TREE_KEEP "$keep_s"
#define TREE_KEY "$key"
#define TREE_OPT "$opt"
#define TREE_NLEAVES $nleaves
#define TREE_NCHIPS $nchips
#define TREE_W $w
#define TREE_ROUND $round
#define TREE_LEAF_TU $leaf_tu
#define TREE_TAG_W $tag_w
EOC
if cmp -s "$dir/tree_config.h.new" "$dir/tree_config.h"; then rm "$dir/tree_config.h.new"; else mv "$dir/tree_config.h.new" "$dir/tree_config.h"; fi

bin=$dir/Vtree
stamp=$dir/obj/verilated.stamp
# Re-Verilate when the netlist or the RTL changed; otherwise make only recompiles what
# changed on the C++ side (it tracks headers itself) and relinks for a new C archive.
verilate=0 stale=0
vfiles=$dir/obj/Vtree__verFiles.dat
if [[ ! -f $stamp || ! -f $vfiles ]]; then verilate=1; else
  # the sources the last run read, as Verilator recorded them for --skip-identical (its
  # "S" lines: the netlist, the .vlt, every module and include it opened), this script,
  # and any module file that may now shadow one read from a later directory
  srcs=("$0")
  for d in "${rtl_dirs[@]}"; do srcs+=("$d"/*.v); done
  while IFS= read -r s; do srcs+=("$s"); done < <(sed -n 's/^S .*"\(.*\)"$/\1/p' "$vfiles")
  for s in "${srcs[@]}"; do [[ $s -nt $stamp ]] && { verilate=1; break; }; done
fi
if [[ ! -x $bin ]] || ((verilate)); then stale=1; else
  for s in "$dir/tree_config.h" "$top/tb/tree_main.cpp" "$top/tb/tree_tb.h" "$lib"; do [[ $s -nt $bin ]] && { stale=1; break; }; done
fi
if ((stale)); then
  start=$(date +%s.%N)
  # progress: a 64-leaf build takes a minute or more
  if [[ -t 2 ]] && ((!quiet)); then echo "tree_build.sh: building $key ($nleaves leaves, $nchips chips) ..." >&2; fi
  tr_flags=()
  ((trace)) && tr_flags=(--trace-fst --trace-structs)
  adir=$dir
  alib=$(cd "$(dirname "$lib")" && pwd)/$(basename "$lib")
  rm -f "$bin"
  # Verilator's runtime (verilated*.o) is the same for every topology of one flavour:
  # compile it once, and seed each build folder with it after Verilating (make rebuilds
  # it whenever Vtree.mk is newer, and Verilating rewrites Vtree.mk).
  rt=$BUILD/tree/vlrt-$opt
  ((trace)) && rt=$rt-trace
  mkdir -p "$dir/obj"
  fail_build() { echo "tree_build.sh: Verilator build failed, see $dir/build.log:" >&2; tail -20 "$dir/build.log" >&2; exit 1; }
  : >"$dir/build.log"
  if ((verilate)); then
    touch "$dir/.verilate-start"
    nice verilator --cc --exe -Wall -Wno-fatal $vl_opt \
      --x-assign fast --x-initial fast --no-timing ${TREE_VFLAGS:-} "${tr_flags[@]}" \
      --top-module sf_tree --prefix Vtree "${rtl_dirs[@]/#/-I}" "$top/tb/tree_sim.vlt" \
      --Mdir "$adir/obj" -o "$adir/Vtree" \
      -CFLAGS "$opt_c $arch -std=c++14 -I$top/tb -I$adir" \
      "$adir/sf_tree.v" "$top/tb/tree_main.cpp" "$alib" -LDFLAGS "-lm" \
      >>"$dir/build.log" 2>&1 || fail_build
    # Verilator skips a run whose inputs and outputs are unchanged (its
    # --skip-identical): then nothing is rebuilt and this is no full build's time
    [[ $dir/obj/Vtree.mk -nt $dir/.verilate-start ]] || verilate=0
    if [[ -d $rt ]]; then cp "$rt"/*.o "$dir/obj/" 2>/dev/null || true; fi
    touch "$stamp"
  fi
  nice make -C "$dir/obj" -f Vtree.mk -j 2 OPT_FAST="$opt_c" OPT_SLOW=-O1 OPT_GLOBAL="$opt_c" \
    >>"$dir/build.log" 2>&1 || fail_build
  if [[ ! -d $rt ]]; then
    mkdir -p "$rt.tmp" && cp -p "$dir"/obj/verilated*.o "$rt.tmp/" && mv "$rt.tmp" "$rt" 2>/dev/null || rm -rf "$rt.tmp"
  fi
  end=$(date +%s.%N)
  secs=$(awk -v a="$start" -v b="$end" 'BEGIN{printf "%.1f", b-a}')
  # the time of a full build (Verilating and compiling), not of a relink
  if ((verilate)); then
    echo "$secs" >"$dir/build_seconds"
    ((quiet)) || echo "tree_build.sh: built $key in ${secs} s" >&2
  else
    ((quiet)) || echo "tree_build.sh: relinked $key in ${secs} s" >&2
  fi
fi
echo "$bin"
