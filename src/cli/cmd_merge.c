/* cmd_merge.c - frictris merge SWEEP OUT DIR...: checks that the folders of
 * a sweep's shards were made from the sweep and its base scene and hold
 * every run exactly once, each run's files matching their manifest, and
 * copies them into OUT with an index and a manifest (spec/FORMATS.md
 * section 8).  OUT is built in a temporary folder beside it and renamed
 * into place when complete. */
#include "cmd.h"
#include "sweepdir.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* A shard folder: locked shared, its manifest. */
typedef struct shard {
    const char *dir;
    sweepdir_lock lock;
    ft_manifest *m;
} shard;

/* Copies a file, checking that its bytes are those the manifest records:
 * 0, EXIT_INPUT (changed), or EXIT_RUNTIME after the message. */
static int copy_file(const char *from, const char *to, const ft_manifest_file *want,
                     const char *name)
{
    char why[300];
    int fd = cli_open_regular(from, O_NOFOLLOW, NULL, why, sizeof why);
    FILE *in = fd >= 0 ? fdopen(fd, "rb") : NULL;
    if (in == NULL) {
        int saved = errno;
        if (fd >= 0)
            close(fd);
        cli_say("%s: error: %s", from, fd >= 0 ? strerror(saved) : why);
        return cli_errno_status(saved); /* EMFILE, ENOMEM: the machine's, 1 */
    }
    FILE *out = fopen(to, "wb");
    if (out == NULL) {
        cli_say("%s: error: cannot create: %s", to, strerror(errno));
        fclose(in);
        return EXIT_RUNTIME;
    }
    ft_manifest_file got = {0, FT_CHECKSUM_INIT};
    char buf[65536];
    int werr = 0, rerr = 0;
    size_t n;
    while (werr == 0 && (n = fread(buf, 1, sizeof buf, in)) > 0) {
        got.size += n;
        got.sum = ft_checksum(got.sum, buf, n);
        if (fwrite(buf, 1, n, out) != n)
            werr = errno ? errno : EIO;
    }
    if (ferror(in))
        rerr = errno ? errno : EIO;
    fclose(in);
    /* errno as the failing call left it, not reset before it */
    if (fflush(out) != 0 && werr == 0)
        werr = errno ? errno : EIO;
    if (fclose(out) != 0 && werr == 0)
        werr = errno ? errno : EIO;
    if (rerr != 0) {
        cli_say("%s: error: cannot read: %s", from, strerror(rerr));
        return EXIT_INPUT;
    }
    if (werr != 0) {
        cli_say("%s: error: write failed: %s", to, strerror(werr));
        return EXIT_RUNTIME;
    }
    if (got.size != want->size || got.sum != want->sum) {
        cli_say("merge: run %s: %s changed while it was copied: nothing merged", name, from);
        return EXIT_INPUT;
    }
    return 0;
}

/* Opens the shard folder: a folder, locked shared, with a manifest of this
 * sweep and base scene. */
static int open_shard(shard *sh, const ft_sweep *sw, const char *const *texts)
{
    int st = cli_path_check(sh->dir, "a shard folder DIR");
    if (st != 0)
        return st;
    struct stat s;
    if (stat(sh->dir, &s) != 0) {
        cli_say("%s: error: not a sweep folder: %s", sh->dir, strerror(errno));
        return EXIT_INPUT;
    }
    if (!S_ISDIR(s.st_mode)) {
        cli_say("%s: error: not a sweep folder (a file, not a folder)", sh->dir);
        return EXIT_INPUT;
    }
    if ((st = sweepdir_check_runs_folder(sh->dir)) != 0)
        return st;
    char path[PATH_MAX + 8];
    snprintf(path, sizeof path, "%s/lock", sh->dir);
    st = sweepdir_lock_take(&sh->lock, path, sh->dir, false, false,
                            "merge it when its sweep has ended");
    if (st == 0)
        st = sweepdir_read_manifest(sh->dir, &sh->m);
    if (st == 0 && sh->m == NULL) {
        cli_say("%s: error: not a sweep folder (it has no manifest)", sh->dir);
        st = EXIT_INPUT;
    }
    if (st == 0)
        st = sweepdir_check_origin(sh->dir, sh->m, texts[0], texts[1], texts[2], "");
    if (st == 0)
        st = sweepdir_check_listed(sh->dir, sh->m, sw);
    return st;
}

