/* test_plan.c - the planner's law (analysis.h, "planning"; spec/ANALYSIS.md,
 * "Planning") on synthetic standard errors with known a, alpha and gamma.
 *
 * The grid is tests/accuracy.sh's: T = 1000, 3000, 10^4 taps; S = 1, 2, 3,
 * 4, 6 seeds with n = 12 / S groups (the rows with n >= 2).  Checks:
 *  - noise-free sd (SE times exp(b(n)), the mean of ln(sd / SE) of the noise
 *    model): a, alpha, gamma come back to 1e-9 (the fit is linear in logs:
 *    only rounding separates them);
 *  - one noisy data set per noise model (log-normal with variance
 *    1 / (2 (n - 1)); the sample sd of n normal estimates): every parameter
 *    within 4 standard errors;
 *  - R = 400 noisy replicates (fixed seeds, the failing seed printed): the
 *    pulls z = (estimate - truth) / error of ln a, gamma (and alpha) have
 *    |mean| < 4 / sqrt(R) = 0.2 (4 sigma of a mean of R unit normals) and
 *    sd in [0.85, 1.15] (the sd of a sample sd of R = 400 normals is
 *    1 / sqrt(2R) = 0.035: the band is 4.2 sigma).  The estimator is linear
 *    in ln sd and the noise model's mean is removed exactly, so the pulls
 *    are unbiased with unit variance also for the skewed chi case;
 *  - the inversion: the plan's SE <= target, at S - 1 > target (S > 2), and
 *    no cheaper (S, T) of the rule reaches the target (brute force);
 *  - the bias rule on rows of known bias (0.04, 0.004, 0 at T = 1000,
 *    3000, 10^4): the T it picks for targets on either side of 2 |bias|,
 *    mixed widths, T a law did not measure, T given, the largest S's bias
 *    taken, the pairs' weights;
 *  - refusals: FT_ERR_RANGE for a target <= 0, no rows, too few or
 *    degenerate rows, widths outside the data; FT_ERR_ARG for NULL. */
#include "support.h"

#include "frictris/analysis.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <string.h>

static const double taps_grid[] = {1000, 3000, 10000};
static const double seeds_grid[] = {1, 2, 3, 4, 6};
#define N_ROWS 15
#define TRUE_LN_A (-3.5)
#define TRUE_GAMMA 0.3

/* The mean of ln(sd / SE) for n groups (the library's, recomputed here by
 * direct sums: psi(k/2) from psi(1/2) or psi(1)). */
static double bias_of(ft_plan_noise noise, double n)
{
    if (noise == FT_PLAN_LOGNORMAL)
        return 0.0;
    double k = n - 1.0,
           psi = fmod(k, 2.0) == 0.0 ? -0.57721566490153286 : -0.57721566490153286 - 2.0 * log(2.0);
    for (double x = fmod(k, 2.0) == 0.0 ? 1.0 : 0.5; x < k / 2.0 - 0.25; x += 1.0)
        psi += 1.0 / x;
    return 0.5 * (psi + log(2.0 / k));
}

static double true_se(double alpha, double s, double t)
{
    return exp(TRUE_LN_A - alpha * log(s) - TRUE_GAMMA * log(t / 1e4));
}

/* The grid's rows; rng NULL: noise-free (sd = SE exp(b(n))). */
static void make_rows(ft_plan_row *rows, double alpha, ft_plan_noise noise, gsl_rng *rng)
{
    size_t k = 0;
    for (size_t i = 0; i < 3; i++)
        for (size_t j = 0; j < 5; j++, k++) {
            double s = seeds_grid[j], t = taps_grid[i], n = floor(12.0 / s);
            double se = true_se(alpha, s, t), sd;
            if (rng == NULL)
                sd = se * exp(bias_of(noise, n));
            else if (noise == FT_PLAN_LOGNORMAL)
                sd = se * exp(gsl_ran_gaussian(rng, sqrt(1.0 / (2.0 * (n - 1.0)))));
            else
                sd = se * sqrt(gsl_ran_chisq(rng, n - 1.0) / (n - 1.0));
            rows[k] = (ft_plan_row){s, t, n, sd, 0.0, 0.0};
        }
}

