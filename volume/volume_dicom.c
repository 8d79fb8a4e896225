/* volume_dicom.c — a DICOM series (a directory of slice files) or one DICOM file as a
 * volume (docs/volumes.md, "DICOM"). GDCM reads each file (volume_dicom_gdcm.cpp, the
 * only C++); everything here is C: which tags, their checks, the order of the slices,
 * the spacing, the rescale and the orientation.
 *
 * A series: every regular file of the directory with "DICM" at byte 128 (others are
 * skipped), all of one Series Instance UID, one frame each, the same size, pixel
 * format, pixel spacing and orientation; sorted by Image Position (Patient) along the
 * slice normal (row x column direction), evenly spaced, stacked along the normal.
 * Spacing: Pixel Spacing in the plane, the positions' step along the normal. Values:
 * Rescale Slope x stored + Rescale Intercept, each slice its own. Orientation: the
 * patient (LPS) axes of the rows, columns and slices, reoriented to RAS like NIfTI.
 */
#include "volume_priv.h"
#include "volume_dicom_gdcm.h"

#include <dirent.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

typedef struct slice_hdr {
    char name[256];     /* file name inside the directory (or the file's own path) */
    int rows, cols, frames, bits, stored, is_signed;
    int have_ipp, have_iop;
    double ipp[3], iop[6], ps[2], thickness, slope, inter;
    char series[80];
    double pos;         /* along the normal */
} slice_hdr;

typedef struct series {
    slice_hdr *s;
    int n;
    long long bytes;    /* the files' sizes */
} series;

/* ------------------------------------------------------------------ tag values */

static int tag_text(const sf_dcm *d, unsigned g, unsigned e, char *buf, size_t cap)
{
    long n = sf_dcm_string(d, g, e, buf, cap);
    if (n < 0)
        return -1;
    if ((size_t)n >= cap)
        buf[cap - 1] = '\0';
    char *p = buf;
    while (*p == ' ')
        p++;
    memmove(buf, p, strlen(p) + 1);
    size_t l = strlen(buf);
    while (l && (buf[l - 1] == ' ' || buf[l - 1] == '\0'))
        buf[--l] = '\0';
    /* Values reach one-line messages: no control bytes. */
    for (char *q = buf; *q; q++)
        if ((unsigned char)*q < 0x20 || (unsigned char)*q >= 0x7f)
            *q = '?';
    return (size_t)n >= cap ? -2 : 0;
}

/* n numbers of a multi-valued tag ("a\b\c"); -1 absent, -2 malformed. */
static int tag_numbers(const sf_dcm *d, unsigned g, unsigned e, double *out, int n)
{
    char buf[512];
    int rc = tag_text(d, g, e, buf, sizeof buf);
    if (rc)
        return rc;
    char *p = buf;
    for (int i = 0; i < n; i++) {
        char *sep = strchr(p, '\\');
        if ((i < n - 1) != (sep != NULL))
            return -2;
        if (sep)
            *sep = '\0';
        char tok[128];
        if (sf_copy_trim(tok, sizeof tok, p, strlen(p)) || sf_parse_double(tok, &out[i]))
            return -2;
        p = sep ? sep + 1 : p;
    }
    return 0;
}

static int tag_int(const sf_dcm *d, unsigned g, unsigned e, long long lo, long long hi, long long *out)
{
    char buf[64];
    int rc = tag_text(d, g, e, buf, sizeof buf);
    if (rc)
        return rc;
    return sf_parse_ll(buf, lo, hi, out) ? -2 : 0;
}

