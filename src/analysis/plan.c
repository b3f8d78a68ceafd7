/* plan.c - the planner's law of standard errors against seeds and taps
 * (analysis.h, "planning"; spec/ANALYSIS.md, "Planning").
 *
 * The fit is a weighted linear least-squares problem in logs:
 *   y_i = ln sd_i - b(n_i) = ln a - alpha ln S_i - gamma ln(T_i / 10^4),
 * weights 1 / v(n_i), with b and v the mean and the variance of ln(sd / SE)
 * for n_i groups (analysis.h's ft_plan_noise).  Its normal equations are at
 * most 3 x 3 and solved here by Gauss-Jordan with partial pivoting: no GSL,
 * no allocation.  With alpha fixed at 1/2 the term -alpha ln S moves to y. */
#include "frictris/analysis.h"

#include <math.h>
#include <string.h>

#define PLAN_T0 1e4         /* T / 10^4 in the law */
#define PLAN_TAP_STEP 100.0 /* a plan's T is a whole multiple of this */
#define PLAN_MAX_SEEDS 1e9

/* psi((n - 1) / 2) and psi'((n - 1) / 2) for a whole n >= 2, by the
 * recurrences from psi(1/2), psi(1) (and psi'(1/2) = pi^2 / 2, psi'(1) =
 * pi^2 / 6): exact to rounding for every n a table holds. */
static void half_digammas(double n, double *psi, double *psi1)
{
    const double euler = 0.57721566490153286061, pi2 = 9.8696044010893586188;
    double x = fmod(n - 1.0, 2.0) == 0.0 ? 1.0 : 0.5;
    *psi = x == 1.0 ? -euler : -euler - 2.0 * log(2.0);
    *psi1 = x == 1.0 ? pi2 / 6.0 : pi2 / 2.0;
    for (; x < (n - 1.0) / 2.0 - 0.25; x += 1.0) {
        *psi += 1.0 / x;
        *psi1 -= 1.0 / (x * x);
    }
}

/* The mean and variance of ln(sd / SE) for n groups. */
static void log_sd_moments(ft_plan_noise noise, double n, double *bias, double *var)
{
    if (noise == FT_PLAN_LOGNORMAL) {
        *bias = 0.0;
        *var = 1.0 / (2.0 * (n - 1.0));
        return;
    }
    double psi, psi1;
    half_digammas(n, &psi, &psi1);
    *bias = 0.5 * (psi + log(2.0 / (n - 1.0)));
    *var = 0.25 * psi1;
}

static int row_usable(const ft_plan_row *r) { return r->groups >= 2.0 && r->sd > 0.0; }

static int row_valid(const ft_plan_row *r)
{
    return isfinite(r->seeds) && isfinite(r->taps) && isfinite(r->groups) && isfinite(r->sd) &&
           r->seeds >= 1.0 && r->taps >= 1.0 && r->groups >= 0.0 && r->groups == floor(r->groups) &&
           r->sd >= 0.0 && r->groups <= 1e9 && isfinite(r->bias) && isfinite(r->pairs) &&
           r->pairs >= 0.0 && r->pairs == floor(r->pairs) && r->pairs <= 1e9;
}

/* The rows' biases by T into law (ascending T): at each T the bias of the
 * largest S measured there (pair-weighted if several rows have it); 0 if
 * there are more than FT_PLAN_MAX_BIAS distinct T. */
static int gather_bias(const ft_plan_row *rows, size_t n, ft_plan_law *law)
{
    for (size_t i = 0; i < n; i++) {
        const ft_plan_row *r = &rows[i];
        if (!(r->pairs > 0.0))
            continue;
        size_t k = 0;
        while (k < law->n_bias && law->bias_taps[k] < r->taps)
            k++;
        if (k == law->n_bias || law->bias_taps[k] != r->taps) { /* a new T, at k */
            if (law->n_bias == FT_PLAN_MAX_BIAS)
                return 0;
            for (size_t j = law->n_bias; j > k; j--) {
                law->bias_taps[j] = law->bias_taps[j - 1];
                law->bias[j] = law->bias[j - 1];
                law->bias_pairs[j] = law->bias_pairs[j - 1];
                law->bias_seeds[j] = law->bias_seeds[j - 1];
            }
            law->bias_taps[k] = r->taps, law->bias_seeds[k] = r->seeds;
            law->bias[k] = 0.0, law->bias_pairs[k] = 0.0;
            law->n_bias++;
        } else if (r->seeds < law->bias_seeds[k]) {
            continue;
        } else if (r->seeds > law->bias_seeds[k]) { /* a larger S: it replaces the others */
            law->bias_seeds[k] = r->seeds, law->bias[k] = 0.0, law->bias_pairs[k] = 0.0;
        }
        law->bias[k] += r->pairs * r->bias;
        law->bias_pairs[k] += r->pairs;
    }
    for (size_t k = 0; k < law->n_bias; k++)
        law->bias[k] /= law->bias_pairs[k];
    return 1;
}

