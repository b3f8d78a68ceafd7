/* cli_util.c - what the frictris program's commands share (cli_util.h).
 *
 * Output files are written through a temporary file in the same directory
 * and renamed into place only when complete, so that a failed run never
 * leaves a truncated file where a good one stood; a signal that ends the
 * program removes the temporaries it left. */
#include "cli_util.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>


/* Largest map file read (a map of FT_MAX_SITES sites is about 2 bytes a site). */
#define MAP_MAX_BYTES ((size_t)64 << 20)

/* Writes "frictris: " and the message as one line on stderr.  A control
 * character (one that came with a file name or a --set argument, e.g. a
 * newline or a tab) is shown as \xNN, so that every message stays one
 * line of visible text. */
void cli_say_v(const char *fmt, va_list ap)
{
    char small[2048];
    va_list copy;
    va_copy(copy, ap);
    int need = vsnprintf(small, sizeof small, fmt, copy);
    va_end(copy);
    char *msg = small;
    if (need >= (int)sizeof small && (msg = malloc((size_t)need + 1)) != NULL)
        vsnprintf(msg, (size_t)need + 1, fmt, ap);
    if (msg == NULL)
        msg = small; /* no memory: the message cut short */
    fputs("frictris: ", stderr);
    for (const unsigned char *c = (const unsigned char *)msg; *c; c++) {
        if (*c < 0x20 || *c == 0x7f)
            fprintf(stderr, "\\x%02x", (unsigned)*c);
        else
            fputc(*c, stderr);
    }
    fputc('\n', stderr);
    if (msg != small)
        free(msg);
}

void cli_say(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cli_say_v(fmt, ap);
    va_end(ap);
}

/* A usage error: one line, "frictris: error: TEXT (see frictris --help)". */
int cli_usage_error(const char *fmt, ...)
{
    char text[1200];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    cli_say("error: %s (see frictris --help)", text);
    return EXIT_INPUT;
}

int cli_report(const ft_diag *diag)
{
    char buf[1200];
    ft_diag_format(diag, buf, sizeof buf);
    cli_say("%s", buf);
    return ft_error_exit_status(diag->code);
}

/* ------------------------------------------------------------ input */

/* Reports that the file at path cannot be read: "PATH: error: WHY", or,
 * for a file that another names (a scene's init = map:PATH), at the place
 * that names it: "REF: error: the map PATH: WHY". */
static void cli_read_failed(const ft_diag *ref, const char *path, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void cli_read_failed(const ft_diag *ref, const char *path, const char *fmt, ...)
{
    char why[600];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, sizeof why, fmt, ap);
    va_end(ap);
    if (ref == NULL || ref->file[0] == '\0') {
        cli_say("%s: error: %s", path, why);
        return;
    }
    ft_diag diag = *ref;
    snprintf(diag.text, sizeof diag.text, "the map %.300s: %.200s", path, why);
    char buf[1200];
    ft_diag_format(&diag, buf, sizeof buf);
    cli_say("%s", buf);
}

/* Reads a whole file of at most cap bytes into a NUL-terminated buffer.
 * ref (may be NULL): where the file is named, for the messages. */
