/* scene.c - scene files: one run's description (spec/FORMATS.md, section 1).
 *
 * The grammar is deliberately strict (ASCII, LF line endings, spaces only,
 * every value checked for range and trailing junk) so that a scene means
 * the same thing to every implementation, and so that every mistake gets a
 * message that names the file, the line, the column and the key. */
#include "ft_internal.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

void ft_scene_default(ft_scene *scene)
{
    memset(scene, 0, sizeof *scene);
    scene->width = 40;
    scene->height = 40;
    scene->w_c = 12.0;
    scene->p_up = 0.5;
    scene->q = 0.5;
    scene->seed = 1;
    scene->taps = 1000;
    scene->init = FT_INIT_RAIN;
    scene->max_grains = FT_NO_CAP;
    scene->schedule = FT_SCHEDULE_TAP;
    scene->record = FT_REC_ALL;
}

/* Where a value came from, for messages. */
typedef struct where {
    const char *file;
    size_t line, column;
    ft_diag *diag;
} where;

/* ------------------------------------------------------------ numbers */

static bool is_digit(char c) { return c >= '0' && c <= '9'; }
static bool is_hex(char c)
{
    return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

/* For a '#' right after a value: it starts a comment only after a space. */
#define COMMENT_HINT "a comment needs a space before its '#'"

/* Common refusals for a value that is not a plain number. */
static ft_error refuse_special(const char *key, const char *v, where w)
{
    if (v[0] == '-') {
        ft_diag_set(w.diag, FT_ERR_RANGE, w.file, w.line, w.column,
                 "%s = %s: negative values are not allowed", key, v);
        return FT_ERR_RANGE;
    }
    if (v[0] == '+') {
        ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column,
                 "%s = %s: a sign is not allowed", key, v);
        return FT_ERR_SYNTAX;
    }
    if (strcmp(v, "nan") == 0 || strcmp(v, "NAN") == 0 || strcmp(v, "NaN") == 0) {
        ft_diag_set(w.diag, FT_ERR_RANGE, w.file, w.line, w.column,
                 "%s = %s: not a number", key, v);
        return FT_ERR_RANGE;
    }
    if (strcmp(v, "inf") == 0) {
        ft_diag_set(w.diag, FT_ERR_RANGE, w.file, w.line, w.column,
                 "%s = inf: only w_c may be infinite", key);
        return FT_ERR_RANGE;
    }
    return FT_OK;
}

/* An unsigned decimal integer in [lo, hi]. */
static ft_error parse_uint(const char *key, const char *v, uint64_t lo, uint64_t hi,
                           where w, uint64_t *out)
{
    ft_error err = refuse_special(key, v, w);
    if (err != FT_OK)
        return err;
    if (!is_digit(v[0])) {
        ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column,
                 "%s = %s: expected an integer", key, v);
        return FT_ERR_SYNTAX;
    }
    uint64_t n = 0;
    bool overflow = false;
    size_t i = 0;
    for (; is_digit(v[i]); i++) {
        unsigned d = (unsigned)(v[i] - '0');
        if (n > (UINT64_MAX - d) / 10)
            overflow = true;
        else
            n = n * 10 + d;
    }
    if (v[i] != '\0') {
        ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column + i,
                 "%s = %s: unexpected '%c' after the number (expected an integer%s)",
                 key, v, v[i], v[i] == '#' ? "; " COMMENT_HINT : "");
        return FT_ERR_SYNTAX;
    }
    if (overflow || n < lo || n > hi) {
        ft_diag_set(w.diag, FT_ERR_RANGE, w.file, w.line, w.column,
                 "%s = %s: out of range, must be an integer in [%llu, %llu]", key, v,
                 (unsigned long long)lo, (unsigned long long)hi);
        return FT_ERR_RANGE;
    }
    *out = n;
    return FT_OK;
}

