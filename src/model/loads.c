/* loads.c - obstacles (R9) and apparent weights (R10), the reference path.
 *
 * The loads are a single pass over the grains in the order R10 fixes
 * (rules.h), each grain handing its load to its effective obstacles.  That
 * order makes every giver of a grain come before it, and pins the order of
 * the floating-point additions, so that the binary64 results are the same in
 * every conforming implementation. */
#include "model_internal.h"
#include "rules.h"

#include <stdlib.h>
#include <string.h>

/* True if (x, y) is a site holding an o-grain other than the one on (sx, sy). */
static bool blocks(const ft_config *cfg, int32_t x, int32_t y, ft_orient o, int32_t sx, int32_t sy)
{
    if ((x == sx && y == sy) || !ft_is_site(cfg->L, cfg->H, x, y))
        return false;
    int32_t g = cfg->grain_at[ft_site_index(cfg->L, x, y)];
    return g >= 0 && cfg->grains[g].o == o;
}

ft_obstacle ft_config_obstacle(const ft_config *cfg, int32_t x, int32_t y, ft_dir d)
{
    if (cfg == NULL || (d != FT_DL && d != FT_DR) || !ft_is_site(cfg->L, cfg->H, x, y))
        return (ft_obstacle){FT_OBS_NONE, 0, 0};
    int32_t self = cfg->grain_at[ft_site_index(cfg->L, x, y)];
    if (self < 0)
        return (ft_obstacle){FT_OBS_NONE, 0, 0};
    ft_orient o = cfg->grains[self].o;
    int32_t tx = x + ft_dx(d), ty = y - 1;
    /* R9, in the order it lists the cases. */
    if (y == 0)
        return (ft_obstacle){FT_OBS_FLOOR, 0, 0};
    if (tx < 0)
        return (ft_obstacle){FT_OBS_WALL_LEFT, 0, 0};
    if (tx > 2 * cfg->L - 2)
        return (ft_obstacle){FT_OBS_WALL_RIGHT, 0, 0};
    if (cfg->grain_at[ft_site_index(cfg->L, tx, ty)] >= 0)
        return (ft_obstacle){FT_OBS_GRAIN, tx, ty};
    if (ft_config_admissible(cfg, tx, ty, o, self))
        return (ft_obstacle){FT_OBS_NONE, 0, 0};
    /* T is inadmissible: an o-grain stands at one of T's o-axis neighbours.
     * The lower of the two (DL of T for A, DR of T for B) wins a tie; the
     * upper one (UR for A, UL for B) may be g itself, which never counts. */
    ft_dir lower = (o == FT_A) ? FT_DL : FT_DR;
    ft_dir upper = (o == FT_A) ? FT_UR : FT_UL;
    int32_t lx = tx + ft_dx(lower), ly = ty + ft_dy(lower);
    if (blocks(cfg, lx, ly, o, x, y))
        return (ft_obstacle){FT_OBS_GRAIN, lx, ly};
    return (ft_obstacle){FT_OBS_GRAIN, tx + ft_dx(upper), ty + ft_dy(upper)};
}

int ft_config_stable(const ft_config *cfg, int32_t x, int32_t y)
{
    if (cfg == NULL)
        return 0;
    return ft_config_obstacle(cfg, x, y, FT_DL).kind != FT_OBS_NONE &&
           ft_config_obstacle(cfg, x, y, FT_DR).kind != FT_OBS_NONE;
}

size_t ft_config_unstable_count(const ft_config *cfg)
{
    if (cfg == NULL)
        return 0;
    size_t count = 0;
    for (size_t i = 0; i < cfg->n; i++)
        if (!ft_config_stable(cfg, cfg->grains[i].x, cfg->grains[i].y))
            count++;
    return count;
}

ft_error ft_loads_init(ft_loads *loads, const ft_config *cfg)
{
    if (loads == NULL || cfg == NULL)
        return FT_ERR_ARG;
    memset(loads, 0, sizeof *loads);
    loads->load = calloc(cfg->n_sites, sizeof *loads->load);
    loads->frozen = calloc(cfg->n_sites, sizeof *loads->frozen);
    if (loads->load == NULL || loads->frozen == NULL) {
        ft_loads_clear(loads);
        return FT_ERR_NOMEM;
    }
    loads->n_sites = cfg->n_sites;
    return FT_OK;
}

void ft_loads_clear(ft_loads *loads)
{
    if (loads == NULL)
        return;
    free(loads->load);
    free(loads->frozen);
    memset(loads, 0, sizeof *loads);
}

int ft_loads_effective(ft_obstacle_kind kind, int frozen)
{
    return ft_rule_effective(kind, frozen != 0);
}

/* The obstacles of the grain of orientation o on (x, y): a in its axis
 * direction (DL for A, DR for B), b the other. */
