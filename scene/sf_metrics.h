/* sf_metrics.h — what `make sim` measures on a root stream (docs/sim.md, "The report").
 *
 * The display image (root over the background, sf_frame_background in
 * sf_render.h) is compared with the float reference: the double-precision
 * composite of the unquantized block semiframes over the same tree, over the same
 * background. The RTL root stream is compared with the C model's bit for bit.
 */
#ifndef SF_METRICS_H
#define SF_METRICS_H

#include <stddef.h>
#include <stdint.h>

#include "sf_arith.h"
#include "sf_err.h"
#include "sf_frame.h"

/* Error of the colour lanes (R G B) of a W-bit display frame against double ones
 * (ref: pixels * 4 lanes in [0,1], the same pixel order): largest absolute error in
 * W-bit LSBs, and PSNR in dB with peak 1.0, capped at SF_METRICS_PSNR_CAP when the two
 * are equal so the report stays valid JSON. */
void sf_metrics_error(const sf_frame *disp, const double *ref, double *max_err_lsb, double *psnr_db);
#define SF_METRICS_PSNR_CAP 999.0

/* Pixels where two frames of equal shape differ in any lane; *first gets the
 * first such pixel index (or -1). A shape mismatch counts every pixel. */
size_t sf_metrics_mismatches(const sf_frame *a, const sf_frame *b, long long *first);

/* Colour lanes of a frame as 8-bit RGB (rows top to bottom) for PNG, converted
 * through sf_unorm (the one quantizer). out holds pixels * 3 bytes. */
void sf_frame_rgb8(const sf_frame *f, unsigned char *out);

#endif
