/*
 * chip_replay_tb.v — four-state self-checking replay of a chip vector set (docs/vectors.md).
 *
 * Language: Verilog-2005 (Icarus Verilog, iverilog -g2005).
 *
 * Reads +vec=DIR/in.hex and DIR/exp.hex ($readmemh: one cycle a line, one hex digit
 * per 1-bit port, x = don't care in exp.hex), applies each cycle's inputs while clk is
 * low, compares every output half a period later, then raises clk. A compared output
 * must equal the expected 0/1 exactly (!==), so X or Z on a checked output is a
 * failure. Prints one line "PASS chip-icarus ..." or "FAIL chip-icarus ..."
 * (tests/run_all.sh format), the first mismatches above it.
 *
 * Plusargs: +vec=DIR, +cycles=N (meta.txt's CYCLES), +name=TEXT (label of the line).
 * Parameters W, ROUND, MUL_LEVELS, OUT_DEPTH must be those in meta.txt (-P...).
 * With -DSF_CHECKED the chip is sf_comp_checked (protocol monitors on every port,
 * framing checks off: the vectors break framing on purpose to test stat_sync_err).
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
// Largest vector set the bench holds, in cycles
parameter MAXCYC = 262144;

// Line widths: 10 control digits + two tdata of W digits; 7 control digits + W digits
localparam IN_W = 4 * (10 + 2 * W);
localparam EXP_W = 4 * (7 + W);

reg [IN_W-1:0]  in_mem  [0:MAXCYC-1];
reg [EXP_W-1:0] exp_mem [0:MAXCYC-1];

reg           clk = 1'b0;
reg           rst = 1'b1;
reg           cfg_zmode = 1'b0, cfg_b_front = 1'b0;
reg [4*W-1:0] a_tdata = {4*W{1'b0}}, b_tdata = {4*W{1'b0}};
reg           a_tvalid = 1'b0, a_tuser = 1'b0, a_tlast = 1'b0;
reg           b_tvalid = 1'b0, b_tuser = 1'b0, b_tlast = 1'b0;
reg           m_tready = 1'b0;
wire          a_tready, b_tready;
wire [4*W-1:0] m_tdata;
wire          m_tvalid, m_tuser, m_tlast;
wire          stat_sat, stat_sync_err;

`ifdef SF_CHECKED
sf_comp_checked #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS), .OUT_DEPTH(OUT_DEPTH),
                  .CHECK_FATAL(0), .CHECK_FRAME(0)) dut (
`else
sf_comp #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS), .OUT_DEPTH(OUT_DEPTH)) dut (
`endif
    .clk(clk), .rst(rst), .cfg_zmode(cfg_zmode), .cfg_b_front(cfg_b_front),
    .s_axis_a_tdata(a_tdata), .s_axis_a_tvalid(a_tvalid), .s_axis_a_tready(a_tready),
    .s_axis_a_tuser(a_tuser), .s_axis_a_tlast(a_tlast),
    .s_axis_b_tdata(b_tdata), .s_axis_b_tvalid(b_tvalid), .s_axis_b_tready(b_tready),
    .s_axis_b_tuser(b_tuser), .s_axis_b_tlast(b_tlast),
    .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(m_tready),
    .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err)
);

// Control digit i (0 = leftmost) of an input / expected line, as its 4-bit nibble.
function [3:0] in_digit;
    input [IN_W-1:0] v;
    input integer i;
    in_digit = v[8*W + 4*(9-i) +: 4];
endfunction

function [3:0] exp_digit;
    input [EXP_W-1:0] v;
    input integer i;
    exp_digit = v[4*W + 4*(6-i) +: 4];
endfunction

reg [IN_W-1:0]   iv;
reg [EXP_W-1:0]  ev;

`include "tb/icarus/vec_check.vh" // path from the repository root, where every build runs

initial begin
    load_vectors("chip-icarus");

    for (c = 0; c < ncyc; c = c + 1) begin
        // clk is low: apply this cycle's inputs.
        iv = in_mem[c];
        rst = in_digit(iv, 0);
        cfg_zmode = in_digit(iv, 1);
        cfg_b_front = in_digit(iv, 2);
        a_tvalid = in_digit(iv, 3);
        a_tuser = in_digit(iv, 4);
        a_tlast = in_digit(iv, 5);
        b_tvalid = in_digit(iv, 6);
        b_tuser = in_digit(iv, 7);
        b_tlast = in_digit(iv, 8);
        m_tready = in_digit(iv, 9);
        a_tdata = iv[8*W-1:4*W];
        b_tdata = iv[4*W-1:0];
        #5;
        // Outputs have settled: compare.
        ev = exp_mem[c];
        check_bit(exp_digit(ev, 0), a_tready, "s_axis_a_tready");
        check_bit(exp_digit(ev, 1), b_tready, "s_axis_b_tready");
        check_bit(exp_digit(ev, 2), m_tvalid, "m_axis_tvalid");
        check_bit(exp_digit(ev, 3), m_tuser, "m_axis_tuser");
        check_bit(exp_digit(ev, 4), m_tlast, "m_axis_tlast");
        check_bit(exp_digit(ev, 5), stat_sat, "stat_sat");
        check_bit(exp_digit(ev, 6), stat_sync_err, "stat_sync_err");
        end_cycle(exp_digit(ev, 2));
    end

    finish_run("output");
end

endmodule

`default_nettype wire
