/* sf_volume.h — a scalar volume in memory, and every way to get one.
 *
 * Readers (sf_volume_io.c and friends): NRRD (.nrrd, detached .nhdr; raw and gzip
 * encodings), MetaImage (.mhd/.mha), VTK legacy STRUCTURED_POINTS (.vtk), raw with
 * given dims. Voxel types uint8, uint16, int16, float32. Synthetic volumes
 * (sf_synth.c): Marschner-Lobb, 3-D Shepp-Logan, concentric shells, linear ramp.
 *
 * Voxels are float, x fastest then y then z, in the file's own units (a uint16 CT
 * value 1200 is 1200.0f); the transfer function maps them. Voxel (i,j,k) sits at
 * voxel coordinate (i,j,k); world position = voxel coordinate * spacing.
 */
#ifndef SF_VOLUME_H
#define SF_VOLUME_H

#include <stddef.h>
#include <stdint.h>

#include "sf_err.h"

typedef enum { SF_VOX_U8, SF_VOX_U16, SF_VOX_I16, SF_VOX_F32 } sf_voxel_type;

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
    long long data_offset; /* byte offset of voxel 0 in data_path */
} sf_volume_info;

/* Open by extension (.nrrd .nhdr .mhd .mha .vtk); fails with a one-line message. */
int sf_volume_probe(const char *path, sf_volume_info *info, sf_err *err);
int sf_volume_load(const char *path, sf_volume *v, sf_err *err);
/* Raw file of given dims and type (little-endian unless big_endian). */
int sf_volume_load_raw(const char *path, const int dims[3], sf_voxel_type type, int big_endian,
                       const double spacing[3], sf_volume *v, sf_err *err);
/* Read only the voxels of box [lo, hi) (clipped to the volume), seeking row by row
 * in uncompressed files; *bytes_read reports the voxel bytes actually read. Used by
 * per-block and per-rank readers that must never read the whole file. */
int sf_volume_load_box(const char *path, const int lo[3], const int hi[3], sf_volume *v,
                       long long *bytes_read, sf_err *err);
void sf_volume_free(sf_volume *v);

static inline float sf_volume_at(const sf_volume *v, int x, int y, int z)
{
    return v->data[(size_t)x + (size_t)v->dims[0] * ((size_t)y + (size_t)v->dims[1] * (size_t)z)];
}

#endif
