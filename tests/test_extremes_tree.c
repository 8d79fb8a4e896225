/* test_extremes_tree.c — numerical extremes of the compositing tree (sf_tree.h over sf_kd.h).
 *
 * Every check looks at EVERY node of the tree (sf_tree_pixel leaves each node's output
 * in its scratch, one pixel per node index), not only at the root:
 *  1. identity: trees of up to 1024 fully transparent leaves give exactly C=0, T=1.0
 *     at every node; with ROUND=0 they do not (shown);
 *  2. identity with content: sparse content among transparent leaves — every node whose
 *     subtree holds no content is the identity, one content leaf passes unchanged, and
 *     the root equals the culled tree's root (DESIGN.md: culling is bit-identical);
 *  3. absorption: opaque and transparent leaves — every node equals the first opaque
 *     leaf of its subtree in front-to-back order, for 14 parallel views and 3 perspective
 *     eyes (on a block corner, inside, outside); ROUND=0 breaks it (shown); purely opaque
 *     trees are exact under both ROUND values (x*0 = 0 either way) and that is reported;
 *  4. the C <= 1-T invariant and no saturation at every node of random valid trees;
 *  5. drift: 1024 nearly transparent leaves (T in [0.99, 1]) against the EXACT composite
 *     of the same quantized leaves, computed in long double (error bound below), with a
 *     per-pixel a-posteriori error bound derived from "each rounded multiply adds at most
 *     1/2 LSB" (docs/error-model.md derives it) checked at every node for ROUND=1; the
 *     same bound is shown to be broken by ROUND=0, which stays inside its own (2 LSB per
 *     multiply, one-sided) bound.
 *
 * The exact reference: leaves are k/M, every node is f.C + k.C*f.T and f.T*k.T over
 * non-negative numbers, so each long double operation adds a relative error of at most
 * 2^-64 and a node of depth-h subtree carries at most 2*(number of operations below it)
 * such errors: < 4*1024*2^-64 ~ 2.2e-16 relative, i.e. < 4e-9 LSB even at W=24. The
 * checks allow 1e-6 LSB for it.
 * Budget: a few seconds under ASan+UBSan.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "extremes.h"
#include "sf_kd.h"
#include "sf_tree.h"

#define EXACT_MARGIN_LSB 1e-6

/* ---- views -------------------------------------------------------------------------- */

typedef struct view {
    const char *name;
    double dir[3];
    int persp;
    double eye[3]; /* in units of the volume size: eye = eye_frac * dims */
} view;

static const view VIEWS[] = {
    {"+x", {1, 0, 0}, 0, {0}},       {"-x", {-1, 0, 0}, 0, {0}},      {"+y", {0, 1, 0}, 0, {0}},
    {"-y", {0, -1, 0}, 0, {0}},      {"+z", {0, 0, 1}, 0, {0}},       {"-z", {0, 0, -1}, 0, {0}},
    {"+++", {1, 1, 1}, 0, {0}},      {"++-", {1, 1, -1}, 0, {0}},     {"+-+", {1, -1, 1}, 0, {0}},
    {"+--", {1, -1, -1}, 0, {0}},    {"-++", {-1, 1, 1}, 0, {0}},     {"-+-", {-1, 1, -1}, 0, {0}},
    {"--+", {-1, -1, 1}, 0, {0}},    {"---", {-1, -1, -1}, 0, {0}},
    /* the centre is a block corner on the root's split plane and many others */
    {"eye@corner", {0}, 1, {0.5, 0.5, 0.5}},
    {"eye@inside", {0}, 1, {0.3, 0.71, 0.55}},
    {"eye@outside", {0}, 1, {-0.7, 1.9, 3.2}},
};
#define NVIEWS ((int)(sizeof VIEWS / sizeof VIEWS[0]))

/* Front bits of every chip of kd for a view; dims = 4 voxels per block. */
static void view_fronts(const sf_kd *kd, const view *v, unsigned char *front)
{
    int dims[3];
    double eye[3];
    for (int a = 0; a < 3; a++) {
        dims[a] = 4 * kd->grid[a];
        eye[a] = v->eye[a] * dims[a];
    }
    sf_kd_fronts(kd, dims, v->dir, v->persp ? eye : NULL, front);
}

