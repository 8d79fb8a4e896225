/* test_render_units.c — the ray caster's parts against analytic values:
 * trilinear interpolation and central-difference gradients (a linear ramp, exact;
 * Marschner-Lobb, within the Taylor bound of trilinear interpolation), opacity
 * correction for the step size, the isosurface hit and its Z, quantization (0 and 1
 * exact, monotone, C <= 1-T kept, NaN rejected), the background composite, the
 * transfer-function tables and their empty-range test, Blinn-Phong, cameras and
 * option checking. Each check is paired with a wrong variant that must fail it.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_check.h"
#include "render_internal.h"
#include "sf_quant.h"
#include "sf_render.h"
#include "sf_sample.h"
#include "sf_shade.h"
#include "sf_tree.h"

static unsigned long long rng_state = 0x9e3779b97f4a7c15ull;
static double urand(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) / 9007199254740992.0;
}

static void vol_alloc(sf_volume *v, const int dims[3], const double sp[3])
{
    memset(v, 0, sizeof *v);
    memcpy(v->dims, dims, sizeof v->dims);
    memcpy(v->spacing, sp, sizeof v->spacing);
    v->data = calloc((size_t)dims[0] * dims[1] * dims[2], sizeof *v->data);
    snprintf(v->name, sizeof v->name, "unit volume");
}

static void tf_simple(sf_tf *tf, double lo, double hi, double a)
{
    memset(tf, 0, sizeof *tf);
    sf_tf_add_color(tf, lo, 1, 1, 1, NULL);
    sf_tf_add_alpha(tf, lo, a, NULL);
    sf_tf_add_alpha(tf, hi, a, NULL);
}

/* A renderer over v with one block, and that block's copy. */
static sf_renderer *one_block(const sf_volume *v, const sf_tf *tf, sf_render_opts *o, sf_block_data **bd)
{
    sf_err err;
    sf_renderer *r;
    if (sf_renderer_new(v, tf, o, &r, &err)) {
        printf("renderer: %s\n", err.msg);
        exit(2);
    }
    if (sf_block_data_get(r, 0, bd, &err)) {
        printf("block: %s\n", err.msg);
        exit(2);
    }
    return r;
}

/* ---------------------------------------------------------------- ramp */

static void test_ramp(void)
{
    /* f = a i + b j + c k in voxel coordinates; spacing makes the world gradient
     * (a/sx, b/sy, c/sz). Trilinear reproduces f, central differences (one-sided at
     * the edges) give the gradient, everywhere including the faces. */
    int dims[3] = {9, 7, 6};
    double sp[3] = {1.0, 2.0, 0.5}, A = 1.5, B = -0.75, C = 2.25;
    sf_volume v;
    vol_alloc(&v, dims, sp);
    for (int z = 0; z < dims[2]; z++)
        for (int y = 0; y < dims[1]; y++)
            for (int x = 0; x < dims[0]; x++)
                v.data[x + dims[0] * (y + dims[1] * z)] = (float)(A * x + B * y + C * z);
    sf_tf tf;
    tf_simple(&tf, -100, 100, 0.5);
    sf_render_opts o;
    sf_render_opts_default(&o);
    sf_block_data *bd;
    sf_renderer *r = one_block(&v, &tf, &o, &bd);
    double ei = 0, eg = 0, en = 0, eg_bad = 0;
    for (int n = 0; n < 20000; n++) {
        double p[3], g[3];
        for (int a = 0; a < 3; a++) /* a fifth of the points on a face */
            p[a] = n % 5 == 0 && a == n % 3 ? (n % 2 ? 0.0 : dims[a] - 1) : urand() * (dims[a] - 1);
        double exact = A * p[0] + B * p[1] + C * p[2];
        ei = fmax(ei, fabs(sf_sample_trilinear(bd, dims, p) - exact));
        en = fmax(en, fabs(sf_sample_nearest(bd, dims, p) - exact));
        sf_sample_gradient(bd, dims, p, g);
        double ge[3] = {A / sp[0], B / sp[1], C / sp[2]};
        for (int a = 0; a < 3; a++)
            eg = fmax(eg, fabs(g[a] - ge[a]));
        /* The wrong variant: a plain clamped central difference, (v[i+1]-v[i-1])/2h
         * even where i+1 or i-1 was clamped at the edge. */
        int i0[3] = {(int)p[0], (int)p[1], (int)p[2]};
        int lo = i0[0] > 0 ? i0[0] - 1 : 0, hi = i0[0] + 1 < dims[0] ? i0[0] + 1 : dims[0] - 1;
        double gbad = ((double)sf_volume_at(&v, hi, i0[1], i0[2]) - sf_volume_at(&v, lo, i0[1], i0[2])) / (2.0 * sp[0]);
        eg_bad = fmax(eg_bad, fabs(gbad - ge[0]));
    }
    check(ei < 1e-5, "ramp-trilinear-exact", "max |trilinear - a x+b y+c z| = %.3g over 20000 points (< 1e-5)", ei);
    check(en > 0.1, "ramp-trilinear-negative", "nearest interpolation misses by %.3g (> 0.1)", en);
    check(eg < 1e-5, "ramp-gradient-exact", "max |central difference - (a/sx, b/sy, c/sz)| = %.3g (< 1e-5)", eg);
    check(eg_bad > 0.1, "ramp-gradient-negative", "a clamped central difference without the edge divisor misses by %.3g",
          eg_bad);
    sf_renderer_free(r);
    free(v.data);
}

