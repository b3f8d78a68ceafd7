/* model.h - the friction Tetris model, spec/MODEL.md R1-R15 (libfrictris_model).
 *
 * Everything the model computes, and nothing else: the lattice and its
 * grains (R1-R5), the one random stream (R6), falling and rain (R7-R8),
 * obstacles and loads (R9-R10), the decisions of a tap (R11), observables
 * (R12-R13), the run of a scene's parameters by either engine (R14) and the
 * loads in other arithmetics (R15).  It uses libc and libm only: no files,
 * no paths, no streams.  File formats are in io.h; the exact arithmetic of
 * R15 is in exact.h.  The conventions are common.h's.
 *
 * Positions are lattice points (x, y): y is the row (0 = bottom), x the
 * column on the tilted lattice, a site only when x + y is even (R1).
 */
#ifndef FRICTRIS_MODEL_H
#define FRICTRIS_MODEL_H

#include "frictris/common.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------ lattice (R1-R5) */

/* The box's range (R1): L >= 2 so that the walls never coincide, H >= 1;
 * and caps, so that no accepted box can ask for more memory than these
 * allow (about 40 bytes per site). */
#define FT_MIN_WIDTH 2
#define FT_MIN_HEIGHT 1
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

/* A configuration: a box of width L and height H, and its grains
 * (numbered 0..N-1).  It keeps a grain list and a site map that always
 * agree (R2). */
typedef struct ft_config ft_config;

/* Checks L and H against R1 and the caps.  FT_OK, FT_ERR_RANGE (L < 2 or
 * H < 1) or FT_ERR_SIZE (above a cap).  *sites (may be NULL) receives the
 * number of sites on success. */
FT_EXPORT ft_error ft_config_check_box(int64_t width, int64_t height, size_t *sites);

/* An empty box.  Errors as ft_config_check_box, or FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_config_new(int32_t width, int32_t height, ft_config **out);
/* The ground state of R5: every site full, even rows A, odd rows B. */
FT_EXPORT ft_error ft_config_new_ground(int32_t width, int32_t height, ft_config **out);
/* A deep copy (grain numbers kept). */
FT_EXPORT ft_error ft_config_copy(const ft_config *src, ft_config **out);
/* The mirror image x -> 2L-2-x with A <-> B (R1), numbered in site order. */
FT_EXPORT ft_error ft_config_mirror(const ft_config *cfg, ft_config **out);
FT_EXPORT void ft_config_free(ft_config *cfg);

FT_EXPORT int32_t ft_config_width(const ft_config *cfg);
FT_EXPORT int32_t ft_config_height(const ft_config *cfg);
FT_EXPORT size_t ft_config_site_count(const ft_config *cfg);
FT_EXPORT size_t ft_config_grain_count(const ft_config *cfg);
/* Sites in row y: L for even rows, L - 1 for odd rows, 0 outside 0..H-1. */
FT_EXPORT size_t ft_config_row_sites(const ft_config *cfg, int32_t y);
/* The index of site (x, y) in site order (y ascending, then x ascending);
 * SIZE_MAX when (x, y) is not a site. */
FT_EXPORT size_t ft_config_site_index(const ft_config *cfg, int32_t x, int32_t y);

/* 1 if (x, y) is a site of the box (R1), else 0. */
FT_EXPORT int ft_config_is_site(const ft_config *cfg, int32_t x, int32_t y);
/* What (x, y) holds (any position). */
FT_EXPORT ft_cell ft_config_cell(const ft_config *cfg, int32_t x, int32_t y);
/* Grain number i, 0 <= i < N; {0, 0, FT_A} for i >= N. */
FT_EXPORT ft_grain ft_config_grain(const ft_config *cfg, size_t i);
/* The number of the grain on (x, y), or -1 if there is none (any position). */
FT_EXPORT int64_t ft_config_grain_at(const ft_config *cfg, int32_t x, int32_t y);

/* R4: 1 if a grain of orientation o may stand on (x, y), ignoring the grain
 * numbered self (-1 for a new grain), else 0. */
FT_EXPORT int ft_config_admissible(const ft_config *cfg, int32_t x, int32_t y, ft_orient o,
                                   int64_t self);

/* Places a new grain (it gets number N): FT_ERR_ARG for an o that is
 * neither FT_A nor FT_B, FT_ERR_NOT_SITE, FT_ERR_OCCUPIED, or
 * FT_ERR_INADMISSIBLE when R4 forbids it; unchanged on error.  (A grain of
 * another orientation is not admissible either: ft_config_admissible is 0.) */
