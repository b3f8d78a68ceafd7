/* exact.h - R15's exact arithmetic (libfrictris_exact, GMP).
 *
 * The loads of R10 computed exactly: every input of the model is binary64
 * (q, w_c, the weight 1), so every exact value is a dyadic rational m 2^e,
 * kept as a GMP integer and an exponent.  The model never names GMP: this
 * library plugs into it through the ft_loads_backend hook (model.h).
 *
 * GMP cannot report an allocation failure: by default it aborts.  The
 * memory exact arithmetic needs is bounded before it starts
 * (ft_exact_memory_estimate), and ft_exact_set_out_of_memory hands a
 * failure, or use above a cap, to a handler that the program provides;
 * every other allocation of this library reports FT_ERR_NOMEM. */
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

/* ------------------------------------------------------------ memory */

/* R15: an upper bound of the bytes that precision = exact holds at once for
 * the loads of any relaxed configuration of p's box (width, height) for p's
 * w_c and q, and of every relaxed configuration of a run of p with
 * schedule = tap (the scratch space persists from tap to tap, each value at
 * the largest size it has had).  GMP's limbs, the allocator's overhead (16
 * bytes a block) and the exact backend's arrays; not the model's own
 * memory.  The bound (spec/MODEL.md R15): with q = k 2^-m (k odd), a load
 * at row y of a relaxed configuration is a multiple of 2^-(m (H-1-y))
 * (R10's theorem) and at most N, so it needs m (H-1-y) + log2 N + 2 bits;
 * summed over the sites, about L H^2 m / 16 bytes for large H.  UINT64_MAX
 * for a box that ft_config_check_box refuses.  Mid-tap configurations of schedule = move are not
 * relaxed, and may need more (a cap set by ft_exact_set_out_of_memory
 * bounds them). */
FT_EXPORT uint64_t ft_exact_memory_estimate(const ft_params *p);

/* The same bound for cfg's loads as it stands (relaxed or not: the
 * longest chain of givers is taken from cfg's own plan) for w_c and q.
 * FT_OK, or FT_ERR_NOMEM (scratch space; *bytes is then 0). */
FT_EXPORT ft_error ft_exact_memory_estimate_config(const ft_config *cfg, double w_c, double q,
                                                   uint64_t *bytes);

/* What to do when exact arithmetic runs out of memory: in_use is the
 * bytes GMP holds through these functions, request the bytes asked for.
 * Like C++'s new_handler, the handler either ends the process (e.g. a
 * message and _exit) or makes memory available and returns, and then the
 * allocation is tried again. */
typedef void (*ft_exact_oom_handler)(size_t in_use, size_t request);

/* Installs GMP memory functions (mp_set_memory_functions, for every GMP
 * user of the process) that call handler when an allocation fails, or
 * would bring the bytes held above cap (0: no cap), instead of aborting;
 * handler NULL restores GMP's own functions (which abort).  Also resets
 * the peak of ft_exact_memory_use.  Call it before any GMP value exists
 * (blocks allocated by other functions must not reach these), and not
 * while another thread computes exactly. */
FT_EXPORT void ft_exact_set_out_of_memory(ft_exact_oom_handler handler, size_t cap);

/* The bytes GMP holds through the functions of ft_exact_set_out_of_memory
 * now and at most since they were installed (0 and 0 if they are not).
 * Both pointers are required. */
FT_EXPORT void ft_exact_memory_use(size_t *in_use, size_t *peak);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_EXACT_H */
