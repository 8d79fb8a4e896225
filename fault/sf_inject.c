/* sf_inject.c — fault selectors in a Yosys JSON netlist (see sf_inject.h). */
#include "sf_inject.h"

#include <jansson.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_file.h"

/* Does JSON bit b equal the site's bit (a number, or "0" "1" "x")? */
static int same_bit(json_t *b, const char *bit)
{
    char buf[32];
    if (json_is_integer(b)) {
        snprintf(buf, sizeof buf, "%lld", (long long)json_integer_value(b));
        return !strcmp(buf, bit);
    }
    return json_is_string(b) && !strcmp(json_string_value(b), bit);
}

/* A site's bit as JSON: a net number (>= 2) or one of the constant strings. */
static json_t *bit_of(const char *bit)
{
    char *e;
    long long v = strtoll(bit, &e, 10);
    return *e || v < 2 ? json_string(bit) : json_integer(v);
}

/* Replace every element of array a equal to bit by the integer nb; how many. */
static int replace(json_t *a, const char *bit, long long nb)
{
    int k = 0;
    for (size_t i = 0; i < json_array_size(a); i++)
        if (same_bit(json_array_get(a, i), bit)) {
            json_array_set_new(a, i, json_integer(nb));
            k++;
        }
    return k;
}

/* The bits of output port p equal to bit, in the port and in its wire (netname w). */
static int port_replace(json_t *p, json_t *w, const char *bit, long long nb)
{
    json_t *pb = json_object_get(p, "bits"), *wb = w ? json_object_get(w, "bits") : NULL;
    int k = 0;
    for (size_t i = 0; i < json_array_size(pb); i++)
        if (same_bit(json_array_get(pb, i), bit)) {
            json_array_set_new(pb, i, json_integer(nb));
            if (wb && i < json_array_size(wb))
                json_array_set_new(wb, i, json_integer(nb));
            k++;
        }
    return k;
}

/* The netlist being rewired: the top module's cells, ports and netnames, and the largest
 * bit number in use. */
typedef struct inj {
    json_t *cells, *ports, *nets;
    long long maxb;
} inj;

/* The top module of Yosys JSON root (attribute top set, else the first); NULL if none. */
static json_t *top_module(json_t *root)
{
    json_t *mods = json_object_get(root, "modules"), *mod = NULL;
    const char *key;
    json_t *v;
    json_object_foreach(mods, key, v) {
        json_t *t = json_object_get(json_object_get(v, "attributes"), "top");
        if (!mod || (t && json_is_string(t) && strtol(json_string_value(t), NULL, 2)))
            mod = v;
    }
    return mod;
}

/* The largest integer in array a, or m if none is larger. */
static long long array_max(json_t *a, long long m)
{
    for (size_t i = 0; i < json_array_size(a); i++)
        if (json_is_integer(json_array_get(a, i)) && json_integer_value(json_array_get(a, i)) > m)
            m = json_integer_value(json_array_get(a, i));
    return m;
}

/* The largest bit number in use, in the netnames and the cells' connections (at least 1). */
static long long max_bit(json_t *cells, json_t *nets)
{
    long long maxb = 1;
    const char *key;
    json_t *v;
    json_object_foreach(nets, key, v)
        maxb = array_max(json_object_get(v, "bits"), maxb);
    json_object_foreach(cells, key, v) {
        const char *pk;
        json_t *pv;
        json_object_foreach(json_object_get(v, "connections"), pk, pv)
            maxb = array_max(pv, maxb);
    }
    return maxb;
}

/* A stem: every cell input and output port bit equal to bit now reads ybit; how many. */
static int rewire_stem(const inj *s, const char *bit, long long ybit)
{
    int hits = 0;
    const char *key;
    json_t *v;
    json_object_foreach(s->cells, key, v) {
        json_t *dirs = json_object_get(v, "port_directions");
        const char *pk;
        json_t *pv;
        json_object_foreach(json_object_get(v, "connections"), pk, pv) {
            const char *d = json_string_value(json_object_get(dirs, pk));
            if (d && !strcmp(d, "input"))
                hits += replace(pv, bit, ybit);
        }
    }
    json_object_foreach(s->ports, key, v) {
        const char *d = json_string_value(json_object_get(v, "direction"));
        if (d && !strcmp(d, "output"))
            hits += port_replace(v, json_object_get(s->nets, key), bit, ybit);
    }
    return hits;
}

/* Output port a's bit index b, if equal to bit, now reads ybit (and its wire); 1 or 0. */
static int rewire_port(const inj *s, const char *bit, const char *a, const char *b, long long ybit)
{
    json_t *p = json_object_get(s->ports, a);
    json_t *bits = p ? json_object_get(p, "bits") : NULL;
    long idx = strtol(b, NULL, 10);
    if (!bits || idx < 0 || (size_t)idx >= json_array_size(bits) || !same_bit(json_array_get(bits, (size_t)idx), bit))
        return 0;
    json_array_set_new(bits, (size_t)idx, json_integer(ybit));
    /* the port's wire (its netname) is the same bits */
    json_t *nb = json_object_get(json_object_get(s->nets, a), "bits");
    if (nb && (size_t)idx < json_array_size(nb))
        json_array_set_new(nb, (size_t)idx, json_integer(ybit));
    return 1;
}

/* Site k (kind, bit, cell or port a, pin or index b; nf fields) now reads ybit: 0, or -1
 * with the error set. */
