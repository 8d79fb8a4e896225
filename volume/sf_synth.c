/* sf_synth.c — synthetic volumes and their analytic functions (sf_synth.h). */
#include "sf_synth.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "volume_priv.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* Schabel's phantom3d ellipsoids with Toft's modified intensities: intensity in
 * tenths (summed as integers, so a ventricle is exactly 1 - 0.8 - 0.2 = 0 rather
 * than -5.6e-17), semi-axes a b c, centre x0 y0 z0, rotation about z in degrees
 * (psi = 0). */
static const double shepp[10][8] = {
    {10, 0.6900, 0.920, 0.810, 0.00, 0.0000, 0.00, 0},
    {-8, 0.6624, 0.874, 0.780, 0.00, -0.0184, 0.00, 0},
    {-2, 0.1100, 0.310, 0.220, 0.22, 0.0000, 0.00, -18},
    {-2, 0.1600, 0.410, 0.280, -0.22, 0.0000, 0.00, 18},
    {1, 0.2100, 0.250, 0.410, 0.00, 0.3500, -0.15, 0},
    {1, 0.0460, 0.046, 0.050, 0.00, 0.1000, 0.25, 0},
    {1, 0.0460, 0.046, 0.050, 0.00, -0.1000, 0.25, 0},
    {1, 0.0460, 0.023, 0.050, -0.08, -0.6050, 0.00, 0},
    {1, 0.0230, 0.023, 0.020, 0.00, -0.6060, 0.00, 0},
    {1, 0.0230, 0.046, 0.020, 0.06, -0.6050, 0.00, 0},
};

void sf_synth_defaults(sf_synth *s, sf_synth_kind kind)
{
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->ml_fm = 6.0;
    s->ml_alpha = 0.25;
    s->shells = 4;
    s->ramp[0] = 1;
    s->ramp[1] = 2;
    s->ramp[2] = 3;
    s->ramp[3] = 0;
}

const char *sf_synth_name(sf_synth_kind kind)
{
    switch (kind) {
    case SF_SYNTH_ML: return "marschner-lobb";
    case SF_SYNTH_SHEPP_LOGAN: return "shepp-logan";
    case SF_SYNTH_SHELLS: return "shells";
    case SF_SYNTH_RAMP: return "ramp";
    }
    return "?";
}

int sf_synth_parse(const char *spec, sf_synth *s, sf_err *err)
{
    char buf[256];
    if (snprintf(buf, sizeof buf, "%s", spec) >= (int)sizeof buf)
        return sf_err_set(err, "%.60s...: synthetic volume spec too long", spec);
    char *params = strchr(buf, ':');
    if (params)
        *params++ = '\0';
    sf_synth_kind kind;
    if (!strcmp(buf, "marschner-lobb") || !strcmp(buf, "ml"))
        kind = SF_SYNTH_ML;
    else if (!strcmp(buf, "shepp-logan") || !strcmp(buf, "shepp"))
        kind = SF_SYNTH_SHEPP_LOGAN;
    else if (!strcmp(buf, "shells"))
        kind = SF_SYNTH_SHELLS;
    else if (!strcmp(buf, "ramp"))
        kind = SF_SYNTH_RAMP;
    else
        return sf_err_set(err, "%s: unknown synthetic volume (marschner-lobb, shepp-logan, shells, "
                          "ramp)", spec);
    sf_synth_defaults(s, kind);
    for (char *p = params; p && *p;) {
        char *comma = strchr(p, ',');
        if (comma)
            *comma = '\0';
        char *eq = strchr(p, '=');
        double x;
        if (!eq || (*eq = '\0', sf_parse_double(eq + 1, &x)))
            return sf_err_set(err, "%s: parameter '%s' must be key=number", spec, p);
        const char *k = p;
        if (kind == SF_SYNTH_ML && !strcmp(k, "fm") && x > 0)
            s->ml_fm = x;
        else if (kind == SF_SYNTH_ML && !strcmp(k, "alpha") && x >= 0)
            s->ml_alpha = x;
        else if (kind == SF_SYNTH_SHELLS && !strcmp(k, "n") && x >= 1 && x <= 1000 && x == floor(x))
            s->shells = (int)x;
        else if (kind == SF_SYNTH_RAMP && strlen(k) == 1 && strchr("abcd", k[0]))
            s->ramp[k[0] - 'a'] = x;
        else
            return sf_err_set(err, "%s: parameter '%s' unknown or out of range for %s", spec, k,
                              sf_synth_name(kind));
        p = comma ? comma + 1 : NULL;
    }
    return 0;
}

static double shepp_eval(double x, double y, double z)
{
    double f = 0;
    for (int e = 0; e < 10; e++) {
        const double *q = shepp[e];
        /* Only two angles occur: +-18 degrees (and 0). */
        double c = q[7] == 0 ? 1.0 : 0.95105651629515357212, s = q[7] == 0 ? 0.0 : q[7] > 0 ? 0.30901699437494742410 : -0.30901699437494742410;
        double dx = x - q[4], dy = y - q[5], dz = z - q[6];
        /* Into the ellipsoid's frame: rotate by -phi about z. */
        double u = c * dx + s * dy, v = -s * dx + c * dy;
        if (u * u / (q[1] * q[1]) + v * v / (q[2] * q[2]) + dz * dz / (q[3] * q[3]) <= 1.0)
            f += q[0];
    }
    return f / 10.0;
}

