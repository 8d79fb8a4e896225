/* fuzz_nrrd.c — libFuzzer target for the NRRD reader (volume/volume_nrrd.c):
 * attached .nrrd (raw, gzip, ascii encodings) decoded from memory, and the same
 * bytes parsed as a detached .nhdr header. Contract in fuzz_volume.h. */
#include "fuzz_volume.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_volume_input(SF_VOL_NRRD, "fuzz.nrrd", "fuzz.nhdr", data, size);
}
