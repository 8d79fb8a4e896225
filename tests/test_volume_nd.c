/* test_volume_nd.c — the NIfTI and DICOM readers (volume/volume_nifti.c,
 * volume/volume_dicom*.c), their writers, reorientation to RAS, format by content,
 * and every class of bad input, on files and in memory.
 *
 * Expected orientations do not come from the code under test: NIfTI headers are
 * written byte by byte here with a hand-chosen sform or quaternion and the voxel each
 * output position must hold is worked out by hand; the reader's axis choice is
 * compared with nifticlib's own (nifti_dmat44_to_orientation) over random oblique
 * matrices; DICOM slices are written through GDCM with a hand-chosen orientation and
 * positions. Round trips through the writers then cover every type and many axis
 * orders. Each check that compares has a wrong variant that must be reported.
 */
#include <errno.h>
#include <math.h>
#include <nifti2_io.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "sf_check.h"
#include "sf_volume.h"
#include "volume_dicom_gdcm.h"

static char tmp[256];

static void pth(char *dst, size_t cap, const char *name) { snprintf(dst, cap, "%s/%s", tmp, name); }

static int write_file(const char *path, const void *a, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    int ok = fwrite(a, 1, n, f) == n;
    return fclose(f) == 0 && ok ? 0 : -1;
}

static unsigned char *read_all(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long sz = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc(sz > 0 ? (size_t)sz : 1);
    if (b && fread(b, 1, (size_t)sz, f) != (size_t)sz) {
        free(b);
        b = NULL;
    }
    fclose(f);
    *n = (size_t)sz;
    return b;
}

/* Replace the first occurrence of find (n bytes) in the file by repl (n bytes). */
static int patch(const char *path, const void *find, const void *repl, size_t n)
{
    size_t len;
    unsigned char *b = read_all(path, &len);
    int rc = -1;
    for (size_t i = 0; b && i + n <= len; i++)
        if (!memcmp(b + i, find, n)) {
            memcpy(b + i, repl, n);
            rc = write_file(path, b, len);
            break;
        }
    free(b);
    return rc;
}

static long differ(const sf_volume *a, const sf_volume *b)
{
    if (memcmp(a->dims, b->dims, sizeof a->dims))
        return -1;
    size_t n = (size_t)a->dims[0] * a->dims[1] * a->dims[2];
    long d = 0;
    for (size_t i = 0; i < n; i++)
        d += a->data[i] != b->data[i];
    return d;
}

/* A small volume with a value per voxel that tells every voxel apart. */
static void make_vol(sf_volume *v, int nx, int ny, int nz, double sx, double sy, double sz, int signed_vals)
{
    memset(v, 0, sizeof *v);
    v->dims[0] = nx, v->dims[1] = ny, v->dims[2] = nz;
    v->spacing[0] = sx, v->spacing[1] = sy, v->spacing[2] = sz;
    size_t n = (size_t)nx * ny * nz;
    v->data = malloc(n * sizeof *v->data);
    for (size_t i = 0; i < n; i++)
        v->data[i] = (float)((long)(i * 7 % n) - (signed_vals ? (long)n / 2 : 0));
    snprintf(v->name, sizeof v->name, "generated");
    v->vmin = v->data[0], v->vmax = v->data[0];
    for (size_t i = 0; i < n; i++) {
        v->vmin = v->data[i] < v->vmin ? v->data[i] : v->vmin;
        v->vmax = v->data[i] > v->vmax ? v->data[i] : v->vmax;
    }
}

/* ------------------------------------------------------------------ hand-made NIfTI */

/* A NIfTI-1 header of a 4x3x2 uint8 image; the caller sets the orientation. */
static void n1_header(nifti_1_header *h)
{
    memset(h, 0, sizeof *h);
    h->sizeof_hdr = 348;
    h->dim[0] = 3, h->dim[1] = 4, h->dim[2] = 3, h->dim[3] = 2;
    for (int i = 4; i < 8; i++)
        h->dim[i] = 1;
    h->datatype = DT_UINT8;
    h->bitpix = 8;
    h->pixdim[0] = 1, h->pixdim[1] = 1, h->pixdim[2] = 3, h->pixdim[3] = 2;
    h->vox_offset = 352;
    memcpy(h->magic, "n+1", 4);
}

static int n1_write(const char *path, const nifti_1_header *h, const unsigned char *vox, size_t n, size_t extra)
{
    size_t len = 352 + n + extra;
    unsigned char *b = calloc(1, len);
    memcpy(b, h, sizeof *h);
    memcpy(b + 352, vox, n);
    int rc = write_file(path, b, len);
    free(b);
    return rc;
}

