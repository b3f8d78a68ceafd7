/* conform.h - frictris conform (FORMATS.md section 10): another
 * implementation run through the vectors and random scenes, compared with
 * frictris, its divergences shrunk and reported.  Private to the program:
 * cmd_conform.c (options, stages, table), conform_case.c (one case: the
 * command run, its outputs compared), conform_junit.c (the JUnit file). */
#ifndef FT_CLI_CONFORM_H
#define FT_CLI_CONFORM_H

#include "frictris/conformance.h"
#include "spawn.h"

#include <limits.h>
#include <stdbool.h>
#include <stdint.h>

/* What a case's outcome is, the worst last. */
typedef enum conform_class {
    CONFORM_PASS = 0,
    CONFORM_FORMAT,  /* every value agrees, the spelling does not */
    CONFORM_VALUES,  /* a value differs: the model departs */
    CONFORM_MISSING, /* an output was not written, or cannot be read */
    CONFORM_FAILED,  /* the command failed (status, signal) */
    CONFORM_TIMEOUT, /* the command did not end in time */
    CONFORM_SKIPPED  /* not run (the random stage stopped earlier) */
} conform_class;

/* The options and the state of one conform run. */
typedef struct conform {
    const char *run, *loads;    /* the templates */
    const char *junit, *keep;   /* outputs (NULL: none) */
    char vectors[PATH_MAX];     /* the vectors' folder */
    bool no_vectors, draws;     /* --no-vectors; the run template has {draws} */
    uint64_t random, seed;      /* --random N, --seed S */
    double timeout;             /* seconds per command */
    char self[PATH_MAX];        /* this program, for the expected outputs */
    char work[PATH_MAX];        /* the scratch folder */
    struct conform_case *cases; /* every case, in order, for the JUnit file */
    size_t n_cases, cap_cases;
} conform;

/* One case's result. */
typedef struct conform_case {
    char suite[16]; /* "vectors" or "random" */
    char name[160]; /* "trajectories/tap-wc12", "random/17" */
    conform_class cls;
    ft_area area;   /* of the first divergence (CONFORM_VALUES, _FORMAT) */
    unsigned areas; /* the areas the case exercises (bit 1u << ft_area) */
    uint64_t tap;   /* of the first divergence, UINT64_MAX if none */
    double seconds; /* the command's */
    char *report;   /* the full text (owned), "" for a pass */
} conform_case;

/* The files of one evaluation, in its folder dir: the scene (scene), the
 * expected outputs (frictris.csv/.map/.draws/.loads), the command's
 * (impl.*) and its streams (impl.stdout, impl.stderr). */

/* A template checked: only the placeholders allowed (space-separated
 * names), and those required present; `${` is the shell's.  option names
 * the option for messages.  0 or EXIT_INPUT after the message. */
int conform_template_check(const char *tpl, const char *option, const char *allowed,
                           const char *required);
/* 1 if tpl has the placeholder {name} (not the shell's ${name}). */
int conform_template_has(const char *tpl, const char *name);
/* tpl with each {name} replaced by values[i] for names[i], paths shell-
 * quoted (numbers are written as they are).  NULL: out of memory. */
char *conform_template_fill(const char *tpl, const char *const *names, const char *const *values,
                            size_t n);

/* Runs the command (already filled) in dir and compares its outputs
 * (names[0..n): actual file names in dir, expected[0..n): paths of the
 * expected files, kinds: 't' trace, 'm' map, 'l' loads, 'd' draws).
 * Fills c's class, area, tap, seconds and report.  Returns 0, or
 * EXIT_RUNTIME after "error: cannot start a command: WHY" when the
 * program could not start it (fork failed: its own failure, not the
 * implementation's). */
int conform_evaluate(const conform *cf, const char *command, const char *dir,
                     const char *const *actual, const char *const *expected, const char *kinds,
                     size_t n, conform_case *c);

/* Runs frictris itself on dir/scene into dir/frictris.{csv,map[,draws]}.
 * 0, or EXIT_RUNTIME after a message. */
int conform_expected(const conform *cf, const char *dir, bool draws);

/* The file at path read whole (at most cap bytes); 0, or an errno value
 * (EFBIG beyond cap). */
int conform_read(const char *path, size_t cap, char **text, size_t *len);
/* Writes len bytes to path, through a temporary renamed over it when
 * complete (cli_output); 0 or an exit status after a message. */
int conform_write(const char *path, const char *text, size_t len);
/* Copies the regular files of the folder from into the folder to
 * (created); 0 or an exit status after a message. */
int conform_copy_folder(const char *from, const char *to);

/* Appends c to cf's cases (taking its report).  0 or EXIT_RUNTIME. */
int conform_add_case(conform *cf, conform_case *c);

/* Writes the JUnit XML file of cf's cases to path.  0 or an exit status
 * after a message. */
int conform_junit_write(const conform *cf, const char *path);

#endif /* FT_CLI_CONFORM_H */
