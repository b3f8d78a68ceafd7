/* bench.c - the benchmark of `make bench` (README): speed against accuracy,
 * measured in one run on this machine, printed as one Markdown report.
 *
 *   frictris_bench [--quick]
 *
 * Every timing is taken in a child process of its own (fork), after a
 * warm-up, so that its peak memory (getrusage's ru_maxrss of that child) is
 * its own and one measurement cannot disturb the next; ratios compare
 * measurements of the same run.  Nothing here asserts a speed: the goals of
 * the report's summary are printed as met or missed, with the measured
 * counts that explain a miss.  --quick (ctest label `bench`) runs the same
 * code on small boxes so that the benchmark cannot rot; its numbers mean
 * nothing.
 *
 * Sections: 1. taps per second and ns per grain-tap, reference and fast
 * engines, schedule = tap and move, L = H from 20 to 1000; 2. what the work
 * a scene does not ask for would cost (loads, mu, the map); 3. the
 * precision modes (spec/MODEL.md R15): time per load pass and errors
 * against exact arithmetic on deep piles; 4. the counts behind schedule =
 * move's cost; 5. the work and time per grain-tap by box size; 6. a
 * checkpoint's size and the time to write one (spec/FORMATS.md section 11),
 * against the taps between two. */
#define _DEFAULT_SOURCE   /* wait4: a child's own peak memory */
#define _XOPEN_SOURCE 700 /* nftw */
#include "frictris/frictris.h"
#include "model/engine_fast.h"
#include "model/model_internal.h"
#include "model/precision.h"
#include "model/rng_internal.h"

#include <ftw.h>
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what)
{
    fprintf(stderr, "frictris_bench: %s\n", what);
    exit(2);
}

/* ---------------------------------------------------- measurements */

typedef struct run_spec {
    int32_t L;
    double w_c;
    ft_engine engine;
    ft_schedule schedule;
    unsigned record;
    uint64_t warm, taps; /* warm-up taps (fast engine, untimed), timed taps */
    uint64_t reps;       /* the timed taps are repeated from the same pile */
} run_spec;

typedef struct run_result {
    int ok;
    double seconds; /* the timed taps */
    double grains;  /* N during the timed taps */
    double rss_kib; /* the child's peak resident memory */
    double build_seconds;
} run_result;

/* The warmed-up configuration: rain, then `warm` taps of the fast engine
 * (the engines agree bit for bit, so either would do). */
static ft_config *warmed(const run_spec *rs)
{
    ft_params sc;
    ft_params_init(&sc);
    sc.width = sc.height = rs->L;
    sc.w_c = rs->w_c;
    sc.engine = FT_ENGINE_FAST;
    sc.record = FT_REC_RHO;
    ft_sim *sim = NULL;
    if (ft_sim_new(&sc, NULL, NULL, &sim) != FT_OK)
        die("cannot build the pile");
    for (uint64_t t = 0; t < rs->warm; t++)
        ft_sim_tap(sim);
    ft_config *cfg = NULL;
    if (ft_config_copy(ft_sim_config(sim), &cfg) != FT_OK)
        die("out of memory");
    ft_sim_free(sim);
    return cfg;
}

/* In the child: the timed taps of rs from the warmed pile. */
static run_result child_run(const run_spec *rs)
{
    run_result r = {0, 0, 0, 0, 0};
    ft_config *cfg = warmed(rs);
    ft_params sc;
    ft_params_init(&sc);
    sc.width = sc.height = rs->L;
    sc.w_c = rs->w_c;
    sc.engine = rs->engine;
    sc.schedule = rs->schedule;
    sc.record = rs->record;
    sc.init = FT_INIT_MAP;
    /* every repetition times the same taps (taps warm + 1 ... warm + taps
     * of the pile), so that every box is timed at the same age: young
     * piles move more than old ones */
    for (uint64_t k = 0; k < rs->reps; k++) {
        ft_sim *sim = NULL;
        double t0 = now();
        if (ft_sim_new(&sc, cfg, NULL, &sim) != FT_OK)
            die("cannot start the run");
        r.build_seconds += now() - t0;
        r.grains = (double)ft_sim_observe(sim)->N;
        t0 = now();
        for (uint64_t t = 0; t < rs->taps; t++)
            ft_sim_tap(sim);
        r.seconds += now() - t0;
        ft_sim_free(sim);
    }
    ft_config_free(cfg);
    r.ok = 1;
    return r;
}

/* Runs fn(arg) in a child; its result comes back through a pipe and its
 * peak memory with it: the child's peak resident set (VmHWM of
 * /proc/self/status) is reset when it starts (writing 5 to
 * /proc/self/clear_refs), and what it held then is taken off, so that the
 * pages it shares with this process do not count; the free memory it
 * inherits is returned first (malloc_trim), or its allocations would reuse
 * pages already counted.  Where /proc cannot do that, wait4's ru_maxrss,
 * which counts them. */
typedef run_result (*child_fn)(const void *arg);

/* A field of /proc/self/status in KiB, or -1. */
static double status_kib(const char *field)
{
    FILE *f = fopen("/proc/self/status", "r");
    if (f == NULL)
        return -1;
    char line[256];
    double v = -1;
    size_t n = strlen(field);
    while (fgets(line, sizeof line, f) != NULL)
        if (strncmp(line, field, n) == 0 && line[n] == ':') {
            v = strtod(line + n + 1, NULL);
            break;
        }
    fclose(f);
    return v;
}

/* Resets the peak resident set: the resident set now, or -1. */
static double reset_peak(void)
{
    FILE *f = fopen("/proc/self/clear_refs", "w");
    if (f == NULL)
        return -1;
    int ok = fputs("5", f) >= 0;
    ok = fclose(f) == 0 && ok;
    return ok ? status_kib("VmRSS") : -1;
}

static run_result in_child(child_fn fn, const void *arg)
{
    int fd[2];
    if (pipe(fd) != 0)
        die("pipe");
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0)
        die("fork");
    if (pid == 0) {
        close(fd[0]);
        malloc_trim(0); /* the free memory this process kept goes back first, so that
                           the child's allocations are pages of its own */
        double start = reset_peak();
        run_result r = fn(arg);
        double peak = start >= 0 ? status_kib("VmHWM") : -1;
        r.rss_kib = peak >= 0 ? peak - start : -1;
        ssize_t w = write(fd[1], &r, sizeof r);
        _exit(w == (ssize_t)sizeof r ? 0 : 1);
    }
    close(fd[1]);
    run_result r = {0, 0, 0, 0, 0};
    ssize_t got = read(fd[0], &r, sizeof r);
    close(fd[0]);
    int status = 0;
    struct rusage ru;
    if (wait4(pid, &status, 0, &ru) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0 ||
        got != (ssize_t)sizeof r)
        die("a measurement failed");
    if (r.rss_kib < 0)
        r.rss_kib = (double)ru.ru_maxrss;
    return r;
}

static run_result run_fn(const void *arg) { return child_run(arg); }

static run_result baseline_fn(const void *arg)
{
    (void)arg;
    run_result r = {1, 0, 0, 0, 0};
    return r;
}

/* ------------------------------------------------------- section 1 */

