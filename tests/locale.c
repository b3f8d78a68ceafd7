/* locale.c - every format the libraries write (spec/FORMATS.md: scene,
 * map, trace, loads dump, draw log, checkpoint, sweep file, sweep index,
 * manifest; ANALYSIS.md's tables and fit lines; conform's scenes and
 * verdicts; the vectors folder; the diagnostics), written through the
 * public API under the C locale, then under de_DE.UTF-8 and fr_FR.UTF-8,
 * whose decimal point is a comma: the bytes must be the C locale's, and
 * each reads back under each locale (issue 22, bug 5; FORMATS.md section 0,
 * "Locale").  A locale that is not installed fails the test: run
 * .ci/install-deps, which generates both. */
#include "frictris/frictris.h"

#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int failures;

#define CHECK(cond, ...)                                                                           \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "locale: %s: ", current);                                              \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
            failures++;                                                                            \
        }                                                                                          \
    } while (0)

static const char *current = "C";

/* The whole output: "== NAME ==" then the bytes of each format. */
typedef struct doc {
    char *text;
    size_t len;
    FILE *f;
} doc;

/* A memory stream for one format; done() appends it to the doc. */
typedef struct part {
    char *text;
    size_t len;
    FILE *f;
} part;

static void begin(part *p)
{
    p->text = NULL;
    p->len = 0;
    p->f = open_memstream(&p->text, &p->len);
    if (p->f == NULL) {
        perror("locale: open_memstream");
        exit(1);
    }
}

static void done(doc *d, const char *name, part *p)
{
    fclose(p->f);
    fprintf(d->f, "== %s ==\n", name);
    fwrite(p->text, 1, p->len, d->f);
    free(p->text);
    p->text = NULL;
}

/* ---------------------------------------------- the sweep analysis */

/* Run r of the synthetic sweep: box L, w_c; its trace follows F1's law
 * around F2's tanh, with a fixed noise. */
static const char *const wcs[6] = {"2", "4", "8", "16", "32", "64"};

static ft_error load(void *ctx, size_t folder, const char *trace, ft_trace *tr, ft_diag *diag)
{
    (void)ctx;
    unsigned r = (unsigned)atoi(trace + 6); /* "runs/rN.csv" */
    double L = r < 12 ? 20 : 40, wc = atof(wcs[(r / 2) % 6]);
    double rho_inf = 0.8 + 0.05 * tanh((log(wc) - log(0.45 * L)) / 0.5);
    unsigned long s = 1000 * folder + 17 * r + 1;
    part p;
    begin(&p);
    ft_trace_write_header(FT_REC_ALL, p.f);
    for (uint64_t t = 0; t < 2000; t++) {
        s = s * 6364136223846793005ul + 1442695040888963407ul;
        double noise = ((double)(s >> 33) / 2147483648.0 - 0.5) * 0.004;
        ft_obs o = {0};
        o.t = t;
        o.rho = rho_inf - 0.1 / (1 + log(1 + (double)t)) + noise;
        o.mu = 0.25 + noise;
        o.R = 0.5 + noise;
        o.phi = 0.1 + noise;
        o.N = 100;
        ft_trace_write_line(FT_REC_ALL, &o, p.f);
    }
    fclose(p.f);
    ft_error err = ft_trace_parse(p.text, p.len, trace, tr, diag);
    free(p.text);
    return err;
}

static void analysis(doc *d)
{
    char text[4096];
    size_t n = (size_t)snprintf(text, sizeof text, "run,width,w_c,seed,trace\n");
    for (unsigned r = 0; r < 24; r++)
        n += (size_t)snprintf(text + n, sizeof text - n, "%u,%s,%s,%u,runs/r%u.csv\n", r,
                              r < 12 ? "20" : "40", wcs[(r / 2) % 6], 1 + r % 2, r);
    ft_sweep_index *idx = NULL;
    ft_diag dg;
    ft_sweep_analysis *a = NULL;
    const char *folders[1] = {"sweep"};
    CHECK(ft_sweep_index_parse(text, n, "index.csv", &idx, &dg) == FT_OK, "index: %s", dg.text);
    CHECK(ft_sweep_analysis_new((const ft_sweep_index *const *)&idx, folders, 1, &a, &dg) == FT_OK,
          "analysis: %s", dg.text);
    CHECK(ft_sweep_analysis_run(a, 0, 0, load, NULL, &dg) == FT_OK, "run: %s", dg.text);
    part p;
    begin(&p);
    ft_sweep_analysis_write_points(a, p.f);
    done(d, "points.csv", &p);
    begin(&p);
    ft_sweep_analysis_write_thresholds(a, p.f);
    done(d, "thresholds.csv", &p);
    begin(&p);
    ft_sweep_analysis_write_summary(a, p.f);
    done(d, "summary.txt", &p);
    begin(&p);
    ft_sweep_analysis_write_windows(a, 0, p.f);
    ft_sweep_analysis_write_mobility(a, 0, p.f);
    done(d, "windows, mobility", &p);
    begin(&p);
    ft_sweep_analysis_write_laws(a, p.f);
    ft_sweep_analysis_write_walls(a, p.f);
    ft_sweep_analysis_write_walls_at_threshold(a, p.f);
    done(d, "laws, walls", &p);
    begin(&p);
    ft_sweep_analysis_print_boxes(a, p.f);
    ft_sweep_analysis_print_summary(a, p.f);
    done(d, "fit --sweep", &p);
    ft_sweep_analysis_free(a);
    ft_sweep_index_free(idx);
}