/* ---------------------------------------------------------------- Marschner-Lobb */

/* f on [-1,1]^3 with fM = 6, alpha = 0.25 (Marschner & Lobb 1994). */
static double ml(double x, double y, double z)
{
    double r = sqrt(x * x + y * y);
    return (1.0 - sin(M_PI * z / 2.0) + 0.25 * (1.0 + cos(2.0 * M_PI * 6.0 * cos(M_PI * r / 2.0)))) / 2.5;
}

static void test_ml(void)
{
    /* Bound. Trilinear interpolation errs by at most sum_a h_a^2/8 max|d2f/dx_a^2|
     * (each 1-D lerp errs by h^2/8 |f''|, and lerps in y, z do not enlarge the x
     * error). With c = alpha/(2(1+alpha)) = 0.1, phi(r) = 2 pi fM cos(pi r/2):
     * |phi'| <= pi^2 fM, |phi''| <= pi^3 fM / 2, |phi'/r| <= pi^3 fM / 2, so for the
     * radial term R = c cos(phi): |f_xx| <= |R''| + |R'/r| <= c (pi^4 fM^2 +
     * pi^3 fM/2) + c pi^3 fM/2, the same for y, and |f_zz| <= (pi/2)^2 / (2(1+alpha)).
     * Plus float storage of the voxels (1e-6). */
    int n = 129;
    double h = 2.0 / (n - 1), fM = 6.0, c = 0.1, p3 = M_PI * M_PI * M_PI;
    double fxx = c * (pow(M_PI, 4) * fM * fM + p3 * fM / 2.0) + c * p3 * fM / 2.0;
    double fzz = (M_PI / 2.0) * (M_PI / 2.0) / 2.5;
    double bound = h * h / 8.0 * (2.0 * fxx + fzz) + 1e-6;
    int dims[3] = {n, n, n};
    double sp[3] = {1, 1, 1};
    sf_volume v;
    vol_alloc(&v, dims, sp);
    for (int z = 0; z < n; z++)
        for (int y = 0; y < n; y++)
            for (int x = 0; x < n; x++)
                v.data[x + n * (y + n * z)] = (float)ml(-1 + h * x, -1 + h * y, -1 + h * z);
    sf_tf tf;
    tf_simple(&tf, 0, 1, 0.5);
    sf_render_opts o;
    sf_render_opts_default(&o);
    sf_block_data *bd;
    sf_renderer *r = one_block(&v, &tf, &o, &bd);
    double e = 0, eshift = 0, esum = 0;
    int N = 20000;
    for (int k = 0; k < N; k++) {
        double p[3], q[3];
        for (int a = 0; a < 3; a++)
            p[a] = urand() * (n - 1);
        double exact = ml(-1 + h * p[0], -1 + h * p[1], -1 + h * p[2]);
        double d = fabs(sf_sample_trilinear(bd, dims, p) - exact);
        e = fmax(e, d);
        esum += d;
        /* The wrong variant: the sample position off by half a voxel in x. */
        memcpy(q, p, sizeof q);
        q[0] = p[0] + 0.5 <= n - 1 ? p[0] + 0.5 : p[0] - 0.5;
        eshift = fmax(eshift, fabs(sf_sample_trilinear(bd, dims, q) - exact));
    }
    check(e <= bound, "ml-trilinear-bound", "ML %d^3: max error %.4g, mean %.3g, within the Taylor bound %.4g", n, e,
          esum / N, bound);
    check(eshift > bound, "ml-trilinear-negative", "half a voxel off: max error %.4g exceeds the bound %.4g", eshift,
          bound);
    sf_renderer_free(r);
    free(v.data);
}

