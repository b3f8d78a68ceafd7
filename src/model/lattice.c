/* lattice.c - the tilted lattice, its sites and grains, and admissibility
 * (R1-R5): the configuration module (ft_config_*).  The code reads as the rules do: every check is a plain test on
 * coordinates, with no precomputed tables, so that it can be compared with
 * spec/MODEL.md line by line. */
#include "model_internal.h"

#include "common/assert.h"

#include <stdlib.h>
#include <string.h>

ft_error ft_config_check_box(int64_t width, int64_t height, size_t *sites)
{
    /* R1: L >= 2 so that the walls never coincide, H >= 1. */
    if (width < FT_MIN_WIDTH || height < FT_MIN_HEIGHT)
        return FT_ERR_RANGE;
    if (width > FT_MAX_WIDTH || height > FT_MAX_HEIGHT)
        return FT_ERR_SIZE;
    /* Both are below 2^21 here, so the product cannot overflow. */
    uint64_t n = (uint64_t)((height + 1) / 2) * (uint64_t)width +
                 (uint64_t)(height / 2) * (uint64_t)(width - 1);
    if (n > FT_MAX_SITES)
        return FT_ERR_SIZE;
    if (sites != NULL)
        *sites = (size_t)n;
    return FT_OK;
}

ft_error ft_config_new(int32_t width, int32_t height, ft_config **out)
{
    if (out != NULL)
        *out = NULL;
    if (out == NULL)
        return FT_ERR_ARG;
    size_t n_sites = 0;
    *out = NULL;
    ft_error err = ft_config_check_box(width, height, &n_sites);
    if (err != FT_OK)
        return err;
    ft_config *cfg = calloc(1, sizeof *cfg);
    if (cfg == NULL)
        return FT_ERR_NOMEM;
    cfg->L = width;
    cfg->H = height;
    cfg->n_sites = n_sites;
    cfg->grain_at = malloc(n_sites * sizeof *cfg->grain_at);
    cfg->grains = malloc(n_sites * sizeof *cfg->grains);
    if (cfg->grain_at == NULL || cfg->grains == NULL) {
        ft_config_free(cfg);
        return FT_ERR_NOMEM;
    }
    for (size_t s = 0; s < n_sites; s++)
        cfg->grain_at[s] = -1;
    *out = cfg;
    return FT_OK;
}

ft_error ft_config_new_ground(int32_t width, int32_t height, ft_config **out)
{
    if (out != NULL)
        *out = NULL;
    if (out == NULL)
        return FT_ERR_ARG;
    ft_error err = ft_config_new(width, height, out);
    if (err != FT_OK)
        return err;
    /* R5: even rows A, odd rows B; it satisfies R3 because an A's axis
     * neighbours (UR, DL) lie in odd rows, a B's (UL, DR) in even rows. */
    for (int32_t y = 0; y < height; y++)
        for (int32_t x = y & 1; x <= 2 * width - 2; x += 2)
            (void)ft_config_place_unchecked(*out, x, y, (y & 1) ? FT_B : FT_A);
    return FT_OK;
}

ft_error ft_config_copy(const ft_config *src, ft_config **out)
{
    if (out != NULL)
        *out = NULL;
    if (src == NULL || out == NULL)
        return FT_ERR_ARG;
    ft_error err = ft_config_new(src->L, src->H, out);
    if (err != FT_OK)
        return err;
    memcpy((*out)->grain_at, src->grain_at, src->n_sites * sizeof *src->grain_at);
    memcpy((*out)->grains, src->grains, src->n * sizeof *src->grains);
    (*out)->n = src->n;
    return FT_OK;
}

void ft_config_free(ft_config *cfg)
{
    if (cfg == NULL)
        return;
    free(cfg->grain_at);
    free(cfg->grains);
    free(cfg);
}

int32_t ft_config_width(const ft_config *cfg) { return cfg == NULL ? 0 : cfg->L; }
int32_t ft_config_height(const ft_config *cfg) { return cfg == NULL ? 0 : cfg->H; }
size_t ft_config_site_count(const ft_config *cfg) { return cfg == NULL ? 0 : cfg->n_sites; }
size_t ft_config_grain_count(const ft_config *cfg) { return cfg == NULL ? 0 : cfg->n; }

size_t ft_config_row_sites(const ft_config *cfg, int32_t y)
{
    if (cfg == NULL || y < 0 || y >= cfg->H)
        return 0;
    return (y & 1) ? (size_t)(cfg->L - 1) : (size_t)cfg->L;
}

int ft_config_is_site(const ft_config *cfg, int32_t x, int32_t y)
{
    if (cfg == NULL)
        return 0;
    return ft_is_site(cfg->L, cfg->H, x, y);
}

size_t ft_config_site_index(const ft_config *cfg, int32_t x, int32_t y)
{
    if (cfg == NULL || !ft_is_site(cfg->L, cfg->H, x, y))
        return SIZE_MAX;
    return ft_site_index(cfg->L, x, y);
}

