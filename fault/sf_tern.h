/* sf_tern.h — three-valued logic on 64 machines at once (docs/fault.md, "Model").
 *
 * A value is a pair of words (z, o): in lane k, z = 1 means the net is 0, o = 1 means
 * it is 1, neither means X (unknown). Both set never occurs. Every gate function is
 * the exact three-valued extension of its Boolean function for AND/OR/NOT and their
 * compositions, and for MUX it keeps a known output when both data inputs agree
 * (S = X, A = B = 1 gives 1), as a transmission-gate multiplexer does.
 */
#ifndef SF_TERN_H
#define SF_TERN_H

#include <stdint.h>

#include "sf_net.h"

typedef struct sf_tv {
    uint64_t z, o;
} sf_tv;

static inline sf_tv sf_tv_not(sf_tv a) { return (sf_tv){a.o, a.z}; }
static inline sf_tv sf_tv_and(sf_tv a, sf_tv b) { return (sf_tv){a.z | b.z, a.o & b.o}; }
static inline sf_tv sf_tv_or(sf_tv a, sf_tv b) { return (sf_tv){a.z & b.z, a.o | b.o}; }
static inline sf_tv sf_tv_xor(sf_tv a, sf_tv b)
{
    return (sf_tv){(a.z & b.z) | (a.o & b.o), (a.o & b.z) | (a.z & b.o)};
}
static inline sf_tv sf_tv_mux(sf_tv a, sf_tv b, sf_tv s)
{
    return (sf_tv){(s.z & a.z) | (s.o & b.z) | (a.z & b.z), (s.z & a.o) | (s.o & b.o) | (a.o & b.o)};
}

static inline sf_tv sf_tv_gate(int type, const sf_tv *v)
{
    switch (type) {
    case SF_G_BUF: return v[0];
    case SF_G_NOT: return sf_tv_not(v[0]);
    case SF_G_AND: return sf_tv_and(v[0], v[1]);
    case SF_G_NAND: return sf_tv_not(sf_tv_and(v[0], v[1]));
    case SF_G_OR: return sf_tv_or(v[0], v[1]);
    case SF_G_NOR: return sf_tv_not(sf_tv_or(v[0], v[1]));
    case SF_G_XOR: return sf_tv_xor(v[0], v[1]);
    case SF_G_XNOR: return sf_tv_not(sf_tv_xor(v[0], v[1]));
    case SF_G_ANDNOT: return sf_tv_and(v[0], sf_tv_not(v[1]));
    case SF_G_ORNOT: return sf_tv_or(v[0], sf_tv_not(v[1]));
    case SF_G_MUX: return sf_tv_mux(v[0], v[1], v[2]);
    case SF_G_NMUX: return sf_tv_not(sf_tv_mux(v[0], v[1], v[2]));
    case SF_G_AOI3: return sf_tv_not(sf_tv_or(sf_tv_and(v[0], v[1]), v[2]));
    case SF_G_OAI3: return sf_tv_not(sf_tv_and(sf_tv_or(v[0], v[1]), v[2]));
    case SF_G_AOI4: return sf_tv_not(sf_tv_or(sf_tv_and(v[0], v[1]), sf_tv_and(v[2], v[3])));
    case SF_G_OAI4: return sf_tv_not(sf_tv_and(sf_tv_or(v[0], v[1]), sf_tv_or(v[2], v[3])));
    }
    return (sf_tv){0, 0};
}

/* Lanes m forced to stuck value sa. */
static inline sf_tv sf_tv_force(sf_tv v, uint64_t m0, uint64_t m1)
{
    uint64_t m = m0 | m1;
    return (sf_tv){(v.z & ~m) | m0, (v.o & ~m) | m1};
}

#endif
