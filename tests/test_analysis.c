/* test_analysis.c - spec/ANALYSIS.md A1-A3 on synthetic traces: trace
 * parsing, seed-mean windows and their errors, F1 on them recovering the
 * parameters the traces were made from, the flat rule, the late averages
 * and the mobility data. */
#include "support.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A trace text of T taps: rho from the inverse-log law plus noise, mu, R
 * and phi simple functions of t. */
static char *make_trace(const double *par, size_t taps, double noise, gsl_rng *g)
{
    size_t cap = (taps + 2) * 120;
    char *text = malloc(cap);
    ck_assert_ptr_nonnull(text);
    size_t n = (size_t)snprintf(text, cap, "t,rho,mu,R,phi,N\n");
    for (size_t t = 0; t <= taps; t++) {
        double rho = par[0] - par[1] / (1.0 + par[2] * log1p((double)t / par[3]));
        if (noise > 0)
            rho += noise * gsl_ran_gaussian(g, 1.0);
        double mu = t == 0 ? 0.0 : 0.05 * pow(par[0] - rho > 0 ? par[0] - rho : 1e-6, 1.5);
        n += (size_t)snprintf(text + n, cap - n, "%zu,%.17g,%.17g,%.17g,%.17g,100\n", t, rho, mu,
                              0.01, 0.5);
    }
    return text;
}

/* N traces of the law PAR (make_trace), parsed into TR, from the GSL
 * generator seeded with SEED. */
static void make_traces(const double *par, size_t taps, double noise, unsigned long seed, ft_trace *tr,
                        size_t n)
{
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    ck_assert_ptr_nonnull(g);
    gsl_rng_set(g, seed);
    for (size_t s = 0; s < n; s++) {
        char *text = make_trace(par, taps, noise, g);
        ft_diag d;
        ck_assert_int_eq(ft_trace_parse(text, strlen(text), "syn", &tr[s], &d), FT_OK);
        free(text);
    }
    gsl_rng_free(g);
}

START_TEST(A_trace_parse)
{
    ft_trace tr;
    ft_diag d;
    const char *ok = "t,rho,N\n0,0.5,10\n1,0.6,10\n";
    ck_assert_int_eq(ft_trace_parse(ok, strlen(ok), "a.csv", &tr, &d), FT_OK);
    ck_assert_uint_eq(tr.n, 2);
    ck_assert(tr.rho[1] == 0.6 && tr.t[1] == 1.0);
    ck_assert(isnan(tr.mu[0]) && isnan(tr.R[1])); /* not recorded */
    ft_trace_release(&tr);
    static const char *const bad[] = {
        "",                                 /* no header */
        "rho,t\n0,1\n",                     /* t not first */
        "t,rho,rho\n0,1,1\n1,1,1\n",        /* repeated column */
        "t,foo\n0,1\n1,2\n",                /* unknown column */
        "t,rho\n0,0.5\n1,abc\n",            /* not a number */
        "t,rho\n0,0.5\n1,0.5,7\n",          /* too many values */
        "t,rho\n0,0.5\n",                   /* no tap */
    };
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        ck_assert_msg(ft_trace_parse(bad[k], strlen(bad[k]), "b.csv", &tr, &d) == FT_ERR_SYNTAX,
                      "case %zu accepted", k);
        ck_assert_str_eq(d.file, "b.csv");
    }
}
END_TEST

START_TEST(A1_windows_and_F1_recover_the_law)
{
    /* 5 seeds of 10^4 taps made from rho_inf = 0.95, drho = 0.2, B = 0.8,
     * tau = 30 with per-tap noise 0.01: F1 on the windows recovers the
     * parameters within 4 of its standard errors. */
    static const double par[4] = {0.95, 0.2, 0.8, 30.0};
    ft_trace tr[5];
    make_traces(par, 10000, 0.01, 2026, tr, 5);
    ft_point_analysis pa;
    ck_assert_int_eq(ft_analyze_point(tr, 5, &pa), FT_OK);
    ck_assert_uint_eq(pa.taps, 10000);
    ck_assert_uint_eq(pa.windows, 1 + 38); /* t = 0, then the 38 non-empty windows of 1..10^4 */
    ck_assert_int_eq(pa.weighted, 1);
    ck_assert(pa.window_t[0] == 0.0);
    for (size_t k = 1; k < pa.windows; k++)
        ck_assert(pa.window_t[k] > pa.window_t[k - 1] && pa.window_sigma[k] > 0);
    /* the window [10^3.9, 10^4) averages 2056 taps: its error, about
     * 0.01 / sqrt(2056 * 5) = 1e-4, is far below a single tap's; t = 10^4
     * opens a window of its own (0.01 / sqrt(5) = 0.0045) */
    ck_assert_msg(pa.window_sigma[pa.windows - 2] < 0.0005, "sigma %g", pa.window_sigma[pa.windows - 2]);
    ck_assert(pa.window_t[pa.windows - 1] == 10000.0 && pa.window_sigma[pa.windows - 1] > 0.002);
    ck_assert_msg(pa.f1.converged, "%s", pa.f1.message);
    ck_assert_int_eq(pa.flat, 0);
    ck_assert_int_eq(pa.bounded, 0);
    for (size_t j = 0; j < 4; j++)
        ck_assert_msg(fabs(pa.f1.value[j] - par[j]) <= 4 * pa.f1.error[j], "%s = %g +- %g, true %g",
                      pa.f1.names[j], pa.f1.value[j], pa.f1.error[j], par[j]);
    /* A2: the late means of the constant columns, exactly */
    ck_assert(fabs(pa.R_late - 0.01) < 1e-15 && fabs(pa.phi_late - 0.5) < 1e-15);
    ck_assert(pa.R_late_err < 1e-15);
    /* A3: mobility points have t >= 1 and rho below rho_inf; F5 fitted */
    ck_assert_uint_gt(pa.mobility_points, 10);
    for (size_t k = 0; k < pa.mobility_points; k++)
        ck_assert(pa.mobility_rho[k] < pa.f1.value[0]);
    ck_assert_msg(pa.f5.converged, "%s", pa.f5.message);
    ck_assert_msg(fabs(pa.f5.value[2] - 1.5) < 0.3, "beta %g", pa.f5.value[2]);
    ft_point_analysis_release(&pa);
    for (int s = 0; s < 5; s++)
        ft_trace_release(&tr[s]);
}
END_TEST

