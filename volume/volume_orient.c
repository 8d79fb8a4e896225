/* volume_orient.c — reorienting a NIfTI or DICOM volume to the renderer's voxel order
 * (docs/volumes.md, "Orientation"): the file's axes are permuted and reversed so that
 * volume +x, +y, +z point as nearly as they can toward the patient's right, anterior
 * and superior (RAS), and stored values are scaled (NIfTI scl_slope, scl_inter).
 *
 * Only permutations and reversals: voxels are moved, never resampled, so a volume
 * read this way holds exactly the file's values. What an oblique file's axes lose
 * (the rotation left after the nearest axis-aligned frame) is reported in degrees.
 */
#include "volume_priv.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sf_orient_from_matrix(const char *name, const char *what, const double m[3][3], sf_volume_info *info,
                          sf_err *err)
{
    /* m[r][c]: world (RAS) component r of one step along the file's axis c. */
    double u[3][3], s[3];
    for (int c = 0; c < 3; c++) {
        double n2 = 0;
        for (int r = 0; r < 3; r++) {
            if (!isfinite(m[r][c]))
                return sf_err_set(err, "%s: %s: a matrix entry is not a finite number", name, what);
            n2 += m[r][c] * m[r][c];
        }
        s[c] = sqrt(n2);
        if (!isfinite(s[c]) || !(s[c] > 0))
            return sf_err_set(err, "%s: %s: the step along the file's axis %c has length %g, not a "
                              "spacing > 0", name, what, "ijk"[c], s[c]);
        for (int r = 0; r < 3; r++)
            u[r][c] = m[r][c] / s[c];
    }
    double det = u[0][0] * (u[1][1] * u[2][2] - u[1][2] * u[2][1]) -
                 u[0][1] * (u[1][0] * u[2][2] - u[1][2] * u[2][0]) +
                 u[0][2] * (u[1][0] * u[2][1] - u[1][1] * u[2][0]);
    if (!(fabs(det) > 1e-6))
        return sf_err_set(err, "%s: %s is singular: the file's axes do not span space", name, what);
    /* The permutation whose axes are closest: the largest sum of |cosines|; the
     * identity wins ties (it is tried first). */
    static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    int best = 0;
    double best_sum = -1;
    for (int p = 0; p < 6; p++) {
        double sum = 0;
        for (int a = 0; a < 3; a++)
            sum += fabs(u[a][perms[p][a]]);
        if (sum > best_sum + 1e-12) {
            best_sum = sum;
            best = p;
        }
    }
    double worst = 0;
    for (int a = 0; a < 3; a++) {
        int f = perms[best][a];
        double cosv = u[a][f];
        info->perm[a] = f;
        info->flip[a] = cosv < 0;
        double ang = acos(fmin(1.0, fabs(cosv))) * 180.0 / M_PI;
        worst = ang > worst ? ang : worst;
        info->file_axes[f] = cosv < 0 ? "LPI"[a] : "RAS"[a];
        info->dims[a] = info->file_dims[f];
        info->spacing[a] = s[f];
    }
    info->file_axes[3] = '\0';
    info->oblique_deg = worst;
    return sf_check_spacing(name, what, info->spacing, err);
}

void sf_orient_origin(const double m[3][3], const double t[3], sf_volume_info *info)
{
    double idx[3] = {0, 0, 0};
    for (int a = 0; a < 3; a++)
        if (info->flip[a])
            idx[info->perm[a]] = info->file_dims[info->perm[a]] - 1;
    for (int r = 0; r < 3; r++)
        info->origin[r] = t[r] + m[r][0] * idx[0] + m[r][1] * idx[1] + m[r][2] * idx[2];
}

int sf_info_reoriented(const sf_volume_info *info)
{
    for (int a = 0; a < 3; a++)
        if (info->perm[a] != a || info->flip[a])
            return 1;
    return info->scaled;
}

void sf_info_stored(const sf_volume_info *info, sf_volume_info *st)
{
    *st = *info;
    for (int a = 0; a < 3; a++) {
        st->dims[info->perm[a]] = info->dims[a];
        st->spacing[info->perm[a]] = info->spacing[a];
        st->perm[a] = a;
        st->flip[a] = 0;
    }
    st->scaled = 0;
}

void sf_box_to_file(const sf_volume_info *info, const int lo[3], const int hi[3], int flo[3], int fhi[3])
{
    for (int a = 0; a < 3; a++) {
        int f = info->perm[a], n = info->dims[a];
        flo[f] = info->flip[a] ? n - hi[a] : lo[a];
        fhi[f] = info->flip[a] ? n - lo[a] : hi[a];
    }
}

