/* cmd_sweep.c - frictris sweep (spec/FORMATS.md section 8).
 *
 * A sweep's runs are independent processes (fork), at most -j at a time.  A
 * run is finished exactly when its trace file exists: each run writes its
 * outputs through temporaries and renames the trace last, so an interrupted
 * sweep leaves only finished runs and temporaries, which the next attempt
 * removes before redoing those runs.  Shards take every N-th run. */
#include "cmd.h"
#include "spawn.h"
#include "sweepdir.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

typedef struct sweep_args {
    const char *file, *out, *shard;
    long jobs;
    bool status_only, wait;
    size_t shard_i, shard_n;
    long slurm_tasks; /* --slurm N (0: none), then sbatch's options */
    int n_sbatch;
    char **sbatch;
} sweep_args;

/* The number of -j N, --jobs N (spaced: "-j N" in messages) or -jN. */
static int parse_jobs(const char *v, bool spaced, long *jobs)
{
    uint64_t n = 0;
    if (!cli_parse_uint(v, strlen(v), 1, 1024, &n))
        return cli_usage_error("-j%s%s: expected a number of processes in [1, 1024]",
                               spaced ? " " : "", v);
    *jobs = (long)n;
    return 0;
}

/* The most shards a sweep is cut into (--shard I/N), stated as checked. */
#define SHARD_MAX 100000

static int parse_shard(const char *s, size_t *index, size_t *count)
{
    const char *slash = strchr(s, '/');
    uint64_t a = 0, c = 0;
    if (slash == NULL || !cli_parse_uint(s, (size_t)(slash - s), 1, SHARD_MAX, &a) ||
        !cli_parse_uint(slash + 1, strlen(slash + 1), 1, SHARD_MAX, &c) || a > c)
        return -1;
    *index = a - 1;
    *count = c;
    return 0;
}

static int parse_args(int argc, char **argv, sweep_args *sa)
{
    memset(sa, 0, sizeof *sa);
    sa->jobs = sysconf(_SC_NPROCESSORS_ONLN);
    int st = 0;
    bool jobs_seen = false;
    for (int i = 2; i < argc && st == 0; i++) {
        const char *a = argv[i];
        bool is_jobs = strcmp(a, "-j") == 0 || strcmp(a, "--jobs") == 0 ||
                       (strncmp(a, "-j", 2) == 0 && a[2] != '\0');
        if (is_jobs && jobs_seen)
            return cli_usage_error("option '-j' given twice");
        jobs_seen |= is_jobs;
        if (strcmp(a, "-j") == 0 || strcmp(a, "--jobs") == 0) {
            if (i + 1 >= argc)
                return cli_usage_error("%s needs a number of processes", a);
            st = parse_jobs(argv[++i], true, &sa->jobs);
        } else if (strncmp(a, "-j", 2) == 0 && a[2] != '\0') {
            st = parse_jobs(a + 2, false, &sa->jobs);
        } else if (strcmp(a, "--shard") == 0 || strcmp(a, "--out") == 0) {
            if (i + 1 >= argc)
                return cli_usage_error("option '%s' needs a value", a);
            const char **slot = a[2] == 's' ? &sa->shard : &sa->out;
            if (*slot != NULL) /* last-wins would drop the first silently */
                return cli_usage_error("option '%s' given twice ('%s' and '%s')", a, *slot,
                                       argv[i + 1]);
            *slot = argv[++i];
        } else if (strcmp(a, "--slurm") == 0) {
            uint64_t n = 0;
            if (i + 1 >= argc || !cli_parse_uint(argv[i + 1], strlen(argv[i + 1]), 1, 100000, &n))
                return cli_usage_error("--slurm needs a number of array tasks in [1, 100000], "
                                       "then sbatch's options");
            sa->slurm_tasks = (long)n;
            sa->sbatch = argv + i + 2; /* the rest of the line is sbatch's */
            sa->n_sbatch = argc - i - 2;
            break;
        } else if (strcmp(a, "--status") == 0 || strcmp(a, "--wait") == 0) {
            bool *flag = a[2] == 's' ? &sa->status_only : &sa->wait;
            if (*flag)
                return cli_usage_error("option '%s' given twice", a);
            *flag = true;
        } else if (a[0] == '-') {
            return cli_usage_error("unknown option '%s' for sweep (it takes -j N, --shard I/N, "
                                   "--out DIR, --status, --wait, --slurm N)",
                                   a);
        } else if (sa->file == NULL) {
            if ((st = cli_path_check(a, "the sweep file")) != 0)
                return st;
            sa->file = a;
        } else {
            return cli_usage_error("unexpected argument '%s': sweep takes one sweep file", a);
        }
    }
    if (st != 0)
        return st;
    if (sa->file == NULL)
        return cli_usage_error("sweep needs a sweep file");
    if (sa->slurm_tasks > 0 && (sa->status_only || sa->wait || sa->shard != NULL || jobs_seen))
        return cli_usage_error("--slurm writes the job scripts only: it takes no %s",
                               sa->status_only ? "--status"
                               : sa->wait      ? "--wait"
                               : jobs_seen     ? "-j (give sbatch --cpus-per-task=N)"
                                               : "--shard (each task runs one)");
    if (sa->status_only && (jobs_seen || sa->wait)) /* it runs nothing, and waits for nothing */
        return cli_usage_error("option '--status' takes no %s: it only reports",
                               jobs_seen ? "-j" : "--wait");
    if (sa->out != NULL && (st = cli_path_check(sa->out, "option '--out'")) != 0)
        return st;
    sa->shard_i = 0;
    sa->shard_n = 1;
    if (sa->shard != NULL && parse_shard(sa->shard, &sa->shard_i, &sa->shard_n) != 0)
        return cli_usage_error("--shard %s: expected I/N with 1 <= I <= N <= %d", sa->shard,
                               SHARD_MAX);
    if (sa->jobs < 1)
        sa->jobs = 1;
    return 0;
}

