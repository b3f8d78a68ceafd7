/* analysis.h - the paper's analyses, spec/ANALYSIS.md (libfrictris_analysis, GSL).
 *
 * Fits F1-F5, the analysis of one point (a scene run with several seeds:
 * A1-A3), and the analysis of whole sweeps: their runs pooled into points,
 * F2 per box, F3 over boxes and F4, with the tables `frictris fit --sweep`
 * writes.  Traces come in through a loader the caller gives, so that the
 * caller decides how files are read.  The conventions are common.h's.
 *
 * GSL: every function here installs its own GSL error handler while it
 * calls GSL (errors become statuses, as with gsl_set_error_handler_off())
 * and puts the host's handler back before it returns, so that a failure
 * inside GSL (an allocation, say) is an error code (FT_ERR_NOMEM) and never
 * an abort, whatever handler the host has, GSL's default one included.
 * GSL's handler is process-wide and these functions swap it on every call:
 * call them from one thread at a time, and not while another thread calls
 * GSL. */
#ifndef FRICTRIS_ANALYSIS_H
#define FRICTRIS_ANALYSIS_H

#include "frictris/io.h"

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------- fits (spec/ANALYSIS.md F1-F5) */

#define FT_FIT_MAX_PARAMS 6

/* A fit's outcome: value[j] and error[j] (one standard error) of the
 * parameter names[j], j < p.  With data errors sigma given, errors come
 * from the covariance; without, they are scaled by sqrt(chi2_dof).
 * converged = 0 and message say why a fit failed; a converged fit may
 * still carry a message (a parameter the data do not determine). */
typedef struct ft_fit_result {
    int converged;
    size_t n, p;
    const char *names[FT_FIT_MAX_PARAMS];
    double value[FT_FIT_MAX_PARAMS], error[FT_FIT_MAX_PARAMS];
    double chi2, chi2_dof; /* (weighted) sum of squared residuals, per dof */
    double covariance01;   /* F3 with intercept: cov(intercept, slope) */
    size_t iterations;
    char message[160];
} ft_fit_result;

/* Every fit takes n points (x[i], y[i]) with optional errors sigma[i] > 0
 * (NULL: unknown, equal), n greater than its number of parameters, and
 * returns FT_OK with finite values and errors, or: FT_ERR_RANGE for data it
 * cannot be made on (too few or non-finite points, an error <= 0, fewer
 * distinct x than parameters (F1, F2, F5), every x equal (F3 with an
 * intercept; every x = 0 through the origin), every R = 0 (F4), a value
 * outside the model's domain, values or errors that come out infinite),
 * FT_ERR_CONVERGE when no start converges, FT_ERR_NOMEM; r->message says
 * which.  r is filled in every case. */

/* F1: rho(t) = rho_inf - drho / (1 + B ln(1 + t/tau)); parameters rho_inf,
 * drho, B > 0, tau > 0 (taps). */
FT_EXPORT ft_error ft_fit_inverse_log(const double *t, const double *rho, const double *sigma,
                                      size_t n, ft_fit_result *r);
/* F8: rho(t) = rho_inf - drho exp(-(t / tau)^b); parameters rho_inf,
 * drho, tau > 0 (taps), b > 0 (spec/ANALYSIS.md F8's starts). */
FT_EXPORT ft_error ft_fit_stretched_exp(const double *t, const double *rho, const double *sigma,
                                        size_t n, ft_fit_result *r);
/* F2: rho_inf(w_c) = a + b tanh((ln w_c - ln w_c*) / s); parameters a, b,
 * w_c* > 0, s > 0.  Every w_c must be finite and positive. */
FT_EXPORT ft_error ft_fit_tanh(const double *w_c, const double *rho_inf, const double *sigma,
                               size_t n, ft_fit_result *r);
/* F3: y = slope x (through_origin) or y = intercept + slope x. */
FT_EXPORT ft_error ft_fit_line(const double *x, const double *y, const double *sigma, size_t n,
                               int through_origin, ft_fit_result *r);
/* F4: R = 1 - (chi/h)(1 - exp(-h/chi)), chi = chi_0 x with x = w_c / w_c*
 * (> 0) and h[i] the pile's height (rows) at each point; parameter
 * chi_0 > 0 (rows; with x[i] multiplied by a length of point i, H or W,
 * chi_0 comes out in that unit: ANALYSIS.md F4). */
