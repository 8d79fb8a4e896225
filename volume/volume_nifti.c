/* volume_nifti.c — the NIfTI-1 and NIfTI-2 single-file header (.nii, .nii.gz), read
 * through nifticlib (docs/volumes.md, "NIfTI").
 *
 * The header bytes are checked here first, field by field, with the project's
 * messages (nifticlib's own checks print to stderr and quietly replace a bad pixdim
 * or a NaN quaternion by 1 or 0); then nifticlib turns the checked header into its
 * nifti_image, whose qform / sform matrices (quaternion to matrix, the qfac flip)
 * give the orientation. The voxels go through the project's one decoder
 * (volume_raw.c): raw after vox_offset, or inflated past the header of a .nii.gz, so
 * sizes, NaN/Inf and box reads behave as in every other format.
 */
#include "volume_priv.h"

#include <math.h>
#include <nifti2_io.h>
#include <stdio.h>
#include <string.h>

/* What the checks need from either header version, byte-swapped to this machine. */
typedef struct nii_fields {
    int version, swapped;
    long long dim[8];
    double pixdim[8];
    int datatype, bitpix;
    double vox_offset;
    double slope, inter;
    int qform_code, sform_code;
    double quat[6];  /* b c d, qoffset x y z */
    double srow[3][4];
} nii_fields;

static void fields_1(const nifti_1_header *h, nii_fields *f)
{
    f->version = 1;
    for (int i = 0; i < 8; i++) {
        f->dim[i] = h->dim[i];
        f->pixdim[i] = h->pixdim[i];
    }
    f->datatype = h->datatype;
    f->bitpix = h->bitpix;
    f->vox_offset = h->vox_offset;
    f->slope = h->scl_slope;
    f->inter = h->scl_inter;
    f->qform_code = h->qform_code;
    f->sform_code = h->sform_code;
    double q[6] = {h->quatern_b, h->quatern_c, h->quatern_d, h->qoffset_x, h->qoffset_y, h->qoffset_z};
    memcpy(f->quat, q, sizeof q);
    for (int i = 0; i < 4; i++) {
        f->srow[0][i] = h->srow_x[i];
        f->srow[1][i] = h->srow_y[i];
        f->srow[2][i] = h->srow_z[i];
    }
}

static void fields_2(const nifti_2_header *h, nii_fields *f)
{
    f->version = 2;
    for (int i = 0; i < 8; i++) {
        f->dim[i] = h->dim[i];
        f->pixdim[i] = h->pixdim[i];
    }
    f->datatype = h->datatype;
    f->bitpix = h->bitpix;
    f->vox_offset = (double)h->vox_offset;
    f->slope = h->scl_slope;
    f->inter = h->scl_inter;
    f->qform_code = h->qform_code;
    f->sform_code = h->sform_code;
    double q[6] = {h->quatern_b, h->quatern_c, h->quatern_d, h->qoffset_x, h->qoffset_y, h->qoffset_z};
    memcpy(f->quat, q, sizeof q);
    for (int i = 0; i < 4; i++) {
        f->srow[0][i] = h->srow_x[i];
        f->srow[1][i] = h->srow_y[i];
        f->srow[2][i] = h->srow_z[i];
    }
}

static const char *dt_name(int dt)
{
    switch (dt) {
    case DT_UINT8: return "UINT8";
    case DT_INT16: return "INT16";
    case DT_INT32: return "INT32";
    case DT_FLOAT32: return "FLOAT32";
    case DT_COMPLEX64: return "COMPLEX64";
    case DT_FLOAT64: return "FLOAT64";
    case DT_RGB24: return "RGB24";
    case DT_INT8: return "INT8";
    case DT_UINT16: return "UINT16";
    case DT_UINT32: return "UINT32";
    case DT_INT64: return "INT64";
    case DT_UINT64: return "UINT64";
    case DT_FLOAT128: return "FLOAT128";
    case DT_COMPLEX128: return "COMPLEX128";
    case DT_COMPLEX256: return "COMPLEX256";
    case DT_RGBA32: return "RGBA32";
    case DT_BINARY: return "BINARY";
    }
    return NULL;
}

