/* test_verify.c - the conformance checker (frictris verify) on crafted
 * files: every kind of first divergence in traces, maps, loads dumps and
 * draw logs, with its line, place, expected and actual values and rule; and
 * the vector generator's refusals. */
#include "support.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static char dir[64];

static const char *P(const char *name)
{
    static char buf[4][160];
    static int k = 0;
    k = (k + 1) % 4;
    snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
    return buf[k];
}

static void put(const char *name, const char *text)
{
    FILE *f = fopen(P(name), "wb");
    ck_assert_ptr_nonnull(f);
    fputs(text, f);
    fclose(f);
}

static void setup(void)
{
    snprintf(dir, sizeof dir, "/tmp/frictris-verify-test.XXXXXX");
    ck_assert_ptr_nonnull(mkdtemp(dir));
}

static void teardown(void)
{
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
}

/* A file in memory, named name. */
static ft_verify_file F(const char *name, const char *text)
{
    ft_verify_file f = {name, text, strlen(text)};
    return f;
}

typedef ft_error (*verify_fn)(const ft_verify_file *, const ft_verify_file *, ft_verdict *);

/* The verdict of fn on expected and actual, which must be FT_OK. */
static ft_verdict verdict_of(verify_fn fn, const char *ename, const char *expected,
                             const char *aname, const char *actual)
{
    ft_verify_file e = F(ename, expected), a = F(aname, actual);
    ft_verdict v;
    ck_assert_int_eq(fn(&e, &a, &v), FT_OK);
    ck_assert_str_eq(v.file, aname);
    return v;
}

static const char TRACE[] = "t,rho,mu,R,phi,N\n"
                            "0,0.75,0,0.125,0.5,12\n"
                            "1,0.75,0.25,0.125,0.5,12\n"
                            "2,0.8125,0.5,0.0625,0.25,12\n";

/* Compares `actual` text with TRACE and returns the verdict. */
static ft_verdict trace_verdict(const char *actual)
{
    return verdict_of(ft_verify_trace, "e.csv", TRACE, "a.csv", actual);
}

#define ck_has(s, part) ck_assert_msg(strstr((s), (part)) != NULL, "'%s' lacks '%s'", (s), (part))

