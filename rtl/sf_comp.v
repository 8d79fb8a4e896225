/*
 * sf_comp.v — the semiframe compositing chip: one node of the tree (docs/chip.md).
 *
 * Language: Verilog-2005.
 *
 * Joins one pixel from each child stream and emits their composite, 1 pixel per clock:
 *   volume mode: T = sf_mul(F.T, K.T);  C = sat(F.C + sf_mul(K.C, F.T)) per colour lane
 *   Z mode:      the input with the smaller Z passes all four lanes; a tie goes to F
 * where F is the input in front (b when cfg_b_front, else a) and K the one behind. The
 * arithmetic is sf_chip_pixel() of cmodel/sf_arith.h, bit for bit.
 *
 * Structure (why): every s_axis_*_tready is a flip-flop (sf_skid on each input; forced
 * low during reset) and the datapath is a free-running pipeline with no stall enable, so m_axis_tready fans out to
 * nothing but the output FIFO's read logic. Instead of stalling, the join only fires
 * while the output FIFO has room for everything already in flight (credit counter
 * occ_reg), so a stalled output can never overflow it. Clock rate therefore does not
 * depend on tree depth or on the width of the datapath.
 *
 *   s_axis_a -> sf_skid -+           +-> sf_mul x4 ---------+
 *                        +-> join -> S0                    +-> sat add -> out FIFO -> m_axis
 *   s_axis_b -> sf_skid -+  (credit) +-> Z compare -> P ---+   (OUT_DEPTH entries, read
 *                                                              into the output register)
 *
 * Frames carry their configuration (docs/chip.md, "Stream"): a start-of-frame beat's
 * tuser holds SOF, the frame's mode and front bit, its frame tag and PASS_W bits passed
 * on unread (a tree's frame header); the chip takes the configuration from input a's
 * SOF beat when it joins it, so back-to-back frames may each have their own, at full
 * rate. Framing: the join pairs a start of frame only with a start of frame of the
 * same tag, and otherwise resynchronises by dropping beats (after reset each input
 * drops beats until its first SOF; an input in mid-frame while the other is at a SOF
 * drops the rest of its frame; of two SOFs with different tags the older frame is
 * dropped). A resynchronisation sets stat_sync_err, a dropped beat stat_drop (both
 * sticky): nothing is swallowed silently, and a chip never hangs on a framing error.
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_comp #
(
    // Lane width in bits (8..24); a pixel is 4 lanes
    parameter W = 16,
    // 1 = correctly rounded sf_mul, 0 = truncating (x*y) >> W
    parameter ROUND = 1,
    // Adder-tree levels of sf_mul between pipeline registers (1 = one adder per stage)
    parameter MUL_LEVELS = 1,
    // Output FIFO depth in beats; 0 = the minimum that sustains 1 pixel per clock
    parameter OUT_DEPTH = 0,
    // 1 = sf_mul as plain x * y (hard multipliers, e.g. iCE40 UP5K); same latency, same bits
    parameter MUL_DSP = 0,
    // Frame tag bits in tuser (1..16): compared at the join, the older frame dropped on a mismatch
    parameter TAG_W = 4,
    // tuser bits above the tag passed from input a to the output unread (a tree's frame header)
    parameter PASS_W = 0
)
(
    input  wire           clk,
    input  wire           rst,

    // tuser: [0] start of frame; on a SOF beat [1] Z mode, [2] b in front,
    // [3 +: TAG_W] frame tag, [3+TAG_W +: PASS_W] passed on (docs/chip.md, "Ports")
    input  wire [4*W-1:0]          s_axis_a_tdata,
    input  wire                    s_axis_a_tvalid,
    output wire                    s_axis_a_tready,
    input  wire [3+TAG_W+PASS_W-1:0] s_axis_a_tuser,
    input  wire                    s_axis_a_tlast,

    input  wire [4*W-1:0]          s_axis_b_tdata,
    input  wire                    s_axis_b_tvalid,
    output wire                    s_axis_b_tready,
    input  wire [3+TAG_W+PASS_W-1:0] s_axis_b_tuser,
    input  wire                    s_axis_b_tlast,

    output wire [4*W-1:0]          m_axis_tdata,
    output wire                    m_axis_tvalid,
    input  wire                    m_axis_tready,
    output wire [3+TAG_W+PASS_W-1:0] m_axis_tuser,
    output wire                    m_axis_tlast,

    output wire                    stat_sat,
    output wire                    stat_sync_err,
    output wire                    stat_drop
);

// sf_mul's pipeline: ceil(log2 W / MUL_LEVELS) tree stages + 2 rounding stages
localparam MUL_NL = $clog2(W);
localparam MUL_LATENCY = (MUL_NL + MUL_LEVELS - 1) / MUL_LEVELS + 2;
// Pipeline registers from the join to the FIFO write: S0, sf_mul, the saturating add
localparam PIPE_STAGES = 1 + MUL_LATENCY + 1;
// Output FIFO: beats in flight when the join fires are PIPE_STAGES + FIFO + output
// register; full rate needs room for all of them plus the one being joined
localparam OUT_DEPTH_MIN = PIPE_STAGES + 2;
localparam OUT_DEPTH_EFF = OUT_DEPTH > 0 ? OUT_DEPTH : OUT_DEPTH_MIN;
localparam PTR_W = $clog2(OUT_DEPTH_EFF) > 0 ? $clog2(OUT_DEPTH_EFF) : 1;
// Credit: joined beats not yet handed out on m_axis (pipeline + FIFO + output reg)
localparam CAP = OUT_DEPTH_EFF + 1;
localparam OCC_W = $clog2(CAP + 1);
// Payload through the skids and the FIFO: tdata, with its sideband {tlast, tuser}
// stored beside it (machine words in a Verilated model: 64 bits at W=16, not 66)
localparam DW = 4 * W;
// Clocks from a beat accepted on both s_axis (skids empty, output never stalled) to the
// same pixel's beat valid on m_axis: skid 1, join->S0 1, pipeline PIPE_STAGES-1,
// FIFO write 1, FIFO->output register 1
// Not read inside the chip: it is its datasheet figure. Public so that Verilator
// harnesses read it from the model instead of repeating the formula.
/* verilator lint_off UNUSEDPARAM */
localparam LATENCY /*verilator public*/ = PIPE_STAGES + 3;
/* verilator lint_on UNUSEDPARAM */