/* ---- a tree under test ------------------------------------------------------------- */

typedef struct tree {
    sf_kd kd;
    int npx;            /* pixels per leaf */
    uint32_t *leaf;     /* nleaves * npx * SF_LANES */
    uint32_t *scratch;  /* nnodes * SF_LANES: every node's output for one pixel */
    const uint32_t **px;
    unsigned char *front, *chip_sat;
} tree;

static int tree_open(tree *t, const int grid[3], const unsigned char *keep, int npx)
{
    sf_err err;
    memset(t, 0, sizeof *t);
    if (sf_kd_build(&t->kd, grid, keep, &err)) {
        check(0, "tree_build", "%s", err.msg);
        return -1;
    }
    t->npx = npx;
    t->leaf = calloc((size_t)t->kd.nleaves * (size_t)npx * SF_LANES, sizeof *t->leaf);
    t->scratch = calloc((size_t)t->kd.nnodes * SF_LANES, sizeof *t->scratch);
    t->px = calloc((size_t)t->kd.nleaves, sizeof *t->px);
    t->front = calloc((size_t)t->kd.nchips + 1, 1);
    t->chip_sat = calloc((size_t)t->kd.nchips + 1, 1);
    if (!t->leaf || !t->scratch || !t->px || !t->front || !t->chip_sat) {
        check(0, "tree_alloc", "out of memory");
        return -1;
    }
    return 0;
}

static void tree_close(tree *t)
{
    sf_kd_free(&t->kd);
    free(t->leaf);
    free(t->scratch);
    free(t->px);
    free(t->front);
    free(t->chip_sat);
}

static uint32_t *leaf_px(const tree *t, int leaf, int p)
{
    return t->leaf + ((size_t)leaf * (size_t)t->npx + (size_t)p) * SF_LANES;
}

/* Run the tree model on pixel p; afterwards node i's output is node_out(t, i). */
static void tree_run(tree *t, int p, sf_chip_cfg cfg, uint32_t root[SF_LANES])
{
    for (int i = 0; i < t->kd.nleaves; i++)
        t->px[i] = leaf_px(t, i, p);
    sf_tree_pixel(&t->kd, t->px, t->front, SF_MODE_VOLUME, cfg, t->scratch, root, t->chip_sat);
}

static const uint32_t *node_out(const tree *t, int node) { return t->scratch + (size_t)node * SF_LANES; }

static int px_eq(const uint32_t *a, const uint32_t *b) { return !memcmp(a, b, SF_LANES * sizeof *a); }

static void px_identity(uint32_t px[SF_LANES], int w)
{
    px[0] = px[1] = px[2] = 0;
    px[SF_LANE_T] = sf_max(w);
}

/* The scratch layout this test relies on: node i at scratch + i*SF_LANES, leaves copied
 * in, the root first. Checked once so a change in sf_tree.c is reported, not missed. */
static void check_scratch_layout(void)
{
    tree t;
    int grid[3] = {3, 2, 1};
    if (tree_open(&t, grid, NULL, 1))
        return;
    xr_rng r = {5};
    for (int i = 0; i < t.kd.nleaves; i++)
        xr_pixel(&r, 16, leaf_px(&t, i, 0));
    uint32_t root[SF_LANES];
    sf_chip_cfg cfg = {16, 1};
    tree_run(&t, 0, cfg, root);
    int ok = px_eq(root, node_out(&t, 0));
    for (int i = 0; i < t.kd.nleaves; i++)
        ok &= px_eq(node_out(&t, t.kd.leaf_node[i]), leaf_px(&t, i, 0));
    check(ok, "tree_scratch_layout", "sf_tree_pixel leaves node i's output at scratch[i*4] (root = node 0)");
    tree_close(&t);
}

/* ---- 1 + 2. identity ------------------------------------------------------------- */

/* Leaves: identity, except (with probability content_pct/100) a random valid leaf.
 * Returns the number of nodes x pixels x views that broke the identity rules; *root_bad
 * counts roots differing from the culled tree's root. */
