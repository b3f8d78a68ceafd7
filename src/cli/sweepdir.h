/* sweepdir.h - a sweep's folder as the program handles it (spec/FORMATS.md
 * section 8, "The folder"): the sweep file read, the paths of its runs'
 * files, whether a run is finished (its trace exists), the index. */
#ifndef FT_CLI_SWEEPDIR_H
#define FT_CLI_SWEEPDIR_H

#include "util.h"

/* Reads and parses the sweep file at path: 0 or an exit status. */
int sweepdir_load(const char *path, ft_sweep **sw);

/* The sweep's base scene (the defaults if it names none) and where it
 * sets its keys; one that cannot be read is refused at the sweep's scene
 * line ("SWEEP:LINE:COLUMN: error: the scene X: cannot read: ..."; file:
 * the sweep file's path).  base is initialised in every case (clear it).
 * 0 or an exit status after the message. */
int sweepdir_load_base(const ft_sweep *sw, const char *file, ft_scene *base,
                       cli_scene_origin *origin);

/* The path of run i's trace (ext "csv") or map ("map") under dir. */
void sweepdir_run_path(const ft_sweep *sw, const char *dir, size_t i, const char *ext, char *buf,
                       size_t size);

/* A regular file is there. */
bool sweepdir_exists(const char *path);

/* Writes DIR/index.csv through a temporary: 0 or an exit status; *index
 * (may be NULL) learns its size and checksum, for the manifest. */
int sweepdir_write_index(const ft_sweep *sw, const char *dir, ft_manifest_file *index);

/* ------------------------------------------------------------ locks */

/* A folder's lock (lock.c, util.h's cli_lock): flock on the file path,
 * exclusive for a process that writes, shared for one that reads. */
typedef cli_lock sweepdir_lock;

/* Takes the lock; a lock another process holds is waited for (wait), or
 * refused at once: "FOLDER: error: the folder is in use by another
 * frictris process (pid N); HINT", EXIT_RUNTIME.  A shared lock in a
 * folder that cannot be written is not needed: 0 with nothing held.
 * Returns 0 or an exit status after the message. */
int sweepdir_lock_take(sweepdir_lock *l, const char *path, const char *folder, bool exclusive,
                       bool wait, const char *hint);
/* Releases it (the last holder removes the file); harmless if not held. */
void sweepdir_lock_release(sweepdir_lock *l);

/* Run i's origin (util.h): where its width, height, init and precision
 * are set, the sweep file's places (file: the sweep file's path) for the
 * keys the sweep lists, else the base scene's (base). */
void sweepdir_run_origin(const ft_sweep *sw, const char *file, size_t i,
                         const cli_scene_origin *base, cli_scene_origin *origin);
/* The files a sweep reads: path[0] the sweep file, path[1] its base scene
 * ("" if it names none), then every map its runs start from (malloc'ed;
 * sweepdir_inputs_free). */
typedef struct sweepdir_inputs {
    char **path;
    size_t n;
} sweepdir_inputs;
void sweepdir_inputs_free(sweepdir_inputs *in);

/* Every run checked before anything runs: its scene, the map it starts
 * from (each distinct map read once, refused at the place of its init; a
 * map that is one listed before under another spelling, by device and
 * inode, refused as listed twice) against the width and height set, and
 * exact's memory (cli_exact_guard), each refusal at the sweep's or the base
 * scene's FILE:LINE:COLUMN; the manifest's map lines (malloc'ed, "" if
 * none): "PATH SIZE SUM" per map; and the inputs (in, may be NULL).  Then,
 * when out (the folder written) is not NULL, no input may be a file written
 * there (OUT/index.csv, OUT/manifest, OUT/lock, OUT.lock, a run's trace or
 * map, compared by device and inode) or lie in OUT/runs: "error: the map X
 * and the index OUT/index.csv are the same file: the input would be
 * overwritten", or "error: the map X is in the runs folder OUT/runs: the
 * input would be overwritten", EXIT_INPUT.  0 or an exit status after the
 * message. */
int sweepdir_check_runs(const ft_sweep *sw, const char *file, const ft_scene *base,
                        const cli_scene_origin *base_origin, const char *out, char **map_text,
                        sweepdir_inputs *in);
/* OUT/runs is a real folder, or absent: a symbolic link (or a file) there
 * is refused, "OUT/runs: error: a symbolic link: a sweep folder's runs
 * must be a real folder", EXIT_INPUT; 0 if not. */
int sweepdir_check_runs_folder(const char *dir);
/* sweep writes only into a folder of its own (FORMATS.md section 8, "The
 * folder"): OUT absent or empty; or holding a manifest (checked against
 * the sweep afterwards); or, without one, holding nothing but what a sweep
 * writes before its first manifest: `lock`, `runs` (empty unless there is
 * an index), temporaries of `index.csv` and `manifest`, and an `index.csv`
 * that is byte for byte the index of sw.  Anything else is refused before
 * anything is written ("OUT: error: not empty and not a sweep folder: it
 * has no manifest, and NAME is not a sweep's file; give another --out"),
 * EXIT_INPUT; 0 if it is one. */
int sweepdir_check_ours(const ft_sweep *sw, const char *dir);

/* --------------------------------------------------------- manifests */

/* The canonical texts a manifest records: the sweep's (ft_sweep_write)
 * and the base scene's (ft_scene_write), malloc'ed.  0 or EXIT_RUNTIME. */
