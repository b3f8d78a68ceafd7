/* engine.h - what an engine is (spec/MODEL.md R14), as the simulation
 * module sees it (not installed).
 *
 * An engine computes R1-R13 in its own data structures.  sim.c holds one
 * table of operations per engine and is the only module that knows there is
 * more than one; the observables (R12) and the checks of the parameters are
 * sim.c's, written once for all engines. */
#ifndef FT_ENGINE_H
#define FT_ENGINE_H

#include "frictris/model.h"

typedef struct ft_engine_ops {
    /* The initial packing of p (a checked copy: for init = map its box is
     * initial's, which is not NULL), with options' observers and exact
     * arithmetic (options is not NULL; sim.c has refused what the engine
     * does not support).  FT_ERR_NOMEM. */
    ft_error (*create)(const ft_params *p, const ft_config *initial, const ft_sim_options *options,
                       void **state);
    void (*destroy)(void *state);
    /* R11: tap number t; *in_region receives the grains that started the
     * tap in the bottom region, *moved those of them that moved or turned
     * (only when mu is recorded; else 0), *moved_pile every grain that
     * moved or turned (only when mu_pile is recorded; else 0). */
    void (*tap)(void *state, uint64_t t, size_t *in_region, size_t *moved, size_t *moved_pile);
    size_t (*grain_count)(const void *state);
    /* R12's rho of the configuration as it stands. */
    double (*bottom_density)(const void *state);
    /* R10's totals, and the loads by site, of the configuration as it
     * stands (computed now if stale). */
    const ft_totals *(*totals)(void *state);
    const ft_loads *(*loads)(void *state);
    /* The configuration as it stands, numbered in site order after a tap. */
    const ft_config *(*config)(void *state);
    ft_rng *(*rng)(void *state);
    uint64_t (*load_passes)(const void *state);
    /* FT_OK, or FT_ERR_UNSUPPORTED for an engine that shows no steps. */
    ft_error (*set_hook)(void *state, ft_step_hook fn, void *ctx);
    /* The loads of cfg as it stands for p's w_c and q (loads prepared for
     * cfg's box). */
    ft_error (*loads_of)(const ft_params *p, const ft_sim_options *options, const ft_config *cfg,
                         ft_loads *loads);
} ft_engine_ops;

extern const ft_engine_ops ft_engine_ref;  /* engine_ref.c */
extern const ft_engine_ops ft_engine_fast; /* engine_fast.c */

#endif /* FT_ENGINE_H */
