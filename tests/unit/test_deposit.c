/* test_deposit.c - R7 (fall) and R8 (rain), draw for draw.  Expected draws
 * are replayed on a second stream with the same seed, following the rule
 * text, so that the test checks which draws happen and in what order. */
#include "support.h"

#include <stdlib.h>
#include <string.h>

START_TEST(R7_fall_single_choice_draws_nothing_then_coin_on_choice)
{
    /* L = 3, H = 3; A at (2,2), A at (0,0).  DL of (2,2) is (1,1), whose
     * A-axis neighbour (0,0) is A: closed.  DR (3,1) is open: the grain moves
     * there without a draw.  From (3,1) both (2,0) and (4,0) are open: one
     * coin decides (DL if raw < 2^31). */
    for (uint32_t seed = 1; seed <= 40; seed++) {
        ft_config *cfg = ts_rows(3, 3, ". / .", " . .", "/ . .");
        ft_rng *rng = NULL, *replay = NULL;
        ck_assert_int_eq(ft_rng_new(seed, &rng), FT_OK);
        ck_assert_int_eq(ft_rng_new(seed, &replay), FT_OK);
        ts_hook_state st = {.expected_n = 2};
        size_t g = (size_t)ft_config_grain_at(cfg, 2, 2);
        size_t moves = ft_deposit_fall(cfg, g, rng, ts_check_hook, &st);
        ck_assert_uint_eq(moves, 2);
        ck_assert_uint_eq(st.falls, 2);
        ck_assert_msg(st.failure == NULL, "%s", st.detail);
        ck_assert_uint_eq(ft_rng_count(rng), 1);
        int32_t expect_x = ft_rng_raw(replay) < 2147483648u ? 2 : 4;
        ft_grain gr = ft_config_grain(cfg, g);
        ck_assert_msg(gr.x == expect_x && gr.y == 0, "seed %u: landed at (%d,%d)", seed, gr.x,
                      gr.y);
        ck_assert_int_eq(ft_config_stable(cfg, gr.x, gr.y), 1);
        ft_rng_free(rng);
        ft_rng_free(replay);
        ft_config_free(cfg);
    }
}
END_TEST

START_TEST(R7_fall_blocked_grain_stays)
{
    /* The worked example is relaxed: no grain moves and nothing is drawn. */
    ft_config *cfg = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    ft_rng *rng = NULL;
    ck_assert_int_eq(ft_rng_new(1, &rng), FT_OK);
    for (size_t i = 0; i < ft_config_grain_count(cfg); i++)
        ck_assert_uint_eq(ft_deposit_fall(cfg, i, rng, NULL, NULL), 0);
    ck_assert_uint_eq(ft_rng_count(rng), 0);
    ft_rng_free(rng);
    ft_config_free(cfg);
}
END_TEST

START_TEST(R7_fall_ignores_other_orientation_and_keeps_own)
{
    /* A B grain at (2,2) above an A at (0,0): for a B, (1,1)'s B-axis
     * neighbours are (0,2) and (2,0); the A at (0,0) does not matter.  Both
     * (1,1) and (3,1) are open: a coin. */
    ft_config *cfg = ts_rows(3, 3, ". \\ .", " . .", "/ . .");
    ft_rng *rng = NULL;
    ck_assert_int_eq(ft_rng_new(5, &rng), FT_OK);
    size_t g = (size_t)ft_config_grain_at(cfg, 2, 2);
    (void)ft_deposit_fall(cfg, g, rng, NULL, NULL);
    ft_grain gr = ft_config_grain(cfg, g);
    ck_assert_int_eq(gr.o, FT_B);
    ck_assert_int_eq(ft_config_stable(cfg, gr.x, gr.y), 1);
    ck_assert_uint_ge(ft_rng_count(rng), 1);
    ft_rng_free(rng);
    ft_config_free(cfg);
}
END_TEST

/* R8 replayed from the rule text for H = 1 (no falls): k = I(L), then
 * o = coin ? A : B, place if the site is empty. */