START_TEST(A1_flat_trace_takes_the_late_mean)
{
    /* A frozen pile: rho constant per seed (0.77, 0.78, 0.79).  Flat: rho_inf
     * is the late mean 0.78 with the seeds' standard error 0.01/sqrt(3). */
    ft_trace tr[3];
    for (int s = 0; s < 3; s++) {
        char text[64 * 1100];
        size_t n = (size_t)snprintf(text, sizeof text, "t,rho,mu\n");
        for (int t = 0; t <= 1000; t++)
            n += (size_t)snprintf(text + n, sizeof text - n, "%d,%.17g,0\n", t, 0.77 + 0.01 * s);
        ft_diag d;
        ck_assert_int_eq(ft_trace_parse(text, n, "flat", &tr[s], &d), FT_OK);
    }
    ft_point_analysis pa;
    ck_assert_int_eq(ft_analyze_point(tr, 3, &pa), FT_OK);
    ck_assert_int_eq(pa.flat, 1);
    ck_assert_msg(fabs(pa.f1.value[0] - 0.78) < 1e-12, "rho_inf %.17g", pa.f1.value[0]);
    ck_assert(fabs(pa.f1.error[0] - 0.01 / sqrt(3.0)) < 1e-12);
    ck_assert(pa.f1.value[1] == 0.0 && isnan(pa.f1.value[2]) && isnan(pa.f1.value[3]));
    ck_assert_ptr_nonnull(strstr(pa.f1.message, "flat"));
    ft_point_analysis_release(&pa);
    /* traces of different lengths are refused */
    ft_trace shorter;
    ft_diag d;
    const char *t2 = "t,rho\n0,0.5\n1,0.5\n";
    ck_assert_int_eq(ft_trace_parse(t2, strlen(t2), "s", &shorter, &d), FT_OK);
    ft_trace mix[2] = {tr[0], shorter};
    ck_assert_int_eq(ft_analyze_point(mix, 2, &pa), FT_ERR_RANGE);
    ck_assert_int_eq(ft_analyze_point(tr, 0, &pa), FT_ERR_RANGE);
    ft_trace_release(&shorter);
    for (int s = 0; s < 3; s++)
        ft_trace_release(&tr[s]);
}
END_TEST

START_TEST(A1_bounded_point_takes_the_interval)
{
    /* A law whose asymptote lies above the ground state's density: rho_inf
     * = 1.2, drho = 0.5, B = 0.2, tau = 100, so rho(10^4) = 0.94.  F1 finds
     * rho_inf near 1.2, outside [rho_late, 1]: the point is bounded and
     * rho_inf becomes the interval's midpoint, with half its width as its
     * error, exactly as spec/ANALYSIS.md says. */
    static const double par[4] = {1.2, 0.5, 0.2, 100.0};
    ft_trace tr[3];
    make_traces(par, 10000, 0.002, 11, tr, 3);
    ft_point_analysis pa;
    ck_assert_int_eq(ft_analyze_point(tr, 3, &pa), FT_OK);
    ck_assert_int_eq(pa.flat, 0);
    ck_assert_msg(pa.bounded == 1, "not bounded: %s", pa.f1.message);
    ck_assert(pa.rho_late > 0.9 && pa.rho_late < 0.96);
    ck_assert(pa.f1.value[0] == 0.5 * (pa.rho_late + 1.0));
    ck_assert(pa.f1.error[0] == 0.5 * (1.0 - pa.rho_late));
    ck_assert_ptr_nonnull(strstr(pa.f1.message, "bounded"));
    ft_point_analysis_release(&pa);
    for (int s = 0; s < 3; s++)
        ft_trace_release(&tr[s]);
}
END_TEST

START_TEST(A1_one_seed_is_unweighted)
{
    static const double par[4] = {0.9, 0.15, 1.0, 10.0};
    ft_trace tr;
    make_traces(par, 3000, 0.005, 7, &tr, 1);
    ft_point_analysis pa;
    ck_assert_int_eq(ft_analyze_point(&tr, 1, &pa), FT_OK);
    ck_assert_int_eq(pa.weighted, 0);
    ck_assert(isnan(pa.window_sigma[3]) && isnan(pa.rho_late_err));
    ck_assert_msg(pa.f1.converged && fabs(pa.f1.value[0] - 0.9) <= 4 * pa.f1.error[0],
                  "rho_inf %g +- %g", pa.f1.value[0], pa.f1.error[0]);
    ft_point_analysis_release(&pa);
    ft_trace_release(&tr);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("analysis (A1-A3)");
    TCase *tc = tcase_create("analysis");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, A_trace_parse);
    tcase_add_test(tc, A1_windows_and_F1_recover_the_law);
    tcase_add_test(tc, A1_flat_trace_takes_the_late_mean);
    tcase_add_test(tc, A1_bounded_point_takes_the_interval);
    tcase_add_test(tc, A1_one_seed_is_unweighted);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
