#!/usr/bin/env bash
# test_asic_smoke.sh — the fast standard-cell check of `make test` (seconds, not the
# flow's hour): qflow's synthesis of the chip on OSU 0.35 um (syn/asic/sf_asic_flow.sh,
# stage synth) gives a netlist of library cells with the RTL's ports, flip-flops, no latch
# and no undriven net (syn/asic/check_netlist.sh). Two negative controls show the checks
# can fail: the netlist with one port deleted, and a chip stand-in that infers a latch
# (which qflow would drop silently, leaving its output undriven).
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
