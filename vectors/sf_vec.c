/* sf_vec.c — vector sets: port lists, writing lines, reading and checking (see sf_vec.h). */
#include "sf_vec.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_file.h"

/* ------------------------------------------------------------------ port lists */

static void port(sf_vec_port *p, int *k, int width, const char *fmt, int idx)
{
    if (p) {
        snprintf(p[*k].name, sizeof p[*k].name, fmt, idx);
        p[*k].width = width;
    }
    (*k)++;
}

int sf_vec_chip_ports(int out, int w, int tag_w, int pass_w, sf_vec_port *p)
{
    int k = 0, tu = 3 + tag_w + pass_w;
    if (!out) {
        static const char *const ONE[] = {"rst", "s_axis_a_tvalid", "s_axis_a_tlast", "s_axis_b_tvalid",
                                          "s_axis_b_tlast", "m_axis_tready"};
        for (size_t i = 0; i < sizeof ONE / sizeof ONE[0]; i++)
            port(p, &k, 1, ONE[i], 0);
        port(p, &k, tu, "s_axis_a_tuser", 0);
        port(p, &k, tu, "s_axis_b_tuser", 0);
        port(p, &k, 4 * w, "s_axis_a_tdata", 0);
        port(p, &k, 4 * w, "s_axis_b_tdata", 0);
    } else {
        static const char *const ONE[] = {"s_axis_a_tready", "s_axis_b_tready", "m_axis_tvalid", "m_axis_tlast",
                                          "stat_sat",        "stat_sync_err",   "stat_drop"};
        for (size_t i = 0; i < sizeof ONE / sizeof ONE[0]; i++)
            port(p, &k, 1, ONE[i], 0);
        port(p, &k, tu, "m_axis_tuser", 0);
        port(p, &k, 4 * w, "m_axis_tdata", 0);
    }
    return k;
}

int sf_vec_tree_ports(int out, int w, int n, int nc, int tag_w, int leaf_tu, sf_vec_port *p)
{
    int k = 0;
    if (!out) {
        port(p, &k, 1, "rst", 0);
        for (int i = n - 1; i >= 0; i--)
            port(p, &k, 1, "s_axis_tvalid[%d]", i);
        for (int i = n - 1; i >= 0; i--)
            port(p, &k, 1, "s_axis_tlast[%d]", i);
        port(p, &k, 1, "m_axis_tready", 0);
        for (int i = n - 1; i >= 0; i--)
            port(p, &k, leaf_tu, "s_axis_tuser[%d]", i);
        for (int i = n - 1; i >= 0; i--)
            port(p, &k, 4 * w, "s_axis_tdata[%d]", i);
    } else {
        for (int i = n - 1; i >= 0; i--)
            port(p, &k, 1, "s_axis_tready[%d]", i);
        static const char *const ONE[] = {"m_axis_tvalid", "m_axis_tlast", "stat_sat", "stat_sync_err", "stat_drop"};
        for (size_t i = 0; i < sizeof ONE / sizeof ONE[0]; i++)
            port(p, &k, 1, ONE[i], 0);
        static const char *const NODE[] = {"node_stat_sat[%d]", "node_stat_sync_err[%d]", "node_stat_drop[%d]"};
        for (size_t j = 0; j < sizeof NODE / sizeof NODE[0]; j++)
            for (int c = nc - 1; c >= 0; c--)
                port(p, &k, 1, NODE[j], c);
        port(p, &k, 3 + tag_w, "m_axis_tuser", 0);
        port(p, &k, 4 * w, "m_axis_tdata", 0);
    }
    return k;
}

void sf_vec_write_list(FILE *f, const char *key, const sf_vec_port *p, int n)
{
    fputs(key, f);
    for (int i = 0; i < n; i++)
        fprintf(f, " %s:%d", p[i].name, p[i].width);
    fputc('\n', f);
}

/* '_' before field i (i > 0) unless it and the one before are both one bit wide. */
static int sep_before(int prev_width, int width) { return prev_width > 1 || width > 1; }

