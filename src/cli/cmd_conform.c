/* cmd_conform.c - frictris conform (FORMATS.md section 10): another
 * implementation driven through the vectors and through random scenes,
 * compared with frictris, its first divergence shrunk to a small scene and
 * reported with the rules that govern it.
 *
 * Everything the other program writes goes into a scratch folder (removed
 * at the end; --keep DIR keeps the failing cases), and it runs with a time
 * limit in a process group of its own (spawn.c), so that a command that
 * fails, hangs or writes garbage is a reported divergence, never a crash
 * of conform. */
#include "cmd.h"
#include "conform.h"
#include "util.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define CONFORM_SHRINK_RUNS 200 /* at most this many scenes tried while shrinking */
#define CONFORM_SHRINK_HANGS 10 /* ... when each try waits for the time limit */

static const char *const run_names[4] = {"scene", "trace", "map", "draws"};
static const char *const loads_names[4] = {"map", "w_c", "q", "loads"};

/* ------------------------------------------------------------ options */

/* The value of option `name` at argv[*i] ("--name V" or "--name=V"), or
 * NULL when argv[*i] is not that option (*missing set when it is, without
 * its value). */
static const char *option_value(int argc, char **argv, int *i, const char *name, int *missing)
{
    size_t n = strlen(name);
    const char *a = argv[*i];
    if (strncmp(a, "--", 2) != 0 || strncmp(a + 2, name, n) != 0)
        return NULL;
    if (a[2 + n] == '=')
        return a + 3 + n;
    if (a[2 + n] != '\0')
        return NULL;
    if (*i + 1 >= argc) {
        *missing = 1;
        return NULL;
    }
    return argv[++*i];
}

/* Stores value into *slot, refusing a second one. */
static int set_once(const char **slot, const char *name, const char *value)
{
    if (*slot != NULL)
        return cli_usage_error("option '--%s' given twice ('%s' and '%s')", name, *slot, value);
    *slot = value;
    return 0;
}

static int parse_numbers(conform *cf, const char *random, const char *seed, const char *timeout)
{
    cf->random = 0;
    cf->seed = 1;
    if (random != NULL && !cli_parse_uint(random, strlen(random), 0, 1000000, &cf->random))
        return cli_usage_error("--random %s: must be an integer in [0, 1000000]", random);
    if (seed != NULL && !cli_parse_uint(seed, strlen(seed), 1, UINT32_MAX, &cf->seed))
        return cli_usage_error("--seed %s: must be an integer in [1, 4294967295]", seed);
    uint64_t t = 60;
    if (timeout != NULL && !cli_parse_uint(timeout, strlen(timeout), 1, 86400, &t))
        return cli_usage_error("--timeout %s: must be a whole number of seconds in [1, 86400]",
                               timeout);
    cf->timeout = (double)t;
    return 0;
}

/* The vectors' folder holds what the stages read: refused before anything
 * is created. */
static int vectors_readable(const conform *cf)
{
    char path[PATH_MAX + 32];
    struct stat st;
    snprintf(path, sizeof path, "%s/trajectories", cf->vectors);
    if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode) || access(path, R_OK | X_OK) != 0) {
        cli_say("%s: error: not a vectors' folder: no readable trajectories/ in it (give "
                "--vectors DIR, or --no-vectors)",
                cf->vectors);
        return EXIT_INPUT;
    }
    snprintf(path, sizeof path, "%s/loads.json", cf->vectors);
    if (cf->loads != NULL && access(path, R_OK) != 0) {
        cli_say("%s: error: --loads needs the loads vectors' index: %s", path, strerror(errno));
        return EXIT_INPUT;
    }
    return 0;
}

/* 1 if path (which need not exist) is the folder dir or inside it. */
static bool inside(const char *path, const char *dir)
{
    char rd[PATH_MAX], rp[PATH_MAX], folder[PATH_MAX];
    if (realpath(dir, rd) == NULL)
        return false;
    cli_dirname(path, folder, sizeof folder);
    struct stat st;
    const char *probe = stat(path, &st) == 0 && S_ISDIR(st.st_mode) ? path : folder;
    if (realpath(probe, rp) == NULL)
        return false;
    size_t n = strlen(rd);
    return strncmp(rp, rd, n) == 0 && (rp[n] == '\0' || rp[n] == '/');
}

