/* frictris.h - the public interface of the frictris library.
 *
 * frictris is the reference implementation of the friction Tetris model of
 * granular compaction (Ludewig, Dorbolo & Vandewalle).  The normative rules
 * are in spec/MODEL.md (R1..R13) and the file formats in spec/FORMATS.md;
 * every function below cites the rules it implements.
 *
 * Conventions for the whole interface:
 *  - Positions are lattice points (x, y): y is the row (0 = bottom), x the
 *    column on the tilted lattice, a site only when x + y is even (R1).
 *  - Functions that can fail return an ft_error (FT_OK = 0).  Nothing in the
 *    library calls exit() or abort(), prints, or keeps global state.
 *  - Objects are created by *_new / *_read functions and released by the
 *    matching *_free; the caller owns what it created.  NULL is accepted by
 *    every *_free.
 *  - Errors in user input carry an ft_diag with file, line and column.
 */
#ifndef FRICTRIS_H
#define FRICTRIS_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

#define FT_VERSION "1.2.0"      /* library version */
#define FT_SPEC_VERSION "1.1.0" /* version of spec/MODEL.md implemented */

/* ------------------------------------------------------------------ errors */

typedef enum ft_error {
    FT_OK = 0,
    FT_ERR_NOMEM,       /* an allocation failed (runtime failure) */
    FT_ERR_IO,          /* reading or writing a file failed (runtime) */
    FT_ERR_USAGE,       /* bad command-line usage */
    FT_ERR_SYNTAX,      /* malformed input text */
    FT_ERR_RANGE,       /* a value outside its documented range */
    FT_ERR_SIZE,        /* a box larger than the documented caps */
    FT_ERR_KEY,         /* unknown or duplicate key */
    FT_ERR_EXCLUSION,   /* a configuration violates R3 */
    FT_ERR_NOT_SITE,    /* a grain or a request at a position that is not a site */
    FT_ERR_OCCUPIED,    /* placing a grain on an occupied site */
    FT_ERR_EMPTY,       /* no grain where one was required */
    FT_ERR_INADMISSIBLE /* a placement or move that R4 forbids */
} ft_error;

/* A static English sentence for an error code; never NULL. */
const char *ft_error_message(ft_error err);

/* Exit status the program uses for an error: 0 for FT_OK, 1 for runtime
 * failures (FT_ERR_NOMEM, FT_ERR_IO), 2 for everything caused by the
 * user's input or usage. */
int ft_error_exit_status(ft_error err);

/* Where and why an input was refused.  file may be "" (no file, e.g. the
 * embedded default scene or the command line); line and column are 1-based
 * and 0 when unknown. */
typedef struct ft_diag {
    ft_error code;
    char file[512];
    size_t line;
    size_t column;
    char text[512]; /* detail: the key, the value, what was expected */
} ft_diag;

/* Formats "file:line:column: error: text" (parts that are unknown are left
 * out) into buf (always NUL-terminated when size > 0). */
void ft_diag_format(const ft_diag *diag, char *buf, size_t size);

/* Resets diag to FT_OK with empty fields. */
void ft_diag_clear(ft_diag *diag);

/* ------------------------------------------------------ lattice (R1-R5) */

/* Caps on the box (R1 and spec/FORMATS.md): no accepted scene or map can ask
 * for more memory than these allow (about 40 bytes per site). */
#define FT_MAX_WIDTH 1048576
#define FT_MAX_HEIGHT 1048576
#define FT_MAX_SITES 16777216u

typedef enum ft_orient { FT_A = 0, FT_B = 1 } ft_orient;

/* The four neighbour directions of R1. */
typedef enum ft_dir { FT_UL = 0, FT_UR = 1, FT_DL = 2, FT_DR = 3 } ft_dir;

/* What a position holds. */
typedef enum ft_cell {
    FT_CELL_NOT_SITE = -1, /* outside the box or wrong parity */
    FT_CELL_EMPTY = 0,
    FT_CELL_A = 1,
    FT_CELL_B = 2
} ft_cell;

/* One grain: its site and orientation. */
typedef struct ft_grain {
    int32_t x, y;
    ft_orient o;
} ft_grain;

/* A configuration: a box of width L and height H, and its grains.  It keeps
 * a grain list (grains 0..N-1) and a site map that always agree (R2). */
typedef struct ft_config ft_config;

/* Checks L and H against R1 and the caps.  Returns FT_OK, FT_ERR_RANGE
 * (L < 2 or H < 1) or FT_ERR_SIZE (above a cap).  *sites (may be NULL)
 * receives the number of sites. */
ft_error ft_box_check(int64_t width, int64_t height, size_t *sites);

/* An empty box.  Errors as ft_box_check, or FT_ERR_NOMEM. */
ft_error ft_config_new(int32_t width, int32_t height, ft_config **out);
/* The ground state of R5 (every site full, even rows A, odd rows B). */
ft_error ft_config_new_ground(int32_t width, int32_t height, ft_config **out);
/* A deep copy. */
ft_error ft_config_copy(const ft_config *src, ft_config **out);
void ft_config_free(ft_config *cfg);

int32_t ft_config_width(const ft_config *cfg);
int32_t ft_config_height(const ft_config *cfg);
size_t ft_config_site_count(const ft_config *cfg);
size_t ft_config_grain_count(const ft_config *cfg);
/* Sites in row y: L for even rows, L - 1 for odd rows (0 outside 0..H-1). */
size_t ft_config_row_sites(const ft_config *cfg, int32_t y);

