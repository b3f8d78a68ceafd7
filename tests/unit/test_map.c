/* test_map.c - the map file (spec/FORMATS.md section 2, with the text
 * conventions of section 0 and R3 of spec/MODEL.md), the trace (FORMATS 3)
 * and the loads dump (FORMATS 4).
 *
 * Line numbers of a map: 1 "frictris-map 1", 2 "width L", 3 "height H",
 * then row y on line 3 + (H - y) (top row first); the column of position x
 * is x + 1.  Every expected place below is worked out that way by hand. */
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define HDR(L, H) "frictris-map 1\nwidth " #L "\nheight " #H "\n"

/* The worked example of MODEL.md, as in tests/data/worked-example.map. */
#define WORKED HDR(3, 3) ". / /\n . \\\n/ / /\n"

/* ------------------------------------------------------------ helpers */

static ft_config *parse_ok(const char *text, size_t len)
{
    ft_config *cfg = NULL;
    ft_diag diag;
    ft_error err = ft_map_parse(text, len, "t.map", &cfg, &diag);
    if (err != FT_OK) {
        char buf[1200];
        ft_diag_format(&diag, buf, sizeof buf);
        ck_abort_msg("map refused: %s\n--- text:\n%.*s", buf, (int)len, text);
    }
    ck_assert_ptr_nonnull(cfg);
    ck_assert_ptr_null(ts_invariant_violation(cfg));
    return cfg;
}

static void refused_len(const char *text, size_t len, ft_error code, size_t line, size_t column,
                        const char *needle, int src_line)
{
    ft_config *cfg = (ft_config *)&cfg; /* must be reset to NULL */
    ft_diag diag;
    ft_error err = ft_map_parse(text, len, "t.map", &cfg, &diag);
    char buf[1200];
    ft_diag_format(&diag, buf, sizeof buf);
    ck_assert_msg(err == code && diag.code == code,
                  "case at line %d: expected code %d, got %d (diag %d): %s", src_line, (int)code,
                  (int)err, (int)diag.code, buf);
    ck_assert_msg(cfg == NULL, "case at line %d: *out not NULL on error", src_line);
    ck_assert_msg(diag.line == line && diag.column == column,
                  "case at line %d: expected %zu:%zu, got %zu:%zu: %s", src_line, line, column,
                  diag.line, diag.column, buf);
    ck_assert_msg(strcmp(diag.file, "t.map") == 0, "case at line %d: file '%s'", src_line,
                  diag.file);
    ck_assert_msg(strstr(diag.text, needle) != NULL, "case at line %d: message lacks '%s': %s",
                  src_line, needle, buf);
}
#define REFUSED(text, code, line, col, needle)                                                     \
    refused_len((text), strlen(text), (code), (line), (col), (needle), __LINE__)

static ft_cell cell(const ft_config *cfg, int32_t x, int32_t y)
{
    return ft_config_cell(cfg, x, y);
}

/* Checks the text the writer gives: no trailing spaces, even rows 2L-1
 * characters, odd rows 2L-2 (FORMATS 2). */
static void check_writer_layout(const char *text, int32_t L, int32_t H, const char *what)
{
    const char *p = text;
    for (int line = 1; *p; line++) {
        const char *nl = strchr(p, '\n');
        ck_assert_msg(nl != NULL, "%s: line %d without LF", what, line);
        size_t n = (size_t)(nl - p);
        ck_assert_msg(n == 0 || p[n - 1] != ' ', "%s: trailing space on line %d", what, line);
        if (line >= 4) {
            int32_t y = H - (line - 3);
            ck_assert_msg(y >= 0, "%s: too many rows", what);
            size_t expect = (size_t)(2 * L - 1) - (size_t)(y & 1);
            ck_assert_msg(n == expect, "%s: row y = %d has %zu characters, expected %zu", what,
                          (int)y, n, expect);
        }
        p = nl + 1;
    }
}

/* ------------------------------------------------ FORMATS 2: reading */

