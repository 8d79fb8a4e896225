/* sf_stil.c — vector sets as STIL and back (see sf_stil.h). */
#include "sf_stil.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sf_file.h"

/* Waveform characters: inputs 0 / 1 / N (unknown), outputs L / H / X (not compared);
 * the set's digits 0 / 1 / x. */
static char in_wfc(char b) { return b == '1' ? '1' : b == '0' ? '0' : 'N'; }
static char out_wfc(char b) { return b == '1' ? 'H' : b == '0' ? 'L' : 'X'; }

/* ================================================================== writer */

/* A field's bit signal: "name" for one bit, "name[b]" for bit b of a wider one. */
static void bit_name(char *buf, size_t n, const sf_vec_port *p, int b)
{
    if (p->width == 1)
        snprintf(buf, n, "%s", p->name);
    else
        snprintf(buf, n, "%s[%d]", p->name, b);
}

static void write_signals(FILE *f, const sf_vec_port *p, int n, const char *dir)
{
    char b[64];
    for (int i = 0; i < n; i++)
        for (int k = p[i].width - 1; k >= 0; k--) {
            bit_name(b, sizeof b, &p[i], k);
            fprintf(f, "    \"%s\" %s;\n", b, dir);
        }
}

static void write_group(FILE *f, const char *name, const sf_vec_port *p, int n)
{
    char b[64];
    fprintf(f, "    \"%s\" = '", name);
    int first = 1;
    for (int i = 0; i < n; i++)
        for (int k = p[i].width - 1; k >= 0; k--, first = 0) {
            bit_name(b, sizeof b, &p[i], k);
            fprintf(f, "%s\"%s\"", first ? "" : " + ", b);
        }
    fprintf(f, "';\n");
}

/* The vector lines of a checked .hex file, one after another (comments skipped). */
static const char *next_vector_line(const char **p, const char *end, size_t *n)
{
    while (*p < end) {
        const char *s = *p, *nl = memchr(s, '\n', (size_t)(end - s)), *e = nl ? nl : end;
        *p = nl ? nl + 1 : end;
        if (e > s && e[-1] == '\r')
            e--;
        if (e - s >= 2 && s[0] == '/' && s[1] == '/')
            continue;
        *n = (size_t)(e - s);
        return s;
    }
    return NULL;
}

static int total_width(const sf_vec_port *p, int n)
{
    int w = 0;
    for (int i = 0; i < n; i++)
        w += p[i].width;
    return w;
}

/* One V statement: every field of both lines as a group (or, one bit wide, a signal). */
static void write_vector(FILE *f, const sf_vec_port *pi, int ni, const char *bi, const sf_vec_port *po, int no,
                         const char *bo)
{
    fprintf(f, "    V { \"clk\" = P;");
    for (int side = 0; side < 2; side++) {
        const sf_vec_port *p = side ? po : pi;
        const char *b = side ? bo : bi;
        for (int i = 0; i < (side ? no : ni); i++) {
            fprintf(f, " \"%s\" = ", p[i].name);
            for (int k = 0; k < p[i].width; k++, b++)
                fputc(side ? out_wfc(*b) : in_wfc(*b), f);
            fputc(';', f);
        }
    }
    fprintf(f, " }\n");
}

