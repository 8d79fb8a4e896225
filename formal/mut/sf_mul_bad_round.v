// sf_mul_bad_round.v — a deliberately WRONG sf_mul, used only by formal/run_formal.sh to show
// that the INVARIANT and NOSAT proofs can fail. Language: Verilog-2005.
//
// Same ports, parameters and latency as rtl/sf_mul.v, but the rounding constant is 2^W
// instead of 2^(W-1) (a one-character slip): products round up by about half an LSB, so
// F.C + mul(K.C, F.T) + mul(F.T, K.T) can exceed 1.0 for valid inputs.
// It must be named sf_mul to replace the real one, hence the file-name waiver.
/* verilator lint_off DECLFILENAME */
`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_mul #(
    // lane width
    parameter W = 16,
    // 1 = rounded (wrongly, here), 0 = truncating
    parameter ROUND = 1,
    // adder-tree levels per stage of the real sf_mul: sets the same latency
    parameter MUL_LEVELS = 1,
    // accepted because sf_comp passes it; this mutant has one implementation only
    parameter MUL_DSP = 0
) (
    input  wire         clk,
    input  wire [W-1:0] x,
    input  wire [W-1:0] y,
    output wire [W-1:0] m
);
    localparam NL = $clog2(W);
    localparam LAT = (NL + MUL_LEVELS - 1) / MUL_LEVELS + 2;

    wire [2*W+1:0] t = x * y + (ROUND != 0 ? (1 << W) : 0);
    wire [2*W+1:0] r = ROUND != 0 ? (t + (t >> W)) >> W : t >> W;

    wire unused_r = &{1'b0, r[2*W+1:W], MUL_DSP != 0};

    reg [W-1:0] d [1:LAT];
    integer i;
    always @(posedge clk) begin
        d[1] <= r[W-1:0];
        for (i = 2; i <= LAT; i = i + 1) d[i] <= d[i-1];
    end
    assign m = d[LAT];
endmodule

// It must be named sf_mul to replace the real one, hence the file-name waiver.
/* verilator lint_off DECLFILENAME */
`resetall
`default_nettype wire
