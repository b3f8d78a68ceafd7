/* fit.c - the paper's fits (spec/ANALYSIS.md F1-F5) with GSL.
 *
 * Nonlinear fits use gsl_multifit_nlinear (trust region with
 * Levenberg-Marquardt steps) with analytic Jacobians.  Parameters that must
 * be positive are fitted as logarithms and reported with delta-method
 * errors.  Every fit starts from several points and keeps the best converged
 * one, so that a poor first guess does not decide the answer.  Standard
 * errors: with data errors (sigma) given, sqrt of the covariance diagonal;
 * without, scaled by sqrt(chi2 / dof) (the residuals estimate the noise).
 *
 * Every public function runs with the handler on_gsl_error() below in place of
 * the host's (GUARDED), and puts the host's back before it returns: GSL then
 * reports a failure (an allocation, say) as a status and never aborts.  One
 * GSL function does not check its own allocations: gsl_multifit_nlinear_covar
 * (GSL 2.7) would go on with a NULL matrix; around it, and only there, the
 * handler turns GSL_ENOMEM into a jump back to solve(), which reports
 * FT_ERR_NOMEM. */
#include "analysis_internal.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <setjmp.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* A model: value at x and gradient with respect to the (internal) parameters. */
typedef double (*model_fn)(const double *par, double x, const void *extra, double *grad);

typedef struct problem {
    model_fn model;
    const double *x, *y;
    size_t n, p;
    const void *extra;
} problem;

static int residuals(const gsl_vector *par, void *data, gsl_vector *f)
{
    const problem *pb = data;
    double grad[FT_FIT_MAX_PARAMS];
    for (size_t i = 0; i < pb->n; i++) {
        double m = pb->model(par->data, pb->x[i], pb->extra, grad);
        if (!isfinite(m))
            return GSL_EDOM;
        gsl_vector_set(f, i, m - pb->y[i]);
    }
    return GSL_SUCCESS;
}

static int jacobian(const gsl_vector *par, void *data, gsl_matrix *J)
{
    const problem *pb = data;
    double grad[FT_FIT_MAX_PARAMS];
    for (size_t i = 0; i < pb->n; i++) {
        (void)pb->model(par->data, pb->x[i], pb->extra, grad);
        for (size_t j = 0; j < pb->p; j++) {
            if (!isfinite(grad[j]))
                return GSL_EDOM;
            gsl_matrix_set(J, i, j, grad[j]);
        }
    }
    return GSL_SUCCESS;
}

/* Where an allocation failure inside gsl_multifit_nlinear_covar jumps to
 * (NULL outside it); per thread, as GSL's own state is not. */
static _Thread_local jmp_buf *covar_nomem = NULL;

/* The handler of every GSL call made here (GUARDED): errors are statuses,
 * as with gsl_set_error_handler_off(), except an allocation failure inside
 * the covariance (see the top of the file). */
static void on_gsl_error(const char *reason, const char *file, int line, int gsl_errno)
{
    (void)reason, (void)file, (void)line;
    if (gsl_errno == GSL_ENOMEM && covar_nomem != NULL)
        longjmp(*covar_nomem, 1);
}

/* gsl_multifit_nlinear_covar, with an allocation failure reported as
 * GSL_ENOMEM (its temporaries are then lost: GSL's, not ours). */
static int covariance(const gsl_matrix *J, gsl_matrix *covar)
{
    jmp_buf jump;
    if (setjmp(jump) != 0) {
        covar_nomem = NULL;
        return GSL_ENOMEM;
    }
    covar_nomem = &jump;
    int status = gsl_multifit_nlinear_covar(J, 0.0, covar);
    covar_nomem = NULL;
    return status;
}

/* The fit's outcome from the converged workspace: par, err (internal),
 * chi2; 1 if every value is finite, 0 if not, -1 when out of memory. */
static int outcome(const problem *pb, const double *sigma, gsl_multifit_nlinear_workspace *w,
                   gsl_matrix *covar, double *par, double *err, double *chi2, size_t *iterations)
{
    int status = covariance(gsl_multifit_nlinear_jac(w), covar);
    if (status != GSL_SUCCESS)
        return status == GSL_ENOMEM ? -1 : 0;
    gsl_vector *f = gsl_multifit_nlinear_residual(w);
    double c2 = 0.0;
    gsl_blas_ddot(f, f, &c2);
    size_t dof = pb->n > pb->p ? pb->n - pb->p : 1;
    double scale = sigma ? 1.0 : sqrt(c2 / (double)dof);
    int ok = 1;
    for (size_t j = 0; j < pb->p; j++) {
        par[j] = gsl_vector_get(w->x, j);
        err[j] = scale * sqrt(gsl_matrix_get(covar, j, j));
        ok &= isfinite(par[j]) && isfinite(err[j]);
    }
    *chi2 = c2;
    *iterations = gsl_multifit_nlinear_niter(w);
    return ok;
}

/* One fit from the start x0 (internal parameters).  Returns 1 if it
 * converged, 0 if not, -1 when out of memory; fills par, err (internal),
 * chi2. */
