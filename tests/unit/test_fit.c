/* test_fit.c - the fits F1-F8 of spec/ANALYSIS.md on synthetic data with
 * known parameters.
 *
 * Each fit is checked three ways:
 *  - noise-free data: the parameters come back to 1e-6 (relative);
 *  - one noisy data set (Gaussian noise from GSL's mt19937, fixed seed):
 *    every parameter within 4 of its standard errors, and chi2/dof within
 *    5 sigma of 1 (its sd is sqrt(2/dof));
 *  - 40 noisy replicates: the pulls z = (estimate - true) / error have mean
 *    within 3 standard errors of 0 (|mean| < 3/sqrt(40) = 0.47) and sd in
 *    [0.7, 1.4] (the sd of a sample sd of 40 normals is about 0.11; the wider
 *    band allows for the mild non-normality of nonlinear estimates), i.e. the
 *    reported errors are honest. */
#include "support.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <string.h>

typedef ft_error (*fit_fn)(const double *x, const double *y, const double *sigma, size_t n,
                           const void *extra, ft_fit_result *r);
typedef double (*truth_fn)(const double *par, double x, const void *extra);

typedef struct fit_case {
    const char *name;
    fit_fn fit;
    truth_fn model;
    const void *extra;
    const double *truth;
    size_t p;
    const double *x;
    size_t n;
    double noise;
} fit_case;

static double model_f1(const double *p, double t, const void *e)
{
    (void)e;
    return p[0] - p[1] / (1.0 + p[2] * log1p(t / p[3]));
}
static double model_f8(const double *p, double t, const void *e)
{
    (void)e;
    return p[0] - p[1] * exp(-pow(t / p[2], p[3]));
}
static double model_f2(const double *p, double w, const void *e)
{
    (void)e;
    return p[0] + p[1] * tanh((log(w) - log(p[2])) / p[3]);
}
static double model_f3(const double *p, double x, const void *e)
{
    (void)e;
    return p[0] * x;
}
static double model_f4(const double *p, double x, const void *e)
{
    double h = ((const double *)e)[0], chi = p[0] * x;
    return 1.0 - (chi / h) * (1.0 - exp(-h / chi));
}
static double model_f5(const double *p, double rho, const void *e)
{
    double rho_inf = *(const double *)e;
    return p[0] + p[1] * pow(rho_inf - rho, p[2]);
}

static ft_error fit_f1(const double *x, const double *y, const double *s, size_t n, const void *e,
                       ft_fit_result *r)
{
    (void)e;
    return ft_fit_inverse_log(x, y, s, n, r);
}
static ft_error fit_f8(const double *x, const double *y, const double *s, size_t n, const void *e,
                       ft_fit_result *r)
{
    (void)e;
    return ft_fit_stretched_exp(x, y, s, n, r);
}
static ft_error fit_f2(const double *x, const double *y, const double *s, size_t n, const void *e,
                       ft_fit_result *r)
{
    (void)e;
    return ft_fit_tanh(x, y, s, n, r);
}
static ft_error fit_f3(const double *x, const double *y, const double *s, size_t n, const void *e,
                       ft_fit_result *r)
{
    (void)e;
    return ft_fit_line(x, y, s, n, 1, r);
}
static ft_error fit_f4(const double *x, const double *y, const double *s, size_t n, const void *e,
                       ft_fit_result *r)
{
    double h[64];
    for (size_t i = 0; i < n; i++)
        h[i] = ((const double *)e)[0];
    return ft_fit_janssen(x, y, s, n, h, r);
}
static ft_error fit_f5(const double *x, const double *y, const double *s, size_t n, const void *e,
                       ft_fit_result *r)
{
    return ft_fit_mobility(x, y, s, n, *(const double *)e, r);
}