static void test_nifti_hand(void)
{
    unsigned char vox[24];
    for (int i = 0; i < 24; i++)
        vox[i] = (unsigned char)(i + 1); /* file voxel (i,j,k) = 1 + i + 4j + 12k */
    char p[512];
    sf_err e = {""};

    /* sform: file i -> +A (1 mm), j -> +S (3 mm), k -> -R = L (2 mm). */
    nifti_1_header h;
    n1_header(&h);
    h.sform_code = 1;
    float sx[4] = {0, 0, -2, 10}, sy[4] = {1, 0, 0, -4}, sz[4] = {0, 3, 0, 7};
    memcpy(h.srow_x, sx, sizeof sx), memcpy(h.srow_y, sy, sizeof sy), memcpy(h.srow_z, sz, sizeof sz);
    pth(p, sizeof p, "hand_sform.nii");
    n1_write(p, &h, vox, 24, 0);
    sf_volume v;
    sf_volume_info info;
    int rc = sf_volume_probe(p, &info, &e) || sf_volume_load(p, &v, &e);
    /* Volume x is the file's k reversed, y its i, z its j: dims (2,4,3), spacing (2,1,3);
     * volume (x,y,z) holds file (i=y, j=z, k=1-x). */
    long bad = rc ? -1 : 0, wrong = 0;
    if (!rc) {
        for (int z = 0; z < 3; z++)
            for (int y = 0; y < 4; y++)
                for (int x = 0; x < 2; x++) {
                    float want = (float)(1 + y + 4 * z + 12 * (1 - x));
                    bad += sf_volume_at(&v, x, y, z) != want;
                    wrong += sf_volume_at(&v, x, y, z) != (float)(1 + y + 4 * z + 12 * x); /* k not reversed */
                }
        bad += v.dims[0] != 2 || v.dims[1] != 4 || v.dims[2] != 3 || v.spacing[0] != 2 || v.spacing[1] != 1 ||
               v.spacing[2] != 3;
    }
    check(bad == 0 && !strcmp(info.file_axes, "ASL") && !strcmp(info.xform, "sform"), "nifti_sform_by_hand",
          "sform i->A 1mm, j->S 3mm, k->L 2mm: dims %d %d %d spacing %g %g %g, axes %s from %s, %ld voxels "
          "misplaced %s", rc ? 0 : v.dims[0], rc ? 0 : v.dims[1], rc ? 0 : v.dims[2], rc ? 0 : v.spacing[0],
          rc ? 0 : v.spacing[1], rc ? 0 : v.spacing[2], info.file_axes, info.xform, bad, e.msg);
    check(wrong > 0, "nifti_sform_by_hand_wrong_variant", "the same voxels with k not reversed: %ld differ",
          wrong);
    /* World position of the volume's voxel 0 (file voxel (0,0,1)): sform * (0,0,1). */
    check(!rc && fabs(info.origin[0] - 8) < 1e-9 && fabs(info.origin[1] + 4) < 1e-9 && fabs(info.origin[2] - 7) < 1e-9,
          "nifti_origin", "origin %g %g %g (want 8 -4 7)", info.origin[0], info.origin[1], info.origin[2]);
    if (!rc)
        sf_volume_free(&v);

    /* qform only: quaternion (0,0,1) = 180 degrees about z: i -> L, j -> P, k -> S. */
    n1_header(&h);
    h.qform_code = 1;
    h.quatern_d = 1;
    pth(p, sizeof p, "hand_qform.nii");
    n1_write(p, &h, vox, 24, 0);
    rc = sf_volume_probe(p, &info, &e) || sf_volume_load(p, &v, &e);
    bad = rc ? -1 : 0;
    if (!rc) {
        for (int z = 0; z < 2; z++)
            for (int y = 0; y < 3; y++)
                for (int x = 0; x < 4; x++)
                    bad += sf_volume_at(&v, x, y, z) != (float)(1 + (3 - x) + 4 * (2 - y) + 12 * z);
        sf_volume_free(&v);
    }
    check(bad == 0 && !strcmp(info.file_axes, "LPS") && !strcmp(info.xform, "qform"), "nifti_qform_by_hand",
          "quaternion (0,0,1): axes %s from %s, %ld voxels misplaced %s", info.file_axes, info.xform, bad, e.msg);
    /* qfac -1 (pixdim[0]) reverses k as well. */
    h.pixdim[0] = -1;
    n1_write(p, &h, vox, 24, 0);
    rc = sf_volume_probe(p, &info, &e);
    check(!rc && !strcmp(info.file_axes, "LPI"), "nifti_qfac", "qfac -1: axes %s %s", info.file_axes, e.msg);

    /* Neither: the stored order, as is ("Method 1"). */
    n1_header(&h);
    n1_write(p, &h, vox, 24, 0);
    rc = sf_volume_probe(p, &info, &e);
    check(!rc && !info.file_axes[0] && !strcmp(info.xform, "none") && info.perm[0] == 0 && !info.flip[0] &&
              info.spacing[1] == 3,
          "nifti_no_xform", "qform_code = sform_code = 0: axes '%s', from %s, stored order, pixdim spacing %s",
          info.file_axes, info.xform, e.msg);

    /* Big-endian file: the same header and voxels byte-swapped. */
    n1_header(&h);
    h.datatype = DT_INT16, h.bitpix = 16;
    h.scl_slope = 2, h.scl_inter = -5;
    nifti_1_header hs = h;
    nifti_swap_as_nifti1(&hs);
    unsigned char be[48];
    for (int i = 0; i < 24; i++)
        be[2 * i] = (unsigned char)((i - 12) >> 8 & 0xff), be[2 * i + 1] = (unsigned char)((i - 12) & 0xff);
    pth(p, sizeof p, "hand_be.nii");
    n1_write(p, &hs, be, 48, 0);
    rc = sf_volume_load(p, &v, &e);
    bad = rc ? -1 : 0;
    if (!rc) {
        for (int i = 0; i < 24; i++)
            bad += v.data[i] != (float)(2 * (i - 12) - 5);
        sf_volume_free(&v);
    }
    check(bad == 0, "nifti_big_endian_scaled", "a big-endian int16 NIfTI-1 with scl_slope 2, scl_inter -5: %ld "
          "values wrong %s", bad, e.msg);
}

