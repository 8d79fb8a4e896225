/* volume_io.c — the volume entry points of sf_volume.h: pick the format by
 * content and extension, read a header from the front of a file, then read the
 * voxels (all of them, or one box row by row with pread so a per-block reader touches
 * only its own bytes), reorient them when the format says how (NIfTI, DICOM), and the
 * same from memory for the fuzz targets.
 */
#include "volume_priv.h"
#include "sf_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define KNOWN_EXT ".nrrd .nhdr .mhd .mha .vtk .nii .nii.gz .dcm"

const char *sf_volume_format_name(sf_volume_format fmt)
{
    switch (fmt) {
    case SF_VOL_NRRD: return "NRRD";
    case SF_VOL_MHD: return "MetaImage";
    case SF_VOL_VTK: return "VTK legacy";
    case SF_VOL_RAW: return "raw";
    case SF_VOL_NIFTI: return "NIfTI";
    case SF_VOL_DICOM: return "DICOM";
    }
    return "?";
}

int sf_volume_format_of(const char *path, sf_volume_format *fmt, sf_err *err)
{
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    const char *dot = strrchr(base, '.');
    const char *ext = dot ? dot + 1 : "";
    size_t bl = strlen(base);
    if (bl > 7 && sf_streq_ci(base + bl - 7, ".nii.gz"))
        *fmt = SF_VOL_NIFTI;
    else if (sf_streq_ci(ext, "nii"))
        *fmt = SF_VOL_NIFTI;
    else if (sf_streq_ci(ext, "dcm"))
        *fmt = SF_VOL_DICOM;
    else if (sf_streq_ci(ext, "nrrd") || sf_streq_ci(ext, "nhdr"))
        *fmt = SF_VOL_NRRD;
    else if (sf_streq_ci(ext, "mhd") || sf_streq_ci(ext, "mha"))
        *fmt = SF_VOL_MHD;
    else if (sf_streq_ci(ext, "vtk"))
        *fmt = SF_VOL_VTK;
    else
        return sf_err_set(err, "%s: unknown volume format '.%.20s' (" KNOWN_EXT ", a DICOM "
                          "directory, or raw as PATH:NXxNYxNZ:TYPE)", path, ext);
    return 0;
}

/* The MetaImage keys a header may start with. */
static int mhd_first_line(const unsigned char *b, size_t n)
{
    static const char *const keys[] = {"ObjectType", "ObjectSubType", "NDims", "DimSize", "ElementType",
                                       "ElementSpacing", "ElementSize", "Comment", "TransformType",
                                       "BinaryData", "BinaryDataByteOrderMSB", "ElementByteOrderMSB",
                                       "ByteOrderMSB", "CompressedData", "HeaderSize", "Offset", "Position",
                                       "Origin", "TransformMatrix", "Rotation", "Orientation",
                                       "CenterOfRotation", "AnatomicalOrientation", "ElementDataFile",
                                       "ElementNumberOfChannels", "Name", "ID", "ParentID", "Color"};
    size_t i = 0;
    while (i < n && (b[i] == ' ' || b[i] == '\t' || b[i] == '\r' || b[i] == '\n'))
        i++;
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) {
        size_t l = strlen(keys[k]), j = i + l;
        if (n - i < l || !sf_strneq_ci((const char *)b + i, keys[k], l))
            continue;
        while (j < n && (b[j] == ' ' || b[j] == '\t'))
            j++;
        if (j < n && b[j] == '=')
            return 1;
    }
    return 0;
}

static int nifti_magic(const unsigned char *b, size_t n, const char **what)
{
    for (int be = 0; be < 2; be++) {
        uint32_t sz = be ? (uint32_t)b[0] << 24 | (uint32_t)b[1] << 16 | (uint32_t)b[2] << 8 | b[3]
                         : (uint32_t)b[3] << 24 | (uint32_t)b[2] << 16 | (uint32_t)b[1] << 8 | b[0];
        if (sz == 348 && n >= 348 && b[344] == 'n' && (b[345] == '+' || b[345] == 'i') && b[346] == '1' &&
            b[347] == 0) {
            *what = b[345] == '+' ? "magic 'n+1' at byte 344" : "magic 'ni1' at byte 344";
            return 1;
        }
        if (sz == 540 && n >= 12 && b[4] == 'n' && (b[5] == '+' || b[5] == 'i') && b[6] == '2' && b[7] == 0) {
            *what = b[5] == '+' ? "magic 'n+2' at byte 4" : "magic 'ni2' at byte 4";
            return 1;
        }
    }
    return 0;
}

