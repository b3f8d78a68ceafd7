/* trace.c - the trace format (spec/FORMATS.md section 3): one line per tap,
 * t then the recorded observables, reals with "%.17g" so that they read
 * back exactly; the writer and the reader. */
#include "frictris/io.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

ft_error ft_trace_write_header(unsigned record, FILE *out)
{
    int bad = fputc('t', out) == EOF;
    for (size_t k = 0; k < FT_OBS_COUNT; k++)
        if (record & (1u << k))
            bad |= fprintf(out, ",%s", ft_obs_name(k)) < 0;
    bad |= fputc('\n', out) == EOF;
    return bad ? FT_ERR_IO : FT_OK;
}

ft_error ft_trace_write_line(unsigned record, const ft_obs *obs, FILE *out)
{
    /* "%.17g" reads back to the same binary64 (FORMATS.md section 3). */
    double v[4] = {obs->rho, obs->mu, obs->R, obs->phi};
    int bad = fprintf(out, "%" PRIu64, obs->t) < 0;
    for (int k = 0; k < 4; k++)
        if (record & (1u << k))
            bad |= fprintf(out, ",%.17g", v[k]) < 0;
    if (record & FT_REC_N)
        bad |= fprintf(out, ",%zu", obs->N) < 0;
    bad |= fputc('\n', out) == EOF;
    return bad ? FT_ERR_IO : FT_OK;
}

void ft_trace_clear(ft_trace *tr)
{
    if (tr == NULL)
        return;
    free(tr->t);
    free(tr->rho);
    free(tr->mu);
    free(tr->R);
    free(tr->phi);
    memset(tr, 0, sizeof *tr);
}

/* The header: which column holds which observable (col_of[k] for
 * observable k, -1 if not recorded); the number of columns. */
static ft_error read_header(const char *text, size_t hlen, const char *file, int *col_of,
                            int *ncols, ft_diag *diag)
{
    if (hlen < 1 || text[0] != 't' || (hlen > 1 && text[1] != ',')) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 1, "not a trace: the header must start with t");
        return FT_ERR_SYNTAX;
    }
    for (size_t k = 0; k < FT_OBS_COUNT; k++)
        col_of[k] = -1;
    *ncols = 1;
    for (size_t p = 1; p < hlen;) {
        size_t q = p + 1;
        while (q < hlen && text[q] != ',')
            q++;
        int found = -1;
        for (size_t k = 0; k < FT_OBS_COUNT; k++)
            if (strlen(ft_obs_name(k)) == q - p - 1 &&
                strncmp(text + p + 1, ft_obs_name(k), q - p - 1) == 0)
                found = (int)k;
        if (found < 0 || col_of[found] >= 0) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, p + 2,
                        "unknown or repeated column in the header");
            return FT_ERR_SYNTAX;
        }
        col_of[found] = (*ncols)++;
        p = q;
    }
    return FT_OK;
}

/* One data line [p, e) into v (at most 6 values, the most a header can
 * name): their number (7 for a line with more), or 0 after a diagnostic. */
static int read_values(const char *p, const char *e, const char *file, size_t line, double *v,
                       ft_diag *diag)
{
    int k = 0;
    for (const char *q = p; q < e;) {
        if (k == 6)
            return 7;
        char *stop;
        v[k++] = strtod(q, &stop);
        if (stop == q || (stop < e && *stop != ',')) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, line, (size_t)(q - p) + 1, "not a number");
            return 0;
        }
        q = stop < e ? stop + 1 : e;
    }
    return k;
}

static ft_error allocate(ft_trace *tr, size_t cap)
{
    tr->t = malloc(cap * sizeof *tr->t);
    tr->rho = malloc(cap * sizeof *tr->rho);
    tr->mu = malloc(cap * sizeof *tr->mu);
    tr->R = malloc(cap * sizeof *tr->R);
    tr->phi = malloc(cap * sizeof *tr->phi);
    return tr->t && tr->rho && tr->mu && tr->R && tr->phi ? FT_OK : FT_ERR_NOMEM;
}

/* The data lines after the header (which ends at nl). */
static ft_error read_lines(const char *nl, const char *end, const char *file, const int *col_of,
                           int ncols, ft_trace *tr, size_t *line, ft_diag *diag)
{
    for (const char *p = nl + 1; p < end;) {
        ++*line;
        const char *e = memchr(p, '\n', (size_t)(end - p));
        if (e == NULL)
            e = end;
        if (e == p) { /* an empty last line */
            p = e + 1;
            continue;
        }
        double v[6] = {NAN, NAN, NAN, NAN, NAN, NAN};
        int k = read_values(p, e, file, *line, v, diag);
        if (k == 0)
            return FT_ERR_SYNTAX;
        if (k != ncols) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, *line, 0, "%d values, the header has %d columns",
                        k, ncols);
            return FT_ERR_SYNTAX;
        }
        size_t i = tr->n++;
        double *col[4] = {tr->rho, tr->mu, tr->R, tr->phi};
        tr->t[i] = v[0];
        for (int c = 0; c < 4; c++)
            col[c][i] = col_of[c] > 0 ? v[col_of[c]] : NAN;
        p = e + 1;
    }
    return FT_OK;
}

ft_error ft_trace_parse(const char *text, size_t len, const char *file, ft_trace *tr, ft_diag *diag)
{
    memset(tr, 0, sizeof *tr);
    ft_diag_clear(diag);
    const char *nl = memchr(text, '\n', len);
    if (nl == NULL || len == 0) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 1, "not a trace: expected a header line t,...");
        return FT_ERR_SYNTAX;
    }
    int col_of[FT_OBS_COUNT], ncols = 0;
    ft_error err = read_header(text, (size_t)(nl - text), file, col_of, &ncols, diag);
    if (err != FT_OK)
        return err;
    size_t lines = 0;
    for (size_t i = 0; i < len; i++)
        lines += text[i] == '\n';
    size_t line = 1;
    err = allocate(tr, lines + 1);
    if (err == FT_OK)
        err = read_lines(nl, text + len, file, col_of, ncols, tr, &line, diag);
    if (err == FT_OK && tr->n < 2) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, 0, "a trace needs t = 0 and at least one tap");
        err = FT_ERR_SYNTAX;
    }
    if (err != FT_OK)
        ft_trace_clear(tr);
    return err;
}
