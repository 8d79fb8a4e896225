/* volume_mhd.c — the MetaImage header parser (ITK's MetaIO format): .mhd with a
 * separate ElementDataFile, .mha with "ElementDataFile = LOCAL" and the voxels right
 * after that line.
 *
 * Keys read (case-insensitive): ObjectType, NDims (3), DimSize, ElementType
 * (MET_UCHAR MET_USHORT MET_SHORT MET_FLOAT), ElementSpacing (else ElementSize),
 * ElementByteOrderMSB / BinaryDataByteOrderMSB, BinaryData (False = ascii voxels),
 * CompressedData (zlib), CompressedDataSize, HeaderSize (-1: voxels are the last
 * bytes), ElementNumberOfChannels (1), Offset/Position/Origin, TransformMatrix
 * (diagonal only), ElementDataFile (last key; LIST is refused). Others are ignored.
 */
#include "volume_priv.h"

#include <limits.h>
#include <stdio.h>
#include <string.h>

static int parse_bool(const char *v, int *out)
{
    if (sf_streq_ci(v, "true") || sf_streq_ci(v, "1")) {
        *out = 1;
        return 0;
    }
    if (sf_streq_ci(v, "false") || sf_streq_ci(v, "0")) {
        *out = 0;
        return 0;
    }
    return -1;
}

/* MetaIO's other element types: refused as unsupported rather than unknown. */
static int known_met(const char *v)
{
    static const char *const t[] = {"MET_CHAR", "MET_INT", "MET_UINT", "MET_LONG", "MET_ULONG",
                                    "MET_LONG_LONG", "MET_ULONG_LONG", "MET_DOUBLE", "MET_STRING",
                                    "MET_OTHER", NULL};
    for (int i = 0; t[i]; i++)
        if (sf_streq_ci(v, t[i]))
            return 1;
    size_t n = strlen(v);
    return n > 6 && !strncmp(v, "MET_", 4) &&
           (!strcmp(v + n - 6, "_ARRAY") || !strcmp(v + n - 7, "_MATRIX"));
}

static int parse_doubles(char *v, double *out, int n)
{
    char *tok[16];
    if (sf_split(v, tok, n) != n)
        return -1;
    for (int i = 0; i < n; i++)
        if (sf_parse_double(tok[i], &out[i]))
            return -1;
    return 0;
}

/* What the header has said so far, beyond the volume info itself. */
typedef struct mhd_hdr {
    int have_ndims, have_dims, have_type, have_spacing, have_size;
    int binary, compressed;
    long long header_size;
    double elsize[3];
} mhd_hdr;

static int key_dim_size(const char *name, char *val, sf_volume_info *info, sf_err *err)
{
    char *tok[16];
    long long d[3];
    if (sf_split(val, tok, 3) != 3)
        return sf_err_set(err, "%s: DimSize: need exactly 3 sizes", name);
    for (int i = 0; i < 3; i++)
        if (sf_parse_ll(tok[i], LLONG_MIN, LLONG_MAX, &d[i]))
            return sf_err_set(err, "%s: DimSize: '%.40s' is not an integer", name, tok[i]);
    return sf_check_dims(name, d, info->dims, err);
}

static int key_element_type(const char *name, const char *val, sf_volume_info *info, sf_err *err)
{
    if (sf_streq_ci(val, "MET_UCHAR"))
        info->type = SF_VOX_U8;
    else if (sf_streq_ci(val, "MET_USHORT"))
        info->type = SF_VOX_U16;
    else if (sf_streq_ci(val, "MET_SHORT"))
        info->type = SF_VOX_I16;
    else if (sf_streq_ci(val, "MET_FLOAT"))
        info->type = SF_VOX_F32;
    else if (known_met(val))
        return sf_err_set(err, "%s: ElementType %.40s is not supported (MET_UCHAR, MET_USHORT, MET_SHORT, "
                          "MET_FLOAT are)", name, val);
    else
        return sf_err_set(err, "%s: unknown ElementType '%.40s'", name, val);
    return 0;
}