int sf_volume_sniff(const void *buf, size_t len, sf_volume_format *fmt, const char **what)
{
    const unsigned char *b = buf;
    static const char vtk[] = "# vtk DataFile";
    if (len >= 8 && !memcmp(b, "NRRD000", 7)) {
        *fmt = SF_VOL_NRRD, *what = "'NRRD000' at byte 0";
    } else if (len >= sizeof vtk - 1 && sf_strneq_ci((const char *)b, vtk, sizeof vtk - 1)) {
        *fmt = SF_VOL_VTK, *what = "'# vtk DataFile' at byte 0";
    } else if (len >= 132 && !memcmp(b + 128, "DICM", 4)) {
        *fmt = SF_VOL_DICOM, *what = "'DICM' at byte 128";
    } else if (len >= 4 && nifti_magic(b, len, what)) {
        *fmt = SF_VOL_NIFTI;
    } else if (len >= 2 && b[0] == 0x1f && b[1] == 0x8b) {
        unsigned char in[548];
        long got = sf_inflate_prefix(b, len, in, sizeof in);
        if (got < 4 || !nifti_magic(in, (size_t)got, what))
            return -1;
        *what = in[0] == 0x5c || in[3] == 0x5c ? "gzip holding magic 'n+1' at byte 344"
                                                : "gzip holding magic 'n+2' at byte 4";
        *fmt = SF_VOL_NIFTI;
    } else if (mhd_first_line(b, len)) {
        *fmt = SF_VOL_MHD, *what = "a MetaImage key on its first line";
    } else {
        return -1;
    }
    return 0;
}

/* The format of a file: its content decides; an extension that names another
 * format is an error (a mislabelled file is more likely a mix-up than a wish); with
 * no content match the extension decides (and its parser says what is wrong). */
static int choose_format(const char *path, const void *buf, size_t n, sf_volume_format *fmt, sf_err *err)
{
    sf_volume_format by_ext = SF_VOL_RAW, by_content = SF_VOL_RAW;
    const char *what = "";
    sf_err ignore;
    int have_ext = sf_volume_format_of(path, &by_ext, &ignore) == 0;
    int have_content = sf_volume_sniff(buf, n, &by_content, &what) == 0;
    if (have_ext && have_content && by_ext != by_content)
        return sf_err_set(err, "%s: the extension says %s but the content is %s (%s): rename the file",
                          path, sf_volume_format_name(by_ext), sf_volume_format_name(by_content), what);
    if (have_content) {
        *fmt = by_content;
        return 0;
    }
    if (have_ext) {
        *fmt = by_ext;
        return 0;
    }
    if (sf_volume_format_of(path, fmt, err) == 0)
        return 0;
    if (err) {
        size_t l = strlen(err->msg);
        snprintf(err->msg + l, sizeof err->msg - l, "; the content matches none of them");
    }
    return -1;
}

int sf_volume_parse_header(sf_volume_format fmt, const char *name, const void *buf, size_t len,
                           sf_volume_info *info, sf_err *err)
{
    switch (fmt) {
    case SF_VOL_NRRD: return sf_nrrd_parse(name, buf, len, info, err);
    case SF_VOL_MHD: return sf_mhd_parse(name, buf, len, info, err);
    case SF_VOL_VTK: return sf_vtk_parse(name, buf, len, info, err);
    case SF_VOL_NIFTI: return sf_nifti_parse(name, buf, len, info, err);
    case SF_VOL_DICOM: return sf_dicom_parse_mem(name, buf, len, info, err);
    case SF_VOL_RAW: break;
    }
    return sf_err_set(err, "%s: raw volumes have no header (give dims: PATH:NXxNYxNZ:TYPE)", name);
}

