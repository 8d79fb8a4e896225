#!/usr/bin/env bash
# test_data.sh MODE BIN — the sample volumes of data/ (data/README.md).
#   shipped: every file's SHA-256 is the one data/README.md lists, and each reads with
#            the dims, type and value range the README gives (a file with one byte
#            changed must fail the checksum: the check can fail).
#   originals DIR: with the original files in DIR (the collection data/README.md names),
#            each shipped scene renders byte-identically from the original and from the
#            shipped file; a copy of the CT head with one voxel changed must differ.
# BIN: the directory of the semiframe programs. Prints PASS/FAIL lines.
set -uo pipefail
mode=$1 bin=$2
. "$(dirname "$0")/../scripts/lib.sh"
tmp=$(mktemp -d build/tests/tmp-data-XXXXXX)
trap 'rm -rf "$tmp"' EXIT

if [[ $mode == shipped ]]; then
  sums=$(grep -E '^[0-9a-f]{64}  (headsq|HeadMRVolume|ironProt)\.nrrd$' data/README.md)
  n=$(printf '%s\n' "$sums" | grep -c .)
  (cd data && printf '%s\n' "$sums" | sha256sum --quiet -c - >/dev/null 2>&1)
  check data-checksums $([[ $? == 0 && $n == 3 ]]; echo $?) "$n files of data/ match the SHA-256 in data/README.md"
  cp data/headsq.nrrd "$tmp/headsq.nrrd" && printf '\x01' | dd of="$tmp/headsq.nrrd" bs=1 seek=200000 conv=notrunc 2>/dev/null
  (cd "$tmp" && printf '%s\n' "$sums" | grep headsq | sha256sum --quiet -c - >/dev/null 2>&1)
  check data-checksums-canary $([[ $? != 0 ]]; echo $?) "a copy with one byte changed fails the checksum"
  while read -r f dims type range; do
    dims=${dims//_/ } range=${range//_/ }
    out=$("$bin/semiframe-volume_info-san" "data/$f" 2>&1)
    ok=$([[ $out == *"$type"* && $out == *"dims     $dims"* && $out == *"range    $range"* ]]; echo $?)
    check "data-reads-$f" "$ok" "$f: $(printf '%s' "$out" | grep -E '^(format|dims|range)' | tr '\n' ';')"
  done <<'EOT'
headsq.nrrd 64_x_64_x_93 uint16 0_.._3926,
HeadMRVolume.nrrd 48_x_62_x_42 uint8 0_.._255,
ironProt.nrrd 68_x_68_x_68 uint8 0_.._255,
EOT
  finish
fi

orig=$3
render() { SHARED_DATA=/nonexistent "$bin/semiframe-render" "$1" --set "volume.file=$2" --out "$3" >/dev/null 2>&1; }
same() { # same DIR_A DIR_B -> prints "N D" (files, differing)
  local n=0 d=0 f
  while read -r f; do n=$((n + 1)); cmp -s "$1/$f" "$2/$f" || d=$((d + 1)); done < <(cd "$1" && find . -type f | sort)
  echo "$n $d"
}
for spec in "ct_head headsq.nhdr headsq.nrrd" "mr_head HeadMRVolume.mhd HeadMRVolume.nrrd" \
            "iron_protein ironProt.vtk ironProt.nrrd"; do
  read -r sc o s <<<"$spec"
  if [[ ! -f $orig/$o ]]; then fail "data-originals-$sc" "$orig/$o: not found"; continue; fi
  render "scenes/$sc.ini" "$(realpath "$orig/$o")" "$tmp/o_$sc" && render "scenes/$sc.ini" "$PWD/data/$s" "$tmp/s_$sc"
  read -r n d < <(same "$tmp/o_$sc" "$tmp/s_$sc")
  check "data-originals-$sc" $([[ $n -gt 2 && $d == 0 ]]; echo $?) "$n output files byte-identical ($o vs data/$s)"
done
# Canary: the original CT head with voxel (32,32,46) raised by one.
if [[ -f $orig/headsq.raw ]]; then
  cp "$orig/headsq.raw" "$tmp/h.raw" && chmod u+w "$tmp/h.raw"
  off=$(( 2 * (32 + 64 * (32 + 64 * 46)) ))
  b=$(od -An -tu1 -j "$off" -N1 "$tmp/h.raw" | tr -d ' ')
  printf "\\$(printf '%03o' $(( (b + 1) % 256 )))" | dd of="$tmp/h.raw" bs=1 seek="$off" conv=notrunc 2>/dev/null
  sed 's/^data file: .*/data file: h.raw/' "$orig/headsq.nhdr" >"$tmp/h.nhdr"
  render scenes/ct_head.ini "$PWD/$tmp/h.nhdr" "$tmp/c_ct" 
  read -r n d < <(same "$tmp/o_ct_head" "$tmp/c_ct")
  check data-originals-canary $([[ $d -gt 0 ]]; echo $?) "headsq with voxel (32,32,46) changed: $d of $n output files differ"
fi
finish