/* What every run starts from: the base scene, where it sets the keys of
 * the box, and the sweep file's path (the places of the sweep's keys). */
typedef struct run_base {
    const ft_scene *scene;
    const cli_scene_origin *origin;
    const char *file;
} run_base;

/* Removes the temporaries an interrupted attempt left for run i. */
static void remove_stale(const ft_sweep *sw, const char *dir, size_t i)
{
    char runs[PATH_MAX], name[1024];
    snprintf(runs, sizeof runs, "%s/runs", dir);
    ft_sweep_name(sw, i, name, sizeof name);
    size_t nlen = strlen(name);
    DIR *d = opendir(runs);
    if (d == NULL)
        return;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        /* NAME.csv.tmp.XXXXXX or NAME.map.tmp.XXXXXX */
        if (strncmp(e->d_name, name, nlen) == 0 && e->d_name[nlen] == '.' &&
            strstr(e->d_name + nlen, ".tmp.") != NULL) {
            char p[PATH_MAX + 512];
            snprintf(p, sizeof p, "%s/%s", runs, e->d_name);
            (void)unlink(p);
        }
    }
    closedir(d);
}

/* Run i's checkpoint, runs/NAME.ckpt, if there is one it can continue
 * from (else it runs from tap 0, saying why).  1 when *from holds it. */
static int run_checkpoint(const char *name, const char *path, const ft_scene *scene,
                          ft_checkpoint *from)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return 0;
    int bad = cli_checkpoint_load(path, NULL, from);
    if (bad == 0)
        bad = cli_checkpoint_scene(from, path, scene);
    if (bad != 0) {
        cli_say("sweep: run %s: its checkpoint cannot be used (above): running it from tap 0",
                name);
        ft_checkpoint_clear(from);
        (void)unlink(path); /* a regular file (count_runs), of this run */
    } else {
        cli_say("sweep: run %s: continuing from its checkpoint after tap %llu", name,
                (unsigned long long)from->last.t);
    }
    return bad == 0;
}

/* The child: one run, its trace written in place and checkpointed (on a
 * stop signal and SIGUSR1 always, and at the sweep's intervals), continued
 * from its checkpoint if it has one.  The manifest, not the trace's
 * presence, says when a run is finished. */