/* 1 if (x, y) is a site of the box (R1), else 0. */
int ft_config_is_site(const ft_config *cfg, int32_t x, int32_t y);
/* What (x, y) holds. */
ft_cell ft_config_cell(const ft_config *cfg, int32_t x, int32_t y);
/* Grain number i (0 <= i < N); behaviour for other i is undefined. */
ft_grain ft_config_grain(const ft_config *cfg, size_t i);
/* The number of the grain on (x, y), or -1 if there is none. */
int64_t ft_config_grain_at(const ft_config *cfg, int32_t x, int32_t y);

/* R4: 1 if a grain of orientation o may stand on (x, y), ignoring the grain
 * numbered `self` (pass -1 for a new grain), else 0. */
int ft_admissible(const ft_config *cfg, int32_t x, int32_t y, ft_orient o,
                  int64_t self);

/* Places a new grain (it gets number N).  FT_ERR_NOT_SITE, FT_ERR_OCCUPIED,
 * or FT_ERR_INADMISSIBLE when R4 forbids it; the configuration is unchanged
 * on error. */
ft_error ft_config_place(ft_config *cfg, int32_t x, int32_t y, ft_orient o);

/* Places a grain without the R3 check (for readers that check R3 once for
 * the whole configuration, and for tests that build forbidden states).
 * FT_ERR_NOT_SITE or FT_ERR_OCCUPIED. */
ft_error ft_config_place_unchecked(ft_config *cfg, int32_t x, int32_t y,
                                   ft_orient o);

/* Checks the invariants of R1-R3: every grain on a site, one grain per site,
 * the grain list and the site map in agreement, and R3.  Returns FT_OK, or
 * FT_ERR_NOT_SITE, FT_ERR_OCCUPIED or FT_ERR_EXCLUSION with *why (if why is
 * non-NULL) set to a static sentence naming the rule broken.  For tests,
 * fuzzers and anyone building configurations by hand. */
ft_error ft_config_check(const ft_config *cfg, const char **why);

/* Checks R3 for the whole configuration.  On a violation returns
 * FT_ERR_EXCLUSION and, if the pointers are non-NULL, the lower grain of the
 * first offending pair in site order. */
ft_error ft_config_check_exclusion(const ft_config *cfg, int32_t *x,
                                   int32_t *y);

/* Renumbers the grains 0..N-1 in site order (y ascending, then x ascending),
 * as R11(a) does at the start of every tap. */
void ft_config_renumber(ft_config *cfg);

/* The mirror image x -> 2L-2-x with A <-> B (R1). */
ft_error ft_config_mirror(const ft_config *cfg, ft_config **out);

/* 1 if the two configurations have the same box and the same grains on the
 * same sites (grain numbering is ignored). */
int ft_config_equal(const ft_config *a, const ft_config *b);

/* ------------------------------------------------------ randomness (R6) */

typedef struct ft_rng ft_rng;

/* The stream of R6: gsl_rng_mt19937 seeded with gsl_rng_set(seed).
 * FT_ERR_RANGE for seed 0 (GSL would silently use 4357), FT_ERR_NOMEM. */
ft_error ft_rng_new(uint32_t seed, ft_rng **out);
void ft_rng_free(ft_rng *rng);

/* The next raw 32-bit output of the stream. */
uint32_t ft_rng_raw(ft_rng *rng);
/* U() = raw / 2^32, in [0, 1). */
double ft_rng_uniform(ft_rng *rng);
/* I(n), 1 <= n <= 2^32 - 1: GSL's gsl_rng_uniform_int, uniform in 0..n-1,
 * consuming one or more raw outputs (rejection).  n is not checked. */
uint32_t ft_rng_index(ft_rng *rng, uint32_t n);
/* coin() = (U() < 0.5), i.e. raw < 2^31. */
int ft_rng_coin(ft_rng *rng);
/* The primitives as functions of one raw output: U(raw) = raw / 2^32;
 * I(n): k = floor(raw / floor((2^32 - 1) / n)), accepted (returns 1) when
 * k < n; coin(raw) = (U(raw) < 0.5). */
double ft_rng_uniform_of(uint32_t raw);
int ft_rng_index_of(uint32_t raw, uint32_t n, uint32_t *k);
int ft_rng_coin_of(uint32_t raw);

/* Raw outputs consumed so far. */
uint64_t ft_rng_count(const ft_rng *rng);

/* What a draw is for, set by the rules just before they draw (spec/MODEL.md
 * names each draw; draw logs print these).  Setting it costs a few stores
 * and changes nothing else. */
typedef struct ft_draw_purpose {
    const char *what; /* "rain-site", "rain-orientation", "fall", "pick",
                         "u1", "u2", "u3", or "" */
    uint64_t tap;     /* 0 during the initial packing */
    uint64_t step;    /* rain: the drop; excitation: the step; else 0 */
    int64_t grain;    /* the grain concerned, or -1 */
    int frozen;       /* u1, u2, u3: the picked grain is frozen (draws unused) */
} ft_draw_purpose;

/* One raw output as an observer sees it. */
typedef struct ft_draw {
    uint64_t index;        /* 0-based position in the stream */
    uint32_t raw;
    const char *primitive; /* "U", "I", "coin" or "raw" */
    uint32_t n;            /* for "I": its n */
    ft_draw_purpose purpose;
} ft_draw;

