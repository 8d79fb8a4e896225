/* volume_nrrd.c — the NRRD header parser (teem's format, NRRD0001..NRRD0005):
 * attached .nrrd (data after the blank line) and detached .nhdr ("data file").
 *
 * Fields read: type, dimension (3 only), sizes, endian, encoding (raw, gzip/gz,
 * ascii/text/txt), spacings or space directions (diagonal; |d| is the spacing),
 * space origin, data file (one file; LIST and printf-style multi-file are refused),
 * byte skip (-1 for raw: the voxels are the last bytes), line skip (attached only).
 * Everything else (kinds, space, labels, key:=value pairs, comments) is ignored.
 */
#include "volume_priv.h"

#include <ctype.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void normalize(char *s)
{
    /* Lowercase and collapse runs of blanks, so "unsigned  Short" matches "unsigned short". */
    char *w = s;
    int blank = 0;
    for (char *r = s; *r; r++) {
        if (*r == ' ' || *r == '\t') {
            blank = 1;
            continue;
        }
        if (blank && w != s)
            *w++ = ' ';
        blank = 0;
        *w++ = (char)tolower((unsigned char)*r);
    }
    *w = '\0';
}

static int in_list(const char *s, const char *const *list)
{
    for (; *list; list++)
        if (!strcmp(s, *list))
            return 1;
    return 0;
}

static int parse_type(const char *name, char *v, sf_voxel_type *t, sf_err *err)
{
    static const char *const u8[] = {"uchar", "unsigned char", "uint8", "uint8_t", NULL};
    static const char *const u16[] = {"ushort", "unsigned short", "unsigned short int", "uint16",
                                      "uint16_t", NULL};
    static const char *const i16[] = {"short", "short int", "signed short", "signed short int",
                                      "int16", "int16_t", NULL};
    static const char *const f32[] = {"float", NULL};
    static const char *const other[] = {
        "signed char", "int8", "int8_t", "char", "int", "signed int", "int32", "int32_t", "uint",
        "unsigned int", "uint32", "uint32_t", "longlong", "long long", "long long int",
        "signed long long", "signed long long int", "int64", "int64_t", "ulonglong",
        "unsigned long long", "unsigned long long int", "uint64", "uint64_t", "double", "block",
        NULL};
    normalize(v);
    if (in_list(v, u8))
        *t = SF_VOX_U8;
    else if (in_list(v, u16))
        *t = SF_VOX_U16;
    else if (in_list(v, i16))
        *t = SF_VOX_I16;
    else if (in_list(v, f32))
        *t = SF_VOX_F32;
    else if (in_list(v, other))
        return sf_err_set(err, "%s: type '%s' is not supported (uchar, ushort, short, float are)",
                          name, v);
    else
        return sf_err_set(err, "%s: unknown type '%.40s'", name, v);
    return 0;
}

/* "(a,b,c)" -> three numbers; "none" or anything else fails. */
static int parse_vector(char **s, double out[3])
{
    char *p = *s;
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p != '(')
        return -1;
    char *close = strchr(p, ')');
    if (!close)
        return -1;
    *close = '\0';
    char *part = p + 1;
    for (int i = 0; i < 3; i++) {
        char *comma = strchr(part, ',');
        if ((i < 2) != (comma != NULL))
            return -1;
        if (comma)
            *comma = '\0';
        char tok[128];
        if (sf_copy_trim(tok, sizeof tok, part, strlen(part)) || sf_parse_double(tok, &out[i]))
            return -1;
        part = comma ? comma + 1 : part;
    }
    *s = close + 1;
    return 0;
}

/* What the header has said so far, beyond the volume info itself. */
typedef struct nrrd_hdr {
    int have_type, have_dim, have_sizes, have_enc, have_endian, have_dirs;
    long long byte_skip, line_skip;
    char datafile[4096];
} nrrd_hdr;

static int field_sizes(const char *name, char *val, sf_volume_info *info, sf_err *err)
{
    char *tok[8];
    long long d[3];
    if (sf_split(val, tok, 3) != 3)
        return sf_err_set(err, "%s: sizes: need exactly 3 sizes", name);
    for (int i = 0; i < 3; i++)
        if (sf_parse_ll(tok[i], LLONG_MIN, LLONG_MAX, &d[i]))
            return sf_err_set(err, "%s: sizes: '%.40s' is not an integer", name, tok[i]);
    return sf_check_dims(name, d, info->dims, err);
}

static int field_endian(const char *name, char *val, sf_volume_info *info, sf_err *err)
{
    normalize(val);
    if (!strcmp(val, "little"))
        info->big_endian = 0;
    else if (!strcmp(val, "big"))
        info->big_endian = 1;
    else
        return sf_err_set(err, "%s: endian '%.40s' is not little or big", name, val);
    return 0;
}

