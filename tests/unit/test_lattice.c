/* test_lattice.c - R1 (lattice), R2 (grains), R3 (exclusion), R4
 * (admissibility), R5 (ground state), and the numbering of R11(a).
 * Expected values are worked out by hand from spec/MODEL.md; each table
 * below says how. */
#include "support.h"

#include <signal.h>

#include <string.h>

START_TEST(R1_site_counts_and_rows)
{
    /* ceil(H/2) L + floor(H/2) (L-1). */
    static const struct {
        int32_t L, H;
        size_t sites;
    } cases[] = {
        {2, 1, 2}, {2, 2, 3}, {3, 3, 8}, {40, 40, 20 * 40 + 20 * 39}, {5, 7, 4 * 5 + 3 * 4},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        ft_config *cfg = NULL;
        ck_assert_int_eq(ft_config_new(cases[k].L, cases[k].H, &cfg), FT_OK);
        ck_assert_uint_eq(ft_config_site_count(cfg), cases[k].sites);
        size_t total = 0;
        for (int32_t y = 0; y < cases[k].H; y++) {
            ck_assert_uint_eq(ft_config_row_sites(cfg, y),
                              (size_t)((y & 1) ? cases[k].L - 1 : cases[k].L));
            total += ft_config_row_sites(cfg, y);
        }
        ck_assert_uint_eq(total, cases[k].sites);
        ck_assert_uint_eq(ft_config_row_sites(cfg, -1), 0);
        ck_assert_uint_eq(ft_config_row_sites(cfg, cases[k].H), 0);
        ft_config_free(cfg);
    }
}
END_TEST

START_TEST(R1_sites_parity_bounds_and_order)
{
    ft_config *cfg = NULL;
    ck_assert_int_eq(ft_config_new(4, 5, &cfg), FT_OK);
    size_t expect = 0;
    for (int32_t y = -2; y < 8; y++)
        for (int32_t x = -3; x < 11; x++) {
            int site = y >= 0 && y < 5 && x >= 0 && x <= 6 && (x + y) % 2 == 0;
            ck_assert_int_eq(ft_config_is_site(cfg, x, y), site);
            ck_assert_int_eq(ft_config_cell(cfg, x, y), site ? FT_CELL_EMPTY : FT_CELL_NOT_SITE);
            if (site) /* site order: y ascending, then x ascending */
                ck_assert_uint_eq(ft_config_site_index(cfg, x, y), expect++);
        }
    ck_assert_uint_eq(expect, ft_config_site_count(cfg));
    ft_config_free(cfg);
}
END_TEST

START_TEST(R1_box_limits_and_caps)
{
    size_t sites = 0;
    ck_assert_int_eq(ft_config_check_box(1, 5, NULL), FT_ERR_RANGE);
    ck_assert_int_eq(ft_config_check_box(0, 5, NULL), FT_ERR_RANGE);
    ck_assert_int_eq(ft_config_check_box(5, 0, NULL), FT_ERR_RANGE);
    ck_assert_int_eq(ft_config_check_box(-3, 5, NULL), FT_ERR_RANGE);
    ck_assert_int_eq(ft_config_check_box(2, 1, &sites), FT_OK);
    ck_assert_uint_eq(sites, 2);
    ck_assert_int_eq(ft_config_check_box(FT_MAX_WIDTH + 1, 1, NULL), FT_ERR_SIZE);
    ck_assert_int_eq(ft_config_check_box(2, FT_MAX_HEIGHT + 1, NULL), FT_ERR_SIZE);
    ck_assert_int_eq(ft_config_check_box(INT64_MAX, INT64_MAX, NULL), FT_ERR_SIZE);
    /* 4096 x 4096 = 4096*2048 + 4095*2048 = 16775168 sites: under the cap;
     * 4097 x 4097 is over it. */
    ck_assert_int_eq(ft_config_check_box(4096, 4096, &sites), FT_OK);
    ck_assert_uint_eq(sites, 16775168u);
    ck_assert_int_eq(ft_config_check_box(4097, 4097, NULL), FT_ERR_SIZE);
    /* The widest box: 16 rows make 8 * 1048576 + 8 * 1048575 = 16777208
     * sites, under the cap; 17 rows are over it. */
    ck_assert_int_eq(ft_config_check_box(FT_MAX_WIDTH, 16, &sites), FT_OK);
    ck_assert_uint_eq(sites, 16777208u);
    ck_assert_int_eq(ft_config_check_box(FT_MAX_WIDTH, 17, NULL), FT_ERR_SIZE);
    ft_config *cfg = (ft_config *)1;
    ck_assert_int_eq(ft_config_new(1, 1, &cfg), FT_ERR_RANGE);
    ck_assert_ptr_null(cfg);
}
END_TEST

