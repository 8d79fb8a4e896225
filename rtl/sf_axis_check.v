/*
 * sf_axis_check.v — simulation-only protocol monitor for one AXI4-Stream video port
 * (Verilog-2005). docs/reliability.md, "Protocol checkers".
 *
 * Watches tvalid/tready/tdata/tuser(SOF)/tlast(EOL) of one port and reports, with
 * the cycle, the instance (%m) and the signal:
 *   - tvalid dropped before its handshake (AXI4-Stream: once valid, hold until ready);
 *   - tdata, tuser or tlast changed while tvalid && !tready;
 *   - a beat accepted (tvalid && tready) while rst is high (any reset cycle,
 *     the first included);
 *   - four-state (not under Verilator, which is two-state): X/Z on tvalid or tready
 *     after reset, or on tdata/tuser/tlast while tvalid;
 *   - framing (CHECK_FRAME): start of frame in the middle of a line, lines of one
 *     frame with different lengths.
 * It also counts completed frames and the EOLs of the last one, so that
 * sf_axis_pair_check can require the same line count on both inputs of a chip.
 *
 * Framing is tracked from the first accepted SOF (beats before it are dropped by
 * the chip, so they belong to no frame); a frame completes at the next accepted SOF.
 * The monitor only observes: it drives nothing of the port. Under synthesis
 * (`SYNTHESIS`, defined by Yosys and most tools) it is empty and its outputs are 0.
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_axis_check #
(
    // Width of tdata in bits.
    parameter DATA_W = 64,
    // 1: stop the simulation with $fatal at the first violation (the sim fails).
    // 0: report every violation and keep running; err is sticky.
    parameter FATAL = 1,
    // 1: check framing (SOF on a line start, equal line lengths within a frame).
    // Benches that inject framing errors on purpose set 0.
    parameter CHECK_FRAME = 1
)
(
    input  wire              clk,
    input  wire              rst,

    input  wire [DATA_W-1:0] tdata,
    input  wire              tvalid,
    input  wire              tready,
    input  wire              tuser,
    input  wire              tlast,

    // Sticky: some violation was seen since time 0 (not cleared by rst).
    output wire              err,
    // Count of violations seen.
    output wire [31:0]       violations,
    // Accepted beats since the last reset.
    output wire [31:0]       beats,
    // Frames completed since the last reset, and the EOL count of the last one.
    output wire [31:0]       frames,
    output wire [31:0]       frame_lines
);

`ifdef SYNTHESIS

assign err = 1'b0;
assign violations = 32'd0;
assign beats = 32'd0;
assign frames = 32'd0;
assign frame_lines = 32'd0;

`else

reg              err_reg = 1'b0;
reg [31:0]       violations_reg = 32'd0;
reg [31:0]       cycle_reg = 32'd0;
reg [31:0]       beats_reg = 32'd0;
reg [31:0]       frames_reg = 32'd0;
reg [31:0]       frame_lines_reg = 32'd0;

// Previous cycle's port, for the hold-while-stalled rules.
reg              prev_valid_reg = 1'b0;
reg              prev_ready_reg = 1'b0;
reg              prev_rst_reg = 1'b1;
reg [DATA_W-1:0] prev_data_reg = {DATA_W{1'b0}};
reg              prev_user_reg = 1'b0;
reg              prev_last_reg = 1'b0;
`ifndef VERILATOR
// Four-state checks start at the first cycle after a reset was seen.
reg              seen_reset_reg = 1'b0;
`endif

// Framing state.
reg              in_frame_reg = 1'b0;
reg [31:0]       lines_reg = 32'd0;      // EOLs so far in this frame
reg [31:0]       line_beats_reg = 32'd0; // beats so far in this line
reg [31:0]       line_len_reg = 32'd0;   // beats in line 0 of this frame

assign err = err_reg;
assign violations = violations_reg;
assign beats = beats_reg;
assign frames = frames_reg;
assign frame_lines = frame_lines_reg;

wire stalled = prev_valid_reg && !prev_ready_reg && !prev_rst_reg && (rst === 1'b0);
wire handshake = (tvalid === 1'b1) && (tready === 1'b1);

// One report: the line a user greps for, then fail or carry on. A macro rather
// than a task so that %m names the monitor instance, not the task.
`define SF_AXIS_REPORT(signal, problem) \
    begin \
        $display("sf_axis_check: %m: cycle %0d (t=%0t): %0s: %0s", cycle_reg, $time, signal, problem); \
        err_reg <= 1'b1; \
        violations_reg <= violations_reg + 32'd1; \
        if (FATAL) \
            $fatal(1, "sf_axis_check: AXI4-Stream protocol violation (see the line above)"); \
    end

// Beats of the current line including this one, if this beat is accepted.
wire [31:0] lb = (tuser === 1'b1) ? 32'd1 : line_beats_reg + 32'd1;

always @(posedge clk) begin
    cycle_reg <= cycle_reg + 32'd1;

    // Handshake rules (from the cycle after reset on; a reset may withdraw valid).
    if (stalled) begin
        if (tvalid !== 1'b1)
            `SF_AXIS_REPORT("tvalid", "dropped before the handshake")
        else begin
            if (tdata !== prev_data_reg)
                `SF_AXIS_REPORT("tdata", "changed while tvalid && !tready")
            if (tuser !== prev_user_reg)
                `SF_AXIS_REPORT("tuser", "changed while tvalid && !tready")
            if (tlast !== prev_last_reg)
                `SF_AXIS_REPORT("tlast", "changed while tvalid && !tready")
        end
    end
    // AXI: no transfer while in reset, including the first reset cycle (a chip must
    // gate its registered tready/tvalid with rst, or a beat of the next frame, maybe
    // its SOF, is taken and thrown away).
    if (rst === 1'b1 && handshake)
        `SF_AXIS_REPORT("tready", "beat accepted while rst is high")

`ifndef VERILATOR
    // Four-state: after reset, control must be known, and payload whenever valid.
    if (rst === 1'b1)
        seen_reset_reg <= 1'b1;
    if (seen_reset_reg && rst === 1'b0) begin
        if (tvalid !== 1'b0 && tvalid !== 1'b1)
            `SF_AXIS_REPORT("tvalid", "X or Z after reset")
        if (tready !== 1'b0 && tready !== 1'b1)
            `SF_AXIS_REPORT("tready", "X or Z after reset")
        if (tvalid === 1'b1) begin
            if (^tdata === 1'bx)
                `SF_AXIS_REPORT("tdata", "X or Z while tvalid")
            if (tuser !== 1'b0 && tuser !== 1'b1)
                `SF_AXIS_REPORT("tuser", "X or Z while tvalid")
            if (tlast !== 1'b0 && tlast !== 1'b1)
                `SF_AXIS_REPORT("tlast", "X or Z while tvalid")
        end
    end
    if (rst !== 1'b0 && rst !== 1'b1 && seen_reset_reg)
        `SF_AXIS_REPORT("rst", "X or Z after reset")
`endif

    // Framing, on accepted beats out of reset.
    if (rst === 1'b0 && handshake) begin
        beats_reg <= beats_reg + 32'd1;
        if (tuser === 1'b1) begin
            if (in_frame_reg) begin
                if (CHECK_FRAME && line_beats_reg != 32'd0)
                    `SF_AXIS_REPORT("tuser", "start of frame in the middle of a line")
                frames_reg <= frames_reg + 32'd1;
                frame_lines_reg <= lines_reg;
            end
            in_frame_reg <= 1'b1;
            if (tlast === 1'b1) begin
                lines_reg <= 32'd1;
                line_len_reg <= lb;
                line_beats_reg <= 32'd0;
            end else begin
                lines_reg <= 32'd0;
                line_beats_reg <= lb;
            end
        end else if (in_frame_reg) begin
            if (tlast === 1'b1) begin
                if (lines_reg == 32'd0)
                    line_len_reg <= lb;
                else if (CHECK_FRAME && lb != line_len_reg)
                    `SF_AXIS_REPORT("tlast", "line length differs from line 0 of this frame")
                lines_reg <= lines_reg + 32'd1;
                line_beats_reg <= 32'd0;
            end else begin
                line_beats_reg <= lb;
            end
        end
    end

    prev_valid_reg <= (tvalid === 1'b1);
    prev_ready_reg <= (tready === 1'b1);
    prev_rst_reg <= (rst !== 1'b0);
    prev_data_reg <= tdata;
    prev_user_reg <= tuser;
    prev_last_reg <= tlast;

    if (rst === 1'b1) begin
        beats_reg <= 32'd0;
        frames_reg <= 32'd0;
        frame_lines_reg <= 32'd0;
        in_frame_reg <= 1'b0;
        lines_reg <= 32'd0;
        line_beats_reg <= 32'd0;
        line_len_reg <= 32'd0;
    end
end

`undef SF_AXIS_REPORT

`endif

endmodule

`resetall
`default_nettype wire