static int run_one(const ft_sweep *sw, const run_base *base, const char *dir, size_t i)
{
    ft_scene scene;
    ft_scene_init(&scene);
    ft_diag diag;
    if (ft_sweep_scene(sw, i, base->scene, &scene, &diag) != FT_OK)
        return cli_report(&diag);
    char trace[PATH_MAX + 1100], map[PATH_MAX + 1100], ckpt[PATH_MAX + 1100];
    char name[FT_SWEEP_NAME_MAX + 1];
    ft_sweep_name(sw, i, name, sizeof name);
    sweepdir_run_path(sw, dir, i, "csv", trace, sizeof trace);
    sweepdir_run_path(sw, dir, i, "map", map, sizeof map);
    sweepdir_run_path(sw, dir, i, "ckpt", ckpt, sizeof ckpt);
    cli_scene_origin origin; /* the box and its map as checked before the runs */
    sweepdir_run_origin(sw, base->file, i, base->origin, &origin);
    cli_run_outputs out = {trace, ft_sweep_maps(sw) ? map : NULL, NULL, NULL, NULL};
    ft_checkpoint from;
    ft_checkpoint_init(&from);
    cli_checkpointing ck = {
        ckpt, ft_sweep_checkpoint_every(sw), ft_sweep_checkpoint_seconds(sw), NULL, ckpt, true,
        NULL};
    if (run_checkpoint(name, ckpt, &scene, &from))
        ck.from = &from;
    int st = cli_run(&scene, &origin, &out, CLI_PROGRESS_NONE, &ck);
    if (st == EXIT_INPUT && ck.from != NULL) { /* its trace is not the checkpoint's */
        cli_say("sweep: run %s: its checkpoint cannot be continued (above): running it from "
                "tap 0",
                name);
        ck.from = NULL;
        (void)unlink(ckpt);
        st = cli_run(&scene, &origin, &out, CLI_PROGRESS_NONE, &ck);
    }
    ft_checkpoint_clear(&from);
    ft_scene_clear(&scene);
    return st;
}

/* SIGUSR1 (SLURM's warning): passed on to the runs, a checkpoint each;
 * the stop signals are caught by cli_stop_catch (spawn.h). */
static volatile sig_atomic_t save_signal = 0;
static void on_save(int sig)
{
    (void)sig;
    save_signal = 1;
}

/* The runs done, and this shard's. */
typedef struct tally {
    size_t done, total, shard_done, shard_total;
    size_t *todo, n_todo; /* the shard's unfinished runs */
    double start;
    const char *dir;
    const ft_manifest *m;   /* the folder's manifest as found (NULL: none) */
    ft_manifest_run *entry; /* every run's files, where ok[i] */
    bool *ok;               /* run i is finished: its files match the manifest */
    int manifest_status;    /* a manifest line that could not be written */
} tally;

static void progress(const tally *t, bool final)
{
    static double last = 0;
    double now = cli_now();
    if (!final && now - last < 5.0)
        return;
    last = now;
    double el = now - t->start;
    fprintf(stderr, "frictris: sweep: %zu/%zu runs done (this shard %zu/%zu), %.0f s elapsed",
            t->done, t->total, t->shard_done, t->shard_total, el);
    if (!final && t->shard_done > 0)
        fprintf(stderr, ", about %.0f s left",
                el * (double)(t->shard_total - t->shard_done) / (double)t->shard_done);
    fputc('\n', stderr);
}

/* Which runs are finished (their files match the manifest), and the
 * shard's to do. */
static int count_runs(const ft_sweep *sw, const char *dir, const sweep_args *sa, tally *t)
{
    t->total = ft_sweep_runs(sw);
    size_t n = t->total ? t->total : 1;
    t->todo = malloc(n * sizeof *t->todo);
    t->entry = calloc(n, sizeof *t->entry);
    t->ok = calloc(n, sizeof *t->ok);
    if (t->todo == NULL || t->entry == NULL || t->ok == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    for (size_t i = 0; i < t->total; i++) {
        char name[FT_SWEEP_NAME_MAX + 1], why[400];
        ft_sweep_name(sw, i, name, sizeof name);
        const ft_manifest_run *e = t->m ? ft_manifest_find(t->m, name) : NULL;
        bool finished = sweepdir_run_ok(sw, dir, i, e, why, sizeof why);
        if (finished) {
            t->entry[i] = *e;
            t->ok[i] = true;
        }
        t->done += finished;
        if (i % sa->shard_n != sa->shard_i)
            continue;
        t->shard_total++;
        t->shard_done += finished;
        if (!finished)
            t->todo[t->n_todo++] = i;
        for (int k = 0; !finished && !sa->status_only && k < 3; k++) {
            /* a run writes regular files only: a pipe would hang it, a
             * link would be written through and never be finished */
            char path[PATH_MAX + 1100];
            struct stat st;
            sweepdir_run_path(sw, dir, i,
                              k == 0   ? "csv"
                              : k == 1 ? "map"
                                       : "ckpt",
                              path, sizeof path);
            if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
                cli_say("%s: error: not a regular file: remove it to run the run again", path);
                return EXIT_INPUT;
            }
        }
    }
    return 0;
}

