/* sf_net.c — the gate-level netlist from Yosys JSON (see sf_net.h). */
#include "sf_net.h"

#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_file.h"

static const char *const TYPE_NAME[SF_G_NTYPES] = {"$_BUF_",    "$_NOT_",   "$_AND_",  "$_NAND_", "$_OR_",
                                                   "$_NOR_",    "$_XOR_",   "$_XNOR_", "$_ANDNOT_", "$_ORNOT_",
                                                   "$_MUX_",    "$_NMUX_",  "$_AOI3_", "$_OAI3_", "$_AOI4_",
                                                   "$_OAI4_"};
static const int TYPE_NIN[SF_G_NTYPES] = {1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 3, 3, 3, 3, 4, 4};
static const char *const PIN4[4] = {"A", "B", "C", "D"};
static const char *const PIN_MUX[3] = {"A", "B", "S"};

const char *sf_gate_type_name(int type) { return type >= 0 && type < SF_G_NTYPES ? TYPE_NAME[type] : "?"; }

int sf_gate_eval2(int t, const int *v)
{
    switch (t) {
    case SF_G_BUF: return v[0];
    case SF_G_NOT: return !v[0];
    case SF_G_AND: return v[0] & v[1];
    case SF_G_NAND: return !(v[0] & v[1]);
    case SF_G_OR: return v[0] | v[1];
    case SF_G_NOR: return !(v[0] | v[1]);
    case SF_G_XOR: return v[0] ^ v[1];
    case SF_G_XNOR: return !(v[0] ^ v[1]);
    case SF_G_ANDNOT: return v[0] & !v[1];
    case SF_G_ORNOT: return v[0] | !v[1];
    case SF_G_MUX: return v[2] ? v[1] : v[0];
    case SF_G_NMUX: return !(v[2] ? v[1] : v[0]);
    case SF_G_AOI3: return !((v[0] & v[1]) | v[2]);
    case SF_G_OAI3: return !((v[0] | v[1]) & v[2]);
    case SF_G_AOI4: return !((v[0] & v[1]) | (v[2] & v[3]));
    case SF_G_OAI4: return !((v[0] | v[1]) & (v[2] | v[3]));
    }
    return 0;
}

/* A pin's pin name for gate type t, input k. */
static const char *pin_name(int t, int k) { return t == SF_G_MUX || t == SF_G_NMUX ? PIN_MUX[k] : PIN4[k]; }

void sf_net_free(sf_net *n)
{
    free(n->gate);
    free(n->ff);
    free(n->pi_net);
    free(n->po_net);
    for (int i = 0; i < n->nin_ports; i++)
        free(n->in_port[i].name);
    for (int i = 0; i < n->nout_ports; i++)
        free(n->out_port[i].name);
    free(n->in_port);
    free(n->out_port);
    free(n->drv_kind);
    free(n->drv_idx);
    free(n->rd_start);
    free(n->rd);
    if (n->net_name)
        for (int i = 0; i < n->nnets; i++)
            free(n->net_name[i]);
    free(n->net_name);
    free(n->net_public);
    free(n->ybit);
    if (n->cell_name)
        for (int i = 0; i < n->ncells; i++)
            free(n->cell_name[i]);
    free(n->cell_name);
    free(n->top);
    memset(n, 0, sizeof *n);
}

const char *sf_net_name(const sf_net *n, int net)
{
    if (net == SF_NET_C0)
        return "1'b0";
    if (net == SF_NET_C1)
        return "1'b1";
    if (net == SF_NET_CX)
        return "1'bx";
    return n->net_name[net] ? n->net_name[net] : "?";
}

int sf_net_in_port(const sf_net *n, const char *name)
{
    for (int i = 0; i < n->nin_ports; i++)
        if (!strcmp(n->in_port[i].name, name))
            return i;
    return -1;
}

int sf_net_out_port(const sf_net *n, const char *name)
{
    for (int i = 0; i < n->nout_ports; i++)
        if (!strcmp(n->out_port[i].name, name))
            return i;
    return -1;
}

/* ------------------------------------------------------------------ reading */