START_TEST(verify_trace_divergences)
{
    ft_verdict v = trace_verdict(TRACE);
    ck_assert_int_eq(v.pass, 1);
    v = trace_verdict("t,rho,N\n0,0.75,12\n");
    ck_assert(!v.pass && v.line == 1);
    ck_assert_str_eq(v.where, "the header");
    v = trace_verdict("");
    ck_assert_str_eq(v.actual, "(empty file)");
    /* a value at t = 2 */
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.125,0.5,12\n1,0.75,0.25,0.125,0.5,12\n"
                      "2,0.75,0.5,0.0625,0.25,12\n");
    ck_assert(!v.pass && v.line == 4);
    ck_assert_str_eq(v.where, "t = 2, column rho");
    ck_assert_str_eq(v.expected, "0.8125");
    ck_assert_str_eq(v.actual, "0.75");
    ck_has(v.rule, "R11");
    ck_has(v.rule, "R12");
    /* columns at t = 0 name the initial packing */
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.125,0.5,13\n");
    ck_assert_str_eq(v.where, "t = 0, column N");
    ck_has(v.rule, "R8");
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0.5,0.125,0.5,12\n");
    ck_has(v.rule, "mu(0) = 0");
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.25,0.5,12\n");
    ck_has(v.rule, "R10");
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.5,0,0.125,0.5,12\n");
    ck_has(v.rule, "initial packing");
    /* later columns */
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.125,0.5,12\n1,0.75,0.25,0.125,0.5,11\n");
    ck_has(v.rule, "never changes");
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.125,0.5,12\n1,0.75,0.5,0.125,0.5,12\n");
    ck_has(v.rule, "mu by R12");
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.125,0.5,12\n1,0.75,0.25,0.125,0.75,12\n");
    ck_has(v.rule, "R9-R10");
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.125,0.5,12\n7,0.75,0.25,0.125,0.5,12\n");
    ck_assert_str_eq(v.where, "t = 1, column t");
    ck_has(v.rule, "FORMATS section 3");
    /* a missing column, an extra one, a non-number */
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.125,0.5\n");
    ck_assert_str_eq(v.actual, "(missing)");
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.125,0.5,12,9\n");
    ck_has(v.rule, "columns");
    v = trace_verdict("t,rho,mu,R,phi,N\n0,abc,0,0.125,0.5,12\n");
    ck_assert_str_eq(v.where, "t = 0, column rho");
    /* too short, too long */
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.75,0,0.125,0.5,12\n");
    ck_assert_str_eq(v.actual, "(the trace ends here)");
    ck_assert_uint_eq(v.line, 3);
    char longer[512];
    snprintf(longer, sizeof longer, "%s3,0.8125,0.5,0.0625,0.25,12\n", TRACE);
    v = trace_verdict(longer);
    ck_assert_str_eq(v.where, "after t = 2");
    ck_assert_str_eq(v.expected, "(end of the trace)");
    /* the same values, spelt otherwise: a format failure, found after the
     * values are known to agree */
    v = trace_verdict("t,rho,mu,R,phi,N\n0,0.750,0,0.125,0.5,12\n1,0.75,0.25,0.125,0.5,12\n"
                      "2,0.8125,0.5,0.0625,0.25,12\n");
    ck_assert(!v.pass);
    ck_assert_str_eq(v.note, "format only");
    ck_assert_uint_eq(v.line, 2);
    /* no LF at the end */
    char nolf[512];
    snprintf(nolf, sizeof nolf, "%s", TRACE);
    nolf[strlen(nolf) - 1] = '\0';
    v = trace_verdict(nolf);
    ck_assert_str_eq(v.where, "the line endings");
}
END_TEST

/* The texts are bytes with a length: neither needs a NUL at its end, and a
 * NUL inside one is a difference like any other byte. */
START_TEST(verify_texts_are_bytes_with_a_length)
{
    ft_verdict v;
    char copy[sizeof TRACE + 8];
    memcpy(copy, TRACE, sizeof TRACE - 1);
    memcpy(copy + sizeof TRACE - 1, "JUNK", 4); /* past len: never read */
    ft_verify_file e = F("e.csv", TRACE), a = {"a.csv", copy, sizeof TRACE - 1};
    ck_assert_int_eq(ft_verify_trace(&e, &a, &v), FT_OK);
    ck_assert_int_eq(v.pass, 1);
    copy[3] = '\0'; /* "t,r\0o,..." */
    ck_assert_int_eq(ft_verify_trace(&e, &a, &v), FT_OK);
    ck_assert(!v.pass && v.line == 1);
    /* an empty expected file against a trace */
    ft_verify_file none = {"e.csv", "", 0};
    ck_assert_int_eq(ft_verify_trace(&none, &e, &v), FT_OK);
    ck_assert(!v.pass);
    /* ft_verify_map refuses an expected map that does not read */
    ft_diag d;
    ft_verify_file bad = F("e.map", "frictris-map 1\nwidth 2\nheight 1\n/ x\n");
    ft_verify_file good = F("a.map", "frictris-map 1\nwidth 2\nheight 1\n/ \\\n");
    ck_assert_int_eq(ft_verify_map(&bad, &good, "r", &v, &d), FT_ERR_SYNTAX);
    ck_assert_str_eq(d.file, "e.map");
    ck_assert_uint_eq(d.line, 4);
}
END_TEST

static ft_verdict map_verdict(const char *expected, const char *actual)
{
    ft_verify_file e = F("e.map", expected), a = F("a.map", actual);
    ft_verdict v;
    ft_diag d;
    ck_assert_int_eq(ft_verify_map(&e, &a, "RULE", &v, &d), FT_OK);
    ck_assert_str_eq(v.file, "a.map");
    return v;
}