int sf_volume_post(const sf_volume_info *info, sf_volume *v, sf_err *err)
{
    size_t n = (size_t)v->dims[0] * (size_t)v->dims[1] * (size_t)v->dims[2];
    if (info->scaled) {
        for (size_t i = 0; i < n; i++) {
            double y = info->slope * (double)v->data[i] + info->inter;
            if (!(fabs(y) <= FLT_MAX)) {
                size_t x = i % (size_t)v->dims[0], r = i / (size_t)v->dims[0];
                sf_err_set(err, "%s: voxel (%zu,%zu,%zu): %g scaled by slope %g and intercept %g is %g, "
                           "outside float32", v->name, x, r % (size_t)v->dims[1], r / (size_t)v->dims[1],
                           (double)v->data[i], info->slope, info->inter, y);
                sf_volume_free(v);
                return -1;
            }
            v->data[i] = (float)y;
        }
    }
    int moved = 0;
    for (int a = 0; a < 3; a++)
        moved |= info->perm[a] != a || info->flip[a];
    if (moved) {
        /* Walk the stored voxels in order; each file axis f steps the output by the
         * stride of the volume axis it became (negative when reversed). */
        int od[3];
        for (int a = 0; a < 3; a++)
            od[a] = v->dims[info->perm[a]];
        long long ostride[3] = {1, od[0], (long long)od[0] * od[1]};
        long long step[3], start = 0;
        for (int a = 0; a < 3; a++) {
            int f = info->perm[a];
            step[f] = info->flip[a] ? -ostride[a] : ostride[a];
            if (info->flip[a])
                start += (long long)(v->dims[f] - 1) * ostride[a];
        }
        float *out = malloc(n * sizeof *out);
        if (!out) {
            sf_err_set(err, "%s: out of memory reorienting %d x %d x %d voxels", v->name, v->dims[0],
                       v->dims[1], v->dims[2]);
            sf_volume_free(v);
            return -1;
        }
        const float *in = v->data;
        for (int k = 0; k < v->dims[2]; k++)
            for (int j = 0; j < v->dims[1]; j++) {
                long long o = start + k * step[2] + j * step[1];
                for (int i = 0; i < v->dims[0]; i++, o += step[0])
                    out[o] = *in++;
            }
        free(v->data);
        v->data = out;
        memcpy(v->dims, od, sizeof od);
    }
    memcpy(v->spacing, info->spacing, sizeof v->spacing);
    sf_volume_set_range(v);
    return 0;
}

int sf_orient_from_axes(const char *name, const char *axes, const int dims[3], sf_volume_info *info, sf_err *err)
{
    static const char pos[] = "RAS", neg[] = "LPI";
    const char *a = axes && *axes ? axes : "RAS";
    int seen[3] = {0, 0, 0};
    if (strlen(a) != 3)
        return sf_err_set(err, "%s: axes '%.10s': three letters, one of R/L, A/P, S/I each", name, a);
    for (int f = 0; f < 3; f++) {
        const char *p = strchr(pos, a[f]), *q = strchr(neg, a[f]);
        int w = p && a[f] ? (int)(p - pos) : q && a[f] ? (int)(q - neg) : -1;
        if (w < 0 || seen[w]++)
            return sf_err_set(err, "%s: axes '%s': three letters, one of R/L, A/P, S/I each", name, a);
        info->perm[w] = f;
        info->flip[w] = q != NULL;
        info->file_axes[f] = a[f];
    }
    info->file_axes[3] = '\0';
    for (int w = 0; w < 3; w++)
        info->file_dims[info->perm[w]] = dims[w];
    memcpy(info->dims, dims, sizeof info->dims);
    return 0;
}

float *sf_volume_to_file(const sf_volume_info *info, const sf_volume *v)
{
    size_t n = (size_t)v->dims[0] * (size_t)v->dims[1] * (size_t)v->dims[2];
    float *out = malloc(n ? n * sizeof *out : 1);
    if (!out)
        return NULL;
    /* The inverse of sf_volume_post's walk: read where it would write. */
    long long ostride[3] = {1, v->dims[0], (long long)v->dims[0] * v->dims[1]};
    long long step[3], start = 0;
    for (int a = 0; a < 3; a++) {
        int f = info->perm[a];
        step[f] = info->flip[a] ? -ostride[a] : ostride[a];
        if (info->flip[a])
            start += (long long)(v->dims[a] - 1) * ostride[a];
    }
    float *o = out;
    for (int k = 0; k < info->file_dims[2]; k++)
        for (int j = 0; j < info->file_dims[1]; j++) {
            long long s = start + k * step[2] + j * step[1];
            for (int i = 0; i < info->file_dims[0]; i++, s += step[0])
                *o++ = v->data[s];
        }
    return out;
}
