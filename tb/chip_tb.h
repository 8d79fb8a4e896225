/* chip_tb.h — the interface between the chip bench's logic (tb/chip_tb.c, C) and its
 * thin Verilator layer (tb/chip_main.cpp, C++) (docs/chip.md, "Verification").
 *
 * The C side owns everything: options, sources with random gaps, sinks with random
 * backpressure, the C model's expected beats, the checks and the report. The C++
 * side only copies chip_tb_bus into the model (tb/chip_top.v: CHIP_TB_NINST
 * sf_comp_checked instances side by side, plain sf_comp in the bench-chip build) and back, and toggles the clock. Buses are little-endian
 * arrays of 32-bit words (bit i is bit i%32 of word i/32), Verilator's wide layout;
 * 1-bit-per-instance buses are plain bit masks (bit i = instance i).
 */
#ifndef CHIP_TB_H
#define CHIP_TB_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CHIP_TB_NINST 13  /* NINST of tb/chip_top.v */
#define CHIP_TB_SLOT 96   /* SLOT of tb/chip_top.v: tdata bits per instance */
#define CHIP_TB_WORDS (CHIP_TB_NINST * CHIP_TB_SLOT / 32)
#define CHIP_TB_USLOT 16  /* USLOT of tb/chip_top.v: tuser bits per instance */
#define CHIP_TB_UWORDS ((CHIP_TB_NINST * CHIP_TB_USLOT + 31) / 32)

typedef struct chip_tb_bus {
    /* Inputs of chip_top, written by C. */
    uint32_t rst;
    uint32_t a_tdata[CHIP_TB_WORDS], b_tdata[CHIP_TB_WORDS];
    uint32_t a_tuser[CHIP_TB_UWORDS], b_tuser[CHIP_TB_UWORDS];
    uint32_t a_tvalid, a_tlast;
    uint32_t b_tvalid, b_tlast;
    uint32_t m_tready;
    /* Outputs of chip_top, copied from the model. */
    uint32_t a_tready, b_tready;
    uint32_t m_tdata[CHIP_TB_WORDS], m_tuser[CHIP_TB_UWORDS];
    uint32_t m_tvalid, m_tlast;
    uint32_t stat_sat, stat_sync_err, stat_drop;
    /* Sticky "protocol monitor fired" per instance (sf_comp_checked's chk_a, chk_b,
     * chk_m, chk_ab); 0 in the plain build. */
    uint32_t mon_err_a, mon_err_b, mon_err_m, mon_err_ab;
    uint32_t info_w[CHIP_TB_NINST], info_round[CHIP_TB_NINST];
    uint32_t info_mul_levels[CHIP_TB_NINST], info_out_depth[CHIP_TB_NINST], info_mul_dsp[CHIP_TB_NINST];
    uint32_t info_tag_w[CHIP_TB_NINST], info_pass_w[CHIP_TB_NINST];
} chip_tb_bus;

typedef struct chip_tb_model {
    void *ctx;
    /* clk = 0: copy the inputs into the model, evaluate, copy the outputs back. */
    void (*settle)(void *ctx, chip_tb_bus *bus);
    /* clk = 1: evaluate the rising edge, copy the outputs back. */
    void (*tick)(void *ctx, chip_tb_bus *bus);
} chip_tb_model;

/* Parse argv, run the checks (or the benchmark), report; returns the exit status. */
int chip_tb_run(int argc, char **argv, chip_tb_bus *bus, const chip_tb_model *model);

#ifdef __cplusplus
}
#endif

#endif
