/* util.h - what the frictris program's commands share: one-line messages
 * and exit statuses, input files read with caps, outputs written through a
 * temporary and renamed into place, scenes loaded with the places of their
 * keys, options.  The program uses the libraries' public headers only. */
#ifndef FT_CLI_UTIL_H
#define FT_CLI_UTIL_H

#include "frictris/frictris.h"

#include <limits.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>

#define EXIT_RUNTIME 1 /* a runtime failure: an output device, memory */
#define EXIT_INPUT 2   /* bad usage or bad input */
#define EXIT_STOPPED 3 /* a checkpointed run stopped by a signal after its checkpoint */

/* ------------------------------------------------------------ messages */

/* "frictris: " and the text as one line on stderr (control characters
 * shown as \xNN). */
void cli_say_v(const char *fmt, va_list ap);
void cli_say(const char *fmt, ...) FT_PRINTF(1, 2);
/* A usage error, "frictris: error: TEXT (see frictris --help)"; returns
 * EXIT_INPUT. */
int cli_usage_error(const char *fmt, ...) FT_PRINTF(1, 2);
/* The exit status of an error: 0 for FT_OK, 1 for the runtime failures
 * (FT_ERR_NOMEM, FT_ERR_IO), 2 for everything the input or the usage
 * caused (spec/FORMATS.md section 6). */
int cli_exit_status(ft_error err);
/* The exit status of a failed system call with errno e, the one class of
 * every command (ft_error_of_errno, FORMATS.md section 6): 1 when the
 * machine is the cause (ENOSPC, EIO, EDQUOT, EFBIG, EMFILE, ENFILE,
 * ENOBUFS, ENOMEM), 2 when the path or the file is (ENOENT, EACCES,
 * EROFS, ...). */
int cli_errno_status(int e);
/* Prints a diagnostic; returns its exit status. */
int cli_report(const ft_diag *diag);

/* --------------------------------------------------------------- paths */

/* The one validator of the paths a user gives (spec/FORMATS.md section 6):
 * every path from argv, a scene, a sweep file or an index passes here
 * before it reaches the file system (cli_read_file, cli_output_open,
 * cli_output_open_in and cli_mkdirs call it too).  Refuses NULL or an
 * empty path ("WHAT needs a path, not an empty string", a usage error)
 * and one of PATH_MAX bytes or more.  what: how the path was given, e.g.
 * "option '--out'".  Returns 0, or EXIT_INPUT after the message. */
int cli_path_check(const char *path, const char *what);

/* --------------------------------------------------------------- input */

/* The one opener of every file the program reads (spec/FORMATS.md section
 * 6, "Inputs"): a file the user names, one a folder holds, one an index or
 * a scene names.  Only a regular file is opened: what stat (lstat with
 * O_NOFOLLOW in flags) finds is checked before the open, so that a device
 * is never opened, and the descriptor again (fstat), opened with
 * O_NONBLOCK so that a FIFO put in its place meanwhile is not waited for;
 * the descriptor returned blocks.  flags: added to O_RDONLY | O_NOCTTY |
 * O_CLOEXEC (O_NOFOLLOW: a link is refused).  Returns the descriptor, with
 * *st (may be NULL) its status; or -1 with errno (EISDIR for a folder,
 * EINVAL for another file that is not regular, else the open's) and why
 * (size bytes; may be NULL) the reason as the messages give it: "cannot
 * read: WHY", "is a directory, not a file", "is a FIFO, not a regular
 * file" (a character device, a block device, a socket, a symbolic
 * link). */
struct stat;
int cli_open_regular(const char *path, int flags, struct stat *st, char *why, size_t size);

/* Reads a whole file of at most cap bytes (NUL-terminated, malloc'ed; free
 * it).  ref (may be NULL) is where the path came from, for messages.  It
 * is opened by cli_open_regular: what is not a regular file is refused,
 * "PATH: error: WHY" (at ref: "REF: error: the map PATH: WHY"), but for a
 * path that names an open descriptor (/dev/stdin, /dev/fd/N,
 * /proc/self/fd/N: standard input or a pipe asked for by name), read as
 * it stands.  The file standard output writes to (`1<>FILE`) is refused
 * too.  Returns 0, or an exit status after a message. */
