/* sweep_analysis.c - the analyses of whole sweeps (spec/ANALYSIS.md,
 * `frictris fit`): runs pooled into points, every point analysed (A1-A3,
 * point.c), F2 for every box, F3 over the boxes, F4 over the points near
 * w_c*, and the tables points.csv, thresholds.csv, summary.txt, windows/ and
 * mobility/. */
#include "frictris/analysis.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define MAX_BOXES 256 /* boxes, and points of one box, F2 and F3 take */
#define MAX_F4 1024   /* points F4 takes */

/* A run: row r of index d. */
typedef struct member {
    size_t d, r;
} member;

typedef struct point {
    const ft_sweep_index *tab;
    size_t first_row;
    size_t first_member, members; /* in ft_sweep_analysis.member */
    double width, height, w_c;
    ft_point_analysis pa;
    double wc_star, wc_star_err; /* of its box, when fitted */
    double h;                    /* F7: the pile's mean height (rows) */
} point;

/* A box's F2. */
typedef struct box {
    double width, height;
    size_t points;
    ft_fit_result f2;
} box;

struct ft_sweep_analysis {
    const ft_sweep_index *const *index;
    const char *const *folder;
    size_t n_index, runs;
    int c_seed, c_trace, c_width, c_height, c_wc; /* columns, the same in every index */
    member *member;
    point *pt;
    size_t n_pts;
    bool has_boxes;
    bool ran; /* ft_sweep_analysis_run was called (once only) */
    box *boxes;
    size_t n_boxes;
    double L[MAX_BOXES], wc_star[MAX_BOXES], wc_star_err[MAX_BOXES];
    size_t n_fitted; /* boxes with a w_c* */
    ft_fit_result f3_origin, f3_line, f4;
    size_t f4_points;
    ft_fit_result f7_slope, f7_chi0; /* F7: ln R against ln x; R against h / (2 x) */
    double f7_chi0_scale;            /* the Birge ratio its error was scaled by */
};

/* ---------------------------------------------------------- pooling */

/* The key columns: all but run, seed, trace and map. */
static bool is_key(const ft_sweep_analysis *a, const ft_sweep_index *t, size_t c)
{
    return c != 0 && (int)c != a->c_seed && (int)c != a->c_trace &&
           strcmp(ft_sweep_index_header(t, c), "map") != 0;
}

/* Row r of t and row q of u are runs of the same point. */
static bool same_point(const ft_sweep_analysis *a, const ft_sweep_index *t, size_t r,
                       const ft_sweep_index *u, size_t q)
{
    for (size_t c = 0; c < ft_sweep_index_columns(t); c++)
        if (is_key(a, t, c) &&
            strcmp(ft_sweep_index_cell(t, r, c), ft_sweep_index_cell(u, q, c)) != 0)
            return false;
    return true;
}

static void name_of(const ft_sweep_analysis *a, const ft_sweep_index *t, size_t r, char *buf,
                    size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t c = 0; c < ft_sweep_index_columns(t); c++)
        if (is_key(a, t, c) && used + 1 < size) {
            int k = snprintf(buf + used, size - used, "%s%s=%s", used ? "_" : "",
                             ft_sweep_index_header(t, c), ft_sweep_index_cell(t, r, c));
            if (k > 0)
                used += (size_t)k < size - used ? (size_t)k : size - used - 1;
        }
    ft_sweep_name_sanitize(buf);
}

/* Every index has the columns of the first. */
static ft_error same_columns(const ft_sweep_analysis *a, ft_diag *diag)
{
    const ft_sweep_index *t0 = a->index[0];
    for (size_t d = 1; d < a->n_index; d++) {
        const ft_sweep_index *t = a->index[d];
        bool same = ft_sweep_index_columns(t) == ft_sweep_index_columns(t0);
        for (size_t c = 0; same && c < ft_sweep_index_columns(t0); c++)
            same = strcmp(ft_sweep_index_header(t, c), ft_sweep_index_header(t0, c)) == 0;
        if (!same) {
            char file[512];
            snprintf(file, sizeof file, "%s/index.csv", a->folder[d]);
            ft_diag_set(diag, FT_ERR_SYNTAX, file, 0, 0,
                        "its columns differ from those of %s/index.csv", a->folder[0]);
            return FT_ERR_SYNTAX;
        }
    }
    return FT_OK;
}

