/* tap.c - the initial packing, taps and relaxation (R5, R8, R11), and the
 * observables recorded after each of them (R12, R13).
 *
 * This is the reference path: one plain loop per rule, in the order the
 * spec states it.  The loads are computed only when a rule or a recorded
 * observable reads them (R13), and then once per configuration. */
#include "ft_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

struct ft_sim {
    ft_scene scene;
    ft_config *cfg;
    ft_rng *rng;
    ft_loads loads;
    bool loads_valid;     /* loads describe cfg as it stands */
    uint64_t load_passes; /* R10 passes made so far */
    uint8_t *moved;       /* per grain number: translated or turned this tap */
    uint8_t *frozen;      /* per grain number: frozen for this tap (schedule = tap) */
    ft_obs obs;
    ft_step_hook hook;
    void *hook_ctx;
    ft_fast *fast;        /* engine = fast: the grid computes; cfg is a copy */
    ft_precision_work *prec; /* R15: precision != double */
    bool cfg_stale;       /* engine = fast: cfg must be rebuilt from the grid */
};

static void sim_hook(ft_sim *sim, const char *what, int64_t grain)
{
    if (sim->hook != NULL)
        sim->hook(sim->hook_ctx, sim->cfg, what, grain);
}

/* The loads of the configuration as it stands, computed if stale. */
static const ft_loads *current_loads(ft_sim *sim)
{
    if (sim->fast != NULL) {
        if (!ft_fast_loads_valid(sim->fast) || !sim->loads_valid) {
            if (!ft_fast_loads_valid(sim->fast))
                ft_fast_compute_loads(sim->fast, sim->scene.w_c, sim->scene.q);
            ft_fast_loads_by_site(sim->fast, &sim->loads);
            sim->loads_valid = true;
        }
        return &sim->loads;
    }
    if (!sim->loads_valid) {
        if (sim->prec != NULL) /* R15 */
            ft_loads_compute_work(sim->prec, sim->cfg, sim->scene.w_c, sim->scene.q, &sim->loads);
        else
            ft_loads_compute(sim->cfg, sim->scene.w_c, sim->scene.q, &sim->loads);
        sim->loads_valid = true;
        sim->load_passes++;
    }
    return &sim->loads;
}

/* R11(d): sweeps in site order until one moves no grain.  Returns 1 if any
 * grain fell. */
static int relax(ft_sim *sim, uint64_t t)
{
    ft_config *cfg = sim->cfg;
    int any = 0;
    for (uint64_t sweep = 0;; sweep++) {
        size_t moves = 0;
        ft_rng_set_purpose(sim->rng, "fall", t, sweep, -1, 0);
        for (int32_t y = 0; y < cfg->H; y++) {
            for (int32_t x = y & 1; x <= 2 * cfg->L - 2; x += 2) {
                int32_t g = cfg->grain_at[ft_site_index(cfg->L, x, y)];
                if (g < 0)
                    continue;
                size_t m = ft_fall(cfg, (size_t)g, sim->rng, sim->hook, sim->hook_ctx);
                if (m > 0 && sim->moved != NULL)
                    sim->moved[g] = 1;
                moves += m;
            }
        }
        sim_hook(sim, "sweep", -1);
        if (moves == 0)
            return any;
        any = 1;
        sim->loads_valid = false;
    }
}

int32_t ft_region_rows(int32_t height) { return height / 4 > 1 ? height / 4 : 1; }

double ft_config_bottom_density(const ft_config *cfg)
{
    /* R12: grains in the region over sites in the region. */
    int32_t rows = ft_region_rows(cfg->H);
    size_t sites = 0, grains = 0;
    for (int32_t y = 0; y < rows; y++)
        sites += ft_config_row_sites(cfg, y);
    for (size_t i = 0; i < cfg->n; i++)
        grains += cfg->grains[i].y < rows;
    return (double)grains / (double)sites;
}

