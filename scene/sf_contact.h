/* sf_contact.h — a contact sheet of a rendered scene: the root image beside every
 * leaf's semiframe (each over the scene's background, scaled down), each leaf
 * labelled with its block id and its voxel box, so that one picture shows what every
 * block contributes (docs/sim.md, "Outputs").
 */
#ifndef SF_CONTACT_H
#define SF_CONTACT_H

#include "sf_err.h"
#include "sf_frame.h"
#include "sf_pipeline.h"

/* Write the sheet of r's modelled leaves (r->kd) and root (any W-bit root frame of
 * the scene's size) to path as an 8-bit RGB PNG. */
int sf_contact_write(const char *path, const sf_pipeline *r, const sf_frame *root, sf_err *err);

#endif
