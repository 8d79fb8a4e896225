#!/usr/bin/env bash
# bad_inputs.sh STREAM VOLUME_INFO RENDER VEC — every bad-input class of
# docs/reliability.md, fed to the sanitized programs (ASan+UBSan builds).
#
# Each case makes its input under build/reliab/bad/, runs the program and requires:
# an exit status of 1 or 2 (not 0, not a signal), exactly one line on stderr, that
# line naming the input file, and no sanitizer report. It prints a PASS/FAIL line
# per case and writes the table of docs/reliability.md to build/reliab/bad_inputs.md
# (class, command, exit status, message), so the doc is the test's own output.
# A self-check first shows the judge rejects a crash, a silent success, a
# two-line message and a message that does not name the input.
set -uo pipefail
stream=$1 volinfo=$2 render=$3 vec=$4
D=build/reliab/bad
rm -rf "$D" && mkdir -p "$D"
table=build/reliab/bad_inputs.md
status=0
{
  echo "| # | bad input | command | exit | message (stderr) |"
  echo "|---|---|---|---|---|"
} >"$table"
n=0

# judge NAME EXPECT_IN_MSG CMD... -> sets verdict ("" when fine, else why)
judge() {
  local name=$1; shift
  local out err rc
  err=$("$@" 2>&1 >/dev/null)
  rc=$?
  verdict=""
  local lines
  lines=$(printf '%s' "$err" | grep -c '')
  if ((rc == 0)); then verdict="exit status 0 (accepted a bad input)"
  elif ((rc > 2)); then verdict="exit status $rc (crash or signal)"
  elif grep -qE 'Sanitizer|runtime error|LeakSanitizer' <<<"$err"; then verdict="sanitizer report"
  elif ((lines != 1)); then verdict="$lines lines on stderr, want 1"
  elif [[ $err != *"$name"* ]]; then verdict="message does not name '$name'"
  fi
  msg=$err code=$rc
}

