/* cmd_plan.c - frictris plan: the seeds x taps that reach a standard error
 * and the CPU time they take (spec/ANALYSIS.md, "Planning").
 *
 *   frictris plan --target QUANTITY:E --width L [--wc W] [--taps T] [--fit-alpha]
 *
 * QUANTITY is rho_inf (at the point --wc: near w_c*, w_c = round(0.5 L),
 * by default; a number within 0.05 L of 0.5 L or 0.2 L, or inf) or wc_star
 * (F2's w_c*, no --wc).  The law SE = a S^-alpha (T/10^4)^-gamma is fitted
 * (analysis.h, ft_plan_*) to the accuracy measurements embedded at build
 * time (plan_data.h), at each measured width, and mixed in ln L between the
 * two that bracket L; widths outside the measured ones are refused. */
#include "cmd.h"
#include "plan_data.h"
#include "util.h"

#include <math.h>
#include <string.h>
#include <unistd.h>

/* The relative uncertainty of a core-second on this machine: one timing
 * per width, on a shared machine (spec/ANALYSIS.md, "Planning"). */
#define PLAN_TIME_REL 0.15
/* The bias rule: a chosen T's measured |bias| (and every longer T's) at
 * most this fraction of the target (spec/ANALYSIS.md, "Planning"). */
#define PLAN_BIAS_FRAC 0.5
/* The largest standard error --target takes (a target is > 0). */
#define PLAN_TARGET_MAX 1e6

typedef struct plan_args {
    const char *quantity; /* "rho_inf" or "wc_star" */
    double target;
    uint64_t width;
    const char *wc; /* as given; NULL: near w_c* */
    const char *point;
    uint64_t taps; /* --taps T; 0: chosen */
    bool fit_alpha;
} plan_args;

/* One measured width's law and cost per tap. */
typedef struct plan_width {
    double width, cost_per_tap;
    ft_plan_law law;
} plan_width;

/* --target QUANTITY:E */
static int parse_target(const char *v, plan_args *pa)
{
    const char *colon = strchr(v, ':');
    size_t n = colon ? (size_t)(colon - v) : 0;
    if (colon != NULL && n == 7 && strncmp(v, "rho_inf", 7) == 0)
        pa->quantity = "rho_inf";
    else if (colon != NULL && n == 7 && strncmp(v, "wc_star", 7) == 0)
        pa->quantity = "wc_star";
    if (pa->quantity == NULL ||
        !cli_parse_real(colon + 1, strlen(colon + 1), 0.0, PLAN_TARGET_MAX, &pa->target) ||
        !(pa->target > 0.0)) {
        char hi[24];
        return cli_usage_error("--target %s: expected rho_inf:E or wc_star:E, E in (0, %s] the "
                               "standard error wanted (e.g. rho_inf:0.005)",
                               v, cli_bound_text((uint64_t)PLAN_TARGET_MAX, hi, sizeof hi));
    }
    return 0;
}

/* The accuracy point of --wc at the width (rho_inf), or "star". */
static int choose_point(plan_args *pa)
{
    if (strcmp(pa->quantity, "wc_star") == 0) {
        if (pa->wc != NULL)
            return cli_usage_error("--wc %s: a target on wc_star has no point (--wc is for "
                                   "rho_inf)",
                                   pa->wc);
        pa->point = "star";
        return 0;
    }
    double L = (double)pa->width, w = 0.0;
    if (pa->wc == NULL ||
        (strcmp(pa->wc, "inf") != 0 && cli_parse_real(pa->wc, strlen(pa->wc), 1e-300, 1e12, &w) &&
         fabs(w / L - 0.5) <= 0.05))
        pa->point = "near";
    else if (strcmp(pa->wc, "inf") == 0)
        pa->point = "inf";
    else if (w > 0.0 && fabs(w / L - 0.2) <= 0.05)
        pa->point = "below";
    else
        return cli_usage_error("--wc %s: the accuracy data have rho_inf near w_c* (w_c = 0.5 L = "
                               "%.0f), below it (0.2 L = %.0f) and at inf: give one of them "
                               "(within 0.05 L)",
                               pa->wc, floor(0.5 * L + 0.5), floor(0.2 * L + 0.5));
    return 0;
}

