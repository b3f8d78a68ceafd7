/* cmd_paper.c - frictris paper: the paper's figures and its numbers,
 * from one command (spec/ANALYSIS.md, "The reproduction").
 *
 * It writes sweep files, runs them (frictris sweep), analyses them
 * (frictris fit), draws the configurations and the plots
 * (paper_figures.c) and writes report.md (paper_report.c).  Everything goes
 * under one folder; a second run resumes the sweeps where they stopped. */
#include "cmd.h"
#include "paper.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const paper_preset QUICK = {"quick",  {20, 40, 60}, 3,     5000,        3,        60,
                                   0.6,      40,           10000, "",          {40, 60}, 200,
                                   {20, 40}, 10,           20,    {10, 40, 80}};
static const paper_preset FULL = {"full",    {20, 40, 60, 80, 100, 120},
                                  6,         10000,
                                  5,         100,
                                  1.0,       40,
                                  10000,     " --full",
                                  {60, 100}, 200,
                                  {40, 100}, 10,
                                  40,        {20, 80, 160}};
/* a smoke test of the whole chain in seconds (tests/cli/paper.sh), not physics */
static const paper_preset TINY = {"tiny", {12, 16, 20}, 3, 400,      2, 20, 0.2,        12, 300,
                                  "",     {16, 20},     4, {12, 20}, 2, 12, {6, 24, 48}};
static const double FRACTIONS[] = {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 3.0};
static const int FIG3_WC[] = {32, 38, 44, 50, 56, 64, 6400};
const int PAPER_FIG2_WC[6] = {2, 4, 12, 16, 32, 64};

/* ------------------------------------------------------------ tables */

void paper_table_free(paper_table *t)
{
    free(t->text);
    free(t->cell);
    memset(t, 0, sizeof *t);
}

/* One line of a table: the header when it is the first, else a row. */
static int table_line(paper_table *t, char *line, size_t lines, const char *path)
{
    char *f[64];
    size_t n = ft_csv_split(line, f, 64);
    if (n == 0 || n > 64) {
        cli_say("%s: error: not a table of at most 64 CSV fields a line", path);
        return EXIT_INPUT;
    }
    if (t->n_cols == 0) {
        t->n_cols = n;
        memcpy(t->head, f, n * sizeof *f);
        t->cell = calloc(lines * n + 1, sizeof *t->cell);
        return t->cell == NULL ? EXIT_RUNTIME : 0;
    }
    if (n != t->n_cols) {
        cli_say("%s: error: a row with %zu fields, the header has %zu", path, n, t->n_cols);
        return EXIT_INPUT;
    }
    memcpy(t->cell + t->n_rows * t->n_cols, f, n * sizeof *f);
    t->n_rows++;
    return 0;
}

int paper_table_read(const char *path, paper_table *t)
{
    memset(t, 0, sizeof *t);
    size_t len = 0;
    int st = cli_read_file(path, (size_t)256 << 20, NULL, &t->text, &len);
    size_t lines = 0;
    for (size_t i = 0; st == 0 && i < len; i++)
        lines += t->text[i] == '\n';
    for (char *p = t->text, *end = t->text + len; st == 0 && p < end;) {
        char *nl = memchr(p, '\n', (size_t)(end - p));
        if (nl != NULL)
            *nl = '\0';
        char *line = p;
        p = nl ? nl + 1 : end;
        if (*line != '\0')
            st = table_line(t, line, lines, path);
    }
    return st;
}

int paper_col(const paper_table *t, const char *name)
{
    for (size_t c = 0; c < t->n_cols; c++)
        if (strcmp(t->head[c], name) == 0)
            return (int)c;
    return -1;
}

double paper_num(const paper_table *t, size_t r, int c)
{
    if (c < 0)
        return NAN;
    const char *s = t->cell[r * t->n_cols + (size_t)c];
    if (*s == '\0')
        return NAN;
    return strcmp(s, "inf") == 0 ? INFINITY : strtod(s, NULL);
}

const char *paper_str(const paper_table *t, size_t r, int c)
{
    return c < 0 ? "" : t->cell[r * t->n_cols + (size_t)c];
}

