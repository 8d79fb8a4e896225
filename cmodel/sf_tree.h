/* sf_tree.h — the C model of the compositing tree (docs/tree.md).
 *
 * The tree is the k-d hierarchy of sf_kd.h: every chip merges the two children the
 * hierarchy gives it, input a = low child, input b = high child, with the front
 * bit the RTL tree gives it. sf_tree_composite reproduces the RTL's root stream to
 * the bit (it calls sf_chip_pixel from sf_arith.h for every chip and pixel, in the
 * same tree shape: fixed-point compositing is not associative, so the shape is part
 * of the result). sf_tree_composite_ref does the same composite in double precision
 * with no quantization, the reference the fixed-point error is measured against.
 *
 * Front bits: front[c] = 1 means chip c's input b (high side) is in front. They travel
 * with the frame: each leaf's SOF tuser carries the front bits of the chips on its way
 * up (sf_tree_leaf_path), and chip c reads its own from input a's SOF. A host derives
 * them from the camera: parallel, one sign per axis broadcast to every chip split on
 * that axis; perspective, one bit per chip (sf_tree_fronts, and sf_kd_fronts in
 * sf_kd.h for a camera).
 */
#ifndef SF_TREE_H
#define SF_TREE_H

#include <stddef.h>

#include "sf_arith.h"
#include "sf_err.h"
#include "sf_frame.h"
#include "sf_kd.h"

/* Each chip's front bit from a host's view description: persp_en ? node_front[c] :
 * view_sign[axis of chip c]. node_front may be NULL when persp_en is 0. */
void sf_tree_fronts(const sf_kd *kd, const int view_sign[3], int persp_en, const unsigned char *node_front,
                    unsigned char *front);

/* The front bits a leaf's SOF beat carries into the RTL tree (rtl netlist, cmodel/
 * sf_netlist.h): bit j of *bits is the front bit (front[c] per chip) of the (j+1)-th chip
 * on the way from leaf i to the root, its parent first. Returns the leaf's depth, the
 * number of bits (0 for a one-leaf tree; at most 64). */
int sf_tree_leaf_path(const sf_kd *kd, int leaf, const unsigned char *front, uint64_t *bits);

/* Composite the kd->nleaves frames leaves[0..nleaves-1] (in leaf order: leaves[i] is
 * the block of leaf i, kd->node[kd->leaf_node[i]].block) into out, which this call
 * initializes (free it with sf_frame_free). Every leaf must have the same size, W
 * (== cfg.w) and mode (== mode). chip_sat, when not NULL, receives for each chip c
 * whether its colour add saturated on any pixel (the RTL's sticky stat_sat of that
 * chip); *any_sat (when not NULL) is their OR. */
int sf_tree_composite(const sf_kd *kd, const sf_frame *const *leaves, const unsigned char *front, sf_mode mode,
                      sf_chip_cfg cfg, sf_frame *out, unsigned char *chip_sat, int *any_sat, sf_err *err);

/* One root pixel from one pixel of every leaf (leaf_px[i] -> 4 lanes of leaf i).
 * scratch holds kd->nnodes * SF_LANES lanes. *sat is sticky. */
void sf_tree_pixel(const sf_kd *kd, const uint32_t *const *leaf_px, const unsigned char *front, sf_mode mode,
                   sf_chip_cfg cfg, uint32_t *scratch, uint32_t out[SF_LANES], unsigned char *chip_sat);

/* Double-precision reference over the same tree and front bits: leaves[i] holds
 * npixels * SF_LANES lanes in [0,1] (R G B, then T in volume mode or Z in Z mode),
 * out the same for the root. Volume mode uses sf_over_ref, Z mode keeps the nearer
 * input (a tie goes to the front one), exactly like the chip. */
int sf_tree_composite_ref(const sf_kd *kd, const double *const *leaves, size_t npixels, const unsigned char *front,
                          sf_mode mode, double *out, sf_err *err);

/* A frame's lanes as doubles in [0,1] (x / (2^W-1)); out holds pixels * SF_LANES. */
void sf_frame_to_double(const sf_frame *f, double *out);

/* The display image: the background is one more semiframe, opaque, behind
 * everything. Volume mode: display = sf_over(root, bg) (C_root + mul(C_bg, T_root),
 * T = 0). Z mode: sf_zmin(bg, root) with the background in front at Z = max, so a
 * pixel without a hit shows the background. bg is RGB in [0,1]; out is allocated.
 * *sat reports a saturated add (never on valid semiframes). */
int sf_frame_background(const sf_frame *root, const double bg[3], int round, sf_frame *out, int *sat,
                        sf_err *err);

#endif
