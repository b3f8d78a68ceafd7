/* checkpoint.c - the checkpoint format (spec/FORMATS.md section 11): a
 * run's state after a tap, as text, covered by one checksum.
 *
 * Text, not a binary dump, so that a checkpoint is read by the rules of
 * every other format (section 0) and by another implementation: the
 * configuration is a map (section 2), the scene a scene file (section 1),
 * the stream's 624 words hexadecimal.  The checksum line comes last, so a
 * file cut short anywhere lacks it; the reader checks it before it trusts
 * any other field. */
#include "frictris/version.h"
#include "io_internal.h"

#include <inttypes.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

#define WORDS_PER_LINE 8

void ft_checkpoint_init(ft_checkpoint *c)
{
    if (c == NULL)
        return;
    memset(c, 0, sizeof *c);
    ft_scene_init(&c->scene);
}

void ft_checkpoint_clear(ft_checkpoint *c)
{
    if (c == NULL)
        return;
    free(c->scene_text);
    ft_scene_clear(&c->scene);
    ft_config_free(c->cfg);
    ft_checkpoint_init(c);
}

void ft_checkpoint_of_sim(ft_checkpoint *c, ft_sim *sim)
{
    if (c == NULL || sim == NULL)
        return;
    snprintf(c->program, sizeof c->program, "%s", FT_VERSION);
    snprintf(c->spec, sizeof c->spec, "%s", FT_SPEC_VERSION);
    c->last = *ft_sim_observe(sim);
    c->record = ft_sim_params(sim)->record;
    ft_rng_get_state(ft_sim_rng(sim), &c->rng);
}

/* ------------------------------------------------------------- writer */

/* Bytes to the file, hashed on the way for the checksum line. */
typedef struct hashed_out {
    FILE *f;
    uint64_t sum;
    bool bad;
} hashed_out;

static int hashed_sink(void *ctx, const char *bytes, size_t n)
{
    hashed_out *h = ctx;
    h->sum = ft_checksum(h->sum, bytes, n);
    h->bad |= fwrite(bytes, 1, n, h->f) != n;
    return h->bad;
}

static void put(hashed_out *h, const char *fmt, ...) FT_PRINTF(2, 3);
static void put(hashed_out *h, const char *fmt, ...)
{
    char line[256];
    va_list ap;
    va_start(ap, fmt);
    int n = ft_vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    (void)hashed_sink(h, line, (size_t)n);
}

/* The lines of the scene's text: the count the reader needs. */
static size_t line_count(const char *text)
{
    size_t n = 0;
    for (const char *p = text; *p; p++)
        n += *p == '\n';
    return n;
}

ft_error ft_checkpoint_write(const ft_checkpoint *c, FILE *out)
{
    if (c == NULL || out == NULL || c->scene_text == NULL || c->cfg == NULL)
        return FT_ERR_ARG;
    hashed_out h = {out, FT_CHECKSUM_INIT, false};
    const ft_obs *o = &c->last;
    put(&h, "frictris checkpoint %d\nprogram %s\nspec %s\n", FT_CHECKPOINT_FORMAT, c->program,
        c->spec);
    put(&h, "tap %" PRIu64 "\n", o->t);
    /* the observation as the trace spells it: "%.17g" reads back exactly */
    put(&h, "last %.17g %.17g %.17g %.17g %zu", o->rho, o->mu, o->R, o->phi, o->N);
    if (c->record & FT_REC_MU_PILE) /* only then: every other checkpoint as before */
        put(&h, " %.17g", o->mu_pile);
    put(&h, "\n");
    put(&h, "rng %" PRIu32 " %" PRIu64 "\n", c->rng.index, c->rng.count);
    for (size_t k = 0; k < FT_RNG_WORDS; k += WORDS_PER_LINE) {
        char line[WORDS_PER_LINE * 9 + 1];
        for (size_t j = 0; j < WORDS_PER_LINE; j++)
            snprintf(line + 9 * j, 10, "%08" PRIx32 "%c", c->rng.words[k + j],
                     j + 1 < WORDS_PER_LINE ? ' ' : '\n');
        (void)hashed_sink(&h, line, sizeof line - 1);
    }
    put(&h, "trace %" PRIu64 " %016" PRIx64 "\n", c->trace_bytes, c->trace_sum);
    put(&h, "every %" PRIu64 " %" PRIu64 "\n", c->every, c->seconds);
    const char *scene = c->scene_text;
    put(&h, "scene %zu\n", line_count(scene));
    (void)hashed_sink(&h, scene, strlen(scene));
    put(&h, "map\n");
    ft_error err = ft_io_map_emit(c->cfg, hashed_sink, &h);
    if (err == FT_ERR_NOMEM)
        return err;
    char sum[40];
    int n = snprintf(sum, sizeof sum, "sum %016" PRIx64 "\n", h.sum);
    h.bad |= fwrite(sum, 1, (size_t)n, out) != (size_t)n;
    return h.bad || err != FT_OK ? FT_ERR_IO : FT_OK;
}

