/* test_loads.c - R9 (obstacles, stability) and R10 (loads): every case of
 * R9's table on hand-drawn maps, the worked example of spec/MODEL.md, the
 * closed forms of R10 for the ground state, ties, walls, unsupported weight,
 * same-row shares, and an independent evaluator written from the spec text
 * (a 2-D character grid, no library calls) compared bit for bit with the
 * library on random configurations. */
#include "support.h"

#include <math.h>
#include <string.h>

static ft_obstacle obs(const ft_config *c, int32_t x, int32_t y, ft_dir d)
{
    return ft_config_obstacle(c, x, y, d);
}

#define ck_obstacle(cfg_, gx_, gy_, d_, kind_, ox_, oy_)                                           \
    do {                                                                                           \
        ft_obstacle o_ = obs(cfg_, gx_, gy_, d_);                                                  \
        ck_assert_int_eq(o_.kind, kind_);                                                          \
        if (kind_ == FT_OBS_GRAIN) {                                                               \
            ck_assert_int_eq(o_.x, ox_);                                                           \
            ck_assert_int_eq(o_.y, oy_);                                                           \
        }                                                                                          \
    } while (0)

START_TEST(R9_floor_wall_grain_none)
{
    /* Worked example: row 0 on the floor; (4,2) has the right wall at DR;
     * (3,1) rests on two grains. */
    ft_config *w = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    ck_obstacle(w, 0, 0, FT_DL, FT_OBS_FLOOR, 0, 0);
    ck_obstacle(w, 0, 0, FT_DR, FT_OBS_FLOOR, 0, 0); /* floor before wall at y = 0 */
    ck_obstacle(w, 4, 0, FT_DR, FT_OBS_FLOOR, 0, 0);
    ck_obstacle(w, 3, 1, FT_DL, FT_OBS_GRAIN, 2, 0);
    ck_obstacle(w, 3, 1, FT_DR, FT_OBS_GRAIN, 4, 0);
    ck_obstacle(w, 4, 2, FT_DR, FT_OBS_WALL_RIGHT, 0, 0);
    ck_obstacle(w, 4, 2, FT_DL, FT_OBS_GRAIN, 3, 1);
    ck_obstacle(w, 2, 2, FT_DL, FT_OBS_GRAIN, 0, 0); /* the arch of case 5 */
    ck_assert_uint_eq(ft_config_unstable_count(w), 0);
    ft_config_free(w);
    /* Left wall, and NONE: a B at (0,2) over an empty (1,1) that is
     * admissible for B (its B-axis neighbour (2,0) is empty). */
    ft_config *c = ts_rows(3, 3, "\\ . .", " . .", ". . .");
    ck_obstacle(c, 0, 2, FT_DL, FT_OBS_WALL_LEFT, 0, 0);
    ck_obstacle(c, 0, 2, FT_DR, FT_OBS_NONE, 0, 0);
    ck_assert_int_eq(ft_config_stable(c, 0, 2), 0);
    ck_assert_uint_eq(ft_config_unstable_count(c), 1);
    ft_config_free(c);
}
END_TEST