/* Inverts the p x p matrix m (row-major, p <= 3) into inv; 0 if singular
 * (a pivot below 1e-12 of the largest diagonal element). */
static int invert(double m[3][3], size_t p, double inv[3][3])
{
    double big = 0.0;
    for (size_t i = 0; i < p; i++) {
        big = fmax(big, fabs(m[i][i]));
        for (size_t j = 0; j < p; j++)
            inv[i][j] = i == j ? 1.0 : 0.0;
    }
    for (size_t c = 0; c < p; c++) {
        size_t piv = c;
        for (size_t i = c + 1; i < p; i++)
            if (fabs(m[i][c]) > fabs(m[piv][c]))
                piv = i;
        if (!(fabs(m[piv][c]) > 1e-12 * big))
            return 0;
        for (size_t j = 0; j < p; j++) {
            double t = m[c][j];
            m[c][j] = m[piv][j], m[piv][j] = t;
            t = inv[c][j];
            inv[c][j] = inv[piv][j], inv[piv][j] = t;
        }
        double d = m[c][c];
        for (size_t j = 0; j < p; j++)
            m[c][j] /= d, inv[c][j] /= d;
        for (size_t i = 0; i < p; i++)
            if (i != c) {
                double f = m[i][c];
                for (size_t j = 0; j < p; j++)
                    m[i][j] -= f * m[c][j], inv[i][j] -= f * inv[c][j];
            }
    }
    return 1;
}

/* Row r's design vector x (p entries: 1, [-ln S,] -ln t), its y and weight. */
static void design(const ft_plan_row *r, int fit_alpha, ft_plan_noise noise, double *x, double *y,
                   double *w)
{
    double bias, var;
    log_sd_moments(noise, r->groups, &bias, &var);
    size_t k = 0;
    x[k++] = 1.0;
    if (fit_alpha)
        x[k++] = -log(r->seeds);
    x[k] = -log(r->taps / PLAN_T0);
    *y = log(r->sd) - bias + (fit_alpha ? 0.0 : 0.5 * log(r->seeds));
    *w = 1.0 / var;
}

/* The range of T and S over the usable rows, and their count. */
static size_t usable_range(const ft_plan_row *rows, size_t n, ft_plan_law *law)
{
    size_t used = 0;
    law->taps_min = law->seeds_min = INFINITY;
    law->taps_max = law->seeds_max = -INFINITY;
    for (size_t i = 0; i < n; i++)
        if (row_usable(&rows[i])) {
            used++;
            law->taps_min = fmin(law->taps_min, rows[i].taps);
            law->taps_max = fmax(law->taps_max, rows[i].taps);
            law->seeds_min = fmin(law->seeds_min, rows[i].seeds);
            law->seeds_max = fmax(law->seeds_max, rows[i].seeds);
        }
    return used;
}

ft_error ft_plan_fit(const ft_plan_row *rows, size_t n, int fit_alpha, ft_plan_noise noise,
                     ft_plan_law *law)
{
    if (law == NULL || (rows == NULL && n > 0) ||
        (noise != FT_PLAN_LOGNORMAL && noise != FT_PLAN_CHI))
        return FT_ERR_ARG;
    memset(law, 0, sizeof *law);
    for (size_t i = 0; i < n; i++)
        if (!row_valid(&rows[i]))
            return FT_ERR_RANGE;
    if (!gather_bias(rows, n, law))
        return FT_ERR_RANGE;
    size_t p = fit_alpha ? 3 : 2, used = usable_range(rows, n, law);
    if (used < p + 1 || law->taps_min == law->taps_max ||
        (fit_alpha && law->seeds_min == law->seeds_max))
        return FT_ERR_RANGE;
    double m[3][3] = {{0}}, v[3] = {0}, x[3], y, w;
    for (size_t i = 0; i < n; i++)
        if (row_usable(&rows[i])) {
            design(&rows[i], fit_alpha, noise, x, &y, &w);
            for (size_t a = 0; a < p; a++) {
                v[a] += w * x[a] * y;
                for (size_t b = 0; b < p; b++)
                    m[a][b] += w * x[a] * x[b];
            }
        }
    double inv[3][3];
    if (!invert(m, p, inv))
        return FT_ERR_RANGE;
    double beta[3] = {0};
    for (size_t a = 0; a < p; a++)
        for (size_t b = 0; b < p; b++)
            beta[a] += inv[a][b] * v[b];
    for (size_t i = 0; i < n; i++)
        if (row_usable(&rows[i])) {
            design(&rows[i], fit_alpha, noise, x, &y, &w);
            double fit = 0.0;
            for (size_t a = 0; a < p; a++)
                fit += x[a] * beta[a];
            law->chi2 += w * (y - fit) * (y - fit);
        }
    /* theta = (ln a, alpha, gamma): beta's index of each, -1 if fixed */
    const int at[3] = {0, fit_alpha ? 1 : -1, fit_alpha ? 2 : 1};
    for (size_t a = 0; a < 3; a++) {
        law->theta[a] = at[a] < 0 ? 0.5 : beta[at[a]];
        for (size_t b = 0; b < 3; b++)
            law->cov[a][b] = at[a] < 0 || at[b] < 0 ? 0.0 : inv[at[a]][at[b]];
    }
    law->alpha_fitted = fit_alpha != 0;
    law->rows = used;
    law->dof = used - p;
    law->scale = fmax(1.0, law->chi2 / (double)law->dof);
    return FT_OK;
}