void sf_vec_put_line(FILE *f, const sf_vec_port *p, int n, const sf_vec_val *val)
{
    for (int i = 0; i < n; i++) {
        if (i && sep_before(p[i - 1].width, p[i].width))
            fputc('_', f);
        int nd = (p[i].width + 3) / 4;
        for (int d = nd - 1; d >= 0; d--) {
            if (d < 32 && (val[i].xd >> d & 1u)) {
                fputc('x', f);
                continue;
            }
            unsigned v = (unsigned)(val[i].v[d / 16] >> (4 * (d % 16)) & 0xfu);
            if (4 * d + 4 > p[i].width)
                v &= (1u << (p[i].width - 4 * d)) - 1u; /* the unused top bits are 0 */
            fputc("0123456789abcdef"[v], f);
        }
    }
    fputc('\n', f);
}

sf_vec_val sf_vec_tdata(const uint32_t px[4], int w)
{
    sf_vec_val v = {{0, 0}, 0};
    for (int bit = 0; bit < 4 * w; bit++)
        if (px[bit / w] >> (bit % w) & 1u)
            v.v[bit / 64] |= 1ull << (bit % 64);
    return v;
}

const sf_vec_timing SF_VEC_TIMING_DEFAULT = {100000, 50000, 0, 40000};

void sf_vec_write_timing(FILE *f, const sf_vec_timing *t)
{
    fprintf(f, "PERIOD_PS %ld\nCLK_RISE_PS %ld\nDRIVE_PS %ld\nSTROBE_PS %ld\n", t->period_ps, t->clk_rise_ps,
            t->drive_ps, t->strobe_ps);
}

int sf_vec_fields(const sf_vec_info *v, int out, sf_vec_port **p)
{
    int n = v->tree ? sf_vec_tree_ports(out, v->w, v->n, v->nc, v->tag_w, v->leaf_tu, NULL)
                    : sf_vec_chip_ports(out, v->w, v->tag_w, v->pass_w, NULL);
    *p = malloc((size_t)n * sizeof **p);
    if (!*p)
        return -1;
    if (v->tree)
        sf_vec_tree_ports(out, v->w, v->n, v->nc, v->tag_w, v->leaf_tu, *p);
    else
        sf_vec_chip_ports(out, v->w, v->tag_w, v->pass_w, *p);
    return n;
}

void sf_vec_line_bits(const char *s, const sf_vec_port *p, int nf, char *bits)
{
    for (int i = 0; i < nf; i++) {
        if (i && sep_before(p[i - 1].width, p[i].width))
            s++;
        int w = p[i].width, nd = (w + 3) / 4;
        for (int d = nd - 1; d >= 0; d--, s++) {
            int top = 4 * d + 4 > w ? w - 4 * d : 4; /* bits of this digit inside the field */
            int v = *s >= 'a' ? *s - 'a' + 10 : *s >= 'A' && *s != 'X' ? *s - 'A' + 10 : *s - '0';
            for (int b = top - 1; b >= 0; b--)
                *bits++ = *s == 'x' || *s == 'X' ? 'x' : (char)('0' + (v >> b & 1));
        }
    }
}

int sf_vec_bits_line(FILE *f, const sf_vec_port *p, int nf, const char *bits)
{
    for (int i = 0; i < nf; i++) {
        if (i && sep_before(p[i - 1].width, p[i].width))
            fputc('_', f);
        int w = p[i].width, nd = (w + 3) / 4;
        for (int d = nd - 1; d >= 0; d--) {
            int top = 4 * d + 4 > w ? w - 4 * d : 4, v = 0, nx = 0;
            for (int b = top - 1; b >= 0; b--, bits++) {
                nx += *bits == 'x';
                v |= (*bits == '1') << b;
            }
            if (nx && nx != top)
                return i;
            fputc(nx ? 'x' : "0123456789abcdef"[v], f);
        }
    }
    fputc('\n', f);
    return -1;
}

/* ------------------------------------------------------------------ lines */

/* One line of a buffer: [s, s + n), without its "\n" or "\r\n". */
typedef struct line {
    const char *s;
    size_t n;
} line;

/* The next line from *p (< end); 0 at the end. A last line without a newline counts. */
static int next_line(const char **p, const char *end, line *l)
{
    if (*p >= end)
        return 0;
    const char *s = *p, *nl = memchr(s, '\n', (size_t)(end - s));
    const char *e = nl ? nl : end;
    *p = nl ? nl + 1 : end;
    if (e > s && e[-1] == '\r')
        e--;
    l->s = s;
    l->n = (size_t)(e - s);
    return 1;
}

