/* test_tap.c - R11 (taps), R12 (observables), R13 (Tetris limit) on small
 * cases whose draws are replayed by hand from the rule text. */
#include "support.h"

#include <math.h>
#include <string.h>

static ft_params scene_of(int32_t L, int32_t H, double w_c, uint32_t seed)
{
    ft_params sc;
    ft_params_init(&sc);
    sc.width = L;
    sc.height = H;
    sc.w_c = w_c;
    sc.seed = seed;
    return sc;
}

START_TEST(R11c_single_grain_turns_on_u3_corner_is_free)
{
    /* L = 2, H = 1, one grain (max_grains = 1).  A tap: I(1), u1, u2, u3.
     * No target is a site (H = 1), so the grain never moves; all 4
     * neighbour positions lie outside the box and count as free, and the
     * other orientation is admissible (its axis neighbours are outside), so
     * it turns exactly when u3 < 0.5.  mu is then 1 (it is in the region). */
    for (uint32_t seed = 1; seed <= 25; seed++) {
        ft_params sc = scene_of(2, 1, INFINITY, seed);
        sc.max_grains = 1;
        ft_sim *sim = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
        ft_rng *replay = NULL;
        ck_assert_int_eq(ft_rng_new(seed, &replay), FT_OK);
        (void)ft_rng_index(replay, 2); /* rain: the site */
        (void)ft_rng_coin(replay);     /* rain: the orientation */
        for (int t = 1; t <= 6; t++) {
            ft_grain before = ft_config_grain(ft_sim_config(sim), 0);
            ft_sim_tap(sim);
            (void)ft_rng_index(replay, 1);
            (void)ft_rng_uniform(replay);
            (void)ft_rng_uniform(replay);
            int turns = ft_rng_uniform(replay) < 0.5;
            ft_grain after = ft_config_grain(ft_sim_config(sim), 0);
            ck_assert_int_eq(after.x, before.x);
            ck_assert_msg((after.o != before.o) == turns, "seed %u tap %d", seed, t);
            ck_assert(ft_sim_observe(sim)->mu == (turns ? 1.0 : 0.0));
            ck_assert_uint_eq(ft_rng_count(ft_sim_rng(sim)), ft_rng_count(replay));
        }
        ft_rng_free(replay);
        ft_sim_free(sim);
    }
}
END_TEST

START_TEST(R11c_frozen_grains_still_draw_four)
{
    /* w_c = 1 freezes everything (R13): a tap of N grains draws exactly
     * what N times (I(N), U, U, U) consumes, and nothing else. */
    for (uint32_t seed = 1; seed <= 10; seed++) {
        ft_params sc = scene_of(9, 9, 1.0, seed);
        ft_sim *sim = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
        size_t n = ft_config_grain_count(ft_sim_config(sim));
        ft_config *before = NULL;
        ck_assert_int_eq(ft_config_copy(ft_sim_config(sim), &before), FT_OK);
        ft_rng *replay = NULL;
        ck_assert_int_eq(ft_rng_new(seed, &replay), FT_OK);
        /* skip the rain's draws */
        while (ft_rng_count(replay) < ft_rng_count(ft_sim_rng(sim)))
            (void)ft_rng_raw(replay);
        ft_sim_tap(sim);
        for (size_t k = 0; k < n; k++) {
            (void)ft_rng_index(replay, (uint32_t)n);
            (void)ft_rng_raw(replay);
            (void)ft_rng_raw(replay);
            (void)ft_rng_raw(replay);
        }
        ck_assert_uint_eq(ft_rng_count(ft_sim_rng(sim)), ft_rng_count(replay));
        ck_assert(ft_config_equal(before, ft_sim_config(sim)));
        ck_assert(ft_sim_observe(sim)->mu == 0.0);
        ft_config_free(before);
        ft_rng_free(replay);
        ft_sim_free(sim);
    }
}
END_TEST