static uint64_t identity_case(const int grid[3], int content_pct, int w, int round, int nviews, uint64_t *root_bad,
                              uint64_t *checked, uint64_t seed)
{
    tree t, c;
    uint64_t bad = 0;
    int npx = 8;
    *root_bad = 0;
    xr_rng r = {seed};
    int nb = grid[0] * grid[1] * grid[2];
    unsigned char *keep = calloc((size_t)nb, 1);
    if (!keep || tree_open(&t, grid, NULL, npx)) {
        free(keep);
        return 1;
    }
    for (int i = 0; i < t.kd.nleaves; i++)
        keep[t.kd.node[t.kd.leaf_node[i]].block] = (int)xr_upto(&r, 99) < content_pct;
    if (tree_open(&c, grid, keep, npx)) {
        tree_close(&t);
        free(keep);
        return 1;
    }
    /* content leaves get random valid pixels, the same ones in both trees (matched by
     * block id, not by position, so the test does not assume the leaf order survives) */
    int *leaf_of_block = calloc((size_t)nb, sizeof *leaf_of_block);
    for (int i = 0; i < t.kd.nleaves; i++) {
        int blk = t.kd.node[t.kd.leaf_node[i]].block;
        if (leaf_of_block)
            leaf_of_block[blk] = i;
        for (int p = 0; p < npx; p++) {
            if (keep[blk])
                xr_pixel(&r, w, leaf_px(&t, i, p));
            else
                px_identity(leaf_px(&t, i, p), w);
        }
    }
    for (int j = 0; j < c.kd.nleaves && leaf_of_block; j++)
        memcpy(leaf_px(&c, j, 0), leaf_px(&t, leaf_of_block[c.kd.node[c.kd.leaf_node[j]].block], 0),
               (size_t)npx * SF_LANES * sizeof(uint32_t));
    free(leaf_of_block);
    /* content count per node, and the one content leaf when there is exactly one */
    int *count = calloc((size_t)t.kd.nnodes, sizeof *count), *only = calloc((size_t)t.kd.nnodes, sizeof *only);
    for (int i = t.kd.nnodes - 1; i >= 0 && count && only; i--) {
        const sf_kd_node *n = &t.kd.node[i];
        if (n->leaf) {
            count[i] = keep[n->block] != 0;
            only[i] = n->leaf_index;
        } else {
            count[i] = count[n->low] + count[n->high];
            only[i] = count[n->low] ? only[n->low] : only[n->high];
        }
    }
    sf_chip_cfg cfg = {w, round};
    int any_content = 0;
    for (int i = 0; i < nb; i++)
        any_content |= keep[i];
    for (int vi = 0; vi < nviews && count && only; vi++) {
        view_fronts(&t.kd, &VIEWS[vi], t.front);
        view_fronts(&c.kd, &VIEWS[vi], c.front);
        for (int p = 0; p < npx; p++) {
            uint32_t root[SF_LANES], croot[SF_LANES], id[SF_LANES];
            px_identity(id, w);
            tree_run(&t, p, cfg, root);
            for (int i = 0; i < t.kd.nnodes; i++) {
                const uint32_t *o = node_out(&t, i);
                if (count[i] == 0)
                    bad += !px_eq(o, id);
                else if (count[i] == 1)
                    bad += !px_eq(o, leaf_px(&t, only[i], p));
                (*checked)++;
            }
            if (any_content) { /* culled tree: only the content leaves */
                tree_run(&c, p, cfg, croot);
                *root_bad += !px_eq(root, croot);
            }
        }
    }
    free(count);
    free(only);
    free(keep);
    tree_close(&t);
    tree_close(&c);
    return bad;
}