START_TEST(R9_case5_table)
{
    /* A,DL: (x-2, y-2). */
    ft_config *c = ts_rows(3, 3, ". / .", " . .", "/ . .");
    ck_obstacle(c, 2, 2, FT_DL, FT_OBS_GRAIN, 0, 0);
    ft_config_free(c);
    /* A,DR: (x, y-2) if it is A ... */
    c = ts_rows(4, 3, ". / . .", " . . .", ". / . .");
    ck_obstacle(c, 2, 2, FT_DR, FT_OBS_GRAIN, 2, 0);
    ft_config_free(c);
    /* ... the lower one when both qualify ... */
    c = ts_rows(4, 3, ". / / .", " . . .", ". / . .");
    ck_obstacle(c, 2, 2, FT_DR, FT_OBS_GRAIN, 2, 0);
    ft_config_free(c);
    /* ... else (x+2, y), a same-row obstacle (unrelaxed only). */
    c = ts_rows(4, 3, ". / / .", " . . .", ". . . .");
    ck_obstacle(c, 2, 2, FT_DR, FT_OBS_GRAIN, 4, 2);
    ck_obstacle(c, 4, 2, FT_DL, FT_OBS_NONE, 0, 0); /* the blocker is unstable */
    ft_config_free(c);
    /* B,DL: (x, y-2) if it is B, the lower when both, else (x-2, y). */
    c = ts_rows(4, 3, ". \\ . .", " . . .", ". \\ . .");
    ck_obstacle(c, 2, 2, FT_DL, FT_OBS_GRAIN, 2, 0);
    ft_config_free(c);
    c = ts_rows(4, 3, "\\ \\ . .", " . . .", ". \\ . .");
    ck_obstacle(c, 2, 2, FT_DL, FT_OBS_GRAIN, 2, 0);
    ft_config_free(c);
    c = ts_rows(4, 3, "\\ \\ . .", " . . .", ". . . .");
    ck_obstacle(c, 2, 2, FT_DL, FT_OBS_GRAIN, 0, 2);
    ck_obstacle(c, 0, 2, FT_DR, FT_OBS_NONE, 0, 0);
    ft_config_free(c);
    /* B,DR: (x+2, y-2). */
    c = ts_rows(4, 3, ". \\ . .", " . . .", ". . \\ .");
    ck_obstacle(c, 2, 2, FT_DR, FT_OBS_GRAIN, 4, 0);
    ft_config_free(c);
    /* An orientation that does not block leaves NONE: an A at (4,0) does not
     * close (3,1) for a B at (2,2). */
    c = ts_rows(4, 3, ". \\ . .", " . . .", ". . / .");
    ck_obstacle(c, 2, 2, FT_DR, FT_OBS_NONE, 0, 0);
    ft_config_free(c);
}
END_TEST

static ft_loads loads_of(const ft_config *c, double w_c, double q)
{
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, c), FT_OK);
    ft_loads_compute(c, w_c, q, &ld);
    return ld;
}

static double load_at(const ft_config *c, const ft_loads *ld, int32_t x, int32_t y)
{
    ck_assert_int_ge(ft_config_grain_at(c, x, y), 0);
    return ld->load[ft_config_site_index(c, x, y)];
}

START_TEST(R10_worked_example)
{
    ft_config *w = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    /* spec/MODEL.md, "Loads for q = 1/2, w_c = 3". */
    ft_loads ld = loads_of(w, 3.0, 0.5);
    ck_assert(load_at(w, &ld, 2, 2) == 1.0);
    ck_assert(load_at(w, &ld, 4, 2) == 1.0);
    ck_assert(load_at(w, &ld, 3, 1) == 2.5);
    ck_assert(load_at(w, &ld, 0, 0) == 1.5);
    ck_assert(load_at(w, &ld, 2, 0) == 2.25);
    ck_assert(load_at(w, &ld, 4, 0) == 2.25);
    ck_assert(ld.totals.F == 6.0 && ld.totals.WL == 0.0 && ld.totals.WR == 0.0 &&
              ld.totals.U == 0.0);
    ck_assert_uint_eq(ld.totals.n_frozen, 0);
    ft_loads_compute(w, 1.0, 0.5, &ld);
    /* "Loads for q = 1/2, w_c = 1": all frozen by the tie rule. */
    ck_assert(load_at(w, &ld, 3, 1) == 2.0);
    ck_assert(load_at(w, &ld, 0, 0) == 1.5);
    ck_assert(load_at(w, &ld, 2, 0) == 2.0);
    ck_assert(load_at(w, &ld, 4, 0) == 2.0);
    ck_assert(ld.totals.F == 5.5 && ld.totals.WR == 0.5 && ld.totals.WL == 0.0 &&
              ld.totals.U == 0.0);
    ck_assert_uint_eq(ld.totals.n_frozen, 6);
    ck_assert((ld.totals.WL + ld.totals.WR) / 6.0 == 1.0 / 12.0); /* R */
    ft_loads_clear(&ld);
    ft_config_free(w);
}
END_TEST