START_TEST(formats2_read_worked_example_file)
{
    size_t len = 0;
    char *text = ts_read_file(FT_TEST_DATA "/worked-example.map", &len);
    ck_assert_uint_eq(len, strlen(WORKED));
    ck_assert_str_eq(text, WORKED);
    ft_config *cfg = parse_ok(text, len);
    ck_assert_int_eq(ft_config_width(cfg), 3);
    ck_assert_int_eq(ft_config_height(cfg), 3);
    ck_assert_uint_eq(ft_config_site_count(cfg), 8);
    ck_assert_uint_eq(ft_config_grain_count(cfg), 6);
    /* MODEL.md "Worked example": A at (0,0), (2,0), (4,0), (2,2), (4,2); B at (3,1) */
    ck_assert_int_eq(cell(cfg, 0, 0), FT_CELL_A);
    ck_assert_int_eq(cell(cfg, 2, 0), FT_CELL_A);
    ck_assert_int_eq(cell(cfg, 4, 0), FT_CELL_A);
    ck_assert_int_eq(cell(cfg, 1, 1), FT_CELL_EMPTY);
    ck_assert_int_eq(cell(cfg, 3, 1), FT_CELL_B);
    ck_assert_int_eq(cell(cfg, 0, 2), FT_CELL_EMPTY);
    ck_assert_int_eq(cell(cfg, 2, 2), FT_CELL_A);
    ck_assert_int_eq(cell(cfg, 4, 2), FT_CELL_A);
    /* grains numbered in site order */
    static const int32_t xs[6] = {0, 2, 4, 3, 2, 4}, ys[6] = {0, 0, 0, 1, 2, 2};
    for (size_t i = 0; i < 6; i++) {
        ft_grain g = ft_config_grain(cfg, i);
        ck_assert_int_eq(g.x, xs[i]);
        ck_assert_int_eq(g.y, ys[i]);
        ck_assert_int_eq(g.o, i == 3 ? FT_B : FT_A);
    }
    char *back = ts_map_text(cfg);
    ck_assert_str_eq(back, text); /* the file is in the writer's form */
    free(back);
    ft_config_free(cfg);
    free(text);
}
END_TEST

START_TEST(formats2_read_trailing_spaces_optional)
{
    /* Readers accept trailing spaces on any row; writers omit them. */
    static const char *const texts[] = {
        HDR(3, 2) " . .\n/ \\ /\n",           /* writer's form */
        HDR(3, 2) " . . \n/ \\ /\n",          /* odd row with its last position */
        HDR(3, 2) " . .        \n/ \\ /  \n", /* many trailing spaces, both rows */
        HDR(3, 2) " . .\n/ \\ /",             /* no LF after the last row */
    };
    ft_config *first = NULL;
    for (size_t k = 0; k < sizeof texts / sizeof texts[0]; k++) {
        ft_config *cfg = parse_ok(texts[k], strlen(texts[k]));
        ck_assert_uint_eq(ft_config_grain_count(cfg), 3);
        ck_assert_int_eq(cell(cfg, 0, 0), FT_CELL_A);
        ck_assert_int_eq(cell(cfg, 2, 0), FT_CELL_B);
        ck_assert_int_eq(cell(cfg, 4, 0), FT_CELL_A);
        ck_assert_int_eq(cell(cfg, 1, 1), FT_CELL_EMPTY);
        ck_assert_int_eq(cell(cfg, 3, 1), FT_CELL_EMPTY);
        char *back = ts_map_text(cfg);
        ck_assert_str_eq(back, texts[0]);
        free(back);
        if (first == NULL)
            first = cfg;
        else {
            ck_assert(ft_config_equal(first, cfg));
            ft_config_free(cfg);
        }
    }
    ft_config_free(first);
}
END_TEST

START_TEST(formats2_long_lines)
{
    /* Map lines have no length limit of their own: 3 MiB of trailing spaces
     * are trailing spaces (accepted), and a long row or header line is
     * refused for what it holds. */
    size_t n = (size_t)3 << 20;
    const char *head = HDR(3, 1) "/ . .";
    size_t hl = strlen(head);
    char *t = malloc(hl + n + 2);
    ck_assert_ptr_nonnull(t);
    memcpy(t, head, hl);
    memset(t + hl, ' ', n);
    t[hl + n] = '\n';
    t[hl + n + 1] = '\0';
    ft_config *cfg = parse_ok(t, hl + n + 1);
    ck_assert_uint_eq(ft_config_grain_count(cfg), 1);
    ft_config_free(cfg);
    memset(t + hl, '.', n); /* a row far too long: its first extra position */
    refused_len(t, hl + n + 1, FT_ERR_SYNTAX, 4, 6, "'.' at x = 5", __LINE__);
    /* a header line of 3 MiB: the version echoed, cut short */
    memcpy(t, "frictris-map 1", 14);
    memset(t + 14, '1', n);
    t[14 + n] = '\n';
    refused_len(t, 15 + n, FT_ERR_SYNTAX, 1, 14, "version '1111111111111111...'", __LINE__);
    free(t);
}
END_TEST

