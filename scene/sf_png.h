/* sf_png.h — PNG files through libpng: 8-bit RGB for display, 16-bit RGB/RGBA for
 * analysis (a W=16 lane stored without loss), and a reader for tests and tools.
 *
 * Pixels are row-major, row 0 is the TOP of the image (the stream's first line),
 * channels interleaved (R G B [A]); 16-bit samples are native uint16_t values
 * (libpng writes them big-endian as PNG requires). Errors inside libpng are caught
 * with its setjmp protocol and come back as one line naming the file.
 */
#ifndef SF_PNG_H
#define SF_PNG_H

#include <stdint.h>

#include "sf_err.h"

#define SF_PNG_MAX_DIM 65536

/* channels 1 (grey), 3 (RGB) or 4 (RGBA); bit_depth 8 (px is uint8_t) or 16 (uint16_t). */
int sf_png_write(const char *path, int width, int height, int channels, int bit_depth,
                 const void *px, sf_err *err);
int sf_png_write_rgb8(const char *path, int width, int height, const uint8_t *rgb, sf_err *err);
int sf_png_write_rgb16(const char *path, int width, int height, const uint16_t *rgb, sf_err *err);
int sf_png_write_rgba16(const char *path, int width, int height, const uint16_t *rgba, sf_err *err);

/* Read any PNG, expanded to 8- or 16-bit samples of 1..4 channels as stored
 * (palette -> RGB, grey < 8 bits -> 8, tRNS -> alpha); *px is malloc'd uint8_t
 * or uint16_t by *bit_depth. Free with free(). */
int sf_png_read(const char *path, int *width, int *height, int *channels, int *bit_depth,
                void **px, sf_err *err);

#endif
