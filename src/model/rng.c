/* rng.c - the one random stream of R6: a portable MT19937, written in the
 * project (rng_internal.h), and its draw primitives.
 *
 * The generator is Matsumoto and Nishimura's MT19937 with init_genrand's
 * seeding, which is GSL's gsl_rng_mt19937 seeded by gsl_rng_set(), raw
 * output for raw output (tests/unit/test_rng_gsl.c compares the two on
 * millions of outputs; that test alone links GSL).  U(), I(n) and coin() are
 * written out from raw outputs as GSL's gsl_rng_uniform and
 * gsl_rng_uniform_int compute them, so that every raw output passes through
 * one place: the count and the observer that draw logs use see all of them,
 * and I(n) never divides by zero. */
#include "rng_internal.h"

#include <inttypes.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>

void ft_mt_seed(ft_mt *m, uint32_t seed)
{
    /* R6: mt[0] = seed; mt[i] = 1812433253 (mt[i-1] ^ (mt[i-1] >> 30)) + i,
     * modulo 2^32 */
    m->s[0] = seed;
    for (uint32_t k = 1; k < FT_MT_N; k++)
        m->s[k] = 1812433253u * (m->s[k - 1] ^ (m->s[k - 1] >> 30)) + k;
    m->i = FT_MT_N;
}

/* The word made of the top bit of a and the low 31 bits of b, twisted. */
static inline uint32_t twist(uint32_t a, uint32_t b, uint32_t far)
{
    uint32_t y = (a & 0x80000000u) | (b & 0x7fffffffu);
    /* (y & 1 ? 0x9908b0df : 0) without a branch, so that the loops below
     * vectorise */
    return far ^ (y >> 1) ^ ((0u - (y & 1u)) & 0x9908b0dfu);
}

void ft_mt_twist(ft_mt *m)
{
    /* R6: mt[k] = mt[(k + 397) mod 624] ^ twist(mt[k], mt[(k + 1) mod 624]),
     * k = 0..623, in three runs so that no index needs a modulo. */
    uint32_t *s = m->s;
    int k;
    /* the first run in two: 224 words, a multiple of the vector width the
     * compiler's cheapest vectorisation asks for, then 3 */
    for (k = 0; k < (FT_MT_N - FT_MT_M) / 8 * 8; k++)
        s[k] = twist(s[k], s[k + 1], s[k + FT_MT_M]);
    for (; k < FT_MT_N - FT_MT_M; k++)
        s[k] = twist(s[k], s[k + 1], s[k + FT_MT_M]);
    for (; k < FT_MT_N - 1; k++)
        s[k] = twist(s[k], s[k + 1], s[k + FT_MT_M - FT_MT_N]);
    s[FT_MT_N - 1] = twist(s[FT_MT_N - 1], s[0], s[FT_MT_M - 1]);
    ft_mt_temper_all(m);
    m->i = 0;
}

void ft_mt_temper_all(ft_mt *m)
{
    for (int k = 0; k < FT_MT_N; k++)
        m->t[k] = ft_mt_temper(m->s[k]);
}

ft_error ft_rng_new(uint32_t seed, ft_rng **out)
{
    if (out != NULL)
        *out = NULL;
    if (out == NULL)
        return FT_ERR_ARG;
    *out = NULL;
    /* R6: seed 0 is refused; gsl_rng_set would silently replace it by 4357. */
    if (seed == 0)
        return FT_ERR_RANGE;
    ft_rng *rng = calloc(1, sizeof *rng);
    if (rng == NULL)
        return FT_ERR_NOMEM;
    ft_mt_seed(&rng->mt, seed);
    *out = rng;
    return FT_OK;
}

void ft_rng_free(ft_rng *rng) { free(rng); }

void ft_rng_copy(ft_rng *dst, const ft_rng *src)
{
    if (dst == NULL || src == NULL)
        return;
    ft_rng_observer fn = dst->observer;
    void *ctx = dst->observer_ctx;
    *dst = *src;
    dst->observer = fn;
    dst->observer_ctx = ctx;
}

_Static_assert(FT_RNG_WORDS == FT_MT_N, "ft_rng_state holds MT19937's words");