START_TEST(R8_rain_draw_order_H1)
{
    for (uint32_t seed = 1; seed <= 30; seed++) {
        int32_t L = 2 + (int32_t)(seed % 5);
        ft_config *cfg = NULL;
        ft_rng *rng = NULL, *replay = NULL;
        ck_assert_int_eq(ft_config_new(L, 1, &cfg), FT_OK);
        ck_assert_int_eq(ft_rng_new(seed, &rng), FT_OK);
        ck_assert_int_eq(ft_rng_new(seed, &replay), FT_OK);
        ck_assert_int_eq(ft_deposit_rain(cfg, FT_NO_CAP, rng, NULL, NULL), FT_OK);
        /* Replay. */
        int filled[16] = {0}, orient[16] = {0}, n = 0;
        while (n < L) {
            uint32_t k = ft_rng_index(replay, (uint32_t)L);
            int a = ft_rng_coin(replay);
            if (!filled[k]) {
                filled[k] = 1;
                orient[k] = a ? FT_A : FT_B;
                n++;
            }
        }
        ck_assert_uint_eq(ft_rng_count(rng), ft_rng_count(replay));
        ck_assert_uint_eq(ft_config_grain_count(cfg), (size_t)L);
        for (int32_t k = 0; k < L; k++)
            ck_assert_msg(ft_config_cell(cfg, 2 * k, 0) ==
                              (orient[k] == FT_A ? FT_CELL_A : FT_CELL_B),
                          "seed %u site %d", seed, k);
        ft_rng_free(rng);
        ft_rng_free(replay);
        ft_config_free(cfg);
    }
}
END_TEST

START_TEST(R8_rain_cap_and_zero)
{
    /* With either rain_stop: the cap is tested before any draw, and a rain
     * capped before its first rejection draws the same with both. */
    uint64_t raws[FT_RAIN_STOP_COUNT];
    for (int stop = 0; stop < FT_RAIN_STOP_COUNT; stop++) {
        ft_config *cfg = NULL;
        ft_rng *rng = NULL;
        ck_assert_int_eq(ft_config_new(10, 10, &cfg), FT_OK);
        ck_assert_int_eq(ft_rng_new(3, &rng), FT_OK);
        ck_assert_int_eq(ft_deposit_rain_until(cfg, 0, (ft_rain_stop)stop, rng, NULL, NULL), FT_OK);
        ck_assert_uint_eq(ft_config_grain_count(cfg), 0);
        ck_assert_uint_eq(ft_rng_count(rng), 0); /* the cap test comes before any draw */
        ck_assert_int_eq(ft_deposit_rain_until(cfg, 17, (ft_rain_stop)stop, rng, NULL, NULL),
                         FT_OK);
        ck_assert_uint_eq(ft_config_grain_count(cfg), 17); /* no drop rejected this early */
        ck_assert_uint_eq(ft_config_unstable_count(cfg), 0);
        raws[stop] = ft_rng_count(rng);
        ft_rng_free(rng);
        ft_config_free(cfg);
    }
    ck_assert_uint_eq(raws[FT_RAIN_FULL], raws[FT_RAIN_FIRST_REJECT]); /* no 18th drop drawn */
}
END_TEST

START_TEST(R8_rain_ends_relaxed_saturated_and_valid)
{
    for (uint32_t seed = 1; seed <= 60; seed++) {
        int32_t L = 2 + (int32_t)(seed % 13), H = 1 + (int32_t)((seed * 7) % 17);
        ft_config *cfg = NULL;
        ft_rng *rng = NULL;
        ck_assert_int_eq(ft_config_new(L, H, &cfg), FT_OK);
        ck_assert_int_eq(ft_rng_new(seed, &rng), FT_OK);
        ts_hook_state st = {.expected_n = SIZE_MAX};
        ck_assert_int_eq(ft_deposit_rain(cfg, FT_NO_CAP, rng, ts_check_hook, &st), FT_OK);
        ck_assert_msg(st.failure == NULL, "seed %u: %s", seed, st.detail);
        ck_assert_uint_eq(st.places, ft_config_grain_count(cfg));
        ck_assert_msg(ft_config_unstable_count(cfg) == 0, "seed %u: rain left unstable grains",
                      seed);
        for (int32_t x = (H - 1) & 1; x <= 2 * L - 2; x += 2)
            ck_assert_msg(!ft_config_admissible(cfg, x, H - 1, FT_A, -1) &&
                              !ft_config_admissible(cfg, x, H - 1, FT_B, -1),
                          "seed %u: top row still admits a grain", seed);
        ft_rng_free(rng);
        ft_config_free(cfg);
    }
}
END_TEST

START_TEST(R8_rain_fill_fraction_plausible)
{
    /* The rain of L = H = 40 fills 0.74-0.77 of the box for seeds 1-5 (the
     * exact packings are pinned by tests/reference/); a change of rule would
     * move the fill fraction far outside [0.6, 0.9]. */
    for (uint32_t seed = 1; seed <= 5; seed++) {
        ft_config *cfg = NULL;
        ft_rng *rng = NULL;
        ck_assert_int_eq(ft_config_new(40, 40, &cfg), FT_OK);
        ck_assert_int_eq(ft_rng_new(seed, &rng), FT_OK);
        ck_assert_int_eq(ft_deposit_rain(cfg, FT_NO_CAP, rng, NULL, NULL), FT_OK);
        double fill = (double)ft_config_grain_count(cfg) / (double)ft_config_site_count(cfg);
        ck_assert_msg(fill > 0.6 && fill < 0.9, "seed %u: fill %g", seed, fill);
        ft_rng_free(rng);
        ft_config_free(cfg);
    }
}
END_TEST

