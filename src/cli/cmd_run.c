/* cmd_run.c - frictris run: a scene run, its trace (spec/FORMATS.md section
 * 3) on stdout or in a file, and if asked its final map, final loads and
 * draw log; every output replaced only when all of them are complete. */
#include "cmd.h"
#include "util.h"

#include <string.h>
#include <time.h>
#include <unistd.h>

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

enum { OUT_TRACE, OUT_MAP, OUT_LOADS, OUT_DRAWS, N_OUT };

/* Opens the outputs asked for (the trace always: stdout without a path),
 * none of them one of the run's inputs (the scene file, the initial map). */
static int open_outputs(const cli_run_outputs *out, const char *map_in, cli_output *outs)
{
    const char *paths[N_OUT + 2] = {out->trace, out->map,   out->loads,
                                    out->draws, out->scene, map_in};
    const char *const labels[N_OUT + 2] = {out->trace ? "--trace" : "the trace",
                                           "--final-map",
                                           "--final-loads",
                                           "--draws",
                                           "the scene",
                                           "the initial map"};
    memset(outs, 0, N_OUT * sizeof *outs);
    unsigned given = 1u; /* the trace always */
    for (int k = 1; k < N_OUT + 2; k++)
        given |= paths[k] != NULL ? 1u << k : 0u;
    int status = cli_outputs_distinct(paths, labels, N_OUT + 2, given, 3u << N_OUT);
    if (status != 0)
        return status;
    status = cli_output_open(&outs[OUT_TRACE], paths[OUT_TRACE], "--trace");
    for (int k = 1; k < N_OUT && status == 0; k++)
        if (paths[k] != NULL)
            status = cli_output_open(&outs[k], paths[k], labels[k]);
    if (status != 0)
        for (int k = 0; k < N_OUT; k++)
            if (outs[k].f != NULL)
                cli_output_close(&outs[k], false);
    return status;
}

/* Every output finished before any is renamed into place, so that a run
 * that fails anywhere replaces none of the existing files; the trace is
 * renamed last: where it exists, the run's other outputs are complete too
 * (sweeps rely on it). */
static int close_outputs(cli_output *outs, bool ok)
{
    int closing = 0;
    for (int k = 0; k < N_OUT; k++)
        if (outs[k].f != NULL) {
            outs[k].quiet = closing != 0; /* the first failure is the message */
            closing |= cli_output_finish(&outs[k]);
        }
    for (int k = 1; k <= N_OUT; k++)
        closing |= cli_output_commit(&outs[k % N_OUT], ok && closing == 0);
    return closing;
}

/* The progress on stderr: on a terminal, one line redrawn at most twice a
 * second; for logs (--progress), a line every 10 s. */
static void progress_line(cli_progress mode, uint64_t t, uint64_t taps, double start, double *last)
{
    if (cli_now() - *last < (mode == CLI_PROGRESS_LOG ? 10.0 : 0.5))
        return;
    *last = cli_now();
    double el = *last - start;
    fprintf(stderr, "%sfrictris: tap %llu/%llu (%.1f%%), %.0f s elapsed, about %.0f s left%s",
            mode == CLI_PROGRESS_LOG ? "" : "\r", (unsigned long long)t, (unsigned long long)taps,
            100.0 * (double)t / (double)taps, el, el * (double)(taps - t) / (double)t,
            mode == CLI_PROGRESS_LOG ? "\n" : " ");
}

/* --progress before the initial packing: what it is, and for a rain the
 * time it may take.  The rain's cost is its fall steps, about N H / 2 for
 * N = 3/4 of the sites (measured: 22 ns a step with engine = fast, 34 with
 * ref, on the 2-core machine of the README's table). */
static void progress_start(const ft_params *p)
{
    if (p->init != FT_INIT_RAIN) {
        fprintf(stderr, "frictris: %s: %ld x %ld box, %llu taps\n", ft_init_name(p->init),
                (long)p->width, (long)p->height, (unsigned long long)p->taps);
        return;
    }
    double sites = (double)p->width * (double)p->height;
    double grains = 0.75 * sites;
    if (p->max_grains != FT_NO_CAP && (double)p->max_grains < grains)
        grains = (double)p->max_grains;
    double ns = p->engine == FT_ENGINE_FAST ? 22.0 : 34.0;
    fprintf(stderr,
            "frictris: rain: %ld x %ld box, about %.0f grains, about %.3g s (no progress is shown "
            "during the rain), then %llu taps\n",
            (long)p->width, (long)p->height, grains,
            grains * 0.5 * (double)p->height * ns * 1e-9 + 1e-3, (unsigned long long)p->taps);
}

