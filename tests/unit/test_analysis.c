/* test_analysis.c - spec/ANALYSIS.md A1-A3 on synthetic traces: trace
 * parsing, seed-mean windows and their errors, F1 on them recovering the
 * parameters the traces were made from, A5's saturation and rule, F8, the late averages
 * and the mobility data. */
#include "support.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdbool.h>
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
static void make_traces(const double *par, size_t taps, double noise, unsigned long seed,
                        ft_trace *tr, size_t n)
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
    ft_trace_clear(&tr);
    static const char *const bad[] = {
        "",                          /* no header */
        "rho,t\n0,1\n",              /* t not first */
        "t,rho,rho\n0,1,1\n1,1,1\n", /* repeated column */
        "t,foo\n0,1\n1,2\n",         /* unknown column */
        "t,rho\n0,0.5\n1,abc\n",     /* not a number */
        "t,rho\n0,0.5\n1,0.5,7\n",   /* too many values */
        "t,rho\n0,0.5\n",            /* no tap */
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
    ck_assert_int_eq(ft_point_analyze(tr, 5, &pa), FT_OK);
    ck_assert_uint_eq(pa.taps, 10000);
    ck_assert_uint_eq(pa.windows, 1 + 38); /* t = 0, then the 38 non-empty windows of 1..10^4 */
    ck_assert_int_eq(pa.weighted, 1);
    ck_assert(pa.window_t[0] == 0.0);
    for (size_t k = 1; k < pa.windows; k++)
        ck_assert(pa.window_t[k] > pa.window_t[k - 1] && pa.window_sigma[k] > 0);
    /* the window [10^3.9, 10^4) averages 2056 taps: its error, about
     * 0.01 / sqrt(2056 * 5) = 1e-4, is far below a single tap's; t = 10^4
     * opens a window of its own (0.01 / sqrt(5) = 0.0045) */
    ck_assert_msg(pa.window_sigma[pa.windows - 2] < 0.0005, "sigma %g",
                  pa.window_sigma[pa.windows - 2]);
    ck_assert(pa.window_t[pa.windows - 1] == 10000.0 && pa.window_sigma[pa.windows - 1] > 0.002);
    ck_assert_msg(pa.f1.converged, "%s", pa.f1.message);
    /* A5: still compacting (the drift over the last half, about 0.0017,
     * is ten of its standard errors): not saturated, rho_inf is F1's */
    ck_assert_msg(!pa.saturated && pa.drift > 4 * pa.drift_err, "drift %g +- %g", pa.drift,
                  pa.drift_err);
    ck_assert_int_eq(pa.rule, FT_RHO_INF_F1);
    ck_assert(pa.rho_inf == pa.f1.value[0]);
    /* its error: F1's, scaled by F1's Birge ratio */
    ck_assert(pa.rho_inf_err == pa.f1.error[0] * fmax(1.0, sqrt(pa.f1.chi2_dof)));
    for (size_t j = 0; j < 4; j++)
        ck_assert_msg(fabs(pa.f1.value[j] - par[j]) <= 4 * pa.f1.error[j], "%s = %g +- %g, true %g",
                      pa.f1.names[j], pa.f1.value[j], pa.f1.error[j], par[j]);
    /* A2: the late means of the constant columns, exactly */
    ck_assert(fabs(pa.R_late - 0.01) < 1e-15 && fabs(pa.phi_late - 0.5) < 1e-15);
    ck_assert(pa.R_late_err < 1e-15);
    /* A3: mobility points have t >= 1 and rho below rho_inf; F5 fitted */
    ck_assert_uint_gt(pa.mobility_points, 10);
    for (size_t k = 0; k < pa.mobility_points; k++)
        ck_assert(pa.mobility_rho[k] < pa.rho_inf);
    ck_assert_msg(pa.f5.converged, "%s", pa.f5.message);
    ck_assert_msg(fabs(pa.f5.value[2] - 1.5) < 0.3, "beta %g", pa.f5.value[2]);
    ft_point_analysis_clear(&pa);
    for (int s = 0; s < 5; s++)
        ft_trace_clear(&tr[s]);
}
END_TEST

