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

/* Bytes after the voxels that a format tolerates: VTK allows whitespace and further
 * attribute sections (only the first SCALARS array is read); other formats only
 * whitespace. Returns 0 when the tail is acceptable. */
int sf_tail_ok(sf_volume_format fmt, const unsigned char *tail, size_t n);

/* Convert n voxels of raw bytes; first is the linear index of src's first voxel (for
 * the position in a NaN message) in a volume of dims d. Refuses NaN/Inf floats. */
int sf_convert_raw(const char *name, sf_voxel_type type, int big_endian, const unsigned char *src,
                   size_t n, float *dst, const int d[3], size_t first, sf_err *err);
/* Allocate v's voxels for dims d (already checked against SF_VOLUME_MAX_VOXELS); v is
 * zeroed first, spacing 1, name copied. */
int sf_volume_alloc(sf_volume *v, const int d[3], const char *name, sf_err *err);
/* Inflate compressed voxel data (info->encoding gzip), keeping only the box [lo, hi)
 * (already clipped, non-empty): memory is the box plus 1 MiB, not the volume. */
int sf_decode_gzip_box(const sf_volume_info *info, const char *name, const void *data, size_t len,
                       const int lo[3], const int hi[3], sf_volume *v, sf_err *err);
/* vmin/vmax from the data. */
void sf_volume_set_range(sf_volume *v);

#endif
