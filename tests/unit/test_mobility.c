/* test_mobility.c - the bootstrap over seeds (spec/ANALYSIS.md A4) and the
 * mobility's sensitivity (F6) on synthetic data with known answers.
 *
 * Synthetic points: each seed's rho(t) follows F1 exactly (rho_inf = 0.9,
 * drho = 0.15, B = 0.5, tau = 5) plus, for noisy points, Gaussian noise of
 * sd 0.004 a tap; mu(t) = mu_0 + c (rho_inf - rho(t))^beta with mu_0 =
 * 0.01, c = 30, beta = 2, plus noise of sd 0.003 a tap (GSL's mt19937,
 * fixed seeds, printed on failure). */
#include "support.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double F1_TRUTH[4] = {0.9, 0.15, 0.5, 5.0};
static const double F5_TRUTH[3] = {0.01, 30.0, 2.0};

/* A synthetic seed of taps + 1 observations; noise sds rho_sd, mu_sd (0:
 * exact), drawn from rng (may be NULL when both are 0).  mu_pile is mu
 * scaled by 1/2 when pile, else not recorded (NaN). */
static ft_trace synthetic(size_t taps, double rho_sd, double mu_sd, gsl_rng *rng, int pile)
{
    ft_trace tr = {0};
    size_t n = taps + 1;
    tr.n = n;
    tr.t = malloc(n * sizeof(double));
    tr.rho = malloc(n * sizeof(double));
    tr.mu = malloc(n * sizeof(double));
    tr.R = malloc(n * sizeof(double));
    tr.phi = malloc(n * sizeof(double));
    tr.mu_pile = malloc(n * sizeof(double));
    ck_assert(tr.t && tr.rho && tr.mu && tr.R && tr.phi && tr.mu_pile);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i;
        double rho = ft_fit_inverse_log_at(F1_TRUTH, t);
        double mu = F5_TRUTH[0] + F5_TRUTH[1] * pow(F1_TRUTH[0] - rho, F5_TRUTH[2]);
        if (rho_sd > 0)
            rho += gsl_ran_gaussian(rng, rho_sd);
        if (mu_sd > 0)
            mu += gsl_ran_gaussian(rng, mu_sd);
        tr.t[i] = t;
        tr.rho[i] = rho;
        tr.mu[i] = i == 0 ? 0.0 : mu;
        tr.R[i] = tr.phi[i] = 0.0;
        tr.mu_pile[i] = pile ? 0.5 * tr.mu[i] : NAN;
    }
    return tr;
}

/* ------------------------------------------------------------ A4 */

typedef struct mean_ctx {
    const double *x;
} mean_ctx;

static ft_error mean_of(void *ctx, const size_t *pick, size_t n, double *value)
{
    const mean_ctx *m = ctx;
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += m->x[pick[i]];
    value[0] = s / (double)n;
    value[1] = pick[0] == 0 ? NAN : 1.0; /* finite in the resamples not starting with unit 0 */
    return FT_OK;
}

static ft_error fails(void *ctx, const size_t *pick, size_t n, double *value)
{
    (void)ctx, (void)pick, (void)n, (void)value;
    return FT_ERR_NOMEM;
}

