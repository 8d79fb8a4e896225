// icarus_tree_tb.v — times the generated chip tree (semiframe treegen) under Icarus
// Verilog on one frame of a scene's quantized leaves, for the trade study's
// "modelling level" table (scripts/trade/levels.sh, docs/trade.md).
// Language: Verilog 2005 (iverilog -g2005).
//
// Plusargs: +leaves=FILE  one line per pixel: every leaf's 4W-bit beat, leaf i at bits
//                         [i*4W +: 4W], in hex ($readmemh), as `semiframe trade --icarus` writes
//           +out=FILE     the root beats as received, one hex line each
//           +front=BITS   node_front, chip NC-1 first (persp_en is tied 1, so these bits
//                         are the front select of every chip, whatever the projection)
// Full rate: every leaf is valid whenever it has a beat left and the root is always
// ready, so the run measures the simulator, not stalls. Each leaf keeps its own
// index (its tready may differ from the others'), tuser on pixel 0, tlast at the end
// of each line. The frame ends when PIX root beats arrived; a watchdog stops a hung run.

`resetall
`timescale 1ns / 1ps
`default_nettype none

module icarus_tree_tb;

// leaves, chips, lane width, rounding, image width, pixels: set with iverilog -P
parameter N = 2;
parameter NC = 1;
parameter W = 16;
parameter ROUND = 1;
parameter WIDTH = 4;
parameter PIX = 16;

reg clk = 1'b0;
reg rst = 1'b1;
reg [N*4*W-1:0] mem [0:PIX-1];
reg [NC-1:0] front = {NC{1'b0}};
reg [8*1024-1:0] leaves_file, out_file;

wire [N*4*W-1:0] s_tdata;
wire [N-1:0] s_tvalid, s_tready, s_tuser, s_tlast;
wire [4*W-1:0] m_tdata;
wire m_tvalid, m_tuser, m_tlast;
wire stat_sat, stat_sync_err;
wire [NC-1:0] node_sat, node_sync;

integer idx [0:N-1];
integer got = 0, cycles = 0, fd;

genvar g;
generate
    for (g = 0; g < N; g = g + 1) begin : leaf
        wire [31:0] i = idx[g];
        wire [N*4*W-1:0] line = mem[(i < PIX) ? i : 0];
        assign s_tdata[g*4*W +: 4*W] = line[g*4*W +: 4*W];
        assign s_tvalid[g] = !rst && (i < PIX);
        assign s_tuser[g] = (i == 0);
        assign s_tlast[g] = ((i % WIDTH) == WIDTH - 1);
        always @(posedge clk)
            if (s_tvalid[g] && s_tready[g])
                idx[g] <= idx[g] + 1;
    end
endgenerate

sf_tree #(.W(W), .ROUND(ROUND)) dut (
    .clk(clk), .rst(rst), .cfg_zmode(1'b0), .view_sign(3'b000), .persp_en(1'b1), .node_front(front),
    .s_axis_tdata(s_tdata), .s_axis_tvalid(s_tvalid), .s_axis_tready(s_tready),
    .s_axis_tuser(s_tuser), .s_axis_tlast(s_tlast),
    .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(1'b1),
    .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err),
    .node_stat_sat(node_sat), .node_stat_sync_err(node_sync)
);

always #5 clk = !clk;

integer k;
initial begin
    if (!$value$plusargs("leaves=%s", leaves_file) || !$value$plusargs("out=%s", out_file)) begin
        $display("icarus_tree_tb: need +leaves=FILE +out=FILE [+front=BITS]");
        $finish;
    end
    if (!$value$plusargs("front=%b", front))
        front = {NC{1'b0}};
    $readmemh(leaves_file, mem);
    fd = $fopen(out_file, "w");
    for (k = 0; k < N; k = k + 1)
        idx[k] = 0;
    repeat (4) @(posedge clk);
    rst <= 1'b0;
end

always @(posedge clk) begin
    cycles <= cycles + 1;
    if (!rst && m_tvalid) begin
        $fwrite(fd, "%h\n", m_tdata);
        got = got + 1;
        if (got == PIX) begin
            $fclose(fd);
            $display("icarus_tree_tb: %0d root beats in %0d cycles, stat_sat %0d stat_sync_err %0d",
                     got, cycles, stat_sat, stat_sync_err);
            $finish;
        end
    end
    if (cycles > 4 * PIX + 10000) begin
        $display("icarus_tree_tb: watchdog: %0d of %0d root beats after %0d cycles", got, PIX, cycles);
        $fclose(fd);
        $finish;
    end
end

endmodule

`resetall
