/* version.c - the versions of the library as linked (version.h). */
#include "frictris/version.h"

const char *ft_version(void) { return FT_VERSION; }
const char *ft_spec_version(void) { return FT_SPEC_VERSION; }
