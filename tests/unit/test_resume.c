/* test_resume.c - saved states (spec/FORMATS.md section 11, "Validity"):
 * every state a run saves is continued, and a state whose meaning is
 * impossible is refused by ft_sim_resume itself (so that embedders get the
 * checks), with the part and a sentence from ft_sim_check_saved; MT19937's
 * reachability argument of rng.c checked on the generator itself. */
#include "support.h"

#include "model/rng_internal.h"

#include <math.h>
#include <string.h>

/* A run of p stopped after `taps` taps: its state. */
typedef struct saved {
    ft_sim *sim;
    ft_rng_state rng;
    ft_obs last;
} saved;

static void save(saved *s, const ft_params *p, uint64_t taps)
{
    ck_assert_int_eq(ft_sim_new(p, NULL, NULL, &s->sim), FT_OK);
    for (uint64_t t = 0; t < taps; t++)
        ft_sim_tap(s->sim);
    ft_rng_get_state(ft_sim_rng(s->sim), &s->rng);
    s->last = *ft_sim_observe(s->sim);
}

static ft_error resume(const ft_params *p, const saved *s, const ft_rng_state *rng,
                       const ft_obs *last)
{
    ft_sim *out = NULL;
    ft_error err = ft_sim_resume(p, ft_sim_config(s->sim), rng, last, NULL, &out);
    ck_assert(err == FT_OK ? out != NULL : out == NULL);
    ft_sim_free(out);
    return err;
}

static ft_params scene(int32_t L, uint32_t seed, uint64_t taps)
{
    ft_params p;
    ft_params_init(&p);
    p.width = p.height = L;
    p.seed = seed;
    p.taps = taps;
    return p;
}

/* Every state a run saves, after every tap, of scenes at the rules' edges
 * (tap 0, N = 0, init = ground with no draw, w_c <= 1 and w_c = inf,
 * neither R nor phi recorded, mu_pile recorded, schedule = move, the fast
 * engine), is accepted: the rules refuse nothing a run writes. */
START_TEST(formats11_every_saved_state_is_accepted)
{
    size_t states = 0;
    for (int k = 0; k < 9; k++) {
        ft_params p = scene(k == 0 ? 4 : 10, (uint32_t)(11 + k), 12);
        switch (k) {
        case 1: p.max_grains = 0; break; /* N = 0 */
        case 2: p.init = FT_INIT_GROUND; break;
        case 3: p.w_c = 0.75; break;
        case 4: p.w_c = INFINITY; break;
        case 5: p.record = FT_REC_RHO | FT_REC_N; break;
        case 6: p.record = FT_REC_KNOWN; break;
        case 7: p.schedule = FT_SCHEDULE_MOVE; break;
        case 8: p.engine = FT_ENGINE_FAST; break;
        default: break;
        }
        ft_sim *sim = NULL;
        ck_assert_int_eq(ft_sim_new(&p, NULL, NULL, &sim), FT_OK);
        for (uint64_t t = 0; t <= p.taps; t++) {
            if (t > 0)
                ft_sim_tap(sim);
            ft_rng_state st;
            ft_rng_get_state(ft_sim_rng(sim), &st);
            ft_saved_part part = FT_SAVED_TAP;
            ft_diag d;
            ft_error err = ft_sim_check_saved(&p, ft_sim_config(sim), &st, ft_sim_observe(sim),
                                              &part, &d);
            ck_assert_msg(err == FT_OK && part == FT_SAVED_NONE, "scene %d, tap %llu: %s", k,
                          (unsigned long long)t, d.text);
            ft_sim *again = NULL;
            ck_assert_int_eq(
                ft_sim_resume(&p, ft_sim_config(sim), &st, ft_sim_observe(sim), NULL, &again),
                FT_OK);
            ft_sim_free(again);
            states++;
        }
        ft_sim_free(sim);
    }
    ck_assert_uint_eq(states, 9 * 13);
}
END_TEST

/* One forged state: what ft_sim_resume returns, the part
 * ft_sim_check_saved names and a piece of its sentence. */
static void refused(const ft_params *p, const saved *s, const ft_rng_state *rng, const ft_obs *last,
                    ft_error code, ft_saved_part part, const char *says)
{
    ck_assert_msg(resume(p, s, rng, last) == code, "%s: not refused as %d", says, code);
    ft_saved_part got = FT_SAVED_NONE;
    ft_diag d;
    ck_assert_int_eq(ft_sim_check_saved(p, ft_sim_config(s->sim), rng, last, &got, &d), code);
    ck_assert_msg(got == part, "%s: part %d, not %d", says, got, part);
    ck_assert_msg(strstr(d.text, says) != NULL, "'%s' not in '%s'", says, d.text);
    ck_assert_str_eq(d.file, "");
}