START_TEST(R11c_empty_box_draws_nothing)
{
    ft_params sc = scene_of(5, 5, 12.0, 3);
    sc.max_grains = 0;
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
    for (int t = 0; t < 5; t++)
        ft_sim_tap(sim);
    ck_assert_uint_eq(ft_rng_count(ft_sim_rng(sim)), 0);
    ft_obs o = *ft_sim_observe(sim);
    ck_assert(o.t == 5 && o.N == 0 && o.rho == 0.0 && o.mu == 0.0 && o.R == 0.0 && o.phi == 0.0);
    ft_sim_free(sim);
}
END_TEST

/* Records the direction of every excitation move. */
typedef struct moves_seen {
    const ft_sim *sim;
    int32_t last_y[512];
    size_t up, down;
} moves_seen;

/* The y of every grain under the numbering the next tap will use (R11(a):
 * site order). */
static void number_in_site_order(moves_seen *m, const ft_config *cfg)
{
    size_t k = 0;
    for (int32_t y = 0; y < ft_config_height(cfg); y++)
        for (int32_t x = y & 1; x <= 2 * ft_config_width(cfg) - 2; x += 2)
            if (ft_config_grain_at(cfg, x, y) >= 0)
                m->last_y[k++] = y;
}

static void on_step(void *ctx, const ft_config *cfg, ft_step what, int64_t grain)
{
    moves_seen *m = ctx;
    if (what == FT_STEP_MOVE) {
        int32_t y = ft_config_grain(cfg, (size_t)grain).y;
        if (y > m->last_y[grain])
            m->up++;
        else
            m->down++;
        m->last_y[grain] = y;
    } else if (what == FT_STEP_SWEEP) {
        number_in_site_order(m, cfg);
    }
}

START_TEST(R11c_p_up_one_moves_up_zero_moves_down)
{
    for (int up = 0; up <= 1; up++) {
        ft_params sc = scene_of(8, 8, INFINITY, 21);
        sc.p_up = up;
        ft_sim *sim = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
        moves_seen m = {.sim = sim};
        number_in_site_order(&m, ft_sim_config(sim));
        ft_sim_set_hook(sim, on_step, &m);
        for (int t = 0; t < 20; t++)
            ft_sim_tap(sim);
        if (up) {
            ck_assert_uint_gt(m.up, 0);
            ck_assert_uint_eq(m.down, 0);
        } else {
            ck_assert_uint_eq(m.up, 0);
            ck_assert_uint_gt(m.down, 0); /* a relaxed rain pile still has holes */
        }
        ft_sim_free(sim);
    }
}
END_TEST

/* R11(b) checked from the outside: at every draw of u1 (right after a grain
 * is picked) the frozen flag the run uses is compared with one computed from
 * scratch on the configuration as it stands (schedule = move) or as it stood
 * at the start of the tap (schedule = tap). */
typedef struct frozen_check {
    ft_sim *sim;
    ft_params scene;
    ft_config *start; /* the configuration at the start of the current tap */
    size_t checked, frozen_seen, mismatches;
    uint64_t tap;
} frozen_check;

static void check_frozen(void *ctx, const ft_draw *d)
{
    frozen_check *c = ctx;
    if (d->purpose.what != FT_PURPOSE_U1 || d->purpose.tap == 0)
        return;
    const ft_config *now = ft_sim_config(c->sim);
    /* which configuration R11(b) reads */
    const ft_config *ref = c->scene.schedule == FT_SCHEDULE_MOVE ? now : c->start;
    ft_grain g = ft_config_grain(now, (size_t)d->purpose.grain);
    if (c->scene.schedule == FT_SCHEDULE_TAP) /* the grain as it stood at the start */
        g = ft_config_grain(ref, (size_t)d->purpose.grain);
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, ref), FT_OK);
    ft_loads_compute(ref, c->scene.w_c, c->scene.q, &ld);
    int expect = ld.frozen[ft_config_site_index(ref, g.x, g.y)];
    ft_loads_clear(&ld);
    c->checked++;
    c->frozen_seen += (size_t)expect;
    c->mismatches += expect != d->purpose.frozen;
}

