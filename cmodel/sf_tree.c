/* sf_tree.c — the C model of the compositing tree, bit-exact and double (see sf_tree.h).
 *
 * Both composites walk the nodes in reverse preorder: in preorder every child comes
 * after its parent, so walking backwards finishes both children of a chip before the
 * chip itself, with no recursion and one scratch pixel per node. */
#include "sf_tree.h"

#include <stdlib.h>
#include <string.h>

void sf_tree_fronts(const sf_kd *kd, const int view_sign[3], int persp_en, const unsigned char *node_front,
                    unsigned char *front)
{
    for (int c = 0; c < kd->nchips; c++) {
        const sf_kd_node *n = &kd->node[kd->chip_node[c]];
        front[c] = (unsigned char)(persp_en ? (node_front[c] != 0) : (view_sign[n->axis] != 0));
    }
}

void sf_tree_pixel(const sf_kd *kd, const uint32_t *const *leaf_px, const unsigned char *front, sf_mode mode,
                   sf_chip_cfg cfg, uint32_t *scratch, uint32_t out[SF_LANES], unsigned char *chip_sat)
{
    for (int i = kd->nnodes - 1; i >= 0; i--) {
        const sf_kd_node *n = &kd->node[i];
        uint32_t *v = scratch + (size_t)i * SF_LANES;
        if (n->leaf) {
            memcpy(v, leaf_px[n->leaf_index], SF_LANES * sizeof *v);
            continue;
        }
        int sat = 0;
        sf_chip_pixel(scratch + (size_t)n->low * SF_LANES, scratch + (size_t)n->high * SF_LANES, front[n->chip],
                      mode, cfg, v, &sat);
        if (sat && chip_sat)
            chip_sat[n->chip] = 1;
    }
    memcpy(out, scratch, SF_LANES * sizeof *out);
}

/* All leaves must agree with each other and with the requested mode and W. */
static int check_leaves(const sf_kd *kd, const sf_frame *const *leaves, sf_mode mode, sf_chip_cfg cfg, sf_err *err)
{
    if (cfg.w < SF_W_MIN || cfg.w > SF_W_MAX)
        return sf_err_set(err, "tree: lane width W=%d is outside %d..%d", cfg.w, SF_W_MIN, SF_W_MAX);
    const sf_frame *f0 = leaves[0];
    for (int i = 0; i < kd->nleaves; i++) {
        const sf_frame *f = leaves[i];
        int block = kd->node[kd->leaf_node[i]].block;
        if (!f || !f->px)
            return sf_err_set(err, "leaf %d (block %d): no frame", i, block);
        if (f->width != f0->width || f->height != f0->height)
            return sf_err_set(err, "leaf %d (block %d): image %dx%d, but leaf 0 is %dx%d", i, block, f->width,
                              f->height, f0->width, f0->height);
        if (f->w != cfg.w)
            return sf_err_set(err, "leaf %d (block %d): W=%d, but the tree is W=%d", i, block, f->w, cfg.w);
        if (f->mode != mode)
            return sf_err_set(err, "leaf %d (block %d): %s mode, but the tree runs in %s mode", i, block,
                              f->mode == SF_MODE_Z ? "Z" : "volume", mode == SF_MODE_Z ? "Z" : "volume");
    }
    return 0;
}

int sf_tree_composite(const sf_kd *kd, const sf_frame *const *leaves, const unsigned char *front, sf_mode mode,
                      sf_chip_cfg cfg, sf_frame *out, unsigned char *chip_sat, int *any_sat, sf_err *err)
{
    memset(out, 0, sizeof *out);
    if (kd->nleaves < 1)
        return sf_err_set(err, "tree: no leaves");
    if (check_leaves(kd, leaves, mode, cfg, err))
        return -1;
    if (sf_frame_init(out, leaves[0]->width, leaves[0]->height, cfg.w, mode, err))
        return -1;
    uint32_t *scratch = malloc((size_t)kd->nnodes * SF_LANES * sizeof *scratch);
    const uint32_t **px = malloc((size_t)kd->nleaves * sizeof *px);
    if (!scratch || !px) {
        free(scratch);
        free(px);
        sf_frame_free(out);
        return sf_err_set(err, "tree: out of memory");
    }
    if (chip_sat)
        memset(chip_sat, 0, (size_t)kd->nchips);
    size_t np = sf_frame_pixels(out);
    for (size_t p = 0; p < np; p++) {
        for (int i = 0; i < kd->nleaves; i++)
            px[i] = leaves[i]->px + p * SF_LANES;
        sf_tree_pixel(kd, px, front, mode, cfg, scratch, out->px + p * SF_LANES, chip_sat);
    }
    if (any_sat) {
        *any_sat = 0;
        for (int c = 0; chip_sat && c < kd->nchips; c++)
            *any_sat |= chip_sat[c];
    }
    free(scratch);
    free(px);
    return 0;
}

int sf_tree_composite_ref(const sf_kd *kd, const double *const *leaves, size_t npixels, const unsigned char *front,
                          sf_mode mode, double *out, sf_err *err)
{
    if (kd->nleaves < 1)
        return sf_err_set(err, "tree: no leaves");
    double *scratch = malloc((size_t)kd->nnodes * SF_LANES * sizeof *scratch);
    if (!scratch)
        return sf_err_set(err, "tree: out of memory");
    for (size_t p = 0; p < npixels; p++) {
        for (int i = kd->nnodes - 1; i >= 0; i--) {
            const sf_kd_node *n = &kd->node[i];
            double *v = scratch + (size_t)i * SF_LANES;
            if (n->leaf) {
                memcpy(v, leaves[n->leaf_index] + p * SF_LANES, SF_LANES * sizeof *v);
                continue;
            }
            const double *a = scratch + (size_t)n->low * SF_LANES, *b = scratch + (size_t)n->high * SF_LANES;
            const double *f = front[n->chip] ? b : a, *k = front[n->chip] ? a : b;
            if (mode == SF_MODE_Z)
                memcpy(v, k[SF_LANE_Z] < f[SF_LANE_Z] ? k : f, SF_LANES * sizeof *v);
            else
                sf_over_ref(f, k, v);
        }
        memcpy(out + p * SF_LANES, scratch, SF_LANES * sizeof *out);
    }
    free(scratch);
    return 0;
}

void sf_frame_to_double(const sf_frame *f, double *out)
{
    size_t nl = sf_frame_pixels(f) * SF_LANES;
    for (size_t i = 0; i < nl; i++)
        out[i] = sf_unorm_to_double(f->px[i], f->w);
}

int sf_tree_leaf_path(const sf_kd *kd, int leaf, const unsigned char *front, uint64_t *bits)
{
    int d = 0;
    *bits = 0;
    for (int k = kd->node[kd->leaf_node[leaf]].parent; k >= 0 && d < 64; k = kd->node[k].parent, d++)
        if (front[kd->node[k].chip])
            *bits |= 1ull << d;
    return d;
}
