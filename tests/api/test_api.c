/* test_api.c - the installed interface alone: compiled by tests/install.sh
 * against an installed frictris (its headers, no source path) and linked
 * with every installed library, static or shared.  It checks what the
 * headers promise a consumer: the version header and the run-time versions,
 * the error codes, the lifetimes (_new/_free, _init/_clear,
 * ft_buffer_free), argument misuse told apart from bad state and
 * unsupported requests, and one use of every layer. */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include <frictris/frictris.h>

#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char WORKED[] = "frictris-map 1\nwidth 3\nheight 3\n. / /\n . \\\n/ / /\n";

static ft_config *worked(void)
{
    ft_config *c = NULL;
    ft_diag d;
    ck_assert_int_eq(ft_map_parse(WORKED, strlen(WORKED), "worked.map", &c, &d), FT_OK);
    return c;
}

START_TEST(api_versions)
{
    ck_assert_str_eq(ft_version(), FT_VERSION);
    ck_assert_str_eq(ft_spec_version(), FT_SPEC_VERSION);
    char v[32];
    snprintf(v, sizeof v, "%d.%d.%d", FT_VERSION_MAJOR, FT_VERSION_MINOR, FT_VERSION_PATCH);
    ck_assert_str_eq(v, FT_VERSION);
}
END_TEST

START_TEST(api_error_codes_have_distinct_messages)
{
    for (int a = FT_OK; a <= FT_ERR_PATH; a++) {
        const char *m = ft_error_message((ft_error)a);
        ck_assert_ptr_nonnull(m);
        ck_assert_str_ne(m, "unknown error");
        for (int b = FT_OK; b < a; b++)
            ck_assert_str_ne(m, ft_error_message((ft_error)b));
    }
    ck_assert_str_eq(ft_error_message((ft_error)(FT_ERR_PATH + 1)), "unknown error");
    ft_diag d;
    ft_diag_set(&d, FT_ERR_SYNTAX, "f", 2, 5, "bad %s", "x");
    char buf[64];
    ft_diag_format(&d, buf, sizeof buf);
    ck_assert_str_eq(buf, "f:2:5: error: bad x");
}
END_TEST

START_TEST(api_lifetimes)
{
    /* _free and _clear accept what _new and _init leave on failure */
    ft_config_free(NULL);
    ft_sim_free(NULL);
    ft_rng_free(NULL);
    ft_buffer_free(NULL);
    ft_sweep_free(NULL);
    ft_sweep_index_free(NULL);
    ft_drawlog_free(NULL);
    ft_trace_clear(NULL);
    ft_scene_clear(NULL);
    ft_config *c = NULL;
    ck_assert_int_eq(ft_config_new(1, 5, &c), FT_ERR_RANGE);
    ck_assert_ptr_null(c);
    ck_assert_int_eq(ft_config_new(FT_MAX_WIDTH + 1, 5, &c), FT_ERR_SIZE);
    ck_assert_ptr_null(c);
    ft_scene sc;
    ft_scene_init(&sc);
    ck_assert_int_eq(ft_scene_set_map(&sc, "m.map"), FT_OK);
    ft_scene_clear(&sc);
    ft_scene_clear(&sc); /* twice: harmless */
}
END_TEST

START_TEST(api_misuse_state_and_unsupported_are_told_apart)
{
    ft_params p;
    ft_params_init(&p);
    p.width = p.height = 6;
    ft_sim *sim = NULL;
    p.init = FT_INIT_MAP; /* without a configuration: the caller's mistake */
    ck_assert_int_eq(ft_sim_new(&p, NULL, NULL, &sim), FT_ERR_ARG);
    ck_assert_ptr_null(sim);
    p.init = FT_INIT_RAIN;
    p.precision = FT_PRECISION_EXACT; /* without the exact backend */
    ck_assert_int_eq(ft_sim_new(&p, NULL, NULL, &sim), FT_ERR_UNSUPPORTED);
    ft_sim_options opt;
    memset(&opt, 0, sizeof opt);
    opt.exact = ft_exact_backend();
    ck_assert_int_eq(ft_sim_new(&p, NULL, &opt, &sim), FT_OK);
    ft_sim_tap(sim);
    ft_sim_free(sim);
    /* loads prepared for another box: a bad state */
    ft_config *c = worked(), *g = NULL;
    ck_assert_int_eq(ft_config_new_ground(5, 5, &g), FT_OK);
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, g), FT_OK);
    ck_assert_int_eq(ft_loads_compute(c, 12, 0.5, &ld), FT_ERR_STATE);
    ft_loads_clear(&ld);
    /* a value out of range */
    p.precision = FT_PRECISION_DOUBLE;
    p.q = 2.0;
    ft_diag d;
    ck_assert_int_eq(ft_params_check(&p, &d), FT_ERR_RANGE);
    ft_config_free(c);
    ft_config_free(g);
}
END_TEST