int64_t ft_config_grain_at(const ft_config *cfg, int32_t x, int32_t y)
{
    if (cfg == NULL || !ft_is_site(cfg->L, cfg->H, x, y))
        return -1;
    return cfg->grain_at[ft_site_index(cfg->L, x, y)];
}

ft_cell ft_config_cell(const ft_config *cfg, int32_t x, int32_t y)
{
    if (cfg == NULL || !ft_is_site(cfg->L, cfg->H, x, y))
        return FT_CELL_NOT_SITE;
    int32_t g = cfg->grain_at[ft_site_index(cfg->L, x, y)];
    if (g < 0)
        return FT_CELL_EMPTY;
    return cfg->grains[g].o == FT_A ? FT_CELL_A : FT_CELL_B;
}

ft_grain ft_config_grain(const ft_config *cfg, size_t i)
{
    if (cfg == NULL || i >= cfg->n)
        return (ft_grain){0, 0, FT_A};
    return cfg->grains[i];
}

/* True if (x, y) holds a grain of orientation o other than grain `self`. */
static bool holds_other(const ft_config *cfg, int32_t x, int32_t y, ft_orient o, int64_t self)
{
    if (!ft_is_site(cfg->L, cfg->H, x, y))
        return false;
    int32_t g = cfg->grain_at[ft_site_index(cfg->L, x, y)];
    return g >= 0 && g != self && cfg->grains[g].o == o;
}

int ft_config_admissible(const ft_config *cfg, int32_t x, int32_t y, ft_orient o, int64_t self)
{
    if (cfg == NULL || (o != FT_A && o != FT_B))
        return 0;
    /* R4: a site ... */
    if (!ft_is_site(cfg->L, cfg->H, x, y))
        return 0;
    /* ... empty or holding the grain itself ... */
    int32_t g = cfg->grain_at[ft_site_index(cfg->L, x, y)];
    if (g >= 0 && g != self)
        return 0;
    /* ... with no other o-grain at an o-axis neighbour (R2: UR and DL for
     * A, UL and DR for B). */
    ft_dir d1 = (o == FT_A) ? FT_UR : FT_UL;
    ft_dir d2 = (o == FT_A) ? FT_DL : FT_DR;
    if (holds_other(cfg, x + ft_dx(d1), y + ft_dy(d1), o, self))
        return 0;
    if (holds_other(cfg, x + ft_dx(d2), y + ft_dy(d2), o, self))
        return 0;
    return 1;
}

#ifndef NDEBUG
/* Debug builds: grain g and the site map agree, and R4 admits it where it
 * stands (so R3 holds around it: a move or a turn can break it nowhere
 * else). */
static bool agrees_around(const ft_config *cfg, size_t g)
{
    ft_grain gr = cfg->grains[g];
    return ft_is_site(cfg->L, cfg->H, gr.x, gr.y) &&
           cfg->grain_at[ft_site_index(cfg->L, gr.x, gr.y)] == (int32_t)g &&
           ft_config_admissible(cfg, gr.x, gr.y, gr.o, (int64_t)g);
}
#endif

ft_error ft_config_place_unchecked(ft_config *cfg, int32_t x, int32_t y, ft_orient o)
{
    if (cfg == NULL || (o != FT_A && o != FT_B))
        return FT_ERR_ARG;
    if (!ft_is_site(cfg->L, cfg->H, x, y))
        return FT_ERR_NOT_SITE;
    size_t s = ft_site_index(cfg->L, x, y);
    if (cfg->grain_at[s] >= 0)
        return FT_ERR_OCCUPIED;
    cfg->grains[cfg->n] = (ft_grain){x, y, o};
    cfg->grain_at[s] = (int32_t)cfg->n;
    cfg->n++;
    FT_ASSERT(cfg->n <= cfg->n_sites);
    return FT_OK;
}

ft_error ft_config_place(ft_config *cfg, int32_t x, int32_t y, ft_orient o)
{
    if (cfg == NULL || (o != FT_A && o != FT_B))
        return FT_ERR_ARG;
    if (!ft_is_site(cfg->L, cfg->H, x, y))
        return FT_ERR_NOT_SITE;
    if (cfg->grain_at[ft_site_index(cfg->L, x, y)] >= 0)
        return FT_ERR_OCCUPIED;
    if (!ft_config_admissible(cfg, x, y, o, -1))
        return FT_ERR_INADMISSIBLE;
    (void)ft_config_place_unchecked(cfg, x, y, o);
    FT_ASSERT(agrees_around(cfg, cfg->n - 1));
    return FT_OK;
}

ft_error ft_config_check_exclusion(const ft_config *cfg, int32_t *x, int32_t *y)
{
    if (cfg == NULL)
        return FT_ERR_ARG;
    /* R3: it suffices to look up along each grain's axis (UR for A, UL for
     * B); every touching pair is found from its lower member. */
    for (int32_t yy = 0; yy < cfg->H; yy++) {
        for (int32_t xx = yy & 1; xx <= 2 * cfg->L - 2; xx += 2) {
            int32_t g = cfg->grain_at[ft_site_index(cfg->L, xx, yy)];
            if (g < 0)
                continue;
            ft_orient o = cfg->grains[g].o;
            ft_dir up = (o == FT_A) ? FT_UR : FT_UL;
            if (holds_other(cfg, xx + ft_dx(up), yy + 1, o, g)) {
                if (x != NULL)
                    *x = xx;
                if (y != NULL)
                    *y = yy;
                return FT_ERR_EXCLUSION;
            }
        }
    }
    return FT_OK;
}

