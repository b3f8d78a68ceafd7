/* drawlog.c - draw logs (spec/FORMATS.md section 7): every raw output of
 * the stream with what it decided, interleaved with the changes it caused,
 * for implementers to find the first draw where their run departs. */
#include "ft_internal.h"

#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

struct ft_drawlog {
    FILE *out;
    ft_scene scene;
};

ft_drawlog *ft_drawlog_new(FILE *out, const ft_scene *scene)
{
    ft_drawlog *log = calloc(1, sizeof *log);
    if (log == NULL)
        return NULL;
    log->out = out;
    log->scene = *scene;
    fprintf(out, "# frictris draw log 1 (spec/MODEL.md %s, spec/FORMATS.md section 7)\n",
            FT_SPEC_VERSION);
    fputs("# scene:", out);
    fprintf(out, " width=%ld height=%ld", (long)scene->width, (long)scene->height);
    if (isinf(scene->w_c))
        fputs(" w_c=inf", out);
    else
        fprintf(out, " w_c=%.17g", scene->w_c);
    fprintf(out, " p_up=%.17g q=%.17g seed=%lu taps=%llu init=%s schedule=%s\n", scene->p_up,
            scene->q, (unsigned long)scene->seed, (unsigned long long)scene->taps,
            scene->init == FT_INIT_RAIN ? "rain" : scene->init == FT_INIT_GROUND ? "ground" : "map",
            scene->schedule == FT_SCHEDULE_TAP ? "tap" : "move");
    fputs("# D index raw primitive purpose tap step grain -> outcome   (one raw output)\n", out);
    fputs("# E what grain -> x y orientation                           (one change)\n", out);
    return log;
}

void ft_drawlog_free(ft_drawlog *log) { free(log); }

/* What the draw decided, from its raw value and purpose (MODEL.md R6-R11). */
static void outcome(const ft_drawlog *log, const ft_draw *d, char *buf, size_t size)
{
    const char *w = d->purpose.what;
    double u = (double)d->raw / 4294967296.0;
    if (strcmp(d->primitive, "I") == 0) {
        uint32_t k = d->raw / (UINT32_MAX / d->n);
        if (k >= d->n)
            snprintf(buf, size, "rejected (k=%lu >= n), drawn again", (unsigned long)k);
        else if (strcmp(w, "rain-site") == 0)
            snprintf(buf, size, "k=%lu x=%lu", (unsigned long)k,
                     (unsigned long)(2 * k + (uint32_t)((log->scene.height - 1) & 1)));
        else if (strcmp(w, "pick") == 0)
            snprintf(buf, size, "grain %lu", (unsigned long)k);
        else
            snprintf(buf, size, "k=%lu", (unsigned long)k);
        return;
    }
    if (d->purpose.frozen && (strcmp(w, "u1") == 0 || strcmp(w, "u2") == 0 || strcmp(w, "u3") == 0)) {
        snprintf(buf, size, "unused (grain frozen)");
        return;
    }
    if (strcmp(w, "rain-orientation") == 0)
        snprintf(buf, size, "%s", u < 0.5 ? "A" : "B");
    else if (strcmp(w, "fall") == 0)
        snprintf(buf, size, "%s", u < 0.5 ? "DL" : "DR");
    else if (strcmp(w, "u1") == 0)
        snprintf(buf, size, "%s", u < log->scene.p_up ? "up" : "down");
    else if (strcmp(w, "u2") == 0)
        snprintf(buf, size, "%s", u < 0.5 ? "left" : "right");
    else if (strcmp(w, "u3") == 0)
        snprintf(buf, size, "%s", u < 0.5 ? "turn if 3 free and admissible" : "no turn");
    else
        snprintf(buf, size, "U=%a", u);
}

static void on_draw(void *ctx, const ft_draw *d)
{
    ft_drawlog *log = ctx;
    char prim[32], out[96];
    if (strcmp(d->primitive, "I") == 0)
        snprintf(prim, sizeof prim, "I(%lu)", (unsigned long)d->n);
    else
        snprintf(prim, sizeof prim, "%s", d->primitive);
    outcome(log, d, out, sizeof out);
    fprintf(log->out, "D %" PRIu64 " %lu %s %s %" PRIu64 " %" PRIu64 " %" PRId64 " -> %s\n",
            d->index, (unsigned long)d->raw, prim, d->purpose.what[0] ? d->purpose.what : "-",
            d->purpose.tap, d->purpose.step, d->purpose.grain, out);
}

static void on_step(void *ctx, const ft_config *cfg, const char *what, int64_t grain)
{
    ft_drawlog *log = ctx;
    if (grain < 0) {
        fprintf(log->out, "E %s\n", what);
        return;
    }
    ft_grain g = cfg->grains[grain];
    fprintf(log->out, "E %s %" PRId64 " -> %ld %ld %c\n", what, grain, (long)g.x, (long)g.y,
            g.o == FT_A ? 'A' : 'B');
}

ft_sim_options ft_drawlog_options(ft_drawlog *log)
{
    return (ft_sim_options){on_step, log, on_draw, log};
}
