/* sf_trade.h — the speed-for-accuracy study of one scene (DESIGN.md "Speed for
 * accuracy", docs/trade.md): every knob of the renderer and the chip measured against
 * one ground truth, tables as TSV and a markdown section (trade.md) in the output. */
#ifndef SF_TRADE_H
#define SF_TRADE_H

#include "sf_err.h"
#include "sf_scene.h"

typedef struct sf_trade_opts {
    const sf_scene *sc;   /* a volume-mode scene */
    const char *out;      /* output directory (created) */
    int reps;             /* timed renders per point, median reported */
    int gt_div;           /* ground-truth step = scene step / gt_div (>= 8) */
    const char *only;     /* comma list of studies: renderer,chip,blocks,levels; NULL = all */
    const char *icarus;   /* instead of the studies: the scene's leaves, root and bench
                             parameters for scripts/trade/icarus_tree_tb.v, into this folder */
    int progress;         /* progress lines on stderr */
} sf_trade_opts;

int sf_trade_run(const sf_trade_opts *o, sf_err *err);

#endif
