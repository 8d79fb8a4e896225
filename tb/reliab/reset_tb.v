/*
 * reset_tb.v — Icarus (four-state) bench: a reset in the middle of a frame, and
 * X/Z cleanliness of the chip after reset (Verilog-2005). docs/reliability.md.
 *
 * sf_comp_checked (the chip plus protocol monitors on every port) gets FRAMES frames
 * of random valid semiframes from two sources with random gaps, and random
 * backpressure on its output. Each frame's configuration travels in-band: a SOF beat's
 * tuser is {tag, b_front, zmode, 1} (the tag = frame number mod 2^TAG_W, the mode and
 * front bit from cfg.hex); the other beats carry other bits above tuser[0] (the
 * configuration inverted, another tag), which the chip passes on but must not read. While frame RESET_FRAME is half through (input and
 * output both mid-frame), rst is held for RESET_LEN cycles; the sources, being
 * upstream, neither see the reset nor restart: they finish the interrupted frame,
 * which the chip must drop, then send the rest. Checked:
 *   - every output beat before the reset equals the C model (vectors from
 *     tb/reliab/reset_vec.c), no beat is accepted or emitted during reset;
 *   - the first beat after the reset is frame RESET_FRAME+1's first pixel, with its
 *     SOF tuser (tag RESET_FRAME+1), and every later beat equals the C model (config of
 *     the new frames taken afresh from their SOF beats), tuser and tlast included,
 *     with no beat lost, duplicated or left over;
 *   - no X/Z on any checked output after reset (the monitors, $fatal on a report),
 *     stat_sat clear; stat_drop set exactly when an input was in mid-frame when the
 *     reset ended (the rest of its frame is dropped), stat_sync_err exactly when one
 *     was and the other was not (the other's SOF, now the older frame, is dropped).
 * Plusargs: +vec=DIR (the vector files), +seed=N (gaps and stalls), +expect_stale
 * (deliberately wrong expectation: the interrupted frame continues; the bench must
 * FAIL — tb/reliab/run_reset.sh checks that it does), +flip_drop (stat_drop expected
 * the other way: the flags check must FAIL). With -DXINJECT one input beat
 * of frame 3 carries X: the output monitor must report it (CHECK_FATAL=0 build).
 * Prints PASS/FAIL lines (tests/run_all.sh format).
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module reset_tb;

// Lane width and frame tag bits of the chip under test.
parameter W = 16;
parameter TAG_W = 4;
// Frame geometry and count (must match the reset_vec run that made the vectors).
parameter WIDTH = 8;
parameter HEIGHT = 4;
parameter FRAMES = 5;
// The frame interrupted by reset, after how many of its input beats, for how long.
parameter RESET_FRAME = 1;
parameter RESET_AFTER = 13;
parameter RESET_LEN = 5;

localparam P = WIDTH * HEIGHT;
localparam TU = 3 + TAG_W;
localparam N = P * FRAMES;
localparam TIMEOUT = 40 * N + 1000;
`ifdef XINJECT
localparam CHECK_FATAL = 0;
localparam X_AT = 3 * P + 5;
`else
localparam CHECK_FATAL = 1;
localparam X_AT = -1;
`endif

reg clk = 1'b0;
always #5 clk <= ~clk;
reg rst = 1'b1;

reg [4*W-1:0] a_mem [0:N-1];
reg [4*W-1:0] b_mem [0:N-1];
reg [4*W-1:0] exp_mem [0:N-1];
reg [1:0]     cfg_mem [0:FRAMES-1];

reg [1023:0] vec;
reg [1031:0] path;
reg [31:0]   seed;
reg          expect_stale, flip_drop;

// Random streams (gaps of a and b, the sink's stalls): xorshift32, one state each.
`include "tb/reliab/xorshift.vh" // path from the repository root, where every build runs
reg [31:0] rnd_a = 32'h2545_f491, rnd_b = 32'h9e37_79b9, rnd_m = 32'h7f4a_7c15;

initial begin
    if (!$value$plusargs("vec=%s", vec)) begin
        $display("FAIL reset-tb: no +vec=DIR given");
        $finish;
    end
    if (!$value$plusargs("seed=%d", seed))
        seed = 32'd1;
    expect_stale = $test$plusargs("expect_stale");
    flip_drop = $test$plusargs("flip_drop");
    rnd_a = rnd_a ^ seed;
    rnd_b = rnd_b ^ (seed * 32'd5);
    rnd_m = rnd_m ^ (seed * 32'd11);
    $sformat(path, "%0s/a.hex", vec);   $readmemh(path, a_mem);
    $sformat(path, "%0s/b.hex", vec);   $readmemh(path, b_mem);
    $sformat(path, "%0s/exp.hex", vec); $readmemh(path, exp_mem);
    $sformat(path, "%0s/cfg.hex", vec); $readmemh(path, cfg_mem);
end

// ---- sources: index of the beat on the bus; held while stalled ----
integer a_idx = 0, b_idx = 0;
reg     a_valid = 1'b0, b_valid = 1'b0;
wire    a_ready, b_ready;
wire [4*W-1:0] a_data = (a_idx == X_AT) ? {4*W{1'bx}} : a_mem[a_idx < N ? a_idx : 0];
wire [4*W-1:0] b_data = b_mem[b_idx < N ? b_idx : 0];
wire [TU-1:0] a_user = user_of(a_idx), b_user = user_of(b_idx);
wire    a_last = (a_idx % WIDTH) == WIDTH - 1, b_last = (b_idx % WIDTH) == WIDTH - 1;

// tuser of beat k (either input, and the output beat made from it): on a SOF
// {tag, b_front, zmode, 1}, else the frame's configuration inverted and another tag.
function [TU-1:0] user_of;
    input integer k;
    integer f;
    /* verilator lint_off UNUSEDSIGNAL */
    integer tag32; // the frame number mod 2^TAG_W: only its low TAG_W bits are read
    /* verilator lint_on UNUSEDSIGNAL */
    reg [1:0] cf;
    reg [TAG_W-1:0] tag;
    begin
        f = (k < N ? k : N - 1) / P;
        cf = cfg_mem[f];
        tag32 = f % (1 << TAG_W);
        tag = tag32[TAG_W-1:0];
        if (k % P == 0)
            user_of = {tag, cf[0], cf[1], 1'b1};
        else
            user_of = {tag + 3'd5, ~cf[0], ~cf[1], 1'b0};
    end
endfunction

always @(posedge clk) begin
    rnd_a <= xorshift(rnd_a);
    rnd_b <= xorshift(rnd_b);
    rnd_m <= xorshift(rnd_m);
    if (a_valid && a_ready) begin
        a_idx <= a_idx + 1;
        a_valid <= (a_idx + 1 < N) && rnd_a[1:0] != 2'b00;
    end else if (!a_valid)
        a_valid <= (a_idx < N) && rnd_a[1:0] != 2'b00;
    if (b_valid && b_ready) begin
        b_idx <= b_idx + 1;
        b_valid <= (b_idx + 1 < N) && rnd_b[1:0] != 2'b00;
    end else if (!b_valid)
        b_valid <= (b_idx < N) && rnd_b[1:0] != 2'b00;
end

// ---- sink ----
reg m_ready = 1'b0;
always @(posedge clk)
    m_ready <= rnd_m[2:0] != 3'b000;

// ---- the chip, with monitors on every port ----
wire [4*W-1:0] m_data;
wire [TU-1:0]  m_user;
wire           m_valid, m_last, stat_sat, stat_sync_err, stat_drop;

sf_comp_checked #(.W(W), .TAG_W(TAG_W), .CHECK_FATAL(CHECK_FATAL)) dut (
    .clk(clk), .rst(rst),
    .s_axis_a_tdata(a_data), .s_axis_a_tvalid(a_valid), .s_axis_a_tready(a_ready),
    .s_axis_a_tuser(a_user), .s_axis_a_tlast(a_last),
    .s_axis_b_tdata(b_data), .s_axis_b_tvalid(b_valid), .s_axis_b_tready(b_ready),
    .s_axis_b_tuser(b_user), .s_axis_b_tlast(b_last),
    .m_axis_tdata(m_data), .m_axis_tvalid(m_valid), .m_axis_tready(m_ready),
    .m_axis_tuser(m_user), .m_axis_tlast(m_last),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop));