/* ------------------------------------------------------ the formats */

static void fits(doc *d)
{
    double x[8], y[8], t[8], rho[8];
    for (int i = 0; i < 8; i++) {
        x[i] = 1 + i;
        y[i] = 0.5 + 1.25 * x[i] + (i % 3 - 1) * 0.01;
        t[i] = 10.0 * (i + 1);
        rho[i] = 0.625;
    }
    ft_fit_result r;
    part p;
    begin(&p);
    ft_fit_line(x, y, NULL, 8, 0, &r);
    ft_fit_print(&r, "F3", p.f);
    ft_fit_inverse_log(t, rho, NULL, 8, &r); /* "every rho is 0.625" */
    ft_fit_print(&r, "F1", p.f);
    done(d, "fits", &p);
}

/* The model's formats: scene, trace, draw log, map, loads dump,
 * checkpoint; each read back. */
static void model_formats(doc *d, char **trace_text, size_t *trace_len)
{
    static const char *const sets[] = {
        "width=8", "height=6", "w_c=2.5", "p_up=0.3",
        "q=0.7",   "seed=7",   "taps=30", "record=rho,mu,R,phi,N,mu_pile"};
    ft_scene sc, back;
    ft_diag dg;
    ft_scene_init(&sc);
    for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++)
        CHECK(ft_scene_set(&sc, sets[k], "--set", NULL, &dg) == FT_OK, "%s: %s", sets[k], dg.text);
    part p, draws;
    begin(&p);
    ft_scene_set(&sc, "q=2", "--set", NULL, &dg); /* a diagnostic with "%g" */
    fprintf(p.f, "%s\n", dg.text);
    ft_scene_write(&sc, p.f);
    fflush(p.f);
    ft_scene_init(&back);
    ft_scene_keys keys;
    const char *st = strchr(p.text, '\n') + 1;
    CHECK(ft_scene_parse(&back, st, strlen(st), "s.scene", ".", &keys, &dg) == FT_OK &&
              back.params.w_c == 2.5 && back.params.p_up == 0.3 && back.params.q == 0.7,
          "the scene does not read back: %s", dg.text);
    char *scene_text = strdup(st);
    done(d, "scene", &p);

    begin(&draws);
    ft_drawlog *log = NULL;
    ft_sim_options opt = {0};
    ft_sim *sim = NULL;
    CHECK(ft_drawlog_new(draws.f, &sc.params, &log) == FT_OK, "drawlog");
    ft_drawlog_attach(log, &opt);
    CHECK(ft_sim_new(&sc.params, NULL, &opt, &sim) == FT_OK, "sim");
    begin(&p);
    ft_trace_write_header(sc.params.record, p.f);
    ft_trace_write_line(sc.params.record, ft_sim_observe(sim), p.f);
    for (uint64_t k = 0; k < sc.params.taps; k++) {
        ft_sim_tap(sim);
        ft_trace_write_line(sc.params.record, ft_sim_observe(sim), p.f);
    }
    fflush(p.f);
    ft_trace tr = {0};
    CHECK(ft_trace_parse(p.text, p.len, "t.csv", &tr, &dg) == FT_OK && tr.n == 31 &&
              tr.rho[30] == ft_sim_observe(sim)->rho,
          "the trace does not read back: %s", dg.text);
    ft_trace_clear(&tr);
    *trace_text = malloc(p.len + 1);
    memcpy(*trace_text, p.text, p.len + 1);
    *trace_len = p.len;
    done(d, "trace", &p);
    ft_drawlog_free(log);
    done(d, "draw log", &draws);

    const ft_config *cfg = ft_sim_config(sim);
    begin(&p);
    ft_map_write(cfg, p.f);
    fflush(p.f);
    ft_config *cb = NULL;
    CHECK(ft_map_parse(p.text, p.len, "m.map", &cb, &dg) == FT_OK, "the map: %s", dg.text);
    ft_config_free(cb);
    done(d, "map", &p);

    ft_loads ld;
    ft_loads_dump dump;
    begin(&p);
    CHECK(ft_loads_init(&ld, cfg) == FT_OK && ft_loads_compute(cfg, 2.5, 0.7, &ld) == FT_OK,
          "loads");
    ft_loads_dump_write(cfg, &ld, p.f);
    fflush(p.f);
    CHECK(ft_loads_dump_parse(p.text, p.len, "l.loads", &dump, &dg) == FT_OK &&
              dump.totals.F == ld.totals.F && dump.totals.U == ld.totals.U,
          "the loads dump does not read back: %s", dg.text);
    ft_loads_dump_clear(&dump);
    ft_loads_clear(&ld);
    done(d, "loads dump", &p);

    ft_checkpoint c, cr;
    ft_checkpoint_init(&c);
    ft_checkpoint_of_sim(&c, sim);
    c.scene_text = scene_text;
    c.scene = sc; /* borrowed: not cleared with c */
    c.trace_bytes = *trace_len;
    c.trace_sum = ft_checksum(FT_CHECKSUM_INIT, *trace_text, *trace_len);
    CHECK(ft_config_copy(cfg, &c.cfg) == FT_OK, "config copy");
    begin(&p);
    ft_checkpoint_write(&c, p.f);
    fflush(p.f);
    ft_checkpoint_init(&cr);
    CHECK(ft_checkpoint_parse(p.text, p.len, "c.ckpt", &cr, &dg) == FT_OK &&
              cr.last.rho == c.last.rho && cr.last.mu_pile == c.last.mu_pile,
          "the checkpoint does not read back: %s", dg.text);
    ft_checkpoint_clear(&cr);
    ft_scene_init(&c.scene);
    ft_checkpoint_clear(&c);
    done(d, "checkpoint", &p);
    ft_sim_free(sim);
    ft_scene_clear(&sc);
    ft_scene_clear(&back);
}