/* The same seed twice in a point is the same run twice, not two replicates. */
static ft_error distinct_seeds(const ft_sweep_analysis *a, const point *p, ft_diag *diag)
{
    const member *m = a->member + p->first_member;
    for (size_t i = 0; i < p->members; i++)
        for (size_t j = i + 1; j < p->members; j++) {
            const char *si = ft_sweep_index_cell(a->index[m[i].d], m[i].r, (size_t)a->c_seed);
            const char *sj = ft_sweep_index_cell(a->index[m[j].d], m[j].r, (size_t)a->c_seed);
            if (strcmp(si, sj) == 0) {
                char name[1024];
                name_of(a, p->tab, p->first_row, name, sizeof name);
                ft_diag_set(diag, FT_ERR_RANGE, "", 0, 0,
                            "point %s: the run of seed %s is in %s and in %s", name, si,
                            a->folder[m[i].d], a->folder[m[j].d]);
                return FT_ERR_RANGE;
            }
        }
    return FT_OK;
}

static double cell_value(const ft_sweep_index *t, size_t r, int c)
{
    if (c < 0)
        return NAN;
    const char *s = ft_sweep_index_cell(t, r, (size_t)c);
    return strcmp(s, "inf") == 0 ? INFINITY : strtod(s, NULL);
}

/* The point that starts at row r of index d: every run not yet taken, in
 * this index or a later one, with its key values. */
static void gather(ft_sweep_analysis *a, size_t d, size_t r, const size_t *row0, bool *taken,
                   size_t *n_members)
{
    point *p = &a->pt[a->n_pts];
    const ft_sweep_index *t = a->index[d];
    p->tab = t;
    p->first_row = r;
    p->first_member = *n_members;
    for (size_t d2 = d; d2 < a->n_index; d2++)
        for (size_t q = d2 == d ? r : 0; q < ft_sweep_index_rows(a->index[d2]); q++)
            if (!taken[row0[d2] + q] && same_point(a, t, r, a->index[d2], q)) {
                taken[row0[d2] + q] = true;
                a->member[(*n_members)++] = (member){d2, q};
            }
    p->members = *n_members - p->first_member;
    p->width = cell_value(t, r, a->c_width);
    p->height = cell_value(t, r, a->c_height);
    p->w_c = cell_value(t, r, a->c_wc);
    p->wc_star = p->wc_star_err = NAN;
}

static ft_error pool(ft_sweep_analysis *a, ft_diag *diag)
{
    size_t *row0 = calloc(a->n_index + 1, sizeof *row0); /* global row of index d's row 0 */
    bool *taken = calloc(a->runs + 1, sizeof *taken);
    ft_error err = row0 && taken ? FT_OK : FT_ERR_NOMEM;
    for (size_t d = 1; err == FT_OK && d <= a->n_index; d++)
        row0[d] = row0[d - 1] + ft_sweep_index_rows(a->index[d - 1]);
    size_t n_members = 0;
    for (size_t d = 0; err == FT_OK && d < a->n_index; d++)
        for (size_t r = 0; err == FT_OK && r < ft_sweep_index_rows(a->index[d]); r++)
            if (!taken[row0[d] + r]) {
                gather(a, d, r, row0, taken, &n_members);
                err = distinct_seeds(a, &a->pt[a->n_pts], diag);
                a->n_pts++;
            }
    free(row0);
    free(taken);
    return err;
}

ft_error ft_sweep_analysis_new(const ft_sweep_index *const *index, const char *const *folder,
                               size_t n, ft_sweep_analysis **out, ft_diag *diag)
{
    *out = NULL;
    ft_diag_clear(diag);
    if (n == 0) {
        ft_diag_set(diag, FT_ERR_ARG, "", 0, 0, "no sweep index to analyse");
        return FT_ERR_ARG;
    }
    ft_sweep_analysis *a = calloc(1, sizeof *a);
    if (a == NULL)
        return FT_ERR_NOMEM;
    a->index = index;
    a->folder = folder;
    a->n_index = n;
    for (size_t d = 0; d < n; d++)
        a->runs += ft_sweep_index_rows(index[d]);
    a->c_seed = ft_sweep_index_find(index[0], "seed");
    a->c_trace = ft_sweep_index_find(index[0], "trace");
    a->c_width = ft_sweep_index_find(index[0], "width");
    a->c_height = ft_sweep_index_find(index[0], "height");
    a->c_wc = ft_sweep_index_find(index[0], "w_c");
    ft_error err = same_columns(a, diag);
    if (err == FT_OK) {
        a->member = calloc(a->runs + 1, sizeof *a->member);
        a->pt = calloc(a->runs + 1, sizeof *a->pt);
        if (a->member == NULL || a->pt == NULL)
            err = FT_ERR_NOMEM;
    }
    if (err == FT_OK)
        err = pool(a, diag);
    if (err != FT_OK) {
        ft_sweep_analysis_free(a);
        return err;
    }
    *out = a;
    return FT_OK;
}

