#!/usr/bin/env bash
# test_asic_smoke.sh — the fast standard-cell check of `make test` (seconds, not the
# flow's hour): qflow's synthesis of the chip on OSU 0.35 um (syn/asic/sf_asic_flow.sh,
# stage synth) gives a netlist of library cells with the RTL's ports, flip-flops, no latch
# and no undriven net (syn/asic/check_netlist.sh). Two negative controls show the checks
# can fail: the netlist with one port deleted, and a chip stand-in that infers a latch
# (which qflow would drop silently, leaving its output undriven). Last, the flow's DRC
# repair (syn/asic/drop_dangling_vias.awk) on a small routed DEF, and its refusal, the
# placement's row-grid guard (syn/asic/rows_on_grid.awk) on rows on and off the grid, and
# the RC-to-SPEF converter (syn/asic/rc2spef.c, built with ASan and UBSan) on a small .rc,
# and its refusals, the I/O pins grown to the minimum area (syn/asic/grow_pads.awk), and
# the drc stage's route repairs (syn/asic/repair_routes.awk) and their refusal.
set -uo pipefail
cd "$(dirname "$0")/../.."
out=build/asic-smoke
lib=/usr/share/qflow/tech/osu035/osu035_stdcells.lib
rm -rf "$out"; mkdir -p "$out"
ok() { echo "PASS $1"; }
ko() { echo "FAIL $1: $2"; }

net=$out/osu035/synthesis/sf_comp.rtlnopwr.v
t0=$SECONDS
if syn/asic/sf_asic_flow.sh osu035 "$out/osu035" synth >"$out/synth.log" 2>&1; then
  if msg=$(syn/asic/check_netlist.sh "$net" "$lib" rtl sf_comp 2>&1); then
    ok "asic-smoke-synth: osu035 netlist in $((SECONDS - t0)) s, ${msg#ok: }"
  else
    ko "asic-smoke-synth" "$msg"
  fi
else
  ko "asic-smoke-synth" "$(tail -n 1 "$out/synth.log")"
fi

# Negative control 1: the same netlist without the port stat_drop (the last one of the
# module header; its driver then drives an implicit wire).
if [[ -s $net ]]; then
  sed -e '1s/, stat_drop)/)/' -e '/^output stat_drop;/d' "$net" >"$out/noport.v"
  if cmp -s "$net" "$out/noport.v"; then
    ko "asic-smoke-port-check-fires" "the mutation did not change the netlist (no port stat_drop in its header?)"
  elif msg=$(syn/asic/check_netlist.sh "$out/noport.v" "$lib" rtl sf_comp 2>&1); then
    ko "asic-smoke-port-check-fires" "a netlist without stat_drop passed: $msg"
  elif [[ $msg == *"ports differ"*stat_drop* ]]; then
    ok "asic-smoke-port-check-fires: a netlist without stat_drop is rejected"
  else
    ko "asic-smoke-port-check-fires" "rejected for another reason: $msg"
  fi
else
  ko "asic-smoke-port-check-fires" "no netlist to mutate"
fi

# Negative control 2: a stand-in chip with a latch, through the same flow stage.
mkdir -p "$out/latch-rtl"
cat >"$out/latch-rtl/sf_comp.v" <<'V'
module sf_comp (input wire clk, input wire en, input wire [3:0] d, output reg [3:0] q, output reg [3:0] r);
  always @* if (en) q = d;  // no else: a latch
  always @(posedge clk) r <= q;
endmodule
V
if SF_RTL=$PWD/$out/latch-rtl syn/asic/sf_asic_flow.sh osu035 "$out/latch" synth >"$out/latch.log" 2>&1; then
  ko "asic-smoke-latch-check-fires" "the flow accepted a latch"
elif grep -q "latch inferred" "$out/latch.log"; then
  lnet=$out/latch/synthesis/sf_comp.rtlnopwr.v
  if msg=$(syn/asic/check_netlist.sh "$lnet" "$lib" "$out/latch-rtl" sf_comp 2>&1); then
    ko "asic-smoke-latch-check-fires" "the flow stopped, but its netlist passed the check: $msg"
  else
    ok "asic-smoke-latch-check-fires: the flow stops on the latch and the netlist check rejects what qflow wrote (${msg##*: })"
  fi