START_TEST(A5_flat_trace_is_saturated_at_its_plateau)
{
    /* A frozen pile: rho constant per seed (0.77, 0.78, 0.79).  Every
     * drift is 0: saturated, rho_inf is the plateau, the late mean 0.78,
     * with the seeds' standard error 0.01/sqrt(3). */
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
    ck_assert_int_eq(ft_point_analyze(tr, 3, &pa), FT_OK);
    ck_assert(pa.saturated == 1 && pa.drift == 0.0 && pa.drift_err == 0.0);
    ck_assert_int_eq(pa.rule, FT_RHO_INF_PLATEAU);
    ck_assert_str_eq(ft_rho_inf_rule_name(pa.rule), "plateau");
    ck_assert_msg(fabs(pa.rho_inf - 0.78) < 1e-12, "rho_inf %.17g", pa.rho_inf);
    /* with Student's factor t68(2) = 1.3213 (gsl_cdf_tdist_Pinv(0.8413, 2);
     * scipy.stats.t.ppf gives 1.32127737): a 68.3% half-width */
    ck_assert_msg(fabs(pa.rho_inf_err - 0.01 / sqrt(3.0) * 1.3212773729) < 1e-9, "err %.10g",
                  pa.rho_inf_err);
    ck_assert_uint_eq(pa.laws_compared, 0); /* F8: constant seeds are not compared */
    ft_point_analysis_clear(&pa);
    {
        /* 2 taps: T < 8 never saturates, F1 has too few windows: the
         * point is unresolved and F5 says why */
        ft_trace few;
        ft_diag fd;
        const char *t3 = "t,rho,mu\n0,0.5,0\n1,0.6,0.1\n2,0.6,0.1\n";
        ck_assert_int_eq(ft_trace_parse(t3, strlen(t3), "few", &few, &fd), FT_OK);
        ck_assert_int_eq(ft_point_analyze(&few, 1, &pa), FT_OK);
        ck_assert(!pa.f1.converged && !pa.f5.converged && !pa.saturated);
        ck_assert(pa.rule == FT_RHO_INF_UNRESOLVED && isnan(pa.rho_inf));
        ck_assert_msg(strstr(pa.f5.message, "unresolved") != NULL, "F5: '%s'", pa.f5.message);
        ft_point_analysis_clear(&pa);
        ft_trace_clear(&few);
    }
    /* traces of different lengths are refused */
    ft_trace shorter;
    ft_diag d;
    const char *t2 = "t,rho\n0,0.5\n1,0.5\n";
    ck_assert_int_eq(ft_trace_parse(t2, strlen(t2), "s", &shorter, &d), FT_OK);
    ft_trace mix[2] = {tr[0], shorter};
    ck_assert_int_eq(ft_point_analyze(mix, 2, &pa), FT_ERR_RANGE);
    ck_assert_int_eq(ft_point_analyze(tr, 0, &pa), FT_ERR_RANGE);
    ft_trace_clear(&shorter);
    for (int s = 0; s < 3; s++)
        ft_trace_clear(&tr[s]);
}
END_TEST

START_TEST(A5_unbounded_asymptote_is_unresolved)
{
    /* A law whose asymptote lies above the ground state's density: rho_inf
     * = 1.2, drho = 0.5, B = 0.2, tau = 100, so rho(10^4) = 0.94 and still
     * rising.  Not saturated, and F1's rho_inf near 1.2 is outside
     * [rho_late, 1]: unresolved, no rho_inf (never the midpoint of 1.x),
     * F1's own estimate kept as fitted. */
    static const double par[4] = {1.2, 0.5, 0.2, 100.0};
    ft_trace tr[3];
    make_traces(par, 10000, 0.002, 11, tr, 3);
    ft_point_analysis pa;
    ck_assert_int_eq(ft_point_analyze(tr, 3, &pa), FT_OK);
    ck_assert_int_eq(pa.saturated, 0);
    ck_assert_msg(pa.rule == FT_RHO_INF_UNRESOLVED, "rule %d: %s", pa.rule, pa.f1.message);
    ck_assert(isnan(pa.rho_inf) && isnan(pa.rho_inf_err));
    ck_assert(pa.rho_late > 0.9 && pa.rho_late < 0.96);
    ck_assert_msg(pa.f1.converged && pa.f1.value[0] > 1.0, "F1 %g", pa.f1.value[0]);
    ck_assert_uint_eq(pa.mobility_points, 0);
    ck_assert(!pa.f5.converged);
    ft_point_analysis_clear(&pa);
    for (int s = 0; s < 3; s++)
        ft_trace_clear(&tr[s]);
}
END_TEST

/* Traces of the stretched exponential rho = P - D exp(-(t/tau)^b) per
 * seed, P = 0.90 + 0.01 (s - 2) and one grain's flicker (1/400) from
 * t = 6000 on in seed 0: a run that saturates. */
