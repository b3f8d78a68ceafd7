/* files.c - the program's files (util.h): inputs read whole with a cap,
 * outputs written through a temporary file in the same folder and renamed
 * into place only when complete, so that a failed run never leaves a
 * truncated file where a good one stood; a signal that ends the program
 * removes the temporaries it left. */
#include "util.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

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

int cli_parse_file(const char *path, size_t cap, const ft_diag *ref, cli_parser parse, void *out)
{
    char *text = NULL;
    size_t len = 0;
    int status = cli_read_file(path, cap, ref, &text, &len);
    if (status != 0)
        return status;
    char dir[PATH_MAX];
    cli_dirname(path, dir, sizeof dir);
    ft_diag diag;
    ft_error err = parse(text, len, path, dir, out, &diag);
    free(text);
    return err == FT_OK ? 0 : cli_report(&diag);
}

static ft_error parse_map(const char *text, size_t len, const char *file, const char *base_dir,
                          void *out, ft_diag *diag)
{
    (void)base_dir;
    return ft_map_parse(text, len, file, out, diag);
}

/* Reads and parses a map; ref (may be NULL): where the map is named. */
int cli_load_map(const char *path, const ft_diag *ref, ft_config **cfg)
{
    return cli_parse_file(path, FT_MAP_MAX_BYTES, ref, parse_map, cfg);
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
        int k = snprintf(o->path_copy, sizeof o->path_copy, "%s", path);
        if (k < 0 || (size_t)k >= sizeof o->path_copy) {
            cli_say("%s: error: path too long", path);
            return EXIT_INPUT;
        }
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
                    "complete): %s",
                    path, strerror(saved));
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

int cli_mkdirs(const char *path)
{
    char buf[PATH_MAX];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1;; p++) {
        if (*p != '/' && *p != '\0')
            continue;
        char c = *p;
        *p = '\0';
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            cli_say("%s: error: cannot create the folder: %s", buf, strerror(errno));
            return EXIT_INPUT;
        }
        *p = c;
        if (c == '\0')
            return 0;
    }
}

int cli_output_open_in(cli_output *o, const char *dir, const char *name, const char *what)
{
    char path[2 * PATH_MAX];
    int k = snprintf(path, sizeof path, "%s/%s", dir, name);
    if (k < 0 || (size_t)k >= sizeof path) {
        memset(o, 0, sizeof *o);
        cli_say("%s: error: path too long", dir);
        return EXIT_INPUT;
    }
    return cli_output_open(o, path, what);
}