START_TEST(R10_tie_is_frozen)
{
    ft_config *w = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    ft_loads ld = loads_of(w, 2.5, 0.5);
    size_t s31 = ft_config_site_index(w, 3, 1);
    ck_assert(ld.load[s31] == 2.5);
    ck_assert_int_eq(ld.frozen[s31], 1); /* load == w_c */
    ft_loads_compute(w, nextafter(2.5, INFINITY), 0.5, &ld);
    ck_assert_int_eq(ld.frozen[s31], 0);
    /* w_c = 1: (4,2) has load exactly 1 = w_c, frozen, so its wall carries. */
    ft_loads_compute(w, 1.0, 0.5, &ld);
    ck_assert(ld.totals.WR == 0.5);
    ft_loads_compute(w, nextafter(1.0, INFINITY), 0.5, &ld);
    ck_assert(ld.totals.WR == 0.0);
    ft_loads_clear(&ld);
    ft_config_free(w);
}
END_TEST

START_TEST(R10_unsupported_and_same_row_shares)
{
    /* A lone grain in the air: both obstacles NONE, all to U. */
    ft_config *c = ts_rows(3, 3, ". / .", " . .", ". . .");
    ft_loads ld = loads_of(c, INFINITY, 0.5);
    ck_assert(ld.totals.U == 1.0 && ld.totals.F == 0.0);
    ft_loads_clear(&ld);
    ft_config_free(c);
    /* (2,2) A: DL NONE, DR the same-row A (4,2), which takes all of it.
     * (4,2): DL NONE, DR wall: U (slipping) or WR (frozen). */
    c = ts_rows(3, 3, ". / /", " . .", ". . .");
    ld = loads_of(c, INFINITY, 0.5);
    ck_assert(load_at(c, &ld, 4, 2) == 2.0);
    ck_assert(ld.totals.U == 2.0 && ld.totals.WR == 0.0);
    ft_loads_compute(c, 1.0, 0.5, &ld);
    ck_assert(ld.totals.U == 0.0 && ld.totals.WR == 2.0);
    ft_loads_clear(&ld);
    ft_config_free(c);
    /* B's same-row shares go right to left: (2,2) B gives to (0,2) B. */
    c = ts_rows(4, 3, "\\ \\ . .", " . . .", ". . . .");
    ld = loads_of(c, 1.0, 0.5);
    ck_assert(load_at(c, &ld, 0, 2) == 2.0);
    ck_assert(ld.totals.WL == 2.0 && ld.totals.U == 0.0);
    ft_loads_clear(&ld);
    ft_config_free(c);
}
END_TEST

START_TEST(R10_floor_twice_and_axis_share)
{
    /* A single A grain on the floor with q = 0.75: a = DL floor gets 0.75,
     * b = DR floor gets 0.25; F = 1 in two additions. */
    ft_config *c = ts_rows(2, 1, ". /");
    ft_loads ld = loads_of(c, INFINITY, 0.75);
    ck_assert(ld.totals.F == 1.0);
    ft_loads_clear(&ld);
    ft_config_free(c);
    /* Axis share: a B at (3,1) on A grains (2,0) and (4,0), q = 0.75: the
     * axis direction of B is DR, so (4,0) receives 0.75, (2,0) 0.25. */
    c = ts_rows(3, 2, " . \\", ". / /");
    ld = loads_of(c, INFINITY, 0.75);
    ck_assert(load_at(c, &ld, 4, 0) == 1.75);
    ck_assert(load_at(c, &ld, 2, 0) == 1.25);
    ft_loads_clear(&ld);
    ft_config_free(c);
    /* And for an A at (1,1) on B grains, the axis direction is DL. */
    c = ts_rows(3, 2, " / .", "\\ \\ .");
    ld = loads_of(c, INFINITY, 0.75);
    ck_assert(load_at(c, &ld, 0, 0) == 1.75);
    ck_assert(load_at(c, &ld, 2, 0) == 1.25);
    ft_loads_clear(&ld);
    ft_config_free(c);
}
END_TEST

