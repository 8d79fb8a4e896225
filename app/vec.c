/* vec.c — `semiframe vec`: check vector sets (chip or tree) before they go to a replayer or
 * a tester (docs/vectors.md, "Checking a vector set").
 *
 * For each directory: meta.txt, in.hex and exp.hex are read and checked against the
 * format (vectors/sf_vec.h): keys and ranges, line lengths, digits, separators, the
 * cycle count of both files and the output-beat count. A good set prints one summary
 * line; a bad one gives one line "<dir>/<file>[:<line>]: <problem>" on stderr, and the
 * exit status is 1 (2 for bad usage). */
#include <stdio.h>
#include <string.h>

#include "sf_err.h"
#include "sf_vec.h"

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: semiframe vec [--quiet] DIR...\n"
            "Check vector sets, chip or tree (DIR/meta.txt, DIR/in.hex, DIR/exp.hex; docs/vectors.md).\n"
            "\n"
            "  --quiet   print nothing for a good set\n"
            "  --help    this text\n"
            "A good set prints one line: its kind and parameters, cycles, output beats (handshakes),\n"
            "don't-care digits and x inputs; a bad one gives one line naming the file (and line)\n"
            "and the problem on stderr. Exit status 0 when every set is good, 1 if one is not,\n"
            "2 for bad usage.\n");
}

int main(int argc, char **argv)
{
    int quiet = 0, first = 1, ndirs = 0, bad = 0;
    for (; first < argc && argv[first][0] == '-'; first++) {
        if (!strcmp(argv[first], "--help") || !strcmp(argv[first], "-h")) {
            usage(stdout);
            return 0;
        }
        if (!strcmp(argv[first], "--quiet")) {
            quiet = 1;
            continue;
        }
        fprintf(stderr, "vec: %s: unknown option (--help)\n", argv[first]);
        return 2;
    }
    for (int i = first; i < argc; i++) {
        sf_vec_info v;
        sf_err err;
        ndirs++;
        if (sf_vec_read(argv[i], &v, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            bad = 1;
            continue;
        }
        if (quiet)
            continue;
        if (v.tree)
            printf("%s: tree of %d leaves, %d chips, W=%d ROUND=%d", argv[i], v.n, v.nc, v.w, v.round);
        else
            printf("%s: chip, W=%d ROUND=%d MUL_LEVELS=%d OUT_DEPTH=%d", argv[i], v.w, v.round, v.mul_levels,
                   v.out_depth);
        printf(", %ld cycles, %ld output handshakes, %ld don't-care digits, %ld x inputs\n", v.cycles, v.beats_out,
               v.dont_care, v.x_inputs);
    }
    if (!ndirs) {
        fprintf(stderr, "vec: no vector set given (--help)\n");
        return 2;
    }
    return bad;
}
