/* treevec.c — cycle-by-cycle test vectors for a small tree of chips (make vectors,
 * docs/vectors.md "Tree sets"): the chip vectors' idea (tb/icarus/chip_vec.c) for the
 * netlist `semiframe treegen` writes, replayed by tb/icarus/tree_replay_tb.v under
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
#include "sf_vec.h"

/* the project's generator (splitmix64, cmodel/sf_randframe.c) */
static uint64_t rng_next(uint64_t *s) { return sf_rand_next(s); }
static int chance(uint64_t *s, double p) { return p > 0 && (double)(rng_next(s) >> 11) * 0x1p-53 < p; }

static void usage(FILE *f)
{
    fprintf(f, "usage: treevec --grid G [--keep MASK] --leaves DIR --out DIR [--round R] [--view-sign BITS]\n"
               "               [--persp-en 0|1 --front-bits BITS] [--gap P] [--backpressure P] [--seed N]\n"
               "               [--tag-w T] [--frames K] [--flip-beat N]\n"
               "Vectors for the tree netlist of grid G (semiframe treegen --grid G --keep MASK): the kept\n"
               "blocks' frames DIR/block_NNNN.sfs as leaf streams with random gaps (P, default 0.2), the\n"
               "root under random backpressure (default 0.2). --flip-beat N flips bit 0 of root beat N's\n"
               "expected tdata (a canary: the replay must then fail). --frames K sends the frame K times (tags\n"
               "0, 1, ...); --tag-w T: the netlist's TAG_W (4). Format: docs/vectors.md.\n");
}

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

