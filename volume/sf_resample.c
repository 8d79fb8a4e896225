/* sf_resample.c — trilinear resampling to isotropic spacing (sf_resample.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_resample.h"

int sf_volume_resample_iso(const sf_volume *v, int edge, sf_volume *out, sf_err *err)
{
    double ext[3], emax = 0;
    memset(out, 0, sizeof *out);
    if (edge < 2)
        return sf_err_set(err, "%s: resampling to %d voxels: need at least 2", v->name, edge);
    for (int a = 0; a < 3; a++) {
        ext[a] = (v->dims[a] - 1) * v->spacing[a];
        emax = ext[a] > emax ? ext[a] : emax;
    }
    if (!(emax > 0.0))
        return sf_err_set(err, "%s: a single voxel cannot be resampled", v->name);
    double sp = emax / (edge - 1);
    for (int a = 0; a < 3; a++) {
        out->dims[a] = (int)floor(ext[a] / sp) + 1;
        out->spacing[a] = sp;
    }
    size_t n = (size_t)out->dims[0] * out->dims[1] * out->dims[2];
    out->data = malloc(n * sizeof *out->data);
    if (!out->data)
        return sf_err_set(err, "%s: out of memory resampling", v->name);
    for (int z = 0; z < out->dims[2]; z++)
        for (int y = 0; y < out->dims[1]; y++)
            for (int x = 0; x < out->dims[0]; x++) {
                double p[3] = {x * sp / v->spacing[0], y * sp / v->spacing[1], z * sp / v->spacing[2]};
                int i0[3], i1[3];
                double f[3];
                for (int a = 0; a < 3; a++) {
                    double fl = floor(p[a]);
                    i0[a] = (int)fl;
                    i0[a] = i0[a] > v->dims[a] - 1 ? v->dims[a] - 1 : i0[a];
                    f[a] = p[a] - i0[a];
                    i1[a] = i0[a] + 1 < v->dims[a] ? i0[a] + 1 : v->dims[a] - 1;
                }
                double c[8];
                for (int k = 0; k < 8; k++)
                    c[k] = sf_volume_at(v, (k & 1) ? i1[0] : i0[0], (k & 2) ? i1[1] : i0[1], (k & 4) ? i1[2] : i0[2]);
                double x00 = c[0] + f[0] * (c[1] - c[0]), x10 = c[2] + f[0] * (c[3] - c[2]);
                double x01 = c[4] + f[0] * (c[5] - c[4]), x11 = c[6] + f[0] * (c[7] - c[6]);
                double y0 = x00 + f[1] * (x10 - x00), y1 = x01 + f[1] * (x11 - x01);
                out->data[(size_t)x + (size_t)out->dims[0] * ((size_t)y + (size_t)out->dims[1] * (size_t)z)] =
                    (float)(y0 + f[2] * (y1 - y0));
            }
    out->vmin = v->vmin;
    out->vmax = v->vmax;
    snprintf(out->name, sizeof out->name, "%.200s resampled to %dx%dx%d", v->name, out->dims[0], out->dims[1],
             out->dims[2]);
    return 0;
}
