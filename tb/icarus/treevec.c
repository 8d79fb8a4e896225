/* treevec.c — cycle-by-cycle test vectors for a small tree of chips (make vectors,
 * docs/vectors.md "Tree sets"): the chip vectors' idea (tb/icarus/chip_vec.c) for the
 * netlist `semiframe treegen` writes, replayed by tb/icarus/replay_tb.v (-DSF_TREE) under
 * Icarus.
 *
 * The expected outputs come from one cycle-accurate chip model (cmodel/sf_chip.h) per
 * chip, wired as the netlist wires them (input a = low child, b = high child; a chip's
 * input tuser is its child's with the child's first path bit as the front bit,
 * tuser[2], and the rest of the path above the tag: cmodel/sf_netlist.c). Every
 * frame's configuration travels in its leaves' SOF tuser: SOF, the frame's mode, the
 * frame tag (0, 1, ... mod 2^TAG_W) and the front bits of the chips on the leaf's way
 * to the root (sf_tree_leaf_path); the other beats' tuser is 0. The chips' outputs are
 * registered (they depend on rst only), so every cycle each chip's outputs are
 * evaluated first and then drive its parent's inputs and its children's m_ready.
 * Every root beat is also checked against the tree's stream-level C model
 * (sf_tree_composite) and the root tuser it must carry ({tag, root's front bit,
 * zmode, 1} on a SOF, else 0): the vectors are not written if they disagree.
 *
 * Files, in DIR: in.hex and exp.hex in the fields of sf_vec_tree_ports
 * (vectors/sf_vec.c), meta.txt KIND tree, W ROUND N NC GRID KEEP TAG_W LEAF_TU CYCLES
 * BEATS_OUT IN OUT. 'x' = don't care: m_axis_tuser/tlast/tdata while m_axis_tvalid is
 * 0, the status flags before the first reset edge, everything before any reset.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_err.h"
#include "sf_file.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_opt.h"
#include "sf_randframe.h"
#include "sf_tree.h"
#include "sf_vec.h"

/* the project's generator (splitmix64, cmodel/sf_randframe.c) */
static uint64_t rng_next(uint64_t *s) { return sf_rand_next(s); }
static int chance(uint64_t *s, double p) { return p > 0 && (double)(rng_next(s) >> 11) * 0x1p-53 < p; }

static struct {
    const char *grid, *keep, *leaves, *out, *view_sign, *front_bits;
    int round, persp;
    long flip, tag_w, frames, seed;
    double gap, bp;
} o = {NULL, "all", NULL, NULL, "000", NULL, 1, 0, -1, SF_TAG_W_DEFAULT, 1, 1, 0.2, 0.2};

static const sf_opt opts[] = {
    {"grid", 0, SF_OPT_STR, &o.grid, "G", "the block grid (semiframe treegen --grid)", 0, 0, NULL},
    {"keep", 0, SF_OPT_STR, &o.keep, "MASK", "the kept blocks (all)", 0, 0, NULL},
    {"leaves", 0, SF_OPT_STR, &o.leaves, "DIR", "the kept blocks' frames DIR/block_NNNN.sfs", 0, 0, NULL},
    {"out", 'o', SF_OPT_STR, &o.out, "DIR", "where the set goes", 0, 0, NULL},
    {"round", 0, SF_OPT_INT, &o.round, "0|1", "the chips' ROUND (1)", 0, 1, NULL},
    {"view-sign", 0, SF_OPT_STR, &o.view_sign, "BITS", "parallel view: the 3 sign bits, x first (000)", 0, 0, NULL},
    {"persp-en", 0, SF_OPT_INT, &o.persp, "0|1", "1: per-chip front bits (--front-bits)", 0, 1, NULL},
    {"front-bits", 0, SF_OPT_STR, &o.front_bits, "BITS", "perspective: one bit per chip, chip 0 first", 0, 0, NULL},
    {"gap", 0, SF_OPT_DOUBLE, &o.gap, "P", "a leaf's gap probability per beat (0.2)", 0, 0.999, NULL},
    {"backpressure", 0, SF_OPT_DOUBLE, &o.bp, "P", "the root's backpressure probability (0.2)", 0, 0.999, NULL},
    {"seed", 0, SF_OPT_LONG, &o.seed, "N", "random seed (1)", 0, 4294967295.0, NULL},
    {"tag-w", 0, SF_OPT_LONG, &o.tag_w, "T", "the netlist's TAG_W (4)", 1, 16, NULL},
    {"frames", 0, SF_OPT_LONG, &o.frames, "K", "send the frame K times, tags 0, 1, ... (1)", 1, 1000, NULL},
    {"flip-beat", 0, SF_OPT_LONG, &o.flip, "N", "flip bit 0 of root beat N's expected tdata (a canary)", 0, 1e12,
     NULL},
    {0},
};