/* What a character shows in a message: itself when printable, else its code. */
static const char *show(char c, char buf[8])
{
    if (c > ' ' && c < 127)
        snprintf(buf, 8, "'%c'", c);
    else
        snprintf(buf, 8, "0x%02x", (unsigned char)c);
    return buf;
}

/* [s, s + n) for a message: at most 40 characters, any unprintable one as '?'. */
static const char *printable(const char *s, size_t n, char out[48])
{
    size_t k = n < 40 ? n : 40;
    for (size_t i = 0; i < k; i++)
        out[i] = s[i] >= ' ' && s[i] < 127 ? s[i] : '?';
    if (n > 40)
        memcpy(out + k, "...", 3), k += 3;
    out[k] = '\0';
    return out;
}

/* ------------------------------------------------------------------ meta.txt */

enum {
    K_KIND, K_W, K_ROUND, K_MUL_LEVELS, K_OUT_DEPTH, K_TAG_W, K_PASS_W, K_N, K_NC, K_GRID, K_KEEP, K_LEAF_TU,
    K_CYCLES, K_BEATS_OUT, K_PERIOD, K_CLK_RISE, K_DRIVE, K_STROBE, K_IN, K_OUT, NKEYS
};
static const char *const KEY[NKEYS] = {"KIND",      "W",         "ROUND",       "MUL_LEVELS", "OUT_DEPTH",
                                       "TAG_W",     "PASS_W",    "N",           "NC",         "GRID",
                                       "KEEP",      "LEAF_TU",   "CYCLES",      "BEATS_OUT",  "PERIOD_PS",
                                       "CLK_RISE_PS", "DRIVE_PS", "STROBE_PS",  "IN",         "OUT"};
/* integer keys' ranges (KIND, GRID, KEEP, IN, OUT are not integers) */
static const long LO[NKEYS] = {0, 8, 0, 1, 0, 1, 0, 2, 1, 0, 0, 5, 1, 0, 1, 1, 0, 1, 0, 0};
static const long HI[NKEYS] = {0,  24, 1, 8, 4096, 16, 60, SF_VEC_MAX_LEAVES, SF_VEC_MAX_LEAVES - 1, 0, 0, 64,
                               SF_VEC_MAX_CYCLES, SF_VEC_MAX_CYCLES, SF_VEC_MAX_PS, SF_VEC_MAX_PS, SF_VEC_MAX_PS,
                               SF_VEC_MAX_PS, 0, 0};
/* which keys each kind has */
static const int IN_CHIP[NKEYS] = {1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1};
static const int IN_TREE[NKEYS] = {1, 1, 1, 0, 0, 1, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};

static int is_list_key(int k) { return k == K_IN || k == K_OUT; }
static int is_word_key(int k) { return k == K_KIND || k == K_GRID || k == K_KEEP; }

typedef struct meta {
    int tree;
    long val[NKEYS];
    line list[2]; /* IN, OUT values */
    int list_ln[2];
} meta;

