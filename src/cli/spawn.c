/* spawn.c - the program's processes and signals (spawn.h): the one signal
 * policy of every command, the one registry of the children it forks, and
 * a command run through /bin/sh with a time limit.
 *
 * A stop signal (SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXCPU) ends the
 * program through end_by_signal, or sets the flag of cli_stop_catch for a
 * command that stops at its own pace (a checkpointed run, a sweep,
 * conform).  Every child is forked by cli_fork, recorded until it is
 * reaped, dies with the program (PR_SET_PDEATHSIG), and is ended, then
 * reaped, by end_by_signal before the program ends.  The command of
 * cli_spawn gets a process group of its own so that the time limit ends
 * everything it started (a shell, an interpreter, its children), not only
 * the shell; the parent polls waitpid rather than using SIGCHLD or alarm,
 * which would disturb the program's own signal handling. */
#include "spawn.h"
#include "util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

/* ------------------------------------------------------------ signals */

static const int STOP_SIGNALS[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXCPU};
#define N_STOP (sizeof STOP_SIGNALS / sizeof STOP_SIGNALS[0])

/* How long the children have to end after the SIGTERM of a stop before
 * they are killed (a sweep's run writes its checkpoint meanwhile). */
#define CHILD_GRACE_SECONDS 5.0

static void stop_set(sigset_t *set)
{
    sigemptyset(set);
    for (size_t i = 0; i < N_STOP; i++)
        sigaddset(set, STOP_SIGNALS[i]);
}

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}

/* ----------------------------------------------------------- children */

/* The children not yet reaped: pid, or -pid for one that leads a process
 * group of its own (signalled whole); 0 a free slot.  Sized for the
 * largest -j (1024) and a few more. */
#define MAX_CHILDREN 1100
static volatile pid_t children[MAX_CHILDREN];
static volatile sig_atomic_t n_slots = 0; /* the slots used so far */

static void child_add(pid_t entry)
{
    for (sig_atomic_t k = 0; k < n_slots; k++)
        if (children[k] == 0) {
            children[k] = entry;
            return;
        }
    if (n_slots < MAX_CHILDREN) {
        children[n_slots] = entry;
        n_slots++;
    } /* else: beyond every -j; PR_SET_PDEATHSIG still ends it */
}

static void child_remove(pid_t pid)
{
    for (sig_atomic_t k = 0; k < n_slots; k++)
        if (children[k] == pid || children[k] == -pid)
            children[k] = 0;
}