/* ---------------------------------------------------------------- rays */

/* A homogeneous slab: opacity correction makes T depend on length, not on step. */
static void test_opacity_correction(void)
{
    int dims[3] = {33, 9, 9};
    double sp[3] = {1, 1, 1};
    sf_volume v;
    vol_alloc(&v, dims, sp);
    for (size_t i = 0; i < 33 * 81; i++)
        v.data[i] = 1.0f;
    sf_tf tf;
    tf_simple(&tf, 0, 2, 0.1);
    tf.step0 = 1.0;
    double dir[3] = {-1, 0, 0}, up[3] = {0, 0, 1};
    sf_camera cam;
    sf_camera_fit(dims, sp, dir, up, 0, &cam);
    static const double steps[] = {1.0, 0.5, 0.25};
    for (int i = 0; i < 3; i++) {
        sf_render_opts o;
        sf_render_opts_default(&o);
        o.width = o.height = 1; /* one ray, through the centre, along x */
        o.step = steps[i];
        o.shading = 0;
        o.et_threshold = 0.0;
        o.empty_skip = 0;
        sf_err err;
        sf_renderer *r;
        sf_fframe f;
        if (sf_renderer_new(&v, &tf, &o, &r, &err) || sf_render_block(r, &cam, 0, &f, &err)) {
            check(0, "opacity-correction", "%s", err.msg);
            return;
        }
        /* Lattice points 16 + k*step inside [0, 32]: 32/step + 1 of them. */
        double ns = 32.0 / steps[i] + 1.0;
        double expect = pow(0.9, ns * steps[i]), naive = pow(0.9, ns);
        double *p = f.px;
        check(fabs(p[3] - expect) < 1e-12 && fabs(p[0] - (1.0 - p[3])) < 1e-12, "opacity-correction",
              "step %g: T = %.12f, expected 0.9^(%g*%g) = %.12f; C = 1-T", steps[i], p[3], ns, steps[i], expect);
        if (steps[i] != 1.0)
            check(fabs(naive - expect) > 1e-3, "opacity-correction-negative",
                  "uncorrected opacity would give T = %.6f", naive);
        sf_fframe_free(&f);
        sf_renderer_free(r);
    }
    free(v.data);
}

/* Isosurface of a ramp: the hit is where the ramp crosses the value, exactly. */
static void test_iso(void)
{
    int dims[3] = {33, 9, 9};
    double sp[3] = {1, 1, 1};
    sf_volume v;
    vol_alloc(&v, dims, sp);
    for (int z = 0; z < 9; z++)
        for (int y = 0; y < 9; y++)
            for (int x = 0; x < 33; x++)
                v.data[x + 33 * (y + 9 * z)] = (float)x;
    sf_tf tf;
    memset(&tf, 0, sizeof tf);
    sf_tf_add_color(&tf, 0, 1, 0, 0, NULL);
    sf_tf_add_color(&tf, 32, 0, 0, 1, NULL);
    sf_tf_add_alpha(&tf, 0, 1, NULL);
    double dir[3] = {-1, 0, 0}, up[3] = {0, 0, 1};
    sf_camera cam;
    sf_camera_fit(dims, sp, dir, up, 0, &cam);
    for (int trial = 0; trial < 2; trial++) {
        sf_render_opts o;
        sf_render_opts_default(&o);
        o.width = o.height = 1;
        o.mode = SF_MODE_Z;
        o.isovalue = trial == 0 ? 10.3 : 40.0; /* 40: no crossing */
        o.shading = 0;
        o.step = 0.7;
        sf_err err;
        sf_renderer *r;
        sf_fframe f;
        if (sf_renderer_new(&v, &tf, &o, &r, &err) || sf_render_block(r, &cam, 0, &f, &err)) {
            check(0, "iso", "%s", err.msg);
            return;
        }
        double *p = f.px;
        if (trial == 0) {
            /* Z = (t - near)/(far - near); near = depth of the centre - R, far = + R,
             * R the bounding sphere; the hit is 16 - 10.3 in front of the centre. */
            double R = sqrt(16.0 * 16.0 + 4.0 * 4.0 + 4.0 * 4.0);
            double z = (R - (16.0 - 10.3)) / (2.0 * R), rgb[3];
            sf_tf_color(&tf, 10.3, rgb);
            check(fabs(p[3] - z) < 1e-9 && fabs(p[0] - rgb[0]) < 1e-6 && fabs(p[2] - rgb[2]) < 1e-6, "iso-hit",
                  "ramp x = 10.3 hit at Z %.12f (expected %.12f), colour %.4f %.4f %.4f", p[3], z, p[0], p[1], p[2]);
            check(fabs(p[3] - (R - 16.0 + 10.0) / (2.0 * R)) > 1e-4, "iso-hit-negative",
                  "the hit is between samples, not at the voxel before it");
        } else {
            check(p[3] == 1.0 && p[0] == 0.0, "iso-miss", "no crossing: Z = %g (1 = no hit), C = %g", p[3], p[0]);
        }
        sf_fframe_free(&f);
        sf_renderer_free(r);
    }
    free(v.data);
}

