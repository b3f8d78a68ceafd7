/* ft_internal.h - layouts shared by the library's modules (not installed).
 *
 * Tests include this header to check the site map and the grain list
 * against each other; users of the library need only frictris.h.
 */
#ifndef FT_INTERNAL_H
#define FT_INTERNAL_H

#include "frictris.h"

#include <stdbool.h>

/* R1/R2: the site map and the grain list of a configuration.  grain_at[s]
 * is the number of the grain on site s (site order) or -1; grains[i] is
 * where grain i stands.  They agree at all times: grain_at[index(grains[i])]
 * == i for every i < n, and exactly n sites are occupied. */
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

/* Moves grain g to (x, y), a site that must be empty; keeps the map and the
 * list in agreement. */
void ft_config_move_grain(ft_config *cfg, size_t g, int32_t x, int32_t y);

/* Sets grain g's orientation. */
void ft_config_turn_grain(ft_config *cfg, size_t g, ft_orient o);

/* R11(c)'s decisions from the uniforms: the target's direction (dx, dy),
 * and whether u3 allows a turn.  Shared by the taps and the vectors' edge
 * tables. */
void ft_excitation_target(double u1, double u2, double p_up, int32_t *dx, int32_t *dy);
int ft_excitation_turns(double u3);

/* Checks one line of a text format (scene or map, spec/FORMATS.md section
 * 0): a UTF-8 byte-order mark on line 1, the line's length against
 * max_line, and that every byte is printable ASCII (CR and tab get their own
 * messages).  len excludes the LF. */
ft_error ft_text_check_line(const char *text, size_t len, const char *file, size_t line,
                            size_t max_line, ft_diag *diag);

/* Fills diag (which may be NULL) with code, place and a printf message. */
void ft_diag_set(ft_diag *diag, ft_error code, const char *file, size_t line, size_t column,
                 const char *fmt, ...) __attribute__((format(printf, 6, 7)));

#endif /* FT_INTERNAL_H */
