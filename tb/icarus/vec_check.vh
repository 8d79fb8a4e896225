/*
 * vec_check.vh — the reading and checking half of the four-state vector replay bench
 * (tb/icarus/replay_tb.v): meta.txt, the vector files, comparing a port with its
 * expected digits, counting beats and the result line (docs/vectors.md).
 *
 * Language: Verilog-2005, `include'd INSIDE the bench module, after its declarations.
 * The including module must declare: parameter MAXCYC; memories in_mem, exp_mem
 * (MAXCYC lines); reg clk; m_tready (the device's m_axis_tready, driven from the input
 * line); localparams NF_IN, NF_OUT (fields of an in.hex / exp.hex line); and
 *   task bench_field(input out, input integer k, output [8*48-1:0] tok):
 *       field k of in.hex (out = 0) or exp.hex (out = 1) as meta.txt lists it, "NAME:WIDTH";
 *   function integer bench_param(input [8*48-1:0] key): the bench's value of a
 *       meta.txt integer key, -1 for a key it does not check;
 *   localparam [8*8-1:0] BENCH_KIND: "chip" or "tree".
 * meta.txt must describe the bench: its KIND, its parameters, and exactly its IN and
 * OUT fields in its order; otherwise the run ends with one FAIL line saying what
 * differs. The run's state and counters are declared here. +definite: a mismatch whose
 * got digit holds no X or Z is "definite"; the run stops at the first one and the FAIL
 * line is followed by "    definite mismatch at cycle N" (the fault cross-check,
 * docs/fault.md).
 */

integer ncyc, c, errors, compared, beats;    // cycles, this cycle, mismatches, bits, output handshakes
integer definite = 0, stop_definite = 0;     // mismatches with a known got digit; +definite
integer want_beats;                           // output handshakes promised (BEATS_OUT, or +beats=N)
reg [8*1024-1:0] dir, fname;
reg [8*64-1:0]   name;
reg [8*256-1:0]  msg;

