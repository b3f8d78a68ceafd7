/* test_conform.c - the conformance library's part of frictris conform
 * (FORMATS.md section 10): random scenes (deterministic per (seed, index),
 * valid, spread over the edges the section lists), their scene files read
 * back by frictris's own reader, the shrinking table, the rule areas, and
 * the first differing draw of two draw logs.  Seeds are fixed; a failing
 * scene prints its seed and index. */
#include "support.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The scene file of s read back by ft_scene_parse (its map by
 * ft_map_parse): the same parameters, bit for bit. */
static void check_scene_file(const ft_conform_scene *s, uint64_t index)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    ck_assert_int_eq(ft_conform_scene_write(s, "init.map", "a comment", f), FT_OK);
    fclose(f);
    ft_scene sc;
    ft_scene_init(&sc);
    ft_diag d;
    ck_assert_msg(ft_scene_parse(&sc, text, len, "scene", NULL, NULL, &d) == FT_OK,
                  "scene %llu: %s", (unsigned long long)index, d.text);
    const ft_params *p = &sc.params;
    ck_assert_int_eq(memcmp(&p->w_c, &s->w_c, sizeof p->w_c), 0);
    ck_assert_int_eq(memcmp(&p->q, &s->q, sizeof p->q), 0);
    ck_assert_int_eq(memcmp(&p->p_up, &s->p_up, sizeof p->p_up), 0);
    ck_assert_uint_eq(p->seed, s->seed);
    ck_assert_uint_eq(p->taps, s->taps);
    ck_assert_uint_eq(p->max_grains, s->max_grains);
    ck_assert_uint_eq(p->record, s->record);
    ck_assert_int_eq(p->schedule == FT_SCHEDULE_MOVE, s->move);
    if (s->init == FT_CONFORM_MAP) {
        ck_assert_int_eq(p->init, FT_INIT_MAP);
        ck_assert_str_eq(sc.init_map, "init.map");
        ft_config *cfg = NULL;
        ck_assert_msg(ft_map_parse(s->map, strlen(s->map), "init.map", &cfg, &d) == FT_OK,
                      "scene %llu: %s", (unsigned long long)index, d.text);
        ck_assert_int_eq(ft_config_width(cfg), s->width);
        ck_assert_int_eq(ft_config_height(cfg), s->height);
        ft_config_free(cfg);
    } else {
        ck_assert_int_eq(p->init, s->init == FT_CONFORM_GROUND ? FT_INIT_GROUND : FT_INIT_RAIN);
        ck_assert_int_eq(p->width, s->width);
        ck_assert_int_eq(p->height, s->height);
    }
    ck_assert_int_eq(ft_params_check(p, &d), FT_OK);
    ft_scene_clear(&sc);
    free(text);
}

START_TEST(random_scenes_are_valid_reproducible_and_spread)
{
    enum { N = 3000 };
    unsigned seen = 0;
    for (uint64_t i = 0; i < N; i++) {
        ft_conform_scene s, again;
        ck_assert_int_eq(ft_conform_scene_random(7, i, &s), FT_OK);
        ck_assert_int_eq(ft_conform_scene_random(7, i, &again), FT_OK);
        ck_assert_msg(s.width == again.width && s.height == again.height && s.seed == again.seed &&
                          s.taps == again.taps && (s.map == NULL) == (again.map == NULL) &&
                          (s.map == NULL || strcmp(s.map, again.map) == 0),
                      "scene %llu of seed 7 is not reproducible", (unsigned long long)i);
        ck_assert(s.width >= 2 && s.width <= 60 && s.height >= 1 && s.height <= 60);
        ck_assert(!s.move || s.width * s.height <= 400);
        ck_assert(s.max_grains == FT_NO_CAP || s.init == FT_CONFORM_RAIN);
        check_scene_file(&s, i);
        const bool edges[17] = {s.width == 2,
                                s.height == 1,
                                s.move != 0,
                                isinf(s.w_c) != 0,
                                s.w_c == 0,
                                s.q == 0,
                                s.q == 1,
                                s.p_up == 0,
                                s.p_up == 1,
                                s.init == FT_CONFORM_GROUND,
                                s.init == FT_CONFORM_MAP,
                                s.max_grains != FT_NO_CAP,
                                s.record == 0,
                                s.record != 0 && s.record != FT_REC_ALL,
                                s.taps == 0,
                                s.width * s.height > 2500,
                                s.q > 0 && s.q < 1 && s.q != 0.5};
        for (unsigned k = 0; k < 17; k++)
            seen |= (unsigned)edges[k] << k;
        ft_conform_scene_clear(&s);
        ft_conform_scene_clear(&again);
    }
    ck_assert_uint_eq(seen, (1u << 17) - 1); /* every edge of FORMATS.md 10, in 3000 scenes */
    /* another seed, another stream; the index alone does not decide */
    ft_conform_scene a, b;
    ck_assert_int_eq(ft_conform_scene_random(7, 5, &a), FT_OK);
    ck_assert_int_eq(ft_conform_scene_random(8, 5, &b), FT_OK);
    ck_assert(a.seed != b.seed);
    ft_conform_scene_clear(&a);
    ft_conform_scene_clear(&b);
}
END_TEST