START_TEST(R10_closed_form_ground_L2_any_q)
{
    /* spec/MODEL.md R10: G(y) = grains in rows y..H-1; (1,y) carries G(y),
     * (0,y) 1 + (1-q) G(y+1), (2,y) 1 + q G(y+1).  For dyadic q the
     * arithmetic is exact; for q = 0.1 the code's 1 + (G - fl(qG)) and the
     * formula's 1 + fl((1-q)G) differ by rounding only: tolerance 4 u G. */
    static const double qs[] = {0.0, 0.25, 0.5, 0.75, 1.0, 0.1};
    for (size_t k = 0; k < 6; k++)
        for (int32_t H = 1; H <= 33; H += 4) {
            ft_config *c = NULL;
            ck_assert_int_eq(ft_config_new_ground(2, H, &c), FT_OK);
            ft_loads ld = loads_of(c, INFINITY, qs[k]);
            for (int32_t y = 0; y < H; y++) {
                /* rows y..H-1: even rows have 2 grains, odd rows 1 */
                double G = 0, G1 = 0;
                for (int32_t r = y; r < H; r++)
                    G += (r & 1) ? 1 : 2;
                for (int32_t r = y + 1; r < H; r++)
                    G1 += (r & 1) ? 1 : 2;
                double tol = qs[k] == 0.1 ? 4 * 0x1p-53 * G : 0.0;
                if (y & 1) {
                    ck_assert_msg(fabs(load_at(c, &ld, 1, y) - G) <= tol, "q %g H %d y %d", qs[k],
                                  H, y);
                } else {
                    ck_assert_msg(fabs(load_at(c, &ld, 0, y) - (1 + (1 - qs[k]) * G1)) <= tol,
                                  "q %g H %d y %d x 0", qs[k], H, y);
                    ck_assert_msg(fabs(load_at(c, &ld, 2, y) - (1 + qs[k] * G1)) <= tol,
                                  "q %g H %d y %d x 2", qs[k], H, y);
                }
            }
            double N = (double)ft_config_grain_count(c);
            ck_assert(fabs(ld.totals.F - N) <=
                      ft_loads_conservation_bound(ft_config_grain_count(c)));
            ck_assert(ld.totals.WL == 0.0 && ld.totals.WR == 0.0 && ld.totals.U == 0.0);
            ck_assert_uint_eq(ld.totals.n_frozen, 0);
            ft_loads_clear(&ld);
            ft_config_free(c);
        }
}
END_TEST

/* spec/MODEL.md R10 closed form for q = 1; for q = 0 the same with x
 * replaced by 2L-2-x. */
static double q1_closed_form(int32_t L, int32_t H, int32_t x, int32_t y)
{
    (void)L;
    if ((y & 1) == 0 && x == 0)
        return 1.0;
    double v = (double)(H - y);
    if (x == 1 || x == 2)
        for (int32_t r = y; r <= H - 2; r++)
            v += (r & 1) ? 1.0 : 0.0;
    return v;
}