START_TEST(formats2_read_smallest_box)
{
    /* L = 2, H = 1: two sites, x = 0 and x = 2 */
    const char *t = HDR(2, 1) "/ \\\n";
    ft_config *cfg = parse_ok(t, strlen(t));
    ck_assert_uint_eq(ft_config_site_count(cfg), 2);
    ck_assert_int_eq(cell(cfg, 0, 0), FT_CELL_A);
    ck_assert_int_eq(cell(cfg, 2, 0), FT_CELL_B);
    char *back = ts_map_text(cfg);
    ck_assert_str_eq(back, t);
    free(back);
    ft_config_free(cfg);
    t = HDR(2, 1) "\\ .";
    cfg = parse_ok(t, strlen(t));
    ck_assert_uint_eq(ft_config_grain_count(cfg), 1);
    ck_assert_int_eq(cell(cfg, 0, 0), FT_CELL_B);
    ck_assert_int_eq(cell(cfg, 2, 0), FT_CELL_EMPTY);
    ft_config_free(cfg);
}
END_TEST

START_TEST(formats2_read_empty_box)
{
    const char *t = HDR(4, 3) ". . . .\n . . .\n. . . .\n";
    ft_config *cfg = parse_ok(t, strlen(t));
    ck_assert_uint_eq(ft_config_site_count(cfg), 11);
    ck_assert_uint_eq(ft_config_grain_count(cfg), 0);
    char *back = ts_map_text(cfg);
    ck_assert_str_eq(back, t);
    free(back);
    ft_config_free(cfg);
}
END_TEST

START_TEST(R3_map_accepts_contacts_off_the_axis)
{
    /* R3 forbids same-orientation contact along the grains' own axis only:
     * A (2,0) with A (1,1) touch along "\" and B (0,0) with B (1,1) along
     * "/", both allowed. */
    const char *t = HDR(2, 2) " /\n. /\n";
    ft_config *cfg = parse_ok(t, strlen(t));
    ck_assert_uint_eq(ft_config_grain_count(cfg), 2);
    ft_config_free(cfg);
    t = HDR(2, 2) " \\\n\\ .\n";
    cfg = parse_ok(t, strlen(t));
    ck_assert_uint_eq(ft_config_grain_count(cfg), 2);
    ft_config_free(cfg);
    /* different orientations along an axis: allowed too */
    t = HDR(2, 2) " \\\n/ .\n";
    cfg = parse_ok(t, strlen(t));
    ft_config_free(cfg);
}
END_TEST

/* ------------------------------------------ FORMATS 2: write and read */

START_TEST(formats2_write_then_read_is_identity)
{
    static const uint64_t seeds[] = {11, 12, 13, 20261212};
    for (size_t s = 0; s < sizeof seeds / sizeof seeds[0]; s++) {
        ts_rand r = {seeds[s]};
        for (int i = 0; i < 60; i++) {
            int32_t L = (int32_t)(2 + ts_below(&r, 24)), H = (int32_t)(1 + ts_below(&r, 24));
            double fill = ts_below(&r, 4) == 0 ? 1.0 : ts_unit(&r);
            ft_config *cfg = i % 5 == 4 ? ts_random_relaxed(&r, L, H)
                                        : ts_random_config(&r, L, H, fill);
            char *text = ts_map_text(cfg);
            char what[96];
            snprintf(what, sizeof what, "seed %llu case %d (L %d, H %d)",
                     (unsigned long long)seeds[s], i, (int)L, (int)H);
            check_writer_layout(text, L, H, what);
            ft_config *back = NULL;
            ft_diag diag;
            ck_assert_msg(ft_map_parse(text, strlen(text), "w.map", &back, &diag) == FT_OK,
                          "%s: refused: %s\n%s", what, diag.text, text);
            ck_assert_msg(ft_config_equal(cfg, back), "%s: read back differs", what);
            char *again = ts_map_text(back);
            ck_assert_msg(strcmp(text, again) == 0, "%s: second write differs", what);
            free(again);
            free(text);
            ft_config_free(back);
            ft_config_free(cfg);
        }
    }
}
END_TEST

START_TEST(formats2_write_then_read_wide_box)
{
    ts_rand r = {77};
    ft_config *cfg = ts_random_config(&r, 3000, 3, 0.7);
    char *text = ts_map_text(cfg);
    check_writer_layout(text, 3000, 3, "wide");
    ft_config *back = parse_ok(text, strlen(text));
    ck_assert(ft_config_equal(cfg, back));
    free(text);
    ft_config_free(back);
    ft_config_free(cfg);
}
END_TEST

