/* cmd_fit.c - frictris fit: the paper's analyses (spec/ANALYSIS.md) over
 * traces or over sweep folders (frictris/analysis.h).
 *
 *   frictris fit TRACE...             F1 (and F5) on the seed mean of the traces
 *   frictris fit --sweep DIR [--out OUT] [--seeds FIRST:COUNT] [--taps T]
 *                [--bootstrap B [--bootstrap-seed SEED]] [--mobility-study RESAMPLES [-j N]]
 *       every point of the sweeps (A1-A3, F1, F5), then per box F2 (w_c*),
 *       over boxes F3 (w_c* against L) and F4 (Janssen); tables in OUT
 *       (default DIR/analysis) and a summary on stdout.
 * The program reads the files (with its caps and messages) and writes the
 * tables; the library computes. */
#include "cmd.h"
#include "spawn.h"
#include "sweepdir.h"
#include "util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#define INDEX_MAX_BYTES ((size_t)256 << 20)
#define MAX_SWEEPS 64

/* A trace read as a stream (no cap on its size: 40 bytes a row). */
static int feed_trace(void *ctx, const char *bytes, size_t n)
{
    ft_diag diag;
    ft_error err = ft_trace_reader_feed(ctx, bytes, n, &diag);
    return err == FT_OK ? 0 : cli_report(&diag);
}

static int read_trace(const char *path, ft_trace *tr)
{
    memset(tr, 0, sizeof *tr);
    ft_trace_reader *r = NULL;
    if (ft_trace_reader_new(path, &r) != FT_OK) {
        cli_say("%s: error: out of memory", path);
        return EXIT_RUNTIME;
    }
    int st = cli_stream_file(path, NULL, feed_trace, r);
    ft_diag diag;
    if (st == 0 && ft_trace_reader_finish(r, tr, &diag) != FT_OK)
        st = cli_report(&diag);
    ft_trace_reader_free(r);
    if (st == 0 && isnan(tr->rho[0])) { /* every analysis is of rho(t) */
        cli_say("%s: error: the trace has no rho column: the fits need rho (the scene's record "
                "must list it)",
                path);
        ft_trace_clear(tr);
        st = EXIT_INPUT;
    }
    return st;
}

static ft_error parse_index(const char *text, size_t len, const char *file, const char *base_dir,
                            void *out, ft_diag *diag)
{
    (void)base_dir;
    return ft_sweep_index_parse(text, len, file, out, diag);
}

/* ------------------------------------------------------------ traces */

/* A2's late means; an error bar only with replicates, and "not recorded"
 * for a column the traces lack (never "nan"). */
static void print_late(const ft_point_analysis *pa)
{
    printf("late (last tenth): rho %.6g", pa->rho_late);
    if (isfinite(pa->rho_late_err))
        printf(" +- %.2g", pa->rho_late_err);
    const char *names[3] = {"mu", "R", "phi"};
    const double values[3] = {pa->mu_late, pa->R_late, pa->phi_late};
    for (int k = 0; k < 3; k++) {
        if (isnan(values[k]))
            printf(", %s not recorded", names[k]);
        else
            printf(", %s %.4g", names[k], values[k]);
    }
    putchar('\n');
}

