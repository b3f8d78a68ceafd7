/* engine_ref.c - the reference engine (engine = ref): the initial packing
 * and R11's taps, one plain loop per rule, in the order spec/MODEL.md states
 * them, to be read beside it.
 *
 * The configuration is lattice.c's, the falls and the rain deposit.c's, the
 * loads loads.c's (or another arithmetic's, precision.c, R15), the shared
 * decisions rules.h's.  The loads are computed only when a rule or a
 * recorded observable reads them (R13), and then once per configuration.
 * Every change is shown to the step hook, every draw to the stream's
 * observer (draw logs). */
#include "engine.h"
#include "model_internal.h"
#include "precision.h"
#include "rules.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct ref_engine {
    ft_params p;
    ft_config *cfg;
    ft_rng *rng;
    ft_precision_work *arithmetic; /* R10, or R15's other arithmetic */
    ft_loads loads;
    bool loads_valid;     /* loads describe cfg as it stands */
    uint64_t load_passes; /* R10 passes made so far */
    uint8_t *moved;       /* per grain number: translated, turned or fallen this tap */
    uint8_t *frozen;      /* per grain number: frozen for this tap (schedule = tap) */
    ft_step_hook hook;
    void *hook_ctx;
} ref_engine;

static void show(ref_engine *e, ft_step what, int64_t grain)
{
    if (e->hook != NULL)
        e->hook(e->hook_ctx, e->cfg, what, grain);
}

/* The loads of the configuration as it stands, computed if stale. */
static const ft_loads *current_loads(ref_engine *e)
{
    if (!e->loads_valid) {
        ft_precision_work_compute(e->arithmetic, e->cfg, e->p.w_c, e->p.q, &e->loads);
        e->loads_valid = true;
        e->load_passes++;
    }
    return &e->loads;
}

/* R11(d): sweeps in site order, each grain falling (R7) as far as it can,
 * until a sweep moves no grain.  The coins of the falls are tap t's. */
static void relax(ref_engine *e, uint64_t t)
{
    ft_config *cfg = e->cfg;
    for (uint64_t sweep = 0;; sweep++) {
        size_t moves = 0;
        ft_rng_set_purpose(e->rng, FT_PURPOSE_FALL, t, sweep, -1, 0);
        for (int32_t y = 0; y < cfg->H; y++) {
            for (int32_t x = y & 1; x <= 2 * cfg->L - 2; x += 2) {
                int32_t g = cfg->grain_at[ft_site_index(cfg->L, x, y)];
                if (g < 0)
                    continue;
                size_t m = ft_deposit_fall(cfg, (size_t)g, e->rng, e->hook, e->hook_ctx);
                if (m > 0)
                    e->moved[g] = 1; /* R12: a fall is a move for mu */
                moves += m;
            }
        }
        show(e, FT_STEP_SWEEP, -1);
        if (moves == 0)
            return;
        e->loads_valid = false;
    }
}

static void ref_destroy(void *state)
{
    ref_engine *e = state;
    if (e == NULL)
        return;
    ft_config_free(e->cfg);
    ft_precision_work_free(e->arithmetic);
    ft_rng_free(e->rng);
    ft_loads_clear(&e->loads);
    free(e->moved);
    free(e->frozen);
    free(e);
}

/* The empty box, the ground state or the map, and the run's buffers. */
static ft_error ref_allocate(ref_engine *e, const ft_config *initial, const ft_sim_options *options)
{
    ft_error err = ft_rng_new(e->p.seed, &e->rng);
    if (err != FT_OK)
        return err;
    ft_rng_set_observer(e->rng, options->observer, options->observer_ctx);
    switch (e->p.init) {
    case FT_INIT_RAIN: err = ft_config_new(e->p.width, e->p.height, &e->cfg); break;
    case FT_INIT_GROUND: err = ft_config_new_ground(e->p.width, e->p.height, &e->cfg); break;
    case FT_INIT_MAP: err = ft_config_copy(initial, &e->cfg); break;
    }
    if (err == FT_OK)
        err = ft_loads_init(&e->loads, e->cfg);
    if (err == FT_OK)
        err = ft_precision_work_new(e->cfg, e->p.precision, options->exact, &e->arithmetic);
    if (err == FT_OK) {
        e->moved = calloc(e->cfg->n_sites, 1);
        e->frozen = calloc(e->cfg->n_sites, 1);
        if (e->moved == NULL || e->frozen == NULL)
            err = FT_ERR_NOMEM;
    }
    return err;
}

