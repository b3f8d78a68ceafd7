/* test_io.c - the byte formats of spec/FORMATS.md that test_scene.c and
 * test_map.c do not cover, reader beside writer: the text conventions and
 * the `key = value` lexer (section 0, common), traces (section 3), loads
 * dumps (section 4), sweep indexes (section 8) and CSV fields; and the
 * scene's map path, which the scene owns.
 *
 * Round trips go through the writers into memory (open_memstream) and back
 * through the readers; every refusal checks its code, line, column and
 * message. */
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* What a writer put on a memory stream: the text (free it) and its length. */
typedef struct mem_out {
    FILE *f;
    char *text;
    size_t len;
} mem_out;

static void mem_open(mem_out *m)
{
    m->text = NULL;
    m->len = 0;
    m->f = open_memstream(&m->text, &m->len);
    ck_assert_ptr_nonnull(m->f);
}

static void mem_close(mem_out *m) { ck_assert_int_eq(fclose(m->f), 0); }

#define ck_diag(d, code_, line_, column_, part)                                                    \
    do {                                                                                           \
        ck_assert_int_eq((d).code, (code_));                                                       \
        ck_assert_uint_eq((d).line, (line_));                                                      \
        ck_assert_uint_eq((d).column, (column_));                                                  \
        ck_assert_msg(strstr((d).text, (part)) != NULL, "'%s' lacks '%s'", (d).text, (part));      \
    } while (0)

/* ------------------------------------------------ text (section 0) */

START_TEST(formats0_lines_end_with_lf)
{
    static const char text[] = "a\nbc\n\nd";
    size_t pos = 0, number = 0;
    ft_text_line ln;
    static const char *const want[] = {"a", "bc", "", "d"};
    for (size_t k = 0; k < 4; k++) {
        ck_assert_int_eq(ft_text_next_line(text, strlen(text), &pos, &number, &ln), 1);
        ck_assert_uint_eq(ln.len, strlen(want[k]));
        ck_assert_int_eq(strncmp(ln.start, want[k], ln.len), 0);
        ck_assert_uint_eq(ln.number, k + 1);
    }
    ck_assert_int_eq(ft_text_next_line(text, strlen(text), &pos, &number, &ln), 0);
    /* a text ending in LF has no empty last line; an empty text no line */
    pos = number = 0;
    ck_assert_int_eq(ft_text_next_line("x\n", 2, &pos, &number, &ln), 1);
    ck_assert_int_eq(ft_text_next_line("x\n", 2, &pos, &number, &ln), 0);
    pos = number = 0;
    ck_assert_int_eq(ft_text_next_line("", 0, &pos, &number, &ln), 0);
    ck_assert_uint_eq(number, 0);
}
END_TEST

START_TEST(formats0_printable_ascii_only)
{
    ft_diag d;
    ck_assert_int_eq(ft_text_check_line("w = 1", 5, "f", 3, 100, &d), FT_OK);
    ck_assert_int_eq(ft_text_check_line("w\r", 2, "f", 3, 100, &d), FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 2, "carriage return");
    ck_assert_int_eq(ft_text_check_line("\tw", 2, "f", 4, 100, &d), FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 4, 1, "tab character: use spaces");
    ck_assert_int_eq(ft_text_check_line("ab\xe9", 3, "f", 5, 100, &d), FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 5, 3, "byte 0xe9: the format is printable ASCII text");
    ck_assert_int_eq(ft_text_check_line("a\0b", 3, "f", 5, 100, &d), FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 5, 2, "byte 0x00");
    /* a byte-order mark only on line 1 has its own message */
    ck_assert_int_eq(ft_text_check_line("\xef\xbb\xbfw", 4, "f", 1, 100, &d), FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 1, 1, "byte-order mark");
    ck_assert_int_eq(ft_text_check_line("\xef\xbb\xbfw", 4, "f", 2, 100, &d), FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 2, 1, "byte 0xef");
    /* the longest line: max_line bytes pass, one more is refused at its
     * first byte too many */
    ck_assert_int_eq(ft_text_check_line("abcd", 4, "f", 7, 4, &d), FT_OK);
    ck_assert_int_eq(ft_text_check_line("abcde", 5, "f", 7, 4, &d), FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 7, 5, "line longer than 4 bytes");
    ck_assert_str_eq(d.file, "f");
}
END_TEST

/* The lexed parts of line as strings: key, value, and the content. */
static void lex(const char *line, ft_text_kv *kv, char *key, char *value)
{
    ft_text_kv_lex(line, strlen(line), kv);
    snprintf(key, 64, "%.*s", (int)(kv->key_end - kv->start), line + kv->start);
    snprintf(value, 64, "%.*s", (int)(kv->end - kv->value), line + kv->value);
}

START_TEST(formats1_key_value_lexer)
{
    ft_text_kv kv;
    char key[64], value[64];
    lex("  width   =  12   # a comment", &kv, key, value);
    ck_assert(!kv.blank);
    ck_assert_str_eq(key, "width");
    ck_assert_str_eq(value, "12");
    lex("w_c=inf", &kv, key, value);
    ck_assert_str_eq(key, "w_c");
    ck_assert_str_eq(value, "inf");
    /* '#' not after a space is part of the value */
    lex("init = map:a#b.map", &kv, key, value);
    ck_assert_str_eq(value, "map:a#b.map");
    /* blank lines and comments */
    lex("", &kv, key, value);
    ck_assert(kv.blank);
    lex("     ", &kv, key, value);
    ck_assert(kv.blank);
    lex("   # only a comment", &kv, key, value);
    ck_assert(kv.blank);
    /* the parts a reader refuses: no '=', no key, no value */
    lex("width 12", &kv, key, value);
    ck_assert_uint_eq(kv.eq, kv.end);
    lex(" = 12", &kv, key, value);
    ck_assert_uint_eq(kv.key_end, kv.start);
    ck_assert_uint_eq(kv.start, 1);
    lex("width =   # nothing", &kv, key, value);
    ck_assert_uint_eq(kv.value, kv.end);
    ck_assert_str_eq(key, "width");
    /* a second '=' belongs to the value */
    lex("a = b = c", &kv, key, value);
    ck_assert_str_eq(value, "b = c");
}
END_TEST

/* ------------------------------------------------------------ CSV */

START_TEST(csv_fields_round_trip)
{
    static const char *const fields[] = {"plain", "", "a,b", "say \"hi\"", "\"", ",", "x y"};
    const size_t n = sizeof fields / sizeof fields[0];
    mem_out m;
    mem_open(&m);
    for (size_t k = 0; k < n; k++) {
        if (k)
            fputc(',', m.f);
        (void)ft_csv_write_field(fields[k], m.f);
    }
    mem_close(&m);
    ck_assert_str_eq(m.text, "plain,,\"a,b\",\"say \"\"hi\"\"\",\"\"\"\",\",\",x y");
    char *cell[16];
    ck_assert_uint_eq(ft_csv_split(m.text, cell, 16), n);
    for (size_t k = 0; k < n; k++)
        ck_assert_str_eq(cell[k], fields[k]);
    free(m.text);
    /* more fields than room: max + 1; unclosed or followed quotes: 0 */
    char more[] = "a,b,c";
    ck_assert_uint_eq(ft_csv_split(more, cell, 2), 3);
    char open_quote[] = "a,\"b";
    ck_assert_uint_eq(ft_csv_split(open_quote, cell, 16), 0);
    char after[] = "\"a\"b,c";
    ck_assert_uint_eq(ft_csv_split(after, cell, 16), 0);
    char empty[] = "";
    ck_assert_uint_eq(ft_csv_split(empty, cell, 16), 1);
    ck_assert_str_eq(cell[0], "");
}
END_TEST

/* ------------------------------------------------- traces (section 3) */

