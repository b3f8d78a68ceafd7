/* cmd_verify.c - frictris vectors and frictris verify: the test vectors of
 * spec/vectors/ written, and another implementation's outputs compared with
 * them (frictris/conformance.h).
 *
 * verify finds the vectors in --vectors DIR, else in $FRICTRIS_VECTORS,
 * else beside the program: FT_VECTORS_FROM_BINDIR (the installed layout,
 * bin/../share/frictris/vectors; the build tree has the same layout) from
 * the folder that holds the running executable.  No source path is built
 * into the program. */
#include "cmd.h"
#include "sweepdir.h"
#include "util.h"

#include <dirent.h>
#include <errno.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#ifndef FT_VECTORS_FROM_BINDIR
#define FT_VECTORS_FROM_BINDIR "../share/frictris/vectors"
#endif

/* Moves the files of the tree src into the tree dst, making dst's folders
 * as needed.  check: only verifies that every file can replace its
 * namesake (absent, or a file; a folder for a folder), so that a conflict
 * is refused before anything is moved. */
static int install_tree(const char *src, const char *dst, bool check)
{
    DIR *d = opendir(src);
    if (d == NULL) {
        cli_say("%s: error: cannot read the folder: %s", src, strerror(errno));
        return EXIT_RUNTIME;
    }
    int st = 0;
    for (struct dirent *e; st == 0 && (e = readdir(d)) != NULL;) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char from[2 * PATH_MAX], to[2 * PATH_MAX];
        snprintf(from, sizeof from, "%s/%s", src, e->d_name);
        snprintf(to, sizeof to, "%s/%s", dst, e->d_name);
        struct stat fs, ts;
        bool exists = stat(to, &ts) == 0, dir = lstat(from, &fs) == 0 && S_ISDIR(fs.st_mode);
        if (!exists && lstat(to, &ts) == 0) {
            cli_say("%s: error: a symbolic link whose target does not exist", to);
            st = EXIT_INPUT;
        } else if (exists && dir != (bool)S_ISDIR(ts.st_mode)) {
            cli_say("%s: error: %s: the vectors need a %s here", to,
                    dir ? "not a folder" : "is a folder", dir ? "folder" : "file");
            st = EXIT_INPUT;
        } else if (!dir && check && exists && S_ISREG(ts.st_mode) &&
                   (st = cli_output_in_use(to, to)) != 0) {
            /* a live run's trace or checkpoint (FORMATS.md 6, "Locks"): said */
        } else if (dir) {
            if (!check && !exists && mkdir(to, 0777) != 0) {
                cli_say("%s: error: cannot create the folder: %s", to, strerror(errno));
                st = cli_exit_status(ft_error_of_errno(errno));
            }
            if (st == 0)
                st = install_tree(from, to, check);
            if (st == 0 && !check)
                (void)rmdir(from);
        } else if (!check && rename(from, to) != 0) {
            cli_say("%s: error: cannot move the vector into place: %s", to, strerror(errno));
            st = cli_exit_status(ft_error_of_errno(errno));
        }
    }
    closedir(d);
    return st;
}

/* frictris vectors DIR: the vectors are generated in a folder beside DIR
 * and moved into it only when all are written and none conflicts with
 * what DIR holds, so that a failure leaves DIR as it was. */
int cmd_vectors(int argc, char **argv)
{
    if (argc != 3 || (argv[2][0] == '-' && argv[2][1] != '\0'))
        return cli_usage_error("usage: frictris vectors DIR");
    const char *dir = argv[2];
    int status = cli_path_check(dir, "vectors' folder DIR");
    struct stat st;
    if (status == 0 && lstat(dir, &st) == 0 && S_ISLNK(st.st_mode) && stat(dir, &st) != 0)
        status = cli_mkdirs(dir); /* a dangling link: the link rule (FORMATS.md 6) */
    if (status != 0)
        return status;
    char base[PATH_MAX], tmp[PATH_MAX + 32];
    snprintf(base, sizeof base, "%s", dir);
    for (size_t n = strlen(base); n > 1 && base[n - 1] == '/';) /* DIR/ : beside DIR */
        base[--n] = '\0';
    /* the folders of merge and fit: marked, removed when a failure ends the
     * command, and those that a killed vectors left removed here */
    if ((status = sweepdir_temp_folder(base, NULL, 0, tmp, sizeof tmp)) != 0)
        return status;
    ft_diag diag;
    ft_error err = ft_vectors_generate(tmp, &diag);
    size_t tlen = strlen(tmp);
    if (err != FT_OK && strncmp(diag.file, tmp, tlen) == 0 && diag.file[tlen] == '/') {
        /* the file the vector is for, not its temporary (cut to diag.file's
         * room, as every name in a diagnostic) */
        char file[sizeof base + sizeof diag.file];
        snprintf(file, sizeof file, "%s%s", base, diag.file + tlen);
        snprintf(diag.file, sizeof diag.file, "%.*s", (int)(sizeof diag.file - 1), file);
    }
    if (err != FT_OK) {
        status = cli_report(&diag);
    } else {
        sweepdir_unmark_folder(tmp); /* the marker is no vector */
        if (stat(dir, &st) != 0 && mkdir(dir, 0777) != 0) {
            cli_say("%s: error: cannot create the directory: %s", dir, strerror(errno));
            status = cli_exit_status(ft_error_of_errno(errno));
        }
        if (status == 0 && (status = install_tree(tmp, dir, true)) == 0)
            status = install_tree(tmp, dir, false);
    }
    sweepdir_remove_folder(tmp);
    return status;
}

