/*
 * sf_comp_checked.v — sf_comp with AXI4-Stream protocol monitors on all three stream
 * ports, for test benches (Verilog-2005). docs/reliability.md, "Protocol checkers".
 *
 * Same parameters and ports as sf_comp, so a bench or a generated tree netlist can
 * instantiate sf_comp_checked wherever it instantiates sf_comp. Monitors:
 *   chk_a, chk_b  on s_axis_a / s_axis_b: the source's handshake (valid held, payload
 *                 stable under stall), the chip's s_tready (no beat taken in reset),
 *                 framing;
 *   chk_m         on m_axis: the chip's own output handshake and framing;
 *   chk_ab        the same EOL count per frame on both inputs;
 *   four-state    (Icarus) X/Z on the status flags after reset; the stream
 *                 monitors check X/Z on every handshake signal, and on the payload
 *                 whenever valid.
 * A violation prints "sf_axis_check: <instance>: cycle N (t=...): <signal>: <problem>"
 * and, with CHECK_FATAL=1 (default), ends the simulation with $fatal (non-zero exit
 * under Icarus and Verilator). Benches that break the protocol on purpose (the
 * framing-mismatch test of stat_sync_err) set CHECK_FRAME=0. Under synthesis the
 * monitors are empty: this is sf_comp.
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_comp_checked #
(
    // sf_comp's parameters, passed through (see rtl/sf_comp.v)
    parameter W = 16,
    parameter ROUND = 1,
    parameter MUL_LEVELS = 1,
    parameter OUT_DEPTH = 0,
    parameter MUL_DSP = 0,
    parameter TAG_W = 4,
    parameter PASS_W = 0,
    // 1: the first violation ends the simulation ($fatal); 0: report and continue
    parameter CHECK_FATAL = 1,
    // 1: check framing (SOF at line start, equal lines, same EOLs per frame on a and b)
    parameter CHECK_FRAME = 1
)
(
    input  wire           clk,
    input  wire           rst,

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

// The monitors watch tdata together with the tuser bits above SOF (a SOF beat's
// configuration, tag and header must be stable under a stall like the pixel), and
// tuser[0] as the start of frame.
localparam TU = 3 + TAG_W + PASS_W;

sf_comp #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS), .OUT_DEPTH(OUT_DEPTH), .MUL_DSP(MUL_DSP), .TAG_W(TAG_W),
          .PASS_W(PASS_W)) u_comp (
    .clk(clk), .rst(rst),
    .s_axis_a_tdata(s_axis_a_tdata), .s_axis_a_tvalid(s_axis_a_tvalid), .s_axis_a_tready(s_axis_a_tready),
    .s_axis_a_tuser(s_axis_a_tuser), .s_axis_a_tlast(s_axis_a_tlast),
    .s_axis_b_tdata(s_axis_b_tdata), .s_axis_b_tvalid(s_axis_b_tvalid), .s_axis_b_tready(s_axis_b_tready),
    .s_axis_b_tuser(s_axis_b_tuser), .s_axis_b_tlast(s_axis_b_tlast),
    .m_axis_tdata(m_axis_tdata), .m_axis_tvalid(m_axis_tvalid), .m_axis_tready(m_axis_tready),
    .m_axis_tuser(m_axis_tuser), .m_axis_tlast(m_axis_tlast),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop));

`ifndef SYNTHESIS

wire [31:0] a_frames, a_lines, b_frames, b_lines;

/* verilator lint_off PINCONNECTEMPTY */
sf_axis_check #(.DATA_W(4*W+TU-1), .FATAL(CHECK_FATAL), .CHECK_FRAME(CHECK_FRAME)) chk_a (
    .clk(clk), .rst(rst), .tdata({s_axis_a_tuser[TU-1:1], s_axis_a_tdata}), .tvalid(s_axis_a_tvalid),
    .tready(s_axis_a_tready), .tuser(s_axis_a_tuser[0]), .tlast(s_axis_a_tlast),
    .err(), .violations(), .beats(), .frames(a_frames), .frame_lines(a_lines));
sf_axis_check #(.DATA_W(4*W+TU-1), .FATAL(CHECK_FATAL), .CHECK_FRAME(CHECK_FRAME)) chk_b (
    .clk(clk), .rst(rst), .tdata({s_axis_b_tuser[TU-1:1], s_axis_b_tdata}), .tvalid(s_axis_b_tvalid),
    .tready(s_axis_b_tready), .tuser(s_axis_b_tuser[0]), .tlast(s_axis_b_tlast),
    .err(), .violations(), .beats(), .frames(b_frames), .frame_lines(b_lines));
sf_axis_check #(.DATA_W(4*W+TU-1), .FATAL(CHECK_FATAL), .CHECK_FRAME(CHECK_FRAME)) chk_m (
    .clk(clk), .rst(rst), .tdata({m_axis_tuser[TU-1:1], m_axis_tdata}), .tvalid(m_axis_tvalid),
    .tready(m_axis_tready), .tuser(m_axis_tuser[0]), .tlast(m_axis_tlast),
    .err(), .violations(), .beats(), .frames(), .frame_lines());
/* verilator lint_on PINCONNECTEMPTY */

generate
if (CHECK_FRAME) begin : g_pair
    /* verilator lint_off PINCONNECTEMPTY */
    sf_axis_pair_check #(.FATAL(CHECK_FATAL)) chk_ab (
        .clk(clk), .rst(rst), .a_frames(a_frames), .a_lines(a_lines), .b_frames(b_frames),
        .b_lines(b_lines), .err(), .compared());
    /* verilator lint_on PINCONNECTEMPTY */
end else begin : g_no_pair
    // Framing checks off: nothing compares the inputs' frame lengths.
    wire unused_ok = &{1'b0, a_frames, a_lines, b_frames, b_lines};
end
endgenerate

`ifndef VERILATOR
// Four-state: the status flags are control state, known from the end of reset on.
reg seen_reset_reg = 1'b0;
reg [31:0] cycle_reg = 32'd0;
always @(posedge clk) begin
    cycle_reg <= cycle_reg + 32'd1;
    if (rst === 1'b1)
        seen_reset_reg <= 1'b1;
    if (seen_reset_reg && rst === 1'b0 && ((stat_sat !== 1'b0 && stat_sat !== 1'b1) ||
                                          (stat_sync_err !== 1'b0 && stat_sync_err !== 1'b1) ||
                                          (stat_drop !== 1'b0 && stat_drop !== 1'b1))) begin
        $display("sf_axis_check: %m: cycle %0d (t=%0t): stat_sat/stat_sync_err/stat_drop: X or Z after reset (%b%b%b)",
                 cycle_reg, $time, stat_sat, stat_sync_err, stat_drop);
        if (CHECK_FATAL)
            $fatal(1, "sf_comp_checked: X on a status flag");
    end
end
`endif

`endif

endmodule

`resetall
`default_nettype wire
