/* test_fit_nomem.c - the library never aborts (analysis.h): an allocation
 * failure anywhere inside a fit, GSL's own allocations included, returns
 * FT_ERR_NOMEM with GSL's default error handler installed, the one that
 * prints and aborts; nothing leaks; the host's handler is back afterwards.
 *
 * GSL is linked statically here (tests/CMakeLists.txt) so that the
 * link-time wrappers of malloc, calloc, realloc and free
 * (support/failalloc.c) reach the allocations inside libgsl too.  For each
 * fit, the k-th allocation fails for k = 0, 1, 2, ... until the fit
 * succeeds.
 *
 * GSL's own leaks are told apart from frictris's.  GSL 2.7 leaks when an
 * allocation fails inside some of its constructors: gsl_matrix_alloc
 * (matrix/init_source.c) keeps the matrix struct it allocated when the
 * block's allocation fails, and gsl_multifit_nlinear_alloc's trust-region
 * state (multifit_nlinear/trust.c, trust_alloc) keeps what it allocated
 * before the failing vector, and gsl_multifit_nlinear_covar does not check
 * its temporaries at all (frictris's handler ends it when one cannot be
 * allocated, fit.c, and the ones allocated before are lost).  The first is
 * mended by the wrapper of gsl_matrix_alloc below; a failure injected
 * inside gsl_multifit_nlinear_alloc or _covar (seen by their wrappers) may
 * leak GSL's blocks.
 * Every other failure must leak nothing: frictris frees everything it and
 * GSL's constructors handed it.  (--wrap reaches GSL's calls because GSL
 * is linked statically, tests/CMakeLists.txt.) */
#include "failalloc.h"

#include "frictris/analysis.h"

#include <check.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

gsl_matrix *__real_gsl_matrix_alloc(size_t n1, size_t n2);
gsl_matrix *__wrap_gsl_matrix_alloc(size_t n1, size_t n2);

gsl_matrix *__wrap_gsl_matrix_alloc(size_t n1, size_t n2)
{
    ts_fail_mark();
    gsl_matrix *m = __real_gsl_matrix_alloc(n1, n2);
    void *first = ts_fail_first_since_mark();
    if (m == NULL && first != NULL)
        free(first); /* the struct GSL left behind */
    return m;
}

gsl_multifit_nlinear_workspace *__real_gsl_multifit_nlinear_alloc(
    const gsl_multifit_nlinear_type *T, const gsl_multifit_nlinear_parameters *params, size_t n,
    size_t p);
gsl_multifit_nlinear_workspace *__wrap_gsl_multifit_nlinear_alloc(
    const gsl_multifit_nlinear_type *T, const gsl_multifit_nlinear_parameters *params, size_t n,
    size_t p);

static int failed_inside_gsl = 0; /* the injected failure was in one of them */

gsl_multifit_nlinear_workspace *__wrap_gsl_multifit_nlinear_alloc(
    const gsl_multifit_nlinear_type *T, const gsl_multifit_nlinear_parameters *params, size_t n,
    size_t p)
{
    int before = ts_fail_fired();
    gsl_multifit_nlinear_workspace *w = __real_gsl_multifit_nlinear_alloc(T, params, n, p);
    failed_inside_gsl |= !before && ts_fail_fired();
    return w;
}

int __real_gsl_multifit_nlinear_covar(const gsl_matrix *J, double epsrel, gsl_matrix *covar);
int __wrap_gsl_multifit_nlinear_covar(const gsl_matrix *J, double epsrel, gsl_matrix *covar);

static int in_covar = 0; /* still 1 after the fit: it left covar by frictris's jump */

int __wrap_gsl_multifit_nlinear_covar(const gsl_matrix *J, double epsrel, gsl_matrix *covar)
{
    /* still in_covar: the last call never returned (frictris jumped out of
     * it at an allocation failure), and later fits of the same call (the
     * study's) must not clear that */
    failed_inside_gsl |= in_covar && ts_fail_fired();
    int before = ts_fail_fired();
    in_covar = 1;
    int status = __real_gsl_multifit_nlinear_covar(J, epsrel, covar);
    in_covar = 0;
    failed_inside_gsl |= !before && ts_fail_fired();
    return status;
}

