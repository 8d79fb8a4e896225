/* test_volume.c — the volume readers against the real sample volumes, small
 * generated files of every type, byte order, encoding and format, box reads, and
 * every class of bad input.
 *
 * The real volumes are the repository's data/ NRRD files (gzip). This test inflates
 * them itself (zlib, not the reader) and lays the voxels out again in the layouts of
 * the files they came from (data/README.md): headsq.nhdr + headsq.raw, HeadMRVolume.mhd
 * + .raw, ironProt.vtk; the checks below read those and the shipped files. When
 * $SHARED_DATA holds the originals, the rebuilt files must equal them byte for byte.
 *
 * Expected values never come from the reader under test: real-file sums are
 * recomputed from the raw bytes here, dims and ranges come from the data README,
 * and generated files are written byte by byte by this test. Each comparison is
 * also run once against a deliberately wrong variant that must be reported.
 */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "sf_check.h"
#include "deflate_buf.h"
#include "sf_volume.h"

static char tmpdir[256];
static const char *shared;

/* ------------------------------------------------------------------ small helpers */

static void path_in(char *dst, size_t cap, const char *dir, const char *name)
{
    snprintf(dst, cap, "%s/%s", dir, name);
}

static int write_file(const char *path, const void *a, size_t an, const void *b, size_t bn)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    int ok = fwrite(a, 1, an, f) == an && (!bn || fwrite(b, 1, bn, f) == bn);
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

/* Sum of a volume's voxels, in double (exact for these integer volumes). */
static double vol_sum(const sf_volume *v)
{
    double s = 0;
    size_t n = (size_t)v->dims[0] * v->dims[1] * v->dims[2];
    for (size_t i = 0; i < n; i++)
        s += v->data[i];
    return s;
}

/* ------------------------------------------------------------------ generated data */

enum { GX = 7, GY = 5, GZ = 3, GN = GX * GY * GZ };

static size_t tsize(sf_voxel_type t) { return t == SF_VOX_U8 ? 1 : t == SF_VOX_F32 ? 4 : 2; }

/* Values that exercise each type's range ends and its sign. */
static void gen_values(sf_voxel_type t, float *v)
{
    for (int i = 0; i < GN; i++) {
        switch (t) {
        case SF_VOX_U8: v[i] = (float)((i * 37 + 11) % 256); break;
        case SF_VOX_U16: v[i] = (float)((i * 40503u + 7u) % 65536u); break;
        case SF_VOX_I16: v[i] = (float)((int)((i * 40503u + 7u) % 65536u) - 32768); break;
        case SF_VOX_F32: v[i] = (float)(i - GN / 2) * 0.371f + (float)(i % 3) * 1e-3f; break;
        }
    }
    switch (t) {
    case SF_VOX_U8: v[0] = 0, v[1] = 255; break;
    case SF_VOX_U16: v[0] = 0, v[1] = 65535; break;
    case SF_VOX_I16: v[0] = -32768, v[1] = 32767; break;
    case SF_VOX_F32: v[0] = -3.0e38f, v[1] = 1.5e-38f; break;
    }
}

/* Encode values as the file's bytes, independently of the reader's decoder. */
static void encode(sf_voxel_type t, int be, const float *v, unsigned char *out)
{
    for (int i = 0; i < GN; i++) {
        uint32_t u = 0;
        size_t n = tsize(t);
        switch (t) {
        case SF_VOX_U8: u = (uint32_t)v[i]; break;
        case SF_VOX_U16: u = (uint32_t)v[i]; break;
        case SF_VOX_I16: u = (uint32_t)(uint16_t)(int16_t)v[i]; break;
        case SF_VOX_F32: memcpy(&u, &v[i], 4); break;
        }
        for (size_t b = 0; b < n; b++) {
            size_t shift = be ? 8 * (n - 1 - b) : 8 * b;
            out[i * n + b] = (unsigned char)(u >> shift);
        }
    }
}

static size_t ascii_values(sf_voxel_type t, const float *v, char *out, size_t cap)
{
    size_t p = 0;
    for (int i = 0; i < GN; i++) {
        int n = t == SF_VOX_F32 ? snprintf(out + p, cap - p, "%.9g%c", (double)v[i], i % 7 == 6 ? '\n' : ' ')
                                : snprintf(out + p, cap - p, "%d%c", (int)v[i], i % 7 == 6 ? '\n' : ' ');
        p += (size_t)n;
    }
    return p;
}

static const char *nrrd_type(sf_voxel_type t)
{
    static const char *n[] = {"unsigned char", "ushort", "int16", "float"};
    return n[t];
}
static const char *met_type(sf_voxel_type t)
{
    static const char *n[] = {"MET_UCHAR", "MET_USHORT", "MET_SHORT", "MET_FLOAT"};
    return n[t];
}
static const char *vtk_type(sf_voxel_type t)
{
    static const char *n[] = {"unsigned_char", "unsigned_short", "short", "float"};
    return n[t];
}

/* Number of voxels of v that differ from want (dims and spacing must match too,
 * else returns -1). */
static long mismatches(const sf_volume *v, const int dims[3], const double sp[3], const float *want)
{
    for (int a = 0; a < 3; a++)
        if (v->dims[a] != dims[a] || fabs(v->spacing[a] - sp[a]) > 1e-12)
            return -1;
    long bad = 0;
    size_t n = (size_t)dims[0] * dims[1] * dims[2];
    for (size_t i = 0; i < n; i++)
        bad += memcmp(&v->data[i], &want[i], sizeof(float)) != 0;
    return bad;
}

typedef struct {
    int files, failed;
} tally;

static void roundtrip(tally *t, const char *label, const char *path, const int dims[3],
                      const double sp[3], const float *want, int also_memory)
{
    sf_volume v;
    sf_err e = {""};
    t->files++;
    if (sf_volume_load(path, &v, &e)) {
        t->failed++;
        check(0, "volume_generated", "%s: load failed: %s", label, e.msg);
        return;
    }
    long bad = mismatches(&v, dims, sp, want);
    if (bad) {
        t->failed++;
        check(0, "volume_generated", "%s: %ld voxels differ (or dims/spacing)", label, bad);
    }
    sf_volume_free(&v);
    if (also_memory) {
        size_t n;
        unsigned char *b = read_all(path, &n);
        if (!b || sf_volume_decode(path, b, n, &v, &e) || mismatches(&v, dims, sp, want)) {
            t->failed++;
            check(0, "volume_generated", "%s: in-memory decode differs: %s", label, e.msg);
        }
        if (b)
            sf_volume_free(&v);
        free(b);
    }
}

/* One generated volume: the values of a type, encoded in one byte order. */
typedef struct {
    tally *t;
    sf_voxel_type ty;
    int be;                   /* the byte order of raw (1: big-endian) */
    const char *en;           /* "big" or "little" */
    const unsigned char *raw; /* the values encoded, nb bytes */
    size_t nb;
    const float *vals;        /* the values */
    const int *dims;
    const double *sp;
} gen_case;

static void gen_roundtrip(const gen_case *g, const char *label, const char *path, int also_memory)
{
    roundtrip(g->t, label, path, g->dims, g->sp, g->vals, also_memory);
}

