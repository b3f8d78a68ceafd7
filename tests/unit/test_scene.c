/* test_scene.c - the scene file (spec/FORMATS.md section 1), its text
 * conventions (FORMATS 0), --set, ft_scene_write / ft_scene_parse round
 * trips, and ft_diag_format.
 *
 * Columns are 1-based byte offsets in the line, worked out by hand for each
 * case (e.g. in "w_c = 12x" the value starts at column 7 and the 'x' is at
 * column 9). */
#include "support.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------ helpers */

/* The keys the last parse_base or set gave (a parse replaces them, a set
 * adds its key). */
static unsigned given;

/* Parses text over the defaults, with base_dir, as file "t.scene". */
static ft_error parse_base(ft_scene *sc, const char *text, size_t len, const char *base,
                           ft_diag *diag)
{
    ts_scene_reset(sc);
    ft_scene_keys keys;
    memset(&keys, 0, sizeof keys);
    ft_error err = ft_scene_parse(sc, text, len, "t.scene", base, &keys, diag);
    given = keys.given;
    return err;
}

/* --set KEY=VALUE over sc. */
static ft_error set(ft_scene *sc, const char *assignment, ft_diag *diag)
{
    unsigned bit = 0;
    ft_error err = ft_scene_set(sc, assignment, "--set", &bit, diag);
    given |= bit;
    return err;
}

/* Parses text (NUL-terminated) and fails the test if it is refused. */
static void parse_ok(ft_scene *sc, const char *text)
{
    ft_diag diag;
    ft_error err = parse_base(sc, text, strlen(text), NULL, &diag);
    if (err != FT_OK) {
        char buf[1200];
        ft_diag_format(&diag, buf, sizeof buf);
        ck_abort_msg("scene refused: %s\n--- text:\n%s", buf, text);
    }
    ck_assert_int_eq(diag.code, FT_OK);
}

/* Checks that text (len bytes) is refused with code at line:column and a
 * message containing needle; diag.file must be "t.scene". */
static void refused_len(const char *text, size_t len, ft_error code, size_t line, size_t column,
                        const char *needle, int src_line)
{
    SCENE(sc);
    ft_diag diag;
    ft_error err = parse_base(&sc, text, len, NULL, &diag);
    char buf[1200];
    ft_diag_format(&diag, buf, sizeof buf);
    ck_assert_msg(err == code && diag.code == code,
                  "case at line %d: expected code %d, got %d (diag %d): %s", src_line, (int)code,
                  (int)err, (int)diag.code, buf);
    ck_assert_msg(diag.line == line && diag.column == column,
                  "case at line %d: expected %zu:%zu, got %zu:%zu: %s", src_line, line, column,
                  diag.line, diag.column, buf);
    ck_assert_msg(strcmp(diag.file, "t.scene") == 0, "case at line %d: file '%s'", src_line,
                  diag.file);
    ck_assert_msg(strstr(diag.text, needle) != NULL, "case at line %d: message lacks '%s': %s",
                  src_line, needle, buf);
}
#define REFUSED(text, code, line, col, needle)                                                     \
    refused_len((text), strlen(text), (code), (line), (col), (needle), __LINE__)

static bool same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* ------------------------------------------------------ FORMATS 1: defaults */

START_TEST(formats1_default_values)
{
    SCENE(sc);
    memset(&sc, 0x5a, sizeof sc); /* ft_scene_init must set every field */
    ft_scene_init(&sc);
    ck_assert_int_eq(sc.params.width, 40);
    ck_assert_int_eq(sc.params.height, 40);
    ck_assert(same_bits(sc.params.w_c, 12.0));
    ck_assert(same_bits(sc.params.p_up, 0.5));
    ck_assert(same_bits(sc.params.q, 0.5));
    ck_assert_uint_eq(sc.params.seed, 1);
    ck_assert_uint_eq(sc.params.taps, 1000);
    ck_assert_int_eq(sc.params.init, FT_INIT_RAIN);
    ck_assert_str_eq(MAP_OF(sc), "");
    ck_assert(sc.params.max_grains == FT_NO_CAP);
    ck_assert_int_eq(sc.params.schedule, FT_SCHEDULE_TAP);
    ck_assert_uint_eq(sc.params.record, FT_REC_ALL);
    ck_assert_int_eq(sc.params.engine, FT_ENGINE_REF);
    ck_assert_int_eq(sc.params.precision, FT_PRECISION_DOUBLE);
    ck_assert_ptr_null(sc.init_map);
    ft_diag diag;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_OK);
}
END_TEST

START_TEST(formats1_empty_text_keeps_defaults)
{
    SCENE(sc);
    SCENE(def);
    ts_scene_reset(&def);
    parse_ok(&sc, "");
    ck_assert(ft_scene_equal(&sc, &def));
    ck_assert_uint_eq(given, 0);
    parse_ok(&sc, "\n\n   \n# nothing but comments\n   # indented comment\n");
    ck_assert(ft_scene_equal(&sc, &def));
    ck_assert_uint_eq(given, 0);
}
END_TEST

/* -------------------------------------------------- FORMATS 1: every key */

START_TEST(formats1_every_key_valid)
{
    SCENE(sc);
    parse_ok(&sc, "width = 7\n"
                  "height = 9\n"
                  "w_c = 0x1.8p+1\n"
                  "p_up = 0.25\n"
                  "q = .75\n"
                  "seed = 4294967295\n"
                  "taps = 1000000000000\n"
                  "init = ground\n"
                  "max_grains = 16777216\n"
                  "schedule = move\n"
                  "record = rho, R ,N\n");
    ck_assert_int_eq(sc.params.width, 7);
    ck_assert_int_eq(sc.params.height, 9);
    ck_assert(same_bits(sc.params.w_c, 3.0));
    ck_assert(same_bits(sc.params.p_up, 0.25));
    ck_assert(same_bits(sc.params.q, 0.75));
    ck_assert_uint_eq(sc.params.seed, 4294967295u);
    ck_assert(sc.params.taps == 1000000000000ull);
    ck_assert_int_eq(sc.params.init, FT_INIT_GROUND);
    ck_assert(sc.params.max_grains == 16777216u);
    ck_assert_int_eq(sc.params.schedule, FT_SCHEDULE_MOVE);
    ck_assert_uint_eq(sc.params.record, FT_REC_RHO | FT_REC_R | FT_REC_N);
    ck_assert_uint_eq(given, FT_KEY_WIDTH | FT_KEY_HEIGHT | FT_KEY_W_C | FT_KEY_P_UP | FT_KEY_Q |
                                 FT_KEY_SEED | FT_KEY_TAPS | FT_KEY_INIT | FT_KEY_MAX_GRAINS |
                                 FT_KEY_SCHEDULE | FT_KEY_RECORD);
}
END_TEST

START_TEST(formats1_given_bits_only_for_given_keys)
{
    SCENE(sc);
    parse_ok(&sc, "taps = 3\nq = 1\n");
    ck_assert_uint_eq(given, FT_KEY_TAPS | FT_KEY_Q);
    ck_assert_uint_eq(sc.params.taps, 3);
    ck_assert(same_bits(sc.params.q, 1.0));
    ck_assert_int_eq(sc.params.width, 40); /* untouched keys keep their defaults */
    ck_assert_uint_eq(sc.params.seed, 1);
}
END_TEST

