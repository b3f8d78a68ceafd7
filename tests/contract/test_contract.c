/* test_contract.c - the libraries' argument contract (common.h,
 * "Arguments"), for every function the installed headers export.
 *
 * Built against the installed headers alone (src/include and the generated
 * version.h, no private header).  tests/contract/gen_contract.py reads the
 * headers at build time and generates, for every pointer argument that the
 * contract does not allow to be NULL, a call with NULL there (contract_gen.c):
 * a function returning an ft_error must return FT_ERR_ARG and leave a new
 * handle's pointer NULL; any other returns its documented result for NULL
 * (NULL_RESULT below; else 0, a null pointer or a zeroed struct); a void
 * function returns.  The other arguments are fixtures (FX_... below): zeroed
 * scratch memory, which a function must not read once it has seen the NULL.
 * The build fails if an exported function has no case at all, generated or
 * written here (CASE...).
 *
 * The cases written here: zero sizes, enums and indices out of range,
 * objects freed and initialised again or only initialised, and the results
 * documented for them.  Each group is a Check test (forked: a crash is a
 * failure naming the case). */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include <frictris/frictris.h>

#include <check.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------- the contract's tables */

/* Arguments that may be NULL, as the headers say (a diag and a ctx always
 * may); gen_contract.py reads these lines. */
#define NULL_OK(...)
NULL_OK(ft_fit_line, sigma)
NULL_OK(ft_fit_inverse_log, sigma)
NULL_OK(ft_fit_stretched_exp, sigma)
NULL_OK(ft_fit_tanh, sigma)
NULL_OK(ft_fit_janssen, sigma)
NULL_OK(ft_fit_mobility, sigma)
NULL_OK(ft_fit_mobility_free, sigma)
NULL_OK(ft_fit_walls, R_err)
NULL_OK(ft_fit_print, label)
NULL_OK(ft_diag_set, file)
NULL_OK(ft_number_real_prefix, nonzero)
NULL_OK(ft_text_quote, out)
NULL_OK(ft_text_unquote, stop, why)
NULL_OK(ft_number_uint, stop)
NULL_OK(ft_number_real, stop)
NULL_OK(ft_conform_scene_write, comment)
NULL_OK(ft_verify_map, rule)
NULL_OK(ft_verdict_print, what)
NULL_OK(ft_exact_set_out_of_memory, handler)
NULL_OK(ft_exact_compare, out)
NULL_OK(ft_scene_set_map, path)
NULL_OK(ft_scene_parse, file, base_dir, keys)
NULL_OK(ft_scene_set, origin, key)
NULL_OK(ft_map_parse, file)
NULL_OK(ft_trace_parse, file)
NULL_OK(ft_trace_reader_new, file)
NULL_OK(ft_loads_dump_parse, file)
NULL_OK(ft_sweep_parse, file, base_dir)
NULL_OK(ft_sweep_index_parse, file)
NULL_OK(ft_manifest_parse, file)
NULL_OK(ft_checkpoint_parse, file)
NULL_OK(ft_sweep_path_place, line, col)
NULL_OK(ft_sweep_place, line, col)
NULL_OK(ft_manifest_write_head, map_text)
NULL_OK(ft_checksum, data)
NULL_OK(ft_number_strtod, end)
NULL_OK(ft_rng_state_check, part)
NULL_OK(ft_sim_check_saved, part)
NULL_OK(ft_config_check_box, sites)
NULL_OK(ft_config_check, why)
NULL_OK(ft_config_check_exclusion, x, y)
NULL_OK(ft_rng_set_observer, fn)
NULL_OK(ft_deposit_fall, hook)
NULL_OK(ft_deposit_rain, hook)
NULL_OK(ft_deposit_rain_until, hook)
NULL_OK(ft_loads_compute_in, exact)
NULL_OK(ft_sim_new, initial, options)
NULL_OK(ft_sim_resume, options)
NULL_OK(ft_sim_set_hook, fn)
NULL_OK(ft_sim_loads_of, options)
NULL_OK(ft_plan_bias_at, bias)
NULL_OK(ft_plan_solve, lo, hi)
NULL_OK(ft_plan_solve_bias, lo, hi)
NULL_OK(ft_plan_fit, rows)
NULL_OK(ft_sweep_analysis_run, load)
NULL_OK(ft_sweep_analysis_mobility_study, load)
NULL_OK(ft_conform_first_draw, buf)

/* What a function that returns no ft_error gives for a NULL object, where
 * it is not 0 (the headers state each). */
#define NULL_RESULT(fn, value)
NULL_RESULT(ft_config_cell, FT_CELL_NOT_SITE)
NULL_RESULT(ft_config_grain_at, -1)
NULL_RESULT(ft_config_site_index, SIZE_MAX)
NULL_RESULT(ft_scene_key_find, -1)
NULL_RESULT(ft_sweep_index_find, -1)
NULL_RESULT(ft_number_uint, FT_NUMBER_NONE)
NULL_RESULT(ft_number_real, FT_NUMBER_NONE)
NULL_RESULT(ft_text_unquote, -1)
NULL_RESULT(ft_area_of_verdict, FT_AREA_COUNT)
NULL_RESULT(ft_verdict_tap, UINT64_MAX)
NULL_RESULT(ft_conform_first_draw, UINT64_MAX)
NULL_RESULT(ft_config_bottom_density, NAN)
NULL_RESULT(ft_fit_inverse_log_at, NAN)
NULL_RESULT(ft_fit_stretched_exp_at, NAN)
NULL_RESULT(ft_fit_tanh_at, NAN)
NULL_RESULT(ft_fit_mobility_at, NAN)
NULL_RESULT(ft_sweep_analysis_point_x, NAN)
NULL_RESULT(ft_conform_shrink, -1)
NULL_RESULT(ft_text_word_end, 0)
NULL_RESULT(ft_snprintf, -1)
NULL_RESULT(ft_fprintf, -1)