/* One shard folder given twice (by another name, or a link): its runs
 * would be in both. */
static int same_folder(const char *dir, const char *earlier)
{
    struct stat a, b;
    if (stat(dir, &a) != 0 || stat(earlier, &b) != 0 || a.st_dev != b.st_dev ||
        a.st_ino != b.st_ino)
        return 0;
    cli_say("%s: error: the same sweep folder as %s: give each once", dir, earlier);
    return EXIT_INPUT;
}

/* A problem of locate's: the first one kept as its message, the others
 * counted. */
typedef struct problems {
    char first[PATH_MAX + 600];
    size_t n;
} problems;

static void problem(problems *p, const char *fmt, ...) FT_PRINTF(2, 3);
static void problem(problems *p, const char *fmt, ...)
{
    if (p->n++ > 0)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(p->first, sizeof p->first, fmt, ap);
    va_end(ap);
}

/* where[i]: the shard that holds run i finished, entry[i] its files.
 * Returns the exit status after the message, one line: the first run
 * missing, present twice, or whose files do not match their manifest, and
 * how many more problems there are. */
static int locate(const ft_sweep *sw, const shard *sh, size_t n, int *where, ft_manifest_run *entry)
{
    problems p = {"", 0};
    for (size_t i = 0; i < ft_sweep_runs(sw); i++) {
        where[i] = -1;
        char name[FT_SWEEP_NAME_MAX + 1], why[400];
        ft_sweep_name(sw, i, name, sizeof name);
        bool bad = false;
        for (size_t d = 0; d < n; d++) {
            const ft_manifest_run *e = ft_manifest_find(sh[d].m, name);
            if (e == NULL)
                continue;
            if (!sweepdir_run_ok(sw, sh[d].dir, i, e, why, sizeof why)) {
                problem(&p, "run %s in %s: %s", name, sh[d].dir, why);
                bad = true;
            } else if (where[i] >= 0) {
                problem(&p, "run %s is in both %s and %s", name, sh[where[i]].dir, sh[d].dir);
            } else {
                where[i] = (int)d;
                entry[i] = *e;
            }
        }
        if (where[i] < 0 && !bad)
            problem(&p, "run %s is in none of the folders", name);
    }
    if (p.n == 0)
        return 0;
    char more[64] = "";
    if (p.n > 1)
        snprintf(more, sizeof more, " (and %zu more)", p.n - 1);
    cli_say("merge: %s%s: nothing merged", p.first, more);
    return EXIT_INPUT;
}

/* Copies every run (its map, then its trace) into the folder tmp. */
static int copy_runs(const ft_sweep *sw, const shard *sh, const int *where,
                     const ft_manifest_run *entry, const char *tmp)
{
    int st = 0;
    for (size_t i = 0; i < ft_sweep_runs(sw) && st == 0; i++) {
        static const char *const exts[2] = {"map", "csv"};
        char name[FT_SWEEP_NAME_MAX + 1];
        ft_sweep_name(sw, i, name, sizeof name);
        for (int e = ft_sweep_maps(sw) ? 0 : 1; e < 2 && st == 0; e++) {
            char from[PATH_MAX + 1100], to[PATH_MAX + 1100];
            sweepdir_run_path(sw, sh[where[i]].dir, i, exts[e], from, sizeof from);
            sweepdir_run_path(sw, tmp, i, exts[e], to, sizeof to);
            st = copy_file(from, to, e == 0 ? &entry[i].map : &entry[i].trace, name);
        }
    }
    return st;
}