static int solve(const problem *pb, const double *sigma, const double *x0, double *par, double *err,
                 double *chi2, size_t *iterations)
{
    gsl_multifit_nlinear_parameters fp = gsl_multifit_nlinear_default_parameters();
    gsl_multifit_nlinear_workspace *w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &fp,
                                                                   pb->n, pb->p);
    gsl_vector *x = gsl_vector_alloc(pb->p), *wts = gsl_vector_alloc(pb->n);
    gsl_matrix *covar = gsl_matrix_alloc(pb->p, pb->p);
    int ok = 0;
    if (w == NULL || x == NULL || wts == NULL || covar == NULL) {
        ok = -1;
        goto done;
    }
    for (size_t j = 0; j < pb->p; j++)
        gsl_vector_set(x, j, x0[j]);
    for (size_t i = 0; i < pb->n; i++)
        gsl_vector_set(wts, i, sigma ? 1.0 / (sigma[i] * sigma[i]) : 1.0);
    gsl_multifit_nlinear_fdf fdf;
    memset(&fdf, 0, sizeof fdf);
    fdf.f = residuals;
    fdf.df = jacobian;
    fdf.n = pb->n;
    fdf.p = pb->p;
    fdf.params = (void *)pb;
    if (gsl_multifit_nlinear_winit(x, wts, &fdf, w) != GSL_SUCCESS)
        goto done;
    int info = 0;
    int status = gsl_multifit_nlinear_driver(500, 1e-10, 1e-10, 1e-10, NULL, NULL, &info, w);
    if (status == GSL_ENOMEM)
        ok = -1;
    else if (status == GSL_SUCCESS)
        ok = outcome(pb, sigma, w, covar, par, err, chi2, iterations);
done:
    gsl_multifit_nlinear_free(w);
    gsl_vector_free(x);
    gsl_vector_free(wts);
    gsl_matrix_free(covar);
    return ok;
}

/* An allocation failed: r says so. */
static ft_error out_of_memory(ft_fit_result *r)
{
    r->converged = 0;
    snprintf(r->message, sizeof r->message, "out of memory");
    return FT_ERR_NOMEM;
}

/* Runs solve() from every start and keeps the converged fit with the least
 * chi2.  FT_OK (converged or not: r->converged says), or FT_ERR_NOMEM. */
static ft_error best_of(const problem *pb, const double *sigma, const double *starts,
                        size_t n_starts, ft_fit_result *r, double *par, double *err)
{
    double best = INFINITY;
    double p[FT_FIT_MAX_PARAMS], e[FT_FIT_MAX_PARAMS], c2;
    size_t it = 0;
    r->converged = 0;
    for (size_t s = 0; s < n_starts; s++) {
        int st = solve(pb, sigma, starts + s * pb->p, p, e, &c2, &it);
        if (st < 0)
            return out_of_memory(r); /* whatever an earlier start gave */
        if (st == 0)
            continue;
        if (c2 < best) {
            best = c2;
            memcpy(par, p, pb->p * sizeof *p);
            memcpy(err, e, pb->p * sizeof *e);
            r->converged = 1;
            r->iterations = it;
        }
    }
    r->n = pb->n;
    r->p = pb->p;
    r->chi2 = best;
    for (size_t j = 0; r->converged && j < pb->p; j++)
        if (!(err[j] < fabs(par[j]) + 1.0)) { /* internal parameters: logs and offsets */
            snprintf(r->message, sizeof r->message,
                     "converged, but the data do not determine every parameter (%s has a standard "
                     "error larger than itself)",
                     r->names[j]);
            break;
        }
    r->chi2_dof = r->converged ? best / (double)(pb->n > pb->p ? pb->n - pb->p : 1) : NAN;
    if (!r->converged)
        snprintf(r->message, sizeof r->message,
                 "the fit did not converge from any of its %zu starting points", n_starts);
    return FT_OK;
}

/* The end of every fit: a result that did not converge, or whose values or
 * errors are not finite (a degenerate problem), is an error, never FT_OK
 * with NaN. */
static ft_error verdict(ft_fit_result *r)
{
    if (!r->converged)
        return FT_ERR_CONVERGE;
    for (size_t j = 0; j < r->p; j++)
        if (!isfinite(r->value[j]) || !isfinite(r->error[j])) {
            r->converged = 0;
            ft_snprintf(r->message, sizeof r->message, "degenerate data: %s came out as %g +- %g",
                        r->names[j], r->value[j], r->error[j]);
            return FT_ERR_RANGE;
        }
    return FT_OK;
}

/* frictris's GSL error handler around call (which must not return early),
 * the host's back afterwards (analysis.h); r starts empty, whatever the
 * call returns. */
#define GUARDED(r, call)                                                                           \
    do {                                                                                           \
        memset((r), 0, sizeof *(r));                                                               \
        gsl_error_handler_t *host_ = gsl_set_error_handler(on_gsl_error);                          \
        err = (call);                                                                              \
        gsl_set_error_handler(host_);                                                              \
        if (err != FT_OK && (r)->message[0] == '\0') /* every failure gives its reason */          \
            snprintf((r)->message, sizeof(r)->message, "%s", fit_failure_text(err));               \
    } while (0)

/* The reason of a failure that no check named: the error's own. */
static const char *fit_failure_text(ft_error err)
{
    return err == FT_ERR_CONVERGE ? "no start converged" : ft_error_message(err);
}

