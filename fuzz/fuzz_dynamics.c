/* fuzz_dynamics.c - rain, taps and relaxation on small random scenes.
 *
 * Bytes -> a scene: L in [2, 8], H in [1, 8] with L H <= 16 once L > 2;
 * w_c, q, p_up among their extremes or any (w_c = inf for one input in
 * eight, or from the list); a seed; 0-2 taps; either schedule; any subset
 * of the observables (mu_pile sometimes); rain (sometimes capped, either
 * rain_stop), ground or a drawn map.
 * Properties: after every placement, fall, move and turn, the grain that
 * changed stands on a site, list and map agree on it, it is not left on
 * the site it came from, R3 holds around it, and N is unchanged (one more
 * after a placement); after every sweep, after the initial packing and at
 * the end, the whole configuration satisfies R1-R3 (ft_config_check); after
 * the initial packing and every tap it is relaxed and every observable is
 * in [0, 1].  R14: the fast engine, run in lockstep, gives the same
 * observables bit for bit (so the same trace, byte for byte) and the same
 * configuration after every tap.  R13: with w_c = inf, the scene with
 * w_c = 1e18 (by either engine) agrees the same way, and no loads are
 * computed when neither R nor phi is recorded.
 *
 * These bounds and checks are what let a campaign reach the dynamics: a
 * 10 x 10 box, 4 taps, ft_config_check after every step and four runs per
 * input (R13 in both schedules) ran about 400 inputs a second; L H <= 24
 * and 3 taps 4,000 to 7,000; these 7,000 to 9,000 (README.md). */
#include "fuzz_data_producer.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_TAPS 2

static const double wcs[] = {0.0, 1.0, 2.0, 3.5, 8.0, 1e300, INFINITY, 1.0 + 0x1p-52};
static const double shares[] = {0.0, 0.5, 1.0, 0.25};

typedef struct watch {
    size_t n;  /* grains after the last step, SIZE_MAX before the first */
    bool taps; /* the initial packing is built: no more placements */
} watch;

/* The four positions a step can come from: R7 falls from UL or UR, R11(c)
 * moves along a diagonal, a turn stays. */
static const int32_t around[4][2] = {{-1, 1}, {1, 1}, {-1, -1}, {1, -1}};

/* O(1) after a step of one grain: ft_config_check here made every step
 * cost O(sites), 40% of the target's time; the sweeps, the initial packing
 * and the end check the whole configuration. */
static void check_step(const ft_config *cfg, ft_step what, int64_t grain)
{
    size_t n = ft_config_grain_count(cfg);
    FUZZ_ASSERT(grain >= 0 && (size_t)grain < n, "%s of grain %lld of %zu", ft_step_name(what),
                (long long)grain, n);
    ft_grain g = ft_config_grain(cfg, (size_t)grain);
    FUZZ_ASSERT(ft_config_is_site(cfg, g.x, g.y) && (g.o == FT_A || g.o == FT_B),
                "R1: after %s grain %lld is on (%d,%d)", ft_step_name(what), (long long)grain, g.x,
                g.y);
    FUZZ_ASSERT(ft_config_grain_at(cfg, g.x, g.y) == grain,
                "R2: after %s the map does not hold grain %lld", ft_step_name(what),
                (long long)grain);
    FUZZ_ASSERT(ft_config_admissible(cfg, g.x, g.y, g.o, grain),
                "R3: after %s grain %lld touches one of its orientation", ft_step_name(what),
                (long long)grain);
    for (int d = 0; d < 4; d++)
        FUZZ_ASSERT(ft_config_grain_at(cfg, g.x + around[d][0], g.y + around[d][1]) != grain,
                    "R2: after %s grain %lld is still on its old site", ft_step_name(what),
                    (long long)grain);
}

