/* sweep_file.c - sweep files: grids of scenes (spec/FORMATS.md section 8).
 *
 * A sweep lists values for scene keys; its runs are every combination, in
 * the order the keys are listed (the first varies slowest), each repeated
 * for `seeds` consecutive seeds.  A run is known by a name made of its
 * values, so that a sweep can be resumed, split into shards and merged, and
 * any run redone alone with `frictris run --set ...`. */
#include "frictris/io.h"
#include "io_internal.h"

#include <inttypes.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define MAX_COLUMNS 16
#define MAX_VALUES 256
#define MAX_RUNS 1000000u

typedef struct column {
    char key[32];
    size_t n; /* values listed (0 for a tie) */
    char *value[MAX_VALUES];
    size_t value_col[MAX_VALUES]; /* each value's column */
    int tie;                      /* index of the column it copies, or -1 */
    size_t line, col;             /* where it was set, for messages */
} column;

struct ft_sweep {
    char file[FT_PATH_MAX];
    char base_scene[FT_PATH_MAX]; /* "" if none */
    char out[FT_PATH_MAX];
    uint32_t seed;
    uint32_t seeds;
    int maps;
    uint64_t checkpoint_every, checkpoint_seconds; /* 0: none (FORMATS.md 11) */
    column col[MAX_COLUMNS];
    size_t n_cols;
    size_t runs;
    size_t own_line[2], own_col[2]; /* where scene and out are set (0: not) */
};

void ft_sweep_free(ft_sweep *sw)
{
    if (sw == NULL)
        return;
    for (size_t c = 0; c < sw->n_cols; c++)
        for (size_t v = 0; v < sw->col[c].n; v++)
            free(sw->col[c].value[v]);
    free(sw);
}

static int find_column(const ft_sweep *sw, const char *key, size_t len)
{
    for (size_t c = 0; c < sw->n_cols; c++)
        if (strlen(sw->col[c].key) == len && strncmp(sw->col[c].key, key, len) == 0)
            return (int)c;
    return -1;
}

/* One value of a scene key, checked as `--set key=value` would be. */
static ft_error check_value(const char *key, const char *v, size_t vlen, const char *file,
                            size_t line, size_t col, ft_diag *diag)
{
    char arg[FT_SCENE_MAX_LINE + 40];
    snprintf(arg, sizeof arg, "%s=%.*s", key, (int)vlen, v);
    ft_scene sc;
    ft_scene_init(&sc);
    ft_diag d;
    ft_error err = ft_scene_set(&sc, arg, NULL, NULL, &d);
    if (err != FT_OK)
        ft_diag_set(diag, err, file, line, col, "%s", d.text);
    ft_scene_clear(&sc);
    return err;
}

static ft_error parse_uint_value(const char *v, size_t len, uint64_t lo, uint64_t hi, uint64_t *out)
{
    uint64_t n = 0;
    if (len == 0 || len > 12)
        return FT_ERR_RANGE;
    for (size_t i = 0; i < len; i++) {
        if (v[i] < '0' || v[i] > '9')
            return FT_ERR_SYNTAX;
        n = n * 10 + (uint64_t)(v[i] - '0');
    }
    if (n < lo || n > hi)
        return FT_ERR_RANGE;
    *out = n;
    return FT_OK;
}

/* The sweep's own keys, in the order of set_own's cases. */
static const char *const own_keys[] = {
    "scene", "out", "seed", "seeds", "maps", "checkpoint_every", "checkpoint_seconds"};
#define N_OWN (sizeof own_keys / sizeof own_keys[0])

/* A checkpoint interval (k 5: taps, 6: seconds), which changes no result:
 * it is not part of the sweep's canonical text. */
