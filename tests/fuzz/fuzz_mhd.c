/* fuzz_mhd.c — libFuzzer target for the MetaImage reader (volume/volume_mhd.c):
 * .mha with LOCAL data (raw or zlib CompressedData) decoded from memory, and the
 * same bytes parsed as a detached .mhd header. Contract in fuzz_volume.h. */
#include "fuzz_volume.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_volume_input(SF_VOL_MHD, "fuzz.mha", "fuzz.mhd", data, size);
}
