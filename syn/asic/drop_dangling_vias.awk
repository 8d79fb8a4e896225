# drop_dangling_vias.awk -v at="X Y;X Y;..." ROUTED.def — the routed DEF without the
# metal1-metal2 vias (M2_M1) that stand alone on metal1 at the given points (DEF units).
# qrouter stacks such a via under a metal2-metal3 via where the route goes on in metal2:
# its metal1 pad touches nothing else of the net, so it connects nothing, and alone it is
# below metal1's minimum area (magic: "Metal1 area"). The points are those DRC errors'
# centres; a point without such a via stops the script (nothing is dropped silently).
BEGIN {
  n = split(at, p, ";")
  for (i = 1; i <= n; i++) if (p[i] != "") want[p[i]] = 1
  held = ""; has = 0; promote = 0
}
# the route statements "+ ROUTED metal1 ( X Y ) M2_M1" and "NEW metal1 ( X Y ) M2_M1",
# possibly ending the net with ";"
($1 == "NEW" || ($1 == "+" && $2 == "ROUTED")) {
  o = ($1 == "+") ? 1 : 0
  if ($(o + 2) == "metal1" && $(o + 3) == "(" && $(o + 6) == ")" && $(o + 7) == "M2_M1" &&
      (($(o + 4) " " $(o + 5)) in want)) {
    k = $(o + 4) " " $(o + 5)
    last = ($NF == ";")
    if (NF != o + 7 + last) { print "drop_dangling_vias.awk: " FILENAME ":" FNR ": unexpected route statement: " $0 > "/dev/stderr"; bad = 1 }
    found[k]++; dropped++
    if (o) promote = 1          # the net's next statement becomes its first
    if (last) { if (has) held = held " ;"; else { print "drop_dangling_vias.awk: " FILENAME ":" FNR ": a net with only this via" > "/dev/stderr"; bad = 1 } }
    next
  }
}
{
  line = $0
  if (promote && $1 == "NEW") { sub(/^ *NEW /, "+ ROUTED ", line); promote = 0 }
  if (has) print held
  held = line; has = 1
}
END {
  if (has) print held
  for (k in want) if (!(k in found)) { print "drop_dangling_vias.awk: no M2_M1 via on metal1 at " k > "/dev/stderr"; bad = 1 }
  printf "drop_dangling_vias.awk: dropped %d vias\n", dropped > "/dev/stderr"
  exit bad
}