static ft_error set_interval(ft_sweep *sw, unsigned k, const char *val, size_t vlen, size_t line,
                             size_t col, ft_diag *diag)
{
    uint64_t n = 0, hi = k == 5 ? FT_MAX_TAPS : UINT32_MAX;
    if (parse_uint_value(val, vlen, 1, hi, &n) != FT_OK) {
        ft_diag_set(diag, FT_ERR_RANGE, sw->file, line, col,
                    "%s = %.*s: expected a number of %s in [1, %llu]", own_keys[k],
                    (int)(vlen > 40 ? 40 : vlen), val, k == 5 ? "taps" : "seconds",
                    (unsigned long long)hi);
        return FT_ERR_RANGE;
    }
    *(k == 5 ? &sw->checkpoint_every : &sw->checkpoint_seconds) = n;
    return FT_OK;
}

/* One of the sweep's own keys (k: scene, out, seed, seeds, maps,
 * checkpoint_every, checkpoint_seconds), its value val[0 .. vlen) at
 * column col. */
static ft_error set_own(ft_sweep *sw, unsigned k, const char *val, size_t vlen, size_t line,
                        size_t col, const char *base_dir, ft_diag *diag)
{
    if (k >= 5)
        return set_interval(sw, k, val, vlen, line, col, diag);
    const char *file = sw->file;
    uint64_t n = 0;
    char buf[FT_PATH_MAX];
    if (vlen >= sizeof buf) {
        ft_diag_set(diag, FT_ERR_RANGE, file, line, col, "%s: value too long", own_keys[k]);
        return FT_ERR_RANGE;
    }
    memcpy(buf, val, vlen);
    buf[vlen] = '\0';
    if (k <= 1 && val[0] == '"') { /* a quoted path (FORMATS.md section 0) */
        size_t stop = 0;
        const char *why = NULL;
        if (ft_text_unquote(val, vlen, buf, sizeof buf, &stop, &why) < 0) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, line, col + stop, "%s: %s", own_keys[k], why);
            return FT_ERR_SYNTAX;
        }
        if (buf[0] == '\0') { /* "" is no path, not an absent one */
            ft_diag_set(diag, FT_ERR_SYNTAX, file, line, col, "%s: the quoted path is empty",
                        own_keys[k]);
            return FT_ERR_SYNTAX;
        }
    }
    if (k <= 1) {
        sw->own_line[k] = line;
        sw->own_col[k] = col;
    }
    switch (k) {
    case 0:
        return ft_io_join_checked(sw->base_scene, base_dir, buf, "scene", file, line, col, diag);
    case 1: return ft_io_join_checked(sw->out, base_dir, buf, "out", file, line, col, diag);
    case 2:
        if (parse_uint_value(val, vlen, 1, UINT32_MAX, &n) != FT_OK) {
            ft_diag_set(diag, FT_ERR_RANGE, file, line, col,
                        "seed = %s: expected the first seed, an integer in [1, 4294967295]", buf);
            return FT_ERR_RANGE;
        }
        sw->seed = (uint32_t)n;
        break;
    case 3:
        if (parse_uint_value(val, vlen, 1, 100000, &n) != FT_OK) {
            ft_diag_set(diag, FT_ERR_RANGE, file, line, col,
                        "seeds = %s: expected a number of seeds in [1, 100000]", buf);
            return FT_ERR_RANGE;
        }
        sw->seeds = (uint32_t)n;
        break;
    default:
        if (strcmp(buf, "yes") != 0 && strcmp(buf, "no") != 0) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, line, col, "maps = %s: expected yes or no", buf);
            return FT_ERR_SYNTAX;
        }
        sw->maps = strcmp(buf, "yes") == 0;
        break;
    }
    return FT_OK;
}

/* The index of the sweep's own key key[0 .. klen), or -1. */
static int own_key(const char *key, size_t klen)
{
    for (int k = 0; k < (int)N_OWN; k++)
        if (strlen(own_keys[k]) == klen && strncmp(own_keys[k], key, klen) == 0)
            return k;
    return -1;
}

/* A scene key a sweep may list: every one but seed, which `seed` and
 * `seeds` rule.  Refused with the list of the keys a sweep takes. */
