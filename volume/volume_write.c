/* volume_write.c — writing a volume as NRRD (float32, or a given type whose values
 * must be exact; little-endian, raw or gzip), so synthetic volumes can become files for
 * the tools that only read files (the per-rank box reader, other programs) and so the
 * readers have a second writer to round-trip against; and the stored-value conversion
 * the NIfTI and DICOM writers share.
 */
#include "volume_priv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

int sf_volume_write_nrrd(const char *path, const sf_volume *v, int gzip, sf_err *err)
{
    size_t n = (size_t)v->dims[0] * (size_t)v->dims[1] * (size_t)v->dims[2];
    unsigned char *le = malloc(n * 4);
    if (!le)
        return sf_err_set(err, "%s: out of memory for %zu voxels", path, n);
    for (size_t i = 0; i < n; i++) {
        uint32_t u;
        memcpy(&u, &v->data[i], 4);
        for (int b = 0; b < 4; b++)
            le[4 * i + (size_t)b] = (unsigned char)(u >> (8 * b));
    }
    FILE *f = fopen(path, "wb");
    if (!f) {
        free(le);
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    }
    fprintf(f, "NRRD0004\n# written by semiframe from %s\ntype: float\ndimension: 3\n"
               "sizes: %d %d %d\nspacings: %.17g %.17g %.17g\nendian: little\nencoding: %s\n\n",
            v->name, v->dims[0], v->dims[1], v->dims[2], v->spacing[0], v->spacing[1], v->spacing[2],
            gzip ? "gzip" : "raw");
    int ok = 1;
    if (!gzip) {
        ok = fwrite(le, 1, n * 4, f) == n * 4;
    } else {
        /* gzip wrapper (windowBits 16+15), streamed through a fixed buffer. */
        z_stream zs;
        memset(&zs, 0, sizeof zs);
        unsigned char out[65536];
        ok = deflateInit2(&zs, 1, Z_DEFLATED, 31, 8, Z_DEFAULT_STRATEGY) == Z_OK; /* speed over size */
        size_t done = 0;
        int rc = Z_OK;
        while (ok && rc != Z_STREAM_END) {
            if (zs.avail_in == 0 && done < n * 4) {
                size_t chunk = n * 4 - done > (1u << 30) ? (1u << 30) : n * 4 - done;
                zs.next_in = le + done;
                zs.avail_in = (uInt)chunk;
                done += chunk;
            }
            zs.next_out = out;
            zs.avail_out = sizeof out;
            rc = deflate(&zs, done == n * 4 ? Z_FINISH : Z_NO_FLUSH);
            if (rc == Z_STREAM_ERROR)
                ok = 0;
            size_t have = sizeof out - zs.avail_out;
            if (ok && have && fwrite(out, 1, have, f) != have)
                ok = 0;
        }
        deflateEnd(&zs);
    }
    free(le);
    if (fclose(f) || !ok) {
        remove(path);
        return sf_err_set(err, "%s: write error: %s", path, errno ? strerror(errno) : "zlib");
    }
    return 0;
}

void sf_write_opts_default(sf_write_opts *o)
{
    memset(o, 0, sizeof *o);
    o->type = SF_VOX_F32;
    o->gzip_level = -1;
    o->nifti_version = 1;
    o->axes = NULL;
    o->slope = 1;
    o->inter = 0;
}

int sf_store_values(const char *name, const float *src, size_t n, const int fdims[3], sf_voxel_type type,
                    double slope, double inter, int big_endian, unsigned char *dst, sf_err *err)
{
    size_t ts = sf_voxel_size(type);
    double lo = type == SF_VOX_U8 ? 0 : type == SF_VOX_U16 ? 0 : -32768;
    double hi = type == SF_VOX_U8 ? 255 : type == SF_VOX_U16 ? 65535 : 32767;
    for (size_t i = 0; i < n; i++) {
        double y = ((double)src[i] - inter) / slope;
        uint32_t u = 0;
        if (type == SF_VOX_F32) {
            float f = (float)y;
            if ((float)(slope * (double)f + inter) != src[i])
                goto inexact;
            memcpy(&u, &f, 4);
        } else {
            if (y != floor(y) || y < lo || y > hi || (float)(slope * y + inter) != src[i])
                goto inexact;
            u = (uint32_t)(int32_t)y;
        }
        for (size_t b = 0; b < ts; b++)
            dst[i * ts + b] = (unsigned char)(u >> (8 * (big_endian ? ts - 1 - b : b)));
        continue;
    inexact: {
        size_t x = i % (size_t)fdims[0], r = i / (size_t)fdims[0];
        return sf_err_set(err, "%s: voxel (%zu,%zu,%zu) = %.9g cannot be stored exactly as %s%s", name, x,
                          r % (size_t)fdims[1], r / (size_t)fdims[1], (double)src[i], sf_voxel_type_name(type),
                          slope != 1 || inter != 0 ? " with that slope and intercept" : "");
    }
    }
    return 0;
}

