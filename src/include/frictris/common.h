/* common.h - what every layer of frictris shares: error codes, diagnostics,
 * buffers the libraries return, and the text conventions of the formats
 * (spec/FORMATS.md section 0): line splitting, the checks every line of a
 * scene, map or sweep file passes, the one lexer of `key = value` lines,
 * quoted paths, the one number grammar and the splitting of CSV lines.
 * Part of libfrictris_model; libc only.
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
 *  - What is checked (tests/contract generates its cases from these
 *    headers): every pointer argument must point to a valid object unless
 *    its function says it may be NULL; a diag (ft_diag *) and a ctx
 *    (void *) always may.  A NULL where none is allowed, an enum outside
 *    its values, or a struct only initialised where a filled one is needed
 *    is refused at the function's entry, before anything is read or
 *    written: a function returning an ft_error returns FT_ERR_ARG (a new
 *    handle's pointer, when that argument is not the NULL, is set to
 *    NULL); a void function does nothing; any other returns 0 (a count, a
 *    flag, a size), a null pointer, or the value its declaration names for
 *    "none" (SIZE_MAX for a site index, -1 for a number or a column that is
 *    not there, FT_CELL_NOT_SITE, FT_OBS_NONE, NaN for a real).  A pointer
 *    and a length: the pointer is required even when the length is 0.
 *  - The libraries never print, never exit and never abort on any input or
 *    argument they document.  What can still stop the process: a broken
 *    invariant in a Debug build (FT_ASSERT, compiled out in release builds;
 *    a bug of frictris's, never input), and, in frictris_exact, GMP's own
 *    response to memory exhaustion unless the program installs a handler
 *    (ft_exact_set_out_of_memory, exact.h).  They keep no global state but
 *    GSL's error handler, swapped during a fit (analysis.h), and GMP's
 *    memory functions with their counters once that handler is installed.
 *  - Locale: no reader or writer depends on it.  Numbers are read by
 *    ft_number_real and ft_number_strtod and written by ft_snprintf (and
 *    io.h's ft_fprintf), as the C locale spells them, whatever
 *    setlocale or uselocale the host called (spec/FORMATS.md section 0).
 *  - Units: positions are lattice points (x, y) of spec/MODEL.md R1; loads
 *    are in grain weights (w_b = 1); times are in taps.
 */
#ifndef FRICTRIS_COMMON_H
#define FRICTRIS_COMMON_H

#include "frictris/export.h"

#include <stdarg.h>
#include <stdbool.h>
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
    FT_ERR_CONVERGE,     /* a fit did not converge */
    FT_ERR_PATH          /* a path that cannot be opened or created as asked:
                           a missing folder, not a folder, no permission
                           (the user's input, unlike FT_ERR_IO: a device
                           that fails while being written or read) */
} ft_error;

/* The error for a failed open(), read(), write(), mkdir() or rename() with
 * errno e: the machine's failures, FT_ERR_IO for a failing device (ENOSPC,
 * EIO, EDQUOT, EFBIG) or an exhausted resource (EMFILE, ENFILE, ENOBUFS)
 * and FT_ERR_NOMEM for ENOMEM; FT_ERR_PATH otherwise (the path or the file
 * is the cause: ENOENT, EACCES, EROFS, ...).  One policy for every layer. */
FT_EXPORT ft_error ft_error_of_errno(int e);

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
 * be; nothing is written when size = 0 (buf is required even then). */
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

/* Quoted strings (section 0, "Quoted paths"): a '"' at the start of a word
 * (after a space, an '=' or "map:"'s ':') opens a string that runs to the
 * next '"' not escaped; inside it, a space and " #" are ordinary, and the
 * escapes are \\ (a backslash), \" (a double quote) and \xNN (the byte
 * NN in hexadecimal, not 00).  The lexer above skips them when it looks
 * for a comment. */

/* The end of the space-separated word of s[0 .. len) that starts at i,
 * a quoted string counting as part of its word (i itself when i >= len). */
FT_EXPORT size_t ft_text_word_end(const char *s, size_t len, size_t i);

/* Unquotes s[0 .. len), which starts with '"' and must end with the
 * closing '"', into out (NUL-terminated, at most size - 1 bytes).  Returns
 * the length, or -1 with *stop (the offset in s of the problem) and *why (a
 * static phrase). */
FT_EXPORT long ft_text_unquote(const char *s, size_t len, char *out, size_t size, size_t *stop,
                               const char **why);

/* Whether a path must be quoted to be written in a scene or sweep file:
 * empty, starting with '"', ending with a space, holding " #", a '"' where
 * it would open a string, or a byte outside printable ASCII. */
FT_EXPORT bool ft_text_needs_quotes(const char *s);

/* s quoted: '"', s with '"' and '\\' escaped and bytes outside printable
 * ASCII as \xNN, '"'.  Writes at most size bytes (NUL-terminated when size
 * > 0); returns the length the whole needs, without the NUL (as snprintf). */
FT_EXPORT size_t ft_text_quote(const char *s, char *out, size_t size);

/* ------------------------------------ numbers (spec/FORMATS.md section 0) */

