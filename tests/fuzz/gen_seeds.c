/* gen_seeds.c — writes the seed corpora of the fuzz targets.
 *
 * Usage: gen_seeds DIR — writes DIR/<target>/ for stream, nrrd, mhd, vtk and raw:
 * small valid inputs of every type, endianness and encoding each reader knows, and
 * a few near-misses (truncated, bad magic, a value out of range), so the fuzzer
 * starts from inputs that reach every branch. Scene seeds are the scenes/ INI files
 * files (copied by `make fuzz-seeds`). The committed tests/fuzz/corpus/ came from
 * here; `make fuzz-seeds` regenerates it. Seeds stay tiny: libFuzzer mutates small
 * inputs fastest.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <zlib.h>

#include "../deflate_buf.h" /* tests/, shared with test_volume.c */
#include "sf_frame.h"

static int write_bytes(const char *dir, const char *name, const unsigned char *buf, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *fp = fopen(path, "wb");
    if (!fp || fwrite(buf, 1, n, fp) != n || fclose(fp) != 0) {
        fprintf(stderr, "%s: cannot write\n", path);
        return -1;
    }
    return 0;
}

/* One valid frame of the given shape with a deterministic pixel pattern that
 * respects C <= 1-T (volume) so the seeds are realistic semiframes. */