static const sf_cmd cmd = {"treevec", "--grid G --leaves DIR --out DIR [options]",
                           "Vectors for the tree netlist of grid G (semiframe treegen --grid G --keep MASK): the kept\n"
                           "blocks' frames as leaf streams with random gaps, the root under random backpressure.\n"
                           "Format: docs/vectors.md.\n",
                           opts, 0, 0, NULL, "treevec"};

/* A chip's input tuser from its child's (the netlist's write_input_tuser): bits [1:0]
 * (SOF, zmode), the child's first path bit as the front bit, the tag, the rest of the
 * path; depth = the chip's. */
static uint64_t chip_in_tuser(uint64_t u, int tag_w, int depth)
{
    uint64_t tag = u >> 3 & ((1ull << tag_w) - 1), first = u >> (3 + tag_w) & 1;
    uint64_t rest = depth > 0 ? u >> (3 + tag_w + 1) & ((1ull << depth) - 1) : 0;
    return (u & 3) | first << 2 | tag << 3 | rest << (3 + tag_w);
}

typedef struct leaf_src {
    const sf_frame *f;
    size_t pos, n;   /* next beat (over all frames), beats in all frames */
    int offering;
    uint64_t rng;
    sf_chip_beat cur;
} leaf_src;

/* The tree, its front bits, the leaf frames and the stream-level model of the root. */
typedef struct tree {
    sf_kd kd;
    int N, NC, W, tw, leaf_tu, zmode;
    unsigned char *front;
    sf_frame *fr, expect;
    uint64_t *leaf_sof; /* each leaf's SOF tuser without the tag */
} tree;

static int load_tree(tree *t)
{
    sf_err err;
    int grid[3], have_mask = 0;
    if (sf_kd_parse_grid(o.grid, grid, &err))
        return sf_opt_usage_error(&cmd, "%s", err.msg);
    int nb = grid[0] * grid[1] * grid[2];
    unsigned char *keep = calloc((size_t)nb, 1);
    if (!keep || sf_kd_parse_keep(o.keep, nb, keep, &have_mask, &err) ||
        sf_kd_build(&t->kd, grid, have_mask ? keep : NULL, &err)) {
        free(keep);
        return sf_opt_usage_error(&cmd, "%s", keep ? err.msg : "out of memory");
    }
    free(keep);
    t->N = t->kd.nleaves, t->NC = t->kd.nchips;
    if (t->NC < 1)
        return sf_opt_usage_error(&cmd, "a tree of one leaf has no chip to test");
    int view_sign[3] = {o.view_sign[0] - '0', o.view_sign[1] - '0', o.view_sign[2] - '0'};
    unsigned char *node_front = calloc((size_t)t->NC, 1);
    t->front = calloc((size_t)t->NC, 1);
    if (!node_front || !t->front)
        return SF_EXIT_FAIL;
    if (o.front_bits) {
        if ((int)strlen(o.front_bits) != t->NC || strspn(o.front_bits, "01") != (size_t)t->NC)
            return sf_opt_usage_error(&cmd, "--front-bits needs %d bits, chip 0 first", t->NC);
        for (int c = 0; c < t->NC; c++)
            node_front[c] = (unsigned char)(o.front_bits[c] - '0');
    }
    sf_tree_fronts(&t->kd, view_sign, o.persp, node_front, t->front);
    free(node_front);
    return 0;
}