static ft_error check_scene_key(const char *key, size_t klen, const char *file, size_t line,
                                size_t col, ft_diag *diag)
{
    int k = ft_scene_key_find(key, klen);
    if (k >= 0 && k != 5 /* seed */)
        return FT_OK;
    char keys[256] = "";
    for (size_t j = 0; j < FT_SCENE_KEY_COUNT; j++) {
        size_t used = strlen(keys);
        if (j != 5)
            snprintf(keys + used, sizeof keys - used, "%s%s", used ? ", " : "",
                     ft_scene_key_name(j));
    }
    ft_diag_set(
        diag, FT_ERR_KEY, file, line, col,
        "unknown key '%.*s' (a sweep takes scene, out, seed, seeds, maps, checkpoint_every, "
        "checkpoint_seconds and the scene keys %s)",
        (int)(klen > 40 ? 40 : klen), key, keys);
    return FT_ERR_KEY;
}

/* The scene with key = value set on the defaults, for comparing values. */
static ft_error scene_of_value(const char *key, const char *value, ft_scene *sc)
{
    char arg[FT_PATH_MAX + 48];
    snprintf(arg, sizeof arg, "%s=%s", key, value);
    ft_diag d;
    return ft_scene_set(sc, arg, NULL, NULL, &d);
}

/* Run names must be injective: a value of column c may neither repeat an
 * earlier one (the same value, however spelt: 4 and 4.0, or the same map)
 * nor give the same name as one (map:d/x.map and map:d_x.map both give
 * d_x.map).  text: the value as kept, at line:col. */
static ft_error check_distinct(ft_sweep *sw, const column *c, const char *text, size_t line,
                               size_t col, ft_diag *diag)
{
    ft_scene a, b;
    ft_scene_init(&a);
    ft_scene_init(&b);
    char name_a[FT_PATH_MAX + 8], name_b[FT_PATH_MAX + 8];
    snprintf(name_a, sizeof name_a, "%s", text);
    ft_sweep_name_sanitize(name_a);
    ft_error err = scene_of_value(c->key, text, &a);
    for (size_t k = 0; err == FT_OK && k < c->n; k++) {
        err = scene_of_value(c->key, c->value[k], &b);
        if (err != FT_OK)
            break;
        snprintf(name_b, sizeof name_b, "%s", c->value[k]);
        ft_sweep_name_sanitize(name_b);
        if (ft_scene_equal(&a, &b)) {
            if (strcmp(text, c->value[k]) == 0)
                ft_diag_set(diag, FT_ERR_KEY, sw->file, line, col,
                            "%s: the value %s is listed twice: list each value once", c->key, text);
            else
                ft_diag_set(diag, FT_ERR_KEY, sw->file, line, col,
                            "%s: %s is the value %s again: list each value once", c->key, text,
                            c->value[k]);
            err = FT_ERR_KEY;
        } else if (strcmp(name_a, name_b) == 0) {
            ft_diag_set(diag, FT_ERR_KEY, sw->file, line, col,
                        "%s: the values %s and %s give runs the same name (%s): rename one", c->key,
                        c->value[k], text, name_a);
            err = FT_ERR_KEY;
        }
    }
    ft_scene_clear(&a);
    ft_scene_clear(&b);
    if (err == FT_ERR_NOMEM)
        ft_diag_set(diag, FT_ERR_NOMEM, sw->file, line, col, "out of memory");
    return err;
}

/* One value of column c, val[0 .. vlen): checked as a scene key's, kept as
 * the sweep spells it (a relative map path joined to the sweep's folder). */
