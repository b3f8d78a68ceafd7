/* conformance.h - the test vectors of spec/vectors/ and the checker that
 * compares another implementation's outputs with them
 * (libfrictris_conformance).  No other library depends on this one.  The
 * conventions are common.h's. */
#ifndef FRICTRIS_CONFORMANCE_H
#define FRICTRIS_CONFORMANCE_H

#include "frictris/io.h"

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Writes every test vector of spec/vectors/ (spec/vectors/README.md) into
 * dir, creating it and its subfolders; SHA256SUMS and README.md are not
 * written here.  FT_ERR_IO with diag naming a file that cannot be written,
 * FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_vectors_generate(const char *dir, ft_diag *diag);

/* A file to compare, in memory: its name (for the verdict and messages),
 * its bytes. */
typedef struct ft_verify_file {
    const char *name;
    const char *text;
    size_t len;
} ft_verify_file;

/* The outcome of comparing an output with a vector's. */
typedef struct ft_verdict {
    int pass;        /* 1: identical */
    char file[512];  /* the compared (actual) file */
    size_t line;     /* its line of the first divergence, 0 if none */
    char where[160]; /* "t = 6, column mu", "site (x = 4, y = 2)", ... */
    char expected[640], actual[640];
    char rule[320]; /* the rules that govern the step that diverged */
    char note[64];  /* "format only" when every value agrees */
} ft_verdict;

/* Each compares the actual file with the expected one (a vector's) in the
 * format named and fills v: the first divergence of the model's values
 * (doubles bit for bit), or, where every value agrees, the first difference
 * of spelling (a "format only" failure).  FT_OK whether or not they agree;
 * FT_ERR_NOMEM; ft_verify_map also refuses an expected map that does not
 * read (its error, with diag).  rule (maps only) names what produced the
 * configuration. */
FT_EXPORT ft_error ft_verify_trace(const ft_verify_file *expected, const ft_verify_file *actual,
                                   ft_verdict *v);
/* The rule ft_verify_map names for a trajectory's final map, and for a
 * rain's. */
#define FT_VERIFY_RULE_FINAL_MAP                                                                   \
    "the final configuration after the last tap (R11: excitation (c), relaxation (d) with R7's "   \
    "falls)"
#define FT_VERIFY_RULE_RAIN_MAP "the rain (R8, with R6's draws and R7's falls)"
FT_EXPORT ft_error ft_verify_map(const ft_verify_file *expected, const ft_verify_file *actual,
                                 const char *rule, ft_verdict *v, ft_diag *diag);
FT_EXPORT ft_error ft_verify_loads(const ft_verify_file *expected, const ft_verify_file *actual,
                                   ft_verdict *v);
FT_EXPORT ft_error ft_verify_draws(const ft_verify_file *expected, const ft_verify_file *actual,
                                   ft_verdict *v);

/* "PASS what FILE", or "FAIL what FILE:LINE: ..." with the expected value,
 * the actual one and the governing rule on three more lines. */
FT_EXPORT void ft_verdict_print(const ft_verdict *v, const char *what, FILE *out);

/* ------------------------------------------- conform (FORMATS.md 10) */

/* How a scene of `frictris conform`'s random stage starts (R5, R8, or a
 * map relaxed by R11(d)). */
typedef enum ft_conform_init {
    FT_CONFORM_RAIN = 0,
    FT_CONFORM_GROUND = 1,
    FT_CONFORM_MAP = 2
} ft_conform_init;

/* A scene of the random stage: the keys of FORMATS.md section 1 that it
 * varies, and, for init = map, the map's text (owned; NULL otherwise). */
typedef struct ft_conform_scene {
    int32_t width, height;
    double w_c, p_up, q;
    uint32_t seed;
    uint64_t taps;
    ft_conform_init init;
    uint64_t max_grains; /* FT_NO_CAP: none */
    int move;            /* schedule = move */
    unsigned record;     /* FT_REC_* bits */
    char *map;           /* init = map: a map file's text, NUL-terminated */
} ft_conform_scene;

/* Random scene number index (from 0) of the stream named by seed: the same
 * (seed, index) gives the same scene whatever the number of scenes asked
 * (FORMATS.md section 10 gives the distribution).  s is overwritten (clear
 * it).  FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_conform_scene_random(uint32_t seed, uint64_t index, ft_conform_scene *s);
/* A deep copy of src into dst (overwritten).  FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_conform_scene_copy(ft_conform_scene *dst, const ft_conform_scene *src);
/* Frees the map and zeroes s; s may be zeroed already. */
FT_EXPORT void ft_conform_scene_clear(ft_conform_scene *s);
/* The scene file of s (FORMATS.md section 1): every key that is not its
 * default, reals as "%.17g", `init = map:MAP_NAME` for a map (MAP_NAME
 * relative to the scene file's folder).  comment (may be NULL) is written
 * as a first `# ` line.  Writes to out; FT_ERR_IO. */
FT_EXPORT ft_error ft_conform_scene_write(const ft_conform_scene *s, const char *map_name,
                                          const char *comment, FILE *out);
/* One line describing s ("L=12 H=5 w_c=3 q=0.5 p_up=0.5 seed=7 taps=4
 * init=map schedule=move ..."), into buf. */
FT_EXPORT void ft_conform_scene_describe(const ft_conform_scene *s, char *buf, size_t size);

/* Shrinking: candidate number k (from 0) of a table of scenes simpler
 * than s, the most reducing first: taps = first_tap when a divergence was
 * seen at tap first_tap (UINT64_MAX: unknown), then fewer taps, a smaller
 * box (a map cropped to it), simpler keys (init, max_grains, schedule, the
 * default record, w_c, q, p_up, seed).  Returns 1 with out filled
 * (overwritten; clear it), 2 when candidate k does not apply to s (out
 * untouched), 0 when k is past the table, -1 for FT_ERR_NOMEM. */
FT_EXPORT int ft_conform_shrink(const ft_conform_scene *s, uint64_t first_tap, size_t k,
                                ft_conform_scene *out);

/* The rule areas of conform's table, and the area that a verdict's rule
 * text names (the first rule it cites; a "format only" verdict is
 * FT_AREA_FORMATS). */
typedef enum ft_area {
    FT_AREA_R6 = 0,
    FT_AREA_R7_R8,
    FT_AREA_R9_R10,
    FT_AREA_R11_R13,
    FT_AREA_FORMATS,
    FT_AREA_COUNT
} ft_area;
FT_EXPORT ft_area ft_area_of_verdict(const ft_verdict *v);
/* "R6", "R7-R8", "R9-R10", "R11-R13", "formats". */
FT_EXPORT const char *ft_area_name(ft_area a);
/* The tap a trace verdict's first divergence is at ("t = T"), or
 * UINT64_MAX when it names none. */
FT_EXPORT uint64_t ft_verdict_tap(const ft_verdict *v);
/* The first record where two draw logs (FORMATS.md section 7) differ,
 * described in buf with the draw it is or follows: its purpose, grain, tap
 * and step ("record 58, the draw u3 of grain 2, tap 3, step 5 (raw output
 * 57): expected `...`, actual `...`"), or "the draw logs agree (N
 * records)".  Returns that draw's tap (0 before the first draw), or
 * UINT64_MAX when they agree. */
FT_EXPORT uint64_t ft_conform_first_draw(const ft_verify_file *expected,
                                         const ft_verify_file *actual, char *buf, size_t size);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_CONFORMANCE_H */
