/* sf_net.h — a gate-level netlist for fault simulation (docs/fault.md).
 *
 * Read from Yosys's JSON (write_json) of one flattened module made of Yosys's internal
 * simple gates and positive-edge D flip-flops:
 *   $_BUF_ $_NOT_ $_AND_ $_NAND_ $_OR_ $_NOR_ $_XOR_ $_XNOR_ $_ANDNOT_ $_ORNOT_
 *   $_MUX_ $_NMUX_ $_AOI3_ $_OAI3_ $_AOI4_ $_OAI4_   (combinational)
 *   $_DFF_P_                                          (all on the one clock input)
 * (syn/sf_gates.sh makes the chip's; a standard-cell netlist flattened through its
 * liberty functions becomes the same gates, docs/fault.md). Any other cell type, a
 * second clock, a combinational loop or a net with two drivers is an error naming it.
 *
 * A net is one bit. Nets 0, 1, 2 are the constants 0, 1 and x; every other net has one
 * driver: an input port bit, a gate output or a flip-flop output. A net's readers are
 * gate input pins, flip-flop D pins and output port bits (its fanout). Gates are kept in
 * topological order (every gate after the gates driving its inputs); level 0 is the
 * input ports, constants and flip-flop outputs.
 */
#ifndef SF_NET_H
#define SF_NET_H

#include <stdint.h>

#include "sf_err.h"

typedef enum {
    SF_G_BUF, SF_G_NOT, SF_G_AND, SF_G_NAND, SF_G_OR, SF_G_NOR, SF_G_XOR, SF_G_XNOR, SF_G_ANDNOT, SF_G_ORNOT,
    SF_G_MUX,  /* Y = S ? B : A; pins A B S */
    SF_G_NMUX, /* Y = !(S ? B : A) */
    SF_G_AOI3, /* Y = !((A & B) | C) */
    SF_G_OAI3, /* Y = !((A | B) & C) */
    SF_G_AOI4, /* Y = !((A & B) | (C & D)) */
    SF_G_OAI4, /* Y = !((A | B) & (C | D)) */
    SF_G_NTYPES
} sf_gate_type;

enum { SF_NET_C0 = 0, SF_NET_C1 = 1, SF_NET_CX = 2 };
enum { SF_DRV_CONST, SF_DRV_PI, SF_DRV_GATE, SF_DRV_FF };
/* a reader of a net */
enum { SF_RD_GATE, SF_RD_FF, SF_RD_PO };

typedef struct sf_gate {
    uint8_t type, nin;
    int in[4];
    int out;
    int level;
    int cell; /* index into sf_net.cell_name */
} sf_gate;

typedef struct sf_ff {
    int d, q;
    int cell;
} sf_ff;

typedef struct sf_reader {
    uint8_t kind; /* SF_RD_* */
    uint8_t pin;  /* gate input pin 0..3 */
    int idx;      /* gate, flip-flop or output bit */
} sf_reader;

typedef struct sf_port {
    char *name;
    int width;
    int first; /* index of bit 0 in pi_net[] (inputs) or po_net[] (outputs) */
} sf_port;

typedef struct sf_net {
    int nnets, ngates, nffs, npi, npo;
    sf_gate *gate; /* topological order */
    sf_ff *ff;
    int *pi_net;    /* input port bits (clock excluded) */
    int *po_net;    /* output port bits */
    sf_port *in_port, *out_port;
    int nin_ports, nout_ports;
    /* per net */
    uint8_t *drv_kind;
    int *drv_idx;   /* gate, flip-flop or input bit */
    int *rd_start;  /* readers of net n: rd[rd_start[n] .. rd_start[n+1]) */
    sf_reader *rd;
    char **net_name; /* a name for each net ("sig[3]"), NULL while unnamed */
    int *net_public; /* 1 when the name is a public (not Yosys-generated) one */
    long *ybit;      /* the net's bit number in the JSON file (-1 for the constants) */
    char **cell_name;
    int ncells;
    int maxlevel;
    char *top; /* module name */
} sf_net;

/* Read a Yosys JSON netlist. top: the module (NULL: the only one, or the one marked
 * top). clock: the clock input's name (NULL: "clk"). 0 or -1 with err. */
int sf_net_read_json(const char *path, const char *top, const char *clock, sf_net *n, sf_err *err);
void sf_net_free(sf_net *n);

/* The name of net i: its own or, for a generated net, "<name of a named net it feeds>~" ... */
const char *sf_net_name(const sf_net *n, int net);
/* The readers of net i. */
static inline int sf_net_fanout(const sf_net *n, int net) { return n->rd_start[net + 1] - n->rd_start[net]; }

const char *sf_gate_type_name(int type);
/* Evaluate gate type t on inputs in[] (0/1), two-valued. */
int sf_gate_eval2(int type, const int *in);

/* Index of an input/output port by name, -1 if none. */
int sf_net_in_port(const sf_net *n, const char *name);
int sf_net_out_port(const sf_net *n, const char *name);

#endif
