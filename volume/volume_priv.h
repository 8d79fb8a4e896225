/* volume_priv.h — what the volume readers (volume/volume_*.c) share and nobody
 * else should use: a line cursor over a header buffer, strict number parsing,
 * the dimension check, and one parser entry point per format.
 *
 * Parsers work on bytes in memory (never on a FILE) so the fuzz targets and the
 * file loaders run exactly the same code.
 */
#ifndef SF_VOLUME_PRIV_H
#define SF_VOLUME_PRIV_H

#include <stddef.h>

#include "sf_volume.h"

/* A cursor over the header bytes: sf_line_next yields one line at a time without
 * its "\n" or "\r\n"; *had_newline says whether a newline ended it (a header line
 * cut off by the end of the buffer has none). */
typedef struct sf_lines {
    const char *buf;
    size_t len, pos;
} sf_lines;
int sf_line_next(sf_lines *c, const char **line, size_t *n, int *had_newline);

/* Copy a line (or a field) into a NUL-terminated buffer, trimming blanks at both
 * ends; fails (returns -1) when it does not fit or contains a NUL byte. */
int sf_copy_trim(char *dst, size_t cap, const char *s, size_t n);
/* Case-insensitive compare of a NUL-terminated word. */
int sf_streq_ci(const char *a, const char *b);
int sf_strneq_ci(const char *a, const char *b, size_t n);

/* Strict numbers: the whole token must be the number, finite, in range.
 * Each returns 0 or -1 (the caller writes the message, which names the field). */
int sf_parse_ll(const char *tok, long long lo, long long hi, long long *out);
int sf_parse_double(const char *tok, double *out);
/* Split s (modified in place) into at most max blank-separated tokens; returns the count
 * (max+1 when there were more). */
int sf_split(char *s, char **tok, int max);

/* A data-file value naming several files: "LIST" or "pattern%d min max step [subdim]"
 * (anything else, spaces included, is one file name). */
int sf_multi_file(const char *val);

/* dims: each in 1..INT_MAX, product at most SF_VOLUME_MAX_VOXELS. Parsed values
 * arrive as long long so that a header's 2^40 is refused, not wrapped. */
int sf_check_dims(const char *name, const long long d[3], int out[3], sf_err *err);
/* Spacing: finite and > 0. */
int sf_check_spacing(const char *name, const char *field, const double s[3], sf_err *err);

void sf_info_init(sf_volume_info *info, sf_volume_format fmt);
/* dst = directory of header + rel (rel unchanged when absolute or the header has no directory). */
int sf_resolve_path(const char *header, const char *rel, char *dst, size_t cap, const char *name,
                    sf_err *err);

int sf_nrrd_parse(const char *name, const char *buf, size_t len, sf_volume_info *info, sf_err *err);
int sf_mhd_parse(const char *name, const char *buf, size_t len, sf_volume_info *info, sf_err *err);
int sf_vtk_parse(const char *name, const char *buf, size_t len, sf_volume_info *info, sf_err *err);
/* NIfTI-1/-2 single-file header, plain or at the front of a gzip stream (volume_nifti.c). */
int sf_nifti_parse(const char *name, const void *buf, size_t len, sf_volume_info *info, sf_err *err);

/* DICOM (volume_dicom.c): a directory holding one series, or one file (its frames). The
 * probe reads every slice's header; the load reads them again with their pixels and
 * gives the volume in the file's order (sf_volume_post then reorients it). In memory:
 * one file. */
int sf_dicom_probe(const char *path, int is_dir, sf_volume_info *info, sf_err *err);
int sf_dicom_load_stored(const sf_volume_info *info, sf_volume *v, long long *bytes_read, sf_err *err);
int sf_dicom_parse_mem(const char *name, const void *buf, size_t len, sf_volume_info *info, sf_err *err);
int sf_dicom_decode_mem(const char *name, const void *buf, size_t len, const sf_volume_info *info,
                        sf_volume *v, sf_err *err);

/* What volume_dicom_guard.c found walking a Part 10 file's elements (every length
 * checked against the bytes that remain, the VR and value count of the tags image
 * reading interprets): the transfer syntax and the Pixel Data (native: where and how
 * long; encapsulated: the fragments' total). */
