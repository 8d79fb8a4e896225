/* sf_kd.c — building the k-d hierarchy of blocks (see sf_kd.h for the rules). */
#include "sf_kd.h"

#include <stdlib.h>
#include <string.h>

/* Does region [lo,hi) of the grid contain a kept block? */
static int region_kept(const int grid[3], const unsigned char *keep, const int lo[3], const int hi[3])
{
    if (!keep)
        return 1;
    for (int z = lo[2]; z < hi[2]; z++)
        for (int y = lo[1]; y < hi[1]; y++)
            for (int x = lo[0]; x < hi[0]; x++)
                if (keep[x + grid[0] * (y + grid[1] * z)])
                    return 1;
    return 0;
}

/* Append the subtree of region [lo,hi) in preorder; returns its node index. The
 * region is known to hold a kept block. A split with one empty side is skipped
 * (the node collapses into the kept side). */
static int build(sf_kd *kd, const unsigned char *keep, const int lo[3], const int hi[3], int parent, int depth)
{
    int n[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    if (n[0] == 1 && n[1] == 1 && n[2] == 1) {
        int id = kd->nnodes++;
        sf_kd_node *nd = &kd->node[id];
        memset(nd, 0, sizeof *nd);
        nd->leaf = 1;
        nd->block = lo[0] + kd->grid[0] * (lo[1] + kd->grid[1] * lo[2]);
        nd->leaf_index = kd->nleaves;
        kd->leaf_node[kd->nleaves++] = id;
        nd->chip = nd->axis = nd->split_block = nd->low = nd->high = -1;
        nd->parent = parent;
        nd->depth = depth;
        memcpy(nd->glo, lo, sizeof nd->glo);
        memcpy(nd->ghi, hi, sizeof nd->ghi);
        return id;
    }
    int axis = 0;
    for (int a = 1; a < 3; a++)
        if (n[a] > n[axis])
            axis = a;
    int mid = lo[axis] + n[axis] / 2;
    int llo[3], lhi[3], hlo[3], hhi[3];
    memcpy(llo, lo, sizeof llo);
    memcpy(lhi, hi, sizeof lhi);
    memcpy(hlo, lo, sizeof hlo);
    memcpy(hhi, hi, sizeof hhi);
    lhi[axis] = mid;
    hlo[axis] = mid;
    int lk = region_kept(kd->grid, keep, llo, lhi), hk = region_kept(kd->grid, keep, hlo, hhi);
    if (!lk)
        return build(kd, keep, hlo, hhi, parent, depth);
    if (!hk)
        return build(kd, keep, llo, lhi, parent, depth);

    int id = kd->nnodes++;
    sf_kd_node *nd = &kd->node[id];
    memset(nd, 0, sizeof *nd);
    nd->leaf = 0;
    nd->block = nd->leaf_index = -1;
    nd->chip = kd->nchips;
    kd->chip_node[kd->nchips++] = id;
    nd->axis = axis;
    nd->split_block = mid;
    nd->parent = parent;
    nd->depth = depth;
    memcpy(nd->glo, lo, sizeof nd->glo);
    memcpy(nd->ghi, hi, sizeof nd->ghi);
    /* node[] is allocated for the whole tree up front, so nd stays valid here */
    nd->low = build(kd, keep, llo, lhi, id, depth + 1);
    nd->high = build(kd, keep, hlo, hhi, id, depth + 1);
    return id;
}

int sf_kd_build(sf_kd *kd, const int grid[3], const unsigned char *keep, sf_err *err)
{
    memset(kd, 0, sizeof *kd);
    for (int a = 0; a < 3; a++)
        if (grid[a] <= 0)
            return sf_err_set(err, "block grid %dx%dx%d: every count must be at least 1", grid[0], grid[1], grid[2]);
    long long nb = (long long)grid[0] * grid[1] * grid[2];
    if (nb > SF_KD_MAX_BLOCKS)
        return sf_err_set(err, "block grid %dx%dx%d: %lld blocks, more than the %d supported", grid[0], grid[1],
                          grid[2], nb, SF_KD_MAX_BLOCKS);
    memcpy(kd->grid, grid, sizeof kd->grid);
    kd->nblocks = (int)nb;
    unsigned char *keep_one = NULL;
    if (keep) {
        int any = 0;
        for (int i = 0; i < kd->nblocks && !any; i++)
            any = keep[i] != 0;
        if (!any) {
            keep_one = calloc((size_t)kd->nblocks, 1);
            if (!keep_one)
                return sf_err_set(err, "k-d hierarchy: out of memory");
            keep_one[0] = 1;
            keep = keep_one;
        }
    }
    kd->node = calloc((size_t)(2 * kd->nblocks), sizeof *kd->node);
    kd->leaf_node = calloc((size_t)kd->nblocks, sizeof *kd->leaf_node);
    kd->chip_node = calloc((size_t)kd->nblocks, sizeof *kd->chip_node);
    if (!kd->node || !kd->leaf_node || !kd->chip_node) {
        free(keep_one);
        sf_kd_free(kd);
        return sf_err_set(err, "k-d hierarchy: out of memory");
    }
    int lo[3] = {0, 0, 0};
    build(kd, keep, lo, grid, -1, 0);
    free(keep_one);
    int depth = 0;
    for (int i = 0; i < kd->nnodes; i++)
        if (kd->node[i].depth > depth)
            depth = kd->node[i].depth;
    kd->depth = depth;
    return 0;
}

void sf_kd_free(sf_kd *kd)
{
    free(kd->node);
    free(kd->leaf_node);
    free(kd->chip_node);
    memset(kd, 0, sizeof *kd);
}

void sf_kd_block_box(const int grid[3], const int dims[3], int block, int lo[3], int hi[3])
{
    int idx[3] = {block % grid[0], (block / grid[0]) % grid[1], block / (grid[0] * grid[1])};
    for (int a = 0; a < 3; a++) {
        lo[a] = sf_kd_block_start(idx[a], dims[a], grid[a]);
        hi[a] = sf_kd_block_start(idx[a] + 1, dims[a], grid[a]);
    }
}

int sf_kd_split_plane(const sf_kd *kd, const sf_kd_node *n, const int dims[3])
{
    return sf_kd_block_start(n->split_block, dims[n->axis], kd->grid[n->axis]);
}

void sf_kd_view_signs(const double view_dir[3], int view_sign[3])
{
    for (int a = 0; a < 3; a++)
        view_sign[a] = view_dir[a] < 0.0;
}

int sf_kd_front_perspective(const sf_kd *kd, const sf_kd_node *n, const int dims[3], const double eye[3])
{
    return eye[n->axis] > (double)sf_kd_split_plane(kd, n, dims);
}

void sf_kd_fronts(const sf_kd *kd, const int dims[3], const double view_dir[3], const double eye[3],
                  unsigned char *front)
{
    int sign[3] = {0, 0, 0};
    if (!eye)
        sf_kd_view_signs(view_dir, sign);
    for (int c = 0; c < kd->nchips; c++) {
        const sf_kd_node *n = &kd->node[kd->chip_node[c]];
        front[c] = (unsigned char)(eye ? sf_kd_front_perspective(kd, n, dims, eye) : sign[n->axis]);
    }
}

int sf_kd_keep_mask(int nblocks, const unsigned char *empty, int cull, unsigned char *keep)
{
    int nempty = 0, nkeep = 0;
    for (int b = 0; b < nblocks; b++) {
        nempty += empty[b] != 0;
        keep[b] = (unsigned char)(!cull || !empty[b]);
        nkeep += keep[b];
    }
    if (!nkeep && nblocks > 0)
        keep[0] = 1;
    return nempty;
}
