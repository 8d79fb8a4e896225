/* sf_frame.c — semiframes in memory and the stream file format (see sf_frame.h). */
#include "sf_frame.h"
#include "sf_file.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int check_shape(const char *name, int width, int height, int w, int mode, sf_err *err)
{
    if (width <= 0 || height <= 0 || width > SF_FRAME_MAX_DIM || height > SF_FRAME_MAX_DIM)
        return sf_err_set(err, "%s: image size %dx%d is outside 1..%d", name, width, height, SF_FRAME_MAX_DIM);
    if (w < SF_W_MIN || w > SF_W_MAX)
        return sf_err_set(err, "%s: lane width W=%d is outside %d..%d", name, w, SF_W_MIN, SF_W_MAX);
    if (mode != SF_MODE_VOLUME && mode != SF_MODE_Z)
        return sf_err_set(err, "%s: mode %d is neither 0 (volume) nor 1 (Z)", name, mode);
    return 0;
}

int sf_frame_init(sf_frame *f, int width, int height, int w, sf_mode mode, sf_err *err)
{
    memset(f, 0, sizeof *f);
    if (check_shape("frame", width, height, w, (int)mode, err))
        return -1;
    size_t n = (size_t)width * (size_t)height;
    f->px = malloc(n * SF_LANES * sizeof *f->px);
    if (!f->px)
        return sf_err_set(err, "frame %dx%d: out of memory", width, height);
    f->width = width;
    f->height = height;
    f->w = w;
    f->mode = mode;
    f->block = -1;
    uint32_t a = sf_max(w); /* T = 1.0 (volume) or Z = farthest (Z mode) */
    for (size_t i = 0; i < n; i++) {
        uint32_t *p = f->px + i * SF_LANES;
        p[0] = p[1] = p[2] = 0;
        p[3] = a;
    }
    return 0;
}

void sf_frame_free(sf_frame *f)
{
    free(f->px);
    memset(f, 0, sizeof *f);
}

static void put_u16(unsigned char *p, uint32_t v) { p[0] = (unsigned char)v; p[1] = (unsigned char)(v >> 8); }
static void put_u32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}
static uint32_t get_u16(const unsigned char *p) { return (uint32_t)p[0] | ((uint32_t)p[1] << 8); }
static uint32_t get_u32(const unsigned char *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) | ((uint32_t)p[3] << 24);
}

size_t sf_stream_size(const sf_frame *f)
{
    return SF_STREAM_HEADER + sf_frame_pixels(f) * SF_LANES * (size_t)((f->w + 7) / 8);
}

int sf_stream_encode(const sf_frame *f, unsigned char *buf, size_t len, sf_err *err)
{
    if (len < sf_stream_size(f))
        return sf_err_set(err, "stream encode: buffer of %zu bytes is smaller than %zu", len, sf_stream_size(f));
    memset(buf, 0, SF_STREAM_HEADER);
    memcpy(buf, SF_STREAM_MAGIC, 8);
    put_u16(buf + 8, SF_STREAM_VERSION);
    put_u16(buf + 10, SF_STREAM_HEADER);
    put_u32(buf + 12, (uint32_t)f->width);
    put_u32(buf + 16, (uint32_t)f->height);
    buf[20] = (unsigned char)f->w;
    buf[21] = (unsigned char)f->mode;
    put_u32(buf + 24, (uint32_t)f->block);
    for (int a = 0; a < 3; a++) {
        put_u32(buf + 28 + 4 * a, (uint32_t)f->lo[a]);
        put_u32(buf + 40 + 4 * a, (uint32_t)f->hi[a]);
    }
    int bpl = (f->w + 7) / 8;
    unsigned char *p = buf + SF_STREAM_HEADER;
    size_t nl = sf_frame_pixels(f) * SF_LANES;
    for (size_t i = 0; i < nl; i++)
        for (int b = 0; b < bpl; b++)
            *p++ = (unsigned char)(f->px[i] >> (8 * b));
    return 0;
}

