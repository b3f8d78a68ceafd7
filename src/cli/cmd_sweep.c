/* cmd_sweep.c - frictris sweep (spec/FORMATS.md section 8).
 *
 * A sweep's runs are independent processes (fork), at most -j at a time.  A
 * run is finished exactly when its trace file exists: each run writes its
 * outputs through temporaries and renames the trace last, so an interrupted
 * sweep leaves only finished runs and temporaries, which the next attempt
 * removes before redoing those runs.  Shards take every N-th run. */
#include "cmd.h"
#include "sweepdir.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

typedef struct sweep_args {
    const char *file, *out, *shard;
    long jobs;
    bool status_only;
    size_t shard_i, shard_n;
} sweep_args;

/* The number of -j N, --jobs N (spaced: "-j N" in messages) or -jN. */
static int parse_jobs(const char *v, bool spaced, long *jobs)
{
    char *end;
    *jobs = strtol(v, &end, 10);
    if (*end != '\0' || *jobs < 1 || *jobs > 1024)
        return cli_usage_error("-j%s%s: expected a number of processes in [1, 1024]",
                               spaced ? " " : "", v);
    return 0;
}

static int parse_shard(const char *s, size_t *index, size_t *count)
{
    char *end;
    unsigned long a = strtoul(s, &end, 10);
    if (end == s || *end != '/')
        return -1;
    const char *b = end + 1;
    unsigned long c = strtoul(b, &end, 10);
    if (end == b || *end != '\0' || c == 0 || a == 0 || a > c || c > 100000)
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
    for (int i = 2; i < argc && st == 0; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-j") == 0 || strcmp(a, "--jobs") == 0) {
            if (i + 1 >= argc)
                return cli_usage_error("%s needs a number of processes", a);
            st = parse_jobs(argv[++i], true, &sa->jobs);
        } else if (strncmp(a, "-j", 2) == 0 && a[2] != '\0') {
            st = parse_jobs(a + 2, false, &sa->jobs);
        } else if (strcmp(a, "--shard") == 0 || strcmp(a, "--out") == 0) {
            if (i + 1 >= argc)
                return cli_usage_error("option '%s' needs a value", a);
            *(a[2] == 's' ? &sa->shard : &sa->out) = argv[++i];
        } else if (strcmp(a, "--status") == 0) {
            sa->status_only = true;
        } else if (a[0] == '-') {
            return cli_usage_error(
                "unknown option '%s' for sweep (it takes -j N, --shard I/N, --out DIR, --status)",
                a);
        } else if (sa->file == NULL) {
            sa->file = a;
        } else {
            return cli_usage_error("unexpected argument '%s': sweep takes one sweep file", a);
        }
    }
    if (st != 0)
        return st;
    if (sa->file == NULL)
        return cli_usage_error("sweep needs a sweep file");
    sa->shard_i = 0;
    sa->shard_n = 1;
    if (sa->shard != NULL && parse_shard(sa->shard, &sa->shard_i, &sa->shard_n) != 0)
        return cli_usage_error("--shard %s: expected I/N with 1 <= I <= N", sa->shard);
    if (sa->jobs < 1)
        sa->jobs = 1;
    return 0;
}

/* Every run's scene is checked before anything runs. */
static int check_runs(const ft_sweep *sw, const ft_scene *base)
{
    ft_scene sc;
    ft_scene_init(&sc);
    int st = 0;
    for (size_t i = 0; st == 0 && i < ft_sweep_runs(sw); i++) {
        ft_diag diag;
        if (ft_sweep_scene(sw, i, base, &sc, &diag) != FT_OK)
            st = cli_report(&diag);
    }
    ft_scene_clear(&sc);
    return st;
}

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

/* The child: one run.  cli_run renames the trace into place last, so that
 * the trace's presence means the run is complete. */
static int run_one(const ft_sweep *sw, const ft_scene *base, const char *dir, size_t i)
{
    ft_scene scene;
    ft_scene_init(&scene);
    ft_diag diag;
    if (ft_sweep_scene(sw, i, base, &scene, &diag) != FT_OK)
        return cli_report(&diag);
    char trace[PATH_MAX + 1100], map[PATH_MAX + 1100];
    sweepdir_run_path(sw, dir, i, "csv", trace, sizeof trace);
    sweepdir_run_path(sw, dir, i, "map", map, sizeof map);
    cli_scene_origin origin;
    memset(&origin, 0, sizeof origin);
    cli_run_outputs out = {trace, ft_sweep_maps(sw) ? map : NULL, NULL, NULL};
    int st = cli_run(&scene, &origin, &out, false);
    ft_scene_clear(&scene);
    return st;
}

static volatile sig_atomic_t stop_signal = 0;
static void on_stop(int sig) { stop_signal = sig; }

