/*
 * chip_top.v — Verilator top for the chip bench: NINST chips side by side, each
 * sf_comp_checked (the chip with AXI4-Stream protocol monitors on its three ports and
 * the pair check, rtl/sf_comp_checked.v), or plain sf_comp with CHIP_TOP_PLAIN defined
 * (the bench-chip build, which times the chip alone).
 *
 * Language: Verilog-2005.
 *
 * One Verilator build covers every configuration the bench checks (one build instead
 * of thirteen keeps `make test-chip` inside its time budget). Instance i owns a 96-bit
 * slot of each tdata bus (lanes at its own W, packed R,G,B,A from the slot's bit 0), a
 * 16-bit slot of each tuser bus (its 3 + TAG_W + PASS_W bits from the slot's bit 0) and
 * bit i of every 1-bit bus. Instance i is row FIRST+i of the table. The instance table
 * lives here only: the bench reads each instance's parameters back from the info_*
 * outputs instead of repeating them.
 *
 * Monitors: non-fatal (CHECK_FATAL=0), framing checked (CHECK_FRAME=1). A violation
 * prints its "sf_axis_check: chip_top.g_inst[i].dut.chk_a: cycle N ..." line and sets
 * the monitor's sticky err (from time 0, not cleared by rst), which mon_err_a/b/m/ab
 * bring out (bit i = instance i) for the bench to turn into a FAIL line.
 *
 *   i   W   ROUND MUL_LEVELS OUT_DEPTH TAG_W PASS_W  why (MUL_DSP = 0 unless noted)
 *   0   8   0     1          0 (min)   4     0       every W x ROUND
 *   1   8   1     1          0         4     0
 *   2  12   0     1          0         4     5       tuser bits passed on (a tree's header)
 *   3  12   1     1          0         4     5
 *   4  16   0     1          0         4     0
 *   5  16   1     1          0         4     0
 *   6  24   0     1          0         4     0
 *   7  24   1     1          0         4     0
 *   8  16   1     2          0         4     0       coarser multiplier pipeline
 *   9  16   1     4          3         4     0       output FIFO below full-rate depth (credit throttles)
 *  10  16   1     1          0         4     0       MUL_DSP=1: sf_mul as x * y (hard-multiplier form)
 *  11  24   0     2          0         2     0       MUL_DSP=1; a 2-bit tag
 *  12   8   1     3          1         1     0       one-entry output FIFO (slowest legal credit loop); a parity tag
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module chip_top #
(
    // Number of chip instances
    parameter NINST = 13,
    // Table row of instance 0 (the benchmark build takes a single row: NINST=1, FIRST=5)
    parameter FIRST = 0,
    // tdata slot width per instance (4 lanes at the largest W)
    parameter SLOT = 96,
    // tuser slot width per instance (3 + TAG_W + PASS_W bits at the most)
    parameter USLOT = 16
)
(
    input  wire                clk,
    input  wire [NINST-1:0]    rst,

    input  wire [NINST*SLOT-1:0] a_tdata,
    input  wire [NINST-1:0]    a_tvalid,
    output wire [NINST-1:0]    a_tready,
    input  wire [NINST*USLOT-1:0] a_tuser,
    input  wire [NINST-1:0]    a_tlast,

    input  wire [NINST*SLOT-1:0] b_tdata,
    input  wire [NINST-1:0]    b_tvalid,
    output wire [NINST-1:0]    b_tready,
    input  wire [NINST*USLOT-1:0] b_tuser,
    input  wire [NINST-1:0]    b_tlast,

    output wire [NINST*SLOT-1:0] m_tdata,
    output wire [NINST-1:0]    m_tvalid,
    input  wire [NINST-1:0]    m_tready,
    output wire [NINST*USLOT-1:0] m_tuser,
    output wire [NINST-1:0]    m_tlast,

    output wire [NINST-1:0]    stat_sat,
    output wire [NINST-1:0]    stat_sync_err,
    output wire [NINST-1:0]    stat_drop,

    // Protocol monitors fired (sticky from time 0; all 0 under CHIP_TOP_PLAIN):
    // on input a, input b, the output, and the pair check (EOL count per frame, a vs b)
    output wire [NINST-1:0]    mon_err_a,
    output wire [NINST-1:0]    mon_err_b,
    output wire [NINST-1:0]    mon_err_m,
    output wire [NINST-1:0]    mon_err_ab,

    // Instance parameters, 32 bits each, read by the bench
    output wire [NINST*32-1:0] info_w,
    output wire [NINST*32-1:0] info_round,
    output wire [NINST*32-1:0] info_mul_levels,
    output wire [NINST*32-1:0] info_out_depth,
    output wire [NINST*32-1:0] info_mul_dsp,
    output wire [NINST*32-1:0] info_tag_w,
    output wire [NINST*32-1:0] info_pass_w
);

// The instance table (see the header comment).
function integer p_w;
    input integer i;
    p_w = (i < 2 || i == 12) ? 8 : (i < 4) ? 12 : (i < 6 || i == 8 || i == 9 || i == 10) ? 16 : 24;
endfunction
function integer p_round;
    input integer i;
    p_round = (i < 8) ? (i % 2) : (i == 11) ? 0 : 1;
endfunction
function integer p_mul_levels;
    input integer i;
    p_mul_levels = (i == 8 || i == 11) ? 2 : (i == 9) ? 4 : (i == 12) ? 3 : 1;
endfunction
function integer p_mul_dsp;
    input integer i;
    p_mul_dsp = (i == 10 || i == 11) ? 1 : 0;
endfunction
function integer p_out_depth;
    input integer i;
    p_out_depth = (i == 9) ? 3 : (i == 12) ? 1 : 0;
endfunction
function integer p_tag_w;
    input integer i;
    p_tag_w = (i == 11) ? 2 : (i == 12) ? 1 : 4;
endfunction
function integer p_pass_w;
    input integer i;
    p_pass_w = (i == 2 || i == 3) ? 5 : 0;
endfunction

genvar i;
generate
    for (i = 0; i < NINST; i = i + 1) begin : g_inst
        localparam R = FIRST + i;
        localparam WI = p_w(R);
        localparam TU = 3 + p_tag_w(R) + p_pass_w(R);

`ifdef CHIP_TOP_PLAIN
        sf_comp #(
`else
        sf_comp_checked #(
            .CHECK_FATAL(0),
            .CHECK_FRAME(1),
`endif
            .W(WI),
            .ROUND(p_round(R)),
            .MUL_LEVELS(p_mul_levels(R)),
            .OUT_DEPTH(p_out_depth(R)),
            .MUL_DSP(p_mul_dsp(R)),
            .TAG_W(p_tag_w(R)),
            .PASS_W(p_pass_w(R))
        ) dut (
            .clk(clk), .rst(rst[i]),
            .s_axis_a_tdata(a_tdata[i*SLOT +: 4*WI]), .s_axis_a_tvalid(a_tvalid[i]),
            .s_axis_a_tready(a_tready[i]), .s_axis_a_tuser(a_tuser[i*USLOT +: TU]), .s_axis_a_tlast(a_tlast[i]),
            .s_axis_b_tdata(b_tdata[i*SLOT +: 4*WI]), .s_axis_b_tvalid(b_tvalid[i]),
            .s_axis_b_tready(b_tready[i]), .s_axis_b_tuser(b_tuser[i*USLOT +: TU]), .s_axis_b_tlast(b_tlast[i]),
            .m_axis_tdata(m_tdata[i*SLOT +: 4*WI]), .m_axis_tvalid(m_tvalid[i]),
            .m_axis_tready(m_tready[i]), .m_axis_tuser(m_tuser[i*USLOT +: TU]), .m_axis_tlast(m_tlast[i]),
            .stat_sat(stat_sat[i]), .stat_sync_err(stat_sync_err[i]), .stat_drop(stat_drop[i])
        );

`ifdef CHIP_TOP_PLAIN
        assign mon_err_a[i] = 1'b0;
        assign mon_err_b[i] = 1'b0;
        assign mon_err_m[i] = 1'b0;
        assign mon_err_ab[i] = 1'b0;
`else
        // The monitors' sticky err, by hierarchical reference: sf_comp_checked keeps
        // exactly sf_comp's ports (so that it can replace sf_comp in any netlist) and
        // has none for them. Instance names as in rtl/sf_comp_checked.v.
        assign mon_err_a[i] = dut.chk_a.err;
        assign mon_err_b[i] = dut.chk_b.err;
        assign mon_err_m[i] = dut.chk_m.err;
        assign mon_err_ab[i] = dut.g_pair.chk_ab.err;
`endif

        if (TU < USLOT) begin : g_upad
            assign m_tuser[i*USLOT+TU +: USLOT-TU] = {(USLOT-TU){1'b0}};
            // tuser slot bits above the instance's tuser are not connected (the bench drives zeros).
            wire unused_upad = &{1'b0, a_tuser[i*USLOT+TU +: USLOT-TU], b_tuser[i*USLOT+TU +: USLOT-TU]};
        end

        if (4*WI < SLOT) begin : g_pad
            assign m_tdata[i*SLOT+4*WI +: SLOT-4*WI] = {(SLOT-4*WI){1'b0}};
            // Slot bits above 4W of the inputs are not connected (the bench drives zeros).
            wire unused_pad = &{1'b0, a_tdata[i*SLOT+4*WI +: SLOT-4*WI],
                                b_tdata[i*SLOT+4*WI +: SLOT-4*WI]};
        end

        assign info_w[i*32 +: 32] = p_w(R);
        assign info_round[i*32 +: 32] = p_round(R);
        assign info_mul_levels[i*32 +: 32] = p_mul_levels(R);
        assign info_out_depth[i*32 +: 32] = p_out_depth(R);
        assign info_mul_dsp[i*32 +: 32] = p_mul_dsp(R);
        assign info_tag_w[i*32 +: 32] = p_tag_w(R);
        assign info_pass_w[i*32 +: 32] = p_pass_w(R);
    end
endgenerate

endmodule

`default_nettype wire
