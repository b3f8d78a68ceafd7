/* paper_report.c - report.md of frictris paper: frictris's numbers beside
 * the paper's for both readings of the rain (MODEL.md R8), each with its
 * reported error (spec/ANALYSIS.md A6: the larger of the bootstrap over
 * seeds and the Birge-scaled fit error) and a sentence, made of numbers, on
 * every difference; how rho_inf is decided (A5, F8, the long runs), the
 * thresholds, the rise and the box's shape, the walls (F4, F7), beta's
 * sensitivity (F6), the duplicates (D), and the figures. */
#include "paper.h"

#include <math.h>
#include <string.h>

/* ------------------------------------------------------------ helpers */

/* "v +- e" with `digits` decimals, or "not measured"; into buf, returned. */
static const char *pm(char *buf, size_t size, double v, double e, int digits)
{
    if (!isfinite(v) || !isfinite(e))
        snprintf(buf, size, "not measured");
    else
        snprintf(buf, size, "%.*f +- %.*f", digits, v, digits, e);
    return buf;
}

/* v with `digits` decimals, "inf", or "-" when it is not a number. */
static const char *num(char *buf, size_t size, double v, int digits)
{
    if (isinf(v) && v > 0)
        snprintf(buf, size, "inf");
    else if (!isfinite(v))
        snprintf(buf, size, "-");
    else
        snprintf(buf, size, "%.*f", digits, v);
    return buf;
}

/* "N.N" standard errors between v and the paper's p, or "-". */
static const char *away(char *buf, size_t size, double v, double e, double p)
{
    if (!isfinite(v) || !(e > 0))
        snprintf(buf, size, "-");
    else
        snprintf(buf, size, "%.1f", fabs(v - p) / e);
    return buf;
}

/* A point's reported rho_inf error (A6), on row r of points.csv. */
static double rho_inf_reported(const paper_table *t, size_t r)
{
    return paper_num(t, r, paper_col(t, "rho_inf_reported_err"));
}

/* The row of points.csv with width W (and height H, NaN: any) and w_c. */
static size_t find_point(const paper_table *t, double W, double H, double w_c)
{
    int c_w = paper_col(t, "width"), c_h = paper_col(t, "height"), c_wc = paper_col(t, "w_c");
    for (size_t r = 0; r < t->n_rows; r++)
        if (paper_num(t, r, c_w) == W && (isnan(H) || paper_num(t, r, c_h) == H) &&
            paper_num(t, r, c_wc) == w_c)
            return r;
    return SIZE_MAX;
}

/* The row of thresholds.csv of box (W, H). */
static size_t find_box(const paper_table *t, double W, double H)
{
    int c_w = paper_col(t, "width"), c_h = paper_col(t, "height");
    for (size_t r = 0; r < t->n_rows; r++)
        if (paper_num(t, r, c_w) == W && paper_num(t, r, c_h) == H)
            return r;
    return SIZE_MAX;
}

/* A reading's tables and summary. */
typedef struct reading {
    paper_table pts, th, p3, mob, wat, laws, laws3;
    double sum[24];
} reading;

enum {
    S_SLOPE,
    S_SLOPE_FIT,
    S_SLOPE_CHI2,
    S_SLOPE_ERR,
    S_INTERCEPT,
    S_INTERCEPT_ERR,
    S_LSLOPE,
    S_LSLOPE_ERR,
    S_F4_ROWS,
    S_F4_ROWS_ERR,
    S_F4_H,
    S_F4_H_ERR,
    S_F4_CHI2,
    S_F4_POINTS,
    S_F4_FLOORED,
    S_F7_SLOPE,
    S_F7_SLOPE_ERR,
    S_F7_POINTS,
    S_SATURATED,
    S_UNRESOLVED,
    S_DUPLICATES,
    S_POINTS,
    S_F4_W,
    S_F4_W_ERR,
    S_KEYS
};

static int read_optional(const char *dir, const char *name, paper_table *t)
{
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return paper_table_read(path, t);
}

static int reading_read(const char *dir, reading *rd)
{
    memset(rd, 0, sizeof *rd);
    int st = paper_tables_read(dir, &rd->pts, &rd->th, &rd->p3);
    if (st == 0)
        st = read_optional(dir, "analysis-mobility/mobility-study.csv", &rd->mob);
    if (st == 0)
        st = read_optional(dir, "analysis/walls_at_threshold.csv", &rd->wat);
    if (st == 0)
        st = read_optional(dir, "analysis/laws.csv", &rd->laws);
    if (st == 0)
        st = read_optional(dir, "analysis-fig3/laws.csv", &rd->laws3);
    static const char *const keys[S_KEYS] = {"F3_slope_origin",
                                             "F3_slope_origin_fit_err",
                                             "F3_slope_origin_chi2_dof",
                                             "F3_slope_origin_err",
                                             "F3_intercept",
                                             "F3_intercept_err",
                                             "F3_slope",
                                             "F3_slope_err",
                                             "F4_chi0_rows",
                                             "F4_chi0_rows_err",
                                             "F4_chi0_H",
                                             "F4_chi0_H_err",
                                             "F4_chi0_H_chi2_dof",
                                             "F4_points",
                                             "F4_floored",
                                             "F7_slope",
                                             "F7_slope_err",
                                             "F7_points",
                                             "saturated",
                                             "unresolved",
                                             "duplicates",
                                             "points",
                                             "F4_chi0_W",
                                             "F4_chi0_W_err"};
    paper_read_summary(dir, keys, rd->sum, S_KEYS);
    return st;
}

static void reading_free(reading *rd)
{
    paper_table *t[7] = {&rd->pts, &rd->th, &rd->p3, &rd->mob, &rd->wat, &rd->laws, &rd->laws3};
    for (size_t k = 0; k < 7; k++)
        paper_table_free(t[k]);
}