/* Open for reading and get the size; a directory or a missing file is an error. */
static int open_sized(const char *path, const char *what, int *fd_out, long long *size,
                      sf_err *err)
{
    int fd = sf_file_open_fd(path, what, size, err);
    if (fd < 0)
        return -1;
    *fd_out = fd;
    return 0;
}

/* Read exactly n bytes at off (pread, restarted on EINTR / short reads). */
static int read_at(int fd, void *dst, size_t n, long long off, const char *path, sf_err *err)
{
    unsigned char *p = dst;
    while (n) {
        ssize_t r = pread(fd, p, n, (off_t)off);
        if (r < 0 && errno == EINTR)
            continue;
        if (r < 0)
            return sf_err_set(err, "%s: read error: %s", path, strerror(errno));
        if (r == 0)
            return sf_err_set(err, "%s: truncated data: file ended while reading", path);
        p += r;
        n -= (size_t)r;
        off += r;
    }
    return 0;
}

int sf_volume_probe(const char *path, sf_volume_info *info, sf_err *err)
{
    sf_volume_format fmt;
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode)) {
        /* A directory is a DICOM series, unless its name says another format. */
        sf_err ignore;
        if (sf_volume_format_of(path, &fmt, &ignore) == 0 && fmt != SF_VOL_DICOM)
            return sf_err_set(err, "%s: header is not a regular file", path);
        return sf_dicom_probe(path, 1, info, err);
    }
    int fd;
    long long size;
    if (open_sized(path, "header", &fd, &size, err))
        return -1;
    /* A small first read serves every real header (and tells the format); only a
     * header that does not end within it is retried with the full limit. */
    size_t want = 16384;
    int rc = -1, known = 0;
    for (;;) {
        size_t n = size < (long long)want ? (size_t)size : want;
        char *buf = malloc(n ? n : 1);
        if (!buf) {
            rc = sf_err_set(err, "%s: out of memory for the header", path);
            break;
        }
        rc = read_at(fd, buf, n, 0, path, err);
        if (!rc && !known) {
            rc = choose_format(path, buf, n, &fmt, err);
            known = rc == 0;
            if (known && fmt == SF_VOL_DICOM) {
                free(buf);
                close(fd);
                return sf_dicom_probe(path, 0, info, err);
            }
        }
        if (!rc)
            rc = sf_volume_parse_header(fmt, path, buf, n, info, err);
        free(buf);
        if (rc == 0 || !known || (long long)n == size || want >= SF_VOLUME_MAX_HEADER)
            break;
        want = SF_VOLUME_MAX_HEADER;
    }
    close(fd);
    return rc;
}

static size_t voxels(const int d[3]) { return (size_t)d[0] * (size_t)d[1] * (size_t)d[2]; }

/* Find where the voxels are in an open data file, check the file is long enough
 * (and, for detached raw data, not longer), without reading the voxels. */
