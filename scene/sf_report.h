/* sf_report.h — report.json of `semiframe sim` (docs/sim.md, "report.json"): the scene,
 * the tree it needed, the RTL's figures against the C model, the error against the
 * float reference, the timings; and the one-screen summary printed from the same data.
 */
#ifndef SF_REPORT_H
#define SF_REPORT_H

#include <stdio.h>

#include "sf_err.h"
#include "sf_pipeline.h"
#include "sf_rtl.h"

typedef struct sf_sim_report {
    const sf_pipeline *run;
    const sf_rtl_result *rtl;  /* NULL: the RTL did not run (--model-only) */
    int stalls;
    long long mismatches;      /* root pixels where the RTL differs from the C model */
    long long first_mismatch;  /* -1: none */
    int model_sat;
    double model_ms, reference_ms;
    double max_err_lsb, psnr_db;
    const char *image, *root_stream, *report;
    const char *contact;  /* the contact sheet (NULL: none) */
} sf_sim_report;

/* Every check the run must pass: no mismatch, no lost, duplicated or extra beat, the
 * flags as the model says, no sync error. True when the RTL did not run. */
int sf_report_ok(const sf_sim_report *rep);

int sf_report_write(const char *path, const sf_sim_report *rep, sf_err *err);

/* The summary lines (docs/sim.md shows them). */
void sf_report_summary(FILE *fp, const sf_sim_report *rep);

#endif