/* Our axis choice against nifticlib's over random rotations up to 30 degrees off. */
static void test_nifti_vs_nifticlib(void)
{
    srand(7);
    int agree = 0, n = 2000;
    for (int t = 0; t < n; t++) {
        /* A random signed permutation, then a rotation of up to 30 degrees about a random axis. */
        static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
        const int *pm = perms[rand() % 6];
        double base[3][3] = {{0}}, ax[3], m[3][3];
        for (int c = 0; c < 3; c++)
            base[pm[c]][c] = rand() & 1 ? 1 : -1;
        double l = 0;
        for (int a = 0; a < 3; a++)
            ax[a] = rand() / (double)RAND_MAX - 0.5, l += ax[a] * ax[a];
        l = sqrt(l);
        double th = (rand() / (double)RAND_MAX) * 30 * M_PI / 180, cs = cos(th), sn = sin(th);
        double r[3][3];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                r[i][j] = (i == j ? cs : 0) + (1 - cs) * ax[i] / l * ax[j] / l;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                int k = 3 - i - j;
                if (i != j)
                    r[i][j] += ((i + 1) % 3 == j ? -1 : 1) * sn * ax[k] / l;
            }
        nifti_dmat44 q;
        memset(&q, 0, sizeof q);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) {
                m[i][j] = 0;
                for (int k = 0; k < 3; k++)
                    m[i][j] += r[i][k] * base[k][j];
                q.m[i][j] = m[i][j] * (1 + j); /* spacing 1, 2, 3 */
            }
        q.m[3][3] = 1;
        int oi, oj, ok;
        nifti_dmat44_to_orientation(q, &oi, &oj, &ok);
        /* nifticlib's codes: 1 L2R (+i toward R), 2 R2L (toward L), 3 P2A, 4 A2P, 5 I2S, 6 S2I. */
        static const char letter[] = "?RLAPSI";
        char theirs[4] = {letter[oi], letter[oj], letter[ok], 0};
        /* Ours, through a header written with that sform. */
        nifti_1_header h;
        n1_header(&h);
        h.sform_code = 1;
        for (int c = 0; c < 4; c++) {
            h.srow_x[c] = c < 3 ? (float)q.m[0][c] : 0;
            h.srow_y[c] = c < 3 ? (float)q.m[1][c] : 0;
            h.srow_z[c] = c < 3 ? (float)q.m[2][c] : 0;
        }
        sf_volume_info info;
        sf_err e;
        if (sf_volume_parse_header(SF_VOL_NIFTI, "rot.nii", &h, sizeof h, &info, &e) == 0 &&
            !strcmp(info.file_axes, theirs))
            agree++;
    }
    check(agree == n, "nifti_axes_vs_nifticlib", "%d of %d random oblique sforms (up to 30 degrees): our axis "
          "letters equal nifti_dmat44_to_orientation's", agree, n);
}

/* ------------------------------------------------------------------ writers round trip */

static void test_roundtrip(void)
{
    static const char *const axes[] = {"RAS", "LPS", "LPI", "PIR", "SAL", "IRP", "ALS", "RSP"};
    static const sf_voxel_type types[] = {SF_VOX_U8, SF_VOX_U16, SF_VOX_I16, SF_VOX_F32};
    int n = 0, bad = 0;
    char msg[600] = "";
    for (int t = 0; t < 4; t++) {
        sf_volume v;
        make_vol(&v, 5, 4, 3, 0.5, 2, 1.25, types[t] == SF_VOX_I16 || types[t] == SF_VOX_F32);
        for (int a = 0; a < 8; a++)
            for (int ver = 1; ver <= 2; ver++)
                for (int gz = 0; gz < 2; gz++) {
                    sf_write_opts o;
                    sf_write_opts_default(&o);
                    o.type = types[t], o.axes = axes[a], o.nifti_version = ver;
                    o.inter = types[t] == SF_VOX_U16 ? -7 : 0;
                    o.sform_only = a % 2;
                    char p[512], name[64];
                    snprintf(name, sizeof name, "rt_%d_%s_%d.nii%s", t, axes[a], ver, gz ? ".gz" : "");
                    pth(p, sizeof p, name);
                    sf_volume r;
                    sf_err e = {""};
                    n++;
                    if (sf_volume_write_nifti(p, &v, &o, &e) || sf_volume_load(p, &r, &e)) {
                        bad++, snprintf(msg, sizeof msg, "%s", e.msg);
                        continue;
                    }
                    if (differ(&v, &r) || memcmp(v.spacing, r.spacing, sizeof v.spacing))
                        bad++, snprintf(msg, sizeof msg, "%s: voxels or spacing differ", name);
                    sf_volume_free(&r);
                }
        /* DICOM (integer types), three axis orders each. */
        for (int a = 0; t < 3 && a < 3; a++) {
            sf_write_opts o;
            sf_write_opts_default(&o);
            o.type = types[t], o.axes = axes[(a * 3 + t) % 8], o.inter = types[t] == SF_VOX_U8 ? 0 : -1024;
            if (types[t] == SF_VOX_U16)
                o.inter = -v.vmin;
            char p[512], name[64];
            snprintf(name, sizeof name, "rtd_%d_%s", t, o.axes);
            pth(p, sizeof p, name);
            sf_volume r;
            sf_err e = {""};
            n++;
            if (sf_volume_write_dicom(p, &v, &o, &e) || sf_volume_load(p, &r, &e)) {
                bad++, snprintf(msg, sizeof msg, "%s", e.msg);
                continue;
            }
            if (differ(&v, &r) || memcmp(v.spacing, r.spacing, sizeof v.spacing))
                bad++, snprintf(msg, sizeof msg, "%s: voxels or spacing differ", name);
            sf_volume_free(&r);
        }
        sf_volume_free(&v);
    }
    check(bad == 0, "volume_nd_roundtrip", "%d files (NIfTI-1/-2, .nii/.nii.gz, qform+sform or sform only, 8 axis "
          "orders, 4 types, an intercept; DICOM series of 3 types in 3 axis orders) read back voxel and spacing "
          "exact; %d failed %s", n, bad, msg);

    /* Wrong variant: the stored data of an LPS file read without its orientation. */
    sf_volume v, r;
    make_vol(&v, 5, 4, 3, 1, 1, 1, 0);
    sf_write_opts o;
    sf_write_opts_default(&o);
    o.type = SF_VOX_U8, o.axes = "LPS", o.sform_only = 1;
    char p[512];
    pth(p, sizeof p, "wrong.nii");
    sf_err e = {""};
    int rc = sf_volume_write_nifti(p, &v, &o, &e);
    /* sform_code 0 and qform_code 0 now: the stored order, not reoriented. */
    short zero = 0;
    short one = 1;
    nifti_1_header h;
    size_t len;
    unsigned char *b = read_all(p, &len);
    memcpy(&h, b, sizeof h);
    h.sform_code = zero;
    (void)one;
    memcpy(b, &h, sizeof h);
    write_file(p, b, len);
    free(b);
    long d = -1;
    if (!rc && !sf_volume_load(p, &r, &e)) {
        d = differ(&v, &r);
        sf_volume_free(&r);
    }
    check(d > 0, "volume_nd_roundtrip_wrong_variant", "the LPS file with its sform code cleared: %ld voxels differ",
          d);
    sf_volume_free(&v);
}

