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

#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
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

/* ------------------------------------------- saved states (FORMATS 11) */

/* A refusal of ft_sim_check_saved: its part, its code. */
static ft_error saved_fault(ft_saved_part *part, ft_saved_part what, ft_error code)
{
    if (part != NULL)
        *part = what;
    return code;
}

/* R12's reals are in [0, 1], a zero +0 (as every writer writes it). */
static bool unit_real(double v) { return v >= 0.0 && v <= 1.0 && !signbit(v); }

/* v is k / n for an integer k in [0, n], divided as R12 divides (n <=
 * 2^24 < 2^53: v n rounds to k); *k learns it. */
static bool ratio_of(double v, size_t n, double *k)
{
    *k = floor(v * (double)n + 0.5);
    return n > 0 && *k <= (double)n && *k / (double)n == v;
}

/* Rules 1-3: the tap within the scene's, the box the scene's (unless the
 * map defines it), a configuration the model allows and relaxed. */
static ft_error check_place(const ft_params *p, const ft_config *cfg, const ft_obs *last,
                            ft_saved_part *part, ft_diag *diag)
{
    int32_t L = ft_config_width(cfg), H = ft_config_height(cfg);
    if (last->t > p->taps) {
        ft_diag_set(diag, FT_ERR_STATE, NULL, 0, 0,
                    "tap %llu: after the scene's last tap (taps = %llu)",
                    (unsigned long long)last->t, (unsigned long long)p->taps);
        return saved_fault(part, FT_SAVED_TAP, FT_ERR_STATE);
    }
    if (p->init != FT_INIT_MAP && (L != p->width || H != p->height)) {
        ft_diag_set(diag, FT_ERR_STATE, NULL, 0, 0,
                    "the map's box (width %ld, height %ld) is not the scene's (width %ld, "
                    "height %ld)",
                    (long)L, (long)H, (long)p->width, (long)p->height);
        return saved_fault(part, FT_SAVED_BOX, FT_ERR_STATE);
    }
    const char *why = NULL;
    ft_error err = ft_config_check(cfg, &why);
    if (err != FT_OK) {
        ft_diag_set(diag, err, NULL, 0, 0, "the map is not a configuration of the model: %s",
                    why != NULL ? why : ft_error_message(err));
        return saved_fault(part, FT_SAVED_CONFIG, err);
    }
    /* After any tap, and after every initial packing, each grain is stable
     * (R11(d), R7): the engines take the state as a map that needs no
     * relaxation, which then draws nothing and moves nothing. */
    size_t unstable = ft_config_unstable_count(cfg);
    if (unstable != 0) {
        ft_diag_set(diag, FT_ERR_STATE, NULL, 0, 0,
                    "%zu grain%s of the map %s not stable (R9): after a tap every grain is",
                    unstable, unstable > 1 ? "s" : "", unstable > 1 ? "are" : "is");
        return saved_fault(part, FT_SAVED_CONFIG, FT_ERR_STATE);
    }
    return FT_OK;
}

/* The smallest m in [1, hi] of which mu is a fraction k / m, and its k
 * (the fraction in lowest terms: distinct fractions of denominators up to
 * 2^24 are distinct doubles); 0 if there is none. */
static size_t mu_denominator(double mu, size_t hi, double *k)
{
    for (size_t m = 1; m <= hi; m++)
        if (ratio_of(mu, m, k))
            return m;
    return 0;
}

/* A refusal of one of last's observables: "NAME: " and the sentence. */
static ft_error obs_fault(ft_saved_part *part, ft_diag *diag, ft_saved_part what, ft_error code,
                          const char *fmt, ...) FT_PRINTF(5, 6);
