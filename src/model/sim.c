/* sim.c - a run (spec/MODEL.md, "Initial packing and run"): the parameters
 * checked, the engine they name (R14) chosen, and the observables of R12
 * recorded after the initial packing and after every tap.
 *
 * This is the only module that knows there is more than one engine: each is
 * a table of operations (engine.h), and everything the engines share (the
 * checks, which draws and steps can be shown, the observables, mu's
 * arithmetic) is written here once. */
#include "engine.h"
#include "rules.h"

#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

struct ft_sim {
    ft_params p;
    const ft_engine_ops *ops;
    void *state;
    ft_obs obs;
};

static const ft_engine_ops *engine_of(ft_engine e)
{
    return e == FT_ENGINE_FAST ? &ft_engine_fast : &ft_engine_ref;
}

/* What an engine and an arithmetic can do with these options. */
static ft_error supported(const ft_params *p, const ft_sim_options *options)
{
    /* The fast engine draws quietly, shows no steps and computes the loads
     * in binary64 only (R14). */
    if (p->engine == FT_ENGINE_FAST &&
        (options->hook != NULL || options->observer != NULL || p->precision != FT_PRECISION_DOUBLE))
        return FT_ERR_UNSUPPORTED;
    if (p->precision == FT_PRECISION_EXACT && options->exact == NULL)
        return FT_ERR_UNSUPPORTED;
    return FT_OK;
}

/* R12 for the configuration as it stands, at tap t with mobilities mu and
 * mu_pile.  R13: the loads only when a recorded observable needs them. */
static void observe(ft_sim *sim, uint64_t t, double mu, double mu_pile)
{
    size_t n = sim->ops->grain_count(sim->state);
    ft_obs obs = {t, sim->ops->bottom_density(sim->state), mu, 0.0, 0.0, n, mu_pile};
    if (n > 0 && (sim->p.record & (FT_REC_R | FT_REC_PHI))) {
        const ft_totals *tot = sim->ops->totals(sim->state);
        obs.R = (tot->WL + tot->WR) / (double)n;
        obs.phi = (double)tot->n_frozen / (double)n;
    }
    sim->obs = obs;
}

/* run's parameters and options checked, then the engine run names made
 * from initial; the simulation shows the parameters shown, in run's box. */
static ft_error sim_create(const ft_params *run, const ft_params *shown, const ft_config *initial,
                           const ft_sim_options *options, ft_sim **out)
{
    ft_error err = ft_params_check(run, NULL);
    if (err == FT_OK)
        err = supported(run, options);
    if (err != FT_OK)
        return err;
    ft_sim *sim = calloc(1, sizeof *sim);
    if (sim == NULL)
        return FT_ERR_NOMEM;
    sim->p = *shown;
    sim->p.width = run->width;
    sim->p.height = run->height;
    sim->ops = engine_of(run->engine);
    err = sim->ops->create(run, initial, options, &sim->state);
    if (err != FT_OK) {
        free(sim);
        return err;
    }
    *out = sim;
    return FT_OK;
}

ft_error ft_sim_new(const ft_params *p, const ft_config *initial, const ft_sim_options *options,
                    ft_sim **out)
{
    if (out != NULL)
        *out = NULL;
    if (p == NULL || out == NULL)
        return FT_ERR_ARG;
    static const ft_sim_options none = {NULL, NULL, NULL, NULL, NULL};
    *out = NULL;
    if (options == NULL)
        options = &none;
    ft_params run = *p;
    if (run.init == FT_INIT_MAP) {
        if (initial == NULL)
            return FT_ERR_ARG;
        /* a run starts from a state the model allows (R1-R3): a reader
         * checks its maps, but ft_config_place_unchecked builds others */
        ft_error bad = ft_config_check(initial, NULL);
        if (bad != FT_OK)
            return bad;
        run.width = ft_config_width(initial); /* the map defines the box */
        run.height = ft_config_height(initial);
    }
    ft_error err = sim_create(&run, &run, initial, options, out);
    if (err == FT_OK)
        observe(*out, 0, 0.0, 0.0); /* R12: t = 0, mu = mu_pile = 0 */
    return err;
}

/* The observables of a resumed state are those its saver recorded, bit
 * for bit (what R12 computes from the configuration; mu and mu_pile are
 * not). */
static bool same_obs(const ft_obs *a, const ft_obs *b, unsigned record)
{
    bool loads = a->N > 0 && (record & (FT_REC_R | FT_REC_PHI));
    return a->t == b->t && a->N == b->N && memcmp(&a->rho, &b->rho, sizeof a->rho) == 0 &&
           (!loads || (memcmp(&a->R, &b->R, sizeof a->R) == 0 &&
                       memcmp(&a->phi, &b->phi, sizeof a->phi) == 0));
}