/* ------------------------------------------------------------------ DICOM by hand */

static int write_slice(const char *dir, const char *name, int cols, int rows, const uint16_t *px, const double ipp[3],
                       const double iop[6], double ps0, double ps1, double slope, double inter, const char *series)
{
    char p[600], msg[256];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    sf_dcm_slice_out s;
    memset(&s, 0, sizeof s);
    s.cols = cols, s.rows = rows, s.bits = 16, s.px = px;
    memcpy(s.ipp, ipp, sizeof s.ipp);
    memcpy(s.iop, iop, sizeof s.iop);
    s.pixel_spacing[0] = ps0, s.pixel_spacing[1] = ps1, s.thickness = 1, s.slope = slope, s.inter = inter;
    s.instance = 1, s.study_uid = "1.2.3", s.series_uid = series, s.frame_uid = "1.2.3.4";
    return sf_dcm_write_slice(p, &s, msg, sizeof msg);
}

static void test_dicom_hand(void)
{
    /* A coronal series: rows run toward the patient's left (LPS +x), columns toward
     * inferior (-z); the normal row x column points posterior (+y). 3 columns, 2 rows,
     * 4 slices 2.5 mm apart, written in reverse name order, each with its own
     * intercept. File voxel (i,j,k) stores 1 + i + 3j + 6k; the value is that + 100k. */
    char dir[512];
    pth(dir, sizeof dir, "coronal");
    mkdir(dir, 0777);
    const double iop[6] = {1, 0, 0, 0, 0, -1};
    int ok = 1;
    for (int k = 0; k < 4; k++) {
        uint16_t px[6];
        for (int i = 0; i < 6; i++)
            px[i] = (uint16_t)(1 + i + 6 * k);
        double ipp[3] = {-10, 5 + 2.5 * k, 30};
        char name[32];
        snprintf(name, sizeof name, "im%d.dcm", 9 - k);
        ok &= write_slice(dir, name, 3, 2, px, ipp, iop, 0.75, 0.5, 1, 100.0 * k, "1.2.3.5") == 0;
    }
    sf_volume v;
    sf_volume_info info;
    sf_err e = {""};
    int rc = !ok || sf_volume_probe(dir, &info, &e) || sf_volume_load(dir, &v, &e);
    /* RAS volume: x = file i reversed (L -> R), y = file k reversed (P -> A),
     * z = file j reversed (I -> S); spacing (0.5, 2.5, 0.75). */
    long bad = rc ? -1 : 0, wrong = 0;
    if (!rc) {
        for (int z = 0; z < 2; z++)
            for (int y = 0; y < 4; y++)
                for (int x = 0; x < 3; x++) {
                    int i = 2 - x, j = 1 - z, k = 3 - y;
                    bad += sf_volume_at(&v, x, y, z) != (float)(1 + i + 3 * j + 6 * k + 100 * k);
                    wrong += sf_volume_at(&v, x, y, z) != (float)(1 + i + 3 * j + 6 * k + 100 * (3 - k));
                }
        bad += v.dims[0] != 3 || v.dims[1] != 4 || v.dims[2] != 2 || v.spacing[0] != 0.5 || v.spacing[1] != 2.5 ||
               v.spacing[2] != 0.75;
        sf_volume_free(&v);
    }
    check(bad == 0 && !strcmp(info.file_axes, "LIP") && info.version == 4, "dicom_by_hand",
          "coronal series, files named against the slice order, an intercept per slice: axes %s, %d slices, %ld "
          "voxels wrong %s", info.file_axes, info.version, bad, e.msg);
    check(wrong > 0, "dicom_by_hand_wrong_variant", "the intercepts applied in file-name order: %ld differ", wrong);
    /* Origin: RAS position of volume voxel 0 = file (2, 1, 3): LPS (-10+2*0.5, 5+3*2.5, 30-0.75) -> RAS. */
    check(!rc && fabs(info.origin[0] - 9) < 1e-9 && fabs(info.origin[1] + 12.5) < 1e-9 &&
              fabs(info.origin[2] - 29.25) < 1e-9,
          "dicom_origin", "origin %g %g %g (want 9 -12.5 29.25)", info.origin[0], info.origin[1], info.origin[2]);

    /* A box of the reoriented series equals the crop of the full load. */
    if (!rc && !sf_volume_load(dir, &v, &e)) {
        int lo[3] = {1, 1, 0}, hi[3] = {3, 3, 1};
        sf_volume b;
        long long br;
        long d = -1;
        if (!sf_volume_load_box(dir, lo, hi, &b, &br, &e)) {
            d = 0;
            for (int z = 0; z < 1; z++)
                for (int y = 0; y < 2; y++)
                    for (int x = 0; x < 2; x++)
                        d += sf_volume_at(&b, x, y, z) != sf_volume_at(&v, x + 1, y + 1, z);
            sf_volume_free(&b);
        }
        check(d == 0, "dicom_box", "box [1,3)x[1,3)x[0,1) of the series: %ld voxels differ from the full load %s", d,
              e.msg);
        sf_volume_free(&v);
    }
}