/* The taps and the trace, then the final map and loads.  Returns whether
 * every write succeeded (a write error shows in ferror(), reported when the
 * output is finished). */
static bool run_taps(ft_sim *sim, const ft_params *p, cli_output *outs, cli_progress progress)
{
    FILE *trace = outs[OUT_TRACE].f;
    bool ok = ft_trace_write_header(p->record, trace) == FT_OK &&
              ft_trace_write_line(p->record, ft_sim_observe(sim), trace) == FT_OK;
    if (p->taps == 0 && progress == CLI_PROGRESS_TERMINAL)
        progress = CLI_PROGRESS_NONE;
    double start = cli_now(), last = start;
    for (uint64_t t = 1; ok && t <= p->taps; t++) {
        ft_sim_tap(sim);
        ok = ft_trace_write_line(p->record, ft_sim_observe(sim), trace) == FT_OK;
        if (progress != CLI_PROGRESS_NONE)
            progress_line(progress, t, p->taps, start, &last);
    }
    if (progress == CLI_PROGRESS_TERMINAL && last > start)
        fputs("\r\033[K", stderr);
    if (progress == CLI_PROGRESS_LOG)
        fprintf(stderr, "frictris: %llu taps done in %.1f s\n", (unsigned long long)p->taps,
                cli_now() - start);
    if (ok && outs[OUT_MAP].f != NULL)
        ok = ft_map_write(ft_sim_config(sim), outs[OUT_MAP].f) == FT_OK;
    if (ok && outs[OUT_LOADS].f != NULL)
        ok = ft_loads_dump_write(ft_sim_config(sim), ft_sim_loads(sim), outs[OUT_LOADS].f) == FT_OK;
    return ok;
}

int cli_run(ft_scene *scene, const cli_scene_origin *origin, const cli_run_outputs *out,
            cli_progress progress)
{
    const ft_params *p = &scene->params;
    if (out->draws != NULL && p->engine == FT_ENGINE_FAST)
        return cli_usage_error("--draws needs engine = ref: the fast engine draws from its own "
                               "copy of the stream and logs no draws (spec/MODEL.md R14)");
    ft_config *initial = NULL;
    int status = cli_load_initial(scene, origin, &initial);
    if (status == 0) /* R15: exact's memory bounded before any output */
        status = cli_exact_guard(p, NULL, NULL, &origin->at[3]);
    cli_output outs[N_OUT];
    if (status == 0)
        status = open_outputs(out, p->init == FT_INIT_MAP ? scene->init_map : NULL, outs);
    if (status != 0) {
        ft_config_free(initial);
        return status;
    }
    ft_drawlog *log = NULL;
    ft_sim_options options;
    memset(&options, 0, sizeof options);
    options.exact = ft_exact_backend(); /* R15: precision = exact */
    ft_error err = FT_OK;
    if (outs[OUT_DRAWS].f != NULL && (err = ft_drawlog_new(outs[OUT_DRAWS].f, p, &log)) == FT_OK)
        ft_drawlog_attach(log, &options);
    ft_sim *sim = NULL;
    double packing = cli_now();
    if (err == FT_OK && progress == CLI_PROGRESS_LOG)
        progress_start(p);
    if (err == FT_OK)
        err = ft_sim_new(p, initial, &options, &sim);
    if (err == FT_OK && progress == CLI_PROGRESS_LOG)
        fprintf(stderr, "frictris: initial packing done in %.1f s: %zu grains\n",
                cli_now() - packing, ft_sim_observe(sim)->N);
    ft_config_free(initial);
    if (err != FT_OK) {
        cli_say("error: %s", ft_error_message(err));
        status = cli_exit_status(err);
    }
    bool ok = err == FT_OK && run_taps(sim, p, outs, progress);
    int closing = close_outputs(outs, ok && status == 0);
    ft_sim_free(sim);
    ft_drawlog_free(log);
    if (status != 0)
        return status;
    return closing != 0 || !ok ? EXIT_RUNTIME : 0;
}

int cmd_run(int argc, char **argv)
{
    cli_options op;
    ft_scene scene;
    cli_scene_origin origin;
    int status = cli_scene_of_args(argc, argv, "set trace final-map final-loads draws progress",
                                   &op, &scene, &origin);
    cli_run_outputs out = {op.trace, op.final_map, op.final_loads, op.draws, op.positional};
    cli_progress mode = op.progress             ? CLI_PROGRESS_LOG
                        : isatty(STDERR_FILENO) ? CLI_PROGRESS_TERMINAL
                                                : CLI_PROGRESS_NONE;
    if (status == 0)
        status = cli_run(&scene, &origin, &out, mode);
    ft_scene_clear(&scene);
    return status;
}