static void make_saturating(ft_trace *tr, size_t seeds, size_t taps, double tau, double b)
{
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    ck_assert_ptr_nonnull(g);
    gsl_rng_set(g, 5);
    for (size_t s = 0; s < seeds; s++) {
        size_t cap = (taps + 2) * 64;
        char *text = malloc(cap);
        ck_assert_ptr_nonnull(text);
        size_t n = (size_t)snprintf(text, cap, "t,rho,mu\n");
        for (size_t t = 0; t <= taps; t++) {
            double plateau = 0.90 + 0.01 * ((double)s - 2.0);
            double rho = plateau - 0.15 * exp(-pow((double)t / tau, b));
            rho = floor(rho * 400.0 + 0.5) / 400.0; /* the density of 400 sites */
            if (s == 0 && t >= 6000)
                rho += gsl_rng_uniform(g) < 0.5 ? 1.0 / 400 : 0.0;
            n += (size_t)snprintf(text + n, cap - n, "%zu,%.17g,%.17g\n", t, rho,
                                  t ? 0.1 * fabs(plateau - rho) : 0.0);
        }
        ft_diag d;
        ck_assert_int_eq(ft_trace_parse(text, n, "sat", &tr[s], &d), FT_OK);
        free(text);
    }
    gsl_rng_free(g);
}

START_TEST(A5_saturated_run_uses_its_plateau_and_F8_describes_it)
{
    /* 5 seeds that reach their plateaus by t of about 2000 (tau = 300,
     * b = 0.7), one flickering a grain apart: saturated (the flicker's
     * drift is within two of its errors), rho_inf = the late mean, the
     * seeds' mean plateau 0.90 to within the flicker's 1/800; the
     * stretched exponential, which has the plateau, describes every seed
     * better than F1 (dAIC > 2 for all five). */
    ft_trace tr[5];
    make_saturating(tr, 5, 10000, 300.0, 0.7);
    ft_point_analysis pa;
    ck_assert_int_eq(ft_point_analyze(tr, 5, &pa), FT_OK);
    ck_assert_msg(pa.saturated, "drift %g +- %g", pa.drift, pa.drift_err);
    ck_assert_int_eq(pa.rule, FT_RHO_INF_PLATEAU);
    ck_assert(pa.rho_inf == pa.rho_late && pa.rho_inf_err > pa.rho_late_err);
    ck_assert_msg(fabs(pa.rho_inf - 0.90) < 1.0 / 800 + 1e-12, "rho_inf %.6g", pa.rho_inf);
    ck_assert_uint_eq(pa.laws_compared, 5);
    ck_assert_msg(pa.f8_better == 5 && pa.median_daic > 2, "F8 better in %zu, median dAIC %g",
                  pa.f8_better, pa.median_daic);
    ck_assert_msg(pa.f8.converged && fabs(pa.f8.value[0] - 0.90) < 0.002, "F8 %g", pa.f8.value[0]);
    ck_assert(pa.f8.chi2 < pa.f1.chi2);
    ft_point_analysis_clear(&pa);
    for (int s = 0; s < 5; s++)
        ft_trace_clear(&tr[s]);
}
END_TEST

START_TEST(A2_late_means_over_the_last_tenth)
{
    /* T = 1000 taps, rho(t) = 0.5 + t / 4000 and R = t / 10^4 in seed s
     * shifted by 0.01 s: the last tenth is t = T - floor(T/10) .. T = 900
     * .. 1000 (ANALYSIS.md A2), whose mean t is 950; the seeds' mean and
     * its standard error (sd 0.01 / sqrt(3)). */
    ft_trace tr[3];
    for (int s = 0; s < 3; s++) {
        char text[96 * 1002];
        size_t n = (size_t)snprintf(text, sizeof text, "t,rho,mu,R,phi\n");
        for (int t = 0; t <= 1000; t++)
            n += (size_t)snprintf(text + n, sizeof text - n, "%d,%.17g,0.1,%.17g,0.25\n", t,
                                  0.5 + t / 4000.0 + 0.01 * s, t / 1e4);
        ft_diag d;
        ck_assert_int_eq(ft_trace_parse(text, n, "late", &tr[s], &d), FT_OK);
    }
    ft_point_analysis pa;
    ck_assert_int_eq(ft_point_analyze(tr, 3, &pa), FT_OK);
    ck_assert_msg(fabs(pa.rho_late - (0.5 + 950.0 / 4000 + 0.01)) < 1e-12, "%.17g", pa.rho_late);
    ck_assert(fabs(pa.rho_late_err - 0.01 / sqrt(3.0)) < 1e-12);
    ck_assert(fabs(pa.R_late - 0.095) < 1e-12 && pa.R_late_err < 1e-15);
    ck_assert(fabs(pa.phi_late - 0.25) < 1e-15 && fabs(pa.mu_late - 0.1) < 1e-15);
    /* A5: rho still rises by 1/16 over the last half in every seed, the
     * same in each (d_err = 0): not saturated */
    ck_assert(!pa.saturated && fabs(pa.drift - 250.0 / 4000) < 1e-9);
    ft_point_analysis_clear(&pa);
    for (int s = 0; s < 3; s++)
        ft_trace_clear(&tr[s]);
}
END_TEST