int main(int argc, char **argv)
{
    const char *grid_s = NULL, *keep_s = "all", *leaves = NULL, *out = NULL, *vs_s = "000", *fb_s = NULL;
    int round = 1, persp = 0;
    long flip = -1, tag_w = SF_TAG_W_DEFAULT, frames = 1;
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
        else if (!strcmp(a, "--tag-w") || !strcmp(a, "--frames")) {
            sf_err e;
            int tw = a[2] == 't';
            if (sf_parse_long(a, v, 1, tw ? 16 : 1000, tw ? &tag_w : &frames, &e)) {
                fprintf(stderr, "treevec: %s\n", e.msg);
                return 2;
            }
        } else {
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
    int tw = (int)tag_w, depth = kd.depth, leaf_tu = 3 + tw + depth, zmode = mode == SF_MODE_Z;
    if (leaf_tu > SF_TUSER_MAX_BITS) {
        fprintf(stderr, "treevec: a leaf tuser of %d bits (depth %d): more than %d\n", leaf_tu, depth,
                SF_TUSER_MAX_BITS);
        return 2;
    }
    unsigned tmask = (1u << tw) - 1;
    /* each leaf's SOF tuser without the tag: SOF, mode, the front bits on its way up */
    uint64_t *leaf_sof = calloc((size_t)N, sizeof *leaf_sof);
    for (int i = 0; i < N; i++) {
        uint64_t path;
        sf_tree_leaf_path(&kd, i, front, &path);
        leaf_sof[i] = sf_tuser(1, zmode, 0, 0, tw, path);
    }

    sf_chip_cyc *cm = calloc((size_t)NC, sizeof *cm);
    sf_chip_in *cin = calloc((size_t)NC, sizeof *cin);
    sf_chip_out *cout = calloc((size_t)NC, sizeof *cout);
    leaf_src *src = calloc((size_t)N, sizeof *src);
    int *leaf_ready = calloc((size_t)N, sizeof *leaf_ready);
    for (int c = 0; c < NC; c++)
        if (sf_chip_cyc_init(&cm[c], cfg, 1, 0, tw, &err)) {
            fprintf(stderr, "treevec: %s\n", err.msg);
            return 1;
        }
    uint64_t rng = seed * 0x2545f4914f6cdd1dull + 11;
    size_t P = sf_frame_pixels(&expect);
    for (int i = 0; i < N; i++) {
        src[i].f = &fr[i];
        src[i].n = P * (size_t)frames;
        src[i].rng = rng ^ (0x1234567ull * (uint64_t)(i + 1));
    }

    int nin = sf_vec_tree_ports(0, W, N, NC, tw, leaf_tu, NULL), nout = sf_vec_tree_ports(1, W, N, NC, tw, leaf_tu, NULL);
    sf_vec_port *pin = calloc((size_t)nin, sizeof *pin), *pout = calloc((size_t)nout, sizeof *pout);
    sf_vec_val *iv = calloc((size_t)nin, sizeof *iv), *ev = calloc((size_t)nout, sizeof *ev);
    if (!leaf_sof || !cm || !cin || !cout || !src || !leaf_ready || !pin || !pout || !iv || !ev) {
        fprintf(stderr, "treevec: out of memory\n");
        return 1;
    }
    sf_vec_tree_ports(0, W, N, NC, tw, leaf_tu, pin);
    sf_vec_tree_ports(1, W, N, NC, tw, leaf_tu, pout);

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
    fprintf(fin, "// semiframe tree vectors (docs/vectors.md): inputs, one cycle a line; grid %s keep %s, %d leaves, "
                 "%d chips; fields: meta.txt IN\n", grid_s, keep_s, N, NC);
    fprintf(fexp, "// semiframe tree vectors: expected outputs, x = don't care; fields: meta.txt OUT\n");

    size_t got = 0, total = P * (size_t)frames;
    long cycles = 0, idle_after = 0, bad = 0;
    int reset_seen = 0;
    uint64_t sink = rng ^ 0x5151;
    const sf_vec_val DC = {{0, 0}, ~0u};
    while (1) {
        int rst = cycles < 3;
        /* sources offer */
        for (int i = 0; i < N; i++)
            if (!rst && !src[i].offering && src[i].pos < src[i].n && !chance(&src[i].rng, gap)) {
                size_t p = src[i].pos % P, f = src[i].pos / P;
                memcpy(src[i].cur.px, src[i].f->px + p * SF_LANES, sizeof src[i].cur.px);
                src[i].cur.user = p == 0 ? leaf_sof[i] | (uint64_t)(f & tmask) << 3 : 0;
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
        for (int c = 0; c < NC; c++) {
            const sf_kd_node *nd = &kd.node[kd.chip_node[c]];
            sf_chip_in *in = &cin[c];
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
                beat->user = chip_in_tuser(beat->user, tw, nd->depth);
            }
        }
        cin[0].m_ready = m_ready;
        /* the vector lines, in the order of sf_vec_tree_ports */
        int k = 0;
        iv[k++] = (sf_vec_val){{(uint64_t)rst, 0}, 0};
        for (int i = N - 1; i >= 0; i--)
            iv[k++] = (sf_vec_val){{(uint64_t)src[i].offering, 0}, 0};
        for (int i = N - 1; i >= 0; i--)
            iv[k++] = (sf_vec_val){{(uint64_t)(src[i].offering && src[i].cur.last), 0}, 0};
        iv[k++] = (sf_vec_val){{(uint64_t)m_ready, 0}, 0};
        for (int i = N - 1; i >= 0; i--)
            iv[k++] = (sf_vec_val){{src[i].offering ? src[i].cur.user : 0, 0}, 0};
        for (int i = N - 1; i >= 0; i--) {
            static const uint32_t zero[SF_LANES];
            iv[k++] = sf_vec_tdata(src[i].offering ? src[i].cur.px : zero, W);
        }
        sf_vec_put_line(fin, pin, nin, iv);
        const sf_chip_out *r = &cout[0];
        for (k = 0; k < nout; k++)
            ev[k] = DC;
        if (reset_seen || rst) {
            k = 0;
            for (int i = N - 1; i >= 0; i--)
                ev[k++] = (sf_vec_val){{(uint64_t)leaf_ready[i], 0}, 0};
            ev[k++] = (sf_vec_val){{(uint64_t)r->m_valid, 0}, 0};
            if (r->m_valid)
                ev[k] = (sf_vec_val){{(uint64_t)r->m.last, 0}, 0};
            k++;
            if (reset_seen) {
                int or_sat = 0, or_sync = 0, or_drop = 0;
                for (int c = 0; c < NC; c++)
                    or_sat |= cout[c].stat_sat, or_sync |= cout[c].stat_sync_err, or_drop |= cout[c].stat_drop;
                ev[k] = (sf_vec_val){{(uint64_t)or_sat, 0}, 0};
                ev[k + 1] = (sf_vec_val){{(uint64_t)or_sync, 0}, 0};
                ev[k + 2] = (sf_vec_val){{(uint64_t)or_drop, 0}, 0};
                for (int c = NC - 1, j = 0; c >= 0; c--, j++) {
                    ev[k + 3 + j] = (sf_vec_val){{(uint64_t)cout[c].stat_sat, 0}, 0};
                    ev[k + 3 + NC + j] = (sf_vec_val){{(uint64_t)cout[c].stat_sync_err, 0}, 0};
                    ev[k + 3 + 2 * NC + j] = (sf_vec_val){{(uint64_t)cout[c].stat_drop, 0}, 0};
                }
            }
            k += 3 + 3 * NC;
            if (r->m_valid) {
                uint32_t px[SF_LANES];
                memcpy(px, r->m.px, sizeof px);
                if ((long)got == flip && m_ready)
                    px[0] ^= 1u;
                ev[k] = (sf_vec_val){{r->m.user, 0}, 0};
                ev[k + 1] = sf_vec_tdata(px, W);
            }
        }
        sf_vec_put_line(fexp, pout, nout, ev);
        /* handshakes of the coming edge */
        if (r->m_valid && m_ready) {
            size_t p = got % P;
            uint64_t eu = p == 0 ? sf_tuser(1, zmode, front[0], (unsigned)(got / P) & tmask, tw, 0) : 0;
            if (got >= total || memcmp(r->m.px, expect.px + p * SF_LANES, sizeof r->m.px) || r->m.user != eu ||
                r->m.last != (int)(p % (size_t)expect.width == (size_t)expect.width - 1))
                bad++;
            got++;
        }
        for (int i = 0; i < N; i++)
            if (src[i].offering && leaf_ready[i]) {
                src[i].offering = 0;
                src[i].pos++;
            }
        for (int c = 0; c < NC; c++)
            sf_chip_cyc_step(&cm[c], &cin[c]);
        if (rst)
            reset_seen = 1;
        cycles++;
        if (got >= total && ++idle_after > 8)
            break;
        if (cycles > (long)(total * 20 + 1000)) {
            fprintf(stderr, "treevec: the model tree hung after %zu of %zu root beats\n", got, total);
            return 1;
        }
    }
    int werr = ferror(fin) || ferror(fexp);
    werr |= fclose(fin) != 0;
    werr |= fclose(fexp) != 0;
    if (werr) {
        fprintf(stderr, "treevec: %s: write error\n", out);
        return 1;
    }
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
    fprintf(fm, "KIND tree\nW %d\nROUND %d\nN %d\nNC %d\nGRID %s\nKEEP %s\nTAG_W %d\nLEAF_TU %d\nCYCLES %ld\n"
                "BEATS_OUT %zu\n", W, round, N, NC, grid_s, keep_s, tw, leaf_tu, cycles, got);
    sf_vec_write_timing(fm, &SF_VEC_TIMING_DEFAULT);
    sf_vec_write_list(fm, "IN", pin, nin);
    sf_vec_write_list(fm, "OUT", pout, nout);
    if (fclose(fm)) {
        fprintf(stderr, "treevec: %s: write error\n", path);
        return 1;
    }
    printf("treevec: %s: %d leaves, %d chips, %ld cycles, %zu root beats in %ld frames (checked against "
           "sf_tree_composite)\n", out, N, NC, cycles, got, frames);
    return 0;
}