// tuser of a beat, and a beat's whole sideband {tlast, tuser} through the skids, the
// pipeline and the FIFO
localparam TU = 3 + TAG_W + PASS_W;
localparam SW = TU + 1;

// ---------------------------------------------------------------- parameter checks
// An illegal parameter instantiates a module that does not exist, whose name says what
// is wrong: elaboration stops with it in Verilator, Icarus and Yosys alike.
generate
    if (W < 8 || W > 24) begin : g_bad_w
        sf_comp_parameter_W_must_be_8_to_24 u_bad();
    end
    if (ROUND != 0 && ROUND != 1) begin : g_bad_round
        sf_comp_parameter_ROUND_must_be_0_or_1 u_bad();
    end
    if (MUL_LEVELS < 1) begin : g_bad_mul_levels
        sf_comp_parameter_MUL_LEVELS_must_be_at_least_1 u_bad();
    end
    if (OUT_DEPTH < 0) begin : g_bad_out_depth
        sf_comp_parameter_OUT_DEPTH_must_be_0_or_more u_bad();
    end
    if (MUL_DSP != 0 && MUL_DSP != 1) begin : g_bad_mul_dsp
        sf_comp_parameter_MUL_DSP_must_be_0_or_1 u_bad();
    end
    if (TAG_W < 1 || TAG_W > 16) begin : g_bad_tag_w
        sf_comp_parameter_TAG_W_must_be_1_to_16 u_bad();
    end
    if (PASS_W < 0) begin : g_bad_pass_w
        sf_comp_parameter_PASS_W_must_be_0_or_more u_bad();
    end
endgenerate

// ---------------------------------------------------------------- input skids
wire [DW-1:0] a_data, b_data;
wire [SW-1:0] a_side, b_side;
wire          a_valid, b_valid;
wire          a_pop, b_pop;

sf_skid #(.DATA_WIDTH(DW), .SIDE_WIDTH(SW)) u_skid_a (
    .clk(clk), .rst(rst),
    .s_data(s_axis_a_tdata), .s_side({s_axis_a_tlast, s_axis_a_tuser}),
    .s_valid(s_axis_a_tvalid), .s_ready(s_axis_a_tready),
    .m_data(a_data), .m_side(a_side), .m_valid(a_valid), .m_ready(a_pop)
);