static int parse_meta(const char *dir, const char *buf, size_t len, meta *m, sf_err *err)
{
    int seen[NKEYS] = {0};
    const char *p = buf, *end = buf + len;
    line l;
    int ln = 0;
    char pb[48];
    while (next_line(&p, end, &l)) {
        ln++;
        const char *sp = memchr(l.s, ' ', l.n);
        size_t kn = sp ? (size_t)(sp - l.s) : 0, vn = sp ? l.n - kn - 1 : 0;
        if (!sp || kn == 0 || vn == 0 || memchr(l.s, '\0', l.n))
            return sf_err_set(err, "%s/meta.txt:%d: expected 'KEY VALUE'", dir, ln);
        int k = 0;
        while (k < NKEYS && !(strlen(KEY[k]) == kn && !memcmp(KEY[k], l.s, kn)))
            k++;
        if (k == NKEYS)
            return sf_err_set(err, "%s/meta.txt:%d: unknown key '%s'", dir, ln, printable(l.s, kn, pb));
        if (seen[k])
            return sf_err_set(err, "%s/meta.txt:%d: %s given twice", dir, ln, KEY[k]);
        seen[k] = 1;
        if (is_list_key(k)) {
            m->list[k == K_OUT] = (line){sp + 1, vn};
            m->list_ln[k == K_OUT] = ln;
            continue;
        }
        char v[80];
        if (vn >= sizeof v)
            return sf_err_set(err, "%s/meta.txt:%d: %s: value too long", dir, ln, KEY[k]);
        memcpy(v, sp + 1, vn);
        v[vn] = '\0';
        if (k == K_KIND) {
            if (strcmp(v, "chip") && strcmp(v, "tree"))
                return sf_err_set(err, "%s/meta.txt:%d: KIND '%s': expected chip or tree", dir, ln,
                                  printable(v, vn, pb));
            m->tree = v[0] == 't';
            continue;
        }
        if (is_word_key(k)) {
            if (strspn(v, "0123456789x") != vn)
                return sf_err_set(err, "%s/meta.txt:%d: %s '%s': expected digits and 'x'", dir, ln, KEY[k],
                                  printable(v, vn, pb));
            continue;
        }
        char *e;
        long x = strtol(v, &e, 10);
        if (*e || e == v || v[0] == '+' || v[0] == '-' || x < LO[k] || x > HI[k])
            return sf_err_set(err, "%s/meta.txt:%d: %s '%s': expected an integer in [%ld, %ld]", dir, ln, KEY[k],
                              printable(v, vn, pb), LO[k], HI[k]);
        m->val[k] = x;
    }
    if (!seen[K_KIND])
        return sf_err_set(err, "%s/meta.txt: no KIND line (chip or tree)", dir);
    const char *kind = m->tree ? "tree" : "chip";
    for (int k = 0; k < NKEYS; k++) {
        int want = m->tree ? IN_TREE[k] : IN_CHIP[k];
        if (want && !seen[k])
            return sf_err_set(err, "%s/meta.txt: no %s line (a %s vector set)", dir, KEY[k], kind);
        if (!want && seen[k])
            return sf_err_set(err, "%s/meta.txt: %s does not belong in a %s vector set", dir, KEY[k], kind);
    }
    const long *v = m->val;
    if (!m->tree && 3 + v[K_TAG_W] + v[K_PASS_W] > 64)
        return sf_err_set(err, "%s/meta.txt: TAG_W %ld + PASS_W %ld: a tuser of more than 64 bits", dir, v[K_TAG_W],
                          v[K_PASS_W]);
    if (m->tree && v[K_NC] != v[K_N] - 1)
        return sf_err_set(err, "%s/meta.txt: NC %ld, but a tree of N %ld leaves has %ld chips", dir, v[K_NC], v[K_N],
                          v[K_N] - 1);
    if (m->tree && (v[K_LEAF_TU] < 3 + v[K_TAG_W] + 1 || v[K_LEAF_TU] > 3 + v[K_TAG_W] + v[K_N] - 1))
        return sf_err_set(err, "%s/meta.txt: LEAF_TU %ld: a tree of %ld leaves with TAG_W %ld has %ld to %ld", dir,
                          v[K_LEAF_TU], v[K_N], v[K_TAG_W], 3 + v[K_TAG_W] + 1, 3 + v[K_TAG_W] + v[K_N] - 1);
    if (v[K_BEATS_OUT] > v[K_CYCLES])
        return sf_err_set(err, "%s/meta.txt: BEATS_OUT %ld is more than CYCLES %ld", dir, v[K_BEATS_OUT], v[K_CYCLES]);
    if (!(v[K_DRIVE] < v[K_STROBE] && v[K_STROBE] < v[K_CLK_RISE] && v[K_CLK_RISE] < v[K_PERIOD]))
        return sf_err_set(err, "%s/meta.txt: timing DRIVE_PS %ld, STROBE_PS %ld, CLK_RISE_PS %ld, PERIOD_PS %ld: "
                          "a cycle drives, then strobes, then raises the clock, each before the next",
                          dir, v[K_DRIVE], v[K_STROBE], v[K_CLK_RISE], v[K_PERIOD]);
    return 0;
}

/* ------------------------------------------------------------------ IN / OUT lists */

static int cmp_port(const void *a, const void *b)
{
    return strcmp(((const sf_vec_port *)a)->name, ((const sf_vec_port *)b)->name);
}

/* The fields of list `which` (0 IN, 1 OUT) into *f (allocated, *nf of them), checked to
 * be the kind's ports, each once, with its width. */
