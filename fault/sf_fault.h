/* sf_fault.h — single stuck-at faults of a netlist: the list, equivalence collapsing and
 * the faults proven untestable (docs/fault.md).
 *
 * Sites: every net (its stem, SA0 and SA1) and, where a net has more than one reader,
 * every reader (a gate input pin, a flip-flop D pin, an output port bit: its branch).
 * A reader of a net with one reader is the stem itself. Pins tied to a constant are
 * branches of the constant.
 *
 * Collapsing: faults whose faulty machines are the same machine are one class
 * (union-find): an input SA0 of AND / SA1 of OR is the output SA0 / SA1, NAND / NOR the
 * inverted output, BUF / NOT both ways, ANDNOT and ORNOT and AOI3 / OAI3 their
 * controlling inputs. Dominance is not used (docs/fault.md says why).
 *
 * Untestable faults (sf_fault_prove): from a three-valued reachability fixpoint of the
 * good machine after a reset (every input X, the reset X after its first cycle), a net
 * known to be c in every reachable state makes SA-c on it redundant; a net whose value
 * is X there and whose every path to an output port or a flip-flop ends at a gate input
 * blocked by such a constant (AND with a 0, a MUX select fixed the other way, ...) or
 * nowhere makes its faults redundant.
 */
#ifndef SF_FAULT_H
#define SF_FAULT_H

#include <stdint.h>

#include "sf_err.h"
#include "sf_net.h"

enum { SF_F_STEM, SF_F_BRANCH };
enum { SF_FS_UNDET, SF_FS_DET, SF_FS_REDUNDANT };
enum { SF_WHY_NONE, SF_WHY_CONST, SF_WHY_TIED, SF_WHY_UNOBS, SF_WHY_BLOCKED };

typedef struct sf_fault {
    int net;        /* the stem's net, or the net the branch reads */
    int rd;         /* branch: index of the reader in net.rd[]; -1 for a stem */
    uint8_t kind;   /* SF_F_STEM / SF_F_BRANCH */
    uint8_t sa;     /* 0 or 1 */
    uint8_t why;    /* SF_WHY_* when proven untestable */
    int rep;        /* the class's representative (itself when it is one) */
    int blocker;    /* SF_WHY_BLOCKED: a net whose constant blocks it (else -1) */
} sf_fault;

typedef struct sf_flist {
    sf_fault *f;
    int n;
    int nclass;  /* representatives */
    int *cls;    /* the representatives' indices, in simulation order */
    int8_t *tern; /* per net after sf_fault_prove: 0, 1, or -1 (X) in the reachable fixpoint */
} sf_flist;

/* Every stem and branch fault of n, collapsed (f[i].rep). */
int sf_fault_list(const sf_net *n, sf_flist *fl, sf_err *err);
void sf_fault_free(sf_flist *fl);

/* Mark the representatives proven untestable (why != NONE on every member of their
 * class); reset: the reset input's name (NULL: none, every state reachable). Returns
 * the number of classes proven. */
int sf_fault_prove(const sf_net *n, sf_flist *fl, const char *reset, sf_err *err);

/* "net sa0", "net -> cell.PIN sa1" (buf of len bytes). */
const char *sf_fault_name(const sf_net *n, const sf_flist *fl, int i, char *buf, size_t len);
/* The signal a fault sits on, for grouping: the net's name without its bit index and
 * the "nID~" prefix of generated nets. */
const char *sf_fault_signal(const sf_net *n, const sf_flist *fl, int i, char *buf, size_t len);
const char *sf_fault_why(int why);
/* Where the fault sits in the JSON file, as sf_inject_json reads it: "stem BIT",
 * "pin BIT CELL PIN", "port BIT PORT INDEX" (BIT a JSON bit number or 0 / 1 / x). */
const char *sf_fault_site(const sf_net *n, const sf_flist *fl, int i, char *buf, size_t len);

#endif
