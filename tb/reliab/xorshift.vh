/*
 * xorshift.vh — xorshift32, the random streams of the reliability benches
 * (tb/reliab/axis_check_tb.v, tb/reliab/reset_tb.v): one state register per consumer
 * of randomness, stepped with xorshift(); the same sequence under Icarus and Verilator,
 * without $random(seed).
 *
 * Language: Verilog-2005, `include'd inside the bench module (path from the repository
 * root, where every build runs).
 */

function [31:0] xorshift;
    input [31:0] x;
    reg   [31:0] y;
    begin
        y = x ^ (x << 13);
        y = y ^ (y >> 17);
        xorshift = y ^ (y << 5);
    end
endfunction