START_TEST(A3_mobility_data_are_the_windows_below_rho_inf)
{
    /* saturating traces (A5: the plateau): A3 takes the windows with t >= 1
     * whose rho lies below rho_inf, with mu's seed mean and its error */
    ft_trace tr[5];
    make_saturating(tr, 5, 10000, 300.0, 0.7);
    ft_point_analysis pa;
    ck_assert_int_eq(ft_point_analyze(tr, 5, &pa), FT_OK);
    size_t expect = 0;
    for (size_t k = 0; k < pa.windows; k++)
        expect += pa.window_t[k] >= 1.0 && pa.window_rho[k] < pa.rho_inf;
    ck_assert_uint_eq(pa.mobility_points, expect);
    ck_assert_uint_gt(expect, 10);
    for (size_t k = 0; k < pa.mobility_points; k++)
        ck_assert(pa.mobility_rho[k] < pa.rho_inf && pa.mobility_sigma[k] >= 0);
    ft_point_analysis_clear(&pa);
    for (int s = 0; s < 5; s++)
        ft_trace_clear(&tr[s]);
}
END_TEST

START_TEST(A1_one_seed_is_unweighted)
{
    static const double par[4] = {0.9, 0.15, 1.0, 10.0};
    ft_trace tr;
    make_traces(par, 3000, 0.005, 7, &tr, 1);
    ft_point_analysis pa;
    ck_assert_int_eq(ft_point_analyze(&tr, 1, &pa), FT_OK);
    ck_assert_int_eq(pa.weighted, 0);
    ck_assert(isnan(pa.window_sigma[3]) && isnan(pa.rho_late_err));
    ck_assert_msg(pa.f1.converged && fabs(pa.f1.value[0] - 0.9) <= 4 * pa.f1.error[0],
                  "rho_inf %g +- %g", pa.f1.value[0], pa.f1.error[0]);
    /* A5 with one seed: saturated only if its drift is exactly 0 */
    ck_assert(!pa.saturated && isnan(pa.drift_err));
    ft_point_analysis_clear(&pa);
    ft_trace_clear(&tr);
}
END_TEST

/* ---------------------------------------------------- sweeps (pooling) */

/* A sweep index of two boxes (L = 20, 40) x six w_c x two seeds from
 * first_seed, its traces named after the run. */
static ft_sweep_index *sweep_index(unsigned first_seed, const char *extra_col)
{
    static const double wcs[6] = {2, 4, 8, 16, 32, 64};
    char text[8192];
    size_t n = (size_t)snprintf(text, sizeof text, "run,width,w_c%s,seed,trace\n",
                                extra_col ? extra_col : "");
    size_t run = 0;
    for (int L = 20; L <= 40; L += 20)
        for (int k = 0; k < 6; k++)
            for (unsigned s = first_seed; s < first_seed + 2; s++, run++)
                n += (size_t)snprintf(text + n, sizeof text - n,
                                      "%zu,%d,%g%s,%u,runs/L%d-w%g-s%u.csv\n", run, L, wcs[k],
                                      extra_col ? ",x" : "", s, L, wcs[k], s);
    ft_sweep_index *idx = NULL;
    ft_diag d;
    ck_assert_msg(ft_sweep_index_parse(text, n, "index.csv", &idx, &d) == FT_OK, "%s", d.text);
    return idx;
}

/* The loader: a trace of the inverse-log law whose rho_inf follows F2's
 * tanh in w_c around w_c* = 0.45 L, with noise seeded by the run (the
 * folder, the trace's name): what a sweep of the model would give. */
typedef struct syn_loader {
    size_t taps;
    size_t calls;
    ft_error fail_with; /* != FT_OK: every load fails so */
} syn_loader;

static ft_error syn_load(void *ctx, size_t folder, const char *trace, ft_trace *tr, ft_diag *diag)
{
    syn_loader *sl = ctx;
    sl->calls++;
    if (sl->fail_with != FT_OK) {
        ft_diag_set(diag, sl->fail_with, trace, 0, 0, "the loader refuses");
        return sl->fail_with;
    }
    int L = 0;
    double wc = 0;
    unsigned seed = 0;
    ck_assert_int_eq(sscanf(trace, "runs/L%d-w%lg-s%u.csv", &L, &wc, &seed), 3);
    double par[4] = {0.8 + 0.05 * tanh((log(wc) - log(0.45 * L)) / 0.5), 0.1, 1.0, 1.0};
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 1000 * folder + 10 * seed + (unsigned long)L + (unsigned long)wc);
    char *text = make_trace(par, sl->taps, 0.002, g);
    gsl_rng_free(g);
    ft_error err = ft_trace_parse(text, strlen(text), trace, tr, diag);
    free(text);
    return err;
}

