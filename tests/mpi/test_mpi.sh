#!/usr/bin/env bash
# test_mpi.sh — semiframe-mpi under mpirun with 1, 2, 3 and 4 ranks (oversubscribed)
# against the single-process `semiframe render`, bit for bit (docs/mpi.md).
#
# Environment (set by mk/mpi.mk): MPIRUN (mpirun with its flags), BIN (build/bin),
# SHARED_DATA. For every run and frame: root stream and PNG identical to the
# single-process run; per-rank bytes read equal to the rank's blocks plus ghost
# layers computed HERE from the grid (not taken from the program), below the whole
# data; no voxel read after frame 0 (a new view moves only semiframes); bytes sent =
# frames sent x stream size. Each check is shown able to fail: --fault order (a
# wrong front bit) must change the root and PNG, --fault ghost (a wider read) and
# --fault reload (voxels read again per frame) must be caught by the byte checks,
# and the stream-size check must reject a doctored report row.
# Three of the runs use the sanitized build (ASan+UBSan). Budget: < 90 s on 2 cores.
set -uo pipefail
MPIRUN=${MPIRUN:-mpirun --oversubscribe}
BIN=${BIN:-build/bin}
export SHARED_DATA=${SHARED_DATA:-../shared/data}
export OMPI_MCA_btl_vader_single_copy_mechanism=none
D=build/mpi-test
rm -rf "$D" && mkdir -p "$D"
W=64 H=64
SETS=(--set image.width=$W --set image.height=$H --set render.threads=1)
STREAM_BYTES=$((64 + W * H * 4 * 2)) # header + 4 lanes of 2 bytes (W=16)
. "$(dirname "$0")/../../scripts/lib.sh"

# single-process reference: ref NAME SCENE [extra --set ...]
ref() {
  local name=$1 scene=$2; shift 2
  local src=(--default); [[ $scene != default ]] && src=("$scene")
  "$BIN/semiframe-render" "${src[@]}" "${SETS[@]}" "$@" --out "$D/ref/$name" >"$D/ref_$name.log" 2>&1 ||
    { fail "reference $name" "$(tail -1 "$D/ref_$name.log")"; return 1; }
}
# mpi NAME NRANKS SCENE [semiframe-mpi options]; SAN=1 runs the sanitized twin
# (Open MPI's own allocations are not ours to leak-check: detect_leaks=0)
mpi() {
  local name=$1 n=$2 scene=$3 prog=$BIN/semiframe-mpi; shift 3
  [[ ${SAN:-0} == 1 ]] && prog=$BIN/semiframe-mpi-san
  local src=(--default); [[ $scene != default ]] && src=("$scene")
  ASAN_OPTIONS=detect_leaks=0 timeout 120 $MPIRUN -n "$n" "$prog" "${src[@]}" "${SETS[@]}" "$@" --out "$D/$name" \
    >"$D/$name.log" 2>&1 || { fail "mpi $name runs" "$(tail -2 "$D/$name.log" | tr '\n' ' ')"; return 1; }
}
# same_frame MPI_RUN FRAME REF: root stream and PNG bit-identical
same_frame() {
  cmp -s "$D/$1/frame_$(printf %04d "$2")/root.sfs" "$D/ref/$3/model_root.sfs"
  check "$1 frame $2 root stream == single process ($3)" $?
  cmp -s "$D/$1/frame_$(printf %04d "$2")/render.png" "$D/ref/$3/render.png"
  check "$1 frame $2 image == single process ($3)" $?
}

