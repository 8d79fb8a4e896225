/* sf_version.c — the version string (see sf_version.h); SF_VERSION comes from the build. */
#include "sf_version.h"

#ifndef SF_VERSION
#error "SF_VERSION must be defined by the build (from the file VERSION)"
#endif

const char *sf_version(void) { return SF_VERSION; }
