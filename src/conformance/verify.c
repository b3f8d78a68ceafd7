/* verify.c - compares another implementation's outputs with a vector's and
 * reports the first divergence: which file, line, tap, column or site, the
 * expected and the actual value, and the rule that governs that step.
 *
 * Values are compared first (doubles bit for bit, after reading both with
 * strtod), so that the report names the first step where the model itself
 * departs; only when every value agrees is a difference of spelling (e.g. a
 * number not printed with "%.17g") reported, as a format failure. */
#include "frictris/conformance.h"

#include <errno.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------- text */

typedef struct lines {
    char *text;
    size_t len;
    char **line; /* NUL-terminated, without LF */
    size_t n;
} lines;

static void lines_free(lines *l)
{
    free(l->text);
    free(l->line);
    memset(l, 0, sizeof *l);
}

/* The lines of a file's text, in a NUL-terminated copy split at its LFs. */
static ft_error read_lines(const ft_verify_file *file, lines *l)
{
    memset(l, 0, sizeof *l);
    l->text = malloc(file->len + 1);
    size_t count = 1;
    for (size_t i = 0; i < file->len; i++)
        count += file->text[i] == '\n';
    l->line = malloc(count * sizeof *l->line);
    if (l->text == NULL || l->line == NULL) {
        lines_free(l);
        return FT_ERR_NOMEM;
    }
    memcpy(l->text, file->text, file->len);
    l->text[file->len] = '\0';
    l->len = file->len;
    char *p = l->text, *end = l->text + l->len;
    while (p < end) {
        char *nl = memchr(p, '\n', (size_t)(end - p));
        l->line[l->n++] = p;
        if (nl == NULL)
            break;
        *nl = '\0';
        p = nl + 1;
    }
    /* the byte-exact comparison at the end needs the original text */
    return FT_OK;
}

static void verdict(ft_verdict *v, const char *file, size_t line, const char *fmt_where,
                    const char *expected, const char *actual, const char *rule)
{
    v->pass = 0;
    snprintf(v->file, sizeof v->file, "%s", file);
    v->line = line;
    snprintf(v->where, sizeof v->where, "%s", fmt_where);
    snprintf(v->expected, sizeof v->expected, "%s", expected);
    snprintf(v->actual, sizeof v->actual, "%s", actual);
    snprintf(v->rule, sizeof v->rule, "%s", rule);
}

/* A difference of spelling only: every value agrees. */
static void format_verdict(ft_verdict *v, const char *file, size_t line, const char *where,
                           const char *expected, const char *actual, const char *rule)
{
    verdict(v, file, line, where, expected, actual, rule);
    snprintf(v->note, sizeof v->note, "format only");
}

static void pass(ft_verdict *v, const char *file)
{
    memset(v, 0, sizeof *v);
    v->pass = 1;
    snprintf(v->file, sizeof v->file, "%s", file);
}

/* Reads the expected and the actual file as lines, and starts v as a pass. */
static ft_error read_pair(const ft_verify_file *expected, const ft_verify_file *actual, lines *e,
                          lines *a, ft_verdict *v)
{
    ft_error err = read_lines(expected, e);
    if (err != FT_OK)
        return err;
    err = read_lines(actual, a);
    if (err != FT_OK) {
        lines_free(e);
        return err;
    }
    pass(v, actual->name);
    return FT_OK;
}

/* Splits s at commas in place (at most max fields). */
static size_t split(char *s, char sep, char **field, size_t max)
{
    size_t n = 0;
    field[n++] = s;
    for (char *p = s; *p && n < max; p++)
        if (*p == sep) {
            *p = '\0';
            field[n++] = p + 1;
        }
    return n;
}

/* Same number?  Both read as strtod reads them in the C locale
 * (ft_number_strtod, whatever the locale); equal bit for bit.  *parsed = 0
 * if either is not a number. */