/* NRRD: attached raw and gzip, detached with a byte skip. */
static void gen_nrrd(const gen_case *g)
{
    char path[512], dpath[512], hdr[1024], label[128];
    unsigned char z[GN * 4 + 256];
    /* NRRD attached raw */
    snprintf(label, sizeof label, "nrrd raw %s %s", nrrd_type(g->ty), g->en);
    path_in(path, sizeof path, tmpdir, "a.nrrd");
    int hn = snprintf(hdr, sizeof hdr,
                      "NRRD0004\n# a comment\ntype: %s\ndimension: 3\nsizes: %d %d %d\n"
                      "spacings: %g %g %g\nendian: %s\nencoding: raw\nkey:=value\n\n",
                      nrrd_type(g->ty), GX, GY, GZ, g->sp[0], g->sp[1], g->sp[2], g->en);
    write_file(path, hdr, (size_t)hn, g->raw, g->nb);
    gen_roundtrip(g, label, path, 1);

    /* NRRD attached gzip, CRLF line ends, space directions instead of spacings */
    snprintf(label, sizeof label, "nrrd gzip %s %s", nrrd_type(g->ty), g->en);
    size_t zn = deflate_buf(g->raw, g->nb, z, sizeof z, 1);
    hn = snprintf(hdr, sizeof hdr,
                  "NRRD0005\r\ntype: %s\r\ndimension: 3\r\nspace: left-posterior-superior\r\n"
                  "sizes: %d %d %d\r\nspace directions: (%g,0,0) (0,-%g,0) (0,0,%g)\r\n"
                  "endian: %s\r\nencoding: gzip\r\n\r\n",
                  nrrd_type(g->ty), GX, GY, GZ, g->sp[0], g->sp[1], g->sp[2], g->en);
    write_file(path, hdr, (size_t)hn, z, zn);
    gen_roundtrip(g, label, path, 1);

    /* NHDR detached, byte skip (16 bytes of junk first), relative data file */
    snprintf(label, sizeof label, "nhdr raw byte-skip %s %s", nrrd_type(g->ty), g->en);
    path_in(path, sizeof path, tmpdir, "d.nhdr");
    path_in(dpath, sizeof dpath, tmpdir, "d.raw");
    unsigned char junk[16 + GN * 4];
    memset(junk, 0xAB, 16);
    memcpy(junk + 16, g->raw, g->nb);
    write_file(dpath, junk, 16 + g->nb, NULL, 0);
    hn = snprintf(hdr, sizeof hdr,
                  "NRRD0004\ntype: %s\ndimension: 3\nsizes: %d %d %d\nspacings: %g %g %g\n"
                  "endian: %s\nencoding: raw\nbyte skip: 16\ndata file: d.raw\n",
                  nrrd_type(g->ty), GX, GY, GZ, g->sp[0], g->sp[1], g->sp[2], g->en);
    write_file(path, hdr, (size_t)hn, NULL, 0);
    gen_roundtrip(g, label, path, 0);

    /* NHDR detached, byte skip -1 (voxels are the file's last bytes) */
    snprintf(label, sizeof label, "nhdr raw byte-skip -1 %s %s", nrrd_type(g->ty), g->en);
    hn = snprintf(hdr, sizeof hdr,
                  "NRRD0004\ntype: %s\ndimension: 3\nsizes: %d %d %d\nspacings: %g %g %g\n"
                  "endian: %s\nencoding: raw\nbyte skip: -1\ndatafile: ./d.raw\n",
                  nrrd_type(g->ty), GX, GY, GZ, g->sp[0], g->sp[1], g->sp[2], g->en);
    write_file(path, hdr, (size_t)hn, NULL, 0);
    gen_roundtrip(g, label, path, 0);
}

/* MetaImage: detached, LOCAL zlib-compressed, LOCAL uncompressed. */
static void gen_metaimage(const gen_case *g)
{
    char path[512], dpath[512], hdr[1024], label[128];
    unsigned char z[GN * 4 + 256];
    /* MetaImage detached */
    snprintf(label, sizeof label, "mhd raw %s %s", met_type(g->ty), g->en);
    path_in(path, sizeof path, tmpdir, "m.mhd");
    path_in(dpath, sizeof dpath, tmpdir, "m.raw");
    write_file(dpath, g->raw, g->nb, NULL, 0);
    int hn = snprintf(hdr, sizeof hdr,
                  "ObjectType = Image\nNDims = 3\nDimSize = %d %d %d\nElementType = %s\n"
                  "ElementSpacing = %g %g %g\nTransformMatrix = 1 0 0 0 1 0 0 0 1\n"
                  "BinaryData = True\n%s = %s\nElementDataFile = m.raw\n",
                  GX, GY, GZ, met_type(g->ty), g->sp[0], g->sp[1], g->sp[2],
                  g->be ? "BinaryDataByteOrderMSB" : "ElementByteOrderMSB", g->be ? "True" : "False");
    write_file(path, hdr, (size_t)hn, NULL, 0);
    gen_roundtrip(g, label, path, 0);

    /* MetaImage LOCAL (.mha), zlib-compressed */
    snprintf(label, sizeof label, "mha zlib %s %s", met_type(g->ty), g->en);
    path_in(path, sizeof path, tmpdir, "m.mha");
    size_t zn = deflate_buf(g->raw, g->nb, z, sizeof z, 0);
    hn = snprintf(hdr, sizeof hdr,
                  "NDims = 3\nDimSize = %d %d %d\nElementType = %s\nElementSize = %g %g %g\n"
                  "ElementByteOrderMSB = %s\nCompressedData = True\nCompressedDataSize = %zu\n"
                  "ElementDataFile = LOCAL\n",
                  GX, GY, GZ, met_type(g->ty), g->sp[0], g->sp[1], g->sp[2], g->be ? "True" : "False", zn);
    write_file(path, hdr, (size_t)hn, z, zn);
    gen_roundtrip(g, label, path, 1);

    /* MetaImage LOCAL uncompressed */
    snprintf(label, sizeof label, "mha raw %s %s", met_type(g->ty), g->en);
    hn = snprintf(hdr, sizeof hdr,
                  "NDims = 3\nDimSize = %d %d %d\nElementType = %s\nElementSpacing = %g %g %g\n"
                  "ElementByteOrderMSB = %s\nElementDataFile = LOCAL\n",
                  GX, GY, GZ, met_type(g->ty), g->sp[0], g->sp[1], g->sp[2], g->be ? "True" : "False");
    write_file(path, hdr, (size_t)hn, g->raw, g->nb);
    gen_roundtrip(g, label, path, 1);
}

/* Raw with given dims, through sf_volume_load_raw and as a path:spec. */
static void gen_raw(const gen_case *g)
{
    char dpath[512], label[128];
    /* Raw with given dims */
    snprintf(label, sizeof label, "raw %s %s", sf_voxel_type_name(g->ty), g->en);
    path_in(dpath, sizeof dpath, tmpdir, "r.raw");
    write_file(dpath, g->raw, g->nb, NULL, 0);
    sf_volume v;
    sf_err e = {""};
    g->t->files++;
    if (sf_volume_load_raw(dpath, g->dims, g->ty, g->be, g->sp, &v, &e) ||
        mismatches(&v, g->dims, g->sp, g->vals)) {
        g->t->failed++;
        check(0, "volume_generated", "%s: %s", label, e.msg);
    } else
        sf_volume_free(&v);
    char spec[600];
    snprintf(spec, sizeof spec, "%s:%dx%dx%d:%s%s:%gx%gx%g", dpath, GX, GY, GZ,
             sf_voxel_type_name(g->ty), g->be ? "be" : "", g->sp[0], g->sp[1], g->sp[2]);
    g->t->files++;
    if (sf_volume_load_any(spec, &v, &e) || mismatches(&v, g->dims, g->sp, g->vals)) {
        g->t->failed++;
        check(0, "volume_generated", "raw spec %s: %s", spec, e.msg);
    } else
        sf_volume_free(&v);
}

/* VTK binary (big-endian by the spec, so g is). */
static void gen_vtk_binary(const gen_case *g)
{
    char path[512], hdr[1024], label[128];
    snprintf(label, sizeof label, "vtk binary %s", vtk_type(g->ty));
    path_in(path, sizeof path, tmpdir, "v.vtk");
    int hn = snprintf(hdr, sizeof hdr,
                      "# vtk DataFile Version 3.0\ngenerated\nBINARY\nDATASET STRUCTURED_POINTS\n"
                      "DIMENSIONS %d %d %d\nORIGIN 1 2 3\nSPACING %g %g %g\nPOINT_DATA %d\n"
                      "SCALARS density %s 1\nLOOKUP_TABLE default\n",
                      GX, GY, GZ, g->sp[0], g->sp[1], g->sp[2], GN, vtk_type(g->ty));
    /* A second attribute section after the data is legal VTK and ignored. */
    unsigned char tailed[GN * 4 + 64];
    memcpy(tailed, g->raw, g->nb);
    static const char more[] = "\nSCALARS other unsigned_char\n";
    memcpy(tailed + g->nb, more, sizeof more - 1);
    write_file(path, hdr, (size_t)hn, tailed, g->nb + sizeof more - 1);
    gen_roundtrip(g, label, path, 1);
}