/* --status: the counts and the first runs missing. */
static int print_status(const ft_sweep *sw, const sweep_args *sa, const tally *t)
{
    printf("%zu/%zu runs done; this shard (%zu/%zu): %zu/%zu\n", t->done, t->total, sa->shard_i + 1,
           sa->shard_n, t->shard_done, t->shard_total);
    for (size_t k = 0; k < t->n_todo && k < 10; k++) {
        char name[1024], why[400];
        ft_sweep_name(sw, t->todo[k], name, sizeof name);
        const ft_manifest_run *e = t->m ? ft_manifest_find(t->m, name) : NULL;
        (void)sweepdir_run_ok(sw, t->dir, t->todo[k], e, why, sizeof why);
        if (why[0] != '\0')
            printf("missing: %s (%s: it will be run again)\n", name, why);
        else
            printf("missing: %s\n", name);
    }
    if (t->n_todo > 10)
        printf("missing: ... and %zu more\n", t->n_todo - 10);
    return t->n_todo == 0 ? 0 : EXIT_RUNTIME;
}

/* The pool of children. */
typedef struct pool {
    pid_t *child;
    size_t *child_run;
    long jobs;
    size_t running, failed;
} pool;

/* Starts run i in a child (cli_fork: a run whose sweep was killed ends
 * too, removing its temporaries, and so frees the folder's lock, which it
 * shares). */
static void start_child(pool *pl, const ft_sweep *sw, const run_base *base, const char *dir,
                        size_t i)
{
    remove_stale(sw, dir, i);
    pid_t pid = cli_fork(false);
    if (pid == 0) {
        /* exit, not _exit: stdio was flushed before the fork, and gcov
         * (make coverage) writes its counts at exit */
        exit(run_one(sw, base, dir, i));
    }
    if (pid < 0) {
        cli_say("error: cannot start a process: %s", strerror(errno));
        pl->failed++;
        return;
    }
    for (long s = 0; s < pl->jobs; s++)
        if (pl->child[s] == 0) {
            pl->child[s] = pid;
            pl->child_run[s] = i;
            break;
        }
    pl->running++;
}

/* A child ended with status ws. */
static void child_done(pool *pl, const ft_sweep *sw, pid_t pid, int ws, tally *t)
{
    for (long s = 0; s < pl->jobs; s++) {
        if (pl->child[s] != pid)
            continue;
        pl->child[s] = 0;
        pl->running--;
        size_t i = pl->child_run[s];
        char name[FT_SWEEP_NAME_MAX + 1], why[PATH_MAX + 200];
        bool good = WIFEXITED(ws) && WEXITSTATUS(ws) == 0;
        if (good && sweepdir_run_entry(sw, t->dir, i, &t->entry[i], name, sizeof name, why,
                                       sizeof why) != 0) {
            cli_say("sweep: run %s: its files cannot be read back: %s", name, why);
            pl->failed++;
        } else if (good) {
            /* the manifest names the run finished only now, its files
             * complete and checked in */
            int st = sweepdir_append_run(t->dir, &t->entry[i]);
            if (st != 0) {
                t->manifest_status = st;
                pl->failed++;
            } else {
                t->ok[i] = true;
                t->done++;
                t->shard_done++;
            }
        } else if (!cli_stopped() && WIFEXITED(ws) && WEXITSTATUS(ws) == EXIT_STOPPED) {
            ft_sweep_name(sw, i, name, sizeof name);
            cli_say("sweep: run %s was stopped by a signal after its checkpoint: run the sweep "
                    "again to continue it",
                    name);
            pl->failed++;
        } else if (!cli_stopped()) {
            ft_sweep_name(sw, i, name, sizeof name);
            cli_say("sweep: run %s failed (%s %d)", name, WIFEXITED(ws) ? "exit status" : "signal",
                    WIFEXITED(ws) ? WEXITSTATUS(ws) : WTERMSIG(ws));
            pl->failed++;
        }
        progress(t, false);
    }
}

/* Runs the shard's unfinished runs, jobs at a time.  A stop signal (caught
 * by the caller) is passed on to the children as SIGTERM: each writes its
 * checkpoint and ends, and then the sweep.  Returns the runs that failed. */