START_TEST(formats1_reals_decimal_and_hex)
{
    /* "rounded to the nearest binary64 (strtod in the C locale)". */
    static const struct {
        const char *text;
        double value;
    } cases[] = {
        {"0", 0.0},
        {"0.0", 0.0},
        {"0e5", 0.0},
        {"0x0p+0", 0.0},
        {"5.", 5.0},
        {".5", 0.5},
        {"1e2", 100.0},
        {"1E+2", 100.0},
        {"2.5e-1", 0.25},
        {"12", 12.0},
        {"0.1", 0.1},
        {"0x1.8p+1", 3.0},
        {"0X1P-1", 0.5},
        {"0x.8p1", 1.0},
        {"0x10", 16.0},
        {"0x1p-1074", 0x1p-1074},               /* subnormal: accepted */
        {"4.9406564584124654e-324", 0x1p-1074}, /* the same, in decimal */
        {"0x1.0000000000001p-1075", 0x1p-1074}, /* rounds up to the least subnormal */
        {"1e-320", 1e-320},
        {"0x1.fffffffffffffp-1", 0x1.fffffffffffffp-1}, /* 1 - 2^-53 */
        {"1e300", 1e300},
        {"1.7976931348623157e308", DBL_MAX},
        {"1.7976931348623158e308", DBL_MAX}, /* below the halfway point to 2^1024 */
        {"007.5", 7.5},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char text[128];
        snprintf(text, sizeof text, "w_c = %s\n", cases[k].text);
        SCENE(sc);
        parse_ok(&sc, text);
        ck_assert_msg(same_bits(sc.params.w_c, cases[k].value), "w_c = %s read as %a, expected %a",
                      cases[k].text, sc.params.w_c, cases[k].value);
    }
    /* p_up and q take the same syntax, in [0, 1] (both ends included). */
    SCENE(sc);
    parse_ok(&sc, "p_up = 0x1p-1074\nq = 0x1.fffffffffffffp-1\n");
    ck_assert(same_bits(sc.params.p_up, 0x1p-1074));
    ck_assert(same_bits(sc.params.q, 0x1.fffffffffffffp-1));
    parse_ok(&sc, "p_up = 1\nq = 0\n");
    ck_assert(same_bits(sc.params.p_up, 1.0));
    ck_assert(same_bits(sc.params.q, 0.0));
    parse_ok(&sc, "p_up = 1.0\nq = 1e0\n");
    ck_assert(same_bits(sc.params.p_up, 1.0));
    ck_assert(same_bits(sc.params.q, 1.0));
}
END_TEST

START_TEST(formats1_w_c_inf)
{
    SCENE(sc);
    parse_ok(&sc, "w_c = inf\n");
    ck_assert(isinf(sc.params.w_c) && sc.params.w_c > 0);
    ck_assert_uint_eq(given, FT_KEY_W_C);
}
END_TEST

START_TEST(formats1_integers_and_ranges_accepted)
{
    SCENE(sc);
    parse_ok(&sc, "width = 2\nheight = 1\nseed = 1\ntaps = 0\nmax_grains = 0\n");
    ck_assert_int_eq(sc.params.width, 2);
    ck_assert_int_eq(sc.params.height, 1);
    ck_assert_uint_eq(sc.params.seed, 1);
    ck_assert_uint_eq(sc.params.taps, 0);
    ck_assert(sc.params.max_grains == 0);
    parse_ok(&sc, "width = 007\nmax_grains = none\n");
    ck_assert_int_eq(sc.params.width, 7);
    ck_assert(sc.params.max_grains == FT_NO_CAP);
    ck_assert_uint_eq(given, FT_KEY_WIDTH | FT_KEY_MAX_GRAINS);
    /* The widest box (L = 1048576) still fits the site cap with H = 16:
     * 8 * 1048576 + 8 * 1048575 = 16777208 <= 2^24 (MODEL R1). */
    parse_ok(&sc, "width = 1048576\nheight = 16\n");
    ck_assert_int_eq(sc.params.width, 1048576);
    ck_assert_int_eq(sc.params.height, 16);
    parse_ok(&sc, "width = 2\nheight = 1048576\n"); /* 2^20 + 2^19 sites */
    ck_assert_int_eq(sc.params.height, 1048576);
}
END_TEST

START_TEST(formats1_record_lists)
{
    static const struct {
        const char *value;
        unsigned bits;
    } cases[] = {
        {"rho,mu,R,phi,N", FT_REC_ALL},
        {"N,phi,R,mu,rho", FT_REC_ALL}, /* the order given does not matter */
        {"rho", FT_REC_RHO},
        {"mu", FT_REC_MU},
        {"R", FT_REC_R},
        {"phi", FT_REC_PHI},
        {"N", FT_REC_N},
        {"rho , mu", FT_REC_RHO | FT_REC_MU},
        {"  phi  ,N   ", FT_REC_PHI | FT_REC_N},
        {"mu,R", FT_REC_MU | FT_REC_R},
        {"mu_pile", FT_REC_MU_PILE}, /* R12: only when listed */
        {"mu_pile,rho,mu,R,phi,N", FT_REC_KNOWN},
        {"none", 0},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char text[128];
        snprintf(text, sizeof text, "record = %s\n", cases[k].value);
        SCENE(sc);
        parse_ok(&sc, text);
        ck_assert_msg(sc.params.record == cases[k].bits, "record = %s gave %#x", cases[k].value,
                      sc.params.record);
    }
}
END_TEST

START_TEST(formats1_schedule_values)
{
    SCENE(sc);
    parse_ok(&sc, "schedule = move\n");
    ck_assert_int_eq(sc.params.schedule, FT_SCHEDULE_MOVE);
    parse_ok(&sc, "schedule = tap\n");
    ck_assert_int_eq(sc.params.schedule, FT_SCHEDULE_TAP);
    ck_assert_uint_eq(given, FT_KEY_SCHEDULE);
}
END_TEST

START_TEST(R8_rain_stop_key_values)
{
    /* FORMATS 1: rain_stop = full (the default) or first_reject; accepted
     * with every init (it acts with init = rain only). */
    SCENE(sc);
    ts_scene_reset(&sc);
    ck_assert_int_eq(sc.params.rain_stop, FT_RAIN_FULL);
    parse_ok(&sc, "rain_stop = first_reject\n");
    ck_assert_int_eq(sc.params.rain_stop, FT_RAIN_FIRST_REJECT);
    ck_assert_uint_eq(given, FT_KEY_RAIN_STOP);
    parse_ok(&sc, "rain_stop = full\n");
    ck_assert_int_eq(sc.params.rain_stop, FT_RAIN_FULL);
    parse_ok(&sc, "init = ground\nrain_stop = first_reject\n");
    ck_assert_int_eq(sc.params.rain_stop, FT_RAIN_FIRST_REJECT);
    ck_assert_int_eq(sc.params.init, FT_INIT_GROUND);
}
END_TEST

