/* deflate_buf.h — one-shot zlib/gzip compression for the test and seed generators
 * (tests/test_volume.c, tests/fuzz/gen_seeds.c) that write compressed volume files.
 * Header-only: the tests link nothing else of their own. */
#ifndef SF_TEST_DEFLATE_BUF_H
#define SF_TEST_DEFLATE_BUF_H

#include <stddef.h>
#include <string.h>
#include <zlib.h>

/* n bytes of in compressed into out (cap bytes), level 9: gzip wrapper (16+15, NRRD's
 * encoding=gzip) when gzip is set, else zlib (15, MetaImage's CompressedData). Returns
 * the compressed size, 0 if it did not fit or zlib failed. */
static inline size_t deflate_buf(const unsigned char *in, size_t n, unsigned char *out, size_t cap, int gzip)
{
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    if (deflateInit2(&zs, 9, Z_DEFLATED, gzip ? 31 : 15, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        return 0;
    zs.next_in = (unsigned char *)in;
    zs.avail_in = (uInt)n;
    zs.next_out = out;
    zs.avail_out = (uInt)cap;
    int rc = deflate(&zs, Z_FINISH);
    size_t got = cap - zs.avail_out;
    deflateEnd(&zs);
    return rc == Z_STREAM_END ? got : 0;
}

#endif