void ft_rng_get_state(const ft_rng *rng, ft_rng_state *out)
{
    if (rng == NULL || out == NULL)
        return;
    memcpy(out->words, rng->mt.s, sizeof out->words);
    out->index = rng->mt.i;
    out->count = rng->count;
}

/* Which of a state's bits decide its outputs to come (FORMATS.md section
 * 11, rule 8).  From words s and index i the stream outputs temper(s[i]),
 * ..., temper(s[623]), then twists (R6, in place): the new s[k] is made of
 * the top bit of s[k], the low 31 bits of s[k + 1] and the whole of
 * s[k + 397] (indices mod 624), and the low bits of s[623]'s successor are
 * those of s[0] as just twisted, so of the old s[0] the twist reads only
 * the top bit.  The outputs to come are therefore a function of the
 * pending words s[i..623] and of the top bit of s[0] with s[1..623]
 * (MT19937's 19937-bit state); for i >= 1 the pending words are among
 * s[1..623], for i = 0 they are all of s.  Tempering is a bijection with
 * temper(0) = 0 and the twist of zeros is zeros: if all those bits are 0
 * every output is 0, for ever, a state no seeding reaches.  Otherwise the
 * 19937 bits are not all 0, and MT19937's recurrence (its characteristic
 * polynomial is primitive) runs through every such state in one cycle of
 * period 2^19937 - 1, which every seed's stream follows: a state the
 * generator can be in.  (For i >= 1 the low 31 bits of s[0] change no
 * output: they are not judged.) */
static bool future_is_zero(const uint32_t *s, uint32_t i)
{
    uint32_t any = s[0] & (i == 0 ? 0xffffffffu : 0x80000000u);
    for (int k = 1; k < FT_MT_N; k++)
        any |= s[k];
    return any == 0;
}

ft_error ft_rng_state_check(const ft_rng_state *st, uint32_t seed, ft_saved_part *part,
                            ft_diag *diag)
{
    ft_saved_part what = FT_SAVED_NONE;
    ft_error err = FT_OK;
    ft_diag_clear(diag);
    if (st == NULL)
        return FT_ERR_ARG;
    /* R6: seeding leaves 624, and each output leaves index - 1 + 1 >= 1 */
    uint32_t want = st->count % FT_MT_N == 0 ? FT_MT_N : (uint32_t)(st->count % FT_MT_N);
    bool seeded = true; /* with no output drawn, the words are the seed's */
    if (st->count == 0) {
        ft_mt m;
        ft_mt_seed(&m, seed);
        seeded = memcmp(m.s, st->words, sizeof m.s) == 0;
    }
    if (st->index < 1 || st->index > FT_MT_N) {
        what = FT_SAVED_INDEX;
        err = FT_ERR_RANGE;
        ft_diag_set(diag, err, NULL, 0, 0,
                    "the generator's index %" PRIu32 ": not in [1, 624] (R6's seeding leaves 624, "
                    "and each output the number of its block's words already output)",
                    st->index);
    } else if (st->index != want) {
        what = FT_SAVED_COUNT;
        err = FT_ERR_STATE;
        ft_diag_set(diag, err, NULL, 0, 0,
                    "%" PRIu64 " raw outputs drawn, but the generator's index is %" PRIu32
                    ": after n outputs it is n mod 624 (624 when that is 0), %" PRIu32 " here",
                    st->count, st->index, want);
    } else if (future_is_zero(st->words, st->index)) {
        what = FT_SAVED_WORDS;
        err = FT_ERR_STATE;
        ft_diag_set(diag, err, NULL, 0, 0,
                    "the generator's words are 0 wherever they decide its outputs (the top bit "
                    "of word 0 and words 1 to 623): a state MT19937 never reaches, from which "
                    "every output is 0");
    } else if (!seeded) {
        what = FT_SAVED_WORDS;
        err = FT_ERR_STATE;
        ft_diag_set(diag, err, NULL, 0, 0,
                    "no raw output drawn, but the generator's words are not those of R6's "
                    "seeding of seed %" PRIu32,
                    seed);
    }
    if (part != NULL)
        *part = what;
    return err;
}