/* The sweep file, its index and the manifest; each read back. */
static void sweep_formats(doc *d)
{
    static const char text[] = "seed = 3\nseeds = 2\nw_c = 2.5 3.25 inf\nq = 0.125 0.7\n";
    ft_sweep *sw = NULL;
    ft_diag dg;
    CHECK(ft_sweep_parse(text, strlen(text), "s.sweep", ".", &sw, &dg) == FT_OK, "sweep: %s",
          dg.text);
    if (sw == NULL)
        return;
    part p;
    begin(&p);
    ft_sweep_write(sw, p.f);
    fflush(p.f);
    ft_sweep *back = NULL;
    CHECK(ft_sweep_parse(p.text, p.len, "w.sweep", ".", &back, &dg) == FT_OK &&
              ft_sweep_runs(back) == 12,
          "the sweep does not read back: %s", dg.text);
    ft_sweep_free(back);
    done(d, "sweep file", &p);
    begin(&p);
    ft_sweep_index_write(sw, p.f);
    fflush(p.f);
    ft_sweep_index *idx = NULL;
    CHECK(ft_sweep_index_parse(p.text, p.len, "index.csv", &idx, &dg) == FT_OK &&
              strcmp(ft_sweep_index_cell(idx, 0, 1), "2.5") == 0,
          "the index does not read back: %s", dg.text);
    ft_sweep_index_free(idx);
    ft_manifest_file f = {(uint64_t)p.len, ft_checksum(FT_CHECKSUM_INIT, p.text, p.len)};
    done(d, "index.csv", &p);
    begin(&p);
    ft_manifest_run run = {"q=0.125_w_c=2.5", {123, 0xabcdefu}, {0, 0}, 0, 0};
    ft_manifest_write_head(text, "w_c = 2.5\n", NULL, f, p.f);
    ft_manifest_write_run(&run, p.f);
    fflush(p.f);
    ft_manifest *m = NULL;
    CHECK(ft_manifest_parse(p.text, p.len, "MANIFEST", &m, &dg) == FT_OK, "manifest: %s", dg.text);
    ft_manifest_free(m);
    done(d, "manifest", &p);
    ft_sweep_free(sw);
}