/* ------------------------------------------------------------- reader */

typedef struct reader {
    const char *text;
    size_t len, pos, number;
    const char *file;
    ft_diag *diag;
    ft_text_line ln;
    size_t obs_column[FT_OBS_COUNT]; /* where last's fields stand, in ft_obs_name's order */
    size_t last_fields;              /* its fields: 6 with mu_pile */
    size_t count_column;             /* where the rng line's count stands */
    size_t map_line;                 /* the map's first line */
} reader;

static ft_error fail(reader *r, ft_error code, size_t column, const char *what)
{
    ft_diag_set(r->diag, code, r->file, r->ln.number, column, "%s", what);
    return code;
}

/* The next line, which must start with "key " (or be "key" when bare). */
static ft_error expect(reader *r, const char *key, bool bare, const char **rest, size_t *rest_len)
{
    size_t klen = strlen(key);
    if (!ft_text_next_line(r->text, r->len, &r->pos, &r->number, &r->ln)) {
        r->ln.number = r->number + 1;
        char what[96];
        snprintf(what, sizeof what, "expected the line '%s%s', found the end of the file", key,
                 bare ? "" : " ...");
        return fail(r, FT_ERR_SYNTAX, 1, what);
    }
    ft_error err = ft_text_check_line(r->ln.start, r->ln.len, r->file, r->ln.number,
                                      FT_SCENE_MAX_LINE, r->diag);
    if (err != FT_OK)
        return err;
    bool ok = bare ? r->ln.len == klen && memcmp(r->ln.start, key, klen) == 0
                   : r->ln.len > klen + 1 && memcmp(r->ln.start, key, klen) == 0 &&
                         r->ln.start[klen] == ' ';
    if (!ok) {
        char what[160];
        snprintf(what, sizeof what, "expected the line '%s%s', found '%.*s%s'", key,
                 bare ? "" : " ...", (int)(r->ln.len > 40 ? 40 : r->ln.len), r->ln.start,
                 r->ln.len > 40 ? "..." : "");
        return fail(r, FT_ERR_SYNTAX, 1, what);
    }
    if (rest != NULL) {
        *rest = r->ln.start + klen + 1;
        *rest_len = r->ln.len - klen - 1;
    }
    return FT_OK;
}

/* The fields of a line's rest, separated by exactly one space. */
static size_t split(const char *s, size_t len, const char **field, size_t *flen, size_t max)
{
    size_t n = 0, start = 0;
    for (size_t i = 0; i <= len && n < max + 1; i++)
        if (i == len || s[i] == ' ') {
            if (n < max) {
                field[n] = s + start;
                flen[n] = i - start;
            }
            n++;
            start = i + 1;
        }
    return n;
}

/* Field k of the current line (which starts at column col) as an
 * unsigned integer in [0, hi]. */
static ft_error uint_field(reader *r, const char *f, size_t flen, uint64_t hi, const char *name,
                           uint64_t *out)
{
    size_t stop = 0;
    uint64_t v = 0;
    size_t col = (size_t)(f - r->ln.start) + 1;
    ft_number_verdict nv = ft_number_uint(f, flen, &v, &stop);
    char what[160];
    if (nv != FT_NUMBER_OK || v > hi) {
        snprintf(what, sizeof what,
                 "%s: expected a decimal integer in [0, %" PRIu64 "], found '%.*s'", name, hi,
                 (int)(flen > 40 ? 40 : flen), f);
        return fail(r,
                    nv == FT_NUMBER_OK || nv == FT_NUMBER_OVERFLOW ? FT_ERR_RANGE : FT_ERR_SYNTAX,
                    col + (nv == FT_NUMBER_OK || nv == FT_NUMBER_OVERFLOW ? 0 : stop), what);
    }
    *out = v;
    return FT_OK;
}

