/* paper_figures.c - the figures of frictris paper: pictures of
 * configurations (figures 1, 2), and for figures 3-9 the plots' data as CSV
 * beside their gnuplot scripts (the templates of paper/, filled in), so
 * that users can replot; gnuplot draws them. */
#include "gnuplot.h"
#include "paper.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ------------------------------------------------------------ pictures */

static int figure2_panels(const char *fig, const paper_preset *p);

static int render_to(const char *dir, const char *name, const ft_config *cfg, ft_render_view view,
                     double w_c)
{
    cli_output o;
    int st = cli_output_open_in(&o, dir, name, "paper");
    if (st != 0)
        return st;
    ft_render_options opt;
    ft_render_options_init(&opt);
    opt.view = view;
    opt.cell = 6;
    opt.w_c = w_c;
    ft_error err = ft_render_png(cfg, &opt, o.f);
    if (err != FT_OK)
        cli_say("%s/%s: error: %s", dir, name, ft_error_message(err));
    return cli_output_close(&o, err == FT_OK) | (err != FT_OK ? EXIT_RUNTIME : 0);
}

/* Mean and sd of v[0..5). */
static void mean_sd5(const double *v, double *mean, double *sd)
{
    double s = 0, s2 = 0;
    for (int k = 0; k < 5; k++)
        s += v[k];
    *mean = s / 5;
    for (int k = 0; k < 5; k++)
        s2 += (v[k] - *mean) * (v[k] - *mean);
    *sd = sqrt(s2 / 4);
}

int paper_fill_of(int first_reject, paper_fill *out)
{
    ft_params p;
    ft_params_init(&p);
    p.taps = 0;
    p.rain_stop = first_reject ? FT_RAIN_FIRST_REJECT : FT_RAIN_FULL;
    double fill[5], rho0[5];
    for (uint32_t seed = 1; seed <= 5; seed++) {
        p.seed = seed;
        ft_sim *sim = NULL;
        if (ft_sim_new(&p, NULL, NULL, &sim) != FT_OK)
            return EXIT_RUNTIME;
        const ft_config *cfg = ft_sim_config(sim);
        fill[seed - 1] = (double)ft_config_grain_count(cfg) / (double)ft_config_site_count(cfg);
        rho0[seed - 1] = ft_config_bottom_density(cfg);
        ft_sim_free(sim);
    }
    mean_sd5(fill, &out->fill, &out->fill_sd);
    mean_sd5(rho0, &out->rho0, &out->rho0_sd);
    return 0;
}

int paper_figure1(const char *fig)
{
    /* the initial rain of L = 40, seed 1; its frozen grains for w_c = 12 */
    ft_params p;
    ft_params_init(&p);
    p.taps = 0;
    ft_sim *sim = NULL;
    if (ft_sim_new(&p, NULL, NULL, &sim) != FT_OK)
        return EXIT_RUNTIME;
    const ft_config *cfg = ft_sim_config(sim);
    int st = render_to(fig, "fig1-rain-grains.png", cfg, FT_VIEW_GRAINS, 12.0);
    if (st == 0)
        st = render_to(fig, "fig1-rain-frozen-wc12.png", cfg, FT_VIEW_FROZEN, 12.0);
    cli_output t;
    if (st == 0 && (st = cli_output_open_in(&t, fig, "fig1-rain.map", "paper")) == 0) {
        (void)ft_map_write(cfg, t.f);
        st = cli_output_close(&t, true);
    }
    ft_sim_free(sim);
    return st;
}

int paper_figure2(const char *dir, const char *fig, const paper_preset *p)
{
    int st = 0;
    for (size_t k = 0; k < 6 && st == 0; k++) {
        char path[PATH_MAX + 128], png[64];
        int wc = PAPER_FIG2_WC[k];
        snprintf(path, sizeof path,
                 "%s/runs/fig2/runs/width=%d_height=%d_w_c=%d_taps=%u_seed=1.map", dir, p->fig2_box,
                 p->fig2_box, wc, p->fig2_taps);
        ft_config *cfg = NULL;
        st = cli_load_map(path, NULL, &cfg);
        if (st != 0)
            break;
        snprintf(png, sizeof png, "fig2-wc%d.png", wc);
        st = render_to(fig, png, cfg, FT_VIEW_GRAINS, wc);
        snprintf(png, sizeof png, "fig2-wc%d-frozen.png", wc);
        if (st == 0)
            st = render_to(fig, png, cfg, FT_VIEW_FROZEN, wc);
        ft_config_free(cfg);
    }
    return st == 0 ? figure2_panels(fig, p) : st;
}

