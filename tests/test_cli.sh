#!/usr/bin/env bash
# test_cli.sh — every program parses its command line the same way (util/sf_opt.h): a
# table of invocations with the exit status (0 success, 1 runtime or input error, 2
# usage error) and the first words of the output each must give. The rows try -h and
# --help, --version, an unknown option, a missing value, --opt=value against --opt value,
# "--" ending the options, and an input error, for every semiframe command.
set -uo pipefail
. "$(dirname "$0")/../scripts/lib.sh"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ver="semiframe $(cat VERSION)"
"$BIN/semiframe-stream" gen --size 4x2 --out "$tmp/a.sfs" >/dev/null 2>&1

# CMD | ARGS | EXIT | STREAM (out/err) | PREFIX of its first line
rows=$(cat <<EOT
semiframe|--help|0|out|usage: semiframe CMD
semiframe|--version|0|out|$ver
semiframe|nosuch|2|err|semiframe: unknown command 'nosuch'
EOT
)
for c in sim render stream treegen vec faultsim volume_info trade benchrender; do
  rows+=$'\n'"$c|--help|0|out|usage: semiframe $c"
  rows+=$'\n'"$c|-h|0|out|usage: semiframe $c"
  rows+=$'\n'"$c|--version|0|out|$ver"
  rows+=$'\n'"$c|--no-such-option|2|err|semiframe $c: unknown option '--no-such-option'"
done
rows+=$(cat <<EOT

sim|--seed|2|err|semiframe sim: --seed: missing value
faultsim|$tmp|2|err|semiframe faultsim: --netlist: required
faultsim|--netlist=$tmp/none.json $tmp|1|err|semiframe faultsim: $tmp/none.json: cannot open
faultsim|--netlist $tmp/none.json --threads 0 $tmp|2|err|semiframe faultsim: --threads:
sim|--default --seed=x|2|err|semiframe sim: --seed: expected an integer
sim|--default --model-only --out=$tmp/s1 --quiet --set=image.width=8 --set image.height=8|0|out|
sim|nosuch.ini|1|err|semiframe sim: nosuch.ini: cannot open scene
sim|--default --set image.width=0|1|err|semiframe sim: --set image.width=0:
render|--default --print-scene --set=image.width=9|0|out|[scene]
render|--print-keys|0|out|| section | key |
render|-- --default|1|err|semiframe render: --default: cannot open scene
render|a.ini b.ini|2|err|semiframe render: unexpected argument 'b.ini'
stream|info $tmp/a.sfs|0|out|$tmp/a.sfs: semiframe stream v1
stream|info --check=yes $tmp/a.sfs|2|err|semiframe stream info: --check takes no value
stream|info $tmp/none.sfs|1|err|semiframe stream info: $tmp/none.sfs: cannot open
stream|gen --size=4x2 --w=30 --out $tmp/b.sfs|2|err|semiframe stream gen: --w: expected an integer in [8, 24]
stream|png $tmp/a.sfs --out=$tmp/a.png|0|out|$tmp/a.sfs: 4x2 volume stream
stream|frobnicate|2|err|semiframe stream: unknown command 'frobnicate'
treegen|--grid=2x1x1 --key|0|out|g2x1x1-w16-r1
treegen|--grid 0x1x1|2|err|semiframe treegen: --grid:
treegen|--key|2|err|semiframe treegen: --grid is required
vec|$tmp|1|err|semiframe vec: $tmp/meta.txt
vec||2|err|semiframe vec: missing argument
volume_info|--synth ramp --size=4x4x4|0|out|volume   synthetic ramp
volume_info|$tmp/none.nrrd|1|err|semiframe volume_info: $tmp/none.nrrd
trade|--default|2|err|semiframe trade: give one scene file or --default, and --out DIR
EOT
)
n=0
while IFS='|' read -r c args want where prefix; do
  [[ -z $c ]] && continue
  n=$((n + 1))
  bin=$BIN/semiframe-$c
  [[ $c == semiframe ]] && bin=$BIN/semiframe
  # shellcheck disable=SC2086
  (cd "$tmp" && "$OLDPWD/$bin" $args) >"$tmp/out" 2>"$tmp/err"
  rc=$?
  first=$(head -n 1 "$tmp/$where")
  name="cli $c $args"
  if [[ $rc == "$want" && $first == "$prefix"* ]]; then
    pass "$name" "exit $rc: ${first:0:70}"
  else
    fail "$name" "exit $rc (want $want), first $where line '${first:0:100}' (want '$prefix...')"
  fi
done <<<"$rows"
finish