/* Length of the longest prefix of v that is a real number: decimal
 * (digits, optional fraction, optional exponent) or C99 hexadecimal
 * (0x..., optional p exponent).  0 if none. */
static size_t real_prefix(const char *v, bool *nonzero)
{
    size_t i = 0, digits = 0;
    *nonzero = false;
    if (v[0] == '0' && (v[1] == 'x' || v[1] == 'X')) {
        i = 2;
        for (; is_hex(v[i]); i++, digits++)
            *nonzero |= v[i] != '0';
        if (v[i] == '.')
            for (i++; is_hex(v[i]); i++, digits++)
                *nonzero |= v[i] != '0';
        if (digits == 0)
            return 0;
        if ((v[i] == 'p' || v[i] == 'P')) {
            size_t j = i + 1;
            if (v[j] == '+' || v[j] == '-')
                j++;
            if (!is_digit(v[j]))
                return i;
            while (is_digit(v[j]))
                j++;
            i = j;
        }
        return i;
    }
    for (; is_digit(v[i]); i++, digits++)
        *nonzero |= v[i] != '0';
    if (v[i] == '.')
        for (i++; is_digit(v[i]); i++, digits++)
            *nonzero |= v[i] != '0';
    if (digits == 0)
        return 0;
    if (v[i] == 'e' || v[i] == 'E') {
        size_t j = i + 1;
        if (v[j] == '+' || v[j] == '-')
            j++;
        if (!is_digit(v[j]))
            return i;
        while (is_digit(v[j]))
            j++;
        i = j;
    }
    return i;
}

/* A finite real in [lo, hi], or +inf when allow_inf and v is "inf". */
static ft_error parse_real(const char *key, const char *v, double lo, double hi,
                           bool allow_inf, where w, double *out)
{
    if (allow_inf && strcmp(v, "inf") == 0) {
        *out = INFINITY;
        return FT_OK;
    }
    ft_error err = refuse_special(key, v, w);
    if (err != FT_OK)
        return err;
    bool nonzero = false;
    size_t len = real_prefix(v, &nonzero);
    if (len == 0) {
        ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column,
                 "%s = %s: expected a number%s", key, v, allow_inf ? " or inf" : "");
        return FT_ERR_SYNTAX;
    }
    if (v[len] != '\0') {
        ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column + len,
                 "%s = %s: unexpected '%c' after the number%s", key, v, v[len],
                 v[len] == '#' ? " (" COMMENT_HINT ")" : "");
        return FT_ERR_SYNTAX;
    }
    errno = 0;
    char *end = NULL;
    double d = strtod(v, &end);
    if ((size_t)(end - v) != len) {
        /* strtod read a different number than the grammar (a locale whose
         * decimal point is not '.'): refuse rather than guess. */
        ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column,
                 "%s = %s: not read as a number (is LC_NUMERIC the C locale?)", key, v);
        return FT_ERR_SYNTAX;
    }
    if (isinf(d)) {
        ft_diag_set(w.diag, FT_ERR_RANGE, w.file, w.line, w.column,
                 "%s = %s: too large for binary64", key, v);
        return FT_ERR_RANGE;
    }
    if (d == 0.0 && nonzero) {
        ft_diag_set(w.diag, FT_ERR_RANGE, w.file, w.line, w.column,
                 "%s = %s: underflows to 0 in binary64", key, v);
        return FT_ERR_RANGE;
    }
    if (!(d >= lo && d <= hi)) {
        ft_diag_set(w.diag, FT_ERR_RANGE, w.file, w.line, w.column,
                 "%s = %s: out of range, must be in [%g, %g]%s", key, v, lo, hi,
                 allow_inf ? " or inf" : "");
        return FT_ERR_RANGE;
    }
    *out = d;
    return FT_OK;
}

/* --------------------------------------------------------------- keys */

typedef ft_error (*key_parser)(ft_scene *sc, const char *key, const char *v,
                               const char *base_dir, where w);

