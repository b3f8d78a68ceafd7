/* sweepdir.h - a sweep's folder as the program handles it (spec/FORMATS.md
 * section 8, "The folder"): the sweep file read, the paths of its runs'
 * files, whether a run is finished (its trace exists), the index. */
#ifndef FT_CLI_SWEEPDIR_H
#define FT_CLI_SWEEPDIR_H

#include "util.h"

/* Reads and parses the sweep file at path: 0 or an exit status. */
int sweepdir_load(const char *path, ft_sweep **sw);

/* The path of run i's trace (ext "csv") or map ("map") under dir. */
void sweepdir_run_path(const ft_sweep *sw, const char *dir, size_t i, const char *ext, char *buf,
                       size_t size);

/* A regular file is there. */
bool sweepdir_exists(const char *path);

/* Writes DIR/index.csv through a temporary: 0 or an exit status. */
int sweepdir_write_index(const ft_sweep *sw, const char *dir);

#endif /* FT_CLI_SWEEPDIR_H */
