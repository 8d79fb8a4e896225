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
#include "sf_opt.h"
#include "sf_png.h"
#include "sf_synth.h"
#include "sf_volume.h"

static struct {
    const char *synth, *size, *slice, *out, *box, *nifti, *dicom, *type, *axes;
    int gzip, progress, nifti2, level;
    double slope, inter;
} o = {.level = -1, .slope = 1};

static const sf_opt opts[] = {
    {"synth", 0, SF_OPT_STR, &o.synth, "KIND[:k=v,...]",
     "a synthetic volume: marschner-lobb (fm, alpha), shepp-logan, shells (n)\nor ramp (a, b, c, d)", 0, 0, NULL},
    {"size", 0, SF_OPT_STR, &o.size, "NXxNYxNZ", "with --synth: its voxels", 0, 0, NULL},
    {"box", 0, SF_OPT_STR, &o.box, "X0,Y0,Z0,X1,Y1,Z1",
     "read only voxels [X0,X1)x[Y0,Y1)x[Z0,Z1) and report the bytes read", 0, 0, NULL},
    {"slice-png", 0, SF_OPT_STR, &o.slice, "Z:OUT.png", "write slice Z as a 16-bit grey PNG, value range -> 0..65535",
     0, 0, NULL},
    {"write-nrrd", 0, SF_OPT_STR, &o.out, "OUT.nrrd", "write the (box of the) volume as float32 NRRD", 0, 0, NULL},
    {"gzip", 0, SF_OPT_FLAG, &o.gzip, NULL, "with --write-nrrd: gzip encoding", 0, 0, NULL},
    {"write-nifti", 0, SF_OPT_STR, &o.nifti, "OUT.nii[.gz]", "write the volume as NIfTI-1 (nifticlib)", 0, 0, NULL},
    {"nifti2", 0, SF_OPT_FLAG, &o.nifti2, NULL, "with --write-nifti: NIfTI-2", 0, 0, NULL},
    {"write-dicom", 0, SF_OPT_STR, &o.dicom, "DIR", "write the volume as a DICOM series, one file per slice (GDCM)", 0, 0,
     NULL},
    {"type", 0, SF_OPT_STR, &o.type, "TYPE",
     "stored type for --write-*: uint8 uint16 int16 float32 (default float32;\nDICOM: uint16); every value must be exact",
     0, 0, NULL},
    {"axes", 0, SF_OPT_STR, &o.axes, "XYZ",
     "NIfTI/DICOM: where the file's axes point, RAS letters (default RAS;\ne.g. LPS stores x and y reversed)", 0, 0,
     NULL},
    {"intercept", 0, SF_OPT_DOUBLE, &o.inter, "B",
     "NIfTI/DICOM: store value - B and name B as the intercept\n(scl_inter, Rescale Intercept)", -1e30, 1e30, NULL},
    {"level", 0, SF_OPT_INT, &o.level, "N", "with --write-nrrd --gzip and a --type: zlib level 1..9", 1, 9, NULL},
    {"progress", 0, SF_OPT_FLAG, &o.progress, NULL, "phase lines on stderr even when it is not a terminal", 0, 0,
     NULL},
    {0},
};

static const sf_cmd cmd = {"volume_info", "[options] VOLUME | --synth KIND --size NXxNYxNZ",
                           "Print a volume's header and voxel statistics (formats: docs/volumes.md).\n"
                           "VOLUME is a .nrrd .nhdr .mhd .mha .vtk .nii .nii.gz .dcm file, a directory\n"
                           "holding one DICOM series, or raw data as\n"
                           "PATH:NXxNYxNZ:TYPE[:SXxSYxSZ], TYPE uint8 uint16 int16 float32 (+be for big-endian).\n",
                           opts, 0, 1, NULL, NULL};

static void phase(const char *what, const char *name)
{
    if (o.progress)
        fprintf(stderr, "semiframe volume_info: %s %s\n", what, name);
}