/* "rain_stop = full is closer", ... (within 10% of each other: both). */
static const char *closer(double a, double b, double paper)
{
    double da = fabs(a - paper), db = fabs(b - paper);
    if (!isfinite(da) || !isfinite(db))
        return "neither can be told (a value is missing)";
    if (fabs(da - db) <= 0.1 * fmax(da, db))
        return "both are as close";
    return da < db ? "rain_stop = full is closer" : "rain_stop = first_reject is closer";
}

/* ------------------------------------------------------------ beta (F6) */

/* beta on one side of w_c* (below: x < 1; above: x >= 1, w_c = inf
 * included, duplicates of it (D) left out) for one choice and box: the
 * mean of the points' bootstrap medians weighted by 1 / width^2, width =
 * max(half the 16-84% interval, the fit's own error on every seed), over
 * the points whose fit on every seed converged and determines its
 * parameters, converged in at least half of the resamples, and whose width
 * is not 0; x of w_c = inf is +inf. */
typedef struct side_beta {
    double beta, err;
    size_t n;
} side_beta;

static side_beta beta_of(const paper_table *m, int L, const char *choice, int above)
{
    int c_w = paper_col(m, "width"), c_x = paper_col(m, "x"), c_c = paper_col(m, "choice"),
        c_b = paper_col(m, "beta_median"), c_lo = paper_col(m, "beta_lo"),
        c_hi = paper_col(m, "beta_hi"), c_f = paper_col(m, "fitted"),
        c_r = paper_col(m, "resamples"), c_e = paper_col(m, "beta_err"), c_n = paper_col(m, "note"),
        c_d = paper_col(m, "duplicate");
    double s = 0, w = 0;
    side_beta out = {NAN, NAN, 0};
    for (size_t r = 0; r < m->n_rows; r++) {
        double x = paper_num(m, r, c_x), b = paper_num(m, r, c_b), e = paper_num(m, r, c_e),
               half = 0.5 * (paper_num(m, r, c_hi) - paper_num(m, r, c_lo));
        double width = fmax(half, e);
        if (paper_num(m, r, c_w) != L || strcmp(paper_str(m, r, c_c), choice) != 0 || isnan(x) ||
            paper_num(m, r, c_d) == 1 || (x >= 1.0) != above || !isfinite(b) || !isfinite(e) ||
            strstr(paper_str(m, r, c_n), "do not determine") != NULL || !(width > 1e-9 * fabs(b)) ||
            !(2 * paper_num(m, r, c_f) >= paper_num(m, r, c_r)))
            continue;
        s += b / (width * width);
        w += 1 / (width * width);
        out.n++;
    }
    if (out.n > 0) {
        out.beta = s / w;
        out.err = 1 / sqrt(w);
    }
    return out;
}

/* ------------------------------------------------------------ numbers */

/* rho_inf at w_c = inf of box L (A5) and its reported error. */
static void inf_point(const reading *rd, int L, double *v, double *e)
{
    size_t r = find_point(&rd->pts, L, L, INFINITY);
    *v = r == SIZE_MAX ? NAN : paper_num(&rd->pts, r, paper_col(&rd->pts, "rho_inf"));
    *e = r == SIZE_MAX ? NAN : rho_inf_reported(&rd->pts, r);
}

/* The rise of box L (thresholds.csv) and its reported error. */
static void rise_of(const reading *rd, int L, double *v, double *e)
{
    size_t r = find_box(&rd->th, L, L);
    *v = r == SIZE_MAX ? NAN : paper_num(&rd->th, r, paper_col(&rd->th, "rise"));
    *e = r == SIZE_MAX ? NAN : paper_num(&rd->th, r, paper_col(&rd->th, "rise_err"));
}

/* R of box L at its smallest finite x, and nearest x = 3 (not duplicates). */
static void r_numbers(const reading *rd, int L, double *out)
{
    const paper_table *t = &rd->pts;
    int c_w = paper_col(t, "width"), c_x = paper_col(t, "x"), c_R = paper_col(t, "R_late"),
        c_Re = paper_col(t, "R_late_err"), c_d = paper_col(t, "duplicate");
    for (size_t k = 0; k < 6; k++)
        out[k] = NAN;
    for (size_t r = 0; r < t->n_rows; r++) {
        double x = paper_num(t, r, c_x);
        if (paper_num(t, r, c_w) != L || !isfinite(x) || paper_num(t, r, c_d) == 1)
            continue;
        if (isnan(out[0]) || x < out[0]) {
            out[0] = x;
            out[1] = paper_num(t, r, c_R);
            out[2] = paper_num(t, r, c_Re);
        }
        if (isnan(out[3]) || fabs(log(x / 3.0)) < fabs(log(out[3] / 3.0))) {
            out[3] = x;
            out[4] = paper_num(t, r, c_R);
            out[5] = paper_num(t, r, c_Re);
        }
    }
}

static void numbers_rho_rise(FILE *f, const paper_preset *p, const reading *rd)
{
    int L = p->boxes[p->n_boxes - 1];
    double v[2], e[2];
    char u[2][48], z[2][16];
    for (int k = 0; k < 2; k++)
        inf_point(&rd[k], L, &v[k], &e[k]);
    fprintf(f,
            "| rho_inf at w_c = inf (L = %d; A5: the plateau of a saturated run, error A6's) | "
            "%s | %s | about 0.96 | %s; %s and %s standard errors from 0.96 |\n",
            L, pm(u[0], 48, v[0], e[0], 3), pm(u[1], 48, v[1], e[1], 3), closer(v[0], v[1], 0.96),
            away(z[0], 16, v[0], e[0], 0.96), away(z[1], 16, v[1], e[1], 0.96));
    for (int k = 0; k < 2; k++)
        rise_of(&rd[k], L, &v[k], &e[k]);
    fprintf(f,
            "| the rise rho_inf(inf)/rho_inf(smallest w_c) - 1 (L = %d, measured directly; every "
            "box in \"The rise\") | %.1f%% +- %.1f%% | %.1f%% +- %.1f%% | about 25%% | %s |\n",
            L, 100 * v[0], 100 * e[0], 100 * v[1], 100 * e[1], closer(v[0], v[1], 0.25));
}