static bool same_value(const char *a, const char *b, bool *parsed)
{
    char *ea, *eb;
    errno = 0;
    double x = ft_number_strtod(a, &ea), y = ft_number_strtod(b, &eb);
    *parsed = *a != '\0' && *b != '\0' && *ea == '\0' && *eb == '\0';
    if (!*parsed)
        return strcmp(a, b) == 0;
    return memcmp(&x, &y, sizeof x) == 0;
}

/* ------------------------------------------------------------ trace */

static const char *column_rule(const char *col, uint64_t t)
{
    if (t == 0) {
        if (strcmp(col, "N") == 0)
            return "the initial packing's grain count: R8 (rain), R5 (ground) or the map";
        if (strcmp(col, "mu") == 0)
            return "R12: mu(0) = 0";
        if (strcmp(col, "R") == 0 || strcmp(col, "phi") == 0)
            return "the initial packing's loads: R9-R10 (obstacles, loads, frozen, walls), R12";
        return "the initial packing: R8 (rain, with R6's draws and R7's falls), R5 (ground) or a "
               "map relaxed by R11(d); rho by R12";
    }
    if (strcmp(col, "N") == 0)
        return "R11: N never changes during a tap";
    if (strcmp(col, "mu") == 0)
        return "this tap (R11: numbering (a), frozen flags (b), excitation (c), relaxation (d)); "
               "mu by R12 (grains of the region that moved)";
    if (strcmp(col, "R") == 0 || strcmp(col, "phi") == 0)
        return "this tap (R11), then the loads of the relaxed pile (R9-R10) for R and phi (R12)";
    if (strcmp(col, "t") == 0)
        return "FORMATS section 3: one line per tap, t = 0, 1, 2, ...";
    return "this tap (R11: numbering (a), frozen flags (b), excitation (c) with R6's draws, "
           "relaxation (d) with R7's falls); rho by R12";
}

ft_error ft_verify_trace(const ft_verify_file *expected, const ft_verify_file *actual,
                         ft_verdict *v)
{
    if (expected == NULL || actual == NULL || v == NULL)
        return FT_ERR_ARG;
    lines e, a;
    ft_error err = read_pair(expected, actual, &e, &a, v);
    if (err != FT_OK)
        return err;
    char where[128];
    if (e.n == 0 || a.n == 0 || strcmp(e.line[0], a.line[0]) != 0) {
        if (e.n != 0 || a.n != 0) /* two empty files agree */
            verdict(v, actual->name, 1, "the header", e.n ? e.line[0] : "(empty file)",
                    a.n ? a.line[0] : "(empty file)",
                    "FORMATS section 3: t, then the recorded columns in the order rho,mu,R,phi,N");
        goto done;
    }
    char *cols[8];
    char header[128];
    snprintf(header, sizeof header, "%s", e.line[0]);
    size_t ncols = split(header, ',', cols, 8);
    size_t text_diff = 0; /* first line whose text differs though its values agree */
    for (size_t i = 1; i < e.n && v->pass; i++) {
        uint64_t t = (uint64_t)(i - 1);
        if (i >= a.n) {
            snprintf(where, sizeof where, "t = %llu", (unsigned long long)t);
            verdict(v, actual->name, i + 1, where, e.line[i], "(the trace ends here)",
                    "the scene's taps: one line per tap (FORMATS section 3)");
            break;
        }
        if (strcmp(e.line[i], a.line[i]) == 0)
            continue;
        char eb[512], ab[512];
        snprintf(eb, sizeof eb, "%s", e.line[i]);
        snprintf(ab, sizeof ab, "%s", a.line[i]);
        char *ef[8], *af[8];
        size_t ne = split(eb, ',', ef, 8), na = split(ab, ',', af, 8);
        for (size_t c = 0; c < ncols; c++) {
            bool parsed = true;
            if (c >= na || !same_value(ef[c], af[c], &parsed) || !parsed) {
                snprintf(where, sizeof where, "t = %llu, column %s", (unsigned long long)t,
                         cols[c]);
                verdict(v, actual->name, i + 1, where, c < ne ? ef[c] : "",
                        c < na ? af[c] : "(missing)", column_rule(cols[c], t));
                break;
            }
        }
        if (v->pass && na != ne) {
            snprintf(where, sizeof where, "t = %llu", (unsigned long long)t);
            verdict(v, actual->name, i + 1, where, e.line[i], a.line[i],
                    "FORMATS section 3: the columns");
        }
        if (v->pass && text_diff == 0)
            text_diff = i;
    }
    if (v->pass && a.n > e.n) {
        if (e.n >= 2)
            snprintf(where, sizeof where, "after t = %llu", (unsigned long long)(e.n - 2));
        else
            snprintf(where, sizeof where, "after the header");
        verdict(v, actual->name, e.n + 1, where, "(end of the trace)", a.line[e.n],
                "the scene's taps: one line per tap (FORMATS section 3)");
    }
    if (v->pass && text_diff != 0) {
        snprintf(where, sizeof where, "t = %llu (every value agrees)",
                 (unsigned long long)(text_diff - 1));
        format_verdict(v, actual->name, text_diff + 1, where, e.line[text_diff], a.line[text_diff],
                       "FORMATS section 3: integers in decimal, reals with \"%.17g\"");
    }
    if (v->pass && (e.len != a.len || (a.len > 0 && a.text[a.len - 1] != '\0')))
        verdict(v, actual->name, 0, "the line endings", "LF after every line",
                "a last line without LF", "FORMATS section 3");
done:
    lines_free(&e);
    lines_free(&a);
    return FT_OK;
}

