/* test_volume_png.c — the PNG writer through libpng, read back with libpng.
 *
 * 8-bit RGB, 16-bit RGB and RGBA, and grey images with every sample value written
 * and read back equal (a one-sample change must be reported); rows in the right
 * order; and the error paths: impossible sizes, an unwritable path, a file that is
 * not a PNG and a truncated PNG (libpng's longjmp must come back as one line).
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_check.h"
#include "sf_png.h"

static unsigned long long rng = 0x9E3779B97F4A7C15ULL;
static uint32_t next(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (uint32_t)(rng >> 16);
}

/* Count the samples of a read-back image that differ from want. */
static long diff_count(const void *got, const void *want, size_t n, int depth)
{
    long d = 0;
    for (size_t i = 0; i < n; i++)
        d += depth == 8 ? ((const uint8_t *)got)[i] != ((const uint8_t *)want)[i]
                        : ((const uint16_t *)got)[i] != ((const uint16_t *)want)[i];
    return d;
}

/* Random samples written to path and read back: a flipped, shifted or byte-swapped
 * image cannot pass. */
static void test_roundtrip(const char *path)
{
    struct {
        int w, h, ch, depth;
    } cases[] = {{37, 23, 3, 8}, {37, 23, 3, 16}, {19, 41, 4, 16}, {256, 256, 1, 16}, {5, 3, 4, 8},
                 {1, 1, 3, 8}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        int w = cases[c].w, h = cases[c].h, ch = cases[c].ch, depth = cases[c].depth;
        size_t n = (size_t)w * h * ch;
        void *px = malloc(n * (size_t)(depth / 8));
        for (size_t i = 0; i < n; i++) {
            /* The 256x256 grey image holds every 16-bit value once. */
            uint32_t v = cases[c].w == 256 ? (uint32_t)i : next();
            if (depth == 8)
                ((uint8_t *)px)[i] = (uint8_t)v;
            else
                ((uint16_t *)px)[i] = (uint16_t)v;
        }
        /* Random samples: a flipped, shifted or byte-swapped image cannot pass. */
        sf_err e = {""};
        int rc = sf_png_write(path, w, h, ch, depth, px, &e);
        int gw = 0, gh = 0, gch = 0, gd = 0;
        void *got = NULL;
        if (!rc)
            rc = sf_png_read(path, &gw, &gh, &gch, &gd, &got, &e);
        if (rc) {
            check(0, "png_roundtrip", "%dx%d %d-channel %d-bit: %s", w, h, ch, depth, e.msg);
            free(px);
            continue;
        }
        long d = gw == w && gh == h && gch == ch && gd == depth ? diff_count(got, px, n, depth) : -1;
        check(d == 0, "png_roundtrip", "%dx%d, %d channels, %d-bit: written and read back with libpng, "
              "%ld samples differ", w, h, ch, depth, d);
        /* Wrong variant: one sample changed in the expectation must be seen. */
        if (depth == 8)
            ((uint8_t *)px)[n / 2] ^= 1;
        else
            ((uint16_t *)px)[n / 2] ^= 0x100;
        long dw = diff_count(got, px, n, depth);
        check(dw == 1, "png_roundtrip_wrong_variant", "one changed sample reported (%ld)", dw);
        free(got);
        free(px);
    }
}

/* The wrappers write what they say. */
static void test_wrappers(const char *path)
{
    uint8_t rgb8[6] = {1, 2, 3, 250, 251, 252};
    uint16_t rgb16[6] = {0, 1, 65535, 256, 257, 4095}, rgba16[8] = {9, 8, 7, 65535, 1, 2, 3, 0};
    int ok = 1;
    void *got;
    int gw, gh, gch, gd;
    sf_err e = {""};
    ok &= !sf_png_write_rgb8(path, 2, 1, rgb8, &e) && !sf_png_read(path, &gw, &gh, &gch, &gd, &got, &e) &&
          gch == 3 && gd == 8 && !memcmp(got, rgb8, 6);
    if (ok)
        free(got);
    ok &= !sf_png_write_rgb16(path, 1, 2, rgb16, &e) && !sf_png_read(path, &gw, &gh, &gch, &gd, &got, &e) &&
          gch == 3 && gd == 16 && gh == 2 && !memcmp(got, rgb16, 12);
    if (ok)
        free(got);
    ok &= !sf_png_write_rgba16(path, 2, 1, rgba16, &e) &&
          !sf_png_read(path, &gw, &gh, &gch, &gd, &got, &e) && gch == 4 && gd == 16 && !memcmp(got, rgba16, 16);
    if (ok)
        free(got);
    check(ok, "png_wrappers", "rgb8, rgb16, rgba16 wrappers round-trip (%s)", e.msg);
}

