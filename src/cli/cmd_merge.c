/* cmd_merge.c - frictris merge SWEEP OUT DIR...: checks that the folders of
 * a sweep's shards hold every run exactly once, and copies them into OUT
 * with an index (spec/FORMATS.md section 8). */
#include "cmd.h"
#include "sweepdir.h"

#include <stdlib.h>
#include <string.h>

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

/* where[i]: the folder (of dirs[0 .. n)) that holds run i.  Returns the
 * runs missing plus those present more than once (a message for the first
 * ten of each). */
static size_t locate(const ft_sweep *sw, char **dirs, size_t n, int *where)
{
    size_t missing = 0, twice = 0, total = ft_sweep_runs(sw);
    for (size_t i = 0; i < total; i++) {
        where[i] = -1;
        char name[1024];
        ft_sweep_name(sw, i, name, sizeof name);
        for (size_t d = 0; d < n; d++) {
            char trace[PATH_MAX + 1100];
            sweepdir_run_path(sw, dirs[d], i, "csv", trace, sizeof trace);
            if (!sweepdir_exists(trace))
                continue;
            if (where[i] >= 0) {
                if (twice++ < 10)
                    cli_say("merge: run %s is in both %s and %s", name, dirs[where[i]], dirs[d]);
                continue;
            }
            where[i] = (int)d;
        }
        if (where[i] < 0 && missing++ < 10)
            cli_say("merge: run %s is in none of the folders", name);
    }
    if (missing > 0 || twice > 0)
        cli_say("merge: %zu of %zu runs missing, %zu present more than once: nothing merged",
                missing, total, twice);
    return missing + twice;
}

/* Copies every run (its map, then its trace, as a run writes them). */
static int copy_runs(const ft_sweep *sw, char **dirs, const int *where, const char *out)
{
    int st = 0;
    for (size_t i = 0; i < ft_sweep_runs(sw) && st == 0; i++) {
        static const char *const exts[2] = {"map", "csv"};
        for (int e = ft_sweep_maps(sw) ? 0 : 1; e < 2 && st == 0; e++) {
            char from[PATH_MAX + 1100], to[PATH_MAX + 1100];
            sweepdir_run_path(sw, dirs[where[i]], i, exts[e], from, sizeof from);
            sweepdir_run_path(sw, out, i, exts[e], to, sizeof to);
            if (strcmp(from, to) != 0)
                st = copy_file(from, to);
        }
    }
    return st;
}

int cmd_merge(int argc, char **argv)
{
    if (argc < 5)
        return cli_usage_error("usage: frictris merge SWEEP OUT DIR...");
    ft_sweep *sw = NULL;
    int st = sweepdir_load(argv[2], &sw);
    if (st != 0)
        return st;
    const char *out = argv[3];
    size_t n_dirs = (size_t)(argc - 4), total = ft_sweep_runs(sw);
    int *where = malloc((total ? total : 1) * sizeof *where);
    if (where == NULL) {
        ft_sweep_free(sw);
        return EXIT_RUNTIME;
    }
    if (locate(sw, argv + 4, n_dirs, where) > 0)
        st = EXIT_RUNTIME;
    char runs_dir[PATH_MAX + 8];
    snprintf(runs_dir, sizeof runs_dir, "%s/runs", out);
    if (st == 0)
        st = cli_mkdirs(runs_dir);
    if (st == 0)
        st = copy_runs(sw, argv + 4, where, out);
    if (st == 0)
        st = sweepdir_write_index(sw, out);
    if (st == 0)
        printf("merged %zu runs from %zu folders into %s\n", total, n_dirs, out);
    free(where);
    ft_sweep_free(sw);
    return st;
}