int sweepdir_canon(const ft_sweep *sw, const ft_scene *base, char **sweep_text, char **scene_text);
/* Reads DIR/manifest: 0 with *m NULL if there is none, 0 with *m, or an
 * exit status after the message (a malformed manifest: EXIT_INPUT). */
int sweepdir_read_manifest(const char *dir, ft_manifest **m);
/* The folder's manifest records these texts; else, EXIT_INPUT after
 * "WHERE: error: made from another sweep|base scene (KEY = A there, KEY =
 * B now)HINT", or "made from another map PATH (its content changed)HINT"
 * (map_text: sweepdir_check_runs's; NULL: not compared). */
int sweepdir_check_origin(const char *where, const ft_manifest *m, const char *sweep_text,
                          const char *scene_text, const char *map_text, const char *hint);
/* Every run the manifest m of the folder dir lists is a run of sw; else
 * EXIT_INPUT after "DIR/manifest:LINE:5: error: run NAME is not a run of
 * the sweep ...". */
int sweepdir_check_listed(const char *dir, const ft_manifest *m, const ft_sweep *sw);
/* The size and checksum of the regular file path: 0, -1 (errno set), or
 * -2 when it is not a regular file (a link is not followed, a FIFO not
 * waited for). */
int sweepdir_file_sum(const char *path, ft_manifest_file *f);
/* Whether run i's files in dir match entry (NULL: not finished): true, or
 * false with why (e.g. "its trace has 12 bytes, the manifest says 480";
 * "" when there is no entry). */
bool sweepdir_run_ok(const ft_sweep *sw, const char *dir, size_t i, const ft_manifest_run *entry,
                     char *why, size_t size);
/* Run i's entry from its files as they are now: 0, or -1 with why. */
int sweepdir_run_entry(const ft_sweep *sw, const char *dir, size_t i, ft_manifest_run *entry,
                       char *name, size_t name_size, char *why, size_t size);
/* Writes DIR/manifest through a temporary: the head (texts: the sweep's,
 * the base scene's and the maps' text), then the entries of the runs whose
 * ok[i] is set, in run order (entry[i]). */
int sweepdir_write_manifest(const ft_sweep *sw, const char *dir, const char *const *texts,
                            ft_manifest_file index, const ft_manifest_run *entry, const bool *ok);
/* The same manifest's text in memory (malloc'ed, *len bytes); 0 or
 * EXIT_RUNTIME. */
int sweepdir_manifest_text(const ft_sweep *sw, const char *const *texts, ft_manifest_file index,
                           const ft_manifest_run *entry, const bool *ok, char **text, size_t *len);
/* Appends one finished run's line to DIR/manifest, in one write. */
int sweepdir_append_run(const char *dir, const ft_manifest_run *entry);

/* ------------------------------------------------ folders built aside */

/* The output folder OUT as given (a usage path, checked): repeated slashes
 * made one, trailing slashes and "/." dropped ("/" and "." stay), and a symbolic link (or a chain) resolved to the
 * folder it points to, which is written there, the link kept (FORMATS.md
 * section 6, "Links"); a link whose target's folder does not exist is
 * refused ("GIVEN: error: a symbolic link to T, whose folder D does not
 * exist").  0, or EXIT_INPUT after the message. */
int sweepdir_out_folder(const char *given, char *out, size_t size);
/* Makes a temporary folder beside out, OUT.tmp.PID@HOST.XXXXXX, with the
 * marker file .frictris-temporary inside, into tmp, after removing those
 * that processes of this host left when they died (call it holding
 * OUT.lock): only real folders of that name (never through a link) whose
 * PID no longer runs, that hold the marker, and that neither are nor hold
 * one of the n_inputs paths inputs.  0 or an exit status after the
 * message. */
int sweepdir_temp_folder(const char *out, const char *const *inputs, size_t n_inputs, char *tmp,
                         size_t size);
/* Puts the finished folder tmp in out's place (out absent, empty, or
 * replaced whole, atomically where the system can), then removes what
 * out held.  0 or an exit status after the message. */
int sweepdir_install_folder(const char *tmp, const char *out);
/* Removes the marker from the temporary folder tmp, whose files are about
 * to be moved elsewhere (vectors: into DIR one by one). */
void sweepdir_unmark_folder(const char *tmp);
/* Removes the folder path and what it holds (four levels), never
 * following a link (a link is removed itself). */
void sweepdir_remove_folder(const char *path);
/* 1 if path is a folder that holds nothing, 0 if not, -1 if it does not
 * exist. */
int sweepdir_is_empty(const char *path);

/* ------------------------------------------------------------ SLURM */

/* sweep --slurm (sweep_slurm.c): writes OUT.slurm/array.sbatch (a job
 * array of tasks tasks, task k running shard k+1 of the sweep file `file`
 * into OUT.shards/k+1, checkpointed, requeueable), OUT.slurm/merge.sbatch
 * (the shards merged into OUT, its manifest checked) and OUT.slurm/submit.sh
 * (which submits both, the merge with afterok), each opts[k] an #SBATCH
 * line of both jobs.  tasks in [1, runs]; an option must start with '-'
 * and be printable ASCII.  Prints what it wrote.  0 or an exit status. */
int sweep_slurm_write(const char *file, const char *out, size_t runs, long tasks, int n_opts,
                      char *const *opts);

#endif /* FT_CLI_SWEEPDIR_H */
