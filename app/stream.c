/* stream.c — `semiframe stream`: look inside semiframe stream files (docs/formats.md).
 *
 *   info FILE...   header, min/max of every lane, and the pixels that break a stream
 *                  rule: C <= 1.0 - T in volume mode (it would saturate), colour 0 at
 *                  Z = all ones in Z mode (a culled identity leaf in front wins the tie)
 *   diff A B       pixels that differ, the largest difference per lane, the first one
 *   gen ...        random valid semiframes (one file, or one per block of a grid)
 *   png FILE       the stream over a background as a PNG (any leaf, root or composite)
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_arith.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_opt.h"
#include "sf_outputs.h"
#include "sf_randframe.h"

/* ---------------------------------------------------------------- info */

static int check_rules;
static const sf_opt info_opts[] = {
    {"check", 0, SF_OPT_FLAG, &check_rules, NULL, "exit 1 when a file breaks a stream rule", 0, 0, NULL},
    {0},
};
static const sf_cmd info_cmd = {"stream info", "[--check] FILE...",
                                "Print each stream's header, the min and max of every lane, and the pixels that\n"
                                "break a stream rule (volume: C <= 1-T; Z: colour 0 where Z is all ones).\n",
                                info_opts, 1, -1, NULL, NULL};

/* Pixels of f that break its mode's rule; *first the first one. */
static size_t rule_breaks(const sf_frame *f, size_t *first)
{
    uint32_t m = sf_max(f->w);
    size_t n = sf_frame_pixels(f), bad = 0;
    for (size_t i = 0; i < n; i++) {
        const uint32_t *p = f->px + i * SF_LANES;
        int v = 0;
        if (f->mode == SF_MODE_VOLUME)
            v = p[0] > m - p[SF_LANE_T] || p[1] > m - p[SF_LANE_T] || p[2] > m - p[SF_LANE_T];
        else
            v = p[SF_LANE_Z] == m && (p[0] | p[1] | p[2]) != 0;
        if (v && bad++ == 0)
            *first = i;
    }
    return bad;
}

static int info_one(const char *path, size_t *violations)
{
    sf_frame f;
    sf_err err;
    if (sf_stream_read(path, &f, &err))
        return sf_opt_fail(&info_cmd, &err);
    uint32_t mn[4], mx[4];
    for (int l = 0; l < 4; l++)
        mn[l] = sf_max(f.w), mx[l] = 0;
    size_t n = sf_frame_pixels(&f), first = 0;
    for (size_t i = 0; i < n * SF_LANES; i++) {
        uint32_t v = f.px[i];
        int l = (int)(i % SF_LANES);
        mn[l] = v < mn[l] ? v : mn[l];
        mx[l] = v > mx[l] ? v : mx[l];
    }
    size_t bad = rule_breaks(&f, &first);
    printf("%s: semiframe stream v%d, %dx%d, W=%d, %s mode, block %d, box [%d,%d)x[%d,%d)x[%d,%d), %zu pixels\n",
           path, SF_STREAM_VERSION, f.width, f.height, f.w, f.mode == SF_MODE_Z ? "Z" : "volume", f.block, f.lo[0],
           f.hi[0], f.lo[1], f.hi[1], f.lo[2], f.hi[2], n);
    printf("  lane  min       max\n");
    const char *names[4] = {"R", "G", "B", f.mode == SF_MODE_Z ? "Z" : "T"};
    for (int l = 0; l < 4; l++)
        printf("  %-4s  %-8u  %-8u  (%.6f .. %.6f)\n", names[l], (unsigned)mn[l], (unsigned)mx[l],
               sf_unorm_to_double(mn[l], f.w), sf_unorm_to_double(mx[l], f.w));
    printf("  rule %s: %zu violating pixels",
           f.mode == SF_MODE_VOLUME ? "C <= 1-T" : "colour 0 at Z = all ones", bad);
    if (bad)
        printf(" (first at x=%zu y=%zu)", first % (size_t)f.width, first / (size_t)f.width);
    printf("\n");
    *violations += bad;
    sf_frame_free(&f);
    return 0;
}

static int info(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&info_cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    size_t violations = 0;
    for (int i = 0; i < nargs; i++)
        if (info_one(args[i], &violations))
            rc = SF_EXIT_FAIL;
    return rc ? rc : (check_rules && violations ? SF_EXIT_FAIL : SF_EXIT_OK);
}