else
  ko "asic-smoke-latch-check-fires" "failed, but not on the latch: $(tail -n 1 "$out/latch.log")"
fi

# The DRC repair of the flow (stage drc): the router's lone metal1-metal2 vias at the
# centres of magic's metal1 minimum-area errors are dropped from the routed DEF, a net's
# next statement taking the place of a first one dropped; everything else stays byte for
# byte; a point with no such via stops the repair.
cat >"$out/vias.def" <<'D'
UNITS DISTANCE MICRONS 100 ;
NETS 2 ;
- n1
  ( PIN a ) ( INVX1_1 A )
+ ROUTED metal1 ( 1000 2000 ) M2_M1
  NEW metal2 ( 1000 2000 ) ( * 4000 ) M3_M2
  NEW metal1 ( 1000 4000 ) ( 1200 * ) ;
- n2
  ( PIN b ) ( INVX1_2 A )
+ ROUTED metal3 ( 500 600 ) ( 900 * ) M3_M2
  NEW metal1 ( 900 600 ) M2_M1
  NEW metal2 ( 900 600 ) ( * 800 ) M2_M1 ;
END NETS
D
if awk -v at="1000 2000;900 600" -f syn/asic/drop_dangling_vias.awk "$out/vias.def" >"$out/vias_fixed.def" 2>"$out/vias.log"; then
  want=$(grep -v -e '^+ ROUTED metal1 ( 1000 2000 ) M2_M1$' -e '^  NEW metal1 ( 900 600 ) M2_M1$' "$out/vias.def" |
         sed 's/^  NEW metal2 ( 1000 2000 )/+ ROUTED metal2 ( 1000 2000 )/')
  if [[ $(cat "$out/vias_fixed.def") == "$want" ]] && grep -q "dropped 2 vias" "$out/vias.log"; then
    ok "asic-drc-repair: the 2 lone vias dropped, the net's next statement first, the rest unchanged"
  else
    ko "asic-drc-repair" "unexpected output: $(diff <(echo "$want") "$out/vias_fixed.def" | head -n 4 | tr '\n' ' ')"
  fi
else
  ko "asic-drc-repair" "refused: $(cat "$out/vias.log")"
fi
if awk -v at="1000 4000" -f syn/asic/drop_dangling_vias.awk "$out/vias.def" >/dev/null 2>"$out/vias_bad.log"; then
  ko "asic-drc-repair-refuses" "a point with a metal1 wire and no lone via was accepted"
elif grep -q "no M2_M1 via on metal1 at 1000 4000" "$out/vias_bad.log"; then
  ok "asic-drc-repair-refuses: a point without a lone via stops the repair, naming the point"
else
  ko "asic-drc-repair-refuses" "failed for another reason: $(cat "$out/vias_bad.log")"
fi

# The row-grid guard after placement: OSU 0.35 um metal1 has PITCH 2 and OFFSET 1 (um), so
# rows must start 1 um above a track; the placement of GrayWolf rowSep 1.5 put them on the
# tracks (rows at 4 + 50 k um, tracks at 2 k um).
lef035=/usr/share/qflow/tech/osu035/osu035_stdcells.lef
rows_def() { # TRACK_Y0 ROW_Y...
  echo "UNITS DISTANCE MICRONS 100 ;"; echo "TRACKS Y $1 DO 100 STEP 200 LAYER metal1 ;"; shift
  echo "COMPONENTS $# ;"; local i=0 y
  for y in "$@"; do i=$((i + 1)); echo "- INVX1_$i INVX1 + PLACED ( 1600 $y ) N ;"; done
  echo "END COMPONENTS"
}
rows_def -400 100 4100 8100 >"$out/rows_good.def"
rows_def 0 400 5400 10400 >"$out/rows_bad.def"
if ! msg=$(awk -f syn/asic/rows_on_grid.awk "$lef035" "$out/rows_good.def" 2>&1); then
  ko "asic-rows-on-grid" "rows 1 um above the tracks were refused: $msg"
