/*
 * replay_tb.v — four-state self-checking replay of a vector set, of one chip or of a
 * tree of chips (docs/vectors.md).
 *
 * Language: Verilog-2005 (Icarus Verilog, iverilog -g2005).
 *
 * The device is the chip sf_comp or, with -DSF_TREE, the tree of chips `semiframe
 * treegen` writes (module sf_tree), compiled in beside this bench. Reads +vec=DIR:
 * meta.txt (which must name the device's KIND and parameters and list its ports as this
 * bench does, in its order), in.hex and exp.hex ($readmemh: one cycle a line, each port
 * a field of ceil(width/4) hex digits in meta.txt's order; x = don't care in exp.hex).
 * Each cycle it applies the inputs while clk is low, compares every output half a period
 * later with !== (so X or Z on a checked output fails), then raises clk. Prints the
 * first mismatches and one line "PASS NAME: ..." or "FAIL NAME: ..." (tests/run_all.sh
 * format).
 *
 * The bench knows a device only by its two port lists (field_w and port_name: width
 * and name of each field of a line) and the two flat vectors the ports concatenate to
 * in that order (din, dout). Laying out a line, driving, comparing, counting beats and the reset rule
 * are the same code for both devices.
 *
 * Plusargs: +vec=DIR, +name=TEXT (label of the result line); +cycles=N, +beats=N to
 * override meta.txt's CYCLES and BEATS_OUT; +definite (tb/icarus/vec_check.vh); +xcheck
 * adds the reset rule (no output X after reset; see check_x) as one more PASS/FAIL line
 * "NAME xcheck". Parameters (-P replay_tb.K=V) must be meta.txt's (the bench checks):
 * W, ROUND, TAG_W; a chip's MUL_LEVELS, OUT_DEPTH, PASS_W; a tree's N (leaves), NC
 * (chips), LEAF_TU (tuser bits a leaf).
 *
 * Chip variants: -DSF_CHECKED: the chip is sf_comp_checked (protocol monitors on every
 * port, framing checks off: the vectors break framing on purpose to test stat_sync_err
 * and stat_drop); -DSF_GATE_LEVEL: a gate-level netlist of sf_comp (no parameters: the
 * netlist's are the defaults, and the bench's must equal them); -DSF_LOCKSTEP: the RTL
 * runs with a gate-level netlist renamed sf_comp_gate beside it, and every output of
 * every cycle must agree between the two, X included; -DSF_FAULT_SEL=N (with
 * -DSF_GATE_LEVEL): the fault cross-check's selector (docs/fault.md): the netlist's
 * N-bit wire fault_sel is forced to the one-hot +fault=K (none without it).
 */

`resetall
`timescale 1ns / 1ps
`default_nettype none

module replay_tb;

// lane width, rounding, frame tag bits (meta.txt)
parameter W = 16;
parameter ROUND = 1;
parameter TAG_W = 4;
// a chip's multiplier levels, output FIFO depth, pass-through tuser bits
parameter MUL_LEVELS = 1;
parameter OUT_DEPTH = 0;
parameter PASS_W = 0;
// a tree's leaves, chips and tuser bits a leaf
parameter N = 3;
parameter NC = 2;
parameter LEAF_TU = 3 + TAG_W + 2;
// largest vector set the bench holds, in cycles
parameter MAXCYC = 262144;

// Fields (ports) of an in.hex and an exp.hex line, their bits, and the hex digits of a
// line (sf_vec_chip_ports and sf_vec_tree_ports in vectors/sf_vec.c write them).
localparam RTU = 3 + TAG_W;             // tuser bits of a chip's output without pass-through
`ifdef SF_TREE
localparam [8*8-1:0] BENCH_KIND = "tree";
localparam [8*16-1:0] BENCH_LABEL = "tree-replay", BEAT_KIND = "root";
localparam NF_IN = 4 * N + 2, NF_OUT = N + 7 + 3 * NC;
localparam IN_BITS = 2 * N + 2 + N * LEAF_TU + N * 4 * W;
localparam OUT_BITS = N + 5 + 3 * NC + RTU + 4 * W;
localparam IN_D = 2 * N + 2 + N * ((LEAF_TU + 3) / 4) + N * W;
localparam OUT_D = N + 5 + 3 * NC + (RTU + 3) / 4 + W;
`else
localparam [8*8-1:0] BENCH_KIND = "chip";
localparam [8*16-1:0] BENCH_LABEL = "chip-icarus", BEAT_KIND = "output";
localparam TU = RTU + PASS_W;
localparam NF_IN = 10, NF_OUT = 9;
localparam IN_BITS = 6 + 2 * TU + 8 * W;
localparam OUT_BITS = 7 + TU + 4 * W;
localparam IN_D = 6 + 2 * ((TU + 3) / 4) + 2 * W;
localparam OUT_D = 7 + (TU + 3) / 4 + W;
`endif