/* R12 for the configuration as it stands; mu is given by the caller. */
static void observe(ft_sim *sim, uint64_t t, double mu)
{
    size_t n = sim->fast ? ft_fast_count(sim->fast) : sim->cfg->n;
    double rho = sim->fast ? ft_fast_bottom_density(sim->fast) : ft_config_bottom_density(sim->cfg);
    ft_obs obs = {t, rho, mu, 0.0, 0.0, n};
    /* R13: loads only when a recorded observable needs them. */
    if (n > 0 && (sim->scene.record & (FT_REC_R | FT_REC_PHI))) {
        const ft_totals *tot;
        if (sim->fast != NULL) {
            if (!ft_fast_loads_valid(sim->fast)) {
                ft_fast_compute_loads(sim->fast, sim->scene.w_c, sim->scene.q);
                sim->loads_valid = false; /* the by-site copy is stale */
            }
            tot = ft_fast_totals(sim->fast);
        } else {
            tot = &current_loads(sim)->totals;
        }
        obs.R = (tot->WL + tot->WR) / (double)n;
        obs.phi = (double)tot->n_frozen / (double)n;
    }
    sim->obs = obs;
}

/* engine = fast: the initial packing on the grid (the same draws as the
 * reference path's, from the engine's own copy of the stream). */
static ft_error fast_start(ft_sim *sim, const ft_scene *scene, const ft_config *initial)
{
    int32_t L = scene->init == FT_INIT_MAP ? initial->L : scene->width;
    int32_t H = scene->init == FT_INIT_MAP ? initial->H : scene->height;
    ft_error err = ft_fast_new(L, H, scene->seed, &sim->fast);
    if (err != FT_OK)
        return err;
    switch (scene->init) {
    case FT_INIT_RAIN: err = ft_fast_rain(sim->fast, scene->max_grains); break;
    case FT_INIT_GROUND:
        for (int32_t y = 0; y < H && err == FT_OK; y++)
            for (int32_t x = y & 1; x <= 2 * L - 2; x += 2)
                (void)ft_fast_place(sim->fast, x, y, (y & 1) ? FT_B : FT_A);
        break;
    case FT_INIT_MAP:
        err = ft_fast_from_config(sim->fast, initial);
        if (err == FT_OK)
            ft_fast_relax_all(sim->fast);
        break;
    }
    ft_fast_clear_candidates(sim->fast);
    sim->cfg_stale = true;
    return err;
}

ft_error ft_sim_new(const ft_scene *scene, const ft_config *initial, ft_sim **out)
{
    return ft_sim_new_with(scene, initial, NULL, out);
}

ft_error ft_sim_new_with(const ft_scene *scene, const ft_config *initial,
                         const ft_sim_options *options, ft_sim **out)
{
    ft_sim_options none = {NULL, NULL, NULL, NULL};
    if (options == NULL)
        options = &none;
    *out = NULL;
    ft_error err = ft_scene_validate(scene, NULL);
    if (err != FT_OK)
        return err;
    if (scene->init == FT_INIT_MAP && initial == NULL)
        return FT_ERR_EMPTY;
    ft_sim *sim = calloc(1, sizeof *sim);
    if (sim == NULL)
        return FT_ERR_NOMEM;
    sim->scene = *scene;
    sim->hook = options->hook;
    sim->hook_ctx = options->hook_ctx;
    if (scene->engine == FT_ENGINE_FAST) {
        /* The fast engine keeps its own stream and grid and shows no steps
         * or draws: hooks and draw logs need the reference path. */
        if (options->hook != NULL || options->observer != NULL) {
            free(sim);
            return FT_ERR_USAGE;
        }
        err = fast_start(sim, scene, initial);
        if (err == FT_OK) /* a box for ft_sim_config()'s copy and the loads by site */
            err = ft_config_new(scene->init == FT_INIT_MAP ? initial->L : scene->width,
                                scene->init == FT_INIT_MAP ? initial->H : scene->height, &sim->cfg);
        if (err == FT_OK) {
            sim->scene.width = sim->cfg->L;
            sim->scene.height = sim->cfg->H;
            err = ft_loads_init(&sim->loads, sim->cfg);
        }
        if (err != FT_OK) {
            ft_sim_free(sim);
            return err;
        }
        observe(sim, 0, 0.0);
        *out = sim;
        return FT_OK;
    }
    err = ft_rng_new(scene->seed, &sim->rng);
    if (err == FT_OK && options->observer != NULL)
        ft_rng_set_observer(sim->rng, options->observer, options->observer_ctx);
    if (err == FT_OK) {
        switch (scene->init) {
        case FT_INIT_RAIN: err = ft_config_new(scene->width, scene->height, &sim->cfg); break;
        case FT_INIT_GROUND: err = ft_config_new_ground(scene->width, scene->height, &sim->cfg); break;
        case FT_INIT_MAP: err = ft_config_copy(initial, &sim->cfg); break;
        }
    }
    if (err == FT_OK) {
        sim->scene.width = sim->cfg->L;
        sim->scene.height = sim->cfg->H;
        err = ft_loads_init(&sim->loads, sim->cfg);
    }
    if (err == FT_OK) {
        sim->moved = calloc(sim->cfg->n_sites, 1);
        sim->frozen = calloc(sim->cfg->n_sites, 1);
        if (sim->moved == NULL || sim->frozen == NULL)
            err = FT_ERR_NOMEM;
    }
    if (err == FT_OK && scene->precision != FT_PRECISION_DOUBLE)
        err = ft_precision_work_new(sim->cfg, scene->precision, &sim->prec);
    if (err != FT_OK) {
        ft_sim_free(sim);
        return err;
    }
    if (scene->init == FT_INIT_RAIN)
        err = ft_rain(sim->cfg, scene->max_grains, sim->rng, sim->hook, sim->hook_ctx); /* R8 */
    else if (scene->init == FT_INIT_MAP)
        (void)relax(sim, 0); /* a map is relaxed before it is the initial packing */
    if (err != FT_OK) {
        ft_sim_free(sim);
        return err;
    }
    ft_config_renumber(sim->cfg);
    observe(sim, 0, 0.0); /* R12: t = 0, mu = 0 */
    *out = sim;
    return FT_OK;
}