/* Data of one case: y = model + noise * N(0, 1). */
static void make_data(const fit_case *c, gsl_rng *g, double noise, double *y, double *sigma)
{
    for (size_t i = 0; i < c->n; i++) {
        y[i] = c->model(c->truth, c->x[i], c->extra) +
               (noise > 0 ? noise * gsl_ran_gaussian(g, 1.0) : 0.0);
        sigma[i] = noise > 0 ? noise : 1.0;
    }
}

static void check_case(const fit_case *c)
{
    double y[512], sigma[512];
    ft_fit_result r;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 12345);
    /* noise-free */
    make_data(c, g, 0.0, y, sigma);
    ck_assert_msg(c->fit(c->x, y, NULL, c->n, c->extra, &r) == FT_OK && r.converged,
                  "%s noise-free: %s", c->name, r.message);
    for (size_t j = 0; j < c->p; j++)
        ck_assert_msg(fabs(r.value[j] - c->truth[j]) <= 1e-6 * fabs(c->truth[j]) + 1e-9,
                      "%s noise-free: %s = %.12g, true %.12g", c->name, r.names[j], r.value[j],
                      c->truth[j]);
    /* one noisy set, with and without sigma */
    make_data(c, g, c->noise, y, sigma);
    for (int with_sigma = 1; with_sigma >= 0; with_sigma--) {
        ck_assert_msg(c->fit(c->x, y, with_sigma ? sigma : NULL, c->n, c->extra, &r) == FT_OK,
                      "%s noisy: %s", c->name, r.message);
        for (size_t j = 0; j < c->p; j++)
            ck_assert_msg(fabs(r.value[j] - c->truth[j]) <= 4 * r.error[j] && r.error[j] > 0,
                          "%s noisy (sigma %d): %s = %g +- %g, true %g", c->name, with_sigma,
                          r.names[j], r.value[j], r.error[j], c->truth[j]);
        if (with_sigma) {
            double dof = (double)(c->n - c->p), band = 5 * sqrt(2.0 / dof);
            ck_assert_msg(fabs(r.chi2_dof - 1.0) < band, "%s: chi2/dof %g", c->name, r.chi2_dof);
        }
    }
    /* pulls over replicates */
    enum { REPS = 40 };
    double sum[FT_FIT_MAX_PARAMS] = {0}, sum2[FT_FIT_MAX_PARAMS] = {0};
    for (int k = 0; k < REPS; k++) {
        make_data(c, g, c->noise, y, sigma);
        ck_assert_msg(c->fit(c->x, y, sigma, c->n, c->extra, &r) == FT_OK, "%s replicate %d: %s",
                      c->name, k, r.message);
        for (size_t j = 0; j < c->p; j++) {
            double z = (r.value[j] - c->truth[j]) / r.error[j];
            sum[j] += z;
            sum2[j] += z * z;
        }
    }
    for (size_t j = 0; j < c->p; j++) {
        double mean = sum[j] / REPS, sd = sqrt(sum2[j] / REPS - mean * mean);
        ck_assert_msg(fabs(mean) < 3.0 / sqrt((double)REPS) && sd > 0.7 && sd < 1.4,
                      "%s: pulls of %s: mean %.3f sd %.3f", c->name, r.names[j], mean, sd);
    }
    gsl_rng_free(g);
}

START_TEST(F1_inverse_logarithmic_law)
{
    static double t[200];
    for (size_t i = 0; i < 200; i++)
        t[i] = i == 0 ? 0.0 : round(pow(10.0, 4.0 * (double)i / 199.0)); /* 0 .. 10^4, log-spaced */
    static const double truth[4] = {0.95, 0.2, 0.8, 30.0};
    fit_case c = {"F1", fit_f1, model_f1, NULL, truth, 4, t, 200, 0.002};
    check_case(&c);
}
END_TEST