START_TEST(plan_noise_free_gives_the_law_back)
{
    for (int noise = 0; noise < 2; noise++)
        for (int fit_alpha = 0; fit_alpha < 2; fit_alpha++) {
            double alpha = fit_alpha ? 0.62 : 0.5;
            ft_plan_row rows[N_ROWS];
            make_rows(rows, alpha, (ft_plan_noise)noise, NULL);
            ft_plan_law law;
            ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, fit_alpha, (ft_plan_noise)noise, &law),
                             FT_OK);
            ck_assert_double_eq_tol(law.theta[0], TRUE_LN_A, 1e-9);
            ck_assert_double_eq_tol(law.theta[1], alpha, 1e-9);
            ck_assert_double_eq_tol(law.theta[2], TRUE_GAMMA, 1e-9);
            ck_assert_double_eq_tol(law.chi2, 0.0, 1e-12);
            ck_assert_double_eq(law.scale, 1.0);
            ck_assert_uint_eq(law.rows, N_ROWS);
            ck_assert_uint_eq(law.dof, N_ROWS - (fit_alpha ? 3u : 2u));
            ck_assert_double_eq(law.taps_min, 1000.0);
            ck_assert_double_eq(law.taps_max, 10000.0);
            ck_assert_double_eq(law.seeds_max, 6.0);
            ck_assert(law.cov[0][0] > 0.0 && law.cov[2][2] > 0.0);
            ck_assert(fit_alpha ? law.cov[1][1] > 0.0 : law.cov[1][1] == 0.0);
            double se, sig;
            ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, 20.0, 5000.0, &se, &sig), FT_OK);
            ck_assert_double_eq_tol(se / true_se(alpha, 20.0, 5000.0), 1.0, 1e-9);
        }
}
END_TEST

/* Fits one replicate; returns its pulls of ln a, alpha, gamma in z. */
static void pulls_of(gsl_rng *rng, int fit_alpha, ft_plan_noise noise, double *z)
{
    double alpha = fit_alpha ? 0.62 : 0.5;
    ft_plan_row rows[N_ROWS];
    make_rows(rows, alpha, noise, rng);
    ft_plan_law law;
    ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, fit_alpha, noise, &law), FT_OK);
    const double truth[3] = {TRUE_LN_A, alpha, TRUE_GAMMA};
    for (size_t j = 0; j < 3; j++)
        z[j] = law.cov[j][j] > 0.0 ? (law.theta[j] - truth[j]) / sqrt(law.cov[j][j]) : 0.0;
}

START_TEST(plan_noisy_data_within_four_errors)
{
    for (int noise = 0; noise < 2; noise++)
        for (int fit_alpha = 0; fit_alpha < 2; fit_alpha++) {
            gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
            unsigned long seed = 1000u + (unsigned long)(2 * noise + fit_alpha);
            gsl_rng_set(rng, seed);
            double z[3];
            pulls_of(rng, fit_alpha, (ft_plan_noise)noise, z);
            for (size_t j = 0; j < 3; j++)
                ck_assert_msg(fabs(z[j]) < 4.0, "seed %lu: parameter %zu is %g errors off", seed, j,
                              z[j]);
            gsl_rng_free(rng);
        }
}
END_TEST

START_TEST(plan_pulls_are_unit_normal)
{
    enum { R = 400 };
    for (int noise = 0; noise < 2; noise++)
        for (int fit_alpha = 0; fit_alpha < 2; fit_alpha++) {
            gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
            unsigned long seed = 77u + (unsigned long)(2 * noise + fit_alpha);
            gsl_rng_set(rng, seed);
            double sum[3] = {0}, sum2[3] = {0}, z[3];
            for (int r = 0; r < R; r++) {
                pulls_of(rng, fit_alpha, (ft_plan_noise)noise, z);
                for (size_t j = 0; j < 3; j++)
                    sum[j] += z[j], sum2[j] += z[j] * z[j];
            }
            for (size_t j = 0; j < 3; j++) {
                if (j == 1 && !fit_alpha)
                    continue;
                double mean = sum[j] / R, sd = sqrt((sum2[j] - R * mean * mean) / (R - 1));
                ck_assert_msg(fabs(mean) < 0.2 && sd > 0.85 && sd < 1.15,
                              "seed %lu (noise %d, alpha fitted %d): parameter %zu pulls mean %g "
                              "sd %g",
                              seed, noise, fit_alpha, j, mean, sd);
            }
            gsl_rng_free(rng);
        }
}
END_TEST