int paper_tables_read(const char *dir, paper_table *pts, paper_table *th, paper_table *p3)
{
    char path[2 * PATH_MAX];
    memset(th, 0, sizeof *th);
    memset(p3, 0, sizeof *p3);
    snprintf(path, sizeof path, "%s/analysis/points.csv", dir);
    int st = paper_table_read(path, pts);
    snprintf(path, sizeof path, "%s/analysis/thresholds.csv", dir);
    if (st == 0)
        st = paper_table_read(path, th);
    snprintf(path, sizeof path, "%s/analysis-fig3/points.csv", dir);
    if (st == 0)
        st = paper_table_read(path, p3);
    return st;
}

void paper_read_summary(const char *dir, const char *const *keys, double *vals, size_t n)
{
    for (size_t k = 0; k < n; k++)
        vals[k] = NAN;
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/analysis/summary.txt", dir);
    char *text = NULL;
    size_t len = 0;
    if (cli_read_file(path, (size_t)1 << 20, NULL, &text, &len) != 0)
        return;
    for (size_t k = 0; k < n; k++) {
        size_t klen = strlen(keys[k]);
        for (const char *at = text; (at = strstr(at, keys[k])) != NULL; at += klen)
            if ((at == text || at[-1] == '\n') && at[klen] == ' ') {
                vals[k] = strtod(at + klen + 1, NULL);
                break;
            }
    }
    free(text);
}

/* ------------------------------------------------------------ sweeps */

/* Runs a command of ours (argv[0] unused) with stdout appended to log. */
static int run_quiet(int (*cmd)(int, char **), char **argv, const char *log)
{
    int argc = 0;
    while (argv[argc] != NULL)
        argc++;
    fflush(stdout);
    int saved = dup(STDOUT_FILENO);
    int fd = open(log, O_WRONLY | O_CREAT | O_APPEND, 0666);
    if (fd < 0 || saved < 0) {
        cli_say("%s: error: cannot write the log: %s", log, strerror(errno));
        return EXIT_INPUT;
    }
    dup2(fd, STDOUT_FILENO);
    close(fd);
    int st = cmd(argc, argv);
    fflush(stdout);
    dup2(saved, STDOUT_FILENO);
    close(saved);
    return st;
}

/* " w_c1 w_c2 ... inf": round(H f) for f in FRACTIONS (each once, >= 1). */
static void write_grid(FILE *f, int H)
{
    int last = -1;
    for (size_t k = 0; k < sizeof FRACTIONS / sizeof FRACTIONS[0]; k++) {
        int w = (int)lround(H * FRACTIONS[k]);
        if (w < 1)
            w = 1;
        if (w != last)
            fprintf(f, " %d", w);
        last = w;
    }
    fputs(" inf", f);
}

/* The box sweep of L: w_c = round(L f) for f in FRACTIONS (each once), inf. */
static int write_box_sweep(const char *sweeps, const paper_preset *p, int L)
{
    char name[32];
    snprintf(name, sizeof name, "L%d.sweep", L);
    cli_output t;
    int st = cli_output_open_in(&t, sweeps, name, "paper");
    if (st != 0)
        return st;
    fprintf(t.f,
            "# frictris paper (%s): box L = H = %d, w_c = round(L f) for f in the grid of\n"
            "# spec/ANALYSIS.md, and inf\nscene = base.scene\nout = ../runs/L%d\nwidth = "
            "%d\nheight = @width\nw_c =",
            p->name, L, L, L);
    write_grid(t.f, L);
    fprintf(t.f, "\ntaps = %u\nseeds = %u\n", p->taps, p->seeds);
    return cli_output_close(&t, true);
}

/* The box's shape (first reading): H = shape_h with the widths shape[k]
 * (the grid of H), and W = shape_h with the heights shape[k] (the grid of
 * each height); with the box L = shape_h they say whether w_c* follows the
 * height or the width. */