/* ---------------------------------------------------------------- diff */

static const sf_opt no_opts[] = {{0}};
static const sf_cmd diff_cmd = {"stream diff", "A B",
                                "Compare two streams of the same shape: exit 0 when identical, 1 when they differ\n"
                                "(or a file is bad), 2 on bad usage.\n",
                                no_opts, 2, 2, NULL, NULL};

static void report_diff(const char *pa, const char *pb, const sf_frame *a, const sf_frame *b)
{
    size_t n = sf_frame_pixels(a), ndiff = 0, first = 0;
    uint32_t maxd[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        int d = 0;
        for (int l = 0; l < 4; l++) {
            uint32_t x = a->px[i * 4 + l], y = b->px[i * 4 + l], e = x > y ? x - y : y - x;
            maxd[l] = e > maxd[l] ? e : maxd[l];
            d |= e != 0;
        }
        if (d && ndiff++ == 0)
            first = i;
    }
    if (ndiff == 0) {
        printf("%s and %s: identical (%zu pixels)\n", pa, pb, n);
        return;
    }
    const uint32_t *x = a->px + first * 4, *y = b->px + first * 4;
    printf("%s and %s: %zu of %zu pixels differ; largest difference R %u G %u B %u A %u LSB; first at x=%zu "
           "y=%zu: %x %x %x %x vs %x %x %x %x\n",
           pa, pb, ndiff, n, (unsigned)maxd[0], (unsigned)maxd[1], (unsigned)maxd[2], (unsigned)maxd[3],
           first % (size_t)a->width, first / (size_t)a->width, x[0], x[1], x[2], x[3], y[0], y[1], y[2], y[3]);
}

static int diff(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&diff_cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    sf_frame a = {0}, b = {0};
    sf_err err;
    if (sf_stream_read(args[0], &a, &err) || sf_stream_read(args[1], &b, &err)) {
        sf_frame_free(&a);
        return sf_opt_fail(&diff_cmd, &err);
    }
    if (a.width != b.width || a.height != b.height || a.w != b.w || a.mode != b.mode) {
        sf_err_set(&err, "%s: %dx%d W=%d %s mode, but %s is %dx%d W=%d %s mode", args[1], b.width, b.height, b.w,
                   b.mode ? "Z" : "volume", args[0], a.width, a.height, a.w, a.mode ? "Z" : "volume");
        rc = sf_opt_fail(&diff_cmd, &err);
    } else {
        report_diff(args[0], args[1], &a, &b);
        rc = memcmp(a.px, b.px, sf_frame_pixels(&a) * SF_LANES * sizeof *a.px) ? SF_EXIT_FAIL : SF_EXIT_OK;
    }
    sf_frame_free(&a);
    sf_frame_free(&b);
    return rc;
}

/* ---------------------------------------------------------------- gen */

static struct {
    const char *size, *mode, *out, *grid, *keep, *dims, *prefix;
    int w, block;
    long seed;
} g = {.w = SF_W_DEFAULT, .block = -1, .seed = 1};

static const sf_opt gen_opts[] = {
    {"size", 0, SF_OPT_STR, &g.size, "WxH", "frame size in pixels (required)", 0, 0, NULL},
    {"w", 0, SF_OPT_INT, &g.w, "W", "lane width (default: the chip's, 16)", SF_W_MIN, SF_W_MAX, NULL},
    {"mode", 0, SF_OPT_STR, &g.mode, "volume|z", "stream mode (volume)", 0, 0, NULL},
    {"seed", 0, SF_OPT_LONG, &g.seed, "S", "random seed (1)", 0, 9.2e18, NULL},
    {"out", 'o', SF_OPT_STR, &g.out, "FILE", "write one frame to FILE", 0, 0, NULL},
    {"block", 0, SF_OPT_INT, &g.block, "ID", "with --out: the block id in the header (-1)", -1, SF_KD_MAX_BLOCKS - 1,
     NULL},
    {"grid", 0, SF_OPT_STR, &g.grid, "G", "one frame per kept block of grid G, as P<block>.sfs", 0, 0, NULL},
    {"keep", 0, SF_OPT_STR, &g.keep, "MASK", "with --grid: the keep-mask (all)", 0, 0, NULL},
    {"dims", 0, SF_OPT_STR, &g.dims, "X,Y,Z", "with --grid: the volume each block's box is cut from (8 per block)",
     0, 0, NULL},
    {"prefix", 0, SF_OPT_STR, &g.prefix, "P", "with --grid: the file name prefix", 0, 0, NULL},
    {0},
};
static const sf_cmd gen_cmd = {"stream gen", "--size WxH (--out FILE | --grid G --prefix P) [options]",
                               "Random valid semiframes (C <= 1-T; Z: colour 0 at Z = all ones).\n", gen_opts, 0, 0,
                               NULL, NULL};

