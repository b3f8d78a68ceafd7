/* sweep_analysis.c - the analyses of whole sweeps (spec/ANALYSIS.md,
 * `frictris fit`): runs pooled into points, every point analysed (A1-A3,
 * point.c), F2 for every box, F3 over the boxes, F4 over the points near
 * w_c*, and the tables points.csv, thresholds.csv, summary.txt, windows/ and
 * mobility/. */
#include "sweep_internal.h"

#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* ---------------------------------------------------------- pooling */

/* The key columns: all but run, seed, trace and map. */
bool ft_sweep_is_key(const ft_sweep_analysis *a, const ft_sweep_index *t, size_t c)
{
    return c != 0 && (int)c != a->c_seed && (int)c != a->c_trace &&
           strcmp(ft_sweep_index_header(t, c), "map") != 0;
}

/* Row r of t and row q of u are runs of the same point. */
static bool same_point(const ft_sweep_analysis *a, const ft_sweep_index *t, size_t r,
                       const ft_sweep_index *u, size_t q)
{
    for (size_t c = 0; c < ft_sweep_index_columns(t); c++)
        if (ft_sweep_is_key(a, t, c) &&
            strcmp(ft_sweep_index_cell(t, r, c), ft_sweep_index_cell(u, q, c)) != 0)
            return false;
    return true;
}

