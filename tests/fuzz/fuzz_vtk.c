/* fuzz_vtk.c — libFuzzer target for the VTK legacy STRUCTURED_POINTS reader
 * (volume/volume_vtk.c), BINARY and ASCII, decoded from memory. Contract in
 * fuzz_volume.h. */
#include "fuzz_volume.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return fuzz_volume_input(SF_VOL_VTK, "fuzz.vtk", NULL, data, size);
}