int sf_stil_write(const char *dir, const char *path, sf_err *err)
{
    sf_vec_info v;
    if (sf_vec_read(dir, &v, err))
        return -1;
    static const char *const NAMES[3] = {"meta.txt", "in.hex", "exp.hex"};
    unsigned char *buf[3] = {NULL, NULL, NULL};
    size_t len[3];
    sf_vec_port *pi = NULL, *po = NULL;
    char *bi = NULL, *bo = NULL;
    FILE *f = NULL;
    int rc = -1, ni = sf_vec_fields(&v, 0, &pi), no = sf_vec_fields(&v, 1, &po);
    for (int i = 0; i < 3; i++) {
        char p[4200];
        snprintf(p, sizeof p, "%.4000s/%s", dir, NAMES[i]);
        if (sf_file_read(p, &buf[i], &len[i], err))
            goto out;
    }
    if (ni < 0 || no < 0 || !(bi = malloc((size_t)total_width(pi, ni) + 1)) ||
        !(bo = malloc((size_t)total_width(po, no) + 1))) {
        sf_err_set(err, "%s: out of memory", path);
        goto out;
    }
    if (!(f = fopen(path, "w"))) {
        sf_err_set(err, "%s: cannot create: %s", path, strerror(errno));
        goto out;
    }
    const sf_vec_timing *t = &v.timing;
    fprintf(f, "STIL 1.0;\n\nHeader {\n    Title \"semiframe %s vector set\";\n    Source \"semiframe vec --stil\";\n",
            v.tree ? "tree" : "chip");
    const char *mp = (const char *)buf[0], *me = mp + len[0];
    size_t n;
    for (const char *l; (l = next_vector_line(&mp, me, &n));)
        fprintf(f, "    Ann {* meta %.*s *}\n", (int)n, l);
    fprintf(f, "}\n\nSignals {\n    \"clk\" In;\n");
    write_signals(f, pi, ni, "In");
    write_signals(f, po, no, "Out");
    fprintf(f, "}\n\nSignalGroups {\n");
    for (int side = 0; side < 2; side++)
        for (int i = 0; i < (side ? no : ni); i++)
            if ((side ? po : pi)[i].width > 1)
                write_group(f, (side ? po : pi)[i].name, &(side ? po : pi)[i], 1);
    write_group(f, "all_in", pi, ni);
    write_group(f, "all_out", po, no);
    fprintf(f, "}\n\nTiming {\n    WaveformTable \"cycle\" {\n        Period '%ldps';\n        Waveforms {\n",
            t->period_ps);
    fprintf(f, "            \"clk\" { P { '0ps' D; '%ldps' U; } }\n", t->clk_rise_ps);
    fprintf(f, "            \"all_in\" { 01N { '%ldps' D/U/N; } }\n", t->drive_ps);
    fprintf(f, "            \"all_out\" { LHX { '0ps' X; '%ldps' L/H/X; } }\n", t->strobe_ps);
    fprintf(f, "        }\n    }\n}\n\nPatternBurst \"burst\" {\n    PatList { \"vectors\"; }\n}\n\n"
               "PatternExec {\n    PatternBurst \"burst\";\n}\n\nPattern \"vectors\" {\n    W \"cycle\";\n");
    const char *ip = (const char *)buf[1], *ie = ip + len[1], *ep = (const char *)buf[2], *ee = ep + len[2];
    for (;;) {
        size_t na, nb;
        const char *a = next_vector_line(&ip, ie, &na), *b = next_vector_line(&ep, ee, &nb);
        if (!a || !b)
            break;
        sf_vec_line_bits(a, pi, ni, bi);
        sf_vec_line_bits(b, po, no, bo);
        write_vector(f, pi, ni, bi, po, no, bo);
    }
    fprintf(f, "}\n");
    rc = 0;
out:
    if (f && fclose(f) && !rc)
        rc = sf_err_set(err, "%s: write failed", path);
    if (rc && f)
        remove(path);
    for (int i = 0; i < 3; i++)
        free(buf[i]);
    free(pi);
    free(po);
    free(bi);
    free(bo);
    return rc;
}

/* ================================================================== reader */

enum { T_END, T_WORD, T_STRING, T_EXPR, T_ANN, T_LBRACE, T_RBRACE, T_SEMI, T_EQ };
static const char *const TOKEN_NAME[] = {"the end of the file", "a word", "a \"name\"", "a 'expression'",
                                         "an annotation", "'{'", "'}'", "';'", "'='"};

typedef struct lexer {
    const char *name, *p, *end;
    int ln;
    /* the current token */
    int type, tok_ln;
    const char *s;
    size_t n;
    sf_err *err;
    int failed;
} lexer;

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static int fail(lexer *L, const char *fmt, ...)
{
    if (L->failed)
        return -1;
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    L->failed = 1;
    return sf_err_set(L->err, "%s:%d: %s", L->name, L->tok_ln, msg);
}