START_TEST(F8_stretched_exponential)
{
    /* F8's law (spec/ANALYSIS.md F8) on 0 .. 10^4 taps, log-spaced: a
     * plateau 0.946 reached by t of a few thousand (tau = 300, b = 0.6) */
    static double t[200];
    for (size_t i = 0; i < 200; i++)
        t[i] = i == 0 ? 0.0 : round(pow(10.0, 4.0 * (double)i / 199.0));
    static const double truth[4] = {0.946, 0.18, 300.0, 0.6};
    fit_case c = {"F8", fit_f8, model_f8, NULL, truth, 4, t, 200, 0.002};
    check_case(&c);
    double v[4] = {0.946, 0.18, 300.0, 0.6};
    ck_assert(fabs(ft_fit_stretched_exp_at(v, 0.0) - (0.946 - 0.18)) < 1e-15);
    ck_assert(fabs(ft_fit_stretched_exp_at(v, 300.0) - (0.946 - 0.18 / M_E)) < 1e-15);
}
END_TEST

START_TEST(F2_tanh_threshold)
{
    static double w[16];
    for (size_t i = 0; i < 16; i++)
        w[i] = 2.0 * pow(100.0, (double)i / 15.0); /* 2 .. 200 */
    static const double truth[4] = {0.85, 0.08, 17.0, 0.6};
    fit_case c = {"F2", fit_f2, model_f2, NULL, truth, 4, w, 16, 0.003};
    check_case(&c);
}
END_TEST

START_TEST(F3_line_through_origin_and_with_intercept)
{
    static const double L[6] = {20, 40, 60, 80, 100, 120};
    static const double truth[1] = {0.43};
    fit_case c = {"F3", fit_f3, model_f3, NULL, truth, 1, L, 6, 0.8};
    check_case(&c);
    /* with an intercept: y = 2 + 0.43 L exactly */
    double y[6];
    for (int i = 0; i < 6; i++)
        y[i] = 2.0 + 0.43 * L[i];
    ft_fit_result r;
    ck_assert_int_eq(ft_fit_line(L, y, NULL, 6, 0, &r), FT_OK);
    ck_assert(fabs(r.value[0] - 2.0) < 1e-9 && fabs(r.value[1] - 0.43) < 1e-12);
    ck_assert_str_eq(r.names[1], "slope");
    /* weighted, with an intercept: errors from sigma */
    double s[6] = {1, 1, 1, 1, 1, 1};
    ck_assert_int_eq(ft_fit_line(L, y, s, 6, 0, &r), FT_OK);
    ck_assert(r.error[1] > 0 && r.error[1] < 0.05);
}
END_TEST

START_TEST(F4_janssen)
{
    static double x[12];
    for (size_t i = 0; i < 12; i++)
        x[i] = 1.0 + 2.0 * (double)i / 11.0; /* w_c / w_c* in [1, 3] */
    static const double h = 40.0, truth[1] = {25.0};
    fit_case c = {"F4", fit_f4, model_f4, &h, truth, 1, x, 12, 0.002};
    check_case(&c);
}
END_TEST

START_TEST(F4_janssen_pooled_heights)
{
    /* Points of two piles (h = 20 and h = 60) share chi_0. */
    double x[20], R[20], h[20];
    for (int i = 0; i < 20; i++) {
        x[i] = 1.0 + 2.0 * (double)(i % 10) / 9.0;
        h[i] = i < 10 ? 20.0 : 60.0;
        double chi = 12.0 * x[i];
        R[i] = 1.0 - (chi / h[i]) * (1.0 - exp(-h[i] / chi));
    }
    ft_fit_result r;
    ck_assert_int_eq(ft_fit_janssen(x, R, NULL, 20, h, &r), FT_OK);
    ck_assert(fabs(r.value[0] - 12.0) < 1e-6);
}
END_TEST

