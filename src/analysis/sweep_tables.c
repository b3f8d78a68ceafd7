/* sweep_tables.c - the tables of `frictris fit --sweep` (spec/ANALYSIS.md,
 * "`frictris fit`"): points.csv, thresholds.csv, summary.txt, laws.csv,
 * walls.csv, walls_at_threshold.csv, windows/ and mobility/, and the
 * printed fit lines.  Numbers with "%.17g"; a value not measured is an
 * empty field, never "nan". */
#include "sweep_internal.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* ",value" with "%.17g", or "," for NaN. */
static void num_or_empty(FILE *f, double v)
{
    if (isnan(v))
        fputc(',', f);
    else
        ft_fprintf(f, ",%.17g", v);
}

/* A fit's parameter j as ",value,error", or ",," when it was not fitted. */
static void value_or_empty(FILE *f, const ft_fit_result *r, size_t j)
{
    if (r->converged && j < r->p)
        ft_fprintf(f, ",%.17g,%.17g", r->value[j], r->error[j]);
    else
        fputs(",,", f);
}

/* A message as a CSV field without commas. */
static void note(FILE *f, const char *message)
{
    for (const char *m = message; *m; m++)
        fputc(*m == ',' ? ';' : *m == '\n' ? ' ' : *m, f);
}

/* A6's summary: ",median,lo,hi,n" (empty without a bootstrap). */
static void boot_fields(FILE *f, const ft_sweep_analysis *a, const ft_bootstrap_summary *q)
{
    if (!a->boot) {
        fputs(",,,,", f);
        return;
    }
    num_or_empty(f, q->median);
    num_or_empty(f, q->lo);
    num_or_empty(f, q->hi);
    fprintf(f, ",%zu", q->fitted);
}

static double birge(const ft_fit_result *r)
{
    return r->converged && r->chi2_dof > 1.0 ? sqrt(r->chi2_dof) : 1.0;
}

/* ------------------------------------------------------------ printed */

void ft_sweep_analysis_print_boxes(const ft_sweep_analysis *a, FILE *out)
{
    if (out == NULL || a == NULL)
        return;
    for (size_t b = 0; b < a->n_boxes; b++) {
        char label[96];
        const sweep_box *bx = &a->boxes[b];
        if (isfinite(bx->height) && bx->height != bx->width)
            ft_snprintf(label, sizeof label, "F2 W = %g, H = %g", bx->width, bx->height);
        else
            ft_snprintf(label, sizeof label, "F2 L = %g", bx->width);
        ft_fit_print(&a->st.box[b].f2, label, out);
    }
}

/* "LABEL: value +- reported (fit error E, chi2/dof C; bootstrap ...)". */
static void print_reported(FILE *out, const ft_sweep_analysis *a, const char *label,
                           const ft_fit_result *r, size_t j, size_t q)
{
    if (!r->converged)
        return;
    double e = ft_sweep_reported_err(a->boot ? &a->q[q] : NULL, r->error[j] * birge(r));
    ft_fprintf(out, "%s: %.6g +- %.2g (fit error %.2g, chi2/dof %.3g", label, r->value[j], e,
               r->error[j], r->chi2_dof);
    if (a->boot)
        ft_fprintf(out, "; bootstrap 16-84%%: %.4g .. %.4g of %zu", a->q[q].lo, a->q[q].hi,
                   a->q[q].fitted);
    fputs(")\n", out);
}

void ft_sweep_analysis_print_summary(const ft_sweep_analysis *a, FILE *out)
{
    if (a == NULL || out == NULL)
        return;
    if (a->f3_origin.n >= 2)
        ft_fit_print(&a->f3_origin, "F3 w_c* = slope L", out);
    if (a->f3_line.n >= 3)
        ft_fit_print(&a->f3_line, "F3 w_c* = intercept + slope L", out);
    print_reported(out, a, "F3 slope (reported)", &a->f3_origin, 0, Q_AT(a, Q_F3_ORIGIN));
    static const char *const unit[3] = {"rows", "H", "W"};
    for (size_t u = 0; u < 3; u++)
        if (a->st.f4_points >= 3) {
            char label[64];
            snprintf(label, sizeof label, "F4 Janssen, chi_0 in %s", unit[u]);
            ft_fit_print(&a->st.f4[u], label, out);
        }
    ft_fit_print(&a->st.f7_slope, "F7 ln R = a + slope ln(w_c/w_c*)", out);
    if (a->st.f7_slope.n >= 3)
        ft_fit_print(&a->st.f7_chi0, "F7 R = h / (2 chi_0 w_c/w_c*)", out);
}

