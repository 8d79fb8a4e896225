#!/usr/bin/env bash
# scaling.sh — the scaling table of docs/mpi.md: semiframe-mpi on 1..4 ranks of this
# machine, render and composite time, bytes read per rank and bytes moved per frame.
#
# Environment (mk/mpi.mk sets them): MPIRUN, BIN, SHARED_DATA; RANKS (default "1 2 3 4"),
# FRAMES (orbit length, default 4). Writes build/mpi-bench/scaling.md (markdown) and
# prints it. Times are means over the orbit's frames 1.. (frame 0 also reads the voxels).
# The machine is shared: CPU times (per rank, the work it did) are printed beside wall
# times; on P free cores the frame time is the slowest rank's CPU time.
set -euo pipefail
MPIRUN=${MPIRUN:-mpirun --oversubscribe}
BIN=${BIN:-build/bin}
export SHARED_DATA=${SHARED_DATA:-../shared/data}
export OMPI_MCA_btl_vader_single_copy_mechanism=none
RANKS=${RANKS:-1 2 3 4}
FRAMES=${FRAMES:-4}
D=build/mpi-bench
mkdir -p "$D"
out=$D/scaling.md

# CONFIG: label | scene | extra options
configs=(
  "ML 128^3, 2x2x2, 256x256|--default|--set render.threads=1"
  "ML 128^3, 4x4x4, 256x256|--default|--set render.threads=1 --set blocks.grid=4_4_4"
  "CT head 64x64x93 u16, 2x2x3, 256x256|scenes/ct_head.ini|--set render.threads=1"
  "CT head, 2x2x3, 256x256, --assign subtree|scenes/ct_head.ini|--set render.threads=1 --assign subtree"
)
{
  echo "| volume, grid, image | ranks | blocks/rank | render wall ms | render CPU ms (slowest rank) | render CPU ms (all ranks) | composite wall ms | chip CPU ms (slowest) | codec CPU ms (slowest) | semiframes moved/frame | bytes moved/frame | bytes read per rank (min..max) | volume data bytes |"
  echo "|---|---|---|---|---|---|---|---|---|---|---|---|---|"
} >"$out"
for c in "${configs[@]}"; do
  IFS='|' read -r label scene extra <<<"$c"
  for n in $RANKS; do
    run=$D/run_$(echo "$label" | tr -c 'A-Za-z0-9' _)_p$n
    # blocks.grid values hold spaces: written with '_' above, split back here
    opts=()
    for o in $extra; do opts+=("${o//_/ }"); done
    [[ $scene == --default ]] && src=(--default) || src=("$scene")
    $MPIRUN -n "$n" "$BIN/semiframe-mpi" "${src[@]}" "${opts[@]}" --orbit "$FRAMES" --out "$run" >"$run.log" 2>&1 ||
      { echo "scaling: $label on $n ranks failed:" >&2; tail -3 "$run.log" >&2; exit 1; }
    awk -F'\t' -v label="$label" -v n="$n" -v frames="$FRAMES" '
      NR == 1 { next }
      $1 == 0 { rd = $7; if (rmin == "" || rd < rmin) rmin = rd; if (rd > rmax) rmax = rd; data = $10
                if ($4 > bmax) bmax = $4; if (bmin == "" || $4 < bmin) bmin = $4 }
      $1 > 0 || frames == 1 {
        f = $1; if ($11 > rw[f]) rw[f] = $11; if ($18 > rc[f]) rc[f] = $18; rall[f] += $18
        if ($12 > cw[f]) cw[f] = $12; if ($19 > cc[f]) cc[f] = $19; if ($20 > cd[f]) cd[f] = $20
        mv[f] += $15; mb[f] += $13; fr[f] = 1 }
      END {
        k = 0; for (f in fr) { k++; a += rw[f]; b += rc[f]; t += rall[f]; d += cw[f]; e += cc[f]; g += cd[f]; m += mv[f]; y += mb[f] }
        printf "| %s | %d | %s | %.0f | %.0f | %.0f | %.1f | %.2f | %.2f | %.0f | %.0f | %d..%d | %d |\n",
          label, n, (bmin == bmax ? bmin : bmin ".." bmax), a / k, b / k, t / k, d / k, e / k, g / k, m / k, y / k,
          rmin, rmax, data }' "$run/mpi_report.tsv" >>"$out"
  done
done
echo "machine: $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg) at the end; Open MPI $(mpirun --version | head -1 | awk '{print $NF}')" >>"$out"
cat "$out"