FT_EXPORT ft_error ft_fit_janssen(const double *x, const double *R, const double *sigma, size_t n,
                                  const double *h, ft_fit_result *r);
/* F5: mu = mu_0 + c (rho_inf - rho)^beta, every rho < rho_inf; parameters
 * mu_0, c > 0, beta. */
FT_EXPORT ft_error ft_fit_mobility(const double *rho, const double *mu, const double *sigma,
                                   size_t n, double rho_inf, ft_fit_result *r);

/* F5 with rho_inf free (ANALYSIS.md F6's choice "free rho_inf"):
 * parameters mu_0, c > 0, beta, rho_inf > every rho.  The same refusals as
 * ft_fit_mobility, with 4 parameters (4 distinct rho at least). */
FT_EXPORT ft_error ft_fit_mobility_free(const double *rho, const double *mu, const double *sigma,
                                        size_t n, ft_fit_result *r);

/* F7, the walls at small R: x[i] = w_c / w_c* >= 1, R[i] > 0 with errors
 * R_err[i] (NULL, or any not > 0: unweighted) and h[i] the pile's height
 * (rows), i < n.  slope: ln R = intercept + slope ln x (Janssen's law at
 * small R has slope -1); chi0: R = h / (2 chi_0 x) through the origin, its
 * one parameter chi_0 (rows), whose error is scaled by birge = sqrt(chi2 /
 * dof) when that exceeds 1 with data errors (1 otherwise).  FT_ERR_RANGE
 * (n < 3, or what ft_fit_line refuses, or a slope <= 0), FT_ERR_NOMEM; the
 * results say why. */
FT_EXPORT ft_error ft_fit_walls(const double *x, const double *R, const double *R_err,
                                const double *h, size_t n, ft_fit_result *slope,
                                ft_fit_result *chi0, double *birge);

/* The laws at a point, from the parameters as a fit reports them
 * (ft_fit_result.value, in the order of its names): F1 at t, F2 at w_c, F5
 * at rho for the point's rho_inf. */
FT_EXPORT double ft_fit_inverse_log_at(const double *value, double t);
FT_EXPORT double ft_fit_stretched_exp_at(const double *value, double t);
FT_EXPORT double ft_fit_tanh_at(const double *value, double w_c);
FT_EXPORT double ft_fit_mobility_at(const double *value, double rho_inf, double rho);
/* F4's law: R = 1 - (chi/h)(1 - exp(-h/chi)) for chi, h > 0 (rows). */
FT_EXPORT double ft_fit_janssen_at(double chi, double h);

/* Splits increasing times t[0..n) into log-spaced windows, per_decade of
 * them per factor 10 (t < 1 each alone), each holding at least one point:
 * start[k] is the first index of window k, start[count] = n.  start has
 * room for max + 1 entries.  Returns count (<= max).  A t that is not
 * finite (NaN, inf) ends the windows: they cover the times before it
 * (start[count] is its index), so that forged input cannot make the split
 * loop; traces read by ft_trace_parse never hold one. */
FT_EXPORT size_t ft_fit_log_windows(const double *t, size_t n, size_t per_decade, size_t max,
                                    size_t *start);

/* Prints "LABEL: name = value +- error, ... (chi2/dof X, N points)" and the
 * message, or "LABEL: not fitted: MESSAGE", as one line. */
FT_EXPORT void ft_fit_print(const ft_fit_result *r, const char *label, FILE *out);

/* ------------------------------------- points (spec/ANALYSIS.md A1-A3) */

/* Which rho_inf a point uses (spec/ANALYSIS.md A5). */
typedef enum ft_rho_inf_rule {
    FT_RHO_INF_PLATEAU = 0,   /* saturated: A2's late mean */
    FT_RHO_INF_F1 = 1,        /* not saturated: F1's asymptote, within its bounds */
    FT_RHO_INF_UNRESOLVED = 2 /* neither: rho_inf not known (NaN) */
} ft_rho_inf_rule;

/* The rule's name in tables: "plateau", "F1", "unresolved". */
FT_EXPORT const char *ft_rho_inf_rule_name(int rule);

/* A point: one scene's runs for several seeds, analysed.  Caller-owned:
 * filled by ft_point_analyze, released by ft_point_analysis_clear. */