pid_t cli_fork(bool group)
{
    sigset_t block, old;
    stop_set(&block);
    fflush(NULL); /* nothing buffered is written twice */
    sigprocmask(SIG_BLOCK, &block, &old);
    pid_t parent = getpid(), pid = fork();
    int saved = errno;
    if (pid == 0) {
        /* the parent's children and temporaries are not this process's */
        for (sig_atomic_t k = 0; k < n_slots; k++)
            children[k] = 0;
        n_slots = 0;
        cli_forget_all_temporaries();
        if (group)
            (void)setpgid(0, 0);
        cli_install_signal_cleanup();
#ifdef __linux__
        /* the program's death, even by SIGKILL, ends its children */
        (void)prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (getppid() != parent)
            (void)raise(SIGTERM); /* it died before the prctl: delivered below */
#else
        (void)parent;
#endif
    } else if (pid > 0) {
        if (group)
            (void)setpgid(pid, pid); /* also here: no race with a kill */
        child_add(group ? -pid : pid);
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    errno = saved;
    return pid;
}

pid_t cli_wait(pid_t pid, int *ws, int options)
{
    pid_t got;
    while ((got = waitpid(pid, ws, options)) < 0 && errno == EINTR) {
    }
    if (got > 0)
        child_remove(got);
    return got;
}

void cli_children_signal(int sig)
{
    int saved = errno;
    for (sig_atomic_t k = 0; k < n_slots; k++)
        if (children[k] != 0) {
            (void)kill(children[k], sig);
            /* a stopped child (SIGSTOP: a batch system's suspend, a
             * debugger) acts on a stop signal only once continued */
            if (sig == SIGTERM)
                (void)kill(children[k], SIGCONT);
        }
    errno = saved;
}

/* Whether child slot k is gone: reaped now (a group's leftovers killed). */
static bool child_reaped(sig_atomic_t k)
{
    pid_t entry = children[k], pid = entry < 0 ? -entry : entry;
    if (entry == 0)
        return true;
    pid_t got = waitpid(pid, NULL, WNOHANG);
    if (got == 0 || (got < 0 && errno == EINTR))
        return false;
    if (entry < 0)
        (void)kill(entry, SIGKILL); /* what the group's leader left behind */
    children[k] = 0;
    return true;
}

void cli_children_end(void)
{
    int saved = errno;
    cli_children_signal(SIGTERM);
    double start = cli_now();
    bool killed = false;
    for (;;) {
        bool left = false;
        for (sig_atomic_t k = 0; k < n_slots; k++)
            left |= !child_reaped(k);
        double waited = cli_now() - start;
        if (!left || waited > CHILD_GRACE_SECONDS + 2.0)
            break; /* a child that not even SIGKILL ends (a dead disk) */
        if (!killed && waited > CHILD_GRACE_SECONDS) {
            cli_children_signal(SIGKILL);
            killed = true;
        }
        sleep_ms(5);
    }
    errno = saved;
}

/* -------------------------------------------------------- the policy */

/* A stop signal that ends the program: its children ended and reaped, its
 * temporaries removed, then the signal's default action (SIGXCPU's is
 * SIGTERM's: no core file).  Async-signal-safe. */
static void end_by_signal(int sig)
{
    cli_children_end();
    cli_remove_temporaries();
    int as = sig == SIGXCPU ? SIGTERM : sig;
    signal(as, SIG_DFL);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, as);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
    (void)raise(as);
    _exit(128 + as);
}

void cli_install_handler(int sig, void (*handler)(int), struct sigaction *old)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(sig, &sa, old);
}

void cli_install_stop_handler(void (*handler)(int))
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = handler;
    stop_set(&sa.sa_mask); /* one stop at a time */
    for (size_t i = 0; i < N_STOP; i++) {
        struct sigaction now;
        /* A SIGPIPE the caller ignores stays ignored: a closed pipe is then
         * a failed write (EPIPE), reported with exit status 1. */
        if (STOP_SIGNALS[i] == SIGPIPE && sigaction(SIGPIPE, NULL, &now) == 0 &&
            now.sa_handler == SIG_IGN)
            continue;
        (void)sigaction(STOP_SIGNALS[i], &sa, NULL);
    }
    /* A file over the size limit (ulimit -f): the write fails with EFBIG
     * and is reported, instead of the signal ending the program. */
    signal(SIGXFSZ, SIG_IGN);
}

void cli_install_signal_cleanup(void) { cli_install_stop_handler(end_by_signal); }

void cli_signals_for_exec(void)
{
    for (size_t i = 0; i < N_STOP; i++)
        signal(STOP_SIGNALS[i], SIG_DFL);
    signal(SIGXFSZ, SIG_DFL);
    sigset_t all;
    stop_set(&all);
    sigprocmask(SIG_UNBLOCK, &all, NULL);
}

static volatile sig_atomic_t stop_signal;

static void on_stop(int sig) { stop_signal = sig; }

void cli_stop_catch(void) { cli_install_stop_handler(on_stop); }

int cli_stopped(void) { return (int)stop_signal; }

int cli_stop_release(void)
{
    cli_install_signal_cleanup();
    return (int)stop_signal;
}

void cli_stop_raise(void)
{
    int sig = cli_stop_release();
    if (sig != 0)
        (void)raise(sig); /* the cleanup handler ends the program by sig */
}

/* The watcher of a conform command (cli_spawn's child): the leader of the
 * group conform ends, a child subreaper (Linux), with sh in a group of its
 * own.  Its stop only marks: the sweep runs outside the handler. */
static volatile sig_atomic_t watcher_stopped;

static void watcher_stop(int sig)
{
    (void)sig;
    watcher_stopped = 1;
}