FT_EXPORT ft_error ft_config_place(ft_config *cfg, int32_t x, int32_t y, ft_orient o);
/* Places a grain without R3's check, for readers that check R3 once for
 * the whole configuration and for tests that build forbidden states:
 * FT_ERR_ARG (o as ft_config_place), FT_ERR_NOT_SITE or FT_ERR_OCCUPIED. */
FT_EXPORT ft_error ft_config_place_unchecked(ft_config *cfg, int32_t x, int32_t y, ft_orient o);

/* R1-R3: every grain on a site, one grain per site, list and map in
 * agreement, R3.  FT_OK, or FT_ERR_NOT_SITE, FT_ERR_OCCUPIED or
 * FT_ERR_EXCLUSION with *why (may be NULL) a static sentence naming the
 * rule broken. */
FT_EXPORT ft_error ft_config_check(const ft_config *cfg, const char **why);
/* R3 alone: FT_OK, or FT_ERR_EXCLUSION and the lower grain of the first
 * offending pair in site order in *x, *y (each may be NULL). */
FT_EXPORT ft_error ft_config_check_exclusion(const ft_config *cfg, int32_t *x, int32_t *y);

/* R11(a): renumbers the grains 0..N-1 in site order. */
FT_EXPORT void ft_config_renumber(ft_config *cfg);

/* 1 if a and b have the same box and the same grains on the same sites
 * (numbering ignored). */
FT_EXPORT int ft_config_equal(const ft_config *a, const ft_config *b);

/* ------------------------------------------------------- obstacles (R9) */

typedef enum ft_obstacle_kind {
    FT_OBS_NONE = 0,
    FT_OBS_FLOOR,
    FT_OBS_WALL_LEFT,
    FT_OBS_WALL_RIGHT,
    FT_OBS_GRAIN
} ft_obstacle_kind;

typedef struct ft_obstacle {
    ft_obstacle_kind kind;
    int32_t x, y; /* the obstacle grain's site when kind == FT_OBS_GRAIN, else 0 */
} ft_obstacle;

/* R9: the obstacle of the grain on (x, y) in direction d (FT_DL or FT_DR).
 * FT_OBS_NONE for another d or when there is no grain on (x, y). */
FT_EXPORT ft_obstacle ft_config_obstacle(const ft_config *cfg, int32_t x, int32_t y, ft_dir d);
/* R9: 1 if the grain on (x, y) is stable (neither obstacle is NONE). */
FT_EXPORT int ft_config_stable(const ft_config *cfg, int32_t x, int32_t y);
/* The number of grains that are not stable (0: the configuration is relaxed). */
FT_EXPORT size_t ft_config_unstable_count(const ft_config *cfg);

/* ---------------------------------------------------- randomness (R6) */

/* The one random stream of R6: MT19937 seeded as Matsumoto and Nishimura's
 * init_genrand (GSL's gsl_rng_mt19937 with gsl_rng_set, raw output for raw
 * output), and the draw primitives U, I(n) and coin. */
typedef struct ft_rng ft_rng;

/* FT_ERR_RANGE for seed 0 (GSL would silently use 4357), FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_rng_new(uint32_t seed, ft_rng **out);
FT_EXPORT void ft_rng_free(ft_rng *rng);

/* The next raw 32-bit output. */
FT_EXPORT uint32_t ft_rng_raw(ft_rng *rng);
/* U() = raw / 2^32, in [0, 1). */
FT_EXPORT double ft_rng_uniform(ft_rng *rng);
/* I(n), 1 <= n <= 2^32 - 1: uniform in 0..n-1, consuming one raw output
 * or more (rejection).  n = 0: returns 0 and draws nothing. */
FT_EXPORT uint32_t ft_rng_index(ft_rng *rng, uint32_t n);
/* coin() = (U() < 0.5), i.e. raw < 2^31. */
FT_EXPORT int ft_rng_coin(ft_rng *rng);
/* The primitives as functions of one raw output: U(raw) = raw / 2^32; I(n):
 * *k = floor(raw / floor((2^32 - 1) / n)), accepted (returns 1) when
 * k < n; coin(raw) = (U(raw) < 0.5).  ft_rng_index_of with n = 0 (no
 * scale) returns 0 and leaves *k. */