START_TEST(R2_one_grain_per_site)
{
    ft_config *cfg = NULL;
    ck_assert_int_eq(ft_config_new(3, 3, &cfg), FT_OK);
    ck_assert_int_eq(ft_config_place(cfg, 2, 0, FT_A), FT_OK);
    ck_assert_int_eq(ft_config_place(cfg, 2, 0, FT_B), FT_ERR_OCCUPIED);
    ck_assert_int_eq(ft_config_place_unchecked(cfg, 2, 0, FT_B), FT_ERR_OCCUPIED);
    ck_assert_int_eq(ft_config_place(cfg, 1, 0, FT_A), FT_ERR_NOT_SITE); /* x + y odd */
    ck_assert_int_eq(ft_config_place(cfg, 6, 0, FT_A), FT_ERR_NOT_SITE); /* x > 2L-2 */
    ck_assert_int_eq(ft_config_place(cfg, 0, 3, FT_A), FT_ERR_NOT_SITE); /* y >= H */
    ck_assert_uint_eq(ft_config_grain_count(cfg), 1);
    ck_assert_int_eq(ft_config_cell(cfg, 2, 0), FT_CELL_A);
    ck_assert_int_eq(ft_config_grain_at(cfg, 2, 0), 0);
    ck_assert_int_eq(ft_config_grain_at(cfg, 0, 0), -1);
    ck_assert_int_eq(ft_config_grain_at(cfg, 1, 0), -1);
    ck_assert_ptr_null(ts_invariant_violation(cfg));
    ft_config_free(cfg);
}
END_TEST

START_TEST(R3_exclusion_along_the_axis)
{
    ft_config *cfg = NULL;
    ck_assert_int_eq(ft_config_new(3, 3, &cfg), FT_OK);
    ck_assert_int_eq(ft_config_place(cfg, 2, 0, FT_A), FT_OK);
    /* An A at the UR of an A touches it along "/". */
    ck_assert_int_eq(ft_config_place(cfg, 3, 1, FT_A), FT_ERR_INADMISSIBLE);
    /* ... and at its UL does not (that is the "\" diagonal). */
    ck_assert_int_eq(ft_config_place(cfg, 1, 1, FT_A), FT_OK);
    /* Two B along "\": (1,1) is A, so put a B at (3,1) and test its UL. */
    ck_assert_int_eq(ft_config_place(cfg, 3, 1, FT_B), FT_OK);
    ck_assert_int_eq(ft_config_place(cfg, 2, 2, FT_B), FT_ERR_INADMISSIBLE);
    ck_assert_int_eq(ft_config_place(cfg, 4, 0, FT_B), FT_ERR_INADMISSIBLE); /* its DR */
    ck_assert_int_eq(ft_config_place(cfg, 4, 2, FT_B), FT_OK);               /* its UR: fine */
    ck_assert_int_eq(ft_config_check_exclusion(cfg, NULL, NULL), FT_OK);
    /* A forbidden state built on purpose is found, at its lower grain. */
    ck_assert_int_eq(ft_config_place_unchecked(cfg, 0, 2, FT_A), FT_OK);
    int32_t x = -1, y = -1;
    ck_assert_int_eq(ft_config_check_exclusion(cfg, &x, &y), FT_OK); /* (0,2)A: DL (-1,1) out */
    ck_assert_int_eq(ft_config_place_unchecked(cfg, 0, 0, FT_A), FT_OK);
    ck_assert_int_eq(ft_config_check_exclusion(cfg, &x, &y), FT_ERR_EXCLUSION);
    ck_assert_int_eq(x, 0); /* (0,0) A and its UR (1,1) A */
    ck_assert_int_eq(y, 0);
    ck_assert_ptr_nonnull(ts_invariant_violation(cfg));
    ft_config_free(cfg);
}
END_TEST