/* -------------------------------------------------------------- maps */

static char cell_char(ft_cell c)
{
    return c == FT_CELL_EMPTY ? '.' : c == FT_CELL_A ? '/' : c == FT_CELL_B ? '\\' : ' ';
}

/* The first site where the configurations differ, into v (same box). */
static void compare_sites(const ft_config *e, const ft_config *a, const char *actual,
                          const char *rule, ft_verdict *v)
{
    int32_t L = ft_config_width(e), H = ft_config_height(e);
    for (int32_t y = 0; y < H && v->pass; y++)
        for (int32_t x = y & 1; x <= 2 * L - 2 && v->pass; x += 2) {
            ft_cell ce = ft_config_cell(e, x, y), ca = ft_config_cell(a, x, y);
            if (ce == ca)
                continue;
            char where[128], ex[64], ac[64];
            snprintf(where, sizeof where, "site (x = %ld, y = %ld), column %ld", (long)x, (long)y,
                     (long)x + 1);
            snprintf(ex, sizeof ex, "'%c'", cell_char(ce));
            snprintf(ac, sizeof ac, "'%c'", cell_char(ca));
            verdict(v, actual, 3 + (size_t)(H - y), where, ex, ac, rule);
        }
}

ft_error ft_verify_map(const ft_verify_file *expected, const ft_verify_file *actual,
                       const char *rule, ft_verdict *v, ft_diag *diag)
{
    if (expected == NULL || actual == NULL || v == NULL)
        return FT_ERR_ARG;
    ft_config *e = NULL, *a = NULL;
    ft_error err = ft_map_parse(expected->text, expected->len, expected->name, &e, diag);
    if (err != FT_OK)
        return err;
    pass(v, actual->name);
    ft_diag ad;
    ft_diag_clear(&ad);
    err = ft_map_parse(actual->text, actual->len, actual->name, &a, &ad);
    if (err == FT_ERR_NOMEM) {
        ft_config_free(e);
        return err;
    }
    char ex[64], ac[64];
    if (err != FT_OK) {
        char msg[600];
        ft_diag_format(&ad, msg, sizeof msg);
        verdict(v, actual->name, ad.line, "the map does not read", "a valid map", msg,
                "FORMATS section 2 (and R3 for the configuration)");
        v->line = ad.line;
    } else if (ft_config_width(e) != ft_config_width(a) ||
               ft_config_height(e) != ft_config_height(a)) {
        snprintf(ex, sizeof ex, "width %ld height %ld", (long)ft_config_width(e),
                 (long)ft_config_height(e));
        snprintf(ac, sizeof ac, "width %ld height %ld", (long)ft_config_width(a),
                 (long)ft_config_height(a));
        verdict(v, actual->name, 2, "the box", ex, ac, "the scene's width and height (R1)");
    } else {
        compare_sites(e, a, actual->name, rule, v);
        if (v->pass && (expected->len != actual->len ||
                        memcmp(expected->text, actual->text, expected->len) != 0)) {
            format_verdict(v, actual->name, 0, "the text (the configurations agree)",
                           "the map as written by FORMATS section 2", "other bytes",
                           "FORMATS section 2: writers omit trailing spaces, lines end with LF");
        }
    }
    ft_config_free(e);
    ft_config_free(a);
    return FT_OK;
}