ft_error ft_sim_resume(const ft_params *p, const ft_config *cfg, const ft_rng_state *rng,
                       const ft_obs *last, const ft_sim_options *options, ft_sim **out)
{
    if (out != NULL)
        *out = NULL;
    if (p == NULL || cfg == NULL || rng == NULL || last == NULL || out == NULL)
        return FT_ERR_ARG;
    static const ft_sim_options none = {NULL, NULL, NULL, NULL, NULL};
    *out = NULL;
    if (options == NULL)
        options = &none;
    if (rng->index > FT_RNG_WORDS)
        return FT_ERR_RANGE;
    if (last->t > p->taps || (p->init != FT_INIT_MAP && (ft_config_width(cfg) != p->width ||
                                                         ft_config_height(cfg) != p->height)))
        return FT_ERR_STATE;
    ft_error err = ft_config_check(cfg, NULL);
    if (err != FT_OK)
        return err;
    /* After any tap, and after every initial packing, each grain is stable
     * (R11(d), R7): the engines take the state as a map that needs no
     * relaxation, which then draws nothing and moves nothing. */
    if (ft_config_unstable_count(cfg) != 0)
        return FT_ERR_STATE;
    ft_params run = *p;
    run.init = FT_INIT_MAP;
    run.max_grains = FT_NO_CAP;
    run.width = ft_config_width(cfg);
    run.height = ft_config_height(cfg);
    ft_sim *sim = NULL;
    err = sim_create(&run, p, cfg, options, &sim);
    if (err != FT_OK)
        return err;
    (void)ft_rng_set_state(sim->ops->rng(sim->state), rng); /* its index is checked */
    observe(sim, last->t, last->mu, last->mu_pile);
    if (!same_obs(&sim->obs, last, sim->p.record)) {
        ft_sim_free(sim);
        return FT_ERR_STATE;
    }
    *out = sim;
    return FT_OK;
}

void ft_sim_free(ft_sim *sim)
{
    if (sim == NULL)
        return;
    sim->ops->destroy(sim->state);
    free(sim);
}

ft_error ft_sim_set_hook(ft_sim *sim, ft_step_hook fn, void *ctx)
{
    if (sim == NULL)
        return FT_ERR_ARG;
    return sim->ops->set_hook(sim->state, fn, ctx);
}

void ft_sim_tap(ft_sim *sim)
{
    if (sim == NULL)
        return;
    uint64_t t = sim->obs.t + 1;
    size_t in_region = 0, moved = 0, moved_pile = 0;
    sim->ops->tap(sim->state, t, &in_region, &moved, &moved_pile);
    /* R12: mu over the grains that started the tap in the bottom region;
     * mu_pile over every grain (0 if N = 0). */
    bool track_mu = (sim->p.record & FT_REC_MU) != 0;
    size_t n = sim->ops->grain_count(sim->state);
    observe(sim, t, track_mu && in_region > 0 ? (double)moved / (double)in_region : 0.0,
            n > 0 ? (double)moved_pile / (double)n : 0.0);
}

const ft_obs *ft_sim_observe(const ft_sim *sim) { return sim == NULL ? NULL : &sim->obs; }
const ft_params *ft_sim_params(const ft_sim *sim) { return sim == NULL ? NULL : &sim->p; }
const ft_config *ft_sim_config(ft_sim *sim)
{
    return sim == NULL ? NULL : sim->ops->config(sim->state);
}
ft_rng *ft_sim_rng(ft_sim *sim) { return sim == NULL ? NULL : sim->ops->rng(sim->state); }
const ft_loads *ft_sim_loads(ft_sim *sim)
{
    return sim == NULL ? NULL : sim->ops->loads(sim->state);
}
uint64_t ft_sim_load_passes(const ft_sim *sim)
{
    return sim == NULL ? 0 : sim->ops->load_passes(sim->state);
}

ft_error ft_sim_loads_of(const ft_params *p, const ft_sim_options *options, const ft_config *cfg,
                         ft_loads *loads)
{
    if (p == NULL || cfg == NULL || loads == NULL)
        return FT_ERR_ARG;
    static const ft_sim_options none = {NULL, NULL, NULL, NULL, NULL};
    if (options == NULL)
        options = &none;
    if (loads->n_sites != ft_config_site_count(cfg))
        return FT_ERR_STATE;
    if ((unsigned)p->engine >= FT_ENGINE_COUNT || (unsigned)p->precision >= FT_PRECISION_COUNT)
        return FT_ERR_ARG;
    if (!ft_rule_loads_domain(p->w_c, p->q))
        return FT_ERR_RANGE;
    ft_error err = supported(p, options);
    if (err != FT_OK)
        return err;
    return engine_of(p->engine)->loads_of(p, options, cfg, loads);
}
