/* sim.c — `semiframe sim`: one scene end to end (what `make sim` runs; docs/sim.md).
 *
 * render and cull (sf_pipeline) ─ the block semiframes ─ C model of the culled tree ─
 * the Verilator tree of exactly the kept blocks (sf_rtl) ─ every root pixel against the
 * model ─ background ─ PNG, root stream, report.json (sf_report), a summary. Exits 1 on
 * any mismatch.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_clock.h"
#include "sf_contact.h"
#include "sf_metrics.h"
#include "sf_opt.h"
#include "sf_outputs.h"
#include "sf_pipeline.h"
#include "sf_report.h"
#include "sf_rtl.h"
#include "sf_warn.h"
#include "sf_waves.h"

typedef struct sim_opts {
    int use_default, no_cull, model_only, stalls, waves, vcd, progress, quiet;
    sf_opt_list sets;
    const char *out_dir, *root_inputs, *window_s;
    long seed, fault_pixel;
} sim_opts;

static sim_opts o = {.seed = 1, .fault_pixel = -1};

static const sf_opt opts[] = {
    {"default", 0, SF_OPT_FLAG, &o.use_default, NULL, "the built-in scene (no file needed)", 0, 0, NULL},
    {"set", 0, SF_OPT_LIST, &o.sets, "S.K=V", "override a scene key, e.g. --set image.width=64 (repeatable)", 0, 0,
     NULL},
    {"out", 'o', SF_OPT_STR, &o.out_dir, "DIR", "output directory (default sim/out/<scene> under the current one)",
     0, 0, NULL},
    {"no-cull", 0, SF_OPT_FLAG, &o.no_cull, NULL, "model every block, empty or not (the full tree)", 0, 0, NULL},
    {"model-only", 0, SF_OPT_FLAG, &o.model_only, NULL, "skip the RTL: C model and reference only", 0, 0, NULL},
    {"stalls", 0, SF_OPT_FLAG, &o.stalls, NULL, "random leaf gaps and root backpressure in the harness", 0, 0, NULL},
    {"seed", 0, SF_OPT_LONG, &o.seed, "N", "harness random seed (with --stalls)", 0, 4294967295.0, NULL},
    {"waves", 0, SF_OPT_FLAG, &o.waves, NULL,
     "dump the waves of --window to OUT/waves.fst and write the GTKWave save file\n"
     "OUT/waves.gtkw (and sim/<scene>.gtkw without --out)", 0, 0, NULL},
    {"vcd", 0, SF_OPT_FLAG, &o.vcd, NULL, "with --waves: VCD (OUT/waves.vcd) instead of FST", 0, 0, NULL},
    {"window", 0, SF_OPT_STR, &o.window_s, "X0,Y0,X1,Y1",
     "pixel window for --waves (half-open; default: where the tree is busy, the first\n"
     "row with at least half as many non-empty pixels as the busiest, to the end of the next)",
     0, 0, NULL},
    {"root-inputs", 0, SF_OPT_STR, &o.root_inputs, "DIR",
     "write the root chip's two input streams to DIR/a.sfs, DIR/b.sfs and DIR/root.txt\n"
     "(the scene's beats for one chip's test vectors)", 0, 0, NULL},
    {"inject-fault", 0, SF_OPT_LONG, &o.fault_pixel, "P",
     "flip one bit of the C model's root pixel P before comparing\n(shows the check can fail: mismatches 1, exit 1)",
     0, 1e12, NULL},
    {"progress", 0, SF_OPT_FLAG, &o.progress, NULL, "progress lines on stderr even when it is not a terminal", 0, 0,
     NULL},
    {"quiet", 'q', SF_OPT_FLAG, &o.quiet, NULL, "no summary", 0, 0, NULL},
    {0},
};

static const sf_cmd cmd = {
    "sim", "SCENE.ini | --default [options]",
    "Render a scene, run its semiframes through the Verilator chip tree of exactly the\n"
    "blocks it needs, compare every root pixel with the C model, write the image and\n"
    "report.json. Exit status 1 on any mismatch or failed check, 2 on bad usage.\n",
    opts, 0, 1,
    "Writes OUT/image.png, contact.png (the root beside every leaf), root.sfs,\n"
    "model_root.sfs, semiframes/block_NNNN.sfs,\n"
    "harness.json and report.json (docs/sim.md).\n", NULL};

/* The pixel window of the wave dump: --window, or window[0] = -1 for the default (chosen
 * from the model's root, sf_waves_default_window). */
