/* sf_font.h — a 5x7 bitmap font for labels in pictures (digits, lower-case letters
 * and a few signs), drawn into 8-bit RGB images. */
#ifndef SF_FONT_H
#define SF_FONT_H

#include <stdint.h>

#define SF_FONT_COLS 5
#define SF_FONT_ROWS 7
/* Pixels from one character's left edge to the next's, and from one line to the next
 * (at scale 1). */
#define SF_FONT_ADVANCE 6

/* Draw text at (x, y) (its top-left corner) into rgb (width x height, 3 bytes a pixel)
 * in colour c, each font pixel a scale x scale square; clipped to the image. A
 * character without a glyph is drawn as a box. Returns the width drawn. */
int sf_font_draw(uint8_t *rgb, int width, int height, int x, int y, const char *text, const uint8_t c[3],
                 int scale);

#endif