static int fit_traces(int n, char **paths)
{
    ft_trace *tr = calloc((size_t)n, sizeof *tr);
    if (tr == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    int st = 0;
    for (int i = 0; i < n && st == 0; i++) {
        struct stat si, sj;
        for (int j = 0; j < i && st == 0; j++)
            if (stat(paths[i], &si) == 0 && stat(paths[j], &sj) == 0 && si.st_dev == sj.st_dev &&
                si.st_ino == sj.st_ino) {
                /* one replicate counted twice would shrink every error bar */
                cli_say("%s: error: the same trace as %s: give each replicate once", paths[i],
                        paths[j]);
                st = EXIT_INPUT;
            }
        if (st == 0)
            st = read_trace(paths[i], &tr[i]);
        if (st == 0 && tr[i].n != tr[0].n) {
            /* pooled replicates share one t axis (ANALYSIS.md A1) */
            cli_say("%s: error: %zu taps, but %s has %zu: the traces of one point must have the "
                    "same taps",
                    paths[i], tr[i].n - 1, paths[0], tr[0].n - 1);
            st = EXIT_INPUT;
        }
    }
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
        ft_fit_print(&pa.f8, "F8 rho(t) stretched", stdout);
        print_late(&pa);
        printf("A5: drift over the last half %.3g", pa.drift);
        if (isfinite(pa.drift_err))
            printf(" +- %.2g", pa.drift_err);
        printf(", %s; rho_inf (%s)", pa.saturated ? "saturated" : "not saturated",
               ft_rho_inf_rule_name(pa.rule));
        if (isfinite(pa.rho_inf))
            printf(" = %.6g%s%.2g\n", pa.rho_inf, isfinite(pa.rho_inf_err) ? " +- " : "",
                   isfinite(pa.rho_inf_err) ? pa.rho_inf_err : 0.0);
        else
            printf(" not known: at least %.6g\n", pa.rho_late);
        ft_fit_print(&pa.f5, "F5 mu(rho)", stdout); /* a write error: cli_stdout_finish */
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
    size_t first, count;     /* --seeds FIRST:COUNT (count 0: all) */
    uint64_t taps;           /* --taps T (UINT64_MAX: all) */
    bool seeds_given;        /* --seeds was given */
    size_t resamples;        /* --mobility-study RESAMPLES (0: no study) */
    size_t boot;             /* --bootstrap B (0: none; A6) */
    unsigned long boot_seed; /* --bootstrap-seed (0: not given, 1) */
    size_t jobs;             /* -j N: processes of the study (0: not given, 1) */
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
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", ld->args->sweeps[folder], trace);
    ld->status = cli_path_check(path, "a trace of an index");
    if (ld->status == 0)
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

/* A library error reported: its diagnostic, or (an allocation that failed
 * before one was set) the error's message. */
static int report_error(ft_error err, const ft_diag *diag)
{
    if (diag->code != FT_OK)
        return cli_report(diag);
    cli_say("error: %s", ft_error_message(err));
    return cli_exit_status(err);
}

/* The file DIR/PATH (a run's trace or map, named in the index) matches
 * what the manifest records; else a message naming the run. */
static int check_run_file(const char *dir, const char *path, const char *what,
                          const ft_manifest_file *want, const char *name)
{
    char full[2 * PATH_MAX];
    snprintf(full, sizeof full, "%s/%s", dir, path);
    int st = cli_path_check(full, "a path of an index");
    if (st != 0)
        return st;
    ft_manifest_file got;
    int sum = sweepdir_file_sum(full, &got);
    if (sum != 0) {
        cli_say("%s: error: run %s: its %s %s", dir, name, what,
                sum == -2         ? "is not a regular file"
                : errno == ENOENT ? "is missing"
                                  : strerror(errno));
        return EXIT_INPUT;
    }
    if (got.size != want->size || got.sum != want->sum) {
        cli_say("%s: error: run %s: its %s does not match the manifest (%llu bytes, the manifest "
                "says %llu%s)",
                dir, name, what, (unsigned long long)got.size, (unsigned long long)want->size,
                got.size == want->size ? ", another checksum" : "");
        return EXIT_INPUT;
    }
    return 0;
}

/* The first line where the texts a (the index) and b (the one expected)
 * differ, from 1, and b's line there (or "" past its end) into want. */
static size_t first_line_apart(const char *a, size_t alen, const char *b, size_t blen, char *want,
                               size_t size)
{
    size_t line = 1, i = 0;
    for (; i < alen && i < blen && a[i] == b[i]; i++)
        line += a[i] == '\n';
    size_t start = i;
    while (start > 0 && b[start - 1] != '\n')
        start--;
    const char *nl = start < blen ? memchr(b + start, '\n', blen - start) : NULL;
    size_t n = start < blen ? (nl ? (size_t)(nl - b) : blen) - start : 0;
    snprintf(want, size, "%.*s", (int)(n > 200 ? 200 : n), b + start);
    return line;
}

/* The index path is the one the sweep the manifest m records writes: the
 * same header, every run's values and files, each run once, in order. */
static int check_index_text(const char *dir, const char *path, const ft_manifest *m)
{
    char file[PATH_MAX + 16], *want = NULL, *text = NULL;
    size_t want_len = 0, len = 0;
    snprintf(file, sizeof file, "%s/manifest", dir);
    const char *sweep_text = ft_manifest_sweep(m);
    ft_sweep *sw = NULL;
    ft_diag diag;
    ft_error err = ft_sweep_parse(sweep_text, strlen(sweep_text), file, NULL, &sw, &diag);
    if (err != FT_OK) {
        cli_say("%s: error: its sweep does not read back: %s", file, diag.text);
        return cli_exit_status(err);
    }
    int st = sweepdir_check_listed(dir, m, sw);
    FILE *mem = st == 0 ? open_memstream(&want, &want_len) : NULL;
    if (st == 0 && (mem == NULL || ft_sweep_index_write(sw, mem) != FT_OK || fclose(mem) != 0)) {
        cli_say("error: out of memory");
        st = EXIT_RUNTIME;
    }
    ft_sweep_free(sw);
    if (st == 0)
        st = cli_read_file(path, INDEX_MAX_BYTES, NULL, &text, &len);
    if (st == 0 && (len != want_len || memcmp(text, want, len) != 0)) {
        char line[256];
        size_t k = first_line_apart(text, len, want, want_len, line, sizeof line);
        if (line[0] != '\0')
            cli_say("%s:%zu:1: error: not the index of the runs its manifest records (its sweep "
                    "gives: %s)",
                    path, k, line);
        else
            cli_say("%s:%zu:1: error: not the index of the runs its manifest records (a line "
                    "more than its sweep's runs)",
                    path, k);
        st = EXIT_INPUT;
    }
    free(text);
    free(want);
    return st;
}

/* The folder dir against its manifest: the index as its sweep wrote it
 * (the manifest's index line, and the index its sweep text gives), every
 * run it lists finished, its files as the manifest records them. */
static int check_folder(const char *dir, const ft_sweep_index *idx)
{
    ft_manifest *m = NULL;
    int st = sweepdir_read_manifest(dir, &m);
    if (st == 0 && m == NULL) {
        cli_say("%s: error: not a sweep folder (it has no manifest)", dir);
        st = EXIT_INPUT;
    }
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/index.csv", dir);
    ft_manifest_file f;
    if (st == 0 && (sweepdir_file_sum(path, &f) != 0 || f.size != ft_manifest_index(m).size ||
                    f.sum != ft_manifest_index(m).sum)) {
        cli_say("%s: error: does not match the folder's manifest (changed after its sweep wrote "
                "it)",
                path);
        st = EXIT_INPUT;
    }
    int c_path[2] = {ft_sweep_index_find(idx, "trace"), ft_sweep_index_find(idx, "map")};
    for (size_t r = 0; st == 0 && r < ft_sweep_index_rows(idx); r++)
        for (int k = 0; k < 2 && st == 0; k++) { /* the one validator of paths */
            char full[2 * PATH_MAX];
            if (c_path[k] >= 0)
                snprintf(full, sizeof full, "%s/%s", dir,
                         ft_sweep_index_cell(idx, r, (size_t)c_path[k]));
            if (c_path[k] >= 0)
                st = cli_path_check(full, "a path of an index");
        }
    if (st == 0)
        st = check_index_text(dir, path, m);
    int c_trace = ft_sweep_index_find(idx, "trace"), c_map = ft_sweep_index_find(idx, "map");
    for (size_t r = 0; st == 0 && r < ft_sweep_index_rows(idx); r++) {
        const char *trace = ft_sweep_index_cell(idx, r, (size_t)c_trace);
        char name[FT_SWEEP_NAME_MAX + 1] = "";
        size_t n = strlen(trace);
        if (n > 9 && n - 9 <= FT_SWEEP_NAME_MAX && strncmp(trace, "runs/", 5) == 0 &&
            strcmp(trace + n - 4, ".csv") == 0)
            snprintf(name, sizeof name, "%.*s", (int)(n - 9), trace + 5);
        const ft_manifest_run *e = name[0] ? ft_manifest_find(m, name) : NULL;
        if (e == NULL) {
            size_t unfinished = 0;
            for (size_t q = r; q < ft_sweep_index_rows(idx); q++) {
                const char *t = ft_sweep_index_cell(idx, q, (size_t)c_trace);
                size_t k = strlen(t);
                char nm[FT_SWEEP_NAME_MAX + 1] = "";
                if (k > 9 && k - 9 <= FT_SWEEP_NAME_MAX)
                    snprintf(nm, sizeof nm, "%.*s", (int)(k - 9), t + 5);
                unfinished += ft_manifest_find(m, nm) == NULL;
            }
            cli_say("%s: error: run %s is not finished (%zu of the %zu runs are not): finish the "
                    "sweep first",
                    dir, name[0] ? name : trace, unfinished, ft_sweep_index_rows(idx));
            st = EXIT_INPUT;
            break;
        }
        st = check_run_file(dir, trace, "trace", &e->trace, name);
        if (st == 0 && c_map >= 0) {
            if (!e->has_map) {
                cli_say("%s: error: run %s: the manifest lists no map", dir, name);
                st = EXIT_INPUT;
            } else {
                st = check_run_file(dir, ft_sweep_index_cell(idx, r, (size_t)c_map), "map", &e->map,
                                    name);
            }
        }
    }
    ft_manifest_free(m);
    return st;
}

/* Reads every DIR/index.csv, each folder locked shared (lock[d]), and
 * checks the folder against its manifest. */
static int read_indexes(const fit_args *fa, ft_sweep_index **idx, sweepdir_lock *lock)
{
    int st = 0;
    for (size_t d = 0; d < fa->n_sweeps && st == 0; d++) {
        const char *dir = fa->sweeps[d];
        if ((st = cli_path_check(dir, "option '--sweep'")) != 0)
            break;
        char path[PATH_MAX];
        struct stat sb;
        snprintf(path, sizeof path, "%s/lock", dir);
        if (stat(dir, &sb) == 0 && !S_ISDIR(sb.st_mode)) {
            cli_say("%s: error: not a sweep folder (a file, not a folder)", dir);
            st = EXIT_INPUT;
        } else if (stat(dir, &sb) == 0 && (st = sweepdir_check_runs_folder(dir)) == 0) {
            st = sweepdir_lock_take(&lock[d], path, dir, false, false,
                                    "fit it when its sweep has ended");
        }
        snprintf(path, sizeof path, "%s/index.csv", dir);
        char why[300];
        int fd = st == 0 ? cli_open_regular(path, O_NOFOLLOW, NULL, why, sizeof why) : -1;
        if (st == 0 && fd < 0 && errno != ENOENT) { /* ENOENT: as cli_parse_file says it */
            st = cli_errno_status(errno);           /* EMFILE: the machine's, 1 */
            cli_say("%s: error: %s", path, why);
        }
        if (fd >= 0)
            close(fd);
        if (st == 0)
            st = cli_parse_file(path, INDEX_MAX_BYTES, NULL, parse_index, &idx[d]);
        struct stat other;
        for (size_t e = 0; e < d && st == 0; e++)
            if (stat(dir, &sb) == 0 && stat(fa->sweeps[e], &other) == 0 &&
                sb.st_dev == other.st_dev && sb.st_ino == other.st_ino) {
                /* its runs pooled twice would shrink every error bar */
                cli_say("%s: error: the same sweep folder as %s: give each once", dir,
                        fa->sweeps[e]);
                st = EXIT_INPUT;
            }
        if (st == 0 && ft_sweep_index_rows(idx[d]) == 0) {
            cli_say("%s: error: no finished runs (its index lists none)", dir);
            st = EXIT_INPUT;
        }
        if (st == 0)
            st = check_folder(dir, idx[d]);
    }
    return st;
}

/* OUT as found: absent, empty, or the tables of an earlier fit (which the
 * new ones replace whole); anything else is refused. */
static int check_out(const char *out)
{
    static const char *const ours[] = {
        "points.csv", "thresholds.csv",     "summary.txt", "walls.csv", "walls_at_threshold.csv",
        "laws.csv",   "mobility-study.csv", "windows",     "mobility",  ".",
        ".."};
    struct stat sb;
    if (stat(out, &sb) != 0)
        return 0;
    DIR *d = S_ISDIR(sb.st_mode) ? opendir(out) : NULL;
    bool foreign = d == NULL;
    struct dirent *e;
    while (d != NULL && !foreign && (e = readdir(d)) != NULL) {
        foreign = true;
        for (size_t k = 0; k < sizeof ours / sizeof ours[0]; k++)
            foreign &= strcmp(e->d_name, ours[k]) != 0;
    }
    if (d != NULL)
        closedir(d);
    if (foreign) {
        cli_say("%s: error: %s: give another --out", out,
                S_ISDIR(sb.st_mode) ? "not empty, and not the tables of frictris fit"
                                    : "exists and is not a folder");
        return EXIT_INPUT;
    }
    return 0;
}

/* The folder tmp beside out, with windows/ and mobility/ (the sweep
 * folders read are never taken for a dead attempt's). */
static int make_out_dirs(const char *out, const fit_args *fa, char *tmp, size_t size)
{
    int st = sweepdir_temp_folder(out, fa->sweeps, fa->n_sweeps, tmp, size);
    if (st != 0)
        return st; /* reported */
    static const char *const subs[] = {"windows", "mobility"};
    for (size_t k = 0; k < 2; k++) {
        char sub[PATH_MAX + 64];
        snprintf(sub, sizeof sub, "%s/%s", tmp, subs[k]);
        if (mkdir(sub, 0777) != 0) {
            int saved = errno;
            cli_say("%s: error: cannot create the folder: %s", sub, strerror(saved));
            sweepdir_remove_folder(tmp);
            return cli_errno_status(saved);
        }
    }
    return 0;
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
    if (st == 0 && n > 0)
        st = write_table(out, "walls.csv", a, 0, ft_sweep_analysis_write_walls, NULL);
    if (st == 0 && n > 0)
        st = write_table(out, "laws.csv", a, 0, ft_sweep_analysis_write_laws, NULL);
    if (st == 0 && ft_sweep_analysis_has_boxes(a))
        st = write_table(out, "walls_at_threshold.csv", a, 0,
                         ft_sweep_analysis_write_walls_at_threshold, NULL);
    for (size_t p = 0; p < n && st == 0; p++) {
        char name[1024], file[1200];
        ft_sweep_analysis_point_name(a, p, name, sizeof name);
        snprintf(file, sizeof file, "windows/%s.csv", name);
        st = write_table(out, file, a, p, NULL, ft_sweep_analysis_write_windows);
        snprintf(file, sizeof file, "mobility/%s.csv", name);
        if (st == 0)
            st = write_table(out, file, a, p, NULL, ft_sweep_analysis_write_mobility);
    }
    return st;
}

/* The study of the points p = part, part + parts, ... into est. */
static int study_part(const ft_sweep_analysis *a, const fit_args *fa, loader *ld, size_t part,
                      size_t parts, ft_mobility_estimate *est)
{
    const ft_mobility_choice *ch;
    size_t nc = ft_mobility_choices(&ch), np = ft_sweep_analysis_points(a);
    ft_diag diag;
    for (size_t p = part; p < np; p += parts) {
        ft_error err = ft_sweep_analysis_mobility_study(a, p, fa->first, fa->count, ch, nc,
                                                        fa->resamples, 1 + (unsigned long)p,
                                                        load_trace, ld, est + p * nc, &diag);
        if (err != FT_OK)
            return ld->status != 0 ? ld->status : report_error(err, &diag);
    }
    return 0;
}

/* Child `part` of the study: its estimates written whole to fd (the same
 * program, so the bytes are the parent's structures), then its status. */
static int study_child(const ft_sweep_analysis *a, const fit_args *fa, loader *ld, size_t part,
                       size_t parts, ft_mobility_estimate *est, size_t n, int fd)
{
    int st = study_part(a, fa, ld, part, parts, est);
    const char *b = (const char *)est;
    for (size_t done = 0, size = n * sizeof *est; st == 0 && done < size;) {
        ssize_t w = write(fd, b + done, size - done);
        if (w > 0) {
            done += (size_t)w;
        } else if (w == 0 || errno != EINTR) {
            cli_say("error: a process of the mobility study cannot pass its results back: %s",
                    strerror(errno));
            st = EXIT_RUNTIME;
        }
    }
    close(fd);
    return st;
}

/* Reads child part's estimates from fd and keeps its points' rows. */
static int study_collect(int fd, pid_t pid, size_t part, size_t parts, size_t nc,
                         ft_mobility_estimate *est, ft_mobility_estimate *scratch, size_t n)
{
    char *b = (char *)scratch;
    size_t size = n * sizeof *scratch, done = 0;
    for (ssize_t r; done < size && (r = read(fd, b + done, size - done)) != 0;)
        if (r > 0)
            done += (size_t)r;
        else if (errno != EINTR)
            break;
    close(fd);
    int status = 0;
    (void)cli_wait(pid, &status, 0);
    int st = WIFEXITED(status) ? WEXITSTATUS(status) : EXIT_RUNTIME;
    if (WIFSIGNALED(status))
        cli_say("error: a process of the mobility study was killed by signal %d (%s)",
                WTERMSIG(status), strsignal(WTERMSIG(status)));
    else if (st == 0 && done != size) {
        cli_say("error: a process of the mobility study ended without its results");
        st = EXIT_RUNTIME;
    }
    for (size_t p = part; st == 0 && p * nc < n; p += parts)
        memcpy(est + p * nc, scratch + p * nc, nc * sizeof *est);
    return st;
}

/* The study in -j processes (fork: GSL's handler is process-wide, so the
 * points are split between processes, not threads). */
static int study_parallel(const ft_sweep_analysis *a, const fit_args *fa, loader *ld, size_t parts,
                          ft_mobility_estimate *est, size_t n, size_t nc)
{
    ft_mobility_estimate *scratch = calloc(n + 1, sizeof *scratch);
    int fds[64];
    pid_t pids[64];
    size_t started = 0;
    int st = scratch == NULL ? EXIT_RUNTIME : 0;
    for (; st == 0 && started < parts; started++) {
        int pipefd[2] = {-1, -1};
        if (pipe(pipefd) != 0 || (pids[started] = cli_fork(false)) < 0) {
            cli_say("error: cannot start a process: %s", strerror(errno));
            if (pipefd[0] >= 0)
                close(pipefd[0]), close(pipefd[1]);
            st = EXIT_RUNTIME;
            break;
        }
        if (pids[started] == 0) {
            close(pipefd[0]);
            for (size_t k = 0; k < started; k++)
                close(fds[k]);
            /* exit, not _exit: gcov writes its counts at exit */
            exit(study_child(a, fa, ld, started, parts, scratch, n, pipefd[1]));
        }
        close(pipefd[1]);
        fds[started] = pipefd[0];
    }
    for (size_t k = 0; k < started; k++) {
        int s = study_collect(fds[k], pids[k], k, parts, nc, est, scratch, n);
        st = st != 0 ? st : s;
    }
    free(scratch);
    return st;
}

/* F6 (--mobility-study): every choice on every point, point p's bootstrap
 * drawn from seed 1 + p, into OUT/mobility-study.csv. */
static int mobility_study(const ft_sweep_analysis *a, const fit_args *fa, loader *ld,
                          const char *out)
{
    const ft_mobility_choice *ch;
    size_t nc = ft_mobility_choices(&ch), np = ft_sweep_analysis_points(a);
    ft_mobility_estimate *est = calloc(np * nc + 1, sizeof *est);
    if (est == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    size_t parts = fa->jobs > np ? np : fa->jobs;
    int st = parts > 1 ? study_parallel(a, fa, ld, parts, est, np * nc, nc)
                       : study_part(a, fa, ld, 0, 1, est);
    cli_output o;
    if (st == 0 && (st = cli_output_open_in(&o, out, "mobility-study.csv", "fit")) == 0) {
        (void)ft_sweep_analysis_write_mobility_study(a, ch, nc, est, fa->resamples, o.f);
        st = cli_output_close(&o, true);
    }
    free(est);
    return st;
}

static int fit_sweep(const fit_args *fa)
{
    ft_sweep_index *idx[MAX_SWEEPS] = {NULL};
    sweepdir_lock lock[MAX_SWEEPS], out_lock = {.fd = -1};
    for (size_t d = 0; d < MAX_SWEEPS; d++)
        lock[d].fd = -1;
    ft_sweep_analysis *a = NULL;
    ft_diag diag;
    ft_diag_clear(&diag);
    int st = fa->out != NULL ? cli_path_check(fa->out, "option '--out'") : 0;
    char out[PATH_MAX], tmp[PATH_MAX + 32], lock_path[PATH_MAX + 8], given[PATH_MAX];
    if (fa->out != NULL)
        snprintf(given, sizeof given, "%s", fa->out);
    else
        snprintf(given, sizeof given, "%.*s/analysis", PATH_MAX - 16, fa->sweeps[0]);
    /* OUT/ as OUT, a link as the folder it points to: before any work */
    if (st == 0)
        st = sweepdir_out_folder(given, out, sizeof out);
    if (st == 0)
        st = read_indexes(fa, idx, lock);
    ft_error err = FT_OK;
    if (st == 0 && (err = ft_sweep_analysis_new((const ft_sweep_index *const *)idx, fa->sweeps,
                                                fa->n_sweeps, &a, &diag)) != FT_OK)
        st = report_error(err, &diag);
    if (st == 0)
        st = check_seeds(a, fa);
    /* the tables are built in a folder beside OUT, which replaces OUT whole
     * when they are complete: a failure leaves OUT as it was */
    snprintf(lock_path, sizeof lock_path, "%s.lock", out);
    if (st == 0)
        st = sweepdir_lock_take(&out_lock, lock_path, out, true, false,
                                "run this again when it has ended");
    if (st == 0)
        st = check_out(out);
    bool made = false;
    if (st == 0)
        made = (st = make_out_dirs(out, fa, tmp, sizeof tmp)) == 0;
    loader ld = {fa, 0};
    ft_diag_clear(&diag);
    if (st == 0 &&
        (err = ft_sweep_analysis_run(a, fa->first, fa->count, load_trace, &ld, &diag)) != FT_OK)
        st = ld.status != 0 ? ld.status : report_error(err, &diag);
    if (st == 0 && fa->boot > 0 &&
        (err = ft_sweep_analysis_bootstrap(a, fa->boot, fa->boot_seed ? fa->boot_seed : 1,
                                           &diag)) != FT_OK)
        st = report_error(err, &diag);
    if (st == 0)
        st = write_tables(a, tmp);
    if (st == 0 && fa->resamples > 0)
        st = mobility_study(a, fa, &ld, tmp);
    if (st == 0) {
        made = false;
        st = sweepdir_install_folder(tmp, out);
    }
    if (made)
        sweepdir_remove_folder(tmp);
    if (st == 0)
        printf("tables in %s: points.csv, walls.csv, laws.csv, %ssummary.txt, windows/, "
               "mobility/%s\n",
               given,
               ft_sweep_analysis_has_boxes(a) ? "thresholds.csv, walls_at_threshold.csv, " : "",
               fa->resamples > 0 ? ", mobility-study.csv" : "");
    sweepdir_lock_release(&out_lock);
    ft_sweep_analysis_free(a);
    for (size_t d = 0; d < fa->n_sweeps; d++) {
        ft_sweep_index_free(idx[d]);
        sweepdir_lock_release(&lock[d]);
    }
    return st;
}

/* ------------------------------------------------------------ options */

/* --seeds FIRST:COUNT, replicates FIRST .. FIRST + COUNT - 1. */
static int parse_seeds(const char *v, fit_args *fa)
{
    const char *colon = strchr(v, ':');
    uint64_t a = 0, b = 0;
    enum { SEEDS_MAX = 100000 }; /* as a sweep's seeds (FORMATS.md section 8) */
    bool ok = colon != NULL && cli_parse_uint(v, (size_t)(colon - v), 0, SEEDS_MAX, &a) &&
              cli_parse_uint(colon + 1, strlen(colon + 1), 1, SEEDS_MAX, &b);
    if (!ok)
        return cli_usage_error("--seeds %s: expected FIRST:COUNT, FIRST in [0, %d] and COUNT in "
                               "[1, %d], e.g. 0:4 (replicates 0 to 3)",
                               v, SEEDS_MAX, SEEDS_MAX);
    fa->first = (size_t)a;
    fa->count = (size_t)b;
    return 0;
}

static int parse_resamples(const char *v, fit_args *fa)
{
    uint64_t r = 0;
    if (!cli_parse_uint(v, strlen(v), 2, 100000, &r))
        return cli_usage_error(
            "--mobility-study %s: expected a number of bootstrap resamples in [2, 100000]", v);
    fa->resamples = (size_t)r;
    return 0;
}

/* --bootstrap B and --bootstrap-seed SEED (A6). */
static int parse_boot(const char *opt, const char *v, fit_args *fa)
{
    uint64_t b = 0;
    bool seed = strcmp(opt, "--bootstrap-seed") == 0;
    if (seed ? fa->boot_seed != 0 : fa->boot != 0)
        return cli_usage_error("option '%s' given twice", opt);
    if (seed) {
        if (!cli_parse_uint(v, strlen(v), 1, 0xffffffffu, &b))
            return cli_usage_error("--bootstrap-seed %s: expected a seed in [1, 4294967295]", v);
        fa->boot_seed = (unsigned long)b;
    } else {
        if (!cli_parse_uint(v, strlen(v), 2, 100000, &b))
            return cli_usage_error("--bootstrap %s: expected a number of resamples in [2, 100000]",
                                   v);
        fa->boot = (size_t)b;
    }
    return 0;
}

static int parse_taps(const char *v, fit_args *fa)
{
    uint64_t tt = 0;
    if (!cli_parse_uint(v, strlen(v), 1, FT_MAX_TAPS, &tt))
        return cli_usage_error("--taps %s: expected a number of taps in [1, 10^12]", v);
    fa->taps = tt;
    return 0;
}

/* One option with its value (argv[*i] the option; *i moves to the value). */
static int parse_option(int argc, char **argv, int *i, fit_args *fa, bool *subset)
{
    const char *opt = argv[*i];
    bool seeds_or_taps = strcmp(opt, "--seeds") == 0 || strcmp(opt, "--taps") == 0;
    bool study = strcmp(opt, "--mobility-study") == 0, jobs = strcmp(opt, "-j") == 0;
    bool boot = strncmp(opt, "--bootstrap", 11) == 0;
    if (*i + 1 >= argc)
        return cli_usage_error(seeds_or_taps || study || jobs || boot
                                   ? "option '%s' needs a value"
                                   : "option '%s' needs a folder",
                               opt);
    const char *v = argv[++*i];
    if (boot) {
        *subset = true;
        return parse_boot(opt, v, fa);
    }
    if (jobs) {
        uint64_t j = 0;
        if (fa->jobs > 0)
            return cli_usage_error("option '-j' given twice");
        if (!cli_parse_uint(v, strlen(v), 1, 64, &j))
            return cli_usage_error("-j %s: expected a number of processes in [1, 64]", v);
        fa->jobs = (size_t)j;
        *subset = true;
        return 0;
    }
    if (study) {
        if (fa->resamples > 0)
            return cli_usage_error("option '%s' given twice", opt);
        *subset = true;
        return parse_resamples(v, fa);
    }
    if (seeds_or_taps) {
        bool seeds = opt[2] == 's';
        if (seeds ? fa->seeds_given : fa->taps != UINT64_MAX)
            return cli_usage_error("option '%s' given twice", opt);
        fa->seeds_given |= seeds;
        *subset = true;
        return seeds ? parse_seeds(v, fa) : parse_taps(v, fa);
    }
    char what[32];
    snprintf(what, sizeof what, "option '%s'", opt);
    int st = cli_path_check(v, what);
    if (st != 0)
        return st;
    if (opt[2] == 'o' && fa->out != NULL)
        return cli_usage_error("option '--out' given twice ('%s' and '%s')", fa->out, v);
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
            strcmp(a, "--out") == 0 || strcmp(a, "--mobility-study") == 0 || strcmp(a, "-j") == 0 ||
            strcmp(a, "--bootstrap") == 0 || strcmp(a, "--bootstrap-seed") == 0) {
            st = parse_option(argc, argv, &i, &fa, &subset);
        } else if (a[0] == '-') {
            return cli_usage_error("unknown option '%s' for fit (it takes traces, or --sweep "
                                   "DIR... [--out DIR] [--seeds FIRST:COUNT] [--taps T] "
                                   "[--bootstrap B [--bootstrap-seed SEED]] "
                                   "[--mobility-study RESAMPLES [-j N]])",
                                   a);
        } else {
            if ((st = cli_path_check(a, "a trace given to fit")) != 0)
                return st;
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
    if ((subset || fa.out != NULL) && fa.n_sweeps == 0)
        return cli_usage_error("--seeds, --taps, --bootstrap, --mobility-study, -j and --out need "
                               "--sweep DIR: "
                               "a fit of traces prints its results");
    if (fa.boot_seed != 0 && fa.boot == 0)
        return cli_usage_error("--bootstrap-seed needs --bootstrap B");
    if (fa.jobs > 0 && fa.resamples == 0)
        return cli_usage_error("-j needs --mobility-study: only the study runs in processes");
    if (fa.n_sweeps > 0)
        return fit_sweep(&fa);
    return fit_traces(n_traces, argv + first_trace);
}
