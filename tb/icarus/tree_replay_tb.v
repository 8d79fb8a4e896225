/*
 * tree_replay_tb.v — four-state self-checking replay of a tree vector set
 * (tb/icarus/treevec.c; docs/sim.md "Vectors").
 *
 * Language: Verilog-2005 (Icarus Verilog, iverilog -g2005).
 *
 * The tree of chips is the netlist `semiframe treegen` writes (module sf_tree),
 * compiled in beside this bench. Reads +vec=DIR/in.hex and DIR/exp.hex ($readmemh:
 * one cycle a line, one hex digit per 1-bit port, x = don't care in exp.hex),
 * applies each cycle's inputs while clk is low, compares every output half a period
 * later with !== (so X or Z on a checked output fails), then raises clk. Prints the
 * first mismatches and one line "PASS <name>: ..." or "FAIL <name>: ...".
 *
 * Plusargs: +vec=DIR, +cycles=N (meta.txt CYCLES), +name=TEXT.
 * Parameters: W, ROUND, N (leaves), NC (chips), as in meta.txt (-P...).
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module tree_replay_tb;

// lane width, rounding, leaves and chips of the tree (meta.txt)
parameter W = 16;
parameter ROUND = 1;
parameter N = 3;
parameter NC = 2;
// largest vector set the bench holds, in cycles
parameter MAXCYC = 262144;

// digits of an input / expected line (see tb/icarus/treevec.c)
localparam IN_D = 7 + NC + 3 * N + N * W;
localparam EXP_D = N + 5 + 2 * NC + W;

reg [4*IN_D-1:0]  in_mem  [0:MAXCYC-1];
reg [4*EXP_D-1:0] exp_mem [0:MAXCYC-1];

reg              clk = 1'b0;
reg              rst = 1'b1;
reg              cfg_zmode = 1'b0, persp_en = 1'b0;
reg  [2:0]       view_sign = 3'b000;
reg  [NC-1:0]    node_front = {NC{1'b0}};
reg  [N*4*W-1:0] s_tdata = {N*4*W{1'b0}};
reg  [N-1:0]     s_tvalid = {N{1'b0}}, s_tuser = {N{1'b0}}, s_tlast = {N{1'b0}};
reg              m_tready = 1'b0;
wire [N-1:0]     s_tready;
wire [4*W-1:0]   m_tdata;
wire             m_tvalid, m_tuser, m_tlast, stat_sat, stat_sync_err;
wire [NC-1:0]    node_stat_sat, node_stat_sync_err;

sf_tree #(.W(W), .ROUND(ROUND)) dut (
    .clk(clk), .rst(rst), .cfg_zmode(cfg_zmode), .view_sign(view_sign), .persp_en(persp_en),
    .node_front(node_front),
    .s_axis_tdata(s_tdata), .s_axis_tvalid(s_tvalid), .s_axis_tready(s_tready),
    .s_axis_tuser(s_tuser), .s_axis_tlast(s_tlast),
    .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(m_tready),
    .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err),
    .node_stat_sat(node_stat_sat), .node_stat_sync_err(node_stat_sync_err)
);

// digit k (0 = leftmost) of a line, as its nibble
function [3:0] in_digit;
    input [4*IN_D-1:0] v;
    input integer k;
    in_digit = v[4*(IN_D-1-k) +: 4];
endfunction

function [3:0] exp_digit;
    input [4*EXP_D-1:0] v;
    input integer k;
    exp_digit = v[4*(EXP_D-1-k) +: 4];
endfunction

integer i;
reg [4*IN_D-1:0]  iv;
reg [4*EXP_D-1:0] ev;

`include "tb/icarus/vec_check.vh" // path from the repository root, where every build runs

initial begin
    load_vectors("tree-replay");

    for (c = 0; c < ncyc; c = c + 1) begin
        // clk is low: this cycle's inputs
        iv = in_mem[c];
        rst = in_digit(iv, 0);
        cfg_zmode = in_digit(iv, 1);
        persp_en = in_digit(iv, 2);
        view_sign = {in_digit(iv, 3) == 4'd1, in_digit(iv, 4) == 4'd1, in_digit(iv, 5) == 4'd1};
        for (i = 0; i < NC; i = i + 1)
            node_front[NC-1-i] = in_digit(iv, 6 + i);
        for (i = 0; i < N; i = i + 1) begin
            s_tvalid[N-1-i] = in_digit(iv, 6 + NC + 3*i);
            s_tuser[N-1-i] = in_digit(iv, 6 + NC + 3*i + 1);
            s_tlast[N-1-i] = in_digit(iv, 6 + NC + 3*i + 2);
        end
        m_tready = in_digit(iv, 6 + NC + 3*N);
        s_tdata = iv[N*4*W-1:0];
        #5;
        // outputs have settled: compare
        ev = exp_mem[c];
        for (i = 0; i < N; i = i + 1)
            check_bit(exp_digit(ev, i), s_tready[N-1-i], "s_axis_tready");
        check_bit(exp_digit(ev, N), m_tvalid, "m_axis_tvalid");
        check_bit(exp_digit(ev, N + 1), m_tuser, "m_axis_tuser");
        check_bit(exp_digit(ev, N + 2), m_tlast, "m_axis_tlast");
        check_bit(exp_digit(ev, N + 3), stat_sat, "stat_sat");
        check_bit(exp_digit(ev, N + 4), stat_sync_err, "stat_sync_err");
        for (i = 0; i < NC; i = i + 1) begin
            check_bit(exp_digit(ev, N + 5 + i), node_stat_sat[NC-1-i], "node_stat_sat");
            check_bit(exp_digit(ev, N + 5 + NC + i), node_stat_sync_err[NC-1-i], "node_stat_sync_err");
        end
        end_cycle(exp_digit(ev, N));
    end

    finish_run("root");
end

endmodule

`default_nettype wire
