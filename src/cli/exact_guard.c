/* exact_guard.c - precision = exact within a memory cap (spec/MODEL.md R15,
 * spec/FORMATS.md section 6).  GMP cannot report an allocation failure, so
 * the memory that exact arithmetic needs is bounded before any work (a
 * refusal, exit status 2), and an allocation that still fails, or passes
 * the cap, ends the program with a message and exit status 1 instead of
 * GMP's abort. */
#include "util.h"

#include <stdlib.h>
#include <unistd.h>

/* The cap of precision = exact's memory (FORMATS.md section 6): 2 GiB,
 * bytes as ft_exact_memory_estimate counts them. */
#define EXACT_CAP ((uint64_t)2 << 30)

static const double GiB = 1073741824.0, MiB = 1048576.0;

/* R15's out-of-memory handler: the process ends here, with its temporaries
 * removed and one line on stderr. */
static void out_of_memory(size_t in_use, size_t request)
{
    cli_remove_temporaries();
    if ((uint64_t)in_use + request > EXACT_CAP)
        cli_say("error: out of memory in exact precision (%.1f MiB held, %zu more bytes asked "
                "for, above the cap of %.0f GiB; MODEL.md R15)",
                (double)in_use / MiB, request, (double)EXACT_CAP / GiB);
    else
        cli_say("error: out of memory in exact precision (%.1f MiB held, %zu more bytes asked "
                "for)",
                (double)in_use / MiB, request);
    _exit(EXIT_RUNTIME);
}

/* The shortest "%.*g" of x that reads back as x. */
static void shortest(double x, char *buf, size_t size)
{
    for (int digits = 1; digits <= 17; digits++) {
        snprintf(buf, size, "%.*g", digits, x);
        if (strtod(buf, NULL) == x)
            return;
    }
}

/* The m of q = k / 2^m, k odd (0 for 0 and 1). */
static int dyadic_exponent(double q)
{
    int m = 0;
    for (double x = q; m < 1100 && x != (double)(long long)x; x *= 2)
        m++;
    return m;
}

int cli_exact_guard(const ft_params *p, const ft_config *cfg, const char *map, const ft_diag *at)
{
    if (p->precision != FT_PRECISION_EXACT)
        return 0;
    uint64_t need = 0;
    if (cfg == NULL) {
        need = ft_exact_memory_estimate(p);
    } else if (ft_exact_memory_estimate_config(cfg, p->w_c, p->q, &need) != FT_OK) {
        cli_say("error: %s", ft_error_message(FT_ERR_NOMEM));
        return EXIT_RUNTIME;
    }
    if (need > EXACT_CAP) {
        char q[32], box[700];
        shortest(p->q, q, sizeof q);
        if (map != NULL)
            snprintf(box, sizeof box, "the map %.300s as it stands (width %ld x height %ld)", map,
                     (long)ft_config_width(cfg), (long)ft_config_height(cfg));
        else
            snprintf(box, sizeof box, "width %ld x height %ld", (long)p->width, (long)p->height);
        ft_diag diag;
        ft_diag_set(&diag, FT_ERR_SIZE, at ? at->file : "", at ? at->line : 0, at ? at->column : 0,
                    "precision = exact needs up to %.1f GiB for %s at q = %s (k / 2^%d), more "
                    "than the cap of %.0f GiB (MODEL.md R15): take a smaller box or a shorter "
                    "binary q",
                    (double)need / GiB, box, q, dyadic_exponent(p->q), (double)EXACT_CAP / GiB);
        return cli_report(&diag);
    }
    /* R15: GMP's allocation failures, and use above the cap, come here */
    ft_exact_set_out_of_memory(out_of_memory, (size_t)EXACT_CAP);
    return 0;
}
