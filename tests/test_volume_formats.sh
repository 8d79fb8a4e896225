#!/usr/bin/env bash
# test_volume_formats.sh — the same data in NIfTI and DICOM renders the same image as in
# NRRD: bit-identical semiframes (every block's stream, the model root, the PNG, tree.txt).
#
# From data/headsq.nrrd (CT, uint16, 3.2 x 3.2 x 1.5 mm) and data/HeadMRVolume.nrrd (MR,
# uint8, 4 mm), `semiframe volume_info` writes NIfTI-1 and NIfTI-2 (nifticlib makes the
# headers) and DICOM series (GDCM writes the slices) with the voxels stored in other axis
# orders (the header saying so), a CT series with Rescale Intercept -1024 (stored = value
# + 1024) and its slice files renamed in shuffled order; `semiframe render` renders the
# shipped scene on each (--set volume.file=...) and every output file must equal the
# NRRD's byte for byte (semiframe stream diff on the root stream says where not).
# NIfTI-1 stores spacing as float32: 3.2 mm is 3.2000000477 there, so the CT's NIfTI-1
# renders are compared with the scene's spacing set to the NRRD's (voxels and
# orientation only); the MR's 4 mm is exact and is compared as it is.
# Canaries (each must differ): the LPI-stored NIfTI with its sform and qform codes
# cleared (read in its stored order), and the DICOM series with one slice's intercept
# changed by one.
set -uo pipefail
. "$(dirname "$0")/../scripts/lib.sh"
bin=${BIN:-build/bin}
vi=$bin/semiframe-volume_info render=$bin/semiframe-render
mkdir -p build/tests
tmp=$(mktemp -d build/tests/tmp-formats-XXXXXX)
trap 'rm -rf "$tmp"' EXIT
export SHARED_DATA=/nonexistent

out() { # out SCENE FILE DIR [--set ...]: render
  local sc=$1 f=$2 d=$3; shift 3
  "$render" "scenes/$sc.ini" --set "volume.file=$PWD/$f" "$@" --out "$d" >"$d.log" 2>&1
}
compare() { # compare REF DIR -> "files differing"
  local n=0 d=0 f
  while read -r f; do n=$((n + 1)); cmp -s "$1/$f" "$2/$f" || d=$((d + 1)); done < <(cd "$1" && find . -type f | sort)
  echo "$n $d"
}
variant() { # variant NAME SCENE REF FILE [render args]: render FILE, compare with REF
  local name=$1 sc=$2 ref=$3 f=$4; shift 4
  if ! out "$sc" "$f" "$tmp/$name" "$@"; then fail "formats-$name" "render failed: $(head -c 300 "$tmp/$name.log")"; return; fi
  read -r n d < <(compare "$ref" "$tmp/$name")
  local why
  why=$("$bin/semiframe-stream" diff "$ref/model_root.sfs" "$tmp/$name/model_root.sfs" 2>&1 | tail -n1 | sed "s|$tmp/||g")
  check "formats-$name" $([[ $n -gt 2 && $d == 0 ]]; echo $?) "$n output files byte-identical to the NRRD's; root: $why"
}

for sc in ct_head mr_head; do
  src=data/headsq.nrrd type=uint16 inter=-1024
  [[ $sc == mr_head ]] && src=data/HeadMRVolume.nrrd type=uint8 inter=0
  out "$sc" "$src" "$tmp/ref_$sc" || { fail "formats-$sc" "reference render failed"; continue; }
  w() { "$vi" "$src" --type "$type" "$@" >/dev/null 2>"$tmp/w.err" || fail "formats-write" "$*: $(cat "$tmp/w.err")"; }
  w --write-nifti "$tmp/${sc}_n2_ras.nii.gz" --nifti2
  w --write-nifti "$tmp/${sc}_n2_lpi.nii" --nifti2 --axes LPI
  w --write-nifti "$tmp/${sc}_n2_pir.nii.gz" --nifti2 --axes PIR
  w --write-nifti "$tmp/${sc}_n1_lps.nii" --axes LPS
  w --write-dicom "$tmp/${sc}_dcm_lps" --axes LPS --intercept "$inter"
  w --write-dicom "$tmp/${sc}_dcm_sag" --axes PIR --intercept "$inter"
  # shuffle the slice files' names (a fixed permutation, so a failure is repeatable)
  d=$tmp/${sc}_dcm_lps
  ls "$d" | awk '{ printf "%s %07d.dcm\n", $0, (NR * 7919) % 100003 }' | while read -r a b; do mv "$d/$a" "$d/$b"; done
  ref=$tmp/ref_$sc
  variant "$sc-nifti2-ras-gz" "$sc" "$ref" "$tmp/${sc}_n2_ras.nii.gz"
  variant "$sc-nifti2-lpi" "$sc" "$ref" "$tmp/${sc}_n2_lpi.nii"
  variant "$sc-nifti2-pir-gz" "$sc" "$ref" "$tmp/${sc}_n2_pir.nii.gz"
  if [[ $sc == ct_head ]]; then
    variant "$sc-nifti1-lps-spacing-set" "$sc" "$ref" "$tmp/${sc}_n1_lps.nii" --set "volume.spacing=3.2 3.2 1.5"
  else
    variant "$sc-nifti1-lps" "$sc" "$ref" "$tmp/${sc}_n1_lps.nii"
  fi
  variant "$sc-dicom-axial-shuffled" "$sc" "$ref" "$tmp/${sc}_dcm_lps"
  variant "$sc-dicom-sagittal" "$sc" "$ref" "$tmp/${sc}_dcm_sag"
done

# Canary 1: the LPI NIfTI-2 read in its stored order (sform_code at byte 348, qform_code at 344).
f=$tmp/ct_head_n2_lpi.nii
cp "$f" "$tmp/canary1.nii" && printf '\0\0\0\0\0\0\0\0' | dd of="$tmp/canary1.nii" bs=1 seek=344 conv=notrunc 2>/dev/null
out ct_head "$tmp/canary1.nii" "$tmp/c1"
read -r n d < <(compare "$tmp/ref_ct_head" "$tmp/c1")
check formats-canary-orientation $([[ $d -gt 0 ]]; echo $?) "the LPI file with its orientation codes cleared: $d of $n files differ"
# Canary 2: one slice of the CT series with Rescale Intercept -1023 instead of -1024.
cp -r "$tmp/ct_head_dcm_sag" "$tmp/c2d"
one=$(ls "$tmp/c2d" | sed -n 40p)
perl -pi -e 's/-1024 /-1023 /' "$tmp/c2d/$one"
out ct_head "$tmp/c2d" "$tmp/c2"
read -r n d < <(compare "$tmp/ref_ct_head" "$tmp/c2")
check formats-canary-rescale $([[ $d -gt 0 ]]; echo $?) "the series with slice $one's intercept off by one: $d of $n files differ"
# And the float32 spacing of NIfTI-1 is not hidden: without the spacing set, the CT differs.
out ct_head "$tmp/ct_head_n1_lps.nii" "$tmp/c3"
read -r n d < <(compare "$tmp/ref_ct_head" "$tmp/c3")
check formats-nifti1-float-spacing $([[ $d -gt 0 ]]; echo $?) \
  "the CT's NIfTI-1 with its float32 spacing (3.2 -> 3.2000000477): $d of $n files differ, as expected"
finish
