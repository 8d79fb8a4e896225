/* sf_inject.h — a netlist in which chosen stuck-at faults can be switched on, for an
 * independent simulator to replay them (docs/fault.md, "Cross-check").
 *
 * Works on the Yosys JSON itself (not on sf_net): fault k's site is rewired through a
 * new $_MUX_ cell fault_mux_<k> (A = the site's net, B = the stuck value, S = bit k of a
 * new undriven wire fault_sel), so that fault_sel = 0 is the good netlist and
 * fault_sel = 1 << k the netlist with fault k. A site is written as sf_fault_site gives
 * it: "stem BIT" (every cell input and output port bit reading the JSON bit), "pin BIT
 * CELL PIN" (one cell input), "port BIT PORT INDEX" (one output port bit).
 */
#ifndef SF_INJECT_H
#define SF_INJECT_H

#include "sf_err.h"

/* in -> out with the n faults sites[k] stuck at sa[k]. */
int sf_inject_json(const char *in, const char *out, const char *const *sites, const int *sa, int n, sf_err *err);

#endif
