/* io.h - every byte format of spec/FORMATS.md (libfrictris_io).
 *
 * One module per format, its reader beside its writer: scenes (section 1),
 * maps (2), traces (3), loads dumps (4), draw logs (7), sweep files and
 * sweep indexes (8), and CSV fields.  Readers take text already in memory
 * (the caller reads files, with its own caps and messages) and refuse
 * anything the format does not allow with a diagnostic naming the file,
 * line and column; writers take a stdio stream and report FT_ERR_IO when
 * writing fails.  Nothing here opens, creates or renames files.  No reader
 * or writer depends on the locale (common.h).  The conventions are
 * common.h's.
 */
#ifndef FRICTRIS_IO_H
#define FRICTRIS_IO_H

#include "frictris/model.h"

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------- locale-free stream output */

/* fprintf in the C locale, whatever the host's locale: common.h's
 * ft_snprintf written to out (no allocation, no locale; the conversions
 * and refusals are ft_format_to's).  Every writer of io, analysis and
 * conformance writes its numbers through it.  Returns the bytes written,
 * or -1 (errno: the stream's, or EINVAL for a refused conversion, out =
 * NULL or fmt = NULL). */
FT_EXPORT int ft_fprintf(FILE *out, const char *fmt, ...) FT_PRINTF(2, 3);
FT_EXPORT int ft_vfprintf(FILE *out, const char *fmt, va_list ap) FT_PRINTF(2, 0);

/* ------------------------------------------------ scenes (FORMATS.md 1) */

#define FT_SCENE_MAX_BYTES (16u << 20) /* largest scene (and sweep) file */
#define FT_SCENE_MAX_LINE 8192u        /* longest line */
#define FT_PATH_MAX 4096               /* a map path has at most FT_PATH_MAX - 1 bytes */

/* One run's description: the model's parameters and, for init = map, the
 * map's path.  Caller-owned: ft_scene_init, ft_scene_clear. */
typedef struct ft_scene {
    ft_params params;
    char *init_map; /* the map's path when params.init == FT_INIT_MAP, else NULL */
} ft_scene;

/* The defaults of spec/MODEL.md (ft_params_init), no map. */
FT_EXPORT void ft_scene_init(ft_scene *scene);
FT_EXPORT void ft_scene_clear(ft_scene *scene);
/* Replaces dst (initialised) by a copy of src: FT_OK or FT_ERR_NOMEM (dst
 * unchanged). */
FT_EXPORT ft_error ft_scene_copy(ft_scene *dst, const ft_scene *src);
/* init = map:path (at most FT_PATH_MAX - 1 bytes, else FT_ERR_RANGE), or
 * path NULL for init = rain.  FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_scene_set_map(ft_scene *scene, const char *path);

/* The scene keys, in the order of FORMATS.md section 1, and their bits. */
enum {
    FT_KEY_WIDTH = 1u << 0,
    FT_KEY_HEIGHT = 1u << 1,
    FT_KEY_W_C = 1u << 2,
    FT_KEY_P_UP = 1u << 3,
    FT_KEY_Q = 1u << 4,
    FT_KEY_SEED = 1u << 5,
    FT_KEY_TAPS = 1u << 6,
    FT_KEY_INIT = 1u << 7,
    FT_KEY_MAX_GRAINS = 1u << 8,
    FT_KEY_SCHEDULE = 1u << 9,
    FT_KEY_RECORD = 1u << 10,
    FT_KEY_ENGINE = 1u << 11,
    FT_KEY_PRECISION = 1u << 12,
    FT_KEY_RAIN_STOP = 1u << 13
};
#define FT_SCENE_KEY_COUNT 14
/* The name of key k (its bit is 1u << k); NULL for k >= FT_SCENE_KEY_COUNT. */
FT_EXPORT const char *ft_scene_key_name(size_t k);
/* The k of the key spelled name[0 .. len), or -1. */
FT_EXPORT int ft_scene_key_find(const char *name, size_t len);