/* SIGKILL to each process whose parent is this one (read from /proc; the
 * orphans of the command come here, the watcher being their subreaper);
 * the number of them. */
static int kill_own_children(void)
{
    int n = 0;
#ifdef __linux__
    DIR *d = opendir("/proc");
    struct dirent *de;
    pid_t self = getpid();
    while (d != NULL && (de = readdir(d)) != NULL) {
        if (de->d_name[0] < '1' || de->d_name[0] > '9')
            continue;
        char path[64], buf[512];
        snprintf(path, sizeof path, "/proc/%.20s/stat", de->d_name);
        int fd = open(path, O_RDONLY | O_CLOEXEC);
        ssize_t len = fd >= 0 ? read(fd, buf, sizeof buf - 1) : -1;
        if (fd >= 0)
            close(fd);
        if (len <= 0)
            continue;
        buf[len] = '\0';
        const char *paren = strrchr(buf, ')'); /* "PID (COMM) S PPID ..." */
        char state;
        long ppid;
        if (paren != NULL && sscanf(paren + 1, " %c %ld", &state, &ppid) == 2 && ppid == self) {
            (void)kill((pid_t)atol(de->d_name), SIGKILL);
            n++;
        }
    }
    if (d != NULL)
        closedir(d);
#endif
    return n;
}

/* Ends the whole command: sh's group, then every descendant that left it
 * (setsid, setpgid), as each comes to the watcher; all reaped. */
static void watcher_sweep(pid_t sh)
{
    (void)kill(-sh, SIGKILL);
    for (int round = 0; round < 2000; round++) {
        int n = kill_own_children();
        while (waitpid(-1, NULL, WNOHANG) > 0)
            ;
        if (n == 0 && waitpid(-1, NULL, WNOHANG) < 0 && errno == ECHILD)
            return;
        sleep_ms(1);
    }
}

/* The watcher's end: the status of sh, as it ended (conform sees the
 * command's own status through it). */
static void watcher_end(int ws)
{
    if (WIFSIGNALED(ws)) {
        int sig = WTERMSIG(ws);
        signal(sig, SIG_DFL);
        sigset_t one;
        sigemptyset(&one);
        sigaddset(&one, sig);
        sigprocmask(SIG_UNBLOCK, &one, NULL);
        (void)raise(sig);
    }
    _exit(WIFEXITED(ws) ? WEXITSTATUS(ws) : 126);
}

/* The watcher's life: sh -c command in a group of its own; when sh ends,
 * or on a stop (conform's death: PR_SET_PDEATHSIG reaches only this
 * process; or conform's SIGTERM), every process of the command is killed
 * (FORMATS.md section 6, "Signals"). */
static void watch(const char *command)
{
#ifdef __linux__
    (void)prctl(PR_SET_CHILD_SUBREAPER, 1);
#endif
    sigset_t block, old;
    stop_set(&block);
    sigprocmask(SIG_BLOCK, &block, &old);
    for (size_t k = 0; k < N_STOP; k++)
        cli_install_handler(STOP_SIGNALS[k], watcher_stop, NULL);
    pid_t sh = fork();
    if (sh == 0) {
        (void)setpgid(0, 0);
        cli_signals_for_exec();
        sigprocmask(SIG_SETMASK, &old, NULL);
        execl("/bin/sh", "sh", "-c", command, (char *)NULL);
        _exit(127);
    }
    if (sh < 0)
        _exit(126);
    (void)setpgid(sh, sh);                /* also here: no race with the sweep */
    sigprocmask(SIG_SETMASK, &old, NULL); /* a stop pending since the fork: delivered here */
    int ws = 0;
    while (waitpid(sh, &ws, 0) < 0) {
        if (errno != EINTR || watcher_stopped) {
            watcher_sweep(sh);
            _exit(128 + SIGTERM);
        }
    }
    watcher_sweep(sh); /* what the command left behind */
    watcher_end(ws);
}

/* The child of cli_spawn: into dir, its streams redirected, then the
 * watcher of sh -c command. */
