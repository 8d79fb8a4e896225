/* render.c — `semiframe render`: render a scene into per-block semiframe
 * stream files, the C model's composite and a PNG (docs/sim.md).
 *
 * The RTL is not involved (that is `semiframe sim`); this is the renderer as a
 * tool: what one ICE processor per block would produce, plus the tree's image.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_file.h"
#include "sf_err.h"
#include "sf_frame.h"
#include "sf_png.h"
#include "sf_render.h"
#include "sf_scene.h"
#include "sf_pipeline.h"
#include "sf_metrics.h"
#include "sf_tree.h"

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: semiframe render SCENE.ini | --default [options]\n"
            "Render a scene's blocks into semiframe stream files and composite them with the\n"
            "C model of the chip tree into a PNG.\n"
            "\n"
            "  --default        the built-in scene (a synthetic volume, no file needed)\n"
            "  --set S.K=V      override a scene key, e.g. --set image.width=64 (repeatable)\n"
            "  --out DIR        output directory (default sim/out/<scene name>)\n"
            "  --no-cull        write and composite every block, empty or not\n"
            "  --print-scene    print the scene (every key, INI) and exit\n"
            "  --print-default  print the built-in scene's file text and exit\n"
            "  --progress       progress line on stderr even when it is not a terminal\n"
            "  --help           this text\n"
            "Writes DIR/semiframes/block_NNNN.sfs (one per block, by block id), DIR/model_root.sfs,\n"
            "DIR/render.png and DIR/tree.txt (grid, keep-mask, front bits, leaf order).\n");
}

int main(int argc, char **argv)
{
    const char *scene_path = NULL, *out_dir = NULL, *sets[64];
    int nsets = 0, use_default = 0, cull = 1, print_scene = 0, progress = 0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--print-default")) {
            fputs(sf_scene_default_text, stdout);
            return 0;
        } else if (!strcmp(a, "--default")) {
            use_default = 1;
        } else if (!strcmp(a, "--set") && v) {
            if (nsets >= 64) {
                fprintf(stderr, "render: --set: more than 64 overrides\n");
                return 2;
            }
            sets[nsets++] = v;
            i++;
        } else if (!strcmp(a, "--out") && v) {
            out_dir = v;
            i++;
        } else if (!strcmp(a, "--no-cull")) {
            cull = 0;
        } else if (!strcmp(a, "--print-scene")) {
            print_scene = 1;
        } else if (!strcmp(a, "--progress")) {
            progress = 1;
        } else if (a[0] == '-') {
            fprintf(stderr, "render: unknown option '%s' (or missing value; --help lists them)\n", a);
            return 2;
        } else if (!scene_path) {
            scene_path = a;
        } else {
            fprintf(stderr, "render: more than one scene ('%s' and '%s')\n", scene_path, a);
            return 2;
        }
    }
    if (!!scene_path == use_default) {
        fprintf(stderr, "render: give one scene file or --default (--help for usage)\n");
        return 2;
    }
    sf_err err = {{0}};
    sf_scene sc;
    if (use_default ? sf_scene_default(&sc, &err) : sf_scene_load(scene_path, &sc, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    for (int i = 0; i < nsets; i++)
        if (sf_scene_override(&sc, sets[i], &err)) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
    if (print_scene) {
        static char text[65536];
        if (sf_scene_format(&sc, text, sizeof text, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
        fputs(text, stdout);
        return 0;
    }
    progress = progress || isatty(2);

    char out[4096], dir[4200];
    snprintf(out, sizeof out, "%s", out_dir ? out_dir : "sim/out");
    if (!out_dir)
        snprintf(out, sizeof out, "sim/out/%s", sc.name);
    snprintf(dir, sizeof dir, "%s/semiframes", out);
    if (sf_mkdir_p(dir, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    sf_pipeline run;
    if (sf_pipeline_render(&sc, cull, progress, &run, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    int rc = 1;
    const sf_kd *kd = &run.kd;
    const sf_frame **leaves = calloc((size_t)run.full.nblocks, sizeof *leaves);
    sf_frame root = {0}, disp = {0};
    unsigned char *rgb = NULL;
    char path[4400];
    if (!leaves)
        goto oom;
    for (int b = 0; b < run.full.nblocks; b++) {
        snprintf(path, sizeof path, "%s/block_%04d.sfs", dir, b);
        if (sf_stream_write(path, &run.q[b], &err))
            goto fail;
    }
    sf_pipeline_leaves(&run, kd, leaves);
    int sat = 0;
    if (sf_tree_composite(kd, leaves, run.front, run.mode, run.cfg, &root, NULL, &sat, &err))
        goto fail;
    snprintf(path, sizeof path, "%s/model_root.sfs", out);
    if (sf_stream_write(path, &root, &err))
        goto fail;
    int dsat = 0;
    if (sf_frame_background(&root, sc.background, sc.round, &disp, &dsat, &err))
        goto fail;
    rgb = malloc(sf_frame_pixels(&disp) * 3);
    if (!rgb)
        goto oom;
    sf_frame_rgb8(&disp, rgb);
    snprintf(path, sizeof path, "%s/render.png", out);
    if (sf_png_write_rgb8(path, disp.width, disp.height, rgb, &err))
        goto fail;

    /* tree.txt: what the RTL tree for this scene needs to be told */
    snprintf(path, sizeof path, "%s/tree.txt", out);
    FILE *fp = fopen(path, "w");
    if (!fp) {
        sf_err_set(&err, "%s: cannot create: %s", path, strerror(errno));
        goto fail;
    }
    char keep_s[SF_KD_MAX_BLOCKS + 1];
    sf_pipeline_keep_string(&run, keep_s);
    fprintf(fp, "# tree.txt — written by semiframe render for scene %s\n", sc.name);
    fprintf(fp, "grid %dx%dx%d\nkeep %s\nmode %s\nW %d\nround %d\nleaves %d\nchips %d\ndepth %d\n", sc.grid[0],
            sc.grid[1], sc.grid[2], keep_s, run.mode == SF_MODE_Z ? "z" : "volume", sc.w, sc.round, kd->nleaves,
            kd->nchips, kd->depth);
    fprintf(fp, "persp_en %d\nview_sign %d%d%d\nnode_front ", run.persp_en, run.view_sign[0], run.view_sign[1],
            run.view_sign[2]);
    for (int c = 0; c < kd->nchips; c++)
        fputc('0' + run.front[c], fp);
    fputc('\n', fp);
    for (int i = 0; i < kd->nleaves; i++) {
        int b = kd->node[kd->leaf_node[i]].block;
        fprintf(fp, "leaf %d block %d semiframes/block_%04d.sfs\n", i, b, b);
    }
    if (fclose(fp)) {
        sf_err_set(&err, "%s: write failed", path);
        goto fail;
    }
    int nempty = 0;
    for (int b = 0; b < run.full.nblocks; b++)
        nempty += run.empty[b];
    printf("render %s: %d blocks (%d empty, %d modelled), %dx%d, %.0f ms; wrote %s/\n", sc.name, run.full.nblocks,
           nempty, kd->nleaves, sc.width, sc.height, run.render_ms, out);
    rc = 0;
    goto done;
oom:
    sf_err_set(&err, "render: out of memory");
fail:
    fprintf(stderr, "%s\n", err.msg);
done:
    free(rgb);
    free(leaves);
    sf_frame_free(&root);
    sf_frame_free(&disp);
    sf_pipeline_free(&run);
    return rc;
}
