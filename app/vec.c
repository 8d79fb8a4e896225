/* vec.c — `semiframe vec`: check vector sets (chip or tree) before they go to a replayer or
 * a tester (docs/vectors.md, "Checking a vector set").
 *
 * For each directory: meta.txt, in.hex and exp.hex are read and checked against the
 * format (vectors/sf_vec.h): keys and ranges, the IN/OUT field lists against the kind's
 * ports, every line against the lists (length, digits, separators), the cycle count of
 * both files and the output-beat count. A good set prints one summary
 * line; a bad one gives one line "<dir>/<file>[:<line>]: <problem>" on stderr, and the
 * exit status is 1 (2 for bad usage). */
#include <stdio.h>
#include <string.h>

#include "sf_err.h"
#include "sf_opt.h"
#include "sf_vec.h"

static int quiet;
static const sf_opt opts[] = {
    {"quiet", 'q', SF_OPT_FLAG, &quiet, NULL, "print nothing for a good set", 0, 0, NULL},
    {0},
};
static const sf_cmd cmd = {"vec", "[--quiet] DIR...",
                           "Check vector sets, chip or tree (DIR/meta.txt, DIR/in.hex, DIR/exp.hex; docs/vectors.md).\n",
                           opts, 1, -1,
                           "A good set prints one line: its kind and parameters, fields a line (in + out), cycles,\n"
                           "output beats (handshakes),\n"
                           "don't-care digits and x inputs; a bad one gives one line naming the file (and line)\n"
                           "and the problem on stderr. Exit status 0 when every set is good, 1 if one is not,\n"
                           "2 for bad usage.\n", NULL};

int main(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    for (int i = 0; i < nargs; i++) {
        sf_vec_info v;
        sf_err err;
        if (sf_vec_read(args[i], &v, &err)) {
            rc = sf_opt_fail(&cmd, &err);
            continue;
        }
        if (quiet)
            continue;
        if (v.tree)
            printf("%s: tree of %d leaves, %d chips, W=%d ROUND=%d TAG_W=%d LEAF_TU=%d", args[i], v.n, v.nc, v.w,
                   v.round, v.tag_w, v.leaf_tu);
        else
            printf("%s: chip, W=%d ROUND=%d MUL_LEVELS=%d OUT_DEPTH=%d TAG_W=%d PASS_W=%d", args[i], v.w, v.round,
                   v.mul_levels, v.out_depth, v.tag_w, v.pass_w);
        printf(", %d + %d fields", v.in_fields, v.out_fields);
        printf(", %ld cycles, %ld output handshakes, %ld don't-care digits, %ld x inputs\n", v.cycles, v.beats_out,
               v.dont_care, v.x_inputs);
    }
    return rc;
}