/* The next token into L (T_END at the end); -1 on a character no token starts with. */
static int lex(lexer *L)
{
    for (;;) {
        while (L->p < L->end && (*L->p == ' ' || *L->p == '\t' || *L->p == '\r' || *L->p == '\n'))
            L->ln += *L->p++ == '\n';
        if (L->end - L->p >= 2 && L->p[0] == '/' && L->p[1] == '/') {
            while (L->p < L->end && *L->p != '\n')
                L->p++;
            continue;
        }
        break;
    }
    L->tok_ln = L->ln;
    L->s = L->p;
    L->n = 0;
    L->type = T_END;
    if (L->p >= L->end) {
        L->type = T_END;
        L->n = 0;
        return 0;
    }
    char c = *L->p;
    if (c == '{' && L->end - L->p >= 2 && L->p[1] == '*') {
        const char *e = L->p + 2;
        while (e + 1 < L->end && !(e[0] == '*' && e[1] == '}'))
            L->ln += *e++ == '\n';
        if (e + 1 >= L->end)
            return fail(L, "an annotation {* without its *}");
        L->type = T_ANN;
        L->s = L->p + 2;
        L->n = (size_t)(e - L->s);
        L->p = e + 2;
        return 0;
    }
    static const char PUNCT[] = "{};=";
    const char *pc = strchr(PUNCT, c);
    if (pc && c) {
        L->type = T_LBRACE + (int)(pc - PUNCT);
        L->n = 1;
        L->p++;
        return 0;
    }
    if (c == '"' || c == '\'') {
        const char *e = L->p + 1;
        while (e < L->end && *e != c && *e != '\n')
            e++;
        if (e >= L->end || *e != c)
            return fail(L, "a %s without its closing %c", c == '"' ? "\"name\"" : "'expression'", c);
        L->type = c == '"' ? T_STRING : T_EXPR;
        L->s = L->p + 1;
        L->n = (size_t)(e - L->s);
        L->p = e + 1;
        return 0;
    }
    const char *e = L->p;
    while (e < L->end && ((*e >= 'a' && *e <= 'z') || (*e >= 'A' && *e <= 'Z') || (*e >= '0' && *e <= '9') ||
                          *e == '_' || *e == '.' || *e == '/'))
        e++;
    if (e == L->p) {
        if (c >= ' ' && c < 127)
            return fail(L, "'%c': no STIL token starts with it", c);
        return fail(L, "byte 0x%02x: no STIL token starts with it", (unsigned char)c);
    }
    L->type = T_WORD;
    L->n = (size_t)(e - L->p);
    L->p = e;
    return 0;
}

static int is(const lexer *L, int type, const char *text)
{
    return L->type == type && (!text || (strlen(text) == L->n && !memcmp(L->s, text, L->n)));
}

/* The current token's text as a string for messages and comparisons (at most n - 1
 * characters; anything unprintable, a line end too, as '?'). */
static const char *text(const lexer *L, char *buf, size_t n)
{
    size_t k = L->n < n - 1 ? L->n : n - 1;
    for (size_t i = 0; i < k; i++)
        buf[i] = L->s[i] >= ' ' && L->s[i] < 127 ? L->s[i] : '?';
    buf[k] = '\0';
    return buf;
}

/* The current token must be type (and text, when given); then move on. */
static int expect(lexer *L, int type, const char *text_want)
{
    const char *text_ = text_want;
    if (!is(L, type, text_)) {
        char got[48], t[32];
        if (L->type == T_END)
            snprintf(got, sizeof got, "the end of the file");
        else
            snprintf(got, sizeof got, "'%s'", text(L, t, sizeof t));
        if (text_)
            return fail(L, "expected %s%s%s, found %s", type == T_WORD ? "" : "\"", text_, type == T_WORD ? "" : "\"",
                        got);
        return fail(L, "expected %s, found %s", TOKEN_NAME[type], got);
    }
    return lex(L);
}


/* A "NUMps" expression equal to want. */
static int expect_ps(lexer *L, long want, const char *what)
{
    char b[64], tail[8];
    long v;
    if (L->type != T_EXPR || sscanf(text(L, b, sizeof b), "%ldps%7s", &v, tail) != 1 || v != want)
        return fail(L, "%s: expected '%ldps' (the set's timing), found '%s'", what, want,
                    L->type == T_EXPR ? text(L, b, sizeof b) : "no expression");
    return lex(L);
}