/* admissible(s, o, no grain) for every site of a map, as "AB" pairs of 0/1
 * in site order, compared with a table worked out by hand. */
static void check_admissible_table(const ft_config *cfg, const char *expect)
{
    char got[256];
    size_t k = 0;
    for (int32_t y = 0; y < ft_config_height(cfg); y++)
        for (int32_t x = y & 1; x <= 2 * ft_config_width(cfg) - 2; x += 2) {
            got[k++] = (char)('0' + ft_config_admissible(cfg, x, y, FT_A, -1));
            got[k++] = (char)('0' + ft_config_admissible(cfg, x, y, FT_B, -1));
            got[k++] = ' ';
        }
    got[k ? k - 1 : 0] = '\0';
    ck_assert_str_eq(got, expect);
}

START_TEST(R4_admissible_hand_maps)
{
    /* The worked example of spec/MODEL.md.  Site order: (0,0) (2,0) (4,0)
     * (1,1) (3,1) (0,2) (2,2) (4,2).  Occupied sites admit nothing for a new
     * grain.  (1,1): A-axis neighbours (2,2) and (0,0) are A -> A no; B-axis
     * neighbours (0,2) empty, (2,0) A -> B yes.  (0,2): A-axis (1,3) out,
     * (-1,1) out -> yes; B-axis (-1,3) out, (1,1) empty -> yes. */
    ft_config *w = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    check_admissible_table(w, "00 00 00 01 00 11 00 00");
    ft_config_free(w);
    /* L = 3, H = 2:   row 1 " / ."   row 0 ". \ \".
     * (0,0): A: UR (1,1) is A -> 0; B: UL (-1,1), DR (1,-1) out -> 1.
     * (1,1), (2,0), (4,0) occupied.
     * (3,1): A: UR (4,2) out, DL (2,0) is B -> 1; B: UL (2,2) out, DR (4,0)
     * is B -> 0. */
    ft_config *m = ts_rows(3, 2, " / .", ". \\ \\");
    check_admissible_table(m, "01 00 00 00 10");
    ft_config_free(m);
}
END_TEST

START_TEST(R4_admissible_ignores_the_grain_itself)
{
    /* An A at (2,2) asking about its own DL (1,1): the A-axis neighbours of
     * (1,1) are (2,2) - the grain itself, ignored - and (0,0). */
    ft_config *cfg = ts_rows(3, 3, ". / .", " . .", ". . .");
    int64_t g = ft_config_grain_at(cfg, 2, 2);
    ck_assert_int_eq(ft_config_admissible(cfg, 1, 1, FT_A, g), 1);
    ck_assert_int_eq(ft_config_admissible(cfg, 1, 1, FT_A, -1), 0); /* a new grain is blocked */
    ck_assert_int_eq(ft_config_admissible(cfg, 2, 2, FT_A, g), 1);  /* its own site */
    ck_assert_int_eq(ft_config_admissible(cfg, 2, 2, FT_B, g), 1);  /* turning in place */
    ck_assert_int_eq(ft_config_admissible(cfg, 2, 2, FT_A, -1), 0); /* occupied for others */
    ck_assert_int_eq(ft_config_admissible(cfg, 1, 2, FT_A, g), 0);  /* not a site */
    ck_assert_int_eq(ft_config_admissible(cfg, 5, 1, FT_A, g), 0);  /* outside */
    ft_config_free(cfg);
}
END_TEST

