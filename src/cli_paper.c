/* cli_paper.c - frictris paper: the paper's nine figures and its numbers,
 * from one command (spec/ANALYSIS.md, "The reproduction").
 *
 * It writes sweep files, runs them (frictris sweep), analyses them
 * (frictris fit), draws the configurations with the renderer and the plots
 * with gnuplot (each plot's data beside it as CSV, with its gnuplot script,
 * so that users can replot), and writes report.md.  Everything goes under
 * one folder; a second run resumes the sweeps where they stopped. */
#include "cli_paper.h"

#include "cli_fit.h"
#include "cli_sweep.h"
#include "cli_util.h"
#include "frictris.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct preset {
    const char *name;
    int boxes[8];
    size_t n_boxes;
    unsigned taps, seeds;
    int fig3_box;
    double fig3_scale; /* w_c of figure 3 = the paper's times this */
    int fig2_box;
    unsigned fig2_taps;
} preset;

static const preset QUICK = {"quick", {20, 40, 60}, 3, 5000, 3, 60, 0.6, 40, 10000};
static const preset FULL = {"full", {20, 40, 60, 80, 100, 120}, 6, 10000, 5, 100, 1.0, 40, 10000};
/* a smoke test of the whole chain in seconds (tests/paper.sh), not physics */
static const preset TINY = {"tiny", {12, 16, 20}, 3, 400, 2, 20, 0.2, 12, 300};
static const double FRACTIONS[] = {0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 3.0};
static const int FIG3_WC[] = {32, 38, 44, 50, 56, 64, 6400};
static const int FIG2_WC[] = {2, 4, 12, 16, 32, 64};

/* ------------------------------------------------------------ helpers */

static int mkdirs(const char *path)
{
    char buf[PATH_MAX];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1;; p++) {
        if (*p == '/' || *p == '\0') {
            char c = *p;
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
                cli_say("%s: error: cannot create the folder: %s", buf, strerror(errno));
                return EXIT_INPUT;
            }
            *p = c;
            if (c == '\0')
                return 0;
        }
    }
}

/* A text file written through a temporary (cli_output). */
typedef struct textfile {
    cli_output o;
    int status;
} textfile;

static FILE *tf_open(textfile *t, const char *dir, const char *name)
{
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    t->status = cli_output_open(&t->o, path, "paper");
    return t->status == 0 ? t->o.f : NULL;
}

static int tf_close(textfile *t)
{
    if (t->status != 0)
        return t->status;
    return cli_output_close(&t->o, true);
}

/* A CSV table read back: header names and rows of fields. */
typedef struct table {
    char *text;
    size_t n_cols, n_rows;
    char **cell; /* n_rows * n_cols */
    char *head[64];
} table;

static void table_free(table *t)
{
    free(t->text);
    free(t->cell);
    memset(t, 0, sizeof *t);
}

static int table_read(const char *path, table *t)
{
    memset(t, 0, sizeof *t);
    size_t len = 0;
    int st = cli_read_file(path, (size_t)256 << 20, NULL, &t->text, &len);
    if (st != 0)
        return st;
    size_t lines = 0;
    for (size_t i = 0; i < len; i++)
        lines += t->text[i] == '\n';
    char *p = t->text, *end = t->text + len;
    size_t row = 0;
    while (p < end) {
        char *nl = memchr(p, '\n', (size_t)(end - p));
        if (nl != NULL)
            *nl = '\0';
        char *line = p;
        p = nl ? nl + 1 : end;
        if (*line == '\0')
            continue;
        char *f[64];
        size_t n = cli_csv_split(line, f, 64);
        if (n == 0 || n > 64) {
            cli_say("%s: error: not a table of at most 64 CSV fields a line", path);
            return EXIT_INPUT;
        }
        if (t->n_cols == 0) {
            t->n_cols = n;
            memcpy(t->head, f, n * sizeof *f);
            t->cell = calloc(lines * n + 1, sizeof *t->cell);
            if (t->cell == NULL)
                return EXIT_RUNTIME;
            continue;
        }
        if (n != t->n_cols) {
            cli_say("%s: error: a row with %zu fields, the header has %zu", path, n, t->n_cols);
            return EXIT_INPUT;
        }
        memcpy(t->cell + row * t->n_cols, f, n * sizeof *f);
        t->n_rows = ++row;
    }
    return 0;
}

static int col(const table *t, const char *name)
{
    for (size_t c = 0; c < t->n_cols; c++)
        if (strcmp(t->head[c], name) == 0)
            return (int)c;
    return -1;
}

static double num(const table *t, size_t r, int c)
{
    if (c < 0)
        return NAN;
    const char *s = t->cell[r * t->n_cols + (size_t)c];
    if (*s == '\0')
        return NAN;
    return strcmp(s, "inf") == 0 ? INFINITY : strtod(s, NULL);
}

static const char *str(const table *t, size_t r, int c)
{
    return c < 0 ? "" : t->cell[r * t->n_cols + (size_t)c];
}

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

/* ------------------------------------------------------------ sweeps */