/* An optional observer of every raw output, for draw logs: called after
 * each one, with the primitive that consumed it and the purpose in force. */
typedef void (*ft_rng_observer)(void *ctx, const ft_draw *draw);
void ft_rng_set_observer(ft_rng *rng, ft_rng_observer fn, void *ctx);

/* Sets the purpose of the draws that follow (see ft_draw_purpose). */
void ft_rng_set_purpose(ft_rng *rng, const char *what, uint64_t tap, uint64_t step,
                        int64_t grain, int frozen);
/* The purpose in force. */
ft_draw_purpose ft_rng_purpose(const ft_rng *rng);

/* --------------------------------------------------- deposition (R7-R8) */

/* Called after every change a rule makes to a configuration, for tests and
 * fuzzers that check invariants step by step.  `what` is one of "place",
 * "fall", "move", "turn", "sweep"; grain is the grain's number (-1 for
 * "sweep").  May be NULL. */
typedef void (*ft_step_hook)(void *ctx, const ft_config *cfg,
                             const char *what, int64_t grain);

/* R7: lets grain number g fall until neither DL nor DR is admissible.
 * Returns the number of moves made. */
size_t ft_fall(ft_config *cfg, size_t g, ft_rng *rng, ft_step_hook hook,
               void *hook_ctx);

/* R8: rain into cfg (normally empty) until the top row admits no grain or N
 * reaches max_grains (UINT64_MAX: no cap). */
ft_error ft_rain(ft_config *cfg, uint64_t max_grains, ft_rng *rng,
                 ft_step_hook hook, void *hook_ctx);

/* ------------------------------------------------ obstacles and loads (R9-R10) */

typedef enum ft_obstacle_kind {
    FT_OBS_NONE = 0,
    FT_OBS_FLOOR,
    FT_OBS_WALL_LEFT,
    FT_OBS_WALL_RIGHT,
    FT_OBS_GRAIN
} ft_obstacle_kind;

typedef struct ft_obstacle {
    ft_obstacle_kind kind;
    int32_t x, y; /* the obstacle grain's site when kind == FT_OBS_GRAIN */
} ft_obstacle;

/* R9: the obstacle of the grain on (x, y) in direction d (FT_DL or FT_DR).
 * Requires a grain on (x, y). */
ft_obstacle ft_obstacle_of(const ft_config *cfg, int32_t x, int32_t y,
                           ft_dir d);

/* R9: 1 if the grain on (x, y) is stable (neither obstacle is NONE). */
int ft_grain_stable(const ft_config *cfg, int32_t x, int32_t y);
/* Number of grains that are not stable (0: the configuration is relaxed). */
size_t ft_config_unstable_count(const ft_config *cfg);

/* The totals of R10. */
typedef struct ft_totals {
    double F;        /* weight on the floor */
    double WL, WR;   /* weight on the left and right walls */
    double U;        /* unsupported weight */
    size_t n_frozen; /* grains with load >= w_c */
} ft_totals;

/* Loads of every grain, indexed by site (ft_config_site_index()); entries
 * of empty sites are 0 and not frozen. */
typedef struct ft_loads {
    size_t n_sites;
    double *load;    /* n_sites entries */
    uint8_t *frozen; /* n_sites entries, 1 = frozen */
    ft_totals totals;
} ft_loads;

/* Allocates load and frozen arrays for cfg's box. */
ft_error ft_loads_init(ft_loads *loads, const ft_config *cfg);
void ft_loads_release(ft_loads *loads);

/* R10: computes every load of cfg as it stands (relaxed or not) for the
 * threshold w_c >= 0 (may be +inf) and the axis share q in [0, 1], in the
 * evaluation order of R10, in IEEE-754 binary64.  loads must have been
 * initialised for cfg's box. */
void ft_loads_compute(const ft_config *cfg, double w_c, double q,
                      ft_loads *loads);

/* R15: the arithmetic of the loads.  DOUBLE is R10's binary64, the
 * model; the others are variants for accuracy studies. */
typedef enum ft_precision {
    FT_PRECISION_DOUBLE = 0,
    FT_PRECISION_FLOAT,       /* binary32 */
    FT_PRECISION_LONG_DOUBLE, /* C's long double (x87 80-bit on x86-64) */
    FT_PRECISION_EXACT        /* exact dyadic rationals (GMP) */
} ft_precision;
/* "double", "float", "long_double", "exact" (the scene key's values). */
const char *ft_precision_name(ft_precision p);

/* R15: R10 in the arithmetic p, on the same geometry and in the same order:
 * q is converted to p's type (rounded to nearest; exactly for EXACT), each
 * load is compared with w_c exactly, and the results are rounded to the
 * nearest binary64 for loads.  DOUBLE gives ft_loads_compute's results.
 * FT_OK or FT_ERR_NOMEM (scratch space). */
ft_error ft_loads_compute_in(const ft_config *cfg, double w_c, double q, ft_precision p,
                             ft_loads *loads);

/* R15: how far the arithmetic p is from exact arithmetic on cfg, every
 * difference computed exactly and then rounded to nearest. */
