/* sf_png.c — PNG writer and reader over libpng (sf_png.h).
 *
 * libpng reports errors by longjmp to the setjmp in png_jmpbuf; everything a
 * longjmp could skip over (the FILE, the row pointers) lives in a struct outside
 * the setjmp frame, and locals changed after setjmp are volatile, so cleanup after
 * an error sees the right values (C11 7.13.2.1).
 */
#include "sf_png.h"

#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_file.h"

/* libpng's error callback: keep the message, then unwind to our setjmp. */
typedef struct png_ctx {
    char msg[200];
    FILE *fp;
    png_bytep *rows;
    void *px;
} png_ctx;

static void on_error(png_structp png, png_const_charp msg)
{
    png_ctx *c = png_get_error_ptr(png);
    if (c)
        snprintf(c->msg, sizeof c->msg, "%s", msg);
    png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg; /* warnings (e.g. a benign CRC on an ancillary chunk) are not failures */
}

int sf_png_write(const char *path, int width, int height, int channels, int bit_depth,
                 const void *px, sf_err *err)
{
    if (width < 1 || height < 1 || width > SF_PNG_MAX_DIM || height > SF_PNG_MAX_DIM)
        return sf_err_set(err, "%s: image size %d x %d out of range 1..%d", path, width, height,
                          SF_PNG_MAX_DIM);
    if (channels < 1 || channels > 4 || channels == 2)
        return sf_err_set(err, "%s: %d channels not supported (1, 3, 4)", path, channels);
    if (bit_depth != 8 && bit_depth != 16)
        return sf_err_set(err, "%s: bit depth %d not supported (8, 16)", path, bit_depth);
    /* libpng writes the message after setjmp: the context lives on the heap. */
    png_ctx *cp = calloc(1, sizeof *cp);
    if (!cp)
        return sf_err_set(err, "%s: out of memory", path);
#define c (*cp)
    c.fp = fopen(path, "wb");
    if (!c.fp) {
        free(cp);
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    }
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, cp, on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_write_struct(&png, NULL);
        fclose(c.fp);
        remove(path);
        free(cp);
        return sf_err_set(err, "%s: out of memory in libpng", path);
    }
    size_t bpp = (size_t)channels * (size_t)(bit_depth / 8), stride = bpp * (size_t)width;
    c.rows = malloc(sizeof *c.rows * (size_t)height);
    /* 16-bit rows are written big-endian: convert into a copy so px stays const. */
    if (bit_depth == 16)
        c.px = malloc(stride * (size_t)height);
    if (!c.rows || (bit_depth == 16 && !c.px)) {
        png_destroy_write_struct(&png, &info);
        free(c.rows);
        free(c.px);
        fclose(c.fp);
        remove(path);
        free(cp);
        return sf_err_set(err, "%s: out of memory for %d x %d image", path, width, height);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(c.rows);
        free(c.px);
        fclose(c.fp);
        remove(path);
        sf_err_set(err, "%s: PNG write failed: %s", path, c.msg[0] ? c.msg : "libpng error");
        free(cp);
        return -1;
    }
    if (bit_depth == 16) {
        const uint16_t *s = px;
        unsigned char *d = c.px;
        size_t n = (size_t)width * (size_t)height * (size_t)channels;
        for (size_t i = 0; i < n; i++) {
            d[2 * i] = (unsigned char)(s[i] >> 8);
            d[2 * i + 1] = (unsigned char)(s[i] & 0xff);
        }
    }
    const unsigned char *base = bit_depth == 16 ? c.px : px;
    for (int y = 0; y < height; y++)
        c.rows[y] = (png_bytep)(uintptr_t)(base + stride * (size_t)y);
    png_init_io(png, c.fp);
    static const int color_type[5] = {0, PNG_COLOR_TYPE_GRAY, 0, PNG_COLOR_TYPE_RGB,
                                      PNG_COLOR_TYPE_RGB_ALPHA};
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, bit_depth,
                 color_type[channels], PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
                 PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_write_image(png, c.rows);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(c.rows);
    free(c.px);
    int bad = fclose(c.fp);
    free(cp);
    if (bad) {
        remove(path);
        return sf_err_set(err, "%s: write error: %s", path, strerror(errno));
    }
    return 0;
#undef c
}

int sf_png_write_rgb8(const char *path, int width, int height, const uint8_t *rgb, sf_err *err)
{
    return sf_png_write(path, width, height, 3, 8, rgb, err);
}

int sf_png_write_rgb16(const char *path, int width, int height, const uint16_t *rgb, sf_err *err)
{
    return sf_png_write(path, width, height, 3, 16, rgb, err);
}

int sf_png_write_rgba16(const char *path, int width, int height, const uint16_t *rgba, sf_err *err)
{
    return sf_png_write(path, width, height, 4, 16, rgba, err);
}

int sf_png_read(const char *path, int *width, int *height, int *channels, int *bit_depth,
                void **px, sf_err *err)
{
    *px = NULL;
    /* The rows and pixels are allocated after setjmp: keep them on the heap, not in
     * automatic variables a longjmp would leave indeterminate. */
    png_ctx *cp = calloc(1, sizeof *cp);
    if (!cp)
        return sf_err_set(err, "%s: out of memory", path);
#define c (*cp)
    c.fp = sf_file_open(path, "PNG", err);
    if (!c.fp) {
        free(cp);
        return -1;
    }
    unsigned char sig[8];
    if (fread(sig, 1, 8, c.fp) != 8 || png_sig_cmp(sig, 0, 8)) {
        fclose(c.fp);
        free(cp);
        return sf_err_set(err, "%s: not a PNG file", path);
    }
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, cp, on_error, on_warning);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info) {
        png_destroy_read_struct(&png, NULL, NULL);
        fclose(c.fp);
        free(cp);
        return sf_err_set(err, "%s: out of memory in libpng", path);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        free(c.rows);
        free(c.px);
        fclose(c.fp);
        sf_err_set(err, "%s: PNG read failed: %s", path, c.msg[0] ? c.msg : "libpng error");
        free(cp);
        return -1;
    }
    png_init_io(png, c.fp);
    png_set_sig_bytes(png, 8);
    png_set_user_limits(png, SF_PNG_MAX_DIM, SF_PNG_MAX_DIM);
    png_read_info(png, info);
    png_set_expand(png);      /* palette -> RGB, grey < 8 -> 8, tRNS -> alpha */
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    int depth = png_get_bit_depth(png, info), ch = png_get_channels(png, info);
    size_t stride = png_get_rowbytes(png, info);
    c.rows = malloc(sizeof *c.rows * h);
    c.px = malloc(stride * h);
    if (!c.rows || !c.px)
        png_error(png, "out of memory");
    for (png_uint_32 y = 0; y < h; y++)
        c.rows[y] = (png_bytep)c.px + stride * y;
    png_read_image(png, c.rows);
    png_read_end(png, NULL);
    png_destroy_read_struct(&png, &info, NULL);
    fclose(c.fp);
    free(c.rows);
    if (depth == 16) {
        /* Big-endian samples in place -> native uint16_t. */
        unsigned char *b = c.px;
        uint16_t *o = c.px;
        size_t n = (size_t)w * h * (size_t)ch;
        for (size_t i = 0; i < n; i++)
            o[i] = (uint16_t)(b[2 * i] << 8 | b[2 * i + 1]);
    }
    *width = (int)w;
    *height = (int)h;
    *channels = ch;
    *bit_depth = depth;
    *px = c.px;
    free(cp);
    return 0;
#undef c
}