FT_EXPORT double ft_rng_uniform_of(uint32_t raw);
FT_EXPORT int ft_rng_index_of(uint32_t raw, uint32_t n, uint32_t *k);
FT_EXPORT int ft_rng_coin_of(uint32_t raw);
/* Raw outputs consumed so far. */
FT_EXPORT uint64_t ft_rng_count(const ft_rng *rng);
/* Makes dst continue exactly as src would from here: the generator's
 * state, its count and its purpose (dst keeps its own observer).  A copy
 * of a few KiB, far cheaper than seeding: for streams set up once and
 * replayed many times (fuzzing), or saved and restored. */
FT_EXPORT void ft_rng_copy(ft_rng *dst, const ft_rng *src);

/* The whole state of a stream (R6), for checkpoints (FORMATS.md section
 * 11): MT19937's 624 words, the index of the next word to temper (624:
 * the next output twists first), and the raw outputs consumed so far.  A
 * plain struct. */
#define FT_RNG_WORDS 624
typedef struct ft_rng_state {
    uint32_t words[FT_RNG_WORDS];
    uint32_t index; /* 0 .. FT_RNG_WORDS (ft_rng_get_state: 1 .. FT_RNG_WORDS) */
    uint64_t count;
} ft_rng_state;
/* Copies rng's state into *out. */
FT_EXPORT void ft_rng_get_state(const ft_rng *rng, ft_rng_state *out);
/* Makes rng continue from *st (its observer and purpose kept): FT_OK, or
 * FT_ERR_RANGE (rng unchanged) for an index above FT_RNG_WORDS or a state
 * MT19937 is never in: every bit that decides the outputs to come 0 (the
 * top bit of words[0] and words[1..623], and for index 0 the rest of
 * words[0]: ft_rng_state_check), from which every output would be 0;
 * FT_ERR_ARG for NULL. */
FT_EXPORT ft_error ft_rng_set_state(ft_rng *rng, const ft_rng_state *st);

/* The part of a saved run state that a rule of FORMATS.md section 11
 * ("Validity") refuses: ft_rng_state_check, ft_sim_check_saved.  The
 * observables of last come in ft_obs_name's order: FT_SAVED_RHO + k. */
typedef enum ft_saved_part {
    FT_SAVED_NONE = 0,
    FT_SAVED_TAP, /* last->t */
    FT_SAVED_RHO,
    FT_SAVED_MU,
    FT_SAVED_R,
    FT_SAVED_PHI,
    FT_SAVED_N,
    FT_SAVED_MU_PILE,
    FT_SAVED_INDEX, /* the stream's index */
    FT_SAVED_COUNT, /* its raw outputs drawn */
    FT_SAVED_WORDS, /* its 624 words */
    FT_SAVED_BOX,   /* the configuration's box */
    FT_SAVED_CONFIG /* the configuration's grains (R1-R3, R9) */
} ft_saved_part;

/* Whether *st is a state the stream of seed `seed` can be in after a tap,
 * as ft_rng_get_state gives it (FORMATS.md section 11, rules 5-8): index
 * in [1, FT_RNG_WORDS] (R6's seeding leaves 624 and every output at least
 * 1); count and index agree (index = count mod 624, or 624 when that is
 * 0); with count 0, the words of R6's seeding of seed; and not every bit
 * that decides the outputs to come 0 (see rng.c).  FT_OK, or FT_ERR_RANGE
 * (the index) or FT_ERR_STATE (the others) with *part (may be NULL) the
 * field and diag's text (may be NULL; no place) a sentence naming it;
 * FT_ERR_ARG for NULL. */
FT_EXPORT ft_error ft_rng_state_check(const ft_rng_state *st, uint32_t seed, ft_saved_part *part,
                                      ft_diag *diag);

/* What a draw is for (spec/MODEL.md names each draw; draw logs print the
 * names). */
typedef enum ft_purpose {
    FT_PURPOSE_NONE = 0,
    FT_PURPOSE_RAIN_SITE,        /* R8: I(n) of the site */
    FT_PURPOSE_RAIN_ORIENTATION, /* R8: the orientation's coin */
    FT_PURPOSE_FALL,             /* R7: the coin of a choice */
    FT_PURPOSE_PICK,             /* R11(c): I(N) of the grain */
    FT_PURPOSE_U1,               /* R11(c): up or down */
    FT_PURPOSE_U2,               /* R11(c): left or right */
    FT_PURPOSE_U3                /* R11(c): turn or not */
} ft_purpose;
/* "rain-site", "rain-orientation", "fall", "pick", "u1", "u2", "u3"; ""
 * for FT_PURPOSE_NONE and values outside the enum. */