enum { N = 40 };
static double t[N], rho[N], w[N], rinf[N], x[N], R[N], h[N], mrho[N], mu[N];

/* Noise-free data of each law, with parameters the fits recover. */
static void make_data(void)
{
    for (int i = 0; i < N; i++) {
        double u = (double)i;
        t[i] = pow(10.0, 0.1 * u) - 1.0;
        rho[i] = 0.85 - 0.1 / (1.0 + 0.5 * log(1.0 + t[i] / 3.0));
        w[i] = pow(2.0, 0.25 * u);
        rinf[i] = 0.8 + 0.05 * tanh((log(w[i]) - log(12.0)) / 0.7);
        x[i] = 0.1 + 0.05 * u;
        h[i] = 40.0;
        double chi = 9.0 * x[i];
        R[i] = 1.0 - (chi / h[i]) * (1.0 - exp(-h[i] / chi));
        mrho[i] = 0.8 + 0.004 * u;
        mu[i] = 0.01 + 2.0 * pow(0.97 - mrho[i], 1.5);
    }
}

static ft_error fit(int which, ft_fit_result *r)
{
    switch (which) {
    case 1: return ft_fit_inverse_log(t, rho, NULL, N, r);
    case 2: return ft_fit_tanh(w, rinf, NULL, N, r);
    case 3: return ft_fit_line(x, R, rho, N, 0, r); /* weighted: the weights are allocated */
    case 4: return ft_fit_janssen(x, R, NULL, N, h, r);
    default: return ft_fit_mobility(mrho, mu, NULL, N, 0.97, r);
    }
}

static int host_handler_calls = 0;
static void host_handler(const char *reason, const char *file, int line, int gsl_errno)
{
    (void)reason, (void)file, (void)line, (void)gsl_errno;
    host_handler_calls++;
}

START_TEST(F_allocation_failures_in_fits_are_errors_not_aborts)
{
    make_data();
    gsl_set_error_handler(NULL); /* GSL's default: print and abort() */
    for (int which = 1; which <= 5; which++) {
        ft_fit_result r;
        long k = 0, gsl_leaks = 0;
        for (;; k++) {
            long before = ts_fail_live();
            failed_inside_gsl = in_covar = 0;
            ts_fail_arm(k);
            ft_error err = fit(which, &r);
            int injected = ts_fail_disarm();
            long leaked = ts_fail_live() - before;
            failed_inside_gsl |= in_covar;
            ck_assert_msg(leaked == 0 || failed_inside_gsl,
                          "F%d: allocation %ld: %ld blocks leaked", which, k, leaked);
            gsl_leaks += leaked > 0;
            if (!injected) {
                ck_assert_msg(err == FT_OK, "F%d: %s", which, r.message);
                break;
            }
            ck_assert_msg(err == FT_ERR_NOMEM, "F%d: allocation %ld failed: error %d (%s)", which,
                          k, err, r.message);
            ck_assert_str_eq(r.message, "out of memory");
            ck_assert_msg(r.converged == 0, "F%d: allocation %ld: error %d with converged = 1",
                          which, k, err);
        }
        /* F3 allocates its weights only; the others GSL's workspaces */
        ck_assert_msg(k >= 1, "F%d: no allocation was failed", which);
        printf("F%d: %ld allocations failed one at a time, %ld of them leaking inside GSL's "
               "constructors\n",
               which, k, gsl_leaks);
        if (which != 3)
            ck_assert_msg(k >= 5, "F%d: only %ld allocations: GSL's were not reached", which, k);
    }
}
END_TEST

START_TEST(F_host_error_handler_is_restored)
{
    make_data();
    gsl_set_error_handler(host_handler);
    ft_fit_result r;
    for (int which = 1; which <= 5; which++) {
        ts_fail_arm(3); /* inside the fit: GSL's handler would be called */
        (void)fit(which, &r);
        (void)ts_fail_disarm();
        ck_assert_int_eq(fit(which, &r), FT_OK);
    }
    ck_assert_int_eq(host_handler_calls, 0);                /* the fits switched it off */
    ck_assert(gsl_set_error_handler(NULL) == host_handler); /* and put it back */
}
END_TEST