void ft_sweep_analysis_free(ft_sweep_analysis *a)
{
    if (a == NULL)
        return;
    for (size_t p = 0; p < a->n_pts; p++)
        ft_point_analysis_clear(&a->pt[p].pa);
    free(a->pt);
    free(a->member);
    free(a->boxes);
    free(a);
}

size_t ft_sweep_analysis_points(const ft_sweep_analysis *a) { return a->n_pts; }
size_t ft_sweep_analysis_runs(const ft_sweep_analysis *a) { return a->runs; }
int ft_sweep_analysis_has_boxes(const ft_sweep_analysis *a) { return a->has_boxes; }

size_t ft_sweep_analysis_replicates(const ft_sweep_analysis *a, size_t p)
{
    return a->pt[p].members;
}

void ft_sweep_analysis_point_name(const ft_sweep_analysis *a, size_t p, char *buf, size_t size)
{
    name_of(a, a->pt[p].tab, a->pt[p].first_row, buf, size);
}

const ft_point_analysis *ft_sweep_analysis_point(const ft_sweep_analysis *a, size_t p)
{
    return &a->pt[p].pa;
}

/* --------------------------------------------------------- analysis */

/* Point p's replicates first .. first + count - 1, loaded and analysed. */
/* F7's h: the height in rows that the pile's N grains fill at the bottom
 * region's late density, N / (rho_late L) (a row of the box has L sites,
 * MODEL.md R1), with N the seeds' mean of the last observation (N does not
 * change during taps); the box's height H when N or L is not known. */
static double mean_height(const point *p, const ft_trace *tr, size_t m)
{
    double n = 0;
    for (size_t k = 0; k < m; k++)
        n += tr[k].N != NULL && tr[k].n > 0 ? tr[k].N[tr[k].n - 1] / (double)m : NAN;
    double h = n / (p->pa.rho_late * p->width);
    return isfinite(h) && h > 0 ? h : p->height;
}

/* Loads the replicates first .. first + count - 1 of point p (count 0:
 * all) into *out (calloc'ed, *m of them; release with free_point). */
static ft_error load_point(const ft_sweep_analysis *a, const point *p, size_t first, size_t count,
                           ft_trace_loader load, void *ctx, ft_trace **out, size_t *m,
                           ft_diag *diag)
{
    char name[1024];
    size_t last = count > 0 ? first + count : p->members;
    *out = NULL;
    *m = 0;
    if (count > 0 && last > p->members) {
        name_of(a, p->tab, p->first_row, name, sizeof name);
        ft_diag_set(diag, FT_ERR_RANGE, "", 0, 0, "point %s has %zu replicates", name, p->members);
        return FT_ERR_RANGE;
    }
    *m = last - first;
    ft_trace *tr = calloc(*m ? *m : 1, sizeof *tr);
    if (tr == NULL)
        return FT_ERR_NOMEM;
    *out = tr;
    ft_error err = FT_OK;
    for (size_t k = 0; k < *m && err == FT_OK; k++) {
        const member *mb = &a->member[p->first_member + first + k];
        err = load(ctx, mb->d, ft_sweep_index_cell(a->index[mb->d], mb->r, (size_t)a->c_trace),
                   &tr[k], diag);
    }
    return err;
}

static void free_point(ft_trace *tr, size_t m)
{
    for (size_t k = 0; tr != NULL && k < m; k++)
        ft_trace_clear(&tr[k]);
    free(tr);
}

