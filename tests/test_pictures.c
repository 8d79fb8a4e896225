/* test_pictures.c BIN_DIR — the pictures a user looks at, read back and checked pixel
 * by pixel:
 *   - `semiframe stream png` of a `stream gen` frame (volume and Z mode) equals the
 *     C model's background composite (sf_frame_background) in 8 bits, pixel for
 *     pixel; with another background it must differ;
 *   - the contact sheet (sf_contact_write) of a small scene holds the root image at
 *     its place unchanged, every leaf's picture scaled down by box filtering, and
 *     under each leaf its block id and box in the label font; a label for another
 *     block must not match.
 */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_check.h"
#include "sf_contact.h"
#include "sf_font.h"
#include "sf_metrics.h"
#include "sf_pipeline.h"
#include "sf_png.h"
#include "sf_run.h"
#include "sf_tree.h"

/* The 8-bit picture of a frame over bg, as the model says (malloc'ed). */
static uint8_t *model_rgb(const sf_frame *f, const double bg[3], int round)
{
    sf_frame d = {0};
    int sat = 0;
    sf_err err;
    if (sf_frame_background(f, bg, round, &d, &sat, &err))
        return NULL;
    uint8_t *rgb = malloc(sf_frame_pixels(&d) * 3);
    if (rgb)
        sf_frame_rgb8(&d, rgb);
    sf_frame_free(&d);
    return rgb;
}

static uint8_t *read_rgb8(const char *path, int *w, int *h)
{
    int ch, depth;
    void *px = NULL;
    sf_err err;
    if (sf_png_read(path, w, h, &ch, &depth, &px, &err) || ch != 3 || depth != 8) {
        free(px);
        return NULL;
    }
    return px;
}

static long differ(const uint8_t *a, const uint8_t *b, size_t n)
{
    long d = 0;
    for (size_t i = 0; i < n; i++)
        d += a[i] != b[i];
    return d;
}

static void stream_png(const char *bin, const char *dir, const char *mode)
{
    char exe[4200], sfs[4200], png[4200], out[512];
    snprintf(exe, sizeof exe, "%s/semiframe-stream", bin);
    snprintf(sfs, sizeof sfs, "%s/%s.sfs", dir, mode);
    snprintf(png, sizeof png, "%s/%s.png", dir, mode);
    char *gen[] = {exe, "gen", "--size", "37x23", "--mode", (char *)mode, "--seed", "7", "--out", sfs, NULL};
    char *pic[] = {exe, "png", sfs, "--background", "0.2,0.5,0.9", "--out", png, NULL};
    if (sf_run_cmd(gen, NULL, out, sizeof out) || sf_run_cmd(pic, NULL, out, sizeof out)) {
        check(0, "stream-png", "%s: stream gen / stream png failed", mode);
        return;
    }
    sf_frame f;
    sf_err err;
    int w, h;
    uint8_t *got = read_rgb8(png, &w, &h);
    if (sf_stream_read(sfs, &f, &err) || !got) {
        check(0, "stream-png", "%s: cannot read back %s or %s", mode, sfs, png);
        free(got);
        return;
    }
    double bg[3] = {0.2, 0.5, 0.9}, other[3] = {0.2, 0.5, 0.8};
    uint8_t *want = model_rgb(&f, bg, 1), *wrong = model_rgb(&f, other, 1);
    size_t n = (size_t)f.width * (size_t)f.height * 3;
    int same_size = w == f.width && h == f.height;
    long d = same_size && want ? differ(got, want, n) : -1, dw = same_size && wrong ? differ(got, wrong, n) : -1;
    check(d == 0, "stream-png-round-trip", "%s: %dx%d PNG of a stream gen frame, %ld of %zu samples differ from the "
          "model's background composite", mode, w, h, d, n);
    /* In Z mode only pixels that show the background change with it. */
    check(dw > 0, "stream-png-round-trip-canary", "%s: against another background %ld samples differ", mode, dw);
    free(got);
    free(want);
    free(wrong);
    sf_frame_free(&f);
}

/* Is pic (w x h), averaged over f x f squares with rounding, at (x, y) of the sheet? */
static int thumb_matches(const uint8_t *sheet, int sw, int x, int y, const uint8_t *pic, int w, int h, int f)
{
    if (y < 0)
        return 0;
    for (int ty = 0; ty < h / f; ty++)
        for (int tx = 0; tx < w / f; tx++)
            for (int c = 0; c < 3; c++) {
                unsigned sum = 0;
                for (int k = 0; k < f * f; k++)
                    sum += pic[((size_t)(ty * f + k / f) * (size_t)w + (size_t)(tx * f + k % f)) * 3 + (size_t)c];
                if (sheet[((size_t)(y + ty) * (size_t)sw + (size_t)(x + tx)) * 3 + (size_t)c] !=
                    (sum + (unsigned)(f * f) / 2) / (unsigned)(f * f))
                    return 0;
            }
    return 1;
}