/* The byte-order-free text encodings: VTK, NRRD and MetaImage ascii. */
static void gen_ascii(const gen_case *g)
{
    char path[512], hdr[1024], label[128];
    char text[GN * 20];
    path_in(path, sizeof path, tmpdir, "v.vtk");
    snprintf(label, sizeof label, "vtk ascii %s (ASPECT_RATIO, no LOOKUP_TABLE)", vtk_type(g->ty));
    size_t an = ascii_values(g->ty, g->vals, text, sizeof text);
    int hn = snprintf(hdr, sizeof hdr,
                  "# vtk DataFile Version 2.0\ngenerated\nASCII\n\nDATASET STRUCTURED_POINTS\n"
                  "DIMENSIONS %d %d %d\nASPECT_RATIO %g %g %g\n\nPOINT_DATA %d\nSCALARS s %s\n",
                  GX, GY, GZ, g->sp[0], g->sp[1], g->sp[2], GN, vtk_type(g->ty));
    write_file(path, hdr, (size_t)hn, text, an);
    gen_roundtrip(g, label, path, 1);

    snprintf(label, sizeof label, "nrrd ascii %s", nrrd_type(g->ty));
    path_in(path, sizeof path, tmpdir, "t.nrrd");
    hn = snprintf(hdr, sizeof hdr,
                  "NRRD0001\ntype: %s\ndimension: 3\nsizes: %d %d %d\nspacings: %g %g %g\n"
                  "encoding: text\n\n",
                  nrrd_type(g->ty), GX, GY, GZ, g->sp[0], g->sp[1], g->sp[2]);
    write_file(path, hdr, (size_t)hn, text, an);
    gen_roundtrip(g, label, path, 1);

    snprintf(label, sizeof label, "mha ascii %s", met_type(g->ty));
    path_in(path, sizeof path, tmpdir, "a.mha");
    hn = snprintf(hdr, sizeof hdr,
                  "NDims = 3\nDimSize = %d %d %d\nElementType = %s\nElementSpacing = %g %g %g\n"
                  "BinaryData = False\nElementDataFile = LOCAL\n",
                  GX, GY, GZ, met_type(g->ty), g->sp[0], g->sp[1], g->sp[2]);
    write_file(path, hdr, (size_t)hn, text, an);
    gen_roundtrip(g, label, path, 1);
}

static void test_generated(void)
{
    static const sf_voxel_type types[4] = {SF_VOX_U8, SF_VOX_U16, SF_VOX_I16, SF_VOX_F32};
    const int dims[3] = {GX, GY, GZ};
    const double sp[3] = {0.5, 1.25, 3.0};
    tally t = {0, 0};
    float vals[GN];
    unsigned char raw[GN * 4];

    for (int ti = 0; ti < 4; ti++) {
        sf_voxel_type ty = types[ti];
        gen_values(ty, vals);
        size_t nb = GN * tsize(ty);
        for (int be = 0; be < 2; be++) {
            encode(ty, be, vals, raw);
            gen_case g = {&t, ty, be, be ? "big" : "little", raw, nb, vals, dims, sp};
            gen_nrrd(&g);
            gen_metaimage(&g);
            gen_raw(&g);
        }

        /* Byte-order-free encodings: VTK binary is big-endian by the spec. */
        encode(ty, 1, vals, raw);
        gen_case g = {&t, ty, 1, "big", raw, nb, vals, dims, sp};
        gen_vtk_binary(&g);
        gen_ascii(&g);
    }
    check(t.failed == 0, "volume_generated_roundtrip",
          "%d generated files (4 types x byte orders x raw/gzip/zlib/ascii x NRRD/NHDR/MHD/MHA/VTK/raw), "
          "%d failed", t.files, t.failed);

    /* The comparison must see a byte-order mistake: decode big-endian uint16 bytes as little. */
    gen_values(SF_VOX_U16, vals);
    encode(SF_VOX_U16, 1, vals, raw);
    sf_volume v;
    sf_err e;
    long bad = -2;
    if (!sf_volume_decode_raw("wrong-endian", raw, GN * 2, dims, SF_VOX_U16, 0, sp, &v, &e)) {
        bad = mismatches(&v, dims, sp, vals);
        sf_volume_free(&v);
    }
    check(bad > GN / 2, "volume_generated_wrong_variant",
          "big-endian bytes read as little-endian: %ld of %d voxels reported different", bad, GN);
}

/* ------------------------------------------------------------------ real files */

/* The voxel bytes of a shipped gzip NRRD (data/NAME), inflated here with zlib. */
static unsigned char *inflate_shipped(const char *name, size_t want)
{
    char path[512];
    snprintf(path, sizeof path, "data/%s", name);
    size_t len;
    unsigned char *f = read_all(path, &len), *out = malloc(want + 1);
    const unsigned char *body = NULL;
    for (size_t i = 0; f && i + 1 < len && !body; i++)
        if (f[i] == '\n' && f[i + 1] == '\n')
            body = f + i + 2;
    z_stream zs;
    memset(&zs, 0, sizeof zs);
    int ok = body && out && inflateInit2(&zs, 15 + 32) == Z_OK;
    if (ok) {
        zs.next_in = (unsigned char *)body;
        zs.avail_in = (uInt)(len - (size_t)(body - f));
        zs.next_out = out;
        zs.avail_out = (uInt)want + 1;
        ok = inflate(&zs, Z_FINISH) == Z_STREAM_END && zs.total_out == want;
        inflateEnd(&zs);
    }
    free(f);
    if (!ok) {
        free(out);
        return NULL;
    }
    return out;
}

/* tmpdir/real/: the originals' layouts rebuilt from data/; then compared with
 * $SHARED_DATA's files when those are there. Returns the directory. */
static const char *rebuild_originals(char *dir, size_t cap)
{
    static const char nhdr[] = "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 64 64 93\nspacings: 3.2 3.2 1.5\n"
                               "endian: little\nencoding: raw\ndata file: headsq.raw\n";
    static const char mhd[] = "NDims = 3\nDimSize = 48 62 42\nElementSize = 4.000000e+000 4.000000e+000 "
                              "4.000000e+000\nElementSpacing = 4.000000e+000 4.000000e+000 4.000000e+000\n"
                              "ElementType = MET_UCHAR\nElementByteOrderMSB = False\nElementDataFile = "
                              "HeadMRVolume.raw\n";
    static const char vtk[] = "# vtk DataFile Version 1.0\nIron protein\n\nBINARY\n\nDATASET STRUCTURED_POINTS\n"
                              "DIMENSIONS 68 68 68\nASPECT_RATIO 1.0 1.0 1.0\nORIGIN 0.0 0.0 0.0\n\nPOINT_DATA "
                              "314432\nSCALARS scalars unsigned_char\nLOOKUP_TABLE default\n";
    snprintf(dir, cap, "%s/real", tmpdir);
    mkdir(dir, 0777);
    char p[600];
    unsigned char *h = inflate_shipped("headsq.nrrd", 761856), *m = inflate_shipped("HeadMRVolume.nrrd", 124992),
                  *t = inflate_shipped("ironProt.nrrd", 314432);
    int ok = h && m && t;
    snprintf(p, sizeof p, "%s/headsq.nhdr", dir), ok &= !write_file(p, nhdr, sizeof nhdr - 1, NULL, 0);
    snprintf(p, sizeof p, "%s/headsq.raw", dir), ok &= h && !write_file(p, h, 761856, NULL, 0);
    snprintf(p, sizeof p, "%s/HeadMRVolume.mhd", dir), ok &= !write_file(p, mhd, sizeof mhd - 1, NULL, 0);
    snprintf(p, sizeof p, "%s/HeadMRVolume.raw", dir), ok &= m && !write_file(p, m, 124992, NULL, 0);
    snprintf(p, sizeof p, "%s/ironProt.vtk", dir);
    if (t) {
        unsigned char *v = malloc(sizeof vtk - 1 + 314432 + 1);
        memcpy(v, vtk, sizeof vtk - 1);
        memcpy(v + sizeof vtk - 1, t, 314432);
        v[sizeof vtk - 1 + 314432] = '\n';
        ok &= !write_file(p, v, sizeof vtk - 1 + 314432 + 1, NULL, 0);
        free(v);
    }
    free(h), free(m), free(t);
    check(ok, "volume_real_rebuilt", "data/*.nrrd inflated (zlib) and laid out as headsq.nhdr + .raw, "
          "HeadMRVolume.mhd + .raw, ironProt.vtk");
    /* With the originals at hand: the rebuilt files are the same bytes. */
    static const char *const names[] = {"headsq.nhdr", "headsq.raw", "HeadMRVolume.mhd", "HeadMRVolume.raw",
                                        "ironProt.vtk"};
    struct stat st;
    char o[600];
    snprintf(o, sizeof o, "%s/headsq.raw", shared);
    if (stat(o, &st) == 0) {
        int same = 0;
        for (int i = 0; i < 5; i++) {
            size_t an, bn;
            snprintf(o, sizeof o, "%s/%s", shared, names[i]);
            snprintf(p, sizeof p, "%s/%s", dir, names[i]);
            unsigned char *a = read_all(o, &an), *b = read_all(p, &bn);
            same += a && b && an == bn && !memcmp(a, b, an);
            free(a), free(b);
        }
        check(same == 5, "volume_real_originals", "%d of 5 rebuilt files equal the originals in %s", same, shared);
    } else {
        printf("note volume_real_originals: %s has no originals; the rebuilt files are not compared with them\n",
               shared);
    }
    return dir;
}