START_TEST(R11b_frozen_flags_per_schedule)
{
    for (int sched = 0; sched <= 1; sched++) {
        ft_params sc = scene_of(9, 9, 4.0, 11);
        sc.schedule = sched ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
        frozen_check c = {.scene = sc};
        ft_sim_options opt = {NULL, NULL, check_frozen, &c, NULL};
        ck_assert_int_eq(ft_sim_new(&sc, NULL, &opt, &c.sim), FT_OK);
        for (int t = 0; t < 15; t++) {
            ck_assert_int_eq(ft_config_copy(ft_sim_config(c.sim), &c.start), FT_OK);
            ft_config_renumber(c.start); /* R11(a), as the tap will number them */
            ft_sim_tap(c.sim);
            ft_config_free(c.start);
        }
        ck_assert_uint_gt(c.checked, 500);
        ck_assert_uint_gt(c.frozen_seen, 50); /* both kinds occur */
        ck_assert_uint_lt(c.frozen_seen, c.checked - 50);
        ck_assert_msg(c.mismatches == 0, "schedule %d: %zu of %zu frozen flags differ", sched,
                      c.mismatches, c.checked);
        ft_sim_free(c.sim);
    }
}
END_TEST

static void note_change(void *ctx, const ft_config *cfg, ft_step what, int64_t grain)
{
    (void)cfg;
    (void)grain;
    if (what != FT_STEP_SWEEP)
        *(int *)ctx = 1; /* a move, turn or fall */
}

START_TEST(R13_loads_only_for_stale_configurations)
{
    /* Loads are computed once per configuration that needs them: with
     * schedule = tap, once per tap that changed the pile (for R and phi at
     * its end, reused as the next tap's start-of-tap loads), never for a tap
     * in which nothing moved. */
    ft_params sc = scene_of(10, 10, 6.0, 11);
    ft_sim *sim = NULL;
    int changed = 0;
    ft_sim_options opt = {note_change, &changed, NULL, NULL, NULL};
    ck_assert_int_eq(ft_sim_new(&sc, NULL, &opt, &sim), FT_OK);
    ck_assert_uint_eq(ft_sim_load_passes(sim), 1); /* t = 0: R and phi recorded */
    uint64_t expect = 1;
    size_t still = 0;
    for (int t = 0; t < 30; t++) {
        changed = 0;
        ft_sim_tap(sim);
        expect += (uint64_t)changed;
        still += !changed;
        ck_assert_uint_eq(ft_sim_load_passes(sim), expect);
    }
    ck_assert_uint_gt(still, 0);  /* some taps change nothing here */
    ck_assert_uint_lt(still, 30); /* and some do */
    ft_sim_free(sim);
}
END_TEST

START_TEST(R11d_map_initial_packing_is_relaxed)
{
    /* A lone A in the air at (2,2): it falls to (3,1) (DL closed by (0,0)),
     * then takes a coin to (2,0) or (4,0). */
    ft_config *m = ts_rows(3, 3, ". / .", " . .", "/ . .");
    ft_params sc = scene_of(3, 3, 12.0, 2);
    sc.init = FT_INIT_MAP;
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&sc, m, NULL, &sim), FT_OK);
    ck_assert_uint_eq(ft_config_unstable_count(ft_sim_config(sim)), 0);
    ck_assert_uint_eq(ft_rng_count(ft_sim_rng(sim)), 1);
    ck_assert_int_eq(ft_config_grain_at(ft_sim_config(sim), 2, 2), -1);
    ft_sim_free(sim);
    ft_config_free(m);
}
END_TEST

