#!/usr/bin/env bash
# run.sh — `make bench-peers`: semiframe's ray caster against VTK's fixed-point ray
# caster and VolPack's shear-warp on one workload (bench/peers/sf_peer.c says which),
# printed as the markdown tables of docs/renderer.md ("Against VTK and VolPack"), and
# written to OUT/table.md.
#
# For every case (volume), shading off/on and 1 and 2 threads, each renderer (semiframe in
# precision double and in precision single, VTK, VolPack) renders
# FRAMES frames 1 degree apart after one untimed frame; a run reports the median of its
# frames' wall ms (and of their CPU ms over all threads: on a shared machine the wall
# clock also measures the waits for a core) and the table gives the median over REPS
# runs, the runs of the four renderers and the machine's measure (two one-thread runs of
# precision single at once) interleaved (the order rotates every repeat) so that a change
# in the machine's load hits them alike. Image error: PSNR (peak 1, R, G, B) of each
# renderer's 8-bit frames PSNR_FRAMES against the ground truth (sf_peer truth: one block,
# double, step 1/8 voxel, no early termination; cached in OUT/truth until sf_peer
# changes), all frames' squared errors pooled. VolPack is single-threaded: its 2-thread
# rows repeat the 1-thread run.
#
# Environment: SF_PEER, VOLPACK_PEER (the programs), OUT (work directory),
# SHARED_DATA, REPS (3), ONLY (case names to run, default all), VOLUMES (extra 8-bit
# volumes, any format semiframe reads), FRAMES (20), PSNR_FRAMES (1,11), THREADS ("1 2").
# Needs an X display for VTK: the Makefile runs it under xvfb-run.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
: "${SF_PEER:?}" "${VOLPACK_PEER:?}" "${OUT:?}"
SHARED_DATA=${SHARED_DATA:-../shared/data}
REPS=${REPS:-3}
FRAMES=${FRAMES:-20}
PSNR_FRAMES=${PSNR_FRAMES:-1,11}
THREADS=${THREADS:-1 2}
PY=/usr/bin/python3

mkdir -p "$OUT/cases" "$OUT/truth" "$OUT/img"
vols=()
for v in ${VOLUMES:-}; do vols+=(--volume "$v"); done
"$SF_PEER" prep --data "$SHARED_DATA" --out "$OUT/cases" --frames "$FRAMES" "${vols[@]}" >"$OUT/cases/list.txt"
cases=()
while read -r name rest; do
  if [[ -z ${ONLY:-} || " $ONLY " == *" $name "* ]]; then cases+=("$name"); fi
done <"$OUT/cases/list.txt"
((${#cases[@]})) || { echo "run.sh: no case matches ONLY='$ONLY'" >&2; exit 1; }

# run RENDERER CASE SHADE THREADS SAVE_DIR: prints the run's ms per frame
run() {
  local r=$1 c=$OUT/cases/$2 s=$3 t=$4 save=$5 saves=$PSNR_FRAMES out
  [[ -n $save ]] || saves=""
  mkdir -p "${save:-$OUT/img}"
  case $r in
    semiframe) out=$("$SF_PEER" render --case "$c" --shade "$s" --threads "$t" --frames "$FRAMES" \
                       --save "${save:-$OUT/img}" --save-frames "${saves:--1}") ;;
    single)    out=$("$SF_PEER" render --case "$c" --shade "$s" --threads "$t" --frames "$FRAMES" --precision single \
                       --save "${save:-$OUT/img}" --save-frames "${saves:--1}") ;;
    vtk)       out=$("$PY" "$here/vtk_peer.py" "$c" "$s" "$t" "$FRAMES" "${save:-$OUT/img}" "${saves}") ;;
    volpack)   out=$("$VOLPACK_PEER" "$c" "$s" "$FRAMES" "${save:-$OUT/img}" "${saves:--1}") ;;
    pair)      # two one-thread runs of precision single at once: what the machine gives two
               # independent jobs; the mean of their two ms per frame
               "$SF_PEER" render --case "$c" --shade "$s" --threads 1 --frames "$FRAMES" --precision single \
                 --save "$OUT/img" --save-frames -1 >"$OUT/pair.out" & local other=$!
               out=$("$SF_PEER" render --case "$c" --shade "$s" --threads 1 --frames "$FRAMES" --precision single \
                       --save "$OUT/img" --save-frames -1)
               wait "$other"
               out+=$'\n'$(cat "$OUT/pair.out") ;;
  esac
  awk '$1 == "ms_per_frame" { w += $2; n++ } $1 == "cpu_ms_per_frame" { c += $2 } END { print w / n "\t" c / n }' <<<"$out"
}

