/*
 * chip_replay_tb.v — four-state self-checking replay of a chip vector set (docs/vectors.md).
 *
 * Language: Verilog-2005 (Icarus Verilog, iverilog -g2005).
 *
 * Reads +vec=DIR: meta.txt (which must list this bench's fields, in its order, and its
 * parameters), in.hex and exp.hex ($readmemh: one cycle a line, one hex digit per
 * 1-bit port, x = don't care in exp.hex), applies each cycle's inputs while clk is
 * low, compares every output half a period later, then raises clk. A compared output
 * must equal the expected 0/1 exactly (!==), so X or Z on a checked output is a
 * failure. Prints one line "PASS chip-icarus ..." or "FAIL chip-icarus ..."
 * (tests/run_all.sh format), the first mismatches above it.
 *
 * Plusargs: +vec=DIR, +name=TEXT (label of the line); +cycles=N, +beats=N to override
 * meta.txt's CYCLES and BEATS_OUT. Parameters W, ROUND, MUL_LEVELS, OUT_DEPTH, TAG_W,
 * PASS_W must be those in meta.txt (-P...; the bench checks). With -DSF_CHECKED the
 * chip is sf_comp_checked (protocol monitors on every port, framing checks off: the
 * vectors break framing on purpose to test stat_sync_err and stat_drop); with
 * -DSF_GATE_LEVEL it is a gate-level netlist of sf_comp (no parameters: the netlist's
 * are the defaults, and the bench's must equal them); with -DSF_LOCKSTEP the RTL runs
 * with a gate-level netlist renamed sf_comp_gate beside it, and every output of every
 * cycle must agree between the two, X included. +xcheck adds the reset rule (no output
 * X after reset; see check_x) as one more PASS/FAIL line "NAME xcheck". -DSF_FAULT_SEL=N
 * (with -DSF_GATE_LEVEL) adds the fault cross-check's selector (docs/fault.md): the
 * netlist's N-bit wire fault_sel is forced to the one-hot +fault=K (none without it).
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module chip_replay_tb;

// The chip's parameters (meta.txt)
parameter W = 16;
parameter ROUND = 1;
parameter MUL_LEVELS = 1;
parameter OUT_DEPTH = 0;
parameter TAG_W = 4;
parameter PASS_W = 0;
// Largest vector set the bench holds, in cycles
parameter MAXCYC = 262144;

// tuser bits and hex digits
localparam TU = 3 + TAG_W + PASS_W;
localparam TUD = (TU + 3) / 4;
// in.hex: rst a_tvalid a_tlast b_tvalid b_tlast m_tready _ a_tuser _ b_tuser _ a_tdata _ b_tdata
// exp.hex: a_tready b_tready m_tvalid m_tlast stat_sat stat_sync_err stat_drop _ m_tuser _ m_tdata
// (sf_vec_chip_ports in vectors/sf_vec.c); bit offsets of the fields in a line word:
localparam IN_W = 4 * (6 + 2 * TUD + 2 * W);
localparam EXP_W = 4 * (7 + TUD + W);
localparam I_BDATA = 0, I_ADATA = 4 * W, I_BUSER = 8 * W, I_AUSER = 8 * W + 4 * TUD, I_CTL = 8 * W + 8 * TUD;
localparam E_DATA = 0, E_USER = 4 * W, E_CTL = 4 * W + 4 * TUD;
localparam NF_IN = 10, NF_OUT = 9;
localparam [8*8-1:0] BENCH_KIND = "chip";

reg [IN_W-1:0]  in_mem  [0:MAXCYC-1];
reg [EXP_W-1:0] exp_mem [0:MAXCYC-1];

reg           clk = 1'b0;
reg           rst = 1'b1;
reg [4*W-1:0] a_tdata = {4*W{1'b0}}, b_tdata = {4*W{1'b0}};
reg [TU-1:0]  a_tuser = {TU{1'b0}}, b_tuser = {TU{1'b0}};
reg           a_tvalid = 1'b0, a_tlast = 1'b0;
reg           b_tvalid = 1'b0, b_tlast = 1'b0;
reg           m_tready = 1'b0;
wire          a_tready, b_tready;
wire [4*W-1:0] m_tdata;
wire [TU-1:0] m_tuser;
wire          m_tvalid, m_tlast;
wire          stat_sat, stat_sync_err, stat_drop;

`ifdef SF_CHECKED
sf_comp_checked #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS), .OUT_DEPTH(OUT_DEPTH), .TAG_W(TAG_W),
                  .PASS_W(PASS_W), .CHECK_FATAL(0), .CHECK_FRAME(0)) dut (
`elsif SF_GATE_LEVEL
// a gate-level netlist of the chip: built for its default parameters, which the bench's
// must then be (meta.txt is checked against them)
sf_comp dut (
`else
sf_comp #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS), .OUT_DEPTH(OUT_DEPTH), .TAG_W(TAG_W),
          .PASS_W(PASS_W)) dut (
`endif
    .clk(clk), .rst(rst),
    .s_axis_a_tdata(a_tdata), .s_axis_a_tvalid(a_tvalid), .s_axis_a_tready(a_tready),
    .s_axis_a_tuser(a_tuser), .s_axis_a_tlast(a_tlast),
    .s_axis_b_tdata(b_tdata), .s_axis_b_tvalid(b_tvalid), .s_axis_b_tready(b_tready),
    .s_axis_b_tuser(b_tuser), .s_axis_b_tlast(b_tlast),
    .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(m_tready),
    .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop)
);

`ifdef SF_LOCKSTEP
// The gate-level netlist (its module renamed sf_comp_gate) beside the RTL, on the same
// inputs: every output must agree with the RTL's bit for bit, X and Z included (===).
wire [4*W-1:0] g_tdata;
wire [TU-1:0]  g_tuser;
wire           g_a_tready, g_b_tready, g_tvalid, g_tlast, g_sat, g_sync, g_drop;
sf_comp_gate twin (
    .clk(clk), .rst(rst),
    .s_axis_a_tdata(a_tdata), .s_axis_a_tvalid(a_tvalid), .s_axis_a_tready(g_a_tready),
    .s_axis_a_tuser(a_tuser), .s_axis_a_tlast(a_tlast),
    .s_axis_b_tdata(b_tdata), .s_axis_b_tvalid(b_tvalid), .s_axis_b_tready(g_b_tready),
    .s_axis_b_tuser(b_tuser), .s_axis_b_tlast(b_tlast),
    .m_axis_tdata(g_tdata), .m_axis_tvalid(g_tvalid), .m_axis_tready(m_tready),
    .m_axis_tuser(g_tuser), .m_axis_tlast(g_tlast),
    .stat_sat(g_sat), .stat_sync_err(g_sync), .stat_drop(g_drop)
);
integer lockstep_bad = 0, lockstep_x = 0;
task lockstep;
    input integer cyc;
    begin
        if ({a_tready, b_tready, m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop, m_tuser, m_tdata} !==
            {g_a_tready, g_b_tready, g_tvalid, g_tlast, g_sat, g_sync, g_drop, g_tuser, g_tdata}) begin
            if (lockstep_bad < 5)
                $display("    cycle %0d: RTL %b %b %b %b %b %b %b %h %h, gates %b %b %b %b %b %b %b %h %h", cyc,
                         a_tready, b_tready, m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop, m_tuser, m_tdata,
                         g_a_tready, g_b_tready, g_tvalid, g_tlast, g_sat, g_sync, g_drop, g_tuser, g_tdata);
            lockstep_bad = lockstep_bad + 1;
        end
        if (^{m_tuser, m_tdata} === 1'bx) lockstep_x = lockstep_x + 1;
    end
endtask
`endif

// +xcheck: the reset rule of docs/chip.md ("Reset"), checked on the outputs themselves,
// independent of the expected values (a set's don't-care rules tightened): from the
// first cycle after a reset edge (a rising clk with rst high) on, s_axis_*_tready,
// m_axis_tvalid and the three flags are 0 or 1 in every cycle, and m_axis_tlast,
// m_axis_tuser and m_axis_tdata are 0 or 1 in every cycle from the first output beat
// (m_axis_tvalid high) after that edge, whether valid or not. X or Z fails.
reg     xcheck = 1'b0, reset_edge = 1'b0, beat_seen = 1'b0;
integer xbad = 0, xcycles = 0;
task check_x;
    input integer cyc;
    begin
        if (reset_edge) begin
            xcycles = xcycles + 1;
            if (^{a_tready, b_tready, m_tvalid, stat_sat, stat_sync_err, stat_drop} === 1'bx ||
                (beat_seen && ^{m_tlast, m_tuser, m_tdata} === 1'bx)) begin
                if (xbad < 5)
                    $display("    cycle %0d: X after reset: a_tready %b b_tready %b m_tvalid %b m_tlast %b stat_sat %b stat_sync_err %b stat_drop %b m_tuser %h m_tdata %h%0s",
                             cyc, a_tready, b_tready, m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop,
                             m_tuser, m_tdata, beat_seen ? "" : " (payload not checked before the first beat)");
                xbad = xbad + 1;
            end
            if (m_tvalid === 1'b1)
                beat_seen = 1'b1;
        end
    end
endtask

// Field k of a line as meta.txt lists it (the order above).
task bench_field;
    input              out;
    input integer      k;
    output [8*48-1:0]  tok;
    begin
        tok = "?";
        if (!out)
            case (k)
                0: tok = "rst:1";
                1: tok = "s_axis_a_tvalid:1";
                2: tok = "s_axis_a_tlast:1";
                3: tok = "s_axis_b_tvalid:1";
                4: tok = "s_axis_b_tlast:1";
                5: tok = "m_axis_tready:1";
                6: $sformat(tok, "s_axis_a_tuser:%0d", TU);
                7: $sformat(tok, "s_axis_b_tuser:%0d", TU);
                8: $sformat(tok, "s_axis_a_tdata:%0d", 4 * W);
                9: $sformat(tok, "s_axis_b_tdata:%0d", 4 * W);
                default: tok = "?";
            endcase
        else
            case (k)
                0: tok = "s_axis_a_tready:1";
                1: tok = "s_axis_b_tready:1";
                2: tok = "m_axis_tvalid:1";
                3: tok = "m_axis_tlast:1";
                4: tok = "stat_sat:1";
                5: tok = "stat_sync_err:1";
                6: tok = "stat_drop:1";
                7: $sformat(tok, "m_axis_tuser:%0d", TU);
                8: $sformat(tok, "m_axis_tdata:%0d", 4 * W);
                default: tok = "?";
            endcase
    end
endtask

function integer bench_param;
    input [8*48-1:0] key;
    begin
        if (key == "W") bench_param = W;
        else if (key == "ROUND") bench_param = ROUND;
        else if (key == "MUL_LEVELS") bench_param = MUL_LEVELS;
        else if (key == "OUT_DEPTH") bench_param = OUT_DEPTH;
        else if (key == "TAG_W") bench_param = TAG_W;
        else if (key == "PASS_W") bench_param = PASS_W;
        else bench_param = -1;
    end
endfunction

// Control digit i (0 = leftmost) of an input line, as the bit it drives (the digit's
// low bit: 0, 1, or x for an x digit), and of an expected line as its 4-bit nibble.
function in_bit;
    input [IN_W-1:0] v;
    input integer i;
    in_bit = v[I_CTL + 4*(5-i)];
endfunction

function [3:0] exp_digit;
    input [EXP_W-1:0] v;
    input integer i;
    exp_digit = v[E_CTL + 4*(6-i) +: 4];
endfunction

reg [IN_W-1:0]   iv;
reg [EXP_W-1:0]  ev;

`include "tb/icarus/vec_check.vh" // path from the repository root, where every build runs

`ifdef SF_FAULT_SEL
integer fault_k;
initial begin
    if (!$value$plusargs("fault=%d", fault_k))
        fault_k = -1;
    force dut.fault_sel = fault_k < 0 ? {`SF_FAULT_SEL{1'b0}} : {{(`SF_FAULT_SEL-1){1'b0}}, 1'b1} << fault_k;
end
`endif

initial begin
    load_vectors("chip-icarus");
    xcheck = $test$plusargs("xcheck");

    for (c = 0; c < ncyc; c = c + 1) begin
        // clk is low: apply this cycle's inputs.
        iv = in_mem[c];
        rst = in_bit(iv, 0);
        a_tvalid = in_bit(iv, 1);
        a_tlast = in_bit(iv, 2);
        b_tvalid = in_bit(iv, 3);
        b_tlast = in_bit(iv, 4);
        m_tready = in_bit(iv, 5);
        a_tuser = iv[I_AUSER +: TU];
        b_tuser = iv[I_BUSER +: TU];
        a_tdata = iv[I_ADATA +: 4*W];
        b_tdata = iv[I_BDATA +: 4*W];
        #5;
        // Outputs have settled: compare.
        ev = exp_mem[c];
        check_bit(exp_digit(ev, 0), a_tready, "s_axis_a_tready");
        check_bit(exp_digit(ev, 1), b_tready, "s_axis_b_tready");
        check_bit(exp_digit(ev, 2), m_tvalid, "m_axis_tvalid");
        check_bit(exp_digit(ev, 3), m_tlast, "m_axis_tlast");
        check_bit(exp_digit(ev, 4), stat_sat, "stat_sat");
        check_bit(exp_digit(ev, 5), stat_sync_err, "stat_sync_err");
        check_bit(exp_digit(ev, 6), stat_drop, "stat_drop");
        check_field({{(128-4*TUD){1'b0}}, ev[E_USER +: 4*TUD]}, {{(128-TU){1'b0}}, m_tuser}, TU, "m_axis_tuser");
        check_field({{(128-4*W){1'b0}}, ev[E_DATA +: 4*W]}, {{(128-4*W){1'b0}}, m_tdata}, 4 * W, "m_axis_tdata");
`ifdef SF_LOCKSTEP
        lockstep(c);
`endif
        if (xcheck)
            check_x(c);
        if (rst === 1'b1)
            reset_edge = 1'b1; // the edge at the end of this cycle resets the chip
        end_cycle(exp_digit(ev, 2));
    end

    if (xcheck) begin
        if (!reset_edge || xcycles == 0)
            $display("FAIL %0s xcheck: the set has no reset edge followed by a cycle", name);
        else if (xbad)
            $display("FAIL %0s xcheck: an output is X or Z after reset in %0d of %0d cycles", name, xbad, xcycles);
        else
            $display("PASS %0s xcheck: no output X or Z in the %0d cycles after the first reset edge (payload from the first beat on)",
                     name, xcycles);
    end

`ifdef SF_LOCKSTEP
    if (lockstep_bad)
        $display("FAIL %0s lockstep: RTL and gates differ (four-state) in %0d of %0d cycles", name, lockstep_bad, ncyc);
    else
        $display("PASS %0s lockstep: RTL and gates agree on every output in all %0d cycles, X included (%0d cycles with X on the payload while not valid)",
                 name, ncyc, lockstep_x);
`endif
    finish_run("output");
end

endmodule

`default_nettype wire