void cli_vectors_dir(const char *option, char *dir, size_t size)
{
    const char *env = getenv("FRICTRIS_VECTORS");
    if (option != NULL || (env != NULL && env[0] != '\0')) {
        snprintf(dir, size, "%s", option != NULL ? option : env);
        return;
    }
    char exe[PATH_MAX];
    ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n <= 0) {
        snprintf(dir, size, "%s", FT_VECTORS_FROM_BINDIR); /* relative to here */
        return;
    }
    exe[n] = '\0';
    char bindir[PATH_MAX];
    cli_dirname(exe, bindir, sizeof bindir);
    int k = snprintf(dir, size, "%s/%s", bindir, FT_VECTORS_FROM_BINDIR);
    if (k < 0 || (size_t)k >= size)
        snprintf(dir, size, "%s", FT_VECTORS_FROM_BINDIR); /* too long: relative to here */
}

typedef enum kind { TRAJ, LOADS, RAIN } kind;

/* The vector's kind from its name's folder; name is left pointing past it. */
static kind vector_kind(const char **name)
{
    static const struct {
        const char *prefix;
        kind k;
    } prefixes[3] = {{"trajectories/", TRAJ}, {"loads/", LOADS}, {"rain/", RAIN}};
    for (int i = 0; i < 3; i++)
        if (strncmp(*name, prefixes[i].prefix, strlen(prefixes[i].prefix)) == 0) {
            *name += strlen(prefixes[i].prefix);
            return prefixes[i].k;
        }
    return TRAJ;
}

/* Compares check k (trace, map, loads, draws) of the files expected and
 * actual; prints the verdict. */
static int compare(int k, kind kd, const char *expected, const char *actual, bool *failed)
{
    ft_verify_file e = {expected, NULL, 0}, a = {actual, NULL, 0};
    char *etext = NULL, *atext = NULL;
    int status = cli_read_file(expected, CLI_VERIFY_MAX_BYTES, NULL, &etext, &e.len);
    if (status == 0)
        status = cli_read_file(actual, CLI_VERIFY_MAX_BYTES, NULL, &atext, &a.len);
    e.text = etext;
    a.text = atext;
    ft_verdict v;
    ft_diag diag;
    ft_diag_clear(&diag);
    ft_error err = FT_OK;
    static const char *const what[4] = {"trace", "map", "loads", "draws"};
    if (status == 0) {
        switch (k) {
        case 0: err = ft_verify_trace(&e, &a, &v); break;
        case 1:
            err = ft_verify_map(
                &e, &a, kd == RAIN ? FT_VERIFY_RULE_RAIN_MAP : FT_VERIFY_RULE_FINAL_MAP, &v, &diag);
            break;
        case 2: err = ft_verify_loads(&e, &a, &v); break;
        default: err = ft_verify_draws(&e, &a, &v); break;
        }
        if (err != FT_OK)
            status = diag.code != FT_OK ? cli_report(&diag) : cli_exit_status(err);
        else {
            ft_verdict_print(&v, what[k], stdout);
            *failed |= !v.pass;
        }
    }
    free(etext);
    free(atext);
    return status;
}

/* The options that go with each kind of vector. */
static int check_usage(const cli_options *op, kind kd)
{
    bool any = op->trace || op->map || op->loads || op->draws;
    if (!any || (kd == LOADS && (op->trace || op->map || op->draws)) ||
        (kd == RAIN && (op->trace || op->loads || op->draws)) || (kd == TRAJ && op->loads))
        return cli_usage_error("verify %s takes %s", op->positional,
                               kd == TRAJ    ? "--trace, --map and/or --draws"
                               : kd == LOADS ? "--loads"
                                             : "--map");
    return 0;
}

int cmd_verify(int argc, char **argv)
{
    cli_options op;
    int status = cli_parse_options(argc, argv, 2, "trace map loads draws vectors", &op);
    if (status != 0)
        return status;
    if (op.positional == NULL)
        return cli_usage_error("verify needs a vector's name, e.g. trajectories/tap-wc12, "
                               "loads/worked-example.wc3-q0.5 or rain/L10-H10-seed1-maxnone");
    const char *name = op.positional;
    kind kd = vector_kind(&name);
    if (name[0] == '\0' || strchr(name, '/') != NULL)
        return cli_usage_error("'%s' is not a vector's name", op.positional);
    if ((status = check_usage(&op, kd)) != 0)
        return status;
    char dir[PATH_MAX], path[2 * PATH_MAX];
    cli_vectors_dir(op.vectors, dir, sizeof dir);
    const char *sub = kd == TRAJ ? "trajectories" : kd == LOADS ? "loads" : "rain";
    /* The vector must exist, whatever is compared. */
    snprintf(path, sizeof path, "%s/%s/%s.%s", dir, sub, name,
             kd == TRAJ    ? "csv"
             : kd == LOADS ? "loads"
                           : "map");
    if (access(path, R_OK) != 0)
        return cli_usage_error("no vector '%s' in %s (see %s/index.json)", op.positional, dir, dir);
    const char *actual[4] = {op.trace, op.map, op.loads, op.draws};
    static const char *const ext[4] = {"csv", "map", "loads", "draws"};
    static const char *const what[4] = {"trace", "map", "loads", "draws"};
    bool failed = false;
    for (int k = 0; k < 4 && status == 0; k++) {
        if (actual[k] == NULL)
            continue;
        snprintf(path, sizeof path, "%s/%s/%s.%s", dir, sub, name, ext[k]);
        if (access(path, R_OK) != 0)
            return cli_usage_error("vector '%s' has no %s (%s)", op.positional, what[k], path);
        status = compare(k, kd, path, actual[k], &failed);
    }
    if (status != 0)
        return status;
    if ((status = cli_stdout_finish(0)) != 0)
        return status; /* the verdicts were not written: say so, not "failed" */
    return failed ? EXIT_RUNTIME : 0;
}
