/* sweep_slurm.c - frictris sweep SWEEP --slurm N [SBATCH-OPTION...]
 * (spec/FORMATS.md section 8, "SLURM"): the scripts that run a sweep as a
 * SLURM job array of N tasks, one shard each, checkpointed and requeueable,
 * and a merge job that waits for them all (afterok).
 *
 * The scripts name absolute paths (the jobs start wherever SLURM puts them)
 * and are written into OUT.slurm/, each through a temporary; nothing is
 * submitted: submit.sh does that, so that a user reads what will run. */
#include "spawn.h"
#include "sweepdir.h"

#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* An sbatch option as given: it must start with '-' and be one line of
 * printable ASCII (it becomes an #SBATCH line, which a newline would
 * end). */
/* The options the scripts set themselves, which an option given may not
 * override: long ones also as the abbreviations sbatch takes (--out=X is
 * --output), short ones with or without their value. */
static const char *const reserved_long[] = {"array",      "output",   "open-mode",
                                            "signal",     "requeue",  "no-requeue",
                                            "dependency", "parsable", "wrap"};
static const char reserved_short[] = "aod";

static bool reserved(const char *opt)
{
    if (opt[1] != '-')
        return opt[1] != '\0' && strchr(reserved_short, opt[1]) != NULL;
    const char *name = opt + 2;
    size_t n = strcspn(name, "=");
    for (size_t k = 0; k < sizeof reserved_long / sizeof reserved_long[0]; k++)
        if (n > 0 && strncmp(reserved_long[k], name, n) == 0)
            return true;
    return false;
}

static int check_option(const char *opt)
{
    if (opt[0] == '-' && reserved(opt))
        return cli_usage_error("--slurm: the sbatch option '%s' is one the scripts set "
                               "themselves (--array, --output, --open-mode, --signal, --requeue, "
                               "--dependency, --parsable)",
                               opt);
    if (opt[0] != '-')
        return cli_usage_error("--slurm: '%s' is not an sbatch option (they start with '-', "
                               "e.g. --partition=short)",
                               opt);
    for (const char *p = opt; *p; p++)
        if ((unsigned char)*p < 0x20 || (unsigned char)*p > 0x7e)
            return cli_usage_error("--slurm: the sbatch option '%s' holds a character that is "
                                   "not printable ASCII",
                                   opt);
    return 0;
}

/* path made absolute, against the working folder (the jobs start
 * wherever SLURM puts them). */
static int absolute(const char *path, char *out, size_t size)
{
    char cwd[PATH_MAX];
    if (path[0] == '/') {
        snprintf(out, size, "%s", path);
    } else if (getcwd(cwd, sizeof cwd) != NULL) {
        snprintf(out, size, "%s/%s", cwd, path);
    } else {
        cli_say("error: cannot find the working folder: %s", strerror(errno));
        return EXIT_RUNTIME;
    }
    return 0;
}

/* path made absolute and single-quoted for the shell. */
static int quoted_abs(const char *path, char *out, size_t size)
{
    char abs[PATH_MAX * 2 + 2];
    int st = absolute(path, abs, sizeof abs);
    if (st == 0 && cli_shell_quote(abs, out, size) != 0) {
        cli_say("%s: error: the path is too long for the scripts", path);
        st = EXIT_INPUT;
    }
    return st;
}

/* What the scripts hold: the program, the sweep file, the folders. */
typedef struct slurm_paths {
    char exe[PATH_MAX * 2 + 8], sweep[PATH_MAX * 2 + 8], out[PATH_MAX * 2 + 8];
    char shards[PATH_MAX * 2 + 16], dir[PATH_MAX * 2 + 32];
} slurm_paths;

static void sbatch_lines(FILE *f, int n_opts, char *const *opts)
{
    for (int k = 0; k < n_opts; k++)
        fprintf(f, "#SBATCH %s\n", opts[k]);
}

/* The array job: task k runs shard k+1 of N into OUT.shards/k+1, passing on
 * the scheduler's warning (USR1: a checkpoint of every run) and the stop
 * (TERM: checkpoints, then the end; a requeued task resumes from them). */
