#!/usr/bin/env bash
# eval_teem.sh [FUZZ_SECS] — teem (Debian's libteem-dev, the NRRD reference library)
# against the project's NRRD reader, for the decision in docs/volumes.md ("teem"):
#   1. what each reads of the NRRD features the project's reader refuses (bzip2, hex,
#      detached data file lists and patterns, oblique space directions);
#   2. the NRRD bad-input rows of docs/reliability.md (and a few more) through both,
#      each under ASan+UBSan: exit status, lines on stderr, whether the message names
#      the file, sanitizer reports;
#   3. a libFuzzer smoke of teem's nrrdRead (FUZZ_SECS, default 60) from the NRRD seeds.
# Run from the repository root (make eval-teem); prints a Markdown report. Needs
# libteem-dev (scripts/deps.sh teem) and the fuzz group.
set -uo pipefail
secs=${1:-60}
B=build/teem
rm -rf "$B" && mkdir -p "$B/in" "$B/fuzzwork" "$B/art"
ours=build/bin/semiframe-volume_info-san
gcc -std=c11 -D_DEFAULT_SOURCE -O1 -g -fsanitize=address,undefined -fno-omit-frame-pointer tests/teem/teem_eval.c -lteem -o "$B/teem_eval" || exit 1
clang -std=c11 -D_DEFAULT_SOURCE -DTEEM_FUZZ -O1 -g -fsanitize=fuzzer,address,undefined tests/teem/teem_eval.c -lteem -o "$B/teem_fuzz" || exit 1
I=$B/in
hdr() { printf 'NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\n%s\n' "$1"; }
vox=$'\x01\x02\x03\x04\x05\x06\x07\x08'
# ---- 1. features ----
printf '%s' "$vox" | bzip2 -9 >"$I/vox.bz2"
{ hdr 'encoding: bzip2'; printf '\n'; cat "$I/vox.bz2"; } >"$I/bzip2.nrrd"
{ hdr 'encoding: hex'; printf '\n0102030405060708\n'; } >"$I/hex.nrrd"
printf '\x01\x02\x03\x04' >"$I/s0.raw"; printf '\x05\x06\x07\x08' >"$I/s1.raw"
hdr $'encoding: raw\ndata file: LIST\ns0.raw\ns1.raw' >"$I/list.nhdr"
hdr $'encoding: raw\ndata file: s%d.raw 0 1 1 2' >"$I/pattern.nhdr"
{ hdr $'encoding: raw\nspace: left-posterior-superior\nspace directions: (0.8,0.6,0) (-0.6,0.8,0) (0,0,1)'; printf '\n%s' "$vox"; } >"$I/oblique.nrrd"
{ hdr $'encoding: raw\nspace: left-posterior-superior\nspace directions: (-1,0,0) (0,-1,0) (0,0,2)'; printf '\n%s' "$vox"; } >"$I/flipped.nrrd"
{ printf 'NRRD0004\ntype: double\ndimension: 3\nsizes: 1 1 2\nendian: little\nencoding: raw\n\n'; printf '\0\0\0\0\0\0\xf0\x3f\0\0\0\0\0\0\0\x40'; } >"$I/double.nrrd"
{ printf 'NRRD0004\ntype: uchar\ndimension: 4\nsizes: 3 2 2 2\nencoding: raw\n\n'; head -c 24 /dev/zero; } >"$I/dim4.nrrd"
echo "## 1. NRRD features"
echo
echo "| input | semiframe's reader | teem |"
echo "|---|---|---|"
for f in bzip2.nrrd hex.nrrd list.nhdr pattern.nhdr oblique.nrrd flipped.nrrd double.nrrd dim4.nrrd; do
  o=$("$ours" "$I/$f" 2>&1 | grep -E '^(range|semiframe)' | head -1 | sed "s|$I/||")
  t=$("$B/teem_eval" "$I/$f" 2>&1 | head -1 | sed "s|$I/||")
  echo "| \`$f\` | ${o//|/\\|} | ${t//|/\\|} |"
