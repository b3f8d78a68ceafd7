/* deposit.c - falling (R7) and rain deposition (R8): the deposition module
 * (ft_deposit_*). */
#include "model_internal.h"
#include "rules.h"

size_t ft_deposit_fall(ft_config *cfg, size_t g, ft_rng *rng, ft_step_hook hook, void *hook_ctx)
{
    if (cfg == NULL || rng == NULL || g >= ft_config_grain_count(cfg))
        return 0;
    size_t moves = 0;
    for (;;) {
        ft_grain gr = cfg->grains[g];
        /* R7: the candidates DL, DR, in that order, admissible for g with
         * its own orientation (g itself does not block its target). */
        int dl = ft_config_admissible(cfg, gr.x - 1, gr.y - 1, gr.o, (int64_t)g);
        int dr = ft_config_admissible(cfg, gr.x + 1, gr.y - 1, gr.o, (int64_t)g);
        int32_t dx;
        if (!dl && !dr)
            return moves;
        if (dl && dr) {
            const ft_draw_purpose *p = ft_rng_purpose(rng);
            ft_rng_set_purpose(rng, FT_PURPOSE_FALL, p->tap, p->step, (int64_t)g, 0);
            dx = ft_rule_fall_dx(ft_rng_coin(rng)); /* one draw, only on a choice */
        } else
            dx = dl ? -1 : +1;
        ft_config_move_grain(cfg, g, gr.x + dx, gr.y - 1);
        moves++;
        if (hook != NULL)
            hook(hook_ctx, cfg, FT_STEP_FALL, (int64_t)g);
    }
}

/* R8's stopping test asks whether some (site of row H-1, orientation) is
 * admissible.  Rather than scanning the row before every drop (O(L) a drop,
 * a hang for L near the cap), the rain keeps the number of admissible
 * pairs.  A drop at (x, H-1) changes occupancy only on its path: its own
 * site, then (x-1, H-2) or (x+1, H-2), then rows that no top-row pair
 * depends on.  A top site's pairs depend on the site itself and on its DL
 * and DR (R4: the o-axis neighbours above are outside the box), so only
 * the pairs of x-2, x and x+2 can change: they are recounted around each
 * drop. */
static int top_pairs(const ft_config *cfg, int32_t x)
{
    int32_t y = cfg->H - 1;
    if (x < 0 || x > 2 * cfg->L - 2)
        return 0;
    return ft_config_admissible(cfg, x, y, FT_A, -1) + ft_config_admissible(cfg, x, y, FT_B, -1);
}

ft_error ft_deposit_rain(ft_config *cfg, uint64_t max_grains, ft_rng *rng, ft_step_hook hook,
                         void *hook_ctx)
{
    if (cfg == NULL || rng == NULL)
        return FT_ERR_ARG;
    return ft_deposit_rain_until(cfg, max_grains, FT_RAIN_FULL, rng, hook, hook_ctx);
}

ft_error ft_deposit_rain_until(ft_config *cfg, uint64_t max_grains, ft_rain_stop stop, ft_rng *rng,
                               ft_step_hook hook, void *hook_ctx)
{
    if (cfg == NULL || rng == NULL || (unsigned)stop >= FT_RAIN_STOP_COUNT)
        return FT_ERR_ARG;
    int32_t y = cfg->H - 1;
    uint32_t row = (uint32_t)ft_config_row_sites(cfg, y);
    uint64_t drop = 0;
    size_t admissible_pairs = 0;
    for (int32_t x = y & 1; x <= 2 * cfg->L - 2; x += 2)
        admissible_pairs += (size_t)top_pairs(cfg, x);
    for (;;) {
        /* R8: the two stopping tests come before any draw (with either
         * rain_stop). */
        if ((uint64_t)cfg->n == max_grains)
            return FT_OK;
        if (admissible_pairs == 0)
            return FT_OK;
        ft_rng_set_purpose(rng, FT_PURPOSE_RAIN_SITE, 0, drop, (int64_t)cfg->n, 0);
        uint32_t k = ft_rng_index(rng, row); /* first: the site */
        ft_rng_set_purpose(rng, FT_PURPOSE_RAIN_ORIENTATION, 0, drop, (int64_t)cfg->n, 0);
        ft_orient o = ft_rng_coin(rng) ? FT_A : FT_B; /* then: the orientation */
        drop++;
        int32_t x = (int32_t)(2 * k) + (y & 1); /* k-th site, ascending x */
        if (!ft_config_admissible(cfg, x, y, o, -1)) {
            /* R8: a rejected drop changes nothing; rain_stop = first_reject
             * ends the rain there, its two draws spent. */
            if (stop == FT_RAIN_FIRST_REJECT)
                return FT_OK;
            continue;
        }
        int before = top_pairs(cfg, x - 2) + top_pairs(cfg, x) + top_pairs(cfg, x + 2);
        /* admissible() has checked that (x, y) is an empty site, the only
         * conditions under which placing can fail. */
        (void)ft_config_place_unchecked(cfg, x, y, o);
        if (hook != NULL)
            hook(hook_ctx, cfg, FT_STEP_PLACE, (int64_t)(cfg->n - 1));
        (void)ft_deposit_fall(cfg, cfg->n - 1, rng, hook, hook_ctx);
        int after = top_pairs(cfg, x - 2) + top_pairs(cfg, x) + top_pairs(cfg, x + 2);
        admissible_pairs = admissible_pairs - (size_t)before + (size_t)after;
    }
}

const char *ft_step_name(ft_step what)
{
    switch (what) {
    case FT_STEP_PLACE: return "place";
    case FT_STEP_FALL: return "fall";
    case FT_STEP_MOVE: return "move";
    case FT_STEP_TURN: return "turn";
    case FT_STEP_SWEEP: return "sweep";
    }
    return "?";
}
