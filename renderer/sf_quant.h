/* sf_quant.h — quantizing one float pixel to W-bit unorm lanes (docs/renderer.md,
 * "Quantization"); sf_fframe_quantize in sf_render.h applies it to a frame.
 *
 * Volume mode: T = sf_unorm(T), C = min(sf_unorm(C), max - T) per channel, so the
 * chip's invariant C <= 1.0 - T holds exactly in unorm (rounding C and T
 * independently could break it by one LSB). Z mode: colour = sf_unorm(colour);
 * Z = max only for Z >= 1 (no hit), otherwise min(sf_unorm(Z), max - 1), so a hit
 * never looks like the background. Finite values outside [0,1] clamp (rounding in
 * the renderer produces -1e-17 and 1+1e-16); NaN or infinity returns -1.
 */
#ifndef SF_QUANT_H
#define SF_QUANT_H

#include <stdint.h>

#include "sf_arith.h"

int sf_quantize_pixel(const double in[SF_LANES], int w, sf_mode mode, uint32_t out[SF_LANES]);

#endif
