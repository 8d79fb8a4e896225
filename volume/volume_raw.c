/* volume_raw.c — turning voxel bytes into a float volume: the one decoder behind
 * every format (raw little/big-endian, gzip/zlib through zlib, ascii numbers), and
 * raw files of given dims (including the "PATH:NXxNYxNZ:TYPE" command-line spec).
 *
 * Every length is checked against what the header claims before anything is
 * allocated, so a lying header costs a message, not memory.
 */
#include "volume_priv.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

const char *sf_voxel_type_name(sf_voxel_type t)
{
    switch (t) {
    case SF_VOX_U8: return "uint8";
    case SF_VOX_U16: return "uint16";
    case SF_VOX_I16: return "int16";
    case SF_VOX_F32: return "float32";
    }
    return "?";
}

size_t sf_voxel_size(sf_voxel_type t)
{
    switch (t) {
    case SF_VOX_U8: return 1;
    case SF_VOX_U16:
    case SF_VOX_I16: return 2;
    case SF_VOX_F32: return 4;
    }
    return 0;
}

static size_t voxel_count(const int d[3])
{
    return (size_t)d[0] * (size_t)d[1] * (size_t)d[2];
}

static void where(const int d[3], size_t i, int xyz[3])
{
    xyz[0] = (int)(i % (size_t)d[0]);
    i /= (size_t)d[0];
    xyz[1] = (int)(i % (size_t)d[1]);
    xyz[2] = (int)(i / (size_t)d[1]);
}