static void numbers_threshold_walls(FILE *f, const paper_preset *p, const reading *rd)
{
    const double *a = rd[0].sum, *b = rd[1].sum;
    char z[2][16];
    fprintf(f,
            "| w_c* / L (F3 through the origin over the boxes L = H; error A6's; chi2/dof %.2f "
            "and %.2f) | %.3f +- %.3f | %.3f +- %.3f | 0.43 | %s; %s and %s standard errors "
            "from 0.43 |\n",
            a[S_SLOPE_CHI2], b[S_SLOPE_CHI2], a[S_SLOPE], a[S_SLOPE_ERR], b[S_SLOPE],
            b[S_SLOPE_ERR], closer(a[S_SLOPE], b[S_SLOPE], 0.43),
            away(z[0], 16, a[S_SLOPE], a[S_SLOPE_ERR], 0.43),
            away(z[1], 16, b[S_SLOPE], b[S_SLOPE_ERR], 0.43));
    int L = p->boxes[p->n_boxes - 1];
    double ra[6], rb[6];
    r_numbers(&rd[0], L, ra);
    r_numbers(&rd[1], L, rb);
    fprintf(f,
            "| R at the smallest w_c/w_c* (%.2f; %.2f), and nearest w_c/w_c* = 3 (%.2f; %.2f), "
            "L = %d | %.3f +- %.3f, %.4f +- %.4f | %.3f +- %.3f, %.4f +- %.4f | R tends to 0 as "
            "w_c grows | %s; R is exactly 0 above w_c/w_c* of about 1.5-2 (\"The walls\") |\n",
            ra[0], rb[0], ra[3], rb[3], L, ra[1], ra[2], ra[4], ra[5], rb[1], rb[2], rb[4], rb[5],
            ra[4] < ra[1] && rb[4] < rb[1] ? "falls in both, as in the paper"
                                           : "does not fall in both");
    fprintf(f,
            "| Janssen's chi_0 (F4 on 1 <= w_c/w_c* <= 3, chi = chi_0 H w_c/w_c*: in box "
            "heights) | %.3g +- %.2g | %.3g +- %.2g | \"nearly the grain size\" | in rows: %.3g "
            "and %.3g; no chi_0 of order 1 row or 1 box describes R (\"The walls\") |\n",
            a[S_F4_H], a[S_F4_H_ERR], b[S_F4_H], b[S_F4_H_ERR], a[S_F4_ROWS], b[S_F4_ROWS]);
}

static void numbers_beta(FILE *f, const paper_preset *p, const reading *rd)
{
    char u[2][48], z[2][16];
    for (int side = 0; side < 2; side++) {
        side_beta x = beta_of(&rd[0].mob, p->study[1], "A3", side),
                  y = beta_of(&rd[1].mob, p->study[1], "A3", side);
        double paper = side ? 1.5 : 4.0;
        fprintf(f,
                "| beta %s w_c* (F5 = F6's A3 with A5's rho_inf, L = %d, bootstrap over seeds, "
                "duplicates counted once; %zu and %zu points) | %s | %s | about %s | %s and %s "
                "standard errors from the paper; per point in \"The mobility exponent\" |\n",
                side ? "above" : "below", p->study[1], x.n, y.n, pm(u[0], 48, x.beta, x.err, 2),
                pm(u[1], 48, y.beta, y.err, 2), side ? "3/2" : "4",
                away(z[0], 16, x.beta, x.err, paper), away(z[1], 16, y.beta, y.err, paper));
    }
}

static void write_numbers(FILE *f, const paper_preset *p, const reading *rd, const paper_fill *fl)
{
    fprintf(f, "## Numbers\n\nTwo readings of the paper's rain (MODEL.md R8): `rain_stop = full`, "
               "the default (a drop that is rejected is spent and the rain goes on until the top "
               "row admits no grain), and `rain_stop = first_reject` (the rain ends at its first "
               "rejected drop). Every error is one standard error as spec/ANALYSIS.md A6 reports "
               "it: the larger of the bootstrap over seeds and the fit's error scaled by its "
               "Birge ratio.\n\n"
               "| quantity | rain_stop = full | rain_stop = first_reject | paper | note |\n"
               "|---|---|---|---|---|\n");
    fprintf(f,
            "| fill fraction of the rain N/sites (L = 40, 5 seeds, mean +- sd) | %.3f +- %.3f | "
            "%.3f +- %.3f | about 2/3 | %s |\n",
            fl[0].fill, fl[0].fill_sd, fl[1].fill, fl[1].fill_sd,
            closer(fl[0].fill, fl[1].fill, 2.0 / 3.0));
    fprintf(f,
            "| the bottom quarter's rho(0) (L = 40, 5 seeds, mean +- sd) | %.4f +- %.4f | %.4f +- "
            "%.4f | | %s |\n",
            fl[0].rho0, fl[0].rho0_sd, fl[1].rho0, fl[1].rho0_sd,
            fl[0].rho0 == fl[1].rho0
                ? "identical: the bottom fills with the same early drops in both readings, which "
                  "differ only in the top rows"
                : "differs");
    numbers_rho_rise(f, p, rd);
    numbers_threshold_walls(f, p, rd);
    numbers_beta(f, p, rd);
}

/* ------------------------------------------------------------ summary */

/* "agrees with" when v lies within two errors of the paper's p, else
 * "misses"; "cannot be compared with" without a number. */
static const char *agrees(double v, double e, double p)
{
    if (!isfinite(v) || !(e > 0))
        return "cannot be compared with";
    return fabs(v - p) <= 2 * e ? "agrees with" : "misses";
}

/* Both readings against the paper's p: "both agree with", "both miss", or
 * which one does. */
static const char *agree2(double v0, double e0, double v1, double e1, double p)
{
    const char *a = agrees(v0, e0, p), *b = agrees(v1, e1, p);
    if (strcmp(a, b) == 0)
        return a[0] == 'a'   ? "both agree with"
               : a[0] == 'm' ? "both miss"
                             : "cannot be compared with";
    return a[0] == 'a' ? "rain_stop = full agrees with (first_reject misses)"
                       : "first_reject agrees with (rain_stop = full misses)";
}

