/* sf_fault.c — the fault list, collapsing, untestable faults (see sf_fault.h). */
#include "sf_fault.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_tern.h"

static int find(sf_fault *f, int i)
{
    while (f[i].rep != i) {
        f[i].rep = f[f[i].rep].rep;
        i = f[i].rep;
    }
    return i;
}

static void unite(sf_fault *f, int a, int b)
{
    a = find(f, a);
    b = find(f, b);
    if (a == b)
        return;
    if (a < b)
        f[b].rep = a;
    else
        f[a].rep = b;
}

void sf_fault_free(sf_flist *fl)
{
    free(fl->f);
    free(fl->cls);
    free(fl->tern);
    memset(fl, 0, sizeof *fl);
}

/* Faults of a site: stem[net*2+sa], branch[rd*2+sa] (-1 where a site has none). */
typedef struct sites {
    int *stem, *branch;
} sites;

/* The fault of reader j (an index into n->rd) of net, stuck at sa: its branch when the
 * net has several readers or is a constant, else the net's stem. */
static int pin_fault(const sites *s, int net, int j, int sa)
{
    int b = s->branch[2 * j + sa];
    return b >= 0 ? b : s->stem[2 * net + sa];
}

int sf_fault_list(const sf_net *n, sf_flist *fl, sf_err *err)
{
    memset(fl, 0, sizeof *fl);
    int nrd = n->rd_start[n->nnets];
    sites s = {malloc((size_t)n->nnets * 2 * sizeof(int)), malloc(((size_t)nrd * 2 + 1) * sizeof(int))};
    fl->f = malloc(((size_t)n->nnets * 2 + (size_t)nrd * 2 + 1) * sizeof *fl->f);
    if (!s.stem || !s.branch || !fl->f) {
        free(s.stem);
        free(s.branch);
        sf_fault_free(fl);
        return sf_err_set(err, "fault list: out of memory");
    }
    int k = 0;
    for (int net = 0; net < n->nnets; net++) {
        int isconst = net <= SF_NET_CX || n->drv_kind[net] == SF_DRV_CONST;
        for (int sa = 0; sa < 2; sa++) {
            s.stem[2 * net + sa] = -1;
            if (isconst)
                continue;
            fl->f[k] = (sf_fault){net, -1, SF_F_STEM, (uint8_t)sa, SF_WHY_NONE, k, -1};
            s.stem[2 * net + sa] = k++;
        }
        int fo = sf_net_fanout(n, net);
        for (int j = n->rd_start[net]; j < n->rd_start[net + 1]; j++)
            for (int sa = 0; sa < 2; sa++) {
                s.branch[2 * j + sa] = -1;
                if (fo > 1 || isconst) {
                    fl->f[k] = (sf_fault){net, j, SF_F_BRANCH, (uint8_t)sa, SF_WHY_NONE, k, -1};
                    s.branch[2 * j + sa] = k++;
                }
            }
    }
    fl->n = k;
    /* the nets of the undriven (x) kind that are not nets 0..2 have no stem either: they
     * read as x, their readers' branches stand for them */
    /* equivalences at each gate */
    for (int g = 0; g < n->ngates; g++) {
        const sf_gate *G = &n->gate[g];
        int y = G->out;
        if (s.stem[2 * y] < 0)
            continue;
        /* (input, stuck value, output stuck value) pairs that are one fault */
        int pairs[4][3], np = 0;
        switch (G->type) {
        case SF_G_BUF: pairs[np][0] = 0, pairs[np][1] = 0, pairs[np++][2] = 0;
                       pairs[np][0] = 0, pairs[np][1] = 1, pairs[np++][2] = 1; break;
        case SF_G_NOT: pairs[np][0] = 0, pairs[np][1] = 0, pairs[np++][2] = 1;
                       pairs[np][0] = 0, pairs[np][1] = 1, pairs[np++][2] = 0; break;
        case SF_G_AND: case SF_G_NAND: case SF_G_OR: case SF_G_NOR: {
            int cv = G->type == SF_G_OR || G->type == SF_G_NOR;          /* controlling value */
            int ov = cv ^ (G->type == SF_G_NAND || G->type == SF_G_NOR); /* output then */
            for (int i = 0; i < 2; i++)
                pairs[np][0] = i, pairs[np][1] = cv, pairs[np++][2] = ov;
            break;
        }
        case SF_G_ANDNOT: pairs[np][0] = 0, pairs[np][1] = 0, pairs[np++][2] = 0;
                          pairs[np][0] = 1, pairs[np][1] = 1, pairs[np++][2] = 0; break;
        case SF_G_ORNOT: pairs[np][0] = 0, pairs[np][1] = 1, pairs[np++][2] = 1;
                         pairs[np][0] = 1, pairs[np][1] = 0, pairs[np++][2] = 1; break;
        case SF_G_AOI3: pairs[np][0] = 2, pairs[np][1] = 1, pairs[np++][2] = 0; break;
        case SF_G_OAI3: pairs[np][0] = 2, pairs[np][1] = 0, pairs[np++][2] = 1; break;
        default: break;
        }
        for (int p = 0; p < np; p++) {
            int in = G->in[pairs[p][0]];
            /* the reader entry of this pin */
            int j = -1;
            for (int r = n->rd_start[in]; r < n->rd_start[in + 1]; r++)
                if (n->rd[r].kind == SF_RD_GATE && n->rd[r].idx == g && n->rd[r].pin == pairs[p][0])
                    j = r;
            int a = pin_fault(&s, in, j, pairs[p][1]), b = s.stem[2 * y + pairs[p][2]];
            if (a >= 0 && b >= 0)
                unite(fl->f, a, b);
        }
    }
    free(s.stem);
    free(s.branch);
    fl->cls = malloc(((size_t)fl->n + 1) * sizeof *fl->cls);
    if (!fl->cls) {
        sf_fault_free(fl);
        return sf_err_set(err, "fault list: out of memory");
    }
    fl->nclass = 0;
    for (int i = 0; i < fl->n; i++) {
        fl->f[i].rep = find(fl->f, i);
        if (fl->f[i].rep == i)
            fl->cls[fl->nclass++] = i;
    }
    return 0;
}