typedef struct row {
    int32_t L;
    double n;
    double ns[2][2]; /* [engine][schedule] ns per grain-tap; NAN: not run */
    double tps[2][2];
    double mem[2]; /* bytes per grain, schedule = tap, per engine */
} row;

static double baseline_kib;

/* The timed window: taps WARM + 1 ... WARM + WINDOW of a rained pile. */
#define WARM 10u
#define WINDOW 2u

/* Grain-taps per measurement: about a second of the fast engine's taps
 * (a tenth of a second is within this machine's noise), less for the
 * reference path, which is slower. */
static double grain_taps_budget(int quick, ft_engine engine)
{
    return quick ? 2e4 : engine == FT_ENGINE_FAST ? 2e7 : 5e6;
}

static void measure_row(row *rw, int32_t L, int quick)
{
    rw->L = L;
    for (int e = 0; e < 2; e++)
        for (int s = 0; s < 2; s++)
            rw->ns[e][s] = rw->tps[e][s] = NAN;
    double n_est = 0.78 * (double)L * (double)L; /* a rained box is about 3/4 full */
    for (int e = 0; e < 2; e++)
        for (int s = 0; s < 2; s++) {
            /* schedule = move costs about (changes per tap) x N per tap on
             * the reference path: it is measured up to L = 200 only (400
             * with --quick never arises) */
            if (e == FT_ENGINE_REF && s == FT_SCHEDULE_MOVE && L > 200)
                continue;
            double budget = grain_taps_budget(quick, (ft_engine)e);
            if (s == FT_SCHEDULE_MOVE)
                budget /= e == FT_ENGINE_REF ? 0.002 * n_est : 20; /* fewer taps: they cost more */
            uint64_t reps = (uint64_t)ceil(budget / (WINDOW * n_est));
            run_spec rs = {L,          0.45 * L,         (ft_engine)e, (ft_schedule)s,
                           FT_REC_ALL, quick ? 3 : WARM, WINDOW,       reps};
            /* schedule = tap: the best of 3 (noise only ever adds time);
             * schedule = move, slower, once */
            int best_of = quick || s == FT_SCHEDULE_MOVE ? 1 : 3;
            run_result r = in_child(run_fn, &rs);
            for (int k = 1; k < best_of; k++) {
                run_result again = in_child(run_fn, &rs);
                if (again.seconds < r.seconds)
                    r = again;
            }
            rw->n = r.grains;
            uint64_t taps = WINDOW * reps;
            rw->ns[e][s] = 1e9 * r.seconds / ((double)taps * r.grains);
            rw->tps[e][s] = (double)taps / r.seconds;
            if (s == FT_SCHEDULE_TAP)
                rw->mem[e] = 1024.0 * (r.rss_kib - baseline_kib) / r.grains;
            fprintf(stderr, "  L %d %s %s: %llu taps, %.3f s\n", (int)L, e ? "fast" : "ref",
                    s ? "move" : "tap", (unsigned long long)taps, r.seconds);
        }
}

static void print_cell(double v, const char *fmt)
{
    if (isnan(v))
        printf(" n/a |");
    else {
        printf(" ");
        printf(fmt, v);
        printf(" |");
    }
}

/* R1: the sites of an L x H box. */
static size_t sites_of(int32_t L, int32_t H)
{
    size_t sites = 0;
    if (ft_config_check_box(L, H, &sites) != FT_OK)
        die("not a box");
    return sites;
}

/* ------------------------------------------------------- section 2 */

typedef struct skip_spec {
    ft_engine engine;
    unsigned record;
    double w_c;
} skip_spec;

static double skip_ns(int32_t L, ft_engine e, double w_c, unsigned record, int quick)
{
    double n_est = 0.78 * (double)L * (double)L;
    uint64_t reps = (uint64_t)ceil(grain_taps_budget(quick, e) / (WINDOW * n_est));
    run_spec rs = {L, w_c, e, FT_SCHEDULE_TAP, record, quick ? 3 : WARM, WINDOW, reps};
    run_result r = in_child(run_fn, &rs);
    for (int k = 1; k < (quick ? 1 : 3); k++) { /* the best of 3, as in section 1 */
        run_result again = in_child(run_fn, &rs);
        if (again.seconds < r.seconds)
            r = again;
    }
    return 1e9 * r.seconds / ((double)(rs.taps * rs.reps) * r.grains);
}

/* ------------------------------------------------------- section 3 */

static ft_config *rain(int32_t L, int32_t H)
{
    ft_config *cfg = NULL;
    ft_rng *r = NULL;
    if (ft_config_new(L, H, &cfg) != FT_OK || ft_rng_new(1, &r) != FT_OK ||
        ft_deposit_rain(cfg, FT_NO_CAP, r, NULL, NULL) != FT_OK)
        die("cannot rain");
    ft_rng_free(r);
    return cfg;
}