/* The header of one file; label names it in messages. */
static int read_hdr(const char *label, const sf_dcm *d, int one_file, slice_hdr *h, sf_err *err)
{
    long long v;
    int rc;
#define NEED_INT(g, e, lo, hi, field, what)                                                                \
    do {                                                                                                 \
        rc = tag_int(d, g, e, lo, hi, &v);                                                               \
        if (rc == -1)                                                                                    \
            return sf_err_set(err, "%s: missing required field '%s' (%04X,%04X)", label, what, g, e);    \
        if (rc)                                                                                          \
            return sf_err_set(err, "%s: %s (%04X,%04X) is not an integer in %lld..%lld", label, what, g, \
                              e, (long long)(lo), (long long)(hi));                                      \
        field = (int)v;                                                                                  \
    } while (0)
    NEED_INT(0x0028, 0x0010, 1, 65535, h->rows, "Rows");
    NEED_INT(0x0028, 0x0011, 1, 65535, h->cols, "Columns");
    NEED_INT(0x0028, 0x0100, 1, 64, h->bits, "BitsAllocated");
    NEED_INT(0x0028, 0x0103, 0, 1, h->is_signed, "PixelRepresentation");
    rc = tag_int(d, 0x0028, 0x0101, 1, 64, &v);
    if (rc == -2)
        return sf_err_set(err, "%s: BitsStored (0028,0101) is not an integer in 1..64", label);
    h->stored = rc == 0 ? (int)v : h->bits;
    rc = tag_int(d, 0x0028, 0x0002, 1, 4, &v);
    if (rc == -2)
        return sf_err_set(err, "%s: SamplesPerPixel (0028,0002) is not an integer in 1..4", label);
    if (rc == 0 && v != 1)
        return sf_err_set(err, "%s: SamplesPerPixel %lld (a colour image) is not supported (grey images only)",
                          label, v);
    char text[80];
    if (tag_text(d, 0x0028, 0x0004, text, sizeof text) == 0 && strcmp(text, "MONOCHROME1") &&
        strcmp(text, "MONOCHROME2"))
        return sf_err_set(err, "%s: PhotometricInterpretation '%.20s' is not supported (MONOCHROME1 and "
                          "MONOCHROME2 are)", label, text);
    rc = tag_int(d, 0x0028, 0x0008, 1, 1LL << 30, &v);
    if (rc == -2)
        return sf_err_set(err, "%s: NumberOfFrames (0028,0008) is not an integer >= 1", label);
    h->frames = rc == 0 ? (int)v : 1;
    if (h->frames != 1)
        return sf_err_set(err, "%s: a multi-frame file (%d frames) is not supported (one slice per file)",
                          label, h->frames);
    if (h->bits != 8 && h->bits != 16)
        return sf_err_set(err, "%s: BitsAllocated %d is not supported (8 and 16 are)", label, h->bits);
    if (h->bits == 8 && h->is_signed)
        return sf_err_set(err, "%s: signed 8-bit pixels are not supported (unsigned 8, signed or unsigned "
                          "16 are)", label);
    if (h->stored > h->bits)
        return sf_err_set(err, "%s: BitsStored %d is more than BitsAllocated %d", label, h->stored, h->bits);

    rc = tag_numbers(d, 0x0028, 0x0030, h->ps, 2);
    if (rc == -1)
        return sf_err_set(err, "%s: missing required field 'PixelSpacing' (0028,0030)", label);
    if (rc)
        return sf_err_set(err, "%s: PixelSpacing (0028,0030) is not two finite numbers", label);
    if (!(h->ps[0] > 0) || !(h->ps[1] > 0))
        return sf_err_set(err, "%s: PixelSpacing %g\\%g: spacing must be finite and > 0", label, h->ps[0],
                          h->ps[1]);
    rc = tag_numbers(d, 0x0020, 0x0032, h->ipp, 3);
    if (rc == -2)
        return sf_err_set(err, "%s: ImagePositionPatient (0020,0032) is not three finite numbers", label);
    h->have_ipp = rc == 0;
    rc = tag_numbers(d, 0x0020, 0x0037, h->iop, 6);
    if (rc == -2)
        return sf_err_set(err, "%s: ImageOrientationPatient (0020,0037) is not six finite numbers", label);
    h->have_iop = rc == 0;
    if (!one_file && !h->have_ipp)
        return sf_err_set(err, "%s: missing required field 'ImagePositionPatient' (0020,0032): the slices "
                          "cannot be ordered", label);
    if (!one_file && !h->have_iop)
        return sf_err_set(err, "%s: missing required field 'ImageOrientationPatient' (0020,0037)", label);
    if (h->have_iop) {
        const double *r = h->iop, *c = h->iop + 3;
        double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2], cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        double rc2 = r[0] * c[0] + r[1] * c[1] + r[2] * c[2];
        if (fabs(rr - 1) > 1e-3 || fabs(cc - 1) > 1e-3 || fabs(rc2) > 1e-3)
            return sf_err_set(err, "%s: ImageOrientationPatient is not two orthogonal unit directions", label);
    }
    h->thickness = 0;
    double t;
    if (tag_numbers(d, 0x0018, 0x0050, &t, 1) == 0 && t > 0)
        h->thickness = t;
    h->slope = 1;
    h->inter = 0;
    rc = tag_numbers(d, 0x0028, 0x1053, &h->slope, 1);
    if (rc == -2)
        return sf_err_set(err, "%s: RescaleSlope (0028,1053) is not a finite number", label);
    if (h->slope == 0)
        return sf_err_set(err, "%s: RescaleSlope is 0", label);
    rc = tag_numbers(d, 0x0028, 0x1052, &h->inter, 1);
    if (rc == -2)
        return sf_err_set(err, "%s: RescaleIntercept (0028,1052) is not a finite number", label);
    rc = tag_text(d, 0x0020, 0x000e, h->series, sizeof h->series);
    if (rc == -2)
        return sf_err_set(err, "%s: SeriesInstanceUID (0020,000E) is longer than 64 characters", label);
    if (rc == -1)
        h->series[0] = '\0';
    return 0;
