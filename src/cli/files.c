/* files.c - the program's files (util.h): inputs read whole with a cap,
 * outputs written through a temporary file in the same folder and renamed
 * into place only when complete, so that a failed run never leaves a
 * truncated file where a good one stood; a signal that ends the program
 * removes the temporaries it left. */
#define _GNU_SOURCE /* syscall (getdents64): a folder removed in a signal handler */
#include "util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

/* ------------------------------------------------------------ paths */

int cli_path_check(const char *path, const char *what)
{
    if (path == NULL || path[0] == '\0')
        return cli_usage_error("%s needs a path, not an empty string", what ? what : "a path");
    if (strlen(path) >= PATH_MAX) {
        cli_say("%.200s...: error: path longer than %d bytes", path, PATH_MAX - 1);
        return EXIT_INPUT;
    }
    return 0;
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

/* What a file that is not a regular one is, as the messages say it. */
static const char *cli_not_regular(mode_t mode)
{
    return S_ISDIR(mode)    ? "is a directory, not a file"
           : S_ISFIFO(mode) ? "is a FIFO, not a regular file"
           : S_ISCHR(mode)  ? "is a character device, not a regular file"
           : S_ISBLK(mode)  ? "is a block device, not a regular file"
           : S_ISSOCK(mode) ? "is a socket, not a regular file"
           : S_ISLNK(mode)  ? "is a symbolic link, not a regular file"
                            : "is not a regular file";
}

/* cli_open_regular's failure e: why, errno, -1. */
static int cli_open_failed(int e, const char *text, char *why, size_t size)
{
    if (why != NULL)
        snprintf(why, size, "%s%s",
                 text != NULL ? text : "cannot read: ", text != NULL ? "" : strerror(e));
    errno = e;
    return -1;
}

int cli_open_regular(const char *path, int flags, struct stat *st, char *why, size_t size)
{
    struct stat own;
    if (st == NULL)
        st = &own;
    bool follow = (flags & O_NOFOLLOW) == 0;
    if ((follow ? stat(path, st) : lstat(path, st)) != 0)
        return cli_open_failed(errno, NULL, why, size);
    int fd = -1;
    if (S_ISREG(st->st_mode)) {
        /* O_NONBLOCK: a FIFO that replaced the file since the stat opens
         * at once, and is refused below */
        fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC | flags);
        if (fd < 0 || fstat(fd, st) != 0) {
            int e = errno;
            if (fd >= 0)
                close(fd);
            return cli_open_failed(e, NULL, why, size);
        }
    }
    if (!S_ISREG(st->st_mode)) {
        if (fd >= 0)
            close(fd);
        return cli_open_failed(S_ISDIR(st->st_mode) ? EISDIR : EINVAL, cli_not_regular(st->st_mode),
                               why, size);
    }
    int fl = fcntl(fd, F_GETFL);
    if (fl < 0 || fcntl(fd, F_SETFL, fl & ~O_NONBLOCK) != 0) {
        int e = errno;
        close(fd);
        return cli_open_failed(e, NULL, why, size);
    }
    return fd;
}

/* Opens the descriptor that path names, for reading, if it does (/dev/stdin,
 * /dev/fd/N, /proc/self/fd/N: standard input, or a pipe, asked for by
 * name): read as it stands, whatever it is but a folder.  -2 when path
 * names none; else cli_open_regular's results. */
static int cli_open_descriptor(const char *path, struct stat *st, char *why, size_t size)
{
    if (strcmp(path, "/dev/stdin") != 0 && strncmp(path, "/dev/fd/", 8) != 0 &&
        strncmp(path, "/proc/self/fd/", 14) != 0)
        return -2;
    int fd = open(path, O_RDONLY | O_NOCTTY | O_CLOEXEC);
    if (fd < 0)
        return cli_open_failed(errno, NULL, why, size);
    int e = fstat(fd, st) != 0 ? errno : S_ISDIR(st->st_mode) ? EISDIR : 0;
    if (e != 0) {
        close(fd);
        return cli_open_failed(e, e == EISDIR ? cli_not_regular(S_IFDIR) : NULL, why, size);
    }
    return fd;
}

/* Opens the input file at path (the path checked; cli_open_regular, or a
 * descriptor named as it stands); NULL with *status the exit status after
 * the message. */