FT_EXPORT const char *ft_purpose_name(ft_purpose what);

/* How a raw output was consumed. */
typedef enum ft_primitive {
    FT_PRIMITIVE_RAW = 0,
    FT_PRIMITIVE_U,
    FT_PRIMITIVE_I,
    FT_PRIMITIVE_COIN
} ft_primitive;
/* "raw", "U", "I", "coin"; "?" outside the enum. */
FT_EXPORT const char *ft_primitive_name(ft_primitive p);

/* The purpose in force, set by the rules just before they draw. */
typedef struct ft_draw_purpose {
    ft_purpose what;
    uint64_t tap;  /* 0 during the initial packing */
    uint64_t step; /* rain: the drop; excitation: the step; relaxation: the sweep */
    int64_t grain; /* the grain concerned, or -1 */
    int frozen;    /* u1, u2, u3: the picked grain is frozen (draws unused) */
} ft_draw_purpose;

/* One raw output as an observer sees it. */
typedef struct ft_draw {
    uint64_t index; /* 0-based position in the stream */
    uint32_t raw;
    ft_primitive primitive;
    uint32_t n; /* FT_PRIMITIVE_I: its n; else 0 */
    ft_draw_purpose purpose;
} ft_draw;

/* An observer of every raw output, called after each with the primitive
 * that consumed it and the purpose in force (draw logs). */
typedef void (*ft_rng_observer)(void *ctx, const ft_draw *draw);
/* Installs fn (NULL: none) with its ctx. */
FT_EXPORT void ft_rng_set_observer(ft_rng *rng, ft_rng_observer fn, void *ctx);
/* Sets the purpose of the draws that follow; a few stores, nothing else. */
FT_EXPORT void ft_rng_set_purpose(ft_rng *rng, ft_purpose what, uint64_t tap, uint64_t step,
                                  int64_t grain, int frozen);
/* The purpose in force (valid while rng lives). */
FT_EXPORT const ft_draw_purpose *ft_rng_purpose(const ft_rng *rng);

/* --------------------------------------------------- deposition (R7-R8) */

/* The changes a rule makes to a configuration, as step hooks see them. */
typedef enum ft_step {
    FT_STEP_PLACE = 0, /* R8: a grain dropped on the top row */
    FT_STEP_FALL,      /* R7: one site down */
    FT_STEP_MOVE,      /* R11(c): a translation */
    FT_STEP_TURN,      /* R11(c): a turn */
    FT_STEP_SWEEP      /* R11(d): the end of a relaxation sweep (grain -1) */
} ft_step;
/* "place", "fall", "move", "turn", "sweep"; "?" outside the enum. */
FT_EXPORT const char *ft_step_name(ft_step what);

/* Called after every change (tests, fuzzers, draw logs): grain is the
 * grain's number, -1 for FT_STEP_SWEEP. */
typedef void (*ft_step_hook)(void *ctx, const ft_config *cfg, ft_step what, int64_t grain);

/* R7: lets grain number g fall until neither DL nor DR is admissible;
 * returns the moves made (0, drawing nothing, for g >= N).  hook may be
 * NULL. */
FT_EXPORT size_t ft_deposit_fall(ft_config *cfg, size_t g, ft_rng *rng, ft_step_hook hook,
                                 void *hook_ctx);
/* R8's two readings of when the rain stops: rain_stop = full (the default)
 * rains until the top row admits no grain; rain_stop = first_reject ends at
 * the first drop that is not admissible, after its two draws. */
typedef enum ft_rain_stop { FT_RAIN_FULL = 0, FT_RAIN_FIRST_REJECT } ft_rain_stop;
#define FT_RAIN_STOP_COUNT 2
/* "full", "first_reject"; "?" outside the enum. */
FT_EXPORT const char *ft_rain_stop_name(ft_rain_stop s);

/* R8: rain into cfg (normally empty) until the top row admits no grain or N
 * reaches max_grains (FT_NO_CAP: no cap).  Cannot fail on a configuration
 * of ft_config_new (FT_OK).  rain_stop = full. */