static void test_identity(void)
{
    static const int grids[][3] = {{1, 1, 1}, {1024, 1, 1}, {16, 8, 8}, {10, 10, 10}, {3, 5, 7}};
    static const int ws[] = {8, 16, 24};
    for (int g = 0; g < 5; g++)
        for (int wi = 0; wi < 3; wi++) {
            uint64_t rb, n1 = 0, n0 = 0;
            uint64_t b1 = identity_case(grids[g], 0, ws[wi], 1, 1, &rb, &n1, 11);
            check(b1 == 0, "tree_identity_exact", "%dx%dx%d W=%d ROUND=1: %llu of %llu node outputs not exactly "
                  "C=0 T=1.0", grids[g][0], grids[g][1], grids[g][2], ws[wi], (unsigned long long)b1,
                  (unsigned long long)n1);
            if (grids[g][0] * grids[g][1] * grids[g][2] > 1) {
                uint64_t b0 = identity_case(grids[g], 0, ws[wi], 0, 1, &rb, &n0, 11);
                check(b0 > 0, "tree_identity_round0_fails", "%dx%dx%d W=%d ROUND=0: %llu of %llu nodes drift off "
                      "the identity (the check can fail)", grids[g][0], grids[g][1], grids[g][2], ws[wi],
                      (unsigned long long)b0, (unsigned long long)n0);
            }
        }
    static const int sparse[][3] = {{16, 8, 8}, {3, 5, 7}, {10, 10, 10}};
    for (int g = 0; g < 3; g++)
        for (int wi = 0; wi < 3; wi += 1) {
            uint64_t rb1, rb0, n1 = 0, n0 = 0;
            uint64_t b1 = identity_case(sparse[g], 8, ws[wi], 1, NVIEWS, &rb1, &n1, 23 + (uint64_t)g);
            check(b1 == 0 && rb1 == 0, "tree_identity_sparse",
                  "%dx%dx%d W=%d ROUND=1, 8%% content, %d views: %llu of %llu nodes break identity/pass-through, "
                  "%llu roots differ from the culled tree", sparse[g][0], sparse[g][1], sparse[g][2], ws[wi], NVIEWS,
                  (unsigned long long)b1, (unsigned long long)n1, (unsigned long long)rb1);
            uint64_t b0 = identity_case(sparse[g], 8, ws[wi], 0, 3, &rb0, &n0, 23 + (uint64_t)g);
            check(b0 > 0 && rb0 > 0, "tree_identity_sparse_round0_fails",
                  "%dx%dx%d W=%d ROUND=0: %llu of %llu nodes and %llu roots differ (culling is not exact under "
                  "truncation; the check can fail)", sparse[g][0], sparse[g][1], sparse[g][2], ws[wi],
                  (unsigned long long)b0, (unsigned long long)n0, (unsigned long long)rb0);
        }
}

/* ---- 3. absorption ------------------------------------------------------------------ */

/* Leaves are opaque (T=0, random C) with probability opaque_pct/100, else identity.
 * Expected at every node: the first opaque leaf of its subtree front to back. */
static uint64_t absorb_case(const int grid[3], int opaque_pct, int w, int round, uint64_t *checked, uint64_t seed)
{
    tree t;
    uint64_t bad = 0;
    int npx = 4;
    xr_rng r = {seed};
    if (tree_open(&t, grid, NULL, npx))
        return 1;
    unsigned char *opaque = calloc((size_t)t.kd.nleaves, 1);
    int *first = calloc((size_t)t.kd.nnodes, sizeof *first);
    if (!opaque || !first) {
        free(opaque);
        free(first);
        tree_close(&t);
        return 1;
    }
    uint32_t m = sf_max(w);
    for (int i = 0; i < t.kd.nleaves; i++) {
        opaque[i] = (int)xr_upto(&r, 99) < opaque_pct;
        for (int p = 0; p < npx; p++) {
            uint32_t *px = leaf_px(&t, i, p);
            if (opaque[i]) {
                for (int c = 0; c < 3; c++)
                    px[c] = (xr_next(&r) & 1) ? m : xr_upto(&r, m);
                px[SF_LANE_T] = 0;
            } else
                px_identity(px, w);
        }
    }
    sf_chip_cfg cfg = {w, round};
    for (int vi = 0; vi < NVIEWS; vi++) {
        view_fronts(&t.kd, &VIEWS[vi], t.front);
        for (int i = t.kd.nnodes - 1; i >= 0; i--) { /* symbolic: which leaf shows through */
            const sf_kd_node *n = &t.kd.node[i];
            if (n->leaf) {
                first[i] = opaque[n->leaf_index] ? n->leaf_index : -1;
            } else {
                int fr = t.front[n->chip] ? n->high : n->low, bk = t.front[n->chip] ? n->low : n->high;
                first[i] = first[fr] >= 0 ? first[fr] : first[bk];
            }
        }
        for (int p = 0; p < npx; p++) {
            uint32_t root[SF_LANES], id[SF_LANES];
            px_identity(id, w);
            tree_run(&t, p, cfg, root);
            for (int i = 0; i < t.kd.nnodes; i++) {
                bad += !px_eq(node_out(&t, i), first[i] >= 0 ? leaf_px(&t, first[i], p) : id);
                (*checked)++;
            }
        }
    }
    free(opaque);
    free(first);
    tree_close(&t);
    return bad;
}