# semiframe: precision double; single: precision single; pair: two one-thread runs of
# single at once (the thread table's measure of the machine; not a renderer)
renderers=(semiframe single vtk volpack pair)
times=$OUT/times.tsv
: >"$times"
for ((rep = 0; rep < REPS; rep++)); do
  for c in "${cases[@]}"; do
    for s in 0 1; do
      for t in $THREADS; do
        for ((k = 0; k < ${#renderers[@]}; k++)); do
          r=${renderers[$(((k + rep) % ${#renderers[@]}))]}
          [[ ($r == volpack || $r == pair) && $t != 1 ]] && continue
          [[ $r == pair && " $THREADS " != *" 2 "* ]] && continue
          save=""
          ((rep == 0)) && save=$OUT/img/$c-s$s-t$t-$r
          ms=$(run "$r" "$c" "$s" "$t" "$save")
          printf '%s\t%s\t%s\t%s\t%s\n' "$c" "$s" "$t" "$r" "$ms" >>"$times"
          echo "bench-peers: rep $((rep + 1))/$REPS $c shade $s threads $t $r: ${ms%%$'\t'*} ms/frame wall, ${ms##*$'\t'} CPU" >&2
        done
      done
    done
  done
done

# The ground truth of each PSNR frame, then every saved image's squared error.
psnr_of() { # CASE SHADE DIR: PSNR pooled over the PSNR frames
  local c=$1 s=$2 d=$3 f mse sum=0 n=0
  for f in ${PSNR_FRAMES//,/ }; do
    local gt=$OUT/truth/$c-s$s-f$f.bin
    if [[ ! -s $gt || $SF_PEER -nt $gt ]]; then
      "$SF_PEER" truth --case "$OUT/cases/$c" --shade "$s" --frame "$f" --out "$gt"
    fi
    mse=$("$SF_PEER" psnr "$gt" "$(printf '%s/frame%03d.ppm' "$d" "$f")" | awk '{ print $2 }')
    sum=$(awk -v a="$sum" -v b="$mse" 'BEGIN { printf "%.12g", a + b }')
    n=$((n + 1))
  done
  awk -v s="$sum" -v n="$n" 'BEGIN { m = s / n; if (m > 0) printf "%.1f", 10 * log(1 / m) / log(10); else print "inf" }'
}

median() { sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }
# med CASE SHADE THREADS RENDERER FIELD (5 = wall ms, 6 = CPU ms)
med() { awk -F'\t' -v c="$1" -v s="$2" -v t="$3" -v r="$4" -v f="$5" '$1 == c && $2 == s && $3 == t && $4 == r { print $f }' "$times" | median; }

exec > >(tee "$OUT/table.md") # the tables also go to OUT/table.md
echo "| volume | shading | threads | semiframe double ms | semiframe single ms | VTK ms | VolPack ms | double / VTK | single / VTK | single / VolPack | CPU ms double / single / VTK | PSNR double dB | PSNR single dB | PSNR VTK dB | PSNR VolPack dB |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
for c in "${cases[@]}"; do
  for s in 0 1; do
    for t in $THREADS; do
      sf=$(med "$c" "$s" "$t" semiframe 5); sg=$(med "$c" "$s" "$t" single 5); vt=$(med "$c" "$s" "$t" vtk 5)
      vp=$(med "$c" "$s" 1 volpack 5)
      sfc=$(med "$c" "$s" "$t" semiframe 6); sgc=$(med "$c" "$s" "$t" single 6); vtc=$(med "$c" "$s" "$t" vtk 6)
      p_sf=$(psnr_of "$c" "$s" "$OUT/img/$c-s$s-t$t-semiframe")
      p_sg=$(psnr_of "$c" "$s" "$OUT/img/$c-s$s-t$t-single")
      p_vt=$(psnr_of "$c" "$s" "$OUT/img/$c-s$s-t$t-vtk")
      p_vp=$(psnr_of "$c" "$s" "$OUT/img/$c-s$s-t1-volpack")
      awk -v c="$c" -v s="$s" -v t="$t" -v sf="$sf" -v sg="$sg" -v vt="$vt" -v vp="$vp" -v sfc="$sfc" -v sgc="$sgc" \
        -v vtc="$vtc" -v a="$p_sf" -v g="$p_sg" -v b="$p_vt" -v d="$p_vp" \
        'BEGIN { printf "| %s | %s | %s | %.1f | %.1f | %.1f | %.1f%s | %.2f | %.2f | %.1f | %.0f / %.0f / %.0f | %s | %s | %s | %s |\n",
                 c, s ? "on" : "off", t, sf, sg, vt, vp, t == 1 ? "" : " (1 thread)", sf / vt, sg / vt, sg / vp, sfc,
                 sgc, vtc, a, g, b, d }'
    done
  done
done
# Thread scaling of each renderer (1 -> 2 threads, same run).
if [[ " $THREADS " == *" 1 "* && " $THREADS " == *" 2 "* ]]; then
  echo
  # machine: 2 x (one run alone) / (each of two runs at once), the speed-up that two
  # independent one-thread jobs get from the second core in the same run
  echo "| volume | shading | double 1 -> 2 threads | single 1 -> 2 threads | VTK 1 -> 2 threads | machine: two single runs at once | single / machine | single CPU ms per frame, 1 / 2 threads |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|"
  for c in "${cases[@]}"; do
    for s in 0 1; do
      awk -v c="$c" -v s="$s" -v a="$(med "$c" "$s" 1 semiframe 5)" -v b="$(med "$c" "$s" 2 semiframe 5)" \
        -v e="$(med "$c" "$s" 1 single 5)" -v f="$(med "$c" "$s" 2 single 5)" \
        -v g="$(med "$c" "$s" 1 single 6)" -v h="$(med "$c" "$s" 2 single 6)" \
        -v x="$(med "$c" "$s" 1 vtk 5)" -v y="$(med "$c" "$s" 2 vtk 5)" -v p="$(med "$c" "$s" 1 pair 5)" \
        'BEGIN { m = 2 * e / p; printf "| %s | %s | %.2fx | %.2fx | %.2fx | %.2fx | %.2f | %.0f / %.0f |\n", c, s ? "on" : "off",
                 a / b, e / f, x / y, m, e / f / m, g, h }'
    done
  done
fi
