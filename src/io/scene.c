/* scene.c - scene files: one run's description (spec/FORMATS.md, section 1).
 *
 * The grammar is deliberately strict (ASCII, LF line endings, spaces only,
 * every value checked for range and trailing junk) so that a scene means
 * the same thing to every implementation, and so that every mistake gets a
 * message that names the file, the line, the column and the key. */
#include "frictris/io.h"
#include "io_internal.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

void ft_scene_init(ft_scene *scene)
{
    if (scene == NULL)
        return;
    ft_params_init(&scene->params);
    scene->init_map = NULL;
}

void ft_scene_clear(ft_scene *scene)
{
    if (scene == NULL)
        return;
    free(scene->init_map);
    scene->init_map = NULL;
}

/* A copy of s (NULL for NULL): FT_OK or FT_ERR_NOMEM. */
static ft_error copy_string(const char *s, char **out)
{
    *out = NULL;
    if (s == NULL)
        return FT_OK;
    size_t n = strlen(s) + 1;
    if ((*out = malloc(n)) == NULL)
        return FT_ERR_NOMEM;
    memcpy(*out, s, n);
    return FT_OK;
}

ft_error ft_scene_copy(ft_scene *dst, const ft_scene *src)
{
    if (dst == NULL || src == NULL)
        return FT_ERR_ARG;
    char *map = NULL;
    ft_error err = copy_string(src->init_map, &map);
    if (err != FT_OK)
        return err;
    free(dst->init_map);
    dst->params = src->params;
    dst->init_map = map;
    return FT_OK;
}

ft_error ft_scene_set_map(ft_scene *scene, const char *path)
{
    if (scene == NULL)
        return FT_ERR_ARG;
    if (path != NULL && strlen(path) >= FT_PATH_MAX)
        return FT_ERR_RANGE;
    char *map = NULL;
    ft_error err = copy_string(path, &map);
    if (err != FT_OK)
        return err;
    free(scene->init_map);
    scene->init_map = map;
    if (path != NULL)
        scene->params.init = FT_INIT_MAP;
    else if (scene->params.init == FT_INIT_MAP)
        scene->params.init = FT_INIT_RAIN;
    return FT_OK;
}

/* Where a value came from, for messages. */
typedef struct where {
    const char *file;
    size_t line, column;
    ft_diag *diag;
} where;

/* ------------------------------------------------------------ numbers */

/* For a '#' right after a value: it starts a comment only after a space. */
#define COMMENT_HINT "a comment needs a space before its '#'"

/* Common refusals for a value that is not a plain number. */
static ft_error refuse_special(const char *key, const char *v, const where *w)
{
    if (v[0] == '-') {
        ft_diag_set(w->diag, FT_ERR_RANGE, w->file, w->line, w->column,
                    "%s = %s: negative values are not allowed", key, v);
        return FT_ERR_RANGE;
    }
    if (v[0] == '+') {
        ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column,
                    "%s = %s: a sign is not allowed", key, v);
        return FT_ERR_SYNTAX;
    }
    if (strcmp(v, "nan") == 0 || strcmp(v, "NAN") == 0 || strcmp(v, "NaN") == 0) {
        ft_diag_set(w->diag, FT_ERR_RANGE, w->file, w->line, w->column, "%s = %s: not a number",
                    key, v);
        return FT_ERR_RANGE;
    }
    if (strcmp(v, "inf") == 0) {
        ft_diag_set(w->diag, FT_ERR_RANGE, w->file, w->line, w->column,
                    "%s = inf: only w_c may be infinite", key);
        return FT_ERR_RANGE;
    }
    return FT_OK;
}

/* An unsigned decimal integer in [lo, hi]. */
static ft_error parse_uint(const char *key, const char *v, uint64_t lo, uint64_t hi, const where *w,
                           uint64_t *out)
{
    ft_error err = refuse_special(key, v, w);
    if (err != FT_OK)
        return err;
    uint64_t n = 0;
    size_t i = 0;
    ft_number_verdict nv = ft_number_uint(v, strlen(v), &n, &i);
    if (nv == FT_NUMBER_NONE) {
        ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column,
                    "%s = %s: expected an integer", key, v);
        return FT_ERR_SYNTAX;
    }
    if (nv == FT_NUMBER_TRAILING) {
        ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column + i,
                    "%s = %s: unexpected '%c' after the number (expected an integer%s)", key, v,
                    v[i], v[i] == '#' ? "; " COMMENT_HINT : "");
        return FT_ERR_SYNTAX;
    }
    if (nv == FT_NUMBER_OVERFLOW || n < lo || n > hi) {
        ft_diag_set(w->diag, FT_ERR_RANGE, w->file, w->line, w->column,
                    "%s = %s: out of range, must be an integer in [%llu, %llu]", key, v,
                    (unsigned long long)lo, (unsigned long long)hi);
        return FT_ERR_RANGE;
    }
    *out = n;
    return FT_OK;
}