static int field_encoding(const char *name, char *val, sf_volume_info *info, sf_err *err)
{
    normalize(val);
    if (!strcmp(val, "raw"))
        info->encoding = SF_ENC_RAW;
    else if (!strcmp(val, "gzip") || !strcmp(val, "gz"))
        info->encoding = SF_ENC_GZIP;
    else if (!strcmp(val, "ascii") || !strcmp(val, "text") || !strcmp(val, "txt"))
        info->encoding = SF_ENC_ASCII;
    else if (!strcmp(val, "bzip2") || !strcmp(val, "bz2") || !strcmp(val, "hex") || !strcmp(val, "zrl"))
        return sf_err_set(err, "%s: encoding '%s' is not supported (raw, gzip, ascii are)", name, val);
    else
        return sf_err_set(err, "%s: unknown encoding '%.40s'", name, val);
    return 0;
}

static int field_spacings(const char *name, char *val, sf_volume_info *info, const nrrd_hdr *h, sf_err *err)
{
    char *tok[8];
    double s[3];
    if (sf_split(val, tok, 3) != 3)
        return sf_err_set(err, "%s: spacings: need exactly 3 values", name);
    for (int i = 0; i < 3; i++)
        if (sf_parse_double(tok[i], &s[i]))
            return sf_err_set(err, "%s: spacings: '%.40s' is not a finite number", name, tok[i]);
    if (sf_check_spacing(name, "spacings", s, err))
        return -1;
    if (!h->have_dirs) /* space directions win */
        memcpy(info->spacing, s, sizeof s);
    return 0;
}

static int field_space_directions(const char *name, char *val, sf_volume_info *info, sf_err *err)
{
    double m[3][3], s[3];
    char *p = val;
    for (int i = 0; i < 3; i++)
        if (parse_vector(&p, m[i]))
            return sf_err_set(err, "%s: space directions: need three vectors (a,b,c)", name);
    while (*p == ' ' || *p == '\t')
        p++;
    if (*p)
        return sf_err_set(err, "%s: space directions: unexpected '%.20s'", name, p);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (i != j && m[i][j] != 0.0)
                return sf_err_set(err, "%s: space directions are not diagonal (oblique volumes are not "
                                  "supported)", name);
    for (int i = 0; i < 3; i++)
        s[i] = m[i][i] < 0 ? -m[i][i] : m[i][i];
    if (sf_check_spacing(name, "space directions", s, err))
        return -1;
    memcpy(info->spacing, s, sizeof s);
    return 0;
}

/* One "field: value" line (FIELD normalized). Fields the renderer does not use (kinds,
 * space, centers, labels, units, ...) are accepted and change nothing. */
static int parse_field(const char *name, const char *field, char *val, sf_volume_info *info, nrrd_hdr *h,
                       sf_err *err)
{
    if (!strcmp(field, "type")) {
        h->have_type = 1;
        return parse_type(name, val, &info->type, err);
    }
    if (!strcmp(field, "dimension")) {
        long long d;
        if (sf_parse_ll(val, LLONG_MIN, LLONG_MAX, &d))
            return sf_err_set(err, "%s: dimension: '%.40s' is not an integer", name, val);
        if (d != 3)
            return sf_err_set(err, "%s: dimension %lld is not supported (3 only)", name, d);
        h->have_dim = 1;
        return 0;
    }
    if (!strcmp(field, "sizes")) {
        h->have_sizes = 1;
        return field_sizes(name, val, info, err);
    }
    if (!strcmp(field, "endian")) {
        h->have_endian = 1;
        return field_endian(name, val, info, err);
    }
    if (!strcmp(field, "encoding")) {
        h->have_enc = 1;
        return field_encoding(name, val, info, err);
    }
    if (!strcmp(field, "spacings"))
        return field_spacings(name, val, info, h, err);
    if (!strcmp(field, "space directions")) {
        h->have_dirs = 1;
        return field_space_directions(name, val, info, err);
    }
    if (!strcmp(field, "space origin")) {
        char *p = val;
        if (parse_vector(&p, info->origin))
            return sf_err_set(err, "%s: space origin: need a vector (x,y,z)", name);
        return 0;
    }
    if (!strcmp(field, "data file") || !strcmp(field, "datafile")) {
        if (!val[0])
            return sf_err_set(err, "%s: data file: empty", name);
        if (sf_multi_file(val))
            return sf_err_set(err, "%s: data file: multi-file data (LIST or a file pattern) is not supported",
                              name);
        snprintf(h->datafile, sizeof h->datafile, "%s", val); /* a name may hold spaces */
        return 0;
    }
    if (!strcmp(field, "byte skip") || !strcmp(field, "byteskip")) {
        if (sf_parse_ll(val, -1, LLONG_MAX / 2, &h->byte_skip))
            return sf_err_set(err, "%s: byte skip: '%.40s' is not an integer >= -1", name, val);
        return 0;
    }
    if (!strcmp(field, "line skip") || !strcmp(field, "lineskip")) {
        if (sf_parse_ll(val, 0, INT_MAX, &h->line_skip))
            return sf_err_set(err, "%s: line skip: '%.40s' is not an integer >= 0", name, val);
        return 0;
    }
    return 0;
}