static int load_leaves(tree *t)
{
    sf_err err;
    t->fr = calloc((size_t)t->N, sizeof *t->fr);
    const sf_frame **fp = calloc((size_t)t->N, sizeof *fp);
    if (!t->fr || !fp)
        return SF_EXIT_FAIL;
    for (int i = 0; i < t->N; i++) {
        char p[4200];
        snprintf(p, sizeof p, "%s/block_%04d.sfs", o.leaves, t->kd.node[t->kd.leaf_node[i]].block);
        if (sf_stream_read(p, &t->fr[i], &err)) {
            free(fp);
            return sf_opt_fail(&cmd, &err);
        }
        fp[i] = &t->fr[i];
    }
    t->W = t->fr[0].w;
    sf_mode mode = t->fr[0].mode;
    t->zmode = mode == SF_MODE_Z;
    int any_sat = 0;
    int rc = sf_tree_composite(&t->kd, fp, t->front, mode, (sf_chip_cfg){t->W, o.round}, &t->expect, NULL,
                               &any_sat, &err);
    free(fp);
    if (rc)
        return sf_opt_fail(&cmd, &err);
    t->tw = (int)o.tag_w;
    t->leaf_tu = 3 + t->tw + t->kd.depth;
    if (t->leaf_tu > SF_TUSER_MAX_BITS)
        return sf_opt_usage_error(&cmd, "a leaf tuser of %d bits (depth %d): more than %d", t->leaf_tu, t->kd.depth,
                                  SF_TUSER_MAX_BITS);
    t->leaf_sof = calloc((size_t)t->N, sizeof *t->leaf_sof);
    if (!t->leaf_sof)
        return SF_EXIT_FAIL;
    for (int i = 0; i < t->N; i++) {
        uint64_t path;
        sf_tree_leaf_path(&t->kd, i, t->front, &path);
        t->leaf_sof[i] = sf_tuser(1, t->zmode, 0, 0, t->tw, path);
    }
    return 0;
}

/* The cycle models of the chips, wired as the netlist wires them, and the leaf sources. */
typedef struct sim {
    const tree *t;
    sf_chip_cyc *cm;
    sf_chip_in *cin;
    sf_chip_out *cout;
    leaf_src *src;
    int *leaf_ready;
    size_t P;
} sim;

static int sim_init(sim *m, const tree *t)
{
    sf_err err;
    m->t = t;
    m->cm = calloc((size_t)t->NC, sizeof *m->cm);
    m->cin = calloc((size_t)t->NC, sizeof *m->cin);
    m->cout = calloc((size_t)t->NC, sizeof *m->cout);
    m->src = calloc((size_t)t->N, sizeof *m->src);
    m->leaf_ready = calloc((size_t)t->N, sizeof *m->leaf_ready);
    if (!m->cm || !m->cin || !m->cout || !m->src || !m->leaf_ready)
        return SF_EXIT_FAIL;
    for (int c = 0; c < t->NC; c++)
        if (sf_chip_cyc_init(&m->cm[c], (sf_chip_cfg){t->W, o.round}, 1, 0, t->tw, &err))
            return sf_opt_fail(&cmd, &err);
    uint64_t rng = (uint64_t)o.seed * 0x2545f4914f6cdd1dull + 11;
    m->P = sf_frame_pixels(&t->expect);
    for (int i = 0; i < t->N; i++) {
        m->src[i].f = &t->fr[i];
        m->src[i].n = m->P * (size_t)o.frames;
        m->src[i].rng = rng ^ (0x1234567ull * (uint64_t)(i + 1));
    }
    return 0;
}

/* One cycle's inputs: the sources' offers (after reset), the chips' registered outputs,
 * then every chip's inputs from its children and its parent. */