/* A finite real in [lo, hi], or +inf when allow_inf and v is "inf". */
static ft_error parse_real(const char *key, const char *v, double lo, double hi, bool allow_inf,
                           const where *w, double *out)
{
    if (allow_inf && strcmp(v, "inf") == 0) {
        *out = INFINITY;
        return FT_OK;
    }
    ft_error err = refuse_special(key, v, w);
    if (err != FT_OK)
        return err;
    double d = 0;
    size_t len = 0;
    ft_number_verdict nv = ft_number_real(v, strlen(v), &d, &len);
    if (nv == FT_NUMBER_NONE) {
        ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column,
                    "%s = %s: expected a number%s", key, v, allow_inf ? " or inf" : "");
        return FT_ERR_SYNTAX;
    }
    if (nv == FT_NUMBER_TRAILING) {
        ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column + len,
                    "%s = %s: unexpected '%c' after the number%s", key, v, v[len],
                    v[len] == '#' ? " (" COMMENT_HINT ")" : "");
        return FT_ERR_SYNTAX;
    }
    if (nv == FT_NUMBER_LOCALE || nv == FT_NUMBER_NOMEM) {
        ft_diag_set(w->diag, nv == FT_NUMBER_NOMEM ? FT_ERR_NOMEM : FT_ERR_SYNTAX, w->file, w->line,
                    w->column, "%s = %s: %s", key, v, ft_number_verdict_text(nv));
        return nv == FT_NUMBER_NOMEM ? FT_ERR_NOMEM : FT_ERR_SYNTAX;
    }
    if (nv == FT_NUMBER_OVERFLOW) {
        ft_diag_set(w->diag, FT_ERR_RANGE, w->file, w->line, w->column,
                    "%s = %s: too large for binary64", key, v);
        return FT_ERR_RANGE;
    }
    if (nv == FT_NUMBER_UNDERFLOW) {
        ft_diag_set(w->diag, FT_ERR_RANGE, w->file, w->line, w->column,
                    "%s = %s: underflows to 0 in binary64", key, v);
        return FT_ERR_RANGE;
    }
    if (!(d >= lo && d <= hi)) {
        ft_diag_set(w->diag, FT_ERR_RANGE, w->file, w->line, w->column,
                    "%s = %s: out of range, must be in [%g, %g]%s", key, v, lo, hi,
                    allow_inf ? " or inf" : "");
        return FT_ERR_RANGE;
    }
    *out = d;
    return FT_OK;
}

/* --------------------------------------------------------------- keys */

typedef ft_error (*key_parser)(ft_scene *sc, const char *key, const char *v, const char *base_dir,
                               const where *w);

static ft_error p_width(ft_scene *sc, const char *key, const char *v, const char *b, const where *w)
{
    (void)b;
    uint64_t n;
    ft_error err = parse_uint(key, v, FT_MIN_WIDTH, FT_MAX_WIDTH, w, &n);
    if (err == FT_OK)
        sc->params.width = (int32_t)n;
    return err;
}

static ft_error p_height(ft_scene *sc, const char *key, const char *v, const char *b,
                         const where *w)
{
    (void)b;
    uint64_t n;
    ft_error err = parse_uint(key, v, FT_MIN_HEIGHT, FT_MAX_HEIGHT, w, &n);
    if (err == FT_OK)
        sc->params.height = (int32_t)n;
    return err;
}

static ft_error p_w_c(ft_scene *sc, const char *key, const char *v, const char *b, const where *w)
{
    (void)b;
    return parse_real(key, v, 0.0, HUGE_VAL, true, w, &sc->params.w_c);
}