/* ElementSpacing, or ElementSize (used when no ElementSpacing is given). */
static int key_spacing(const char *name, const char *key, char *val, sf_volume_info *info, mhd_hdr *h,
                       sf_err *err)
{
    double s[3];
    if (parse_doubles(val, s, 3))
        return sf_err_set(err, "%s: %s: need 3 finite numbers", name, key);
    if (sf_check_spacing(name, key, s, err))
        return -1;
    if (sf_streq_ci(key, "ElementSpacing")) {
        memcpy(info->spacing, s, sizeof s);
        h->have_spacing = 1;
    } else {
        memcpy(h->elsize, s, sizeof s);
        h->have_size = 1;
    }
    return 0;
}

static int key_orientation(const char *name, const char *key, char *val, sf_err *err)
{
    double m[9];
    if (parse_doubles(val, m, 9))
        return sf_err_set(err, "%s: %s: need 9 finite numbers", name, key);
    for (int i = 0; i < 9; i++)
        if (i % 4 && m[i] != 0.0)
            return sf_err_set(err, "%s: %s is not diagonal (oblique volumes are not supported)", name, key);
    return 0;
}

/* One "Key = Value" line other than ElementDataFile. Other keys (AnatomicalOrientation,
 * CenterOfRotation, ElementMin, ...) do not change the voxels. */
static int parse_key(const char *name, const char *key, char *val, sf_volume_info *info, mhd_hdr *h, sf_err *err)
{
    if (sf_streq_ci(key, "ObjectType")) {
        if (!sf_streq_ci(val, "Image"))
            return sf_err_set(err, "%s: ObjectType '%.40s' is not supported (Image only)", name, val);
    } else if (sf_streq_ci(key, "NDims")) {
        long long d;
        if (sf_parse_ll(val, LLONG_MIN, LLONG_MAX, &d))
            return sf_err_set(err, "%s: NDims: '%.40s' is not an integer", name, val);
        if (d != 3)
            return sf_err_set(err, "%s: NDims %lld is not supported (3 only)", name, d);
        h->have_ndims = 1;
    } else if (sf_streq_ci(key, "DimSize")) {
        h->have_dims = 1;
        return key_dim_size(name, val, info, err);
    } else if (sf_streq_ci(key, "ElementType")) {
        h->have_type = 1;
        return key_element_type(name, val, info, err);
    } else if (sf_streq_ci(key, "ElementSpacing") || sf_streq_ci(key, "ElementSize")) {
        return key_spacing(name, key, val, info, h, err);
    } else if (sf_streq_ci(key, "ElementByteOrderMSB") || sf_streq_ci(key, "BinaryDataByteOrderMSB") ||
               sf_streq_ci(key, "ByteOrderMSB")) {
        if (parse_bool(val, &info->big_endian))
            return sf_err_set(err, "%s: %s: '%.40s' is not True or False", name, key, val);
    } else if (sf_streq_ci(key, "BinaryData")) {
        if (parse_bool(val, &h->binary))
            return sf_err_set(err, "%s: BinaryData: '%.40s' is not True or False", name, val);
    } else if (sf_streq_ci(key, "CompressedData")) {
        if (parse_bool(val, &h->compressed))
            return sf_err_set(err, "%s: CompressedData: '%.40s' is not True or False", name, val);
    } else if (sf_streq_ci(key, "CompressedDataSize")) {
        if (sf_parse_ll(val, 0, LLONG_MAX / 2, &info->compressed_size))
            return sf_err_set(err, "%s: CompressedDataSize: '%.40s' is not an integer >= 0", name, val);
    } else if (sf_streq_ci(key, "HeaderSize")) {
        if (sf_parse_ll(val, -1, LLONG_MAX / 2, &h->header_size))
            return sf_err_set(err, "%s: HeaderSize: '%.40s' is not an integer >= -1", name, val);
    } else if (sf_streq_ci(key, "ElementNumberOfChannels")) {
        long long ch;
        if (sf_parse_ll(val, LLONG_MIN, LLONG_MAX, &ch) || ch != 1)
            return sf_err_set(err, "%s: ElementNumberOfChannels '%.40s' is not supported (1 only)", name, val);
    } else if (sf_streq_ci(key, "Offset") || sf_streq_ci(key, "Position") || sf_streq_ci(key, "Origin")) {
        if (parse_doubles(val, info->origin, 3))
            return sf_err_set(err, "%s: %s: need 3 finite numbers", name, key);
    } else if (sf_streq_ci(key, "TransformMatrix") || sf_streq_ci(key, "Rotation") ||
               sf_streq_ci(key, "Orientation")) {
        return key_orientation(name, key, val, err);
    }
    return 0;
}