static int locate(const sf_volume_info *info, int fd, long long size, long long *off_out,
                  sf_err *err)
{
    const char *path = info->data_path;
    long long need = (long long)(voxels(info->dims) * sf_voxel_size(info->type));
    long long off = info->data_offset;
    if (info->encoding != SF_ENC_RAW) {
        if (off < 0)
            return sf_err_set(err, "%s: a data offset of -1 needs raw encoding", path);
        if (off > size)
            return sf_err_set(err, "%s: truncated data: data starts at byte %lld, file has %lld",
                              path, off, size);
        *off_out = off;
        return 0;
    }
    if (off == -1) {
        if (size < need)
            return sf_err_set(err, "%s: truncated data: %lld voxel bytes expected, file has %lld",
                              path, need, size);
        *off_out = size - need;
        return 0;
    }
    if (size - off < need)
        return sf_err_set(err, "%s: truncated data: %lld voxel bytes expected from byte %lld, file "
                          "has %lld (%lld short)", path, need, off, size, need - (size - off));
    if (size - off > need) {
        if (info->format == SF_VOL_RAW)
            return sf_err_set(err, "%s: data size disagrees with the given dims: file has %lld "
                              "bytes, %d x %d x %d %s is %lld", path, size, info->dims[0],
                              info->dims[1], info->dims[2], sf_voxel_type_name(info->type), need);
        if (!info->attached)
            return sf_err_set(err, "%s: header and data size disagree: data file has %lld bytes, "
                              "the header declares %lld + %lld", path, size, off, need);
        /* Attached: a tail is allowed only if it is whitespace (or, in VTK, more
         * attribute sections); look at its first 4 KiB. */
        unsigned char tail[4096];
        size_t tn = size - off - need > (long long)sizeof tail ? sizeof tail
                                                               : (size_t)(size - off - need);
        if (read_at(fd, tail, tn, off + need, path, err))
            return -1;
        if (sf_tail_ok(info->format, tail, tn) ||
            (info->format != SF_VOL_VTK && size - off - need > (long long)sizeof tail))
            return sf_err_set(err, "%s: header and data size disagree: %lld bytes follow the %lld "
                              "bytes of voxel data", path, size - off - need, need);
    }
    *off_out = off;
    return 0;
}

/* Open a data file and locate() its voxels; on failure nothing is left open. */
static int open_located(const sf_volume_info *info, int *fd, long long *size, long long *off,
                        sf_err *err)
{
    if (open_sized(info->data_path, "data file", fd, size, err))
        return -1;
    if (locate(info, *fd, *size, off, err)) {
        close(*fd);
        return -1;
    }
    return 0;
}

/* Everything of an open data file from byte off on (compressed or text data cannot be
 * seeked into) into a new buffer *buf_out of *n_out bytes. Closes fd either way. */
static int read_rest(const char *path, int fd, long long size, long long off, unsigned char **buf_out,
                     size_t *n_out, sf_err *err)
{
    size_t n = (size_t)(size - off);
    unsigned char *buf = malloc(n ? n : 1);
    if (!buf) {
        close(fd);
        return sf_err_set(err, "%s: out of memory for %zu bytes", path, n);
    }
    int rc = read_at(fd, buf, n, off, path, err);
    close(fd);
    if (rc) {
        free(buf);
        return -1;
    }
    *buf_out = buf;
    *n_out = n;
    return 0;
}

/* For raw data read piecewise: a read buffer of `bytes` and the volume v of dims.
 * On failure neither is kept and fd is closed. */
static int alloc_raw_read(const char *path, int fd, size_t bytes, const int dims[3], sf_volume *v,
                          unsigned char **buf_out, sf_err *err)
{
    unsigned char *buf = malloc(bytes);
    if (!buf || sf_volume_alloc(v, dims, path, err)) {
        free(buf);
        close(fd);
        return buf ? -1 : sf_err_set(err, "%s: out of memory", path);
    }
    *buf_out = buf;
    return 0;
}

/* Raw voxels first .. first+m-1 of the file (data at byte off) into dst as floats,
 * through buf. On failure frees buf and v and closes fd. */
static int read_raw_run(const sf_volume_info *info, int fd, long long off, unsigned char *buf,
                        size_t first, size_t m, float *dst, sf_volume *v, sf_err *err)
{
    const char *path = info->data_path;
    size_t ts = sf_voxel_size(info->type);
    if (read_at(fd, buf, m * ts, off + (long long)(first * ts), path, err) ||
        sf_convert_raw(path, info->type, info->big_endian, buf, m, dst, info->dims, first, err)) {
        free(buf);
        close(fd);
        sf_volume_free(v);
        return -1;
    }
    return 0;
}

