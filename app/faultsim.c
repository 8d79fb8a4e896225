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
    if (proven < 0) {
        rc = sf_opt_fail(&cmd, &err);
        goto done;
    }
    if (list_out && write_list(&n, &fl, &err)) {
        rc = sf_opt_fail(&cmd, &err);
        goto done;
    }
    unsigned char *want = calloc((size_t)fl.n + 1, 1);
    int *which = malloc(((size_t)fl.nclass + 1) * sizeof *which), nwhich = 0;
    if (!want || !which) {
        free(want);
        free(which);
        sf_err_set(&err, "out of memory");
        rc = sf_opt_fail(&cmd, &err);
        goto done;
    }
    if (only && read_only(&fl, want, &err)) {
        rc = sf_opt_fail(&cmd, &err);
        free(want);
        free(which);
        goto done;
    }
    for (int c = 0; c < fl.nclass; c++) {
        int i = fl.cls[c];
        if (fl.f[i].why == SF_WHY_NONE && (!only || want[i]))
            which[nwhich++] = i;
    }
    if (inject) {
        rc = do_inject(&n, &fl, &err) ? sf_opt_fail(&cmd, &err) : 0;
        free(want);
        free(which);
        goto done;
    }
    for (int a = 0; a < nargs; a++) {
        sf_vec_set vs;
        if (sf_vec_load(args[a], &vs, &err)) {
            rc = sf_opt_fail(&cmd, &err);
            continue;
        }
        char name[256];
        base(args[a], name, sizeof name);
        if (vs.info.tree) {
            if (!quiet)
                printf("%s: a tree set, skipped (the netlist is one chip)\n", args[a]);
            sf_vec_free(&vs);
            continue;
        }
        sf_fsim_opts o = {threads, no_progress || quiet || !isatty(2) ? NULL : name, !no_split};
        sf_fsim_result r;
        if (sf_fsim_run(&n, &fl, which, nwhich, &vs, &o, &r, &err)) {
            rc = sf_opt_fail(&cmd, &err);
            sf_vec_free(&vs);
            continue;
        }
        long det = 0, pot = 0;
        for (int i = 0; i < nwhich; i++) {
            det += r.det[which[i]] >= 0;
            pot += r.det[which[i]] < 0 && r.pot[which[i]];
        }
        int testable = only ? nwhich : fl.nclass - proven;
        double cov = testable ? 100.0 * (double)det / testable : 100.0;
        if (!quiet) {
            printf("%s: %ld cycles, %d faults, %d classes, %d untestable, %ld of %d detected (%.2f%%; %ld by the "
                   "power-up split), %ld undetected (%ld reach an output as X); good machine: %ld bits compared, %ld "
                   "mismatches; %.1f s\n",
                   args[a], r.cycles, fl.n, only ? nwhich : fl.nclass, only ? 0 : proven, det, testable, cov,
                   r.split_detected, (long)testable - det, pot, r.good_bits, r.good_mismatch, r.seconds);
            if (r.good_mismatch)
                printf("%s: the good machine differs from exp.hex first at %s\n", args[a], r.first_mismatch);
        }
        if (r.good_mismatch) {
            sf_err_set(&err, "%s: the netlist does not reproduce exp.hex (%ld bits; first: %s)", args[a],
                       r.good_mismatch, r.first_mismatch);
            rc = sf_opt_fail(&cmd, &err);
        }
        if (outdir) {
            char path[4096], b1[800], b2[800];
            snprintf(path, sizeof path, "%s/%s.summary", outdir, name);
            FILE *f = fopen(path, "w");
            if (!f) {
                sf_err_set(&err, "%s: cannot write", path);
                rc = sf_opt_fail(&cmd, &err);
            } else {
                fprintf(f, "set %s\ncycles %ld\nfaults %d\nclasses %d\nuntestable %d\ngraded %d\ndetected %ld\n"
                        "split_detected %ld\nx_at_output %ld\ncoverage %.4f\ngood_bits %ld\ngood_mismatch %ld\nseconds %.3f\n"
                        "gate_evals %lld\nfault_cycles %lld\nthreads %d\n",
                        name, r.cycles, fl.n, fl.nclass, proven, nwhich, det, r.split_detected, pot, cov, r.good_bits, r.good_mismatch,
                        r.seconds, r.gate_evals, r.fault_cycles, threads);
                fclose(f);
            }
            snprintf(path, sizeof path, "%s/%s.faults", outdir, name);
            f = fopen(path, "w");
            if (f) {
                fprintf(f, "# class\tmembers\tstatus\tcycle\tsignal\tname\treason\n");
                int *members = calloc((size_t)fl.n + 1, sizeof *members);
                for (int i = 0; members && i < fl.n; i++)
                    members[fl.f[i].rep]++;
                for (int c = 0; c < fl.nclass; c++) {
                    int i = fl.cls[c];
                    const char *st;
                    long cyc = -1;
                    if (fl.f[i].why)
                        st = "untestable";
                    else if (only && !want[i])
                        st = "-";
                    else if (r.det[i] >= 0)
                        st = "detected", cyc = r.det[i];
                    else
                        st = r.pot[i] ? "x" : "undetected";
                    char why[900] = "";
                    if (fl.f[i].why == SF_WHY_BLOCKED && fl.f[i].blocker >= 0)
                        snprintf(why, sizeof why, "%s (%s = %d)", sf_fault_why(fl.f[i].why),
                                 sf_net_name(&n, fl.f[i].blocker), fl.tern[fl.f[i].blocker]);
                    else if (fl.f[i].why)
                        snprintf(why, sizeof why, "%s", sf_fault_why(fl.f[i].why));
                    else if (r.split[i] && r.det[i] >= 0)
                        snprintf(why, sizeof why, "by the power-up case split");
                    fprintf(f, "%d\t%d\t%s\t%ld\t%s\t%s\t%s\n", i, members ? members[i] : 1, st, cyc,
                            sf_fault_signal(&n, &fl, i, b1, sizeof b1), sf_fault_name(&n, &fl, i, b2, sizeof b2), why);
                }
                free(members);
                fclose(f);
            }
            snprintf(path, sizeof path, "%s/%s.curve", outdir, name);
            f = fopen(path, "w");
            if (f) {
                long *per = calloc((size_t)r.cycles + 1, sizeof *per);
                for (int i = 0; per && i < nwhich; i++)
                    if (r.det[which[i]] >= 0)
                        per[r.det[which[i]]]++;
                fprintf(f, "# cycle\tdetected\tcoverage_percent\n");
                long acc = 0;
                for (long c = 0; per && c < r.cycles; c++) {
                    acc += per[c];
                    if (per[c] || c == r.cycles - 1 || c % 64 == 0)
                        fprintf(f, "%ld\t%ld\t%.4f\n", c + 1, acc, testable ? 100.0 * (double)acc / testable : 100.0);
                }
                free(per);
                fclose(f);
            }
        }
        sf_fsim_result_free(&r);
        sf_vec_free(&vs);
    }
    free(want);
    free(which);
done:
    sf_fault_free(&fl);
    sf_net_free(&n);
    return rc;
}
