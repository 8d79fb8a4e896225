/* faultsim.c — `semiframe faultsim`: stuck-at fault coverage of vector sets on a
 * gate-level netlist (docs/fault.md).
 *
 * Reads the netlist (Yosys JSON of simple gates and D flip-flops, syn/sf_gates.sh),
 * lists its single stuck-at faults, collapses the equivalent ones, proves the ones it
 * can untestable, and simulates every chip vector set given (vectors/sf_vec.h) with
 * the faults 64 at a time (fault/sf_fsim.h). One line a set; with --out, per set the
 * files docs/fault.md describes (summary, every fault's outcome, coverage per cycle). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_err.h"
#include "sf_fault.h"
#include "sf_file.h"
#include "sf_fsim.h"
#include "sf_inject.h"
#include "sf_net.h"
#include "sf_opt.h"
#include "sf_vec.h"

static const char *netlist, *top, *clock_name = "clk", *reset = "rst", *outdir, *only, *list_out, *inject;
static int threads = 1, quiet, no_progress, no_split;
static const sf_opt opts[] = {
    {"netlist", 'n', SF_OPT_STR, &netlist, "FILE", "the gate-level netlist, Yosys JSON (syn/sf_gates.sh)", 0, 0, NULL},
    {"top", 0, SF_OPT_STR, &top, "NAME", "its module (default: the top one)", 0, 0, NULL},
    {"clock", 0, SF_OPT_STR, &clock_name, "NAME", "the clock input (default clk)", 0, 0, NULL},
    {"reset", 0, SF_OPT_STR, &reset, "NAME", "the synchronous reset input, for the untestable-fault proofs (default rst;\n"
     "'none': every state counts as reachable)", 0, 0, NULL},
    {"threads", 'j', SF_OPT_INT, &threads, "N", "threads (default 1)", 1, 64, NULL},
    {"faults", 0, SF_OPT_STR, &only, "FILE", "simulate only these faults: one fault number a line ('#' comments)", 0, 0, NULL},
    {"out", 'o', SF_OPT_STR, &outdir, "DIR", "write DIR/<set>.summary, DIR/<set>.faults, DIR/<set>.curve", 0, 0, NULL},
    {"list", 0, SF_OPT_STR, &list_out, "FILE", "write the fault list (every fault, its class and its site) to FILE", 0, 0, NULL},
    {"inject", 0, SF_OPT_STR, &inject, "OUT.json", "write the netlist with a selector for each fault of --faults (in\n"
     "their order): fault_sel bit k switches fault k on (docs/fault.md, cross-check); no simulation", 0, 0, NULL},
    {"no-split", 0, SF_OPT_FLAG, &no_split, NULL, "no power-up case split for faults that reach an output as X\n"
     "(docs/fault.md, \"Reset and power-up\")", 0, 0, NULL},
    {"no-progress", 0, SF_OPT_FLAG, &no_progress, NULL, "no progress line on stderr", 0, 0, NULL},
    {"quiet", 'q', SF_OPT_FLAG, &quiet, NULL, "print nothing but errors", 0, 0, NULL},
    {0},
};
static const sf_cmd cmd = {
    "faultsim", "--netlist NET.json [options] SET...",
    "Grade vector sets (chip sets, docs/vectors.md) by single stuck-at fault coverage of a gate-level netlist.\n",
    opts, 0, -1,
    "Per set one line: cycles, faults (listed, collapsed classes), classes proven untestable, detected,\n"
    "coverage = detected / (classes - untestable), and the good machine's check: every compared bit of\n"
    "exp.hex reproduced by the netlist (exit status 1 otherwise). Tree sets are skipped (the netlist is\n"
    "one chip). Fault numbers are the --list file's. Exit status 0, 1 on an input error or a good-machine\n"
    "mismatch, 2 for bad usage.\n",
    NULL};

static int write_list(const sf_net *n, const sf_flist *fl, sf_err *err)
{
    FILE *f = fopen(list_out, "w");
    if (!f)
        return sf_err_set(err, "%s: cannot write", list_out);
    fprintf(f, "# fault\tclass\tuntestable\tsite\tname\n");
    char b1[800], b2[800];
    for (int i = 0; i < fl->n; i++)
        fprintf(f, "%d\t%d\t%s\t%s\t%s\n", i, fl->f[i].rep, fl->f[i].why ? "yes" : "no", sf_fault_site(n, fl, i, b1, sizeof b1),
                sf_fault_name(n, fl, i, b2, sizeof b2));
    if (fclose(f))
        return sf_err_set(err, "%s: write failed", list_out);
    return 0;
}

/* The fault numbers of --faults: representatives only (a member stands for its class). */
static int read_only(const sf_flist *fl, unsigned char *want, sf_err *err)
{
    unsigned char *buf;
    size_t len;
    if (sf_file_read(only, &buf, &len, err))
        return -1;
    char *s = (char *)buf, *end = s + len;
    int ln = 0;
    while (s < end) {
        char *nl = memchr(s, '\n', (size_t)(end - s));
        char *e = nl ? nl : end;
        ln++;
        char line[64];
        size_t l = (size_t)(e - s);
        if (l && s[l - 1] == '\r')
            l--;
        if (l && s[0] != '#') {
            if (l >= sizeof line) {
                free(buf);
                return sf_err_set(err, "%s:%d: expected a fault number", only, ln);
            }
            memcpy(line, s, l);
            line[l] = '\0';
            char *t;
            long v = strtol(line, &t, 10);
            if (*t || t == line || v < 0 || v >= fl->n) {
                free(buf);
                return sf_err_set(err, "%s:%d: '%s': expected a fault number 0..%d", only, ln, line, fl->n - 1);
            }
            want[fl->f[v].rep] = 1;
        }
        s = nl ? nl + 1 : end;
    }
    free(buf);
    return 0;
}

