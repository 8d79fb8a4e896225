/* volume_info.c — `semiframe volume_info`: open a volume the way the renderer
 * will (file by extension, raw spec, or a synthetic volume), print what its header
 * says and what its voxels hold, and optionally read only a box, export a slice as a
 * 16-bit PNG or write the volume as NRRD. The command-line face of the readers: a
 * bad file gives the reader's one-line message and exit status 1.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sf_err.h"
#include "sf_png.h"
#include "sf_synth.h"
#include "sf_volume.h"

static void usage(FILE *fp)
{
    fprintf(fp,
            "usage: semiframe volume_info [options] VOLUME\n"
            "       semiframe volume_info [options] --synth KIND[:k=v,...] --size NXxNYxNZ\n"
            "Print a volume's header and voxel statistics (formats: docs/volumes.md).\n"
            "\n"
            "VOLUME is a .nrrd .nhdr .mhd .mha .vtk file, or raw data as\n"
            "PATH:NXxNYxNZ:TYPE[:SXxSYxSZ], TYPE uint8 uint16 int16 float32 (+be for big-endian).\n"
            "KIND is marschner-lobb (fm, alpha), shepp-logan, shells (n) or ramp (a, b, c, d).\n"
            "\n"
            "  --box X0,Y0,Z0,X1,Y1,Z1  read only voxels [X0,X1)x[Y0,Y1)x[Z0,Z1) and report the\n"
            "                           bytes read\n"
            "  --slice-png Z:OUT.png    write slice Z as a 16-bit grey PNG, value range -> 0..65535\n"
            "  --write-nrrd OUT.nrrd    write the (box of the) volume as float32 NRRD\n"
            "  --gzip                   with --write-nrrd: gzip encoding\n"
            "  --progress               phase lines on stderr even when it is not a terminal\n"
            "  --help                   this text\n"
            "Exit status 0 on success, 1 on a bad volume or option (one line on stderr).\n");
}

static int progress;

static void phase(const char *what, const char *name)
{
    if (progress)
        fprintf(stderr, "volume_info: %s %s\n", what, name);
}

int main(int argc, char **argv)
{
    const char *vol = NULL, *synth = NULL, *size = NULL, *slice = NULL, *out = NULL, *box = NULL;
    int gzip = 0;
    progress = isatty(2);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        int need = !strcmp(a, "--box") || !strcmp(a, "--slice-png") || !strcmp(a, "--write-nrrd") ||
                   !strcmp(a, "--synth") || !strcmp(a, "--size");
        if (need && i + 1 >= argc) {
            fprintf(stderr, "volume_info: %s: needs a value\n", a);
            return 1;
        }
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--box"))
            box = argv[++i];
        else if (!strcmp(a, "--slice-png"))
            slice = argv[++i];
        else if (!strcmp(a, "--write-nrrd"))
            out = argv[++i];
        else if (!strcmp(a, "--synth"))
            synth = argv[++i];
        else if (!strcmp(a, "--size"))
            size = argv[++i];
        else if (!strcmp(a, "--gzip"))
            gzip = 1;
        else if (!strcmp(a, "--progress"))
            progress = 1;
        else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "volume_info: %s: unknown option (see --help)\n", a);
            return 1;
        } else if (vol) {
            fprintf(stderr, "volume_info: %s: only one volume may be given\n", a);
            return 1;
        } else
            vol = a;
    }
    if (!vol == !synth) {
        fprintf(stderr, "volume_info: give one VOLUME or --synth (see --help)\n");
        return 1;
    }

    sf_volume v;
    sf_err err = {""};
    sf_volume_info info;
    int have_info = 0;
    long long bytes = -1;
    int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    if (box && sscanf(box, "%d,%d,%d,%d,%d,%d", &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2]) != 6) {
        fprintf(stderr, "volume_info: --box '%s': expected X0,Y0,Z0,X1,Y1,Z1\n", box);
        return 1;
    }
    if (synth) {
        sf_synth s;
        int d[3];
        char tail;
        if (!size || sscanf(size, "%dx%dx%d%c", &d[0], &d[1], &d[2], &tail) != 3) {
            fprintf(stderr, "volume_info: --size '%s': expected NXxNYxNZ\n", size ? size : "");
            return 1;
        }
        if (box) {
            fprintf(stderr, "volume_info: --box applies to files, not synthetic volumes\n");
            return 1;
        }
        phase("generating", synth);
        if (sf_synth_parse(synth, &s, &err) || sf_synth_make(&s, d, &v, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
    } else {
        const char *slash = strrchr(vol, '/');
        int raw = strchr(slash ? slash : vol, ':') != NULL;
        int rc = raw ? sf_volume_parse_raw_spec(vol, &info, &err) : sf_volume_probe(vol, &info, &err);
        if (rc) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
        have_info = 1;
        phase("reading", vol);
        rc = box ? sf_volume_load_box_info(&info, lo, hi, &v, &bytes, &err)
                 : sf_volume_load_info(&info, &v, &err);
        if (rc) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
        snprintf(v.name, sizeof v.name, "%s", vol);
    }

    static const char *const fmt[] = {"NRRD", "MetaImage", "VTK legacy", "raw"};
    static const char *const enc[] = {"raw", "gzip", "ascii"};
    printf("volume   %s\n", v.name);
    if (have_info) {
        printf("format   %s, %s, %s%s\n", fmt[info.format], sf_voxel_type_name(info.type), enc[info.encoding],
               sf_voxel_size(info.type) > 1 && info.encoding != SF_ENC_ASCII
                   ? (info.big_endian ? ", big-endian" : ", little-endian")
                   : "");
        printf("file     %s (%s, voxels at byte %lld)\n", info.data_path, info.attached ? "attached" : "detached",
               info.data_offset);
        printf("dims     %d x %d x %d\n", info.dims[0], info.dims[1], info.dims[2]);
        printf("origin   %g %g %g (informational)\n", info.origin[0], info.origin[1], info.origin[2]);
    }
    size_t n = (size_t)v.dims[0] * v.dims[1] * v.dims[2];
    double sum = 0;
    for (size_t i = 0; i < n; i++)
        sum += v.data[i];
    if (box)
        printf("box      [%d,%d) x [%d,%d) x [%d,%d), %lld bytes read\n", v.lo[0], v.lo[0] + v.dims[0],
               v.lo[1], v.lo[1] + v.dims[1], v.lo[2], v.lo[2] + v.dims[2], bytes);
    printf("voxels   %d x %d x %d = %zu\n", v.dims[0], v.dims[1], v.dims[2], n);
    printf("spacing  %g %g %g\n", v.spacing[0], v.spacing[1], v.spacing[2]);
    printf("range    %.9g .. %.9g, mean %.9g\n", v.vmin, v.vmax, sum / (double)n);

    int status = 0;
    if (slice) {
        char path[4096];
        int z;
        if (sscanf(slice, "%d:%4095s", &z, path) != 2 || z < 0 || z >= v.dims[2]) {
            fprintf(stderr, "volume_info: --slice-png '%s': expected Z:OUT.png with Z in 0..%d\n", slice,
                    v.dims[2] - 1);
            status = 1;
        } else {
            size_t w = (size_t)v.dims[0], h = (size_t)v.dims[1];
            uint16_t *px = malloc(w * h * sizeof *px);
            double span = v.vmax > v.vmin ? v.vmax - v.vmin : 1;
            for (size_t y = 0; px && y < h; y++)
                for (size_t x = 0; x < w; x++) {
                    double t = (sf_volume_at(&v, (int)x, (int)y, z) - v.vmin) / span;
                    /* Row 0 of the PNG is the top: put voxel row y = max there, so +y is up. */
                    px[(h - 1 - y) * w + x] = (uint16_t)(t * 65535.0 + 0.5);
                }
            phase("writing", path);
            if (!px || sf_png_write(path, (int)w, (int)h, 1, 16, px, &err)) {
                fprintf(stderr, "%s\n", px ? err.msg : "volume_info: out of memory");
                status = 1;
            }
            free(px);
        }
    }
    if (out) {
        phase("writing", out);
        if (sf_volume_write_nrrd(out, &v, gzip, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            status = 1;
        }
    }
    sf_volume_free(&v);
    return status;
}