typedef struct ft_point_analysis {
    size_t seeds, taps;
    /* A1: log windows (10 a decade) of the seed-mean rho(t), with errors
     * from the seeds' spread (weighted = 1 when every error is > 0) */
    size_t windows;
    double *window_t, *window_rho, *window_sigma;
    int weighted;
    ft_fit_result f1; /* F1 on the windows, as fitted */
    /* A2: means over the last tenth of the taps, with errors over seeds */
    double rho_late, rho_late_err, R_late, R_late_err, phi_late, phi_late_err, mu_late, mu_late_err;
    /* A5: the drift over the last half (mean of m2 - m1 over seeds, its
     * standard error), saturation, and the rho_inf every later statistic
     * uses (NaN when unresolved) with its error and rule */
    double drift, drift_err;
    int saturated, rule;
    double rho_inf, rho_inf_err;
    /* F8: the stretched exponential on the windows (a), and the per-seed
     * comparison (b): seeds compared, preferring F8 (dAIC > 2), F1
     * (dAIC < -2), neither, and the median dAIC (NaN: none compared) */
    ft_fit_result f8;
    size_t laws_compared, f8_better, f1_better, laws_neither;
    double median_daic;
    /* A3: mobility: (rho, mu) of the windows with t >= 1 and rho < rho_inf,
     * and F5 on them (f5.converged = 0 if it could not be fitted) */
    size_t mobility_points;
    double *mobility_rho, *mobility_mu, *mobility_sigma;
    ft_fit_result f5;
} ft_point_analysis;

/* Analyses the traces tr[0..seeds) of one point (the same taps each):
 * A1-A3, A5 (rho_inf by its rule) and F8.  FT_ERR_RANGE if there are none
 * or they differ in length, FT_ERR_NOMEM; the fits' own failures are in
 * f1, f8 and f5 (converged, message). */
FT_EXPORT ft_error ft_point_analyze(const ft_trace *tr, size_t seeds, ft_point_analysis *pa);
FT_EXPORT void ft_point_analysis_clear(ft_point_analysis *pa);

/* ---------------------------- bootstrap over seeds (spec/ANALYSIS.md A4) */

/* A statistic of one resample: pick[0..n) are the units drawn (with
 * replacement, indexes in [0, n)); it writes its k values to value, NaN
 * for one it cannot compute (a fit that fails on that resample).  Returns
 * FT_OK, or an error that stops the bootstrap (FT_ERR_NOMEM). */
typedef ft_error (*ft_bootstrap_statistic)(void *ctx, const size_t *pick, size_t n, double *value);

/* One value's distribution over the resamples where it was finite: its
 * median and its 16% and 84% quantiles (a 68% interval, +-1 sigma for a
 * normal law); fitted = the number of those resamples (0: every quantile
 * NaN). */
typedef struct ft_bootstrap_summary {
    double median, lo, hi;
    size_t fitted;
} ft_bootstrap_summary;

/* The percentile bootstrap of A4: `resamples` resamples of n units drawn
 * with replacement (GSL's mt19937 seeded with seed, one
 * gsl_rng_uniform_int(n) a pick, resample after resample), fn evaluated on
 * each, and out[0..k) its values summarised (quantiles: GSL's
 * gsl_stats_quantile_from_sorted_data).  FT_ERR_RANGE (n = 0, k = 0, fewer
 * than 2 resamples), FT_ERR_NOMEM, or fn's error. */
FT_EXPORT ft_error ft_bootstrap(size_t n, size_t k, size_t resamples, unsigned long seed,
                                ft_bootstrap_statistic fn, void *ctx, ft_bootstrap_summary *out);

/* ------------------------ the mobility's sensitivity (spec/ANALYSIS.md F6) */

/* Which (rho, mu) pairs F5 is fitted on. */
typedef enum ft_mobility_data {
    FT_MOBILITY_WINDOWS = 0, /* A1's log windows: seed means, errors over seeds (A3) */
    FT_MOBILITY_RHO_BINS,    /* every tap of every seed, binned in rho (20 bins) */
    FT_MOBILITY_RAW          /* every tap of every seed, unweighted */
} ft_mobility_data;

/* One way of measuring beta: the taps t >= t_min enter (windows: their
 * mean t), the pairs come as data says, mu is R12's (bottom region) or
 * mu_pile (whole pile, a trace recording it), and rho_inf is F1's (the
 * point's, A1's rules) or a free parameter of the fit. */
typedef struct ft_mobility_choice {
    const char *name; /* a word for tables: "A3", "t>=30", ... */
    double t_min;
    ft_mobility_data data;
    int pile, free_rho_inf;
} ft_mobility_choice;

