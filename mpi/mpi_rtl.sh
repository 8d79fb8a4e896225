#!/usr/bin/env bash
# mpi_rtl.sh DIR [--canary] — stream a `semiframe mpi --write-leaves` run's semiframes
# through the Verilator chip tree (docs/mpi.md, "The RTL tree").
#
# For every DIR/frame_NNNN/: reads tree.txt (the grid, keep-mask, W, ROUND and front
# inputs rank 0 wrote), builds (or takes from the cache) that tree with
# tb/tree_build.sh --checked (every chip under the protocol monitors), feeds the
# leaves the ranks wrote to the harness, which also
# checks every root beat against its own C model, and requires the RTL's root stream
# == the root the ranks composited (root.sfs), byte for byte. Prints PASS/FAIL lines.
# --canary also runs frame 0 with the front bits the harness puts in the leaves' SOF tuser inverted,
# which must then differ (shows the comparison can fail).
# Run from the repository root (tb/tree_build.sh expects it).
set -uo pipefail
dir=${1:?usage: mpi/mpi_rtl.sh DIR [--canary]}
canary=${2:-}
fails=0
for f in "$dir"/frame_*/; do
  f=${f%/}
  t=$f/tree.txt
  [[ -f $t ]] || { echo "FAIL rtl $f: no tree.txt"; fails=$((fails + 1)); continue; }
  get() { awk -v k="$1" '$1 == k { print $2 }' "$t"; }
  grid=$(get grid) keep=$(get keep) w=$(get W) round=$(get round) persp=$(get persp_en)
  vs=$(get view_sign) nf=$(get node_front)
  leaves=()
  while read -r _ _ _ _ p; do leaves+=("$f/$p"); done < <(awk '$1 == "leaf"' "$t")
  for p in "${leaves[@]}"; do
    [[ -f $p ]] || { echo "FAIL rtl $f: leaf $p missing (run semiframe mpi with --write-leaves)"; exit 1; }
  done
  [[ $keep == *0* ]] || keep=all
  bin=$(tb/tree_build.sh --grid "$grid" --keep "$keep" --w "$w" --round "$round" --checked --quiet) ||
    { echo "FAIL rtl $f: tree build failed"; fails=$((fails + 1)); continue; }
  front=(--view-sign "$vs")
  ((persp)) && front=(--front-bits "${nf:-0}")
  if "$bin" "${front[@]}" --no-stall --out "$f/rtl_root.sfs" --quiet -- "${leaves[@]}" >"$f/rtl.log" 2>&1 &&
    cmp -s "$f/rtl_root.sfs" "$f/root.sfs"; then
    echo "PASS rtl $(basename "$f"): Verilator tree root == the ranks' distributed root ($grid, $(wc -w <<<"${leaves[*]}") leaves)"
  else
    echo "FAIL rtl $(basename "$f"): Verilator tree root differs from root.sfs (see $f/rtl.log)"
    fails=$((fails + 1))
  fi
  if [[ $canary == --canary && $f == */frame_0000 && $(get mode) == volume ]]; then
    # the harness with every front input inverted (the root chip's among them): its root
    # must differ. (Z mode passes the nearer input whatever the order, so there the
    # front bits decide only ties: the altered-root canary below covers that mode.)
    if ((persp)); then
      wrong=(--front-bits "$(tr 01 10 <<<"$nf")")
    else
      wrong=(--view-sign "$(tr 01 10 <<<"$vs")")
    fi
    "$bin" "${wrong[@]}" --no-stall --out "$f/rtl_wrong.sfs" --quiet -- "${leaves[@]}" >/dev/null 2>&1
    if [[ -f $f/rtl_wrong.sfs ]] && ! cmp -s "$f/rtl_wrong.sfs" "$f/root.sfs"; then
      echo "PASS rtl canary: inverted front inputs give a root that differs from root.sfs"
    else
      echo "FAIL rtl canary: inverted front inputs were not detected"
      fails=$((fails + 1))
    fi
  fi
  if [[ $canary == --canary && $f == */frame_0000 ]]; then
    # one bit of one lane of the last pixel flipped in a copy of the ranks' root
    cp "$f/root.sfs" "$f/root_altered.sfs"
    sz=$(stat -c %s "$f/root.sfs")
    b=$(od -An -tu1 -j $((sz - 1)) -N1 "$f/root.sfs" | tr -d ' ')
    printf "$(printf '\\%03o' $((b ^ 1)))" | dd of="$f/root_altered.sfs" bs=1 seek=$((sz - 1)) conv=notrunc status=none
    if ! cmp -s "$f/rtl_root.sfs" "$f/root_altered.sfs"; then
      echo "PASS rtl canary: a root with one flipped bit differs from the RTL's"
    else
      echo "FAIL rtl canary: a flipped bit in the root went unnoticed"
      fails=$((fails + 1))
    fi
  fi
done
((fails == 0))