static void write_array(FILE *f, const slurm_paths *sp, long tasks, int n_opts, char *const *opts)
{
    fprintf(f,
            "#!/bin/bash\n"
            "# frictris sweep --slurm: one shard of the sweep a task (FORMATS.md section 8)\n"
            "#SBATCH --job-name=frictris-sweep\n#SBATCH --array=0-%ld\n#SBATCH --requeue\n"
            "#SBATCH --signal=B:USR1@60\n#SBATCH --open-mode=append\n"
            "#SBATCH --output=%s/shard-%%a.log\n",
            tasks - 1, sp->dir);
    sbatch_lines(f, n_opts, opts);
    fprintf(f,
            "set -u\nF=${FRICTRIS:-%s}\n"
            "# shard i of the %ld the merge expects (not $SLURM_ARRAY_TASK_COUNT: a task\n"
            "# resubmitted alone, sbatch --array=K, is still shard K+1 of %ld)\n"
            "i=$((SLURM_ARRAY_TASK_ID + 1))\nn=%ld\n"
            "echo \"frictris: shard $i/$n, job ${SLURM_JOB_ID:-?}, restart "
            "${SLURM_RESTART_COUNT:-0}, on $(hostname)\"\n"
            "\"$F\" sweep %s --shard \"$i/$n\" --out %s/\"$i\" -j \"${SLURM_CPUS_PER_TASK:-1}\" &\n"
            "pid=$!\n"
            "# the warning before the time limit: every run writes a checkpoint and goes on;\n"
            "# a stop (scancel, requeue, the limit): checkpoints, then the end\n"
            "trap 'kill -USR1 $pid 2>/dev/null' USR1\n"
            "trap 'kill -TERM $pid 2>/dev/null' TERM INT\n"
            "# a trap interrupts wait: wait again while the sweep runs\n"
            "while kill -0 $pid 2>/dev/null; do wait $pid; done\n"
            "# the task succeeded when every run of its shard is finished, whatever\n"
            "# interrupted the wait\n"
            "\"$F\" sweep %s --shard \"$i/$n\" --out %s/\"$i\" --status\n",
            sp->exe, tasks, tasks, tasks, sp->sweep, sp->shards, sp->sweep, sp->shards);
}

/* The merge: after every task succeeded, the shards into OUT, and OUT's
 * manifest checked (every run finished). */
static void write_merge(FILE *f, const slurm_paths *sp, long tasks, int n_opts, char *const *opts)
{
    fprintf(f,
            "#!/bin/bash\n"
            "# frictris sweep --slurm: the merge, once every shard's task has ended with 0\n"
            "#SBATCH --job-name=frictris-merge\n#SBATCH --output=%s/merge.log\n",
            sp->dir);
    sbatch_lines(f, n_opts, opts);
    fprintf(f, "set -eu\nF=${FRICTRIS:-%s}\n\"$F\" merge %s %s", sp->exe, sp->sweep, sp->out);
    for (long k = 1; k <= tasks; k++)
        fprintf(f, " %s/%ld", sp->shards, k);
    fprintf(f,
            "\n# the merged folder's manifest lists every run finished (exit 0), else exit 1\n"
            "\"$F\" sweep %s --out %s --status\n",
            sp->sweep, sp->out);
}

static void write_submit(FILE *f, const slurm_paths *sp, long tasks, int n_opts, char *const *opts)
{
    (void)n_opts; /* sbatch's options are the jobs' #SBATCH lines */
    (void)opts;
    char dir[PATH_MAX * 2 + 8];
    (void)cli_shell_quote(sp->dir, dir, sizeof dir);
    fprintf(f,
            "#!/bin/sh\n"
            "# frictris sweep --slurm: submits the array of %ld task%s, then the merge that\n"
            "# waits for all of them (afterok); prints the two job ids\n"
            "set -eu\n"
            "array=$(sbatch --parsable %s/array.sbatch)\narray=${array%%%%;*}\n"
            "merge=$(sbatch --parsable --dependency=afterok:\"$array\" --kill-on-invalid-dep=yes "
            "%s/merge.sbatch)\nmerge=${merge%%%%;*}\n"
            "echo \"frictris: submitted the array $array (%ld task%s) and the merge $merge\"\n",
            tasks, tasks == 1 ? "" : "s", dir, dir, tasks, tasks == 1 ? "" : "s");
}

typedef void (*script_writer)(FILE *f, const slurm_paths *sp, long tasks, int n_opts,
                              char *const *opts);