# Expected voxel bytes per rank, from first principles: block i of B along N voxels
# is [floor(i*N/B), floor((i+1)*N/B)); the read box adds GLO below and GHI above,
# clipped to the volume; VB bytes a voxel. Reads the "blocks per rank" line.
expected_bytes() { # LOG GX GY GZ NX NY NZ VB GLO GHI -> "rank bytes" lines
  awk -v gx="$2" -v gy="$3" -v gz="$4" -v nx="$5" -v ny="$6" -v nz="$7" -v vb="$8" -v glo="$9" -v ghi="${10}" '
    function st(i, n, b) { return int(i * n / b) }
    function ext(i, n, b,   lo, hi) { lo = st(i, n, b) - glo; hi = st(i + 1, n, b) + ghi;
      if (lo < 0) lo = 0; if (hi > n) hi = n; return hi - lo }
    /blocks per rank:/ { sub(/.*blocks per rank: */, "");
      for (f = 1; f <= NF; f++) { split($f, rb, ":"); r = rb[1]; tot = 0;
        if (rb[2] != "-") { nb = split(rb[2], bl, ",");
          for (q = 1; q <= nb; q++) { b = bl[q]; i = b % gx; j = int(b / gx) % gy; k = int(b / (gx * gy));
            tot += ext(i, nx, gx) * ext(j, ny, gy) * ext(k, nz, gz) * vb } }
        print r, tot } }' "$1"
}
# bytes_ok RUN GRID(3) DIMS(3) VB GLO GHI: frame 0 reads == first-principles count, < whole data (P>1)
bytes_check() { # prints nothing, exit 0 when every rank matches
  local run=$1; shift
  local exp; exp=$(expected_bytes "$D/$run.log" "$@") || return 1
  awk -v expv="$exp" 'BEGIN { n = split(expv, e, "\n"); for (i = 1; i <= n; i++) { split(e[i], p, " "); want[p[1]] = p[2] } }
    NR > 1 && $1 == 0 { seen++; if (!($3 in want) || $7 != want[$3]) bad++; if ($2 > 1 && $7 >= $10) bad++ }
    END { exit (seen > 0 && !bad) ? 0 : 1 }' "$D/$run/mpi_report.tsv"
}
# no voxel read after frame 0; every frame's bytes sent = frames sent x stream size
noreread_check() { awk 'NR > 1 && $1 > 0 && ($6 != 0 || $7 != 0) { bad++ } NR > 1 && $1 > 0 { seen++ }
    END { exit (seen > 0 && !bad) ? 0 : 1 }' "$1"; }
sent_check() { awk -v sb="$STREAM_BYTES" 'NR > 1 { if ($13 != $15 * sb) bad++; if ($2 > 1 && $1 == 0) tot[$1] += $15 }
    END { exit bad ? 1 : 0 }' "$1"; }

[[ -x $BIN/semiframe-mpi ]] || { fail "build" "$BIN/semiframe-mpi missing (make mpi)"; exit 1; }

# ---- default scene (Marschner-Lobb, staged to NRRD by rank 0): orbit of 3 + a new transfer function
"$BIN/semiframe-render" --print-default |
  sed -e 's/^alpha = 0.50  0.70/alpha = 0.50  0.35/' -e 's/^color = 0.50  1.00 0.85 0.45/color = 0.50  0.40 1.00 0.45/' \
    >"$D/default_tf2.ini"
grep -q '0.35' "$D/default_tf2.ini" && ! cmp -s <("$BIN/semiframe-render" --print-default) "$D/default_tf2.ini"
check "second transfer function differs from the default" $?
ref ml_a35 default
ref ml_a155 default --set camera.azimuth=155
ref ml_a275 default --set camera.azimuth=275
ref ml_tf2 "$D/default_tf2.ini"
for n in 1 2 3 4; do
  mpi ml_p$n "$n" default --orbit 3 --frame "$D/default_tf2.ini" || continue
  same_frame ml_p$n 0 ml_a35
  same_frame ml_p$n 1 ml_a155
  same_frame ml_p$n 2 ml_a275
  same_frame ml_p$n 3 ml_tf2
  # ML 128^3 float32 staged NRRD; shading: 1 ghost layer below, 2 above
  bytes_check ml_p$n 2 2 2 128 128 128 4 1 2
  check "ml_p$n per-rank bytes read == blocks + ghosts (first principles), < whole file" $?
  noreread_check "$D/ml_p$n/mpi_report.tsv"
  check "ml_p$n frames 1..3 (new view, new transfer function) read no voxels" $?
  sent_check "$D/ml_p$n/mpi_report.tsv"
  check "ml_p$n bytes moved = semiframes sent x $STREAM_BYTES" $?
done
# the leaves too (each rank writes its own blocks' streams)
SAN=1 mpi ml_leaves 3 default --assign roundrobin --write-leaves && {
  bad=0
  for f in "$D"/ref/ml_a35/semiframes/block_*.sfs; do
    cmp -s "$f" "$D/ml_leaves/frame_0000/semiframes/$(basename "$f")" || bad=$((bad + 1))
  done
  check "ml_leaves: 8 block semiframes written by 3 ranks (roundrobin) == single process" $bad "$bad differ"
  same_frame ml_leaves 0 ml_a35
}

# ---- CT head: 2x2x3 on 1..4 ranks, 5 blocks on 3 ranks, scattered maps. The shipped
# data/headsq.nrrd is gzip, which a rank can only inflate from the start: staged here as
# a raw float32 NRRD (the same values, exact in float) so that each rank reads its box only.
"$BIN/semiframe-volume_info" data/headsq.nrrd --write-nrrd "$D/headsq_raw.nrrd" >"$D/stage_ct.log" 2>&1
check "CT head staged as raw NRRD" $? "$(tail -1 "$D/stage_ct.log")"
sed 's|^file = .*|file = headsq_raw.nrrd|' scenes/ct_head.ini >"$D/ct_head.ini"
ct=$D/ct_head.ini
ref ct "$ct"
ref ct5 "$ct" --set "blocks.grid=5 1 1"
for n in 1 2 3 4; do
  mpi ct_p$n "$n" "$ct" || continue
  same_frame ct_p$n 0 ct
  bytes_check ct_p$n 2 2 3 64 64 93 4 1 2
  check "ct_p$n per-rank bytes read == blocks + ghosts (first principles), < whole file" $?
done
mpi ct5_p3 3 "$ct" --set "blocks.grid=5 1 1" && {
  same_frame ct5_p3 0 ct5
  bytes_check ct5_p3 5 1 1 64 64 93 4 1 2
  check "ct5_p3 (5 blocks on 3 ranks) bytes read == blocks + ghosts" $?
}
mpi ct5_map 3 "$ct" --set "blocks.grid=5 1 1" --assign 2,0,1,0,2 && {
  same_frame ct5_map 0 ct5
  bytes_check ct5_map 5 1 1 64 64 93 4 1 2
  check "ct5_map (blocks 2,0,1,0,2) bytes read == blocks + ghosts" $?
}
mpi ct_st4 4 "$ct" --assign subtree && {
  same_frame ct_st4 0 ct
  awk -F'\t' 'NR > 1 { n += $15 } END { exit n == 3 ? 0 : 1 }' "$D/ct_st4/mpi_report.tsv"
  check "ct_st4 (--assign subtree): exactly P-1 = 3 semiframes cross ranks" $?
  bytes_check ct_st4 2 2 3 64 64 93 4 1 2
  check "ct_st4 bytes read == blocks + ghosts" $?
}
SAN=1 mpi ct_rr4 4 "$ct" --assign roundrobin --check && {
  same_frame ct_rr4 0 ct
  grep -q '^check frame 0: distributed root == the C model tree' "$D/ct_rr4.log"
  check "ct_rr4 --check: rank 0's C model tree over the gathered leaves == the distributed root" $?
}

# ---- MR head: isosurface (chip Z mode), perspective, uneven map; staged as the CT head is
"$BIN/semiframe-volume_info" data/HeadMRVolume.nrrd --write-nrrd "$D/mr_raw.nrrd" >"$D/stage_mr.log" 2>&1
check "MR head staged as raw NRRD" $? "$(tail -1 "$D/stage_mr.log")"
sed 's|^file = .*|file = mr_raw.nrrd|' scenes/mr_head.ini >"$D/mr_head.ini"
mr=$D/mr_head.ini
ref mr "$mr"
mpi mr_p2 2 "$mr" --assign 1,1,1,1,1,1,1,0 && same_frame mr_p2 0 mr
SAN=1 mpi mr_p3 3 "$mr" && {
  same_frame mr_p3 0 mr
  # 48x62x42 float32; isosurface ghosts: gradients (1 below, 2 above) plus the step back
  # to the previous sample, ceil(step/spacing) + 1 = 2, on both sides (sf_render.h)
  bytes_check mr_p3 2 2 2 48 62 42 4 3 4
  check "mr_p3 (isosurface ghosts) bytes read == blocks + ghosts" $?
}

# ---- every check above able to fail
mpi ml_fault_order 2 default --fault order && {
  cmp -s "$D/ml_fault_order/frame_0000/root.sfs" "$D/ref/ml_a35/model_root.sfs"
  check "canary: a flipped root front bit changes the root stream" $((! $?))
  cmp -s "$D/ml_fault_order/frame_0000/render.png" "$D/ref/ml_a35/render.png"
  check "canary: a flipped root front bit changes the image" $((! $?))
}
timeout 120 $MPIRUN -n 2 "$BIN/semiframe-mpi" --default "${SETS[@]}" --check --fault order --out "$D/ml_fault_check" \
  >"$D/ml_fault_check.log" 2>&1
rc=$?
[[ $rc != 0 ]] && grep -q 'DIFFERS FROM' "$D/ml_fault_check.log"
check "canary: --check fails (non-zero exit) on a flipped root front bit" $?
mpi ct_fault_ghost 3 "$ct" --fault ghost && {
  bytes_check ct_fault_ghost 2 2 3 64 64 93 4 1 2
  check "canary: reading one voxel more than the ghosts fails the byte check" $((! $?))
}
mpi ml_fault_reload 2 default --orbit 2 --fault reload && {
  noreread_check "$D/ml_fault_reload/mpi_report.tsv"
  check "canary: reading the voxels again per frame fails the no-reread check" $((! $?))
}
if [[ -f $D/ml_p2/mpi_report.tsv ]]; then
  awk -F'\t' -v OFS='\t' 'NR == 2 { $13 = $13 + 2 } { print }' "$D/ml_p2/mpi_report.tsv" >"$D/doctored.tsv"
  sent_check "$D/doctored.tsv"
  check "canary: a report row with 2 bytes too many fails the bytes-moved check" $((! $?))
fi
# a bad option and a bad map are one-line errors with a non-zero status
$MPIRUN -n 2 "$BIN/semiframe-mpi" --default --assign 0,1 >"$D/badmap.log" 2>&1
rc=$?
[[ $rc != 0 ]] && grep -q -- '--assign 0,1' "$D/badmap.log"
check "a block map of the wrong length is refused, naming --assign" $?

finish