# case CLASS NAME-IN-MESSAGE CMD...
case_() {
  local class=$1 name=$2; shift 2
  n=$((n + 1))
  judge "$name" "$@"
  local shown="${*//$D\//}"
  shown=${shown//build\/bin\//}
  if [[ -z $verdict ]]; then
    echo "PASS bad-input-$n: $class: exit $code: $msg"
  else
    echo "FAIL bad-input-$n: $class: $verdict; stderr: $(head -c 300 <<<"$msg")"
    status=1
  fi
  printf '| %d | %s | `%s` | %s | %s |\n' "$n" "$class" "${shown//|/\\|}" "$code" "$(head -n1 <<<"${msg//|/\\|}" | sed "s|$PWD/||g; s|$D/||g")" >>"$table"
}

# ---- the judge itself can fail ----
for bad in "exit 0" "kill -SEGV \$\$" "echo one >&2; echo two >&2; exit 1" "echo 'something went wrong' >&2; exit 1"; do
  judge "x.sfs" sh -c "$bad"
  if [[ -n $verdict ]]; then
    echo "PASS bad-input-judge-rejects: '$bad' is judged bad: $verdict"
  else
    echo "FAIL bad-input-judge-rejects: '$bad' passed the judge"; status=1
  fi
done

# ---- stream files: semiframe stream info ----
hdr() { # width height W mode [version] [hsize] -> 64-byte header on stdout
  local w=$1 h=$2 lw=$3 mode=$4 ver=${5:-1} hs=${6:-64}
  printf 'SFSTREAM'
  printf "$(printf '\\x%02x\\x%02x' $((ver & 255)) $((ver >> 8)))"
  printf "$(printf '\\x%02x\\x%02x' $((hs & 255)) $((hs >> 8)))"
  for v in "$w" "$h"; do printf "$(printf '\\x%02x\\x%02x\\x%02x\\x%02x' $((v & 255)) $((v >> 8 & 255)) $((v >> 16 & 255)) $((v >> 24 & 255)))"; done
  printf "$(printf '\\x%02x\\x%02x' "$lw" "$mode")"
  printf '\x00\x00\xff\xff\xff\xff'
  head -c 36 /dev/zero
}
zeros() { head -c "$1" /dev/zero; }
S=$D/s
mkdir -p "$S"
case_ "stream: file missing" "$S/missing.sfs" "$stream" info "$S/missing.sfs"
: >"$S/empty.sfs";                               case_ "stream: empty file" "$S/empty.sfs" "$stream" info "$S/empty.sfs"
{ printf 'NOTASTRM'; zeros 56; } >"$S/magic.sfs";  case_ "stream: bad magic" "$S/magic.sfs" "$stream" info "$S/magic.sfs"
{ hdr 1 1 16 0 2; zeros 8; } >"$S/ver.sfs";        case_ "stream: unknown version" "$S/ver.sfs" "$stream" info "$S/ver.sfs"
{ hdr 1 1 16 0 1 80; zeros 8; } >"$S/hsize.sfs";   case_ "stream: wrong header size" "$S/hsize.sfs" "$stream" info "$S/hsize.sfs"
hdr 0 4 16 0 >"$S/zero.sfs";                       case_ "stream: width 0" "$S/zero.sfs" "$stream" info "$S/zero.sfs"
hdr 20000 1 16 0 >"$S/wide.sfs";                   case_ "stream: width above 16384" "$S/wide.sfs" "$stream" info "$S/wide.sfs"
{ hdr 1 1 7 0; zeros 4; } >"$S/w7.sfs";            case_ "stream: W=7" "$S/w7.sfs" "$stream" info "$S/w7.sfs"
{ hdr 1 1 25 0; zeros 16; } >"$S/w25.sfs";         case_ "stream: W=25" "$S/w25.sfs" "$stream" info "$S/w25.sfs"
{ hdr 1 1 16 2; zeros 8; } >"$S/mode.sfs";         case_ "stream: mode 2" "$S/mode.sfs" "$stream" info "$S/mode.sfs"
{ hdr 2 2 16 0; zeros 31; } >"$S/short.sfs";       case_ "stream: truncated pixels" "$S/short.sfs" "$stream" info "$S/short.sfs"
{ hdr 2 2 16 0; zeros 33; } >"$S/long.sfs";        case_ "stream: trailing bytes" "$S/long.sfs" "$stream" info "$S/long.sfs"
{ hdr 1 1 12 0; printf '\x00\x10'; zeros 6; } >"$S/lane.sfs"; case_ "stream: lane above 2^W-1" "$S/lane.sfs" "$stream" info "$S/lane.sfs"
hdr 16384 16384 16 0 >"$S/huge.sfs";               case_ "stream: header claims 16384x16384, file has none (4 GiB)" "$S/huge.sfs" "$stream" info "$S/huge.sfs"
mkdir -p "$S/dir.sfs";                             case_ "stream: a directory" "$S/dir.sfs" "$stream" info "$S/dir.sfs"
# a FIFO with no writer: refused at once (a blocking open would hang: timeout's 124 fails)
mkfifo "$S/fifo.sfs";                              case_ "stream: a FIFO" "$S/fifo.sfs" timeout 10 "$stream" info "$S/fifo.sfs"
case_ "stream: a device" "/dev/zero" timeout 10 "$stream" info /dev/zero

# ---- volumes: semiframe volume_info ----
V=$D/v
mkdir -p "$V"
nrrd() { printf 'NRRD0004\ntype: %s\ndimension: 3\nsizes: %s\nencoding: %s\n%s\n' "$1" "$2" "$3" "${4:-}"; }
case_ "volume: file missing" "$V/missing.nrrd" "$volinfo" "$V/missing.nrrd"
mkdir -p "$V/dir.nrrd";                                   case_ "volume: a directory" "$V/dir.nrrd" "$volinfo" "$V/dir.nrrd"
mkfifo "$V/fifo.nrrd";                                    case_ "volume: a FIFO" "$V/fifo.nrrd" timeout 10 "$volinfo" "$V/fifo.nrrd"
case_ "raw volume: a device" "/dev/zero" timeout 10 "$volinfo" /dev/zero:2x2x2:uint8
printf 'hello\n' >"$V/vol.xyz";                            case_ "volume: unknown extension" "$V/vol.xyz" "$volinfo" "$V/vol.xyz"
{ printf 'NRRX0004\n\n'; zeros 8; } >"$V/magic.nrrd";       case_ "NRRD: bad magic" "$V/magic.nrrd" "$volinfo" "$V/magic.nrrd"
{ printf 'NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 2 2 2\nencoding: raw\n\n'; zeros 16; } >"$V/dim4.nrrd"
case_ "NRRD: dimension 4" "$V/dim4.nrrd" "$volinfo" "$V/dim4.nrrd"
{ nrrd quaternion "2 2 2" raw; zeros 8; } >"$V/type.nrrd";  case_ "NRRD: unknown type" "$V/type.nrrd" "$volinfo" "$V/type.nrrd"
{ nrrd uchar "2 0 2" raw; } >"$V/size0.nrrd";               case_ "NRRD: a size of 0" "$V/size0.nrrd" "$volinfo" "$V/size0.nrrd"
{ nrrd uchar "100000 100000 100000" raw; zeros 8; } >"$V/huge.nrrd"; case_ "NRRD: 100000^3 voxels" "$V/huge.nrrd" "$volinfo" "$V/huge.nrrd"
{ nrrd uchar "2 2 x" raw; zeros 8; } >"$V/num.nrrd";        case_ "NRRD: size not a number" "$V/num.nrrd" "$volinfo" "$V/num.nrrd"
{ nrrd uchar "2 2 2" raw; zeros 7; } >"$V/trunc.nrrd";      case_ "NRRD: truncated raw data" "$V/trunc.nrrd" "$volinfo" "$V/trunc.nrrd"
{ nrrd uchar "2 2 2" raw; zeros 9; } >"$V/long.nrrd";       case_ "NRRD: data longer than the header says" "$V/long.nrrd" "$volinfo" "$V/long.nrrd"
{ nrrd uchar "2 2 2" gzip; printf '\x1f\x8b\x08\x00garbage-not-deflate'; } >"$V/gz.nrrd"; case_ "NRRD: corrupt gzip data" "$V/gz.nrrd" "$volinfo" "$V/gz.nrrd"
{ nrrd uchar "2 2 2" bzip2; zeros 8; } >"$V/enc.nrrd";      case_ "NRRD: unknown encoding" "$V/enc.nrrd" "$volinfo" "$V/enc.nrrd"
nrrd uchar "2 2 2" raw "data file: nothere.raw" >"$V/det.nhdr"; case_ "NRRD: detached data file missing" "nothere.raw" "$volinfo" "$V/det.nhdr"
{ printf 'NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nencoding: ascii\n\n1 nan\n'; } >"$V/nan.nrrd"; case_ "NRRD: NaN in float data" "$V/nan.nrrd" "$volinfo" "$V/nan.nrrd"
{ printf 'NRRD0004\ntype: uchar\nsizes: 2 2 2\nencoding: raw\n\n'; zeros 8; } >"$V/nodim.nrrd"; case_ "NRRD: missing dimension field" "$V/nodim.nrrd" "$volinfo" "$V/nodim.nrrd"
{ printf 'ObjectType = Image\nNDims = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n'; zeros 8; } >"$V/nodims.mha"
case_ "MetaImage: DimSize missing" "$V/nodims.mha" "$volinfo" "$V/nodims.mha"
{ printf 'ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_LONG\nElementDataFile = LOCAL\n'; zeros 64; } >"$V/type.mha"
case_ "MetaImage: unsupported ElementType" "$V/type.mha" "$volinfo" "$V/type.mha"
{ printf 'ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_USHORT\nElementDataFile = LOCAL\n'; zeros 15; } >"$V/trunc.mha"
case_ "MetaImage: truncated LOCAL data" "$V/trunc.mha" "$volinfo" "$V/trunc.mha"
printf 'ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = gone.raw\n' >"$V/det.mhd"
case_ "MetaImage: data file missing" "gone.raw" "$volinfo" "$V/det.mhd"
{ printf 'ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nCompressedData = True\nElementDataFile = LOCAL\n'; printf 'xxxxxxxxxxxx'; } >"$V/z.mha"
case_ "MetaImage: corrupt zlib data" "$V/z.mha" "$volinfo" "$V/z.mha"
printf '# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n' >"$V/poly.vtk"; case_ "VTK: not STRUCTURED_POINTS" "$V/poly.vtk" "$volinfo" "$V/poly.vtk"
printf '# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 0 1 1\n' >"$V/dim0.vtk"; case_ "VTK: DIMENSIONS 0" "$V/dim0.vtk" "$volinfo" "$V/dim0.vtk"
printf '# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\nPOINT_DATA 2\nSCALARS s float\nLOOKUP_TABLE default\n1.0\n' >"$V/few.vtk"
case_ "VTK: ASCII data too short" "$V/few.vtk" "$volinfo" "$V/few.vtk"
printf '# vtk DataFile Version 3.0\nt\nEBCDIC\n' >"$V/enc.vtk";  case_ "VTK: encoding neither ASCII nor BINARY" "$V/enc.vtk" "$volinfo" "$V/enc.vtk"
zeros 8 >"$V/vol.raw"
case_ "raw: dimension 0 in the spec" "$V/vol.raw" "$volinfo" "$V/vol.raw:0x2x2:uint8"
case_ "raw: unknown type in the spec" "$V/vol.raw" "$volinfo" "$V/vol.raw:2x2x2:uint7"
case_ "raw: file size differs from dims" "$V/vol.raw" "$volinfo" "$V/vol.raw:2x2x2:uint16"
case_ "raw: file missing" "$V/gone.raw" "$volinfo" "$V/gone.raw:2x2x2:uint8"

# ---- scenes: semiframe render ----
C=$D/c
mkdir -p "$C"
scene() { printf '[scene]\nname = bad\n[volume]\nsynthetic = ramp\nsize = 8 8 8\n[image]\nwidth = 16\nheight = 16\n%s\n' "$1"; }
case_ "scene: file missing" "$C/missing.ini" "$render" "$C/missing.ini" --out "$C/out"
mkdir -p "$C/dir.ini";                            case_ "scene: a directory" "$C/dir.ini" "$render" "$C/dir.ini" --out "$C/out"
mkfifo "$C/fifo.ini";                             case_ "scene: a FIFO" "$C/fifo.ini" timeout 10 "$render" "$C/fifo.ini" --out "$C/out"
scene $'[chip]\nwidht = 3' >"$C/key.ini";          case_ "scene: unknown key" "$C/key.ini" "$render" "$C/key.ini" --out "$C/out"
scene $'[camra]\nzoom = 1' >"$C/sect.ini";         case_ "scene: unknown section" "$C/sect.ini" "$render" "$C/sect.ini" --out "$C/out"
scene $'[chip]\nW = 30' >"$C/w.ini";               case_ "scene: W out of range" "$C/w.ini" "$render" "$C/w.ini" --out "$C/out"
scene $'[blocks]\ngrid = 0 2 2' >"$C/grid.ini";    case_ "scene: grid of 0" "$C/grid.ini" "$render" "$C/grid.ini" --out "$C/out"
scene $'[image]\nwidth = 32' >"$C/dup.ini";        case_ "scene: section and key given twice" "$C/dup.ini" "$render" "$C/dup.ini" --out "$C/out"
printf '[scene]\nname = bad\n[image]\nwidth = abc\n' >"$C/num.ini"; case_ "scene: value not a number" "$C/num.ini" "$render" "$C/num.ini" --out "$C/out"
printf '[scene]\nname = bad\n[volume]\nfile = nothere.nrrd\n[transfer]\ncolor = 0 1 1 1\ncolor = 1 1 1 1\nalpha = 0 0\nalpha = 1 0.5\n[image]\nwidth = 16\nheight = 16\n' >"$C/vol.ini"; case_ "scene: volume file missing" "nothere.nrrd" "$render" "$C/vol.ini" --out "$C/out"
printf '[scene\nname = bad\n' >"$C/syntax.ini";    case_ "scene: INI syntax error" "$C/syntax.ini" "$render" "$C/syntax.ini" --out "$C/out"
# inih reads a line past its 200-byte buffer as two: the tail here would set the width
scene "; $(printf 'x%.0s' {1..197})width = 9" >"$C/long.ini"; case_ "scene: line longer than inih's buffer (a comment whose tail reads as a key)" "$C/long.ini" "$render" "$C/long.ini" --out "$C/out"
# a relative volume path that fits its line but not once resolved: nothing is written
deep=$C/$(printf 'd%.0s' {1..40}) && mkdir -p "$deep"
printf '[volume]\nfile = %s.nrrd\n[transfer]\ncolor = 0 1 1 1\nalpha = 0 0\n' "$(printf 'v%.0s' {1..150})" >"$deep/s.ini"; case_ "scene: --print-scene whose resolved volume path outgrows a line" "$deep/s.ini" "$render" "$deep/s.ini" --print-scene

# ---- vector sets: semiframe vec ----
# a good chip set of 3 cycles (W=8, TAG_W 4: 7-bit tuser): reset, then a one-beat frame
# offered on both inputs and taken, its composite out
G=$D/g
good() { # good DIR: write the set
  mkdir -p "$1"
  printf 'KIND chip\nW 8\nROUND 1\nMUL_LEVELS 1\nOUT_DEPTH 0\nTAG_W 4\nPASS_W 0\nCYCLES 3\nBEATS_OUT 1\n' >"$1/meta.txt"
  printf 'PERIOD_PS 100000\nCLK_RISE_PS 50000\nDRIVE_PS 0\nSTROBE_PS 40000\n' >>"$1/meta.txt"
  printf 'IN rst:1 s_axis_a_tvalid:1 s_axis_a_tlast:1 s_axis_b_tvalid:1 s_axis_b_tlast:1 m_axis_tready:1 s_axis_a_tuser:7 s_axis_b_tuser:7 s_axis_a_tdata:32 s_axis_b_tdata:32\n' >>"$1/meta.txt"
  printf 'OUT s_axis_a_tready:1 s_axis_b_tready:1 m_axis_tvalid:1 m_axis_tlast:1 stat_sat:1 stat_sync_err:1 stat_drop:1 m_axis_tuser:7 m_axis_tdata:32\n' >>"$1/meta.txt"
  printf '// in\n100001_00_00_00000000_00000000\n011111_01_01_0000ffff_0000ffff\n000001_00_00_00000000_00000000\n' >"$1/in.hex"
  printf '// exp\n000xxxx_xx_xxxxxxxx\n1100000_xx_xxxxxxxx\n1111000_01_0000ffff\n' >"$1/exp.hex"
}
# vcase CLASS FILE-IN-MESSAGE EDIT: a good set, edited by EDIT (run in the set's folder)
vcase() {
  local d=$G/$n; rm -rf "$d"; good "$d"
  (cd "$d" && eval "$3")
  case_ "vectors: $1" "$d${2:+/$2}" "$vec" "$d"
}
good "$G/ok"
if out=$("$vec" "$G/ok" 2>&1); then echo "PASS bad-input-vectors-good: the unedited set passes: $out"
else echo "FAIL bad-input-vectors-good: the good set is refused: $out"; status=1; fi
case_ "vectors: set missing" "$G/none/meta.txt" "$vec" "$G/none"
vcase "exp.hex missing" "exp.hex" "rm exp.hex"
vcase "meta.txt: unknown key" "meta.txt" "echo 'SPEED 3' >>meta.txt"
vcase "meta.txt: W out of range" "meta.txt" "sed -i 's/^W 8/W 40/' meta.txt"
vcase "meta.txt: key missing" "meta.txt" "sed -i '/^ROUND/d' meta.txt"
vcase "meta.txt: no KIND" "meta.txt" "sed -i '/^KIND/d' meta.txt"
vcase "meta.txt: CYCLES disagrees with the files" "in.hex" "sed -i 's/^CYCLES 3/CYCLES 4/' meta.txt"
vcase "meta.txt: BEATS_OUT disagrees with the handshakes" "" "sed -i 's/^BEATS_OUT 1/BEATS_OUT 2/' meta.txt"
vcase "meta.txt: IN names a port that is not the chip's" "meta.txt" "sed -i '/^IN /s/m_axis_tready:1/m_axis_tready_n:1/' meta.txt"
vcase "meta.txt: OUT lists a port twice" "meta.txt" "sed -i '/^OUT /s/stat_drop:1/stat_sat:1/' meta.txt"
vcase "meta.txt: IN without a port" "meta.txt" "sed -i '/^IN /s/ s_axis_b_tlast:1//' meta.txt"
vcase "meta.txt: a field width that is not the port's" "meta.txt" "sed -i '/^OUT /s/m_axis_tdata:32/m_axis_tdata:31/' meta.txt"
vcase "meta.txt: TAG_W that the tuser fields do not have" "meta.txt" "sed -i 's/^TAG_W 4/TAG_W 5/' meta.txt"
vcase "meta.txt: the strobe after the clock edge" "meta.txt" "sed -i 's/^STROBE_PS 40000/STROBE_PS 60000/' meta.txt"
vcase "meta.txt: no tester period" "meta.txt" "sed -i '/^PERIOD_PS/d' meta.txt"
vcase "meta.txt: a field not NAME:WIDTH" "meta.txt" "sed -i '/^IN /s/rst:1/rst/' meta.txt"
vcase "in.hex: a line one digit short" "in.hex" "sed -i '3s/_0000ffff\$/_000ffff/' in.hex"
vcase "in.hex: a one-bit port given 2" "in.hex" "sed -i '3s/^01/02/' in.hex"
vcase "in.hex: a hex digit with bits above the field's width" "in.hex" "sed -i '3s/_01_01_/_81_01_/' in.hex"
vcase "exp.hex: a non-hex digit" "exp.hex" "sed -i '4s/ffff\$/fffg/' exp.hex"
vcase "exp.hex: a field separator missing" "exp.hex" "sed -i '4s/_/-/' exp.hex"
vcase "in.hex: a comment between vector lines" "in.hex" "sed -i '3i // late comment' in.hex"
vcase "exp.hex: a blank line" "exp.hex" "sed -i '3i \\' exp.hex && sed -i '3s/.*//' exp.hex"
vcase "meta.txt: a tree key in a chip set" "meta.txt" "echo 'N 3' >>meta.txt"
vcase "in.hex: Windows line ends are fine, a NUL byte is not" "in.hex" "sed -i 's/\$/\\r/' exp.hex meta.txt && printf '// in\\r\\n100001_00_00_00000000_00000000\\r\\n01\\000111_01_01_0000ffff_0000ffff\\r\\n000001_00_00_00000000_00000000\\r\\n' >in.hex"

# ---- NIfTI and DICOM: semiframe volume_info (and one scene) ----
N=$D/n
mkdir -p "$N"
# put FILE OFFSET PRINTF-BYTES: overwrite bytes of a file in place
put() { printf "$3" | dd of="$1" bs=1 seek="$2" conv=notrunc 2>/dev/null; }
nii() { "$volinfo" --synth ramp:a=1,b=3,c=9,d=13 --size 3x3x3 --write-nifti "$1" --type uint8 >/dev/null 2>&1; }
nii "$N/good.nii"
head -c 378 "$N/good.nii" >"$N/trunc.nii";                 case_ "NIfTI: truncated voxel data" "$N/trunc.nii" "$volinfo" "$N/trunc.nii"
head -c 100 "$N/good.nii" >"$N/short.nii";                 case_ "NIfTI: header cut at 100 bytes" "$N/short.nii" "$volinfo" "$N/short.nii"
cp "$N/good.nii" "$N/dim0.nii"; put "$N/dim0.nii" 40 '\x09\x00'; case_ "NIfTI: dim[0] 9" "$N/dim0.nii" "$volinfo" "$N/dim0.nii"
cp "$N/good.nii" "$N/fourd.nii"; put "$N/fourd.nii" 40 '\x04\x00'; put "$N/fourd.nii" 48 '\x02\x00'
case_ "NIfTI: 4-D data (2 volumes)" "$N/fourd.nii" "$volinfo" "$N/fourd.nii"
cp "$N/good.nii" "$N/dt.nii"; put "$N/dt.nii" 70 '\x03\x00';  case_ "NIfTI: unknown datatype" "$N/dt.nii" "$volinfo" "$N/dt.nii"
cp "$N/good.nii" "$N/f64.nii"; put "$N/f64.nii" 70 '\x40\x00\x40\x00'; case_ "NIfTI: datatype FLOAT64" "$N/f64.nii" "$volinfo" "$N/f64.nii"
cp "$N/good.nii" "$N/nan.nii"; put "$N/nan.nii" 84 '\x00\x00\xc0\x7f'; case_ "NIfTI: NaN spacing (pixdim)" "$N/nan.nii" "$volinfo" "$N/nan.nii"
cp "$N/good.nii" "$N/huge.nii"; put "$N/huge.nii" 42 '\x30\x75\x30\x75\x30\x75'
case_ "NIfTI: 30000^3 voxels in a 379-byte file" "$N/huge.nii" "$volinfo" "$N/huge.nii"
cp "$N/good.nii" "$N/pair.nii"; put "$N/pair.nii" 345 'i';  case_ "NIfTI: two-file header (ni1)" "$N/pair.nii" "$volinfo" "$N/pair.nii"
nii "$N/good.nii.gz"; head -c 60 "$N/good.nii.gz" >"$N/cut.nii.gz"; printf 'garbage!' >>"$N/cut.nii.gz"
case_ "NIfTI: corrupt gzip stream" "$N/cut.nii.gz" "$volinfo" "$N/cut.nii.gz"
cp "$N/good.nii" "$N/lies.nrrd";                           case_ "NIfTI content named .nrrd (a lying extension)" "$N/lies.nrrd" "$volinfo" "$N/lies.nrrd"
dcm() { "$volinfo" --synth ramp:a=1,b=3,c=9,d=13 --size 3x3x4 --write-dicom "$1" --type uint16 >/dev/null 2>&1; }
mkdir -p "$N/empty";                                       case_ "DICOM: empty directory" "$N/empty" "$volinfo" "$N/empty"
mkdir -p "$N/text"; printf 'not dicom\n' >"$N/text/a.txt"; case_ "DICOM: a directory without DICOM files" "$N/text" "$volinfo" "$N/text"
dcm "$N/mixed"; dcm "$N/other"; mv "$N/other/slice_0001.dcm" "$N/mixed/x_0001.dcm"
case_ "DICOM: two series in one directory" "$N/mixed" "$volinfo" "$N/mixed"
dcm "$N/gap"; rm "$N/gap/slice_0001.dcm";                  case_ "DICOM: a slice missing (uneven spacing)" "$N/gap" "$volinfo" "$N/gap"
dcm "$N/dup"; cp "$N/dup/slice_0002.dcm" "$N/dup/slice_0002b.dcm"; case_ "DICOM: two slices at the same position" "$N/dup" "$volinfo" "$N/dup"
dcm "$N/s"; head -c 900 "$N/s/slice_0000.dcm" >"$N/trunc.dcm"; case_ "DICOM: truncated file" "$N/trunc.dcm" "$volinfo" "$N/trunc.dcm"
cp "$N/s/slice_0000.dcm" "$N/big.dcm"; perl -pi -e 's/\x10\x00\x10\x00PN\x00\x00/\x10\x00\x10\x00UT\x00\x00/' "$N/big.dcm"
case_ "DICOM: an element claiming more bytes than the file has" "$N/big.dcm" "$volinfo" "$N/big.dcm"
cp "$N/s/slice_0000.dcm" "$N/b32.dcm"; perl -pi -e 's/\x28\x00\x00\x01US\x02\x00\x10\x00/\x28\x00\x00\x01US\x02\x00\x20\x00/' "$N/b32.dcm"
case_ "DICOM: BitsAllocated 32" "$N/b32.dcm" "$volinfo" "$N/b32.dcm"
cp "$N/s/slice_0000.dcm" "$N/lies.vtk";                    case_ "DICOM content named .vtk (a lying extension)" "$N/lies.vtk" "$volinfo" "$N/lies.vtk"
printf '[volume]\nfile = nan.nii\n[transfer]\ncolor = 0 1 1 1\ncolor = 1 1 1 1\nalpha = 0 0\nalpha = 1 0.5\n[image]\nwidth = 16\nheight = 16\n' >"$N/nan.ini"
case_ "scene: its NIfTI volume has a NaN spacing" "nan.nii" "$render" "$N/nan.ini" --out "$N/out"

echo "(table of $n cases written to $table)"
exit $status