/* The choices of F6 (A3's first), and their number. */
FT_EXPORT size_t ft_mobility_choices(const ft_mobility_choice **choices);

/* One choice on one point: the fit on every seed (fit: mu_0, c, beta, and
 * rho_inf when free; rho_inf: the value used), and the bootstrap over the
 * seeds of mu_0, c, beta and rho_inf (param[0..4), in that order; rho_inf
 * is F1's of the resample, or the fit's). */
typedef struct ft_mobility_estimate {
    ft_fit_result fit;
    double rho_inf;
    size_t points; /* the pairs the fit on every seed took */
    ft_bootstrap_summary param[4];
} ft_mobility_estimate;

/* Measures every choice ch[0..n_choices) on the traces tr[0..seeds) of one
 * point (the same taps each; mu_pile recorded when a choice asks for it),
 * with `resamples` bootstrap resamples of the seeds drawn from seed
 * (ft_bootstrap; one resample serves every choice).  est[c] is filled for
 * every choice; a fit that fails leaves est[c].fit.converged = 0 with its
 * message, and NaN in the resamples where it fails.  FT_ERR_RANGE (no
 * seeds, traces of different lengths, a choice needing a column the
 * traces lack: then est[c].fit.message says which), FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_mobility_study(const ft_trace *tr, size_t seeds, const ft_mobility_choice *ch,
                                     size_t n_choices, size_t resamples, unsigned long seed,
                                     ft_mobility_estimate *est);

/* -------------------------------- sweeps (spec/ANALYSIS.md, `frictris fit`) */

/* Reads the trace that sweep folder number `folder` names `trace` (a path
 * relative to the folder, as its index has it) into tr, which is empty: the
 * taps to analyse (a loader may cut them: ANALYSIS.md's --taps).  Returns
 * FT_OK, or an error with diag (which the loader may leave empty when it
 * has reported the problem itself). */
typedef ft_error (*ft_trace_loader)(void *ctx, size_t folder, const char *trace, ft_trace *tr,
                                    ft_diag *diag);

/* The analysis of one sweep or of several pooled: runs of the same point in
 * different folders are replicates of one point. */
typedef struct ft_sweep_analysis ft_sweep_analysis;

/* Pools the runs of the n indexes (index k read from the sweep folder
 * folder[k]; every index with the same columns) into points, in index
 * order: a point is every run with the same values of the key columns (all
 * but run, seed, trace and map), its replicates in the order of the
 * indexes, then of their rows.  The indexes and folder names must outlive
 * the analysis.  Errors, with diag: FT_ERR_ARG (n = 0), FT_ERR_SYNTAX (an
 * index with other columns), FT_ERR_RANGE (a seed twice in a point),
 * FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_sweep_analysis_new(const ft_sweep_index *const *index,
                                         const char *const *folder, size_t n,
                                         ft_sweep_analysis **out, ft_diag *diag);
FT_EXPORT void ft_sweep_analysis_free(ft_sweep_analysis *a);

/* Counts: points, runs (rows of the indexes), replicates of point p. */
FT_EXPORT size_t ft_sweep_analysis_points(const ft_sweep_analysis *a);
FT_EXPORT size_t ft_sweep_analysis_runs(const ft_sweep_analysis *a);
FT_EXPORT size_t ft_sweep_analysis_replicates(const ft_sweep_analysis *a, size_t p);
/* Point p's name: its key values joined as run names are (FORMATS.md 8). */
FT_EXPORT void ft_sweep_analysis_point_name(const ft_sweep_analysis *a, size_t p, char *buf,
                                            size_t size);

/* Loads the replicates first .. first + count - 1 of every point (count 0:
 * all; every point must have them, else FT_ERR_RANGE) through load, and
 * analyses every point (A1-A3, A5, F8), finds the duplicates of the Tetris
 * limit (D), then every box (F2 and the rise, when the indexes have width
 * and w_c columns), the boxes together (F3, with the scaled fit errors
 * until ft_sweep_analysis_bootstrap) and the walls (F4, F7).  Each point
 * keeps its seeds' summaries (a few windows' worth of doubles a seed) for
 * the bootstrap, not its traces.  Errors,
 * with diag: the loader's, FT_ERR_RANGE (runs of a point with different
 * taps), FT_ERR_NOMEM, FT_ERR_STATE when called a second time (once only,
 * whatever the first call returned). */