/* The rows of the quantity and point at width w into rows (n of them); the
 * run cost at w. */
static size_t rows_at(const plan_args *pa, double w, ft_plan_row *rows, double *cost)
{
    size_t n = 0;
    for (size_t i = 0; i < plan_data_count; i++) {
        const plan_data_row *d = &plan_data_rows[i];
        if (d->width != w || strcmp(d->quantity, pa->quantity) != 0 ||
            strcmp(d->point, pa->point) != 0)
            continue;
        rows[n++] = (ft_plan_row){d->seeds, d->taps, d->groups, d->sd, d->bias, d->pairs};
        *cost = d->core_seconds / d->run_taps;
    }
    return n;
}

/* The measured widths that bracket pa->width (lo = hi when it is one),
 * their laws fitted; or a refusal. */
static int fit_widths(const plan_args *pa, plan_width *lo, plan_width *hi, double *u)
{
    double w_min = INFINITY, w_max = 0.0, below = 0.0, above = INFINITY, L = (double)pa->width;
    for (size_t i = 0; i < plan_data_count; i++) {
        double w = plan_data_rows[i].width;
        w_min = fmin(w_min, w), w_max = fmax(w_max, w);
        if (w <= L)
            below = fmax(below, w);
        if (w >= L)
            above = fmin(above, w);
    }
    if (ft_plan_width_weight(L, below, above, u) != FT_OK)
        return cli_usage_error("--width %llu: the accuracy data have widths %.0f to %.0f, and the "
                               "planner does not extrapolate",
                               (unsigned long long)pa->width, w_min, w_max);
    plan_width *ends[2] = {lo, hi};
    const double widths[2] = {below, above};
    ft_plan_row rows[64];
    for (size_t k = 0; k < 2; k++) {
        ends[k]->width = widths[k];
        size_t n = rows_at(pa, widths[k], rows, &ends[k]->cost_per_tap);
        if (ft_plan_fit(rows, n, pa->fit_alpha, FT_PLAN_CHI, &ends[k]->law) != FT_OK) {
            cli_say("error: plan: the accuracy data at L = %.0f do not determine the law of %s "
                    "(%zu rows)",
                    widths[k], pa->quantity, n);
            return EXIT_INPUT;
        }
        if (!(ends[k]->law.theta[1] > 0.0)) {
            cli_say("error: plan: at L = %.0f the fitted alpha of %s (%s) is %.3f: its error does "
                    "not fall with seeds, no plan (try without --fit-alpha)",
                    widths[k], pa->quantity, pa->point, ends[k]->law.theta[1]);
            return EXIT_INPUT;
        }
    }
    return 0;
}

/* "a = 0.012 +- 0.002, alpha = 0.5 (fixed), gamma = ..." of one law. */
static void print_law(FILE *f, const plan_width *pw)
{
    const ft_plan_law *g = &pw->law;
    double a = exp(g->theta[0]), s = sqrt(g->scale);
    fprintf(f, "law at L = %.0f: SE = a S^-alpha (T/10^4)^-gamma, a = %.3g +- %.2g", pw->width, a,
            a * s * sqrt(g->cov[0][0]));
    if (g->alpha_fitted)
        fprintf(f, ", alpha = %.3f +- %.3f", g->theta[1], s * sqrt(g->cov[1][1]));
    else
        fprintf(f, ", alpha = 0.5 (fixed)");
    fprintf(f, ", gamma = %.3f +- %.3f; %zu rows, chi2/dof = %.2f\n", g->theta[2],
            s * sqrt(g->cov[2][2]), g->rows, g->dof ? g->chi2 / (double)g->dof : 0.0);
}