/* The reader's picture of the set: its fields, their bit signals, the vectors so far. */
typedef struct reader {
    lexer L;
    sf_vec_info v;
    sf_vec_port *p[2];
    int n[2];
    char *meta;
    size_t meta_len;
    char *hex[2];
    size_t hex_len[2];
    FILE *hf[2];
    long vectors;
} reader;

static int header(reader *R)
{
    lexer *L = &R->L;
    FILE *m = open_memstream(&R->meta, &R->meta_len);
    if (!m)
        return fail(L, "out of memory");
    int rc = expect(L, T_WORD, "Header") || expect(L, T_LBRACE, NULL);
    while (!rc && !is(L, T_RBRACE, NULL)) {
        if (is(L, T_WORD, "Title") || is(L, T_WORD, "Source") || is(L, T_WORD, "Date")) {
            rc = lex(L) || expect(L, T_STRING, NULL) || expect(L, T_SEMI, NULL);
        } else if (is(L, T_WORD, "Ann")) {
            rc = lex(L);
            if (!rc && L->type != T_ANN)
                rc = fail(L, "Ann without its {* text *}");
            if (rc)
                break;
            const char *s = L->s;
            size_t n = L->n;
            while (n && (*s == ' '))
                s++, n--;
            while (n && s[n - 1] == ' ')
                n--;
            if (n > 5 && !memcmp(s, "meta ", 5))
                fprintf(m, "%.*s\n", (int)n - 5, s + 5);
            rc = lex(L);
        } else {
            char b[48];
            rc = fail(L, "'%s' in the Header (Title, Source, Date, Ann)", text(L, b, sizeof b));
        }
    }
    if (fclose(m))
        return fail(L, "out of memory");
    if (rc || expect(L, T_RBRACE, NULL))
        return -1;
    if (!R->meta_len)
        return fail(L, "no 'Ann {* meta ... *}' lines: the set's meta.txt is not in the header");
    sf_err e2;
    if (sf_vec_parse_meta("header", R->meta, R->meta_len, &R->v, &e2))
        return fail(L, "the set's meta.txt in the header: %s", e2.msg);
    if ((R->n[0] = sf_vec_fields(&R->v, 0, &R->p[0])) < 0 || (R->n[1] = sf_vec_fields(&R->v, 1, &R->p[1])) < 0)
        return fail(L, "out of memory");
    return 0;
}

/* The next expected bit signal after (side, field, bit); 0 when there is none. */
static int next_bit(const reader *R, int *side, int *field, int *bit)
{
    if (--*bit >= 0)
        return 1;
    for (;;) {
        if (++*field >= R->n[*side]) {
            if (++*side > 1)
                return 0;
            *field = 0;
            if (!R->n[*side])
                continue;
        }
        *bit = R->p[*side][*field].width - 1;
        return 1;
    }
}

static int signals(reader *R)
{
    lexer *L = &R->L;
    if (expect(L, T_WORD, "Signals") || expect(L, T_LBRACE, NULL) || expect(L, T_STRING, "clk") ||
        expect(L, T_WORD, "In") || expect(L, T_SEMI, NULL))
        return -1;
    int side = 0, field = 0, bit = R->p[0][0].width;
    char want[64], b[64];
    while (next_bit(R, &side, &field, &bit)) {
        bit_name(want, sizeof want, &R->p[side][field], bit);
        if (!is(L, T_STRING, want))
            return fail(L, "signal '%s' where the set has \"%s\"", text(L, b, sizeof b), want);
        if (lex(L) || expect(L, T_WORD, side ? "Out" : "In") || expect(L, T_SEMI, NULL))
            return -1;
    }
    if (!is(L, T_RBRACE, NULL))
        return fail(L, "signal '%s': the set has no more signals", text(L, b, sizeof b));
    return lex(L);
}

