/* sf_report.c — report.json and the summary of a sim run (see sf_report.h). */
#include "sf_report.h"

#include <errno.h>
#include <string.h>

#include "sf_json.h"

int sf_report_ok(const sf_sim_report *rep)
{
    const sf_rtl_result *rr = rep->rtl;
    if (!rr)
        return 1;
    return rep->mismatches == 0 && rr->harness_mismatches == 0 && rr->lost == 0 && rr->duplicated == 0 &&
           rr->extra == 0 && rr->flags_bad == 0 && !rr->stat_sync_err;
}

static void put_scene(sf_json *j, const sf_pipeline *r)
{
    const sf_scene *sc = &r->sc;
    const sf_kd *kd = &r->kd;
    sf_json_str(j, "scene", sc->name);
    sf_json_str(j, "source", sc->source);
    sf_json_int(j, "width", sc->width);
    sf_json_int(j, "height", sc->height);
    sf_json_int(j, "W", sc->w);
    sf_json_int(j, "round", sc->round);
    sf_json_str(j, "mode", r->mode == SF_MODE_Z ? "z" : "volume");
    sf_json_str(j, "projection", r->cam.perspective ? "perspective" : "parallel");
    sf_json_nums(j, "view_dir", r->tree.view_dir, 3);
    sf_json_ints(j, "view_sign", r->tree.view_sign, 3);
    char front[SF_KD_MAX_BLOCKS + 1], keep[SF_KD_MAX_BLOCKS + 1];
    for (int c = 0; c < kd->nchips; c++)
        front[c] = (char)('0' + r->front[c]);
    front[kd->nchips] = 0;
    sf_json_str(j, "chip_front", front);
    sf_json_ints(j, "grid", sc->grid, 3);
    sf_json_int(j, "blocks_total", r->full.nblocks);
    sf_json_int(j, "blocks_empty", r->nempty);
    sf_json_int(j, "blocks_modelled", kd->nleaves);
    sf_pipeline_keep_string(r, keep);
    sf_json_str(j, "keep_mask", keep);
    sf_json_int(j, "chips", kd->nchips);
    sf_json_int(j, "depth", kd->depth);
    sf_json_int(j, "pixels", (long long)sc->width * sc->height);
}

static void put_rtl(sf_json *j, const sf_sim_report *rep)
{
    const sf_rtl_result *rr = rep->rtl;
    if (!rr) {
        sf_json_null(j, "cycles");
        sf_json_null(j, "pixels_per_cycle");
        sf_json_null(j, "latency_cycles");
        sf_json_null(j, "mismatches");
        return;
    }
    sf_json_int(j, "cycles", rr->cycles);
    sf_json_num(j, "pixels_per_cycle", rr->pixels_per_cycle, 6);
    sf_json_int(j, "latency_cycles", rr->latency);
    sf_json_int(j, "mismatches", rep->mismatches);
    sf_json_int(j, "first_mismatch", rep->first_mismatch);
    sf_json_int(j, "harness_mismatches", rr->harness_mismatches);
    sf_json_int(j, "lost_beats", rr->lost);
    sf_json_int(j, "duplicated_beats", rr->duplicated);
    sf_json_int(j, "stat_sat", rr->stat_sat);
    sf_json_int(j, "stat_sync_err", rr->stat_sync_err);
    sf_json_bool(j, "stalls", rep->stalls);
    sf_json_str(j, "tree_key", rr->key);
    sf_json_bool(j, "build_cached", rr->build_cached);
}

int sf_report_write(const char *path, const sf_sim_report *rep, sf_err *err)
{
    const sf_pipeline *r = rep->run;
    const sf_rtl_result *rr = rep->rtl;
    FILE *fp = fopen(path, "w");
    if (!fp)
        return sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
    sf_json j;
    sf_json_begin(&j, fp);
    put_scene(&j, r);
    put_rtl(&j, rep);
    sf_json_int(&j, "model_sat", rep->model_sat);
    sf_json_num(&j, "load_ms", r->load_ms, 1);
    sf_json_num(&j, "render_ms", r->render_ms, 1);
    sf_json_num(&j, "quantize_ms", r->quant_ms, 1);
    sf_json_num(&j, "build_ms", rr ? rr->build_ms : 0, 1);
    sf_json_num(&j, "sim_ms", rr ? rr->sim_ms : 0, 1);
    sf_json_num(&j, "model_ms", rep->model_ms, 1);
    sf_json_num(&j, "reference_ms", rep->reference_ms, 1);
    sf_json_int(&j, "samples", r->stats.samples);
    sf_json_int(&j, "rays", r->stats.rays);
    sf_json_num(&j, "max_err_lsb", rep->max_err_lsb, 4);
    sf_json_num(&j, "psnr_db", rep->psnr_db, 3);
    sf_json_str(&j, "image", rep->image);
    sf_json_str(&j, "root_stream", rep->root_stream);
    sf_json_end(&j);
    if (fclose(fp))
        return sf_err_set(err, "%s: write failed", path);
    return 0;
}

void sf_report_summary(FILE *fp, const sf_sim_report *rep)
{
    const sf_pipeline *r = &*rep->run;
    const sf_scene *sc = &r->sc;
    const sf_rtl_result *rr = rep->rtl;
    fprintf(fp, "sim %s: %dx%d W=%d round=%d %s, blocks %d/%d modelled (%d empty), %d chips, depth %d\n", sc->name,
            sc->width, sc->height, sc->w, sc->round, r->mode == SF_MODE_Z ? "Z mode" : "volume", r->kd.nleaves,
            r->full.nblocks, r->nempty, r->kd.nchips, r->kd.depth);
    if (rr)
        fprintf(fp, "  rtl: %lld pixels in %lld cycles (%.4f px/cycle, latency %lld), mismatches %lld%s\n",
                rr->pixels, rr->cycles, rr->pixels_per_cycle, rr->latency, rep->mismatches,
                sf_report_ok(rep) ? "" : "  <-- FAILED");
    else
        fprintf(fp, "  rtl: skipped (--model-only)\n");
    fprintf(fp, "  vs float reference: max %.2f LSB, PSNR %.2f dB\n", rep->max_err_lsb, rep->psnr_db);
    fprintf(fp, "  time: render %.0f ms, build %.0f ms%s, sim %.0f ms, model %.0f ms\n", r->render_ms,
            rr ? rr->build_ms : 0.0, rr ? (rr->build_cached ? " (cached)" : " (first)") : "", rr ? rr->sim_ms : 0.0,
            rep->model_ms);
    fprintf(fp, "  wrote %s, %s%s%s\n", rep->image, rep->contact ? rep->contact : "", rep->contact ? ", " : "",
            rep->report);
}
