/* sweepdir.c - a sweep's folder as the program handles it (sweepdir.h). */
#define _GNU_SOURCE /* renameat2 (Linux): a folder replaced atomically */
#include "sweepdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static ft_error parse_sweep(const char *text, size_t len, const char *file, const char *base_dir,
                            void *out, ft_diag *diag)
{
    return ft_sweep_parse(text, len, file, base_dir, out, diag);
}

int sweepdir_load(const char *path, ft_sweep **sw)
{
    return cli_parse_file(path, FT_SCENE_MAX_BYTES, NULL, parse_sweep, sw);
}

int sweepdir_load_base(const ft_sweep *sw, const char *file, ft_scene *base,
                       cli_scene_origin *origin)
{
    const char *path = ft_sweep_base_scene(sw);
    char why[300] = "";
    int fd = path[0] != '\0' ? cli_open_regular(path, 0, NULL, why, sizeof why) : -1;
    int saved = errno;
    if (fd >= 0)
        close(fd);
    if (why[0] != '\0') { /* at the sweep's scene line, as a map at its init */
        ft_scene_init(base);
        memset(origin, 0, sizeof *origin);
        size_t line, col;
        ft_sweep_path_place(sw, 0, &line, &col);
        ft_diag d;
        /* a bad path is the sweep's (2); EMFILE, EIO the machine's (1) */
        ft_error e = cli_errno_status(saved) == EXIT_RUNTIME ? ft_error_of_errno(saved)
                                                             : FT_ERR_RANGE;
        ft_diag_set(&d, e, file, line, col, "the scene %.300s: %s", path, why);
        return cli_report(&d);
    }
    return cli_load_scene(path[0] ? path : NULL, base, origin);
}

void sweepdir_run_path(const ft_sweep *sw, const char *dir, size_t i, const char *ext, char *buf,
                       size_t size)
{
    char name[1024];
    ft_sweep_name(sw, i, name, sizeof name);
    snprintf(buf, size, "%s/runs/%s.%s", dir, name, ext);
}

bool sweepdir_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