static int parse_list(const char *dir, const meta *m, int which, sf_vec_port **f, int *nf, sf_err *err)
{
    const char *key = which ? "OUT" : "IN", *what = which ? "an output" : "an input";
    const long *v = m->val;
    int w = (int)v[K_W], tag_w = (int)v[K_TAG_W];
    int ne = m->tree ? sf_vec_tree_ports(which, w, (int)v[K_N], (int)v[K_NC], tag_w, (int)v[K_LEAF_TU], NULL)
                     : sf_vec_chip_ports(which, w, tag_w, (int)v[K_PASS_W], NULL);
    sf_vec_port *exp = malloc((size_t)ne * sizeof *exp);
    sf_vec_port *got = malloc((size_t)ne * sizeof *got);
    unsigned char *used = calloc((size_t)ne, 1);
    int rc = -1, ln = m->list_ln[which], n = 0;
    char pb[48];
    if (!exp || !got || !used) {
        sf_err_set(err, "%s/meta.txt: out of memory", dir);
        goto out;
    }
    if (m->tree)
        sf_vec_tree_ports(which, w, (int)v[K_N], (int)v[K_NC], tag_w, (int)v[K_LEAF_TU], exp);
    else
        sf_vec_chip_ports(which, w, tag_w, (int)v[K_PASS_W], exp);
    qsort(exp, (size_t)ne, sizeof *exp, cmp_port);
    const char *s = m->list[which].s, *end = s + m->list[which].n;
    while (s < end) {
        const char *sp = memchr(s, ' ', (size_t)(end - s)), *e = sp ? sp : end;
        const char *colon = memchr(s, ':', (size_t)(e - s));
        size_t tn = (size_t)(e - s), nn = colon ? (size_t)(colon - s) : 0;
        long width = 0; /* 1..9999, no leading 0 */
        if (colon && colon + 1 < e && colon[1] != '0' && e - colon - 1 <= 4)
            for (const char *c = colon + 1; c < e; c++)
                width = *c >= '0' && *c <= '9' && width >= 0 ? 10 * width + (*c - '0') : -1;
        if (nn == 0 || width < 1 || nn >= sizeof exp[0].name) {
            sf_err_set(err, "%s/meta.txt:%d: %s: field %d '%s': expected NAME:WIDTH", dir, ln, key, n + 1,
                       printable(s, tn, pb));
            goto out;
        }
        sf_vec_port q;
        memcpy(q.name, s, nn);
        q.name[nn] = '\0';
        q.width = (int)width;
        sf_vec_port *hit = bsearch(&q, exp, (size_t)ne, sizeof *exp, cmp_port);
        if (!hit) {
            sf_err_set(err, "%s/meta.txt:%d: %s: '%s' is not %s port of this %s set", dir, ln, key,
                       printable(q.name, nn, pb), what, m->tree ? "tree" : "chip");
            goto out;
        }
        if (used[hit - exp]) {
            sf_err_set(err, "%s/meta.txt:%d: %s: %s listed twice", dir, ln, key, q.name);
            goto out;
        }
        if (hit->width != q.width) {
            sf_err_set(err, "%s/meta.txt:%d: %s: %s:%d, but the port has %d bits in this set", dir, ln, key, q.name,
                       q.width, hit->width);
            goto out;
        }
        used[hit - exp] = 1;
        got[n++] = q;
        if (sp && sp + 1 >= end) {
            sf_err_set(err, "%s/meta.txt:%d: %s: a space at the end of the list", dir, ln, key);
            goto out;
        }
        s = sp ? sp + 1 : end;
    }
    for (int i = 0; i < ne; i++)
        if (!used[i]) {
            sf_err_set(err, "%s/meta.txt:%d: %s: no field for %s:%d", dir, ln, key, exp[i].name, exp[i].width);
            goto out;
        }
    *f = got;
    *nf = n;
    got = NULL;
    rc = 0;
out:
    free(exp);
    free(got);
    free(used);
    return rc;
}

/* ------------------------------------------------------------------ .hex lines */

/* The fields of one file's vector lines, and where the handshake digit is. */
typedef struct layout {
    const char *file; /* "<dir>/in.hex" */
    int nf;
    const sf_vec_port *f;
    size_t probe; /* column (from 0) of m_axis_tready (in.hex) or m_axis_tvalid (exp.hex) */
    size_t width; /* characters in a vector line */
} layout;

