/* quantize.c — float semiframes to W-bit unorm frames (sf_quant.h). */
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
