/*
 * vec_check.vh — the checking half of the four-state vector replay benches
 * (tb/icarus/chip_replay_tb.v for one chip, sim/tree_replay_tb.v for a tree of chips),
 * kept once so both compare, count and report the same way (docs/vectors.md).
 *
 * Language: Verilog-2005, `include'd INSIDE the bench module, after its declarations.
 * The including module must declare: parameter W, MAXCYC; memories in_mem, exp_mem
 * (MAXCYC lines); reg clk; reg m_tready (the bench's m_axis_tready, driven from the
 * input line); wire [4*W-1:0] m_tdata; reg ev (an expected line, tdata digits in
 * ev[4*W-1:0]). The run's state and counters are declared here.
 */

integer ncyc, c, errors, compared, beats, d; // cycles, this cycle, mismatches, bits, output handshakes
integer want_beats;                           // +beats=N (meta.txt's BEATS_OUT), -1 when not given
reg [8*1024-1:0] dir, fname;
reg [8*64-1:0]   name;

// One mismatch: counted always, printed for the first ten only.
task report;
    input [8*24-1:0] sig;
    input [4*W-1:0]  got;
    input [4*W-1:0]  want;
    begin
        errors = errors + 1;
        if (errors <= 10)
            $display("    cycle %0d: %0s = %h, expected %h", c, sig, got, want);
    end
endtask

// One 1-bit port against its expected digit: x = don't care, else 0/1 exactly.
task check_bit;
    input [3:0]      e;
    input            got;
    input [8*24-1:0] sig;
    begin
        if (e !== 4'bxxxx) begin
            compared = compared + 1;
            if (e[3:1] !== 3'b000 || got !== e[0])
                report(sig, {{(4*W-1){1'b0}}, got}, {{(4*W-4){1'b0}}, e});
        end
    end
endtask

// m_axis_tdata against the expected line's W digits (x digits are don't care);
// at most one report a cycle.
task check_tdata;
    begin
        for (d = 0; d < W; d = d + 1) begin
            if (ev[4*d +: 4] !== 4'bxxxx) begin
                compared = compared + 4;
                if (m_tdata[4*d +: 4] !== ev[4*d +: 4]) begin
                    report("m_axis_tdata", m_tdata, ev[4*W-1:0]);
                    d = W; // one report per cycle
                end
            end
        end
    end
endtask

// End of a cycle whose control outputs are checked: count an output handshake (the
// expected m_axis_tvalid digit is 1 and the bench drives m_axis_tready high: what
// meta.txt's BEATS_OUT counts), check tdata, then the rising edge and back low.
task end_cycle;
    input [3:0] tvalid_digit;
    begin
        if (tvalid_digit === 4'd1 && m_tready === 1'b1)
            beats = beats + 1;
        check_tdata;
        clk = 1'b1;
        #5;
        clk = 1'b0;
    end
endtask

// Plusargs +vec=DIR, +cycles=N, +name=TEXT (default: label), +beats=N (optional: the
// output handshakes the set promises, meta.txt's BEATS_OUT), then DIR/in.hex and
// DIR/exp.hex into in_mem / exp_mem. A missing plusarg ends the run with a FAIL line.
task load_vectors;
    input [8*16-1:0] label;
    begin
        errors = 0;
        compared = 0;
        beats = 0;
        if (!$value$plusargs("vec=%s", dir)) begin
            $display("FAIL %0s: +vec=DIR missing", label);
            $finish;
        end
        if (!$value$plusargs("cycles=%d", ncyc) || ncyc < 1 || ncyc > MAXCYC) begin
            $display("FAIL %0s: +cycles=N missing or above MAXCYC=%0d", label, MAXCYC);
            $finish;
        end
        if (!$value$plusargs("beats=%d", want_beats))
            want_beats = -1;
        if (!$value$plusargs("name=%s", name))
            name = {{(8*48){1'b0}}, label};
        $sformat(fname, "%0s/in.hex", dir);
        $readmemh(fname, in_mem, 0, ncyc - 1);
        $sformat(fname, "%0s/exp.hex", dir);
        $readmemh(fname, exp_mem, 0, ncyc - 1);
    end
endtask

// The one result line (tests/run_all.sh format); beat_kind names the counted beats.
// A run without a single beat fails: it checked nothing of the data path. So does one
// whose handshake count differs from +beats.
task finish_run;
    input [8*16-1:0] beat_kind;
    begin
        if (want_beats >= 0 && beats != want_beats)
            $display("FAIL %0s: %0d %0s beats handed over, the set's meta.txt promises %0d (BEATS_OUT)", name,
                     beats, beat_kind, want_beats);
        else if (errors == 0 && beats > 0)
            $display("PASS %0s: %0d cycles, %0d %0s beats, %0d bits compared, 0 mismatches", name, ncyc,
                     beats, beat_kind, compared);
        else
            $display("FAIL %0s: %0d cycles, %0d %0s beats, %0d bits compared, %0d mismatches", name, ncyc,
                     beats, beat_kind, compared, errors);
        $finish;
    end
endtask