done
# ---- 2. bad inputs ----
nrrd() { printf 'NRRD0004\ntype: %s\ndimension: 3\nsizes: %s\nencoding: %s\n%s\n' "$1" "$2" "$3" "${4:-}"; }
zeros() { head -c "$1" /dev/zero; }
{ printf 'NRRX0004\n\n'; zeros 8; } >"$I/magic.nrrd"
{ nrrd quaternion "2 2 2" raw; zeros 8; } >"$I/type.nrrd"
{ nrrd uchar "2 0 2" raw; } >"$I/size0.nrrd"
{ nrrd uchar "100000 100000 100000" raw; zeros 8; } >"$I/huge.nrrd"
{ nrrd uchar "2000 2000 2000" gzip; printf '\x1f\x8b\x08\x00\x00\x00\x00\x00'; } >"$I/hugegz.nrrd"
{ nrrd uchar "2 2 x" raw; zeros 8; } >"$I/num.nrrd"
{ nrrd uchar "2 2 2" raw; zeros 7; } >"$I/trunc.nrrd"
{ nrrd uchar "2 2 2" raw; zeros 9; } >"$I/long.nrrd"
{ nrrd uchar "2 2 2" gzip; printf '\x1f\x8b\x08\x00garbage-not-deflate'; } >"$I/gz.nrrd"
nrrd uchar "2 2 2" raw "data file: nothere.raw" >"$I/det.nhdr"
{ printf 'NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nencoding: ascii\n\n1 nan\n'; } >"$I/nan.nrrd"
{ printf 'NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nendian: little\nencoding: raw\n\n'; printf '\0\0\x80\x3f\0\0\xc0\x7f'; } >"$I/nanraw.nrrd"
{ printf 'NRRD0004\ntype: uchar\nsizes: 2 2 2\nencoding: raw\n\n'; zeros 8; } >"$I/nodim.nrrd"
{ nrrd uchar "2 2 2" raw 'spacings: nan 1 1'; zeros 8; } >"$I/nanspacing.nrrd"
{ nrrd uchar "2 2 2" raw 'spacings: -1 1 1'; zeros 8; } >"$I/negspacing.nrrd"
{ nrrd uchar "2 2 2" ascii; printf '1 2 3 4 5 6 7 300\n'; } >"$I/range.nrrd"
echo
echo "## 2. Bad inputs (ASan+UBSan builds of both)"
echo
echo "| input | semiframe: exit, lines, names file | teem: exit, lines, names file, sanitizer | teem's first line |"
echo "|---|---|---|---|"
for f in magic.nrrd type.nrrd size0.nrrd huge.nrrd hugegz.nrrd num.nrrd trunc.nrrd long.nrrd gz.nrrd det.nhdr nan.nrrd \
         nanraw.nrrd nodim.nrrd nanspacing.nrrd negspacing.nrrd range.nrrd; do
  row() { # row PROGRAM FILE -> "exit N, L lines, names: y/n[, sanitizer]"
    local err rc
    err=$(ASAN_OPTIONS=allocator_may_return_null=0 "$1" "$2" 2>&1 >/dev/null); rc=$?
    local l; l=$(printf '%s' "$err" | grep -c '')
    local nm=n; [[ $err == *"$(basename "$2")"* ]] && nm=y
    local san=""; grep -qE 'Sanitizer|runtime error' <<<"$err" && san=", **sanitizer: $(grep -m1 -oE '(AddressSanitizer|LeakSanitizer|runtime error)[^(]*' <<<"$err" | head -c 80)**"
    [[ $rc == 0 ]] && san="$san, **accepted**"
    echo "exit $rc, $l lines, names: $nm$san"
  }
  first=$("$B/teem_eval" "$I/$f" 2>&1 >/dev/null | head -1 | sed "s|$I/||" | cut -c1-110)
  echo "| \`$f\` | $(row "$ours" "$I/$f") | $(row "$B/teem_eval" "$I/$f") | ${first//|/\\|} |"
done
# ---- 3. fuzz smoke ----
cp tests/fuzz/corpus/nrrd/* "$B/fuzzwork/"
(cd "$B" && ./teem_fuzz -max_total_time="$secs" -rss_limit_mb=1536 -malloc_limit_mb=512 -timeout=10 -max_len=65536 \
   -artifact_prefix=art/ fuzzwork >fuzz.log 2>&1); frc=$?
echo
echo "## 3. libFuzzer on teem's nrrdRead, ${secs} s (limits as make fuzz)"
echo
execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$B/fuzz.log" | tail -n1)
[[ -n $execs ]] || execs=$(sed -n 's/^#\([0-9]*\).*/\1/p' "$B/fuzz.log" | tail -n1)
if ((frc == 0)); then echo "clean: ${execs:-?} executions"
else
  echo "stopped after ${execs:-?} executions: $(grep -m1 -E 'ERROR|SUMMARY' "$B/fuzz.log" | sed 's/==[0-9]*==//' | cut -c1-160)"
  echo
  echo "first frames in teem: $(grep -E '^    #[0-9]+ .* in [a-zA-Z_]+ \(/(usr/)?lib/libteem' "$B/fuzz.log" | head -3 | sed 's/.* in \([a-zA-Z_]*\) .*/\1/' | tr '\n' ' ')"
fi
