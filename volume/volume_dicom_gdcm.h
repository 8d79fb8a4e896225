/* volume_dicom_gdcm.h — the C face of volume/volume_dicom_gdcm.cpp, the one C++ file
 * of the volume layer: GDCM reads a DICOM file (from disk or memory) and writes one
 * slice. Everything that decides anything (which tags, their meaning, sorting,
 * checks, conversion) is C, in volume_dicom.c.
 *
 * Messages written into msg are the shim's, without the file name (the C caller
 * prefixes it); GDCM's own warnings and errors on stderr are switched off. No function
 * throws: every C++ exception is caught here.
 */
#ifndef SF_VOLUME_DICOM_GDCM_H
#define SF_VOLUME_DICOM_GDCM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sf_dcm sf_dcm; /* one file as GDCM read it */

/* Read the len bytes at buf (a whole file, already checked by volume_dicom_guard.c).
 * want_pixels: also decode the pixel data (any transfer syntax GDCM decodes); else stop
 * before it. NULL on failure. */
sf_dcm *sf_dcm_open(const void *buf, size_t len, int want_pixels, char *msg, size_t cap);
/* The value of tag (group,element) as GDCM's StringFilter gives it (binary numbers in
 * decimal, several values separated by '\\'). Returns its length in bytes (at most
 * cap-1 of them copied, NUL-terminated), or -1 when the file does not have the tag. */
long sf_dcm_string(const sf_dcm *d, unsigned group, unsigned element, char *buf, size_t cap);
/* The decoded pixels (want_pixels): dims (columns, rows, frames), bits allocated,
 * signedness and samples per pixel as GDCM decoded them, and the bytes in this
 * machine's byte order. -1 when there are none. */
int sf_dcm_pixels(const sf_dcm *d, int dims[3], int *bits, int *is_signed, int *samples, const void **px,
                  size_t *bytes);
void sf_dcm_close(sf_dcm *d);

/* One CT Image Storage slice, explicit VR little-endian, MONOCHROME2. */
typedef struct sf_dcm_slice_out {
    int cols, rows, bits, is_signed; /* bits 8 or 16 */
    const void *px;                  /* cols * rows samples, this machine's byte order */
    double ipp[3], iop[6], pixel_spacing[2], thickness, slope, inter;
    int instance;
    const char *study_uid, *series_uid, *frame_uid;
} sf_dcm_slice_out;
int sf_dcm_write_slice(const char *path, const sf_dcm_slice_out *s, char *msg, size_t cap);
/* A new UID (GDCM's generator). */
int sf_dcm_new_uid(char *buf, size_t cap);

#ifdef __cplusplus
}
#endif

#endif