START_TEST(verify_map_divergences)
{
    static const char W[] = "frictris-map 1\nwidth 3\nheight 3\n. / /\n . \\\n/ / /\n";
    ft_verdict v = map_verdict(W, W);
    ck_assert_int_eq(v.pass, 1);
    v = map_verdict(W, "frictris-map 1\nwidth 3\nheight 3\n. / .\n . \\\n/ / /\n");
    ck_assert(!v.pass && v.line == 4);
    ck_assert_str_eq(v.where, "site (x = 4, y = 2), column 5");
    ck_assert_str_eq(v.expected, "'/'");
    ck_assert_str_eq(v.actual, "'.'");
    ck_assert_str_eq(v.rule, "RULE");
    v = map_verdict(W, "frictris-map 1\nwidth 3\nheight 3\n. / /\n . \\\n/ x /\n");
    ck_assert_str_eq(v.where, "the map does not read");
    ck_assert_uint_eq(v.line, 6);
    ck_has(v.actual, "'x'");
    v = map_verdict(W, "frictris-map 1\nwidth 2\nheight 1\n/ \\\n");
    ck_assert_str_eq(v.where, "the box");
    ck_assert_str_eq(v.actual, "width 2 height 1");
    v = map_verdict(W, "frictris-map 1\nwidth 3\nheight 3\n. / /\n . \\   \n/ / /\n");
    ck_assert(!v.pass);
    ck_assert_str_eq(v.note, "format only");
}
END_TEST

static const char LOADS[] = "N 3\nF 0x1.8p+1\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n"
                            "0 0 A 0x1.4p+0\n2 0 A 0x1.4p+0\n1 1 B 0x1p+0\n";

static ft_verdict loads_verdict(const char *actual)
{
    return verdict_of(ft_verify_loads, "e.loads", LOADS, "a.loads", actual);
}

START_TEST(verify_loads_divergences)
{
    ft_verdict v = loads_verdict(LOADS);
    ck_assert_int_eq(v.pass, 1);
    v = loads_verdict("N 4\nF 0x1.8p+1\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n");
    ck_assert_str_eq(v.where, "N");
    ck_has(v.rule, "grain count");
    v = loads_verdict("N 3\nF 0x1.8p+1\nWL 0x1p-2\nWR 0x0p+0\nU 0x0p+0\n");
    ck_assert_str_eq(v.where, "WL");
    ck_has(v.rule, "frozen");
    v = loads_verdict("N 3\nF 0x1.8p+1\nWL 0x0p+0\nWR 0x0p+0\nU 0x1p+0\n");
    ck_has(v.rule, "no effective obstacle");
    v = loads_verdict("N 3\nF 0x1.8p+1\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n"
                      "0 0 A 0x1.4p+0\n2 0 A 0x1.5p+0\n1 1 B 0x1p+0\n");
    ck_assert(!v.pass && v.line == 7);
    ck_assert_str_eq(v.where, "the grain at (x = 2, y = 0), A");
    ck_assert_str_eq(v.expected, "0x1.4p+0");
    ck_has(v.rule, "R10");
    v = loads_verdict("N 3\nF 0x1.8p+1\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n"
                      "2 0 A 0x1.4p+0\n0 0 A 0x1.4p+0\n1 1 B 0x1p+0\n");
    ck_has(v.rule, "site order");
    v = loads_verdict("N 3\nF 0x1.8p+1\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n0 0 A 0x1.4p+0\n");
    ck_assert_str_eq(v.where, "the dump ends early");
    char longer[512];
    snprintf(longer, sizeof longer, "%s4 0 A 0x1p+0\n", LOADS);
    v = loads_verdict(longer);
    ck_assert_str_eq(v.where, "after the last grain");
    v = loads_verdict("N 3\nF 0x1.80p+1\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n"
                      "0 0 A 0x1.4p+0\n2 0 A 0x1.4p+0\n1 1 B 0x1p+0\n");
    ck_assert(!v.pass);
    ck_assert_str_eq(v.note, "format only");
    ck_assert_uint_eq(v.line, 2);
}
END_TEST