static size_t run_pool(const ft_sweep *sw, const run_base *base, const char *dir, long jobs,
                       tally *t)
{
    pool pl = {calloc((size_t)jobs, sizeof(pid_t)), calloc((size_t)jobs, sizeof(size_t)), jobs, 0,
               0};
    size_t next = 0;
    bool passed_on = false; /* the stop, to the children */
    t->start = cli_now();
    while ((next < t->n_todo || pl.running > 0) && pl.child != NULL && pl.child_run != NULL) {
        while (!cli_stopped() && next < t->n_todo && pl.running < (size_t)jobs)
            start_child(&pl, sw, base, dir, t->todo[next++]);
        if ((cli_stopped() && !passed_on) || save_signal)
            cli_children_signal(cli_stopped() ? SIGTERM : SIGUSR1);
        passed_on = cli_stopped() != 0;
        save_signal = 0;
        if (pl.running == 0)
            break;
        /* polled, not blocked in: a signal that comes between the tests
         * above and a blocking wait would wait for a run to end before it
         * is passed on (SLURM's warning, 60 s before the limit) */
        int ws = 0;
        pid_t pid = cli_wait(-1, &ws, WNOHANG);
        if (pid == 0) {
            struct timespec pause = {0, 20000000}; /* 20 ms */
            nanosleep(&pause, NULL);
            continue;
        }
        if (pid < 0 && errno == EINTR)
            continue;
        if (pid < 0)
            break;
        child_done(&pl, sw, pid, ws, t);
    }
    free(pl.child);
    free(pl.child_run);
    progress(t, true);
    return pl.failed;
}

/* What a sweep works with: the sweep, its base scene, their canonical
 * texts, its folder, the folder's lock and manifest. */
typedef struct sweep_state {
    ft_sweep *sw;
    ft_scene base;
    cli_scene_origin origin; /* where the base scene sets its keys */
    const char *dir;
    char dir_buf[PATH_MAX]; /* OUT/ as OUT, a link as the folder it points to */
    char *texts[3];         /* the sweep's, the base scene's and the maps' canonical text */
    sweepdir_lock lock;
    ft_manifest *m;
    ft_manifest_file index;
} sweep_state;

/* The folder dir made if it is absent (*made then). */
static int make_folder(const char *dir, bool *made)
{
    struct stat st;
    *made = lstat(dir, &st) != 0 && errno == ENOENT;
    return *made ? cli_mkdirs(dir) : 0;
}

/* The sweep, its base scene, its runs checked and its inputs none of the
 * files it writes; its folder locked, made from the same sweep and scene
 * if it was made before, and its index.  Nothing is created before every
 * check has passed but the folder (if absent) and its lock, which a
 * refusal removes. */
static int prepare(const sweep_args *sa, sweep_state *ss)
{
    ft_scene_init(&ss->base);
    ss->lock.fd = -1;
    int st = sweepdir_load(sa->file, &ss->sw);
    if (st != 0)
        return st;
    st = sweepdir_load_base(ss->sw, sa->file, &ss->base, &ss->origin);
    ss->dir = ss->dir_buf;
    if (st == 0)
        st = sweepdir_out_folder(sa->out ? sa->out : ft_sweep_out_dir(ss->sw), ss->dir_buf,
                                 sizeof ss->dir_buf);
    if (st == 0)
        st = sweepdir_check_runs(ss->sw, sa->file, &ss->base, &ss->origin, ss->dir, &ss->texts[2],
                                 NULL);
    if (st == 0)
        st = sweepdir_check_runs_folder(ss->dir);
    if (st == 0) /* never a user's folder (its index.csv was replaced) */
        st = sweepdir_check_ours(ss->sw, ss->dir);
    if (st == 0)
        st = sweepdir_canon(ss->sw, &ss->base, &ss->texts[0], &ss->texts[1]);
    bool made = false;
    if (st == 0 && !sa->status_only)
        st = make_folder(ss->dir, &made);
    char path[PATH_MAX + 8];
    snprintf(path, sizeof path, "%s/lock", ss->dir);
    if (st == 0 && !sa->status_only)
        st = sweepdir_lock_take(&ss->lock, path, ss->dir, true, sa->wait,
                                "wait for it with --wait");
    if (st == 0)
        st = sweepdir_read_manifest(ss->dir, &ss->m);
    if (st == 0 && ss->m != NULL)
        st = sweepdir_check_origin(ss->dir, ss->m, ss->texts[0], ss->texts[1], ss->texts[2],
                                   ": restore it, or give another --out");
    if (st == 0 && ss->m != NULL)
        st = sweepdir_check_listed(ss->dir, ss->m, ss->sw);
    snprintf(path, sizeof path, "%s/runs", ss->dir);
    if (st == 0 && !sa->status_only)
        st = cli_mkdirs(path);
    if (st == 0 && !sa->status_only)
        st = sweepdir_write_index(ss->sw, ss->dir, &ss->index);
    if (st != 0 && made) { /* a refusal leaves no folder it made */
        sweepdir_lock_release(&ss->lock);
        (void)rmdir(ss->dir);
    }
    return st;
}

