/* cmd_run.c - frictris run: a scene run, its trace (spec/FORMATS.md section
 * 3) on stdout or in a file, and if asked its final map, final loads and
 * draw log; every output replaced only when all of them are complete. */
#include "cmd.h"
#include "spawn.h"
#include "util.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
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
 * none of them one of the run's inputs (the scene file, the initial map),
 * nor the checkpoint resumed (resumed: when the checkpoints go elsewhere),
 * nor the checkpoints (ckpt, may be NULL), beside which the trace is
 * written in place (cli_trace_in_place): it is not opened here. */
static int open_outputs(const cli_run_outputs *out, const char *map_in, const char *ckpt,
                        const char *ck_option, const char *resumed, cli_output *outs)
{
    const char *paths[N_OUT + 4] = {out->trace, out->map, out->loads, out->draws,
                                    out->scene, map_in,   resumed,    ckpt};
    const char *const labels[N_OUT + 4] = {out->trace ? "--trace" : "the trace",
                                           "--final-map",
                                           "--final-loads",
                                           "--draws",
                                           "the scene",
                                           "the initial map",
                                           "--resume",
                                           ck_option};
    memset(outs, 0, N_OUT * sizeof *outs);
    unsigned given = 1u; /* the trace always */
    for (int k = 1; k < N_OUT + 4; k++)
        given |= paths[k] != NULL ? 1u << k : 0u;
    int status = cli_outputs_distinct(paths, labels, N_OUT + 4, given, 7u << N_OUT);
    if (status != 0)
        return status;
    if (ckpt == NULL)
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

/* ------------------------------------------------------- checkpoints */

/* The signals of a checkpointed run: SIGUSR1 asks for a checkpoint, the
 * stop signals for a checkpoint and the end, each at the next tap
 * boundary. */
static volatile sig_atomic_t ck_save = 0, ck_stop = 0;
static void on_ck_signal(int sig)
{
    if (sig == SIGUSR1)
        ck_save = 1;
    else
        ck_stop = sig;
}

static void install_ck_signals(void)
{
    static bool installed = false; /* a sweep's run retried from tap 0 keeps a stop */
    if (installed)
        return;
    installed = true;
    cli_install_stop_handler(on_ck_signal);
    cli_install_handler(SIGUSR1, on_ck_signal, NULL);
}

/* A run under way: its simulation, its outputs and, when checkpointed,
 * the trace's length and checksum so far. */
typedef struct run_state {
    ft_sim *sim;
    const ft_params *p;
    cli_output *outs;
    const cli_run_outputs *paths; /* as given, for the stop's hint */
    cli_progress progress;
    const cli_checkpointing *ck; /* NULL: no checkpoints */
    char *scene_text;            /* the scene as run, for the checkpoints */
    uint64_t bytes, sum;         /* the trace written so far */
    double last_saved;           /* when the last checkpoint was written */
    uint64_t saved_tap;          /* the tap of the checkpoint at the path (UINT64_MAX: none) */
    cli_lock *trace_lock;        /* the trace's, when checkpointed (ck->lock) */
} run_state;

/* The trace's bytes: written, counted and hashed (the checkpoints record
 * them, FORMATS.md section 11). */
static bool trace_put(run_state *rs, const char *bytes, size_t n)
{
    rs->bytes += n;
    rs->sum = ft_checksum(rs->sum, bytes, n);
    return fwrite(bytes, 1, n, rs->outs[OUT_TRACE].f) == n;
}

static bool trace_line(run_state *rs)
{
    char line[FT_TRACE_LINE_MAX];
    size_t n = ft_trace_format_line(rs->p->record, ft_sim_observe(rs->sim), line);
    return trace_put(rs, line, n);
}

/* The checkpoint of the run as it stands, after the trace is on disk.
 * Returns 0 or an exit status after a message. */
static int save_checkpoint(run_state *rs)
{
    FILE *trace = rs->outs[OUT_TRACE].f;
    if (fflush(trace) != 0 || fsync(fileno(trace)) != 0)
        return cli_output_failed(&rs->outs[OUT_TRACE], errno); /* once: not at its close */
    ft_checkpoint c;
    ft_checkpoint_init(&c);
    ft_checkpoint_of_sim(&c, rs->sim);
    c.trace_bytes = rs->bytes;
    c.trace_sum = rs->sum;
    c.every = rs->ck->every;
    c.seconds = rs->ck->seconds;
    c.scene_text = rs->scene_text;               /* borrowed: */
    c.cfg = (ft_config *)ft_sim_config(rs->sim); /* c is not cleared */
    cli_output o;
    int opened = cli_output_open(&o, rs->ck->path, "--checkpoint");
    if (opened != 0)
        return opened;
    o.sync = true; /* temporary, fsync, rename, fsync of the folder */
    ft_error err = ft_checkpoint_write(&c, o.f);
    if (err == FT_ERR_NOMEM) {
        cli_output_close(&o, false);
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    rs->last_saved = cli_now();
    int st = cli_output_close(&o, true);
    if (st == 0)
        rs->saved_tap = c.last.t;
    return st;
}

/* After tap t: a checkpoint when one is due or asked for. */
static int checkpoint_after(run_state *rs, uint64_t t)
{
    const cli_checkpointing *ck = rs->ck;
    bool due = ck_save || ck_stop || (ck->every > 0 && t % ck->every == 0) ||
               (ck->seconds > 0 && cli_now() - rs->last_saved >= (double)ck->seconds);
    if (!due || (t == rs->p->taps && !ck_stop))
        return 0; /* the end writes the outputs themselves */
    ck_save = 0;
    return save_checkpoint(rs);
}

/* path as one shell word: as it is, or single-quoted when the shell would
 * read it otherwise. */
static const char *shell_word(const char *path, char *buf, size_t size)
{
    if (strpbrk(path, " '\"$`\\;&|<>()*?[]#~!{}") == NULL || cli_shell_quote(path, buf, size) != 0)
        return path;
    return buf;
}

/* "stopped by signal 15 after tap 2831 of 8000: checkpoint C written;
 * continue with frictris run --resume C --trace T ...", the paths as given,
 * quoted for the shell where they need it. */
static void say_stopped(const run_state *rs)
{
    const char *opt[3] = {"--trace", "--final-map", "--final-loads"};
    const char *path[3] = {rs->paths->trace, rs->paths->map, rs->paths->loads};
    char hint[3 * (PATH_MAX + 40) + PATH_MAX + 40], q[PATH_MAX * 4 + 8];
    size_t n = (size_t)snprintf(hint, sizeof hint, "frictris run --resume %s",
                                shell_word(rs->ck->path, q, sizeof q));
    for (int k = 0; k < 3 && n < sizeof hint; k++)
        if (path[k] != NULL)
            n += (size_t)snprintf(hint + n, sizeof hint - n, " %s %s", opt[k],
                                  shell_word(path[k], q, sizeof q));
    cli_say("stopped by signal %d after tap %llu of %llu: checkpoint %s written; continue with %s",
            (int)ck_stop, (unsigned long long)ft_sim_observe(rs->sim)->t,
            (unsigned long long)rs->p->taps, rs->ck->path, hint);
}

/* ------------------------------------------------------------- taps */

/* The taps and the trace, then the final map and loads.  Returns 0, an
 * exit status after a message (a checkpoint that failed), or EXIT_STOPPED
 * (a stop signal, after its checkpoint); a write error of the trace or the
 * map shows in ferror(), reported when the output is finished. */
static int run_taps(run_state *rs)
{
    const ft_params *p = rs->p;
    cli_progress progress = rs->progress;
    uint64_t first = ft_sim_observe(rs->sim)->t; /* 0, or the checkpoint's tap */
    bool ok = true;
    /* the trace in place is cut only now, the run under way */
    int st = rs->ck != NULL ? cli_trace_begin(&rs->outs[OUT_TRACE], rs->trace_lock, rs->bytes) : 0;
    if (st == 0 && (rs->ck == NULL || rs->ck->from == NULL)) { /* a new run: the header and tap 0 */
        char head[FT_TRACE_LINE_MAX];
        size_t n = ft_trace_format_header(p->record, head);
        ok = trace_put(rs, head, n) && trace_line(rs);
        if (ok && rs->ck != NULL) /* tap 0: the initial packing is not done twice */
            st = save_checkpoint(rs);
    }
    if (p->taps == first && progress == CLI_PROGRESS_TERMINAL)
        progress = CLI_PROGRESS_NONE;
    double start = cli_now(), last = start;
    for (uint64_t t = first + 1; ok && st == 0 && !ck_stop && t <= p->taps; t++) {
        ft_sim_tap(rs->sim);
        ok = trace_line(rs);
        if (ok && rs->ck != NULL)
            st = checkpoint_after(rs, t);
        if (progress != CLI_PROGRESS_NONE)
            progress_line(progress, t - first, p->taps - first, start, &last);
    }
    if (progress == CLI_PROGRESS_TERMINAL && last > start)
        fputs("\r\033[K", stderr);
    if (st == 0 && ok && ck_stop && rs->ck != NULL && ft_sim_observe(rs->sim)->t < p->taps) {
        /* a stop that came after the last tap's test, or before any tap of
         * a resume whose checkpoints go elsewhere: the checkpoint now */
        if (rs->saved_tap != ft_sim_observe(rs->sim)->t)
            st = save_checkpoint(rs);
        if (st == 0 && !rs->ck->quiet)
            say_stopped(rs);
        if (st == 0)
            return EXIT_STOPPED;
    }
    if (st != 0)
        return st;
    if (progress == CLI_PROGRESS_LOG)
        fprintf(stderr, "frictris: %llu taps done in %.1f s\n",
                (unsigned long long)(p->taps - first), cli_now() - start);
    if (ok && rs->outs[OUT_MAP].f != NULL)
        ok = ft_map_write(ft_sim_config(rs->sim), rs->outs[OUT_MAP].f) == FT_OK;
    if (ok && rs->outs[OUT_LOADS].f != NULL)
        ok = ft_loads_dump_write(ft_sim_config(rs->sim), ft_sim_loads(rs->sim),
                                 rs->outs[OUT_LOADS].f) == FT_OK;
    return ok ? 0 : EXIT_RUNTIME;
}

/* The simulation: a new run, or the checkpoint's continued. */
static ft_error start_sim(const ft_params *p, const ft_config *initial,
                          const ft_sim_options *options, const cli_checkpointing *ck,
                          cli_progress progress, ft_sim **sim)
{
    if (ck != NULL && ck->from != NULL)
        return ft_sim_resume(p, ck->from->cfg, &ck->from->rng, &ck->from->last, options, sim);
    double packing = cli_now();
    if (progress == CLI_PROGRESS_LOG)
        progress_start(p);
    ft_error err = ft_sim_new(p, initial, options, sim);
    if (err == FT_OK && progress == CLI_PROGRESS_LOG)
        fprintf(stderr, "frictris: initial packing done in %.1f s: %zu grains\n",
                cli_now() - packing, ft_sim_observe(*sim)->N);
    return err;
}

/* What a checkpointed run may not be asked for, and its box (a resumed
 * init = map run's is the checkpoint's map's). */
static int check_checkpointing(ft_scene *scene, const cli_run_outputs *out,
                               const cli_checkpointing *ck)
{
    if (out->draws != NULL)
        return cli_usage_error("--draws cannot be combined with checkpoints: a draw log is "
                               "written whole, from tap 0, by one process");
    if (out->trace == NULL || strcmp(out->trace, "-") == 0)
        return cli_usage_error("a checkpointed run needs --trace FILE: its trace is written in "
                               "place, to be continued, and standard output cannot be");
    /* the checkpoint is replaced, then removed, by name: a link or a device
     * there (/dev/null) would be removed instead of a checkpoint */
    struct stat st;
    bool exists = lstat(ck->path, &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) {
        cli_say("%s: error: not a regular file: a checkpoint is a regular file (or absent), "
                "replaced as the run goes and removed at its end",
                ck->path);
        return EXIT_INPUT;
    }
    if (exists && ck->from == NULL) { /* a run started again would lose it */
        cli_say("%s: error: a checkpoint is there: continue its run with --resume %s, or "
                "remove it to start the run again",
                ck->path, ck->path);
        return EXIT_INPUT;
    }
    if (ck->from != NULL && scene->params.init == FT_INIT_MAP) {
        scene->params.width = ft_config_width(ck->from->cfg);
        scene->params.height = ft_config_height(ck->from->cfg);
    }
    return 0;
}

/* The option that named the checkpoints: --resume FILE without
 * --checkpoint writes them to FILE. */
static const char *option_of(const cli_checkpointing *ck)
{
    return ck->from_path != NULL && strcmp(ck->from_path, ck->path) == 0 ? "--resume"
                                                                         : "--checkpoint";
}

/* The checkpoint's temporary can be made beside it (its folder exists and
 * is writable), so that a checkpoint that cannot be written is refused
 * before the trace is emptied or cut. */
static int probe_checkpoint(const cli_checkpointing *ck)
{
    cli_output o;
    int st = cli_output_open(&o, ck->path, option_of(ck));
    if (st == 0 && (st = cli_output_finish(&o)) == 0)
        st = cli_output_commit(&o, false);
    return st;
}

/* The checkpoint a run resumes is one of its inputs when its checkpoints
 * go elsewhere (given as the same path, it is the checkpoint it replaces). */
static const char *resumed_input(const cli_checkpointing *ck)
{
    if (ck == NULL || ck->from == NULL || ck->from_path == NULL)
        return NULL;
    return strcmp(ck->from_path, ck->path) == 0 ? NULL : ck->from_path;
}

/* What a checkpointed run prepares before its initial packing: the stop
 * signals (a stop during the rain waits for tap 0's checkpoint), the
 * scene's text, the checkpoint's folder probed and the trace in place (a
 * resume's checked; cut when the run is under way, run_taps); its outputs
 * are synchronised to the disk when they are finished, before the
 * checkpoint is removed. */
static int start_checkpointing(run_state *rs, const ft_scene *scene)
{
    const cli_checkpointing *ck = rs->ck;
    install_ck_signals();
    if (ck->from != NULL && resumed_input(ck) == NULL)
        rs->saved_tap = ck->from->last.t; /* the checkpoint resumed is at the path */
    int st = cli_scene_text(scene, &rs->scene_text);
    if (st == 0)
        st = probe_checkpoint(ck);
    if (st == 0)
        st = cli_trace_in_place(&rs->outs[OUT_TRACE], &ck->lock->trace, rs->paths->trace, ck->from,
                                &rs->bytes, &rs->sum);
    rs->trace_lock = &ck->lock->trace;
    for (int k = 0; k < N_OUT; k++)
        rs->outs[k].sync = true;
    return st;
}

/* The message of a simulation that did not start; its exit status. */
static int report_start(ft_error err, const cli_checkpointing *ck)
{
    if (ck != NULL && ck->from != NULL && err == FT_ERR_STATE)
        cli_say("%s: error: the checkpoint cannot be continued: its last observation's R or "
                "phi is not its map's (R12: from the loads for the scene's w_c and q)",
                ck->from_path);
    else if (ck != NULL && ck->from != NULL)
        cli_say("%s: error: the checkpoint cannot be continued: %s", ck->from_path,
                ft_error_message(err));
    else
        cli_say("error: %s", ft_error_message(err));
    return cli_exit_status(err);
}

/* cli_run, its locks held when checkpointed. */
static int run_locked(ft_scene *scene, const cli_scene_origin *origin, const cli_run_outputs *out,
                      cli_progress progress, const cli_checkpointing *ck)
{
    const ft_params *p = &scene->params;
    if (out->draws != NULL && p->engine == FT_ENGINE_FAST)
        return cli_usage_error("--draws needs engine = ref: the fast engine draws from its own "
                               "copy of the stream and logs no draws (spec/MODEL.md R14)");
    int status = ck != NULL ? check_checkpointing(scene, out, ck) : 0;
    ft_config *initial = NULL;
    if (status == 0 && (ck == NULL || ck->from == NULL))
        status = cli_load_initial(scene, origin, &initial);
    if (status == 0) /* R15: exact's memory bounded before any output */
        status = cli_exact_guard(p, NULL, NULL, &origin->at[3]);
    cli_output outs[N_OUT];
    if (status == 0)
        status = open_outputs(out, p->init == FT_INIT_MAP ? scene->init_map : NULL,
                              ck ? ck->path : NULL, ck ? option_of(ck) : NULL, resumed_input(ck),
                              outs);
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
    run_state rs = {NULL,      p,          outs, out, progress, ck, NULL, 0, FT_CHECKSUM_INIT,
                    cli_now(), UINT64_MAX, NULL};
    bool resuming = ck != NULL && ck->from != NULL;
    if (err == FT_OK && resuming) /* the state checked before its trace is cut */
        err = start_sim(p, initial, &options, ck, progress, &sim);
    if (err == FT_OK && ck != NULL) /* before the rain, which would be lost */
        status = start_checkpointing(&rs, scene);
    if (err == FT_OK && status == 0 && !resuming)
        err = start_sim(p, initial, &options, ck, progress, &sim);
    ft_config_free(initial);
    if (err != FT_OK)
        status = report_start(err, ck);
    rs.sim = sim;
    int ran = status == 0 ? run_taps(&rs) : status;
    bool done = ran == 0;
    int closing = close_outputs(outs, done);
    if (done && closing == 0 && ck != NULL)
        (void)unlink(ck->path); /* its run is done */
    free(rs.scene_text);
    ft_sim_free(sim);
    ft_drawlog_free(log);
    if (ran == EXIT_STOPPED)
        return closing != 0 ? EXIT_RUNTIME : EXIT_STOPPED;
    if (ran != 0)
        return ran;
    return closing != 0 ? EXIT_RUNTIME : 0;
}

int cli_run(ft_scene *scene, const cli_scene_origin *origin, const cli_run_outputs *out,
            cli_progress progress, const cli_checkpointing *ck)
{
    if (ck != NULL && ck->path == NULL)
        ck = NULL;
    if (ck == NULL || ck->lock != NULL)
        return run_locked(scene, origin, out, progress, ck);
    cli_run_lock lock; /* a caller that took none (a sweep's run) */
    cli_checkpointing own = *ck;
    own.lock = &lock;
    install_ck_signals(); /* a stop while locked ends through the release */
    int st = cli_run_lock_take(&lock, ck->path, ck->from != NULL ? ck->from_path : NULL,
                               out->trace);
    if (st == 0)
        st = run_locked(scene, origin, out, progress, &own);
    cli_run_lock_release(&lock);
    return st;
}

/* --checkpoint-every T and --checkpoint-seconds S, or the checkpoint's
 * own when a resume does not give them. */
static int checkpoint_numbers(const cli_options *op, const ft_checkpoint *from,
                              cli_checkpointing *ck)
{
    const char *text[2] = {op->ck_every, op->ck_seconds};
    static const char *const name[2] = {"--checkpoint-every", "--checkpoint-seconds"};
    static const uint64_t hi[2] = {FT_MAX_TAPS, UINT32_MAX};
    uint64_t *slot[2] = {&ck->every, &ck->seconds};
    for (int k = 0; k < 2; k++) {
        *slot[k] = from == NULL ? 0 : k == 0 ? from->every : from->seconds;
        if (text[k] != NULL && ck->path == NULL)
            return cli_usage_error("%s needs --checkpoint FILE (or --resume FILE)", name[k]);
        if (text[k] != NULL && !cli_parse_uint(text[k], strlen(text[k]), 1, hi[k], slot[k]))
            return cli_usage_error("%s %s: expected a number of %s in [1, %llu]", name[k], text[k],
                                   k == 0 ? "taps" : "seconds", (unsigned long long)hi[k]);
    }
    return 0;
}

/* --resume FILE: the checkpoint, and the scene it continues: the scene
 * file given, or else the checkpoint's own, with the --set options over it
 * either way; it must be the checkpoint's, engine apart. */
static int resume_of(const cli_options *op, ft_scene *scene, cli_scene_origin *origin,
                     ft_checkpoint *from)
{
    int st = cli_checkpoint_load(op->resume, NULL, from);
    ft_scene run;
    ft_scene_init(&run);
    if (st == 0 && op->positional == NULL) {
        memset(origin, 0, sizeof *origin); /* the checkpoint's keys have no places */
        st = ft_scene_copy(&run, &from->scene) == FT_OK ? 0 : EXIT_RUNTIME;
        if (st == 0)
            st = cli_apply_sets(op, &run, 0, origin);
        if (st == 0) {
            ft_scene_clear(scene);
            *scene = run; /* moved */
            ft_scene_init(&run);
        }
    }
    if (st == 0)
        st = cli_checkpoint_scene(from, op->resume, scene);
    ft_scene_clear(&run);
    return st;
}

int cmd_run(int argc, char **argv)
{
    cli_options op;
    ft_scene scene;
    cli_scene_origin origin;
    int status = cli_scene_of_args(argc, argv,
                                   "set trace final-map final-loads draws progress checkpoint "
                                   "resume checkpoint-every checkpoint-seconds",
                                   &op, &scene, &origin);
    cli_run_outputs out = {op.trace, op.final_map, op.final_loads, op.draws, op.positional};
    cli_progress mode = op.progress             ? CLI_PROGRESS_LOG
                        : isatty(STDERR_FILENO) ? CLI_PROGRESS_TERMINAL
                                                : CLI_PROGRESS_NONE;
    ft_checkpoint from;
    ft_checkpoint_init(&from);
    cli_run_lock lock = {.ckpt.fd = -1, .from.fd = -1, .trace.fd = -1};
    cli_checkpointing ck = {
        op.checkpoint ? op.checkpoint : op.resume, 0, 0, NULL, op.resume, false, &lock};
    if (status == 0 && ck.path != NULL) { /* before the checkpoint or the trace is read */
        install_ck_signals();
        status = cli_run_lock_take(&lock, ck.path, op.resume, op.trace);
    }
    if (status == 0 && op.resume != NULL && (status = resume_of(&op, &scene, &origin, &from)) == 0)
        ck.from = &from;
    if (status == 0)
        status = checkpoint_numbers(&op, ck.from, &ck);
    if (status == 0)
        status = cli_run(&scene, &origin, &out, mode, &ck);
    cli_run_lock_release(&lock); /* last: after the checkpoint is removed */
    ft_checkpoint_clear(&from);
    ft_scene_clear(&scene);
    return status;
}