/* A NIfTI box of a permuted, reversed file equals the crop of the full load. */
static void test_nifti_box(void)
{
    sf_volume v, full, b;
    make_vol(&v, 6, 5, 4, 1, 1, 1, 0);
    sf_write_opts o;
    sf_write_opts_default(&o);
    o.type = SF_VOX_U8, o.axes = "PIL";
    sf_err e = {""};
    long d[2] = {-1, -1};
    for (int gz = 0; gz < 2; gz++) {
        char p[512];
        pth(p, sizeof p, gz ? "box.nii.gz" : "box.nii");
        int lo[3] = {1, 2, 0}, hi[3] = {5, 4, 3};
        long long br;
        if (sf_volume_write_nifti(p, &v, &o, &e) || sf_volume_load(p, &full, &e))
            continue;
        if (!sf_volume_load_box(p, lo, hi, &b, &br, &e)) {
            d[gz] = 0;
            for (int z = 0; z < 3; z++)
                for (int y = 0; y < 2; y++)
                    for (int x = 0; x < 4; x++)
                        d[gz] += sf_volume_at(&b, x, y, z) != sf_volume_at(&full, x + 1, y + 2, z);
            d[gz] += b.lo[0] != 1 || b.lo[1] != 2 || b.dims[0] != 4;
            sf_volume_free(&b);
        }
        sf_volume_free(&full);
    }
    check(d[0] == 0 && d[1] == 0, "nifti_box", "box [1,5)x[2,4)x[0,3) of a PIL-stored file, raw and gzip: %ld, %ld "
          "voxels differ from the full load %s", d[0], d[1], e.msg);
    sf_volume_free(&v);
}

/* ------------------------------------------------------------------ memory, content, extension */

static void test_memory_and_sniff(void)
{
    sf_volume v;
    make_vol(&v, 4, 3, 2, 1, 1, 1, 0);
    sf_write_opts o;
    sf_write_opts_default(&o);
    o.type = SF_VOX_U8, o.axes = "LPI";
    char p[512], q[600], d[512];
    pth(p, sizeof p, "m.nii.gz");
    pth(d, sizeof d, "mdcm");
    sf_err e = {""};
    sf_volume_write_nifti(p, &v, &o, &e);
    sf_volume_write_dicom(d, &v, &o, &e);
    size_t len;
    unsigned char *b = read_all(p, &len);
    sf_volume m;
    long dm = -1;
    if (b && !sf_volume_decode("m.nii.gz", b, len, &m, &e)) {
        dm = differ(&v, &m);
        sf_volume_free(&m);
    }
    free(b);
    snprintf(q, sizeof q, "%s/slice_0001.dcm", d);
    b = read_all(q, &len);
    long dd = -1;
    sf_volume one;
    if (b && !sf_volume_decode("slice.dcm", b, len, &m, &e) && !sf_volume_load(q, &one, &e)) {
        dd = differ(&one, &m);
        sf_volume_free(&m);
        sf_volume_free(&one);
    }
    free(b);
    check(dm == 0 && dd == 0, "volume_nd_memory", "a .nii.gz decoded from memory equals the volume (%ld differ); "
          "one DICOM slice from memory equals the file read (%ld) %s", dm, dd, e.msg);

    /* Content decides where the name is silent; a name that lies fails. */
    struct {
        const char *src, *name;
        int ok;
        const char *msg;
    } cases[] = {
        {"m.nii.gz", "noext", 1, NULL},          {"m.nii.gz", "gz.gz", 1, NULL},
        {"m.nii.gz", "plain_named.nii", 1, NULL}, {"m.nii.gz", "lies.nrrd", 0, "the extension says NRRD but the content is NIfTI"},
        {"nrrd", "lies.nii", 0, "the extension says NIfTI but the content is NRRD"},
        {"nrrd", "x.dat", 1, NULL},
        {"mdcm/slice_0000.dcm", "slice_noext", 1, NULL},
        {"mdcm/slice_0000.dcm", "slice.vtk", 0, "the extension says VTK legacy but the content is DICOM"},
    };
    int bad = 0;
    char why[700] = "";
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char src[512], dst[512];
        pth(dst, sizeof dst, cases[i].name);
        if (!strcmp(cases[i].src, "nrrd")) {
            const char t[] = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 1 1\nencoding: raw\n\nab";
            write_file(dst, t, sizeof t - 1);
        } else {
            pth(src, sizeof src, cases[i].src);
            b = read_all(src, &len);
            write_file(dst, b, len);
            free(b);
        }
        sf_err e2 = {""};
        int rc = sf_volume_load(dst, &m, &e2);
        if (!rc)
            sf_volume_free(&m);
        int good = cases[i].ok ? rc == 0 : rc == -1 && strstr(e2.msg, cases[i].msg) && strstr(e2.msg, cases[i].name);
        if (!good) {
            bad++;
            snprintf(why, sizeof why, "%s: %s", cases[i].name, e2.msg);
        } else if (!cases[i].ok) {
            printf("     lying extension %-14s -> %s\n", cases[i].name, e2.msg);
        }
    }
    check(bad == 0, "volume_format_by_content", "%zu files: no or an unknown extension read by content, a NIfTI "
          ".nii that is gzip read, a lying extension refused naming both formats; %d wrong %s",
          sizeof cases / sizeof cases[0], bad, why);
    sf_volume_free(&v);
}