/* The verdict on a field read as a number. */
typedef enum ft_number_verdict {
    FT_NUMBER_OK = 0,
    FT_NUMBER_NONE,      /* the field does not start with a number (a
                           space, "nan", "inf", "", a letter) */
    FT_NUMBER_TRAILING,  /* a number, then other characters (at *stop) */
    FT_NUMBER_OVERFLOW,  /* an integer above 2^64 - 1, a real that
                           overflows binary64 (1e999) */
    FT_NUMBER_UNDERFLOW, /* a non-zero real that rounds to 0 */
    FT_NUMBER_LOCALE,    /* never returned: the reader does not depend on
                           the locale (kept so that the values keep their
                           numbers) */
    FT_NUMBER_NOMEM,     /* never returned: the reader allocates nothing */
    FT_NUMBER_SIGN       /* a leading '-' or '+': no field has a sign */
} ft_number_verdict;

/* The whole of s[0 .. len) as an unsigned decimal integer: one or more
 * digits 0-9 and nothing else (no sign, space, 0x, fraction or exponent;
 * leading zeros allowed).  *stop: the offset of the first byte that is not
 * part of the number (0 for FT_NUMBER_NONE).  *out is set on FT_NUMBER_OK
 * only.  Ranges are the caller's. */
FT_EXPORT ft_number_verdict ft_number_uint(const char *s, size_t len, uint64_t *out, size_t *stop);

/* The whole of s[0 .. len) as a finite binary64, rounded to nearest as
 * strtod rounds in the C locale, whatever the locale (LC_NUMERIC is never
 * consulted; thread-safe, no allocation): decimal (digits, an optional fraction '.', an
 * optional exponent e[+-]digits; at least one digit before or after the
 * point) or C99 hexadecimal (0x, hex digits, an optional fraction, an
 * optional exponent p[+-]digits).  No sign, no "inf" or "nan" (readers
 * that accept "inf" test for it first).  *stop, *out as ft_number_uint. */
FT_EXPORT ft_number_verdict ft_number_real(const char *s, size_t len, double *out, size_t *stop);

/* The length of the longest prefix of s[0 .. len) that the real grammar
 * reads (0 if none); *nonzero (may be NULL): whether a digit of the
 * mantissa is not 0. */
FT_EXPORT size_t ft_number_real_prefix(const char *s, size_t len, bool *nonzero);

/* A static phrase for a verdict ("not a number", "too large", ...;
 * "not a number" outside the enum). */
FT_EXPORT const char *ft_number_verdict_text(ft_number_verdict v);

/* strtod in the C locale, whatever the process's or the thread's locale:
 * leading C spaces (" \t\n\v\f\r"), an optional sign, then "inf",
 * "infinity", "nan", "nan(CHARS)" (any case), a decimal or a hexadecimal
 * number (the grammar above, as long a prefix as it reads); *end (may be
 * NULL) past what was read, s when nothing was (the result is then 0).
 * errno: ERANGE as strtod sets it.  Correctly rounded however long the
 * digits; thread-safe; no allocation.  s = NULL: 0, *end = NULL, errno
 * EINVAL. */
FT_EXPORT double ft_number_strtod(const char *s, char **end);

/* ------------------------------------------------- locale-free formatting */

/* printf in the C locale, whatever the process's or the thread's locale
 * (no LC_NUMERIC, no setlocale or uselocale; thread-safe, no allocation):
 * every library writer and message formats through these, so that "%.17g"
 * and "%a" spell a double as printf does in the C locale, byte for byte,
 * for every double (subnormal, -0, "inf", "-inf", "nan", "-nan"; decimal
 * ties rounded to even, as glibc in the default rounding mode).
 * Conversions: d i o u x X p c s % with their flags, width, precision and
 * length modifiers (hh h l ll z j t), and the reals a A e E f F g G (with l
 * or no length modifier; flags - + space 0, and # for e E f F g G; a
 * width; a precision except for a A).  A width or a precision above
 * FT_FORMAT_PRECISION_MAX (except the precision of s), %n, long double
 * (L), wide characters (%lc, %ls) and the locale's flags (' and I) are
 * refused: -1 with errno EINVAL, what came before the refused conversion
 * having been written. */
#define FT_FORMAT_PRECISION_MAX 120

/* A sink: writes text[0 .. len) (not NUL-terminated); 0, or non-zero to
 * stop the formatting (which returns -1, errno being the sink's). */
typedef int (*ft_format_put)(void *ctx, const char *text, size_t len);

/* Formats into put; returns the number of bytes given to it, or -1
 * (EINVAL: a refused conversion; EOVERFLOW: more than INT_MAX bytes; or
 * the sink's failure; EINVAL too for put = NULL or fmt = NULL). */
FT_EXPORT int ft_format_to(ft_format_put put, void *ctx, const char *fmt, va_list ap)
    FT_PRINTF(3, 0);

/* As vsnprintf and snprintf: at most size - 1 bytes and a NUL into buf
 * (nothing when size = 0; buf may be NULL then); returns the length the
 * whole needs, or -1 (EINVAL: also fmt = NULL, or buf = NULL with size > 0;
 * EOVERFLOW). */
FT_EXPORT int ft_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap) FT_PRINTF(3, 0);
FT_EXPORT int ft_snprintf(char *buf, size_t size, const char *fmt, ...) FT_PRINTF(3, 4);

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
