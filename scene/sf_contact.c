/* sf_contact.c — the contact sheet (see sf_contact.h).
 *
 * Layout: a title line; the root at full size on the left; the leaves on the right in
 * a grid of ceil(sqrt(n)) columns, each scaled down by the smallest integer factor
 * that makes the grid no taller than the root, with two label lines under it
 * ("block B", "x0-x1 y0-y1 z0-z1"). */
#include "sf_contact.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_font.h"
#include "sf_metrics.h"
#include "sf_png.h"
#include "sf_tree.h"

#define GAP 8
#define LINE (SF_FONT_ROWS + 3)
static const uint8_t PAPER[3] = {48, 48, 48}, INK[3] = {235, 235, 235};

/* The frame over the background as 8-bit RGB (malloc'ed), or NULL. */
static uint8_t *display(const sf_frame *f, const sf_scene *sc, sf_err *err)
{
    sf_frame d = {0};
    int sat = 0;
    if (sf_frame_background(f, sc->background, sc->round, &d, &sat, err))
        return NULL;
    uint8_t *rgb = malloc(sf_frame_pixels(&d) * 3);
    if (rgb)
        sf_frame_rgb8(&d, rgb);
    else
        sf_err_set(err, "contact sheet: out of memory");
    sf_frame_free(&d);
    return rgb;
}

/* Paste src (w x h) into dst (dw wide) at (x, y), averaged over f x f squares. */
static void paste(uint8_t *dst, int dw, int x, int y, const uint8_t *src, int w, int h, int f)
{
    for (int ty = 0; ty < h / f; ty++)
        for (int tx = 0; tx < w / f; tx++)
            for (int c = 0; c < 3; c++) {
                unsigned sum = 0;
                for (int dy = 0; dy < f; dy++)
                    for (int dx = 0; dx < f; dx++)
                        sum += src[((size_t)(ty * f + dy) * (size_t)w + (size_t)(tx * f + dx)) * 3 + (size_t)c];
                dst[((size_t)(y + ty) * (size_t)dw + (size_t)(x + tx)) * 3 + (size_t)c] =
                    (uint8_t)((sum + (unsigned)(f * f) / 2) / (unsigned)(f * f));
            }
}

int sf_contact_write(const char *path, const sf_pipeline *r, const sf_frame *root, sf_err *err)
{
    const sf_kd *kd = &r->kd;
    const sf_scene *sc = &r->sc;
    int w = root->width, h = root->height, n = kd->nleaves;
    int cols = 1;
    while (cols * cols < n)
        cols++;
    int rows = (n + cols - 1) / cols, f = 1;
    while (f < w && f < h && rows * (h / f + 2 * LINE + GAP) > h + 2 * LINE)
        f++;
    int tw = w / f > 1 ? w / f : 1, th = h / f > 1 ? h / f : 1;
    int cell = tw; /* wide enough for the longest label too */
    char text[160];
    for (int i = 0; i < n; i++) {
        const sf_frame *q = &r->q[kd->node[kd->leaf_node[i]].block];
        int len = snprintf(text, sizeof text, "%d-%d %d-%d %d-%d", q->lo[0], q->hi[0], q->lo[1], q->hi[1], q->lo[2],
                           q->hi[2]);
        if (len * SF_FONT_ADVANCE > cell)
            cell = len * SF_FONT_ADVANCE;
    }
    int sw = GAP + w + 2 * GAP + cols * (cell + GAP), sh = GAP + LINE + GAP;
    int grid_h = rows * (th + 2 * LINE + GAP);
    sh += (h + LINE > grid_h ? h + LINE : grid_h) + GAP;
    uint8_t *sheet = malloc((size_t)sw * (size_t)sh * 3), *rgb = NULL;
    if (!sheet)
        return sf_err_set(err, "%s: out of memory", path);
    for (size_t i = 0; i < (size_t)sw * (size_t)sh; i++)
        memcpy(sheet + i * 3, PAPER, 3);
    snprintf(text, sizeof text, "%.40s: root (%d leaves, %d chips, depth %d) and leaves (1/%d size)", sc->name, n,
             kd->nchips, kd->depth, f);
    sf_font_draw(sheet, sw, sh, GAP, GAP, text, INK, 1);
    int top = GAP + LINE + GAP, rc = -1;
    if (!(rgb = display(root, sc, err)))
        goto done;
    paste(sheet, sw, GAP, top, rgb, w, h, 1);
    free(rgb);
    sf_font_draw(sheet, sw, sh, GAP, top + h + 3, "root", INK, 1);
    for (int i = 0; i < n; i++) {
        const sf_kd_node *leaf = &kd->node[kd->leaf_node[i]];
        const sf_frame *q = &r->q[leaf->block];
        int x = GAP + w + 2 * GAP + (i % cols) * (cell + GAP), y = top + (i / cols) * (th + 2 * LINE + GAP);
        if (!(rgb = display(q, sc, err)))
            goto done;
        paste(sheet, sw, x, y, rgb, w, h, f);
        free(rgb);
        snprintf(text, sizeof text, "block %d", leaf->block);
        sf_font_draw(sheet, sw, sh, x, y + th + 3, text, INK, 1);
        snprintf(text, sizeof text, "%d-%d %d-%d %d-%d", q->lo[0], q->hi[0], q->lo[1], q->hi[1], q->lo[2], q->hi[2]);
        sf_font_draw(sheet, sw, sh, x, y + th + 3 + LINE, text, INK, 1);
    }
    rc = sf_png_write_rgb8(path, sw, sh, sheet, err);
done:
    free(sheet);
    return rc;
}