/* ------------------------------------------------------------ scripts */

/* A value of a template's @NAME@. */
typedef struct var {
    const char *name, *value;
} var;

/* Writes fig/name: the head, then body with every @NAME@ of vars replaced
 * by its value. */
static int write_script(const char *fig, const char *name, const char *body, const var *vars,
                        size_t n)
{
    cli_output o;
    int st = cli_output_open_in(&o, fig, name, "paper");
    if (st != 0)
        return st;
    fputs(paper_gp_head, o.f);
    for (const char *p = body; *p;) {
        const char *at = strchr(p, '@'), *end = at ? strchr(at + 1, '@') : NULL;
        size_t k = n;
        for (size_t j = 0; end != NULL && j < n; j++)
            if (strlen(vars[j].name) == (size_t)(end - at - 1) &&
                strncmp(at + 1, vars[j].name, (size_t)(end - at - 1)) == 0)
                k = j;
        if (k == n) { /* no variable here: the text as it is */
            size_t len = at ? (size_t)(at - p) + 1 : strlen(p);
            fwrite(p, 1, len, o.f);
            p += len;
            continue;
        }
        fwrite(p, 1, (size_t)(at - p), o.f);
        fputs(vars[k].value, o.f);
        p = end + 1;
    }
    return cli_output_close(&o, true);
}

/* A growing string for the plot lines. */
typedef struct text {
    char *s;
    size_t len;
    FILE *f;
} text;

static int text_open(text *t)
{
    t->s = NULL;
    t->len = 0;
    t->f = open_memstream(&t->s, &t->len);
    return t->f != NULL ? 0 : EXIT_RUNTIME;
}

/* Closes t's stream: t->s is the text (free it). */
static const char *text_close(text *t)
{
    fclose(t->f);
    return t->s != NULL ? t->s : "";
}

/* Figure 2's pictures side by side, each with its w_c (gnuplot reads the
 * PNGs): fig2-panels.gp. */
static int figure2_panels(const char *fig, const paper_preset *p)
{
    int st = 0;
    text panels;
    if (text_open(&panels) != 0)
        st = EXIT_RUNTIME;
    if (st != 0)
        return st;
    for (int row = 0; row < 2; row++)
        for (size_t k = 0; k < 6; k++)
            fprintf(panels.f,
                    "set title '%sw_c = %d'\nplot 'fig2-wc%d%s.png' binary filetype=png "
                    "with rgbimage\n",
                    row ? "frozen, " : "", PAPER_FIG2_WC[k], PAPER_FIG2_WC[k],
                    row ? "-frozen" : "");
    char taps[16], box[16];
    snprintf(taps, sizeof taps, "%u", p->fig2_taps);
    snprintf(box, sizeof box, "%d", p->fig2_box);
    var vars[3] = {{"TAPS", taps}, {"BOX", box}, {"PANELS", text_close(&panels)}};
    st = write_script(fig, "fig2-panels.gp", paper_gp_fig2_panels, vars, 3);
    free(panels.s);
    return st;
}

/* One plot line per point of p3 (data: PREFIX-data-R.csv): its points with
 * error bars (columns `points`) and its fitted curve (columns `curve`). */
static void plot_points(FILE *gp, const paper_table *p3, const char *prefix, const char *points,
                        const char *curve)
{
    int c_wc = paper_col(p3, "w_c");
    for (size_t r = 0; r < p3->n_rows; r++)
        fprintf(gp,
                "%s'%s-data-%zu.csv' using %s with yerrorbars pt 7 ps 0.6 lc %zu title 'w_c = %s', "
                "'%s-data-%zu.csv' using %s with lines lc %zu notitle",
                r ? ", \\\n     " : "", prefix, r, points, r + 1, paper_str(p3, r, c_wc), prefix, r,
                curve, r + 1);
}