static int write_sweeps(const char *dir, const preset *p)
{
    char sweeps[PATH_MAX + 16];
    snprintf(sweeps, sizeof sweeps, "%s/sweeps", dir);
    int st = mkdirs(sweeps);
    /* every sweep starts from base.scene: the fast engine, whose results are
     * those of the reference path bit for bit (MODEL.md R14) */
    if (st == 0) {
        textfile b;
        FILE *f = tf_open(&b, sweeps, "base.scene");
        if (f == NULL)
            return b.status;
        fputs("# frictris paper: the scene every sweep starts from\nengine = fast\n", f);
        st = tf_close(&b);
    }
    for (size_t b = 0; b < p->n_boxes && st == 0; b++) {
        int L = p->boxes[b];
        char name[32];
        snprintf(name, sizeof name, "L%d.sweep", L);
        textfile t;
        FILE *f = tf_open(&t, sweeps, name);
        if (f == NULL)
            return t.status;
        fprintf(f, "# frictris paper (%s): box L = H = %d, w_c = round(L f) for f in the grid of\n"
                   "# spec/ANALYSIS.md, and inf\nscene = base.scene\nout = ../runs/L%d\nwidth = %d\nheight = @width\nw_c =",
                p->name, L, L, L);
        int last = -1;
        for (size_t k = 0; k < sizeof FRACTIONS / sizeof FRACTIONS[0]; k++) {
            int w = (int)lround(L * FRACTIONS[k]);
            if (w < 1)
                w = 1;
            if (w != last)
                fprintf(f, " %d", w);
            last = w;
        }
        fprintf(f, " inf\ntaps = %u\nseeds = %u\n", p->taps, p->seeds);
        st = tf_close(&t);
    }
    textfile t;
    FILE *f = st == 0 ? tf_open(&t, sweeps, "fig3.sweep") : NULL;
    if (f == NULL)
        return st ? st : t.status;
    fprintf(f, "# frictris paper (%s): figures 3, 8, 9; the paper's w_c = 32 ... 6400 at L = 100,\n"
               "# scaled by %g for L = %d\nscene = base.scene\nout = ../runs/fig3\nwidth = %d\nheight = @width\nw_c =",
            p->name, p->fig3_scale, p->fig3_box, p->fig3_box);
    for (size_t k = 0; k < sizeof FIG3_WC / sizeof FIG3_WC[0]; k++)
        fprintf(f, " %ld", lround(FIG3_WC[k] * p->fig3_scale));
    fprintf(f, "\ntaps = %u\nseeds = %u\n", p->taps, p->seeds);
    st = tf_close(&t);
    f = st == 0 ? tf_open(&t, sweeps, "fig2.sweep") : NULL;
    if (f == NULL)
        return st ? st : t.status;
    fprintf(f, "# frictris paper: figure 2, configurations after %u taps, L = %d\n"
               "scene = base.scene\nout = ../runs/fig2\nwidth = %d\nheight = %d\nw_c =", p->fig2_taps, p->fig2_box,
            p->fig2_box, p->fig2_box);
    for (size_t k = 0; k < sizeof FIG2_WC / sizeof FIG2_WC[0]; k++)
        fprintf(f, " %d", FIG2_WC[k]);
    fprintf(f, "\ntaps = %u\nmaps = yes\n", p->fig2_taps);
    return tf_close(&t);
}

static int run_sweep(const char *dir, const char *name, const char *jobs, const char *log)
{
    char path[PATH_MAX + 64];
    snprintf(path, sizeof path, "%s/sweeps/%s", dir, name);
    char a0[] = "frictris", a1[] = "sweep", aj[] = "-j";
    char *argv[] = {a0, a1, path, aj, (char *)jobs, NULL};
    fprintf(stderr, "frictris: paper: sweep %s\n", name);
    return run_quiet(ft_cli_sweep, argv, log);
}

/* ------------------------------------------------------------ renders */