int cli_text_of(cli_text_writer write, const void *obj, char **text, size_t *len)
{
    *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(text, &n);
    if (f == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    ft_error err = write(obj, f);
    if (fclose(f) != 0 || err != FT_OK) {
        free(*text);
        *text = NULL;
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    if (len != NULL)
        *len = n;
    return 0;
}

static ft_error write_index(const void *sw, FILE *f) { return ft_sweep_index_write(sw, f); }
static ft_error write_sweep(const void *sw, FILE *f) { return ft_sweep_write(sw, f); }
static ft_error write_scene(const void *sc, FILE *f) { return ft_scene_write(sc, f); }

int sweepdir_write_index(const ft_sweep *sw, const char *dir, ft_manifest_file *index)
{
    char *text;
    size_t len;
    int status = cli_text_of(write_index, sw, &text, &len);
    if (status != 0)
        return status;
    if (index != NULL) {
        index->size = len;
        index->sum = ft_checksum(FT_CHECKSUM_INIT, text, len);
    }
    cli_output o;
    status = cli_output_open_in(&o, dir, "index.csv", "the index");
    if (status == 0) {
        fwrite(text, 1, len, o.f); /* a write error is reported when closing */
        status = cli_output_close(&o, true);
    }
    free(text);
    return status;
}

int cli_scene_text(const ft_scene *scene, char **text)
{
    return cli_text_of(write_scene, scene, text, NULL);
}

int sweepdir_canon(const ft_sweep *sw, const ft_scene *base, char **sweep_text, char **scene_text)
{
    *scene_text = NULL;
    int st = cli_text_of(write_sweep, sw, sweep_text, NULL);
    if (st == 0 && (st = cli_scene_text(base, scene_text)) != 0) {
        free(*sweep_text);
        *sweep_text = NULL;
    }
    return st;
}

void sweepdir_run_origin(const ft_sweep *sw, const char *file, size_t i,
                         const cli_scene_origin *base, cli_scene_origin *origin)
{
    static const char *const keys[4] = {"width", "height", "init", "precision"};
    static const unsigned bits[4] = {FT_KEY_WIDTH, FT_KEY_HEIGHT, FT_KEY_INIT, FT_KEY_PRECISION};
    *origin = *base;
    for (size_t k = 0; k + 1 < ft_sweep_columns(sw); k++)
        for (int j = 0; j < 4; j++)
            if (strcmp(ft_sweep_column(sw, k), keys[j]) == 0) {
                size_t line, col;
                ft_sweep_place(sw, i, k, &line, &col);
                ft_diag_set(&origin->at[j], FT_OK, file, line, col, "%s", "");
                origin->given |= bits[j];
            }
}

/* A map the runs start from, read once. */
typedef struct seen_map {
    char *path;
    int32_t width, height;
    ft_manifest_file file;
    dev_t dev; /* the file it is: one map spelt two ways is one value */
    ino_t ino;
} seen_map;

typedef struct seen_maps {
    seen_map *map;
    size_t n, cap;
} seen_maps;

static int file_sum(const char *path, bool follow, ft_manifest_file *f);

/* The map path as the runs' origin gives it: read (at the place of init),
 * its box, its size and checksum; *out its entry in maps.  0 or an exit
 * status after the message. */
static int see_map(seen_maps *maps, const char *path, const ft_diag *at, seen_map **out)
{
    for (size_t k = maps->n; k-- > 0;)
        if (strcmp(maps->map[k].path, path) == 0) {
            *out = &maps->map[k];
            return 0;
        }
    ft_config *cfg = NULL;
    int st = cli_load_map(path, at, &cfg);
    if (st != 0)
        return st;
    seen_map m = {NULL, ft_config_width(cfg), ft_config_height(cfg), {0, 0}, 0, 0};
    ft_config_free(cfg);
    struct stat sb;
    if (file_sum(path, true, &m.file) != 0 || stat(path, &sb) != 0) {
        ft_diag d = *at;
        d.code = FT_ERR_IO;
        snprintf(d.text, sizeof d.text, "the map %.300s: cannot read: %s", path, strerror(errno));
        return cli_report(&d);
    }
    m.dev = sb.st_dev;
    m.ino = sb.st_ino;
    /* another spelling (./d/x.map, d//x.map, a link) of a map listed
     * before: its runs would be the earlier value's under other names */
    for (size_t k = 0; k < maps->n; k++)
        if (maps->map[k].dev == m.dev && maps->map[k].ino == m.ino) {
            ft_diag d = *at;
            d.code = FT_ERR_SYNTAX;
            snprintf(d.text, sizeof d.text,
                     "init: the value map:%.200s is the map %.200s, listed twice: list each "
                     "value once",
                     path, maps->map[k].path);
            return cli_report(&d);
        }
    if (maps->n == maps->cap) {
        size_t cap = maps->cap ? 2 * maps->cap : 8;
        seen_map *bigger = realloc(maps->map, cap * sizeof *bigger);
        if (bigger == NULL) {
            cli_say("error: out of memory");
            return EXIT_RUNTIME;
        }
        maps->map = bigger;
        maps->cap = cap;
    }
    if ((m.path = strdup(path)) == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    maps->map[maps->n] = m;
    *out = &maps->map[maps->n++];
    return 0;
}

/* Run i's scene as it will run (sc), with its map's box checked against
 * the width and height set (FORMATS.md section 1, as cli_load_initial). */
static int check_run(const ft_sweep *sw, const char *file, size_t i, const ft_scene *base,
                     const cli_scene_origin *base_origin, seen_maps *maps, ft_scene *sc)
{
    ft_diag diag;
    if (ft_sweep_scene(sw, i, base, sc, &diag) != FT_OK)
        return cli_report(&diag);
    cli_scene_origin o;
    sweepdir_run_origin(sw, file, i, base_origin, &o);
    if (sc->params.init == FT_INIT_MAP) {
        seen_map *m = NULL;
        int st = see_map(maps, sc->init_map, &o.at[2], &m);
        if (st != 0)
            return st;
        bool bad_w = (o.given & FT_KEY_WIDTH) && sc->params.width != m->width;
        bool bad_h = (o.given & FT_KEY_HEIGHT) && sc->params.height != m->height;
        if (bad_w || bad_h) {
            diag = o.at[bad_w ? 0 : 1];
            diag.code = FT_ERR_RANGE;
            snprintf(diag.text, sizeof diag.text,
                     "%s = %ld disagrees with the map %.300s, which is width %ld x height %ld "
                     "(leave width and height out to take the map's)",
                     bad_w ? "width" : "height",
                     (long)(bad_w ? sc->params.width : sc->params.height), sc->init_map,
                     (long)m->width, (long)m->height);
            return cli_report(&diag);
        }
        sc->params.width = m->width;
        sc->params.height = m->height;
    }
    return cli_exact_guard(&sc->params, NULL, NULL, &o.at[3]);
}

/* The maps' lines of the manifest: "PATH SIZE SUM" each. */
static int maps_text(const seen_maps *maps, char **text)
{
    size_t n = 0;
    FILE *f = open_memstream(text, &n);
    for (size_t k = 0; f != NULL && k < maps->n; k++) {
        const char *path = maps->map[k].path;
        char quoted[4 * PATH_MAX + 8];
        if (ft_text_needs_quotes(path) || strchr(path, ' ') != NULL)
            ft_text_quote(path, quoted, sizeof quoted);
        else
            snprintf(quoted, sizeof quoted, "%s", path);
        fprintf(f, "%s %llu %016llx\n", quoted, (unsigned long long)maps->map[k].file.size,
                (unsigned long long)maps->map[k].file.sum);
    }
    if (f == NULL || fclose(f) != 0) {
        if (f == NULL)
            *text = NULL;
        free(*text);
        *text = NULL;
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    return 0;
}

void sweepdir_inputs_free(sweepdir_inputs *in)
{
    for (size_t k = 0; in->path != NULL && k < in->n; k++)
        free(in->path[k]);
    free(in->path);
    in->path = NULL;
    in->n = 0;
}

/* The inputs: the sweep file, the base scene, the maps (taken from maps). */
static int list_inputs(const ft_sweep *sw, const char *file, seen_maps *maps, sweepdir_inputs *in)
{
    in->n = 0;
    in->path = malloc((2 + maps->n) * sizeof *in->path);
    if (in->path == NULL || (in->path[0] = strdup(file)) == NULL ||
        (in->path[1] = strdup(ft_sweep_base_scene(sw))) == NULL) {
        in->n = in->path != NULL && in->path[0] != NULL;
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    in->n = 2;
    for (size_t k = 0; k < maps->n; k++) {
        in->path[in->n++] = maps->map[k].path;
        maps->map[k].path = NULL;
    }
    return 0;
}

/* The input in (what: its kind) against the file out of its kind owhat:
 * refused if they are one file. */
static int not_written(const char *what, const char *in, const struct stat *is, const char *owhat,
                       const char *out)
{
    struct stat os;
    if (stat(out, &os) != 0 || os.st_dev != is->st_dev || os.st_ino != is->st_ino)
        return 0;
    cli_say("error: %s %s and %s %s are the same file: the input would be overwritten", what, in,
            owhat, out);
    return EXIT_INPUT;
}

/* No input is a file written in the folder out, nor lies in OUT/runs. */
static int check_inputs(const ft_sweep *sw, const char *out, const sweepdir_inputs *in)
{
    static const char *const what[3] = {"the sweep file", "the base scene", "the map"};
    static const char *const names[3] = {"index.csv", "manifest", "lock"};
    static const char *const onames[3] = {"the index", "the manifest", "the lock file"};
    char runs[PATH_MAX + 8], real_runs[PATH_MAX], real[PATH_MAX], path[PATH_MAX + 1100];
    snprintf(runs, sizeof runs, "%s/runs", out);
    bool has_runs = realpath(runs, real_runs) != NULL;
    size_t rlen = has_runs ? strlen(real_runs) : 0;
    int st = 0;
    for (size_t k = 0; k < in->n && st == 0; k++) {
        const char *p = in->path[k], *w = what[k < 2 ? k : 2];
        struct stat is;
        if (p[0] == '\0' || stat(p, &is) != 0)
            continue; /* none, or none any more: nothing to overwrite */
        if (has_runs && realpath(p, real) != NULL && strncmp(real, real_runs, rlen) == 0 &&
            real[rlen] == '/') {
            cli_say("error: %s %s is in the runs folder %s: the input would be overwritten", w, p,
                    runs);
            return EXIT_INPUT;
        }
        for (int f = 0; f < 3 && st == 0; f++) {
            snprintf(path, sizeof path, "%s/%s", out, names[f]);
            st = not_written(w, p, &is, onames[f], path);
        }
        snprintf(path, sizeof path, "%s.lock", out);
        if (st == 0)
            st = not_written(w, p, &is, "the lock file", path);
        for (size_t i = 0; st == 0 && i < ft_sweep_runs(sw); i++)
            for (int e = 0; e < 2 && st == 0; e++) {
                sweepdir_run_path(sw, out, i, e == 0 ? "csv" : "map", path, sizeof path);
                st = not_written(w, p, &is, e == 0 ? "the run's trace" : "the run's map", path);
            }
    }
    return st;
}

int sweepdir_check_runs(const ft_sweep *sw, const char *file, const ft_scene *base,
                        const cli_scene_origin *base_origin, const char *out, char **map_text,
                        sweepdir_inputs *in)
{
    *map_text = NULL;
    ft_scene sc;
    ft_scene_init(&sc);
    seen_maps maps = {NULL, 0, 0};
    sweepdir_inputs mine = {NULL, 0};
    int st = 0;
    for (size_t i = 0; st == 0 && i < ft_sweep_runs(sw); i++)
        st = check_run(sw, file, i, base, base_origin, &maps, &sc);
    ft_scene_clear(&sc);
    if (st == 0)
        st = maps_text(&maps, map_text);
    if (st == 0)
        st = list_inputs(sw, file, &maps, &mine);
    if (st == 0 && out != NULL)
        st = check_inputs(sw, out, &mine);
    if (st == 0 && in != NULL)
        *in = mine;
    else
        sweepdir_inputs_free(&mine);
    for (size_t k = 0; k < maps.n; k++)
        free(maps.map[k].path);
    free(maps.map);
    if (st != 0) {
        free(*map_text);
        *map_text = NULL;
    }
    return st;
}

int sweepdir_check_runs_folder(const char *dir)
{
    char path[PATH_MAX + 8];
    snprintf(path, sizeof path, "%s/runs", dir);
    struct stat st;
    if (lstat(path, &st) != 0 || S_ISDIR(st.st_mode))
        return 0; /* absent (made when needed; its runs missing), or a real folder */
    /* followed, a link would read, or write, another folder's runs */
    cli_say("%s: error: %s: a sweep folder's runs must be a real folder", path,
            S_ISLNK(st.st_mode) ? "a symbolic link" : "not a folder");
    return EXIT_INPUT;
}

/* Whether name is a file that a sweep writes before its first manifest
 * (but index.csv, which is compared): the lock, the runs folder and the
 * temporaries of the index and the manifest. */
static bool early_sweep_file(const char *name)
{
    return strcmp(name, "lock") == 0 || strcmp(name, "runs") == 0 ||
           strncmp(name, "index.csv.tmp.", 14) == 0 || strncmp(name, "manifest.tmp.", 13) == 0;
}

/* Whether dir/index.csv is the index of sw (its size and checksum): 0 yes,
 * 1 no (or not a regular file), else an exit status after the message. */
static int index_differs(const ft_sweep *sw, const char *dir)
{
    char path[PATH_MAX + 16], *want = NULL;
    size_t want_len = 0;
    snprintf(path, sizeof path, "%s/index.csv", dir);
    int st = cli_text_of(write_index, sw, &want, &want_len);
    if (st != 0)
        return st;
    ft_manifest_file now;
    st = sweepdir_file_sum(path, &now) != 0 || now.size != want_len ||
         now.sum != ft_checksum(FT_CHECKSUM_INIT, want, want_len);
    free(want);
    return st;
}

int sweepdir_check_ours(const ft_sweep *sw, const char *dir)
{
    DIR *d = opendir(dir);
    if (d == NULL)
        return 0; /* absent, or not a folder: the folder's own checks say so */
    char foreign[NAME_MAX + 1] = "";
    bool manifest = false, index = false;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        const char *n = e->d_name;
        if (strcmp(n, ".") == 0 || strcmp(n, "..") == 0 || early_sweep_file(n))
            continue;
        manifest |= strcmp(n, "manifest") == 0;
        index |= strcmp(n, "index.csv") == 0;
        if (strcmp(n, "manifest") != 0 && strcmp(n, "index.csv") != 0 &&
            (foreign[0] == '\0' || strcmp(n, foreign) < 0))
            snprintf(foreign, sizeof foreign, "%s", n); /* the first by name */
    }
    closedir(d);
    if (manifest)
        return 0;
    char runs[PATH_MAX + 8];
    snprintf(runs, sizeof runs, "%s/runs", dir);
    int differs = foreign[0] == '\0' && index ? index_differs(sw, dir) : 0;
    if (differs > 1)
        return differs;
    const char *why = foreign[0] != '\0' ? NULL
                      : differs          ? "its index.csv is not this sweep's index"
                      : !index && sweepdir_is_empty(runs) == 0
                          ? "its runs folder holds files, with no index.csv"
                          : "";
    if (why != NULL && why[0] == '\0')
        return 0; /* ours: what a sweep writes before its first manifest */
    if (why == NULL)
        cli_say("%s: error: not empty and not a sweep folder: it has no manifest, and %s is not a "
                "sweep's file; give another --out",
                dir, foreign);
    else
        cli_say("%s: error: not empty and not a sweep folder: it has no manifest, and %s; give "
                "another --out",
                dir, why);
    return EXIT_INPUT;
}

static ft_error parse_manifest(const char *text, size_t len, const char *file, const char *base_dir,
                               void *out, ft_diag *diag)
{
    (void)base_dir;
    return ft_manifest_parse(text, len, file, out, diag);
}

int sweepdir_read_manifest(const char *dir, ft_manifest **m)
{
    *m = NULL;
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/manifest", dir);
    char why[300];
    int fd = cli_open_regular(path, O_NOFOLLOW, NULL, why, sizeof why); /* never a link */
    if (fd < 0 && errno == ENOENT)
        return 0;
    if (fd < 0) {
        int st = cli_errno_status(errno); /* EMFILE: the machine's, 1 */
        cli_say("%s: error: %s", path, why);
        return st;
    }
    close(fd);
    return cli_parse_file(path, (size_t)1 << 30, NULL, parse_manifest, m);
}

/* The line of text (LF-ended lines) whose key (before " = ") is key[0 ..
 * klen), or NULL; *len its length. */
static const char *line_of(const char *text, const char *key, size_t klen, size_t *len)
{
    for (const char *p = text; *p;) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        if (n > klen + 2 && strncmp(p, key, klen) == 0 && strncmp(p + klen, " = ", 3) == 0) {
            *len = n;
            return p;
        }
        p += n + (nl != NULL);
    }
    return NULL;
}

/* The first key whose line differs between texts a and b, said as "(LINE
 * there, LINE now)" into buf; false if they have the same lines. */
bool cli_text_difference(const char *a, const char *b, char *buf, size_t size)
{
    for (int pass = 0; pass < 2; pass++) {
        const char *x = pass == 0 ? a : b, *y = pass == 0 ? b : a;
        for (const char *p = x; *p;) {
            const char *nl = strchr(p, '\n');
            size_t n = nl ? (size_t)(nl - p) : strlen(p);
            const char *eq = strstr(p, " = ");
            size_t klen = eq != NULL && eq < p + n ? (size_t)(eq - p) : n, m = 0;
            const char *q = line_of(y, p, klen, &m);
            if (q == NULL || m != n || strncmp(p, q, n) != 0) {
                char mine[300], other[300];
                snprintf(mine, sizeof mine, "%.*s", (int)(n > 200 ? 200 : n), p);
                if (q != NULL)
                    snprintf(other, sizeof other, "%.*s", (int)(m > 200 ? 200 : m), q);
                else
                    snprintf(other, sizeof other, "no %.*s", (int)(klen > 60 ? 60 : klen), p);
                snprintf(buf, size, "%s there, %s now", pass == 0 ? mine : other,
                         pass == 0 ? other : mine);
                return true;
            }
            p += n + (nl != NULL);
        }
    }
    return false;
}

/* The first map line of now ("PATH SIZE SUM") that there does not have
 * alike, its PATH into path; false if every one has. */
static bool map_difference(const char *there, const char *now, char *path, size_t size,
                           bool *recorded)
{
    for (const char *p = now; *p;) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p), plen = n;
        for (int sp = 0; sp < 2 && plen > 0;) /* PATH: before the last two fields */
            sp += p[--plen] == ' ';
        bool same = false;
        *recorded = false;
        for (const char *q = there; *q && !same;) {
            const char *qn = strchr(q, '\n');
            size_t m = qn ? (size_t)(qn - q) : strlen(q);
            if (m > plen && strncmp(q, p, plen) == 0 && q[plen] == ' ') {
                *recorded = true;
                same = m == n && strncmp(q, p, n) == 0;
            }
            q += m + (qn != NULL);
        }
        if (!same) {
            snprintf(path, size, "%.*s", (int)(plen > 300 ? 300 : plen), p);
            return true;
        }
        p += n + (nl != NULL);
    }
    return false;
}

int sweepdir_check_origin(const char *where, const ft_manifest *m, const char *sweep_text,
                          const char *scene_text, const char *map_text, const char *hint)
{
    char diff[700];
    if (cli_text_difference(ft_manifest_sweep(m), sweep_text, diff, sizeof diff)) {
        cli_say("%s: error: made from another sweep (%s)%s", where, diff, hint);
        return EXIT_INPUT;
    }
    if (cli_text_difference(ft_manifest_scene(m), scene_text, diff, sizeof diff)) {
        cli_say("%s: error: made from another base scene (%s)%s", where, diff, hint);
        return EXIT_INPUT;
    }
    bool recorded = false;
    if (map_text != NULL &&
        map_difference(ft_manifest_maps(m), map_text, diff, sizeof diff, &recorded)) {
        cli_say("%s: error: made from another map %s (%s)%s", where, diff,
                recorded ? "its content changed" : "the manifest does not record it", hint);
        return EXIT_INPUT;
    }
    return 0;
}

/* A run's name's hash, and the run. */
typedef struct name_hash {
    uint64_t h;
    size_t run;
} name_hash;

static int cmp_hash(const void *a, const void *b)
{
    const name_hash *x = a, *y = b;
    return x->h < y->h ? -1 : x->h > y->h;
}

/* Whether name is the name of a run of sw (hashes: every run's, sorted). */
static bool is_run(const ft_sweep *sw, const name_hash *hashes, const char *name)
{
    uint64_t h = ft_checksum(FT_CHECKSUM_INIT, name, strlen(name));
    size_t lo = 0, hi = ft_sweep_runs(sw);
    while (lo < hi) { /* the first of hash h */
        size_t mid = lo + (hi - lo) / 2;
        if (hashes[mid].h < h)
            lo = mid + 1;
        else
            hi = mid;
    }
    char mine[FT_SWEEP_NAME_MAX + 1];
    for (; lo < ft_sweep_runs(sw) && hashes[lo].h == h; lo++) {
        ft_sweep_name(sw, hashes[lo].run, mine, sizeof mine);
        if (strcmp(mine, name) == 0)
            return true;
    }
    return false;
}

int sweepdir_check_listed(const char *dir, const ft_manifest *m, const ft_sweep *sw)
{
    size_t n = ft_sweep_runs(sw);
    name_hash *hashes = malloc((n ? n : 1) * sizeof *hashes);
    if (hashes == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    char name[FT_SWEEP_NAME_MAX + 1];
    for (size_t i = 0; i < n; i++) {
        ft_sweep_name(sw, i, name, sizeof name);
        hashes[i].h = ft_checksum(FT_CHECKSUM_INIT, name, strlen(name));
        hashes[i].run = i;
    }
    qsort(hashes, n, sizeof *hashes, cmp_hash);
    const ft_manifest_run *first = NULL; /* the first line of a stranger */
    for (size_t k = 0; k < ft_manifest_runs(m); k++) {
        const ft_manifest_run *e = ft_manifest_run_at(m, k);
        if ((first == NULL || e->line < first->line) && !is_run(sw, hashes, e->name))
            first = e;
    }
    free(hashes);
    if (first != NULL) {
        cli_say("%s/manifest:%zu:5: error: run %s is not a run of the sweep: the manifest lists "
                "the runs of its sweep only",
                dir, first->line, first->name);
        return EXIT_INPUT;
    }
    return 0;
}

/* sweepdir_file_sum, following links or not. */
static int file_sum(const char *path, bool follow, ft_manifest_file *f)
{
    /* a sweep folder's files are regular files: never a link followed, a
     * FIFO opened without blocking and refused */
    int fd = cli_open_regular(path, follow ? 0 : O_NOFOLLOW, NULL, NULL, 0);
    if (fd < 0)
        return errno == EISDIR || errno == EINVAL ? -2 : -1;
    f->size = 0;
    f->sum = FT_CHECKSUM_INIT;
    char buf[65536];
    for (;;) {
        ssize_t n = read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0) {
            int saved = errno;
            close(fd);
            errno = saved;
            return -1;
        }
        if (n == 0)
            break;
        f->size += (uint64_t)n;
        f->sum = ft_checksum(f->sum, buf, (size_t)n);
    }
    close(fd);
    return 0;
}

int sweepdir_file_sum(const char *path, ft_manifest_file *f) { return file_sum(path, false, f); }

/* Whether the file at path matches f; why if not. */
static bool file_ok(const char *path, const char *what, const ft_manifest_file *f, char *why,
                    size_t size)
{
    ft_manifest_file now;
    int got = sweepdir_file_sum(path, &now);
    if (got != 0) {
        snprintf(why, size, "its %s %s", what,
                 got == -2         ? "is not a regular file"
                 : errno == ENOENT ? "is missing"
                                   : strerror(errno));
        return false;
    }
    if (now.size != f->size) {
        snprintf(why, size, "its %s has %llu bytes, the manifest says %llu", what,
                 (unsigned long long)now.size, (unsigned long long)f->size);
        return false;
    }
    if (now.sum != f->sum) {
        snprintf(why, size, "its %s differs from the manifest (checksum %016llx, not %016llx)",
                 what, (unsigned long long)now.sum, (unsigned long long)f->sum);
        return false;
    }
    return true;
}

bool sweepdir_run_ok(const ft_sweep *sw, const char *dir, size_t i, const ft_manifest_run *entry,
                     char *why, size_t size)
{
    why[0] = '\0';
    if (entry == NULL)
        return false;
    char path[PATH_MAX + 1100];
    sweepdir_run_path(sw, dir, i, "csv", path, sizeof path);
    if (!file_ok(path, "trace", &entry->trace, why, size))
        return false;
    if (ft_sweep_maps(sw) && !entry->has_map) {
        snprintf(why, size, "the manifest lists no map");
        return false;
    }
    sweepdir_run_path(sw, dir, i, "map", path, sizeof path);
    return !ft_sweep_maps(sw) || file_ok(path, "map", &entry->map, why, size);
}

int sweepdir_run_entry(const ft_sweep *sw, const char *dir, size_t i, ft_manifest_run *entry,
                       char *name, size_t name_size, char *why, size_t size)
{
    memset(entry, 0, sizeof *entry);
    ft_sweep_name(sw, i, name, name_size);
    entry->name = name;
    char path[PATH_MAX + 1100];
    sweepdir_run_path(sw, dir, i, "csv", path, sizeof path);
    int got = sweepdir_file_sum(path, &entry->trace);
    if (got != 0) {
        snprintf(why, size, "%s: %s", path, got == -2 ? "not a regular file" : strerror(errno));
        return -1;
    }
    if (ft_sweep_maps(sw)) {
        entry->has_map = 1;
        sweepdir_run_path(sw, dir, i, "map", path, sizeof path);
        if ((got = sweepdir_file_sum(path, &entry->map)) != 0) {
            snprintf(why, size, "%s: %s", path, got == -2 ? "not a regular file" : strerror(errno));
            return -1;
        }
    }
    return 0;
}

/* The manifest, written to f. */
static ft_error manifest_to(FILE *f, const ft_sweep *sw, const char *const *texts,
                            ft_manifest_file index, const ft_manifest_run *entry, const bool *ok)
{
    ft_error err = ft_manifest_write_head(texts[0], texts[1], texts[2], index, f);
    for (size_t i = 0; i < ft_sweep_runs(sw) && err == FT_OK; i++) {
        if (!ok[i])
            continue;
        ft_manifest_run e = entry[i];
        char name[FT_SWEEP_NAME_MAX + 1];
        ft_sweep_name(sw, i, name, sizeof name);
        e.name = name;
        err = ft_manifest_write_run(&e, f);
    }
    return err;
}

int sweepdir_write_manifest(const ft_sweep *sw, const char *dir, const char *const *texts,
                            ft_manifest_file index, const ft_manifest_run *entry, const bool *ok)
{
    cli_output o;
    int st = cli_output_open_in(&o, dir, "manifest", "the manifest");
    if (st != 0)
        return st;
    (void)manifest_to(o.f, sw, texts, index, entry, ok);
    return cli_output_close(&o, true);
}

int sweepdir_manifest_text(const ft_sweep *sw, const char *const *texts, ft_manifest_file index,
                           const ft_manifest_run *entry, const bool *ok, char **text, size_t *len)
{
    *text = NULL;
    FILE *f = open_memstream(text, len);
    ft_error err = f ? manifest_to(f, sw, texts, index, entry, ok) : FT_ERR_NOMEM;
    if (f == NULL || fclose(f) != 0 || err != FT_OK) {
        free(*text);
        *text = NULL;
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    return 0;
}

int sweepdir_append_run(const char *dir, const ft_manifest_run *entry)
{
    char path[PATH_MAX + 16], line[FT_SWEEP_NAME_MAX + 200];
    snprintf(path, sizeof path, "%s/manifest", dir);
    FILE *mem = fmemopen(line, sizeof line, "w");
    if (mem == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    (void)ft_manifest_write_run(entry, mem);
    long n = ftell(mem);
    fclose(mem);
    int fd = open(path, O_WRONLY | O_APPEND | O_CLOEXEC);
    ssize_t w = fd >= 0 ? write(fd, line, (size_t)n) : -1;
    int saved = errno;
    if (fd >= 0 && close(fd) != 0 && w == n) {
        saved = errno;
        w = -1;
    }
    if (w != n) {
        cli_say("%s: error: write failed: %s", path, strerror(w < 0 ? saved : ENOSPC));
        return EXIT_RUNTIME;
    }
    return 0;
}

/* --------------------------------------------- folders built aside */

#define TEMP_MARKER CLI_TEMP_MARKER

/* Removes the entry name of the folder parent and, if it is a folder (a
 * real one: links are unlinked, never followed), what it holds, depth
 * levels down at most. */
static void remove_at(int parent, const char *name, int depth)
{
    int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOTDIR || errno == ELOOP)
            (void)unlinkat(parent, name, 0); /* a file, or a link itself */
        return;
    }
    DIR *d = depth > 0 ? fdopendir(fd) : NULL;
    if (d == NULL) {
        close(fd);
        (void)unlinkat(parent, name, AT_REMOVEDIR);
        return;
    }
    /* the marker of a temporary folder last: one removed half way is still
     * recognised as one */
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0 &&
            strcmp(e->d_name, TEMP_MARKER) != 0)
            remove_at(dirfd(d), e->d_name, depth - 1);
    (void)unlinkat(dirfd(d), TEMP_MARKER, 0);
    closedir(d);
    (void)unlinkat(parent, name, AT_REMOVEDIR);
}