int cli_read_file(const char *path, size_t cap, const ft_diag *ref, char **out, size_t *len)
{
    struct stat st;
    *out = NULL;
    if (stat(path, &st) != 0) {
        cli_read_failed(ref, path, "cannot read: %s", strerror(errno));
        return EXIT_INPUT;
    }
    if (S_ISDIR(st.st_mode)) {
        cli_read_failed(ref, path, "is a directory, not a file");
        return EXIT_INPUT;
    }
    FILE *f = fopen(path, "rb");
    if (f == NULL) {
        cli_read_failed(ref, path, "cannot read: %s", strerror(errno));
        return EXIT_INPUT;
    }
    size_t size = 0, alloc = 65536;
    char *buf = malloc(alloc + 1);
    int status = 0;
    while (buf != NULL) {
        if (size == alloc) {
            if (alloc > cap) {
                cli_read_failed(ref, path, "file larger than %zu bytes", cap);
                status = EXIT_INPUT;
                break;
            }
            char *bigger = realloc(buf, alloc * 2 + 1);
            if (bigger == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = bigger;
            alloc *= 2;
        }
        size_t got = fread(buf + size, 1, alloc - size, f);
        size += got;
        if (got == 0) {
            if (ferror(f)) {
                cli_read_failed(ref, path, "cannot read: %s", strerror(errno));
                status = EXIT_INPUT;
            }
            break;
        }
    }
    fclose(f);
    if (buf == NULL) {
        cli_read_failed(ref, path, "out of memory");
        return EXIT_RUNTIME;
    }
    if (status == 0 && size > cap) {
        cli_read_failed(ref, path, "file larger than %zu bytes", cap);
        status = EXIT_INPUT;
    }
    if (status != 0) {
        free(buf);
        return status;
    }
    buf[size] = '\0';
    *out = buf;
    *len = size;
    return 0;
}

/* Reads and parses a map; ref (may be NULL): where the map is named. */
int cli_load_map(const char *path, const ft_diag *ref, ft_config **cfg)
{
    char *text = NULL;
    size_t len = 0;
    int status = cli_read_file(path, MAP_MAX_BYTES, ref, &text, &len);
    if (status != 0)
        return status;
    ft_diag diag;
    ft_error err = ft_map_parse(text, len, path, cfg, &diag);
    free(text);
    return err == FT_OK ? 0 : cli_report(&diag);
}

/* ----------------------------------------------------------- output */

/* Temporaries not yet renamed or removed, so that a run killed by a signal
 * (Ctrl-C, kill, a closed pipe) removes them instead of leaving *.tmp.*
 * files behind.  The one piece of global state: it belongs to the process,
 * like its signal handlers. */
#define MAX_PENDING 8
static char pending[MAX_PENDING][PATH_MAX + 32];
static volatile sig_atomic_t n_pending = 0;

static void cli_remember_temporary(const char *tmp)
{
    if (n_pending < MAX_PENDING) {
        snprintf(pending[n_pending], sizeof pending[0], "%s", tmp);
        n_pending++;
    }
}

static void cli_forget_temporary(const char *tmp)
{
    for (int i = 0; i < n_pending; i++)
        if (strcmp(pending[i], tmp) == 0) {
            if (i != n_pending - 1)
                memcpy(pending[i], pending[n_pending - 1], sizeof pending[0]);
            n_pending--;
            return;
        }
}

static void remove_temporaries_and_die(int sig)
{
    for (int i = 0; i < n_pending; i++)
        (void)unlink(pending[i]); /* async-signal-safe */
    signal(sig, SIG_DFL);
    raise(sig);
}

void cli_install_signal_cleanup(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction sa;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = remove_temporaries_and_die;
        sigemptyset(&sa.sa_mask);
        (void)sigaction(sigs[i], &sa, NULL);
    }
}



/* Opens o for path (NULL: stdout), given with option (e.g. "--trace", for
 * messages). */
