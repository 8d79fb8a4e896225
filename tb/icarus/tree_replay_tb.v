/*
 * tree_replay_tb.v — four-state self-checking replay of a tree vector set
 * (tb/icarus/treevec.c; docs/vectors.md "Tree sets").
 *
 * Language: Verilog-2005 (Icarus Verilog, iverilog -g2005).
 *
 * The tree of chips is the netlist `semiframe treegen` writes (module sf_tree),
 * compiled in beside this bench. Reads +vec=DIR: meta.txt (which must list this bench's
 * fields, in its order, and its parameters), in.hex and exp.hex ($readmemh: one cycle
 * a line, one hex digit per 1-bit port, x = don't care in exp.hex), applies each
 * cycle's inputs while clk is low, compares every output half a period later with !==
 * (so X or Z on a checked output fails), then raises clk. Prints the first mismatches
 * and one line "PASS <name>: ..." or "FAIL <name>: ...".
 *
 * Plusargs: +vec=DIR, +name=TEXT; +cycles=N, +beats=N to override meta.txt's.
 * Parameters: W, ROUND, N (leaves), NC (chips), TAG_W, LEAF_TU (tuser bits a leaf), as
 * in meta.txt (-P...; the bench checks).
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module tree_replay_tb;

// lane width, rounding, leaves and chips of the tree, tag bits, leaf tuser bits (meta.txt)
parameter W = 16;
parameter ROUND = 1;
parameter N = 3;
parameter NC = 2;
parameter TAG_W = 4;
parameter LEAF_TU = 3 + TAG_W + 2;
// largest vector set the bench holds, in cycles
parameter MAXCYC = 262144;

// in.hex: rst s_axis_tvalid[N-1..0] s_axis_tlast[N-1..0] m_axis_tready _ s_axis_tuser[N-1] _ ...
//         _ s_axis_tuser[0] _ s_axis_tdata[N-1] _ ... _ s_axis_tdata[0]
// exp.hex: s_axis_tready[N-1..0] m_axis_tvalid m_axis_tlast stat_sat stat_sync_err stat_drop
//          node_stat_sat[NC-1..0] node_stat_sync_err[NC-1..0] node_stat_drop[NC-1..0] _
//          m_axis_tuser _ m_axis_tdata
// (sf_vec_tree_ports in vectors/sf_vec.c). Digits a leaf tuser / the root tuser, line
// digits, bit offsets of the fields in a line word:
localparam RTU = 3 + TAG_W;
localparam TD = (LEAF_TU + 3) / 4;
localparam RTD = (RTU + 3) / 4;
localparam IN_NCTL = 2 * N + 2;
localparam EXP_NCTL = N + 5 + 3 * NC;
localparam IN_D = IN_NCTL + N * TD + N * W;
localparam EXP_D = EXP_NCTL + RTD + W;
localparam I_USER = N * 4 * W, I_CTL = N * 4 * W + N * 4 * TD;
localparam E_USER = 4 * W, E_CTL = 4 * W + 4 * RTD;
localparam NF_IN = 4 * N + 2, NF_OUT = N + 7 + 3 * NC;
localparam [8*8-1:0] BENCH_KIND = "tree";

reg [4*IN_D-1:0]  in_mem  [0:MAXCYC-1];
reg [4*EXP_D-1:0] exp_mem [0:MAXCYC-1];

reg                clk = 1'b0;
reg                rst = 1'b1;
reg  [N*4*W-1:0]   s_tdata = {N*4*W{1'b0}};
reg  [N*LEAF_TU-1:0] s_tuser = {N*LEAF_TU{1'b0}};
reg  [N-1:0]       s_tvalid = {N{1'b0}}, s_tlast = {N{1'b0}};
reg                m_tready = 1'b0;
wire [N-1:0]       s_tready;
wire [4*W-1:0]     m_tdata;
wire [RTU-1:0]     m_tuser;
wire               m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop;
wire [NC-1:0]      node_stat_sat, node_stat_sync_err, node_stat_drop;

sf_tree #(.W(W), .ROUND(ROUND), .TAG_W(TAG_W)) dut (
    .clk(clk), .rst(rst),
    .s_axis_tdata(s_tdata), .s_axis_tvalid(s_tvalid), .s_axis_tready(s_tready),
    .s_axis_tuser(s_tuser), .s_axis_tlast(s_tlast),
    .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(m_tready),
    .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop),
    .node_stat_sat(node_stat_sat), .node_stat_sync_err(node_stat_sync_err), .node_stat_drop(node_stat_drop)
);

// Field k of a line as meta.txt lists it (the order above).
task bench_field;
    input              out;
    input integer      k;
    output [8*48-1:0]  tok;
    integer            j;
    begin
        tok = "?";
        if (!out) begin
            if (k == 0) tok = "rst:1";
            else if (k <= N) $sformat(tok, "s_axis_tvalid[%0d]:1", N - k);
            else if (k <= 2 * N) $sformat(tok, "s_axis_tlast[%0d]:1", 2 * N - k);
            else if (k == 2 * N + 1) tok = "m_axis_tready:1";
            else if (k <= 3 * N + 1) $sformat(tok, "s_axis_tuser[%0d]:%0d", 3 * N + 1 - k, LEAF_TU);
            else if (k <= 4 * N + 1) $sformat(tok, "s_axis_tdata[%0d]:%0d", 4 * N + 1 - k, 4 * W);
        end else begin
            j = k - (N + 5);
            if (k < N) $sformat(tok, "s_axis_tready[%0d]:1", N - 1 - k);
            else if (k == N) tok = "m_axis_tvalid:1";
            else if (k == N + 1) tok = "m_axis_tlast:1";
            else if (k == N + 2) tok = "stat_sat:1";
            else if (k == N + 3) tok = "stat_sync_err:1";
            else if (k == N + 4) tok = "stat_drop:1";
            else if (j < NC) $sformat(tok, "node_stat_sat[%0d]:1", NC - 1 - j);
            else if (j < 2 * NC) $sformat(tok, "node_stat_sync_err[%0d]:1", 2 * NC - 1 - j);
            else if (j < 3 * NC) $sformat(tok, "node_stat_drop[%0d]:1", 3 * NC - 1 - j);
            else if (j == 3 * NC) $sformat(tok, "m_axis_tuser:%0d", RTU);
            else if (j == 3 * NC + 1) $sformat(tok, "m_axis_tdata:%0d", 4 * W);
        end
    end
endtask

function integer bench_param;
    input [8*48-1:0] key;
    begin
        if (key == "W") bench_param = W;
        else if (key == "ROUND") bench_param = ROUND;
        else if (key == "N") bench_param = N;
        else if (key == "NC") bench_param = NC;
        else if (key == "TAG_W") bench_param = TAG_W;
        else if (key == "LEAF_TU") bench_param = LEAF_TU;
        else bench_param = -1;
    end
endfunction

// control digit k (0 = leftmost) of an input line, as the bit it drives (the digit's
// low bit: 0, 1, or x for an x digit), and of an expected line as its nibble
function in_bit;
    input [4*IN_D-1:0] v;
    input integer k;
    in_bit = v[I_CTL + 4*(IN_NCTL-1-k)];
endfunction

function [3:0] exp_digit;
    input [4*EXP_D-1:0] v;
    input integer k;
    exp_digit = v[E_CTL + 4*(EXP_NCTL-1-k) +: 4];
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
        rst = in_bit(iv, 0);
        for (i = 0; i < N; i = i + 1) begin
            s_tvalid[N-1-i] = in_bit(iv, 1 + i);
            s_tlast[N-1-i] = in_bit(iv, 1 + N + i);
            s_tuser[i*LEAF_TU +: LEAF_TU] = iv[I_USER + 4*TD*i +: LEAF_TU];
        end
        m_tready = in_bit(iv, 2 * N + 1);
        s_tdata = iv[N*4*W-1:0];
        #5;
        // outputs have settled: compare
        ev = exp_mem[c];
        for (i = 0; i < N; i = i + 1)
            check_bit(exp_digit(ev, i), s_tready[N-1-i], "s_axis_tready");
        check_bit(exp_digit(ev, N), m_tvalid, "m_axis_tvalid");
        check_bit(exp_digit(ev, N + 1), m_tlast, "m_axis_tlast");
        check_bit(exp_digit(ev, N + 2), stat_sat, "stat_sat");
        check_bit(exp_digit(ev, N + 3), stat_sync_err, "stat_sync_err");
        check_bit(exp_digit(ev, N + 4), stat_drop, "stat_drop");
        for (i = 0; i < NC; i = i + 1) begin
            check_bit(exp_digit(ev, N + 5 + i), node_stat_sat[NC-1-i], "node_stat_sat");
            check_bit(exp_digit(ev, N + 5 + NC + i), node_stat_sync_err[NC-1-i], "node_stat_sync_err");
            check_bit(exp_digit(ev, N + 5 + 2*NC + i), node_stat_drop[NC-1-i], "node_stat_drop");
        end
        check_field({{(128-4*RTD){1'b0}}, ev[E_USER +: 4*RTD]}, {{(128-RTU){1'b0}}, m_tuser}, RTU, "m_axis_tuser");
        check_field({{(128-4*W){1'b0}}, ev[4*W-1:0]}, {{(128-4*W){1'b0}}, m_tdata}, 4 * W, "m_axis_tdata");
        end_cycle(exp_digit(ev, N));
    end

    finish_run("root");
end

endmodule

`default_nettype wire