#undef NEED_INT
}

/* ------------------------------------------------------------------ one file */

/* A whole file into memory (GDCM then parses exactly the bytes the guard checked). */
static int read_file(const char *path, unsigned char **buf, size_t *len, sf_err *err)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return sf_err_set(err, "%s: cannot open: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) || !S_ISREG(st.st_mode)) {
        fclose(f);
        return sf_err_set(err, "%s: not a regular file", path);
    }
    size_t n = (size_t)st.st_size;
    *buf = malloc(n + 1);
    if (!*buf) {
        fclose(f);
        return sf_err_set(err, "%s: out of memory for %zu bytes", path, n);
    }
    size_t got = fread(*buf, 1, n, f);
    fclose(f);
    if (got != n) {
        free(*buf);
        return sf_err_set(err, "%s: read error (%zu of %zu bytes)", path, got, n);
    }
    *len = n;
    return 0;
}

/* Largest decoded slice allowed per compressed byte, beyond the first MiB: decoders
 * allocate the declared image before decoding it. */
#define MAX_RATIO 4096

/* A slice's stored samples: native Pixel Data straight from the file's bytes (px
 * points into them, in the file's byte order), or what GDCM decoded from an
 * encapsulated (compressed) one (d holds it, in this machine's order). */
typedef struct slice_px {
    const unsigned char *px;
    size_t bytes;
    int big_endian;
    sf_dcm *d;
} slice_px;

static int host_big_endian(void)
{
    const uint16_t one = 1;
    unsigned char b;
    memcpy(&b, &one, 1);
    return b == 0;
}

/* The guard's walk, the header through GDCM and its checks, the image size against
 * the Pixel Data's; then, with px, the samples. Returns 0 or -1. */