elif msg=$(awk -f syn/asic/rows_on_grid.awk "$lef035" "$out/rows_bad.def" 2>&1); then
  ko "asic-rows-on-grid" "rows on the tracks were accepted: $msg"
elif [[ $msg == *"cells at y = "*" are 100 off the metal1 grid"* ]]; then
  ok "asic-rows-on-grid: rows 1 um above the tracks pass, rows on the tracks stop the flow (${msg##*: })"
else
  ko "asic-rows-on-grid" "refused for another reason: $msg"
fi

# rc2spef on qrouter's cases: a tree with a stub (ERROR) and a pin met twice, a chip output
# whose tree ends in ERROR (the port goes at the farther ERROR node), an output reached
# normally; then a net short of a receiver it is not an output's, and a line that ends early.
cc -std=c11 -Wall -Wextra -Werror -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all \
  -o "$out/rc2spef" syn/asic/rc2spef.c 2>"$out/rc2spef_cc.log" || ko "asic-rc2spef" "does not compile: $(head -n 1 "$out/rc2spef_cc.log")"
cat >"$out/rc.v" <<'V'
module sf_comp (a, y, z);
input a;
output y;
output [1:0] z;
INVX1 INVX1_1 ( .A(a), .Y(n_1_) );
INVX1 INVX1_2 ( .A(n_1_), .Y(z[0]) );
INVX1 INVX1_3 ( .A(n_1_), .Y(y_pre) );
BUFX2 BUFX2_1 ( .A(y_pre), .Y(y) );
BUFX2 BUFX2_2 ( .A(n_1_), .Y(z[1]) );
endmodule
V
cat >"$out/rc_good.rc" <<'R'
n[1] 1 INVX1_1/Y 3 ( 10 0.001 INVX1_2/A , ( 5 0.002 INVX1_3/A ) ( 1 0.0005 ERROR ) ( 2 0.0001 INVX1_2/A ) ( 3 0.0002 BUFX2_2/A ) )
y 1 BUFX2_1/Y 1 ( 2 0.001 , ( 1 0.0003 ERROR ) ( 40 0.005 ERROR ) )
z[1] 1 BUFX2_2/Y 1 ( 20 0.003 PIN/z[1] )
R
if [[ -x $out/rc2spef ]]; then
  if ! msg=$("$out/rc2spef" "$out/rc.v" "$out/rc_good.rc" "$out/rc.spef" 2>&1); then
    ko "asic-rc2spef" "refused good input: $msg"
  else
    y=$(awk '/^\*D_NET y /,/^\*END/' "$out/rc.spef" | tr '\n' '|')
    want='*D_NET y 0.0063|*CONN|*I BUFX2_1:Y O|*P y O|*CAP|1 y:1 0.001|2 y:2 0.0003|3 y 0.005|*RES|1 BUFX2_1:Y y:1 2|2 y:1 y:2 1|3 y:1 y 40|*END|'
    if [[ $y != "$want" ]]; then
      ko "asic-rc2spef" "net y as SPEF: $y"
    elif ! grep -q '^\*I INVX1_2:A I$' "$out/rc.spef" || [[ $(grep -c '^\*[IP] ' "$out/rc.spef") != 8 ]]; then
      ko "asic-rc2spef" "connections of n[1] or z[1] wrong: $(grep '^\*[IP] ' "$out/rc.spef" | tr '\n' ' ')"
    elif [[ $msg != *"3 nets, 3 stub nodes without a new pin kept as wire, 1 output ports placed at a stub" ]]; then
      ko "asic-rc2spef" "summary: $msg"
    else
      ok "asic-rc2spef: stubs and a pin met twice kept as wire, an output port at the farther of two ERROR ends"
    fi
  fi
  sed 's/^n\[1\] 1 INVX1_1\/Y 3/n[1] 1 INVX1_1\/Y 4/' "$out/rc_good.rc" >"$out/rc_short.rc"
  printf 'z[1] 1 BUFX2_2/Y 1 ( 20\n' >"$out/rc_trunc.rc"
  r1=$("$out/rc2spef" "$out/rc.v" "$out/rc_short.rc" "$out/rc_short.spef" 2>&1); s1=$?
  r2=$("$out/rc2spef" "$out/rc.v" "$out/rc_trunc.rc" "$out/rc_trunc.spef" 2>&1); s2=$?
  if [[ $s1 == 1 && $r1 == "rc2spef: $out/rc_short.rc:1: net n_1_: 3 receivers, the line says 4" &&
        $s2 == 1 && $r2 == "rc2spef: $out/rc_trunc.rc:1: line ends early" &&
        ! -e $out/rc_short.spef && ! -e $out/rc_trunc.spef ]]; then
    ok "asic-rc2spef-refuses: a receiver short of an inner net and a cut line stop it with file, line and problem, no SPEF left"
  else
    ko "asic-rc2spef-refuses" "status $s1 '$r1'; status $s2 '$r2'"
  fi