START_TEST(A_sweeps_pool_replicates_into_points)
{
    /* two folders of the same sweep, seeds 1-2 and 3-4: four replicates of
     * each of the 12 points */
    ft_sweep_index *idx[2] = {sweep_index(1, NULL), sweep_index(3, NULL)};
    const char *folders[2] = {"a", "b"};
    ft_sweep_analysis *a = NULL;
    ft_diag d;
    ck_assert_int_eq(ft_sweep_analysis_new((const ft_sweep_index *const *)idx, folders, 2, &a, &d),
                     FT_OK);
    ck_assert_uint_eq(ft_sweep_analysis_points(a), 12);
    ck_assert_uint_eq(ft_sweep_analysis_runs(a), 48);
    char name[128];
    ft_sweep_analysis_point_name(a, 1, name, sizeof name);
    ck_assert_str_eq(name, "width=20_w_c=4");
    for (size_t p = 0; p < 12; p++)
        ck_assert_uint_eq(ft_sweep_analysis_replicates(a, p), 4);
    /* replicates 1 to 3 only (frictris fit --seeds 1:3); three seeds, so
     * that A5's drift test (Student's t with 2 degrees) sees that these
     * traces, which follow F1's law, still compact at 3000 taps */
    syn_loader sl = {3000, 0, FT_OK};
    ck_assert_int_eq(ft_sweep_analysis_run(a, 1, 3, syn_load, &sl, &d), FT_OK);
    ck_assert_uint_eq(sl.calls, 36);
    ck_assert(ft_sweep_analysis_has_boxes(a));
    for (size_t p = 0; p < 12; p++) {
        const ft_point_analysis *pa = ft_sweep_analysis_point(a, p);
        ck_assert_uint_eq(pa->seeds, 3);
        ck_assert_uint_eq(pa->taps, 3000);
        ck_assert_msg(pa->rule == FT_RHO_INF_F1, "point %zu: %s, drift %g +- %g", p,
                      ft_rho_inf_rule_name(pa->rule), pa->drift, pa->drift_err);
    }
    /* the tables: a row per point, per box */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ck_assert_int_eq(ft_sweep_analysis_write_points(a, f), FT_OK);
    fclose(f);
    ck_assert_msg(strncmp(buf, "point,width,w_c,n_seeds,n_taps,rho_inf,", 39) == 0, "%s", buf);
    size_t rows = 0;
    for (const char *c = buf; *c; c++)
        rows += *c == '\n';
    ck_assert_uint_eq(rows, 13);
    free(buf);
    f = open_memstream(&buf, &len);
    ck_assert_int_eq(ft_sweep_analysis_write_thresholds(a, f), FT_OK);
    fclose(f);
    rows = 0;
    for (const char *c = buf; *c; c++)
        rows += *c == '\n';
    ck_assert_uint_eq(rows, 3); /* header, L = 20, L = 40 */
    /* F2 per box found w_c* = 0.45 L, the value the traces were made
     * with, within 5%: F1 extrapolates each point's rho_inf from 3000 taps
     * of a law that is still 2% below it, which biases rho_inf by about
     * 1e-3 and w_c* by a few percent (3.5% at L = 20 with these seeds) */
    const char *row = strchr(buf, '\n') + 1;
    for (int L = 20; L <= 40; L += 20, row = strchr(row, '\n') + 1) {
        char copy[512];
        snprintf(copy, sizeof copy, "%.*s", (int)(strchr(row, '\n') - row), row);
        char *cell[32];
        ck_assert_uint_eq(ft_csv_split(copy, cell, 32), 26);
        ck_assert_int_eq(atoi(cell[0]), L);
        ck_assert_str_eq(cell[1], ""); /* the sweep lists no height: the base scene's */
        double ws = strtod(cell[7], NULL);
        ck_assert_msg(fabs(ws / (0.45 * L) - 1) < 0.05, "L = %d: w_c* = %g", L, ws);
    }
    free(buf);
    /* and F3 their growth with L (the same 5%) */
    f = open_memstream(&buf, &len);
    ck_assert_int_eq(ft_sweep_analysis_write_summary(a, f), FT_OK);
    fclose(f);
    ck_assert_msg(strstr(buf, "boxes_with_wc_star 2\n") != NULL, "%s", buf);
    const char *slope = strstr(buf, "F3_slope_origin ");
    ck_assert_ptr_nonnull(slope);
    ck_assert_msg(fabs(strtod(slope + 16, NULL) / 0.45 - 1) < 0.05, "%s", buf);
    free(buf);
    /* once only: a second run is refused, and the first's results stay */
    ck_assert_int_eq(ft_sweep_analysis_run(a, 0, 0, syn_load, &sl, &d), FT_ERR_STATE);
    ck_assert_str_eq(d.text, "the sweep analysis has run already");
    ck_assert_uint_eq(ft_sweep_analysis_point(a, 0)->seeds, 3);
    ft_sweep_analysis_free(a);
    ft_sweep_analysis_free(NULL);
    ft_sweep_index_free(idx[0]);
    ft_sweep_index_free(idx[1]);
}
END_TEST