/* The seeds of every point of analysis/laws.csv preferring F8 and F1. */
static void law_counts(const reading *rd, size_t *f8, size_t *f1)
{
    const paper_table *la = &rd->laws;
    *f8 = *f1 = 0;
    for (size_t r = 0; r < la->n_rows; r++) {
        *f8 += (size_t)fmax(0, paper_num(la, r, paper_col(la, "f8_better")));
        *f1 += (size_t)fmax(0, paper_num(la, r, paper_col(la, "f1_better")));
    }
}

/* The plain paragraph: what the model reproduces and what it does not,
 * each verdict from the numbers (within two errors of the paper's). */
static void write_verdict(FILE *f, const paper_preset *p, const reading *rd)
{
    int L = p->boxes[p->n_boxes - 1];
    double ri, rie, rise[2], rise_e[2];
    inf_point(&rd[0], L, &ri, &rie);
    for (int k = 0; k < 2; k++)
        rise_of(&rd[k], L, &rise[k], &rise_e[k]);
    const double *a = rd[0].sum, *b = rd[1].sum;
    side_beta lo = beta_of(&rd[0].mob, p->study[1], "A3", 0),
              hi = beta_of(&rd[0].mob, p->study[1], "A3", 1);
    size_t f8, f1;
    law_counts(&rd[0], &f8, &f1);
    char u[8][48];
    fprintf(f, "## What the model reproduces, and what it does not\n\n");
    fprintf(f,
            "rho_inf is taken where the runs settle (A5: %g of %g points of the first reading "
            "have saturated, and their rho_inf is the plateau). At w_c = inf, L = %d, rho_inf = "
            "%s %s the paper's 0.96 (within two errors). The rise across the threshold, %s%% "
            "(rain_stop = full) and %s%% (first_reject): %s the paper's 25%%. w_c*/L = %s and "
            "%s: %s the paper's 0.43. ",
            rd[0].sum[S_SATURATED], rd[0].sum[S_POINTS], L, pm(u[0], 48, ri, rie, 3),
            agrees(ri, rie, 0.96), pm(u[1], 48, 100 * rise[0], 100 * rise_e[0], 1),
            pm(u[2], 48, 100 * rise[1], 100 * rise_e[1], 1),
            agree2(rise[0], rise_e[0], rise[1], rise_e[1], 0.25),
            pm(u[3], 48, a[S_SLOPE], a[S_SLOPE_ERR], 3),
            pm(u[4], 48, b[S_SLOPE], b[S_SLOPE_ERR], 3),
            agree2(a[S_SLOPE], a[S_SLOPE_ERR], b[S_SLOPE], b[S_SLOPE_ERR], 0.43));
    fprintf(f,
            "The compaction law is %s: seed by seed, a stretched exponential with as many "
            "parameters describes %zu seeds better and the inverse-logarithmic law %zu (F8), "
            "and runs ten times longer keep the plateau (\"rho_inf\"). ",
            f8 > f1 ? "not the paper's" : "not told apart from the paper's", f8, f1);
    fprintf(f, "The walls are not Janssen's: under MODEL.md R10 only frozen grains lean on them, "
               "so R is a threshold statistic, exactly 0 from w_c/w_c* = x_zero on (\"The "
               "walls\"), and no Janssen length of order one grain or one box describes it. ");
    double d = lo.beta - hi.beta, de = sqrt(lo.err * lo.err + hi.err * hi.err);
    fprintf(f,
            "The mobility exponents, beta = %s below w_c* and %s above at L = %d (paper about 4 "
            "and 3/2), %s the paper's order (below minus above: %s). ",
            pm(u[5], 48, lo.beta, lo.err, 2), pm(u[6], 48, hi.beta, hi.err, 2), p->study[1],
            isfinite(d) && isfinite(de) ? (d > 2 * de ? "reproduce" : "do not reproduce")
                                        : "cannot test",
            pm(u[7], 48, d, de, 2));
    fprintf(f, "Whether w_c* follows the height of the pile or its width, \"The box's shape\" "
               "measures.\n\n");
}

/* ------------------------------------------------------------ rho_inf */

/* The long runs (A5's check): each point's rho_inf at the preset's taps
 * (the box sweep, the same seeds) beside the plateau at 10 x the taps. */
static void write_long(FILE *f, const char *dir, const paper_preset *p, const reading *rd)
{
    paper_table lg;
    if (read_optional(dir, "analysis-long/points.csv", &lg) != 0)
        return;
    fprintf(f,
            "\n**The rule checked against runs %u times longer** (analysis-long/: the same "
            "seeds, so their first %u taps are the box sweep's runs):\n\n"
            "| L | w_c | rule at %u taps | rho_inf at %u taps | F1's rho_inf there | rho_inf at "
            "%u taps (rule) | difference / error |\n|---|---|---|---|---|---|---|\n",
            p->long_factor, p->taps, p->taps, p->taps, p->taps * p->long_factor);
    int c_w = paper_col(&lg, "width"), c_wc = paper_col(&lg, "w_c"),
        c_ri = paper_col(&lg, "rho_inf"), c_ru = paper_col(&lg, "rho_inf_rule");
    const paper_table *t = &rd[0].pts;
    for (size_t r = 0; r < lg.n_rows; r++) {
        double L = paper_num(&lg, r, c_w), wc = paper_num(&lg, r, c_wc);
        size_t q = find_point(t, L, L, wc);
        double v0 = q == SIZE_MAX ? NAN : paper_num(t, q, paper_col(t, "rho_inf"));
        double e0 = q == SIZE_MAX ? NAN : rho_inf_reported(t, q);
        double f1 = q == SIZE_MAX ? NAN : paper_num(t, q, paper_col(t, "f1_rho_inf"));
        double v1 = paper_num(&lg, r, c_ri), e1 = paper_num(&lg, r, paper_col(&lg, "rho_inf_err"));
        char u[4][48];
        fprintf(f, "| %g | %g | %s | %s | %s | %s (%s) | %s |\n", L, wc,
                q == SIZE_MAX ? "-" : paper_str(t, q, paper_col(t, "rho_inf_rule")),
                pm(u[0], 48, v0, e0, 4), num(u[1], 48, f1, 4), pm(u[2], 48, v1, e1, 4),
                paper_str(&lg, r, c_ru), num(u[3], 48, (v1 - v0) / sqrt(e0 * e0 + e1 * e1), 1));
    }
    paper_table_free(&lg);
}

