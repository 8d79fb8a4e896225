/* tree_tb.h — the interface between the tree harness's logic (tb/tree_tb.c, C) and
 * its thin Verilator layer (tb/tree_main.cpp, C++) (docs/tree.md, "The harness").
 *
 * The C side owns everything: options, leaf streams, random gaps and backpressure,
 * the C model's expected root stream, the checks and the report. The C++ side only
 * copies the port values of tree_tb_io into the Verilated model and back, and
 * toggles the clock. Multi-bit buses are little-endian arrays of 32-bit words (bit i
 * of a bus is bit i%32 of word i/32), the layout of Verilator's wide signals.
 */
#ifndef TREE_TB_H
#define TREE_TB_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tree_tb_io {
    /* The compiled tree (set by tree_tb_io_init). */
    int nleaves, nchips, w, round;
    int leaf_tu;          /* tuser bits a leaf (3 + TAG_W + the tree's depth) */
    int tag_w;            /* the chips' TAG_W */
    /* Inputs, written by C; tree_tb_model.settle copies them into the model. */
    uint32_t rst, m_tready;
    uint32_t *s_tdata;    /* nleaves*4*w bits, leaf i at bit i*4*w */
    uint32_t *s_tuser;    /* nleaves*leaf_tu bits, leaf i at bit i*leaf_tu */
    uint32_t *s_tvalid, *s_tlast; /* nleaves bits */
    /* Outputs, copied from the model by settle. */
    uint32_t *s_tready;
    uint32_t m_tdata[3];  /* 4*w <= 96 bits */
    uint32_t m_tuser;     /* 3 + TAG_W bits: sof, zmode, the root's front bit, tag */
    uint32_t m_tvalid, m_tlast, stat_sat, stat_sync_err, stat_drop;
    uint32_t *node_stat_sat, *node_stat_sync_err, *node_stat_drop;
    /* Word counts of the arrays above. */
    int words_data, words_user, words_leaf, words_chip;
} tree_tb_io;

typedef struct tree_tb_model {
    void *ctx;
    /* clk = 0: copy the inputs into the model, evaluate, copy the outputs back. */
    void (*settle)(void *ctx, tree_tb_io *io);
    /* clk = 1: evaluate the rising edge (inputs unchanged since settle). */
    void (*tick)(void *ctx);
    /* Waveform dump, NULL when the model was built without tracing. */
    int (*trace_open)(void *ctx, const char *path);
    void (*trace_enable)(void *ctx, int on);
    void (*finish)(void *ctx);
} tree_tb_model;

/* Allocate io's arrays for a tree of nleaves leaves and nchips chips, leaf_tu tuser bits
 * a leaf, chips with tag_w tag bits. */
int tree_tb_io_init(tree_tb_io *io, int nleaves, int nchips, int w, int round, int leaf_tu, int tag_w);
void tree_tb_io_free(tree_tb_io *io);

/* The compiled-in topology, from the build (tb/tree_build.sh). */
typedef struct tree_tb_build {
    const char *grid;  /* "2x3x5" */
    const char *keep;  /* "all" or the 0/1 mask */
    const char *key;   /* build key, the folder name under build/tree/ */
    const char *opt;   /* how the model was compiled ("test", "fast") */
} tree_tb_build;

/* Reset: TREE_TB_RESET_CYCLES clocks with rst high, nothing valid, the root ready; rst
 * low after. A clock is two dump time units (clk low at 2k, high at 2k+1), so cycle c
 * after the reset is at dump time tree_tb_dump_time(c) (-1 stays -1: "never"). */
#define TREE_TB_RESET_CYCLES 4
static inline long long tree_tb_dump_time(long long cycle)
{
    return cycle < 0 ? -1 : 2 * (TREE_TB_RESET_CYCLES + cycle);
}
void tree_tb_reset(tree_tb_io *io, tree_tb_model *model);

/* Parse argv, run, report; returns the process exit status (0 = every beat matched). */
int tree_tb_main(int argc, char **argv, const tree_tb_build *build, tree_tb_io *io, tree_tb_model *model);

#ifdef __cplusplus
}
#endif

#endif