/* --inject: the faults of --faults in their order, as they are listed (not their classes). */
static int do_inject(const sf_net *n, const sf_flist *fl, sf_err *err)
{
    unsigned char *buf;
    size_t len;
    if (sf_file_read(only, &buf, &len, err))
        return -1;
    int cap = 64, k = 0, rc = -1;
    char **sites = malloc((size_t)cap * sizeof *sites);
    int *sa = malloc((size_t)cap * sizeof *sa);
    char *s = (char *)buf, *end = s + len;
    while (sites && sa && s < end) {
        char *nl = memchr(s, '\n', (size_t)(end - s)), *e = nl ? nl : end;
        if (e > s && s[0] != '#') {
            long v = strtol(s, NULL, 10);
            if (v < 0 || v >= fl->n) {
                sf_err_set(err, "%s: fault %ld: no such fault", only, v);
                goto out;
            }
            if (k == cap) {
                cap *= 2;
                char **ns = realloc(sites, (size_t)cap * sizeof *sites);
                int *nsa = realloc(sa, (size_t)cap * sizeof *sa);
                if (ns)
                    sites = ns;
                if (nsa)
                    sa = nsa;
                if (!ns || !nsa)
                    break;
            }
            char b[900];
            sites[k] = strdup(sf_fault_site(n, fl, (int)v, b, sizeof b));
            sa[k] = fl->f[v].sa;
            k++;
        }
        s = nl ? nl + 1 : end;
    }
    if (!sites || !sa || s < end) {
        sf_err_set(err, "out of memory");
        goto out;
    }
    rc = sf_inject_json(netlist, inject, (const char *const *)sites, sa, k, err);
out:
    for (int i = 0; sites && i < k; i++)
        free(sites[i]);
    free(sites);
    free(sa);
    free(buf);
    return rc;
}

static const char *base(const char *dir, char *buf, size_t len)
{
    size_t l = strlen(dir);
    while (l > 1 && dir[l - 1] == '/')
        l--;
    const char *s = dir + l;
    while (s > dir && s[-1] != '/')
        s--;
    snprintf(buf, len, "%.*s", (int)(dir + l - s), s);
    return buf;
}