typedef struct rd_ctx {
    const char *path;
    const char *clock;  /* the clock input's name */
    int clock_bit;      /* its net, -1 before the ports are read */
    sf_net *n;
    int *bitmap;        /* Yosys bit number -> net, -1 = not yet seen */
    int nbits;
    int cap_nets, cap_pi, cap_po, cap_g, cap_f; /* allocated lengths */
    sf_err *err;
} rd_ctx;

static int grow(void **p, int *cap, int need, size_t elem)
{
    if (need <= *cap)
        return 0;
    int c = *cap ? *cap : 256;
    while (c < need)
        c *= 2;
    void *q = realloc(*p, (size_t)c * elem);
    if (!q)
        return -1;
    *p = q;
    *cap = c;
    return 0;
}

/* The net of one JSON bit (an integer, or "0" "1" "x" "z"); -1 + err on nonsense. */
static int bit_net(rd_ctx *c, json_t *b, const char *where)
{
    if (json_is_string(b)) {
        const char *s = json_string_value(b);
        if (!strcmp(s, "0"))
            return SF_NET_C0;
        if (!strcmp(s, "1"))
            return SF_NET_C1;
        if (!strcmp(s, "x") || !strcmp(s, "z"))
            return SF_NET_CX;
        return sf_err_set(c->err, "%s: %s: bit '%s' is neither a net number nor 0, 1, x, z", c->path, where, s);
    }
    if (!json_is_integer(b) || json_integer_value(b) < 2 || json_integer_value(b) > 100000000)
        return sf_err_set(c->err, "%s: %s: a bit that is not a net number", c->path, where);
    long v = (long)json_integer_value(b);
    if (v >= c->nbits) {
        int nb = c->nbits ? c->nbits : 1024;
        while (nb <= v)
            nb *= 2;
        int *m = realloc(c->bitmap, (size_t)nb * sizeof *m);
        if (!m)
            return sf_err_set(c->err, "%s: out of memory", c->path);
        for (int i = c->nbits; i < nb; i++)
            m[i] = -1;
        c->bitmap = m;
        c->nbits = nb;
    }
    if (c->bitmap[v] < 0) {
        sf_net *n = c->n;
        if (grow((void **)&n->drv_kind, &c->cap_nets, n->nnets + 1, 1))
            return sf_err_set(c->err, "%s: out of memory", c->path);
        int cap = c->cap_nets;
        n->drv_idx = realloc(n->drv_idx, (size_t)cap * sizeof *n->drv_idx);
        n->net_name = realloc(n->net_name, (size_t)cap * sizeof *n->net_name);
        n->net_public = realloc(n->net_public, (size_t)cap * sizeof *n->net_public);
        n->ybit = realloc(n->ybit, (size_t)cap * sizeof *n->ybit);
        if (!n->drv_idx || !n->net_name || !n->net_public || !n->ybit)
            return sf_err_set(c->err, "%s: out of memory", c->path);
        n->drv_kind[n->nnets] = SF_DRV_CONST;
        n->drv_idx[n->nnets] = -1;
        n->net_name[n->nnets] = NULL;
        n->net_public[n->nnets] = 0;
        n->ybit[n->nnets] = v;
        c->bitmap[v] = n->nnets++;
    }
    return c->bitmap[v];
}

static int set_driver(rd_ctx *c, int net, int kind, int idx, const char *what)
{
    sf_net *n = c->n;
    if (net <= SF_NET_CX)
        return 0; /* a cell output tied to a constant: nothing drives a net there */
    if (n->drv_kind[net] != SF_DRV_CONST || n->drv_idx[net] != -1)
        return sf_err_set(c->err, "%s: %s drives a net that already has a driver (%s)", c->path, what,
                          n->net_name[net] ? n->net_name[net] : "unnamed");
    n->drv_kind[net] = (uint8_t)kind;
    n->drv_idx[net] = idx;
    return 0;
}

static int type_of(const char *t)
{
    for (int i = 0; i < SF_G_NTYPES; i++)
        if (!strcmp(t, TYPE_NAME[i]))
            return i;
    return -1;
}

