/*
 * sf_skid.v — two-entry input buffer with a registered s_ready (docs/chip.md, "Stream").
 *
 * Language: Verilog-2005.
 *
 * Cuts every combinational path through a stream handshake: s_ready and m_valid are
 * flip-flops, yet a beat can pass every clock (the second entry absorbs the beat that
 * arrives in the cycle the consumer stops taking). Its ports behave exactly like the
 * SKID mode of alexforencich/verilog-axis axis_register.v
 *   s_ready_next = m_ready || (!temp_valid && (!m_valid || !s_valid))
 * (equivalently: ready next cycle unless both entries will be full), but it is built
 * as a two-entry FIFO with pointers instead of an output register plus a temp
 * register: the consumer's m_ready then only moves the read pointer and the counters,
 * instead of being the enable of DATA_WIDTH output flip-flops. That wide, late enable
 * (join -> pop -> 66 enables, far apart) was the chip's critical path on iCE40 HX8K.
 * The price is one 2:1 mux (select = a flip-flop) after the entries on m_data.
 *
 * The sideband (tuser, tlast) is stored beside the payload, not in it: m_data is then
 * exactly the payload (a 64-bit word for W=16, not a 66-bit one), which keeps the
 * Verilated model in machine words (docs/tree.md, "Performance").
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_skid #
(
    // Width of the payload (tdata) in bits
    parameter DATA_WIDTH = 64,
    // Width of the sideband (tuser, tlast): the consumer decides with these bits, so the
    // head entry's are presented from a register copy (m_side), not through the entry mux
    parameter SIDE_WIDTH = 2
)
(
    input  wire                  clk,
    input  wire                  rst,

    input  wire [DATA_WIDTH-1:0] s_data,
    input  wire [SIDE_WIDTH-1:0] s_side,
    input  wire                  s_valid,
    output wire                  s_ready,

    output wire [DATA_WIDTH-1:0] m_data,
    output wire [SIDE_WIDTH-1:0] m_side,   // the head entry's s_side, from a register
    output wire                  m_valid,
    input  wire                  m_ready
);

reg [DATA_WIDTH-1:0] mem0_reg, mem1_reg;
reg [SIDE_WIDTH-1:0] side0_reg, side1_reg;
reg                  wr_ptr_reg;
reg                  rd_ptr_reg;
reg [1:0]            count_reg;
reg                  s_ready_reg;
reg                  m_valid_reg;
reg [SIDE_WIDTH-1:0] side_reg;

wire push = s_valid && s_ready_reg;
wire pop = m_ready && m_valid_reg;

reg [1:0] count_next;
always @* begin
    count_next = count_reg;
    if (push && !pop) begin
        count_next = count_reg + 2'd1;
    end else if (pop && !push) begin
        count_next = count_reg - 2'd1;
    end
end

always @(posedge clk) begin
    // Datapath: written only by push (an input-side signal), no reset.
    if (push && !wr_ptr_reg) begin
        mem0_reg <= s_data;
        side0_reg <= s_side;
    end
    if (push && wr_ptr_reg) begin
        mem1_reg <= s_data;
        side1_reg <= s_side;
    end
end

// The head's side bits after this edge: the input beat if it lands in an empty buffer
// (or replaces the only entry as it leaves), the other entry if the head leaves a full
// buffer (no push then: s_ready_reg is low when both entries are full), else unchanged.
wire [SIDE_WIDTH-1:0] other_side = rd_ptr_reg ? side0_reg : side1_reg;
always @(posedge clk) begin
    if (count_reg == 2'd0 || (pop && count_reg == 2'd1)) begin
        side_reg <= s_side;
    end else if (pop) begin
        side_reg <= other_side;
    end
end

always @(posedge clk) begin
    if (push) begin
        wr_ptr_reg <= !wr_ptr_reg;
    end
    if (pop) begin
        rd_ptr_reg <= !rd_ptr_reg;
    end
    count_reg <= count_next;
    s_ready_reg <= count_next != 2'd2;
    m_valid_reg <= count_next != 2'd0;

    if (rst) begin
        wr_ptr_reg <= 1'b0;
        rd_ptr_reg <= 1'b0;
        count_reg <= 2'd0;
        s_ready_reg <= 1'b0;
        m_valid_reg <= 1'b0;
    end
end

// Not ready while rst is high, including the first reset cycle, when s_ready_reg
// still holds its pre-reset value: a beat taken at that edge would be discarded,
// and if it was a start of frame the whole next frame with it (a source that is not
// itself reset keeps going). Found by tb/reliab/reset_tb.v (docs/reliability.md).
assign s_ready = s_ready_reg && !rst;
assign m_data = rd_ptr_reg ? mem1_reg : mem0_reg;
assign m_side = side_reg;
assign m_valid = m_valid_reg;

endmodule

`default_nettype wire
