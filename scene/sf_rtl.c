/* sf_rtl.c — the RTL tree as child processes: tb/tree_build.sh, then the harness it
 * built (see sf_rtl.h). */
#include "sf_rtl.h"

#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sf_clock.h"
#include "sf_paths.h"
#include "sf_run.h"

/* A number after "\"key\": " in flat JSON (the harness's --json). */
static int json_num(const char *js, const char *key, double *v)
{
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\": ", key);
    const char *p = strstr(js, pat);
    if (!p)
        return -1;
    char *end;
    *v = strtod(p + strlen(pat), &end);
    return end == p + strlen(pat) ? -1 : 0;
}

static char *slurp(const char *path, char *buf, size_t len)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return NULL;
    size_t n = fread(buf, 1, len - 1, fp);
    fclose(fp);
    buf[n] = 0;
    return buf;
}

typedef struct tool_env {
    char script[4200];
    char build[4200], bin[4200], lib[4200];
    char *env[4];
} tool_env;

/* Where the build script, the tools and the cache are (sf_paths.h). */
static int locate(tool_env *t, sf_err *err)
{
    char share[4096], cache[4096], exe[4096];
    if (sf_paths_share(share, sizeof share, err) || sf_paths_cache(cache, sizeof cache, err) ||
        sf_paths_exe_dir(exe, sizeof exe, err))
        return -1;
    snprintf(t->script, sizeof t->script, "%s/tb/tree_build.sh", share);
    if (access(t->script, X_OK))
        return sf_err_set(err, "%s: not found or not executable", t->script);
    int n = 0;
    snprintf(t->build, sizeof t->build, "BUILD=%s", cache);
    t->env[n++] = t->build;
    snprintf(t->bin, sizeof t->bin, "BIN=%s", exe);
    t->env[n++] = t->bin;
    if (!sf_paths_in_tree(share)) {
        snprintf(t->lib, sizeof t->lib, "TREE_LIB_DIR=%s/lib", share);
        t->env[n++] = t->lib;
    }
    t->env[n] = NULL;
    return 0;
}

/* Build (or find) the tree; the binary's path into rr. */
static int build_tree(const sf_pipeline *r, const sf_rtl_opts *o, const tool_env *t, sf_rtl_result *rr,
                      sf_err *err)
{
    const sf_kd *kd = &r->kd;
    char grid[64], keep[SF_KD_MAX_BLOCKS + 1], w[16], round[16];
    snprintf(grid, sizeof grid, "%dx%dx%d", r->sc.grid[0], r->sc.grid[1], r->sc.grid[2]);
    sf_pipeline_keep_string(r, keep);
    int culled = kd->nleaves < r->full.nblocks;
    if (!culled)
        snprintf(keep, sizeof keep, "all"); /* a full tree shares its build with the tree tests */
    snprintf(w, sizeof w, "%d", r->cfg.w);
    snprintf(round, sizeof round, "%d", r->cfg.round);
    /* every chip under the AXI4-Stream protocol monitors (rtl/sf_comp_checked.v): a
     * violation stops the harness with the monitor's line. Not in a wave build: its
     * hierarchy is the plain chips' one, which the GTKWave save file names. */
    char *argv[] = {(char *)t->script, "--grid", grid, "--keep", keep, "--w", w, "--round", round,
                    o->trace ? "--trace" : "--checked", NULL};
    if (o->progress)
        fprintf(stderr, "sim: Verilator tree for %d leaves (%d chips%s), grid %s%s, W=%d ROUND=%d (cached)\n",
                kd->nleaves, kd->nchips, o->trace ? "" : ", protocol monitors on", grid, culled ? " culled" : "",
                r->cfg.w, r->cfg.round);
    double t0 = sf_now_ms();
    struct timespec start;
    clock_gettime(CLOCK_REALTIME, &start);
    char out[8192];
    int st = sf_run_cmd(argv, t->env, out, sizeof out);
    rr->build_ms = sf_now_ms() - t0;
    size_t ol = strlen(out);
    while (ol && (out[ol - 1] == '\n' || out[ol - 1] == ' '))
        out[--ol] = 0;
    const char *last = strrchr(out, '\n');
    snprintf(rr->binary, sizeof rr->binary, "%.4095s", last ? last + 1 : out);
    if (st != 0 || !rr->binary[0])
        return sf_err_set(err, "%s --grid %s --keep %s: tree build failed (exit %d)", t->script, grid,
                          culled ? "<mask>" : "all", st);
    /* the build key is the binary's folder name */
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s", rr->binary);
    char *sl = strrchr(tmp, '/');
    if (sl) {
        *sl = 0;
        char *k2 = strrchr(tmp, '/');
        snprintf(rr->key, sizeof rr->key, "%.127s", k2 ? k2 + 1 : tmp);
    }
    /* fresh or cached: a fresh build leaves the binary newer than our start */
    struct stat sb;
    rr->build_cached = stat(rr->binary, &sb) == 0 &&
                       (sb.st_mtim.tv_sec < start.tv_sec ||
                        (sb.st_mtim.tv_sec == start.tv_sec && sb.st_mtim.tv_nsec < start.tv_nsec));
    return 0;
}

