/* gnuplot.h - gnuplot as the program starts it: fork and exec with an
 * argument vector (no shell), so that no path can be misread. */
#ifndef FT_CLI_GNUPLOT_H
#define FT_CLI_GNUPLOT_H

#include <stdbool.h>

/* 1 if an executable named name is on $PATH. */
bool cli_on_path(const char *name);

/* Runs `gnuplot SCRIPT` in folder dir, its stderr appended to the file
 * log (a path relative to dir, or absolute), its stdout the program's.
 * Returns its exit status, 127 when it could not be started, 128 + N when
 * signal N ended it. */
int cli_gnuplot(const char *dir, const char *script, const char *log);

#endif /* FT_CLI_GNUPLOT_H */
