/* model_internal.h - the layout of a configuration and the lattice's inline
 * helpers, shared by the model's modules (not installed).
 *
 * Unit tests of the model may include it to look at the site map and the
 * grain list directly; everyone else uses frictris/model.h. */
#ifndef FT_MODEL_INTERNAL_H
#define FT_MODEL_INTERNAL_H

#include "frictris/model.h"

#include <stdbool.h>

/* R1/R2: the site map and the grain list.  grain_at[s] is the number of the
 * grain on site s (site order) or -1; grains[i] is where grain i stands.
 * They agree at all times: grain_at[index(grains[i])] == i for every i < n,
 * and exactly n sites are occupied. */
struct ft_config {
    int32_t L, H;
    size_t n_sites;
    int32_t *grain_at; /* n_sites entries */
    ft_grain *grains;  /* capacity n_sites, n used */
    size_t n;
};

/* Site index of (x, y), which must be a site: rows come in pairs of
 * 2L - 1 sites, an even row's L sites first. */
static inline size_t ft_site_index(int32_t L, int32_t x, int32_t y)
{
    size_t pair = (size_t)(y >> 1) * (size_t)(2 * L - 1);
    return pair + ((y & 1) ? (size_t)L + (size_t)(x >> 1) : (size_t)(x >> 1));
}

/* R1: (x, y) is a site. */
static inline bool ft_is_site(int32_t L, int32_t H, int32_t x, int32_t y)
{
    return y >= 0 && y < H && x >= 0 && x <= 2 * L - 2 && ((x + y) & 1) == 0;
}

/* The offsets of the neighbour directions of R1: UL (-1, +1), UR (+1, +1),
 * DL (-1, -1), DR (+1, -1). */
static inline int32_t ft_dx(ft_dir d) { return (d == FT_UL || d == FT_DL) ? -1 : +1; }
static inline int32_t ft_dy(ft_dir d) { return (d == FT_UL || d == FT_UR) ? +1 : -1; }

/* The other orientation. */
static inline ft_orient ft_other(ft_orient o) { return o == FT_A ? FT_B : FT_A; }

/* Moves grain g to (x, y), an empty site where R4 admits it; keeps the map
 * and the list in agreement (checked in Debug builds, with R3 around the
 * grain). */
void ft_config_move_grain(ft_config *cfg, size_t g, int32_t x, int32_t y);

/* Sets grain g's orientation to o, which R4 admits on its site (checked in
 * Debug builds). */
void ft_config_turn_grain(ft_config *cfg, size_t g, ft_orient o);

#endif /* FT_MODEL_INTERNAL_H */