static int open_checked(const char *label, const unsigned char *buf, size_t len, slice_px *px, int one_file,
                        slice_hdr *h, sf_err *err)
{
    sf_dicom_layout lay;
    char msg[256] = "";
    if (sf_dicom_guard(label, buf, len, &lay, err))
        return -1;
    sf_dcm *d = sf_dcm_open(buf, len, 0, msg, sizeof msg);
    if (!d)
        return sf_err_set(err, "%s: %s", label, msg);
    memset(h, 0, sizeof *h);
    int rc = read_hdr(label, d, one_file, h, err);
    sf_dcm_close(d);
    if (rc)
        return -1;
    unsigned long long need = (unsigned long long)h->rows * (unsigned long long)h->cols * (unsigned)(h->bits / 8);
    if (!lay.have_pixels)
        return sf_err_set(err, "%s: missing required field 'PixelData' (7FE0,0010)", label);
    if (!lay.encapsulated && lay.pixel_bytes < need)
        return sf_err_set(err, "%s: truncated data: Pixel Data has %llu bytes, %d x %d x %d bits need %llu", label,
                          lay.pixel_bytes, h->cols, h->rows, h->bits, need);
    if (!lay.encapsulated && lay.pixel_bytes > need + 1) /* one pad byte makes an odd length even */
        return sf_err_set(err, "%s: header and data size disagree: Pixel Data has %llu bytes, %d x %d x %d bits is "
                          "%llu", label, lay.pixel_bytes, h->cols, h->rows, h->bits, need);
    if (lay.encapsulated && need > (1ULL << 20) + MAX_RATIO * lay.pixel_bytes)
        return sf_err_set(err, "%s: header and data size disagree: %llu compressed bytes cannot hold a %d x %d x "
                          "%d-bit slice (more than %d:1)", label, lay.pixel_bytes, h->cols, h->rows, h->bits,
                          MAX_RATIO);
    if (!px)
        return 0;
    memset(px, 0, sizeof *px);
    if (!lay.encapsulated) {
        px->px = buf + lay.pixel_offset;
        px->bytes = (size_t)need;
        px->big_endian = lay.big_endian;
        return 0;
    }
    /* Compressed: GDCM's decoders (JPEG, JPEG-LS, JPEG 2000, RLE). */
    d = sf_dcm_open(buf, len, 1, msg, sizeof msg);
    if (!d)
        return sf_err_set(err, "%s: %s", label, msg);
    int dims[3], bits, is_signed, samples;
    const void *p;
    size_t bytes;
    if (sf_dcm_pixels(d, dims, &bits, &is_signed, &samples, &p, &bytes) || dims[0] != h->cols ||
        dims[1] != h->rows || dims[2] != 1 || samples != 1 || bits != h->bits || is_signed != h->is_signed ||
        bytes < need) {
        sf_dcm_close(d);
        return sf_err_set(err, "%s: the decoded pixel data disagrees with the header (%d x %d, %d bits %s)", label,
                          h->cols, h->rows, h->bits, h->is_signed ? "signed" : "unsigned");
    }
    px->px = p;
    px->bytes = (size_t)need;
    px->big_endian = host_big_endian();
    px->d = d;
    return 0;
}

/* The header of a file on disk, checked (no pixels). */
static int file_hdr(const char *path, int one_file, slice_hdr *h, sf_err *err)
{
    unsigned char *buf;
    size_t len;
    if (read_file(path, &buf, &len, err))
        return -1;
    int rc = open_checked(path, buf, len, NULL, one_file, h, err);
    free(buf);
    return rc;
}

/* ------------------------------------------------------------------ the series */

static int cmp_pos(const void *a, const void *b)
{
    const slice_hdr *x = a, *y = b;
    if (x->pos != y->pos)
        return x->pos < y->pos ? -1 : 1;
    return strcmp(x->name, y->name);
}

static int cmp_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

static void normal_of(const double iop[6], double n[3])
{
    const double *r = iop, *c = iop + 3;
    n[0] = r[1] * c[2] - r[2] * c[1];
    n[1] = r[2] * c[0] - r[0] * c[2];
    n[2] = r[0] * c[1] - r[1] * c[0];
}

static int has_dicm(const char *path, long long *size)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    unsigned char b[132];
    size_t n = fread(b, 1, sizeof b, f);
    struct stat st;
    *size = fstat(fileno(f), &st) == 0 ? (long long)st.st_size : 0;
    fclose(f);
    return n == sizeof b && !memcmp(b + 128, "DICM", 4);
}

/* The names of the regular files of dir with 'DICM' at byte 128, sorted, into
 * *names (*nn of them; the caller frees them, also on an error); their sizes add up
 * in out->bytes. */