FT_EXPORT ft_error ft_deposit_rain(ft_config *cfg, uint64_t max_grains, ft_rng *rng,
                                   ft_step_hook hook, void *hook_ctx);
/* R8 with either reading of its stop (ft_deposit_rain is FT_RAIN_FULL);
 * FT_ERR_ARG for a stop outside the enum. */
FT_EXPORT ft_error ft_deposit_rain_until(ft_config *cfg, uint64_t max_grains, ft_rain_stop stop,
                                         ft_rng *rng, ft_step_hook hook, void *hook_ctx);

/* ---------------------------------------------------------- loads (R10) */

/* The totals of R10, in grain weights. */
typedef struct ft_totals {
    double F;        /* on the floor */
    double WL, WR;   /* on the left and right walls */
    double U;        /* unsupported */
    size_t n_frozen; /* grains with load >= w_c */
} ft_totals;

/* The loads of a configuration, by site index (ft_config_site_index); empty
 * sites hold 0 and are not frozen.  Caller-owned: ft_loads_init,
 * ft_loads_clear. */
typedef struct ft_loads {
    size_t n_sites;
    double *load;    /* n_sites entries */
    uint8_t *frozen; /* n_sites entries, 1 = frozen */
    ft_totals totals;
} ft_loads;

/* Prepares loads for cfg's box: FT_OK or FT_ERR_NOMEM (loads then cleared). */
FT_EXPORT ft_error ft_loads_init(ft_loads *loads, const ft_config *cfg);
FT_EXPORT void ft_loads_clear(ft_loads *loads);

/* R10: every load of cfg as it stands (relaxed or not) for w_c >= 0 (may be
 * +inf) and q in [0, 1], in binary64 in R10's evaluation order.
 * FT_ERR_STATE if loads was prepared for another box, FT_ERR_RANGE for w_c
 * or q outside their ranges (NaN included); loads unchanged on error. */
FT_EXPORT ft_error ft_loads_compute(const ft_config *cfg, double w_c, double q, ft_loads *loads);

/* R10's rigorous bound on |F + WL + WR + U - N| for n grains in binary64. */
FT_EXPORT double ft_loads_conservation_bound(size_t n);

/* R10: whether an obstacle of this kind takes a share of a grain that is
 * (frozen = 1) or is not frozen: grains and the floor always, walls only
 * for frozen grains. */
FT_EXPORT int ft_loads_effective(ft_obstacle_kind kind, int frozen);

/* R10's evaluation order, for computing the loads in another arithmetic:
 * the grains of cfg in the order R10 evaluates them, each with its site
 * index and its two obstacles (a: in its axis direction, DL for A, DR for
 * B; b: the other).  steps has room for N entries; returns N. */
typedef struct ft_loads_step {
    size_t site;
    ft_obstacle a, b;
} ft_loads_step;
FT_EXPORT size_t ft_loads_plan(const ft_config *cfg, ft_loads_step *steps);

/* ------------------------------------------------ precision modes (R15) */

/* The arithmetic of the loads: DOUBLE is R10's binary64, the model; the
 * others are variants for accuracy studies. */
typedef enum ft_precision {
    FT_PRECISION_DOUBLE = 0,
    FT_PRECISION_FLOAT,       /* binary32 */
    FT_PRECISION_LONG_DOUBLE, /* C's long double (x87 80-bit on x86-64) */
    FT_PRECISION_EXACT        /* exact dyadic rationals (frictris_exact) */
} ft_precision;
#define FT_PRECISION_COUNT 4
/* "double", "float", "long_double", "exact"; "?" outside the enum. */
FT_EXPORT const char *ft_precision_name(ft_precision p);

/* An arithmetic of R10 that the model does not have itself: the hook
 * through which frictris_exact's exact loads (exact.h, ft_exact_backend)
 * plug in.  work_new prepares scratch space for cfg's box (FT_ERR_NOMEM);
 * compute fills loads for cfg as ft_loads_compute does, its values rounded
 * to the nearest binary64; work_free releases the scratch space. */
typedef struct ft_loads_backend {
    const char *name;
    ft_error (*work_new)(const ft_config *cfg, void **work);
    void (*work_free)(void *work);
    void (*compute)(void *work, const ft_config *cfg, double w_c, double q, ft_loads *loads);
} ft_loads_backend;