typedef struct ft_precision_error {
    double max_abs;       /* largest |load_p - load_exact| over the grains */
    double max_rel;       /* largest |load_p - load_exact| / load_exact */
    double totals_abs;    /* largest |T_p - T_exact| over T = F, WL, WR, U */
    double conservation;  /* |F + WL + WR + U - N| of p's totals */
    size_t frozen_differ; /* grains whose frozen flag differs from exact */
    size_t grains;
} ft_precision_error;
ft_error ft_precision_compare(const ft_config *cfg, double w_c, double q, ft_precision p,
                              ft_precision_error *out);

/* R14: R10 computed by the fast engine on its grid: the same bits as
 * ft_loads_compute.  FT_OK or FT_ERR_NOMEM. */
ft_error ft_loads_compute_fast(const ft_config *cfg, double w_c, double q, ft_loads *loads);

/* The index of site (x, y) in site order (y ascending, then x ascending);
 * (x, y) must be a site. */
size_t ft_config_site_index(const ft_config *cfg, int32_t x, int32_t y);

/* The rigorous bound of spec/MODEL.md R10 on |F + WL + WR + U - N| for a
 * configuration of n grains, in binary64. */
double ft_conservation_bound(size_t n);

/* ------------------------------------------------------------ scene */

typedef enum ft_init { FT_INIT_RAIN = 0, FT_INIT_GROUND, FT_INIT_MAP } ft_init;
typedef enum ft_schedule { FT_SCHEDULE_TAP = 0, FT_SCHEDULE_MOVE } ft_schedule;
/* Which code computes the model: the reference path (as the spec reads) or
 * the fast engine, which gives byte-identical results (MODEL.md, Engines). */
typedef enum ft_engine { FT_ENGINE_REF = 0, FT_ENGINE_FAST } ft_engine;

/* Observables a trace records (R12); t is always recorded. */
enum {
    FT_REC_RHO = 1u << 0,
    FT_REC_MU = 1u << 1,
    FT_REC_R = 1u << 2,
    FT_REC_PHI = 1u << 3,
    FT_REC_N = 1u << 4,
    FT_REC_ALL = FT_REC_RHO | FT_REC_MU | FT_REC_R | FT_REC_PHI | FT_REC_N
};

#define FT_NO_CAP UINT64_MAX /* max_grains: no cap */
#define FT_MAX_TAPS 1000000000000ull
#define FT_PATH_MAX 4096

/* One run's description (spec/FORMATS.md, "Scene file"). */
typedef struct ft_scene {
    int32_t width, height;
    double w_c; /* >= 0, may be +inf */
    double p_up, q; /* in [0, 1] */
    uint32_t seed;  /* in [1, 2^32 - 1] */
    uint64_t taps;  /* in [0, FT_MAX_TAPS] */
    ft_init init;
    char init_map[FT_PATH_MAX]; /* the map's path when init == FT_INIT_MAP */
    uint64_t max_grains;        /* FT_NO_CAP or a count */
    ft_schedule schedule;
    unsigned record;            /* FT_REC_* bits */
    ft_engine engine;
    ft_precision precision;     /* R15; anything but DOUBLE needs engine = ref */
    unsigned given;             /* FT_KEY_* bits of the keys set explicitly;
                                   ignored by ft_scene_equal */
} ft_scene;

/* The scene keys, as bits for ft_scene.given. */
enum {
    FT_KEY_WIDTH = 1u << 0,
    FT_KEY_HEIGHT = 1u << 1,
    FT_KEY_W_C = 1u << 2,
    FT_KEY_P_UP = 1u << 3,
    FT_KEY_Q = 1u << 4,
    FT_KEY_SEED = 1u << 5,
    FT_KEY_TAPS = 1u << 6,
    FT_KEY_INIT = 1u << 7,
    FT_KEY_MAX_GRAINS = 1u << 8,
    FT_KEY_SCHEDULE = 1u << 9,
    FT_KEY_RECORD = 1u << 10,
    FT_KEY_ENGINE = 1u << 11,
    FT_KEY_PRECISION = 1u << 12
};

/* The scene keys, in the order of spec/FORMATS.md section 1. */
size_t ft_scene_key_count(void);
const char *ft_scene_key_name(size_t k); /* NULL for k >= the count */

/* Largest scene file accepted, and longest line (spec/FORMATS.md). */
#define FT_SCENE_MAX_BYTES (16u << 20)
#define FT_SCENE_MAX_LINE 8192u

/* The defaults of spec/MODEL.md: L = H = 40, w_c = 12, p_up = 0.5, q = 0.5,
 * seed = 1, taps = 1000, init = rain, schedule = tap, no cap, record all. */
void ft_scene_default(ft_scene *scene);

/* Parses scene text (len bytes, need not be NUL-terminated) over *scene,
 * which holds the defaults or earlier settings; keys given replace them.
 * file names the source in diagnostics.  Relative map paths are resolved
 * against base_dir when it is non-NULL and non-empty.  On error *scene may
 * be partly updated and diag says where and why. */
ft_error ft_scene_parse(ft_scene *scene, const char *text, size_t len,
                        const char *file, const char *base_dir,
                        ft_diag *diag);

/* Sets one key from "KEY=VALUE" (the --set option).  Relative map paths
 * are kept as given (relative to the working directory). */
ft_error ft_scene_set(ft_scene *scene, const char *assignment, ft_diag *diag);

/* Checks the combined constraints (the box against the caps). */
ft_error ft_scene_validate(const ft_scene *scene, ft_diag *diag);

/* Writes scene as a scene file that ft_scene_parse reads back to an equal
 * scene.  Returns FT_OK or FT_ERR_IO. */