/* The generator's state (rules 5-8 and 9): index, count, words. */
START_TEST(formats11_resume_refuses_impossible_streams)
{
    ft_params p = scene(12, 5, 20);
    saved s;
    save(&s, &p, 7);
    ck_assert_int_eq(resume(&p, &s, &s.rng, &s.last), FT_OK);
    ft_rng_state bad = s.rng;
    memset(bad.words, 0, sizeof bad.words); /* every output 0, for ever */
    refused(&p, &s, &bad, &s.last, FT_ERR_STATE, FT_SAVED_WORDS, "a state MT19937 never reaches");
    bad.words[0] = 0x7fffffffu; /* bits no output depends on (index >= 1) */
    refused(&p, &s, &bad, &s.last, FT_ERR_STATE, FT_SAVED_WORDS, "a state MT19937 never reaches");
    bad.words[0] = 0x80000000u; /* the top bit alone decides: accepted */
    ck_assert_int_eq(ft_rng_state_check(&bad, p.seed, NULL, NULL), FT_OK);
    bad = s.rng;
    bad.index = 0; /* no stream stops at 0 */
    refused(&p, &s, &bad, &s.last, FT_ERR_RANGE, FT_SAVED_INDEX, "index 0: not in [1, 624]");
    bad.index = 625;
    refused(&p, &s, &bad, &s.last, FT_ERR_RANGE, FT_SAVED_INDEX, "index 625: not in [1, 624]");
    bad = s.rng;
    bad.count++;
    refused(&p, &s, &bad, &s.last, FT_ERR_STATE, FT_SAVED_COUNT, "after n outputs it is n mod 624");
    bad.count += 623; /* the index agrees again: a count a run can reach */
    ck_assert_int_eq(resume(&p, &s, &bad, &s.last), FT_OK);
    bad.count = s.rng.count % 624; /* the index agrees, but the taps drew more */
    refused(&p, &s, &bad, &s.last, FT_ERR_STATE, FT_SAVED_COUNT, "fewer than the");
    bad.count = 0; /* 0 drawn: the seed's words, index 624 */
    bad.index = 624;
    refused(&p, &s, &bad, &s.last, FT_ERR_STATE, FT_SAVED_WORDS, "seeding of seed 5");
    ft_sim_free(s.sim);
    /* init = ground at tap 0 has drawn nothing: the seed's state is valid */
    p.init = FT_INIT_GROUND;
    save(&s, &p, 0);
    ck_assert_uint_eq(s.rng.count, 0);
    ck_assert_int_eq(resume(&p, &s, &s.rng, &s.last), FT_OK);
    ft_params other = p;
    other.seed = 6;
    refused(&other, &s, &s.rng, &s.last, FT_ERR_STATE, FT_SAVED_WORDS, "seeding of seed 6");
    ft_sim_free(s.sim);
}
END_TEST

/* The last observation (rule 4): ranges and what the state decides. */
START_TEST(formats11_resume_refuses_impossible_observations)
{
    ft_params p = scene(12, 5, 20);
    p.record = FT_REC_KNOWN;
    saved s;
    uint64_t t = 0;
    do { /* a tap after which mu and mu_pile are not 0 */
        if (t > 0)
            ft_sim_free(s.sim);
        save(&s, &p, ++t);
    } while (s.last.mu == 0.0 || s.last.mu_pile == 0.0);
    ck_assert_int_eq(resume(&p, &s, &s.rng, &s.last), FT_OK);
    ft_obs o = s.last;
    o.mu = 7.0;
    refused(&p, &s, &s.rng, &o, FT_ERR_RANGE, FT_SAVED_MU, "mu: not in [0, 1]");
    o.mu = NAN;
    refused(&p, &s, &s.rng, &o, FT_ERR_RANGE, FT_SAVED_MU, "mu: not in [0, 1]");
    o = s.last;
    o.phi = -0.0;
    refused(&p, &s, &s.rng, &o, FT_ERR_RANGE, FT_SAVED_PHI, "a zero is +0");
    o = s.last;
    o.mu_pile = 1.5;
    refused(&p, &s, &s.rng, &o, FT_ERR_RANGE, FT_SAVED_MU_PILE, "mu_pile: not in [0, 1]");
    o = s.last;
    o.mu = 1.0 / 97.0; /* 97 grains: more than the region has sites */
    refused(&p, &s, &s.rng, &o, FT_ERR_STATE, FT_SAVED_MU, "not a fraction k / m");
    o = s.last;
    o.phi = nextafter(o.phi, 2.0);
    refused(&p, &s, &s.rng, &o, FT_ERR_STATE, FT_SAVED_PHI, "not a fraction of the N");
    o = s.last;
    o.mu_pile = nextafter(o.mu_pile, 2.0);
    refused(&p, &s, &s.rng, &o, FT_ERR_STATE, FT_SAVED_MU_PILE, "not a fraction of the N");
    o = s.last;
    o.mu = 1.0; /* every grain of the region moved, none of the pile */
    o.mu_pile = 0.0;
    refused(&p, &s, &s.rng, &o, FT_ERR_STATE, FT_SAVED_MU_PILE, "mu_pile N >= mu n(t)");
    ft_params not_mu = p;
    not_mu.record &= ~(unsigned)FT_REC_MU; /* frictris then keeps mu = 0 */
    refused(&not_mu, &s, &s.rng, &s.last, FT_ERR_STATE, FT_SAVED_MU, "when mu is not recorded");
    ft_params no_loads = p;
    no_loads.record &= ~(unsigned)(FT_REC_R | FT_REC_PHI); /* no loads: R = phi = 0 */
    o = s.last;
    o.R = 0.0;
    refused(&no_loads, &s, &s.rng, &o, FT_ERR_STATE, FT_SAVED_PHI, "no loads are computed");
    o = s.last;
    o.t = 0; /* tap 0's mu is 0 (and the draws too many is no fault) */
    refused(&p, &s, &s.rng, &o, FT_ERR_STATE, FT_SAVED_MU, "at tap 0");
    o.mu = 0.0;
    refused(&p, &s, &s.rng, &o, FT_ERR_STATE, FT_SAVED_MU_PILE, "at tap 0");
    ft_params frozen = p;
    frozen.w_c = 1.0; /* every grain frozen: nothing moves */
    refused(&frozen, &s, &s.rng, &s.last, FT_ERR_STATE, FT_SAVED_MU, "w_c <= 1");
    o = s.last;
    o.t = p.taps + 1;
    refused(&p, &s, &s.rng, &o, FT_ERR_STATE, FT_SAVED_TAP, "after the scene's last tap");
    ck_assert_int_eq(ft_sim_check_saved(NULL, ft_sim_config(s.sim), &s.rng, &s.last, NULL, NULL),
                     FT_ERR_ARG);
    ft_sim *none = NULL;
    ck_assert_int_eq(ft_sim_resume(&p, NULL, &s.rng, &s.last, NULL, &none), FT_ERR_ARG);
    ft_sim_free(s.sim);
}
END_TEST

