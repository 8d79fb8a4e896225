// chip_main.cpp — the thin Verilator layer of the chip bench: creates the model of
// tb/chip_top.v and copies chip_tb_bus in and out of its ports. All logic is C
// (tb/chip_tb.c); see tb/chip_tb.h.
#include <cstdint>

#include "Vchip_top.h"
#include "verilated.h"

extern "C" {
#include "chip_tb.h"
}

namespace {

struct Ctx {
    VerilatedContext *vc;
    Vchip_top *top;
};

template <std::size_t N> void put(VlWide<N> &dst, const uint32_t *src)
{
    for (std::size_t i = 0; i < N; i++)
        dst[i] = src[i];
}
template <std::size_t N> void get(uint32_t *dst, const VlWide<N> &src)
{
    for (std::size_t i = 0; i < N; i++)
        dst[i] = src[i];
}
// A one-instance build (bench-chip) makes the 32-bit info buses and the 16-bit tuser
// buses scalars.
void get(uint32_t *dst, IData src) { dst[0] = src; }
void get(uint32_t *dst, SData src) { dst[0] = src; }
void put(SData &dst, const uint32_t *src) { dst = static_cast<SData>(src[0]); }
void get(uint32_t *dst, QData src)
{
    dst[0] = static_cast<uint32_t>(src);
    dst[1] = static_cast<uint32_t>(src >> 32);
}

void pull(Vchip_top *t, chip_tb_bus *b)
{
    b->a_tready = t->a_tready;
    b->b_tready = t->b_tready;
    get(b->m_tdata, t->m_tdata);
    b->m_tvalid = t->m_tvalid;
    get(b->m_tuser, t->m_tuser);
    b->m_tlast = t->m_tlast;
    b->stat_sat = t->stat_sat;
    b->stat_sync_err = t->stat_sync_err;
    b->stat_drop = t->stat_drop;
    b->mon_err_a = t->mon_err_a;
    b->mon_err_b = t->mon_err_b;
    b->mon_err_m = t->mon_err_m;
    b->mon_err_ab = t->mon_err_ab;
    get(b->info_w, t->info_w);
    get(b->info_round, t->info_round);
    get(b->info_mul_levels, t->info_mul_levels);
    get(b->info_out_depth, t->info_out_depth);
    get(b->info_mul_dsp, t->info_mul_dsp);
    get(b->info_tag_w, t->info_tag_w);
    get(b->info_pass_w, t->info_pass_w);
}

void settle(void *p, chip_tb_bus *b)
{
    Ctx *c = static_cast<Ctx *>(p);
    Vchip_top *t = c->top;
    t->rst = b->rst;
    put(t->a_tdata, b->a_tdata);
    t->a_tvalid = b->a_tvalid;
    put(t->a_tuser, b->a_tuser);
    t->a_tlast = b->a_tlast;
    put(t->b_tdata, b->b_tdata);
    t->b_tvalid = b->b_tvalid;
    put(t->b_tuser, b->b_tuser);
    t->b_tlast = b->b_tlast;
    t->m_tready = b->m_tready;
    t->clk = 0;
    t->eval();
    pull(t, b);
}

void tick(void *p, chip_tb_bus *b)
{
    Ctx *c = static_cast<Ctx *>(p);
    c->top->clk = 1;
    c->top->eval();
    c->vc->timeInc(1);
    pull(c->top, b);
}

} // namespace

int main(int argc, char **argv)
{
    VerilatedContext vc;
    vc.commandArgs(argc, argv);
    Vchip_top top(&vc);
    Ctx ctx{&vc, &top};
    static chip_tb_bus bus; // zero-initialized
    chip_tb_model model{&ctx, settle, tick};
    int rc = chip_tb_run(argc, argv, &bus, &model);
    top.final();
    return rc;
}
