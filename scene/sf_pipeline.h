/* sf_pipeline.h — render a scene: the volume, transfer function, camera and
 * renderer options a scene describes, every block's semiframe (float and
 * quantized), the blocks empty under the transfer function, the full and the
 * culled k-d trees and their front bits (docs/sim.md, "What make sim does").
 *
 * Every program that renders a scene calls this (semiframe render, sim, trade; mpi
 * its setup part), so the program that writes the semiframes and the one that checks
 * the RTL cannot disagree about which tree or which front bits a scene needs.
 */
#ifndef SF_PIPELINE_H
#define SF_PIPELINE_H

#include "sf_err.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_outputs.h"
#include "sf_render.h"
#include "sf_scene.h"
#include "sf_volume.h"

typedef struct sf_pipeline {
    sf_scene sc;
    sf_volume vol;
    sf_tf tf;
    sf_camera cam;
    sf_render_opts opts;
    sf_mode mode;            /* chip mode: volume or Z (isosurface scenes) */
    sf_chip_cfg cfg;         /* W, ROUND */

    sf_kd full;              /* every block */
    sf_kd kd;                /* the kept blocks (the culled tree; == full without culling) */
    unsigned char *empty;    /* per block: 1 = empty under the transfer function */
    int nempty;              /* how many */
    unsigned char *keep;     /* per block: 1 = modelled (not empty, or culling off) */
    unsigned char *front_full; /* per chip of full */
    unsigned char *front;    /* per chip of kd */
    sf_tree_desc tree;       /* what the RTL tree is told (front inputs), tree.txt */

    sf_fframe *ff;           /* nblocks float semiframes (empty blocks: the identity) */
    sf_frame *q;             /* nblocks quantized semiframes (empty blocks: the identity) */

    double load_ms, render_ms, quant_ms;
    sf_render_stats stats;
} sf_pipeline;

/* Load the scene's volume and render it. cull = 1 skips the empty blocks (their
 * frames are the identity without being cast) and builds kd over the rest;
 * cull = 0 renders every block and kd == full. progress: a progress line on
 * stderr. Fails with the renderer's or the reader's one-line message. */
int sf_pipeline_render(const sf_scene *s, int cull, int progress, sf_pipeline *r, sf_err *err);
void sf_pipeline_free(sf_pipeline *r);

/* The C model of the culled tree (kd, front): root is allocated; *sat is its OR of the
 * chips' saturation flags. */
int sf_pipeline_model(const sf_pipeline *r, sf_frame *root, int *sat, sf_err *err);

/* The error of a display image (a root over the background) against the float
 * reference: the unquantized block semiframes composited in double over the full tree,
 * over the same background (sf_metrics_error). */
int sf_pipeline_reference(const sf_pipeline *r, const sf_frame *display, double *max_err_lsb, double *psnr_db,
                          sf_err *err);

/* The root chip's two input streams (the composites of its low and high subtrees), for
 * one chip's test vectors; checked against model, the tree's root. side[] is allocated. */
int sf_pipeline_root_inputs(const sf_pipeline *r, const sf_frame *model, sf_frame side[2], sf_err *err);

/* The RTL tree's front inputs for a camera: parallel, the three broadcast view signs
 * from the view direction in voxel coordinates (spacing > 0 keeps the signs);
 * perspective, one bit per chip (front). Checked: the netlist's mux (sf_tree_fronts)
 * must give, for every chip, the order the camera gives. Fills t's view and front
 * fields and kd; source names the scene in messages. */
int sf_pipeline_front_inputs(const sf_camera *cam, const double spacing[3], const sf_kd *kd,
                             const unsigned char *front, const char *source, sf_tree_desc *t, sf_err *err);

/* Quantized leaves of kd in leaf order (pointers into r->q); n = kd->nleaves. */
void sf_pipeline_leaves(const sf_pipeline *r, const sf_kd *kd, const sf_frame **leaves);
/* Float leaves of kd in leaf order (pointers into r->ff). */
void sf_pipeline_fleaves(const sf_pipeline *r, const sf_kd *kd, sf_fframe **leaves);

/* The keep-mask as text, one character per block in block-id order ('1' kept,
 * '0' culled): the form treegen and the cache key use. buf >= nblocks + 1. */
void sf_pipeline_keep_string(const sf_pipeline *r, char *buf);

/* For programs that read the volume themselves (semiframe-mpi reads one box per
 * block and rank): the header of the scene's volume file (raw or by extension)
 * with the scene's spacing applied and the block grid checked against its dims, as
 * sf_pipeline_render loads it; fails for a synthetic volume. */
int sf_pipeline_probe(const sf_scene *s, sf_volume_info *info, sf_err *err);
/* The transfer function, camera and renderer options sf_pipeline_render derives
 * from the scene for a volume of dims voxels and the given spacing (opts.volume_dims
 * is left zero; set it when rendering from a sub-box). */
int sf_pipeline_setup(const sf_scene *s, const int dims[3], const double spacing[3], sf_tf *tf, sf_camera *cam,
                       sf_render_opts *o, sf_err *err);

#endif