/* Which keys a scene file sets, and where their values stand (1-based line
 * and column; 0 for a key not set). */
typedef struct ft_scene_keys {
    unsigned given; /* FT_KEY_* bits */
    size_t line[FT_SCENE_KEY_COUNT];
    size_t column[FT_SCENE_KEY_COUNT];
} ft_scene_keys;

/* Parses scene text (len bytes, need not be NUL-terminated) over *scene:
 * keys given replace what it holds.  file names the source in diagnostics
 * (may be NULL); a relative map path is joined to base_dir when base_dir is
 * neither NULL, "" nor ".".  keys (may be NULL) learns what the text sets.
 * Errors: FT_ERR_SYNTAX, FT_ERR_KEY, FT_ERR_RANGE, FT_ERR_SIZE with diag;
 * FT_ERR_NOMEM.  On error *scene may be partly updated. */
FT_EXPORT ft_error ft_scene_parse(ft_scene *scene, const char *text, size_t len, const char *file,
                                  const char *base_dir, ft_scene_keys *keys, ft_diag *diag);

/* Sets one key from "KEY=VALUE", one word (a program's option).  origin
 * (may be NULL) says where the word came from, as messages name it:
 * "--set" gives "--set KEY=VALUE: error: ..." and "expected --set
 * KEY=VALUE".  A relative map path is kept as given.  *key (may be NULL)
 * receives the key's FT_KEY_* bit.  Errors as ft_scene_parse. */
FT_EXPORT ft_error ft_scene_set(ft_scene *scene, const char *assignment, const char *origin,
                                unsigned *key, ft_diag *diag);

/* ft_params_check on the scene's parameters, and init = map has a path. */
FT_EXPORT ft_error ft_scene_check(const ft_scene *scene, ft_diag *diag);

/* The keys of the combination ft_scene_check refuses when every value is
 * valid alone (FT_KEY_* bits): width and height when the box has more
 * sites than the cap, engine and precision when they do not go together;
 * 0 if none is refused.  A reader reports the refusal at the one of them
 * it was given last. */
FT_EXPORT unsigned ft_scene_conflict(const ft_scene *scene);

/* Writes scene as a scene file that ft_scene_parse reads back to an equal
 * scene (every key but engine = ref and precision = double, which change
 * no result).  FT_OK or FT_ERR_IO. */
FT_EXPORT ft_error ft_scene_write(const ft_scene *scene, FILE *out);

/* 1 if the two scenes are equal key by key (doubles bitwise, map paths as
 * strings). */
FT_EXPORT int ft_scene_equal(const ft_scene *a, const ft_scene *b);

/* -------------------------------------------------- maps (FORMATS.md 2) */

#define FT_MAP_MAX_BYTES ((size_t)64 << 20) /* the largest map a reader need accept */

/* Reads a map from len bytes of text: every character, the sizes and R3
 * are checked, grains numbered in site order.  Errors FT_ERR_SYNTAX,
 * FT_ERR_RANGE, FT_ERR_SIZE, FT_ERR_NOT_SITE, FT_ERR_EXCLUSION with diag;
 * FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_map_parse(const char *text, size_t len, const char *file, ft_config **out,
                                ft_diag *diag);

/* Writes cfg as a map (trailing spaces omitted).  FT_OK, FT_ERR_IO or
 * FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_map_write(const ft_config *cfg, FILE *out);

/* Row y of cfg as the map format spells it ('/', '\', '.', ' '), trailing
 * spaces omitted, NUL-terminated: buf has room for 2 L bytes.  Returns its
 * length. */
FT_EXPORT size_t ft_map_row(const ft_config *cfg, int32_t y, char *buf);

/* ------------------------------------------------ traces (FORMATS.md 3) */

/* Writes the header "t,rho,mu,R,phi,N" restricted to record (FT_REC_*;
 * bits that name no observable are ignored, here and below). */