static ft_error p_width(ft_scene *sc, const char *key, const char *v, const char *b, where w)
{
    (void)b;
    uint64_t n;
    ft_error err = parse_uint(key, v, 2, FT_MAX_WIDTH, w, &n);
    if (err == FT_OK)
        sc->width = (int32_t)n;
    return err;
}

static ft_error p_height(ft_scene *sc, const char *key, const char *v, const char *b, where w)
{
    (void)b;
    uint64_t n;
    ft_error err = parse_uint(key, v, 1, FT_MAX_HEIGHT, w, &n);
    if (err == FT_OK)
        sc->height = (int32_t)n;
    return err;
}

static ft_error p_w_c(ft_scene *sc, const char *key, const char *v, const char *b, where w)
{
    (void)b;
    return parse_real(key, v, 0.0, HUGE_VAL, true, w, &sc->w_c);
}

static ft_error p_p_up(ft_scene *sc, const char *key, const char *v, const char *b, where w)
{
    (void)b;
    return parse_real(key, v, 0.0, 1.0, false, w, &sc->p_up);
}

static ft_error p_q(ft_scene *sc, const char *key, const char *v, const char *b, where w)
{
    (void)b;
    return parse_real(key, v, 0.0, 1.0, false, w, &sc->q);
}

static ft_error p_seed(ft_scene *sc, const char *key, const char *v, const char *b, where w)
{
    (void)b;
    uint64_t n;
    size_t zeros = strspn(v, "0");
    if (zeros > 0 && v[zeros] == '\0') { /* 0, 00, ... */
        ft_diag_set(w.diag, FT_ERR_RANGE, w.file, w.line, w.column,
                    "seed = %s: out of range, must be an integer in [1, 4294967295] "
                    "(GSL would silently replace 0 by 4357)", v);
        return FT_ERR_RANGE;
    }
    ft_error err = parse_uint(key, v, 1, UINT32_MAX, w, &n);
    if (err == FT_OK)
        sc->seed = (uint32_t)n;
    return err;
}

static ft_error p_taps(ft_scene *sc, const char *key, const char *v, const char *b, where w)
{
    (void)b;
    return parse_uint(key, v, 0, FT_MAX_TAPS, w, &sc->taps);
}

static ft_error p_max_grains(ft_scene *sc, const char *key, const char *v, const char *b,
                             where w)
{
    (void)b;
    if (strcmp(v, "none") == 0) {
        sc->max_grains = FT_NO_CAP;
        return FT_OK;
    }
    return parse_uint(key, v, 0, FT_MAX_SITES, w, &sc->max_grains);
}

static ft_error p_init(ft_scene *sc, const char *key, const char *v, const char *base_dir,
                       where w)
{
    if (strcmp(v, "rain") == 0) {
        sc->init = FT_INIT_RAIN;
        sc->init_map[0] = '\0';
        return FT_OK;
    }
    if (strcmp(v, "ground") == 0) {
        sc->init = FT_INIT_GROUND;
        sc->init_map[0] = '\0';
        return FT_OK;
    }
    if (strncmp(v, "map:", 4) == 0) {
        const char *path = v + 4;
        if (path[0] == '\0') {
            ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column + 4,
                     "%s = %s: missing path after 'map:'", key, v);
            return FT_ERR_SYNTAX;
        }
        size_t plen = strlen(path);
        if (path[plen - 1] == ' ' || strstr(path, " #") != NULL) {
            /* Only --set can get here (a file's line syntax trims trailing
             * spaces and starts a comment at " #"); such a path could not
             * be written back to a scene file. */
            ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column + 4,
                        "%s: a map path cannot end with a space or contain \" #\"", key);
            return FT_ERR_SYNTAX;
        }
        int k;
        if (path[0] != '/' && base_dir != NULL && base_dir[0] != '\0' &&
            strcmp(base_dir, ".") != 0) {
            /* no second slash after a base ending in one (e.g. "/"): POSIX
             * leaves a leading "//" implementation-defined */
            const char *sep = base_dir[strlen(base_dir) - 1] == '/' ? "" : "/";
            k = snprintf(sc->init_map, sizeof sc->init_map, "%s%s%s", base_dir, sep, path);
        } else
            k = snprintf(sc->init_map, sizeof sc->init_map, "%s", path);
        if (k < 0 || (size_t)k >= sizeof sc->init_map) {
            sc->init_map[0] = '\0';
            ft_diag_set(w.diag, FT_ERR_RANGE, w.file, w.line, w.column + 4,
                     "%s: map path longer than %d bytes", key, FT_PATH_MAX - 1);
            return FT_ERR_RANGE;
        }
        sc->init = FT_INIT_MAP;
        return FT_OK;
    }
    ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column,
             "%s = %s: expected rain, ground or map:PATH", key, v);
    return FT_ERR_SYNTAX;
}