static int write_shape_sweeps(const char *sweeps, const paper_preset *p)
{
    cli_output t;
    int st = cli_output_open_in(&t, sweeps, "shapeW.sweep", "paper");
    if (st != 0)
        return st;
    fprintf(t.f,
            "# frictris paper (%s): the box's shape, H = %d and widths %d %d %d, w_c = round(H "
            "f)\nscene = base.scene\nout = ../runs/shapeW\nwidth = %d %d %d\nheight = %d\nw_c =",
            p->name, p->shape_h, p->shape[0], p->shape[1], p->shape[2], p->shape[0], p->shape[1],
            p->shape[2], p->shape_h);
    write_grid(t.f, p->shape_h);
    fprintf(t.f, "\ntaps = %u\nseeds = %u\n", p->taps, p->seeds);
    st = cli_output_close(&t, true);
    for (size_t k = 0; k < 3 && st == 0; k++) {
        char name[32];
        snprintf(name, sizeof name, "shapeH%d.sweep", p->shape[k]);
        if ((st = cli_output_open_in(&t, sweeps, name, "paper")) != 0)
            return st;
        fprintf(t.f,
                "# frictris paper (%s): the box's shape, W = %d and H = %d, w_c = round(H f)\n"
                "scene = base.scene\nout = ../runs/shapeH%d\nwidth = %d\nheight = %d\nw_c =",
                p->name, p->shape_h, p->shape[k], p->shape[k], p->shape_h, p->shape[k]);
        write_grid(t.f, p->shape[k]);
        fprintf(t.f, "\ntaps = %u\nseeds = %u\n", p->taps, p->seeds);
        st = cli_output_close(&t, true);
    }
    return st;
}

/* A5's check (first reading): w_c = round(0.2 L), round(0.5 L) and inf of
 * the boxes long_boxes, long_factor times the taps, the same seeds (their
 * first taps are the box sweep's runs). */
static int write_long_sweeps(const char *sweeps, const paper_preset *p)
{
    int st = 0;
    for (size_t k = 0; k < 2 && st == 0; k++) {
        int L = p->long_boxes[k];
        char name[32];
        snprintf(name, sizeof name, "long%d.sweep", L);
        cli_output t;
        if ((st = cli_output_open_in(&t, sweeps, name, "paper")) != 0)
            return st;
        fprintf(t.f,
                "# frictris paper (%s): A5's check, %u x the taps at three points of L = %d\n"
                "scene = base.scene\nout = ../runs/long%d\nwidth = %d\nheight = @width\n"
                "w_c = %ld %ld inf\ntaps = %u\nseeds = %u\n",
                p->name, p->long_factor, L, L, L, lround(0.2 * L), lround(0.5 * L),
                p->taps * p->long_factor, p->seeds);
        st = cli_output_close(&t, true);
    }
    return st;
}

/* Figure 3's sweep (also figures 8, 9) and figure 2's (not for the second
 * reading). */
static int write_figure_sweeps(const char *sweeps, const paper_preset *p, bool second)
{
    cli_output t;
    int st = cli_output_open_in(&t, sweeps, "fig3.sweep", "paper");
    if (st != 0)
        return st;
    fprintf(t.f,
            "# frictris paper (%s): figures 3, 8, 9; the paper's w_c = 32 ... 6400 at L = 100,\n"
            "# scaled by %g for L = %d\nscene = base.scene\nout = ../runs/fig3\nwidth = %d\nheight "
            "= @width\nw_c =",
            p->name, p->fig3_scale, p->fig3_box, p->fig3_box);
    for (size_t k = 0; k < sizeof FIG3_WC / sizeof FIG3_WC[0]; k++)
        fprintf(t.f, " %ld", lround(FIG3_WC[k] * p->fig3_scale));
    fprintf(t.f, "\ntaps = %u\nseeds = %u\n", p->taps, p->seeds);
    if ((st = cli_output_close(&t, true)) != 0 || second)
        return st;
    if ((st = cli_output_open_in(&t, sweeps, "fig2.sweep", "paper")) != 0)
        return st;
    fprintf(t.f,
            "# frictris paper: figure 2, configurations after %u taps, L = %d\n"
            "scene = base.scene\nout = ../runs/fig2\nwidth = %d\nheight = %d\nw_c =",
            p->fig2_taps, p->fig2_box, p->fig2_box, p->fig2_box);
    for (size_t k = 0; k < 6; k++)
        fprintf(t.f, " %d", PAPER_FIG2_WC[k]);
    fprintf(t.f, "\ntaps = %u\nmaps = yes\n", p->fig2_taps);
    return cli_output_close(&t, true);
}

/* The sweeps of one reading of the rain (second: rain_stop =
 * first_reject, without figure 2's). */