static int check_fields(const char *name, const nii_fields *f, sf_volume_info *info, sf_err *err)
{
    if (f->dim[0] < 1 || f->dim[0] > 7)
        return sf_err_set(err, "%s: dim[0] is %lld, must be 1..7", name, f->dim[0]);
    long long d[3] = {1, 1, 1};
    for (int i = 1; i <= f->dim[0]; i++) {
        if (f->dim[i] < 1)
            return sf_err_set(err, "%s: dim[%d] is %lld, must be at least 1", name, i, f->dim[i]);
        if (i <= 3)
            d[i - 1] = f->dim[i];
        else if (f->dim[i] != 1)
            return sf_err_set(err, "%s: %d-D data (dim[%d] = %lld) is not supported (one 3-D volume "
                              "only)", name, (int)f->dim[0], i, f->dim[i]);
    }
    if (sf_check_dims(name, d, info->file_dims, err))
        return -1;
    for (int i = 1; i <= 3; i++) {
        if (i > f->dim[0] && !(isfinite(f->pixdim[i]) && f->pixdim[i] > 0))
            continue; /* an axis the file does not have: its pixdim is not used */
        if (!isfinite(f->pixdim[i]))
            return sf_err_set(err, "%s: pixdim[%d] is %g, not a finite number", name, i, f->pixdim[i]);
        if (!(f->pixdim[i] > 0))
            return sf_err_set(err, "%s: pixdim[%d] is %g: spacing must be finite and > 0", name, i,
                              f->pixdim[i]);
    }
    const char *dn = dt_name(f->datatype);
    switch (f->datatype) {
    case DT_UINT8: info->type = SF_VOX_U8; break;
    case DT_INT16: info->type = SF_VOX_I16; break;
    case DT_UINT16: info->type = SF_VOX_U16; break;
    case DT_FLOAT32: info->type = SF_VOX_F32; break;
    default:
        if (dn)
            return sf_err_set(err, "%s: datatype %s (%d) is not supported (UINT8, INT16, UINT16, FLOAT32 "
                              "are)", name, dn, f->datatype);
        return sf_err_set(err, "%s: unknown datatype %d", name, f->datatype);
    }
    if (f->bitpix != 8 * (int)sf_voxel_size(info->type))
        return sf_err_set(err, "%s: bitpix %d disagrees with datatype %s (%d bits)", name, f->bitpix, dn,
                          8 * (int)sf_voxel_size(info->type));
    double hdr = f->version == 1 ? 352 : 544;
    if (!isfinite(f->vox_offset) || f->vox_offset != floor(f->vox_offset))
        return sf_err_set(err, "%s: vox_offset %g is not a whole number", name, f->vox_offset);
    if (f->vox_offset < hdr || f->vox_offset > 1e15)
        return sf_err_set(err, "%s: vox_offset %.0f is not a byte offset after the %.0f-byte header", name,
                          f->vox_offset, hdr);
    if (!isfinite(f->slope) || !isfinite(f->inter))
        return sf_err_set(err, "%s: scl_slope %g / scl_inter %g: not finite numbers", name, f->slope,
                          f->inter);
    if (f->qform_code < 0 || f->qform_code > 5 || f->sform_code < 0 || f->sform_code > 5)
        return sf_err_set(err, "%s: qform_code %d / sform_code %d: codes are 0..5", name, f->qform_code,
                          f->sform_code);
    if (f->qform_code > 0)
        for (int i = 0; i < 6; i++)
            if (!isfinite(f->quat[i]))
                return sf_err_set(err, "%s: qform: %s is %g, not a finite number", name,
                                  (const char *[]){"quatern_b", "quatern_c", "quatern_d", "qoffset_x",
                                                   "qoffset_y", "qoffset_z"}[i],
                                  f->quat[i]);
    if (f->qform_code > 0 && !isfinite(f->pixdim[0]))
        return sf_err_set(err, "%s: pixdim[0] (qfac) is %g, not a finite number", name, f->pixdim[0]);
    if (f->sform_code > 0)
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 4; c++)
                if (!isfinite(f->srow[r][c]))
                    return sf_err_set(err, "%s: sform: srow_%c[%d] is %g, not a finite number", name,
                                      "xyz"[r], c, f->srow[r][c]);
    return 0;
}

static int host_big_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 0;
}

static uint32_t rd32(const unsigned char *p, int be)
{
    return be ? (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]
              : (uint32_t)p[3] << 24 | (uint32_t)p[2] << 16 | (uint32_t)p[1] << 8 | p[0];
}

/* sizeof_hdr says the version (1 or 2, into *version) and the byte order (1 for
 * big-endian, into *be); the magic must agree and name a single-file NIfTI. */
static int header_version(const char *name, const unsigned char *buf, size_t len, int gz, int *version,
                          int *be, sf_err *err)
{
    if (len < 4)
        return sf_err_set(err, "%s: truncated data: %zu bytes, shorter than a NIfTI header", name, len);
    *be = -1;
    *version = 0;
    for (int b = 0; b < 2 && !*version; b++) {
        uint32_t sz = rd32(buf, b);
        if (sz == 348 || sz == 540) {
            *version = sz == 348 ? 1 : 2;
            *be = b;
        }
    }
    int v = *version;
    if (!v)
        return sf_err_set(err, "%s: not a NIfTI file (sizeof_hdr is %u, not 348 or 540)", name,
                          (unsigned)rd32(buf, 0));
    size_t hsize = v == 1 ? 348 : 540;
    if (len < hsize)
        return sf_err_set(err, "%s: truncated data: %zu bytes, shorter than the %zu-byte NIfTI-%d header%s",
                          name, len, hsize, v, gz ? " (inflated)" : "");
    const unsigned char *magic = v == 1 ? buf + 344 : buf + 4;
    /* NIfTI-2's magic is "n+2\0\r\n\032\n"; its last four bytes are not checked, as
     * nifticlib does not (its 3.0.1 writes zeros there). */
    if (magic[0] != 'n' || magic[2] != '0' + v || magic[3] != '\0' || (magic[1] != '+' && magic[1] != 'i'))
        return sf_err_set(err, "%s: not a NIfTI-%d file (no 'n+%d' magic at byte %d%s)", name, v, v,
                          v == 1 ? 344 : 4, v == 1 ? "; an Analyze 7.5 header is not supported" : "");
    if (magic[1] == 'i')
        return sf_err_set(err, "%s: a two-file NIfTI-%d header (.hdr + .img) is not supported (single "
                          ".nii files are)", name, v);
    return 0;
}

