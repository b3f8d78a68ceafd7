/* cmd_fit.c - frictris fit: the paper's analyses (spec/ANALYSIS.md) over
 * traces or over sweep folders (frictris/analysis.h).
 *
 *   frictris fit TRACE...             F1 (and F5) on the seed mean of the traces
 *   frictris fit --sweep DIR [--out OUT] [--seeds FIRST:COUNT] [--taps T]
 *       every point of the sweeps (A1-A3, F1, F5), then per box F2 (w_c*),
 *       over boxes F3 (w_c* against L) and F4 (Janssen); tables in OUT
 *       (default DIR/analysis) and a summary on stdout.
 * The program reads the files (with its caps and messages) and writes the
 * tables; the library computes. */
#include "cmd.h"
#include "util.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define TRACE_MAX_BYTES ((size_t)512 << 20)
#define INDEX_MAX_BYTES ((size_t)256 << 20)
#define MAX_SWEEPS 64

static ft_error parse_trace(const char *text, size_t len, const char *file, const char *base_dir,
                            void *out, ft_diag *diag)
{
    (void)base_dir;
    return ft_trace_parse(text, len, file, out, diag);
}

static int read_trace(const char *path, ft_trace *tr)
{
    return cli_parse_file(path, TRACE_MAX_BYTES, NULL, parse_trace, tr);
}

static ft_error parse_index(const char *text, size_t len, const char *file, const char *base_dir,
                            void *out, ft_diag *diag)
{
    (void)base_dir;
    return ft_sweep_index_parse(text, len, file, out, diag);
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
    ft_error err = st == 0 ? ft_point_analyze(tr, (size_t)n, &pa) : FT_OK;
    if (err != FT_OK) {
        cli_say("error: %s", err == FT_ERR_RANGE ? "the traces do not all have the same taps"
                                                 : ft_error_message(err));
        st = cli_exit_status(err);
    }
    if (st == 0) {
        printf("%d trace%s, %zu taps, %zu log windows%s\n", n, n > 1 ? "s" : "", pa.taps,
               pa.windows, pa.weighted ? " (errors from the seeds' spread)" : "");
        ft_fit_print(&pa.f1, "F1 rho(t)", stdout);
        printf("late (last tenth): rho %.6g +- %.2g, mu %.4g, R %.4g, phi %.4g\n", pa.rho_late,
               pa.rho_late_err, pa.mu_late, pa.R_late, pa.phi_late);
        ft_fit_print(&pa.f5, "F5 mu(rho)", stdout);
        if (fflush(stdout) != 0)
            st = EXIT_RUNTIME;
    }
    ft_point_analysis_clear(&pa);
    for (int i = 0; i < n; i++)
        ft_trace_clear(&tr[i]);
    free(tr);
    return st;
}

/* ------------------------------------------------------------- sweeps */

/* What fit --sweep was given. */
typedef struct fit_args {
    const char *sweeps[MAX_SWEEPS], *out;
    size_t n_sweeps;
    size_t first, count; /* --seeds FIRST:COUNT (count 0: all) */
    uint64_t taps;       /* --taps T (UINT64_MAX: all) */
} fit_args;

/* The trace loader of the analysis: reads DIR/TRACE, cut after --taps. */
typedef struct loader {
    const fit_args *args;
    int status; /* the exit status of a problem already reported */
} loader;

static ft_error load_trace(void *ctx, size_t folder, const char *trace, ft_trace *tr, ft_diag *diag)
{
    (void)diag; /* problems are reported here, with the program's messages */
    loader *ld = ctx;
    char path[PATH_MAX + 512];
    snprintf(path, sizeof path, "%s/%s", ld->args->sweeps[folder], trace);
    ld->status = read_trace(path, tr);
    uint64_t taps = ld->args->taps;
    if (ld->status == 0 && taps != UINT64_MAX) {
        if (tr->n < 2 || tr->t[tr->n - 1] < (double)taps) {
            cli_say("%s: error: --taps %llu: the trace stops at t = %.0f", path,
                    (unsigned long long)taps, tr->n ? tr->t[tr->n - 1] : 0.0);
            ld->status = EXIT_INPUT;
        } else {
            size_t keep = 0; /* the rows with t <= taps */
            while (keep < tr->n && tr->t[keep] <= (double)taps)
                keep++;
            tr->n = keep;
        }
    }
    return ld->status == 0 ? FT_OK : ld->status == EXIT_RUNTIME ? FT_ERR_NOMEM : FT_ERR_RANGE;
}