static void on_step(void *ctx, const ft_config *cfg, ft_step what, int64_t grain)
{
    watch *w = ctx;
    size_t n = ft_config_grain_count(cfg);
    if (what == FT_STEP_SWEEP) {
        const char *why = NULL;
        FUZZ_ASSERT(grain == -1, "sweep of grain %lld", (long long)grain);
        FUZZ_ASSERT(ft_config_check(cfg, &why) == FT_OK, "after a sweep: %s", why);
    } else {
        check_step(cfg, what, grain);
    }
    if (what == FT_STEP_PLACE) {
        FUZZ_ASSERT(!w->taps, "a placement during a tap");
        FUZZ_ASSERT((size_t)grain == n - 1 && (w->n == SIZE_MAX || n == w->n + 1),
                    "a placement made N %zu from %zu", n, w->n);
    } else {
        FUZZ_ASSERT(w->n == SIZE_MAX || n == w->n, "%s changed N from %zu to %zu",
                    ft_step_name(what), w->n, n);
    }
    w->n = n;
}

/* After the initial packing, after every tap and at the end. */
static void check_whole(const ft_config *c, uint64_t t, bool swept)
{
    const char *why = NULL;
    /* swept: a tap ends with a sweep that moved nothing, and on_step
     * checked the configuration there already */
    FUZZ_ASSERT(swept || ft_config_check(c, &why) == FT_OK, "after tap %llu: %s",
                (unsigned long long)t, why);
    FUZZ_ASSERT(ft_config_unstable_count(c) == 0, "not relaxed after tap %llu",
                (unsigned long long)t);
}

/* The observables of tap t, checked. */
static ft_obs observe(ft_sim *sim, uint64_t t, size_t n)
{
    ft_obs o = *ft_sim_observe(sim);
    FUZZ_ASSERT(o.rho >= 0 && o.rho <= 1 && o.mu >= 0 && o.mu <= 1 && o.R >= 0 && o.R <= 1 &&
                    o.phi >= 0 && o.phi <= 1 && o.mu_pile >= 0 && o.mu_pile <= 1 && o.N == n &&
                    o.t == t,
                "observables at t = %llu", (unsigned long long)t);
    return o;
}

static bool same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

/* Tap t of two runs that must agree: the same observables bit for bit (so
 * the same trace line, byte for byte: printing the trace cost as much as
 * the dynamics) and the same configuration. */
static void compare(ft_sim *a, ft_sim *b, uint64_t t, size_t n, const char *what)
{
    ft_obs u = observe(a, t, n), v = observe(b, t, n);
    FUZZ_ASSERT(same_bits(u.rho, v.rho) && same_bits(u.mu, v.mu) && same_bits(u.R, v.R) &&
                    same_bits(u.phi, v.phi) && same_bits(u.mu_pile, v.mu_pile),
                "%s: the observables of t = %llu differ", what, (unsigned long long)t);
    FUZZ_ASSERT(ft_config_equal(ft_sim_config(a), ft_sim_config(b)),
                "%s: the configurations after tap %llu differ", what, (unsigned long long)t);
}

/* R13: with w_c = inf and neither R nor phi recorded, no loads at all. */
static void check_passes(const ft_params *sc, ft_sim *sim)
{
    if (isinf(sc->w_c) && !(sc->record & (FT_REC_R | FT_REC_PHI)))
        FUZZ_ASSERT(ft_sim_load_passes(sim) == 0, "%llu load passes with w_c = inf (%s)",
                    (unsigned long long)ft_sim_load_passes(sim), ft_engine_name(sc->engine));
}

#define MAX_RUNS 3

/* Runs ps[0..k-1] tap by tap and requires every run to agree with run 0
 * after every tap (what[i] names the pair 0, i).  Run 0, the reference, is
 * checked step by step; the others, which agree with it, at the end. */