/* ---------------------------------------------------------------- quantization */

static void test_quantize(void)
{
    static const int ws[] = {8, 12, 16, 24};
    for (int wi = 0; wi < 4; wi++) {
        int w = ws[wi];
        uint32_t m = sf_max(w), q[4];
        double zero[4] = {0, 0, 0, 1}, one[4] = {1, 1, 1, 0};
        sf_quantize_pixel(zero, w, SF_MODE_VOLUME, q);
        int ok0 = q[0] == 0 && q[1] == 0 && q[2] == 0 && q[3] == m;
        sf_quantize_pixel(one, w, SF_MODE_VOLUME, q);
        int ok1 = q[0] == m && q[1] == m && q[2] == m && q[3] == 0;
        check(ok0 && ok1, "quant-ends", "W=%d: 0 -> 0 and 1.0 -> %u exactly", w, m);
        /* Monotone over a fine sweep (T = 0 so no colour is capped). */
        uint32_t prev = 0, prevt = 0;
        int mono = 1;
        for (int i = 0; i <= 200000; i++) {
            double x = i / 200000.0, in[4] = {x, x, x, x};
            sf_quantize_pixel(in, w, SF_MODE_VOLUME, q);
            double c0[4] = {x, x, x, 0.0};
            uint32_t qc[4];
            sf_quantize_pixel(c0, w, SF_MODE_VOLUME, qc);
            if (qc[0] < prev || q[3] < prevt)
                mono = 0;
            prev = qc[0];
            prevt = q[3];
        }
        check(mono, "quant-monotone", "W=%d: non-decreasing over 200001 values", w);
        if (wi == 0) {
            /* The same scan catches a decrease: a quantizer that wraps at 1.0 (the
             * classic (uint8_t)(v*256) bug) fails it. */
            int mono_bad = 1;
            uint32_t pv = 0;
            for (int i = 0; i <= 200000; i++) {
                uint32_t qb = (uint32_t)((double)i / 200000.0 * 256.0) & m;
                if (qb < pv)
                    mono_bad = 0;
                pv = qb;
            }
            check(!mono_bad, "quant-monotone-negative", "a wrapping quantizer is caught");
        }
        /* C <= 1-T on the boundary C = 1-T, including T exactly on a rounding tie,
         * where rounding C and T independently breaks it. */
        int bad = 0, bad_naive = 0;
        for (int i = 0; i < 100000; i++) {
            double t = (i % 2 ? floor(urand() * m) + 0.5 : urand() * m) / m;
            double in[4] = {1.0 - t, (1.0 - t) * urand(), 1.0 - t, t};
            sf_quantize_pixel(in, w, SF_MODE_VOLUME, q);
            for (int c = 0; c < 3; c++) {
                bad += q[c] + q[3] > m;
                bad_naive += sf_unorm(in[c], w) + sf_unorm(in[3], w) > m;
            }
        }
        check(bad == 0, "quant-invariant", "W=%d: C <= max - T in all 300000 lanes on the boundary", w);
        check(bad_naive > 0, "quant-invariant-negative", "W=%d: rounding C and T independently breaks it %d times", w,
              bad_naive);
        double zh[4] = {0.5, 0.5, 0.5, nextafter(1.0, 0.0)}, zn[4] = {0, 0, 0, 1.0};
        sf_quantize_pixel(zh, w, SF_MODE_Z, q);
        uint32_t zq = q[3];
        sf_quantize_pixel(zn, w, SF_MODE_Z, q);
        check(zq == m - 1 && q[3] == m, "quant-z", "W=%d: a hit at Z just below 1 -> %u, no hit -> %u", w, zq, q[3]);
    }
    /* NaN and infinity are errors naming the block and pixel. */
    sf_fframe f;
    sf_fframe_init(&f, 5, 4, SF_MODE_VOLUME, NULL);
    f.block = 7;
    sf_frame out;
    sf_err err;
    int rc_ok = sf_fframe_quantize(&f, 16, &out, &err);
    if (rc_ok == 0)
        sf_frame_free(&out);
    sf_fframe_pixel(&f, 3, 2)[1] = NAN;
    int rc = sf_fframe_quantize(&f, 16, &out, &err);
    check(rc_ok == 0 && rc == -1 && strstr(err.msg, "block 7 pixel (3,2)"), "quant-nan",
          "a valid frame quantizes; a NaN is refused: %s", rc ? err.msg : "accepted");
    sf_fframe_pixel(&f, 3, 2)[1] = INFINITY;
    rc = sf_fframe_quantize(&f, 16, &out, &err);
    check(rc == -1, "quant-inf", "infinity is refused: %s", rc ? err.msg : "accepted");
    sf_fframe_free(&f);
}

