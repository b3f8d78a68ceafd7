/* gnuplot.c - gnuplot started through fork and exec (gnuplot.h). */
#include "gnuplot.h"

#include "spawn.h"
#include "util.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

/* Whether file is a regular file that may be executed; a relative one is
 * made absolute (the child changes folder before the exec). */
static bool executable_at(char *file, size_t size)
{
    struct stat st;
    char real[PATH_MAX];
    if (stat(file, &st) != 0 || !S_ISREG(st.st_mode) || access(file, X_OK) != 0)
        return false;
    if (file[0] == '/')
        return true;
    if (realpath(file, real) == NULL || strlen(real) >= size)
        return false;
    memcpy(file, real, strlen(real) + 1);
    return true;
}

bool cli_find_program(const char *name, char *file, size_t size)
{
    const char *path = getenv("PATH");
    if (path == NULL)
        path = "/usr/local/bin:/usr/bin:/bin";
    for (const char *p = path; *p != '\0';) {
        const char *colon = strchr(p, ':');
        size_t n = colon ? (size_t)(colon - p) : strlen(p);
        int k = snprintf(file, size, "%.*s/%s", (int)n, p, name);
        /* an empty entry (the current folder for a shell) is never searched */
        if (n > 0 && k > 0 && (size_t)k < size && executable_at(file, size))
            return true;
        if (colon == NULL)
            break;
        p = colon + 1;
    }
    if (size > 0)
        file[0] = '\0';
    return false;
}

/* The child: into dir, stderr appended to log, then the program at file. */
static void child(const char *file, const char *dir, const char *script, const char *log)
{
    if (chdir(dir) != 0)
        _exit(127);
    int err = open(log, O_WRONLY | O_CREAT | O_APPEND, 0666);
    if (err < 0 || dup2(err, STDERR_FILENO) < 0)
        _exit(127);
    close(err);
    char prog[] = "gnuplot";
    char *argv[] = {prog, (char *)script, NULL};
    cli_signals_for_exec();
    execv(file, argv);
    cli_say("%s: error: cannot run it: %s", file, strerror(errno)); /* into the log */
    _exit(127);
}

int cli_gnuplot(const char *file, const char *dir, const char *script, const char *log)
{
    pid_t pid = cli_fork(false);
    if (pid < 0)
        return 127;
    if (pid == 0)
        child(file, dir, script, log);
    int ws = 0;
    if (cli_wait(pid, &ws, 0) < 0)
        return 127;
    if (WIFEXITED(ws))
        return WEXITSTATUS(ws);
    return WIFSIGNALED(ws) ? 128 + WTERMSIG(ws) : 127;
}
