/* vec.c — `semiframe vec`: check vector sets (chip or tree) and their STIL files before they
 * go to a replayer or a tester, and convert between the two (docs/vectors.md, "Checking a
 * vector set", "STIL").
 *
 * For each directory: meta.txt, in.hex and exp.hex are read and checked against the
 * format (vectors/sf_vec.h): keys and ranges, the IN/OUT field lists against the kind's
 * ports, every line against the lists (length, digits, separators), the cycle count of
 * both files and the output-beat count. A good set prints one summary
 * line; a bad one gives one line "<dir>/<file>[:<line>]: <problem>" on stderr, and the
 * exit status is 1 (2 for bad usage). */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "sf_err.h"
#include "sf_opt.h"
#include "sf_stil.h"
#include "sf_vec.h"

static int quiet;
static const char *stil_out, *from_stil;
static const sf_opt opts[] = {
    {"quiet", 'q', SF_OPT_FLAG, &quiet, NULL, "print nothing for a good set", 0, 0, NULL},
    {"stil", 0, SF_OPT_STR, &stil_out, "FILE", "write the set DIR as STIL (IEEE 1450) to FILE", 0, 0, NULL},
    {"from-stil", 0, SF_OPT_STR, &from_stil, "DIR", "write the set a STIL FILE holds to DIR (checked)", 0, 0, NULL},
    {0},
};
static const sf_cmd cmd = {"vec", "[--quiet] DIR|FILE.stil... | --stil FILE DIR | --from-stil DIR FILE.stil",
                           "Check vector sets, chip or tree (DIR/meta.txt, DIR/in.hex, DIR/exp.hex), and STIL files\n"
                           "of them; write a set as STIL, or a STIL file back as a set (docs/vectors.md).\n",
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
    sf_err err;
    if ((stil_out || from_stil) && nargs != 1)
        return sf_opt_usage_error(&cmd, "--stil and --from-stil take one set (--help)");
    if (stil_out && from_stil)
        return sf_opt_usage_error(&cmd, "--stil or --from-stil, not both");
    if (stil_out) {
        if (sf_stil_write(args[0], stil_out, &err))
            return sf_opt_fail(&cmd, &err);
        if (!quiet)
            printf("%s: wrote %s\n", args[0], stil_out);
        return 0;
    }
    for (int i = 0; i < nargs; i++) {
        sf_vec_info v;
        struct stat st;
        int stil = from_stil || (stat(args[i], &st) == 0 && !S_ISDIR(st.st_mode));
        if (stil ? sf_stil_read(args[i], from_stil, &v, &err) : sf_vec_read(args[i], &v, &err)) {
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
        printf(", %ld cycles, %ld output handshakes, %ld don't-care digits, %ld x inputs", v.cycles, v.beats_out,
               v.dont_care, v.x_inputs);
        printf("; tester cycle %ld ps, clock rise %ld ps, drive %ld ps, strobe %ld ps%s%s\n", v.timing.period_ps,
               v.timing.clk_rise_ps, v.timing.drive_ps, v.timing.strobe_ps, stil ? " (STIL)" : "",
               from_stil ? "; wrote the set" : "");
    }
    return rc;
}