START_TEST(R8_rain_first_reject_stops_at_the_first_rejected_drop)
{
    /* rain_stop = first_reject replayed from R8's text on a second stream:
     * k = I(sites of the top row), then the coin; a drop that is not
     * admissible ends the rain, its two draws spent (the raw outputs
     * counted); an admissible one is placed and falls (R7).  The packing is
     * relaxed, and it is the full rain's capped at the same N (the same
     * drops, none rejected before the last). */
    size_t rejected_last = 0;
    for (uint32_t seed = 1; seed <= 60; seed++) {
        int32_t L = 2 + (int32_t)(seed % 13), H = 1 + (int32_t)((seed * 7) % 17);
        ft_config *cfg = NULL, *replay = NULL, *capped = NULL;
        ft_rng *rng = NULL, *rr = NULL, *rc = NULL;
        ck_assert_int_eq(ft_config_new(L, H, &cfg), FT_OK);
        ck_assert_int_eq(ft_config_new(L, H, &replay), FT_OK);
        ck_assert_int_eq(ft_config_new(L, H, &capped), FT_OK);
        ck_assert_int_eq(ft_rng_new(seed, &rng), FT_OK);
        ck_assert_int_eq(ft_rng_new(seed, &rr), FT_OK);
        ck_assert_int_eq(ft_rng_new(seed, &rc), FT_OK);
        ts_hook_state st = {.expected_n = SIZE_MAX};
        ck_assert_int_eq(
            ft_deposit_rain_until(cfg, FT_NO_CAP, FT_RAIN_FIRST_REJECT, rng, ts_check_hook, &st),
            FT_OK);
        ck_assert_msg(st.failure == NULL, "seed %u: %s", seed, st.detail);
        int32_t y = H - 1;
        uint32_t row = (uint32_t)ft_config_row_sites(replay, y);
        for (;;) {
            int open = 0;
            for (int32_t x = y & 1; x <= 2 * L - 2; x += 2)
                open += ft_config_admissible(replay, x, y, FT_A, -1) +
                        ft_config_admissible(replay, x, y, FT_B, -1);
            if (open == 0)
                break; /* the full box's test comes first */
            int32_t x = 2 * (int32_t)ft_rng_index(rr, row) + (y & 1);
            ft_orient o = ft_rng_coin(rr) ? FT_A : FT_B;
            if (!ft_config_admissible(replay, x, y, o, -1)) {
                rejected_last++;
                break; /* first_reject: after the drop's two draws */
            }
            (void)ft_config_place_unchecked(replay, x, y, o);
            (void)ft_deposit_fall(replay, ft_config_grain_count(replay) - 1, rr, NULL, NULL);
        }
        ck_assert_uint_eq(ft_rng_count(rng), ft_rng_count(rr));
        char *a = ts_map_text(cfg), *b = ts_map_text(replay);
        ck_assert_msg(strcmp(a, b) == 0, "seed %u: the packing differs\n%s\n%s", seed, a, b);
        ck_assert_uint_eq(ft_config_unstable_count(cfg), 0);
        size_t n = ft_config_grain_count(cfg);
        ck_assert_int_eq(ft_deposit_rain(capped, n, rc, NULL, NULL), FT_OK);
        char *c = ts_map_text(capped);
        ck_assert_msg(strcmp(a, c) == 0, "seed %u: not the full rain's first %zu grains", seed, n);
        ck_assert_uint_le(ft_rng_count(rc), ft_rng_count(rng));
        free(a);
        free(b);
        free(c);
        ft_rng_free(rng);
        ft_rng_free(rr);
        ft_rng_free(rc);
        ft_config_free(cfg);
        ft_config_free(replay);
        ft_config_free(capped);
    }
    ck_assert_uint_gt(rejected_last, 40); /* most rains end at a rejected drop */
}
END_TEST