/* Checks a plan for target against the rule by brute force. */
static void check_plan(const ft_plan_law *lo, const ft_plan_law *hi, double u, double target)
{
    ft_plan plan;
    ck_assert_int_eq(ft_plan_solve(lo, hi, u, target, 0.0, &plan), FT_OK);
    double se, sig;
    ck_assert_int_eq(ft_plan_predict(lo, hi, u, plan.seeds, plan.taps, &se, &sig), FT_OK);
    ck_assert(se <= target);
    ck_assert_double_eq(se, plan.se);
    ck_assert(plan.seeds >= 2.0 && plan.seeds == floor(plan.seeds));
    ck_assert(plan.taps >= 1000.0 && plan.taps <= 10000.0 && fmod(plan.taps, 100.0) == 0.0);
    if (plan.seeds > 2.0) {
        ck_assert_int_eq(ft_plan_predict(lo, hi, u, plan.seeds - 1.0, plan.taps, &se, &sig), FT_OK);
        ck_assert_msg(se > target, "target %g: %g seeds also reach it", target, plan.seeds - 1.0);
        ck_assert(plan.seeds_needed > plan.seeds - 1.0 && plan.seeds_needed <= plan.seeds);
    }
    for (double t = 1000.0; t <= 10000.0; t += 100.0)
        for (double s = 2.0; s * t < plan.seeds * plan.taps; s += 1.0) {
            ck_assert_int_eq(ft_plan_predict(lo, hi, u, s, t, &se, &sig), FT_OK);
            ck_assert_msg(se > target, "target %g: %g x %g is cheaper", target, s, t);
        }
}

START_TEST(plan_inversion_reaches_the_target_at_least_cost)
{
    ft_plan_row rows[N_ROWS];
    ft_plan_law law, steep, flat;
    make_rows(rows, 0.5, FT_PLAN_CHI, NULL);
    ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, 0, FT_PLAN_CHI, &law), FT_OK);
    make_rows(rows, 0.62, FT_PLAN_CHI, NULL);
    ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, 1, FT_PLAN_CHI, &steep), FT_OK);
    const double targets[] = {0.05, 0.03, 0.01, 0.005, 0.002};
    for (size_t k = 0; k < 5; k++) {
        check_plan(&law, &law, 0.0, targets[k]);
        check_plan(&steep, &steep, 0.0, targets[k]);
        check_plan(&law, &steep, 0.4, targets[k]);
    }
    /* two laws mixed: ln SE and its error (fully correlated) at u */
    double se, sig, se0, sig0, se1, sig1;
    ck_assert_int_eq(ft_plan_predict(&law, &steep, 0.4, 20.0, 5000.0, &se, &sig), FT_OK);
    ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, 20.0, 5000.0, &se0, &sig0), FT_OK);
    ck_assert_int_eq(ft_plan_predict(&steep, &steep, 0.0, 20.0, 5000.0, &se1, &sig1), FT_OK);
    ck_assert_double_eq_tol(log(se), 0.6 * log(se0) + 0.4 * log(se1), 1e-12);
    ck_assert_double_eq_tol(sig, 0.6 * sig0 + 0.4 * sig1, 1e-12);
    /* gamma > alpha: the longest runs are the cheapest; gamma <= 0: T is
     * the shortest measured */
    flat = law;
    flat.theta[2] = 0.8;
    ft_plan plan;
    ck_assert_int_eq(ft_plan_solve(&flat, &flat, 0.0, 0.003, 0.0, &plan), FT_OK);
    ck_assert(plan.taps >= 9000.0); /* the top of the range, but for whole seeds */
    check_plan(&flat, &flat, 0.0, 0.003);
    flat.theta[2] = -0.1;
    ck_assert_int_eq(ft_plan_solve(&flat, &flat, 0.0, 0.003, 0.0, &plan), FT_OK);
    ck_assert_double_eq(plan.taps, 1000.0);
    check_plan(&flat, &flat, 0.0, 0.003);
    /* a target the law already meets at 2 seeds */
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 1.0, 0.0, &plan), FT_OK);
    ck_assert_double_eq(plan.seeds, 2.0);
    ck_assert_double_eq(plan.taps, 1000.0);
    ck_assert_double_eq_tol(plan.sigma_seeds_ln, plan.sigma_ln / 0.5, 1e-15);
}
END_TEST