/* What grading a set needs: the netlist, its faults (proven untestable: proven), the
 * --faults selection want and the classes simulated, which[0 .. nwhich-1]. */
typedef struct grading {
    const sf_net *n;
    const sf_flist *fl;
    const unsigned char *want;
    const int *which;
    int nwhich, proven;
} grading;

/* One set's outcome: its name, the simulation's result, and the counts of its line. */
typedef struct graded {
    const char *name;
    sf_fsim_result r;
    long det, pot;
    int testable;
    double cov;
} graded;

/* SET.summary: the set's counts, one "key value" a line; 0, or -1 with the error set. */
static int write_summary(const grading *g, const graded *s, const char *path, sf_err *err)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return sf_err_set(err, "%s: cannot write", path);
    const sf_fsim_result *r = &s->r;
    fprintf(f, "set %s\ncycles %ld\nfaults %d\nclasses %d\nuntestable %d\ngraded %d\ndetected %ld\n"
            "split_detected %ld\nx_at_output %ld\ncoverage %.4f\ngood_bits %ld\ngood_mismatch %ld\nseconds %.3f\n"
            "gate_evals %lld\nfault_cycles %lld\nthreads %d\n",
            s->name, r->cycles, g->fl->n, g->fl->nclass, g->proven, g->nwhich, s->det, r->split_detected, s->pot,
            s->cov, r->good_bits, r->good_mismatch, r->seconds, r->gate_evals, r->fault_cycles, threads);
    fclose(f);
    return 0;
}

/* Class i's status in SET.faults and its first detecting cycle (-1: none). */
static const char *fault_status(const grading *g, const sf_fsim_result *r, int i, long *cyc)
{
    const sf_fault *F = &g->fl->f[i];
    *cyc = -1;
    if (F->why)
        return "untestable";
    if (only && !g->want[i])
        return "-";
    if (r->det[i] >= 0) {
        *cyc = r->det[i];
        return "detected";
    }
    return r->pot[i] ? "x" : "undetected";
}

/* Class i's reason in SET.faults: why it is untestable, or that the case split found it. */
static void fault_reason(const grading *g, const sf_fsim_result *r, int i, char *why, size_t len)
{
    const sf_flist *fl = g->fl;
    why[0] = '\0';
    if (fl->f[i].why == SF_WHY_BLOCKED && fl->f[i].blocker >= 0)
        snprintf(why, len, "%s (%s = %d)", sf_fault_why(fl->f[i].why), sf_net_name(g->n, fl->f[i].blocker),
                 fl->tern[fl->f[i].blocker]);
    else if (fl->f[i].why)
        snprintf(why, len, "%s", sf_fault_why(fl->f[i].why));
    else if (r->split[i] && r->det[i] >= 0)
        snprintf(why, len, "by the power-up case split");
}

/* SET.faults: every class, its members, status, cycle, signal, name and reason; 0, or -1
 * with the error set. */
static int write_faults(const grading *g, const graded *s, const char *path, sf_err *err)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return sf_err_set(err, "%s: cannot write", path);
    const sf_flist *fl = g->fl;
    fprintf(f, "# class\tmembers\tstatus\tcycle\tsignal\tname\treason\n");
    int *members = calloc((size_t)fl->n + 1, sizeof *members);
    for (int i = 0; members && i < fl->n; i++)
        members[fl->f[i].rep]++;
    char b1[800], b2[800], why[900];
    for (int c = 0; c < fl->nclass; c++) {
        int i = fl->cls[c];
        long cyc;
        const char *st = fault_status(g, &s->r, i, &cyc);
        fault_reason(g, &s->r, i, why, sizeof why);
        fprintf(f, "%d\t%d\t%s\t%ld\t%s\t%s\t%s\n", i, members ? members[i] : 1, st, cyc,
                sf_fault_signal(g->n, fl, i, b1, sizeof b1), sf_fault_name(g->n, fl, i, b2, sizeof b2), why);
    }
    free(members);
    fclose(f);
    return 0;
}