/* The volume: generated, or read (whole or a box); the header into *info when read. */
static int load(const char *vol, sf_volume *v, sf_volume_info *info, int *have_info, long long *bytes, sf_err *err)
{
    int lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
    char tail;
    if (o.box && sscanf(o.box, "%d,%d,%d,%d,%d,%d%c", &lo[0], &lo[1], &lo[2], &hi[0], &hi[1], &hi[2], &tail) != 6)
        return sf_err_set(err, "--box '%s': expected X0,Y0,Z0,X1,Y1,Z1", o.box);
    if (o.synth) {
        sf_synth s;
        int d[3];
        if (!o.size || sscanf(o.size, "%dx%dx%d%c", &d[0], &d[1], &d[2], &tail) != 3)
            return sf_err_set(err, "--size '%s': expected NXxNYxNZ", o.size ? o.size : "");
        if (o.box)
            return sf_err_set(err, "--box applies to files, not synthetic volumes");
        phase("generating", o.synth);
        return sf_synth_parse(o.synth, &s, err) || sf_synth_make(&s, d, v, err) ? -1 : 0;
    }
    const char *slash = strrchr(vol, '/');
    int raw = strchr(slash ? slash : vol, ':') != NULL;
    if (raw ? sf_volume_parse_raw_spec(vol, info, err) : sf_volume_probe(vol, info, err))
        return -1;
    *have_info = 1;
    phase("reading", vol);
    if (o.box ? sf_volume_load_box_info(info, lo, hi, v, bytes, err) : sf_volume_load_info(info, v, err))
        return -1;
    snprintf(v->name, sizeof v->name, "%s", vol);
    return 0;
}

static void report(const sf_volume *v, const sf_volume_info *info, int have_info, long long bytes)
{
    static const char *const enc[] = {"raw", "gzip", "ascii"};
    printf("volume   %s\n", v->name);
    if (have_info) {
        char fmt[32];
        if (info->format == SF_VOL_NIFTI)
            snprintf(fmt, sizeof fmt, "NIfTI-%d", info->version);
        else if (info->format == SF_VOL_DICOM)
            snprintf(fmt, sizeof fmt, "DICOM, %d slice file%s", info->version, info->version == 1 ? "" : "s");
        else
            snprintf(fmt, sizeof fmt, "%s", sf_volume_format_name(info->format));
        printf("format   %s, %s, %s%s\n", fmt, sf_voxel_type_name(info->type), enc[info->encoding],
               sf_voxel_size(info->type) > 1 && info->encoding != SF_ENC_ASCII
                   ? (info->big_endian ? ", big-endian" : ", little-endian")
                   : "");
        printf("file     %s (%s, voxels at byte %lld)\n", info->data_path, info->attached ? "attached" : "detached",
               info->data_offset);
        printf("dims     %d x %d x %d\n", info->dims[0], info->dims[1], info->dims[2]);
        printf("origin   %g %g %g (informational)\n", info->origin[0], info->origin[1], info->origin[2]);
        if (info->format == SF_VOL_NIFTI || info->format == SF_VOL_DICOM) {
            printf("axes     file %d x %d x %d, axes %s (from %s) -> RAS: x = file %c%s, y = file %c%s, z = file %c%s; "
                   "oblique %.3g deg\n",
                   info->file_dims[0], info->file_dims[1], info->file_dims[2],
                   info->file_axes[0] ? info->file_axes : "not stated", info->xform, "ijk"[info->perm[0]],
                   info->flip[0] ? " reversed" : "", "ijk"[info->perm[1]], info->flip[1] ? " reversed" : "",
                   "ijk"[info->perm[2]], info->flip[2] ? " reversed" : "", info->oblique_deg);
            if (info->scaled || info->slope != 1 || info->inter != 0)
                printf("rescale  value = %g * stored + %g%s\n", info->slope, info->inter,
                       info->format == SF_VOL_DICOM ? " (the first slice's; each slice its own)" : "");
        }
    }
    size_t n = (size_t)v->dims[0] * v->dims[1] * v->dims[2];
    double sum = 0;
    for (size_t i = 0; i < n; i++)
        sum += v->data[i];
    if (o.box)
        printf("box      [%d,%d) x [%d,%d) x [%d,%d), %lld bytes read\n", v->lo[0], v->lo[0] + v->dims[0],
               v->lo[1], v->lo[1] + v->dims[1], v->lo[2], v->lo[2] + v->dims[2], bytes);
    printf("voxels   %d x %d x %d = %zu\n", v->dims[0], v->dims[1], v->dims[2], n);
    printf("spacing  %g %g %g\n", v->spacing[0], v->spacing[1], v->spacing[2]);
    printf("range    %.9g .. %.9g, mean %.9g\n", v->vmin, v->vmax, sum / (double)n);
}