static int rewire(const inj *s, const char *site, int nf, const char *kind, const char *bit, const char *a,
                  const char *b, long long ybit, const char *in, sf_err *err)
{
    int hits = 0;
    if (nf == 2 && !strcmp(kind, "stem")) {
        hits = rewire_stem(s, bit, ybit);
    } else if (nf == 4 && !strcmp(kind, "pin")) {
        json_t *c = json_object_get(s->cells, a);
        json_t *pv = c ? json_object_get(json_object_get(c, "connections"), b) : NULL;
        if (pv)
            hits = replace(pv, bit, ybit);
    } else if (nf == 4 && !strcmp(kind, "port")) {
        hits = rewire_port(s, bit, a, b, ybit);
    } else {
        return sf_err_set(err, "fault site '%s': expected 'stem BIT', 'pin BIT CELL PIN' or 'port BIT PORT INDEX'",
                          site);
    }
    /* a stem nothing reads: the selector still exists, the fault changes nothing */
    if (!hits && strcmp(kind, "stem"))
        return sf_err_set(err, "fault site '%s': no such reader in %s", site, in);
    return 0;
}

/* Selector k, cell fault_mux_K: Y = S ? stuck-at value : bit. 0, or -1 with the error set. */
static int add_mux(const inj *s, int k, const char *site, const char *bit, int sa, long long sbit, long long ybit,
                   sf_err *err)
{
    char cname[64];
    snprintf(cname, sizeof cname, "fault_mux_%d", k);
    json_t *cell = json_pack("{s:i,s:s,s:{},s:{},s:{s:s,s:s,s:s,s:s},s:{s:[o],s:[s],s:[I],s:[I]}}", "hide_name", 0,
                             "type", "$_MUX_", "parameters", "attributes", "port_directions", "A", "input", "B",
                             "input", "S", "input", "Y", "output", "connections", "A", bit_of(bit), "B",
                             sa ? "1" : "0", "S", (json_int_t)sbit, "Y", (json_int_t)ybit);
    if (!cell)
        return sf_err_set(err, "fault site '%s': JSON error", site);
    json_object_set_new(s->cells, cname, cell);
    return 0;
}

/* Insert the selectors of the n sites, stems in the second pass (pass 1), their select
 * bits into selbit; cur[k] is the latest selector output of site k. 0, or -1 with the
 * error set. */
static int inject_pass(inj *s, int pass, const char *const *sites, const int *sa, int n, long long *selbit,
                       char (*cur)[32], const char *in, sf_err *err)
{
    for (int k = 0; k < n; k++) {
        char kind[16], bit[32], a[512], b[64];
        int nf = sscanf(sites[k], "%15s %31s %511s %63s", kind, bit, a, b);
        if ((nf >= 1 && !strcmp(kind, "stem")) != (pass == 1))
            continue;
        for (int j = 0; j < k; j++)
            if (!strcmp(sites[j], sites[k]) && cur[j][0])
                snprintf(bit, sizeof bit, "%s", cur[j]); /* the latest selector of this site */
        long long sbit = ++s->maxb, ybit = ++s->maxb;
        if (rewire(s, sites[k], nf, kind, bit, a, b, ybit, in, err) ||
            add_mux(s, k, sites[k], bit, sa[k], sbit, ybit, err))
            return -1;
        selbit[k] = sbit;
        snprintf(cur[k], sizeof cur[k], "%lld", ybit);
        for (int j = 0; j < k; j++)
            if (!strcmp(sites[j], sites[k]))
                cur[j][0] = '\0';
    }
    return 0;
}

/* Every site's selector, and the netname fault_sel of their select bits; 0, or -1 with
 * the error set. */
static int inject_all(inj *s, const char *const *sites, const int *sa, int n, const char *in, sf_err *err)
{
    json_t *sel = json_array();
    long long *selbit = calloc((size_t)n + 1, sizeof *selbit);
    /* a site given twice (its SA0 and its SA1) chains its selectors: the later one
     * reads the earlier one's output */
    char (*cur)[32] = sel && selbit ? calloc((size_t)n + 1, sizeof *cur) : NULL;
    int rc = -1;
    if (!cur)
        sf_err_set(err, "out of memory");
    /* branches first: a stem's selector then sits in front of every reader, a branch's
     * selector included */
    else if (!inject_pass(s, 0, sites, sa, n, selbit, cur, in, err) &&
             !inject_pass(s, 1, sites, sa, n, selbit, cur, in, err)) {
        for (int k = 0; k < n; k++)
            json_array_append_new(sel, json_integer(selbit[k]));
        json_object_set_new(s->nets, "fault_sel",
                            json_pack("{s:i,s:o,s:{}}", "hide_name", 0, "bits", sel, "attributes"));
        sel = NULL;
        rc = 0;
    }
    json_decref(sel);
    free(selbit);
    free(cur);
    return rc;
}

int sf_inject_json(const char *in, const char *out, const char *const *sites, const int *sa, int n, sf_err *err)
{
    unsigned char *buf;
    size_t len;
    if (sf_file_read(in, &buf, &len, err))
        return -1;
    json_error_t je;
    json_t *root = json_loadb((const char *)buf, len, 0, &je);
    free(buf);
    if (!root)
        return sf_err_set(err, "%s:%d: not JSON: %s", in, je.line, je.text);
    int rc = -1;
    json_t *mod = top_module(root);
    inj s = {json_object_get(mod, "cells"), json_object_get(mod, "ports"), json_object_get(mod, "netnames"), 1};
    s.maxb = max_bit(s.cells, s.nets);
    if (!mod || !json_is_object(s.cells) || !json_is_object(s.ports) || !json_is_object(s.nets))
        sf_err_set(err, "%s: not a Yosys netlist module", in);
    else if (!inject_all(&s, sites, sa, n, in, err)) {
        if (json_dump_file(root, out, JSON_COMPACT))
            sf_err_set(err, "%s: cannot write", out);
        else
            rc = 0;
    }
    json_decref(root);
    return rc;
}
