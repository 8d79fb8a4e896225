// sf_over_lane_props.v — the C <= 1-T invariant of the volume operator on one lane, built
// from the chip's own multiplier rtl/sf_mul.v, for Yosys `sat` (formal/run_formal.sh).
// Language: Verilog-2005.
//
// The chip-level proof (formal/sf_comp_props.v, INVARIANT/NOSAT) unrolls the whole chip and
// is slow; this lemma proves the arithmetic heart of it on one colour lane:
//   F.C <= 1-F.T and K.C <= 1-K.T  ==>  F.C + sf_mul(K.C, F.T) <= 1 - sf_mul(F.T, K.T)
// (with the chip's operand order), i.e. the composite is valid again AND the colour add
// cannot saturate. As in sf_mul_props.v, sf_mul is a free-running pipeline and the operands
// are delayed beside it, so a proof at step MUL_LAT+1 from a free state is complete.
// The truncating ROUND=0 keeps the invariant too (it only rounds down), so the runner shows
// this proof can fail by swapping in formal/mut/sf_mul_bad_round.v for rtl/sf_mul.v.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_over_lane_props #(
    // lane width
    parameter W = 8,
    // rounding of the multiply
    parameter ROUND = 1,
    // sf_mul adder-tree levels per pipeline stage
    parameter MUL_LEVELS = 1
) (
    input  wire         clk,
    input  wire [W-1:0] fc,
    input  wire [W-1:0] ft,
    input  wire [W-1:0] kc,
    input  wire [W-1:0] kt,
    output wire         ok
);
    localparam NL = $clog2(W);
    localparam MUL_LAT = (NL + MUL_LEVELS - 1) / MUL_LEVELS + 2;

    wire [W-1:0] mc, mt;
    sf_mul #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS)) u_mc (.clk(clk), .x(kc), .y(ft), .m(mc));
    sf_mul #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS)) u_mt (.clk(clk), .x(ft), .y(kt), .m(mt));

    reg [4*W-1:0] d [1:MUL_LAT];
    integer i;
    always @(posedge clk) begin
        d[1] <= {fc, ft, kc, kt};
        for (i = 2; i <= MUL_LAT; i = i + 1) d[i] <= d[i-1];
    end
    wire [W-1:0] fc0 = d[MUL_LAT][3*W +: W];
    wire [W-1:0] ft0 = d[MUL_LAT][2*W +: W];
    wire [W-1:0] kc0 = d[MUL_LAT][1*W +: W];
    wire [W-1:0] kt0 = d[MUL_LAT][0*W +: W];

    wire inputs_valid = (fc0 <= ~ft0) && (kc0 <= ~kt0);
    wire [W:0] csum = {1'b0, fc0} + {1'b0, mc};
    assign ok = !inputs_valid || (csum <= {1'b0, ~mt});
endmodule

`resetall
`default_nettype wire
