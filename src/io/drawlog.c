/* drawlog.c - draw logs (spec/FORMATS.md section 7): every raw output of
 * the stream with what it decided, interleaved with the changes it caused,
 * for implementers to find the first draw where their run departs.  A log
 * watches a run of the reference engine through its observer and step hook
 * (model.h). */
#include "frictris/io.h"
#include "frictris/version.h"

#include <inttypes.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

struct ft_drawlog {
    FILE *out;
    ft_params p;
};

static void write_header(FILE *out, const ft_params *p)
{
    fprintf(out, "# frictris draw log 1 (spec/MODEL.md %s, spec/FORMATS.md section 7)\n",
            FT_SPEC_VERSION);
    fputs("# scene:", out);
    fprintf(out, " width=%ld height=%ld", (long)p->width, (long)p->height);
    if (isinf(p->w_c))
        fputs(" w_c=inf", out);
    else
        ft_fprintf(out, " w_c=%.17g", p->w_c);
    ft_fprintf(out, " p_up=%.17g q=%.17g seed=%lu taps=%llu init=%s schedule=%s", p->p_up, p->q,
               (unsigned long)p->seed, (unsigned long long)p->taps, ft_init_name(p->init),
               ft_schedule_name(p->schedule));
    if (p->rain_stop != FT_RAIN_FULL) /* R8: as the scene's text, only when not the default */
        fprintf(out, " rain_stop=%s", ft_rain_stop_name(p->rain_stop));
    fputc('\n', out);
    fputs("# D index raw primitive purpose tap step grain -> outcome   (one raw output)\n", out);
    fputs("# E what grain -> x y orientation                           (one change)\n", out);
}

ft_error ft_drawlog_new(FILE *out, const ft_params *p, ft_drawlog **log)
{
    if (log != NULL)
        *log = NULL;
    if (out == NULL || p == NULL || log == NULL)
        return FT_ERR_ARG;
    *log = calloc(1, sizeof **log);
    if (*log == NULL)
        return FT_ERR_NOMEM;
    (*log)->out = out;
    (*log)->p = *p;
    write_header(out, p);
    return FT_OK;
}

void ft_drawlog_free(ft_drawlog *log) { free(log); }

/* What an I(n) draw decided. */
static void index_outcome(const ft_drawlog *log, const ft_draw *d, char *buf, size_t size)
{
    uint32_t k;
    if (!ft_rng_index_of(d->raw, d->n, &k))
        snprintf(buf, size, "rejected (k=%lu >= n), drawn again", (unsigned long)k);
    else if (d->purpose.what == FT_PURPOSE_RAIN_SITE)
        snprintf(buf, size, "k=%lu x=%lu", (unsigned long)k,
                 (unsigned long)(2 * k + (uint32_t)((log->p.height - 1) & 1)));
    else if (d->purpose.what == FT_PURPOSE_PICK)
        snprintf(buf, size, "grain %lu", (unsigned long)k);
    else
        snprintf(buf, size, "k=%lu", (unsigned long)k);
}

const char *ft_drawlog_turn_outcome(int allows)
{
    return allows ? "turn if 3 free and admissible" : "no turn";
}

/* What the draw decided, from its raw value and purpose (MODEL.md R6-R11). */
static void outcome(const ft_drawlog *log, const ft_draw *d, char *buf, size_t size)
{
    ft_purpose w = d->purpose.what;
    double u = ft_rng_uniform_of(d->raw);
    bool uniform = w == FT_PURPOSE_U1 || w == FT_PURPOSE_U2 || w == FT_PURPOSE_U3;
    if (d->primitive == FT_PRIMITIVE_I)
        index_outcome(log, d, buf, size);
    else if (d->purpose.frozen && uniform)
        snprintf(buf, size, "unused (grain frozen)");
    else if (w == FT_PURPOSE_RAIN_ORIENTATION)
        snprintf(buf, size, "%s", u < 0.5 ? "A" : "B");
    else if (w == FT_PURPOSE_FALL)
        snprintf(buf, size, "%s", u < 0.5 ? "DL" : "DR");
    else if (w == FT_PURPOSE_U1)
        snprintf(buf, size, "%s", u < log->p.p_up ? "up" : "down");
    else if (w == FT_PURPOSE_U2)
        snprintf(buf, size, "%s", u < 0.5 ? "left" : "right");
    else if (w == FT_PURPOSE_U3)
        snprintf(buf, size, "%s", ft_drawlog_turn_outcome(u < 0.5));
    else
        ft_snprintf(buf, size, "U=%a", u);
}

static void on_draw(void *ctx, const ft_draw *d)
{
    ft_drawlog *log = ctx;
    char prim[32], out[96];
    if (d->primitive == FT_PRIMITIVE_I)
        snprintf(prim, sizeof prim, "I(%lu)", (unsigned long)d->n);
    else
        snprintf(prim, sizeof prim, "%s", ft_primitive_name(d->primitive));
    outcome(log, d, out, sizeof out);
    const char *what = ft_purpose_name(d->purpose.what);
    fprintf(log->out, "D %" PRIu64 " %lu %s %s %" PRIu64 " %" PRIu64 " %" PRId64 " -> %s\n",
            d->index, (unsigned long)d->raw, prim, what[0] ? what : "-", d->purpose.tap,
            d->purpose.step, d->purpose.grain, out);
}

static void on_step(void *ctx, const ft_config *cfg, ft_step what, int64_t grain)
{
    ft_drawlog *log = ctx;
    if (grain < 0) {
        fprintf(log->out, "E %s\n", ft_step_name(what));
        return;
    }
    ft_grain g = ft_config_grain(cfg, (size_t)grain);
    fprintf(log->out, "E %s %" PRId64 " -> %ld %ld %c\n", ft_step_name(what), grain, (long)g.x,
            (long)g.y, g.o == FT_A ? 'A' : 'B');
}

void ft_drawlog_attach(ft_drawlog *log, ft_sim_options *options)
{
    if (log == NULL || options == NULL)
        return;
    options->hook = on_step;
    options->hook_ctx = log;
    options->observer = on_draw;
    options->observer_ctx = log;
}