/* The grid's noise-free rows (alpha = 1/2) with a known bias at each T:
 * bias[i] at taps_grid[i], on every row of that T, pairs = the row's n. */
static void biased_law(const double bias[3], ft_plan_law *law)
{
    ft_plan_row rows[N_ROWS];
    make_rows(rows, 0.5, FT_PLAN_CHI, NULL);
    for (size_t k = 0; k < N_ROWS; k++) {
        size_t i = k / 5;
        rows[k].bias = bias[i];
        rows[k].pairs = rows[k].groups;
    }
    ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, 0, FT_PLAN_CHI, law), FT_OK);
}

/* The bias rule's floor for target (at 1/2), the plan checked against
 * the SE and the floor (its T can sit a little above the floor: whole
 * seeds at a longer T may cost less). */
static double rule_taps(const ft_plan_law *lo, const ft_plan_law *hi, double u, double target,
                        ft_plan *plan)
{
    ck_assert_int_eq(ft_plan_solve_bias(lo, hi, u, target, 0.0, 0.5, plan), FT_OK);
    ck_assert(plan->se <= target);
    ck_assert(plan->taps >= plan->taps_floor);
    return plan->taps_floor;
}

/* The bias rule on synthetic data of known bias: gamma = 0.3 < alpha = 1/2,
 * so the least cost alone takes the shortest T (checked first); the rule
 * must take the shortest measured T whose |bias|, and every longer T's,
 * is <= target / 2. */