/* Copies every point's analysis table SUB/NAME.csv into PREFIX-data-R.csv. */
static int copy_point_tables(const char *dir, const char *fig, const paper_table *p3,
                             const char *sub, const char *prefix)
{
    int st = 0, c_name = paper_col(p3, "point");
    for (size_t r = 0; r < p3->n_rows && st == 0; r++) {
        char src[2 * PATH_MAX], dst[64];
        snprintf(src, sizeof src, "%s/analysis-fig3/%s/%s.csv", dir, sub, paper_str(p3, r, c_name));
        snprintf(dst, sizeof dst, "%s-data-%zu.csv", prefix, r);
        char *content = NULL;
        size_t len = 0;
        st = cli_read_file(src, (size_t)64 << 20, NULL, &content, &len);
        cli_output t;
        if (st == 0 && (st = cli_output_open_in(&t, fig, dst, "paper")) == 0) {
            fwrite(content, 1, len, t.f);
            st = cli_output_close(&t, true);
        }
        free(content);
    }
    return st;
}

/* Figure 3's lines: every point's windows with their errors, F1 (solid),
 * F8 (dashed) and A5's rho_inf over the last half of the taps (a bar). */
static void plot_fig3(FILE *gp, const paper_table *p3)
{
    int c_wc = paper_col(p3, "w_c"), c_ri = paper_col(p3, "rho_inf"), c_T = paper_col(p3, "n_taps");
    for (size_t r = 0; r < p3->n_rows; r++) {
        fprintf(gp,
                "%s'fig3-data-%zu.csv' using ($1+1):2:3 with yerrorbars pt 7 ps 0.6 lc %zu title "
                "'w_c = %s', 'fig3-data-%zu.csv' using ($1+1):4 with lines lc %zu notitle, "
                "'fig3-data-%zu.csv' using ($1+1):5 with lines dt 2 lc %zu notitle",
                r ? ", \\\n     " : "", r, r + 1, paper_str(p3, r, c_wc), r, r + 1, r, r + 1);
        double ri = paper_num(p3, r, c_ri), T = paper_num(p3, r, c_T);
        if (isfinite(ri) && T > 0)
            fprintf(gp, ", \\\n     [%g:%g] %.6g with lines lw 3 lc %zu notitle", T / 2 + 1, T + 1,
                    ri, r + 1);
    }
}

/* Figures 3 and 8: rho(t) with F1, mu(rho) with F5, for figure 3's box;
 * each point's table copied beside its script. */
static int figure_points(const char *dir, const char *fig, const paper_table *p3, int box,
                         const char *file, const char *body, const char *prefix, const char *sub,
                         const char *points, const char *curve)
{
    text plot;
    if (text_open(&plot) != 0)
        return EXIT_RUNTIME;
    if (strcmp(prefix, "fig3") == 0)
        plot_fig3(plot.f, p3);
    else
        plot_points(plot.f, p3, prefix, points, curve);
    char b[16];
    snprintf(b, sizeof b, "%d", box);
    var vars[2] = {{"BOX", b}, {"PLOT", text_close(&plot)}};
    int st = write_script(fig, file, body, vars, 2);
    free(plot.s);
    return st == 0 ? copy_point_tables(dir, fig, p3, sub, prefix) : st;
}

/* One plot line per box: fmt is printed with the arguments (L, colour, L,
 * L, colour) of each box, and takes the first ones it needs. */
static int per_box(const paper_preset *p, const char *fmt, char **out)
{
    text t;
    if (text_open(&t) != 0)
        return EXIT_RUNTIME;
    for (size_t b = 0; b < p->n_boxes; b++) {
        fputs(b ? ", \\\n     " : "", t.f);
        fprintf(t.f, fmt, p->boxes[b], b + 1, p->boxes[b], p->boxes[b], b + 1);
    }
    text_close(&t);
    *out = t.s;
    return t.s != NULL ? 0 : EXIT_RUNTIME;
}

/* ------------------------------------------------------------ plot data */

/* A column of a plot's data file: its name there, the table column it
 * copies, and its format ("%s": the table's text as it stands). */
typedef struct data_col {
    const char *name, *from, *fmt;
} data_col;

/* Writes fig/name: the names of cols[0 .. n) (n <= 8) as its header, then
 * a line for every row of tab where the table columns `need` (NULL-ended,
 * at most 8) are finite numbers. */