/* A name for a net from a netname entry: public beats hidden, then shorter, then
 * smaller. */
static int better(const char *cand, int pub, const char *old, int old_pub)
{
    if (!old)
        return 1;
    if (pub != old_pub)
        return pub > old_pub;
    size_t a = strlen(cand), b = strlen(old);
    if (a != b)
        return a < b;
    return strcmp(cand, old) < 0;
}

static char *dupstr(const char *s)
{
    size_t l = strlen(s) + 1;
    char *d = malloc(l);
    if (d)
        memcpy(d, s, l);
    return d;
}

static int name_nets(rd_ctx *c, json_t *netnames)
{
    sf_net *n = c->n;
    const char *key;
    json_t *v;
    json_object_foreach(netnames, key, v) {
        json_t *bits = json_object_get(v, "bits");
        if (!json_is_array(bits))
            continue;
        int pub = !json_is_true(json_object_get(v, "hide_name")) && json_integer_value(json_object_get(v, "hide_name")) == 0;
        if (key[0] == '$')
            pub = 0;
        long off = json_integer_value(json_object_get(v, "offset"));
        size_t w = json_array_size(bits);
        int upto = json_integer_value(json_object_get(v, "upto")) != 0;
        for (size_t i = 0; i < w; i++) {
            json_t *b = json_array_get(bits, i);
            if (!json_is_integer(b))
                continue;
            long bv = (long)json_integer_value(b);
            if (bv < 0 || bv >= c->nbits || c->bitmap[bv] < 0)
                continue; /* a net no cell or port uses */
            int net = c->bitmap[bv];
            char buf[600];
            long idx = upto ? off + (long)(w - 1 - i) : off + (long)i;
            if (w > 1 || off)
                snprintf(buf, sizeof buf, "%.500s[%ld]", key, idx);
            else
                snprintf(buf, sizeof buf, "%.500s", key);
            if (better(buf, pub, n->net_name[net], n->net_public[net])) {
                char *d = dupstr(buf);
                if (!d)
                    return sf_err_set(c->err, "%s: out of memory", c->path);
                free(n->net_name[net]);
                n->net_name[net] = d;
                n->net_public[net] = pub;
            }
        }
    }
    return 0;
}

/* The module to read: TOP, or the one marked top, or the only one. */
static json_t *find_module(rd_ctx *c, json_t *root, const char *top, const char **mname)
{
    json_t *mods = json_object_get(root, "modules");
    if (!json_is_object(mods) || json_object_size(mods) == 0) {
        sf_err_set(c->err, "%s: no \"modules\" (a Yosys write_json netlist?)", c->path);
        return NULL;
    }
    if (top) {
        json_t *mod = json_object_get(mods, top);
        *mname = top;
        if (!mod)
            sf_err_set(c->err, "%s: no module '%s'", c->path, top);
        return mod;
    }
    json_t *mod = NULL, *v;
    const char *key;
    json_object_foreach(mods, key, v) {
        json_t *attr = json_object_get(v, "attributes");
        json_t *t = attr ? json_object_get(attr, "top") : NULL;
        int is_top = t && ((json_is_string(t) && strtol(json_string_value(t), NULL, 2) != 0) ||
                           (json_is_integer(t) && json_integer_value(t)));
        if (is_top || json_object_size(mods) == 1) {
            mod = v;
            *mname = key;
        }
    }
    if (!mod)
        sf_err_set(c->err, "%s: %zu modules and none marked top (give the module)", c->path, json_object_size(mods));
    return mod;
}

/* Nets 0, 1, 2: the constants 0, 1 and x. */
static int add_constants(rd_ctx *c)
{
    sf_net *n = c->n;
    if (grow((void **)&n->drv_kind, &c->cap_nets, 3, 1) ||
        !(n->drv_idx = realloc(n->drv_idx, (size_t)c->cap_nets * sizeof *n->drv_idx)) ||
        !(n->net_name = realloc(n->net_name, (size_t)c->cap_nets * sizeof *n->net_name)) ||
        !(n->net_public = realloc(n->net_public, (size_t)c->cap_nets * sizeof *n->net_public)) ||
        !(n->ybit = realloc(n->ybit, (size_t)c->cap_nets * sizeof *n->ybit)))
        return sf_err_set(c->err, "%s: out of memory", c->path);
    for (int k = 0; k < 3; k++) {
        n->drv_kind[k] = SF_DRV_CONST;
        n->drv_idx[k] = k;
        n->net_name[k] = NULL;
        n->net_public[k] = 1;
        n->ybit[k] = -1;
    }
    n->nnets = 3;
    return 0;
}