/* Reads every DIR/index.csv. */
static int read_indexes(const fit_args *fa, ft_sweep_index **idx)
{
    int st = 0;
    for (size_t d = 0; d < fa->n_sweeps && st == 0; d++) {
        char path[PATH_MAX];
        snprintf(path, sizeof path, "%s/index.csv", fa->sweeps[d]);
        st = cli_parse_file(path, INDEX_MAX_BYTES, NULL, parse_index, &idx[d]);
    }
    return st;
}

static int make_dir(const char *path)
{
    if (mkdir(path, 0777) != 0 && errno != EEXIST) {
        cli_say("%s: error: cannot create the folder: %s", path, strerror(errno));
        return EXIT_INPUT;
    }
    return 0;
}

/* OUT, OUT/windows and OUT/mobility. */
static int make_out_dirs(const char *out)
{
    char sub[PATH_MAX + 16];
    int st = make_dir(out);
    snprintf(sub, sizeof sub, "%s/windows", out);
    if (st == 0)
        st = make_dir(sub);
    snprintf(sub, sizeof sub, "%s/mobility", out);
    if (st == 0)
        st = make_dir(sub);
    return st;
}

/* --seeds FIRST:COUNT: every point has the replicates asked for. */
static int check_seeds(const ft_sweep_analysis *a, const fit_args *fa)
{
    for (size_t p = 0; fa->count > 0 && p < ft_sweep_analysis_points(a); p++) {
        size_t m = ft_sweep_analysis_replicates(a, p);
        if (fa->first + fa->count > m || fa->first >= m) {
            char name[1024];
            ft_sweep_analysis_point_name(a, p, name, sizeof name);
            cli_say("error: --seeds %zu:%zu: point %s has %zu replicates", fa->first, fa->count,
                    name, m);
            return EXIT_INPUT;
        }
    }
    return 0;
}

/* A table written through a temporary, by one of the analysis's writers. */
static int write_table(const char *out, const char *name, const ft_sweep_analysis *a, size_t p,
                       ft_error (*write)(const ft_sweep_analysis *, FILE *),
                       ft_error (*write_point)(const ft_sweep_analysis *, size_t, FILE *))
{
    cli_output o;
    int st = cli_output_open_in(&o, out, name, "fit");
    if (st != 0)
        return st;
    (void)(write ? write(a, o.f) : write_point(a, p, o.f)); /* errors show when closing */
    return cli_output_close(&o, true);
}

/* The tables and the summary on stdout (spec/ANALYSIS.md, `frictris fit`). */
static int write_tables(const ft_sweep_analysis *a, const char *out)
{
    printf("%zu points from %zu runs\n", ft_sweep_analysis_points(a), ft_sweep_analysis_runs(a));
    int st = 0;
    if (ft_sweep_analysis_has_boxes(a)) {
        st = write_table(out, "thresholds.csv", a, 0, ft_sweep_analysis_write_thresholds, NULL);
        if (st == 0)
            ft_sweep_analysis_print_boxes(a, stdout);
    }
    if (st == 0) {
        st = write_table(out, "summary.txt", a, 0, ft_sweep_analysis_write_summary, NULL);
        if (st == 0)
            ft_sweep_analysis_print_summary(a, stdout);
    }
    size_t n = ft_sweep_analysis_points(a);
    if (st == 0 && n > 0)
        st = write_table(out, "points.csv", a, 0, ft_sweep_analysis_write_points, NULL);
    for (size_t p = 0; p < n && st == 0; p++) {
        char name[1024], file[1200];
        ft_sweep_analysis_point_name(a, p, name, sizeof name);
        snprintf(file, sizeof file, "windows/%s.csv", name);
        st = write_table(out, file, a, p, NULL, ft_sweep_analysis_write_windows);
        snprintf(file, sizeof file, "mobility/%s.csv", name);
        if (st == 0)
            st = write_table(out, file, a, p, NULL, ft_sweep_analysis_write_mobility);
    }
    if (st == 0)
        printf("tables in %s: points.csv, thresholds.csv, summary.txt, windows/, mobility/\n", out);
    return st;
}