static int data_table(const char *fig, const char *name, const paper_table *tab,
                      const data_col *cols, size_t n, const char *const *need)
{
    enum { MAX = 8 };
    int col[MAX], want[MAX]; /* the table's columns, looked up once */
    size_t n_want = 0;
    for (size_t k = 0; k < n && k < MAX; k++)
        col[k] = paper_col(tab, cols[k].from);
    for (const char *const *c = need; *c != NULL && n_want < MAX; c++)
        want[n_want++] = paper_col(tab, *c);
    cli_output t;
    int st = cli_output_open_in(&t, fig, name, "paper");
    if (st != 0)
        return st;
    for (size_t k = 0; k < n && k < MAX; k++)
        fprintf(t.f, "%s%s", k ? "," : "", cols[k].name);
    fputc('\n', t.f);
    for (size_t r = 0; r < tab->n_rows; r++) {
        bool keep = true;
        for (size_t w = 0; w < n_want; w++)
            keep &= isfinite(paper_num(tab, r, want[w])) != 0;
        if (!keep)
            continue;
        for (size_t k = 0; k < n && k < MAX; k++) {
            fputs(k ? "," : "", t.f);
            if (strcmp(cols[k].fmt, "%s") == 0)
                fputs(paper_str(tab, r, col[k]), t.f);
            else
                fprintf(t.f, cols[k].fmt, paper_num(tab, r, col[k]));
        }
        fputc('\n', t.f);
    }
    return cli_output_close(&t, true);
}

/* The least and the largest finite w_c of box L's points (not duplicates). */
static void wc_range(const paper_table *pts, double L, double *lo, double *hi)
{
    int c_w = paper_col(pts, "width"), c_wc = paper_col(pts, "w_c"),
        c_d = paper_col(pts, "duplicate");
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t r = 0; r < pts->n_rows; r++) {
        double w = paper_num(pts, r, c_wc);
        if (paper_num(pts, r, c_w) == L && isfinite(w) && paper_num(pts, r, c_d) != 1) {
            *lo = fmin(*lo, w);
            *hi = fmax(*hi, w);
        }
    }
}

/* Figures 4 and 6: rho_inf against w_c per L with F2, and against
 * w_c / w_c*; their data fig4-data.csv and the F2 curves fig4-fit.csv. */
static int figure4(const char *fig, const paper_preset *p, const paper_table *pts,
                   const paper_table *th)
{
    static const data_col cols[6] = {{"L", "width", "%g"},
                                     {"w_c", "w_c", "%g"},
                                     {"rho_inf", "rho_inf", "%.10g"},
                                     {"rho_inf_err", "rho_inf_err", "%.4g"},
                                     {"x", "x", "%.6g"},
                                     {"duplicate", "duplicate", "%g"}};
    static const char *const need[3] = {"w_c", "rho_inf", NULL};
    cli_output t;
    int st = data_table(fig, "fig4-data.csv", pts, cols, 6, need);
    if (st != 0 || (st = cli_output_open_in(&t, fig, "fig4-fit.csv", "paper")) != 0)
        return st;
    int t_w = paper_col(th, "width"), t_a = paper_col(th, "a"), t_b = paper_col(th, "b"),
        t_ws = paper_col(th, "wc_star"), t_s = paper_col(th, "s");
    fputs("L,w_c,F2,x\n", t.f);
    for (size_t r = 0; r < th->n_rows; r++) {
        double f2[4] = {paper_num(th, r, t_a), paper_num(th, r, t_b), paper_num(th, r, t_ws),
                        paper_num(th, r, t_s)}; /* a, b, w_c*, s */
        double lo, hi; /* over the box's finite w_c only: no curve beyond the data */
        wc_range(pts, paper_num(th, r, t_w), &lo, &hi);
        if (!isfinite(f2[2]) || !(lo < hi))
            continue;
        for (int k = 0; k <= 60; k++) {
            double w = lo * pow(hi / lo, k / 60.0);
            fprintf(t.f, "%g,%.6g,%.8g,%.6g\n", paper_num(th, r, t_w), w, ft_fit_tanh_at(f2, w),
                    w / f2[2]);
        }
        fputs("\n\n", t.f);
    }
    if ((st = cli_output_close(&t, true)) != 0)
        return st;
    char *plot4 = NULL, *plot6 = NULL;
    st = per_box(p,
                 "'fig4-data.csv' using ($1==%d&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc %zu "
                 "title 'L = %d', 'fig4-fit.csv' using ($1==%d?$2:1/0):3 with lines lc %zu notitle",
                 &plot4);
    if (st == 0)
        st = per_box(p,
                     "'fig4-data.csv' using ($1==%d&&$6==0?$5:1/0):3:4 with yerrorbars pt 7 lc %zu "
                     "title 'L = %d', 'fig4-fit.csv' using ($1==%d?$4:1/0):3 with lines lc %zu "
                     "notitle",
                     &plot6);
    var v4[1] = {{"PLOT", plot4}}, v6[1] = {{"PLOT", plot6}};
    if (st == 0)
        st = write_script(fig, "fig4-rho-inf.gp", paper_gp_fig4_rho_inf, v4, 1);
    if (st == 0)
        st = write_script(fig, "fig6-collapse.gp", paper_gp_fig6_collapse, v6, 1);
    free(plot4);
    free(plot6);
    return st;
}

