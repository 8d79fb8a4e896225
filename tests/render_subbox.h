/* render_subbox.h — the sub-box a block of a renderer reads (its own voxels and the
 * ghost layers, clamped to the volume), copied out of the volume as a volume of its
 * own: the tests that render a block from that copy alone and compare it with the
 * whole-volume render (tests/test_render.c, tests/test_render_single.c). */
#ifndef RENDER_SUBBOX_H
#define RENDER_SUBBOX_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_kd.h"
#include "sf_render.h"

/* Block blk of the grid of r over v into *sub (its data malloc'ed, name "sub-box"); the
 * ghost layers r adds below and above into below, above. Returns -1 when out of memory. */
static inline int render_subbox(const sf_renderer *r, const int grid[3], const sf_volume *v, int blk,
                                sf_volume *sub, int below[3], int above[3])
{
    int lo[3], hi[3];
    sf_render_ghost(r, below, above);
    sf_kd_block_box(grid, v->dims, blk, lo, hi);
    memset(sub, 0, sizeof *sub);
    size_t n = 1;
    for (int a = 0; a < 3; a++) {
        sub->lo[a] = lo[a] - below[a] < 0 ? 0 : lo[a] - below[a];
        int h = hi[a] + above[a] > v->dims[a] ? v->dims[a] : hi[a] + above[a];
        sub->dims[a] = h - sub->lo[a];
        n *= (size_t)sub->dims[a];
    }
    memcpy(sub->spacing, v->spacing, sizeof sub->spacing);
    snprintf(sub->name, sizeof sub->name, "sub-box");
    sub->data = malloc(n * sizeof *sub->data);
    if (!sub->data)
        return -1;
    for (int z = 0; z < sub->dims[2]; z++)
        for (int y = 0; y < sub->dims[1]; y++)
            for (int x = 0; x < sub->dims[0]; x++)
                sub->data[x + sub->dims[0] * (y + sub->dims[1] * z)] =
                    sf_volume_at(v, x + sub->lo[0], y + sub->lo[1], z + sub->lo[2]);
    return 0;
}

#endif