START_TEST(A_sweeps_refuse_what_cannot_be_pooled)
{
    ft_sweep_analysis *a = (ft_sweep_analysis *)&a;
    ft_diag d;
    /* the same seeds in two folders: a replicate twice */
    ft_sweep_index *same[2] = {sweep_index(1, NULL), sweep_index(1, NULL)};
    const char *folders[2] = {"a", "b"};
    ck_assert_int_eq(ft_sweep_analysis_new((const ft_sweep_index *const *)same, folders, 2, &a, &d),
                     FT_ERR_RANGE);
    ck_assert_ptr_null(a);
    ck_assert_ptr_nonnull(strstr(d.text, "seed"));
    /* indexes of different sweeps (other columns) */
    ft_sweep_index *other[2] = {sweep_index(1, NULL), sweep_index(3, ",q")};
    ck_assert_int_eq(
        ft_sweep_analysis_new((const ft_sweep_index *const *)other, folders, 2, &a, &d),
        FT_ERR_SYNTAX);
    ck_assert_ptr_null(a);
    ck_assert_int_eq(
        ft_sweep_analysis_new((const ft_sweep_index *const *)other, folders, 0, &a, &d),
        FT_ERR_ARG);
    /* a loader's error comes back with its diagnostic; replicates that
     * a point does not have are refused */
    ck_assert_int_eq(ft_sweep_analysis_new((const ft_sweep_index *const *)same, folders, 1, &a, &d),
                     FT_OK);
    syn_loader fail = {50, 0, FT_ERR_IO};
    ck_assert_int_eq(ft_sweep_analysis_run(a, 0, 0, syn_load, &fail, &d), FT_ERR_IO);
    ck_assert_str_eq(d.text, "the loader refuses");
    ft_sweep_analysis_free(a);
    ck_assert_int_eq(ft_sweep_analysis_new((const ft_sweep_index *const *)same, folders, 1, &a, &d),
                     FT_OK);
    syn_loader ok = {50, 0, FT_OK};
    ck_assert_int_eq(ft_sweep_analysis_run(a, 1, 5, syn_load, &ok, &d), FT_ERR_RANGE);
    ft_sweep_analysis_free(a);
    for (int k = 0; k < 2; k++) {
        ft_sweep_index_free(same[k]);
        ft_sweep_index_free(other[k]);
    }
}
END_TEST

/* ---------------------------------- sweeps: D, A6, F4's floor, the rise */

/* Boxes L = 20, 40 x w_c = 2 ... 64, inf x 3 seeds (traces "runs/L-w-s.csv",
 * w_c = inf written "inf"). */
#define DUP_WC 10
static ft_sweep_index *sweep_index_inf(void)
{
    static const char *const wcs[DUP_WC] = {"2", "3", "4", "6", "8", "12", "16", "32", "64", "inf"};
    char text[8192];
    size_t n = (size_t)snprintf(text, sizeof text, "run,width,w_c,seed,trace\n"), run = 0;
    for (int L = 20; L <= 40; L += 20)
        for (int k = 0; k < DUP_WC; k++)
            for (unsigned s = 1; s <= 3; s++, run++)
                n += (size_t)snprintf(text + n, sizeof text - n, "%zu,%d,%s,%u,runs/%d-%s-%u.csv\n",
                                      run, L, wcs[k], s, L, wcs[k], s);
    ft_sweep_index *idx = NULL;
    ft_diag d;
    ck_assert_msg(ft_sweep_index_parse(text, n, "index.csv", &idx, &d) == FT_OK, "%s", d.text);
    return idx;
}

/* Saturating traces whose plateau follows F2's tanh around w_c* = 0.45 L;
 * from w_c = 32 on nothing freezes: phi = 0 and the run is the w_c = inf
 * run of its seed (the same noise), so those points are duplicates (D) —
 * except w_c = 32 at L = 40, whose phi is made 0.01 at one tap (a grain
 * frozen once: not provably the same runs).  R: 0.02 below w_c = 16,
 * exactly 0 from 16 on. */