static ft_error p_schedule(ft_scene *sc, const char *key, const char *v, const char *b,
                           where w)
{
    (void)b;
    if (strcmp(v, "tap") == 0)
        sc->schedule = FT_SCHEDULE_TAP;
    else if (strcmp(v, "move") == 0)
        sc->schedule = FT_SCHEDULE_MOVE;
    else {
        ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column,
                 "%s = %s: expected tap or move", key, v);
        return FT_ERR_SYNTAX;
    }
    return FT_OK;
}

static ft_error p_engine(ft_scene *sc, const char *key, const char *v, const char *b, where w)
{
    (void)b;
    if (strcmp(v, "ref") == 0)
        sc->engine = FT_ENGINE_REF;
    else if (strcmp(v, "fast") == 0)
        sc->engine = FT_ENGINE_FAST;
    else {
        ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column,
                    "%s = %s: expected ref or fast", key, v);
        return FT_ERR_SYNTAX;
    }
    return FT_OK;
}

static ft_error p_precision(ft_scene *sc, const char *key, const char *v, const char *b, where w)
{
    (void)b;
    for (int p = FT_PRECISION_DOUBLE; p <= FT_PRECISION_EXACT; p++)
        if (strcmp(v, ft_precision_name((ft_precision)p)) == 0) {
            sc->precision = (ft_precision)p;
            return FT_OK;
        }
    ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column,
                "%s = %s: expected double, float, long_double or exact", key, v);
    return FT_ERR_SYNTAX;
}

static const char *const record_names[5] = {"rho", "mu", "R", "phi", "N"};

static ft_error p_record(ft_scene *sc, const char *key, const char *v, const char *b,
                         where w)
{
    (void)b;
    if (strcmp(v, "none") == 0) {
        sc->record = 0;
        return FT_OK;
    }
    unsigned bits = 0;
    size_t i = 0;
    for (;;) {
        while (v[i] == ' ')
            i++;
        size_t start = i;
        while (v[i] != '\0' && v[i] != ',' && v[i] != ' ')
            i++;
        size_t len = i - start;
        while (v[i] == ' ')
            i++;
        int found = -1;
        for (int k = 0; k < 5; k++)
            if (strlen(record_names[k]) == len && strncmp(v + start, record_names[k], len) == 0)
                found = k;
        if (len == 0 || found < 0) {
            ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column + start,
                     "%s = %s: expected a comma-separated list of rho, mu, R, phi, N "
                     "(or none)", key, v);
            return FT_ERR_SYNTAX;
        }
        if (bits & (1u << found)) {
            ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column + start,
                     "%s = %s: %s listed twice", key, v, record_names[found]);
            return FT_ERR_SYNTAX;
        }
        bits |= 1u << found;
        if (v[i] == '\0')
            break;
        if (v[i] != ',') {
            ft_diag_set(w.diag, FT_ERR_SYNTAX, w.file, w.line, w.column + i,
                     "%s = %s: expected ',' between observables", key, v);
            return FT_ERR_SYNTAX;
        }
        i++;
    }
    sc->record = bits;
    return FT_OK;
}