static void obstacles_of(const ft_config *cfg, int32_t x, int32_t y, ft_orient o, ft_obstacle *a,
                         ft_obstacle *b)
{
    *a = ft_config_obstacle(cfg, x, y, o == FT_A ? FT_DL : FT_DR);
    *b = ft_config_obstacle(cfg, x, y, o == FT_A ? FT_DR : FT_DL);
}

static void receive(const ft_config *cfg, ft_loads *loads, ft_obstacle ob, double v)
{
    switch (ob.kind) {
    case FT_OBS_FLOOR: loads->totals.F += v; break;
    case FT_OBS_WALL_LEFT: loads->totals.WL += v; break;
    case FT_OBS_WALL_RIGHT: loads->totals.WR += v; break;
    case FT_OBS_GRAIN: loads->load[ft_site_index(cfg->L, ob.x, ob.y)] += v; break;
    case FT_OBS_NONE: break; /* never reached: NONE is not effective */
    }
}

/* One grain's turn in R10: decide frozen, then hand the load on. */
static void give(const ft_config *cfg, double w_c, double q, ft_loads *loads, int32_t x, int32_t y,
                 ft_orient o)
{
    size_t s = ft_site_index(cfg->L, x, y);
    double load = loads->load[s]; /* final: every giver came before */
    bool frozen = ft_rule_frozen(load, w_c);
    loads->frozen[s] = frozen;
    loads->totals.n_frozen += frozen;
    ft_obstacle a, b;
    obstacles_of(cfg, x, y, o, &a, &b);
    bool ea = ft_rule_effective(a.kind, frozen), eb = ft_rule_effective(b.kind, frozen);
    double va, vb;
    if (!ft_rule_shares(load, q, ea, eb, &va, &vb)) {
        loads->totals.U += load;
        return;
    }
    if (ea)
        receive(cfg, loads, a, va); /* a first (it matters for FLOOR twice) */
    if (eb)
        receive(cfg, loads, b, vb);
}

/* The grain on (x, y) if it has orientation o, else -1. */
static int32_t grain_of(const ft_config *cfg, int32_t x, int32_t y, ft_orient o)
{
    int32_t g = cfg->grain_at[ft_site_index(cfg->L, x, y)];
    return g >= 0 && cfg->grains[g].o == o ? g : -1;
}

/* A pass of R10 over cfg: the loads so far, w_c and q. */
typedef struct pass {
    const ft_config *cfg;
    double w_c, q;
    ft_loads *loads;
    ft_loads_step *steps; /* ft_loads_plan: the plan, else NULL */
    size_t k;
} pass;

static void visit_give(void *ctx, int32_t x, int32_t y, ft_orient o)
{
    pass *p = ctx;
    if (grain_of(p->cfg, x, y, o) >= 0)
        give(p->cfg, p->w_c, p->q, p->loads, x, y, o);
}

ft_error ft_loads_compute(const ft_config *cfg, double w_c, double q, ft_loads *loads)
{
    if (cfg == NULL || loads == NULL)
        return FT_ERR_ARG;
    if (loads->n_sites != cfg->n_sites)
        return FT_ERR_STATE;
    if (!ft_rule_loads_domain(w_c, q))
        return FT_ERR_RANGE;
    for (size_t s = 0; s < cfg->n_sites; s++) {
        loads->load[s] = cfg->grain_at[s] >= 0 ? 1.0 : 0.0; /* w_b = 1 */
        loads->frozen[s] = 0;
    }
    loads->totals = (ft_totals){0.0, 0.0, 0.0, 0.0, 0};
    pass p = {cfg, w_c, q, loads, NULL, 0};
    ft_rule_order(cfg->L, cfg->H, visit_give, &p);
    return FT_OK;
}

static void visit_plan(void *ctx, int32_t x, int32_t y, ft_orient o)
{
    pass *p = ctx;
    if (grain_of(p->cfg, x, y, o) < 0)
        return;
    p->steps[p->k].site = ft_site_index(p->cfg->L, x, y);
    obstacles_of(p->cfg, x, y, o, &p->steps[p->k].a, &p->steps[p->k].b);
    p->k++;
}

size_t ft_loads_plan(const ft_config *cfg, ft_loads_step *steps)
{
    if (steps == NULL || cfg == NULL)
        return 0;
    pass p = {cfg, 0.0, 0.0, NULL, steps, 0};
    ft_rule_order(cfg->L, cfg->H, visit_plan, &p);
    return p.k;
}

double ft_loads_conservation_bound(size_t n)
{
    /* spec/MODEL.md R10: at most 3N roundings (2N additions of shares, N
     * subtractions load - s), each off by at most u = 2^-53 times a value
     * that is at most N + D, D the total error: D <= 3N^2 u / (1 - 3N u). */
    const double u = 0x1p-53;
    double dn = (double)n;
    return 3.0 * dn * dn * u / (1.0 - 3.0 * dn * u);
}