int cli_output_open(cli_output *o, const char *path, const char *option)
{
    memset(o, 0, sizeof *o);
    if (path != NULL) {
        snprintf(o->path_copy, sizeof o->path_copy, "%s", path);
        path = o->path_copy;
    }
    o->path = path;
    struct stat lst;
    if (path != NULL && lstat(path, &lst) == 0 && S_ISLNK(lst.st_mode) &&
        realpath(path, o->target) != NULL)
        path = o->target; /* write through the link: replace what it points to */
    if (path == NULL || strcmp(path, "-") == 0) {
        o->path = NULL;
        o->f = stdout;
        return 0;
    }
    if (path[0] == '\0')
        return cli_usage_error("option '%s' needs a file name, not an empty string",
                           option ? option : "output");
    struct stat st;
    bool exists = stat(path, &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) {
        cli_say("%s: error: is a directory, not a file", path);
        return EXIT_INPUT;
    }
    if (exists && !S_ISREG(st.st_mode)) {
        /* A device or a pipe: there is nothing to replace atomically. */
        o->f = fopen(path, "wb");
    } else {
        int k = snprintf(o->tmp, sizeof o->tmp, "%s.tmp.XXXXXX", path);
        if (k < 0 || (size_t)k >= sizeof o->tmp) {
            cli_say("%s: error: path too long", path);
            return EXIT_INPUT;
        }
        int fd = mkstemp(o->tmp);
        if (fd >= 0) {
            cli_remember_temporary(o->tmp);
            /* mkstemp creates the file 0600; give the result the mode fopen
             * would (0666 less the umask), or keep the mode of the file it
             * replaces. */
            mode_t mask = umask(0);
            umask(mask);
            (void)fchmod(fd, exists ? (st.st_mode & 07777) : (0666 & ~mask));
        }
        o->f = fd >= 0 ? fdopen(fd, "wb") : NULL;
        if (fd >= 0 && o->f == NULL) {
            close(fd);
            unlink(o->tmp);
            cli_forget_temporary(o->tmp);
        }
    }
    if (o->f == NULL) {
        int saved = errno;
        char dir[PATH_MAX];
        struct stat dst;
        cli_dirname(path, dir, sizeof dir);
        if (exists && S_ISREG(st.st_mode))
            cli_say("%s: error: cannot create a temporary file beside it (to replace it when "
                "complete): %s", path, strerror(saved));
        else if (saved == ENOENT && stat(dir, &dst) != 0)
            cli_say("%s: error: cannot create: the directory %s does not exist", path, dir);
        else
            cli_say("%s: error: cannot create: %s", path, strerror(saved));
        o->tmp[0] = '\0';
        return EXIT_INPUT;
    }
    return 0;
}

/* Finishes writing o: flushes and (for a file) closes it.  Returns 0, or
 * EXIT_RUNTIME after reporting a write error.  Nothing is renamed yet. */
int cli_output_finish(cli_output *o)
{
    const char *name = o->path ? o->path : "standard output";
    errno = 0;
    int bad = fflush(o->f) != 0 || ferror(o->f);
    int saved = errno;
    if (o->path != NULL)
        bad |= fclose(o->f) != 0;
    o->f = NULL;
    if (bad)
        cli_say("%s: error: write failed: %s", name, strerror(saved ? saved : EIO));
    return bad ? EXIT_RUNTIME : 0;
}

/* Second step after cli_output_finish: keep = true renames a temporary into
 * place, false discards it. */
int cli_output_commit(cli_output *o, bool keep)
{
    if (o->tmp[0] == '\0')
        return 0;
    int status = 0;
    if (!keep) {
        unlink(o->tmp);
    } else if (rename(o->tmp, o->target[0] ? o->target : o->path) != 0) {
        cli_say("%s: error: cannot rename the finished output into place: %s", o->path,
            strerror(errno));
        unlink(o->tmp);
        status = EXIT_RUNTIME;
    }
    cli_forget_temporary(o->tmp);
    return status;
}

/* Closes o.  keep = true: the run finished, so a temporary is renamed into
 * place; false: it is discarded.  A write error is always reported, and its
 * temporary discarded. */
int cli_output_close(cli_output *o, bool keep)
{
    int bad = cli_output_finish(o);
    int renamed = cli_output_commit(o, keep && bad == 0);
    return bad ? bad : renamed;
}

/* ------------------------------------------------------------ scenes */

void cli_dirname(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/');
    if (slash == NULL)
        snprintf(dir, size, ".");
    else if (slash == path)
        snprintf(dir, size, "/");
    else
        snprintf(dir, size, "%.*s", (int)(slash - path), path);
}

/* Where the scene's width, height and init were set (file "" if not set):
 * a FILE:LINE:COLUMN of the scene file or a --set argument, for the
 * messages about the map of init = map:PATH and the box it defines. */