static int check_required(const char *name, const mhd_hdr *h, sf_err *err)
{
    if (!h->have_ndims)
        return sf_err_set(err, "%s: missing required field 'NDims'", name);
    if (!h->have_dims)
        return sf_err_set(err, "%s: missing required field 'DimSize'", name);
    if (!h->have_type)
        return sf_err_set(err, "%s: missing required field 'ElementType'", name);
    return 0;
}

/* ElementDataFile, the header's last key: the voxels follow (LOCAL, from byte POS; NL:
 * the line had its newline) or are in the file named. */
static int data_file(const char *name, const char *val, size_t pos, int nl, sf_volume_info *info,
                     const mhd_hdr *h, sf_err *err)
{
    if (check_required(name, h, err))
        return -1;
    if (!h->have_spacing && h->have_size)
        memcpy(info->spacing, h->elsize, sizeof h->elsize);
    info->encoding = h->compressed ? SF_ENC_GZIP : h->binary ? SF_ENC_RAW : SF_ENC_ASCII;
    info->gzip = h->compressed;
    if (h->header_size != 0 && info->encoding != SF_ENC_RAW)
        return sf_err_set(err, "%s: HeaderSize with %s data is not supported", name,
                          h->compressed ? "compressed" : "ascii");
    if (!val[0])
        return sf_err_set(err, "%s: ElementDataFile: empty", name);
    if (sf_multi_file(val))
        return sf_err_set(err, "%s: ElementDataFile: multi-file data (LIST or a file pattern) is not supported",
                          name);
    if (sf_streq_ci(val, "LOCAL")) {
        if (!nl)
            return sf_err_set(err, "%s: truncated data: nothing after ElementDataFile = LOCAL", name);
        if (h->header_size != 0)
            return sf_err_set(err, "%s: HeaderSize with LOCAL data is not supported", name);
        if (snprintf(info->data_path, sizeof info->data_path, "%s", name) >= (int)sizeof info->data_path)
            return sf_err_set(err, "%.200s...: path too long", name);
        info->attached = 1;
        info->data_offset = (long long)pos;
        return 0;
    }
    if (sf_resolve_path(name, val, info->data_path, sizeof info->data_path, name, err))
        return -1;
    info->attached = 0;
    info->data_offset = h->header_size;
    return 0;
}

int sf_mhd_parse(const char *name, const char *buf, size_t len, sf_volume_info *info, sf_err *err)
{
    sf_info_init(info, SF_VOL_MHD);
    sf_lines c = {buf, len, 0};
    const char *line;
    size_t n;
    int nl, lineno = 0;
    mhd_hdr h = {.binary = 1, .elsize = {1, 1, 1}};
    char text[8192];
    while (sf_line_next(&c, &line, &n, &nl)) {
        lineno++;
        if (sf_copy_trim(text, sizeof text, line, n))
            return sf_err_set(err, "%s: line %d is too long or holds a NUL byte", name, lineno);
        if (!text[0] || text[0] == '#')
            continue;
        char *eq = strchr(text, '=');
        if (!eq)
            return sf_err_set(err, "%s: line %d '%.40s' is not 'Key = Value'", name, lineno, text);
        *eq = '\0';
        char key[128], val[8192];
        if (sf_copy_trim(key, sizeof key, text, strlen(text)) ||
            sf_copy_trim(val, sizeof val, eq + 1, strlen(eq + 1)))
            return sf_err_set(err, "%s: line %d: key too long", name, lineno);
        if (sf_streq_ci(key, "ElementDataFile"))
            return data_file(name, val, c.pos, nl, info, &h, err);
        if (parse_key(name, key, val, info, &h, err))
            return -1;
    }
    if (check_required(name, &h, err))
        return -1;
    return sf_err_set(err, "%s: missing required field 'ElementDataFile'", name);
}
