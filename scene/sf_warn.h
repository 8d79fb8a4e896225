/* sf_warn.h — what a rendered scene would otherwise get wrong without a word: a
 * transfer function whose opacity is zero over the volume's whole value range, an
 * isovalue outside it, a scene whose every block is empty. Each warning names the
 * scene and the volume's value range; the programs print them (sf_opt_warn) and go on.
 */
#ifndef SF_WARN_H
#define SF_WARN_H

#include "sf_pipeline.h"

#define SF_WARN_MAX 4

typedef struct sf_warnings {
    int n;
    char msg[SF_WARN_MAX][512];
} sf_warnings;

/* The warnings for a rendered pipeline (sf_pipeline_render). */
void sf_pipeline_warnings(const sf_pipeline *r, sf_warnings *w);

#endif