/* Figure 5: w_c* against L with F3 (a fit that could not be made is left
 * out of the plot). */
static int figure5(const char *dir, const char *fig, const paper_table *th)
{
    static const char *const keys[3] = {"F3_slope_origin", "F3_intercept", "F3_slope"};
    double v[3];
    paper_read_summary(dir, keys, v, 3);
    double slope = v[0], c0 = v[1], c1 = v[2];
    int t_w = paper_col(th, "width"), t_ws = paper_col(th, "wc_star"),
        t_we = paper_col(th, "wc_star_err");
    cli_output t;
    int st = cli_output_open_in(&t, fig, "fig5-data.csv", "paper");
    if (st != 0)
        return st;
    fputs("L,wc_star,wc_star_err,F3_origin,F3_intercept\n", t.f);
    for (size_t r = 0; r < th->n_rows; r++)
        if (isfinite(paper_num(th, r, t_ws))) {
            double L = paper_num(th, r, t_w);
            fprintf(t.f, "%g,%.6g,%.4g,%.6g,%.6g\n", L, paper_num(th, r, t_ws),
                    paper_num(th, r, t_we), slope * L, c0 + c1 * L);
        }
    if ((st = cli_output_close(&t, true)) != 0)
        return st;
    char fits[256] = "";
    if (isfinite(slope))
        snprintf(fits, sizeof fits, ", %.6g * x with lines title 'slope %.3f (through 0)'", slope,
                 slope);
    if (isfinite(c0) && isfinite(c1)) {
        size_t used = strlen(fits);
        snprintf(fits + used, sizeof fits - used,
                 ", %.6g + %.6g * x with lines dt 2 title 'with intercept'", c0, c1);
    }
    double lmax = 0;
    for (size_t r = 0; r < th->n_rows; r++)
        lmax = fmax(lmax, paper_num(th, r, t_w));
    char lm[32];
    snprintf(lm, sizeof lm, "%g", 1.1 * lmax + 1); /* the largest box inside the frame */
    var vars[2] = {{"FITS", fits}, {"LMAX", lm}};
    return write_script(fig, "fig5-wcstar.gp", paper_gp_fig5_wcstar, vars, 2);
}

/* The mean of column `col` over the rows of tab whose width is L. */
static double box_mean(const paper_table *tab, int L, const char *col)
{
    int c_w = paper_col(tab, "width"), c = paper_col(tab, col);
    double s = 0;
    size_t n = 0;
    for (size_t r = 0; r < tab->n_rows; r++)
        if (paper_num(tab, r, c_w) == L && isfinite(paper_num(tab, r, c))) {
            s += paper_num(tab, r, c);
            n++;
        }
    return n ? s / (double)n : NAN;
}

/* Figure 7: R against w_c / w_c* (log x, linear R: R = 0 shows; not the
 * duplicates) for every box, with
 * Janssen's law for chi_0 = 1 and for F4's chi_0, and F7's small-R line,
 * each at the box's mean pile height h (analysis/walls.csv). */
