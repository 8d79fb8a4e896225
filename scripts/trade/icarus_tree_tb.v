// icarus_tree_tb.v — times the generated chip tree (semiframe treegen) under Icarus
// Verilog on one frame of a scene's quantized leaves, for the trade study's
// "modelling level" table (scripts/trade/levels.sh, docs/trade.md).
// Language: Verilog 2005 (iverilog -g2005).
//
// Plusargs: +leaves=FILE  one line per pixel: every leaf's 4W-bit beat, leaf i at bits
//                         [i*4W +: 4W], in hex ($readmemh), as `semiframe trade --icarus` writes
//           +out=FILE     the root beats as received, one hex line each
//           +sofuser=HEX  every leaf's start-of-frame tuser (LEAF_TU bits each, leaf 0
//                         lowest): SOF, the mode, tag 0 and the front bits of the chips on
//                         its way to the root (semiframe trade --icarus writes it)
// Full rate: every leaf is valid whenever it has a beat left and the root is always
// ready, so the run measures the simulator, not stalls. Each leaf keeps its own
// index (its tready may differ from the others'), its SOF tuser on pixel 0, tlast at
// the end of each line. The frame ends when PIX root beats arrived; a watchdog stops a hung run.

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
// frame tag bits and a leaf's tuser bits (3 + TAG_W + the tree's depth)
parameter TAG_W = 4;
parameter LEAF_TU = 8;

reg clk = 1'b0;
reg rst = 1'b1;
reg [N*4*W-1:0] mem [0:PIX-1];
reg [N*LEAF_TU-1:0] sof_user = {N*LEAF_TU{1'b0}};
reg [8*1024-1:0] leaves_file, out_file;

wire [N*4*W-1:0] s_tdata;
wire [N-1:0] s_tvalid, s_tready, s_tlast;
wire [N*LEAF_TU-1:0] s_tuser;
wire [4*W-1:0] m_tdata;
wire [3+TAG_W-1:0] m_tuser;
wire m_tvalid, m_tlast;
wire stat_sat, stat_sync_err, stat_drop;
wire [NC-1:0] node_sat, node_sync, node_drop;

integer idx [0:N-1];
integer got = 0, cycles = 0, fd;

genvar g;
generate
    for (g = 0; g < N; g = g + 1) begin : leaf
        wire [31:0] i = idx[g];
        wire [N*4*W-1:0] line = mem[(i < PIX) ? i : 0];
        assign s_tdata[g*4*W +: 4*W] = line[g*4*W +: 4*W];
        assign s_tvalid[g] = !rst && (i < PIX);
        assign s_tuser[g*LEAF_TU +: LEAF_TU] = (i == 0) ? sof_user[g*LEAF_TU +: LEAF_TU] : {LEAF_TU{1'b0}};
        assign s_tlast[g] = ((i % WIDTH) == WIDTH - 1);
        always @(posedge clk)
            if (s_tvalid[g] && s_tready[g])
                idx[g] <= idx[g] + 1;
    end
endgenerate

sf_tree #(.W(W), .ROUND(ROUND), .TAG_W(TAG_W)) dut (
    .clk(clk), .rst(rst),
    .s_axis_tdata(s_tdata), .s_axis_tvalid(s_tvalid), .s_axis_tready(s_tready),
    .s_axis_tuser(s_tuser), .s_axis_tlast(s_tlast),
    .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(1'b1),
    .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop),
    .node_stat_sat(node_sat), .node_stat_sync_err(node_sync), .node_stat_drop(node_drop)
);

always #5 clk = !clk;

integer k;
initial begin
    if (!$value$plusargs("leaves=%s", leaves_file) || !$value$plusargs("out=%s", out_file)) begin
        $display("icarus_tree_tb: need +leaves=FILE +out=FILE +sofuser=HEX");
        $finish;
    end
    if (!$value$plusargs("sofuser=%h", sof_user)) begin
        $display("icarus_tree_tb: need +sofuser=HEX (every leaf's SOF tuser)");
        $finish;
    end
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
            $display("icarus_tree_tb: %0d root beats in %0d cycles, stat_sat %0d stat_sync_err %0d stat_drop %0d",
                     got, cycles, stat_sat, stat_sync_err, stat_drop);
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