/* R15: R10 in the arithmetic p, on the same geometry and in the same order:
 * q is converted to p's type (rounded to nearest; exactly for EXACT), each
 * load is compared with w_c exactly, and the results are rounded to the
 * nearest binary64.  DOUBLE gives ft_loads_compute's results; EXACT needs
 * exact (else FT_ERR_UNSUPPORTED).  FT_ERR_NOMEM (scratch space),
 * FT_ERR_STATE (loads prepared for another box), FT_ERR_RANGE (w_c, q as
 * ft_loads_compute), FT_ERR_ARG (p not an ft_precision). */
FT_EXPORT ft_error ft_loads_compute_in(const ft_config *cfg, double w_c, double q, ft_precision p,
                                       const ft_loads_backend *exact, ft_loads *loads);

/* R15, for measuring a mode against exact arithmetic (frictris_exact's
 * ft_exact_compare): R10 in p (DOUBLE, FLOAT or LONG_DOUBLE; else
 * FT_ERR_UNSUPPORTED) with the mode's values unrounded: values[s] for every
 * site s in site order, then F, WL, WR, U (site count + 4 entries), each
 * exactly as p computed it (a long double holds every binary32, binary64
 * and long double value); frozen[s] by site, *n_frozen their number.
 * FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_loads_compute_wide(const ft_config *cfg, double w_c, double q, ft_precision p,
                                         long double *values, uint8_t *frozen, size_t *n_frozen);

/* ------------------------------------------------------- taps (R11) */

/* R11(c)'s decisions from the uniforms: the target's direction (dx, dy)
 * from u1 (up if u1 < p_up) and u2 (left if u2 < 0.5); and whether a grain
 * with free_neighbours free neighbour positions (UL, UR, DL, DR: empty
 * sites or outside the box) turns for u3 (at least 3 free and u3 < 0.5;
 * R4 must admit the turn too). */
FT_EXPORT void ft_excitation_target(double u1, double u2, double p_up, int32_t *dx, int32_t *dy);
FT_EXPORT int ft_excitation_turns(int free_neighbours, double u3);

/* -------------------------------------------------------- parameters */

typedef enum ft_init { FT_INIT_RAIN = 0, FT_INIT_GROUND, FT_INIT_MAP } ft_init;
#define FT_INIT_COUNT 3
/* "rain", "ground", "map"; "?" outside the enum. */
FT_EXPORT const char *ft_init_name(ft_init init);

typedef enum ft_schedule { FT_SCHEDULE_TAP = 0, FT_SCHEDULE_MOVE } ft_schedule;
#define FT_SCHEDULE_COUNT 2
/* "tap", "move"; "?" outside the enum. */
FT_EXPORT const char *ft_schedule_name(ft_schedule s);

/* Which code computes the model (R14): the reference path, as the spec
 * reads, or the fast engine; their results are byte-identical. */
typedef enum ft_engine { FT_ENGINE_REF = 0, FT_ENGINE_FAST } ft_engine;
#define FT_ENGINE_COUNT 2
/* "ref", "fast"; "?" outside the enum. */
FT_EXPORT const char *ft_engine_name(ft_engine e);

/* The observables a trace records (R12); t is always recorded.  FT_REC_ALL
 * is the default record list, every observable but mu_pile, which is
 * recorded only when a scene lists it; FT_REC_KNOWN is every observable. */
enum {
    FT_REC_RHO = 1u << 0,
    FT_REC_MU = 1u << 1,
    FT_REC_R = 1u << 2,
    FT_REC_PHI = 1u << 3,
    FT_REC_N = 1u << 4,
    FT_REC_MU_PILE = 1u << 5,
    FT_REC_ALL = FT_REC_RHO | FT_REC_MU | FT_REC_R | FT_REC_PHI | FT_REC_N,
    FT_REC_KNOWN = FT_REC_ALL | FT_REC_MU_PILE
};

#define FT_OBS_COUNT 6
/* The name of observable k, whose bit is 1u << k: "rho", "mu", "R", "phi",
 * "N", "mu_pile" (the trace's columns, FORMATS.md section 3); NULL for
 * k >= 6. */
FT_EXPORT const char *ft_obs_name(size_t k);

#define FT_NO_CAP UINT64_MAX /* max_grains: no cap */
#define FT_MAX_TAPS 1000000000000ull

/* A run's parameters (spec/MODEL.md, "Initial packing and run"); a plain
 * struct, nothing to release.  With init = FT_INIT_MAP the configuration
 * is given to ft_sim_new and defines the box. */