START_TEST(F5_mobility_power_law)
{
    static double rho[60];
    for (size_t i = 0; i < 60; i++)
        rho[i] = 0.70 + 0.25 * (double)i / 59.0; /* up to 0.95 < rho_inf */
    static const double rho_inf = 0.97;
    static const double steep[3] = {0.002, 40.0, 4.0}, shallow[3] = {0.001, 0.3, 1.5};
    fit_case a = {"F5 beta = 4", fit_f5, model_f5, &rho_inf, steep, 3, rho, 60, 0.0003};
    check_case(&a);
    fit_case b = {"F5 beta = 1.5", fit_f5, model_f5, &rho_inf, shallow, 3, rho, 60, 0.0003};
    check_case(&b);
}
END_TEST

START_TEST(F_refusals)
{
    ft_fit_result r;
    double x[3] = {1, 2, 3}, y[3] = {1, 2, 3}, bad[3] = {1, NAN, 3}, zero[3] = {1, 0, 1};
    ck_assert_int_eq(ft_fit_inverse_log(x, y, NULL, 3, &r), FT_ERR_RANGE); /* 3 points, 4 params */
    ck_assert_ptr_nonnull(strstr(r.message, "3 data points for 4 parameters"));
    ck_assert_int_eq(ft_fit_line(x, bad, NULL, 3, 1, &r), FT_ERR_RANGE);
    ck_assert_ptr_nonnull(strstr(r.message, "not finite"));
    ck_assert_int_eq(ft_fit_line(x, y, zero, 3, 1, &r), FT_ERR_RANGE); /* sigma 0 */
    double w[6] = {2, 4, INFINITY, 8, 16, 32}, ri[6] = {.8, .8, .9, .9, .95, .95};
    ck_assert_int_eq(ft_fit_tanh(w, ri, NULL, 6, &r), FT_ERR_RANGE); /* w_c = inf */
    double hbad[3] = {40, -1.0, 40}, h40[3] = {40, 40, 40};
    ck_assert_int_eq(ft_fit_janssen(x, y, NULL, 3, hbad, &r), FT_ERR_RANGE);
    ck_assert_ptr_nonnull(strstr(r.message, "height"));
    double xn[3] = {1, -2, 3};
    ck_assert_int_eq(ft_fit_janssen(xn, y, NULL, 3, h40, &r), FT_ERR_RANGE);
    double rho[4] = {0.8, 0.9, 0.99, 0.85}, mu[4] = {.1, .05, .01, .07};
    ck_assert_int_eq(ft_fit_mobility(rho, mu, NULL, 4, 0.97, &r),
                     FT_ERR_RANGE); /* rho >= rho_inf */
    ck_assert_ptr_nonnull(strstr(r.message, "not below rho_inf"));
    /* constant rho(t), a frozen pile: drho = 0 leaves B and tau (F8: tau
     * and b) free, whatever an optimiser reports for them; F1 and F8
     * refuse such data (ANALYSIS.md 2.0.0), and say why */
    double t[30], c[30];
    for (int i = 0; i < 30; i++) {
        t[i] = i * 10.0;
        c[i] = 0.8;
    }
    ck_assert_int_eq(ft_fit_inverse_log(t, c, NULL, 30, &r), FT_ERR_RANGE);
    ck_assert_ptr_nonnull(strstr(r.message, "no law of rho(t) to fit"));
    ck_assert_int_eq(ft_fit_stretched_exp(t, c, NULL, 30, &r), FT_ERR_RANGE);
    ck_assert_ptr_nonnull(strstr(r.message, "no law of rho(t) to fit"));
    /* nearly constant: drho tiny, B and tau not determined: the fit
     * converges and says so, instead of passing the numbers off */
    c[29] = 0.8 + 1e-9;
    ck_assert_int_eq(ft_fit_inverse_log(t, c, NULL, 30, &r), FT_OK);
    ck_assert_ptr_nonnull(strstr(r.message, "do not determine"));
    /* data no model value can follow (alternating +-1e300): no start
     * converges, and the fit says so */
    for (int i = 0; i < 30; i++)
        c[i] = (i & 1) ? 1e300 : -1e300;
    ck_assert_int_eq(ft_fit_inverse_log(t, c, NULL, 30, &r), FT_ERR_CONVERGE);
    ck_assert_int_eq(r.converged, 0);
    ck_assert_ptr_nonnull(strstr(r.message, "did not converge"));
}
END_TEST