/* ------------------------------------------------------------ fixtures */

typedef struct fx {
    void *handle_out; /* what a T ** argument points to */
} fx;

/* Zeroed scratch memory, room for any struct or array a call is given:
 * a function that has seen its NULL must not read it. */
static union {
    long double ld[8192];
    double d[8192];
    void *p[8192];
    uint64_t u[8192];
} scratch;
static char sentinel;
static FILE *sink;

/* NULL that no compiler sees (no "null argument" warnings). */
static void *volatile fx_null;
#define FX_NULL fx_null

#define FX_S ((void *)&scratch)
#define FX_OUT ((void *)&f->handle_out)

static void hook(void *ctx, const ft_config *cfg, ft_step what, int64_t grain)
{
    (void)ctx, (void)cfg, (void)what, (void)grain;
}
static void observer(void *ctx, const ft_draw *draw) { (void)ctx, (void)draw; }
static ft_error statistic(void *ctx, const size_t *pick, size_t n, double *value)
{
    (void)ctx, (void)pick, (void)n;
    *value = 0;
    return FT_OK;
}
static ft_error loader(void *ctx, size_t folder, const char *trace, ft_trace *tr, ft_diag *diag)
{
    (void)ctx, (void)folder, (void)trace, (void)tr, (void)diag;
    return FT_ERR_IO;
}

/* scalars: in range, so that only the NULL is wrong */
#define FX_size_t ((size_t)1)
#define FX_int 0
#define FX_unsigned FT_REC_ALL
#define FX_unsigned_long 1ul
#define FX_uint32_t ((uint32_t)1)
#define FX_uint64_t ((uint64_t)1)
#define FX_int32_t ((int32_t)0)
#define FX_int64_t ((int64_t)0)
#define FX_double 0.5
#define FX_ft_error FT_OK
#define FX_ft_orient FT_A
#define FX_ft_dir FT_DL
#define FX_ft_purpose FT_PURPOSE_FALL
#define FX_ft_precision FT_PRECISION_DOUBLE
#define FX_ft_rain_stop FT_RAIN_FULL
#define FX_ft_plan_noise FT_PLAN_LOGNORMAL
#define FX_ft_manifest_file ((ft_manifest_file){0, 0})
#define FX_ft_step_hook hook
#define FX_ft_rng_observer observer
#define FX_ft_bootstrap_statistic statistic
#define FX_ft_trace_loader loader
/* pointers: scratch, and new handles into f->handle_out */
#define FX_char_p1 FX_S
#define FX_char_p2 FX_S
#define FX_void_p1 FX_S
#define FX_double_p1 FX_S
#define FX_long_double_p1 FX_S
#define FX_size_t_p1 FX_S
#define FX_bool_p1 FX_S
#define FX_int32_t_p1 FX_S
#define FX_uint8_t_p1 FX_S
#define FX_uint32_t_p1 FX_S
#define FX_uint64_t_p1 FX_S
#define FX_unsigned_p1 FX_S
#define FX_FILE_p1 sink
#define FX_ft_diag_p1 FX_S
#define FX_ft_text_line_p1 FX_S
#define FX_ft_text_kv_p1 FX_S
#define FX_ft_config_p1 FX_S
#define FX_ft_rng_p1 FX_S
#define FX_ft_rng_state_p1 FX_S
#define FX_ft_saved_part_p1 FX_S
#define FX_ft_sim_p1 FX_S
#define FX_ft_params_p1 FX_S
#define FX_ft_sim_options_p1 FX_S
#define FX_ft_obs_p1 FX_S
#define FX_ft_loads_p1 FX_S
#define FX_ft_loads_step_p1 FX_S
#define FX_ft_loads_backend_p1 FX_S
#define FX_ft_scene_p1 FX_S
#define FX_ft_scene_keys_p1 FX_S
#define FX_ft_trace_p1 FX_S
#define FX_ft_trace_reader_p1 FX_S
#define FX_ft_loads_dump_p1 FX_S
#define FX_ft_drawlog_p1 FX_S
#define FX_ft_sweep_p1 FX_S
#define FX_ft_sweep_index_p1 FX_S
#define FX_ft_sweep_index_p2 FX_S
#define FX_ft_manifest_p1 FX_S
#define FX_ft_manifest_run_p1 FX_S
#define FX_ft_checkpoint_p1 FX_S
#define FX_ft_fit_result_p1 FX_S
#define FX_ft_point_analysis_p1 FX_S
#define FX_ft_bootstrap_summary_p1 FX_S
#define FX_ft_mobility_choice_p1 FX_S
#define FX_ft_mobility_choice_p2 FX_S
#define FX_ft_mobility_estimate_p1 FX_S
#define FX_ft_sweep_analysis_p1 FX_S
#define FX_ft_plan_row_p1 FX_S
#define FX_ft_plan_law_p1 FX_S
#define FX_ft_plan_p1 FX_S
#define FX_ft_verify_file_p1 FX_S
#define FX_ft_verdict_p1 FX_S
#define FX_ft_conform_scene_p1 FX_S
#define FX_ft_exact_error_p1 FX_S
#define FX_ft_render_options_p1 FX_S
#define FX_ft_render_view_p1 FX_S
#define FX_ft_config_p2 FX_OUT
#define FX_ft_rng_p2 FX_OUT
#define FX_ft_sim_p2 FX_OUT
#define FX_ft_trace_reader_p2 FX_OUT
#define FX_ft_drawlog_p2 FX_OUT
#define FX_ft_sweep_p2 FX_OUT
#define FX_ft_manifest_p2 FX_OUT
#define FX_ft_sweep_analysis_p2 FX_OUT
#define FX_uint8_t_p2 FX_OUT
/* per argument, where the type's fixture does not fit */
#define FXN_ft_sweep_index_parse_out FX_OUT
#define FXN_ft_render_ramp_rgb FX_S

