/* common.h - what every layer of frictris shares: error codes, diagnostics,
 * buffers the libraries return, and the text conventions of the formats
 * (spec/FORMATS.md section 0): line splitting, the checks every line of a
 * scene, map or sweep file passes, the one lexer of `key = value` lines and
 * the splitting of CSV lines.  Part of libfrictris_model; libc only.
 *
 * Conventions of the whole interface (every header of frictris):
 *  - Names: ft_, then the module's noun, then the verb (ft_config_place,
 *    ft_scene_parse).  Types are ft_NOUN, constants FT_NOUN_....
 *  - Lifetimes: an opaque handle is made by ft_NOUN_new (or a parser,
 *    ft_NOUN_parse) and released by ft_NOUN_free.  A struct the caller owns
 *    is prepared by ft_NOUN_init, or filled by the function that computes
 *    it (ft_trace_parse, ft_loads_dump_parse, ft_point_analyze: they
 *    initialise it themselves and do not release what it held), and
 *    released by ft_NOUN_clear, which leaves it empty (clearing twice is
 *    harmless).  Every _free and _clear accepts NULL.  A buffer the library
 *    allocates for the caller is released with ft_buffer_free.
 *  - Arguments: the handle or struct a function acts on first (the one it
 *    initialises, updates in place or clears); then its inputs; then what
 *    it fills (results: a new handle's pointer, a struct such as ft_loads
 *    that ft_loads_compute fills); a diagnostic (ft_diag *), where there is
 *    one, last.  A writer takes its stream (FILE *) last.
 *  - Errors: a function that can fail returns an ft_error (FT_OK = 0).  On
 *    failure a new handle's pointer is NULL; what other out-parameters hold
 *    is stated where the function is declared.  Arguments that break a
 *    contract are FT_ERR_ARG, calls in the wrong state FT_ERR_STATE, values
 *    outside their ranges FT_ERR_RANGE, input that does not read
 *    FT_ERR_SYNTAX (and kin) with an ft_diag naming file, line and column.
 *  - The libraries never print, never exit and never abort on any input or
 *    argument they document.  What can still stop the process: a broken
 *    invariant in a Debug build (FT_ASSERT, compiled out in release builds;
 *    a bug of frictris's, never input), and GMP's own response to memory
 *    exhaustion in frictris_exact (exact.h).  They keep no global state but
 *    GSL's error handler, swapped during a fit (analysis.h).
 *  - Units: positions are lattice points (x, y) of spec/MODEL.md R1; loads
 *    are in grain weights (w_b = 1); times are in taps.
 */
#ifndef FRICTRIS_COMMON_H
#define FRICTRIS_COMMON_H

#include "frictris/export.h"

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ------------------------------------------------------------------ errors */

typedef enum ft_error {
    FT_OK = 0,
    FT_ERR_NOMEM,        /* an allocation failed */
    FT_ERR_IO,           /* reading or writing a stream or a file failed */
    FT_ERR_ARG,          /* arguments that break the function's contract
                           (e.g. init = map without a configuration) */
    FT_ERR_STATE,        /* an object not in a state that allows the call
                           (e.g. loads prepared for another box) */
    FT_ERR_UNSUPPORTED,  /* not available in this build or with these
                           settings (precision = exact without
                           frictris_exact, step hooks with engine = fast) */
    FT_ERR_SYNTAX,       /* malformed input text */
    FT_ERR_RANGE,        /* a value outside its documented range; data a fit
                           cannot be made on */
    FT_ERR_SIZE,         /* a box, file or table larger than its cap */
    FT_ERR_KEY,          /* an unknown or duplicate key */
    FT_ERR_EXCLUSION,    /* a configuration violates R3 */
    FT_ERR_NOT_SITE,     /* a grain or a request at a position that is not a site */
    FT_ERR_OCCUPIED,     /* placing a grain on an occupied site */
    FT_ERR_EMPTY,        /* no grain where one was required */
    FT_ERR_INADMISSIBLE, /* a placement or move that R4 forbids */
    FT_ERR_CONVERGE      /* a fit did not converge */
} ft_error;