static void test_absorption(void)
{
    static const int grids[][3] = {{16, 8, 8}, {10, 10, 10}, {2, 3, 5}, {1024, 1, 1}};
    static const int ws[] = {8, 16, 24};
    for (int g = 0; g < 4; g++)
        for (int wi = 0; wi < 3; wi++) {
            uint64_t n = 0;
            uint64_t b1 = absorb_case(grids[g], 30, ws[wi], 1, &n, 31 + (uint64_t)g);
            check(b1 == 0, "tree_absorption_exact", "%dx%dx%d W=%d ROUND=1, 30%% opaque leaves, %d views: %llu of "
                  "%llu nodes differ from the first opaque leaf of their subtree", grids[g][0], grids[g][1],
                  grids[g][2], ws[wi], NVIEWS, (unsigned long long)b1, (unsigned long long)n);
            uint64_t n0 = 0;
            uint64_t b0 = absorb_case(grids[g], 30, ws[wi], 0, &n0, 31 + (uint64_t)g);
            check(b0 > 0, "tree_absorption_round0_fails", "%dx%dx%d W=%d ROUND=0: %llu of %llu nodes differ "
                  "(transparent fronts dim the colour under truncation; the check can fail)", grids[g][0],
                  grids[g][1], grids[g][2], ws[wi], (unsigned long long)b0, (unsigned long long)n0);
        }
    /* All leaves opaque: out = F.C + mul(K.C, 0) = F.C, T = mul(0, .) = 0 — exact even
     * when truncating, since x*0 = 0 in both modes. Stated, and checked for both. */
    int g[3] = {16, 8, 8};
    for (int round = 1; round >= 0; round--) {
        uint64_t n = 0;
        uint64_t b = absorb_case(g, 100, 16, round, &n, 77);
        check(b == 0, "tree_absorption_all_opaque", "16x8x8 W=16 ROUND=%d, all leaves opaque: %llu of %llu nodes "
              "differ from their front-most leaf (exact under truncation too: x*0 = 0)", round,
              (unsigned long long)b, (unsigned long long)n);
    }
}

/* ---- 4. invariant at every node ---------------------------------------------------- */

static void test_invariant_nodes(void)
{
    static const int grids[][3] = {{10, 10, 10}, {16, 8, 8}, {5, 1, 3}};
    static const int ws[] = {8, 16, 24};
    for (int round = 1; round >= 0; round--) {
        uint64_t nodes = 0, viol = 0, sat = 0;
        for (int g = 0; g < 3; g++)
            for (int wi = 0; wi < 3; wi++) {
                tree t;
                xr_rng r = {1000 + (uint64_t)(g * 3 + wi)};
                if (tree_open(&t, grids[g], NULL, 16))
                    return;
                for (int i = 0; i < t.kd.nleaves; i++)
                    for (int p = 0; p < t.npx; p++)
                        xr_pixel(&r, ws[wi], leaf_px(&t, i, p));
                sf_chip_cfg cfg = {ws[wi], round};
                for (int vi = 0; vi < NVIEWS; vi += 4) {
                    view_fronts(&t.kd, &VIEWS[vi], t.front);
                    memset(t.chip_sat, 0, (size_t)t.kd.nchips + 1);
                    for (int p = 0; p < t.npx; p++) {
                        uint32_t root[SF_LANES];
                        tree_run(&t, p, cfg, root);
                        for (int i = 0; i < t.kd.nnodes; i++, nodes++)
                            viol += !xr_valid(node_out(&t, i), ws[wi]);
                    }
                    for (int c = 0; c < t.kd.nchips; c++)
                        sat += t.chip_sat[c];
                }
                tree_close(&t);
            }
        check(viol == 0 && sat == 0, "tree_invariant_every_node",
              "ROUND=%d: %llu node outputs of random valid trees (1000/1024/15 leaves, W 8/16/24, 5 views): %llu "
              "with C > 1-T, %llu chips saturated", round, (unsigned long long)nodes, (unsigned long long)viol,
              (unsigned long long)sat);
    }
}