static ft_error p_p_up(ft_scene *sc, const char *key, const char *v, const char *b, const where *w)
{
    (void)b;
    return parse_real(key, v, 0.0, 1.0, false, w, &sc->params.p_up);
}

static ft_error p_q(ft_scene *sc, const char *key, const char *v, const char *b, const where *w)
{
    (void)b;
    return parse_real(key, v, 0.0, 1.0, false, w, &sc->params.q);
}

static ft_error p_seed(ft_scene *sc, const char *key, const char *v, const char *b, const where *w)
{
    (void)b;
    uint64_t n;
    size_t zeros = strspn(v, "0");
    if (zeros > 0 && v[zeros] == '\0') { /* 0, 00, ... */
        ft_diag_set(w->diag, FT_ERR_RANGE, w->file, w->line, w->column,
                    "seed = %s: out of range, must be an integer in [1, 4294967295] (GSL would "
                    "silently replace 0 by 4357)",
                    v);
        return FT_ERR_RANGE;
    }
    ft_error err = parse_uint(key, v, 1, UINT32_MAX, w, &n);
    if (err == FT_OK)
        sc->params.seed = (uint32_t)n;
    return err;
}

static ft_error p_taps(ft_scene *sc, const char *key, const char *v, const char *b, const where *w)
{
    (void)b;
    return parse_uint(key, v, 0, FT_MAX_TAPS, w, &sc->params.taps);
}

static ft_error p_max_grains(ft_scene *sc, const char *key, const char *v, const char *b,
                             const where *w)
{
    (void)b;
    if (strcmp(v, "none") == 0) {
        sc->params.max_grains = FT_NO_CAP;
        return FT_OK;
    }
    return parse_uint(key, v, 0, FT_MAX_SITES, w, &sc->params.max_grains);
}

/* init = map:PATH, the path joined to base_dir when it is relative. */
static ft_error set_map_path(ft_scene *sc, const char *key, const char *path, const char *base_dir,
                             const where *w)
{
    char unquoted[FT_PATH_MAX];
    if (path[0] == '"') { /* FORMATS.md section 0, "Quoted paths" */
        size_t stop = 0;
        const char *why = NULL;
        if (ft_text_unquote(path, strlen(path), unquoted, sizeof unquoted, &stop, &why) < 0) {
            bool long_path = strcmp(why, "too long") == 0;
            ft_diag_set(w->diag, long_path ? FT_ERR_RANGE : FT_ERR_SYNTAX, w->file, w->line,
                        w->column + 4 + (long_path ? 0 : stop), "%s: %s", key,
                        long_path ? "map path longer than 4095 bytes" : why);
            return w->diag->code;
        }
        if (unquoted[0] == '\0') {
            ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column + 4,
                        "%s: the quoted map path is empty", key);
            return FT_ERR_SYNTAX;
        }
        path = unquoted;
    }
    char joined[FT_PATH_MAX];
    if (ft_io_join_path(joined, sizeof joined, base_dir, path) >= sizeof joined) {
        ft_diag_set(w->diag, FT_ERR_RANGE, w->file, w->line, w->column + 4,
                    "%s: map path longer than %d bytes", key, FT_PATH_MAX - 1);
        return FT_ERR_RANGE;
    }
    ft_error err = ft_scene_set_map(sc, joined);
    if (err != FT_OK)
        ft_diag_set(w->diag, err, w->file, w->line, w->column, "%s", ft_error_message(err));
    return err;
}

static ft_error p_init(ft_scene *sc, const char *key, const char *v, const char *base_dir,
                       const where *w)
{
    if (strcmp(v, "rain") == 0 || strcmp(v, "ground") == 0) {
        (void)ft_scene_set_map(sc, NULL);
        sc->params.init = strcmp(v, "rain") == 0 ? FT_INIT_RAIN : FT_INIT_GROUND;
        return FT_OK;
    }
    if (strncmp(v, "map:", 4) == 0) {
        if (v[4] == '\0') {
            ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column + 4,
                        "%s = %s: missing path after 'map:'", key, v);
            return FT_ERR_SYNTAX;
        }
        return set_map_path(sc, key, v + 4, base_dir, w);
    }
    ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column,
                "%s = %s: expected rain, ground or map:PATH", key, v);
    return FT_ERR_SYNTAX;
}

/* The one parser of the keys whose value is one of a few names: *out
 * receives the index of v among name(0) .. name(count - 1). */
