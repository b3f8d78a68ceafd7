/* manifest.c - a sweep folder's manifest (spec/FORMATS.md section 8, "The
 * manifest"): what the folder was made from (the sweep's and the base
 * scene's canonical texts), its index's checksum, and every finished run's
 * files with their sizes and checksums (64-bit FNV-1a); the writer and the
 * reader. */
#include "frictris/io.h"

#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MANIFEST_HEADER "frictris sweep manifest 1"

uint64_t ft_checksum(uint64_t h, const void *data, size_t len)
{
    if (data == NULL)
        return h;
    const unsigned char *p = data;
    for (size_t i = 0; i < len; i++) {
        h ^= p[i];
        h *= UINT64_C(0x100000001b3);
    }
    return h;
}

struct ft_manifest {
    char *text;       /* the copy the names point into */
    char *sweep_text; /* the canonical texts, lines ended by LF */
    char *scene_text;
    char *map_text; /* "PATH SIZE SUM" lines of the maps the runs start from */
    ft_manifest_file index;
    ft_manifest_run *run;
    size_t n_runs;
    ft_manifest_run **by_name; /* the last entry of every name, sorted by name */
    size_t n_names;
};

void ft_manifest_free(ft_manifest *m)
{
    if (m == NULL)
        return;
    free(m->text);
    free(m->sweep_text);
    free(m->scene_text);
    free(m->map_text);
    free(m->run);
    free(m->by_name);
    free(m);
}

const char *ft_manifest_sweep(const ft_manifest *m) { return m == NULL ? NULL : m->sweep_text; }
const char *ft_manifest_scene(const ft_manifest *m) { return m == NULL ? NULL : m->scene_text; }
const char *ft_manifest_maps(const ft_manifest *m) { return m == NULL ? NULL : m->map_text; }
ft_manifest_file ft_manifest_index(const ft_manifest *m)
{
    return m == NULL ? (ft_manifest_file){0, 0} : m->index;
}
size_t ft_manifest_runs(const ft_manifest *m) { return m == NULL ? 0 : m->n_names; }

static int cmp_run(const void *a, const void *b)
{
    const ft_manifest_run *x = *(ft_manifest_run *const *)a, *y = *(ft_manifest_run *const *)b;
    int c = strcmp(x->name, y->name);
    return c != 0 ? c : x->line < y->line ? -1 : x->line > y->line;
}

const ft_manifest_run *ft_manifest_run_at(const ft_manifest *m, size_t k)
{
    if (m == NULL)
        return NULL;
    return k < m->n_names ? m->by_name[k] : NULL;
}

const ft_manifest_run *ft_manifest_find(const ft_manifest *m, const char *name)
{
    if (name == NULL || m == NULL)
        return NULL;
    size_t lo = 0, hi = m->n_names;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        int c = strcmp(m->by_name[mid]->name, name);
        if (c == 0)
            return m->by_name[mid];
        if (c < 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return NULL;
}

/* The next space-separated word of line from *p (NUL-terminated in
 * place), its column in *col; NULL at the end. */
static char *word(char *line, char **p, size_t *col)
{
    while (**p == ' ')
        (*p)++;
    if (**p == '\0')
        return NULL;
    char *w = *p;
    *col = (size_t)(w - line) + 1;
    while (**p != ' ' && **p != '\0')
        (*p)++;
    if (**p == ' ')
        *(*p)++ = '\0';
    return w;
}

/* A size: an integer of FORMATS.md section 0 (leading zeros allowed). */
static bool parse_size(const char *w, uint64_t *out)
{
    size_t stop = 0;
    return ft_number_uint(w, strlen(w), out, &stop) == FT_NUMBER_OK;
}

static bool parse_sum(const char *w, uint64_t *out)
{
    uint64_t n = 0;
    if (strlen(w) != 16)
        return false;
    for (size_t i = 0; i < 16; i++) {
        char c = w[i];
        int d = c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
        if (d < 0)
            return false;
        n = n << 4 | (uint64_t)d;
    }
    *out = n;
    return true;
}

static bool valid_name(const char *w)
{
    size_t len = strlen(w);
    if (len == 0 || len > FT_SWEEP_NAME_MAX)
        return false;
    char copy[FT_SWEEP_NAME_MAX + 1];
    memcpy(copy, w, len + 1);
    ft_sweep_name_sanitize(copy);
    return strcmp(copy, w) == 0 && strcmp(w, ".") != 0 && strcmp(w, "..") != 0;
}

/* "WHAT SIZE SUM" at *p: a file's size and checksum. */
static ft_error parse_file(char *line, char **p, const char *what, ft_manifest_file *f,
                           const char *file, size_t number, ft_diag *diag)
{
    size_t col = (size_t)(*p - line) + 1;
    char *w = word(line, p, &col);
    if (w == NULL || strcmp(w, what) != 0) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, number, col, "expected '%s'", what);
        return FT_ERR_SYNTAX;
    }
    w = word(line, p, &col);
    if (w == NULL || !parse_size(w, &f->size)) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, number, col, "%s: expected its size in bytes", what);
        return FT_ERR_SYNTAX;
    }
    w = word(line, p, &col);
    if (w == NULL || !parse_sum(w, &f->sum)) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, number, col,
                    "%s: expected its checksum, 16 lowercase hexadecimal digits", what);
        return FT_ERR_SYNTAX;
    }
    return FT_OK;
}