START_TEST(A4_bootstrap_known_answers)
{
    ft_bootstrap_summary s[2];
    double one = 0.25;
    mean_ctx m = {&one};
    ck_assert_int_eq(ft_bootstrap(1, 2, 10, 1, mean_of, &m, s), FT_OK);
    /* one unit: every resample is the data; value 1 is NaN in all of them */
    ck_assert(s[0].median == 0.25 && s[0].lo == 0.25 && s[0].hi == 0.25);
    ck_assert_uint_eq(s[0].fitted, 10);
    ck_assert_uint_eq(s[1].fitted, 0);
    ck_assert(isnan(s[1].median) && isnan(s[1].lo) && isnan(s[1].hi));
    /* {0, 1}: the mean of two picks is 0, 1/2, 1 with probabilities 1/4,
     * 1/2, 1/4, so the 16% quantile is 0, the median 1/2 and the 84%
     * quantile 1 (of 4000 resamples, a count off by 0.09 x 4000 = 360 from
     * its mean, over 11 sd, would be needed to move them) */
    double two[2] = {0.0, 1.0};
    m.x = two;
    ck_assert_int_eq(ft_bootstrap(2, 2, 4000, 7, mean_of, &m, s), FT_OK);
    ck_assert(s[0].lo == 0.0 && s[0].median == 0.5 && s[0].hi == 1.0);
    ck_assert(s[1].fitted > 1800 && s[1].fitted < 2200); /* about half: pick[0] = 1 */
    /* the same seed gives the same summary; refusals */
    ft_bootstrap_summary again[2];
    ck_assert_int_eq(ft_bootstrap(2, 2, 4000, 7, mean_of, &m, again), FT_OK);
    ck_assert(memcmp(s, again, sizeof s) == 0);
    ck_assert_int_eq(ft_bootstrap(0, 2, 10, 1, mean_of, &m, s), FT_ERR_RANGE);
    ck_assert_int_eq(ft_bootstrap(2, 0, 10, 1, mean_of, &m, s), FT_ERR_RANGE);
    ck_assert_int_eq(ft_bootstrap(2, 2, 1, 1, mean_of, &m, s), FT_ERR_RANGE);
    ck_assert_int_eq(ft_bootstrap(2, 2, 10, 1, fails, &m, s), FT_ERR_NOMEM);
}
END_TEST

/* The coverage of A4's 68% interval: 200 synthetic data sets of 40 normal
 * values (mean 0.3, sd 1), each bootstrapped 400 times; the interval
 * [lo, hi] of the mean must contain 0.3 in 68.3% +- 5% of them (the issue's
 * bound).  The binomial sd of a coverage over 200 trials is
 * sqrt(0.683 x 0.317 / 200) = 3.3%, and the percentile interval of a mean
 * of 40 is narrower than the truth's by sqrt(39/40), which lowers its
 * coverage by about 0.6%: the bound is 1.5 binomial sd wide.  The seed is
 * fixed; the coverage is printed. */
START_TEST(A4_bootstrap_coverage_of_the_mean)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 20261223);
    size_t hits = 0, trials = 200;
    double x[40];
    for (size_t k = 0; k < trials; k++) {
        for (size_t i = 0; i < 40; i++)
            x[i] = 0.3 + gsl_ran_gaussian(rng, 1.0);
        mean_ctx m = {x};
        ft_bootstrap_summary s[2];
        ck_assert_int_eq(ft_bootstrap(40, 2, 400, 1000 + k, mean_of, &m, s), FT_OK);
        hits += s[0].lo <= 0.3 && 0.3 <= s[0].hi;
    }
    double coverage = (double)hits / (double)trials;
    printf("A4 coverage of the mean's 68%% interval: %.3f (seed 20261223)\n", coverage);
    ck_assert_msg(fabs(coverage - 0.6827) <= 0.05, "coverage %.3f (seed 20261223)", coverage);
    gsl_rng_free(rng);
}
END_TEST

/* ------------------------------------------------------------ F6 */

static const ft_mobility_choice *choice_named(const char *name)
{
    const ft_mobility_choice *ch;
    size_t n = ft_mobility_choices(&ch);
    for (size_t c = 0; c < n; c++)
        if (strcmp(ch[c].name, name) == 0)
            return &ch[c];
    ck_abort_msg("no choice %s", name);
    return NULL;
}

START_TEST(F6_the_choices)
{
    const ft_mobility_choice *ch;
    size_t n = ft_mobility_choices(&ch);
    ck_assert_uint_eq(n, 9);
    /* A3 first: windows from t = 1, R12's mu, F1's rho_inf */
    ck_assert_str_eq(ch[0].name, "A3");
    ck_assert(ch[0].t_min == 1.0 && ch[0].data == FT_MOBILITY_WINDOWS && !ch[0].pile &&
              !ch[0].free_rho_inf);
    /* each other choice changes one thing: the windows' t_min, the pairs,
     * mu's region or rho_inf */
    for (size_t c = 1; c < n; c++) {
        int changes = (ch[c].t_min != 1.0) + (ch[c].data != FT_MOBILITY_WINDOWS) + ch[c].pile +
                      ch[c].free_rho_inf;
        ck_assert_msg(changes == 1, "choice %s changes %d things", ch[c].name, changes);
    }
    ck_assert(choice_named("t>=300")->t_min == 300.0);
}
END_TEST

