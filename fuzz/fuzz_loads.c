/* fuzz_loads.c - the loads of R10 on any small configuration.
 *
 * Bytes -> a box (L in [2, 16], H in [1, 16], L H <= 40), a configuration
 * satisfying R3 (as drawn, or the rain's, or drawn then relaxed by falls, 6:1:1, the
 * streams copied from 64 seeded once), q (0, 1, 2^-1074,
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

/* The loads of c, in one of three buffers (slot) kept per box: preparing
 * them allocates, and allocations cost more than the loads of 40 sites
 * under ASan.  Kept for the process (reachable: not a leak). */
static const ft_loads *loads_of(const ft_config *c, double w_c, double q, int slot)
{
    static ft_loads cache[3][17][41];
    static bool ready[3][17][41];
    int32_t L = ft_config_width(c), H = ft_config_height(c);
    ft_loads *ld = &cache[slot][L][H];
    if (!ready[slot][L][H]) {
        FUZZ_ASSERT(ft_loads_init(ld, c) == FT_OK, "init");
        ready[slot][L][H] = true;
    }
    FUZZ_ASSERT(ft_loads_compute(c, w_c, q, ld) == FT_OK, "compute");
    return ld;
}

/* A stream at the start of seed `seed` (1 to 64), copied from a template
 * seeded once: seeding (and the first twist) costs more than the loads of
 * a small box, a copy of the state almost nothing.  Deterministic: the
 * input picks the seed, so a replay draws what the campaign drew. */
static ft_rng *stream(uint32_t seed)
{
    static ft_rng *templates[64], *work;
    if (templates[seed - 1] == NULL) {
        FUZZ_ASSERT(ft_rng_new(seed, &templates[seed - 1]) == FT_OK, "rng");
        (void)ft_rng_raw(templates[seed - 1]); /* the first twist, done once: from output 2 */
    }
    if (work == NULL)
        FUZZ_ASSERT(ft_rng_new(1, &work) == FT_OK, "rng");
    ft_rng_copy(work, templates[seed - 1]);
    return work;
}

/* R11(d)'s relaxation, as far as the loads care: every grain falls (R7)
 * until none can; the order of the sweeps is not R11's (no sim needed). */
static void relax(ft_config *cfg, ft_rng *rng)
{
    for (size_t moved = 1; moved > 0;) {
        moved = 0;
        for (size_t g = 0; g < ft_config_grain_count(cfg); g++)
            moved += ft_deposit_fall(cfg, g, rng, NULL, NULL);
    }
    ft_config_renumber(cfg);
}

static ft_config *make_config(fdp *p)
{
    /* At most 40 sites, and mostly drawn configurations (README.md): the
     * rain and the relaxation draw from a copied stream, not a seeded one. */
    int32_t L = (int32_t)fdp_u32(p, 2, 16);
    int32_t H = (int32_t)fdp_u32(p, 1, L <= 2 ? 16 : 40 / (uint32_t)L);
    uint32_t pick = fdp_u32(p, 0, 7);
    uint32_t mode = pick == 6 ? 1 : pick == 7 ? 2 : 0; /* 0 drawn, 1 rain, 2 relaxed */
    if (mode == 1) {                                   /* the rain's packing: relaxed */
        ft_config *cfg = NULL;
        FUZZ_ASSERT(ft_config_new(L, H, &cfg) == FT_OK, "new");
        ft_rng *rng = stream(fdp_u32(p, 1, 64));
        uint64_t cap = fdp_bool(p) ? fdp_u32(p, 0, 300) : FT_NO_CAP;
        FUZZ_ASSERT(ft_deposit_rain(cfg, cap, rng, NULL, NULL) == FT_OK, "rain");
        ft_config_renumber(cfg);
        return cfg;
    }
    ft_config *drawn = fdp_config(p, L, H);
    if (mode == 2) /* drawn, then relaxed */
        relax(drawn, stream(fdp_u32(p, 1, 64)));
    return drawn;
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
        const ft_loads *free_ld = loads_of(c, INFINITY, q, 2);
        ft_grain g = ft_config_grain(c, fdp_u32(&p, 0, (uint32_t)(n - 1)));
        w_c = free_ld->load[ft_config_site_index(c, g.x, g.y)];
    } else {
        w_c = fdp_unit(&p) * (double)(n + 2);
    }

    const ft_loads ld = *loads_of(c, w_c, q, 0);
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
    const ft_loads lm = *loads_of(m, w_c, q, 1);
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
    ft_config_free(m);
    ft_config_free(c);
    return 0;
}