static double pass_ms(const ft_config *cfg, double w_c, double q, ft_precision p, int quick)
{
    ft_precision_work *w = NULL;
    ft_loads ld;
    if (ft_precision_work_new(cfg, p, ft_exact_backend(), &w) != FT_OK ||
        ft_loads_init(&ld, cfg) != FT_OK)
        die("out of memory");
    int reps = 0;
    double t0 = now(), t = 0;
    do { /* at least 0.2 s (0.02 with --quick) of passes */
        ft_precision_work_compute(w, cfg, w_c, q, &ld);
        reps++;
        t = now() - t0;
    } while (t < (quick ? 0.02 : 0.2));
    ft_loads_clear(&ld);
    ft_precision_work_free(w);
    return 1e3 * t / reps;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median exact load of cfg's grains, rounded to the nearest binary64:
 * a tie with a grain's load, or within half an ulp of one. */
static double median_exact_load(const ft_config *cfg, double q)
{
    ft_loads ld;
    if (ft_loads_init(&ld, cfg) != FT_OK ||
        ft_loads_compute_in(cfg, INFINITY, q, FT_PRECISION_EXACT, ft_exact_backend(), &ld) != FT_OK)
        die("out of memory");
    double *v = malloc((cfg->n ? cfg->n : 1) * sizeof *v);
    if (v == NULL)
        die("out of memory");
    size_t k = 0;
    for (size_t s = 0; s < ld.n_sites; s++)
        if (cfg->grain_at[s] >= 0)
            v[k++] = ld.load[s];
    qsort(v, k, sizeof *v, by_value);
    double m = v[k / 2];
    free(v);
    ft_loads_clear(&ld);
    return m;
}

/* ------------------------------------------------------- section 4 */

/* One tap of the bare fast engine, its counts unused. */
static void bare_tap(ft_fast *f, const ft_fast_params *p)
{
    size_t in_region = 0, moved = 0;
    ft_fast_tap(f, p, &in_region, &moved);
}

/* The bare fast engine on the rain of seed 1 in an L x L box, after `warm`
 * taps with the parameters p. */
static ft_fast *warmed_fast(int32_t L, const ft_fast_params *p, unsigned warm)
{
    ft_fast *f = NULL;
    if (ft_fast_new(L, L, 1, &f) != FT_OK || ft_fast_rain(f, FT_NO_CAP, FT_RAIN_FULL) != FT_OK)
        die("cannot rain");
    ft_fast_clear_candidates(f);
    for (unsigned t = 0; t < warm; t++)
        bare_tap(f, p);
    return f;
}

typedef struct move_counts {
    double changes_per_tap, updates_per_change, grains, ns_tap, ns_move;
} move_counts;

static move_counts count_move(int32_t L, int quick)
{
    move_counts mc = {0, 0, 0, 0, 0};
    ft_fast_params p = {0.45 * L, 0.5, 0.5, false, true, false};
    int taps = quick ? 2 : 20;
    ft_fast *f = warmed_fast(L, &p, quick ? 2u : 10u);
    double t0 = now();
    for (int t = 0; t < taps; t++)
        bare_tap(f, &p);
    mc.ns_tap = (now() - t0) / taps;
    p.move_schedule = true;
    if (ft_fast_keep_links(f) != FT_OK)
        die("out of memory");
    ft_fast_stats before = ft_fast_get_stats(f);
    t0 = now();
    for (int t = 0; t < taps; t++)
        bare_tap(f, &p);
    mc.ns_move = (now() - t0) / taps;
    ft_fast_stats after = ft_fast_get_stats(f);
    mc.grains = (double)ft_fast_count(f);
    mc.changes_per_tap = (double)(after.changes - before.changes) / taps;
    mc.updates_per_change = (double)(after.load_updates - before.load_updates) /
                            (double)(after.changes - before.changes);
    ft_fast_free(f);
    return mc;
}

/* ------------------------------------------------------- section 5 */

/* The bare fast engine (no observations), schedule = tap, taps WARM + 1 ...
 * WARM + WINDOW of the rain of seed 1, repeated from the same rain up to
 * the budget: the work per grain-tap (changing steps, one-site falls) and
 * its time. */
typedef struct size_work {
    double grains, changes, falls, ns;
    double raws;     /* raw outputs per grain-tap */
    double floor_ns; /* the same draws alone, per grain-tap (floor_of) */
    double events;   /* excitation steps and one-site falls per grain-tap */
} size_work;

/* The floor of a tap: the draws it makes and nothing else - for each of the
 * N steps I(N) (the engine's divisor), u1, u2, u3, then coins up to the
 * tap's count of raw outputs - through the engine's generator (the block
 * of rng_internal.h), `taps` times; seconds.  The sink keeps the draws from
 * being optimised away. */
static volatile double floor_sink;

static double floor_of(size_t n, double raws_per_tap, uint64_t taps)
{
    ft_rng *r = NULL;
    if (ft_rng_new(1, &r) != FT_OK || n == 0)
        die("cannot make the floor's stream");
    ft_index_divisor d = ft_index_divisor_of((uint32_t)n);
    double acc = 0;
    uint64_t picks = 0;
    double t0 = now();
    for (uint64_t t = 0; t < taps; t++) {
        uint64_t r0 = ft_rng_count(r);
        for (size_t k = 0; k < n; k++) {
            picks += ft_rng_index_quiet_d(r, &d);
            acc += ft_rng_uniform_quiet(r) + ft_rng_uniform_quiet(r) + ft_rng_uniform_quiet(r);
        }
        while ((double)(ft_rng_count(r) - r0) < raws_per_tap)
            picks += (uint64_t)ft_rng_coin_quiet(r);
    }
    double seconds = now() - t0;
    floor_sink = acc + (double)picks;
    ft_rng_free(r);
    return seconds;
}

static size_work work_of_size(int32_t L, int quick)
{
    size_work w = {0, 0, 0, 0, 0, 0, 0};
    double n_est = 0.78 * (double)L * (double)L, seconds = 0;
    uint64_t reps = (uint64_t)ceil(grain_taps_budget(quick, FT_ENGINE_FAST) / (WINDOW * n_est));
    ft_fast_stats d = {0, 0, 0, 0};
    uint64_t raws = 0;
    for (uint64_t r = 0; r < reps; r++) {
        ft_fast_params p = {0.45 * L, 0.5, 0.5, false, false, false};
        ft_fast *f = warmed_fast(L, &p, quick ? 3u : WARM);
        ft_fast_stats a = ft_fast_get_stats(f);
        uint64_t r0 = ft_rng_count(f->rng);
        double t0 = now();
        for (unsigned t = 0; t < WINDOW; t++)
            bare_tap(f, &p);
        seconds += now() - t0;
        raws += ft_rng_count(f->rng) - r0;
        ft_fast_stats b = ft_fast_get_stats(f);
        d.changes += b.changes - a.changes;
        d.fall_steps += b.fall_steps - a.fall_steps;
        w.grains = (double)ft_fast_count(f);
        ft_fast_free(f);
    }
    double gt = (double)(reps * WINDOW) * w.grains;
    w.changes = (double)d.changes / gt;
    w.falls = (double)d.fall_steps / gt;
    w.ns = 1e9 * seconds / gt;
    w.raws = (double)raws / gt;
    w.events = 1.0 + w.falls;
    /* the floor of the same taps: the best of 3 (noise only adds time) */
    double fl = INFINITY;
    for (int k = 0; k < 3; k++)
        fl = fmin(fl, floor_of((size_t)w.grains, w.raws * w.grains, reps * WINDOW));
    w.floor_ns = 1e9 * fl / gt;
    return w;
}

/* ------------------------------------------------------- section 7 */

/* The old pile: L x L, taps 1 ... warm of the bare engine (rain of seed 1,
 * schedule = tap, w_c = 0.45 L), then `taps` more timed with their floor.
 * A late pile changes slowly, so consecutive taps stand for one another. */
typedef struct late_work {
    double grains, ns, floor_ns, events;
} late_work;

static late_work late_of(int32_t L, unsigned warm, int quick)
{
    late_work lw = {0, 0, 0, 0};
    ft_fast_params p = {0.45 * L, 0.5, 0.5, false, false, false};
    ft_fast *f = warmed_fast(L, &p, warm);
    lw.grains = (double)ft_fast_count(f);
    uint64_t taps = (uint64_t)ceil(grain_taps_budget(quick, FT_ENGINE_FAST) / lw.grains);
    ft_fast_stats a = ft_fast_get_stats(f);
    uint64_t r0 = ft_rng_count(f->rng);
    double t0 = now();
    for (uint64_t t = 0; t < taps; t++)
        bare_tap(f, &p);
    double seconds = now() - t0;
    ft_fast_stats b = ft_fast_get_stats(f);
    double gt = (double)taps * lw.grains;
    double raws = (double)(ft_rng_count(f->rng) - r0) / (double)taps;
    lw.ns = 1e9 * seconds / gt;
    lw.events = 1.0 + (double)(b.fall_steps - a.fall_steps) / gt;
    double fl = INFINITY;
    for (int k = 0; k < 3; k++)
        fl = fmin(fl, floor_of((size_t)lw.grains, raws, taps));
    lw.floor_ns = 1e9 * fl / gt;
    ft_fast_free(f);
    return lw;
}

/* Where a tap's time goes, on the bare engine (schedule = tap, w_c = 0.45
 * L) from tap warm + 1, each part timed apart, in ns per grain-tap: the
 * full load pass (R10: the loads alone, no links) as the taps make it; the
 * rest of R11(a)-(b) (numbering, the frozen flags of the tap); the N
 * excitation steps (R11(c), through ft_fast_tap_step: a call each, which
 * ft_fast_tap inlines); the relaxation and mu's counts (R11(d)).  And the
 * pass repeated on one pile (`again`): the same work on the same memory,
 * whose branches the processor learns, so that the difference is what the
 * pass's mispredicted branches cost. */
typedef struct phases {
    double pass, begin, steps, end, again;
    double falls; /* one-site falls per grain-tap of these taps */
} phases;

static phases phases_of(int32_t L, unsigned warm, int quick)
{
    phases ph = {0, 0, 0, 0, 0, 0};
    ft_fast_params p = {0.45 * L, 0.5, 0.5, false, false, false};
    ft_fast *f = warmed_fast(L, &p, warm);
    uint64_t falls0 = ft_fast_get_stats(f).fall_steps;
    uint64_t taps = (uint64_t)ceil(grain_taps_budget(quick, FT_ENGINE_FAST) / 4 /
                                   (double)ft_fast_count(f));
    double gt = 0;
    for (uint64_t t = 0; t < taps; t++) {
        double t0 = now();
        ft_fast_compute_loads(f, p.w_c, p.q);
        double t1 = now();
        size_t n = ft_fast_tap_begin(f, &p); /* finds its loads made */
        double t2 = now();
        for (size_t k = 0; k < n; k++)
            (void)ft_fast_tap_step(f);
        double t3 = now();
        size_t in_region = 0, moved = 0;
        ft_fast_tap_end(f, &in_region, &moved);
        double t4 = now();
        ph.pass += t1 - t0;
        ph.begin += t2 - t1;
        ph.steps += t3 - t2;
        ph.end += t4 - t3;
        gt += (double)n;
    }
    int passes = 0;
    double t0 = now(), t = 0;
    do {
        ft_fast_compute_loads(f, p.w_c, p.q);
        passes++;
        t = now() - t0;
    } while (t < (quick ? 0.02 : 0.2));
    ph.again = 1e9 * t / passes / (double)ft_fast_count(f);
    ph.falls = (double)(ft_fast_get_stats(f).fall_steps - falls0) / gt;
    ph.pass *= 1e9 / gt;
    ph.begin *= 1e9 / gt;
    ph.steps *= 1e9 / gt;
    ph.end *= 1e9 / gt;
    ft_fast_free(f);
    return ph;
}

/* The rain of seed 1 in an L x H box with the bare engine (R8): seconds,
 * grains and one-site falls, in a child of its own (its memory too). */
typedef struct rain_spec {
    int32_t L, H;
} rain_spec;

static run_result rain_fn(const void *arg)
{
    const rain_spec *rs = arg;
    run_result r = {0, 0, 0, 0, 0};
    ft_fast *f = NULL;
    double t0 = now();
    if (ft_fast_new(rs->L, rs->H, 1, &f) != FT_OK ||
        ft_fast_rain(f, FT_NO_CAP, FT_RAIN_FULL) != FT_OK)
        die("cannot rain");
    r.seconds = now() - t0;
    r.grains = (double)ft_fast_count(f);
    r.build_seconds = (double)ft_fast_get_stats(f).rain_steps; /* the falls, carried back */
    ft_fast_free(f);
    r.ok = 1;
    return r;
}

/* A run as `frictris run` makes it, in a child of its own: ft_sim_new
 * (rain, w_c = 0.45 L, schedule = tap, every observable recorded) and two
 * taps, nothing else alive; its peak memory is the run's. */
typedef struct mem_spec {
    int32_t L;
    ft_engine engine;
} mem_spec;

static run_result mem_fn(const void *arg)
{
    const mem_spec *ms = arg;
    run_result r = {0, 0, 0, 0, 0};
    ft_params sc;
    ft_params_init(&sc);
    sc.width = sc.height = ms->L;
    sc.w_c = 0.45 * ms->L;
    sc.engine = ms->engine;
    sc.record = FT_REC_ALL;
    ft_sim *sim = NULL;
    if (ft_sim_new(&sc, NULL, NULL, &sim) != FT_OK)
        die("cannot start the run");
    for (int t = 0; t < 2; t++)
        ft_sim_tap(sim);
    r.grains = (double)ft_sim_observe(sim)->N;
    ft_sim_free(sim);
    r.ok = 1;
    return r;
}

/* ------------------------------------------------------- section 8 */

/* `PROGRAM sweep FILE --out DIR -j J`, quietly; its wall time. */
static double sweep_seconds(const char *program, const char *file, const char *out, int j)
{
    char jobs[16];
    snprintf(jobs, sizeof jobs, "%d", j);
    fflush(stdout);
    double t0 = now();
    pid_t pid = fork();
    if (pid < 0)
        die("fork");
    if (pid == 0) {
        FILE *dn = freopen("/dev/null", "w", stdout);
        dn = dn != NULL ? freopen("/dev/null", "w", stderr) : dn;
        if (dn != NULL)
            execl(program, program, "sweep", file, "--out", out, "-j", jobs, (char *)NULL);
        _exit(127);
    }
    int status = 0;
    if (waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        die("a sweep failed (is --program the frictris program?)");
    return now() - t0;
}

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path);
}

