/* sf_paths.h — where a program finds what it needs at run time, so that it works from
 * any directory, in the source tree or installed (docs/install.md):
 *
 *   share  the project's run-time files: rtl/ (the chip), tb/ (the tree harness and its
 *          build script), scenes/. $SEMIFRAME_SHARE if set; else, from the program's own
 *          location, PREFIX/share/semiframe for an installed program (bin/ or
 *          libexec/semiframe/ under PREFIX), or the source tree for build/bin/.
 *   cache  where Verilated trees are built and kept: the source tree's build/ for a
 *          program run from it, else $XDG_CACHE_HOME/semiframe (~/.cache/semiframe).
 *   exe    the directory of the running program (the other semiframe-* beside it).
 */
#ifndef SF_PATHS_H
#define SF_PATHS_H

#include <stddef.h>

#include "sf_err.h"

int sf_paths_exe_dir(char *buf, size_t len, sf_err *err);
int sf_paths_share(char *buf, size_t len, sf_err *err);
int sf_paths_cache(char *buf, size_t len, sf_err *err);
/* 1 when share is a source tree (it holds a Makefile beside rtl/), 0 when installed. */
int sf_paths_in_tree(const char *share);

#endif
