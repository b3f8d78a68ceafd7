/* map.c - the map format (spec/FORMATS.md section 2), its reader and its
 * writer.  The reader checks every character, the sizes and R3, and reports
 * the first problem as file:line:column. */
#include "io_internal.h"

#include <inttypes.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

/* At most max bytes of s[0..len) for a message: the length to print and
 * the "..." that tells the reader the text was cut. */
static int echo_len(size_t len, size_t max) { return (int)(len > max ? max : len); }
static const char *echo_more(size_t len, size_t max) { return len > max ? "..." : ""; }

/* "name N" with N a decimal integer in [lo, hi]. */
static ft_error header_number(const ft_text_line *ln, const char *name, int64_t lo, int64_t hi,
                              const char *file, ft_diag *diag, int64_t *out)
{
    size_t nlen = strlen(name);
    if (ln->len >= nlen && memcmp(ln->start, name, nlen) == 0 &&
        (ln->len == nlen || (ln->len == nlen + 1 && ln->start[nlen] == ' '))) {
        /* "width" or "width ": the number is missing where it should be */
        ft_diag_set(
            diag, FT_ERR_SYNTAX, file, ln->number, ln->len + 1,
            "missing the number after '%s': expected '%s N' (one space, then decimal digits)", name,
            name);
        return FT_ERR_SYNTAX;
    }
    if (ln->len <= nlen + 1 || memcmp(ln->start, name, nlen) != 0 || ln->start[nlen] != ' ') {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, ln->number, 1,
                    "expected '%s N' (one space, then decimal digits), found '%.*s%s'", name,
                    echo_len(ln->len, 32), ln->start, echo_more(ln->len, 32));
        return FT_ERR_SYNTAX;
    }
    uint64_t u = 0;
    size_t stop = 0; /* the number grammar of every format (FORMATS.md section 0) */
    ft_number_verdict nv = ft_number_uint(ln->start + nlen + 1, ln->len - nlen - 1, &u, &stop);
    if (nv != FT_NUMBER_OK && nv != FT_NUMBER_OVERFLOW) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, ln->number, nlen + 2 + stop,
                    "expected '%s N' with N a decimal integer, found '%c'", name,
                    ln->start[nlen + 1 + stop]);
        return FT_ERR_SYNTAX;
    }
    int64_t v = nv == FT_NUMBER_OVERFLOW || u > (uint64_t)hi ? hi + 1 : (int64_t)u;
    if (v < lo || v > hi) {
        /* As for the scene keys: a width or height outside its range is
         * FT_ERR_RANGE; FT_ERR_SIZE is kept for the box's site cap. */
        size_t digits = ln->len - nlen - 1;
        ft_diag_set(diag, FT_ERR_RANGE, file, ln->number, nlen + 2,
                    "%s %.*s%s: out of range, must be in [%" PRId64 ", %" PRId64 "]", name,
                    echo_len(digits, 32), ln->start + nlen + 1, echo_more(digits, 32), lo, hi);
        return FT_ERR_RANGE;
    }
    *out = v;
    return FT_OK;
}

/* Map lines have no length limit of their own (the file's size is capped by
 * its reader): a row may carry any number of trailing spaces, and a line too
 * long for its place is refused for what it holds, not for its length. */
#define MAP_NO_LINE_LIMIT SIZE_MAX