/* ln SE of one law at (S, T), and its variance (scaled covariance). */
static void law_at(const ft_plan_law *law, double seeds, double taps, double *ln_se, double *var)
{
    double g[3] = {1.0, -log(seeds), -log(taps / PLAN_T0)};
    *ln_se = law->theta[0] + law->theta[1] * g[1] + law->theta[2] * g[2];
    *var = 0.0;
    for (size_t a = 0; a < 3; a++)
        for (size_t b = 0; b < 3; b++)
            *var += g[a] * law->cov[a][b] * g[b];
    *var *= law->scale;
}

ft_error ft_plan_predict(const ft_plan_law *lo, const ft_plan_law *hi, double u, double seeds,
                         double taps, double *se, double *sigma_ln)
{
    if (lo == NULL || hi == NULL || se == NULL || sigma_ln == NULL)
        return FT_ERR_ARG;
    if (!(seeds >= 1.0 && taps >= 1.0 && u >= 0.0 && u <= 1.0) || isinf(seeds) || isinf(taps))
        return FT_ERR_RANGE;
    double l0, v0, l1, v1;
    law_at(lo, seeds, taps, &l0, &v0);
    law_at(hi, seeds, taps, &l1, &v1);
    *se = exp((1.0 - u) * l0 + u * l1);
    *sigma_ln = (1.0 - u) * sqrt(v0) + u * sqrt(v1);
    return FT_OK;
}

ft_error ft_plan_width_weight(double width, double w_lo, double w_hi, double *u)
{
    if (u == NULL)
        return FT_ERR_ARG;
    if (!(width > 0.0 && w_lo > 0.0 && w_hi >= w_lo && width >= w_lo && width <= w_hi) ||
        isinf(w_hi))
        return FT_ERR_RANGE;
    *u = w_hi == w_lo ? 0.0 : log(width / w_lo) / log(w_hi / w_lo);
    return FT_OK;
}

ft_error ft_plan_cost_per_tap(double width, double w_lo, double c_lo, double w_hi, double c_hi,
                              double *cost)
{
    double u;
    if (cost == NULL)
        return FT_ERR_ARG;
    ft_error err = ft_plan_width_weight(width, w_lo, w_hi, &u);
    if (err != FT_OK)
        return err;
    if (!(c_lo > 0.0 && c_hi > 0.0) || isinf(c_lo) || isinf(c_hi))
        return FT_ERR_RANGE;
    double per_site = (1.0 - u) * log(c_lo / (w_lo * w_lo)) + u * log(c_hi / (w_hi * w_hi));
    *cost = exp(per_site) * width * width;
    return FT_OK;
}

/* The least whole S >= 2 whose predicted SE at T is <= target (0 if more
 * than PLAN_MAX_SEEDS), and the unrounded seeds that reach it. */
static double seeds_for(const ft_plan_law *lo, const ft_plan_law *hi, double u, double taps,
                        double target, double *needed)
{
    double se, sig;
    (void)ft_plan_predict(lo, hi, u, 1.0, taps, &se, &sig);
    double alpha = (1.0 - u) * lo->theta[1] + u * hi->theta[1];
    *needed = exp(log(se / target) / alpha);
    if (!(*needed <= PLAN_MAX_SEEDS))
        return 0.0;
    double s = fmax(2.0, ceil(*needed));
    for (int k = 0; k < 2; k++) { /* rounding: the ceiling may sit one off */
        (void)ft_plan_predict(lo, hi, u, s, taps, &se, &sig);
        if (se <= target)
            break;
        s += 1.0;
    }
    if (s > 2.0) {
        (void)ft_plan_predict(lo, hi, u, s - 1.0, taps, &se, &sig);
        if (se <= target)
            s -= 1.0;
    }
    return s;
}