static ft_error parse_enum(const char *key, const char *v, const char *(*name)(unsigned),
                           unsigned count, const where *w, unsigned *out)
{
    for (unsigned k = 0; k < count; k++)
        if (strcmp(v, name(k)) == 0) {
            *out = k;
            return FT_OK;
        }
    char expected[160] = "";
    for (unsigned k = 0; k < count; k++) {
        size_t used = strlen(expected);
        snprintf(expected + used, sizeof expected - used, "%s%s",
                 k == 0           ? ""
                 : k + 1 == count ? " or "
                                  : ", ",
                 name(k));
    }
    ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column, "%s = %s: expected %s", key, v,
                expected);
    return FT_ERR_SYNTAX;
}

/* The keys whose value is one of a few names, as one table: the names
 * (the model's own spelling), their number, and where the value goes. */
static const char *schedule_name(unsigned k) { return ft_schedule_name((ft_schedule)k); }
static const char *engine_name(unsigned k) { return ft_engine_name((ft_engine)k); }
static const char *precision_name(unsigned k) { return ft_precision_name((ft_precision)k); }
static void set_schedule(ft_params *p, unsigned k) { p->schedule = (ft_schedule)k; }
static void set_engine(ft_params *p, unsigned k) { p->engine = (ft_engine)k; }
static void set_precision(ft_params *p, unsigned k) { p->precision = (ft_precision)k; }
static const char *rain_stop_name(unsigned k) { return ft_rain_stop_name((ft_rain_stop)k); }
static void set_rain_stop(ft_params *p, unsigned k) { p->rain_stop = (ft_rain_stop)k; }

static const struct enum_key {
    const char *key;
    const char *(*name)(unsigned);
    unsigned count;
    void (*set)(ft_params *p, unsigned k);
} enum_keys[] = {
    {"schedule", schedule_name, FT_SCHEDULE_COUNT, set_schedule},
    {"engine", engine_name, FT_ENGINE_COUNT, set_engine},
    {"precision", precision_name, FT_PRECISION_COUNT, set_precision},
    {"rain_stop", rain_stop_name, FT_RAIN_STOP_COUNT, set_rain_stop}, /* R8 */
};

static ft_error p_enum(ft_scene *sc, const char *key, const char *v, const char *b, const where *w)
{
    (void)b;
    for (size_t e = 0; e < sizeof enum_keys / sizeof enum_keys[0]; e++) {
        if (strcmp(key, enum_keys[e].key) != 0)
            continue;
        unsigned k = 0;
        ft_error err = parse_enum(key, v, enum_keys[e].name, enum_keys[e].count, w, &k);
        if (err == FT_OK)
            enum_keys[e].set(&sc->params, k);
        return err;
    }
    return FT_ERR_KEY; /* not reached: the key table names only the keys above */
}

/* The observable spelled v[0 .. len), or -1. */
static int find_observable(const char *v, size_t len)
{
    for (size_t k = 0; k < FT_OBS_COUNT; k++)
        if (strlen(ft_obs_name(k)) == len && strncmp(v, ft_obs_name(k), len) == 0)
            return (int)k;
    return -1;
}

static ft_error p_record(ft_scene *sc, const char *key, const char *v, const char *b,
                         const where *w)
{
    (void)b;
    if (strcmp(v, "none") == 0) {
        sc->params.record = 0;
        return FT_OK;
    }
    unsigned bits = 0;
    for (size_t i = 0;;) {
        while (v[i] == ' ')
            i++;
        size_t start = i;
        while (v[i] != '\0' && v[i] != ',' && v[i] != ' ')
            i++;
        size_t len = i - start;
        int found = find_observable(v + start, len);
        while (v[i] == ' ')
            i++;
        if (len == 0 || found < 0) {
            ft_diag_set(
                w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column + start,
                "%s = %s: expected a comma-separated list of rho, mu, R, phi, N, mu_pile (or none)",
                key, v);
            return FT_ERR_SYNTAX;
        }
        if (bits & (1u << found)) {
            ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column + start,
                        "%s = %s: %s listed twice", key, v, ft_obs_name((size_t)found));
            return FT_ERR_SYNTAX;
        }
        bits |= 1u << found;
        if (v[i] == '\0')
            break;
        if (v[i] != ',') {
            ft_diag_set(w->diag, FT_ERR_SYNTAX, w->file, w->line, w->column + i,
                        "%s = %s: expected ',' between observables", key, v);
            return FT_ERR_SYNTAX;
        }
        i++;
    }
    sc->params.record = bits;
    return FT_OK;
}