/* SET.curve: classes detected and coverage by cycle (the cycles that detect, every 64th
 * and the last); 0, or -1 with the error set. */
static int write_curve(const grading *g, const graded *s, const char *path, sf_err *err)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return sf_err_set(err, "%s: cannot write", path);
    const sf_fsim_result *r = &s->r;
    long *per = calloc((size_t)r->cycles + 1, sizeof *per);
    for (int i = 0; per && i < g->nwhich; i++)
        if (r->det[g->which[i]] >= 0)
            per[r->det[g->which[i]]]++;
    fprintf(f, "# cycle\tdetected\tcoverage_percent\n");
    long acc = 0;
    for (long c = 0; per && c < r->cycles; c++) {
        acc += per[c];
        if (per[c] || c == r->cycles - 1 || c % 64 == 0)
            fprintf(f, "%ld\t%ld\t%.4f\n", c + 1, acc, s->testable ? 100.0 * (double)acc / s->testable : 100.0);
    }
    free(per);
    fclose(f);
    return 0;
}

/* --out: OUTDIR/SET.summary, .faults and .curve; 0, or the exit status of the failures
 * (each reported on a line). */
static int write_outputs(const grading *g, const graded *s)
{
    static const char *const ext[3] = {"summary", "faults", "curve"};
    int (*const writer[3])(const grading *, const graded *, const char *, sf_err *) = {write_summary, write_faults,
                                                                                       write_curve};
    int rc = 0;
    for (int k = 0; k < 3; k++) {
        char path[4096];
        sf_err err;
        snprintf(path, sizeof path, "%s/%s.%s", outdir, s->name, ext[k]);
        if (writer[k](g, s, path, &err))
            rc = sf_opt_fail(&cmd, &err);
    }
    return rc;
}

/* The set's line (and, on a good-machine mismatch, where it differs first). */
static void print_line(const grading *g, const graded *s, const char *set)
{
    const sf_fsim_result *r = &s->r;
    printf("%s: %ld cycles, %d faults, %d classes, %d untestable, %ld of %d detected (%.2f%%; %ld by the "
           "power-up split), %ld undetected (%ld reach an output as X); good machine: %ld bits compared, %ld "
           "mismatches; %.1f s\n",
           set, r->cycles, g->fl->n, only ? g->nwhich : g->fl->nclass, only ? 0 : g->proven, s->det, s->testable,
           s->cov, r->split_detected, (long)s->testable - s->det, s->pot, r->good_bits, r->good_mismatch, r->seconds);
    if (r->good_mismatch)
        printf("%s: the good machine differs from exp.hex first at %s\n", set, r->first_mismatch);
}

/* The classes detected and those that reach an output as X, and the coverage. */
static void count_set(const grading *g, graded *s)
{
    s->det = s->pot = 0;
    for (int i = 0; i < g->nwhich; i++) {
        s->det += s->r.det[g->which[i]] >= 0;
        s->pot += s->r.det[g->which[i]] < 0 && s->r.pot[g->which[i]];
    }
    s->testable = only ? g->nwhich : g->fl->nclass - g->proven;
    s->cov = s->testable ? 100.0 * (double)s->det / s->testable : 100.0;
}

/* Grade the simulated set vs (directory set): its line, the good machine's check, the
 * --out files; 0 or the exit status. */