int paper_figure7(const char *dir, const char *fig, const paper_preset *p)
{
    static const char *const keys[2] = {"F4_chi0_rows", "F7_chi0"};
    double chi0[2];
    paper_read_summary(dir, keys, chi0, 2);
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/analysis/walls.csv", dir);
    paper_table w;
    int st = paper_table_read(path, &w);
    static const data_col cols[6] = {{"L", "width", "%g"},    {"x", "x", "%.6g"},
                                     {"R", "R_late", "%.6g"}, {"R_err", "R_late_err", "%.4g"},
                                     {"h", "h", "%.6g"},      {"duplicate", "duplicate", "%g"}};
    static const char *const need[3] = {"x", "R_late", NULL};
    if (st == 0)
        st = data_table(fig, "fig7-data.csv", &w, cols, 6, need);
    text plot;
    if (st == 0 && text_open(&plot) != 0)
        st = EXIT_RUNTIME;
    if (st != 0) {
        paper_table_free(&w);
        return st;
    }
    for (size_t b = 0; b < p->n_boxes; b++)
        fprintf(plot.f,
                "%s'fig7-data.csv' using ($1==%d&&$6==0?$2:1/0):3:4 with yerrorbars pt 7 lc %zu "
                "title 'L = %d'",
                b ? ", \\\n     " : "", p->boxes[b], b + 1, p->boxes[b]);
    for (size_t b = 0; b < p->n_boxes; b++) {
        double h = box_mean(&w, p->boxes[b], "h");
        if (!isfinite(h))
            continue;
        fprintf(plot.f, ", \\\n     J(x, %.6g, 1) with lines dt 3 lc %zu %s", h, b + 1,
                b ? "notitle" : "title 'Janssen, chi_0 = 1'");
        if (isfinite(chi0[0]))
            fprintf(plot.f, ", \\\n     [1:3] J(x, %.6g, %.6g) with lines dt 2 lc %zu %s", h,
                    chi0[0], b + 1, b ? "notitle" : "title 'F4 (fitted chi_0)'");
        if (isfinite(chi0[1]))
            fprintf(plot.f, ", \\\n     [1:*] %.6g / (2 * %.6g * x) with lines dt 4 lc %zu %s", h,
                    chi0[1], b + 1, b ? "notitle" : "title 'F7: h / (2 chi_0 x)'");
    }
    var vars[1] = {{"PLOT", text_close(&plot)}};
    st = write_script(fig, "fig7-janssen.gp", paper_gp_fig7_janssen, vars, 1);
    free(plot.s);
    paper_table_free(&w);
    return st;
}

/* Figure 10: F6's beta (bootstrap median, 16-84%) against w_c / w_c* for
 * every choice, a panel per study box (analysis-mobility/). */
int paper_figure10(const char *dir, const char *fig, const paper_preset *p)
{
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/analysis-mobility/mobility-study.csv", dir);
    paper_table m;
    int st = paper_table_read(path, &m);
    static const data_col cols[6] = {
        {"L", "width", "%g"},           {"x", "x", "%.6g"},
        {"choice", "choice", "%s"},     {"beta", "beta_median", "%.6g"},
        {"beta_lo", "beta_lo", "%.6g"}, {"beta_hi", "beta_hi", "%.6g"}};
    static const char *const need[3] = {"x", "beta_median", NULL};
    if (st == 0)
        st = data_table(fig, "fig10-data.csv", &m, cols, 6, need);
    paper_table_free(&m);
    const ft_mobility_choice *ch;
    size_t nc = ft_mobility_choices(&ch);
    text plot[2] = {{NULL, 0, NULL}, {NULL, 0, NULL}}; /* freed below on every path */
    for (int k = 0; k < 2 && st == 0; k++) {
        if (text_open(&plot[k]) != 0) {
            st = EXIT_RUNTIME;
            break;
        }
        /* each choice a little to the right of the one before, so that the
         * bands do not hide each other */
        for (size_t c = 0; c < nc; c++)
            fprintf(plot[k].f,
                    "%s'fig10-data.csv' using ($1==%d&&strcol(3) eq '%s'?$2*%.4f:1/0):4:5:6 with "
                    "yerrorlines pt %zu lc %zu title '%s'",
                    c ? ", \\\n     " : "", p->study[k], ch[c].name, 1.0 + 0.025 * (double)c, c + 4,
                    c + 1, ch[c].name);
        text_close(&plot[k]);
    }
    if (st == 0) {
        char b1[16], b2[16];
        snprintf(b1, sizeof b1, "%d", p->study[0]);
        snprintf(b2, sizeof b2, "%d", p->study[1]);
        var vars[4] = {{"BOX1", b1}, {"BOX2", b2}, {"PLOT1", plot[0].s}, {"PLOT2", plot[1].s}};
        st = write_script(fig, "fig10-beta-study.gp", paper_gp_fig10_beta_study, vars, 4);
    }
    free(plot[0].s);
    free(plot[1].s);
    return st;
}