/* Exact synthetic data: every choice gives F5's parameters back.  Windows
 * and bins average mu over a range of rho, and mu is convex in rho, so the
 * mean of mu lies above the law at the mean rho; F1's rho_inf comes from
 * windowed rho, off the law by its curvature over a window, and every
 * choice but the free one uses it.  So: windows (a tenth of a decade of t
 * each) and raw taps to 0.3% (measured: 0.03% and 0.07%), bins (a
 * twentieth of the range of rho) to 2%.  rho_inf free comes back too;
 * mu_pile, mu / 2 in these traces, gives c / 2. */
START_TEST(F6_known_answers_on_exact_data)
{
    ft_trace tr[3];
    for (size_t s = 0; s < 3; s++)
        tr[s] = synthetic(3000, 0, 0, NULL, 1);
    const ft_mobility_choice *ch;
    size_t n = ft_mobility_choices(&ch);
    ft_mobility_estimate est[9];
    ck_assert_int_eq(ft_mobility_study(tr, 3, ch, n, 20, 1, est), FT_OK);
    for (size_t c = 0; c < n; c++) {
        const ft_mobility_estimate *e = &est[c];
        ck_assert_msg(e->fit.converged, "%s: %s", ch[c].name, e->fit.message);
        double tol = ch[c].data == FT_MOBILITY_RHO_BINS ? 0.02 : 3e-3;
        double c_true = ch[c].pile ? 0.5 * F5_TRUTH[1] : F5_TRUTH[1];
        ck_assert_msg(fabs(e->fit.value[2] - F5_TRUTH[2]) < tol * F5_TRUTH[2], "%s: beta = %.9g",
                      ch[c].name, e->fit.value[2]);
        ck_assert_msg(fabs(e->fit.value[1] - c_true) < 5 * tol * c_true, "%s: c = %.9g", ch[c].name,
                      e->fit.value[1]);
        /* F1's and the free fit's rho_inf, from windowed data: 5e-4
         * (measured: 1e-6 and 1.4e-4) */
        ck_assert_msg(fabs(e->rho_inf - F1_TRUTH[0]) < 5e-4, "%s: rho_inf = %.9g", ch[c].name,
                      e->rho_inf);
        /* identical seeds: every resample is the data, so the band is the point */
        ck_assert_uint_eq(e->param[2].fitted, 20);
        ck_assert(fabs(e->param[2].lo - e->fit.value[2]) < 1e-9 &&
                  fabs(e->param[2].hi - e->fit.value[2]) < 1e-9);
        ck_assert(e->points > 3);
    }
    for (size_t s = 0; s < 3; s++)
        ft_trace_clear(&tr[s]);
}
END_TEST

/* A3's choice is the point's F5, bit for bit: the same windows, the same
 * rho_inf and the same fit. */
START_TEST(F6_A3_is_the_points_F5)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 11);
    ft_trace tr[5];
    for (size_t s = 0; s < 5; s++)
        tr[s] = synthetic(2000, 0.004, 0.003, rng, 0);
    ft_point_analysis pa;
    ck_assert_int_eq(ft_point_analyze(tr, 5, &pa), FT_OK);
    ck_assert(pa.f5.converged);
    ft_mobility_estimate est[2];
    const ft_mobility_choice pair[2] = {*choice_named("A3"), *choice_named("mu_pile")};
    ck_assert_int_eq(ft_mobility_study(tr, 5, pair, 2, 50, 3, est), FT_OK);
    for (size_t j = 0; j < 3; j++)
        ck_assert(est[0].fit.value[j] == pa.f5.value[j] && est[0].fit.error[j] == pa.f5.error[j]);
    ck_assert(est[0].rho_inf == pa.f1.value[0]);
    ck_assert_uint_eq(est[0].points, pa.mobility_points);
    /* the band holds the estimate, and comes from the 50 resamples */
    ck_assert(est[0].param[2].lo <= est[0].fit.value[2] &&
              est[0].fit.value[2] <= est[0].param[2].hi);
    ck_assert(est[0].param[2].fitted > 40);
    /* mu_pile not recorded: that choice says so, and the study goes on */
    ck_assert(!est[1].fit.converged);
    ck_assert_str_eq(est[1].fit.message, "the traces do not record mu_pile");
    ck_assert_uint_eq(est[1].param[2].fitted, 0);
    ft_point_analysis_clear(&pa);
    for (size_t s = 0; s < 5; s++)
        ft_trace_clear(&tr[s]);
    gsl_rng_free(rng);
}
END_TEST

