/* cli_fit.c - frictris fit: the paper's analyses (spec/ANALYSIS.md) over
 * traces or over a sweep's folder.
 *
 *   frictris fit TRACE...             F1 (and F5) on the seed mean of the traces
 *   frictris fit --sweep DIR [--out OUT]
 *       every point of the sweep (A1-A3, F1, F5), then per box F2 (w_c*),
 *       over boxes F3 (w_c* against L) and F4 (Janssen); tables in
 *       OUT (default DIR/analysis) and a summary on stdout. */
#include "cli_fit.h"

#include "cli_util.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAX_COLS 24
#define STR_(x) #x
#define STR(x) STR_(x)
#define TRACE_MAX_BYTES ((size_t)512 << 20)

static int read_trace(const char *path, ft_trace *tr)
{
    char *text = NULL;
    size_t len = 0;
    int st = cli_read_file(path, TRACE_MAX_BYTES, NULL, &text, &len);
    if (st != 0)
        return st;
    ft_diag diag;
    ft_error err = ft_trace_parse(text, len, path, tr, &diag);
    free(text);
    return err == FT_OK ? 0 : cli_report(&diag);
}

static void print_fit(FILE *f, const char *label, const ft_fit_result *r)
{
    if (!r->converged) {
        fprintf(f, "%s: not fitted: %s\n", label, r->message);
        return;
    }
    fprintf(f, "%s:", label);
    for (size_t j = 0; j < r->p; j++)
        fprintf(f, " %s = %.6g +- %.2g%s", r->names[j], r->value[j], r->error[j], j + 1 < r->p ? "," : "");
    fprintf(f, " (chi2/dof %.3g, %zu points)%s%s\n", r->chi2_dof, r->n, r->message[0] ? "; " : "",
            r->message);
}

/* ------------------------------------------------------------ traces */

static int fit_traces(int n, char **paths)
{
    ft_trace *tr = calloc((size_t)n, sizeof *tr);
    if (tr == NULL)
        return EXIT_RUNTIME;
    int st = 0;
    for (int i = 0; i < n && st == 0; i++)
        st = read_trace(paths[i], &tr[i]);
    ft_point_analysis pa;
    memset(&pa, 0, sizeof pa);
    if (st == 0 && ft_analyze_point(tr, (size_t)n, &pa) != FT_OK) {
        cli_say("error: the traces do not all have the same taps");
        st = EXIT_INPUT;
    }
    if (st == 0) {
        printf("%d trace%s, %zu taps, %zu log windows%s\n", n, n > 1 ? "s" : "", pa.taps, pa.windows,
               pa.weighted ? " (errors from the seeds' spread)" : "");
        print_fit(stdout, "F1 rho(t)", &pa.f1);
        printf("late (last tenth): rho %.6g +- %.2g, mu %.4g, R %.4g, phi %.4g\n", pa.rho_late,
               pa.rho_late_err, pa.mu_late, pa.R_late, pa.phi_late);
        print_fit(stdout, "F5 mu(rho)", &pa.f5);
        if (fflush(stdout) != 0)
            st = EXIT_RUNTIME;
    }
    ft_point_analysis_release(&pa);
    for (int i = 0; i < n; i++)
        ft_trace_release(&tr[i]);
    free(tr);
    return st;
}

/* ------------------------------------------------------------- index */

typedef struct row {
    char *cell[MAX_COLS];
} row;

typedef struct index_table {
    char *text;
    size_t n_cols, n_rows;
    char *header[MAX_COLS];
    row *rows;
    int c_seed, c_trace, c_width, c_height, c_wc;
} index_table;

static int find(const index_table *t, const char *name)
{
    for (size_t c = 0; c < t->n_cols; c++)
        if (strcmp(t->header[c], name) == 0)
            return (int)c;
    return -1;
}