START_TEST(formats1_init_values_and_base_dir)
{
    SCENE(sc);
    ft_diag diag;
    const char *t;
    parse_ok(&sc, "init = rain\n");
    ck_assert_int_eq(sc.params.init, FT_INIT_RAIN);
    parse_ok(&sc, "init = ground\n");
    ck_assert_int_eq(sc.params.init, FT_INIT_GROUND);

    /* map:PATH is relative to the scene file's directory (base_dir). */
    t = "init = map:maps/a.map\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), "/some/dir", &diag), FT_OK);
    ck_assert_int_eq(sc.params.init, FT_INIT_MAP);
    ck_assert_str_eq(MAP_OF(sc), "/some/dir/maps/a.map");
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), "rel/dir", &diag), FT_OK);
    ck_assert_str_eq(MAP_OF(sc), "rel/dir/maps/a.map");
    /* no base directory: the path as given */
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), NULL, &diag), FT_OK);
    ck_assert_str_eq(MAP_OF(sc), "maps/a.map");
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), "", &diag), FT_OK);
    ck_assert_str_eq(MAP_OF(sc), "maps/a.map");
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), ".", &diag), FT_OK);
    ck_assert_str_eq(MAP_OF(sc), "maps/a.map");
    /* a scene in the root directory: one slash, not "//" (which POSIX
     * leaves implementation-defined) */
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), "/", &diag), FT_OK);
    ck_assert_str_eq(MAP_OF(sc), "/maps/a.map");
    /* an absolute path is kept whatever the base */
    t = "init = map:/abs/x.map\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), "/some/dir", &diag), FT_OK);
    ck_assert_str_eq(MAP_OF(sc), "/abs/x.map");
    /* '#' not preceded by a space, '=' and inner spaces belong to the path */
    t = "init = map:my maps/a#1=b.map   # comment\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), NULL, &diag), FT_OK);
    ck_assert_str_eq(MAP_OF(sc), "my maps/a#1=b.map");
    ck_assert_uint_eq(given, FT_KEY_INIT);
}
END_TEST

START_TEST(formats1_map_path_length_limit)
{
    /* "at most 4095 bytes" */
    size_t n = 4095;
    char *t = malloc(n + 32);
    ck_assert_ptr_nonnull(t);
    strcpy(t, "init = map:");
    size_t off = strlen(t);
    memset(t + off, 'p', n);
    strcpy(t + off + n, "\n");
    SCENE(sc);
    parse_ok(&sc, t);
    ck_assert_uint_eq(strlen(MAP_OF(sc)), 4095);
    memset(t + off, 'p', n + 1);
    strcpy(t + off + n + 1, "\n");
    REFUSED(t, FT_ERR_RANGE, 1, 12, "longer than 4095");
    free(t);
}
END_TEST

/* ------------------------------------- FORMATS 1: comments and layout */

START_TEST(formats1_comments_blank_lines_spaces)
{
    SCENE(sc);
    parse_ok(&sc, "# a small pile, friction threshold 8\n"
                  "\n"
                  "     \n"
                  "   # indented comment\n"
                  "width = 20\n"
                  "  height=20  \n"
                  "w_c = 8        # slipping threshold\n"
                  "seed   =   7 #\n"
                  "taps = 50 # # several #\n");
    ck_assert_int_eq(sc.params.width, 20);
    ck_assert_int_eq(sc.params.height, 20);
    ck_assert(same_bits(sc.params.w_c, 8.0));
    ck_assert_uint_eq(sc.params.seed, 7);
    ck_assert_uint_eq(sc.params.taps, 50);
    ck_assert_uint_eq(given, FT_KEY_WIDTH | FT_KEY_HEIGHT | FT_KEY_W_C | FT_KEY_SEED | FT_KEY_TAPS);
}
END_TEST

START_TEST(formats1_example_of_the_spec)
{
    /* The example of FORMATS.md section 1, verbatim. */
    SCENE(sc);
    parse_ok(&sc, "# a small pile, friction threshold 8\n"
                  "width = 20\n"
                  "height = 20\n"
                  "w_c = 8        # slipping threshold\n"
                  "seed = 7\n"
                  "taps = 50\n");
    SCENE(expect);
    ts_scene_reset(&expect);
    expect.params.width = 20;
    expect.params.height = 20;
    expect.params.w_c = 8;
    expect.params.seed = 7;
    expect.params.taps = 50;
    ck_assert(ft_scene_equal(&sc, &expect));
}
END_TEST

START_TEST(formats0_missing_final_newline)
{
    SCENE(sc);
    parse_ok(&sc, "width = 5");
    ck_assert_int_eq(sc.params.width, 5);
    parse_ok(&sc, "width = 5\nheight = 6");
    ck_assert_int_eq(sc.params.height, 6);
    parse_ok(&sc, "width = 5\n# last line a comment without LF");
    ck_assert_int_eq(sc.params.width, 5);
    /* a hash directly after the value is not a comment */
    REFUSED("height = 6#x", FT_ERR_SYNTAX, 1, 11, "unexpected '#'");
}
END_TEST

/* ------------------------------------------- FORMATS 1: line refusals */

START_TEST(formats1_refuse_line_structure)
{
    REFUSED("= 5\n", FT_ERR_SYNTAX, 1, 1, "missing key");
    REFUSED("width = 5\n   = 5\n", FT_ERR_SYNTAX, 2, 4, "missing key");
    REFUSED("width 5\n", FT_ERR_SYNTAX, 1, 1, "no '='");
    REFUSED("\n\n  width 5\n", FT_ERR_SYNTAX, 3, 3, "no '='");
    REFUSED("width 5 # a = b\n", FT_ERR_SYNTAX, 1, 1, "no '='"); /* '=' only in the comment */
    REFUSED("width =\n", FT_ERR_SYNTAX, 1, 7, "no value");
    REFUSED("width =    \n", FT_ERR_SYNTAX, 1, 7, "no value");
    REFUSED("  width =   # nothing\n", FT_ERR_SYNTAX, 1, 9, "no value");
    REFUSED("widht = 5\n", FT_ERR_KEY, 1, 1, "unknown key 'widht'");
    REFUSED("# c\n  Width = 5\n", FT_ERR_KEY, 2, 3, "unknown key 'Width'"); /* case matters */
    REFUSED("w c = 5\n", FT_ERR_KEY, 1, 1, "unknown key 'w c'");
    REFUSED("width = 5\n# c\nwidth = 6\n", FT_ERR_KEY, 3, 1, "first set on line 1");
    REFUSED("taps = 5\nseed = 2\n\n  seed = 2\n", FT_ERR_KEY, 4, 3, "duplicate key 'seed'");
    REFUSED("taps = 5\nseed = 2\n\n  seed = 2\n", FT_ERR_KEY, 4, 3, "first set on line 2");
}
END_TEST