/* The runs of point p do not have the same taps: diag says so. */
static ft_error not_same_taps(const ft_sweep_analysis *a, const point *p, ft_diag *diag)
{
    char name[1024];
    name_of(a, p->tab, p->first_row, name, sizeof name);
    ft_diag_set(diag, FT_ERR_RANGE, "", 0, 0, "the runs of point %s do not have the same taps",
                name);
    return FT_ERR_RANGE;
}

static ft_error analyse_point(ft_sweep_analysis *a, point *p, size_t first, size_t count,
                              ft_trace_loader load, void *ctx, ft_diag *diag)
{
    ft_trace *tr;
    size_t m;
    ft_error err = load_point(a, p, first, count, load, ctx, &tr, &m, diag);
    if (err == FT_OK)
        err = ft_point_analyze(tr, m, &p->pa);
    if (err == FT_OK)
        p->h = mean_height(p, tr, m);
    if (err == FT_ERR_RANGE && (diag == NULL || diag->code == FT_OK))
        err = not_same_taps(a, p, diag);
    free_point(tr, m);
    return err;
}

ft_error ft_sweep_analysis_mobility_study(const ft_sweep_analysis *a, size_t p, size_t first,
                                          size_t count, const ft_mobility_choice *ch,
                                          size_t n_choices, size_t resamples, unsigned long seed,
                                          ft_trace_loader load, void *load_ctx,
                                          ft_mobility_estimate *est, ft_diag *diag)
{
    ft_diag_clear(diag);
    if (!a->ran || p >= a->n_pts) {
        ft_diag_set(diag, FT_ERR_STATE, "", 0, 0, "no such point of an analysis that has run");
        return FT_ERR_STATE;
    }
    ft_trace *tr;
    size_t m;
    ft_error err = load_point(a, &a->pt[p], first, count, load, load_ctx, &tr, &m, diag);
    if (err == FT_OK)
        err = ft_mobility_study(tr, m, ch, n_choices, resamples, seed, est);
    if (err == FT_ERR_RANGE && (diag == NULL || diag->code == FT_OK))
        err = not_same_taps(a, &a->pt[p], diag);
    free_point(tr, m);
    return err;
}

double ft_sweep_analysis_point_x(const ft_sweep_analysis *a, size_t p)
{
    return a->pt[p].w_c / a->pt[p].wc_star;
}

/* Points p and q are in the same box: the same width and height, a key
 * the sweep does not list (NaN: the base scene's, the same for all)
 * counting as equal. */
static bool same_box(const point *p, const point *q)
{
    return (p->width == q->width || (isnan(p->width) && isnan(q->width))) &&
           (p->height == q->height || (isnan(p->height) && isnan(q->height)));
}

/* F2 on the box of point p (every point of its width and height, up to
 * MAX_BOXES of them): its w_c* goes to each of them. */
static ft_error fit_box(ft_sweep_analysis *a, size_t p, bool *done)
{
    point *pt = a->pt;
    double wc[MAX_BOXES], ri[MAX_BOXES], re[MAX_BOXES];
    size_t n = 0, idx[MAX_BOXES];
    int with_err = 1;
    for (size_t q = p; q < a->n_pts && n < MAX_BOXES; q++)
        if (same_box(&pt[q], &pt[p])) {
            done[q] = true;
            if (!(isfinite(pt[q].w_c) && pt[q].w_c > 0 && pt[q].pa.f1.converged))
                continue;
            idx[n] = q;
            wc[n] = pt[q].w_c;
            ri[n] = pt[q].pa.f1.value[0];
            re[n] = pt[q].pa.f1.error[0];
            with_err &= re[n] > 0 && isfinite(re[n]);
            n++;
        }
    box *b = &a->boxes[a->n_boxes++];
    b->width = pt[p].width;
    b->height = pt[p].height;
    b->points = n;
    ft_error err = FT_OK;
    if (n > 4)
        err = ft_fit_tanh(wc, ri, with_err ? re : NULL, n, &b->f2);
    else
        snprintf(b->f2.message, sizeof b->f2.message,
                 "%zu points with a finite w_c: too few for F2", n);
    if (err == FT_ERR_NOMEM)
        return err;
    if (!b->f2.converged || a->n_fitted >= MAX_BOXES)
        return FT_OK;
    for (size_t k = 0; k < n; k++) {
        pt[idx[k]].wc_star = b->f2.value[2];
        pt[idx[k]].wc_star_err = b->f2.error[2];
    }
    for (size_t q = p; q < a->n_pts; q++) /* the box's points with w_c = inf too */
        if (same_box(&pt[q], &pt[p])) {
            pt[q].wc_star = b->f2.value[2];
            pt[q].wc_star_err = b->f2.error[2];
        }
    a->L[a->n_fitted] = pt[p].width;
    a->wc_star[a->n_fitted] = b->f2.value[2];
    a->wc_star_err[a->n_fitted] = b->f2.error[2];
    a->n_fitted++;
    return FT_OK;
}

