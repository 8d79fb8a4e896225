/* tf.c — transfer functions: checking, exact piecewise-linear evaluation, and the
 * classification tables the ray caster samples (render_internal.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render_internal.h"

static int finite01(double x) { return isfinite(x) && x >= 0.0 && x <= 1.0; }

int sf_tf_check(const sf_tf *tf, sf_err *err)
{
    if (tf->ncolor < 1 || tf->ncolor > SF_TF_MAX_POINTS)
        return sf_err_set(err, "transfer function: %d colour points (need 1..%d)", tf->ncolor, SF_TF_MAX_POINTS);
    if (tf->nalpha < 1 || tf->nalpha > SF_TF_MAX_POINTS)
        return sf_err_set(err, "transfer function: %d opacity points (need 1..%d)", tf->nalpha, SF_TF_MAX_POINTS);
    for (int i = 0; i < tf->ncolor; i++) {
        const double *p = tf->color[i];
        if (!isfinite(p[0]))
            return sf_err_set(err, "transfer function: colour point %d: value is not finite", i);
        if (i > 0 && !(p[0] > tf->color[i - 1][0]))
            return sf_err_set(err, "transfer function: colour point %d: value %g not above the previous %g", i,
                              p[0], tf->color[i - 1][0]);
        for (int c = 1; c < 4; c++)
            if (!finite01(p[c]))
                return sf_err_set(err, "transfer function: colour point %d: component %g outside [0,1]", i, p[c]);
    }
    for (int i = 0; i < tf->nalpha; i++) {
        const double *p = tf->alpha[i];
        if (!isfinite(p[0]))
            return sf_err_set(err, "transfer function: opacity point %d: value is not finite", i);
        if (i > 0 && !(p[0] > tf->alpha[i - 1][0]))
            return sf_err_set(err, "transfer function: opacity point %d: value %g not above the previous %g", i,
                              p[0], tf->alpha[i - 1][0]);
        if (!finite01(p[1]))
            return sf_err_set(err, "transfer function: opacity point %d: opacity %g outside [0,1]", i, p[1]);
    }
    if (!isfinite(tf->step0) || tf->step0 < 0.0)
        return sf_err_set(err, "transfer function: step0 %g must be >= 0 (0 = one voxel)", tf->step0);
    return 0;
}

/* Piecewise-linear interpolation through points pts[i][0] (value) -> pts[i][k]. */
static double pwl(const double (*pts)[4], int n, double v, int k)
{
    if (v <= pts[0][0])
        return pts[0][k];
    if (v >= pts[n - 1][0])
        return pts[n - 1][k];
    int i = 0;
    while (i + 1 < n && pts[i + 1][0] < v)
        i++;
    double f = (v - pts[i][0]) / (pts[i + 1][0] - pts[i][0]);
    return pts[i][k] + f * (pts[i + 1][k] - pts[i][k]);
}

double sf_tf_opacity(const sf_tf *tf, double v)
{
    const double(*a)[2] = tf->alpha;
    int n = tf->nalpha;
    if (v <= a[0][0])
        return a[0][1];
    if (v >= a[n - 1][0])
        return a[n - 1][1];
    int i = 0;
    while (i + 1 < n && a[i + 1][0] < v)
        i++;
    double f = (v - a[i][0]) / (a[i + 1][0] - a[i][0]);
    return a[i][1] + f * (a[i + 1][1] - a[i][1]);
}

void sf_tf_color(const sf_tf *tf, double v, double rgb[3])
{
    for (int c = 0; c < 3; c++)
        rgb[c] = pwl(tf->color, tf->ncolor, v, c + 1);
}

int sf_tf_add_color(sf_tf *tf, double v, double r, double g, double b, sf_err *err)
{
    if (tf->ncolor >= SF_TF_MAX_POINTS)
        return sf_err_set(err, "transfer function: more than %d colour points", SF_TF_MAX_POINTS);
    if (tf->ncolor > 0 && !(v > tf->color[tf->ncolor - 1][0]))
        return sf_err_set(err, "transfer function: colour point at %g not above the previous %g", v,
                          tf->color[tf->ncolor - 1][0]);
    if (!finite01(r) || !finite01(g) || !finite01(b) || !isfinite(v))
        return sf_err_set(err, "transfer function: colour point at %g: components must be in [0,1]", v);
    double *p = tf->color[tf->ncolor++];
    p[0] = v;
    p[1] = r;
    p[2] = g;
    p[3] = b;
    return 0;
}

int sf_tf_add_alpha(sf_tf *tf, double v, double a, sf_err *err)
{
    if (tf->nalpha >= SF_TF_MAX_POINTS)
        return sf_err_set(err, "transfer function: more than %d opacity points", SF_TF_MAX_POINTS);
    if (tf->nalpha > 0 && !(v > tf->alpha[tf->nalpha - 1][0]))
        return sf_err_set(err, "transfer function: opacity point at %g not above the previous %g", v,
                          tf->alpha[tf->nalpha - 1][0]);
    if (!finite01(a) || !isfinite(v))
        return sf_err_set(err, "transfer function: opacity point at %g: opacity %g outside [0,1]", v, a);
    tf->alpha[tf->nalpha][0] = v;
    tf->alpha[tf->nalpha][1] = a;
    tf->nalpha++;
    return 0;
}