/* ------------------------------------------------------------ tables */

ft_error ft_sweep_analysis_write_thresholds(const ft_sweep_analysis *a, FILE *f)
{
    if (a == NULL || f == NULL)
        return FT_ERR_ARG;
    fputs("width,height,points,a,a_err,b,b_err,wc_star,wc_star_fit_err,s,s_err,chi2_dof,"
          "wc_star_err,wc_star_boot_median,wc_star_boot_lo,wc_star_boot_hi,wc_star_boot_n,"
          "f3_pull,rise,rise_fit_err,rise_err,rise_boot_median,rise_boot_lo,rise_boot_hi,"
          "rise_boot_n,note\n",
          f);
    for (size_t k = 0; k < a->n_boxes; k++) {
        const sweep_box *bx = &a->boxes[k];
        const sweep_box_stats *b = &a->st.box[k];
        for (int side = 0; side < 2; side++) { /* a box the sweep does not list is empty */
            double v = side == 0 ? bx->width : bx->height;
            if (isfinite(v))
                ft_fprintf(f, "%s%.17g", side ? "," : "", v);
            else
                fputs(side ? "," : "", f);
        }
        fprintf(f, ",%zu", b->points);
        for (size_t j = 0; j < 4; j++)
            value_or_empty(f, &b->f2, j);
        num_or_empty(f, b->f2.converged ? b->f2.chi2_dof : NAN);
        num_or_empty(f, ft_sweep_reported_err(a->boot ? &a->q[Q_BOX_WC(k)] : NULL, b->wc_err));
        boot_fields(f, a, a->boot ? &a->q[Q_BOX_WC(k)] : NULL);
        double pull = NAN;
        for (size_t i = 0; i < a->n_f3; i++)
            if (a->f3_in[i] == k && a->f3_origin.converged)
                pull = (b->wc_star - a->f3_origin.value[0] * bx->width) / a->f3_sigma[i];
        num_or_empty(f, pull);
        num_or_empty(f, b->rise);
        num_or_empty(f, b->rise_err);
        num_or_empty(f, ft_sweep_reported_err(a->boot ? &a->q[Q_BOX_RISE(k)] : NULL, b->rise_err));
        boot_fields(f, a, a->boot ? &a->q[Q_BOX_RISE(k)] : NULL);
        fputc(',', f);
        note(f, b->f2.message);
        fputc('\n', f);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* Quantity g's lines of summary.txt: Q, Q_fit_err, Q_chi2_dof, Q_err and
 * the bootstrap's. */
static void summary_quantity(FILE *f, const ft_sweep_analysis *a, const char *key,
                             const ft_fit_result *r, size_t j, size_t g)
{
    if (!r->converged)
        return;
    const ft_bootstrap_summary *q = a->boot ? &a->q[Q_AT(a, g)] : NULL;
    ft_fprintf(f, "%s %.17g\n%s_fit_err %.17g\n%s_chi2_dof %.17g\n%s_err %.17g\n", key, r->value[j],
               key, r->error[j], key, r->chi2_dof, key,
               ft_sweep_reported_err(q, r->error[j] * birge(r)));
    if (q != NULL && q->fitted > 0)
        ft_fprintf(f, "%s_boot_median %.17g\n%s_boot_lo %.17g\n%s_boot_hi %.17g\n", key, q->median,
                   key, q->lo, key, q->hi);
    if (q != NULL)
        fprintf(f, "%s_boot_n %zu\n", key, q->fitted);
}

ft_error ft_sweep_analysis_write_summary(const ft_sweep_analysis *a, FILE *f)
{
    if (a == NULL || f == NULL)
        return FT_ERR_ARG;
    size_t fitted = 0, saturated = 0, unresolved = 0, duplicates = 0;
    for (size_t b = 0; b < a->n_boxes; b++)
        fitted += a->st.box[b].f2.converged ? 1u : 0u;
    for (size_t p = 0; p < a->n_pts; p++) {
        saturated += a->pt[p].pa.saturated ? 1u : 0u;
        unresolved += a->pt[p].pa.rule == FT_RHO_INF_UNRESOLVED ? 1u : 0u;
        duplicates += a->pt[p].duplicate ? 1u : 0u;
    }
    fprintf(f,
            "points %zu\nboxes_with_wc_star %zu\nsaturated %zu\nunresolved %zu\n"
            "duplicates %zu\nbootstrap %zu\n",
            a->n_pts, fitted, saturated, unresolved, duplicates, a->resamples);
    summary_quantity(f, a, "F3_slope_origin", &a->f3_origin, 0, Q_F3_ORIGIN);
    summary_quantity(f, a, "F3_intercept", &a->f3_line, 0, Q_F3_INTERCEPT);
    summary_quantity(f, a, "F3_slope", &a->f3_line, 1, Q_F3_SLOPE);
    static const char *const f4key[3] = {"F4_chi0_rows", "F4_chi0_H", "F4_chi0_W"};
    for (size_t u = 0; u < 3; u++)
        summary_quantity(f, a, f4key[u], &a->st.f4[u], 0, Q_F4_ROWS + u);
    summary_quantity(f, a, "F7_slope", &a->st.f7_slope, 1, Q_F7_SLOPE);
    fprintf(f, "F3_boxes %zu\nF4_points %zu\nF4_floored %zu\nF4_weighted %d\n", a->n_f3,
            a->st.f4_points, a->st.f4_floored, a->st.f4_weighted);
    const ft_fit_result *s7 = &a->st.f7_slope, *c7 = &a->st.f7_chi0;
    if (s7->converged)
        fprintf(f, "F7_points %zu\n", s7->n);
    if (c7->converged)
        ft_fprintf(f, "F7_chi0 %.17g\nF7_chi0_err %.17g\nF7_birge %.17g\n", c7->value[0],
                   c7->error[0], a->st.f7_birge);
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* One row of points.csv. */
static void point_row(const ft_sweep_analysis *a, size_t p, FILE *f)
{
    const sweep_point *pt = &a->pt[p];
    const ft_sweep_index *t = pt->tab;
    char name[1024];
    ft_sweep_name_of(a, t, pt->first_row, name, sizeof name);
    fputs(name, f);
    for (size_t c = 0; c < ft_sweep_index_columns(t); c++)
        if (ft_sweep_is_key(a, t, c)) {
            fputc(',', f);
            (void)ft_csv_write_field(ft_sweep_index_cell(t, pt->first_row, c), f);
        }
    const ft_point_analysis *pa = &pt->pa;
    fprintf(f, ",%zu,%zu", pa->seeds, pa->taps);
    num_or_empty(f, pa->rho_inf);
    num_or_empty(f, pa->rho_inf_err);
    fprintf(f, ",%s,%d", ft_rho_inf_rule_name(pa->rule), pa->saturated);
    num_or_empty(f, pa->drift);
    num_or_empty(f, pa->drift_err);
    fprintf(f, ",%d", pt->duplicate ? 1 : 0);
    for (size_t j = 0; j < 4; j++)
        value_or_empty(f, &pa->f1, j);
    num_or_empty(f, pa->f1.converged ? pa->f1.chi2_dof : NAN);
    const double late[8] = {pa->rho_late, pa->rho_late_err, pa->R_late,  pa->R_late_err,
                            pa->phi_late, pa->phi_late_err, pa->mu_late, pa->mu_late_err};
    for (size_t j = 0; j < 8; j++)
        num_or_empty(f, late[j]);
    for (size_t j = 0; j < 3; j++)
        value_or_empty(f, &pa->f5, j);
    double wc = pt->box == SIZE_MAX ? NAN : a->st.box[pt->box].wc_star;
    num_or_empty(f, wc);
    num_or_empty(f, pt->w_c / wc);
    num_or_empty(f, pt->f2_pull);
    boot_fields(f, a, &pt->boot_rho_inf);
    num_or_empty(f, isfinite(pa->rho_inf)
                        ? ft_sweep_reported_err(a->boot ? &pt->boot_rho_inf : NULL, pa->rho_inf_err)
                        : NAN);
    fputc(',', f);
    note(f, pa->f1.message);
    fputc('\n', f);
}

ft_error ft_sweep_analysis_write_points(const ft_sweep_analysis *a, FILE *f)
{
    if (a == NULL || f == NULL)
        return FT_ERR_ARG;
    const ft_sweep_index *t = a->index[0];
    fputs("point", f);
    for (size_t c = 0; c < ft_sweep_index_columns(t); c++)
        if (ft_sweep_is_key(a, t, c))
            fprintf(f, ",%s", ft_sweep_index_header(t, c));
    fputs(",n_seeds,n_taps,rho_inf,rho_inf_err,rho_inf_rule,saturated,drift,drift_err,duplicate,"
          "f1_rho_inf,f1_rho_inf_err,drho,drho_err,B,B_err,tau,tau_err,f1_chi2_dof,"
          "rho_late,rho_late_err,R_late,R_late_err,phi_late,phi_late_err,mu_late,mu_late_err,"
          "mu_0,mu_0_err,c,c_err,beta,beta_err,wc_star,x,f2_pull,rho_inf_boot_median,"
          "rho_inf_boot_lo,rho_inf_boot_hi,rho_inf_boot_n,rho_inf_reported_err,f1_note\n",
          f);
    for (size_t p = 0; p < a->n_pts; p++)
        point_row(a, p, f);
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* A converged fit whose every parameter's error is below its size. */
static bool determined(const ft_fit_result *r)
{
    bool all = r->converged;
    for (size_t j = 0; j < r->p && all; j++)
        all = r->error[j] < fabs(r->value[j]);
    return all;
}

ft_error ft_sweep_analysis_write_laws(const ft_sweep_analysis *a, FILE *f)
{
    if (a == NULL || f == NULL)
        return FT_ERR_ARG;
    fputs("point,seeds_compared,f8_better,f1_better,neither,median_dAIC,f1_chi2,f8_chi2,"
          "f8_rho_inf,f8_rho_inf_err,f8_b,f8_tau\n",
          f);
    for (size_t p = 0; p < a->n_pts; p++) {
        const sweep_point *pt = &a->pt[p];
        const ft_point_analysis *pa = &pt->pa;
        char name[1024];
        ft_sweep_name_of(a, pt->tab, pt->first_row, name, sizeof name);
        fprintf(f, "%s,%zu,%zu,%zu,%zu", name, pa->laws_compared, pa->f8_better, pa->f1_better,
                pa->laws_neither);
        num_or_empty(f, pa->median_daic);
        /* (a): a law's numbers only where its fit determines every
         * parameter (a step fitted as a limit of either law is no fit) */
        bool d1 = determined(&pa->f1), d8 = determined(&pa->f8);
        num_or_empty(f, d1 ? pa->f1.chi2 : NAN);
        num_or_empty(f, d8 ? pa->f8.chi2 : NAN);
        num_or_empty(f, d8 ? pa->f8.value[0] : NAN);
        num_or_empty(f, d8 ? pa->f8.error[0] : NAN);
        num_or_empty(f, d8 ? pa->f8.value[3] : NAN);
        num_or_empty(f, d8 ? pa->f8.value[2] : NAN);
        fputc('\n', f);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

ft_error ft_sweep_analysis_write_windows(const ft_sweep_analysis *a, size_t p, FILE *f)
{
    if (a == NULL || f == NULL)
        return FT_ERR_ARG;
    const ft_point_analysis *pa = &a->pt[p].pa;
    fputs("t,rho,sigma,f1,f8\n", f);
    for (size_t k = 0; k < pa->windows; k++) {
        double t = pa->window_t[k];
        ft_fprintf(f, "%.17g,%.17g,%.17g", t, pa->window_rho[k], pa->window_sigma[k]);
        num_or_empty(f, pa->f1.converged ? ft_fit_inverse_log_at(pa->f1.value, t) : NAN);
        num_or_empty(f, pa->f8.converged ? ft_fit_stretched_exp_at(pa->f8.value, t) : NAN);
        fputc('\n', f);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

ft_error ft_sweep_analysis_write_mobility(const ft_sweep_analysis *a, size_t p, FILE *f)
{
    if (a == NULL || f == NULL)
        return FT_ERR_ARG;
    const ft_point_analysis *pa = &a->pt[p].pa;
    fputs("rho,mu,sigma,f5\n", f);
    for (size_t k = 0; k < pa->mobility_points; k++) {
        double fit = pa->f5.converged
                         ? ft_fit_mobility_at(pa->f5.value, pa->rho_inf, pa->mobility_rho[k])
                         : NAN;
        ft_fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", pa->mobility_rho[k], pa->mobility_mu[k],
                   pa->mobility_sigma[k], fit);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* walls.csv: every point with its x, R, h and the laws' R there. */
ft_error ft_sweep_analysis_write_walls(const ft_sweep_analysis *a, FILE *f)
{
    if (a == NULL || f == NULL)
        return FT_ERR_ARG;
    fputs("point,width,height,w_c,x,R_late,R_late_err,h,R_janssen_chi0_1,R_F4,R_F7,duplicate\n", f);
    const ft_fit_result *f4 = &a->st.f4[0], *f7 = &a->st.f7_chi0;
    for (size_t p = 0; p < a->n_pts; p++) {
        const sweep_point *pt = &a->pt[p];
        char name[1024];
        ft_sweep_name_of(a, pt->tab, pt->first_row, name, sizeof name);
        double x = ft_sweep_analysis_point_x(a, p);
        double r4 = f4->converged ? ft_fit_janssen_at(f4->value[0] * x, pt->h) : NAN;
        double r7 = f7->converged ? pt->h / (2.0 * f7->value[0] * x) : NAN;
        fputs(name, f);
        const double v[10] = {pt->width,
                              pt->height,
                              pt->w_c,
                              x,
                              pt->pa.R_late,
                              pt->pa.R_late_err,
                              pt->h,
                              ft_fit_janssen_at(x, pt->h),
                              r4,
                              r7};
        for (size_t j = 0; j < 10; j++)
            num_or_empty(f, v[j]);
        fprintf(f, ",%d\n", pt->duplicate ? 1 : 0);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* The points of box b with a finite w_c, not duplicates, just below and
 * just above wc (SIZE_MAX: none). */
static void bracket(const ft_sweep_analysis *a, size_t b, double wc, size_t *below, size_t *above)
{
    *below = *above = SIZE_MAX;
    for (size_t q = 0; q < a->n_pts; q++) {
        const sweep_point *pt = &a->pt[q];
        if (pt->box != b || !isfinite(pt->w_c) || pt->duplicate)
            continue;
        if (pt->w_c <= wc && (*below == SIZE_MAX || pt->w_c > a->pt[*below].w_c))
            *below = q;
        if (pt->w_c >= wc && (*above == SIZE_MAX || pt->w_c < a->pt[*above].w_c))
            *above = q;
    }
}

/* F7's threshold: the least x of box b's points above which (it included)
 * every point has R_late = 0. */
static double x_zero(const ft_sweep_analysis *a, size_t b)
{
    double wc_star = a->st.box[b].wc_star, least = NAN;
    for (size_t p = 0; p < a->n_pts; p++) {
        const sweep_point *pt = &a->pt[p];
        if (pt->box != b || !isfinite(pt->w_c) || pt->duplicate || pt->pa.R_late != 0)
            continue;
        bool all = true;
        for (size_t q = 0; q < a->n_pts && all; q++) {
            const sweep_point *u = &a->pt[q];
            all = u->box != b || !isfinite(u->w_c) || u->duplicate || u->w_c <= pt->w_c ||
                  u->pa.R_late == 0;
        }
        if (all && (isnan(least) || pt->w_c / wc_star < least))
            least = pt->w_c / wc_star;
    }
    return least;
}

/* walls_at_threshold.csv: per box with a w_c*, R (A2) and h interpolated
 * at w_c = w_c* linearly in ln w_c between the box's nearest points,
 * Janssen's R there with chi_0 = 1 (chi = 1 row), and x_zero. */
ft_error ft_sweep_analysis_write_walls_at_threshold(const ft_sweep_analysis *a, FILE *f)
{
    if (a == NULL || f == NULL)
        return FT_ERR_ARG;
    fputs("width,height,wc_star,R,R_err,h,R_janssen_chi0_1,x_zero\n", f);
    for (size_t b = 0; b < a->n_boxes; b++) {
        double wc_star = a->st.box[b].wc_star;
        if (!isfinite(wc_star))
            continue;
        size_t lo, hi;
        bracket(a, b, wc_star, &lo, &hi);
        if (lo == SIZE_MAX || hi == SIZE_MAX)
            continue;
        const sweep_point *u = &a->pt[lo], *v = &a->pt[hi];
        double w = u == v ? 0.0 : log(wc_star / u->w_c) / log(v->w_c / u->w_c);
        double R = (1 - w) * u->pa.R_late + w * v->pa.R_late;
        double Re = (1 - w) * u->pa.R_late_err + w * v->pa.R_late_err;
        double h = (1 - w) * u->h + w * v->h;
        const double row[8] = {a->boxes[b].width,         a->boxes[b].height, wc_star, R, Re, h,
                               ft_fit_janssen_at(1.0, h), x_zero(a, b)};
        if (!isnan(row[0]))
            ft_fprintf(f, "%.17g", row[0]);
        for (size_t j = 1; j < 8; j++)
            num_or_empty(f, row[j]);
        fputc('\n', f);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* mobility-study.csv: one row per point and choice (est[p * n_choices + c]). */
ft_error ft_sweep_analysis_write_mobility_study(const ft_sweep_analysis *a,
                                                const ft_mobility_choice *ch, size_t n_choices,
                                                const ft_mobility_estimate *est, size_t resamples,
                                                FILE *f)
{
    if (a == NULL || ch == NULL || est == NULL || f == NULL)
        return FT_ERR_ARG;
    static const char *const par[4] = {"mu_0", "c", "beta", "rho_inf"};
    fputs("point,width,height,w_c,x,duplicate,choice,points,beta,beta_err", f);
    for (size_t j = 0; j < 4; j++)
        fprintf(f, ",%s_median,%s_lo,%s_hi", par[j], par[j], par[j]);
    fputs(",fitted,resamples,note\n", f);
    for (size_t p = 0; p < a->n_pts; p++) {
        const sweep_point *pt = &a->pt[p];
        char name[1024];
        ft_sweep_name_of(a, pt->tab, pt->first_row, name, sizeof name);
        for (size_t c = 0; c < n_choices; c++) {
            const ft_mobility_estimate *e = &est[p * n_choices + c];
            fputs(name, f);
            num_or_empty(f, pt->width);
            num_or_empty(f, pt->height);
            num_or_empty(f, pt->w_c);
            num_or_empty(f, ft_sweep_analysis_point_x(a, p));
            fprintf(f, ",%d,%s,%zu", pt->duplicate ? 1 : 0, ch[c].name, e->points);
            num_or_empty(f, e->fit.converged ? e->fit.value[2] : NAN);
            num_or_empty(f, e->fit.converged ? e->fit.error[2] : NAN);
            for (size_t j = 0; j < 4; j++) {
                num_or_empty(f, e->param[j].median);
                num_or_empty(f, e->param[j].lo);
                num_or_empty(f, e->param[j].hi);
            }
            fprintf(f, ",%zu,%zu,", e->param[2].fitted, resamples);
            note(f, e->fit.message);
            fputc('\n', f);
        }
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}
