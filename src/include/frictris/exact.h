/* exact.h - R15's exact arithmetic (libfrictris_exact, GMP).
 *
 * The loads of R10 computed exactly: every input of the model is binary64
 * (q, w_c, the weight 1), so every exact value is a dyadic rational m 2^e,
 * kept as a GMP integer and an exponent.  The model never names GMP: this
 * library plugs into it through the ft_loads_backend hook (model.h).
 *
 * GMP aborts when it runs out of memory (it has no way to report it), so
 * an allocation failure inside an exact computation ends the process; every
 * other allocation of this library reports FT_ERR_NOMEM. */
#ifndef FRICTRIS_EXACT_H
#define FRICTRIS_EXACT_H

#include "frictris/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The exact arithmetic as a loads backend: pass it as
 * ft_sim_options.exact, or to ft_loads_compute_in, for precision = exact.
 * A static object. */
FT_EXPORT const ft_loads_backend *ft_exact_backend(void);

/* How far the arithmetic p is from exact arithmetic on cfg, every
 * difference computed exactly and then rounded to nearest. */
typedef struct ft_exact_error {
    double max_abs;       /* largest |load_p - load_exact| over the grains */
    double max_rel;       /* largest |load_p - load_exact| / load_exact */
    double totals_abs;    /* largest |T_p - T_exact| over T = F, WL, WR, U */
    double conservation;  /* |F + WL + WR + U - N| of p's totals, exactly */
    size_t frozen_differ; /* grains whose frozen flag differs from exact */
    size_t grains;
} ft_exact_error;

/* R15: measures p's loads on cfg against the exact ones for w_c and q.
 * FT_OK or FT_ERR_NOMEM; *out is zeroed on error. */
FT_EXPORT ft_error ft_exact_compare(const ft_config *cfg, double w_c, double q, ft_precision p,
                                    ft_exact_error *out);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_EXACT_H */
