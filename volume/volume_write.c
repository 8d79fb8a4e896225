/* volume_write.c — writing a volume as NRRD (float32, little-endian, raw or gzip),
 * so synthetic volumes can become files for the tools that only read files (the
 * per-rank box reader, other programs) and so the readers have a second writer to
 * round-trip against.
 */
#include "sf_volume.h"

#include <errno.h>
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