ft_error ft_scene_write(const ft_scene *scene, FILE *out);

/* 1 if the two scenes are equal key by key (doubles compared bitwise). */
int ft_scene_equal(const ft_scene *a, const ft_scene *b);

/* ------------------------------------------------------------- maps */

/* Reads a map (spec/FORMATS.md, "Map file") from len bytes of text.  Checks
 * every character, the sizes and R3.  file names the source in
 * diagnostics.  *out is owned by the caller. */
ft_error ft_map_parse(const char *text, size_t len, const char *file,
                      ft_config **out, ft_diag *diag);

/* Writes cfg in the map format (trailing spaces omitted). */
ft_error ft_map_write(const ft_config *cfg, FILE *out);

/* Writes the loads dump of spec/FORMATS.md for cfg and computed loads. */
ft_error ft_loads_write(const ft_config *cfg, const ft_loads *loads,
                        FILE *out);

/* ---------------------------------------------- taps and observables */

/* R12: the number of rows of the bottom region, max(1, floor(H / 4)). */
int32_t ft_region_rows(int32_t height);

/* R12: rho, grains in the bottom region over sites in the region. */
double ft_config_bottom_density(const ft_config *cfg);

/* One observation of R12. */
typedef struct ft_obs {
    uint64_t t;
    double rho, mu, R, phi;
    size_t N;
} ft_obs;

/* A running simulation: the configuration, the random stream, the loads. */
typedef struct ft_sim ft_sim;

/* Builds the initial packing of scene (rain, ground or the given map; a map
 * is relaxed by R11(d) first) and computes its observables (t = 0).
 * initial: the configuration for init = map (copied; may be NULL
 * otherwise).  FT_ERR_RANGE/SIZE for an invalid scene, FT_ERR_NOMEM. */
ft_error ft_sim_new(const ft_scene *scene, const ft_config *initial,
                    ft_sim **out);
/* Observers installed from the start of a run, so that they see the initial
 * packing's draws and steps too.  Any field may be NULL. */
typedef struct ft_sim_options {
    ft_step_hook hook;        /* after every placement, fall, move, turn, sweep */
    void *hook_ctx;
    ft_rng_observer observer; /* after every raw output of the stream */
    void *observer_ctx;
} ft_sim_options;

/* As ft_sim_new, with options (may be NULL).  FT_ERR_USAGE for a hook or
 * an observer with engine = fast: steps and draws are shown by the
 * reference path only. */
ft_error ft_sim_new_with(const ft_scene *scene, const ft_config *initial,
                         const ft_sim_options *options, ft_sim **out);
void ft_sim_free(ft_sim *sim);

/* Installs a step hook called after every placement, fall, move, turn and
 * sweep from now on (tests and fuzzers).  fn may be NULL.  No effect with
 * engine = fast. */
void ft_sim_set_hook(ft_sim *sim, ft_step_hook fn, void *ctx);

/* R11: one tap, then the observables of R12 for it. */
void ft_sim_tap(ft_sim *sim);

/* The observables of the last tap (t = 0 right after ft_sim_new). */
ft_obs ft_sim_observe(const ft_sim *sim);

/* The configuration as it stands.  The pointer stays valid, and the same,
 * for the life of sim; with engine = fast the grains live in the engine's
 * grid and this call copies them into it (numbered in site order, as the
 * reference path numbers them after a tap): call it again after a tap. */
const ft_config *ft_sim_config(const ft_sim *sim);
/* The run's stream (R6); NULL with engine = fast, which draws from its own
 * inlined copy of the same stream. */
ft_rng *ft_sim_rng(ft_sim *sim);

/* The loads of the current configuration for the scene's w_c and q
 * (computed now if the run did not need them). */
const ft_loads *ft_sim_loads(ft_sim *sim);

/* The number of R10 load passes the run has made so far (R13: it stays 0
 * for w_c = inf when neither R nor phi is recorded). */
uint64_t ft_sim_load_passes(const ft_sim *sim);

/* ------------------------------------------------------ draw logs (R6) */

/* A draw log (spec/FORMATS.md section 7): one line per raw output naming
 * what it decided, and one per change to the configuration. */
typedef struct ft_drawlog ft_drawlog;

/* A log writing to out (not owned) for a run of scene; writes the header.
 * Install it with ft_drawlog_options().  NULL on allocation failure. */
ft_drawlog *ft_drawlog_new(FILE *out, const ft_scene *scene);
void ft_drawlog_free(ft_drawlog *log);
/* Options that route a run's draws and steps to log. */
ft_sim_options ft_drawlog_options(ft_drawlog *log);

/* ------------------------------------------ vectors and verification */

/* Writes every test vector of spec/vectors/ (spec/vectors/README.md) into
 * dir, creating it and its subfolders; SHA256SUMS and README.md are not
 * written here.  FT_ERR_IO with diag on a file that cannot be written. */
ft_error ft_vectors_generate(const char *dir, ft_diag *diag);

/* The outcome of comparing an output with a vector's. */
typedef struct ft_verdict {
    int pass;            /* 1: identical */
    char file[512];      /* the compared (actual) file */
    size_t line;         /* its line of the first divergence, 0 if none */
    char where[160];     /* "t = 6, column mu", "site (x = 4, y = 2)", ... */
    char expected[640], actual[640];
    char rule[320];      /* the rules that govern the step that diverged */
    char note[64];       /* "format only" when every value agrees */
} ft_verdict;

