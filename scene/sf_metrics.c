/* sf_metrics.c — error against the float reference, bit-exact mismatch count, 8-bit
 * conversion for the PNG (see sf_metrics.h). */
#include "sf_metrics.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

void sf_metrics_error(const sf_frame *disp, const double *ref, double *max_err_lsb, double *psnr_db)
{
    double m = (double)sf_max(disp->w), worst = 0.0, sq = 0.0;
    size_t n = sf_frame_pixels(disp);
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++) {
            double e = (double)disp->px[i * SF_LANES + (size_t)c] / m - ref[i * SF_LANES + (size_t)c];
            if (fabs(e) > worst)
                worst = fabs(e);
            sq += e * e;
        }
    *max_err_lsb = worst * m;
    double mse = n ? sq / (3.0 * (double)n) : 0.0;
    *psnr_db = mse > 0.0 ? -10.0 * log10(mse) : SF_METRICS_PSNR_CAP;
    if (*psnr_db > SF_METRICS_PSNR_CAP)
        *psnr_db = SF_METRICS_PSNR_CAP;
}

size_t sf_metrics_mismatches(const sf_frame *a, const sf_frame *b, long long *first)
{
    *first = -1;
    if (a->width != b->width || a->height != b->height || a->w != b->w || a->mode != b->mode) {
        *first = 0;
        return sf_frame_pixels(a) > sf_frame_pixels(b) ? sf_frame_pixels(a) : sf_frame_pixels(b);
    }
    size_t n = sf_frame_pixels(a), bad = 0;
    for (size_t i = 0; i < n; i++) {
        const uint32_t *p = a->px + i * SF_LANES, *q = b->px + i * SF_LANES;
        if (p[0] != q[0] || p[1] != q[1] || p[2] != q[2] || p[3] != q[3]) {
            if (*first < 0)
                *first = (long long)i;
            bad++;
        }
    }
    return bad;
}

void sf_frame_rgb8(const sf_frame *f, unsigned char *out)
{
    size_t n = sf_frame_pixels(f);
    for (size_t i = 0; i < n; i++)
        for (int c = 0; c < 3; c++)
            out[i * 3 + (size_t)c] = (unsigned char)sf_unorm(sf_unorm_to_double(f->px[i * SF_LANES + (size_t)c], f->w), 8);
}
