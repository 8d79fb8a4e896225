/*
 * axis_check_tb.v — bench for the protocol monitors rtl/sf_axis_check.v and
 * rtl/sf_axis_pair_check.v (Verilog-2005; Icarus, and Verilator --timing).
 *
 * Two sources (a, b) send frames of WIDTH x HEIGHT beats with random gaps into one
 * sink with random backpressure, exactly as the two inputs of a chip see them, with
 * a mid-run reset: a SOF beat's tuser is {tag, b_front, zmode, 1} (the frame's
 * configuration in-band), the other beats carry random bits above tuser[0]. The
 * monitors are wired as rtl/sf_comp_checked.v wires them: tuser[0] is the start of
 * frame, the bits above it travel with tdata (a stalled beat's configuration, tag and
 * header must hold like its pixel). A monitor watches each port and a pair monitor both. With
 * +fault=none the traffic is correct and every monitor must stay silent; any other
 * +fault=NAME makes source a (or b, or the sink) misbehave once, in the way NAME
 * says, and the matching monitor must fire. tb/reliab/run_axis_check.sh runs every
 * fault and checks which monitor fired and on which signal.
 *
 * Ends with one line "RESULT fault=<name> err_a=<0|1> err_b=<0|1> err_pair=<0|1>
 * beats_a=<n> frames_compared=<n>".
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

// The sources are procedural models (blocking temporaries in clocked blocks, on
// purpose: they compute the next beat step by step); the monitors under test are
// lint-clean on their own.
/* verilator lint_off BLKSEQ */
/* verilator lint_off UNUSEDSIGNAL */

module axis_check_tb;

localparam DATA_W = 64;
// tuser bits of a chip input: SOF, zmode, b_front, a 4-bit tag
localparam TAG_W = 4;
localparam TU = 3 + TAG_W;
localparam WIDTH = 7;
localparam HEIGHT = 5;
// Cycles simulated, and when the mid-run reset and the faults happen.
localparam CYCLES = 6000;
localparam RESET_AT = 2500;
localparam FAULT_AT = 1200;
// FATAL parameter of the monitors (+fatal on the command line cannot set a
// parameter, so the script builds a second image with -DFATAL_MONITORS).
`ifdef FATAL_MONITORS
localparam FATAL = 1;
`else
localparam FATAL = 0;
`endif

reg clk = 1'b0;
reg rst = 1'b1;
always #5 clk = ~clk;

reg [8*16-1:0] fault;
reg [31:0] seed;
integer cycle = 0;

// Random streams: one xorshift32 per consumer (the sink, source a, source b), so
// the bench is the same under Icarus and Verilator and needs no $random(seed).
`include "tb/reliab/xorshift.vh" // path from the repository root, where every build runs
reg [31:0] rnd_sink = 32'h1234_5678, rnd_a = 32'h9abc_def1, rnd_b = 32'h0fed_cba9;

// ---- sink: random backpressure (and the reset_accept fault) ----
reg ready_reg = 1'b0;
wire rst_window = (cycle >= RESET_AT && cycle < RESET_AT + 6);

// ---- source a and b ----
reg              a_valid = 1'b0, b_valid = 1'b0;
reg [DATA_W-1:0] a_data = {DATA_W{1'b0}}, b_data = {DATA_W{1'b0}};
reg [TU-1:0]     a_user = {TU{1'b0}}, b_user = {TU{1'b0}};
reg              a_last = 1'b0, b_last = 1'b0;
integer          a_x = 0, a_y = 0, a_frame = 0, b_x = 0, b_y = 0, b_frame = 0;
reg              fault_done = 1'b0;

wire a_fire = (fault != "none") && !fault_done && cycle >= FAULT_AT;
// The sink joins a and b like a chip: a beat moves on both inputs at once, and
// none while in reset (but for the reset_accept fault).
wire a_ready = ready_reg && ((!rst && b_valid) || (fault == "reset_accept" && rst_window));
wire b_ready = ready_reg && !rst && a_valid;