static int load_stored(const sf_volume_info *info, sf_volume *v, sf_err *err)
{
    memset(v, 0, sizeof *v);
    const char *path = info->data_path;
    int fd;
    long long size, off;
    if (open_located(info, &fd, &size, &off, err))
        return -1;
    if (info->encoding == SF_ENC_RAW) {
        /* Read and convert 1 MiB at a time: peak memory is the floats alone. The size
         * was checked by locate(), so only read errors and NaN/Inf remain. */
        size_t nv = voxels(info->dims), ts = sf_voxel_size(info->type);
        size_t chunk = ((size_t)1 << 20) / ts;
        unsigned char *buf;
        if (alloc_raw_read(path, fd, chunk * ts, info->dims, v, &buf, err))
            return -1;
        for (size_t i = 0; i < nv; i += chunk) {
            size_t m = nv - i < chunk ? nv - i : chunk;
            if (read_raw_run(info, fd, off, buf, i, m, v->data + i, v, err))
                return -1;
        }
        free(buf);
        close(fd);
        memcpy(v->spacing, info->spacing, sizeof v->spacing);
        sf_volume_set_range(v);
        return 0;
    }
    unsigned char *buf;
    size_t n;
    if (read_rest(path, fd, size, off, &buf, &n, err))
        return -1;
    int rc = sf_decode_stored(info, path, buf, n, v, err);
    free(buf);
    return rc;
}

int sf_volume_load_info(const sf_volume_info *info, sf_volume *v, sf_err *err)
{
    memset(v, 0, sizeof *v);
    if (info->format == SF_VOL_DICOM) {
        sf_volume_info st;
        sf_info_stored(info, &st);
        if (sf_dicom_load_stored(&st, v, NULL, err))
            return -1;
        return sf_volume_post(info, v, err);
    }
    if (!sf_info_reoriented(info))
        return load_stored(info, v, err);
    sf_volume_info st;
    sf_info_stored(info, &st);
    if (load_stored(&st, v, err))
        return -1;
    return sf_volume_post(info, v, err);
}

/* A detached data file's message names that file; add the header that named it. */
static int name_header(const sf_volume_info *info, const char *header, sf_err *err)
{
    if (err && !info->attached && info->format != SF_VOL_RAW) {
        size_t l = strlen(err->msg);
        const char *base = strrchr(header, '/');
        snprintf(err->msg + l, sizeof err->msg - l, " (data file of %s)", base ? base + 1 : header);
    }
    return -1;
}

int sf_volume_load(const char *path, sf_volume *v, sf_err *err)
{
    sf_volume_info info;
    memset(v, 0, sizeof *v);
    if (sf_volume_probe(path, &info, err))
        return -1;
    if (sf_volume_load_info(&info, v, err))
        return name_header(&info, path, err);
    snprintf(v->name, sizeof v->name, "%s", path);
    return 0;
}

int sf_volume_load_raw(const char *path, const int dims[3], sf_voxel_type type, int big_endian,
                       const double spacing[3], sf_volume *v, sf_err *err)
{
    sf_volume_info info;
    memset(v, 0, sizeof *v);
    if (sf_volume_raw_info(path, dims, type, big_endian, spacing, &info, err))
        return -1;
    return sf_volume_load_info(&info, v, err);
}

