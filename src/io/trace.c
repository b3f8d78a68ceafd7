/* trace.c - the trace format (spec/FORMATS.md section 3): one line per tap,
 * t then the recorded observables, reals with "%.17g" so that they read
 * back exactly; the writer and the reader. */
#include "frictris/io.h"

#include <inttypes.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

size_t ft_trace_format_header(unsigned record, char *buf)
{
    if (buf == NULL)
        return 0;
    size_t n = 0;
    buf[n++] = 't';
    for (size_t k = 0; k < FT_OBS_COUNT; k++)
        if (record & (1u << k))
            n += (size_t)snprintf(buf + n, FT_TRACE_LINE_MAX - n, ",%s", ft_obs_name(k));
    buf[n++] = '\n';
    buf[n] = '\0';
    return n;
}

ft_error ft_trace_write_header(unsigned record, FILE *out)
{
    if (out == NULL)
        return FT_ERR_ARG;
    char line[FT_TRACE_LINE_MAX];
    size_t n = ft_trace_format_header(record, line);
    return fwrite(line, 1, n, out) == n ? FT_OK : FT_ERR_IO;
}

size_t ft_trace_format_line(unsigned record, const ft_obs *obs, char *buf)
{
    if (obs == NULL || buf == NULL)
        return 0;
    /* "%.17g" reads back to the same binary64 (FORMATS.md section 3): at
     * most 24 bytes a real; t <= 10^12 (13 digits), N <= 2^24 (8): so
     * 13 + 5 * 25 + 9 + 2 = 149 < 160. */
    double v[4] = {obs->rho, obs->mu, obs->R, obs->phi};
    int n = snprintf(buf, FT_TRACE_LINE_MAX, "%" PRIu64, obs->t);
    for (int k = 0; k < 4; k++)
        if (record & (1u << k))
            n += ft_snprintf(buf + n, FT_TRACE_LINE_MAX - (size_t)n, ",%.17g", v[k]);
    if (record & FT_REC_N)
        n += snprintf(buf + n, FT_TRACE_LINE_MAX - (size_t)n, ",%zu", obs->N);
    if (record & FT_REC_MU_PILE) /* R12: last, after N */
        n += ft_snprintf(buf + n, FT_TRACE_LINE_MAX - (size_t)n, ",%.17g", obs->mu_pile);
    buf[n++] = '\n';
    buf[n] = '\0';
    return (size_t)n;
}

ft_error ft_trace_write_line(unsigned record, const ft_obs *obs, FILE *out)
{
    if (obs == NULL || out == NULL)
        return FT_ERR_ARG;
    char line[FT_TRACE_LINE_MAX];
    size_t n = ft_trace_format_line(record, obs, line);
    return fwrite(line, 1, n, out) == n ? FT_OK : FT_ERR_IO;
}

/* The end of the field that starts at s[from] (a comma or n). */
static size_t field_end(const char *s, size_t n, size_t from)
{
    while (from < n && s[from] != ',')
        from++;
    return from;
}

ft_error ft_trace_line_check(unsigned record, const ft_obs *obs, const char *line, size_t len,
                             ft_diag *diag)
{
    ft_diag_clear(diag);
    if (obs == NULL || (line == NULL && len > 0))
        return FT_ERR_ARG;
    char want[FT_TRACE_LINE_MAX];
    size_t wlen = ft_trace_format_line(record, obs, want) - 1; /* its LF left out */
    if (len == wlen && memcmp(line, want, len) == 0)
        return FT_OK;
    /* the columns as the writer puts them: t, then record's in bit order */
    const char *name[1 + FT_OBS_COUNT] = {"t"};
    size_t columns = 1;
    for (size_t k = 0; k < FT_OBS_COUNT; k++)
        if (record & (1u << k))
            name[columns++] = ft_obs_name(k);
    size_t a = 0, b = 0, tlen = field_end(want, wlen, 0);
    for (size_t i = 0; i < columns; i++) {
        size_t ae = field_end(line, len, a), be = field_end(want, wlen, b);
        if (a > len || ae - a != be - b || memcmp(line + a, want + b, ae - a) != 0) {
            if (i == 0)
                ft_diag_set(diag, FT_ERR_STATE, NULL, 0, 1, "the line '%.*s', not tap %.*s's",
                            (int)(len > 24 ? 24 : len), line, (int)tlen, want);
            else if (a > len)
                ft_diag_set(diag, FT_ERR_STATE, NULL, 0, len + 1,
                            "tap %.*s's line, which has no %s (%zu columns, not %zu)", (int)tlen,
                            want, name[i], i, columns);
            else
                ft_diag_set(diag, FT_ERR_STATE, NULL, 0, a + 1,
                            "tap %.*s's line, whose %s is %.*s, not the observation's %.*s",
                            (int)tlen, want, name[i], (int)(ae - a > 40 ? 40 : ae - a), line + a,
                            (int)(be - b), want + b);
            return FT_ERR_STATE;
        }
        a = ae + 1;
        b = be + 1;
    }
    ft_diag_set(diag, FT_ERR_STATE, NULL, 0, a, "tap %.*s's line, which has more than %zu columns",
                (int)tlen, want, columns);
    return FT_ERR_STATE;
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
    free(tr->N);
    free(tr->mu_pile);
    memset(tr, 0, sizeof *tr);
}

