/*
 * sf_skid.v — two-entry skid buffer with a registered s_ready (docs/chip.md, "Stream").
 *
 * Language: Verilog-2005.
 *
 * Cuts every combinational path through a stream handshake: s_ready is a flip-flop and
 * m_valid/m_data come straight from flip-flops, yet a beat can pass every clock (the
 * second entry absorbs the beat that arrives in the cycle the consumer stops taking).
 * Same scheme as the SKID mode of alexforencich/verilog-axis axis_register.v:
 *   s_ready_next = m_ready || (!temp_valid && (!m_valid || !s_valid))
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module sf_skid #
(
    // Width of the payload (tdata + sideband) in bits
    parameter DATA_WIDTH = 66
)
(
    input  wire                  clk,
    input  wire                  rst,

    input  wire [DATA_WIDTH-1:0] s_data,
    input  wire                  s_valid,
    output wire                  s_ready,

    output wire [DATA_WIDTH-1:0] m_data,
    output wire                  m_valid,
    input  wire                  m_ready
);

reg                  s_ready_reg = 1'b0;
reg [DATA_WIDTH-1:0] m_data_reg;
reg                  m_valid_reg = 1'b0, m_valid_next;
reg [DATA_WIDTH-1:0] temp_data_reg;
reg                  temp_valid_reg = 1'b0, temp_valid_next;

reg store_input_to_output;
reg store_temp_to_output;

// Ready next cycle if the output drains, or nothing would be left stranded in temp.
wire s_ready_early = m_ready || (!temp_valid_reg && (!m_valid_reg || !s_valid));

always @* begin
    m_valid_next = m_valid_reg;
    temp_valid_next = temp_valid_reg;
    store_input_to_output = 1'b0;
    store_temp_to_output = 1'b0;

    if (s_ready_reg) begin
        if (m_ready || !m_valid_reg) begin
            // Output free (or freeing): input goes straight to it.
            m_valid_next = s_valid;
            store_input_to_output = 1'b1;
        end else begin
            // Output held: park the input in temp.
            temp_valid_next = s_valid;
        end
    end else if (m_ready) begin
        // Not accepting: drain temp into the output.
        m_valid_next = temp_valid_reg;
        temp_valid_next = 1'b0;
        store_temp_to_output = 1'b1;
    end
end

always @(posedge clk) begin
    s_ready_reg <= s_ready_early;
    m_valid_reg <= m_valid_next;
    temp_valid_reg <= temp_valid_next;

    // Datapath: no reset.
    if (store_input_to_output) begin
        m_data_reg <= s_data;
    end else if (store_temp_to_output) begin
        m_data_reg <= temp_data_reg;
    end
    // temp is loaded whenever the input side is open, not only when it is chosen: when
    // the input goes straight to the output, temp_valid stays 0 and the copy is never
    // used. The enable is then a flip-flop instead of a function of m_ready, which
    // keeps the consumer's ready off DATA_WIDTH enables.
    if (s_ready_reg) begin
        temp_data_reg <= s_data;
    end

    if (rst) begin
        s_ready_reg <= 1'b0;
        m_valid_reg <= 1'b0;
        temp_valid_reg <= 1'b0;
    end
end

// Not ready while rst is high, including the first reset cycle, when s_ready_reg
// still holds its pre-reset value: a beat taken at that edge would be discarded,
// and if it was a start of frame the whole next frame with it (a source that is not
// itself reset keeps going). Found by tb/reliab/reset_tb.v (docs/reliability.md).
assign s_ready = s_ready_reg && !rst;
assign m_data = m_data_reg;
assign m_valid = m_valid_reg;

endmodule

`default_nettype wire
