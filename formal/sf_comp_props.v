// sf_comp_props.v — arithmetic properties of the whole chip rtl/sf_comp.v for Yosys `sat`.
// Language: Verilog-2005. Run by formal/run_formal.sh.
//
// Stimulus: each input presents one pixel pair (a_c, b_c) and one front bit, chosen freely
// by the solver (free inputs captured during the reset) and then held for the whole run,
// every beat a one-pixel frame (SOF and tlast, the front bit and mode in its tuser, tag 0), so every output beat after the reset is the
// composite of that pair. With STALLS=1 the input valids and the output ready are free on
// every clock as well (any gap and backpressure pattern). The runner resets the chip in
// step 1 and proves `ok` at every step up to a bound past the first output beat.
//
// PROP (one per proof):
//   1 IDENTITY    volume, F fully transparent (T = 1.0, so a valid F has C = 0): the
//                 output is K exactly (C and T)
//   2 ABSORB      volume, F.T = 0: the output is F's colour, T = 0
//   3 INVARIANT   volume, both inputs valid (C <= 1.0-T per lane): the output is valid
//   4 NOSAT       volume, both inputs valid: stat_sat never rises
//   5 ZMIN        Z mode: the output is the pixel with the smaller Z, F on a tie
// where F is the input in front (b when the front bit is set) and K the one behind.
//
// BREAK injects a fault at the chip's ports to show each check can fail:
//   1 the chip is built with the other ROUND (a truncating multiply breaks IDENTITY)
//   2 the chip sees the front bit inverted in its SOF tuser (breaks ABSORB; in Z mode only the tie rule)
// (INVARIANT and NOSAT are broken by swapping in formal/mut/sf_mul_bad_round.v instead.)
`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_comp_props #(
    // lane width
    parameter W = 8,
    // rounding of the chip (the properties assume 1 except ZMIN)
    parameter ROUND = 1,
    // sf_mul adder-tree levels per pipeline stage
    parameter MUL_LEVELS = 1,
    // which property (see header)
    parameter PROP = 1,
    // 1 = free valids and ready (stalls), 0 = always valid and ready
    parameter STALLS = 0,
    // fault injection (see header)
    parameter BREAK = 0,
    // frame tag bits of the chip
    parameter TAG_W = 4
) (
    input  wire clk,
    input  wire rst,
    input  wire a_tvalid_free,
    input  wire b_tvalid_free,
    input  wire m_tready_free,
    input  wire [4*W-1:0] a_in,
    input  wire [4*W-1:0] b_in,
    input  wire b_front_in,
    output wire ok,
    output wire fired      // an output beat: the runner checks that one is reachable
);
    localparam [W-1:0] ONE = {W{1'b1}};

    // Free constants: loaded during the reset, held afterwards. (Not registers that merely
    // keep their initial value: Yosys opt_dff would fold those into constants.)
    reg [4*W-1:0] a_c, b_c;
    reg b_front_c;
    always @(posedge clk) begin
        if (rst) begin
            a_c <= a_in;
            b_c <= b_in;
            b_front_c <= b_front_in;
        end
    end

    wire a_tvalid = STALLS ? a_tvalid_free : 1'b1;
    wire b_tvalid = STALLS ? b_tvalid_free : 1'b1;
    wire m_tready = STALLS ? m_tready_free : 1'b1;

    // Every beat is a one-pixel frame: SOF, the frame's mode and front bit, tag 0.
    localparam TU = 3 + TAG_W;
    wire zmode = PROP == 5;
    wire front_seen = BREAK == 2 ? !b_front_c : b_front_c;
    wire [TU-1:0] sof_user = {{TAG_W{1'b0}}, front_seen, zmode, 1'b1};

    wire [4*W-1:0] m_tdata;
    wire [TU-1:0] m_tuser;
    wire m_tvalid, m_tlast, a_tready, b_tready, stat_sat, stat_sync_err, stat_drop;

    sf_comp #(
        .W(W),
        .ROUND(BREAK == 1 ? 1 - ROUND : ROUND),
        .MUL_LEVELS(MUL_LEVELS),
        .TAG_W(TAG_W)
    ) u_chip (
        .clk(clk), .rst(rst),
        .s_axis_a_tdata(a_c), .s_axis_a_tvalid(a_tvalid), .s_axis_a_tready(a_tready),
        .s_axis_a_tuser(sof_user), .s_axis_a_tlast(1'b1),
        .s_axis_b_tdata(b_c), .s_axis_b_tvalid(b_tvalid), .s_axis_b_tready(b_tready),
        .s_axis_b_tuser(sof_user), .s_axis_b_tlast(1'b1),
        .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(m_tready),
        .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
        .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop)
    );

    wire [4*W-1:0] f = b_front_c ? b_c : a_c;
    wire [4*W-1:0] k = b_front_c ? a_c : b_c;
    wire [W-1:0] f_t = f[3*W +: W];
    wire [W-1:0] k_t = k[3*W +: W];

    // C <= 1.0 - T on every colour lane (1.0 - T is ~T for W-bit unorm).
    function valid_px(input [4*W-1:0] p);
        begin
            valid_px = (p[0*W +: W] <= ~p[3*W +: W]) && (p[1*W +: W] <= ~p[3*W +: W]) &&
                       (p[2*W +: W] <= ~p[3*W +: W]);
        end
    endfunction

    wire inputs_valid = valid_px(f) && valid_px(k);
    wire p_identity = (f != {ONE, {(3*W){1'b0}}}) || (m_tdata == k);
    wire p_absorb = (f_t != {W{1'b0}}) || (m_tdata == {{W{1'b0}}, f[3*W-1:0]});
    wire p_invariant = !inputs_valid || valid_px(m_tdata);
    wire p_nosat = !inputs_valid || !stat_sat;
    wire p_zmin = m_tdata == ((k_t < f_t) ? k : f);

    // stat_sat is a status output, checked on every clock; the rest on every output beat.
    assign ok = (PROP == 4) ? p_nosat :
                !m_tvalid ||
                ((PROP == 1) ? p_identity : (PROP == 2) ? p_absorb : (PROP == 3) ? p_invariant : p_zmin);

    assign fired = m_tvalid && m_tready;

    // Unused here: handshake and framing outputs (formal/sf_comp_stream.v checks those).
    wire unused = &{1'b0, m_tuser, m_tlast, a_tready, b_tready, stat_sync_err, stat_drop};
endmodule

`resetall
`default_nettype wire
