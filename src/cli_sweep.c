/* cli_sweep.c - frictris sweep and frictris merge (spec/FORMATS.md section 8).
 *
 * A sweep's runs are independent processes (fork), at most -j at a time.  A
 * run is finished exactly when its trace file exists: each run writes its
 * outputs through temporaries and renames the trace last, so an interrupted
 * sweep leaves only finished runs and temporaries, which the next attempt
 * removes before redoing those runs.  Shards take every N-th run; merge
 * checks that shards cover the sweep exactly once. */
#include "cli_sweep.h"

#include "cli_util.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

static int make_dirs(const char *path)
{
    char buf[PATH_MAX];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return mkdir(buf, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

static int load_sweep(const char *path, ft_sweep **sw)
{
    char *text = NULL;
    size_t len = 0;
    int status = cli_read_file(path, FT_SCENE_MAX_BYTES, NULL, &text, &len);
    if (status != 0)
        return status;
    char dir[PATH_MAX];
    cli_dirname(path, dir, sizeof dir);
    ft_diag diag;
    ft_error err = ft_sweep_parse(text, len, path, dir, sw, &diag);
    free(text);
    return err == FT_OK ? 0 : cli_report(&diag);
}

/* The path of run i's trace (ext "csv") or map ("map") under dir. */
static void run_path(const ft_sweep *sw, const char *dir, size_t i, const char *ext, char *buf,
                     size_t size)
{
    char name[1024];
    ft_sweep_name(sw, i, name, sizeof name);
    snprintf(buf, size, "%s/runs/%s.%s", dir, name, ext);
}

static bool exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* Writes DIR/index.csv: run, the sweep's columns, trace[, map]. */
static int write_index(const ft_sweep *sw, const char *dir)
{
    char path[PATH_MAX];
    snprintf(path, sizeof path, "%s/index.csv", dir);
    cli_output o;
    int status = cli_output_open(&o, path, "the index");
    if (status != 0)
        return status;
    fputs("run", o.f);
    for (size_t k = 0; k < ft_sweep_columns(sw); k++)
        fprintf(o.f, ",%s", ft_sweep_column(sw, k));
    fprintf(o.f, ",trace%s\n", ft_sweep_maps(sw) ? ",map" : "");
    for (size_t i = 0; i < ft_sweep_runs(sw); i++) {
        char name[1024], v[PATH_MAX];
        ft_sweep_name(sw, i, name, sizeof name);
        fprintf(o.f, "%zu", i);
        for (size_t k = 0; k < ft_sweep_columns(sw); k++) {
            ft_sweep_value(sw, i, k, v, sizeof v);
            fputc(',', o.f);
            cli_csv_field(o.f, v);
        }
        fprintf(o.f, ",runs/%s.csv", name);
        if (ft_sweep_maps(sw))
            fprintf(o.f, ",runs/%s.map", name);
        fputc('\n', o.f);
    }
    return cli_output_close(&o, true);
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

/* The child: one run.  The map is renamed into place before the trace, so
 * that the trace's presence means the run is complete. */
static int run_one(const ft_sweep *sw, const ft_scene *base, const char *dir, size_t i)
{
    ft_scene scene;
    ft_diag diag;
    if (ft_sweep_scene(sw, i, base, &scene, &diag) != FT_OK)
        return cli_report(&diag);
    char trace[PATH_MAX + 1100], map[PATH_MAX + 1100];
    run_path(sw, dir, i, "csv", trace, sizeof trace);
    run_path(sw, dir, i, "map", map, sizeof map);
    cli_scene_origin origin;
    memset(&origin, 0, sizeof origin);
    /* cli_run renames the trace into place last */
    return cli_run(&scene, &origin, trace, ft_sweep_maps(sw) ? map : NULL, NULL, NULL, false);
}

static volatile sig_atomic_t stop_signal = 0;
static void on_stop(int sig) { stop_signal = sig; }

static void progress(size_t done, size_t total, size_t shard_done, size_t shard_total,
                     double start, bool final)
{
    static double last = 0;
    double now = cli_now();
    if (!final && now - last < 5.0)
        return;
    last = now;
    double el = now - start;
    double left = shard_done > 0 ? el * (double)(shard_total - shard_done) / (double)shard_done : 0;
    fprintf(stderr, "frictris: sweep: %zu/%zu runs done (this shard %zu/%zu), %.0f s elapsed",
            done, total, shard_done, shard_total, el);
    if (!final && shard_done > 0)
        fprintf(stderr, ", about %.0f s left", left);
    fputc('\n', stderr);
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

int ft_cli_sweep(int argc, char **argv)
{
    const char *file = NULL, *out = NULL, *shard = NULL;
    long jobs = sysconf(_SC_NPROCESSORS_ONLN);
    bool status_only = false;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-j") == 0 || strcmp(a, "--jobs") == 0) {
            if (i + 1 >= argc)
                return cli_usage_error("%s needs a number of processes", a);
            char *end;
            jobs = strtol(argv[++i], &end, 10);
            if (*end != '\0' || jobs < 1 || jobs > 1024)
                return cli_usage_error("-j %s: expected a number of processes in [1, 1024]", argv[i]);
        } else if (strncmp(a, "-j", 2) == 0 && a[2] != '\0') {
            char *end;
            jobs = strtol(a + 2, &end, 10);
            if (*end != '\0' || jobs < 1 || jobs > 1024)
                return cli_usage_error("%s: expected a number of processes in [1, 1024]", a);
        } else if (strcmp(a, "--shard") == 0 || strcmp(a, "--out") == 0) {
            if (i + 1 >= argc)
                return cli_usage_error("option '%s' needs a value", a);
            if (a[2] == 's')
                shard = argv[++i];
            else
                out = argv[++i];
        } else if (strcmp(a, "--status") == 0) {
            status_only = true;
        } else if (a[0] == '-') {
            return cli_usage_error("unknown option '%s' for sweep (it takes -j N, --shard I/N, "
                                   "--out DIR, --status)", a);
        } else if (file == NULL) {
            file = a;
        } else {
            return cli_usage_error("unexpected argument '%s': sweep takes one sweep file", a);
        }
    }
    if (file == NULL)
        return cli_usage_error("sweep needs a sweep file");
    size_t shard_i = 0, shard_n = 1;
    if (shard != NULL && parse_shard(shard, &shard_i, &shard_n) != 0)
        return cli_usage_error("--shard %s: expected I/N with 1 <= I <= N", shard);
    if (jobs < 1)
        jobs = 1;

    ft_sweep *sw = NULL;
    int st = load_sweep(file, &sw);
    if (st != 0)
        return st;
    ft_scene base;
    cli_scene_origin origin;
    st = cli_load_scene(ft_sweep_base_scene(sw)[0] ? ft_sweep_base_scene(sw) : NULL, &base, &origin);
    const char *dir = out ? out : ft_sweep_out_dir(sw);
    /* every run's scene is checked before anything runs */
    for (size_t i = 0; st == 0 && i < ft_sweep_runs(sw); i++) {
        ft_scene sc;
        ft_diag diag;
        if (ft_sweep_scene(sw, i, &base, &sc, &diag) != FT_OK)
            st = cli_report(&diag);
    }
    char runs_dir[PATH_MAX + 8];
    snprintf(runs_dir, sizeof runs_dir, "%s/runs", dir);
    if (st == 0 && !status_only && make_dirs(runs_dir) != 0) {
        cli_say("%s: error: cannot create the folder: %s", runs_dir, strerror(errno));
        st = EXIT_INPUT;
    }
    if (st == 0 && !status_only)
        st = write_index(sw, dir);
    if (st != 0) {
        ft_sweep_free(sw);
        return st;
    }

    size_t total = ft_sweep_runs(sw), done = 0, shard_total = 0, shard_done = 0;
    size_t *todo = malloc((total ? total : 1) * sizeof *todo), n_todo = 0;
    if (todo == NULL) {
        ft_sweep_free(sw);
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    for (size_t i = 0; i < total; i++) {
        char trace[PATH_MAX + 1100];
        run_path(sw, dir, i, "csv", trace, sizeof trace);
        bool finished = exists(trace);
        done += finished;
        if (i % shard_n != shard_i)
            continue;
        shard_total++;
        shard_done += finished;
        if (!finished)
            todo[n_todo++] = i;
    }
    if (status_only) {
        printf("%zu/%zu runs done; this shard (%zu/%zu): %zu/%zu\n", done, total, shard_i + 1,
               shard_n, shard_done, shard_total);
        for (size_t k = 0; k < n_todo && k < 10; k++) {
            char name[1024];
            ft_sweep_name(sw, todo[k], name, sizeof name);
            printf("missing: %s\n", name);
        }
        if (n_todo > 10)
            printf("missing: ... and %zu more\n", n_todo - 10);
        free(todo);
        ft_sweep_free(sw);
        return n_todo == 0 ? 0 : EXIT_RUNTIME;
    }

    /* The pool.  A stop signal ends the children (whose own handlers remove
     * their temporaries) and then the sweep. */
    struct sigaction sa, old_int, old_term;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
    pid_t *child = calloc((size_t)jobs, sizeof *child);
    size_t *child_run = calloc((size_t)jobs, sizeof *child_run);
    size_t next = 0, running = 0, failed = 0;
    double start = cli_now();
    while ((next < n_todo || running > 0) && child != NULL && child_run != NULL) {
        while (!stop_signal && next < n_todo && running < (size_t)jobs) {
            size_t i = todo[next++];
            remove_stale(sw, dir, i);
            fflush(NULL);
            pid_t pid = fork();
            if (pid == 0) {
                sigaction(SIGINT, &old_int, NULL);
                sigaction(SIGTERM, &old_term, NULL);
                cli_install_signal_cleanup();
                /* exit, not _exit: stdio was flushed before the fork, and gcov
                 * (make coverage) writes its counts at exit */
                exit(run_one(sw, &base, dir, i));
            }
            if (pid < 0) {
                cli_say("error: cannot start a process: %s", strerror(errno));
                failed++;
                continue;
            }
            for (long s = 0; s < jobs; s++)
                if (child[s] == 0) {
                    child[s] = pid;
                    child_run[s] = i;
                    break;
                }
            running++;
        }
        if (stop_signal) {
            for (long s = 0; s < jobs; s++)
                if (child[s] > 0)
                    kill(child[s], SIGTERM);
        }
        if (running == 0)
            break;
        int ws = 0;
        pid_t pid = waitpid(-1, &ws, 0);
        if (pid < 0) {
            if (errno == EINTR)
                continue;
            break;
        }
        for (long s = 0; s < jobs; s++)
            if (child[s] == pid) {
                child[s] = 0;
                running--;
                if (WIFEXITED(ws) && WEXITSTATUS(ws) == 0) {
                    done++;
                    shard_done++;
                } else if (!stop_signal) {
                    char name[1024];
                    ft_sweep_name(sw, child_run[s], name, sizeof name);
                    cli_say("sweep: run %s failed (%s %d)", name,
                            WIFEXITED(ws) ? "exit status" : "signal",
                            WIFEXITED(ws) ? WEXITSTATUS(ws) : WTERMSIG(ws));
                    failed++;
                }
                progress(done, total, shard_done, shard_total, start, false);
            }
    }
    free(child);
    free(child_run);
    free(todo);
    sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    progress(done, total, shard_done, shard_total, start, true);
    ft_sweep_free(sw);
    if (stop_signal) {
        cli_say("sweep: stopped by signal %d; run the same command again to finish", (int)stop_signal);
        return EXIT_RUNTIME;
    }
    return failed > 0 || shard_done < shard_total ? EXIT_RUNTIME : 0;
}

/* Copies a file through a temporary (cli_output). */
static int copy_file(const char *from, const char *to)
{
    char *text = NULL;
    size_t len = 0;
    int st = cli_read_file(from, (size_t)1 << 30, NULL, &text, &len);
    if (st != 0)
        return st;
    cli_output o;
    st = cli_output_open(&o, to, "merge");
    if (st == 0) {
        fwrite(text, 1, len, o.f);
        st = cli_output_close(&o, true);
    }
    free(text);
    return st;
}

int ft_cli_merge(int argc, char **argv)
{
    if (argc < 5)
        return cli_usage_error("usage: frictris merge SWEEP OUT DIR...");
    ft_sweep *sw = NULL;
    int st = load_sweep(argv[2], &sw);
    if (st != 0)
        return st;
    const char *out = argv[3];
    size_t n_dirs = (size_t)(argc - 4);
    size_t total = ft_sweep_runs(sw), missing = 0, twice = 0;
    int *where = malloc((total ? total : 1) * sizeof *where);
    if (where == NULL) {
        ft_sweep_free(sw);
        return EXIT_RUNTIME;
    }
    for (size_t i = 0; i < total; i++) {
        where[i] = -1;
        char name[1024];
        ft_sweep_name(sw, i, name, sizeof name);
        for (size_t d = 0; d < n_dirs; d++) {
            char trace[PATH_MAX + 1100];
            run_path(sw, argv[4 + d], i, "csv", trace, sizeof trace);
            if (!exists(trace))
                continue;
            if (where[i] >= 0) {
                if (twice++ < 10)
                    cli_say("merge: run %s is in both %s and %s", name, argv[4 + where[i]], argv[4 + d]);
                continue;
            }
            where[i] = (int)d;
        }
        if (where[i] < 0 && missing++ < 10)
            cli_say("merge: run %s is in none of the folders", name);
    }
    if (missing > 0 || twice > 0) {
        cli_say("merge: %zu of %zu runs missing, %zu present more than once: nothing merged",
                missing, total, twice);
        free(where);
        ft_sweep_free(sw);
        return EXIT_RUNTIME;
    }
    char runs_dir[PATH_MAX + 8];
    snprintf(runs_dir, sizeof runs_dir, "%s/runs", out);
    if (make_dirs(runs_dir) != 0) {
        cli_say("%s: error: cannot create the folder: %s", runs_dir, strerror(errno));
        free(where);
        ft_sweep_free(sw);
        return EXIT_INPUT;
    }
    for (size_t i = 0; i < total && st == 0; i++) {
        const char *exts[2] = {"map", "csv"}; /* the trace last, as a run does */
        for (int e = ft_sweep_maps(sw) ? 0 : 1; e < 2 && st == 0; e++) {
            char from[PATH_MAX + 1100], to[PATH_MAX + 1100];
            run_path(sw, argv[4 + where[i]], i, exts[e], from, sizeof from);
            run_path(sw, out, i, exts[e], to, sizeof to);
            if (strcmp(from, to) != 0)
                st = copy_file(from, to);
        }
    }
    if (st == 0)
        st = write_index(sw, out);
    if (st == 0)
        printf("merged %zu runs from %zu folders into %s\n", total, n_dirs, out);
    free(where);
    ft_sweep_free(sw);
    return st;
}