static ft_error dup_load(void *ctx, size_t folder, const char *trace, ft_trace *tr, ft_diag *diag)
{
    (void)ctx, (void)folder;
    int L = 0;
    char w[8] = "";
    unsigned seed = 0;
    ck_assert_int_eq(sscanf(trace, "runs/%d-%7[^-]-%u.csv", &L, w, &seed), 3);
    double wc = strcmp(w, "inf") == 0 ? INFINITY : strtod(w, NULL);
    bool tetris = wc >= 32;
    double x = tetris ? INFINITY : wc / (0.45 * L);
    double plateau = 0.85 + 0.08 * (isinf(x) ? 1.0 : tanh(log(x) / 0.5));
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 100 * seed + (unsigned long)L + (tetris ? 0 : (unsigned long)wc * 7));
    size_t taps = 2000, cap = (taps + 2) * 96;
    char *text = malloc(cap);
    ck_assert_ptr_nonnull(text);
    size_t n = (size_t)snprintf(text, cap, "t,rho,mu,R,phi,N\n");
    double p_seed = plateau + 0.01 * gsl_ran_gaussian(g, 1.0);
    for (size_t t = 0; t <= taps; t++) {
        double rho = p_seed - 0.1 * exp(-(double)t / 50.0) + 0.001 * gsl_ran_gaussian(g, 1.0);
        double phi = tetris ? 0.0 : 0.3;
        if (L == 40 && wc == 32 && t == 7)
            phi = 0.01;
        double R = wc < 16 ? 0.02 + 0.001 * gsl_rng_uniform(g) : 0.0;
        n += (size_t)snprintf(text + n, cap - n, "%zu,%.17g,%.17g,%.17g,%g,%d\n", t, rho,
                              t ? 0.05 * exp(-(double)t / 50.0) : 0.0, R, phi, L * L * 3 / 8);
    }
    gsl_rng_free(g);
    ft_error err = ft_trace_parse(text, n, trace, tr, diag);
    free(text);
    return err;
}

/* The text a table writer of a makes. */
static char *table_text(ft_error (*write)(const ft_sweep_analysis *, FILE *),
                        const ft_sweep_analysis *a)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(write(a, f), FT_OK);
    fclose(f);
    return buf;
}

static ft_sweep_analysis *dup_analysis(ft_sweep_index **idx)
{
    *idx = sweep_index_inf();
    const char *folders[1] = {"a"};
    ft_sweep_analysis *a = NULL;
    ft_diag d;
    ck_assert_int_eq(ft_sweep_analysis_new((const ft_sweep_index *const *)idx, folders, 1, &a, &d),
                     FT_OK);
    ck_assert_int_eq(ft_sweep_analysis_run(a, 0, 0, dup_load, NULL, &d), FT_OK);
    return a;
}

START_TEST(D_duplicates_of_the_tetris_limit_are_counted_once)
{
    ft_sweep_index *idx;
    ft_sweep_analysis *a = dup_analysis(&idx);
    ck_assert_uint_eq(ft_sweep_analysis_points(a), 2 * DUP_WC);
    /* points in index order: L = 20 w_c 2 ... 64, inf, then L = 40 */
    static const int dup[2 * DUP_WC] = {0, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0};
    for (size_t p = 0; p < 2 * DUP_WC; p++)
        ck_assert_msg(ft_sweep_analysis_point_duplicate(a, p) == dup[p], "point %zu", p);
    char *pts = table_text(ft_sweep_analysis_write_points, a);
    ck_assert_ptr_nonnull(strstr(pts, ",rho_inf_rule,saturated,drift,drift_err,duplicate,"));
    free(pts);
    /* F2 leaves the duplicates out: at most 7 points at L = 20 (2 ... 16)
     * and 8 at L = 40 (32 is no duplicate); A5 may leave one or two more
     * out (a stationary run is called unsaturated 5% of the time) */
    char *th = table_text(ft_sweep_analysis_write_thresholds, a);
    for (int L = 20; L <= 40; L += 20) {
        char key[16];
        snprintf(key, sizeof key, "\n%d,,", L);
        const char *row = strstr(th, key);
        ck_assert_ptr_nonnull(row);
        int n = atoi(row + strlen(key));
        ck_assert_msg(n >= 5 && n <= (L == 20 ? 7 : 8), "L = %d: F2 took %d points", L, n);
    }
    free(th);
    char *sum = table_text(ft_sweep_analysis_write_summary, a);
    ck_assert_msg(strstr(sum, "duplicates 3\n") != NULL, "%s", sum);
    /* F4: the points of 1 <= x <= 3 with R = 0 in every seed (w_c >= 16)
     * have R_late_err = 0: floored at the least positive error, never a
     * reason to drop every weight (ANALYSIS.md F4) */
    const char *fl = strstr(sum, "F4_floored "), *fw = strstr(sum, "F4_weighted ");
    ck_assert_ptr_nonnull(fl);
    ck_assert_ptr_nonnull(fw);
    ck_assert_msg(atoi(fl + 11) >= 1 && atoi(fw + 12) == 1, "%s", sum);
    free(sum);
    ft_sweep_analysis_free(a);
    ft_sweep_index_free(idx);
}
END_TEST

