/* trade.c — `semiframe trade`: the speed-for-accuracy study of one scene
 * (study/sf_trade.h, docs/trade.md). */
#include <unistd.h>

#include "sf_opt.h"
#include "sf_trade.h"

static struct {
    int use_default, progress, reps, gt_div;
    sf_opt_list sets;
    const char *out, *only, *icarus;
} o = {.reps = 3, .gt_div = 8};

static const sf_opt opts[] = {
    {"default", 0, SF_OPT_FLAG, &o.use_default, NULL, "the built-in scene", 0, 0, NULL},
    {"set", 0, SF_OPT_LIST, &o.sets, "S.K=V", "override a scene key before the study (repeatable)", 0, 0, NULL},
    {"out", 'o', SF_OPT_STR, &o.out, "DIR", "output directory (created); required", 0, 0, NULL},
    {"reps", 0, SF_OPT_INT, &o.reps, "N", "timed renders per point, median reported (3)", 1, 64, NULL},
    {"gt-div", 0, SF_OPT_INT, &o.gt_div, "N", "ground-truth step = scene step / N (8)", 8, 64, NULL},
    {"only", 0, SF_OPT_STR, &o.only, "LIST", "comma list of studies: renderer,chip,blocks,levels (all)", 0, 0, NULL},
    {"icarus", 0, SF_OPT_STR, &o.icarus, "DIR",
     "instead of the studies: write the scene's quantized leaves, the C model's\n"
     "root and the bench parameters for scripts/trade/icarus_tree_tb.v", 0, 0, NULL},
    {"progress", 0, SF_OPT_FLAG, &o.progress, NULL, "progress lines on stderr (default: when it is a terminal)", 0, 0,
     NULL},
    {0},
};

static const sf_cmd cmd = {"trade", "(SCENE.ini | --default) --out DIR [options]",
                           "Measure each speed/accuracy knob of a scene against a double-precision,\n"
                           "single-block, fine-step ground truth; write TSV tables and trade.md into DIR.\n",
                           opts, 0, 1, NULL, NULL};

int main(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    if (o.icarus && !o.out)
        o.out = o.icarus;
    if ((nargs == 1) == o.use_default || !o.out)
        return sf_opt_usage_error(&cmd, "give one scene file or --default, and --out DIR (--help)");
    sf_err err = {{0}};
    sf_scene sc;
    if (sf_scene_open(nargs ? args[0] : NULL, o.sets.v, o.sets.n, &sc, &err))
        return sf_opt_fail(&cmd, &err);
    sf_trade_opts t = {&sc, o.out, o.reps, o.gt_div, o.only, o.icarus, o.progress || isatty(2)};
    return sf_trade_run(&t, &err) ? sf_opt_fail(&cmd, &err) : SF_EXIT_OK;
}
