/*
 * sf_mul.v — the chip's unorm multiply, pipelined (docs/chip.md, "Arithmetic: sf_mul").
 *
 * Language: Verilog-2005.
 *
 * Computes the same function as sf_mul() in cmodel/sf_arith.h, bit for bit:
 *   ROUND=1: t = x*y + 2^(W-1);  m = (t + (t >> W)) >> W   (= round(x*y / (2^W-1)))
 *   ROUND=0: m = (x*y) >> W                                 (truncating)
 *
 * Free-running pipeline (no enable, no valid, no reset): m is the result for the x, y
 * presented LATENCY clocks earlier. The caller carries valid beside it. Nothing here
 * stalls, so no enable fans out across the datapath.
 *
 * Why an explicit adder tree instead of `x * y`: iCE40 HX has no multipliers, and a
 * combinational W x W product followed by the two rounding adds is three carry chains
 * in series (about 60 MHz at W=16). Here the product is a binary tree of partial
 * products: level 0 is the W terms x & {W{y[j]}}, level l adds pairs of level l-1
 * terms, so term j of level l is x * y[j*2^l +: 2^l] (W + 2^l bits, exact widths, no
 * constant bits to trim). A register follows every MUL_LEVELS levels, so with
 * MUL_LEVELS=1 every pipeline stage is exactly one adder. The two rounding adds get a
 * stage each.
 *
 * MUL_DSP=1 replaces the tree by `x * y` and MUL_STAGES plain registers (same latency,
 * same result), so that synthesis for a device with multipliers can use them.
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_mul #
(
    // Lane width in bits (8..24)
    parameter W = 16,
    // 1 = correctly rounded unorm multiply, 0 = truncating (x*y) >> W
    parameter ROUND = 1,
    // Adder-tree levels between pipeline registers (1 = one adder per stage)
    parameter MUL_LEVELS = 1,
    // 1 = the product as a plain x * y followed by the same number of registers, for a
    // device with hard multipliers (iCE40 UP5K SB_MAC16 absorbs the first register)
    parameter MUL_DSP = 0
)
(
    input  wire         clk,
    input  wire [W-1:0] x,
    input  wire [W-1:0] y,
    output wire [W-1:0] m
);

// Adder-tree depth: y is padded with zeros to 2^NL bits
localparam NL = $clog2(W);
localparam NT = 1 << NL;
// Registered tree levels: ceil(NL / MUL_LEVELS)
localparam MUL_STAGES = (NL + MUL_LEVELS - 1) / MUL_LEVELS;
// Clocks from x, y to m: the tree stages plus the two rounding stages. Not read here:
// it documents the module; sf_comp derives the same number from the same formula
// (a hierarchical reference to it would not be a constant in Verilog-2005).
/* verilator lint_off UNUSEDPARAM */
localparam LATENCY = MUL_STAGES + 2;
/* verilator lint_on UNUSEDPARAM */

// An illegal parameter instantiates a module that does not exist, whose name says what
// is wrong: elaboration stops with it in Verilator, Icarus and Yosys alike.
generate
    if (W < 8 || W > 24) begin : g_bad_w
        sf_mul_parameter_W_must_be_8_to_24 u_bad();
    end
    if (MUL_LEVELS < 1) begin : g_bad_mul_levels
        sf_mul_parameter_MUL_LEVELS_must_be_at_least_1 u_bad();
    end
    if (ROUND != 0 && ROUND != 1) begin : g_bad_round
        sf_mul_parameter_ROUND_must_be_0_or_1 u_bad();
    end
    if (MUL_DSP != 0 && MUL_DSP != 1) begin : g_bad_mul_dsp
        sf_mul_parameter_MUL_DSP_must_be_0_or_1 u_bad();
    end
endgenerate

// The full product x*y, 2W bits, MUL_STAGES clocks after x, y.
wire [2*W-1:0] p;

genvar l, j, s;
generate
if (MUL_DSP != 0) begin : g_dsp
    // g_stage[s].q is the product s clocks after x, y.
    for (s = 1; s <= MUL_STAGES; s = s + 1) begin : g_stage
        reg [2*W-1:0] q;
        if (s == 1) begin : g_mul
            always @(posedge clk) begin
                q <= {{W{1'b0}}, x} * {{W{1'b0}}, y};
            end
        end else begin : g_delay
            always @(posedge clk) begin
                q <= g_stage[s-1].q;
            end
        end
    end
    assign p = g_stage[MUL_STAGES].q;
end else begin : g_tree
    // g_lvl[l].t[j].v holds x * y[j*2^l +: 2^l], W + 2^l bits.
    for (l = 0; l <= NL; l = l + 1) begin : g_lvl
        for (j = 0; j < (NT >> l); j = j + 1) begin : t
            wire [W+(1<<l)-1:0] v;
            if (l == 0) begin : g_pp
                // Partial product; bits of y above W-1 are the zero padding.
                if (j < W) begin : g_bit
                    assign v = {1'b0, x & {W{y[j]}}};
                end else begin : g_pad
                    assign v = {(W+1){1'b0}};
                end
            end else begin : g_add
                // lo + (hi << 2^(l-1)); both zero-extended to the exact result width.
                wire [W+(1<<l)-1:0] sum =
                    {{(1<<(l-1)){1'b0}}, g_lvl[l-1].t[2*j].v} +
                    {g_lvl[l-1].t[2*j+1].v, {(1<<(l-1)){1'b0}}};
                if ((l % MUL_LEVELS) == 0 || l == NL) begin : g_reg
                    reg [W+(1<<l)-1:0] q;
                    always @(posedge clk) begin
                        q <= sum;
                    end
                    assign v = q;
                end else begin : g_comb
                    assign v = sum;
                end
            end
        end
    end
    // The tree's top bits above 2W-1 are always zero (y's padding bits are zero).
    wire [W+NT-1:0] p_full = g_lvl[NL].t[0].v;
    assign p = p_full[2*W-1:0];
    if (NT > W) begin : g_unused_pad
        wire unused_pad = &{1'b0, p_full[W+NT-1:2*W]};
    end
end
endgenerate

// Rounding stage 1: t = p + 2^(W-1)   (ROUND=0: t = p)
reg [2*W:0] t_reg;
// Rounding stage 2: m = (t + (t >> W)) >> W   (ROUND=0: m = t >> W)
reg [W-1:0] m_reg;

wire [2*W:0] t_next = {1'b0, p} + (ROUND != 0 ? {{(W+1){1'b0}}, 1'b1, {(W-1){1'b0}}} : {(2*W+1){1'b0}});
wire [2*W:0] r_sum = t_reg + {{W{1'b0}}, t_reg[2*W:W]};

always @(posedge clk) begin
    t_reg <= t_next;
    m_reg <= ROUND != 0 ? r_sum[2*W-1:W] : t_reg[2*W-1:W];
end

assign m = m_reg;

// Unused: the low half of the rounding sum, and its carry-out (provably zero:
// round(x*y / (2^W-1)) <= 2^W-1).
wire unused_sum = &{1'b0, r_sum[2*W], r_sum[W-1:0]};

endmodule

`default_nettype wire