START_TEST(R12_region_rho_and_ground)
{
    /* Region rows max(1, floor(H/4)), counted here by hand */
    static const int32_t region_rows[13] = {0, 1, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 3};
    for (int32_t H = 1; H <= 12; H++)
        ck_assert_int_eq(ft_obs_region_rows(H), region_rows[H]);
    ck_assert_int_eq(ft_obs_region_rows(1048576), 262144);
    /* the ground state is full: rho = 1. */
    for (int32_t H = 1; H <= 12; H++) {
        ft_params sc = scene_of(4, H, INFINITY, 1);
        sc.init = FT_INIT_GROUND;
        ft_sim *sim = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
        ft_obs o = *ft_sim_observe(sim);
        ck_assert(o.rho == 1.0 && o.mu == 0.0 && o.t == 0);
        ck_assert(o.R == 0.0 && o.phi == 0.0);
        ft_sim_free(sim);
    }
    /* A rain pile: rho counted by hand over rows 0 .. max(1, H/4) - 1. */
    for (int32_t H = 1; H <= 16; H += 3) {
        ft_params sc = scene_of(7, H, 12.0, 5);
        ft_sim *sim = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
        const ft_config *c = ft_sim_config(sim);
        int32_t rows = H / 4 > 1 ? H / 4 : 1;
        size_t sites = 0, grains = 0;
        for (int32_t y = 0; y < rows; y++)
            for (int32_t x = y & 1; x <= 12; x += 2) {
                sites++;
                grains += ft_config_grain_at(c, x, y) >= 0;
            }
        ck_assert(ft_sim_observe(sim)->rho == (double)grains / (double)sites);
        ft_sim_free(sim);
    }
}
END_TEST

START_TEST(R12_R_and_phi_from_the_loads)
{
    ft_params sc = scene_of(12, 12, 5.0, 8);
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
    for (int t = 0; t < 10; t++) {
        ft_sim_tap(sim);
        ft_obs o = *ft_sim_observe(sim);
        const ft_loads *ld = ft_sim_loads(sim);
        ck_assert(o.R == (ld->totals.WL + ld->totals.WR) / (double)o.N);
        ck_assert(o.phi == (double)ld->totals.n_frozen / (double)o.N);
        ck_assert(o.R >= 0.0 && o.R <= 1.0 && o.phi >= 0.0 && o.phi <= 1.0);
    }
    ft_sim_free(sim);
}
END_TEST

/* The grains that moved during a tap, seen by the step hook: a move or a
 * turn of the excitation, a fall of the relaxation (grains numbered in
 * site order at the tap's start, R11(a)). */
typedef struct pile_seen {
    uint8_t moved[4096];
} pile_seen;

static void see_pile_move(void *ctx, const ft_config *cfg, ft_step what, int64_t grain)
{
    (void)cfg;
    pile_seen *m = ctx;
    if (what == FT_STEP_MOVE || what == FT_STEP_TURN || what == FT_STEP_FALL)
        m->moved[grain] = 1;
}

START_TEST(R12_mu_pile_counts_every_grain_that_moved)
{
    /* mu_pile(t) = the grains that moved or turned at least once during tap
     * t (excitation or relaxation) over N, counted here from the steps;
     * mu counts those of them that started the tap in the bottom region,
     * so mu_pile N >= mu n_region.  mu_pile(0) = 0.  Both schedules, w_c
     * from 2 to inf; recording mu_pile alone gives the same values. */
    static const double wcs[] = {2.0, 4.0, 8.0, INFINITY};
    size_t taps = 0, above = 0;
    for (uint32_t k = 0; k < 8; k++) {
        ft_params sc = scene_of((int32_t)(8 + k), (int32_t)(8 + 2 * k), wcs[k % 4], 30 + k);
        sc.schedule = k % 2 ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
        sc.record = FT_REC_KNOWN;
        ft_params alone = sc;
        alone.record = FT_REC_MU_PILE;
        pile_seen seen;
        ft_sim_options opt = {see_pile_move, &seen, NULL, NULL, NULL};
        ft_sim *sim = NULL, *only = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, NULL, &opt, &sim), FT_OK);
        ck_assert_int_eq(ft_sim_new(&alone, NULL, NULL, &only), FT_OK);
        ck_assert(ft_sim_observe(sim)->mu_pile == 0.0);
        int32_t rows = ft_obs_region_rows(sc.height);
        for (int t = 1; t <= 12; t++) {
            const ft_config *cfg = ft_sim_config(sim);
            size_t n = ft_config_grain_count(cfg), region = 0;
            ck_assert_uint_le(n, sizeof seen.moved);
            for (size_t i = 0; i < n; i++)
                region += ft_config_grain(cfg, i).y < rows;
            memset(seen.moved, 0, sizeof seen.moved);
            ft_sim_tap(sim);
            ft_sim_tap(only);
            size_t all = 0, in_region = 0;
            for (size_t i = 0; i < n; i++) {
                all += seen.moved[i];
                in_region += i < region && seen.moved[i];
            }
            const ft_obs *o = ft_sim_observe(sim);
            ck_assert_msg(o->mu_pile == (double)all / (double)n, "case %u tap %d: %.17g != %zu/%zu",
                          k, t, o->mu_pile, all, n);
            ck_assert(o->mu == (region ? (double)in_region / (double)region : 0.0));
            ck_assert(o->mu_pile * (double)n >= o->mu * (double)region);
            ck_assert(o->mu_pile >= 0.0 && o->mu_pile <= 1.0);
            ck_assert(ft_sim_observe(only)->mu_pile == o->mu_pile);
            ck_assert(ft_sim_observe(only)->mu == 0.0); /* not recorded */
            taps++;
            above += all > in_region;
        }
        ft_sim_free(sim);
        ft_sim_free(only);
    }
    ck_assert_uint_eq(taps, 96);
    ck_assert_uint_gt(above, 40); /* grains above the region move too */
}
END_TEST