/* Each compares the actual file with the expected one (a vector's) in the
 * format named and fills v.  FT_OK whether or not they agree; an error only
 * when a file cannot be read (FT_ERR_USAGE, with diag) or memory runs out.
 * rule (maps only) names what produced the configuration. */
ft_error ft_verify_trace(const char *expected, const char *actual, ft_verdict *v, ft_diag *diag);
ft_error ft_verify_map(const char *expected, const char *actual, const char *rule,
                       ft_verdict *v, ft_diag *diag);
ft_error ft_verify_loads(const char *expected, const char *actual, ft_verdict *v, ft_diag *diag);
ft_error ft_verify_draws(const char *expected, const char *actual, ft_verdict *v, ft_diag *diag);
/* "PASS what FILE", or "FAIL what FILE:LINE: ..." with expected, actual and
 * the governing rule on three more lines. */
void ft_verdict_print(const ft_verdict *v, const char *what, FILE *out);

/* ------------------------------------------------ sweeps (FORMATS.md 8) */

/* A sweep: a grid of scenes (spec/FORMATS.md section 8). */
typedef struct ft_sweep ft_sweep;

/* Parses a sweep file.  Paths in it (scene, out, init = map:) are relative
 * to base_dir (the sweep file's folder; may be NULL).  Every value is
 * checked as --set would check it; errors name file, line and column. */
ft_error ft_sweep_parse(const char *text, size_t len, const char *file, const char *base_dir,
                        ft_sweep **out, ft_diag *diag);
void ft_sweep_free(ft_sweep *sw);

/* The base scene file ("" if none), the output folder, whether final maps
 * are kept, and the number of runs (grid points x seeds). */
const char *ft_sweep_base_scene(const ft_sweep *sw);
const char *ft_sweep_out_dir(const ft_sweep *sw);
int ft_sweep_maps(const ft_sweep *sw);
size_t ft_sweep_runs(const ft_sweep *sw);

/* The index columns: the keys the sweep lists, in order, then "seed". */
size_t ft_sweep_columns(const ft_sweep *sw);
const char *ft_sweep_column(const ft_sweep *sw, size_t k);
/* Run i's value of column k, as the sweep file spells it. */
void ft_sweep_value(const ft_sweep *sw, size_t i, size_t k, char *buf, size_t size);
/* Run i's name: "key=value" pairs joined by '_' (a file name). */
void ft_sweep_name(const ft_sweep *sw, size_t i, char *buf, size_t size);
/* Run i's scene: base with the run's values set.  FT_ERR_SIZE/RANGE with
 * diag when the combination is not a valid scene. */
ft_error ft_sweep_scene(const ft_sweep *sw, size_t i, const ft_scene *base, ft_scene *scene,
                        ft_diag *diag);

/* ------------------------------------------- fits (spec/ANALYSIS.md F1-F5) */

#define FT_FIT_MAX_PARAMS 6

/* A fit's outcome.  value[j] and error[j] (one standard error) for the
 * parameters named names[j], j < p.  With data errors sigma given, errors
 * come from the covariance; without, they are scaled by sqrt(chi2_dof).
 * converged = 0 and message say why a fit failed. */
typedef struct ft_fit_result {
    int converged;
    size_t n, p;
    const char *names[FT_FIT_MAX_PARAMS];
    double value[FT_FIT_MAX_PARAMS], error[FT_FIT_MAX_PARAMS];
    double chi2, chi2_dof; /* (weighted) sum of squared residuals, per dof */
    double covariance01;   /* F3 with intercept: cov(intercept, slope) */
    size_t iterations;
    char message[160];
} ft_fit_result;

/* Every fit takes n points (x[i], y[i]) with optional errors sigma[i] > 0
 * (NULL: unknown, equal), n > number of parameters, and returns FT_OK, or
 * FT_ERR_RANGE (bad data, or no convergence: r->message says which) or
 * FT_ERR_NOMEM. */

/* F1: rho(t) = rho_inf - drho / (1 + B ln(1 + t/tau)); parameters rho_inf,
 * drho, B > 0, tau > 0 (taps). */
ft_error ft_fit_inverse_log(const double *t, const double *rho, const double *sigma, size_t n,
                            ft_fit_result *r);
/* F2: rho_inf(w_c) = a + b tanh((ln w_c - ln w_c*) / s); parameters a, b,
 * w_c* > 0, s > 0.  Every w_c must be finite and positive. */
ft_error ft_fit_tanh(const double *w_c, const double *rho_inf, const double *sigma, size_t n,
                     ft_fit_result *r);
/* F3: y = slope x (through_origin) or y = intercept + slope x. */
ft_error ft_fit_line(const double *x, const double *y, const double *sigma, size_t n,
                     int through_origin, ft_fit_result *r);
/* F4: R = 1 - (chi/h)(1 - exp(-h/chi)), chi = chi_0 x with x = w_c / w_c*
 * (> 0) and h[i] the pile's height (rows) at each point; parameter
 * chi_0 > 0 (rows). */
ft_error ft_fit_janssen(const double *x, const double *R, const double *sigma, size_t n,
                        const double *h, ft_fit_result *r);
/* F5: mu = mu_0 + c (rho_inf - rho)^beta, every rho < rho_inf; parameters
 * mu_0, c > 0, beta. */
ft_error ft_fit_mobility(const double *rho, const double *mu, const double *sigma, size_t n,
                         double rho_inf, ft_fit_result *r);