void ft_sim_free(ft_sim *sim)
{
    if (sim == NULL)
        return;
    ft_config_free(sim->cfg);
    ft_fast_free(sim->fast);
    ft_precision_work_free(sim->prec);
    ft_rng_free(sim->rng);
    ft_loads_release(&sim->loads);
    free(sim->moved);
    free(sim->frozen);
    free(sim);
}

void ft_sim_set_hook(ft_sim *sim, ft_step_hook fn, void *ctx)
{
    sim->hook = fn;
    sim->hook_ctx = ctx;
}

/* R11(c): free neighbour positions of (x, y): empty sites, or positions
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

void ft_excitation_target(double u1, double u2, double p_up, int32_t *dx, int32_t *dy)
{
    /* R11(c): up if u1 < p_up else down; left if u2 < 0.5 else right */
    *dy = u1 < p_up ? +1 : -1;
    *dx = u2 < 0.5 ? -1 : +1;
}

int ft_excitation_turns(double u3) { return u3 < 0.5; /* R11(c), with the other conditions */ }

/* Is grain i frozen now?  (R11(b))  For schedule = move, the loads of the
 * configuration as it stands: recomputed after a step that changed it, and
 * only then (current_loads() recomputes only stale loads). */
static bool is_frozen(ft_sim *sim, size_t i)
{
    if (isinf(sim->scene.w_c))
        return false; /* R13: w_c = inf freezes nothing and needs no loads */
    if (sim->scene.schedule == FT_SCHEDULE_TAP)
        return sim->frozen[i];
    ft_grain g = sim->cfg->grains[i];
    return current_loads(sim)->frozen[ft_site_index(sim->cfg->L, g.x, g.y)];
}

