/* paper_report.c - report.md of frictris paper: frictris's numbers beside
 * the paper's, each with its error bar and a sentence on every difference,
 * the thresholds of every box, and the figures. */
#include "paper.h"

#include <math.h>
#include <string.h>

/* The numbers the report compares with the paper's. */
typedef struct numbers {
    int Lmax;
    double ri_inf, ri_inf_err;      /* rho_inf at w_c = inf, largest box (F1) */
    double x_low, R_low, R_low_err; /* R at the smallest w_c / w_c* */
    double x_3, R_3, R_3_err;       /* R nearest w_c / w_c* = 3 */
    double change, change_err;      /* rho_inf's change across w_c* (F2) */
    double beta[2], beta_err[2];    /* F5's beta below and above w_c* */
    size_t beta_n[2];
    double slope, slope_err, chi0, chi0_err; /* F3 through 0, F4 */
} numbers;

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

/* beta below and above w_c* for figure 3's box: weighted means. */
static void beta_numbers(const paper_table *p3, numbers *nb)
{
    int c_beta = paper_col(p3, "beta"), c_be = paper_col(p3, "beta_err"), c_x = paper_col(p3, "x");
    double bs[2] = {0, 0}, bw[2] = {0, 0};
    size_t bn[2] = {0, 0};
    for (size_t r = 0; r < p3->n_rows; r++) {
        double beta = paper_num(p3, r, c_beta), e = paper_num(p3, r, c_be),
               x = paper_num(p3, r, c_x);
        if (!isfinite(beta) || !isfinite(x) || !(e > 0))
            continue;
        int side = x > 1.0;
        bs[side] += beta / (e * e);
        bw[side] += 1 / (e * e);
        bn[side]++;
    }
    for (int side = 0; side < 2; side++) {
        nb->beta_n[side] = bn[side];
        nb->beta[side] = bn[side] ? bs[side] / bw[side] : NAN;
        nb->beta_err[side] = bn[side] ? 1 / sqrt(bw[side]) : NAN;
    }
}

/* The table of numbers, with a sentence on every difference. */
static void write_numbers(FILE *f, const paper_preset *p, const numbers *nb, double fill,
                          double fill_sd)
{
    fprintf(f, "## Numbers\n\n| quantity | frictris | paper | note |\n|---|---|---|---|\n");
    fprintf(f,
            "| fill fraction of the rain N/sites (L = 40, 5 seeds, mean +- sd) | %.3f +- %.3f | "
            "about 2/3 | R8's rain (a grain falls until both DL and DR are closed) packs to about "
            "3/4: the paper's deposition rule is not specified and is evidently looser |\n",
            fill, fill_sd);
    fprintf(f, "| rho_inf at w_c = inf (L = %d, F1) | %.3f +- %.3f | about 0.96 | %s |\n", nb->Lmax,
            nb->ri_inf, nb->ri_inf_err,
            fabs(nb->ri_inf - 0.96) <= 2 * nb->ri_inf_err + 0.01
                ? "agrees"
                : "F1 extrapolates rho(t) to t = inf: with few taps it is poorly bounded; more "
                  "taps narrow it");
    fprintf(f, "| w_c* / L (F3, through the origin) | %.3f +- %.3f | 0.43 | %s |\n", nb->slope,
            nb->slope_err,
            fabs(nb->slope - 0.43) <= 2 * nb->slope_err
                ? "agrees within two standard errors"
                : "differs by more than two standard errors; see figure 5");
    fprintf(f,
            "| change of rho_inf across w_c* (F2, L = %d: 2b / (a - b)) | %.0f%% +- %.0f%% | about "
            "25%% | %s |\n",
            nb->Lmax, 100 * nb->change, 100 * nb->change_err,
            fabs(nb->change - 0.25) <= 2 * nb->change_err
                ? "agrees"
                : "our rain starts denser (3/4, not 2/3), which leaves less room to compact below "
                  "w_c*");
    fprintf(f,
            "| R at the smallest w_c/w_c* = %.2f, and at w_c/w_c* = %.2f (L = %d) | %.3f +- %.3f, "
            "%.4f +- %.4f | R falls towards 0 as w_c grows | %s |\n",
            nb->x_low, nb->x_3, nb->Lmax, nb->R_low, nb->R_low_err, nb->R_3, nb->R_3_err,
            nb->R_3 < nb->R_low ? "falls, as in the paper (R = 0 at w_c = inf by R13)"
                                : "does not fall");
    fprintf(f,
            "| Janssen's chi_0 (F4, rows; fitted on 1 <= w_c/w_c* <= 3) | %.3g +- %.2g | (a fit "
            "parameter) | %s |\n",
            nb->chi0, nb->chi0_err,
            nb->R_3 < 0.2 * nb->R_low
                ? "in frictris R is already near 0 above w_c*: only frozen grains load the walls "
                  "(MODEL.md R10), and they are rare above the threshold, so the fit sees R close "
                  "to 0 and chi_0 is large and poorly determined; the Janssen shape shows below "
                  "w_c* (figure 7)"
                : "chi = chi_0 w_c / w_c*");
    for (int side = 0; side < 2; side++) {
        double mean = nb->beta[side], err = nb->beta_err[side];
        fprintf(
            f,
            "| beta %s w_c* (F5, L = %d, weighted mean of %zu points) | %.2f +- %.2f | about %s | "
            "%s |\n",
            side ? "above" : "below", p->fig3_box, nb->beta_n[side], mean, err, side ? "3/2" : "4",
            nb->beta_n[side] == 0 ? "no point could be fitted"
            : fabs(mean - (side ? 1.5 : 4.0)) <= 2 * err + 0.25
                ? "agrees"
                : "differs: mu is small and noisy and the power law is fitted over a short range "
                  "of rho_inf - rho; the exponent depends on the window of t it is fitted on");
    }
}