START_TEST(F6_refusals)
{
    ft_trace tr[2];
    tr[0] = synthetic(100, 0, 0, NULL, 0);
    tr[1] = synthetic(101, 0, 0, NULL, 0);
    const ft_mobility_choice *ch;
    size_t n = ft_mobility_choices(&ch);
    ft_mobility_estimate est[9];
    ck_assert_int_eq(ft_mobility_study(tr, 0, ch, n, 10, 1, est), FT_ERR_RANGE);
    ck_assert_int_eq(ft_mobility_study(tr, 2, ch, 0, 10, 1, est), FT_ERR_RANGE);
    ck_assert_int_eq(ft_mobility_study(tr, 2, ch, n, 10, 1, est), FT_ERR_RANGE);
    ck_assert_int_eq(ft_mobility_study(tr, 1, ch, n, 1, 1, est), FT_ERR_RANGE);
    /* a frozen point: rho constant in both seeds, F1 flat (A1), so rho_inf
     * is 0.75 and no window lies below it */
    ft_trace_clear(&tr[1]);
    tr[1] = synthetic(100, 0, 0, NULL, 0);
    for (size_t s = 0; s < 2; s++)
        for (size_t i = 0; i < tr[s].n; i++)
            tr[s].rho[i] = 0.75;
    ck_assert_int_eq(ft_mobility_study(tr, 2, ch, 1, 10, 1, est), FT_OK);
    ck_assert(!est[0].fit.converged);
    ck_assert_uint_eq(est[0].points, 0);
    ft_trace_clear(&tr[0]);
    ft_trace_clear(&tr[1]);
}
END_TEST

/* ft_fit_mobility_free on exact data gives every parameter back, rho_inf
 * included; fewer than 4 distinct rho are refused. */
START_TEST(F6_free_rho_inf_fit)
{
    double rho[30], mu[30];
    for (size_t i = 0; i < 30; i++) {
        rho[i] = 0.75 + 0.004 * (double)i;
        mu[i] = F5_TRUTH[0] + F5_TRUTH[1] * pow(F1_TRUTH[0] - rho[i], F5_TRUTH[2]);
    }
    ft_fit_result r;
    ck_assert_int_eq(ft_fit_mobility_free(rho, mu, NULL, 30, &r), FT_OK);
    ck_assert(fabs(r.value[2] - 2.0) < 1e-6 && fabs(r.value[3] - 0.9) < 1e-7);
    ck_assert(fabs(r.value[1] - 30.0) < 1e-4 && fabs(r.value[0] - 0.01) < 1e-7);
    ck_assert_str_eq(r.names[3], "rho_inf");
    for (size_t i = 0; i < 30; i++)
        rho[i] = 0.75 + 0.01 * (double)(i % 3);
    ck_assert_int_eq(ft_fit_mobility_free(rho, mu, NULL, 30, &r), FT_ERR_RANGE);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("bootstrap (A4) and mobility (F6)");
    TCase *tc = tcase_create("mobility");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, A4_bootstrap_known_answers);
    tcase_add_test(tc, A4_bootstrap_coverage_of_the_mean);
    tcase_add_test(tc, F6_the_choices);
    tcase_add_test(tc, F6_known_answers_on_exact_data);
    tcase_add_test(tc, F6_A3_is_the_points_F5);
    tcase_add_test(tc, F6_refusals);
    tcase_add_test(tc, F6_free_rho_inf_fit);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
