// sf_comp_stream.v — stream-protocol properties of rtl/sf_comp.v for Yosys `sat -tempinduct`.
// Language: Verilog-2005. Run by formal/run_formal.sh.
//
// Every chip input (data, valids, tuser with its framing and configuration bits, tlast,
// reset, output ready) is free on every clock. `ok` says, on the m_axis side (AXI4-Stream):
//   - a beat offered and not taken (tvalid && !tready) is still offered in the next clock,
//     with the same tdata, tuser and tlast, unless that clock or the one before is a reset;
//   - no beat is offered while rst is high (AXI: TVALID low during reset) nor in the clock
//     after a reset;
//   - stat_sat, stat_sync_err and stat_drop, once set, stay set until a reset.
// Temporal induction proves this for every clock of every run, not only up to a bound.
//
// BREAK=1 injects a fault: the chip's m_axis_tready port is stuck at 1 (the chip believes
// every beat it offers is taken), so it must drop held beats and the proof must fail.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_comp_stream #(
    // lane width
    parameter W = 8,
    // rounding (irrelevant to the protocol; kept to check both builds)
    parameter ROUND = 1,
    // sf_mul adder-tree levels per pipeline stage
    parameter MUL_LEVELS = 1,
    // 1 = fault injection (see header)
    parameter BREAK = 0,
    // frame tag bits of the chip
    parameter TAG_W = 2,
    // header bits passed on
    parameter PASS_W = 1
) (
    input  wire           clk,
    input  wire           rst,
    input  wire [4*W-1:0] a_tdata,
    input  wire           a_tvalid,
    input  wire [3+TAG_W+PASS_W-1:0] a_tuser,
    input  wire           a_tlast,
    input  wire [4*W-1:0] b_tdata,
    input  wire           b_tvalid,
    input  wire [3+TAG_W+PASS_W-1:0] b_tuser,
    input  wire           b_tlast,
    input  wire           m_tready,
    output wire           ok
);
    localparam TU = 3 + TAG_W + PASS_W;
    wire [4*W-1:0] m_tdata;
    wire [TU-1:0] m_tuser;
    wire m_tvalid, m_tlast, a_tready, b_tready, stat_sat, stat_sync_err, stat_drop;

    sf_comp #(
        .W(W),
        .ROUND(ROUND),
        .MUL_LEVELS(MUL_LEVELS),
        .TAG_W(TAG_W),
        .PASS_W(PASS_W)
    ) u_chip (
        .clk(clk), .rst(rst),
        .s_axis_a_tdata(a_tdata), .s_axis_a_tvalid(a_tvalid), .s_axis_a_tready(a_tready),
        .s_axis_a_tuser(a_tuser), .s_axis_a_tlast(a_tlast),
        .s_axis_b_tdata(b_tdata), .s_axis_b_tvalid(b_tvalid), .s_axis_b_tready(b_tready),
        .s_axis_b_tuser(b_tuser), .s_axis_b_tlast(b_tlast),
        .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid),
        .m_axis_tready(BREAK ? 1'b1 : m_tready),
        .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
        .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop)
    );

    // The previous clock, as the checker saw it. past_ok_reg is 0 in the first clock of a
    // run (its initial value), so nothing is claimed about the unknown clock before it.
    reg past_ok_reg = 1'b0;
    reg past_rst_reg, past_stall_reg, past_sat_reg, past_sync_reg, past_drop_reg;
    reg [4*W+TU:0] past_beat_reg;
    always @(posedge clk) begin
        past_ok_reg <= 1'b1;
        past_rst_reg <= rst;
        past_stall_reg <= m_tvalid && !m_tready;
        past_beat_reg <= {m_tlast, m_tuser, m_tdata};
        past_sat_reg <= stat_sat;
        past_sync_reg <= stat_sync_err;
        past_drop_reg <= stat_drop;
    end

    wire held = !past_stall_reg || (m_tvalid && {m_tlast, m_tuser, m_tdata} == past_beat_reg);
    wire quiet_after_reset = !m_tvalid;  // (also used while rst is high)
    wire sticky = (!past_sat_reg || stat_sat) && (!past_sync_reg || stat_sync_err) &&
                  (!past_drop_reg || stat_drop);

    assign ok = rst ? quiet_after_reset :
                !past_ok_reg || (past_rst_reg ? quiet_after_reset : (held && sticky));

    // Unused here: the input-side readies (no obligation on a sink's tready).
    wire unused = &{1'b0, a_tready, b_tready};
endmodule

`resetall
`default_nettype wire
