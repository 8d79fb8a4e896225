/* sf_volume.h — a scalar volume in memory, and every way to get one.
 *
 * Readers (volume/volume_*.c, formats and errors in docs/volumes.md): NRRD (.nrrd,
 * detached .nhdr; raw, gzip and ascii encodings), MetaImage (.mhd/.mha), VTK legacy
 * STRUCTURED_POINTS (.vtk, BINARY and ASCII), NIfTI-1 and NIfTI-2 (.nii, .nii.gz;
 * headers through nifticlib), DICOM (a directory holding one series, or one file;
 * through GDCM), raw with given dims. Voxel types uint8, uint16, int16, float32. The
 * format is told by content where the extension is missing (sf_volume_sniff).
 * Synthetic volumes: sf_synth.h (Marschner-Lobb, 3-D Shepp-Logan, concentric shells,
 * linear ramp).
 *
 * Voxels are float, x fastest then y then z, in the file's own units (a uint16 CT
 * value 1200 is 1200.0f); the transfer function maps them. Voxel (i,j,k) sits at
 * voxel coordinate (i,j,k); world position = voxel coordinate * spacing. NIfTI and
 * DICOM volumes are reoriented on reading so that +x, +y, +z point (nearest) toward
 * the patient's right, anterior and superior (RAS); the other formats keep the file's
 * voxel order.
 *
 * Every reader is also callable on a buffer in memory (sf_volume_decode*), with a
 * name used only in messages: that is what the fuzz targets call. A file load is a
 * header parse of the file's first bytes followed by the same data decoder.
 *
 * Memory bound: nothing is allocated before the input has been shown able to hold
 * it (raw data: the file or buffer is exactly that long; gzip: the compressed bytes
 * could inflate that far; ascii: there are enough characters), so a header that
 * claims 100000^3 voxels fails with a message instead of allocating.
 */
#ifndef SF_VOLUME_H
#define SF_VOLUME_H

#include <stddef.h>
#include <stdint.h>

#include "sf_err.h"

typedef enum { SF_VOX_U8, SF_VOX_U16, SF_VOX_I16, SF_VOX_F32 } sf_voxel_type;

/* File formats, chosen by extension (sf_volume_format_of) and content (sf_volume_sniff). */
typedef enum { SF_VOL_NRRD, SF_VOL_MHD, SF_VOL_VTK, SF_VOL_RAW, SF_VOL_NIFTI, SF_VOL_DICOM } sf_volume_format;
/* How the voxel bytes are stored after the header. */
typedef enum { SF_ENC_RAW, SF_ENC_GZIP, SF_ENC_ASCII } sf_volume_encoding;

/* Largest volume any reader accepts, in voxels (2^36 = 256 GiB of float): a header
 * asking for more is refused as "too large" before any size arithmetic can overflow. */
#define SF_VOLUME_MAX_VOXELS (1ULL << 36)
/* Longest header read from the front of a file. */
#define SF_VOLUME_MAX_HEADER (1 << 20)

typedef struct sf_volume {
    int dims[3];        /* voxels along x, y, z; each >= 1 */
    double spacing[3];  /* world units per voxel step, each > 0 */
    int lo[3];          /* voxel coordinate of data[0] (nonzero for a sub-box read) */
    float *data;        /* dims[0]*dims[1]*dims[2] values */
    double vmin, vmax;  /* value range of data */
    char name[256];     /* file name or synthetic description, for messages */
} sf_volume;