static int read_index(const char *dir, index_table *t)
{
    memset(t, 0, sizeof *t);
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/index.csv", dir);
    size_t len = 0;
    int st = cli_read_file(path, (size_t)256 << 20, NULL, &t->text, &len);
    if (st != 0)
        return st;
    size_t lines = 0;
    for (size_t i = 0; i < len; i++)
        lines += t->text[i] == '\n';
    t->rows = calloc(lines + 1, sizeof *t->rows);
    if (t->rows == NULL)
        return EXIT_RUNTIME;
    char *p = t->text, *end = t->text + len;
    size_t k = 0;
    while (p < end) {
        char *line = p, *nl = memchr(p, '\n', (size_t)(end - p));
        if (nl != NULL)
            *nl = '\0';
        p = nl != NULL ? nl + 1 : end;
        if (*line == '\0')
            continue;
        if (k++ == 0) {
            t->n_cols = cli_csv_split(line, t->header, MAX_COLS);
            if (t->n_cols == 0 || t->n_cols > MAX_COLS) {
                cli_say("%s:1: error: %s", path,
                        t->n_cols ? "more than " STR(MAX_COLS) " columns" : "a quoted field is not closed");
                return EXIT_INPUT;
            }
            continue;
        }
        size_t n = cli_csv_split(line, t->rows[t->n_rows].cell, MAX_COLS);
        if (n == 0) {
            cli_say("%s:%zu: error: a quoted field is not closed, or text follows its closing quote", path, k);
            return EXIT_INPUT;
        }
        if (n != t->n_cols) {
            cli_say("%s:%zu: error: %zu fields, the header has %zu", path, k, n, t->n_cols);
            return EXIT_INPUT;
        }
        t->n_rows++;
    }
    t->c_seed = find(t, "seed");
    t->c_trace = find(t, "trace");
    t->c_width = find(t, "width");
    t->c_height = find(t, "height");
    t->c_wc = find(t, "w_c");
    if (t->c_seed < 0 || t->c_trace < 0 || find(t, "run") != 0) {
        cli_say("%s: error: not a sweep index (it needs the columns run, ..., seed, trace)", path);
        return EXIT_INPUT;
    }
    return 0;
}

static void free_index(index_table *t)
{
    free(t->text);
    free(t->rows);
}

/* The key columns: all but run, seed, trace and map. */
static bool is_key(const index_table *t, size_t c)
{
    return c != 0 && (int)c != t->c_seed && (int)c != t->c_trace && strcmp(t->header[c], "map") != 0;
}

/* Row a of t and row b of u (tables with the same columns) are runs of the
 * same point. */
static bool same_point(const index_table *t, size_t a, const index_table *u, size_t b)
{
    for (size_t c = 0; c < t->n_cols; c++)
        if (is_key(t, c) && strcmp(t->rows[a].cell[c], u->rows[b].cell[c]) != 0)
            return false;
    return true;
}

typedef struct member {
    size_t d, r; /* row r of sweep d */
} member;

static void point_name(const index_table *t, size_t r, char *buf, size_t size)
{
    size_t used = 0;
    buf[0] = '\0';
    for (size_t c = 0; c < t->n_cols; c++)
        if (is_key(t, c) && used + 1 < size) {
            int k = snprintf(buf + used, size - used, "%s%s=%s", used ? "_" : "", t->header[c],
                             t->rows[r].cell[c]);
            if (k > 0)
                used += (size_t)k < size - used ? (size_t)k : size - used - 1;
        }
    /* the character rule of run names (FORMATS.md 8) */
    for (char *p = buf; *p; p++)
        if (!isalnum((unsigned char)*p) && strchr(".+-=_", *p) == NULL)
            *p = '_';
}

/* ------------------------------------------------------------- sweep */

typedef struct point {
    const index_table *tab;
    size_t first_row;
    double width, height, w_c;
    ft_point_analysis pa;
    double wc_star, wc_star_err; /* of its box, when fitted */
} point;

static double cell_value(const index_table *t, size_t r, int c)
{
    if (c < 0)
        return NAN;
    const char *s = t->rows[r].cell[c];
    return strcmp(s, "inf") == 0 ? INFINITY : strtod(s, NULL);
}

static int open_table(cli_output *o, const char *dir, const char *name)
{
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return cli_output_open(o, path, "fit");
}

static void fmt_or_empty(FILE *f, const ft_fit_result *r, size_t j)
{
    if (r->converged && j < r->p)
        fprintf(f, ",%.17g,%.17g", r->value[j], r->error[j]);
    else
        fputs(",,", f);
}