int cli_read_file(const char *path, size_t cap, const ft_diag *ref, char **out, size_t *len);
/* Reads the file at path as a stream: feed(ctx, bytes, n) for each piece,
 * in order, until the end or until feed returns non-zero (an exit status,
 * after its message), which is returned.  The open and read errors are
 * cli_read_file's. */
typedef int (*cli_feed)(void *ctx, const char *bytes, size_t n);
int cli_stream_file(const char *path, const ft_diag *ref, cli_feed feed, void *ctx);
/* Reads and checks a map file. */
int cli_load_map(const char *path, const ft_diag *ref, ft_config **cfg);
/* A reader of one of io's formats: parses text[0 .. len) of the file named
 * file (paths in it relative to base_dir, the file's folder) into out. */
typedef ft_error (*cli_parser)(const char *text, size_t len, const char *file, const char *base_dir,
                               void *out, ft_diag *diag);
/* Reads the file at path (at most cap bytes; ref as cli_read_file) and
 * parses it with parse into out; 0, or the exit status after the message. */
int cli_parse_file(const char *path, size_t cap, const ft_diag *ref, cli_parser parse, void *out);

/* -------------------------------------------------------------- output */

/* An output destination: stdout, a device written in place, or a regular
 * file written through a temporary and renamed on success. */
typedef struct cli_output {
    const char *path; /* NULL: stdout; else points to path_copy */
    char path_copy[PATH_MAX];
    char target[PATH_MAX]; /* a symbolic link's target, which is replaced */
    char tmp[PATH_MAX + 32];
    FILE *f;
    bool quiet;    /* finish reports no write error (another output of the
                   command has reported one: one message per failure) */
    bool sync;     /* finish fsyncs the file, commit its folder after the rename */
    bool reported; /* its failure was reported (cli_output_failed): not again */
    unsigned long long tmp_dev, tmp_ino; /* the temporary's file: commit renames
                                            only that one (FORMATS.md 6, "Locks") */
} cli_output;

/* Opens o for path (NULL or "-": stdout; option names the option that gave
 * the path, for messages); finish flushes and closes (a write error is
 * reported: EXIT_RUNTIME); commit renames the temporary into place (keep)
 * or removes it; close = finish + commit.  Each returns 0 or an exit
 * status after a message. */
int cli_output_open(cli_output *o, const char *path, const char *option);
/* The open descriptor a path names (/dev/stdout, /dev/stderr, /dev/fd/N,
 * /proc/self/fd/N), which an output writes where it stands; -1 for any
 * other path. */
int cli_descriptor_of(const char *path);
int cli_output_finish(cli_output *o);
/* Reports that a write to o failed with errno err (0: EIO), "PATH: error:
 * write failed: WHY" (standard output's once for the program), unless o
 * is quiet or reported already; o is reported afterwards, so that its
 * finish reports nothing more: one message per failure.  Returns EXIT_RUNTIME. */
int cli_output_failed(cli_output *o, int err);
int cli_output_commit(cli_output *o, bool keep);
int cli_output_close(cli_output *o, bool keep);
/* The files of one command: paths[i] (NULL or "-": standard output) for
 * the option labels[i] (e.g. "--trace"), for each i whose bit is set in
 * given (n <= 16); those whose bit is set in inputs are files it reads.
 * Refuses two outputs that reach the same file, after following symbolic
 * links as cli_output_open does: both standard output (also as
 * /dev/stdout), the same existing file (its device and inode, whatever the
 * names), or the same new file (the same folder and name); and an output
 * that is one of the inputs.  Character devices (/dev/null) may take
 * several outputs.  Returns 0, or EXIT_INPUT after the message. */
int cli_outputs_distinct(const char *const *paths, const char *const *labels, size_t n,
                         unsigned given, unsigned inputs);
/* The end of every command (ft_cli_main): flushes stdout; a write error
 * not yet reported is reported ("standard output: error: write failed:
 * WHY") and turns a status of 0 into EXIT_RUNTIME.  Returns the status. */
int cli_stdout_finish(int status);
/* dir/name through a cli_output; the option name in messages is `what`. */
int cli_output_open_in(cli_output *o, const char *dir, const char *name, const char *what);

