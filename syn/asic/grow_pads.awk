# grow_pads.awk -v a=MIN_AREA_UM2 CELLS.lef FILE — FILE (the same LEF, or a placed DEF)
# with every metal rectangle below the minimum area a stretched along its layer's routing
# direction (from the LEF's LAYER ... DIRECTION) until it has that area, keeping its width
# across the tracks: in a LEF, the metal pads of each VIA, about their centre; in a DEF, the
# I/O pins ("+ LAYER metalN ( x1 y1 ) ( x2 y2 )" then "+ PLACED ( x y ) N", DEF units from
# UNITS DISTANCE MICRONS), away from the core: the pin's inner end stays where it is and the
# outer end moves towards the nearer die edge (past it, for a pin placed on the edge), so a
# grown pin comes no closer to the wires and vias beside it inside the die. A pin placed in
# another orientation than N, or a pin rectangle whose PLACED line does not follow it, stops
# it.
# metal1 is left alone: a via's metal1 pad lands on a cell pin, which has the area, and a
# grown one no longer fits beside the cells' metal1 (on OSU 0.18 um qrouter then finds no
# tap point on 2,228 cell pins).
# grow(LO1, HI1, LO2, HI2, VERTICAL, SCALE, TOWARD): "x1 y1 x2 y2" (1 = x, 2 = y); TOWARD 0
# about the centre, -1 the low end moves, +1 the high end
function grow(lo1, hi1, lo2, hi2, vertical, scale, toward,    w, lo, hi, need, g, c) {
  if (vertical) { w = hi1 - lo1; lo = lo2; hi = hi2 }
  else          { w = hi2 - lo2; lo = lo1; hi = hi1 }
  if ((hi - lo) * w >= a * scale * scale - 1e-9) return lo1 " " lo2 " " hi1 " " hi2
  need = a * scale * scale / w
  # round the new length up to the grid (0.01 um in a LEF, one DEF unit in a DEF)
  g = (scale == 1) ? 0.02 : 2
  need = g * int(need / g + 0.999999)
  if (toward == 0)      { c = (lo + hi) / 2; lo = c - need / 2; hi = c + need / 2 }
  else if (toward < 0)  lo = hi - need
  else                  hi = lo + need
  if (vertical) return lo1 " " lo " " hi1 " " hi
  return lo " " lo2 " " hi " " hi2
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
  split(grow($2, $4, $3, $5, dir[lay], 1, 0), r, " ")
  printf "    RECT %.3f %.3f %.3f %.3f ;\n", r[1], r[2], r[3], r[4]; next
}
# DEF: units, die, pins (a pin's LAYER line is held until its PLACED line says where it is)
$1 == "UNITS" && $2 == "DISTANCE" { u = $4 }
$1 == "DIEAREA" { dx1 = $3; dy1 = $4; dx2 = $7; dy2 = $8 }
$1 == "PINS" { inpins = 1 }
$1 == "END" && $2 == "PINS" { inpins = 0 }
inpins && $1 == "+" && $2 == "LAYER" && ($3 in dir) && $4 == "(" && $8 == "(" { held = $0; next }
held != "" && $1 == "+" && $2 == "PLACED" {
  if ($7 != "N") { print FILENAME ":" FNR ": pin placed " $7 ", only N is handled" > "/dev/stderr"; exit 1 }
  px = $4; py = $5; line = $0; $0 = held; held = ""
  v = dir[$3]
  # away from the core: towards the nearer of the two die edges across the pin's layer
  if (v) t = (py - dy1 < dy2 - py) ? -1 : 1
  else   t = (px - dx1 < dx2 - px) ? -1 : 1
  split(grow($5, $9, $6, $10, v, u, t), r, " ")
  $5 = int(r[1]); $6 = int(r[2]); $9 = int(r[3]); $10 = int(r[4])
  print "  " $0; print line; next
}
held != "" { print FILENAME ":" FNR ": a pin's LAYER line not followed by its PLACED line" > "/dev/stderr"; exit 1 }
{ print }
