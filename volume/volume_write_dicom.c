/* volume_write_dicom.c — writing a volume as a DICOM series through GDCM (the shim's
 * sf_dcm_write_slice): one CT Image Storage file per slice of the file's third axis,
 * rows and columns along its first two (sf_write_opts.axes, RAS letters; DICOM's own
 * patient axes are LPS), Image Position (Patient) of each slice, Pixel Spacing, Rescale
 * Slope and Intercept. Used by the tests' generators and `semiframe volume_info
 * --write-dicom`.
 */
#include "volume_priv.h"
#include "volume_dicom_gdcm.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int host_big_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 0;
}

int sf_volume_write_dicom(const char *dir, const sf_volume *v, const sf_write_opts *o, sf_err *err)
{
    if (o->type == SF_VOX_F32)
        return sf_err_set(err, "%s: DICOM slices hold integers: give a type (uint8, uint16, int16)", dir);
    if (!(o->slope != 0) || !isfinite(o->slope) || !isfinite(o->inter))
        return sf_err_set(err, "%s: slope %g, intercept %g: a finite non-zero slope is needed", dir, o->slope, o->inter);
    sf_volume_info fi;
    sf_info_init(&fi, SF_VOL_DICOM);
    if (sf_orient_from_axes(dir, o->axes, v->dims, &fi, err))
        return -1;
    if (mkdir(dir, 0777) && errno != EEXIST)
        return sf_err_set(err, "%s: cannot create the directory: %s", dir, strerror(errno));
    size_t n = (size_t)v->dims[0] * (size_t)v->dims[1] * (size_t)v->dims[2], ts = sf_voxel_size(o->type);
    float *fv = sf_volume_to_file(&fi, v);
    unsigned char *px = malloc(n * ts + 1);
    if (!fv || !px) {
        free(fv);
        free(px);
        return sf_err_set(err, "%s: out of memory for %zu voxels", dir, n);
    }
    int rc = sf_store_values(dir, fv, n, fi.file_dims, o->type, o->slope, o->inter, host_big_endian(), px, err);
    free(fv);
    /* RAS direction and spacing of each file axis, then in LPS for DICOM. */
    double dir_lps[3][3] = {{0}}, sp[3] = {0}, idx0[3] = {0, 0, 0};
    for (int a = 0; a < 3; a++) {
        int f = fi.perm[a];
        double s = fi.flip[a] ? -1 : 1;
        if (a < 2)
            s = -s; /* RAS -> LPS: x and y change sign */
        dir_lps[f][a] = s;
        sp[f] = v->spacing[a];
        if (fi.flip[a])
            idx0[f] = fi.file_dims[f] - 1;
    }
    /* The world origin at the volume's voxel 0: the file's voxel 0 is at -sum idx0 * step. */
    double origin[3] = {0, 0, 0};
    for (int f = 0; f < 3; f++)
        for (int r = 0; r < 3; r++)
            origin[r] -= idx0[f] * sp[f] * dir_lps[f][r];
    char study[72], series[72], frame[72];
    if (!rc && (sf_dcm_new_uid(study, sizeof study) || sf_dcm_new_uid(series, sizeof series) ||
                sf_dcm_new_uid(frame, sizeof frame)))
        rc = sf_err_set(err, "%s: GDCM could not make a UID", dir);
    size_t slice = (size_t)fi.file_dims[0] * (size_t)fi.file_dims[1] * ts;
    for (int k = 0; !rc && k < fi.file_dims[2]; k++) {
        sf_dcm_slice_out s;
        memset(&s, 0, sizeof s);
        s.cols = fi.file_dims[0];
        s.rows = fi.file_dims[1];
        s.bits = (int)ts * 8;
        s.is_signed = o->type == SF_VOX_I16;
        s.px = px + (size_t)k * slice;
        for (int r = 0; r < 3; r++) {
            s.ipp[r] = origin[r] + k * sp[2] * dir_lps[2][r];
            s.iop[r] = dir_lps[0][r];
            s.iop[3 + r] = dir_lps[1][r];
        }
        s.pixel_spacing[0] = sp[1]; /* between rows */
        s.pixel_spacing[1] = sp[0]; /* between columns */
        s.thickness = sp[2];
        s.slope = o->slope;
        s.inter = o->inter;
        s.instance = k + 1;
        s.study_uid = study;
        s.series_uid = series;
        s.frame_uid = frame;
        char path[8192], msg[256] = "";
        snprintf(path, sizeof path, "%s/slice_%04d.dcm", dir, k);
        if (sf_dcm_write_slice(path, &s, msg, sizeof msg))
            rc = sf_err_set(err, "%s: %s", path, msg);
    }
    free(px);
    return rc;
}