/* A file written whole or not at all: FILE.tmp first, renamed when complete. */
static int write_atomic(const char *path, const sf_frame *f, sf_err *err)
{
    char tmp[4200];
    snprintf(tmp, sizeof tmp, "%.4000s.tmp", path);
    if (sf_out_stream(tmp, f, err)) {
        remove(tmp);
        return -1;
    }
    if (rename(tmp, path)) {
        remove(tmp);
        return sf_err_set(err, "%s: cannot rename %s to it", path, tmp);
    }
    return 0;
}

static int gen_grid(int width, int height, sf_mode mode, sf_err *err)
{
    int grid[3], have_mask, dims[3];
    if (sf_kd_parse_grid(g.grid, grid, err))
        return -1;
    int nb = grid[0] * grid[1] * grid[2];
    unsigned char *keep = malloc((size_t)nb);
    if (!keep)
        return sf_err_set(err, "--grid %s: out of memory", g.grid);
    if (sf_kd_parse_keep(g.keep, nb, keep, &have_mask, err)) {
        free(keep);
        return -1;
    }
    for (int a = 0; a < 3; a++)
        dims[a] = 8 * grid[a];
    char tail;
    if (g.dims && (sscanf(g.dims, "%d,%d,%d%c", &dims[0], &dims[1], &dims[2], &tail) != 3 || dims[0] < 1 ||
                   dims[1] < 1 || dims[2] < 1)) {
        free(keep);
        return sf_err_set(err, "--dims '%s': expected X,Y,Z voxel counts", g.dims);
    }
    int rc = 0;
    for (int b = 0; b < nb && !rc; b++) {
        if (!keep[b])
            continue;
        char path[4200];
        sf_frame f;
        snprintf(path, sizeof path, "%.4000s%d.sfs", g.prefix, b);
        if (sf_frame_random(&f, width, height, g.w, mode, (unsigned long long)g.seed * 1000003ull + (unsigned)b, b,
                            err))
            rc = -1;
        else {
            sf_kd_block_box(grid, dims, b, f.lo, f.hi);
            rc = write_atomic(path, &f, err);
            sf_frame_free(&f);
        }
    }
    free(keep);
    return rc;
}