static void sim_eval(sim *m, int rst, int m_ready)
{
    const tree *t = m->t;
    unsigned tmask = (1u << t->tw) - 1;
    for (int i = 0; i < t->N; i++) {
        leaf_src *sr = &m->src[i];
        if (!rst && !sr->offering && sr->pos < sr->n && !chance(&sr->rng, o.gap)) {
            size_t p = sr->pos % m->P, f = sr->pos / m->P;
            memcpy(sr->cur.px, sr->f->px + p * SF_LANES, sizeof sr->cur.px);
            sr->cur.user = p == 0 ? t->leaf_sof[i] | (uint64_t)(f & tmask) << 3 : 0;
            sr->cur.last = (int)(p % (size_t)sr->f->width) == sr->f->width - 1;
            sr->offering = 1;
        }
    }
    for (int c = 0; c < t->NC; c++) {
        m->cin[c].rst = rst;
        sf_chip_cyc_eval(&m->cm[c], &m->cin[c], &m->cout[c]);
    }
    for (int c = 0; c < t->NC; c++) {
        const sf_kd_node *nd = &t->kd.node[t->kd.chip_node[c]];
        sf_chip_in *in = &m->cin[c];
        for (int s = 0; s < 2; s++) {
            const sf_kd_node *ch = &t->kd.node[s ? nd->high : nd->low];
            int *valid = s ? &in->b_valid : &in->a_valid;
            sf_chip_beat *beat = s ? &in->b : &in->a;
            int ready = s ? m->cout[c].b_ready : m->cout[c].a_ready;
            if (ch->leaf) {
                *valid = m->src[ch->leaf_index].offering;
                *beat = m->src[ch->leaf_index].cur;
                m->leaf_ready[ch->leaf_index] = ready;
            } else {
                *valid = m->cout[ch->chip].m_valid;
                *beat = m->cout[ch->chip].m;
                m->cin[ch->chip].m_ready = ready;
            }
            beat->user = chip_in_tuser(beat->user, t->tw, nd->depth);
        }
    }
    m->cin[0].m_ready = m_ready;
}

/* The in.hex line of the cycle, in the order of sf_vec_tree_ports. */
static void in_line(const sim *m, int rst, int m_ready, sf_vec_val *iv)
{
    const tree *t = m->t;
    int k = 0, N = t->N;
    iv[k++] = (sf_vec_val){{(uint64_t)rst, 0}, 0};
    for (int i = N - 1; i >= 0; i--)
        iv[k++] = (sf_vec_val){{(uint64_t)m->src[i].offering, 0}, 0};
    for (int i = N - 1; i >= 0; i--)
        iv[k++] = (sf_vec_val){{(uint64_t)(m->src[i].offering && m->src[i].cur.last), 0}, 0};
    iv[k++] = (sf_vec_val){{(uint64_t)m_ready, 0}, 0};
    for (int i = N - 1; i >= 0; i--)
        iv[k++] = (sf_vec_val){{m->src[i].offering ? m->src[i].cur.user : 0, 0}, 0};
    static const uint32_t zero[SF_LANES];
    for (int i = N - 1; i >= 0; i--)
        iv[k++] = sf_vec_tdata(m->src[i].offering ? m->src[i].cur.px : zero, t->W);
}

/* The exp.hex line: x before any reset, the flags x until the first reset edge, the
 * payload x while the root offers nothing; flip = 1 flips bit 0 of the root's tdata. */