static int pick_window(const sf_scene *sc, int window[4])
{
    if (!o.window_s) {
        window[0] = window[1] = window[2] = window[3] = -1;
        return 0;
    }
    char tail;
    if (sscanf(o.window_s, "%d,%d,%d,%d%c", &window[0], &window[1], &window[2], &window[3], &tail) != 4 ||
        window[0] < 0 || window[1] < 0 || window[2] <= window[0] || window[3] <= window[1])
        return sf_opt_usage_error(&cmd, "--window '%s': expected X0,Y0,X1,Y1 with X0<X1, Y0<Y1", o.window_s);
    if (window[2] > sc->width || window[3] > sc->height)
        return sf_opt_usage_error(&cmd, "--window %s: outside the %dx%d image", o.window_s, sc->width, sc->height);
    return 0;
}

static int write_root_inputs(const sf_pipeline *r, const sf_frame *model, sf_err *err)
{
    sf_frame side[2];
    if (sf_pipeline_root_inputs(r, model, side, err))
        return -1;
    char p[4400];
    int rc = -1;
    snprintf(p, sizeof p, "%.4000s/a.sfs", o.root_inputs);
    if (sf_out_stream(p, &side[0], err))
        goto out;
    snprintf(p, sizeof p, "%.4000s/b.sfs", o.root_inputs);
    if (sf_out_stream(p, &side[1], err))
        goto out;
    snprintf(p, sizeof p, "%.4000s/root.txt", o.root_inputs);
    FILE *fp = fopen(p, "w");
    if (!fp) {
        sf_err_set(err, "%s: cannot create", p);
        goto out;
    }
    const sf_kd_node *root = &r->kd.node[r->kd.chip_node[0]];
    fprintf(fp, "scene %s\nwidth %d\nheight %d\nW %d\nround %d\nmode %s\nb_front %d\naxis %c\n", r->sc.name,
            r->sc.width, r->sc.height, r->cfg.w, r->cfg.round, r->mode == SF_MODE_Z ? "z" : "volume", r->front[0],
            "xyz"[root->axis]);
    rc = fclose(fp) ? sf_err_set(err, "%s: write failed", p) : 0;
out:
    sf_frame_free(&side[0]);
    sf_frame_free(&side[1]);
    return rc;
}

/* The save file to open: sim/<scene>.gtkw without --out, else OUT/waves.gtkw. */
static const char *gtkw_path(const char *scene, const char *out)
{
    static char p[4400];
    if (o.out_dir)
        snprintf(p, sizeof p, "%.4000s/waves.gtkw", out);
    else
        snprintf(p, sizeof p, "sim/%.64s.gtkw", scene);
    return p;
}

/* The RTL part: leaves through the tree, root stream back, compared with the model. */
static int run_rtl(const sf_pipeline *r, const char *out, int window[4], sf_frame *model,
                   sf_rtl_result *rr, sf_sim_report *rep, sf_frame *rtl, sf_err *err)
{
    const sf_kd *kd = &r->kd;
    char **paths = calloc((size_t)kd->nleaves, sizeof *paths);
    char trace[4400], root_path[4400];
    int rc = -1;
    if (!paths)
        return sf_err_set(err, "%s: out of memory", r->sc.source);
    for (int i = 0; i < kd->nleaves && (paths[i] = malloc(4400)); i++)
        sf_out_block_path(paths[i], 4400, out, kd->node[kd->leaf_node[i]].block);
    snprintf(trace, sizeof trace, "%.4000s/waves.fst", out);
    snprintf(root_path, sizeof root_path, "%.4000s/root.sfs", out);
    if (window[0] < 0)
        sf_waves_default_window(model, window);
    sf_rtl_opts ro = {.stalls = o.stalls, .seed = (unsigned long)o.seed, .trace = o.waves ? trace : NULL,
                      .trace_first = (long)window[1] * r->sc.width + window[0],
                      .trace_last = (long)(window[3] - 1) * r->sc.width + (window[2] - 1),
                      .progress = o.progress};
    if (sf_rtl_run(r, &ro, paths, root_path, out, rr, err) || sf_stream_read(root_path, rtl, err))
        goto done;
    if (o.fault_pixel >= 0)
        model->px[(size_t)o.fault_pixel * SF_LANES] ^= 1u; /* a wrong expected value */
    double t0 = sf_now_ms();
    rep->mismatches = (long long)sf_metrics_mismatches(rtl, model, &rep->first_mismatch);
    rep->model_ms += sf_now_ms() - t0;
    if (o.waves) {
        if (sf_waves_write(r, rr, trace, o.vcd, window, out, o.out_dir ? NULL : gtkw_path(r->sc.name, out), err))
            goto done;
    }
    rc = 0;
done:
    for (int i = 0; i < kd->nleaves; i++)
        free(paths[i]);
    free(paths);
    return rc;
}

