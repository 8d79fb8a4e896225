/* sf_outputs.h — the files a scene's run writes (docs/sim.md, "Outputs"), written the
 * same way by every program: the block semiframes, the display image, tree.txt.
 *
 * Directories are made when the first file goes into them, so a run that fails
 * before writing leaves no empty folder behind.
 */
#ifndef SF_OUTPUTS_H
#define SF_OUTPUTS_H

#include <stddef.h>

#include "sf_err.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_scene.h"

/* DIR/semiframes/block_NNNN.sfs, the path of one block's stream. */
void sf_out_block_path(char *buf, size_t len, const char *dir, int block);

/* Every block's quantized semiframe, q[0..nblocks-1], by block id. */
int sf_out_blocks(const char *dir, const sf_frame *q, int nblocks, sf_err *err);

/* One stream file, its directory made first. */
int sf_out_stream(const char *path, const sf_frame *f, sf_err *err);

/* The display image: root over the background (sf_frame_background) as 8-bit RGB PNG
 * at png_path. disp, when not NULL, receives the display frame (allocated). */
int sf_out_display(const char *png_path, const sf_frame *root, const double bg[3], int round, sf_frame *disp,
                   sf_err *err);

/* What a run's RTL tree needs to be told, and what a reader needs to recomposite
 * the leaves (docs/sim.md, "tree.txt"). */
typedef struct sf_tree_desc {
    const sf_scene *sc;
    const sf_kd *kd;            /* the modelled (culled) tree */
    int nblocks;
    const unsigned char *keep;  /* nblocks */
    sf_mode mode;
    int persp_en;               /* 1: per-chip front bits (perspective) */
    int view_sign[3];           /* parallel: the broadcast sign bits */
    double view_dir[3];         /* the view direction in voxel coordinates */
    const unsigned char *front; /* kd->nchips front bits, chip order */
} sf_tree_desc;

/* DIR/tree.txt; program names the writer in its first line. */
int sf_out_tree_txt(const char *dir, const char *program, const sf_tree_desc *t, sf_err *err);

#endif