int sf_stream_decode(const char *name, const unsigned char *buf, size_t len, sf_frame *f, sf_err *err)
{
    memset(f, 0, sizeof *f);
    if (len < SF_STREAM_HEADER)
        return sf_err_set(err, "%s: %zu bytes, shorter than the %d-byte header", name, len, SF_STREAM_HEADER);
    if (memcmp(buf, SF_STREAM_MAGIC, 8) != 0)
        return sf_err_set(err, "%s: not a semiframe stream (bad magic)", name);
    if (get_u16(buf + 8) != SF_STREAM_VERSION)
        return sf_err_set(err, "%s: stream version %u, this program reads version %d", name,
                          (unsigned)get_u16(buf + 8), SF_STREAM_VERSION);
    if (get_u16(buf + 10) != SF_STREAM_HEADER)
        return sf_err_set(err, "%s: header size %u, expected %d", name, (unsigned)get_u16(buf + 10),
                          SF_STREAM_HEADER);
    uint32_t width = get_u32(buf + 12), height = get_u32(buf + 16);
    if (width > SF_FRAME_MAX_DIM || height > SF_FRAME_MAX_DIM || width == 0 || height == 0)
        return sf_err_set(err, "%s: image size %ux%u is outside 1..%d", name, (unsigned)width, (unsigned)height,
                          SF_FRAME_MAX_DIM);
    if (check_shape(name, (int)width, (int)height, buf[20], buf[21], err))
        return -1;
    /* Check the size the header implies before allocating: a 64-byte file claiming
     * 16384x16384 must not allocate 4 GiB (found by tests/fuzz/fuzz_stream.c). */
    size_t need = SF_STREAM_HEADER + (size_t)width * height * SF_LANES * (size_t)((buf[20] + 7) / 8);
    if (len != need)
        return sf_err_set(err, "%s: %zu bytes, but a %ux%u W=%d stream has %zu (%s)", name, len, (unsigned)width,
                          (unsigned)height, buf[20], need, len < need ? "truncated" : "trailing bytes");
    sf_frame g;
    if (sf_frame_init(&g, (int)width, (int)height, buf[20], (sf_mode)buf[21], err))
        return -1;
    g.block = (int32_t)get_u32(buf + 24);
    for (int a = 0; a < 3; a++) {
        g.lo[a] = (int32_t)get_u32(buf + 28 + 4 * a);
        g.hi[a] = (int32_t)get_u32(buf + 40 + 4 * a);
    }
    int bpl = (g.w + 7) / 8;
    uint32_t m = sf_max(g.w);
    const unsigned char *p = buf + SF_STREAM_HEADER;
    size_t nl = sf_frame_pixels(&g) * SF_LANES;
    for (size_t i = 0; i < nl; i++) {
        uint32_t v = 0;
        for (int b = 0; b < bpl; b++)
            v |= (uint32_t)*p++ << (8 * b);
        if (v > m) {
            size_t pix = i / SF_LANES;
            sf_frame_free(&g);
            return sf_err_set(err, "%s: pixel %zu (x=%zu y=%zu) lane %zu is %u, above 2^%d-1", name, pix,
                              pix % width, pix / width, i % SF_LANES, (unsigned)v, buf[20]);
        }
        g.px[i] = v;
    }
    *f = g;
    return 0;
}

int sf_stream_write(const char *path, const sf_frame *f, sf_err *err)
{
    size_t n = sf_stream_size(f);
    unsigned char *buf = malloc(n);
    if (!buf)
        return sf_err_set(err, "%s: out of memory for %zu bytes", path, n);
    if (sf_stream_encode(f, buf, n, err)) {
        free(buf);
        return -1;
    }
    FILE *fp = fopen(path, "wb");
    if (!fp) {
        free(buf);
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    }
    size_t wrote = fwrite(buf, 1, n, fp);
    free(buf);
    if (fclose(fp) != 0 || wrote != n)
        return sf_err_set(err, "%s: write failed: %s", path, strerror(errno));
    return 0;
}

int sf_stream_read(const char *path, sf_frame *f, sf_err *err)
{
    memset(f, 0, sizeof *f);
    unsigned char *buf;
    size_t len;
    if (sf_file_read(path, &buf, &len, err))
        return -1;
    int rc = sf_stream_decode(path, buf, len, f, err);
    free(buf);
    return rc;
}