/* The quick preset's L = 20 box sweep (the grid of tests/data/cluster/
 * quick-L20.sweep without its checkpoints: 36 runs of 5000 taps; 200 with
 * --quick) with -j 1 and -j 2, the best of 2 each; *runs the sweep's runs. */
static void sweep_speedup(const char *program, int quick, double *j1, double *j2, int *runs)
{
    char dir[] = "/tmp/frictris-bench-sweep.XXXXXX";
    if (mkdtemp(dir) == NULL)
        die("cannot make a temporary folder");
    char scene[64], file[64], out[64];
    snprintf(scene, sizeof scene, "%s/base.scene", dir);
    snprintf(file, sizeof file, "%s/quick.sweep", dir);
    FILE *f = fopen(scene, "w");
    if (f == NULL || fputs("engine = fast\n", f) < 0 || fclose(f) != 0)
        die("cannot write the sweep's scene");
    f = fopen(file, "w");
    if (f == NULL ||
        fprintf(f,
                "scene = base.scene\nwidth = 20\nheight = @width\n"
                "w_c = 1 2 4 6 8 10 12 16 20 30 60 inf\ntaps = %d\nseeds = 3\n",
                quick ? 200 : 5000) < 0 ||
        fclose(f) != 0)
        die("cannot write the sweep file");
    *runs = 36;
    *j1 = *j2 = INFINITY;
    for (int k = 0; k < 2; k++)
        for (int j = 1; j <= 2; j++) {
            snprintf(out, sizeof out, "%s/out", dir);
            double t = sweep_seconds(program, file, out, j);
            if (nftw(out, remove_entry, 8, FTW_DEPTH | FTW_PHYS) != 0)
                die("cannot remove a sweep's folder");
            double *best = j == 1 ? j1 : j2;
            *best = fmin(*best, t);
        }
    if (nftw(dir, remove_entry, 8, FTW_DEPTH | FTW_PHYS) != 0)
        die("cannot remove the sweep's temporary folder");
}

