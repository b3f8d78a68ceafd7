/* conform.c - the random scenes of `frictris conform`, their shrinking,
 * and the rule areas of its report (FORMATS.md section 10).
 *
 * The scenes come from the model's own MT19937 (R6), one stream per scene
 * seeded from (seed, index), so that scene 17 of `--seed 5` is the same
 * whether 20 or 2000 scenes are asked: a user reproduces one divergence
 * without the others.  The distribution favours small boxes and few taps
 * (a divergence shows early, and the other implementation may be slow) and
 * the edges where readings differ: ties of w_c with the loads, q and p_up
 * at 0 and 1, L = 2, H = 1, caps, maps that start unrelaxed. */
#include "frictris/conformance.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The seed of scene index's stream: FNV-1a of (seed, index), never 0. */
static uint32_t scene_seed(uint32_t seed, uint64_t index)
{
    unsigned char bytes[12];
    for (int i = 0; i < 4; i++)
        bytes[i] = (unsigned char)(seed >> (8 * i));
    for (int i = 0; i < 8; i++)
        bytes[4 + i] = (unsigned char)(index >> (8 * i));
    uint64_t h = ft_checksum(0, bytes, sizeof bytes);
    uint32_t s = (uint32_t)(h ^ (h >> 32));
    return s != 0 ? s : 1;
}

/* One of n values, uniformly. */
static uint32_t pick(ft_rng *r, uint32_t n) { return ft_rng_index(r, n); }
/* 1 with probability percent / 100. */
static int chance(ft_rng *r, uint32_t percent) { return ft_rng_index(r, 100) < percent; }

/* The box: a third tiny (the edges L = 2, H = 1), a third small, a third up
 * to 60 x 60; schedule = move at most 400 sites (it recomputes the loads
 * after every step, in the other implementation too). */
static void random_box(ft_rng *r, ft_conform_scene *s)
{
    uint32_t cls = pick(r, 3), lmax = cls == 0 ? 4 : cls == 1 ? 16 : 60;
    s->width = (int32_t)(2 + pick(r, lmax - 1));
    s->height = (int32_t)(1 + pick(r, lmax));
    while (s->move && (int64_t)s->width * s->height > 400) {
        s->width = s->width > 2 ? s->width / 2 + 1 : 2;
        s->height = s->height > 1 ? s->height / 2 : 1;
    }
}

static double random_w_c(ft_rng *r)
{
    /* integers and halves tie with the loads of q = 0.5 and q = 0, 1 */
    static const double values[] = {0, 0.5, 1, 1.5, 2,  2.5,  3,        3.5,     4,
                                    5, 6,   8, 12,  24, 1e18, INFINITY, INFINITY};
    size_t n = sizeof values / sizeof values[0];
    if (chance(r, 15))
        return floor(ft_rng_uniform(r) * 800.0) / 64.0; /* in [0, 12.5), often not a tie */
    return values[pick(r, (uint32_t)n)];
}

/* q and p_up: the ends, the middle, and values in between. */
static double random_fraction(ft_rng *r)
{
    static const double values[] = {0, 1, 0.5, 0.5, 0.25, 0.7, 0.1, 0.9};
    if (chance(r, 20))
        return ft_rng_uniform(r);
    return values[pick(r, (uint32_t)(sizeof values / sizeof values[0]))];
}

/* An unrelaxed map of the box: a rain with another seed, then about 30%
 * of its grains removed (R3 still holds: removing grains keeps it), so
 * that grains hang and R11(d) has something to do. */
