/* volume_write_nifti.c — writing a volume as NIfTI-1 or NIfTI-2 through nifticlib
 * (nifti_make_new_nim, nifti_convert_nim2n1hdr / nim2n2hdr): the voxels in the order
 * the file's axes name (sf_write_opts.axes), an sform and a qform (the same transform;
 * qform_code 0 with sform_only) placing the volume's voxel 0 at the world origin,
 * scl_slope and scl_inter. .nii.gz by name (zlib, level 6 unless given). Used by the
 * tests' generators and by `semiframe volume_info --write-nifti`.
 */
#include "volume_priv.h"

#include <errno.h>
#include <math.h>
#include <nifti2_io.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int host_big_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 0;
}

int sf_volume_write_nifti(const char *path, const sf_volume *v, const sf_write_opts *o, sf_err *err)
{
    static const int dt[] = {DT_UINT8, DT_UINT16, DT_INT16, DT_FLOAT32};
    sf_volume_info fi;
    sf_info_init(&fi, SF_VOL_NIFTI);
    if (o->nifti_version != 1 && o->nifti_version != 2)
        return sf_err_set(err, "%s: NIfTI version %d (1 or 2)", path, o->nifti_version);
    if (!(o->slope != 0) || !isfinite(o->slope) || !isfinite(o->inter))
        return sf_err_set(err, "%s: slope %g, intercept %g: a finite non-zero slope is needed", path, o->slope,
                          o->inter);
    if (sf_orient_from_axes(path, o->axes, v->dims, &fi, err))
        return -1;
    float *fv = sf_volume_to_file(&fi, v);
    size_t n = (size_t)v->dims[0] * (size_t)v->dims[1] * (size_t)v->dims[2];
    int64_t dims[8] = {3, fi.file_dims[0], fi.file_dims[1], fi.file_dims[2], 1, 1, 1, 1};
    nifti_set_debug_level(0);
    nifti_image *nim = fv ? nifti_make_new_nim(dims, dt[o->type], 1) : NULL;
    if (!nim) {
        free(fv);
        return sf_err_set(err, "%s: out of memory for %zu voxels", path, n);
    }
    int rc = sf_store_values(path, fv, n, fi.file_dims, o->type, o->slope, o->inter, host_big_endian(), nim->data,
                             err);
    free(fv);
    if (rc) {
        nifti_image_free(nim);
        return -1;
    }
    /* Column f of the transform: the file's axis f steps along +-RAS axis a. */
    nifti_dmat44 m;
    memset(&m, 0, sizeof m);
    double sp[3];
    for (int a = 0; a < 3; a++) {
        int f = fi.perm[a];
        sp[f] = v->spacing[a];
        m.m[a][f] = fi.flip[a] ? -v->spacing[a] : v->spacing[a];
    }
    double idx0[3] = {0, 0, 0};
    for (int a = 0; a < 3; a++)
        if (fi.flip[a])
            idx0[fi.perm[a]] = fi.file_dims[fi.perm[a]] - 1;
    for (int r = 0; r < 3; r++)
        m.m[r][3] = -(m.m[r][0] * idx0[0] + m.m[r][1] * idx0[1] + m.m[r][2] * idx0[2]);
    m.m[3][3] = 1;
    nim->dx = nim->pixdim[1] = sp[0];
    nim->dy = nim->pixdim[2] = sp[1];
    nim->dz = nim->pixdim[3] = sp[2];
    nim->xyz_units = NIFTI_UNITS_MM;
    nim->sform_code = NIFTI_XFORM_SCANNER_ANAT;
    nim->sto_xyz = m;
    nim->sto_ijk = nifti_dmat44_inverse(m);
    if (!o->sform_only) {
        nim->qform_code = NIFTI_XFORM_SCANNER_ANAT;
        double dx, dy, dz;
        nifti_dmat44_to_quatern(m, &nim->quatern_b, &nim->quatern_c, &nim->quatern_d, &nim->qoffset_x,
                                &nim->qoffset_y, &nim->qoffset_z, &dx, &dy, &dz, &nim->qfac);
        nim->qto_xyz = m;
        nim->qto_ijk = nim->sto_ijk;
    } else {
        nim->qform_code = 0;
    }
    nim->scl_slope = o->slope == 1 && o->inter == 0 ? 0 : o->slope;
    nim->scl_inter = o->slope == 1 && o->inter == 0 ? 0 : o->inter;
    snprintf(nim->descrip, sizeof nim->descrip, "written by semiframe");
    /* nifticlib makes the header; the bytes are written here (Debian's nifticlib
     * 3.0.1 nifti_image_write puts a NIfTI-2 image over its own header). */
    nifti_1_header h1;
    nifti_2_header h2;
    nim->nifti_type = o->nifti_version == 1 ? NIFTI_FTYPE_NIFTI1_1 : NIFTI_FTYPE_NIFTI2_1;
    nim->iname_offset = o->nifti_version == 1 ? 352 : 544;
    int hrc = o->nifti_version == 1 ? nifti_convert_nim2n1hdr(nim, &h1) : nifti_convert_nim2n2hdr(nim, &h2);
    if (!hrc && o->nifti_version == 2)
        memcpy(h2.magic, "n+2\0\r\n\032\n", 8); /* the standard's; nifticlib 3.0.1 leaves 4 zeros */
    size_t hsize = o->nifti_version == 1 ? sizeof h1 : sizeof h2, off = (size_t)nim->iname_offset;
    size_t nbytes = n * sf_voxel_size(o->type);
    unsigned char *file = hrc ? NULL : calloc(1, off + nbytes);
    if (!file) {
        nifti_image_free(nim);
        return sf_err_set(err, "%s: %s", path, hrc ? "nifticlib could not make the header" : "out of memory");
    }
    memcpy(file, o->nifti_version == 1 ? (const void *)&h1 : (const void *)&h2, hsize);
    memcpy(file + off, nim->data, nbytes); /* the 4 bytes after the header (no extensions) stay 0 */
    nifti_image_free(nim);
    size_t pl = strlen(path);
    int gz = pl > 3 && !strcmp(path + pl - 3, ".gz");
    int level = o->gzip_level > 0 ? o->gzip_level : 6;
    rc = sf_write_bytes(path, file, off + nbytes, gz ? level : 0, err);
    free(file);
    if (rc)
        return -1;
    return 0;
}