/* A 'sig + sig + ...' expression equal to the bits of fields p[0..n-1], MSB first. */
static int group_expr(lexer *L, const char *group, const sf_vec_port *p, int n)
{
    char want[64];
    const char *s = L->s, *e = L->s + L->n;
    for (int i = 0; i < n; i++)
        for (int k = p[i].width - 1; k >= 0; k--) {
            bit_name(want, sizeof want, &p[i], k);
            while (s < e && *s == ' ')
                s++;
            if (!(i == 0 && k == p[i].width - 1)) {
                if (s >= e || *s != '+')
                    return fail(L, "group \"%s\": expected '+ \"%s\"'", group, want);
                s++;
                while (s < e && *s == ' ')
                    s++;
            }
            size_t wn = strlen(want);
            if ((size_t)(e - s) < wn + 2 || s[0] != '"' || memcmp(s + 1, want, wn) || s[wn + 1] != '"')
                return fail(L, "group \"%s\": expected \"%s\" next", group, want);
            s += wn + 2;
        }
    while (s < e && *s == ' ')
        s++;
    if (s != e)
        return fail(L, "group \"%s\": more signals than the set's", group);
    return lex(L);
}

static int signal_groups(reader *R)
{
    lexer *L = &R->L;
    if (expect(L, T_WORD, "SignalGroups") || expect(L, T_LBRACE, NULL))
        return -1;
    for (int side = 0; side < 2; side++)
        for (int i = 0; i < R->n[side]; i++)
            if (R->p[side][i].width > 1 && (expect(L, T_STRING, R->p[side][i].name) || expect(L, T_EQ, NULL) ||
                                             group_expr(L, R->p[side][i].name, &R->p[side][i], 1) ||
                                             expect(L, T_SEMI, NULL)))
                return -1;
    for (int side = 0; side < 2; side++) {
        const char *g = side ? "all_out" : "all_in";
        if (expect(L, T_STRING, g) || expect(L, T_EQ, NULL) || group_expr(L, g, R->p[side], R->n[side]) ||
            expect(L, T_SEMI, NULL))
            return -1;
    }
    return expect(L, T_RBRACE, NULL);
}

static int timing(reader *R)
{
    lexer *L = &R->L;
    const sf_vec_timing *t = &R->v.timing;
    return expect(L, T_WORD, "Timing") || expect(L, T_LBRACE, NULL) || expect(L, T_WORD, "WaveformTable") ||
           expect(L, T_STRING, "cycle") || expect(L, T_LBRACE, NULL) || expect(L, T_WORD, "Period") ||
           expect_ps(L, t->period_ps, "Period") || expect(L, T_SEMI, NULL) || expect(L, T_WORD, "Waveforms") ||
           expect(L, T_LBRACE, NULL) ||
           /* clk: a return-to-zero pulse */
           expect(L, T_STRING, "clk") || expect(L, T_LBRACE, NULL) || expect(L, T_WORD, "P") ||
           expect(L, T_LBRACE, NULL) || expect_ps(L, 0, "clk") || expect(L, T_WORD, "D") || expect(L, T_SEMI, NULL) ||
           expect_ps(L, t->clk_rise_ps, "clk rise") || expect(L, T_WORD, "U") || expect(L, T_SEMI, NULL) ||
           expect(L, T_RBRACE, NULL) || expect(L, T_RBRACE, NULL) ||
           /* inputs: driven at DRIVE_PS */
           expect(L, T_STRING, "all_in") || expect(L, T_LBRACE, NULL) || expect(L, T_WORD, "01N") ||
           expect(L, T_LBRACE, NULL) || expect_ps(L, t->drive_ps, "input drive") || expect(L, T_WORD, "D/U/N") ||
           expect(L, T_SEMI, NULL) || expect(L, T_RBRACE, NULL) || expect(L, T_RBRACE, NULL) ||
           /* outputs: strobed at STROBE_PS */
           expect(L, T_STRING, "all_out") || expect(L, T_LBRACE, NULL) || expect(L, T_WORD, "LHX") ||
           expect(L, T_LBRACE, NULL) || expect_ps(L, 0, "output window") || expect(L, T_WORD, "X") ||
           expect(L, T_SEMI, NULL) || expect_ps(L, t->strobe_ps, "output strobe") || expect(L, T_WORD, "L/H/X") ||
           expect(L, T_SEMI, NULL) || expect(L, T_RBRACE, NULL) || expect(L, T_RBRACE, NULL) ||
           expect(L, T_RBRACE, NULL) || expect(L, T_RBRACE, NULL) || expect(L, T_RBRACE, NULL);
}