START_TEST(formats3_trace_round_trip_is_exact)
{
    /* every record set, mu_pile's too (R12); values that %.17g must carry
     * exactly */
    static const double vals[] = {0.1, 1.0 / 3.0, 0x1p-1074, 0x1.fffffffffffffp-1, 0.0, 1e-300};
    for (unsigned record = 0; record <= FT_REC_KNOWN; record++) {
        mem_out m;
        mem_open(&m);
        ck_assert_int_eq(ft_trace_write_header(record, m.f), FT_OK);
        for (uint64_t t = 0; t < 6; t++) {
            ft_obs o = {t,
                        vals[t],
                        vals[(t + 1) % 6],
                        vals[(t + 2) % 6],
                        vals[(t + 3) % 6],
                        (size_t)(40 + t),
                        vals[(t + 4) % 6]};
            ck_assert_int_eq(ft_trace_write_line(record, &o, m.f), FT_OK);
        }
        mem_close(&m);
        ft_trace tr;
        ft_diag d;
        ck_assert_msg(ft_trace_parse(m.text, m.len, "t.csv", &tr, &d) == FT_OK, "record %u: %s",
                      record, d.text);
        ck_assert_uint_eq(tr.n, 6);
        double *col[6] = {tr.rho, tr.mu, tr.R, tr.phi, NULL, tr.mu_pile};
        for (size_t t = 0; t < 6; t++) {
            ck_assert(tr.t[t] == (double)t);
            for (unsigned k = 0; k < 6; k++) {
                double want = vals[(t + (k == 5 ? 4 : k)) % 6];
                if (k == 4) /* N is not kept */
                    continue;
                if (record & (1u << k))
                    ck_assert_msg(memcmp(&col[k][t], &want, sizeof want) == 0,
                                  "record %u t %zu column %u: %a != %a", record, t, k, col[k][t],
                                  want);
                else
                    ck_assert(isnan(col[k][t])); /* not recorded */
            }
        }
        ft_trace_clear(&tr);
        ft_trace_clear(&tr); /* cleared twice: harmless */
        free(m.text);
    }
}
END_TEST

START_TEST(R12_mu_pile_trace_round_trip)
{
    /* a run recording mu_pile: its trace has the column last, after N, and
     * reads back to the run's values bit for bit */
    ft_params p;
    ft_params_init(&p);
    p.width = p.height = 12;
    p.seed = 9;
    p.record = FT_REC_KNOWN;
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&p, NULL, NULL, &sim), FT_OK);
    mem_out m;
    mem_open(&m);
    ck_assert_int_eq(ft_trace_write_header(p.record, m.f), FT_OK);
    double want[8];
    for (int t = 0; t < 8; t++) {
        if (t > 0)
            ft_sim_tap(sim);
        want[t] = ft_sim_observe(sim)->mu_pile;
        ck_assert_int_eq(ft_trace_write_line(p.record, ft_sim_observe(sim), m.f), FT_OK);
    }
    mem_close(&m);
    ck_assert_int_eq(strncmp(m.text, "t,rho,mu,R,phi,N,mu_pile\n", 25), 0);
    ft_trace tr;
    ft_diag d;
    ck_assert_int_eq(ft_trace_parse(m.text, m.len, "t.csv", &tr, &d), FT_OK);
    ck_assert_uint_eq(tr.n, 8);
    ck_assert(tr.mu_pile[0] == 0.0);
    size_t moved = 0;
    for (int t = 0; t < 8; t++) {
        ck_assert_int_eq(memcmp(&tr.mu_pile[t], &want[t], sizeof want[t]), 0);
        moved += want[t] > 0.0;
    }
    ck_assert_uint_gt(moved, 3);
    ft_trace_clear(&tr);
    free(m.text);
    /* and the reader's range: mu_pile in [0, 1] */
    const char *bad = "t,N,mu_pile\n0,3,0\n1,3,1.5\n";
    ck_assert_int_eq(ft_trace_parse(bad, strlen(bad), "b.csv", &tr, &d), FT_ERR_RANGE);
    ck_assert_uint_eq(d.line, 3);
    ck_assert_uint_eq(d.column, 5);
    ck_assert_ptr_nonnull(strstr(d.text, "mu_pile = 1.5: out of range"));
    ft_sim_free(sim);
}
END_TEST

/* Parses a trace that must be refused; returns the diagnostic. */
static ft_diag trace_refused(const char *text)
{
    ft_trace tr;
    ft_diag d;
    ck_assert_int_eq(ft_trace_parse(text, strlen(text), "t.csv", &tr, &d), FT_ERR_SYNTAX);
    ck_assert_ptr_null(tr.t); /* empty on error */
    ck_assert_uint_eq(tr.n, 0);
    ck_assert_str_eq(d.file, "t.csv");
    return d;
}

START_TEST(formats3_trace_refusals)
{
    ft_diag d = trace_refused("");
    ck_diag(d, FT_ERR_SYNTAX, 1, 1, "expected a header line");
    d = trace_refused("rho,t\n0,1\n");
    ck_diag(d, FT_ERR_SYNTAX, 1, 1, "must start with t");
    d = trace_refused("t,rho,rho\n0,1,1\n1,1,1\n");
    ck_diag(d, FT_ERR_SYNTAX, 1, 7, "unknown or repeated column");
    d = trace_refused("t,density\n0,1\n1,1\n");
    ck_diag(d, FT_ERR_SYNTAX, 1, 3, "unknown or repeated column");
    d = trace_refused("t,rho\n0,0.5\n1,x\n");
    ck_diag(d, FT_ERR_SYNTAX, 3, 3, "not a number");
    d = trace_refused("t,rho\n0,0.5\n1,0.5,7\n");
    ck_diag(d, FT_ERR_SYNTAX, 3, 7, "3 values, the header has 2 columns");
    /* more values than any header can name */
    d = trace_refused("t,rho,mu,R,phi,N\n0,1,1,1,1,1\n1,1,1,1,1,1,1\n");
    ck_diag(d, FT_ERR_SYNTAX, 3, 13, "7 values, the header has 6 columns");
    d = trace_refused("t,rho\n0,0.5\n");
    ck_diag(d, FT_ERR_SYNTAX, 2, 0, "t = 0 and at least one tap");
    /* a last line without its LF is read */
    ft_trace tr;
    ck_assert_int_eq(ft_trace_parse("t,N\n0,5\n1,5", 11, "t.csv", &tr, &d), FT_OK);
    ck_assert_uint_eq(tr.n, 2);
    ft_trace_clear(&tr);
}
END_TEST

/* A trace refused with code: the diagnostic (the trace left empty). */
static ft_diag trace_refused_as(const char *text, ft_error code)
{
    ft_trace tr;
    ft_diag d;
    ck_assert_msg(ft_trace_parse(text, strlen(text), "t.csv", &tr, &d) == code, "%s: %s", text,
                  d.text);
    ck_assert_ptr_null(tr.t);
    return d;
}