static ft_error add_value(ft_sweep *sw, column *c, const char *val, size_t vlen, size_t line,
                          size_t col, const char *base_dir, ft_diag *diag)
{
    if (c->n == MAX_VALUES) {
        ft_diag_set(diag, FT_ERR_RANGE, sw->file, line, col, "more than %d values", MAX_VALUES);
        return FT_ERR_RANGE;
    }
    ft_error err = check_value(c->key, val, vlen, sw->file, line, col, diag);
    if (err != FT_OK)
        return err;
    char text[4 * FT_PATH_MAX + 8]; /* room for a quoted path */
    if (strcmp(c->key, "init") == 0 && vlen > 4 && strncmp(val, "map:", 4) == 0) {
        char path[FT_PATH_MAX], joined[FT_PATH_MAX];
        size_t stop = 0;
        const char *why = NULL;
        if (val[4] != '"')
            snprintf(path, sizeof path, "%.*s", (int)(vlen - 4), val + 4);
        else if (ft_text_unquote(val + 4, vlen - 4, path, sizeof path, &stop, &why) < 0) {
            ft_diag_set(diag, FT_ERR_SYNTAX, sw->file, line, col + 4 + stop, "init = map: %s", why);
            return FT_ERR_SYNTAX;
        }
        err = ft_io_join_checked(joined, base_dir, path, "init = map", sw->file, line, col + 4,
                                 diag);
        if (err != FT_OK)
            return err;
        /* the value as a --set takes it: quoted again when it must be */
        memcpy(text, "map:", 4);
        if (ft_text_needs_quotes(joined))
            ft_text_quote(joined, text + 4, sizeof text - 4);
        else
            snprintf(text + 4, sizeof text - 4, "%s", joined);
    } else {
        snprintf(text, sizeof text, "%.*s", (int)vlen, val);
    }
    err = check_distinct(sw, c, text, line, col, diag);
    if (err != FT_OK)
        return err;
    size_t n = strlen(text) + 1;
    if ((c->value[c->n] = malloc(n)) == NULL) {
        ft_diag_set(diag, FT_ERR_NOMEM, sw->file, line, col, "out of memory");
        return FT_ERR_NOMEM;
    }
    memcpy(c->value[c->n], text, n);
    c->value_col[c->n++] = col;
    return FT_OK;
}

/* A scene key's column: @KEY (a tie to a column above), or its values
 * separated by spaces (a record list has no spaces here). */
static ft_error add_column(ft_sweep *sw, const char *key, size_t klen, const char *val, size_t vlen,
                           size_t line, size_t key_col, size_t col, const char *base_dir,
                           ft_diag *diag)
{
    const char *file = sw->file;
    if (find_column(sw, key, klen) >= 0) {
        ft_diag_set(diag, FT_ERR_KEY, file, line, key_col, "duplicate key '%.*s'", (int)klen, key);
        return FT_ERR_KEY;
    }
    if (sw->n_cols == MAX_COLUMNS - 1) {
        ft_diag_set(diag, FT_ERR_RANGE, file, line, key_col, "too many keys");
        return FT_ERR_RANGE;
    }
    column *c = &sw->col[sw->n_cols];
    memset(c, 0, sizeof *c);
    snprintf(c->key, sizeof c->key, "%.*s", (int)klen, key);
    c->tie = -1;
    c->line = line;
    c->col = col;
    /* the column counts from here, so that ft_sweep_free releases the
     * values kept whichever value is refused */
    sw->n_cols++;
    if (val[0] == '@') {
        int t = find_column(sw, val + 1, vlen - 1);
        if (t < 0 || sw->col[t].tie >= 0) {
            ft_diag_set(diag, FT_ERR_KEY, file, line, col,
                        "%s = %.*s: '@' names a key listed (with values) above", c->key, (int)vlen,
                        val);
            sw->n_cols--;
            return FT_ERR_KEY;
        }
        c->tie = t;
        return FT_OK;
    }
    for (size_t p = 0; p < vlen;) {
        size_t q = ft_text_word_end(val, vlen, p); /* a quoted map path is one value */
        ft_error err = add_value(sw, c, val + p, q - p, line, col + p, base_dir, diag);
        if (err != FT_OK)
            return err;
        while (q < vlen && val[q] == ' ')
            q++;
        p = q;
    }
    return FT_OK;
}