/* ---- 5. drift against the exact composite -------------------------------------------- */

typedef struct drift_stats {
    double max_c, max_t;        /* max |error| in LSB over every node */
    double root_c, root_t;      /* max |error| in LSB at the root */
    double mean_c, mean_t;      /* mean signed error, root only */
    double mabs_c, mabs_t;      /* mean |error|, root only */
    double bound_c, bound_t;    /* largest a-posteriori bound at the root */
    uint64_t over_half;         /* lanes (any node) beyond the 1/2-LSB-per-multiply bound */
    uint64_t over_own;          /* lanes beyond the bound of the rounding in use */
    uint64_t positive;          /* lanes with error > margin (ROUND=0 must never overshoot) */
    double max_ref_diff;        /* |long double root - sf_tree_composite_ref root| */
    uint64_t lanes;
} drift_stats;

/* Leaves for the drift check: T in [0.99, 1], C up to 1-T, from seed. */
static void drift_leaves(tree *t, int w, int npx, uint64_t seed)
{
    xr_rng r = {seed};
    uint32_t m = sf_max(w);
    for (int i = 0; i < t->kd.nleaves; i++)
        for (int p = 0; p < npx; p++) {
            uint32_t *px = leaf_px(t, i, p);
            px[SF_LANE_T] = sf_unorm(0.99 + 0.01 * xr_unit(&r), w);
            for (int c = 0; c < 3; c++)
                px[c] = xr_upto(&r, m - px[SF_LANE_T]);
        }
}

/* Node i at pixel p (its children done: nodes go from the last to the root): the
 * exact value into ex, and the bounds B into bh (r = 1/2 LSB) and bo (r = ro, the
 * rounding in use), all SF_LANES a node; m is the lanes' 1.0. */
static void exact_node(tree *t, int i, int p, uint32_t m, long double *ex, double *bh, double *bo, double ro)
{
    const sf_kd_node *n = &t->kd.node[i];
    const long double M = (long double)m;
    const double rh = 0.5;
    long double *e = ex + (size_t)i * SF_LANES;
    double *h = bh + (size_t)i * SF_LANES, *o = bo + (size_t)i * SF_LANES;
    if (n->leaf) {
        for (int l = 0; l < SF_LANES; l++) {
            e[l] = (long double)leaf_px(t, n->leaf_index, p)[l] / M;
            h[l] = o[l] = 0.0;
        }
    } else {
        int fi = t->front[n->chip] ? n->high : n->low, ki = t->front[n->chip] ? n->low : n->high;
        const long double *ef = ex + (size_t)fi * SF_LANES, *ek = ex + (size_t)ki * SF_LANES;
        const double *hf = bh + (size_t)fi * SF_LANES, *hk = bh + (size_t)ki * SF_LANES;
        const double *of = bo + (size_t)fi * SF_LANES, *ok_ = bo + (size_t)ki * SF_LANES;
        double tf = (double)node_out(t, fi)[SF_LANE_T] / (double)m; /* computed front T */
        double tk = (double)ek[SF_LANE_T];
        for (int c = 0; c < 3; c++) {
            e[c] = ef[c] + ek[c] * ef[SF_LANE_T];
            h[c] = hf[c] + tf * hk[c] + (double)ek[c] * hf[SF_LANE_T] + rh;
            o[c] = of[c] + tf * ok_[c] + (double)ek[c] * of[SF_LANE_T] + ro;
        }
        e[SF_LANE_T] = ef[SF_LANE_T] * ek[SF_LANE_T];
        h[SF_LANE_T] = tf * hk[SF_LANE_T] + tk * hf[SF_LANE_T] + rh;
        o[SF_LANE_T] = tf * ok_[SF_LANE_T] + tk * of[SF_LANE_T] + ro;
    }
}