static int load_box_stored(const sf_volume_info *info, const int lo_in[3], const int hi_in[3],
                           sf_volume *v, long long *bytes_read, sf_err *err)
{
    memset(v, 0, sizeof *v);
    const char *path = info->data_path;
    int lo[3], hi[3], bd[3];
    for (int i = 0; i < 3; i++) {
        lo[i] = lo_in[i] < 0 ? 0 : lo_in[i];
        hi[i] = hi_in[i] > info->dims[i] ? info->dims[i] : hi_in[i];
        if (hi[i] <= lo[i])
            return sf_err_set(err, "%s: box [%d,%d)x[%d,%d)x[%d,%d) is empty inside %d x %d x %d",
                              path, lo_in[0], hi_in[0], lo_in[1], hi_in[1], lo_in[2], hi_in[2],
                              info->dims[0], info->dims[1], info->dims[2]);
        bd[i] = hi[i] - lo[i];
    }
    if (bytes_read)
        *bytes_read = 0;

    if (info->encoding == SF_ENC_GZIP) {
        /* Compressed data cannot be seeked into: read all of it, inflate it as a stream
         * and keep only the box's voxels. */
        int fd;
        long long size, off;
        unsigned char *buf;
        size_t n;
        if (open_located(info, &fd, &size, &off, err) || read_rest(path, fd, size, off, &buf, &n, err))
            return -1;
        int rc = sf_decode_gzip_box(info, path, buf, n, lo, hi, v, err);
        free(buf);
        if (rc)
            return -1;
        if (bytes_read)
            *bytes_read = (long long)n;
        return 0;
    }
    if (info->encoding != SF_ENC_RAW) {
        /* Text data cannot be seeked into: decode it all, keep the box. */
        sf_volume full;
        int fd;
        long long size, off;
        if (open_located(info, &fd, &size, &off, err))
            return -1;
        close(fd);
        if (sf_volume_load_info(info, &full, err))
            return -1;
        if (sf_volume_alloc(v, bd, path, err)) {
            sf_volume_free(&full);
            return -1;
        }
        for (int z = 0; z < bd[2]; z++)
            for (int y = 0; y < bd[1]; y++)
                memcpy(v->data + (size_t)bd[0] * ((size_t)y + (size_t)bd[1] * (size_t)z),
                       full.data + (size_t)lo[0] +
                           (size_t)full.dims[0] * ((size_t)(lo[1] + y) +
                                                   (size_t)full.dims[1] * (size_t)(lo[2] + z)),
                       (size_t)bd[0] * sizeof(float));
        sf_volume_free(&full);
        if (bytes_read)
            *bytes_read = size - off;
    } else {
        int fd;
        long long size, off;
        if (open_located(info, &fd, &size, &off, err))
            return -1;
        size_t row = (size_t)bd[0] * sf_voxel_size(info->type);
        unsigned char *buf;
        if (alloc_raw_read(path, fd, row, bd, v, &buf, err))
            return -1;
        long long got = 0;
        for (int z = 0; z < bd[2]; z++)
            for (int y = 0; y < bd[1]; y++) {
                size_t first = (size_t)lo[0] +
                               (size_t)info->dims[0] *
                                   ((size_t)(lo[1] + y) + (size_t)info->dims[1] * (size_t)(lo[2] + z));
                float *dst = v->data + (size_t)bd[0] * ((size_t)y + (size_t)bd[1] * (size_t)z);
                if (read_raw_run(info, fd, off, buf, first, (size_t)bd[0], dst, v, err))
                    return -1;
                got += (long long)row;
            }
        free(buf);
        close(fd);
        if (bytes_read)
            *bytes_read = got;
    }
    memcpy(v->spacing, info->spacing, sizeof v->spacing);
    memcpy(v->lo, lo, sizeof v->lo);
    sf_volume_set_range(v);
    return 0;
}

/* The box clipped to the volume; fails when nothing is left. */
static int clip_box(const sf_volume_info *info, const int lo_in[3], const int hi_in[3], int lo[3], int hi[3],
                    sf_err *err)
{
    for (int i = 0; i < 3; i++) {
        lo[i] = lo_in[i] < 0 ? 0 : lo_in[i];
        hi[i] = hi_in[i] > info->dims[i] ? info->dims[i] : hi_in[i];
        if (hi[i] <= lo[i])
            return sf_err_set(err, "%s: box [%d,%d)x[%d,%d)x[%d,%d) is empty inside %d x %d x %d",
                              info->data_path, lo_in[0], hi_in[0], lo_in[1], hi_in[1], lo_in[2], hi_in[2],
                              info->dims[0], info->dims[1], info->dims[2]);
    }
    return 0;
}