START_TEST(R5_ground_state)
{
    static const int32_t sizes[][2] = {{2, 1}, {2, 2}, {3, 3}, {7, 4}, {40, 40}};
    for (size_t k = 0; k < 5; k++) {
        ft_config *cfg = NULL;
        ck_assert_int_eq(ft_config_new_ground(sizes[k][0], sizes[k][1], &cfg), FT_OK);
        ck_assert_uint_eq(ft_config_grain_count(cfg), ft_config_site_count(cfg)); /* density 1 */
        for (int32_t y = 0; y < sizes[k][1]; y++)
            for (int32_t x = y & 1; x <= 2 * sizes[k][0] - 2; x += 2)
                ck_assert_int_eq(ft_config_cell(cfg, x, y), (y & 1) ? FT_CELL_B : FT_CELL_A);
        ck_assert_ptr_null(ts_invariant_violation(cfg)); /* R3 holds */
        ck_assert_uint_eq(ft_config_unstable_count(cfg), 0);
        ft_config_free(cfg);
    }
}
END_TEST

START_TEST(R11a_renumbering_in_site_order)
{
    ft_config *cfg = NULL;
    ck_assert_int_eq(ft_config_new(4, 4, &cfg), FT_OK);
    /* Placed out of site order. */
    ck_assert_int_eq(ft_config_place(cfg, 3, 3, FT_B), FT_OK);
    ck_assert_int_eq(ft_config_place(cfg, 6, 0, FT_A), FT_OK);
    ck_assert_int_eq(ft_config_place(cfg, 1, 1, FT_B), FT_OK);
    ck_assert_int_eq(ft_config_place(cfg, 0, 0, FT_A), FT_OK);
    ft_config_renumber(cfg);
    static const int32_t order[4][3] = {{0, 0, FT_A}, {6, 0, FT_A}, {1, 1, FT_B}, {3, 3, FT_B}};
    for (size_t i = 0; i < 4; i++) {
        ft_grain g = ft_config_grain(cfg, i);
        ck_assert_int_eq(g.x, order[i][0]);
        ck_assert_int_eq(g.y, order[i][1]);
        ck_assert_int_eq(g.o, order[i][2]);
        ck_assert_int_eq(ft_config_grain_at(cfg, g.x, g.y), (int64_t)i);
    }
    ck_assert_ptr_null(ts_invariant_violation(cfg));
    ft_config_free(cfg);
}
END_TEST

START_TEST(R1_mirror_is_an_involution_and_keeps_R3)
{
    ts_rand r = {20261212};
    for (int k = 0; k < 200; k++) {
        uint64_t seed = r.state;
        int32_t L = 2 + (int32_t)ts_below(&r, 9), H = 1 + (int32_t)ts_below(&r, 9);
        ft_config *a = ts_random_config(&r, L, H, ts_unit(&r)), *b = NULL, *c = NULL;
        ck_assert_int_eq(ft_config_mirror(a, &b), FT_OK);
        ck_assert_int_eq(ft_config_mirror(b, &c), FT_OK);
        ck_assert_msg(ts_invariant_violation(b) == NULL, "case seed %llu",
                      (unsigned long long)seed);
        ck_assert_msg(ft_config_equal(a, c), "case seed %llu", (unsigned long long)seed);
        for (size_t i = 0; i < ft_config_grain_count(a); i++) {
            ft_grain g = ft_config_grain(a, i);
            ck_assert_int_eq(ft_config_cell(b, 2 * L - 2 - g.x, g.y),
                             g.o == FT_A ? FT_CELL_B : FT_CELL_A);
        }
        ft_config_free(a);
        ft_config_free(b);
        ft_config_free(c);
    }
}
END_TEST

START_TEST(R2_copy_and_equal)
{
    ft_config *a = ts_rows(3, 3, ". / /", " . \\", "/ / /"), *b = NULL, *c = NULL;
    ck_assert_int_eq(ft_config_copy(a, &b), FT_OK);
    ck_assert(ft_config_equal(a, b));
    c = ts_rows(3, 3, ". / /", " . \\", "\\ / /");
    ck_assert(!ft_config_equal(a, c));
    ft_config_free(c);
    c = ts_rows(3, 2, " . \\", "/ / /");
    ck_assert(!ft_config_equal(a, c));
    ft_config_free(a);
    ft_config_free(b);
    ft_config_free(c);
}
END_TEST