static int write_points(const char *out, const point *pt, size_t n_pts)
{
    const index_table *t = pt[0].tab;
    cli_output o;
    int st = open_table(&o, out, "points.csv");
    if (st != 0)
        return st;
    FILE *f = o.f;
    fputs("point", f);
    for (size_t c = 0; c < t->n_cols; c++)
        if (is_key(t, c))
            fprintf(f, ",%s", t->header[c]);
    fputs(",n_seeds,n_taps,rho_inf,rho_inf_err,drho,drho_err,B,B_err,tau,tau_err,f1_chi2_dof,"
          "rho_late,rho_late_err,R_late,R_late_err,phi_late,phi_late_err,mu_late,mu_late_err,"
          "mu_0,mu_0_err,c,c_err,beta,beta_err,wc_star,x,f1_note\n", f);
    for (size_t p = 0; p < n_pts; p++) {
        char name[1024];
        t = pt[p].tab;
        point_name(t, pt[p].first_row, name, sizeof name);
        fputs(name, f);
        for (size_t c = 0; c < t->n_cols; c++)
            if (is_key(t, c)) {
                fputc(',', f);
                cli_csv_field(f, t->rows[pt[p].first_row].cell[c]);
            }
        const ft_point_analysis *a = &pt[p].pa;
        fprintf(f, ",%zu,%zu", a->seeds, a->taps);
        for (size_t j = 0; j < 4; j++)
            fmt_or_empty(f, &a->f1, j);
        if (a->f1.converged)
            fprintf(f, ",%.6g", a->f1.chi2_dof);
        else
            fputc(',', f);
        fprintf(f, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", a->rho_late, a->rho_late_err,
                a->R_late, a->R_late_err, a->phi_late, a->phi_late_err, a->mu_late, a->mu_late_err);
        for (size_t j = 0; j < 3; j++)
            fmt_or_empty(f, &a->f5, j);
        if (isfinite(pt[p].wc_star))
            fprintf(f, ",%.17g,%.17g", pt[p].wc_star, pt[p].w_c / pt[p].wc_star);
        else
            fputs(",,", f);
        /* a note without commas */
        fputc(',', f);
        for (const char *m = a->f1.message; *m; m++)
            fputc(*m == ',' ? ';' : *m, f);
        fputc('\n', f);
    }
    return cli_output_close(&o, true);
}

/* windows/NAME.csv and mobility/NAME.csv, with the fitted curves. */
static int write_curves(const char *out, const point *pt)
{
    const index_table *t = pt->tab;
    char name[1024], file[1200];
    point_name(t, pt->first_row, name, sizeof name);
    const ft_point_analysis *a = &pt->pa;
    cli_output o;
    snprintf(file, sizeof file, "windows/%s.csv", name);
    int st = open_table(&o, out, file);
    if (st != 0)
        return st;
    fputs("t,rho,sigma,f1\n", o.f);
    for (size_t k = 0; k < a->windows; k++) {
        double fit = NAN;
        if (a->f1.converged) {
            const double *v = a->f1.value;
            fit = v[0] - v[1] / (1.0 + v[2] * log1p(a->window_t[k] / v[3]));
        }
        fprintf(o.f, "%.17g,%.17g,%.17g,%.17g\n", a->window_t[k], a->window_rho[k], a->window_sigma[k], fit);
    }
    st = cli_output_close(&o, true);
    snprintf(file, sizeof file, "mobility/%s.csv", name);
    if (st == 0)
        st = open_table(&o, out, file);
    if (st != 0)
        return st;
    fputs("rho,mu,sigma,f5\n", o.f);
    for (size_t k = 0; k < a->mobility_points; k++) {
        double fit = NAN;
        if (a->f5.converged) {
            const double *v = a->f5.value;
            fit = v[0] + v[1] * pow(a->f1.value[0] - a->mobility_rho[k], v[2]);
        }
        fprintf(o.f, "%.17g,%.17g,%.17g,%.17g\n", a->mobility_rho[k], a->mobility_mu[k],
                a->mobility_sigma[k], fit);
    }
    return cli_output_close(&o, true);
}