fi

# The I/O pins grown to the minimum area along their layer about their centre (OSU 0.18 um:
# 0.2 um^2, pins 0.3 x 0.3 um -> 0.68 um long): pins on metal3 (horizontal) in x, on metal2
# (vertical) in y; a second pass changes nothing.
lef018=/usr/share/qflow/tech/osu018/osu018_stdcells.lef
{ echo "UNITS DISTANCE MICRONS 100 ;"; echo "PINS 2 ;"
  echo "- l + NET l"; echo "  + LAYER metal3 ( -15 -15 ) ( 15 15 )"; echo "  + PLACED ( -240 4000 ) N ;"
  echo "- b + NET b"; echo "  + LAYER metal2 ( -15 -15 ) ( 15 15 )"; echo "  + PLACED ( 5000 -260 ) N ;"
  echo "END PINS"; } >"$out/pins.def"
if ! awk -v a=0.2 -f syn/asic/grow_pads.awk "$lef018" "$out/pins.def" >"$out/pins_grown.def" 2>"$out/pins.log"; then
  ko "asic-pins-grow" "refused: $(cat "$out/pins.log")"
else
  got=$(grep -- '+ LAYER' "$out/pins_grown.def" | tr -s ' ' | tr '\n' '|')
  want=' + LAYER metal3 ( -34 -15 ) ( 34 15 )| + LAYER metal2 ( -15 -34 ) ( 15 34 )|'
  if [[ $got != "$want" ]]; then
    ko "asic-pins-grow" "pins as grown: $got"
  elif ! awk -v a=0.2 -f syn/asic/grow_pads.awk "$lef018" "$out/pins_grown.def" | cmp -s - "$out/pins_grown.def"; then
    ko "asic-pins-grow" "growing the grown pins again changed them"
  else
    ok "asic-pins-grow: a metal3 pin grown in x and a metal2 pin in y to 0.68 um about their centre, a second pass changes nothing"
  fi
fi

# The route repairs of the drc stage (repair_routes.awk) on a small routed DEF: an offset tap
# (the via moves one metal2 track towards the pin, the metal2 wire starts at it), a narrow
# neck (the stub drawn from the via to the pin), a pin gap (the wire starts at the pin), a
# via beside another net's pin (carried on to the next via, stacked there); a defect with no
# error box near it stays; a box with no defect is listed; a DEF without tracks is refused.
cat >"$out/routes.def" <<'D'
UNITS DISTANCE MICRONS 100 ;
TRACKS Y 0 DO 100 STEP 200 LAYER metal1 ;
TRACKS X -480 DO 100 STEP 160 LAYER metal2 ;
PINS 2 ;
- p + NET p
  + LAYER metal3 ( -30 -30 ) ( 30 30 )
  + PLACED ( 9000 9000 ) N ;
- q + NET q
  + LAYER metal3 ( -30 -30 ) ( 30 30 )
  + PLACED ( 1000 5000 ) N ;
END PINS
NETS 5 ;
- t
  ( DFFPOSX1_1 Q ) ( INVX1_1 A )
+ ROUTED metal1 ( 5600 1490 ) ( 5280 * ) M2_M1 
  NEW metal2 ( 5280 1400 ) ( * 600 ) M3_M2 ;
- u
  ( DFFPOSX1_2 Q ) ( INVX1_2 A )