static ft_error real_field(reader *r, const char *f, size_t flen, const char *name, double *out)
{
    size_t stop = 0;
    ft_number_verdict nv = ft_number_real(f, flen, out, &stop);
    if (nv == FT_NUMBER_OK)
        return FT_OK;
    char what[160];
    snprintf(what, sizeof what, "%s: expected a real, found '%.*s' (%s)", name,
             (int)(flen > 40 ? 40 : flen), f, ft_number_verdict_text(nv));
    return fail(r, FT_ERR_SYNTAX, (size_t)(f - r->ln.start) + 1 + stop, what);
}

/* A hexadecimal field of exactly digits lower-case digits. */
static ft_error hex_field(reader *r, const char *f, size_t flen, size_t digits, const char *name,
                          uint64_t *out)
{
    uint64_t v = 0;
    for (size_t i = 0; i < flen; i++) {
        char ch = f[i];
        int d = ch >= '0' && ch <= '9' ? ch - '0' : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10 : -1;
        if (d < 0 || i >= digits) {
            char what[128];
            snprintf(what, sizeof what, "%s: expected %zu lower-case hexadecimal digits", name,
                     digits);
            return fail(r, FT_ERR_SYNTAX, (size_t)(f - r->ln.start) + 1 + i, what);
        }
        v = v << 4 | (uint64_t)d;
    }
    if (flen != digits) {
        char what[128];
        snprintf(what, sizeof what, "%s: expected %zu lower-case hexadecimal digits, found %zu",
                 name, digits, flen);
        return fail(r, FT_ERR_SYNTAX, (size_t)(f - r->ln.start) + 1 + flen, what);
    }
    *out = v;
    return FT_OK;
}

/* A line "key A B ..." of lo to n fields; *got learns how many. */
static ft_error fields_of(reader *r, const char *key, size_t lo, size_t n, const char **f,
                          size_t *flen, size_t *got_out)
{
    const char *rest = NULL;
    size_t rest_len = 0;
    ft_error err = expect(r, key, false, &rest, &rest_len);
    if (err != FT_OK)
        return err;
    size_t got = split(rest, rest_len, f, flen, n);
    for (size_t k = 0; k < got && k < n; k++)
        if (flen[k] == 0)
            return fail(r, FT_ERR_SYNTAX, (size_t)(f[k] - r->ln.start) + 1,
                        "fields are separated by exactly one space");
    if (got < lo || got > n) {
        char what[96];
        if (lo == n)
            snprintf(what, sizeof what, "'%s' takes %zu field%s, found %zu", key, n,
                     n > 1 ? "s" : "", got);
        else
            snprintf(what, sizeof what, "'%s' takes %zu or %zu fields, found %zu", key, lo, n, got);
        return fail(r, FT_ERR_SYNTAX, r->ln.len + 1, what);
    }
    *got_out = got;
    return FT_OK;
}

/* A line "key A B ..." of exactly n fields. */
static ft_error fields(reader *r, const char *key, size_t n, const char **f, size_t *flen)
{
    size_t got = 0;
    return fields_of(r, key, n, n, f, flen, &got);
}