static ft_error obs_fault(ft_saved_part *part, ft_diag *diag, ft_saved_part what, ft_error code,
                          const char *fmt, ...)
{
    char why[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    ft_diag_set(diag, code, NULL, 0, 0, "%s: %s", ft_obs_name((size_t)(what - FT_SAVED_RHO)), why);
    return saved_fault(part, what, code);
}

/* Rule 4: last's observables in their ranges (R12), and what the state
 * decides: N and rho the map's; mu and mu_pile fractions of the grains
 * that could move, and 0 where R12 says so or they are not recorded (the
 * engines then count nothing); R and phi 0 where no loads are computed
 * (R13), phi a fraction of N.  (R and phi are compared with
 * the loads by ft_sim_resume.) */
static ft_error check_obs(const ft_params *p, const ft_config *cfg, const ft_obs *o,
                          ft_saved_part *part, ft_diag *diag)
{
    size_t n = ft_config_grain_count(cfg);
    if (o->N != n) {
        ft_diag_set(diag, FT_ERR_STATE, NULL, 0, 0,
                    "N = %zu: the last observation's N is not the map's number of grains (%zu)",
                    o->N, n);
        return saved_fault(part, FT_SAVED_N, FT_ERR_STATE);
    }
    const double v[FT_OBS_COUNT] = {o->rho, o->mu, o->R, o->phi, 0.0, o->mu_pile};
    for (size_t k = 0; k < FT_OBS_COUNT; k++)
        if (!unit_real(v[k]))
            return obs_fault(part, diag, (ft_saved_part)(FT_SAVED_RHO + k), FT_ERR_RANGE,
                             "not in [0, 1] (R12: every observable is; a zero is +0)");
    double rho = ft_config_bottom_density(cfg), k_mu = 0.0, k_pile = 0.0, k_phi = 0.0;
    bool loads = n > 0 && (p->record & (FT_REC_R | FT_REC_PHI)) != 0;
    bool still = o->t == 0 || n == 0 || p->w_c <= 1.0; /* R12, R13: nothing moves */
    size_t region = ft_rule_region_sites(ft_config_width(cfg), ft_config_height(cfg));
    size_t m_max = n < region ? n : region;
    const ft_error bad = FT_ERR_STATE; /* values that disagree */
    if (memcmp(&o->rho, &rho, sizeof rho) != 0)
        return obs_fault(part, diag, FT_SAVED_RHO, bad,
                         "not the map's (R12: its grains in the bottom region over the region's "
                         "sites)");
    if (o->mu != 0.0 && (still || !(p->record & FT_REC_MU)))
        return obs_fault(part, diag, FT_SAVED_MU, bad,
                         "not 0, as R12 has it at tap 0, with N = 0 and with w_c <= 1 (nothing "
                         "moves), and frictris when mu is not recorded");
    if (o->mu != 0.0 && mu_denominator(o->mu, m_max, &k_mu) == 0)
        return obs_fault(part, diag, FT_SAVED_MU, bad,
                         "not a fraction k / m with m <= %zu, the lesser of N and the bottom "
                         "region's sites (R12: m is the region's grains at the start of the tap)",
                         m_max);
    if ((o->R != 0.0 || o->phi != 0.0) && !loads)
        return obs_fault(part, diag, o->R != 0.0 ? FT_SAVED_R : FT_SAVED_PHI, bad,
                         "not 0, as R12 has it with N = 0, and frictris when neither R nor phi "
                         "is recorded (no loads are computed: R13)");
    if (loads && !ratio_of(o->phi, n, &k_phi))
        return obs_fault(part, diag, FT_SAVED_PHI, bad,
                         "not a fraction of the N = %zu grains (R12: the frozen grains over N)", n);
    if (o->mu_pile != 0.0 && (still || !(p->record & FT_REC_MU_PILE)))
        return obs_fault(part, diag, FT_SAVED_MU_PILE, bad,
                         "not 0, as R12 has it at tap 0, with N = 0 and with w_c <= 1 (nothing "
                         "moves), and frictris when mu_pile is not recorded");
    if (o->mu_pile != 0.0 && !ratio_of(o->mu_pile, n, &k_pile))
        return obs_fault(part, diag, FT_SAVED_MU_PILE, bad,
                         "not a fraction of the N = %zu grains (R12: the grains that moved over N)",
                         n);
    if ((p->record & FT_REC_MU_PILE) && k_pile < k_mu)
        return obs_fault(part, diag, FT_SAVED_MU_PILE, bad,
                         "%llu of the pile's grains moved, fewer than the %llu of its bottom "
                         "region that mu counts at least (R12: mu_pile N >= mu n(t))",
                         (unsigned long long)k_pile, (unsigned long long)k_mu);
    return FT_OK;
}

/* Rule 9: R8 draws at least 2 raw outputs a grain of the rain, R11(c) 4
 * a grain a tap (N is constant during taps): count >= 4 N t (+ 2 N). */
static ft_error check_draws(const ft_params *p, const ft_obs *o, const ft_rng_state *rng,
                            ft_saved_part *part, ft_diag *diag)
{
    uint64_t n = o->N, rain = p->init == FT_INIT_RAIN ? 2 * n : 0;
    bool over = n > 0 && o->t > (UINT64_MAX - rain) / (4 * n);
    uint64_t need = over ? UINT64_MAX : 4 * n * o->t + rain;
    if (!over && rng->count >= need)
        return FT_OK;
    const char *rules = rain > 0 ? "R8: 2 a grain of the rain, R11(c): 4 a grain a tap"
                                 : "R11(c): 4 a grain a tap";
    if (over)
        ft_diag_set(diag, FT_ERR_STATE, NULL, 0, 0,
                    "N = %llu grains draw more than 2^64 - 1 raw outputs by tap %llu: no stream "
                    "has drawn so many (%s)",
                    (unsigned long long)n, (unsigned long long)o->t, rules);
    else
        ft_diag_set(diag, FT_ERR_STATE, NULL, 0, 0,
                    "%llu raw outputs drawn: fewer than the %llu that N = %llu grains draw by "
                    "tap %llu at least (%s)",
                    (unsigned long long)rng->count, (unsigned long long)need, (unsigned long long)n,
                    (unsigned long long)o->t, rules);
    return saved_fault(part, FT_SAVED_COUNT, FT_ERR_STATE);
}

ft_error ft_sim_check_saved(const ft_params *p, const ft_config *cfg, const ft_rng_state *rng,
                            const ft_obs *last, ft_saved_part *part, ft_diag *diag)
{
    ft_diag_clear(diag);
    (void)saved_fault(part, FT_SAVED_NONE, FT_OK);
    if (p == NULL || cfg == NULL || rng == NULL || last == NULL)
        return FT_ERR_ARG;
    ft_error err = ft_params_check(p, diag);
    if (err == FT_OK)
        err = check_place(p, cfg, last, part, diag);
    if (err == FT_OK)
        err = check_obs(p, cfg, last, part, diag);
    if (err == FT_OK)
        err = ft_rng_state_check(rng, p->seed, part, diag);
    if (err == FT_OK)
        err = check_draws(p, last, rng, part, diag);
    return err;
}

/* The observables a resumed state recomputes are those its saver
 * recorded, bit for bit: rho, N, and R and phi (0 when no loads are
 * computed: ft_sim_check_saved); mu and mu_pile are not recomputed. */
static bool same_obs(const ft_obs *a, const ft_obs *b)
{
    return a->t == b->t && a->N == b->N && memcmp(&a->rho, &b->rho, sizeof a->rho) == 0 &&
           memcmp(&a->R, &b->R, sizeof a->R) == 0 && memcmp(&a->phi, &b->phi, sizeof a->phi) == 0;
}

ft_error ft_sim_resume(const ft_params *p, const ft_config *cfg, const ft_rng_state *rng,
                       const ft_obs *last, const ft_sim_options *options, ft_sim **out)
{
    if (out != NULL)
        *out = NULL;
    if (p == NULL || cfg == NULL || rng == NULL || last == NULL || out == NULL)
        return FT_ERR_ARG;
    static const ft_sim_options none = {NULL, NULL, NULL, NULL, NULL};
    if (out == NULL)
        return FT_ERR_ARG;
    *out = NULL;
    if (options == NULL)
        options = &none;
    ft_error err = ft_sim_check_saved(p, cfg, rng, last, NULL, NULL);
    if (err != FT_OK)
        return err;
    ft_params run = *p;
    run.init = FT_INIT_MAP;
    run.max_grains = FT_NO_CAP;
    run.width = ft_config_width(cfg);
    run.height = ft_config_height(cfg);
    ft_sim *sim = NULL;
    err = sim_create(&run, p, cfg, options, &sim);
    if (err != FT_OK)
        return err;
    err = ft_rng_set_state(sim->ops->rng(sim->state), rng); /* checked: cannot fail */
    observe(sim, last->t, last->mu, last->mu_pile);
    if (err != FT_OK || !same_obs(&sim->obs, last)) {
        ft_sim_free(sim);
        return err != FT_OK ? err : FT_ERR_STATE;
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
