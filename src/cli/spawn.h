/* spawn.h - another program run through /bin/sh with a time limit
 * (frictris conform): the program owns processes, the libraries never do. */
#ifndef FT_CLI_SPAWN_H
#define FT_CLI_SPAWN_H

#include <stddef.h>

/* How a command ended. */
typedef struct cli_spawned {
    int started;   /* 0: fork or exec of /bin/sh failed (errno in code) */
    int exited;    /* 1: exit status in code */
    int signalled; /* 1: killed by signal code */
    int timed_out; /* 1: killed at the time limit */
    int stopped;   /* 1: killed because a stop signal came (below) */
    int code;
    double seconds; /* wall time */
} cli_spawned;

/* Runs `/bin/sh -c command` in the folder dir, standard input from
 * /dev/null, standard output and error into the files out and err
 * (created or truncated), in a process group of its own; at timeout
 * seconds the group is killed (SIGKILL), and so is what the command left
 * running when it ends.  Fills r; never fails otherwise. */
void cli_spawn(const char *command, const char *dir, const char *out, const char *err,
               double timeout, cli_spawned *r);

/* A stop signal (SIGINT, SIGTERM, SIGHUP, SIGPIPE) for a program that runs
 * commands: install makes it set a flag instead of ending the program;
 * cli_spawn then kills the command's group at once and returns, and the
 * caller sees cli_spawn_stopped() (the signal, or 0), cleans up, and calls
 * cli_spawn_stop_raise(), which ends the program by that signal (the
 * handlers of cli_install_signal_cleanup are restored first). */
void cli_spawn_stop_install(void);
int cli_spawn_stopped(void);
void cli_spawn_stop_raise(void);

/* "exit status 3", "killed by signal 11 (Segmentation fault)", "no
 * result within 60 s", "could not start /bin/sh: ...", into buf. */
void cli_spawned_text(const cli_spawned *r, double timeout, char *buf, size_t size);

/* path single-quoted for /bin/sh (' becomes '\''), into buf; 0, or -1 if
 * it does not fit. */
int cli_shell_quote(const char *path, char *buf, size_t size);

#endif /* FT_CLI_SPAWN_H */