/* Finds the line of a scene file that sets key and the column of its value
 * (the file has been parsed, so its syntax is known to be right and the key
 * is there at most once). */
static void cli_locate_key(const char *text, size_t len, const char *key, const char *file,
                       ft_diag *at)
{
    size_t klen = strlen(key), pos = 0, line = 0;
    while (pos < len) {
        line++;
        const char *ln = text + pos;
        const char *nl = memchr(ln, '\n', len - pos);
        size_t ll = nl ? (size_t)(nl - ln) : len - pos;
        pos += ll + 1;
        size_t i = 0;
        while (i < ll && ln[i] == ' ')
            i++;
        if (ll - i <= klen || memcmp(ln + i, key, klen) != 0)
            continue;
        size_t v = i + klen;
        while (v < ll && ln[v] == ' ')
            v++;
        if (v == ll || ln[v] != '=')
            continue; /* a longer key, e.g. "widthx" */
        for (v++; v < ll && ln[v] == ' '; v++)
            ;
        snprintf(at->file, sizeof at->file, "%s", file);
        at->line = line;
        at->column = v + 1;
        return;
    }
}

int cli_load_scene(const char *path, ft_scene *scene, cli_scene_origin *origin)
{
    ft_scene_default(scene);
    memset(origin, 0, sizeof *origin);
    if (path == NULL)
        return 0; /* the embedded default scene */
    char *text = NULL;
    size_t len = 0;
    int status = cli_read_file(path, FT_SCENE_MAX_BYTES, NULL, &text, &len);
    if (status != 0)
        return status;
    char dir[FT_PATH_MAX];
    cli_dirname(path, dir, sizeof dir);
    ft_diag diag;
    ft_error err = ft_scene_parse(scene, text, len, path, dir, &diag);
    if (err == FT_OK && (scene->given & FT_KEY_WIDTH))
        cli_locate_key(text, len, "width", path, &origin->at[0]);
    if (err == FT_OK && (scene->given & FT_KEY_HEIGHT))
        cli_locate_key(text, len, "height", path, &origin->at[1]);
    if (err == FT_OK && (scene->given & FT_KEY_INIT))
        cli_locate_key(text, len, "init", path, &origin->at[2]);
    free(text);
    return err == FT_OK ? 0 : cli_report(&diag);
}

/* For init = map: reads the map, checks that a width or height the scene
 * sets agrees with it, and takes the box from it (the map defines the box,
 * spec/FORMATS.md section 1).  *initial is NULL for the other inits. */
int cli_load_initial(ft_scene *scene, const cli_scene_origin *origin, ft_config **initial)
{
    *initial = NULL;
    if (scene->init != FT_INIT_MAP)
        return 0;
    int status = cli_load_map(scene->init_map, &origin->at[2], initial);
    if (status != 0)
        return status;
    int32_t w = ft_config_width(*initial), h = ft_config_height(*initial);
    bool bad_w = (scene->given & FT_KEY_WIDTH) && scene->width != w;
    bool bad_h = (scene->given & FT_KEY_HEIGHT) && scene->height != h;
    if (bad_w || bad_h) {
        /* reported where the scene sets the value that disagrees */
        ft_diag diag = origin->at[bad_w ? 0 : 1];
        diag.code = FT_ERR_RANGE;
        snprintf(diag.text, sizeof diag.text,
                 "%s = %ld disagrees with the map %.300s, which is width %ld x height %ld "
                 "(leave width and height out to take the map's)", bad_w ? "width" : "height",
                 (long)(bad_w ? scene->width : scene->height), scene->init_map, (long)w,
                 (long)h);
        ft_config_free(*initial);
        *initial = NULL;
        return cli_report(&diag);
    }
    scene->width = w;
    scene->height = h;
    return 0;
}

/* ------------------------------------------------------------ options */


/* The cli_options that take a value, and where cli_parse_options stores it. */
static const char *const option_names[] = {"set",   "trace", "final-map", "final-loads",
                                           "draws", "map",   "loads",     "vectors"};