static void set_names(ft_fit_result *r, const char *const *names, size_t p)
{
    for (size_t j = 0; j < p; j++)
        r->names[j] = names[j];
    r->p = p;
}

static ft_error check_data(const double *x, const double *y, const double *sigma, size_t n,
                           size_t p, ft_fit_result *r)
{
    memset(r, 0, sizeof *r);
    if (n <= p) {
        snprintf(r->message, sizeof r->message, "%zu data points for %zu parameters", n, p);
        return FT_ERR_RANGE;
    }
    for (size_t i = 0; i < n; i++)
        if (!isfinite(x[i]) || !isfinite(y[i]) ||
            (sigma && !(sigma[i] > 0 && isfinite(sigma[i])))) {
            snprintf(r->message, sizeof r->message,
                     "data point %zu is not finite (or its sigma <= 0)", i);
            return FT_ERR_RANGE;
        }
    return FT_OK;
}

/* A law of p parameters needs data at p distinct x at least: with fewer,
 * some combination of its parameters is free, and a fit would converge to
 * values and errors that mean nothing (errors of 1e30, say). */
static ft_error check_spread(const double *x, size_t n, size_t p, const char *xname,
                             ft_fit_result *r)
{
    double seen[FT_FIT_MAX_PARAMS];
    size_t distinct = 0;
    for (size_t i = 0; i < n && distinct < p; i++) {
        bool fresh = true;
        for (size_t k = 0; k < distinct; k++)
            fresh &= x[i] != seen[k];
        if (fresh)
            seen[distinct++] = x[i];
    }
    if (distinct >= p)
        return FT_OK;
    snprintf(r->message, sizeof r->message,
             "%s takes %zu distinct value%s: too few for %zu parameters", xname, distinct,
             distinct == 1 ? "" : "s", p);
    return FT_ERR_RANGE;
}

/* ------------------------------------------------------------ F1 */

/* rho(t) = rho_inf - drho / (1 + B ln(1 + t / tau)); internal parameters
 * rho_inf, drho, ln B, ln tau. */
static double f1(const double *par, double t, const void *extra, double *grad)
{
    (void)extra;
    double B = exp(par[2]), tau = exp(par[3]);
    double g = log1p(t / tau), D = 1.0 + B * g;
    grad[0] = 1.0;
    grad[1] = -1.0 / D;
    grad[2] = par[1] * B * g / (D * D);
    grad[3] = -par[1] * B * (t / (tau + t)) / (D * D);
    return par[0] - par[1] / D;
}

/* The data's range for a law of rho(t) of 4 parameters (F1, F8), after
 * its checks: the largest rho, the span (at least 1e-3), the first
 * window's rho and the largest t. */
typedef struct time_range {
    double hi, span, first, tmax;
} time_range;

static ft_error time_law_data(const double *t, const double *rho, const double *sigma, size_t n,
                              const char *const *names, ft_fit_result *r, time_range *tr)
{
    ft_error err = check_data(t, rho, sigma, n, 4, r);
    if (err == FT_OK)
        err = check_spread(t, n, 4, "t", r);
    set_names(r, names, 4);
    if (err != FT_OK)
        return err;
    double lo = INFINITY, hi = -INFINITY, first = rho[0], tmax = 0;
    for (size_t i = 0; i < n; i++) {
        lo = fmin(lo, rho[i]);
        hi = fmax(hi, rho[i]);
        if (t[i] < t[0])
            first = rho[i];
        tmax = fmax(tmax, t[i]);
    }
    if (!(hi - lo > FT_RHO_ROUNDING)) { /* a frozen pile: no law to fit, parameters free */
        ft_snprintf(r->message, sizeof r->message, "every rho is %g: no law of rho(t) to fit", hi);
        return FT_ERR_RANGE;
    }
    *tr = (time_range){hi, fmax(hi - lo, 1e-3), first, tmax};
    return FT_OK;
}

/* The best of the starts of a law of rho(t) whose internal parameters are
 * rho_inf, drho and two logarithms (delta method: d exp(p) = exp(p) dp). */
static ft_error time_law_fit(const problem *pb, const double *sigma, const double *starts,
                             size_t n_starts, ft_fit_result *r)
{
    double par[4], e[4];
    ft_error err = best_of(pb, sigma, starts, n_starts, r, par, e);
    if (err != FT_OK || !r->converged)
        return err != FT_OK ? err : FT_ERR_CONVERGE;
    for (size_t j = 0; j < 4; j++) {
        r->value[j] = j < 2 ? par[j] : exp(par[j]);
        r->error[j] = j < 2 ? e[j] : r->value[j] * e[j];
    }
    return verdict(r);
}

static ft_error fit_inverse_log(const double *t, const double *rho, const double *sigma, size_t n,
                                ft_fit_result *r)
{
    static const char *const names[4] = {"rho_inf", "drho", "B", "tau"};
    time_range tr;
    ft_error err = time_law_data(t, rho, sigma, n, names, r, &tr);
    if (err != FT_OK)
        return err;
    /* Starting values: rho_inf a little above the late values, drho from
     * the earliest, B and tau over decades. */
    double hi = tr.hi, first = tr.first, tmax = tr.tmax, span = tr.span;
    double starts[4 * 12];
    size_t k = 0;
    static const double Bs[3] = {0.3, 1.0, 3.0};
    static const double taus[4] = {1.0, 10.0, 100.0, 1000.0};
    for (size_t b = 0; b < 3; b++)
        for (size_t q = 0; q < 4; q++, k++) {
            double ri = hi + 0.5 * span;
            starts[4 * k + 0] = ri;
            starts[4 * k + 1] = fmax(ri - first, span);
            starts[4 * k + 2] = log(Bs[b]);
            starts[4 * k + 3] = log(fmin(taus[q], fmax(tmax, 1.0)));
        }
    problem pb = {f1, t, rho, n, 4, NULL};
    return time_law_fit(&pb, sigma, starts, k, r);
}

