/* fuzz_dynamics.c - rain, taps and relaxation on small random scenes.
 *
 * Bytes -> a scene (L in [2, 10], H in [1, 10], w_c, q, p_up among their
 * extremes or any, a seed, 0-4 taps, either schedule, rain / ground / a
 * drawn map, sometimes a cap on the rain).  After every placement, fall,
 * move, turn and sweep: one grain per site on sites, list and map agree,
 * R3, and (during taps) an unchanged grain count; after every relaxation:
 * relaxed; every observable in [0, 1].  The fast engine (R14) gives the
 * same trace and final map, byte for byte.  Then the Tetris limit (R13):
 * the same scene with w_c = inf and with w_c = 1e18 gives the same trace
 * and final map, in both schedules. */
#include "fuzz_data_producer.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double wcs[] = {0.0, 1.0, 2.0, 3.5, 8.0, 1e300, INFINITY, 1.0 + 0x1p-52};
static const double shares[] = {0.0, 0.5, 1.0, 0.25};

typedef struct watch {
    size_t expected_n; /* SIZE_MAX while the initial packing is built */
    const char *what;
} watch;

static void on_step(void *ctx, const ft_config *cfg, ft_step what, int64_t grain)
{
    watch *w = ctx;
    const char *why = NULL;
    FUZZ_ASSERT(ft_config_check(cfg, &why) == FT_OK, "after %s of grain %lld: %s",
                ft_step_name(what), (long long)grain, why);
    if (w->expected_n != SIZE_MAX)
        FUZZ_ASSERT(ft_config_grain_count(cfg) == w->expected_n, "grain count changed by %s",
                    ft_step_name(what));
}

/* Runs sc (checked step by step) and returns its trace text; *map gets the
 * final map's text. */
static char *run(const ft_params *sc, const ft_config *initial, char **map)
{
    watch w = {SIZE_MAX, NULL};
    ft_sim *sim = NULL;
    ft_sim_options opt = {on_step, &w, NULL, NULL, NULL};
    if (sc->engine == FT_ENGINE_FAST) /* it shows no steps: checked after each tap */
        opt.hook = NULL;
    FUZZ_ASSERT(ft_sim_new(sc, initial, &opt, &sim) == FT_OK, "sim");
    const ft_config *c = ft_sim_config(sim);
    FUZZ_ASSERT(ft_config_unstable_count(c) == 0, "initial packing not relaxed");
    w.expected_n = ft_config_grain_count(c);
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    FUZZ_ASSERT(f != NULL, "open_memstream");
    ft_trace_write_header(sc->record, f);
    for (uint64_t t = 0;; t++) {
        ft_obs o = *ft_sim_observe(sim);
        FUZZ_ASSERT(o.rho >= 0 && o.rho <= 1 && o.mu >= 0 && o.mu <= 1 && o.R >= 0 && o.R <= 1 &&
                        o.phi >= 0 && o.phi <= 1 && o.N == w.expected_n && o.t == t,
                    "observables at t = %llu", (unsigned long long)t);
        ft_trace_write_line(sc->record, &o, f);
        if (t == sc->taps)
            break;
        ft_sim_tap(sim);
        c = ft_sim_config(sim); /* the fast engine brings its copy up to date */
        FUZZ_ASSERT(ft_config_unstable_count(c) == 0, "not relaxed after tap %llu",
                    (unsigned long long)(t + 1));
    }
    fclose(f);
    char *mtext = NULL;
    size_t mlen = 0;
    f = open_memstream(&mtext, &mlen);
    FUZZ_ASSERT(f != NULL, "open_memstream");
    ft_map_write(c, f);
    fclose(f);
    *map = mtext;
    ft_sim_free(sim);
    return text;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fdp p = {data, size};
    ft_params sc;
    ft_params_init(&sc);
    sc.width = (int32_t)fdp_u32(&p, 2, 10);
    sc.height = (int32_t)fdp_u32(&p, 1, 10);
    sc.w_c = fdp_bool(&p) ? fdp_pick(&p, wcs, 8) : fdp_unit(&p) * 20.0;
    sc.q = fdp_bool(&p) ? fdp_pick(&p, shares, 4) : fdp_unit(&p);
    sc.p_up = fdp_bool(&p) ? fdp_pick(&p, shares, 4) : fdp_unit(&p);
    sc.seed = fdp_u32(&p, 1, UINT32_MAX);
    sc.taps = fdp_u32(&p, 0, 4);
    sc.schedule = fdp_bool(&p) ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
    if (fdp_u32(&p, 0, 3) == 0)
        sc.max_grains = fdp_u32(&p, 0, 60);
    ft_config *initial = NULL;
    uint32_t init = fdp_u32(&p, 0, 2);
    if (init == 1)
        sc.init = FT_INIT_GROUND;
    else if (init == 2) {
        sc.init = FT_INIT_MAP;
        initial = fdp_config(&p, sc.width, sc.height);
    }

    char *map = NULL, *fast_map = NULL;
    char *trace = run(&sc, initial, &map);
    sc.engine = FT_ENGINE_FAST;
    char *fast_trace = run(&sc, initial, &fast_map);
    sc.engine = FT_ENGINE_REF;
    FUZZ_ASSERT(strcmp(trace, fast_trace) == 0 && strcmp(map, fast_map) == 0,
                "the fast engine differs from the reference");
    free(trace);
    free(map);
    free(fast_trace);
    free(fast_map);

    /* R13: w_c = inf and w_c = 1e18 agree draw for draw, in both schedules. */
    for (int s = 0; s < 2; s++) {
        sc.schedule = s ? FT_SCHEDULE_MOVE : FT_SCHEDULE_TAP;
        char *map_inf = NULL, *map_big = NULL;
        sc.w_c = INFINITY;
        char *tr_inf = run(&sc, initial, &map_inf);
        sc.w_c = 1e18;
        char *tr_big = run(&sc, initial, &map_big);
        FUZZ_ASSERT(strcmp(tr_inf, tr_big) == 0 && strcmp(map_inf, map_big) == 0,
                    "w_c = inf and 1e18 differ (schedule %d)", s);
        free(tr_inf);
        free(tr_big);
        free(map_inf);
        free(map_big);
    }
    ft_config_free(initial);
    return 0;
}