/* A4 and F6 under allocation failure: every failure is reported
 * (FT_ERR_NOMEM) or has no effect on the results (one inside the point
 * analysis's own F5, which the study does not use), and nothing leaks but
 * GSL's constructors' blocks.  The study makes about 8000 allocations, most
 * of them GSL's workspaces, start after start, the same few paths again:
 * the first 300 (the study's and the bootstrap's own buffers, the first
 * fits) fail one at a time, then every 5th, so that the test takes seconds,
 * not a minute. */
static ft_trace traces[2];

static void make_traces(void)
{
    for (size_t s = 0; s < 2; s++) {
        ft_trace *tr = &traces[s];
        tr->n = 101;
        double **col[6] = {&tr->t, &tr->rho, &tr->mu, &tr->R, &tr->phi, &tr->N};
        for (int c = 0; c < 6; c++)
            *col[c] = calloc(tr->n, sizeof(double));
        for (size_t i = 0; i < tr->n; i++) {
            tr->t[i] = (double)i;
            tr->rho[i] = 0.9 - 0.15 / (1.0 + 0.5 * log1p((double)i / 5.0)) + 0.002 * (double)s;
            tr->mu[i] = i ? 0.01 + 30.0 * pow(0.9 - tr->rho[i], 2.0) : 0.0;
        }
    }
}

static ft_error study(ft_mobility_estimate *est)
{
    const ft_mobility_choice *ch;
    size_t n = ft_mobility_choices(&ch);
    const ft_mobility_choice some[2] = {ch[0], ch[6]}; /* A3, raw (started from A3's fit) */
    (void)n;
    return ft_mobility_study(traces, 2, some, 2, 2, 1, est);
}

START_TEST(F6_allocation_failures_are_errors_or_harmless)
{
    make_traces();
    gsl_set_error_handler(NULL);
    ft_mobility_estimate want[2], got[2];
    ck_assert_int_eq(study(want), FT_OK);
    long k = 0, harmless = 0, tried = 0;
    for (;; k += k < 300 ? 1 : 5, tried++) {
        long before = ts_fail_live();
        failed_inside_gsl = in_covar = 0;
        ts_fail_arm(k);
        ft_error err = study(got);
        int injected = ts_fail_disarm();
        long leaked = ts_fail_live() - before;
        failed_inside_gsl |= in_covar;
        ck_assert_msg(leaked == 0 || failed_inside_gsl,
                      "allocation %ld: %ld blocks leaked (inside GSL %d, error %d)", k, leaked,
                      failed_inside_gsl, err);
        if (!injected)
            break;
        ck_assert_msg(err == FT_ERR_NOMEM || err == FT_OK, "allocation %ld: error %d", k, err);
        if (err == FT_OK) {
            harmless++;
            for (size_t c = 0; c < 2; c++)
                ck_assert_msg(memcmp(&got[c].param, &want[c].param, sizeof want[c].param) == 0,
                              "allocation %ld failed unreported, and changed choice %zu", k, c);
        }
    }
    printf("F6: %ld of %ld allocations failed one at a time (%ld of them in the point's own F5, "
           "harmless)\n",
           tried, k, harmless);
    ck_assert(k > 20);
    for (size_t s = 0; s < 2; s++)
        ft_trace_clear(&traces[s]);
}
END_TEST

/* A6 on a small sweep: boxes 20, 40 x six w_c x 2 seeds, saturating traces
 * of 200 taps made in memory (a frozen-looking plateau whose level follows
 * a tanh in w_c). */