reg [4*IN_D-1:0]  in_mem  [0:MAXCYC-1];
reg [4*OUT_D-1:0] exp_mem [0:MAXCYC-1];

reg                clk = 1'b0;
reg  [4*IN_D-1:0]  iline = {4'h1, {(4*IN_D-4){1'b0}}}; // this cycle's input line; rst high before the first
reg  [4*OUT_D-1:0] eline;                               // this cycle's expected line
wire [IN_BITS-1:0] din;                                 // the input ports in line order, rst first
wire [OUT_BITS-1:0] dout;                               // the output ports in line order
wire               rst, m_tready;

`ifdef SF_TREE
// Field k of a line (0 = leftmost; out = 0: in.hex, 1: exp.hex): its width in bits
// (a constant function: the line layout is fixed at elaboration) and its name.
function integer field_w;
    input         out;
    input integer k;
    begin
        field_w = 1;
        if (!out && k > 2 * N + 1)
            field_w = k <= 3 * N + 1 ? LEAF_TU : 4 * W;
        else if (out && k == N + 5 + 3 * NC)
            field_w = RTU;
        else if (out && k == N + 6 + 3 * NC)
            field_w = 4 * W;
    end
endfunction

task port_name;
    input              out;
    input integer      k;
    output [8*24-1:0]  pname;
    integer            j;
    begin
        pname = "?";
        j = k - (N + 5);
        if (!out) begin
            if (k == 0) pname = "rst";
            else if (k <= N) $sformat(pname, "s_axis_tvalid[%0d]", N - k);
            else if (k <= 2 * N) $sformat(pname, "s_axis_tlast[%0d]", 2 * N - k);
            else if (k == 2 * N + 1) pname = "m_axis_tready";
            else if (k <= 3 * N + 1) $sformat(pname, "s_axis_tuser[%0d]", 3 * N + 1 - k);
            else if (k <= 4 * N + 1) $sformat(pname, "s_axis_tdata[%0d]", 4 * N + 1 - k);
        end else begin
            if (k < N) $sformat(pname, "s_axis_tready[%0d]", N - 1 - k);
            else if (k == N) pname = "m_axis_tvalid";
            else if (k == N + 1) pname = "m_axis_tlast";
            else if (k == N + 2) pname = "stat_sat";
            else if (k == N + 3) pname = "stat_sync_err";
            else if (k == N + 4) pname = "stat_drop";
            else if (j < NC) $sformat(pname, "node_stat_sat[%0d]", NC - 1 - j);
            else if (j < 2 * NC) $sformat(pname, "node_stat_sync_err[%0d]", 2 * NC - 1 - j);
            else if (j < 3 * NC) $sformat(pname, "node_stat_drop[%0d]", 3 * NC - 1 - j);
            else if (j == 3 * NC) pname = "m_axis_tuser";
            else if (j == 3 * NC + 1) pname = "m_axis_tdata";
        end
    end
endtask

wire [N-1:0]         s_tvalid, s_tlast, s_tready;
wire [N*LEAF_TU-1:0] s_tuser;
wire [N*4*W-1:0]     s_tdata;
wire [4*W-1:0]       m_tdata;
wire [RTU-1:0]       m_tuser;
wire                 m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop;
wire [NC-1:0]        node_stat_sat, node_stat_sync_err, node_stat_drop;
assign {rst, s_tvalid, s_tlast, m_tready, s_tuser, s_tdata} = din;
assign dout = {s_tready, m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop,
               node_stat_sat, node_stat_sync_err, node_stat_drop, m_tuser, m_tdata};

sf_tree #(.W(W), .ROUND(ROUND), .TAG_W(TAG_W)) dut (
    .clk(clk), .rst(rst),
    .s_axis_tdata(s_tdata), .s_axis_tvalid(s_tvalid), .s_axis_tready(s_tready),
    .s_axis_tuser(s_tuser), .s_axis_tlast(s_tlast),
    .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(m_tready),
    .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop),
    .node_stat_sat(node_stat_sat), .node_stat_sync_err(node_stat_sync_err), .node_stat_drop(node_stat_drop)
);
`else
// Field k of a line (0 = leftmost; out = 0: in.hex, 1: exp.hex): its width in bits
// (a constant function: the line layout is fixed at elaboration) and its name.
function integer field_w;
    input         out;
    input integer k;
    begin
        field_w = 1;
        if (!out && k >= 6)
            field_w = k <= 7 ? TU : 4 * W;
        else if (out && k >= 7)
            field_w = k == 7 ? TU : 4 * W;
    end