static int shared_path(char *dst, size_t cap, const char *name)
{
    snprintf(dst, cap, "%s/%s", shared, name);
    struct stat st;
    return stat(dst, &st) == 0 ? 0 : -1;
}

/* Sum of n little/big-endian unsigned samples of size ts read straight from a file
 * at offset off, and their maximum over [zlo, zhi) slices of slice_n samples. */
static int raw_stats(const char *path, long off, size_t n, int ts, int be, double *sum, double *max,
                     size_t slice_n, size_t zlo, size_t zhi, double *slice_max)
{
    size_t len;
    unsigned char *b = read_all(path, &len);
    if (!b || (size_t)off + n * (size_t)ts > len) {
        free(b);
        return -1;
    }
    *sum = 0;
    *max = 0;
    *slice_max = 0;
    for (size_t i = 0; i < n; i++) {
        const unsigned char *p = b + off + i * (size_t)ts;
        double x = ts == 1 ? p[0] : be ? (p[0] << 8 | p[1]) : (p[1] << 8 | p[0]);
        *sum += x;
        *max = x > *max ? x : *max;
        size_t z = i / slice_n;
        if (z >= zlo && z < zhi && x > *slice_max)
            *slice_max = x;
    }
    free(b);
    return 0;
}

static long long rchar_now(void)
{
    FILE *f = fopen("/proc/self/io", "r");
    if (!f)
        return -1;
    char line[128];
    long long v = -1;
    while (fgets(line, sizeof line, f))
        if (sscanf(line, "rchar: %lld", &v) == 1)
            break;
    fclose(f);
    return v;
}

/* Where ironProt.vtk's n voxels start (the file at dp): right after the
 * "LOOKUP_TABLE default" line, with one '\n' after them ending the file. */
static long vtk_voxel_offset(const char *dp, size_t n)
{
    size_t len;
    unsigned char *b = read_all(dp, &len);
    static const char lt[] = "LOOKUP_TABLE default\n";
    unsigned char *at = NULL;
    for (size_t k = 0; b && !at && k + sizeof lt - 1 <= len && k < 400; k++)
        if (!memcmp(b + k, lt, sizeof lt - 1))
            at = b + k;
    long off = at ? (long)(at - b) + (long)sizeof lt - 1 : -1;
    check(at && (size_t)off + n + 1 == len && b[len - 1] == '\n', "volume_real_vtk_layout",
          "ironProt.vtk: voxels at byte %ld, %zu bytes, then one trailing newline (file %zu "
          "bytes)", off, n, len);
    free(b);
    return off;
}

/* headsq (v, its voxel sum from the raw bytes and slices 1..47's peak smax from
 * them, its n voxels in the file dp): the README's figures, and the same bytes read
 * big-endian caught. */
static void headsq_spots(const sf_volume *v, double sum, double smax, size_t n, const char *dp)
{
    sf_err e = {""};
    double got = vol_sum(v);
    /* README: mean 507.7; slices 1..47 peak at 3789, the top 3926 is in slice 54. */
    double mean = got / (double)n;
    float top54 = 0, top47 = 0;
    for (int z = 0; z < 93; z++)
        for (int y = 0; y < 64; y++)
            for (int x = 0; x < 64; x++) {
                float s = sf_volume_at(v, x, y, z);
                if (z == 53 && s > top54)
                    top54 = s;
                if (z < 47 && s > top47)
                    top47 = s;
            }
    check(fabs(mean - 507.7) < 0.05 && top54 == 3926 && top47 == 3789 && smax == 3789,
          "volume_real_headsq_spots", "mean %.2f (507.7), slice 54 max %g (3926), slices 1..47 "
          "max %g (3789, raw bytes %g)", mean, top54, top47, smax);
    /* Wrong variant: the same bytes read big-endian must be caught (README: 65289). */
    char spec[600];
    snprintf(spec, sizeof spec, "%s:64x64x93:uint16be", dp);
    sf_volume w;
    double wsum = -1, wmax = -1;
    if (!sf_volume_load_any(spec, &w, &e)) {
        wsum = vol_sum(&w);
        wmax = w.vmax;
        sf_volume_free(&w);
    }
    check(wsum != sum && wmax == 65289, "volume_real_wrong_variant",
          "headsq.raw read big-endian: sum %.0f differs from %.0f, max %g (README 65289)", wsum,
          sum, wmax);
}

/* Box read of headsq (the header hp, v its full load, data_size the data file's
 * size): equal to the region of the full load, and it reads exactly the header
 * plus the box's bytes (counted by the kernel, /proc/self/io rchar). */
static void headsq_box(const char *hp, const sf_volume *v, long long data_size)
{
    sf_err e = {""};
    int lo[3] = {10, 5, 20}, hi[3] = {50, 60, 80};
    sf_volume b;
    long long br = -1;
    struct stat hs;
    stat(hp, &hs);
    long long ra = rchar_now();
    long long r0 = rchar_now(); /* r0 - ra: what one look at /proc/self/io reads */
    int rc = sf_volume_load_box(hp, lo, hi, &b, &br, &e);
    long long r1 = rchar_now();
    if (rc) {
        check(0, "volume_box_real", "%s", e.msg);
    } else {
        long diff = 0, diff_shift = 0;
        for (int z = 0; z < 60; z++)
            for (int y = 0; y < 55; y++)
                for (int x = 0; x < 40; x++) {
                    float s = sf_volume_at(&b, x, y, z);
                    diff += s != sf_volume_at(v, x + 10, y + 5, z + 20);
                    diff_shift += s != sf_volume_at(v, x + 11, y + 5, z + 20);
                }
        long long want = 40LL * 55 * 60 * 2;
        check(diff == 0 && b.lo[0] == 10 && b.lo[1] == 5 && b.lo[2] == 20 && b.dims[0] == 40,
              "volume_box_real", "headsq box [10,50)x[5,60)x[20,80): %ld voxels differ from the "
              "full load", diff);
        check(diff_shift > 1000, "volume_box_wrong_variant",
              "the same comparison against the region shifted by one voxel: %ld differ", diff_shift);
        long long kern = r1 - r0 - (r0 - ra);
        check(br == want && (r0 < 0 || llabs(kern - (want + (long long)hs.st_size)) <= 16),
              "volume_box_bytes", "bytes_read %lld, box is %lld bytes; kernel read count %lld = "
              "header %lld + box, +-16 (of a %lld-byte data file)", br, want, kern,
              (long long)hs.st_size, data_size);
        check(r0 >= 0, "volume_box_bytes_kernel", "/proc/self/io available for the read count");
        sf_volume_free(&b);
    }
}

static void test_real(void)
{
    struct {
        const char *file, *data;
        int dims[3];
        double sp[3];
        int ts;
        double vmax;
    } r[3] = {
        {"headsq.nhdr", "headsq.raw", {64, 64, 93}, {3.2, 3.2, 1.5}, 2, 3926},
        {"HeadMRVolume.mhd", "HeadMRVolume.raw", {48, 62, 42}, {4, 4, 4}, 1, 255},
        {"ironProt.vtk", "ironProt.vtk", {68, 68, 68}, {1, 1, 1}, 1, 255},
    };
    for (int i = 0; i < 3; i++) {
        char hp[512], dp[512];
        if (shared_path(hp, sizeof hp, r[i].file) || shared_path(dp, sizeof dp, r[i].data)) {
            check(0, "volume_real_file", "%s: not found (rebuilt from data/ in %s)", hp, shared);
            continue;
        }
        sf_volume v;
        sf_err e = {""};
        if (sf_volume_load(hp, &v, &e)) {
            check(0, "volume_real_file", "%s: %s", r[i].file, e.msg);
            continue;
        }
        int dims_ok = 1;
        for (int a = 0; a < 3; a++)
            dims_ok &= v.dims[a] == r[i].dims[a] && fabs(v.spacing[a] - r[i].sp[a]) < 1e-9;
        check(dims_ok, "volume_real_dims", "%s: %d x %d x %d spacing %g %g %g (README: %d x %d x %d, "
              "%g %g %g)", r[i].file, v.dims[0], v.dims[1], v.dims[2], v.spacing[0], v.spacing[1],
              v.spacing[2], r[i].dims[0], r[i].dims[1], r[i].dims[2], r[i].sp[0], r[i].sp[1], r[i].sp[2]);
        check(v.vmin == 0 && v.vmax == r[i].vmax, "volume_real_range", "%s: range %g..%g (README 0..%g)",
              r[i].file, v.vmin, v.vmax, r[i].vmax);
        /* The sum of all voxels, a second way: straight from the bytes. Detached
         * data files hold exactly the voxels; in ironProt.vtk they start right after
         * the "LOOKUP_TABLE default" line and one '\n' ends the file (so the header
         * is 209 bytes, not the README's 210: read as the file's last 68^3 bytes,
         * voxel (67,67,67) would be that newline, 10, among zeros). */
        size_t n = (size_t)r[i].dims[0] * r[i].dims[1] * r[i].dims[2];
        struct stat st;
        stat(dp, &st);
        long off = (long)st.st_size - (long)(n * (size_t)r[i].ts);
        if (!strcmp(r[i].file, "ironProt.vtk"))
            off = vtk_voxel_offset(dp, n);
        double sum = -1, mx, smax;
        size_t slice = (size_t)r[i].dims[0] * r[i].dims[1];
        raw_stats(dp, off, n, r[i].ts, 0, &sum, &mx, slice, 0, 47, &smax);
        double got = vol_sum(&v);
        check(got == sum, "volume_real_sum", "%s: sum of voxels %.0f, from the raw bytes %.0f", r[i].file,
              got, sum);
        if (i == 0) {
            headsq_spots(&v, sum, smax, n, dp);
            headsq_box(hp, &v, (long long)st.st_size);
        }
        sf_volume_free(&v);
    }
}