/* Whether the file name in dir, if there, is one a sweep --slurm wrote
 * (its second line starts "# frictris sweep --slurm:"), so that a user's
 * file of that name is never replaced (FORMATS.md section 8, "SLURM").
 * 0, or EXIT_INPUT after the message. */
static int script_is_ours(const char *dir, const char *name)
{
    char path[PATH_MAX + 64], head[128];
    if (snprintf(path, sizeof path, "%s/%s", dir, name) >= (int)sizeof path)
        return 0; /* too long: cli_output_open_in says so */
    struct stat st;
    if (lstat(path, &st) != 0)
        return 0; /* absent: written anew */
    static const char mark[] = "\n# frictris sweep --slurm:";
    int fd = S_ISREG(st.st_mode) ? cli_open_regular(path, O_NOFOLLOW, NULL, NULL, 0) : -1;
    ssize_t n = fd >= 0 ? read(fd, head, sizeof head - 1) : -1;
    if (fd >= 0)
        close(fd);
    head[n > 0 ? n : 0] = '\0';
    char *nl = strchr(head, '\n');
    if (nl != NULL && strncmp(nl, mark, sizeof mark - 1) == 0)
        return 0;
    cli_say("%s: error: not a script of frictris sweep --slurm: it is not replaced; move it, or "
            "give another --out",
            path);
    return EXIT_INPUT;
}

static int write_script(const slurm_paths *sp, const char *name, script_writer w, long tasks,
                        int n_opts, char *const *opts)
{
    cli_output o;
    int st = cli_output_open_in(&o, sp->dir, name, "--slurm");
    if (st != 0)
        return st;
    w(o.f, sp, tasks, n_opts, opts);
    (void)fchmod(fileno(o.f), 0755);
    return cli_output_close(&o, true);
}

int sweep_slurm_write(const char *file, const char *out, size_t runs, long tasks, int n_opts,
                      char *const *opts)
{
    if (tasks < 1 || (size_t)tasks > runs)
        return cli_usage_error("--slurm %ld: expected a number of tasks in [1, %zu] (the sweep's "
                               "runs)",
                               tasks, runs);
    for (int k = 0; k < n_opts; k++)
        if (check_option(opts[k]) != 0)
            return EXIT_INPUT;
    slurm_paths sp;
    char exe[PATH_MAX], shards[PATH_MAX + 16], dir[PATH_MAX + 16];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) {
        cli_say("error: cannot find this program (/proc/self/exe): %s", strerror(errno));
        return EXIT_RUNTIME;
    }
    exe[n] = '\0';
    snprintf(shards, sizeof shards, "%s.shards", out);
    snprintf(dir, sizeof dir, "%s.slurm", out);
    int st = quoted_abs(exe, sp.exe, sizeof sp.exe);
    if (st == 0)
        st = quoted_abs(file, sp.sweep, sizeof sp.sweep);
    if (st == 0)
        st = quoted_abs(out, sp.out, sizeof sp.out);
    if (st == 0)
        st = quoted_abs(shards, sp.shards, sizeof sp.shards);
    if (st == 0)
        st = absolute(dir, sp.dir, sizeof sp.dir);
    /* #SBATCH --output= is not a shell word, and sbatch expands % and \ */
    if (st == 0 && strpbrk(sp.dir, "'\" \t%\\") != NULL)
        st = cli_usage_error("--slurm: the folder %s holds a quote, a space, %% or \\, which "
                             "sbatch's --output cannot carry",
                             sp.dir);
    static const char *const scripts[] = {"array.sbatch", "merge.sbatch", "submit.sh"};
    for (size_t k = 0; k < 3 && st == 0; k++)
        st = script_is_ours(dir, scripts[k]); /* named as the user gave it */
    if (st == 0)
        st = cli_mkdirs(sp.dir);
    if (st == 0)
        st = write_script(&sp, "array.sbatch", write_array, tasks, n_opts, opts);
    if (st == 0)
        st = write_script(&sp, "merge.sbatch", write_merge, tasks, n_opts, opts);
    if (st == 0)
        st = write_script(&sp, "submit.sh", write_submit, tasks, n_opts, opts);
    if (st == 0)
        printf("frictris: wrote %s/array.sbatch (%ld task%s), %s/merge.sbatch and %s/submit.sh: "
               "submit them with sh %s/submit.sh\n",
               dir, tasks, tasks == 1 ? "" : "s", dir, dir, dir);
    return st;
}