START_TEST(formats1_refuse_numbers)
{
    /* integers: digits only */
    REFUSED("width = 12x\n", FT_ERR_SYNTAX, 1, 11, "unexpected 'x'");
    REFUSED("taps = 1.5\n", FT_ERR_SYNTAX, 1, 9, "unexpected '.'");
    REFUSED("taps = 1e3\n", FT_ERR_SYNTAX, 1, 9, "unexpected 'e'");
    REFUSED("taps = 5 6\n", FT_ERR_SYNTAX, 1, 9, "unexpected ' '");
    REFUSED("taps = x\n", FT_ERR_SYNTAX, 1, 8, "expected an integer");
    REFUSED("taps = -1\n", FT_ERR_RANGE, 1, 8, "negative");
    REFUSED("taps = +1\n", FT_ERR_SYNTAX, 1, 8, "sign");
    REFUSED("width = 0\n", FT_ERR_RANGE, 1, 9, "out of range");
    REFUSED("width = 1\n", FT_ERR_RANGE, 1, 9, "[2, 1048576]");
    REFUSED("width = 1048577\n", FT_ERR_RANGE, 1, 9, "[2, 1048576]");
    REFUSED("width = 1000000000\n", FT_ERR_RANGE, 1, 9, "out of range");
    REFUSED("width = 99999999999999999999999999\n", FT_ERR_RANGE, 1, 9, "out of range");
    REFUSED("height = 0\n", FT_ERR_RANGE, 1, 10, "[1, 1048576]");
    REFUSED("height = 1048577\n", FT_ERR_RANGE, 1, 10, "[1, 1048576]");
    REFUSED("width = inf\n", FT_ERR_RANGE, 1, 9, "only w_c may be infinite");
    REFUSED("seed = 4294967296\n", FT_ERR_RANGE, 1, 8, "[1, 4294967295]");
    REFUSED("taps = 1000000000001\n", FT_ERR_RANGE, 1, 8, "[0, 1000000000000]");
    REFUSED("max_grains = 16777217\n", FT_ERR_RANGE, 1, 14, "[0, 16777216]");
    REFUSED("max_grains = nonE\n", FT_ERR_SYNTAX, 1, 14, "expected an integer");
    /* reals */
    REFUSED("w_c = 12x\n", FT_ERR_SYNTAX, 1, 9, "unexpected 'x'");
    REFUSED("w_c = 1e\n", FT_ERR_SYNTAX, 1, 8, "unexpected 'e'");
    REFUSED("w_c = 0x1p\n", FT_ERR_SYNTAX, 1, 10, "unexpected 'p'");
    REFUSED("w_c = 1.2.3\n", FT_ERR_SYNTAX, 1, 10, "unexpected '.'");
    REFUSED("w_c = .\n", FT_ERR_SYNTAX, 1, 7, "expected a number or inf");
    REFUSED("w_c = 0x\n", FT_ERR_SYNTAX, 1, 7, "expected a number");
    REFUSED("w_c = infinity\n", FT_ERR_SYNTAX, 1, 7, "expected a number");
    REFUSED("w_c = 1e400\n", FT_ERR_RANGE, 1, 7, "too large");
    REFUSED("w_c = 0x1p1024\n", FT_ERR_RANGE, 1, 7, "too large");
    REFUSED("w_c = 1.7976931348623159e308\n", FT_ERR_RANGE, 1, 7, "too large");
    REFUSED("w_c = 1e-400\n", FT_ERR_RANGE, 1, 7, "underflows");
    REFUSED("q = 0x1p-1075\n", FT_ERR_RANGE, 1, 5, "underflows"); /* ties to even: 0 */
    REFUSED("w_c = -0\n", FT_ERR_RANGE, 1, 7, "negative");
    REFUSED("w_c = -1\n", FT_ERR_RANGE, 1, 7, "negative");
    REFUSED("w_c = -inf\n", FT_ERR_RANGE, 1, 7, "negative");
    REFUSED("q = -0.0\n", FT_ERR_RANGE, 1, 5, "negative");
    REFUSED("w_c = +1\n", FT_ERR_SYNTAX, 1, 7, "sign");
    REFUSED("w_c = nan\n", FT_ERR_RANGE, 1, 7, "not a number");
    REFUSED("w_c = NaN\n", FT_ERR_RANGE, 1, 7, "not a number");
    REFUSED("p_up = nan\n", FT_ERR_RANGE, 1, 8, "not a number");
    REFUSED("p_up = inf\n", FT_ERR_RANGE, 1, 8, "only w_c may be infinite");
    REFUSED("q = inf\n", FT_ERR_RANGE, 1, 5, "only w_c may be infinite");
    REFUSED("p_up = 1.5\n", FT_ERR_RANGE, 1, 8, "out of range");
    REFUSED("p_up = 0x1.0000000000001p0\n", FT_ERR_RANGE, 1, 8, "out of range");
    REFUSED("q = 2\n", FT_ERR_RANGE, 1, 5, "out of range");
    REFUSED("width = 4\nheight = 4\n\n  q   =   2 # two\n", FT_ERR_RANGE, 4, 11, "q = 2");
}
END_TEST

START_TEST(formats1_refuse_seed_zero_with_gsl_note)
{
    REFUSED("seed = 0\n", FT_ERR_RANGE, 1, 8, "4357");
    REFUSED("seed = 000\n", FT_ERR_RANGE, 1, 8,
            "seed = 000: out of range, must be an integer in [1, 4294967295] (GSL would silently "
            "replace 0 by 4357)");
    REFUSED("width = 5\n\nseed = 0\n", FT_ERR_RANGE, 3, 8, "seed = 0: out of range");
    REFUSED("seed = -0\n", FT_ERR_RANGE, 1, 8, "negative");
}
END_TEST

START_TEST(formats1_refuse_box_above_site_cap)
{
    /* Each value is in its own range; the product exceeds 2^24 sites (MODEL
     * R1): refused as a whole box, FT_ERR_SIZE, naming the file. */
    SCENE(sc);
    ft_diag diag;
    const char *t = "width = 1048576\nheight = 1048576\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), NULL, &diag), FT_ERR_SIZE);
    ck_assert_int_eq(diag.code, FT_ERR_SIZE);
    ck_assert_str_eq(diag.file, "t.scene");
    ck_assert_ptr_nonnull(strstr(diag.text, "16777216"));
    /* at the value of the key set last (its line completes the box) */
    ck_assert_uint_eq(diag.line, 2);
    ck_assert_uint_eq(diag.column, 10);
    ck_assert_ptr_nonnull(strstr(diag.text, "the box has 1099511103488 sites"));
    /* just above the cap: 9 * 1048576 + 8 * 1048575 sites */
    t = "width = 1048576\nheight = 17\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), NULL, &diag), FT_ERR_SIZE);
    /* width alone (H = 40 by default) is too large as well */
    t = "width = 1048576\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), NULL, &diag), FT_ERR_SIZE);
    ck_assert_uint_eq(diag.line, 1);
    ck_assert_uint_eq(diag.column, 9);
    /* height set before width: the width line completes the box */
    t = "height = 17\n\n  width   =   1048576 # too wide for 17 rows\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), NULL, &diag), FT_ERR_SIZE);
    ck_assert_uint_eq(diag.line, 3);
    ck_assert_uint_eq(diag.column, 15);
    /* 4096 x 4096 = 2048 * 8191 = 16775168 sites fits, 4096 x 4097 does not */
    t = "width = 4096\nheight = 4096\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), NULL, &diag), FT_OK);
    t = "width = 4096\nheight = 4097\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), NULL, &diag), FT_ERR_SIZE);
}
END_TEST

START_TEST(formats1_refuse_words)
{
    REFUSED("schedule = foo\n", FT_ERR_SYNTAX, 1, 12, "expected tap or move");
    REFUSED("schedule = Tap\n", FT_ERR_SYNTAX, 1, 12, "expected tap or move");
    REFUSED("rain_stop = first\n", FT_ERR_SYNTAX, 1, 13, "expected full or first_reject");
    REFUSED("rain_stop = Full\n", FT_ERR_SYNTAX, 1, 13, "expected full or first_reject");
    REFUSED("init = foo\n", FT_ERR_SYNTAX, 1, 8, "expected rain, ground or map:PATH");
    REFUSED("init = map\n", FT_ERR_SYNTAX, 1, 8, "expected rain, ground or map:PATH");
    REFUSED("init = map:\n", FT_ERR_SYNTAX, 1, 12, "missing path");
    REFUSED("init = map:   # no path\n", FT_ERR_SYNTAX, 1, 12, "missing path");
    REFUSED("record = rho,foo\n", FT_ERR_SYNTAX, 1, 14, "comma-separated list");
    REFUSED("record = rho,mu,rho\n", FT_ERR_SYNTAX, 1, 17, "rho listed twice");
    REFUSED("record = N, N\n", FT_ERR_SYNTAX, 1, 13, "N listed twice");
    REFUSED("record = rho,,mu\n", FT_ERR_SYNTAX, 1, 14, "comma-separated list");
    REFUSED("record = rho,\n", FT_ERR_SYNTAX, 1, 14, "comma-separated list");
    REFUSED("record = ,rho\n", FT_ERR_SYNTAX, 1, 10, "comma-separated list");
    REFUSED("record = rho mu\n", FT_ERR_SYNTAX, 1, 14, "expected ','");
    REFUSED("record = none,rho\n", FT_ERR_SYNTAX, 1, 10, "comma-separated list");
    REFUSED("record = RHO\n", FT_ERR_SYNTAX, 1, 10, "comma-separated list");
}
END_TEST

