/* gnuplot.h - gnuplot as the program starts it: found on $PATH by the
 * program itself, then fork and exec of that file with an argument vector
 * (no shell, no second search), so that no path can be misread and the
 * program that is found is the program that runs. */
#ifndef FT_CLI_GNUPLOT_H
#define FT_CLI_GNUPLOT_H

#include <stdbool.h>
#include <stddef.h>

/* Where an executable named name is found: the first entry of $PATH (the
 * system's /usr/local/bin:/usr/bin:/bin when PATH is unset) that holds a
 * regular file of that name which may be executed, as ENTRY/NAME into file
 * (size bytes).  Empty entries are skipped, so an empty PATH finds
 * nothing.  false (file "") when none does. */
bool cli_find_program(const char *name, char *file, size_t size);

/* Runs the gnuplot at file (cli_find_program's) on SCRIPT in folder dir,
 * its stderr appended to the file log (a path relative to dir, or
 * absolute), its stdout the program's; a child of cli_fork.  Returns its
 * exit status, 127 when it could not be started, 128 + N when signal N
 * ended it. */
int cli_gnuplot(const char *file, const char *dir, const char *script, const char *log);

#endif /* FT_CLI_GNUPLOT_H */