FT_EXPORT ft_error ft_trace_write_header(unsigned record, FILE *out);
/* Writes one line for obs: integers in decimal, reals with "%.17g". */
FT_EXPORT ft_error ft_trace_write_line(unsigned record, const ft_obs *obs, FILE *out);
/* The same line (its LF included) into buf (NUL-terminated), which has
 * room for FT_TRACE_LINE_MAX bytes; returns its length. */
#define FT_TRACE_LINE_MAX 160
FT_EXPORT size_t ft_trace_format_line(unsigned record, const ft_obs *obs, char *buf);
/* The header line likewise (its LF included); returns its length. */
FT_EXPORT size_t ft_trace_format_header(unsigned record, char *buf);
/* Whether line (len bytes, its LF left out) is the line
 * ft_trace_format_line writes for obs and record, byte for byte (the
 * reals' "%.17g" reads back to the same binary64, so the same bytes are
 * the same values, bit for bit): a resumed trace's last line and its
 * checkpoint's last observation (FORMATS.md section 11).  FT_OK, or
 * FT_ERR_STATE with diag (may be NULL) at the column of the first field
 * that differs (no file, no line) and a text that names it: "the line
 * '...', not tap T's" for t, else "tap T's line, whose rho is X, not Y"
 * (X the line's, Y obs's), or that a column is missing or one is too
 * many; FT_ERR_ARG for a NULL obs, or a NULL line with len > 0. */
FT_EXPORT ft_error ft_trace_line_check(unsigned record, const ft_obs *obs, const char *line,
                                       size_t len, ft_diag *diag);

/* A trace read back: n observations; columns it does not record are NaN.
 * Caller-owned: filled by ft_trace_parse, released by ft_trace_clear. */
typedef struct ft_trace {
    size_t n;
    double *t, *rho, *mu, *R, *phi;
    double *N;       /* the number of grains, as a double (exact: N <= 2^24) */
    double *mu_pile; /* NAN where not recorded, as the others */
} ft_trace;

/* Parses a trace into *tr (any content replaced, not released: clear it
 * first), as strictly as FORMATS.md section 3 "Reading" says: t = 0, 1,
 * 2, ... one line per tap, every value by the number grammar of section 0,
 * observables in [0, 1], as many values as the header has columns, no
 * blank line.  At least t = 0 and one tap.  FT_ERR_SYNTAX or FT_ERR_RANGE
 * with diag naming file, line and column, or FT_ERR_NOMEM; *tr is empty on
 * error.  The same reader as ft_trace_reader, fed the whole text. */
FT_EXPORT ft_error ft_trace_parse(const char *text, size_t len, const char *file, ft_trace *tr,
                                  ft_diag *diag);
FT_EXPORT void ft_trace_clear(ft_trace *tr);

/* A trace read as a stream: the bytes of the file fed in pieces of any
 * size, so that a long trace is never held as text (the rows cost 40 bytes
 * each).  new: FT_OK or FT_ERR_NOMEM (file, for messages, is copied).
 * feed: FT_OK, or the first error with diag (as ft_trace_parse), which
 * every later call returns again.  finish: the trace into *tr (the caller
 * owns it: ft_trace_clear), or the error; a reader reads one trace.  free
 * accepts NULL. */
typedef struct ft_trace_reader ft_trace_reader;
FT_EXPORT ft_error ft_trace_reader_new(const char *file, ft_trace_reader **out);
FT_EXPORT ft_error ft_trace_reader_feed(ft_trace_reader *r, const char *bytes, size_t n,
                                        ft_diag *diag);
FT_EXPORT ft_error ft_trace_reader_finish(ft_trace_reader *r, ft_trace *tr, ft_diag *diag);
FT_EXPORT void ft_trace_reader_free(ft_trace_reader *r);

/* -------------------------------------------- loads dumps (FORMATS.md 4) */