/* ------------------------------------------------------------------ bad inputs */

typedef struct bad_case {
    const char *what, *file, *expect;
} bad_case;

static int bad_count, bad_fail, quiet;

static void expect_bad(const bad_case *c)
{
    char p[512];
    pth(p, sizeof p, c->file);
    sf_volume v;
    sf_err e = {""};
    int rc = sf_volume_load(p, &v, &e);
    if (rc == 0)
        sf_volume_free(&v);
    /* the same bytes from memory, for a file */
    int mem_ok = 1;
    struct stat st;
    if (stat(p, &st) == 0 && S_ISREG(st.st_mode)) {
        size_t len;
        unsigned char *b = read_all(p, &len);
        sf_err me = {""};
        sf_volume m;
        int mrc = sf_volume_decode(c->file, b, len, &m, &me);
        if (mrc == 0)
            sf_volume_free(&m);
        mem_ok = mrc == -1 && strstr(me.msg, c->file) && !strchr(me.msg, '\n');
        free(b);
    }
    bad_count++;
    int ok = rc == -1 && strstr(e.msg, c->expect) && strstr(e.msg, c->file) && !strchr(e.msg, '\n') && mem_ok;
    if (!ok) {
        bad_fail++;
        if (!quiet)
            printf("FAIL volume_nd_bad: %s: rc %d, memory %s, message '%s' (expected '%s')\n", c->what, rc,
               mem_ok ? "ok" : "wrong", e.msg, c->expect);
    } else if (!quiet) {
        printf("     bad input %-44s -> %s\n", c->what, e.msg);
    }
}

static void n1_bad(const char *file, void (*edit)(nifti_1_header *), size_t vox_bytes, size_t extra)
{
    nifti_1_header h;
    n1_header(&h);
    edit(&h);
    unsigned char vox[64] = {0};
    char p[512];
    pth(p, sizeof p, file);
    n1_write(p, &h, vox, vox_bytes, extra);
}

static void e_none(nifti_1_header *h) { (void)h; }
static void e_dim0(nifti_1_header *h) { h->dim[0] = 0; }
static void e_dim2(nifti_1_header *h) { h->dim[2] = 0; }
static void e_4d(nifti_1_header *h) { h->dim[0] = 4, h->dim[4] = 3; }
static void e_dt(nifti_1_header *h) { h->datatype = 3; }
static void e_f64(nifti_1_header *h) { h->datatype = DT_FLOAT64, h->bitpix = 64; }
static void e_bitpix(nifti_1_header *h) { h->bitpix = 16; }
static void e_nanpix(nifti_1_header *h) { h->pixdim[2] = NAN; }
static void e_zeropix(nifti_1_header *h) { h->pixdim[1] = 0; }
static void e_voxoff(nifti_1_header *h) { h->vox_offset = 200; }
static void e_nanq(nifti_1_header *h) { h->qform_code = 1, h->quatern_c = NAN; }
static void e_sing(nifti_1_header *h)
{
    h->sform_code = 1;
    float r[4] = {1, 1, 0, 0};
    memcpy(h->srow_x, r, sizeof r), memcpy(h->srow_y, r, sizeof r);
    float z[4] = {0, 0, 1, 0};
    memcpy(h->srow_z, z, sizeof z);
}
static void e_nanslope(nifti_1_header *h) { h->scl_slope = NAN; }
static void e_twofile(nifti_1_header *h) { memcpy(h->magic, "ni1", 4); }
static void e_analyze(nifti_1_header *h) { memset(h->magic, 0, 4); }
static void e_huge(nifti_1_header *h) { h->dim[1] = h->dim[2] = h->dim[3] = 30000; }
static void e_code(nifti_1_header *h) { h->sform_code = 99; }

/* NIfTI: header fields (4x3x2 uint8 = 24 voxel bytes), a header cut at 100 bytes,
 * a gzip stream of v (written with o) cut short, corrupt gzip. */