const char *sf_fault_why(int why)
{
    switch (why) {
    case SF_WHY_CONST: return "constant in every reachable state after reset";
    case SF_WHY_TIED: return "pin tied to that constant";
    case SF_WHY_UNOBS: return "no path to an output or a flip-flop that reaches one";
    case SF_WHY_BLOCKED: return "every path blocked by a constant after reset";
    }
    return "";
}

const char *sf_fault_name(const sf_net *n, const sf_flist *fl, int i, char *buf, size_t len)
{
    const sf_fault *f = &fl->f[i];
    if (f->kind == SF_F_STEM) {
        snprintf(buf, len, "%s sa%d", sf_net_name(n, f->net), f->sa);
        return buf;
    }
    sf_reader r = n->rd[f->rd];
    if (r.kind == SF_RD_GATE) {
        const sf_gate *g = &n->gate[r.idx];
        const char *cn = n->cell_name[g->cell];
        static const char *const P4[4] = {"A", "B", "C", "D"}, *const PM[3] = {"A", "B", "S"};
        const char *pn = g->type == SF_G_MUX || g->type == SF_G_NMUX ? PM[r.pin] : P4[r.pin];
        if (cn[0] == '$') /* a generated cell: name it by the net it drives */
            snprintf(buf, len, "%s -> %s(%s).%s sa%d", sf_net_name(n, f->net), sf_gate_type_name(g->type),
                     sf_net_name(n, g->out), pn, f->sa);
        else
            snprintf(buf, len, "%s -> %s.%s sa%d", sf_net_name(n, f->net), cn, pn, f->sa);
    } else if (r.kind == SF_RD_FF) {
        snprintf(buf, len, "%s -> dff(%s).D sa%d", sf_net_name(n, f->net), sf_net_name(n, n->ff[r.idx].q), f->sa);
    } else {
        int p = r.idx, port = 0;
        while (port + 1 < n->nout_ports && n->out_port[port + 1].first <= p)
            port++;
        const sf_port *P = &n->out_port[port];
        if (P->width > 1)
            snprintf(buf, len, "%s -> output %s[%d] sa%d", sf_net_name(n, f->net), P->name, p - P->first, f->sa);
        else
            snprintf(buf, len, "%s -> output %s sa%d", sf_net_name(n, f->net), P->name, f->sa);
    }
    return buf;
}

const char *sf_fault_signal(const sf_net *n, const sf_flist *fl, int i, char *buf, size_t len)
{
    const char *s = sf_net_name(n, fl->f[i].net);
    const char *t = strchr(s, '~');
    if (t && s[0] == 'n')
        s = t + 1;
    snprintf(buf, len, "%s", s);
    size_t l = strlen(buf);
    if (l && buf[l - 1] == ']') {
        char *b = strrchr(buf, '[');
        if (b && b != buf)
            *b = '\0';
    }
    return buf;
}

