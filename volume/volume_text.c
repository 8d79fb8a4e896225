/* volume_text.c — the text handling every header parser shares (volume_priv.h):
 * a line cursor, trimming, strict number parsing, the dims and spacing checks.
 * Strict on purpose: "64x" or "1e999" in a header is an error naming the field,
 * never a silently truncated number.
 */
#include "volume_priv.h"

#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int sf_line_next(sf_lines *c, const char **line, size_t *n, int *had_newline)
{
    if (c->pos >= c->len)
        return 0;
    const char *s = c->buf + c->pos;
    size_t rest = c->len - c->pos;
    const char *e = memchr(s, '\n', rest);
    size_t l;
    if (e) {
        l = (size_t)(e - s);
        c->pos += l + 1;
        *had_newline = 1;
    } else {
        l = rest;
        c->pos = c->len;
        *had_newline = 0;
    }
    if (l && s[l - 1] == '\r')
        l--;
    *line = s;
    *n = l;
    return 1;
}

static int is_blank(char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\v' || ch == '\f'; }

int sf_copy_trim(char *dst, size_t cap, const char *s, size_t n)
{
    if (memchr(s, '\0', n))
        return -1;
    while (n && is_blank(*s)) {
        s++;
        n--;
    }
    while (n && is_blank(s[n - 1]))
        n--;
    if (n + 1 > cap)
        return -1;
    memcpy(dst, s, n);
    dst[n] = '\0';
    return 0;
}

int sf_streq_ci(const char *a, const char *b)
{
    for (; *a && *b; a++, b++)
        if (tolower((unsigned char)*a) != tolower((unsigned char)*b))
            return 0;
    return *a == *b;
}

int sf_strneq_ci(const char *a, const char *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (tolower((unsigned char)a[i]) != tolower((unsigned char)b[i]))
            return 0;
        if (!a[i])
            return 1;
    }
    return 1;
}

int sf_parse_ll(const char *tok, long long lo, long long hi, long long *out)
{
    if (!tok || !*tok || isspace((unsigned char)*tok))
        return -1;
    char *end;
    errno = 0;
    long long x = strtoll(tok, &end, 10);
    if (errno || *end || x < lo || x > hi)
        return -1;
    *out = x;
    return 0;
}

int sf_parse_double(const char *tok, double *out)
{
    if (!tok || !*tok || isspace((unsigned char)*tok))
        return -1;
    char *end;
    errno = 0;
    double x = strtod(tok, &end);
    /* ERANGE on underflow is harmless (a denormal spacing is caught as <= 0 later
     * only if it is zero); overflow gives HUGE_VAL, caught by isfinite. */
    if (*end || !isfinite(x))
        return -1;
    *out = x;
    return 0;
}

int sf_split(char *s, char **tok, int max)
{
    int n = 0;
    for (;;) {
        while (*s && (is_blank(*s) || *s == '\n'))
            *s++ = '\0';
        if (!*s)
            return n;
        if (n == max)
            return max + 1;
        tok[n++] = s;
        while (*s && !is_blank(*s) && *s != '\n')
            s++;
    }
}

int sf_check_dims(const char *name, const long long d[3], int out[3], sf_err *err)
{
    static const char axis[3] = {'x', 'y', 'z'};
    for (int i = 0; i < 3; i++) {
        if (d[i] < 1)
            return sf_err_set(err, "%s: dimension along %c is %lld, must be at least 1", name,
                              axis[i], d[i]);
        if (d[i] > INT_MAX)
            return sf_err_set(err, "%s: dimension along %c is %lld, larger than %d", name, axis[i],
                              d[i], INT_MAX);
    }
    /* Each factor is below 2^31, so the first product fits in 64 bits; the second is
     * checked by division before it is formed. */
    unsigned long long p = (unsigned long long)d[0] * (unsigned long long)d[1];
    if (p > SF_VOLUME_MAX_VOXELS || (unsigned long long)d[2] > SF_VOLUME_MAX_VOXELS / p)
        return sf_err_set(err, "%s: dimensions %lld x %lld x %lld are too large (limit %llu voxels)",
                          name, d[0], d[1], d[2], (unsigned long long)SF_VOLUME_MAX_VOXELS);
    for (int i = 0; i < 3; i++)
        out[i] = (int)d[i];
    return 0;
}

int sf_check_spacing(const char *name, const char *field, const double s[3], sf_err *err)
{
    for (int i = 0; i < 3; i++)
        if (!isfinite(s[i]) || !(s[i] > 0.0))
            return sf_err_set(err, "%s: %s: spacing %g along %c must be finite and > 0", name, field,
                              s[i], "xyz"[i]);
    return 0;
}

void sf_info_init(sf_volume_info *info, sf_volume_format fmt)
{
    memset(info, 0, sizeof *info);
    info->format = fmt;
    info->encoding = SF_ENC_RAW;
    info->spacing[0] = info->spacing[1] = info->spacing[2] = 1.0;
    info->compressed_size = -1;
    for (int a = 0; a < 3; a++)
        info->perm[a] = a;
    info->slope = 1.0;
}

int sf_resolve_path(const char *header, const char *rel, char *dst, size_t cap, const char *name,
                    sf_err *err)
{
    const char *slash = strrchr(header, '/');
    int n;
    if (rel[0] == '/' || !slash)
        n = snprintf(dst, cap, "%s", rel);
    else
        n = snprintf(dst, cap, "%.*s/%s", (int)(slash - header), header, rel);
    if (n < 0 || (size_t)n >= cap)
        return sf_err_set(err, "%s: data file path is too long", name);
    return 0;
}

static int is_ws(unsigned char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n' || ch == '\v' || ch == '\f'; }

int sf_tail_ok(sf_volume_format fmt, const unsigned char *tail, size_t n)
{
    size_t i = 0;
    while (i < n && is_ws(tail[i]))
        i++;
    if (fmt == SF_VOL_NIFTI || fmt == SF_VOL_DICOM)
        return n ? -1 : 0; /* binary formats: the voxels end the file */
    if (i == n)
        return 0;
    if (fmt != SF_VOL_VTK)
        return -1;
    /* VTK files often carry more attribute sections after the first array. */
    static const char *const kw[] = {"SCALARS", "VECTORS", "NORMALS", "TENSORS", "FIELD",
                                     "TEXTURE_COORDINATES", "COLOR_SCALARS", "LOOKUP_TABLE",
                                     "CELL_DATA", "POINT_DATA", "METADATA", "INFORMATION"};
    for (size_t k = 0; k < sizeof kw / sizeof kw[0]; k++) {
        size_t l = strlen(kw[k]);
        if (n - i >= l && sf_strneq_ci((const char *)tail + i, kw[k], l) &&
            (n - i == l || is_ws(tail[i + l])))
            return 0;
    }
    return -1;
}

int sf_multi_file(const char *val)
{
    char buf[4096], *tok[8];
    if (snprintf(buf, sizeof buf, "%s", val) >= (int)sizeof buf)
        return 0;
    int nt = sf_split(buf, tok, 6);
    if (nt >= 1 && sf_strneq_ci(tok[0], "LIST", 4) && (tok[0][4] == '\0'))
        return 1;
    /* "name%03d.raw min max step [subdim]": a printf pattern and three or four integers. */
    if (nt < 4 || nt > 5 || !strchr(tok[0], '%'))
        return 0;
    for (int i = 1; i < nt; i++) {
        long long x;
        if (sf_parse_ll(tok[i], LLONG_MIN, LLONG_MAX, &x))
            return 0;
    }
    return 1;
}