static FILE *cli_open_input(const char *path, const ft_diag *ref, int *status)
{
    struct stat st;
    if ((*status = cli_path_check(path, "an input file")) != 0)
        return NULL;
    *status = EXIT_INPUT;
    char why[300];
    int fd = cli_open_descriptor(path, &st, why, sizeof why);
    if (fd == -2)
        fd = cli_open_regular(path, 0, &st, why, sizeof why);
    FILE *f = fd >= 0 ? fdopen(fd, "rb") : NULL;
    struct stat out;
    if (fd < 0) {
        *status = cli_errno_status(errno); /* errno: cli_open_regular's */
        cli_read_failed(ref, path, "%s", why);
    } else if (f == NULL) {
        *status = cli_errno_status(errno);
        cli_read_failed(ref, path, "cannot read: %s", strerror(errno));
        close(fd);
    } else if (S_ISREG(st.st_mode) && fstat(STDOUT_FILENO, &out) == 0 && S_ISREG(out.st_mode) &&
               out.st_dev == st.st_dev && out.st_ino == st.st_ino) {
        /* `frictris check m.map 1<>m.map`: the output would overwrite it */
        cli_read_failed(ref, path,
                        "is the file standard output writes to: the input would be "
                        "overwritten");
        fclose(f);
        f = NULL;
    } else {
        *status = 0;
    }
    return f;
}

/* Reads a whole file of at most cap bytes into a NUL-terminated buffer.
 * ref (may be NULL): where the file is named, for the messages. */