/* The bias lines: the measured biases (mixed at u), the rule's floor and
 * the bias the plan assumes. */
static void print_bias(FILE *f, const plan_args *pa, const plan_width *lo, const plan_width *hi,
                       double u, const ft_plan *p)
{
    const ft_plan_law *ref = u < 1.0 ? &lo->law : &hi->law;
    double t_max = fmin(lo->law.taps_max, hi->law.taps_max), limit = PLAN_BIAS_FRAC * pa->target;
    fprintf(f,
            "bias of %s against %.0f taps (measured, the same seeds at both T, of the "
            "largest S pooled):",
            pa->quantity, t_max);
    int any = 0;
    for (size_t k = 0; k < ref->n_bias; k++) {
        double t = ref->bias_taps[k], b0 = 0.0, b1 = 0.0;
        if (t >= t_max || !ft_plan_bias_at(&lo->law, t, &b0) || !ft_plan_bias_at(&hi->law, t, &b1))
            continue;
        fprintf(f, "%s %+.3g at %.0f", any ? "," : "", (1.0 - u) * b0 + u * b1, t);
        any = 1;
    }
    fprintf(f, "%s\n", any ? "" : " none at shorter T");
    if (pa->taps == 0)
        fprintf(f,
                "bias rule: T >= %.0f, the shortest measured T at which |bias| (and at every "
                "longer T) <= target/2 = %.3g\n",
                p->taps_floor, limit);
    if (isnan(p->bias))
        fprintf(f, "assumed bias at %.0f taps: not measured (no measured T at or below it)\n",
                p->taps);
    else
        fprintf(f, "assumed bias at %.0f taps: %+.3g (%s %.0f taps)%s\n", p->taps, p->bias,
                p->bias_taps == t_max ? "the reference," : "as measured at", p->bias_taps,
                fabs(p->bias) <= limit ? "" : ": beyond target/2, a bias that seeds do not remove");
}

static void print_plan(FILE *f, const plan_args *pa, const plan_width *lo, const plan_width *hi,
                       double u, const ft_plan *p)
{
    long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
    double jobs = ncpu > 0 ? (double)ncpu : 1.0, L = (double)pa->width;
    double cost = 0.0;
    (void)ft_plan_cost_per_tap(L, lo->width, lo->cost_per_tap, hi->width, hi->cost_per_tap, &cost);
    double core = p->seeds * p->taps * cost, wall = ceil(p->seeds / jobs) * p->taps * cost;
    double need = p->seeds_needed * p->taps * cost, k = exp(p->sigma_seeds_ln);
    fprintf(f, "target: standard error of %s <= %g at L = H = %.0f", pa->quantity, pa->target, L);
    if (strcmp(pa->point, "near") == 0)
        fprintf(f, ", w_c = %.0f (near w_c*: round(0.5 L))\n", floor(0.5 * L + 0.5));
    else if (strcmp(pa->point, "below") == 0)
        fprintf(f, ", w_c = %.0f (below w_c*: round(0.2 L))\n", floor(0.2 * L + 0.5));
    else
        fprintf(f, "%s\n", strcmp(pa->point, "inf") == 0 ? ", w_c = inf" : " (F2)");
    fprintf(f, "plan: %.0f seeds x %.0f taps\n", p->seeds, p->taps);
    fprintf(f, "predicted standard error: %.3g (1 sigma: %.3g .. %.3g)\n", p->se,
            p->se * exp(-p->sigma_ln), p->se * exp(p->sigma_ln));
    fprintf(f, "seeds needed at %.0f taps: %.1f (1 sigma: %.1f .. %.1f)\n", p->taps,
            p->seeds_needed, p->seeds_needed / k, p->seeds_needed * k);
    fprintf(f, "CPU time: %.3g core-seconds +- %.2g, %.3g s wall at -j %.0f (+- %.0f%%)\n", core,
            PLAN_TIME_REL * core, wall, jobs, 100.0 * PLAN_TIME_REL);
    fprintf(f, "CPU time the target needs: %.3g core-seconds (1 sigma: %.3g .. %.3g)\n", need,
            need / k, need * k);
    print_bias(f, pa, lo, hi, u, p);
    print_law(f, lo);
    if (hi->width != lo->width) {
        print_law(f, hi);
        fprintf(f, "L = %.0f: ln SE mixed in ln L, %.3f of the way from L = %.0f to %.0f\n", L, u,
                lo->width, hi->width);
    }
    fprintf(f, "data: %s (tests/accuracy.sh), %s, %s; %.3g core-seconds per tap at L = %.0f\n",
            plan_data_file, pa->quantity, pa->point, cost, L);
}

