/* spawn.c - a command run through /bin/sh with a time limit (spawn.h).
 *
 * The command gets a process group of its own so that the time limit ends
 * everything it started (a shell, an interpreter, its children), not only
 * the shell; the parent polls waitpid rather than using SIGCHLD or alarm,
 * which would disturb the program's own signal handling. */
#include "spawn.h"
#include "util.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static volatile sig_atomic_t stop_signal;

static void on_stop(int sig) { stop_signal = sig; }

void cli_spawn_stop_install(void) { cli_install_stop_handler(on_stop); }

int cli_spawn_stopped(void) { return (int)stop_signal; }

void cli_spawn_stop_raise(void)
{
    int sig = (int)stop_signal;
    if (sig == 0)
        return;
    cli_install_signal_cleanup();
    (void)raise(sig); /* the cleanup handler ends the program by sig */
}

/* The child: its own group, into dir, its streams redirected, then sh. */
static void child(const char *command, const char *dir, const char *out, const char *err)
{
    (void)setpgid(0, 0);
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
    signal(SIGPIPE, SIG_DFL);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    execl("/bin/sh", "sh", "-c", command, (char *)NULL);
    _exit(127);
}

static void sleep_ms(long ms)
{
    struct timespec ts = {ms / 1000, (ms % 1000) * 1000000L};
    while (nanosleep(&ts, &ts) != 0 && errno == EINTR) {
    }
}

void cli_spawn(const char *command, const char *dir, const char *out, const char *err,
               double timeout, cli_spawned *r)
{
    memset(r, 0, sizeof *r);
    double start = cli_now();
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0) {
        r->code = errno;
        return;
    }
    if (pid == 0)
        child(command, dir, out, err);
    (void)setpgid(pid, pid); /* also here: no race with the kill below */
    r->started = 1;
    int ws = 0;
    long wait = 1;
    for (;;) {
        pid_t got = waitpid(pid, &ws, WNOHANG);
        if (got == pid)
            break;
        if (got < 0 && errno != EINTR) {
            r->started = 0;
            r->code = errno;
            break;
        }
        if (stop_signal != 0 || cli_now() - start >= timeout) {
            (void)kill(-pid, SIGKILL);
            while (waitpid(pid, &ws, 0) < 0 && errno == EINTR) {
            }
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