static void layout_set(layout *L, const char *file, const sf_vec_port *f, int nf, const char *probe_name)
{
    L->file = file;
    L->nf = nf;
    L->f = f;
    L->width = 0;
    L->probe = 0;
    for (int i = 0; i < nf; i++) {
        if (i && sep_before(f[i - 1].width, f[i].width))
            L->width++;
        if (!strcmp(f[i].name, probe_name))
            L->probe = L->width;
        L->width += (size_t)(f[i].width + 3) / 4;
    }
}

/* A file's cursor: position, line number, vector lines read. */
typedef struct cursor {
    const char *p, *end;
    int ln;
    long nvec;
} cursor;

/* The next vector line of a file (skipping the leading comments): 1, 0 at the end,
 * -1 on an error. */
static int next_vector(cursor *c, const layout *L, line *l, sf_err *err)
{
    while (next_line(&c->p, c->end, l)) {
        c->ln++;
        if (l->n >= 2 && l->s[0] == '/' && l->s[1] == '/') {
            if (c->nvec)
                return sf_err_set(err, "%s:%d: a comment after the first vector line", L->file, c->ln);
            continue;
        }
        if (l->n == 0)
            return sf_err_set(err, "%s:%d: an empty line (one vector line per cycle, no blank lines)", L->file, c->ln);
        c->nvec++;
        return 1;
    }
    return 0;
}