/* Every candidate of the table differs from s, is valid, and a map stays
 * a map of the candidate's box. */
START_TEST(shrink_candidates_are_simpler_and_valid)
{
    for (uint64_t i = 0; i < 400; i++) {
        ft_conform_scene s;
        ck_assert_int_eq(ft_conform_scene_random(3, i, &s), FT_OK);
        size_t applied = 0;
        for (size_t k = 0;; k++) {
            ft_conform_scene c;
            int r = ft_conform_shrink(&s, s.taps > 2 ? 2 : UINT64_MAX, k, &c);
            ck_assert_int_ge(r, 0);
            if (r == 0)
                break;
            if (r == 2)
                continue;
            applied++;
            ck_assert_msg(
                c.taps < s.taps || c.width < s.width || c.height < s.height || c.init != s.init ||
                    c.max_grains != s.max_grains || c.move != s.move || c.record != s.record ||
                    memcmp(&c.w_c, &s.w_c, sizeof c.w_c) != 0 || c.q != s.q || c.p_up != s.p_up ||
                    c.seed != s.seed,
                "scene %llu of seed 3: candidate %zu changes nothing", (unsigned long long)i, k);
            ck_assert(c.taps <= s.taps && c.width <= s.width && c.height <= s.height);
            if (k == 0)
                ck_assert_uint_eq(c.taps, 2); /* the first tap that differed */
            check_scene_file(&c, i);
            ft_conform_scene_clear(&c);
        }
        ck_assert_uint_gt(applied, 0);
        ft_conform_scene_clear(&s);
    }
}
END_TEST

/* A map cropped to a smaller box keeps the grains of that box. */
START_TEST(shrink_crops_a_map)
{
    ft_conform_scene s;
    memset(&s, 0, sizeof s);
    s.width = 3;
    s.height = 3;
    s.w_c = 12;
    s.q = s.p_up = 0.5;
    s.seed = 1;
    s.taps = 4;
    s.init = FT_CONFORM_MAP;
    s.max_grains = FT_NO_CAP;
    s.record = FT_REC_ALL;
    s.map = strdup("frictris-map 1\nwidth 3\nheight 3\n/ \\ /\n \\ /\n/ / \\\n");
    ft_conform_scene c;
    ck_assert_int_eq(ft_conform_shrink(&s, UINT64_MAX, 4, &c), 1); /* H / 2 */
    ck_assert_str_eq(c.map, "frictris-map 1\nwidth 3\nheight 1\n/ / \\\n");
    ft_conform_scene_clear(&c);
    ck_assert_int_eq(ft_conform_shrink(&s, UINT64_MAX, 7, &c), 1); /* L - 1 */
    ck_assert_str_eq(c.map, "frictris-map 1\nwidth 2\nheight 3\n/ \\\n \\\n/ /\n");
    ft_conform_scene_clear(&c);
    ck_assert_int_eq(ft_conform_shrink(&s, UINT64_MAX, 8, &c), 1); /* a map -> ground */
    ck_assert_int_eq(c.init, FT_CONFORM_GROUND);
    ck_assert_ptr_null(c.map);
    ft_conform_scene_clear(&c);
    ck_assert_int_eq(ft_conform_shrink(&s, UINT64_MAX, 0, &c), 2); /* no tap known */
    ck_assert_int_eq(ft_conform_shrink(&s, UINT64_MAX, 1000, &c), 0);
    ft_conform_scene_clear(&s);
}
END_TEST