/* For every pixel: the fixed-point tree (sf_tree_pixel), the exact tree in long double,
 * and two a-posteriori bounds on |fixed - exact| carried up the tree (in LSB):
 *   B_T = Tf*B_T(k) + tk*B_T(f) + r,  B_C = B_C(f) + Tf*B_C(k) + ck*B_T(f) + r
 * with Tf the computed front transparency, tk, ck the exact back values, r the largest
 * error of one multiply: 1/2 LSB for ROUND=1, 2 LSB for ROUND=0 (docs/error-model.md). */
static drift_stats drift_case(const int grid[3], int w, int round, int npx, uint64_t seed)
{
    drift_stats s;
    memset(&s, 0, sizeof s);
    tree t;
    if (tree_open(&t, grid, NULL, npx))
        return s;
    uint32_t m = sf_max(w);
    drift_leaves(&t, w, npx, seed);
    view_fronts(&t.kd, &VIEWS[6], t.front); /* a diagonal view: every split has a direction */
    size_t nn = (size_t)t.kd.nnodes;
    long double *ex = malloc(nn * SF_LANES * sizeof *ex);
    double *bh = malloc(nn * SF_LANES * sizeof *bh), *bo = malloc(nn * SF_LANES * sizeof *bo);
    double **dleaf = malloc((size_t)t.kd.nleaves * sizeof *dleaf), *dref = malloc((size_t)npx * SF_LANES * sizeof *dref);
    int ok = ex && bh && bo && dleaf && dref;
    for (int i = 0; ok && i < t.kd.nleaves; i++) {
        dleaf[i] = malloc((size_t)npx * SF_LANES * sizeof **dleaf);
        ok = dleaf[i] != NULL;
        for (int p = 0; ok && p < npx; p++)
            for (int l = 0; l < SF_LANES; l++)
                dleaf[i][p * SF_LANES + l] = sf_unorm_to_double(leaf_px(&t, i, p)[l], w);
    }
    sf_err err;
    if (ok && sf_tree_composite_ref(&t.kd, (const double *const *)dleaf, (size_t)npx, t.front, SF_MODE_VOLUME, dref,
                                    &err)) {
        check(0, "drift_ref", "%s", err.msg);
        ok = 0;
    }
    const long double M = (long double)m;
    const double ro = round ? 0.5 : 2.0;
    sf_chip_cfg cfg = {w, round};
    double sum_c = 0, sum_t = 0, sabs_c = 0, sabs_t = 0;
    for (int p = 0; ok && p < npx; p++) {
        uint32_t root[SF_LANES];
        tree_run(&t, p, cfg, root);
        for (int i = (int)nn - 1; i >= 0; i--) {
            exact_node(&t, i, p, m, ex, bh, bo, ro);
            const long double *e = ex + (size_t)i * SF_LANES;
            const double *h = bh + (size_t)i * SF_LANES, *o = bo + (size_t)i * SF_LANES;
            const uint32_t *fx = node_out(&t, i);
            for (int l = 0; l < SF_LANES; l++) {
                double d = (double)((long double)fx[l] - e[l] * M); /* error in LSB */
                s.over_half += fabs(d) > h[l] + EXACT_MARGIN_LSB;
                s.over_own += fabs(d) > o[l] + EXACT_MARGIN_LSB;
                s.positive += d > EXACT_MARGIN_LSB;
                if (l < 3 && fabs(d) > s.max_c)
                    s.max_c = fabs(d);
                if (l == SF_LANE_T && fabs(d) > s.max_t)
                    s.max_t = fabs(d);
                if (i == 0) {
                    if (l < 3 && fabs(d) > s.root_c)
                        s.root_c = fabs(d);
                    if (l == SF_LANE_T && fabs(d) > s.root_t)
                        s.root_t = fabs(d);
                    if (l < 3) {
                        sum_c += d;
                        sabs_c += fabs(d);
                        if (o[l] > s.bound_c)
                            s.bound_c = o[l];
                    } else {
                        sum_t += d;
                        sabs_t += fabs(d);
                        if (o[l] > s.bound_t)
                            s.bound_t = o[l];
                    }
                    double rd = fabs((double)e[l] - dref[(size_t)p * SF_LANES + (size_t)l]);
                    if (rd > s.max_ref_diff)
                        s.max_ref_diff = rd;
                }
                s.lanes++;
            }
        }
    }
    s.mean_c = sum_c / (3.0 * npx);
    s.mean_t = sum_t / npx;
    s.mabs_c = sabs_c / (3.0 * npx);
    s.mabs_t = sabs_t / npx;
    for (int i = 0; dleaf && i < t.kd.nleaves; i++)
        free(dleaf[i]);
    free(dleaf);
    free(dref);
    free(ex);
    free(bh);
    free(bo);
    tree_close(&t);
    return s;
}