/* One bit of a port: a primary input (driving its net) or output. */
static int port_bit(rd_ctx *c, int in, json_t *b, const char *where)
{
    sf_net *n = c->n;
    int net = bit_net(c, b, where);
    if (net < 0)
        return -1;
    if (in) {
        if (grow((void **)&n->pi_net, &c->cap_pi, n->npi + 1, sizeof *n->pi_net))
            return sf_err_set(c->err, "%s: out of memory", c->path);
        if (set_driver(c, net, SF_DRV_PI, n->npi, where))
            return -1;
        n->pi_net[n->npi++] = net;
    } else {
        if (grow((void **)&n->po_net, &c->cap_po, n->npo + 1, sizeof *n->po_net))
            return sf_err_set(c->err, "%s: out of memory", c->path);
        n->po_net[n->npo++] = net;
    }
    return 0;
}

/* The module's ports: the clock (one bit, remembered), the others as port lists. */
static int read_ports(rd_ctx *c, json_t *mod)
{
    sf_net *n = c->n;
    const char *key;
    json_t *v;
    json_object_foreach(json_object_get(mod, "ports"), key, v) {
        const char *dir = json_string_value(json_object_get(v, "direction"));
        json_t *bits = json_object_get(v, "bits");
        if (!dir || !json_is_array(bits))
            return sf_err_set(c->err, "%s: port %s: no direction or bits", c->path, key);
        int in = !strcmp(dir, "input"), outp = !strcmp(dir, "output");
        if (!in && !outp)
            return sf_err_set(c->err, "%s: port %s: direction '%s' (inputs and outputs only)", c->path, key, dir);
        int w = (int)json_array_size(bits);
        if (in && !strcmp(key, c->clock)) {
            if (w != 1)
                return sf_err_set(c->err, "%s: clock %s has %d bits", c->path, key, w);
            if ((c->clock_bit = bit_net(c, json_array_get(bits, 0), key)) < 0)
                return -1;
            continue;
        }
        sf_port **pl = in ? &n->in_port : &n->out_port;
        int *np = in ? &n->nin_ports : &n->nout_ports;
        sf_port *q = realloc(*pl, (size_t)(*np + 1) * sizeof **pl);
        if (!q)
            return sf_err_set(c->err, "%s: out of memory", c->path);
        *pl = q;
        q[*np].name = dupstr(key);
        q[*np].width = w;
        q[*np].first = in ? n->npi : n->npo;
        (*np)++;
        for (int i = 0; i < w; i++) {
            char where[300];
            snprintf(where, sizeof where, "port %.200s bit %d", key, i);
            if (port_bit(c, in, json_array_get(bits, i), where))
                return -1;
        }
    }
    return 0;
}

/* The net on one single-bit pin of a cell. */
static int pin_net(rd_ctx *c, json_t *conn, const char *cell, const char *pin)
{
    char where[600];
    snprintf(where, sizeof where, "cell %.400s pin %s", cell, pin);
    json_t *b = json_object_get(conn, pin);
    if (!json_is_array(b) || json_array_size(b) != 1)
        return sf_err_set(c->err, "%s: %s: missing or not one bit", c->path, where);
    return bit_net(c, json_array_get(b, 0), where);
}

