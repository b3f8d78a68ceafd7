/* precision.h - R15's arithmetics as one object the reference engine holds
 * for its run (not installed): binary64 itself, float, long double, or the
 * exact backend, chosen once, so that the tap never branches on it. */
#ifndef FT_PRECISION_H
#define FT_PRECISION_H

#include "frictris/model.h"

typedef struct ft_precision_work ft_precision_work;

/* Scratch space for cfg's box in arithmetic p (exact: exact's, which must
 * not be NULL, else FT_ERR_UNSUPPORTED).  FT_ERR_NOMEM. */
ft_error ft_precision_work_new(const ft_config *cfg, ft_precision p, const ft_loads_backend *exact,
                               ft_precision_work **out);
void ft_precision_work_free(ft_precision_work *w);

/* R10 (R15) on cfg, whose box is the work's and loads's: cannot fail. */
void ft_precision_work_compute(ft_precision_work *w, const ft_config *cfg, double w_c, double q,
                               ft_loads *loads);

#endif /* FT_PRECISION_H */