/* Writes the loads dump of cfg and its loads (exact "%a" values);
 * FT_ERR_STATE, writing nothing, if loads was not prepared for cfg's box. */
FT_EXPORT ft_error ft_loads_dump_write(const ft_config *cfg, const ft_loads *loads, FILE *out);

/* One grain of a dump read back. */
typedef struct ft_loads_dump_grain {
    int32_t x, y;
    ft_orient o;
    double load;
} ft_loads_dump_grain;

/* A loads dump read back.  Caller-owned: ft_loads_dump_parse,
 * ft_loads_dump_clear. */
typedef struct ft_loads_dump {
    size_t n;                   /* N */
    ft_totals totals;           /* F, WL, WR, U (n_frozen is not in the format: 0) */
    ft_loads_dump_grain *grain; /* n entries, in site order */
} ft_loads_dump;

/* Parses a dump: the five totals, then one line per grain in site order,
 * N of them.  FT_ERR_SYNTAX with diag, or FT_ERR_NOMEM; *dump is empty on
 * error. */
FT_EXPORT ft_error ft_loads_dump_parse(const char *text, size_t len, const char *file,
                                       ft_loads_dump *dump, ft_diag *diag);
FT_EXPORT void ft_loads_dump_clear(ft_loads_dump *dump);

/* --------------------------------------------- draw logs (FORMATS.md 7) */

/* A draw log: one line per raw output naming what it decided, and one per
 * change to the configuration. */
typedef struct ft_drawlog ft_drawlog;

/* A log writing to out (not owned) for a run of p; writes the header.
 * FT_OK or FT_ERR_NOMEM (write errors show in ferror(out)). */
FT_EXPORT ft_error ft_drawlog_new(FILE *out, const ft_params *p, ft_drawlog **log);
FT_EXPORT void ft_drawlog_free(ft_drawlog *log);
/* Routes a run's draws and steps to log: sets options' hook and observer
 * (and their contexts), leaving its other fields. */
FT_EXPORT void ft_drawlog_attach(ft_drawlog *log, ft_sim_options *options);
/* The outcome of a u3 draw (FORMATS.md section 7): "turn if 3 free and
 * admissible" when u3 allows a turn (R11(c): u3 < 0.5), else "no turn".
 * The one spelling, for draw logs and for the vectors' rng.json. */
FT_EXPORT const char *ft_drawlog_turn_outcome(int allows);

/* ------------------------------------- sweeps and indexes (FORMATS.md 8) */

/* A sweep: a grid of scenes. */
typedef struct ft_sweep ft_sweep;

/* Parses a sweep file.  Paths in it (scene, out, init = map:) are relative
 * to base_dir (the sweep file's folder; may be NULL).  Every value is
 * checked as a scene key would be, a value listed twice (however spelt) is
 * refused, and so are two values that give runs one name, and names
 * longer than FT_SWEEP_NAME_MAX; errors (FT_ERR_SYNTAX, FT_ERR_KEY,
 * FT_ERR_RANGE, FT_ERR_SIZE) name file, line and column; FT_ERR_NOMEM,
 * with diag too. */
FT_EXPORT ft_error ft_sweep_parse(const char *text, size_t len, const char *file,
                                  const char *base_dir, ft_sweep **out, ft_diag *diag);
FT_EXPORT void ft_sweep_free(ft_sweep *sw);

/* The sweep's canonical text: seed, seeds, maps, then every listed key
 * with its values as kept (map paths joined to the sweep's folder), one
 * `key = values` line each; what a sweep folder's manifest records.  FT_OK
 * or FT_ERR_IO. */
FT_EXPORT ft_error ft_sweep_write(const ft_sweep *sw, FILE *out);

/* The longest run name ft_sweep_parse accepts, in bytes: with ".csv" and a
 * temporary's suffix (".tmp.PID@HOSTHASH.XXXXXX", at most 28 bytes:
 * FORMATS.md section 6) it stays within a file name's 255 bytes. */
