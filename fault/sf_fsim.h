/* sf_fsim.h — parallel-fault sequential fault simulation of a vector set on a netlist
 * (docs/fault.md, "Simulator").
 *
 * Cycle by cycle: the good machine is simulated alone (three-valued, every gate); then
 * every fault that can differ from it this cycle (its flip-flops hold other values than
 * the good machine's, or its site's good value is not its stuck value) is simulated,
 * 64 faults a word, event-driven from the sites and the differing flip-flops through
 * the gates in level order; a fault is detected when a compared output bit (the set's
 * exp.hex digit is not x) is known in the faulty machine and differs from the expected
 * value, and dropped then. Each fault keeps only its flip-flops that differ from the
 * good machine. Every flip-flop of every machine starts X; the three-valued model never
 * counts an X as a detection. Threads split the faults; each runs its own good machine.
 * With opts.split, a second pass splits on the power-up values of the few flip-flops
 * fed by an undetected fault's site when it reached an output as X (sf_fsim.c).
 */
#ifndef SF_FSIM_H
#define SF_FSIM_H

#include "sf_err.h"
#include "sf_fault.h"
#include "sf_net.h"
#include "sf_vec.h"

typedef struct sf_fsim_opts {
    int threads;          /* >= 1 */
    const char *progress; /* a label: a progress line on stderr every second; NULL: none */
    int split;            /* 1: the power-up case split for faults that reached an output as X */
} sf_fsim_opts;

typedef struct sf_fsim_result {
    long cycles;
    long *det;          /* per fault (index into fl->f; filled for the simulated ones): cycle of
                         * detection, -1 undetected */
    unsigned char *pot; /* 1: an X reached a compared output where the expected bit is known */
    unsigned char *split; /* 1: detected by the power-up case split (each assignment of the
                           * power-up values of the flip-flops its site feeds) */
    long split_detected;
    long good_bits;     /* compared bits */
    long good_mismatch; /* compared bits where the good machine differs (0/1/X) from exp.hex */
    char first_mismatch[300];
    long long gate_evals; /* faulty-machine gate evaluations (words of 64) */
    long long fault_cycles; /* faults x cycles simulated (a dropped fault stops counting) */
    double seconds;
} sf_fsim_result;

/* Simulate the faults which[0..nwhich-1] (indices into fl->f) on the set. The set's
 * IN fields must be the netlist's inputs (clock excepted) and its OUT fields its
 * outputs, by name and width. r->det and r->pot are allocated for fl->n faults. */
int sf_fsim_run(const sf_net *n, const sf_flist *fl, const int *which, int nwhich, const sf_vec_set *vs,
                const sf_fsim_opts *o, sf_fsim_result *r, sf_err *err);
void sf_fsim_result_free(sf_fsim_result *r);

#endif
