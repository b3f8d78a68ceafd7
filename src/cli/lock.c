/* lock.c - the program's locks (util.h; spec/FORMATS.md section 6, "Locks",
 * and section 8): flock(2), exclusive for a process that writes, shared for
 * one that reads, on a lock file of its own (a sweep folder's OUT/lock, an
 * output folder's OUT.lock, a checkpoint's FILE.lock) or on a file locked
 * in place (a checkpointed run's trace, whatever name reaches it).
 *
 * The holder of an exclusive lock file writes its pid into the file, for
 * the message of a process refused (which asks the system first, Linux's
 * /proc/locks, and the file only where the system does not say); the last
 * holder removes the file, and a process that locked a file since removed
 * (its inode no longer at the path) locks the new one instead.  A lock file
 * that is a symbolic link, has another name (a hard link), or holds anything
 * but a pid is refused: never written through.  flock releases on death: a
 * lock file a killed process left blocks nobody. */
#define _DEFAULT_SOURCE /* flock, major, minor */
#include "sweepdir.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

/* The files this process holds a lock on (device and inode), so that its
 * own outputs are not refused by its own locks (cli_output_in_use). */
#define HELD_MAX 16
static struct {
    dev_t dev;
    ino_t ino;
} held[HELD_MAX];

static void held_set(int fd, bool on)
{
    struct stat st;
    if (fstat(fd, &st) != 0)
        return;
    for (size_t k = 0; k < HELD_MAX; k++)
        if (on ? held[k].dev == 0 && held[k].ino == 0
               : held[k].dev == st.st_dev && held[k].ino == st.st_ino) {
            held[k].dev = on ? st.st_dev : 0;
            held[k].ino = on ? st.st_ino : 0;
            return;
        }
}

static bool held_here(const struct stat *st)
{
    for (size_t k = 0; k < HELD_MAX; k++)
        if (held[k].dev == st->st_dev && held[k].ino == st->st_ino)
            return true;
    return false;
}

/* The pid a lock file holds ("PID\n", or nothing): 0 for none, -1 when the
 * file holds anything else (not a lock file). */
static long pid_in_file(int fd)
{
    char buf[32];
    ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    if (n == 0)
        return 0;
    if (n < 0 || n == (ssize_t)sizeof buf - 1)
        return -1;
    buf[n] = '\0';
    char *end;
    long pid = strtol(buf, &end, 10);
    return end != buf && buf[0] != '-' && buf[0] != '+' && end[0] == '\n' && end[1] == '\0' ? pid
                                                                                            : -1;
}

/* The pid of another process holding a flock on the file fd is open on,
 * as the system lists it (/proc/locks), or 0. */
static long pid_of_flock(int fd)
{
    struct stat st;
    FILE *f = fstat(fd, &st) == 0 ? fopen("/proc/locks", "re") : NULL;
    if (f == NULL)
        return 0;
    char line[256], kind[16];
    long pid = 0;
    while (pid == 0 && fgets(line, sizeof line, f) != NULL) {
        long p;
        unsigned maj, min;
        unsigned long long ino;
        /* "1: FLOCK  ADVISORY  WRITE 1234 fe:00:10953297 0 EOF" */
        if (sscanf(line, "%*d: %15s %*s %*s %ld %x:%x:%llu", kind, &p, &maj, &min, &ino) == 5 &&
            strcmp(kind, "FLOCK") == 0 && p > 0 && p != (long)getpid() && maj == major(st.st_dev) &&
            min == minor(st.st_dev) && ino == (unsigned long long)st.st_ino)
            pid = p;
    }
    fclose(f);
    return pid;
}

static long holder_pid(const cli_lock *l, int fd)
{
    long pid = pid_of_flock(fd);
    if (pid == 0 && !l->in_place)
        pid = pid_in_file(fd);
    return pid > 0 ? pid : 0;
}

static void say_busy(const cli_lock_use *use, long pid)
{
    char p[48] = "";
    if (pid > 0)
        snprintf(p, sizeof p, " (pid %ld)", pid);
    cli_say("%s: error: the %s is in use by another frictris process%s; %s", use->name, use->what,
            p, use->hint);
}

/* Opens the file to lock, never through a link (a file in place: the
 * caller gives a link's target), never a pipe or a device (O_NONBLOCK: a
 * FIFO does not hang); created if absent when create is set, with the
 * owner's write bit whatever the umask (0222: a resume, or the next lock,
 * opens it again for writing; open() would apply the umask), l->created
 * saying so.  -1 with errno. */