sf_skid #(.DATA_WIDTH(DW), .SIDE_WIDTH(SW)) u_skid_b (
    .clk(clk), .rst(rst),
    .s_data(s_axis_b_tdata), .s_side({s_axis_b_tlast, s_axis_b_tuser}),
    .s_valid(s_axis_b_tvalid), .s_ready(s_axis_b_tready),
    .m_data(b_data), .m_side(b_side), .m_valid(b_valid), .m_ready(b_pop)
);

// The heads' sideband from the skids' register copies (m_side), not through the entry
// mux: it decides the join and the F/K order, the chip's control paths.
wire             a_sof = a_side[0];
wire             b_sof = b_side[0];
wire             a_last = a_side[TU];
wire             b_last = b_side[TU];
wire [TAG_W-1:0] a_tag = a_side[3 +: TAG_W];
wire [TAG_W-1:0] b_tag = b_side[3 +: TAG_W];

// ---------------------------------------------------------------- join
// drop_*_reg: the input discards beats until its next start of frame (after reset, and
// after a resynchronisation that dropped its head).
reg drop_a_reg, drop_b_reg;
reg [OCC_W-1:0] occ_reg, occ_next;
reg cfg_zmode_reg, cfg_b_front_reg;
reg sync_err_reg, drop_seen_reg, sat_reg;

