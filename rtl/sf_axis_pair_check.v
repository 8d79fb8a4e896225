/*
 * sf_axis_pair_check.v — simulation-only frame-length monitor for the two inputs of
 * one chip (Verilog-2005). docs/reliability.md, "Protocol checkers".
 *
 * Two sf_axis_check instances (one per input) count completed frames and the EOLs
 * of the last one; this monitor requires frame k to have the same number of lines
 * on both inputs, for every k. The inputs of a join advance together, but one input
 * may complete its frame a few cycles before the other (the chip drops each input's
 * pre-SOF beats independently), so the last DEPTH line counts of each side are kept
 * and compared once both sides have completed the frame.
 * Reports with the cycle and the instance (%m); FATAL as in sf_axis_check.
 * Empty under synthesis.
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_axis_pair_check #
(
    // 1: $fatal at the first mismatch; 0: report and keep running (err sticky).
    parameter FATAL = 1,
    // Frames one input may run ahead of the other before that is itself an error.
    parameter DEPTH = 4
)
(
    input  wire        clk,
    input  wire        rst,
    input  wire [31:0] a_frames,
    input  wire [31:0] a_lines,
    input  wire [31:0] b_frames,
    input  wire [31:0] b_lines,
    // Sticky: some frame had different line counts on a and b.
    output wire        err,
    // Frames compared so far (since the last reset).
    output wire [31:0] compared
);

`ifdef SYNTHESIS

assign err = 1'b0;
assign compared = 32'd0;

`else

reg        err_reg = 1'b0;
reg [31:0] cycle_reg = 32'd0;
reg [31:0] cmp_reg = 32'd0;       // index of the next frame to compare
reg [31:0] a_seen_reg = 32'd0;    // frames of a already stored
reg [31:0] b_seen_reg = 32'd0;
reg [31:0] a_hist [0:DEPTH-1];
reg [31:0] b_hist [0:DEPTH-1];

assign err = err_reg;
assign compared = cmp_reg;

// A macro rather than a task so that %m names the monitor instance.
`define SF_PAIR_REPORT(problem) \
    begin \
        $display("sf_axis_pair_check: %m: cycle %0d (t=%0t): tlast: %0s (frame %0d: a %0d lines, b %0d lines)", \
                 cycle_reg, $time, problem, cmp_reg, a_hist[cmp_reg % DEPTH], b_hist[cmp_reg % DEPTH]); \
        err_reg <= 1'b1; \
        if (FATAL) \
            $fatal(1, "sf_axis_pair_check: inputs of one chip disagree on frame length (see the line above)"); \
    end

always @(posedge clk) begin
    cycle_reg <= cycle_reg + 32'd1;
    if (rst) begin
        cmp_reg <= 32'd0;
        a_seen_reg <= 32'd0;
        b_seen_reg <= 32'd0;
    end else begin
        // The checkers' frame counters step by one per completed frame.
        if (a_frames != a_seen_reg) begin
            a_hist[a_seen_reg % DEPTH] <= a_lines;
            a_seen_reg <= a_seen_reg + 32'd1;
        end
        if (b_frames != b_seen_reg) begin
            b_hist[b_seen_reg % DEPTH] <= b_lines;
            b_seen_reg <= b_seen_reg + 32'd1;
        end
        if (a_seen_reg > cmp_reg && b_seen_reg > cmp_reg) begin
            if (a_hist[cmp_reg % DEPTH] != b_hist[cmp_reg % DEPTH])
                `SF_PAIR_REPORT("EOL count per frame differs between inputs a and b")
            cmp_reg <= cmp_reg + 32'd1;
        end else if (a_seen_reg > cmp_reg + DEPTH || b_seen_reg > cmp_reg + DEPTH) begin
            `SF_PAIR_REPORT("one input ran more frames ahead than the monitor keeps")
            cmp_reg <= cmp_reg + 32'd1;
        end
    end
end

`undef SF_PAIR_REPORT

`endif

endmodule

`resetall
`default_nettype wire
