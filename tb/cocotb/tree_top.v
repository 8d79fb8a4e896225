// tree_top.v — a four-leaf tree (semiframe treegen --grid 2x2x1) with one AXI4-Stream
// port per leaf, l<i>_axis_*, so that a stream library can drive each leaf by name.
// Language: Verilog-2005. Top level of the cocotb tree bench (tb/cocotb/test_tree.py).
`resetall
`timescale 1ns / 1ps
`default_nettype none

module tree_top #(
    // lane width, rounding and frame tag bits, passed to sf_tree
    parameter W = 16,
    parameter ROUND = 1,
    parameter TAG_W = 4,
    // a leaf's tuser bits: 3 + TAG_W + the tree's depth (2 for 2x2x1)
    parameter LEAF_TU = 3 + TAG_W + 2
) (
    input  wire                 clk,
    input  wire                 rst,
    input  wire [4*W-1:0]       l0_axis_tdata, l1_axis_tdata, l2_axis_tdata, l3_axis_tdata,
    input  wire                 l0_axis_tvalid, l1_axis_tvalid, l2_axis_tvalid, l3_axis_tvalid,
    output wire                 l0_axis_tready, l1_axis_tready, l2_axis_tready, l3_axis_tready,
    input  wire [LEAF_TU-1:0]   l0_axis_tuser, l1_axis_tuser, l2_axis_tuser, l3_axis_tuser,
    input  wire                 l0_axis_tlast, l1_axis_tlast, l2_axis_tlast, l3_axis_tlast,
    output wire [4*W-1:0]       m_axis_tdata,
    output wire                 m_axis_tvalid,
    input  wire                 m_axis_tready,
    output wire [3+TAG_W-1:0]   m_axis_tuser,
    output wire                 m_axis_tlast,
    output wire                 stat_sat,
    output wire                 stat_sync_err,
    output wire                 stat_drop,
    output wire [2:0]           node_stat_sat,
    output wire [2:0]           node_stat_sync_err,
    output wire [2:0]           node_stat_drop
);
    wire [3:0] tready;
    assign {l3_axis_tready, l2_axis_tready, l1_axis_tready, l0_axis_tready} = tready;

    sf_tree #(.W(W), .ROUND(ROUND), .TAG_W(TAG_W)) u_tree (
        .clk(clk), .rst(rst),
        .s_axis_tdata({l3_axis_tdata, l2_axis_tdata, l1_axis_tdata, l0_axis_tdata}),
        .s_axis_tvalid({l3_axis_tvalid, l2_axis_tvalid, l1_axis_tvalid, l0_axis_tvalid}),
        .s_axis_tready(tready),
        .s_axis_tuser({l3_axis_tuser, l2_axis_tuser, l1_axis_tuser, l0_axis_tuser}),
        .s_axis_tlast({l3_axis_tlast, l2_axis_tlast, l1_axis_tlast, l0_axis_tlast}),
        .m_axis_tdata(m_axis_tdata), .m_axis_tvalid(m_axis_tvalid), .m_axis_tready(m_axis_tready),
        .m_axis_tuser(m_axis_tuser), .m_axis_tlast(m_axis_tlast),
        .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop),
        .node_stat_sat(node_stat_sat), .node_stat_sync_err(node_stat_sync_err),
        .node_stat_drop(node_stat_drop)
    );
endmodule

`resetall
`default_nettype wire