const char *sf_fault_site(const sf_net *n, const sf_flist *fl, int i, char *buf, size_t len)
{
    const sf_fault *f = &fl->f[i];
    /* how a replay injects it: the JSON bit, and for a branch the cell and pin or port bit */
    if (f->kind == SF_F_STEM) {
        snprintf(buf, len, "stem %ld", n->ybit[f->net]);
        return buf;
    }
    sf_reader r = n->rd[f->rd];
    const char *bit = f->net == SF_NET_C0 ? "0" : f->net == SF_NET_C1 ? "1" : f->net == SF_NET_CX ? "x" : NULL;
    char b[32];
    if (!bit) {
        snprintf(b, sizeof b, "%ld", n->ybit[f->net]);
        bit = b;
    }
    if (r.kind == SF_RD_GATE) {
        const sf_gate *g = &n->gate[r.idx];
        static const char *const P4[4] = {"A", "B", "C", "D"}, *const PM[3] = {"A", "B", "S"};
        const char *pn = g->type == SF_G_MUX || g->type == SF_G_NMUX ? PM[r.pin] : P4[r.pin];
        snprintf(buf, len, "pin %s %s %s", bit, n->cell_name[g->cell], pn);
    } else if (r.kind == SF_RD_FF) {
        snprintf(buf, len, "pin %s %s D", bit, n->cell_name[n->ff[r.idx].cell]);
    } else {
        int p = r.idx, port = 0;
        while (port + 1 < n->nout_ports && n->out_port[port + 1].first <= p)
            port++;
        snprintf(buf, len, "port %s %s %d", bit, n->out_port[port].name, p - n->out_port[port].first);
    }
    return buf;
}

/* ------------------------------------------------------------------ untestable faults */

/* Evaluate every gate in three values, lane 0 only (v: per net). */
static void eval_all(const sf_net *n, sf_tv *v)
{
    for (int g = 0; g < n->ngates; g++) {
        const sf_gate *G = &n->gate[g];
        sf_tv in[4];
        for (int k = 0; k < G->nin; k++)
            in[k] = v[G->in[k]];
        v[G->out] = sf_tv_gate(G->type, in);
    }
}

static int8_t tern_of(sf_tv v) { return (v.z & 1) ? 0 : (v.o & 1) ? 1 : -1; }

/* Blocked, by enumeration over the pin's two values and every value of the other X
 * inputs: the output is the same for both values of pin k in every case. */
static int blocked_enum(const sf_gate *G, int k, const int8_t *t, int *blocker)
{
    int xs[4], nx = 0, v[4];
    for (int i = 0; i < G->nin; i++) {
        v[i] = t[G->in[i]];
        if (i != k && v[i] < 0)
            xs[nx++] = i;
    }
    for (int m = 0; m < (1 << nx); m++) {
        for (int j = 0; j < nx; j++)
            v[xs[j]] = m >> j & 1;
        v[k] = 0;
        int y0 = sf_gate_eval2(G->type, v);
        v[k] = 1;
        int y1 = sf_gate_eval2(G->type, v);
        if (y0 != y1)
            return 0;
    }
    *blocker = -1;
    for (int i = 0; i < G->nin; i++)
        if (i != k && t[G->in[i]] >= 0)
            *blocker = G->in[i];
    return 1;
}