/* Errors: one line naming the file (under dir). */
static void test_write_errors(const char *dir)
{
    struct {
        const char *what, *file, *keyword;
        int w, h, ch, depth;
    } bad[] = {
        {"zero width", "z.png", "out of range", 0, 4, 3, 8},
        {"huge height", "h.png", "out of range", 4, 70000, 3, 8},
        {"2 channels", "c.png", "channels", 4, 4, 2, 8},
        {"12-bit", "d.png", "bit depth", 4, 4, 3, 12},
        {"missing directory", "no/such/dir/x.png", "cannot create", 4, 4, 3, 8},
    };
    int nbad = 0, nb = (int)(sizeof bad / sizeof bad[0]);
    uint8_t small[4 * 4 * 3] = {0};
    for (int i = 0; i < nb; i++) {
        char p[256];
        snprintf(p, sizeof p, "%s/%s", dir, bad[i].file);
        sf_err be = {""};
        int rc = sf_png_write(p, bad[i].w, bad[i].h, bad[i].ch, bad[i].depth, small, &be);
        if (rc == -1 && strstr(be.msg, bad[i].file) && strstr(be.msg, bad[i].keyword) && !strchr(be.msg, '\n'))
            nbad++;
        else
            check(0, "png_write_errors", "%s: rc %d '%s'", bad[i].what, rc, be.msg);
    }
    check(nbad == nb, "png_write_errors", "%d bad writes fail with one line naming the file", nbad);
}

/* Reading: not a PNG, and a PNG cut in half (libpng longjmps from inside). */
static void test_read_errors(const char *dir)
{
    char np[256], tp[256];
    snprintf(np, sizeof np, "%s/not.png", dir);
    FILE *f = fopen(np, "wb");
    fputs("definitely not a png file", f);
    fclose(f);
    uint16_t big[64 * 64 * 3];
    for (size_t i = 0; i < sizeof big / sizeof big[0]; i++)
        big[i] = (uint16_t)next();
    snprintf(tp, sizeof tp, "%s/cut.png", dir);
    sf_err e = {""};
    sf_png_write_rgb16(tp, 64, 64, big, &e);
    f = fopen(tp, "rb");
    unsigned char buf[40000];
    size_t len = fread(buf, 1, sizeof buf, f);
    fclose(f);
    f = fopen(tp, "wb");
    fwrite(buf, 1, len / 2, f);
    fclose(f);
    sf_err e1 = {""}, e2 = {""};
    void *g1 = NULL, *g2 = NULL;
    int gw, gh, gch, gd;
    int r1 = sf_png_read(np, &gw, &gh, &gch, &gd, &g1, &e1);
    int r2 = sf_png_read(tp, &gw, &gh, &gch, &gd, &g2, &e2);
    check(r1 == -1 && strstr(e1.msg, "not.png") && strstr(e1.msg, "not a PNG"), "png_read_not_png", "%s",
          e1.msg);
    check(r2 == -1 && strstr(e2.msg, "cut.png") && !strchr(e2.msg, '\n') && g2 == NULL,
          "png_read_truncated", "a PNG cut to %zu of %zu bytes: %s", len / 2, len, e2.msg);
}

int main(void)
{
    char dir[] = "build/tests/tmp-png-XXXXXX";
    if (!mkdtemp(dir)) {
        check(0, "png_tmpdir", "cannot make %s", dir);
        return check_exit();
    }
    char path[256];
    snprintf(path, sizeof path, "%s/img.png", dir);
    test_roundtrip(path);
    test_wrappers(path);
    test_write_errors(dir);
    test_read_errors(dir);

    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0)
        fprintf(stderr, "test_volume_png: could not remove %s\n", dir);
    return check_exit();
}