int sf_volume_load_box_info(const sf_volume_info *info, const int lo_in[3], const int hi_in[3],
                            sf_volume *v, long long *bytes_read, sf_err *err)
{
    memset(v, 0, sizeof *v);
    if (info->format != SF_VOL_DICOM && !sf_info_reoriented(info))
        return load_box_stored(info, lo_in, hi_in, v, bytes_read, err);
    int lo[3], hi[3], flo[3], fhi[3];
    if (clip_box(info, lo_in, hi_in, lo, hi, err))
        return -1;
    sf_volume_info st;
    sf_info_stored(info, &st);
    sf_box_to_file(info, lo, hi, flo, fhi);
    if (info->format == SF_VOL_DICOM) {
        /* Slice files: read them all, keep the box. */
        sf_volume full;
        long long got = 0;
        if (sf_dicom_load_stored(&st, &full, &got, err))
            return -1;
        int bd[3] = {fhi[0] - flo[0], fhi[1] - flo[1], fhi[2] - flo[2]};
        if (sf_volume_alloc(v, bd, info->data_path, err)) {
            sf_volume_free(&full);
            return -1;
        }
        for (int z = 0; z < bd[2]; z++)
            for (int y = 0; y < bd[1]; y++)
                memcpy(v->data + (size_t)bd[0] * ((size_t)y + (size_t)bd[1] * (size_t)z),
                       full.data + (size_t)flo[0] +
                           (size_t)full.dims[0] * ((size_t)(flo[1] + y) + (size_t)full.dims[1] * (size_t)(flo[2] + z)),
                       (size_t)bd[0] * sizeof(float));
        sf_volume_free(&full);
        if (bytes_read)
            *bytes_read = got;
    } else if (load_box_stored(&st, flo, fhi, v, bytes_read, err)) {
        return -1;
    }
    if (sf_volume_post(info, v, err))
        return -1;
    memcpy(v->lo, lo, sizeof v->lo);
    return 0;
}

int sf_volume_load_box(const char *path, const int lo[3], const int hi[3], sf_volume *v,
                       long long *bytes_read, sf_err *err)
{
    sf_volume_info info;
    memset(v, 0, sizeof *v);
    if (sf_volume_probe(path, &info, err))
        return -1;
    if (sf_volume_load_box_info(&info, lo, hi, v, bytes_read, err))
        return name_header(&info, path, err);
    snprintf(v->name, sizeof v->name, "%s", path);
    return 0;
}

int sf_volume_load_any(const char *arg, sf_volume *v, sf_err *err)
{
    const char *slash = strrchr(arg, '/');
    memset(v, 0, sizeof *v);
    if (strchr(slash ? slash : arg, ':')) {
        sf_volume_info info;
        if (sf_volume_parse_raw_spec(arg, &info, err) || sf_volume_load_info(&info, v, err))
            return -1;
        return 0;
    }
    return sf_volume_load(arg, v, err);
}

int sf_volume_decode_data(const sf_volume_info *info, const char *name, const void *data, size_t len,
                          sf_volume *v, sf_err *err)
{
    memset(v, 0, sizeof *v);
    if (!sf_info_reoriented(info))
        return sf_decode_stored(info, name, data, len, v, err);
    sf_volume_info st;
    sf_info_stored(info, &st);
    if (sf_decode_stored(&st, name, data, len, v, err))
        return -1;
    return sf_volume_post(info, v, err);
}

int sf_volume_decode(const char *name, const void *buf, size_t len, sf_volume *v, sf_err *err)
{
    sf_volume_format fmt;
    sf_volume_info info;
    memset(v, 0, sizeof *v);
    if (choose_format(name, buf, len, &fmt, err) ||
        sf_volume_parse_header(fmt, name, buf, len, &info, err))
        return -1;
    if (fmt == SF_VOL_DICOM) {
        sf_volume_info st;
        sf_info_stored(&info, &st);
        if (sf_dicom_decode_mem(name, buf, len, &st, v, err))
            return -1;
        return sf_volume_post(&info, v, err);
    }
    if (!info.attached)
        return sf_err_set(err, "%s: detached data file '%.200s' cannot be decoded from memory", name,
                          info.data_path);
    long long off = info.data_offset;
    size_t need = voxels(info.dims) * sf_voxel_size(info.type);
    if (off == -1) {
        if (len < need)
            return sf_err_set(err, "%s: truncated data: %zu voxel bytes expected, only %zu present",
                              name, need, len);
        off = (long long)(len - need);
    }
    if ((unsigned long long)off > len)
        return sf_err_set(err, "%s: truncated data: data starts at byte %lld, input has %zu", name,
                          off, len);
    return sf_volume_decode_data(&info, name, (const unsigned char *)buf + off, len - (size_t)off, v,
                                 err);
}