static ft_error parse_line(ft_sweep *sw, const char *ln, size_t len, size_t line,
                           const char *base_dir, ft_diag *diag, unsigned *seen)
{
    ft_text_kv kv;
    ft_text_kv_lex(ln, len, &kv);
    if (kv.blank)
        return FT_OK;
    size_t i = kv.start, v = kv.value;
    if (kv.eq == kv.end || kv.key_end == i || v >= kv.end) {
        ft_diag_set(diag, FT_ERR_SYNTAX, sw->file, line, i + 1,
                    kv.eq == kv.end   ? "expected 'key = values' (no '=' on this line)"
                    : kv.key_end == i ? "missing key before '='"
                                      : "a key without values");
        return FT_ERR_SYNTAX;
    }
    const char *key = ln + i, *val = ln + v;
    size_t klen = kv.key_end - i, vlen = kv.end - v;
    int own = own_key(key, klen);
    if (own >= 0) {
        if (*seen & (1u << own)) {
            ft_diag_set(diag, FT_ERR_KEY, sw->file, line, i + 1, "duplicate key '%.*s'", (int)klen,
                        key);
            return FT_ERR_KEY;
        }
        *seen |= 1u << own;
        return set_own(sw, (unsigned)own, val, vlen, line, v + 1, base_dir, diag);
    }
    ft_error err = check_scene_key(key, klen, sw->file, line, i + 1, diag);
    if (err != FT_OK)
        return err;
    return add_column(sw, key, klen, val, vlen, line, i + 1, v + 1, base_dir, diag);
}

/* The length of the longest run name: every column's longest value (a
 * sanitized value is as long as the value), and the last seed's digits. */
static size_t longest_name(const ft_sweep *sw, size_t *widest)
{
    char seed[16];
    size_t len = (size_t)snprintf(seed, sizeof seed, "seed=%lu",
                                  (unsigned long)sw->seed + sw->seeds - 1),
           most = 0;
    *widest = sw->n_cols;
    for (size_t k = 0; k < sw->n_cols; k++) {
        const column *c = sw->col[k].tie >= 0 ? &sw->col[sw->col[k].tie] : &sw->col[k];
        size_t v = 0;
        for (size_t j = 0; j < c->n; j++)
            if (strlen(c->value[j]) > v)
                v = strlen(c->value[j]);
        len += strlen(sw->col[k].key) + 2 + v; /* KEY=VALUE_ */
        if (v > most && sw->col[k].tie < 0) {
            most = v;
            *widest = k;
        }
    }
    return len;
}

/* ft_sweep_name's hash, to find two runs of one name. */
typedef struct name_hash {
    uint64_t h;
    size_t run;
} name_hash;

static int cmp_name_hash(const void *a, const void *b)
{
    const name_hash *x = a, *y = b;
    return x->h < y->h ? -1 : x->h > y->h ? 1 : x->run < y->run ? -1 : x->run > y->run;
}

/* Every run's name is short enough for a file name, with the extensions
 * and temporaries' suffixes, and no two runs share one.  Values of one
 * column are distinct, and so are their names (check_distinct): names of
 * different runs can only meet when a value holds '=' (a map path such as
 * a_w_c=2.map), and only then are all names compared. */