static void test_background(void)
{
    sf_frame root, disp;
    sf_frame_init(&root, 3, 1, 16, SF_MODE_VOLUME, NULL);
    uint32_t m = sf_max(16);
    uint32_t *p1 = sf_frame_pixel(&root, 1, 0), *p2 = sf_frame_pixel(&root, 2, 0);
    p1[0] = 1000, p1[1] = 2000, p1[2] = 3000, p1[3] = 0;                /* opaque */
    p2[0] = 10000, p2[1] = 0, p2[2] = 20000, p2[3] = m / 2;             /* half */
    double bg[3] = {0.25, 0.5, 1.0};
    int sat = 0;
    sf_frame_background(&root, bg, 1, &disp, &sat, NULL);
    uint32_t *d0 = sf_frame_pixel(&disp, 0, 0), *d1 = sf_frame_pixel(&disp, 1, 0), *d2 = sf_frame_pixel(&disp, 2, 0);
    int ok = d0[0] == sf_unorm(0.25, 16) && d0[1] == sf_unorm(0.5, 16) && d0[2] == m && d0[3] == 0;
    ok = ok && d1[0] == 1000 && d1[1] == 2000 && d1[2] == 3000 && d1[3] == 0;
    double want = 10000 + 0.25 * m * ((double)(m / 2) / m);
    ok = ok && fabs((double)d2[0] - want) <= 1.0 && d2[3] == 0 && !sat;
    check(ok, "background-volume", "identity -> background, opaque -> itself, T=0.5 -> C + bg T (%u vs %.1f)", d2[0],
          want);
    check(d2[0] != p2[0], "background-negative", "a half-transparent pixel does change (%u -> %u)", p2[0], d2[0]);
    sf_frame_free(&disp);
    sf_frame_free(&root);
    sf_frame_init(&root, 2, 1, 16, SF_MODE_Z, NULL); /* identity: C = 0, Z = max */
    p1 = sf_frame_pixel(&root, 1, 0);
    p1[0] = 7, p1[1] = 8, p1[2] = 9, p1[3] = 100;
    sf_frame_background(&root, bg, 1, &disp, &sat, NULL);
    d0 = sf_frame_pixel(&disp, 0, 0);
    d1 = sf_frame_pixel(&disp, 1, 0);
    check(d0[0] == sf_unorm(0.25, 16) && d1[0] == 7 && d1[3] == 100, "background-z",
          "no hit shows the background, a hit its colour");
    sf_frame_free(&disp);
    sf_frame_free(&root);
}

/* ---------------------------------------------------------------- TF, shading, camera, options */

