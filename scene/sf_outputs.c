/* sf_outputs.c — the files of a scene's run (see sf_outputs.h). */
#include "sf_outputs.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_file.h"
#include "sf_metrics.h"
#include "sf_png.h"
#include "sf_tree.h"

/* mkdir -p of the directory part of path. */
static int make_parent(const char *path, sf_err *err)
{
    char dir[4096];
    if (snprintf(dir, sizeof dir, "%s", path) >= (int)sizeof dir)
        return sf_err_set(err, "%.100s...: path too long", path);
    char *sl = strrchr(dir, '/');
    if (!sl || sl == dir)
        return 0;
    *sl = 0;
    return sf_mkdir_p(dir, err);
}

void sf_out_block_path(char *buf, size_t len, const char *dir, int block)
{
    snprintf(buf, len, "%s/semiframes/block_%04d.sfs", dir, block);
}

int sf_out_stream(const char *path, const sf_frame *f, sf_err *err)
{
    if (make_parent(path, err))
        return -1;
    return sf_stream_write(path, f, err);
}

int sf_out_blocks(const char *dir, const sf_frame *q, int nblocks, sf_err *err)
{
    char p[4300];
    for (int b = 0; b < nblocks; b++) {
        sf_out_block_path(p, sizeof p, dir, b);
        if (sf_out_stream(p, &q[b], err))
            return -1;
    }
    return 0;
}

int sf_out_display(const char *png_path, const sf_frame *root, const double bg[3], int round, sf_frame *disp,
                   sf_err *err)
{
    sf_frame d = {0};
    int sat = 0;
    if (sf_frame_background(root, bg, round, &d, &sat, err))
        return -1;
    unsigned char *rgb = malloc(sf_frame_pixels(&d) * 3);
    int rc = -1;
    if (!rgb) {
        sf_err_set(err, "%s: out of memory", png_path);
    } else if (!make_parent(png_path, err)) {
        sf_frame_rgb8(&d, rgb);
        rc = sf_png_write_rgb8(png_path, d.width, d.height, rgb, err);
    }
    free(rgb);
    if (disp && !rc)
        *disp = d;
    else
        sf_frame_free(&d);
    return rc;
}

int sf_out_tree_txt(const char *dir, const char *program, const sf_tree_desc *t, sf_err *err)
{
    const sf_kd *kd = t->kd;
    const sf_scene *sc = t->sc;
    char path[4400];
    snprintf(path, sizeof path, "%s/tree.txt", dir);
    if (make_parent(path, err))
        return -1;
    FILE *fp = fopen(path, "w");
    if (!fp)
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    fprintf(fp, "# tree.txt — written by semiframe %s for scene %s\n", program, sc->name);
    fprintf(fp, "grid %dx%dx%d\nkeep ", sc->grid[0], sc->grid[1], sc->grid[2]);
    for (int b = 0; b < t->nblocks; b++)
        fputc(t->keep[b] ? '1' : '0', fp);
    fprintf(fp, "\nmode %s\nW %d\nround %d\nleaves %d\nchips %d\ndepth %d\n", t->mode == SF_MODE_Z ? "z" : "volume",
            sc->w, sc->round, kd->nleaves, kd->nchips, kd->depth);
    fprintf(fp, "view_dir %.17g %.17g %.17g\n", t->view_dir[0], t->view_dir[1], t->view_dir[2]);
    fprintf(fp, "persp_en %d\nview_sign %d%d%d\nnode_front ", t->persp_en, t->view_sign[0], t->view_sign[1],
            t->view_sign[2]);
    for (int c = 0; c < kd->nchips; c++)
        fputc('0' + t->front[c], fp);
    fputc('\n', fp);
    for (int i = 0; i < kd->nleaves; i++) {
        int b = kd->node[kd->leaf_node[i]].block;
        fprintf(fp, "leaf %d block %d semiframes/block_%04d.sfs\n", i, b, b);
    }
    if (fclose(fp))
        return sf_err_set(err, "%s: write failed", path);
    return 0;
}
