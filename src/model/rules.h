/* rules.h - the rules that every engine and every arithmetic of the loads
 * applies, written once (not installed).
 *
 * The reference path (loads.c, engine_ref.c), the fast engine
 * (engine_fast.c, fast_loads.c) and the precision modes (precision.c,
 * frictris_exact through ft_loads_plan) include these inline functions
 * rather than restating the rules, so that a rule changed here changes in
 * every engine, and the vectors (which the reference path writes) pin it
 * for all of them. */
#ifndef FT_RULES_H
#define FT_RULES_H

#include "frictris/model.h"

#include <stdbool.h>

/* ------------------------------------------------------------- R10 */

/* R10: an obstacle is effective if it is a grain or the floor, or a wall
 * while the giver is frozen. */
static inline bool ft_rule_effective(ft_obstacle_kind kind, bool frozen)
{
    switch (kind) {
    case FT_OBS_GRAIN:
    case FT_OBS_FLOOR: return true;
    case FT_OBS_WALL_LEFT:
    case FT_OBS_WALL_RIGHT: return frozen;
    case FT_OBS_NONE: break;
    }
    return false;
}

/* R10: a grain is frozen when its load reaches w_c; a load equal to w_c is
 * frozen. */
static inline bool ft_rule_frozen(double load, double w_c) { return load >= w_c; }

/* R10's domain: w_c >= 0 (+inf allowed), q in [0, 1]; NaN is neither. */
static inline bool ft_rule_loads_domain(double w_c, double q)
{
    return w_c >= 0.0 && q >= 0.0 && q <= 1.0;
}

/* R10: the shares a grain of load `load` hands on, given which of its
 * obstacles (a, in its axis direction, and b) are effective: q load to a
 * and load - q load to b when both are, the whole load to the one that is,
 * and nothing when neither is (the load is unsupported: returns false).
 * Receivers add a's share before b's (it matters when both are the
 * floor).  Defined for each arithmetic T by FT_RULE_DEFINE_SHARES. */
#define FT_RULE_DEFINE_SHARES(NAME, T)                                                             \
    static inline bool NAME(T load, T q, bool ea, bool eb, T *va, T *vb)                           \
    {                                                                                              \
        *va = 0;                                                                                   \
        *vb = 0;                                                                                   \
        if (ea && eb) {                                                                            \
            T share = q * load;                                                                    \
            *va = share;                                                                           \
            *vb = load - share;                                                                    \
        } else if (ea) {                                                                           \
            *va = load;                                                                            \
        } else if (eb) {                                                                           \
            *vb = load;                                                                            \
        } else {                                                                                   \
            return false;                                                                          \
        }                                                                                          \
        return true;                                                                               \
    }
FT_RULE_DEFINE_SHARES(ft_rule_shares, double)

/* R10's order of evaluation: rows from the top; in a row, the A grains left
 * to right (same-row shares go from an A at x to the A at x + 2), then the
 * B grains right to left (from a B at x to the B at x - 2).  The order
 * visits every site twice, once for each orientation: visit(ctx, x, y, o)
 * then looks whether site (x, y) holds a grain of orientation o.  (A static
 * visitor is inlined where the order is used.) */
typedef void (*ft_rule_visit)(void *ctx, int32_t x, int32_t y, ft_orient o);

static inline void ft_rule_order(int32_t L, int32_t H, ft_rule_visit visit, void *ctx)
{
    for (int32_t y = H - 1; y >= 0; y--) {
        int32_t first = y & 1, last = 2 * L - 2 - first;
        for (int32_t x = first; x <= last; x += 2)
            visit(ctx, x, y, FT_A);
        for (int32_t x = last; x >= first; x -= 2)
            visit(ctx, x, y, FT_B);
    }
}

/* ------------------------------------------------------------- R7 */

/* R7: where both ways down are open, a falling grain goes DL (dx = -1) when
 * coin() is true and DR (dx = +1) when it is false; without a branch, since
 * a coin is as likely one way as the other. */
static inline int32_t ft_rule_fall_dx(int coin) { return 1 - 2 * coin; }

/* ---------------------------------------------------------- R11(c) */

/* R11(c): the target of an excitation step: up if u1 < p_up, else down;
 * left if u2 < 0.5, else right. */
static inline void ft_rule_target(double u1, double u2, double p_up, int32_t *dx, int32_t *dy)
{
    *dy = u1 < p_up ? +1 : -1;
    *dx = u2 < 0.5 ? -1 : +1;
}

/* R11(c): a grain turns when at least 3 of its neighbour positions (UL, UR,
 * DL, DR) are free (empty sites, or outside the box) and u3 < 0.5 (and R4
 * admits the other orientation on its site, which the engine checks). */
static inline bool ft_rule_turns(int free_neighbours, double u3)
{
    return free_neighbours >= 3 && u3 < 0.5;
}

/* ------------------------------------------------------------- R12 */

/* R12: the bottom region is the max(1, floor(H / 4)) lowest rows. */
static inline int32_t ft_rule_region_rows(int32_t H) { return H / 4 > 1 ? H / 4 : 1; }

/* R12: the sites of the bottom region of an L x H box: even rows have L,
 * odd rows L - 1. */
static inline size_t ft_rule_region_sites(int32_t L, int32_t H)
{
    size_t rows = (size_t)ft_rule_region_rows(H);
    return (rows + 1) / 2 * (size_t)L + rows / 2 * (size_t)(L - 1);
}

#endif /* FT_RULES_H */