/* ------------------------------------------------------------ F8 */

/* rho(t) = rho_inf - drho exp(-(t / tau)^b); internal parameters rho_inf,
 * drho, ln tau, ln b. */
static double f8(const double *par, double t, const void *extra, double *grad)
{
    (void)extra;
    double tau = exp(par[2]), b = exp(par[3]);
    double u = t / tau, ub = t > 0 ? pow(u, b) : 0.0, e = exp(-ub);
    double lu = t > 0 ? log(u) : 0.0;
    grad[0] = 1.0;
    grad[1] = -e;
    grad[2] = -par[1] * e * ub * b;     /* d/d ln tau: d ub = -b ub */
    grad[3] = par[1] * e * ub * lu * b; /* d/d ln b: d ub = ub ln u b */
    return par[0] - par[1] * e;
}

static ft_error fit_stretched(const double *t, const double *rho, const double *sigma, size_t n,
                              ft_fit_result *r)
{
    static const char *const names[4] = {"rho_inf", "drho", "tau", "b"};
    time_range tr;
    ft_error err = time_law_data(t, rho, sigma, n, names, r, &tr);
    if (err != FT_OK)
        return err;
    /* ANALYSIS.md F8's starts */
    double hi = tr.hi, first = tr.first, span = tr.span;
    static const double lift[2] = {0.05, 0.5}, taus[3] = {10.0, 100.0, 1000.0}, bs[2] = {0.3, 1.0};
    double starts[4 * 12];
    size_t k = 0;
    for (size_t a = 0; a < 2; a++)
        for (size_t q = 0; q < 3; q++)
            for (size_t c = 0; c < 2; c++, k++) {
                double ri = hi + lift[a] * span;
                starts[4 * k + 0] = ri;
                starts[4 * k + 1] = ri - first;
                starts[4 * k + 2] = log(taus[q]);
                starts[4 * k + 3] = log(bs[c]);
            }
    problem pb = {f8, t, rho, n, 4, NULL};
    return time_law_fit(&pb, sigma, starts, k, r);
}

/* ------------------------------------------------------------ F2 */

/* rho_inf(w_c) = a + b tanh((ln w_c - m) / s), x = ln w_c; m = ln w_c*. */
static double f2(const double *par, double x, const void *extra, double *grad)
{
    (void)extra;
    double u = (x - par[2]) / par[3], th = tanh(u), sech2 = 1.0 - th * th;
    grad[0] = 1.0;
    grad[1] = th;
    grad[2] = -par[1] * sech2 / par[3];
    grad[3] = -par[1] * sech2 * u / par[3];
    return par[0] + par[1] * th;
}

static ft_error fit_tanh(const double *w_c, const double *rho_inf, const double *sigma, size_t n,
                         ft_fit_result *r)
{
    static const char *const names[4] = {"a", "b", "w_c*", "s"};
    double *x = calloc(n ? n : 1, sizeof *x);
    if (x == NULL)
        return out_of_memory(r);
    for (size_t i = 0; i < n; i++)
        x[i] = w_c[i] > 0 ? log(w_c[i]) : NAN; /* w_c = inf or 0 cannot be fitted */
    ft_error err = check_data(x, rho_inf, sigma, n, 4, r);
    if (err == FT_OK)
        err = check_spread(x, n, 4, "w_c", r);
    set_names(r, names, 4);
    if (err != FT_OK) {
        free(x);
        return err;
    }
    double lo = INFINITY, hi = -INFINITY, xlo = INFINITY, xhi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        lo = fmin(lo, rho_inf[i]);
        hi = fmax(hi, rho_inf[i]);
        xlo = fmin(xlo, x[i]);
        xhi = fmax(xhi, x[i]);
    }
    double starts[4 * 15];
    size_t k = 0;
    static const double ss[3] = {0.2, 0.5, 1.5};
    for (size_t a = 0; a < 5; a++)
        for (size_t b = 0; b < 3; b++, k++) {
            starts[4 * k + 0] = 0.5 * (lo + hi);
            starts[4 * k + 1] = 0.5 * (hi - lo) + 1e-6;
            starts[4 * k + 2] = xlo + (xhi - xlo) * (0.1 + 0.2 * (double)a);
            starts[4 * k + 3] = ss[b];
        }
    problem pb = {f2, x, rho_inf, n, 4, NULL};
    double par[4], e[4];
    err = best_of(&pb, sigma, starts, k, r, par, e);
    free(x);
    if (err != FT_OK || !r->converged)
        return err != FT_OK ? err : FT_ERR_CONVERGE;
    /* s and -s, b and -b describe the same curve: report s > 0. */
    if (par[3] < 0) {
        par[3] = -par[3];
        par[1] = -par[1];
    }
    r->value[0] = par[0];
    r->error[0] = e[0];
    r->value[1] = par[1];
    r->error[1] = e[1];
    r->value[2] = exp(par[2]);
    r->error[2] = r->value[2] * e[2];
    r->value[3] = par[3];
    r->error[3] = e[3];
    return verdict(r);
}