endfunction

task port_name;
    input              out;
    input integer      k;
    output [8*24-1:0]  pname;
    begin
        pname = "?";
        if (!out)
            case (k)
                0: pname = "rst";
                1: pname = "s_axis_a_tvalid";
                2: pname = "s_axis_a_tlast";
                3: pname = "s_axis_b_tvalid";
                4: pname = "s_axis_b_tlast";
                5: pname = "m_axis_tready";
                6: pname = "s_axis_a_tuser";
                7: pname = "s_axis_b_tuser";
                8: pname = "s_axis_a_tdata";
                9: pname = "s_axis_b_tdata";
                default: pname = "?";
            endcase
        else
            case (k)
                0: pname = "s_axis_a_tready";
                1: pname = "s_axis_b_tready";
                2: pname = "m_axis_tvalid";
                3: pname = "m_axis_tlast";
                4: pname = "stat_sat";
                5: pname = "stat_sync_err";
                6: pname = "stat_drop";
                7: pname = "m_axis_tuser";
                8: pname = "m_axis_tdata";
                default: pname = "?";
            endcase
    end
endtask

wire           a_tvalid, a_tlast, b_tvalid, b_tlast;
wire [TU-1:0]  a_tuser, b_tuser, m_tuser;
wire [4*W-1:0] a_tdata, b_tdata, m_tdata;
wire           a_tready, b_tready, m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop;
assign {rst, a_tvalid, a_tlast, b_tvalid, b_tlast, m_tready, a_tuser, b_tuser, a_tdata, b_tdata} = din;
assign dout = {a_tready, b_tready, m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop, m_tuser, m_tdata};

`ifdef SF_CHECKED
sf_comp_checked #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS), .OUT_DEPTH(OUT_DEPTH), .TAG_W(TAG_W),
                  .PASS_W(PASS_W), .CHECK_FATAL(0), .CHECK_FRAME(0)) dut (
`elsif SF_GATE_LEVEL
// a gate-level netlist of the chip: built for its default parameters, which the bench's
// must then be (meta.txt is checked against them)
sf_comp dut (
`else
sf_comp #(.W(W), .ROUND(ROUND), .MUL_LEVELS(MUL_LEVELS), .OUT_DEPTH(OUT_DEPTH), .TAG_W(TAG_W),
          .PASS_W(PASS_W)) dut (
`endif
    .clk(clk), .rst(rst),
    .s_axis_a_tdata(a_tdata), .s_axis_a_tvalid(a_tvalid), .s_axis_a_tready(a_tready),
    .s_axis_a_tuser(a_tuser), .s_axis_a_tlast(a_tlast),
    .s_axis_b_tdata(b_tdata), .s_axis_b_tvalid(b_tvalid), .s_axis_b_tready(b_tready),
    .s_axis_b_tuser(b_tuser), .s_axis_b_tlast(b_tlast),
    .m_axis_tdata(m_tdata), .m_axis_tvalid(m_tvalid), .m_axis_tready(m_tready),
    .m_axis_tuser(m_tuser), .m_axis_tlast(m_tlast),
    .stat_sat(stat_sat), .stat_sync_err(stat_sync_err), .stat_drop(stat_drop)
);

`ifdef SF_LOCKSTEP
// The gate-level netlist (its module renamed sf_comp_gate) beside the RTL, on the same
// inputs: every output must agree with the RTL's bit for bit, X and Z included (===).
wire [OUT_BITS-1:0] gout;
sf_comp_gate twin (
    .clk(clk), .rst(rst),
    .s_axis_a_tdata(a_tdata), .s_axis_a_tvalid(a_tvalid), .s_axis_a_tready(gout[OUT_BITS-1]),
    .s_axis_a_tuser(a_tuser), .s_axis_a_tlast(a_tlast),
    .s_axis_b_tdata(b_tdata), .s_axis_b_tvalid(b_tvalid), .s_axis_b_tready(gout[OUT_BITS-2]),
    .s_axis_b_tuser(b_tuser), .s_axis_b_tlast(b_tlast),
    .m_axis_tdata(gout[4*W-1:0]), .m_axis_tvalid(gout[OUT_BITS-3]), .m_axis_tready(m_tready),
    .m_axis_tuser(gout[4*W +: TU]), .m_axis_tlast(gout[OUT_BITS-4]),
    .stat_sat(gout[OUT_BITS-5]), .stat_sync_err(gout[OUT_BITS-6]), .stat_drop(gout[OUT_BITS-7])
);
`endif