typedef struct sf_dicom_layout {
    char syntax[68];
    int have_pixels, encapsulated, big_endian;
    unsigned long long pixel_bytes;
    size_t pixel_offset;  /* native Pixel Data: where its value starts in the file */
} sf_dicom_layout;
int sf_dicom_guard(const char *name, const void *buf, size_t len, sf_dicom_layout *out, sf_err *err);

/* Orientation (volume_orient.c). m[r][c] is the world (RAS) step along the file's axis c;
 * fills perm, flip, file_axes, oblique_deg, dims (from file_dims) and spacing of info.
 * what names the matrix in messages ("sform"). */
int sf_orient_from_matrix(const char *name, const char *what, const double m[3][3], sf_volume_info *info,
                          sf_err *err);
/* info->origin: the world position of the volume's voxel 0, from m and the offset t. */
void sf_orient_origin(const double m[3][3], const double t[3], sf_volume_info *info);
/* Whether reading needs sf_volume_post (axes moved or values scaled). */
int sf_info_reoriented(const sf_volume_info *info);
/* The same header in the file's own order (what the decoders read). */
void sf_info_stored(const sf_volume_info *info, sf_volume_info *stored);
/* A box in volume coordinates (clipped) as a box of the file's voxels. */
void sf_box_to_file(const sf_volume_info *info, const int lo[3], const int hi[3], int flo[3], int fhi[3]);
/* For the writers: the file's axes from RAS letters ("LPS"), with v's dims. */
int sf_orient_from_axes(const char *name, const char *axes, const int dims[3], sf_volume_info *info, sf_err *err);
/* v's voxels in the file's order that info describes (a new buffer, NULL when out of memory). */
float *sf_volume_to_file(const sf_volume_info *info, const sf_volume *v);
/* Stored values for a writer: (value - inter) / slope, each exact in type; n floats
 * into dst bytes of the type, little-endian unless big_endian... (volume_write.c). */
int sf_store_values(const char *name, const float *src, size_t n, const int fdims[3], sf_voxel_type type,
                    double slope, double inter, int big_endian, unsigned char *dst, sf_err *err);
/* n bytes into a new file, gzip-compressed at level 1..9 (0: as they are). */
int sf_write_bytes(const char *path, const void *buf, size_t n, int level, sf_err *err);
/* v, read in the file's order, scaled and reoriented in place (spacing and range set);
 * on failure v is freed. */
int sf_volume_post(const sf_volume_info *info, sf_volume *v, sf_err *err);

/* Bytes after the voxels that a format tolerates: VTK allows whitespace and further
 * attribute sections (only the first SCALARS array is read); other formats only
 * whitespace. Returns 0 when the tail is acceptable. */
int sf_tail_ok(sf_volume_format fmt, const unsigned char *tail, size_t n);

/* Convert n voxels of raw bytes; first is the linear index of src's first voxel (for
 * the position in a NaN message) in a volume of dims d. Refuses NaN/Inf floats. */
int sf_convert_raw(const char *name, sf_voxel_type type, int big_endian, const unsigned char *src,
                   size_t n, float *dst, const int d[3], size_t first, sf_err *err);
/* The decoder behind sf_volume_decode_data, on data in the file's own order. */
int sf_decode_stored(const sf_volume_info *info, const char *name, const void *data, size_t len,
                     sf_volume *v, sf_err *err);
/* Allocate v's voxels for dims d (already checked against SF_VOLUME_MAX_VOXELS); v is
 * zeroed first, spacing 1, name copied. */
int sf_volume_alloc(sf_volume *v, const int d[3], const char *name, sf_err *err);
/* Inflate compressed voxel data (info->encoding gzip), keeping only the box [lo, hi)
 * (already clipped, non-empty): memory is the box plus 1 MiB, not the volume. */
int sf_decode_gzip_box(const sf_volume_info *info, const char *name, const void *data, size_t len,
                       const int lo[3], const int hi[3], sf_volume *v, sf_err *err);
/* Inflate a gzip/zlib prefix: up to cap bytes into out; returns the count (fewer when
 * the stream or the input ends first), -1 on corrupt data. */
long sf_inflate_prefix(const void *src, size_t len, void *out, size_t cap);
/* vmin/vmax from the data. */
void sf_volume_set_range(sf_volume *v);

#endif
