/* treevec.c — cycle-by-cycle test vectors for a small tree of chips (make vectors,
 * docs/sim.md "Vectors"): the chip vectors' idea (tb/icarus/chip_vec.c,
 * docs/vectors.md) for the netlist `semiframe treegen` writes, replayed by
 * tb/icarus/tree_replay_tb.v under Icarus.
 *
 * The expected outputs come from one cycle-accurate chip model (cmodel/sf_chip.h)
 * per chip, wired as the netlist wires them (input a = low child, b = high child;
 * cfg_b_front = persp_en ? node_front[c] : view_sign[axis of c]). The chips'
 * outputs are registered (they depend on rst only), so every cycle each chip's
 * outputs are evaluated first and then drive its parent's inputs and its children's
 * m_ready. Every root beat is also checked against the tree's stream-level C model
 * (sf_tree_composite): the vectors are not written if the two disagree.
 *
 * Files, in DIR (one cycle a line, hex digits, '_' separators, $readmemh-readable):
 *   in.hex   rst cfg_zmode persp_en view_sign[2] [1] [0] _ node_front[NC-1..0] _
 *            leaf N-1..0: tvalid tuser tlast _ m_tready _ s_axis_tdata (N*W digits,
 *            leaf N-1 first: the port's own bit order)
 *   exp.hex  s_axis_tready[N-1..0] _ m_tvalid m_tuser m_tlast stat_sat stat_sync_err _
 *            node_stat_sat[NC-1..0] _ node_stat_sync_err[NC-1..0] _ m_tdata (W digits)
 *            'x' = don't care: m_tuser/m_tlast/m_tdata while m_tvalid is 0, the status
 *            flags before the first reset edge
 *   meta.txt W ROUND N NC GRID KEEP CYCLES BEATS_OUT
 */
#include <errno.h>
#include <sys/stat.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_arith.h"
#include "sf_chip.h"
#include "sf_err.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_randframe.h"
#include "sf_tree.h"

/* the project's generator (splitmix64, cmodel/sf_randframe.c) */
static uint64_t rng_next(uint64_t *s) { return sf_rand_next(s); }
static int chance(uint64_t *s, double p) { return p > 0 && (double)(rng_next(s) >> 11) * 0x1p-53 < p; }

static void usage(FILE *f)
{
    fprintf(f, "usage: treevec --grid G [--keep MASK] --leaves DIR --out DIR [--round R] [--view-sign BITS]\n"
               "               [--persp-en 0|1 --front-bits BITS] [--gap P] [--backpressure P] [--seed N]\n"
               "               [--flip-beat N]\n"
               "Vectors for the tree netlist of grid G (semiframe treegen --grid G --keep MASK): the kept\n"
               "blocks' frames DIR/block_NNNN.sfs as leaf streams with random gaps (P, default 0.2), the\n"
               "root under random backpressure (default 0.2). --flip-beat N flips bit 0 of root beat N's\n"
               "expected tdata (a canary: the replay must then fail). Format: tb/icarus/treevec.c, docs/sim.md.\n");
}

/* tdata of one beat as W hex digits, most significant first (lane 3 first). */
static void put_tdata(FILE *f, const uint32_t px[SF_LANES], int w)
{
    for (int d = w - 1; d >= 0; d--) {
        unsigned v = 0;
        for (int k = 0; k < 4; k++) {
            int bit = 4 * d + k;
            v |= ((px[bit / w] >> (bit % w)) & 1u) << k;
        }
        fputc("0123456789abcdef"[v], f);
    }
}

typedef struct leaf_src {
    const sf_frame *f;
    size_t pos, n;
    int offering;
    uint64_t rng;
    sf_chip_beat cur;
} leaf_src;

