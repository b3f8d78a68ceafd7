/* gnuplot.c - gnuplot started through fork and exec (gnuplot.h). */
#include "gnuplot.h"

#include "util.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

bool cli_on_path(const char *name)
{
    const char *path = getenv("PATH");
    if (path == NULL || path[0] == '\0')
        path = "/usr/local/bin:/usr/bin:/bin";
    for (const char *p = path;;) {
        const char *colon = strchr(p, ':');
        size_t n = colon ? (size_t)(colon - p) : strlen(p);
        char file[PATH_MAX];
        /* an empty entry is the current directory */
        snprintf(file, sizeof file, "%.*s%s%s", (int)n, p, n ? "/" : "", name);
        struct stat st;
        if (stat(file, &st) == 0 && S_ISREG(st.st_mode) && access(file, X_OK) == 0)
            return true;
        if (colon == NULL)
            return false;
        p = colon + 1;
    }
}

/* The child: into dir, stderr appended to log. */
static void child(const char *dir, const char *script, const char *log)
{
    if (chdir(dir) != 0)
        _exit(127);
    int err = open(log, O_WRONLY | O_CREAT | O_APPEND, 0666);
    if (err < 0 || dup2(err, STDERR_FILENO) < 0)
        _exit(127);
    close(err);
    char prog[] = "gnuplot";
    char *argv[] = {prog, (char *)script, NULL};
    execvp(prog, argv);
    _exit(127);
}

int cli_gnuplot(const char *dir, const char *script, const char *log)
{
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0)
        return 127;
    if (pid == 0)
        child(dir, script, log);
    int ws = 0;
    while (waitpid(pid, &ws, 0) < 0)
        if (errno != EINTR)
            return 127;
    if (WIFEXITED(ws))
        return WEXITSTATUS(ws);
    return WIFSIGNALED(ws) ? 128 + WTERMSIG(ws) : 127;
}