static int list_dicom_files(const char *dir, series *out, char ***names, int *nn, sf_err *err)
{
    DIR *dp = opendir(dir);
    if (!dp)
        return sf_err_set(err, "%s: cannot open the directory: %s", dir, strerror(errno));
    int cap = 0, total = 0, rc = 0;
    struct dirent *e;
    while ((e = readdir(dp))) {
        if (e->d_name[0] == '.' || !strcmp(e->d_name, "DICOMDIR"))
            continue;
        char p[8192];
        struct stat st;
        if (snprintf(p, sizeof p, "%s/%s", dir, e->d_name) >= (int)sizeof p || stat(p, &st) || !S_ISREG(st.st_mode))
            continue;
        total++;
        long long sz;
        if (!has_dicm(p, &sz))
            continue;
        if (strlen(e->d_name) >= sizeof out->s[0].name) {
            rc = sf_err_set(err, "%s: file name '%.40s...' is too long", dir, e->d_name);
            break;
        }
        if (*nn == cap) {
            cap = cap ? 2 * cap : 64;
            char **nb = realloc(*names, (size_t)cap * sizeof *nb);
            if (!nb) {
                rc = sf_err_set(err, "%s: out of memory listing the directory", dir);
                break;
            }
            *names = nb;
        }
        if (!((*names)[*nn] = strdup(e->d_name))) {
            rc = sf_err_set(err, "%s: out of memory listing the directory", dir);
            break;
        }
        (*nn)++;
        out->bytes += sz;
    }
    closedir(dp);
    if (!rc && *nn == 0)
        rc = total ? sf_err_set(err, "%s: no DICOM files in the directory (%d files, none with 'DICM' at byte "
                                "128)", dir, total)
                   : sf_err_set(err, "%s: no DICOM files in the directory (it is empty)", dir);
    if (!rc)
        qsort(*names, (size_t)*nn, sizeof **names, cmp_name);
    return rc;
}

/* The headers of the nn files names of dir, into out->s (out->n of them read). */
static int read_headers(const char *dir, char **names, int nn, series *out, sf_err *err)
{
    if (!(out->s = calloc((size_t)nn, sizeof *out->s)))
        return sf_err_set(err, "%s: out of memory for %d slice headers", dir, nn);
    int rc = 0;
    for (int i = 0; !rc && i < nn; i++) {
        char p[8192];
        snprintf(p, sizeof p, "%s/%s", dir, names[i]);
        slice_hdr *h = &out->s[i];
        rc = file_hdr(p, 0, h, err);
        snprintf(h->name, sizeof h->name, "%s", names[i]);
        out->n = i + 1;
    }
    return rc;
}

/* One series, one geometry: every slice has the first one's Series Instance UID,
 * size, pixel format, PixelSpacing and ImageOrientationPatient. */
static int check_one_series(const char *dir, const series *sr, sf_err *err)
{
    const slice_hdr *a = &sr->s[0];
    int other = -1, count_a = 0;
    for (int i = 0; i < sr->n; i++) {
        if (!strcmp(sr->s[i].series, a->series))
            count_a++;
        else if (other < 0)
            other = i;
    }
    if (other >= 0)
        return sf_err_set(err, "%s: mixed series: Series Instance UID '%.64s' (%d files, e.g. %.60s) and '%.64s' "
                          "(%.60s); give a directory holding one series", dir, a->series, count_a, a->name,
                          sr->s[other].series, sr->s[other].name);
    for (int i = 1; i < sr->n; i++) {
        const slice_hdr *b = &sr->s[i];
        if (b->rows != a->rows || b->cols != a->cols)
            return sf_err_set(err, "%s: slices differ in size: %s is %d x %d, %s %d x %d", dir, a->name, a->cols,
                              a->rows, b->name, b->cols, b->rows);
        if (b->bits != a->bits || b->is_signed != a->is_signed || b->stored != a->stored)
            return sf_err_set(err, "%s: slices differ in pixel format: %s %d bits (%d stored, %s), %s %d (%d, %s)",
                              dir, a->name, a->bits, a->stored, a->is_signed ? "signed" : "unsigned", b->name,
                              b->bits, b->stored, b->is_signed ? "signed" : "unsigned");
        if (fabs(b->ps[0] - a->ps[0]) > 1e-4 * a->ps[0] || fabs(b->ps[1] - a->ps[1]) > 1e-4 * a->ps[1])
            return sf_err_set(err, "%s: slices differ in PixelSpacing: %s %g\\%g, %s %g\\%g", dir, a->name,
                              a->ps[0], a->ps[1], b->name, b->ps[0], b->ps[1]);
        for (int k = 0; k < 6; k++)
            if (fabs(b->iop[k] - a->iop[k]) > 1e-4)
                return sf_err_set(err, "%s: slices differ in ImageOrientationPatient: %s and %s", dir, a->name,
                                  b->name);
    }
    return 0;
}

