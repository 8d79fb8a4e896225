/*
 * rc2spef.c — qrouter's extracted RC trees as SPEF, for the sign-off STA of the
 * standard-cell flow (syn/asic/sf_asic_flow.sh, stage sta; docs/asic.md).
 *
 *   rc2spef [--cap-scale K] NETLIST.v ROUTED.rc OUT.spef
 *
 * qrouter (write_delays, qflow's route step) writes one line per routed net:
 *     <net> <ndrivers> <driver pin>... <nreceivers> <node>
 *     node := "(" R C [receiver pin] { [","] node } ")"
 * R (ohm) is the wire resistance from the parent node, C (pF) the wire capacitance at the
 * node; pins are "INST/PIN" or "PIN/<port>". qflow's own converter (rc2dly) writes a SPEF
 * whose internal node names OpenSTA cannot resolve and whose capacitance unit is wrong, so
 * this one writes the trees directly: every net a *D_NET with its driver, receivers, node
 * capacitances and segment resistances (a resistance below 1 milliohm is written as 1
 * milliohm, so that no segment is a short).
 *
 * Net names: the .rc has the DEF's (Yosys) names, e.g. "g_cmul[0].u_mul.y[6_bF$buf2]",
 * which blif2Verilog wrote into the netlist with each of [ ] . $ replaced by _; the chip's
 * ports keep their names ("s_axis_a_tdata[3]"). Every net must exist in the netlist, or
 * this fails naming it.
 *
 * qrouter names a branch end that reaches no new pin "ERROR" (a stub), and a route that
 * comes back to a pin it already reached (or to the driver) names that pin again: such a
 * node is kept as a wire node of the net, so its resistance and capacitance stay in the
 * tree; how many there were is printed.
 *
 * qrouter's walk also ends in ERROR where a route meets a chip output's pin through a stack
 * of vias on the pin itself: the line then counts the port as a receiver that its tree never
 * names. When exactly that receiver is missing (the net is an output port of the netlist,
 * its pin not in the tree, one receiver short), the port is put at the ERROR node farthest
 * from the driver in resistance (the whole wire between them, the slower choice); how many
 * ports were placed so is printed. Any other shortfall of receivers stops the conversion.
 * LVS, not this program, checks that the wire reaches the pin.
 *
 * --cap-scale K multiplies every wire capacitance by K (the flow's what-if for a LEF whose
 * layers have area capacitance only, no fringe).
 *
 * The SPEF is written to OUT.spef.tmp and renamed when complete: a failure leaves no
 * partial OUT.spef. Exit status 0, or 1 with one line "rc2spef: ..." on stderr.
 */

#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *out_tmp;

static void die(const char *fmt, ...)
{
    va_list ap;
    fputs("rc2spef: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
    if (out_tmp)
        remove(out_tmp);
    exit(1);
}

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p)
        die("out of memory");
    return p;
}

static void *xrealloc(void *p, size_t n)
{
    p = realloc(p, n ? n : 1);
    if (!p)
        die("out of memory");
    return p;
}

static char *xstrndup(const char *s, size_t n)
{
    char *d = xmalloc(n + 1);
    memcpy(d, s, n);
    d[n] = 0;
    return d;
}

/* ------------------------------------------------------------------ string sets */
typedef struct {
    char **slot;
    size_t cap, n;
} strset;

static uint64_t hash(const char *s, size_t n)
{
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; i < n; i++)
        h = (h ^ (unsigned char)s[i]) * 1099511628211ull;
    return h;
}

static int set_has(const strset *t, const char *s, size_t n)
{
    if (!t->cap)
        return 0;
    for (size_t i = hash(s, n) & (t->cap - 1);; i = (i + 1) & (t->cap - 1)) {
        if (!t->slot[i])
            return 0;
        if (strlen(t->slot[i]) == n && !memcmp(t->slot[i], s, n))
            return 1;
    }
}