START_TEST(areas_of_rules)
{
    ft_verdict v;
    memset(&v, 0, sizeof v);
    static const struct {
        const char *rule;
        ft_area area;
    } cases[] = {
        {"R6 (the raw stream and its primitives)", FT_AREA_R6},
        {"R8 (rain: the site I(n), then the orientation coin) with R6's primitives", FT_AREA_R7_R8},
        {"R7 (a coin only when both DL and DR are admissible)", FT_AREA_R7_R8},
        {"the initial packing's grain count: R8 (rain), R5 (ground) or the map", FT_AREA_R7_R8},
        {"R10: a wall is effective only for a frozen grain (load >= w_c)", FT_AREA_R9_R10},
        {"R9 (obstacles) and R10", FT_AREA_R9_R10},
        {"R11(c): I(N), u1, u2, u3 for every step, frozen or not", FT_AREA_R11_R13},
        {"R12: mu(0) = 0", FT_AREA_R11_R13},
        {"FORMATS section 3: t, then the recorded columns", FT_AREA_FORMATS},
        {"the scene's width and height (R1)", FT_AREA_R9_R10},
        {"FORMATS section 2 (and R3 for the configuration)", FT_AREA_FORMATS},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        snprintf(v.rule, sizeof v.rule, "%s", cases[i].rule);
        ck_assert_msg(ft_area_of_verdict(&v) == cases[i].area, "%s", cases[i].rule);
    }
    snprintf(v.note, sizeof v.note, "format only");
    ck_assert_int_eq(ft_area_of_verdict(&v), FT_AREA_FORMATS);
    ck_assert_str_eq(ft_area_name(FT_AREA_R7_R8), "R7-R8");
    ck_assert_str_eq(ft_area_name(FT_AREA_COUNT), "?");
    snprintf(v.where, sizeof v.where, "t = 17, column mu");
    ck_assert_uint_eq(ft_verdict_tap(&v), 17);
    snprintf(v.where, sizeof v.where, "site (x = 4, y = 2)");
    ck_assert_uint_eq(ft_verdict_tap(&v), UINT64_MAX);
}
END_TEST

static ft_verify_file F(const char *text) { return (ft_verify_file){"f", text, strlen(text)}; }