static ft_error fit_boxes(ft_sweep_analysis *a)
{
    a->boxes = calloc(a->n_pts + 1, sizeof *a->boxes);
    bool *done = calloc(a->n_pts + 1, sizeof *done);
    ft_error err = a->boxes && done ? FT_OK : FT_ERR_NOMEM;
    for (size_t p = 0; err == FT_OK && p < a->n_pts; p++)
        if (!done[p])
            err = fit_box(a, p, done);
    free(done);
    return err;
}

/* F7 on every point above its box's threshold (1 <= x = w_c / w_c*, x
 * finite) with R > 0 (ft_fit_walls). */
static ft_error fit_walls(ft_sweep_analysis *a)
{
    double x[MAX_F4], R[MAX_F4], Re[MAX_F4], h[MAX_F4];
    size_t n = 0;
    for (size_t p = 0; p < a->n_pts && n < MAX_F4; p++) {
        const point *pt = &a->pt[p];
        double xx = pt->w_c / pt->wc_star;
        if (!(isfinite(xx) && xx >= 1.0 && pt->pa.R_late > 0 && isfinite(pt->h)))
            continue;
        x[n] = xx;
        R[n] = pt->pa.R_late;
        Re[n] = pt->pa.R_late_err;
        h[n] = pt->h;
        n++;
    }
    ft_error err = ft_fit_walls(x, R, Re, h, n, &a->f7_slope, &a->f7_chi0, &a->f7_chi0_scale);
    return err == FT_ERR_NOMEM ? err : FT_OK;
}

/* F3 over the boxes with a w_c*; F4 on every point with 1 <= w_c/w_c* <= 3. */
static ft_error fit_summary(ft_sweep_analysis *a)
{
    ft_error e1 = FT_OK, e2 = FT_OK, e3 = FT_OK;
    if (a->n_fitted >= 2)
        e1 = ft_fit_line(a->L, a->wc_star, a->wc_star_err, a->n_fitted, 1, &a->f3_origin);
    if (a->n_fitted >= 3)
        e2 = ft_fit_line(a->L, a->wc_star, a->wc_star_err, a->n_fitted, 0, &a->f3_line);
    double x[MAX_F4], R[MAX_F4], Re[MAX_F4], h[MAX_F4];
    size_t n = 0;
    int with_err = 1;
    for (size_t p = 0; p < a->n_pts && n < MAX_F4; p++) {
        const point *pt = &a->pt[p];
        double xx = pt->w_c / pt->wc_star;
        if (isfinite(xx) && xx >= 1.0 && xx <= 3.0 && isfinite(pt->pa.R_late) &&
            isfinite(pt->height)) {
            x[n] = xx;
            R[n] = pt->pa.R_late;
            Re[n] = pt->pa.R_late_err;
            with_err &= Re[n] > 0 && isfinite(Re[n]);
            h[n] = pt->height;
            n++;
        }
    }
    a->f4_points = n;
    if (n >= 3)
        e3 = ft_fit_janssen(x, R, with_err ? Re : NULL, n, h, &a->f4);
    ft_error e4 = fit_walls(a);
    return e1 == FT_ERR_NOMEM || e2 == FT_ERR_NOMEM || e3 == FT_ERR_NOMEM || e4 == FT_ERR_NOMEM
               ? FT_ERR_NOMEM
               : FT_OK;
}