// ---- reset schedule and output checking ----
integer cycle = 0, io = 0, rst_left = 0, beats = 0, mismatches = 0, before_reset = 0;
integer first_after = -1, finish_cycle = 0;
reg     reset_done = 1'b0, after_reset = 1'b0, first_seen = 1'b0, first_ok = 1'b0, finished = 1'b0;
// the inputs in mid-frame during the reset (sources do not move while rst is high)
reg     mid_a = 1'b0, mid_b = 1'b0;

always @(posedge clk) begin
    cycle <= cycle + 1;
    // Initial reset, then the mid-frame one.
    if (cycle < 4)
        rst <= 1'b1;
    else if (!reset_done && a_idx == RESET_FRAME * P + RESET_AFTER) begin
        rst <= 1'b1;
        reset_done <= 1'b1;
        rst_left <= RESET_LEN - 1;
    end else if (rst_left > 0)
        rst_left <= rst_left - 1;
    else
        rst <= 1'b0;

    if (rst && reset_done && !after_reset) begin
        // The interrupted frame is gone: next expected is the next frame's first pixel.
        after_reset <= 1'b1;
        before_reset <= io;
        mid_a <= (a_idx % P) != 0;
        mid_b <= (b_idx % P) != 0;
        if (!expect_stale)
            io <= (RESET_FRAME + 1) * P;
    end

    if (!rst && m_valid === 1'b1 && m_ready) begin
        beats <= beats + 1;
        if (after_reset && !first_seen) begin
            first_seen <= 1'b1;
            first_after <= io;
            first_ok <= (io == (RESET_FRAME + 1) * P) && m_user === user_of(io) && m_data === exp_mem[io];
        end
        if (io >= N) begin
            mismatches <= mismatches + 1;
            $display("reset_tb: cycle %0d: extra output beat after the last expected one", cycle);
        end else if (m_data !== exp_mem[io] || m_user !== user_of(io) || m_last !== ((io % WIDTH) == WIDTH - 1)) begin
            mismatches <= mismatches + 1;
            if (mismatches < 5)
                $display("reset_tb: cycle %0d: beat %0d (frame %0d pixel %0d): got %h user %h last %b, expected %h user %h",
                         cycle, io, io / P, io % P, m_data, m_user, m_last, exp_mem[io], user_of(io));
        end
        io <= io + 1;
    end

    // Done (or timed out): give any extra beat 20 cycles to show up, then judge.
    if (!finished && (io == N || cycle == TIMEOUT)) begin
        finished <= 1'b1;
        finish_cycle <= cycle + 20;
    end
    if (finished && cycle == finish_cycle) begin
        report;
        $finish;
    end
end

task report;
    begin
        if (first_seen && first_ok)
            $display("PASS reset-midframe-w%0d-first-pixel: after rst in frame %0d (output beat %0d of it, input beat %0d), the first output beat is frame %0d pixel 0 with its SOF tuser (tag %0d), equal to the C model",
                     W, RESET_FRAME, before_reset - RESET_FRAME * P, RESET_AFTER, RESET_FRAME + 1, RESET_FRAME + 1);
        else
            $display("FAIL reset-midframe-w%0d-first-pixel: first output beat after reset was expected beat %0d (want %0d, SOF tuser with tag %0d, model value)",
                     W, first_after, (RESET_FRAME + 1) * P, RESET_FRAME + 1);
        if (io == N && mismatches == 0)
            $display("PASS reset-midframe-w%0d-frames: %0d output beats equal the C model (frames 0..%0d, %0d beats of frame %0d before the reset), none lost, duplicated or extra",
                     W, beats, FRAMES - 1, before_reset - RESET_FRAME * P, RESET_FRAME);
        else
            $display("FAIL reset-midframe-w%0d-frames: %0d mismatched beats, reached expected beat %0d of %0d in %0d cycles",
                     W, mismatches, io, N, cycle);
        if (stat_sat === 1'b0 && stat_sync_err === (mid_a != mid_b) && stat_drop === ((mid_a || mid_b) ^ flip_drop))
            $display("PASS reset-midframe-w%0d-flags: stat_sat=0, stat_sync_err=%b stat_drop=%b, known, as the inputs' places at the reset say (a %0s, b %0s); no monitor reported an X/Z or protocol violation",
                     W, stat_sync_err, stat_drop, mid_a ? "mid-frame" : "at a SOF", mid_b ? "mid-frame" : "at a SOF");
        else
            $display("FAIL reset-midframe-w%0d-flags: stat_sat=%b stat_sync_err=%b stat_drop=%b (want 0 %b %b: a %0s, b %0s at the reset)",
                     W, stat_sat, stat_sync_err, stat_drop, mid_a != mid_b, (mid_a || mid_b) ^ flip_drop,
                     mid_a ? "mid-frame" : "at a SOF", mid_b ? "mid-frame" : "at a SOF");
    end
endtask

endmodule

`resetall
`default_nettype wire
