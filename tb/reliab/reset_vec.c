/* reset_vec.c — input and expected-output vectors for tb/reliab/reset_tb.v, the
 * Icarus bench of a reset in the middle of a frame (docs/reliability.md).
 *
 * Usage: reset_vec W WIDTH HEIGHT FRAMES SEED OUTDIR
 * Writes $readmemh files, one word a line, frame after frame in raster order:
 *   a.hex, b.hex  the two input streams' pixels (4*W bits, lane 0 = R lowest);
 *   exp.hex       what the chip must emit for each pair (sf_chip_pixel);
 *   cfg.hex       per frame {zmode, b_front} (2 bits), which the bench puts into the
 *                 SOF beats' tuser.
 * Frames are random valid semiframes (sf_randframe) in the mode of their frame;
 * the configuration varies frame to frame so that a chip that kept the interrupted
 * frame's configuration after reset would be caught. The bench, not this program,
 * decides which expected beats are skipped by the reset.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_arith.h"
#include "sf_frame.h"
#include "sf_randframe.h"

/* One pixel as one hex word, lane 3 (A) first down to lane 0 (R): the tdata
 * packing. W is a multiple of 4 here, so every nibble lies in one lane. */
static void put_word(FILE *fp, const uint32_t px[SF_LANES], int w)
{
    for (int i = w - 1; i >= 0; i--) { /* 4*w bits = w nibbles */
        int bit = 4 * i;
        fputc("0123456789abcdef"[(px[bit / w] >> (bit % w)) & 0xfu], fp);
    }
    fputc('\n', fp);
}

static FILE *open_out(const char *dir, const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "w");
    if (!fp)
        fprintf(stderr, "%s: cannot create\n", path);
    return fp;
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--help") == 0) {
        printf("usage: reset_vec W WIDTH HEIGHT FRAMES SEED OUTDIR\n"
               "writes a.hex b.hex exp.hex cfg.hex for tb/reliab/reset_tb.v\n");
        return 0;
    }
    if (argc != 7) {
        fprintf(stderr, "usage: reset_vec W WIDTH HEIGHT FRAMES SEED OUTDIR (see --help)\n");
        return 2;
    }
    int w = atoi(argv[1]), width = atoi(argv[2]), height = atoi(argv[3]), frames = atoi(argv[4]);
    uint64_t seed = strtoull(argv[5], NULL, 0);
    if (w < SF_W_MIN || w > SF_W_MAX || w % 4 != 0 || width < 1 || height < 1 || frames < 1) {
        fprintf(stderr, "reset_vec: W=%s must be 8..24 and a multiple of 4; sizes and frames >= 1\n", argv[1]);
        return 2;
    }
    FILE *fa = open_out(argv[6], "a.hex"), *fb = open_out(argv[6], "b.hex");
    FILE *fe = open_out(argv[6], "exp.hex"), *fc = open_out(argv[6], "cfg.hex");
    if (!fa || !fb || !fe || !fc)
        return 1;
    sf_chip_cfg cfg = {w, 1};
    for (int fr = 0; fr < frames; fr++) {
        /* Frame 3 (0-based) is Z mode; the front bit alternates in a pattern that
         * differs from the interrupted frame's in the frame after it. */
        sf_mode mode = (fr % 4 == 3) ? SF_MODE_Z : SF_MODE_VOLUME;
        int b_front = (fr % 3 == 1);
        sf_frame a, b;
        sf_err err;
        if (sf_frame_random(&a, width, height, w, mode, seed + 2u * (uint64_t)fr, 0, &err) ||
            sf_frame_random(&b, width, height, w, mode, seed + 2u * (uint64_t)fr + 1u, 1, &err)) {
            fprintf(stderr, "reset_vec: %s\n", err.msg);
            return 1;
        }
        fprintf(fc, "%x\n", (mode == SF_MODE_Z ? 2 : 0) | b_front);
        for (size_t i = 0; i < sf_frame_pixels(&a); i++) {
            uint32_t out[SF_LANES];
            int sat = 0;
            sf_chip_pixel(a.px + i * SF_LANES, b.px + i * SF_LANES, b_front, mode, cfg, out, &sat);
            put_word(fa, a.px + i * SF_LANES, w);
            put_word(fb, b.px + i * SF_LANES, w);
            put_word(fe, out, w);
        }
        sf_frame_free(&a);
        sf_frame_free(&b);
    }
    int bad = (fclose(fa) != 0) | (fclose(fb) != 0) | (fclose(fe) != 0) | (fclose(fc) != 0);
    if (bad) {
        fprintf(stderr, "%s: write failed\n", argv[6]);
        return 1;
    }
    return 0;
}