/* The mode of a new file: 0666 less the umask (FORMATS.md section 6). */
unsigned cli_new_file_mode(void);
/* The file that output to path reaches, as cli_output_open follows a
 * symbolic link (FORMATS.md section 6, "Links"): its target into resolved
 * ("" when path is not a link, or a link to what is not a regular file).
 * 0, or EXIT_INPUT after the message (a link into a missing folder). */
int cli_output_target(const char *path, char *resolved, size_t size);

/* ------------------------------------------------------------- locks */

/* A lock (lock.c; FORMATS.md section 6, "Locks"): flock(2) on a lock file
 * of its own, or on a file locked in place (a checkpointed run's trace). */
typedef struct cli_lock {
    int fd; /* -1: not held */
    bool exclusive;
    bool in_place; /* the file itself, not a lock file of its own */
    bool created;  /* in place: created by this lock, and removed by its release
                      unless kept (cli_lock_keep) */
    char path[PATH_MAX];
} cli_lock;

/* Who a refusal names: "NAME: error: the WHAT is in use by another
 * frictris process (pid N); HINT" (the pid where it is known). */
typedef struct cli_lock_use {
    const char *name, *what, *hint;
} cli_lock_use;

/* The lock file at path, exclusive (the holder's pid written in it) or
 * shared; a lock another process holds is waited for (wait: "NAME:
 * waiting for another frictris process (pid N) to end"), or refused at
 * once with use's message, EXIT_RUNTIME.  A lock file that is a symbolic
 * link, has another name, is not a regular file or holds anything but a
 * pid is refused, EXIT_INPUT, and never written.  A shared lock in a
 * folder that cannot be written is not needed: 0 with nothing held.
 * 0, or an exit status after the message. */
int cli_lock_take(cli_lock *l, const char *path, bool exclusive, bool wait,
                  const cli_lock_use *use);
/* An exclusive lock on the regular file at path itself (not followed if a
 * link: give its target), opened read-write and never cut; created if
 * absent when create is set (mode 0666 less the umask, and the owner's
 * write bit), else absent is 0 with nothing held.  Refused at once when
 * another process holds it (use's message, EXIT_RUNTIME).  l->fd is the
 * file's descriptor while held.  0, or an exit status after the message. */
int cli_lock_in_place(cli_lock *l, const char *path, bool create, const cli_lock_use *use);
/* The file a cli_lock_in_place created is an output now: its release keeps it. */
void cli_lock_keep(cli_lock *l);
/* Releases l: a lock file's last holder removes it, a file created in place
 * and not kept is removed (each only while it is still the file at its
 * path); harmless if not held. */
void cli_lock_release(cli_lock *l);
/* Whether an output at path (shown as shown) would replace what another
 * process's run holds: a file it locks in place (its trace), or a file
 * whose lock file path.lock it holds (its checkpoint).  0, or
 * EXIT_RUNTIME after "SHOWN: error: the trace (checkpoint) is in use by
 * another frictris process (pid P); ..."; this process's own locks
 * refuse nothing. */
int cli_output_in_use(const char *shown, const char *path);

/* The signal policy of every command (spawn.c, spec/FORMATS.md section 6):
 * the stop signals, SIGINT, SIGTERM, SIGHUP, SIGPIPE and SIGXCPU, end the
 * program after its children are ended and reaped (spawn.h) and its
 * temporaries removed (SIGXCPU as SIGTERM); SIGXFSZ is ignored, so that a
 * write over the file size limit fails (EFBIG) and is reported.  Installed
 * at the start of every command. */
void cli_install_signal_cleanup(void);
/* handler for sig (no flags: a blocking call it interrupts fails with
 * EINTR), the handler before into old (may be NULL). */
struct sigaction;
void cli_install_handler(int sig, void (*handler)(int), struct sigaction *old);
/* handler (no flags, the other stop signals blocked while it runs) for the
 * stop signals, for a command that stops at its own pace (a checkpointed
 * run); an ignored SIGPIPE stays ignored; SIGXFSZ ignored. */
void cli_install_stop_handler(void (*handler)(int));
/* Removes the unfinished temporaries, files and folders, now
 * (async-signal-safe: for a handler that ends the program, e.g. exact's). */