START_TEST(R10_closed_form_ground_q1_and_q0)
{
    for (int32_t L = 2; L <= 9; L++)
        for (int32_t H = 1; H <= 20; H += 3) {
            ft_config *c = NULL;
            ck_assert_int_eq(ft_config_new_ground(L, H, &c), FT_OK);
            ft_loads l1 = loads_of(c, INFINITY, 1.0), l0 = loads_of(c, INFINITY, 0.0);
            for (int32_t y = 0; y < H; y++)
                for (int32_t x = y & 1; x <= 2 * L - 2; x += 2) {
                    ck_assert_msg(load_at(c, &l1, x, y) == q1_closed_form(L, H, x, y),
                                  "q=1 L %d H %d (%d,%d): %g", L, H, x, y, load_at(c, &l1, x, y));
                    ck_assert_msg(load_at(c, &l0, x, y) == q1_closed_form(L, H, 2 * L - 2 - x, y),
                                  "q=0 L %d H %d (%d,%d)", L, H, x, y);
                }
            double N = (double)ft_config_grain_count(c);
            ck_assert(l1.totals.F == N && l0.totals.F == N);
            ft_loads_clear(&l1);
            ft_loads_clear(&l0);
            ft_config_free(c);
        }
}
END_TEST

/* True if some grain of c has an arch obstacle (R9 case 5, two rows down or
 * in its own row). */
static int has_arch(const ft_config *c)
{
    for (size_t i = 0; i < ft_config_grain_count(c); i++) {
        ft_grain g = ft_config_grain(c, i);
        for (int d = FT_DL; d <= FT_DR; d++) {
            ft_obstacle o = ft_config_obstacle(c, g.x, g.y, (ft_dir)d);
            if (o.kind == FT_OBS_GRAIN && o.y != g.y - 1)
                return 1;
        }
    }
    return 0;
}

START_TEST(R10_row_sums_on_relaxed_piles)
{
    /* Nothing frozen, relaxed: F = N.  Without arches, row y's loads also
     * sum to the grains in rows y..H-1 (an arch hands weight past a row).
     * q = 1/2 on piles of at most 16 rows and 2^9 grains: every load is a
     * dyadic rational of at most 16 + 9 bits, so binary64 is exact and the
     * sums are compared exactly. */
    ts_rand r = {77};
    int arch_free = 0;
    for (int k = 0; k < 300; k++) {
        uint64_t seed = r.state;
        int32_t L = 2 + (int32_t)ts_below(&r, 15), H = 1 + (int32_t)ts_below(&r, 16);
        ft_config *c = NULL;
        if (k % 3 == 0)
            ck_assert_int_eq(ft_config_new_ground(L, H, &c), FT_OK);
        else
            c = ts_random_relaxed(&r, L, H);
        ft_loads ld = loads_of(c, INFINITY, 0.5);
        ck_assert(ld.totals.F == (double)ft_config_grain_count(c));
        ck_assert(ld.totals.U == 0.0 && ld.totals.WL == 0.0 && ld.totals.WR == 0.0);
        if (!has_arch(c)) {
            arch_free++;
            double above = 0;
            for (int32_t y = H - 1; y >= 0; y--) {
                double sum = 0;
                for (int32_t x = y & 1; x <= 2 * L - 2; x += 2)
                    if (ft_config_grain_at(c, x, y) >= 0) {
                        sum += load_at(c, &ld, x, y);
                        above += 1;
                    }
                ck_assert_msg(sum == above, "case seed %llu row %d: %g vs %g",
                              (unsigned long long)seed, y, sum, above);
            }
        }
        ft_loads_clear(&ld);
        ft_config_free(c);
    }
    ck_assert_int_ge(arch_free, 100); /* the ground states at least */
}
END_TEST

/* ---------------------------------------------------------------------
 * An independent evaluator of R9-R10, written from the spec text on a 2-D
 * grid of characters ('/', '\\', '.', ' ' outside), sharing nothing with
 * src/model/loads.c.  It returns the loads in a grid and the totals. */

#define GMAX 40
typedef struct grid {
    int L, H;
    char c[GMAX][2 * GMAX]; /* c[y][x] */
} grid;

static char at(const grid *g, int x, int y)
{
    if (y < 0 || y >= g->H || x < 0 || x > 2 * g->L - 2 || ((x + y) & 1))
        return ' ';
    return g->c[y][x];
}