START_TEST(A6_bootstrap_of_a_sweep)
{
    ft_sweep_index *idx;
    ft_sweep_analysis *a = dup_analysis(&idx);
    ft_diag d;
    ck_assert_int_eq(ft_sweep_analysis_bootstrap(a, 1, 1, &d), FT_ERR_RANGE);
    ck_assert_int_eq(ft_sweep_analysis_bootstrap(a, 20, 0, &d), FT_ERR_RANGE);
    char *before = table_text(ft_sweep_analysis_write_points, a);
    ck_assert_int_eq(ft_sweep_analysis_bootstrap(a, 50, 7, &d), FT_OK);
    ck_assert_int_eq(ft_sweep_analysis_bootstrap(a, 50, 7, &d), FT_ERR_STATE);
    char *after = table_text(ft_sweep_analysis_write_points, a);
    ck_assert_str_ne(before, after); /* the bootstrap's columns are filled */
    /* every rho_inf of a saturated point is resampled (3 seeds: 10
     * multisets): 50 values, its 16-84% interval around the estimate */
    ck_assert_msg(strstr(after, ",50,") != NULL, "%s", after);
    char *th = table_text(ft_sweep_analysis_write_thresholds, a);
    /* L = 40: w_c* near 0.45 L = 18 and its reported error at least the
     * scaled fit error */
    const char *row = strstr(th, "\n40,,");
    ck_assert_ptr_nonnull(row);
    char copy[1024];
    snprintf(copy, sizeof copy, "%.*s", (int)(strchr(row + 1, '\n') - row - 1), row + 1);
    char *cell[32];
    ck_assert_uint_eq(ft_csv_split(copy, cell, 32), 26);
    double ws = strtod(cell[7], NULL), fit = strtod(cell[8], NULL), c2 = strtod(cell[11], NULL),
           rep = strtod(cell[12], NULL), lo = strtod(cell[14], NULL), hi = strtod(cell[15], NULL);
    ck_assert_msg(fabs(ws / 18.0 - 1) < 0.25, "w_c* %g", ws);
    ck_assert_msg(rep >= fit * fmax(1.0, sqrt(c2)) - 1e-12 && rep >= 0.5 * (hi - lo) - 1e-12,
                  "reported %g, fit %g (chi2/dof %g), bootstrap %g .. %g", rep, fit, c2, lo, hi);
    ck_assert_msg(atoi(cell[16]) >= 45, "F2 on %s of 50 resamples", cell[16]); /* a few fail */
    free(th);
    /* the same seed gives the same tables, bit for bit */
    ft_sweep_index *idx2;
    ft_sweep_analysis *b = dup_analysis(&idx2);
    ck_assert_int_eq(ft_sweep_analysis_bootstrap(b, 50, 7, &d), FT_OK);
    char *again = table_text(ft_sweep_analysis_write_points, b);
    ck_assert_str_eq(after, again);
    free(before);
    free(after);
    free(again);
    ft_sweep_analysis_free(b);
    ft_sweep_index_free(idx2);
    /* not run yet: refused */
    const char *folders[1] = {"a"};
    ck_assert_int_eq(ft_sweep_analysis_new((const ft_sweep_index *const *)&idx, folders, 1, &b, &d),
                     FT_OK);
    ck_assert_int_eq(ft_sweep_analysis_bootstrap(b, 50, 7, &d), FT_ERR_STATE);
    ft_sweep_analysis_free(b);
    ft_sweep_analysis_free(a);
    ft_sweep_index_free(idx);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("analysis (A1-A3)");
    TCase *tc = tcase_create("analysis");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, A_trace_parse);
    tcase_add_test(tc, A1_windows_and_F1_recover_the_law);
    tcase_add_test(tc, A5_flat_trace_is_saturated_at_its_plateau);
    tcase_add_test(tc, A5_unbounded_asymptote_is_unresolved);
    tcase_add_test(tc, A5_saturated_run_uses_its_plateau_and_F8_describes_it);
    tcase_add_test(tc, A1_one_seed_is_unweighted);
    tcase_add_test(tc, A2_late_means_over_the_last_tenth);
    tcase_add_test(tc, A3_mobility_data_are_the_windows_below_rho_inf);
    tcase_add_test(tc, A_sweeps_pool_replicates_into_points);
    tcase_add_test(tc, A_sweeps_refuse_what_cannot_be_pooled);
    tcase_add_test(tc, D_duplicates_of_the_tetris_limit_are_counted_once);
    tcase_add_test(tc, A6_bootstrap_of_a_sweep);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
