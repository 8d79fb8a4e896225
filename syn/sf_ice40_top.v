// sf_ice40_top.v — pin-fitting wrapper around one sf_comp for iCE40 place and route.
// Language: Verilog-2005. Used only by the synthesis flow (syn/sf_synth.sh), never by
// simulation or the tree.
//
// Why: at W=16 (TAG_W=4, PASS_W=0) the chip has 8W+2TU+5 = 147 inputs and 4W+TU+6 = 77
// outputs, TU = 3+TAG_W+PASS_W tuser bits; the UP5K SG48 package
// has 39 I/Os. The wrapper feeds every chip input from one serial pin through a shift
// register and folds every chip output into a multiple-input signature register (MISR)
// whose last bit drives one pin. Nothing can be optimised away: each chip input is a
// distinct flip-flop that the tools cannot predict, and each chip output reaches a pin
// through the MISR.
//
// Why it does not distort the measurement: in the compositing tree each chip input is
// driven by the registered output of the chip below and each chip output feeds the
// registers of the chip above. Here, likewise, every input comes straight from a
// flip-flop (no logic) and every output goes through exactly one LUT (a 3-input XOR) into
// a flip-flop. So the register-to-register paths inside sf_comp are measured as they are
// in the tree, and the wrapper adds no path longer than one LUT. Its cost (one shift flop
// per chip input, one MISR flop and LUT per chip output) is reported separately in docs/synth.md; the
// chip's own LUT/DSP/FF counts come from synthesising sf_comp alone.
`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_ice40_top #(
    // lane width, passed to sf_comp
    parameter W = 16,
    // 1 = correctly rounded multiply, 0 = truncating; passed to sf_comp
    parameter ROUND = 1,
    // frame tag bits, passed to sf_comp
    parameter TAG_W = 4
) (
    input  wire clk,
    input  wire rst_pin,   // asynchronous board reset, synchronised below
    input  wire din,       // serial stimulus
    output wire dout       // serial signature
);

    localparam TU = 3 + TAG_W;
    // chip inputs: a and b tdata (8W), a/b tuser (2TU), a/b tvalid tlast (4), m_tready
    localparam NIN = 8 * W + 2 * TU + 5;
    // chip outputs: m tdata (4W), m tuser (TU), m tvalid tlast (2), s_a/s_b tready (2), three status flags
    localparam NOUT = 4 * W + TU + 7;
    localparam CTL = 8 * W + 2 * TU;

    // Two-flop reset synchroniser: the chip's reset is synchronous.
    reg [1:0] rst_sync_reg = 2'b11;
    always @(posedge clk) rst_sync_reg <= {rst_sync_reg[0], rst_pin};
    wire rst = rst_sync_reg[1];

    reg [NIN-1:0] in_sr_reg = {NIN{1'b0}};
    always @(posedge clk) in_sr_reg <= {in_sr_reg[NIN-2:0], din};

    wire [4*W-1:0] m_tdata;
    wire [TU-1:0] m_tuser;
    wire m_tvalid, m_tlast, a_tready, b_tready, stat_sat, stat_sync_err, stat_drop;

    sf_comp #(
        .W(W),
        .ROUND(ROUND),
        .TAG_W(TAG_W)
    ) u_chip (
        .clk(clk),
        .rst(rst),
        .s_axis_a_tdata(in_sr_reg[4*W-1:0]),
        .s_axis_a_tvalid(in_sr_reg[CTL]),
        .s_axis_a_tready(a_tready),
        .s_axis_a_tuser(in_sr_reg[8*W +: TU]),
        .s_axis_a_tlast(in_sr_reg[CTL+1]),
        .s_axis_b_tdata(in_sr_reg[8*W-1:4*W]),
        .s_axis_b_tvalid(in_sr_reg[CTL+2]),
        .s_axis_b_tready(b_tready),
        .s_axis_b_tuser(in_sr_reg[8*W+TU +: TU]),
        .s_axis_b_tlast(in_sr_reg[CTL+3]),
        .m_axis_tdata(m_tdata),
        .m_axis_tvalid(m_tvalid),
        .m_axis_tready(in_sr_reg[CTL+4]),
        .m_axis_tuser(m_tuser),
        .m_axis_tlast(m_tlast),
        .stat_sat(stat_sat),
        .stat_sync_err(stat_sync_err),
        .stat_drop(stat_drop)
    );

    wire [NOUT-1:0] outs = {stat_drop, stat_sync_err, stat_sat, b_tready, a_tready,
                            m_tlast, m_tuser, m_tvalid, m_tdata};

    // MISR: a rotating register that XORs in every chip output each cycle.
    reg [NOUT-1:0] misr_reg = {NOUT{1'b0}};
    always @(posedge clk) misr_reg <= {misr_reg[NOUT-2:0], misr_reg[NOUT-1]} ^ outs;

    assign dout = misr_reg[NOUT-1];

endmodule

`resetall
`default_nettype wire
