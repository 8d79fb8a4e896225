/* sf_resample.h — trilinear resampling of a volume to isotropic spacing (the
 * benchmarks' "real 256^3" case: the CT head is only 64x64x93). */
#ifndef SF_RESAMPLE_H
#define SF_RESAMPLE_H

#include "sf_err.h"
#include "sf_volume.h"

/* out = v resampled trilinearly at isotropic spacing, `edge` voxels along its
 * longest world extent (edge >= 2); voxel (i,j,k) of out sits at world (i,j,k)*sp
 * and takes v's trilinear value there (clamped at v's last voxel). out->data is
 * allocated; vmin/vmax are v's. */
int sf_volume_resample_iso(const sf_volume *v, int edge, sf_volume *out, sf_err *err);

#endif
