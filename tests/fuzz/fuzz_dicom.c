/* fuzz_dicom.c — libFuzzer target for the DICOM reader (volume/volume_dicom.c over the
 * GDCM shim volume/volume_dicom_gdcm.cpp): one DICOM file from memory (GDCM reads it
 * from a stream), its tags checked, its pixels decoded, rescaled and reoriented.
 * GDCM is Debian's build, not instrumented: the fuzzer sees coverage in the project's
 * code only, and ASan sees GDCM's allocations but not its reads. Contract in
 * fuzz_volume.h. */
#include "fuzz_volume.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_volume_input(SF_VOL_DICOM, "fuzz.dcm", NULL, data, size);
}