/* --keep and --junit checked before anything runs: a file where the folder
 * must be, a folder where the file must be, a missing folder, or a place
 * inside the vectors (which conform reads: FORMATS.md 6, outputs never
 * overwrite inputs). */
static int outputs_usable(const conform *cf)
{
    struct stat st;
    if (cf->keep != NULL && stat(cf->keep, &st) == 0 && !S_ISDIR(st.st_mode)) {
        cli_say("%s: error: --keep needs a folder, and this is not one", cf->keep);
        return EXIT_INPUT;
    }
    if (cf->junit != NULL) {
        char folder[PATH_MAX];
        cli_dirname(cf->junit, folder, sizeof folder);
        if (stat(cf->junit, &st) == 0 && S_ISDIR(st.st_mode)) {
            cli_say("%s: error: --junit needs a file, and this is a folder", cf->junit);
            return EXIT_INPUT;
        }
        if (stat(folder, &st) != 0 || !S_ISDIR(st.st_mode)) {
            cli_say("%s: error: --junit: the folder %s does not exist", cf->junit, folder);
            return EXIT_INPUT;
        }
        /* a live run's trace or checkpoint: refused now, not after the
         * cases have run (FORMATS.md 6, "Locks") */
        char real[PATH_MAX];
        int busy = realpath(cf->junit, real) != NULL ? cli_output_in_use(cf->junit, real) : 0;
        if (busy != 0)
            return busy;
    }
    const char *outs[2] = {cf->keep, cf->junit}, *labels[2] = {"--keep", "--junit"};
    for (int k = 0; k < 2; k++)
        if (!cf->no_vectors && outs[k] != NULL && inside(outs[k], cf->vectors)) {
            cli_say("%s: error: %s is inside the vectors' folder %s, which conform reads", outs[k],
                    labels[k], cf->vectors);
            return EXIT_INPUT;
        }
    return 0;
}

static int parse_args(int argc, char **argv, conform *cf)
{
    static const char *const names[8] = {"run",     "loads",  "junit", "keep",
                                         "vectors", "random", "seed",  "timeout"};
    const char *v[8] = {NULL};
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--no-vectors") == 0) {
            if (cf->no_vectors)
                return cli_usage_error("option '--no-vectors' given twice");
            cf->no_vectors = true;
            continue;
        }
        int k = 0, missing = 0, st = 0;
        const char *value = NULL;
        for (; k < 8 && value == NULL && !missing; k++)
            value = option_value(argc, argv, &i, names[k], &missing);
        if (missing)
            return cli_usage_error("option '%s' needs a value", argv[i]);
        if (value == NULL)
            return cli_usage_error("unknown argument '%s': conform takes --run, --loads, "
                                   "--random, --seed, --timeout, --junit, --keep, --vectors "
                                   "and --no-vectors",
                                   argv[i]);
        if ((st = set_once(&v[k - 1], names[k - 1], value)) != 0)
            return st;
    }
    cf->run = v[0];
    cf->loads = v[1];
    cf->junit = v[2];
    cf->keep = v[3];
    if (cf->run == NULL)
        return cli_usage_error("conform needs --run 'CMD ... {scene} ... {trace} ... {map} "
                               "[{draws}]'");
    int st = conform_template_check(cf->run, "--run", "scene trace map draws", "scene trace map");
    if (st == 0 && cf->loads != NULL)
        st = conform_template_check(cf->loads, "--loads", "map w_c q loads", "map w_c q loads");
    if (st == 0 && cf->junit != NULL && strcmp(cf->junit, "-") == 0)
        st = cli_usage_error("--junit -: the report is on standard output; name a file");
    if (st == 0 && cf->junit != NULL)
        st = cli_path_check(cf->junit, "option '--junit'");
    if (st == 0 && cf->keep != NULL)
        st = cli_path_check(cf->keep, "option '--keep'");
    if (st == 0 && v[4] != NULL)
        st = cli_path_check(v[4], "option '--vectors'");
    if (st == 0)
        st = parse_numbers(cf, v[5], v[6], v[7]);
    if (st == 0 && cf->no_vectors && cf->random == 0)
        st = cli_usage_error("--no-vectors with --random 0: nothing to check");
    cf->draws = conform_template_has(cf->run, "draws");
    cli_vectors_dir(v[4], cf->vectors, sizeof cf->vectors);
    if (st == 0 && !cf->no_vectors)
        st = vectors_readable(cf);
    if (st == 0)
        st = outputs_usable(cf);
    return st;
}

