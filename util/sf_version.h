/* sf_version.h — the project's version (the file VERSION at the top of the source
 * tree, compiled in), as `semiframe --version` and every program's --version print it. */
#ifndef SF_VERSION_H
#define SF_VERSION_H

const char *sf_version(void);

#endif
