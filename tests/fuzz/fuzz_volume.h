/* fuzz_volume.h — the body shared by the volume-format fuzz targets (fuzz_nrrd.c,
 * fuzz_mhd.c, fuzz_vtk.c): one header parse and one whole-file decode per input,
 * with the contract of renderer/sf_volume.h checked on the result.
 *
 * Contract: failure = one line naming the input, nothing left allocated; success =
 * dims >= 1 with a product below SF_VOLUME_MAX_VOXELS, positive finite spacing,
 * every voxel finite and inside [vmin, vmax]. The detached-header name (.nhdr,
 * .mhd) is fed to the header parser only: decoding from memory cannot follow a
 * data file name, and the fuzzer must never open files the input names.
 */
#ifndef SF_FUZZ_VOLUME_H
#define SF_FUZZ_VOLUME_H

#include <math.h>

#include "fuzz_common.h"
#include "sf_volume.h"

static inline void fuzz_check_volume(const sf_volume *v)
{
    size_t n = 1;
    for (int a = 0; a < 3; a++) {
        fuzz_require(v->dims[a] >= 1, "decoded volume has a dimension below 1");
        fuzz_require(isfinite(v->spacing[a]) && v->spacing[a] > 0, "decoded volume has bad spacing");
        n *= (size_t)v->dims[a];
    }
    fuzz_require(n <= SF_VOLUME_MAX_VOXELS, "decoded volume larger than the limit");
    fuzz_require(v->data != NULL, "decoded volume without data");
    fuzz_require(v->vmin <= v->vmax, "decoded volume with vmin > vmax");
    for (size_t i = 0; i < n; i++) {
        fuzz_require(isfinite(v->data[i]), "decoded volume holds NaN or Inf");
        fuzz_require(v->data[i] >= v->vmin && v->data[i] <= v->vmax, "voxel outside [vmin, vmax]");
    }
}

/* Parse the header as each given name (attached and detached variants), then
 * decode the whole buffer as the attached one. */
static inline int fuzz_volume_input(sf_volume_format fmt, const char *attached, const char *detached,
                                    const uint8_t *data, size_t size)
{
    const char *names[2] = {attached, detached};
    for (int k = 0; k < 2; k++) {
        if (!names[k])
            continue;
        sf_volume_info info;
        sf_err err;
        err.msg[0] = '\0';
        if (sf_volume_parse_header(fmt, names[k], data, size, &info, &err) != 0)
            fuzz_check_message(&err, names[k]);
        else
            for (int a = 0; a < 3; a++)
                fuzz_require(info.dims[a] >= 1, "parsed header has a dimension below 1");
    }
    sf_volume v;
    sf_err err;
    err.msg[0] = '\0';
    memset(&v, 0, sizeof v);
    if (sf_volume_decode(attached, data, size, &v, &err) != 0) {
        fuzz_check_message(&err, attached);
        fuzz_require(v.data == NULL, "failed decode left voxels allocated");
        return 0;
    }
    fuzz_check_volume(&v);
    sf_volume_free(&v);
    return 0;
}

#endif
