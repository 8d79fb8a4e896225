/*
 * tb/floor/minimal/sf_comp.v — the least chip that still meets the tree's contract, for
 * `CHIPS=minimal make bench-tree` only (docs/tree.md, "Performance").
 *
 * Language: Verilog-2005.
 *
 * Same ports, parameters and results as rtl/sf_comp.v (the tree harness checks every
 * root beat against the C model), same registered s_axis_*_tready (rtl/sf_skid.v on
 * each input), same framing (the configuration from a's SOF beat, SOFs paired by tag,
 * the same drops and flags), 1 pixel per clock. What it leaves out is
 * everything that makes rtl/sf_comp.v fast in silicon: the four products and the
 * saturating adds are one combinational stage (x * y, then the two rounding adds)
 * between the skids and the output register, and m_axis_tready reaches the skids'
 * pop through the join (no credit counter, no output FIFO). Latency 2. Not for
 * synthesis: it answers "how fast can Verilator simulate a 64-leaf tree of any
 * compositing chip with a registered ready", not "what should the chip be".
 *
 * With SF_FLOOR_NO_SKIDS defined (tb/floor/comb/sf_comp.v, which includes this file)
 * the skids are left out: the join reads the inputs directly and s_axis_*_tready is
 * combinational. Latency 1.
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_comp #
(
    parameter W = 16,
    parameter ROUND = 1,
    // the tree netlist passes all of rtl/sf_comp.v's parameters; unused here
    /* verilator lint_off UNUSEDPARAM */
    parameter MUL_LEVELS = 1,
    parameter OUT_DEPTH = 0,
    parameter MUL_DSP = 0,
    /* verilator lint_on UNUSEDPARAM */
    parameter TAG_W = 4,
    parameter PASS_W = 0
)
(
    input  wire                      clk,
    input  wire                      rst,
    input  wire [4*W-1:0]            s_axis_a_tdata,
    input  wire                      s_axis_a_tvalid,
    output wire                      s_axis_a_tready,
    input  wire [3+TAG_W+PASS_W-1:0] s_axis_a_tuser,
    input  wire                      s_axis_a_tlast,
    input  wire [4*W-1:0]            s_axis_b_tdata,
    input  wire                      s_axis_b_tvalid,
    output wire                      s_axis_b_tready,
    input  wire [3+TAG_W+PASS_W-1:0] s_axis_b_tuser,
    input  wire                      s_axis_b_tlast,
    output wire [4*W-1:0]            m_axis_tdata,
    output wire                      m_axis_tvalid,
    input  wire                      m_axis_tready,
    output wire [3+TAG_W+PASS_W-1:0] m_axis_tuser,
    output wire                      m_axis_tlast,
    output wire                      stat_sat,
    output wire                      stat_sync_err,
    output wire                      stat_drop
);

localparam DW = 4 * W;
localparam TU = 3 + TAG_W + PASS_W;
localparam SW = TU + 1;
/* verilator lint_off UNUSEDPARAM */
`ifdef SF_FLOOR_NO_SKIDS
// output register only
localparam LATENCY /*verilator public*/ = 1;
`else
// skid 1 + output register 1
localparam LATENCY /*verilator public*/ = 2;
`endif
/* verilator lint_on UNUSEDPARAM */

`ifdef SF_FLOOR_NO_SKIDS
// the inputs themselves, no skids
wire [DW-1:0] a_data = s_axis_a_tdata;
wire [DW-1:0] b_data = s_axis_b_tdata;
wire [SW-1:0] a_side = {s_axis_a_tlast, s_axis_a_tuser};
wire [SW-1:0] b_side = {s_axis_b_tlast, s_axis_b_tuser};
wire          a_valid = s_axis_a_tvalid;
wire          b_valid = s_axis_b_tvalid;
wire          a_pop, b_pop;
assign s_axis_a_tready = a_pop && !rst;
assign s_axis_b_tready = b_pop && !rst;
`else
wire [DW-1:0] a_data, b_data;
wire [SW-1:0] a_side, b_side;
wire          a_valid, b_valid, a_pop, b_pop;

sf_skid #(.DATA_WIDTH(DW), .SIDE_WIDTH(SW)) u_skid_a (
    .clk(clk), .rst(rst),
    .s_data(s_axis_a_tdata), .s_side({s_axis_a_tlast, s_axis_a_tuser}),
    .s_valid(s_axis_a_tvalid), .s_ready(s_axis_a_tready),
    .m_data(a_data), .m_side(a_side), .m_valid(a_valid), .m_ready(a_pop)
);

sf_skid #(.DATA_WIDTH(DW), .SIDE_WIDTH(SW)) u_skid_b (
    .clk(clk), .rst(rst),
    .s_data(s_axis_b_tdata), .s_side({s_axis_b_tlast, s_axis_b_tuser}),
    .s_valid(s_axis_b_tvalid), .s_ready(s_axis_b_tready),
    .m_data(b_data), .m_side(b_side), .m_valid(b_valid), .m_ready(b_pop)
);
`endif