/* The keys of FORMATS.md section 1, in its order: key k has bit 1u << k. */
static const struct {
    const char *name;
    key_parser parse;
} keys[FT_SCENE_KEY_COUNT] = {
    {"width", p_width},
    {"height", p_height},
    {"w_c", p_w_c},
    {"p_up", p_p_up},
    {"q", p_q},
    {"seed", p_seed},
    {"taps", p_taps},
    {"init", p_init},
    {"max_grains", p_max_grains},
    {"schedule", p_enum},
    {"record", p_record},
    {"engine", p_enum},
    {"precision", p_enum},
    {"rain_stop", p_enum},
};

const char *ft_scene_key_name(size_t k) { return k < FT_SCENE_KEY_COUNT ? keys[k].name : NULL; }

int ft_scene_key_find(const char *name, size_t len)
{
    if (name == NULL)
        return -1;
    for (size_t k = 0; k < FT_SCENE_KEY_COUNT; k++)
        if (strlen(keys[k].name) == len && strncmp(keys[k].name, name, len) == 0)
            return (int)k;
    return -1;
}

/* "width, height, ..., rain_stop": the keys, for messages. */
static const char *known_keys(char *buf, size_t size)
{
    buf[0] = '\0';
    for (size_t k = 0; k < FT_SCENE_KEY_COUNT; k++) {
        size_t used = strlen(buf);
        snprintf(buf + used, size - used, "%s%s", k ? ", " : "", keys[k].name);
    }
    return buf;
}

/* ---------------------------------------------------------- the file */

/* Parses one "key = value" line (already checked to be printable ASCII). */
static ft_error parse_line(ft_scene *sc, const char *ln, size_t len, const char *file, size_t line,
                           const char *base_dir, ft_scene_keys *seen, ft_diag *diag)
{
    ft_text_kv kv;
    ft_text_kv_lex(ln, len, &kv);
    if (kv.blank)
        return FT_OK;
    if (kv.eq == kv.end) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, kv.start + 1,
                    "expected 'key = value' (no '=' on this line)");
        return FT_ERR_SYNTAX;
    }
    if (kv.key_end == kv.start) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, kv.eq + 1, "missing key before '='");
        return FT_ERR_SYNTAX;
    }
    size_t klen = kv.key_end - kv.start;
    int k = ft_scene_key_find(ln + kv.start, klen);
    if (k < 0) {
        char known[256];
        ft_diag_set(diag, FT_ERR_KEY, file, line, kv.start + 1,
                    "unknown key '%.*s' (known keys: %s)", (int)(klen > 64 ? 64 : klen),
                    ln + kv.start, known_keys(known, sizeof known));
        return FT_ERR_KEY;
    }
    if (seen->given & (1u << k)) {
        ft_diag_set(diag, FT_ERR_KEY, file, line, kv.start + 1,
                    "duplicate key '%s' (first set on line %zu)", keys[k].name, seen->line[k]);
        return FT_ERR_KEY;
    }
    if (kv.value == kv.end) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, kv.eq + 1, "key '%s' has no value",
                    keys[k].name);
        return FT_ERR_SYNTAX;
    }
    char value[FT_SCENE_MAX_LINE + 1];
    memcpy(value, ln + kv.value, kv.end - kv.value);
    value[kv.end - kv.value] = '\0';
    where w = {file, line, kv.value + 1, diag};
    ft_error err = keys[k].parse(sc, keys[k].name, value, base_dir, &w);
    if (err != FT_OK)
        return err;
    seen->given |= 1u << k;
    seen->line[k] = line;
    seen->column[k] = kv.value + 1;
    return FT_OK;
}

