/* sf_shade.h — Blinn-Phong shading of a sample with a directional light.
 *
 * colour' = colour * (ka + kd * max(0, N.L)) + ks * max(0, N.H)^shininess, each
 * channel clipped to 1 (so a sample's premultiplied colour never exceeds its
 * opacity and the semiframe keeps C <= 1-T). N is the normalised gradient turned
 * to face the viewer (two-sided lighting: a volume has no inside); L points to the
 * light (the headlight is -ray direction); H = normalize(L + V), V = -ray. A zero
 * gradient has no normal: the sample gets ka + kd, no highlight.
 */
#ifndef SF_SHADE_H
#define SF_SHADE_H

#include <math.h>

typedef struct sf_shade_params {
    double ka, kd, ks, shininess;
    double light[3];   /* unit, towards the light */
    int headlight;     /* light = -ray direction */
} sf_shade_params;

/* x^n by squaring (n >= 0). */
static inline double sf_shade_powi(double x, int n)
{
    double r = 1.0, b = x;
    for (; n; n >>= 1) {
        if (n & 1)
            r *= b;
        b *= b;
    }
    return r;
}

/* x^e: by squaring when e is a small whole number (the usual case; pow() costs as
 * much as the rest of a sample), else pow(). */
static inline double sf_shade_pow(double x, double e)
{
    if (e >= 0.0 && e <= 1024.0 && e == (double)(int)e)
        return sf_shade_powi(x, (int)e);
    return pow(x, e);
}

/* What the shading of one ray shares: the light and half-vector directions
 * depend only on the ray's direction (the headlight) or on nothing (a fixed
 * light), so they are computed once a ray; the exponent's form once too. */
typedef struct sf_shade_ray {
    double l[3], h[3], hn; /* towards the light; L + V unnormalised and its length */
    int ipow;              /* shininess as a whole number for sf_shade_pow's loop, or -1 */
} sf_shade_ray;

static inline void sf_shade_ray_init(const sf_shade_params *s, const double d[3], sf_shade_ray *sr)
{
    for (int a = 0; a < 3; a++) {
        sr->l[a] = s->headlight ? -d[a] : s->light[a];
        sr->h[a] = sr->l[a] - d[a];
    }
    sr->hn = sqrt(sr->h[0] * sr->h[0] + sr->h[1] * sr->h[1] + sr->h[2] * sr->h[2]);
    double e = s->shininess;
    sr->ipow = e >= 0.0 && e <= 1024.0 && e == (double)(int)e ? (int)e : -1;
}

/* Shade one sample of the ray (gradient g, ray direction d): the same arithmetic
 * as sf_shade, with the per-ray parts taken from sr. */
static inline void sf_shade_sample(const sf_shade_params *s, const sf_shade_ray *sr, const double g[3],
                                   const double d[3], double rgb[3])
{
    double gg = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
    double lit, spec = 0.0;
    if (!(gg > 0.0)) {
        lit = s->ka + s->kd;
    } else {
        double inv = 1.0 / sqrt(gg), n[3] = {g[0] * inv, g[1] * inv, g[2] * inv};
        if (n[0] * d[0] + n[1] * d[1] + n[2] * d[2] > 0.0) { /* face the viewer */
            n[0] = -n[0];
            n[1] = -n[1];
            n[2] = -n[2];
        }
        double ndl = n[0] * sr->l[0] + n[1] * sr->l[1] + n[2] * sr->l[2];
        lit = s->ka + s->kd * (ndl > 0.0 ? ndl : 0.0);
        if (sr->hn > 0.0 && s->ks > 0.0) {
            double ndh = (n[0] * sr->h[0] + n[1] * sr->h[1] + n[2] * sr->h[2]) / sr->hn;
            if (ndh > 0.0)
                spec = s->ks * (sr->ipow >= 0 ? sf_shade_powi(ndh, sr->ipow) : pow(ndh, s->shininess));
        }
    }
    for (int c = 0; c < 3; c++) {
        double v = rgb[c] * lit + spec;
        rgb[c] = v < 1.0 ? (v > 0.0 ? v : 0.0) : 1.0;
    }
}

static inline void sf_shade(const sf_shade_params *s, const double g[3], const double d[3], double rgb[3])
{
    sf_shade_ray sr;
    sf_shade_ray_init(s, d, &sr);
    sf_shade_sample(s, &sr, g, d, rgb);
}

#endif