static int open_to_lock(cli_lock *l, const char *path, bool create)
{
    int flags = O_RDWR | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK;
    l->created = false;
    for (int tries = 0; tries < 3; tries++) {
        int fd = create ? open(path, flags | O_CREAT | O_EXCL, 0600) : -1;
        if (fd >= 0) {
            (void)fchmod(fd, (mode_t)(cli_new_file_mode() | S_IWUSR));
            l->created = l->in_place;
            return fd;
        }
        if (create && errno != EEXIST)
            return -1;
        fd = open(path, flags);
        if (fd >= 0 || errno != ENOENT || !create)
            return fd; /* ENOENT: removed since, created again */
    }
    return -1;
}

/* What the file opened must be: 0, or an exit status after the message. */
static int check_opened(const cli_lock *l, int fd, const char *path)
{
    struct stat a;
    if (fstat(fd, &a) != 0 || !S_ISREG(a.st_mode)) {
        cli_say(l->in_place ? "%s: error: not a regular file"
                            : "%s: error: not a regular file: the lock file must be one",
                path);
        return EXIT_INPUT;
    }
    if (l->in_place)
        return 0;
    if (a.st_nlink > 1) { /* a hard link: the pid would be written into another file */
        cli_say("%s: error: the lock file has another name (a hard link): remove it", path);
        return EXIT_INPUT;
    }
    if (pid_in_file(fd) < 0) { /* a file of the user's under the lock's name */
        cli_say("%s: error: not a lock file (it holds something else than a pid): remove it", path);
        return EXIT_INPUT;
    }
    return 0;
}

/* flock on fd, at once or waited for (wait); 0, or an exit status after
 * the message. */
static int lock_fd(const cli_lock *l, int fd, const char *path, bool wait, const cli_lock_use *use)
{
    int how = l->exclusive ? LOCK_EX : LOCK_SH;
    if (flock(fd, how | LOCK_NB) == 0)
        return 0;
    if (errno != EWOULDBLOCK) {
        cli_say("%s: error: cannot lock: %s", path, strerror(errno));
        return EXIT_RUNTIME;
    }
    long pid = holder_pid(l, fd);
    if (!wait) {
        say_busy(use, pid);
        return EXIT_RUNTIME;
    }
    char p[48] = "";
    if (pid > 0)
        snprintf(p, sizeof p, " (pid %ld)", pid);
    cli_say("%s: waiting for another frictris process%s to end", use->name, p);
    while (flock(fd, how) != 0)
        if (errno != EINTR) {
            cli_say("%s: error: cannot lock: %s", path, strerror(errno));
            return EXIT_RUNTIME;
        }
    return 0;
}

/* The file to lock could not be opened (errno): why; its exit status. */
static int say_unopened(const cli_lock *l, const char *path, const cli_lock_use *use)
{
    int saved = errno;
    char dir[PATH_MAX];
    struct stat st;
    cli_dirname(path, dir, sizeof dir);
    if (saved == ENOENT && stat(dir, &st) != 0) /* as an output there would say it */
        cli_say("%s: error: cannot create: the directory %s does not exist", use->name, dir);
    else if (l->in_place)
        cli_say("%s: error: cannot open: %s", path, strerror(saved));
    else
        cli_say("%s: error: cannot create the lock file: %s", path, strerror(saved));
    return cli_exit_status(ft_error_of_errno(saved));
}

/* The lock l (its in_place and exclusive set) on the file at path. */
static int take(cli_lock *l, const char *path, bool create, bool wait, const cli_lock_use *use)
{
    for (;;) {
        int fd = open_to_lock(l, path, create);
        if (fd < 0 && l->in_place && errno == ENOENT && !create)
            return 0; /* nothing there to lock: the caller says what is missing */
        if (fd < 0 && !l->in_place && !l->exclusive &&
            (errno == EACCES || errno == EROFS || errno == EPERM))
            return 0; /* a folder nobody can write: nobody is writing it */
        if (fd < 0 && errno == ELOOP && !l->in_place) {
            cli_say("%s: error: the lock file is a symbolic link: remove it", path);
            return EXIT_INPUT;
        }
        if (fd < 0)
            return say_unopened(l, path, use);
        int st = check_opened(l, fd, path);
        if (st == 0)
            st = lock_fd(l, fd, path, wait, use);
        if (st != 0) { /* a file created for a lock refused is another's now */
            close(fd);
            return st;
        }
        /* the file locked must still be the one at the path: its last
         * holder may have removed it meanwhile */
        struct stat a, b;
        if (fstat(fd, &a) == 0 && lstat(path, &b) == 0 && a.st_dev == b.st_dev &&
            a.st_ino == b.st_ino) {
            l->fd = fd;
            held_set(fd, true);
            /* the pid of an exclusive holder of a lock file; a shared one
             * leaves it */
            if (l->exclusive && !l->in_place && ftruncate(fd, 0) == 0) {
                char pid[32];
                int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
                (void)!pwrite(fd, pid, (size_t)n, 0);
            }
            return 0;
        }
        close(fd);
    }
}