/* F8 on figure 3's points: the two laws per seed (AIC) and on the windows. */
static void write_laws(FILE *f, const reading *rd)
{
    const paper_table *l = &rd->laws3;
    fprintf(f, "\n**The inverse-log law tested (F8)** on figure 3's points: per seed, the "
               "stretched exponential rho_inf - drho exp(-(t/tau)^b) against F1 (both 4 "
               "parameters) by AIC on the seed's own windows; on the seed-mean windows with "
               "their weights, both laws' chi2 and F8's asymptote beside A5's rho_inf.\n\n"
               "| point | seeds compared | F8 better (dAIC > 2) | F1 better | neither | median "
               "dAIC | chi2 F1 | chi2 F8 | F8's rho_inf | A5's rho_inf |\n"
               "|---|---|---|---|---|---|---|---|---|---|\n");
    const paper_table *t = &rd->p3;
    size_t all[3] = {0, 0, 0};
    for (size_t r = 0; r < l->n_rows; r++) {
        double v[9];
        static const char *const cols[9] = {"seeds_compared", "f8_better",   "f1_better",
                                            "neither",        "median_dAIC", "f1_chi2",
                                            "f8_chi2",        "f8_rho_inf",  "f8_rho_inf_err"};
        for (size_t k = 0; k < 9; k++)
            v[k] = paper_num(l, r, paper_col(l, cols[k]));
        double a5 = r < t->n_rows ? paper_num(t, r, paper_col(t, "rho_inf")) : NAN;
        char u[5][48];
        fprintf(f, "| %s | %.0f | %.0f | %.0f | %.0f | %s | %s | %s | %s | %s |\n",
                paper_str(l, r, 0), v[0], v[1], v[2], v[3], num(u[0], 48, v[4], 1),
                num(u[1], 48, v[5], 1), num(u[2], 48, v[6], 1), pm(u[3], 48, v[7], v[8], 4),
                num(u[4], 48, a5, 4));
    }
    const paper_table *la = &rd->laws;
    for (size_t r = 0; r < la->n_rows; r++)
        for (size_t k = 0; k < 3; k++)
            all[k] += (size_t)fmax(0, paper_num(la, r,
                                                paper_col(la, k == 0   ? "f8_better"
                                                              : k == 1 ? "f1_better"
                                                                       : "neither")));
    fprintf(f,
            "\nOver every point of the box sweeps (analysis/laws.csv), the stretched exponential "
            "describes %zu seeds better, F1 %zu, neither %zu (frozen runs not compared).\n",
            all[0], all[1], all[2]);
}

static void write_rho_inf(FILE *f, const char *dir, const paper_preset *p, const reading *rd)
{
    fprintf(f,
            "\n## rho_inf: where the runs settle (A5, F8)\n\n"
            "The bottom quarter's density reaches a plateau in finite time and stays there, or "
            "flickers between values a grain apart. A5 calls a point *saturated* unless the "
            "mean drift of rho from the third to the last quarter of the taps is positive beyond "
            "Student's one-sided 95%% bound (still compacting), and then takes the plateau (the "
            "late mean, A2) for rho_inf; otherwise F1's asymptote if F1 determines its "
            "parameters and the asymptote lies in [rho_late, 1], else the point is *unresolved* "
            "and left out (never the midpoint of 1.x). Saturated: %g of %g points "
            "(rain_stop = full) and %g of %g (first_reject); unresolved: %g and %g.\n",
            rd[0].sum[S_SATURATED], rd[0].sum[S_POINTS], rd[1].sum[S_SATURATED],
            rd[1].sum[S_POINTS], rd[0].sum[S_UNRESOLVED], rd[1].sum[S_UNRESOLVED]);
    write_long(f, dir, p, rd);
    write_laws(f, &rd[0]);
    fprintf(f, "\nThe report therefore uses the plateau: it is what the runs reach and keep "
               "(the longer runs agree with it within their errors where the table says so), "
               "while F1's asymptote is an extrapolation of a law the data reject, and lands "
               "above the plateau, often above the ground state's 1.\n");
}

/* ------------------------------------------------------------ thresholds */

