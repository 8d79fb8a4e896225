#!/usr/bin/env bash
# soak_build.sh --grid G [--w W] [--round R] [--plain] — build the soak binary for one tree.
#
# The tree is the harness's own build (tb/tree_build.sh --checked --opt fast: treegen's
# netlist, every chip sf_comp_checked with protocol monitors on all three stream ports,
# so the whole soak runs under the monitors; --plain keeps sf_comp, about 1.5x faster),
# linked with the soak's C side instead of the tree harness's: tb/reliab/soak_tb.c, the
# tree harness (tb/tree_tb.c) with its tree_tb_main weakened so that the soak's replaces
# it, and the C model. Prints the binary's path. Needs `make tree-tools` done
# (mk/reliab.mk does it).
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

# replace FILE.new FILE: keep FILE's timestamp when its content did not change
replace() { if cmp -s "$1" "$2"; then rm "$1"; else mv "$1" "$2"; fi; }
cflags=(-std=c11 -D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE -Wall -Wextra -Werror -O3 -march=native -Icmodel -Itb)
gcc "${cflags[@]}" -c tb/reliab/soak_tb.c -o "$S/soak_tb.o.new" && replace "$S/soak_tb.o.new" "$S/soak_tb.o"
objcopy --weaken-symbol=tree_tb_main "$T/obj-fast/tree_tb.o" "$S/tree_tb_weak.o.new" && replace "$S/tree_tb_weak.o.new" "$S/tree_tb_weak.o"
# soak_tb.o first: the linker takes tree_tb_main from the first member that defines it
objs=("$S/soak_tb.o" "$S/tree_tb_weak.o")
for c in sf_err sf_kd sf_kd_text sf_frame sf_file sf_tree sf_randframe; do objs+=("$T/obj-fast/cmodel/$c.o"); done
lib=$S/libsoak.a
stale=0
[[ -f $lib ]] || stale=1
for o in "${objs[@]}"; do [[ $o -nt $lib ]] && stale=1; done
if ((stale)); then rm -f "$lib" && ar rcs "$lib" "${objs[@]}"; fi

chk=(--checked)
((plain)) && chk=()
TREE_NO_MAKE=1 exec tb/tree_build.sh --grid "$grid" --w "$w" --round "$round" "${chk[@]}" --opt fast \
  --harness "$lib" --tag soak --quiet
