/* stream.c — `semiframe stream`: look inside semiframe stream files (docs/formats.md).
 *
 *   info FILE...   header, min/max of every lane, and in volume mode the pixels that
 *                  break the chip's invariant C <= 1.0 - T (which would saturate)
 *   diff A B       pixels that differ, the largest difference per lane, the first one
 *   gen ...        random valid semiframes (one file, or one per block of a grid)
 *
 * A file that is not a valid stream (bad magic, truncated, a lane above 2^W-1, ...)
 * gives one line "<file>: <problem>" on stderr and exit status 1 (2 for diff, which
 * like cmp keeps 1 for "they differ"). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_arith.h"
#include "sf_err.h"
#include "sf_frame.h"
#include "sf_kd.h"
#include "sf_randframe.h"

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: semiframe stream info [--check] FILE...\n"
            "       semiframe stream diff A B\n"
            "       semiframe stream gen --size WxH [--w W] [--mode volume|z] [--seed S]\n"
            "                            (--out FILE [--block ID] | --grid G [--keep MASK] [--dims X,Y,Z] --prefix P)\n"
            "\n"
            "info   print each file's header, the min and max of every lane, and (volume mode) the\n"
            "       count of pixels with C > 1.0 - T on some channel; --check exits 1 if there are any\n"
            "diff   compare two streams of the same shape; exit 0 if identical, 1 if not\n"
            "gen    random valid semiframes (C <= 1-T): one FILE, or P<block>.sfs for every kept block\n"
            "       of grid G, with each block's voxel box for a volume of --dims (default 8 per block)\n"
            "Errors name the file: \"<file>: <problem>\", exit status 1 (2 for bad usage).\n");
}

static int info(const char *path, int check, int *violations)
{
    sf_frame f;
    sf_err err;
    if (sf_stream_read(path, &f, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return -1;
    }
    uint32_t mn[4], mx[4], m = sf_max(f.w);
    for (int l = 0; l < 4; l++) {
        mn[l] = m;
        mx[l] = 0;
    }
    size_t n = sf_frame_pixels(&f), bad = 0, first_bad = 0;
    for (size_t i = 0; i < n; i++) {
        const uint32_t *p = f.px + i * SF_LANES;
        int v = 0;
        for (int l = 0; l < 4; l++) {
            if (p[l] < mn[l])
                mn[l] = p[l];
            if (p[l] > mx[l])
                mx[l] = p[l];
            if (l < 3 && f.mode == SF_MODE_VOLUME && p[l] > m - p[SF_LANE_T])
                v = 1;
        }
        if (v && bad++ == 0)
            first_bad = i;
    }
    const char *a = f.mode == SF_MODE_Z ? "Z" : "T";
    printf("%s: semiframe stream v%d, %dx%d, W=%d, %s mode, block %d, box [%d,%d)x[%d,%d)x[%d,%d), %zu pixels\n",
           path, SF_STREAM_VERSION, f.width, f.height, f.w, f.mode == SF_MODE_Z ? "Z" : "volume", f.block, f.lo[0],
           f.hi[0], f.lo[1], f.hi[1], f.lo[2], f.hi[2], n);
    printf("  lane  min       max\n");
    const char *names[4] = {"R", "G", "B", a};
    for (int l = 0; l < 4; l++)
        printf("  %-4s  %-8u  %-8u  (%.6f .. %.6f)\n", names[l], (unsigned)mn[l], (unsigned)mx[l],
               sf_unorm_to_double(mn[l], f.w), sf_unorm_to_double(mx[l], f.w));
    if (f.mode == SF_MODE_VOLUME) {
        printf("  invariant C <= 1-T: %zu violating pixels", bad);
        if (bad)
            printf(" (first at x=%zu y=%zu)", first_bad % (size_t)f.width, first_bad / (size_t)f.width);
        printf("\n");
    } else {
        printf("  invariant C <= 1-T: not applicable in Z mode\n");
    }
    *violations += bad > 0;
    (void)check;
    sf_frame_free(&f);
    return 0;
}

static int diff(const char *pa, const char *pb)
{
    sf_frame a, b;
    sf_err err;
    if (sf_stream_read(pa, &a, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    if (sf_stream_read(pb, &b, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        sf_frame_free(&a);
        return 2;
    }
    if (a.width != b.width || a.height != b.height || a.w != b.w || a.mode != b.mode) {
        fprintf(stderr, "%s: %dx%d W=%d %s mode, but %s is %dx%d W=%d %s mode\n", pb, b.width, b.height, b.w,
                b.mode ? "Z" : "volume", pa, a.width, a.height, a.w, a.mode ? "Z" : "volume");
        sf_frame_free(&a);
        sf_frame_free(&b);
        return 2;
    }
    size_t n = sf_frame_pixels(&a), ndiff = 0, first = 0;
    uint32_t maxd[4] = {0, 0, 0, 0};
    for (size_t i = 0; i < n; i++) {
        int d = 0;
        for (int l = 0; l < 4; l++) {
            uint32_t x = a.px[i * 4 + l], y = b.px[i * 4 + l], e = x > y ? x - y : y - x;
            if (e > maxd[l])
                maxd[l] = e;
            d |= e != 0;
        }
        if (d && ndiff++ == 0)
            first = i;
    }
    if (ndiff == 0) {
        printf("%s and %s: identical (%zu pixels)\n", pa, pb, n);
    } else {
        const uint32_t *x = a.px + first * 4, *y = b.px + first * 4;
        printf("%s and %s: %zu of %zu pixels differ; largest difference R %u G %u B %u A %u LSB; first at x=%zu "
               "y=%zu: %x %x %x %x vs %x %x %x %x\n",
               pa, pb, ndiff, n, (unsigned)maxd[0], (unsigned)maxd[1], (unsigned)maxd[2], (unsigned)maxd[3],
               first % (size_t)a.width, first / (size_t)a.width, x[0], x[1], x[2], x[3], y[0], y[1], y[2], y[3]);
    }
    sf_frame_free(&a);
    sf_frame_free(&b);
    return ndiff ? 1 : 0;
}

static int gen(int argc, char **argv)
{
    int width = 0, height = 0, w = 16, block = -1, have_dims = 0, dims[3] = {0, 0, 0};
    sf_mode mode = SF_MODE_VOLUME;
    unsigned long long seed = 1;
    const char *out = NULL, *grid_s = NULL, *keep_s = NULL, *prefix = NULL;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        if (i + 1 >= argc) {
            fprintf(stderr, "stream gen: %s: unknown option or missing value (--help)\n", a);
            return 2;
        }
        const char *v = argv[++i];
        char *end;
        errno = 0;
        if (!strcmp(a, "--size")) {
            if (sscanf(v, "%dx%d", &width, &height) != 2 || width < 1 || height < 1 || width > SF_FRAME_MAX_DIM ||
                height > SF_FRAME_MAX_DIM) {
                fprintf(stderr, "stream gen: --size '%s': expected WIDTHxHEIGHT, each 1..%d\n", v, SF_FRAME_MAX_DIM);
                return 2;
            }
        } else if (!strcmp(a, "--w")) {
            long x = strtol(v, &end, 10);
            if (errno || *end || x < SF_W_MIN || x > SF_W_MAX) {
                fprintf(stderr, "stream gen: --w '%s': expected %d..%d\n", v, SF_W_MIN, SF_W_MAX);
                return 2;
            }
            w = (int)x;
        } else if (!strcmp(a, "--mode")) {
            if (!strcmp(v, "volume"))
                mode = SF_MODE_VOLUME;
            else if (!strcmp(v, "z") || !strcmp(v, "Z"))
                mode = SF_MODE_Z;
            else {
                fprintf(stderr, "stream gen: --mode '%s': expected volume or z\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--seed")) {
            seed = strtoull(v, &end, 10);
            if (errno || *end || end == v) {
                fprintf(stderr, "stream gen: --seed '%s': expected an unsigned integer\n", v);
                return 2;
            }
        } else if (!strcmp(a, "--block")) {
            long x = strtol(v, &end, 10);
            if (errno || *end || x < -1 || x >= SF_KD_MAX_BLOCKS) {
                fprintf(stderr, "stream gen: --block '%s': expected -1..%d\n", v, SF_KD_MAX_BLOCKS - 1);
                return 2;
            }
            block = (int)x;
        } else if (!strcmp(a, "--dims")) {
            if (sscanf(v, "%d,%d,%d", &dims[0], &dims[1], &dims[2]) != 3 || dims[0] < 1 || dims[1] < 1 ||
                dims[2] < 1) {
                fprintf(stderr, "stream gen: --dims '%s': expected X,Y,Z voxel counts\n", v);
                return 2;
            }
            have_dims = 1;
        } else if (!strcmp(a, "--out")) {
            out = v;
        } else if (!strcmp(a, "--grid")) {
            grid_s = v;
        } else if (!strcmp(a, "--keep")) {
            keep_s = v;
        } else if (!strcmp(a, "--prefix")) {
            prefix = v;
        } else {
            fprintf(stderr, "stream gen: %s: unknown option (--help)\n", a);
            return 2;
        }
    }
    if (!width || (!out == !grid_s) || (grid_s && !prefix)) {
        fprintf(stderr, "stream gen: need --size and either --out FILE or --grid G --prefix P (--help)\n");
        return 2;
    }
    sf_err err;
    sf_frame f;
    if (out) {
        if (sf_frame_random(&f, width, height, w, mode, seed, block, &err) || sf_stream_write(out, &f, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
        sf_frame_free(&f);
        return 0;
    }
    int grid[3], have_mask;
    if (sf_kd_parse_grid(grid_s, grid, &err)) {
        fprintf(stderr, "stream gen: %s\n", err.msg);
        return 2;
    }
    int nb = grid[0] * grid[1] * grid[2];
    unsigned char *keep = malloc((size_t)nb);
    if (!keep || sf_kd_parse_keep(keep_s, nb, keep, &have_mask, &err)) {
        fprintf(stderr, "stream gen: %s\n", keep ? err.msg : "out of memory");
        free(keep);
        return 2;
    }
    if (!have_dims)
        for (int a = 0; a < 3; a++)
            dims[a] = 8 * grid[a];
    int rc = 0;
    for (int b = 0; b < nb && !rc; b++) {
        if (!keep[b])
            continue;
        char path[4096];
        snprintf(path, sizeof path, "%s%d.sfs", prefix, b);
        if (sf_frame_random(&f, width, height, w, mode, seed * 1000003ull + (unsigned long long)b, b, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            rc = 1;
            break;
        }
        sf_kd_block_box(grid, dims, b, f.lo, f.hi);
        if (sf_stream_write(path, &f, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            rc = 1;
        }
        sf_frame_free(&f);
    }
    free(keep);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 2 || !strcmp(argv[1], "--help") || !strcmp(argv[1], "-h")) {
        usage(argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    const char *cmd = argv[1];
    for (int i = 2; i < argc; i++)
        if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        }
    if (!strcmp(cmd, "info")) {
        int check = 0, first = 2, rc = 0, violations = 0;
        if (argc > 2 && !strcmp(argv[2], "--check")) {
            check = 1;
            first = 3;
        }
        if (first >= argc) {
            fprintf(stderr, "stream info: no file given (--help)\n");
            return 2;
        }
        for (int i = first; i < argc; i++)
            if (info(argv[i], check, &violations))
                rc = 1;
        return rc ? 1 : (check && violations ? 1 : 0);
    }
    if (!strcmp(cmd, "diff")) {
        if (argc != 4) {
            fprintf(stderr, "stream diff: expected two files (--help)\n");
            return 2;
        }
        return diff(argv[2], argv[3]); /* like cmp: 0 same, 1 different, 2 trouble */
    }
    if (!strcmp(cmd, "gen"))
        return gen(argc - 2, argv + 2);
    fprintf(stderr, "stream: unknown command '%s' (info, diff, gen; --help)\n", cmd);
    return 2;
}