static void set_add(strset *t, const char *s, size_t n)
{
    if (2 * (t->n + 1) > t->cap) {
        strset g = {NULL, t->cap ? 2 * t->cap : 1024, 0};
        g.slot = xmalloc(g.cap * sizeof *g.slot);
        memset(g.slot, 0, g.cap * sizeof *g.slot);
        for (size_t i = 0; i < t->cap; i++)
            if (t->slot[i])
                set_add(&g, t->slot[i], strlen(t->slot[i]));
        for (size_t i = 0; i < t->cap; i++)
            free(t->slot[i]);
        free(t->slot);
        *t = g;
    }
    size_t i = hash(s, n) & (t->cap - 1);
    for (; t->slot[i]; i = (i + 1) & (t->cap - 1))
        if (strlen(t->slot[i]) == n && !memcmp(t->slot[i], s, n))
            return;
    t->slot[i] = xstrndup(s, n);
    t->n++;
}

static void set_clear(strset *t)
{
    for (size_t i = 0; i < t->cap; i++) {
        free(t->slot[i]);
        t->slot[i] = NULL;
    }
    t->n = 0;
}

/* ------------------------------------------------------------------ the netlist's names */
static strset scalars, vectors, idents;
static strset out_scalars, out_vectors; /* the output ports among them */

static int ident_start(int c) { return isalpha(c) || c == '_'; }
static int ident_char(int c) { return isalnum(c) || c == '_' || c == '$'; }

static char *read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        die("%s: cannot open", path);
    size_t cap = 1 << 20, n = 0;
    char *b = xmalloc(cap + 1);
    size_t k;
    while ((k = fread(b + n, 1, cap - n, f)) > 0) {
        n += k;
        if (n == cap)
            b = xrealloc(b, (cap *= 2) + 1);
    }
    if (ferror(f))
        die("%s: read error", path);
    fclose(f);
    b[n] = 0;
    *len = n;
    return b;
}

/* Port declarations "input|output|inout [range] a, b;" (scalars, or vector bases), and
 * every identifier of the text. */
static void netlist_names(const char *path)
{
    size_t len;
    char *t = read_file(path, &len);
    for (char *line = t; line && *line;) {
        char *eol = strchr(line, '\n');
        char *p = line;
        while (*p == ' ' || *p == '\t')
            p++;
        size_t kw = 0;
        int is_out = 0;
        if (!strncmp(p, "input", 5))
            kw = 5;
        else if (!strncmp(p, "output", 6))
            kw = 6, is_out = 1;
        else if (!strncmp(p, "inout", 5))
            kw = 5;
        if (kw && (p[kw] == ' ' || p[kw] == '\t')) {
            p += kw;
            while (isspace((unsigned char)*p))
                p++;
            int vec = 0;
            if (*p == '[') {
                vec = 1;
                while (*p && *p != ']')
                    p++;
                if (*p)
                    p++;
            }
            char *semi = strchr(p, ';');
            if (semi && (!eol || semi < eol)) {
                while (p < semi) {
                    while (p < semi && (isspace((unsigned char)*p) || *p == ','))
                        p++;
                    char *s = p;
                    while (p < semi && *p != ',')
                        p++;
                    char *e = p;
                    while (e > s && isspace((unsigned char)e[-1]))
                        e--;
                    if (e > s)
                        set_add(vec ? &vectors : &scalars, s, (size_t)(e - s));
                    if (e > s && is_out)
                        set_add(vec ? &out_vectors : &out_scalars, s, (size_t)(e - s));
                }
            }
        }
        line = eol ? eol + 1 : NULL;
    }
    for (size_t i = 0; i < len;) {
        if (ident_start((unsigned char)t[i])) {
            size_t j = i + 1;
            while (j < len && ident_char((unsigned char)t[j]))
                j++;
            set_add(&idents, t + i, j - i);
            i = j;
        } else {
            i++;
        }
    }
    free(t);
}