/* OUT as found: absent or empty (0), a finished merge of these inputs
 * (*done), or refused. */
static int check_out(const ft_sweep *sw, const char *out, const char *manifest_text,
                     size_t manifest_len, const ft_manifest_run *entry, bool *done)
{
    *done = false;
    int empty = sweepdir_is_empty(out);
    if (empty != 0)
        return 0; /* absent, or empty */
    struct stat s;
    if (stat(out, &s) == 0 && !S_ISDIR(s.st_mode)) {
        cli_say("%s: error: exists and is not a folder", out);
        return EXIT_INPUT;
    }
    char path[PATH_MAX + 16], *text = NULL, why[400];
    snprintf(path, sizeof path, "%s/manifest", out);
    ft_manifest_file f;
    bool same = sweepdir_file_sum(path, &f) == 0 && f.size == manifest_len &&
                f.sum == ft_checksum(FT_CHECKSUM_INIT, manifest_text, manifest_len);
    for (size_t i = 0; same && i < ft_sweep_runs(sw); i++)
        same = sweepdir_run_ok(sw, out, i, &entry[i], why, sizeof why);
    snprintf(path, sizeof path, "%s/index.csv", out);
    ft_manifest_file index;
    size_t len = 0;
    if (same && (same = sweepdir_file_sum(path, &index) == 0)) {
        FILE *mem = open_memstream(&text, &len);
        same = mem != NULL && ft_sweep_index_write(sw, mem) == FT_OK && fclose(mem) == 0 &&
               index.size == len && index.sum == ft_checksum(FT_CHECKSUM_INIT, text, len);
        free(text);
    }
    if (!same) {
        cli_say("%s: error: not empty, and not a finished merge of these folders: give another "
                "OUT",
                out);
        return EXIT_INPUT;
    }
    *done = true;
    return 0;
}

/* Builds OUT beside it and renames it into place (in: the sweep file, its
 * base scene and maps, which like the shards are never removed as a dead
 * attempt's folder). */