/* The files of a directory that look like DICOM, their headers read (not their
 * pixels), checked against each other and sorted along the normal. */
static int scan_dir(const char *dir, series *out, sf_err *err)
{
    memset(out, 0, sizeof *out);
    char **names = NULL;
    int nn = 0;
    int rc = list_dicom_files(dir, out, &names, &nn, err);
    if (!rc)
        rc = read_headers(dir, names, nn, out, err);
    for (int i = 0; i < nn; i++)
        free(names[i]);
    free(names);
    if (!rc)
        rc = check_one_series(dir, out, err);
    if (rc) {
        free(out->s);
        out->s = NULL;
        return -1;
    }
    double n[3];
    normal_of(out->s[0].iop, n);
    for (int i = 0; i < out->n; i++) {
        const double *p = out->s[i].ipp;
        out->s[i].pos = p[0] * n[0] + p[1] * n[1] + p[2] * n[2];
    }
    qsort(out->s, (size_t)out->n, sizeof *out->s, cmp_pos);
    return 0;
}

/* Slice spacing from the sorted positions: even, and along the normal. */
static int slice_step(const char *dir, const series *sr, double *dz, sf_err *err)
{
    const slice_hdr *s = sr->s;
    int n = sr->n;
    if (n == 1) {
        *dz = s[0].thickness > 0 ? s[0].thickness : 1.0;
        return 0;
    }
    double nv[3];
    normal_of(s[0].iop, nv);
    double step = (s[n - 1].pos - s[0].pos) / (n - 1);
    for (int i = 0; i + 1 < n; i++)
        if (!(s[i + 1].pos - s[i].pos > 1e-4 * (s[0].ps[0] > 1 ? s[0].ps[0] : 1)))
            return sf_err_set(err, "%s: two slices at the same position (%s and %s, %g mm along the normal)", dir,
                              s[i].name, s[i + 1].name, s[i].pos);
    for (int i = 0; i + 1 < n; i++) {
        double d = s[i + 1].pos - s[i].pos;
        if (fabs(d - step) > 1e-2 * step)
            return sf_err_set(err, "%s: slice spacing is not even: %g mm between %s and %s, %g mm on average (a "
                              "slice missing?)", dir, d, s[i].name, s[i + 1].name, step);
        double off = 0;
        for (int k = 0; k < 3; k++) {
            double r = s[i + 1].ipp[k] - s[i].ipp[k] - d * nv[k];
            off += r * r;
        }
        if (sqrt(off) > 1e-2 * step + 1e-3)
            return sf_err_set(err, "%s: slices are not stacked along their normal (%s is %g mm off it from %s: a "
                              "gantry tilt?); sheared volumes are not supported", dir, s[i + 1].name, sqrt(off),
                              s[i].name);
    }
    *dz = step;
    return 0;
}