ft_error ft_scene_parse(ft_scene *scene, const char *text, size_t len, const char *file,
                        const char *base_dir, ft_scene_keys *keys_out, ft_diag *diag)
{
    if (scene == NULL || text == NULL)
        return FT_ERR_ARG;
    ft_diag_clear(diag);
    ft_scene_keys seen;
    memset(&seen, 0, sizeof seen);
    if (file == NULL)
        file = "";
    if (len > FT_SCENE_MAX_BYTES) {
        ft_diag_set(diag, FT_ERR_SIZE, file, 0, 0, "scene file larger than %u bytes",
                    FT_SCENE_MAX_BYTES);
        return FT_ERR_SIZE;
    }
    size_t pos = 0, number = 0;
    ft_text_line ln;
    while (ft_text_next_line(text, len, &pos, &number, &ln)) {
        ft_error err = ft_text_check_line(ln.start, ln.len, file, ln.number, FT_SCENE_MAX_LINE,
                                          diag);
        if (err == FT_OK)
            err = parse_line(scene, ln.start, ln.len, file, ln.number, base_dir, &seen, diag);
        if (err != FT_OK)
            return err;
    }
    if (keys_out != NULL)
        *keys_out = seen;
    ft_error err = ft_scene_check(scene, diag);
    if (err != FT_OK && diag != NULL) {
        /* Every value was checked on its line: what is left is a
         * combination, reported at the value of its key that this file
         * sets last, since that line completes it. */
        unsigned conflict = ft_scene_conflict(scene);
        size_t line = 0, column = 0;
        for (size_t k = 0; k < FT_SCENE_KEY_COUNT; k++)
            if ((conflict & (1u << k)) && seen.line[k] > line) {
                line = seen.line[k];
                column = seen.column[k];
            }
        snprintf(diag->file, sizeof diag->file, "%s", file);
        diag->line = line;
        diag->column = column;
    }
    return err;
}

/* The checks of an assignment's form: one word KEY=VALUE, printable. */
static ft_error check_assignment(const char *a, const char *origin, const char *label,
                                 ft_diag *diag)
{
    const char *eq = strchr(a, '=');
    const char *o = origin ? origin : "", *sp = origin ? " " : "";
    if (eq == NULL || eq == a) {
        ft_diag_set(diag, FT_ERR_SYNTAX, label, 0, 0, "expected %s%sKEY=VALUE", o, sp);
        return FT_ERR_SYNTAX;
    }
    if (strlen(a) > FT_SCENE_MAX_LINE) {
        ft_diag_set(diag, FT_ERR_SYNTAX, o, 0, 0, "argument longer than %u bytes",
                    FT_SCENE_MAX_LINE);
        return FT_ERR_SYNTAX;
    }
    size_t klen = (size_t)(eq - a), vlen = strlen(eq + 1);
    if (a[0] == ' ' || a[klen - 1] == ' ' || eq[1] == ' ' || (vlen > 0 && eq[vlen] == ' ')) {
        /* The file's line syntax allows spaces around '=', the key and the
         * value; an assignment has no such syntax: one word, KEY=VALUE. */
        ft_diag_set(diag, FT_ERR_SYNTAX, label, 0, 0,
                    "spaces around the key or the value are not allowed: write %s%sKEY=VALUE as "
                    "one argument, no space before or after '='",
                    o, sp);
        return FT_ERR_SYNTAX;
    }
    return FT_OK;
}

