/* support.h - helpers shared by the test suites.
 *
 * Random test inputs come from a small splitmix64 generator of the tests'
 * own (never from the model's stream of R6), so that generating a case does
 * not disturb the draws under test.  Every generator takes an explicit seed,
 * and failures print it. */
#ifndef FT_TEST_SUPPORT_H
#define FT_TEST_SUPPORT_H

#include "frictris/frictris.h"
#include "model/model_internal.h"

#include <check.h>
#include <stdbool.h>
#include <stdint.h>

/* splitmix64: a test-only generator. */
typedef struct ts_rand {
    uint64_t state;
} ts_rand;
uint64_t ts_next(ts_rand *r);
/* Uniform in [0, n), n >= 1. */
uint64_t ts_below(ts_rand *r, uint64_t n);
/* Uniform in [0, 1). */
double ts_unit(ts_rand *r);

/* Parses a map from a string; fails the test on error. */
ft_config *ts_map(const char *text);

/* Builds the configuration drawn as rows, top row first, without the
 * header: e.g. ts_rows(3, 3, ". / /", " . \\", "/ / /"). */
ft_config *ts_rows(int32_t L, int32_t H, ...);

/* A random configuration of the given box satisfying R3, generally not
 * relaxed: sites in random order, each filled with probability fill with a
 * random admissible orientation. */
ft_config *ts_random_config(ts_rand *r, int32_t L, int32_t H, double fill);

/* The rain of R8 on an L x H box with seed s, relaxed (no cap). */
ft_config *ts_rain(int32_t L, int32_t H, uint32_t s);
/* A random relaxed configuration: rain (R8) with a random cap. */
ft_config *ts_random_relaxed(ts_rand *r, int32_t L, int32_t H);

/* NULL if cfg keeps one grain per site with list and map in agreement and
 * satisfies R3; otherwise a static description of the first violation. */
const char *ts_invariant_violation(const ft_config *cfg);

/* A step hook that checks ts_invariant_violation after every step and
 * counts the steps; ctx is a ts_hook_state. */
typedef struct ts_hook_state {
    size_t steps, places, falls, moves, turns, sweeps;
    size_t expected_n;   /* grain count that must hold (SIZE_MAX: unchecked) */
    const char *failure; /* first failure, or NULL */
    char detail[256];
} ts_hook_state;
void ts_check_hook(void *ctx, const ft_config *cfg, ft_step what, int64_t grain);

/* Runs p (initial may be NULL unless init = map) and returns the trace
 * text as frictris run writes it; *final_map (if non-NULL) receives the
 * final map's text.  Both are malloc'ed. */
char *ts_run_scene(const ft_params *p, const ft_config *initial, char **final_map);

/* The map text of cfg (malloc'ed). */
char *ts_map_text(const ft_config *cfg);

/* Reads a whole file (malloc'ed, NUL-terminated); fails the test on error. */
char *ts_read_file(const char *path, size_t *len);

/* The fast engine's incremental loads against a full R10 pass on its grid
 * as it stands (after bringing them up to date): the grains whose load or
 * frozen flag differ bitwise (SIZE_MAX: out of memory).  fast_support.c. */
typedef struct ft_fast ft_fast;
size_t ts_fast_compare_loads(ft_fast *f, double w_c, double q);

/* A scene released when it goes out of scope (GCC's and clang's cleanup
 * attribute), so that tests need not clear each one: SCENE(sc); */
#define SCENE(v) ft_scene v __attribute__((cleanup(ft_scene_clear))) = {{0}, NULL}
/* The defaults again, releasing what the scene held. */
static inline void ts_scene_reset(ft_scene *s)
{
    ft_scene_clear(s);
    ft_scene_init(s);
}
/* A scene's map path, "" when it has none. */
#define MAP_OF(sc) ((sc).init_map ? (sc).init_map : "")

/* The loads of cfg for w_c and q computed by the fast engine (R14). */
ft_error ts_loads_fast(const ft_config *cfg, double w_c, double q, ft_loads *loads);

/* Runs the suite and returns the process exit status for ctest. */
int ts_run_suite(Suite *s);

#endif
