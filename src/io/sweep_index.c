/* sweep_index.c - a sweep folder's index.csv (spec/FORMATS.md section 8,
 * "The folder"): one line per run with its values, its trace and its map;
 * the writer and the reader. */
#include "frictris/io.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

ft_error ft_sweep_index_write(const ft_sweep *sw, FILE *out)
{
    if (sw == NULL || out == NULL)
        return FT_ERR_ARG;
    fputs("run", out);
    for (size_t k = 0; k < ft_sweep_columns(sw); k++)
        fprintf(out, ",%s", ft_sweep_column(sw, k));
    fprintf(out, ",trace%s\n", ft_sweep_maps(sw) ? ",map" : "");
    for (size_t i = 0; i < ft_sweep_runs(sw); i++) {
        char name[1024], v[FT_PATH_MAX];
        ft_sweep_name(sw, i, name, sizeof name);
        fprintf(out, "%zu", i);
        for (size_t k = 0; k < ft_sweep_columns(sw); k++) {
            ft_sweep_value(sw, i, k, v, sizeof v);
            fputc(',', out);
            (void)ft_csv_write_field(v, out);
        }
        fprintf(out, ",runs/%s.csv", name);
        if (ft_sweep_maps(sw))
            fprintf(out, ",runs/%s.map", name);
        fputc('\n', out);
    }
    return ferror(out) ? FT_ERR_IO : FT_OK;
}

typedef struct row {
    char *cell[FT_SWEEP_INDEX_MAX_COLUMNS];
} row;

struct ft_sweep_index {
    char *text; /* the copy the cells point into */
    size_t n_cols, n_rows;
    char *header[FT_SWEEP_INDEX_MAX_COLUMNS];
    row *rows; /* n_rows of cap (grown by rows read, not by lines) */
    size_t cap;
};

void ft_sweep_index_free(ft_sweep_index *idx)
{
    if (idx == NULL)
        return;
    free(idx->text);
    free(idx->rows);
    free(idx);
}

/* Line k (counting the lines that are not empty): the header when k = 1,
 * else a row. */
static ft_error read_line(ft_sweep_index *t, char *line, size_t k, const char *file, ft_diag *diag)
{
    if (k == 1) {
        t->n_cols = ft_csv_split(line, t->header, FT_SWEEP_INDEX_MAX_COLUMNS);
        if (t->n_cols == 0 || t->n_cols > FT_SWEEP_INDEX_MAX_COLUMNS) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 0, "%s",
                        t->n_cols ? "more than 24 columns" : "a quoted field is not closed");
            return FT_ERR_SYNTAX;
        }
        return FT_OK;
    }
    char *cell[FT_SWEEP_INDEX_MAX_COLUMNS];
    size_t n = ft_csv_split(line, cell, FT_SWEEP_INDEX_MAX_COLUMNS);
    if (n == 0) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, k, 0,
                    "a quoted field is not closed, or text follows its closing quote");
        return FT_ERR_SYNTAX;
    }
    if (n != t->n_cols) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, k, 0, "%zu fields, the header has %zu", n,
                    t->n_cols);
        return FT_ERR_SYNTAX;
    }
    if (t->n_rows == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 64;
        row *bigger = realloc(t->rows, cap * sizeof *bigger);
        if (bigger == NULL)
            return FT_ERR_NOMEM;
        t->rows = bigger;
        t->cap = cap;
    }
    memcpy(t->rows[t->n_rows].cell, cell, sizeof cell);
    t->n_rows++;
    return FT_OK;
}

/* The lines of t->text[0 .. len), split in place. */
static ft_error read_lines(ft_sweep_index *t, size_t len, const char *file, ft_diag *diag)
{
    size_t k = 0;
    for (char *p = t->text, *end = t->text + len; p < end;) {
        char *line = p, *nl = memchr(p, '\n', (size_t)(end - p));
        if (nl != NULL)
            *nl = '\0';
        p = nl != NULL ? nl + 1 : end;
        if (*line == '\0')
            continue;
        ft_error err = read_line(t, line, ++k, file, diag);
        if (err != FT_OK)
            return err;
    }
    return FT_OK;
}

/* A path of an index (a run's trace or map) names a file inside the
 * folder: relative, without "." or ".." parts or empty ones. */
static bool confined(const char *path)
{
    if (path[0] == '\0' || path[0] == '/')
        return false;
    for (const char *p = path;;) {
        const char *slash = strchr(p, '/');
        size_t n = slash ? (size_t)(slash - p) : strlen(p);
        if (n == 0 || (n == 1 && p[0] == '.') || (n == 2 && p[0] == '.' && p[1] == '.'))
            return false;
        if (slash == NULL)
            return true;
        p = slash + 1;
    }
}

/* A decimal integer, no sign, no leading zero: its value (at most
 * 2^53), or -1. */
static double whole_number(const char *s)
{
    size_t n = strlen(s);
    if (n == 0 || n > 15 || (s[0] == '0' && n > 1))
        return -1;
    double v = 0;
    for (size_t i = 0; i < n; i++) {
        if (s[i] < '0' || s[i] > '9')
            return -1;
        v = v * 10 + (s[i] - '0');
    }
    return v;
}

