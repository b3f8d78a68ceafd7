/* sweep.c - sweep files: grids of scenes (spec/FORMATS.md section 8).
 *
 * A sweep lists values for scene keys; its runs are every combination, in
 * the order the keys are listed (the first varies slowest), each repeated
 * for `seeds` consecutive seeds.  A run is known by a name made of its
 * values, so that a sweep can be resumed, split into shards and merged, and
 * any run redone alone with `frictris run --set ...`. */
#include "ft_internal.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

#define MAX_COLUMNS 16
#define MAX_VALUES 256
#define MAX_RUNS 1000000u

typedef struct column {
    char key[32];
    size_t n;           /* values listed (0 for a tie) */
    char *value[MAX_VALUES];
    int tie;            /* index of the column it copies, or -1 */
    size_t line, col;   /* where it was set, for messages */
} column;

struct ft_sweep {
    char file[FT_PATH_MAX];
    char base_scene[FT_PATH_MAX]; /* "" if none */
    char out[FT_PATH_MAX];
    uint32_t seed;
    uint32_t seeds;
    int maps;
    column col[MAX_COLUMNS];
    size_t n_cols;
    size_t runs;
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

static void join_path(char *dst, size_t size, const char *base_dir, const char *path)
{
    if (path[0] != '/' && base_dir != NULL && base_dir[0] != '\0' && strcmp(base_dir, ".") != 0)
        snprintf(dst, size, "%s/%s", base_dir, path);
    else
        snprintf(dst, size, "%s", path);
}

/* One value of a scene key, checked as `--set key=value` would be. */
static ft_error check_value(const char *key, const char *v, size_t vlen, const char *file,
                            size_t line, size_t col, ft_diag *diag)
{
    char arg[FT_SCENE_MAX_LINE + 40];
    snprintf(arg, sizeof arg, "%s=%.*s", key, (int)vlen, v);
    ft_scene sc;
    ft_scene_default(&sc);
    ft_diag d;
    ft_error err = ft_scene_set(&sc, arg, &d);
    if (err != FT_OK)
        ft_diag_set(diag, err, file, line, col, "%s", d.text);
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

static ft_error parse_line(ft_sweep *sw, const char *ln, size_t len, size_t line,
                           const char *base_dir, ft_diag *diag, unsigned *seen)
{
    const char *file = sw->file;
    size_t i = 0;
    while (i < len && ln[i] == ' ')
        i++;
    if (i == len || ln[i] == '#')
        return FT_OK;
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
    size_t kend = eq;
    while (kend > i && ln[kend - 1] == ' ')
        kend--;
    size_t v = eq + 1;
    while (v < end && ln[v] == ' ')
        v++;
    if (eq == end || kend == i || v >= end) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, i + 1,
                    eq == end ? "expected 'key = values' (no '=' on this line)"
                              : kend == i ? "missing key before '='" : "a key without values");
        return FT_ERR_SYNTAX;
    }
    const char *key = ln + i, *val = ln + v;
    size_t klen = kend - i, vlen = end - v;
    /* The sweep's own keys. */
    static const char *const own[] = {"scene", "out", "seed", "seeds", "maps"};
    for (unsigned k = 0; k < 5; k++) {
        if (strlen(own[k]) != klen || strncmp(own[k], key, klen) != 0)
            continue;
        if (*seen & (1u << k)) {
            ft_diag_set(diag, FT_ERR_KEY, file, line, i + 1, "duplicate key '%s'", own[k]);
            return FT_ERR_KEY;
        }
        *seen |= 1u << k;
        uint64_t n = 0;
        char buf[FT_PATH_MAX];
        if (vlen >= sizeof buf) {
            ft_diag_set(diag, FT_ERR_RANGE, file, line, v + 1, "%s: value too long", own[k]);
            return FT_ERR_RANGE;
        }
        memcpy(buf, val, vlen);
        buf[vlen] = '\0';
        switch (k) {
        case 0: join_path(sw->base_scene, sizeof sw->base_scene, base_dir, buf); return FT_OK;
        case 1: join_path(sw->out, sizeof sw->out, base_dir, buf); return FT_OK;
        case 2:
            if (parse_uint_value(val, vlen, 1, UINT32_MAX, &n) != FT_OK) {
                ft_diag_set(diag, FT_ERR_RANGE, file, line, v + 1,
                            "seed = %s: expected the first seed, an integer in [1, 4294967295]", buf);
                return FT_ERR_RANGE;
            }
            sw->seed = (uint32_t)n;
            return FT_OK;
        case 3:
            if (parse_uint_value(val, vlen, 1, 100000, &n) != FT_OK) {
                ft_diag_set(diag, FT_ERR_RANGE, file, line, v + 1,
                            "seeds = %s: expected a number of seeds in [1, 100000]", buf);
                return FT_ERR_RANGE;
            }
            sw->seeds = (uint32_t)n;
            return FT_OK;
        default:
            if (strcmp(buf, "yes") != 0 && strcmp(buf, "no") != 0) {
                ft_diag_set(diag, FT_ERR_SYNTAX, file, line, v + 1, "maps = %s: expected yes or no", buf);
                return FT_ERR_SYNTAX;
            }
            sw->maps = strcmp(buf, "yes") == 0;
            return FT_OK;
        }
    }
    /* A scene key: a list of values, or @KEY. */
    int known = 0; /* every scene key but seed, which `seed` and `seeds` rule */
    for (size_t k = 0; k < ft_scene_key_count(); k++) {
        const char *name = ft_scene_key_name(k);
        known |= strcmp(name, "seed") != 0 && strlen(name) == klen && strncmp(name, key, klen) == 0;
    }
    if (!known) {
        ft_diag_set(diag, FT_ERR_KEY, file, line, i + 1,
                    "unknown key '%.*s' (a sweep takes scene, out, seed, seeds, maps and the scene "
                    "keys width, height, w_c, p_up, q, taps, init, max_grains, schedule, record, engine, precision)",
                    (int)(klen > 40 ? 40 : klen), key);
        return FT_ERR_KEY;
    }
    if (find_column(sw, key, klen) >= 0) {
        ft_diag_set(diag, FT_ERR_KEY, file, line, i + 1, "duplicate key '%.*s'", (int)klen, key);
        return FT_ERR_KEY;
    }
    if (sw->n_cols == MAX_COLUMNS - 1) {
        ft_diag_set(diag, FT_ERR_RANGE, file, line, i + 1, "too many keys");
        return FT_ERR_RANGE;
    }
    column *c = &sw->col[sw->n_cols];
    memset(c, 0, sizeof *c);
    snprintf(c->key, sizeof c->key, "%.*s", (int)klen, key);
    c->tie = -1;
    c->line = line;
    c->col = v + 1;
    if (val[0] == '@') {
        int t = find_column(sw, val + 1, vlen - 1);
        if (t < 0 || sw->col[t].tie >= 0) {
            ft_diag_set(diag, FT_ERR_KEY, file, line, v + 1,
                        "%s = %.*s: '@' names a key listed (with values) above", c->key, (int)vlen, val);
            return FT_ERR_KEY;
        }
        c->tie = t;
        sw->n_cols++;
        return FT_OK;
    }
    /* values separated by spaces (a record list has no spaces here); the
     * column counts from here, so that ft_sweep_free releases the values
     * kept whichever value is refused */
    sw->n_cols++;
    size_t p = 0;
    while (p < vlen) {
        size_t q = p;
        while (q < vlen && val[q] != ' ')
            q++;
        if (c->n == MAX_VALUES) {
            ft_diag_set(diag, FT_ERR_RANGE, file, line, v + 1 + p, "more than %d values", MAX_VALUES);
            return FT_ERR_RANGE;
        }
        ft_error err = check_value(c->key, val + p, q - p, file, line, v + 1 + p, diag);
        if (err == FT_OK) {
            /* a relative map path is relative to the sweep file */
            char text[FT_PATH_MAX + 8];
            if (strcmp(c->key, "init") == 0 && q - p > 4 && strncmp(val + p, "map:", 4) == 0) {
                char path[FT_PATH_MAX];
                snprintf(path, sizeof path, "%.*s", (int)(q - p - 4), val + p + 4);
                char joined[FT_PATH_MAX];
                join_path(joined, sizeof joined, base_dir, path);
                snprintf(text, sizeof text, "map:%s", joined);
            } else {
                snprintf(text, sizeof text, "%.*s", (int)(q - p), val + p);
            }
            c->value[c->n] = malloc(strlen(text) + 1);
            if (c->value[c->n] == NULL)
                err = FT_ERR_NOMEM;
            else {
                memcpy(c->value[c->n], text, strlen(text) + 1);
                c->n++;
            }
        }
        if (err != FT_OK)
            return err;
        while (q < vlen && val[q] == ' ')
            q++;
        p = q;
    }
    return FT_OK;
}