/* info from a checked, sorted series. */
static int series_info(const char *path, int is_dir, const series *sr, sf_volume_info *info, sf_err *err)
{
    sf_info_init(info, SF_VOL_DICOM);
    const slice_hdr *a = &sr->s[0];
    double dz = 1;
    if (slice_step(path, sr, &dz, err))
        return -1;
    long long d[3] = {a->cols, a->rows, sr->n};
    if (sf_check_dims(path, d, info->file_dims, err))
        return -1;
    info->type = a->bits == 8 ? SF_VOX_U8 : a->is_signed ? SF_VOX_I16 : SF_VOX_U16;
    /* LPS steps along the file's axes: a row (columns), down a column (rows), slices. */
    double m[3][3], t[3] = {0, 0, 0};
    if (a->have_iop) {
        double nv[3];
        normal_of(a->iop, nv);
        for (int r = 0; r < 3; r++) {
            m[r][0] = a->iop[r] * a->ps[1];
            m[r][1] = a->iop[3 + r] * a->ps[0];
            m[r][2] = nv[r] * dz;
        }
    } else {
        memset(m, 0, sizeof m);
        m[0][0] = -a->ps[1], m[1][1] = -a->ps[0], m[2][2] = dz; /* becomes the identity in RAS */
    }
    if (a->have_ipp)
        memcpy(t, a->ipp, sizeof t);
    /* LPS -> RAS: x and y change sign. */
    for (int c = 0; c < 3; c++)
        m[0][c] = -m[0][c], m[1][c] = -m[1][c];
    t[0] = -t[0], t[1] = -t[1];
    snprintf(info->xform, sizeof info->xform, "%s", a->have_iop ? "IOP" : "none");
    if (sf_orient_from_matrix(path, "ImageOrientationPatient", m, info, err))
        return -1;
    if (!a->have_iop)
        info->file_axes[0] = '\0';
    sf_orient_origin(m, t, info);
    info->slope = a->slope;
    info->inter = a->inter;
    info->version = sr->n;
    info->attached = !is_dir;
    if (snprintf(info->data_path, sizeof info->data_path, "%s", path) >= (int)sizeof info->data_path)
        return sf_err_set(err, "%.200s...: path too long", path);
    return 0;
}

int sf_dicom_probe(const char *path, int is_dir, sf_volume_info *info, sf_err *err)
{
    series sr;
    if (is_dir) {
        if (scan_dir(path, &sr, err))
            return -1;
    } else {
        slice_hdr one;
        if (file_hdr(path, 1, &one, err))
            return -1;
        sr.s = malloc(sizeof one);
        if (!sr.s)
            return sf_err_set(err, "%s: out of memory", path);
        sr.s[0] = one;
        sr.n = 1;
    }
    int rc = series_info(path, is_dir, &sr, info, err);
    free(sr.s);
    return rc;
}

/* ------------------------------------------------------------------ pixels */

/* One slice's samples into dst (cols x rows floats): masked to BitsStored,
 * converted, rescaled. */
static int put_slice(const char *label, const slice_px *sp, const slice_hdr *h, const sf_volume_info *info,
                     float *dst, int z, sf_err *err)
{
    const unsigned char *px = sp->px;
    size_t n = (size_t)h->cols * (size_t)h->rows, ts = (size_t)h->bits / 8;
    int fd3[3] = {h->cols, h->rows, info->file_dims[2]};
    if (h->stored == h->bits) {
        if (sf_convert_raw(label, info->type, sp->big_endian, px, n, dst, fd3, (size_t)z * n, err))
            return -1;
    } else {
        const unsigned char *p = px;
        unsigned mask = (1u << h->stored) - 1, sign = 1u << (h->stored - 1);
        for (size_t i = 0; i < n; i++) {
            unsigned u;
            if (ts == 1) {
                u = p[i];
            } else {
                u = sp->big_endian ? (unsigned)p[2 * i] << 8 | p[2 * i + 1] : (unsigned)p[2 * i + 1] << 8 | p[2 * i];
            }
            u &= mask;
            dst[i] = h->is_signed && (u & sign) ? (float)((int)u - (int)(mask + 1)) : (float)u;
        }
    }
    if (h->slope != 1 || h->inter != 0)
        for (size_t i = 0; i < n; i++) {
            double y = h->slope * (double)dst[i] + h->inter;
            if (!(fabs(y) <= FLT_MAX))
                return sf_err_set(err, "%s: pixel %zu: %g rescaled by slope %g, intercept %g is outside float32",
                                  label, i, (double)dst[i], h->slope, h->inter);
            dst[i] = (float)y;
        }
    return 0;
}