static int write_sweeps(const char *dir, const paper_preset *p, bool second)
{
    char sweeps[PATH_MAX + 16];
    snprintf(sweeps, sizeof sweeps, "%s/sweeps", dir);
    int st = cli_mkdirs(sweeps);
    /* every sweep starts from base.scene: the fast engine, whose results are
     * those of the reference path bit for bit (MODEL.md R14), and every
     * observable with mu_pile, which F6 compares with mu */
    cli_output b;
    if (st == 0 && (st = cli_output_open_in(&b, sweeps, "base.scene", "paper")) == 0) {
        fprintf(b.f,
                "# frictris paper: the scene every sweep starts from\nengine = fast\n"
                "record = rho,mu,R,phi,N,mu_pile\n%s",
                second ? "rain_stop = first_reject\n" : "");
        st = cli_output_close(&b, true);
    }
    for (size_t k = 0; k < p->n_boxes && st == 0; k++)
        st = write_box_sweep(sweeps, p, p->boxes[k]);
    if (st == 0 && !second)
        st = write_shape_sweeps(sweeps, p);
    if (st == 0 && !second)
        st = write_long_sweeps(sweeps, p);
    return st == 0 ? write_figure_sweeps(sweeps, p, second) : st;
}

static int run_sweep(const char *dir, const char *name, const char *jobs, const char *log)
{
    char path[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/sweeps/%s", dir, name);
    char a0[] = "frictris", a1[] = "sweep", aj[] = "-j";
    char *argv[] = {a0, a1, path, aj, (char *)jobs, NULL};
    fprintf(stderr, "frictris: paper: sweep %s\n", name);
    return run_quiet(cmd_sweep, argv, log);
}

static int run_sweeps(const char *dir, const paper_preset *p, const char *jobs, const char *log,
                      bool second)
{
    int st = 0;
    for (size_t b = 0; b < p->n_boxes && st == 0; b++) {
        char name[32];
        snprintf(name, sizeof name, "L%d.sweep", p->boxes[b]);
        st = run_sweep(dir, name, jobs, log);
    }
    if (st == 0)
        st = run_sweep(dir, "fig3.sweep", jobs, log);
    if (st == 0 && !second)
        st = run_sweep(dir, "fig2.sweep", jobs, log);
    char name[32];
    for (int k = -1; k < 3 && st == 0 && !second; k++) {
        if (k < 0)
            snprintf(name, sizeof name, "shapeW.sweep");
        else
            snprintf(name, sizeof name, "shapeH%d.sweep", p->shape[k]);
        st = run_sweep(dir, name, jobs, log);
    }
    for (size_t k = 0; k < 2 && st == 0 && !second; k++) {
        snprintf(name, sizeof name, "long%d.sweep", p->long_boxes[k]);
        st = run_sweep(dir, name, jobs, log);
    }
    return st;
}

/* fit --sweep of every box's sweep into analysis/, of figure 3's into
 * analysis-fig3/, and F6 of the study's boxes into analysis-mobility/. */
/* The first reading's studies: the box's shape (F2 on the boxes of H =
 * shape_h or W = shape_h, with A6) into analysis-shape/, and A5's check
 * into analysis-long/. */
static int run_study_fits(const char *dir, const paper_preset *p, const char *log)
{
    char a0[] = "frictris", a1[] = "fit", as[] = "--sweep", ao[] = "--out", ab[] = "--bootstrap";
    char r[6][PATH_MAX + 32], out[PATH_MAX + 32], res[16];
    snprintf(res, sizeof res, "%u", p->resamples);
    snprintf(r[0], sizeof r[0], "%s/runs/L%d", dir, p->shape_h);
    snprintf(r[1], sizeof r[1], "%s/runs/shapeW", dir);
    for (size_t k = 0; k < 3; k++)
        snprintf(r[2 + k], sizeof r[2 + k], "%s/runs/shapeH%d", dir, p->shape[k]);
    snprintf(out, sizeof out, "%s/analysis-shape", dir);
    char *argv_s[] = {a0,   a1, as,   r[0], as,  r[1], as,  r[2], as,
                      r[3], as, r[4], ab,   res, ao,   out, NULL};
    int st = run_quiet(cmd_fit, argv_s, log);
    for (size_t k = 0; k < 2; k++)
        snprintf(r[k], sizeof r[k], "%s/runs/long%d", dir, p->long_boxes[k]);
    snprintf(out, sizeof out, "%s/analysis-long", dir);
    char *argv_l[] = {a0, a1, as, r[0], as, r[1], ao, out, NULL};
    return st == 0 ? run_quiet(cmd_fit, argv_l, log) : st;
}

static int run_fits(const char *dir, const paper_preset *p, const char *jobs, const char *log,
                    bool second)
{
    fprintf(stderr, "frictris: paper: fits\n");
    char a0[] = "frictris", a1[] = "fit", as[] = "--sweep", ao[] = "--out", ab[] = "--bootstrap";
    char boot[16];
    snprintf(boot, sizeof boot, "%u", p->resamples);
    char *argv_fit[2 * 8 + 7];
    char runs[8][PATH_MAX + 32], an[PATH_MAX + 32];
    int k = 0;
    argv_fit[k++] = a0;
    argv_fit[k++] = a1;
    for (size_t b = 0; b < p->n_boxes; b++) {
        snprintf(runs[b], sizeof runs[b], "%s/runs/L%d", dir, p->boxes[b]);
        argv_fit[k++] = as;
        argv_fit[k++] = runs[b];
    }
    snprintf(an, sizeof an, "%s/analysis", dir);
    argv_fit[k++] = ab;
    argv_fit[k++] = boot;
    argv_fit[k++] = ao;
    argv_fit[k++] = an;
    argv_fit[k] = NULL;
    int st = run_quiet(cmd_fit, argv_fit, log);
    char r3[PATH_MAX + 32], a3[PATH_MAX + 32];
    snprintf(r3, sizeof r3, "%s/runs/fig3", dir);
    snprintf(a3, sizeof a3, "%s/analysis-fig3", dir);
    char *argv3[] = {a0, a1, as, r3, ab, boot, ao, a3, NULL};
    if (st == 0)
        st = run_quiet(cmd_fit, argv3, log);
    if (st == 0 && !second)
        st = run_study_fits(dir, p, log);
    /* F6 on the study's boxes (their F2 again, from the same runs) */
    char s1[PATH_MAX + 32], s2[PATH_MAX + 32], am[PATH_MAX + 32], res[16];
    snprintf(s1, sizeof s1, "%s/runs/L%d", dir, p->study[0]);
    snprintf(s2, sizeof s2, "%s/runs/L%d", dir, p->study[1]);
    snprintf(am, sizeof am, "%s/analysis-mobility", dir);
    snprintf(res, sizeof res, "%u", p->resamples);
    /* fit's study takes -j 1 to 64 (paper's -j, and nproc, go to 1024) */
    char am_opt[] = "--mobility-study", aj[] = "-j", jm[24];
    unsigned long long nj = strtoull(jobs, NULL, 10);
    snprintf(jm, sizeof jm, "%llu", nj < 1 ? 1 : nj > 64 ? 64 : nj);
    char *argvm[] = {a0, a1, as, s1, as, s2, am_opt, res, aj, jm, ao, am, NULL};
    return st == 0 ? run_quiet(cmd_fit, argvm, log) : st;
}

/* ------------------------------------------------------------ command */

/* A resumed invocation does not redo finished runs, so its own time says
 * little: the report gives the time summed over the invocations that made
 * the folder, kept in DIR/seconds.txt. */
static double add_seconds(const char *dir, double seconds)
{
    char sp[PATH_MAX + 16];
    snprintf(sp, sizeof sp, "%s/seconds.txt", dir);
    int fd = cli_open_regular(sp, 0, NULL, NULL, 0); /* a FIFO is not waited for */
    FILE *sf = fd >= 0 ? fdopen(fd, "r") : NULL;
    if (sf == NULL && fd >= 0)
        close(fd);
    double before = 0;
    if (sf != NULL) {
        if (fscanf(sf, "%lf", &before) != 1 || !(before >= 0))
            before = 0;
        fclose(sf);
    }
    seconds += before;
    cli_output o; /* replaced when complete (FORMATS.md section 6, no destructive opens) */
    if (cli_output_open(&o, sp, "the folder's seconds.txt") == 0) {
        fprintf(o.f, "%.1f\n", seconds);
        (void)cli_output_close(&o, true);
    }
    return seconds;
}

static int parse_args(int argc, char **argv, const paper_preset **p, const char **out, char *jobs,
                      size_t size, bool *report_only)
{
    *p = &QUICK;
    *out = NULL;
    *report_only = false;
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    snprintf(jobs, size, "%ld", ncpu > 0 ? ncpu : 1);
    const char *preset = NULL;
    bool jobs_seen = false;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "--full") == 0 || strcmp(a, "--tiny") == 0 || strcmp(a, "--quick") == 0) {
            if (preset != NULL) /* --quick --full: contradictory, or repeated */
                return cli_usage_error("%s and %s: give one preset", preset, a);
            preset = a;
            *p = a[2] == 'f' ? &FULL : a[2] == 't' ? &TINY : &QUICK;
        } else if (strcmp(a, "--report-only") == 0) {
            if (*report_only)
                return cli_usage_error("option '--report-only' given twice");
            *report_only = true;
        } else if (strcmp(a, "--out") == 0 && i + 1 < argc) {
            if (*out != NULL)
                return cli_usage_error("option '--out' given twice ('%s' and '%s')", *out,
                                       argv[i + 1]);
            *out = argv[++i];
            int st = cli_path_check(*out, "option '--out'");
            if (st != 0)
                return st;
        } else if (strcmp(a, "-j") == 0 && i + 1 < argc) {
            uint64_t j = 0;
            if (jobs_seen)
                return cli_usage_error("option '-j' given twice");
            jobs_seen = true;
            if (!cli_parse_uint(argv[i + 1], strlen(argv[i + 1]), 1, 1024, &j))
                return cli_usage_error("-j %s: expected a number of processes in [1, 1024]",
                                       argv[i + 1]);
            i++;
            snprintf(jobs, size, "%llu", (unsigned long long)j);
        } else
            return cli_usage_error("usage: frictris paper [--quick | --full | --tiny] [--out DIR] "
                                   "[-j N] [--report-only]");
    }
    return 0;
}