START_TEST(formats3_trace_reading_is_strict)
{
    /* issue 10's malformed traces, each refused where it goes wrong */
    ft_diag d = trace_refused_as("t,rho,mu\n0,0.5,0\ninf,0.6,0.1\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 1, "t = inf: not a number");
    d = trace_refused_as("t,rho\n1,0.5\n2,0.5\n", FT_ERR_RANGE);
    ck_diag(d, FT_ERR_RANGE, 2, 1, "t = 1: expected t = 0");
    d = trace_refused_as("t,rho\n0,0.5\n2,0.5\n", FT_ERR_RANGE);
    ck_diag(d, FT_ERR_RANGE, 3, 1, "expected t = 1");
    d = trace_refused_as("t,rho\n0,0.5\n1,0.5\n1,0.5\n", FT_ERR_RANGE);
    ck_diag(d, FT_ERR_RANGE, 4, 1, "expected t = 2");
    d = trace_refused_as("t,rho\n0,0.5\n4.0,0.5\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 2, "unexpected characters after the number");
    d = trace_refused_as("t,rho\n0,0.5\n0x1,0.5\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 2, "unexpected characters");
    d = trace_refused_as("t,rho\n0,0.5\n  1,0.5\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 1, "not a number");
    d = trace_refused_as("t,rho\n0,0.5\n-1,0.5\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 1, "t = -1: a sign is not allowed");
    d = trace_refused_as("t,rho\n0,0.5\n1,nan\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 3, "rho = nan: not a number");
    d = trace_refused_as("t,rho\n0,0.5\n1,inf\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 3, "rho = inf");
    d = trace_refused_as("t,mu\n0,0.5\n1,1e999\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 3, "mu = 1e999: too large");
    d = trace_refused_as("t,rho\n0,0.5\n1,1e-400\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 3, "underflows");
    d = trace_refused_as("t,rho\n0,0.5\n1,1.5\n", FT_ERR_RANGE);
    ck_diag(d, FT_ERR_RANGE, 3, 3, "rho = 1.5: out of range, must be in [0, 1]");
    d = trace_refused_as("t,R\n0,0.5\n1,-0\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 3, "R = -0: a sign is not allowed");
    d = trace_refused_as("t,N\n0,5\n1,5.5\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 4, "N = 5.5");
    d = trace_refused_as("t,N\n0,5\n1,99999999999\n", FT_ERR_RANGE);
    ck_diag(d, FT_ERR_RANGE, 3, 3, "more grains than a box has sites");
    /* a 7th value under a 6-column header; a missing value */
    d = trace_refused_as("t,rho,mu,R,phi,N\n0,1,1,1,1,1\n1,1,1,1,1,1,1\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 13, "7 values, the header has 6 columns");
    d = trace_refused_as("t,rho,mu\n0,1,1\n1,1\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 4, "2 values, the header has 3 columns");
    d = trace_refused_as("t,rho\n0,0.5\n1,\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 3, "rho = : not a number");
    /* blank lines: in the middle and at the end */
    d = trace_refused_as("t,rho\n0,0.5\n\n1,0.5\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 1, "blank line");
    d = trace_refused_as("t,rho\n0,0.5\n1,0.5\n\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 4, 1, "blank line");
    /* section 0's text rules: a CR, a byte outside ASCII, a long line */
    d = trace_refused_as("t,rho\r\n0,0.5\n1,0.5\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 1, 6, "carriage return");
    d = trace_refused_as("t,rho\n0,0.5\n1,0.5\xc3\n", FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 6, "byte 0xc3");
    char longline[1200];
    memset(longline, '0', sizeof longline);
    memcpy(longline, "t\n0\n1", 5);
    longline[sizeof longline - 1] = '\0';
    d = trace_refused_as(longline, FT_ERR_SYNTAX);
    ck_diag(d, FT_ERR_SYNTAX, 3, 1025, "line longer than 1024 bytes");
    /* what is accepted: hexadecimal reals, exponents, a fraction without
     * an integer part, and a last line without its LF */
    ft_trace tr;
    const char *ok = "t,rho,mu\n0,0x1p-1,.25\n1,5e-1,1E-2\n2,1,0";
    ck_assert_int_eq(ft_trace_parse(ok, strlen(ok), "t.csv", &tr, &d), FT_OK);
    ck_assert_uint_eq(tr.n, 3);
    ck_assert(tr.rho[0] == 0.5 && tr.mu[0] == 0.25 && tr.rho[1] == 0.5 && tr.mu[1] == 0.01);
    ft_trace_clear(&tr);
}
END_TEST

START_TEST(formats3_trace_read_in_pieces_is_read_whole)
{
    /* The stream reader cut at every byte, and in random pieces, gives the
     * trace (or the refusal) that the whole text gives: a line split across
     * pieces is read as one. */
    static const char *const texts[] = {
        "t,rho,mu,R,phi,N\n0,0.5,0,0.25,0.5,3\n1,0.75,0.125,0.5,1,3\n2,1,1,0,0,4",
        "t,rho\n0,0.5\n1,0.5\n\n", "t,rho\n0,0.5\n2,0.5\n", "t,mu\n0,0\n1,1e999\n"};
    for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
        const char *text = texts[i];
        size_t len = strlen(text);
        ft_trace whole;
        ft_diag dw;
        ft_error ew = ft_trace_parse(text, len, "t.csv", &whole, &dw);
        for (size_t cut = 0; cut <= len; cut++) {
            ft_trace_reader *r = NULL;
            ck_assert_int_eq(ft_trace_reader_new("t.csv", &r), FT_OK);
            ft_diag d;
            ft_error e = ft_trace_reader_feed(r, text, cut, &d);
            if (e == FT_OK)
                e = ft_trace_reader_feed(r, text + cut, len - cut, &d);
            ft_trace tr;
            if (e == FT_OK)
                e = ft_trace_reader_finish(r, &tr, &d);
            ck_assert_msg(e == ew, "text %zu cut at %zu: %d, whole: %d", i, cut, e, ew);
            if (e == FT_OK) {
                ck_assert_uint_eq(tr.n, whole.n);
                for (size_t k = 0; k < tr.n; k++)
                    ck_assert(tr.t[k] == whole.t[k] && tr.rho[k] == whole.rho[k]);
                ft_trace_clear(&tr);
                /* finished: a reader reads one trace */
                ck_assert_int_eq(ft_trace_reader_feed(r, "x", 1, NULL), FT_ERR_STATE);
            } else {
                ck_assert_uint_eq(d.line, dw.line);
                ck_assert_uint_eq(d.column, dw.column);
                ck_assert_str_eq(d.text, dw.text);
            }
            ft_trace_reader_free(r);
        }
        ft_trace_clear(&whole);
    }
    ft_trace_reader_free(NULL);
}
END_TEST

START_TEST(formats0_one_number_grammar)
{
    /* ft_number_*: the grammar of every format (FORMATS.md section 0) */
    static const struct {
        const char *s;
        ft_number_verdict v;
        double d;
        size_t stop;
    } reals[] = {{"0", FT_NUMBER_OK, 0, 1},
                 {"0.5", FT_NUMBER_OK, 0.5, 3},
                 {".5", FT_NUMBER_OK, 0.5, 2},
                 {"5.", FT_NUMBER_OK, 5, 2},
                 {"1e3", FT_NUMBER_OK, 1000, 3},
                 {"1E+3", FT_NUMBER_OK, 1000, 4},
                 {"0x1p-1", FT_NUMBER_OK, 0.5, 6},
                 {"0X1.8P1", FT_NUMBER_OK, 3, 7},
                 {"", FT_NUMBER_NONE, 0, 0},
                 {" 1", FT_NUMBER_NONE, 0, 0},
                 {"+1", FT_NUMBER_SIGN, 0, 0},
                 {"-1", FT_NUMBER_SIGN, 0, 0},
                 {"nan", FT_NUMBER_NONE, 0, 0},
                 {"inf", FT_NUMBER_NONE, 0, 0},
                 {".", FT_NUMBER_NONE, 0, 0},
                 {"1 ", FT_NUMBER_TRAILING, 0, 1},
                 {"1e", FT_NUMBER_TRAILING, 0, 1},
                 {"1,2", FT_NUMBER_TRAILING, 0, 1},
                 {"0x", FT_NUMBER_NONE, 0, 0},
                 {"1e999", FT_NUMBER_OVERFLOW, 0, 5},
                 {"1e-999", FT_NUMBER_UNDERFLOW, 0, 6},
                 {"0e-999", FT_NUMBER_OK, 0, 6}};
    for (size_t i = 0; i < sizeof reals / sizeof reals[0]; i++) {
        double d = -1;
        size_t stop = 99;
        ft_number_verdict v = ft_number_real(reals[i].s, strlen(reals[i].s), &d, &stop);
        ck_assert_msg(v == reals[i].v && stop == reals[i].stop, "'%s': verdict %d stop %zu",
                      reals[i].s, v, stop);
        if (v == FT_NUMBER_OK)
            ck_assert(d == reals[i].d);
        ck_assert_ptr_nonnull(ft_number_verdict_text(v));
    }
    static const struct {
        const char *s;
        ft_number_verdict v;
        uint64_t u;
    } ints[] = {{"0", FT_NUMBER_OK, 0},
                {"007", FT_NUMBER_OK, 7},
                {"18446744073709551615", FT_NUMBER_OK, UINT64_MAX},
                {"18446744073709551616", FT_NUMBER_OVERFLOW, 0},
                {"4.0", FT_NUMBER_TRAILING, 0},
                {"0x4", FT_NUMBER_TRAILING, 0},
                {" 4", FT_NUMBER_NONE, 0},
                {"+4", FT_NUMBER_SIGN, 0},
                {"", FT_NUMBER_NONE, 0},
                {"4e0", FT_NUMBER_TRAILING, 0}};
    for (size_t i = 0; i < sizeof ints / sizeof ints[0]; i++) {
        uint64_t u = 99;
        size_t stop = 0;
        ck_assert_msg(ft_number_uint(ints[i].s, strlen(ints[i].s), &u, &stop) == ints[i].v, "'%s'",
                      ints[i].s);
        if (ints[i].v == FT_NUMBER_OK)
            ck_assert(u == ints[i].u);
    }
    /* a field longer than the stack copy */
    char big[300];
    memset(big, '0', sizeof big);
    big[298] = '1';
    big[299] = '\0';
    double d = 0;
    size_t stop = 0;
    ck_assert_int_eq(ft_number_real(big, strlen(big), &d, &stop), FT_NUMBER_OK);
    ck_assert(d == 1.0);
}
END_TEST

/* --------------------------------------------- loads dumps (section 4) */

START_TEST(formats4_loads_dump_round_trip_is_exact)
{
    /* the worked example and random piles, for thresholds that freeze some
     * grains and q off 1/2: loads with long binary expansions */
    ts_rand r = {4};
    for (int k = 0; k < 40; k++) {
        ft_config *cfg = k == 0 ? ts_rows(3, 3, ". / /", " . \\", "/ / /")
                                : ts_random_config(&r, (int32_t)(2 + ts_below(&r, 12)),
                                                   (int32_t)(1 + ts_below(&r, 12)), ts_unit(&r));
        ft_loads ld;
        ck_assert_int_eq(ft_loads_init(&ld, cfg), FT_OK);
        double w_c = k % 3 == 0 ? INFINITY : 1.0 + 5.0 * ts_unit(&r), q = 0.1 + 0.8 * ts_unit(&r);
        ck_assert_int_eq(ft_loads_compute(cfg, w_c, q, &ld), FT_OK);
        mem_out m;
        mem_open(&m);
        ck_assert_int_eq(ft_loads_dump_write(cfg, &ld, m.f), FT_OK);
        mem_close(&m);
        ft_loads_dump dump;
        ft_diag d;
        ck_assert_msg(ft_loads_dump_parse(m.text, m.len, "d", &dump, &d) == FT_OK, "case %d: %s", k,
                      d.text);
        ck_assert_uint_eq(dump.n, ft_config_grain_count(cfg));
        ck_assert(memcmp(&dump.totals.F, &ld.totals.F, sizeof(double)) == 0);
        ck_assert(memcmp(&dump.totals.WL, &ld.totals.WL, sizeof(double)) == 0);
        ck_assert(memcmp(&dump.totals.WR, &ld.totals.WR, sizeof(double)) == 0);
        ck_assert(memcmp(&dump.totals.U, &ld.totals.U, sizeof(double)) == 0);
        for (size_t i = 0; i < dump.n; i++) {
            ft_grain g = ft_config_grain(cfg, i); /* grains are in site order */
            size_t s = ft_config_site_index(cfg, g.x, g.y);
            ck_assert(dump.grain[i].x == g.x && dump.grain[i].y == g.y);
            ck_assert(dump.grain[i].o == g.o);
            ck_assert(memcmp(&dump.grain[i].load, &ld.load[s], sizeof(double)) == 0);
        }
        ft_loads_dump_clear(&dump);
        ft_loads_clear(&ld);
        ft_config_free(cfg);
        free(m.text);
    }
}
END_TEST

static ft_diag dump_refused(const char *text)
{
    ft_loads_dump dump;
    ft_diag d;
    ck_assert_int_eq(ft_loads_dump_parse(text, strlen(text), "d", &dump, &d), FT_ERR_SYNTAX);
    ck_assert_ptr_null(dump.grain);
    return d;
}

START_TEST(formats4_loads_dump_refusals)
{
    static const char head[] = "N 2\nF 0x1p+1\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n";
    char text[512];
    ft_diag d = dump_refused("N 2\nF 0x1p+1\n");
    ck_diag(d, FT_ERR_SYNTAX, 3, 0, "ends before its WL line");
    d = dump_refused("N two\n");
    ck_diag(d, FT_ERR_SYNTAX, 1, 3, "N: not a grain count");
    d = dump_refused("N +2\n");
    ck_diag(d, FT_ERR_SYNTAX, 1, 3, "not a grain count");
    d = dump_refused("N 2\nF zero\n");
    ck_diag(d, FT_ERR_SYNTAX, 2, 3, "F: not a number");
    d = dump_refused("N 2\nWL 0x0p+0\n");
    ck_diag(d, FT_ERR_SYNTAX, 2, 1, "expected 'F VALUE'");
    /* section 0's text rules and number grammar (issue 10) */
    d = dump_refused("N 2\r\nF 0x1p+1\n");
    ck_diag(d, FT_ERR_SYNTAX, 1, 4, "carriage return");
    d = dump_refused("N 2\nF -0x1p+1\n");
    ck_diag(d, FT_ERR_SYNTAX, 2, 3, "F: not a number");
    d = dump_refused("N 2\nF nan\n");
    ck_diag(d, FT_ERR_SYNTAX, 2, 3, "F: not a number");
    snprintf(text, sizeof text, "%s0 0 A 0x1p+0\n2 0 A 0x1p+0\xff\n", head);
    d = dump_refused(text);
    ck_diag(d, FT_ERR_SYNTAX, 7, 13, "byte 0xff");
    snprintf(text, sizeof text, "%s0 0 A 0x1p+0\n", head);
    d = dump_refused(text);
    ck_diag(d, FT_ERR_SYNTAX, 7, 0, "ends after 1 of its 2 grains");
    snprintf(text, sizeof text, "%s0 0 C 0x1p+0\n2 0 A 0x1p+0\n", head);
    d = dump_refused(text);
    ck_diag(d, FT_ERR_SYNTAX, 6, 1, "expected a grain line");
    snprintf(text, sizeof text, "%s0 0 A 0x1p+0 extra\n2 0 A 0x1p+0\n", head);
    d = dump_refused(text);
    ck_diag(d, FT_ERR_SYNTAX, 6, 1, "expected a grain line");
    snprintf(text, sizeof text, "%s2 0 A 0x1p+0\n0 0 A 0x1p+0\n", head);
    d = dump_refused(text);
    ck_diag(d, FT_ERR_SYNTAX, 7, 1, "out of site order");
    snprintf(text, sizeof text, "%s0 0 A 0x1p+0\n2 0 A 0x1p+0\n\n", head);
    d = dump_refused(text);
    ck_diag(d, FT_ERR_SYNTAX, 8, 1, "text after the 2 grains");
    /* a short text announcing very many grains is refused for what it is,
     * without allocating for them */
    d = dump_refused("N 16000000\nF 0x0p+0\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n0 0 A 0x1p+0\n");
    ck_diag(d, FT_ERR_SYNTAX, 7, 0, "ends after 1 of its 16000000 grains");
    d = dump_refused("N 99999999999999\n");
    ck_diag(d, FT_ERR_SYNTAX, 1, 3, "not a grain count");
}
END_TEST

/* --------------------------------------------- sweep indexes (section 8) */

START_TEST(formats8_index_round_trip)
{
    static const char sweep[] = "seeds = 2\nw_c = 2 inf\nrecord = rho,mu\nmaps = yes\nout = o\n";
    ft_sweep *sw = NULL;
    ft_diag d;
    ck_assert_msg(ft_sweep_parse(sweep, strlen(sweep), "s.sweep", NULL, &sw, &d) == FT_OK, "%s",
                  d.text);
    mem_out m;
    mem_open(&m);
    ck_assert_int_eq(ft_sweep_index_write(sw, m.f), FT_OK);
    mem_close(&m);
    ft_sweep_index *idx = NULL;
    ck_assert_msg(ft_sweep_index_parse(m.text, m.len, "index.csv", &idx, &d) == FT_OK, "%s\n%s",
                  d.text, m.text);
    ck_assert_uint_eq(ft_sweep_index_rows(idx), ft_sweep_runs(sw));
    ck_assert_uint_eq(ft_sweep_index_columns(idx), ft_sweep_columns(sw) + 3); /* run, trace, map */
    ck_assert_str_eq(ft_sweep_index_header(idx, 0), "run");
    ck_assert_int_eq(ft_sweep_index_find(idx, "map"), (int)ft_sweep_columns(sw) + 2);
    ck_assert_int_eq(ft_sweep_index_find(idx, "nothing"), -1);
    for (size_t i = 0; i < ft_sweep_runs(sw); i++) {
        char v[64], name[256], trace[300];
        for (size_t k = 0; k < ft_sweep_columns(sw); k++) {
            ft_sweep_value(sw, i, k, v, sizeof v);
            int c = ft_sweep_index_find(idx, ft_sweep_column(sw, k));
            ck_assert_int_ge(c, 1);
            ck_assert_str_eq(ft_sweep_index_cell(idx, i, (size_t)c), v);
        }
        ft_sweep_name(sw, i, name, sizeof name);
        snprintf(trace, sizeof trace, "runs/%s.csv", name);
        ck_assert_str_eq(ft_sweep_index_cell(idx, i, (size_t)ft_sweep_index_find(idx, "trace")),
                         trace);
    }
    /* outside the sweep and the index */
    ck_assert_ptr_null(ft_sweep_column(sw, ft_sweep_columns(sw)));
    ck_assert_ptr_null(ft_sweep_index_header(idx, ft_sweep_index_columns(idx)));
    ck_assert_ptr_null(ft_sweep_index_cell(idx, ft_sweep_index_rows(idx), 0));
    ck_assert_ptr_null(ft_sweep_index_cell(idx, 0, ft_sweep_index_columns(idx)));
    char small[4] = "ZZZ";
    ft_sweep_name(sw, 0, small, 0); /* size 0: nothing written */
    ft_sweep_value(sw, 0, 0, small, 0);
    ck_assert_str_eq(small, "ZZZ");
    ft_sweep_name(sw, 0, small, sizeof small);
    ck_assert_str_eq(small, "w_c");
    ft_sweep_value(sw, ft_sweep_runs(sw), 0, small, sizeof small);
    ck_assert_str_eq(small, "");
    ft_sweep_index_free(idx);
    ft_sweep_free(sw);
    free(m.text);
}
END_TEST

static ft_diag index_refused(const char *text)
{
    ft_sweep_index *idx = (ft_sweep_index *)&idx; /* not NULL: the parser must reset it */
    ft_diag d;
    ck_assert_int_eq(ft_sweep_index_parse(text, strlen(text), "index.csv", &idx, &d),
                     FT_ERR_SYNTAX);
    ck_assert_ptr_null(idx);
    return d;
}

START_TEST(formats8_index_refusals_and_quoting)
{
    /* quoted values (a value list's commas) and skipped empty lines */
    static const char good[] = "run,init,seed,trace\n\n0,\"map:a,b.map\",1,runs/x.csv\n";
    ft_sweep_index *idx = NULL;
    ft_diag d;
    ck_assert_int_eq(ft_sweep_index_parse(good, strlen(good), "index.csv", &idx, &d), FT_OK);
    ck_assert_str_eq(ft_sweep_index_cell(idx, 0, 1), "map:a,b.map");
    ft_sweep_index_free(idx);
    ft_sweep_index_free(NULL);
    d = index_refused("run,seed,trace\n0,1\n");
    ck_diag(d, FT_ERR_SYNTAX, 2, 0, "2 fields, the header has 3");
    d = index_refused("run,seed,trace\n\n0,\"1,runs/a.csv\n");
    ck_diag(d, FT_ERR_SYNTAX, 2, 0, "a quoted field is not closed"); /* empty lines not counted */
    d = index_refused("run,\"seed,trace\n");
    ck_diag(d, FT_ERR_SYNTAX, 1, 0, "a quoted field is not closed");
    d = index_refused("seed,run,trace\n1,0,runs/a.csv\n");
    ck_diag(d, FT_ERR_SYNTAX, 0, 0, "not a sweep index");
    d = index_refused("run,seed\n0,1\n");
    ck_diag(d, FT_ERR_SYNTAX, 0, 0, "not a sweep index");
    char wide[512] = "run";
    for (int k = 0; k < FT_SWEEP_INDEX_MAX_COLUMNS; k++)
        strcat(wide, ",c");
    strcat(wide, "\n");
    d = index_refused(wide);
    ck_diag(d, FT_ERR_SYNTAX, 1, 0, "more than 24 columns");
}
END_TEST

/* A path a sweep names is joined to the sweep file's folder; a join longer
 * than a path may be is refused where the path is written, never cut. */
START_TEST(formats8_paths_too_long_are_refused)
{
    char base[4000];
    memset(base, 'd', sizeof base - 1);
    base[sizeof base - 1] = '\0';
    char text[512], part[200];
    memset(part, 'p', sizeof part - 1);
    part[sizeof part - 1] = '\0';
    static const char *const keys[3] = {"out", "scene", "init = map:"};
    static const char *const what[3] = {"out", "scene", "init = map"};
    for (int k = 0; k < 3; k++) {
        snprintf(text, sizeof text, "seeds = 1\n%s%s%s\n", keys[k], k == 2 ? "" : " = ", part);
        ft_sweep *sw = NULL;
        ft_diag d;
        ck_assert_int_eq(ft_sweep_parse(text, strlen(text), "s.sweep", base, &sw, &d),
                         FT_ERR_RANGE);
        ck_assert_ptr_null(sw);
        char want[64];
        snprintf(want, sizeof want, "%s: path longer than 4095 bytes", what[k]);
        ck_assert_str_eq(d.text, want);
        ck_assert_uint_eq(d.line, 2);
        /* and without the folder, the same path fits */
        ck_assert_int_eq(ft_sweep_parse(text, strlen(text), "s.sweep", NULL, &sw, &d), FT_OK);
        ft_sweep_free(sw);
    }
}
END_TEST

START_TEST(formats8_run_names_are_file_names)
{
    char name[] = "init=map:../a b/c.map_w_c=inf+1e-3";
    ft_sweep_name_sanitize(name);
    ck_assert_str_eq(name, "init=map_.._a_b_c.map_w_c=inf+1e-3");
}
END_TEST

START_TEST(R8_sweep_lists_rain_stop)
{
    /* FORMATS 8: rain_stop = full first_reject makes two points, named by
     * the rule of run names, each scene with its rain_stop; a value the
     * key refuses is refused at its column. */
    const char *text = "width = 10\nrain_stop = full first_reject\nseeds = 2\n";
    ft_sweep *sw = NULL;
    ft_diag d;
    ck_assert_int_eq(ft_sweep_parse(text, strlen(text), "s.sweep", NULL, &sw, &d), FT_OK);
    ck_assert_uint_eq(ft_sweep_runs(sw), 4);
    char name[256];
    ft_sweep_name(sw, 2, name, sizeof name);
    ck_assert_str_eq(name, "width=10_rain_stop=first_reject_seed=1");
    SCENE(base);
    SCENE(run);
    ts_scene_reset(&base);
    ck_assert_int_eq(ft_sweep_scene(sw, 1, &base, &run, &d), FT_OK);
    ck_assert_int_eq(run.params.rain_stop, FT_RAIN_FULL);
    ck_assert_int_eq(ft_sweep_scene(sw, 3, &base, &run, &d), FT_OK);
    ck_assert_int_eq(run.params.rain_stop, FT_RAIN_FIRST_REJECT);
    ft_sweep_free(sw);
    text = "rain_stop = full first\n";
    ck_assert_int_eq(ft_sweep_parse(text, strlen(text), "s.sweep", NULL, &sw, &d), FT_ERR_SYNTAX);
    ck_assert_uint_eq(d.line, 1);
    ck_assert_uint_eq(d.column, 18);
    ck_assert_ptr_nonnull(strstr(d.text, "expected full or first_reject"));
}
END_TEST

/* -------------------------------------------------- the scene's map path */

START_TEST(formats1_scene_owns_its_map_path)
{
    SCENE(a);
    SCENE(b);
    ts_scene_reset(&a);
    ts_scene_reset(&b);
    ck_assert_ptr_null(a.init_map);
    ck_assert_int_eq(ft_scene_set_map(&a, "m.map"), FT_OK);
    ck_assert_int_eq(ft_scene_copy(&b, &a), FT_OK);
    ck_assert_ptr_ne(a.init_map, b.init_map); /* a copy, not the same buffer */
    ck_assert_str_eq(b.init_map, "m.map");
    ck_assert(ft_scene_equal(&a, &b));
    ck_assert_int_eq(ft_scene_set_map(&a, NULL), FT_OK);
    ck_assert_ptr_null(a.init_map);
    ck_assert(!ft_scene_equal(&a, &b));
    /* the longest path the format admits, and one byte more */
    char *path = malloc(FT_PATH_MAX + 1);
    ck_assert_ptr_nonnull(path);
    memset(path, 'p', FT_PATH_MAX);
    path[FT_PATH_MAX - 1] = '\0';
    ck_assert_int_eq(ft_scene_set_map(&a, path), FT_OK);
    path[FT_PATH_MAX - 1] = 'p';
    path[FT_PATH_MAX] = '\0';
    ck_assert_int_eq(ft_scene_set_map(&a, path), FT_ERR_RANGE);
    ck_assert_uint_eq(strlen(a.init_map), FT_PATH_MAX - 1); /* unchanged on error */
    free(path);
    /* every key's name reads back to its number */
    for (size_t k = 0; k < FT_SCENE_KEY_COUNT; k++) {
        const char *name = ft_scene_key_name(k);
        ck_assert_ptr_nonnull(name);
        ck_assert_int_eq(ft_scene_key_find(name, strlen(name)), (int)k);
    }
    ck_assert_ptr_null(ft_scene_key_name(FT_SCENE_KEY_COUNT));
    ck_assert_int_eq(ft_scene_key_find("width", 3), -1); /* "wid" */
    ck_assert_int_eq(ft_scene_key_find("widthx", 6), -1);
}
END_TEST

/* FORMATS 7 and MODEL R11(c)/(d): u3's one spelling, and a tap of an empty
 * box (N = 0) in a draw log: no draw, one E sweep a tap. */
START_TEST(formats7_draw_log_empty_box_and_u3_spelling)
{
    ck_assert_str_eq(ft_drawlog_turn_outcome(1), "turn if 3 free and admissible");
    ck_assert_str_eq(ft_drawlog_turn_outcome(0), "no turn");
    ft_params p;
    ft_params_init(&p);
    p.width = 3;
    p.height = 2;
    p.max_grains = 0;
    p.taps = 3;
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    ck_assert_ptr_nonnull(f);
    ft_drawlog *log = NULL;
    ck_assert_int_eq(ft_drawlog_new(f, &p, &log), FT_OK);
    ft_sim_options opt;
    memset(&opt, 0, sizeof opt);
    ft_drawlog_attach(log, &opt);
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&p, NULL, &opt, &sim), FT_OK);
    for (uint64_t t = 0; t < p.taps; t++)
        ft_sim_tap(sim);
    ft_sim_free(sim);
    ft_drawlog_free(log);
    ck_assert_int_eq(fclose(f), 0);
    size_t records = 0, sweeps = 0;
    for (char *line = strtok(text, "\n"); line != NULL; line = strtok(NULL, "\n")) {
        if (line[0] == '#')
            continue;
        records++;
        sweeps += strcmp(line, "E sweep") == 0;
    }
    ck_assert_uint_eq(records, 3);
    ck_assert_uint_eq(sweeps, 3);
    free(text);
}
END_TEST

/* ------------------------------------------- checkpoints (section 11) */

/* A checkpoint of the rain of seed 3 at L = H = 6 after 4 taps, as text. */
static char *checkpoint_text(size_t *len)
{
    ft_params p;
    ft_params_init(&p);
    p.width = p.height = 6;
    p.seed = 3;
    p.taps = 9;
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&p, NULL, NULL, &sim), FT_OK);
    for (int t = 0; t < 4; t++)
        ft_sim_tap(sim);
    ft_checkpoint c;
    ft_checkpoint_init(&c);
    snprintf(c.program, sizeof c.program, "1.3.0");
    snprintf(c.spec, sizeof c.spec, "1.2.0");
    c.last = *ft_sim_observe(sim);
    ft_rng_get_state(ft_sim_rng(sim), &c.rng);
    c.trace_bytes = 123;
    c.trace_sum = 0xfedcba9876543210u;
    c.every = 2;
    c.seconds = 60;
    c.cfg = (ft_config *)ft_sim_config(sim);
    static char scene[] = "width = 6\nheight = 6\nseed = 3\ntaps = 9\n";
    c.scene_text = scene;
    FILE *f = tmpfile();
    ck_assert_int_eq(ft_checkpoint_write(&c, f), FT_OK);
    *len = (size_t)ftell(f);
    char *text = malloc(*len + 1);
    rewind(f);
    ck_assert_uint_eq(fread(text, 1, *len, f), *len);
    text[*len] = '\0';
    fclose(f);
    ft_sim_free(sim);
    return text;
}

/* text with its first `from` replaced by `to`, its checksum line made
 * right again when resum (malloc'ed). */
static char *edited(const char *text, const char *from, const char *to, int resum, size_t *len)
{
    const char *at = strstr(text, from);
    ck_assert_msg(at != NULL, "'%s' not in the checkpoint", from);
    size_t n = strlen(text) - strlen(from) + strlen(to);
    char *out = malloc(n + 40);
    size_t head = (size_t)(at - text);
    memcpy(out, text, head);
    strcpy(out + head, to);
    strcat(out, at + strlen(from));
    if (resum) {
        char *sum = strstr(out, "\nsum ") + 1;
        uint64_t h = ft_checksum(FT_CHECKSUM_INIT, out, (size_t)(sum - out));
        sprintf(sum, "sum %016llx\n", (unsigned long long)h);
    }
    *len = strlen(out);
    return out;
}

/* c as ft_checkpoint_write writes it (malloc'ed), its length in *len. */
static char *written(const ft_checkpoint *c, size_t *len)
{
    FILE *f = tmpfile();
    ck_assert_int_eq(ft_checkpoint_write(c, f), FT_OK);
    *len = (size_t)ftell(f);
    rewind(f);
    char *text = malloc(*len + 1);
    ck_assert_uint_eq(fread(text, 1, *len, f), *len);
    fclose(f);
    return text;
}

/* c written again gives the len bytes of text. */
static void writes_back(const ft_checkpoint *c, const char *text, size_t len)
{
    size_t n = 0;
    char *again = written(c, &n);
    ck_assert_uint_eq(n, len);
    ck_assert_int_eq(memcmp(again, text, len), 0);
    free(again);
}

START_TEST(formats11_checkpoint_round_trip)
{
    size_t len = 0;
    char *text = checkpoint_text(&len);
    ft_checkpoint c;
    ft_checkpoint_init(&c);
    ft_diag d;
    ck_assert_int_eq(ft_checkpoint_parse(text, len, "c.ckpt", &c, &d), FT_OK);
    ck_assert_str_eq(c.program, "1.3.0");
    ck_assert_str_eq(c.spec, "1.2.0");
    ck_assert_uint_eq(c.last.t, 4);
    ck_assert_uint_eq(c.trace_bytes, 123);
    ck_assert_uint_eq(c.trace_sum, 0xfedcba9876543210u);
    ck_assert_uint_eq(c.every, 2);
    ck_assert_uint_eq(c.seconds, 60);
    ck_assert_int_eq(c.scene.params.seed, 3);
    ck_assert_uint_eq(ft_config_grain_count(c.cfg), c.last.N);
    writes_back(&c, text, len); /* written again, the same bytes */
    ft_checkpoint_clear(&c);
    free(text);
}
END_TEST

START_TEST(formats11_checkpoint_refusals)
{
    size_t len = 0;
    char *text = checkpoint_text(&len);
    /* each edit, with the checksum made right where `resum`, and what the
     * reader says: the code, the line, the column, a piece of the text */
    static const struct {
        const char *from, *to;
        int resum;
        ft_error code;
        size_t line, column;
        const char *says;
    } cases[] = {
        {"frictris checkpoint 1", "frictris checkpoint 2", 0, FT_ERR_UNSUPPORTED, 1, 21,
         "format version 2 (written by frictris 1.3.0)"},
        {"frictris checkpoint 1", "frictris checkpoint x", 0, FT_ERR_SYNTAX, 1, 21, "decimal"},
        {"frictris checkpoint 1", "frictris map 1", 0, FT_ERR_SYNTAX, 1, 1,
         "not a frictris checkpoint"},
        {"\ntap 4\n", "\ntap 5\n", 0, FT_ERR_SYNTAX, 0, 5, "corrupt"},
        {"\nsum ", "\nsum x", 0, FT_ERR_SYNTAX, 0, 1, "truncated: the last line"},
        {"program 1.3.0", "program 1.3.0-rc", 1, FT_ERR_SYNTAX, 2, 14, "digits and dots"},
        {"\nspec 1.2.0", "\nspeck 1.2.0", 1, FT_ERR_SYNTAX, 3, 1, "expected the line 'spec"},
        {"\ntap 4\n", "\ntap 4 4\n", 1, FT_ERR_SYNTAX, 4, 8, "'tap' takes 1 field"},
        {"\ntap 4\n", "\ntap  4\n", 1, FT_ERR_SYNTAX, 4, 5, "exactly one space"},
        {"\ntap 4\n", "\ntap 1000000000001\n", 1, FT_ERR_RANGE, 4, 5, "[0, 1000000000000]"},
        {"\nlast ", "\nlast nan", 1, FT_ERR_SYNTAX, 5, 6, "rho: expected a real"},
        {"\nrng ", "\nrng 9", 1, FT_ERR_RANGE, 6, 5, "index 9"},
        {"\nevery 2 60\n", "\nevery 2 4294967296\n", 1, FT_ERR_RANGE, 0, 9, "seconds"},
        {"\ntrace 123 fedcba9876543210\n", "\ntrace 123 FEDCBA9876543210\n", 1, FT_ERR_SYNTAX, 0,
         11, "lower-case hexadecimal"},
        {"\ntrace 123 fedcba9876543210\n", "\ntrace 123 fedcba98765432\n", 1, FT_ERR_SYNTAX, 0, 25,
         "16 lower-case hexadecimal digits, found 14"},
        {"\nscene 4\n", "\nscene 40\n", 1, FT_ERR_SYNTAX, 0, 1,
         "the scene ends before its lines do"},
        {"\nscene 4\n", "\nscene 3\n", 1, FT_ERR_SYNTAX, 0, 1, "expected the line 'map'"},
        {"\nseed = 3\n", "\nseed = 0\n", 1, FT_ERR_RANGE, 0, 0, "seed"},
        {"\nmap\n", "\nmapp\n", 1, FT_ERR_SYNTAX, 0, 1, "expected the line 'map'"},
        {"\nwidth 6\n", "\nwidth 7\n", 1, FT_ERR_SYNTAX, 0, 0, ""},
        /* R12's mu_pile in last exactly when the scene records it */
        {"\nrng ", " 0.5\nrng ", 1, FT_ERR_SYNTAX, 5, 1,
         "the last observation has 6 fields, the scene does not record mu_pile: it takes 5"},
        {"\nrng ", " 0.5 0.5\nrng ", 1, FT_ERR_SYNTAX, 5, 0, "'last' takes 5 or 6 fields, found 7"},
        {"\nrng ", " x\nrng ", 1, FT_ERR_SYNTAX, 5, 0, "mu_pile: expected a real"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        size_t n = 0;
        char *bad = edited(text, cases[k].from, cases[k].to, cases[k].resum, &n);
        ft_checkpoint c;
        ft_checkpoint_init(&c);
        ft_diag d;
        ft_error err = ft_checkpoint_parse(bad, n, "c.ckpt", &c, &d);
        ck_assert_msg(err == cases[k].code, "case %zu: %s (%d): %s:%zu:%zu: %s", k, cases[k].to,
                      err, d.file, d.line, d.column, d.text);
        if (cases[k].line != 0)
            ck_assert_msg(d.line == cases[k].line, "case %zu: line %zu", k, d.line);
        if (cases[k].column != 0)
            ck_assert_msg(d.column == cases[k].column, "case %zu: column %zu: %s", k, d.column,
                          d.text);
        ck_assert_msg(strstr(d.text, cases[k].says) != NULL, "case %zu: %s", k, d.text);
        ck_assert_str_eq(d.file, "c.ckpt");
        ft_checkpoint_clear(&c);
        free(bad);
    }
    /* a scene that records mu_pile needs it in last: 5 fields are refused,
     * 6 read back, and written again the same bytes */
    size_t n1 = 0, n2 = 0;
    char *a = edited(text, "\ntaps = 9\n", "\ntaps = 9\nrecord = rho,mu_pile\n", 0, &n1);
    char *b = edited(a, "\nscene 4\n", "\nscene 5\n", 1, &n2);
    ft_checkpoint pc;
    ft_checkpoint_init(&pc);
    ft_diag pd;
    ck_assert_int_eq(ft_checkpoint_parse(b, n2, "pc.ckpt", &pc, &pd), FT_ERR_SYNTAX);
    ck_assert_uint_eq(pd.line, 5);
    ck_assert_str_eq(pd.text,
                     "the last observation has 5 fields, the scene records mu_pile: it takes 6");
    ft_checkpoint_clear(&pc);
    free(a);
    /* (mu not recorded: 0; mu_pile a fraction of the 27 grains) */
    char *m = edited(b, " 0.16666666666666666 ", " 0 ", 0, &n1);
    a = edited(m, "\nrng ", " 0.037037037037037035\nrng ", 1, &n1);
    free(m);
    ft_checkpoint_init(&pc);
    ck_assert_msg(ft_checkpoint_parse(a, n1, "pc.ckpt", &pc, &pd) == FT_OK, "%zu:%zu: %s", pd.line,
                  pd.column, pd.text);
    ck_assert(pc.last.mu_pile == 1.0 / 27.0);
    ck_assert_uint_eq(pc.record, FT_REC_RHO | FT_REC_MU_PILE);
    writes_back(&pc, a, n1);
    ft_checkpoint_clear(&pc);
    free(a);
    free(b);
    /* cut anywhere: truncated or corrupt, never accepted */
    for (size_t cut = 0; cut < len; cut += 37) {
        ft_checkpoint c;
        ft_checkpoint_init(&c);
        ft_diag d;
        ck_assert_msg(ft_checkpoint_parse(text, cut, "c.ckpt", &c, &d) == FT_ERR_SYNTAX,
                      "cut at %zu accepted", cut);
        ft_checkpoint_clear(&c);
    }
    free(text);
}
END_TEST

/* c written and read back: the reader's code, and diag. */
static ft_error reread(const ft_checkpoint *c, ft_diag *d)
{
    size_t n = 0;
    char *text = written(c, &n);
    ft_checkpoint back;
    ft_checkpoint_init(&back);
    ft_error err = ft_checkpoint_parse(text, n, "v.ckpt", &back, d);
    ft_checkpoint_clear(&back);
    free(text);
    return err;
}

/* Section 11's "Validity": a checkpoint whose checksum is right but whose
 * meaning is impossible is refused by the reader, at the field (line,
 * column) the rule names. */
START_TEST(formats11_checkpoint_validity)
{
    size_t len = 0;
    char *text = checkpoint_text(&len);
    ft_checkpoint good;
    ft_checkpoint_init(&good);
    ft_diag d;
    ck_assert_int_eq(ft_checkpoint_parse(text, len, "c.ckpt", &good, &d), FT_OK);
    ck_assert_int_eq(reread(&good, &d), FT_OK);
    ck_assert_uint_gt(good.last.N, 0);
    enum { ZERO, INDEX0, COUNT, FEW, MU7, PHI, SEED, CASES };
    static const struct {
        ft_error code;
        size_t line;
        const char *says;
    } want[CASES] = {
        {FT_ERR_STATE, 7, "a state MT19937 never reaches"},
        {FT_ERR_RANGE, 6, "the generator's index 0: not in [1, 624]"},
        {FT_ERR_STATE, 6, "after n outputs it is n mod 624"},
        {FT_ERR_STATE, 6, "fewer than the"},
        {FT_ERR_RANGE, 5, "mu: not in [0, 1]"},
        {FT_ERR_STATE, 5, "phi: not a fraction of the N"},
        {FT_ERR_STATE, 7, "seeding of seed 3"},
    };
    for (int k = 0; k < CASES; k++) {
        ft_checkpoint c = good; /* its cfg and scene borrowed */
        switch (k) {
        case ZERO: memset(c.rng.words, 0, sizeof c.rng.words); break;
        case INDEX0: c.rng.index = 0; break;
        case COUNT: c.rng.count++; break;
        case FEW: c.last.t = c.scene.params.taps; break; /* 545 drawn: 27 grains draw more */
        case MU7: c.last.mu = 7.0; break;
        case PHI: c.last.phi = nextafter(c.last.phi, c.last.phi > 0.0 ? 0.0 : 1.0); break;
        case SEED:
            c.rng.count = 0;
            c.rng.index = FT_RNG_WORDS;
            break;
        }
        ft_error err = reread(&c, &d);
        ck_assert_msg(err == want[k].code, "case %d: %d: %s", k, err, d.text);
        ck_assert_msg(d.line == want[k].line, "case %d: line %zu: %s", k, d.line, d.text);
        ck_assert_msg(strstr(d.text, want[k].says) != NULL, "case %d: %s", k, d.text);
        ck_assert_str_eq(d.file, "v.ckpt");
    }
    /* the columns: mu is last's second field, the count rng's second */
    const char *ln = strstr(text, "\nlast ") + 1;
    size_t mu_column = (size_t)(strchr(ln + 5, ' ') + 1 - ln) + 1;
    ft_checkpoint c = good;
    c.last.mu = 7.0;
    ck_assert_int_eq(reread(&c, &d), FT_ERR_RANGE);
    ck_assert_uint_eq(d.column, mu_column);
    ln = strstr(text, "\nrng ") + 1;
    size_t count_column = (size_t)(strchr(ln + 4, ' ') + 1 - ln) + 1;
    c = good;
    c.rng.count++;
    ck_assert_int_eq(reread(&c, &d), FT_ERR_STATE);
    ck_assert_uint_eq(d.column, count_column);
    ft_checkpoint_clear(&good);
    free(text);
}
END_TEST

/* A trace's line against an observation (section 11's resume): the same
 * bytes as the writer's, or the first field that differs, named at its
 * column. */
START_TEST(formats11_trace_line_check)
{
    ft_obs o = {1000, 0.75, 0.125, 0.5, 0.25, 80, 0.0625};
    unsigned rec = FT_REC_ALL;
    char line[FT_TRACE_LINE_MAX];
    size_t n = ft_trace_format_line(rec, &o, line) - 1;
    ft_diag d;
    ck_assert_int_eq(ft_trace_line_check(rec, &o, line, n, &d), FT_OK);
    ck_assert_int_eq(ft_trace_line_check(rec, &o, line, n + 1, &d), FT_ERR_STATE); /* its LF */
    static const struct {
        const char *line, *says;
        size_t column;
    } cases[] = {
        {"999,0.75,0.125,0.5,0.25,80", "the line '999,0.75,0.125,0.5,0.25,', not tap 1000's", 1},
        {"1000,0.75,0.125,0.5,0.25,81", "tap 1000's line, whose N is 81, not the observation's 80",
         26},
        {"1000,0.75,0.125,0.50,0.25,80",
         "tap 1000's line, whose R is 0.50, not the observation's 0.5", 17},
        {"1000,0.75,0.125,0.5,0.25", "tap 1000's line, which has no N (5 columns, not 6)", 25},
        {"1000,0.75,0.125,0.5,0.25,80,0", "tap 1000's line, which has more than 6 columns", 28},
        {"", "the line '', not tap 1000's", 1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        ft_error err = ft_trace_line_check(rec, &o, cases[k].line, strlen(cases[k].line), &d);
        ck_assert_msg(err == FT_ERR_STATE, "case %zu accepted", k);
        ck_assert_str_eq(d.text, cases[k].says);
        ck_assert_msg(d.column == cases[k].column, "case %zu: column %zu", k, d.column);
    }
    /* only the columns recorded: mu_pile last, after N */
    rec = FT_REC_RHO | FT_REC_MU_PILE;
    ck_assert_int_eq(ft_trace_line_check(rec, &o, "1000,0.75,0.0625", 16, &d), FT_OK);
    ck_assert_int_eq(ft_trace_line_check(rec, &o, "1000,0.75,0.04", 14, &d), FT_ERR_STATE);
    ck_assert_str_eq(d.text,
                     "tap 1000's line, whose mu_pile is 0.04, not the observation's 0.0625");
    ck_assert_int_eq(ft_trace_line_check(rec, NULL, "", 0, &d), FT_ERR_ARG);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("io (FORMATS 0, 3, 4, 7, 8)");
    TCase *tc = tcase_create("io");
    tcase_add_test(tc, formats0_lines_end_with_lf);
    tcase_add_test(tc, formats0_printable_ascii_only);
    tcase_add_test(tc, formats1_key_value_lexer);
    tcase_add_test(tc, csv_fields_round_trip);
    tcase_add_test(tc, formats3_trace_round_trip_is_exact);
    tcase_add_test(tc, formats3_trace_refusals);
    tcase_add_test(tc, formats3_trace_reading_is_strict);
    tcase_add_test(tc, formats3_trace_read_in_pieces_is_read_whole);
    tcase_add_test(tc, formats0_one_number_grammar);
    tcase_add_test(tc, formats4_loads_dump_round_trip_is_exact);
    tcase_add_test(tc, formats4_loads_dump_refusals);
    tcase_add_test(tc, formats8_index_round_trip);
    tcase_add_test(tc, formats8_index_refusals_and_quoting);
    tcase_add_test(tc, formats8_paths_too_long_are_refused);
    tcase_add_test(tc, formats8_run_names_are_file_names);
    tcase_add_test(tc, R8_sweep_lists_rain_stop);
    tcase_add_test(tc, R12_mu_pile_trace_round_trip);
    tcase_add_test(tc, formats11_checkpoint_validity);
    tcase_add_test(tc, formats11_trace_line_check);
    tcase_add_test(tc, formats1_scene_owns_its_map_path);
    tcase_add_test(tc, formats7_draw_log_empty_box_and_u3_spelling);
    tcase_add_test(tc, formats11_checkpoint_round_trip);
    tcase_add_test(tc, formats11_checkpoint_refusals);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