/* ------------------------------------------------------------ F3 */

static ft_error fit_line(const double *x, const double *y, const double *sigma, size_t n,
                         int through_origin, ft_fit_result *r)
{
    size_t p = through_origin ? 1 : 2;
    ft_error err = check_data(x, y, sigma, n, p, r);
    static const char *const with[2] = {"intercept", "slope"};
    static const char *const origin[1] = {"slope"};
    set_names(r, through_origin ? origin : with, p);
    if (err != FT_OK)
        return err;
    /* a line through points of one x (or, through the origin, of x = 0)
     * has no slope: GSL would return NaN */
    bool spread = false;
    for (size_t i = 0; i < n; i++)
        spread |= through_origin ? x[i] != 0.0 : x[i] != x[0];
    if (!spread) {
        snprintf(r->message, sizeof r->message, "every x is %s: the slope is not determined",
                 through_origin ? "0" : "the same");
        return FT_ERR_RANGE;
    }
    double *w = NULL;
    if (sigma != NULL) {
        w = malloc(n * sizeof *w);
        if (w == NULL)
            return out_of_memory(r);
        for (size_t i = 0; i < n; i++)
            w[i] = 1.0 / (sigma[i] * sigma[i]);
    }
    double c0 = 0, c1 = 0, cov00 = 0, cov01 = 0, cov11 = 0, chi2 = 0;
    int st;
    if (through_origin)
        st = w ? gsl_fit_wmul(x, 1, w, 1, y, 1, n, &c1, &cov11, &chi2)
               : gsl_fit_mul(x, 1, y, 1, n, &c1, &cov11, &chi2);
    else
        st = w ? gsl_fit_wlinear(x, 1, w, 1, y, 1, n, &c0, &c1, &cov00, &cov01, &cov11, &chi2)
               : gsl_fit_linear(x, 1, y, 1, n, &c0, &c1, &cov00, &cov01, &cov11, &chi2);
    free(w);
    r->n = n;
    r->converged = st == GSL_SUCCESS;
    if (!r->converged) {
        snprintf(r->message, sizeof r->message, "the linear fit failed: %s", gsl_strerror(st));
        return FT_ERR_RANGE;
    }
    /* gsl_fit_mul/_linear (unweighted) already scale the covariance by the
     * residual variance; the weighted forms give the covariance from sigma. */
    r->chi2 = chi2;
    r->chi2_dof = chi2 / (double)(n - p);
    if (through_origin) {
        r->value[0] = c1;
        r->error[0] = sqrt(cov11);
    } else {
        r->value[0] = c0;
        r->error[0] = sqrt(cov00);
        r->value[1] = c1;
        r->error[1] = sqrt(cov11);
        r->covariance01 = cov01;
    }
    return verdict(r);
}

/* ------------------------------------------------------------ F4 */

/* R = 1 - (chi/h)(1 - exp(-h/chi)), chi = chi_0 x (x = w_c / w_c*); the
 * internal parameter is ln chi_0.  Each point has its own h: the points are
 * passed by index (x = i) and extra holds the arrays. */
typedef struct janssen_data {
    const double *x, *h;
} janssen_data;

static double f4(const double *par, double xi, const void *extra, double *grad)
{
    const janssen_data *jd = extra;
    size_t i = (size_t)xi;
    double h = jd->h[i], x = jd->x[i];
    double k = h / (exp(par[0]) * x);
    double em = exp(-k);
    /* (1 - e^-k)/k with its small-k limit, computed stably */
    double g = k > 1e-8 ? -expm1(-k) / k : 1.0 - 0.5 * k;
    /* dR/dk = (1 - e^-k (1 + k)) / k^2, dk/d ln chi_0 = -k */
    double dRdk = k > 1e-4 ? (-expm1(-k) - k * em) / (k * k) : 0.5 - k / 3.0;
    grad[0] = -k * dRdk;
    return 1.0 - g;
}