int sf_dicom_load_stored(const sf_volume_info *info, sf_volume *v, long long *bytes_read, sf_err *err)
{
    memset(v, 0, sizeof *v);
    const char *path = info->data_path;
    series sr;
    int is_dir = !info->attached;
    if (is_dir) {
        if (scan_dir(path, &sr, err))
            return -1;
    } else {
        sr.s = calloc(1, sizeof *sr.s);
        if (!sr.s)
            return sf_err_set(err, "%s: out of memory", path);
        sr.n = 1;
        snprintf(sr.s[0].name, sizeof sr.s[0].name, "%s", "");
        struct stat st;
        sr.bytes = stat(path, &st) == 0 ? (long long)st.st_size : 0;
    }
    sf_volume_info now;
    int rc = 0;
    if (is_dir) {
        rc = series_info(path, 1, &sr, &now, err);
        if (!rc && (now.file_dims[0] != info->file_dims[0] || now.file_dims[1] != info->file_dims[1] ||
                    now.file_dims[2] != info->file_dims[2] || now.type != info->type))
            rc = sf_err_set(err, "%s: the series changed since it was probed", path);
    }
    if (!rc)
        rc = sf_volume_alloc(v, info->file_dims, path, err);
    size_t slice = (size_t)info->file_dims[0] * (size_t)info->file_dims[1];
    for (int z = 0; !rc && z < info->file_dims[2]; z++) {
        char p[8192];
        if (is_dir)
            snprintf(p, sizeof p, "%s/%s", path, sr.s[z].name);
        else
            snprintf(p, sizeof p, "%s", path);
        unsigned char *buf;
        size_t len;
        if ((rc = read_file(p, &buf, &len, err)))
            break;
        slice_hdr h;
        slice_px sp;
        if (open_checked(p, buf, len, &sp, !is_dir, &h, err)) {
            free(buf);
            rc = -1;
            break;
        }
        if (h.cols != info->file_dims[0] || h.rows != info->file_dims[1] || (!is_dir && info->file_dims[2] != 1))
            rc = sf_err_set(err, "%s: changed since the series was probed", p);
        if (!rc)
            rc = put_slice(p, &sp, &h, info, v->data + (size_t)z * slice, z, err);
        if (sp.d)
            sf_dcm_close(sp.d);
        free(buf);
    }
    if (bytes_read)
        *bytes_read = sr.bytes;
    free(sr.s);
    if (rc) {
        sf_volume_free(v);
        return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ in memory */

int sf_dicom_parse_mem(const char *name, const void *buf, size_t len, sf_volume_info *info, sf_err *err)
{
    series sr;
    slice_hdr one;
    if (open_checked(name, buf, len, NULL, 1, &one, err))
        return -1;
    sr.s = &one;
    sr.n = 1;
    sr.bytes = (long long)len;
    return series_info(name, 0, &sr, info, err);
}

int sf_dicom_decode_mem(const char *name, const void *buf, size_t len, const sf_volume_info *info, sf_volume *v,
                        sf_err *err)
{
    memset(v, 0, sizeof *v);
    slice_hdr h;
    slice_px sp;
    if (open_checked(name, buf, len, &sp, 1, &h, err))
        return -1;
    int rc = 0;
    if (h.cols != info->file_dims[0] || h.rows != info->file_dims[1] || info->file_dims[2] != 1)
        rc = sf_err_set(err, "%s: header and pixels disagree", name);
    if (!rc)
        rc = sf_volume_alloc(v, info->file_dims, name, err);
    if (!rc && (rc = put_slice(name, &sp, &h, info, v->data, 0, err)))
        sf_volume_free(v);
    if (sp.d)
        sf_dcm_close(sp.d);
    return rc ? -1 : 0;
}