/* rng.c's argument, on the generator: of a state after an output only the
 * top bit of word 0 and words 1-623 decide what comes (the low 31 bits of
 * word 0 change no output, its top bit does), and from all of them 0 every
 * output is 0; ft_rng_set_state refuses that state. */
START_TEST(R6_which_bits_decide_the_outputs)
{
    ft_rng *a = NULL, *b = NULL;
    ck_assert_int_eq(ft_rng_new(77, &a), FT_OK);
    ck_assert_int_eq(ft_rng_new(1, &b), FT_OK);
    for (int k = 0; k < 1000; k++)
        (void)ft_rng_raw(a);
    ft_rng_state st, low, top;
    ft_rng_get_state(a, &st);
    ck_assert_uint_ge(st.index, 1);
    low = top = st;
    low.words[0] ^= 0x7fffffffu;
    top.words[0] ^= 0x80000000u;
    ck_assert_int_eq(ft_rng_set_state(b, &low), FT_OK);
    int differ = 0;
    for (int k = 0; k < 3 * FT_RNG_WORDS; k++)
        ck_assert_uint_eq(ft_rng_raw(a), ft_rng_raw(b));
    ck_assert_int_eq(ft_rng_set_state(a, &st), FT_OK);
    ck_assert_int_eq(ft_rng_set_state(b, &top), FT_OK);
    for (int k = 0; k < 3 * FT_RNG_WORDS; k++)
        differ += ft_rng_raw(a) != ft_rng_raw(b);
    ck_assert_int_gt(differ, 0);
    /* the zero state: tempering and twisting keep it 0 */
    ft_mt m;
    memset(&m, 0, sizeof m);
    m.i = FT_MT_N;
    for (int k = 0; k < 3 * FT_MT_N; k++)
        ck_assert_uint_eq(ft_mt_next(&m), 0);
    ft_rng_state zero = st;
    memset(zero.words, 0, sizeof zero.words);
    zero.words[0] = 0x7fffffffu;
    ck_assert_int_eq(ft_rng_set_state(b, &zero), FT_ERR_RANGE);
    zero.index = 0; /* with index 0, word 0 is output whole: a state */
    ck_assert_int_eq(ft_rng_set_state(b, &zero), FT_OK);
    ck_assert_uint_eq(ft_rng_raw(b), ft_mt_temper(0x7fffffffu));
    ft_rng_free(a);
    ft_rng_free(b);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("saved states (FORMATS 11, R6, R12)");
    TCase *tc = tcase_create("resume");
    tcase_add_test(tc, formats11_every_saved_state_is_accepted);
    tcase_add_test(tc, formats11_resume_refuses_impossible_streams);
    tcase_add_test(tc, formats11_resume_refuses_impossible_observations);
    tcase_add_test(tc, R6_which_bits_decide_the_outputs);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