static ft_error parse_rows(const char *text, size_t len, size_t *pos, size_t *number,
                           const char *file, ft_config *cfg, ft_diag *diag)
{
    int32_t L = ft_config_width(cfg), H = ft_config_height(cfg);
    size_t width_chars = (size_t)(2 * L - 1);
    for (int32_t y = H - 1; y >= 0; y--) {
        ft_text_line ln;
        if (!ft_text_next_line(text, len, pos, number, &ln)) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, *number + 1, 0,
                        "the map ends after %ld of its %ld rows", (long)(H - 1 - y), (long)H);
            return FT_ERR_SYNTAX;
        }
        ft_error err = ft_text_check_line(ln.start, ln.len, file, ln.number, MAP_NO_LINE_LIMIT,
                                          diag);
        if (err != FT_OK)
            return err;
        for (size_t i = width_chars; i < ln.len; i++)
            if (ln.start[i] != ' ') {
                ft_diag_set(diag, FT_ERR_SYNTAX, file, ln.number, i + 1,
                            "row y = %ld is longer than the box's %zu positions (x = 0..%zu): '%c' "
                            "at x = %zu, where only trailing spaces may follow",
                            (long)y, width_chars, width_chars - 1, ln.start[i], i);
                return FT_ERR_SYNTAX;
            }
        for (int32_t x = 0; x <= 2 * L - 2; x++) {
            size_t col = (size_t)x + 1;
            char c = (size_t)x < ln.len ? ln.start[x] : ' ';
            bool site = ((x + y) & 1) == 0;
            if (!site) {
                if (c != ' ') {
                    ft_diag_set(diag, FT_ERR_NOT_SITE, file, ln.number, col,
                                "'%c' at (x = %ld, y = %ld), which is not a site (x + y must be "
                                "even): expected a space",
                                c, (long)x, (long)y);
                    return FT_ERR_NOT_SITE;
                }
                continue;
            }
            if (c == '/' || c == '\\')
                (void)ft_config_place_unchecked(cfg, x, y, c == '/' ? FT_A : FT_B);
            else if (c != '.') {
                if ((size_t)x >= ln.len)
                    ft_diag_set(diag, FT_ERR_SYNTAX, file, ln.number, col,
                                "row y = %ld ends early: site x = %ld is missing (each row has %zu "
                                "positions)",
                                (long)y, (long)x, width_chars);
                else
                    ft_diag_set(diag, FT_ERR_SYNTAX, file, ln.number, col,
                                "'%c' at site (x = %ld, y = %ld): expected '/', '\\' or '.'", c,
                                (long)x, (long)y);
                return FT_ERR_SYNTAX;
            }
        }
    }
    return FT_OK;
}

ft_error ft_map_parse(const char *text, size_t len, const char *file, ft_config **out,
                      ft_diag *diag)
{
    if (out != NULL)
        *out = NULL;
    if (text == NULL || out == NULL)
        return FT_ERR_ARG;
    ft_diag_clear(diag);
    *out = NULL;
    if (file == NULL)
        file = "";
    size_t pos = 0, number = 0;
    ft_text_line ln;
    if (!ft_text_next_line(text, len, &pos, &number, &ln)) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 0,
                    "empty file: expected a map starting with 'frictris-map 1'");
        return FT_ERR_SYNTAX;
    }
    ft_error err = ft_text_check_line(ln.start, ln.len, file, 1, MAP_NO_LINE_LIMIT, diag);
    if (err != FT_OK)
        return err;
    if (ln.len != 14 || memcmp(ln.start, "frictris-map 1", 14) != 0) {
        if (ln.len > 13 && memcmp(ln.start, "frictris-map ", 13) == 0)
            ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 14,
                        "map format version '%.*s%s' is not supported (this reader knows 1)",
                        echo_len(ln.len - 13, 16), ln.start + 13, echo_more(ln.len - 13, 16));
        else
            ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 1,
                        "not a frictris map: the first line must be 'frictris-map 1'");
        return FT_ERR_SYNTAX;
    }
    int64_t L = 0, H = 0;
    for (int h = 0; h < 2; h++) {
        const char *name = h == 0 ? "width" : "height";
        if (!ft_text_next_line(text, len, &pos, &number, &ln)) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, number + 1, 0,
                        "the map ends before its '%s' line", name);
            return FT_ERR_SYNTAX;
        }
        err = ft_text_check_line(ln.start, ln.len, file, ln.number, MAP_NO_LINE_LIMIT, diag);
        if (err == FT_OK)
            err = h == 0
                      ? header_number(&ln, "width", FT_MIN_WIDTH, FT_MAX_WIDTH, file, diag, &L)
                      : header_number(&ln, "height", FT_MIN_HEIGHT, FT_MAX_HEIGHT, file, diag, &H);
        if (err != FT_OK)
            return err;
    }
    if (ft_config_check_box(L, H, NULL) != FT_OK) {
        /* Both are in range here (at most 2^20), so the count cannot
         * overflow; reported at the height, which completes the box. */
        uint64_t sites = (uint64_t)((H + 1) / 2) * (uint64_t)L +
                         (uint64_t)(H / 2) * (uint64_t)(L - 1);
        ft_diag_set(diag, FT_ERR_SIZE, file, 3, 8,
                    "width %" PRId64 " x height %" PRId64 ": the box has %" PRIu64
                    " sites, more than the cap of %u (MODEL.md R1)",
                    L, H, sites, FT_MAX_SITES);
        return FT_ERR_SIZE;
    }
    ft_config *cfg = NULL;
    err = ft_config_new((int32_t)L, (int32_t)H, &cfg);
    if (err != FT_OK) {
        ft_diag_set(diag, err, file, 0, 0, "%s", ft_error_message(err));
        return err;
    }
    err = parse_rows(text, len, &pos, &number, file, cfg, diag);
    if (err == FT_OK && pos < len) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, number + 1, 1,
                    "%s after the %" PRId64 " rows of the map (height %" PRId64
                    "): nothing may follow the last row",
                    text[pos] == '\n' ? "an empty line" : "unexpected text", H, H);
        err = FT_ERR_SYNTAX;
    }
    int32_t bx = 0, by = 0;
    if (err == FT_OK && ft_config_check_exclusion(cfg, &bx, &by) != FT_OK) {
        ft_orient o = ft_config_cell(cfg, bx, by) == FT_CELL_A ? FT_A : FT_B;
        int32_t ux = bx + (o == FT_A ? 1 : -1);
        ft_diag_set(diag, FT_ERR_EXCLUSION, file, 3 + (size_t)(H - by), (size_t)bx + 1,
                    "R3 violated: the %c grains at (x = %ld, y = %ld) and (x = %ld, y = %ld) touch "
                    "along their axis",
                    o == FT_A ? 'A' : 'B', (long)bx, (long)by, (long)ux, (long)(by + 1));
        err = FT_ERR_EXCLUSION;
    }
    if (err != FT_OK) {
        ft_config_free(cfg);
        return err;
    }
    ft_config_renumber(cfg);
    *out = cfg;
    return FT_OK;
}

