/* gen_seeds.c — writes the seed corpus of the stream fuzz target.
 *
 * Usage: gen_seeds DIR — writes small valid stream files for each lane width class
 * (1, 2 and 3 bytes a lane), both modes, and a few near-misses (truncated, bad
 * magic, a lane above 2^W-1), so the fuzzer starts from inputs that reach every
 * branch of the decoder. The committed tests/fuzz/corpus/stream/ came from here;
 * `make fuzz-seeds` regenerates it. Seeds stay tiny: libFuzzer mutates small inputs
 * fastest.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_frame.h"

static int write_bytes(const char *dir, const char *name, const unsigned char *buf, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "wb");
    if (!fp || fwrite(buf, 1, n, fp) != n || fclose(fp) != 0) {
        fprintf(stderr, "%s: cannot write\n", path);
        return -1;
    }
    return 0;
}

/* One valid frame of the given shape with a deterministic pixel pattern that
 * respects C <= 1-T (volume) so the seeds are realistic semiframes. */
static int seed(const char *dir, const char *name, int width, int height, int w, sf_mode mode,
                int damage)
{
    sf_frame f;
    sf_err err;
    if (sf_frame_init(&f, width, height, w, mode, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return -1;
    }
    f.block = mode == SF_MODE_Z ? 3 : -1;
    for (int a = 0; a < 3; a++)
        f.hi[a] = 4 + a;
    uint32_t m = sf_max(w);
    for (size_t i = 0; i < sf_frame_pixels(&f); i++) {
        uint32_t *p = f.px + i * SF_LANES;
        uint32_t t = (uint32_t)((i * 2654435761u) % (m + 1u));
        p[3] = t;
        for (int c = 0; c < 3; c++)
            p[c] = (m - t) >> c;
    }
    size_t n = sf_stream_size(&f);
    unsigned char *buf = malloc(n);
    int rc = -1;
    if (buf && sf_stream_encode(&f, buf, n, &err) == 0) {
        if (damage == 1)
            n -= 1; /* truncated by one byte */
        else if (damage == 2)
            buf[0] = 'X'; /* bad magic */
        else if (damage == 3)
            buf[SF_STREAM_HEADER + 1] = 0xff; /* lane 0 high byte: above 2^12-1 */
        rc = write_bytes(dir, name, buf, n);
    }
    free(buf);
    sf_frame_free(&f);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc != 2 || strcmp(argv[1], "--help") == 0) {
        fprintf(argc == 2 ? stdout : stderr, "usage: gen_seeds DIR\nwrites the stream fuzz seed corpus into DIR\n");
        return argc == 2 ? 0 : 2;
    }
    const char *d = argv[1];
    int rc = 0;
    rc |= seed(d, "vol_w8_1x1.sfs", 1, 1, 8, SF_MODE_VOLUME, 0);
    rc |= seed(d, "vol_w12_3x2.sfs", 3, 2, 12, SF_MODE_VOLUME, 0);
    rc |= seed(d, "z_w16_2x2.sfs", 2, 2, 16, SF_MODE_Z, 0);
    rc |= seed(d, "vol_w24_2x1.sfs", 2, 1, 24, SF_MODE_VOLUME, 0);
    rc |= seed(d, "bad_truncated.sfs", 2, 2, 16, SF_MODE_VOLUME, 1);
    rc |= seed(d, "bad_magic.sfs", 1, 1, 8, SF_MODE_VOLUME, 2);
    rc |= seed(d, "bad_lane_w12.sfs", 1, 1, 12, SF_MODE_VOLUME, 3);
    return rc ? 1 : 0;
}