START_TEST(plan_bias_rule_picks_the_right_taps)
{
    ft_plan_law law, zero, other;
    ft_plan plan;
    const double b[3] = {0.04, 0.004, 0.0}; /* at 1000, 3000, 10^4 */
    biased_law(b, &law);
    ck_assert_uint_eq(law.n_bias, 3);
    ck_assert_double_eq(law.bias_taps[0], 1000.0);
    ck_assert_double_eq_tol(law.bias[0], 0.04, 1e-15);
    ck_assert_double_eq(law.bias_pairs[0], 2.0); /* the n of S = 6, the largest */
    ck_assert_double_eq(law.bias_seeds[0], 6.0);
    ck_assert_double_eq(law.bias_taps[2], 10000.0);
    /* without the rule: the shortest T; with it: */
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 0.01, 0.0, &plan), FT_OK);
    ck_assert_double_eq(plan.taps, 1000.0);
    ck_assert_double_eq(plan.taps_floor, 1000.0);
    ck_assert_double_eq(rule_taps(&law, &law, 0.0, 0.1, &plan), 1000.0); /* 0.04 <= 0.05 */
    ck_assert_double_eq(plan.taps, 1000.0);
    ck_assert_double_eq_tol(plan.bias, 0.04, 1e-15);
    ck_assert_double_eq(plan.bias_taps, 1000.0);
    ck_assert_double_eq(rule_taps(&law, &law, 0.0, 0.01, &plan), 3000.0); /* 0.004 <= 0.005 */
    ck_assert(plan.taps < 10000.0);
    ck_assert_double_eq_tol(plan.bias, 0.004, 1e-15);
    ck_assert_double_eq(plan.bias_taps, 3000.0);
    ck_assert_double_eq(rule_taps(&law, &law, 0.0, 0.005, &plan), 10000.0); /* 0.004 > 0.0025 */
    ck_assert_double_eq(plan.taps, 10000.0);
    ck_assert_double_eq(plan.bias, 0.0);
    ck_assert_double_eq(plan.bias_taps, 10000.0);
    /* the sign does not matter; a small bias below a large one does not
     * open the shorter T (the rule walks down from 10^4 and stops) */
    const double neg[3] = {-0.04, -0.004, 0.0}, dip[3] = {0.001, 0.04, 0.0};
    biased_law(neg, &other);
    ck_assert_double_eq(rule_taps(&other, &other, 0.0, 0.01, &plan), 3000.0);
    ck_assert_double_eq_tol(plan.bias, -0.004, 1e-15);
    biased_law(dip, &other);
    ck_assert_double_eq(rule_taps(&other, &other, 0.0, 0.01, &plan), 10000.0);
    /* two widths: the biases mixed at u (0.04 and 0 at 1000: 0.02 at u = 1/2) */
    const double none[3] = {0.0, 0.0, 0.0};
    biased_law(none, &zero);
    ck_assert_double_eq(rule_taps(&law, &zero, 0.5, 0.05, &plan), 1000.0); /* 0.02 <= 0.025 */
    ck_assert_double_eq_tol(plan.bias, 0.02, 1e-15);
    ck_assert_double_eq(rule_taps(&law, &zero, 0.5, 0.03, &plan), 3000.0); /* 0.02 > 0.015 */
    ck_assert_double_eq(rule_taps(&zero, &law, 1.0, 0.01, &plan), 3000.0); /* u = 1: hi's */
    ck_assert_double_eq(rule_taps(&law, &zero, 1.0, 0.01, &plan), 1000.0);
    /* a T one law did not measure is not measured: the rule stops above it */
    ft_plan_row rows[N_ROWS];
    make_rows(rows, 0.5, FT_PLAN_CHI, NULL);
    for (size_t k = 5; k < N_ROWS; k++) /* bias 0 at 3000 and 10^4 only */
        rows[k].pairs = rows[k].groups;
    ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, 0, FT_PLAN_CHI, &other), FT_OK);
    ck_assert_uint_eq(other.n_bias, 2);
    ck_assert_double_eq(rule_taps(&zero, &other, 0.5, 0.01, &plan), 3000.0);
    ck_assert_double_eq(rule_taps(&other, &other, 0.0, 0.01, &plan), 3000.0);
    /* no bias measured at all: only the reference, the longest T */
    make_rows(rows, 0.5, FT_PLAN_CHI, NULL);
    ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, 0, FT_PLAN_CHI, &other), FT_OK);
    ck_assert_uint_eq(other.n_bias, 0);
    ck_assert_double_eq(rule_taps(&other, &other, 0.0, 0.5, &plan), 10000.0);
    ck_assert_double_eq(plan.bias, 0.0);
    /* T given: no floor, the bias of the largest measured T at or below it */
    ck_assert_int_eq(ft_plan_solve_bias(&law, &law, 0.0, 0.005, 5000.0, 0.5, &plan), FT_OK);
    ck_assert_double_eq(plan.taps, 5000.0);
    ck_assert_double_eq(plan.taps_floor, 1000.0);
    ck_assert_double_eq_tol(plan.bias, 0.004, 1e-15);
    ck_assert_double_eq(plan.bias_taps, 3000.0);
    ck_assert_int_eq(ft_plan_solve_bias(&law, &law, 0.0, 0.005, 1000.0, 0.5, &plan), FT_OK);
    ck_assert_double_eq_tol(plan.bias, 0.04, 1e-15);
    make_rows(rows, 0.5, FT_PLAN_CHI, NULL); /* bias measured at 3000 only */
    for (size_t k = 5; k < 10; k++)
        rows[k].bias = 0.001, rows[k].pairs = rows[k].groups;
    ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, 0, FT_PLAN_CHI, &other), FT_OK);
    ck_assert_int_eq(ft_plan_solve_bias(&other, &other, 0.0, 0.01, 1500.0, 0.5, &plan), FT_OK);
    ck_assert(isnan(plan.bias));
    ck_assert_double_eq(plan.bias_taps, 0.0);
    ck_assert_double_eq(rule_taps(&other, &other, 0.0, 0.01, &plan), 3000.0);
    /* the largest S's bias, whatever the order of the rows (S = 1 before
     * and after it ignored), and at one S the pairs weigh: 0.01 over 3
     * pairs and 0.05 over 1 give 0.02 */
    const ft_plan_row weighed[] = {{1, 1e3, 4, 0.1, 0.3, 3}, {2, 1e3, 4, 0.1, 0.01, 3},
                                   {1, 1e3, 4, 0.1, 0.2, 4}, {2, 1e3, 2, 0.07, 0.05, 1},
                                   {1, 1e4, 4, 0.05, 0, 4},  {2, 1e4, 2, 0.04, 0, 2}};
    ck_assert_int_eq(ft_plan_fit(weighed, 6, 0, FT_PLAN_CHI, &other), FT_OK);
    double bb;
    ck_assert(ft_plan_bias_at(&other, 1000.0, &bb));
    ck_assert_double_eq_tol(bb, 0.02, 1e-15);
    ck_assert_double_eq(other.bias_pairs[0], 4.0);
    ck_assert(!ft_plan_bias_at(&other, 2000.0, &bb));
    ck_assert(!ft_plan_bias_at(NULL, 1000.0, &bb));
    ck_assert(!ft_plan_bias_at(&other, 1000.0, NULL));
    /* refusals: the fraction, and more distinct T than the law holds */
    ck_assert_int_eq(ft_plan_solve_bias(&law, &law, 0.0, 0.01, 0.0, 0.0, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve_bias(&law, &law, 0.0, 0.01, 0.0, NAN, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve_bias(NULL, &law, 0.0, 0.01, 0.0, 0.5, &plan), FT_ERR_ARG);
    ft_plan_row many[FT_PLAN_MAX_BIAS + 1];
    for (size_t k = 0; k <= FT_PLAN_MAX_BIAS; k++)
        many[k] = (ft_plan_row){1, 1000.0 + 100.0 * (double)k, 4, 0.1, 0.0, 4};
    ck_assert_int_eq(ft_plan_fit(many, FT_PLAN_MAX_BIAS, 0, FT_PLAN_CHI, &other), FT_OK);
    ck_assert_int_eq(ft_plan_fit(many, FT_PLAN_MAX_BIAS + 1, 0, FT_PLAN_CHI, &other), FT_ERR_RANGE);
}
END_TEST

START_TEST(plan_widths_and_costs)
{
    double u, c;
    ck_assert_int_eq(ft_plan_width_weight(40.0, 40.0, 100.0, &u), FT_OK);
    ck_assert_double_eq(u, 0.0);
    ck_assert_int_eq(ft_plan_width_weight(100.0, 40.0, 100.0, &u), FT_OK);
    ck_assert_double_eq_tol(u, 1.0, 1e-15);
    ck_assert_int_eq(ft_plan_width_weight(sqrt(4000.0), 40.0, 100.0, &u), FT_OK);
    ck_assert_double_eq_tol(u, 0.5, 1e-12);
    ck_assert_int_eq(ft_plan_width_weight(50.0, 50.0, 50.0, &u), FT_OK);
    ck_assert_double_eq(u, 0.0);
    ck_assert_int_eq(ft_plan_width_weight(39.0, 40.0, 100.0, &u), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_width_weight(101.0, 40.0, 100.0, &u), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_width_weight(NAN, 40.0, 100.0, &u), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_width_weight(50.0, 40.0, INFINITY, &u), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_width_weight(50.0, 40.0, 100.0, NULL), FT_ERR_ARG);
    /* cost per site constant: c = c_40 (L / 40)^2 exactly */
    ck_assert_int_eq(ft_plan_cost_per_tap(60.0, 40.0, 1e-4, 100.0, 6.25e-4, &c), FT_OK);
    ck_assert_double_eq_tol(c, 2.25e-4, 1e-15);
    ck_assert_int_eq(ft_plan_cost_per_tap(100.0, 40.0, 1e-4, 100.0, 3e-4, &c), FT_OK);
    ck_assert_double_eq_tol(c, 3e-4, 1e-15);
    ck_assert_int_eq(ft_plan_cost_per_tap(120.0, 40.0, 1e-4, 100.0, 3e-4, &c), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_cost_per_tap(60.0, 40.0, 0.0, 100.0, 3e-4, &c), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_cost_per_tap(60.0, 40.0, 1e-4, 100.0, INFINITY, &c), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_cost_per_tap(60.0, 40.0, 1e-4, 100.0, 3e-4, NULL), FT_ERR_ARG);
}
END_TEST

START_TEST(plan_refusals)
{
    ft_plan_row rows[N_ROWS];
    ft_plan_law law, bad;
    ft_plan plan;
    double se, sig;
    make_rows(rows, 0.5, FT_PLAN_CHI, NULL);
    ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, 0, FT_PLAN_CHI, &law), FT_OK);
    /* targets */
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 0.0, 0.0, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, -0.01, 0.0, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, NAN, 0.0, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, INFINITY, 0.0, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 1.5, 0.01, 0.0, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 1e-9, 0.0, &plan),
                     FT_ERR_RANGE); /* > 10^9 seeds */
    ck_assert_int_eq(ft_plan_solve(NULL, &law, 0.0, 0.01, 0.0, &plan), FT_ERR_ARG);
    ck_assert_int_eq(ft_plan_solve(&law, NULL, 0.0, 0.01, 0.0, &plan), FT_ERR_ARG);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 0.01, 0.0, NULL), FT_ERR_ARG);
    bad = law;
    bad.theta[1] = 0.0;
    ck_assert_int_eq(ft_plan_solve(&bad, &law, 0.0, 0.01, 0.0, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve(&law, &bad, 0.0, 0.01, 0.0, &plan), FT_ERR_RANGE);
    bad = law;
    bad.taps_min = 1010.0, bad.taps_max = 1090.0; /* no whole hundred in range */
    ck_assert_int_eq(ft_plan_solve(&bad, &bad, 0.0, 0.01, 0.0, &plan), FT_ERR_RANGE);
    /* T fixed: the seeds alone, T within the range */
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 0.005, 5000.0, &plan), FT_OK);
    ck_assert_double_eq(plan.taps, 5000.0);
    ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, plan.seeds, 5000.0, &se, &sig), FT_OK);
    ck_assert(se <= 0.005);
    ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, plan.seeds - 1.0, 5000.0, &se, &sig), FT_OK);
    ck_assert(se > 0.005);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 0.005, 1234.5, &plan), FT_OK);
    ck_assert_double_eq(plan.taps, 1234.5);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 0.005, 999.0, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 0.005, 10001.0, &plan), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_solve(&law, &law, 0.0, 0.005, NAN, &plan), FT_ERR_RANGE);
    /* predictions */
    ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, 0.5, 1000.0, &se, &sig), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, 2.0, 0.0, &se, &sig), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, INFINITY, 1e3, &se, &sig), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, 2.0, INFINITY, &se, &sig), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_predict(&law, &law, -0.1, 2.0, 1e3, &se, &sig), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, 2.0, 1e3, NULL, &sig), FT_ERR_ARG);
    ck_assert_int_eq(ft_plan_predict(&law, &law, 0.0, 2.0, 1e3, &se, NULL), FT_ERR_ARG);
    ck_assert_int_eq(ft_plan_predict(NULL, &law, 0.0, 2.0, 1e3, &se, &sig), FT_ERR_ARG);
    ck_assert_int_eq(ft_plan_predict(&law, NULL, 0.0, 2.0, 1e3, &se, &sig), FT_ERR_ARG);
    /* fits: no rows, NULL, bad rows, too few, one T, one S, collinear */
    ck_assert_int_eq(ft_plan_fit(rows, 0, 0, FT_PLAN_CHI, &bad), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_fit(NULL, 0, 0, FT_PLAN_CHI, &bad), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_fit(NULL, 3, 0, FT_PLAN_CHI, &bad), FT_ERR_ARG);
    ck_assert_int_eq(ft_plan_fit(rows, N_ROWS, 0, FT_PLAN_CHI, NULL), FT_ERR_ARG);
    const ft_plan_row invalid[] = {
        {0.5, 1e3, 4, 0.1, 0, 0},      {1, 0, 4, 0.1, 0, 0},       {1, 1e3, 2.5, 0.1, 0, 0},
        {1, 1e3, 4, -1, 0, 0},         {1, 1e3, 4, NAN, 0, 0},     {INFINITY, 1e3, 4, 0.1, 0, 0},
        {1, 1e3, -1, 0.1, 0, 0},       {1, 1e3, 2e9, 0.1, 0, 0},   {1, 1e3, 4, 0.1, NAN, 3},
        {1, 1e3, 4, 0.1, INFINITY, 3}, {1, 1e3, 4, 0.1, 0.01, -1}, {1, 1e3, 4, 0.1, 0.01, 2.5},
        {1, 1e3, 4, 0.1, 0.01, 2e9},   {1, 1e3, 4, 0.1, 0.01, NAN}};
    for (size_t k = 0; k < sizeof invalid / sizeof invalid[0]; k++) {
        ft_plan_row r[N_ROWS];
        memcpy(r, rows, sizeof r);
        r[3] = invalid[k];
        ck_assert_msg(ft_plan_fit(r, N_ROWS, 0, FT_PLAN_CHI, &bad) == FT_ERR_RANGE, "row %zu", k);
    }
    ck_assert_int_eq(ft_plan_fit(rows, 2, 0, FT_PLAN_CHI, &bad), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_fit(rows, 5, 0, FT_PLAN_CHI, &bad), FT_ERR_RANGE); /* one T */
    const ft_plan_row one_s[] = {{2, 1e3, 6, 0.1, 0, 0},
                                 {2, 3e3, 6, 0.1, 0, 0},
                                 {2, 1e4, 6, 0.1, 0, 0},
                                 {2, 2e3, 6, 0.1, 0, 0}};
    ck_assert_int_eq(ft_plan_fit(one_s, 4, 1, FT_PLAN_CHI, &bad), FT_ERR_RANGE);
    ck_assert_int_eq(ft_plan_fit(one_s, 4, 0, FT_PLAN_CHI, &bad), FT_OK);
    const ft_plan_row collinear[] = {{1, 1e3, 6, 0.1, 0, 0},
                                     {2, 2e3, 6, 0.1, 0, 0},
                                     {4, 4e3, 6, 0.1, 0, 0},
                                     {8, 8e3, 6, 0.1, 0, 0}};
    ck_assert_int_eq(ft_plan_fit(collinear, 4, 1, FT_PLAN_CHI, &bad), FT_ERR_RANGE);
    /* rows without scatter are skipped, not refused */
    const ft_plan_row skipped[] = {{12, 1e3, 1, 0.0, 0, 0},
                                   {1, 1e3, 12, 0.1, 0, 0},
                                   {1, 1e4, 12, 0.05, 0, 0},
                                   {2, 1e3, 6, 0.07, 0, 0},
                                   {6, 1e4, 2, 0.0, 0, 0}};
    ck_assert_int_eq(ft_plan_fit(skipped, 5, 0, FT_PLAN_LOGNORMAL, &bad), FT_OK);
    ck_assert_uint_eq(bad.rows, 3);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("planner (seeds x taps)");
    TCase *tc = tcase_create("plan");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, plan_noise_free_gives_the_law_back);
    tcase_add_test(tc, plan_noisy_data_within_four_errors);
    tcase_add_test(tc, plan_pulls_are_unit_normal);
    tcase_add_test(tc, plan_inversion_reaches_the_target_at_least_cost);
    tcase_add_test(tc, plan_bias_rule_picks_the_right_taps);
    tcase_add_test(tc, plan_widths_and_costs);
    tcase_add_test(tc, plan_refusals);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