/* A $_DFF_P_ on the clock input. */
static int read_ff(rd_ctx *c, const char *key, json_t *conn, int ci)
{
    sf_net *n = c->n;
    static const char *const FP[3] = {"C", "D", "Q"};
    int pins[3];
    for (int k = 0; k < 3; k++)
        if ((pins[k] = pin_net(c, conn, key, FP[k])) < 0)
            return -1;
    if (pins[0] != c->clock_bit)
        return sf_err_set(c->err, "%s: cell %s: clocked by another net than the clock input %s", c->path, key,
                          c->clock);
    if (grow((void **)&n->ff, &c->cap_f, n->nffs + 1, sizeof *n->ff))
        return sf_err_set(c->err, "%s: out of memory", c->path);
    char where[600];
    snprintf(where, sizeof where, "flip-flop %.400s", key);
    if (set_driver(c, pins[2], SF_DRV_FF, n->nffs, where))
        return -1;
    n->ff[n->nffs++] = (sf_ff){pins[1], pins[2], ci};
    return 0;
}

/* A simple gate of type t. */
static int read_gate(rd_ctx *c, const char *key, json_t *conn, int ci, int t)
{
    sf_net *n = c->n;
    sf_gate g;
    memset(&g, 0, sizeof g);
    g.type = (uint8_t)t;
    g.nin = (uint8_t)TYPE_NIN[t];
    g.cell = ci;
    for (int k = 0; k <= g.nin; k++) {
        const char *pn = k < g.nin ? pin_name(t, k) : "Y";
        int net = pin_net(c, conn, key, pn);
        if (net < 0)
            return -1;
        if (net == c->clock_bit && c->clock_bit >= 0)
            return sf_err_set(c->err, "%s: cell %.400s pin %s: the clock used as logic", c->path, key, pn);
        if (k < g.nin)
            g.in[k] = net;
        else
            g.out = net;
    }
    if (grow((void **)&n->gate, &c->cap_g, n->ngates + 1, sizeof *n->gate))
        return sf_err_set(c->err, "%s: out of memory", c->path);
    char where[600];
    snprintf(where, sizeof where, "cell %.400s", key);
    if (set_driver(c, g.out, SF_DRV_GATE, n->ngates, where))
        return -1;
    n->gate[n->ngates++] = g;
    return 0;
}

/* The module's cells: flip-flops and simple gates, nothing else. */
static int read_cells(rd_ctx *c, json_t *mod)
{
    sf_net *n = c->n;
    json_t *cells = json_object_get(mod, "cells");
    int ncell = (int)json_object_size(cells);
    n->cell_name = calloc((size_t)(ncell ? ncell : 1), sizeof *n->cell_name);
    if (!n->cell_name)
        return sf_err_set(c->err, "%s: out of memory", c->path);
    const char *key;
    json_t *v;
    json_object_foreach(cells, key, v) {
        const char *type = json_string_value(json_object_get(v, "type"));
        json_t *conn = json_object_get(v, "connections");
        if (!type || !json_is_object(conn))
            return sf_err_set(c->err, "%s: cell %s: no type or connections", c->path, key);
        int ci = n->ncells++;
        n->cell_name[ci] = dupstr(key);
        if (!strcmp(type, "$_DFF_P_")) {
            if (read_ff(c, key, conn, ci))
                return -1;
            continue;
        }
        int t = type_of(type);
        if (t < 0)
            return sf_err_set(c->err,
                              "%s: cell %s: type %s is not a simple gate or $_DFF_P_ (map the netlist with "
                              "syn/sf_gates.sh)", c->path, key, type);
        if (read_gate(c, key, conn, ci, t))
            return -1;
    }
    for (int i = 0; i < n->npo; i++)
        if (n->po_net[i] == c->clock_bit)
            return sf_err_set(c->err, "%s: an output is the clock", c->path);
    return 0;
}

/* Each gate's level (1 + the deepest gate feeding it) in a topological order (Kahn's);
 * order[] gets that order. A gate left over sits on a combinational loop. */