/* The contract of every fit on degenerate data: an error, or FT_OK with
 * finite values and errors; never FT_OK with NaN or an infinity. */
static void check_outcome(ft_error err, const ft_fit_result *r, const char *fit, const char *data)
{
    if (err != FT_OK) {
        ck_assert_msg(r->message[0] != '\0', "%s on %s: error %d without a message", fit, data,
                      err);
        return;
    }
    for (size_t j = 0; j < r->p; j++)
        ck_assert_msg(isfinite(r->value[j]) && isfinite(r->error[j]),
                      "%s on %s: FT_OK with %s = %g +- %g", fit, data, r->names[j], r->value[j],
                      r->error[j]);
    ck_assert_msg(isfinite(r->chi2) && isfinite(r->chi2_dof), "%s on %s: chi2 %g", fit, data,
                  r->chi2);
}

START_TEST(F_degenerate_inputs_are_errors)
{
    enum { N = 12 };
    /* datasets: name, x, y (x > 0 and y in (0, 1) unless the case is about
     * leaving them) */
    static const char *const names[] = {"every x equal", "two x values",          "y constant",
                                        "y zero",        "huge values",           "tiny values",
                                        "y alternating", "x spanning 600 decades"};
    const size_t cases = sizeof names / sizeof names[0];
    double x[N], y[N], h[N], sig[N];
    ft_fit_result r;
    size_t errors = 0;
    for (size_t c = 0; c < cases; c++) {
        for (size_t i = 0; i < N; i++) {
            double u = (double)(i + 1);
            h[i] = 40;
            sig[i] = 0.01;
            switch (c) {
            case 0: x[i] = 5.0, y[i] = 0.8 + 0.001 * u; break;
            case 1: x[i] = (i & 1) ? 3.0 : 7.0, y[i] = 0.8 + 0.001 * u; break;
            case 2: x[i] = u, y[i] = 0.8; break;
            case 3: x[i] = u, y[i] = 0.0; break;
            case 4: x[i] = 1e300 * u, y[i] = 1e300 / u; break;
            case 5: x[i] = 1e-310 * u, y[i] = 1e-310 * u; break;
            case 6: x[i] = u, y[i] = (i & 1) ? 0.99 : 0.01; break;
            default: x[i] = pow(10.0, -300.0 + 50.0 * (double)i), y[i] = 0.5 + 0.01 * u; break;
            }
        }
        for (int weighted = 0; weighted < 2; weighted++) {
            const double *s = weighted ? sig : NULL;
            ft_error e[6];
            e[0] = ft_fit_line(x, y, s, N, 0, &r);
            check_outcome(e[0], &r, "F3", names[c]);
            e[1] = ft_fit_line(x, y, s, N, 1, &r);
            check_outcome(e[1], &r, "F3 (origin)", names[c]);
            e[2] = ft_fit_inverse_log(x, y, s, N, &r);
            check_outcome(e[2], &r, "F1", names[c]);
            e[3] = ft_fit_tanh(x, y, s, N, &r);
            check_outcome(e[3], &r, "F2", names[c]);
            e[4] = ft_fit_janssen(x, y, s, N, h, &r);
            check_outcome(e[4], &r, "F4", names[c]);
            e[5] = ft_fit_mobility(y, x, s, N, 1.0, &r);
            check_outcome(e[5], &r, "F5", names[c]);
            for (int k = 0; k < 6; k++)
                errors += e[k] != FT_OK;
            if (c == 0) /* every x equal: F3 with an intercept, F1 and F2 cannot be
                           fitted (a line through 0 and F4, one parameter, can) */
                ck_assert(e[0] == FT_ERR_RANGE && e[2] == FT_ERR_RANGE && e[3] == FT_ERR_RANGE);
            if (c == 1) /* two x values: too few for F1 and F2 */
                ck_assert(e[2] == FT_ERR_RANGE && e[3] == FT_ERR_RANGE);
            if (c == 3) /* R = 0 everywhere: F4's chi_0 would be infinite */
                ck_assert_int_eq(e[4], FT_ERR_RANGE);
        }
    }
    ck_assert_uint_gt(errors, 10); /* the cases are degenerate: many are refused */
    /* F5 on one rho, or two: too few for its three parameters */
    for (size_t i = 0; i < N; i++) {
        x[i] = 0.9;
        y[i] = 0.01 * (double)(i + 1);
    }
    ck_assert_int_eq(ft_fit_mobility(x, y, NULL, N, 0.95, &r), FT_ERR_RANGE);
    ck_assert_str_eq(r.message, "rho takes 1 distinct value: too few for 3 parameters");
    for (size_t i = 0; i < N; i++)
        x[i] = (i & 1) ? 0.9 : 0.8;
    ck_assert_int_eq(ft_fit_mobility(x, y, NULL, N, 0.95, &r), FT_ERR_RANGE);
    ck_assert_str_eq(r.message, "rho takes 2 distinct values: too few for 3 parameters");
    /* F3 with every x equal: no slope to fit */
    for (size_t i = 0; i < N; i++)
        x[i] = 5.0, y[i] = (double)i;
    ck_assert_int_eq(ft_fit_line(x, y, NULL, N, 0, &r), FT_ERR_RANGE);
    ck_assert_str_eq(r.message, "every x is the same: the slope is not determined");
    ck_assert_int_eq(r.converged, 0);
    for (size_t i = 0; i < N; i++)
        x[i] = 0.0;
    ck_assert_int_eq(ft_fit_line(x, y, sig, N, 1, &r), FT_ERR_RANGE);
    ck_assert_str_eq(r.message, "every x is 0: the slope is not determined");
    ck_assert_int_eq(r.converged, 0);
}
END_TEST