/* The manifest rewritten: its head and the finished runs, in run order. */
static int write_manifest(const sweep_state *ss, const tally *t)
{
    return sweepdir_write_manifest(ss->sw, ss->dir, (const char *const *)ss->texts, ss->index,
                                   t->entry, t->ok);
}

/* --slurm: the sweep and its runs checked as a sweep checks them, then the
 * scripts written; nothing else is created. */
static int slurm_scripts(const sweep_args *sa)
{
    ft_sweep *sw = NULL;
    ft_scene base;
    ft_scene_init(&base);
    cli_scene_origin origin;
    char out[PATH_MAX], *maps = NULL;
    int st = sweepdir_load(sa->file, &sw);
    if (st == 0)
        st = sweepdir_load_base(sw, sa->file, &base, &origin);
    if (st == 0)
        st = sweepdir_out_folder(sa->out ? sa->out : ft_sweep_out_dir(sw), out, sizeof out);
    if (st == 0)
        st = sweepdir_check_runs(sw, sa->file, &base, &origin, out, &maps, NULL);
    if (st == 0)
        st = sweep_slurm_write(sa->file, out, ft_sweep_runs(sw), sa->slurm_tasks, sa->n_sbatch,
                               sa->sbatch);
    free(maps);
    ft_scene_clear(&base);
    ft_sweep_free(sw);
    return st;
}

int cmd_sweep(int argc, char **argv)
{
    /* SIGUSR1 (SLURM's warning) never ends a sweep: outside the pool of
     * runs there is nothing to checkpoint */
    cli_install_handler(SIGUSR1, on_save, NULL);
    sweep_args sa;
    int st = parse_args(argc, argv, &sa);
    if (st != 0)
        return st;
    if (sa.slurm_tasks > 0)
        return slurm_scripts(&sa);
    sweep_state ss;
    memset(&ss, 0, sizeof ss);
    tally t;
    memset(&t, 0, sizeof t);
    st = prepare(&sa, &ss);
    ft_sweep *sw = ss.sw;
    const char *dir = ss.dir;
    t.dir = dir;
    t.m = ss.m;
    if (st == 0)
        st = count_runs(sw, dir, &sa, &t);
    /* the manifest holds the finished runs only, before any run starts */
    if (st == 0 && !sa.status_only)
        st = write_manifest(&ss, &t);
    if (st == 0 && sa.status_only) {
        st = print_status(sw, &sa, &t);
    } else if (st == 0) {
        run_base base = {&ss.base, &ss.origin, sa.file};
        /* a stop signal, until the manifest and the last message are
         * written (a closed stderr's SIGPIPE too): the runs stopped, their
         * checkpoints written, the manifest in run order, then exit 1 */
        cli_stop_catch();
        size_t failed = run_pool(sw, &base, dir, sa.jobs, &t);
        int written = write_manifest(&ss, &t); /* in run order, whatever the runs' */
        if (t.manifest_status != 0 || written != 0) {
            st = t.manifest_status != 0 ? t.manifest_status : written;
        } else if (cli_stopped()) {
            cli_say("sweep: stopped by signal %d; run the same command again to finish",
                    cli_stopped());
            st = EXIT_RUNTIME;
        } else if (failed > 0 || t.shard_done < t.shard_total) {
            st = EXIT_RUNTIME;
        }
        (void)cli_stop_release();
    }
    free(t.todo);
    free(t.entry);
    free(t.ok);
    ft_manifest_free(ss.m);
    for (int k = 0; k < 3; k++)
        free(ss.texts[k]);
    sweepdir_lock_release(&ss.lock);
    ft_scene_clear(&ss.base);
    ft_sweep_free(sw);
    return st;
}