/* Appends line (its LF added) to the text *t of *len bytes. */
static ft_error append_text(char **t, size_t *len, const char *line, size_t n)
{
    char *bigger = realloc(*t, *len + n + 2);
    if (bigger == NULL)
        return FT_ERR_NOMEM;
    memcpy(bigger + *len, line, n);
    *len += n;
    bigger[(*len)++] = '\n';
    bigger[*len] = '\0';
    *t = bigger;
    return FT_OK;
}

/* Fields separated by exactly one space, none at the end of the line. */
static ft_error check_spacing(const char *line, size_t len, const char *file, size_t number,
                              ft_diag *diag)
{
    for (size_t i = 0; i < len; i++)
        if (line[i] == ' ' && (i + 1 == len || line[i + 1] == ' ')) {
            ft_diag_set(diag, FT_ERR_SYNTAX, file, number, i + 1 == len ? i + 1 : i + 2,
                        "%s: the fields are separated by one space",
                        i + 1 == len ? "a space at the end" : "two spaces");
            return FT_ERR_SYNTAX;
        }
    return FT_OK;
}

/* "map PATH SIZE SUM": a map the runs start from (PATH quoted when it
 * holds a space or needs quotes), kept as "PATH SIZE SUM" in the form the
 * writer gives (canon, canon_size bytes): its values, not their spelling
 * (a size with leading zeros, a path quoted that needs no quotes), are
 * what a folder's maps are compared by. */
static ft_error parse_map_line(char *line, size_t len, const char *file, size_t number, char *canon,
                               size_t canon_size, ft_diag *diag)
{
    size_t end = ft_text_word_end(line, len, 4);
    char path[FT_PATH_MAX];
    size_t stop = 0;
    const char *why = "expected a map's path";
    bool ok = end > 4 && (line[4] != '"' ||
                          ft_text_unquote(line + 4, end - 4, path, sizeof path, &stop, &why) >= 0);
    if (ok && line[4] != '"' && end - 4 >= sizeof path) {
        why = "path longer than 4095 bytes";
        ok = false;
    } else if (ok && line[4] != '"') {
        memcpy(path, line + 4, end - 4);
        path[end - 4] = '\0';
    }
    if (!ok) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, number, 5 + stop, "map: %s", why);
        return FT_ERR_SYNTAX;
    }
    ft_error err = check_spacing(line + end, len - end, file, number, diag);
    if (err != FT_OK) {
        diag->column += end;
        return err;
    }
    char *p = line + end;
    ft_manifest_file f;
    if (*p != ' ') {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, number, end + 1, "map: expected its size in bytes");
        return FT_ERR_SYNTAX;
    }
    p = line + end + 1;
    size_t col = (size_t)(p - line) + 1;
    char *w = word(line, &p, &col);
    if (w == NULL || !parse_size(w, &f.size)) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, number, col, "map: expected its size in bytes");
        return FT_ERR_SYNTAX;
    }
    w = word(line, &p, &col);
    if (w == NULL || !parse_sum(w, &f.sum) || *p != '\0') {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, number, w == NULL ? (size_t)(p - line) + 1 : col,
                    "map: expected its checksum, 16 lowercase hexadecimal digits, and nothing "
                    "after it");
        return FT_ERR_SYNTAX;
    }
    char quoted[4 * FT_PATH_MAX + 8];
    if (ft_text_needs_quotes(path) || strchr(path, ' ') != NULL)
        ft_text_quote(path, quoted, sizeof quoted);
    else
        snprintf(quoted, sizeof quoted, "%s", path);
    snprintf(canon, canon_size, "%s %llu %016llx", quoted, (unsigned long long)f.size,
             (unsigned long long)f.sum);
    return FT_OK;
}