static void conformance(doc *d, const char *trace, size_t len)
{
    ft_conform_scene cs = {0};
    part p;
    begin(&p);
    if (ft_conform_scene_random(5, 3, &cs) == FT_OK) {
        cs.w_c = 2.5;
        ft_conform_scene_write(&cs, "m.map", "a random scene", p.f);
        char line[512];
        ft_conform_scene_describe(&cs, line, sizeof line);
        fprintf(p.f, "%s\n", line);
    }
    ft_conform_scene_clear(&cs);
    /* a verdict on a trace whose last value differs */
    char *other = malloc(len + 1);
    memcpy(other, trace, len + 1);
    other[len - 2] = other[len - 2] == '1' ? '2' : '1';
    ft_verify_file e = {"e.csv", trace, len}, a = {"a.csv", other, len};
    ft_verdict v;
    ft_verify_trace(&e, &a, &v);
    ft_verdict_print(&v, "trace", p.f);
    ft_verify_trace(&e, &e, &v);
    ft_verdict_print(&v, "trace", p.f);
    free(other);
    done(d, "conform", &p);
}

/* Every format under the current locale, as one text. */
static char *everything(size_t *len, const char *vectors_dir)
{
    doc d = {NULL, 0, NULL};
    d.f = open_memstream(&d.text, &d.len);
    char *trace = NULL;
    size_t trace_len = 0;
    model_formats(&d, &trace, &trace_len);
    sweep_formats(&d);
    fits(&d);
    analysis(&d);
    conformance(&d, trace, trace_len);
    free(trace);
    ft_diag dg;
    CHECK(ft_vectors_generate(vectors_dir, &dg) == FT_OK, "vectors: %s", dg.text);
    fclose(d.f);
    *len = d.len;
    return d.text;
}

/* The first format where a differs from b. */
static void report(const char *a, size_t na, const char *b, size_t nb)
{
    size_t i = 0;
    while (i < na && i < nb && a[i] == b[i])
        i++;
    const char *s = a + i;
    while (s > a && !(s[0] == '=' && s[1] == '=' && (s == a || s[-1] == '\n')))
        s--;
    fprintf(stderr, "locale: %s: the bytes differ from the C locale's at byte %zu, in %.40s\n",
            current, i, s);
    fprintf(stderr, "  C:      %.80s\n  %s: %.80s\n", a + i, current, b + i);
    failures++;
}

int main(void)
{
    static const char *const locales[] = {"de_DE.UTF-8", "fr_FR.UTF-8"};
    char base[] = "/tmp/frictris-locale.XXXXXX";
    if (mkdtemp(base) == NULL) {
        perror("locale: mkdtemp");
        return 1;
    }
    char dir[3][64], cmd[256];
    for (int k = 0; k < 3; k++)
        snprintf(dir[k], sizeof dir[k], "%s/v%d", base, k);
    size_t n0 = 0;
    char *c = everything(&n0, dir[0]);
    for (int k = 0; k < 2; k++) {
        current = locales[k];
        if (setlocale(LC_ALL, locales[k]) == NULL) {
            fprintf(stderr,
                    "locale: the locale %s is not installed: run .ci/install-deps (it "
                    "generates de_DE.UTF-8 and fr_FR.UTF-8)\n",
                    locales[k]);
            failures++;
            continue;
        }
        char probe[16];
        snprintf(probe, sizeof probe, "%.1f", 2.5);
        CHECK(strcmp(probe, "2,5") == 0, "printf writes %s: not a comma locale", probe);
        size_t n = 0;
        char *t = everything(&n, dir[k + 1]);
        if (n != n0 || memcmp(c, t, n) != 0)
            report(c, n0, t, n);
        free(t);
        setlocale(LC_ALL, "C");
        snprintf(cmd, sizeof cmd, "diff -r %s %s >&2", dir[0], dir[k + 1]);
        CHECK(system(cmd) == 0, "the vectors differ from the C locale's (diff above)");
    }
    free(c);
    snprintf(cmd, sizeof cmd, "rm -rf %s", base);
    if (system(cmd) != 0)
        fprintf(stderr, "locale: could not remove %s\n", base);
    if (failures > 0) {
        fprintf(stderr, "locale: %d failure(s)\n", failures);
        return 1;
    }
    printf("locale: every format has the C locale's bytes under de_DE.UTF-8 and fr_FR.UTF-8, "
           "and reads back\n");
    return 0;
}