/* ------------------------------------------------------------ checking */

#define EXPECT_ARG(call) ck_assert_int_eq((call), FT_ERR_ARG)
#define EXPECT_INT(call, want) ck_assert_msg((long long)(call) == (long long)(want), "%s", #call)
#define EXPECT_PTR(call, want) ck_assert_ptr_eq((const void *)(call), (const void *)(want))
#define EXPECT_REAL(call, want) ck_assert_msg(same_real((call), (want)), "%s", #call)
#define EXPECT_BYTES(a, b, n) ck_assert_msg(memcmp((a), (b), (n)) == 0, "result")

static int same_real(double a, double b) { return (isnan(a) && isnan(b)) || a == b; }

typedef struct gen_case {
    const char *function, *argument;
    void (*run)(fx *f);
} gen_case;

/* The va_list functions, called through variadic fronts (a va_list can be
 * made only there): CASE_VA(fn, args, want) calls via_fn(args). */
static int put_none(void *ctx, const char *text, size_t len)
{
    (void)ctx, (void)text, (void)len;
    return 0;
}
static int via_ft_format_to(bool put, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = ft_format_to(put ? put_none : NULL, NULL, fmt, ap);
    va_end(ap);
    return n;
}
static int via_ft_vsnprintf(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = ft_vsnprintf(buf, size, fmt, ap);
    va_end(ap);
    return n;
}
static int via_ft_vfprintf(FILE *out, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = ft_vfprintf(out, fmt, ap);
    va_end(ap);
    return n;
}
#define CASE_VA(fn, args, want) ck_assert_int_eq(via_##fn args, want)

#include "contract_gen.c"

START_TEST(generated_null_arguments)
{
    const gen_case *c = &gen_cases[_i];
    fx f = {&sentinel};
    memset(&scratch, 0, sizeof scratch);
    c->run(&f);
    /* a new handle's pointer is NULL on failure, or untouched for a NULL
     * out argument */
    ck_assert_msg(f.handle_out == NULL || f.handle_out == &sentinel, "%s(%s = NULL): *out not NULL",
                  c->function, c->argument);
}
END_TEST

/* ------------------------------------------------- the cases by hand */

/* CASE(fn, (args), want): fn(args) returns the ft_error want; CASE_INT,
 * CASE_STR, CASE_PTR, CASE_REAL likewise; CASE_VOID(fn, (args)) returns. */