static ft_error random_map(ft_rng *r, ft_conform_scene *s)
{
    ft_config *rain = NULL, *map = NULL;
    ft_rng *rr = NULL;
    ft_error err = ft_config_new(s->width, s->height, &rain);
    if (err == FT_OK)
        err = ft_config_new(s->width, s->height, &map);
    if (err == FT_OK)
        err = ft_rng_new(1 + pick(r, 0xFFFFFFFEu), &rr);
    if (err == FT_OK)
        err = ft_deposit_rain(rain, FT_NO_CAP, rr, NULL, NULL);
    for (size_t i = 0; err == FT_OK && i < ft_config_grain_count(rain); i++) {
        ft_grain g = ft_config_grain(rain, i);
        if (!chance(r, 30))
            err = ft_config_place_unchecked(map, g.x, g.y, g.o);
    }
    char *text = NULL;
    size_t len = 0;
    FILE *f = err == FT_OK ? open_memstream(&text, &len) : NULL;
    if (err == FT_OK && f == NULL)
        err = FT_ERR_NOMEM;
    if (f != NULL) {
        ft_error werr = ft_map_write(map, f);
        if (fclose(f) != 0 && werr == FT_OK)
            werr = FT_ERR_NOMEM;
        err = werr;
    }
    if (err == FT_OK)
        s->map = text;
    else
        free(text);
    ft_rng_free(rr);
    ft_config_free(rain);
    ft_config_free(map);
    return err;
}

/* The record: every column mostly, else a random subset (none included). */
static unsigned random_record(ft_rng *r)
{
    if (!chance(r, 30))
        return FT_REC_ALL;
    return (unsigned)pick(r, FT_REC_ALL + 1);
}

ft_error ft_conform_scene_random(uint32_t seed, uint64_t index, ft_conform_scene *s)
{
    if (s == NULL)
        return FT_ERR_ARG;
    memset(s, 0, sizeof *s);
    ft_rng *r = NULL;
    ft_error err = ft_rng_new(scene_seed(seed, index), &r);
    if (err != FT_OK)
        return err;
    s->move = chance(r, 35);
    random_box(r, s);
    s->w_c = random_w_c(r);
    s->q = random_fraction(r);
    s->p_up = random_fraction(r);
    s->seed = 1 + pick(r, 0xFFFFFFFEu);
    s->taps = chance(r, 80) ? 1 + pick(r, 8) : pick(r, 25);
    uint32_t init = pick(r, 20);
    s->init = init < 12 ? FT_CONFORM_RAIN : init < 15 ? FT_CONFORM_GROUND : FT_CONFORM_MAP;
    s->max_grains = FT_NO_CAP;
    if (s->init == FT_CONFORM_RAIN && chance(r, 20))
        s->max_grains = pick(r, (uint32_t)(s->width * s->height) + 1);
    s->record = random_record(r);
    if (s->init == FT_CONFORM_MAP)
        err = random_map(r, s);
    ft_rng_free(r);
    if (err != FT_OK)
        ft_conform_scene_clear(s);
    return err;
}

ft_error ft_conform_scene_copy(ft_conform_scene *dst, const ft_conform_scene *src)
{
    if (dst == NULL || src == NULL)
        return FT_ERR_ARG;
    *dst = *src;
    dst->map = NULL;
    if (src->map != NULL && (dst->map = strdup(src->map)) == NULL)
        return FT_ERR_NOMEM;
    return FT_OK;
}

void ft_conform_scene_clear(ft_conform_scene *s)
{
    if (s == NULL)
        return;
    free(s->map);
    memset(s, 0, sizeof *s);
}

/* "%.17g", and "inf". */
static void real_text(double v, char *buf, size_t size)
{
    if (isinf(v))
        snprintf(buf, size, "inf");
    else
        ft_snprintf(buf, size, "%.17g", v);
}

/* "rho,mu,N", "none". */
static void record_text(unsigned record, char *buf, size_t size)
{
    size_t n = 0;
    buf[0] = '\0';
    for (size_t k = 0; k < FT_OBS_COUNT; k++)
        if (record & (1u << k))
            n += (size_t)snprintf(buf + n, n < size ? size - n : 0, "%s%s", n ? "," : "",
                                  ft_obs_name(k));
    if (n == 0)
        snprintf(buf, size, "none");
}