typedef struct ft_params {
    int32_t width, height; /* L, H */
    double w_c;            /* >= 0, may be +inf */
    double p_up, q;        /* in [0, 1] */
    uint32_t seed;         /* in [1, 2^32 - 1] */
    uint64_t taps;         /* in [0, FT_MAX_TAPS] */
    ft_init init;
    uint64_t max_grains; /* FT_NO_CAP or a count <= FT_MAX_SITES (rain only) */
    ft_schedule schedule;
    unsigned record; /* FT_REC_* bits */
    ft_engine engine;
    ft_precision precision; /* anything but DOUBLE needs engine = ref */
    ft_rain_stop rain_stop; /* R8's stop (init = rain only) */
} ft_params;

/* The defaults of spec/MODEL.md: L = H = 40, w_c = 12, p_up = q = 0.5,
 * seed = 1, taps = 1000, init = rain, no cap, schedule = tap, every
 * observable, engine = ref, precision = double, rain_stop = full. */
FT_EXPORT void ft_params_init(ft_params *p);

/* Checks every parameter's range, the box against the caps and that a
 * precision other than double has engine = ref: FT_OK, or FT_ERR_RANGE,
 * FT_ERR_SIZE with diag's text saying which (no place: diag's file is ""). */
FT_EXPORT ft_error ft_params_check(const ft_params *p, ft_diag *diag);

/* 1 if every parameter is the same (doubles compared bitwise). */
FT_EXPORT int ft_params_equal(const ft_params *a, const ft_params *b);

/* ------------------------------------------------ observables (R12) */

/* R12: the rows of the bottom region of a box of height H,
 * max(1, floor(H / 4)). */
FT_EXPORT int32_t ft_obs_region_rows(int32_t height);
/* R12: rho, the grains in the bottom region over its sites. */
FT_EXPORT double ft_config_bottom_density(const ft_config *cfg);

/* One observation of R12. */
typedef struct ft_obs {
    uint64_t t;
    double rho, mu, R, phi;
    size_t N;
    double mu_pile; /* R12: the whole pile's mobility (0 unless recorded) */
} ft_obs;

/* ---------------------------------------------------- runs (R11-R14) */

/* A running simulation: the configuration, the stream, the loads, computed
 * by the engine the parameters name. */
typedef struct ft_sim ft_sim;

/* Observers installed from the start of a run, so that they see the initial
 * packing's draws and steps too, and the exact arithmetic.  A zeroed
 * struct (or NULL) means none. */
typedef struct ft_sim_options {
    ft_step_hook hook; /* after every placement, fall, move, turn, sweep */
    void *hook_ctx;
    ft_rng_observer observer; /* after every raw output of the stream */
    void *observer_ctx;
    const ft_loads_backend *exact; /* precision = exact: ft_exact_backend() */
} ft_sim_options;

/* Builds the initial packing of p (rain, ground, or initial relaxed by
 * R11(d)) and records its observables (t = 0).  initial: the configuration
 * for init = map (copied; its box replaces p's width and height; NULL
 * otherwise).  options may be NULL.  Errors: FT_ERR_RANGE or FT_ERR_SIZE
 * for parameters ft_params_check refuses; FT_ERR_ARG for init = map
 * without a configuration; ft_config_check's error for a configuration
 * that breaks R1-R3 (FT_ERR_EXCLUSION, ...); FT_ERR_UNSUPPORTED for a hook or an observer
 * with engine = fast (it shows no steps) or precision = exact without
 * options->exact; FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_sim_new(const ft_params *p, const ft_config *initial,
                              const ft_sim_options *options, ft_sim **out);
FT_EXPORT void ft_sim_free(ft_sim *sim);

/* Whether a saved state can be continued (FORMATS.md section 11,
 * "Validity", rules 1-9): p the run's parameters (ft_params_check's
 * errors first), cfg its configuration after tap last->t, rng the stream
 * then, last the observation recorded for it, as ft_sim_resume takes
 * them.  The rules: last->t <= p->taps; cfg in p's box (unless p->init is
 * map), a configuration of R1-R3 with every grain stable (R9); last's
 * observables in [0, 1] (+0 for zero), N cfg's grains and rho cfg's bit
 * for bit, mu 0 at tap 0, with N = 0, with w_c <= 1 and when not
 * recorded, else a fraction k / m with m at most N and the bottom
 * region's sites; R and phi 0 when no loads are computed (N = 0, or
 * neither recorded), phi a fraction of N; mu_pile 0 where mu must be
 * (recorded or not), else a fraction of N, and when recorded at least
 * mu's grains; rng one ft_rng_state_check accepts for p->seed, with at
 * least 4 N last->t raw outputs drawn (and 2 N more for init = rain).
 * What it does not judge: R and phi against cfg's loads, which
 * ft_sim_resume computes.  FT_OK, or the first rule broken: FT_ERR_RANGE
 * (a value out of its range: an observable, the index), FT_ERR_STATE
 * (values that disagree), ft_config_check's error, with *part (may be
 * NULL) the part at fault and diag's text (may be NULL; no place) one
 * sentence that names it; FT_ERR_ARG for NULL. */