/* The shipped gzip NRRDs read the same voxels and spacing as the rebuilt originals. */
static void test_shipped(void)
{
    static const char *const pairs[3][2] = {{"headsq.nrrd", "headsq.nhdr"}, {"HeadMRVolume.nrrd", "HeadMRVolume.mhd"},
                                            {"ironProt.nrrd", "ironProt.vtk"}};
    for (int i = 0; i < 3; i++) {
        char a[512], b[512];
        snprintf(a, sizeof a, "data/%s", pairs[i][0]);
        snprintf(b, sizeof b, "%s/%s", shared, pairs[i][1]);
        sf_volume va, vb;
        sf_err e = {""};
        int ra = sf_volume_load(a, &va, &e), rb = ra ? -1 : sf_volume_load(b, &vb, &e);
        long diff = -1;
        if (!ra && !rb) {
            size_t n = (size_t)va.dims[0] * va.dims[1] * va.dims[2];
            diff = memcmp(va.dims, vb.dims, sizeof va.dims) || memcmp(va.spacing, vb.spacing, sizeof va.spacing);
            for (size_t k = 0; !diff && k < n; k++)
                diff += va.data[k] != vb.data[k];
        }
        check(diff == 0, "volume_shipped_same", "%s reads as %s: dims, spacing and every voxel equal %s", a,
              pairs[i][1], e.msg);
        if (!ra)
            sf_volume_free(&va);
        if (!rb)
            sf_volume_free(&vb);
    }
}

/* ------------------------------------------------------------------ box reads on generated files */

static void test_box_generated(void)
{
    const int dims[3] = {GX, GY, GZ};
    float vals[GN];
    unsigned char raw[GN * 4], z[GN * 4 + 256];
    char path[512], hdr[512];
    gen_values(SF_VOX_I16, vals);
    encode(SF_VOX_I16, 1, vals, raw);
    struct {
        const char *file;
        int gzip;
    } cases[2] = {{"box.nrrd", 0}, {"boxz.nrrd", 1}};
    for (int c = 0; c < 2; c++) {
        path_in(path, sizeof path, tmpdir, cases[c].file);
        size_t zn = cases[c].gzip ? deflate_buf(raw, GN * 2, z, sizeof z, 1) : GN * 2;
        int hn = snprintf(hdr, sizeof hdr,
                          "NRRD0004\ntype: short\ndimension: 3\nsizes: %d %d %d\nendian: big\n"
                          "encoding: %s\n\n", GX, GY, GZ, cases[c].gzip ? "gzip" : "raw");
        write_file(path, hdr, (size_t)hn, cases[c].gzip ? z : raw, zn);
        const int boxes[4][6] = {{1, 2, 0, 6, 4, 2}, {0, 0, 0, GX, GY, GZ}, {-5, -5, -5, 99, 99, 99},
                                 {6, 4, 2, 7, 5, 3}};
        int bad = 0;
        for (int k = 0; k < 4; k++) {
            int lo[3] = {boxes[k][0], boxes[k][1], boxes[k][2]}, hi[3] = {boxes[k][3], boxes[k][4], boxes[k][5]};
            int cl[3], ch[3];
            for (int a = 0; a < 3; a++) {
                cl[a] = lo[a] < 0 ? 0 : lo[a];
                ch[a] = hi[a] > dims[a] ? dims[a] : hi[a];
            }
            sf_volume b;
            long long br;
            sf_err e;
            if (sf_volume_load_box(path, lo, hi, &b, &br, &e)) {
                check(0, "volume_box_generated", "%s: %s", cases[c].file, e.msg);
                bad++;
                continue;
            }
            long diff = 0;
            for (int zz = cl[2]; zz < ch[2]; zz++)
                for (int y = cl[1]; y < ch[1]; y++)
                    for (int x = cl[0]; x < ch[0]; x++)
                        diff += sf_volume_at(&b, x - cl[0], y - cl[1], zz - cl[2]) !=
                                vals[x + GX * (y + GY * zz)];
            long long want = cases[c].gzip ? (long long)zn
                                           : 2LL * (ch[0] - cl[0]) * (ch[1] - cl[1]) * (ch[2] - cl[2]);
            if (diff || br != want || b.dims[0] != ch[0] - cl[0] || b.lo[2] != cl[2]) {
                check(0, "volume_box_generated", "%s box %d: %ld differ, bytes %lld (want %lld)",
                      cases[c].file, k, diff, br, want);
                bad++;
            }
            sf_volume_free(&b);
        }
        check(bad == 0, "volume_box_generated", "%s: 4 boxes (inner, full, clipped, last voxel) equal "
              "the region; bytes read = box bytes%s", cases[c].file,
              cases[c].gzip ? " (gzip: the whole compressed data, documented)" : "");
        int lo[3] = {3, 3, 3}, hi[3] = {3, 9, 9};
        sf_volume b;
        sf_err e = {""};
        int rc = sf_volume_load_box(path, lo, hi, &b, NULL, &e);
        check(rc == -1 && strstr(e.msg, "empty") && strstr(e.msg, path), "volume_box_empty",
              "empty box: %s", e.msg);
    }
}

/* ------------------------------------------------------------------ bad input */

static int bad_total, bad_failed;

/* A bad input must fail with one line that names the file and says what is wrong. */
static int bad_ok(int rc, const sf_err *e, const char *named, const char *keyword)
{
    return rc == -1 && strstr(e->msg, named) && strstr(e->msg, keyword) && !strchr(e->msg, '\n');
}

/* Counts one bad input, failed when !ok; returns ok. */
static int bad_counted(int ok)
{
    bad_total++;
    if (!ok)
        bad_failed++;
    return ok;
}

/* Write header + data as file name, load it (as raw spec when spec is set), expect failure. */
static void bad_case(const char *label, const char *name, const char *hdr, const void *data,
                     size_t dn, const char *keyword)
{
    char path[512];
    path_in(path, sizeof path, tmpdir, name);
    write_file(path, hdr, strlen(hdr), data, dn);
    sf_volume v;
    sf_err e = {""};
    int rc = sf_volume_load_any(path, &v, &e);
    if (rc == 0)
        sf_volume_free(&v);
    if (!bad_counted(bad_ok(rc, &e, name, keyword)))
        check(0, "volume_bad_input", "%s: rc %d, message '%s' (want the file name and '%s')", label, rc,
              e.msg, keyword);
    else
        printf("     bad input %-40s -> %s\n", label, e.msg);
    /* The same bytes from memory give the same kind of message (attached formats). */
    size_t n;
    unsigned char *b = read_all(path, &n);
    if (b && !strstr(path, ".nhdr") && !strstr(path, ".mhd") && strchr(name, ':') == NULL) {
        sf_err e2 = {""};
        int rc2 = sf_volume_decode(path, b, n, &v, &e2);
        if (rc2 == 0)
            sf_volume_free(&v);
        if (!bad_counted(bad_ok(rc2, &e2, name, keyword)))
            check(0, "volume_bad_input", "%s (from memory): rc %d, '%s'", label, rc2, e2.msg);
    }
    free(b);
}

#define NH(body) "NRRD0004\ntype: uchar\ndimension: 3\n" body