static const char DRAWS[] = "# a comment\n"
                            "D 0 5 I(3) rain-site 0 0 0 -> k=0 x=0\n"
                            "D 1 7 coin rain-orientation 0 0 0 -> A\n"
                            "E place 0 -> 0 2 A\n"
                            "D 2 9 coin fall 0 0 0 -> DL\n"
                            "D 3 11 I(1) pick 1 0 -1 -> grain 0\n"
                            "D 4 13 U u1 1 0 0 -> up\n"
                            "D 5 15 raw - 0 0 -1 -> U=0x1p-1\n";

static ft_verdict draws_verdict(const char *actual)
{
    return verdict_of(ft_verify_draws, "e.draws", DRAWS, "a.draws", actual);
}

START_TEST(verify_draws_divergences)
{
    ft_verdict v = draws_verdict(DRAWS + strlen("# a comment\n")); /* comments are free */
    ck_assert_int_eq(v.pass, 1);
    static const struct {
        const char *line;
        const char *rule;
    } cases[] = {
        {"D 0 6 I(3) rain-site 0 0 0 -> k=0 x=0\n", "R8"},
        {"D 2 9 coin fall 0 0 0 -> DR\n", "R7"},
        {"E place 0 -> 2 2 A\n", "R8 (the drop placed"},
        {"D 3 11 I(1) pick 1 0 -1 -> grain 1\n", "R11(c)"},
        {"D 5 16 raw - 0 0 -1 -> U=0x1p-1\n", "R6"},
    };
    for (size_t k = 0; k < 5; k++) {
        /* replace the matching line of DRAWS by the altered one */
        char text[1024] = "";
        const char *p = DRAWS;
        size_t prefix = (size_t)(strchr(cases[k].line, ' ') - cases[k].line);
        int replaced = 0;
        while (*p) {
            const char *nl = strchr(p, '\n');
            size_t len = (size_t)(nl - p) + 1;
            int same_record = !replaced && strncmp(p, cases[k].line, prefix + 2) == 0 &&
                              strncmp(p, cases[k].line, len) != 0;
            if (same_record) {
                strcat(text, cases[k].line);
                replaced = 1;
            } else {
                strncat(text, p, len);
            }
            p = nl + 1;
        }
        ck_assert_msg(replaced, "case %zu not applied", k);
        v = draws_verdict(text);
        ck_assert_msg(!v.pass, "case %zu passed", k);
        ck_has(v.rule, cases[k].rule);
    }
    v = draws_verdict("D 0 5 I(3) rain-site 0 0 0 -> k=0 x=0\n");
    ck_assert_str_eq(v.actual, "(end of the log)");
    char longer[1024];
    snprintf(longer, sizeof longer, "%sD 6 17 U u2 1 0 0 -> left\n", DRAWS);
    v = draws_verdict(longer);
    ck_assert_str_eq(v.expected, "(end of the log)");
    ck_assert_str_eq(v.where, "record 7");
}
END_TEST

START_TEST(verify_print)
{
    ft_verdict v;
    memset(&v, 0, sizeof v);
    v.pass = 1;
    snprintf(v.file, sizeof v.file, "x.csv");
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ft_verdict_print(&v, "trace", f);
    v.pass = 0;
    v.line = 7;
    snprintf(v.where, sizeof v.where, "t = 5, column mu");
    snprintf(v.expected, sizeof v.expected, "0.25");
    snprintf(v.actual, sizeof v.actual, "0.5");
    snprintf(v.rule, sizeof v.rule, "R12");
    snprintf(v.note, sizeof v.note, "format only");
    ft_verdict_print(&v, "trace", f);
    fclose(f);
    ck_assert_str_eq(buf, "PASS trace x.csv\n"
                          "FAIL trace x.csv:7: first divergence at t = 5, column mu, format only\n"
                          "  expected: 0.25\n  actual:   0.5\n  governed by: R12\n");
    free(buf);
}
END_TEST