int sf_tf_lut_build(const sf_tf *tf, int n, sf_tf_lut *lut, sf_err *err)
{
    memset(lut, 0, sizeof *lut);
    if (n < 2 || n > (1 << 24))
        return sf_err_set(err, "lut_size %d: must be in 2..%d", n, 1 << 24);
    double d0 = tf->color[0][0], d1 = tf->color[tf->ncolor - 1][0];
    if (tf->alpha[0][0] < d0)
        d0 = tf->alpha[0][0];
    if (tf->alpha[tf->nalpha - 1][0] > d1)
        d1 = tf->alpha[tf->nalpha - 1][0];
    if (!(d1 > d0)) /* one value everywhere: the tables are constant anyway */
        d1 = d0 + 1.0;
    lut->n = n;
    lut->d0 = d0;
    lut->d1 = d1;
    lut->scale = (double)(n - 1) / (d1 - d0);
    lut->rgba = malloc(((size_t)n + 1) * 4 * sizeof *lut->rgba); /* + a copy of the last entry */
    lut->nonzero = malloc(((size_t)n + 1) * sizeof *lut->nonzero);
    if (!lut->rgba || !lut->nonzero) {
        sf_tf_lut_free(lut);
        return sf_err_set(err, "transfer function: out of memory for a %d-entry table", n);
    }
    lut->nonzero[0] = 0;
    for (int i = 0; i < n; i++) {
        /* Entry i holds the exact function at its value; the last entry sits on d1. */
        double v = i == n - 1 ? d1 : d0 + (double)i / lut->scale;
        double rgb[3];
        sf_tf_color(tf, v, rgb);
        double *e = lut->rgba + 4 * (size_t)i;
        e[0] = rgb[0];
        e[1] = rgb[1];
        e[2] = rgb[2];
        e[3] = sf_tf_opacity(tf, v);
        lut->nonzero[i + 1] = lut->nonzero[i] + (e[3] > 0.0);
    }
    memcpy(lut->rgba + 4 * (size_t)n, lut->rgba + 4 * ((size_t)n - 1), 4 * sizeof *lut->rgba);
    lut->frgba = malloc(((size_t)n + 1) * 4 * sizeof *lut->frgba);
    if (!lut->frgba) {
        sf_tf_lut_free(lut);
        return sf_err_set(err, "transfer function: out of memory for a %d-entry table", n);
    }
    for (size_t i = 0; i < ((size_t)n + 1) * 4; i++) /* rounded to nearest: zero stays zero */
        lut->frgba[i] = (float)lut->rgba[i];
    lut->d0f = (float)lut->d0;
    lut->scalef = (float)lut->scale;
    /* The float entries 0 .. z-1 all have opacity 0: a float index x < z - 1 reads two
     * of them (or entry 0 alone), so its opacity is exactly 0. No such prefix: never. */
    int z = 0;
    while (z < n && lut->frgba[4 * (size_t)z + 3] == 0.0f)
        z++;
    lut->zero_below_f = z >= 1 ? (float)(z - 1) : -INFINITY;
    return 0;
}

void sf_tf_lut_free(sf_tf_lut *lut)
{
    free(lut->rgba);
    free(lut->nonzero);
    free(lut->frgba);
    memset(lut, 0, sizeof *lut);
}

int sf_tf_lut_range_empty(const sf_tf_lut *lut, double lo, double hi)
{
    /* A lookup at x reads entry floor(x), and floor(x)+1 unless x is an integer, so
     * values in [lo, hi] read entries floor(x(lo)) .. ceil(x(hi)) (clamped as
     * sf_lut_index clamps). */
    double x0 = (lo - lut->d0) * lut->scale, x1 = (hi - lut->d0) * lut->scale, top = (double)(lut->n - 1);
    int i0 = !(x0 > 0.0) ? 0 : x0 >= top ? lut->n - 1 : (int)floor(x0);
    int i1 = !(x1 > 0.0) ? 0 : x1 >= top ? lut->n - 1 : (int)ceil(x1);
    return lut->nonzero[i1 + 1] - lut->nonzero[i0] == 0;
}

int sf_tf_lut_range_empty_single(const sf_tf_lut *lut, float lo, float hi)
{
    /* The same for precision single's lookup: x in float, (v - d0) * scale with
     * both rounded to float, monotone in v. */
    float x0 = (lo - lut->d0f) * lut->scalef, x1 = (hi - lut->d0f) * lut->scalef, top = (float)(lut->n - 1);
    int i0 = !(x0 > 0.0f) ? 0 : x0 >= top ? lut->n - 1 : (int)floorf(x0);
    int i1 = !(x1 > 0.0f) ? 0 : x1 >= top ? lut->n - 1 : (int)ceilf(x1);
    return lut->nonzero[i1 + 1] - lut->nonzero[i0] == 0;
}