/* A trace read as a stream (FORMATS.md section 3, "Reading"): bytes in
 * any pieces, one line at a time, so that a trace is never held as text. */
#define TRACE_MAX_LINE 1024 /* the longest line a writer makes is under 150 */

struct ft_trace_reader {
    char file[512];
    char line[TRACE_MAX_LINE + 1];
    size_t len;    /* bytes of the current line so far */
    size_t number; /* lines completed */
    bool too_long; /* the current line passed TRACE_MAX_LINE */
    int col_of[FT_OBS_COUNT], ncols;
    ft_trace tr;
    size_t cap;   /* rows allocated */
    ft_error err; /* sticky: the first error */
    ft_diag diag;
};

ft_error ft_trace_reader_new(const char *file, ft_trace_reader **out)
{
    if (out != NULL)
        *out = NULL;
    if (out == NULL)
        return FT_ERR_ARG;
    *out = calloc(1, sizeof **out);
    if (*out == NULL)
        return FT_ERR_NOMEM;
    snprintf((*out)->file, sizeof(*out)->file, "%s", file ? file : "");
    return FT_OK;
}

void ft_trace_reader_free(ft_trace_reader *r)
{
    if (r == NULL)
        return;
    ft_trace_clear(&r->tr);
    free(r);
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

static ft_error grow(ft_trace *tr, size_t *cap)
{
    if (tr->n < *cap)
        return FT_OK;
    size_t next = *cap ? *cap * 2 : 1024;
    double **col[7] = {&tr->t, &tr->rho, &tr->mu, &tr->R, &tr->phi, &tr->N, &tr->mu_pile};
    for (int c = 0; c < 7; c++) {
        double *bigger = next > SIZE_MAX / sizeof **col[c]
                             ? NULL
                             : realloc(*col[c], next * sizeof **col[c]);
        if (bigger == NULL)
            return FT_ERR_NOMEM;
        *col[c] = bigger;
    }
    *cap = next;
    return FT_OK;
}

/* One field of a data line, [f, f + n) at column col: t (column 0, which
 * must be the line's tap), N (an integer) or an observable in [0, 1]. */
static ft_error read_field(ft_trace_reader *r, int c, const char *f, size_t n, size_t col,
                           double *v)
{
    const char *name = "t";
    for (size_t k = 0; k < FT_OBS_COUNT; k++)
        if (r->col_of[k] == c)
            name = ft_obs_name(k);
    bool integer = c == 0 || (r->col_of[4] == c);
    uint64_t u = 0;
    size_t stop = 0;
    ft_number_verdict nv = integer ? ft_number_uint(f, n, &u, &stop)
                                   : ft_number_real(f, n, v, &stop);
    if (nv != FT_NUMBER_OK) {
        ft_diag_set(&r->diag, nv == FT_NUMBER_NOMEM ? FT_ERR_NOMEM : FT_ERR_SYNTAX, r->file,
                    r->number, col + (nv == FT_NUMBER_TRAILING ? stop : 0), "%s = %.*s: %s%s", name,
                    (int)(n > 40 ? 40 : n), f, ft_number_verdict_text(nv),
                    integer && nv != FT_NUMBER_SIGN ? " (expected a decimal integer)" : "");
        return r->diag.code;
    }
    if (integer)
        *v = (double)u;
    if (c == 0 && u != r->tr.n) {
        ft_diag_set(&r->diag, FT_ERR_RANGE, r->file, r->number, col,
                    "t = %.*s: expected t = %zu (one line per tap, from t = 0)",
                    (int)(n > 40 ? 40 : n), f, r->tr.n);
        return FT_ERR_RANGE;
    }
    if (c != 0 && integer && u > FT_MAX_SITES) {
        ft_diag_set(&r->diag, FT_ERR_RANGE, r->file, r->number, col,
                    "N = %.*s: more grains than a box has sites (%u)", (int)(n > 40 ? 40 : n), f,
                    FT_MAX_SITES);
        return FT_ERR_RANGE;
    }
    if (!integer && !(*v >= 0.0 && *v <= 1.0)) {
        ft_diag_set(&r->diag, FT_ERR_RANGE, r->file, r->number, col,
                    "%s = %.*s: out of range, must be in [0, 1] (MODEL.md R12)", name,
                    (int)(n > 40 ? 40 : n), f);
        return FT_ERR_RANGE;
    }
    return FT_OK;
}

/* One data line (the current line, complete). */
static ft_error read_data_line(ft_trace_reader *r)
{
    const char *p = r->line, *e = r->line + r->len;
    if (r->len == 0) {
        ft_diag_set(&r->diag, FT_ERR_SYNTAX, r->file, r->number, 1,
                    "blank line: a trace has one line per tap and no blank lines");
        return FT_ERR_SYNTAX;
    }
    double v[FT_OBS_COUNT + 1] = {NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    int k = 0;
    size_t extra = r->len + 1; /* the column of the first value too many, or past the end */
    for (const char *q = p;; k++) {
        const char *comma = memchr(q, ',', (size_t)(e - q));
        const char *end = comma ? comma : e;
        if (k == r->ncols)
            extra = (size_t)(q - p) + 1;
        if (k < r->ncols) {
            ft_error err = read_field(r, k, q, (size_t)(end - q), (size_t)(q - p) + 1, &v[k]);
            if (err != FT_OK)
                return err;
        }
        if (comma == NULL)
            break;
        q = comma + 1;
    }
    if (k + 1 != r->ncols) {
        ft_diag_set(&r->diag, FT_ERR_SYNTAX, r->file, r->number, extra,
                    "%d values, the header has %d columns", k + 1, r->ncols);
        return FT_ERR_SYNTAX;
    }
    ft_error err = grow(&r->tr, &r->cap);
    if (err != FT_OK)
        return err;
    size_t i = r->tr.n++;
    double *col[FT_OBS_COUNT] = {r->tr.rho, r->tr.mu, r->tr.R, r->tr.phi, r->tr.N, r->tr.mu_pile};
    r->tr.t[i] = v[0];
    for (int c = 0; c < FT_OBS_COUNT; c++)
        col[c][i] = r->col_of[c] > 0 ? v[r->col_of[c]] : NAN;
    return FT_OK;
}

/* The current line, complete: the text rules of section 0, then the
 * header or a data line. */
static ft_error end_line(ft_trace_reader *r)
{
    r->number++;
    if (r->too_long) {
        ft_diag_set(&r->diag, FT_ERR_SYNTAX, r->file, r->number, TRACE_MAX_LINE + 1,
                    "line longer than %d bytes", TRACE_MAX_LINE);
        return FT_ERR_SYNTAX;
    }
    ft_error err = ft_text_check_line(r->line, r->len, r->file, r->number, TRACE_MAX_LINE,
                                      &r->diag);
    if (err == FT_OK)
        err = r->number == 1 ? read_header(r->line, r->len, r->file, r->col_of, &r->ncols, &r->diag)
                             : read_data_line(r);
    r->len = 0;
    return err;
}

ft_error ft_trace_reader_feed(ft_trace_reader *r, const char *bytes, size_t n, ft_diag *diag)
{
    if (r == NULL || bytes == NULL)
        return FT_ERR_ARG;
    for (size_t i = 0; i < n && r->err == FT_OK; i++) {
        if (bytes[i] == '\n') {
            r->err = end_line(r);
            r->too_long = false;
        } else if (r->len < TRACE_MAX_LINE) {
            r->line[r->len++] = bytes[i];
        } else { /* refused at once: a stream without LF (/dev/zero) ends here */
            r->too_long = true;
            r->err = end_line(r);
        }
    }
    if (r->err != FT_OK && r->diag.code == FT_OK)
        ft_diag_set(&r->diag, r->err, r->file, r->number, 0, "%s", ft_error_message(r->err));
    if (diag != NULL)
        *diag = r->diag;
    return r->err;
}

ft_error ft_trace_reader_finish(ft_trace_reader *r, ft_trace *tr, ft_diag *diag)
{
    if (r == NULL || tr == NULL)
        return FT_ERR_ARG;
    memset(tr, 0, sizeof *tr);
    if (r->err == FT_OK && (r->len > 0 || r->too_long))
        r->err = end_line(r); /* the last line, without its LF */
    if (r->err == FT_OK && r->number == 0) {
        ft_diag_set(&r->diag, FT_ERR_SYNTAX, r->file, 1, 1,
                    "not a trace: expected a header line t,...");
        r->err = FT_ERR_SYNTAX;
    }
    if (r->err == FT_OK && r->tr.n < 2) {
        ft_diag_set(&r->diag, FT_ERR_SYNTAX, r->file, r->number, 0,
                    "a trace needs t = 0 and at least one tap");
        r->err = FT_ERR_SYNTAX;
    }
    if (r->err != FT_OK && r->diag.code == FT_OK)
        ft_diag_set(&r->diag, r->err, r->file, r->number, 0, "%s", ft_error_message(r->err));
    if (diag != NULL)
        *diag = r->diag;
    if (r->err != FT_OK)
        return r->err;
    *tr = r->tr;
    memset(&r->tr, 0, sizeof r->tr);
    r->cap = 0;
    r->err = FT_ERR_STATE; /* finished: a reader reads one trace */
    return FT_OK;
}

ft_error ft_trace_parse(const char *text, size_t len, const char *file, ft_trace *tr, ft_diag *diag)
{
    if (text == NULL || tr == NULL)
        return FT_ERR_ARG;
    memset(tr, 0, sizeof *tr);
    ft_diag_clear(diag);
    ft_trace_reader *r = NULL;
    ft_error err = ft_trace_reader_new(file, &r);
    if (err == FT_OK)
        err = ft_trace_reader_feed(r, text, len, diag);
    if (err == FT_OK)
        err = ft_trace_reader_finish(r, tr, diag);
    ft_trace_reader_free(r);
    return err;
}