static void exp_line(const sim *m, int rst, int reset_seen, int flip, sf_vec_val *ev, int nout)
{
    const tree *t = m->t;
    const sf_vec_val DC = {{0, 0}, ~0u};
    const sf_chip_out *r = &m->cout[0];
    int N = t->N, NC = t->NC, k = 0;
    for (k = 0; k < nout; k++)
        ev[k] = DC;
    if (!reset_seen && !rst)
        return;
    k = 0;
    for (int i = N - 1; i >= 0; i--)
        ev[k++] = (sf_vec_val){{(uint64_t)m->leaf_ready[i], 0}, 0};
    ev[k++] = (sf_vec_val){{(uint64_t)r->m_valid, 0}, 0};
    if (r->m_valid)
        ev[k] = (sf_vec_val){{(uint64_t)r->m.last, 0}, 0};
    k++;
    if (reset_seen) {
        int or_sat = 0, or_sync = 0, or_drop = 0;
        for (int c = 0; c < NC; c++)
            or_sat |= m->cout[c].stat_sat, or_sync |= m->cout[c].stat_sync_err, or_drop |= m->cout[c].stat_drop;
        ev[k] = (sf_vec_val){{(uint64_t)or_sat, 0}, 0};
        ev[k + 1] = (sf_vec_val){{(uint64_t)or_sync, 0}, 0};
        ev[k + 2] = (sf_vec_val){{(uint64_t)or_drop, 0}, 0};
        for (int c = NC - 1, j = 0; c >= 0; c--, j++) {
            ev[k + 3 + j] = (sf_vec_val){{(uint64_t)m->cout[c].stat_sat, 0}, 0};
            ev[k + 3 + NC + j] = (sf_vec_val){{(uint64_t)m->cout[c].stat_sync_err, 0}, 0};
            ev[k + 3 + 2 * NC + j] = (sf_vec_val){{(uint64_t)m->cout[c].stat_drop, 0}, 0};
        }
    }
    k += 3 + 3 * NC;
    if (r->m_valid) {
        uint32_t px[SF_LANES];
        memcpy(px, r->m.px, sizeof px);
        if (flip)
            px[0] ^= 1u;
        ev[k] = (sf_vec_val){{r->m.user, 0}, 0};
        ev[k + 1] = sf_vec_tdata(px, t->W);
    }
}

/* The root's beat against the stream-level model: 1 when it differs. */
static int root_differs(const sim *m, size_t got)
{
    const tree *t = m->t;
    const sf_chip_out *r = &m->cout[0];
    size_t total = m->P * (size_t)o.frames, p = got % m->P;
    unsigned tmask = (1u << t->tw) - 1;
    uint64_t eu = p == 0 ? sf_tuser(1, t->zmode, t->front[0], (unsigned)(got / m->P) & tmask, t->tw, 0) : 0;
    return got >= total || memcmp(r->m.px, t->expect.px + p * SF_LANES, sizeof r->m.px) || r->m.user != eu ||
           r->m.last != (int)(p % (size_t)t->expect.width == (size_t)t->expect.width - 1);
}

