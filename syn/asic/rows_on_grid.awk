# rows_on_grid.awk CELLS.lef PLACED.def — exits 1, naming the first offending row, when the
# placed cells' rows are off the horizontal routing grid: the library draws its cells'
# pins on tracks when a cell's origin sits OFFSET above a track of metal1 (the LEF's
# LAYER metal1 PITCH and OFFSET), so every row y must satisfy
#   (y - first metal1 track) mod PITCH == OFFSET        (DEF TRACKS Y ... LAYER metal1)
# Rows elsewhere put the pins between tracks and qrouter finds no tap point on many of them
# (measured on OSU 0.35 um with GrayWolf rowSep 1.5: rows at 4 + 50 k um, tracks at 2 k,
# 3,129 pins without a tap point). Prints the row count and the grid when all is well.
FNR == NR {
  if ($1 == "LAYER" && NF == 2) cur = $2
  if (cur == "metal1" && $1 == "PITCH") pitch = $2
  if (cur == "metal1" && $1 == "OFFSET") offset = $2
  if ($1 == "END" && $2 == cur) cur = ""
  next
}
$1 == "UNITS" && $2 == "DISTANCE" { u = $4 }
$1 == "TRACKS" && $2 == "Y" && $NF == ";" && $(NF - 1) == "metal1" { y0 = $3; step = $7 }
$1 == "-" && /PLACED|FIXED/ {
  for (i = 1; i <= NF; i++) if ($i == "PLACED" || $i == "FIXED") { y = $(i + 3); break }
  rows[y] = 1
}
END {
  if (pitch == "" || offset == "") { print "rows_on_grid.awk: no metal1 PITCH/OFFSET in " ARGV[1] > "/dev/stderr"; exit 2 }
  if (u == "" || y0 == "") { print "rows_on_grid.awk: no UNITS or metal1 TRACKS Y in " ARGV[2] > "/dev/stderr"; exit 2 }
  p = int(pitch * u + 0.5); o = int(offset * u + 0.5); n = 0
  for (y in rows) {
    n++
    r = (y - y0) % p; if (r < 0) r += p
    if (r != o) {
      printf "rows_on_grid.awk: %s: cells at y = %s are %s off the metal1 grid (tracks from %s every %s, pins need rows at %s above a track; DEF units)\n", ARGV[2], y, (r - o < 0 ? o - r : r - o), y0, p, o > "/dev/stderr"
      exit 1
    }
  }
  printf "%d rows on the metal1 grid (tracks from %s every %s, rows %s above a track)\n", n, y0, p, o
}