static int fit_sweep(const fit_args *fa)
{
    ft_sweep_index *idx[MAX_SWEEPS] = {NULL};
    ft_sweep_analysis *a = NULL;
    ft_diag diag;
    int st = read_indexes(fa, idx);
    if (st == 0 && ft_sweep_analysis_new((const ft_sweep_index *const *)idx, fa->sweeps,
                                         fa->n_sweeps, &a, &diag) != FT_OK)
        st = cli_report(&diag);
    char out[PATH_MAX];
    if (fa->out != NULL)
        snprintf(out, sizeof out, "%s", fa->out);
    else
        snprintf(out, sizeof out, "%.*s/analysis", PATH_MAX - 16, fa->sweeps[0]);
    if (st == 0)
        st = make_out_dirs(out);
    if (st == 0)
        st = check_seeds(a, fa);
    loader ld = {fa, 0};
    if (st == 0 && ft_sweep_analysis_run(a, fa->first, fa->count, load_trace, &ld, &diag) != FT_OK)
        st = ld.status != 0 ? ld.status : cli_report(&diag);
    if (st == 0)
        st = write_tables(a, out);
    ft_sweep_analysis_free(a);
    for (size_t d = 0; d < fa->n_sweeps; d++)
        ft_sweep_index_free(idx[d]);
    return st;
}

/* ------------------------------------------------------------ options */

/* --seeds FIRST:COUNT, replicates FIRST .. FIRST + COUNT - 1. */
static int parse_seeds(const char *v, fit_args *fa)
{
    char *end = NULL;
    unsigned long long a = strtoull(v, &end, 10), b = 0;
    bool ok = end != v && *end == ':' && v[0] >= '0' && v[0] <= '9';
    if (ok) {
        const char *w = end + 1;
        b = strtoull(w, &end, 10);
        ok = end != w && *end == '\0' && w[0] >= '0' && w[0] <= '9' && b >= 1 && a <= 100000 &&
             b <= 100000;
    }
    if (!ok)
        return cli_usage_error("--seeds %s: expected FIRST:COUNT, e.g. 0:4 (replicates 0 to 3)", v);
    fa->first = (size_t)a;
    fa->count = (size_t)b;
    return 0;
}

static int parse_taps(const char *v, fit_args *fa)
{
    char *end = NULL;
    unsigned long long tt = strtoull(v, &end, 10);
    if (end == v || *end != '\0' || v[0] < '0' || v[0] > '9' || tt < 1 || tt > FT_MAX_TAPS)
        return cli_usage_error("--taps %s: expected a number of taps >= 1", v);
    fa->taps = (uint64_t)tt;
    return 0;
}

/* One option with its value (argv[*i] the option; *i moves to the value). */
static int parse_option(int argc, char **argv, int *i, fit_args *fa, bool *subset)
{
    const char *opt = argv[*i];
    bool seeds_or_taps = strcmp(opt, "--seeds") == 0 || strcmp(opt, "--taps") == 0;
    if (*i + 1 >= argc)
        return cli_usage_error(
            seeds_or_taps ? "option '%s' needs a value" : "option '%s' needs a folder", opt);
    const char *v = argv[++*i];
    if (seeds_or_taps) {
        *subset = true;
        return opt[2] == 's' ? parse_seeds(v, fa) : parse_taps(v, fa);
    }
    if (opt[2] == 'o')
        fa->out = v;
    else if (fa->n_sweeps == MAX_SWEEPS)
        return cli_usage_error("fit: at most 64 --sweep folders");
    else
        fa->sweeps[fa->n_sweeps++] = v;
    return 0;
}

int cmd_fit(int argc, char **argv)
{
    fit_args fa;
    memset(&fa, 0, sizeof fa);
    fa.taps = UINT64_MAX;
    int first_trace = 0, n_traces = 0, st = 0;
    bool subset = false;
    for (int i = 2; i < argc && st == 0; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--seeds") == 0 || strcmp(a, "--taps") == 0 || strcmp(a, "--sweep") == 0 ||
            strcmp(a, "--out") == 0) {
            st = parse_option(argc, argv, &i, &fa, &subset);
        } else if (a[0] == '-') {
            return cli_usage_error("unknown option '%s' for fit (it takes traces, or --sweep "
                                   "DIR... [--out DIR] [--seeds FIRST:COUNT] [--taps T])",
                                   a);
        } else {
            if (n_traces == 0)
                first_trace = i;
            else if (first_trace + n_traces != i)
                return cli_usage_error("fit: give the traces together");
            n_traces++;
        }
    }
    if (st != 0)
        return st;
    if ((fa.n_sweeps == 0) == (n_traces == 0))
        return cli_usage_error("fit takes either traces or --sweep DIR (repeated to pool sweeps)");
    if (subset && fa.n_sweeps == 0)
        return cli_usage_error("--seeds and --taps need --sweep DIR");
    if (fa.n_sweeps > 0)
        return fit_sweep(&fa);
    return fit_traces(n_traces, argv + first_trace);
}