/* spec/MODEL.md, "Initial packing and run": rain (R8), the ground state
 * (R5), or the map relaxed by R11(d); then the grains in site order. */
static ft_error ref_create(const ft_params *p, const ft_config *initial,
                           const ft_sim_options *options, void **state)
{
    *state = NULL;
    ref_engine *e = calloc(1, sizeof *e);
    if (e == NULL)
        return FT_ERR_NOMEM;
    e->p = *p;
    e->hook = options->hook;
    e->hook_ctx = options->hook_ctx;
    ft_error err = ref_allocate(e, initial, options);
    if (err == FT_OK && p->init == FT_INIT_RAIN)
        err = ft_deposit_rain_until(e->cfg, p->max_grains, p->rain_stop, e->rng, e->hook,
                                    e->hook_ctx);
    if (err != FT_OK) {
        ref_destroy(e);
        return err;
    }
    if (p->init == FT_INIT_MAP)
        relax(e, 0); /* a map is relaxed before it is the initial packing */
    ft_config_renumber(e->cfg);
    *state = e;
    return FT_OK;
}

/* R11(c): the free neighbour positions of (x, y): empty sites, or positions
 * outside the box (nothing beyond a wall, the floor or the top blocks). */
static int free_neighbours(const ft_config *cfg, int32_t x, int32_t y)
{
    int free_count = 0;
    for (int d = 0; d < 4; d++) {
        ft_cell c = ft_config_cell(cfg, x + ft_dx((ft_dir)d), y + ft_dy((ft_dir)d));
        free_count += (c == FT_CELL_EMPTY || c == FT_CELL_NOT_SITE);
    }
    return free_count;
}

/* R11(b): is grain i frozen now?  schedule = tap: as the loads at the start
 * of the tap said; schedule = move: as the loads of the configuration as it
 * stands say, recomputed after a step that changed it, and only then. */
static bool is_frozen(ref_engine *e, size_t i)
{
    if (isinf(e->p.w_c))
        return false; /* R13: w_c = inf freezes nothing and needs no loads */
    if (e->p.schedule == FT_SCHEDULE_TAP)
        return e->frozen[i];
    ft_grain g = e->cfg->grains[i];
    return current_loads(e)->frozen[ft_site_index(e->cfg->L, g.x, g.y)];
}

/* R11(c): one excitation step of tap t: a grain drawn, its four draws, and
 * its move and turn where they are allowed. */
static void excite(ref_engine *e, uint64_t t, size_t step)
{
    ft_config *cfg = e->cfg;
    ft_rng_set_purpose(e->rng, FT_PURPOSE_PICK, t, step, -1, 0);
    size_t i = ft_rng_index(e->rng, (uint32_t)cfg->n);
    /* Frozen is read when the grain is drawn; the three uniforms are drawn
     * whether or not it is. */
    bool frozen = is_frozen(e, i);
    ft_rng_set_purpose(e->rng, FT_PURPOSE_U1, t, step, (int64_t)i, frozen);
    double u1 = ft_rng_uniform(e->rng);
    ft_rng_set_purpose(e->rng, FT_PURPOSE_U2, t, step, (int64_t)i, frozen);
    double u2 = ft_rng_uniform(e->rng);
    ft_rng_set_purpose(e->rng, FT_PURPOSE_U3, t, step, (int64_t)i, frozen);
    double u3 = ft_rng_uniform(e->rng);
    if (frozen)
        return;
    ft_grain g = cfg->grains[i];
    int32_t dx, dy;
    ft_rule_target(u1, u2, e->p.p_up, &dx, &dy);
    bool changed = false;
    if (ft_config_admissible(cfg, g.x + dx, g.y + dy, g.o, (int64_t)i)) {
        ft_config_move_grain(cfg, i, g.x + dx, g.y + dy);
        changed = true;
        show(e, FT_STEP_MOVE, (int64_t)i);
    }
    g = cfg->grains[i];
    if (ft_rule_turns(free_neighbours(cfg, g.x, g.y), u3) &&
        ft_config_admissible(cfg, g.x, g.y, ft_other(g.o), (int64_t)i)) {
        ft_config_turn_grain(cfg, i, ft_other(g.o));
        changed = true;
        show(e, FT_STEP_TURN, (int64_t)i);
    }
    if (changed) {
        /* schedule = move: the loads are stale now; is_frozen() recomputes
         * them, once, when the next grain is drawn. */
        e->moved[i] = 1;
        e->loads_valid = false;
    }
}