/* One V statement: every field assigned once, waveform characters the table defines. */
static int vector(reader *R, char *bits[2], unsigned char *seen[2])
{
    lexer *L = &R->L;
    int v_ln = L->tok_ln, clk = 0;
    if (expect(L, T_WORD, "V") || expect(L, T_LBRACE, NULL))
        return -1;
    for (int side = 0; side < 2; side++)
        memset(seen[side], 0, (size_t)R->n[side]);
    char b[64];
    while (!is(L, T_RBRACE, NULL)) {
        if (L->type != T_STRING)
            return fail(L, "expected a \"signal\" = value; in V, found '%s'", text(L, b, sizeof b));
        int side = -1, field = -1;
        if (is(L, T_STRING, "clk")) {
            side = 2;
        } else {
            for (int s = 0; s < 2 && side < 0; s++)
                for (int i = 0; i < R->n[s]; i++)
                    if (is(L, T_STRING, R->p[s][i].name)) {
                        side = s, field = i;
                        break;
                    }
        }
        if (side < 0)
            return fail(L, "V: \"%s\" is no field of the set", text(L, b, sizeof b));
        char name[64];
        text(L, name, sizeof name);
        if (lex(L) || expect(L, T_EQ, NULL))
            return -1;
        if (L->type != T_WORD)
            return fail(L, "V: \"%s\": expected waveform characters", name);
        if (side == 2) {
            if (!is(L, T_WORD, "P") || clk)
                return fail(L, "V: \"clk\" = %s: the clock is P, once a cycle", text(L, b, sizeof b));
            clk = 1;
        } else {
            const sf_vec_port *p = &R->p[side][field];
            if (seen[side][field])
                return fail(L, "V: \"%s\" assigned twice", name);
            seen[side][field] = 1;
            if (L->n != (size_t)p->width)
                return fail(L, "V: \"%s\": %zu waveform characters, the field has %d bits", name, L->n, p->width);
            size_t off = 0;
            for (int i = 0; i < field; i++)
                off += (size_t)R->p[side][i].width;
            for (size_t k = 0; k < L->n; k++) {
                char c = L->s[k];
                const char *ok = side ? "LHX" : "01N", *hit = strchr(ok, c);
                if (!c || !hit)
                    return fail(L, "V: \"%s\": '%c' is not a waveform character of %s (%s)", name, c,
                                side ? "the outputs" : "the inputs", ok);
                bits[side][off + k] = "01x"[hit - ok];
            }
        }
        if (lex(L) || expect(L, T_SEMI, NULL))
            return -1;
    }
    if (!clk)
        return fail(L, "V: no \"clk\" = P");
    for (int side = 0; side < 2; side++)
        for (int i = 0; i < R->n[side]; i++)
            if (!seen[side][i])
                return fail(L, "V: \"%s\" not assigned (every V gives every field)", R->p[side][i].name);
    for (int side = 0; side < 2; side++) {
        int bad = sf_vec_bits_line(R->hf[side], R->p[side], R->n[side], bits[side]);
        if (bad >= 0) {
            L->tok_ln = v_ln;
            return fail(L, "V: \"%s\": a hex digit of the set would hold both X and 0/1 bits",
                        R->p[side][bad].name);
        }
    }
    R->vectors++;
    return lex(L);
}