static int write_meta(const tree *t, const sf_vec_port *pin, int nin, const sf_vec_port *pout, int nout, long cycles,
                      size_t got)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/meta.txt", o.out);
    FILE *fm = fopen(path, "w");
    if (!fm) {
        fprintf(stderr, "treevec: %s: cannot create\n", path);
        return SF_EXIT_FAIL;
    }
    fprintf(fm, "KIND tree\nW %d\nROUND %d\nN %d\nNC %d\nGRID %s\nKEEP %s\nTAG_W %d\nLEAF_TU %d\nCYCLES %ld\n"
                "BEATS_OUT %zu\n", t->W, o.round, t->N, t->NC, o.grid, o.keep, t->tw, t->leaf_tu, cycles, got);
    sf_vec_write_timing(fm, &SF_VEC_TIMING_DEFAULT);
    sf_vec_write_list(fm, "IN", pin, nin);
    sf_vec_write_list(fm, "OUT", pout, nout);
    if (fclose(fm)) {
        fprintf(stderr, "treevec: %s: write error\n", path);
        return SF_EXIT_FAIL;
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    if (!o.grid || !o.leaves || !o.out)
        return sf_opt_usage_error(&cmd, "--grid, --leaves and --out are required (--help)");
    if (strlen(o.view_sign) != 3 || strspn(o.view_sign, "01") != 3)
        return sf_opt_usage_error(&cmd, "--view-sign '%s': 3 bits, x first", o.view_sign);
    tree t;
    sim m;
    memset(&t, 0, sizeof t);
    memset(&m, 0, sizeof m);
    if ((rc = load_tree(&t)) || (rc = load_leaves(&t)) || (rc = sim_init(&m, &t)))
        return rc;
    int N = t.N, NC = t.NC;
    int nin = sf_vec_tree_ports(0, t.W, N, NC, t.tw, t.leaf_tu, NULL);
    int nout = sf_vec_tree_ports(1, t.W, N, NC, t.tw, t.leaf_tu, NULL);
    sf_vec_port *pin = calloc((size_t)nin, sizeof *pin), *pout = calloc((size_t)nout, sizeof *pout);
    sf_vec_val *iv = calloc((size_t)nin, sizeof *iv), *ev = calloc((size_t)nout, sizeof *ev);
    if (!pin || !pout || !iv || !ev) {
        fprintf(stderr, "treevec: out of memory\n");
        return SF_EXIT_FAIL;
    }
    sf_vec_tree_ports(0, t.W, N, NC, t.tw, t.leaf_tu, pin);
    sf_vec_tree_ports(1, t.W, N, NC, t.tw, t.leaf_tu, pout);

    sf_err err;
    char path[4200];
    if (sf_mkdir_p(o.out, &err))
        return sf_opt_fail(&cmd, &err);
    snprintf(path, sizeof path, "%s/in.hex", o.out);
    FILE *fin = fopen(path, "w");
    snprintf(path, sizeof path, "%s/exp.hex", o.out);
    FILE *fexp = fopen(path, "w");
    if (!fin || !fexp) {
        fprintf(stderr, "treevec: %s: cannot create vector files\n", o.out);
        return SF_EXIT_FAIL;
    }
    fprintf(fin, "// semiframe tree vectors (docs/vectors.md): inputs, one cycle a line; grid %s keep %s, %d leaves, "
                 "%d chips; fields: meta.txt IN\n", o.grid, o.keep, N, NC);
    fprintf(fexp, "// semiframe tree vectors: expected outputs, x = don't care; fields: meta.txt OUT\n");

    size_t got = 0, total = m.P * (size_t)o.frames;
    long cycles = 0, idle_after = 0, bad = 0;
    int reset_seen = 0;
    uint64_t sink = ((uint64_t)o.seed * 0x2545f4914f6cdd1dull + 11) ^ 0x5151;
    for (;;) {
        int rst = cycles < 3, m_ready = !chance(&sink, o.bp);
        sim_eval(&m, rst, m_ready);
        in_line(&m, rst, m_ready, iv);
        sf_vec_put_line(fin, pin, nin, iv);
        exp_line(&m, rst, reset_seen, (long)got == o.flip && m_ready, ev, nout);
        sf_vec_put_line(fexp, pout, nout, ev);
        /* handshakes of the coming edge */
        if (m.cout[0].m_valid && m_ready)
            bad += root_differs(&m, got++);
        for (int i = 0; i < N; i++)
            if (m.src[i].offering && m.leaf_ready[i]) {
                m.src[i].offering = 0;
                m.src[i].pos++;
            }
        for (int c = 0; c < NC; c++)
            sf_chip_cyc_step(&m.cm[c], &m.cin[c]);
        reset_seen |= rst;
        cycles++;
        if (got >= total && ++idle_after > 8)
            break;
        if (cycles > (long)(total * 20 + 1000)) {
            fprintf(stderr, "treevec: the model tree hung after %zu of %zu root beats\n", got, total);
            return SF_EXIT_FAIL;
        }
    }
    int werr = ferror(fin) || ferror(fexp);
    werr |= fclose(fin) != 0;
    werr |= fclose(fexp) != 0;
    if (werr) {
        fprintf(stderr, "treevec: %s: write error\n", o.out);
        return SF_EXIT_FAIL;
    }
    if (bad) {
        fprintf(stderr, "treevec: %ld root beats of the cycle model differ from sf_tree_composite\n", bad);
        return SF_EXIT_FAIL;
    }
    if ((rc = write_meta(&t, pin, nin, pout, nout, cycles, got)))
        return rc;
    printf("treevec: %s: %d leaves, %d chips, %ld cycles, %zu root beats in %ld frames (checked against "
           "sf_tree_composite)\n", o.out, N, NC, cycles, got, o.frames);
    return 0;
}