// One mismatch: counted always, printed for the first ten only.
task report;
    input [8*24-1:0] sig;
    input [127:0]    got;
    input [127:0]    want;
    input integer    width;
    begin
        errors = errors + 1;
        if (errors <= 10) begin
            if (width == 1)
                $display("    cycle %0d: %0s = %b, expected %h", c, sig, got[0], want[3:0]);
            else
                $display("    cycle %0d: %0s = %h, expected %h", c, sig, got[127:0] & ~({128{1'b1}} << width),
                         want & ~({128{1'b1}} << (4 * ((width + 3) / 4))));
        end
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
            if (e[3:1] !== 3'b000 || got !== e[0]) begin
                if (got === 1'b0 || got === 1'b1)
                    definite = definite + 1;
                report(sig, {127'd0, got}, {124'd0, e}, 1);
            end
        end
    end
endtask

// A multi-bit port (width bits, got in its low bits) against its expected hex digits
// (e, digit 0 lowest; x digits are don't care); at most one report a cycle.
task check_field;
    input [127:0]    e;
    input [127:0]    got;
    input integer    width;
    input [8*24-1:0] sig;
    reg   [127:0]    g;
    integer          k;
    begin
        g = got & ~({128{1'b1}} << width);
        for (k = 0; k < (width + 3) / 4; k = k + 1) begin
            if (e[4*k +: 4] !== 4'bxxxx) begin
                compared = compared + (4 * k + 4 > width ? width - 4 * k : 4);
                if (g[4*k +: 4] !== e[4*k +: 4]) begin
                    if ((^g[4*k +: 4]) !== 1'bx)
                        definite = definite + 1;
                    report(sig, got, e, width);
                    k = width; // one report per field and cycle
                end
            end
        end
    end
endtask

// End of a cycle whose outputs are checked: count an output handshake (the expected
// m_axis_tvalid digit is 1 and the bench drives m_axis_tready high: what meta.txt's
// BEATS_OUT counts), then the rising edge and back low.
task end_cycle;
    input [3:0] tvalid_digit;
    begin
        if (tvalid_digit === 4'd1 && m_tready === 1'b1)
            beats = beats + 1;
        if (stop_definite && definite) begin
            $display("FAIL %0s: %0d mismatches, definite mismatch at cycle %0d", name, errors, c);
            $finish;
        end
        clk = 1'b1;
        #5;
        clk = 1'b0;
    end
endtask

// A FAIL line about the set's meta.txt, and the end of the run.
task meta_fail;
    begin
        $display("FAIL %0s: %0s/meta.txt: %0s", name, dir, msg);
        $finish;
    end
endtask

// meta.txt: KIND, the bench's parameters, the IN and OUT field lists; CYCLES and
// BEATS_OUT into ncyc and want_beats.
integer          meta_fd, meta_n, meta_v, meta_k, meta_ch;
reg              meta_out;
reg [8*48-1:0]   meta_tok, meta_want;
reg [8*8-1:0]    meta_kind; // BENCH_KIND in a variable: Icarus prints a string parameter as ""
reg [3:0]        meta_seen; // KIND, IN, OUT, CYCLES
task read_meta;
    begin
        $sformat(fname, "%0s/meta.txt", dir);
        meta_fd = $fopen(fname, "r");
        if (meta_fd == 0) begin
            msg = "cannot open";
            meta_fail;
        end
        meta_seen = 4'b0000;
        meta_kind = BENCH_KIND;
        meta_n = $fscanf(meta_fd, "%s", meta_tok);
        while (meta_n == 1) begin
            if (meta_tok == "KIND") begin
                meta_n = $fscanf(meta_fd, "%s", meta_tok);
                if (meta_tok != {{(8*40){1'b0}}, BENCH_KIND}) begin
                    $sformat(msg, "KIND %0s, but this bench replays %0s sets", meta_tok, meta_kind);
                    meta_fail;
                end
                meta_seen[0] = 1'b1;
            end else if (meta_tok == "IN" || meta_tok == "OUT") begin
                meta_out = meta_tok == "OUT";
                for (meta_k = 0; meta_k < (meta_out ? NF_OUT : NF_IN); meta_k = meta_k + 1) begin
                    meta_n = $fscanf(meta_fd, "%s", meta_tok);
                    bench_field(meta_out, meta_k, meta_want);
                    if (meta_n != 1 || meta_tok != meta_want) begin
                        $sformat(msg, "%0s field %0d is '%0s', this bench has '%0s' there", meta_out ? "OUT" : "IN",
                                 meta_k + 1, meta_tok, meta_want);
                        meta_fail;
                    end
                end
                meta_ch = $fgetc(meta_fd);
                if (meta_ch != 10 && meta_ch != 13 && meta_ch != -1) begin
                    $sformat(msg, "%0s has more than this bench's %0d fields", meta_out ? "OUT" : "IN",
                             meta_out ? NF_OUT : NF_IN);
                    meta_fail;
                end
                meta_seen[meta_out ? 2 : 1] = 1'b1;
            end else if (meta_tok == "GRID" || meta_tok == "KEEP") begin
                meta_n = $fscanf(meta_fd, "%s", meta_want);
            end else begin
                meta_n = $fscanf(meta_fd, "%d", meta_v);
                if (meta_n != 1) begin
                    $sformat(msg, "%0s: no integer value", meta_tok);
                    meta_fail;
                end
                if (meta_tok == "CYCLES") begin
                    ncyc = meta_v;
                    meta_seen[3] = 1'b1;
                end else if (meta_tok == "BEATS_OUT") begin
                    want_beats = meta_v;
                end else if (meta_tok == "PERIOD_PS" || meta_tok == "CLK_RISE_PS" || meta_tok == "DRIVE_PS" ||
                             meta_tok == "STROBE_PS") begin
                    // the tester's timing: this bench keeps its own (inputs, compare, edge)
                end else if (bench_param(meta_tok) != meta_v) begin
                    if (bench_param(meta_tok) == -1)
                        $sformat(msg, "%0s: not a key of a %0s set", meta_tok, meta_kind);
                    else
                        $sformat(msg, "%0s %0d, but this bench was built with %0d", meta_tok, meta_v,
                                 bench_param(meta_tok));
                    meta_fail;
                end
            end
            meta_n = $fscanf(meta_fd, "%s", meta_tok);
        end
        $fclose(meta_fd);
        if (meta_seen != 4'b1111) begin
            msg = "KIND, IN, OUT or CYCLES missing";
            meta_fail;
        end
    end
endtask

// Plusargs +vec=DIR, +name=TEXT (default: label), +cycles=N and +beats=N (optional:
// instead of meta.txt's CYCLES and BEATS_OUT), then DIR/meta.txt (read_meta),
// DIR/in.hex and DIR/exp.hex into in_mem / exp_mem. A missing or wrong input ends the
// run with a FAIL line.
task load_vectors;
    input [8*16-1:0] label;
    begin
        errors = 0;
        compared = 0;
        beats = 0;
        ncyc = 0;
        want_beats = -1;
        stop_definite = $test$plusargs("definite");
        if (!$value$plusargs("name=%s", name))
            name = {{(8*48){1'b0}}, label};
        if (!$value$plusargs("vec=%s", dir)) begin
            $display("FAIL %0s: +vec=DIR missing", name);
            $finish;
        end
        read_meta;
        if ($value$plusargs("cycles=%d", meta_v))
            ncyc = meta_v;
        if ($value$plusargs("beats=%d", meta_v))
            want_beats = meta_v;
        if (ncyc < 1 || ncyc > MAXCYC) begin
            $display("FAIL %0s: %0d cycles: not in 1..MAXCYC=%0d", name, ncyc, MAXCYC);
            $finish;
        end
        $sformat(fname, "%0s/in.hex", dir);
        $readmemh(fname, in_mem, 0, ncyc - 1);
        $sformat(fname, "%0s/exp.hex", dir);
        $readmemh(fname, exp_mem, 0, ncyc - 1);
    end
endtask

// The one result line (tests/run_all.sh format); beat_kind names the counted beats.
// A run without a single beat fails: it checked nothing of the data path. So does one
// whose handshake count differs from the set's.
task finish_run;
    input [8*16-1:0] beat_kind;
    begin
        if (want_beats >= 0 && beats != want_beats)
            $display("FAIL %0s: %0d %0s beats handed over, the set promises %0d (meta.txt BEATS_OUT or +beats)", name,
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
