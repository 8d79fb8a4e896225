/* volume_io.c — the volume entry points of sf_volume.h: pick the format by
 * extension, read a header from the front of a file, then read the voxels (all of
 * them, or one box row by row with pread so a per-block reader touches only its
 * own bytes), and the same from memory for the fuzz targets.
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

int sf_volume_format_of(const char *path, sf_volume_format *fmt, sf_err *err)
{
    const char *slash = strrchr(path, '/');
    const char *dot = strrchr(slash ? slash : path, '.');
    const char *ext = dot ? dot + 1 : "";
    if (sf_streq_ci(ext, "nrrd") || sf_streq_ci(ext, "nhdr"))
        *fmt = SF_VOL_NRRD;
    else if (sf_streq_ci(ext, "mhd") || sf_streq_ci(ext, "mha"))
        *fmt = SF_VOL_MHD;
    else if (sf_streq_ci(ext, "vtk"))
        *fmt = SF_VOL_VTK;
    else
        return sf_err_set(err, "%s: unknown volume format '.%.20s' (.nrrd .nhdr .mhd .mha .vtk, or "
                          "raw as PATH:NXxNYxNZ:TYPE)", path, ext);
    return 0;
}

int sf_volume_parse_header(sf_volume_format fmt, const char *name, const void *buf, size_t len,
                           sf_volume_info *info, sf_err *err)
{
    switch (fmt) {
    case SF_VOL_NRRD: return sf_nrrd_parse(name, buf, len, info, err);
    case SF_VOL_MHD: return sf_mhd_parse(name, buf, len, info, err);
    case SF_VOL_VTK: return sf_vtk_parse(name, buf, len, info, err);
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
    if (sf_volume_format_of(path, &fmt, err))
        return -1;
    int fd;
    long long size;
    if (open_sized(path, "header", &fd, &size, err))
        return -1;
    /* A small first read serves every real header; only a header that does not end
     * within it is retried with the full limit. */
    size_t want = 16384;
    int rc = -1;
    for (;;) {
        size_t n = size < (long long)want ? (size_t)size : want;
        char *buf = malloc(n ? n : 1);
        if (!buf) {
            rc = sf_err_set(err, "%s: out of memory for the header", path);
            break;
        }
        rc = read_at(fd, buf, n, 0, path, err);
        if (!rc)
            rc = sf_volume_parse_header(fmt, path, buf, n, info, err);
        free(buf);
        if (rc == 0 || (long long)n == size || want >= SF_VOLUME_MAX_HEADER)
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

int sf_volume_load_info(const sf_volume_info *info, sf_volume *v, sf_err *err)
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
    int rc = sf_volume_decode_data(info, path, buf, n, v, err);
    free(buf);
    return rc;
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

int sf_volume_load_box_info(const sf_volume_info *info, const int lo_in[3], const int hi_in[3],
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

int sf_volume_decode(const char *name, const void *buf, size_t len, sf_volume *v, sf_err *err)
{
    sf_volume_format fmt;
    sf_volume_info info;
    memset(v, 0, sizeof *v);
    if (sf_volume_format_of(name, &fmt, err) ||
        sf_volume_parse_header(fmt, name, buf, len, &info, err))
        return -1;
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