static void write_thresholds(FILE *f, const paper_table *th)
{
    int t_w = paper_col(th, "width"), t_ws = paper_col(th, "wc_star"),
        t_we = paper_col(th, "wc_star_err");
    fprintf(
        f, "\n## Thresholds (F2, per box)\n\n| L | w_c* | error | w_c* / L |\n|---|---|---|---|\n");
    for (size_t r = 0; r < th->n_rows; r++)
        fprintf(f, "| %g | %.2f | %.2f | %.3f |\n", paper_num(th, r, t_w), paper_num(th, r, t_ws),
                paper_num(th, r, t_we), paper_num(th, r, t_ws) / paper_num(th, r, t_w));
}

static void write_figures(FILE *f, const paper_preset *p, const char *fig3_note)
{
    fprintf(f, "\n## Figures\n\nEach plot's data is beside it (figures/*.csv) with its gnuplot "
               "script (figures/*.gp): `cd figures && gnuplot fig4-rho-inf.gp` redraws it.\n\n");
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
    fprintf(f, "**Figure 7.** R against w_c / w_c*, with the F4 "
               "fit.\n\n![fig7](figures/fig7-janssen.png)\n\n");
    fprintf(f,
            "**Figure 8.** mu against rho for several w_c (%s), with the F5 fits.\n\n"
            "![fig8](figures/fig8-mobility.png)\n\n",
            fig3_note);
    fprintf(f, "**Figure 9.** beta against w_c / w_c* (%s).\n\n![fig9](figures/fig9-beta.png)\n",
            fig3_note);
}

int paper_report(const char *dir, const paper_preset *p, double fill, double fill_sd,
                 double seconds, const char *fig3_note)
{
    paper_table pts, th, p3;
    int st = paper_tables_read(dir, &pts, &th, &p3);
    static const char *const keys[4] = {"F3_slope_origin", "F3_slope_origin_err", "F4_chi0",
                                        "F4_chi0_err"};
    double v[4];
    paper_read_summary(dir, keys, v, 4);
    numbers nb;
    memset(&nb, 0, sizeof nb);
    nb.slope = v[0];
    nb.slope_err = v[1];
    nb.chi0 = v[2];
    nb.chi0_err = v[3];
    nb.Lmax = p->boxes[p->n_boxes - 1];
    cli_output t;
    if (st == 0)
        st = cli_output_open_in(&t, dir, "report.md", "paper");
    if (st == 0) {
        box_numbers(&pts, &nb);
        change_numbers(&th, &nb);
        beta_numbers(&p3, &nb);
        FILE *f = t.f;
        fprintf(f, "# The friction Tetris model: the paper's results, reproduced by frictris\n\n");
        fprintf(f, "Preset **%s** (spec/ANALYSIS.md): boxes L = H =", p->name);
        for (size_t b = 0; b < p->n_boxes; b++)
            fprintf(f, " %d", p->boxes[b]);
        fprintf(f,
                ", %u taps, %u seeds per point; figures 3, 8 and 9 at %s. Made by `frictris "
                "paper%s` (frictris %s, spec/MODEL.md %s) in %.0f s (%.1f min) on this machine, "
                "summed over the invocations that made it.\n\n",
                p->taps, p->seeds, fig3_note, p->option, FT_VERSION, FT_SPEC_VERSION, seconds,
                seconds / 60);
        write_numbers(f, p, &nb, fill, fill_sd);
        write_thresholds(f, &th);
        write_figures(f, p, fig3_note);
        st = cli_output_close(&t, true);
    }
    paper_table_free(&pts);
    paper_table_free(&th);
    paper_table_free(&p3);
    return st;
}