static int grade_sim(const grading *g, const sf_vec_set *vs, const char *set, const char *name)
{
    sf_err err;
    sf_fsim_opts o = {threads, no_progress || quiet || !isatty(2) ? NULL : name, !no_split};
    graded s = {.name = name};
    if (sf_fsim_run(g->n, g->fl, g->which, g->nwhich, vs, &o, &s.r, &err))
        return sf_opt_fail(&cmd, &err);
    count_set(g, &s);
    if (!quiet)
        print_line(g, &s, set);
    int rc = 0;
    if (s.r.good_mismatch) {
        sf_err_set(&err, "%s: the netlist does not reproduce exp.hex (%ld bits; first: %s)", set, s.r.good_mismatch,
                   s.r.first_mismatch);
        rc = sf_opt_fail(&cmd, &err);
    }
    if (outdir && write_outputs(g, &s))
        rc = SF_EXIT_FAIL;
    sf_fsim_result_free(&s.r);
    return rc;
}

/* Load and grade one vector set (a tree set is skipped); 0 or the exit status. */
static int grade_set(const grading *g, const char *set)
{
    sf_err err;
    sf_vec_set vs;
    if (sf_vec_load(set, &vs, &err))
        return sf_opt_fail(&cmd, &err);
    char name[256];
    base(set, name, sizeof name);
    int rc = 0;
    if (vs.info.tree) {
        if (!quiet)
            printf("%s: a tree set, skipped (the netlist is one chip)\n", set);
    } else {
        rc = grade_sim(g, &vs, set, name);
    }
    sf_vec_free(&vs);
    return rc;
}

/* The classes to simulate: not proven untestable, and with --faults among want (read
 * from it); 0, or -1 with the error set. */
static int select_faults(const sf_flist *fl, unsigned char *want, int *which, int *nwhich, sf_err *err)
{
    if (only && read_only(fl, want, err))
        return -1;
    *nwhich = 0;
    for (int c = 0; c < fl->nclass; c++) {
        int i = fl->cls[c];
        if (fl->f[i].why == SF_WHY_NONE && (!only || want[i]))
            which[(*nwhich)++] = i;
    }
    return 0;
}

/* After the fault list and its proofs: --list, the selection, then --inject or the
 * grading of every set; the exit status. */
static int run(const sf_net *n, const sf_flist *fl, int proven, const char **args, int nargs)
{
    sf_err err;
    if (list_out && write_list(n, fl, &err))
        return sf_opt_fail(&cmd, &err);
    unsigned char *want = calloc((size_t)fl->n + 1, 1);
    int *which = malloc(((size_t)fl->nclass + 1) * sizeof *which), nwhich = 0, rc = 0;
    if (!want || !which) {
        sf_err_set(&err, "out of memory");
        rc = sf_opt_fail(&cmd, &err);
    } else if (select_faults(fl, want, which, &nwhich, &err)) {
        rc = sf_opt_fail(&cmd, &err);
    } else if (inject) {
        rc = do_inject(n, fl, &err) ? sf_opt_fail(&cmd, &err) : 0;
    } else {
        grading g = {n, fl, want, which, nwhich, proven};
        for (int a = 0; a < nargs; a++) {
            int r = grade_set(&g, args[a]);
            if (r)
                rc = r;
        }
    }
    free(want);
    free(which);
    return rc;
}

int main(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    if (!netlist)
        return sf_opt_usage_error(&cmd, "--netlist: required");
    if (inject && !only)
        return sf_opt_usage_error(&cmd, "--inject: needs --faults");
    if (!nargs && !list_out && !inject)
        return sf_opt_usage_error(&cmd, "no vector set given");
    sf_err err;
    sf_net n;
    sf_flist fl;
    if (sf_net_read_json(netlist, top, clock_name, &n, &err))
        return sf_opt_fail(&cmd, &err);
    if (sf_fault_list(&n, &fl, &err)) {
        sf_net_free(&n);
        return sf_opt_fail(&cmd, &err);
    }
    int proven = sf_fault_prove(&n, &fl, strcmp(reset, "none") ? reset : NULL, &err);
    if (proven < 0)
        rc = sf_opt_fail(&cmd, &err);
    else
        rc = run(&n, &fl, proven, args, nargs);
    sf_fault_free(&fl);
    sf_net_free(&n);
    return rc;
}