static void child(const char *command, const char *dir, const char *out, const char *err)
{
    int in = open("/dev/null", O_RDONLY);
    int o = open(out, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    int e = open(err, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    /* With conform's own 0, 1 or 2 closed, open() returns those numbers:
     * in < o < e, so the dup2 in this order never overwrites a source
     * still needed, and only descriptors above 2 are closed afterwards. */
    if (in < 0 || o < 0 || e < 0 || dup2(in, STDIN_FILENO) < 0 || dup2(o, STDOUT_FILENO) < 0 ||
        dup2(e, STDERR_FILENO) < 0 || chdir(dir) != 0)
        _exit(126);
    const int fds[3] = {in, o, e};
    for (int k = 0; k < 3; k++)
        if (fds[k] > STDERR_FILENO)
            close(fds[k]);
    watch(command);
}

/* Ends the watcher pid and its command: SIGTERM (the watcher kills every
 * process of the command), SIGKILL to its group after 2 s; reaped. */
static void end_watcher(pid_t pid, int *ws)
{
    (void)kill(-pid, SIGTERM);
    for (int k = 0; k < 2000; k++) {
        if (cli_wait(pid, ws, WNOHANG) == pid)
            return;
        sleep_ms(1);
    }
    (void)kill(-pid, SIGKILL);
    (void)cli_wait(pid, ws, 0);
}

void cli_spawn(const char *command, const char *dir, const char *out, const char *err,
               double timeout, cli_spawned *r)
{
    memset(r, 0, sizeof *r);
    double start = cli_now();
    pid_t pid = cli_fork(true);
    if (pid < 0) {
        r->code = errno;
        return;
    }
    if (pid == 0)
        child(command, dir, out, err);
    r->started = 1;
    int ws = 0;
    long wait = 1;
    for (;;) {
        pid_t got = cli_wait(pid, &ws, WNOHANG);
        if (got == pid)
            break;
        if (got < 0 && errno != EINTR) {
            r->started = 0;
            r->code = errno;
            break;
        }
        if (stop_signal != 0 || cli_now() - start >= timeout) {
            end_watcher(pid, &ws);
            r->timed_out = stop_signal == 0;
            r->stopped = stop_signal != 0;
            break;
        }
        sleep_ms(wait);
        wait = wait < 20 ? wait * 2 : 20; /* quick commands are seen quickly */
    }
    (void)kill(-pid, SIGKILL); /* what the command left behind */
    r->seconds = cli_now() - start;
    if (r->timed_out || r->stopped || !r->started)
        return;
    if (WIFEXITED(ws)) {
        r->exited = 1;
        r->code = WEXITSTATUS(ws);
    } else if (WIFSIGNALED(ws)) {
        r->signalled = 1;
        r->code = WTERMSIG(ws);
    }
}

void cli_spawned_text(const cli_spawned *r, double timeout, char *buf, size_t size)
{
    if (!r->started)
        snprintf(buf, size, "could not start /bin/sh: %s", strerror(r->code));
    else if (r->timed_out)
        snprintf(buf, size, "no result within %g s (killed)", timeout);
    else if (r->stopped)
        snprintf(buf, size, "killed: conform was interrupted");
    else if (r->signalled)
        snprintf(buf, size, "killed by signal %d (%s)", r->code, strsignal(r->code));
    else if (r->exited && r->code == 126)
        snprintf(buf, size,
                 "exit status 126 (could not be run, or its folder or files could not "
                 "be opened)");
    else if (r->exited && r->code == 127)
        snprintf(buf, size, "exit status 127 (command not found)");
    else
        snprintf(buf, size, "exit status %d", r->code);
}

int cli_shell_quote(const char *path, char *buf, size_t size)
{
    size_t n = 0;
    if (size < 3)
        return -1;
    buf[n++] = '\'';
    for (const char *p = path; *p; p++) {
        const char *piece = *p == '\'' ? "'\\''" : NULL;
        size_t len = piece ? 4 : 1;
        if (n + len + 2 > size)
            return -1;
        if (piece)
            memcpy(buf + n, piece, len);
        else
            buf[n] = *p;
        n += len;
    }
    buf[n++] = '\'';
    buf[n] = '\0';
    return 0;
}