/* The model and io: a scene read, run, its trace written; R10's loads of
 * the worked example written and read back. */
START_TEST(api_model_and_io)
{
    static const char text[] = "width = 8\nheight = 9\ntaps = 5\nseed = 4\nw_c = 3\n";
    ft_scene sc;
    ft_scene_init(&sc);
    ft_diag d;
    ck_assert_int_eq(ft_scene_parse(&sc, text, strlen(text), "s", NULL, NULL, &d), FT_OK);
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&sc.params, NULL, NULL, &sim), FT_OK);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ck_assert_int_eq(ft_trace_write_header(sc.params.record, f), FT_OK);
    ck_assert_int_eq(ft_trace_write_line(sc.params.record, ft_sim_observe(sim), f), FT_OK);
    for (int t = 0; t < 5; t++) {
        ft_sim_tap(sim);
        ck_assert_int_eq(ft_trace_write_line(sc.params.record, ft_sim_observe(sim), f), FT_OK);
    }
    fclose(f);
    ft_trace tr;
    ck_assert_int_eq(ft_trace_parse(buf, len, "t.csv", &tr, &d), FT_OK);
    ck_assert_uint_eq(tr.n, 6);
    ck_assert(tr.rho[5] == ft_sim_observe(sim)->rho);
    ft_trace_clear(&tr);
    free(buf);
    ft_sim_free(sim);
    ft_scene_clear(&sc);

    ft_config *c = worked();
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, c), FT_OK);
    ck_assert_int_eq(ft_loads_compute(c, 12, 0.5, &ld), FT_OK);
    ck_assert(ld.totals.F == 6.0); /* MODEL.md's worked example */
    f = open_memstream(&buf, &len);
    ck_assert_int_eq(ft_loads_dump_write(c, &ld, f), FT_OK);
    fclose(f);
    ft_loads_dump dump;
    ck_assert_int_eq(ft_loads_dump_parse(buf, len, "d", &dump, &d), FT_OK);
    ck_assert_uint_eq(dump.n, 6);
    ft_loads_dump_clear(&dump);
    free(buf);
    ft_loads_clear(&ld);
    ft_config_free(c);
}
END_TEST

START_TEST(api_exact_render_analysis_conformance)
{
    ft_config *c = worked();
    /* exact: binary64 is exact on the worked example's dyadic loads */
    ft_exact_error e;
    ck_assert_int_eq(ft_exact_compare(c, INFINITY, 0.5, FT_PRECISION_DOUBLE, &e), FT_OK);
    ck_assert(e.max_abs == 0.0 && e.grains == 6);
    /* render: a buffer released by ft_buffer_free */
    ft_render_options o;
    ft_render_options_init(&o);
    uint8_t *px = NULL;
    uint32_t w = 0, h = 0;
    ck_assert_int_eq(ft_render_rgb(c, &o, &px, &w, &h), FT_OK);
    ck_assert_uint_eq(w, 2 * 3 * 8);
    ck_assert_uint_eq(h, 4 * 8);
    ft_buffer_free(px);
    /* analysis: F3 on a line, and a degenerate line refused */
    double x[4] = {1, 2, 3, 4}, y[4] = {2, 4, 6, 8}, same[4] = {3, 3, 3, 3};
    ft_fit_result r;
    ck_assert_int_eq(ft_fit_line(x, y, NULL, 4, 1, &r), FT_OK);
    ck_assert(fabs(r.value[0] - 2.0) < 1e-12);
    ck_assert_int_eq(ft_fit_line(same, y, NULL, 4, 0, &r), FT_ERR_RANGE);
    /* conformance: a trace against itself */
    static const char trace[] = "t,rho\n0,0.5\n1,0.75\n";
    ft_verify_file a = {"a.csv", trace, strlen(trace)}, b = {"b.csv", trace, strlen(trace)};
    ft_verdict v;
    ck_assert_int_eq(ft_verify_trace(&a, &b, &v), FT_OK);
    ck_assert_int_eq(v.pass, 1);
    ft_config_free(c);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("the installed interface");
    TCase *tc = tcase_create("api");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, api_versions);
    tcase_add_test(tc, api_error_codes_have_distinct_messages);
    tcase_add_test(tc, api_lifetimes);
    tcase_add_test(tc, api_misuse_state_and_unsupported_are_told_apart);
    tcase_add_test(tc, api_model_and_io);
    tcase_add_test(tc, api_exact_render_analysis_conformance);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? 0 : 1;
}