/* The cells the program reads: run (the row's number, from 0), seed (a
 * seed), the box and threshold as scene values, and the files' paths,
 * confined to the folder.  Line numbers count the lines that are not
 * empty, as read_line's. */
static ft_error check_cells(const ft_sweep_index *t, const char *file, ft_diag *diag)
{
    static const char *const scene_cols[] = {"width", "height", "w_c"};
    int c_scene[3], c_trace = ft_sweep_index_find(t, "trace"),
                    c_map = ft_sweep_index_find(t, "map"), c_seed = ft_sweep_index_find(t, "seed");
    for (int k = 0; k < 3; k++)
        c_scene[k] = ft_sweep_index_find(t, scene_cols[k]);
    ft_scene sc;
    ft_scene_init(&sc);
    ft_error err = FT_OK;
    for (size_t r = 0; r < t->n_rows && err == FT_OK; r++) {
        const row *rw = &t->rows[r];
        size_t line = r + 2;
        /* a cell's column: cells point into the line where they start */
        char *const *cell = rw->cell;
#define COLUMN(c) ((size_t)(cell[c] - cell[0]) + 1)
        if (whole_number(cell[0]) != (double)r) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, line, 1,
                        "run = %.40s: expected the run's number, %zu", cell[0], r);
            err = FT_ERR_SYNTAX;
            break;
        }
        double seed = whole_number(cell[c_seed]);
        if (seed < 1 || seed > 4294967295.0) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, line, COLUMN(c_seed),
                        "seed = %.40s: expected a seed, an integer in [1, 4294967295]",
                        cell[c_seed]);
            err = FT_ERR_SYNTAX;
            break;
        }
        for (int k = 0; k < 3 && err == FT_OK; k++) {
            if (c_scene[k] < 0)
                continue;
            char arg[600];
            snprintf(arg, sizeof arg, "%s=%.500s", scene_cols[k], cell[c_scene[k]]);
            ft_diag d;
            err = ft_scene_set(&sc, arg, NULL, NULL, &d);
            if (err != FT_OK && err != FT_ERR_NOMEM)
                ft_diag_set(diag, err, file, line, COLUMN(c_scene[k]), "%s", d.text);
        }
        for (int k = 0; k < 2 && err == FT_OK; k++) {
            int c = k == 0 ? c_trace : c_map;
            if (c >= 0 && !confined(cell[c])) {
                ft_diag_set(diag, FT_ERR_SYNTAX, file, line, COLUMN(c),
                            "%s = %.300s: a run's file must be a path inside the sweep folder "
                            "(relative, without '..')",
                            k == 0 ? "trace" : "map", cell[c]);
                err = FT_ERR_SYNTAX;
            }
        }
#undef COLUMN
    }
    ft_scene_clear(&sc);
    return err;
}

ft_error ft_sweep_index_parse(const char *text, size_t len, const char *file, ft_sweep_index **out,
                              ft_diag *diag)
{
    if (out != NULL)
        *out = NULL;
    if (text == NULL || out == NULL)
        return FT_ERR_ARG;
    *out = NULL;
    ft_diag_clear(diag);
    ft_sweep_index *t = calloc(1, sizeof *t);
    if (t == NULL) {
        ft_diag_set(diag, FT_ERR_NOMEM, file, 0, 0, "out of memory");
        return FT_ERR_NOMEM;
    }
    t->text = malloc(len + 1);
    ft_error err = t->text ? FT_OK : FT_ERR_NOMEM;
    if (err == FT_OK) {
        memcpy(t->text, text, len);
        t->text[len] = '\0';
        err = read_lines(t, len, file, diag);
    }
    if (err == FT_OK &&
        (ft_sweep_index_find(t, "seed") < 0 || ft_sweep_index_find(t, "trace") < 0 ||
         ft_sweep_index_find(t, "run") != 0)) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, 0, 0,
                    "not a sweep index (it needs the columns run, ..., seed, trace)");
        err = FT_ERR_SYNTAX;
    }
    if (err == FT_OK)
        err = check_cells(t, file, diag);
    if (err == FT_ERR_NOMEM)
        ft_diag_set(diag, FT_ERR_NOMEM, file, 0, 0, "out of memory");
    if (err != FT_OK) {
        ft_sweep_index_free(t);
        return err;
    }
    *out = t;
    return FT_OK;
}

size_t ft_sweep_index_columns(const ft_sweep_index *idx) { return idx == NULL ? 0 : idx->n_cols; }
size_t ft_sweep_index_rows(const ft_sweep_index *idx) { return idx == NULL ? 0 : idx->n_rows; }
const char *ft_sweep_index_header(const ft_sweep_index *idx, size_t c)
{
    if (idx == NULL)
        return NULL;
    return c < idx->n_cols ? idx->header[c] : NULL;
}

const char *ft_sweep_index_cell(const ft_sweep_index *idx, size_t r, size_t c)
{
    if (idx == NULL)
        return NULL;
    return r < idx->n_rows && c < idx->n_cols ? idx->rows[r].cell[c] : NULL;
}

int ft_sweep_index_find(const ft_sweep_index *idx, const char *name)
{
    if (name == NULL || idx == NULL)
        return -1;
    for (size_t c = 0; c < idx->n_cols; c++)
        if (strcmp(idx->header[c], name) == 0)
            return (int)c;
    return -1;
}
