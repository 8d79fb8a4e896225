/* sf_frame.h — a semiframe in memory, and its stream file (docs/formats.md).
 *
 * A frame is width x height pixels in raster order (row 0 is the top line, the
 * first beat of the stream), four W-bit unorm lanes a pixel, lane order R G B A
 * (A = T in volume mode, Z in Z mode), one uint32_t a lane.
 *
 * Stream file, version 1, all integers little-endian:
 *   offset size field
 *        0    8 magic "SFSTREAM"
 *        8    2 version (1)
 *       10    2 header size in bytes (64)
 *       12    4 width
 *       16    4 height
 *       20    1 W (lane width in bits, 8..24)
 *       21    1 mode (0 = volume, 1 = Z)
 *       22    2 reserved, 0
 *       24    4 block id (int32; -1 for a composite such as the root stream)
 *       28   12 block voxel box lo[3] (int32 each)
 *       40   12 block voxel box hi[3] (int32 each)
 *       52   12 reserved, 0
 *       64    - pixels: width*height*4 lanes, each lane (W+7)/8 bytes little-endian
 * A lane value above 2^W-1, a short or long file, or a bad header field is an error.
 */
#ifndef SF_FRAME_H
#define SF_FRAME_H

#include <stddef.h>
#include <stdint.h>

#include "sf_arith.h"
#include "sf_err.h"

#define SF_STREAM_MAGIC "SFSTREAM"
#define SF_STREAM_VERSION 1
#define SF_STREAM_HEADER 64
#define SF_FRAME_MAX_DIM 16384

typedef struct sf_frame {
    int width, height;
    int w;          /* lane width W */
    sf_mode mode;
    int block;      /* block id, -1 for a composite */
    int lo[3], hi[3]; /* block voxel box (zeros for a composite) */
    uint32_t *px;   /* width*height*SF_LANES lanes */
} sf_frame;

/* Allocate a frame filled with the identity pixel of its mode: volume C=0, T=1.0;
 * Z mode C=0, Z=max (farthest). Fails on impossible sizes or W. */
int sf_frame_init(sf_frame *f, int width, int height, int w, sf_mode mode, sf_err *err);
void sf_frame_free(sf_frame *f);
static inline uint32_t *sf_frame_pixel(const sf_frame *f, int x, int y)
{
    return f->px + ((size_t)y * (size_t)f->width + (size_t)x) * SF_LANES;
}
static inline size_t sf_frame_pixels(const sf_frame *f) { return (size_t)f->width * (size_t)f->height; }

int sf_stream_write(const char *path, const sf_frame *f, sf_err *err);
int sf_stream_read(const char *path, sf_frame *f, sf_err *err);

/* In-memory forms of the same bytes (used by the fuzzer and the MPI transport). */
size_t sf_stream_size(const sf_frame *f);
int sf_stream_encode(const sf_frame *f, unsigned char *buf, size_t len, sf_err *err);
int sf_stream_decode(const char *name, const unsigned char *buf, size_t len, sf_frame *f, sf_err *err);

#endif