/* -------------------------------------------------------------- main */

/* A checkpoint of the rain of seed 1 at L = H = L, written as the program
 * writes one (text, fsync, rename), and 100 taps timed on the same pile. */
typedef struct checkpoint_cost {
    int32_t L;
    size_t grains;
    double bytes, write_s, taps_s;
} checkpoint_cost;

static checkpoint_cost checkpoint_of(int32_t L, int quick)
{
    ft_params p;
    ft_params_init(&p);
    p.width = p.height = L;
    p.engine = FT_ENGINE_FAST;
    p.taps = 200;
    ft_sim *sim = NULL;
    if (ft_sim_new(&p, NULL, NULL, &sim) != FT_OK)
        die("out of memory");
    checkpoint_cost c = {L, ft_sim_observe(sim)->N, 0, INFINITY, 0};
    ft_checkpoint ck;
    ft_checkpoint_init(&ck);
    static char scene[] = "width = 100\nheight = 100\nengine = fast\n";
    ck.scene_text = scene;
    char path[] = "/tmp/frictris-bench-ckpt.XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0)
        die("cannot create a temporary file");
    close(fd);
    char tmp[sizeof path + 4];
    snprintf(tmp, sizeof tmp, "%s.new", path);
    for (int k = 0; k < (quick ? 1 : 5); k++) {
        double t0 = now();
        ft_checkpoint_of_sim(&ck, sim);
        ck.cfg = (ft_config *)ft_sim_config(sim);
        FILE *f = fopen(tmp, "wb");
        if (f == NULL || ft_checkpoint_write(&ck, f) != FT_OK || fflush(f) != 0 ||
            fsync(fileno(f)) != 0)
            die("cannot write a checkpoint");
        c.bytes = (double)ftell(f);
        fclose(f);
        if (rename(tmp, path) != 0)
            die("cannot rename a checkpoint");
        c.write_s = fmin(c.write_s, now() - t0);
    }
    unlink(path);
    double t0 = now();
    for (int t = 0; t < 100; t++)
        ft_sim_tap(sim);
    c.taps_s = now() - t0;
    ft_sim_free(sim);
    return c;
}