static int topo_order(rd_ctx *c, int *order)
{
    sf_net *n = c->n;
    int rc = -1;
    int *indeg = calloc((size_t)n->ngates + 1, sizeof *indeg);
    int *stack = malloc(((size_t)n->ngates + 1) * sizeof *stack);
    int *gstart = calloc((size_t)n->nnets + 1, sizeof *gstart);
    int *glist = malloc(((size_t)n->ngates * 4 + 1) * sizeof *glist);
    int *fill = calloc((size_t)n->nnets + 1, sizeof *fill);
    if (!indeg || !stack || !gstart || !glist || !fill) {
        sf_err_set(c->err, "%s: out of memory", c->path);
        goto out;
    }
    for (int g = 0; g < n->ngates; g++)
        for (int k = 0; k < n->gate[g].nin; k++) {
            int in = n->gate[g].in[k];
            if (n->drv_kind[in] == SF_DRV_GATE) {
                indeg[g]++;
                gstart[in + 1]++;
            }
        }
    for (int i = 0; i < n->nnets; i++)
        gstart[i + 1] += gstart[i];
    for (int g = 0; g < n->ngates; g++)
        for (int k = 0; k < n->gate[g].nin; k++) {
            int in = n->gate[g].in[k];
            if (n->drv_kind[in] == SF_DRV_GATE)
                glist[gstart[in] + fill[in]++] = g;
        }
    int sp = 0, no = 0;
    for (int g = 0; g < n->ngates; g++) {
        n->gate[g].level = 1;
        if (!indeg[g])
            stack[sp++] = g;
    }
    while (sp) {
        int g = stack[--sp];
        order[no++] = g;
        int o = n->gate[g].out;
        for (int j = gstart[o]; j < gstart[o + 1]; j++) {
            int h = glist[j];
            if (n->gate[h].level < n->gate[g].level + 1)
                n->gate[h].level = n->gate[g].level + 1;
            if (--indeg[h] == 0)
                stack[sp++] = h;
        }
    }
    if (no != n->ngates) {
        int g = 0;
        while (g < n->ngates && !indeg[g])
            g++;
        sf_err_set(c->err, "%s: a combinational loop through cell %s", c->path, n->cell_name[n->gate[g].cell]);
        goto out;
    }
    rc = 0;
out:
    free(indeg);
    free(stack);
    free(gstart);
    free(glist);
    free(fill);
    return rc;
}

/* The gates sorted by level (stable in the topological order) and renumbered. */
static int sort_by_level(rd_ctx *c)
{
    sf_net *n = c->n;
    int *order = malloc(((size_t)n->ngates + 1) * sizeof *order);
    sf_gate *g0 = malloc(((size_t)n->ngates + 1) * sizeof *g0);
    if (!order || !g0) {
        free(order);
        free(g0);
        return sf_err_set(c->err, "%s: out of memory", c->path);
    }
    if (topo_order(c, order)) {
        free(order);
        free(g0);
        return -1;
    }
    n->maxlevel = 0;
    for (int i = 0; i < n->ngates; i++)
        if (n->gate[i].level > n->maxlevel)
            n->maxlevel = n->gate[i].level;
    int k = 0;
    for (int l = 1; l <= n->maxlevel; l++)
        for (int i = 0; i < n->ngates; i++)
            if (n->gate[order[i]].level == l)
                g0[k++] = n->gate[order[i]];
    free(order);
    free(n->gate);
    n->gate = g0;
    for (int g = 0; g < n->ngates; g++)
        n->drv_idx[n->gate[g].out] = g;
    return 0;
}