static int write_slice(const sf_volume *v, sf_err *err)
{
    char path[4096];
    int z;
    if (sscanf(o.slice, "%d:%4095s", &z, path) != 2 || z < 0 || z >= v->dims[2])
        return sf_err_set(err, "--slice-png '%s': expected Z:OUT.png with Z in 0..%d", o.slice, v->dims[2] - 1);
    size_t w = (size_t)v->dims[0], h = (size_t)v->dims[1];
    uint16_t *px = malloc(w * h * sizeof *px);
    if (!px)
        return sf_err_set(err, "--slice-png: out of memory");
    double span = v->vmax > v->vmin ? v->vmax - v->vmin : 1;
    for (size_t y = 0; y < h; y++)
        for (size_t x = 0; x < w; x++) {
            double t = (sf_volume_at(v, (int)x, (int)y, z) - v->vmin) / span;
            /* Row 0 of the PNG is the top: put voxel row y = max there, so +y is up. */
            px[(h - 1 - y) * w + x] = (uint16_t)(t * 65535.0 + 0.5);
        }
    phase("writing", path);
    int rc = sf_png_write(path, (int)w, (int)h, 1, 16, px, err);
    free(px);
    return rc;
}

int main(int argc, char **argv)
{
    const char *args[argc > 0 ? argc : 1];
    int nargs, rc = sf_opt_parse(&cmd, argc, argv, args, &nargs);
    if (rc)
        return sf_opt_exit(rc);
    if ((nargs == 1) == !!o.synth)
        return sf_opt_usage_error(&cmd, "give one VOLUME or --synth (--help)");
    o.progress = o.progress || isatty(2);
    sf_volume v;
    sf_err err = {""};
    sf_volume_info info;
    int have_info = 0;
    long long bytes = -1;
    if (load(nargs ? args[0] : NULL, &v, &info, &have_info, &bytes, &err))
        return sf_opt_fail(&cmd, &err);
    report(&v, &info, have_info, bytes);
    if (o.slice && write_slice(&v, &err))
        rc = sf_opt_fail(&cmd, &err);
    sf_write_opts w;
    sf_write_opts_default(&w);
    if ((o.out || o.nifti || o.dicom) && (o.type || o.dicom)) {
        static const char *const names[] = {"uint8", "uint16", "int16", "float32"};
        const char *t = o.type ? o.type : "uint16";
        int k = 0;
        while (k < 4 && strcmp(t, names[k]))
            k++;
        if (k == 4) {
            sf_volume_free(&v);
            return sf_opt_usage_error(&cmd, "--type: uint8, uint16, int16 or float32");
        }
        w.type = (sf_voxel_type)k;
    }
    w.axes = o.axes;
    w.inter = o.inter;
    w.nifti_version = o.nifti2 ? 2 : 1;
    if (o.out) {
        phase("writing", o.out);
        w.gzip_level = o.gzip ? (o.level > 0 ? o.level : 1) : 0;
        if (o.type ? sf_volume_write_nrrd_opts(o.out, &v, &w, &err) : sf_volume_write_nrrd(o.out, &v, o.gzip, &err))
            rc = sf_opt_fail(&cmd, &err);
    }
    if (o.nifti) {
        phase("writing", o.nifti);
        if (sf_volume_write_nifti(o.nifti, &v, &w, &err))
            rc = sf_opt_fail(&cmd, &err);
    }
    if (o.dicom) {
        phase("writing", o.dicom);
        if (sf_volume_write_dicom(o.dicom, &v, &w, &err))
            rc = sf_opt_fail(&cmd, &err);
    }
    sf_volume_free(&v);
    return rc;
}