void ft_sim_tap(ft_sim *sim)
{
    ft_config *cfg = sim->cfg;
    const ft_scene *sc = &sim->scene;
    uint64_t t = sim->obs.t + 1;
    bool track_mu = (sc->record & FT_REC_MU) != 0; /* mu's bookkeeping only if recorded */

    if (sim->fast != NULL) {
        ft_fast_params fp = {sc->w_c, sc->q, sc->p_up, sc->schedule == FT_SCHEDULE_MOVE, track_mu, NULL,
                             NULL};
        ft_fast_tap_result r = ft_fast_tap(sim->fast, &fp);
        sim->cfg_stale = true;
        sim->loads_valid = false;
        observe(sim, t, track_mu && r.in_region > 0
                            ? (double)r.moved_in_region / (double)r.in_region : 0.0);
        return;
    }

    /* (a) number the grains in site order; those of the bottom region are
     * then 0 .. in_region - 1. */
    ft_config_renumber(cfg);
    size_t n = cfg->n;
    int32_t rows = ft_region_rows(cfg->H);
    size_t in_region = 0;
    while (in_region < n && cfg->grains[in_region].y < rows)
        in_region++;
    memset(sim->moved, 0, n);

    /* (b) schedule = tap: frozen fixed by the loads at the start of the tap. */
    if (sc->schedule == FT_SCHEDULE_TAP && !isinf(sc->w_c)) {
        const ft_loads *ld = current_loads(sim);
        for (size_t i = 0; i < n; i++)
            sim->frozen[i] = ld->frozen[ft_site_index(cfg->L, cfg->grains[i].x, cfg->grains[i].y)];
    }

    /* (c) excitation: N steps of four draws each. */
    for (size_t step = 0; step < n; step++) {
        ft_rng_set_purpose(sim->rng, "pick", t, step, -1, 0);
        size_t i = ft_rng_index(sim->rng, (uint32_t)n);
        /* Frozen is read when the grain is drawn; the three uniforms are
         * drawn whether or not it is (R11(c)). */
        bool frozen = is_frozen(sim, i);
        ft_rng_set_purpose(sim->rng, "u1", t, step, (int64_t)i, frozen);
        double u1 = ft_rng_uniform(sim->rng);
        ft_rng_set_purpose(sim->rng, "u2", t, step, (int64_t)i, frozen);
        double u2 = ft_rng_uniform(sim->rng);
        ft_rng_set_purpose(sim->rng, "u3", t, step, (int64_t)i, frozen);
        double u3 = ft_rng_uniform(sim->rng);
        if (frozen)
            continue;
        ft_grain g = cfg->grains[i];
        int32_t dx, dy;
        ft_excitation_target(u1, u2, sc->p_up, &dx, &dy);
        int32_t tx = g.x + dx, ty = g.y + dy;
        bool changed = false;
        if (ft_admissible(cfg, tx, ty, g.o, (int64_t)i)) {
            ft_config_move_grain(cfg, i, tx, ty);
            changed = true;
            sim_hook(sim, "move", (int64_t)i);
        }
        g = cfg->grains[i];
        ft_orient other = g.o == FT_A ? FT_B : FT_A;
        if (free_neighbours(cfg, g.x, g.y) >= 3 && ft_excitation_turns(u3) &&
            ft_admissible(cfg, g.x, g.y, other, (int64_t)i)) {
            ft_config_turn_grain(cfg, i, other);
            changed = true;
            sim_hook(sim, "turn", (int64_t)i);
        }
        if (changed) {
            /* schedule = move: the loads are stale now; is_frozen()
             * recomputes them, once, when the next grain is drawn. */
            sim->moved[i] = 1;
            sim->loads_valid = false;
        }
    }

    /* (d) relaxation. */
    (void)relax(sim, t);

    /* R12: mu over the grains that started the tap in the bottom region
     * (when it is recorded). */
    size_t mobile = 0;
    for (size_t i = 0; track_mu && i < in_region; i++)
        mobile += sim->moved[i];
    observe(sim, t, track_mu && in_region > 0 ? (double)mobile / (double)in_region : 0.0);
}

ft_obs ft_sim_observe(const ft_sim *sim) { return sim->obs; }

const ft_config *ft_sim_config(const ft_sim *sim)
{
    ft_sim *s = (ft_sim *)sim; /* a cache: the configuration itself is unchanged */
    if (s->fast != NULL && s->cfg_stale) {
        ft_fast_fill_config(s->fast, s->cfg);
        s->cfg_stale = false;
    }
    return s->cfg;
}

ft_rng *ft_sim_rng(ft_sim *sim) { return sim->rng; }
const ft_loads *ft_sim_loads(ft_sim *sim) { return current_loads(sim); }
uint64_t ft_sim_load_passes(const ft_sim *sim)
{
    return sim->fast ? ft_fast_load_passes(sim->fast) : sim->load_passes;
}
