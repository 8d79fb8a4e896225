/* sf_vec.c — reading and checking a vector set (see sf_vec.h). */
#include "sf_vec.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_file.h"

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

/* [s, s + n) for a message: at most 32 characters, any unprintable one as '?'. */
static const char *printable(const char *s, size_t n, char out[40])
{
    size_t k = n < 32 ? n : 32;
    for (size_t i = 0; i < k; i++)
        out[i] = s[i] >= ' ' && s[i] < 127 ? s[i] : '?';
    if (n > 32)
        memcpy(out + k, "...", 3), k += 3;
    out[k] = '\0';
    return out;
}

/* ------------------------------------------------------------------ meta.txt */

enum { K_W, K_ROUND, K_MUL_LEVELS, K_OUT_DEPTH, K_N, K_NC, K_GRID, K_KEEP, K_CYCLES, K_BEATS_OUT, NKEYS };
static const char *const KEY[NKEYS] = {"W",  "ROUND", "MUL_LEVELS", "OUT_DEPTH", "N",
                                       "NC", "GRID",  "KEEP",       "CYCLES",    "BEATS_OUT"};
/* integer keys' ranges (GRID and KEEP are words) */
static const long LO[NKEYS] = {8, 0, 1, 0, 1, 1, 0, 0, 1, 0};
static const long HI[NKEYS] = {24, 1, 8, 4096, SF_VEC_MAX_LEAVES, SF_VEC_MAX_LEAVES - 1, 0, 0, SF_VEC_MAX_CYCLES,
                               SF_VEC_MAX_CYCLES};
/* which keys each kind has */
static const int IN_CHIP[NKEYS] = {1, 1, 1, 1, 0, 0, 0, 0, 1, 1};
static const int IN_TREE[NKEYS] = {1, 1, 0, 0, 1, 1, 1, 1, 1, 1};

static int is_word_key(int k) { return k == K_GRID || k == K_KEEP; }

static int parse_meta(const char *dir, const char *buf, size_t len, int *tree, long val[NKEYS], sf_err *err)
{
    int seen[NKEYS] = {0};
    const char *p = buf, *end = buf + len;
    line l;
    int ln = 0;
    char pb[40];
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
        char v[80];
        if (vn >= sizeof v)
            return sf_err_set(err, "%s/meta.txt:%d: %s: value too long", dir, ln, KEY[k]);
        memcpy(v, sp + 1, vn);
        v[vn] = '\0';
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
        val[k] = x;
    }
    *tree = seen[K_N] || seen[K_NC] || seen[K_GRID] || seen[K_KEEP];
    int chip_key = -1, tree_key = -1;
    for (int k = NKEYS - 1; k >= 0; k--) {
        if (seen[k] && IN_CHIP[k] && !IN_TREE[k])
            chip_key = k;
        if (seen[k] && IN_TREE[k] && !IN_CHIP[k])
            tree_key = k;
    }
    if (chip_key >= 0 && tree_key >= 0)
        return sf_err_set(err, "%s/meta.txt: both %s (a chip set's key) and %s (a tree set's)", dir, KEY[chip_key],
                          KEY[tree_key]);
    for (int k = 0; k < NKEYS; k++) {
        int want = *tree ? IN_TREE[k] : IN_CHIP[k];
        if (want && !seen[k])
            return sf_err_set(err, "%s/meta.txt: no %s line (a %s vector set)", dir, KEY[k], *tree ? "tree" : "chip");
        if (!want && seen[k])
            return sf_err_set(err, "%s/meta.txt: %s does not belong in a %s vector set", dir, KEY[k],
                              *tree ? "tree" : "chip");
    }
    if (*tree && val[K_NC] != val[K_N] - 1)
        return sf_err_set(err, "%s/meta.txt: NC %ld, but a tree of N %ld leaves has %ld chips", dir, val[K_NC],
                          val[K_N], val[K_N] - 1);
    if (val[K_BEATS_OUT] > val[K_CYCLES])
        return sf_err_set(err, "%s/meta.txt: BEATS_OUT %ld is more than CYCLES %ld", dir, val[K_BEATS_OUT],
                          val[K_CYCLES]);
    return 0;
}

/* ------------------------------------------------------------------ .hex lines */

#define MAX_FIELDS 5

/* The fields of one file's vector lines, and where the handshake digit is. */
typedef struct layout {
    const char *file; /* "<dir>/in.hex" */
    int nf;
    long len[MAX_FIELDS];
    int hex[MAX_FIELDS]; /* 0 = one-bit digits, 1 = hex digits */
    size_t probe;        /* index of m_tready (in.hex) or m_tvalid (exp.hex) in a line */
    size_t width;        /* characters in a vector line */
} layout;