static const struct {
    const char *name;
    unsigned bit;
    key_parser parse;
} keys[] = {
    {"width", FT_KEY_WIDTH, p_width},
    {"height", FT_KEY_HEIGHT, p_height},
    {"w_c", FT_KEY_W_C, p_w_c},
    {"p_up", FT_KEY_P_UP, p_p_up},
    {"q", FT_KEY_Q, p_q},
    {"seed", FT_KEY_SEED, p_seed},
    {"taps", FT_KEY_TAPS, p_taps},
    {"init", FT_KEY_INIT, p_init},
    {"max_grains", FT_KEY_MAX_GRAINS, p_max_grains},
    {"schedule", FT_KEY_SCHEDULE, p_schedule},
    {"record", FT_KEY_RECORD, p_record},
    {"engine", FT_KEY_ENGINE, p_engine},
    {"precision", FT_KEY_PRECISION, p_precision},
};
#define N_KEYS (sizeof keys / sizeof keys[0])

size_t ft_scene_key_count(void) { return N_KEYS; }
const char *ft_scene_key_name(size_t k) { return k < N_KEYS ? keys[k].name : NULL; }

static int find_key(const char *name, size_t len)
{
    for (size_t k = 0; k < N_KEYS; k++)
        if (strlen(keys[k].name) == len && strncmp(keys[k].name, name, len) == 0)
            return (int)k;
    return -1;
}

static const char known_keys[] =
    "width, height, w_c, p_up, q, seed, taps, init, max_grains, schedule, record, engine, precision";

/* ---------------------------------------------------------- the file */

/* Refuses a byte that scene and map files may not contain (both formats
 * share this rule, spec/FORMATS.md section 0). */
static ft_error check_byte(unsigned char c, const char *file, size_t line, size_t column,
                           ft_diag *diag)
{
    if (c >= 0x20 && c <= 0x7e)
        return FT_OK;
    if (c == '\r')
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, column,
                 "carriage return: lines must end with LF only (CRLF line endings are not accepted)");
    else if (c == '\t')
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, column,
                 "tab character: use spaces");
    else
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, column,
                 "byte 0x%02x: the format is printable ASCII text", (unsigned)c);
    return FT_ERR_SYNTAX;
}

ft_error ft_text_check_line(const char *text, size_t len, const char *file, size_t line,
                            size_t max_line, ft_diag *diag)
{
    if (line == 1 && len >= 3 && (unsigned char)text[0] == 0xef &&
        (unsigned char)text[1] == 0xbb && (unsigned char)text[2] == 0xbf) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 1,
                 "UTF-8 byte-order mark at the start of the file: save it without one");
        return FT_ERR_SYNTAX;
    }
    if (len > max_line) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, max_line + 1,
                 "line longer than %zu bytes", max_line);
        return FT_ERR_SYNTAX;
    }
    for (size_t i = 0; i < len; i++)
        if (check_byte((unsigned char)text[i], file, line, i + 1, diag) != FT_OK)
            return FT_ERR_SYNTAX;
    return FT_OK;
}