/* NRRD headers (attached data of 7s): types, encodings, sizes, fields, ascii values. */
static void bad_nrrd(const unsigned char *data)
{
    bad_case("truncated raw", "trunc.nrrd", NH("sizes: 4 4 4\nencoding: raw\n\n"), data, 63, "truncated");
    bad_case("attached data too long", "long.nrrd", NH("sizes: 4 4 4\nencoding: raw\n\n"), data, 70,
             "disagree");
    bad_case("unknown type", "ut.nrrd",
             "NRRD0004\ntype: quaternion\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n", data, 8,
             "unknown type");
    bad_case("unsupported type double", "dt.nrrd",
             "NRRD0004\ntype: double\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n",
             data, 64, "not supported");
    bad_case("unknown encoding", "ue.nrrd", NH("sizes: 2 2 2\nencoding: zip\n\n"), data, 8,
             "unknown encoding");
    bad_case("unsupported encoding bzip2", "bz.nrrd", NH("sizes: 2 2 2\nencoding: bzip2\n\n"), data, 8,
             "not supported");
    bad_case("zero dimension", "zero.nrrd", NH("sizes: 4 0 4\nencoding: raw\n\n"), data, 0, "at least 1");
    bad_case("negative dimension", "neg.nrrd", NH("sizes: 4 -5 4\nencoding: raw\n\n"), data, 0,
             "at least 1");
    bad_case("100000^3 dims", "huge.nrrd", NH("sizes: 100000 100000 100000\nencoding: raw\n\n"), data, 10,
             "too large");
    bad_case("(2^31-1)^3 dims (64-bit product overflow)", "ovf.nrrd",
             NH("sizes: 2147483647 2147483647 2147483647\nencoding: raw\n\n"), data, 10, "too large");
    bad_case("dimension above INT_MAX", "big.nrrd", NH("sizes: 2147483648 1 1\nencoding: raw\n\n"), data,
             10, "larger than");
    bad_case("dimension beyond 64 bits", "big2.nrrd",
             NH("sizes: 99999999999999999999 1 1\nencoding: raw\n\n"), data, 10, "not an integer");
    bad_case("2000^3 raw claims, 10 bytes present (no allocation)", "claim.nrrd",
             NH("sizes: 2000 2000 2000\nencoding: raw\n\n"), data, 10, "truncated");
    bad_case("2000^3 gzip claims, 10 bytes present (no allocation)", "claimz.nrrd",
             NH("sizes: 2000 2000 2000\nencoding: gzip\n\n"), data, 10, "cannot hold");
    bad_case("2000^3 ascii claims, 10 bytes present", "claima.nrrd",
             NH("sizes: 2000 2000 2000\nencoding: ascii\n\n"), "1 2 3 4 5", 9, "truncated");
    bad_case("missing sizes", "ms.nrrd", NH("encoding: raw\n\n"), data, 8, "missing required field 'sizes'");
    bad_case("missing endian for ushort", "me.nrrd",
             "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n", data, 16,
             "missing required field 'endian'");
    bad_case("missing encoding", "menc.nrrd", NH("sizes: 2 2 2\n\n"), data, 8,
             "missing required field 'encoding'");
    bad_case("bad number in sizes", "bn.nrrd", NH("sizes: 2 2x 2\nencoding: raw\n\n"), data, 8,
             "not an integer");
    bad_case("bad number in spacings", "bs.nrrd", NH("sizes: 2 2 2\nspacings: 1 abc 1\nencoding: raw\n\n"),
             data, 8, "not a finite number");
    bad_case("NaN spacing", "nsp.nrrd", NH("sizes: 2 2 2\nspacings: 1 nan 1\nencoding: raw\n\n"), data, 8,
             "not a finite number");
    bad_case("zero spacing", "zsp.nrrd", NH("sizes: 2 2 2\nspacings: 1 0 1\nencoding: raw\n\n"), data, 8,
             "must be finite and > 0");
    bad_case("wrong sizes count", "sc.nrrd", NH("sizes: 2 2\nencoding: raw\n\n"), data, 8, "exactly 3");
    bad_case("dimension 4", "d4.nrrd",
             "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 2 2 2 2\nencoding: raw\n\n", data, 16,
             "not supported");
    bad_case("oblique space directions", "obl.nrrd",
             NH("sizes: 2 2 2\nspace directions: (1,0.5,0) (0,1,0) (0,0,1)\nencoding: raw\n\n"), data, 8,
             "not diagonal");
    bad_case("not NRRD magic", "magic.nrrd", "NRRDX\ntype: uchar\n\n", data, 8, "not a NRRD");
    bad_case("no blank line, no data file", "nb.nrrd", NH("sizes: 2 2 2\nencoding: raw\n"), NULL, 0,
             "missing data");
    bad_case("multi-file LIST", "list.nhdr", NH("sizes: 2 2 2\nencoding: raw\ndata file: LIST\na\nb\n"),
             NULL, 0, "not supported");
    bad_case("multi-file pattern", "pat.nhdr",
             NH("sizes: 2 2 2\nencoding: raw\ndata file: slice%03d.raw 1 2 1\n"), NULL, 0, "not supported");
    bad_case("mhd multi-file pattern", "pat.mhd",
             "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = s%d.raw 1 2 1\n", NULL,
             0, "not supported");
    bad_case("missing data file", "md.nhdr", NH("sizes: 2 2 2\nencoding: raw\ndata file: nowhere.raw\n"),
             NULL, 0, "cannot open");
    bad_case("ascii value out of range for uchar", "ar.nrrd", NH("sizes: 2 1 1\nencoding: ascii\n\n"),
             "1 300", 5, "out of range");
    bad_case("ascii non-integer for uchar", "ai.nrrd", NH("sizes: 2 1 1\nencoding: ascii\n\n"), "1 2.5",
             5, "not an integer");
    bad_case("ascii garbage", "ag.nrrd", NH("sizes: 2 1 1\nencoding: ascii\n\n"), "1 zz", 4,
             "not a finite number");
    bad_case("ascii trailing values", "at.nrrd", NH("sizes: 2 1 1\nencoding: ascii\n\n"), "1 2 3", 5,
             "disagree");
}

