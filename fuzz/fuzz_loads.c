/* fuzz_loads.c - the loads of R10 on any small configuration.
 *
 * Bytes -> a box (L in [2, 16], H in [1, 16]), a configuration satisfying R3
 * (as drawn, or the rain's, or drawn then relaxed), q (0, 1, 2^-1074,
 * 1 - 2^-53, 1/2, non-dyadic, any) and w_c (0, 1, 1 + 2^-52, 2, inf, 1e300,
 * an exact tie with one of the loads, any).  Properties: F + WL + WR + U = N
 * within the bound of R10; every load >= 1 and not NaN; totals >= 0; U = 0
 * on a relaxed configuration; the frozen flags agree with the loads; the
 * mirror image's loads are the mirrored loads (exactly for q = 1/2 on a
 * relaxed pile, within the bound otherwise, unless a load lies within the
 * bound of w_c). */
#include "fuzz_data_producer.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static const double qs[] = {0.0, 1.0, 0x1p-1074, 1.0 - 0x1p-53, 0.5, 0.1, 0.7, 0.25};
static const double wcs[] = {0.0, 1.0, 1.0 + 0x1p-52, 2.0, 2.0 - 0x1p-52, INFINITY, 1e300, 12.0};

static ft_loads loads_of(const ft_config *c, double w_c, double q)
{
    ft_loads ld;
    FUZZ_ASSERT(ft_loads_init(&ld, c) == FT_OK, "init");
    FUZZ_ASSERT(ft_loads_compute(c, w_c, q, &ld) == FT_OK, "compute");
    return ld;
}

static ft_config *make_config(fdp *p)
{
    int32_t L = (int32_t)fdp_u32(p, 2, 16), H = (int32_t)fdp_u32(p, 1, 16);
    uint32_t mode = fdp_u32(p, 0, 2);
    if (mode == 1) { /* the rain's packing: relaxed */
        ft_config *cfg = NULL;
        ft_rng *rng = NULL;
        FUZZ_ASSERT(ft_config_new(L, H, &cfg) == FT_OK &&
                        ft_rng_new(fdp_u32(p, 1, UINT32_MAX), &rng) == FT_OK,
                    "new");
        uint64_t cap = fdp_bool(p) ? fdp_u32(p, 0, 300) : FT_NO_CAP;
        FUZZ_ASSERT(ft_deposit_rain(cfg, cap, rng, NULL, NULL) == FT_OK, "rain");
        ft_rng_free(rng);
        ft_config_renumber(cfg);
        return cfg;
    }
    ft_config *drawn = fdp_config(p, L, H);
    if (mode == 0)
        return drawn;
    /* drawn, then relaxed by R11(d) as init = map does */
    ft_params sc;
    ft_params_init(&sc);
    sc.init = FT_INIT_MAP;
    sc.seed = fdp_u32(p, 1, UINT32_MAX);
    sc.record = FT_REC_RHO;
    sc.w_c = INFINITY;
    ft_sim *sim = NULL;
    FUZZ_ASSERT(ft_sim_new(&sc, drawn, NULL, &sim) == FT_OK, "sim");
    ft_config *relaxed = NULL;
    FUZZ_ASSERT(ft_config_copy(ft_sim_config(sim), &relaxed) == FT_OK, "copy");
    ft_sim_free(sim);
    ft_config_free(drawn);
    return relaxed;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fdp p = {data, size};
    ft_config *c = make_config(&p);
    size_t n = ft_config_grain_count(c);
    int32_t L = ft_config_width(c);
    double q = fdp_bool(&p) ? fdp_pick(&p, qs, 8) : fdp_unit(&p);
    double w_c;
    uint32_t wmode = fdp_u32(&p, 0, 2);
    if (wmode == 0) {
        w_c = fdp_pick(&p, wcs, 8);
    } else if (wmode == 1 && n > 0) { /* an exact tie with one load */
        ft_loads free_ld = loads_of(c, INFINITY, q);
        ft_grain g = ft_config_grain(c, fdp_u32(&p, 0, (uint32_t)(n - 1)));
        w_c = free_ld.load[ft_config_site_index(c, g.x, g.y)];
        ft_loads_clear(&free_ld);
    } else {
        w_c = fdp_unit(&p) * (double)(n + 2);
    }

    ft_loads ld = loads_of(c, w_c, q);
    double bound = ft_loads_conservation_bound(n);
    double sum = ld.totals.F + ld.totals.WL + ld.totals.WR + ld.totals.U;
    FUZZ_ASSERT(fabs(sum - (double)n) <= bound, "sum %.17g N %zu bound %g", sum, n, bound);
    FUZZ_ASSERT(ld.totals.F >= 0 && ld.totals.WL >= 0 && ld.totals.WR >= 0 && ld.totals.U >= 0,
                "negative total");
    int relaxed = ft_config_unstable_count(c) == 0;
    if (relaxed)
        FUZZ_ASSERT(ld.totals.U == 0.0, "U = %g on a relaxed configuration", ld.totals.U);
    size_t frozen = 0;
    for (size_t i = 0; i < n; i++) {
        ft_grain g = ft_config_grain(c, i);
        size_t s = ft_config_site_index(c, g.x, g.y);
        FUZZ_ASSERT(!isnan(ld.load[s]) && ld.load[s] >= 1.0, "load %g at (%d,%d)", ld.load[s], g.x,
                    g.y);
        FUZZ_ASSERT(ld.frozen[s] == (ld.load[s] >= w_c), "frozen flag at (%d,%d)", g.x, g.y);
        frozen += ld.frozen[s];
    }
    FUZZ_ASSERT(frozen == ld.totals.n_frozen, "frozen count");

    /* Mirror symmetry. */
    ft_config *m = NULL;
    FUZZ_ASSERT(ft_config_mirror(c, &m) == FT_OK, "mirror");
    ft_loads lm = loads_of(m, w_c, q);
    int exact = q == 0.5 && relaxed;
    double tol = exact ? 0.0 : 2 * bound;
    int near_tie = 0;
    for (size_t i = 0; i < n && !exact; i++) {
        ft_grain g = ft_config_grain(c, i);
        near_tie |= fabs(ld.load[ft_config_site_index(c, g.x, g.y)] - w_c) <= tol;
    }
    if (!near_tie) {
        for (size_t i = 0; i < n; i++) {
            ft_grain g = ft_config_grain(c, i);
            size_t sa = ft_config_site_index(c, g.x, g.y);
            size_t sb = ft_config_site_index(m, 2 * L - 2 - g.x, g.y);
            FUZZ_ASSERT(fabs(ld.load[sa] - lm.load[sb]) <= tol, "mirror load at (%d,%d): %a vs %a",
                        g.x, g.y, ld.load[sa], lm.load[sb]);
            FUZZ_ASSERT(ld.frozen[sa] == lm.frozen[sb], "mirror frozen at (%d,%d)", g.x, g.y);
        }
        FUZZ_ASSERT(
            fabs(ld.totals.WL - lm.totals.WR) <= tol && fabs(ld.totals.WR - lm.totals.WL) <= tol &&
                fabs(ld.totals.F - lm.totals.F) <= tol && fabs(ld.totals.U - lm.totals.U) <= tol,
            "mirror totals");
    }
    ft_loads_clear(&lm);
    ft_loads_clear(&ld);
    ft_config_free(m);
    ft_config_free(c);
    return 0;
}