static int render_to(const char *dir, const char *name, const ft_config *cfg, ft_render_view view,
                     double w_c)
{
    char path[2 * PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    cli_output o;
    int st = cli_output_open(&o, path, "paper");
    if (st != 0)
        return st;
    ft_render_options opt;
    ft_render_options_default(&opt);
    opt.view = view;
    opt.cell = 6;
    opt.w_c = w_c;
    ft_error err = ft_render_png(cfg, &opt, o.f);
    if (err != FT_OK)
        cli_say("%s: error: %s", path, ft_error_message(err));
    return cli_output_close(&o, err == FT_OK) | (err != FT_OK ? EXIT_RUNTIME : 0);
}

static int figure1(const char *fig, double *fill, double *fill_sd)
{
    /* the initial rain of L = 40, seed 1; its frozen grains for w_c = 12 */
    ft_scene sc;
    ft_scene_default(&sc);
    sc.taps = 0;
    ft_sim *sim = NULL;
    if (ft_sim_new(&sc, NULL, &sim) != FT_OK)
        return EXIT_RUNTIME;
    const ft_config *cfg = ft_sim_config(sim);
    int st = render_to(fig, "fig1-rain-grains.png", cfg, FT_VIEW_GRAINS, 12.0);
    if (st == 0)
        st = render_to(fig, "fig1-rain-frozen-wc12.png", cfg, FT_VIEW_FROZEN, 12.0);
    textfile t;
    FILE *f = st == 0 ? tf_open(&t, fig, "fig1-rain.map") : NULL;
    if (f != NULL) {
        ft_map_write(cfg, f);
        st = tf_close(&t);
    }
    ft_sim_free(sim);
    /* the rain's fill fraction N / sites, over 5 seeds */
    double s = 0, s2 = 0;
    for (uint32_t seed = 1; seed <= 5 && st == 0; seed++) {
        sc.seed = seed;
        if (ft_sim_new(&sc, NULL, &sim) != FT_OK)
            return EXIT_RUNTIME;
        double v = (double)ft_config_grain_count(ft_sim_config(sim)) /
                   (double)ft_config_site_count(ft_sim_config(sim));
        s += v;
        s2 += v * v;
        ft_sim_free(sim);
    }
    *fill = s / 5;
    *fill_sd = sqrt((s2 / 5 - *fill * *fill) * 5 / 4);
    return st;
}

static int figure2(const char *dir, const char *fig, const preset *p)
{
    int st = 0;
    for (size_t k = 0; k < sizeof FIG2_WC / sizeof FIG2_WC[0] && st == 0; k++) {
        char path[PATH_MAX + 128], png[64];
        snprintf(path, sizeof path, "%s/runs/fig2/runs/width=%d_height=%d_w_c=%d_taps=%u_seed=1.map",
                 dir, p->fig2_box, p->fig2_box, FIG2_WC[k], p->fig2_taps);
        ft_config *cfg = NULL;
        st = cli_load_map(path, NULL, &cfg);
        if (st != 0)
            break;
        snprintf(png, sizeof png, "fig2-wc%d.png", FIG2_WC[k]);
        st = render_to(fig, png, cfg, FT_VIEW_GRAINS, FIG2_WC[k]);
        snprintf(png, sizeof png, "fig2-wc%d-frozen.png", FIG2_WC[k]);
        if (st == 0)
            st = render_to(fig, png, cfg, FT_VIEW_FROZEN, FIG2_WC[k]);
        ft_config_free(cfg);
    }
    return st;
}

/* ------------------------------------------------------------ plots */

static const char GP_HEAD[] =
    "set terminal pngcairo size 800,560 font 'DejaVu Sans,11' noenhanced\n"
    "set datafile separator ','\nset key outside right top box\nset grid\n"
    "set style data linespoints\n";

static int write_gp(const char *fig, const char *name, const char *body, FILE **out, textfile *t)
{
    *out = tf_open(t, fig, name);
    if (*out == NULL)
        return t->status;
    fputs(GP_HEAD, *out);
    fputs(body, *out);
    return 0;
}

/* One plot line per point of p3 (data: PREFIX-data-R.csv): its points with
 * error bars (columns `points`) and its fitted curve (columns `curve`). */
static void plot_points(FILE *gp, const table *p3, const char *prefix, const char *points,
                        const char *curve)
{
    int c_wc = col(p3, "w_c");
    for (size_t r = 0; r < p3->n_rows; r++)
        fprintf(gp, "%s'%s-data-%zu.csv' using %s with yerrorbars pt 7 ps 0.6 lc %zu title 'w_c = %s', "
                    "'%s-data-%zu.csv' using %s with lines lc %zu notitle",
                r ? ", \\\n     " : "", prefix, r, points, r + 1, str(p3, r, c_wc), prefix, r, curve, r + 1);
    fputc('\n', gp);
}

/* Copies every point's analysis table SUB/NAME.csv into PREFIX-data-R.csv. */
static int copy_point_tables(const char *dir, const char *fig, const table *p3, const char *sub,
                             const char *prefix)
{
    int st = 0, c_name = col(p3, "point");
    for (size_t r = 0; r < p3->n_rows && st == 0; r++) {
        char src[2 * PATH_MAX], dst[64];
        snprintf(src, sizeof src, "%s/analysis-fig3/%s/%s.csv", dir, sub, str(p3, r, c_name));
        snprintf(dst, sizeof dst, "%s-data-%zu.csv", prefix, r);
        char *text = NULL;
        size_t len = 0;
        st = cli_read_file(src, (size_t)64 << 20, NULL, &text, &len);
        textfile t;
        FILE *f = st == 0 ? tf_open(&t, fig, dst) : NULL;
        if (f != NULL) {
            fwrite(text, 1, len, f);
            st = tf_close(&t);
        } else if (st == 0) {
            st = t.status;
        }
        free(text);
    }
    return st;
}

/* The values of keys in DIR/analysis/summary.txt ("key value" lines); NaN
 * for a key it lacks (a fit that could not be made). */
static void read_summary(const char *dir, const char *const *keys, double *vals, size_t n)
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

static int plots(const char *dir, const char *fig, const preset *p, char *figure3_note, size_t note_size)
{
    char path[2 * PATH_MAX];
    table pts, th, p3;
    snprintf(path, sizeof path, "%s/analysis/points.csv", dir);
    int st = table_read(path, &pts);
    snprintf(path, sizeof path, "%s/analysis/thresholds.csv", dir);
    if (st == 0)
        st = table_read(path, &th);
    snprintf(path, sizeof path, "%s/analysis-fig3/points.csv", dir);
    if (st == 0)
        st = table_read(path, &p3);
    if (st != 0)
        return st;
    int c_w = col(&pts, "width"), c_wc = col(&pts, "w_c"), c_ri = col(&pts, "rho_inf"),
        c_re = col(&pts, "rho_inf_err"), c_x = col(&pts, "x"), c_R = col(&pts, "R_late"),
        c_Re = col(&pts, "R_late_err");
    textfile t;
    FILE *f;
    /* figure 3: rho(t) with F1, for the fig3 box */
    {
        FILE *gp;
        textfile g;
        st = write_gp(fig, "fig3-rho-t.gp",
                      "set output 'fig3-rho-t.png'\nset logscale x\nset xlabel 't + 1 (taps)'\n"
                      "set ylabel 'rho (lowest quarter)'\n", &gp, &g);
        if (st != 0)
            return st;
        snprintf(figure3_note, note_size, "L = %d", p->fig3_box);
        fprintf(gp, "set title 'Figure 3: compaction, L = %d, with F1 fits'\nplot ", p->fig3_box);
        plot_points(gp, &p3, "fig3", "($1+1):2:3", "($1+1):4");
        st = tf_close(&g);
        if (st == 0)
            st = copy_point_tables(dir, fig, &p3, "windows", "fig3");
    }
    /* figure 4: rho_inf against w_c per L with F2; figure 6: against w_c/w_c* */
    if (st == 0 && (f = tf_open(&t, fig, "fig4-data.csv")) != NULL) {
        fputs("L,w_c,rho_inf,rho_inf_err,x\n", f);
        for (size_t r = 0; r < pts.n_rows; r++)
            if (isfinite(num(&pts, r, c_wc)))
                fprintf(f, "%g,%g,%.10g,%.4g,%.6g\n", num(&pts, r, c_w), num(&pts, r, c_wc),
                        num(&pts, r, c_ri), num(&pts, r, c_re), num(&pts, r, c_x));
        st = tf_close(&t);
    }
    int t_w = col(&th, "width"), t_a = col(&th, "a"), t_b = col(&th, "b"), t_ws = col(&th, "wc_star"),
        t_we = col(&th, "wc_star_err"), t_s = col(&th, "s");
    if (st == 0 && (f = tf_open(&t, fig, "fig4-fit.csv")) != NULL) {
        fputs("L,w_c,F2,x\n", f);
        for (size_t r = 0; r < th.n_rows; r++) {
            double a = num(&th, r, t_a), b = num(&th, r, t_b), ws = num(&th, r, t_ws), s = num(&th, r, t_s);
            if (!isfinite(ws))
                continue;
            for (int k = 0; k <= 60; k++) {
                double w = 0.5 * pow(10.0, 3.0 * k / 60.0);
                fprintf(f, "%g,%.6g,%.8g,%.6g\n", num(&th, r, t_w), w, a + b * tanh((log(w) - log(ws)) / s), w / ws);
            }
            fputs("\n\n", f);
        }
        st = tf_close(&t);
    }
    if (st == 0) {
        FILE *gp;
        textfile g;
        st = write_gp(fig, "fig4-rho-inf.gp",
                      "set output 'fig4-rho-inf.png'\nset logscale x\nset xlabel 'w_c'\n"
                      "set ylabel 'rho_inf (F1)'\nset yrange [0.7:1.1]\n"
                      "set title 'Figure 4: rho_inf against w_c, with F2 fits'\nplot ",
                      &gp, &g);
        for (size_t b = 0; b < p->n_boxes && st == 0; b++)
            fprintf(gp, "%s'fig4-data.csv' using ($1==%d?$2:1/0):3:4 with yerrorbars pt 7 lc %zu "
                        "title 'L = %d', 'fig4-fit.csv' using ($1==%d?$2:1/0):3 with lines lc %zu notitle",
                    b ? ", \\\n     " : "", p->boxes[b], b + 1, p->boxes[b], p->boxes[b], b + 1);
        if (st == 0) {
            fputc('\n', gp);
            st = tf_close(&g);
        }
        st = st ? st : write_gp(fig, "fig6-collapse.gp",
                                "set output 'fig6-collapse.png'\nset logscale x\nset xlabel 'w_c / w_c*'\n"
                                "set ylabel 'rho_inf (F1)'\nset yrange [0.7:1.1]\nset title 'Figure 6: collapse of rho_inf against "
                                "w_c / w_c*'\nplot ",
                                &gp, &g);
        for (size_t b = 0; b < p->n_boxes && st == 0; b++)
            fprintf(gp, "%s'fig4-data.csv' using ($1==%d?$5:1/0):3:4 with yerrorbars pt 7 lc %zu title 'L = %d'",
                    b ? ", \\\n     " : "", p->boxes[b], b + 1, p->boxes[b]);
        if (st == 0) {
            fputc('\n', gp);
            st = tf_close(&g);
        }
    }
    /* figure 5: w_c* against L with F3 */
    static const char *const sum_keys[4] = {"F3_slope_origin", "F3_intercept", "F3_slope", "F4_chi0"};
    double sum_vals[4];
    read_summary(dir, sum_keys, sum_vals, 4);
    double slope = sum_vals[0], c0 = sum_vals[1], c1 = sum_vals[2], chi0 = sum_vals[3];
    if (st == 0 && (f = tf_open(&t, fig, "fig5-data.csv")) != NULL) {
        fputs("L,wc_star,wc_star_err,F3_origin,F3_intercept\n", f);
        for (size_t r = 0; r < th.n_rows; r++)
            if (isfinite(num(&th, r, t_ws))) {
                double L = num(&th, r, t_w);
                fprintf(f, "%g,%.6g,%.4g,%.6g,%.6g\n", L, num(&th, r, t_ws), num(&th, r, t_we), slope * L,
                        c0 + c1 * L);
            }
        st = tf_close(&t);
    }
    if (st == 0) {
        FILE *gp;
        textfile g;
        st = write_gp(fig, "fig5-wcstar.gp",
                      "set output 'fig5-wcstar.png'\nset xlabel 'L'\nset ylabel 'w_c* (F2)'\n"
                      "set title 'Figure 5: the critical threshold against L (F3)'\nset xrange [0:*]\n"
                      "set yrange [0:*]\n",
                      &gp, &g);
        if (st == 0) {
            /* a fit that could not be made is left out of the plot */
            fputs("plot 'fig5-data.csv' using 1:2:3 with yerrorbars pt 7 title 'w_c*'", gp);
            if (isfinite(slope))
                fprintf(gp, ", %.6g * x with lines title 'slope %.3f (through 0)'", slope, slope);
            if (isfinite(c0) && isfinite(c1))
                fprintf(gp, ", %.6g + %.6g * x with lines dt 2 title 'with intercept'", c0, c1);
            fputs(", 0.43 * x with lines dt 3 title 'paper: 0.43 L'\n", gp);
            st = tf_close(&g);
        }
    }
    /* figure 7: R against w_c / w_c* with F4 */
    if (st == 0 && (f = tf_open(&t, fig, "fig7-data.csv")) != NULL) {
        fputs("L,x,R,R_err\n", f);
        for (size_t r = 0; r < pts.n_rows; r++)
            if (isfinite(num(&pts, r, c_x)))
                fprintf(f, "%g,%.6g,%.6g,%.4g\n", num(&pts, r, c_w), num(&pts, r, c_x), num(&pts, r, c_R),
                        num(&pts, r, c_Re));
        st = tf_close(&t);
    }
    if (st == 0) {
        FILE *gp;
        textfile g;
        st = write_gp(fig, "fig7-janssen.gp",
                      "set output 'fig7-janssen.png'\nset logscale x\nset xlabel 'w_c / w_c*'\n"
                      "set ylabel 'R = (WL + WR) / N'\nset title 'Figure 7: the walls'' share (F4: Janssen, "
                      "fitted on 1 <= w_c/w_c* <= 3)'\n",
                      &gp, &g);
        if (st == 0) {
            fprintf(gp, "chi0 = %.6g\nR(x, h) = 1 - (chi0 * x / h) * (1 - exp(-h / (chi0 * x)))\nplot ",
                    isfinite(chi0) ? chi0 : 1.0);
            for (size_t b = 0; b < p->n_boxes; b++)
                fprintf(gp, "%s'fig7-data.csv' using ($1==%d?$2:1/0):3:4 with yerrorbars pt 7 lc %zu "
                            "title 'L = %d'%s",
                        b ? ", \\\n     " : "", p->boxes[b], b + 1, p->boxes[b], "");
            if (isfinite(chi0))
                for (size_t b = 0; b < p->n_boxes; b++)
                    fprintf(gp, ", \\\n     [1:3] R(x, %d) with lines lc %zu notitle", p->boxes[b], b + 1);
            fputc('\n', gp);
            st = tf_close(&g);
        }
    }
    /* figures 8, 9: mobility for the fig3 box */
    int c3_wc = col(&p3, "w_c"), c3_beta = col(&p3, "beta"), c3_be = col(&p3, "beta_err"),
        c3_x = col(&p3, "x");
    if (st == 0) {
        FILE *gp;
        textfile g;
        st = write_gp(fig, "fig8-mobility.gp",
                      "set output 'fig8-mobility.png'\nset xlabel 'rho'\nset ylabel 'mu'\nset logscale y\n",
                      &gp, &g);
        if (st == 0) {
            fprintf(gp, "set title 'Figure 8: mobility against density, L = %d, with F5 fits'\nplot ", p->fig3_box);
            plot_points(gp, &p3, "fig8", "1:2:3", "1:4");
            st = tf_close(&g);
        }
        if (st == 0)
            st = copy_point_tables(dir, fig, &p3, "mobility", "fig8");
    }
    if (st == 0 && (f = tf_open(&t, fig, "fig9-data.csv")) != NULL) {
        fputs("w_c,x,beta,beta_err\n", f);
        for (size_t r = 0; r < p3.n_rows; r++)
            if (isfinite(num(&p3, r, c3_beta)) && isfinite(num(&p3, r, c3_x)))
                fprintf(f, "%s,%.6g,%.6g,%.4g\n", str(&p3, r, c3_wc), num(&p3, r, c3_x), num(&p3, r, c3_beta),
                        num(&p3, r, c3_be));
        st = tf_close(&t);
    }
    if (st == 0) {
        FILE *gp;
        textfile g;
        st = write_gp(fig, "fig9-beta.gp",
                      "set output 'fig9-beta.png'\nset logscale x\nset xlabel 'w_c / w_c*'\nset ylabel 'beta (F5)'\n",
                      &gp, &g);
        if (st == 0) {
            fprintf(gp, "set title 'Figure 9: the mobility exponent, L = %d'\nplot 'fig9-data.csv' using 2:3:4 "
                        "with yerrorbars pt 7 title 'beta', 4 with lines dt 2 title 'paper: about 4 below w_c*', "
                        "1.5 with lines dt 3 title 'paper: about 3/2 above'\n",
                    p->fig3_box);
            st = tf_close(&g);
        }
    }
    table_free(&pts);
    table_free(&th);
    table_free(&p3);
    return st;
}

static int run_gnuplot(const char *fig)
{
    static const char *const scripts[] = {"fig3-rho-t.gp", "fig4-rho-inf.gp", "fig5-wcstar.gp",
                                          "fig6-collapse.gp", "fig7-janssen.gp", "fig8-mobility.gp",
                                          "fig9-beta.gp"};
    if (system("command -v gnuplot >/dev/null 2>&1") != 0) {
        cli_say("error: gnuplot not found (install Debian's gnuplot-nox); the plots' data and scripts "
                "are in %s", fig);
        return EXIT_RUNTIME;
    }
    char log[PATH_MAX + 32];
    snprintf(log, sizeof log, "%s/gnuplot.log", fig);
    (void)unlink(log); /* this run's messages only */
    for (size_t k = 0; k < sizeof scripts / sizeof scripts[0]; k++) {
        char cmd[2 * PATH_MAX + 128];
        snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot '%s' 2>>gnuplot.log", fig, scripts[k]);
        if (system(cmd) != 0) {
            cli_say("%s/%s: error: gnuplot failed (see %s/gnuplot.log)", fig, scripts[k], fig);
            return EXIT_RUNTIME;
        }
    }
    return 0;
}

/* ------------------------------------------------------------ report */

static int report(const char *dir, const preset *p, double fill, double fill_sd, double seconds,
                  const char *fig3_note)
{
    char path[2 * PATH_MAX];
    table pts, th, p3;
    snprintf(path, sizeof path, "%s/analysis/points.csv", dir);
    int st = table_read(path, &pts);
    snprintf(path, sizeof path, "%s/analysis/thresholds.csv", dir);
    if (st == 0)
        st = table_read(path, &th);
    snprintf(path, sizeof path, "%s/analysis-fig3/points.csv", dir);
    if (st == 0)
        st = table_read(path, &p3);
    static const char *const sum_keys[4] = {"F3_slope_origin", "F3_slope_origin_err", "F4_chi0",
                                            "F4_chi0_err"};
    double sum_vals[4];
    read_summary(dir, sum_keys, sum_vals, 4);
    double slope = sum_vals[0], slope_err = sum_vals[1], chi0 = sum_vals[2], chi0_err = sum_vals[3];
    if (st != 0)
        return st;
    int c_w = col(&pts, "width"), c_wc = col(&pts, "w_c"), c_ri = col(&pts, "rho_inf"),
        c_re = col(&pts, "rho_inf_err"), c_x = col(&pts, "x"), c_R = col(&pts, "R_late"),
        c_Re = col(&pts, "R_late_err");
    int Lmax = p->boxes[p->n_boxes - 1];
    /* rho_inf at w_c = inf, largest box */
    double ri_inf = NAN, ri_inf_err = NAN, R_low = NAN, R_low_err = NAN, R_3 = NAN, R_3_err = NAN,
           x_low = NAN, x_3 = NAN;
    for (size_t r = 0; r < pts.n_rows; r++) {
        if (num(&pts, r, c_w) != Lmax)
            continue;
        double x = num(&pts, r, c_x);
        if (isinf(num(&pts, r, c_wc))) {
            ri_inf = num(&pts, r, c_ri);
            ri_inf_err = num(&pts, r, c_re);
        }
        if (isfinite(x) && (isnan(x_low) || x < x_low)) {
            x_low = x;
            R_low = num(&pts, r, c_R);
            R_low_err = num(&pts, r, c_Re);
        }
        if (isfinite(x) && (isnan(x_3) || fabs(log(x / 3.0)) < fabs(log(x_3 / 3.0)))) {
            x_3 = x;
            R_3 = num(&pts, r, c_R);
            R_3_err = num(&pts, r, c_Re);
        }
    }
    /* the change of rho_inf across w_c* (F2): 2b over the lower plateau a - b */
    int t_w = col(&th, "width"), t_a = col(&th, "a"), t_ae = col(&th, "a_err"), t_b = col(&th, "b"),
        t_be = col(&th, "b_err"), t_ws = col(&th, "wc_star"), t_we = col(&th, "wc_star_err");
    double change = NAN, change_err = NAN;
    for (size_t r = 0; r < th.n_rows; r++)
        if (num(&th, r, t_w) == Lmax && isfinite(num(&th, r, t_b))) {
            double a = num(&th, r, t_a), b = num(&th, r, t_b), ea = num(&th, r, t_ae), eb = num(&th, r, t_be);
            change = 2 * b / (a - b);
            /* d/da = -2b/(a-b)^2, d/db = 2a/(a-b)^2 (correlation neglected) */
            change_err = sqrt(pow(2 * b / ((a - b) * (a - b)) * ea, 2) + pow(2 * a / ((a - b) * (a - b)) * eb, 2));
        }
    /* beta below and above w_c* for the fig3 box */
    int c3_beta = col(&p3, "beta"), c3_be = col(&p3, "beta_err"), c3_x = col(&p3, "x");
    double bs[2] = {0, 0}, bw[2] = {0, 0};
    size_t bn[2] = {0, 0};
    for (size_t r = 0; r < p3.n_rows; r++) {
        double beta = num(&p3, r, c3_beta), e = num(&p3, r, c3_be), x = num(&p3, r, c3_x);
        if (!isfinite(beta) || !isfinite(x) || !(e > 0))
            continue;
        int side = x > 1.0;
        bs[side] += beta / (e * e);
        bw[side] += 1 / (e * e);
        bn[side]++;
    }
    textfile t;
    FILE *f = tf_open(&t, dir, "report.md");
    if (f == NULL)
        return t.status;
    fprintf(f, "# The friction Tetris model: the paper's results, reproduced by frictris\n\n");
    fprintf(f, "Preset **%s** (spec/ANALYSIS.md): boxes L = H =", p->name);
    for (size_t b = 0; b < p->n_boxes; b++)
        fprintf(f, " %d", p->boxes[b]);
    fprintf(f, ", %u taps, %u seeds per point; figures 3, 8 and 9 at %s. Made by `frictris paper%s` "
               "(frictris %s, spec/MODEL.md %s) in %.0f s (%.1f min) on this machine, summed over "
               "the invocations that made it.\n\n",
            p->taps, p->seeds, fig3_note, p == &FULL ? " --full" : "", FT_VERSION, FT_SPEC_VERSION,
            seconds, seconds / 60);
    fprintf(f, "## Numbers\n\n| quantity | frictris | paper | note |\n|---|---|---|---|\n");
    fprintf(f, "| fill fraction of the rain N/sites (L = 40, 5 seeds, mean +- sd) | %.3f +- %.3f | about 2/3 | "
               "R8's rain (a grain falls until both DL and DR are closed) packs to about 3/4: the paper's "
               "deposition rule is not specified and is evidently looser |\n", fill, fill_sd);
    fprintf(f, "| rho_inf at w_c = inf (L = %d, F1) | %.3f +- %.3f | about 0.96 | %s |\n", Lmax, ri_inf,
            ri_inf_err,
            fabs(ri_inf - 0.96) <= 2 * ri_inf_err + 0.01 ? "agrees"
                                                        : "F1 extrapolates rho(t) to t = inf: with few taps it "
                                                          "is poorly bounded; more taps narrow it");
    fprintf(f, "| w_c* / L (F3, through the origin) | %.3f +- %.3f | 0.43 | %s |\n", slope, slope_err,
            fabs(slope - 0.43) <= 2 * slope_err ? "agrees within two standard errors"
                                                : "differs by more than two standard errors; see figure 5");
    fprintf(f, "| change of rho_inf across w_c* (F2, L = %d: 2b / (a - b)) | %.0f%% +- %.0f%% | about 25%% | "
               "%s |\n", Lmax, 100 * change, 100 * change_err,
            fabs(change - 0.25) <= 2 * change_err ? "agrees"
                                                  : "our rain starts denser (3/4, not 2/3), which leaves less "
                                                    "room to compact below w_c*");
    fprintf(f, "| R at the smallest w_c/w_c* = %.2f, and at w_c/w_c* = %.2f (L = %d) | %.3f +- %.3f, "
               "%.4f +- %.4f | R falls towards 0 as w_c grows | %s |\n", x_low, x_3, Lmax, R_low, R_low_err,
            R_3, R_3_err, R_3 < R_low ? "falls, as in the paper (R = 0 at w_c = inf by R13)" : "does not fall");
    fprintf(f, "| Janssen's chi_0 (F4, rows; fitted on 1 <= w_c/w_c* <= 3) | %.3g +- %.2g | (a fit parameter) | "
               "%s |\n", chi0, chi0_err,
            R_3 < 0.2 * R_low ? "in frictris R is already near 0 above w_c*: only frozen grains load the walls "
                                "(MODEL.md R10), and they are rare above the threshold, so the fit sees R close "
                                "to 0 and chi_0 is large and poorly determined; the Janssen shape shows below "
                                "w_c* (figure 7)"
                              : "chi = chi_0 w_c / w_c*");
    for (int side = 0; side < 2; side++) {
        double mean = bn[side] ? bs[side] / bw[side] : NAN, err = bn[side] ? 1 / sqrt(bw[side]) : NAN;
        fprintf(f, "| beta %s w_c* (F5, L = %d, weighted mean of %zu points) | %.2f +- %.2f | about %s | %s |\n",
                side ? "above" : "below", p->fig3_box, bn[side], mean, err, side ? "3/2" : "4",
                bn[side] == 0 ? "no point could be fitted"
                : fabs(mean - (side ? 1.5 : 4.0)) <= 2 * err + 0.25 ? "agrees"
                : "differs: mu is small and noisy and the power law is fitted over a short range of "
                  "rho_inf - rho; the exponent depends on the window of t it is fitted on");
    }
    fprintf(f, "\n## Thresholds (F2, per box)\n\n| L | w_c* | error | w_c* / L |\n|---|---|---|---|\n");
    for (size_t r = 0; r < th.n_rows; r++)
        fprintf(f, "| %g | %.2f | %.2f | %.3f |\n", num(&th, r, t_w), num(&th, r, t_ws), num(&th, r, t_we),
                num(&th, r, t_ws) / num(&th, r, t_w));
    fprintf(f, "\n## Figures\n\nEach plot's data is beside it (figures/*.csv) with its gnuplot script "
               "(figures/*.gp): `cd figures && gnuplot fig4-rho-inf.gp` redraws it.\n\n");
    fprintf(f, "**Figure 1.** The initial rain packing (L = 40, seed 1), grey by orientation; below, the "
               "grains whose load reaches w_c = 12.\n\n![rain](figures/fig1-rain-grains.png)\n"
               "![frozen](figures/fig1-rain-frozen-wc12.png)\n\n");
    fprintf(f, "**Figure 2.** Configurations after %u taps (L = %d) for w_c = 2, 4, 12, 16, 32, 64, and "
               "below them their frozen grains.\n\n", p->fig2_taps, p->fig2_box);
    for (size_t k = 0; k < sizeof FIG2_WC / sizeof FIG2_WC[0]; k++)
        fprintf(f, "![w_c = %d](figures/fig2-wc%d.png) ", FIG2_WC[k], FIG2_WC[k]);
    fputs("\n\n", f);
    for (size_t k = 0; k < sizeof FIG2_WC / sizeof FIG2_WC[0]; k++)
        fprintf(f, "![frozen, w_c = %d](figures/fig2-wc%d-frozen.png) ", FIG2_WC[k], FIG2_WC[k]);
    fprintf(f, "\n\n**Figure 3.** rho(t) on a log time axis (%s), with the F1 fits.\n\n"
               "![fig3](figures/fig3-rho-t.png)\n\n", fig3_note);
    fprintf(f, "**Figure 4.** rho_inf against w_c for each L, with the F2 fits.\n\n![fig4](figures/fig4-rho-inf.png)\n\n");
    fprintf(f, "**Figure 5.** w_c* against L, with F3.\n\n![fig5](figures/fig5-wcstar.png)\n\n");
    fprintf(f, "**Figure 6.** rho_inf against w_c / w_c* for every L.\n\n![fig6](figures/fig6-collapse.png)\n\n");
    fprintf(f, "**Figure 7.** R against w_c / w_c*, with the F4 fit.\n\n![fig7](figures/fig7-janssen.png)\n\n");
    fprintf(f, "**Figure 8.** mu against rho for several w_c (%s), with the F5 fits.\n\n"
               "![fig8](figures/fig8-mobility.png)\n\n", fig3_note);
    fprintf(f, "**Figure 9.** beta against w_c / w_c* (%s).\n\n![fig9](figures/fig9-beta.png)\n", fig3_note);
    table_free(&pts);
    table_free(&th);
    table_free(&p3);
    return tf_close(&t);
}

/* ------------------------------------------------------------ command */

int ft_cli_paper(int argc, char **argv)
{
    const preset *p = &QUICK;
    const char *out = NULL;
    char jobs[16];
    snprintf(jobs, sizeof jobs, "%ld", sysconf(_SC_NPROCESSORS_ONLN) > 0 ? sysconf(_SC_NPROCESSORS_ONLN) : 1);
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--full") == 0)
            p = &FULL;
        else if (strcmp(argv[i], "--tiny") == 0)
            p = &TINY;
        else if (strcmp(argv[i], "--quick") == 0)
            p = &QUICK;
        else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc)
            out = argv[++i];
        else if (strcmp(argv[i], "-j") == 0 && i + 1 < argc) {
            char *end;
            long j = strtol(argv[++i], &end, 10);
            if (*end != '\0' || j < 1 || j > 1024)
                return cli_usage_error("-j %s: expected a number of processes in [1, 1024]", argv[i]);
            snprintf(jobs, sizeof jobs, "%ld", j);
        } else
            return cli_usage_error("usage: frictris paper [--quick | --full] [--out DIR] [-j N]");
    }
    char dir[PATH_MAX];
    snprintf(dir, sizeof dir, "%s", out ? out : p == &FULL ? "paper-full" : p == &TINY ? "paper-tiny" : "paper-quick");
    double start = cli_now();
    char fig[PATH_MAX + 16], log[PATH_MAX + 16];
    snprintf(fig, sizeof fig, "%s/figures", dir);
    snprintf(log, sizeof log, "%s/log.txt", dir);
    int st = mkdirs(fig);
    if (st == 0)
        st = write_sweeps(dir, p);
    for (size_t b = 0; b < p->n_boxes && st == 0; b++) {
        char name[32];
        snprintf(name, sizeof name, "L%d.sweep", p->boxes[b]);
        st = run_sweep(dir, name, jobs, log);
    }
    if (st == 0)
        st = run_sweep(dir, "fig3.sweep", jobs, log);
    if (st == 0)
        st = run_sweep(dir, "fig2.sweep", jobs, log);
    if (st == 0) {
        fprintf(stderr, "frictris: paper: fits\n");
        char a0[] = "frictris", a1[] = "fit", as[] = "--sweep", ao[] = "--out";
        char *argv_fit[2 * 8 + 5];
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
        argv_fit[k++] = ao;
        argv_fit[k++] = an;
        argv_fit[k] = NULL;
        st = run_quiet(ft_cli_fit, argv_fit, log);
        char r3[PATH_MAX + 32], a3[PATH_MAX + 32];
        snprintf(r3, sizeof r3, "%s/runs/fig3", dir);
        snprintf(a3, sizeof a3, "%s/analysis-fig3", dir);
        char *argv3[] = {a0, a1, as, r3, ao, a3, NULL};
        if (st == 0)
            st = run_quiet(ft_cli_fit, argv3, log);
    }
    double fill = NAN, fill_sd = NAN;
    char note[64] = "";
    if (st == 0) {
        fprintf(stderr, "frictris: paper: figures\n");
        st = figure1(fig, &fill, &fill_sd);
    }
    if (st == 0)
        st = figure2(dir, fig, p);
    if (st == 0)
        st = plots(dir, fig, p, note, sizeof note);
    if (st == 0)
        st = run_gnuplot(fig);
    /* A resumed invocation does not redo finished runs, so its own time
     * says little: the report gives the time summed over the invocations
     * that made the directory, kept in DIR/seconds.txt. */
    double total = cli_now() - start;
    if (st == 0) {
        char sp[PATH_MAX + 16];
        snprintf(sp, sizeof sp, "%s/seconds.txt", dir);
        FILE *sf = fopen(sp, "r");
        double before = 0;
        if (sf != NULL) {
            if (fscanf(sf, "%lf", &before) != 1 || !(before >= 0))
                before = 0;
            fclose(sf);
        }
        total += before;
        sf = fopen(sp, "w");
        if (sf != NULL) {
            fprintf(sf, "%.1f\n", total);
            fclose(sf);
        }
    }
    if (st == 0)
        st = report(dir, p, fill, fill_sd, total, note);
    if (st == 0)
        printf("report: %s/report.md (%.0f s)\n", dir, cli_now() - start);
    return st;
}