/* l set up for path: 0, or EXIT_INPUT after the message. */
static int lock_init(cli_lock *l, const char *path, bool exclusive, bool in_place)
{
    memset(l, 0, sizeof *l);
    l->fd = -1;
    l->exclusive = exclusive;
    l->in_place = in_place;
    if (snprintf(l->path, sizeof l->path, "%s", path) >= (int)sizeof l->path) {
        cli_say("%s: error: path too long", path);
        return EXIT_INPUT;
    }
    return 0;
}

int cli_lock_take(cli_lock *l, const char *path, bool exclusive, bool wait, const cli_lock_use *use)
{
    int st = lock_init(l, path, exclusive, false);
    return st != 0 ? st : take(l, l->path, true, wait, use);
}

int cli_lock_in_place(cli_lock *l, const char *path, bool create, const cli_lock_use *use)
{
    int st = lock_init(l, path, true, true);
    if (st != 0)
        return st;
    /* a file that another process holds through its FILE.lock (a live
     * run's checkpoint, or the one a resume reads), by whatever name */
    char real[PATH_MAX];
    if (realpath(path, real) != NULL && (st = cli_output_in_use(use->name, real)) != 0)
        return st;
    return take(l, l->path, create, false, use);
}

void cli_lock_keep(cli_lock *l) { l->created = false; }

void cli_lock_release(cli_lock *l)
{
    if (l->fd < 0)
        return;
    /* a lock file: its last holder removes it (a shared holder only when
     * it holds it alone); a file in place: only one this lock created and
     * nobody kept.  Either only while it is still the file at the path. */
    struct stat a, b;
    bool here = fstat(l->fd, &a) == 0 && lstat(l->path, &b) == 0 && a.st_dev == b.st_dev &&
                a.st_ino == b.st_ino;
    bool remove = l->in_place ? l->created : l->exclusive || flock(l->fd, LOCK_EX | LOCK_NB) == 0;
    if (here && remove)
        (void)unlink(l->path);
    held_set(l->fd, false);
    close(l->fd);
    l->fd = -1;
}

/* The pid of another process that holds an exclusive lock on the regular
 * file at path (a lock file's own pid where the system does not say; -1
 * when neither does), or 0 when none does. */
static long busy(const char *path, bool in_place)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK | O_NOCTTY);
    if (fd < 0)
        return 0;
    struct stat st;
    long pid = 0;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || held_here(&st)) {
        pid = 0;
    } else if (access("/proc/locks", R_OK) == 0) {
        /* asked, not tried: a probe that took the lock would refuse, for
         * its moment, a process that takes it (an output of its own) */
        pid = pid_of_flock(fd);
    } else if (flock(fd, LOCK_EX | LOCK_NB) != 0 && errno == EWOULDBLOCK) {
        /* LOCK_EX: a shared holder (a resume's RESUMED.lock) is seen too */
        const cli_lock l = {.fd = -1, .in_place = in_place};
        pid = holder_pid(&l, fd);
        pid = pid > 0 ? pid : -1;
    }
    close(fd);
    return pid;
}

int cli_output_in_use(const char *shown, const char *path)
{
    static const char hint[] = "wait for its run to end, or stop it first";
    long pid = busy(path, true);
    /* what a process holds in place: a run's trace, an output's temporary
     * while it is written, or a lock file (its holder's) */
    const char *base = strrchr(path, '/') != NULL ? strrchr(path, '/') + 1 : path;
    size_t blen = strlen(base);
    const char *what = blen > 5 && strcmp(base + blen - 5, ".lock") == 0 ? "lock file"
                       : strstr(base, ".tmp.") != NULL && strchr(base, '@') != NULL
                           ? "temporary output" /* NAME.tmp.PID@HOST.XXXXXX */
                           : "trace";
    char lock[PATH_MAX + 8];
    if (pid == 0 && snprintf(lock, sizeof lock, "%s.lock", path) < (int)sizeof lock) {
        pid = busy(lock, false);
        what = "checkpoint";
    }
    if (pid == 0)
        return 0;
    const cli_lock_use use = {shown, what, hint};
    say_busy(&use, pid);
    return EXIT_RUNTIME;
}

/* ------------------------------------------------ sweep folders (sweepdir.h) */

int sweepdir_lock_take(sweepdir_lock *l, const char *path, const char *folder, bool exclusive,
                       bool wait, const char *hint)
{
    const cli_lock_use use = {folder, "folder", hint};
    return cli_lock_take(l, path, exclusive, wait, &use);
}

void sweepdir_lock_release(sweepdir_lock *l) { cli_lock_release(l); }