static int hex_value(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

/* The digits and separators of one vector line; counts its x digits into *x. */
static int check_line(const layout *L, int ln, const line *l, long *x, sf_err *err)
{
    if (l->n != L->width)
        return sf_err_set(err, "%s:%d: %zu characters, expected %zu", L->file, ln, l->n, L->width);
    char b[8];
    size_t i = 0;
    for (int f = 0; f < L->nf; f++) {
        int width = L->f[f].width, nd = (width + 3) / 4;
        if (f && sep_before(L->f[f - 1].width, width)) {
            if (l->s[i] != '_')
                return sf_err_set(err, "%s:%d: column %zu: %s where the field separator '_' before %s belongs",
                                  L->file, ln, i + 1, show(l->s[i], b), L->f[f].name);
            i++;
        }
        for (int d = nd - 1; d >= 0; d--, i++) {
            char c = l->s[i];
            int v = hex_value(c);
            if (c == 'x' || c == 'X')
                (*x)++;
            else if (width == 1 && c != '0' && c != '1')
                return sf_err_set(err, "%s:%d: column %zu: %s: %s is not a one-bit digit (0, 1 or x)", L->file, ln,
                                  i + 1, L->f[f].name, show(c, b));
            else if (v < 0)
                return sf_err_set(err, "%s:%d: column %zu: %s: %s is not a hex digit (0-9, a-f or x)", L->file, ln,
                                  i + 1, L->f[f].name, show(c, b));
            else if (4 * d + 4 > width && width > 1 && v >> (width - 4 * d))
                return sf_err_set(err, "%s:%d: column %zu: %s: %s sets bits above the field's %d", L->file, ln, i + 1,
                                  L->f[f].name, show(c, b), width);
        }
    }
    return 0;
}

/* ------------------------------------------------------------------ a set */

/* meta.txt's figures into *info (the field counts and the cycles' are the caller's). */
static void meta_info(const meta *m, sf_vec_info *info)
{
    info->tree = m->tree;
    info->w = (int)m->val[K_W];
    info->round = (int)m->val[K_ROUND];
    info->tag_w = (int)m->val[K_TAG_W];
    info->mul_levels = (int)m->val[K_MUL_LEVELS];
    info->out_depth = (int)m->val[K_OUT_DEPTH];
    info->pass_w = (int)m->val[K_PASS_W];
    info->n = (int)m->val[K_N];
    info->nc = (int)m->val[K_NC];
    info->leaf_tu = (int)m->val[K_LEAF_TU];
    info->timing = (sf_vec_timing){m->val[K_PERIOD], m->val[K_CLK_RISE], m->val[K_DRIVE], m->val[K_STROBE]};
}

int sf_vec_parse_meta(const char *dir, const char *meta_s, size_t meta_len, sf_vec_info *info, sf_err *err)
{
    memset(info, 0, sizeof *info);
    meta m;
    memset(&m, 0, sizeof m);
    sf_vec_port *fi = NULL, *fe = NULL;
    int nfi = 0, nfe = 0;
    int rc = parse_meta(dir, meta_s, meta_len, &m, err) || parse_list(dir, &m, 0, &fi, &nfi, err) ||
             parse_list(dir, &m, 1, &fe, &nfe, err);
    free(fi);
    free(fe);
    if (rc)
        return -1;
    meta_info(&m, info);
    info->in_fields = nfi;
    info->out_fields = nfe;
    info->cycles = m.val[K_CYCLES];
    info->beats_out = m.val[K_BEATS_OUT];
    return 0;
}

int sf_vec_parse(const char *dir, const char *meta_s, size_t meta_len, const char *in, size_t in_len,
                 const char *exp, size_t exp_len, sf_vec_info *info, sf_err *err)
{
    memset(info, 0, sizeof *info);
    meta m;
    memset(&m, 0, sizeof m);
    if (parse_meta(dir, meta_s, meta_len, &m, err))
        return -1;
    sf_vec_port *fi = NULL, *fe = NULL;
    int nfi = 0, nfe = 0, rc = -1;
    if (parse_list(dir, &m, 0, &fi, &nfi, err) || parse_list(dir, &m, 1, &fe, &nfe, err))
        goto out;
    long cycles = m.val[K_CYCLES];
    char fin[600], fexp[600];
    snprintf(fin, sizeof fin, "%s/in.hex", dir);
    snprintf(fexp, sizeof fexp, "%s/exp.hex", dir);
    layout Li, Le;
    layout_set(&Li, fin, fi, nfi, "m_axis_tready");
    layout_set(&Le, fexp, fe, nfe, "m_axis_tvalid");
    cursor ci = {in, in + in_len, 0, 0}, ce = {exp, exp + exp_len, 0, 0};
    long beats = 0;
    for (;;) {
        line a, e;
        int ra = next_vector(&ci, &Li, &a, err);
        if (ra < 0)
            goto out;
        int re = next_vector(&ce, &Le, &e, err);
        if (re < 0)
            goto out;
        if (ra && ci.nvec > cycles) {
            sf_err_set(err, "%s:%d: more vector lines than meta.txt's CYCLES %ld", fin, ci.ln, cycles);
            goto out;
        }
        if (re && ce.nvec > cycles) {
            sf_err_set(err, "%s:%d: more vector lines than meta.txt's CYCLES %ld", fexp, ce.ln, cycles);
            goto out;
        }
        if (!ra || !re) {
            if (ra || re || ci.nvec != cycles) {
                sf_err_set(err, "%s: %ld vector lines, meta.txt says CYCLES %ld", !ra ? fin : fexp,
                           !ra ? ci.nvec : ce.nvec, cycles);
                goto out;
            }
            break;
        }
        if (check_line(&Li, ci.ln, &a, &info->x_inputs, err) || check_line(&Le, ce.ln, &e, &info->dont_care, err))
            goto out;
        beats += a.s[Li.probe] == '1' && e.s[Le.probe] == '1';
    }
    if (beats != m.val[K_BEATS_OUT]) {
        sf_err_set(err, "%s: %ld output handshakes (m_axis_tvalid = 1 expected, m_axis_tready = 1 given), meta.txt "
                   "says BEATS_OUT %ld", dir, beats, m.val[K_BEATS_OUT]);
        goto out;
    }
    meta_info(&m, info);
    info->in_fields = nfi;
    info->out_fields = nfe;
    info->cycles = cycles;
    info->beats_out = beats;
    rc = 0;
out:
    free(fi);
    free(fe);
    if (rc)
        memset(info, 0, sizeof *info);
    return rc;
}

int sf_vec_read(const char *dir, sf_vec_info *info, sf_err *err)
{
    static const char *const NAMES[3] = {"meta.txt", "in.hex", "exp.hex"};
    unsigned char *buf[3] = {NULL, NULL, NULL};
    size_t len[3] = {0, 0, 0};
    int rc = 0;
    memset(info, 0, sizeof *info);
    /* the set's name without trailing slashes ("DIR/" names it as "DIR") */
    char name[2048];
    size_t dn = strlen(dir);
    while (dn > 1 && dir[dn - 1] == '/')
        dn--;
    if (dn >= sizeof name)
        return sf_err_set(err, "%.100s...: path too long", dir);
    memcpy(name, dir, dn);
    name[dn] = '\0';
    for (int i = 0; i < 3 && !rc; i++) {
        char path[2100];
        snprintf(path, sizeof path, "%s/%s", name, NAMES[i]);
        rc = sf_file_read(path, &buf[i], &len[i], err);
    }
    if (!rc)
        rc = sf_vec_parse(name, (const char *)buf[0], len[0], (const char *)buf[1], len[1], (const char *)buf[2],
                          len[2], info, err);
    for (int i = 0; i < 3; i++)
        free(buf[i]);
    return rc;
}

/* ------------------------------------------------------------------ a set in memory */

void sf_vec_free(sf_vec_set *s)
{
    for (int f = 0; f < 2; f++) {
        free(s->field[f]);
        free(s->line[f]);
        free(s->col[f]);
    }
    for (int i = 0; i < 3; i++)
        free(s->buf[i]);
    memset(s, 0, sizeof *s);
}

int sf_vec_load(const char *dir, sf_vec_set *s, sf_err *err)
{
    static const char *const NAMES[3] = {"meta.txt", "in.hex", "exp.hex"};
    memset(s, 0, sizeof *s);
    char name[2048];
    size_t dn = strlen(dir);
    while (dn > 1 && dir[dn - 1] == '/')
        dn--;
    if (dn >= sizeof name)
        return sf_err_set(err, "%.100s...: path too long", dir);
    memcpy(name, dir, dn);
    name[dn] = '\0';
    size_t len[3] = {0, 0, 0};
    for (int i = 0; i < 3; i++) {
        char path[2100];
        snprintf(path, sizeof path, "%s/%s", name, NAMES[i]);
        if (sf_file_read(path, &s->buf[i], &len[i], err))
            goto fail;
    }
    const char *b[3] = {(const char *)s->buf[0], (const char *)s->buf[1], (const char *)s->buf[2]};
    if (sf_vec_parse(name, b[0], len[0], b[1], len[1], b[2], len[2], &s->info, err))
        goto fail;
    /* checked: now keep the field lists and where each line and field starts */
    meta m;
    memset(&m, 0, sizeof m);
    if (parse_meta(name, b[0], len[0], &m, err) || parse_list(name, &m, 0, &s->field[0], &s->nfield[0], err) ||
        parse_list(name, &m, 1, &s->field[1], &s->nfield[1], err))
        goto fail;
    for (int f = 0; f < 2; f++) {
        s->line[f] = malloc((size_t)s->info.cycles * sizeof *s->line[f]);
        s->col[f] = malloc((size_t)s->nfield[f] * sizeof *s->col[f]);
        if (!s->line[f] || !s->col[f]) {
            sf_err_set(err, "%s: out of memory", name);
            goto fail;
        }
        size_t w = 0;
        for (int i = 0; i < s->nfield[f]; i++) {
            if (i && sep_before(s->field[f][i - 1].width, s->field[f][i].width))
                w++;
            s->col[f][i] = w;
            w += (size_t)(s->field[f][i].width + 3) / 4;
        }
        const char *p = b[f + 1], *end = p + len[f + 1];
        line l;
        long c = 0;
        while (next_line(&p, end, &l) && c < s->info.cycles)
            if (!(l.n >= 2 && l.s[0] == '/' && l.s[1] == '/'))
                s->line[f][c++] = l.s;
    }
    return 0;
fail:
    sf_vec_free(s);
    return -1;
}

void sf_vec_get(const sf_vec_set *s, int out, long c, sf_vec_val *val)
{
    const char *l = s->line[out][c];
    for (int i = 0; i < s->nfield[out]; i++) {
        int nd = (s->field[out][i].width + 3) / 4;
        const char *d = l + s->col[out][i];
        sf_vec_val v = {{0, 0}, 0};
        for (int k = 0; k < nd; k++) {
            int digit = nd - 1 - k; /* from the least significant */
            char ch = d[k];
            if (ch == 'x' || ch == 'X') {
                v.xd |= 1u << digit;
                continue;
            }
            v.v[digit / 16] |= (uint64_t)hex_value(ch) << (4 * (digit % 16));
        }
        val[i] = v;
    }
}

int sf_vec_field(const sf_vec_set *s, int out, const char *name)
{
    for (int i = 0; i < s->nfield[out]; i++)
        if (!strcmp(s->field[out][i].name, name))
            return i;
    return -1;
}