START_TEST(first_differing_draw)
{
    const char *head = "# comment\nD 0 5 I(3) rain-site 0 0 0 -> k=0 x=0\n"
                       "E place 0 -> 0 1 A\nD 1 7 U u1 2 4 1 -> up\n";
    char buf[1024], a[512], b[512];
    ft_verify_file e = F(head);
    ck_assert_uint_eq(ft_conform_first_draw(&e, &e, buf, sizeof buf), UINT64_MAX);
    ck_assert_str_eq(buf, "the draw logs agree (3 records)");
    /* a D record differs: it is the draw */
    snprintf(a, sizeof a, "%sD 2 9 U u2 2 4 1 -> left\n", head);
    snprintf(b, sizeof b, "%sD 2 9 U u2 2 4 1 -> right\n", head);
    ft_verify_file x = F(a), y = F(b);
    ck_assert_uint_eq(ft_conform_first_draw(&x, &y, buf, sizeof buf), 2);
    ck_assert_str_eq(buf, "record 3, the draw u2 of grain 1, tap 2, step 4 (raw output 2): "
                          "expected `D 2 9 U u2 2 4 1 -> left`, actual `D 2 9 U u2 2 4 1 -> "
                          "right`");
    /* an E record differs: the draw before it is named */
    snprintf(a, sizeof a, "%sE move 1 -> 2 2 A\n", head);
    snprintf(b, sizeof b, "%sE turn 1 -> 0 1 B\n", head);
    x = F(a);
    y = F(b);
    ck_assert_uint_eq(ft_conform_first_draw(&x, &y, buf, sizeof buf), 2);
    ck_assert_str_eq(buf, "record 3, the change after the draw u1 of grain 1, tap 2, step 4 "
                          "(raw output 1): expected `E move 1 -> 2 2 A`, actual `E turn 1 -> 0 1 "
                          "B`");
    /* a change against a draw: the draw both agree on before it */
    snprintf(a, sizeof a, "%sE turn 1 -> 0 1 B\n", head);
    snprintf(b, sizeof b, "%sD 2 9 I(4) pick 2 5 -1 -> grain 3\n", head);
    x = F(a);
    y = F(b);
    ck_assert_uint_eq(ft_conform_first_draw(&x, &y, buf, sizeof buf), 2);
    ck_assert_str_eq(buf, "record 3, the change after the draw u1 of grain 1, tap 2, step 4 "
                          "(raw output 1): expected `E turn 1 -> 0 1 B`, actual `D 2 9 I(4) pick "
                          "2 5 -1 -> grain 3`");
    /* one log ends first; a pick names no grain */
    snprintf(a, sizeof a, "%sD 2 9 I(4) pick 3 0 -1 -> grain 2\n", head);
    x = F(a);
    ck_assert_uint_eq(ft_conform_first_draw(&x, &e, buf, sizeof buf), 3);
    ck_assert_str_eq(buf, "record 3, the draw pick, tap 3, step 0 (raw output 2): expected `D 2 "
                          "9 I(4) pick 3 0 -1 -> grain 2`, actual `(end of the log)`");
    /* before any draw */
    x = F("E sweep\n");
    y = F("E place 0 -> 0 0 A\n");
    ck_assert_uint_eq(ft_conform_first_draw(&x, &y, buf, sizeof buf), 0);
    ck_assert_str_eq(buf, "record 0, before the first draw: expected `E sweep`, actual `E place 0 "
                          "-> 0 0 A`");
}
END_TEST

/* A draw log that departs at a change names the rule of that change, and
 * so the area of conform's table. */
START_TEST(areas_of_changes_in_draw_logs)
{
    static const struct {
        const char *expected, *actual;
        ft_area area;
    } cases[] = {
        {"E turn 1 -> 2 0 B\n", "D 11 1475200816 I(3) pick 1 1 -1 -> grain 1\n", FT_AREA_R11_R13},
        {"E move 1 -> 2 2 A\n", "E sweep\n", FT_AREA_R11_R13},
        {"E sweep\n", "E fall 0 -> 1 1 B\n", FT_AREA_R11_R13},
        {"E fall 0 -> 1 1 B\n", "E fall 0 -> 3 1 B\n", FT_AREA_R7_R8},
        {"E place 0 -> 0 2 B\n", "E place 0 -> 2 2 B\n", FT_AREA_R7_R8},
        {"D 0 5 coin fall 0 0 0 -> DL\n", "D 0 5 coin fall 0 0 0 -> DR\n", FT_AREA_R7_R8},
        {"D 0 5 U u3 1 0 2 -> no turn\n", "D 0 5 U u3 1 0 2 -> turn if 3 free and admissible\n",
         FT_AREA_R11_R13},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        ft_verify_file e = F(cases[i].expected), a = F(cases[i].actual);
        ft_verdict v;
        memset(&v, 0, sizeof v);
        ck_assert_int_eq(ft_verify_draws(&e, &a, &v), FT_OK);
        ck_assert_int_eq(v.pass, 0);
        ck_assert_msg(ft_area_of_verdict(&v) == cases[i].area, "%s: %s", cases[i].expected, v.rule);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("conform");
    TCase *tc = tcase_create("conform");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, random_scenes_are_valid_reproducible_and_spread);
    tcase_add_test(tc, shrink_candidates_are_simpler_and_valid);
    tcase_add_test(tc, shrink_crops_a_map);
    tcase_add_test(tc, areas_of_rules);
    tcase_add_test(tc, first_differing_draw);
    tcase_add_test(tc, areas_of_changes_in_draw_logs);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