/* Splits increasing times t[0..n) into log-spaced windows, per_decade of
 * them per factor 10 (t < 1 alone), each holding at least one point:
 * start[k] is the first index of window k, start[count] = n.  start has
 * room for max + 1 entries.  Returns count (<= max). */
size_t ft_fit_log_windows(const double *t, size_t n, size_t per_decade, size_t *start, size_t max);

/* ------------------------------------------- analysis (spec/ANALYSIS.md) */

/* A trace read back (spec/FORMATS.md section 3): n observations; columns
 * the trace does not record are NaN. */
typedef struct ft_trace {
    size_t n;
    double *t, *rho, *mu, *R, *phi;
} ft_trace;

/* Parses a trace; errors name file, line and column. */
ft_error ft_trace_parse(const char *text, size_t len, const char *file, ft_trace *tr, ft_diag *diag);
void ft_trace_release(ft_trace *tr);

/* A point: one scene's runs for several seeds, analysed (ANALYSIS.md A1-A3). */
typedef struct ft_point_analysis {
    size_t seeds, taps;
    /* A1: log windows (10 a decade) of the seed-mean rho(t), with errors
     * from the seeds' spread (weighted = 1 when every error is > 0) */
    size_t windows;
    double *window_t, *window_rho, *window_sigma;
    int weighted;
    ft_fit_result f1; /* F1 on the windows; for a flat trace (rho_late within
                         2 errors of the first window) rho_inf = rho_late,
                         drho = 0, B = tau = NaN; when the fit's
                         rho_inf lies outside [rho_late, 1] or its error
                         is wider than that interval, rho_inf is the
                         interval's midpoint, error half its width */
    int flat, bounded;
    /* A2: means over the last tenth of the taps, with errors over seeds */
    double rho_late, rho_late_err, R_late, R_late_err, phi_late, phi_late_err, mu_late,
        mu_late_err;
    /* A3: mobility: (rho, mu) of the windows with t >= 1 and rho < rho_inf,
     * and F5 on them (f5.converged = 0 if it could not be fitted) */
    size_t mobility_points;
    double *mobility_rho, *mobility_mu, *mobility_sigma;
    ft_fit_result f5;
} ft_point_analysis;

/* Analyses the traces tr[0..seeds) of one point (same taps each).
 * FT_ERR_RANGE if they differ in length; the fits' own failures are in
 * f1/f5 (converged, message).  Release with ft_point_analysis_release. */
ft_error ft_analyze_point(const ft_trace *tr, size_t seeds, ft_point_analysis *pa);
void ft_point_analysis_release(ft_point_analysis *pa);

/* ---------------------------------------------------- pictures (PNG) */

/* Pictures of a configuration: RGB pixels and PNG files (src/render.c).
 *
 * Draws the tilted lattice of spec/MODEL.md R1 with every grain (R2) as a
 * rectangle along its long axis, in one of three views: the grains grey by
 * orientation, the frozen grains of R10 in black (the paper's figure 1,
 * bottom), or every grain coloured by its R10 load.  The walls and the
 * floor are thin black lines.
 *
 * Geometry (all lengths in pixels; c is the cell size, options.cell):
 *  - The centre of site (x, y) is the pixel corner ((x + 1) c, (H - y) c):
 *    image x grows to the right, image y downwards.  The four neighbours of
 *    a site are at (+-c, +-c), a distance d = c sqrt(2) away.
 *  - The image is 2 L c pixels wide and (H + 1) c high.  The left wall
 *    (x = -1) runs along pixel column 0, the right wall (x = 2L-1) along the
 *    last column and the floor (y = -1) along the last row, each
 *    FT_RENDER_FRAME_PX(c) pixels thick, drawn over everything else.
 *  - A grain is the rectangle centred on its site with half-length 3/5 d
 *    along its long axis ("/", pixel direction (+1, -1), for A; "\" for B)
 *    and half-width 3/10 d across it.  A pixel belongs to it when the
 *    pixel's centre lies strictly inside; this is decided in integers
 *    (no rounding, no anti-aliasing).  With s = dx - dy and t = dx + dy
 *    (dx, dy: the pixel centre minus the site centre, integers as s and t
 *    always are), an A covers 5|s| < 6c and 5|t| < 3c, a B 5|t| < 6c and
 *    5|s| < 3c.
 *  - Exactness: in units of d along the two diagonals the sites form the
 *    integer square lattice, an A grain is [-0.6, 0.6] x [-0.3, 0.3] and a
 *    B grain [-0.3, 0.3] x [-0.6, 0.6].  Two grains of one orientation one
 *    step apart along their axis overlap (0.6 + 0.6 > 1): the pair that R3
 *    forbids.  Every pair that R3 allows is disjoint: same orientation one
 *    step across the axis (0.3 + 0.3 < 1), different orientations one step
 *    apart (0.6 + 0.3 < 1), and any two grains further apart (their
 *    bounding boxes, +-0.9 c around the centres, are 2 c or more apart).
 *    No pixel centre can lie in two disjoint rectangles, whatever c.
 *  - For c >= 5 no grain reaches the walls' or the floor's line; below
 *    that the frame may hide a pixel of a grain next to a wall.
 *
 * Colours (RGB): background and empty sites white; the grains view draws A
 * grains FT_RENDER_GREY_A and B grains FT_RENDER_GREY_B (R = G = B); the
 * frozen view draws the grains with load >= w_c (R10) FT_RENDER_GREY_FROZEN
 * and leaves the others out; the loads view colours every grain by
 * ft_render_ramp(log(load) / log(max load)) (t = 0 when the largest load is
 * 1).  Grains are drawn in site order, so that the picture depends only on
 * the configuration, not on the grains' numbering.  A configuration that
 * violates R3 (ft_config_place_unchecked) is drawn too, a later grain over
 * an earlier one.
 *
 * Loads are those of the configuration as it stands (not relaxed again),
 * as `frictris loads` prints them.
 */