START_TEST(vectors_generator_refuses_unwritable_places)
{
    ft_diag d;
    /* a folder under a regular file cannot be made */
    put("file", "x");
    ck_assert_int_eq(ft_vectors_generate(P("file/vectors"), &d), FT_ERR_PATH); /* exit 2 */
    ck_has(d.text, "cannot create");
    /* a subfolder that is a file */
    ck_assert_int_eq(system("true"), 0);
    char cmd[256];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/v' && touch '%s/v/trajectories'", dir, dir);
    ck_assert_int_eq(system(cmd), 0);
    ck_assert_int_eq(ft_vectors_generate(P("v"), &d), FT_ERR_PATH);
    /* a file where one is to be written is a folder */
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/w/rng.json'", dir);
    ck_assert_int_eq(system(cmd), 0);
    ck_assert_int_eq(ft_vectors_generate(P("w"), &d), FT_ERR_PATH);
    ck_has(d.file, "rng.json");
    /* and a good place works */
    ck_assert_int_eq(ft_vectors_generate(P("good"), &d), FT_OK);
    ck_assert_int_eq(access(P("good/trajectories/realistic.csv"), R_OK), 0);
}
END_TEST

/* Files from another implementation are whatever it wrote: each checker
 * must give a verdict (or refuse an expected map that does not read) on
 * mangled texts, never crash or read out of bounds (the sanitizer builds
 * run this).  Texts: the vectors' own kinds of file, cut at every length,
 * with bytes replaced, lines dropped, and against each other. */
START_TEST(verify_survives_mangled_files)
{
    static const char MAP[] = "frictris-map 1\nwidth 3\nheight 3\n. / /\n . \\\n/ / /\n";
    const char *texts[4] = {TRACE, MAP, LOADS, DRAWS};
    verify_fn fns[3] = {ft_verify_trace, ft_verify_loads, ft_verify_draws};
    ts_rand r = {31};
    size_t verdicts = 0;
    for (int round = 0; round < 400; round++) {
        const char *base = texts[ts_below(&r, 4)];
        char text[1024];
        size_t len = strlen(base);
        memcpy(text, base, len);
        switch (ts_below(&r, 3)) {
        case 0: len = ts_below(&r, len + 1); break; /* cut */
        case 1:
            for (int k = 0; k < 3; k++)
                text[ts_below(&r, len)] = (char)ts_below(&r, 256); /* bytes replaced */
            break;
        default: { /* a line dropped */
            char *nl = memchr(text, '\n', len);
            if (nl != NULL) {
                size_t cut = (size_t)(nl - text) + 1;
                memmove(text, text + cut, len - cut);
                len -= cut;
            }
        }
        }
        ft_verify_file mangled = {"m", text, len};
        for (int k = 0; k < 4; k++) {
            ft_verify_file other = F("o", texts[k]);
            ft_verdict v;
            ft_diag d;
            for (int f = 0; f < 3; f++) {
                ck_assert_int_eq(fns[f](&other, &mangled, &v), FT_OK);
                ck_assert_int_eq(fns[f](&mangled, &other, &v), FT_OK);
                verdicts += 2;
            }
            ck_assert_int_eq(ft_verify_map(&other, &mangled, "r", &v, &d) == FT_OK || k != 1, 1);
            ft_error e = ft_verify_map(&mangled, &other, "r", &v, &d);
            ck_assert(e == FT_OK || e == FT_ERR_SYNTAX || e == FT_ERR_EXCLUSION ||
                      e == FT_ERR_NOT_SITE || e == FT_ERR_RANGE || e == FT_ERR_SIZE);
        }
    }
    ck_assert_uint_eq(verdicts, 400 * 4 * 6);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("verify");
    TCase *tc = tcase_create("verify");
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, verify_trace_divergences);
    tcase_add_test(tc, verify_texts_are_bytes_with_a_length);
    tcase_add_test(tc, verify_map_divergences);
    tcase_add_test(tc, verify_loads_divergences);
    tcase_add_test(tc, verify_draws_divergences);
    tcase_add_test(tc, verify_print);
    tcase_add_test(tc, verify_survives_mangled_files);
    tcase_add_test(tc, vectors_generator_refuses_unwritable_places);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