/* Float data with NaN / Inf, raw and ascii. */
static void bad_float(void)
{
    float fv[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    fv[5] = NAN;
    const char *fh = "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 2\nendian: little\nencoding: raw\n\n";
    unsigned char fb[32];
    for (int i = 0; i < 8; i++) { /* little-endian by hand */
        uint32_t u;
        memcpy(&u, &fv[i], 4);
        for (int b = 0; b < 4; b++)
            fb[4 * i + b] = (unsigned char)(u >> (8 * b));
    }
    bad_case("NaN in float data", "nan.nrrd", fh, fb, 32, "NaN");
    fv[5] = INFINITY;
    uint32_t u;
    memcpy(&u, &fv[5], 4);
    for (int b = 0; b < 4; b++)
        fb[20 + b] = (unsigned char)(u >> (8 * b));
    bad_case("Inf in float data", "inf.nrrd", fh, fb, 32, "Inf");
    bad_case("ascii nan in float data", "anan.nrrd",
             "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 1 1\nencoding: ascii\n\n", "1 nan", 5,
             "not a finite number");
}

/* gzip: a good deflate stream of 64 bytes of 3s into z (its length returned) and a
 * corrupt copy of it into zc. */
static size_t gzip_inputs(unsigned char z[256], unsigned char zc[256])
{
    unsigned char raw[64];
    memset(raw, 3, sizeof raw);
    size_t zn = deflate_buf(raw, 64, z, 256, 1);
    memcpy(zc, z, zn);
    zc[zn / 2] ^= 0x55;
    zc[zn / 2 + 1] ^= 0xff;
    return zn;
}

/* gzip: corrupt, truncated, too long, too short. */
static void bad_gzip(const unsigned char *z, const unsigned char *zc, size_t zn)
{
    bad_case("corrupt gzip", "cz.nrrd", NH("sizes: 4 4 4\nencoding: gzip\n\n"), zc, zn, "corrupt");
    bad_case("truncated gzip", "tz.nrrd", NH("sizes: 4 4 4\nencoding: gzip\n\n"), z, zn - 6, "truncated");
    bad_case("gzip longer than header", "lz.nrrd", NH("sizes: 4 4 2\nencoding: gzip\n\n"), z, zn,
             "disagree");
    bad_case("gzip shorter than header", "sz.nrrd", NH("sizes: 4 4 8\nencoding: gzip\n\n"), z, zn,
             "truncated");
}

/* Detached data: too short, too long; the message names the data file. */
static void bad_detached(const unsigned char *data)
{
    char path[512];
    path_in(path, sizeof path, tmpdir, "short.raw");
    write_file(path, data, 7, NULL, 0);
    bad_case("detached data truncated", "dshort.nhdr",
             NH("sizes: 2 2 2\nencoding: raw\ndata file: short.raw\n"), NULL, 0, "short.raw");
    path_in(path, sizeof path, tmpdir, "long.raw");
    write_file(path, data, 9, NULL, 0);
    bad_case("detached data longer than header", "dlong.nhdr",
             NH("sizes: 2 2 2\nencoding: raw\ndata file: long.raw\n"), NULL, 0, "disagree");
}

/* MetaImage (zc: corrupt zlib data of zn bytes). */
static void bad_metaimage(const unsigned char *data, const unsigned char *zc, size_t zn)
{
    bad_case("mhd unknown ElementType", "ut.mha",
             "NDims = 3\nDimSize = 2 2 2\nElementType = MET_FOO\nElementDataFile = LOCAL\n", data, 8,
             "unknown ElementType");
    bad_case("mhd unsupported MET_DOUBLE", "dt.mha",
             "NDims = 3\nDimSize = 2 2 2\nElementType = MET_DOUBLE\nElementDataFile = LOCAL\n", data, 64,
             "not supported");
    bad_case("mhd truncated", "tr.mha",
             "NDims = 3\nDimSize = 2 2 2\nElementType = MET_SHORT\nElementDataFile = LOCAL\n", data, 15,
             "truncated");
    bad_case("mhd missing ElementDataFile", "nf.mhd", "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n",
             NULL, 0, "missing required field 'ElementDataFile'");
    bad_case("mhd missing DimSize", "nd.mha", "NDims = 3\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
             data, 8, "missing required field 'DimSize'");
    bad_case("mhd NDims 2", "n2.mha",
             "NDims = 2\nDimSize = 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", data, 4,
             "not supported");
    bad_case("mhd bad DimSize number", "bd.mha",
             "NDims = 3\nDimSize = 2 two 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", data, 8,
             "not an integer");
    bad_case("mhd zero DimSize", "zd.mha",
             "NDims = 3\nDimSize = 2 0 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n", data, 8,
             "at least 1");
    bad_case("mhd missing data file", "mdf.mhd",
             "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = gone.raw\n", NULL, 0,
             "gone.raw");
    bad_case("mhd bad bool", "bb.mha",
             "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nCompressedData = Maybe\n"
             "ElementDataFile = LOCAL\n", data, 8, "not True or False");
    bad_case("mhd zlib corrupt", "cz.mha",
             "NDims = 3\nDimSize = 4 4 4\nElementType = MET_UCHAR\nCompressedData = True\n"
             "ElementDataFile = LOCAL\n", zc, zn, "corrupt");
    bad_case("mhd not Key = Value", "kv.mha", "NDims 3\n", NULL, 0, "not 'Key = Value'");
}

/* VTK structured points. */
static void bad_vtk(const unsigned char *data)
{
    char hdr[1024];
    const char *vh = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n";
    snprintf(hdr, sizeof hdr, "%sPOINT_DATA 9\nSCALARS s unsigned_char\nLOOKUP_TABLE default\n", vh);
    bad_case("vtk POINT_DATA disagrees with DIMENSIONS", "pd.vtk", hdr, data, 8, "disagree");
    snprintf(hdr, sizeof hdr, "%sPOINT_DATA 8\nSCALARS s unsigned_char\nLOOKUP_TABLE default\n", vh);
    bad_case("vtk truncated", "tr.vtk", hdr, data, 7, "truncated");
    bad_case("vtk trailing garbage", "tg.vtk", hdr, "\x07\x07\x07\x07\x07\x07\x07\x07garbage", 15,
             "disagree");
    snprintf(hdr, sizeof hdr, "%sPOINT_DATA 8\nSCALARS s double\nLOOKUP_TABLE default\n", vh);
    bad_case("vtk unsupported double", "dt.vtk", hdr, data, 64, "not supported");
    snprintf(hdr, sizeof hdr, "%sPOINT_DATA 8\nSCALARS s quad\nLOOKUP_TABLE default\n", vh);
    bad_case("vtk unknown scalar type", "ut.vtk", hdr, data, 8, "unknown SCALARS type");
    snprintf(hdr, sizeof hdr, "%sPOINT_DATA 8\nSCALARS s float\nLOOKUP_TABLE default\n", vh);
    unsigned char fbe[32];
    uint32_t u;
    for (int i = 0; i < 8; i++) {
        float f = i == 3 ? NAN : (float)i;
        memcpy(&u, &f, 4);
        for (int b = 0; b < 4; b++)
            fbe[4 * i + b] = (unsigned char)(u >> (8 * (3 - b)));
    }
    bad_case("vtk NaN", "nan.vtk", hdr, fbe, 32, "NaN");
    bad_case("vtk not STRUCTURED_POINTS", "pl.vtk",
             "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n", NULL, 0,
             "not supported");
    bad_case("vtk missing DIMENSIONS", "nd.vtk",
             "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nPOINT_DATA 1\n"
             "SCALARS s float\n1\n", NULL, 0, "missing required field 'DIMENSIONS'");
    bad_case("vtk bad encoding line", "be.vtk", "# vtk DataFile Version 3.0\nt\nEBCDIC\n", NULL, 0,
             "unknown encoding");
    bad_case("vtk not a vtk file", "nv.vtk", "hello\n", NULL, 0, "not a VTK");
    bad_case("vtk 0 dims", "zd.vtk",
             "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 0 1 1\n", NULL,
             0, "at least 1");
    bad_case("vtk ascii short", "as.vtk",
             "# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 1\n"
             "POINT_DATA 2\nSCALARS s short\n", "5\n", 2, "truncated");
}

/* A raw volume path:spec that must fail with keyword in a message naming spec.raw. */
static void bad_raw_spec(const char *path, const char *spec_tail, const char *keyword, const char *what)
{
    char spec[600];
    sf_volume v;
    sf_err e = {""};
    snprintf(spec, sizeof spec, "%s:%s", path, spec_tail);
    int rc = sf_volume_load_any(spec, &v, &e);
    if (rc == 0)
        sf_volume_free(&v);
    if (!bad_counted(bad_ok(rc, &e, "spec.raw", keyword)))
        check(0, "volume_bad_input", "%s: '%s'", what, e.msg);
}

/* An unknown extension; raw specs against a 100-byte file; raw data from memory. */
static void bad_other(const unsigned char *data)
{
    char path[512];
    bad_case("unknown extension", "vol.xyz", "whatever", NULL, 0, "unknown volume format");
    path_in(path, sizeof path, tmpdir, "spec.raw");
    write_file(path, data, 100, NULL, 0);
    bad_raw_spec(path, "4x4x4:uint8", "disagrees", "raw size vs dims");
    bad_raw_spec(path, "4x4:uint8", "NXxNYxNZ", "raw spec dims");
    bad_raw_spec(path, "4x4x4:int64", "type", "raw spec type");
    bad_raw_spec(path, "4x4x8:uint8", "truncated", "raw short");
    const int d0[3] = {0, 1, 1};
    sf_volume v;
    sf_err e = {""};
    int rc = sf_volume_decode_raw("mem-raw", data, 1, d0, SF_VOX_U8, 0, NULL, &v, &e);
    if (!bad_counted(bad_ok(rc, &e, "mem-raw", "at least 1")))
        check(0, "volume_bad_input", "raw zero dims: '%s'", e.msg);
}

/* Not multi-file: a data file name with a space in it. */
static void data_file_space(const unsigned char *data)
{
    char path[512];
    char dp[512];
    path_in(dp, sizeof dp, tmpdir, "my data.raw");
    write_file(dp, data, 8, NULL, 0);
    const char *hs[2] = {NH("sizes: 2 2 2\nencoding: raw\ndata file: my data.raw\n"),
                         "NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = my data.raw\n"};
    const char *names[2] = {"space.nhdr", "space.mhd"};
    for (int k = 0; k < 2; k++) {
        path_in(path, sizeof path, tmpdir, names[k]);
        write_file(path, hs[k], strlen(hs[k]), NULL, 0);
        sf_volume v;
        sf_err e = {""};
        int rc = sf_volume_load(path, &v, &e);
        check(rc == 0 && v.dims[2] == 2 && v.data[7] == 7, "volume_data_file_space",
              "%s naming 'my data.raw' loads (%s)", names[k], e.msg);
        if (rc == 0)
            sf_volume_free(&v);
    }
}

/* The checker itself must be able to fail: a good file, a wrong keyword, a
 * message without the file name are all rejected. */
static void bad_check_can_fail(const unsigned char *data)
{
    char path[512];
    path_in(path, sizeof path, tmpdir, "good.nrrd");
    write_file(path, NH("sizes: 2 2 2\nencoding: raw\n\n"), strlen(NH("sizes: 2 2 2\nencoding: raw\n\n")),
               data, 8);
    sf_volume v;
    sf_err e = {""};
    int rc = sf_volume_load(path, &v, &e);
    if (rc == 0)
        sf_volume_free(&v);
    sf_err other = {"elsewhere: truncated data"};
    sf_err twoline = {"good.nrrd: truncated\nsecond line"};
    check(!bad_ok(rc, &e, "good.nrrd", "") && !bad_ok(-1, &other, "good.nrrd", "truncated") &&
              !bad_ok(-1, &twoline, "good.nrrd", "truncated") &&
              bad_ok(-1, &(sf_err){"x/good.nrrd: truncated data"}, "good.nrrd", "truncated"),
          "volume_bad_input_wrong_variant",
          "the bad-input check rejects a good file, a message without the name, a two-line message");
}

static void test_bad(void)
{
    unsigned char data[4096];
    memset(data, 7, sizeof data);
    unsigned char z[256], zc[256];
    size_t zn = gzip_inputs(z, zc);
    bad_nrrd(data);
    bad_float();
    bad_gzip(z, zc, zn);
    bad_detached(data);
    bad_metaimage(data, zc, zn);
    bad_vtk(data);
    bad_other(data);
    data_file_space(data);
    check(bad_failed == 0, "volume_bad_input", "%d bad inputs (file and memory) each fail with one line "
          "naming the input and the problem; %d did not", bad_total, bad_failed);
    bad_check_can_fail(data);
}

/* The NRRD writer against the readers: float32 raw and gzip round-trip to the bit. */
/* The volume at bp (bd voxels) gzip-compressed by the NRRD writer: a box read
 * inflates it as a stream (several 1 MiB output chunks) and keeps only the box. */
static void gzip_box_stream(const char *bp, const int bd[3])
{
    char zp[512];
    path_in(zp, sizeof zp, tmpdir, "bigz.nrrd");
    sf_volume full, b;
    sf_err ze = {""};
    const int lo[3] = {3, 5, 10}, hi[3] = {77, 66, 55};
    long diff = -1, diff_shift = -1;
    long long br = -1;
    if (!sf_volume_load(bp, &full, &ze)) {
        if (!sf_volume_write_nrrd(zp, &full, 1, &ze) &&
            !sf_volume_load_box(zp, lo, hi, &b, &br, &ze)) {
            sf_volume zfull;
            long zd = -1;
            if (!sf_volume_load(zp, &zfull, &ze)) {
                const double one[3] = {1, 1, 1};
                zd = mismatches(&zfull, bd, one, full.data);
                sf_volume_free(&zfull);
            }
            check(zd == 0, "volume_load_gzip_chunks", "the whole gzip NRRD (several inflate "
                  "chunks) equals the raw one: %ld differ", zd);
            diff = diff_shift = 0;
            for (int z = lo[2]; z < hi[2]; z++)
                for (int y = lo[1]; y < hi[1]; y++)
                    for (int x = lo[0]; x < hi[0]; x++) {
                        float g = sf_volume_at(&b, x - lo[0], y - lo[1], z - lo[2]);
                        diff += g != sf_volume_at(&full, x, y, z);
                        diff_shift += g != sf_volume_at(&full, x, y + 1, z);
                    }
            sf_volume_free(&b);
        }
        sf_volume_free(&full);
    }
    struct stat zs;
    long long zsize = stat(zp, &zs) ? -1 : (long long)zs.st_size;
    check(diff == 0 && br > 0 && br < zsize, "volume_box_gzip_stream",
          "box [3,77)x[5,66)x[10,55) of a 1.34 MB gzip NRRD: %ld voxels differ from the full "
          "load; %lld compressed bytes read (file %lld) %s", diff, br, zsize, ze.msg);
    check(diff_shift > 1000, "volume_box_gzip_stream_wrong_variant",
          "against the region shifted by one row: %ld differ", diff_shift);
}

/* Larger than the loader's 1 MiB read chunk: 80x70x60 float32 = 1.34 MB, and a NaN
 * beyond the first chunk is reported at its own voxel. */
static void write_big_chunks(void)
{
    sf_err e = {""};
    const int bd[3] = {80, 70, 60};
    size_t nb = (size_t)bd[0] * bd[1] * bd[2];
    float *fv = malloc(nb * sizeof *fv);
    unsigned char *le = malloc(nb * 4);
    for (size_t i = 0; i < nb; i++) {
        fv[i] = (float)i * 0.25f - 1000.0f;
        uint32_t u;
        memcpy(&u, &fv[i], 4);
        for (int b = 0; b < 4; b++)
            le[4 * i + (size_t)b] = (unsigned char)(u >> (8 * b));
    }
    char bp[512], hdr[256];
    path_in(bp, sizeof bp, tmpdir, "big.nrrd");
    int hn = snprintf(hdr, sizeof hdr, "NRRD0004\ntype: float\ndimension: 3\nsizes: 80 70 60\n"
                      "endian: little\nencoding: raw\n\n");
    write_file(bp, hdr, (size_t)hn, le, nb * 4);
    sf_volume r;
    long bad = -2;
    if (!sf_volume_load(bp, &r, &e)) {
        const double one[3] = {1, 1, 1};
        bad = mismatches(&r, bd, one, fv);
        sf_volume_free(&r);
    }
    check(bad == 0, "volume_load_chunks", "80x70x60 float32 (1.34 MB, several read chunks): %ld "
          "voxels differ %s", bad, e.msg);
    gzip_box_stream(bp, bd);
    float nanv = NAN;
    uint32_t u;
    memcpy(&u, &nanv, 4);
    for (int b = 0; b < 4; b++)
        le[4 * 300000 + (size_t)b] = (unsigned char)(u >> (8 * b));
    write_file(bp, hdr, (size_t)hn, le, nb * 4);
    sf_err ne = {""};
    int rc = sf_volume_load(bp, &r, &ne);
    if (rc == 0)
        sf_volume_free(&r);
    /* voxel 300000 = (300000 % 80, 3750 % 70, 3750 / 70) = (0, 40, 53) */
    check(rc == -1 && strstr(ne.msg, "voxel (0,40,53) is NaN"), "volume_load_chunks_nan",
          "NaN at linear voxel 300000 (second 1 MiB chunk): %s", ne.msg);
    free(fv);
    free(le);
}

static void test_write(void)
{
    float vals[GN];
    gen_values(SF_VOX_F32, vals);
    const int dims[3] = {GX, GY, GZ};
    const double sp[3] = {0.1, 3.2, 1.0 / 3.0};
    unsigned char raw[GN * 4];
    encode(SF_VOX_F32, 0, vals, raw);
    sf_volume v;
    sf_err e = {""};
    if (sf_volume_decode_raw("vals", raw, sizeof raw, dims, SF_VOX_F32, 0, sp, &v, &e)) {
        check(0, "volume_write_nrrd", "%s", e.msg);
        return;
    }
    for (int gz = 0; gz < 2; gz++) {
        char path[512];
        path_in(path, sizeof path, tmpdir, gz ? "w.gz.nrrd" : "w.nrrd");
        sf_volume r;
        long bad = -2;
        if (!sf_volume_write_nrrd(path, &v, gz, &e) && !sf_volume_load(path, &r, &e)) {
            bad = mismatches(&r, dims, sp, vals);
            sf_volume_free(&r);
        }
        check(bad == 0, "volume_write_nrrd", "float32 %s NRRD written and read back: %ld voxels differ "
              "(spacing %.17g kept) %s", gz ? "gzip" : "raw", bad, sp[2], e.msg);
    }
    write_big_chunks();
    char path[512];
    path_in(path, sizeof path, tmpdir, "no/such/dir/w.nrrd");
    int rc = sf_volume_write_nrrd(path, &v, 0, &e);
    check(rc == -1 && strstr(e.msg, "w.nrrd") && strstr(e.msg, "cannot create"), "volume_write_nrrd_error",
          "%s", e.msg);
    sf_volume_free(&v);
}

int main(void)
{
    shared = getenv("SHARED_DATA");
    if (!shared || !*shared)
        shared = "../shared/data";
    snprintf(tmpdir, sizeof tmpdir, "build/tests/tmp-volume-XXXXXX");
    if (!mkdtemp(tmpdir)) {
        snprintf(tmpdir, sizeof tmpdir, "/tmp/sf-volume-XXXXXX");
        if (!mkdtemp(tmpdir)) {
            check(0, "volume_tmpdir", "cannot make a temporary directory: %s", strerror(errno));
            return check_exit();
        }
    }
    char real[300];
    const char *sd = shared;
    shared = rebuild_originals(real, sizeof real);
    test_real();
    test_shipped();
    shared = sd;
    test_generated();
    test_box_generated();
    test_bad();
    test_write();
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0)
        fprintf(stderr, "test_volume: could not remove %s\n", tmpdir);
    return check_exit();
}
