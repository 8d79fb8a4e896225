// sf_mul_props.v — properties of rtl/sf_mul.v for Yosys `sat` (formal/run_formal.sh).
// Language: Verilog-2005.
//
// sf_mul is a free-running pipeline of MUL_LAT clocks with no enable: m at step MUL_LAT+1
// depends only on x, y at step 1. The wrapper delays x, y by the same number of registers,
// so at step MUL_LAT+1 `ok` compares m with the operands it was computed from. `sat` starts
// from an arbitrary state (no reset, free initial values), so a proof over MUL_LAT+1 steps
// holds at every clock of every run, not only after a reset: it is a complete proof.
//
// PROP selects the property (one per proof, so each one can be shown to fail alone):
//   1 EXACT  ROUND=1: m is x*y/(2^W-1) correctly rounded, |2xy - 2m(2^W-1)| < 2^W-1 (no
//            ties exist: 2^W-1 is odd), an integer statement independent of the chip's
//            (t + (t >> W)) >> W formula. ROUND=0: m = floor(x*y / 2^W).
//   2 ONE    mul(x, 1.0) = x and mul(1.0, y) = y
//   3 ZERO   mul(x, 0) = 0 and mul(0, y) = 0
// ONE holds only for ROUND=1 (truncation gives mul(x, 1.0) = x-1 for x > 0).
// BREAK=1 makes the proof fail on purpose, to show that the check can fail: EXACT and ONE
// check an sf_mul built with the other rounding (a truncating multiplier against the
// rounding spec, or the reverse); ZERO pins the operand to 1 instead of 0.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_mul_props #(
    // lane width
    parameter W = 8,
    // rounding of the multiply under test
    parameter ROUND = 1,
    // sf_mul adder-tree levels per pipeline stage
    parameter MUL_LEVELS = 1,
    // 1 = sf_mul's hard-multiplier build (x*y and plain registers) instead of the adder tree
    parameter MUL_DSP = 0,
    // which property (see header)
    parameter PROP = 1,
    // 1 = deliberately wrong check
    parameter BREAK = 0
) (
    input  wire         clk,
    input  wire [W-1:0] x,
    input  wire [W-1:0] y,
    output wire         ok
);
    // same formula as sf_mul's (documented there as its LATENCY)
    localparam NL = $clog2(W);
    localparam MUL_LAT = (NL + MUL_LEVELS - 1) / MUL_LEVELS + 2;
    localparam [W-1:0] ONE = {W{1'b1}};
    localparam [W-1:0] ZERO_PIN = (BREAK && PROP == 3) ? {{(W-1){1'b0}}, 1'b1} : {W{1'b0}};
    // the rounding of the multiplier under test (the other one when breaking EXACT or ONE)
    localparam DUT_ROUND = (BREAK && PROP != 3) ? 1 - ROUND : ROUND;

    // EXACT multiplies x by y; ONE and ZERO pin the other operand of each instance.
    wire [W-1:0] k = (PROP == 2) ? ONE : ZERO_PIN;
    wire [W-1:0] m_x, m_y;

    sf_mul #(.W(W), .ROUND(DUT_ROUND), .MUL_LEVELS(MUL_LEVELS), .MUL_DSP(MUL_DSP)) u_mx (
        .clk(clk), .x(x), .y(PROP == 1 ? y : k), .m(m_x));
    sf_mul #(.W(W), .ROUND(DUT_ROUND), .MUL_LEVELS(MUL_LEVELS), .MUL_DSP(MUL_DSP)) u_my (
        .clk(clk), .x(k), .y(y), .m(m_y));

    // The operands delayed by the multiplier's latency.
    reg [W-1:0] xd [1:MUL_LAT];
    reg [W-1:0] yd [1:MUL_LAT];
    integer i;
    always @(posedge clk) begin
        xd[1] <= x;
        yd[1] <= y;
        for (i = 2; i <= MUL_LAT; i = i + 1) begin
            xd[i] <= xd[i-1];
            yd[i] <= yd[i-1];
        end
    end
    wire [W-1:0] x0 = xd[MUL_LAT];
    wire [W-1:0] y0 = yd[MUL_LAT];

    // EXACT, in 2W+3 bits: 2*x*y against 2*m*(2^W-1) +- (2^W-1).
    wire [2*W+2:0] lhs = {x0, 1'b0} * y0;
    // 2m(2^W-1) as a shift and a subtraction: the spec needs only one true multiplier
    wire [2*W+2:0] mm = ({{(W+2){1'b0}}, m_x, 1'b0} << W) - {{(W+2){1'b0}}, m_x, 1'b0};
    wire [2*W+2:0] one_w = {{(W+3){1'b0}}, ONE};
    wire exact_round = (lhs < mm + one_w) && (mm < lhs + one_w);
    wire [2*W-1:0] prod = x0 * y0;
    wire exact_trunc = m_x == prod[2*W-1:W];
    wire unused_prod = &{1'b0, prod[W-1:0]};
    wire p_exact = ROUND ? exact_round : exact_trunc;

    wire p_one = (m_x == x0) && (m_y == y0);
    wire p_zero = (m_x == {W{1'b0}}) && (m_y == {W{1'b0}});

    assign ok = (PROP == 1) ? p_exact : (PROP == 2) ? p_one : p_zero;
endmodule

`resetall
`default_nettype wire
