/* support.c - helpers shared by the test suites (see support.h). */
#include "support.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

uint64_t ts_next(ts_rand *r)
{
    uint64_t z = (r->state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

uint64_t ts_below(ts_rand *r, uint64_t n) { return ts_next(r) % n; }

double ts_unit(ts_rand *r) { return (double)(ts_next(r) >> 11) * 0x1p-53; }

ft_config *ts_rain(int32_t L, int32_t H, uint32_t s)
{
    ft_config *cfg = NULL;
    ft_rng *r = NULL;
    ck_assert_int_eq(ft_config_new(L, H, &cfg), FT_OK);
    ck_assert_int_eq(ft_rng_new(s, &r), FT_OK);
    ck_assert_int_eq(ft_deposit_rain(cfg, FT_NO_CAP, r, NULL, NULL), FT_OK);
    ft_rng_free(r);
    return cfg;
}

ft_config *ts_map(const char *text)
{
    ft_config *cfg = NULL;
    ft_diag diag;
    ft_error err = ft_map_parse(text, strlen(text), "test", &cfg, &diag);
    if (err != FT_OK) {
        char buf[1200];
        ft_diag_format(&diag, buf, sizeof buf);
        ck_abort_msg("test map refused: %s\n%s", buf, text);
    }
    return cfg;
}

ft_config *ts_rows(int32_t L, int32_t H, ...)
{
    size_t cap = 64 + (size_t)H * (size_t)(2 * L + 2);
    char *text = malloc(cap);
    ck_assert_ptr_nonnull(text);
    int k = snprintf(text, cap, "frictris-map 1\nwidth %ld\nheight %ld\n", (long)L, (long)H);
    size_t used = (size_t)k;
    va_list ap;
    va_start(ap, H);
    for (int32_t y = 0; y < H; y++) {
        const char *row = va_arg(ap, const char *);
        k = snprintf(text + used, cap - used, "%s\n", row);
        used += (size_t)k;
    }
    va_end(ap);
    ft_config *cfg = ts_map(text);
    free(text);
    return cfg;
}

ft_config *ts_random_config(ts_rand *r, int32_t L, int32_t H, double fill)
{
    ft_config *cfg = NULL;
    ck_assert_int_eq(ft_config_new(L, H, &cfg), FT_OK);
    size_t n = cfg->n_sites;
    int32_t *xs = malloc(n * sizeof *xs), *ys = malloc(n * sizeof *ys);
    ck_assert(xs && ys);
    size_t k = 0;
    for (int32_t y = 0; y < H; y++)
        for (int32_t x = y & 1; x <= 2 * L - 2; x += 2) {
            xs[k] = x;
            ys[k] = y;
            k++;
        }
    for (size_t i = n; i > 1; i--) { /* Fisher-Yates */
        size_t j = (size_t)ts_below(r, i);
        int32_t tx = xs[i - 1], ty = ys[i - 1];
        xs[i - 1] = xs[j];
        ys[i - 1] = ys[j];
        xs[j] = tx;
        ys[j] = ty;
    }
    for (size_t i = 0; i < n; i++) {
        if (ts_unit(r) >= fill)
            continue;
        ft_orient o = ts_below(r, 2) ? FT_A : FT_B;
        if (ft_config_admissible(cfg, xs[i], ys[i], o, -1))
            ck_assert_int_eq(ft_config_place(cfg, xs[i], ys[i], o), FT_OK);
        else if (ft_config_admissible(cfg, xs[i], ys[i], o == FT_A ? FT_B : FT_A, -1))
            ck_assert_int_eq(ft_config_place(cfg, xs[i], ys[i], o == FT_A ? FT_B : FT_A), FT_OK);
    }
    free(xs);
    free(ys);
    ft_config_renumber(cfg);
    return cfg;
}

ft_config *ts_random_relaxed(ts_rand *r, int32_t L, int32_t H)
{
    ft_config *cfg = NULL;
    ft_rng *rng = NULL;
    ck_assert_int_eq(ft_config_new(L, H, &cfg), FT_OK);
    ck_assert_int_eq(ft_rng_new((uint32_t)(1 + ts_below(r, 4000000000u)), &rng), FT_OK);
    uint64_t cap = ts_below(r, 3) == 0 ? ts_below(r, cfg->n_sites + 1) : FT_NO_CAP;
    ck_assert_int_eq(ft_deposit_rain(cfg, cap, rng, NULL, NULL), FT_OK);
    ft_rng_free(rng);
    ft_config_renumber(cfg);
    return cfg;
}

const char *ts_invariant_violation(const ft_config *cfg)
{
    const char *why = NULL;
    return ft_config_check(cfg, &why) == FT_OK ? NULL : why;
}

void ts_check_hook(void *ctx, const ft_config *cfg, ft_step what, int64_t grain)
{
    ts_hook_state *st = ctx;
    st->steps++;
    switch (what) {
    case FT_STEP_PLACE: st->places++; break;
    case FT_STEP_FALL: st->falls++; break;
    case FT_STEP_MOVE: st->moves++; break;
    case FT_STEP_TURN: st->turns++; break;
    case FT_STEP_SWEEP: st->sweeps++; break;
    }
    if (st->failure != NULL)
        return;
    const char *v = ts_invariant_violation(cfg);
    if (v == NULL && st->expected_n != SIZE_MAX && cfg->n != st->expected_n)
        v = "the grain count changed during a tap";
    if (v != NULL) {
        st->failure = v;
        snprintf(st->detail, sizeof st->detail, "%s after step %zu (%s of grain %lld)", v,
                 st->steps, ft_step_name(what), (long long)grain);
    }
}

char *ts_run_scene(const ft_params *p, const ft_config *initial, char **final_map)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ck_assert_ptr_nonnull(f);
    ft_sim *sim = NULL;
    ft_sim_options opt = {NULL, NULL, NULL, NULL, ft_exact_backend()};
    ck_assert_int_eq(ft_sim_new(p, initial, &opt, &sim), FT_OK);
    ck_assert_int_eq(ft_trace_write_header(p->record, f), FT_OK);
    ck_assert_int_eq(ft_trace_write_line(p->record, ft_sim_observe(sim), f), FT_OK);
    for (uint64_t t = 0; t < p->taps; t++) {
        ft_sim_tap(sim);
        ck_assert_int_eq(ft_trace_write_line(p->record, ft_sim_observe(sim), f), FT_OK);
    }
    fclose(f);
    if (final_map != NULL)
        *final_map = ts_map_text(ft_sim_config(sim));
    ft_sim_free(sim);
    return buf;
}

char *ts_map_text(const ft_config *cfg)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(ft_map_write(cfg, f), FT_OK);
    fclose(f);
    return buf;
}

char *ts_read_file(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    ck_assert_msg(f != NULL, "cannot open %s", path);
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap + 1);
    size_t got;
    while ((got = fread(buf + n, 1, cap - n, f)) > 0) {
        n += got;
        if (n == cap) {
            cap *= 2;
            buf = realloc(buf, cap + 1);
            ck_assert_ptr_nonnull(buf);
        }
    }
    fclose(f);
    buf[n] = '\0';
    if (len != NULL)
        *len = n;
    return buf;
}

ft_error ts_loads_fast(const ft_config *cfg, double w_c, double q, ft_loads *loads)
{
    ft_params p;
    ft_params_init(&p);
    p.w_c = w_c;
    p.q = q;
    p.engine = FT_ENGINE_FAST;
    return ft_sim_loads_of(&p, NULL, cfg, loads);
}

int ts_run_suite(Suite *s)
{
    SRunner *sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? 0 : 1;
}