/* ---------------------------------------------------------- the cases */

/* A case's folder under the scratch folder: work/group/name. */
static int case_dir(const conform *cf, const char *group, const char *name, char *dir, size_t size)
{
    int k = snprintf(dir, size, "%s/%s/%s", cf->work, group, name);
    if (k < 0 || (size_t)k >= size) {
        cli_say("%s: error: the scratch folder's path is too long", cf->work);
        return EXIT_RUNTIME;
    }
    return cli_mkdirs(dir);
}

/* src copied to dir/name. */
static int copy_file(const char *src, const char *dir, const char *name)
{
    char *text = NULL, path[2 * PATH_MAX];
    size_t len = 0;
    int e = cli_read_file(src, CLI_VERIFY_MAX_BYTES, NULL, &text, &len);
    if (e != 0)
        return e;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    int st = conform_write(path, text, len);
    free(text);
    return st;
}

/* A failing case's folder copied to KEEP/name (slashes as '-'), with its
 * report. */
static int keep_case(const conform *cf, const char *dir, const conform_case *c)
{
    if (cf->keep == NULL)
        return 0;
    char name[sizeof c->name], to[2 * PATH_MAX], path[3 * PATH_MAX];
    snprintf(name, sizeof name, "%s", c->name);
    for (char *p = name; *p; p++)
        *p = *p == '/' ? '-' : *p;
    snprintf(to, sizeof to, "%s/%s", cf->keep, name);
    char ref[PATH_MAX + 8];
    snprintf(ref, sizeof ref, "%s.ref", dir);
    int st = conform_copy_folder(dir, to);
    struct stat s;
    if (st == 0 && stat(ref, &s) == 0)
        st = conform_copy_folder(ref, to); /* frictris's outputs, the scene as it was run */
    snprintf(path, sizeof path, "%s/report.txt", to);
    if (st == 0 && c->report != NULL)
        st = conform_write(path, c->report, strlen(c->report));
    if (st == 0)
        printf("  kept in %s (the scene, frictris's outputs, the command's, report.txt)\n", to);
    return st;
}

/* Prints a case's line (and its report when it failed), and records it.
 * The name is shown printable: a vector's file name may hold any byte. */
static int finish_case(conform *cf, const char *dir, conform_case *c, const char *about)
{
    for (char *p = c->name; *p; p++)
        *p = *p >= 0x20 && *p < 0x7f ? *p : '?';
    if (cli_stopped())
        return 0; /* the case did not end: its command was killed */
    printf("%s %s%s%s\n", c->cls == CONFORM_PASS ? "PASS" : "FAIL", c->name, about ? ": " : "",
           about ? about : "");
    int st = 0;
    if (c->cls != CONFORM_PASS) {
        fputs(c->report != NULL ? c->report : "", stdout);
        st = keep_case(cf, dir, c);
    }
    int st2 = conform_add_case(cf, c);
    return st != 0 ? st : st2;
}

/* The run template filled for the case folder dir. */
static char *run_command(const conform *cf, const char *dir)
{
    char paths[4][2 * PATH_MAX];
    const char *values[4] = {paths[0], paths[1], paths[2], paths[3]};
    static const char *const files[4] = {"scene", "impl.csv", "impl.map", "impl.draws"};
    for (int k = 0; k < 4; k++)
        snprintf(paths[k], sizeof paths[k], "%s/%s", dir, files[k]);
    return conform_template_fill(cf->run, run_names, values, 4);
}

/* Runs the command on the scene in dir and compares with the expected
 * outputs at prefix.csv, .map (and .draws when the template and the case
 * have them). */