ft_error ft_sweep_parse(const char *text, size_t len, const char *file, const char *base_dir,
                        ft_sweep **out, ft_diag *diag)
{
    ft_diag_clear(diag);
    *out = NULL;
    ft_sweep *sw = calloc(1, sizeof *sw);
    if (sw == NULL)
        return FT_ERR_NOMEM;
    snprintf(sw->file, sizeof sw->file, "%s", file ? file : "");
    sw->seed = 1;
    sw->seeds = 1;
    unsigned seen = 0;
    size_t pos = 0, line = 0;
    ft_error err = FT_OK;
    while (pos < len && err == FT_OK) {
        line++;
        const char *nl = memchr(text + pos, '\n', len - pos);
        size_t ll = nl ? (size_t)(nl - (text + pos)) : len - pos;
        err = ft_text_check_line(text + pos, ll, sw->file, line, FT_SCENE_MAX_LINE, diag);
        if (err == FT_OK)
            err = parse_line(sw, text + pos, ll, line, base_dir, diag, &seen);
        pos += ll + (nl ? 1 : 0);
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
    if (err != FT_OK) {
        ft_sweep_free(sw);
        return err;
    }
    sw->runs = (size_t)runs;
    *out = sw;
    return FT_OK;
}

const char *ft_sweep_base_scene(const ft_sweep *sw) { return sw->base_scene; }
const char *ft_sweep_out_dir(const ft_sweep *sw) { return sw->out; }
int ft_sweep_maps(const ft_sweep *sw) { return sw->maps; }
size_t ft_sweep_runs(const ft_sweep *sw) { return sw->runs; }
size_t ft_sweep_columns(const ft_sweep *sw) { return sw->n_cols + 1; }

const char *ft_sweep_column(const ft_sweep *sw, size_t k)
{
    return k < sw->n_cols ? sw->col[k].key : "seed";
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
    if (k >= sw->n_cols) {
        snprintf(buf, size, "%lu", (unsigned long)(sw->seed + (uint32_t)(i % sw->seeds)));
        return;
    }
    size_t c = sw->col[k].tie >= 0 ? (size_t)sw->col[k].tie : k;
    snprintf(buf, size, "%s", sw->col[c].value[coordinate(sw, i, c)]);
}

void ft_sweep_name(const ft_sweep *sw, size_t i, char *buf, size_t size)
{
    /* key=value pairs joined by '_'; characters other than letters, digits
     * and . + - = become '_' (a map path's slashes, say). */
    size_t used = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < ft_sweep_columns(sw) && used + 1 < size; k++) {
        char v[FT_PATH_MAX];
        ft_sweep_value(sw, i, k, v, sizeof v);
        int n = snprintf(buf + used, size - used, "%s%s=%s", k ? "_" : "", ft_sweep_column(sw, k), v);
        if (n < 0)
            break;
        used += (size_t)n < size - used ? (size_t)n : size - used - 1;
    }
    for (char *p = buf; *p; p++) {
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
    *scene = *base;
    for (size_t k = 0; k < ft_sweep_columns(sw); k++) {
        char v[FT_PATH_MAX], arg[FT_PATH_MAX + 40];
        ft_sweep_value(sw, i, k, v, sizeof v);
        snprintf(arg, sizeof arg, "%s=%s", ft_sweep_column(sw, k), v);
        ft_diag d;
        ft_error err = ft_scene_set(scene, arg, &d);
        if (err != FT_OK) {
            size_t line = k < sw->n_cols ? sw->col[k].line : 0;
            ft_diag_set(diag, err, sw->file, line, 0, "run %zu (%s): %s", i, arg, d.text);
            return err;
        }
    }
    ft_diag d;
    ft_error err = ft_scene_validate(scene, &d);
    if (err != FT_OK) {
        char name[512];
        ft_sweep_name(sw, i, name, sizeof name);
        ft_diag_set(diag, err, sw->file, 0, 0, "run %s: %s", name, d.text);
    }
    return err;
}
