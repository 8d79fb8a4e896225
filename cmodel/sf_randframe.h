/* sf_randframe.h — random valid semiframes, for the tree's tests, the tree harness
 * and `semiframe stream gen`.
 *
 * Deterministic from a 64-bit seed (splitmix64), so a failing case is replayed by
 * its seed. Volume mode frames satisfy the chip's invariant C <= 1.0 - T on every
 * channel and lean on the values where the arithmetic has edges: a share of
 * identity pixels (C=0, T=1.0), opaque pixels (T=0), and pixels on the invariant's
 * boundary (C = 1.0 - T exactly). Z-mode frames draw depths from a small set so
 * that ties (which the front input must win) happen often, plus 0 and the maximum.
 */
#ifndef SF_RANDFRAME_H
#define SF_RANDFRAME_H

#include <stdint.h>

#include "sf_err.h"
#include "sf_frame.h"

/* splitmix64: the next value of the generator whose state is *s. */
uint64_t sf_rand_next(uint64_t *s);
/* Uniform in [0, n) for n >= 1. */
uint32_t sf_rand_below(uint64_t *s, uint32_t n);

/* Initialize f as a width x height random frame of lane width w and the given mode;
 * block is stored in the frame (its header's block id). */
int sf_frame_random(sf_frame *f, int width, int height, int w, sf_mode mode, uint64_t seed, int block, sf_err *err);

#endif