#define FT_SWEEP_NAME_MAX 220

/* The base scene file ("" if none), the output folder, whether final maps
 * are kept, and the number of runs (grid points x seeds). */
FT_EXPORT const char *ft_sweep_base_scene(const ft_sweep *sw);
/* Where the sweep file sets scene (out = 0) or out (out = 1): its line and
 * the column of its value; 0 and 0 when it does not. */
FT_EXPORT void ft_sweep_path_place(const ft_sweep *sw, int out, size_t *line, size_t *col);
FT_EXPORT const char *ft_sweep_out_dir(const ft_sweep *sw);
FT_EXPORT int ft_sweep_maps(const ft_sweep *sw);
/* The keys checkpoint_every (taps) and checkpoint_seconds (FORMATS.md
 * section 11): 0 when not set.  They change no result and are not part of
 * the sweep's canonical text (ft_sweep_write). */
FT_EXPORT uint64_t ft_sweep_checkpoint_every(const ft_sweep *sw);
FT_EXPORT uint64_t ft_sweep_checkpoint_seconds(const ft_sweep *sw);
FT_EXPORT size_t ft_sweep_runs(const ft_sweep *sw);

/* The index columns: the keys the sweep lists, in order, then "seed";
 * column k's name (NULL for k >= ft_sweep_columns). */
FT_EXPORT size_t ft_sweep_columns(const ft_sweep *sw);
FT_EXPORT const char *ft_sweep_column(const ft_sweep *sw, size_t k);
/* Run i's value of column k, as the sweep file spells it (NUL-terminated,
 * truncated to size; "" for a run or a column that does not exist; size 0
 * writes nothing). */
FT_EXPORT void ft_sweep_value(const ft_sweep *sw, size_t i, size_t k, char *buf, size_t size);
/* Where the sweep file sets run i's value of column k (k < the listed
 * keys): the line of the key and the column of that value (of "@KEY" for
 * a tie); 0 and 0 outside the sweep. */
FT_EXPORT void ft_sweep_place(const ft_sweep *sw, size_t i, size_t k, size_t *line, size_t *col);
/* Run i's name: its "key=value" pairs joined by '_', every byte other than
 * letters, digits and . + - = _ replaced by '_' (a file name); truncated to
 * size as ft_sweep_value. */
FT_EXPORT void ft_sweep_name(const ft_sweep *sw, size_t i, char *buf, size_t size);
/* The rule of run names, in place: every byte of name other than letters,
 * digits and . + - = _ becomes '_'. */
FT_EXPORT void ft_sweep_name_sanitize(char *name);
/* Run i's scene: base with the run's values set, into scene (initialised;
 * replaced).  FT_ERR_SIZE or FT_ERR_RANGE with diag when the combination is
 * not a valid scene; FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_sweep_scene(const ft_sweep *sw, size_t i, const ft_scene *base,
                                  ft_scene *scene, ft_diag *diag);

/* Writes the sweep folder's index.csv: run, the sweep's columns, trace and
 * (with maps) map, one line per run.  FT_OK or FT_ERR_IO. */
FT_EXPORT ft_error ft_sweep_index_write(const ft_sweep *sw, FILE *out);

/* A sweep folder's index read back: a header of at most
 * FT_SWEEP_INDEX_MAX_COLUMNS columns, starting with run and holding seed
 * and trace, and rows of as many fields. */
#define FT_SWEEP_INDEX_MAX_COLUMNS 24
typedef struct ft_sweep_index ft_sweep_index;

/* Parses an index (the text is copied).  Empty lines are skipped; a line
 * number in a diagnostic counts the lines that are not empty.  Errors
 * FT_ERR_SYNTAX, FT_ERR_SIZE with diag; FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_sweep_index_parse(const char *text, size_t len, const char *file,
                                        ft_sweep_index **out, ft_diag *diag);
FT_EXPORT void ft_sweep_index_free(ft_sweep_index *idx);
FT_EXPORT size_t ft_sweep_index_columns(const ft_sweep_index *idx);
FT_EXPORT size_t ft_sweep_index_rows(const ft_sweep_index *idx);
/* Column c's name, and the field of row r in column c: NULL outside the
 * index. */