#define CASE(fn, args, want) check_error(fn args, want, #fn #args)
static void check_error(ft_error got, ft_error want, const char *call)
{
    ck_assert_msg(got == want, "%s: %s, not %s", call, ft_error_message(got),
                  ft_error_message(want));
}
#define CASE_INT(fn, args, want)                                                                   \
    ck_assert_msg((long long)(fn args) == (long long)(want), "%s%s", #fn, #args)
#define CASE_STR(fn, args, want) ck_assert_str_eq(fn args, want)
#define CASE_PTR(fn, args, want) ck_assert_ptr_eq((const void *)(fn args), (const void *)(want))
#define CASE_REAL(fn, args, want) ck_assert_msg(same_real(fn args, want), "%s%s", #fn, #args)
#define CASE_VOID(fn, args) fn args

static ft_config *box(int32_t w, int32_t h)
{
    ft_config *c = NULL;
    ck_assert_int_eq(ft_config_new(w, h, &c), FT_OK);
    return c;
}

static ft_sim *small_sim(void)
{
    ft_params p;
    ft_params_init(&p);
    p.width = 6, p.height = 6, p.taps = 3;
    ft_sim *s = NULL;
    ck_assert_int_eq(ft_sim_new(&p, NULL, NULL, &s), FT_OK);
    return s;
}

/* the known bugs of issue 22, one test each */
START_TEST(bug_index_of_n_0)
{
    uint32_t k = 77;
    CASE_INT(ft_rng_index_of, (5, 0, &k), 0); /* was SIGFPE */
    ck_assert_uint_eq(k, 77);
    ft_rng *r = NULL;
    ck_assert_int_eq(ft_rng_new(1, &r), FT_OK);
    CASE_INT(ft_rng_index, (r, 0), 0); /* n = 0: no draw */
    CASE_INT(ft_rng_count, (r), 0);
    ft_rng_free(r);
}
END_TEST

START_TEST(bug_checkpoint_write_init_only)
{
    ft_checkpoint c; /* only initialised: no scene, no configuration */
    ft_checkpoint_init(&c);
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    CASE(ft_checkpoint_write, (&c, m), FT_ERR_ARG);
    fflush(m);
    ck_assert_uint_eq(len, 0); /* nothing written */
    fclose(m);
    free(buf);
    ft_checkpoint_clear(&c);
}
END_TEST

START_TEST(bug_sim_new_null)
{
    ft_sim *s = (ft_sim *)&sentinel;
    CASE(ft_sim_new, (NULL, NULL, NULL, &s), FT_ERR_ARG);
    ck_assert_ptr_null(s);
}
END_TEST

START_TEST(bug_place_orientation)
{
    ft_config *cfg = box(4, 4);
    CASE(ft_config_place, (cfg, 0, 0, (ft_orient)7), FT_ERR_ARG);
    CASE(ft_config_place_unchecked, (cfg, 0, 0, (ft_orient)7), FT_ERR_ARG);
    CASE(ft_config_place, (cfg, 0, 0, (ft_orient)-1), FT_ERR_ARG);
    CASE_INT(ft_config_grain_count, (cfg), 0);
    CASE_INT(ft_config_admissible, (cfg, 0, 0, (ft_orient)7, -1), 0);
    const char *why = NULL;
    CASE(ft_config_check, (cfg, &why), FT_OK);
    /* a failing check always says why */
    CASE(ft_config_place_unchecked, (cfg, 0, 0, FT_A), FT_OK);
    CASE(ft_config_place_unchecked, (cfg, 1, 1, FT_A), FT_OK);
    CASE(ft_config_check, (cfg, &why), FT_ERR_EXCLUSION);
    ck_assert_ptr_nonnull(why);
    ft_config_free(cfg);
}
END_TEST

/* enums outside their values */
START_TEST(enums_out_of_range)
{
    CASE_STR(ft_purpose_name, ((ft_purpose)99), "");
    CASE_STR(ft_primitive_name, ((ft_primitive)99), "?");
    CASE_STR(ft_step_name, ((ft_step)99), "?");
    CASE_STR(ft_rain_stop_name, ((ft_rain_stop)99), "?");
    CASE_STR(ft_precision_name, ((ft_precision)99), "?");
    CASE_STR(ft_init_name, ((ft_init)99), "?");
    CASE_STR(ft_schedule_name, ((ft_schedule)99), "?");
    CASE_STR(ft_engine_name, ((ft_engine)99), "?");
    CASE_STR(ft_error_message, ((ft_error)99), "unknown error");
    CASE_STR(ft_error_message, ((ft_error)-1), "unknown error");
    CASE_STR(ft_number_verdict_text, ((ft_number_verdict)99), "not a number");
    CASE_STR(ft_render_view_name, ((ft_render_view)99), "?");
    CASE_STR(ft_area_name, ((ft_area)99), "?");
    CASE_STR(ft_area_name, (FT_AREA_COUNT), "?");
    CASE_STR(ft_rho_inf_rule_name, (99), "unresolved");
    CASE_STR(ft_rho_inf_rule_name, (-1), "unresolved");
    CASE_INT(ft_loads_effective, ((ft_obstacle_kind)99, 1), 0);

    ft_config *cfg = NULL;
    ck_assert_int_eq(ft_config_new_ground(4, 2, &cfg), FT_OK);
    ft_obstacle o = ft_config_obstacle(cfg, 0, 0, (ft_dir)9);
    ck_assert_int_eq(o.kind, FT_OBS_NONE);
    CASE_INT(ft_config_obstacle, (cfg, 0, 0, FT_UL).kind, FT_OBS_NONE); /* DL and DR only */
    ft_rng *r = NULL;
    ck_assert_int_eq(ft_rng_new(1, &r), FT_OK);
    ft_config *empty = box(4, 4);
    CASE(ft_deposit_rain_until, (empty, FT_NO_CAP, (ft_rain_stop)9, r, NULL, NULL), FT_ERR_ARG);
    CASE_INT(ft_config_grain_count, (empty), 0);
    CASE_INT(ft_rng_count, (r), 0);
    CASE_VOID(ft_rng_set_purpose, (r, (ft_purpose)99, 0, 0, -1, 0));
    ck_assert_str_eq(ft_purpose_name(ft_rng_purpose(r)->what), ""); /* stored, named "" */

    ft_loads loads;
    ck_assert_int_eq(ft_loads_init(&loads, cfg), FT_OK);
    CASE(ft_loads_compute_in, (cfg, 1, 0.5, (ft_precision)9, NULL, &loads), FT_ERR_ARG);
    long double wide[64];
    uint8_t frozen[64];
    size_t nf;
    CASE(ft_loads_compute_wide, (cfg, 1, 0.5, (ft_precision)9, wide, frozen, &nf),
         FT_ERR_UNSUPPORTED);
    ft_params p;
    ft_params_init(&p);
    p.engine = (ft_engine)9;
    CASE(ft_sim_loads_of, (&p, NULL, cfg, &loads), FT_ERR_ARG);
    ft_params_init(&p);
    p.init = (ft_init)9;
    ft_sim *s = NULL;
    CASE(ft_sim_new, (&p, NULL, NULL, &s), FT_ERR_RANGE);
    ft_params_init(&p);
    p.schedule = (ft_schedule)9;
    CASE(ft_params_check, (&p, NULL), FT_ERR_RANGE);
    ft_params_init(&p);
    p.rain_stop = (ft_rain_stop)9;
    CASE(ft_params_check, (&p, NULL), FT_ERR_RANGE);
    ft_loads_clear(&loads);

    ft_render_options opt;
    ft_render_options_init(&opt);
    opt.view = (ft_render_view)9;
    uint32_t w = 1, h = 1;
    CASE(ft_render_size, (cfg, &opt, &w, &h), FT_ERR_RANGE);
    uint8_t *px = (uint8_t *)&sentinel;
    CASE(ft_render_rgb, (cfg, &opt, &px, &w, &h), FT_ERR_RANGE);
    ck_assert_ptr_null(px);
    ft_render_view v = FT_VIEW_LOADS;
    CASE(ft_render_view_parse, ("nothing", &v), FT_ERR_RANGE);
    ck_assert_int_eq(v, FT_VIEW_LOADS);

    ft_plan_law law;
    ft_plan_row row = {0};
    CASE(ft_plan_fit, (&row, 0, 0, (ft_plan_noise)9, &law), FT_ERR_ARG);

    /* record bits that name no observable are ignored (io.h) */
    char line[FT_TRACE_LINE_MAX];
    CASE_INT(ft_trace_format_header, (FT_REC_RHO | 1u << 20, line), strlen("t,rho\n"));
    CASE_STR(ft_drawlog_turn_outcome, (7), "turn if 3 free and admissible");
    ft_rng_free(r);
    ft_config_free(empty);
    ft_config_free(cfg);
}
END_TEST

/* indices and positions outside their objects */
START_TEST(indices_out_of_range)
{
    ft_config *cfg = NULL;
    ck_assert_int_eq(ft_config_new_ground(4, 2, &cfg), FT_OK);
    size_t n = ft_config_grain_count(cfg);
    ft_grain g = ft_config_grain(cfg, n);
    ck_assert(g.x == 0 && g.y == 0 && g.o == FT_A);
    g = ft_config_grain(cfg, SIZE_MAX);
    ck_assert(g.x == 0 && g.y == 0 && g.o == FT_A);
    CASE_INT(ft_config_site_index, (cfg, 1, 0), SIZE_MAX); /* not a site */
    CASE_INT(ft_config_site_index, (cfg, -2, 0), SIZE_MAX);
    CASE_INT(ft_config_site_index, (cfg, 0, 2), SIZE_MAX);
    CASE_INT(ft_config_row_sites, (cfg, -1), 0);
    CASE_INT(ft_config_row_sites, (cfg, 2), 0);
    CASE_INT(ft_config_is_site, (cfg, INT32_MIN, INT32_MAX), 0);
    CASE_INT(ft_config_cell, (cfg, INT32_MAX, 0), FT_CELL_NOT_SITE);
    CASE_INT(ft_config_grain_at, (cfg, -1, -1), -1);
    CASE_INT(ft_config_admissible, (cfg, 99, 99, FT_A, -1), 0);
    CASE_INT(ft_config_stable, (cfg, 1, 0), 0); /* no grain there */
    ft_obstacle o = ft_config_obstacle(cfg, 99, 99, FT_DL);
    ck_assert_int_eq(o.kind, FT_OBS_NONE);
    CASE(ft_config_place, (cfg, 99, 0, FT_A), FT_ERR_NOT_SITE);
    char row[16];
    CASE_INT(ft_map_row, (cfg, 7, row), 0);
    ck_assert_str_eq(row, "");
    CASE_INT(ft_map_row, (cfg, -1, row), 0);
    ft_rng *r = NULL;
    ck_assert_int_eq(ft_rng_new(1, &r), FT_OK);
    CASE_INT(ft_deposit_fall, (cfg, n, r, NULL, NULL), 0);
    CASE_INT(ft_rng_count, (r), 0);
    ft_rng_state st;
    ft_rng_get_state(r, &st);
    st.index = FT_RNG_WORDS + 1;
    CASE(ft_rng_set_state, (r, &st), FT_ERR_RANGE);
    CASE(ft_rng_state_check, (&st, 1, NULL, NULL), FT_ERR_RANGE);
    st.index = 0; /* never written: R6's seeding leaves 624 */
    CASE(ft_rng_state_check, (&st, 1, NULL, NULL), FT_ERR_RANGE);
    ft_rng_get_state(r, &st);
    CASE(ft_rng_state_check, (&st, 1, NULL, NULL), FT_OK);
    memset(st.words, 0, sizeof st.words); /* a state MT19937 never reaches */
    st.count = FT_RNG_WORDS, st.index = FT_RNG_WORDS;
    CASE(ft_rng_state_check, (&st, 1, NULL, NULL), FT_ERR_STATE);
    CASE_STR(ft_obs_name, (5), "mu_pile");
    CASE_PTR(ft_obs_name, (6), NULL);
    CASE_PTR(ft_obs_name, (SIZE_MAX), NULL);
    CASE_PTR(ft_scene_key_name, (FT_SCENE_KEY_COUNT), NULL);
    CASE_INT(ft_scene_key_find, ("width", 0), -1);
    CASE_INT(ft_obs_region_rows, (0), 1);
    CASE_INT(ft_obs_region_rows, (-5), 1);
    CASE_INT(ft_excitation_turns, (-1, 0.1), 0);
    CASE_INT(ft_excitation_turns, (99, 0.1), 1);
    int32_t dx = 9, dy = 9;
    CASE_VOID(ft_excitation_target, (0.1, 0.9, 0.5, &dx, &dy));
    ck_assert(dx == 1 && dy == 1);
    ft_rng_free(r);
    ft_config_free(cfg);

    static const char INDEX[] = "run,seed,trace\n0,1,runs/a.csv\n";
    ft_sweep_index *idx = NULL;
    ck_assert_int_eq(ft_sweep_index_parse(INDEX, strlen(INDEX), "index.csv", &idx, NULL), FT_OK);
    CASE_PTR(ft_sweep_index_header, (idx, 3), NULL);
    CASE_PTR(ft_sweep_index_cell, (idx, 1, 0), NULL);
    CASE_PTR(ft_sweep_index_cell, (idx, 0, 3), NULL);
    CASE_INT(ft_sweep_index_find, (idx, "nothing"), -1);
    CASE_INT(ft_sweep_index_rows, (idx), 1);
    CASE_INT(ft_sweep_index_columns, (idx), 3);
    ft_sweep_index_free(idx);
}
END_TEST

/* sizes of 0: nothing written, or the documented refusal */
START_TEST(zero_sizes)
{
    char buf[8] = "xxxxxxx";
    ft_diag d;
    ft_diag_clear(&d);
    CASE_VOID(ft_diag_format, (&d, buf, 0));
    ck_assert_int_eq(buf[0], 'x');
    CASE_INT(ft_text_quote, ("a b", NULL, 0), 5);
    CASE_INT(ft_text_quote, ("a b", buf, 0), 5);
    ck_assert_int_eq(buf[0], 'x');
    size_t stop = 9;
    const char *why = NULL;
    CASE_INT(ft_text_unquote, ("\"ab\"", 4, buf, 0, &stop, &why), -1);
    ck_assert_ptr_nonnull(why);
    CASE_INT(ft_text_word_end, ("ab", 0, 0), 0);
    CASE_INT(ft_text_word_end, ("ab", 2, 5), 5); /* i beyond the text: i */
    size_t pos = 0, number = 0;
    ft_text_line line;
    CASE_INT(ft_text_next_line, ("", 0, &pos, &number, &line), 0);
    CASE(ft_text_check_line, ("", 0, "f", 1, 0, &d), FT_OK);
    ft_text_kv kv;
    CASE_VOID(ft_text_kv_lex, ("", 0, &kv));
    ck_assert_int_eq(kv.blank, 1);
    CASE_INT(ft_text_needs_quotes, (""), 1);
    uint64_t u = 5;
    double x = 5;
    CASE_INT(ft_number_uint, ("", 0, &u, &stop), FT_NUMBER_NONE);
    CASE_INT(ft_number_real, ("", 0, &x, &stop), FT_NUMBER_NONE);
    CASE_INT(ft_number_real_prefix, ("", 0, NULL), 0);
    char csv[] = "a,b";
    char *cell[2];
    CASE_INT(ft_csv_split, (csv, cell, 0), 1); /* more than max = 0 fields */
    CASE_INT(ft_checksum, (FT_CHECKSUM_INIT, NULL, 0), FT_CHECKSUM_INIT);
    CASE_INT(ft_checksum, (FT_CHECKSUM_INIT, NULL, 9), FT_CHECKSUM_INIT);
    /* the locale-free formatter: NULL where the contract forbids it is -1
     * and EINVAL; buf = NULL with size 0 measures, as snprintf */
    char small[8] = "xxxxxxx";
    errno = 0;
    CASE_INT(ft_snprintf, (NULL, 0, "%d", 12345), 5);
    CASE_INT(ft_snprintf, (small, sizeof small, "%s", "ok"), 2);
    CASE_INT(ft_snprintf, (small, 0, "%d", 1), 1);
    ck_assert_str_eq(small, "ok");
    CASE_INT(ft_snprintf, (NULL, 4, "%d", 1), -1);
    ck_assert_int_eq(errno, EINVAL);
    /* refused conversions (formats not literal: the compiler would check
     * them; each is refused before its argument is read): a locale flag,
     * %n, long double, a precision above FT_FORMAT_PRECISION_MAX */
    static const char *refused[] = {"%'d", "%n", "%Lg", "%.121g", "%ls"};
    for (size_t k = 0; k < sizeof refused / sizeof *refused; k++) {
        errno = 0;
        const char *volatile fmt = refused[k];
        ck_assert_msg(ft_snprintf(small, sizeof small, fmt, 1) == -1 && errno == EINVAL, "%s",
                      refused[k]);
    }
    CASE_VA(ft_format_to, (true, NULL), -1);
    CASE_VA(ft_format_to, (false, "x"), -1);
    CASE_VA(ft_format_to, (true, "%.17g", 0.1), 19);
    CASE_VA(ft_vsnprintf, (small, sizeof small, NULL), -1);
    ck_assert_str_eq(small, "");
    CASE_VA(ft_vsnprintf, (NULL, 3, "x"), -1);
    CASE_VA(ft_vsnprintf, (NULL, 0, "%a", 1.0), 6);
    CASE_VA(ft_vfprintf, (NULL, "x"), -1);
    CASE_VA(ft_vfprintf, (sink, NULL), -1);
    CASE_INT(ft_fprintf, (sink, "%s", ""), 0);
    char *end = small;
    errno = 0;
    CASE_REAL(ft_number_strtod, (NULL, &end), 0.0);
    ck_assert_ptr_null(end);
    ck_assert_int_eq(errno, EINVAL);
    CASE_REAL(ft_number_strtod, ("2.5", NULL), 2.5);

    ft_config *cfg = NULL;
    ft_diag_clear(&d);
    CASE(ft_map_parse, ("", 0, "m.map", &cfg, &d), FT_ERR_SYNTAX);
    ck_assert_ptr_null(cfg);
    ft_trace tr;
    CASE(ft_trace_parse, ("", 0, "t.csv", &tr, &d), FT_ERR_SYNTAX);
    ck_assert_uint_eq(tr.n, 0);
    ft_trace_reader *rd = NULL;
    ck_assert_int_eq(ft_trace_reader_new("t.csv", &rd), FT_OK);
    CASE(ft_trace_reader_feed, (rd, "", 0, &d), FT_OK);
    CASE(ft_trace_reader_finish, (rd, &tr, &d), FT_ERR_SYNTAX);
    ft_trace_reader_free(rd);

    double t[2] = {1, 2}, y[2] = {0.5, 0.5};
    ft_fit_result fr;
    CASE(ft_fit_line, (t, y, NULL, 0, 0, &fr), FT_ERR_RANGE);
    CASE(ft_fit_inverse_log, (t, y, NULL, 0, &fr), FT_ERR_RANGE);
    CASE(ft_fit_stretched_exp, (t, y, NULL, 0, &fr), FT_ERR_RANGE);
    CASE(ft_fit_tanh, (t, y, NULL, 0, &fr), FT_ERR_RANGE);
    CASE(ft_fit_janssen, (t, y, NULL, 0, t, &fr), FT_ERR_RANGE);
    CASE(ft_fit_mobility, (t, y, NULL, 0, 0.5, &fr), FT_ERR_RANGE);
    CASE(ft_fit_mobility_free, (t, y, NULL, 0, &fr), FT_ERR_RANGE);
    double birge;
    ft_fit_result chi0;
    CASE(ft_fit_walls, (t, y, NULL, t, 0, &fr, &chi0, &birge), FT_ERR_RANGE);
    size_t start[4];
    CASE_INT(ft_fit_log_windows, (t, 0, 3, 4, start), 0);
    CASE_INT(ft_fit_log_windows, (t, 2, 3, 0, start), 0);
    ft_bootstrap_summary bs;
    CASE(ft_bootstrap, (0, 1, 10, 1, statistic, NULL, &bs), FT_ERR_RANGE);
    CASE(ft_bootstrap, (2, 1, 0, 1, statistic, NULL, &bs), FT_ERR_RANGE);
    ft_sweep_analysis *a = (ft_sweep_analysis *)&sentinel;
    CASE(ft_sweep_analysis_new, (NULL, NULL, 0, &a, NULL), FT_ERR_ARG);
    ck_assert_ptr_null(a);
    uint8_t px[3] = {0};
    CASE(ft_render_write_png, (px, 0, 1, sink), FT_ERR_SIZE);
    CASE(ft_render_write_png, (px, 1, 0, sink), FT_ERR_SIZE);
    CASE(ft_plan_fit, (NULL, 0, 0, FT_PLAN_LOGNORMAL, &(ft_plan_law){0}), FT_ERR_RANGE);
    CASE(ft_csv_write_field, ("", sink), FT_OK);
    CASE(ft_scene_set, (&(ft_scene){0}, "", NULL, NULL, &d), FT_ERR_SYNTAX);
}
END_TEST

/* objects freed and initialised again, or only initialised */
START_TEST(reinitialised_objects)
{
    ft_scene sc, other;
    ft_scene_init(&sc);
    ft_scene_init(&other);
    ck_assert_int_eq(ft_scene_set_map(&sc, "m.map"), FT_OK);
    ft_scene_clear(&sc);
    ft_scene_clear(&sc);
    CASE_INT(ft_scene_equal, (&sc, &other), 0); /* cleared: no longer a scene */
    ft_scene_init(&sc);
    CASE_INT(ft_scene_equal, (&sc, &other), 1);
    CASE(ft_scene_copy, (&other, &sc), FT_OK);
    CASE(ft_scene_check, (&sc, NULL), FT_OK);
    CASE_INT(ft_scene_conflict, (&sc), 0);
    CASE(ft_scene_write, (&sc, sink), FT_OK);
    ft_scene_clear(&sc);
    ft_scene_clear(&other);

    ft_checkpoint c; /* freed, initialised again: empty */
    ft_checkpoint_init(&c);
    ft_sim *s = small_sim();
    ft_checkpoint_of_sim(&c, s);
    ft_checkpoint_clear(&c);
    ft_checkpoint_clear(&c);
    ft_checkpoint_init(&c);
    CASE(ft_checkpoint_write, (&c, sink), FT_ERR_ARG);
    CASE_VOID(ft_checkpoint_of_sim, (&c, NULL));
    ft_checkpoint_clear(&c);

    ft_trace tr = {0}; /* cleared: no observations */
    ft_trace_clear(&tr);
    ft_trace_clear(&tr);
    ft_point_analysis pa;
    CASE(ft_point_analyze, (&tr, 1, &pa), FT_ERR_RANGE);
    ft_point_analysis_clear(&pa);
    ft_point_analysis_clear(&pa);
    ft_mobility_estimate est[16];
    const ft_mobility_choice *ch = NULL;
    size_t n_ch = ft_mobility_choices(&ch);
    ck_assert_uint_le(n_ch, 16);
    CASE(ft_mobility_study, (&tr, 1, ch, n_ch, 10, 1, est), FT_ERR_RANGE);

    ft_loads loads; /* cleared: prepared for no box */
    const ft_config *cfg = ft_sim_config(s);
    ck_assert_int_eq(ft_loads_init(&loads, cfg), FT_OK);
    ft_loads_clear(&loads);
    ft_loads_clear(&loads);
    CASE(ft_loads_compute, (cfg, 1, 0.5, &loads), FT_ERR_STATE);
    CASE(ft_loads_dump_write, (cfg, &loads, sink), FT_ERR_STATE);
    CASE(ft_sim_loads_of, (ft_sim_params(s), NULL, cfg, &loads), FT_ERR_STATE);
    ft_loads_dump dump = {0};
    ft_loads_dump_clear(&dump);
    ft_loads_dump_clear(&dump);
    CASE_INT(ft_loads_plan, (cfg, NULL), 0);
    CASE(ft_loads_init, (&loads, NULL), FT_ERR_ARG);
    ck_assert_ptr_null(loads.load);

    ft_conform_scene cs, cs2;
    ck_assert_int_eq(ft_conform_scene_random(1, 0, &cs), FT_OK);
    ft_conform_scene_clear(&cs);
    ft_conform_scene_clear(&cs);
    CASE(ft_conform_scene_random, (1, 0, &cs), FT_OK); /* again */
    CASE(ft_conform_scene_copy, (&cs2, &cs), FT_OK);
    CASE(ft_conform_scene_write, (&cs2, "m.map", NULL, sink), FT_OK);
    char desc[4] = "xxx";
    CASE_VOID(ft_conform_scene_describe, (&cs2, desc, 0));
    ck_assert_int_eq(desc[0], 'x');
    CASE_INT(ft_conform_shrink, (&cs2, 0, 99, &cs), 0);
    ft_conform_scene_clear(&cs);
    ft_conform_scene_clear(&cs2);

    ft_render_options opt;
    ft_render_options_init(&opt);
    opt.cell = 0;
    uint32_t w, h;
    CASE(ft_render_size, (cfg, &opt, &w, &h), FT_ERR_RANGE);
    CASE(ft_render_png, (cfg, &opt, sink), FT_ERR_RANGE);
    uint8_t rgb[3];
    CASE_VOID(ft_render_ramp, (NAN, rgb));

    ft_sim_free(s);
    ft_sim_free(NULL);
}
END_TEST

/* the rest of the functions without a pointer argument, and the documented
 * results that need no pointer */
START_TEST(no_pointer_arguments)
{
    CASE_STR(ft_version, (), FT_VERSION);
    CASE_STR(ft_spec_version, (), FT_SPEC_VERSION);
    CASE_INT(ft_error_of_errno, (0), FT_ERR_PATH);
    CASE_INT(ft_error_of_errno, (-1), FT_ERR_PATH);
    CASE_REAL(ft_rng_uniform_of, (UINT32_MAX), (double)UINT32_MAX / 4294967296.0);
    CASE_INT(ft_rng_coin_of, (0), 1);
    CASE_REAL(ft_loads_conservation_bound, (0), 0.0);
    CASE_REAL(ft_fit_janssen_at, (NAN, 1.0), NAN);
    CASE_INT(ft_exact_backend, () != NULL, 1);
    CASE_VOID(ft_exact_set_out_of_memory, (NULL, 0));
    size_t held = 7, peak = 7;
    CASE_VOID(ft_exact_memory_use, (&held, &peak));
    ck_assert(held == 0 && peak == 0); /* no handler installed */
    CASE_INT(ft_exact_memory_estimate, (NULL), 0);
    ft_exact_error ee;
    ft_config *g = NULL;
    ck_assert_int_eq(ft_config_new_ground(4, 2, &g), FT_OK);
    CASE(ft_exact_compare, (g, 1, 0.5, (ft_precision)9, &ee), FT_ERR_UNSUPPORTED);
    ft_config_free(g);
    CASE(ft_config_check_box, (1, 1, NULL), FT_ERR_RANGE);
    CASE(ft_config_check_box, (INT64_MAX, 5, NULL), FT_ERR_SIZE);
    ft_config *c = (ft_config *)&sentinel;
    CASE(ft_config_new, (0, 0, &c), FT_ERR_RANGE);
    ck_assert_ptr_null(c);
    ft_rng *r = (ft_rng *)&sentinel;
    CASE(ft_rng_new, (0, &r), FT_ERR_RANGE);
    ck_assert_ptr_null(r);
    double u = 7;
    CASE(ft_plan_width_weight, (NAN, 1, 2, &u), FT_ERR_RANGE);
    CASE(ft_plan_cost_per_tap, (NAN, 1, 1, 2, 2, &u), FT_ERR_RANGE);
    CASE_VOID(ft_buffer_free, (NULL));
}
END_TEST

static Suite *contract_suite(void)
{
    Suite *s = suite_create("contract");
    TCase *tc = tcase_create("generated");
    tcase_add_loop_test(tc, generated_null_arguments, 0, (int)gen_case_count);
    suite_add_tcase(s, tc);
    tc = tcase_create("issue 22");
    tcase_add_test(tc, bug_index_of_n_0);
    tcase_add_test(tc, bug_checkpoint_write_init_only);
    tcase_add_test(tc, bug_sim_new_null);
    tcase_add_test(tc, bug_place_orientation);
    suite_add_tcase(s, tc);
    tc = tcase_create("by hand");
    tcase_add_test(tc, enums_out_of_range);
    tcase_add_test(tc, indices_out_of_range);
    tcase_add_test(tc, zero_sizes);
    tcase_add_test(tc, reinitialised_objects);
    tcase_add_test(tc, no_pointer_arguments);
    suite_add_tcase(s, tc);
    return s;
}

int main(void)
{
    sink = fopen("/dev/null", "w");
    if (sink == NULL)
        return 1;
    printf("contract: %zu exported functions, %zu generated NULL cases, %zu cases by hand\n",
           exported_count, gen_case_count, hand_case_count);
    SRunner *sr = srunner_create(contract_suite());
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    fclose(sink);
    return failed == 0 ? 0 : 1;
}