/* One option with its value; *i moves to the value. */
static int parse_option(int argc, char **argv, int *i, plan_args *pa)
{
    const char *opt = argv[*i];
    if (*i + 1 >= argc)
        return cli_usage_error("option '%s' needs a value", opt);
    const char *v = argv[++*i];
    bool target = strcmp(opt, "--target") == 0, width = strcmp(opt, "--width") == 0;
    bool taps = strcmp(opt, "--taps") == 0;
    bool given = target  ? pa->quantity != NULL
                 : width ? pa->width != 0
                 : taps  ? pa->taps != 0
                         : pa->wc != NULL;
    if (given)
        return cli_usage_error("option '%s' given twice", opt);
    if (target)
        return parse_target(v, pa);
    if (width) /* the model's range of widths (MODEL.md R1) */
        return cli_option_uint("--width", v, FT_MIN_WIDTH, FT_MAX_WIDTH, "a box width", &pa->width);
    if (taps)
        return cli_option_uint("--taps", v, 1, FT_MAX_TAPS, "a number of taps", &pa->taps);
    if (!target && !width && !taps)
        pa->wc = v;
    return 0;
}

int cmd_plan(int argc, char **argv)
{
    plan_args pa;
    memset(&pa, 0, sizeof pa);
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        int st = 0;
        if (strcmp(a, "--target") == 0 || strcmp(a, "--width") == 0 || strcmp(a, "--wc") == 0 ||
            strcmp(a, "--taps") == 0)
            st = parse_option(argc, argv, &i, &pa);
        else if (strcmp(a, "--fit-alpha") == 0 && !pa.fit_alpha)
            pa.fit_alpha = true;
        else
            return cli_usage_error("plan: unexpected '%s' (it takes --target QUANTITY:E --width L "
                                   "[--wc W] [--taps T] [--fit-alpha], once each)",
                                   a);
        if (st != 0)
            return st;
    }
    if (pa.quantity == NULL || pa.width == 0)
        return cli_usage_error("plan needs --target QUANTITY:E and --width L");
    plan_width lo, hi;
    double u = 0.0;
    int st = choose_point(&pa);
    if (st == 0)
        st = fit_widths(&pa, &lo, &hi, &u);
    if (st != 0)
        return st;
    double t_min = fmax(lo.law.taps_min, hi.law.taps_min),
           t_max = fmin(lo.law.taps_max, hi.law.taps_max);
    if (pa.taps != 0 && !((double)pa.taps >= t_min && (double)pa.taps <= t_max))
        return cli_usage_error("--taps %llu: the accuracy data have T = %.0f to %.0f taps, and the "
                               "planner does not extrapolate",
                               (unsigned long long)pa.taps, t_min, t_max);
    ft_plan plan;
    if (ft_plan_solve_bias(&lo.law, &hi.law, u, pa.target, (double)pa.taps, PLAN_BIAS_FRAC,
                           &plan) != FT_OK) {
        cli_say("error: plan: %s:%g at L = %llu needs more than 10^9 seeds", pa.quantity, pa.target,
                (unsigned long long)pa.width);
        return EXIT_INPUT;
    }
    cli_output out;
    (void)cli_output_open(&out, NULL, NULL);
    print_plan(out.f, &pa, &lo, &hi, u, &plan);
    return cli_output_close(&out, true);
}