static int gen(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, width = 0, height = 0, rc = sf_opt_parse(&gen_cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    char tail;
    if (!g.size || sscanf(g.size, "%dx%d%c", &width, &height, &tail) != 2 || width < 1 || height < 1 ||
        width > SF_FRAME_MAX_DIM || height > SF_FRAME_MAX_DIM)
        return sf_opt_usage_error(&gen_cmd, "--size '%s': expected WIDTHxHEIGHT, each 1..%d", g.size ? g.size : "",
                                  SF_FRAME_MAX_DIM);
    sf_mode mode = SF_MODE_VOLUME;
    if (g.mode && !strcmp(g.mode, "z"))
        mode = SF_MODE_Z;
    else if (g.mode && strcmp(g.mode, "volume"))
        return sf_opt_usage_error(&gen_cmd, "--mode '%s': expected volume or z", g.mode);
    if (!g.out == !g.grid || (g.grid && !g.prefix))
        return sf_opt_usage_error(&gen_cmd, "give either --out FILE or --grid G --prefix P (--help)");
    sf_err err;
    if (g.grid)
        return gen_grid(width, height, mode, &err) ? sf_opt_fail(&gen_cmd, &err) : SF_EXIT_OK;
    sf_frame f;
    if (sf_frame_random(&f, width, height, g.w, mode, (unsigned long long)g.seed, g.block, &err))
        return sf_opt_fail(&gen_cmd, &err);
    rc = write_atomic(g.out, &f, &err) ? sf_opt_fail(&gen_cmd, &err) : SF_EXIT_OK;
    sf_frame_free(&f);
    return rc;
}

/* ---------------------------------------------------------------- png */

static struct {
    const char *bg, *out;
    int round;
} pg = {.round = SF_ROUND_DEFAULT};

static const sf_opt png_opts[] = {
    {"background", 0, SF_OPT_STR, &pg.bg, "R,G,B", "background colour, each in [0,1] (0,0,0)", 0, 0, NULL},
    {"round", 0, SF_OPT_INT, &pg.round, "0|1", "rounding of the background composite (1)", 0, 1, NULL},
    {"out", 'o', SF_OPT_STR, &pg.out, "PNG", "output file (default FILE with .png for .sfs)", 0, 0, NULL},
    {0},
};
static const sf_cmd png_cmd = {"stream png", "FILE.sfs [--background R,G,B] [--out PNG]",
                               "A picture of any stream (a leaf, a root, a composite; volume or Z mode): the\n"
                               "stream over an opaque background, composited with the chip's operator\n"
                               "(sf_frame_background), as 8-bit RGB.\n",
                               png_opts, 1, 1, NULL, NULL};

static int png(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&png_cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    double bg[3] = {0, 0, 0};
    char tail;
    if (pg.bg && (sscanf(pg.bg, "%lf,%lf,%lf%c", &bg[0], &bg[1], &bg[2], &tail) != 3 || !(bg[0] >= 0 && bg[0] <= 1) ||
                  !(bg[1] >= 0 && bg[1] <= 1) || !(bg[2] >= 0 && bg[2] <= 1)))
        return sf_opt_usage_error(&png_cmd, "--background '%s': expected R,G,B, each in [0,1]", pg.bg);
    char out[4200];
    size_t n = strlen(args[0]);
    if (pg.out)
        snprintf(out, sizeof out, "%s", pg.out);
    else if (n > 4 && !strcmp(args[0] + n - 4, ".sfs"))
        snprintf(out, sizeof out, "%.*s.png", (int)(n - 4), args[0]);
    else
        snprintf(out, sizeof out, "%.4000s.png", args[0]);
    sf_frame f;
    sf_err err;
    if (sf_stream_read(args[0], &f, &err))
        return sf_opt_fail(&png_cmd, &err);
    rc = sf_out_display(out, &f, bg, pg.round, NULL, &err) ? sf_opt_fail(&png_cmd, &err) : SF_EXIT_OK;
    if (!rc)
        printf("%s: %dx%d %s stream over background %g,%g,%g -> %s\n", args[0], f.width, f.height,
               f.mode == SF_MODE_Z ? "Z" : "volume", bg[0], bg[1], bg[2], out);
    sf_frame_free(&f);
    return rc;
}

/* ---------------------------------------------------------------- main */

static const sf_cmd stream_cmd = {"stream", "info|diff|gen|png [options] (stream CMD --help for each)",
                                  "Look inside semiframe stream files (docs/formats.md).\n"
                                  "  info   header, lane ranges, stream-rule violations\n"
                                  "  diff   compare two streams pixel by pixel\n"
                                  "  gen    random valid semiframes\n"
                                  "  png    a stream over a background as a PNG\n",
                                  no_opts, 0, 1, NULL, NULL};

int main(int argc, char **argv)
{
    static const struct { const char *name; int (*run)(int, char **); } sub[] = {
        {"info", info}, {"diff", diff}, {"gen", gen}, {"png", png}};
    if (argc >= 2 && argv[1][0] != '-')
        for (size_t i = 0; i < sizeof sub / sizeof sub[0]; i++)
            if (!strcmp(argv[1], sub[i].name))
                return sub[i].run(argc - 1, argv + 1);
    const char *args[2];
    int nargs, rc = sf_opt_parse(&stream_cmd, argc < 2 ? argc : 2, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    if (argc < 2)
        return sf_opt_usage_error(&stream_cmd, "missing command: info, diff, gen or png (--help)");
    return sf_opt_usage_error(&stream_cmd, "unknown command '%s': info, diff, gen or png (--help)", argv[1]);
}