ft_error ft_sweep_analysis_run(ft_sweep_analysis *a, size_t first, size_t count,
                               ft_trace_loader load, void *load_ctx, ft_diag *diag)
{
    ft_diag_clear(diag);
    if (a->ran) {
        ft_diag_set(diag, FT_ERR_STATE, "", 0, 0, "the sweep analysis has run already");
        return FT_ERR_STATE;
    }
    a->ran = true;
    ft_error err = FT_OK;
    for (size_t p = 0; p < a->n_pts && err == FT_OK; p++)
        err = analyse_point(a, &a->pt[p], first, count, load, load_ctx, diag);
    a->has_boxes = a->c_wc >= 0 && a->c_width >= 0;
    if (err == FT_OK && a->has_boxes)
        err = fit_boxes(a);
    if (err == FT_OK)
        err = fit_summary(a);
    if (err == FT_ERR_NOMEM && diag != NULL && diag->code == FT_OK)
        ft_diag_set(diag, err, "", 0, 0, "%s", ft_error_message(err));
    return err;
}

/* ------------------------------------------------------------ tables */

void ft_sweep_analysis_print_boxes(const ft_sweep_analysis *a, FILE *out)
{
    for (size_t b = 0; b < a->n_boxes; b++) {
        char label[96];
        snprintf(label, sizeof label, "F2 L = %g", a->boxes[b].width);
        ft_fit_print(&a->boxes[b].f2, label, out);
    }
}

void ft_sweep_analysis_print_summary(const ft_sweep_analysis *a, FILE *out)
{
    if (a->n_fitted >= 2)
        ft_fit_print(&a->f3_origin, "F3 w_c* = slope L", out);
    if (a->n_fitted >= 3)
        ft_fit_print(&a->f3_line, "F3 w_c* = intercept + slope L", out);
    if (a->f4_points >= 3)
        ft_fit_print(&a->f4, "F4 Janssen", out);
    ft_fit_print(&a->f7_slope, "F7 ln R = a + slope ln(w_c/w_c*)", out);
    if (a->f7_slope.n >= 3)
        ft_fit_print(&a->f7_chi0, "F7 R = h / (2 chi_0 w_c/w_c*)", out);
}

/* A fit's parameter j as ",value,error", or ",," when it was not fitted. */
static void value_or_empty(FILE *f, const ft_fit_result *r, size_t j)
{
    if (r->converged && j < r->p)
        fprintf(f, ",%.17g,%.17g", r->value[j], r->error[j]);
    else
        fputs(",,", f);
}

/* A message as a CSV field without commas. */
static void note(FILE *f, const char *message)
{
    for (const char *m = message; *m; m++)
        fputc(*m == ',' ? ';' : *m, f);
}

