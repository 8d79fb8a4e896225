/* sim.c — `semiframe sim`: one scene end to end (what `make sim` runs;
 * docs/sim.md).
 *
 * render the blocks (sf_pipeline) ─ cull the empty ones ─ write the semiframes ─
 * C model of the culled tree (sf_tree) ─ build (or reuse) the Verilator tree for
 * exactly the kept blocks (sim/tree_build.sh) ─ stream the leaves through it ─
 * compare every root pixel with the C model ─ composite the background ─ PNG,
 * root stream, report.json, a short summary. Exits 1 on any mismatch.
 *
 * The RTL part runs in child processes (the cached build script and the tree
 * harness binary), so this program stays plain C and needs no Verilator headers.
 */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sf_file.h"
#include "sf_clock.h"
#include "sf_err.h"
#include "sf_frame.h"
#include "sf_gtkw.h"
#include "sf_kd.h"
#include "sf_png.h"
#include "sf_render.h"
#include "sf_scene.h"
#include "sf_pipeline.h"
#include "sf_metrics.h"
#include "sf_tree.h"

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: semiframe sim SCENE.ini | --default [options]\n"
            "Render a scene, run its semiframes through the Verilator chip tree of exactly the\n"
            "blocks it needs, compare every root pixel with the C model, write the image and\n"
            "report.json. Exits 1 on any mismatch.\n"
            "\n"
            "  --default         the built-in scene (no file needed)\n"
            "  --set S.K=V       override a scene key, e.g. --set image.width=64 (repeatable)\n"
            "  --out DIR         output directory (default sim/out/<scene name>)\n"
            "  --no-cull         model every block, empty or not (the full tree)\n"
            "  --model-only      skip the RTL: C model and reference only (mismatches not measured)\n"
            "  --stalls          random leaf gaps and root backpressure in the harness\n"
            "  --seed N          harness random seed (with --stalls)\n"
            "  --waves           dump waves of --window only to OUT/waves.fst, and write the GTKWave\n"
            "                    save file OUT/waves.gtkw (and sim/<scene>.gtkw without --out)\n"
            "  --vcd             with --waves: VCD (OUT/waves.vcd) instead of FST\n"
            "  --window X0,Y0,X1,Y1  pixel window for --waves (half-open; default the middle line)\n"
            "  --root-inputs DIR write the root chip's two input streams (the composites of its\n"
            "                    low and high subtrees) to DIR/a.sfs, DIR/b.sfs and DIR/root.txt\n"
            "                    (front bit, mode): the scene's beats for one chip's test vectors\n"
            "  --inject-fault P  flip one bit of the C model's root pixel P before comparing\n"
            "                    (tests that the check can fail: expect mismatches 1, exit 1)\n"
            "  --progress        progress lines on stderr even when it is not a terminal\n"
            "  --quiet           no summary\n"
            "  --help            this text\n");
}

typedef struct sim_opts {
    const char *scene_path;
    int use_default;
    const char *sets[64];
    int nsets;
    const char *out_dir;
    int cull, model_only, stalls, progress, quiet;
    unsigned long seed;
    const char *trace; /* the FST the harness writes (NULL: no waves) */
    int waves, vcd;
    int window[4];
    int have_window;
    long long fault_pixel; /* -1: none */
    const char *root_inputs;
} sim_opts;

static int progress_on;

#if defined(__GNUC__)
__attribute__((format(printf, 1, 2)))
#endif
static void step(const char *fmt, ...)
{
    if (!progress_on)
        return;
    va_list ap;
    va_start(ap, fmt);
    fprintf(stderr, "sim: ");
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
}

static void json_str(FILE *fp, const char *s)
{
    fputc('"', fp);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(fp, "\\%c", c);
        else if (c < 0x20)
            fprintf(fp, "\\u%04x", c);
        else
            fputc(c, fp);
    }
    fputc('"', fp);
}

/* What the RTL run reports. */
typedef struct rtl_result {
    int ran;
    long long pixels, cycles, latency;
    double pixels_per_cycle;
    long long harness_mismatches, lost, duplicated;
    int stat_sat, stat_sync_err;
    double build_ms, sim_ms;
    int build_cached;
    long long extra;
    int flags_bad;
    double harness_wall_ms;
    char key[128];
    char binary[4096];
} rtl_result;