static void lockstep(const ft_params *const *ps, const char *const *what, size_t k,
                     const ft_config *initial)
{
    watch w = {SIZE_MAX, false};
    ft_sim_options opt = {on_step, &w, NULL, NULL, NULL};
    ft_sim *sim[MAX_RUNS] = {NULL};
    for (size_t i = 0; i < k; i++)
        FUZZ_ASSERT(ft_sim_new(ps[i], initial, i == 0 ? &opt : NULL, &sim[i]) == FT_OK, "sim %zu",
                    i);
    w.taps = true;
    size_t n = ft_config_grain_count(ft_sim_config(sim[0]));
    FUZZ_ASSERT(w.n == SIZE_MAX || w.n == n, "the initial packing has %zu grains, steps made %zu",
                n, w.n);
    w.n = n;
    for (uint64_t t = 0;; t++) {
        check_whole(ft_sim_config(sim[0]), t, t > 0);
        for (size_t i = 1; i < k; i++)
            compare(sim[0], sim[i], t, n, what[i]);
        if (t == ps[0]->taps)
            break;
        for (size_t i = 0; i < k; i++)
            ft_sim_tap(sim[i]);
    }
    for (size_t i = 0; i < k; i++) {
        check_whole(ft_sim_config(sim[i]), ps[0]->taps, false);
        check_passes(ps[i], sim[i]);
        ft_sim_free(sim[i]);
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fdp p = {data, size};
    ft_params sc;
    ft_params_init(&sc);
    sc.width = (int32_t)fdp_u32(&p, 2, 8);
    sc.height = (int32_t)fdp_u32(&p, 1, sc.width <= 2 ? 8 : 16 / (uint32_t)sc.width);
    /* w_c = inf one input in eight: R13 is checked there */
    uint32_t wmode = fdp_u32(&p, 0, 7);
    sc.w_c = wmode == 0 ? INFINITY : wmode < 4 ? fdp_pick(&p, wcs, 8) : fdp_unit(&p) * 20.0;
    ft_engine big_engine = fdp_bool(&p) ? FT_ENGINE_FAST : FT_ENGINE_REF;
    sc.q = fdp_bool(&p) ? fdp_pick(&p, shares, 4) : fdp_unit(&p);
    sc.p_up = fdp_bool(&p) ? fdp_pick(&p, shares, 4) : fdp_unit(&p);
    sc.seed = fdp_u32(&p, 1, UINT32_MAX);
    sc.taps = fdp_u32(&p, 0, MAX_TAPS);
    sc.schedule = fdp_bool(&p) ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
    /* every observable unless the input says otherwise */
    sc.record = FT_REC_ALL ^ fdp_u32(&p, 0, FT_REC_ALL);
    if (fdp_u32(&p, 0, 3) == 0)
        sc.max_grains = fdp_u32(&p, 0, 40);
    ft_config *initial = NULL;
    uint32_t init = fdp_u32(&p, 0, 2);
    if (init == 1)
        sc.init = FT_INIT_GROUND;
    else if (init == 2) {
        sc.init = FT_INIT_MAP;
        initial = fdp_config(&p, sc.width, sc.height);
    }
    /* R8: either rain_stop; R12: mu_pile recorded sometimes (drawn last:
     * the corpus's inputs keep full and the default record) */
    sc.rain_stop = fdp_bool(&p) ? FT_RAIN_FIRST_REJECT : FT_RAIN_FULL;
    if (fdp_bool(&p))
        sc.record |= FT_REC_MU_PILE;

    /* R14: the reference, checked step by step, against the fast engine;
     * R13: with w_c = inf, also against w_c = 1e18 (either engine). */
    ft_params fast = sc, big = sc;
    fast.engine = FT_ENGINE_FAST;
    big.w_c = 1e18;
    big.engine = big_engine;
    const ft_params *ps[MAX_RUNS] = {&sc, &fast, &big};
    const char *what[MAX_RUNS] = {"", "ref and fast", "R13: w_c = inf and 1e18"};
    lockstep(ps, what, isinf(sc.w_c) ? 3 : 2, initial);
    ft_config_free(initial);
    return 0;
}