/* What the picture shows. */
typedef enum ft_render_view {
    FT_VIEW_GRAINS = 0, /* every grain, grey by orientation */
    FT_VIEW_FROZEN,     /* only the frozen grains (load >= w_c), black */
    FT_VIEW_LOADS       /* every grain coloured by its load */
} ft_render_view;

typedef struct ft_render_options {
    ft_render_view view;
    int cell;   /* c, pixels between a site and its neighbours along x and
                   along y: FT_RENDER_CELL_MIN..FT_RENDER_CELL_MAX */
    double w_c; /* R10 threshold, >= 0, may be +inf (frozen and loads views) */
    double q;   /* R10 axis share, in [0, 1] (frozen and loads views) */
} ft_render_options;

#define FT_RENDER_CELL_MIN 1
#define FT_RENDER_CELL_MAX 64
#define FT_RENDER_CELL_DEFAULT 8

/* Caps: an image side at most 1000000 pixels (the limit of a default
 * libpng reader), and at most 256 MiB of RGB pixels (3 bytes each). */
#define FT_RENDER_MAX_SIDE 1000000u
#define FT_RENDER_MAX_BYTES ((uint64_t)256 << 20)

/* The grey levels (R = G = B) of the views and the frame. */
#define FT_RENDER_WHITE 0xFF
#define FT_RENDER_GREY_A 0x50
#define FT_RENDER_GREY_B 0xA8
#define FT_RENDER_GREY_FROZEN 0x00
#define FT_RENDER_GREY_FRAME 0x00

/* Thickness of the wall and floor lines for cell size c, in pixels. */
#define FT_RENDER_FRAME_PX(c) ((c) < 16 ? 1 : (c) / 16)

/* The defaults: grains view, cell 8, w_c = 12, q = 0.5 (spec/MODEL.md). */
void ft_render_options_default(ft_render_options *opt);

/* "grains", "frozen", "loads"; "?" for a value outside the enum. */
const char *ft_render_view_name(ft_render_view view);
/* The view named name (as ft_render_view_name spells it): FT_OK, or
 * FT_ERR_RANGE for any other string (*view unchanged). */
ft_error ft_render_view_parse(const char *name, ft_render_view *view);

/* The colour of position t in [0, 1] on the loads view's ramp: 129 levels
 * (t rounded to a multiple of 1/128) interpolated between 9 stops of the
 * viridis colour map, dark violet (t = 0) to yellow (t = 1), in integer
 * arithmetic.  Its luma 0.2126 R + 0.7152 G + 0.0722 B increases strictly
 * with the level.  t below 0 or NaN counts as 0, above 1 as 1. */
void ft_render_ramp(double t, uint8_t rgb[3]);

/* The image size for cfg at opt->cell: *width = 2 L c, *height = (H + 1) c.
 * FT_ERR_RANGE for options outside their ranges (any view: cell, view,
 * w_c, q), FT_ERR_SIZE for an image over the caps above (the sizes are
 * still stored). */
ft_error ft_render_size(const ft_config *cfg, const ft_render_options *opt,
                        uint32_t *width, uint32_t *height);

/* Renders cfg into a new buffer of *width x *height RGB pixels, 3 bytes
 * each (R, G, B), rows top to bottom without padding.  *pixels is
 * malloc'ed and owned by the caller, who releases it with free().  Errors
 * as ft_render_size, or FT_ERR_NOMEM; on error *pixels is NULL. */
ft_error ft_render_rgb(const ft_config *cfg, const ft_render_options *opt,
                       uint8_t **pixels, uint32_t *width, uint32_t *height);

/* Writes width x height RGB pixels (as ft_render_rgb makes them) to out as
 * an 8-bit RGB, non-interlaced PNG: compression level 6, filter "none",
 * IDAT chunks of 8192 bytes, no time chunk, one tEXt "Software" =
 * "frictris FT_VERSION".  The same pixels give the same bytes (for one
 * build of libpng and zlib).  The stream is flushed.  FT_ERR_SIZE for
 * sizes over the caps (or 0), FT_ERR_NOMEM, FT_ERR_IO when writing fails
 * (libpng's errors are caught; nothing aborts).  out is not closed; after
 * an error it holds a partial file. */
ft_error ft_render_write_png(const uint8_t *pixels, uint32_t width, uint32_t height,
                             FILE *out);

/* ft_render_rgb, then ft_render_write_png: errors of both. */
ft_error ft_render_png(const ft_config *cfg, const ft_render_options *opt, FILE *out);

/* --------------------------------------------------------- trace (R12) */

/* Writes the trace header "t,rho,mu,R,phi,N" restricted to record. */
ft_error ft_trace_write_header(unsigned record, FILE *out);
/* Writes one trace line for obs. */
ft_error ft_trace_write_line(unsigned record, const ft_obs *obs, FILE *out);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_H */