static void bad_nifti(const sf_volume *v, const sf_write_opts *o)
{
    n1_bad("trunc.nii", e_none, 23, 0);
    n1_bad("long.nii", e_none, 24, 5);
    n1_bad("dim0.nii", e_dim0, 24, 0);
    n1_bad("dim2.nii", e_dim2, 24, 0);
    n1_bad("fourd.nii", e_4d, 24, 0);
    n1_bad("dt.nii", e_dt, 24, 0);
    n1_bad("f64.nii", e_f64, 24, 0);
    n1_bad("bitpix.nii", e_bitpix, 24, 0);
    n1_bad("nanpix.nii", e_nanpix, 24, 0);
    n1_bad("zeropix.nii", e_zeropix, 24, 0);
    n1_bad("voxoff.nii", e_voxoff, 24, 0);
    n1_bad("nanq.nii", e_nanq, 24, 0);
    n1_bad("sing.nii", e_sing, 24, 0);
    n1_bad("nanslope.nii", e_nanslope, 24, 0);
    n1_bad("twofile.nii", e_twofile, 24, 0);
    n1_bad("analyze.nii", e_analyze, 24, 0);
    n1_bad("huge.nii", e_huge, 24, 0);
    n1_bad("code.nii", e_code, 24, 0);
    char p[512];
    /* a header cut at 100 bytes; a gzip stream cut short; corrupt gzip */
    nifti_1_header h;
    n1_header(&h);
    pth(p, sizeof p, "short.nii");
    write_file(p, &h, 100);
    sf_err e;
    pth(p, sizeof p, "cut.nii.gz");
    sf_volume_write_nifti(p, v, o, &e);
    size_t len;
    unsigned char *b = read_all(p, &len);
    write_file(p, b, len - 12);
    if (len > 40)
        b[len / 2] ^= 0xff, b[len / 2 + 1] ^= 0x5a;
    pth(p, sizeof p, "corrupt.nii.gz");
    write_file(p, b, len);
    free(b);
    const bad_case nb[] = {
        {"NIfTI: truncated voxel data", "trunc.nii", "truncated data"},
        {"NIfTI: bytes after the voxels", "long.nii", "header and data size disagree"},
        {"NIfTI: header cut at 100 bytes", "short.nii", "shorter than the 348-byte NIfTI-1 header"},
        {"NIfTI: gzip stream cut short", "cut.nii.gz", "truncated data"},
        {"NIfTI: corrupt gzip data", "corrupt.nii.gz", "corrupt compressed data"},
        {"NIfTI: dim[0] 0", "dim0.nii", "dim[0] is 0"},
        {"NIfTI: a dimension of 0", "dim2.nii", "dim[2] is 0"},
        {"NIfTI: 4-D, 3 volumes", "fourd.nii", "is not supported (one 3-D volume only)"},
        {"NIfTI: unknown datatype", "dt.nii", "unknown datatype 3"},
        {"NIfTI: FLOAT64", "f64.nii", "datatype FLOAT64 (64) is not supported"},
        {"NIfTI: bitpix disagrees with datatype", "bitpix.nii", "bitpix 16 disagrees with datatype UINT8"},
        {"NIfTI: NaN pixdim", "nanpix.nii", "pixdim[2] is nan, not a finite number"},
        {"NIfTI: zero pixdim", "zeropix.nii", "pixdim[1] is 0: spacing must be finite and > 0"},
        {"NIfTI: vox_offset inside the header", "voxoff.nii", "vox_offset 200 is not a byte offset after"},
        {"NIfTI: NaN quaternion", "nanq.nii", "qform: quatern_c is nan"},
        {"NIfTI: singular sform", "sing.nii", "sform is singular"},
        {"NIfTI: NaN scl_slope", "nanslope.nii", "scl_slope nan"},
        {"NIfTI: two-file header", "twofile.nii", "a two-file NIfTI-1 header (.hdr + .img) is not supported"},
        {"NIfTI: Analyze 7.5 (no magic)", "analyze.nii", "not a NIfTI-1 file"},
        {"NIfTI: 30000^3 voxels over 24 bytes", "huge.nii", "too large"},
        {"NIfTI: unknown sform_code", "code.nii", "codes are 0..5"},
    };
    for (size_t i = 0; i < sizeof nb / sizeof nb[0]; i++)
        expect_bad(&nb[i]);
}

/* DICOM series that are not one even stack (from v and a 4-slice volume, written
 * with o): an empty directory, one without DICOM, two series, a missing slice, two
 * slices at one position, different sizes, a gantry tilt. */