START_TEST(R12_mu_pile_zero_when_nothing_can_move)
{
    /* w_c <= 1 freezes every grain (R13's note): no move, no turn, no
     * fall; an empty box (N = 0) has mu_pile = 0 too; and without mu_pile
     * in the record it is 0 (w_c = inf: grains do move). */
    static const double wcs[] = {1.0, 0.5, 0.0, INFINITY, INFINITY};
    for (int k = 0; k < 5; k++) {
        ft_params sc = scene_of(10, 10, wcs[k], (uint32_t)(5 + k));
        sc.record = k == 4 ? FT_REC_ALL : FT_REC_KNOWN;
        if (k == 3)
            sc.max_grains = 0;
        ft_sim *sim = NULL;
        ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
        for (int t = 0; t < 10; t++) {
            ft_sim_tap(sim);
            ck_assert_msg(ft_sim_observe(sim)->mu_pile == 0.0, "case %d tap %d", k, t + 1);
        }
        ft_sim_free(sim);
    }
}
END_TEST

START_TEST(R13_no_loads_when_nothing_needs_them)
{
    ft_params sc = scene_of(10, 10, INFINITY, 4);
    sc.record = FT_REC_RHO | FT_REC_MU | FT_REC_N;
    ft_sim *sim = NULL;
    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
    for (int t = 0; t < 10; t++)
        ft_sim_tap(sim);
    ck_assert_uint_eq(ft_sim_load_passes(sim), 0);
    ft_sim_free(sim);
    /* Recording R asks for loads; with w_c = inf they give R = phi = 0. */
    sc.record = FT_REC_ALL;
    ck_assert_int_eq(ft_sim_new(&sc, NULL, NULL, &sim), FT_OK);
    for (int t = 0; t < 10; t++) {
        ft_sim_tap(sim);
        ck_assert(ft_sim_observe(sim)->R == 0.0 && ft_sim_observe(sim)->phi == 0.0);
    }
    ck_assert_uint_eq(ft_sim_load_passes(sim), 11);
    ft_sim_free(sim);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("taps (R11-R13)");
    TCase *tc = tcase_create("R11-R13");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, R11c_single_grain_turns_on_u3_corner_is_free);
    tcase_add_test(tc, R11c_frozen_grains_still_draw_four);
    tcase_add_test(tc, R11c_empty_box_draws_nothing);
    tcase_add_test(tc, R11c_p_up_one_moves_up_zero_moves_down);
    tcase_add_test(tc, R11b_frozen_flags_per_schedule);
    tcase_add_test(tc, R13_loads_only_for_stale_configurations);
    tcase_add_test(tc, R11d_map_initial_packing_is_relaxed);
    tcase_add_test(tc, R12_region_rho_and_ground);
    tcase_add_test(tc, R12_R_and_phi_from_the_loads);
    tcase_add_test(tc, R12_mu_pile_counts_every_grain_that_moved);
    tcase_add_test(tc, R12_mu_pile_zero_when_nothing_can_move);
    tcase_add_test(tc, R13_no_loads_when_nothing_needs_them);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