/* Every net's readers (gate inputs, flip-flop D pins, outputs), in one array. */
static int build_readers(rd_ctx *c)
{
    sf_net *n = c->n;
    n->rd_start = calloc((size_t)n->nnets + 1, sizeof *n->rd_start);
    int nrd = 0;
    for (int g = 0; g < n->ngates; g++)
        nrd += n->gate[g].nin;
    nrd += n->nffs + n->npo;
    n->rd = malloc(((size_t)nrd + 1) * sizeof *n->rd);
    int *fill = calloc((size_t)n->nnets + 1, sizeof *fill);
    if (!n->rd_start || !n->rd || !fill) {
        free(fill);
        return sf_err_set(c->err, "%s: out of memory", c->path);
    }
    for (int g = 0; g < n->ngates; g++)
        for (int k = 0; k < n->gate[g].nin; k++)
            n->rd_start[n->gate[g].in[k] + 1]++;
    for (int f = 0; f < n->nffs; f++)
        n->rd_start[n->ff[f].d + 1]++;
    for (int p = 0; p < n->npo; p++)
        n->rd_start[n->po_net[p] + 1]++;
    for (int i = 0; i < n->nnets; i++)
        n->rd_start[i + 1] += n->rd_start[i];
    for (int g = 0; g < n->ngates; g++)
        for (int k = 0; k < n->gate[g].nin; k++) {
            int in = n->gate[g].in[k];
            n->rd[n->rd_start[in] + fill[in]++] = (sf_reader){SF_RD_GATE, (uint8_t)k, g};
        }
    for (int f = 0; f < n->nffs; f++) {
        int d = n->ff[f].d;
        n->rd[n->rd_start[d] + fill[d]++] = (sf_reader){SF_RD_FF, 0, f};
    }
    for (int p = 0; p < n->npo; p++) {
        int o = n->po_net[p];
        n->rd[n->rd_start[o] + fill[o]++] = (sf_reader){SF_RD_PO, 0, p};
    }
    free(fill);
    return 0;
}

/* Names for unnamed or generated nets: the cone they belong to, "~" + the named net they
 * feed (in reverse topological order, so a reader's name is there first). */
static int name_generated(rd_ctx *c)
{
    sf_net *n = c->n;
    char nb[700];
    for (int g = n->ngates - 1; g >= 0; g--) {
        int net = n->gate[g].out;
        if (n->net_public[net] || net <= SF_NET_CX)
            continue;
        const char *feed = NULL;
        for (int j = n->rd_start[net]; j < n->rd_start[net + 1] && !feed; j++) {
            sf_reader r = n->rd[j];
            if (r.kind == SF_RD_FF)
                feed = n->net_name[n->ff[r.idx].q];
            else if (r.kind == SF_RD_GATE)
                feed = n->net_name[n->gate[r.idx].out];
        }
        const char *base = feed ? feed : n->net_name[net] ? n->net_name[net] : "net";
        const char *t = strchr(base, '~');
        if (t)
            base = t + 1;
        snprintf(nb, sizeof nb, "n%d~%.600s", net, base);
        char *d = dupstr(nb);
        if (!d)
            return sf_err_set(c->err, "%s: out of memory", c->path);
        free(n->net_name[net]);
        n->net_name[net] = d;
    }
    for (int i = 3; i < n->nnets; i++)
        if (!n->net_name[i]) {
            snprintf(nb, sizeof nb, "n%d", i);
            n->net_name[i] = dupstr(nb);
        }
    return 0;
}

int sf_net_read_json(const char *path, const char *top, const char *clock, sf_net *n, sf_err *err)
{
    memset(n, 0, sizeof *n);
    unsigned char *buf = NULL;
    size_t len = 0;
    if (sf_file_read(path, &buf, &len, err))
        return -1;
    json_error_t je;
    json_t *root = json_loadb((const char *)buf, len, 0, &je);
    free(buf);
    if (!root)
        return sf_err_set(err, "%s:%d: not JSON: %s", path, je.line, je.text);
    rd_ctx c = {.path = path, .clock = clock ? clock : "clk", .clock_bit = -1, .n = n, .err = err};
    const char *mname = NULL;
    json_t *mod = find_module(&c, root, top, &mname);
    int rc = -1;
    if (mod && (n->top = dupstr(mname)) && !add_constants(&c) && !read_ports(&c, mod) && !read_cells(&c, mod) &&
        !name_nets(&c, json_object_get(mod, "netnames"))) {
        /* undriven nets (not constants) read as x: make them explicit */
        for (int i = 3; i < n->nnets; i++)
            if (n->drv_kind[i] == SF_DRV_CONST && n->drv_idx[i] == -1 && i != c.clock_bit)
                n->drv_idx[i] = SF_NET_CX;
        rc = sort_by_level(&c) || build_readers(&c) || name_generated(&c) ? -1 : 0;
    } else if (mod && !n->top) {
        sf_err_set(err, "%s: out of memory", path);
    }
    free(c.bitmap);
    json_decref(root);
    if (rc)
        sf_net_free(n);
    return rc;
}
