/* loads_dump.c - the loads dump (spec/FORMATS.md section 4): the totals
 * N, F, WL, WR, U, then one line per grain in site order, every value with
 * C's "%a" so that it is exact; the writer and the reader. */
#include "frictris/io.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

ft_error ft_loads_dump_write(const ft_config *cfg, const ft_loads *loads, FILE *out)
{
    if (cfg == NULL || loads == NULL || out == NULL)
        return FT_ERR_ARG;
    if (loads->n_sites != ft_config_site_count(cfg))
        return FT_ERR_STATE;
    const ft_totals *t = &loads->totals;
    int bad = ft_fprintf(out, "N %zu\nF %a\nWL %a\nWR %a\nU %a\n", ft_config_grain_count(cfg), t->F,
                         t->WL, t->WR, t->U) < 0;
    int32_t L = ft_config_width(cfg), H = ft_config_height(cfg);
    for (int32_t y = 0; y < H && !bad; y++)
        for (int32_t x = y & 1; x <= 2 * L - 2; x += 2) {
            ft_cell c = ft_config_cell(cfg, x, y);
            if (c == FT_CELL_A || c == FT_CELL_B)
                bad |= ft_fprintf(out, "%ld %ld %c %a\n", (long)x, (long)y,
                                  c == FT_CELL_A ? 'A' : 'B',
                                  loads->load[ft_config_site_index(cfg, x, y)]) < 0;
        }
    return bad ? FT_ERR_IO : FT_OK;
}

void ft_loads_dump_clear(ft_loads_dump *dump)
{
    if (dump == NULL)
        return;
    free(dump->grain);
    memset(dump, 0, sizeof *dump);
}

/* The real that is the whole of s[0 .. len), by the number grammar of
 * every format (FORMATS.md section 0: no sign, nan or inf; a load is never
 * negative). */
static int read_real(const char *s, size_t len, double *out)
{
    size_t stop = 0;
    return ft_number_real(s, len, out, &stop) == FT_NUMBER_OK;
}

/* A decimal integer that is the whole of s[0 .. len), in [lo, hi]. */
static int read_int(const char *s, size_t len, long long lo, long long hi, long long *out)
{
    uint64_t v = 0;
    size_t stop = 0;
    if (ft_number_uint(s, len, &v, &stop) != FT_NUMBER_OK || v > (uint64_t)hi || (long long)v < lo)
        return 0;
    *out = (long long)v;
    return 1;
}

/* One of the five header lines, "KEY VALUE". */
static ft_error read_total(const ft_text_line *ln, const char *key, const char *file,
                           ft_loads_dump *d, double *v, ft_diag *diag)
{
    size_t k = strlen(key);
    if (ln->len <= k + 1 || memcmp(ln->start, key, k) != 0 || ln->start[k] != ' ') {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, ln->number, 1, "expected '%s VALUE'", key);
        return FT_ERR_SYNTAX;
    }
    const char *val = ln->start + k + 1;
    size_t vlen = ln->len - k - 1;
    long long n = 0;
    if (v == NULL ? !read_int(val, vlen, 0, FT_MAX_SITES, &n) : !read_real(val, vlen, v)) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, ln->number, k + 2, "%s: not a %s", key,
                    v == NULL ? "grain count" : "number");
        return FT_ERR_SYNTAX;
    }
    if (v == NULL)
        d->n = (size_t)n;
    return FT_OK;
}

/* A grain line "x y A|B load". */
static ft_error read_grain(const ft_text_line *ln, const char *file, ft_loads_dump_grain *g,
                           ft_diag *diag)
{
    const char *f[4];
    size_t len[4], n = 0, i = 0;
    while (i < ln->len && n < 4) {
        size_t j = i;
        while (j < ln->len && ln->start[j] != ' ')
            j++;
        f[n] = ln->start + i;
        len[n++] = j - i;
        i = j + 1;
    }
    long long x = 0, y = 0;
    if (n != 4 || i <= ln->len || !read_int(f[0], len[0], 0, 2 * (long long)FT_MAX_WIDTH, &x) ||
        !read_int(f[1], len[1], 0, FT_MAX_HEIGHT, &y) || len[2] != 1 ||
        (f[2][0] != 'A' && f[2][0] != 'B') || !read_real(f[3], len[3], &g->load)) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, ln->number, 1,
                    "expected a grain line 'x y A|B load'");
        return FT_ERR_SYNTAX;
    }
    g->x = (int32_t)x;
    g->y = (int32_t)y;
    g->o = f[2][0] == 'A' ? FT_A : FT_B;
    return FT_OK;
}

/* Grain k must come after grain k - 1 in site order (y, then x). */
static int in_site_order(const ft_loads_dump_grain *g, size_t k)
{
    return k == 0 || g[k].y > g[k - 1].y || (g[k].y == g[k - 1].y && g[k].x > g[k - 1].x);
}

ft_error ft_loads_dump_parse(const char *text, size_t len, const char *file, ft_loads_dump *dump,
                             ft_diag *diag)
{
    if (text == NULL || dump == NULL)
        return FT_ERR_ARG;
    memset(dump, 0, sizeof *dump);
    ft_diag_clear(diag);
    static const char *const keys[5] = {"N", "F", "WL", "WR", "U"};
    double *totals[5] = {NULL, &dump->totals.F, &dump->totals.WL, &dump->totals.WR,
                         &dump->totals.U};
    size_t pos = 0, number = 0;
    ft_text_line ln;
    ft_error err = FT_OK;
    for (int k = 0; k < 5 && err == FT_OK; k++) {
        if (!ft_text_next_line(text, len, &pos, &number, &ln)) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, number + 1, 0,
                        "the dump ends before its %s line", keys[k]);
            return FT_ERR_SYNTAX;
        }
        err = ft_text_check_line(ln.start, ln.len, file, ln.number, SIZE_MAX, diag);
        if (err == FT_OK)
            err = read_total(&ln, keys[k], file, dump, totals[k], diag);
    }
    /* Room for the grains the text can hold, not for the N it claims: a
     * short file announcing millions of grains allocates nothing large. */
    size_t room = 1;
    for (size_t i = pos; i < len && room <= dump->n; i++)
        room += text[i] == '\n';
    if (err == FT_OK && (dump->grain = malloc(room * sizeof *dump->grain)) == NULL)
        err = FT_ERR_NOMEM;
    for (size_t k = 0; k < dump->n && err == FT_OK; k++) {
        if (!ft_text_next_line(text, len, &pos, &number, &ln)) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, number + 1, 0,
                        "the dump ends after %zu of its %zu grains", k, dump->n);
            err = FT_ERR_SYNTAX;
        } else if ((err = ft_text_check_line(ln.start, ln.len, file, ln.number, SIZE_MAX, diag)) ==
                       FT_OK &&
                   (err = read_grain(&ln, file, &dump->grain[k], diag)) == FT_OK &&
                   !in_site_order(dump->grain, k)) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, ln.number, 1, "grains out of site order");
            err = FT_ERR_SYNTAX;
        }
    }
    if (err == FT_OK && ft_text_next_line(text, len, &pos, &number, &ln)) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, ln.number, 1,
                    "text after the %zu grains the dump announces", dump->n);
        err = FT_ERR_SYNTAX;
    }
    if (err != FT_OK)
        ft_loads_dump_clear(dump);
    return err;
}