START_TEST(formats2_write_reports_io_error)
{
    FILE *f = fopen("/dev/full", "w");
    if (f == NULL)
        return; /* no /dev/full here */
    setvbuf(f, NULL, _IONBF, 0);
    ft_config *cfg = ts_map(WORKED);
    ck_assert_int_eq(ft_map_write(cfg, f), FT_ERR_IO);
    ft_config_free(cfg);
    fclose(f);
}
END_TEST

/* ------------------------------------------ FORMATS 2: header refusals */

START_TEST(formats2_refuse_header)
{
    REFUSED("", FT_ERR_SYNTAX, 1, 0, "empty file");
    REFUSED("\n", FT_ERR_SYNTAX, 1, 1, "not a frictris map");
    REFUSED("frictris-mop 1\nwidth 3\nheight 3\n", FT_ERR_SYNTAX, 1, 1, "not a frictris map");
    REFUSED("Frictris-map 1\n", FT_ERR_SYNTAX, 1, 1, "not a frictris map");
    REFUSED("frictris-map\n", FT_ERR_SYNTAX, 1, 1, "not a frictris map");
    REFUSED("frictris-map 2\nwidth 3\nheight 3\n", FT_ERR_SYNTAX, 1, 14, "version '2'");
    REFUSED("frictris-map 10\n", FT_ERR_SYNTAX, 1, 14, "version '10'");
    REFUSED("frictris-map 1 \n", FT_ERR_SYNTAX, 1, 14, "version");
    REFUSED("frictris-map 1", FT_ERR_SYNTAX, 2, 0, "before its 'width' line");
    REFUSED("frictris-map 1\n", FT_ERR_SYNTAX, 2, 0, "before its 'width' line");
    REFUSED("frictris-map 1\nwidth 3\n", FT_ERR_SYNTAX, 3, 0, "before its 'height' line");
    REFUSED("frictris-map 1\nheight 3\nwidth 3\n", FT_ERR_SYNTAX, 2, 1,
            "expected 'width N' (one space, then decimal digits), found 'height 3'");
    REFUSED("frictris-map 1\nwidth 3\nwidth 3\n", FT_ERR_SYNTAX, 3, 1, "expected 'height N'");
    /* a missing number is reported where it should be */
    REFUSED("frictris-map 1\nwidth\n", FT_ERR_SYNTAX, 2, 6, "missing the number after 'width'");
    REFUSED("frictris-map 1\nwidth \n", FT_ERR_SYNTAX, 2, 7, "expected 'width N'");
    REFUSED("frictris-map 1\nwidth=3\n", FT_ERR_SYNTAX, 2, 1, "expected 'width N'");
    REFUSED("frictris-map 1\n width 3\n", FT_ERR_SYNTAX, 2, 1, "expected 'width N'");
}
END_TEST

START_TEST(formats2_refuse_header_numbers)
{
    REFUSED("frictris-map 1\nwidth 3x\n", FT_ERR_SYNTAX, 2, 8, "found 'x'");
    REFUSED("frictris-map 1\nwidth -3\n", FT_ERR_SYNTAX, 2, 7, "found '-'");
    REFUSED("frictris-map 1\nwidth +3\n", FT_ERR_SYNTAX, 2, 7, "found '+'");
    REFUSED("frictris-map 1\nwidth  3\n", FT_ERR_SYNTAX, 2, 7, "found ' '");
    REFUSED("frictris-map 1\nwidth 3 \n", FT_ERR_SYNTAX, 2, 8, "found ' '");
    REFUSED("frictris-map 1\nwidth 0x10\n", FT_ERR_SYNTAX, 2, 8, "found 'x'");
    REFUSED("frictris-map 1\nwidth 3\nheight 3.0\n", FT_ERR_SYNTAX, 3, 9, "found '.'");
    /* R1: L >= 2, H >= 1 */
    REFUSED("frictris-map 1\nwidth 1\nheight 3\n", FT_ERR_RANGE, 2, 7, "out of range");
    REFUSED("frictris-map 1\nwidth 0\nheight 3\n", FT_ERR_RANGE, 2, 7, "out of range");
    REFUSED("frictris-map 1\nwidth 3\nheight 0\n", FT_ERR_RANGE, 3, 8, "out of range");
    /* the caps of R1 */
    REFUSED("frictris-map 1\nwidth 1048577\nheight 1\n", FT_ERR_RANGE, 2, 7, "1048576");
    REFUSED("frictris-map 1\nwidth 99999999999999999999\nheight 1\n", FT_ERR_RANGE, 2, 7,
            "out of range");
    REFUSED("frictris-map 1\nwidth 3\nheight 1048577\n", FT_ERR_RANGE, 3, 8, "1048576");
    /* over the site cap: reported at the height, which completes the box */
    REFUSED("frictris-map 1\nwidth 1048576\nheight 1048576\n", FT_ERR_SIZE, 3, 8, "16777216");
    REFUSED("frictris-map 1\nwidth 1048576\nheight 17\n", FT_ERR_SIZE, 3, 8, "16777216");
    REFUSED("frictris-map 1\nwidth 4096\nheight 4097\n", FT_ERR_SIZE, 3, 8,
            "the box has 16779264 sites, more than the cap of 16777216");
}
END_TEST