/* ------------------------------------------------------------- loads */

static const char *loads_rule(const char *key)
{
    if (strcmp(key, "N") == 0)
        return "the map's grain count";
    if (strcmp(key, "F") == 0)
        return "R10: the floor's shares (FLOOR twice: two additions, s first), in evaluation order";
    if (strcmp(key, "WL") == 0 || strcmp(key, "WR") == 0)
        return "R10: a wall is effective only for a frozen grain (load >= w_c)";
    if (strcmp(key, "U") == 0)
        return "R10: the load of a grain with no effective obstacle";
    return "R9 (obstacles) and R10 (load = 1 + the shares received, added in the order the givers "
           "are evaluated: rows from the top, A left to right, then B right to left)";
}

ft_error ft_verify_loads(const ft_verify_file *expected, const ft_verify_file *actual,
                         ft_verdict *v)
{
    if (expected == NULL || actual == NULL || v == NULL)
        return FT_ERR_ARG;
    lines e, a;
    ft_error err = read_pair(expected, actual, &e, &a, v);
    if (err != FT_OK)
        return err;
    char where[128];
    size_t text_diff = 0;
    for (size_t i = 0; i < e.n && v->pass; i++) {
        if (i >= a.n) {
            verdict(v, actual->name, i + 1, "the dump ends early", e.line[i], "(end of file)",
                    "FORMATS section 4: N, F, WL, WR, U, then one line per grain in site order");
            break;
        }
        if (strcmp(e.line[i], a.line[i]) == 0)
            continue;
        char eb[256], ab[256];
        snprintf(eb, sizeof eb, "%s", e.line[i]);
        snprintf(ab, sizeof ab, "%s", a.line[i]);
        char *ef[6], *af[6];
        size_t ne = split(eb, ' ', ef, 6), na = split(ab, ' ', af, 6);
        bool parsed = true;
        if (i < 5) { /* N, F, WL, WR, U */
            if (na != 2 || strcmp(ef[0], af[0]) != 0 || !same_value(ef[1], af[1], &parsed) ||
                !parsed) {
                snprintf(where, sizeof where, "%.40s", ef[0]);
                verdict(v, actual->name, i + 1, where, e.line[i], a.line[i], loads_rule(ef[0]));
            }
        } else {
            snprintf(where, sizeof where, "the grain at (x = %.20s, y = %.20s), %.20s", ef[0],
                     ne > 1 ? ef[1] : "?", ne > 2 ? ef[2] : "?");
            if (na != 4 || strcmp(ef[0], af[0]) != 0 || strcmp(ef[1], af[1]) != 0 ||
                strcmp(ef[2], af[2]) != 0)
                verdict(
                    v, actual->name, i + 1, where, e.line[i], a.line[i],
                    "FORMATS section 4: one line per grain, in site order (y, then x, ascending)");
            else if (!same_value(ef[3], af[3], &parsed) || !parsed)
                verdict(v, actual->name, i + 1, where, ef[3], af[3], loads_rule("load"));
        }
        if (v->pass && text_diff == 0)
            text_diff = i + 1;
    }
    if (v->pass && a.n > e.n)
        verdict(v, actual->name, e.n + 1, "after the last grain", "(end of file)", a.line[e.n],
                "FORMATS section 4");
    if (v->pass && text_diff != 0) {
        format_verdict(v, actual->name, text_diff, "the text (the values agree)",
                       e.line[text_diff - 1], a.line[text_diff - 1],
                       "FORMATS section 4: every value with C's \"%a\"");
    }
    lines_free(&e);
    lines_free(&a);
    return FT_OK;
}

