/* volume_vtk.c — the VTK legacy header parser, DATASET STRUCTURED_POINTS only.
 *
 * Layout (VTK file-format spec): "# vtk DataFile Version x.y", a title line,
 * ASCII or BINARY, then DATASET STRUCTURED_POINTS, DIMENSIONS, SPACING or
 * ASPECT_RATIO, ORIGIN, POINT_DATA n, SCALARS name type [1], LOOKUP_TABLE name
 * (optional here, as in VTK's own reader), then the voxels: BINARY is big-endian
 * by the spec. Types unsigned_char unsigned_short short float. Only the first
 * SCALARS array is read; later attribute sections are tolerated (sf_tail_ok).
 */
#include "volume_priv.h"

#include <limits.h>
#include <stdio.h>
#include <string.h>

static int kw(const char *tok, const char *word) { return sf_streq_ci(tok, word); }

/* What the header has said so far. */
typedef struct vtk_hdr {
    int ascii, have_dataset, have_dims, have_pd, have_scalars;
    long long npoints;
} vtk_hdr;

/* The magic line, the title line and the ASCII/BINARY line. */
static int parse_preamble(const char *name, sf_lines *c, int *lineno, sf_volume_info *info, vtk_hdr *h,
                          sf_err *err)
{
    const char *line;
    size_t n;
    int nl;
    static const char magic[] = "# vtk DataFile";
    if (!sf_line_next(c, &line, &n, &nl) || n < sizeof magic - 1 || !sf_strneq_ci(line, magic, sizeof magic - 1))
        return sf_err_set(err, "%s: not a VTK legacy file (first line must start '# vtk DataFile')", name);
    if (!sf_line_next(c, &line, &n, &nl))
        return sf_err_set(err, "%s: missing title line", name);
    *lineno = 2;
    char text[8192];
    h->ascii = -1;
    while (h->ascii < 0) {
        if (!sf_line_next(c, &line, &n, &nl))
            return sf_err_set(err, "%s: missing required field 'ASCII' or 'BINARY'", name);
        ++*lineno;
        if (sf_copy_trim(text, sizeof text, line, n))
            return sf_err_set(err, "%s: line %d is too long or holds a NUL byte", name, *lineno);
        if (!text[0])
            continue;
        if (kw(text, "ASCII"))
            h->ascii = 1;
        else if (kw(text, "BINARY"))
            h->ascii = 0;
        else
            return sf_err_set(err, "%s: line %d: unknown encoding '%.40s' (ASCII or BINARY)", name, *lineno,
                              text);
    }
    info->encoding = h->ascii ? SF_ENC_ASCII : SF_ENC_RAW;
    return 0;
}

/* A keyword followed by three numbers: DIMENSIONS, SPACING/ASPECT_RATIO, ORIGIN. */
static int keyword_triple(const char *name, char **tok, int nt, sf_volume_info *info, vtk_hdr *h, sf_err *err)
{
    if (kw(tok[0], "DIMENSIONS")) {
        long long d[3];
        if (nt != 4)
            return sf_err_set(err, "%s: DIMENSIONS: need exactly 3 sizes", name);
        for (int i = 0; i < 3; i++)
            if (sf_parse_ll(tok[i + 1], LLONG_MIN, LLONG_MAX, &d[i]))
                return sf_err_set(err, "%s: DIMENSIONS: '%.40s' is not an integer", name, tok[i + 1]);
        h->have_dims = 1;
        return sf_check_dims(name, d, info->dims, err);
    }
    int origin = kw(tok[0], "ORIGIN");
    double s[3];
    if (nt != 4)
        return sf_err_set(err, "%s: %s: need exactly 3 values", name, tok[0]);
    for (int i = 0; i < 3; i++)
        if (sf_parse_double(tok[i + 1], &s[i]))
            return sf_err_set(err, "%s: %s: '%.40s' is not a finite number", name, tok[0], tok[i + 1]);
    if (origin) {
        memcpy(info->origin, s, sizeof s);
        return 0;
    }
    if (sf_check_spacing(name, tok[0], s, err))
        return -1;
    memcpy(info->spacing, s, sizeof s);
    return 0;
}

/* SCALARS NAME TYPE [1]. */
static int keyword_scalars(const char *name, char **tok, int nt, sf_volume_info *info, const vtk_hdr *h,
                           sf_err *err)
{
    if (!h->have_pd)
        return sf_err_set(err, "%s: SCALARS before POINT_DATA (cell data is not supported)", name);
    if (nt < 3 || nt > 4)
        return sf_err_set(err, "%s: SCALARS: need a name, a type and optionally 1", name);
    const char *t = tok[2];
    if (kw(t, "unsigned_char"))
        info->type = SF_VOX_U8;
    else if (kw(t, "unsigned_short"))
        info->type = SF_VOX_U16;
    else if (kw(t, "short"))
        info->type = SF_VOX_I16;
    else if (kw(t, "float"))
        info->type = SF_VOX_F32;
    else if (kw(t, "bit") || kw(t, "char") || kw(t, "int") || kw(t, "unsigned_int") || kw(t, "long") ||
             kw(t, "unsigned_long") || kw(t, "double") || kw(t, "vtktypeint64") || kw(t, "vtktypeuint64") ||
             kw(t, "vtkidtype"))
        return sf_err_set(err, "%s: SCALARS type %s is not supported (unsigned_char, unsigned_short, short, "
                          "float are)", name, t);
    else
        return sf_err_set(err, "%s: unknown SCALARS type '%.40s'", name, t);
    if (nt == 4) {
        long long nc;
        if (sf_parse_ll(tok[3], LLONG_MIN, LLONG_MAX, &nc) || nc != 1)
            return sf_err_set(err, "%s: SCALARS with %.20s components is not supported (1 only)", name, tok[3]);
    }
    return 0;
}