/* Whether the name n is a port of the sets (a scalar, or NAME[digits] of a vector). */
static int is_port(const char *n, const strset *sc, const strset *vc)
{
    size_t len = strlen(n);
    if (set_has(sc, n, len))
        return 1;
    if (len >= 3 && n[len - 1] == ']') {
        size_t k = len - 1;
        while (k > 0 && isdigit((unsigned char)n[k - 1]))
            k--;
        if (k < len - 1 && k > 1 && n[k - 1] == '[' && set_has(vc, n, k - 1))
            return 1;
    }
    return 0;
}

/* The netlist's name of an .rc net (a static buffer). */
static const char *netname(const char *n, const char *netlist)
{
    static char *buf;
    static size_t cap;
    size_t len = strlen(n);
    if (len + 1 > cap)
        buf = xrealloc(buf, cap = 2 * len + 64);
    if (is_port(n, &scalars, &vectors))
        return strcpy(buf, n);
    for (size_t i = 0; i <= len; i++)
        buf[i] = (n[i] == '[' || n[i] == ']' || n[i] == '.' || n[i] == '$') ? '_' : n[i];
    if (!set_has(&idents, buf, len))
        die("net %s (netlist name %s) is not in %s", n, buf, netlist);
    return buf;
}

/* ------------------------------------------------------------------ one .rc line */
typedef struct {
    char **v;
    size_t n, cap;
} strvec;

static void vec_push(strvec *a, char *s)
{
    if (a->n == a->cap)
        a->v = xrealloc(a->v, (a->cap = a->cap ? 2 * a->cap : 256) * sizeof *a->v);
    a->v[a->n++] = s;
}

static void vec_clear(strvec *a)
{
    for (size_t i = 0; i < a->n; i++)
        free(a->v[i]);
    a->n = 0;
}

/* tokens of a line: "(", ")", "," and the words between them */
static strvec toks;
static void tokenize(const char *s)
{
    vec_clear(&toks);
    while (*s) {
        if (isspace((unsigned char)*s)) {
            s++;
        } else if (*s == '(' || *s == ')' || *s == ',') {
            vec_push(&toks, xstrndup(s, 1));
            s++;
        } else {
            const char *b = s;
            while (*s && !isspace((unsigned char)*s) && *s != '(' && *s != ')' && *s != ',')
                s++;
            vec_push(&toks, xstrndup(b, (size_t)(s - b)));
        }
    }
}

/* a pin as SPEF: kind 'P' (a port, "PIN/name") or 'I' (an instance pin "inst:term") */
static char *pin(const char *p, char *kind, const char *rc, long lineno)
{
    if (!strncmp(p, "PIN/", 4)) {
        *kind = 'P';
        return xstrndup(p + 4, strlen(p + 4));
    }
    const char *sl = strrchr(p, '/');
    if (!sl)
        die("%s:%ld: malformed pin '%s'", rc, lineno, p);
    *kind = 'I';
    char *r = xstrndup(p, strlen(p));
    r[sl - p] = ':';
    return r;
}

/* ------------------------------------------------------------------ one net */
/* A net of the .rc file being converted: its driver, its receivers, its nodes (one
 * capacitance each) and the resistances from each node to its parent. */
typedef struct {
    const char *rc, *netlist; /* the file names, for messages and netname() */
    long lineno;
    size_t pos;               /* next token of toks */
    double scale;             /* --cap-scale */
    char *net, *dname, dkind;
    strset seen;              /* pins met on this line */
    strvec cap_name, res_a, res_b, rcv;
    double *cap_v, *res_v;
    size_t ncap, nres, cv_cap, rv_cap;
    char *rcv_kind;
    size_t rk_cap;
    strvec stack;             /* node names of the open nodes (not owned) */
    double *path_r;           /* resistance from the driver to each open node */
    size_t pr_cap;
    long err_node;            /* the ERROR node farthest from the driver (index of cap_name), or -1 */
    double err_r;
    long counter, nstub, nport_at_stub;
} rcnet;