size_t ft_map_row(const ft_config *cfg, int32_t y, char *buf)
{
    if (cfg == NULL || buf == NULL)
        return 0;
    size_t n = 0;
    for (int32_t x = 0; x <= 2 * ft_config_width(cfg) - 2; x++) {
        switch (ft_config_cell(cfg, x, y)) {
        case FT_CELL_NOT_SITE: buf[n++] = ' '; break;
        case FT_CELL_EMPTY: buf[n++] = '.'; break;
        case FT_CELL_A: buf[n++] = '/'; break;
        case FT_CELL_B: buf[n++] = '\\'; break;
        }
    }
    while (n > 0 && buf[n - 1] == ' ')
        n--; /* the writer omits trailing spaces */
    buf[n] = '\0';
    return n;
}

ft_error ft_io_map_emit(const ft_config *cfg, ft_io_sink sink, void *ctx)
{
    int32_t L = ft_config_width(cfg), H = ft_config_height(cfg);
    char head[64];
    int n = snprintf(head, sizeof head, "frictris-map 1\nwidth %ld\nheight %ld\n", (long)L,
                     (long)H);
    int bad = sink(ctx, head, (size_t)n);
    char *row = malloc((size_t)(2 * L) + 1);
    if (row == NULL)
        return FT_ERR_NOMEM;
    for (int32_t y = H - 1; y >= 0; y--) {
        size_t len = ft_map_row(cfg, y, row);
        row[len++] = '\n';
        bad |= sink(ctx, row, len);
    }
    free(row);
    return bad ? FT_ERR_IO : FT_OK;
}

static int file_sink(void *ctx, const char *bytes, size_t n)
{
    return fwrite(bytes, 1, n, ctx) != n;
}

ft_error ft_map_write(const ft_config *cfg, FILE *out)
{
    if (cfg == NULL || out == NULL)
        return FT_ERR_ARG;
    return ft_io_map_emit(cfg, file_sink, out);
}