/* What a file's header says, before any voxel is read. */
typedef struct sf_volume_info {
    int dims[3];
    double spacing[3];
    sf_voxel_type type;
    int big_endian;
    int gzip;           /* data is gzip-compressed: sub-box reads must inflate it all */
    char data_path[4096]; /* file holding the voxels (the header itself for attached data) */
    long long data_offset; /* byte offset of voxel 0 in data_path; -1: the voxels are the
                              file's last bytes (NRRD "byte skip: -1", MetaImage HeaderSize -1) */
    /* --- added after the first draft; the fields above keep their meaning --- */
    sf_volume_format format;
    sf_volume_encoding encoding; /* gzip == (encoding == SF_ENC_GZIP) */
    int attached;        /* voxels follow the header in the same file */
    double origin[3];    /* world position of voxel 0 as the file states it (informational:
                            sf_volume places voxel 0 at the origin) */
    long long compressed_size; /* MetaImage CompressedDataSize, else -1 */
    /* --- NIfTI and DICOM: orientation and value scaling (identity for the others) --- */
    int file_dims[3];   /* voxels along the file's own axes, fastest first */
    int perm[3];        /* volume axis a is the file's axis perm[a], */
    int flip[3];        /* reversed when flip[a]: dims[a] == file_dims[perm[a]] */
    char file_axes[4];  /* where the file's axes point, as RAS letters ("LPS": +i toward the
                           patient's left, +j posterior, +k superior); "" = the file does not say */
    char xform[16];     /* what the orientation came from: "sform", "qform", "none", "IOP" */
    double oblique_deg; /* largest angle between a file axis and the volume axis it became */
    int scaled;         /* value = slope * stored + inter (NIfTI scl_slope/scl_inter) */
    double slope, inter;
    long long inflate_skip; /* gzip data: inflated bytes before voxel 0 (a .nii.gz header) */
    int version;        /* NIfTI 1 or 2; DICOM: the number of slice files */
} sf_volume_info;

/* Format of a path by extension (.nrrd .nhdr .mhd .mha .vtk .nii .nii.gz .dcm; anything
 * else fails). */
int sf_volume_format_of(const char *path, sf_volume_format *fmt, sf_err *err);
/* Format of a file by its first bytes (at least 132 for DICOM, 348 for NIfTI; a gzip
 * stream is looked into): 0 and *fmt, or -1 when no format matches. *what names the
 * evidence ("magic 'n+1' at byte 344"). */
int sf_volume_sniff(const void *buf, size_t len, sf_volume_format *fmt, const char **what);
const char *sf_volume_format_name(sf_volume_format fmt); /* "NRRD" "MetaImage" ... */
const char *sf_voxel_type_name(sf_voxel_type t); /* "uint8" "uint16" "int16" "float32" */
size_t sf_voxel_size(sf_voxel_type t);

/* Open a file (format by content and extension: docs/volumes.md, "Which format") or a
 * directory (a DICOM series); fails with a one-line message. */
int sf_volume_probe(const char *path, sf_volume_info *info, sf_err *err);
int sf_volume_load(const char *path, sf_volume *v, sf_err *err);
/* Raw file of given dims and type (little-endian unless big_endian). */
int sf_volume_load_raw(const char *path, const int dims[3], sf_voxel_type type, int big_endian,
                       const double spacing[3], sf_volume *v, sf_err *err);
/* Read only the voxels of box [lo, hi) (clipped to the volume), seeking row by row
 * in uncompressed files; *bytes_read reports the voxel bytes actually read. Used by
 * per-block and per-rank readers that must never read the whole file. gzip and
 * ascii data cannot be seeked: the whole data region is read (*bytes_read is then
 * its size); gzip is inflated as a stream keeping only the box (memory: box +
 * 1 MiB). Only the voxels kept are checked for NaN/Inf; sizes are checked as for a
 * full load. */
int sf_volume_load_box(const char *path, const int lo[3], const int hi[3], sf_volume *v,
                       long long *bytes_read, sf_err *err);
void sf_volume_free(sf_volume *v);

/* The same, from an info already in hand (a probe, or sf_volume_raw_info for a raw
 * file): lets a caller probe once and then read many boxes. */
int sf_volume_raw_info(const char *path, const int dims[3], sf_voxel_type type, int big_endian,
                       const double spacing[3], sf_volume_info *info, sf_err *err);
int sf_volume_load_info(const sf_volume_info *info, sf_volume *v, sf_err *err);
int sf_volume_load_box_info(const sf_volume_info *info, const int lo[3], const int hi[3],
                            sf_volume *v, long long *bytes_read, sf_err *err);