static ft_error check_names(const ft_sweep *sw, ft_diag *diag)
{
    size_t widest;
    size_t len = longest_name(sw, &widest);
    if (len > FT_SWEEP_NAME_MAX) {
        const column *c = &sw->col[widest < sw->n_cols ? widest : 0];
        ft_diag_set(diag, FT_ERR_RANGE, sw->file, widest < sw->n_cols ? c->line : 0,
                    widest < sw->n_cols ? c->col : 0,
                    "run names up to %zu bytes long (at most %d, so that a run's files have "
                    "legal names): shorten the values%s%s",
                    len, FT_SWEEP_NAME_MAX, widest < sw->n_cols ? " of " : "",
                    widest < sw->n_cols ? c->key : "");
        return FT_ERR_RANGE;
    }
    bool has_eq = false;
    for (size_t k = 0; k < sw->n_cols; k++)
        for (size_t j = 0; j < sw->col[k].n; j++)
            has_eq |= strchr(sw->col[k].value[j], '=') != NULL;
    if (!has_eq || sw->runs < 2)
        return FT_OK;
    name_hash *nh = malloc(sw->runs * sizeof *nh);
    if (nh == NULL) {
        ft_diag_set(diag, FT_ERR_NOMEM, sw->file, 0, 0, "out of memory");
        return FT_ERR_NOMEM;
    }
    char a[FT_SWEEP_NAME_MAX + 1], b[FT_SWEEP_NAME_MAX + 1];
    for (size_t i = 0; i < sw->runs; i++) {
        ft_sweep_name(sw, i, a, sizeof a);
        nh[i].h = ft_checksum(FT_CHECKSUM_INIT, a, strlen(a));
        nh[i].run = i;
    }
    qsort(nh, sw->runs, sizeof *nh, cmp_name_hash);
    ft_error err = FT_OK;
    for (size_t i = 1; i < sw->runs && err == FT_OK; i++) {
        if (nh[i].h != nh[i - 1].h)
            continue;
        ft_sweep_name(sw, nh[i - 1].run, a, sizeof a);
        ft_sweep_name(sw, nh[i].run, b, sizeof b);
        if (strcmp(a, b) == 0) {
            ft_diag_set(diag, FT_ERR_KEY, sw->file, 0, 0,
                        "runs %zu and %zu have the same name %s: rename a map", nh[i - 1].run,
                        nh[i].run, a);
            err = FT_ERR_KEY;
        }
    }
    free(nh);
    return err;
}

ft_error ft_sweep_parse(const char *text, size_t len, const char *file, const char *base_dir,
                        ft_sweep **out, ft_diag *diag)
{
    if (out != NULL)
        *out = NULL;
    if (text == NULL || out == NULL)
        return FT_ERR_ARG;
    ft_diag_clear(diag);
    *out = NULL;
    ft_sweep *sw = calloc(1, sizeof *sw);
    if (sw == NULL) {
        ft_diag_set(diag, FT_ERR_NOMEM, file, 0, 0, "out of memory");
        return FT_ERR_NOMEM;
    }
    snprintf(sw->file, sizeof sw->file, "%s", file ? file : "");
    sw->seed = 1;
    sw->seeds = 1;
    unsigned seen = 0;
    size_t pos = 0, number = 0;
    ft_text_line ln;
    ft_error err = FT_OK;
    while (err == FT_OK && ft_text_next_line(text, len, &pos, &number, &ln)) {
        err = ft_text_check_line(ln.start, ln.len, sw->file, ln.number, FT_SCENE_MAX_LINE, diag);
        if (err == FT_OK)
            err = parse_line(sw, ln.start, ln.len, ln.number, base_dir, diag, &seen);
    }
    if (err == FT_OK && (uint64_t)sw->seed + sw->seeds - 1 > UINT32_MAX) {
        ft_diag_set(diag, FT_ERR_RANGE, sw->file, 0, 0,
                    "seed + seeds - 1 = %llu: the last seed must be at most 4294967295",
                    (unsigned long long)sw->seed + sw->seeds - 1);
        err = FT_ERR_RANGE;
    }
    if (err == FT_OK && sw->out[0] == '\0') {
        /* default: FILE.out beside the sweep file */
        snprintf(sw->out, sizeof sw->out, "%.*s.out", FT_PATH_MAX - 8,
                 sw->file[0] ? sw->file : "sweep");
    }
    uint64_t runs = sw->seeds;
    for (size_t c = 0; c < sw->n_cols && err == FT_OK; c++)
        if (sw->col[c].tie < 0) {
            runs *= sw->col[c].n;
            if (runs > MAX_RUNS) {
                ft_diag_set(diag, FT_ERR_SIZE, sw->file, sw->col[c].line, sw->col[c].col,
                            "the sweep has more than %u runs", MAX_RUNS);
                err = FT_ERR_SIZE;
            }
        }
    if (err == FT_OK) {
        sw->runs = (size_t)runs;
        err = check_names(sw, diag);
    }
    if (err != FT_OK) {
        ft_sweep_free(sw);
        return err;
    }
    *out = sw;
    return FT_OK;
}