reg drop_a_reg, drop_b_reg;
reg cfg_zmode_reg, cfg_b_front_reg;
reg sync_err_reg, drop_seen_reg, sat_reg;
reg           out_valid_reg;
reg [DW-1:0]  out_data_reg;
reg [SW-1:0]  out_side_reg;

// The join of rtl/sf_comp.v: SOFs pair by tag, the rest realigns by drops.
wire room = !out_valid_reg || m_axis_tready;
wire a_sof = a_side[0], b_sof = b_side[0];
wire [TAG_W-1:0] a_tag = a_side[3 +: TAG_W], b_tag = b_side[3 +: TAG_W];
wire [TAG_W-1:0] tag_diff = a_tag - b_tag;
wire a_newer = {1'b0, tag_diff} <= (1 << (TAG_W - 1));
wire a_skip = a_valid && drop_a_reg && !a_sof;
wire b_skip = b_valid && drop_b_reg && !b_sof;
wire heads = a_valid && b_valid && !a_skip && !b_skip;
wire tags_equal = a_tag == b_tag;
wire pair = heads && (a_sof == b_sof) && (!a_sof || tags_equal);
wire a_resync = heads && (a_sof ? (b_sof && !tags_equal && !a_newer) : b_sof);
wire b_resync = heads && (b_sof ? (a_sof && !tags_equal && a_newer) : a_sof);
wire join_fire = pair && room;
assign a_pop = join_fire || a_skip || a_resync;
assign b_pop = join_fire || b_skip || b_resync;

wire zmode_j = a_sof ? a_side[1] : cfg_zmode_reg;
wire b_front_j = a_sof ? a_side[2] : cfg_b_front_reg;
wire [DW-1:0] f = b_front_j ? b_data : a_data;
wire [DW-1:0] k = b_front_j ? a_data : b_data;

// sf_mul() of cmodel/sf_arith.h in one expression
function [W-1:0] mul;
    input [W-1:0] x, y;
    reg [2*W:0] t;
    begin
        t = {{(W+1){1'b0}}, x} * {{(W+1){1'b0}}, y};
        if (ROUND != 0) begin
            t = t + {{(W+1){1'b0}}, 1'b1, {(W-1){1'b0}}};
            t = t + {{W{1'b0}}, t[2*W:W]};
        end
        mul = t[2*W-1:W];
    end
endfunction

reg [DW-1:0] res;
reg [2:0]    lane_sat;
reg [W:0]    csum;
integer n;
always @* begin
    for (n = 0; n < 3; n = n + 1) begin
        csum = {1'b0, f[n*W +: W]} + {1'b0, mul(k[n*W +: W], f[3*W +: W])};
        lane_sat[n] = csum[W];
        res[n*W +: W] = csum[W] ? {W{1'b1}} : csum[W-1:0];
    end
    res[3*W +: W] = mul(f[3*W +: W], k[3*W +: W]);
end

// Z mode: K wins only when strictly nearer
wire k_nearer = k[3*W +: W] < f[3*W +: W];

always @(posedge clk) begin
    if (room) begin
        out_valid_reg <= join_fire;
        out_data_reg <= zmode_j ? (k_nearer ? k : f) : res;
        out_side_reg <= a_side;
    end
    if (join_fire && !zmode_j && |lane_sat) begin
        sat_reg <= 1'b1;
    end
    if (join_fire && a_sof) begin
        cfg_zmode_reg <= a_side[1];
        cfg_b_front_reg <= a_side[2];
    end
    drop_a_reg <= (drop_a_reg || a_resync) && !join_fire;
    drop_b_reg <= (drop_b_reg || b_resync) && !join_fire;
    sync_err_reg <= sync_err_reg || a_resync || b_resync || (join_fire && a_side[TU] != b_side[TU]);
    drop_seen_reg <= drop_seen_reg || a_skip || b_skip || a_resync || b_resync;
    if (rst) begin
        out_valid_reg <= 1'b0;
        drop_a_reg <= 1'b1;
        drop_b_reg <= 1'b1;
        cfg_zmode_reg <= 1'b0;
        cfg_b_front_reg <= 1'b0;
        sync_err_reg <= 1'b0;
        drop_seen_reg <= 1'b0;
        sat_reg <= 1'b0;
    end
end

assign m_axis_tdata = out_data_reg;
assign m_axis_tuser = out_side_reg[TU-1:0];
assign m_axis_tlast = out_side_reg[TU];
assign m_axis_tvalid = out_valid_reg && !rst;
assign stat_sat = sat_reg;
assign stat_sync_err = sync_err_reg;
assign stat_drop = drop_seen_reg;

endmodule

`default_nettype wire