int cli_read_file(const char *path, size_t cap, const ft_diag *ref, char **out, size_t *len)
{
    *out = NULL;
    int status = 0;
    FILE *f = cli_open_input(path, ref, &status);
    if (f == NULL)
        return status;
    size_t size = 0, alloc = 65536;
    char *buf = malloc(alloc + 1);
    while (buf != NULL) {
        if (size == alloc) {
            if (alloc > cap) {
                cli_read_failed(ref, path, "file larger than %zu bytes", cap);
                status = EXIT_INPUT;
                break;
            }
            /* Grow to at most cap + 1 bytes: one byte past the cap is
             * enough to tell that the file is too large. */
            size_t next = alloc > cap / 2 ? cap + 1 : alloc * 2;
            char *bigger = realloc(buf, next + 1);
            if (bigger == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = bigger;
            alloc = next;
        }
        size_t got = fread(buf + size, 1, alloc - size, f);
        size += got;
        if (got == 0) {
            if (ferror(f)) {
                status = cli_errno_status(errno);
                cli_read_failed(ref, path, "cannot read: %s", strerror(errno));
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

int cli_stream_file(const char *path, const ft_diag *ref, cli_feed feed, void *ctx)
{
    int status = 0;
    FILE *f = cli_open_input(path, ref, &status);
    if (f == NULL)
        return status;
    static char chunk[1 << 16];
    for (;;) {
        size_t got = fread(chunk, 1, sizeof chunk, f);
        if (got == 0) {
            if (ferror(f)) {
                status = cli_errno_status(errno);
                cli_read_failed(ref, path, "cannot read: %s", strerror(errno));
            }
            break;
        }
        if ((status = feed(ctx, chunk, got)) != 0)
            break;
    }
    fclose(f);
    return status;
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

/* Temporary folders (sweepdir_temp_folder's), removed with what they hold
 * when a signal ends the program: by the system calls alone (getdents64,
 * unlinkat), which a signal handler may make, unlike opendir's malloc. */
#define MAX_PENDING_FOLDERS 4
static char pending_folders[MAX_PENDING_FOLDERS][PATH_MAX + 32];
static volatile sig_atomic_t n_pending_folders = 0;

void cli_remember_temporary_folder(const char *path)
{
    if (n_pending_folders < MAX_PENDING_FOLDERS) {
        snprintf(pending_folders[n_pending_folders], sizeof pending_folders[0], "%s", path);
        n_pending_folders++;
    }
}

void cli_forget_temporary_folder(const char *path)
{
    for (int i = 0; i < n_pending_folders; i++)
        if (strcmp(pending_folders[i], path) == 0) {
            if (i != n_pending_folders - 1)
                memcpy(pending_folders[i], pending_folders[n_pending_folders - 1],
                       sizeof pending_folders[0]);
            n_pending_folders--;
            return;
        }
}

void cli_forget_all_temporaries(void)
{
    n_pending = 0;
    n_pending_folders = 0;
}

/* Removes the entry name of the folder parent and, for a real folder (a
 * link is unlinked, never followed), what it holds, depth levels down;
 * CLI_TEMP_MARKER last, so that a folder removed half way is still known
 * as a temporary.  Async-signal-safe. */
static void remove_tree_safely(int parent, const char *name, int depth)
{
    int fd = openat(parent, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOTDIR || errno == ELOOP)
            (void)unlinkat(parent, name, 0);
        return;
    }
    char buf[2048];
    /* twice: entries removed while the folder is read may hide others */
    for (int pass = 0; pass < 2 && depth > 0; pass++) {
        (void)lseek(fd, 0, SEEK_SET);
        for (long n; (n = syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0;)
            for (long off = 0; off < n;) {
                /* struct linux_dirent64: d_ino (8), d_off (8), d_reclen
                 * (2), d_type (1), d_name */
                unsigned short reclen;
                memcpy(&reclen, buf + off + 16, sizeof reclen);
                const char *entry = buf + off + 19;
                if (strcmp(entry, ".") != 0 && strcmp(entry, "..") != 0 &&
                    strcmp(entry, CLI_TEMP_MARKER) != 0)
                    remove_tree_safely(fd, entry, depth - 1);
                off += reclen;
            }
    }
    (void)unlinkat(fd, CLI_TEMP_MARKER, 0);
    close(fd);
    (void)unlinkat(parent, name, AT_REMOVEDIR);
}

void cli_remove_temporaries(void)
{
    for (; n_pending > 0; n_pending--)
        (void)unlink(pending[n_pending - 1]);
    for (; n_pending_folders > 0; n_pending_folders--)
        remove_tree_safely(AT_FDCWD, pending_folders[n_pending_folders - 1], 4);
}

/* The descriptor a path names (/dev/stdout, /dev/stderr, /dev/fd/N,
 * /proc/self/fd/N), or -1: output to it goes to the descriptor as it is
 * open (at its offset, appending if the caller opened it so), never to a
 * temporary renamed over the file behind it. */
int cli_descriptor_of(const char *path)
{
    if (strcmp(path, "/dev/stdout") == 0)
        return STDOUT_FILENO;
    if (strcmp(path, "/dev/stderr") == 0)
        return STDERR_FILENO;
    static const char *const dirs[] = {"/dev/fd/", "/proc/self/fd/"};
    for (size_t i = 0; i < 2; i++) {
        size_t n = strlen(dirs[i]);
        uint64_t fd = 0;
        if (strncmp(path, dirs[i], n) == 0 &&
            cli_parse_uint(path + n, strlen(path + n), 0, 1 << 20, &fd))
            return (int)fd;
    }
    return -1;
}

/* The file that output to path reaches (spec/FORMATS.md section 6,
 * "links"): path itself, or, through a symbolic link (or a chain of them),
 * the file it points to, as FOLDER/NAME with FOLDER resolved.  A link is
 * followed when the folder of its target exists (the target itself may
 * not exist yet: it is created); a link into a folder that does not exist
 * is refused, since writing through it would need folders nobody asked
 * for, and writing beside it would leave the link dangling.  *resolved is
 * "" when path is not a link. */
static int cli_output_resolve(const char *path, char *resolved, size_t size)
{
    char cur[PATH_MAX];
    snprintf(cur, sizeof cur, "%s", path);
    resolved[0] = '\0';
    struct stat link_st, st;
    if (lstat(path, &link_st) != 0 || !S_ISLNK(link_st.st_mode))
        return 0; /* not a link */
    if (stat(path, &st) == 0) {
        /* A link that resolves: to a regular file, replaced where it is; to
         * a device or a pipe (/dev/stdout), written in place through the
         * link itself. */
        if (S_ISREG(st.st_mode) && realpath(path, cur) != NULL)
            snprintf(resolved, size, "%s", cur);
        return 0;
    }
    /* A dangling link: followed by hand, one level at a time. */
    for (int depth = 0; depth < 40; depth++) {
        struct stat lst;
        if (lstat(cur, &lst) != 0 || !S_ISLNK(lst.st_mode)) {
            if (depth > 0)
                snprintf(resolved, size, "%s", cur);
            return 0;
        }
        char link[PATH_MAX], next[2 * PATH_MAX], dir[PATH_MAX], real[PATH_MAX];
        ssize_t n = readlink(cur, link, sizeof link - 1);
        if (n < 0) {
            cli_say("%s: error: cannot read the symbolic link: %s", path, strerror(errno));
            return EXIT_INPUT;
        }
        link[n] = '\0';
        cli_dirname(cur, dir, sizeof dir);
        bool here = link[0] == '/' || strcmp(dir, ".") == 0;
        snprintf(next, sizeof next, "%s%s%s", here ? "" : dir, here ? "" : "/", link);
        cli_dirname(next, dir, sizeof dir);
        const char *slash = strrchr(next, '/');
        const char *name = slash ? slash + 1 : next;
        if (realpath(dir, real) == NULL) {
            cli_say("%s: error: a symbolic link to %s, whose folder %s does not exist", path, link,
                    dir);
            return EXIT_INPUT;
        }
        int k = snprintf(cur, sizeof cur, "%s/%s", strcmp(real, "/") == 0 ? "" : real, name);
        if (k < 0 || (size_t)k >= sizeof cur) {
            cli_say("%s: error: the target of the symbolic link is longer than %d bytes", path,
                    PATH_MAX - 1);
            return EXIT_INPUT;
        }
    }
    cli_say("%s: error: too many levels of symbolic links", path);
    return EXIT_INPUT;
}

int cli_output_target(const char *path, char *resolved, size_t size)
{
    return cli_output_resolve(path, resolved, size);
}

unsigned cli_new_file_mode(void)
{
    mode_t mask = umask(0);
    umask(mask);
    return 0666u & ~(unsigned)mask;
}

/* This host, as a temporary's name carries it: 8 hexadecimal digits of the
 * 32-bit FNV-1a hash of its name, short enough that the longest run name
 * of a sweep (FT_SWEEP_NAME_MAX) still makes a legal file name. */
static void cli_host(char *host, size_t size)
{
    char name[256];
    if (gethostname(name, sizeof name) != 0)
        snprintf(name, sizeof name, "localhost");
    name[sizeof name - 1] = '\0';
    uint32_t h = 2166136261u;
    for (const unsigned char *c = (const unsigned char *)name; *c; c++)
        h = (h ^ *c) * 16777619u;
    snprintf(host, size, "%08x", (unsigned)h);
}

void cli_host_tag(char *out, size_t size) { cli_host(out, size); }

int cli_temp_name(const char *base, size_t len, char *out, size_t size)
{
    char host[64];
    cli_host(host, sizeof host);
    int k = snprintf(out, size, "%.*s.tmp.%ld@%s.XXXXXX", (int)len, base, (long)getpid(), host);
    if (k < 0 || (size_t)k >= size) {
        errno = ENAMETOOLONG;
        return -1;
    }
    return 0;
}

/* The longest suffix of a temporary: ".tmp." PID (at most 7 digits) "@"
 * the host's 8 digits "." and mkstemp's 6: 28 bytes; and the name of a
 * temporary for an output whose name is too long to carry it. */
#define TMP_SUFFIX_MAX 28
#define LONG_TMP_NAME ".frictris"

/* Removes the temporaries of the output FOLDER/NAME that dead processes of
 * this host left (a SIGKILL removes nothing): NAME.tmp.PID@HOST.XXXXXX
 * whose PID no longer runs.  Another host's, or a live process's, are
 * left alone. */
/* Whether entry is a temporary (prefix, then PID@HOST.XXXXXX) that a dead
 * process of this host left. */
static bool cli_dead_temporary(const char *entry, const char *prefix, const char *host)
{
    size_t plen = strlen(prefix), hlen = strlen(host);
    if (strncmp(entry, prefix, plen) != 0)
        return false;
    const char *at = strchr(entry + plen, '@');
    uint64_t pid = 0;
    if (at == NULL ||
        !cli_parse_uint(entry + plen, (size_t)(at - entry - (ptrdiff_t)plen), 1, INT32_MAX, &pid))
        return false;
    if (strncmp(at + 1, host, hlen) != 0 || at[1 + hlen] != '.' || strlen(at + 2 + hlen) != 6)
        return false;
    return (pid_t)pid != getpid() && kill((pid_t)pid, 0) != 0 && errno == ESRCH;
}

static void cli_remove_dead_temporaries(const char *path)
{
    char dir[PATH_MAX], host[64], prefix[PATH_MAX];
    cli_dirname(path, dir, sizeof dir);
    const char *slash = strrchr(path, '/');
    int plen = snprintf(prefix, sizeof prefix, "%s.tmp.", slash ? slash + 1 : path);
    if (plen < 0 || (size_t)plen >= sizeof prefix)
        return;
    cli_host(host, sizeof host);
    DIR *d = opendir(dir);
    if (d == NULL)
        return;
    for (struct dirent *e; (e = readdir(d)) != NULL;) {
        if (!cli_dead_temporary(e->d_name, prefix, host) &&
            !cli_dead_temporary(e->d_name, LONG_TMP_NAME ".tmp.", host))
            continue;
        char full[2 * PATH_MAX];
        struct stat st;
        snprintf(full, sizeof full, "%s/%s", dir, e->d_name);
        if (lstat(full, &st) == 0 && S_ISREG(st.st_mode)) /* a file, never a folder or link */
            (void)unlink(full);
    }
    closedir(d);
}

/* Creates the temporary beside path, NAME.tmp.PID@HOST.XXXXXX, with the
 * mode the result is to have (mkstemp makes 0600: a new file gets 0666
 * less the umask, a replaced one keeps its mode). */
static FILE *cli_output_temporary(cli_output *o, const char *path, const struct stat *st,
                                  bool exists)
{
    char dir[PATH_MAX + 16];
    const char *slash = strrchr(path, '/');
    const char *name = slash ? slash + 1 : path;
    int k;
    if (strlen(name) + TMP_SUFFIX_MAX <= NAME_MAX) {
        k = cli_temp_name(path, strlen(path), o->tmp, sizeof o->tmp);
    } else { /* a name too long to carry the suffix: the folder's own temporary */
        cli_dirname(path, dir, PATH_MAX);
        size_t n = strlen(dir);
        snprintf(dir + n, sizeof dir - n, "/%s", LONG_TMP_NAME);
        k = cli_temp_name(dir, strlen(dir), o->tmp, sizeof o->tmp);
    }
    if (k != 0) {
        o->tmp[0] = '\0';
        return NULL;
    }
    cli_remove_dead_temporaries(path);
    int fd = mkstemp(o->tmp);
    if (fd < 0)
        return NULL;
    cli_remember_temporary(o->tmp);
    /* held while written, so that no other frictris process takes the
     * temporary for an output of its own (cli_output_in_use) */
    (void)flock(fd, LOCK_EX | LOCK_NB);
    struct stat tst;
    if (fstat(fd, &tst) == 0) {
        o->tmp_dev = (unsigned long long)tst.st_dev;
        o->tmp_ino = (unsigned long long)tst.st_ino;
    }
    (void)fchmod(fd, exists ? (st->st_mode & 07777) : (mode_t)cli_new_file_mode());
    FILE *f = fdopen(fd, "wb");
    if (f == NULL) {
        int saved = errno;
        close(fd);
        unlink(o->tmp);
        cli_forget_temporary(o->tmp);
        errno = saved;
    }
    return f;
}

/* Opens o for path (NULL or "-": stdout), given with option (e.g.
 * "--trace", for messages). */
int cli_output_open(cli_output *o, const char *path, const char *option)
{
    memset(o, 0, sizeof *o);
    if (path == NULL || strcmp(path, "-") == 0) {
        o->f = stdout;
        return 0;
    }
    char what[64];
    snprintf(what, sizeof what, "option '%s'", option ? option : "output");
    int status = cli_path_check(path, what);
    if (status != 0)
        return status;
    snprintf(o->path_copy, sizeof o->path_copy, "%s", path);
    o->path = path = o->path_copy;
    int fd = cli_descriptor_of(path);
    if (fd >= 0) { /* a descriptor: written where it stands */
        int copy = dup(fd);
        o->f = copy >= 0 ? fdopen(copy, "wb") : NULL;
        if (o->f == NULL) {
            int saved = errno;
            if (copy >= 0)
                close(copy);
            cli_say("%s: error: cannot write: %s", path, strerror(saved));
            return cli_errno_status(saved);
        }
        return 0;
    }
    if ((status = cli_output_resolve(path, o->target, sizeof o->target)) != 0)
        return status;
    if (o->target[0] != '\0')
        path = o->target; /* write through the link: replace what it points to */
    struct stat st;
    bool exists = stat(path, &st) == 0;
    if (exists && S_ISDIR(st.st_mode)) {
        cli_say("%s: error: is a directory, not a file", o->path);
        return EXIT_INPUT;
    }
    if (exists && S_ISREG(st.st_mode) && (status = cli_output_in_use(o->path, path)) != 0)
        return status; /* a live run's trace or checkpoint (FORMATS.md 6, "Locks") */
    if (exists && !S_ISREG(st.st_mode))
        o->f = fopen(path, "wb"); /* a device or a pipe: nothing to replace atomically */
    else
        o->f = cli_output_temporary(o, path, &st, exists);
    if (o->f == NULL) {
        int saved = errno;
        char dir[PATH_MAX];
        struct stat dst;
        cli_dirname(path, dir, sizeof dir);
        if (exists && S_ISREG(st.st_mode))
            cli_say("%s: error: cannot create a temporary file beside it (to replace it when "
                    "complete): %s",
                    o->path, strerror(saved));
        else if (saved == ENOENT && stat(dir, &dst) != 0)
            cli_say("%s: error: cannot create: the directory %s does not exist", o->path, dir);
        else
            cli_say("%s: error: cannot create: %s", o->path, strerror(saved));
        o->tmp[0] = '\0';
        return cli_errno_status(saved); /* a full disk: 1; a bad path: 2 */
    }
    return 0;
}

/* What an output reaches, to compare two: standard output, an existing
 * file (device and inode), or a new one (its folder's device and inode and
 * its name). */
typedef struct output_id {
    int kind; /* 0 stdout, 1 existing file, 2 new file, 3 a character device */
    dev_t dev;
    ino_t ino;
    char name[NAME_MAX + 1];
} output_id;

static int output_identify(const char *path, output_id *id)
{
    memset(id, 0, sizeof *id);
    struct stat st;
    int fd = path != NULL ? cli_descriptor_of(path) : -1;
    if (fd >= 0 && fd != STDOUT_FILENO) { /* another descriptor: the file it is */
        id->kind = fstat(fd, &st) != 0 ? 2 : S_ISCHR(st.st_mode) ? 3 : 1;
        id->dev = id->kind != 2 ? st.st_dev : 0;
        id->ino = id->kind != 2 ? st.st_ino : 0;
        snprintf(id->name, sizeof id->name, "%s", id->kind == 2 ? path : "");
        return 0;
    }
    if (path == NULL || strcmp(path, "-") == 0 || fd == STDOUT_FILENO) {
        /* standard output, and the file or pipe it is, if it is one */
        if (fstat(STDOUT_FILENO, &st) == 0 && (S_ISREG(st.st_mode) || S_ISFIFO(st.st_mode))) {
            id->dev = st.st_dev;
            id->ino = st.st_ino;
            id->name[0] = '-';
        }
        return 0;
    }
    char target[PATH_MAX];
    int status = cli_output_resolve(path, target, sizeof target);
    if (status != 0)
        return status;
    const char *p = target[0] ? target : path;
    if (stat(p, &st) == 0) {
        id->kind = S_ISCHR(st.st_mode) ? 3 : 1;
        id->dev = st.st_dev;
        id->ino = st.st_ino;
        return 0;
    }
    char dir[PATH_MAX];
    cli_dirname(p, dir, sizeof dir);
    const char *slash = strrchr(p, '/');
    id->kind = 2;
    snprintf(id->name, sizeof id->name, "%.*s", NAME_MAX, slash ? slash + 1 : p);
    if (stat(dir, &st) == 0) {
        id->dev = st.st_dev;
        id->ino = st.st_ino;
    }
    return 0; /* a missing folder: cli_output_open reports it */
}

int cli_outputs_distinct(const char *const *paths, const char *const *labels, size_t n,
                         unsigned given, unsigned inputs)
{
    output_id ids[16];
    memset(ids, 0, sizeof ids);
    if (n > sizeof ids / sizeof ids[0])
        n = sizeof ids / sizeof ids[0];
    for (size_t i = 0; i < n; i++) {
        if (!((given >> i) & 1u))
            continue;
        struct stat st;
        if ((inputs >> i) & 1u) { /* an input: the file it is, if it exists */
            memset(&ids[i], 0, sizeof ids[i]);
            ids[i].kind = paths[i] != NULL && stat(paths[i], &st) == 0 && S_ISREG(st.st_mode) ? 1
                                                                                              : -1;
            ids[i].dev = ids[i].kind == 1 ? st.st_dev : 0;
            ids[i].ino = ids[i].kind == 1 ? st.st_ino : 0;
        } else {
            int status = output_identify(paths[i], &ids[i]);
            if (status != 0)
                return status;
        }
        for (size_t j = 0; j < i; j++) {
            if (!((given >> j) & 1u) || ((inputs >> i) & (inputs >> j) & 1u))
                continue; /* not given; or two inputs, which may be one file */
            const output_id *a = &ids[j], *b = &ids[i];
            if (a->kind < 0 || b->kind < 0)
                continue;
            if (((inputs >> i) | (inputs >> j)) & 1u) {
                /* an input against a named file, or against the file or
                 * pipe that standard output is */
                bool af = a->kind == 1 || (a->kind == 0 && a->name[0] == '-');
                bool bf = b->kind == 1 || (b->kind == 0 && b->name[0] == '-');
                if (af && bf && a->dev == b->dev && a->ino == b->ino && (given >> j) & 1u)
                    return cli_usage_error("%s %s and %s %s are the same file: the input would be "
                                           "overwritten",
                                           labels[j], a->kind == 0 ? "(standard output)" : paths[j],
                                           labels[i],
                                           b->kind == 0 ? "(standard output)" : paths[i]);
                continue;
            }
            bool inode = a->dev == b->dev && a->ino == b->ino;
            bool same = a->kind == b->kind
                            ? a->kind == 0 ||
                                  (a->kind != 3 && inode && strcmp(a->name, b->name) == 0)
                            /* stdout and the file or pipe it is, by name */
                            : (a->kind == 0 || b->kind == 0) && (a->kind == 1 || b->kind == 1) &&
                                  inode && (a->name[0] == '-' || b->name[0] == '-');
            if (!((given >> j) & 1u) || !same)
                continue;
            if (a->kind == 0 && b->kind == 0)
                return cli_usage_error("%s and %s both write to standard output: one would be "
                                       "lost",
                                       labels[j], labels[i]);
            const char *pj = a->kind == 0 ? "(standard output)" : paths[j];
            const char *pi = b->kind == 0 ? "(standard output)" : paths[i];
            return cli_usage_error("%s %s and %s %s are the same file: one would be lost",
                                   labels[j], pj, labels[i], pi);
        }
    }
    return 0;
}

/* Whether a failing standard output was reported already (one message). */
static bool stdout_reported = false;

int cli_stdout_finish(int status)
{
    int bad = fflush(stdout) != 0 || ferror(stdout);
    int saved = errno;
    if (bad && !stdout_reported && status == 0) {
        cli_say("standard output: error: write failed: %s", strerror(saved ? saved : EIO));
        stdout_reported = true;
        return EXIT_RUNTIME;
    }
    return status;
}

/* Finishes writing o: flushes and (for a file) closes it.  Returns 0, or
 * EXIT_RUNTIME after reporting a write error.  Nothing is renamed yet. */
int cli_output_finish(cli_output *o)
{
    /* A write that failed already (the writers stop at their first failed
     * fprintf) left its errno: keep it, it names the cause (ENOSPC). */
    int saved = ferror(o->f) ? errno : 0;
    errno = 0;
    int bad = fflush(o->f) != 0 || ferror(o->f);
    if (!bad && o->sync && o->path != NULL && fsync(fileno(o->f)) != 0 && errno != EINVAL)
        bad = 1; /* EINVAL: a device that cannot be synchronised */
    saved = saved ? saved : errno;
    if (o->path != NULL && fclose(o->f) != 0) {
        bad = 1;
        saved = saved ? saved : errno; /* the first error is the cause */
    }
    o->f = NULL;
    return bad ? cli_output_failed(o, saved) : 0;
}

int cli_output_failed(cli_output *o, int err)
{
    if (!o->quiet && !o->reported && !(o->path == NULL && stdout_reported))
        cli_say("%s: error: write failed: %s", o->path ? o->path : "standard output",
                strerror(err ? err : EIO));
    o->reported = true; /* one message per failure */
    if (o->path == NULL)
        stdout_reported = true;
    return EXIT_RUNTIME;
}

/* Whether o's temporary is still the file o wrote (another process may
 * have renamed a file of its own over it once it was closed). */
static bool still_ours(const cli_output *o)
{
    struct stat st;
    return lstat(o->tmp, &st) == 0 && S_ISREG(st.st_mode) &&
           (unsigned long long)st.st_dev == o->tmp_dev &&
           (unsigned long long)st.st_ino == o->tmp_ino;
}

/* Second step after cli_output_finish: keep = true renames a temporary into
 * place, false discards it. */
int cli_output_commit(cli_output *o, bool keep)
{
    if (o->tmp[0] == '\0')
        return 0;
    int status = 0;
    const char *dest = o->target[0] ? o->target : o->path;
    if (!keep) {
        unlink(o->tmp);
    } else if ((status = cli_output_in_use(o->path, dest)) != 0) {
        unlink(o->tmp); /* a run that started since the output was opened */
    } else if (!still_ours(o)) {
        cli_say("%s: error: its temporary %s was replaced by another process: not renamed "
                "into place",
                o->path, o->tmp);
        status = EXIT_RUNTIME; /* the other's file left where it put it */
    } else if (rename(o->tmp, o->target[0] ? o->target : o->path) != 0) {
        cli_say("%s: error: cannot rename the finished output into place: %s", o->path,
                strerror(errno));
        unlink(o->tmp);
        status = EXIT_RUNTIME;
    } else if (o->sync) { /* the rename itself on disk */
        char dir[PATH_MAX];
        cli_dirname(o->target[0] ? o->target : o->path, dir, sizeof dir);
        int fd = open(dir, O_RDONLY | O_DIRECTORY);
        if (fd >= 0) {
            (void)fsync(fd);
            close(fd);
        }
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
    int status = cli_path_check(path, "a folder");
    if (status != 0)
        return status;
    char buf[PATH_MAX];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1;; p++) {
        if (*p != '/' && *p != '\0')
            continue;
        char c = *p;
        *p = '\0';
        char target[PATH_MAX];
        struct stat st;
        if (lstat(buf, &st) == 0 && S_ISLNK(st.st_mode) && stat(buf, &st) != 0) {
            /* a dangling link: the folder is made where it points, if that
             * folder's own folder exists (the link rule, FORMATS.md 6) */
            if ((status = cli_output_resolve(buf, target, sizeof target)) != 0)
                return status;
        } else {
            snprintf(target, sizeof target, "%s", buf);
        }
        if (mkdir(target, 0777) != 0 && errno != EEXIST) {
            int saved = errno;
            cli_say("%s: error: cannot create the folder: %s", buf, strerror(saved));
            return cli_errno_status(saved);
        }
        *p = c;
        if (c == '\0')
            return 0;
    }
}

int cli_output_open_in(cli_output *o, const char *dir, const char *name, const char *what)
{
    int status = cli_path_check(dir, "an output folder");
    if (status != 0) {
        memset(o, 0, sizeof *o);
        return status;
    }
    char path[2 * PATH_MAX];
    int k = snprintf(path, sizeof path, "%s/%s", dir, name);
    if (k < 0 || (size_t)k >= sizeof path) {
        memset(o, 0, sizeof *o);
        cli_say("%s: error: path too long", dir);
        return EXIT_INPUT;
    }
    return cli_output_open(o, path, what);
}

/* Removes what is left of the tree at path (files and folders; never
 * follows a link). */
void cli_remove_tree(const char *path)
{
    DIR *d = opendir(path);
    for (struct dirent *e; d != NULL && (e = readdir(d)) != NULL;) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char sub[2 * PATH_MAX];
        struct stat st;
        snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
        if (lstat(sub, &st) == 0 && S_ISDIR(st.st_mode))
            cli_remove_tree(sub);
        else
            (void)unlink(sub);
    }
    if (d != NULL)
        closedir(d);
    (void)rmdir(path);
}