ft_error ft_conform_scene_write(const ft_conform_scene *s, const char *map_name,
                                const char *comment, FILE *out)
{
    if (s == NULL || map_name == NULL || out == NULL)
        return FT_ERR_ARG;
    char wc[40], q[40], pup[40], rec[64];
    real_text(s->w_c, wc, sizeof wc);
    real_text(s->q, q, sizeof q);
    real_text(s->p_up, pup, sizeof pup);
    record_text(s->record, rec, sizeof rec);
    if (comment != NULL)
        fprintf(out, "# %s\n", comment);
    if (s->init == FT_CONFORM_MAP)
        fprintf(out, "init = map:%s\n", map_name);
    else
        fprintf(out, "width = %d\nheight = %d\n%s", (int)s->width, (int)s->height,
                s->init == FT_CONFORM_GROUND ? "init = ground\n" : "");
    fprintf(out, "w_c = %s\nq = %s\np_up = %s\nseed = %u\ntaps = %llu\n", wc, q, pup,
            (unsigned)s->seed, (unsigned long long)s->taps);
    if (s->max_grains != FT_NO_CAP)
        fprintf(out, "max_grains = %llu\n", (unsigned long long)s->max_grains);
    if (s->move)
        fprintf(out, "schedule = move\n");
    if (s->record != FT_REC_ALL)
        fprintf(out, "record = %s\n", rec);
    return ferror(out) ? FT_ERR_IO : FT_OK;
}

void ft_conform_scene_describe(const ft_conform_scene *s, char *buf, size_t size)
{
    if (s == NULL || buf == NULL)
        return;
    char wc[32], q[32], pup[32], rec[32], cap[40] = "";
    real_text(s->w_c, wc, sizeof wc);
    real_text(s->q, q, sizeof q);
    real_text(s->p_up, pup, sizeof pup);
    record_text(s->record, rec, sizeof rec);
    if (s->max_grains != FT_NO_CAP)
        snprintf(cap, sizeof cap, " max_grains=%llu", (unsigned long long)s->max_grains);
    static const char *const inits[3] = {"rain", "ground", "map"};
    char line[320];
    snprintf(line, sizeof line,
             "L=%d H=%d w_c=%s q=%s p_up=%s seed=%u taps=%llu init=%s schedule=%s%s%s%s",
             (int)s->width, (int)s->height, wc, q, pup, (unsigned)s->seed,
             (unsigned long long)s->taps, inits[s->init], s->move ? "move" : "tap", cap,
             s->record != FT_REC_ALL ? " record=" : "", s->record != FT_REC_ALL ? rec : "");
    snprintf(buf, size, "%s", line);
}

/* The map text cropped to the box width x height (its bottom rows, their
 * left sites; R3 holds in any part of a configuration that holds it). */
static char *crop_map(const char *map, int32_t width, int32_t height)
{
    long old_h = 0;
    const char *p = strstr(map, "\nheight ");
    if (p == NULL || (old_h = strtol(p + 8, NULL, 10)) < height)
        return NULL;
    p = strchr(p + 1, '\n');
    size_t size = strlen(map) + 64;
    char *out = malloc(size);
    if (out == NULL || p == NULL) {
        free(out);
        return NULL;
    }
    int n = snprintf(out, size, "frictris-map 1\nwidth %d\nheight %d\n", (int)width, (int)height);
    size_t len = (size_t)n;
    p++;
    for (long j = 0; j < old_h && *p != '\0'; j++) {
        const char *eol = strchr(p, '\n');
        size_t row = eol != NULL ? (size_t)(eol - p) : strlen(p);
        if (j >= old_h - height) {
            size_t keep = row < (size_t)(2 * width - 1) ? row : (size_t)(2 * width - 1);
            while (keep > 0 && p[keep - 1] == ' ')
                keep--;
            memcpy(out + len, p, keep);
            len += keep;
            out[len++] = '\n';
        }
        p = eol != NULL ? eol + 1 : p + row;
    }
    out[len] = '\0';
    return out;
}

/* The box of a candidate: a map is cropped with it. */
static int shrink_box(const ft_conform_scene *s, int32_t w, int32_t h, ft_conform_scene *out)
{
    if (w < 2 || h < 1 || (w == s->width && h == s->height))
        return 2;
    if (ft_conform_scene_copy(out, s) != FT_OK)
        return -1;
    out->width = w;
    out->height = h;
    if (s->max_grains != FT_NO_CAP && s->max_grains > (uint64_t)w * (uint64_t)h)
        out->max_grains = (uint64_t)w * (uint64_t)h;
    if (s->init == FT_CONFORM_MAP) {
        free(out->map);
        if ((out->map = crop_map(s->map, w, h)) == NULL) {
            ft_conform_scene_clear(out);
            return -1;
        }
    }
    return 1;
}