/* A static English sentence for an error code; never NULL ("unknown
 * error" for a value outside the enum). */
FT_EXPORT const char *ft_error_message(ft_error err);

/* ------------------------------------------------------------ diagnostics */

/* Where and why an input was refused.  file may be "" (no file: the
 * embedded defaults, an argument); line and column are 1-based, 0 when
 * unknown.  About 1 KiB: pass it by pointer. */
typedef struct ft_diag {
    ft_error code;
    char file[512];
    size_t line;
    size_t column;
    char text[512]; /* the detail: the key, the value, what was expected */
} ft_diag;

/* Resets diag (may be NULL) to FT_OK with empty fields. */
FT_EXPORT void ft_diag_clear(ft_diag *diag);

/* Fills diag (may be NULL: nothing happens) with code, the place (file may
 * be NULL for "") and a printf-formatted text, each truncated to its
 * field. */
FT_EXPORT void ft_diag_set(ft_diag *diag, ft_error code, const char *file, size_t line,
                           size_t column, const char *fmt, ...) FT_PRINTF(6, 7);

/* Formats "file:line:column: error: text" into buf, leaving out the parts
 * that are unknown (an empty file, line or column 0; an empty text is the
 * code's message).  buf is NUL-terminated when size > 0, truncated if need
 * be; nothing is written when size = 0. */
FT_EXPORT void ft_diag_format(const ft_diag *diag, char *buf, size_t size);

/* ---------------------------------------------------------------- buffers */

/* Releases a buffer that a frictris function allocated for the caller
 * (ft_render_rgb's pixels, say); NULL is accepted. */
FT_EXPORT void ft_buffer_free(void *buffer);

/* ------------------------------------------- text (spec/FORMATS.md section 0) */

/* One line of a text: [start, start + len), without its LF, and its
 * 1-based number. */
typedef struct ft_text_line {
    const char *start;
    size_t len;
    size_t number;
} ft_text_line;

/* The next line of text[0 .. len) from *pos, which it advances past the LF;
 * *number counts the lines read.  Returns 0 at the end of the text (a text
 * ending in LF has no empty last line), else 1. */
FT_EXPORT int ft_text_next_line(const char *text, size_t len, size_t *pos, size_t *number,
                                ft_text_line *out);

/* Checks one line (len bytes, without its LF) against section 0: no UTF-8
 * byte-order mark on line 1, at most max_line bytes (SIZE_MAX: no limit),
 * printable ASCII only (a CR and a tab get their own messages).  FT_OK, or
 * FT_ERR_SYNTAX with diag naming file, line and column. */
FT_EXPORT ft_error ft_text_check_line(const char *text, size_t len, const char *file, size_t line,
                                      size_t max_line, ft_diag *diag);

/* A `key = value` line of a scene or sweep file (sections 1 and 8), lexed:
 * byte offsets into the line.  A '#' after a space starts a comment; spaces
 * around the key, the '=' and the value are not part of them.  Each reader
 * decides what a missing part means and how to say so. */
typedef struct ft_text_kv {
    int blank;      /* 1: spaces only, or a comment: the other fields are 0 */
    size_t start;   /* the line's first byte that is not a space */
    size_t end;     /* the end of its content: before a comment, trailing
                       spaces dropped */
    size_t eq;      /* the first '=' in [start, end), or end if none */
    size_t key_end; /* the end of the key (spaces before '=' dropped);
                       key_end == start: no key */
    size_t value;   /* the first byte of the value; value == end: no value */
} ft_text_kv;

FT_EXPORT void ft_text_kv_lex(const char *line, size_t len, ft_text_kv *out);

/* ------------------------------------------------------------------- CSV */

/* Splits the NUL-terminated CSV line in place into at most max fields
 * (RFC 4180: a field in double quotes may hold commas, its quotes doubled),
 * unquoting them, and stores pointers into line in cell.  Returns the
 * number of fields; max + 1 when the line has more than max; 0 when a
 * quoted field is not closed or is followed by anything but a comma.  (The
 * writer, ft_csv_write_field, is in io.h.) */
FT_EXPORT size_t ft_csv_split(char *line, char **cell, size_t max);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_COMMON_H */