/* ------------------------------------------- FORMATS 0: text conventions */

START_TEST(formats0_refuse_bytes)
{
    REFUSED("\xef\xbb\xbfwidth = 5\n", FT_ERR_SYNTAX, 1, 1, "byte-order mark");
    REFUSED("width = 5\r\nheight = 5\r\n", FT_ERR_SYNTAX, 1, 10, "carriage return");
    REFUSED("width = 5\nheight = 5\r", FT_ERR_SYNTAX, 2, 11, "carriage return");
    REFUSED("width =\t5\n", FT_ERR_SYNTAX, 1, 8, "tab");
    REFUSED("# tab\tin a comment\n", FT_ERR_SYNTAX, 1, 6, "tab");
    refused_len("width = 5\nheight = 5\0\n", 22, FT_ERR_SYNTAX, 2, 11, "byte 0x00", __LINE__);
    refused_len("\0", 1, FT_ERR_SYNTAX, 1, 1, "byte 0x00", __LINE__);
    REFUSED("# caf\x80\n", FT_ERR_SYNTAX, 1, 6, "byte 0x80");
    REFUSED("w_c = 1\x7f\n", FT_ERR_SYNTAX, 1, 8, "byte 0x7f");
    REFUSED("\n\n\x1b[0m\n", FT_ERR_SYNTAX, 3, 1, "byte 0x1b");
    REFUSED("width = 5\n\xef\xbb\xbf\n", FT_ERR_SYNTAX, 2, 1, "byte 0xef"); /* not at the start */
}
END_TEST

/* Builds line 1 "width = 5", then a line of n bytes ("#" then spaces then
 * "x"), then "taps = 3" without LF. */
static char *long_line_text(size_t n, size_t *len)
{
    const char *head = "width = 5\n", *tail = "\ntaps = 3";
    size_t hl = strlen(head), tl = strlen(tail);
    char *t = malloc(hl + n + tl + 1);
    ck_assert_ptr_nonnull(t);
    memcpy(t, head, hl);
    memset(t + hl, ' ', n);
    t[hl] = '#';
    t[hl + n - 1] = 'x';
    memcpy(t + hl + n, tail, tl + 1);
    *len = hl + n + tl;
    return t;
}

START_TEST(formats1_line_length_limit)
{
    size_t len;
    char *t = long_line_text(8192, &len); /* exactly the limit: accepted */
    SCENE(sc);
    ft_diag diag;
    ck_assert_int_eq(parse_base(&sc, t, len, NULL, &diag), FT_OK);
    ck_assert_uint_eq(sc.params.taps, 3);
    free(t);
    t = long_line_text(8193, &len);
    refused_len(t, len, FT_ERR_SYNTAX, 2, 8193, "longer than 8192", __LINE__);
    free(t);
    t = long_line_text((size_t)3 << 19, &len); /* a 1.5 MiB line */
    refused_len(t, len, FT_ERR_SYNTAX, 2, 8193, "longer than 8192", __LINE__);
    free(t);

    /* a key line of exactly 8192 bytes: "taps = 000...0042" */
    char *v = malloc(8193);
    ck_assert_ptr_nonnull(v);
    memset(v, '0', 8192);
    memcpy(v, "taps = ", 7);
    memcpy(v + 8190, "42", 2);
    ck_assert_int_eq(parse_base(&sc, v, 8192, NULL, &diag), FT_OK);
    ck_assert_uint_eq(sc.params.taps, 42);
    /* the same line one byte longer, without LF */
    v = realloc(v, 8194);
    ck_assert_ptr_nonnull(v);
    memset(v + 7, '0', 8185);
    memcpy(v + 8191, "42", 2);
    refused_len(v, 8193, FT_ERR_SYNTAX, 1, 8193, "longer than 8192", __LINE__);
    free(v);
}
END_TEST

START_TEST(formats1_file_size_limit)
{
    /* "a scene file at most 16 MiB": 16 MiB of 1 KiB comment lines is
     * accepted, one byte more is refused before anything is read. */
    size_t max = FT_SCENE_MAX_BYTES;
    ck_assert_uint_eq(max, (size_t)16 << 20);
    char *t = malloc(max + 1);
    ck_assert_ptr_nonnull(t);
    memset(t, ' ', max + 1);
    for (size_t i = 0; i < max; i += 1024) {
        t[i] = '#';
        t[i + 1023] = '\n';
    }
    memcpy(t, "taps = 9   ", 11); /* first line: a key, then spaces */
    SCENE(sc);
    ft_diag diag;
    ck_assert_int_eq(parse_base(&sc, t, max, NULL, &diag), FT_OK);
    ck_assert_uint_eq(sc.params.taps, 9);
    t[max] = '\n';
    ck_assert_int_eq(parse_base(&sc, t, max + 1, NULL, &diag), FT_ERR_SIZE);
    ck_assert_int_eq(diag.code, FT_ERR_SIZE);
    ck_assert_str_eq(diag.file, "t.scene");
    ck_assert_ptr_nonnull(strstr(diag.text, "larger than"));
    free(t);
}
END_TEST

/* ------------------------------------------------- FORMATS 1: --set */

START_TEST(formats1_set_valid)
{
    SCENE(sc);
    ft_diag diag;
    ts_scene_reset(&sc);
    ck_assert_int_eq(set(&sc, "width=7", &diag), FT_OK);
    ck_assert_int_eq(sc.params.width, 7);
    ck_assert_uint_eq(given, FT_KEY_WIDTH);
    ck_assert_int_eq(set(&sc, "w_c=inf", &diag), FT_OK);
    ck_assert(isinf(sc.params.w_c));
    ck_assert_int_eq(set(&sc, "q=0x1p-2", &diag), FT_OK);
    ck_assert(same_bits(sc.params.q, 0.25));
    ck_assert_int_eq(set(&sc, "record=rho, mu", &diag), FT_OK);
    ck_assert_uint_eq(sc.params.record, FT_REC_RHO | FT_REC_MU);
    ck_assert_int_eq(set(&sc, "max_grains=none", &diag), FT_OK);
    ck_assert_int_eq(set(&sc, "schedule=move", &diag), FT_OK);
    ck_assert_int_eq(sc.params.schedule, FT_SCHEDULE_MOVE);
    /* map paths of --set stay relative to the working directory */
    ck_assert_int_eq(set(&sc, "init=map:rel/x.map", &diag), FT_OK);
    ck_assert_int_eq(sc.params.init, FT_INIT_MAP);
    ck_assert_str_eq(MAP_OF(sc), "rel/x.map");
    ck_assert_int_eq(set(&sc, "init=rain", &diag), FT_OK);
    ck_assert_int_eq(sc.params.init, FT_INIT_RAIN);
    ck_assert_uint_eq(given, FT_KEY_WIDTH | FT_KEY_W_C | FT_KEY_Q | FT_KEY_RECORD |
                                 FT_KEY_MAX_GRAINS | FT_KEY_SCHEDULE | FT_KEY_INIT);
}
END_TEST