typedef struct reader {
    ft_manifest *m;
    size_t sweep_len, scene_len, map_len, cap;
    int part;       /* 0 header, 1 sweep, 2 scene (and maps), 3 index read, runs */
    bool maps_seen; /* a map line: no scene line after it */
    const char *file;
} reader;

static ft_error read_line(reader *r, char *line, size_t len, size_t number, ft_diag *diag)
{
    ft_manifest *m = r->m;
    if (r->part == 0) {
        if (strncmp(line, "frictris sweep manifest ", 24) != 0) {
            ft_diag_set(diag, FT_ERR_SYNTAX, r->file, number, 1,
                        "not a sweep manifest (its first line must be '" MANIFEST_HEADER "')");
            return FT_ERR_SYNTAX;
        }
        if (strcmp(line, MANIFEST_HEADER) != 0) {
            ft_diag_set(diag, FT_ERR_SYNTAX, r->file, number, 25,
                        "manifest version %.20s: this frictris reads version 1", line + 24);
            return FT_ERR_SYNTAX;
        }
        r->part = 1;
        return FT_OK;
    }
    ft_error err = FT_OK;
    if (strncmp(line, "sweep ", 6) == 0 && r->part == 1) {
        err = append_text(&m->sweep_text, &r->sweep_len, line + 6, len - 6);
    } else if (strncmp(line, "scene ", 6) == 0 && r->part <= 2 && !r->maps_seen) {
        r->part = 2;
        err = append_text(&m->scene_text, &r->scene_len, line + 6, len - 6);
    } else if (strncmp(line, "map ", 4) == 0 && r->part <= 2) {
        r->part = 2;
        r->maps_seen = true;
        char canon[4 * FT_PATH_MAX + 64];
        err = parse_map_line(line, len, r->file, number, canon, sizeof canon, diag);
        if (err == FT_OK)
            err = append_text(&m->map_text, &r->map_len, canon, strlen(canon));
    } else if (strncmp(line, "index ", 6) == 0 && r->part <= 2) {
        r->part = 3;
        char *p = line;
        err = check_spacing(line, len, r->file, number, diag);
        if (err == FT_OK)
            err = parse_file(line, &p, "index", &m->index, r->file, number, diag);
        if (err == FT_OK && *p != '\0') {
            ft_diag_set(diag, FT_ERR_SYNTAX, r->file, number, (size_t)(p - line) + 1,
                        "text after the index's checksum");
            err = FT_ERR_SYNTAX;
        }
    } else if (strncmp(line, "run ", 4) == 0 && r->part == 3) {
        if (m->n_runs == r->cap) {
            size_t cap = r->cap ? 2 * r->cap : 64;
            ft_manifest_run *bigger = realloc(m->run, cap * sizeof *bigger);
            if (bigger == NULL)
                return FT_ERR_NOMEM;
            m->run = bigger;
            r->cap = cap;
        }
        ft_manifest_run *run = &m->run[m->n_runs];
        memset(run, 0, sizeof *run);
        run->line = number;
        char *p = line + 4;
        size_t col = 5;
        err = check_spacing(line, len, r->file, number, diag);
        if (err != FT_OK)
            return err;
        char *name = word(line, &p, &col);
        if (name == NULL || !valid_name(name)) {
            ft_diag_set(diag, FT_ERR_SYNTAX, r->file, number, col,
                        "expected a run's name (letters, digits, . + - = _; at most %d bytes)",
                        FT_SWEEP_NAME_MAX);
            return FT_ERR_SYNTAX;
        }
        run->name = name;
        err = parse_file(line, &p, "trace", &run->trace, r->file, number, diag);
        if (err == FT_OK && *p != '\0') {
            run->has_map = 1;
            err = parse_file(line, &p, "map", &run->map, r->file, number, diag);
        }
        if (err == FT_OK && *p != '\0') {
            ft_diag_set(diag, FT_ERR_SYNTAX, r->file, number, (size_t)(p - line) + 1,
                        "text after the run's files");
            err = FT_ERR_SYNTAX;
        }
        if (err == FT_OK)
            m->n_runs++;
    } else {
        ft_diag_set(diag, FT_ERR_SYNTAX, r->file, number, 1,
                    r->part < 3 ? "expected a 'sweep', 'scene', 'map' or 'index' line"
                                : "expected a 'run' line");
        err = FT_ERR_SYNTAX;
    }
    return err;
}