FT_EXPORT const char *ft_sweep_index_header(const ft_sweep_index *idx, size_t c);
FT_EXPORT const char *ft_sweep_index_cell(const ft_sweep_index *idx, size_t r, size_t c);
/* The column named name, or -1. */
FT_EXPORT int ft_sweep_index_find(const ft_sweep_index *idx, const char *name);

/* --------------------------- sweep folders' manifests (FORMATS.md 8) */

/* The checksum of the manifest: 64-bit FNV-1a over len bytes, continuing
 * from h (FT_CHECKSUM_INIT to start); data NULL: h. */
#define FT_CHECKSUM_INIT UINT64_C(0xcbf29ce484222325)
FT_EXPORT uint64_t ft_checksum(uint64_t h, const void *data, size_t len);

/* A file of a sweep folder as its manifest records it. */
typedef struct ft_manifest_file {
    uint64_t size, sum; /* bytes, and ft_checksum of them */
} ft_manifest_file;

/* A finished run: its name (ft_sweep_name), its trace and its map. */
typedef struct ft_manifest_run {
    const char *name;
    ft_manifest_file trace, map;
    int has_map;
    size_t line; /* where it stands in the manifest */
} ft_manifest_run;

/* A manifest read back. */
typedef struct ft_manifest ft_manifest;

/* Parses a manifest (the text is copied).  A last line without its LF (an
 * entry cut short) is ignored; a run listed twice counts as its last
 * entry.  FT_ERR_SYNTAX with diag naming file, line and column;
 * FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_manifest_parse(const char *text, size_t len, const char *file,
                                     ft_manifest **out, ft_diag *diag);
FT_EXPORT void ft_manifest_free(ft_manifest *m);
/* The canonical texts recorded (ft_sweep_write's, ft_scene_write's), their
 * lines ended by LF; the index's size and checksum. */
FT_EXPORT const char *ft_manifest_sweep(const ft_manifest *m);
FT_EXPORT const char *ft_manifest_scene(const ft_manifest *m);
/* The maps the runs start from, one "PATH SIZE SUM" line each (PATH
 * quoted when it holds a space or needs quotes: FORMATS.md section 0). */
FT_EXPORT const char *ft_manifest_maps(const ft_manifest *m);
FT_EXPORT ft_manifest_file ft_manifest_index(const ft_manifest *m);
/* The number of runs listed (each name once), and the entry of a name
 * (NULL if none). */
FT_EXPORT size_t ft_manifest_runs(const ft_manifest *m);
FT_EXPORT const ft_manifest_run *ft_manifest_find(const ft_manifest *m, const char *name);
/* The entry of the k-th name (sorted by name), k < ft_manifest_runs; NULL
 * beyond. */
FT_EXPORT const ft_manifest_run *ft_manifest_run_at(const ft_manifest *m, size_t k);
/* Writes the manifest's first lines: the version, the two canonical texts,
 * the maps' lines (map_text as ft_manifest_maps gives it; NULL or "": none)
 * and the index's line; then one line per finished run.  FT_OK or
 * FT_ERR_IO. */
FT_EXPORT ft_error ft_manifest_write_head(const char *sweep_text, const char *scene_text,
                                          const char *map_text, ft_manifest_file index, FILE *out);
FT_EXPORT ft_error ft_manifest_write_run(const ft_manifest_run *run, FILE *out);

/* ------------------------------------------ checkpoints (FORMATS.md 11) */

/* The checkpoint format's version (the first line: "frictris checkpoint
 * 1"); a reader refuses another. */
#define FT_CHECKPOINT_FORMAT 1
/* The largest checkpoint a reader need accept: a map of the largest box
 * (FT_MAP_MAX_BYTES) and the rest, which is under 16 KiB and a scene. */