START_TEST(formats1_set_later_wins_and_overrides_file)
{
    SCENE(sc);
    ft_diag diag;
    const char *t = "taps = 5\nseed = 3\n";
    ck_assert_int_eq(parse_base(&sc, t, strlen(t), NULL, &diag), FT_OK);
    ck_assert_int_eq(set(&sc, "taps=6", &diag), FT_OK); /* no duplicate error */
    ck_assert_int_eq(set(&sc, "taps=7", &diag), FT_OK);
    ck_assert_uint_eq(sc.params.taps, 7);
    ck_assert_uint_eq(sc.params.seed, 3);
}
END_TEST

START_TEST(formats1_set_refusals)
{
    SCENE(sc);
    ft_diag diag;
    char buf[1200];
    ts_scene_reset(&sc);
    ck_assert_int_eq(set(&sc, "foo=1", &diag), FT_ERR_KEY);
    ck_assert_ptr_nonnull(strstr(diag.text, "unknown key 'foo'"));
    ck_assert_str_eq(diag.file, "--set foo=1");
    ck_assert_int_eq(set(&sc, "width", &diag), FT_ERR_SYNTAX);
    ck_assert_ptr_nonnull(strstr(diag.text, "KEY=VALUE"));
    ck_assert_int_eq(set(&sc, "=5", &diag), FT_ERR_SYNTAX);
    ck_assert_int_eq(set(&sc, "", &diag), FT_ERR_SYNTAX);
    ck_assert_int_eq(set(&sc, "width=", &diag), FT_ERR_SYNTAX);
    ck_assert_ptr_nonnull(strstr(diag.text, "no value"));
    ck_assert_int_eq(set(&sc, "seed=0", &diag), FT_ERR_RANGE);
    ck_assert_ptr_nonnull(strstr(diag.text, "4357"));
    ft_diag_format(&diag, buf, sizeof buf);
    ck_assert_str_eq(buf, "--set seed=0: error: seed = 0: out of range, must be an integer in [1, "
                          "4294967295] (GSL would silently replace 0 by 4357)");
    ck_assert_int_eq(set(&sc, "w_c=12x", &diag), FT_ERR_SYNTAX);
    ck_assert_int_eq(set(&sc, "p_up=inf", &diag), FT_ERR_RANGE);
    ck_assert_int_eq(set(&sc, "width=5\t", &diag), FT_ERR_SYNTAX);
    ck_assert_int_eq(set(&sc, "record=rho,rho", &diag), FT_ERR_SYNTAX);
    ck_assert_int_eq(set(&sc, "init=map:", &diag), FT_ERR_SYNTAX);
    /* KEY=VALUE is one word: no spaces around the key or the value */
    static const char *const spaced[] = {"w_c= 4", "w_c =4", " w_c=4", "w_c=4 ", "record= rho"};
    for (size_t k = 0; k < sizeof spaced / sizeof spaced[0]; k++) {
        ck_assert_int_eq(set(&sc, spaced[k], &diag), FT_ERR_SYNTAX);
        ck_assert_ptr_nonnull(strstr(diag.text, "spaces around the key or the value"));
    }
    ck_assert_int_eq(set(&sc, "record=rho, mu", &diag), FT_OK); /* inside: fine */
    ck_assert_uint_eq(sc.params.record, FT_REC_RHO | FT_REC_MU);
    sc.params.record = FT_REC_ALL;
    given = 0;
    /* nothing refused changed the scene */
    SCENE(def);
    ts_scene_reset(&def);
    ck_assert(ft_scene_equal(&sc, &def));
    ck_assert_uint_eq(given, 0);
}
END_TEST

/* ------------------------------------------------ validate and equal */

START_TEST(formats1_validate_combined)
{
    SCENE(sc);
    ft_diag diag;
    ts_scene_reset(&sc);
    sc.params.width = 1;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_RANGE);
    ts_scene_reset(&sc);
    sc.params.height = 0;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_RANGE);
    ts_scene_reset(&sc);
    sc.params.width = 1048576;
    sc.params.height = 1048576;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_SIZE);
    ts_scene_reset(&sc);
    sc.params.seed = 0;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_RANGE);
    ts_scene_reset(&sc);
    sc.params.p_up = NAN;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_RANGE);
    ts_scene_reset(&sc);
    sc.params.q = 1.5;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_RANGE);
    ts_scene_reset(&sc);
    sc.params.w_c = -1;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_RANGE);
    ts_scene_reset(&sc);
    sc.params.taps = FT_MAX_TAPS + 1;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_RANGE);
    ts_scene_reset(&sc);
    sc.params.record = FT_REC_KNOWN + 1;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_RANGE);
    ts_scene_reset(&sc);
    sc.params.max_grains = FT_MAX_SITES + 1ull;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_ERR_RANGE);
    ts_scene_reset(&sc);
    sc.params.w_c = INFINITY;
    sc.params.max_grains = FT_MAX_SITES;
    ck_assert_int_eq(ft_scene_check(&sc, &diag), FT_OK);
}
END_TEST

START_TEST(formats1_equal_sees_every_key)
{
    /* ft_scene_equal must notice a change in any key, or the round-trip test
     * below could not fail; it ignores init_map unless init = map. */
    SCENE(a);
    SCENE(b);
    ts_scene_reset(&a);
    for (int k = 0; k < 15; k++) {
        ck_assert_int_eq(ft_scene_copy(&b, &a), FT_OK);
        switch (k) {
        case 0: b.params.width++; break;
        case 1: b.params.height++; break;
        case 2: b.params.w_c = nextafter(b.params.w_c, 100); break;
        case 3: b.params.p_up = nextafter(b.params.p_up, 1); break;
        case 4: b.params.q = nextafter(b.params.q, 0); break;
        case 5: b.params.seed++; break;
        case 6: b.params.taps++; break;
        case 7: b.params.init = FT_INIT_GROUND; break;
        case 8: b.params.max_grains = 5; break;
        case 9: b.params.schedule = FT_SCHEDULE_MOVE; break;
        case 10: b.params.record = FT_REC_RHO; break;
        case 11: /* same double value, other bits: +0 and -0 */
            a.params.w_c = 0.0;
            b.params.w_c = -0.0;
            break;
        case 12:
            ck_assert_int_eq(ft_scene_set_map(&a, "a.map"), FT_OK);
            ck_assert_int_eq(ft_scene_set_map(&b, "b.map"), FT_OK);
            break;
        case 13: b.params.engine = FT_ENGINE_FAST; break;
        case 14: b.params.rain_stop = FT_RAIN_FIRST_REJECT; break;
        }
        ck_assert_msg(!ft_scene_equal(&a, &b), "change %d not seen", k);
        ts_scene_reset(&a);
    }
    ck_assert_int_eq(ft_scene_copy(&b, &a), FT_OK);
    b.init_map = malloc(8); /* a path, but init = rain */
    ck_assert_ptr_nonnull(b.init_map);
    strcpy(b.init_map, "ignored");
    ck_assert(ft_scene_equal(&a, &b));
    ck_assert(ft_scene_equal(&b, &a));
}
END_TEST

/* ------------------------------------------- FORMATS 1: write and read */

static char *scene_text(const ft_scene *sc)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(ft_scene_write(sc, f), FT_OK);
    ck_assert_int_eq(fclose(f), 0);
    return buf;
}

