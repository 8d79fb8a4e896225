// sf_latency_tb.v — measures sf_comp's pipeline latency for the synthesis report.
// Language: Verilog-2005 (Icarus, iverilog -g2005). Run by syn/sf_synth.sh latency.
//
// Both inputs always valid (every beat a one-pixel frame of tag 0, so the chip joins at once),
// output always ready. Latency = cycles from the first joined input handshake to the first
// output handshake; it prints that, the chip's declared localparam LATENCY, and the output
// beats per clock over 256 cycles of steady state (should be 1.00).
`resetall
`timescale 1ns / 1ps
`default_nettype none

`ifndef SF_COMP_EXTRA
`define SF_COMP_EXTRA
`endif

module sf_latency_tb;
    // lane width and rounding of the chip under measurement
    parameter W = 16;
    parameter ROUND = 1;
    localparam TAG_W = 4;
    localparam TU = 3 + TAG_W;
    // SOF, volume mode, a in front, tag 0
    localparam [TU-1:0] SOF_USER = 1;

    reg clk = 1'b0, rst = 1'b1;
    always #5 clk <= ~clk;

    wire [4*W-1:0] m_tdata;
    wire [TU-1:0] m_tuser;
    wire a_tready, b_tready, m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop;
    reg [W-1:0] cnt = {W{1'b0}};

    sf_comp #(
        .W(W),
        .ROUND(ROUND),
        .TAG_W(TAG_W)
        `SF_COMP_EXTRA
    ) dut (
        .clk(clk), .rst(rst),
        .s_axis_a_tdata({{W{1'b1}}, cnt, cnt, cnt}), .s_axis_a_tvalid(1'b1), .s_axis_a_tready(a_tready),
        .s_axis_a_tuser(SOF_USER), .s_axis_a_tlast(1'b1),
        .s_axis_b_tdata({4{cnt}}), .s_axis_b_tvalid(1'b1), .s_axis_b_tready(b_tready),
        .s_axis_b_tuser(SOF_USER), .s_axis_b_tlast(1'b1),
        .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(1'b1),
        .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
        .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop)
    );

    integer cycle = 0, t_in = -1, t_out = -1, outs = 0, window = 0;
    always @(posedge clk) begin
        cycle <= cycle + 1;
        if (!rst) begin
            if (a_tready && b_tready) cnt <= cnt + 1'b1;
            if (t_in < 0 && a_tready && b_tready) t_in <= cycle;
            if (t_out < 0 && m_tvalid) t_out <= cycle;
            if (t_out >= 0 && window < 256) begin
                window <= window + 1;
                if (m_tvalid) outs <= outs + 1;
            end
        end
    end

    // Only valid is measured here; the data and status are checked by the chip's own benches.
    wire unused = &{1'b0, m_tdata, m_tuser, m_tlast, stat_sat, stat_sync_err, stat_drop};

    initial begin
        repeat (4) @(posedge clk);
        rst = 1'b0;
        wait (window == 256);
        $display("latency=%0d", t_out - t_in);
        $display("declared=%0d", dut.LATENCY);
        $display("beats_per_clock=%0d/256", outs);
        $finish;
    end
    initial begin
        #100000 $display("timeout: no output beat"); $finish;
    end
endmodule

`resetall
`default_nettype wire