#define FT_CHECKPOINT_MAX_BYTES (FT_MAP_MAX_BYTES + FT_SCENE_MAX_BYTES + ((size_t)1 << 20))

/* Everything a run needs to continue bit for bit after tap last.t
 * (FORMATS.md section 11).  Caller-owned: ft_checkpoint_init,
 * ft_checkpoint_clear (which frees scene_text, scene and cfg). */
typedef struct ft_checkpoint {
    char program[32];     /* FT_VERSION of the program that wrote it */
    char spec[32];        /* its spec/MODEL.md version (FT_SPEC_VERSION) */
    ft_obs last;          /* the observation of tap last.t, the tap counter */
    ft_rng_state rng;     /* the stream after that tap */
    uint64_t trace_bytes; /* the trace's length after that tap's line */
    uint64_t trace_sum;   /* ft_checksum of those bytes */
    uint64_t every;       /* the interval it was written at, in taps (0: none) */
    uint64_t seconds;     /* and in seconds of wall time (0: none) */
    char *scene_text;     /* the scene, as ft_scene_write writes it (malloc'ed) */
    ft_scene scene;       /* the same, parsed (ft_checkpoint_parse fills it) */
    ft_config *cfg;       /* the configuration after that tap (owned) */
    unsigned record;      /* the scene's FT_REC_*: last holds mu_pile when it has FT_REC_MU_PILE */
} ft_checkpoint;

FT_EXPORT void ft_checkpoint_init(ft_checkpoint *c);
FT_EXPORT void ft_checkpoint_clear(ft_checkpoint *c);

/* c's program and spec (this library's versions, FT_VERSION and
 * FT_SPEC_VERSION), its last observation, its record and its stream from
 * sim as it stands; c's scene, configuration, trace and intervals are the caller's
 * (the configuration is ft_sim_config(sim), borrowed or copied). */
FT_EXPORT void ft_checkpoint_of_sim(ft_checkpoint *c, ft_sim *sim);

/* Writes c (its scene_text, cfg and numbers; program and spec as they
 * are; last's mu_pile as a sixth field when c->record has FT_REC_MU_PILE)
 * with its checksum line.  FT_OK, FT_ERR_IO or FT_ERR_NOMEM; FT_ERR_ARG,
 * before writing anything, for a checkpoint without scene_text or cfg (one
 * only initialised, or cleared). */
FT_EXPORT ft_error ft_checkpoint_write(const ft_checkpoint *c, FILE *out);

/* Reads a checkpoint from len bytes: the first line (another format
 * version is FT_ERR_UNSUPPORTED, naming the version and the program that
 * wrote it), the checksum line and every byte it covers (a file cut short
 * or changed is FT_ERR_SYNTAX: "truncated" or "corrupt"), then every
 * field, the scene (ft_scene_parse: file and lines are the checkpoint's)
 * and the map (ft_map_parse), then what the fields mean (section 11's
 * "Validity": ft_sim_check_saved, reported at the line and column of the
 * field it names).  c must be initialised; on error it holds nothing to
 * keep (clear it anyway).  Errors with diag at file:line:column:
 * FT_ERR_SYNTAX, FT_ERR_UNSUPPORTED, FT_ERR_RANGE, FT_ERR_STATE (fields
 * that disagree) and the scene's and the map's; FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_checkpoint_parse(const char *text, size_t len, const char *file,
                                       ft_checkpoint *c, ft_diag *diag);

/* ------------------------------------------------------------------ CSV */

/* Writes value as one CSV field (RFC 4180): in double quotes, its quotes
 * doubled, when it holds a comma or a double quote; as it is otherwise.
 * FT_OK or FT_ERR_IO.  The reader is ft_csv_split (common.h). */
FT_EXPORT ft_error ft_csv_write_field(const char *value, FILE *out);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_IO_H */