/* Figure 9: A3's beta (F6's bootstrap median and 16-84%) against w_c /
 * w_c* for the study's second box, whose w_c* is the box sweep's (the
 * table's numbers, not a fit of figure 3's points). */
static int figure9(const char *dir, const char *fig, const paper_preset *p)
{
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/analysis-mobility/mobility-study.csv", dir);
    paper_table m;
    int st = paper_table_read(path, &m);
    cli_output t;
    if (st == 0 && (st = cli_output_open_in(&t, fig, "fig9-data.csv", "paper")) == 0) {
        fputs("w_c,x,beta,beta_lo,beta_hi\n", t.f);
        for (size_t r = 0; r < m.n_rows; r++) {
            double x = paper_num(&m, r, paper_col(&m, "x")),
                   b = paper_num(&m, r, paper_col(&m, "beta_median"));
            if (paper_num(&m, r, paper_col(&m, "width")) != p->study[1] ||
                strcmp(paper_str(&m, r, paper_col(&m, "choice")), "A3") != 0 || !isfinite(x) ||
                !isfinite(b) || paper_num(&m, r, paper_col(&m, "duplicate")) == 1)
                continue;
            fprintf(t.f, "%s,%.6g,%.6g,%.6g,%.6g\n", paper_str(&m, r, paper_col(&m, "w_c")), x, b,
                    paper_num(&m, r, paper_col(&m, "beta_lo")),
                    paper_num(&m, r, paper_col(&m, "beta_hi")));
        }
        st = cli_output_close(&t, true);
    }
    paper_table_free(&m);
    if (st != 0)
        return st;
    char b[16];
    snprintf(b, sizeof b, "%d", p->study[1]);
    var vars[1] = {{"BOX", b}};
    return write_script(fig, "fig9-beta.gp", paper_gp_fig9_beta, vars, 1);
}

int paper_plots(const char *dir, const char *fig, const paper_preset *p, char *note, size_t size)
{
    paper_table pts, th, p3;
    int st = paper_tables_read(dir, &pts, &th, &p3);
    snprintf(note, size, "L = %d", p->fig3_box);
    if (st == 0)
        st = figure_points(dir, fig, &p3, p->fig3_box, "fig3-rho-t.gp", paper_gp_fig3_rho_t, "fig3",
                           "windows", "($1+1):2:3", "($1+1):4");
    if (st == 0)
        st = figure4(fig, p, &pts, &th);
    if (st == 0)
        st = figure5(dir, fig, &th);
    if (st == 0)
        st = figure_points(dir, fig, &p3, p->fig3_box, "fig8-mobility.gp", paper_gp_fig8_mobility,
                           "fig8", "mobility", "1:2:3", "1:4");
    if (st == 0)
        st = figure9(dir, fig, p);
    paper_table_free(&pts);
    paper_table_free(&th);
    paper_table_free(&p3);
    return st;
}

int paper_find_gnuplot(char *file, size_t size)
{
    if (cli_find_program("gnuplot", file, size))
        return 0;
    cli_say("error: gnuplot not found on PATH: paper draws its figures with it (install Debian's "
            "gnuplot-nox)");
    return EXIT_RUNTIME;
}

int paper_gnuplot(const char *fig, const char *gnuplot)
{
    static const char *const scripts[] = {
        "fig2-panels.gp",   "fig3-rho-t.gp",    "fig4-rho-inf.gp",
        "fig5-wcstar.gp",   "fig6-collapse.gp", "fig7-janssen.gp",
        "fig8-mobility.gp", "fig9-beta.gp",     "fig10-beta-study.gp"};
    char log[PATH_MAX + 32];
    snprintf(log, sizeof log, "%s/gnuplot.log", fig);
    (void)unlink(log); /* this run's messages only */
    for (size_t k = 0; k < sizeof scripts / sizeof scripts[0]; k++)
        if (cli_gnuplot(gnuplot, fig, scripts[k], "gnuplot.log") != 0) {
            cli_say("%s/%s: error: gnuplot failed (see %s/gnuplot.log)", fig, scripts[k], fig);
            return EXIT_RUNTIME;
        }
    return 0;
}
