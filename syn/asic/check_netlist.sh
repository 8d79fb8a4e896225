#!/usr/bin/env bash
# check_netlist.sh NETLIST.v LIBERTY RTL_DIR TOP — checks a gate-level netlist of the flow
# (synthesis/TOP.rtlnopwr.v) against its RTL and its cell library:
#   - the netlist parses as Verilog with the library's cells as black boxes, and Yosys's
#     `check` finds no undriven and no multiply driven net in it;
#   - TOP has exactly the RTL's ports, with the same directions and widths;
#   - every instance is a cell of the library, and there is at least one flip-flop;
#   - no instance is a latch (a cell with a liberty "latch" group).
# Prints one line "ok: ..." and exits 0, or names the first problem and exits 1.
set -euo pipefail
[[ $# -eq 4 ]] || { echo "usage: check_netlist.sh NETLIST.v LIBERTY RTL_DIR TOP" >&2; exit 2; }
net=$1 lib=$2 rtl=$3 top=$4
fail() { echo "check_netlist.sh: $net: $*" >&2; exit 1; }
[[ -s $net ]] || fail "missing or empty"
[[ -s $lib ]] || fail "cell library $lib missing"
command -v yosys >/dev/null || fail "yosys not found"
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# Ports as "direction width name", sorted, from the RTL and from the netlist.
mapfile -t srcs < <(ls "$rtl"/*.v)
yosys -q -p "read_verilog -DSYNTHESIS ${srcs[*]}; hierarchy -top $top; tee -q -o $tmp/rtl.ports portlist $top" \
  >/dev/null 2>"$tmp/rtl.err" || fail "RTL in $rtl does not elaborate: $(head -n 3 "$tmp/rtl.err")"
yosys -q -p "read_liberty -lib $lib; read_verilog $net; hierarchy -top $top; tee -q -o $tmp/net.out portlist $top; \
  tee -q -o $tmp/net.check check" >/dev/null 2>"$tmp/net.err" \
  || fail "does not parse: $(head -n 3 "$tmp/net.err")"
ports() { awk '$1 == "input" || $1 == "output" || $1 == "inout" { print }' "$1" | sort; }
ports "$tmp/rtl.ports" >"$tmp/a"
ports "$tmp/net.out" >"$tmp/b"
[[ -s $tmp/a ]] || fail "no ports found in the RTL of $top"
if ! cmp -s "$tmp/a" "$tmp/b"; then
  fail "ports differ from the RTL (< RTL, > netlist): $(diff "$tmp/a" "$tmp/b" | grep '^[<>]' | head -n 4 | tr '\n' ' ')"
fi
nports=$(wc -l <"$tmp/a")
if grep -q "Warning:" "$tmp/net.check"; then
  fail "yosys check: $(grep -m1 -A1 'Warning:' "$tmp/net.check" | tr -s ' \n' ' ')"
fi

# Cell types used, and the library's cells (all, flip-flops, latches).
awk '/^[ \t]*cell *\(/ { gsub(/[()" \t{]|cell/, ""); name = $0; all[name] = 1 }
     /^[ \t]*ff *\(/ && name != "" { ff[name] = 1 }
     /^[ \t]*latch *\(/ && name != "" { lt[name] = 1 }
     END { for (c in all) print "cell", c; for (c in ff) print "ff", c; for (c in lt) print "latch", c }' \
  "$lib" >"$tmp/lib.cells"
awk '/^[ \t]*[A-Za-z_][A-Za-z0-9_]* +[A-Za-z_][A-Za-z0-9_$]* *\(/ && $1 != "module" { print $1 }' "$net" \
  | sort | uniq -c >"$tmp/used"
[[ -s $tmp/used ]] || fail "no cell instances"
ninst=0 nff=0
while read -r n c; do
  grep -qx "cell $c" "$tmp/lib.cells" || fail "instance of '$c', not a cell of $(basename "$lib")"
  grep -qx "latch $c" "$tmp/lib.cells" && fail "$n instance(s) of latch cell $c"
  grep -qx "ff $c" "$tmp/lib.cells" && nff=$((nff + n))
  ninst=$((ninst + n))
done <"$tmp/used"
((nff > 0)) || fail "no flip-flop"
echo "ok: $ninst cells ($nff flip-flops, no latch), $nports ports as in the RTL"