int main(int argc, char **argv)
{
    const char *grid_s = NULL, *keep_s = "all", *leaves = NULL, *out = NULL, *vs_s = "000", *fb_s = NULL;
    int round = 1, persp = 0;
    long flip = -1;
    double gap = 0.2, bp = 0.2;
    unsigned long seed = 1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help")) {
            usage(stdout);
            return 0;
        }
        if (!v) {
            fprintf(stderr, "treevec: %s: unknown option or missing value (--help)\n", a);
            return 2;
        }
        if (!strcmp(a, "--grid"))
            grid_s = v;
        else if (!strcmp(a, "--keep"))
            keep_s = v;
        else if (!strcmp(a, "--leaves"))
            leaves = v;
        else if (!strcmp(a, "--out"))
            out = v;
        else if (!strcmp(a, "--round"))
            round = atoi(v) != 0;
        else if (!strcmp(a, "--view-sign"))
            vs_s = v;
        else if (!strcmp(a, "--persp-en"))
            persp = atoi(v) != 0;
        else if (!strcmp(a, "--front-bits"))
            fb_s = v;
        else if (!strcmp(a, "--gap"))
            gap = atof(v);
        else if (!strcmp(a, "--backpressure"))
            bp = atof(v);
        else if (!strcmp(a, "--seed"))
            seed = strtoul(v, NULL, 10);
        else if (!strcmp(a, "--flip-beat"))
            flip = atol(v);
        else {
            fprintf(stderr, "treevec: %s: unknown option (--help)\n", a);
            return 2;
        }
        i++;
    }
    if (!grid_s || !leaves || !out) {
        fprintf(stderr, "treevec: --grid, --leaves and --out are required (--help)\n");
        return 2;
    }
    if (strlen(vs_s) != 3 || strspn(vs_s, "01") != 3 || !(gap >= 0 && gap < 1) || !(bp >= 0 && bp < 1)) {
        fprintf(stderr, "treevec: --view-sign needs 3 bits (x first), --gap/--backpressure in [0,1)\n");
        return 2;
    }
    sf_err err;
    int grid[3], have_mask = 0;
    sf_kd kd;
    if (sf_kd_parse_grid(grid_s, grid, &err)) {
        fprintf(stderr, "treevec: %s\n", err.msg);
        return 2;
    }
    int nb = grid[0] * grid[1] * grid[2];
    unsigned char *keep = calloc((size_t)nb, 1);
    if (!keep || sf_kd_parse_keep(keep_s, nb, keep, &have_mask, &err) ||
        sf_kd_build(&kd, grid, have_mask ? keep : NULL, &err)) {
        fprintf(stderr, "treevec: %s\n", keep ? err.msg : "out of memory");
        return 2;
    }
    int N = kd.nleaves, NC = kd.nchips;
    if (NC < 1) {
        fprintf(stderr, "treevec: a tree of one leaf has no chip to test\n");
        return 2;
    }
    int view_sign[3] = {vs_s[0] - '0', vs_s[1] - '0', vs_s[2] - '0'};
    unsigned char *node_front = calloc((size_t)NC, 1), *front = calloc((size_t)NC, 1);
    if (fb_s) {
        if ((int)strlen(fb_s) != NC || strspn(fb_s, "01") != (size_t)NC) {
            fprintf(stderr, "treevec: --front-bits needs %d bits, chip 0 first\n", NC);
            return 2;
        }
        for (int c = 0; c < NC; c++)
            node_front[c] = (unsigned char)(fb_s[c] - '0');
    }
    sf_tree_fronts(&kd, view_sign, persp, node_front, front);

    /* the leaf frames, in leaf order */
    sf_frame *fr = calloc((size_t)N, sizeof *fr);
    const sf_frame **fp = calloc((size_t)N, sizeof *fp);
    for (int i = 0; i < N; i++) {
        char p[4200];
        snprintf(p, sizeof p, "%s/block_%04d.sfs", leaves, kd.node[kd.leaf_node[i]].block);
        if (sf_stream_read(p, &fr[i], &err)) {
            fprintf(stderr, "treevec: %s\n", err.msg);
            return 1;
        }
        fp[i] = &fr[i];
    }
    int W = fr[0].w;
    sf_mode mode = fr[0].mode;
    sf_chip_cfg cfg = {W, round};
    sf_frame expect;
    int any_sat = 0;
    if (sf_tree_composite(&kd, fp, front, mode, cfg, &expect, NULL, &any_sat, &err)) {
        fprintf(stderr, "treevec: %s\n", err.msg);
        return 1;
    }

    sf_chip_cyc *cm = calloc((size_t)NC, sizeof *cm);
    sf_chip_in *cin = calloc((size_t)NC, sizeof *cin);
    sf_chip_out *cout = calloc((size_t)NC, sizeof *cout);
    leaf_src *src = calloc((size_t)N, sizeof *src);
    for (int c = 0; c < NC; c++)
        if (sf_chip_cyc_init(&cm[c], cfg, 1, 0, &err)) {
            fprintf(stderr, "treevec: %s\n", err.msg);
            return 1;
        }
    uint64_t rng = seed * 0x2545f4914f6cdd1dull + 11;
    for (int i = 0; i < N; i++) {
        src[i].f = &fr[i];
        src[i].n = sf_frame_pixels(&fr[i]);
        src[i].rng = rng ^ (0x1234567ull * (uint64_t)(i + 1));
    }

    char path[4200];
    snprintf(path, sizeof path, "%s", out);
    if (mkdir(path, 0777) && errno != EEXIST) {
        fprintf(stderr, "treevec: %s: cannot create directory: %s\n", out, strerror(errno));
        return 1;
    }
    snprintf(path, sizeof path, "%s/in.hex", out);
    FILE *fin = fopen(path, "w");
    snprintf(path, sizeof path, "%s/exp.hex", out);
    FILE *fexp = fopen(path, "w");
    if (!fin || !fexp) {
        fprintf(stderr, "treevec: %s: cannot create vector files\n", out);
        return 1;
    }
    fprintf(fin, "// semiframe tree vectors (tb/icarus/treevec.c): inputs, one cycle a line; grid %s keep %s, %d leaves, "
                 "%d chips\n// rst cfg_zmode persp_en view_sign[2:0] _ node_front[%d:0] _ leaf %d..0: tvalid tuser "
                 "tlast _ m_tready _ s_axis_tdata[%d:0]\n",
            grid_s, keep_s, N, NC, NC - 1, N - 1, N * 4 * W - 1);
    fprintf(fexp, "// semiframe tree vectors: expected outputs, x = don't care\n// s_axis_tready[%d:0] _ m_tvalid "
                  "m_tuser m_tlast stat_sat stat_sync_err _ node_stat_sat[%d:0] _ node_stat_sync_err[%d:0] _ "
                  "m_tdata[%d:0]\n",
            N - 1, NC - 1, NC - 1, 4 * W - 1);

    size_t P = sf_frame_pixels(&expect), got = 0;
    long cycles = 0, idle_after = 0, bad = 0;
    int reset_seen = 0, zmode = mode == SF_MODE_Z;
    uint64_t sink = rng ^ 0x5151;
    /* per node: which chip input feeds from it */
    while (1) {
        int rst = cycles < 3;
        /* sources offer */
        for (int i = 0; i < N; i++)
            if (!rst && !src[i].offering && src[i].pos < src[i].n && !chance(&src[i].rng, gap)) {
                size_t p = src[i].pos;
                memcpy(src[i].cur.px, src[i].f->px + p * SF_LANES, sizeof src[i].cur.px);
                src[i].cur.user = p == 0;
                src[i].cur.last = (int)(p % (size_t)src[i].f->width) == src[i].f->width - 1;
                src[i].offering = 1;
            }
        int m_ready = !chance(&sink, bp);
        /* registered outputs first */
        for (int c = 0; c < NC; c++) {
            cin[c].rst = rst;
            sf_chip_cyc_eval(&cm[c], &cin[c], &cout[c]);
        }
        /* then every chip's inputs from its children and its parent */
        int *leaf_ready = calloc((size_t)N, sizeof *leaf_ready);
        for (int c = 0; c < NC; c++) {
            const sf_kd_node *nd = &kd.node[kd.chip_node[c]];
            sf_chip_in *in = &cin[c];
            in->cfg_zmode = zmode;
            in->cfg_b_front = front[c];
            for (int s = 0; s < 2; s++) {
                const sf_kd_node *ch = &kd.node[s ? nd->high : nd->low];
                int *valid = s ? &in->b_valid : &in->a_valid;
                sf_chip_beat *beat = s ? &in->b : &in->a;
                if (ch->leaf) {
                    *valid = src[ch->leaf_index].offering;
                    *beat = src[ch->leaf_index].cur;
                    leaf_ready[ch->leaf_index] = s ? cout[c].b_ready : cout[c].a_ready;
                } else {
                    *valid = cout[ch->chip].m_valid;
                    *beat = cout[ch->chip].m;
                    cin[ch->chip].m_ready = s ? cout[c].b_ready : cout[c].a_ready;
                }
            }
        }
        cin[0].m_ready = m_ready;
        /* the vector lines */
        fprintf(fin, "%d%d%d%d%d%d_", rst, zmode, persp, view_sign[2], view_sign[1], view_sign[0]);
        for (int c = NC - 1; c >= 0; c--)
            fputc('0' + node_front[c], fin);
        fputc('_', fin);
        for (int i = N - 1; i >= 0; i--)
            fprintf(fin, "%d%d%d", src[i].offering, src[i].offering && src[i].cur.user,
                    src[i].offering && src[i].cur.last);
        fprintf(fin, "_%d_", m_ready);
        for (int i = N - 1; i >= 0; i--) {
            static const uint32_t zero[SF_LANES];
            put_tdata(fin, src[i].offering ? src[i].cur.px : zero, W);
        }
        fputc('\n', fin);
        const sf_chip_out *r = &cout[0];
        for (int i = N - 1; i >= 0; i--)
            fputc('0' + leaf_ready[i], fexp);
        fputc('_', fexp);
        fputc('0' + r->m_valid, fexp);
        fputc(r->m_valid ? '0' + r->m.user : 'x', fexp);
        fputc(r->m_valid ? '0' + r->m.last : 'x', fexp);
        int or_sat = 0, or_sync = 0;
        for (int c = 0; c < NC; c++)
            or_sat |= cout[c].stat_sat, or_sync |= cout[c].stat_sync_err;
        fputc(reset_seen ? '0' + or_sat : 'x', fexp);
        fputc(reset_seen ? '0' + or_sync : 'x', fexp);
        fputc('_', fexp);
        for (int c = NC - 1; c >= 0; c--)
            fputc(reset_seen ? '0' + cout[c].stat_sat : 'x', fexp);
        fputc('_', fexp);
        for (int c = NC - 1; c >= 0; c--)
            fputc(reset_seen ? '0' + cout[c].stat_sync_err : 'x', fexp);
        fputc('_', fexp);
        if (r->m_valid) {
            uint32_t px[SF_LANES];
            memcpy(px, r->m.px, sizeof px);
            if ((long)got == flip && m_ready)
                px[0] ^= 1u;
            put_tdata(fexp, px, W);
        } else {
            for (int d = 0; d < W; d++)
                fputc('x', fexp);
        }
        fputc('\n', fexp);
        /* handshakes of the coming edge */
        if (r->m_valid && m_ready) {
            if (got >= P || memcmp(r->m.px, expect.px + got * SF_LANES, sizeof r->m.px) ||
                r->m.user != (got == 0) || r->m.last != (int)(got % (size_t)expect.width == (size_t)expect.width - 1))
                bad++;
            got++;
        }
        for (int i = 0; i < N; i++)
            if (src[i].offering && leaf_ready[i]) {
                src[i].offering = 0;
                src[i].pos++;
            }
        free(leaf_ready);
        for (int c = 0; c < NC; c++)
            sf_chip_cyc_step(&cm[c], &cin[c]);
        if (rst)
            reset_seen = 1;
        cycles++;
        if (got >= P && ++idle_after > 8)
            break;
        if (cycles > (long)(P * 20 + 1000)) {
            fprintf(stderr, "treevec: the model tree hung after %zu of %zu root beats\n", got, P);
            return 1;
        }
    }
    fclose(fin);
    fclose(fexp);
    if (bad) {
        fprintf(stderr, "treevec: %ld root beats of the cycle model differ from sf_tree_composite\n", bad);
        return 1;
    }
    snprintf(path, sizeof path, "%s/meta.txt", out);
    FILE *fm = fopen(path, "w");
    if (!fm) {
        fprintf(stderr, "treevec: %s: cannot create\n", path);
        return 1;
    }
    fprintf(fm, "W %d\nROUND %d\nN %d\nNC %d\nGRID %s\nKEEP %s\nCYCLES %ld\nBEATS_OUT %zu\n", W, round, N, NC, grid_s,
            keep_s, cycles, got);
    fclose(fm);
    printf("treevec: %s: %d leaves, %d chips, %ld cycles, %zu root beats (checked against sf_tree_composite)\n", out,
           N, NC, cycles, got);
    return 0;
}