static ft_error fit_janssen(const double *x, const double *R, const double *sigma, size_t n,
                            const double *h, ft_fit_result *r)
{
    static const char *const names[1] = {"chi_0"};
    ft_error err = check_data(x, R, sigma, n, 1, r);
    set_names(r, names, 1);
    if (err != FT_OK)
        return err;
    double hmean = 0;
    for (size_t i = 0; i < n; i++) {
        if (!(h[i] > 0) || !isfinite(h[i])) {
            ft_snprintf(r->message, sizeof r->message,
                        "the height h = %g must be positive (point %zu)", h[i], i);
            return FT_ERR_RANGE;
        }
        if (!(x[i] > 0)) {
            snprintf(r->message, sizeof r->message, "w_c / w_c* must be positive (point %zu)", i);
            return FT_ERR_RANGE;
        }
        hmean += h[i] / (double)n;
    }
    bool wall = false;
    for (size_t i = 0; i < n; i++)
        wall |= R[i] != 0;
    if (!wall) {
        /* R = 0 is the law's limit chi -> inf: no chi_0 to fit */
        snprintf(r->message, sizeof r->message, "every R is 0: the walls carry nothing to fit");
        return FT_ERR_RANGE;
    }
    double *index = malloc(n * sizeof *index);
    if (index == NULL)
        return out_of_memory(r);
    for (size_t i = 0; i < n; i++)
        index[i] = (double)i;
    double starts[8];
    double xmean = 0;
    for (size_t i = 0; i < n; i++)
        xmean += x[i] / (double)n;
    for (size_t k = 0; k < 8; k++) /* chi_0 x from h e^-5 to h e^2 (x: any unit, F4) */
        starts[k] = log(hmean / xmean) + (double)k - 5.0;
    janssen_data jd = {x, h};
    problem pb = {f4, index, R, n, 1, &jd};
    double par[1], e[1];
    err = best_of(&pb, sigma, starts, 8, r, par, e);
    free(index);
    if (err != FT_OK || !r->converged)
        return err != FT_OK ? err : FT_ERR_CONVERGE;
    r->value[0] = exp(par[0]);
    r->error[0] = r->value[0] * e[0];
    return verdict(r);
}

/* ------------------------------------------------------------ F5 */

/* mu_0 + c d^beta and its gradient in the internal mu_0, ln c, beta. */
static double power_law(const double *par, double d, double *grad)
{
    double c = exp(par[1]);
    double pw = pow(d, par[2]);
    grad[0] = 1.0;
    grad[1] = c * pw;
    grad[2] = c * pw * log(d);
    return par[0] + c * pw;
}

/* mu = mu_0 + c (rho_inf - rho)^beta; internal mu_0, ln c, beta; extra
 * points to rho_inf. */
static double f5(const double *par, double rho, const void *extra, double *grad)
{
    return power_law(par, *(const double *)extra - rho, grad);
}

/* A start of F5 (internal parameters) for the exponent beta: mu_0 at the
 * least mu, c so that the law spans the data's mu over dmax. */
static void f5_start(double *s, double mlo, double mhi, double dmax, double beta)
{
    s[0] = mlo;
    s[1] = log(fmax(mhi - mlo, 1e-12) / pow(dmax, beta));
    s[2] = beta;
}

/* F5's mu_0, c, beta from the internal parameters and their errors. */
static void f5_values(ft_fit_result *r, const double *par, const double *e)
{
    r->value[0] = par[0];
    r->error[0] = e[0];
    r->value[1] = exp(par[1]);
    r->error[1] = r->value[1] * e[1];
    r->value[2] = par[2];
    r->error[2] = e[2];
}

static const double F5_BETAS[5] = {0.5, 1.0, 2.0, 4.0, 6.0};

/* F5 from the starts given (n_starts of them, internal parameters), or
 * from its grid of exponents when starts is NULL. */
static ft_error fit_mobility(const double *rho, const double *mu, const double *sigma, size_t n,
                             double rho_inf, const double *given, size_t n_given, ft_fit_result *r)
{
    static const char *const names[3] = {"mu_0", "c", "beta"};
    ft_error err = check_data(rho, mu, sigma, n, 3, r);
    if (err == FT_OK)
        err = check_spread(rho, n, 3, "rho", r);
    set_names(r, names, 3);
    if (err != FT_OK)
        return err;
    double dmax = 0, mlo = INFINITY, mhi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (!(rho[i] < rho_inf)) {
            ft_snprintf(r->message, sizeof r->message,
                        "rho = %g at point %zu is not below rho_inf = %g", rho[i], i, rho_inf);
            return FT_ERR_RANGE;
        }
        dmax = fmax(dmax, rho_inf - rho[i]);
        mlo = fmin(mlo, mu[i]);
        mhi = fmax(mhi, mu[i]);
    }
    double starts[3 * 5];
    for (size_t k = 0; k < 5; k++)
        f5_start(starts + 3 * k, mlo, mhi, dmax, F5_BETAS[k]);
    problem pb = {f5, rho, mu, n, 3, &rho_inf};
    double par[3], e[3];
    err = best_of(&pb, sigma, given ? given : starts, given ? n_given : 5, r, par, e);
    if (err != FT_OK || !r->converged)
        return err != FT_OK ? err : FT_ERR_CONVERGE;
    f5_values(r, par, e);
    return verdict(r);
}

/* F5 with rho_inf free: internal mu_0, ln c, beta, ln(rho_inf - max rho);
 * extra points to max rho, so that rho_inf stays above every rho. */
static double f5_free(const double *par, double rho, const void *extra, double *grad)
{
    double above = exp(par[3]);
    double d = *(const double *)extra + above - rho;
    double v = power_law(par, d, grad);
    grad[3] = grad[1] * par[2] / d * above; /* d(c d^beta)/d ln(above) */
    return v;
}