START_TEST(R8_rain_first_reject_full_row_test_comes_first)
{
    /* L = 2, H = 1: the second drop is rejected (the first grain's site) and
     * ends the rain, or fills the row, and then the full row's test ends
     * it before any draw: two drops of two draws each either way. */
    size_t full = 0, one = 0;
    for (uint32_t seed = 1; seed <= 40; seed++) {
        ft_config *cfg = NULL;
        ft_rng *rng = NULL;
        ck_assert_int_eq(ft_config_new(2, 1, &cfg), FT_OK);
        ck_assert_int_eq(ft_rng_new(seed, &rng), FT_OK);
        ck_assert_int_eq(
            ft_deposit_rain_until(cfg, FT_NO_CAP, FT_RAIN_FIRST_REJECT, rng, NULL, NULL), FT_OK);
        size_t n = ft_config_grain_count(cfg);
        ck_assert_msg((n == 1 || n == 2) && ft_rng_count(rng) == 4, "seed %u: N %zu, %llu raws",
                      seed, n, (unsigned long long)ft_rng_count(rng));
        full += n == 2;
        one += n == 1;
        ft_rng_free(rng);
        ft_config_free(cfg);
    }
    ck_assert_uint_gt(full, 5);
    ck_assert_uint_gt(one, 5);
}
END_TEST

START_TEST(R8_rain_first_reject_packs_looser)
{
    /* L = H = 40, seeds 1-10: the full rain fills 0.74-0.77 of the 1580
     * sites, first_reject about 0.65 (0.653 over seeds 1-3, measured by
     * an independent implementation too).  One seed's fill varies by about
     * 0.01 (seeds 1-3: 0.646-0.657), so the mean of ten lies within 0.01 of
     * 0.65 in practice; the bounds [0.6, 0.7] allow five times that, and
     * still separate the two readings (0.75 against 0.65) and catch a rule
     * that stops early (a rejection in the first rows) or never. */
    double sum_full = 0.0, sum_first = 0.0;
    for (uint32_t seed = 1; seed <= 10; seed++) {
        for (int stop = 0; stop < FT_RAIN_STOP_COUNT; stop++) {
            ft_config *cfg = NULL;
            ft_rng *rng = NULL;
            ck_assert_int_eq(ft_config_new(40, 40, &cfg), FT_OK);
            ck_assert_int_eq(ft_rng_new(seed, &rng), FT_OK);
            ck_assert_int_eq(
                ft_deposit_rain_until(cfg, FT_NO_CAP, (ft_rain_stop)stop, rng, NULL, NULL), FT_OK);
            double fill = (double)ft_config_grain_count(cfg) / (double)ft_config_site_count(cfg);
            *(stop == FT_RAIN_FULL ? &sum_full : &sum_first) += fill;
            ck_assert_uint_eq(ft_config_unstable_count(cfg), 0); /* relaxed either way */
            ft_rng_free(rng);
            ft_config_free(cfg);
        }
    }
    ck_assert_msg(sum_first / 10 > 0.6 && sum_first / 10 < 0.7, "first_reject: mean fill %g",
                  sum_first / 10);
    ck_assert_msg(sum_full / 10 > 0.72 && sum_full / 10 < 0.78, "full: mean fill %g",
                  sum_full / 10);
}
END_TEST

START_TEST(R8_rain_stop_names)
{
    ck_assert_str_eq(ft_rain_stop_name(FT_RAIN_FULL), "full");
    ck_assert_str_eq(ft_rain_stop_name(FT_RAIN_FIRST_REJECT), "first_reject");
    ck_assert_str_eq(ft_rain_stop_name((ft_rain_stop)FT_RAIN_STOP_COUNT), "?");
    ft_params p;
    ft_params_init(&p);
    ck_assert_int_eq(p.rain_stop, FT_RAIN_FULL); /* the default */
    p.rain_stop = (ft_rain_stop)FT_RAIN_STOP_COUNT;
    ck_assert_int_eq(ft_params_check(&p, NULL), FT_ERR_RANGE);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("deposit (R7-R8)");
    TCase *tc = tcase_create("R7-R8");
    tcase_add_test(tc, R7_fall_single_choice_draws_nothing_then_coin_on_choice);
    tcase_add_test(tc, R7_fall_blocked_grain_stays);
    tcase_add_test(tc, R7_fall_ignores_other_orientation_and_keeps_own);
    tcase_add_test(tc, R8_rain_draw_order_H1);
    tcase_add_test(tc, R8_rain_cap_and_zero);
    tcase_add_test(tc, R8_rain_ends_relaxed_saturated_and_valid);
    tcase_add_test(tc, R8_rain_fill_fraction_plausible);
    tcase_add_test(tc, R8_rain_first_reject_stops_at_the_first_rejected_drop);
    tcase_add_test(tc, R8_rain_first_reject_full_row_test_comes_first);
    tcase_add_test(tc, R8_rain_first_reject_packs_looser);
    tcase_add_test(tc, R8_rain_stop_names);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
