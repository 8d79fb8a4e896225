/* sf_mpi.h — the pieces of `semiframe mpi` (docs/mpi.md): which rank owns which
 * block, each rank's box reads of the volume file, and the compositing of the
 * ranks' semiframes over the hardware's k-d tree.
 *
 * Only mpi/ includes <mpi.h>; the library (cmodel/, renderer/) never does, so the
 * non-MPI build needs no MPI at all.
 */
#ifndef SF_MPI_H
#define SF_MPI_H

#include <mpi.h>

#include "sf_arith.h"
#include "sf_err.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_volume.h"

/* ---------------------------------------------------------------- assignment */

/* owner[b] = rank of block b, from a spec:
 *   "contiguous" (default): the full tree's leaves in leaf order (low to high) cut
 *       into nranks runs as even as possible (rank r gets leaves
 *       [floor(r*N/P), floor((r+1)*N/P))), so a rank holds whole subtrees where it can;
 *       with N <= P, leaf i goes to rank i;
 *   "subtree": the ranks split between each chip's two subtrees in proportion to
 *       their leaf counts: every rank owns whole subtrees, exactly P-1 semiframes
 *       cross ranks per frame, at the price of a less even load;
 *   "roundrobin": block id b -> b mod P (scattered: most chips join two ranks);
 *   "R0,R1,...": one rank per block id, e.g. "0,0,1,2,2" (any uneven map).
 * Fails naming the spec. */
int sf_mpi_assign(const char *spec, const sf_kd *full, int nranks, int *owner, sf_err *err);

/* ---------------------------------------------------------------- box reads */

/* One owned block's voxels: its box grown by the renderer's ghost layers and
 * clipped to the volume, read with sf_volume_load_box_info (only those bytes). */
typedef struct sf_mpi_block {
    int block;
    int lo[3], hi[3];        /* the block's own voxel box */
    int rlo[3], rhi[3];      /* the box read: lo - ghost_below .. hi + ghost_above, clipped */
    sf_volume vol;           /* the voxels of [rlo, rhi) */
    int loaded;
    long long bytes_read;    /* what the reader reports for the last read */
} sf_mpi_block;

/* Make sure b holds the voxels [box - below, box + above) (clipped) of the volume
 * info describes: reads them when nothing, or a smaller box, is loaded (*did_read
 * = 1), keeps them otherwise (0). extra widens the read box by that many voxels
 * each side (a test fault: the byte check must then fail). */
int sf_mpi_block_load(const sf_volume_info *info, const int grid[3], int block, const int below[3],
                      const int above[3], int extra, sf_mpi_block *b, int *did_read, sf_err *err);
void sf_mpi_block_free(sf_mpi_block *b);

/* ---------------------------------------------------------------- composite */

typedef struct sf_mpi_comp_stats {
    long long bytes_sent, bytes_recv; /* semiframe stream bytes this rank sent/received */
    int frames_sent, frames_recv;
    int chips;                        /* chips this rank evaluated */
    double chip_cpu_ms;               /* CPU time in the chips' pixel loops */
    double codec_cpu_ms;              /* CPU time encoding/decoding streams */
} sf_mpi_comp_stats;

/* For --check: every kept leaf's semiframe gathered on root_rank into all[block]
 * (initialized there; other entries stay zeroed), so rank 0 can run the C model
 * tree (sf_tree_composite) over them and compare its root with the distributed one.
 * Costs one stream per leaf not on root_rank: *bytes receives what was sent. */
int sf_mpi_gather_leaves(MPI_Comm comm, const sf_kd *kd, const int *owner, const sf_frame *frames, sf_mode mode,
                         sf_chip_cfg cfg, int width, int height, int root_rank, sf_frame *all, long long *bytes,
                         sf_err *err);

/* CPU time of the calling thread / of the whole process, in ms (the machine may be
 * shared, so wall time alone says little about the work a rank did). */
double sf_mpi_thread_cpu_ms(void);
double sf_mpi_process_cpu_ms(void);

/* Composite the kept blocks' semiframes over kd (the culled tree every rank built
 * from the same keep-mask) exactly as the hardware tree does: every chip c merges
 * its low child (input a) and high child (input b) with front[c], through
 * sf_chip_pixel. Chip c runs on the rank that owns its low child's subtree result
 * (a leaf's owner is its block's owner), so a rank composites its own subtrees
 * locally and only the results crossing ranks travel, as semiframe streams
 * (sf_stream_encode). Nodes are processed in one order on every rank (reverse
 * preorder: children before parents) with non-blocking sends, which cannot
 * deadlock. frames[b] must hold block b's quantized semiframe on its owner for
 * every kept block. The root ends on rank root_rank in *root (initialized here);
 * *sat (root_rank) is the OR of every chip's saturation. flip_chip >= 0 inverts
 * that chip's front bit (a test fault). Collective over comm. */
int sf_mpi_composite(MPI_Comm comm, const sf_kd *kd, const int *owner, const sf_frame *frames,
                     const unsigned char *front, sf_mode mode, sf_chip_cfg cfg, int width, int height,
                     int root_rank, int flip_chip, sf_frame *root, int *sat, sf_mpi_comp_stats *st, sf_err *err);

#endif