int cmd_paper(int argc, char **argv)
{
    const paper_preset *p;
    const char *out;
    char jobs[24];
    bool report_only;
    int st = parse_args(argc, argv, &p, &out, jobs, sizeof jobs, &report_only);
    if (st != 0)
        return st;
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s",
             out          ? out
             : p == &FULL ? "paper-full"
             : p == &TINY ? "paper-tiny"
                          : "paper-quick");
    double start = cli_now();
    char fig[PATH_MAX + 16], log[PATH_MAX + 16], dir2[PATH_MAX], log2[PATH_MAX + 16];
    char gnuplot[PATH_MAX];
    if ((st = paper_find_gnuplot(gnuplot, sizeof gnuplot)) != 0)
        return st; /* before hours of runs, not after */
    snprintf(fig, sizeof fig, "%s/figures", dir);
    snprintf(log, sizeof log, "%s/log.txt", dir);
    snprintf(dir2, sizeof dir2, "%.*s/%s", PATH_MAX - 16, dir, PAPER_SECOND);
    snprintf(log2, sizeof log2, "%s/log.txt", dir2);
    st = cli_mkdirs(fig);
    if (st == 0)
        st = cli_mkdirs(dir2);
    /* --report-only: the figures and report.md again from the analyses as
     * they are (a report's text, redrawn without redoing the fits) */
    for (int second = 0; second < 2 && st == 0 && !report_only; second++) {
        const char *d = second ? dir2 : dir, *l = second ? log2 : log;
        fprintf(stderr, "frictris: paper: rain_stop = %s\n", second ? "first_reject" : "full");
        st = write_sweeps(d, p, second);
        if (st == 0)
            st = run_sweeps(d, p, jobs, l, second);
        if (st == 0)
            st = run_fits(d, p, jobs, l, second);
    }
    paper_fill fills[2];
    char note[64] = "";
    if (st == 0) {
        fprintf(stderr, "frictris: paper: figures\n");
        st = paper_figure1(fig);
    }
    for (int second = 0; second < 2 && st == 0; second++)
        st = paper_fill_of(second, &fills[second]);
    if (st == 0)
        st = paper_figure2(dir, fig, p);
    if (st == 0)
        st = paper_plots(dir, fig, p, note, sizeof note);
    if (st == 0)
        st = paper_figure7(dir, fig, p);
    if (st == 0)
        st = paper_figure10(dir, fig, p);
    if (st == 0)
        st = paper_gnuplot(fig, gnuplot);
    if (st == 0)
        st = paper_report(dir, p, fills, add_seconds(dir, cli_now() - start), note);
    if (st == 0)
        printf("report: %s/report.md (%.0f s)\n", dir, cli_now() - start);
    return st;
}
