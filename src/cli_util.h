/* cli_util.h - what the frictris program's commands share (not part of the
 * library): one-line messages, reading input files, outputs written through
 * a temporary file and renamed into place, scene loading with the places of
 * keys, option parsing.  See cli.c for the conventions they serve. */
#ifndef FT_CLI_UTIL_H
#define FT_CLI_UTIL_H

#include "frictris.h"

#include <limits.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>

/* An output destination: stdout, a device written in place, or a regular
 * file written through a temporary and renamed on success. */
typedef struct cli_output {
    const char *path; /* NULL: stdout; else points to path_copy */
    char path_copy[PATH_MAX];
    char target[PATH_MAX]; /* a symbolic link's target, which is replaced */
    char tmp[PATH_MAX + 32];
    FILE *f;
} cli_output;

typedef struct cli_scene_origin {
    ft_diag at[3]; /* [0] width, [1] height, [2] init; only the place is used */
} cli_scene_origin;

typedef struct cli_options {
    const char *positional;
    const char *trace, *final_map, *final_loads, *draws; /* run's outputs */
    const char *map, *loads, *vectors;                   /* verify's inputs */
    const char *sets[256];
    size_t n_sets;
} cli_options;


#define EXIT_RUNTIME 1 /* a runtime failure: an output device, memory */
#define EXIT_INPUT 2   /* bad usage or bad input */

/* Messages: "frictris: " and the text as one line on stderr (control
 * characters shown as \xNN). */
void cli_say_v(const char *fmt, va_list ap);
void cli_say(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* A usage error; returns EXIT_INPUT. */
int cli_usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* Prints a diagnostic; returns its exit status. */
int cli_report(const ft_diag *diag);

/* Reads a whole file of at most cap bytes (NUL-terminated, malloc'ed).
 * ref (may be NULL) is where the path came from, for messages.  Returns 0
 * or an exit status after a message. */
int cli_read_file(const char *path, size_t cap, const ft_diag *ref, char **out, size_t *len);
/* Reads and checks a map file. */
int cli_load_map(const char *path, const ft_diag *ref, ft_config **cfg);

/* Removes the program's unfinished temporaries when a signal ends it. */
void cli_install_signal_cleanup(void);
void cli_dirname(const char *path, char *dir, size_t size);

/* CSV fields (spec/FORMATS.md section 8, "The folder"): a value holding a
 * comma or a double quote is written in double quotes, its quotes doubled
 * (RFC 4180); any other value is written as it is.  cli_csv_field writes
 * VALUE to F so.  cli_csv_split splits the NUL-terminated LINE in place into
 * at most MAX fields, unquoting them, stores pointers into LINE in CELL and
 * returns their number: MAX + 1 when LINE has more than MAX fields, 0 when a
 * quoted field is not closed or is followed by anything but a comma. */
void cli_csv_field(FILE *f, const char *value);
size_t cli_csv_split(char *line, char **cell, size_t max);

/* Outputs: open (NULL or "-" is stdout; option names the option that gave
 * the path), finish (flush and close; reports a write error, returns
 * EXIT_RUNTIME), commit (keep: rename the temporary into place; else
 * remove it), or close = finish + commit. */
int cli_output_open(cli_output *o, const char *path, const char *option);
int cli_output_finish(cli_output *o);
int cli_output_commit(cli_output *o, bool keep);
int cli_output_close(cli_output *o, bool keep);

/* A scene from a file (NULL: the embedded default scene), remembering
 * where width, height and init were set; the initial map of init = map. */
int cli_load_scene(const char *path, ft_scene *scene, cli_scene_origin *origin);
int cli_load_initial(ft_scene *scene, const cli_scene_origin *origin, ft_config **initial);

/* Options: argv[first..], at most one positional argument and the options
 * named in allowed (space-separated: set trace final-map final-loads draws
 * map loads vectors); then the --set options applied in order (only: the
 * FT_KEY_* bits allowed, 0 for all) and the scene validated. */
int cli_parse_options(int argc, char **argv, int first, const char *allowed, cli_options *op);
int cli_apply_sets(const cli_options *op, ft_scene *scene, unsigned only, cli_scene_origin *origin);

/* Runs scene (with its initial map when init = map) and writes the trace
 * (trace_path NULL: stdout) and whichever of the final map, the final loads
 * and the draw log have a path; every output replaced only if all succeed.
 * progress: a progress line on stderr.  Returns the exit status. */
int cli_run(ft_scene *scene, const cli_scene_origin *origin, const char *trace_path,
            const char *map_path, const char *loads_path, const char *draws_path, bool progress);

/* Seconds on a monotonic clock. */
double cli_now(void);

#endif /* FT_CLI_UTIL_H */