/* The first line: the format and its version. */
static ft_error read_format(reader *r)
{
    const char *f[1];
    size_t flen[1];
    static const char magic[] = "frictris checkpoint";
    size_t save = r->pos, number = r->number;
    ft_error err = fields(r, magic, 1, f, flen);
    if (err != FT_OK) {
        ft_diag_set(r->diag, FT_ERR_SYNTAX, r->file, 1, 1,
                    "not a frictris checkpoint: the first line must be 'frictris checkpoint %d'",
                    FT_CHECKPOINT_FORMAT);
        return FT_ERR_SYNTAX;
    }
    uint64_t v = 0;
    if ((err = uint_field(r, f[0], flen[0], UINT32_MAX, "the format's version", &v)) != FT_OK)
        return err;
    if (v != FT_CHECKPOINT_FORMAT) {
        /* the program that wrote it, if its second line says */
        const char *p = NULL;
        size_t plen = 0;
        char who[64] = "another frictris";
        if (expect(r, "program", false, &p, &plen) == FT_OK)
            snprintf(who, sizeof who, "frictris %.*s", (int)(plen > 30 ? 30 : plen), p);
        r->pos = save;
        r->number = number;
        ft_diag_set(r->diag, FT_ERR_UNSUPPORTED, r->file, 1, 21,
                    "a checkpoint of format version %" PRIu64 " (written by %s); frictris %s "
                    "reads version %d only: resume it with the frictris that wrote it",
                    v, who, FT_VERSION, FT_CHECKPOINT_FORMAT);
        return FT_ERR_UNSUPPORTED;
    }
    return FT_OK;
}

/* The last line "sum X" and the checksum of every byte before it. */
static ft_error read_sum(reader *r)
{
    const char *t = r->text;
    size_t len = r->len;
    if (len == 0 || t[len - 1] != '\n') {
        ft_diag_set(r->diag, FT_ERR_SYNTAX, r->file, 0, 0,
                    "truncated: the file does not end with its checksum line ('sum' and 16 "
                    "hexadecimal digits)");
        return FT_ERR_SYNTAX;
    }
    size_t start = len - 1;
    while (start > 0 && t[start - 1] != '\n')
        start--;
    size_t lines = 0;
    for (size_t i = 0; i < start; i++)
        lines += t[i] == '\n';
    r->ln.start = t + start;
    r->ln.len = len - 1 - start;
    r->ln.number = lines + 1;
    uint64_t sum = 0;
    if (r->ln.len != 20 || memcmp(r->ln.start, "sum ", 4) != 0) {
        ft_diag_set(r->diag, FT_ERR_SYNTAX, r->file, r->ln.number, 1,
                    "truncated: the last line is not the checksum line ('sum' and 16 hexadecimal "
                    "digits)");
        return FT_ERR_SYNTAX;
    }
    ft_error err = hex_field(r, r->ln.start + 4, 16, 16, "sum", &sum);
    if (err != FT_OK)
        return err;
    uint64_t got = ft_checksum(FT_CHECKSUM_INIT, t, start);
    if (got != sum) {
        ft_diag_set(r->diag, FT_ERR_SYNTAX, r->file, r->ln.number, 5,
                    "corrupt: the checksum line says %016" PRIx64
                    ", the file's bytes give %016" PRIx64,
                    sum, got);
        return FT_ERR_SYNTAX;
    }
    r->len = start; /* the rest reads the bytes the checksum covers */
    return FT_OK;
}

/* "program V" and "spec V": a version of digits and dots. */
static ft_error read_version(reader *r, const char *key, char *out, size_t size)
{
    const char *f[1];
    size_t flen[1];
    ft_error err = fields(r, key, 1, f, flen);
    if (err != FT_OK)
        return err;
    for (size_t i = 0; i < flen[0]; i++)
        if (!((f[0][i] >= '0' && f[0][i] <= '9') || f[0][i] == '.') || flen[0] >= size)
            return fail(r, FT_ERR_SYNTAX, 1 + strlen(key) + 1 + i,
                        "a version is digits and dots (1.3.0)");
    memcpy(out, f[0], flen[0]);
    out[flen[0]] = '\0';
    return FT_OK;
}