void ft_config_move_grain(ft_config *cfg, size_t g, int32_t x, int32_t y)
{
    ft_grain *gr = &cfg->grains[g];
    FT_ASSERT(cfg->grain_at[ft_site_index(cfg->L, x, y)] < 0);
    cfg->grain_at[ft_site_index(cfg->L, gr->x, gr->y)] = -1;
    gr->x = x;
    gr->y = y;
    cfg->grain_at[ft_site_index(cfg->L, x, y)] = (int32_t)g;
    FT_ASSERT(agrees_around(cfg, g));
}

void ft_config_turn_grain(ft_config *cfg, size_t g, ft_orient o)
{
    cfg->grains[g].o = o;
    FT_ASSERT(agrees_around(cfg, g));
}

void ft_config_renumber(ft_config *cfg)
{
    if (cfg == NULL)
        return;
    /* R11(a): grains numbered in site order.  First each occupied site's
     * orientation is parked in the site map (-2 for A, -3 for B), so that
     * the list can then be rebuilt in place while walking the sites. */
    size_t i = 0;
    ft_grain *fresh = cfg->grains;
    for (size_t s = 0; s < cfg->n_sites; s++) {
        int32_t g = cfg->grain_at[s];
        if (g >= 0)
            cfg->grain_at[s] = (int32_t)(-2 - (int32_t)cfg->grains[g].o);
    }
    for (int32_t y = 0; y < cfg->H; y++) {
        for (int32_t x = y & 1; x <= 2 * cfg->L - 2; x += 2) {
            size_t s = ft_site_index(cfg->L, x, y);
            int32_t code = cfg->grain_at[s];
            if (code <= -2) {
                fresh[i] = (ft_grain){x, y, (ft_orient)(-2 - code)};
                cfg->grain_at[s] = (int32_t)i;
                i++;
            }
        }
    }
}

ft_error ft_config_mirror(const ft_config *cfg, ft_config **out)
{
    if (out != NULL)
        *out = NULL;
    if (cfg == NULL || out == NULL)
        return FT_ERR_ARG;
    ft_error err = ft_config_new(cfg->L, cfg->H, out);
    if (err != FT_OK)
        return err;
    for (size_t i = 0; i < cfg->n; i++) {
        ft_grain g = cfg->grains[i];
        (void)ft_config_place_unchecked(*out, 2 * cfg->L - 2 - g.x, g.y, ft_other(g.o));
    }
    ft_config_renumber(*out);
    return FT_OK;
}

int ft_config_equal(const ft_config *a, const ft_config *b)
{
    if (a == NULL || b == NULL || a->L != b->L || a->H != b->H || a->n != b->n)
        return 0;
    for (size_t i = 0; i < a->n; i++) {
        ft_grain g = a->grains[i];
        if (ft_config_cell(b, g.x, g.y) != (g.o == FT_A ? FT_CELL_A : FT_CELL_B))
            return 0;
    }
    return 1;
}

ft_error ft_config_check(const ft_config *cfg, const char **why)
{
    if (cfg == NULL)
        return FT_ERR_ARG;
    const char *dummy;
    if (why == NULL)
        why = &dummy;
    size_t occupied = 0;
    for (size_t s = 0; s < cfg->n_sites; s++) {
        int32_t g = cfg->grain_at[s];
        if (g < 0)
            continue;
        occupied++;
        if ((size_t)g >= cfg->n) {
            *why = "R2: the site map names a grain number beyond N";
            return FT_ERR_OCCUPIED;
        }
    }
    if (occupied != cfg->n) {
        *why = "R2: the number of occupied sites differs from N (an overlap or a lost grain)";
        return FT_ERR_OCCUPIED;
    }
    for (size_t i = 0; i < cfg->n; i++) {
        ft_grain g = cfg->grains[i];
        if (!ft_is_site(cfg->L, cfg->H, g.x, g.y) || (g.o != FT_A && g.o != FT_B)) {
            *why = "R1: a grain stands on a position that is not a site";
            return FT_ERR_NOT_SITE;
        }
        if (cfg->grain_at[ft_site_index(cfg->L, g.x, g.y)] != (int32_t)i) {
            *why = "R2: the grain list and the site map disagree (an overlap)";
            return FT_ERR_OCCUPIED;
        }
    }
    if (ft_config_check_exclusion(cfg, NULL, NULL) != FT_OK) {
        *why = "R3: two grains of one orientation touch along their axis";
        return FT_ERR_EXCLUSION;
    }
    *why = NULL;
    return FT_OK;
}
