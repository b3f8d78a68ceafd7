/* params.c - a run's parameters (spec/MODEL.md, "Initial packing and run"):
 * the defaults, their ranges, and the names of the enumerated ones. */
#include "frictris/model.h"

#include <string.h>

void ft_params_init(ft_params *p)
{
    if (p == NULL)
        return;
    memset(p, 0, sizeof *p);
    p->width = 40;
    p->height = 40;
    p->w_c = 12.0;
    p->p_up = 0.5;
    p->q = 0.5;
    p->seed = 1;
    p->taps = 1000;
    p->init = FT_INIT_RAIN;
    p->max_grains = FT_NO_CAP;
    p->schedule = FT_SCHEDULE_TAP;
    p->record = FT_REC_ALL;
    p->engine = FT_ENGINE_REF;
    p->precision = FT_PRECISION_DOUBLE;
    p->rain_stop = FT_RAIN_FULL;
}

/* The box: R1 and the caps, with a sentence for each way to miss them. */
static ft_error check_box(const ft_params *p, ft_diag *diag)
{
    ft_error err = ft_config_check_box(p->width, p->height, NULL);
    if (err == FT_ERR_RANGE) {
        ft_diag_set(diag, err, "", 0, 0,
                    "width %ld x height %ld: the box needs width >= 2 and height >= 1",
                    (long)p->width, (long)p->height);
    } else if (err != FT_OK && (p->width > FT_MAX_WIDTH || p->height > FT_MAX_HEIGHT)) {
        ft_diag_set(diag, err, "", 0, 0,
                    "width %ld x height %ld: width must be at most %d and height at most %d",
                    (long)p->width, (long)p->height, FT_MAX_WIDTH, FT_MAX_HEIGHT);
    } else if (err != FT_OK) {
        /* both at most 2^20 here: the count cannot overflow */
        uint64_t L = (uint64_t)p->width, H = (uint64_t)p->height;
        ft_diag_set(
            diag, err, "", 0, 0,
            "width %ld x height %ld: the box has %llu sites, more than the cap of %u (MODEL.md R1)",
            (long)p->width, (long)p->height,
            (unsigned long long)((H + 1) / 2 * L + H / 2 * (L - 1)), FT_MAX_SITES);
    }
    return err;
}

ft_error ft_params_check(const ft_params *p, ft_diag *diag)
{
    if (p == NULL)
        return FT_ERR_ARG;
    ft_error err = check_box(p, diag);
    if (err != FT_OK)
        return err;
    if (p->seed == 0 || !(p->w_c >= 0.0) || !(p->p_up >= 0.0 && p->p_up <= 1.0) ||
        !(p->q >= 0.0 && p->q <= 1.0) || p->taps > FT_MAX_TAPS ||
        (p->record & ~(unsigned)FT_REC_KNOWN) != 0 ||
        (p->max_grains != FT_NO_CAP && p->max_grains > FT_MAX_SITES) ||
        (unsigned)p->init >= FT_INIT_COUNT || (unsigned)p->schedule >= FT_SCHEDULE_COUNT ||
        (unsigned)p->engine >= FT_ENGINE_COUNT || (unsigned)p->precision >= FT_PRECISION_COUNT ||
        (unsigned)p->rain_stop >= FT_RAIN_STOP_COUNT) {
        ft_diag_set(diag, FT_ERR_RANGE, "", 0, 0, "scene value out of range");
        return FT_ERR_RANGE;
    }
    if (p->engine == FT_ENGINE_FAST && p->precision != FT_PRECISION_DOUBLE) {
        ft_diag_set(diag, FT_ERR_RANGE, "", 0, 0,
                    "precision = %s needs engine = ref: the fast engine computes the loads in "
                    "binary64 only (MODEL.md R14, R15)",
                    ft_precision_name(p->precision));
        return FT_ERR_RANGE;
    }
    return FT_OK;
}

static int same_double(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

int ft_params_equal(const ft_params *a, const ft_params *b)
{
    if (a == NULL || b == NULL)
        return 0;
    return a->width == b->width && a->height == b->height && same_double(a->w_c, b->w_c) &&
           same_double(a->p_up, b->p_up) && same_double(a->q, b->q) && a->seed == b->seed &&
           a->taps == b->taps && a->init == b->init && a->max_grains == b->max_grains &&
           a->schedule == b->schedule && a->record == b->record && a->engine == b->engine &&
           a->precision == b->precision && a->rain_stop == b->rain_stop;
}

const char *ft_init_name(ft_init init)
{
    static const char *const names[FT_INIT_COUNT] = {"rain", "ground", "map"};
    return (unsigned)init < FT_INIT_COUNT ? names[init] : "?";
}

const char *ft_schedule_name(ft_schedule s)
{
    static const char *const names[FT_SCHEDULE_COUNT] = {"tap", "move"};
    return (unsigned)s < FT_SCHEDULE_COUNT ? names[s] : "?";
}

const char *ft_rain_stop_name(ft_rain_stop s)
{
    static const char *const names[FT_RAIN_STOP_COUNT] = {"full", "first_reject"};
    return (unsigned)s < FT_RAIN_STOP_COUNT ? names[s] : "?";
}

const char *ft_engine_name(ft_engine e)
{
    static const char *const names[FT_ENGINE_COUNT] = {"ref", "fast"};
    return (unsigned)e < FT_ENGINE_COUNT ? names[e] : "?";
}