START_TEST(R2_config_check_finds_each_broken_invariant)
{
    /* Corrupt the layout on purpose (tests see model/model_internal.h) and
     * check that every kind of inconsistency is named. */
    const char *why = NULL;
    ft_config *c = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    ck_assert_int_eq(ft_config_check(c, &why), FT_OK);
    ck_assert_ptr_null(why);
    c->grains[0].x = 1; /* (1, 0) is not a site */
    ck_assert_int_eq(ft_config_check(c, &why), FT_ERR_NOT_SITE);
    ck_assert_ptr_nonnull(strstr(why, "R1"));
    ft_config_free(c);
    c = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    c->grains[1] = c->grains[0]; /* two list entries on one site: an overlap */
    ck_assert_int_eq(ft_config_check(c, &why), FT_ERR_OCCUPIED);
    ck_assert_ptr_nonnull(strstr(why, "overlap"));
    ft_config_free(c);
    c = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    c->grain_at[ft_site_index(3, 1, 1)] = 0; /* a site claims a grain that stands elsewhere */
    ck_assert_int_eq(ft_config_check(c, &why), FT_ERR_OCCUPIED);
    c->grain_at[ft_site_index(3, 1, 1)] = 99;
    ck_assert_int_eq(ft_config_check(c, &why), FT_ERR_OCCUPIED);
    ck_assert_ptr_nonnull(strstr(why, "beyond N"));
    ft_config_free(c);
    c = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    /* A at (3,1) under A (4,2), written past the mutators (which check R3
     * in debug builds, below) */
    c->grains[ft_config_grain_at(c, 3, 1)].o = FT_A;
    ck_assert_int_eq(ft_config_check(c, NULL), FT_ERR_EXCLUSION);
    ft_config_free(c);
}
END_TEST

#ifndef NDEBUG
/* Debug builds: the internal mutators check that the grain list and the
 * site map agree and R3 holds around the grain (FT_ASSERT), and stop the
 * process when they do not: a turn that breaks R3 aborts (SIGABRT). */
START_TEST(R3_debug_mutators_check_the_invariants)
{
    ft_config *c = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    ft_config_turn_grain(c, (size_t)ft_config_grain_at(c, 3, 1), FT_A); /* A under A (4,2) */
    ft_config_free(c);                                                  /* not reached */
}
END_TEST

START_TEST(R2_debug_move_onto_an_occupied_site_aborts)
{
    ft_config *c = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    ft_config_move_grain(c, 0, 2, 2); /* (2, 2) holds a grain */
    ft_config_free(c);
}
END_TEST
#endif

int main(void)
{
    Suite *s = suite_create("lattice (R1-R5)");
    TCase *tc = tcase_create("R1-R5");
    tcase_add_test(tc, R1_site_counts_and_rows);
    tcase_add_test(tc, R1_sites_parity_bounds_and_order);
    tcase_add_test(tc, R1_box_limits_and_caps);
    tcase_add_test(tc, R1_mirror_is_an_involution_and_keeps_R3);
    tcase_add_test(tc, R2_one_grain_per_site);
    tcase_add_test(tc, R2_copy_and_equal);
    tcase_add_test(tc, R2_config_check_finds_each_broken_invariant);
    tcase_add_test(tc, R3_exclusion_along_the_axis);
#ifndef NDEBUG
    tcase_add_test_raise_signal(tc, R3_debug_mutators_check_the_invariants, SIGABRT);
    tcase_add_test_raise_signal(tc, R2_debug_move_onto_an_occupied_site_aborts, SIGABRT);
#endif
    tcase_add_test(tc, R4_admissible_hand_maps);
    tcase_add_test(tc, R4_admissible_ignores_the_grain_itself);
    tcase_add_test(tc, R5_ground_state);
    tcase_add_test(tc, R11a_renumbering_in_site_order);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
