/* rules.c - the shared rules of rules.h as functions of the interface
 * (model.h), for the vectors and for other implementations' checkers:
 * R11(c)'s decisions, R12's bottom region and the observables' names. */
#include "rules.h"
#include "model_internal.h"

#include <math.h>

void ft_excitation_target(double u1, double u2, double p_up, int32_t *dx, int32_t *dy)
{
    if (dx == NULL || dy == NULL)
        return;
    ft_rule_target(u1, u2, p_up, dx, dy);
}

int ft_excitation_turns(int free_neighbours, double u3)
{
    return ft_rule_turns(free_neighbours, u3);
}

int32_t ft_obs_region_rows(int32_t height) { return ft_rule_region_rows(height); }

const char *ft_obs_name(size_t k)
{
    static const char *const names[FT_OBS_COUNT] = {"rho", "mu", "R", "phi", "N", "mu_pile"};
    return k < FT_OBS_COUNT ? names[k] : NULL;
}

double ft_config_bottom_density(const ft_config *cfg)
{
    if (cfg == NULL)
        return NAN;
    /* R12: grains in the region over sites in the region. */
    int32_t rows = ft_rule_region_rows(cfg->H);
    size_t grains = 0;
    for (size_t i = 0; i < cfg->n; i++)
        grains += cfg->grains[i].y < rows;
    return (double)grains / (double)ft_rule_region_sites(cfg->L, cfg->H);
}
