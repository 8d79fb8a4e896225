/* fuzz_raw.c — libFuzzer target for raw volumes (volume/volume_raw.c): the
 * command-line spec "PATH:NXxNYxNZ:TYPE[be][:SXxSYxSZ]" (sf_volume_parse_raw_spec)
 * is the input's first line; when it parses, the rest of the input is decoded as
 * raw voxels of those dims and type (sf_volume_decode_raw). Contract as for the
 * other volume formats (fuzz_volume.h); the spec parser must also never accept
 * dims below 1 or a type outside the four. */
#include "fuzz_volume.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const uint8_t *nl = memchr(data, '\n', size);
    size_t line = nl ? (size_t)(nl - data) : size;
    char *spec = malloc(line + 1);
    fuzz_require(spec != NULL, "out of memory");
    memcpy(spec, data, line);
    spec[line] = '\0';
    if (strlen(spec) != line) { /* an embedded NUL: not a command-line string */
        free(spec);
        return 0;
    }
    sf_volume_info info;
    sf_err err;
    err.msg[0] = '\0';
    int rc = sf_volume_parse_raw_spec(spec, &info, &err);
    if (rc != 0) {
        fuzz_require(err.msg[0] != '\0' && strchr(err.msg, '\n') == NULL, "spec failure without a one-line message");
        free(spec);
        return 0;
    }
    free(spec);
    for (int a = 0; a < 3; a++)
        fuzz_require(info.dims[a] >= 1, "raw spec accepted a dimension below 1");
    fuzz_require(info.type == SF_VOX_U8 || info.type == SF_VOX_U16 || info.type == SF_VOX_I16 ||
                     info.type == SF_VOX_F32, "raw spec accepted an unknown type");
    const uint8_t *body = nl ? nl + 1 : data + size;
    size_t blen = (size_t)(data + size - body);
    sf_volume v;
    memset(&v, 0, sizeof v);
    err.msg[0] = '\0';
    if (sf_volume_decode_raw("fuzz.raw", body, blen, info.dims, info.type, info.big_endian, info.spacing, &v,
                             &err) != 0) {
        fuzz_check_message(&err, "fuzz.raw");
        fuzz_require(v.data == NULL, "failed decode left voxels allocated");
        return 0;
    }
    fuzz_check_volume(&v);
    sf_volume_free(&v);
    return 0;
}