ft_error ft_sweep_analysis_write_thresholds(const ft_sweep_analysis *a, FILE *f)
{
    fputs("width,height,points,a,a_err,b,b_err,wc_star,wc_star_err,s,s_err,chi2_dof,note\n", f);
    for (size_t k = 0; k < a->n_boxes; k++) {
        const box *b = &a->boxes[k];
        /* a box the sweep does not list (the base scene's) is empty */
        for (int side = 0; side < 2; side++) {
            double v = side == 0 ? b->width : b->height;
            if (isfinite(v))
                fprintf(f, "%s%.17g", side ? "," : "", v);
            else
                fputs(side ? "," : "", f);
        }
        fprintf(f, ",%zu", b->points);
        for (size_t j = 0; j < 4; j++)
            value_or_empty(f, &b->f2, j);
        if (b->f2.converged)
            fprintf(f, ",%.6g,", b->f2.chi2_dof);
        else
            fputs(",,", f);
        note(f, b->f2.message);
        fputc('\n', f);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

ft_error ft_sweep_analysis_write_summary(const ft_sweep_analysis *a, FILE *f)
{
    fprintf(f, "points %zu\nboxes_with_wc_star %zu\n", a->n_pts, a->n_fitted);
    const ft_fit_result *r0 = &a->f3_origin, *r1 = &a->f3_line, *r4 = &a->f4;
    if (r0->converged)
        fprintf(f, "F3_slope_origin %.17g\nF3_slope_origin_err %.17g\n", r0->value[0],
                r0->error[0]);
    if (r1->converged)
        fprintf(f,
                "F3_intercept %.17g\nF3_intercept_err %.17g\nF3_slope %.17g\nF3_slope_err %.17g\n",
                r1->value[0], r1->error[0], r1->value[1], r1->error[1]);
    if (r4->converged)
        fprintf(f, "F4_chi0 %.17g\nF4_chi0_err %.17g\nF4_points %zu\n", r4->value[0], r4->error[0],
                a->f4_points);
    const ft_fit_result *s7 = &a->f7_slope, *c7 = &a->f7_chi0;
    if (s7->converged)
        fprintf(f, "F7_slope %.17g\nF7_slope_err %.17g\nF7_points %zu\n", s7->value[1],
                s7->error[1], s7->n);
    if (c7->converged)
        fprintf(f, "F7_chi0 %.17g\nF7_chi0_err %.17g\nF7_birge %.17g\n", c7->value[0], c7->error[0],
                a->f7_chi0_scale);
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* One row of points.csv. */
static void point_row(const ft_sweep_analysis *a, const point *pt, FILE *f)
{
    const ft_sweep_index *t = pt->tab;
    char name[1024];
    name_of(a, t, pt->first_row, name, sizeof name);
    fputs(name, f);
    for (size_t c = 0; c < ft_sweep_index_columns(t); c++)
        if (is_key(a, t, c)) {
            fputc(',', f);
            (void)ft_csv_write_field(ft_sweep_index_cell(t, pt->first_row, c), f);
        }
    const ft_point_analysis *pa = &pt->pa;
    fprintf(f, ",%zu,%zu", pa->seeds, pa->taps);
    for (size_t j = 0; j < 4; j++)
        value_or_empty(f, &pa->f1, j);
    if (pa->f1.converged)
        fprintf(f, ",%.6g", pa->f1.chi2_dof);
    else
        fputc(',', f);
    fprintf(f, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", pa->rho_late, pa->rho_late_err,
            pa->R_late, pa->R_late_err, pa->phi_late, pa->phi_late_err, pa->mu_late,
            pa->mu_late_err);
    for (size_t j = 0; j < 3; j++)
        value_or_empty(f, &pa->f5, j);
    if (isfinite(pt->wc_star))
        fprintf(f, ",%.17g,%.17g", pt->wc_star, pt->w_c / pt->wc_star);
    else
        fputs(",,", f);
    fputc(',', f);
    note(f, pa->f1.message);
    fputc('\n', f);
}

ft_error ft_sweep_analysis_write_points(const ft_sweep_analysis *a, FILE *f)
{
    const ft_sweep_index *t = a->index[0];
    fputs("point", f);
    for (size_t c = 0; c < ft_sweep_index_columns(t); c++)
        if (is_key(a, t, c))
            fprintf(f, ",%s", ft_sweep_index_header(t, c));
    fputs(",n_seeds,n_taps,rho_inf,rho_inf_err,drho,drho_err,B,B_err,tau,tau_err,f1_chi2_dof,"
          "rho_late,rho_late_err,R_late,R_late_err,phi_late,phi_late_err,mu_late,mu_late_err,"
          "mu_0,mu_0_err,c,c_err,beta,beta_err,wc_star,x,f1_note\n",
          f);
    for (size_t p = 0; p < a->n_pts; p++)
        point_row(a, &a->pt[p], f);
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

ft_error ft_sweep_analysis_write_windows(const ft_sweep_analysis *a, size_t p, FILE *f)
{
    const ft_point_analysis *pa = &a->pt[p].pa;
    fputs("t,rho,sigma,f1\n", f);
    for (size_t k = 0; k < pa->windows; k++) {
        double fit = pa->f1.converged ? ft_fit_inverse_log_at(pa->f1.value, pa->window_t[k]) : NAN;
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", pa->window_t[k], pa->window_rho[k],
                pa->window_sigma[k], fit);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

ft_error ft_sweep_analysis_write_mobility(const ft_sweep_analysis *a, size_t p, FILE *f)
{
    const ft_point_analysis *pa = &a->pt[p].pa;
    fputs("rho,mu,sigma,f5\n", f);
    for (size_t k = 0; k < pa->mobility_points; k++) {
        double fit = pa->f5.converged
                         ? ft_fit_mobility_at(pa->f5.value, pa->f1.value[0], pa->mobility_rho[k])
                         : NAN;
        fprintf(f, "%.17g,%.17g,%.17g,%.17g\n", pa->mobility_rho[k], pa->mobility_mu[k],
                pa->mobility_sigma[k], fit);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* ",value" with "%.17g", or "," for NaN (a value not measured: empty, as
 * in points.csv, never "nan" or "-nan"). */
static void num_or_empty(FILE *f, double v)
{
    if (isnan(v))
        fputc(',', f);
    else
        fprintf(f, ",%.17g", v);
}

/* walls.csv: every point with its x, R, h and the laws' R there. */
ft_error ft_sweep_analysis_write_walls(const ft_sweep_analysis *a, FILE *f)
{
    fputs("point,width,height,w_c,x,R_late,R_late_err,h,R_janssen_chi0_1,R_F4,R_F7\n", f);
    for (size_t p = 0; p < a->n_pts; p++) {
        const point *pt = &a->pt[p];
        char name[1024];
        name_of(a, pt->tab, pt->first_row, name, sizeof name);
        double x = pt->w_c / pt->wc_star;
        double r4 = a->f4.converged ? ft_fit_janssen_at(a->f4.value[0] * x, pt->h) : NAN;
        double r7 = a->f7_chi0.converged ? pt->h / (2.0 * a->f7_chi0.value[0] * x) : NAN;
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
        fputc('\n', f);
    }
    return ferror(f) ? FT_ERR_IO : FT_OK;
}

/* The points of box p's width and height with a finite w_c just below
 * and just above wc (SIZE_MAX: none). */
static void bracket(const ft_sweep_analysis *a, size_t p, double wc, size_t *below, size_t *above)
{
    *below = *above = SIZE_MAX;
    for (size_t q = 0; q < a->n_pts; q++) {
        const point *pt = &a->pt[q];
        if (!same_box(pt, &a->pt[p]) || !isfinite(pt->w_c))
            continue;
        if (pt->w_c <= wc && (*below == SIZE_MAX || pt->w_c > a->pt[*below].w_c))
            *below = q;
        if (pt->w_c >= wc && (*above == SIZE_MAX || pt->w_c < a->pt[*above].w_c))
            *above = q;
    }
}

/* walls_at_threshold.csv: per box with a w_c*, R (A2) and h interpolated
 * at w_c = w_c* linearly in ln w_c between the box's nearest points, and
 * Janssen's R there with chi_0 = 1 (chi = chi_0 w_c/w_c* = 1 row). */
ft_error ft_sweep_analysis_write_walls_at_threshold(const ft_sweep_analysis *a, FILE *f)
{
    fputs("width,height,wc_star,R,R_err,h,R_janssen_chi0_1\n", f);
    for (size_t p = 0; p < a->n_pts; p++) {
        const point *pt = &a->pt[p];
        bool first = true;
        for (size_t q = 0; q < p && first; q++)
            first = !same_box(&a->pt[q], pt);
        if (!first || !isfinite(pt->wc_star))
            continue;
        size_t lo, hi;
        bracket(a, p, pt->wc_star, &lo, &hi);
        if (lo == SIZE_MAX || hi == SIZE_MAX)
            continue;
        const point *u = &a->pt[lo], *v = &a->pt[hi];
        double w = u == v ? 0.0 : log(pt->wc_star / u->w_c) / log(v->w_c / u->w_c);
        double R = (1 - w) * u->pa.R_late + w * v->pa.R_late;
        double Re = (1 - w) * u->pa.R_late_err + w * v->pa.R_late_err;
        double h = (1 - w) * u->h + w * v->h;
        const double row[7] = {
            pt->width, pt->height, pt->wc_star, R, Re, h, ft_fit_janssen_at(1.0, h)};
        if (!isnan(row[0]))
            fprintf(f, "%.17g", row[0]);
        for (size_t j = 1; j < 7; j++)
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
    static const char *const par[4] = {"mu_0", "c", "beta", "rho_inf"};
    fputs("point,width,height,w_c,x,choice,points,beta,beta_err", f);
    for (size_t j = 0; j < 4; j++)
        fprintf(f, ",%s_median,%s_lo,%s_hi", par[j], par[j], par[j]);
    fputs(",fitted,resamples,note\n", f);
    for (size_t p = 0; p < a->n_pts; p++) {
        const point *pt = &a->pt[p];
        char name[1024];
        name_of(a, pt->tab, pt->first_row, name, sizeof name);
        for (size_t c = 0; c < n_choices; c++) {
            const ft_mobility_estimate *e = &est[p * n_choices + c];
            fputs(name, f);
            num_or_empty(f, pt->width);
            num_or_empty(f, pt->height);
            num_or_empty(f, pt->w_c);
            num_or_empty(f, pt->w_c / pt->wc_star);
            fprintf(f, ",%s,%zu", ch[c].name, e->points);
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