/* The optional LOOKUP_TABLE line after SCALARS; the voxels start right after it (or right
 * after SCALARS when it is absent: no blank line may be skipped in binary data, whose first
 * bytes could be 0x0a). */
static int skip_lookup_table(const char *name, sf_lines *c, const vtk_hdr *h, sf_err *err)
{
    const char *line;
    size_t n;
    int nl;
    char text[8192], *tok[8];
    size_t save = c->pos;
    if (sf_line_next(c, &line, &n, &nl)) {
        if (sf_copy_trim(text, sizeof text, line, n) == 0 && sf_split(text, tok, 6) >= 1 &&
            kw(tok[0], "LOOKUP_TABLE")) {
            if (!nl && h->ascii == 0)
                return sf_err_set(err, "%s: truncated data: nothing after LOOKUP_TABLE", name);
        } else {
            c->pos = save;
        }
    }
    return 0;
}

/* The dataset lines up to and including SCALARS (and its LOOKUP_TABLE). */
static int parse_dataset(const char *name, sf_lines *c, int lineno, sf_volume_info *info, vtk_hdr *h,
                         sf_err *err)
{
    const char *line;
    size_t n;
    int nl;
    char text[8192], *tok[8];
    while (sf_line_next(c, &line, &n, &nl)) {
        lineno++;
        if (sf_copy_trim(text, sizeof text, line, n))
            return sf_err_set(err, "%s: line %d is too long or holds a NUL byte", name, lineno);
        if (!text[0])
            continue;
        int nt = sf_split(text, tok, 6);
        if (kw(tok[0], "DATASET")) {
            if (nt != 2)
                return sf_err_set(err, "%s: line %d: DATASET needs one type", name, lineno);
            if (!kw(tok[1], "STRUCTURED_POINTS"))
                return sf_err_set(err, "%s: DATASET %.40s is not supported (STRUCTURED_POINTS only)", name, tok[1]);
            h->have_dataset = 1;
        } else if (kw(tok[0], "DIMENSIONS") || kw(tok[0], "SPACING") || kw(tok[0], "ASPECT_RATIO") ||
                   kw(tok[0], "ORIGIN")) {
            if (keyword_triple(name, tok, nt, info, h, err))
                return -1;
        } else if (kw(tok[0], "POINT_DATA")) {
            if (nt != 2 || sf_parse_ll(tok[1], 0, LLONG_MAX, &h->npoints))
                return sf_err_set(err, "%s: POINT_DATA: need one count >= 0", name);
            h->have_pd = 1;
        } else if (kw(tok[0], "SCALARS")) {
            if (keyword_scalars(name, tok, nt, info, h, err))
                return -1;
            h->have_scalars = 1;
            if (!nl)
                return sf_err_set(err, "%s: truncated data: nothing after SCALARS", name);
            return skip_lookup_table(name, c, h, err);
        } else if (kw(tok[0], "CELL_DATA") || kw(tok[0], "FIELD") || kw(tok[0], "VECTORS") ||
                   kw(tok[0], "NORMALS") || kw(tok[0], "TENSORS") || kw(tok[0], "COLOR_SCALARS") ||
                   kw(tok[0], "TEXTURE_COORDINATES")) {
            return sf_err_set(err, "%s: %s is not supported (POINT_DATA with SCALARS only)", name, tok[0]);
        } else {
            return sf_err_set(err, "%s: line %d: unknown keyword '%.40s'", name, lineno, tok[0]);
        }
    }
    return 0;
}

int sf_vtk_parse(const char *name, const char *buf, size_t len, sf_volume_info *info, sf_err *err)
{
    sf_info_init(info, SF_VOL_VTK);
    info->big_endian = 1;
    sf_lines c = {buf, len, 0};
    vtk_hdr h;
    memset(&h, 0, sizeof h);
    int lineno;
    if (parse_preamble(name, &c, &lineno, info, &h, err) || parse_dataset(name, &c, lineno, info, &h, err))
        return -1;
    if (!h.have_dataset)
        return sf_err_set(err, "%s: missing required field 'DATASET'", name);
    if (!h.have_dims)
        return sf_err_set(err, "%s: missing required field 'DIMENSIONS'", name);
    if (!h.have_pd)
        return sf_err_set(err, "%s: missing required field 'POINT_DATA'", name);
    if (!h.have_scalars)
        return sf_err_set(err, "%s: missing required field 'SCALARS'", name);
    unsigned long long nvox =
        (unsigned long long)info->dims[0] * (unsigned long long)info->dims[1] * (unsigned long long)info->dims[2];
    if ((unsigned long long)h.npoints != nvox)
        return sf_err_set(err, "%s: header and data size disagree: POINT_DATA %lld, DIMENSIONS give %llu points",
                          name, h.npoints, nvox);
    if (snprintf(info->data_path, sizeof info->data_path, "%s", name) >= (int)sizeof info->data_path)
        return sf_err_set(err, "%.200s...: path too long", name);
    info->attached = 1;
    info->data_offset = (long long)c.pos;
    return 0;
}