/* The laws at a point, from reported parameters: values the formulas of
 * spec/ANALYSIS.md give by hand, exactly where no rounding enters, else to
 * 1e-15 (a few ulps of values below 1: exp, tanh and pow round once or
 * twice). */
START_TEST(F_laws_at_a_point)
{
    const double f1[4] = {0.9, 0.1, 2.0, 5.0}; /* rho_inf, drho, B, tau */
    ck_assert(ft_fit_inverse_log_at(f1, 0.0) == 0.8);
    /* t = tau (e - 1): ln(1 + t/tau) = 1, rho = 0.9 - 0.1 / 3 */
    ck_assert(fabs(ft_fit_inverse_log_at(f1, 5.0 * (M_E - 1.0)) - (0.9 - 0.1 / 3.0)) < 1e-15);
    const double f2[4] = {0.8, 0.05, 12.0, 0.7}; /* a, b, w_c*, s */
    ck_assert(ft_fit_tanh_at(f2, 12.0) == 0.8);
    ck_assert(fabs(ft_fit_tanh_at(f2, 12.0 * exp(0.7)) - (0.8 + 0.05 * tanh(1.0))) < 1e-15);
    const double f5[3] = {0.01, 2.0, 1.5}; /* mu_0, c, beta */
    ck_assert(ft_fit_mobility_at(f5, 0.97, 0.97) == 0.01);
    ck_assert(fabs(ft_fit_mobility_at(f5, 0.97, 0.96) - (0.01 + 2.0 * pow(0.01, 1.5))) < 1e-15);
}
END_TEST