/* admissible(T, o, grain at (sx, sy)) for an empty T. */
static int adm(const grid *g, int tx, int ty, char o, int sx, int sy)
{
    if (at(g, tx, ty) != '.')
        return 0;
    int ax1 = o == '/' ? tx + 1 : tx - 1, ay1 = ty + 1; /* UR or UL */
    int ax2 = o == '/' ? tx - 1 : tx + 1, ay2 = ty - 1; /* DL or DR */
    if (!(ax1 == sx && ay1 == sy) && at(g, ax1, ay1) == o)
        return 0;
    if (!(ax2 == sx && ay2 == sy) && at(g, ax2, ay2) == o)
        return 0;
    return 1;
}

enum { K_NONE, K_FLOOR, K_WL, K_WR, K_GRAIN };
typedef struct ob {
    int kind, x, y;
} ob;

static ob obstacle(const grid *g, int x, int y, int dx)
{
    char o = at(g, x, y);
    int tx = x + dx, ty = y - 1;
    if (y == 0)
        return (ob){K_FLOOR, 0, 0};
    if (tx < 0)
        return (ob){K_WL, 0, 0};
    if (tx > 2 * g->L - 2)
        return (ob){K_WR, 0, 0};
    if (at(g, tx, ty) != '.')
        return (ob){K_GRAIN, tx, ty};
    if (adm(g, tx, ty, o, x, y))
        return (ob){K_NONE, 0, 0};
    /* the lower o-axis neighbour of T first */
    int lx = o == '/' ? tx - 1 : tx + 1, ly = ty - 1;
    if (at(g, lx, ly) == o)
        return (ob){K_GRAIN, lx, ly};
    int ux = o == '/' ? tx + 1 : tx - 1, uy = ty + 1;
    return (ob){K_GRAIN, ux, uy};
}

typedef struct spec_loads {
    double load[GMAX][2 * GMAX];
    double F, WL, WR, U;
    size_t frozen;
} spec_loads;

static void spec_give(const grid *g, spec_loads *s, int x, int y, double w_c, double q)
{
    double ld = s->load[y][x];
    int fr = ld >= w_c;
    s->frozen += (size_t)fr;
    char o = at(g, x, y);
    ob a = obstacle(g, x, y, o == '/' ? -1 : +1), b = obstacle(g, x, y, o == '/' ? +1 : -1);
    int ea = a.kind == K_GRAIN || a.kind == K_FLOOR || ((a.kind == K_WL || a.kind == K_WR) && fr);
    int eb = b.kind == K_GRAIN || b.kind == K_FLOOR || ((b.kind == K_WL || b.kind == K_WR) && fr);
    ob to[2];
    double v[2];
    int n = 0;
    if (ea && eb) {
        double sh = q * ld;
        to[0] = a;
        v[0] = sh;
        to[1] = b;
        v[1] = ld - sh;
        n = 2;
    } else if (ea) {
        to[0] = a;
        v[0] = ld;
        n = 1;
    } else if (eb) {
        to[0] = b;
        v[0] = ld;
        n = 1;
    } else {
        s->U += ld;
    }
    for (int k = 0; k < n; k++) {
        switch (to[k].kind) {
        case K_FLOOR: s->F += v[k]; break;
        case K_WL: s->WL += v[k]; break;
        case K_WR: s->WR += v[k]; break;
        default: s->load[to[k].y][to[k].x] += v[k]; break;
        }
    }
}

static void spec_evaluate(const grid *g, double w_c, double q, spec_loads *s)
{
    memset(s, 0, sizeof *s);
    for (int y = 0; y < g->H; y++)
        for (int x = 0; x <= 2 * g->L - 2; x++)
            s->load[y][x] = (at(g, x, y) == '/' || at(g, x, y) == '\\') ? 1.0 : 0.0;
    for (int y = g->H - 1; y >= 0; y--) {
        for (int x = 0; x <= 2 * g->L - 2; x++)
            if (at(g, x, y) == '/')
                spec_give(g, s, x, y, w_c, q);
        for (int x = 2 * g->L - 2; x >= 0; x--)
            if (at(g, x, y) == '\\')
                spec_give(g, s, x, y, w_c, q);
    }
}