static void test_drift(void)
{
    int grid[3] = {16, 8, 8}; /* 1024 leaves, depth 10 */
    static const int ws[] = {8, 10, 12, 16, 24};
    const int n = 1024;
    for (int wi = 0; wi < 5; wi++) {
        drift_stats s1 = drift_case(grid, ws[wi], 1, 256, 500 + (uint64_t)wi);
        drift_stats s0 = drift_case(grid, ws[wi], 0, 256, 500 + (uint64_t)wi);
        /* a-priori bounds (docs/error-model.md): |dT| <= (N-1)/2, |dC| <= N-1 LSB */
        check(s1.over_half == 0 && s1.max_t <= (n - 1) / 2.0 && s1.max_c <= n - 1.0, "tree_drift_round1",
              "W=%d 1024 leaves T in [0.99,1]: root error C max %.3f mean %+.4f mean|.| %.3f LSB, T max %.3f mean "
              "%+.4f mean|.| %.3f LSB (any node: C max %.3f, T max %.3f); a-posteriori bound at root C %.2f T %.2f "
              "LSB; lanes over the bound %llu of %llu (every node)",
              ws[wi], s1.root_c, s1.mean_c, s1.mabs_c, s1.root_t, s1.mean_t, s1.mabs_t, s1.max_c, s1.max_t,
              s1.bound_c, s1.bound_t, (unsigned long long)s1.over_half, (unsigned long long)s1.lanes);
        check(s0.over_own == 0 && s0.positive == 0, "tree_drift_round0_own_bound",
              "W=%d ROUND=0: root error C max %.3f mean %+.4f LSB, T max %.3f mean %+.4f LSB (any node: C max %.3f, "
              "T max %.3f); never above exact (%llu lanes), inside the 2-LSB-per-multiply bound (C %.2f T %.2f LSB at "
              "root; %llu over)",
              ws[wi], s0.root_c, s0.mean_c, s0.root_t, s0.mean_t, s0.max_c, s0.max_t, (unsigned long long)s0.positive,
              s0.bound_c, s0.bound_t, (unsigned long long)s0.over_own);
        check(s0.over_half > 0, "tree_drift_round0_breaks_round1_bound",
              "W=%d ROUND=0: %llu of %llu lanes exceed the ROUND=1 (1/2 LSB per multiply) bound (the check can "
              "fail)", ws[wi], (unsigned long long)s0.over_half, (unsigned long long)s0.lanes);
        check(s1.max_ref_diff < 1e-12, "tree_drift_refs_agree",
              "W=%d: long double exact root vs sf_tree_composite_ref (double): max difference %.3g", ws[wi],
              s1.max_ref_diff);
    }
}

int main(int argc, char **argv)
{
    if (argc > 1) {
        if (!strcmp(argv[1], "--help")) {
            printf("usage: test_extremes_tree\n"
                   "Numerical extremes of the compositing tree at every node: identity, absorption,\n"
                   "the C <= 1-T invariant, and drift over 1024 nearly transparent leaves against the\n"
                   "exact composite. Prints PASS/FAIL lines; exits non-zero on any failure.\n");
            return 0;
        }
        fprintf(stderr, "%s: unknown argument (try --help)\n", argv[1]);
        return 2;
    }
    check_scratch_layout();
    test_identity();
    test_absorption();
    test_invariant_nodes();
    test_drift();
    return check_exit();
}