FT_EXPORT ft_error ft_sweep_analysis_run(ft_sweep_analysis *a, size_t first, size_t count,
                                         ft_trace_loader load, void *load_ctx, ft_diag *diag);

/* A6: the bootstrap of the sweep's statistics over seeds, after
 * ft_sweep_analysis_run: `resamples` (2 to 100000) resamples drawn from
 * seed (1 to 2^32 - 1), once.  Every reported error then becomes the
 * larger of the bootstrap's and the scaled fit error, and F3 is refitted
 * with those of w_c*.  FT_ERR_STATE (not run, or bootstrapped already),
 * FT_ERR_RANGE, FT_ERR_NOMEM (the analysis is then as before the call). */
FT_EXPORT ft_error ft_sweep_analysis_bootstrap(ft_sweep_analysis *a, size_t resamples,
                                               unsigned long seed, ft_diag *diag);

/* After ft_sweep_analysis_run: */
/* Whether the sweep has boxes (width and w_c columns: thresholds.csv). */
FT_EXPORT int ft_sweep_analysis_has_boxes(const ft_sweep_analysis *a);
/* Point p's analysis (valid while a lives). */
FT_EXPORT const ft_point_analysis *ft_sweep_analysis_point(const ft_sweep_analysis *a, size_t p);

/* The fit summaries `frictris fit --sweep` prints (ft_fit_print lines):
 * F2 for every box, then F3 and F4. */
FT_EXPORT void ft_sweep_analysis_print_boxes(const ft_sweep_analysis *a, FILE *out);
FT_EXPORT void ft_sweep_analysis_print_summary(const ft_sweep_analysis *a, FILE *out);

/* The tables of spec/ANALYSIS.md: points.csv, thresholds.csv (needs boxes),
 * summary.txt, and point p's windows/NAME.csv and mobility/NAME.csv.  FT_OK
 * or FT_ERR_IO. */
FT_EXPORT ft_error ft_sweep_analysis_write_points(const ft_sweep_analysis *a, FILE *out);
FT_EXPORT ft_error ft_sweep_analysis_write_thresholds(const ft_sweep_analysis *a, FILE *out);
FT_EXPORT ft_error ft_sweep_analysis_write_summary(const ft_sweep_analysis *a, FILE *out);
FT_EXPORT ft_error ft_sweep_analysis_write_windows(const ft_sweep_analysis *a, size_t p, FILE *out);
FT_EXPORT ft_error ft_sweep_analysis_write_mobility(const ft_sweep_analysis *a, size_t p,
                                                    FILE *out);
/* F8's table, laws.csv (ANALYSIS.md F8).  FT_OK or FT_ERR_IO. */
FT_EXPORT ft_error ft_sweep_analysis_write_laws(const ft_sweep_analysis *a, FILE *out);
/* F7's tables: walls.csv (every point: x, R, its h and the laws' R there)
 * and walls_at_threshold.csv (every box with a w_c*: R and h at w_c = w_c*,
 * and Janssen's R there with chi_0 = 1).  FT_OK or FT_ERR_IO. */
FT_EXPORT ft_error ft_sweep_analysis_write_walls(const ft_sweep_analysis *a, FILE *out);
FT_EXPORT ft_error ft_sweep_analysis_write_walls_at_threshold(const ft_sweep_analysis *a,
                                                              FILE *out);

/* F6 on point p of an analysis that has run: its replicates (those the
 * run took: first, count) loaded again through load, then
 * ft_mobility_study.  Errors as the loader's and ft_mobility_study's, with
 * diag. */
FT_EXPORT ft_error ft_sweep_analysis_mobility_study(const ft_sweep_analysis *a, size_t p,
                                                    size_t first, size_t count,
                                                    const ft_mobility_choice *ch, size_t n_choices,
                                                    size_t resamples, unsigned long seed,
                                                    ft_trace_loader load, void *load_ctx,
                                                    ft_mobility_estimate *est, ft_diag *diag);
/* F6's table, mobility-study.csv: a row per point p and choice c, from
 * est[p * n_choices + c] (estimates made with `resamples` resamples).
 * FT_OK or FT_ERR_IO. */
FT_EXPORT ft_error ft_sweep_analysis_write_mobility_study(const ft_sweep_analysis *a,
                                                          const ft_mobility_choice *ch,
                                                          size_t n_choices,
                                                          const ft_mobility_estimate *est,
                                                          size_t resamples, FILE *out);
