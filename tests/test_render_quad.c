/* test_render_quad.c — the four-ray quad march (sf_cast_quad, what sf_render_blocks
 * runs) against the one-ray loop (sf_cast_ray) pixel by pixel, bit for bit, with
 * the AVX2 build and the baseline build, over volumes with empty space, shading on
 * and off, steps that do and do not need opacity correction, early termination on
 * and off, parallel and perspective cameras, one block and four; the counters
 * (samples, classified, skipped, terminated) must agree too. The comparison is
 * shown able to fail: the one-ray loop with a slightly different early-termination
 * threshold must differ.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "render_internal.h"
#include "sf_render.h"
#include "sf_synth.h"
#include "render_fixture.h"

static int make_volume(int kind, sf_volume *v) { return fixture_volume(kind, v, "quad_volume"); }

static void make_tf(sf_tf *tf) { fixture_tf(tf); }

typedef struct result {
    long mismatched, pixels;
    sf_render_stats quad, one;
} result;

/* Render with sf_render_blocks (quads) and again ray by ray with `ref` (the same
 * options, or a deliberately different renderer), compare every pixel of every block. */
static int compare(sf_renderer *r, sf_renderer *ref, const sf_camera *cam, int avx2, result *res)
{
    sf_err err;
    memset(res, 0, sizeof *res);
    r->simd_avx2 = avx2;
    int nb = sf_renderer_nblocks(r);
    sf_fframe *ff = calloc((size_t)nb, sizeof *ff);
    if (!ff || sf_render_blocks(r, cam, NULL, ff, &err)) {
        check(0, "quad_render", "%s", ff ? err.msg : "out of memory");
        free(ff);
        return -1;
    }
    sf_renderer_stats(r, &res->quad);
    sf_view view;
    if (sf_view_make(cam, ref, &view, &err)) {
        check(0, "quad_view", "%s", err.msg);
        return -1;
    }
    for (int b = 0; b < nb; b++) {
        sf_block_data *bd;
        if (sf_block_data_get(ref, b, &bd, &err)) {
            check(0, "quad_block", "%s", err.msg);
            return -1;
        }
        const sf_fframe *f = &ff[b];
        for (int y = f->rect[1]; y < f->rect[3]; y++)
            for (int x = f->rect[0]; x < f->rect[2]; x++) {
                double px[4];
                sf_cast_ray(ref, bd, &view, x, y, px, &res->one);
                res->pixels++;
                res->mismatched += memcmp(px, sf_fframe_pixel(f, x, y), sizeof px) != 0;
            }
        sf_fframe_free(&ff[b]);
    }
    free(ff);
    return 0;
}

int main(void)
{
    long runs = 0, bad_pixels = 0, pixels = 0, bad_stats = 0, runs_avx2 = 0;
    long long samples = 0, classified = 0, skipped = 0, terminated = 0;
    int have_avx2 = sf_cpu_avx2();
    for (int kind = 0; kind < 2; kind++) {
        sf_volume v;
        if (make_volume(kind, &v))
            return check_exit();
        sf_tf tf;
        make_tf(&tf);
        for (int cfg = 0; cfg < 8; cfg++) {
            sf_render_opts o;
            sf_render_opts_default(&o);
            o.width = 61; /* odd: quads cut at the image and rectangle edges */
            o.height = 47;
            o.threads = 2;
            o.shading = cfg & 1;
            o.step = cfg & 2 ? 0.7 : 0.0;          /* opacity correction or none */
            o.et_threshold = cfg & 4 ? 0.0 : 0.02; /* early termination or none */
            for (int grid = 0; grid < 2; grid++) {
                o.grid[0] = o.grid[1] = grid ? 2 : 1;
                sf_renderer *r;
                sf_err err;
                if (sf_renderer_new(&v, &tf, &o, &r, &err)) {
                    check(0, "quad_renderer", "%s", err.msg);
                    return check_exit();
                }
                for (int persp = 0; persp < 2; persp++) {
                    sf_camera cam;
                    sf_camera_orbit(v.dims, v.spacing, 3 + cfg, 17, 25.0, persp, &cam);
                    for (int avx2 = 0; avx2 <= have_avx2; avx2++) {
                        result res;
                        if (compare(r, r, &cam, avx2, &res))
                            return check_exit();
                        runs++;
                        runs_avx2 += avx2;
                        bad_pixels += res.mismatched;
                        pixels += res.pixels;
                        bad_stats += res.quad.samples != res.one.samples ||
                                     res.quad.classified != res.one.classified ||
                                     res.quad.skipped != res.one.skipped ||
                                     res.quad.terminated != res.one.terminated || res.quad.rays != res.one.rays;
                        samples += res.quad.samples;
                        classified += res.quad.classified;
                        skipped += res.quad.skipped;
                        terminated += res.quad.terminated;
                    }
                }
                sf_renderer_free(r);
            }
        }
        sf_volume_free(&v);
    }
    check(bad_pixels == 0 && pixels > 0 && skipped > 0 && terminated > 0, "quad_equals_one_ray",
          "%ld renders (%ld with the AVX2 build), %ld pixels: %ld differ from the one-ray loop in any bit "
          "(%lld samples, %lld classified, %lld skipped, %lld rays stopped early)",
          runs, runs_avx2, pixels, bad_pixels, samples, classified, skipped, terminated);
    check(bad_stats == 0, "quad_counters", "%ld of %ld renders count samples, classified, skipped, terminated "
          "or rays differently from the one-ray loop", bad_stats, runs);

    /* The comparison can fail: the one-ray loop of a renderer whose early
     * termination stops at 0.021 instead of 0.02. */
    sf_volume v;
    if (make_volume(0, &v))
        return check_exit();
    sf_tf tf;
    make_tf(&tf);
    sf_render_opts o;
    sf_render_opts_default(&o);
    o.width = o.height = 48;
    o.et_threshold = 0.02;
    sf_renderer *r, *other;
    sf_err err;
    if (sf_renderer_new(&v, &tf, &o, &r, &err))
        return check(0, "quad_renderer", "%s", err.msg), check_exit();
    o.et_threshold = 0.021;
    if (sf_renderer_new(&v, &tf, &o, &other, &err))
        return check(0, "quad_renderer", "%s", err.msg), check_exit();
    sf_camera cam;
    sf_camera_orbit(v.dims, v.spacing, 2, 9, 20.0, 0, &cam);
    result res;
    if (compare(r, other, &cam, have_avx2, &res) == 0)
        check(res.mismatched > 0, "quad_compare_detects", "against early termination at 0.021: %ld of %ld "
              "pixels differ (the check can fail)", res.mismatched, res.pixels);
    sf_renderer_free(r);
    sf_renderer_free(other);
    sf_volume_free(&v);
    return check_exit();
}