static void test_tf(void)
{
    sf_tf tf;
    memset(&tf, 0, sizeof tf);
    sf_tf_add_color(&tf, 10, 0, 0.5, 1, NULL);
    sf_tf_add_color(&tf, 20, 1, 0.5, 0, NULL);
    sf_tf_add_alpha(&tf, 10, 0, NULL);
    sf_tf_add_alpha(&tf, 12, 0, NULL);
    sf_tf_add_alpha(&tf, 15, 0.8, NULL);
    sf_tf_add_alpha(&tf, 17, 0, NULL);
    double rgb[3];
    sf_tf_color(&tf, 15, rgb);
    int ok = fabs(rgb[0] - 0.5) < 1e-15 && fabs(sf_tf_opacity(&tf, 15) - 0.8) < 1e-15 &&
             fabs(sf_tf_opacity(&tf, 13.5) - 0.4) < 1e-15 && sf_tf_opacity(&tf, 5) == 0 && sf_tf_opacity(&tf, 99) == 0;
    check(ok, "tf-exact", "piecewise-linear evaluation at and between points, clamped outside");
    sf_err err;
    sf_tf bad = tf;
    bad.alpha[2][0] = 11; /* out of order */
    int r1 = sf_tf_check(&bad, &err);
    check(r1 == -1 && strstr(err.msg, "opacity point 2"), "tf-check-order", "%s", err.msg);
    bad = tf;
    bad.color[1][2] = 1.5;
    int r2 = sf_tf_check(&bad, &err);
    check(r2 == -1 && strstr(err.msg, "colour point 1"), "tf-check-range", "%s", err.msg);
    check(sf_tf_check(&tf, &err) == 0, "tf-check-negative", "a good transfer function passes");
    /* The empty-range test is sound (never calls a range empty that classifies to
     * something) and sharp (finds the empty ranges). */
    sf_tf_lut lut;
    sf_tf_lut_build(&tf, 257, &lut, NULL);
    int unsound = 0, found_empty = 0, found_full = 0;
    for (int i = 0; i < 20000; i++) {
        double a = 5 + 20 * urand(), b = a + 3 * urand() * urand();
        int e = sf_tf_lut_range_empty(&lut, a, b), any = 0;
        for (int k = 0; k <= 400 && !any; k++)
            any = sf_lut_alpha(&lut, a + (b - a) * k / 400.0) > 0;
        unsound += e && any;
        found_empty += e;
        found_full += !e;
    }
    check(unsound == 0 && found_empty > 1000 && found_full > 1000, "tf-empty-range",
          "%d empty and %d non-empty ranges, %d called empty wrongly", found_empty, found_full, unsound);
    /* The wrong variant: judging a range by its endpoints only. */
    int endpoint_wrong = !(sf_lut_alpha(&lut, 11) > 0) && !(sf_lut_alpha(&lut, 18) > 0) &&
                         !sf_tf_lut_range_empty(&lut, 11, 18);
    check(endpoint_wrong, "tf-empty-range-negative", "[11,18] has zero opacity at both ends but not inside");
    sf_tf_lut_free(&lut);
}

static void test_shade(void)
{
    sf_shade_params s = {0.3, 0.6, 0.25, 10, {0, 0, 0}, 1};
    double d[3] = {0, 0, -1}, g[3] = {0, 0, 5}, rgb[3] = {0.5, 0.2, 0.1};
    sf_shade(&s, g, d, rgb); /* normal faces the eye (flipped), headlight: N.L = N.H = 1 */
    int ok = fabs(rgb[0] - (0.5 * 0.9 + 0.25)) < 1e-12 && fabs(rgb[2] - (0.1 * 0.9 + 0.25)) < 1e-12;
    double g2[3] = {5, 0, 0}, rgb2[3] = {0.5, 0.2, 0.1};
    sf_shade(&s, g2, d, rgb2); /* grazing: ambient only */
    ok = ok && fabs(rgb2[0] - 0.5 * 0.3) < 1e-12;
    check(ok, "shade-blinn-phong", "facing: %.4f (expect %.4f); grazing: %.4f (expect %.4f)", rgb[0], 0.5 * 0.9 + 0.25,
          rgb2[0], 0.15);
    check(fabs(rgb[0] - rgb2[0]) > 0.1, "shade-negative", "the normal matters");
}