/* The names' table: the last entry of every name, sorted. */
static ft_error sort_names(ft_manifest *m)
{
    m->by_name = malloc((m->n_runs ? m->n_runs : 1) * sizeof *m->by_name);
    if (m->by_name == NULL)
        return FT_ERR_NOMEM;
    for (size_t i = 0; i < m->n_runs; i++)
        m->by_name[i] = &m->run[i];
    qsort(m->by_name, m->n_runs, sizeof *m->by_name, cmp_run);
    size_t n = 0;
    for (size_t i = 0; i < m->n_runs; i++) {
        if (i + 1 < m->n_runs && strcmp(m->by_name[i]->name, m->by_name[i + 1]->name) == 0)
            continue; /* a later entry of the name replaces it */
        m->by_name[n++] = m->by_name[i];
    }
    m->n_names = n;
    return FT_OK;
}

ft_error ft_manifest_parse(const char *text, size_t len, const char *file, ft_manifest **out,
                           ft_diag *diag)
{
    if (out != NULL)
        *out = NULL;
    if (text == NULL || out == NULL)
        return FT_ERR_ARG;
    *out = NULL;
    ft_diag_clear(diag);
    ft_manifest *m = calloc(1, sizeof *m);
    ft_error err = m != NULL ? FT_OK : FT_ERR_NOMEM;
    if (err == FT_OK && (m->text = malloc(len + 1)) == NULL)
        err = FT_ERR_NOMEM;
    reader r = {m, 0, 0, 0, 0, 0, false, file ? file : ""};
    if (err == FT_OK) {
        memcpy(m->text, text, len);
        m->text[len] = '\0';
        /* a last line without its LF is an entry whose writing was cut
         * short (the writer appends whole lines): it does not count */
        size_t end = len;
        while (end > 0 && m->text[end - 1] != '\n')
            end--;
        size_t pos = 0, number = 0;
        ft_text_line ln;
        while (err == FT_OK && ft_text_next_line(m->text, end, &pos, &number, &ln)) {
            err = ft_text_check_line(ln.start, ln.len, r.file, ln.number, FT_SCENE_MAX_LINE, diag);
            char *line = (char *)ln.start;
            line[ln.len] = '\0'; /* its LF */
            if (err == FT_OK)
                err = read_line(&r, line, ln.len, ln.number, diag);
        }
        if (err == FT_OK && r.part < 3) {
            ft_diag_set(diag, FT_ERR_SYNTAX, r.file, 0, 0,
                        r.part == 0 ? "an empty manifest" : "the manifest has no 'index' line");
            err = FT_ERR_SYNTAX;
        }
    }
    if (err == FT_OK) {
        /* an empty text: no line of its kind */
        if (m->sweep_text == NULL && (m->sweep_text = calloc(1, 1)) == NULL)
            err = FT_ERR_NOMEM;
        if (m->scene_text == NULL && (m->scene_text = calloc(1, 1)) == NULL)
            err = FT_ERR_NOMEM;
        if (m->map_text == NULL && (m->map_text = calloc(1, 1)) == NULL)
            err = FT_ERR_NOMEM;
    }
    if (err == FT_OK)
        err = sort_names(m);
    if (err == FT_ERR_NOMEM)
        ft_diag_set(diag, FT_ERR_NOMEM, file, 0, 0, "out of memory");
    if (err != FT_OK) {
        ft_manifest_free(m);
        return err;
    }
    *out = m;
    return FT_OK;
}

/* Each line of text (LF-ended lines) as "PREFIX LINE". */
static void write_lines(const char *prefix, const char *text, FILE *out)
{
    for (const char *p = text; *p;) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        fprintf(out, "%s %.*s\n", prefix, (int)n, p);
        p += n + (nl != NULL);
    }
}

ft_error ft_manifest_write_head(const char *sweep_text, const char *scene_text,
                                const char *map_text, ft_manifest_file index, FILE *out)
{
    if (sweep_text == NULL || scene_text == NULL || out == NULL)
        return FT_ERR_ARG;
    fputs(MANIFEST_HEADER "\n", out);
    write_lines("sweep", sweep_text, out);
    write_lines("scene", scene_text, out);
    write_lines("map", map_text ? map_text : "", out);
    fprintf(out, "index %llu %016llx\n", (unsigned long long)index.size,
            (unsigned long long)index.sum);
    return ferror(out) ? FT_ERR_IO : FT_OK;
}

ft_error ft_manifest_write_run(const ft_manifest_run *run, FILE *out)
{
    if (run == NULL || out == NULL)
        return FT_ERR_ARG;
    fprintf(out, "run %s trace %llu %016llx", run->name, (unsigned long long)run->trace.size,
            (unsigned long long)run->trace.sum);
    if (run->has_map)
        fprintf(out, " map %llu %016llx", (unsigned long long)run->map.size,
                (unsigned long long)run->map.sum);
    fputc('\n', out);
    return ferror(out) ? FT_ERR_IO : FT_OK;
}