/* Parses one "key = value" line (already checked to be printable ASCII). */
static ft_error parse_line(ft_scene *sc, const char *ln, size_t len, const char *file,
                           size_t line, const char *base_dir, unsigned *seen,
                           size_t *first_line, size_t *value_column, ft_diag *diag)
{
    size_t i = 0;
    while (i < len && ln[i] == ' ')
        i++;
    if (i == len || ln[i] == '#')
        return FT_OK; /* blank line or comment */
    /* A '#' after a space ends the line (a trailing comment). */
    size_t end = len;
    for (size_t j = i; j < len; j++)
        if (ln[j] == '#' && ln[j - 1] == ' ') {
            end = j;
            break;
        }
    while (end > i && ln[end - 1] == ' ')
        end--;
    size_t eq = i;
    while (eq < end && ln[eq] != '=')
        eq++;
    if (eq == end) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, i + 1,
                 "expected 'key = value' (no '=' on this line)");
        return FT_ERR_SYNTAX;
    }
    size_t kend = eq;
    while (kend > i && ln[kend - 1] == ' ')
        kend--;
    if (kend == i) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, eq + 1, "missing key before '='");
        return FT_ERR_SYNTAX;
    }
    int k = find_key(ln + i, kend - i);
    if (k < 0) {
        ft_diag_set(diag, FT_ERR_KEY, file, line, i + 1, "unknown key '%.*s' (known keys: %s)",
                 (int)(kend - i > 64 ? 64 : kend - i), ln + i, known_keys);
        return FT_ERR_KEY;
    }
    if (*seen & keys[k].bit) {
        ft_diag_set(diag, FT_ERR_KEY, file, line, i + 1,
                 "duplicate key '%s' (first set on line %zu)", keys[k].name, first_line[k]);
        return FT_ERR_KEY;
    }
    size_t v = eq + 1;
    while (v < end && ln[v] == ' ')
        v++;
    if (v == end) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, eq + 1, "key '%s' has no value",
                 keys[k].name);
        return FT_ERR_SYNTAX;
    }
    char value[FT_SCENE_MAX_LINE + 1];
    memcpy(value, ln + v, end - v);
    value[end - v] = '\0';
    where w = {file, line, v + 1, diag};
    ft_error err = keys[k].parse(sc, keys[k].name, value, base_dir, w);
    if (err != FT_OK)
        return err;
    *seen |= keys[k].bit;
    first_line[k] = line;
    value_column[k] = v + 1;
    sc->given |= keys[k].bit;
    return FT_OK;
}

ft_error ft_scene_parse(ft_scene *scene, const char *text, size_t len, const char *file,
                        const char *base_dir, ft_diag *diag)
{
    ft_diag_clear(diag);
    if (file == NULL)
        file = "";
    if (len > FT_SCENE_MAX_BYTES) {
        ft_diag_set(diag, FT_ERR_SIZE, file, 0, 0, "scene file larger than %u bytes",
                 FT_SCENE_MAX_BYTES);
        return FT_ERR_SIZE;
    }
    unsigned seen = 0;
    size_t first_line[N_KEYS] = {0}, value_column[N_KEYS] = {0};
    size_t pos = 0, line = 0;
    while (pos < len) {
        line++;
        const char *nl = memchr(text + pos, '\n', len - pos);
        size_t ll = nl ? (size_t)(nl - (text + pos)) : len - pos;
        ft_error err = ft_text_check_line(text + pos, ll, file, line, FT_SCENE_MAX_LINE, diag);
        if (err == FT_OK)
            err = parse_line(scene, text + pos, ll, file, line, base_dir, &seen, first_line,
                             value_column, diag);
        if (err != FT_OK)
            return err;
        pos += ll + (nl ? 1 : 0);
    }
    ft_error err = ft_scene_validate(scene, diag);
    if (err != FT_OK && diag != NULL) {
        /* Only the box can be wrong here (every value was checked on its
         * line): report it at the value of width or height, whichever this
         * file sets last, since that line completes the box. */
        int kw = find_key("width", 5), kh = find_key("height", 6);
        int k = first_line[kw] > first_line[kh] ? kw : kh;
        snprintf(diag->file, sizeof diag->file, "%s", file);
        diag->line = first_line[k];
        diag->column = first_line[k] ? value_column[k] : 0;
    }
    return err;
}