void sweepdir_remove_folder(const char *path)
{
    remove_at(AT_FDCWD, path, 4);
    cli_forget_temporary_folder(path);
}

int sweepdir_is_empty(const char *path)
{
    DIR *d = opendir(path);
    if (d == NULL)
        return errno == ENOENT ? -1 : 0;
    struct dirent *e;
    int empty = 1;
    while (empty && (e = readdir(d)) != NULL)
        empty = strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0;
    closedir(d);
    return empty;
}

/* Whether name (an entry of a folder) is a temporary folder's name of out's
 * base name base: BASE.tmp.PID@HOST.XXXXXX, this host's, whose PID no
 * longer runs. */
static bool dead_temporary_name(const char *name, const char *base)
{
    char host[64];
    cli_host_tag(host, sizeof host);
    size_t blen = strlen(base), hlen = strlen(host);
    if (strncmp(name, base, blen) != 0 || strncmp(name + blen, ".tmp.", 5) != 0)
        return false;
    const char *p = name + blen + 5, *at = strchr(p, '@');
    uint64_t pid = 0;
    size_t stop = 0;
    if (at == NULL || ft_number_uint(p, (size_t)(at - p), &pid, &stop) != FT_NUMBER_OK ||
        pid == 0 || pid > INT_MAX || strncmp(at + 1, host, hlen) != 0 || at[1 + hlen] != '.' ||
        strlen(at + 2 + hlen) != 6)
        return false;
    for (const char *x = at + 2 + hlen; *x; x++)
        if (!((*x >= 'a' && *x <= 'z') || (*x >= 'A' && *x <= 'Z') || (*x >= '0' && *x <= '9')))
            return false;
    return (pid_t)pid != getpid() && kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

/* Whether the folder path (real) is, or holds, one of the inputs. */
static bool holds_input(const char *path, const char *const *inputs, size_t n)
{
    char real[PATH_MAX], in[PATH_MAX];
    if (realpath(path, real) == NULL)
        return true; /* in doubt, kept */
    size_t len = strlen(real);
    for (size_t k = 0; k < n; k++)
        if (inputs[k] != NULL && realpath(inputs[k], in) != NULL && strncmp(in, real, len) == 0 &&
            (in[len] == '\0' || in[len] == '/'))
            return true;
    return false;
}

/* Removes the temporary folders beside out that processes of this host
 * left when they died (a SIGKILL): only real folders (never through a
 * link) with the name of one and the marker inside, or empty, that are
 * not among, and do not hold, the inputs. */
static void remove_dead_temporaries(const char *out, const char *const *inputs, size_t n)
{
    char dir[PATH_MAX];
    cli_dirname(out, dir, sizeof dir);
    const char *slash = strrchr(out, '/');
    const char *base = slash ? slash + 1 : out;
    DIR *d = opendir(dir);
    if (d == NULL)
        return;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        struct stat st, mk;
        if (!dead_temporary_name(e->d_name, base) ||
            fstatat(dirfd(d), e->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISDIR(st.st_mode))
            continue;
        char p[PATH_MAX], marker[PATH_MAX];
        if (snprintf(p, sizeof p, "%s/%s", dir, e->d_name) >= (int)sizeof p ||
            snprintf(marker, sizeof marker, "%s/%s", p, TEMP_MARKER) >= (int)sizeof marker ||
            holds_input(p, inputs, n))
            continue;
        if (lstat(marker, &mk) == 0 && S_ISREG(mk.st_mode))
            sweepdir_remove_folder(p);
        else
            (void)rmdir(p); /* killed before its marker was made: empty */
    }
    closedir(d);
}

/* Creates the marker file inside the folder path. */
static int put_marker(const char *path)
{
    char marker[PATH_MAX];
    if (snprintf(marker, sizeof marker, "%s/%s", path, TEMP_MARKER) >= (int)sizeof marker) {
        errno = ENAMETOOLONG;
        return -1;
    }
    int fd = open(marker, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0)
        return -1;
    close(fd);
    return 0;
}

/* A fresh temporary name beside out, OUT.tmp.PID@HOST.XXXXXX, made a folder
 * by mkdtemp: 0 or -1 (errno). */
static int make_temp_dir(const char *out, char *tmp, size_t size)
{
    if (cli_temp_name(out, strlen(out), tmp, size) != 0)
        return -1;
    return mkdtemp(tmp) != NULL ? 0 : -1;
}

int sweepdir_temp_folder(const char *out, const char *const *inputs, size_t n_inputs, char *tmp,
                         size_t size)
{
    char dir[PATH_MAX];
    cli_dirname(out, dir, sizeof dir);
    /* the temporaries of processes that died (their lock is ours now) */
    remove_dead_temporaries(out, inputs, n_inputs);
    if (make_temp_dir(out, tmp, size) != 0) {
        int saved = errno;
        tmp[0] = '\0';
        struct stat st;
        if (saved == ENOENT && stat(dir, &st) != 0)
            cli_say("%s: error: cannot create: the directory %s does not exist", out, dir);
        else
            cli_say("%s: error: cannot create a folder beside it: %s", out, strerror(saved));
        return cli_errno_status(saved);
    }
    cli_remember_temporary_folder(tmp); /* removed by a signal that ends the program */
    if (put_marker(tmp) != 0) {
        int saved = errno;
        (void)rmdir(tmp);
        cli_forget_temporary_folder(tmp);
        cli_say("%s: error: cannot create a folder beside it: %s", out, strerror(saved));
        return cli_errno_status(saved);
    }
    mode_t mask = umask(0);
    umask(mask);
    (void)chmod(tmp, 0777 & ~mask);
    return 0;
}

/* Removes the folder old (out's earlier content, moved aside), marked
 * first so that an attempt killed meanwhile leaves it to the next. */
static void remove_old(const char *old)
{
    (void)put_marker(old);
    sweepdir_remove_folder(old);
}

void sweepdir_unmark_folder(const char *tmp)
{
    char marker[PATH_MAX];
    if (snprintf(marker, sizeof marker, "%s/%s", tmp, TEMP_MARKER) < (int)sizeof marker)
        (void)unlink(marker);
}

/* Whether a regular file under folder (depth at most 4) is held by
 * another process (a live run's trace, a checkpoint whose FILE.lock is
 * held): 0, or EXIT_RUNTIME after cli_output_in_use's message.  The
 * folder that replaces it whole would cut that run off (FORMATS.md
 * section 6, "Locks"). */
static int folder_in_use(const char *folder, int depth)
{
    DIR *d = depth <= 4 ? opendir(folder) : NULL;
    struct dirent *de;
    int st = 0;
    while (st == 0 && d != NULL && (de = readdir(d)) != NULL) {
        if (strcmp(de->d_name, ".") == 0 || strcmp(de->d_name, "..") == 0)
            continue;
        char path[PATH_MAX];
        struct stat ls;
        if (snprintf(path, sizeof path, "%s/%s", folder, de->d_name) >= (int)sizeof path ||
            lstat(path, &ls) != 0)
            continue;
        if (S_ISDIR(ls.st_mode))
            st = folder_in_use(path, depth + 1);
        else if (S_ISREG(ls.st_mode))
            st = cli_output_in_use(path, path);
    }
    if (d != NULL)
        closedir(d);
    return st;
}

static int install_folder(const char *tmp, const char *out)
{
    sweepdir_unmark_folder(tmp); /* not part of the result */
    int busy = folder_in_use(out, 0);
    if (busy != 0) {
        sweepdir_remove_folder(tmp);
        return busy;
    }
    if (rename(tmp, out) == 0) /* out absent, or an empty folder */
        return 0;
    if (errno != ENOTEMPTY && errno != EEXIST) {
        cli_say("%s: error: cannot rename the finished folder into place: %s", out,
                strerror(errno));
        sweepdir_remove_folder(tmp);
        return EXIT_RUNTIME;
    }
    /* out holds an earlier result: swapped whole, then removed */
    if (renameat2(AT_FDCWD, tmp, AT_FDCWD, out, RENAME_EXCHANGE) == 0) {
        remove_old(tmp);
        return 0;
    }
    char old[PATH_MAX + 64];
    int made = make_temp_dir(out, old, sizeof old); /* a name the next attempt removes */
    if (made == 0)
        (void)rmdir(old);
    if (made != 0 || rename(out, old) != 0) {
        cli_say("%s: error: cannot rename the finished folder into place: %s", out,
                strerror(errno));
        sweepdir_remove_folder(tmp);
        return EXIT_RUNTIME;
    }
    if (rename(tmp, out) != 0) {
        int saved = errno;
        (void)rename(old, out);
        cli_say("%s: error: cannot rename the finished folder into place: %s", out,
                strerror(saved));
        sweepdir_remove_folder(tmp);
        return EXIT_RUNTIME;
    }
    remove_old(old);
    return 0;
}

int sweepdir_install_folder(const char *tmp, const char *out)
{
    int st = install_folder(tmp, out);
    cli_forget_temporary_folder(tmp); /* renamed, or removed */
    return st;
}

/* The folder path p in place: its repeated slashes made one, its
 * trailing slashes and "/." dropped ("/" and "." stay), so that OUT.lock
 * and OUT.tmp.* lie beside the folder itself. */
static void normalise_folder(char *p)
{
    size_t n = 0;
    for (size_t i = 0; p[i] != '\0'; i++)
        if (p[i] != '/' || n == 0 || p[n - 1] != '/')
            p[n++] = p[i];
    p[n] = '\0';
    for (;;) {
        if (n > 1 && p[n - 1] == '/')
            p[--n] = '\0'; /* OUT/ is OUT */
        else if (n >= 2 && p[n - 1] == '.' && p[n - 2] == '/')
            p[n = n == 2 ? 1 : n - 2] = '\0'; /* OUT/. is OUT, /. is / */
        else
            break;
    }
}

/* The path a symbolic link at cur points to, joined to cur's folder, into
 * next; normalised (normalise_folder). */
static void link_next(const char *cur, const char *link, char *next, size_t size)
{
    char dir[PATH_MAX];
    cli_dirname(cur, dir, sizeof dir);
    bool here = link[0] == '/' || strcmp(dir, ".") == 0;
    snprintf(next, size, "%s%s%s", here ? "" : dir, here ? "" : "/", link);
    normalise_folder(next);
}

int sweepdir_out_folder(const char *given, char *out, size_t size)
{
    char cur[PATH_MAX], link[PATH_MAX], next[2 * PATH_MAX], dir[PATH_MAX], real[PATH_MAX];
    if (snprintf(cur, sizeof cur, "%s", given) >= (int)sizeof cur) {
        cli_say("%s: error: path too long", given);
        return EXIT_INPUT;
    }
    normalise_folder(cur); /* OUT/, OUT/. and OUT//, as OUT */
    for (int hops = 0; hops <= 40; hops++) {
        struct stat st;
        if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode)) {
            if (snprintf(out, size, "%s", cur) >= (int)size) {
                cli_say("%s: error: path too long", given);
                return EXIT_INPUT;
            }
            return 0; /* absent, or not a link: the folder itself */
        }
        ssize_t n = readlink(cur, link, sizeof link - 1);
        if (n < 0) {
            cli_say("%s: error: cannot read the symbolic link: %s", given, strerror(errno));
            return EXIT_INPUT;
        }
        link[n] = '\0';
        link_next(cur, link, next, sizeof next);
        cli_dirname(next, dir, sizeof dir);
        if (realpath(dir, real) == NULL) {
            cli_say("%s: error: a symbolic link to %s, whose folder %s does not exist", given, link,
                    dir);
            return EXIT_INPUT;
        }
        if (strlen(next) >= sizeof cur) {
            cli_say("%s: error: the target of the symbolic link is longer than %d bytes", given,
                    PATH_MAX - 1);
            return EXIT_INPUT;
        }
        memcpy(cur, next, strlen(next) + 1); /* the length was checked above */
    }
    cli_say("%s: error: too many levels of symbolic links", given);
    return EXIT_INPUT;
}