/* x = w_c / w_c* of point p (NaN without a w_c*), and whether point p is a
 * duplicate of its w_c = inf point (ANALYSIS.md D), after the run. */
FT_EXPORT double ft_sweep_analysis_point_x(const ft_sweep_analysis *a, size_t p);
FT_EXPORT int ft_sweep_analysis_point_duplicate(const ft_sweep_analysis *a, size_t p);

/* ---------------------- planning: seeds x taps for an error (ANALYSIS.md) */

/* The law of a standard error against seeds S and taps T (spec/ANALYSIS.md,
 * "Planning"): SE(S, T) = a S^-alpha (T / 10^4)^-gamma, fitted to measured
 * standard errors (tests/accuracy.sh: the scatter, sd, of n groups of S
 * seeds x T taps) as a weighted straight line in logs.  SE, a and sd are
 * in the unit of the quantity (rho_inf: a fraction; w_c*: load units); T
 * in taps.  No function here prints, aborts, allocates or calls GSL. */

/* One measurement: the sd of n >= 2 groups' estimates, each of S seeds x T
 * taps (rows with n < 2 or sd <= 0 carry no scatter: they are skipped),
 * and the bias of T taps: the mean over `pairs` groups of the group's
 * estimate at T minus the same group's at the data's longest T (pairs = 0:
 * not measured; the bias is then ignored). */
typedef struct ft_plan_row {
    double seeds, taps; /* S >= 1, T >= 1 */
    double groups;      /* n, the estimates the sd rests on */
    double sd;          /* their sample standard deviation (n - 1 in the divisor) */
    double bias;        /* finite; in the quantity's unit */
    double pairs;       /* a whole number >= 0 */
} ft_plan_row;

/* How ln sd scatters about ln SE for n groups:
 * FT_PLAN_LOGNORMAL: unbiased, variance 1 / (2 (n - 1)) (large-n);
 * FT_PLAN_CHI: exact for normal estimates, (n - 1) sd^2 / SE^2 is chi^2 with
 * n - 1 degrees: mean (psi((n-1)/2) + ln(2/(n-1))) / 2, variance
 * psi'((n-1)/2) / 4, which the fit removes and weights by. */
typedef enum ft_plan_noise { FT_PLAN_LOGNORMAL = 0, FT_PLAN_CHI = 1 } ft_plan_noise;

/* A fitted law.  Parameters theta = (ln a, alpha, gamma); alpha is fitted
 * or fixed at 1/2 (alpha_fitted = 0: its row and column of cov are 0).
 * cov is the covariance from the weights alone; chi2 over dof = rows -
 * parameters; predictions inflate cov by scale = max(1, chi2 / dof) (1
 * when dof = 0), the data's lack of fit.  taps_min/max, seeds_min/max: the
 * range of the rows used. */
#define FT_PLAN_MAX_BIAS 16 /* distinct T with a measured bias */
typedef struct ft_plan_law {
    int alpha_fitted;
    double theta[3];
    double cov[3][3];
    double chi2, scale;
    size_t rows, dof;
    double taps_min, taps_max, seeds_min, seeds_max;
    /* the bias at each measured T (ascending): that of the rows with the
     * largest S measured at that T (bias_seeds; F1's bias grows with the
     * seeds pooled, ANALYSIS.md), pair-weighted, with their pairs */
    size_t n_bias;
    double bias_taps[FT_PLAN_MAX_BIAS], bias[FT_PLAN_MAX_BIAS], bias_pairs[FT_PLAN_MAX_BIAS];
    double bias_seeds[FT_PLAN_MAX_BIAS];
} ft_plan_law;

/* Fits the law to rows[0 .. n) (those with groups >= 2 and sd > 0), and
 * gathers the bias of the rows with pairs > 0 (of any groups) by T, at
 * each T that of the largest S.
 * FT_ERR_ARG (NULL, a noise outside the enum), FT_ERR_RANGE: a row with a non-finite or
 * out-of-range value, fewer usable rows than parameters + 1 or data that
 * do not determine them (one T, or one S with alpha fitted), or a bias
 * measured at more than FT_PLAN_MAX_BIAS distinct T. */
FT_EXPORT ft_error ft_plan_fit(const ft_plan_row *rows, size_t n, int fit_alpha,
                               ft_plan_noise noise, ft_plan_law *law);