`ifdef SF_FAULT_SEL
integer fault_k;
initial begin
    if (!$value$plusargs("fault=%d", fault_k))
        fault_k = -1;
    force dut.fault_sel = fault_k < 0 ? {`SF_FAULT_SEL{1'b0}} : {{(`SF_FAULT_SEL-1){1'b0}}, 1'b1} << fault_k;
end
`endif
`endif

// The bench's value of a meta.txt parameter (tb/icarus/vec_check.vh): the device's own
// keys only, -1 for another.
function integer bench_param;
    input [8*48-1:0] key;
    begin
        bench_param = -1;
        if (key == "W") bench_param = W;
        else if (key == "ROUND") bench_param = ROUND;
        else if (key == "TAG_W") bench_param = TAG_W;
        else if (BENCH_KIND == "tree")
            bench_param = key == "N" ? N : key == "NC" ? NC : key == "LEAF_TU" ? LEAF_TU : -1;
        else
            bench_param = key == "MUL_LEVELS" ? MUL_LEVELS : key == "OUT_DEPTH" ? OUT_DEPTH :
                          key == "PASS_W" ? PASS_W : -1;
    end
endfunction

// Field k of a line as meta.txt lists it, "NAME:WIDTH" (tb/icarus/vec_check.vh).
task bench_field;
    input              out;
    input integer      k;
    output [8*48-1:0]  tok;
    reg    [8*24-1:0]  pname;
    begin
        port_name(out, k, pname);
        $sformat(tok, "%0s:%0d", pname, field_w(out, k));
    end
endtask