ft_error ft_sweep_write(const ft_sweep *sw, FILE *out)
{
    if (sw == NULL || out == NULL)
        return FT_ERR_ARG;
    fprintf(out, "seed = %lu\nseeds = %lu\nmaps = %s\n", (unsigned long)sw->seed,
            (unsigned long)sw->seeds, sw->maps ? "yes" : "no");
    for (size_t k = 0; k < sw->n_cols; k++) {
        const column *c = &sw->col[k];
        fprintf(out, "%s =", c->key);
        if (c->tie >= 0)
            fprintf(out, " @%s", sw->col[c->tie].key);
        for (size_t j = 0; j < c->n; j++) {
            /* every value one word, as a sweep file reads it: a map path
             * with a space (kept as --set takes it) quoted */
            const char *v = c->value[j];
            if (strncmp(v, "map:", 4) == 0 && v[4] != '"' && strchr(v, ' ') != NULL) {
                char quoted[4 * FT_PATH_MAX + 8];
                ft_text_quote(v + 4, quoted, sizeof quoted);
                fprintf(out, " map:%s", quoted);
            } else {
                fprintf(out, " %s", v);
            }
        }
        fputc('\n', out);
    }
    return ferror(out) ? FT_ERR_IO : FT_OK;
}

const char *ft_sweep_base_scene(const ft_sweep *sw) { return sw == NULL ? NULL : sw->base_scene; }

void ft_sweep_path_place(const ft_sweep *sw, int out, size_t *line, size_t *col)
{
    if (sw == NULL)
        return;
    *line = sw->own_line[out != 0];
    *col = sw->own_col[out != 0];
}
const char *ft_sweep_out_dir(const ft_sweep *sw) { return sw == NULL ? NULL : sw->out; }
int ft_sweep_maps(const ft_sweep *sw) { return sw == NULL ? 0 : sw->maps; }
uint64_t ft_sweep_checkpoint_every(const ft_sweep *sw)
{
    return sw == NULL ? 0 : sw->checkpoint_every;
}
uint64_t ft_sweep_checkpoint_seconds(const ft_sweep *sw)
{
    return sw == NULL ? 0 : sw->checkpoint_seconds;
}
size_t ft_sweep_runs(const ft_sweep *sw) { return sw == NULL ? 0 : sw->runs; }
size_t ft_sweep_columns(const ft_sweep *sw) { return sw == NULL ? 0 : sw->n_cols + 1; }

const char *ft_sweep_column(const ft_sweep *sw, size_t k)
{
    if (sw == NULL)
        return NULL;
    return k < sw->n_cols ? sw->col[k].key : k == sw->n_cols ? "seed" : NULL;
}

/* The value index of column c at run i (c not a tie). */
static size_t coordinate(const ft_sweep *sw, size_t i, size_t c)
{
    size_t stride = sw->seeds;
    for (size_t d = sw->n_cols; d-- > c + 1;)
        if (sw->col[d].tie < 0)
            stride *= sw->col[d].n;
    return (i / stride) % sw->col[c].n;
}