+ ROUTED metal1 ( 7600 3490 ) ( 7280 * ) M2_M1 
  NEW metal2 ( 7280 3400 ) ( * 2600 ) M3_M2 ;
- k
  ( NAND3X1_1 C ) ( INVX1_3 Y )
+ ROUTED metal3 ( 3000 3000 ) ( 4000 * ) M3_M2 
  NEW metal1 ( 7840 8050 ) ( * 8000 ) M2_M1 ;
- p
  ( PIN p ) ( BUFX2_1 Y )
+ ROUTED metal3 ( 9000 8910 ) ( * 8800 ) ( 8000 * ) M3_M2 ;
- v
  ( INVX1_4 A ) ( INVX1_5 Y )
+ ROUTED metal3 ( 700 4800 ) ( * 5000 ) M4_M3 
  NEW metal4 ( 700 5000 ) ( 860 * ) M5_M4 
  NEW metal5 ( 860 5000 ) ( * 6000 ) ;
END NETS
SPECIALNETS 1 ;
- k
+ ROUTED metal1 80 ( 7840 8080 ) ;
END SPECIALNETS
D
rb="5240 1450 5320 1530;7800 8080 7810 8100;8990 8940 9010 8960;720 4980 730 5020;100 100 120 120"
if awk -v boxes="$rb" -f syn/asic/repair_routes.awk "$out/routes.def" "$out/routes.def" >"$out/routes_fixed.def" 2>"$out/routes.log"; then
  want=$(sed -e 's/^+ ROUTED metal1 ( 5600 1490 ) ( 5280 \* ) M2_M1 $/+ ROUTED metal1 ( 5600 1490 ) ( 5440 * ) M2_M1/' \
             -e 's/^  NEW metal2 ( 5280 1400 ) ( \* 600 ) M3_M2 ;$/  NEW metal2 ( 5440 1490 ) ( 5280 * ) ( * 600 ) M3_M2 ;/' \
             -e 's/^+ ROUTED metal1 80 ( 7840 8080 ) ;$/+ ROUTED metal1 80 ( 7840 8000 ) ( * 8080 ) ;/' \
             -e 's/^+ ROUTED metal3 ( 9000 8910 ) ( \* 8800 ) ( 8000 \* ) M3_M2 ;$/+ ROUTED metal3 ( 9000 9000 ) ( * 8800 ) ( 8000 * ) M3_M2 ;/' \
             -e 's/^+ ROUTED metal3 ( 700 4800 ) ( \* 5000 ) M4_M3 $/+ ROUTED metal3 ( 700 4800 ) ( * 5000 ) ( 860 5000 ) M4_M3/' \
             -e 's/^  NEW metal4 ( 700 5000 ) ( 860 \* ) M5_M4 $/  NEW metal4 ( 860 5000 ) M5_M4/' \
             "$out/routes.def")
  if [[ $(cat "$out/routes_fixed.def") != "$want" ]]; then
    ko "asic-route-repair" "unexpected output: $(diff <(echo "$want") "$out/routes_fixed.def" | head -n 6 | tr '\n' ' ')"
  elif [[ $(grep -c '^repaired:' "$out/routes.log") != 4 ]] || ! grep -q '^not repaired: box 100 100 120 120$' "$out/routes.log"; then
    ko "asic-route-repair" "log: $(tr '\n' ' ' <"$out/routes.log")"
  else
    ok "asic-route-repair: offset tap, narrow neck, pin gap and via by a pin mended at their boxes, the same defect without a box left, a box without a defect listed"
  fi
else
  ko "asic-route-repair" "refused: $(cat "$out/routes.log")"
fi
if grep -v '^TRACKS' "$out/routes.def" >"$out/routes_notracks.def" &&
   ! awk -v boxes="$rb" -f syn/asic/repair_routes.awk "$out/routes_notracks.def" "$out/routes_notracks.def" >/dev/null 2>"$out/routes_bad.log" &&
   grep -q "routes_notracks.def: no TRACKS for metal1 and metal2" "$out/routes_bad.log"; then
  ok "asic-route-repair-refuses: a DEF without routing tracks stops it, naming the file"
else
  ko "asic-route-repair-refuses" "$(cat "$out/routes_bad.log")"
fi