static void bad_dicom_series(const sf_volume *v, const sf_write_opts *o)
{
    char d[512], p[512];
    sf_err e;
    pth(d, sizeof d, "empty");
    mkdir(d, 0777);
    pth(d, sizeof d, "nodicom");
    mkdir(d, 0777);
    pth(p, sizeof p, "nodicom/readme.txt");
    write_file(p, "hello", 5);
    pth(d, sizeof d, "mixed");
    sf_volume_write_dicom(d, v, o, &e);
    char src[512], dst[512];
    pth(d, sizeof d, "mixed2");
    sf_volume_write_dicom(d, v, o, &e);
    pth(src, sizeof src, "mixed2/slice_0000.dcm");
    pth(dst, sizeof dst, "mixed/other_0000.dcm");
    rename(src, dst);
    /* a missing slice: slices 0, 2, 3 of a 4-slice series */
    sf_volume v3;
    make_vol(&v3, 4, 3, 4, 1, 1, 1, 0);
    pth(d, sizeof d, "gap");
    sf_volume_write_dicom(d, &v3, o, &e);
    pth(p, sizeof p, "gap/slice_0001.dcm");
    unlink(p);
    /* two slices at one position: a copy of slice 0 under another name */
    pth(d, sizeof d, "dup");
    sf_volume_write_dicom(d, v, o, &e);
    pth(src, sizeof src, "dup/slice_0000.dcm");
    pth(dst, sizeof dst, "dup/slice_0000b.dcm");
    size_t len;
    unsigned char *b = read_all(src, &len);
    write_file(dst, b, len);
    free(b);
    /* slices of different sizes, one series */
    uint16_t px[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
    const double ax[6] = {1, 0, 0, 0, 1, 0};
    double ip0[3] = {0, 0, 0}, ip1[3] = {0, 0.5, 1}, ip2[3] = {0, 1, 2}, ipz[3] = {0, 0, 1};
    pth(d, sizeof d, "sizes");
    mkdir(d, 0777);
    write_slice(d, "a.dcm", 4, 3, px, ip0, ax, 1, 1, 1, 0, "1.8");
    write_slice(d, "b.dcm", 3, 4, px, ipz, ax, 1, 1, 1, 0, "1.8");
    /* gantry tilt: the second slice shifted in-plane */
    pth(d, sizeof d, "tilt");
    mkdir(d, 0777);
    write_slice(d, "a.dcm", 4, 3, px, ip0, ax, 1, 1, 1, 0, "1.9");
    write_slice(d, "b.dcm", 4, 3, px, ip1, ax, 1, 1, 1, 0, "1.9");
    write_slice(d, "c.dcm", 4, 3, px, ip2, ax, 1, 1, 1, 0, "1.9");
    sf_volume_free(&v3);
}

/* Tag-level damage to single files of a good series of v (written with o), and
 * truncated pixel data. */
static void bad_dicom_tags(const sf_volume *v, const sf_write_opts *o)
{
    char d[512], src[512], dst[512];
    sf_err e;
    size_t len;
    unsigned char *b;
    pth(d, sizeof d, "good");
    sf_volume_write_dicom(d, v, o, &e);
    struct {
        const char *name;
        const char *find, *repl;
        size_t n;
    } dmg[] = {
        {"nanspacing.dcm", "\x28\x00\x30\x00" "DS\x04\x00" "1\\1 ", "\x28\x00\x30\x00" "DS\x04\x00" "n\\1 ", 12},
        {"nospacing.dcm", "\x28\x00\x30\x00" "DS", "\x28\x00\x31\x00" "DS", 6},
        {"rgb.dcm", "\x28\x00\x02\x00" "US\x02\x00\x01\x00", "\x28\x00\x02\x00" "US\x02\x00\x03\x00", 10},
        {"bits32.dcm", "\x28\x00\x00\x01" "US\x02\x00\x10\x00", "\x28\x00\x00\x01" "US\x02\x00\x20\x00", 10},
        {"huge_elem.dcm", "\x10\x00\x10\x00" "PN\x00\x00", "\x10\x00\x10\x00" "UT\x00\x00", 8},
        {"vr.dcm", "\x28\x00\x52\x10" "DS", "\x28\x00\x52\x10" "US", 6},
    };
    pth(src, sizeof src, "good/slice_0000.dcm");
    b = read_all(src, &len);
    for (size_t i = 0; i < sizeof dmg / sizeof dmg[0]; i++) {
        pth(dst, sizeof dst, dmg[i].name);
        write_file(dst, b, len);
        if (patch(dst, dmg[i].find, dmg[i].repl, dmg[i].n))
            printf("FAIL volume_nd_bad_setup: %s: pattern not found\n", dmg[i].name);
    }
    /* huge_elem: an empty PN made a UT, whose 4-byte length is then the next tag's bytes (2 MB) */
    /* truncated pixel data */
    pth(dst, sizeof dst, "truncpx.dcm");
    write_file(dst, b, len - 4);
    free(b);
}

/* DICOM: series. */
static void bad_dicom(const sf_volume *v, const sf_write_opts *o)
{
    bad_dicom_series(v, o);
    bad_dicom_tags(v, o);
    const bad_case db[] = {
        {"DICOM: empty directory", "empty", "no DICOM files in the directory (it is empty)"},
        {"DICOM: directory without DICOM files", "nodicom", "none with 'DICM' at byte 128"},
        {"DICOM: two series in one directory", "mixed", "mixed series"},
        {"DICOM: a slice missing", "gap", "slice spacing is not even"},
        {"DICOM: two slices at one position", "dup", "two slices at the same position"},
        {"DICOM: slices of different sizes", "sizes", "slices differ in size"},
        {"DICOM: gantry tilt (slices shifted in-plane)", "tilt", "not stacked along their normal"},
        {"DICOM: NaN in PixelSpacing", "nanspacing.dcm", "PixelSpacing (0028,0030) is not two finite numbers"},
        {"DICOM: PixelSpacing missing", "nospacing.dcm", "missing required field 'PixelSpacing'"},
        {"DICOM: 3 samples per pixel", "rgb.dcm", "SamplesPerPixel 3 (a colour image) is not supported"},
        {"DICOM: 32 bits allocated", "bits32.dcm", "BitsAllocated 32 is not supported"},
        {"DICOM: an element claiming 2 MB of a 1 KB file", "huge_elem.dcm", "claims 2097168 bytes"},
        {"DICOM: a tag with the wrong VR", "vr.dcm", "has VR 'US', the dictionary's is DS"},
        {"DICOM: truncated pixel data", "truncpx.dcm", "malformed DICOM"},
    };
    for (size_t i = 0; i < sizeof db / sizeof db[0]; i++)
        expect_bad(&db[i]);
}

/* The judge can fail: a good file (v written with o) does not pass as bad; the
 * summary of every bad input. */
static void bad_judged(const sf_volume *v, const sf_write_opts *o)
{
    char p[512];
    sf_err e;
    int before = bad_fail;
    pth(p, sizeof p, "good_copy.nii");
    sf_volume_write_nifti(p, v, o, &e);
    bad_case good = {"a good file", "good_copy.nii", "truncated"};
    int save_count = bad_count;
    quiet = 1;
    expect_bad(&good);
    quiet = 0;
    int canary = bad_fail == before + 1;
    bad_fail = before, bad_count = save_count;
    check(bad_fail == 0 && canary, "volume_nd_bad", "%d bad NIfTI and DICOM inputs, file and memory: -1 and one line "
          "naming the input with the expected problem; a good file is not taken for bad: %s", bad_count,
          canary ? "yes" : "NO");
}

static void test_bad(void)
{
    sf_volume v;
    make_vol(&v, 4, 3, 2, 1, 1, 1, 0);
    sf_write_opts o;
    sf_write_opts_default(&o);
    o.type = SF_VOX_U8;
    bad_nifti(&v, &o);
    o.type = SF_VOX_U16;
    bad_dicom(&v, &o);
    bad_judged(&v, &o);
    sf_volume_free(&v);
}

int main(void)
{
    snprintf(tmp, sizeof tmp, "build/tests/tmp-volnd-XXXXXX");
    if (!mkdtemp(tmp)) {
        check(0, "volume_nd_tmpdir", "cannot make a temporary directory: %s", strerror(errno));
        return check_exit();
    }
    test_nifti_hand();
    test_nifti_vs_nifticlib();
    test_roundtrip();
    test_dicom_hand();
    test_nifti_box();
    test_memory_and_sniff();
    test_bad();
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    if (system(cmd) != 0)
        fprintf(stderr, "test_volume_nd: could not remove %s\n", tmp);
    return check_exit();
}