static int pattern(reader *R)
{
    lexer *L = &R->L;
    if (expect(L, T_WORD, "PatternBurst") || expect(L, T_STRING, "burst") || expect(L, T_LBRACE, NULL) ||
        expect(L, T_WORD, "PatList") || expect(L, T_LBRACE, NULL) || expect(L, T_STRING, "vectors") ||
        expect(L, T_SEMI, NULL) || expect(L, T_RBRACE, NULL) || expect(L, T_RBRACE, NULL) ||
        expect(L, T_WORD, "PatternExec") || expect(L, T_LBRACE, NULL) || expect(L, T_WORD, "PatternBurst") ||
        expect(L, T_STRING, "burst") || expect(L, T_SEMI, NULL) || expect(L, T_RBRACE, NULL) ||
        expect(L, T_WORD, "Pattern") || expect(L, T_STRING, "vectors") || expect(L, T_LBRACE, NULL) ||
        expect(L, T_WORD, "W") || expect(L, T_STRING, "cycle") || expect(L, T_SEMI, NULL))
        return -1;
    char *bits[2] = {NULL, NULL};
    unsigned char *seen[2] = {NULL, NULL};
    int rc = 0;
    for (int s = 0; s < 2 && !rc; s++) {
        bits[s] = calloc((size_t)total_width(R->p[s], R->n[s]) + 1, 1);
        seen[s] = calloc((size_t)R->n[s] + 1, 1);
        R->hf[s] = open_memstream(&R->hex[s], &R->hex_len[s]);
        if (!bits[s] || !seen[s] || !R->hf[s])
            rc = fail(L, "out of memory");
    }
    while (!rc && is(L, T_WORD, "V")) {
        if (R->vectors >= R->v.cycles) {
            rc = fail(L, "more V statements than the set's CYCLES %ld", R->v.cycles);
            break;
        }
        rc = vector(R, bits, seen);
    }
    for (int s = 0; s < 2; s++) {
        free(bits[s]);
        free(seen[s]);
        if (R->hf[s] && fclose(R->hf[s]) && !rc)
            rc = fail(L, "out of memory");
        R->hf[s] = NULL;
    }
    if (rc || expect(L, T_RBRACE, NULL))
        return -1;
    if (R->vectors != R->v.cycles)
        return fail(L, "%ld V statements, the set's CYCLES says %ld", R->vectors, R->v.cycles);
    if (L->type != T_END)
        return fail(L, "text after the Pattern");
    return 0;
}

static int write_file(const char *dir, const char *name, const char *s, size_t n, sf_err *err)
{
    char p[4200];
    snprintf(p, sizeof p, "%.4000s/%s", dir, name);
    FILE *f = fopen(p, "w");
    if (!f)
        return sf_err_set(err, "%s: cannot create: %s", p, strerror(errno));
    size_t put = fwrite(s, 1, n, f);
    if (fclose(f) || put != n)
        return sf_err_set(err, "%s: write failed", p);
    return 0;
}

int sf_stil_parse(const char *name, const char *buf, size_t len, const char *out_dir, sf_vec_info *info,
                  sf_err *err)
{
    reader R;
    memset(&R, 0, sizeof R);
    R.L = (lexer){.name = name, .p = buf, .end = buf + len, .ln = 1, .err = err};
    lexer *L = &R.L;
    int rc = -1;
    if (memchr(buf, '\0', len)) {
        L->tok_ln = 1;
        fail(L, "a NUL byte: not a STIL text file");
        goto out;
    }
    if (lex(L) || expect(L, T_WORD, "STIL") || expect(L, T_WORD, "1.0") || expect(L, T_SEMI, NULL) || header(&R) ||
        signals(&R) || signal_groups(&R) || timing(&R) || pattern(&R))
        goto out;
    /* the set it holds, through the set reader: every rule of the format, BEATS_OUT */
    sf_vec_info v;
    sf_err e2;
    char set[600];
    snprintf(set, sizeof set, "%.500s (as a vector set)", name);
    if (sf_vec_parse(set, R.meta, R.meta_len, R.hex[0], R.hex_len[0], R.hex[1], R.hex_len[1], &v, &e2)) {
        sf_err_set(err, "%s", e2.msg);
        goto out;
    }
    if (info)
        *info = v;
    if (out_dir && (sf_mkdir_p(out_dir, err) || write_file(out_dir, "meta.txt", R.meta, R.meta_len, err) ||
                    write_file(out_dir, "in.hex", R.hex[0], R.hex_len[0], err) ||
                    write_file(out_dir, "exp.hex", R.hex[1], R.hex_len[1], err)))
        goto out;
    rc = 0;
out:
    free(R.meta);
    free(R.hex[0]);
    free(R.hex[1]);
    free(R.p[0]);
    free(R.p[1]);
    return rc;
}

int sf_stil_read(const char *path, const char *out_dir, sf_vec_info *info, sf_err *err)
{
    unsigned char *buf;
    size_t len;
    if (sf_file_read(path, &buf, &len, err))
        return -1;
    int rc = sf_stil_parse(path, (const char *)buf, len, out_dir, info, err);
    free(buf);
    return rc;
}