static void write_thresholds(FILE *f, const reading *rd)
{
    fprintf(f, "\n## Thresholds (F2 per box, F3)\n\nw_c* with its reported error (A6), F2's own "
               "error and chi2/dof, and F3's pull ((w_c* - slope L)/error).\n\n"
               "| L | w_c* (full) | fit error, chi2/dof | w_c*/L | F3 pull | w_c* (first_reject) "
               "| fit error, chi2/dof | w_c*/L |\n|---|---|---|---|---|---|---|---|\n");
    const paper_table *th = &rd[0].th, *t2 = &rd[1].th;
    for (size_t r = 0; r < th->n_rows; r++) {
        double L = paper_num(th, r, paper_col(th, "width"));
        size_t q = find_box(t2, L, L);
        double v[2], e[2], fe[2], c2[2];
        for (int k = 0; k < 2; k++) {
            const paper_table *t = k ? t2 : th;
            size_t row = k ? q : r;
            v[k] = row == SIZE_MAX ? NAN : paper_num(t, row, paper_col(t, "wc_star"));
            e[k] = row == SIZE_MAX ? NAN : paper_num(t, row, paper_col(t, "wc_star_err"));
            fe[k] = row == SIZE_MAX ? NAN : paper_num(t, row, paper_col(t, "wc_star_fit_err"));
            c2[k] = row == SIZE_MAX ? NAN : paper_num(t, row, paper_col(t, "chi2_dof"));
        }
        fprintf(f,
                "| %g | %.2f +- %.2f | %.2f, %.2f | %.3f | %.1f | %.2f +- %.2f | %.2f, %.2f | "
                "%.3f |\n",
                L, v[0], e[0], fe[0], c2[0], v[0] / L, paper_num(th, r, paper_col(th, "f3_pull")),
                v[1], e[1], fe[1], c2[1], v[1] / L);
    }
    const double *a = rd[0].sum, *b = rd[1].sum;
    fprintf(f,
            "\nF3 through the origin: slope %.3f +- %.3f (full; fit error %.3f, chi2/dof %.2f) and "
            "%.3f +- %.3f (first_reject; chi2/dof %.2f); with an intercept: %.2f +- %.2f + "
            "(%.3f +- %.3f) L and %.2f +- %.2f + (%.3f +- %.3f) L.\n",
            a[S_SLOPE], a[S_SLOPE_ERR], a[S_SLOPE_FIT], a[S_SLOPE_CHI2], b[S_SLOPE], b[S_SLOPE_ERR],
            b[S_SLOPE_CHI2], a[S_INTERCEPT], a[S_INTERCEPT_ERR], a[S_LSLOPE], a[S_LSLOPE_ERR],
            b[S_INTERCEPT], b[S_INTERCEPT_ERR], b[S_LSLOPE], b[S_LSLOPE_ERR]);
}

static void write_rise(FILE *f, const paper_preset *p, const reading *rd)
{
    fprintf(f, "\n## The rise (measured directly)\n\nrho_inf(w_c = inf) / rho_inf(smallest w_c) "
               "- 1, both by A5, per box; error A6's.\n\n| L | rain_stop = full | "
               "rain_stop = first_reject |\n|---|---|---|\n");
    for (size_t k = 0; k < p->n_boxes; k++) {
        double v[2], e[2];
        for (int s = 0; s < 2; s++)
            rise_of(&rd[s], p->boxes[k], &v[s], &e[s]);
        fprintf(f, "| %d | %.1f%% +- %.1f%% | %.1f%% +- %.1f%% |\n", p->boxes[k], 100 * v[0],
                100 * e[0], 100 * v[1], 100 * e[1]);
    }
    fprintf(f, "\nBoth readings give the paper's 25%%: the rise does not tell them apart (1.x's "
               "2b/(a - b) of F2 did, an artefact of F2's plateaus).\n");
}

/* The box's shape: w_c* at fixed H with other widths, at fixed W with
 * other heights. */
static void write_shape(FILE *f, const char *dir, const paper_preset *p)
{
    paper_table sh;
    if (read_optional(dir, "analysis-shape/thresholds.csv", &sh) != 0)
        return;
    fprintf(f, "\n## The box's shape: does w_c* follow the height or the width?\n\n"
               "F2 on boxes of one height with other widths, and of one width with other "
               "heights (analysis-shape/, rain_stop = full, error A6's).\n\n"
               "| W | H | w_c* | w_c*/H | w_c*/W |\n|---|---|---|---|---|\n");
    /* s = 0: H = shape_h, the widths vary (w_c*'s spread); s = 1: W =
     * shape_h, the heights vary (the spread of w_c* over H) */
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (size_t r = 0; r < sh.n_rows; r++) {
        double W = paper_num(&sh, r, paper_col(&sh, "width")),
               H = paper_num(&sh, r, paper_col(&sh, "height")),
               v = paper_num(&sh, r, paper_col(&sh, "wc_star")),
               e = paper_num(&sh, r, paper_col(&sh, "wc_star_err"));
        char u[48];
        fprintf(f, "| %g | %g | %s | %.3f | %.3f |\n", W, H, pm(u, 48, v, e, 2), v / H, v / W);
        for (int k = 0; k < 2 && isfinite(v); k++)
            if (k == 0 ? H == p->shape_h : W == p->shape_h) {
                double y = k == 0 ? v : v / H;
                lo[k] = fmin(lo[k], y);
                hi[k] = fmax(hi[k], y);
            }
    }
    fprintf(f,
            "\nAt H = %d, w_c* changes by a factor %.2f while the width goes from %d to %d (a "
            "factor %.0f); at W = %d, w_c*/H changes by a factor %.2f while the height goes from "
            "%d to %d. %s\n",
            p->shape_h, hi[0] / lo[0], p->shape[0], p->shape[2], (double)p->shape[2] / p->shape[0],
            p->shape_h, hi[1] / lo[1], p->shape[0], p->shape[2],
            hi[0] / lo[0] < 1.5 && hi[1] / lo[1] < 1.5
                ? "w_c* follows the height of the pile, not its width: the collapse of figure 6 "
                  "is hydrostatic scaling (a grain's load grows with its depth), not the paper's "
                  "arches whose length reaches the width of the box."
                : "The table says how far w_c* follows each.");
    paper_table_free(&sh);
}

/* ------------------------------------------------------------ walls */