static ft_error fit_mobility_free(const double *rho, const double *mu, const double *sigma,
                                  size_t n, ft_fit_result *r)
{
    static const char *const names[4] = {"mu_0", "c", "beta", "rho_inf"};
    ft_error err = check_data(rho, mu, sigma, n, 4, r);
    if (err == FT_OK)
        err = check_spread(rho, n, 4, "rho", r);
    set_names(r, names, 4);
    if (err != FT_OK)
        return err;
    double top = -INFINITY, bottom = INFINITY, mlo = INFINITY, mhi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        top = fmax(top, rho[i]);
        bottom = fmin(bottom, rho[i]);
        mlo = fmin(mlo, mu[i]);
        mhi = fmax(mhi, mu[i]);
    }
    /* starts: rho_inf a little, some and far above the densest point, times
     * F5's grid of exponents */
    static const double above[3] = {1e-3, 1e-2, 0.05};
    double starts[4 * 15];
    for (size_t a = 0; a < 3; a++)
        for (size_t k = 0; k < 5; k++) {
            double *s = starts + 4 * (5 * a + k);
            f5_start(s, mlo, mhi, top + above[a] - bottom, F5_BETAS[k]);
            s[3] = log(above[a]);
        }
    problem pb = {f5_free, rho, mu, n, 4, &top};
    double par[4], e[4];
    err = best_of(&pb, sigma, starts, 15, r, par, e);
    if (err != FT_OK || !r->converged)
        return err != FT_OK ? err : FT_ERR_CONVERGE;
    f5_values(r, par, e);
    r->value[3] = top + exp(par[3]);
    r->error[3] = exp(par[3]) * e[3];
    return verdict(r);
}

/* ------------------------------------------------------------ F7 */

ft_error ft_fit_walls(const double *x, const double *R, const double *R_err, const double *h,
                      size_t n, ft_fit_result *slope, ft_fit_result *chi0, double *birge)
{
    if (x == NULL || R == NULL || h == NULL || slope == NULL || chi0 == NULL || birge == NULL)
        return FT_ERR_ARG;
    memset(slope, 0, sizeof *slope);
    memset(chi0, 0, sizeof *chi0);
    *birge = NAN;
    if (n < 3) {
        snprintf(slope->message, sizeof slope->message,
                 "%zu points above w_c* with R > 0: too few for F7", n);
        snprintf(chi0->message, sizeof chi0->message, "%s", slope->message);
        return FT_ERR_RANGE;
    }
    double *buf = malloc(5 * n * sizeof *buf);
    if (buf == NULL)
        return out_of_memory(slope), out_of_memory(chi0);
    double *lx = buf, *lr = buf + n, *le = buf + 2 * n, *X = buf + 3 * n, *Re = buf + 4 * n;
    int with_err = R_err != NULL;
    for (size_t i = 0; i < n; i++) {
        lx[i] = log(x[i]);
        lr[i] = log(R[i]);
        Re[i] = R_err ? R_err[i] : NAN;
        le[i] = Re[i] / R[i]; /* the error of ln R */
        X[i] = h[i] / (2.0 * x[i]);
        with_err &= Re[i] > 0 && isfinite(Re[i]);
    }
    ft_error e1 = ft_fit_line(lx, lr, with_err ? le : NULL, n, 0, slope);
    ft_error e2 = ft_fit_line(X, R, with_err ? Re : NULL, n, 1, chi0);
    free(buf);
    if (e2 == FT_OK && chi0->value[0] > 0) {
        /* R = k h / (2 x) with k = 1 / chi_0; without data errors the fit's
         * errors are scaled by the residuals already */
        double scale = with_err && chi0->chi2_dof > 1 ? sqrt(chi0->chi2_dof) : 1.0;
        double inv = 1.0 / chi0->value[0];
        chi0->error[0] = chi0->error[0] * scale * inv * inv;
        chi0->value[0] = inv;
        chi0->names[0] = "chi_0";
        *birge = scale;
    } else if (e2 == FT_OK) {
        chi0->converged = 0;
        snprintf(chi0->message, sizeof chi0->message, "the slope h / (2 chi_0) came out <= 0");
        e2 = FT_ERR_RANGE;
    }
    return e1 != FT_OK ? e1 : e2;
}

/* ------------------------------------------------------- binning */

size_t ft_fit_log_windows(const double *t, size_t n, size_t per_decade, size_t max, size_t *start)
{
    if (t == NULL || start == NULL)
        return 0;
    /* Window k (k >= 0) holds the t in [10^(k/m), 10^((k+1)/m)), m =
     * per_decade; each t < 1 is a window of its own; empty windows are
     * skipped.  Edges come from pow() for each k (exact at the powers of
     * 10), not from repeated multiplication. */
    size_t w = 0, i = 0;
    double m = (double)(per_decade ? per_decade : 1);
    while (i < n && w < max) {
        if (!isfinite(t[i])) {
            n = i; /* the windows end before a t that is not finite */
            break;
        }
        start[w++] = i;
        if (t[i] < 1.0) {
            i++;
            continue;
        }
        double k = floor(m * log10(t[i]));
        while (pow(10.0, k / m) > t[i]) /* log10 rounding at an edge */
            k -= 1.0;
        while (pow(10.0, (k + 1.0) / m) <= t[i])
            k += 1.0;
        double edge = pow(10.0, (k + 1.0) / m);
        size_t first = i;
        while (i < n && t[i] < edge)
            i++;
        if (i == first)
            i++; /* times that do not increase: each is a window, never a loop */
    }
    if (w < max)
        start[w] = n;
    else if (i < n)
        start[w] = i; /* cut off: the caller sees count == max */
    return w;
}