`include "tb/icarus/vec_check.vh" // path from the repository root, where every build runs

// The line layout: field k's lowest bit in din / dout and its lowest hex digit in a
// line (the last field is the rightmost).
function integer field_bit0;
    input         out;
    input integer k;
    integer       j;
    begin
        field_bit0 = 0;
        for (j = (out ? NF_OUT : NF_IN) - 1; j > k; j = j - 1)
            field_bit0 = field_bit0 + field_w(out, j);
    end
endfunction

function integer field_dig0;
    input         out;
    input integer k;
    integer       j;
    begin
        field_dig0 = 0;
        for (j = (out ? NF_OUT : NF_IN) - 1; j > k; j = j - 1)
            field_dig0 = field_dig0 + (field_w(out, j) + 3) / 4;
    end
endfunction

// Each input field of the line onto its ports (a 1-bit port takes its digit's low bit:
// 0, 1 or x); each output field and its expected digits, low-aligned in 128 bits.
wire [127:0] got_f [0:NF_OUT-1];
wire [127:0] exp_f [0:NF_OUT-1];
genvar gk;
generate
    for (gk = 0; gk < NF_IN; gk = gk + 1) begin : g_in
        localparam integer FW = field_w(1'b0, gk);
        assign din[field_bit0(1'b0, gk) +: FW] = iline[4 * field_dig0(1'b0, gk) +: FW];
    end
    for (gk = 0; gk < NF_OUT; gk = gk + 1) begin : g_out
        localparam integer FW = field_w(1'b1, gk), FD = (FW + 3) / 4;
        assign got_f[gk] = dout[field_bit0(1'b1, gk) +: FW];  // zero-extended
        assign exp_f[gk] = eline[4 * field_dig0(1'b1, gk) +: 4 * FD];
    end
endgenerate

// Names of the output fields, the field m_axis_tvalid, and the payload's bits
// (m_axis_tlast, m_axis_tuser, m_axis_tdata) in dout.
reg [8*24-1:0]     out_name [0:NF_OUT-1];
integer            out_w [0:NF_OUT-1];
integer            out_tvalid;
reg [OUT_BITS-1:0] pay_mask;
task name_outputs;
    integer k;
    begin
        if (field_bit0(1'b0, 0) + field_w(1'b0, 0) != IN_BITS || field_dig0(1'b0, 0) + (field_w(1'b0, 0) + 3) / 4 != IN_D ||
            field_bit0(1'b1, 0) + field_w(1'b1, 0) != OUT_BITS || field_dig0(1'b1, 0) + (field_w(1'b1, 0) + 3) / 4 != OUT_D) begin
            $display("FAIL %0s: the bench's field lists do not fill its ports", name);
            $finish;
        end
        out_tvalid = -1;
        pay_mask = {OUT_BITS{1'b0}};
        for (k = 0; k < NF_OUT; k = k + 1) begin
            port_name(1'b1, k, out_name[k]);
            out_w[k] = field_w(1'b1, k);
            if (out_name[k] == "m_axis_tvalid")
                out_tvalid = k;
            if (out_name[k] == "m_axis_tlast" || out_name[k] == "m_axis_tuser" || out_name[k] == "m_axis_tdata")
                pay_mask = pay_mask | (~({OUT_BITS{1'b1}} << field_w(1'b1, k)) << field_bit0(1'b1, k));
        end
    end
endtask

// Every output against its expected digits (tb/icarus/vec_check.vh).
task compare;
    integer k;
    begin
        for (k = 0; k < NF_OUT; k = k + 1)
            if (out_w[k] == 1)
                check_bit(exp_f[k][3:0], got_f[k][0], out_name[k]);
            else
                check_field(exp_f[k], got_f[k], out_w[k], out_name[k]);
    end
endtask

// The outputs of a cycle that hold an X or Z, by name and value.
task show_x;
    input [8*40-1:0] what;
    integer k;
    begin
        $write("    cycle %0d: %0s:", c, what);
        for (k = 0; k < NF_OUT; k = k + 1)
            if (^got_f[k] === 1'bx)
                $write(" %0s %h", out_name[k], got_f[k] & ~({128{1'b1}} << out_w[k]));
        $write("\n");
    end
endtask

// +xcheck: the reset rule of docs/chip.md ("Reset"), checked on the outputs themselves,
// independent of the expected values (a set's don't-care rules tightened): from the
// first cycle after a reset edge (a rising clk with rst high) on, every output but the
// payload (m_axis_tlast, m_axis_tuser, m_axis_tdata) is 0 or 1 in every cycle, and the
// payload is 0 or 1 in every cycle from the first output beat (m_axis_tvalid high)
// after that edge, whether valid or not. X or Z fails.
reg     xcheck = 1'b0, reset_edge = 1'b0, beat_seen = 1'b0;
integer xbad = 0, xcycles = 0;
task check_x;
    begin
        if (reset_edge) begin
            xcycles = xcycles + 1;
            if (^(dout & ~pay_mask) === 1'bx || (beat_seen && ^(dout & pay_mask) === 1'bx)) begin
                if (xbad < 5)
                    show_x(beat_seen ? "X after reset" : "X after reset (payload not checked before the first beat)");
                xbad = xbad + 1;
            end
            if (got_f[out_tvalid][0] === 1'b1)
                beat_seen = 1'b1;
        end
    end
endtask

`ifdef SF_LOCKSTEP
integer lockstep_bad = 0, lockstep_x = 0;
task lockstep;
    begin
        if (dout !== gout) begin
            if (lockstep_bad < 5)
                $display("    cycle %0d: RTL %h, gates %h (the output ports in exp.hex order)", c, dout, gout);
            lockstep_bad = lockstep_bad + 1;
        end
        if (^(dout & pay_mask) === 1'bx)
            lockstep_x = lockstep_x + 1;
    end
endtask
`endif

initial begin
    load_vectors(BENCH_LABEL);
    name_outputs;
    xcheck = $test$plusargs("xcheck");

    for (c = 0; c < ncyc; c = c + 1) begin
        // clk is low: apply this cycle's inputs.
        iline = in_mem[c];
        eline = exp_mem[c];
        #5;
        // Outputs have settled: compare.
        compare;
`ifdef SF_LOCKSTEP
        lockstep;
`endif
        if (xcheck)
            check_x;
        if (rst === 1'b1)
            reset_edge = 1'b1; // the edge at the end of this cycle resets the device
        end_cycle(exp_f[out_tvalid][3:0]);
    end

    if (xcheck) begin
        if (!reset_edge || xcycles == 0)
            $display("FAIL %0s xcheck: the set has no reset edge followed by a cycle", name);
        else if (xbad)
            $display("FAIL %0s xcheck: an output is X or Z after reset in %0d of %0d cycles", name, xbad, xcycles);
        else
            $display("PASS %0s xcheck: no output X or Z in the %0d cycles after the first reset edge (payload from the first beat on)",
                     name, xcycles);
    end

`ifdef SF_LOCKSTEP
    if (lockstep_bad)
        $display("FAIL %0s lockstep: RTL and gates differ (four-state) in %0d of %0d cycles", name, lockstep_bad, ncyc);
    else
        $display("PASS %0s lockstep: RTL and gates agree on every output in all %0d cycles, X included (%0d cycles with X on the payload while not valid)",
                 name, ncyc, lockstep_x);
`endif
    finish_run(BEAT_KIND);
end

endmodule

`default_nettype wire