void cli_remove_temporaries(void);
/* A temporary folder made by the program (with CLI_TEMP_MARKER inside),
 * removed whole when a signal ends it, until forgotten (renamed into
 * place or removed).  At most 4 at a time. */
void cli_remember_temporary_folder(const char *path);
void cli_forget_temporary_folder(const char *path);
/* In a forked child: the parent's temporaries are not its own. */
void cli_forget_all_temporaries(void);
/* The file inside a temporary folder that says it is one. */
#define CLI_TEMP_MARKER ".frictris-temporary"

/* This host as temporaries' names carry it (NAME.tmp.PID@HOST.XXXXXX):
 * 8 hexadecimal digits of the 32-bit FNV-1a hash of gethostname(). */
void cli_host_tag(char *out, size_t size);
/* The name of a temporary beside base[0 .. len): BASE.tmp.PID@HOST.XXXXXX
 * (FORMATS.md section 6), for mkstemp or mkdtemp; the one spelling every
 * temporary file and folder of the program has.  0, or -1 with errno
 * ENAMETOOLONG when it does not fit in size bytes. */
int cli_temp_name(const char *base, size_t len, char *out, size_t size);

/* The folder of path ("." if none), and mkdir -p (a message and
 * EXIT_INPUT for the folder that cannot be made). */
void cli_dirname(const char *path, char *dir, size_t size);
int cli_mkdirs(const char *path);
/* Removes the tree at path: its files and folders, never following a
 * link (what a command made in a scratch folder). */
void cli_remove_tree(const char *path);

/* ------------------------------------------------------------- scenes */

/* Where a scene's width, height, init and precision were set: a
 * FILE:LINE:COLUMN of the scene file or the --set argument (file "" if not
 * set), for the messages about the map of init = map:PATH and the box it
 * defines, and about exact's memory; and the keys set by either. */
typedef struct cli_scene_origin {
    ft_diag at[4];  /* [0] width, [1] height, [2] init, [3] precision; the place only */
    unsigned given; /* FT_KEY_* bits set by the file or a --set */
} cli_scene_origin;

/* A scene from a file (NULL: the embedded default scene); scene is
 * initialised here (clear it). */
int cli_load_scene(const char *path, ft_scene *scene, cli_scene_origin *origin);
/* For init = map: reads the map, checks that a width or height the scene
 * sets agrees with it, and takes the box from it; *initial is NULL for the
 * other inits. */
int cli_load_initial(ft_scene *scene, const cli_scene_origin *origin, ft_config **initial);

/* ------------------------------------------------------------ options */

typedef struct cli_options {
    const char *positional;
    const char *trace, *final_map, *final_loads, *draws; /* run's outputs */
    const char *map, *loads, *vectors;                   /* verify's inputs */
    const char *checkpoint, *resume;                     /* run's checkpoints */
    const char *ck_every, *ck_seconds;                   /* their numbers, as given */
    const char *sets[256];
    size_t n_sets;
    bool progress; /* --progress (run): periodic progress lines */
} cli_options;

/* The one reader of the program's numeric options (-j, --shard, --seeds,
 * --taps, --cell, ...): text[0 .. len) as a whole, by the number grammar of
 * every format (ft_number_uint: decimal digits only, no sign, space or 0x),
 * in [lo, hi].  false: the caller reports its usage. */
bool cli_parse_uint(const char *text, size_t len, uint64_t lo, uint64_t hi, uint64_t *out);
/* The one reader of the program's real options (plan's --target and --wc):
 * text[0 .. len) as a whole by the real grammar of every format
 * (ft_number_real: no sign, "inf" or "nan"), in [lo, hi]; false: the caller
 * reports its usage. */
bool cli_parse_real(const char *text, size_t len, double lo, double hi, double *out);
/* A bound of an option's range as its messages state it: decimal, or 10^K
 * for a power of ten from 10^6 on (buf of at least 24 bytes). */
const char *cli_bound_text(uint64_t v, char *buf, size_t size);
/* An integer option's value v read by cli_parse_uint in [lo, hi] into
 * *out; else the usage error "OPT V: expected WHAT in [LO, HI]" whose
 * bounds are the ones checked, lo and hi themselves (cli_bound_text), so
 * that the range an option states is the range it takes.  0 or
 * EXIT_INPUT. */
