/* sweep_index.c - a sweep folder's index.csv (spec/FORMATS.md section 8,
 * "The folder"): one line per run with its values, its trace and its map;
 * the writer and the reader. */
#include "frictris/io.h"

#include <stdlib.h>
#include <string.h>

ft_error ft_sweep_index_write(const ft_sweep *sw, FILE *out)
{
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
    row *rows;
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
    size_t n = ft_csv_split(line, t->rows[t->n_rows].cell, FT_SWEEP_INDEX_MAX_COLUMNS);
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

ft_error ft_sweep_index_parse(const char *text, size_t len, const char *file, ft_sweep_index **out,
                              ft_diag *diag)
{
    *out = NULL;
    ft_diag_clear(diag);
    ft_sweep_index *t = calloc(1, sizeof *t);
    if (t == NULL)
        return FT_ERR_NOMEM;
    size_t lines = 0;
    for (size_t i = 0; i < len; i++)
        lines += text[i] == '\n';
    t->text = malloc(len + 1);
    t->rows = calloc(lines + 1, sizeof *t->rows);
    ft_error err = t->text && t->rows ? FT_OK : FT_ERR_NOMEM;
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
    if (err != FT_OK) {
        ft_sweep_index_free(t);
        return err;
    }
    *out = t;
    return FT_OK;
}

size_t ft_sweep_index_columns(const ft_sweep_index *idx) { return idx->n_cols; }
size_t ft_sweep_index_rows(const ft_sweep_index *idx) { return idx->n_rows; }
const char *ft_sweep_index_header(const ft_sweep_index *idx, size_t c)
{
    return c < idx->n_cols ? idx->header[c] : NULL;
}

const char *ft_sweep_index_cell(const ft_sweep_index *idx, size_t r, size_t c)
{
    return r < idx->n_rows && c < idx->n_cols ? idx->rows[r].cell[c] : NULL;
}

int ft_sweep_index_find(const ft_sweep_index *idx, const char *name)
{
    for (size_t c = 0; c < idx->n_cols; c++)
        if (strcmp(idx->header[c], name) == 0)
            return (int)c;
    return -1;
}
