/* lock.c - the lock of a sweep folder, or of an output folder being built
 * (sweepdir.h; spec/FORMATS.md section 8, "Locks"): flock(2) on a lock
 * file, exclusive for a process that writes, shared for one that reads.
 * The holder of an exclusive lock writes its pid into the file, for the
 * message of a process refused; the last holder removes the file, and a
 * process that locked a file since removed (its inode no longer at the
 * path) locks the new one instead.  A lock file that is a symbolic link,
 * or has another name (a hard link), is refused: never written through. */
#define _DEFAULT_SOURCE /* flock */
#include "sweepdir.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

/* The pid the lock file holds, or 0. */
static long holder_pid(int fd)
{
    char buf[32];
    ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    if (n <= 0)
        return 0;
    buf[n] = '\0';
    char *end;
    long pid = strtol(buf, &end, 10);
    return end != buf && *end == '\n' && pid > 0 ? pid : 0;
}

static void say_busy(const char *folder, const char *how, long pid)
{
    char p[48] = "";
    if (pid > 0)
        snprintf(p, sizeof p, " (pid %ld)", pid);
    cli_say("%s: error: the folder is in use by another frictris process%s; %s", folder, p, how);
}

int sweepdir_lock_take(sweepdir_lock *l, const char *path, const char *folder, bool exclusive,
                       bool wait, const char *hint)
{
    memset(l, 0, sizeof *l);
    l->fd = -1;
    if (snprintf(l->path, sizeof l->path, "%s", path) >= (int)sizeof l->path) {
        cli_say("%s: error: path too long", path);
        return EXIT_INPUT;
    }
    l->exclusive = exclusive;
    bool said_waiting = false;
    for (;;) {
        /* never through a link (it would write the file it points to),
         * never a pipe or a device (O_NONBLOCK: a FIFO does not hang) */
        int fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK, 0666);
        if (fd < 0 && !exclusive && (errno == EACCES || errno == EROFS || errno == EPERM))
            return 0; /* a folder nobody can write: nobody is writing it */
        if (fd < 0 && errno == ELOOP) {
            cli_say("%s: error: the lock file is a symbolic link: remove it", path);
            return EXIT_INPUT;
        }
        if (fd < 0) {
            cli_say("%s: error: cannot create the lock file: %s", path, strerror(errno));
            return EXIT_INPUT;
        }
        struct stat a, b;
        if (fstat(fd, &a) != 0 || !S_ISREG(a.st_mode)) {
            cli_say("%s: error: not a regular file: the lock file must be one", path);
            close(fd);
            return EXIT_INPUT;
        }
        if (a.st_nlink > 1) { /* a hard link: the pid would be written into another file */
            cli_say("%s: error: the lock file has another name (a hard link): remove it", path);
            close(fd);
            return EXIT_INPUT;
        }
        int how = exclusive ? LOCK_EX : LOCK_SH;
        if (flock(fd, how | LOCK_NB) != 0) {
            if (errno != EWOULDBLOCK) {
                cli_say("%s: error: cannot lock: %s", path, strerror(errno));
                close(fd);
                return EXIT_RUNTIME;
            }
            long pid = holder_pid(fd);
            if (!wait) {
                say_busy(folder, hint, pid);
                close(fd);
                return EXIT_RUNTIME;
            }
            if (!said_waiting) {
                char p[48] = "";
                if (pid > 0)
                    snprintf(p, sizeof p, " (pid %ld)", pid);
                cli_say("%s: waiting for another frictris process%s to end", folder, p);
                said_waiting = true;
            }
            while (flock(fd, how) != 0) {
                if (errno != EINTR) {
                    cli_say("%s: error: cannot lock: %s", path, strerror(errno));
                    close(fd);
                    return EXIT_RUNTIME;
                }
            }
        }
        /* the file locked must still be the one at the path: its last
         * holder may have removed it meanwhile */
        if (lstat(path, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino) {
            l->fd = fd;
            /* the pid of an exclusive holder; a shared one leaves it */
            if (exclusive && ftruncate(fd, 0) == 0) {
                char pid[32];
                int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());
                (void)!pwrite(fd, pid, (size_t)n, 0);
            }
            return 0;
        }
        close(fd);
    }
}

void sweepdir_lock_release(sweepdir_lock *l)
{
    if (l->fd < 0)
        return;
    /* a shared holder removes the file only when it holds it alone */
    if (l->exclusive || flock(l->fd, LOCK_EX | LOCK_NB) == 0)
        (void)unlink(l->path);
    close(l->fd);
    l->fd = -1;
}