int cli_option_uint(const char *opt, const char *v, uint64_t lo, uint64_t hi, const char *what,
                    uint64_t *out);
/* argv[first..]: at most one positional argument and the options named in
 * allowed (space-separated: set trace final-map final-loads draws map
 * loads vectors progress).  An option other than --set given twice is
 * refused (the first would be dropped silently), and every value that is
 * a path goes through cli_path_check. */
int cli_parse_options(int argc, char **argv, int first, const char *allowed, cli_options *op);
/* The --set options applied in order (only: the FT_KEY_* bits allowed, 0
 * for all), then the scene checked.  origin (may be NULL) learns where
 * width, height and init were set last. */
int cli_apply_sets(const cli_options *op, ft_scene *scene, unsigned only, cli_scene_origin *origin);

/* The scene of a command's arguments: argv[2..] parsed with the options
 * allowed (cli_parse_options), the scene file named (or the embedded
 * default scene) read and the --set options applied.  scene is initialised
 * in every case (clear it). */
int cli_scene_of_args(int argc, char **argv, const char *allowed, cli_options *op, ft_scene *scene,
                      cli_scene_origin *origin);

/* ---------------------------------------------------------------- runs */

/* The outputs of a run: the trace (NULL: stdout) and those with a path. */
typedef struct cli_run_outputs {
    const char *trace, *map, *loads, *draws;
    const char *scene; /* the scene file read (NULL: none), which no output may be */
} cli_run_outputs;

/* How a run reports its progress on stderr: not at all; one line redrawn
 * in place (a terminal); or, for logs (--progress), a line when the
 * initial packing starts (with an estimate of the rain's time) and when it
 * is done, one every 10 s of taps, and one at the end. */
typedef enum cli_progress {
    CLI_PROGRESS_NONE,
    CLI_PROGRESS_TERMINAL,
    CLI_PROGRESS_LOG
} cli_progress;

/* The locks of a checkpointed run (FORMATS.md section 6, "Locks"),
 * taken before it reads or writes anything and held for its whole life:
 * FILE.lock beside the checkpoint it writes (exclusive: the checkpoint is
 * replaced by rename, its inode changes), RESUMED.lock beside the one it
 * resumes when that is another file (shared), and its trace itself. */
typedef struct cli_run_lock {
    cli_lock ckpt, from, trace;
} cli_run_lock;

/* Takes them: ckpt the checkpoint written, resumed the checkpoint resumed
 * (NULL: a new run, whose trace is created if absent, empty, to be locked;
 * it is removed again by the release unless the run wrote its tap 0),
 * trace the trace as given (NULL or "-": none locked; a link is followed,
 * its target locked; a descriptor, a device or a pipe is refused).  Another
 * process's run on any of them: "NAME: error: the checkpoint|trace is in
 * use by another frictris process (pid N); wait for its run to end, or
 * stop it first", EXIT_RUNTIME, nothing written.  0, or an exit status
 * after the message (with nothing held). */
int cli_run_lock_take(cli_run_lock *rl, const char *ckpt, const char *resumed, const char *trace);
void cli_run_lock_release(cli_run_lock *rl);

/* A run's checkpoints (spec/FORMATS.md section 11; checkpoint.c). */
typedef struct cli_checkpointing {
    const char *path;          /* where they are written (NULL: none) */
    uint64_t every;            /* after every tap t with t mod every = 0 (0: not by taps) */
    uint64_t seconds;          /* and after every `seconds` of wall time (0: not by time) */
    const ft_checkpoint *from; /* the checkpoint resumed (NULL: from tap 0) */
    const char *from_path;     /* its file, for messages */
    bool quiet;                /* a stop is said by the caller (a sweep), not by the run */
    cli_run_lock *lock;        /* the run's locks, taken by the caller (NULL: cli_run takes them) */
} cli_checkpointing;

/* Runs scene (with its initial map when init = map) and writes its
 * outputs, every one replaced only if all succeed, the trace renamed into
 * place last.  With ck (may be NULL) whose path is set, the trace is
 * written in place instead (it must be a regular file) and a checkpoint
 * is written as ck asks, on SIGUSR1, and on SIGINT, SIGTERM or SIGHUP,
 * which then end the run (EXIT_STOPPED); the checkpoint is removed when
 * the run is done.  With ck->from, the run continues
 * from that checkpoint: the trace is checked against it and cut to its
 * length.  Returns the exit status. */
