/* sf_rtl.h — a scene's leaves through the Verilator chip tree (docs/sim.md, "What it
 * does"): build (or find in the cache) the tree of exactly the modelled blocks with
 * tb/tree_build.sh, run its harness on the leaf streams, read back its report.
 *
 * Both run as child processes, found through sf_paths (the source tree or the install),
 * so the calling program stays plain C and works from any directory; builds are kept
 * in the cache directory (build/tree/ in a source tree).
 */
#ifndef SF_RTL_H
#define SF_RTL_H

#include "sf_err.h"
#include "sf_pipeline.h"

typedef struct sf_rtl_opts {
    int stalls;                /* random leaf gaps and root backpressure */
    unsigned long seed;        /* their seed */
    const char *trace;         /* FST path for a wave dump (NULL: none); the build is then plain */
    long trace_first, trace_last; /* root pixels whose beats the dump covers */
    int progress;              /* step lines on stderr */
} sf_rtl_opts;

typedef struct sf_rtl_result {
    long long pixels, cycles, latency;
    double pixels_per_cycle;
    long long harness_mismatches, lost, duplicated, extra;
    int stat_sat, stat_sync_err, flags_bad;
    long long trace_start_time, trace_root_time; /* dump times: the dump's first clock, the
                                                  * window's first root beat (-1: none) */
    double build_ms, sim_ms, harness_wall_ms;
    int build_cached;          /* the binary was older than the run */
    char key[128];             /* the build's cache key */
    char binary[4096];         /* the harness binary */
} sf_rtl_result;

/* Run the leaves (leaf_paths[i] = the stream of kd leaf i) through the tree; the root
 * stream goes to root_path, the harness's report to out_dir/harness.json. Fails when
 * the build or the harness fails to run; the comparison's figures are in *rr. */
int sf_rtl_run(const sf_pipeline *r, const sf_rtl_opts *o, char *const *leaf_paths, const char *root_path,
               const char *out_dir, sf_rtl_result *rr, sf_err *err);

#endif