static char *take(rcnet *n)
{
    if (n->pos >= toks.n)
        die("%s:%ld: line ends early", n->rc, n->lineno);
    return toks.v[n->pos++];
}

static long take_count(rcnet *n, const char *what)
{
    char *e;
    long v = strtol(take(n), &e, 10);
    if (*e)
        die("%s:%ld: net %s: bad %s count", n->rc, n->lineno, n->net, what);
    return v;
}

static double take_value(rcnet *n, const char *what)
{
    char *e;
    double v = strtod(take(n), &e);
    if (*e)
        die("%s:%ld: net %s: bad %s", n->rc, n->lineno, n->net, what);
    return v;
}

/* A receiver of the net: its SPEF name (copied) and kind ('P' a port, 'I' an instance pin). */
static void add_receiver(rcnet *n, const char *name, char kind)
{
    if (n->rcv.n == n->rk_cap)
        n->rcv_kind = xrealloc(n->rcv_kind, n->rk_cap = n->rk_cap ? 2 * n->rk_cap : 256);
    n->rcv_kind[n->rcv.n] = kind;
    vec_push(&n->rcv, xstrndup(name, strlen(name)));
}

/* The node's own name: its new receiver pin, or NET:K for a wire node (a stub that names
 * a pin already met, or ERROR, stays wire). */
static char *node_name(rcnet *n, int *is_error)
{
    char *me = NULL;
    *is_error = 0;
    const char *nx = n->pos < toks.n ? toks.v[n->pos] : NULL;
    if (nx && strcmp(nx, "(") && strcmp(nx, ")") && strcmp(nx, ",")) {
        n->pos++;
        if (!strcmp(nx, "ERROR") || set_has(&n->seen, nx, strlen(nx))) {
            n->nstub++;
            *is_error = !strcmp(nx, "ERROR");
        } else {
            char k;
            set_add(&n->seen, nx, strlen(nx));
            me = pin(nx, &k, n->rc, n->lineno);
            add_receiver(n, me, k);
        }
    }
    if (!me) {
        size_t l = strlen(n->net) + 24;
        me = xmalloc(l);
        snprintf(me, l, "%s:%ld", n->net, ++n->counter);
    }
    return me;
}

/* "( R C [pin] ...": a node, its parent the open node (or the driver). */
static void open_node(rcnet *n)
{
    const char *parent = n->stack.n ? n->stack.v[n->stack.n - 1] : n->dname;
    double r = take_value(n, "resistance");
    double c = take_value(n, "capacitance") * n->scale;
    int is_error;
    char *me = node_name(n, &is_error);
    double pr = (n->stack.n ? n->path_r[n->stack.n - 1] : 0) + r;
    if (is_error && (n->err_node < 0 || pr > n->err_r)) {
        n->err_node = (long)n->ncap;
        n->err_r = pr;
    }
    if (n->ncap == n->cv_cap)
        n->cap_v = xrealloc(n->cap_v, (n->cv_cap = n->cv_cap ? 2 * n->cv_cap : 256) * sizeof *n->cap_v);
    n->cap_v[n->ncap++] = c;
    vec_push(&n->cap_name, me);
    if (n->nres == n->rv_cap)
        n->res_v = xrealloc(n->res_v, (n->rv_cap = n->rv_cap ? 2 * n->rv_cap : 256) * sizeof *n->res_v);
    n->res_v[n->nres++] = r > 1e-3 ? r : 1e-3;
    vec_push(&n->res_a, xstrndup(parent, strlen(parent)));
    vec_push(&n->res_b, xstrndup(me, strlen(me)));
    if (n->stack.n == n->pr_cap)
        n->path_r = xrealloc(n->path_r, (n->pr_cap = n->pr_cap ? 2 * n->pr_cap : 256) * sizeof *n->path_r);
    n->path_r[n->stack.n] = pr;
    vec_push(&n->stack, me);
}