/* ------------------------------------------- FORMATS 2: row refusals */

START_TEST(formats2_refuse_row_count)
{
    REFUSED(HDR(3, 3), FT_ERR_SYNTAX, 4, 0, "after 0 of its 3 rows");
    REFUSED(HDR(3, 3) ". / /\n . \\\n", FT_ERR_SYNTAX, 6, 0, "after 2 of its 3 rows");
    REFUSED(HDR(3, 3) ". / /\n . \\", FT_ERR_SYNTAX, 6, 0, "after 2 of its 3 rows");
    /* nothing may follow the last row except its LF */
    REFUSED(WORKED "/ / /\n", FT_ERR_SYNTAX, 7, 1, "after the 3 rows");
    REFUSED(WORKED "\n", FT_ERR_SYNTAX, 7, 1, "an empty line after the 3 rows");
    REFUSED(WORKED " ", FT_ERR_SYNTAX, 7, 1, "after the 3 rows");
    REFUSED(WORKED "# comment\n", FT_ERR_SYNTAX, 7, 1, "after the 3 rows");
}
END_TEST

START_TEST(formats2_refuse_row_length)
{
    /* beyond x = 2L-2 only spaces */
    REFUSED(HDR(3, 3) ". / / /\n . \\\n/ / /\n", FT_ERR_SYNTAX, 4, 7, "longer");
    REFUSED(HDR(3, 3) ". / /\n . . .\n/ / /\n", FT_ERR_SYNTAX, 5, 6, "longer");
    REFUSED(HDR(3, 3) ". / /\n . \\\n/ / /    x\n", FT_ERR_SYNTAX, 6, 10, "longer");
    /* a row that ends before a site: the site is missing */
    REFUSED(HDR(3, 3) ". /\n . \\\n/ / /\n", FT_ERR_SYNTAX, 4, 5, "ends early");
    REFUSED(HDR(3, 3) ". / /\n .\n/ / /\n", FT_ERR_SYNTAX, 5, 4, "x = 3 is missing");
    REFUSED(HDR(3, 3) ". / /\n\n/ / /\n", FT_ERR_SYNTAX, 5, 2, "ends early");
    REFUSED(HDR(3, 3) ". / /\n . \\\n\n", FT_ERR_SYNTAX, 6, 1, "ends early");
    REFUSED(HDR(3, 3) ". / /\n . \\\n/ / ", FT_ERR_SYNTAX, 6, 5, "ends early");
}
END_TEST

START_TEST(formats2_refuse_characters)
{
    /* a grain or '.' at a position that is not a site (x + y odd) */
    REFUSED(HDR(3, 3) ". //\n . \\\n/ / /\n", FT_ERR_NOT_SITE, 4, 4, "not a site");
    REFUSED(HDR(3, 3) "..  /\n . \\\n/ / /\n", FT_ERR_NOT_SITE, 4, 2, "not a site");
    REFUSED(HDR(3, 3) ". / /\n/. \\\n/ / /\n", FT_ERR_NOT_SITE, 5, 1, "(x = 0, y = 1)");
    REFUSED(HDR(3, 3) ". / /\n . \\\n/ / /\\\n", FT_ERR_SYNTAX, 6, 6, "longer");
    REFUSED(HDR(3, 3) ". / /\n . \\\n/x/ /\n", FT_ERR_NOT_SITE, 6, 2, "not a site");
    /* a bad character at a site */
    REFUSED(HDR(3, 3) "x / /\n . \\\n/ / /\n", FT_ERR_SYNTAX, 4, 1, "expected '/', '\\' or '.'");
    REFUSED(HDR(3, 3) "  / /\n . \\\n/ / /\n", FT_ERR_SYNTAX, 4, 1, "' ' at site");
    REFUSED(HDR(3, 3) ". / /\n . |\n/ / /\n", FT_ERR_SYNTAX, 5, 4, "(x = 3, y = 1)");
    REFUSED(HDR(3, 3) ". / /\n . \\\n/ A /\n", FT_ERR_SYNTAX, 6, 3, "'A'");
    REFUSED(HDR(3, 3) ". / /\n . \\\n/ / #\n", FT_ERR_SYNTAX, 6, 5, "'#'");
}
END_TEST

