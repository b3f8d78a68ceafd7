/* fast_support.c - the tests' look inside the fast engine (support.h):
 * its incremental loads compared with a full R10 pass on a fresh grid of the
 * same configuration. */
#include "support.h"

#include "model/engine_fast.h"

#include <string.h>

size_t ts_fast_compare_loads(ft_fast *f, double w_c, double q)
{
    ft_fast_update_loads(f, w_c, q);
    ft_config *cfg = NULL;
    ft_fast *full = NULL;
    ft_loads a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    size_t bad = SIZE_MAX;
    if (ft_config_new(f->L, f->H, &cfg) == FT_OK && ft_loads_init(&a, cfg) == FT_OK &&
        ft_loads_init(&b, cfg) == FT_OK) {
        ft_fast_fill_config(f, cfg);
        if (ft_fast_new(f->L, f->H, 1, &full) == FT_OK && ft_fast_from_config(full, cfg) == FT_OK) {
            ft_fast_compute_loads(full, w_c, q);
            ft_fast_loads_by_site(f, &a);
            ft_fast_loads_by_site(full, &b);
            bad = 0;
            for (size_t i = 0; i < ft_config_grain_count(cfg); i++) {
                ft_grain g = ft_config_grain(cfg, i);
                size_t s = ft_config_site_index(cfg, g.x, g.y);
                bad += memcmp(&a.load[s], &b.load[s], sizeof(double)) != 0 ||
                       a.frozen[s] != b.frozen[s];
            }
        }
    }
    ft_fast_free(full);
    ft_loads_clear(&a);
    ft_loads_clear(&b);
    ft_config_free(cfg);
    return bad;
}
