/* paper_report.c - report.md of frictris paper: frictris's numbers beside
 * the paper's for both readings of the rain (MODEL.md R8), each with its
 * error bar and a sentence, made of numbers, on every difference; beta's
 * sensitivity (ANALYSIS.md F6), the walls against Janssen (F4, F7), the
 * thresholds of every box, and the figures. */
#include "paper.h"

#include <math.h>
#include <string.h>

/* One reading's numbers. */
typedef struct numbers {
    int Lmax;
    double ri_inf, ri_inf_err;               /* rho_inf at w_c = inf, largest box (F1) */
    double x_low, R_low, R_low_err;          /* R at the smallest w_c / w_c* */
    double x_3, R_3, R_3_err;                /* R nearest w_c / w_c* = 3 */
    double change, change_err;               /* rho_inf's change across w_c* (F2) */
    double slope, slope_err, chi0, chi0_err; /* F3 through 0, F4 */
    double f7_slope, f7_slope_err, f7_chi0, f7_chi0_err, f7_birge; /* F7 */
    size_t f7_points;
} numbers;

/* beta on one side of w_c* (below: x < 1; above: x >= 1, w_c = inf
 * included) for one choice and box (F6): the mean of the points' bootstrap
 * medians weighted by 1 / width^2, width = max(half the 16-84% interval,
 * the fit's own error on every seed), over the points whose fit on every
 * seed converged and determines its parameters, converged in at least half
 * of the resamples, and whose width is not 0 (seeds that do not differ). */
typedef struct side_beta {
    double beta, err;
    size_t n;
} side_beta;

/* rho_inf at w_c = inf, and R at the smallest w_c / w_c* and nearest 3, for
 * the largest box. */
static void box_numbers(const paper_table *pts, numbers *nb)
{
    int c_w = paper_col(pts, "width"), c_wc = paper_col(pts, "w_c"),
        c_ri = paper_col(pts, "rho_inf"), c_re = paper_col(pts, "rho_inf_err"),
        c_x = paper_col(pts, "x"), c_R = paper_col(pts, "R_late"),
        c_Re = paper_col(pts, "R_late_err");
    nb->ri_inf = nb->ri_inf_err = nb->R_low = nb->R_low_err = nb->R_3 = nb->R_3_err = NAN;
    nb->x_low = nb->x_3 = NAN;
    for (size_t r = 0; r < pts->n_rows; r++) {
        if (paper_num(pts, r, c_w) != nb->Lmax)
            continue;
        double x = paper_num(pts, r, c_x);
        if (isinf(paper_num(pts, r, c_wc))) {
            nb->ri_inf = paper_num(pts, r, c_ri);
            nb->ri_inf_err = paper_num(pts, r, c_re);
        }
        if (isfinite(x) && (isnan(nb->x_low) || x < nb->x_low)) {
            nb->x_low = x;
            nb->R_low = paper_num(pts, r, c_R);
            nb->R_low_err = paper_num(pts, r, c_Re);
        }
        if (isfinite(x) && (isnan(nb->x_3) || fabs(log(x / 3.0)) < fabs(log(nb->x_3 / 3.0)))) {
            nb->x_3 = x;
            nb->R_3 = paper_num(pts, r, c_R);
            nb->R_3_err = paper_num(pts, r, c_Re);
        }
    }
}

/* The change of rho_inf across w_c* (F2): 2b over the lower plateau a - b. */
static void change_numbers(const paper_table *th, numbers *nb)
{
    int t_w = paper_col(th, "width"), t_a = paper_col(th, "a"), t_ae = paper_col(th, "a_err"),
        t_b = paper_col(th, "b"), t_be = paper_col(th, "b_err");
    nb->change = nb->change_err = NAN;
    for (size_t r = 0; r < th->n_rows; r++)
        if (paper_num(th, r, t_w) == nb->Lmax && isfinite(paper_num(th, r, t_b))) {
            double a = paper_num(th, r, t_a), b = paper_num(th, r, t_b),
                   ea = paper_num(th, r, t_ae), eb = paper_num(th, r, t_be);
            nb->change = 2 * b / (a - b);
            /* d/da = -2b/(a-b)^2, d/db = 2a/(a-b)^2 (correlation neglected) */
            nb->change_err = sqrt(pow(2 * b / ((a - b) * (a - b)) * ea, 2) +
                                  pow(2 * a / ((a - b) * (a - b)) * eb, 2));
        }
}