static void layout_set(layout *L, const char *file, int nf, const long *len, const int *hex, size_t probe)
{
    L->file = file;
    L->nf = nf;
    L->width = (size_t)nf - 1;
    for (int f = 0; f < nf; f++) {
        L->len[f] = len[f];
        L->hex[f] = hex[f];
        L->width += (size_t)len[f];
    }
    L->probe = probe;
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

/* The digits and separators of one vector line; counts its x digits into *x. */
static int check_line(const layout *L, int ln, const line *l, long *x, sf_err *err)
{
    if (l->n != L->width)
        return sf_err_set(err, "%s:%d: %zu characters, expected %zu", L->file, ln, l->n, L->width);
    char b[8];
    size_t i = 0;
    for (int f = 0; f < L->nf; f++) {
        if (f) {
            if (l->s[i] != '_')
                return sf_err_set(err, "%s:%d: column %zu: %s where the field separator '_' belongs", L->file, ln,
                                  i + 1, show(l->s[i], b));
            i++;
        }
        for (long d = 0; d < L->len[f]; d++, i++) {
            char c = l->s[i];
            if (c == 'x' || c == 'X')
                (*x)++;
            else if (!L->hex[f] && c != '0' && c != '1')
                return sf_err_set(err, "%s:%d: column %zu: %s is not a one-bit digit (0, 1 or x)", L->file, ln, i + 1,
                                  show(c, b));
            else if (L->hex[f] && !((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F')))
                return sf_err_set(err, "%s:%d: column %zu: %s is not a hex digit (0-9, a-f or x)", L->file, ln, i + 1,
                                  show(c, b));
        }
    }
    return 0;
}

/* ------------------------------------------------------------------ a set */

int sf_vec_parse(const char *dir, const char *meta, size_t meta_len, const char *in, size_t in_len,
                 const char *exp, size_t exp_len, sf_vec_info *info, sf_err *err)
{
    memset(info, 0, sizeof *info);
    long val[NKEYS] = {0};
    int tree = 0;
    if (parse_meta(dir, meta, meta_len, &tree, val, err))
        return -1;
    long w = val[K_W], n = val[K_N], nc = val[K_NC], cycles = val[K_CYCLES];
    char fin[600], fexp[600];
    snprintf(fin, sizeof fin, "%s/in.hex", dir);
    snprintf(fexp, sizeof fexp, "%s/exp.hex", dir);
    layout Li, Le;
    if (!tree) {
        layout_set(&Li, fin, 3, (const long[]){10, w, w}, (const int[]){0, 1, 1}, 9);
        layout_set(&Le, fexp, 2, (const long[]){7, w}, (const int[]){0, 1}, 2);
    } else {
        layout_set(&Li, fin, 5, (const long[]){6, nc, 3 * n, 1, n * w}, (const int[]){0, 0, 0, 0, 1},
                   (size_t)(6 + 1 + nc + 1 + 3 * n + 1));
        layout_set(&Le, fexp, 5, (const long[]){n, 5, nc, nc, w}, (const int[]){0, 0, 0, 0, 1}, (size_t)(n + 1));
    }
    cursor ci = {in, in + in_len, 0, 0}, ce = {exp, exp + exp_len, 0, 0};
    long beats = 0;
    for (;;) {
        line a, e;
        int ra = next_vector(&ci, &Li, &a, err);
        if (ra < 0)
            return -1;
        int re = next_vector(&ce, &Le, &e, err);
        if (re < 0)
            return -1;
        if (ra && ci.nvec > cycles)
            return sf_err_set(err, "%s:%d: more vector lines than meta.txt's CYCLES %ld", fin, ci.ln, cycles);
        if (re && ce.nvec > cycles)
            return sf_err_set(err, "%s:%d: more vector lines than meta.txt's CYCLES %ld", fexp, ce.ln, cycles);
        if (!ra || !re) {
            if (ra || re || ci.nvec != cycles)
                return sf_err_set(err, "%s: %ld vector lines, meta.txt says CYCLES %ld", !ra ? fin : fexp,
                                  !ra ? ci.nvec : ce.nvec, cycles);
            break;
        }
        if (check_line(&Li, ci.ln, &a, &info->x_inputs, err) || check_line(&Le, ce.ln, &e, &info->dont_care, err))
            return -1;
        beats += a.s[Li.probe] == '1' && e.s[Le.probe] == '1';
    }
    if (beats != val[K_BEATS_OUT])
        return sf_err_set(err, "%s: %ld output handshakes (m_tvalid = 1 expected, m_tready = 1 given), meta.txt says "
                          "BEATS_OUT %ld", dir, beats, val[K_BEATS_OUT]);
    info->tree = tree;
    info->w = (int)w;
    info->round = (int)val[K_ROUND];
    info->mul_levels = (int)val[K_MUL_LEVELS];
    info->out_depth = (int)val[K_OUT_DEPTH];
    info->n = (int)n;
    info->nc = (int)nc;
    info->cycles = cycles;
    info->beats_out = beats;
    return 0;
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
