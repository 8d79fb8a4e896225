/* sfpy.c — the C model as a shared library for the cocotb bench (tb/cocotb/sfmodel.py
 * loads it with ctypes). Flat arguments only, so that the Python side never mirrors a
 * C struct: the chip's stream-level model (sf_chip_step) and the tree's per-pixel model
 * (sf_tree_pixel) with its front bits and leaf paths. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "sf_chip.h"
#include "sf_kd.h"
#include "sf_tree.h"

/* These are called through ctypes only: declared here for -Wmissing-prototypes. */
void *sfpy_chip_new(int w, int round, int tag_w);
int sfpy_chip_step(void *h, int have_a, const uint32_t *a_px, uint64_t a_user, int a_last, int have_b,
                   const uint32_t *b_px, uint64_t b_user, int b_last, uint32_t *out_px, uint64_t *out_user,
                   int *out_last);
int sfpy_chip_flags(void *h);
void sfpy_chip_free(void *h);
void *sfpy_tree_new(int gx, int gy, int gz);
void sfpy_tree_shape(void *h, int *nleaves, int *nchips, int *depth);
void sfpy_tree_fronts(void *h, int sx, int sy, int sz, unsigned char *front);
uint64_t sfpy_tree_leaf_path(void *h, int leaf, const unsigned char *front);
int sfpy_tree_pixel(void *h, const uint32_t *leaf_px, const unsigned char *front, int zmode, int w, int round,
                    uint32_t *out);
void sfpy_tree_free(void *h);

void *sfpy_chip_new(int w, int round, int tag_w)
{
    sf_chip_state *s = calloc(1, sizeof *s);
    if (s)
        sf_chip_reset(s, (sf_chip_cfg){w, round}, tag_w);
    return s;
}

/* One decision of the chip on the heads given (have_x = 0: no beat waiting); returns
 * SF_CHIP_POP_A | SF_CHIP_POP_B | SF_CHIP_JOINED bits, the joined beat in out_*. */
int sfpy_chip_step(void *h, int have_a, const uint32_t *a_px, uint64_t a_user, int a_last, int have_b,
                   const uint32_t *b_px, uint64_t b_user, int b_last, uint32_t *out_px, uint64_t *out_user,
                   int *out_last)
{
    sf_chip_beat a = {{0}, a_user, a_last}, b = {{0}, b_user, b_last}, o;
    memcpy(a.px, a_px, sizeof a.px);
    memcpy(b.px, b_px, sizeof b.px);
    memset(&o, 0, sizeof o);
    int r = sf_chip_step(h, have_a ? &a : NULL, have_b ? &b : NULL, &o);
    memcpy(out_px, o.px, sizeof o.px);
    *out_user = o.user;
    *out_last = o.last;
    return r;
}

/* bit 0 stat_sat, bit 1 stat_sync_err, bit 2 stat_drop */
int sfpy_chip_flags(void *h)
{
    const sf_chip_state *s = h;
    return (s->sat != 0) | (s->sync_err != 0) << 1 | (s->dropped != 0) << 2;
}

void sfpy_chip_free(void *h) { free(h); }

void *sfpy_tree_new(int gx, int gy, int gz)
{
    sf_kd *kd = calloc(1, sizeof *kd);
    sf_err err = {{0}};
    int grid[3] = {gx, gy, gz};
    if (kd && sf_kd_build(kd, grid, NULL, &err)) {
        free(kd);
        return NULL;
    }
    return kd;
}

void sfpy_tree_shape(void *h, int *nleaves, int *nchips, int *depth)
{
    const sf_kd *kd = h;
    *nleaves = kd->nleaves;
    *nchips = kd->nchips;
    *depth = kd->depth;
}

/* Parallel projection: each chip's front bit from the view direction's signs. */
void sfpy_tree_fronts(void *h, int sx, int sy, int sz, unsigned char *front)
{
    int sign[3] = {sx != 0, sy != 0, sz != 0};
    sf_tree_fronts(h, sign, 0, NULL, front);
}

uint64_t sfpy_tree_leaf_path(void *h, int leaf, const unsigned char *front)
{
    uint64_t bits = 0;
    sf_tree_leaf_path(h, leaf, front, &bits);
    return bits;
}

/* The root pixel of one pixel per leaf (leaf_px: nleaves x 4 lanes); returns the OR of
 * the chips' saturation. */
int sfpy_tree_pixel(void *h, const uint32_t *leaf_px, const unsigned char *front, int zmode, int w, int round,
                    uint32_t *out)
{
    const sf_kd *kd = h;
    const uint32_t **px = calloc((size_t)kd->nleaves, sizeof *px);
    uint32_t *scratch = calloc((size_t)kd->nnodes * SF_LANES, sizeof *scratch);
    unsigned char *sat = calloc((size_t)kd->nchips + 1, 1);
    int any = 0;
    if (px && scratch && sat) {
        for (int i = 0; i < kd->nleaves; i++)
            px[i] = leaf_px + (size_t)i * SF_LANES;
        sf_tree_pixel(kd, px, front, zmode ? SF_MODE_Z : SF_MODE_VOLUME, (sf_chip_cfg){w, round}, scratch, out, sat);
        for (int c = 0; c < kd->nchips; c++)
            any |= sat[c];
    } else {
        any = -1;
    }
    free(px);
    free(scratch);
    free(sat);
    return any;
}

void sfpy_tree_free(void *h)
{
    if (h)
        sf_kd_free(h);
    free(h);
}