START_TEST(F_log_windows)
{
    static double t[10001];
    for (size_t i = 0; i <= 10000; i++)
        t[i] = (double)i;
    size_t start[101];
    size_t w = ft_fit_log_windows(t, 10001, 10, 100, start);
    /* t = 0 alone, then the non-empty windows floor(10 log10 t) = k: counted
     * here independently (no integer lies in [10^0.1, 10^0.2), ...) */
    size_t distinct = 0;
    double last = -1;
    for (size_t i = 1; i <= 10000; i++) {
        double k = floor(10.0 * log10((double)i));
        distinct += k != last;
        last = k;
    }
    ck_assert_uint_eq(w, 1 + distinct);
    ck_assert_uint_eq(distinct, 38); /* 41 windows, 3 of them empty */
    ck_assert_uint_eq(start[0], 0);
    ck_assert_uint_eq(start[1], 1);
    ck_assert_uint_eq(start[w], 10001);
    for (size_t k = 0; k < w; k++)
        ck_assert_uint_lt(start[k], start[k + 1]); /* none empty */
    /* every window spans at most a factor 10^(1/10) (past its first point) */
    for (size_t k = 1; k < w; k++)
        ck_assert(t[start[k + 1] - 1] < t[start[k]] * pow(10.0, 0.1) + 1.0);
    /* the cap */
    ck_assert_uint_eq(ft_fit_log_windows(t, 10001, 10, 5, start), 5);
}
END_TEST

START_TEST(F_log_windows_of_forged_times_end)
{
    /* Issue 10, bug 4: t = inf made the split loop for ever.  A t that is
     * not finite ends the windows; times that do not increase never loop. */
    double t[6] = {0, 1, 2, INFINITY, 5, 6};
    size_t start[11];
    size_t w = ft_fit_log_windows(t, 6, 10, 10, start);
    ck_assert_uint_eq(w, 3); /* {0}, {1}, {2} */
    ck_assert_uint_eq(start[w], 3);
    t[3] = NAN;
    ck_assert_uint_eq(ft_fit_log_windows(t, 6, 10, 10, start), 3);
    t[0] = INFINITY;
    ck_assert_uint_eq(ft_fit_log_windows(t, 6, 10, 10, start), 0);
    ck_assert_uint_eq(start[0], 0);
    double down[5] = {0, 100, 50, 20, 10}; /* decreasing: all below 100's edge */
    w = ft_fit_log_windows(down, 5, 10, 10, start);
    ck_assert_uint_eq(w, 2);
    ck_assert_uint_eq(start[w], 5);
    double same[4] = {5, 5, 5, 5}; /* repeated: one window, no loop */
    ck_assert_uint_eq(ft_fit_log_windows(same, 4, 10, 10, start), 1);
    ck_assert_uint_eq(start[1], 4);
}
END_TEST

/* F7 on exact data R = h / (2 chi_0 x): chi_0 and the slope -1 come back
 * to 1e-9; with errors, noisy data (sd 3% of R) give chi_0 within 4 of its
 * standard errors; data that do not follow 1/x (R = c / x^2) give slope -2
 * and a Birge ratio above 1; fewer than 3 points are refused. */
