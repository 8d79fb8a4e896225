#!/usr/bin/env bash
# test_tree_tools.sh — the tree's command-line tools: `semiframe stream` (info, diff, gen)
# and `semiframe treegen`, run in their sanitized builds. Bad stream files must give one
# line naming the file and a non-zero status; every crafted fault is made from a file
# that passes first, so each check is shown able to tell the two apart.
set -uo pipefail
BUILD=${BUILD:-build}
BIN=${BIN:-$BUILD/bin}
stream=$BIN/semiframe-stream-san
treegen=$BIN/semiframe-treegen-san
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
SF_TEST_PREFIX="tree tools "
. "$(dirname "$0")/../scripts/lib.sh"

# patch FILE OFFSET HEXBYTES... — overwrite bytes in place
patch() {
  local f=$1 off=$2; shift 2
  local bytes=""
  for b in "$@"; do bytes+="\\x$b"; done
  printf "$bytes" | dd of="$f" bs=1 seek="$off" conv=notrunc status=none
}

# expect_error NAME FILE PATTERN: info must fail with exactly one stderr line naming FILE
expect_error() {
  local name=$1 f=$2 pat=$3
  "$stream" info "$f" >"$tmp/out" 2>"$tmp/err"
  local rc=$? lines
  lines=$(wc -l <"$tmp/err")
  if ((rc != 0)) && ((lines == 1)) && grep -q "^semiframe stream info: $f: .*$pat" "$tmp/err"; then
    pass "$name" "exit $rc, one line: $(cat "$tmp/err")"
  else
    fail "$name" "exit $rc, $lines stderr lines (want 1 matching 'semiframe stream info: $f: ...$pat'): $(head -3 "$tmp/err")"
  fi
}

# A valid W=12 volume stream: 2 bytes per lane, so a lane can exceed 2^12-1.
good=$tmp/good.sfs
"$stream" gen --size 5x3 --w 12 --seed 7 --block 4 --out "$good" || fail gen "gen failed"
if "$stream" info --check "$good" >"$tmp/info" 2>"$tmp/err" && grep -q "5x3, W=12, volume mode, block 4" "$tmp/info" &&
  grep -q "15 pixels" "$tmp/info" && grep -q "0 violating" "$tmp/info"; then
  pass "info valid" "$(head -1 "$tmp/info")"
else
  fail "info valid" "$(cat "$tmp/info" "$tmp/err" | head -5)"
fi

# Faults, each on a fresh copy of the good file.
cp "$good" "$tmp/magic.sfs" && patch "$tmp/magic.sfs" 0 58
expect_error "bad magic" "$tmp/magic.sfs" "bad magic"
head -c -1 "$good" >"$tmp/short.sfs"
expect_error "truncated" "$tmp/short.sfs" "truncated"
cp "$good" "$tmp/long.sfs" && printf '\x00' >>"$tmp/long.sfs"
expect_error "trailing bytes" "$tmp/long.sfs" "trailing bytes"
head -c 40 "$good" >"$tmp/tiny.sfs"
expect_error "shorter than header" "$tmp/tiny.sfs" "shorter than"
cp "$good" "$tmp/lane.sfs" && patch "$tmp/lane.sfs" $((64 + 2 * 5)) 00 10   # pixel 1, lane 1 = 4096
expect_error "lane above max" "$tmp/lane.sfs" "above 2^12-1"
cp "$good" "$tmp/ver.sfs" && patch "$tmp/ver.sfs" 8 02
expect_error "bad version" "$tmp/ver.sfs" "version 2"
cp "$good" "$tmp/w.sfs" && patch "$tmp/w.sfs" 20 1e
expect_error "bad W" "$tmp/w.sfs" "W=30"
cp "$good" "$tmp/mode.sfs" && patch "$tmp/mode.sfs" 21 05
expect_error "bad mode" "$tmp/mode.sfs" "mode 5"
cp "$good" "$tmp/size.sfs" && patch "$tmp/size.sfs" 12 00 00 00 00
expect_error "zero width" "$tmp/size.sfs" "image size"
expect_error "missing file" "$tmp/nonexistent.sfs" "cannot open"

# Invariant: make pixel 0 of a W=8 stream C=1.0 with T=1.0 (one violating pixel).
"$stream" gen --size 4x1 --w 8 --seed 3 --out "$tmp/inv.sfs"
cp "$tmp/inv.sfs" "$tmp/bad_inv.sfs" && patch "$tmp/bad_inv.sfs" 64 ff && patch "$tmp/bad_inv.sfs" 67 ff
"$stream" info "$tmp/inv.sfs" >"$tmp/i0"
"$stream" info "$tmp/bad_inv.sfs" >"$tmp/i1"
"$stream" info --check "$tmp/bad_inv.sfs" >/dev/null
rc=$?
if grep -q ": 0 violating" "$tmp/i0" && grep -q ": 1 violating pixels (first at x=0 y=0)" "$tmp/i1" && ((rc == 1)); then
  pass "invariant count" "$(grep violating "$tmp/i1"), --check exits 1, the unpatched file has 0"