/* tap, last, rng and its words, trace, every. */
static ft_error read_numbers(reader *r, ft_checkpoint *c)
{
    const char *f[WORDS_PER_LINE];
    size_t fl[WORDS_PER_LINE];
    uint64_t v[4];
    ft_error err = fields(r, "tap", 1, f, fl);
    if (err == FT_OK)
        err = uint_field(r, f[0], fl[0], FT_MAX_TAPS, "tap", &c->last.t);
    if (err == FT_OK)
        err = fields_of(r, "last", 5, 6, f, fl, &r->last_fields); /* mu_pile: 6 */
    /* in ft_obs_name's order: rho, mu, R, phi, N, mu_pile */
    double *reals[FT_OBS_COUNT] = {&c->last.rho, &c->last.mu, &c->last.R,
                                   &c->last.phi, NULL,        &c->last.mu_pile};
    for (size_t k = 0; k < r->last_fields && err == FT_OK; k++) {
        r->obs_column[k] = (size_t)(f[k] - r->ln.start) + 1;
        if (reals[k] != NULL)
            err = real_field(r, f[k], fl[k], ft_obs_name(k), reals[k]);
        else if ((err = uint_field(r, f[k], fl[k], FT_MAX_SITES, "N", &v[0])) == FT_OK)
            c->last.N = (size_t)v[0];
    }
    if (err == FT_OK)
        err = fields(r, "rng", 2, f, fl);
    /* the index's range, and how it agrees with the rest: the model's rules
     * (read_agreement) */
    if (err == FT_OK &&
        (err = uint_field(r, f[0], fl[0], UINT32_MAX, "the generator's index", &v[0])) == FT_OK)
        c->rng.index = (uint32_t)v[0];
    if (err == FT_OK) {
        r->count_column = (size_t)(f[1] - r->ln.start) + 1;
        err = uint_field(r, f[1], fl[1], UINT64_MAX, "the raw outputs drawn", &c->rng.count);
    }
    for (size_t k = 0; k < FT_RNG_WORDS && err == FT_OK; k += WORDS_PER_LINE) {
        if (!ft_text_next_line(r->text, r->len, &r->pos, &r->number, &r->ln)) {
            r->ln.number = r->number + 1;
            return fail(r, FT_ERR_SYNTAX, 1, "expected 624 words of the generator, 8 a line");
        }
        if (split(r->ln.start, r->ln.len, f, fl, WORDS_PER_LINE) != WORDS_PER_LINE)
            return fail(r, FT_ERR_SYNTAX, 1,
                        "expected 8 words of the generator (8 hexadecimal digits each) a line");
        for (size_t j = 0; j < WORDS_PER_LINE && err == FT_OK; j++) {
            err = hex_field(r, f[j], fl[j], 8, "a word of the generator", &v[0]);
            c->rng.words[k + j] = (uint32_t)v[0];
        }
    }
    if (err == FT_OK)
        err = fields(r, "trace", 2, f, fl);
    if (err == FT_OK)
        err = uint_field(r, f[0], fl[0], UINT64_MAX, "the trace's bytes", &c->trace_bytes);
    if (err == FT_OK)
        err = hex_field(r, f[1], fl[1], 16, "the trace's checksum", &c->trace_sum);
    if (err == FT_OK)
        err = fields(r, "every", 2, f, fl);
    if (err == FT_OK)
        err = uint_field(r, f[0], fl[0], FT_MAX_TAPS, "the interval in taps", &c->every);
    if (err == FT_OK)
        err = uint_field(r, f[1], fl[1], UINT32_MAX, "the interval in seconds", &c->seconds);
    return err;
}

/* An embedded text's diagnostic, its line counted in the checkpoint. */
static void shift_lines(ft_diag *diag, size_t before)
{
    if (diag != NULL && diag->line > 0)
        diag->line += before;
}