static side_beta beta_of(const paper_table *m, int L, const char *choice, int above)
{
    int c_w = paper_col(m, "width"), c_x = paper_col(m, "x"), c_c = paper_col(m, "choice"),
        c_b = paper_col(m, "beta_median"), c_lo = paper_col(m, "beta_lo"),
        c_hi = paper_col(m, "beta_hi"), c_f = paper_col(m, "fitted"),
        c_r = paper_col(m, "resamples"), c_e = paper_col(m, "beta_err"), c_n = paper_col(m, "note");
    double s = 0, w = 0;
    side_beta out = {NAN, NAN, 0};
    for (size_t r = 0; r < m->n_rows; r++) {
        double x = paper_num(m, r, c_x), b = paper_num(m, r, c_b), e = paper_num(m, r, c_e),
               half = 0.5 * (paper_num(m, r, c_hi) - paper_num(m, r, c_lo));
        /* the width: the bootstrap's, or the fit's own error when that is
         * wider (a frozen pile's resamples agree on a beta the data do not
         * determine) */
        double width = fmax(half, e);
        if (paper_num(m, r, c_w) != L || strcmp(paper_str(m, r, c_c), choice) != 0 || isnan(x) ||
            (x >= 1.0) != above || !isfinite(b) || !isfinite(e) ||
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

/* "v +- e" with `digits` decimals, or "not measured" when v or e is not a
 * number; into buf (one of the caller's), returned. */
static const char *pm(char *buf, size_t size, double v, double e, int digits)
{
    if (!isfinite(v) || !isfinite(e))
        snprintf(buf, size, "not measured");
    else
        snprintf(buf, size, "%.*f +- %.*f", digits, v, digits, e);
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

/* A reading's tables and summary. */
typedef struct reading {
    paper_table pts, th, p3, mob, wat;
    numbers nb;
} reading;

static int reading_read(const char *dir, const paper_preset *p, reading *rd)
{
    memset(rd, 0, sizeof *rd);
    int st = paper_tables_read(dir, &rd->pts, &rd->th, &rd->p3);
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/analysis-mobility/mobility-study.csv", dir);
    if (st == 0)
        st = paper_table_read(path, &rd->mob);
    snprintf(path, sizeof path, "%s/analysis/walls_at_threshold.csv", dir);
    if (st == 0)
        st = paper_table_read(path, &rd->wat);
    static const char *const keys[10] = {"F3_slope_origin", "F3_slope_origin_err",
                                         "F4_chi0",         "F4_chi0_err",
                                         "F7_slope",        "F7_slope_err",
                                         "F7_chi0",         "F7_chi0_err",
                                         "F7_birge",        "F7_points"};
    double v[10];
    paper_read_summary(dir, keys, v, 10);
    numbers *nb = &rd->nb;
    nb->slope = v[0], nb->slope_err = v[1], nb->chi0 = v[2], nb->chi0_err = v[3];
    nb->f7_slope = v[4], nb->f7_slope_err = v[5], nb->f7_chi0 = v[6], nb->f7_chi0_err = v[7];
    nb->f7_birge = v[8];
    nb->f7_points = isfinite(v[9]) ? (size_t)v[9] : 0;
    nb->Lmax = p->boxes[p->n_boxes - 1];
    if (st == 0) {
        box_numbers(&rd->pts, nb);
        change_numbers(&rd->th, nb);
    }
    return st;
}

static void reading_free(reading *rd)
{
    paper_table_free(&rd->pts);
    paper_table_free(&rd->th);
    paper_table_free(&rd->p3);
    paper_table_free(&rd->mob);
    paper_table_free(&rd->wat);
}

/* "the first reading (R8 full)", "the second (first_reject)", or "both"
 * for the reading closer to the paper's value (within 10% of each other's
 * distance: both). */
static const char *closer(double a, double b, double paper)
{
    double da = fabs(a - paper), db = fabs(b - paper);
    if (!isfinite(da) || !isfinite(db))
        return "neither can be told (a value is missing)";
    if (fabs(da - db) <= 0.1 * fmax(da, db))
        return "both are as close";
    return da < db ? "rain_stop = full is closer" : "rain_stop = first_reject is closer";
}

static void write_numbers(FILE *f, const paper_preset *p, const reading *rd, const paper_fill *fl)
{
    const numbers *a = &rd[0].nb, *b = &rd[1].nb;
    fprintf(f, "## Numbers\n\nTwo readings of the paper's rain (MODEL.md R8): `rain_stop = full`, "
               "the default (a drop that is rejected is spent and the rain goes on until the top "
               "row admits no grain), and `rain_stop = first_reject` (the rain ends at its first "
               "rejected drop). Errors are one standard error.\n\n"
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
    char u[2][48], z[2][16];
    fprintf(f, "| rho_inf at w_c = inf (L = %d, F1) | %s | %s | about 0.96 | %s |\n", a->Lmax,
            pm(u[0], 48, a->ri_inf, a->ri_inf_err, 3), pm(u[1], 48, b->ri_inf, b->ri_inf_err, 3),
            closer(a->ri_inf, b->ri_inf, 0.96));
    fprintf(f,
            "| w_c* / L (F3, through the origin) | %.3f +- %.3f | %.3f +- %.3f | 0.43 | %s; %.1f "
            "and %.1f standard errors from 0.43 |\n",
            a->slope, a->slope_err, b->slope, b->slope_err, closer(a->slope, b->slope, 0.43),
            fabs(a->slope - 0.43) / a->slope_err, fabs(b->slope - 0.43) / b->slope_err);
    fprintf(
        f,
        "| change of rho_inf across w_c* (F2, L = %d: 2b / (a - b)) | %.0f%% +- %.0f%% | %.0f%% "
        "+- %.0f%% | about 25%% | %s%s |\n",
        a->Lmax, 100 * a->change, 100 * a->change_err, 100 * b->change, 100 * b->change_err,
        closer(a->change, b->change, 0.25),
        fl[0].rho0 == fl[1].rho0 ? "; with the bottom's rho(0) the same in both readings (row 2), "
                                   "the difference is not the rain's starting density"
                                 : "; the bottom's rho(0) differs between the readings (row 2)");
    fprintf(f,
            "| R at the smallest w_c/w_c* (%.2f; %.2f), and nearest w_c/w_c* = 3 (%.2f; %.2f), L = "
            "%d | %.3f +- %.3f, %.4f +- %.4f | %.3f +- %.3f, %.4f +- %.4f | R falls towards 0 as "
            "w_c grows | %s |\n",
            a->x_low, b->x_low, a->x_3, b->x_3, a->Lmax, a->R_low, a->R_low_err, a->R_3, a->R_3_err,
            b->R_low, b->R_low_err, b->R_3, b->R_3_err,
            a->R_3 < a->R_low && b->R_3 < b->R_low ? "falls in both, as in the paper"
                                                   : "does not fall in both");
    fprintf(f,
            "| Janssen's chi_0, rows (F4 on 1 <= w_c/w_c* <= 3; F7 on every point above w_c* "
            "with R > 0) | F4 %.3g +- %.2g; F7 %.3g +- %.2g | F4 %.3g +- %.2g; F7 %.3g +- %.2g | "
            "\"nearly the grain size\" (1) | see \"The walls against Janssen\": F7's slope of ln "
            "R against ln(w_c/w_c*) is %.2f +- %.2f and %.2f +- %.2f, where Janssen's law gives "
            "-1 |\n",
            a->chi0, a->chi0_err, a->f7_chi0, a->f7_chi0_err, b->chi0, b->chi0_err, b->f7_chi0,
            b->f7_chi0_err, a->f7_slope, a->f7_slope_err, b->f7_slope, b->f7_slope_err);
    for (int side = 0; side < 2; side++) {
        side_beta x = beta_of(&rd[0].mob, p->study[1], "A3", side),
                  y = beta_of(&rd[1].mob, p->study[1], "A3", side);
        double paper = side ? 1.5 : 4.0;
        fprintf(f,
                "| beta %s w_c* (F5 = F6's A3, L = %d, bootstrap over seeds, %zu; %zu points) | "
                "%s | %s | about %s | %s and %s standard errors from the paper; see \"The "
                "mobility exponent\" for every other way of measuring it |\n",
                side ? "above" : "below", p->study[1], x.n, y.n, pm(u[0], 48, x.beta, x.err, 2),
                pm(u[1], 48, y.beta, y.err, 2), side ? "3/2" : "4",
                away(z[0], 16, x.beta, x.err, paper), away(z[1], 16, y.beta, y.err, paper));
    }
}

/* F6: beta below and above w_c* for every choice and study box. */
static void write_mobility(FILE *f, const paper_preset *p, const reading *rd)
{
    const ft_mobility_choice *ch;
    size_t nc = ft_mobility_choices(&ch);
    fprintf(f,
            "\n## The mobility exponent: how beta depends on the way it is measured (F6)\n\n"
            "Each point's beta is the median of %u bootstrap resamples of its %u seeds, with the "
            "16-84%% interval (spec/ANALYSIS.md A4); below, the points on each side of w_c* "
            "(above: w_c/w_c* >= 1, w_c = inf included) are combined, each weighted by "
            "1/width^2 with width the larger of half its interval and its fit's own error "
            "(points whose fit on every seed failed or leaves a parameter undetermined, "
            "converged in fewer than half of the resamples, or has no width left out; n: the "
            "points). Every "
            "choice changes one thing against A3, the report's F5: the first tap that enters "
            "(t >= 10 ... 300), the pairs (bins in rho, raw taps), mu's region (mu_pile: the "
            "whole pile) or rho_inf (free in the fit). rain_stop = full; data: "
            "analysis-mobility/mobility-study.csv "
            "(every point, every choice); figure 10.\n\n"
            "| choice | L | beta below w_c* (n) | beta above w_c* (n) | below - above |\n"
            "|---|---|---|---|---|\n",
            p->resamples, p->seeds);
    size_t order = 0, measured = 0;
    char which[512] = "";
    for (size_t c = 0; c < nc; c++)
        for (int k = 0; k < 2; k++) {
            side_beta lo = beta_of(&rd[0].mob, p->study[k], ch[c].name, 0),
                      hi = beta_of(&rd[0].mob, p->study[k], ch[c].name, 1);
            double d = lo.beta - hi.beta, e = sqrt(lo.err * lo.err + hi.err * hi.err);
            char u[3][48];
            fprintf(f, "| %s | %d | %s (%zu) | %s (%zu) | %s |\n", ch[c].name, p->study[k],
                    pm(u[0], 48, lo.beta, lo.err, 2), lo.n, pm(u[1], 48, hi.beta, hi.err, 2), hi.n,
                    pm(u[2], 48, d, e, 2));
            if (!isfinite(d) || !isfinite(e))
                continue;
            measured++;
            if (d > 2 * e) {
                order++;
                size_t used = strlen(which);
                snprintf(which + used, sizeof which - used, "%s%s at L = %d (%+.2f +- %.2f)",
                         used ? ", " : "", ch[c].name, p->study[k], d, e);
            }
        }
    side_beta a_lo = beta_of(&rd[0].mob, p->study[1], "A3", 0),
              a_hi = beta_of(&rd[0].mob, p->study[1], "A3", 1),
              b_lo = beta_of(&rd[1].mob, p->study[1], "A3", 0),
              b_hi = beta_of(&rd[1].mob, p->study[1], "A3", 1);
    char u[3][48];
    fprintf(
        f,
        "\nWith rain_stop = first_reject (first_reject/analysis-mobility/mobility-study.csv), "
        "A3 at L = %d gives beta = %s below w_c* (%zu points) and %s above (%zu points): "
        "below - above = %s.\n",
        p->study[1], pm(u[0], 48, b_lo.beta, b_lo.err, 2), b_lo.n,
        pm(u[1], 48, b_hi.beta, b_hi.err, 2), b_hi.n,
        pm(u[2], 48, b_lo.beta - b_hi.beta, sqrt(b_lo.err * b_lo.err + b_hi.err * b_hi.err), 2));
    fprintf(f, "\n");
    if (measured == 0)
        fprintf(f, "**Whether any choice reproduces the paper's order (a larger beta below w_c* "
                   "than above) cannot be told here:** no choice and box has beta measured on "
                   "both sides of w_c*. ");
    else if (order == 0)
        fprintf(f,
                "**The paper's order (a larger beta below w_c* than above) is reproduced by no "
                "choice:** of the %zu choices and boxes where both sides could be measured, none "
                "has beta below w_c* more than two standard errors above beta above it. ",
                measured);
    else
        fprintf(f,
                "**The paper's order (a larger beta below w_c* than above, by more than two "
                "standard errors) is reproduced by %zu of the %zu measured choices and boxes:** "
                "%s. ",
                order, measured, which);
    fprintf(f,
            "The report uses A3 (beta = %.2f +- %.2f below and %.2f +- %.2f above at L = %d): its "
            "windows weigh every decade of t alike, as F1 does, its errors come from independent "
            "seeds rather than from correlated successive taps, and it measures mu where rho is "
            "measured (the bottom region, R12); raw taps and bins in rho give the late, nearly "
            "relaxed taps almost all the weight, and a free rho_inf adds a parameter that the "
            "short range of rho_inf - rho cannot pin (compare the number of points fitted).\n",
            a_lo.beta, a_lo.err, a_hi.beta, a_hi.err, p->study[1]);
}

/* F4 and F7: R at w_c*, Janssen with chi_0 = 1, the fits. */
static void write_walls(FILE *f, const reading *rd)
{
    const paper_table *w = &rd[0].wat;
    const numbers *nb = &rd[0].nb;
    int c_w = paper_col(w, "width"), c_s = paper_col(w, "wc_star"), c_R = paper_col(w, "R"),
        c_Re = paper_col(w, "R_err"), c_h = paper_col(w, "h"),
        c_J = paper_col(w, "R_janssen_chi0_1");
    fprintf(f, "\n## The walls against Janssen (F4, F7)\n\nR at w_c = w_c* (A2's R interpolated "
               "in ln w_c between the box's nearest points), beside Janssen's R = 1 - (chi/h)(1 - "
               "exp(-h/chi)) with chi = chi_0 w_c/w_c* = 1 row (chi_0 = 1, \"nearly the grain "
               "size\") and h the pile's mean height (spec/ANALYSIS.md F7). rain_stop = full; the "
               "other reading's table is first_reject/analysis/walls_at_threshold.csv.\n\n"
               "| L | w_c* | R at w_c* | h (rows) | Janssen, chi_0 = 1 | ratio |\n"
               "|---|---|---|---|---|---|\n");
    double ratio_lo = INFINITY, ratio_hi = 0;
    for (size_t r = 0; r < w->n_rows; r++) {
        double R = paper_num(w, r, c_R), J = paper_num(w, r, c_J);
        fprintf(f, "| %g | %.2f | %.4f +- %.4f | %.1f | %.4f | %.3g |\n", paper_num(w, r, c_w),
                paper_num(w, r, c_s), R, paper_num(w, r, c_Re), paper_num(w, r, c_h), J, R / J);
        if (isfinite(R / J)) {
            ratio_lo = fmin(ratio_lo, R / J);
            ratio_hi = fmax(ratio_hi, R / J);
        }
    }
    if (ratio_lo <= ratio_hi)
        fprintf(f,
                "\nAt the threshold frictris's walls carry %.2g to %.2g of what Janssen's law with "
                "chi_0 = 1 gives: with chi of one row every grain's weight would go to the walls "
                "within a row (R close to 1), while in frictris only frozen grains lean on the "
                "walls (MODEL.md R10). ",
                ratio_lo, ratio_hi);
    else
        fprintf(f, "\nNo box has R at w_c* (no w_c*, or w_c* outside its points' w_c). ");
    if (isfinite(nb->f7_slope))
        fprintf(f,
                "Above w_c*, where R is small and Janssen's law tends to R = h w_c*/(2 chi_0 w_c), "
                "ln R against ln(w_c/w_c*) has the slope %.2f +- %.2f over %zu points (F7), %.1f "
                "standard errors from Janssen's -1. ",
                nb->f7_slope, nb->f7_slope_err, nb->f7_points,
                fabs(nb->f7_slope + 1) / nb->f7_slope_err);
    if (isfinite(nb->f7_chi0))
        fprintf(f,
                "The small-R fit R = h/(2 chi_0 x) gives chi_0 = %.3g +- %.2g rows, its error "
                "scaled by the Birge ratio %.2g (the scatter the law leaves), against F4's %.3g "
                "+- %.2g on 1 <= x <= 3. ",
                nb->f7_chi0, nb->f7_chi0_err, nb->f7_birge, nb->chi0, nb->chi0_err);
    if (isfinite(nb->f7_slope) && fabs(nb->f7_slope + 1) > 3 * nb->f7_slope_err)
        fprintf(f,
                "R falls off %s than Janssen's 1/x, so no single chi_0 describes it: the "
                "fitted chi_0 is a scale of the points it is fitted on, not a length of the "
                "pile, and it is not the grain size.\n",
                nb->f7_slope < -1 ? "faster" : "more slowly");
    else
        fprintf(f, "\n");
}

static void write_thresholds(FILE *f, const reading *rd)
{
    const paper_table *th = &rd[0].th, *t2 = &rd[1].th;
    int t_w = paper_col(th, "width"), t_ws = paper_col(th, "wc_star"),
        t_we = paper_col(th, "wc_star_err");
    int u_ws = paper_col(t2, "wc_star"), u_we = paper_col(t2, "wc_star_err");
    fprintf(f, "\n## Thresholds (F2, per box)\n\n| L | w_c* (full) | w_c* / L | w_c* "
               "(first_reject) | w_c* / L |\n|---|---|---|---|---|\n");
    for (size_t r = 0; r < th->n_rows; r++) {
        double L = paper_num(th, r, t_w);
        double s2 = r < t2->n_rows ? paper_num(t2, r, u_ws) : NAN,
               e2 = r < t2->n_rows ? paper_num(t2, r, u_we) : NAN;
        fprintf(f, "| %g | %.2f +- %.2f | %.3f | %.2f +- %.2f | %.3f |\n", L,
                paper_num(th, r, t_ws), paper_num(th, r, t_we), paper_num(th, r, t_ws) / L, s2, e2,
                s2 / L);
    }
}

static void write_figures(FILE *f, const paper_preset *p, const char *fig3_note)
{
    fprintf(f, "\n## Figures\n\nThe first reading (rain_stop = full). Each plot's data is beside "
               "it (figures/*.csv) with its gnuplot script (figures/*.gp): `cd figures && gnuplot "
               "fig4-rho-inf.gp` redraws it.\n\n");
    fprintf(f,
            "**Figure 1.** The initial rain packing (L = 40, seed 1), grey by orientation; below, "
            "the grains whose load reaches w_c = 12.\n\n![rain](figures/fig1-rain-grains.png)\n"
            "![frozen](figures/fig1-rain-frozen-wc12.png)\n\n");
    fprintf(f,
            "**Figure 2.** Configurations after %u taps (L = %d) for w_c = 2, 4, 12, 16, 32, 64, "
            "and below them their frozen grains.\n\n",
            p->fig2_taps, p->fig2_box);
    for (size_t k = 0; k < 6; k++)
        fprintf(f, "![w_c = %d](figures/fig2-wc%d.png) ", PAPER_FIG2_WC[k], PAPER_FIG2_WC[k]);
    fputs("\n\n", f);
    for (size_t k = 0; k < 6; k++)
        fprintf(f, "![frozen, w_c = %d](figures/fig2-wc%d-frozen.png) ", PAPER_FIG2_WC[k],
                PAPER_FIG2_WC[k]);
    fprintf(f,
            "\n\n**Figure 3.** rho(t) on a log time axis (%s), with the F1 fits.\n\n"
            "![fig3](figures/fig3-rho-t.png)\n\n",
            fig3_note);
    fprintf(f, "**Figure 4.** rho_inf against w_c for each L, with the F2 "
               "fits.\n\n![fig4](figures/fig4-rho-inf.png)\n\n");
    fprintf(f, "**Figure 5.** w_c* against L, with F3.\n\n![fig5](figures/fig5-wcstar.png)\n\n");
    fprintf(f, "**Figure 6.** rho_inf against w_c / w_c* for every "
               "L.\n\n![fig6](figures/fig6-collapse.png)\n\n");
    fprintf(f, "**Figure 7.** R against w_c / w_c* (log axes; R = 0 not shown), with Janssen's "
               "law for chi_0 = 1, F4's fit and F7's small-R line, each at the box's mean pile "
               "height.\n\n![fig7](figures/fig7-janssen.png)\n\n");
    fprintf(f,
            "**Figure 8.** mu against rho for several w_c (%s), with the F5 fits.\n\n"
            "![fig8](figures/fig8-mobility.png)\n\n",
            fig3_note);
    fprintf(f, "**Figure 9.** beta against w_c / w_c* (%s).\n\n![fig9](figures/fig9-beta.png)\n\n",
            fig3_note);
    fprintf(f,
            "**Figure 10.** beta against w_c / w_c* for every choice of F6 (bootstrap medians "
            "with their 16-84%% intervals), L = %d and L = %d.\n\n"
            "![fig10](figures/fig10-beta-study.png)\n",
            p->study[0], p->study[1]);
}

int paper_report(const char *dir, const paper_preset *p, const paper_fill *fills, double seconds,
                 const char *fig3_note)
{
    reading rd[2];
    char dir2[PATH_MAX];
    snprintf(dir2, sizeof dir2, "%.*s/%s", PATH_MAX - 16, dir, PAPER_SECOND);
    int st = reading_read(dir, p, &rd[0]);
    int st2 = reading_read(dir2, p, &rd[1]);
    st = st != 0 ? st : st2;
    cli_output t;
    if (st == 0)
        st = cli_output_open_in(&t, dir, "report.md", "paper");
    if (st == 0) {
        FILE *f = t.f;
        fprintf(f, "# The friction Tetris model: the paper's results, reproduced by frictris\n\n");
        fprintf(f, "Preset **%s** (spec/ANALYSIS.md): boxes L = H =", p->name);
        for (size_t b = 0; b < p->n_boxes; b++)
            fprintf(f, " %d", p->boxes[b]);
        fprintf(f,
                ", %u taps, %u seeds per point, for both readings of the rain; figures 3, 8 and "
                "9 at %s; F6 at L = %d and %d. Made by `frictris paper%s` (frictris %s, "
                "spec/MODEL.md %s) in %.0f s (%.1f min) on this machine, summed over the "
                "invocations that made it.\n\n",
                p->taps, p->seeds, fig3_note, p->study[0], p->study[1], p->option, FT_VERSION,
                FT_SPEC_VERSION, seconds, seconds / 60);
        write_numbers(f, p, rd, fills);
        write_mobility(f, p, rd);
        write_walls(f, rd);
        write_thresholds(f, rd);
        write_figures(f, p, fig3_note);
        st = cli_output_close(&t, true);
    }
    reading_free(&rd[0]);
    reading_free(&rd[1]);
    return st;
}
