#!/usr/bin/env bash
# soak_build.sh --grid G [--w W] [--round R] [--plain] — build the soak binary for one tree.
#
# The tree is the harness's own build (tb/tree_build.sh --checked --opt fast: treegen's
# netlist, every chip sf_comp_checked with protocol monitors on all three stream ports,
# so the whole soak runs under the monitors; --plain keeps sf_comp, about 1.5x faster),
# linked with the soak's C side instead of the tree harness's: tb/reliab/soak_tb.c, the
# tree harness (tb/tree_tb.c) with its tree_tb_main weakened so that the soak's replaces
# it, and the C model: build/soak/libsoak.a, which mk/tb.mk makes. Prints the binary's
# path.
set -euo pipefail
grid= w=16 round=1 plain=0
while (($#)); do
  case $1 in
    --plain) plain=1; shift ;;
    --grid) grid=$2; shift 2 ;;
    --w) w=$2; shift 2 ;;
    --round) round=$2; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "soak_build.sh: $1: unknown option (--help)" >&2; exit 2 ;;
  esac
done
[[ -n $grid ]] || { echo "soak_build.sh: --grid is required (--help)" >&2; exit 2; }
BUILD=${BUILD:-build}
T=$BUILD/tree
S=$BUILD/soak
mkdir -p "$S"

lib=$BUILD/soak/libsoak.a
[[ -f $lib ]] || { echo "soak_build.sh: $lib missing (make test-soak-smoke builds it)" >&2; exit 1; }

chk=(--checked)
((plain)) && chk=()
TREE_NO_MAKE=1 exec tb/tree_build.sh --grid "$grid" --w "$w" --round "$round" "${chk[@]}" --opt fast \
  --harness "$lib" --tag soak --quiet