/* The label font drawn on the sheet's paper colour at (x, y): equal to the sheet there? */
static long label_diff(const uint8_t *sheet, int sw, int sh, int x, int y, const char *text)
{
    int lw = (int)strlen(text) * SF_FONT_ADVANCE, lh = SF_FONT_ROWS;
    uint8_t *ref = malloc((size_t)lw * (size_t)lh * 3);
    if (!ref || x + lw > sw || y + lh > sh) {
        free(ref);
        return -1;
    }
    for (int j = 0; j < lh; j++) /* the paper under the label, taken from a corner */
        for (int i = 0; i < lw; i++)
            memcpy(ref + ((size_t)j * (size_t)lw + (size_t)i) * 3, sheet, 3);
    static const uint8_t ink[3] = {235, 235, 235};
    sf_font_draw(ref, lw, lh, 0, 0, text, ink, 1);
    long d = 0;
    for (int j = 0; j < lh; j++)
        d += differ(ref + (size_t)j * (size_t)lw * 3, sheet + ((size_t)(y + j) * (size_t)sw + (size_t)x) * 3,
                    (size_t)lw * 3);
    free(ref);
    return d;
}

static void contact(const char *dir)
{
    const char *sets[] = {"image.width=48", "image.height=40", "blocks.grid=2 2 1"};
    sf_scene sc;
    sf_pipeline r;
    sf_err err = {{0}};
    if (sf_scene_open(NULL, sets, 3, &sc, &err) || sf_pipeline_render(&sc, 0, 0, &r, &err)) {
        check(0, "contact-sheet", "%s", err.msg);
        return;
    }
    sf_frame root = {0};
    int sat = 0;
    char path[4200];
    snprintf(path, sizeof path, "%s/contact.png", dir);
    int sw = 0, sh = 0;
    uint8_t *sheet = NULL;
    if (sf_pipeline_model(&r, &root, &sat, &err) || sf_contact_write(path, &r, &root, &err) ||
        !(sheet = read_rgb8(path, &sw, &sh))) {
        check(0, "contact-sheet", "%s", err.msg);
        goto done;
    }
    /* the layout of sf_contact.c: a title line, the root at (8, 26), leaves to its right */
    int x0 = 8, y0 = 8 + SF_FONT_ROWS + 3 + 8, w = root.width, h = root.height;
    uint8_t *rgb = model_rgb(&root, sc.background, sc.round);
    long d = 0;
    for (int j = 0; rgb && j < h; j++)
        d += differ(rgb + (size_t)j * (size_t)w * 3, sheet + ((size_t)(y0 + j) * (size_t)sw + (size_t)x0) * 3,
                    (size_t)w * 3);
    free(rgb);
    check(rgb && d == 0, "contact-sheet-root", "%dx%d sheet: the %dx%d root at (%d,%d), %ld samples differ", sw, sh,
          w, h, x0, y0, d);
    /* every leaf: its thumbnail's mean equals the mean of its picture (box filtering
     * keeps it to rounding), and its two labels */
    int n = r.kd.nleaves, bad_px = 0, bad_label = 0, wrong_ok = 0;
    for (int i = 0; i < n; i++) {
        const sf_frame *q = &r.q[r.kd.node[r.kd.leaf_node[i]].block];
        char l1[64], l2[96], lx[64];
        snprintf(l1, sizeof l1, "block %d", q->block);
        snprintf(lx, sizeof lx, "block %d", q->block + 1);
        snprintf(l2, sizeof l2, "%d-%d %d-%d %d-%d", q->lo[0], q->hi[0], q->lo[1], q->hi[1], q->lo[2], q->hi[2]);
        /* find the label on the sheet: the first place right of the root where l1 matches */
        int found = 0;
        for (int y = y0; y < sh - SF_FONT_ROWS && !found; y++)
            for (int x = x0 + w; x < sw - 8 && !found; x++)
                if (label_diff(sheet, sw, sh, x, y, l1) == 0 &&
                    label_diff(sheet, sw, sh, x, y + SF_FONT_ROWS + 3, l2) == 0) {
                    found = 1;
                    wrong_ok += label_diff(sheet, sw, sh, x, y, lx) == 0;
                    /* the thumbnail sits right above the label: the picture box-filtered
                     * by some factor f (found by trying them) must be there exactly */
                    uint8_t *pic = model_rgb(q, sc.background, sc.round);
                    int ok = 0;
                    for (int f = 1; pic && f <= w && f <= h && !ok; f++)
                        ok = thumb_matches(sheet, sw, x, y - 3 - h / f, pic, w, h, f);
                    free(pic);
                    bad_px += !ok;
                }
        bad_label += !found;
    }
    check(bad_label == 0 && bad_px == 0, "contact-sheet-leaves", "%d leaves, each its picture scaled down with its "
          "block id and box under it (%d labels not found, %d thumbnails wrong)", n, bad_label, bad_px);
    check(wrong_ok == 0, "contact-sheet-labels-canary", "another block's id matched %d of the labels", wrong_ok);
done:
    free(sheet);
    sf_frame_free(&root);
    sf_pipeline_free(&r);
}

int main(int argc, char **argv)
{
    if (argc != 2) {
        fprintf(stderr, "usage: test_pictures BIN_DIR\n");
        return 2;
    }
    char dir[] = "build/tests/tmp-pictures-XXXXXX";
    if (!mkdtemp(dir)) {
        check(0, "pictures_tmpdir", "cannot make %s", dir);
        return check_exit();
    }
    stream_png(argv[1], dir, "volume");
    stream_png(argv[1], dir, "z");
    contact(dir);
    return check_exit();
}