/* All of buf[0..n) through deflate at level into f (gzip wrapper). */
static int gzip_to(FILE *f, const unsigned char *buf, size_t n, int level)
{
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    unsigned char out[65536];
    if (deflateInit2(&zs, level, Z_DEFLATED, 31, 9, Z_DEFAULT_STRATEGY) != Z_OK)
        return -1;
    size_t done = 0;
    int rc = Z_OK, ok = 1;
    while (ok && rc != Z_STREAM_END) {
        if (zs.avail_in == 0 && done < n) {
            size_t chunk = n - done > (1u << 30) ? (1u << 30) : n - done;
            zs.next_in = (unsigned char *)(uintptr_t)(buf + done);
            zs.avail_in = (uInt)chunk;
            done += chunk;
        }
        zs.next_out = out;
        zs.avail_out = sizeof out;
        rc = deflate(&zs, done == n ? Z_FINISH : Z_NO_FLUSH);
        if (rc == Z_STREAM_ERROR)
            ok = 0;
        size_t have = sizeof out - zs.avail_out;
        if (ok && have && fwrite(out, 1, have, f) != have)
            ok = 0;
    }
    deflateEnd(&zs);
    return ok ? 0 : -1;
}

int sf_write_bytes(const char *path, const void *buf, size_t n, int level, sf_err *err)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    int ok = level ? gzip_to(f, buf, n, level) == 0 : fwrite(buf, 1, n, f) == n;
    if (fclose(f) || !ok) {
        remove(path);
        return sf_err_set(err, "%s: write error: %s", path, errno ? strerror(errno) : "zlib");
    }
    return 0;
}

/* The shortest %g form that reads back as x (3.2, not 3.2000000000000002). */
static void shortest(char *buf, size_t cap, double x)
{
    for (int p = 1; p <= 17; p++) {
        snprintf(buf, cap, "%.*g", p, x);
        if (strtod(buf, NULL) == x)
            return;
    }
}

int sf_volume_write_nrrd_opts(const char *path, const sf_volume *v, const sf_write_opts *o, sf_err *err)
{
    static const char *const nrrd_type[] = {"uchar", "ushort", "short", "float"};
    size_t n = (size_t)v->dims[0] * (size_t)v->dims[1] * (size_t)v->dims[2], ts = sf_voxel_size(o->type);
    unsigned char *bytes = malloc(n * ts + 1);
    if (!bytes)
        return sf_err_set(err, "%s: out of memory for %zu voxels", path, n);
    if (sf_store_values(path, v->data, n, v->dims, o->type, 1, 0, 0, bytes, err)) {
        free(bytes);
        return -1;
    }
    FILE *f = fopen(path, "wb");
    if (!f) {
        free(bytes);
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    }
    int level = o->gzip_level < 0 ? 0 : o->gzip_level;
    char sp[3][32];
    for (int a = 0; a < 3; a++)
        shortest(sp[a], sizeof sp[a], v->spacing[a]);
    fprintf(f, "NRRD0004\n# written by semiframe\ntype: %s\ndimension: 3\nsizes: %d %d %d\n"
               "spacings: %s %s %s\n%sencoding: %s\n\n",
            nrrd_type[o->type], v->dims[0], v->dims[1], v->dims[2], sp[0], sp[1], sp[2],
            ts > 1 ? "endian: little\n" : "", level ? "gzip" : "raw");
    int ok = level ? gzip_to(f, bytes, n * ts, level) == 0 : fwrite(bytes, 1, n * ts, f) == n * ts;
    free(bytes);
    if (fclose(f) || !ok) {
        remove(path);
        return sf_err_set(err, "%s: write error: %s", path, errno ? strerror(errno) : "zlib");
    }
    return 0;
}