/* "scene N", N lines of a scene file, "map", a map. */
static ft_error read_texts(reader *r, ft_checkpoint *c)
{
    const char *f[1];
    size_t fl[1];
    uint64_t lines = 0;
    ft_error err = fields(r, "scene", 1, f, fl);
    if (err == FT_OK)
        err = uint_field(r, f[0], fl[0], FT_SCENE_MAX_BYTES, "the scene's lines", &lines);
    if (err != FT_OK)
        return err;
    size_t start = r->pos, first = r->number;
    for (uint64_t k = 0; k < lines; k++)
        if (!ft_text_next_line(r->text, r->len, &r->pos, &r->number, &r->ln)) {
            r->ln.number = r->number + 1;
            return fail(r, FT_ERR_SYNTAX, 1, "the scene ends before its lines do");
        }
    size_t n = r->pos - start;
    /* the scene read behind `first` empty lines (which a scene file skips),
     * so that every line its reader names, "first set on line N" too, is
     * the checkpoint's */
    char *padded = malloc(first + n + 1);
    c->scene_text = malloc(n + 1);
    if (c->scene_text == NULL || padded == NULL) {
        free(padded);
        return FT_ERR_NOMEM;
    }
    memcpy(c->scene_text, r->text + start, n);
    c->scene_text[n] = '\0';
    memset(padded, '\n', first);
    memcpy(padded + first, c->scene_text, n + 1);
    err = ft_scene_parse(&c->scene, padded, first + n, r->file, NULL, NULL, r->diag);
    free(padded);
    if (err != FT_OK)
        return err;
    if ((err = expect(r, "map", true, NULL, NULL)) != FT_OK)
        return err;
    r->map_line = r->number + 1;
    err = ft_map_parse(r->text + r->pos, r->len - r->pos, r->file, &c->cfg, r->diag);
    shift_lines(r->diag, r->number);
    return err;
}

/* Where the field the model's rules refuse stands (line, column). */
static void place_of(const reader *r, ft_saved_part part, size_t *line, size_t *column)
{
    *line = 0;
    *column = 0;
    if (part == FT_SAVED_TAP) {
        *line = 4;
        *column = 5;
    } else if (part >= FT_SAVED_RHO && part <= FT_SAVED_MU_PILE) {
        *line = 5;
        *column = r->obs_column[part - FT_SAVED_RHO];
    } else if (part == FT_SAVED_INDEX || part == FT_SAVED_COUNT) {
        *line = 6;
        *column = part == FT_SAVED_INDEX ? 5 : r->count_column;
    } else if (part == FT_SAVED_WORDS) {
        *line = 7;
        *column = 1;
    } else if (part == FT_SAVED_BOX || part == FT_SAVED_CONFIG) {
        *line = r->map_line + (part == FT_SAVED_BOX);
        *column = 1;
    }
}

/* The fields that must agree with each other: the last observation's
 * fields with the scene's record, then every rule of FORMATS.md section
 * 11's "Validity" that the state alone decides (ft_sim_check_saved, the
 * one statement of them), reported at the field it names. */
static ft_error read_agreement(reader *r, ft_checkpoint *c)
{
    const ft_params *p = &c->scene.params;
    /* FORMATS.md section 11: mu_pile in last exactly when it is recorded */
    bool pile = (p->record & FT_REC_MU_PILE) != 0;
    if (pile != (r->last_fields == 6)) {
        ft_diag_set(r->diag, FT_ERR_SYNTAX, r->file, 5, 1,
                    "the last observation has %zu fields, the scene %s mu_pile: it takes %d",
                    r->last_fields, pile ? "records" : "does not record", pile ? 6 : 5);
        return FT_ERR_SYNTAX;
    }
    c->record = p->record;
    ft_saved_part part = FT_SAVED_NONE;
    ft_diag why;
    ft_error err = ft_sim_check_saved(p, c->cfg, &c->rng, &c->last, &part, &why);
    if (err != FT_OK) {
        size_t line = 0, column = 0;
        place_of(r, part, &line, &column);
        ft_diag_set(r->diag, err, r->file, line, column, "%s", why.text);
    }
    return err;
}

ft_error ft_checkpoint_parse(const char *text, size_t len, const char *file, ft_checkpoint *c,
                             ft_diag *diag)
{
    if (text == NULL || c == NULL)
        return FT_ERR_ARG;
    ft_diag_clear(diag);
    reader r = {text, len, 0, 0, file ? file : "", diag, {NULL, 0, 0}, {0}, 0, 0, 0};
    ft_error err = read_format(&r);
    if (err == FT_OK)
        err = read_sum(&r);
    if (err == FT_OK)
        err = read_version(&r, "program", c->program, sizeof c->program);
    if (err == FT_OK)
        err = read_version(&r, "spec", c->spec, sizeof c->spec);
    if (err == FT_OK)
        err = read_numbers(&r, c);
    if (err == FT_OK)
        err = read_texts(&r, c);
    if (err == FT_OK)
        err = read_agreement(&r, c);
    return err;
}