// credit == (occ_reg < CAP), kept as a register computed a cycle early, so that the
// compare is not in the join path. Its next value is chosen among three compares of
// occ_reg (same / one more / one less), so join_fire and the output handshake only
// drive the final select, not an increment followed by a compare.
reg credit_reg;
wire credit = credit_reg;
wire [31:0] occ_32 = {{(32-OCC_W){1'b0}}, occ_reg};
wire credit_same = occ_32 < CAP;
wire credit_inc = occ_32 + 1 < CAP;
wire credit_dec = occ_32 < CAP + 1;

// A head in its drop state that is no SOF is discarded.
wire a_skip = a_valid && drop_a_reg && !a_sof;
wire b_skip = b_valid && drop_b_reg && !b_sof;
// Both heads present and not being discarded: they pair, or one is dropped to realign.
wire heads = a_valid && b_valid && !a_skip && !b_skip;
wire tags_equal = a_tag == b_tag;
// Of two SOFs with different tags, a's frame is the newer when (a - b) mod 2^TAG_W is in
// [1, 2^(TAG_W-1)] (an equal split counts as a newer): the other, older, frame is dropped.
wire [TAG_W-1:0] tag_diff = a_tag - b_tag;
wire a_newer = {1'b0, tag_diff} <= (1 << (TAG_W - 1));
wire pair = heads && (a_sof == b_sof) && (!a_sof || tags_equal);
wire a_resync = heads && (a_sof ? (b_sof && !tags_equal && !a_newer) : b_sof);
wire b_resync = heads && (b_sof ? (a_sof && !tags_equal && a_newer) : a_sof);
wire join_fire = pair && credit;

assign a_pop = join_fire || a_skip || a_resync;
assign b_pop = join_fire || b_skip || b_resync;

// Configuration of this beat: a's SOF beat's own bits, else the captured frame's.
wire zmode_j = a_sof ? a_side[1] : cfg_zmode_reg;
wire b_front_j = a_sof ? a_side[2] : cfg_b_front_reg;

wire m_handshake = m_axis_tvalid && m_axis_tready;

always @* begin
    occ_next = occ_reg;
    if (join_fire && !m_handshake) begin
        occ_next = occ_reg + 1'b1;
    end else if (!join_fire && m_handshake) begin
        occ_next = occ_reg - 1'b1;
    end
end

// ---------------------------------------------------------------- S0: joined pair, F/K order
reg           v0_reg;
reg           z0_reg;
reg           take_k0_reg;
reg [SW-1:0]  side0_reg;
reg [4*W-1:0] f0_reg, k0_reg;

// Z mode: K wins only when strictly nearer (a tie goes to F). Compared here, on the
// skid outputs, rather than on f0/k0: the result is then a register when it selects
// the 4W-bit pass-through lanes (a carry chain followed by a 4W fan-out was the next
// critical path on iCE40 HX8K).
wire a_nearer = a_data[3*W +: W] < b_data[3*W +: W];
wire b_nearer = b_data[3*W +: W] < a_data[3*W +: W];

always @(posedge clk) begin
    v0_reg <= join_fire;
    z0_reg <= zmode_j;
    take_k0_reg <= zmode_j && (b_front_j ? a_nearer : b_nearer);
    side0_reg <= a_side;
    f0_reg <= b_front_j ? b_data : a_data;
    k0_reg <= b_front_j ? a_data : b_data;

    if (rst) begin
        v0_reg <= 1'b0;
    end
end

// ---------------------------------------------------------------- multipliers
// Colour: sf_mul(K.C, F.T); transparency: sf_mul(F.T, K.T) — the operand order of
// sf_over() in cmodel/sf_arith.h (the product is symmetric, the tree shape is not).
wire [W-1:0] f0_t = f0_reg[3*W +: W];
wire [W-1:0] k0_t = k0_reg[3*W +: W];
wire [4*W-1:0] mul_out;

genvar c;
generate
    for (c = 0; c < 3; c = c + 1) begin : g_cmul
        sf_mul #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS), .MUL_DSP(MUL_DSP)) u_mul (
            .clk(clk), .x(k0_reg[c*W +: W]), .y(f0_t), .m(mul_out[c*W +: W])
        );
    end
endgenerate

sf_mul #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS), .MUL_DSP(MUL_DSP)) u_tmul (
    .clk(clk), .x(f0_t), .y(k0_t), .m(mul_out[3*W +: W])
);

// ---------------------------------------------------------------- pass-through lanes P
// P carries what the last stage needs besides the products: in Z mode the winning
// pixel, in volume mode F (its colour lanes are the add's other operand), so one
// 4W-wide delay line serves both modes.

// The one-bit delay lines are vectors shifted as a whole (bit 1 = the stage after S0),
// one statement each in a Verilated model instead of one per stage and bit; the beats'
// sideband ({tlast, tuser}) travels beside the pixel in side_pipe.
reg [4*W-1:0] p_pipe [1:MUL_LATENCY];
reg [SW-1:0]  side_pipe [1:MUL_LATENCY];
reg [MUL_LATENCY:1] v_pipe;
reg [MUL_LATENCY:1] z_pipe;

integer i;
always @(posedge clk) begin
    p_pipe[1] <= take_k0_reg ? k0_reg : f0_reg;
    side_pipe[1] <= side0_reg;
    for (i = 2; i <= MUL_LATENCY; i = i + 1) begin
        p_pipe[i] <= p_pipe[i-1];
        side_pipe[i] <= side_pipe[i-1];
    end
    v_pipe <= {v_pipe[MUL_LATENCY-1:1], v0_reg};
    z_pipe <= {z_pipe[MUL_LATENCY-1:1], z0_reg};

    if (rst) begin
        v_pipe <= {MUL_LATENCY{1'b0}};
    end
end

// ---------------------------------------------------------------- last stage: saturating add
wire [4*W-1:0] p_end = p_pipe[MUL_LATENCY];
wire           z_end = z_pipe[MUL_LATENCY];
wire           v_end = v_pipe[MUL_LATENCY];

reg  [4*W-1:0] res;
reg  [2:0]     lane_sat;
reg  [W:0]     csum;
integer n;
always @* begin
    for (n = 0; n < 3; n = n + 1) begin
        csum = {1'b0, p_end[n*W +: W]} + {1'b0, mul_out[n*W +: W]};
        lane_sat[n] = csum[W];
        res[n*W +: W] = csum[W] ? {W{1'b1}} : csum[W-1:0];
    end
    res[3*W +: W] = mul_out[3*W +: W];
end

reg           vl_reg;
reg [DW-1:0]  out_data_reg;
reg [SW-1:0]  out_side_reg;
// Which lanes of the last beat clipped (volume mode, valid beats only). Registered
// first and ORed into the sticky flag a cycle later, so that the flag's enable is not
// at the end of the add's carry chain (the critical path on iCE40 HX8K otherwise).
reg [2:0]     sat_lanes_reg;

always @(posedge clk) begin
    vl_reg <= v_end;
    out_data_reg <= z_end ? p_end : res;
    out_side_reg <= side_pipe[MUL_LATENCY];
    sat_lanes_reg <= lane_sat & {3{v_end && !z_end}};
    // An OR, not an if: an unknown clip bit makes the flag unknown in simulation as it
    // would in gates (an if would silently keep the old value).
    sat_reg <= sat_reg | (|sat_lanes_reg);

    if (rst) begin
        vl_reg <= 1'b0;
        sat_lanes_reg <= 3'b000;
        sat_reg <= 1'b0;
    end
end

// ---------------------------------------------------------------- output FIFO + register
// Memory written from the last stage, read synchronously into the output register
// (maps onto block RAM where there is one). The credit counter guarantees a write
// never finds it full, so there is no write-side ready.
reg [DW-1:0]    mem_data [0:OUT_DEPTH_EFF-1];
reg [SW-1:0]    mem_side [0:OUT_DEPTH_EFF-1];
reg [PTR_W-1:0] wr_ptr_reg;
reg [PTR_W-1:0] rd_ptr_reg;
reg [PTR_W:0]   fifo_count_reg;
reg [DW-1:0]    m_data_reg;
reg [SW-1:0]    m_side_reg;
reg             m_valid_reg;

wire fifo_wr = vl_reg;
wire fifo_rd = (fifo_count_reg != 0) && (!m_valid_reg || m_axis_tready);

always @(posedge clk) begin
    if (fifo_wr) begin
        mem_data[wr_ptr_reg] <= out_data_reg;
        mem_side[wr_ptr_reg] <= out_side_reg;
    end
    if (fifo_rd) begin
        m_data_reg <= mem_data[rd_ptr_reg];
        m_side_reg <= mem_side[rd_ptr_reg];
    end
end

always @(posedge clk) begin
    if (fifo_wr) begin
        wr_ptr_reg <= ({{(32-PTR_W){1'b0}}, wr_ptr_reg} == OUT_DEPTH_EFF - 1) ? {PTR_W{1'b0}} : wr_ptr_reg + 1'b1;
    end
    if (fifo_rd) begin
        rd_ptr_reg <= ({{(32-PTR_W){1'b0}}, rd_ptr_reg} == OUT_DEPTH_EFF - 1) ? {PTR_W{1'b0}} : rd_ptr_reg + 1'b1;
    end
    if (fifo_wr && !fifo_rd) begin
        fifo_count_reg <= fifo_count_reg + 1'b1;
    end else if (!fifo_wr && fifo_rd) begin
        fifo_count_reg <= fifo_count_reg - 1'b1;
    end
    if (fifo_rd) begin
        m_valid_reg <= 1'b1;
    end else if (m_axis_tready) begin
        m_valid_reg <= 1'b0;
    end

    if (rst) begin
        wr_ptr_reg <= {PTR_W{1'b0}};
        rd_ptr_reg <= {PTR_W{1'b0}};
        fifo_count_reg <= {(PTR_W+1){1'b0}};
        m_valid_reg <= 1'b0;
    end
end

// ---------------------------------------------------------------- join control state
always @(posedge clk) begin
    occ_reg <= occ_next;
    if (join_fire && !m_handshake) begin
        credit_reg <= credit_inc;
    end else if (!join_fire && m_handshake) begin
        credit_reg <= credit_dec;
    end else begin
        credit_reg <= credit_same;
    end
    if (join_fire && a_sof) begin
        cfg_zmode_reg <= a_side[1];
        cfg_b_front_reg <= a_side[2];
    end
    // An input leaves its drop state when its SOF is joined, and enters it when a
    // resynchronisation drops its head.
    drop_a_reg <= (drop_a_reg || a_resync) && !join_fire;
    drop_b_reg <= (drop_b_reg || b_resync) && !join_fire;
    sync_err_reg <= sync_err_reg || a_resync || b_resync || (join_fire && a_last != b_last);
    drop_seen_reg <= drop_seen_reg || a_skip || b_skip || a_resync || b_resync;

    if (rst) begin
        occ_reg <= {OCC_W{1'b0}};
        credit_reg <= 1'b1;
        drop_a_reg <= 1'b1;
        drop_b_reg <= 1'b1;
        cfg_zmode_reg <= 1'b0;
        cfg_b_front_reg <= 1'b0;
        sync_err_reg <= 1'b0;
        drop_seen_reg <= 1'b0;
    end
end

assign m_axis_tdata = m_data_reg;
assign m_axis_tuser = m_side_reg[TU-1:0];
assign m_axis_tlast = m_side_reg[TU];
// Low while rst is high (AXI: "during reset, TVALID must be driven LOW"), also in
// the first reset cycle, before m_valid_reg has cleared (docs/reliability.md).
assign m_axis_tvalid = m_valid_reg && !rst;
assign stat_sat = sat_reg;
assign stat_sync_err = sync_err_reg;
assign stat_drop = drop_seen_reg;

endmodule

`default_nettype wire