ft_error ft_scene_set(ft_scene *scene, const char *assignment, ft_diag *diag)
{
    ft_diag_clear(diag);
    char label[FT_SCENE_MAX_LINE + 8];
    snprintf(label, sizeof label, "--set %s", assignment);
    const char *eq = strchr(assignment, '=');
    if (eq == NULL || eq == assignment) {
        ft_diag_set(diag, FT_ERR_USAGE, label, 0, 0, "expected --set KEY=VALUE");
        return FT_ERR_USAGE;
    }
    size_t len = strlen(assignment);
    if (len > FT_SCENE_MAX_LINE) {
        ft_diag_set(diag, FT_ERR_USAGE, "--set", 0, 0, "argument longer than %u bytes",
                 FT_SCENE_MAX_LINE);
        return FT_ERR_USAGE;
    }
    size_t klen = (size_t)(eq - assignment), vlen = strlen(eq + 1);
    if (assignment[0] == ' ' || assignment[klen - 1] == ' ' || eq[1] == ' ' ||
        (vlen > 0 && eq[vlen] == ' ')) {
        /* The file's line syntax allows spaces around '=', the key and the
         * value; an argument has no such syntax: one word, KEY=VALUE. */
        ft_diag_set(diag, FT_ERR_USAGE, label, 0, 0,
                    "spaces around the key or the value are not allowed: write --set "
                    "KEY=VALUE as one argument, no space before or after '='");
        return FT_ERR_USAGE;
    }
    int k = find_key(assignment, klen);
    if (k < 0) {
        ft_diag_set(diag, FT_ERR_KEY, label, 0, 0, "unknown key '%.*s' (known keys: %s)",
                 (int)(eq - assignment > 64 ? 64 : eq - assignment), assignment, known_keys);
        return FT_ERR_KEY;
    }
    if (eq[1] == '\0') {
        ft_diag_set(diag, FT_ERR_SYNTAX, label, 0, 0, "key '%s' has no value", keys[k].name);
        return FT_ERR_SYNTAX;
    }
    for (const char *c = eq + 1; *c; c++)
        if ((unsigned char)*c < 0x20 || (unsigned char)*c > 0x7e) {
            ft_diag_set(diag, FT_ERR_SYNTAX, label, 0, 0,
                     "byte 0x%02x in the value: values are printable ASCII",
                     (unsigned)(unsigned char)*c);
            return FT_ERR_SYNTAX;
        }
    where w = {label, 0, 0, diag};
    ft_error err = keys[k].parse(scene, keys[k].name, eq + 1, NULL, w);
    if (err == FT_OK)
        scene->given |= keys[k].bit;
    return err;
}

ft_error ft_scene_validate(const ft_scene *scene, ft_diag *diag)
{
    size_t sites = 0;
    ft_error err = ft_box_check(scene->width, scene->height, &sites);
    if (err == FT_ERR_RANGE) {
        ft_diag_set(diag, err, "", 0, 0, "width %ld x height %ld: the box needs width >= 2 and height >= 1",
                 (long)scene->width, (long)scene->height);
        return err;
    }
    if (err != FT_OK && (scene->width > FT_MAX_WIDTH || scene->height > FT_MAX_HEIGHT)) {
        ft_diag_set(diag, err, "", 0, 0,
                 "width %ld x height %ld: width must be at most %d and height at most %d",
                 (long)scene->width, (long)scene->height, FT_MAX_WIDTH, FT_MAX_HEIGHT);
        return err;
    }
    if (err != FT_OK) {
        /* both at most 2^20 here: the count cannot overflow */
        uint64_t L = (uint64_t)scene->width, H = (uint64_t)scene->height;
        ft_diag_set(diag, err, "", 0, 0,
                 "width %ld x height %ld: the box has %llu sites, more than the cap of %u "
                 "(MODEL.md R1)", (long)scene->width, (long)scene->height,
                 (unsigned long long)((H + 1) / 2 * L + H / 2 * (L - 1)), FT_MAX_SITES);
        return err;
    }
    if (scene->seed == 0 || !(scene->w_c >= 0.0) || !(scene->p_up >= 0.0 && scene->p_up <= 1.0) ||
        !(scene->q >= 0.0 && scene->q <= 1.0) || scene->taps > FT_MAX_TAPS ||
        (scene->record & ~(unsigned)FT_REC_ALL) != 0 ||
        (scene->max_grains != FT_NO_CAP && scene->max_grains > FT_MAX_SITES)) {
        ft_diag_set(diag, FT_ERR_RANGE, "", 0, 0, "scene value out of range");
        return FT_ERR_RANGE;
    }
    if (scene->engine == FT_ENGINE_FAST && scene->precision != FT_PRECISION_DOUBLE) {
        ft_diag_set(diag, FT_ERR_RANGE, "", 0, 0,
                    "precision = %s needs engine = ref: the fast engine computes the loads in "
                    "binary64 only (MODEL.md R14, R15)", ft_precision_name(scene->precision));
        return FT_ERR_RANGE;
    }
    return FT_OK;
}

