/* quantize.c — float semiframes to W-bit unorm frames (sf_quant.h), and the
 * background composite of the display image with the chip's own operators. */
#include <math.h>
#include <string.h>

#include "sf_quant.h"
#include "sf_render.h"

int sf_quantize_pixel(const double in[SF_LANES], int w, sf_mode mode, uint32_t out[SF_LANES])
{
    for (int c = 0; c < SF_LANES; c++)
        if (!isfinite(in[c]))
            return -1;
    uint32_t m = sf_max(w);
    if (mode == SF_MODE_Z) {
        for (int c = 0; c < 3; c++)
            out[c] = sf_unorm(in[c], w);
        out[SF_LANE_Z] = in[SF_LANE_Z] >= 1.0 ? m : sf_unorm(in[SF_LANE_Z], w);
        if (in[SF_LANE_Z] < 1.0 && out[SF_LANE_Z] == m)
            out[SF_LANE_Z] = m - 1;
        return 0;
    }
    uint32_t t = sf_unorm(in[SF_LANE_T], w);
    out[SF_LANE_T] = t;
    for (int c = 0; c < 3; c++) {
        uint32_t v = sf_unorm(in[c], w);
        out[c] = v > m - t ? m - t : v;
    }
    return 0;
}

int sf_fframe_quantize(const sf_fframe *f, int w, sf_frame *out, sf_err *err)
{
    if (sf_frame_init(out, f->width, f->height, w, f->mode, err))
        return -1;
    out->block = f->block;
    memcpy(out->lo, f->lo, sizeof out->lo);
    memcpy(out->hi, f->hi, sizeof out->hi);
    for (int y = 0; y < f->height; y++)
        for (int x = 0; x < f->width; x++)
            if (sf_quantize_pixel(sf_fframe_pixel(f, x, y), w, f->mode, sf_frame_pixel(out, x, y))) {
                const double *p = sf_fframe_pixel(f, x, y);
                sf_frame_free(out);
                return sf_err_set(err, "block %d pixel (%d,%d): not a finite value (%g %g %g %g)", f->block, x, y,
                                  p[0], p[1], p[2], p[3]);
            }
    return 0;
}

int sf_frame_background(const sf_frame *root, const double bg[3], int round, sf_frame *out, int *sat, sf_err *err)
{
    for (int c = 0; c < 3; c++)
        if (!(bg[c] >= 0.0 && bg[c] <= 1.0))
            return sf_err_set(err, "background colour %g %g %g: components must be in [0,1]", bg[0], bg[1], bg[2]);
    if (sf_frame_init(out, root->width, root->height, root->w, root->mode, err))
        return -1;
    sf_chip_cfg cfg = {root->w, round};
    uint32_t b[SF_LANES];
    for (int c = 0; c < 3; c++)
        b[c] = sf_unorm(bg[c], root->w);
    /* Volume: an opaque semiframe (T = 0) behind the root. Z mode: the farthest
     * depth, in front so that a tie (no hit) shows the background. */
    b[SF_LANE_T] = root->mode == SF_MODE_Z ? sf_max(root->w) : 0;
    size_t n = sf_frame_pixels(root);
    for (size_t i = 0; i < n; i++) {
        const uint32_t *p = root->px + i * SF_LANES;
        uint32_t *o = out->px + i * SF_LANES;
        if (root->mode == SF_MODE_Z)
            sf_zmin(b, p, o);
        else
            sf_over(p, b, o, cfg, sat);
    }
    return 0;
}

int sf_fframe_background(const sf_fframe *root, const double bg[3], sf_fframe *out, sf_err *err)
{
    for (int c = 0; c < 3; c++)
        if (!(bg[c] >= 0.0 && bg[c] <= 1.0))
            return sf_err_set(err, "background colour %g %g %g: components must be in [0,1]", bg[0], bg[1], bg[2]);
    if (sf_fframe_init(out, root->width, root->height, root->mode, err))
        return -1;
    double b[SF_LANES] = {bg[0], bg[1], bg[2], root->mode == SF_MODE_Z ? 1.0 : 0.0};
    size_t n = (size_t)root->width * (size_t)root->height;
    for (size_t i = 0; i < n; i++) {
        const double *p = root->px + i * SF_LANES;
        double *o = out->px + i * SF_LANES;
        if (root->mode == SF_MODE_Z) {
            const double *src = p[SF_LANE_Z] < b[SF_LANE_Z] ? p : b;
            memcpy(o, src, SF_LANES * sizeof *o);
        } else {
            sf_over_ref(p, b, o);
        }
    }
    return 0;
}