int sf_fault_prove(const sf_net *n, sf_flist *fl, const char *reset, sf_err *err)
{
    int rst_pi = -1;
    if (reset) {
        int p = sf_net_in_port(n, reset);
        if (p < 0 || n->in_port[p].width != 1)
            return sf_err_set(err, "%s: no one-bit input '%s' (the reset)", n->top, reset);
        rst_pi = n->in_port[p].first;
    }
    sf_tv *v = malloc((size_t)n->nnets * sizeof *v);
    sf_tv *st = malloc(((size_t)n->nffs + 1) * sizeof *st);
    fl->tern = malloc((size_t)n->nnets * sizeof *fl->tern);
    uint8_t *obs = calloc((size_t)n->nnets, 1);
    if (!v || !st || !fl->tern || !obs) {
        free(v);
        free(st);
        free(obs);
        return sf_err_set(err, "fault analysis: out of memory");
    }
    const sf_tv X = {0, 0}, C0 = {1, 0}, C1 = {0, 1};
    for (int i = 0; i < n->nnets; i++)
        v[i] = X;
    v[SF_NET_C0] = C0;
    v[SF_NET_C1] = C1;
    for (int f = 0; f < n->nffs; f++)
        st[f] = X;
    /* the first reset cycle from any state; then every input X until the states stop
     * changing (each step can only turn a known flip-flop into X) */
    for (int it = 0;; it++) {
        for (int f = 0; f < n->nffs; f++)
            v[n->ff[f].q] = st[f];
        for (int i = 0; i < n->npi; i++)
            v[n->pi_net[i]] = X;
        if (it == 0 && rst_pi >= 0)
            v[n->pi_net[rst_pi]] = C1;
        eval_all(n, v);
        if (it == 0 && rst_pi >= 0) {
            for (int f = 0; f < n->nffs; f++)
                st[f] = v[n->ff[f].d];
            continue;
        }
        int changed = 0;
        for (int f = 0; f < n->nffs; f++) {
            sf_tv d = v[n->ff[f].d], s = st[f];
            sf_tv j = {d.z & s.z, d.o & s.o};
            if (j.z != s.z || j.o != s.o) {
                st[f] = j;
                changed = 1;
            }
        }
        if (!changed || it > n->nffs + 2)
            break;
    }
    /* v now holds the nets under the fixpoint states with every input X */
    for (int i = 0; i < n->nnets; i++)
        fl->tern[i] = tern_of(v[i]);
    int8_t *t = fl->tern;
    /* observability: backwards from the outputs through unblocked pins, and through
     * flip-flops, to a fixpoint */
    for (int p = 0; p < n->npo; p++)
        obs[n->po_net[p]] = 1;
    for (int changed = 1; changed;) {
        changed = 0;
        for (int g = n->ngates - 1; g >= 0; g--) {
            const sf_gate *G = &n->gate[g];
            if (!obs[G->out])
                continue;
            for (int k = 0; k < G->nin; k++) {
                int b;
                if (!obs[G->in[k]] && !blocked_enum(G, k, t, &b))
                    obs[G->in[k]] = 1, changed = 1;
            }
        }
        for (int f = 0; f < n->nffs; f++)
            if (obs[n->ff[f].q] && !obs[n->ff[f].d])
                obs[n->ff[f].d] = 1, changed = 1;
    }
    /* each fault */
    for (int i = 0; i < fl->n; i++) {
        sf_fault *F = &fl->f[i];
        int net = F->net;
        F->why = SF_WHY_NONE;
        if (net <= SF_NET_CX || n->drv_kind[net] == SF_DRV_CONST) {
            int c = net == SF_NET_C0 ? 0 : net == SF_NET_C1 ? 1 : -1;
            if (c == F->sa)
                F->why = SF_WHY_TIED;
            continue;
        }
        if (t[net] == F->sa) {
            F->why = SF_WHY_CONST;
            continue;
        }
        if (t[net] >= 0)
            continue; /* a constant flipped: not claimed */
        if (F->kind == SF_F_STEM) {
            if (!obs[net])
                F->why = SF_WHY_UNOBS;
            continue;
        }
        sf_reader r = n->rd[F->rd];
        if (r.kind == SF_RD_GATE) {
            const sf_gate *G = &n->gate[r.idx];
            int b;
            if (blocked_enum(G, r.pin, t, &b)) {
                F->why = SF_WHY_BLOCKED;
                F->blocker = b;
            } else if (!obs[G->out]) {
                F->why = SF_WHY_UNOBS;
            }
        } else if (r.kind == SF_RD_FF) {
            if (!obs[n->ff[r.idx].q])
                F->why = SF_WHY_UNOBS;
        }
    }
    /* a class is proven when one of its members is (they are one machine) */
    for (int i = 0; i < fl->n; i++)
        if (fl->f[i].why != SF_WHY_NONE && fl->f[fl->f[i].rep].why == SF_WHY_NONE) {
            fl->f[fl->f[i].rep].why = fl->f[i].why;
            fl->f[fl->f[i].rep].blocker = fl->f[i].blocker;
        }
    int proven = 0;
    for (int c = 0; c < fl->nclass; c++)
        proven += fl->f[fl->cls[c]].why != SF_WHY_NONE;
    free(v);
    free(st);
    free(obs);
    return proven;
}
