/* test_number.c - the locale-free formatter and parser (common.h; issue 22,
 * bug 5): doubles of random bit patterns (fixed seed) and the edge cases,
 * formatted by ft_snprintf under de_DE.UTF-8 and fr_FR.UTF-8, against
 * snprintf in the C locale (uselocale); ft_number_strtod against strtod in
 * the C locale on their texts, on long digit strings and on exact
 * midpoints; the round trips.  A locale that is not installed fails:
 * .ci/install-deps generates both. */
#include "frictris/common.h"

#include <check.h>
#include <float.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define SEED UINT64_C(0x9e3779b97f4a7c15)

static uint64_t next(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* The i-th double of the stream: raw bits, values near 1, edge cases. */
static double value(uint64_t *s, size_t i)
{
    static const double edge[] = {0.0,
                                  -0.0,
                                  1.0,
                                  0.1,
                                  0.5,
                                  2.5,
                                  1e23,
                                  9.5e-5,
                                  1e-5,
                                  123456.0,
                                  1e16,
                                  1e17,
                                  DBL_MAX,
                                  DBL_MIN,
                                  DBL_TRUE_MIN,
                                  2.2250738585072009e-308,
                                  0.84210526315789469,
                                  INFINITY,
                                  -INFINITY,
                                  9.9999999999999999e22,
                                  5e-324,
                                  0.125};
    if (i < sizeof edge / sizeof edge[0])
        return edge[i];
    uint64_t b = next(s);
    if (i % 3 == 1) /* an exponent near 0, where the traces' values are */
        b = (b & UINT64_C(0x800fffffffffffff)) | (UINT64_C(1013) + b % 20) << 52;
    double v;
    memcpy(&v, &b, sizeof v);
    return v;
}

static locale_t c_locale;

static void enter(const char *name)
{
    ck_assert_msg(setlocale(LC_ALL, name) != NULL,
                  "the locale %s is not installed: run .ci/install-deps", name);
    char probe[8];
    snprintf(probe, sizeof probe, "%.1f", 2.5);
    ck_assert_msg(strcmp(probe, "2,5") == 0, "%s writes %s", name, probe);
    if (c_locale == (locale_t)0)
        c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    ck_assert(c_locale != (locale_t)0);
}

static const char *const formats[] = {"%.17g",  "%a",      "%g",    "%.6g", "%.2g", "%.3g", "%.4g",
                                      "%e",     "%.0e",    "%.20g", "%A",   "%G",   "%+g",  "% .5e",
                                      "%12.4g", "%-9.3g|", "%#g",   "%f",   "%.1f", "%.0f", "%.3f",
                                      "%#.0f",  "%.20f",   "%F",    "%.*g"};

static void format_under(const char *name)
{
    enter(name);
    uint64_t s = SEED;
    for (size_t i = 0; i < 20000; i++) {
        double v = value(&s, i);
        for (size_t k = 0; k < sizeof formats / sizeof formats[0]; k++) {
            char want[128], got[128];
            int digits = 1 + (int)(i % 17);
            locale_t old = uselocale(c_locale);
            int nw = k + 1 == sizeof formats / sizeof formats[0]
                         ? snprintf(want, sizeof want, formats[k], digits, v)
                         : snprintf(want, sizeof want, formats[k], v);
            uselocale(old);
            int ng = k + 1 == sizeof formats / sizeof formats[0]
                         ? ft_snprintf(got, sizeof got, "%.*g", digits, v)
                         : ft_snprintf(got, sizeof got, formats[k], v);
            ck_assert_msg(nw == ng && strcmp(want, got) == 0,
                          "%s, seed %#llx, value %zu (%a), %s: C writes %s, ft_snprintf %s", name,
                          (unsigned long long)SEED, i, v, formats[k], want, got);
        }
    }
    setlocale(LC_ALL, "C");
}

START_TEST(formats_are_the_c_locales_de) { format_under("de_DE.UTF-8"); }
END_TEST

START_TEST(formats_are_the_c_locales_fr) { format_under("fr_FR.UTF-8"); }
END_TEST

/* ft_number_strtod(text) against strtod in the C locale, and its end. */
static void same_as_strtod(const char *text)
{
    char *e1 = NULL, *e2 = NULL;
    double got = ft_number_strtod(text, &e2);
    locale_t old = uselocale(c_locale);
    double want = strtod(text, &e1);
    uselocale(old);
    ck_assert_msg(memcmp(&got, &want, sizeof got) == 0 && e1 == e2,
                  "'%.60s...' (%zu bytes): strtod %a (read %td), ft_number_strtod %a (read %td)",
                  text, strlen(text), want, e1 - text, got, e2 - text);
}

START_TEST(parse_round_trips_and_agrees_with_strtod)
{
    enter("de_DE.UTF-8");
    uint64_t s = SEED;
    char buf[1200];
    for (size_t i = 0; i < 20000; i++) {
        double v = value(&s, i);
        for (int k = 0; k < 2; k++) {
            ft_snprintf(buf, sizeof buf, k ? "%a" : "%.17g", v);
            double back = ft_number_strtod(buf, NULL);
            ck_assert_msg(memcmp(&back, &v, sizeof v) == 0 || (isnan(v) && isnan(back)),
                          "%s reads back as %a, not %a", buf, back, v);
            same_as_strtod(buf);
            double r = 0;
            size_t stop = 0;
            if (isfinite(v) && !signbit(v))
                ck_assert_msg(ft_number_real(buf, strlen(buf), &r, &stop) == FT_NUMBER_OK &&
                                  memcmp(&r, &v, sizeof v) == 0,
                              "ft_number_real(%s) = %a", buf, r);
        }
        /* 1 to 25 digits, a fraction, an exponent */
        int len = ft_snprintf(buf, sizeof buf, "%llu.%llue%d",
                              (unsigned long long)(next(&s) % 1000000),
                              (unsigned long long)next(&s), (int)(next(&s) % 700) - 350);
        ck_assert_int_gt(len, 0);
        same_as_strtod(buf);
    }
    /* exact midpoints between neighbouring doubles (long double holds
     * them), their neighbours, and digits beyond the 800 the parser keeps */
    for (size_t i = 0; i < 3000; i++) {
        double v = fabs(value(&s, i + 100));
        if (!isfinite(v) || v == 0 || v >= DBL_MAX)
            continue;
        long double mid = ((long double)v + (long double)nextafter(v, INFINITY)) / 2;
        locale_t old = uselocale(c_locale);
        snprintf(buf, sizeof buf, "%.1000Le", mid);
        uselocale(old);
        same_as_strtod(buf);
        char *e = strchr(buf, 'e');
        char tail[16];
        snprintf(tail, sizeof tail, "%s", e);
        snprintf(e, sizeof buf - (size_t)(e - buf), "1%s", tail); /* just above the midpoint */
        same_as_strtod(buf);
    }
    static const char *const odd[] = {
        "  1.5",     "-2.5e-3",   "+0x1.8p+1",
        "0x",        "1e",        "1e+",
        ".5",        "5.",        ".",
        "inf",       "-Infinity", "nan",
        "-nan(123)", "NaN",       "1e999",
        "1e-400",    "0x1p-1075", "0x1p-1074",
        "12x",       "",          "0.000000000000000000000000000000000000001e39"};
    for (size_t k = 0; k < sizeof odd / sizeof odd[0]; k++)
        same_as_strtod(odd[k]);
    setlocale(LC_ALL, "C");
}
END_TEST

START_TEST(refused_conversions)
{
    char buf[32];
    const char *quote = "%'d"; /* not a literal: the compiler refuses the flag */
    ck_assert_int_eq(ft_snprintf(buf, sizeof buf, quote, 1000), -1);
    ck_assert_int_eq(ft_snprintf(buf, sizeof buf, "%f", 1.0), 8);
    ck_assert_str_eq(buf, "1.000000");
    ck_assert_int_eq(ft_snprintf(buf, sizeof buf, "%Lg", 1.0L), -1);
    ck_assert_int_eq(
        ft_snprintf(buf, sizeof buf, "x%s %zu %llx %c%%", "ab", (size_t)7, 0xabcull, 'q'), 12);
    ck_assert_str_eq(buf, "xab 7 abc q%");
    ck_assert_int_eq(ft_snprintf(buf, 4, "%.17g", 0.1), 19); /* truncated, as snprintf */
    ck_assert_str_eq(buf, "0.1");
}
END_TEST

int main(void)
{
    Suite *s = suite_create("number");
    TCase *tc = tcase_create("locale");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, formats_are_the_c_locales_de);
    tcase_add_test(tc, formats_are_the_c_locales_fr);
    tcase_add_test(tc, parse_round_trips_and_agrees_with_strtod);
    tcase_add_test(tc, refused_conversions);
    suite_add_tcase(s, tc);
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