double sf_synth_eval(const sf_synth *s, double x, double y, double z)
{
    switch (s->kind) {
    case SF_SYNTH_ML: {
        double r = sqrt(x * x + y * y);
        double rho_r = cos(2.0 * M_PI * s->ml_fm * cos(M_PI * r / 2.0));
        return (1.0 - sin(M_PI * z / 2.0) + s->ml_alpha * (1.0 + rho_r)) / (2.0 * (1.0 + s->ml_alpha));
    }
    case SF_SYNTH_SHEPP_LOGAN:
        return shepp_eval(x, y, z);
    case SF_SYNTH_SHELLS: {
        double rho = sqrt(x * x + y * y + z * z);
        return rho < 1.0 ? 0.5 - 0.5 * cos(2.0 * M_PI * s->shells * rho) : 0.0;
    }
    case SF_SYNTH_RAMP:
        return s->ramp[0] * x + s->ramp[1] * y + s->ramp[2] * z + s->ramp[3];
    }
    return 0.0;
}

int sf_synth_gradient(const sf_synth *s, double x, double y, double z, double g[3])
{
    g[0] = g[1] = g[2] = 0.0;
    switch (s->kind) {
    case SF_SYNTH_ML: {
        double k = 1.0 / (2.0 * (1.0 + s->ml_alpha));
        double r = sqrt(x * x + y * y);
        g[2] = -k * (M_PI / 2.0) * cos(M_PI * z / 2.0);
        if (r > 0) {
            /* d/dr cos(2 pi fM cos(pi r/2)) = sin(2 pi fM cos(pi r/2)) pi^2 fM sin(pi r/2) */
            double drho = sin(2.0 * M_PI * s->ml_fm * cos(M_PI * r / 2.0)) * M_PI * M_PI * s->ml_fm *
                          sin(M_PI * r / 2.0);
            g[0] = k * s->ml_alpha * drho * x / r;
            g[1] = k * s->ml_alpha * drho * y / r;
        }
        return 0;
    }
    case SF_SYNTH_SHEPP_LOGAN:
        return -1;
    case SF_SYNTH_SHELLS: {
        double rho = sqrt(x * x + y * y + z * z);
        if (rho > 0 && rho < 1.0) {
            double d = M_PI * s->shells * sin(2.0 * M_PI * s->shells * rho) / rho;
            g[0] = d * x;
            g[1] = d * y;
            g[2] = d * z;
        }
        return 0;
    }
    case SF_SYNTH_RAMP:
        g[0] = s->ramp[0];
        g[1] = s->ramp[1];
        g[2] = s->ramp[2];
        return 0;
    }
    return -1;
}

double sf_synth_coord(int n, double i) { return n > 1 ? -1.0 + 2.0 * i / (n - 1) : 0.0; }

double sf_synth_eval_voxel(const sf_synth *s, const int dims[3], double i, double j, double k)
{
    return sf_synth_eval(s, sf_synth_coord(dims[0], i), sf_synth_coord(dims[1], j),
                         sf_synth_coord(dims[2], k));
}

int sf_synth_gradient_voxel(const sf_synth *s, const int dims[3], double i, double j, double k,
                            double g[3])
{
    int rc = sf_synth_gradient(s, sf_synth_coord(dims[0], i), sf_synth_coord(dims[1], j),
                               sf_synth_coord(dims[2], k), g);
    for (int a = 0; a < 3; a++)
        g[a] *= dims[a] > 1 ? 2.0 / (dims[a] - 1) : 0.0; /* chain rule: dx/di */
    return rc;
}

int sf_synth_make(const sf_synth *s, const int dims[3], sf_volume *v, sf_err *err)
{
    char name[128];
    memset(v, 0, sizeof *v);
    snprintf(name, sizeof name, "synthetic %s %dx%dx%d", sf_synth_name(s->kind), dims[0], dims[1],
             dims[2]);
    for (int a = 0; a < 3; a++)
        if (dims[a] < 1 || dims[a] > SF_SYNTH_MAX_DIM)
            return sf_err_set(err, "%s: size along %c must be 1..%d", name, "xyz"[a],
                              SF_SYNTH_MAX_DIM);
    if (s->kind == SF_SYNTH_SHELLS && s->shells < 1)
        return sf_err_set(err, "%s: shell count must be >= 1", name);
    if (sf_volume_alloc(v, dims, name, err))
        return -1;
    float *p = v->data;
    if (s->kind == SF_SYNTH_ML) {
        /* Separable: the z term per slice, the radial term per (x, y), then the very
         * expression sf_synth_eval computes, so every voxel is bit-identical to it. */
        size_t nxy = (size_t)dims[0] * (size_t)dims[1];
        double *rho = malloc(nxy * sizeof *rho);
        if (!rho) {
            sf_volume_free(v);
            return sf_err_set(err, "%s: out of memory", name);
        }
        for (int j = 0; j < dims[1]; j++)
            for (int i = 0; i < dims[0]; i++) {
                double x = sf_synth_coord(dims[0], i), y = sf_synth_coord(dims[1], j);
                double r = sqrt(x * x + y * y);
                rho[(size_t)j * (size_t)dims[0] + (size_t)i] = cos(2.0 * M_PI * s->ml_fm * cos(M_PI * r / 2.0));
            }
        for (int k = 0; k < dims[2]; k++) {
            double sz = sin(M_PI * sf_synth_coord(dims[2], k) / 2.0);
            for (size_t q = 0; q < nxy; q++)
                *p++ = (float)((1.0 - sz + s->ml_alpha * (1.0 + rho[q])) / (2.0 * (1.0 + s->ml_alpha)));
        }
        free(rho);
        sf_volume_set_range(v);
        return 0;
    }
    for (int k = 0; k < dims[2]; k++) {
        double z = sf_synth_coord(dims[2], k);
        for (int j = 0; j < dims[1]; j++) {
            double y = sf_synth_coord(dims[1], j);
            for (int i = 0; i < dims[0]; i++)
                *p++ = (float)sf_synth_eval(s, sf_synth_coord(dims[0], i), y, z);
        }
    }
    sf_volume_set_range(v);
    return 0;
}
