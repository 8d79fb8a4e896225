#!/usr/bin/env bash
# pinout.sh DEF NETLIST [PACKAGE_PINS] — the chip's pin list and a suggested package
# pin-out, as markdown, from one source: the routed layout (DEF: each I/O pin's position
# on the die edge, as the placer put it) and its netlist (each port's direction and width).
# docs/asic.md carries its output (syn/asic/asic_report.sh, each technology's "Pins and package").
#
# Package: PACKAGE_PINS leads (default 256: four sides of 64), numbered counterclockwise
# from the top of the left side (pin 1) as in a quad flat package seen from above. The
# signals take the order of their pins around the die edge, starting at the die's
# top-left corner going down the left edge (so bond wires do not cross), and the leads
# left over are power: VDD and GND by turns, spread evenly among the signals (one pair
# about every 16 signal leads, about one per 8 outputs).
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: pinout.sh DEF NETLIST [PACKAGE_PINS]" >&2; exit 2; }
def=$1 net=$2 npkg=${3:-256}
[[ -s $def && -s $net ]] || { echo "pinout.sh: $def or $net missing" >&2; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT

# ports: name dir width (from the netlist's declarations)
awk '/^(input|output|inout) / { sub(/;.*/, ""); if ($2 ~ /^\[/) { split(substr($2, 2), r, ":"); w = r[1] + 1; n = $3 } else { w = 1; n = $2 }
       print n, $1, w }' "$net" >"$tmp/ports"
[[ -s $tmp/ports ]] || { echo "pinout.sh: no ports in $net" >&2; exit 1; }
# die pins: name x y (DEF units), the die area, the units
awk '$1 == "UNITS" && $2 == "DISTANCE" { print "units", $4 }
     $1 == "DIEAREA" { print "die", $3, $4, $7, $8 }
     $1 == "PINS" { on = 1; next } $1 == "END" && $2 == "PINS" { on = 0 }
     on && $1 == "-" { name = $2 }
     on && /PLACED|FIXED/ { for (i = 1; i <= NF; i++) if ($i == "(") { print "pin", name, $(i + 1), $(i + 2); break } }' \
  "$def" >"$tmp/def"
grep -q '^die ' "$tmp/def" || { echo "pinout.sh: no DIEAREA in $def" >&2; exit 1; }