/* The runs done, and this shard's. */
typedef struct tally {
    size_t done, total, shard_done, shard_total;
    size_t *todo, n_todo; /* the shard's unfinished runs */
    double start;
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

/* Which runs are finished (their trace exists), and the shard's to do. */
static int count_runs(const ft_sweep *sw, const char *dir, const sweep_args *sa, tally *t)
{
    memset(t, 0, sizeof *t);
    t->total = ft_sweep_runs(sw);
    t->todo = malloc((t->total ? t->total : 1) * sizeof *t->todo);
    if (t->todo == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    for (size_t i = 0; i < t->total; i++) {
        char trace[PATH_MAX + 1100];
        sweepdir_run_path(sw, dir, i, "csv", trace, sizeof trace);
        bool finished = sweepdir_exists(trace);
        t->done += finished;
        if (i % sa->shard_n != sa->shard_i)
            continue;
        t->shard_total++;
        t->shard_done += finished;
        if (!finished)
            t->todo[t->n_todo++] = i;
    }
    return 0;
}

/* --status: the counts and the first runs missing. */
static int print_status(const ft_sweep *sw, const sweep_args *sa, const tally *t)
{
    printf("%zu/%zu runs done; this shard (%zu/%zu): %zu/%zu\n", t->done, t->total, sa->shard_i + 1,
           sa->shard_n, t->shard_done, t->shard_total);
    for (size_t k = 0; k < t->n_todo && k < 10; k++) {
        char name[1024];
        ft_sweep_name(sw, t->todo[k], name, sizeof name);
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

/* Starts run i in a child. */
static void start_child(pool *pl, const ft_sweep *sw, const ft_scene *base, const char *dir,
                        size_t i, const struct sigaction *old_int, const struct sigaction *old_term)
{
    remove_stale(sw, dir, i);
    fflush(NULL);
    pid_t pid = fork();
    if (pid == 0) {
        sigaction(SIGINT, old_int, NULL);
        sigaction(SIGTERM, old_term, NULL);
        cli_install_signal_cleanup();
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
        if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0) {
            t->done++;
            t->shard_done++;
        } else if (!stop_signal) {
            char name[1024];
            ft_sweep_name(sw, pl->child_run[s], name, sizeof name);
            cli_say("sweep: run %s failed (%s %d)", name, WIFEXITED(ws) ? "exit status" : "signal",
                    WIFEXITED(ws) ? WEXITSTATUS(ws) : WTERMSIG(ws));
            pl->failed++;
        }
        progress(t, false);
    }
}

/* Runs the shard's unfinished runs, jobs at a time.  A stop signal ends the
 * children (whose own handlers remove their temporaries) and then the
 * sweep.  Returns the runs that failed. */
static size_t run_pool(const ft_sweep *sw, const ft_scene *base, const char *dir, long jobs,
                       tally *t)
{
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    pool pl = {calloc((size_t)jobs, sizeof(pid_t)), calloc((size_t)jobs, sizeof(size_t)), jobs, 0,
               0};
    size_t next = 0;
    t->start = cli_now();
    while ((next < t->n_todo || pl.running > 0) && pl.child != NULL && pl.child_run != NULL) {
        while (!stop_signal && next < t->n_todo && pl.running < (size_t)jobs)
            start_child(&pl, sw, base, dir, t->todo[next++], &old_int, &old_term);
        if (stop_signal)
            for (long s = 0; s < jobs; s++)
                if (pl.child[s] > 0)
                    kill(pl.child[s], SIGTERM);
        if (pl.running == 0)
            break;
        int ws = 0;
        pid_t pid = waitpid(-1, &ws, 0);
        if (pid < 0 && errno == EINTR)
            continue;
        if (pid < 0)
            break;
        child_done(&pl, sw, pid, ws, t);
    }
    free(pl.child);
    free(pl.child_run);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    progress(t, true);
    return pl.failed;
}

/* The sweep, its base scene, its runs checked, its folder and index. */
static int prepare(const sweep_args *sa, ft_sweep **sw, ft_scene *base, const char **dir)
{
    ft_scene_init(base);
    int st = sweepdir_load(sa->file, sw);
    if (st != 0)
        return st;
    cli_scene_origin origin;
    const char *scene_file = ft_sweep_base_scene(*sw);
    st = cli_load_scene(scene_file[0] ? scene_file : NULL, base, &origin);
    *dir = sa->out ? sa->out : ft_sweep_out_dir(*sw);
    if (st == 0)
        st = check_runs(*sw, base);
    char runs_dir[PATH_MAX + 8];
    snprintf(runs_dir, sizeof runs_dir, "%s/runs", *dir);
    if (st == 0 && !sa->status_only)
        st = cli_mkdirs(runs_dir);
    if (st == 0 && !sa->status_only)
        st = sweepdir_write_index(*sw, *dir);
    return st;
}

int cmd_sweep(int argc, char **argv)
{
    sweep_args sa;
    int st = parse_args(argc, argv, &sa);
    if (st != 0)
        return st;
    ft_sweep *sw = NULL;
    ft_scene base;
    const char *dir = NULL;
    tally t;
    memset(&t, 0, sizeof t);
    st = prepare(&sa, &sw, &base, &dir);
    if (st == 0)
        st = count_runs(sw, dir, &sa, &t);
    if (st == 0 && sa.status_only) {
        st = print_status(sw, &sa, &t);
    } else if (st == 0) {
        size_t failed = run_pool(sw, &base, dir, sa.jobs, &t);
        if (stop_signal) {
            cli_say("sweep: stopped by signal %d; run the same command again to finish",
                    (int)stop_signal);
            st = EXIT_RUNTIME;
        } else if (failed > 0 || t.shard_done < t.shard_total) {
            st = EXIT_RUNTIME;
        }
    }
    free(t.todo);
    ft_scene_clear(&base);
    ft_sweep_free(sw);
    return st;
}