/* The harness's report, field by field. */
static int read_report(const char *json, sf_rtl_result *rr, sf_err *err)
{
    static char js[16384];
    if (!slurp(json, js, sizeof js))
        return sf_err_set(err, "%s: the harness wrote no report", json);
    static const struct { const char *key; int type; size_t off; } fields[] = {
#define F(k, t, f) {k, t, offsetof(sf_rtl_result, f)}
        F("pixels", 0, pixels), F("cycles", 0, cycles), F("pixels_per_cycle", 2, pixels_per_cycle),
        F("latency_cycles", 0, latency), F("mismatches", 0, harness_mismatches), F("lost", 0, lost),
        F("duplicated", 0, duplicated), F("extra", 0, extra), F("stat_sat", 1, stat_sat),
        F("stat_sync_err", 1, stat_sync_err), F("flags_bad", 1, flags_bad), F("sim_ms", 2, sim_ms),
        F("trace_start_time", 0, trace_start_time), F("trace_root_time", 0, trace_root_time),
#undef F
    };
    for (size_t i = 0; i < sizeof fields / sizeof fields[0]; i++) {
        double v;
        if (json_num(js, fields[i].key, &v))
            return sf_err_set(err, "%s: no \"%s\"", json, fields[i].key);
        char *dst = (char *)rr + fields[i].off;
        if (fields[i].type == 0)
            *(long long *)dst = (long long)v;
        else if (fields[i].type == 1)
            *(int *)dst = (int)v;
        else
            *(double *)dst = v;
    }
    return 0;
}

int sf_rtl_run(const sf_pipeline *r, const sf_rtl_opts *o, char *const *leaf_paths, const char *root_path,
               const char *out_dir, sf_rtl_result *rr, sf_err *err)
{
    memset(rr, 0, sizeof *rr);
    tool_env t;
    if (locate(&t, err) || build_tree(r, o, &t, rr, err))
        return -1;
    const sf_kd *kd = &r->kd;
    const sf_tree_desc *td = &r->tree;
    char json[4400], seed[32], vs[8], window[64];
    snprintf(json, sizeof json, "%s/harness.json", out_dir);
    snprintf(seed, sizeof seed, "%lu", o->seed);
    char *fronts = calloc((size_t)kd->nchips + 2, 1);
    char **argv = calloc((size_t)kd->nleaves + 40, sizeof *argv);
    if (!fronts || !argv) {
        free(fronts);
        free(argv);
        return sf_err_set(err, "%s: out of memory", r->sc.source);
    }
    int n = 0;
    argv[n++] = rr->binary;
    if (td->persp_en) {
        for (int c = 0; c < kd->nchips; c++)
            fronts[c] = (char)('0' + td->front[c]);
        if (kd->nchips == 0)
            fronts[0] = '0';
        argv[n++] = "--front-bits";
        argv[n++] = fronts;
    } else {
        snprintf(vs, sizeof vs, "%d%d%d", td->view_sign[0], td->view_sign[1], td->view_sign[2]);
        argv[n++] = "--view-sign";
        argv[n++] = vs;
    }
    if (o->stalls) {
        argv[n++] = "--seed";
        argv[n++] = seed;
    } else {
        argv[n++] = "--no-stall";
    }
    argv[n++] = "--out";
    argv[n++] = (char *)root_path;
    argv[n++] = "--json";
    argv[n++] = json;
    if (o->trace) {
        snprintf(window, sizeof window, "%ld:%ld", o->trace_first, o->trace_last);
        argv[n++] = "--trace";
        argv[n++] = (char *)o->trace;
        argv[n++] = "--trace-window";
        argv[n++] = window;
    }
    argv[n++] = "--quiet";
    argv[n++] = "--";
    for (int i = 0; i < kd->nleaves; i++)
        argv[n++] = leaf_paths[i];
    argv[n] = NULL;
    if (o->progress)
        fprintf(stderr, "sim: streaming %d x %dx%d pixels through the RTL tree%s\n", kd->nleaves, r->sc.width,
                r->sc.height, o->stalls ? " (random stalls)" : "");
    remove(json);
    double t0 = sf_now_ms();
    char out[8192];
    int st = sf_run_cmd(argv, NULL, out, sizeof out);
    rr->harness_wall_ms = sf_now_ms() - t0;
    free(fronts);
    free(argv);
    if (st != 0 && st != 1)
        return sf_err_set(err, "%s: harness failed (exit %d)", rr->binary, st);
    return read_report(json, rr, err);
}