int sf_convert_raw(const char *name, sf_voxel_type type, int big_endian, const unsigned char *src,
                   size_t n, float *dst, const int d[3], size_t first, sf_err *err)
{
    switch (type) {
    case SF_VOX_U8:
        for (size_t i = 0; i < n; i++)
            dst[i] = (float)src[i];
        break;
    case SF_VOX_U16:
    case SF_VOX_I16:
        for (size_t i = 0; i < n; i++) {
            const unsigned char *p = src + 2 * i;
            uint16_t u = big_endian ? (uint16_t)(p[0] << 8 | p[1]) : (uint16_t)(p[1] << 8 | p[0]);
            dst[i] = type == SF_VOX_U16 ? (float)u : (float)(int16_t)u;
        }
        break;
    case SF_VOX_F32:
        for (size_t i = 0; i < n; i++) {
            const unsigned char *p = src + 4 * i;
            uint32_t u = big_endian ? (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 |
                                          (uint32_t)p[2] << 8 | p[3]
                                    : (uint32_t)p[3] << 24 | (uint32_t)p[2] << 16 |
                                          (uint32_t)p[1] << 8 | p[0];
            float f;
            memcpy(&f, &u, sizeof f);
            if (!isfinite(f)) {
                int xyz[3];
                where(d, first + i, xyz);
                return sf_err_set(err, "%s: voxel (%d,%d,%d) is %s; float data must be finite",
                                  name, xyz[0], xyz[1], xyz[2], isnan(f) ? "NaN" : "Inf");
            }
            dst[i] = f;
        }
        break;
    }
    return 0;
}

/* Where inflated voxels go: a whole volume, or only the voxels inside a box. */
typedef struct voxel_sink {
    const char *name;
    sf_voxel_type type;
    int big_endian;
    const int *dims;   /* the whole volume's */
    float *dst;        /* the whole volume, or the box (dims hi - lo) */
    int box;           /* 0: dst is the whole volume */
    int lo[3], hi[3];  /* the box, clipped */
} voxel_sink;

/* n voxels of raw bytes, the first of which has linear index first in the volume. */
static int sink_put(const voxel_sink *k, const unsigned char *src, size_t first, size_t n, sf_err *err)
{
    if (!k->box)
        return sf_convert_raw(k->name, k->type, k->big_endian, src, n, k->dst + first, k->dims, first,
                              err);
    size_t ts = sf_voxel_size(k->type), nx = (size_t)k->dims[0], ny = (size_t)k->dims[1];
    size_t bx = (size_t)(k->hi[0] - k->lo[0]), by = (size_t)(k->hi[1] - k->lo[1]);
    size_t i = first, end = first + n;
    while (i < end) {
        /* The rest of the row that voxel i is in. */
        size_t x = i % nx, row = i / nx, y = row % ny, z = row / ny;
        size_t row_end = i - x + nx < end ? i - x + nx : end;
        if (y >= (size_t)k->lo[1] && y < (size_t)k->hi[1] && z >= (size_t)k->lo[2] &&
            z < (size_t)k->hi[2]) {
            size_t x0 = x > (size_t)k->lo[0] ? x : (size_t)k->lo[0];
            size_t x1 = x + (row_end - i) < (size_t)k->hi[0] ? x + (row_end - i) : (size_t)k->hi[0];
            if (x1 > x0) {
                float *d = k->dst + (x0 - (size_t)k->lo[0]) +
                           bx * ((y - (size_t)k->lo[1]) + by * (z - (size_t)k->lo[2]));
                if (sf_convert_raw(k->name, k->type, k->big_endian, src + (i - first + x0 - x) * ts,
                                   x1 - x0, d, k->dims, i + x0 - x, err))
                    return -1;
            }
        }
        i = row_end;
    }
    return 0;
}

/* Inflate gzip or zlib data (auto-detected, windowBits 15+32) that must hold exactly
 * skip + need bytes, dropping the first skip (a header inside the stream) and handing
 * whole voxels to the sink 1 MiB at a time; *used is the compressed bytes consumed. */
static int inflate_voxels(const char *name, const unsigned char *src, size_t len, size_t need,
                          size_t skip, const voxel_sink *k, size_t *used, sf_err *err)
{
    size_t ts = sf_voxel_size(k->type);
    size_t cap = (((size_t)1 << 20) / ts) * ts; /* whole voxels */
    unsigned char *buf = malloc(cap);
    if (!buf)
        return sf_err_set(err, "%s: out of memory", name);
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    if (inflateInit2(&zs, 15 + 32) != Z_OK) {
        free(buf);
        return sf_err_set(err, "%s: zlib cannot start inflating", name);
    }
    size_t in_done = 0, out_done = 0, have = 0, skipped = 0;
    int rc = 0, zrc;
    unsigned char spill[64];
    for (;;) {
        /* zlib counts in uInt: feed at most 1 GiB a call. */
        size_t in_chunk = len - in_done > (1u << 30) ? (1u << 30) : len - in_done;
        size_t room = need - out_done < cap - have ? need - out_done : cap - have;
        zs.next_in = (unsigned char *)(uintptr_t)(src + in_done);
        zs.avail_in = (uInt)in_chunk;
        if (skipped < skip) {
            /* Still inside the header: inflate into the buffer and drop it. */
            size_t want = skip - skipped < cap ? skip - skipped : cap;
            zs.next_out = buf;
            zs.avail_out = (uInt)want;
            zrc = inflate(&zs, Z_NO_FLUSH);
            in_done += in_chunk - zs.avail_in;
            skipped += want - zs.avail_out;
            if (zrc == Z_STREAM_END || (zrc == Z_BUF_ERROR && in_done == len)) {
                rc = sf_err_set(err, "%s: truncated data: compressed data ends after %zu bytes, before "
                                "the voxels at byte %zu", name, skipped, skip);
                break;
            }
            if (zrc != Z_OK && zrc != Z_BUF_ERROR) {
                rc = sf_err_set(err, "%s: corrupt compressed data (zlib: %s)", name,
                                zs.msg ? zs.msg : "error");
                break;
            }
            continue;
        }
        if (room) {
            zs.next_out = buf + have;
            zs.avail_out = (uInt)room;
        } else {
            /* Output complete: any further byte means more data than the header says. */
            zs.next_out = spill;
            zs.avail_out = sizeof spill;
        }
        uInt avail_out0 = zs.avail_out;
        zrc = inflate(&zs, Z_NO_FLUSH);
        in_done += in_chunk - zs.avail_in;
        size_t produced = avail_out0 - zs.avail_out;
        if (room) {
            have += produced;
            out_done += produced;
        } else if (produced) {
            rc = sf_err_set(err, "%s: header and data size disagree: compressed data inflates to "
                            "more than the %zu bytes the header declares", name, need);
            break;
        }
        /* A full buffer, or all the voxels: hand them on (have is whole voxels then). */
        if (have == cap || (out_done == need && have)) {
            if (sink_put(k, buf, (out_done - have) / ts, have / ts, err)) {
                rc = -1;
                break;
            }
            have = 0;
        }
        if (zrc == Z_STREAM_END) {
            if (out_done < need)
                rc = sf_err_set(err, "%s: truncated data: compressed data inflates to %zu bytes, the "
                                "header declares %zu", name, out_done, need);
            break;
        }
        if (zrc == Z_BUF_ERROR && in_done == len) {
            if (out_done == need)
                rc = sf_err_set(err, "%s: truncated data: compressed stream cut short (its end "
                                "and checksum are missing)", name);
            else
                rc = sf_err_set(err, "%s: truncated data: compressed stream ends after %zu of %zu "
                                "bytes", name, out_done, need);
            break;
        }
        if (zrc != Z_OK && zrc != Z_BUF_ERROR) {
            rc = sf_err_set(err, "%s: corrupt compressed data (zlib: %s)", name,
                            zs.msg ? zs.msg : "error");
            break;
        }
    }
    inflateEnd(&zs);
    free(buf);
    *used = in_done;
    return rc;
}

static int is_ws(unsigned char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n' || ch == '\v' || ch == '\f'; }

/* ASCII voxels: whitespace-separated numbers; integer types take integers in range. */
static int parse_ascii(const char *name, sf_voxel_type type, const unsigned char *src, size_t len,
                       float *dst, size_t n, const int d[3], size_t *used, sf_err *err)
{
    size_t pos = 0;
    char tok[64];
    for (size_t i = 0; i < n; i++) {
        while (pos < len && is_ws(src[pos]))
            pos++;
        if (pos == len)
            return sf_err_set(err, "%s: truncated data: %zu of %zu ascii values present", name, i, n);
        size_t s = pos;
        while (pos < len && !is_ws(src[pos]))
            pos++;
        int xyz[3];
        where(d, i, xyz);
        if (pos - s >= sizeof tok)
            return sf_err_set(err, "%s: voxel (%d,%d,%d): ascii value too long", name, xyz[0],
                              xyz[1], xyz[2]);
        memcpy(tok, src + s, pos - s);
        tok[pos - s] = '\0';
        double x;
        if (memchr(tok, '\0', pos - s) || sf_parse_double(tok, &x))
            return sf_err_set(err, "%s: voxel (%d,%d,%d): '%.20s' is not a finite number", name,
                              xyz[0], xyz[1], xyz[2], tok);
        double lo = 0, hi = 0;
        switch (type) {
        case SF_VOX_U8: lo = 0, hi = 255; break;
        case SF_VOX_U16: lo = 0, hi = 65535; break;
        case SF_VOX_I16: lo = -32768, hi = 32767; break;
        case SF_VOX_F32: lo = -3.4028234663852886e38, hi = 3.4028234663852886e38; break;
        }
        if (type != SF_VOX_F32 && x != floor(x))
            return sf_err_set(err, "%s: voxel (%d,%d,%d): %s is not an integer (type %s)", name,
                              xyz[0], xyz[1], xyz[2], tok, sf_voxel_type_name(type));
        if (x < lo || x > hi)
            return sf_err_set(err, "%s: voxel (%d,%d,%d): %s is out of range for %s", name, xyz[0],
                              xyz[1], xyz[2], tok, sf_voxel_type_name(type));
        dst[i] = (float)x;
    }
    *used = pos;
    return 0;
}

static void set_range(sf_volume *v)
{
    size_t n = voxel_count(v->dims);
    float lo = v->data[0], hi = v->data[0];
    for (size_t i = 1; i < n; i++) {
        float x = v->data[i];
        lo = x < lo ? x : lo;
        hi = x > hi ? x : hi;
    }
    v->vmin = lo;
    v->vmax = hi;
}

int sf_volume_alloc(sf_volume *v, const int d[3], const char *name, sf_err *err)
{
    memset(v, 0, sizeof *v);
    size_t n = voxel_count(d);
    v->data = malloc(n * sizeof *v->data);
    if (!v->data)
        return sf_err_set(err, "%s: out of memory for %d x %d x %d voxels", name, d[0], d[1], d[2]);
    memcpy(v->dims, d, sizeof v->dims);
    v->spacing[0] = v->spacing[1] = v->spacing[2] = 1.0;
    snprintf(v->name, sizeof v->name, "%s", name);
    return 0;
}

void sf_volume_set_range(sf_volume *v) { set_range(v); }

int sf_decode_stored(const sf_volume_info *info, const char *name, const void *data, size_t len,
                     sf_volume *v, sf_err *err)
{
    const unsigned char *src = data;
    memset(v, 0, sizeof *v);
    long long d64[3] = {info->dims[0], info->dims[1], info->dims[2]};
    int d[3];
    if (sf_check_dims(name, d64, d, err))
        return -1;
    size_t n = voxel_count(d), ts = sf_voxel_size(info->type);
    if (!ts)
        return sf_err_set(err, "%s: unknown voxel type", name);
    size_t need = n * ts; /* n <= 2^36, ts <= 4: no overflow */
    size_t used = 0;
    const unsigned char *bytes = NULL;

    switch (info->encoding) {
    case SF_ENC_RAW:
        if (len < need)
            return sf_err_set(err, "%s: truncated data: %zu voxel bytes expected (%d x %d x %d %s), "
                              "only %zu present", name, need, d[0], d[1], d[2],
                              sf_voxel_type_name(info->type), len);
        bytes = src;
        used = need;
        break;
    case SF_ENC_GZIP:
        /* deflate cannot expand more than 1032:1; refuse before allocating. */
        if ((need + (size_t)info->inflate_skip) / 1032 > len + 64)
            return sf_err_set(err, "%s: header and data size disagree: %zu compressed bytes cannot "
                              "hold the %zu bytes the header declares", name, len, need);
        break;
    case SF_ENC_ASCII:
        /* Each value takes at least one character and one separator. */
        if (n > len / 2 + 1)
            return sf_err_set(err, "%s: truncated data: %zu bytes of ascii cannot hold %zu values",
                              name, len, n);
        break;
    default:
        return sf_err_set(err, "%s: unknown encoding", name);
    }

    if (sf_volume_alloc(v, d, name, err))
        return -1;
    int rc;
    if (info->encoding == SF_ENC_ASCII) {
        rc = parse_ascii(name, info->type, src, len, v->data, n, d, &used, err);
    } else if (info->encoding == SF_ENC_GZIP) {
        voxel_sink k = {name, info->type, info->big_endian, d, v->data, 0, {0, 0, 0}, {0, 0, 0}};
        rc = inflate_voxels(name, src, len, need, (size_t)info->inflate_skip, &k, &used, err);
    } else {
        rc = sf_convert_raw(name, info->type, info->big_endian, bytes, n, v->data, d, 0, err);
    }
    if (!rc && used < len && sf_tail_ok(info->format, src + used, len - used))
        rc = sf_err_set(err, "%s: header and data size disagree: %zu bytes follow the %zu bytes of "
                        "voxel data", name, len - used, used);
    if (rc) {
        sf_volume_free(v);
        return -1;
    }
    memcpy(v->spacing, info->spacing, sizeof v->spacing);
    set_range(v);
    return 0;
}

int sf_decode_gzip_box(const sf_volume_info *info, const char *name, const void *data, size_t len,
                       const int lo[3], const int hi[3], sf_volume *v, sf_err *err)
{
    const unsigned char *src = data;
    size_t need = voxel_count(info->dims) * sf_voxel_size(info->type);
    if ((need + (size_t)info->inflate_skip) / 1032 > len + 64)
        return sf_err_set(err, "%s: header and data size disagree: %zu compressed bytes cannot "
                          "hold the %zu bytes the header declares", name, len, need);
    int bd[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    if (sf_volume_alloc(v, bd, name, err))
        return -1;
    voxel_sink k = {name, info->type, info->big_endian, info->dims, v->data, 1,
                    {lo[0], lo[1], lo[2]}, {hi[0], hi[1], hi[2]}};
    size_t used = 0;
    int rc = inflate_voxels(name, src, len, need, (size_t)info->inflate_skip, &k, &used, err);
    if (!rc && used < len && sf_tail_ok(info->format, src + used, len - used))
        rc = sf_err_set(err, "%s: header and data size disagree: %zu bytes follow the compressed "
                        "voxel data", name, len - used);
    if (rc) {
        sf_volume_free(v);
        return -1;
    }
    memcpy(v->spacing, info->spacing, sizeof v->spacing);
    memcpy(v->lo, lo, sizeof v->lo);
    set_range(v);
    return 0;
}

long sf_inflate_prefix(const void *src, size_t len, void *out, size_t cap)
{
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    if (inflateInit2(&zs, 15 + 32) != Z_OK)
        return -1;
    zs.next_in = (unsigned char *)(uintptr_t)src;
    zs.avail_in = (uInt)(len > (1u << 30) ? (1u << 30) : len);
    zs.next_out = out;
    zs.avail_out = (uInt)cap;
    int zrc = inflate(&zs, Z_SYNC_FLUSH);
    long got = (long)(cap - zs.avail_out);
    inflateEnd(&zs);
    if (zrc != Z_OK && zrc != Z_STREAM_END && zrc != Z_BUF_ERROR)
        return -1;
    return got;
}

void sf_volume_free(sf_volume *v)
{
    if (!v)
        return;
    free(v->data);
    v->data = NULL;
}

static int check_type(const char *name, sf_voxel_type type, sf_err *err)
{
    if (!sf_voxel_size(type))
        return sf_err_set(err, "%s: unknown voxel type %d", name, (int)type);
    return 0;
}

int sf_volume_raw_info(const char *path, const int dims[3], sf_voxel_type type, int big_endian,
                       const double spacing[3], sf_volume_info *info, sf_err *err)
{
    sf_info_init(info, SF_VOL_RAW);
    long long d64[3] = {dims[0], dims[1], dims[2]};
    if (check_type(path, type, err) || sf_check_dims(path, d64, info->dims, err))
        return -1;
    if (spacing) {
        if (sf_check_spacing(path, "spacing", spacing, err))
            return -1;
        memcpy(info->spacing, spacing, sizeof info->spacing);
    }
    info->type = type;
    info->big_endian = big_endian != 0;
    if (snprintf(info->data_path, sizeof info->data_path, "%s", path) >= (int)sizeof info->data_path)
        return sf_err_set(err, "%.200s...: path too long", path);
    info->data_offset = 0;
    return 0;
}

int sf_volume_decode_raw(const char *name, const void *buf, size_t len, const int dims[3],
                         sf_voxel_type type, int big_endian, const double spacing[3],
                         sf_volume *v, sf_err *err)
{
    sf_volume_info info;
    memset(v, 0, sizeof *v);
    if (sf_volume_raw_info(name, dims, type, big_endian, spacing, &info, err))
        return -1;
    size_t need = voxel_count(info.dims) * sf_voxel_size(type);
    if (len > need)
        return sf_err_set(err, "%s: header and data size disagree: %zu bytes, but %d x %d x %d %s "
                          "is %zu bytes", name, len, info.dims[0], info.dims[1], info.dims[2],
                          sf_voxel_type_name(type), need);
    return sf_volume_decode_data(&info, name, buf, len, v, err);
}

/* "64x64x93" or "3.2x3.2x1.5" */
static int parse_triple(char *s, int want_int, long long li[3], double d[3])
{
    char *part[3];
    int n = 0;
    char *p = s;
    for (;;) {
        if (n == 3)
            return -1;
        part[n++] = p;
        char *x = strchr(p, 'x');
        if (!x)
            break;
        *x = '\0';
        p = x + 1;
    }
    if (n != 3)
        return -1;
    for (int i = 0; i < 3; i++) {
        if (want_int ? sf_parse_ll(part[i], LLONG_MIN, LLONG_MAX, &li[i])
                     : sf_parse_double(part[i], &d[i]))
            return -1;
    }
    return 0;
}

int sf_volume_parse_raw_spec(const char *spec, sf_volume_info *info, sf_err *err)
{
    char buf[4096 + 128];
    if (snprintf(buf, sizeof buf, "%s", spec) >= (int)sizeof buf)
        return sf_err_set(err, "%.200s...: raw spec too long", spec);
    const char *slash = strrchr(buf, '/');
    char *colon = strchr(slash ? slash : buf, ':');
    if (!colon)
        return sf_err_set(err, "%s: raw spec must be PATH:NXxNYxNZ:TYPE[:SXxSYxSZ]", spec);
    *colon = '\0';
    char *field[4];
    int nf = 0;
    for (char *p = colon + 1;;) {
        if (nf == 3)
            return sf_err_set(err, "%s: raw spec has too many ':' fields", spec);
        field[nf++] = p;
        char *c = strchr(p, ':');
        if (!c)
            break;
        *c = '\0';
        p = c + 1;
    }
    if (nf < 2)
        return sf_err_set(err, "%s: raw spec must be PATH:NXxNYxNZ:TYPE[:SXxSYxSZ]", spec);
    long long d64[3];
    double sp[3] = {1, 1, 1};
    if (parse_triple(field[0], 1, d64, NULL))
        return sf_err_set(err, "%s: raw spec dims '%s' must be NXxNYxNZ", spec, field[0]);
    int dims[3];
    if (sf_check_dims(spec, d64, dims, err))
        return -1;
    char *t = field[1];
    size_t tl = strlen(t);
    int be = 0;
    if (tl > 2 && (!strcmp(t + tl - 2, "be") || !strcmp(t + tl - 2, "le"))) {
        be = t[tl - 2] == 'b';
        t[tl - 2] = '\0';
    }
    sf_voxel_type type;
    if (!strcmp(t, "uint8") || !strcmp(t, "u8"))
        type = SF_VOX_U8;
    else if (!strcmp(t, "uint16") || !strcmp(t, "u16"))
        type = SF_VOX_U16;
    else if (!strcmp(t, "int16") || !strcmp(t, "i16"))
        type = SF_VOX_I16;
    else if (!strcmp(t, "float32") || !strcmp(t, "f32") || !strcmp(t, "float"))
        type = SF_VOX_F32;
    else
        return sf_err_set(err, "%s: raw spec type '%s' is not uint8, uint16, int16 or float32 "
                          "(optionally with be/le)", spec, field[1]);
    if (nf == 3 && parse_triple(field[2], 0, NULL, sp))
        return sf_err_set(err, "%s: raw spec spacing '%s' must be SXxSYxSZ", spec, field[2]);
    return sf_volume_raw_info(buf, dims, type, be, sp, info, err);
}