/* Run argv (argv[0] found on PATH or by path), stdout captured into out (NUL-
 * terminated, truncated to len), stderr passed through. Returns the exit status,
 * or -1 when it could not be started or was killed. */
static int run_cmd(char *const argv[], char *out, size_t len)
{
    int fd[2];
    if (pipe(fd))
        return -1;
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        return -1;
    }
    if (pid == 0) {
        dup2(fd[1], 1);
        close(fd[0]);
        close(fd[1]);
        execvp(argv[0], argv);
        fprintf(stderr, "sim: cannot run %s: %s\n", argv[0], strerror(errno));
        _exit(127);
    }
    close(fd[1]);
    size_t used = 0;
    char buf[4096];
    ssize_t k;
    while ((k = read(fd[0], buf, sizeof buf)) > 0) {
        size_t take = (size_t)k;
        if (used + take >= len)
            take = len - 1 - used;
        memcpy(out + used, buf, take);
        used += take;
    }
    out[used] = 0;
    close(fd[0]);
    int st;
    if (waitpid(pid, &st, 0) < 0)
        return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* A number after "\"key\": " in one line of flat JSON (the harness's --json). */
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

static char *slurp(const char *path)
{
    FILE *fp = fopen(path, "r");
    if (!fp)
        return NULL;
    static char buf[8192];
    size_t n = fread(buf, 1, sizeof buf - 1, fp);
    fclose(fp);
    buf[n] = 0;
    return buf;
}

/* Build (or reuse) the Verilator tree of exactly the kept blocks, and stream the
 * leaves through it. The keep-mask is passed as "all" when nothing is culled, so
 * a full tree shares its cached build with the tree tests. */
static int run_rtl(const sim_opts *o, const sf_pipeline *r, char (*leaf_paths)[4300], const char *root_path,
                   const char *out_dir, rtl_result *rr, sf_err *err)
{
    const sf_kd *kd = &r->kd;
    char grid[64], keep[SF_KD_MAX_BLOCKS + 1], w[16], round[16];
    snprintf(grid, sizeof grid, "%dx%dx%d", r->sc.grid[0], r->sc.grid[1], r->sc.grid[2]);
    sf_pipeline_keep_string(r, keep);
    if (kd->nleaves == r->full.nblocks)
        snprintf(keep, sizeof keep, "all");
    snprintf(w, sizeof w, "%d", r->cfg.w);
    snprintf(round, sizeof round, "%d", r->cfg.round);
    const char *script = getenv("SF_TREE_BUILD");
    if (!script || !*script)
        script = "tb/tree_build.sh";
    if (access(script, X_OK))
        return sf_err_set(err, "%s: not found (run semiframe sim from the repository root, or set SF_TREE_BUILD)",
                          script);
    char *bargv[16];
    int bn = 0;
    bargv[bn++] = (char *)script;
    bargv[bn++] = "--grid";
    bargv[bn++] = grid;
    bargv[bn++] = "--keep";
    bargv[bn++] = keep;
    bargv[bn++] = "--w";
    bargv[bn++] = w;
    bargv[bn++] = "--round";
    bargv[bn++] = round;
    /* every chip under the AXI4-Stream protocol monitors (rtl/sf_comp_checked.v): a
     * violation stops the harness with the monitor's line. Not in a wave build: its
     * hierarchy is the plain chips' one, which the GTKWave save file names. */
    if (o->trace)
        bargv[bn++] = "--trace";
    else
        bargv[bn++] = "--checked";
    bargv[bn] = NULL;

    step("Verilator tree for %d leaves (%d chips%s), grid %s%s, W=%d ROUND=%d (cached in build/tree/)", kd->nleaves,
         kd->nchips, o->trace ? "" : ", protocol monitors on", grid, kd->nleaves < r->full.nblocks ? " culled" : "",
         r->cfg.w, r->cfg.round);
    double t0 = sf_now_ms();
    struct timespec start;
    clock_gettime(CLOCK_REALTIME, &start);
    char out[8192];
    int st = run_cmd(bargv, out, sizeof out);
    rr->build_ms = sf_now_ms() - t0;
    size_t ol = strlen(out);
    while (ol && (out[ol - 1] == '\n' || out[ol - 1] == ' '))
        out[--ol] = 0;
    const char *last = strrchr(out, '\n');
    snprintf(rr->binary, sizeof rr->binary, "%.4095s", last ? last + 1 : out);
    if (st != 0 || !rr->binary[0])
        return sf_err_set(err, "%s --grid %s --keep %s: tree build failed (exit %d)", script, grid,
                          kd->nleaves < r->full.nblocks ? "<mask>" : "all", st);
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

    /* the harness */
    char json[4400], seed[32], vs[8], window[64];
    snprintf(json, sizeof json, "%s/harness.json", out_dir);
    snprintf(seed, sizeof seed, "%lu", o->seed);
    char *fronts = calloc((size_t)kd->nchips + 2, 1);
    char **hargv = calloc((size_t)kd->nleaves + 40, sizeof *hargv);
    if (!fronts || !hargv) {
        free(fronts);
        free(hargv);
        return sf_err_set(err, "sim: out of memory");
    }
    int n = 0;
    hargv[n++] = rr->binary;
    hargv[n++] = "--leaves";
    for (int i = 0; i < kd->nleaves; i++)
        hargv[n++] = leaf_paths[i];
    if (r->persp_en) {
        for (int c = 0; c < kd->nchips; c++)
            fronts[c] = (char)('0' + r->front[c]);
        if (kd->nchips == 0)
            fronts[0] = '0';
        hargv[n++] = "--front-bits";
        hargv[n++] = fronts;
    } else {
        snprintf(vs, sizeof vs, "%d%d%d", r->view_sign[0], r->view_sign[1], r->view_sign[2]);
        hargv[n++] = "--view-sign";
        hargv[n++] = vs;
    }
    if (o->stalls) {
        hargv[n++] = "--seed";
        hargv[n++] = seed;
    } else {
        hargv[n++] = "--no-stall";
    }
    hargv[n++] = "--out";
    hargv[n++] = (char *)root_path;
    hargv[n++] = "--json";
    hargv[n++] = json;
    if (o->trace) {
        int x0 = o->window[0], y0 = o->window[1], x1 = o->window[2], y1 = o->window[3];
        long first = (long)y0 * r->sc.width + x0, lastp = (long)(y1 - 1) * r->sc.width + (x1 - 1);
        snprintf(window, sizeof window, "%ld:%ld", first, lastp);
        hargv[n++] = "--trace";
        hargv[n++] = (char *)o->trace;
        hargv[n++] = "--trace-window";
        hargv[n++] = window;
    }
    hargv[n++] = "--quiet";
    hargv[n] = NULL;
    step("streaming %d x %dx%d pixels through the RTL tree%s", kd->nleaves, r->sc.width, r->sc.height,
         o->stalls ? " (random stalls)" : "");
    remove(json);
    t0 = sf_now_ms();
    st = run_cmd(hargv, out, sizeof out);
    double wall = sf_now_ms() - t0;
    free(fronts);
    free(hargv);
    if (st != 0 && st != 1)
        return sf_err_set(err, "%s: harness failed (exit %d)", rr->binary, st);
    const char *js = slurp(json);
    if (!js)
        return sf_err_set(err, "%s: harness wrote no report", json);
    double v;
#define GET(key, dst, type)                                                                                        \
    do {                                                                                                           \
        if (json_num(js, key, &v))                                                                                 \
            return sf_err_set(err, "%s: no \"%s\"", json, key);                                                    \
        dst = (type)v;                                                                                             \
    } while (0)
    GET("pixels", rr->pixels, long long);
    GET("cycles", rr->cycles, long long);
    GET("pixels_per_cycle", rr->pixels_per_cycle, double);
    GET("latency_cycles", rr->latency, long long);
    GET("mismatches", rr->harness_mismatches, long long);
    GET("lost", rr->lost, long long);
    GET("duplicated", rr->duplicated, long long);
    GET("stat_sat", rr->stat_sat, int);
    GET("stat_sync_err", rr->stat_sync_err, int);
    GET("sim_ms", rr->sim_ms, double);
    double extra = 0, flags_bad = 0;
    GET("extra", extra, double);
    GET("flags_bad", flags_bad, double);
#undef GET
    rr->extra = (long long)extra;
    rr->flags_bad = (int)flags_bad;
    rr->harness_wall_ms = wall;
    rr->ran = 1;
    return 0;
}

/* The root chip's two inputs: the culled tree of the blocks on each side of the
 * root's split is exactly the root's low (high) subtree, since every node keeps its
 * split from the full hierarchy. Checked: one sf_chip_pixel of the two gives the
 * model's root. */
static int write_root_inputs(const char *dir, const sf_pipeline *r, const sf_frame *model, sf_err *err)
{
    const sf_kd *kd = &r->kd;
    if (kd->nchips < 1)
        return sf_err_set(err, "--root-inputs: the scene's tree has no chip (one block)");
    if (sf_mkdir_p(dir, err))
        return -1;
    const sf_kd_node *root = &kd->node[kd->chip_node[0]];
    sf_frame side[2] = {{0}};
    int nb = r->full.nblocks, rc = -1;
    unsigned char *keep = calloc((size_t)nb, 1), *front = calloc((size_t)nb, 1);
    const sf_frame **leaves = calloc((size_t)nb, sizeof *leaves);
    if (!keep || !front || !leaves) {
        sf_err_set(err, "sim: out of memory");
        goto out;
    }
    for (int s = 0; s < 2; s++) {
        const sf_kd_node *ch = &kd->node[s ? root->high : root->low];
        for (int b = 0; b < nb; b++) {
            int x = b % r->sc.grid[0], y = (b / r->sc.grid[0]) % r->sc.grid[1], z = b / (r->sc.grid[0] * r->sc.grid[1]);
            keep[b] = (unsigned char)(r->keep[b] && x >= ch->glo[0] && x < ch->ghi[0] && y >= ch->glo[1] &&
                                      y < ch->ghi[1] && z >= ch->glo[2] && z < ch->ghi[2]);
        }
        sf_kd sub;
        if (sf_kd_build(&sub, r->sc.grid, keep, err))
            goto out;
        sf_pipeline_leaves(r, &sub, leaves);
        sf_camera_kd_fronts(&r->cam, &sub, r->vol.dims, r->vol.spacing, front);
        int sat = 0;
        int crc = sf_tree_composite(&sub, leaves, front, r->mode, r->cfg, &side[s], NULL, &sat, err);
        sf_kd_free(&sub);
        if (crc)
            goto out;
    }
    size_t n = sf_frame_pixels(model);
    for (size_t i = 0; i < n; i++) {
        uint32_t o[SF_LANES];
        int sat = 0;
        sf_chip_pixel(side[0].px + i * SF_LANES, side[1].px + i * SF_LANES, r->front[0], r->mode, r->cfg, o, &sat);
        if (memcmp(o, model->px + i * SF_LANES, sizeof o)) {
            sf_err_set(err, "--root-inputs: pixel %zu: the root chip of the two subtree composites differs from the "
                       "tree model", i);
            goto out;
        }
    }
    char p[4400];
    snprintf(p, sizeof p, "%s/a.sfs", dir);
    if (sf_stream_write(p, &side[0], err))
        goto out;
    snprintf(p, sizeof p, "%s/b.sfs", dir);
    if (sf_stream_write(p, &side[1], err))
        goto out;
    snprintf(p, sizeof p, "%s/root.txt", dir);
    FILE *fp = fopen(p, "w");
    if (!fp) {
        sf_err_set(err, "%s: cannot create: %s", p, strerror(errno));
        goto out;
    }
    fprintf(fp, "scene %s\nwidth %d\nheight %d\nW %d\nround %d\nmode %s\nb_front %d\naxis %c\n", r->sc.name,
            r->sc.width, r->sc.height, r->cfg.w, r->cfg.round, r->mode == SF_MODE_Z ? "z" : "volume", r->front[0],
            "xyz"[root->axis]);
    if (fclose(fp)) {
        sf_err_set(err, "%s: write failed", p);
        goto out;
    }
    rc = 0;
out:
    sf_frame_free(&side[0]);
    sf_frame_free(&side[1]);
    free(keep);
    free(front);
    free(leaves);
    return rc;
}

/* After a traced run: VCD if asked (fst2vcd, from GTKWave), and the save files. */
static int write_waves(const sim_opts *o, const sf_pipeline *r, const char *out, sf_err *err)
{
    char dump[4400], gtkw[4400], title[512];
    snprintf(dump, sizeof dump, "%s", o->trace);
    if (o->vcd) {
        snprintf(dump, sizeof dump, "%s/waves.vcd", out);
        char cmd[9000];
        snprintf(cmd, sizeof cmd, "fst2vcd -f '%s' -o '%s' >/dev/null 2>&1", o->trace, dump);
        if (system(cmd) != 0)
            return sf_err_set(err, "%s: fst2vcd (GTKWave) failed to convert %s", dump, o->trace);
        remove(o->trace);
    }
    int x0 = o->window[0], y0 = o->window[1], x1 = o->window[2], y1 = o->window[3];
    snprintf(title, sizeof title, "scene %s, pixels x %d..%d, y %d..%d (root pixels %ld..%ld), W=%d", r->sc.name, x0,
             x1 - 1, y0, y1 - 1, (long)y0 * r->sc.width + x0, (long)(y1 - 1) * r->sc.width + x1 - 1, r->cfg.w);
    snprintf(gtkw, sizeof gtkw, "%s/waves.gtkw", out);
    if (sf_gtkw_write(gtkw, dump, &r->kd, r->cfg.w, title, err))
        return -1;
    step("waves: %s, save file %s", dump, gtkw);
    /* the copy under sim/ (for the default output folder only, so a run elsewhere
     * never repoints it) opens from the repository root: gtkwave sim/<scene>.gtkw */
    if (o->out_dir)
        return 0;
    snprintf(gtkw, sizeof gtkw, "sim/%s.gtkw", r->sc.name);
    if (sf_gtkw_write(gtkw, dump, &r->kd, r->cfg.w, title, err))
        return -1;
    step("waves: save file %s", gtkw);
    return 0;
}

int main(int argc, char **argv)
{
    sim_opts o = {.cull = 1, .seed = 1, .fault_pixel = -1};
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--default")) {
            o.use_default = 1;
        } else if (!strcmp(a, "--set") && v) {
            if (o.nsets >= 64) {
                fprintf(stderr, "sim: --set: more than 64 overrides\n");
                return 2;
            }
            o.sets[o.nsets++] = v;
            i++;
        } else if (!strcmp(a, "--out") && v) {
            o.out_dir = v;
            i++;
        } else if (!strcmp(a, "--no-cull")) {
            o.cull = 0;
        } else if (!strcmp(a, "--model-only")) {
            o.model_only = 1;
        } else if (!strcmp(a, "--stalls")) {
            o.stalls = 1;
        } else if (!strcmp(a, "--seed") && v) {
            char *end;
            o.seed = strtoul(v, &end, 10);
            if (*end || end == v) {
                fprintf(stderr, "sim: --seed '%s': not a number\n", v);
                return 2;
            }
            i++;
        } else if (!strcmp(a, "--waves")) {
            o.waves = 1;
        } else if (!strcmp(a, "--vcd")) {
            o.vcd = 1;
        } else if (!strcmp(a, "--window") && v) {
            if (sscanf(v, "%d,%d,%d,%d", &o.window[0], &o.window[1], &o.window[2], &o.window[3]) != 4 ||
                o.window[0] < 0 || o.window[1] < 0 || o.window[2] <= o.window[0] || o.window[3] <= o.window[1]) {
                fprintf(stderr, "sim: --window '%s': expected X0,Y0,X1,Y1 with X0<X1, Y0<Y1\n", v);
                return 2;
            }
            o.have_window = 1;
            i++;
        } else if (!strcmp(a, "--root-inputs") && v) {
            o.root_inputs = v;
            i++;
        } else if (!strcmp(a, "--inject-fault") && v) {
            char *end;
            o.fault_pixel = strtoll(v, &end, 10);
            if (*end || end == v || o.fault_pixel < 0) {
                fprintf(stderr, "sim: --inject-fault '%s': expected a pixel index\n", v);
                return 2;
            }
            i++;
        } else if (!strcmp(a, "--progress")) {
            o.progress = 1;
        } else if (!strcmp(a, "--quiet")) {
            o.quiet = 1;
        } else if (a[0] == '-') {
            fprintf(stderr, "sim: unknown option '%s' (or missing value; --help lists them)\n", a);
            return 2;
        } else if (!o.scene_path) {
            o.scene_path = a;
        } else {
            fprintf(stderr, "sim: more than one scene ('%s' and '%s')\n", o.scene_path, a);
            return 2;
        }
    }
    if (!o.scene_path && !o.use_default) {
        usage(stderr);
        return 2;
    }
    if (o.scene_path && o.use_default) {
        fprintf(stderr, "sim: give a scene file or --default, not both\n");
        return 2;
    }
    progress_on = o.progress || isatty(2);

    sf_err err = {{0}};
    sf_scene sc;
    if (o.use_default ? sf_scene_default(&sc, &err) : sf_scene_load(o.scene_path, &sc, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    for (int i = 0; i < o.nsets; i++)
        if (sf_scene_override(&sc, o.sets[i], &err)) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
    if (o.have_window && (o.window[2] > sc.width || o.window[3] > sc.height)) {
        fprintf(stderr, "sim: --window %d,%d,%d,%d: outside the %dx%d image\n", o.window[0], o.window[1],
                o.window[2], o.window[3], sc.width, sc.height);
        return 2;
    }

    if (o.fault_pixel >= (long long)sc.width * sc.height) {
        fprintf(stderr, "sim: --inject-fault %lld: outside the %dx%d image\n", o.fault_pixel, sc.width, sc.height);
        return 2;
    }
    if (!o.have_window) { /* the middle line: the first is usually all background */
        o.window[0] = 0, o.window[1] = sc.height / 2, o.window[2] = sc.width, o.window[3] = sc.height / 2 + 1;
    }
    char out[4096];
    if (o.out_dir)
        snprintf(out, sizeof out, "%s", o.out_dir);
    else
        snprintf(out, sizeof out, "sim/out/%s", sc.name);
    char trace_path[4300];
    if (o.waves) {
        if (o.model_only) {
            fprintf(stderr, "sim: --waves needs the RTL (not --model-only)\n");
            return 2;
        }
        snprintf(trace_path, sizeof trace_path, "%s/waves.fst", out);
        o.trace = trace_path;
    } else if (o.vcd || o.have_window) {
        fprintf(stderr, "sim: --vcd and --window go with --waves\n");
        return 2;
    }
    char sfdir[4200];
    snprintf(sfdir, sizeof sfdir, "%s/semiframes", out);
    if (sf_mkdir_p(sfdir, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }

    /* 1. render */
    step("rendering %s: %dx%dx%d blocks, %dx%d pixels", sc.name, sc.grid[0], sc.grid[1], sc.grid[2], sc.width,
         sc.height);
    sf_pipeline run;
    if (sf_pipeline_render(&sc, o.cull, progress_on, &run, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    int rc = 1;
    const sf_kd *kd = &run.kd;
    int nb = run.full.nblocks, nl = kd->nleaves;
    const sf_frame **leaves = calloc((size_t)nb, sizeof *leaves);
    sf_fframe **fleaves = calloc((size_t)nb, sizeof *fleaves);
    char (*leaf_paths)[4300] = calloc((size_t)nb, sizeof *leaf_paths);
    sf_frame model = {0}, rtl = {0}, disp = {0};
    sf_fframe ref = {0}, ref_disp = {0};
    rtl_result rr = {0};
    if (!leaves || !fleaves || !leaf_paths) {
        fprintf(stderr, "sim: out of memory\n");
        goto done;
    }

    /* 2. the semiframes: every block, named by block id */
    for (int b = 0; b < nb; b++) {
        char p[4300];
        snprintf(p, sizeof p, "%s/block_%04d.sfs", sfdir, b);
        if (sf_stream_write(p, &run.q[b], &err)) {
            fprintf(stderr, "%s\n", err.msg);
            goto done;
        }
    }
    for (int i = 0; i < nl; i++)
        snprintf(leaf_paths[i], sizeof leaf_paths[i], "%s/block_%04d.sfs", sfdir, kd->node[kd->leaf_node[i]].block);

    /* 3. the C model of the culled tree */
    sf_pipeline_leaves(&run, kd, leaves);
    double t0 = sf_now_ms();
    int model_sat = 0;
    if (sf_tree_composite(kd, leaves, run.front, run.mode, run.cfg, &model, NULL, &model_sat, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        goto done;
    }
    double model_ms = sf_now_ms() - t0;
    char model_path[4300];
    snprintf(model_path, sizeof model_path, "%s/model_root.sfs", out);
    if (sf_stream_write(model_path, &model, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        goto done;
    }

    if (o.root_inputs && write_root_inputs(o.root_inputs, &run, &model, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        goto done;
    }

    /* 4. the RTL tree */
    char root_path[4300];
    snprintf(root_path, sizeof root_path, "%s/root.sfs", out);
    const sf_frame *root = &model;
    long long mismatches = -1, first_bad = -1;
    if (!o.model_only) {
        if (run_rtl(&o, &run, leaf_paths, root_path, out, &rr, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            goto done;
        }
        if (sf_stream_read(root_path, &rtl, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            goto done;
        }
        if (o.fault_pixel >= 0 && (size_t)o.fault_pixel < sf_frame_pixels(&model))
            model.px[(size_t)o.fault_pixel * SF_LANES] ^= 1u; /* a wrong expected value */
        t0 = sf_now_ms();
        mismatches = (long long)sf_metrics_mismatches(&rtl, &model, &first_bad);
        model_ms += sf_now_ms() - t0;
        root = &rtl;
        if (o.waves && write_waves(&o, &run, out, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            goto done;
        }
    } else if (sf_stream_write(root_path, &model, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        goto done;
    }

    /* 5. the float reference over the full tree, and the display images */
    t0 = sf_now_ms();
    sf_pipeline_fleaves(&run, &run.full, fleaves);
    if (sf_fframe_composite(&run.full, run.front_full, fleaves, &ref, &err) ||
        sf_fframe_background(&ref, sc.background, &ref_disp, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        goto done;
    }
    int disp_sat = 0;
    if (sf_frame_background(root, sc.background, sc.round, &disp, &disp_sat, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        goto done;
    }
    double max_err_lsb, psnr_db;
    sf_metrics_error(&disp, ref_disp.px, &max_err_lsb, &psnr_db);
    double ref_ms = sf_now_ms() - t0;

    /* 6. image */
    char png_path[4300];
    snprintf(png_path, sizeof png_path, "%s/image.png", out);
    {
        size_t np = sf_frame_pixels(&disp);
        unsigned char *rgb = malloc(np * 3);
        if (!rgb) {
            fprintf(stderr, "sim: out of memory\n");
            goto done;
        }
        sf_frame_rgb8(&disp, rgb);
        int prc = sf_png_write_rgb8(png_path, disp.width, disp.height, rgb, &err);
        free(rgb);
        if (prc) {
            fprintf(stderr, "%s\n", err.msg);
            goto done;
        }
    }

    /* 7. report.json */
    char rep_path[4300];
    snprintf(rep_path, sizeof rep_path, "%s/report.json", out);
    FILE *fp = fopen(rep_path, "w");
    if (!fp) {
        fprintf(stderr, "%s: cannot create: %s\n", rep_path, strerror(errno));
        goto done;
    }
    int nempty = 0;
    for (int b = 0; b < nb; b++)
        nempty += run.empty[b];
    char keep_s[SF_KD_MAX_BLOCKS + 1];
    sf_pipeline_keep_string(&run, keep_s);
    long long pixels = (long long)sf_frame_pixels(&model);
    fprintf(fp, "{\n  \"scene\": ");
    json_str(fp, sc.name);
    fprintf(fp, ",\n  \"source\": ");
    json_str(fp, sc.source);
    fprintf(fp, ",\n  \"width\": %d,\n  \"height\": %d,\n  \"W\": %d,\n  \"round\": %d,\n  \"mode\": \"%s\",\n",
            sc.width, sc.height, sc.w, sc.round, run.mode == SF_MODE_Z ? "z" : "volume");
    fprintf(fp, "  \"projection\": \"%s\",\n", run.cam.perspective ? "perspective" : "parallel");
    fprintf(fp, "  \"grid\": [%d, %d, %d],\n  \"blocks_total\": %d,\n  \"blocks_empty\": %d,\n", sc.grid[0],
            sc.grid[1], sc.grid[2], nb, nempty);
    fprintf(fp, "  \"blocks_modelled\": %d,\n  \"keep_mask\": \"%s\",\n  \"chips\": %d,\n  \"depth\": %d,\n",
            nl, keep_s, kd->nchips, kd->depth);
    fprintf(fp, "  \"pixels\": %lld,\n", pixels);
    if (rr.ran)
        fprintf(fp,
                "  \"cycles\": %lld,\n  \"pixels_per_cycle\": %.6f,\n  \"latency_cycles\": %lld,\n"
                "  \"mismatches\": %lld,\n  \"first_mismatch\": %lld,\n  \"harness_mismatches\": %lld,\n"
                "  \"lost_beats\": %lld,\n  \"duplicated_beats\": %lld,\n  \"stat_sat\": %d,\n"
                "  \"stat_sync_err\": %d,\n  \"stalls\": %s,\n  \"tree_key\": \"%s\",\n  \"build_cached\": %s,\n",
                rr.cycles, rr.pixels_per_cycle, rr.latency, mismatches, first_bad, rr.harness_mismatches, rr.lost,
                rr.duplicated, rr.stat_sat, rr.stat_sync_err, o.stalls ? "true" : "false", rr.key,
                rr.build_cached ? "true" : "false");
    else
        fprintf(fp,
                "  \"cycles\": null,\n  \"pixels_per_cycle\": null,\n  \"latency_cycles\": null,\n"
                "  \"mismatches\": null,\n");
    fprintf(fp, "  \"model_sat\": %d,\n", model_sat);
    fprintf(fp,
            "  \"load_ms\": %.1f,\n  \"render_ms\": %.1f,\n  \"quantize_ms\": %.1f,\n  \"build_ms\": %.1f,\n"
            "  \"sim_ms\": %.1f,\n  \"model_ms\": %.1f,\n  \"reference_ms\": %.1f,\n",
            run.load_ms, run.render_ms, run.quant_ms, rr.build_ms, rr.sim_ms, model_ms, ref_ms);
    fprintf(fp, "  \"samples\": %lld,\n  \"rays\": %lld,\n", run.stats.samples, run.stats.rays);
    fprintf(fp, "  \"max_err_lsb\": %.4f,\n  \"psnr_db\": %.3f,\n  \"image\": ", max_err_lsb, psnr_db);
    json_str(fp, png_path);
    fprintf(fp, ",\n  \"root_stream\": ");
    json_str(fp, root_path);
    fprintf(fp, "\n}\n");
    if (fclose(fp)) {
        fprintf(stderr, "%s: write failed\n", rep_path);
        goto done;
    }

    /* 8. summary */
    int ok = o.model_only || (mismatches == 0 && rr.harness_mismatches == 0 && rr.lost == 0 && rr.duplicated == 0 &&
                              rr.extra == 0 && rr.flags_bad == 0 && !rr.stat_sync_err);
    if (!o.quiet) {
        printf("sim %s: %dx%d W=%d round=%d %s, blocks %d/%d modelled (%d empty), %d chips, depth %d\n", sc.name,
               sc.width, sc.height, sc.w, sc.round, run.mode == SF_MODE_Z ? "Z mode" : "volume", nl, nb, nempty,
               kd->nchips, kd->depth);
        if (rr.ran)
            printf("  rtl: %lld pixels in %lld cycles (%.4f px/cycle, latency %lld), mismatches %lld%s\n", rr.pixels,
                   rr.cycles, rr.pixels_per_cycle, rr.latency, mismatches, ok ? "" : "  <-- FAILED");
        else
            printf("  rtl: skipped (--model-only)\n");
        printf("  vs float reference: max %.2f LSB, PSNR %.2f dB\n", max_err_lsb, psnr_db);
        printf("  time: render %.0f ms, build %.0f ms%s, sim %.0f ms, model %.0f ms\n", run.render_ms, rr.build_ms,
               rr.ran ? (rr.build_cached ? " (cached)" : " (first)") : "", rr.sim_ms, model_ms);
        printf("  wrote %s, %s\n", png_path, rep_path);
    }
    if (!ok && mismatches > 0)
        fprintf(stderr, "sim: %lld root pixels differ from the C model (first at pixel %lld: x=%lld y=%lld)\n",
                mismatches, first_bad, first_bad % sc.width, first_bad / sc.width);
    rc = ok ? 0 : 1;
done:
    free(leaves);
    free(fleaves);
    free(leaf_paths);
    sf_frame_free(&model);
    sf_frame_free(&rtl);
    sf_frame_free(&disp);
    sf_fframe_free(&ref);
    sf_fframe_free(&ref_disp);
    sf_pipeline_free(&run);
    return rc;
}