/* ------------------------------------------------------------- draws */

static const char *draw_rule(const char *line)
{
    if (strstr(line, " rain-") != NULL)
        return "R8 (rain: the site I(n), then the orientation coin) with R6's primitives";
    if (strstr(line, " fall ") != NULL)
        return "R7 (a coin only when both DL and DR are admissible), in R8's rain or R11(d)'s "
               "sweeps";
    if (strstr(line, " pick ") != NULL || strstr(line, " u1 ") != NULL ||
        strstr(line, " u2 ") != NULL || strstr(line, " u3 ") != NULL)
        return "R11(c): I(N), u1, u2, u3 for every step, frozen or not";
    if (strncmp(line, "E move ", 7) == 0 || strncmp(line, "E turn ", 7) == 0)
        return "R11(c): the move, then the turn, of the excitation step the draws above decided";
    if (strncmp(line, "E fall ", 7) == 0)
        return "R7 (one fall step, DL or DR, in R8's rain or in R11(d)'s sweep)";
    if (strncmp(line, "E place ", 8) == 0)
        return "R8 (the drop placed at the top row when admissible)";
    if (strncmp(line, "E sweep", 7) == 0)
        return "R11(d): sweeps in site order until one moves no grain (that one included)";
    return "R6 (the raw stream and its primitives)";
}

ft_error ft_verify_draws(const ft_verify_file *expected, const ft_verify_file *actual,
                         ft_verdict *v)
{
    if (expected == NULL || actual == NULL || v == NULL)
        return FT_ERR_ARG;
    lines e, a;
    ft_error err = read_pair(expected, actual, &e, &a, v);
    if (err != FT_OK)
        return err;
    /* Only D and E lines count; comments are free. */
    size_t i = 0, j = 0, records = 0;
    for (;;) {
        while (i < e.n && e.line[i][0] != 'D' && e.line[i][0] != 'E')
            i++;
        while (j < a.n && a.line[j][0] != 'D' && a.line[j][0] != 'E')
            j++;
        if (i == e.n && j == a.n)
            break;
        char where[64];
        snprintf(where, sizeof where, "record %zu", records);
        if (i == e.n || j == a.n || strcmp(e.line[i], a.line[j]) != 0) {
            verdict(v, actual->name, j < a.n ? j + 1 : a.n, where,
                    i < e.n ? e.line[i] : "(end of the log)",
                    j < a.n ? a.line[j] : "(end of the log)",
                    draw_rule(i < e.n ? e.line[i] : a.line[j]));
            break;
        }
        i++;
        j++;
        records++;
    }
    lines_free(&e);
    lines_free(&a);
    return FT_OK;
}

void ft_verdict_print(const ft_verdict *v, const char *what, FILE *out)
{
    if (v == NULL || out == NULL)
        return;
    if (v->pass) {
        fprintf(out, "PASS %s %s\n", what, v->file);
        return;
    }
    fprintf(out, "FAIL %s %s", what, v->file);
    if (v->line > 0)
        fprintf(out, ":%zu", v->line);
    fprintf(out, ": first divergence at %s%s%s\n", v->where, v->note[0] ? ", " : "", v->note);
    fprintf(out, "  expected: %s\n  actual:   %s\n  governed by: %s\n", v->expected, v->actual,
            v->rule);
}
