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
    json_t *mods = json_object_get(root, "modules"), *mod = NULL;
    const char *key;
    json_t *v;
    json_object_foreach(mods, key, v) {
        json_t *t = json_object_get(json_object_get(v, "attributes"), "top");
        if (!mod || (t && json_is_string(t) && strtol(json_string_value(t), NULL, 2)))
            mod = v;
    }
    json_t *cells = json_object_get(mod, "cells"), *ports = json_object_get(mod, "ports");
    json_t *nets = json_object_get(mod, "netnames");
    if (!mod || !json_is_object(cells) || !json_is_object(ports) || !json_is_object(nets)) {
        sf_err_set(err, "%s: not a Yosys netlist module", in);
        goto out;
    }
    /* the largest bit number in use */
    long long maxb = 1;
    json_object_foreach(nets, key, v) {
        json_t *bits = json_object_get(v, "bits");
        for (size_t i = 0; i < json_array_size(bits); i++)
            if (json_is_integer(json_array_get(bits, i)) && json_integer_value(json_array_get(bits, i)) > maxb)
                maxb = json_integer_value(json_array_get(bits, i));
    }
    json_object_foreach(cells, key, v) {
        const char *pk;
        json_t *pv;
        json_object_foreach(json_object_get(v, "connections"), pk, pv)
            for (size_t i = 0; i < json_array_size(pv); i++)
                if (json_is_integer(json_array_get(pv, i)) && json_integer_value(json_array_get(pv, i)) > maxb)
                    maxb = json_integer_value(json_array_get(pv, i));
    }
    json_t *sel = json_array();
    long long *selbit = calloc((size_t)n + 1, sizeof *selbit);
    if (!sel || !selbit) {
        free(selbit);
        json_decref(sel);
        sf_err_set(err, "out of memory");
        goto out;
    }
    /* a site given twice (its SA0 and its SA1) chains its selectors: the later one
     * reads the earlier one's output */
    char (*cur)[32] = calloc((size_t)n + 1, sizeof *cur);
    if (!cur) {
        free(selbit);
        json_decref(sel);
        sf_err_set(err, "out of memory");
        goto out;
    }
    /* branches first: a stem's selector then sits in front of every reader, a branch's
     * selector included */
    for (int pass = 0; pass < 2; pass++)
    for (int k = 0; k < n; k++) {
        char kind[16], bit[32], a[512], b[64];
        int nf = sscanf(sites[k], "%15s %31s %511s %63s", kind, bit, a, b);
        if ((nf >= 1 && !strcmp(kind, "stem")) != (pass == 1))
            continue;
        for (int j = 0; j < k; j++)
            if (!strcmp(sites[j], sites[k]) && cur[j][0])
                snprintf(bit, sizeof bit, "%s", cur[j]); /* the latest selector of this site */
        long long sbit = ++maxb, ybit = ++maxb;
        int hits = 0;
        if (nf == 2 && !strcmp(kind, "stem")) {
            json_object_foreach(cells, key, v) {
                json_t *dirs = json_object_get(v, "port_directions");
                const char *pk;
                json_t *pv;
                json_object_foreach(json_object_get(v, "connections"), pk, pv) {
                    const char *d = json_string_value(json_object_get(dirs, pk));
                    if (d && !strcmp(d, "input"))
                        hits += replace(pv, bit, ybit);
                }
            }
            json_object_foreach(ports, key, v) {
                const char *d = json_string_value(json_object_get(v, "direction"));
                if (d && !strcmp(d, "output"))
                    hits += port_replace(v, json_object_get(nets, key), bit, ybit);
            }
        } else if (nf == 4 && !strcmp(kind, "pin")) {
            json_t *c = json_object_get(cells, a);
            json_t *pv = c ? json_object_get(json_object_get(c, "connections"), b) : NULL;
            if (pv)
                hits = replace(pv, bit, ybit);
        } else if (nf == 4 && !strcmp(kind, "port")) {
            json_t *p = json_object_get(ports, a);
            json_t *bits = p ? json_object_get(p, "bits") : NULL;
            long idx = strtol(b, NULL, 10);
            if (bits && idx >= 0 && (size_t)idx < json_array_size(bits) &&
                same_bit(json_array_get(bits, (size_t)idx), bit)) {
                json_array_set_new(bits, (size_t)idx, json_integer(ybit));
                /* the port's wire (its netname) is the same bits */
                json_t *nb = json_object_get(json_object_get(nets, a), "bits");
                if (nb && (size_t)idx < json_array_size(nb))
                    json_array_set_new(nb, (size_t)idx, json_integer(ybit));
                hits = 1;
            }
        } else {
            sf_err_set(err, "fault site '%s': expected 'stem BIT', 'pin BIT CELL PIN' or 'port BIT PORT INDEX'",
                       sites[k]);
            json_decref(sel);
            free(selbit);
            free(cur);
            goto out;
        }
        if (!hits) {
            /* a stem nothing reads: the selector still exists, the fault changes nothing */
            if (strcmp(kind, "stem")) {
                sf_err_set(err, "fault site '%s': no such reader in %s", sites[k], in);
                json_decref(sel);
                free(selbit);
                free(cur);
                goto out;
            }
        }
        char cname[64];
        snprintf(cname, sizeof cname, "fault_mux_%d", k);
        json_t *cell = json_pack("{s:i,s:s,s:{},s:{},s:{s:s,s:s,s:s,s:s},s:{s:[o],s:[s],s:[I],s:[I]}}", "hide_name", 0,
                                 "type", "$_MUX_", "parameters", "attributes", "port_directions", "A", "input", "B",
                                 "input", "S", "input", "Y", "output", "connections", "A", bit_of(bit), "B",
                                 sa[k] ? "1" : "0", "S", (json_int_t)sbit, "Y", (json_int_t)ybit);
        if (!cell) {
            sf_err_set(err, "fault site '%s': JSON error", sites[k]);
            json_decref(sel);
            free(selbit);
            free(cur);
            goto out;
        }
        json_object_set_new(cells, cname, cell);
        selbit[k] = sbit;
        snprintf(cur[k], sizeof cur[k], "%lld", ybit);
        for (int j = 0; j < k; j++)
            if (!strcmp(sites[j], sites[k]))
                cur[j][0] = '\0';
    }
    for (int k = 0; k < n; k++)
        json_array_append_new(sel, json_integer(selbit[k]));
    free(selbit);
    free(cur);
    json_object_set_new(nets, "fault_sel", json_pack("{s:i,s:o,s:{}}", "hide_name", 0, "bits", sel, "attributes"));
    if (json_dump_file(root, out, JSON_COMPACT)) {
        sf_err_set(err, "%s: cannot write", out);
        goto out;
    }
    rc = 0;
out:
    json_decref(root);
    return rc;
}
