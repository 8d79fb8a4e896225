#!/usr/bin/env bash
# test_volume_cli.sh BIN DATA — `semiframe volume_info` (sanitized build) as a
# user meets it: --help, a real file, a box read, a synthetic export read back, and
# bad inputs that must exit 1 with exactly one stderr line naming the input.
set -uo pipefail
bin=$1 data=$2
tmp=$(mktemp -d build/tests/tmp-volcli-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
. "$(dirname "$0")/../scripts/lib.sh"

"$bin" --help | grep -q '^usage: semiframe volume_info' && pass volume_cli_help "--help prints usage" \
  || fail volume_cli_help "--help gave no usage"

out=$("$bin" "$data/headsq.nrrd" 2>&1); rc=$?
[[ $rc == 0 && $out == *"64 x 64 x 93"* && $out == *"0 .. 3926"* ]] \
  && pass volume_cli_real "headsq.nrrd: exit 0, dims and range printed" \
  || fail volume_cli_real "headsq.nrrd: rc $rc: $out"

# A raw copy (uint16 kept): a box of it is read row by row.
"$bin" "$data/headsq.nrrd" --write-nrrd "$tmp/h.nrrd" --type uint16 >/dev/null 2>&1
out=$("$bin" --box 8,8,8,24,24,24 "$tmp/h.nrrd" 2>&1); rc=$?
[[ $rc == 0 && $out == *"8192 bytes read"* ]] \
  && pass volume_cli_box "16^3 box of uint16 reads 8192 bytes" || fail volume_cli_box "rc $rc: $out"

"$bin" --synth shells:n=3 --size 33x33x33 --write-nrrd "$tmp/s.nrrd" --gzip --slice-png "16:$tmp/s.png" >/dev/null 2>&1
out=$("$bin" "$tmp/s.nrrd" 2>&1); rc=$?
[[ $rc == 0 && $out == *"gzip"* && $out == *"33 x 33 x 33"* && -s $tmp/s.png ]] \
  && pass volume_cli_export "synthetic shells written as gzip NRRD and read back; slice PNG written" \
  || fail volume_cli_export "rc $rc: $out"

# NIfTI and DICOM written from the CT head and read back: format, axes, the same range.
"$bin" "$data/headsq.nrrd" --write-nifti "$tmp/h.nii.gz" --type uint16 --axes LPS >/dev/null 2>&1
out=$("$bin" "$tmp/h.nii.gz" 2>&1); rc=$?
[[ $rc == 0 && $out == *"NIfTI-1, uint16, gzip"* && $out == *"axes LPS (from sform)"* && $out == *"0 .. 3926, mean 507.687324"* ]] \
  && pass volume_cli_nifti "NIfTI-1 .nii.gz stored LPS: read, reoriented, same range and mean" || fail volume_cli_nifti "rc $rc: $out"
"$bin" "$data/headsq.nrrd" --write-dicom "$tmp/hd" --intercept -1024 >/dev/null 2>&1
out=$("$bin" "$tmp/hd" 2>&1); rc=$?
[[ $rc == 0 && $out == *"DICOM, 93 slice files, uint16"* && $out == *"+ -1024"* && $out == *"0 .. 3926, mean 507.687324"* ]] \
  && pass volume_cli_dicom "a 93-file DICOM series with Rescale Intercept -1024: same range and mean" || fail volume_cli_dicom "rc $rc: $out"

# Bad inputs: exit 1, one line on stderr, naming the input.
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n\nshort' >"$tmp/trunc.nrrd"
printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\n\n' >"$tmp/huge.nrrd"
head -c 500 "$tmp/hd/slice_0000.dcm" >"$tmp/cut.dcm"; mkdir -p "$tmp/nodcm"
"$bin" "$data/headsq.nrrd" --write-nifti "$tmp/h.nii" --type uint16 >/dev/null 2>&1; head -c 1000 "$tmp/h.nii" >"$tmp/cut.nii"
n=0 bad=0
for arg in "$tmp/trunc.nrrd" "$tmp/huge.nrrd" "$tmp/missing.mhd" "$tmp/x.unknown" "$tmp/trunc.nrrd:4x4x4:int64" \
           "$tmp/cut.nii" "$tmp/cut.dcm" "$tmp/nodcm"; do
  n=$((n + 1))
  err=$("$bin" "$arg" 2>&1 >/dev/null); rc=$?
  name=$(basename "${arg%%:*}")
  lines=$(printf '%s\n' "$err" | wc -l)
  if [[ $rc == 1 && $lines == 1 && $err == *"$name"* ]]; then
    echo "     $name -> $err"
  else
    bad=$((bad + 1)); fail volume_cli_bad "$arg: rc $rc, $lines lines: $err"
  fi
done
# The check must be able to fail: a good file does not pass as bad.
"$bin" "$data/headsq.nrrd" >/dev/null 2>&1 && ok_good=1 || ok_good=0
((bad == 0 && ok_good == 1)) && pass volume_cli_bad "$n bad inputs: exit 1, one stderr line naming the input (a good file exits 0)" \
  || fail volume_cli_bad "$bad of $n bad inputs misbehaved (good file exit ok: $ok_good)"
finish