static int seed(const char *dir, const char *name, int width, int height, int w, sf_mode mode,
                int damage)
{
    sf_frame f;
    sf_err err;
    if (sf_frame_init(&f, width, height, w, mode, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return -1;
    }
    f.block = mode == SF_MODE_Z ? 3 : -1;
    for (int a = 0; a < 3; a++)
        f.hi[a] = 4 + a;
    uint32_t m = sf_max(w);
    for (size_t i = 0; i < sf_frame_pixels(&f); i++) {
        uint32_t *p = f.px + i * SF_LANES;
        uint32_t t = (uint32_t)((i * 2654435761u) % (m + 1u));
        p[3] = t;
        for (int c = 0; c < 3; c++)
            p[c] = (m - t) >> c;
    }
    size_t n = sf_stream_size(&f);
    unsigned char *buf = malloc(n);
    int rc = -1;
    if (buf && sf_stream_encode(&f, buf, n, &err) == 0) {
        if (damage == 1)
            n -= 1; /* truncated by one byte */
        else if (damage == 2)
            buf[0] = 'X'; /* bad magic */
        else if (damage == 3)
            buf[SF_STREAM_HEADER + 1] = 0xff; /* lane 0 high byte: above 2^12-1 */
        rc = write_bytes(dir, name, buf, n);
    }
    free(buf);
    sf_frame_free(&f);
    return rc;
}

/* A text header followed by binary voxel bytes, as one seed file. */
static int header_seed(const char *dir, const char *name, const char *header, const void *body, size_t n)
{
    size_t h = strlen(header);
    unsigned char *buf = malloc(h + n + 1);
    if (!buf)
        return -1;
    memcpy(buf, header, h);
    if (n)
        memcpy(buf + h, body, n);
    int rc = write_bytes(dir, name, buf, h + n);
    free(buf);
    return rc;
}

static const char *subdir(const char *dir, const char *target, char *buf, size_t len)
{
    snprintf(buf, len, "%s/%s", dir, target);
    mkdir(buf, 0777);
    return buf;
}

static int volume_seeds(const char *dir)
{
    char d[4096];
    static const unsigned char u8[8] = {0, 1, 2, 3, 250, 251, 254, 255};
    static const unsigned char u16be[8] = {0x00, 0x01, 0x12, 0x34, 0xff, 0xfe, 0x0f, 0x56};
    float f32[4] = {0.0f, 1.5f, -2.25f, 1e6f};
    unsigned char z[256];
    size_t zn;
    char hdr[1024];
    int rc = 0;

    subdir(dir, "nrrd", d, sizeof d);
    rc |= header_seed(d, "uchar_raw.nrrd", "NRRD0004\n# seed\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n", u8, 8);
    rc |= header_seed(d, "ushort_be.nrrd",
                      "NRRD0005\ntype: ushort\ndimension: 3\nsizes: 2 1 2\nendian: big\nspacings: 1 2 0.5\n"
                      "encoding: raw\n\n", u16be, 8);
    rc |= header_seed(d, "float_ascii.nrrd",
                      "NRRD0004\ntype: float\ndimension: 3\nsizes: 2 2 1\nencoding: ascii\n\n", "1 2.5 -3 4e2\n", 13);
    rc |= header_seed(d, "short_dirs.nrrd",
                      "NRRD0005\ntype: short\ndimension: 3\nspace: left-posterior-superior\nsizes: 2 2 1\n"
                      "space directions: (1,0,0) (0,2,0) (0,0,3)\nendian: little\nencoding: raw\n\n", u16be, 8);
    zn = deflate_buf(u16be, 8, z, sizeof z, 1);
    rc |= header_seed(d, "ushort_gzip.nrrd",
                      "NRRD0004\ntype: ushort\ndimension: 3\nsizes: 1 2 2\nendian: little\nencoding: gzip\n\n", z, zn);
    rc |= header_seed(d, "detached.nrrd",
                      "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: raw\ndata file: vol.raw\n\n", NULL, 0);

    subdir(dir, "mhd", d, sizeof d);
    rc |= header_seed(d, "uchar_local.mha",
                      "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\n"
                      "ElementSpacing = 1 1 2\nElementDataFile = LOCAL\n", u8, 8);
    rc |= header_seed(d, "short_msb.mha",
                      "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = True\n"
                      "DimSize = 2 2 1\nElementType = MET_SHORT\nElementDataFile = LOCAL\n", u16be, 8);
    zn = deflate_buf((const unsigned char *)f32, sizeof f32, z, sizeof z, 0);
    snprintf(hdr, sizeof hdr,
             "ObjectType = Image\nNDims = 3\nDimSize = 4 1 1\nElementType = MET_FLOAT\nCompressedData = True\n"
             "CompressedDataSize = %zu\nElementDataFile = LOCAL\n", zn);
    rc |= header_seed(d, "float_zlib.mha", hdr, z, zn);
    rc |= header_seed(d, "detached.mhd",
                      "ObjectType = Image\nNDims = 3\nDimSize = 64 64 93\nElementType = MET_USHORT\n"
                      "HeaderSize = -1\nElementDataFile = vol.raw\n", NULL, 0);

    subdir(dir, "vtk", d, sizeof d);
    rc |= header_seed(d, "uchar_binary.vtk",
                      "# vtk DataFile Version 3.0\nseed\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 2\n"
                      "SPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 8\nSCALARS s unsigned_char 1\nLOOKUP_TABLE default\n",
                      u8, 8);
    rc |= header_seed(d, "short_binary.vtk",
                      "# vtk DataFile Version 2.0\nseed\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 2 1\n"
                      "ASPECT_RATIO 1 1 2\nPOINT_DATA 4\nSCALARS s short\nLOOKUP_TABLE default\n", u16be, 8);
    rc |= header_seed(d, "float_ascii.vtk",
                      "# vtk DataFile Version 3.0\nseed\nASCII\n\nDATASET STRUCTURED_POINTS\nDIMENSIONS 2 1 2\n"
                      "ORIGIN 0 0 0\nSPACING 0.5 1 1\nPOINT_DATA 4\nSCALARS v float 1\nLOOKUP_TABLE default\n"
                      "1.0 -2 3.5e1 0\n", NULL, 0);

    subdir(dir, "raw", d, sizeof d);
    rc |= header_seed(d, "uint8.raw", "vol.raw:2x2x2:uint8\n", u8, 8);
    rc |= header_seed(d, "uint16be.raw", "vol.raw:2x1x2:uint16be:1x1x2.5\n", u16be, 8);
    rc |= header_seed(d, "int16.raw", "dir/vol.raw:2x2x1:int16\n", u16be, 8);
    rc |= header_seed(d, "float32.raw", "vol.raw:4x1x1:float32:1x1x1\n", f32, sizeof f32);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc != 2 || strcmp(argv[1], "--help") == 0) {
        fprintf(argc == 2 ? stdout : stderr, "usage: gen_seeds DIR\nwrites the fuzz seed corpora into DIR/<target>/\n");
        return argc == 2 ? 0 : 2;
    }
    char d[4096];
    subdir(argv[1], "stream", d, sizeof d);
    int rc = 0;
    rc |= seed(d, "vol_w8_1x1.sfs", 1, 1, 8, SF_MODE_VOLUME, 0);
    rc |= seed(d, "vol_w12_3x2.sfs", 3, 2, 12, SF_MODE_VOLUME, 0);
    rc |= seed(d, "z_w16_2x2.sfs", 2, 2, 16, SF_MODE_Z, 0);
    rc |= seed(d, "vol_w24_2x1.sfs", 2, 1, 24, SF_MODE_VOLUME, 0);
    rc |= seed(d, "bad_truncated.sfs", 2, 2, 16, SF_MODE_VOLUME, 1);
    rc |= seed(d, "bad_magic.sfs", 1, 1, 8, SF_MODE_VOLUME, 2);
    rc |= seed(d, "bad_lane_w12.sfs", 1, 1, 12, SF_MODE_VOLUME, 3);
    rc |= volume_seeds(argv[1]);
    return rc ? 1 : 0;
}
