#!/usr/bin/env bash
# gen_seeds_volumes.sh VOLUME_INFO DIR — seeds of the NIfTI and DICOM fuzz targets,
# written by the project's own writers (`semiframe volume_info --write-nifti /
# --write-dicom`, nifticlib and GDCM underneath) from small synthetic volumes: every
# voxel type, both NIfTI versions, plain and gzip, several axis orders, a rescale.
set -euo pipefail
vi=$1 dir=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$dir/nifti" "$dir/dicom"
# values 0..44, every voxel its own integer (ramp on 5x3x3)
ramp=(--synth ramp:a=2,b=5,c=15,d=22 --size 5x3x3)
"$vi" "${ramp[@]}" --write-nifti "$dir/nifti/u8_ras.nii" --type uint8 >/dev/null
"$vi" "${ramp[@]}" --write-nifti "$dir/nifti/u16_lps.nii.gz" --type uint16 --axes LPS >/dev/null
"$vi" "${ramp[@]}" --write-nifti "$dir/nifti/i16_pir_inter.nii" --type int16 --axes PIR --intercept -4 >/dev/null
"$vi" "${ramp[@]}" --write-nifti "$dir/nifti/f32_n2.nii" --nifti2 --axes LAI >/dev/null
"$vi" "${ramp[@]}" --write-nifti "$dir/nifti/u8_n2.nii.gz" --nifti2 --type uint8 --axes SRA >/dev/null
for spec in "uint8 RAS 0" "uint16 LPS -2" "int16 LIP -8"; do
  read -r t ax b <<<"$spec"
  "$vi" "${ramp[@]}" --write-dicom "$tmp/$t" --type "$t" --axes "$ax" --intercept "$b" >/dev/null
  cp "$tmp/$t/slice_0001.dcm" "$dir/dicom/${t}_${ax}.dcm"
done