START_TEST(formats1_write_default_scene_text)
{
    SCENE(sc);
    ts_scene_reset(&sc);
    char *t = scene_text(&sc);
    ck_assert_str_eq(t, "width = 40\n"
                        "height = 40\n"
                        "w_c = 12\n"
                        "p_up = 0.5\n"
                        "q = 0.5\n"
                        "seed = 1\n"
                        "taps = 1000\n"
                        "init = rain\n"
                        "max_grains = none\n"
                        "schedule = tap\n"
                        "record = rho,mu,R,phi,N\n");
    free(t);
    sc.params.w_c = INFINITY;
    sc.params.q = 0.1;
    sc.params.record = 0;
    ck_assert_int_eq(ft_scene_set_map(&sc, "/x/y.map"), FT_OK);
    sc.params.max_grains = 0;
    sc.params.schedule = FT_SCHEDULE_MOVE;
    t = scene_text(&sc);
    ck_assert_ptr_nonnull(strstr(t, "\nw_c = inf\n"));
    ck_assert_ptr_nonnull(strstr(t, "\nq = 0.10000000000000001\n")); /* %.17g */
    ck_assert_ptr_nonnull(strstr(t, "\ninit = map:/x/y.map\n"));
    ck_assert_ptr_nonnull(strstr(t, "\nmax_grains = 0\n"));
    ck_assert_ptr_nonnull(strstr(t, "\nschedule = move\n"));
    ck_assert_ptr_nonnull(strstr(t, "\nrecord = none\n"));
    free(t);
    sc.params.record = FT_REC_N | FT_REC_MU; /* always in the order of FORMATS 3 */
    t = scene_text(&sc);
    ck_assert_ptr_nonnull(strstr(t, "\nrecord = mu,N\n"));
    free(t);
    sc.params.record = FT_REC_KNOWN; /* mu_pile last, as its trace column */
    t = scene_text(&sc);
    ck_assert_ptr_nonnull(strstr(t, "\nrecord = rho,mu,R,phi,N,mu_pile\n"));
    free(t);
    sc.params.record = FT_REC_N | FT_REC_MU;
    /* rain_stop: written only when not full, after engine and precision */
    sc.params.rain_stop = FT_RAIN_FIRST_REJECT;
    sc.params.engine = FT_ENGINE_FAST;
    t = scene_text(&sc);
    ck_assert_ptr_nonnull(strstr(t, "\nrecord = mu,N\nengine = fast\nrain_stop = first_reject\n"));
    free(t);
}
END_TEST

START_TEST(formats1_write_reports_io_error)
{
    FILE *f = fopen("/dev/full", "w");
    if (f == NULL)
        return; /* no /dev/full on this system: nothing to check */
    setvbuf(f, NULL, _IONBF, 0);
    SCENE(sc);
    ts_scene_reset(&sc);
    ck_assert_int_eq(ft_scene_write(&sc, f), FT_ERR_IO);
    fclose(f);
}
END_TEST

/* A positive finite double from raw bits, at most hi. */
static double random_double(ts_rand *r, double hi)
{
    for (;;) {
        uint64_t bits = ts_next(r) & 0x7fffffffffffffffull;
        if (ts_below(r, 2))
            bits &= 0x3fffffffffffffffull; /* often below 2 */
        double d;
        memcpy(&d, &bits, sizeof d);
        if (isfinite(d) && d <= hi)
            return d;
    }
}

static double pick_real(ts_rand *r, bool unit, bool allow_inf)
{
    static const double special[] = {0.0,  0x1p-1074, 0x1.fffffffffffffp-1, 1.0,   0.5,
                                     0.1,  DBL_MIN,   0x1p-1022 / 3,        1e300, DBL_MAX,
                                     12.0, 1e-300};
    uint64_t k = ts_below(r, 5);
    if (k == 0 && allow_inf)
        return INFINITY;
    if (k <= 1) {
        for (;;) {
            double d = special[ts_below(r, sizeof special / sizeof special[0])];
            if (!unit || d <= 1.0)
                return d;
        }
    }
    if (k == 2)
        return unit ? ts_unit(r) : ts_unit(r) * 1000.0;
    return random_double(r, unit ? 1.0 : DBL_MAX);
}

static void random_scene(ts_rand *r, ft_scene *sc)
{
    ts_scene_reset(sc);
    uint64_t k = ts_below(r, 3);
    sc->params.width = (int32_t)(k == 0   ? 2 + ts_below(r, 100)
                                 : k == 1 ? 2 + ts_below(r, FT_MAX_WIDTH - 1)
                                          : (ts_below(r, 2) ? 2 : FT_MAX_WIDTH));
    int64_t hmax = 2 * (int64_t)FT_MAX_SITES / (2 * sc->params.width - 1) + 1;
    if (hmax > FT_MAX_HEIGHT)
        hmax = FT_MAX_HEIGHT;
    int32_t h = (int32_t)(1 + ts_below(r, (uint64_t)hmax));
    while (ft_config_check_box(sc->params.width, h, NULL) != FT_OK)
        h--;
    sc->params.height = h;
    sc->params.w_c = pick_real(r, false, true);
    sc->params.p_up = pick_real(r, true, false);
    sc->params.q = pick_real(r, true, false);
    k = ts_below(r, 4);
    sc->params.seed = k == 0 ? 1u : k == 1 ? UINT32_MAX : (uint32_t)(1 + ts_below(r, UINT32_MAX));
    k = ts_below(r, 4);
    sc->params.taps = k == 0 ? 0 : k == 1 ? FT_MAX_TAPS : ts_below(r, FT_MAX_TAPS + 1);
    sc->params.init = (ft_init)ts_below(r, 3);
    if (sc->params.init == FT_INIT_MAP) {
        /* Any path at all (FORMATS 0, "Quoted paths"): the characters the
         * line syntax gives a meaning (" #", a trailing space, quotes,
         * backslashes, '='), and half the time any byte but NUL; the
         * writer quotes what needs it, and the text reads back. */
        static const char chars[] = "abcXYZ019_-./#= \"\\:x";
        char path[96];
        size_t n = 1 + (size_t)ts_below(r, 80);
        bool any_byte = ts_below(r, 2) == 0;
        for (size_t i = 0; i < n; i++)
            path[i] = any_byte && ts_below(r, 4) == 0 ? (char)(1 + ts_below(r, 255))
                                                      : chars[ts_below(r, sizeof chars - 1)];
        path[n] = '\0';
        ck_assert_int_eq(ft_scene_set_map(sc, path), FT_OK);
    }
    k = ts_below(r, 4);
    sc->params.max_grains = k == 0   ? FT_NO_CAP
                            : k == 1 ? FT_MAX_SITES
                                     : ts_below(r, FT_MAX_SITES + 1);
    sc->params.schedule = ts_below(r, 2) ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
    sc->params.record = (unsigned)ts_below(r, FT_REC_KNOWN + 1);
    sc->params.engine = ts_below(r, 2) ? FT_ENGINE_FAST : FT_ENGINE_REF;
    sc->params.rain_stop = (ft_rain_stop)ts_below(r, FT_RAIN_STOP_COUNT);
}