ft_error ft_rng_set_state(ft_rng *rng, const ft_rng_state *st)
{
    if (rng == NULL || st == NULL)
        return FT_ERR_ARG;
    if (st->index > FT_MT_N || future_is_zero(st->words, st->index))
        return FT_ERR_RANGE;
    memcpy(rng->mt.s, st->words, sizeof rng->mt.s);
    ft_mt_temper_all(&rng->mt);
    rng->mt.i = st->index;
    rng->count = st->count;
    return FT_OK;
}

void ft_rng_set_observer(ft_rng *rng, ft_rng_observer fn, void *ctx)
{
    if (rng == NULL)
        return;
    rng->observer = fn;
    rng->observer_ctx = ctx;
}

uint64_t ft_rng_count(const ft_rng *rng) { return rng == NULL ? 0 : rng->count; }

void ft_rng_set_purpose(ft_rng *rng, ft_purpose what, uint64_t tap, uint64_t step, int64_t grain,
                        int frozen)
{
    if (rng == NULL)
        return;
    rng->purpose = (ft_draw_purpose){what, tap, step, grain, frozen};
}

const ft_draw_purpose *ft_rng_purpose(const ft_rng *rng)
{
    return rng == NULL ? NULL : &rng->purpose;
}

const char *ft_purpose_name(ft_purpose what)
{
    switch (what) {
    case FT_PURPOSE_RAIN_SITE: return "rain-site";
    case FT_PURPOSE_RAIN_ORIENTATION: return "rain-orientation";
    case FT_PURPOSE_FALL: return "fall";
    case FT_PURPOSE_PICK: return "pick";
    case FT_PURPOSE_U1: return "u1";
    case FT_PURPOSE_U2: return "u2";
    case FT_PURPOSE_U3: return "u3";
    case FT_PURPOSE_NONE: break;
    }
    return "";
}

const char *ft_primitive_name(ft_primitive p)
{
    switch (p) {
    case FT_PRIMITIVE_RAW: return "raw";
    case FT_PRIMITIVE_U: return "U";
    case FT_PRIMITIVE_I: return "I";
    case FT_PRIMITIVE_COIN: return "coin";
    }
    return "?";
}

static uint32_t next_raw(ft_rng *rng, ft_primitive primitive, uint32_t n)
{
    uint32_t raw = ft_mt_next(&rng->mt);
    if (rng->observer != NULL) {
        ft_draw d = {rng->count, raw, primitive, n, rng->purpose};
        rng->observer(rng->observer_ctx, &d);
    }
    rng->count++;
    return raw;
}

uint32_t ft_rng_raw(ft_rng *rng) { return rng == NULL ? 0 : next_raw(rng, FT_PRIMITIVE_RAW, 0); }

/* R6: U() = raw / 2^32, exact in binary64 (gsl_rng_uniform); I(n) as
 * gsl_rng_uniform_int: scale = floor((2^32 - 1) / n), k = floor(raw /
 * scale), redrawn while k >= n; coin() = (U() < 0.5), which is raw < 2^31. */
double ft_rng_uniform_of(uint32_t raw) { return ft_u_of(raw); }
int ft_rng_index_of(uint32_t raw, uint32_t n, uint32_t *k)
{
    if (k == NULL || n == 0)
        return 0;
    return ft_index_of(raw, n, k);
}
int ft_rng_coin_of(uint32_t raw) { return ft_coin_of(raw); }

double ft_rng_uniform(ft_rng *rng)
{
    return rng == NULL ? 0 : ft_u_of(next_raw(rng, FT_PRIMITIVE_U, 0));
}

uint32_t ft_rng_index(ft_rng *rng, uint32_t n)
{
    if (rng == NULL || n == 0)
        return 0;
    uint32_t k;
    while (!ft_index_of(next_raw(rng, FT_PRIMITIVE_I, n), n, &k))
        ; /* rejected: draw again */
    return k;
}

int ft_rng_coin(ft_rng *rng)
{
    return rng == NULL ? 0 : ft_coin_of(next_raw(rng, FT_PRIMITIVE_COIN, 0));
}