int main(int argc, char **argv)
{
    int quick = 0;
    const char *program = NULL; /* the frictris program, for section 8 */
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--quick") == 0 && !quick)
            quick = 1;
        else if (strcmp(argv[a], "--program") == 0 && a + 1 < argc && program == NULL)
            program = argv[++a];
        else {
            fprintf(stderr, "usage: frictris_bench [--quick] [--program FRICTRIS]\n");
            return 2;
        }
    }
    static const int32_t full_sizes[] = {20, 40, 100, 200, 400, 1000};
    static const int32_t quick_sizes[] = {20, 40};
    const int32_t *sizes = quick ? quick_sizes : full_sizes;
    size_t n_sizes = quick ? 2 : 6;

    char date[64];
    time_t tt = time(NULL);
    strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", gmtime(&tt));
    struct utsname un;
    uname(&un);
    char cpu[256] = "unknown CPU";
    FILE *ci = fopen("/proc/cpuinfo", "r");
    if (ci != NULL) {
        char line[512];
        while (fgets(line, sizeof line, ci))
            if (strncmp(line, "model name", 10) == 0) {
                char *c = strchr(line, ':');
                if (c != NULL) {
                    snprintf(cpu, sizeof cpu, "%s", c + 2);
                    cpu[strcspn(cpu, "\n")] = '\0';
                }
                break;
            }
        fclose(ci);
    }
    printf("# frictris benchmark%s\n\n",
           quick ? " (--quick: a smoke test, numbers meaningless)" : "");
    printf("frictris %s (spec/MODEL.md %s), %s; %s %s, %s, %ld cores online. One run of `make "
           "bench`; every ratio compares measurements of this run.\n\n",
           FT_VERSION, FT_SPEC_VERSION, date, un.sysname, un.machine, cpu,
           sysconf(_SC_NPROCESSORS_ONLN));

    baseline_kib = in_child(baseline_fn, NULL).rss_kib;

    /* 1 */
    row rows[6];
    for (size_t k = 0; k < n_sizes; k++) {
        fprintf(stderr, "section 1: L = H = %d\n", (int)sizes[k]);
        measure_row(&rows[k], sizes[k], quick);
    }
    /* section 5's work by size, for section 1's columns too */
    size_work work[6];
    for (size_t k = 0; k < n_sizes; k++) {
        fprintf(stderr, "section 5: L = H = %d\n", (int)sizes[k]);
        work[k] = work_of_size(sizes[k], quick);
    }
    printf("## 1. Throughput\n\n");
    printf(
        "L = H, rain then %d warm-up taps, then taps %d to %d of that pile, timed and repeated "
        "from the same pile to about %.0g grain-taps (the fast engine; %.0g for the reference "
        "path; schedule = move: a twentieth, and for the reference path fewer still); the best "
        "of 3 for schedule = tap. Every box is timed at the same age, as young piles move more. "
        "w_c = 0.45 L, near w_c*; q = p_up = 1/2; every observable recorded. ns/gt: nanoseconds "
        "per grain-tap (time / (taps x N)). Memory: the run's own peak resident memory (in_child: "
        "the growth of its resident set), per grain (schedule = tap), and per site of the box "
        "(fast engine). bare: the "
        "fast engine alone (section 5: no observations); floor: the same draws alone "
        "(section 7); ns/event: bare time per excitation step or one-site fall.\n\n",
        WARM, WARM + 1, WARM + WINDOW, grain_taps_budget(quick, FT_ENGINE_FAST),
        grain_taps_budget(quick, FT_ENGINE_REF));
    printf("| L | N | ref tap taps/s | ref ns/gt | fast tap taps/s | fast ns/gt | fast/ref | ref "
           "move ns/gt | fast move ns/gt | fast/ref move | move/tap (fast) | ref B/grain | fast "
           "B/grain | fast B/site | bare ns/gt | floor ns/gt | bare/floor | ns/event |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (size_t k = 0; k < n_sizes; k++) {
        row *r = &rows[k];
        printf("| %d | %.0f |", (int)r->L, r->n);
        print_cell(r->tps[0][0], "%.1f");
        print_cell(r->ns[0][0], "%.1f");
        print_cell(r->tps[1][0], "%.1f");
        print_cell(r->ns[1][0], "%.1f");
        print_cell(r->ns[0][0] / r->ns[1][0], "%.2fx");
        print_cell(r->ns[0][1], "%.0f");
        print_cell(r->ns[1][1], "%.0f");
        print_cell(r->ns[0][1] / r->ns[1][1], "%.1fx");
        print_cell(r->ns[1][1] / r->ns[1][0], "%.1fx");
        print_cell(r->mem[0], "%.0f");
        print_cell(r->mem[1], "%.0f");
        print_cell(r->mem[1] * r->n / (double)sites_of(r->L, r->L), "%.1f");
        print_cell(work[k].ns, "%.1f");
        print_cell(work[k].floor_ns, "%.1f");
        print_cell(work[k].ns / work[k].floor_ns, "%.2fx");
        print_cell(work[k].ns / work[k].events, "%.1f");
        printf("\n");
    }
    printf("\n");

    /* 2 */
    fprintf(stderr, "section 2\n");
    int32_t L2 = quick ? 40 : 100;
    static const struct {
        const char *what;
        double w_c;
        unsigned record;
    } cases[] = {
        {"w_c = inf, nothing recorded but rho", INFINITY, FT_REC_RHO},
        {"w_c = inf, rho and mu (mu's bookkeeping)", INFINITY, FT_REC_RHO | FT_REC_MU},
        {"w_c = inf, rho and R (a load pass every tap)", INFINITY, FT_REC_RHO | FT_REC_R},
        {"w_c = inf, everything recorded", INFINITY, FT_REC_ALL},
        {"w_c = 45, everything recorded (the loads decide the dynamics)", 45, FT_REC_ALL},
    };
    double skip[5][2];
    for (int c = 0; c < 5; c++)
        for (int e = 0; e < 2; e++)
            skip[c][e] = skip_ns(L2, (ft_engine)e, cases[c].w_c == 45 ? 0.45 * L2 : cases[c].w_c,
                                 cases[c].record, quick);
    /* the final map: written only when asked (--final-map) */
    ft_config *pile = rain(L2, L2);
    double t0 = now();
    int maps = 0;
    do {
        FILE *dn = fopen("/dev/null", "w");
        if (dn == NULL)
            die("/dev/null");
        (void)ft_map_write(pile, dn);
        fclose(dn);
        maps++;
    } while (now() - t0 < (quick ? 0.01 : 0.2));
    double map_ns = 1e9 * (now() - t0) / maps / (double)ft_config_grain_count(pile);
    ft_config_free(pile);
    printf("## 2. Work a scene does not ask for\n\n");
    printf(
        "L = H = %d, schedule = tap, ns per grain-tap. frictris computes the loads only when w_c "
        "is finite or R or phi is recorded (R13), keeps mu's bookkeeping only when mu is recorded, "
        "and writes a map only when asked; each row shows what the skipped part would cost.\n\n",
        (int)L2);
    printf(
        "| scene | ref ns/gt | fast ns/gt | vs the first row (ref) | vs the first row (fast) |\n");
    printf("|---|---|---|---|---|\n");
    for (int c = 0; c < 5; c++) {
        char what[96];
        snprintf(what, sizeof what, "%s", cases[c].what);
        if (cases[c].w_c == 45) {
            snprintf(what, sizeof what,
                     "w_c = %g, everything recorded (the loads decide the dynamics)", 0.45 * L2);
        }
        printf("| %s | %.1f | %.1f | %.2fx | %.2fx |\n", what, skip[c][0], skip[c][1],
               skip[c][0] / skip[0][0], skip[c][1] / skip[0][1]);
    }
    printf("| writing the final map (once per run) | %.1f per grain | | %.2f taps' worth (ref) | "
           "%.2f taps' worth (fast) |\n\n",
           map_ns, map_ns / skip[0][0], map_ns / skip[0][1]);

    /* 3 */
    fprintf(stderr, "section 3\n");
    static const int32_t depths[] = {100, 1000};
    static const double qs[] = {0.5, 0.1, 0.7, 1.0};
    printf("## 3. Precision modes of the loads (MODEL.md R15)\n\n");
    printf("Deep piles: L = 20, rain (seed 1), H = 100 and 1000. For each mode against exact "
           "arithmetic: rel = the largest relative load error, cons = |F + WL + WR + U - N| of the "
           "mode's totals, fz = grains whose frozen flag differs from exact. w_c: integer 10, "
           "non-integer 10.3, and a tie (the binary64 nearest to the median exact load). Time: one "
           "load pass, w_c = inf.\n\n");
    printf("| H | N | q | w_c | float rel | float cons | float fz | double rel | double cons | "
           "double fz | long double rel | long double cons | long double fz |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    double times[2][4][4];
    size_t grains[2];
    for (int d = 0; d < 2; d++) {
        int32_t H = quick ? depths[d] / 10 : depths[d];
        ft_config *cfg = rain(20, H);
        grains[d] = ft_config_grain_count(cfg);
        for (int k = 0; k < 4; k++) {
            double q = qs[k];
            double wcs[3] = {10.0, 10.3, median_exact_load(cfg, q)};
            for (int w = 0; w < 3; w++) {
                printf("| %d | %zu | %g | %s%.17g |", (int)H, grains[d], q, w == 2 ? "tie " : "",
                       wcs[w]);
                for (int p = FT_PRECISION_FLOAT; p >= FT_PRECISION_DOUBLE;) {
                    ft_exact_error e;
                    if (ft_exact_compare(cfg, wcs[w], q, (ft_precision)p, &e) != FT_OK)
                        die("out of memory");
                    printf(" %.2g | %.2g | %zu |", e.max_rel, e.conservation, e.frozen_differ);
                    /* float, double, long double */
                    p = p == FT_PRECISION_FLOAT    ? FT_PRECISION_DOUBLE
                        : p == FT_PRECISION_DOUBLE ? FT_PRECISION_LONG_DOUBLE
                                                   : -1;
                    if (p < 0)
                        break;
                }
                printf("\n");
            }
            for (int p = 0; p < 4; p++)
                times[d][k][p] = pass_ms(cfg, INFINITY, q, (ft_precision)p, quick);
        }
        ft_config_free(cfg);
    }
    printf("\nTime per load pass (ms), and against double:\n\n");
    printf("| H | N | q | double | float | long double | exact |\n|---|---|---|---|---|---|---|\n");
    for (int d = 0; d < 2; d++)
        for (int k = 0; k < 4; k++) {
            double *t = times[d][k];
            printf("| %d | %zu | %g | %.3f | %.3f (%.2fx) | %.3f (%.2fx) | %.2f (%.0fx) |\n",
                   quick ? depths[d] / 10 : depths[d], grains[d], qs[k], t[0], t[1], t[1] / t[0],
                   t[2], t[2] / t[0], t[3], t[3] / t[0]);
        }
    printf("\n(The double pass here is the reference loads.c reached through the precision module; "
           "the fast engine's pass is faster still: section 1.)\n\n");

    /* 4 */
    fprintf(stderr, "section 4\n");
    int32_t L4 = quick ? 40 : 100;
    move_counts mc = count_move(L4, quick);
    printf("## 4. Why schedule = move costs what it costs (fast engine, L = H = %d)\n\n", (int)L4);
    printf("| N | changing steps per tap | loads recomputed per change | tap (ms) | move (ms) | "
           "move/tap |\n|---|---|---|---|---|---|\n");
    printf("| %.0f | %.0f | %.0f | %.2f | %.2f | %.1fx |\n\n", mc.grains, mc.changes_per_tap,
           mc.updates_per_change, 1e3 * mc.ns_tap, 1e3 * mc.ns_move, mc.ns_move / mc.ns_tap);
    printf("Each change that alters a load re-adds the shares of every grain downstream of it (its "
           "cone, which widens with depth), in R10's order; that is %.0f of the %.0f grains per "
           "change, %.0f load updates per tap where schedule = tap makes one pass of %.0f.\n\n",
           mc.updates_per_change, mc.grains, mc.updates_per_change * mc.changes_per_tap, mc.grains);

    /* 5 */
    fprintf(stderr, "section 5\n");
    printf(
        "## 5. Work and time per grain-tap by box size (the bare fast engine, schedule = tap)\n\n");
    printf("The engine alone (no observations), taps %u to %u of the rain of seed 1, repeated to "
           "about %.0g grain-taps. Per grain-tap: the excitation steps that moved or turned a "
           "grain, and the one-site falls of the relaxations; the state the engine keeps is "
           "section 1's bytes per grain.\n\n",
           WARM + 1, WARM + WINDOW, grain_taps_budget(quick, FT_ENGINE_FAST));
    printf("| L | N | changes per grain-tap | falls per grain-tap | raw outputs per grain-tap | "
           "ns/gt | ns/event | state (MB) |\n|---|---|---|---|---|---|---|---|\n");
    for (size_t k = 0; k < n_sizes; k++) {
        size_work w = work[k];
        printf("| %d | %.0f | %.4f | %.4f | %.3f | %.1f | %.1f | %.1f |\n", (int)sizes[k], w.grains,
               w.changes, w.falls, w.raws, w.ns, w.ns / w.events, rows[k].mem[1] * w.grains / 1e6);
    }
    printf("\nThe parts of a tap by box size (section 7's split, ns per grain-tap, on consecutive "
           "taps from tap %u on; the relaxation also per fall):\n\n| L | load pass | numbering, "
           "flags | steps | relaxation | relaxation per fall | pass repeated on one pile "
           "|\n|---|---|---|---|---|---|---|\n",
           WARM + 1);
    for (size_t k = 0; k < n_sizes; k++) {
        fprintf(stderr, "section 5: the parts at L = H = %d\n", (int)sizes[k]);
        phases p5 = phases_of(sizes[k], quick ? 3u : WARM, quick);
        printf("| %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", (int)sizes[k], p5.pass,
               p5.begin, p5.steps, p5.end, p5.falls > 0 ? p5.end / p5.falls : NAN, p5.again);
    }
    printf("\n");

    /* 6 */
    fprintf(stderr, "section 6\n");
    printf("## 6. Checkpoints (spec/FORMATS.md section 11; engine = fast, w_c = 12)\n\n");
    printf("A checkpoint as `run --checkpoint` writes it: the text (ft_checkpoint_write), "
           "flushed and fsync()ed, in a temporary renamed into place; the best of %d. "
           "Against the time of 100 taps of the same pile, the overhead of "
           "`--checkpoint-every 100`.\n\n",
           quick ? 1 : 5);
    printf("| L = H | N | bytes | write (ms) | 100 taps (ms) | overhead at every 100 taps "
           "|\n|---|---|---|---|---|---|\n");
    static const int32_t ck_quick[] = {20, 40}, ck_full[] = {100, 1000};
    for (int k = 0; k < 2; k++) {
        checkpoint_cost c = checkpoint_of((quick ? ck_quick : ck_full)[k], quick);
        printf("| %d | %zu | %.0f | %.2f | %.1f | %.2f%% |\n", (int)c.L, c.grains, c.bytes,
               1e3 * c.write_s, 1e3 * c.taps_s, 100.0 * c.write_s / c.taps_s);
    }
    printf("\n");

    /* 7 */
    fprintf(stderr, "section 7\n");
    int32_t L7 = quick ? 40 : 100;
    unsigned late_warm = quick ? 30u : 1000u;
    late_work lw = late_of(L7, late_warm, quick);
    size_work yw = work[quick ? 1 : 2];
    phases ph[2] = {phases_of(L7, WARM, quick), phases_of(L7, late_warm, quick)};
    double pass_ns = ph[0].pass;
    /* the reference and fast engines through the library on the late pile */
    row late = {0};
    {
        double n_est = lw.grains;
        for (int e = 0; e < 2; e++) {
            uint64_t reps = (uint64_t)ceil(grain_taps_budget(quick, (ft_engine)e) /
                                           (WINDOW * n_est));
            run_spec rs = {L7,         0.45 * L7, (ft_engine)e, FT_SCHEDULE_TAP,
                           FT_REC_ALL, late_warm, WINDOW,       reps};
            run_result r = in_child(run_fn, &rs);
            late.ns[e][0] = 1e9 * r.seconds / ((double)(WINDOW * reps) * r.grains);
        }
    }
    printf("## 7. The floor, the late pile, the loads pass and the rain (engine = fast)\n\n");
    printf("floor: the draws of the same taps and nothing else (I(N) through the engine's divisor, "
           "u1, u2, u3 per step, then coins up to the taps' count of raw outputs, through the "
           "engine's generator), the best of 3. Young pile: taps %u to %u of the rain of seed 1 "
           "(section 5); late pile: taps %u on, %.0g grain-taps. L = H = %d, w_c = 0.45 L, "
           "schedule = tap.\n\n",
           WARM + 1, WARM + WINDOW, late_warm + 1, grain_taps_budget(quick, FT_ENGINE_FAST),
           (int)L7);
    printf("| pile | N | bare ns/gt | floor ns/gt | bare/floor | events per grain-tap | ns/event | "
           "ref ns/gt (library) | fast ns/gt (library) | fast/ref |\n"
           "|---|---|---|---|---|---|---|---|---|---|\n");
    printf("| young | %.0f | %.1f | %.1f | %.2fx | %.3f | %.1f | %.1f | %.1f | %.2fx |\n",
           yw.grains, yw.ns, yw.floor_ns, yw.ns / yw.floor_ns, yw.events, yw.ns / yw.events,
           rows[quick ? 1 : 2].ns[0][0], rows[quick ? 1 : 2].ns[1][0],
           rows[quick ? 1 : 2].ns[0][0] / rows[quick ? 1 : 2].ns[1][0]);
    printf("| late | %.0f | %.1f | %.1f | %.2fx | %.3f | %.1f | %.1f | %.1f | %.2fx |\n\n",
           lw.grains, lw.ns, lw.floor_ns, lw.ns / lw.floor_ns, lw.events, lw.ns / lw.events,
           late.ns[0][0], late.ns[1][0], late.ns[0][0] / late.ns[1][0]);
    printf("Where a tap's time goes (the bare engine, each part timed apart, ns per grain-tap; "
           "steps through ft_fast_tap_step, a call each): the full load pass (R10, the loads "
           "alone), the rest of R11(a)-(b) (numbering, the tap's frozen flags), the N excitation "
           "steps (R11(c), their draws included: the floor), the relaxation (R11(d)); and the pass "
           "repeated on one pile, whose branches the processor learns.\n\n"
           "| pile | load pass | numbering, flags | steps | relaxation | sum | floor | pass "
           "repeated on one pile |\n|---|---|---|---|---|---|---|---|\n");
    for (int k = 0; k < 2; k++)
        printf("| %s | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f |\n", k ? "late" : "young",
               ph[k].pass, ph[k].begin, ph[k].steps, ph[k].end,
               ph[k].pass + ph[k].begin + ph[k].steps + ph[k].end, k ? lw.floor_ns : yw.floor_ns,
               ph[k].again);
    printf("\n");
    static const rain_spec rains_full[] = {{100, 100}, {1000, 1000}, {4096, 4096}};
    static const rain_spec rains_quick[] = {{40, 40}, {100, 100}, {200, 200}};
    const rain_spec *rains = quick ? rains_quick : rains_full;
    double rain_ns[3];
    printf("The rain (R8) of seed 1, the bare fast engine, one run each (L = H = 4096 is the "
           "largest square box, FT_MAX_SITES):\n\n| L = H | N | falls | time (s) | ns per "
           "fall step | peak memory (B/site) |\n|---|---|---|---|---|---|\n");
    for (int k = 0; k < 3; k++) {
        fprintf(stderr, "section 7: rain L = H = %d\n", (int)rains[k].L);
        run_result r = in_child(rain_fn, &rains[k]);
        rain_ns[k] = 1e9 * r.seconds / r.build_seconds;
        printf("| %d | %.0f | %.4g | %.3f | %.2f | %.1f |\n", (int)rains[k].L, r.grains,
               r.build_seconds, r.seconds, rain_ns[k],
               1024.0 * (r.rss_kib - baseline_kib) / (double)sites_of(rains[k].L, rains[k].H));
    }
    printf("\n");
    int32_t mem_sizes[2] = {L7, quick ? 200 : 1000};
    double mem_site[2][2];
    printf("A run's own peak resident memory, per site (the growth of a child's resident set, its "
           "peak reset when it starts: rain, w_c = 0.45 L, schedule = tap, every observable "
           "recorded, two taps; nothing else alive in the process):\n\n"
           "| L = H | sites | ref (B/site) | fast (B/site) |\n|---|---|---|---|\n");
    for (int k = 0; k < 2; k++) {
        for (int e = 0; e < 2; e++) {
            mem_spec ms = {mem_sizes[k], (ft_engine)e};
            run_result r = in_child(mem_fn, &ms);
            mem_site[k][e] = 1024.0 * (r.rss_kib - baseline_kib) /
                             (double)sites_of(mem_sizes[k], mem_sizes[k]);
        }
        printf("| %d | %zu | %.1f | %.1f |\n", (int)mem_sizes[k],
               sites_of(mem_sizes[k], mem_sizes[k]), mem_site[k][0], mem_site[k][1]);
    }
    printf("\n");

    /* 8 */
    double j1 = NAN, j2 = NAN;
    int runs = 0;
    if (program != NULL) {
        fprintf(stderr, "section 8\n");
        sweep_speedup(program, quick, &j1, &j2, &runs);
        printf(
            "## 8. Sweeps\n\n`frictris sweep` of the quick preset's L = 20 box sweep (%d runs "
            "of %d taps, engine = fast), the best of 2: -j 1 %.2f s (%.0f runs/min), -j 2 %.2f s "
            "(%.0f runs/min): %.2fx on %ld cores.\n\n",
            runs, quick ? 200 : 5000, j1, 60.0 * runs / j1, j2, 60.0 * runs / j2, j1 / j2,
            sysconf(_SC_NPROCESSORS_ONLN));
    }

    /* summary */
    size_t k100 = quick ? 1 : 2, klast = n_sizes - 1;
    printf("## Goals (issue 13)\n\n");
    double fy = yw.ns / yw.floor_ns, fl = lw.ns / lw.floor_ns;
    printf("- engine/floor at most 2x at L = %d, schedule = tap: young %.2fx, late %.2fx, %s.\n",
           (int)L7, fy, fl, fy <= 2 && fl <= 2 ? "met" : "missed");
    double sy = rows[k100].ns[0][0] / rows[k100].ns[1][0], sl = late.ns[0][0] / late.ns[1][0];
    printf("- fast at least 10x the reference at L = %d: young %.2fx, late %.2fx, %s.\n", (int)L7,
           sy, sl, sy >= 10 && sl >= 10 ? "met" : "missed");
    double elo = INFINITY, ehi = 0;
    for (size_t k = 0; k < n_sizes; k++) {
        elo = fmin(elo, work[k].ns / work[k].events);
        ehi = fmax(ehi, work[k].ns / work[k].events);
    }
    printf("- ns per event flat within 1.5x from L = %d to L = %d: %.1f to %.1f, max/min %.2f, "
           "%s.\n",
           (int)sizes[0], (int)sizes[klast], elo, ehi, ehi / elo,
           ehi / elo <= 1.5 ? "met" : "missed");
    double bsite = mem_site[1][1];
    printf("- at most 16 bytes per site, schedule = tap, a run's peak resident memory at L = %d: "
           "%.1f B/site, %s.\n",
           (int)mem_sizes[1], bsite, bsite <= 16 ? "met" : "missed");
    printf("- the loads pass at most 3 ns per grain at L = %d: %.2f ns, %s.\n", (int)L7, pass_ns,
           pass_ns <= 3 ? "met" : "missed");
    double m100 = rows[k100].ns[1][1] / rows[k100].ns[1][0],
           mlast = rows[klast].ns[1][1] / rows[klast].ns[1][0];
    printf(
        "- schedule = move at most 4x schedule = tap at L = %d: %.1fx, %s; at most 10x at L = %d: "
        "%.1fx, %s.\n",
        (int)rows[k100].L, m100, m100 <= 4 ? "met" : "missed", (int)rows[klast].L, mlast,
        mlast <= 10 ? "met" : "missed");
    printf("- the rain at most 4 ns per fall step at L = %d: %.2f ns, %s.\n", (int)rains[1].L,
           rain_ns[1], rain_ns[1] <= 4 ? "met" : "missed");
    if (program != NULL)
        printf("- sweep -j 2 at least 1.85x -j 1: %.2fx, %s.\n", j1 / j2,
               j1 / j2 >= 1.85 ? "met" : "missed");
    else
        printf("- sweep -j 2 at least 1.85x -j 1: not measured (no --program).\n");
    printf("\n## Earlier goals (issue 6)\n\n");
    double speed = rows[k100].ns[0][0] / rows[k100].ns[1][0];
    double move_ratio = rows[k100].ns[1][1] / rows[k100].ns[1][0];
    double lo = INFINITY, hi = 0;
    for (size_t k = 0; k < n_sizes; k++) {
        lo = fmin(lo, rows[k].ns[1][0]);
        hi = fmax(hi, rows[k].ns[1][0]);
    }
    printf("- fast engine at least 3x the reference at L = %d, schedule = tap: %.2fx, %s.\n",
           (int)rows[k100].L, speed, speed >= 3 ? "met" : "missed");
    printf("- schedule = move at most 10x schedule = tap at L = %d (fast engine): %.1fx, %s%s.\n",
           (int)rows[k100].L, move_ratio, move_ratio <= 10 ? "met" : "missed",
           move_ratio <= 10 ? "" : " (section 4 gives the counts that set it)");
    printf("- fast ns per grain-tap flat within 30%% from L = %d to L = %d: max/min = %.2f, %s.\n",
           (int)sizes[0], (int)sizes[n_sizes - 1], hi / lo, hi / lo <= 1.3 ? "met" : "missed");
    return 0;
}