START_TEST(formats1_write_then_parse_is_identity)
{
    static const uint64_t seeds[] = {1, 2, 3, 20261212, 0xdeadbeef};
    for (size_t s = 0; s < sizeof seeds / sizeof seeds[0]; s++) {
        ts_rand r = {seeds[s]};
        for (int i = 0; i < 400; i++) {
            SCENE(sc);
            SCENE(back);
            random_scene(&r, &sc);
            char *t = scene_text(&sc);
            /* every key spelled out: 11 lines, and engine and rain_stop
             * only when they are not their defaults (FORMATS 1) */
            size_t lines = 0;
            for (const char *c = t; *c; c++)
                lines += *c == '\n';
            ck_assert_msg(lines == 11u + (sc.params.engine == FT_ENGINE_FAST) +
                                       (sc.params.rain_stop != FT_RAIN_FULL),
                          "seed %llu case %d: %zu lines", (unsigned long long)seeds[s], i, lines);
            ft_diag diag;
            ts_scene_reset(&back);
            ft_error err = ft_scene_parse(&back, t, strlen(t), "w.scene", NULL, NULL, &diag);
            char buf[1200];
            ft_diag_format(&diag, buf, sizeof buf);
            ck_assert_msg(err == FT_OK, "seed %llu case %d: refused: %s\n%s",
                          (unsigned long long)seeds[s], i, buf, t);
            ck_assert_msg(ft_scene_equal(&sc, &back), "seed %llu case %d: differs\n%s",
                          (unsigned long long)seeds[s], i, t);
            free(t);
        }
    }
}
END_TEST

START_TEST(formats1_write_then_parse_extremes)
{
    static const double reals[] = {0.0,       0x1p-1074, 0x1.fffffffffffffp-1,
                                   1e300,     DBL_MAX,   0x1.0000000000001p0,
                                   1.0 / 3.0, INFINITY};
    for (size_t k = 0; k < sizeof reals / sizeof reals[0]; k++) {
        SCENE(sc);
        SCENE(back);
        ts_scene_reset(&sc);
        sc.params.w_c = reals[k];
        if (reals[k] <= 1.0) {
            sc.params.p_up = reals[k];
            sc.params.q = reals[k];
        }
        char *t = scene_text(&sc);
        ft_diag diag;
        ts_scene_reset(&back);
        ck_assert_msg(ft_scene_parse(&back, t, strlen(t), "x", NULL, NULL, &diag) == FT_OK,
                      "%a: %s", reals[k], diag.text);
        ck_assert_msg(ft_scene_equal(&sc, &back), "%a read back as %a", reals[k], back.params.w_c);
        free(t);
    }
}
END_TEST

/* ------------------------------------------ FORMATS 0: the diagnostic */

START_TEST(formats0_diag_format)
{
    ft_diag d;
    char buf[1200];
    ft_diag_clear(&d);
    d.code = FT_ERR_RANGE;
    strcpy(d.file, "run.scene");
    d.line = 4;
    d.column = 7;
    strcpy(d.text, "seed = 0: out of range");
    ft_diag_format(&d, buf, sizeof buf);
    ck_assert_str_eq(buf, "run.scene:4:7: error: seed = 0: out of range");
    d.column = 0;
    ft_diag_format(&d, buf, sizeof buf);
    ck_assert_str_eq(buf, "run.scene:4: error: seed = 0: out of range");
    d.line = 0;
    ft_diag_format(&d, buf, sizeof buf);
    ck_assert_str_eq(buf, "run.scene: error: seed = 0: out of range");
    d.file[0] = '\0';
    ft_diag_format(&d, buf, sizeof buf);
    ck_assert_str_eq(buf, "error: seed = 0: out of range");
    d.text[0] = '\0'; /* no detail: the code's sentence */
    ft_diag_format(&d, buf, sizeof buf);
    ck_assert_str_eq(buf, "error: value out of range");
    /* truncation keeps the buffer NUL-terminated */
    strcpy(d.file, "run.scene");
    d.line = 4;
    d.column = 7;
    strcpy(d.text, "seed = 0: out of range");
    char small[12];
    memset(small, 'Z', sizeof small);
    ft_diag_format(&d, small, sizeof small);
    ck_assert_str_eq(small, "run.scene:4");
    char one = 'Z';
    ft_diag_format(&d, &one, 1);
    ck_assert_int_eq(one, '\0');
    char untouched = 'Z';
    ft_diag_format(&d, &untouched, 0);
    ck_assert_int_eq(untouched, 'Z');
}
END_TEST

START_TEST(formats0_parse_diag_format)
{
    /* the message of the spec's example, produced by the parser */
    SCENE(sc);
    ft_diag diag;
    const char *t = "width = 20\nheight = 20\nw_c = 8\nseed = 0\n";
    ts_scene_reset(&sc);
    ck_assert_int_eq(ft_scene_parse(&sc, t, strlen(t), "run.scene", NULL, NULL, &diag),
                     FT_ERR_RANGE);
    char buf[1200];
    ft_diag_format(&diag, buf, sizeof buf);
    ck_assert_str_eq(buf, "run.scene:4:8: error: seed = 0: out of range, must be an integer in [1, "
                          "4294967295] (GSL would silently replace 0 by 4357)");
    ck_assert(diag.code != FT_ERR_NOMEM && diag.code != FT_ERR_IO); /* input: exit 2 */
    /* a clean parse clears an old diagnostic */
    t = "width = 20\n";
    ck_assert_int_eq(ft_scene_parse(&sc, t, strlen(t), "run.scene", NULL, NULL, &diag), FT_OK);
    ck_assert_int_eq(diag.code, FT_OK);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("scene (FORMATS 0, 1)");
    TCase *tc = tcase_create("FORMATS 1");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, formats1_default_values);
    tcase_add_test(tc, formats1_empty_text_keeps_defaults);
    tcase_add_test(tc, formats1_every_key_valid);
    tcase_add_test(tc, formats1_given_bits_only_for_given_keys);
    tcase_add_test(tc, formats1_reals_decimal_and_hex);
    tcase_add_test(tc, formats1_w_c_inf);
    tcase_add_test(tc, formats1_integers_and_ranges_accepted);
    tcase_add_test(tc, formats1_record_lists);
    tcase_add_test(tc, formats1_schedule_values);
    tcase_add_test(tc, R8_rain_stop_key_values);
    tcase_add_test(tc, formats1_init_values_and_base_dir);
    tcase_add_test(tc, formats1_map_path_length_limit);
    tcase_add_test(tc, formats1_comments_blank_lines_spaces);
    tcase_add_test(tc, formats1_example_of_the_spec);
    tcase_add_test(tc, formats0_missing_final_newline);
    tcase_add_test(tc, formats1_refuse_line_structure);
    tcase_add_test(tc, formats1_refuse_numbers);
    tcase_add_test(tc, formats1_refuse_seed_zero_with_gsl_note);
    tcase_add_test(tc, formats1_refuse_box_above_site_cap);
    tcase_add_test(tc, formats1_refuse_words);
    tcase_add_test(tc, formats0_refuse_bytes);
    tcase_add_test(tc, formats1_line_length_limit);
    tcase_add_test(tc, formats1_file_size_limit);
    tcase_add_test(tc, formats1_set_valid);
    tcase_add_test(tc, formats1_set_later_wins_and_overrides_file);
    tcase_add_test(tc, formats1_set_refusals);
    tcase_add_test(tc, formats1_validate_combined);
    tcase_add_test(tc, formats1_equal_sees_every_key);
    tcase_add_test(tc, formats1_write_default_scene_text);
    tcase_add_test(tc, formats1_write_reports_io_error);
    tcase_add_test(tc, formats1_write_then_parse_is_identity);
    tcase_add_test(tc, formats1_write_then_parse_extremes);
    tcase_add_test(tc, formats0_diag_format);
    tcase_add_test(tc, formats0_parse_diag_format);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
