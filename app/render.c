/* render.c — `semiframe render`: render a scene into per-block semiframe stream files,
 * the C model's composite, a PNG and tree.txt (docs/sim.md). The RTL is not involved
 * (that is `semiframe sim`): this is the renderer as a tool, what one ICE processor per
 * block would produce, plus the tree's image.
 */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "sf_opt.h"
#include "sf_outputs.h"
#include "sf_pipeline.h"
#include "sf_warn.h"

static struct {
    int use_default, no_cull, print_scene, print_default, print_keys, progress;
    sf_opt_list sets;
    const char *out_dir;
} o;

static const sf_opt opts[] = {
    {"default", 0, SF_OPT_FLAG, &o.use_default, NULL, "the built-in scene (a synthetic volume, no file needed)", 0, 0,
     NULL},
    {"set", 0, SF_OPT_LIST, &o.sets, "S.K=V", "override a scene key, e.g. --set image.width=64 (repeatable)", 0, 0,
     NULL},
    {"out", 'o', SF_OPT_STR, &o.out_dir, "DIR", "output directory (default sim/out/<scene> under the current one)",
     0, 0, NULL},
    {"no-cull", 0, SF_OPT_FLAG, &o.no_cull, NULL, "write and composite every block, empty or not", 0, 0, NULL},
    {"print-scene", 0, SF_OPT_FLAG, &o.print_scene, NULL,
     "print the scene (every key, INI, volume path absolute) and exit", 0, 0, NULL},
    {"print-default", 0, SF_OPT_FLAG, &o.print_default, NULL, "print the built-in scene's file text and exit", 0, 0,
     NULL},
    {"print-keys", 0, SF_OPT_FLAG, &o.print_keys, NULL, "print every scene key as a Markdown table and exit", 0, 0,
     NULL},
    {"progress", 0, SF_OPT_FLAG, &o.progress, NULL, "progress line on stderr even when it is not a terminal", 0, 0,
     NULL},
    {0},
};

static const sf_cmd cmd = {
    "render", "SCENE.ini | --default [options]",
    "Render a scene's blocks into semiframe stream files and composite them with the\n"
    "C model of the chip tree into a PNG.\n",
    opts, 0, 1,
    "Writes DIR/semiframes/block_NNNN.sfs (one per block, by block id), DIR/model_root.sfs,\n"
    "DIR/render.png and DIR/tree.txt (grid, keep-mask, front bits, leaf order).\n", NULL};

static int print_text(int keys, const sf_scene *sc)
{
    static char text[65536];
    sf_err err = {{0}};
    if (keys ? sf_scene_keys_markdown(text, sizeof text, &err) : sf_scene_format(sc, text, sizeof text, &err))
        return sf_opt_fail(&cmd, &err);
    fputs(text, stdout);
    return SF_EXIT_OK;
}

static int run(const sf_scene *sc, const char *out)
{
    sf_err err = {{0}};
    sf_pipeline r;
    if (sf_pipeline_render(sc, !o.no_cull, o.progress, &r, &err))
        return sf_opt_fail(&cmd, &err);
    sf_warnings warn;
    sf_pipeline_warnings(&r, &warn);
    for (int i = 0; i < warn.n; i++)
        sf_opt_warn(&cmd, warn.msg[i]);
    sf_frame root = {0};
    int sat = 0, rc = SF_EXIT_FAIL;
    char path[4400];
    snprintf(path, sizeof path, "%.4000s/model_root.sfs", out);
    if (sf_out_blocks(out, r.q, r.full.nblocks, &err) || sf_pipeline_model(&r, &root, &sat, &err) ||
        sf_out_stream(path, &root, &err))
        goto fail;
    snprintf(path, sizeof path, "%.4000s/render.png", out);
    if (sf_out_display(path, &root, sc->background, sc->round, NULL, &err) ||
        sf_out_tree_txt(out, cmd.name, &r.tree, &err))
        goto fail;
    printf("render %s: %d blocks (%d empty, %d modelled), %dx%d, %.0f ms; wrote %s/\n", sc->name, r.full.nblocks,
           r.nempty, r.kd.nleaves, sc->width, sc->height, r.render_ms, out);
    rc = SF_EXIT_OK;
    goto done;
fail:
    sf_opt_fail(&cmd, &err);
done:
    sf_frame_free(&root);
    sf_pipeline_free(&r);
    return rc;
}

int main(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    if (o.print_default) {
        fputs(sf_scene_default_text, stdout);
        return SF_EXIT_OK;
    }
    if (o.print_keys)
        return print_text(1, NULL);
    if ((nargs == 1) == o.use_default)
        return sf_opt_usage_error(&cmd, "give one scene file or --default (--help for usage)");
    sf_err err = {{0}};
    sf_scene sc;
    if (sf_scene_open(nargs ? args[0] : NULL, o.sets.v, o.sets.n, &sc, &err))
        return sf_opt_fail(&cmd, &err);
    if (o.print_scene)
        return print_text(0, &sc);
    o.progress = o.progress || isatty(2);
    char out[4400];
    if (o.out_dir)
        snprintf(out, sizeof out, "%s", o.out_dir);
    else
        snprintf(out, sizeof out, "sim/out/%s", sc.name);
    return run(&sc, out);
}
