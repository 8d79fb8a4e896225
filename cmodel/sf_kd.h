/* sf_kd.h — THE k-d hierarchy of blocks (DESIGN.md "The tree", docs/tree.md).
 *
 * One function builds it; the renderer (block boxes), the C model of the tree, the
 * RTL tree generator and the vector writer all read the result, so they cannot
 * disagree about which chip merges which blocks.
 *
 * Blocks form a grid gx x gy x gz. Block (i,j,k) has linear id i + gx*(j + gy*k).
 * Along an axis of N voxels cut into B blocks, block i covers voxels
 * [floor(i*N/B), floor((i+1)*N/B)).
 *
 * Hierarchy: a region of the grid with more than one block is split along the axis
 * where it has the most blocks (ties: x, then y, then z) into floor(n/2) blocks on
 * the low side and the rest on the high side; each side recurses. Nodes are stored
 * in preorder (root first, then the whole low subtree, then the high subtree);
 * leaves therefore come in low-to-high order, and internal nodes (chips) are
 * numbered 0..nchips-1 in preorder too.
 *
 * Culling: built with a keep-mask, a subtree with no kept block disappears and a
 * node with one empty side collapses into the other side, so the result has one
 * leaf per kept block and nleaves-1 chips. Each remaining node keeps its own split
 * axis and plane (the one from the full hierarchy).
 */
#ifndef SF_KD_H
#define SF_KD_H

#include <stddef.h>
#include <stdint.h>

#include "sf_err.h"

#define SF_KD_MAX_BLOCKS 4096

typedef struct sf_kd_node {
    int leaf;        /* 1: a leaf (one block); 0: a chip */
    int block;       /* leaf: the block's linear id; chip: -1 */
    int leaf_index;  /* leaf: position among leaves (0 = lowest); chip: -1 */
    int chip;        /* chip: chip number (preorder); leaf: -1 */
    int axis;        /* chip: split axis 0=x 1=y 2=z; leaf: -1 */
    int split_block; /* chip: first block index on the high side along axis */
    int low, high;   /* chip: node indices of the low (input a) and high (input b) child */
    int parent;      /* node index of the parent, -1 at the root */
    int depth;       /* 0 at the root */
    int glo[3], ghi[3]; /* region of the block grid this node covers, half-open */
} sf_kd_node;

typedef struct sf_kd {
    int grid[3];     /* gx, gy, gz */
    int nblocks;     /* gx*gy*gz */
    int nleaves;     /* kept blocks (all of them without culling) */
    int nchips;      /* nleaves - 1 */
    int nnodes;      /* 2*nleaves - 1 */
    int depth;       /* levels of chips from leaf to root: 0 for one leaf */
    sf_kd_node *node;      /* nnodes entries, node[0] is the root */
    int *leaf_node;        /* nleaves: node index of leaf i */
    int *chip_node;        /* nchips: node index of chip c */
} sf_kd;

/* Build the full hierarchy (keep == NULL) or the culled one (keep[block] != 0 keeps
 * a block). If keep marks no block, block 0 is kept so there is always a leaf.
 * Fails on a non-positive grid count or more than SF_KD_MAX_BLOCKS blocks. */
int sf_kd_build(sf_kd *kd, const int grid[3], const unsigned char *keep, sf_err *err);
void sf_kd_free(sf_kd *kd);

/* The keep-mask of a scene's blocks: with cull, the blocks that are not empty, else
 * all; and, like sf_kd_build, block 0 when that would be none. Returns the number of
 * blocks empty[] marks (the caller's warning when that is all of them). */
int sf_kd_keep_mask(int nblocks, const unsigned char *empty, int cull, unsigned char *keep);

/* Voxel range of block index i along an axis of n voxels cut into b blocks. */
static inline int sf_kd_block_start(int i, int n, int b) { return (int)(((long long)i * n) / b); }

/* Voxel box [lo, hi) of a block in a volume of dims voxels. */
void sf_kd_block_box(const int grid[3], const int dims[3], int block, int lo[3], int hi[3]);

/* Voxel coordinate of a chip's split plane (the low side is < plane). */
int sf_kd_split_plane(const sf_kd *kd, const sf_kd_node *n, const int dims[3]);

/* Front bits. 1 means input b (high side) is in front.
 * Parallel: view_dir points from the eye into the scene, in voxel coordinates;
 *   the three broadcast sign bits are view_sign[a] = (view_dir[a] < 0), and a
 *   chip uses view_sign[its axis]. A zero component gives 0 (low in front).
 * Perspective: eye in voxel coordinates; 1 when the eye is strictly on the high
 *   side of the chip's plane (eye[axis] > plane); on the plane gives 0. */
void sf_kd_view_signs(const double view_dir[3], int view_sign[3]);
int sf_kd_front_perspective(const sf_kd *kd, const sf_kd_node *n, const int dims[3],
                            const double eye[3]);

/* Fill front[c] for every chip c: parallel (eye == NULL, uses view_dir) or
 * perspective (eye != NULL). */
void sf_kd_fronts(const sf_kd *kd, const int dims[3], const double view_dir[3],
                  const double eye[3], unsigned char *front);

/* Text forms shared by the command-line tools (cmodel/sf_kd_text.c).
 * A grid is "GXxGYxGZ" ("2x3x5"); a lone "N" means Nx1x1. A keep-mask is one
 * character per block in block-id order, '1' keep and '0' cull, whitespace ignored;
 * "all" (or NULL) keeps every block, and "@FILE" reads the mask from a file. */
int sf_kd_parse_grid(const char *s, int grid[3], sf_err *err);
/* keep receives nblocks entries; *have_mask is 0 when the mask keeps everything by
 * spelling ("all"), so callers can tell a full tree from a culled one. */
int sf_kd_parse_keep(const char *s, int nblocks, unsigned char *keep, int *have_mask, sf_err *err);
/* A short name of a topology for file and folder names: "g2x3x5" for a full grid,
 * "g4x4x4-k" + 16 hex digits of a hash of the mask for a culled one. */
void sf_kd_key(const int grid[3], const unsigned char *keep, char *buf, size_t len);

#endif