/* A candidate that changes keys only. */
static int shrink_keys(const ft_conform_scene *s, size_t k, ft_conform_scene *out)
{
    ft_conform_scene c = *s; /* shallow: only its plain keys are changed */
    switch (k) {
    case 0: c.init = s->init == FT_CONFORM_MAP ? FT_CONFORM_GROUND : s->init; break;
    case 1: c.init = s->init == FT_CONFORM_MAP ? FT_CONFORM_RAIN : s->init; break;
    case 2: c.init = s->init == FT_CONFORM_RAIN ? FT_CONFORM_GROUND : s->init; break;
    case 3: c.max_grains = FT_NO_CAP; break;
    case 4: c.max_grains = s->max_grains != FT_NO_CAP ? s->max_grains / 2 : FT_NO_CAP; break;
    case 5: c.move = 0; break;
    case 6: c.record = FT_REC_ALL; break;
    case 7: c.w_c = INFINITY; break;
    case 8: c.w_c = isfinite(s->w_c) ? floor(s->w_c) : s->w_c; break;
    case 9: c.q = 0.5; break;
    case 10: c.p_up = 0.5; break;
    case 11: c.seed = 1; break;
    default: return 0;
    }
    if (c.init != FT_CONFORM_RAIN)
        c.max_grains = FT_NO_CAP; /* a cap is the rain's (R8) */
    if (c.init == s->init && c.max_grains == s->max_grains && c.move == s->move &&
        c.record == s->record && memcmp(&c.w_c, &s->w_c, sizeof c.w_c) == 0 &&
        memcmp(&c.q, &s->q, sizeof c.q) == 0 && memcmp(&c.p_up, &s->p_up, sizeof c.p_up) == 0 &&
        c.seed == s->seed)
        return 2;
    c.map = c.init == FT_CONFORM_MAP ? s->map : NULL;
    if (ft_conform_scene_copy(out, &c) != FT_OK)
        return -1;
    return 1;
}

int ft_conform_shrink(const ft_conform_scene *s, uint64_t first_tap, size_t k,
                      ft_conform_scene *out)
{
    if (s == NULL || out == NULL)
        return -1;
    uint64_t taps[4] = {first_tap, 0, s->taps / 2, s->taps > 0 ? s->taps - 1 : 0};
    if (k < 4) {
        if (taps[k] >= s->taps)
            return 2;
        if (ft_conform_scene_copy(out, s) != FT_OK)
            return -1;
        out->taps = taps[k];
        return 1;
    }
    k -= 4;
    if (k < 4) {
        int32_t w[4] = {s->width, s->width / 2, s->width, s->width - 1};
        int32_t h[4] = {s->height / 2, s->height, s->height - 1, s->height};
        return shrink_box(s, w[k], h[k], out);
    }
    return shrink_keys(s, k - 4, out);
}

/* ------------------------------------------------------------ areas */

ft_area ft_area_of_verdict(const ft_verdict *v)
{
    if (v == NULL)
        return FT_AREA_COUNT;
    if (strcmp(v->note, "format only") == 0 || strncmp(v->rule, "FORMATS", 7) == 0)
        return FT_AREA_FORMATS; /* a file that does not read as its format says */
    for (const char *p = v->rule; (p = strchr(p, 'R')) != NULL; p++) {
        char *end;
        long r = strtol(p + 1, &end, 10);
        if (end == p + 1 || (p > v->rule && (p[-1] >= 'A' && p[-1] <= 'Z')))
            continue;
        if (r == 6)
            return FT_AREA_R6;
        if (r == 5 || r == 7 || r == 8)
            return FT_AREA_R7_R8;
        if (r >= 1 && r <= 4)
            return FT_AREA_R9_R10; /* the lattice and admissibility, with R9's obstacles */
        if (r == 9 || r == 10)
            return FT_AREA_R9_R10;
        if (r >= 11 && r <= 15)
            return FT_AREA_R11_R13;
    }
    return FT_AREA_FORMATS; /* FORMATS' own rules: a file that does not read */
}

const char *ft_area_name(ft_area a)
{
    static const char *const names[FT_AREA_COUNT] = {"R6", "R7-R8", "R9-R10", "R11-R13", "formats"};
    return a < FT_AREA_COUNT ? names[a] : "?";
}