START_TEST(R3_map_refuses_exclusion_violations)
{
    /* two A grains along "/": (0,0) and its UR (1,1); the lower is (0,0),
     * row 0 on line 5, column 1 */
    REFUSED(HDR(2, 2) " /\n/ .\n", FT_ERR_EXCLUSION, 5, 1, "R3");
    REFUSED(HDR(2, 2) " /\n/ .\n", FT_ERR_EXCLUSION, 5, 1, "(x = 0, y = 0) and (x = 1, y = 1)");
    /* two B grains along "\": (2,0) and its UL (1,1); the lower is (2,0) */
    REFUSED(HDR(2, 2) " \\\n. \\\n", FT_ERR_EXCLUSION, 5, 3, "(x = 2, y = 0) and (x = 1, y = 1)");
    /* L = 4, H = 4 with two violations: the B pair (3,1)-(2,2) and the A pair
     * (4,2)-(5,3).  In text order the A pair's upper grain comes first, but
     * the first pair in site order is the one whose lower grain is (3,1):
     * line 3 + (4 - 1) = 6, column 4. */
    REFUSED(HDR(4, 4) " . . /\n. \\ / .\n . \\ .\n. . . .\n", FT_ERR_EXCLUSION, 6, 4,
            "(x = 3, y = 1) and (x = 2, y = 2)");
    /* only the A pair: lower grain (4,2), line 5, column 5 */
    REFUSED(HDR(4, 4) " . . /\n. . / .\n . \\ .\n. . . .\n", FT_ERR_EXCLUSION, 5, 5,
            "A grains at (x = 4, y = 2)");
    /* the ground state with one grain turned: B at (2,0) under B (1,1) */
    REFUSED(HDR(3, 3) "/ / /\n \\ \\\n/ \\ /\n", FT_ERR_EXCLUSION, 6, 3, "B grains");
}
END_TEST

/* --------------------------------- FORMATS 0: text conventions in maps */

START_TEST(formats0_map_refuse_bytes)
{
    REFUSED("\xef\xbb\xbf" WORKED, FT_ERR_SYNTAX, 1, 1, "byte-order mark");
    REFUSED("frictris-map 1\r\nwidth 3\r\nheight 3\r\n", FT_ERR_SYNTAX, 1, 15, "carriage return");
    REFUSED(HDR(3, 3) ". / /\r\n . \\\n/ / /\n", FT_ERR_SYNTAX, 4, 6, "carriage return");
    REFUSED(HDR(3, 3) ". / /\n . \\\n/ / /\r", FT_ERR_SYNTAX, 6, 6, "carriage return");
    REFUSED("frictris-map 1\nwidth\t3\n", FT_ERR_SYNTAX, 2, 6, "tab");
    REFUSED(HDR(3, 3) ".\t/ /\n . \\\n/ / /\n", FT_ERR_SYNTAX, 4, 2, "tab");
    REFUSED(HDR(3, 3) ". / /\n . \\\n/ / /   \t\n", FT_ERR_SYNTAX, 6, 9, "tab");
    refused_len(HDR(3, 3) ". / /\n . \\\n/ \0 /\n", strlen(HDR(3, 3)) + 17, FT_ERR_SYNTAX, 6, 3,
                "byte 0x00", __LINE__);
    REFUSED(HDR(3, 3) ". / /\n . \\\n/ \x80 /\n", FT_ERR_SYNTAX, 6, 3, "byte 0x80");
    REFUSED(HDR(3, 3) ". / /\n . \xc3\xa9\n/ / /\n", FT_ERR_SYNTAX, 5, 4, "byte 0xc3");
}
END_TEST

/* ---------------------------------------------- FORMATS 4: loads dump */