START_TEST(F7_walls_at_small_R)
{
    double x[8], R[8], Re[8], h[8];
    ft_fit_result slope, chi0;
    double birge;
    for (size_t i = 0; i < 8; i++) {
        x[i] = 1.0 + 0.5 * (double)i;
        h[i] = 50.0;
        R[i] = h[i] / (2.0 * 400.0 * x[i]);
        Re[i] = 0.03 * R[i];
    }
    ck_assert_int_eq(ft_fit_walls(x, R, NULL, h, 8, &slope, &chi0, &birge), FT_OK);
    ck_assert_msg(fabs(chi0.value[0] / 400.0 - 1) < 1e-9, "chi_0 = %.12g", chi0.value[0]);
    ck_assert_str_eq(chi0.names[0], "chi_0");
    ck_assert(birge == 1.0);
    ck_assert_msg(fabs(slope.value[1] + 1.0) < 1e-9, "slope %.12g", slope.value[1]);
    /* h from point to point: chi_0 still exact */
    for (size_t i = 0; i < 8; i++) {
        h[i] = 50.0 + (double)i;
        R[i] = h[i] / (2.0 * 400.0 * x[i]);
    }
    ck_assert_int_eq(ft_fit_walls(x, R, NULL, h, 8, &slope, &chi0, &birge), FT_OK);
    ck_assert_msg(fabs(chi0.value[0] / 400.0 - 1) < 1e-9, "chi_0 = %.12g", chi0.value[0]);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(g, 77);
    double noisy[8];
    for (size_t i = 0; i < 8; i++)
        noisy[i] = R[i] + gsl_ran_gaussian(g, Re[i]);
    ck_assert_int_eq(ft_fit_walls(x, noisy, Re, h, 8, &slope, &chi0, &birge), FT_OK);
    ck_assert_msg(fabs(chi0.value[0] - 400.0) < 4 * chi0.error[0], "chi_0 = %g +- %g (seed 77)",
                  chi0.value[0], chi0.error[0]);
    for (size_t i = 0; i < 8; i++)
        R[i] = 0.05 / (x[i] * x[i]);
    ck_assert_int_eq(ft_fit_walls(x, R, Re, h, 8, &slope, &chi0, &birge), FT_OK);
    ck_assert_msg(fabs(slope.value[1] + 2.0) < 1e-9, "slope %.12g", slope.value[1]);
    ck_assert_msg(birge > 1.0, "Birge ratio %g", birge);
    ck_assert_int_eq(ft_fit_walls(x, R, Re, h, 2, &slope, &chi0, &birge), FT_ERR_RANGE);
    ck_assert(!slope.converged && strstr(slope.message, "too few for F7") != NULL);
    gsl_rng_free(g);
}
END_TEST

/* F4's law at a point: R = 1 - (chi/h)(1 - e^(-h/chi)); at small k = h/chi
 * it tends to k/2 - k^2/6, to full relative precision (the series branch,
 * and the expm1 branch just above it). */
START_TEST(F4_janssen_at)
{
    ck_assert(fabs(ft_fit_janssen_at(1.0, 50.0) - (1.0 - (1.0 - exp(-50.0)) / 50.0)) < 1e-15);
    double k = 1e-10;
    ck_assert(fabs(ft_fit_janssen_at(1.0 / k, 1.0) / (k / 2 - k * k / 6) - 1) < 1e-15);
    /* the expm1 branch loses about 4.4e-16 / k of relative precision to
     * cancellation (2e-13 at k = 2e-3); the series' next term k^5/720 is
     * 4e-14 of R there: 1e-12 */
    k = 2e-3;
    double series = k / 2 - k * k / 6 + k * k * k / 24 - k * k * k * k / 120;
    ck_assert(fabs(ft_fit_janssen_at(1.0 / k, 1.0) / series - 1) < 1e-12);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("fits (F1-F5)");
    TCase *tc = tcase_create("fits");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, F1_inverse_logarithmic_law);
    tcase_add_test(tc, F8_stretched_exponential);
    tcase_add_test(tc, F2_tanh_threshold);
    tcase_add_test(tc, F3_line_through_origin_and_with_intercept);
    tcase_add_test(tc, F4_janssen);
    tcase_add_test(tc, F4_janssen_pooled_heights);
    tcase_add_test(tc, F5_mobility_power_law);
    tcase_add_test(tc, F_refusals);
    tcase_add_test(tc, F_degenerate_inputs_are_errors);
    tcase_add_test(tc, F_laws_at_a_point);
    tcase_add_test(tc, F_log_windows);
    tcase_add_test(tc, F_log_windows_of_forged_times_end);
    tcase_add_test(tc, F7_walls_at_small_R);
    tcase_add_test(tc, F4_janssen_at);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