/* The checked header through nifticlib: it makes the qform matrix (quaternion,
 * offsets, pixdim, qfac) or, with qform_code 0, the pixdim diagonal; the sform is
 * srow as given. It cannot fail on a header that passed check_fields, except by
 * running out of memory. h1s (version 1) or h2s (version 2) is the header in this
 * machine's byte order; an axis beyond dim[0] whose pixdim is unusable gets pixdim 1
 * here (such an axis has one voxel and its pixdim means nothing). */
static int header_orientation(const char *name, int version, nifti_1_header *h1s, nifti_2_header *h2s,
                              const nii_fields *f, sf_volume_info *info, sf_err *err)
{
    for (int i = (int)f->dim[0] + 1; i <= 3; i++)
        if (!(isfinite(f->pixdim[i]) && f->pixdim[i] > 0)) {
            if (version == 1)
                h1s->pixdim[i] = 1;
            else
                h2s->pixdim[i] = 1;
        }
    nifti_set_debug_level(0);
    nifti_image *nim =
        version == 1 ? nifti_convert_n1hdr2nim(*h1s, NULL) : nifti_convert_n2hdr2nim(*h2s, NULL);
    if (!nim)
        return sf_err_set(err, "%s: nifticlib could not read the header", name);
    const nifti_dmat44 *x = f->sform_code > 0 ? &nim->sto_xyz : &nim->qto_xyz;
    const char *what = f->sform_code > 0 ? "sform" : f->qform_code > 0 ? "qform" : "pixdim";
    double m[3][3], t[3];
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++)
            m[r][c] = x->m[r][c];
        t[r] = x->m[r][3];
    }
    nifti_image_free(nim);
    snprintf(info->xform, sizeof info->xform, "%s", f->sform_code > 0 || f->qform_code > 0 ? what : "none");
    if (sf_orient_from_matrix(name, what, m, info, err))
        return -1;
    if (f->sform_code == 0 && f->qform_code == 0)
        info->file_axes[0] = '\0'; /* "Method 1": the file does not say where its axes point */
    sf_orient_origin(m, t, info);
    return 0;
}

/* Where the voxels are: in the file itself (name) at vox_offset, or, gzipped, at
 * vox_offset of the inflated stream; and the scaling the header gives them. */
static int data_location(const char *name, int gz, const nii_fields *f, sf_volume_info *info, sf_err *err)
{
    if (f->slope != 0 && !(f->slope == 1 && f->inter == 0)) {
        info->scaled = 1;
        info->slope = f->slope;
        info->inter = f->inter;
    }
    if (snprintf(info->data_path, sizeof info->data_path, "%s", name) >= (int)sizeof info->data_path)
        return sf_err_set(err, "%.200s...: path too long", name);
    info->attached = 1;
    if (gz) {
        info->encoding = SF_ENC_GZIP;
        info->gzip = 1;
        info->data_offset = 0;
        info->inflate_skip = (long long)f->vox_offset;
    } else {
        info->data_offset = (long long)f->vox_offset;
    }
    return 0;
}

int sf_nifti_parse(const char *name, const void *buf_in, size_t len, sf_volume_info *info, sf_err *err)
{
    sf_info_init(info, SF_VOL_NIFTI);
    const unsigned char *buf = buf_in;
    unsigned char inflated[544];
    int gz = len >= 2 && buf[0] == 0x1f && buf[1] == 0x8b;
    if (gz) {
        long got = sf_inflate_prefix(buf, len, inflated, sizeof inflated);
        if (got < 0)
            return sf_err_set(err, "%s: corrupt compressed data (zlib) in the NIfTI header", name);
        buf = inflated;
        len = (size_t)got;
    }
    int be = -1, version = 0;
    if (header_version(name, buf, len, gz, &version, &be, err))
        return -1;

    int swapped = be != host_big_endian();
    nifti_1_header h1s;
    nifti_2_header h2s;
    nii_fields f;
    if (version == 1) {
        memcpy(&h1s, buf, sizeof h1s);
        if (swapped)
            nifti_swap_as_nifti1(&h1s);
        fields_1(&h1s, &f);
    } else {
        memcpy(&h2s, buf, sizeof h2s);
        if (swapped)
            nifti_swap_as_nifti2(&h2s);
        fields_2(&h2s, &f);
    }
    f.swapped = swapped;
    if (check_fields(name, &f, info, err))
        return -1;
    if (header_orientation(name, version, &h1s, &h2s, &f, info, err))
        return -1;
    info->version = version;
    info->big_endian = be;
    return data_location(name, gz, &f, info, err);
}