static void to_grid(const ft_config *c, grid *g)
{
    memset(g, ' ', sizeof *g);
    g->L = ft_config_width(c);
    g->H = ft_config_height(c);
    for (int32_t y = 0; y < g->H; y++)
        for (int32_t x = y & 1; x <= 2 * g->L - 2; x += 2) {
            ft_cell cell = ft_config_cell(c, x, y);
            g->c[y][x] = cell == FT_CELL_A ? '/' : cell == FT_CELL_B ? '\\' : '.';
        }
}

static int same_bits(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

START_TEST(R10_independent_evaluator_bit_for_bit)
{
    /* Random configurations, relaxed and not, with q and w_c chosen so that
     * rounding and ties occur: q non-dyadic (0.1, 0.3, 0.7) and extreme
     * (0, 2^-1074, 1 - 2^-53, 1), w_c at small integers (exact ties) and
     * near them.  Every load, frozen flag and total must agree bitwise. */
    static const double qs[] = {0.5, 0.1, 0.3, 0.7, 0.0, 0x1p-1074, 1.0 - 0x1p-53, 1.0, 0.75};
    static const double wcs[] = {0.0, 1.0, 1.0 + 0x1p-52, 2.0,   2.5,
                                 3.0, 5.0, 12.0,          1e300, INFINITY};
    ts_rand r = {4242};
    grid g;
    static spec_loads s;
    for (int k = 0; k < 400; k++) {
        uint64_t seed = r.state;
        int32_t L = 2 + (int32_t)ts_below(&r, 15), H = 1 + (int32_t)ts_below(&r, 20);
        ft_config *c = ts_below(&r, 2) ? ts_random_relaxed(&r, L, H)
                                       : ts_random_config(&r, L, H, ts_unit(&r));
        double q = qs[ts_below(&r, 9)], w_c = wcs[ts_below(&r, 10)];
        to_grid(c, &g);
        spec_evaluate(&g, w_c, q, &s);
        ft_loads ld = loads_of(c, w_c, q);
        for (int32_t y = 0; y < H; y++)
            for (int32_t x = y & 1; x <= 2 * L - 2; x += 2)
                if (ft_config_grain_at(c, x, y) >= 0) {
                    size_t si = ft_config_site_index(c, x, y);
                    ck_assert_msg(same_bits(ld.load[si], s.load[y][x]),
                                  "case seed %llu (q %a, w_c %g) load at (%d,%d): %a vs spec %a",
                                  (unsigned long long)seed, q, w_c, x, y, ld.load[si],
                                  s.load[y][x]);
                    ck_assert_int_eq(ld.frozen[si], ld.load[si] >= w_c);
                }
        ck_assert_msg(same_bits(ld.totals.F, s.F) && same_bits(ld.totals.WL, s.WL) &&
                          same_bits(ld.totals.WR, s.WR) && same_bits(ld.totals.U, s.U) &&
                          ld.totals.n_frozen == s.frozen,
                      "case seed %llu totals differ", (unsigned long long)seed);
        ft_loads_clear(&ld);
        ft_config_free(c);
    }
}
END_TEST

START_TEST(R10_conservation_bound_values)
{
    /* 3 N^2 u / (1 - 3 N u): 0 for N = 0; for N = 1600 about 8.5e-10. */
    ck_assert(ft_loads_conservation_bound(0) == 0.0);
    double b = ft_loads_conservation_bound(1600);
    ck_assert(b > 8.5e-10 && b < 8.6e-10);
    ck_assert(ft_loads_conservation_bound(FT_MAX_SITES) < 0.1);
}
END_TEST

/* R10's arguments outside its domain are refused, and told apart from a
 * bad state and from an arithmetic the build does not have; the loads are
 * left as they were.  A run from a configuration that breaks R3 does not
 * start. */
START_TEST(R10_refuses_arguments_outside_its_domain)
{
    ft_config *c = ts_rows(3, 3, ". / /", " . \\", "/ / /");
    ft_loads ld;
    ck_assert_int_eq(ft_loads_init(&ld, c), FT_OK);
    ck_assert_int_eq(ft_loads_compute(c, 12, 0.5, &ld), FT_OK);
    double F = ld.totals.F;
    static const double bad[4][2] = {{-1, 0.5}, {NAN, 0.5}, {12, 1.5}, {12, NAN}};
    for (int k = 0; k < 4; k++) {
        ck_assert_int_eq(ft_loads_compute(c, bad[k][0], bad[k][1], &ld), FT_ERR_RANGE);
        ck_assert_int_eq(
            ft_loads_compute_in(c, bad[k][0], bad[k][1], FT_PRECISION_FLOAT, NULL, &ld),
            FT_ERR_RANGE);
        ck_assert(ld.totals.F == F);
    }
    ck_assert_int_eq(ft_loads_compute_in(c, 12, 0.5, (ft_precision)FT_PRECISION_COUNT, NULL, &ld),
                     FT_ERR_ARG);
    ck_assert_int_eq(ft_loads_compute_in(c, 12, 0.5, FT_PRECISION_EXACT, NULL, &ld),
                     FT_ERR_UNSUPPORTED);
    ft_params p;
    ft_params_init(&p);
    p.engine = (ft_engine)FT_ENGINE_COUNT;
    ck_assert_int_eq(ft_sim_loads_of(&p, NULL, c, &ld), FT_ERR_ARG);
    p.engine = FT_ENGINE_REF;
    p.q = -0.5;
    ck_assert_int_eq(ft_sim_loads_of(&p, NULL, c, &ld), FT_ERR_RANGE);
    ck_assert(ld.totals.F == F);
    /* R3 broken (built past the checks): no run starts from it */
    ft_config *r3 = NULL;
    ck_assert_int_eq(ft_config_new(3, 3, &r3), FT_OK);
    ck_assert_int_eq(ft_config_place_unchecked(r3, 0, 0, FT_A), FT_OK);
    ck_assert_int_eq(ft_config_place_unchecked(r3, 1, 1, FT_A), FT_OK); /* A above A: R3 */
    ft_params_init(&p);
    p.init = FT_INIT_MAP;
    ft_sim *sim = NULL;
    for (int e = 0; e < 2; e++) {
        p.engine = e ? FT_ENGINE_FAST : FT_ENGINE_REF;
        ck_assert_int_eq(ft_sim_new(&p, r3, NULL, &sim), FT_ERR_EXCLUSION);
        ck_assert_ptr_null(sim);
    }
    ft_config_free(r3);
    ft_loads_clear(&ld);
    ft_config_free(c);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("loads (R9-R10)");
    TCase *tc = tcase_create("R9-R10");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, R9_floor_wall_grain_none);
    tcase_add_test(tc, R9_case5_table);
    tcase_add_test(tc, R10_worked_example);
    tcase_add_test(tc, R10_tie_is_frozen);
    tcase_add_test(tc, R10_unsupported_and_same_row_shares);
    tcase_add_test(tc, R10_floor_twice_and_axis_share);
    tcase_add_test(tc, R10_closed_form_ground_L2_any_q);
    tcase_add_test(tc, R10_closed_form_ground_q1_and_q0);
    tcase_add_test(tc, R10_row_sums_on_relaxed_piles);
    tcase_add_test(tc, R10_independent_evaluator_bit_for_bit);
    tcase_add_test(tc, R10_conservation_bound_values);
    tcase_add_test(tc, R10_refuses_arguments_outside_its_domain);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