/* The wire node NAME renamed to the pin TO wherever it appears (a node, a segment end). */
static void rename_node(rcnet *n, const char *name, const char *to)
{
    strvec *lists[] = {&n->cap_name, &n->res_a, &n->res_b};
    for (size_t l = 0; l < 3; l++)
        for (size_t i = 0; i < lists[l]->n; i++)
            if (!strcmp(lists[l]->v[i], name)) {
                free(lists[l]->v[i]);
                lists[l]->v[i] = xstrndup(to, strlen(to));
            }
}

/* A chip output that the line counts but its tree does not name: the port at the farthest
 * ERROR node (see the head of the file). Returns 1 when it placed the port. */
static int port_at_stub(rcnet *n, long nrcv)
{
    if ((long)n->rcv.n != nrcv - 1 || n->err_node < 0 || n->dkind == 'P'
        || !is_port(n->net, &out_scalars, &out_vectors))
        return 0;
    size_t l = strlen(n->net);
    char *pinname = xmalloc(l + 5);
    snprintf(pinname, l + 5, "PIN/%s", n->net);
    int seen = set_has(&n->seen, pinname, l + 4);
    free(pinname);
    if (seen)
        return 0;
    char *old = xstrndup(n->cap_name.v[n->err_node], strlen(n->cap_name.v[n->err_node]));
    rename_node(n, old, n->net);
    free(old);
    add_receiver(n, n->net, 'P');
    n->nport_at_stub++;
    n->nstub--;
    return 1;
}

/* One .rc line (tokenized): NET NDRV DRIVER NRCV followed by the node tree. */
static void parse_net(rcnet *n)
{
    n->pos = 0;
    const char *nn = netname(take(n), n->netlist);
    n->net = xstrndup(nn, strlen(nn));
    long ndrv = take_count(n, "driver");
    if (ndrv != 1)
        die("%s:%ld: net %s has %ld drivers", n->rc, n->lineno, n->net, ndrv);
    const char *drv = take(n);
    long nrcv = take_count(n, "receiver");
    set_clear(&n->seen);
    vec_clear(&n->cap_name);
    vec_clear(&n->res_a);
    vec_clear(&n->res_b);
    vec_clear(&n->rcv);
    n->ncap = n->nres = 0;
    n->counter = n->nstub = 0;
    n->err_node = -1;
    n->err_r = 0;
    n->dname = pin(drv, &n->dkind, n->rc, n->lineno);
    set_add(&n->seen, drv, strlen(drv));
    n->stack.n = 0;
    while (n->pos < toks.n) {
        char *t = take(n);
        if (!strcmp(t, ",") && !n->stack.n)
            continue;
        if (!n->stack.n && strcmp(t, "("))
            die("%s:%ld: expected '(' not '%s'", n->rc, n->lineno, t);
        if (!strcmp(t, "("))
            open_node(n);
        else if (!strcmp(t, ")"))
            n->stack.n--;
        else if (strcmp(t, ","))
            die("%s:%ld: unexpected '%s'", n->rc, n->lineno, t);
    }
    if (n->stack.n)
        die("%s:%ld: net %s: %zu nodes not closed", n->rc, n->lineno, n->net, n->stack.n);
    if ((long)n->rcv.n != nrcv && !port_at_stub(n, nrcv))
        die("%s:%ld: net %s: %zu receivers, the line says %ld", n->rc, n->lineno, n->net, n->rcv.n, nrcv);
}

/* Everything a net being converted holds. */
static void rcnet_free(rcnet *n)
{
    strvec *lists[] = {&n->cap_name, &n->res_a, &n->res_b, &n->rcv};
    for (size_t l = 0; l < 4; l++) {
        vec_clear(lists[l]);
        free(lists[l]->v);
    }
    set_clear(&n->seen);
    free(n->seen.slot);
    free(n->stack.v);
    free(n->cap_v);
    free(n->res_v);
    free(n->rcv_kind);
    free(n->path_r);
}