/* R11: one tap. */
static void ref_tap(void *state, uint64_t t, size_t *in_region, size_t *moved, size_t *moved_pile)
{
    ref_engine *e = state;
    ft_config *cfg = e->cfg;
    /* (a) number the grains in site order; those of the bottom region are
     * then 0 .. in_region - 1. */
    ft_config_renumber(cfg);
    size_t n = cfg->n, region = 0;
    int32_t rows = ft_rule_region_rows(cfg->H);
    while (region < n && cfg->grains[region].y < rows)
        region++;
    memset(e->moved, 0, n);
    /* (b) schedule = tap: frozen fixed by the loads at the start of the tap. */
    if (e->p.schedule == FT_SCHEDULE_TAP && !isinf(e->p.w_c)) {
        const ft_loads *ld = current_loads(e);
        for (size_t i = 0; i < n; i++)
            e->frozen[i] = ld->frozen[ft_site_index(cfg->L, cfg->grains[i].x, cfg->grains[i].y)];
    }
    /* (c) excitation: N steps of four draws each. */
    for (size_t step = 0; step < n; step++)
        excite(e, t, step);
    /* (d) relaxation. */
    relax(e, t);
    /* R12: the grains that started the tap in the bottom region, and those
     * of them that moved (counted when mu is recorded). */
    size_t mobile = 0;
    for (size_t i = 0; (e->p.record & FT_REC_MU) && i < region; i++)
        mobile += e->moved[i];
    /* R12's mu_pile: every grain that moved (counted when it is recorded) */
    size_t pile = 0;
    for (size_t i = 0; (e->p.record & FT_REC_MU_PILE) && i < n; i++)
        pile += e->moved[i];
    *in_region = region;
    *moved = mobile;
    *moved_pile = pile;
}

static size_t ref_grain_count(const void *state) { return ((const ref_engine *)state)->cfg->n; }

static double ref_bottom_density(const void *state)
{
    return ft_config_bottom_density(((const ref_engine *)state)->cfg);
}

static const ft_totals *ref_totals(void *state) { return &current_loads(state)->totals; }
static const ft_loads *ref_loads(void *state) { return current_loads(state); }
static const ft_config *ref_config(void *state) { return ((ref_engine *)state)->cfg; }
static ft_rng *ref_rng(void *state) { return ((ref_engine *)state)->rng; }

static uint64_t ref_load_passes(const void *state)
{
    return ((const ref_engine *)state)->load_passes;
}

static ft_error ref_set_hook(void *state, ft_step_hook fn, void *ctx)
{
    ref_engine *e = state;
    e->hook = fn;
    e->hook_ctx = ctx;
    return FT_OK;
}

static ft_error ref_loads_of(const ft_params *p, const ft_sim_options *options,
                             const ft_config *cfg, ft_loads *loads)
{
    return ft_loads_compute_in(cfg, p->w_c, p->q, p->precision, options->exact, loads);
}

const ft_engine_ops ft_engine_ref = {
    ref_create, ref_destroy, ref_tap, ref_grain_count, ref_bottom_density, ref_totals,
    ref_loads,  ref_config,  ref_rng, ref_load_passes, ref_set_hook,       ref_loads_of,
};