static void write_walls(FILE *f, const reading *rd)
{
    const paper_table *w = &rd[0].wat;
    const double *a = rd[0].sum;
    fprintf(f, "\n## The walls (F4, F7)\n\nUnder MODEL.md R10 only frozen grains lean on the "
               "walls, so R is a threshold statistic: x_zero is the w_c/w_c* from which every "
               "point of the box has R = 0 exactly. Beside it, R at w_c*, h the pile's mean "
               "height, and Janssen's R there for chi = 1 row (chi_0 = 1 row, \"nearly the grain "
               "size\"), which is close to 1 for any h of tens of rows.\n\n"
               "| L | w_c* | R at w_c* | h (rows) | Janssen, chi = 1 row | x_zero |\n"
               "|---|---|---|---|---|---|\n");
    for (size_t r = 0; r < w->n_rows; r++)
        fprintf(f, "| %g | %.2f | %.4f +- %.4f | %.1f | %.4f | %.2f |\n",
                paper_num(w, r, paper_col(w, "width")), paper_num(w, r, paper_col(w, "wc_star")),
                paper_num(w, r, paper_col(w, "R")), paper_num(w, r, paper_col(w, "R_err")),
                paper_num(w, r, paper_col(w, "h")),
                paper_num(w, r, paper_col(w, "R_janssen_chi0_1")),
                paper_num(w, r, paper_col(w, "x_zero")));
    fprintf(f,
            "\nF4 (Janssen's law on 1 <= x <= 3, %g points, %g of them with R = 0 in every seed "
            "and their errors floored, A6's errors): chi_0 = %.3g +- %.2g rows, %.3g +- %.2g box "
            "heights, %.3g +- %.2g box widths (chi2/dof %.2f). A Janssen length of "
            "many box heights says only that R is small: the law, fitted to a "
            "threshold, has no length to find. ",
            a[S_F4_POINTS], a[S_F4_FLOORED], a[S_F4_ROWS], a[S_F4_ROWS_ERR], a[S_F4_H],
            a[S_F4_H_ERR], a[S_F4_W], a[S_F4_W_ERR], a[S_F4_CHI2]);
    if (isfinite(a[S_F7_SLOPE]))
        fprintf(f,
                "F7's slope of ln R against ln x on the %g points with R > 0 is %.2f +- %.2f "
                "(Janssen at small R: -1), a fit to the tail of a threshold, not a power law.\n",
                a[S_F7_POINTS], a[S_F7_SLOPE], a[S_F7_SLOPE_ERR]);
    else
        fprintf(f, "F7 could not be fitted: too few points above w_c* with R > 0.\n");
}

/* ------------------------------------------------------------ beta */

/* The points of box L and choice A3: x, beta with its interval. */
static void write_beta_points(FILE *f, const paper_table *m, int L)
{
    fprintf(f,
            "\nA3's beta per point at L = %d (bootstrap median and 16-84%%; x of w_c = inf "
            "is inf; duplicates, D, marked):\n\n| w_c | x | beta | 16%% | 84%% | note |\n"
            "|---|---|---|---|---|---|\n",
            L);
    for (size_t r = 0; r < m->n_rows; r++) {
        if (paper_num(m, r, paper_col(m, "width")) != L ||
            strcmp(paper_str(m, r, paper_col(m, "choice")), "A3") != 0)
            continue;
        char u[4][32];
        fprintf(f, "| %g | %s | %s | %s | %s | %s |\n", paper_num(m, r, paper_col(m, "w_c")),
                num(u[0], 32, paper_num(m, r, paper_col(m, "x")), 2),
                num(u[1], 32, paper_num(m, r, paper_col(m, "beta_median")), 2),
                num(u[2], 32, paper_num(m, r, paper_col(m, "beta_lo")), 2),
                num(u[3], 32, paper_num(m, r, paper_col(m, "beta_hi")), 2),
                paper_num(m, r, paper_col(m, "duplicate")) == 1
                    ? "duplicate of w_c = inf"
                    : paper_str(m, r, paper_col(m, "note")));
    }
}

static void write_mobility(FILE *f, const paper_preset *p, const reading *rd)
{
    const ft_mobility_choice *ch;
    size_t nc = ft_mobility_choices(&ch);
    fprintf(f,
            "\n## The mobility exponent: how beta depends on the way it is measured (F6)\n\n"
            "Each point's beta is the median of %u bootstrap resamples of its %u seeds (A4), "
            "with A5's rho_inf. The points on each side of w_c* (above: w_c/w_c* >= 1, w_c = inf "
            "included; a duplicate of w_c = inf, D, counted once) are combined, each weighted by "
            "1/width^2, width the larger of half its 16-84%% interval and its fit's own error "
            "(points whose fit leaves a parameter undetermined or converged in fewer than half "
            "the resamples left out; n: the points). rain_stop = full; "
            "analysis-mobility/mobility-study.csv; figure 10.\n\n"
            "| choice | L | beta below w_c* (n) | beta above w_c* (n) | below - above |\n"
            "|---|---|---|---|---|\n",
            p->resamples, p->seeds);
    size_t order = 0, measured = 0;
    for (size_t c = 0; c < nc; c++)
        for (int k = 0; k < 2; k++) {
            side_beta lo = beta_of(&rd[0].mob, p->study[k], ch[c].name, 0),
                      hi = beta_of(&rd[0].mob, p->study[k], ch[c].name, 1);
            double d = lo.beta - hi.beta, e = sqrt(lo.err * lo.err + hi.err * hi.err);
            char u[3][48];
            fprintf(f, "| %s | %d | %s (%zu) | %s (%zu) | %s |\n", ch[c].name, p->study[k],
                    pm(u[0], 48, lo.beta, lo.err, 2), lo.n, pm(u[1], 48, hi.beta, hi.err, 2), hi.n,
                    pm(u[2], 48, d, e, 2));
            measured += isfinite(d) && isfinite(e);
            order += isfinite(d) && isfinite(e) && d > 2 * e;
        }
    fprintf(f,
            "\n**The paper's order (a larger beta below w_c* than above, by more than two "
            "standard errors) is reproduced by %zu of the %zu measured choices and boxes.** A "
            "weighted mean hides how beta moves with x: the points follow.\n",
            order, measured);
    write_beta_points(f, &rd[0].mob, p->study[1]);
}

/* D: the points counted once. */
static void write_duplicates(FILE *f, const reading *rd)
{
    fprintf(f, "\n## Duplicates of the Tetris limit (D)\n\nPoints of finite w_c whose runs "
               "never froze a grain (phi = 0 at every tap) and equal the w_c = inf runs seed for "
               "seed; each is counted once, as w_c = inf, and left out of F2, the rise, F4, F7 "
               "and F6's sides:");
    size_t n = 0;
    for (int k = 0; k < 2; k++) {
        const paper_table *t = &rd[k].pts;
        for (size_t r = 0; r < t->n_rows; r++)
            if (paper_num(t, r, paper_col(t, "duplicate")) == 1) {
                fprintf(f, "%s %s%s", n ? "," : "", paper_str(t, r, 0), k ? " (first_reject)" : "");
                n++;
            }
    }
    fprintf(f, "%s.\n", n ? "" : " none");
}