/* A raw volume named on a command line: "PATH:NXxNYxNZ:TYPE[:SXxSYxSZ]" with TYPE one
 * of uint8 uint16 int16 float32, optionally suffixed "be" for big-endian
 * (e.g. "head.raw:64x64x93:uint16:3.2x3.2x1.5"). */
int sf_volume_parse_raw_spec(const char *spec, sf_volume_info *info, sf_err *err);
/* Load what a command line names: a raw spec when it has a ':' after the last '/',
 * else a file by extension. */
int sf_volume_load_any(const char *arg, sf_volume *v, sf_err *err);

/* ---- In memory (fuzz targets; name is used only in messages and for the format
 * and the directory detached data files are relative to) ---- */
/* Parse a header at the front of buf. For attached data, info->data_offset is the
 * offset of voxel 0 within buf and info->data_path is name. */
int sf_volume_parse_header(sf_volume_format fmt, const char *name, const void *buf, size_t len,
                           sf_volume_info *info, sf_err *err);
/* Decode the voxel bytes data[0..len) as info describes them (type, endianness,
 * encoding, dims), checking length, NaN/Inf and ranges; fills v. */
int sf_volume_decode_data(const sf_volume_info *info, const char *name, const void *data,
                          size_t len, sf_volume *v, sf_err *err);
/* A whole attached-data file in memory (format by content and name's extension, as
 * sf_volume_probe; one DICOM file is a volume of its frames); detached headers fail
 * with "detached data ... cannot be decoded from memory". */
int sf_volume_decode(const char *name, const void *buf, size_t len, sf_volume *v, sf_err *err);
/* Raw bytes of given dims and type. */
int sf_volume_decode_raw(const char *name, const void *buf, size_t len, const int dims[3],
                         sf_voxel_type type, int big_endian, const double spacing[3],
                         sf_volume *v, sf_err *err);

/* Write v as NRRD: float32 little-endian, its spacing, raw or gzip encoding. */
int sf_volume_write_nrrd(const char *path, const sf_volume *v, int gzip, sf_err *err);

/* What the writers below store. type: every value of v (after the inverse of the
 * scaling) must be exact in it, else the write fails naming the first voxel that is
 * not. gzip_level 0 writes raw data (NRRD; NIfTI: by name, .nii.gz is gzip at level 6
 * unless given). axes (NIfTI, DICOM): the file's axes as RAS letters (docs/volumes.md):
 * the voxels are stored in that order and the header says so, so a reader that
 * reorients to RAS gets v back; NULL or "RAS" stores v's own order. slope, inter: the
 * file stores (value - inter) / slope and names slope and inter (NIfTI scl_*, DICOM
 * Rescale Slope / Intercept); 1 and 0 store the values. */
typedef struct sf_write_opts {
    sf_voxel_type type;
    int gzip_level;      /* 0..9; -1: the writer's default */
    int nifti_version;   /* 1 or 2 */
    const char *axes;
    double slope, inter;
    int sform_only;      /* NIfTI: an sform, qform_code 0 (default: both, equal) */
} sf_write_opts;
void sf_write_opts_default(sf_write_opts *o); /* float32, default level, NIfTI-1, RAS, 1, 0 */
int sf_volume_write_nrrd_opts(const char *path, const sf_volume *v, const sf_write_opts *o, sf_err *err);
/* NIfTI-1 or -2 through nifticlib; .nii or .nii.gz by path. */
int sf_volume_write_nifti(const char *path, const sf_volume *v, const sf_write_opts *o, sf_err *err);
/* A DICOM series through GDCM: dir (created if missing) gets one CT Image Storage file
 * per slice, slice_0000.dcm ... in the order of the file's third axis; integer types
 * only. */
int sf_volume_write_dicom(const char *dir, const sf_volume *v, const sf_write_opts *o, sf_err *err);

static inline float sf_volume_at(const sf_volume *v, int x, int y, int z)
{
    return v->data[(size_t)x + (size_t)v->dims[0] * ((size_t)y + (size_t)v->dims[1] * (size_t)z)];
}

#endif