FT_EXPORT ft_error ft_sim_check_saved(const ft_params *p, const ft_config *cfg,
                                      const ft_rng_state *rng, const ft_obs *last,
                                      ft_saved_part *part, ft_diag *diag);

/* A run continued from a saved state (checkpoints, FORMATS.md section 11):
 * p the run's parameters as for ft_sim_new, cfg its configuration after
 * tap last->t (copied; a relaxed state the model allows, in p's box, or
 * for init = map in any box, which becomes the run's), rng the stream's
 * state after that tap, last the observation recorded for it.  No initial
 * packing is made: the next ft_sim_tap is tap last->t + 1, and it draws
 * and computes exactly what it would have in the run that saved the state,
 * with either engine (R14: the engine is not part of the result).  The
 * state is checked first by ft_sim_check_saved, whose error it returns
 * (call it for the reason); then R and phi, when loads are computed, are
 * computed again and must be last's bit for bit (mu and mu_pile are
 * last's): a saved state that does not describe itself is refused.
 * Errors: ft_sim_check_saved's; ft_sim_new's for options; FT_ERR_STATE
 * for R or phi that are not cfg's loads'; FT_ERR_ARG for NULL. */
FT_EXPORT ft_error ft_sim_resume(const ft_params *p, const ft_config *cfg, const ft_rng_state *rng,
                                 const ft_obs *last, const ft_sim_options *options, ft_sim **out);

/* Replaces the step hook (fn may be NULL) from now on: FT_OK, or
 * FT_ERR_UNSUPPORTED with engine = fast (unless fn is NULL). */
FT_EXPORT ft_error ft_sim_set_hook(ft_sim *sim, ft_step_hook fn, void *ctx);

/* R11: one tap, then the observables of R12 for it.  Cannot fail. */
FT_EXPORT void ft_sim_tap(ft_sim *sim);

/* The observables of the last tap (t = 0 after ft_sim_new); valid until the
 * next tap. */
FT_EXPORT const ft_obs *ft_sim_observe(const ft_sim *sim);

/* The run's parameters, with the box of an initial map. */
FT_EXPORT const ft_params *ft_sim_params(const ft_sim *sim);

/* The configuration as it stands, grains numbered in site order after a
 * tap.  The pointer stays the same for the life of sim; with engine = fast
 * the engine's grid is copied into it by this call. */
FT_EXPORT const ft_config *ft_sim_config(ft_sim *sim);

/* The run's stream (R6), shared by both engines. */
FT_EXPORT ft_rng *ft_sim_rng(ft_sim *sim);

/* The loads of the configuration as it stands, for p's w_c and q (computed
 * now if the run did not need them). */
FT_EXPORT const ft_loads *ft_sim_loads(ft_sim *sim);

/* The R10 passes made so far (R13: 0 for w_c = inf when neither R nor phi
 * is recorded). */
FT_EXPORT uint64_t ft_sim_load_passes(const ft_sim *sim);

/* The loads of cfg as it stands (not relaxed) for p's w_c and q, computed
 * by p's engine in p's precision (options->exact for exact; options may be
 * NULL): the same bits whatever the engine.  loads must be prepared for
 * cfg's box.  Errors as ft_loads_compute_in (FT_ERR_ARG also for an
 * engine that is not an ft_engine), and FT_ERR_UNSUPPORTED as
 * ft_sim_new. */
FT_EXPORT ft_error ft_sim_loads_of(const ft_params *p, const ft_sim_options *options,
                                   const ft_config *cfg, ft_loads *loads);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_MODEL_H */
