/* test_deposit.c - R7 (fall) and R8 (rain), draw for draw.  Expected draws
 * are replayed on a second stream with the same seed, following the rule
 * text, so that the test checks which draws happen and in what order. */
#include "support.h"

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
    ft_config *cfg = NULL;
    ft_rng *rng = NULL;
    ck_assert_int_eq(ft_config_new(10, 10, &cfg), FT_OK);
    ck_assert_int_eq(ft_rng_new(3, &rng), FT_OK);
    ck_assert_int_eq(ft_deposit_rain(cfg, 0, rng, NULL, NULL), FT_OK);
    ck_assert_uint_eq(ft_config_grain_count(cfg), 0);
    ck_assert_uint_eq(ft_rng_count(rng), 0); /* the cap test comes before any draw */
    ck_assert_int_eq(ft_deposit_rain(cfg, 17, rng, NULL, NULL), FT_OK);
    ck_assert_uint_eq(ft_config_grain_count(cfg), 17);
    ck_assert_uint_eq(ft_config_unstable_count(cfg), 0);
    ft_rng_free(rng);
    ft_config_free(cfg);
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
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
