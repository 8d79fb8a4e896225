/* mpi_blocks.c — which rank owns which block, and each rank's reads of its blocks'
 * voxels (box + ghost layers, never the whole file) for `semiframe mpi`. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "sf_mpi.h"

/* "subtree": ranks [r0, r1) share node i's leaves; split them between the two
 * children in proportion to their leaf counts (each side at least one rank while
 * it has a leaf), so every rank owns whole subtrees and exactly the chips where the
 * rank range splits join two ranks: P-1 semiframes cross ranks per frame. */
static void assign_subtree(const sf_kd *kd, int i, int r0, int r1, int *owner, const int *nleaves)
{
    const sf_kd_node *n = &kd->node[i];
    if (n->leaf) {
        owner[n->block] = r0;
        return;
    }
    if (r1 - r0 <= 1) {
        assign_subtree(kd, n->low, r0, r1, owner, nleaves);
        assign_subtree(kd, n->high, r0, r1, owner, nleaves);
        return;
    }
    int p = r1 - r0, nl = nleaves[n->low], nt = nleaves[i];
    int pl = (int)(((long long)p * nl * 2 + nt) / (2LL * nt)); /* round(p * nl / nt) */
    pl = pl < 1 ? 1 : pl > p - 1 ? p - 1 : pl;
    assign_subtree(kd, n->low, r0, r0 + pl, owner, nleaves);
    assign_subtree(kd, n->high, r0 + pl, r1, owner, nleaves);
}

int sf_mpi_assign(const char *spec, const sf_kd *full, int nranks, int *owner, sf_err *err)
{
    int nb = full->nblocks;
    if (!spec || !strcmp(spec, "contiguous")) {
        /* leaves in leaf order: a run of consecutive leaves is mostly whole subtrees */
        for (int i = 0; i < full->nleaves; i++) {
            int b = full->node[full->leaf_node[i]].block;
            /* leaf i belongs to the r with floor(r*N/P) <= i < floor((r+1)*N/P) */
            int r = 0;
            while (r + 1 < nranks && (long long)(r + 1) * full->nleaves / nranks <= i)
                r++;
            /* fewer leaves than ranks: one leaf each on the lowest ranks (rank 0 keeps
             * the root), the others idle */
            owner[b] = full->nleaves <= nranks ? i : r;
        }
        return 0;
    }
    if (!strcmp(spec, "subtree")) {
        int *nl = calloc((size_t)full->nnodes, sizeof *nl);
        if (!nl)
            return sf_err_set(err, "--assign %s: out of memory", spec);
        for (int i = full->nnodes - 1; i >= 0; i--) /* children have larger indices */
            nl[i] = full->node[i].leaf ? 1 : nl[full->node[i].low] + nl[full->node[i].high];
        assign_subtree(full, 0, 0, nranks, owner, nl);
        free(nl);
        return 0;
    }
    if (!strcmp(spec, "roundrobin")) {
        for (int b = 0; b < nb; b++)
            owner[b] = b % nranks;
        return 0;
    }
    const char *p = spec;
    for (int b = 0; b < nb; b++) {
        char *end;
        errno = 0;
        long v = strtol(p, &end, 10);
        if (end == p || errno)
            return sf_err_set(err, "--assign %s: entry %d is not a rank number (need %d, one per block id)", spec, b,
                              nb);
        if (v < 0 || v >= nranks)
            return sf_err_set(err, "--assign %s: block %d -> rank %ld, but there are %d ranks", spec, b, v, nranks);
        owner[b] = (int)v;
        p = end;
        if (b + 1 < nb) {
            if (*p != ',')
                return sf_err_set(err, "--assign %s: %d entries, the grid has %d blocks", spec, b + 1, nb);
            p++;
        }
    }
    if (*p)
        return sf_err_set(err, "--assign %s: more entries than the grid's %d blocks", spec, nb);
    return 0;
}

int sf_mpi_block_load(const sf_volume_info *info, const int grid[3], int block, const int below[3],
                      const int above[3], int extra, sf_mpi_block *b, int *did_read, sf_err *err)
{
    int lo[3], hi[3], rlo[3], rhi[3];
    sf_kd_block_box(grid, info->dims, block, lo, hi);
    for (int a = 0; a < 3; a++) {
        rlo[a] = lo[a] - below[a] - extra;
        rhi[a] = hi[a] + above[a] + extra;
        rlo[a] = rlo[a] < 0 ? 0 : rlo[a];
        rhi[a] = rhi[a] > info->dims[a] ? info->dims[a] : rhi[a];
    }
    *did_read = 0;
    if (b->loaded && b->block == block) {
        int covered = 1;
        for (int a = 0; a < 3; a++)
            covered = covered && b->rlo[a] <= rlo[a] && b->rhi[a] >= rhi[a];
        if (covered)
            return 0; /* the voxels stay where they are: a new view moves none */
    }
    sf_mpi_block_free(b);
    b->block = block;
    memcpy(b->lo, lo, sizeof lo);
    memcpy(b->hi, hi, sizeof hi);
    memcpy(b->rlo, rlo, sizeof rlo);
    memcpy(b->rhi, rhi, sizeof rhi);
    if (sf_volume_load_box_info(info, rlo, rhi, &b->vol, &b->bytes_read, err))
        return -1;
    b->loaded = 1;
    *did_read = 1;
    return 0;
}

void sf_mpi_block_free(sf_mpi_block *b)
{
    if (b->loaded)
        sf_volume_free(&b->vol);
    memset(b, 0, sizeof *b);
}