/* The prediction at S seeds x T taps of laws lo and hi (measured at two
 * widths) mixed at u in [0, 1]: ln SE = (1 - u) ln SE_lo + u ln SE_hi
 * (hi may be lo, u = 0: one law).  *se, and *sigma_ln, the standard error of
 * ln SE: the delta method from each law's scaled covariance, mixed as
 * (1 - u) sigma_lo + u sigma_hi (errors taken as fully correlated: the
 * mixture is an assumption, and must not look better measured than either
 * end); SE is then uncertain by a factor exp(+-sigma_ln).
 * FT_ERR_ARG (NULL), FT_ERR_RANGE (S or T not finite and >= 1, u outside
 * [0, 1]). */
FT_EXPORT ft_error ft_plan_predict(const ft_plan_law *lo, const ft_plan_law *hi, double u,
                                   double seeds, double taps, double *se, double *sigma_ln);

/* Where width lies between the measured widths w_lo < w_hi, in ln L: u =
 * ln(L / w_lo) / ln(w_hi / w_lo); a width equal to one of them gives 0 or 1,
 * and w_lo = w_hi = width gives 0.  FT_ERR_RANGE outside [w_lo, w_hi] (the
 * laws are not extrapolated) or for widths not finite and > 0. */
FT_EXPORT ft_error ft_plan_width_weight(double width, double w_lo, double w_hi, double *u);

/* Core-seconds per tap at width from the measured c_lo at w_lo and c_hi at
 * w_hi: the cost per site per tap c / L^2 interpolated in ln L (at u as
 * ft_plan_width_weight gives it).  FT_ERR_RANGE as ft_plan_width_weight, or
 * a cost not finite and > 0. */
FT_EXPORT ft_error ft_plan_cost_per_tap(double width, double w_lo, double c_lo, double w_hi,
                                        double c_hi, double *cost);

/* A plan: S seeds x T taps, the least S * T whose predicted SE is <= the
 * target, with S an integer >= 2 and T a whole multiple of 100 taps in
 * [taps_floor, taps_max] (both laws' range, T = the lowest allowed when the
 * law has gamma <= 0).  se, sigma_ln: the prediction there
 * (ft_plan_predict); seeds_needed: the seeds (not rounded) that reach the
 * target at T, and sigma_seeds_ln the standard error of its log (sigma_ln
 * / alpha).  The bias rule (ft_plan_solve_bias): taps_floor is the least
 * measured T such that at it and at every measured T above it |bias| <=
 * bias_frac x target (the laws' biases mixed at u as ln SE is, at the T
 * both laws measured; the longest T is the reference, bias 0); bias is the
 * one assumed at the plan's T, that of the largest measured T <= T
 * (bias_taps; NaN and 0 when there is none). */
typedef struct ft_plan {
    double seeds, taps;
    double se, sigma_ln;
    double seeds_needed, sigma_seeds_ln;
    double taps_floor, bias, bias_taps;
} ft_plan;

/* Plans for target (> 0, the quantity's unit) with laws lo and hi at u (as
 * ft_plan_predict); taps = 0 chooses T by the rule above, taps > 0 fixes T
 * (any whole or fractional number in both laws' [taps_min, taps_max]) and
 * plans the seeds alone.  FT_ERR_ARG (NULL), FT_ERR_RANGE: a target not
 * finite and > 0, u outside [0, 1], a law with alpha <= 0, taps outside
 * the range, or a plan of more than 10^9 seeds. */
FT_EXPORT ft_error ft_plan_solve(const ft_plan_law *lo, const ft_plan_law *hi, double u,
                                 double target, double taps, ft_plan *plan);

/* A law's measured bias at exactly taps: 1 and *bias, or 0 (none
 * measured there, or NULL). */
FT_EXPORT int ft_plan_bias_at(const ft_plan_law *law, double taps, double *bias);

/* ft_plan_solve with the bias rule: with taps = 0, T is chosen within
 * [taps_floor, taps_max] (ft_plan) for bias_frac > 0 (`frictris plan`:
 * 1/2); bias_frac = INFINITY is ft_plan_solve (no floor: taps_floor =
 * taps_min).  With taps > 0 the floor is not applied (plan->bias says what
 * that T costs).  FT_ERR_RANGE as ft_plan_solve, or bias_frac not > 0. */
FT_EXPORT ft_error ft_plan_solve_bias(const ft_plan_law *lo, const ft_plan_law *hi, double u,
                                      double target, double taps, double bias_frac, ft_plan *plan);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_ANALYSIS_H */