static ft_error sweep_load(void *ctx, size_t folder, const char *trace, ft_trace *tr, ft_diag *diag)
{
    (void)ctx, (void)folder;
    int L = 0, wc = 0, seed = 0;
    if (sscanf(trace, "r/%d-%d-%d.csv", &L, &wc, &seed) != 3)
        return FT_ERR_ARG;
    char text[64 * 210];
    size_t n = (size_t)snprintf(text, sizeof text, "t,rho,mu,R,phi,N\n");
    double plateau = 0.85 + 0.05 * tanh(log(wc / (0.45 * L)) / 0.6) + 0.004 * seed;
    for (int k = 0; k <= 200; k++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%d,%.12g,%.6g,%.6g,0.2,%d\n", k,
                              plateau - 0.05 * exp(-k / 20.0) + 0.001 * ((k * 7 + seed) % 5),
                              0.02 * exp(-k / 20.0), wc < 10 ? 0.01 * seed : 0.0, L * L / 3);
    return ft_trace_parse(text, n, trace, tr, diag);
}

static ft_sweep_index *sweep_idx;

static ft_error sweep_bootstrap(ft_sweep_analysis **out)
{
    const char *folders[1] = {"f"};
    ft_diag d;
    ft_error err = ft_sweep_analysis_new((const ft_sweep_index *const *)&sweep_idx, folders, 1, out,
                                         &d);
    if (err == FT_OK)
        err = ft_sweep_analysis_run(*out, 0, 0, sweep_load, NULL, &d);
    return err;
}

START_TEST(A6_allocation_failures_are_errors)
{
    char text[4096];
    size_t n = (size_t)snprintf(text, sizeof text, "run,width,w_c,seed,trace\n"), run = 0;
    static const int wcs[6] = {2, 5, 9, 14, 20, 40};
    for (int L = 20; L <= 40; L += 20)
        for (int k = 0; k < 6; k++)
            for (int s = 1; s <= 2; s++, run++)
                n += (size_t)snprintf(text + n, sizeof text - n, "%zu,%d,%d,%d,r/%d-%d-%d.csv\n",
                                      run, L, wcs[k] * L / 20, s, L, wcs[k] * L / 20, s);
    ft_diag d;
    ck_assert_int_eq(ft_sweep_index_parse(text, n, "index.csv", &sweep_idx, &d), FT_OK);
    gsl_set_error_handler(NULL);
    /* the failures are injected in the bootstrap only: the analysis before
     * it must stay as it was, and free everything */
    long k = 0, tried = 0;
    ft_sweep_analysis *a = NULL;
    ck_assert_int_eq(sweep_bootstrap(&a), FT_OK);
    for (;; k += k < 100 ? 1 : 37, tried++) {
        long before = ts_fail_live();
        failed_inside_gsl = in_covar = 0;
        ts_fail_arm(k);
        ft_error err = ft_sweep_analysis_bootstrap(a, 2, 1, &d);
        int injected = ts_fail_disarm();
        failed_inside_gsl |= in_covar;
        long leaked = ts_fail_live() - before;
        ck_assert_msg(err == FT_ERR_NOMEM || err == FT_OK, "allocation %ld: error %d", k, err);
        /* a failed bootstrap leaves the analysis as before the call (it is
         * tried again with the next k), having freed what it allocated */
        ck_assert_msg(err == FT_OK || leaked == 0 || failed_inside_gsl,
                      "allocation %ld: %ld blocks leaked", k, leaked);
        if (!injected)
            break;
        if (err == FT_OK) { /* a failure that changed nothing: a fresh analysis */
            ft_sweep_analysis_free(a);
            ck_assert_int_eq(sweep_bootstrap(&a), FT_OK);
        }
    }
    ft_sweep_analysis_free(a);
    printf("A6: %ld of %ld allocations of the bootstrap failed one at a time\n", tried, k);
    ck_assert(k > 20);
    ft_sweep_index_free(sweep_idx);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("fits under allocation failure (GSL linked statically)");
    TCase *tc = tcase_create("nomem");
    tcase_set_timeout(tc, 240);
    tcase_add_test(tc, F_allocation_failures_in_fits_are_errors_not_aborts);
    tcase_add_test(tc, F_host_error_handler_is_restored);
    tcase_add_test(tc, F6_allocation_failures_are_errors_or_harmless);
    tcase_add_test(tc, A6_allocation_failures_are_errors);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? 0 : 1;
}