static void test_camera_and_opts(void)
{
    sf_err err;
    sf_camera c;
    int dims[3] = {20, 30, 10};
    double sp[3] = {1, 1, 2}, dir[3] = {1, 2, 0.5}, up[3] = {0, 0, 1};
    sf_camera_fit(dims, sp, dir, up, 1, &c);
    int good = sf_camera_check(&c, &err) == 0;
    sf_camera b = c;
    memcpy(b.target, b.eye, sizeof b.eye);
    int e1 = sf_camera_check(&b, &err) == -1 && strstr(err.msg, "coincide");
    b = c;
    b.up[0] = b.target[0] - b.eye[0], b.up[1] = b.target[1] - b.eye[1], b.up[2] = b.target[2] - b.eye[2];
    int e2 = sf_camera_check(&b, &err) == -1 && strstr(err.msg, "parallel");
    b = c;
    b.fov_y = 0;
    int e3 = sf_camera_check(&b, &err) == -1 && strstr(err.msg, "fov_y");
    check(good && e1 && e2 && e3, "camera-check", "fit camera valid; coincident eye, parallel up, zero fov refused");
    /* The fit camera frames the volume: every corner projects inside the image. */
    sf_volume v;
    vol_alloc(&v, dims, sp);
    sf_tf tf;
    tf_simple(&tf, 0, 1, 0.5);
    sf_render_opts o;
    sf_render_opts_default(&o);
    o.width = 64;
    o.height = 64;
    sf_renderer *r;
    sf_renderer_new(&v, &tf, &o, &r, &err);
    for (int persp = 0; persp < 2; persp++) {
        sf_camera_fit(dims, sp, dir, up, persp, &c);
        sf_view view;
        sf_view_make(&c, r, &view, &err);
        double wa[3] = {0, 0, 0}, wb[3] = {19, 29, 18}, rect[4];
        int ir[4];
        sf_view_rect(&view, wa, wb, ir);
        for (int k = 0; k < 4; k++)
            rect[k] = ir[k];
        int inside = ir[0] > 0 && ir[1] > 0 && ir[2] < 64 && ir[3] < 64 && ir[2] - ir[0] > 20;
        check(inside, "camera-fit", "%s: volume projects to pixels [%g,%g)x[%g,%g) of 64x64",
              persp ? "perspective" : "parallel", rect[0], rect[2], rect[1], rect[3]);
    }
    /* Orbit: the eye stays at one distance, frame k/2 is opposite frame 0. */
    sf_camera o0, o1;
    sf_camera_orbit(dims, sp, 0, 8, 20, 1, &o0);
    sf_camera_orbit(dims, sp, 4, 8, 20, 1, &o1);
    double d0 = 0, d1 = 0, dx = 0;
    for (int a = 0; a < 3; a++) {
        d0 += pow(o0.eye[a] - o0.target[a], 2);
        d1 += pow(o1.eye[a] - o1.target[a], 2);
    }
    dx = (o0.eye[0] - o0.target[0]) + (o1.eye[0] - o1.target[0]) + (o0.eye[1] - o0.target[1]) +
         (o1.eye[1] - o1.target[1]);
    check(fabs(d0 - d1) < 1e-9 && fabs(dx) < 1e-9 && o0.eye[1] < o0.target[1], "camera-orbit",
          "constant distance, frame 4 of 8 opposite frame 0, frame 0 on the -y side");
    sf_renderer_free(r);

    /* Options: each bad knob is refused with a message naming it. */
    struct {
        const char *name;
        void (*set)(sf_render_opts *);
    } cases[] = {
        {"step", NULL}, {"block grid", NULL}, {"threshold", NULL}, {"threads", NULL}, {"brick", NULL}, {"znear", NULL},
    };
    for (int i = 0; i < 6; i++) {
        sf_render_opts_default(&o);
        switch (i) {
        case 0: o.step = -1; break;
        case 1: o.grid[1] = 0; break;
        case 2: o.et_threshold = 1.0; break;
        case 3: o.threads = -2; break;
        case 4: o.brick = 0; break;
        default: o.znear = 5, o.zfar = 1; break;
        }
        int rc = sf_renderer_new(&v, &tf, &o, &r, &err);
        check(rc == -1 && strstr(err.msg, cases[i].name), "opts-check", "bad %s: %s", cases[i].name,
              rc ? err.msg : "accepted");
        if (rc == 0)
            sf_renderer_free(r);
    }
    sf_render_opts_default(&o);
    int rc = sf_renderer_new(&v, &tf, &o, &r, &err);
    check(rc == 0, "opts-check-negative", "the defaults are accepted");
    if (rc == 0)
        sf_renderer_free(r);
    free(v.data);
}

int main(void)
{
    test_ramp();
    test_ml();
    test_opacity_correction();
    test_iso();
    test_quantize();
    test_background();
    test_tf();
    test_shade();
    test_camera_and_opts();
    return check_exit();
}
