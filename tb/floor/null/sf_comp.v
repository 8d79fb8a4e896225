/*
 * tb/floor/null/sf_comp.v — a chip that does nothing, for `CHIPS=null make bench-tree`
 * only (docs/tree.md, "Performance: the floor").
 *
 * Language: Verilog-2005.
 *
 * rtl/sf_comp.v's ports and parameters around one output register (a XOR b, valid when
 * both are, ready always): the tree of it costs what the netlist's wiring, Verilator's
 * evaluation and the harness cost per clock, with no chip logic. Its root beats are not
 * composites, so every one mismatches the C model; the benchmark reports the time and
 * ignores the mismatches for this floor only.
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_comp #
(
    parameter W = 16,
    // the tree netlist passes all of rtl/sf_comp.v's parameters; unused here
    /* verilator lint_off UNUSEDPARAM */
    parameter ROUND = 1,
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

/* verilator lint_off UNUSEDPARAM */
localparam LATENCY /*verilator public*/ = 1;
/* verilator lint_on UNUSEDPARAM */

reg [4*W-1:0] data_reg;
reg           valid_reg;
reg [3+TAG_W+PASS_W-1:0] user_reg;
reg           last_reg;

always @(posedge clk) begin
    data_reg <= s_axis_a_tdata ^ s_axis_b_tdata;
    valid_reg <= s_axis_a_tvalid && s_axis_b_tvalid && !rst;
    user_reg <= s_axis_a_tuser;
    last_reg <= s_axis_a_tlast;
end

assign s_axis_a_tready = 1'b1;
assign s_axis_b_tready = 1'b1;
assign m_axis_tdata = data_reg;
assign m_axis_tvalid = valid_reg;
assign m_axis_tuser = user_reg;
assign m_axis_tlast = last_reg;
assign stat_sat = 1'b0;
assign stat_sync_err = 1'b0;
assign stat_drop = 1'b0;

wire unused = &{1'b0, s_axis_b_tuser, s_axis_b_tlast, m_axis_tready};

endmodule

`default_nettype wire
