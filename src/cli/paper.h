/* paper.h - frictris paper (spec/ANALYSIS.md, "The reproduction"): what its
 * parts share.  cmd_paper.c runs the sweeps and the fits, paper_figures.c
 * draws the pictures and writes the plots' data and gnuplot scripts (from
 * the templates of paper/, embedded at build time), paper_report.c writes
 * report.md. */
#ifndef FT_CLI_PAPER_H
#define FT_CLI_PAPER_H

#include "util.h"

/* A preset: the boxes, taps and seeds of the sweeps, and the figures'. */
typedef struct paper_preset {
    const char *name;
    int boxes[8];
    size_t n_boxes;
    unsigned taps, seeds;
    int fig3_box;
    double fig3_scale; /* w_c of figure 3 = the paper's times this */
    int fig2_box;
    unsigned fig2_taps;
    const char *option; /* " --full", or "" */
    int study[2];       /* F6's boxes (spec/ANALYSIS.md) */
    unsigned resamples; /* A4's and A6's resamples */
    int long_boxes[2];  /* A5's check: three points of each, long_factor x taps */
    unsigned long_factor;
    int shape_h;  /* the box's shape: H fixed with widths shape[k], W = shape_h with */
    int shape[3]; /* heights shape[k] */
} paper_preset;

/* The version of spec/ANALYSIS.md the report follows. */
#define PAPER_ANALYSIS_VERSION "2.0.0"

/* The rain's two readings (MODEL.md R8): rain_stop = full in DIR, and
 * rain_stop = first_reject in DIR/PAPER_SECOND. */
#define PAPER_SECOND "first_reject"

/* The rain's fill fraction N / sites and the bottom region's rho(0) at
 * L = 40 over seeds 1-5 (mean, sd), for rain_stop = first_reject when
 * first_reject. */
typedef struct paper_fill {
    double fill, fill_sd, rho0, rho0_sd;
} paper_fill;
int paper_fill_of(int first_reject, paper_fill *out);

extern const int PAPER_FIG2_WC[6]; /* figure 2's thresholds */

/* A CSV table read back: header names and rows of fields. */
typedef struct paper_table {
    char *text;
    size_t n_cols, n_rows;
    char **cell; /* n_rows * n_cols */
    char *head[64];
} paper_table;

int paper_table_read(const char *path, paper_table *t);
void paper_table_free(paper_table *t);
/* The column named name, or -1; row r's value (NaN for -1 or an empty
 * field, +inf for "inf") or text. */
int paper_col(const paper_table *t, const char *name);
double paper_num(const paper_table *t, size_t r, int c);
const char *paper_str(const paper_table *t, size_t r, int c);
/* The analysis's tables: DIR/analysis/points.csv, thresholds.csv and
 * DIR/analysis-fig3/points.csv. */
int paper_tables_read(const char *dir, paper_table *pts, paper_table *th, paper_table *p3);

/* The values of keys in DIR/analysis/summary.txt ("key value" lines); NaN
 * for a key it lacks (a fit that could not be made). */
void paper_read_summary(const char *dir, const char *const *keys, double *vals, size_t n);

/* The figures: 1 (the rain, and its fill fraction over 5 seeds), 2 (the
 * configurations of fig2's sweep), 3-9 (data and scripts; note: "L = ..."
 * of figures 3, 8, 9), and the plots drawn by gnuplot. */
int paper_figure1(const char *fig);
int paper_figure2(const char *dir, const char *fig, const paper_preset *p);
int paper_plots(const char *dir, const char *fig, const paper_preset *p, char *note, size_t size);
/* The plots drawn by the gnuplot at gnuplot (paper_find_gnuplot's). */
int paper_gnuplot(const char *fig, const char *gnuplot);
/* gnuplot found on PATH (cli_find_program) into file, before any work; 0,
 * or EXIT_RUNTIME after "error: gnuplot not found on PATH ...". */
int paper_find_gnuplot(char *file, size_t size);

/* Figures 7 (the walls: data, F4, F7 and Janssen with chi_0 = 1) and 10
 * (F6: beta against w_c / w_c* for every choice, one plot per study box),
 * from DIR/analysis and DIR/analysis-mobility. */
int paper_figure7(const char *dir, const char *fig, const paper_preset *p);
int paper_figure10(const char *dir, const char *fig, const paper_preset *p);

/* DIR/report.md; fills: [0] the first reading's, [1] the second's. */
int paper_report(const char *dir, const paper_preset *p, const paper_fill *fills, double seconds,
                 const char *fig3_note);

/* The gnuplot templates (paper/NAME.gp, embedded by embed.cmake). */
extern const char paper_gp_head[], paper_gp_fig2_panels[], paper_gp_fig3_rho_t[],
    paper_gp_fig4_rho_inf[], paper_gp_fig5_wcstar[], paper_gp_fig6_collapse[],
    paper_gp_fig7_janssen[], paper_gp_fig8_mobility[], paper_gp_fig9_beta[],
    paper_gp_fig10_beta_study[];

#endif /* FT_CLI_PAPER_H */