/* The net as a SPEF *D_NET. */
static void write_net(FILE *out, const rcnet *n)
{
    double total = 0;
    for (size_t i = 0; i < n->ncap; i++)
        total += n->cap_v[i];
    fprintf(out, "*D_NET %s %.6g\n*CONN\n", n->net, total);
    /* a port that drives the net is a chip input (I); a receiving port an output (O) */
    fprintf(out, "*%c %s %c\n", n->dkind, n->dname, n->dkind == 'P' ? 'I' : 'O');
    for (size_t i = 0; i < n->rcv.n; i++)
        fprintf(out, "*%c %s %c\n", n->rcv_kind[i], n->rcv.v[i], n->rcv_kind[i] == 'P' ? 'O' : 'I');
    fputs("*CAP\n", out);
    for (size_t i = 0; i < n->ncap; i++)
        fprintf(out, "%zu %s %.6g\n", i + 1, n->cap_name.v[i], n->cap_v[i]);
    fputs("*RES\n", out);
    for (size_t i = 0; i < n->nres; i++)
        fprintf(out, "%zu %s %s %.6g\n", i + 1, n->res_a.v[i], n->res_b.v[i], n->res_v[i]);
    fputs("*END\n\n", out);
}

int main(int argc, char **argv)
{
    double scale = 1.0;
    if (argc == 6 && !strcmp(argv[1], "--cap-scale")) {
        char *end;
        scale = strtod(argv[2], &end);
        if (*end || end == argv[2])
            die("--cap-scale: '%s' is not a number", argv[2]);
        argv += 2;
        argc -= 2;
    }
    if (argc != 4)
        die("usage: rc2spef [--cap-scale K] NETLIST.v ROUTED.rc OUT.spef");
    const char *netlist = argv[1], *rc = argv[2], *outp = argv[3];
    netlist_names(netlist);

    FILE *in = fopen(rc, "r");
    if (!in)
        die("%s: cannot open", rc);
    size_t tl = strlen(outp) + 5;
    char *tmp = xmalloc(tl);
    snprintf(tmp, tl, "%s.tmp", outp);
    FILE *out = fopen(tmp, "w");
    if (!out)
        die("%s: cannot write", tmp);
    out_tmp = tmp;
    fputs("*SPEF \"IEEE 1481-1998\"\n*DESIGN \"sf_comp\"\n*DATE \"-\"\n*VENDOR \"semiframe\"\n"
          "*PROGRAM \"syn/asic/rc2spef.c from qrouter RC\"\n*VERSION \"1\"\n*DESIGN_FLOW \"qflow\"\n"
          "*DIVIDER /\n*DELIMITER :\n*BUS_DELIMITER [ ]\n*T_UNIT 1 NS\n*C_UNIT 1 PF\n*R_UNIT 1 OHM\n"
          "*L_UNIT 1 HENRY\n\n",
          out);

    char *line = NULL;
    size_t lcap = 0;
    long nnets = 0, stubs = 0, ports = 0;
    rcnet n = {.rc = rc, .netlist = netlist, .scale = scale};
    while (getline(&line, &lcap, in) > 0) {
        n.lineno++;
        tokenize(line);
        if (!toks.n)
            continue;
        parse_net(&n);
        stubs += n.nstub;
        ports += n.nport_at_stub;
        n.nport_at_stub = 0;
        write_net(out, &n);
        nnets++;
        free(n.dname);
        free(n.net);
    }
    if (ferror(in))
        die("%s: read error", rc);
    fclose(in);
    if (!nnets)
        die("%s: no nets", rc);
    if (fclose(out) != 0)
        die("%s: write error", tmp);
    if (rename(tmp, outp) != 0)
        die("cannot rename %s to %s", tmp, outp);
    out_tmp = NULL;
    free(tmp);
    printf("rc2spef: %ld nets, %ld stub nodes without a new pin kept as wire, %ld output ports"
           " placed at a stub\n", nnets, stubs, ports);
    free(line);
    rcnet_free(&n);
    vec_clear(&toks);
    free(toks.v);
    return 0;
}
