/* fuzz_nifti.c — libFuzzer target for the NIfTI reader (volume/volume_nifti.c, headers
 * through nifticlib): NIfTI-1 and NIfTI-2 single files, plain or gzip-compressed (the
 * content decides), decoded from memory, reoriented to RAS and scaled. Contract in
 * fuzz_volume.h. */
#include "fuzz_volume.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_volume_input(SF_VOL_NIFTI, "fuzz.nii", NULL, data, size);
}