uint64_t ft_verdict_tap(const ft_verdict *v)
{
    if (v == NULL)
        return UINT64_MAX;
    const char *t = strstr(v->where, "t = ");
    return t != NULL ? strtoull(t + 4, NULL, 10) : UINT64_MAX;
}

/* ------------------------------------------------------ draw logs */

/* The next record (a line starting with D or E) of text at or after *pos:
 * its start and length; 0 at the end. */
static int next_record(const ft_verify_file *f, size_t *pos, const char **rec, size_t *len)
{
    while (*pos < f->len) {
        const char *p = f->text + *pos;
        const char *nl = memchr(p, '\n', f->len - *pos);
        size_t n = nl != NULL ? (size_t)(nl - p) : f->len - *pos;
        *pos += n + (nl != NULL);
        if (n > 0 && (p[0] == 'D' || p[0] == 'E')) {
            *rec = p;
            *len = n;
            return 1;
        }
    }
    return 0;
}

/* Field k (from 0) of a record, into buf ("" past the end). */
static void field(const char *rec, size_t len, int k, char *buf, size_t size)
{
    size_t i = 0;
    for (int f = 0; f < k && i < len; i++)
        f += rec[i] == ' ';
    size_t j = i;
    while (j < len && rec[j] != ' ')
        j++;
    snprintf(buf, size, "%.*s", (int)(j - i), rec + i);
}

/* "u3 of grain 2, tap 3, step 5 (raw output 57)", from a D record. */
static void draw_purpose(const char *rec, size_t len, char *buf, size_t size)
{
    char index[24], purpose[24], tap[24], step[24], grain[24];
    field(rec, len, 1, index, sizeof index);
    field(rec, len, 4, purpose, sizeof purpose);
    field(rec, len, 5, tap, sizeof tap);
    field(rec, len, 6, step, sizeof step);
    field(rec, len, 7, grain, sizeof grain);
    if (strcmp(grain, "-1") == 0)
        snprintf(buf, size, "%s, tap %s, step %s (raw output %s)", purpose, tap, step, index);
    else
        snprintf(buf, size, "%s of grain %s, tap %s, step %s (raw output %s)", purpose, grain, tap,
                 step, index);
}

uint64_t ft_conform_first_draw(const ft_verify_file *expected, const ft_verify_file *actual,
                               char *buf, size_t size)
{
    if (expected == NULL || actual == NULL)
        return UINT64_MAX;
    size_t pe = 0, pa = 0, count = 0;
    const char *re = NULL, *ra = NULL, *last = NULL;
    size_t le = 0, la = 0, llast = 0;
    for (;; count++) {
        int he = next_record(expected, &pe, &re, &le), ha = next_record(actual, &pa, &ra, &la);
        if (!he && !ha) {
            snprintf(buf, size, "the draw logs agree (%zu records)", count);
            return UINT64_MAX;
        }
        if (he && ha && le == la && memcmp(re, ra, le) == 0) {
            if (re[0] == 'D') {
                last = re;
                llast = le;
            }
            continue;
        }
        /* Both records draws: that draw.  One log ended at a draw: that
         * draw.  Otherwise a change differs (or a change against a draw):
         * the last draw both logs agree on is what led to it. */
        const char *d = last;
        size_t ld = llast;
        if (he && re[0] == 'D' && (!ha || ra[0] == 'D')) {
            d = re;
            ld = le;
        } else if (!he && ra[0] == 'D') {
            d = ra;
            ld = la;
        }
        char what[160] = "before the first draw", tap[24] = "0";
        if (d != NULL) {
            draw_purpose(d, ld, what, sizeof what);
            field(d, ld, 5, tap, sizeof tap);
        }
        int is_draw = d != NULL && d != last;
        snprintf(buf, size, "record %zu, %s%s: expected `%.*s`, actual `%.*s`", count,
                 d == NULL ? ""
                 : is_draw ? "the draw "
                           : "the change after the draw ",
                 what, he ? (int)le : 17, he ? re : "(end of the log)", ha ? (int)la : 17,
                 ha ? ra : "(end of the log)");
        return strtoull(tap, NULL, 10);
    }
}