static int run(const sf_scene *sc, int window[4], const char *out)
{
    sf_err err = {{0}};
    sf_pipeline r;
    if (sf_pipeline_render(sc, !o.no_cull, o.progress, &r, &err))
        return sf_opt_fail(&cmd, &err);
    sf_warnings warn;
    sf_pipeline_warnings(&r, &warn);
    for (int i = 0; i < warn.n; i++)
        sf_opt_warn(&cmd, warn.msg[i]);
    sf_frame model = {0}, rtl = {0}, disp = {0};
    sf_rtl_result rr;
    char model_path[4400], root_path[4400], png[4400], rep_path[4400], sheet[4400];
    snprintf(model_path, sizeof model_path, "%.4000s/model_root.sfs", out);
    snprintf(root_path, sizeof root_path, "%.4000s/root.sfs", out);
    snprintf(png, sizeof png, "%.4000s/image.png", out);
    snprintf(rep_path, sizeof rep_path, "%.4000s/report.json", out);
    snprintf(sheet, sizeof sheet, "%.4000s/contact.png", out);
    sf_sim_report rep = {.run = &r, .stalls = o.stalls, .first_mismatch = -1, .image = png, .contact = sheet, .root_stream = root_path,
                         .report = rep_path};
    int rc = SF_EXIT_FAIL;
    double t0 = sf_now_ms();
    if (sf_out_blocks(out, r.q, r.full.nblocks, &err) || sf_pipeline_model(&r, &model, &rep.model_sat, &err) ||
        sf_out_stream(model_path, &model, &err) || (o.root_inputs && write_root_inputs(&r, &model, &err)))
        goto fail;
    rep.model_ms = sf_now_ms() - t0;
    const sf_frame *root = &model;
    if (!o.model_only) {
        if (run_rtl(&r, out, window, &model, &rr, &rep, &rtl, &err))
            goto fail;
        rep.rtl = &rr;
        root = &rtl;
    } else if (sf_out_stream(root_path, &model, &err)) {
        goto fail;
    }
    t0 = sf_now_ms();
    if (sf_out_display(png, root, sc->background, sc->round, &disp, &err) ||
        sf_contact_write(sheet, &r, root, &err) ||
        sf_pipeline_reference(&r, &disp, &rep.max_err_lsb, &rep.psnr_db, &err))
        goto fail;
    rep.reference_ms = sf_now_ms() - t0;
    if (sf_report_write(rep_path, &rep, &err))
        goto fail;
    if (!o.quiet)
        sf_report_summary(stdout, &rep);
    if (!o.quiet && o.waves)
        printf("  waves: pixels x %d..%d, y %d..%d; open them with: gtkwave %s\n", window[0], window[2] - 1,
               window[1], window[3] - 1, gtkw_path(sc->name, out));
    if (rep.mismatches > 0)
        fprintf(stderr, "semiframe sim: %lld root pixels differ from the C model (first at pixel %lld: x=%lld y=%lld)\n",
                rep.mismatches, rep.first_mismatch, rep.first_mismatch % sc->width, rep.first_mismatch / sc->width);
    rc = sf_report_ok(&rep) ? SF_EXIT_OK : SF_EXIT_FAIL;
    goto done;
fail:
    sf_opt_fail(&cmd, &err);
done:
    sf_frame_free(&model);
    sf_frame_free(&rtl);
    sf_frame_free(&disp);
    sf_pipeline_free(&r);
    return rc;
}

int main(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    if ((nargs == 1) == o.use_default)
        return sf_opt_usage_error(&cmd, "give one scene file or --default (--help for usage)");
    if ((o.vcd || o.window_s) && !o.waves)
        return sf_opt_usage_error(&cmd, "--vcd and --window go with --waves");
    if (o.waves && o.model_only)
        return sf_opt_usage_error(&cmd, "--waves needs the RTL (not --model-only)");
    o.progress = o.progress || isatty(2);
    sf_err err = {{0}};
    sf_scene sc;
    if (sf_scene_open(nargs ? args[0] : NULL, o.sets.v, o.sets.n, &sc, &err))
        return sf_opt_fail(&cmd, &err);
    int window[4];
    if ((rc = pick_window(&sc, window)) != 0)
        return rc;
    if (o.fault_pixel >= (long)sc.width * sc.height)
        return sf_opt_usage_error(&cmd, "--inject-fault %ld: outside the %dx%d image", o.fault_pixel, sc.width,
                                  sc.height);
    char out[4400];
    snprintf(out, sizeof out, "%s", o.out_dir ? o.out_dir : "");
    if (!o.out_dir)
        snprintf(out, sizeof out, "sim/out/%s", sc.name);
    return run(&sc, window, out);
}