#define N_OPTIONS (sizeof option_names / sizeof option_names[0])

static const char **cli_option_slot(cli_options *op, size_t k)
{
    const char **slots[N_OPTIONS] = {NULL,       &op->trace, &op->final_map, &op->final_loads,
                                     &op->draws, &op->map,   &op->loads,     &op->vectors};
    return slots[k];
}

/* "set" -> "set"; "set trace" -> "set, --trace": the cli_options a command takes,
 * for messages. */
static const char *cli_allowed_list(const char *allowed)
{
    static char buf[160];
    size_t n = 0;
    for (const char *p = allowed; *p && n + 4 < sizeof buf; p++) {
        if (*p == ' ') {
            memcpy(buf + n, ", --", 4);
            n += 4;
        } else {
            buf[n++] = *p;
        }
    }
    buf[n] = '\0';
    return buf;
}

/* Parses argv[first..]: one optional positional argument and the cli_options
 * named in allowed (space-separated words of option_names). */
int cli_parse_options(int argc, char **argv, int first, const char *allowed, cli_options *op)
{
    memset(op, 0, sizeof *op);
    for (int i = first; i < argc; i++) {
        const char *a = argv[i];
        const char *name = NULL, *value = NULL;
        if (strncmp(a, "--", 2) == 0 && a[2] != '\0') {
            name = a + 2;
            const char *eq = strchr(name, '=');
            size_t nlen = eq ? (size_t)(eq - name) : strlen(name);
            const char *matched = NULL;
            size_t slot = 0;
            for (size_t k = 0; k < N_OPTIONS; k++)
                if (strlen(option_names[k]) == nlen && strncmp(option_names[k], name, nlen) == 0) {
                    matched = option_names[k];
                    slot = k;
                }
            if (matched == NULL) {
                /* "--seed=3" for "--set seed=3": a scene key as an option */
                for (size_t k = 0; k < ft_scene_key_count(); k++) {
                    const char *key = ft_scene_key_name(k);
                    if (strlen(key) == nlen && strncmp(key, name, nlen) == 0)
                        return cli_usage_error("unknown option '%s': did you mean --set %s=%s?", a,
                                               key, eq ? eq + 1 : "VALUE");
                }
                return cli_usage_error("unknown option '%s'", a);
            }
            char word[32];
            snprintf(word, sizeof word, " %s ", matched);
            char padded[128];
            snprintf(padded, sizeof padded, " %s ", allowed);
            if (strstr(padded, word) == NULL)
                return cli_usage_error("unknown option '%s' for this command: %s takes --%s", a,
                                   argv[1], cli_allowed_list(allowed));
            if (eq != NULL)
                value = eq + 1;
            else if (i + 1 < argc)
                value = argv[++i];
            else
                return cli_usage_error("option '--%s' needs a value", matched);
            if (slot == 0) {
                if (op->n_sets == sizeof op->sets / sizeof op->sets[0])
                    return cli_usage_error("too many --set cli_options");
                op->sets[op->n_sets++] = value;
            } else {
                *cli_option_slot(op, slot) = value;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            return cli_usage_error("unknown option '%s'", a);
        } else if (op->positional == NULL) {
            op->positional = a;
        } else {
            return cli_usage_error("unexpected argument '%s': %s takes one %s file, and '%s' is "
                               "already given", a, argv[1],
                               strcmp(argv[1], "check") == 0 || strcmp(argv[1], "loads") == 0
                                   ? "map" : "scene", op->positional);
        }
    }
    return 0;
}

/* Applies the --set cli_options in order (only: the keys allowed, 0 for all)
 * and validates the result.  origin (may be NULL) learns where width,
 * height and init were set last. */
int cli_apply_sets(const cli_options *op, ft_scene *scene, unsigned only, cli_scene_origin *origin)
{
    const char *box_set = NULL; /* the last --set of width or height */
    for (size_t i = 0; i < op->n_sets; i++) {
        ft_diag diag;
        unsigned before = scene->given;
        scene->given = 0;
        ft_error err = ft_scene_set(scene, op->sets[i], &diag);
        unsigned set_now = scene->given;
        scene->given |= before;
        if (err != FT_OK)
            return cli_report(&diag);
        if (only != 0 && (set_now & ~only) != 0) {
            /* "w_c and q", "w_c, q, engine and precision": the keys allowed */
            char names[128] = "";
            size_t count = 0, total = 0;
            for (size_t k = 0; k < ft_scene_key_count(); k++)
                total += (only >> k) & 1u;
            for (size_t k = 0; k < ft_scene_key_count(); k++)
                if ((only >> k) & 1u) {
                    size_t len = strlen(names);
                    snprintf(names + len, sizeof names - len, "%s%s",
                             count == 0 ? "" : count + 1 == total ? (total > 2 ? ", and " : " and ") : ", ",
                             ft_scene_key_name(k));
                    count++;
                }
            return cli_usage_error("--set %s: this command takes only %s", op->sets[i], names);
        }
        static const unsigned bits[3] = {FT_KEY_WIDTH, FT_KEY_HEIGHT, FT_KEY_INIT};
        for (int k = 0; k < 3; k++)
            if (set_now & bits[k]) {
                if (k < 2)
                    box_set = op->sets[i];
                if (origin != NULL) {
                    ft_diag_clear(&origin->at[k]);
                    snprintf(origin->at[k].file, sizeof origin->at[k].file, "--set %s",
                             op->sets[i]);
                }
            }
    }
    ft_diag diag;
    ft_diag_clear(&diag);
    if (ft_scene_validate(scene, &diag) != FT_OK) {
        /* The file's own box was valid: the --set that changed it last made
         * it too large. */
        if (box_set != NULL)
            snprintf(diag.file, sizeof diag.file, "--set %s", box_set);
        return cli_report(&diag);
    }
    return 0;
}

/* ---------------------------------------------------------- progress */

double cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int cli_run(ft_scene *scene, const cli_scene_origin *origin, const char *trace_path,
            const char *map_path, const char *loads_path, const char *draws_path, bool progress)
{
    if (draws_path != NULL && scene->engine == FT_ENGINE_FAST)
        return cli_usage_error("--draws needs engine = ref: the fast engine draws from its own copy "
                               "of the stream and logs no draws (spec/MODEL.md R14)");
    ft_config *initial = NULL;
    int status = cli_load_initial(scene, origin, &initial);
    if (status != 0)
        return status;

    /* The outputs: the trace (stdout unless --trace), and those asked for. */
    enum { OUT_TRACE, OUT_MAP, OUT_LOADS, OUT_DRAWS, N_OUT };
    cli_output outs[N_OUT];
    memset(outs, 0, sizeof outs);
    const char *paths[N_OUT] = {trace_path, map_path, loads_path, draws_path};
    static const char *const labels[N_OUT] = {"--trace", "--final-map", "--final-loads", "--draws"};
    status = cli_output_open(&outs[OUT_TRACE], trace_path, labels[OUT_TRACE]);
    for (int k = 1; k < N_OUT && status == 0; k++)
        if (paths[k] != NULL)
            status = cli_output_open(&outs[k], paths[k], labels[k]);
    if (status != 0) {
        for (int k = 0; k < N_OUT; k++)
            if (outs[k].f != NULL)
                cli_output_close(&outs[k], false);
        ft_config_free(initial);
        return status;
    }
    FILE *trace = outs[OUT_TRACE].f;

    ft_drawlog *log = NULL;
    ft_sim_options sim_options = {NULL, NULL, NULL, NULL};
    ft_error err = FT_OK;
    if (outs[OUT_DRAWS].f != NULL) {
        log = ft_drawlog_new(outs[OUT_DRAWS].f, scene);
        if (log == NULL)
            err = FT_ERR_NOMEM;
        else
            sim_options = ft_drawlog_options(log);
    }
    ft_sim *sim = NULL;
    if (err == FT_OK)
        err = ft_sim_new_with(scene, initial, &sim_options, &sim);
    ft_config_free(initial);
    bool ok = err == FT_OK;
    if (!ok) {
        cli_say("error: %s", ft_error_message(err));
        status = ft_error_exit_status(err);
    }
    progress = progress && ok && scene->taps > 0;
    double start = cli_now(), last = start;
    if (ok) {
        ok = ft_trace_write_header(scene->record, trace) == FT_OK;
        ft_obs obs = ft_sim_observe(sim);
        ok = ok && ft_trace_write_line(scene->record, &obs, trace) == FT_OK;
    }
    for (uint64_t t = 1; ok && t <= scene->taps; t++) {
        ft_sim_tap(sim);
        ft_obs obs = ft_sim_observe(sim);
        ok = ft_trace_write_line(scene->record, &obs, trace) == FT_OK;
        if (progress && cli_now() - last >= 0.5) {
            last = cli_now();
            double el = last - start;
            fprintf(stderr, "\rfrictris: tap %llu/%llu (%.1f%%), %.0f s elapsed, about %.0f s left ",
                    (unsigned long long)t, (unsigned long long)scene->taps,
                    100.0 * (double)t / (double)scene->taps, el,
                    el * (double)(scene->taps - t) / (double)t);
        }
    }
    if (progress && last > start)
        fputs("\r\033[K", stderr);
    if (ok && outs[OUT_MAP].f != NULL)
        ok = ft_map_write(ft_sim_config(sim), outs[OUT_MAP].f) == FT_OK;
    if (ok && outs[OUT_LOADS].f != NULL) {
        const ft_loads *ld = ft_sim_loads(sim);
        ok = ft_loads_write(ft_sim_config(sim), ld, outs[OUT_LOADS].f) == FT_OK;
    }
    /* A write error shows up in ferror() and is reported by cli_output_finish.
     * Every output is finished before any is renamed into place, so that a
     * run that fails anywhere replaces none of the existing files. */
    int closing = 0;
    for (int k = 0; k < N_OUT; k++)
        if (outs[k].f != NULL)
            closing |= cli_output_finish(&outs[k]);
    bool keep = ok && status == 0 && closing == 0;
    /* The trace is renamed into place last: where it exists, the run's
     * other outputs are complete too (sweeps rely on it). */
    for (int k = 1; k <= N_OUT; k++)
        closing |= cli_output_commit(&outs[k % N_OUT], keep && closing == 0);
    ft_sim_free(sim);
    ft_drawlog_free(log);
    if (status != 0)
        return status;
    return closing != 0 || !ok ? EXIT_RUNTIME : 0;
}


void cli_csv_field(FILE *f, const char *value)
{
    if (strpbrk(value, ",\"") == NULL) {
        fputs(value, f);
        return;
    }
    fputc('"', f);
    for (const char *c = value; *c; c++) {
        if (*c == '"')
            fputc('"', f);
        fputc(*c, f);
    }
    fputc('"', f);
}

size_t cli_csv_split(char *line, char **cell, size_t max)
{
    size_t n = 0;
    char *r = line;
    for (;;) {
        if (n == max)
            return max + 1; /* more fields than CELL holds */
        char *w = r; /* unquoting shortens the field: write behind the reader */
        cell[n++] = w;
        if (*r == '"') {
            r++;
            for (;;) {
                if (*r == '\0')
                    return 0; /* not closed */
                if (*r == '"' && r[1] == '"') {
                    *w++ = '"';
                    r += 2;
                } else if (*r == '"') {
                    r++;
                    break;
                } else {
                    *w++ = *r++;
                }
            }
            if (*r != ',' && *r != '\0')
                return 0;
        } else {
            while (*r != ',' && *r != '\0')
                *w++ = *r++;
        }
        char end = *r;
        *w = '\0';
        if (end == '\0')
            return n;
        r++;
    }
}