/* ------------------------------------------------------- interface */

ft_error ft_fit_inverse_log(const double *t, const double *rho, const double *sigma, size_t n,
                            ft_fit_result *r)
{
    if (t == NULL || rho == NULL || r == NULL)
        return FT_ERR_ARG;
    ft_error err;
    GUARDED(r, fit_inverse_log(t, rho, sigma, n, r));
    return err;
}

ft_error ft_fit_stretched_exp(const double *t, const double *rho, const double *sigma, size_t n,
                              ft_fit_result *r)
{
    if (t == NULL || rho == NULL || r == NULL)
        return FT_ERR_ARG;
    ft_error err;
    GUARDED(r, fit_stretched(t, rho, sigma, n, r));
    return err;
}

ft_error ft_fit_tanh(const double *w_c, const double *rho_inf, const double *sigma, size_t n,
                     ft_fit_result *r)
{
    if (w_c == NULL || rho_inf == NULL || r == NULL)
        return FT_ERR_ARG;
    ft_error err;
    GUARDED(r, fit_tanh(w_c, rho_inf, sigma, n, r));
    return err;
}

ft_error ft_fit_line(const double *x, const double *y, const double *sigma, size_t n,
                     int through_origin, ft_fit_result *r)
{
    if (x == NULL || y == NULL || r == NULL)
        return FT_ERR_ARG;
    ft_error err;
    GUARDED(r, fit_line(x, y, sigma, n, through_origin, r));
    return err;
}

ft_error ft_fit_janssen(const double *x, const double *R, const double *sigma, size_t n,
                        const double *h, ft_fit_result *r)
{
    if (x == NULL || R == NULL || h == NULL || r == NULL)
        return FT_ERR_ARG;
    ft_error err;
    GUARDED(r, fit_janssen(x, R, sigma, n, h, r));
    return err;
}

ft_error ft_fit_mobility(const double *rho, const double *mu, const double *sigma, size_t n,
                         double rho_inf, ft_fit_result *r)
{
    if (rho == NULL || mu == NULL || r == NULL)
        return FT_ERR_ARG;
    ft_error err;
    GUARDED(r, fit_mobility(rho, mu, sigma, n, rho_inf, NULL, 0, r));
    return err;
}

ft_error ft_fit_mobility_from(const double *rho, const double *mu, const double *sigma, size_t n,
                              double rho_inf, const double *start, ft_fit_result *r)
{
    double internal[3] = {start[0], log(start[1]), start[2]};
    ft_error err;
    GUARDED(r, fit_mobility(rho, mu, sigma, n, rho_inf, internal, 1, r));
    return err;
}

ft_error ft_fit_mobility_free(const double *rho, const double *mu, const double *sigma, size_t n,
                              ft_fit_result *r)
{
    if (rho == NULL)
        return FT_ERR_ARG;
    ft_error err;
    GUARDED(r, fit_mobility_free(rho, mu, sigma, n, r));
    return err;
}

double ft_student_t95(double dof) { return gsl_cdf_tdist_Pinv(0.95, dof); }

/* Phi(1) = 0.8413: a one-sigma interval (analysis_internal.h) */
double ft_student_t68(double dof) { return gsl_cdf_tdist_Pinv(0.8413447460685429, dof); }

double ft_fit_inverse_log_at(const double *v, double t)
{
    if (v == NULL)
        return NAN;
    return v[0] - v[1] / (1.0 + v[2] * log1p(t / v[3]));
}

double ft_fit_stretched_exp_at(const double *v, double t)
{
    if (v == NULL)
        return NAN;
    return v[0] - v[1] * exp(-pow(t / v[2], v[3]));
}

double ft_fit_tanh_at(const double *v, double w_c)
{
    if (v == NULL)
        return NAN;
    return v[0] + v[1] * tanh((log(w_c) - log(v[2])) / v[3]);
}

double ft_fit_janssen_at(double chi, double h)
{
    /* R = (k + expm1(-k)) / k, k = h / chi; below k = 1e-3 the sum cancels,
     * and the series k/2 - k^2/6 + k^3/24 - k^4/120 is exact to 3e-15 */
    double k = h / chi;
    if (k < 1e-3)
        return k * (0.5 - k * (1.0 / 6 - k * (1.0 / 24 - k / 120)));
    return (k + expm1(-k)) / k;
}

double ft_fit_mobility_at(const double *v, double rho_inf, double rho)
{
    if (v == NULL)
        return NAN;
    return v[0] + v[1] * pow(rho_inf - rho, v[2]);
}

void ft_fit_print(const ft_fit_result *r, const char *label, FILE *out)
{
    if (r == NULL || out == NULL)
        return;
    if (!r->converged) {
        fprintf(out, "%s: not fitted: %s\n", label, r->message);
        return;
    }
    fprintf(out, "%s:", label);
    for (size_t j = 0; j < r->p; j++)
        ft_fprintf(out, " %s = %.6g +- %.2g%s", r->names[j], r->value[j], r->error[j],
                   j + 1 < r->p ? "," : "");
    ft_fprintf(out, " (chi2/dof %.3g, %zu points)%s%s\n", r->chi2_dof, r->n,
               r->message[0] ? "; " : "", r->message);
}
