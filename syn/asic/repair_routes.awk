# repair_routes.awk -v boxes="X1 Y1 X2 Y2;..." ROUTED.def ROUTED.def — the routed DEF with
# qrouter's known spacing defects mended where magic reports a spacing error (the boxes, in
# DEF units, from the flow's drc stage); every other line stays byte for byte. The defects:
#
#   offset tap   a metal1 stub "( XP YO ) ( XV * ) M2_M1" from an off-grid pin to a via, and a
#                metal2 wire of the same net starting at ( XV YG ) on the grid instead of at
#                the via (0 < |YG - YO| < a metal1 pitch): the via pad and the wire leave a
#                gap (an open, and a metal2 spacing error), and the via sits where the tap
#                goes: it is moved one metal2 track towards the pin (when the stub is longer
#                than a track; the metal1 spacing error under a neighbouring pin goes), and the
#                metal2 wire starts at it, jogging back to its track.
#   narrow neck  a special-net stub "metal1 W ( X Y )" of a net whose metal1 wire goes from
#                ( X Y' ) down or up to a via at ( X YV ): between the via pad and the pin
#                the wire is narrower than both (a notch); the stub is drawn W wide from the
#                via to the pin, ( X YV ) ( * Y ).
#   pin gap      a net's first wire starting beside its I/O pin on the pin's layer, on the
#                pin's line but outside its rectangle (less than 2 tracks from its centre):
#                the wire starts at the pin's centre.
#   via by a pin a via ending a wire within 2 metal2 tracks of another net's I/O pin, where
#                the net goes on from the via in one straight wire to a via up: the wire
#                below is carried on to that point and the two vias stacked there, so the
#                via pad leaves the pin.
#
# A box with no such defect within 1 um (100 DEF units at 100 per um) is left, and listed on
# stderr as "not repaired"; each repair is listed as "repaired: KIND net NET at X Y".
# Exit 0, or 1 when the DEF cannot be read (no TRACKS for metal1 or metal2).
function near(x, y,    i, hit) {  # whether an error box lies within 1 um of (x, y); marks those boxes
  for (i = 1; i <= nb; i++)
    if (x >= BX1[i] - 100 && x <= BX2[i] + 100 && y >= BY1[i] - 100 && y <= BY2[i] + 100) { used[i] = 1; hit = 1 }
  return hit
}
function pts(    f, k) {  # the points of the current statement into PX[1..], PY[1..]; returns their count
  k = 0
  for (f = 1; f <= NF; f++) if ($f == "(") {
    k++; PX[k] = ($(f + 1) == "*") ? PX[k - 1] : $(f + 1); PY[k] = ($(f + 2) == "*") ? PY[k - 1] : $(f + 2)
  }
  return k
}
function out() { print (($1 == "NEW") ? "  " : "") $0 }
function set_first(x, y,    f) {  # the statement's first point set to (x, y); returns the field of its "("
  for (f = 1; f <= NF; f++) if ($f == "(") break
  $(f + 1) = x; $(f + 2) = y
  return f
}
function endvia(    t) { t = $NF; if (t == ";") t = $(NF - 1); return (t ~ /^M[0-9]_M[0-9]$/) ? t : "" }
BEGIN {
  nb = split(boxes, B, ";")
  for (i = 1; i <= nb; i++) { split(B[i], t, " "); BX1[i] = t[1]; BY1[i] = t[2]; BX2[i] = t[3]; BY2[i] = t[4] }
}
# ---- pass 1: what the DEF holds
FNR == NR {
  if ($1 == "TRACKS" && $(NF - 1) == "metal1") pitch1 = $(NF - 3)
  if ($1 == "TRACKS" && $(NF - 1) == "metal2" && $2 == "X") pitch2 = $(NF - 3)
  if ($1 == "PINS") sect = "p"; else if ($1 == "NETS") sect = "n"; else if ($1 == "SPECIALNETS") sect = "s"
  if ($1 == "END") sect = ""
  if (sect == "p" && $1 == "-") pinname = $2
  if (sect == "p" && $2 == "LAYER") { pinlay[pinname] = $3; prx1[pinname] = $5; pry1[pinname] = $6; prx2[pinname] = $9; pry2[pinname] = $10 }
  if (sect == "p" && $2 == "PLACED") { pinx[pinname] = $4; piny[pinname] = $5 }
  if (sect != "" && sect != "p" && $1 == "-") { net = $2; first = 1 }
  if (sect == "n" && ($1 == "+" || $1 == "NEW")) {
    lay = ($1 == "+") ? $3 : $2; k = pts(); v = endvia()
    # metal1 stubs ending in a metal1-metal2 via; metal2 wire starts; first wires
    if (lay == "metal1" && v == "M2_M1" && k == 2 && PY[1] == PY[2]) {
      ns = ++nstub[net]; SL[net, ns] = FNR; SXP[net, ns] = PX[1]; SXV[net, ns] = PX[2]; SYO[net, ns] = PY[1]
    }
    if (lay == "metal1" && v == "M2_M1" && k == 2 && PX[1] == PX[2]) {
      nv = ++nvert[net]; VX[net, nv] = PX[1]; VY1[net, nv] = PY[1]; VYV[net, nv] = PY[2]
    }
    if (lay == "metal2") { nm = ++nm2[net]; ML[net, nm] = FNR; MX[net, nm] = PX[1]; MY[net, nm] = PY[1] }
    if (first && (net in pinlay) && lay == pinlay[net]) { firstline[net] = FNR; fx[net] = PX[1]; fy[net] = PY[1] }
    # a wire ending in a via, then one straight wire from that via on its upper layer to a via
    if (!first && prevnet == net && prevvia != "" && k == 2 && v != "" && PX[1] == prevx && PY[1] == prevy &&
        lay == "metal" substr(prevvia, 2, 1)) {
      nslide++; SLA[nslide] = prevline; SLB[nslide] = FNR; SLN[nslide] = net
      SLX[nslide] = prevx; SLY[nslide] = prevy; SLX2[nslide] = PX[2]; SLY2[nslide] = PY[2]
    }
    first = 0
    prevnet = net; prevline = FNR; prevvia = ($NF == ";") ? "" : v; prevx = PX[k]; prevy = PY[k]
  }
  if (sect == "s" && $1 == "+" && $2 == "ROUTED" && $3 == "metal1" && pts() == 1 && $NF == ";") {
    np = ++npt[net]; PL[net, np] = FNR; PTX[net, np] = PX[1]; PTY[net, np] = PY[1]; PW[net, np] = $4
  }
  next
}
FNR == 1 {
  if (pitch1 == "" || pitch2 == "") { print FILENAME ": no TRACKS for metal1 and metal2" > "/dev/stderr"; exit 1 }
  # decide the repairs: line -> its new text
  for (ks in SL) {
    split(ks, q, SUBSEP); net = q[1]; s = q[2]
    xv = SXV[net, s]; yo = SYO[net, s]; xp = SXP[net, s]
    for (m = 1; m <= nm2[net]; m++) {
      d = MY[net, m] - yo; if (d < 0) d = -d
      if (MX[net, m] != xv || d == 0 || d >= pitch1 || !near(xv, yo)) continue
      xn = xv
      if ((xp - xv) > pitch2) xn = xv + pitch2; else if ((xv - xp) > pitch2) xn = xv - pitch2
      newxv[SL[net, s]] = xn
      m2fix[ML[net, m]] = xn " " yo " " xv
      print "repaired: offset tap net " net " at " xv " " yo > "/dev/stderr"
    }
  }
  for (kp in PL) {
    split(kp, q, SUBSEP); net = q[1]; p = q[2]
    x = PTX[net, p]; y = PTY[net, p]
    if (!near(x, y)) continue
    for (v = 1; v <= nvert[net]; v++) if (VX[net, v] == x && (VY1[net, v] - y) ^ 2 < pitch1 ^ 2) {
      ptfix[PL[net, p]] = "+ ROUTED metal1 " PW[net, p] " ( " x " " VYV[net, v] " ) ( * " y " ) ;"
      print "repaired: narrow neck net " net " at " x " " y > "/dev/stderr"; break
    }
  }
  for (net in firstline) {
    x = fx[net]; y = fy[net]; px = pinx[net]; py = piny[net]
    d = (x - px) ^ 2 + (y - py) ^ 2
    inside = (x >= px + prx1[net] && x <= px + prx2[net] && y >= py + pry1[net] && y <= py + pry2[net])
    if ((x == px || y == py) && !inside && d < (2 * pitch1) ^ 2 && near(x, y)) {
      startfix[firstline[net]] = px " " py
      print "repaired: pin gap net " net " at " x " " y > "/dev/stderr"
    }
  }
  for (i = 1; i <= nslide; i++) {
    x = SLX[i]; y = SLY[i]; hit = 0
    for (pn in pinx) if (pn != SLN[i] && (pinx[pn] - x) ^ 2 + (piny[pn] - y) ^ 2 < (2 * pitch2) ^ 2) hit = 1
    if (!hit || !near(x, y)) continue
    slideto[SLA[i]] = SLX2[i] " " SLY2[i]; slidefrom[SLB[i]] = SLX2[i] " " SLY2[i]
    print "repaired: via by a pin net " SLN[i] " at " x " " y > "/dev/stderr"
  }
  for (i = 1; i <= nb; i++) if (!used[i]) print "not repaired: box " B[i] > "/dev/stderr"
}
# ---- pass 2: the DEF with the repairs
(FNR in newxv) {  # "( XP YO ) ( XV * ) M2_M1" -> "( XP YO ) ( XN * ) M2_M1"
  n = 0; for (f = 1; f <= NF; f++) if ($f == "(" && ++n == 2) $(f + 1) = newxv[FNR]
  out(); next
}
(FNR in m2fix) {  # "NEW metal2 ( XV YG ) REST" -> "NEW metal2 ( XN YO ) ( XV * ) REST"
  split(m2fix[FNR], r, " ")
  f = set_first(r[1], r[2]); $(f + 3) = ") ( " r[3] " * )"
  out(); next
}
(FNR in ptfix) { print ptfix[FNR]; next }
(FNR in slideto) {  # "... VIA" -> "... ( X2 Y2 ) VIA"
  split(slideto[FNR], r, " "); $NF = "( " r[1] " " r[2] " ) " $NF
  out(); next
}
(FNR in slidefrom) {  # "NEW metalN ( X Y ) ( X2 Y2 ) VIA" -> "NEW metalN ( X2 Y2 ) VIA"
  split(slidefrom[FNR], r, " "); v = endvia(); semi = ($NF == ";") ? " ;" : ""
  print ($1 == "NEW" ? "  NEW " $2 : "+ ROUTED " $3) " ( " r[1] " " r[2] " ) " v semi; next
}
(FNR in startfix) {
  split(startfix[FNR], r, " ")
  set_first(r[1], r[2])
  out(); next
}
{ print }