static char *loads_text(const ft_config *cfg, const ft_loads *ld)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(ft_loads_dump_write(cfg, ld, f), FT_OK);
    ck_assert_int_eq(fclose(f), 0);
    return buf;
}

START_TEST(formats4_loads_write_format)
{
    /* Values set by hand (not computed), so that this checks the writer
     * alone: "%a" in glibc's form, grains in site order. */
    ft_config *cfg = ts_map(WORKED);
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, cfg), FT_OK);
    ck_assert_uint_eq(ld.n_sites, 8);
    for (size_t s = 0; s < ld.n_sites; s++)
        ld.load[s] = 99.0; /* empty sites must not be printed */
    ld.load[ft_config_site_index(cfg, 0, 0)] = 1.5;
    ld.load[ft_config_site_index(cfg, 2, 0)] = 0x1p-1074;
    ld.load[ft_config_site_index(cfg, 4, 0)] = 1.0 / 3.0;
    ld.load[ft_config_site_index(cfg, 3, 1)] = 0.0;
    ld.load[ft_config_site_index(cfg, 2, 2)] = 1e300;
    ld.load[ft_config_site_index(cfg, 4, 2)] = 2.0;
    ld.totals.F = 6.0;
    ld.totals.WL = 0.0;
    ld.totals.WR = 0.5;
    ld.totals.U = 0x1p-1074;
    ld.totals.n_frozen = 3;
    char *t = loads_text(cfg, &ld);
    ck_assert_str_eq(t, "N 6\n"
                        "F 0x1.8p+2\n"
                        "WL 0x0p+0\n"
                        "WR 0x1p-1\n"
                        "U 0x0.0000000000001p-1022\n"
                        "0 0 A 0x1.8p+0\n"
                        "2 0 A 0x0.0000000000001p-1022\n"
                        "4 0 A 0x1.5555555555555p-2\n"
                        "3 1 B 0x0p+0\n"
                        "2 2 A 0x1.7e43c8800759cp+996\n"
                        "4 2 A 0x1p+1\n");
    /* every value reads back exactly */
    double v = strtod("0x1.5555555555555p-2", NULL);
    ck_assert(v == 1.0 / 3.0);
    free(t);
    ft_loads_clear(&ld);
    ft_config_free(cfg);
}
END_TEST

START_TEST(formats4_loads_write_empty_box)
{
    ft_config *cfg = ts_map(HDR(2, 2) " .\n. .\n");
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, cfg), FT_OK);
    ft_loads_compute(cfg, 12.0, 0.5, &ld);
    char *t = loads_text(cfg, &ld);
    ck_assert_str_eq(t, "N 0\nF 0x0p+0\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n");
    free(t);
    ft_loads_clear(&ld);
    ft_config_free(cfg);
}
END_TEST

START_TEST(formats4_loads_write_worked_example)
{
    /* MODEL.md "Worked example", q = 1/2, w_c = 3: loads in site order 1.5,
     * 2.25, 2.25, 2.5, 1, 1 and F = 6. */
    ft_config *cfg = ts_map(WORKED);
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, cfg), FT_OK);
    ft_loads_compute(cfg, 3.0, 0.5, &ld);
    char *t = loads_text(cfg, &ld);
    ck_assert_str_eq(t, "N 6\nF 0x1.8p+2\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n"
                        "0 0 A 0x1.8p+0\n2 0 A 0x1.2p+1\n4 0 A 0x1.2p+1\n"
                        "3 1 B 0x1.4p+1\n2 2 A 0x1p+0\n4 2 A 0x1p+0\n");
    free(t);
    ft_loads_clear(&ld);
    ft_config_free(cfg);
}
END_TEST

/* --------------------------------------------------- FORMATS 3: trace */

static char *trace_text(unsigned record, const ft_obs *obs, size_t n_obs)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(ft_trace_write_header(record, f), FT_OK);
    for (size_t i = 0; i < n_obs; i++)
        ck_assert_int_eq(ft_trace_write_line(record, &obs[i], f), FT_OK);
    ck_assert_int_eq(fclose(f), 0);
    return buf;
}

