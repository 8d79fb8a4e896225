#!/usr/bin/env bash
# test_scene_keys.sh — docs/sim.md's table of scene keys is the one the program prints
# from its key table (semiframe render --print-keys: every key, its range and default,
# the defaults those of the renderer and the chip); and the comparison can fail: a copy
# of the doc with one default changed must be reported.
set -uo pipefail
. "$(dirname "$0")/../scripts/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
doc=${1:-docs/sim.md}
# the block between the markers
block() { sed -n '/^<!-- scene keys:/,/^<!-- end of scene keys -->/p' "$1" | sed '1d;$d'; }
"$BIN/semiframe-render" --print-keys >"$tmp/gen" || fail scene-keys "semiframe render --print-keys failed"
block "$doc" >"$tmp/doc"
if cmp -s "$tmp/gen" "$tmp/doc"; then
  pass scene-keys-doc "$doc's table of $(($(wc -l <"$tmp/gen") - 2)) keys equals semiframe render --print-keys"
else
  fail scene-keys-doc "$doc's table differs from semiframe render --print-keys: $(diff "$tmp/gen" "$tmp/doc" | head -4 | tr '\n' ' ')"
fi
sed 's/| `0.002` |/| `0.001` |/' "$doc" >"$tmp/bad.md"
block "$tmp/bad.md" >"$tmp/baddoc"
if ! cmp -s "$tmp/gen" "$tmp/baddoc"; then
  pass scene-keys-canary "a doc with the early-termination default changed is reported"
else
  fail scene-keys-canary "a changed default went unnoticed"
fi
finish
