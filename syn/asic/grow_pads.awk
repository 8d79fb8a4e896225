# grow_pads.awk -v a=MIN_AREA_UM2 CELLS.lef FILE — FILE (the same LEF, or a placed DEF)
# with every metal rectangle below the minimum area a stretched along its layer's routing
# direction (from the LEF's LAYER ... DIRECTION) until it has that area, keeping its width
# across the tracks and its centre: in a LEF, the metal pads of each VIA; in a DEF, the I/O
# pins ("+ LAYER metalN ( x1 y1 ) ( x2 y2 )", DEF units from UNITS DISTANCE MICRONS).
# metal1 is left alone: a via's metal1 pad lands on a cell pin, which has the area, and a
# grown one no longer fits beside the cells' metal1 (on OSU 0.18 um qrouter then finds no
# tap point on 2,228 cell pins).
function grow(lo1, hi1, lo2, hi2, vertical, scale,    w, l, c, need) {
  # returns "x1 y1 x2 y2"; 1 = x, 2 = y
  if (vertical) { w = hi1 - lo1; l = hi2 - lo2; c = (lo2 + hi2) / 2 }
  else          { w = hi2 - lo2; l = hi1 - lo1; c = (lo1 + hi1) / 2 }
  need = a * scale * scale / w
  if (l * w >= a * scale * scale - 1e-9) return lo1 " " lo2 " " hi1 " " hi2
  # round the new length up to the grid (0.01 um in a LEF, one DEF unit in a DEF)
  g = (scale == 1) ? 0.02 : 2
  need = g * int(need / g + 0.999999)
  if (vertical) return lo1 " " (c - need / 2) " " hi1 " " (c + need / 2)
  return (c - need / 2) " " lo2 " " (c + need / 2) " " hi2
}
FNR == NR {
  if ($1 == "LAYER" && NF == 2) cur = $2
  if ($1 == "DIRECTION" && cur != "") dir[cur] = ($2 ~ /^VERTICAL/)
  if ($1 == "END" && $2 == cur) cur = ""
  next
}
# LEF: vias
$1 == "VIA" { invia = 1 }
invia && $1 == "END" { invia = 0 }
invia && $1 == "LAYER" { lay = $2 }
invia && $1 == "RECT" && (lay in dir) && lay != "metal1" {
  split(grow($2, $4, $3, $5, dir[lay], 1), r, " ")
  printf "    RECT %.3f %.3f %.3f %.3f ;\n", r[1], r[2], r[3], r[4]; next
}
# DEF: units and pins
$1 == "UNITS" && $2 == "DISTANCE" { u = $4 }
$1 == "PINS" { inpins = 1 }
$1 == "END" && $2 == "PINS" { inpins = 0 }
inpins && $1 == "+" && $2 == "LAYER" && ($3 in dir) && $4 == "(" && $8 == "(" {
  split(grow($5, $9, $6, $10, dir[$3], u), r, " ")
  $5 = int(r[1]); $6 = int(r[2]); $9 = int(r[3]); $10 = int(r[4])
  print "  " $0; next
}
{ print }