int ft_plan_bias_at(const ft_plan_law *law, double taps, double *b)
{
    if (law == NULL || b == NULL)
        return 0;
    for (size_t k = 0; k < law->n_bias; k++)
        if (law->bias_taps[k] == taps) {
            *b = law->bias[k];
            return 1;
        }
    return 0;
}

/* The bias mixed at u at a T that both laws (those that weigh) measured:
 * 1 and *b, or 0. */
static int mixed_bias(const ft_plan_law *lo, const ft_plan_law *hi, double u, double taps,
                      double *b)
{
    double b0 = 0.0, b1 = 0.0;
    if ((u < 1.0 && !ft_plan_bias_at(lo, taps, &b0)) ||
        (u > 0.0 && !ft_plan_bias_at(hi, taps, &b1)))
        return 0;
    *b = (1.0 - u) * b0 + u * b1;
    return 1;
}

/* The least T allowed by the bias rule (ft_plan): t_max, lowered through
 * the measured T below it while |bias| <= limit. */
static double bias_floor(const ft_plan_law *lo, const ft_plan_law *hi, double u, double t_min,
                         double t_max, double limit)
{
    const ft_plan_law *ref = u < 1.0 ? lo : hi;
    double floor_t = t_max, b;
    for (size_t k = ref->n_bias; k-- > 0;) {
        double t = ref->bias_taps[k];
        if (t >= t_max)
            continue;
        if (t < t_min || !mixed_bias(lo, hi, u, t, &b) || !(fabs(b) <= limit))
            break;
        floor_t = t;
    }
    return floor_t;
}

/* The bias assumed at T: 0 at t_max and above (the reference), else that
 * of the largest measured T' <= T (*from = T'); NaN and 0 if none. */
static void assumed_bias(const ft_plan_law *lo, const ft_plan_law *hi, double u, double taps,
                         double t_max, double *bias, double *from)
{
    const ft_plan_law *ref = u < 1.0 ? lo : hi;
    *bias = NAN, *from = 0.0;
    if (taps >= t_max) {
        *bias = 0.0, *from = t_max;
        return;
    }
    for (size_t k = ref->n_bias; k-- > 0;)
        if (ref->bias_taps[k] <= taps && mixed_bias(lo, hi, u, ref->bias_taps[k], bias)) {
            *from = ref->bias_taps[k];
            return;
        }
}

ft_error ft_plan_solve(const ft_plan_law *lo, const ft_plan_law *hi, double u, double target,
                       double taps, ft_plan *plan)
{
    return ft_plan_solve_bias(lo, hi, u, target, taps, INFINITY, plan);
}

ft_error ft_plan_solve_bias(const ft_plan_law *lo, const ft_plan_law *hi, double u, double target,
                            double taps, double bias_frac, ft_plan *plan)
{
    if (lo == NULL || hi == NULL || plan == NULL)
        return FT_ERR_ARG;
    memset(plan, 0, sizeof *plan);
    if (!(target > 0.0 && u >= 0.0 && u <= 1.0) || isinf(target) || !(lo->theta[1] > 0.0) ||
        !(hi->theta[1] > 0.0) || !(bias_frac > 0.0))
        return FT_ERR_RANGE;
    double t_min = fmax(lo->taps_min, hi->taps_min), t_max = fmin(lo->taps_max, hi->taps_max);
    double gamma = (1.0 - u) * lo->theta[2] + u * hi->theta[2], t_ref = t_max;
    double t_low = isinf(bias_frac) ? t_min
                                    : bias_floor(lo, hi, u, t_min, t_max, bias_frac * target);
    double first = ceil(t_low / PLAN_TAP_STEP) * PLAN_TAP_STEP;
    double last = gamma <= 0.0 ? first : floor(t_max / PLAN_TAP_STEP) * PLAN_TAP_STEP;
    if (taps != 0.0) { /* T given: within the laws' range */
        if (!(taps >= t_min && taps <= t_max))
            return FT_ERR_RANGE;
        first = last = t_max = taps;
    }
    double best = INFINITY;
    for (double t = first; t <= last && t <= t_max; t += PLAN_TAP_STEP) {
        double needed, s = seeds_for(lo, hi, u, t, target, &needed);
        if (s > 0.0 && s * t < best) {
            best = s * t;
            plan->seeds = s, plan->taps = t, plan->seeds_needed = needed;
        }
    }
    if (!isfinite(best))
        return FT_ERR_RANGE;
    plan->taps_floor = taps != 0.0 ? t_min : t_low;
    assumed_bias(lo, hi, u, plan->taps, t_ref, &plan->bias, &plan->bias_taps);
    double alpha = (1.0 - u) * lo->theta[1] + u * hi->theta[1];
    (void)ft_plan_predict(lo, hi, u, plan->seeds, plan->taps, &plan->se, &plan->sigma_ln);
    plan->sigma_seeds_ln = plan->sigma_ln / alpha;
    return FT_OK;
}
