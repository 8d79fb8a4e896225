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
        if (!strncmp(p, "input", 5))
            kw = 5;
        else if (!strncmp(p, "output", 6))
            kw = 6;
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

/* The netlist's name of an .rc net (a static buffer). */
static const char *netname(const char *n, const char *netlist)
{
    static char *buf;
    static size_t cap;
    size_t len = strlen(n);
    if (len + 1 > cap)
        buf = xrealloc(buf, cap = 2 * len + 64);
    if (set_has(&scalars, n, len))
        return strcpy(buf, n);
    /* NAME[digits] with NAME a vector port */
    if (len >= 3 && n[len - 1] == ']') {
        size_t k = len - 1;
        while (k > 0 && isdigit((unsigned char)n[k - 1]))
            k--;
        if (k < len - 1 && k > 1 && n[k - 1] == '[' && set_has(&vectors, n, k - 1))
            return strcpy(buf, n);
    }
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
    long lineno = 0, nnets = 0, stubs = 0;
    strset seen = {0};
    strvec cap_name = {0}, res_a = {0}, res_b = {0}, rcv = {0};
    double *cap_v = NULL, *res_v = NULL;
    size_t cv_cap = 0, rv_cap = 0;
    char *rcv_kind = NULL;
    size_t rk_cap = 0;
    strvec stack = {0}; /* node names of the open nodes (not owned) */
    while (getline(&line, &lcap, in) > 0) {
        lineno++;
        tokenize(line);
        if (!toks.n)
            continue;
        size_t pos = 0;
#define TAKE() (pos < toks.n ? toks.v[pos++] : (die("%s:%ld: line ends early", rc, lineno), (char *)NULL))
        const char *nn = netname(TAKE(), netlist);
        char *net = xstrndup(nn, strlen(nn));
        char *e;
        long ndrv = strtol(TAKE(), &e, 10);
        if (*e)
            die("%s:%ld: net %s: bad driver count", rc, lineno, net);
        if (ndrv != 1)
            die("%s:%ld: net %s has %ld drivers", rc, lineno, net, ndrv);
        const char *drv = TAKE();
        long nrcv = strtol(TAKE(), &e, 10);
        if (*e)
            die("%s:%ld: net %s: bad receiver count", rc, lineno, net);
        set_clear(&seen);
        vec_clear(&cap_name);
        vec_clear(&res_a);
        vec_clear(&res_b);
        vec_clear(&rcv);
        size_t ncap = 0, nres = 0;
        long counter = 0, nstub = 0;
        char dkind;
        char *dname = pin(drv, &dkind, rc, lineno);
        set_add(&seen, drv, strlen(drv));
        stack.n = 0;
        while (pos < toks.n) {
            char *t = TAKE();
            if (!strcmp(t, ",") && !stack.n)
                continue;
            if (!stack.n && strcmp(t, "("))
                die("%s:%ld: expected '(' not '%s'", rc, lineno, t);
            if (!strcmp(t, "(")) {
                /* a node: R C [pin], its parent the open node (or the driver) */
                const char *parent = stack.n ? stack.v[stack.n - 1] : dname;
                double r = strtod(TAKE(), &e);
                if (*e)
                    die("%s:%ld: net %s: bad resistance", rc, lineno, net);
                double c = strtod(TAKE(), &e) * scale;
                if (*e)
                    die("%s:%ld: net %s: bad capacitance", rc, lineno, net);
                char *me = NULL;
                const char *nx = pos < toks.n ? toks.v[pos] : NULL;
                if (nx && strcmp(nx, "(") && strcmp(nx, ")") && strcmp(nx, ",")) {
                    pos++;
                    if (!strcmp(nx, "ERROR") || set_has(&seen, nx, strlen(nx))) {
                        nstub++;
                    } else {
                        char k;
                        set_add(&seen, nx, strlen(nx));
                        me = pin(nx, &k, rc, lineno);
                        if (rcv.n == rk_cap)
                            rcv_kind = xrealloc(rcv_kind, rk_cap = rk_cap ? 2 * rk_cap : 256);
                        rcv_kind[rcv.n] = k;
                        vec_push(&rcv, xstrndup(me, strlen(me)));
                    }
                }
                if (!me) {
                    size_t l = strlen(net) + 24;
                    me = xmalloc(l);
                    snprintf(me, l, "%s:%ld", net, ++counter);
                }
                if (ncap == cv_cap)
                    cap_v = xrealloc(cap_v, (cv_cap = cv_cap ? 2 * cv_cap : 256) * sizeof *cap_v);
                cap_v[ncap++] = c;
                vec_push(&cap_name, me);
                if (nres == rv_cap)
                    res_v = xrealloc(res_v, (rv_cap = rv_cap ? 2 * rv_cap : 256) * sizeof *res_v);
                res_v[nres++] = r > 1e-3 ? r : 1e-3;
                vec_push(&res_a, xstrndup(parent, strlen(parent)));
                vec_push(&res_b, xstrndup(me, strlen(me)));
                vec_push(&stack, me);
            } else if (!strcmp(t, ")")) {
                stack.n--;
            } else if (strcmp(t, ",")) {
                die("%s:%ld: unexpected '%s'", rc, lineno, t);
            }
        }
        if (stack.n)
            die("%s:%ld: net %s: %zu nodes not closed", rc, lineno, net, stack.n);
#undef TAKE
        stubs += nstub;
        if ((long)rcv.n != nrcv)
            die("%s:%ld: net %s: %zu receivers, the line says %ld", rc, lineno, net, rcv.n, nrcv);
        double total = 0;
        for (size_t i = 0; i < ncap; i++)
            total += cap_v[i];
        fprintf(out, "*D_NET %s %.6g\n*CONN\n", net, total);
        /* a port that drives the net is a chip input (I); a receiving port an output (O) */
        fprintf(out, "*%c %s %c\n", dkind, dname, dkind == 'P' ? 'I' : 'O');
        for (size_t i = 0; i < rcv.n; i++)
            fprintf(out, "*%c %s %c\n", rcv_kind[i], rcv.v[i], rcv_kind[i] == 'P' ? 'O' : 'I');
        fputs("*CAP\n", out);
        for (size_t i = 0; i < ncap; i++)
            fprintf(out, "%zu %s %.6g\n", i + 1, cap_name.v[i], cap_v[i]);
        fputs("*RES\n", out);
        for (size_t i = 0; i < nres; i++)
            fprintf(out, "%zu %s %s %.6g\n", i + 1, res_a.v[i], res_b.v[i], res_v[i]);
        fputs("*END\n\n", out);
        nnets++;
        free(dname);
        free(net);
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
    printf("rc2spef: %ld nets, %ld stub nodes without a new pin kept as wire\n", nnets, stubs);
    free(line);
    return 0;
}