static int put_real(FILE *out, const char *key, double v)
{
    if (isinf(v))
        return fprintf(out, "%s = inf\n", key);
    return fprintf(out, "%s = %.17g\n", key, v);
}

ft_error ft_scene_write(const ft_scene *sc, FILE *out)
{
    int bad = 0;
    bad |= fprintf(out, "width = %ld\nheight = %ld\n", (long)sc->width, (long)sc->height) < 0;
    bad |= put_real(out, "w_c", sc->w_c) < 0;
    bad |= put_real(out, "p_up", sc->p_up) < 0;
    bad |= put_real(out, "q", sc->q) < 0;
    bad |= fprintf(out, "seed = %lu\ntaps = %llu\n", (unsigned long)sc->seed,
                   (unsigned long long)sc->taps) < 0;
    switch (sc->init) {
    case FT_INIT_RAIN: bad |= fputs("init = rain\n", out) < 0; break;
    case FT_INIT_GROUND: bad |= fputs("init = ground\n", out) < 0; break;
    case FT_INIT_MAP: bad |= fprintf(out, "init = map:%s\n", sc->init_map) < 0; break;
    }
    if (sc->max_grains == FT_NO_CAP)
        bad |= fputs("max_grains = none\n", out) < 0;
    else
        bad |= fprintf(out, "max_grains = %llu\n", (unsigned long long)sc->max_grains) < 0;
    bad |= fprintf(out, "schedule = %s\n", sc->schedule == FT_SCHEDULE_TAP ? "tap" : "move") < 0;
    bad |= fputs("record = ", out) < 0;
    if (sc->record == 0)
        bad |= fputs("none", out) < 0;
    for (int k = 0, first = 1; k < 5; k++)
        if (sc->record & (1u << k)) {
            bad |= fprintf(out, "%s%s", first ? "" : ",", record_names[k]) < 0;
            first = 0;
        }
    bad |= fputc('\n', out) == EOF;
    /* The engine changes no output (MODEL.md, Engines): the default is left
     * out, so a scene's text is the same as before the key existed. */
    if (sc->engine == FT_ENGINE_FAST)
        bad |= fputs("engine = fast\n", out) == EOF;
    /* likewise R10's own arithmetic, binary64 */
    if (sc->precision != FT_PRECISION_DOUBLE)
        bad |= fprintf(out, "precision = %s\n", ft_precision_name(sc->precision)) < 0;
    return bad ? FT_ERR_IO : FT_OK;
}

static bool same_double(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

int ft_scene_equal(const ft_scene *a, const ft_scene *b)
{
    return a->width == b->width && a->height == b->height && same_double(a->w_c, b->w_c) &&
           same_double(a->p_up, b->p_up) && same_double(a->q, b->q) && a->seed == b->seed &&
           a->taps == b->taps && a->init == b->init &&
           (a->init != FT_INIT_MAP || strcmp(a->init_map, b->init_map) == 0) &&
           a->max_grains == b->max_grains && a->schedule == b->schedule &&
           a->record == b->record && a->engine == b->engine &&
           a->precision == b->precision;
}