else
  fail "invariant count" "$(grep violating "$tmp/i0" "$tmp/i1") check rc $rc"
fi

# diff: identical 0, different 1 with the right first pixel, other shape 1 with one line
# naming the file (an input error), a missing operand 2 (usage).
cp "$good" "$tmp/same.sfs"
# pixel 7 (x=2 y=1), lane R: flip its lowest bit
off=$((64 + 8 * 7))
cur=$(od -An -tu1 -j "$off" -N1 "$good" | tr -d ' ')
cp "$good" "$tmp/diff.sfs" && patch "$tmp/diff.sfs" "$off" "$(printf '%02x' $((cur ^ 1)))"
"$stream" diff "$good" "$tmp/same.sfs" >/dev/null; r0=$?
"$stream" diff "$good" "$tmp/diff.sfs" >"$tmp/d1"; r1=$?
"$stream" diff "$good" "$tmp/inv.sfs" >/dev/null 2>"$tmp/d2"; r2=$?
"$stream" diff "$good" >/dev/null 2>&1; r3=$?
if ((r0 == 0 && r1 == 1 && r2 == 1 && r3 == 2)) && grep -q "first at x=2 y=1" "$tmp/d1" && [[ $(wc -l <"$tmp/d2") == 1 ]] &&
   grep -q "^semiframe stream diff: $tmp/inv.sfs: " "$tmp/d2"; then
  pass "diff" "identical 0, different 1 ($(cut -c1-90 "$tmp/d1")...), other shape 1, usage 2"
else
  fail "diff" "rc $r0 $r1 $r2 $r3: $(cat "$tmp/d1" "$tmp/d2")"
fi

# gen per block: one file per kept block, carrying its block id and voxel box.
"$stream" gen --size 4x2 --grid 2x3x1 --keep 101111 --dims 10,9,4 --prefix "$tmp/leaf" || fail "gen grid" "failed"
n=$(ls "$tmp"/leaf*.sfs 2>/dev/null | wc -l)
if ((n == 5)) && [[ ! -e $tmp/leaf1.sfs ]] && "$stream" info "$tmp/leaf5.sfs" | grep -q "block 5, box \[5,10)x\[6,9)x\[0,4)"; then
  pass "gen grid" "5 files for 5 kept blocks of 2x3x1, block 5's box [5,10)x[6,9)x[0,4)"
else
  fail "gen grid" "$n files; $("$stream" info "$tmp/leaf5.sfs" 2>&1 | head -1)"
fi

# treegen: counts from the hierarchy, errors name the input.
info=$("$treegen" --grid 2x3x5 --info)
if grep -qx "leaves 30" <<<"$info" && grep -qx "chips 29" <<<"$info" && grep -qx "depth 6" <<<"$info" &&
  [[ $(grep -c "^chip " <<<"$info") == 29 ]]; then
  pass "treegen info" "2x3x5: 30 leaves, 29 chips, depth 6"
else
  fail "treegen info" "$(head -8 <<<"$info")"
fi
v=$("$treegen" --grid 2x3x5)
if [[ $(grep -c "^sf_comp " <<<"$v") == 29 ]] && grep -qF "input  wire [30*(3+TAG_W+6)-1:0] s_axis_tuser" <<<"$v" &&
  grep -qF "output wire [28:0]              node_stat_drop" <<<"$v"; then
  pass "treegen netlist" "2x3x5: 29 sf_comp instances, 30 leaf tusers of 3+TAG_W+6 bits, node_stat_drop[28:0]"
else
  fail "treegen netlist" "$(grep -c "^sf_comp " <<<"$v") instances"
fi
k=$("$treegen" --grid 2x2x2 --keep 11111110 --info)
if grep -qx "leaves 7" <<<"$k" && grep -qx "chips 6" <<<"$k"; then
  pass "treegen keep" "2x2x2 minus one block: 7 leaves, 6 chips"
else
  fail "treegen keep" "$(head -6 <<<"$k")"
fi
bad_args=("--grid 0x1x1" "--grid 2x2" "--grid 3x1x1 --keep 11" "--grid 3x1x1 --keep 000" "--grid 3x1x1 --keep 1a1"
  "--grid 3x1x1 --w 7" "--grid 3x1x1 --module 9x" "--grid 3x1x1 --keep @$tmp/none")
for a in "${bad_args[@]}"; do
  # shellcheck disable=SC2086
  "$treegen" $a >/dev/null 2>"$tmp/e"
  rc=$?
  if ((rc != 0)) && [[ $(wc -l <"$tmp/e") == 1 ]]; then
    pass "treegen rejects '$a'" "exit $rc: $(cat "$tmp/e")"
  else
    fail "treegen rejects '$a'" "exit $rc: $(cat "$tmp/e")"
  fi
done
for p in "$stream" "$treegen"; do
  if "$p" --help | grep -q usage; then pass "help $(basename "$p")" "--help prints usage"; else fail "help $(basename "$p")" "no usage"; fi
done
((fails == 0))