void ft_sweep_value(const ft_sweep *sw, size_t i, size_t k, char *buf, size_t size)
{
    if (sw == NULL || buf == NULL || size == 0)
        return;
    if (i >= sw->runs || k > sw->n_cols) {
        buf[0] = '\0';
        return;
    }
    if (k == sw->n_cols) {
        snprintf(buf, size, "%lu", (unsigned long)(sw->seed + (uint32_t)(i % sw->seeds)));
        return;
    }
    size_t c = sw->col[k].tie >= 0 ? (size_t)sw->col[k].tie : k;
    snprintf(buf, size, "%s", sw->col[c].value[coordinate(sw, i, c)]);
}

void ft_sweep_place(const ft_sweep *sw, size_t i, size_t k, size_t *line, size_t *col)
{
    if (sw == NULL)
        return;
    *line = *col = 0;
    if (i >= sw->runs || k >= sw->n_cols)
        return;
    const column *c = &sw->col[k];
    *line = c->line;
    *col = c->col; /* a tie: its own "@KEY" */
    if (c->tie < 0)
        *col = c->value_col[coordinate(sw, i, k)];
}

void ft_sweep_name(const ft_sweep *sw, size_t i, char *buf, size_t size)
{
    if (sw == NULL || buf == NULL)
        return;
    /* key=value pairs joined by '_'; characters other than letters, digits
     * and . + - = become '_' (a map path's slashes, say). */
    size_t used = 0;
    if (size == 0)
        return;
    buf[0] = '\0';
    for (size_t k = 0; k < ft_sweep_columns(sw) && used + 1 < size; k++) {
        char v[FT_PATH_MAX];
        ft_sweep_value(sw, i, k, v, sizeof v);
        int n = snprintf(buf + used, size - used, "%s%s=%s", k ? "_" : "", ft_sweep_column(sw, k),
                         v);
        if (n < 0)
            break;
        used += (size_t)n < size - used ? (size_t)n : size - used - 1;
    }
    ft_sweep_name_sanitize(buf);
}

void ft_sweep_name_sanitize(char *name)
{
    if (name == NULL)
        return;
    for (char *p = name; *p; p++) {
        char ch = *p;
        int ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                 ch == '.' || ch == '+' || ch == '-' || ch == '=' || ch == '_';
        if (!ok)
            *p = '_';
    }
}

ft_error ft_sweep_scene(const ft_sweep *sw, size_t i, const ft_scene *base, ft_scene *scene,
                        ft_diag *diag)
{
    if (sw == NULL || base == NULL || scene == NULL)
        return FT_ERR_ARG;
    ft_error err = ft_scene_copy(scene, base);
    if (err != FT_OK)
        return err;
    for (size_t k = 0; k < ft_sweep_columns(sw); k++) {
        char v[4 * FT_PATH_MAX + 8], arg[4 * FT_PATH_MAX + 48]; /* a quoted map path */
        ft_sweep_value(sw, i, k, v, sizeof v);
        snprintf(arg, sizeof arg, "%s=%s", ft_sweep_column(sw, k), v);
        ft_diag d;
        err = ft_scene_set(scene, arg, NULL, NULL, &d);
        if (err != FT_OK) {
            size_t line = k < sw->n_cols ? sw->col[k].line : 0;
            ft_diag_set(diag, err, sw->file, line, 0, "run %zu (%s): %s", i, arg, d.text);
            return err;
        }
    }
    ft_diag d;
    err = ft_scene_check(scene, &d);
    if (err != FT_OK) {
        /* A combination fails (the base scene passed alone): name the line
         * of the sweep's key of that combination listed last. */
        unsigned keys = ft_scene_conflict(scene);
        size_t line = 0;
        for (size_t k = sw->n_cols; k-- > 0 && line == 0;)
            for (size_t b = 0; b < FT_SCENE_KEY_COUNT; b++)
                if (((keys >> b) & 1u) && strcmp(ft_scene_key_name(b), sw->col[k].key) == 0)
                    line = sw->col[k].line;
        char name[512];
        ft_sweep_name(sw, i, name, sizeof name);
        ft_diag_set(diag, err, sw->file, line, 0, "run %s: %s", name, d.text);
    }
    return err;
}