static int build_out(const ft_sweep *sw, const shard *sh, size_t n, const int *where,
                     const ft_manifest_run *entry, const char *out, const char *const *texts,
                     const sweepdir_inputs *in)
{
    char tmp[PATH_MAX + 32], runs_dir[PATH_MAX + 40];
    const char **inputs = malloc((n + in->n) * sizeof *inputs);
    if (inputs == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    for (size_t d = 0; d < n; d++)
        inputs[d] = sh[d].dir;
    for (size_t k = 0; k < in->n; k++)
        inputs[n + k] = in->path[k][0] != '\0' ? in->path[k] : NULL;
    int st = sweepdir_temp_folder(out, inputs, n + in->n, tmp, sizeof tmp);
    free(inputs);
    if (st != 0)
        return st;
    snprintf(runs_dir, sizeof runs_dir, "%s/runs", tmp);
    st = cli_mkdirs(runs_dir);
    if (st == 0)
        st = copy_runs(sw, sh, where, entry, tmp);
    ft_manifest_file index;
    if (st == 0)
        st = sweepdir_write_index(sw, tmp, &index);
    bool *all = st == 0 ? malloc(ft_sweep_runs(sw) * sizeof *all) : NULL;
    if (st == 0 && all == NULL) {
        cli_say("error: out of memory");
        st = EXIT_RUNTIME;
    }
    for (size_t i = 0; st == 0 && i < ft_sweep_runs(sw); i++)
        all[i] = true;
    if (st == 0)
        st = sweepdir_write_manifest(sw, tmp, texts, index, entry, all);
    free(all);
    if (st == 0)
        st = sweepdir_install_folder(tmp, out);
    else
        sweepdir_remove_folder(tmp);
    return st;
}

int cmd_merge(int argc, char **argv)
{
    if (argc < 5)
        return cli_usage_error("usage: frictris merge SWEEP OUT DIR...");
    int st = cli_path_check(argv[2], "the sweep file SWEEP");
    if (st == 0)
        st = cli_path_check(argv[3], "the output folder OUT");
    char out[PATH_MAX]; /* OUT/ as OUT, a link as the folder it points to */
    if (st == 0)
        st = sweepdir_out_folder(argv[3], out, sizeof out);
    if (st != 0)
        return st;
    ft_sweep *sw = NULL;
    if ((st = sweepdir_load(argv[2], &sw)) != 0)
        return st;
    ft_scene base;
    cli_scene_origin origin;
    st = sweepdir_load_base(sw, argv[2], &base, &origin);
    char *texts[3] = {NULL, NULL, NULL}, *manifest = NULL;
    const char *const *ctexts = (const char *const *)texts;
    size_t manifest_len = 0;
    sweepdir_inputs in = {NULL, 0};
    if (st == 0) /* the runs checked as sweep checks them, every map read */
        st = sweepdir_check_runs(sw, argv[2], &base, &origin, out, &texts[2], &in);
    if (st == 0)
        st = sweepdir_check_runs_folder(out);
    if (st == 0)
        st = sweepdir_canon(sw, &base, &texts[0], &texts[1]);
    size_t n = (size_t)(argc - 4), total = ft_sweep_runs(sw);
    shard *sh = calloc(n, sizeof *sh);
    int *where = malloc(total * sizeof *where);
    ft_manifest_run *entry = calloc(total, sizeof *entry);
    bool *all = malloc(total * sizeof *all);
    if (st == 0 && (sh == NULL || where == NULL || entry == NULL || all == NULL)) {
        cli_say("error: out of memory");
        st = EXIT_RUNTIME;
    }
    for (size_t d = 0; d < n && st == 0; d++) {
        sh[d].dir = argv[4 + d];
        sh[d].lock.fd = -1;
        st = open_shard(&sh[d], sw, ctexts);
        for (size_t e = 0; e < d && st == 0; e++)
            st = same_folder(sh[d].dir, sh[e].dir);
    }
    if (st == 0)
        st = locate(sw, sh, n, where, entry);
    /* OUT, locked beside it: the manifest it must hold if it is this merge */
    sweepdir_lock out_lock = {.fd = -1};
    char lock_path[PATH_MAX + 8];
    snprintf(lock_path, sizeof lock_path, "%s.lock", out);
    if (st == 0)
        st = sweepdir_lock_take(&out_lock, lock_path, out, true, false,
                                "run this again when it has ended");
    ft_manifest_file index = {0, 0};
    if (st == 0) {
        char *text = NULL;
        size_t len = 0;
        FILE *mem = open_memstream(&text, &len);
        if (mem == NULL || ft_sweep_index_write(sw, mem) != FT_OK || fclose(mem) != 0) {
            cli_say("error: out of memory");
            st = EXIT_RUNTIME;
        }
        index.size = len;
        index.sum = ft_checksum(FT_CHECKSUM_INIT, text, len);
        free(text);
    }
    for (size_t i = 0; st == 0 && i < total; i++)
        all[i] = true;
    if (st == 0)
        st = sweepdir_manifest_text(sw, ctexts, index, entry, all, &manifest, &manifest_len);
    bool done = false;
    if (st == 0)
        st = check_out(sw, out, manifest, manifest_len, entry, &done);
    if (st == 0 && !done)
        st = build_out(sw, sh, n, where, entry, out, ctexts, &in);
    if (st == 0)
        printf("merged %zu runs from %zu folders into %s\n", total, n, argv[3]);
    sweepdir_lock_release(&out_lock);
    for (size_t d = 0; sh != NULL && d < n; d++) {
        sweepdir_lock_release(&sh[d].lock);
        ft_manifest_free(sh[d].m);
    }
    free(sh);
    free(where);
    free(entry);
    free(all);
    free(manifest);
    for (int k = 0; k < 3; k++)
        free(texts[k]);
    sweepdir_inputs_free(&in);
    ft_scene_clear(&base);
    ft_sweep_free(sw);
    return st;
}