initial begin
    if (!$value$plusargs("fault=%s", fault))
        fault = "none";
    if (!$value$plusargs("seed=%d", seed))
        seed = 32'd1;
    rnd_sink = rnd_sink ^ seed;
    rnd_a = rnd_a ^ (seed * 32'd3);
    rnd_b = rnd_b ^ (seed * 32'd7);
end

always @(posedge clk) begin
    cycle <= cycle + 1;
    // Reset twice: at start, and in the middle of a frame.
    rst <= (cycle < 4) || rst_window;
    rnd_sink <= xorshift(rnd_sink);
    ready_reg <= rnd_sink[1:0] != 2'b00;
    if (fault == "reset_accept" && rst_window)
        ready_reg <= 1'b1;
end

// One source; `which` = 0 for a, 1 for b (b only has the frame_len fault).
// Positions advance when a beat is loaded: (x, y) is the next beat to present.
task step_source;
    input              which;
    input              ready;
    input       [31:0] rnd;
    inout              valid;
    inout [DATA_W-1:0] data;
    inout [TU-1:0]     user;
    inout              last;
    inout integer      x;
    inout integer      y;
    inout integer      frame;
    integer            lines;
    begin
        lines = (which && fault == "frame_len" && frame == 3) ? HEIGHT + 1 : HEIGHT;
        if (!valid || ready) begin
            if (rnd[1:0] != 2'b00) begin
                valid = 1'b1;
                data = {rnd, x[7:0], y[7:0], frame[15:0]};
                if (x == 0 && y == 0)
                    user = {frame[TAG_W-1:0], rnd[9:8], 1'b1}; // tag, b_front, zmode, SOF
                else
                    user = {rnd[15:10], 1'b0};
                last = (x == WIDTH - 1);
                // Framing faults on source a, in its third frame.
                if (!which && a_fire && frame >= 2 && y == 1) begin
                    if (fault == "sof_midline" && x == 3) begin
                        user[0] = 1'b1;
                        fault_done = 1'b1;
                    end
                    if (fault == "ragged" && x == WIDTH - 2) begin
                        last = 1'b1;
                        x = WIDTH - 1; // the line ends here
                        fault_done = 1'b1;
                    end
                end
                x = x + 1;
                if (x == WIDTH) begin
                    x = 0;
                    y = y + 1;
                    if (y == lines) begin
                        y = 0;
                        frame = frame + 1;
                    end
                end
            end else begin
                valid = 1'b0;
            end
        end else if (!which && a_fire) begin
            // Stalled (valid && !ready): the handshake faults.
            if (fault == "drop_valid") begin valid = 1'b0; fault_done = 1'b1; end
            if (fault == "data_stall") begin data = ~data; fault_done = 1'b1; end
            if (fault == "user_stall") begin user[0] = ~user[0]; fault_done = 1'b1; end
            if (fault == "cfg_stall") begin user[1] = ~user[1]; fault_done = 1'b1; end
            if (fault == "last_stall") begin last = ~last; fault_done = 1'b1; end
`ifndef VERILATOR
            if (fault == "x_data") begin data[5] = 1'bx; fault_done = 1'b1; end
            if (fault == "x_valid") begin valid = 1'bx; fault_done = 1'b1; end
`endif
        end
    end
endtask

always @(posedge clk) begin
    rnd_a <= xorshift(rnd_a);
    rnd_b <= xorshift(rnd_b);
    if (rst && !(fault == "reset_accept" && rst_window)) begin
        a_valid <= 1'b0; b_valid <= 1'b0;
        a_x <= 0; a_y <= 0; b_x <= 0; b_y <= 0;
    end else begin : step
        reg              v, l;
        reg [TU-1:0]     u;
        reg [DATA_W-1:0] d;
        integer          x, y, f;
        v = a_valid; d = a_data; u = a_user; l = a_last; x = a_x; y = a_y; f = a_frame;
        if (fault == "reset_accept" && rst_window) begin
            v = 1'b1; // present a beat during reset: the sink accepts it
            fault_done = 1'b1;
        end else
            step_source(1'b0, a_ready, rnd_a, v, d, u, l, x, y, f);
        a_valid <= v; a_data <= d; a_user <= u; a_last <= l; a_x <= x; a_y <= y; a_frame <= f;
        v = b_valid; d = b_data; u = b_user; l = b_last; x = b_x; y = b_y; f = b_frame;
        if (!rst)
            step_source(1'b1, b_ready, rnd_b, v, d, u, l, x, y, f);
        b_valid <= v; b_data <= d; b_user <= u; b_last <= l; b_x <= x; b_y <= y; b_frame <= f;
    end
end

// ---- the monitors under test ----
wire        err_a, err_b, err_pair;
wire [31:0] viol_a, viol_b, beats_a, beats_b, frames_a, frames_b, lines_a, lines_b, compared;

sf_axis_check #(.DATA_W(DATA_W+TU-1), .FATAL(FATAL)) chk_a (
    .clk(clk), .rst(rst), .tdata({a_user[TU-1:1], a_data}), .tvalid(a_valid), .tready(a_ready),
    .tuser(a_user[0]), .tlast(a_last), .err(err_a), .violations(viol_a), .beats(beats_a),
    .frames(frames_a), .frame_lines(lines_a));
sf_axis_check #(.DATA_W(DATA_W+TU-1), .FATAL(FATAL)) chk_b (
    .clk(clk), .rst(rst), .tdata({b_user[TU-1:1], b_data}), .tvalid(b_valid), .tready(b_ready),
    .tuser(b_user[0]), .tlast(b_last), .err(err_b), .violations(viol_b), .beats(beats_b),
    .frames(frames_b), .frame_lines(lines_b));
sf_axis_pair_check #(.FATAL(FATAL)) chk_pair (
    .clk(clk), .rst(rst), .a_frames(frames_a), .a_lines(lines_a), .b_frames(frames_b),
    .b_lines(lines_b), .err(err_pair), .compared(compared));

always @(posedge clk)
    if (cycle == CYCLES) begin
        $display("RESULT fault=%0s err_a=%0d err_b=%0d err_pair=%0d beats_a=%0d frames_compared=%0d",
                 fault, err_a, err_b, err_pair, beats_a, compared);
        $finish;
    end

endmodule

`resetall
`default_nettype wire