/* The header lines after the magic, up to the blank line that ends it (*ended = 1) or
 * the end of the buffer. */
static int parse_header(const char *name, sf_lines *c, sf_volume_info *info, nrrd_hdr *h, int *ended,
                        sf_err *err)
{
    const char *line;
    size_t n;
    int nl, lineno = 1;
    char text[8192];
    *ended = 0;
    while (sf_line_next(c, &line, &n, &nl)) {
        lineno++;
        if (n == 0) {
            *ended = 1;
            return 0;
        }
        if (line[0] == '#')
            continue;
        if (sf_copy_trim(text, sizeof text, line, n))
            return sf_err_set(err, "%s: line %d is too long or holds a NUL byte", name, lineno);
        char *colon = strstr(text, ": ");
        char *kv = strstr(text, ":=");
        if (kv && (!colon || kv < colon))
            continue; /* key/value pair: metadata only */
        if (!colon) {
            if (!text[0]) { /* a line of blanks also ends the header */
                *ended = 1;
                return 0;
            }
            return sf_err_set(err, "%s: line %d '%.40s' is not 'field: value'", name, lineno, text);
        }
        *colon = '\0';
        char *field = text, *val = colon + 2;
        while (*val == ' ' || *val == '\t')
            val++;
        normalize(field);
        if (parse_field(name, field, val, info, h, err))
            return -1;
    }
    return 0;
}

/* The required fields, and the combinations of encoding and skips that are supported. */
static int check_header(const char *name, sf_volume_info *info, const nrrd_hdr *h, sf_err *err)
{
    if (!h->have_type)
        return sf_err_set(err, "%s: missing required field 'type'", name);
    if (!h->have_dim)
        return sf_err_set(err, "%s: missing required field 'dimension'", name);
    if (!h->have_sizes)
        return sf_err_set(err, "%s: missing required field 'sizes'", name);
    if (!h->have_enc)
        return sf_err_set(err, "%s: missing required field 'encoding'", name);
    if (!h->have_endian && sf_voxel_size(info->type) > 1 && info->encoding != SF_ENC_ASCII)
        return sf_err_set(err, "%s: missing required field 'endian'", name);
    info->gzip = info->encoding == SF_ENC_GZIP;
    if (h->byte_skip == -1 && info->encoding != SF_ENC_RAW)
        return sf_err_set(err, "%s: byte skip -1 needs raw encoding", name);
    if (h->byte_skip > 0 && info->encoding != SF_ENC_RAW)
        return sf_err_set(err, "%s: byte skip with %s encoding is not supported", name,
                          info->encoding == SF_ENC_GZIP ? "gzip" : "ascii");
    return 0;
}

/* Where the voxels are: a detached file, or this file after the header and the skips. */
static int locate_data(const char *name, const char *buf, size_t len, size_t pos, int ended,
                       sf_volume_info *info, const nrrd_hdr *h, sf_err *err)
{
    if (h->datafile[0]) {
        if (h->line_skip)
            return sf_err_set(err, "%s: line skip in a detached data file is not supported", name);
        if (sf_resolve_path(name, h->datafile, info->data_path, sizeof info->data_path, name, err))
            return -1;
        info->attached = 0;
        info->data_offset = h->byte_skip;
        return 0;
    }
    if (!ended)
        return sf_err_set(err, "%s: missing data: no blank line ends the header and there is no "
                          "'data file' field", name);
    for (long long i = 0; i < h->line_skip; i++) {
        const char *nlp = pos < len ? memchr(buf + pos, '\n', len - pos) : NULL;
        if (!nlp)
            return sf_err_set(err, "%s: truncated data: line skip %lld passes the end of the file", name,
                              h->line_skip);
        pos = (size_t)(nlp - buf) + 1;
    }
    if (snprintf(info->data_path, sizeof info->data_path, "%s", name) >= (int)sizeof info->data_path)
        return sf_err_set(err, "%.200s...: path too long", name);
    info->attached = 1;
    info->data_offset = h->byte_skip == -1 ? -1 : (long long)pos + h->byte_skip;
    return 0;
}

int sf_nrrd_parse(const char *name, const char *buf, size_t len, sf_volume_info *info, sf_err *err)
{
    sf_info_init(info, SF_VOL_NRRD);
    sf_lines c = {buf, len, 0};
    const char *line;
    size_t n;
    int nl;
    if (!sf_line_next(&c, &line, &n, &nl) || n != 8 || memcmp(line, "NRRD000", 7) ||
        line[7] < '1' || line[7] > '5')
        return sf_err_set(err, "%s: not a NRRD file (first line must be NRRD0001 .. NRRD0005)", name);
    nrrd_hdr h;
    memset(&h, 0, sizeof h);
    int ended;
    if (parse_header(name, &c, info, &h, &ended, err) || check_header(name, info, &h, err))
        return -1;
    return locate_data(name, buf, len, c.pos, ended, info, &h, err);
}