static int run_case(const conform *cf, const char *dir, const char *prefix, bool draws,
                    conform_case *c)
{
    char *command = run_command(cf, dir);
    if (command == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    char e[3][2 * PATH_MAX];
    snprintf(e[0], sizeof e[0], "%s.draws", prefix);
    snprintf(e[1], sizeof e[1], "%s.csv", prefix);
    snprintf(e[2], sizeof e[2], "%s.map", prefix);
    const char *expected[3] = {e[0], e[1], e[2]};
    static const char *const actual[3] = {"impl.draws", "impl.csv", "impl.map"};
    int skip = draws ? 0 : 1; /* draws first: they name the first draw that departs */
    int st = conform_evaluate(cf, command, dir, actual + skip, expected + skip, &"dtm"[skip],
                              (size_t)(3 - skip), c);
    free(command);
    return st;
}

/* ------------------------------------------------------ vector stage */

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The names NAME of folder/NAME.ext, sorted; *n of them (free each, and
 * the array). */
static int list_names(const char *folder, const char *ext, char ***names, size_t *n)
{
    *names = NULL;
    *n = 0;
    DIR *d = opendir(folder);
    if (d == NULL) {
        cli_say("%s: error: cannot read the vectors' folder: %s (give --vectors DIR, or "
                "--no-vectors)",
                folder, strerror(errno));
        return EXIT_INPUT;
    }
    size_t cap = 0, elen = strlen(ext);
    int st = 0;
    for (struct dirent *e; st == 0 && (e = readdir(d)) != NULL;) {
        size_t len = strlen(e->d_name);
        if (len <= elen || strcmp(e->d_name + len - elen, ext) != 0)
            continue;
        if (*n == cap) {
            cap = cap ? 2 * cap : 64;
            char **grown = realloc(*names, cap * sizeof *grown);
            if (grown == NULL) {
                st = EXIT_RUNTIME;
                break;
            }
            *names = grown;
        }
        if (((*names)[*n] = strndup(e->d_name, len - elen)) == NULL)
            st = EXIT_RUNTIME;
        else
            (*n)++;
    }
    closedir(d);
    if (st != 0)
        cli_say("error: out of memory");
    if (*n > 0)
        qsort(*names, *n, sizeof **names, by_name);
    return st;
}

static void free_names(char **names, size_t n)
{
    for (size_t i = 0; i < n; i++)
        free(names[i]);
    free(names);
}

static bool readable(const char *path) { return access(path, R_OK) == 0; }

/* Trajectory `name` of the vectors through the command. */
static int trajectory_case(conform *cf, const char *name)
{
    conform_case c;
    memset(&c, 0, sizeof c);
    snprintf(c.suite, sizeof c.suite, "vectors");
    snprintf(c.name, sizeof c.name, "trajectories/%s", name);
    c.areas = (1u << FT_AREA_COUNT) - 1; /* every rule acts in a trajectory */
    char dir[PATH_MAX], src[3 * PATH_MAX], map[PATH_MAX], prefix[2 * PATH_MAX];
    int st = case_dir(cf, "vectors/trajectories", name, dir, sizeof dir);
    snprintf(prefix, sizeof prefix, "%s/trajectories/%s", cf->vectors, name);
    snprintf(src, sizeof src, "%s.scene", prefix);
    if (st == 0)
        st = copy_file(src, dir, "scene");
    snprintf(src, sizeof src, "%s.init.map", prefix);
    snprintf(map, sizeof map, "%s.init.map", name);
    if (st == 0 && readable(src))
        st = copy_file(src, dir, map); /* the scene names it beside itself */
    snprintf(src, sizeof src, "%s.draws", prefix);
    if (st == 0)
        st = run_case(cf, dir, prefix, cf->draws && readable(src), &c);
    if (st == 0)
        st = finish_case(cf, dir, &c, NULL);
    free(c.report);
    return st;
}

/* The string value of "key" in text[from, to), into buf; 0 if absent. */
static int json_string(const char *from, const char *to, const char *key, char *buf, size_t size)
{
    char pattern[40];
    snprintf(pattern, sizeof pattern, "\"%s\": \"", key);
    size_t plen = strlen(pattern);
    for (const char *p = from; p + plen < to; p++)
        if (memcmp(p, pattern, plen) == 0) {
            const char *v = p + plen, *end = memchr(v, '"', (size_t)(to - v));
            if (end == NULL || (size_t)(end - v) >= size)
                return 0;
            snprintf(buf, size, "%.*s", (int)(end - v), v);
            return 1;
        }
    return 0;
}

/* "%.17g" of a vector's value (written as %a or inf), for the template. */
static void number_text(const char *hex, char *buf, size_t size)
{
    double v = strtod(hex, NULL);
    if (isinf(v))
        snprintf(buf, size, "inf");
    else
        snprintf(buf, size, "%.17g", v);
}

/* Loads case `name` (map, w_c, q as loads.json gives them). */
static int loads_case(conform *cf, const char *name, const char *map, const char *w_c,
                      const char *q)
{
    conform_case c;
    memset(&c, 0, sizeof c);
    snprintf(c.suite, sizeof c.suite, "vectors");
    snprintf(c.name, sizeof c.name, "loads/%s", name);
    c.areas = 1u << FT_AREA_R9_R10 | 1u << FT_AREA_FORMATS;
    char dir[PATH_MAX], src[2 * PATH_MAX], expected[2 * PATH_MAX], paths[2][2 * PATH_MAX];
    char wc[40], qq[40];
    int st = case_dir(cf, "vectors/loads", name, dir, sizeof dir);
    snprintf(src, sizeof src, "%s/maps/%s.map", cf->vectors, map);
    if (st == 0)
        st = copy_file(src, dir, "map.map");
    number_text(w_c, wc, sizeof wc);
    number_text(q, qq, sizeof qq);
    snprintf(paths[0], sizeof paths[0], "%s/map.map", dir);
    snprintf(paths[1], sizeof paths[1], "%s/impl.loads", dir);
    const char *values[4] = {paths[0], wc, qq, paths[1]};
    char *command = st == 0 ? conform_template_fill(cf->loads, loads_names, values, 4) : NULL;
    if (st == 0 && command == NULL) {
        cli_say("error: out of memory");
        st = EXIT_RUNTIME;
    }
    snprintf(expected, sizeof expected, "%s/loads/%s.loads", cf->vectors, name);
    const char *actual = "impl.loads", *exp = expected;
    if (st == 0) {
        st = conform_evaluate(cf, command, dir, &actual, &exp, "l", 1, &c);
    }
    if (st == 0) {
        char about[400];
        snprintf(about, sizeof about, "map %s, w_c = %s, q = %s", map, wc, qq);
        st = finish_case(cf, dir, &c, about);
    }
    free(command);
    free(c.report);
    return st;
}

/* Every case of loads.json through the --loads command. */
static int loads_stage(conform *cf)
{
    char path[PATH_MAX + 16], *text = NULL;
    size_t len = 0;
    snprintf(path, sizeof path, "%s/loads.json", cf->vectors);
    int e = cli_read_file(path, (size_t)64 << 20, NULL, &text, &len);
    if (e != 0)
        return e;
    const char *p = strstr(text, "\"cases\""), *end = text + len;
    int st = p == NULL ? EXIT_INPUT : 0, cases = 0;
    while (st == 0 && p != NULL && !cli_stopped() && (p = strstr(p, "\"name\": \"")) != NULL) {
        const char *next = strstr(p + 1, "\"name\": \"");
        const char *to = next != NULL ? next : end;
        char name[128], map[128], w_c[64], q[64];
        if (!json_string(p, to, "name", name, sizeof name) ||
            !json_string(p, to, "map", map, sizeof map) ||
            !json_string(p, to, "w_c", w_c, sizeof w_c) || !json_string(p, to, "q", q, sizeof q) ||
            strchr(name, '/') != NULL || strchr(map, '/') != NULL) {
            st = EXIT_INPUT;
            break;
        }
        st = loads_case(cf, name, map, w_c, q);
        cases++;
        p = to;
    }
    if (st == EXIT_INPUT || (st == 0 && cases == 0))
        cli_say("%s: error: not the loads vectors' index (a case without name, map, w_c or q)",
                path);
    free(text);
    return st == 0 && cases == 0 ? EXIT_INPUT : st;
}

static int vector_stage(conform *cf)
{
    char folder[PATH_MAX + 16];
    snprintf(folder, sizeof folder, "%s/trajectories", cf->vectors);
    char **names = NULL;
    size_t n = 0;
    int st = list_names(folder, ".scene", &names, &n);
    if (st == 0 && n == 0) {
        cli_say("%s: error: no trajectory (NAME.scene) in the vectors' folder", folder);
        st = EXIT_INPUT;
    }
    for (size_t i = 0; st == 0 && i < n && !cli_stopped(); i++)
        st = trajectory_case(cf, names[i]);
    free_names(names, n);
    if (st == 0 && cf->loads != NULL)
        st = loads_stage(cf);
    return st;
}

/* ------------------------------------------------------ random stage */

/* One evaluation of scene s: frictris runs it in the folder
 * group/NAME.ref (the scene file, its map, frictris.*), the command in
 * group/NAME on a copy of the scene, so that nothing the command writes
 * reaches frictris's outputs or the scene that --keep keeps. */
static int evaluate_scene(conform *cf, const ft_conform_scene *s, const char *group,
                          const char *name, char *dir, size_t size, conform_case *c)
{
    char ref[64], path[2 * PATH_MAX], refdir[PATH_MAX], prefix[2 * PATH_MAX];
    snprintf(ref, sizeof ref, "%s.ref", name);
    int st = case_dir(cf, group, ref, refdir, sizeof refdir);
    if (st == 0)
        st = case_dir(cf, group, name, dir, size);
    snprintf(path, sizeof path, "%s/scene", refdir);
    FILE *f = st == 0 ? fopen(path, "w") : NULL;
    if (st == 0 && f == NULL) {
        cli_say("%s: error: cannot write: %s", path, strerror(errno));
        st = EXIT_RUNTIME;
    }
    if (f != NULL) {
        char about[400];
        ft_conform_scene_describe(s, about, sizeof about);
        ft_error err = ft_conform_scene_write(s, "init.map", about, f);
        if (fclose(f) != 0 || err != FT_OK) {
            cli_say("%s: error: cannot write", path);
            st = EXIT_RUNTIME;
        }
    }
    snprintf(path, sizeof path, "%s/init.map", refdir);
    if (st == 0 && s->map != NULL)
        st = conform_write(path, s->map, strlen(s->map));
    if (st == 0)
        st = conform_expected(cf, refdir, cf->draws);
    snprintf(path, sizeof path, "%s/scene", refdir);
    if (st == 0)
        st = copy_file(path, dir, "scene");
    snprintf(path, sizeof path, "%s/init.map", refdir);
    if (st == 0 && s->map != NULL)
        st = copy_file(path, dir, "init.map");
    snprintf(prefix, sizeof prefix, "%s/frictris", refdir);
    if (st == 0)
        st = run_case(cf, dir, prefix, cf->draws, c);
    return st;
}

/* Shrinks the diverging scene *best (its evaluation in *bc, folder bdir):
 * a candidate replaces it when it diverges in the same way (the same
 * class), and the table of candidates starts again from the top. */
static int shrink(conform *cf, const char *name, ft_conform_scene *best, conform_case *bc,
                  char *bdir, size_t size, size_t *runs)
{
    int st = 0;
    *runs = 0;
    size_t cap = bc->cls == CONFORM_TIMEOUT ? CONFORM_SHRINK_HANGS : CONFORM_SHRINK_RUNS;
    for (size_t k = 0; st == 0 && *runs < cap && !cli_stopped(); k++) {
        ft_conform_scene cand;
        int r = ft_conform_shrink(best, bc->tap, k, &cand);
        if (r == 0)
            break;
        if (r < 0) {
            cli_say("error: out of memory");
            return EXIT_RUNTIME;
        }
        if (r == 2)
            continue;
        char sub[64], dir[PATH_MAX];
        snprintf(sub, sizeof sub, "%s-shrink-%zu", name, ++*runs);
        conform_case c;
        memset(&c, 0, sizeof c);
        st = evaluate_scene(cf, &cand, "random", sub, dir, sizeof dir, &c);
        if (st == 0 && c.cls == bc->cls) {
            ft_conform_scene_clear(best);
            *best = cand; /* takes its map */
            free(bc->report);
            c.areas = bc->areas;
            snprintf(c.suite, sizeof c.suite, "%s", bc->suite);
            snprintf(c.name, sizeof c.name, "%s", bc->name);
            *bc = c;
            snprintf(bdir, size, "%s", dir);
            k = (size_t)-1; /* from the top of the table again */
        } else {
            ft_conform_scene_clear(&cand);
            free(c.report);
        }
    }
    return st;
}

/* The report of a shrunk divergence: the scene first seen, the smallest
 * found (its file's text as evaluate_scene wrote it, made again here from
 * conform's own copy: the command under test may have changed or removed
 * every file it could reach), and the comparison of that one. */
static char *divergence_report(const ft_conform_scene *first, const ft_conform_scene *best,
                               const conform_case *c, size_t runs)
{
    char *text = NULL, about[400], *scene = NULL;
    size_t len = 0, slen = 0;
    FILE *f = open_memstream(&text, &len);
    if (f == NULL)
        return NULL;
    ft_conform_scene_describe(first, about, sizeof about);
    fprintf(f, "  the scene first seen: %s\n", about);
    FILE *sf = open_memstream(&scene, &slen);
    if (sf != NULL) {
        ft_conform_scene_describe(best, about, sizeof about);
        (void)ft_conform_scene_write(best, "init.map", about, sf);
        fclose(sf);
    }
    fprintf(f, "  shrunk in %zu runs to this scene:\n", runs);
    for (char *line = scene; line != NULL && *line;) {
        char *nl = strchr(line, '\n');
        fprintf(f, "    %.*s\n", (int)(nl ? nl - line : (ptrdiff_t)strlen(line)), line);
        line = nl ? nl + 1 : NULL;
    }
    free(scene);
    fputs(c->report != NULL ? c->report : "", f);
    fclose(f);
    return text;
}

static int random_stage(conform *cf)
{
    int st = 0;
    bool stopped = false;
    for (uint64_t i = 0; st == 0 && i < cf->random && !cli_stopped(); i++) {
        conform_case c;
        memset(&c, 0, sizeof c);
        snprintf(c.suite, sizeof c.suite, "random");
        snprintf(c.name, sizeof c.name, "random/%llu", (unsigned long long)i);
        c.areas = (1u << FT_AREA_COUNT) - 1;
        ft_conform_scene s;
        char name[32], dir[PATH_MAX], about[400];
        snprintf(name, sizeof name, "%llu", (unsigned long long)i);
        if (stopped) {
            c.cls = CONFORM_SKIPPED;
            st = conform_add_case(cf, &c);
            continue;
        }
        if (ft_conform_scene_random((uint32_t)cf->seed, i, &s) != FT_OK) {
            cli_say("error: out of memory");
            return EXIT_RUNTIME;
        }
        ft_conform_scene_describe(&s, about, sizeof about);
        st = evaluate_scene(cf, &s, "random", name, dir, sizeof dir, &c);
        if (st == 0 && c.cls != CONFORM_PASS) {
            ft_conform_scene first, best;
            size_t runs = 0;
            st = ft_conform_scene_copy(&first, &s) == FT_OK ? 0 : EXIT_RUNTIME;
            best = s;
            s.map = NULL;
            if (st == 0)
                st = shrink(cf, name, &best, &c, dir, sizeof dir, &runs);
            char *report = st == 0 ? divergence_report(&first, &best, &c, runs) : NULL;
            free(c.report);
            c.report = report;
            ft_conform_scene_clear(&first);
            ft_conform_scene_clear(&best);
            stopped = true;
        }
        ft_conform_scene_clear(&s);
        if (st == 0)
            st = finish_case(cf, dir, &c, about);
        free(c.report);
    }
    return st;
}

/* ------------------------------------------------------------ report */

/* The table by rule area: for each area, the cases that exercise it, how
 * many agree in it, and how many depart first in it.  A case that
 * departs elsewhere decides nothing about the areas after its divergence:
 * those count as undecided. */
static void area_table(const conform *cf)
{
    size_t cases[FT_AREA_COUNT] = {0}, passed[FT_AREA_COUNT] = {0};
    size_t failed[FT_AREA_COUNT] = {0};
    for (size_t i = 0; i < cf->n_cases; i++) {
        const conform_case *c = &cf->cases[i];
        if (c->cls == CONFORM_SKIPPED)
            continue;
        for (int a = 0; a < FT_AREA_COUNT; a++) {
            if (!(c->areas & (1u << a)))
                continue;
            cases[a]++;
            bool values_ok = c->cls <= CONFORM_FORMAT;
            bool here = c->cls == CONFORM_VALUES && c->area == (ft_area)a;
            if (a == FT_AREA_FORMATS) {
                passed[a] += c->cls == CONFORM_PASS;
                failed[a] += here || c->cls == CONFORM_FORMAT || c->cls >= CONFORM_MISSING;
            } else {
                passed[a] += values_ok;
                failed[a] += here;
            }
        }
    }
    printf("\narea      cases  passed  departs here  undecided\n");
    for (int a = 0; a < FT_AREA_COUNT; a++)
        printf("%-8s %6zu %7zu %13zu %10zu\n", ft_area_name((ft_area)a), cases[a], passed[a],
               failed[a], cases[a] - passed[a] - failed[a]);
    printf("(formats: the outputs byte for byte; a command that fails, hangs or writes no "
           "output departs there)\n");
}

/* The closing lines: counts by stage, the time the command took. */
static bool summary(const conform *cf)
{
    size_t n[2] = {0}, pass[2] = {0}, skipped = 0;
    double seconds[2] = {0};
    for (size_t i = 0; i < cf->n_cases; i++) {
        const conform_case *c = &cf->cases[i];
        int s = strcmp(c->suite, "random") == 0;
        skipped += c->cls == CONFORM_SKIPPED;
        if (c->cls == CONFORM_SKIPPED)
            continue;
        n[s]++;
        pass[s] += c->cls == CONFORM_PASS;
        seconds[s] += c->seconds;
    }
    if (!cf->no_vectors)
        printf("vectors: %zu of %zu passed (the command ran %.1f s)\n", pass[0], n[0], seconds[0]);
    if (cf->random > 0)
        printf("random (seed %llu): %zu of %zu passed%s (the command ran %.1f s)\n",
               (unsigned long long)cf->seed, pass[1], n[1],
               skipped ? ", the rest not run after the first divergence" : "", seconds[1]);
    bool ok = pass[0] == n[0] && pass[1] == n[1] && skipped == 0;
    printf("%s\n", ok ? "conform: PASS" : "conform: FAIL");
    return ok;
}

/* ------------------------------------------------------------ command */

/* This program (for the expected outputs) and the scratch folder. */
static int setup(conform *cf)
{
    ssize_t n = readlink("/proc/self/exe", cf->self, sizeof cf->self - 1);
    if (n <= 0) {
        cli_say("error: cannot find this program (/proc/self/exe): %s", strerror(errno));
        return EXIT_RUNTIME;
    }
    cf->self[n] = '\0';
    const char *tmp = getenv("TMPDIR");
    char base[PATH_MAX];
    if (tmp == NULL || tmp[0] == '\0' || realpath(tmp, base) == NULL)
        snprintf(base, sizeof base, "/tmp");
    int k = snprintf(cf->work, sizeof cf->work, "%s/frictris-conform.XXXXXX", base);
    if (k < 0 || (size_t)k >= sizeof cf->work || mkdtemp(cf->work) == NULL) {
        cli_say("%s: error: cannot create the scratch folder: %s", base, strerror(errno));
        cf->work[0] = '\0';
        return EXIT_RUNTIME;
    }
    return cf->keep != NULL ? cli_mkdirs(cf->keep) : 0;
}

int cmd_conform(int argc, char **argv)
{
    conform cf;
    memset(&cf, 0, sizeof cf);
    int st = parse_args(argc, argv, &cf);
    if (st == 0)
        cli_stop_catch(); /* Ctrl-C: the command's group killed, the scratch removed */
    if (st == 0)
        st = setup(&cf);
    if (st == 0 && !cf.no_vectors)
        st = vector_stage(&cf);
    if (st == 0)
        st = random_stage(&cf);
    bool ok = false;
    if (st == 0 && !cli_stopped()) {
        area_table(&cf);
        ok = summary(&cf);
    }
    if (st == 0 && cf.junit != NULL && !cli_stopped())
        st = conform_junit_write(&cf, cf.junit);
    if (cf.work[0] != '\0') {
        cli_remove_tree(cf.work);
        if (access(cf.work, F_OK) == 0)
            cli_say("%s: warning: the scratch folder could not be removed (the command left "
                    "files that cannot be deleted)",
                    cf.work);
    }
    if (cli_stopped()) {
        fflush(stdout);
        cli_say("error: interrupted by signal %d: the command was killed and the scratch folder "
                "removed",
                cli_stopped());
        cli_stop_raise();
    }
    for (size_t i = 0; i < cf.n_cases; i++)
        free(cf.cases[i].report);
    free(cf.cases);
    if (st == 0)
        st = cli_stdout_finish(0);
    return st != 0 ? st : ok ? 0 : EXIT_RUNTIME;
}
