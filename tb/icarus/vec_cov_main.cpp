// vec_cov_main.cpp — run the chip's vector replay bench (tb/icarus/replay_tb.v)
// under Verilator with toggle coverage, to measure how much of the chip a vector set
// exercises (sim/vectors.sh, docs/sim.md "Vectors").
//
// The thinnest Verilator 5 --timing main there is: the bench itself reads the vector
// files and drives the chip; this only advances time and, at the end, writes the
// coverage counters to +cov=FILE (default coverage.dat). Verilator is two-state, so the
// bench's own PASS/FAIL here means nothing (expected 'x' digits read as 0); the
// four-state check is Icarus's job. Only the counters are used.
#include <memory>

#include "Vreplay_tb.h"
#include "verilated.h"
#include "verilated_cov.h"

int main(int argc, char **argv)
{
    const std::unique_ptr<VerilatedContext> ctx{new VerilatedContext};
    ctx->commandArgs(argc, argv);
    const std::unique_ptr<Vreplay_tb> top{new Vreplay_tb{ctx.get()}};
    while (!ctx->gotFinish()) {
        top->eval();
        if (!top->eventsPending())
            break;
        ctx->time(top->nextTimeSlot());
    }
    top->final();
    const char *arg = ctx->commandArgsPlusMatch("cov=");
    const char *path = (arg && arg[0]) ? arg + 5 : "coverage.dat"; // "+cov=FILE"
    ctx->coveragep()->write(path);
    return 0;
}
