/* spawn.h - the program's processes and signals: the children it forks,
 * and another program run through /bin/sh with a time limit (frictris
 * conform).  The program owns processes and signals, the libraries never
 * do.  The signal policy itself (util.h: cli_install_signal_cleanup,
 * cli_install_stop_handler) is spawn.c's too. */
#ifndef FT_CLI_SPAWN_H
#define FT_CLI_SPAWN_H

#include <stdbool.h>
#include <stddef.h>
#include <sys/types.h>

/* ---------------------------------------------------------- children */

/* fork(), for every child the program starts: the child is recorded in
 * the program's one registry until cli_wait reaps it, so that a stop
 * signal that ends the program ends it first (SIGTERM, SIGKILL after 5 s,
 * reaped: cli_children_end).  The stop signals are blocked across the
 * fork, so that none comes between the fork and the record.  group: the
 * child leads a process group of its own, which is signalled whole.  In
 * the child (0 returned): the registry and the parent's temporaries
 * emptied, the handlers of cli_install_signal_cleanup, and, on Linux,
 * PR_SET_PDEATHSIG SIGTERM: the program's death, even by SIGKILL, ends it
 * (a parent already gone when it is set sends the SIGTERM at once).
 * Returns as fork() does (-1 with errno). */
pid_t cli_fork(bool group);
/* waitpid(pid, ws, options), again after EINTR; a child it reaps leaves
 * the registry. */
pid_t cli_wait(pid_t pid, int *ws, int options);
/* Sends sig to every child in the registry (to the group of one that
 * leads its own).  Async-signal-safe. */
void cli_children_signal(int sig);
/* SIGTERM to every child in the registry, up to 5 s for them to end, then
 * SIGKILL; reaps them.  Async-signal-safe (the stop handler calls it). */
void cli_children_end(void);
/* In a child, before exec: the stop signals and SIGXFSZ back to their
 * default actions and unblocked (an ignored signal stays ignored across
 * exec, and the program ignores SIGXFSZ). */
void cli_signals_for_exec(void);

/* ------------------------------------------------------- stop signals */

/* A stop signal (SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGXCPU) for a command
 * that stops at its own pace (a sweep, conform): cli_stop_catch makes it
 * set a flag instead of ending the program; the command sees cli_stopped()
 * (the signal, or 0), passes it on to its children, cleans up, and calls
 * cli_stop_release() (the handlers of cli_install_signal_cleanup back;
 * returns cli_stopped()) or cli_stop_raise(), which then ends the program
 * by that signal.  cli_spawn kills its command's group at once when the
 * flag is set. */
void cli_stop_catch(void);
int cli_stopped(void);
int cli_stop_release(void);
void cli_stop_raise(void);

/* ----------------------------------------------------------- commands */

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

/* Runs `/bin/sh -c command` (a child of cli_fork) in the folder dir, standard input from
 * /dev/null, standard output and error into the files out and err
 * (created or truncated), in a process group of its own; at timeout
 * seconds the group is killed (SIGKILL), and so is what the command left
 * running when it ends.  Fills r; never fails otherwise. */
void cli_spawn(const char *command, const char *dir, const char *out, const char *err,
               double timeout, cli_spawned *r);

/* "exit status 3", "killed by signal 11 (Segmentation fault)", "no
 * result within 60 s", "could not start /bin/sh: ...", into buf. */
void cli_spawned_text(const cli_spawned *r, double timeout, char *buf, size_t size);

/* path single-quoted for /bin/sh (' becomes '\''), into buf; 0, or -1 if
 * it does not fit. */
int cli_shell_quote(const char *path, char *buf, size_t size);

#endif /* FT_CLI_SPAWN_H */