# one line a signal pin: perimeter position (counterclockwise from the top-left corner
# down the left edge), side, name, dir, group
awk -v npkg="$npkg" '
  FNR == NR { dir[$1] = $2; width[$1] = $3; next }
  $1 == "units" { u = $2; next }
  $1 == "die" { x0 = $2; y0 = $3; x1 = $4; y1 = $5; next }
  $1 == "pin" {
    n = $2; x = $3; y = $4
    base = n; sub(/\[.*/, "", base)
    if (base == "vdd" || base == "gnd") next
    if (!(base in dir)) { print "pinout.sh: die pin " n " is no port of the netlist" > "/dev/stderr"; bad = 1; next }
    # the nearest edge
    dl = x - x0; dr = x1 - x; db = y - y0; dt = y1 - y
    m = dl; s = "left"; if (db < m) { m = db; s = "bottom" } if (dr < m) { m = dr; s = "right" } if (dt < m) { m = dt; s = "top" }
    W = x1 - x0; H = y1 - y0
    if (s == "left") p = (y1 - y); else if (s == "bottom") p = H + (x - x0); else if (s == "right") p = H + W + (y - y0); else p = 2 * H + W + (x1 - x)
    g = "clock_and_reset"
    if (base ~ /^s_axis_a_/) g = "input_a"; else if (base ~ /^s_axis_b_/) g = "input_b"
    else if (base ~ /^m_axis_/) g = "output"; else if (base ~ /^stat_/) g = "status"
    printf "%.0f %s %s %s %s %.1f %.1f\n", p, s, n, dir[base], g, (x - x0) / u, (y - y0) / u
    seen[base]++
  }
  END { for (b in width) if (seen[b] != width[b]) { print "pinout.sh: port " b " has " width[b] " bits, the die " seen[b] + 0 " pins" > "/dev/stderr"; bad = 1 }
        exit bad }' "$tmp/ports" "$tmp/def" | sort -n -k1,1 >"$tmp/sig"
nsig=$(wc -l <"$tmp/sig")
((npkg % 4 == 0 && npkg >= nsig + 2)) || { echo "pinout.sh: $nsig signals do not fit $npkg leads" >&2; exit 1; }
npow=$((npkg - nsig))
read -r _ u < <(grep '^units ' "$tmp/def")
read -r _ dx0 dy0 dx1 dy1 < <(grep '^die ' "$tmp/def")
die_w=$(awk -v a="$dx0" -v b="$dx1" -v u="$u" 'BEGIN { printf "%.0f", (b - a) / u }')
die_h=$(awk -v a="$dy0" -v b="$dy1" -v u="$u" 'BEGIN { printf "%.0f", (b - a) / u }')

echo "#### Pin list"
echo
echo "$nsig signal pins (W = 16, TAG_W = 4, PASS_W = 0: tuser 7 bits), plus power. Die $die_w x $die_h um"
echo "(the core; a pad ring around it is the package's). Sides: where the placer put each pin on"
echo "the die edge."
echo
echo "| group | port | dir | bits | die sides (pins) |"
echo "|---|---|---|---:|---|"
awk 'FNR == NR { w[$1] = $3; d[$1] = $2; ord[++k] = $1; next }
     { b = $3; sub(/\[.*/, "", b); key = b SUBSEP $2; if (!(key in c)) sides[b] = sides[b] " " $2; c[key]++; grp[b] = $5 }
     END { for (i = 1; i <= k; i++) { b = ord[i]; n = split(substr(sides[b], 2), s, " "); t = ""
             for (j = 1; j <= n; j++) t = t (j > 1 ? ", " : "") s[j] " " c[b SUBSEP s[j]]
             g = grp[b]; gsub(/_/, " ", g)
             printf "| %s | `%s` | %s | %d | %s |\n", g, b, (d[b] == "input" ? "in" : "out"), w[b], t } }' \
  "$tmp/ports" "$tmp/sig"
echo "| power | \`vdd\`, \`gnd\` | - | - | die: one pin each (the rows' rails); package: $npow leads |"
echo
echo "#### Suggested package pin-out"
echo
echo "A $npkg-lead quad package ($((npkg / 4)) a side), pin 1 at the top of the left side, numbered"
echo "counterclockwise seen from above. Signals in their order around the die edge (counterclockwise"
echo "from the die's top-left corner), so that no bond wires cross; $npow power leads, VDD and GND by"
echo "turns, spread evenly. x, y: the pin on the die (um from its lower-left corner)."
echo
# lead k (1..npkg) is power when floor(k * npow / npkg) steps
awk -v npkg="$npkg" -v npow="$npow" '
  { sig[++n] = $0 }
  END {
    side[0] = "left"; side[1] = "bottom"; side[2] = "right"; side[3] = "top"
    print "| lead | package side | signal | dir | die side | x | y |"
    print "|---:|---|---|---|---|---:|---:|"
    s = 0; pw = 0
    for (k = 1; k <= npkg; k++) {
      ps = side[int((k - 1) / (npkg / 4))]
      power = (int((k - 0.5) * npow / npkg) != int((k - 1.5) * npow / npkg))
      if (power && pw < npow) { pw++; printf "| %d | %s | %s | - | - | - | - |\n", k, ps, (pw % 2 ? "VDD" : "GND"); continue }
      if (s >= n) { pw++; printf "| %d | %s | %s | - | - | - | - |\n", k, ps, (pw % 2 ? "VDD" : "GND"); continue }
      split(sig[++s], f, " ")
      printf "| %d | %s | `%s` | %s | %s | %s | %s |\n", k, ps, f[3], (f[4] == "input" ? "in" : "out"), f[2], f[NF - 1], f[NF]
    }
  }' "$tmp/sig"