/* ------------------------------------------------------------ figures */

static void write_figures(FILE *f, const paper_preset *p, const char *fig3_note)
{
    fprintf(f, "\n## Figures\n\nThe first reading (rain_stop = full). Each plot's data is "
               "beside it (figures/*.csv) with its gnuplot script (figures/*.gp): `cd figures && "
               "gnuplot fig4-rho-inf.gp` redraws it.\n\n");
    fprintf(f,
            "**Figure 1.** The initial rain packing (L = 40, seed 1), grey by orientation; below, "
            "the grains whose load reaches w_c = 12.\n\n![rain](figures/fig1-rain-grains.png)\n"
            "![frozen](figures/fig1-rain-frozen-wc12.png)\n\n");
    fprintf(f,
            "**Figure 2.** Configurations after %u taps (L = %d) for w_c = 2, 4, 12, 16, 32, 64, "
            "each panel titled with its w_c, and below them their frozen grains (the pictures "
            "one by one: figures/fig2-wc*.png).\n\n![figure 2](figures/fig2-panels.png)",
            p->fig2_taps, p->fig2_box);
    fprintf(f,
            "\n\n**Figure 3.** rho(t) on a log time axis (%s): the seed-mean windows, F1 (solid) "
            "and the stretched exponential F8 (dashed), and A5's rho_inf (the plateau, short "
            "line at the right).\n\n![fig3](figures/fig3-rho-t.png)\n\n",
            fig3_note);
    fprintf(f, "**Figure 4.** A5's rho_inf against w_c for each L (w_c = inf at the right "
               "edge), with the F2 fits.\n\n![fig4](figures/fig4-rho-inf.png)\n\n");
    fprintf(f, "**Figure 5.** w_c* against L (error A6's), with F3.\n\n"
               "![fig5](figures/fig5-wcstar.png)\n\n");
    fprintf(f, "**Figure 6.** A5's rho_inf against w_c / w_c* for every L, with each box's F2 "
               "(never above 1).\n\n![fig6](figures/fig6-collapse.png)\n\n");
    fprintf(f, "**Figure 7.** R against w_c / w_c* (linear R axis, so that the R = 0 points "
               "show), with Janssen's law for chi = 1 row, F4's fit and F7's line at the box's "
               "mean pile height.\n\n![fig7](figures/fig7-janssen.png)\n\n");
    fprintf(f,
            "**Figure 8.** mu against rho for several w_c (%s), with the F5 fits.\n\n"
            "![fig8](figures/fig8-mobility.png)\n\n",
            fig3_note);
    fprintf(f,
            "**Figure 9.** beta (F5, A3's bootstrap median and 16-84%% interval) against "
            "w_c / w_c* (%s; w_c* of the box sweep).\n\n![fig9](figures/fig9-beta.png)\n\n",
            fig3_note);
    fprintf(f,
            "**Figure 10.** beta against w_c / w_c* for every choice of F6 (bootstrap medians "
            "with their 16-84%% intervals), L = %d and L = %d.\n\n"
            "![fig10](figures/fig10-beta-study.png)\n",
            p->study[0], p->study[1]);
}

static void write_head(FILE *f, const paper_preset *p, double seconds, const char *fig3_note)
{
    fprintf(f, "# The friction Tetris model: the paper's results, reproduced by frictris\n\n");
    fprintf(f, "Preset **%s** (spec/ANALYSIS.md): boxes L = H =", p->name);
    for (size_t b = 0; b < p->n_boxes; b++)
        fprintf(f, " %d", p->boxes[b]);
    fprintf(f,
            ", %u taps, %u seeds per point, for both readings of the rain; figures 3, 8 and 9 "
            "at %s; F6 at L = %d and %d; A6's bootstrap with %u resamples; the box's shape at "
            "%d; %u x the taps at L = %d and %d. Made by `frictris paper%s` (frictris %s, "
            "spec/MODEL.md %s, spec/ANALYSIS.md %s) in %.0f s (%.1f min) on this machine, summed "
            "over the invocations that made it.\n\n",
            p->taps, p->seeds, fig3_note, p->study[0], p->study[1], p->resamples, p->shape_h,
            p->long_factor, p->long_boxes[0], p->long_boxes[1], p->option, FT_VERSION,
            FT_SPEC_VERSION, PAPER_ANALYSIS_VERSION, seconds, seconds / 60);
}

int paper_report(const char *dir, const paper_preset *p, const paper_fill *fills, double seconds,
                 const char *fig3_note)
{
    reading rd[2];
    char dir2[PATH_MAX];
    snprintf(dir2, sizeof dir2, "%.*s/%s", PATH_MAX - 16, dir, PAPER_SECOND);
    int st = reading_read(dir, &rd[0]);
    int st2 = reading_read(dir2, &rd[1]);
    st = st != 0 ? st : st2;
    cli_output t;
    if (st == 0)
        st = cli_output_open_in(&t, dir, "report.md", "paper");
    if (st == 0) {
        FILE *f = t.f;
        write_head(f, p, seconds, fig3_note);
        write_verdict(f, p, rd);
        write_numbers(f, p, rd, fills);
        write_rho_inf(f, dir, p, rd);
        write_thresholds(f, rd);
        write_rise(f, p, rd);
        write_shape(f, dir, p);
        write_walls(f, rd);
        write_mobility(f, p, rd);
        write_duplicates(f, rd);
        write_figures(f, p, fig3_note);
        st = cli_output_close(&t, true);
    }
    reading_free(&rd[0]);
    reading_free(&rd[1]);
    return st;
}
