/* test_sim_metrics.c — the report's figures (scene/sf_metrics.c): the mismatch count,
 * max_err_lsb and psnr_db, on frames whose answers are known by construction.
 * Each figure is checked on an equal pair (zero error) and on a pair differing by
 * a known amount, so a metric that always says "equal" fails. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "sf_frame.h"
#include "sf_metrics.h"

int main(void)
{
    sf_err err;
    sf_frame a, b;
    const int W = 16, w = 7, h = 5;
    if (sf_frame_init(&a, w, h, W, SF_MODE_VOLUME, &err) || sf_frame_init(&b, w, h, W, SF_MODE_VOLUME, &err)) {
        check(0, "init", "%s", err.msg);
        return check_exit();
    }
    size_t n = sf_frame_pixels(&a);
    for (size_t i = 0; i < n * SF_LANES; i++)
        a.px[i] = b.px[i] = (uint32_t)((i * 2654435761u) % 65536u);
    long long first;
    size_t m = sf_metrics_mismatches(&a, &b, &first);
    check(m == 0 && first == -1, "mismatches-equal", "%zu (first %lld)", m, first);
    b.px[13 * SF_LANES + 3] ^= 1u; /* pixel 13, T lane */
    b.px[20 * SF_LANES + 0] ^= 4u; /* pixel 20, R lane */
    m = sf_metrics_mismatches(&a, &b, &first);
    check(m == 2 && first == 13, "mismatches-two", "%zu (first %lld), want 2 (first 13)", m, first);
    sf_frame c;
    sf_frame_init(&c, w + 1, h, W, SF_MODE_VOLUME, &err);
    m = sf_metrics_mismatches(&a, &c, &first);
    check(m == (size_t)((w + 1) * h), "mismatches-shape", "shape differs -> %zu, want %d", m, (w + 1) * h);
    sf_frame_free(&c);

    /* error against a double reference: exactly the frame's own values -> 0 LSB,
     * PSNR at the cap; one colour lane off by 3 LSB -> max 3 LSB and the PSNR of
     * that one error over 3n lanes. The T lane is not part of the display error. */
    double *ref = malloc(n * SF_LANES * sizeof *ref);
    for (size_t i = 0; i < n * SF_LANES; i++)
        ref[i] = (double)a.px[i] / 65535.0;
    double lsb, psnr;
    sf_metrics_error(&a, ref, &lsb, &psnr);
    check(lsb < 1e-9 && psnr == SF_METRICS_PSNR_CAP, "error-equal", "%.3g LSB, %.1f dB", lsb, psnr);
    ref[7 * SF_LANES + 1] += 3.0 / 65535.0;
    ref[9 * SF_LANES + 3] += 100.0 / 65535.0; /* T: ignored */
    sf_metrics_error(&a, ref, &lsb, &psnr);
    double e = 3.0 / 65535.0, want = -10.0 * log10(e * e / (3.0 * (double)n));
    check(fabs(lsb - 3.0) < 1e-6 && fabs(psnr - want) < 1e-6, "error-known", "%.6f LSB (want 3), %.4f dB (want %.4f)",
          lsb, psnr, want);

    /* 8-bit conversion: 0 and max exact, the middle rounded */
    a.px[0] = 0, a.px[1] = 65535, a.px[2] = 32768;
    unsigned char *rgb = malloc(n * 3);
    sf_frame_rgb8(&a, rgb);
    check(rgb[0] == 0 && rgb[1] == 255 && rgb[2] == 128, "rgb8", "%u %u %u (want 0 255 128)", rgb[0], rgb[1], rgb[2]);
    free(rgb);
    free(ref);
    sf_frame_free(&a);
    sf_frame_free(&b);
    return check_exit();
}