START_TEST(formats3_trace_header_and_lines)
{
    const ft_obs obs[2] = {
        {0, 0.74489795918367352, 0.0, 0.051522714120370371, 0.46464646464646464, 297, 0.0},
        {1000000000000ull, 1.0, 1.0 / 3.0, 0x1p-1074, 0.1, 0, 0.75},
    };
    static const struct {
        unsigned record;
        const char *text;
    } cases[] = {
        {FT_REC_ALL,
         "t,rho,mu,R,phi,N\n"
         "0,0.74489795918367352,0,0.051522714120370371,0.46464646464646464,297\n"
         "1000000000000,1,0.33333333333333331,4.9406564584124654e-324,0.10000000000000001,0\n"},
        {0, "t\n0\n1000000000000\n"},
        {FT_REC_RHO, "t,rho\n0,0.74489795918367352\n1000000000000,1\n"},
        {FT_REC_N, "t,N\n0,297\n1000000000000,0\n"},
        {FT_REC_RHO | FT_REC_N, "t,rho,N\n0,0.74489795918367352,297\n1000000000000,1,0\n"},
        {FT_REC_MU | FT_REC_PHI, "t,mu,phi\n0,0,0.46464646464646464\n1000000000000,0."
                                 "33333333333333331,0.10000000000000001\n"},
        {FT_REC_R, "t,R\n0,0.051522714120370371\n1000000000000,4.9406564584124654e-324\n"},
        /* R12: mu_pile only when listed, after N */
        {FT_REC_MU_PILE, "t,mu_pile\n0,0\n1000000000000,0.75\n"},
        {FT_REC_KNOWN,
         "t,rho,mu,R,phi,N,mu_pile\n"
         "0,0.74489795918367352,0,0.051522714120370371,0.46464646464646464,297,0\n"
         "1000000000000,1,0.33333333333333331,4.9406564584124654e-324,0.10000000000000001,0,0."
         "75\n"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char *t = trace_text(cases[k].record, obs, 2);
        ck_assert_msg(strcmp(t, cases[k].text) == 0, "record %#x:\n%s\nexpected\n%s",
                      cases[k].record, t, cases[k].text);
        ck_assert_ptr_null(strchr(t, ' ')); /* no spaces */
        free(t);
    }
    /* "%.17g" reads back to the same binary64 */
    char buf[64];
    snprintf(buf, sizeof buf, "%.17g", 0.74489795918367352);
    ck_assert(strtod(buf, NULL) == 0.74489795918367352);
}
END_TEST

START_TEST(formats3_trace_write_reports_io_error)
{
    FILE *f = fopen("/dev/full", "w");
    if (f == NULL)
        return;
    setvbuf(f, NULL, _IONBF, 0);
    ft_obs obs = {0, 0.5, 0, 0, 0, 3, 0};
    ck_assert_int_eq(ft_trace_write_header(FT_REC_ALL, f), FT_ERR_IO);
    ck_assert_int_eq(ft_trace_write_line(FT_REC_ALL, &obs, f), FT_ERR_IO);
    ck_assert_int_eq(ft_trace_write_line(0, &obs, f), FT_ERR_IO);
    fclose(f);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("map, trace, loads dump (FORMATS 0, 2, 3, 4)");
    TCase *tc = tcase_create("FORMATS 2");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, formats2_read_worked_example_file);
    tcase_add_test(tc, formats2_read_trailing_spaces_optional);
    tcase_add_test(tc, formats2_read_smallest_box);
    tcase_add_test(tc, formats2_read_empty_box);
    tcase_add_test(tc, R3_map_accepts_contacts_off_the_axis);
    tcase_add_test(tc, formats2_write_then_read_is_identity);
    tcase_add_test(tc, formats2_write_then_read_wide_box);
    tcase_add_test(tc, formats2_write_reports_io_error);
    tcase_add_test(tc, formats2_refuse_header);
    tcase_add_test(tc, formats2_refuse_header_numbers);
    tcase_add_test(tc, formats2_refuse_row_count);
    tcase_add_test(tc, formats2_refuse_row_length);
    tcase_add_test(tc, formats2_long_lines);
    tcase_add_test(tc, formats2_refuse_characters);
    tcase_add_test(tc, R3_map_refuses_exclusion_violations);
    tcase_add_test(tc, formats0_map_refuse_bytes);
    suite_add_tcase(s, tc);
    TCase *tc3 = tcase_create("FORMATS 3, 4");
    tcase_add_test(tc3, formats4_loads_write_format);
    tcase_add_test(tc3, formats4_loads_write_empty_box);
    tcase_add_test(tc3, formats4_loads_write_worked_example);
    tcase_add_test(tc3, formats3_trace_header_and_lines);
    tcase_add_test(tc3, formats3_trace_write_reports_io_error);
    suite_add_tcase(s, tc3);
    return ts_run_suite(s);
}