ft_error ft_scene_set(ft_scene *scene, const char *assignment, const char *origin, unsigned *key,
                      ft_diag *diag)
{
    if (scene == NULL || assignment == NULL)
        return FT_ERR_ARG;
    ft_diag_clear(diag);
    char label[FT_SCENE_MAX_LINE + 64];
    snprintf(label, sizeof label, "%s%s%s", origin ? origin : "", origin ? " " : "", assignment);
    ft_error err = check_assignment(assignment, origin, label, diag);
    if (err != FT_OK)
        return err;
    const char *eq = strchr(assignment, '=');
    size_t klen = (size_t)(eq - assignment);
    int k = ft_scene_key_find(assignment, klen);
    if (k < 0) {
        char known[256];
        ft_diag_set(diag, FT_ERR_KEY, label, 0, 0, "unknown key '%.*s' (known keys: %s)",
                    (int)(klen > 64 ? 64 : klen), assignment, known_keys(known, sizeof known));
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
    err = keys[k].parse(scene, keys[k].name, eq + 1, NULL, &w);
    if (err == FT_OK && key != NULL)
        *key = 1u << k;
    return err;
}

ft_error ft_scene_check(const ft_scene *scene, ft_diag *diag)
{
    if (scene == NULL)
        return FT_ERR_ARG;
    if (scene->params.init == FT_INIT_MAP && scene->init_map == NULL) {
        ft_diag_set(diag, FT_ERR_ARG, "", 0, 0, "init = map without a map path");
        return FT_ERR_ARG;
    }
    return ft_params_check(&scene->params, diag);
}

unsigned ft_scene_conflict(const ft_scene *scene)
{
    if (scene == NULL)
        return 0;
    const ft_params *p = &scene->params;
    if (ft_config_check_box(p->width, p->height, NULL) != FT_OK)
        return FT_KEY_WIDTH | FT_KEY_HEIGHT;
    if (ft_params_check(p, NULL) != FT_OK)
        return FT_KEY_ENGINE | FT_KEY_PRECISION;
    return 0;
}

static int put_real(FILE *out, const char *key, double v)
{
    if (isinf(v))
        return fprintf(out, "%s = inf\n", key);
    return ft_fprintf(out, "%s = %.17g\n", key, v);
}

/* init = map:PATH, quoted when the line syntax could not carry PATH as it
 * is (FORMATS.md section 0): whatever is written reads back. */
static int put_map_path(FILE *out, const char *path)
{
    if (!ft_text_needs_quotes(path))
        return fprintf(out, "init = map:%s\n", path);
    size_t need = ft_text_quote(path, NULL, 0) + 1;
    char *q = malloc(need);
    if (q == NULL)
        return -1;
    ft_text_quote(path, q, need);
    int k = fprintf(out, "init = map:%s\n", q);
    free(q);
    return k;
}

ft_error ft_scene_write(const ft_scene *scene, FILE *out)
{
    if (scene == NULL || out == NULL)
        return FT_ERR_ARG;
    const ft_params *p = &scene->params;
    int bad = fprintf(out, "width = %ld\nheight = %ld\n", (long)p->width, (long)p->height) < 0;
    bad |= put_real(out, "w_c", p->w_c) < 0;
    bad |= put_real(out, "p_up", p->p_up) < 0;
    bad |= put_real(out, "q", p->q) < 0;
    bad |= fprintf(out, "seed = %lu\ntaps = %llu\n", (unsigned long)p->seed,
                   (unsigned long long)p->taps) < 0;
    if (p->init == FT_INIT_MAP)
        bad |= put_map_path(out, scene->init_map ? scene->init_map : "") < 0;
    else
        bad |= fprintf(out, "init = %s\n", ft_init_name(p->init)) < 0;
    if (p->max_grains == FT_NO_CAP)
        bad |= fputs("max_grains = none\n", out) < 0;
    else
        bad |= fprintf(out, "max_grains = %llu\n", (unsigned long long)p->max_grains) < 0;
    bad |= fprintf(out, "schedule = %s\n", ft_schedule_name(p->schedule)) < 0;
    bad |= fputs("record = ", out) < 0;
    if (p->record == 0)
        bad |= fputs("none", out) < 0;
    for (size_t k = 0, first = 1; k < FT_OBS_COUNT; k++)
        if (p->record & (1u << k)) {
            bad |= fprintf(out, "%s%s", first ? "" : ",", ft_obs_name(k)) < 0;
            first = 0;
        }
    bad |= fputc('\n', out) == EOF;
    /* The engine changes no output (MODEL.md R14): the default is left out,
     * so a scene's text is the same as before the key existed; likewise
     * R10's own arithmetic, binary64 (R15), and R8's full rain. */
    if (p->engine != FT_ENGINE_REF)
        bad |= fprintf(out, "engine = %s\n", ft_engine_name(p->engine)) < 0;
    if (p->precision != FT_PRECISION_DOUBLE)
        bad |= fprintf(out, "precision = %s\n", ft_precision_name(p->precision)) < 0;
    if (p->rain_stop != FT_RAIN_FULL)
        bad |= fprintf(out, "rain_stop = %s\n", ft_rain_stop_name(p->rain_stop)) < 0;
    return bad ? FT_ERR_IO : FT_OK;
}

int ft_scene_equal(const ft_scene *a, const ft_scene *b)
{
    if (a == NULL || b == NULL || !ft_params_equal(&a->params, &b->params))
        return 0;
    if (a->params.init != FT_INIT_MAP)
        return 1;
    return a->init_map != NULL && b->init_map != NULL && strcmp(a->init_map, b->init_map) == 0;
}