void ft_sweep_name_of(const ft_sweep_analysis *a, const ft_sweep_index *t, size_t r, char *buf,
                      size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t c = 0; c < ft_sweep_index_columns(t); c++)
        if (ft_sweep_is_key(a, t, c) && used + 1 < size) {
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
static ft_error distinct_seeds(const ft_sweep_analysis *a, const sweep_point *p, ft_diag *diag)
{
    const sweep_member *m = a->member + p->first_member;
    for (size_t i = 0; i < p->members; i++)
        for (size_t j = i + 1; j < p->members; j++) {
            const char *si = ft_sweep_index_cell(a->index[m[i].d], m[i].r, (size_t)a->c_seed);
            const char *sj = ft_sweep_index_cell(a->index[m[j].d], m[j].r, (size_t)a->c_seed);
            if (strcmp(si, sj) == 0) {
                char name[1024];
                ft_sweep_name_of(a, p->tab, p->first_row, name, sizeof name);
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
    return strcmp(s, "inf") == 0 ? INFINITY : ft_number_strtod(s, NULL);
}

/* The point that starts at row r of index d: every run not yet taken, in
 * this index or a later one, with its key values. */
static void gather(ft_sweep_analysis *a, size_t d, size_t r, const size_t *row0, bool *taken,
                   size_t *n_members)
{
    sweep_point *p = &a->pt[a->n_pts];
    const ft_sweep_index *t = a->index[d];
    p->tab = t;
    p->first_row = r;
    p->first_member = *n_members;
    for (size_t d2 = d; d2 < a->n_index; d2++)
        for (size_t q = d2 == d ? r : 0; q < ft_sweep_index_rows(a->index[d2]); q++)
            if (!taken[row0[d2] + q] && same_point(a, t, r, a->index[d2], q)) {
                taken[row0[d2] + q] = true;
                a->member[(*n_members)++] = (sweep_member){d2, q};
            }
    p->members = *n_members - p->first_member;
    p->width = cell_value(t, r, a->c_width);
    p->height = cell_value(t, r, a->c_height);
    p->w_c = cell_value(t, r, a->c_wc);
    p->box = SIZE_MAX;
    p->h = p->f2_pull = NAN;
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
    if (out != NULL)
        *out = NULL;
    if (index == NULL || folder == NULL || out == NULL)
        return FT_ERR_ARG;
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
    for (size_t p = 0; p < a->n_pts; p++) {
        ft_point_analysis_clear(&a->pt[p].pa);
        ft_seed_summary_clear(&a->pt[p].sum);
        free(a->pt[p].digest);
    }
    free(a->pt);
    free(a->member);
    free(a->boxes);
    ft_sweep_stats_free(&a->st);
    free(a->q);
    free(a);
}

size_t ft_sweep_analysis_points(const ft_sweep_analysis *a) { return a == NULL ? 0 : a->n_pts; }
size_t ft_sweep_analysis_runs(const ft_sweep_analysis *a) { return a == NULL ? 0 : a->runs; }
int ft_sweep_analysis_has_boxes(const ft_sweep_analysis *a) { return a == NULL ? 0 : a->has_boxes; }

size_t ft_sweep_analysis_replicates(const ft_sweep_analysis *a, size_t p)
{
    if (a == NULL)
        return 0;
    return a->pt[p].members;
}

void ft_sweep_analysis_point_name(const ft_sweep_analysis *a, size_t p, char *buf, size_t size)
{
    if (a == NULL || buf == NULL)
        return;
    ft_sweep_name_of(a, a->pt[p].tab, a->pt[p].first_row, buf, size);
}

const ft_point_analysis *ft_sweep_analysis_point(const ft_sweep_analysis *a, size_t p)
{
    if (a == NULL)
        return NULL;
    return &a->pt[p].pa;
}

/* --------------------------------------------------------- analysis */

/* F7's h: the height in rows that the pile's N grains fill at the bottom
 * region's late density, N / (rho_late W) (a row of the box has W sites,
 * MODEL.md R1), with N the seeds' mean of the last observation (N does not
 * change during taps); the box's height H when N or W is not known. */
static double mean_height(const sweep_point *p)
{
    double n = 0;
    for (size_t k = 0; k < p->sum.seeds; k++)
        n += p->sum.n_last[k] / (double)p->sum.seeds;
    double h = n / (p->pa.rho_late * p->width);
    return isfinite(h) && h > 0 ? h : p->height;
}

/* Loads the replicates first .. first + count - 1 of point p (count 0:
 * all) into *out (calloc'ed, *m of them; release with free_point). */
static ft_error load_point(const ft_sweep_analysis *a, const sweep_point *p, size_t first,
                           size_t count, ft_trace_loader load, void *ctx, ft_trace **out, size_t *m,
                           ft_diag *diag)
{
    char name[1024];
    size_t last = count > 0 ? first + count : p->members;
    *out = NULL;
    *m = 0;
    if (count > 0 && last > p->members) {
        ft_sweep_name_of(a, p->tab, p->first_row, name, sizeof name);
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
        const sweep_member *mb = &a->member[p->first_member + first + k];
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
static ft_error not_same_taps(const ft_sweep_analysis *a, const sweep_point *p, ft_diag *diag)
{
    char name[1024];
    ft_sweep_name_of(a, p->tab, p->first_row, name, sizeof name);
    ft_diag_set(diag, FT_ERR_RANGE, "", 0, 0, "the runs of point %s do not have the same taps",
                name);
    return FT_ERR_RANGE;
}

/* FNV-1a (64 bits) over the bytes of x[0..n), continuing from h. */
static uint64_t fnv1a(uint64_t h, const double *x, size_t n)
{
    const unsigned char *b = (const unsigned char *)x;
    for (size_t i = 0; i < n * sizeof *x; i++) {
        h ^= b[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

/* D's evidence from the traces: each run's digest of rho and mu, and
 * whether phi was 0 at every t of every run. */
static ft_error evidence(sweep_point *p, const ft_trace *tr, size_t m)
{
    p->digest = malloc((m ? m : 1) * sizeof *p->digest);
    if (p->digest == NULL)
        return FT_ERR_NOMEM;
    p->phi_zero = m > 0;
    for (size_t k = 0; k < m; k++) {
        uint64_t h = fnv1a(0xcbf29ce484222325ULL, tr[k].rho, tr[k].n);
        p->digest[k] = fnv1a(h, tr[k].mu, tr[k].n);
        for (size_t i = 0; i < tr[k].n && p->phi_zero; i++)
            p->phi_zero = tr[k].phi[i] == 0.0; /* NaN (not recorded) is not 0 */
    }
    return FT_OK;
}

static ft_error analyse_point(ft_sweep_analysis *a, sweep_point *p, size_t first, size_t count,
                              ft_trace_loader load, void *ctx, ft_diag *diag)
{
    ft_trace *tr;
    size_t m;
    ft_error err = load_point(a, p, first, count, load, ctx, &tr, &m, diag);
    p->loaded = m;
    p->f2_pull = NAN;
    if (err == FT_OK)
        err = ft_seed_summary_make(tr, m, &p->sum);
    if (err == FT_OK)
        err = ft_point_analyze_summary(&p->sum, 1, &p->pa);
    if (err == FT_OK)
        err = evidence(p, tr, m);
    if (err == FT_OK)
        p->h = mean_height(p);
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
    if (a == NULL || ch == NULL || est == NULL)
        return FT_ERR_ARG;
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
    if (a == NULL)
        return NAN;
    return a->ran && a->has_boxes ? ft_sweep_x(a, &a->st, p) : NAN;
}

int ft_sweep_analysis_point_duplicate(const ft_sweep_analysis *a, size_t p)
{
    if (a == NULL)
        return 0;
    return a->pt[p].duplicate;
}

/* The point of p's keys but w_c = inf (SIZE_MAX: none). */
static size_t twin_of(const ft_sweep_analysis *a, size_t p)
{
    const sweep_point *pt = &a->pt[p];
    for (size_t q = 0; q < a->n_pts; q++) {
        const sweep_point *u = &a->pt[q];
        if (q == p || !isinf(u->w_c))
            continue;
        bool same = true;
        for (size_t c = 0; same && c < ft_sweep_index_columns(pt->tab); c++)
            same = !ft_sweep_is_key(a, pt->tab, c) || (int)c == a->c_wc ||
                   strcmp(ft_sweep_index_cell(pt->tab, pt->first_row, c),
                          ft_sweep_index_cell(u->tab, u->first_row, c)) == 0;
        if (same)
            return q;
    }
    return SIZE_MAX;
}

/* The seed of loaded replicate k of point p. */
static const char *seed_of(const ft_sweep_analysis *a, const sweep_point *p, size_t first, size_t k)
{
    const sweep_member *mb = &a->member[p->first_member + first + k];
    return ft_sweep_index_cell(a->index[mb->d], mb->r, (size_t)a->c_seed);
}

/* D: a finite-w_c point whose phi was always 0 and whose every run equals
 * its w_c = inf twin's run of the same seed. */
static void find_duplicates(ft_sweep_analysis *a, size_t first)
{
    if (a->c_wc < 0 || a->c_seed < 0)
        return;
    for (size_t p = 0; p < a->n_pts; p++) {
        sweep_point *pt = &a->pt[p];
        size_t q = isfinite(pt->w_c) && pt->phi_zero ? twin_of(a, p) : SIZE_MAX;
        if (q == SIZE_MAX)
            continue;
        const sweep_point *u = &a->pt[q];
        bool all = pt->loaded > 0;
        for (size_t k = 0; all && k < pt->loaded; k++) {
            bool found = false;
            for (size_t j = 0; !found && j < u->loaded; j++)
                found = strcmp(seed_of(a, pt, first, k), seed_of(a, u, first, j)) == 0 &&
                        pt->digest[k] == u->digest[j];
            all = found;
        }
        pt->duplicate = all;
    }
}

/* The boxes (points of one width and height, in the order of their first
 * point) and the rise's points of each. */
static bool same_box(const sweep_point *p, const sweep_point *q)
{
    return (p->width == q->width || (isnan(p->width) && isnan(q->width))) &&
           (p->height == q->height || (isnan(p->height) && isnan(q->height)));
}

static ft_error make_boxes(ft_sweep_analysis *a)
{
    a->boxes = calloc(a->n_pts + 1, sizeof *a->boxes);
    if (a->boxes == NULL)
        return FT_ERR_NOMEM;
    for (size_t p = 0; p < a->n_pts; p++) {
        sweep_point *pt = &a->pt[p];
        pt->box = SIZE_MAX;
        if (!a->has_boxes)
            continue; /* no width or w_c column: no F2 */
        for (size_t b = 0; b < a->n_boxes && pt->box == SIZE_MAX; b++)
            if (same_box(pt, &a->pt[a->boxes[b].inf_point]))
                pt->box = b;
        if (pt->box == SIZE_MAX) {
            pt->box = a->n_boxes++;
            a->boxes[pt->box] = (sweep_box){pt->width, pt->height, p, SIZE_MAX};
        }
    }
    /* inf_point held a member of the box so far: now the rise's points */
    for (size_t b = 0; b < a->n_boxes; b++) {
        sweep_box *bx = &a->boxes[b];
        bx->inf_point = bx->low_point = SIZE_MAX;
        for (size_t p = 0; p < a->n_pts; p++) {
            const sweep_point *pt = &a->pt[p];
            if (pt->box != b)
                continue;
            if (isinf(pt->w_c) && pt->w_c > 0 && bx->inf_point == SIZE_MAX)
                bx->inf_point = p;
            if (isfinite(pt->w_c) && pt->w_c > 0 && !pt->duplicate && isfinite(pt->pa.rho_inf) &&
                (bx->low_point == SIZE_MAX || pt->w_c < a->pt[bx->low_point].w_c))
                bx->low_point = p;
        }
    }
    return ft_sweep_stats_alloc(a, &a->st);
}

/* Every point's inputs to the statistics, on all its seeds. */
static void full_inputs(const ft_sweep_analysis *a, sweep_in *in)
{
    for (size_t p = 0; p < a->n_pts; p++) {
        const sweep_point *pt = &a->pt[p];
        in[p] = (sweep_in){pt->pa.rho_inf, pt->pa.rho_inf_err, pt->pa.R_late, pt->pa.R_late_err,
                           pt->h};
    }
}

/* F2's pulls: (rho_inf - F2 at w_c) / rho_inf_err for the points it took. */
static void f2_pulls(ft_sweep_analysis *a)
{
    for (size_t p = 0; p < a->n_pts; p++) {
        sweep_point *pt = &a->pt[p];
        const sweep_box_stats *bs = pt->box == SIZE_MAX ? NULL : &a->st.box[pt->box];
        pt->f2_pull = NAN;
        if (bs == NULL || !bs->f2.converged || !(isfinite(pt->w_c) && pt->w_c > 0) ||
            pt->duplicate || !isfinite(pt->pa.rho_inf) || !(pt->pa.rho_inf_err > 0))
            continue;
        pt->f2_pull = (pt->pa.rho_inf - ft_fit_tanh_at(bs->f2.value, pt->w_c)) / pt->pa.rho_inf_err;
    }
}

/* The statistics on every seed, and F3 with the scaled fit errors (A6's
 * bootstrap redoes F3 with its own). */
static ft_error full_stats(ft_sweep_analysis *a)
{
    sweep_in *in = calloc(a->n_pts + 1, sizeof *in);
    double *wc = calloc(a->n_boxes + 1, sizeof *wc);
    ft_error err = in && wc ? FT_OK : FT_ERR_NOMEM;
    if (err == FT_OK) {
        full_inputs(a, in);
        err = ft_sweep_stats_compute(a, in, &a->st);
    }
    if (err == FT_OK) {
        f2_pulls(a);
        ft_sweep_f3_choose(a);
        for (size_t b = 0; b < a->n_boxes; b++)
            wc[b] = a->st.box[b].wc_star;
        err = ft_sweep_f3(a, wc, &a->f3_origin, &a->f3_line);
    }
    free(in);
    free(wc);
    return err;
}

ft_error ft_sweep_analysis_run(ft_sweep_analysis *a, size_t first, size_t count,
                               ft_trace_loader load, void *load_ctx, ft_diag *diag)
{
    if (a == NULL)
        return FT_ERR_ARG;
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
    if (err == FT_OK) {
        find_duplicates(a, first);
        err = make_boxes(a);
    }
    if (err == FT_OK)
        err = full_stats(a);
    if (err == FT_ERR_NOMEM && diag != NULL && diag->code == FT_OK)
        ft_diag_set(diag, err, "", 0, 0, "%s", ft_error_message(err));
    return err;
}