int cli_run(ft_scene *scene, const cli_scene_origin *origin, const cli_run_outputs *out,
            cli_progress progress, const cli_checkpointing *ck);

/* Reads the checkpoint at path (ref: where the path came from, may be
 * NULL) into c (initialised here: clear it), refusing one that another
 * version of the spec's results wrote (another major version of
 * spec/MODEL.md).  0 or an exit status after the message. */
int cli_checkpoint_load(const char *path, const ft_diag *ref, ft_checkpoint *c);
/* The scene given for a resume is the checkpoint's but for its engine
 * (R14: the engine is not part of the result) and, for init = map, the
 * map's path and the box (the checkpoint holds the map): else "PATH: error: the
 * scene is not the checkpoint's (KEY = A there, KEY = B now)", EXIT_INPUT.
 * 0 or an exit status. */
int cli_checkpoint_scene(const ft_checkpoint *c, const char *path, const ft_scene *given);

/* The trace of a checkpointed run, in place at path (a regular file),
 * through the descriptor of its lock (cli_run_lock_take; lock->fd -1: the
 * trace of a resume is absent, "PATH: error: cannot read: ..."): new, or
 * with from the trace that checkpoint continues, its first
 * from->trace_bytes bytes checked against its checksum; nothing is cut
 * yet (cli_trace_begin).  *bytes and *sum are then the trace's so far.  o
 * is then an output with nothing to rename.  0, or an exit status after
 * "PATH: error: the trace has N bytes, fewer than the M its checkpoint
 * continues" or "not the trace this checkpoint continues" (EXIT_INPUT). */
int cli_trace_in_place(cli_output *o, const cli_lock *lock, const char *path,
                       const ft_checkpoint *from, uint64_t *bytes, uint64_t *sum);
/* The trace's own first write, once the run has started (the rain done,
 * the checkpoint's state accepted): the bytes after the first `bytes` cut
 * (0: a new run's whole old trace), the stream at its end; the trace is
 * the run's from then on (cli_lock_keep).  Before it, a run that fails or
 * is killed leaves an existing trace as it was.  0 or EXIT_RUNTIME after
 * the message. */
int cli_trace_begin(cli_output *o, cli_lock *lock, uint64_t bytes);

/* The writers of io, as cli_text_of takes them. */
typedef ft_error (*cli_text_writer)(const void *obj, FILE *f);
/* The text write gives for obj, in memory (malloc'ed, NUL-terminated;
 * *len its length, len may be NULL): 0 or EXIT_RUNTIME after a message. */
int cli_text_of(cli_text_writer write, const void *obj, char **text, size_t *len);
/* The scene's canonical text (ft_scene_write's) in memory, as cli_text_of
 * gives it. */
int cli_scene_text(const ft_scene *scene, char **text);
/* The first key whose line differs between the `KEY = VALUE` texts a and
 * b, said as "LINE there, LINE now" (or "no KEY") into buf; false if they
 * have the same lines. */
bool cli_text_difference(const char *a, const char *b, char *buf, size_t size);

/* R15: for precision = exact, refuses (EXIT_INPUT, with a message at the
 * place at, which may be NULL) parameters p whose exact loads could need
 * more memory than the cap, then has GMP's allocation failures end the
 * program with a message and EXIT_RUNTIME (exact_guard.c).  cfg: the
 * configuration whose loads are computed as it stands (map: its path), or
 * NULL for a run, whose configurations are relaxed.  0 otherwise. */
int cli_exact_guard(const ft_params *p, const ft_config *cfg, const char *map, const ft_diag *at);

/* The largest output of another implementation that verify and conform
 * read (a trace, a map, a loads dump, a draw log). */
#define CLI_VERIFY_MAX_BYTES ((size_t)256 << 20)

/* The folder of the vectors (verify, conform): option if not NULL, else
 * $FRICTRIS_VECTORS, else share/frictris/vectors beside the program. */
void cli_vectors_dir(const char *option, char *dir, size_t size);

/* Seconds on a monotonic clock. */
double cli_now(void);

#endif /* FT_CLI_UTIL_H */