static int make_dir(const char *path)
{
    if (mkdir(path, 0777) != 0 && errno != EEXIST) {
        cli_say("%s: error: cannot create the folder: %s", path, strerror(errno));
        return EXIT_INPUT;
    }
    return 0;
}

/* Which replicates and taps of a sweep to analyse: --seeds FIRST:COUNT and
 * --taps T (ANALYSIS.md, "accuracy against compute"). */
typedef struct subset {
    size_t first, count; /* replicates first .. first + count - 1 (count 0: all) */
    uint64_t taps;       /* traces cut after t = taps (UINT64_MAX: all) */
} subset;

static int fit_sweep(const char *const *dirs, size_t n_dirs, const char *out_arg, subset pick)
{
    index_table *tabs = calloc(n_dirs, sizeof *tabs);
    if (tabs == NULL)
        return EXIT_RUNTIME;
    int st = 0;
    size_t rows = 0;
    for (size_t d = 0; d < n_dirs && st == 0; d++) {
        st = read_index(dirs[d], &tabs[d]);
        rows += tabs[d].n_rows;
        /* pooled sweeps must list the same keys */
        if (st == 0 && d > 0) {
            bool same = tabs[d].n_cols == tabs[0].n_cols;
            for (size_t c = 0; same && c < tabs[0].n_cols; c++)
                same = strcmp(tabs[d].header[c], tabs[0].header[c]) == 0;
            if (!same) {
                cli_say("%s/index.csv: error: its columns differ from those of %s/index.csv", dirs[d],
                        dirs[0]);
                st = EXIT_INPUT;
            }
        }
    }
    char out[PATH_MAX], sub[PATH_MAX + 16];
    snprintf(out, sizeof out, "%s", out_arg ? out_arg : "");
    if (out_arg == NULL)
        snprintf(out, sizeof out, "%.*s/analysis", PATH_MAX - 16, dirs[0]);
    if (st == 0)
        st = make_dir(out);
    snprintf(sub, sizeof sub, "%s/windows", out);
    if (st == 0)
        st = make_dir(sub);
    snprintf(sub, sizeof sub, "%s/mobility", out);
    if (st == 0)
        st = make_dir(sub);
    /* group the runs into points, in index order */
    point *pt = calloc(rows + 1, sizeof *pt);
    size_t n_pts = 0;
    if (pt == NULL)
        st = EXIT_RUNTIME;
    /* A point is every run, in any of the sweeps, with the same values of
     * the key columns: sweeps that split a point's seeds pool them.  Its
     * replicates are its runs in the order of the sweeps given, then of
     * their indexes (member k is replicate k, FORMATS.md 8). */
    size_t *row0 = calloc(n_dirs + 1, sizeof *row0); /* global row of table d's row 0 */
    member *members = calloc(rows + 1, sizeof *members);
    bool *taken = calloc(rows + 1, sizeof *taken);
    if (row0 == NULL || members == NULL || taken == NULL)
        st = EXIT_RUNTIME;
    for (size_t d = 1; d <= n_dirs && st == 0; d++)
        row0[d] = row0[d - 1] + tabs[d - 1].n_rows;
    for (size_t d = 0; d < n_dirs && st == 0; d++) {
        index_table *t = &tabs[d];
        for (size_t r = 0; r < t->n_rows && st == 0; r++) {
            if (taken[row0[d] + r])
                continue;
            size_t m = 0;
            for (size_t d2 = d; d2 < n_dirs; d2++)
                for (size_t q = d2 == d ? r : 0; q < tabs[d2].n_rows; q++)
                    if (!taken[row0[d2] + q] && same_point(t, r, &tabs[d2], q)) {
                        taken[row0[d2] + q] = true;
                        members[m].d = d2;
                        members[m++].r = q;
                    }
            /* the same seed twice is the same run twice, not two replicates */
            for (size_t a = 0; a < m && st == 0; a++)
                for (size_t b = a + 1; b < m && st == 0; b++) {
                    const index_table *ta = &tabs[members[a].d], *tb = &tabs[members[b].d];
                    if (strcmp(ta->rows[members[a].r].cell[ta->c_seed], tb->rows[members[b].r].cell[tb->c_seed]) == 0) {
                        char name[1024];
                        point_name(t, r, name, sizeof name);
                        cli_say("error: point %s: the run of seed %s is in %s and in %s", name,
                                ta->rows[members[a].r].cell[ta->c_seed], dirs[members[a].d], dirs[members[b].d]);
                        st = EXIT_INPUT;
                    }
                }
            if (st != 0)
                break;
            /* the replicates asked for */
            size_t first = pick.count > 0 ? pick.first : 0;
            size_t last = pick.count > 0 ? first + pick.count : m;
            if (last > m || first >= m) {
                char name[1024];
                point_name(t, r, name, sizeof name);
                cli_say("error: --seeds %zu:%zu: point %s has %zu replicates", pick.first, pick.count, name, m);
                st = EXIT_INPUT;
                break;
            }
            memmove(members, members + first, (last - first) * sizeof *members);
            m = last - first;
            ft_trace *tr = calloc(m, sizeof *tr);
            if (tr == NULL) {
                st = EXIT_RUNTIME;
                break;
            }
            for (size_t k = 0; k < m && st == 0; k++) {
                char path[PATH_MAX + 512];
                const index_table *tk = &tabs[members[k].d];
                snprintf(path, sizeof path, "%s/%s", dirs[members[k].d], tk->rows[members[k].r].cell[tk->c_trace]);
                st = read_trace(path, &tr[k]);
                if (st == 0 && pick.taps != UINT64_MAX) {
                    if (tr[k].n < 2 || tr[k].t[tr[k].n - 1] < (double)pick.taps) {
                        cli_say("%s: error: --taps %llu: the trace stops at t = %.0f", path,
                                (unsigned long long)pick.taps, tr[k].n ? tr[k].t[tr[k].n - 1] : 0.0);
                        st = EXIT_INPUT;
                    } else {
                        size_t keep = 0; /* rows with t <= taps */
                        while (keep < tr[k].n && tr[k].t[keep] <= (double)pick.taps)
                            keep++;
                        tr[k].n = keep;
                    }
                }
            }
            point *p = &pt[n_pts];
            p->tab = t;
            p->first_row = r;
            p->width = cell_value(t, r, t->c_width);
            p->height = cell_value(t, r, t->c_height);
            p->w_c = cell_value(t, r, t->c_wc);
            p->wc_star = NAN;
            if (st == 0 && ft_analyze_point(tr, m, &p->pa) != FT_OK) {
                char name[1024];
                point_name(t, r, name, sizeof name);
                cli_say("error: the runs of point %s do not have the same taps", name);
                st = EXIT_INPUT;
            }
            for (size_t k = 0; k < m; k++)
                ft_trace_release(&tr[k]);
            free(tr);
            if (st == 0)
                n_pts++;
        }
    }
    free(row0);
    free(members);
    free(taken);
    index_table t0;
    memset(&t0, 0, sizeof t0);
    const index_table *tp = n_dirs > 0 ? &tabs[0] : &t0;
    index_table t = *tp; /* the columns are the same in every table */
    if (st == 0)
        printf("%zu points from %zu runs\n", n_pts, rows);

    /* F2 per box; F3 over boxes */
    double Ls[256], ws[256], wes[256];
    size_t n_boxes = 0;
    cli_output th;
    memset(&th, 0, sizeof th);
    bool have_boxes = st == 0 && t.c_wc >= 0 && t.c_width >= 0;
    if (have_boxes) {
        st = open_table(&th, out, "thresholds.csv");
        if (st == 0)
            fputs("width,height,points,a,a_err,b,b_err,wc_star,wc_star_err,s,s_err,chi2_dof,note\n", th.f);
    }
    bool *done_box = calloc(n_pts + 1, sizeof *done_box);
    for (size_t p = 0; have_boxes && st == 0 && done_box && p < n_pts; p++) {
        if (done_box[p])
            continue;
        double wc[256], ri[256], re[256];
        size_t n = 0, idx[256];
        int with_err = 1;
        for (size_t q = p; q < n_pts && n < 256; q++)
            if (pt[q].width == pt[p].width && pt[q].height == pt[p].height) {
                done_box[q] = true;
                if (!(isfinite(pt[q].w_c) && pt[q].w_c > 0 && pt[q].pa.f1.converged))
                    continue;
                idx[n] = q;
                wc[n] = pt[q].w_c;
                ri[n] = pt[q].pa.f1.value[0];
                re[n] = pt[q].pa.f1.error[0];
                with_err &= re[n] > 0 && isfinite(re[n]);
                n++;
            }
        ft_fit_result r;
        memset(&r, 0, sizeof r);
        if (n > 4)
            (void)ft_fit_tanh(wc, ri, with_err ? re : NULL, n, &r);
        else
            snprintf(r.message, sizeof r.message, "%zu points with a finite w_c: too few for F2", n);
        fprintf(th.f, "%.17g,%.17g,%zu", pt[p].width, pt[p].height, n);
        for (size_t j = 0; j < 4; j++)
            fmt_or_empty(th.f, &r, j);
        if (r.converged)
            fprintf(th.f, ",%.6g,", r.chi2_dof);
        else
            fputs(",,", th.f);
        for (const char *m = r.message; *m; m++)
            fputc(*m == ',' ? ';' : *m, th.f);
        fputc('\n', th.f);
        char label[96];
        snprintf(label, sizeof label, "F2 L = %g", pt[p].width);
        print_fit(stdout, label, &r);
        if (r.converged && n_boxes < 256) {
            for (size_t k = 0; k < n; k++) {
                pt[idx[k]].wc_star = r.value[2];
                pt[idx[k]].wc_star_err = r.error[2];
            }
            /* boxes with the point's w_c = inf too */
            for (size_t q = p; q < n_pts; q++)
                if (pt[q].width == pt[p].width && pt[q].height == pt[p].height) {
                    pt[q].wc_star = r.value[2];
                    pt[q].wc_star_err = r.error[2];
                }
            Ls[n_boxes] = pt[p].width;
            ws[n_boxes] = r.value[2];
            wes[n_boxes] = r.error[2];
            n_boxes++;
        }
    }
    free(done_box);
    if (have_boxes && th.f != NULL)
        st |= cli_output_close(&th, st == 0);

    FILE *sum = NULL;
    cli_output so;
    memset(&so, 0, sizeof so);
    if (st == 0)
        st = open_table(&so, out, "summary.txt");
    if (st == 0)
        sum = so.f;
    if (sum != NULL) {
        fprintf(sum, "points %zu\nboxes_with_wc_star %zu\n", n_pts, n_boxes);
        ft_fit_result r0, r1;
        memset(&r0, 0, sizeof r0);
        memset(&r1, 0, sizeof r1);
        if (n_boxes >= 2) {
            (void)ft_fit_line(Ls, ws, wes, n_boxes, 1, &r0);
            print_fit(stdout, "F3 w_c* = slope L", &r0);
        }
        if (n_boxes >= 3) {
            (void)ft_fit_line(Ls, ws, wes, n_boxes, 0, &r1);
            print_fit(stdout, "F3 w_c* = intercept + slope L", &r1);
        }
        if (r0.converged)
            fprintf(sum, "F3_slope_origin %.17g\nF3_slope_origin_err %.17g\n", r0.value[0], r0.error[0]);
        if (r1.converged)
            fprintf(sum, "F3_intercept %.17g\nF3_intercept_err %.17g\nF3_slope %.17g\nF3_slope_err %.17g\n",
                    r1.value[0], r1.error[0], r1.value[1], r1.error[1]);
        /* F4: every point with 1 <= w_c / w_c* <= 3 */
        double x[1024], R[1024], Re[1024], h[1024];
        size_t n = 0;
        int with_err = 1;
        for (size_t p = 0; p < n_pts && n < 1024; p++) {
            double xx = pt[p].w_c / pt[p].wc_star;
            if (isfinite(xx) && xx >= 1.0 && xx <= 3.0 && isfinite(pt[p].pa.R_late) && isfinite(pt[p].height)) {
                x[n] = xx;
                R[n] = pt[p].pa.R_late;
                Re[n] = pt[p].pa.R_late_err;
                with_err &= Re[n] > 0 && isfinite(Re[n]);
                h[n] = pt[p].height;
                n++;
            }
        }
        ft_fit_result r4;
        memset(&r4, 0, sizeof r4);
        if (n >= 3) {
            (void)ft_fit_janssen(x, R, with_err ? Re : NULL, n, h, &r4);
            print_fit(stdout, "F4 Janssen", &r4);
        }
        if (r4.converged)
            fprintf(sum, "F4_chi0 %.17g\nF4_chi0_err %.17g\nF4_points %zu\n", r4.value[0], r4.error[0], n);
    }
    if (sum != NULL)
        st |= cli_output_close(&so, true);
    if (st == 0 && n_pts > 0)
        st = write_points(out, pt, n_pts);
    for (size_t p = 0; p < n_pts && st == 0; p++)
        st = write_curves(out, &pt[p]);
    for (size_t p = 0; p < n_pts; p++)
        ft_point_analysis_release(&pt[p].pa);
    free(pt);
    for (size_t d = 0; d < n_dirs; d++)
        free_index(&tabs[d]);
    free(tabs);
    if (st == 0)
        printf("tables in %s: points.csv, thresholds.csv, summary.txt, windows/, mobility/\n", out);
    return st;
}

int ft_cli_fit(int argc, char **argv)
{
    const char *sweeps[64], *out = NULL;
    size_t n_sweeps = 0;
    int first_trace = 0, n_traces = 0;
    subset sub = {0, 0, UINT64_MAX};
    bool has_subset = false;
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--seeds") == 0 || strcmp(argv[i], "--taps") == 0) {
            if (i + 1 >= argc)
                return cli_usage_error("option '%s' needs a value", argv[i]);
            const char *v = argv[++i];
            char *end = NULL;
            has_subset = true;
            if (argv[i - 1][2] == 's') {
                /* FIRST:COUNT, replicates FIRST .. FIRST + COUNT - 1 */
                unsigned long long a = strtoull(v, &end, 10), b = 0;
                bool ok = end != v && *end == ':' && v[0] >= '0' && v[0] <= '9';
                if (ok) {
                    const char *w = end + 1;
                    b = strtoull(w, &end, 10);
                    ok = end != w && *end == '\0' && w[0] >= '0' && w[0] <= '9' && b >= 1 &&
                         a <= 100000 && b <= 100000;
                }
                if (!ok)
                    return cli_usage_error("--seeds %s: expected FIRST:COUNT, e.g. 0:4 (replicates 0 to 3)", v);
                sub.first = (size_t)a;
                sub.count = (size_t)b;
            } else {
                unsigned long long tt = strtoull(v, &end, 10);
                if (end == v || *end != '\0' || v[0] < '0' || v[0] > '9' || tt < 1 || tt > FT_MAX_TAPS)
                    return cli_usage_error("--taps %s: expected a number of taps >= 1", v);
                sub.taps = (uint64_t)tt;
            }
        } else if (strcmp(argv[i], "--sweep") == 0 || strcmp(argv[i], "--out") == 0) {
            if (i + 1 >= argc)
                return cli_usage_error("option '%s' needs a folder", argv[i]);
            if (argv[i][2] == 'o')
                out = argv[++i];
            else if (n_sweeps == 64)
                return cli_usage_error("fit: at most 64 --sweep folders");
            else
                sweeps[n_sweeps++] = argv[++i];
        } else if (argv[i][0] == '-') {
            return cli_usage_error("unknown option '%s' for fit (it takes traces, or --sweep DIR... "
                                   "[--out DIR] [--seeds FIRST:COUNT] [--taps T])", argv[i]);
        } else {
            if (n_traces == 0)
                first_trace = i;
            else if (first_trace + n_traces != i)
                return cli_usage_error("fit: give the traces together");
            n_traces++;
        }
    }
    if ((n_sweeps == 0) == (n_traces == 0))
        return cli_usage_error("fit takes either traces or --sweep DIR (repeated to pool sweeps)");
    if (has_subset && n_sweeps == 0)
        return cli_usage_error("--seeds and --taps need --sweep DIR");
    if (n_sweeps > 0)
        return fit_sweep(sweeps, n_sweeps, out, sub);
    return fit_traces(n_traces, argv + first_trace);
}
