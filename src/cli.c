/* cli.c - the frictris program: subcommands over the library.
 *
 * Data goes to stdout or to files; messages go to stderr.  Output files are
 * written through a temporary file in the same directory and renamed into
 * place only when complete, so that a failed run never leaves a truncated
 * file where a good one stood.  Exit status: 0 success, 1 runtime failure
 * (an output device that fails, no memory), 2 bad usage or bad input. */
#include "cli.h"

#include "cli_fit.h"
#include "cli_paper.h"
#include "cli_render.h"
#include "cli_sweep.h"
#include "cli_util.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

/* -------------------------------------------------------------- help */

static const char usage_text[] =
    "usage: frictris COMMAND [ARGS]\n"
    "\n"
    "The friction Tetris model of granular compaction (spec/MODEL.md " FT_SPEC_VERSION ").\n"
    "\n"
    "commands:\n"
    "  run [SCENE] [--set KEY=VALUE]... [--trace FILE] [--final-map FILE]\n"
    "      [--final-loads FILE] [--draws FILE]\n"
    "        Run a scene (default: the embedded default scene) and write its\n"
    "        trace (CSV, stdout by default) and, if asked, the final map and\n"
    "        the final configuration's loads, and a log of every draw.\n"
    "  scene [SCENE] [--set KEY=VALUE]...\n"
    "        Print the scene as it will run, every key spelled out.\n"
    "  check MAP [--set w_c=W] [--set q=Q]\n"
    "        Check a map file and print its statistics.\n"
    "  loads MAP [--set w_c=W] [--set q=Q]\n"
    "        Print the R10 loads of a map as it stands, exactly (\"%a\").\n"
    "  render MAP --png FILE [--view grains|frozen|loads] [--set w_c=W] [--set q=Q]\n"
    "      [--cell PX]\n"
    "        Draw a map as a PNG picture: grains grey by orientation, the\n"
    "        frozen grains (load >= w_c), or grains coloured by load.\n"
    "  verify VECTOR [--trace F] [--map F] [--loads F] [--draws F] [--vectors DIR]\n"
    "        Compare another implementation's outputs with a test vector of\n"
    "        spec/vectors/ (e.g. trajectories/tap-wc12): PASS, or the first\n"
    "        divergence and the rule that governs it (exit 1).\n"
    "  sweep SWEEP [-j N] [--shard I/N] [--out DIR] [--status]\n"
    "        Run every unfinished run of a sweep (a grid of scenes), N at a\n"
    "        time; resumable; --shard runs every N-th run from the I-th.\n"
    "  fit TRACE... | fit --sweep DIR [--out DIR] [--seeds FIRST:COUNT] [--taps T]\n"
    "        The paper's fits (spec/ANALYSIS.md): F1 on traces, or every point\n"
    "        of a sweep with F1-F5, tables in DIR/analysis; --seeds and --taps\n"
    "        take some replicates and the first T taps only.\n"
    "  paper [--quick | --full] [--out DIR] [-j N]\n"
    "        Reproduce the paper's nine figures and numbers: sweeps, fits,\n"
    "        pictures, plots and DIR/report.md (spec/ANALYSIS.md).\n"
    "  merge SWEEP OUT DIR...\n"
    "        Check that shards' folders hold every run once; copy into OUT.\n"
    "  vectors DIR\n"
    "        Write every test vector into DIR (what spec/vectors/ holds).\n"
    "  help, --help     This text.\n"
    "  version, --version\n"
    "\n"
    "scene keys (spec/FORMATS.md): width height w_c p_up q seed taps init\n"
    "max_grains schedule record\n"
    "\n"
    "exit status: 0 success, 1 runtime failure, 2 bad usage or bad input\n";

/* ------------------------------------------------------------ run */

static int cmd_run(int argc, char **argv)
{
    cli_options op;
    int status = cli_parse_options(argc, argv, 2, "set trace final-map final-loads draws", &op);
    ft_scene scene;
    cli_scene_origin origin;
    if (status == 0)
        status = cli_load_scene(op.positional, &scene, &origin);
    if (status == 0)
        status = cli_apply_sets(&op, &scene, 0, &origin);
    if (status != 0)
        return status;

    return cli_run(&scene, &origin, op.trace, op.final_map, op.final_loads, op.draws,
                   isatty(STDERR_FILENO));
}

/* ---------------------------------------------------- vectors, verify */

static int cmd_vectors(int argc, char **argv)
{
    if (argc != 3 || argv[2][0] == '-')
        return cli_usage_error("usage: frictris vectors DIR");
    ft_diag diag;
    ft_error err = ft_vectors_generate(argv[2], &diag);
    if (err != FT_OK)
        return cli_report(&diag);
    return 0;
}

#ifndef FT_VECTORS_DIR
#define FT_VECTORS_DIR "spec/vectors"
#endif

static int cmd_verify(int argc, char **argv)
{
    cli_options op;
    int status = cli_parse_options(argc, argv, 2, "trace map loads draws vectors", &op);
    if (status != 0)
        return status;
    if (op.positional == NULL)
        return cli_usage_error("verify needs a vector's name, e.g. trajectories/tap-wc12, "
                           "loads/worked-example.wc3-q0.5 or rain/L10-H10-seed1-maxnone");
    const char *dir = op.vectors ? op.vectors : FT_VECTORS_DIR;
    const char *name = op.positional;
    enum { TRAJ, LOADS, RAIN } kind = TRAJ;
    if (strncmp(name, "trajectories/", 13) == 0)
        name += 13;
    else if (strncmp(name, "loads/", 6) == 0) {
        kind = LOADS;
        name += 6;
    } else if (strncmp(name, "rain/", 5) == 0) {
        kind = RAIN;
        name += 5;
    }
    if (name[0] == '\0' || strchr(name, '/') != NULL)
        return cli_usage_error("'%s' is not a vector's name", op.positional);
    bool any = op.trace || op.map || op.loads || op.draws;
    if (!any || (kind == LOADS && (op.trace || op.map || op.draws)) ||
        (kind == RAIN && (op.trace || op.loads || op.draws)) || (kind == TRAJ && op.loads))
        return cli_usage_error("verify %s takes %s", op.positional,
                           kind == TRAJ ? "--trace, --map and/or --draws"
                           : kind == LOADS ? "--loads" : "--map");
    char path[PATH_MAX + 64];
    struct { const char *actual, *ext, *what; } checks[4] = {
        {op.trace, "csv", "trace"}, {op.map, "map", "map"}, {op.loads, "loads", "loads"},
        {op.draws, "draws", "draws"}};
    const char *sub = kind == TRAJ ? "trajectories" : kind == LOADS ? "loads" : "rain";
    /* The vector must exist, whatever is compared. */
    snprintf(path, sizeof path, "%s/%s/%s.%s", dir, sub, name,
             kind == TRAJ ? "csv" : kind == LOADS ? "loads" : "map");
    if (access(path, R_OK) != 0)
        return cli_usage_error("no vector '%s' in %s (see %s/index.json)", op.positional, dir, dir);
    int failed = 0;
    for (int k = 0; k < 4; k++) {
        if (checks[k].actual == NULL)
            continue;
        snprintf(path, sizeof path, "%s/%s/%s.%s", dir, sub, name, checks[k].ext);
        ft_verdict v;
        ft_diag diag;
        ft_diag_clear(&diag);
        ft_error err;
        if (access(path, R_OK) != 0)
            return cli_usage_error("vector '%s' has no %s (%s)", op.positional, checks[k].what, path);
        switch (k) {
        case 0: err = ft_verify_trace(path, checks[k].actual, &v, &diag); break;
        case 1:
            err = ft_verify_map(path, checks[k].actual,
                                kind == RAIN ? "the rain (R8, with R6's draws and R7's falls)"
                                             : "the final configuration after the last tap (R11: "
                                               "excitation (c), relaxation (d) with R7's falls)",
                                &v, &diag);
            break;
        case 2: err = ft_verify_loads(path, checks[k].actual, &v, &diag); break;
        default: err = ft_verify_draws(path, checks[k].actual, &v, &diag); break;
        }
        if (err != FT_OK)
            return cli_report(&diag);
        ft_verdict_print(&v, checks[k].what, stdout);
        failed |= !v.pass;
    }
    if (fflush(stdout) != 0)
        return EXIT_RUNTIME;
    return failed ? EXIT_RUNTIME : 0;
}

static int cmd_scene(int argc, char **argv)
{
    cli_options op;
    int status = cli_parse_options(argc, argv, 2, "set", &op);
    ft_scene scene;
    cli_scene_origin origin;
    if (status == 0)
        status = cli_load_scene(op.positional, &scene, &origin);
    if (status == 0)
        status = cli_apply_sets(&op, &scene, 0, &origin);
    if (status != 0)
        return status;
    /* The scene that would run: with init = map, the map's box. */
    ft_config *initial = NULL;
    status = cli_load_initial(&scene, &origin, &initial);
    ft_config_free(initial);
    if (status != 0)
        return status;
    /* An absolute map path, so that the printed scene runs from anywhere. */
    char absolute[PATH_MAX];
    if (scene.init == FT_INIT_MAP && realpath(scene.init_map, absolute) != NULL)
        snprintf(scene.init_map, sizeof scene.init_map, "%s", absolute);
    cli_output out;
    (void)cli_output_open(&out, NULL, NULL);
    (void)ft_scene_write(&scene, out.f);
    return cli_output_close(&out, true);
}

/* The common part of check and loads: the map, w_c and q, and the map's
 * loads as it stands (R10).  On success the caller releases both. */
static int map_command(int argc, char **argv, ft_config **cfg, ft_scene *scene,
                       ft_loads *loads)
{
    cli_options op;
    int status = cli_parse_options(argc, argv, 2, "set", &op);
    if (status != 0)
        return status;
    if (op.positional == NULL)
        return cli_usage_error("%s needs a map file", argv[1]);
    ft_scene_default(scene);
    status = cli_apply_sets(&op, scene, FT_KEY_W_C | FT_KEY_Q | FT_KEY_ENGINE | FT_KEY_PRECISION, NULL);
    if (status == 0)
        status = cli_load_map(op.positional, NULL, cfg);
    if (status != 0)
        return status;
    ft_error err = ft_loads_init(loads, *cfg);
    /* R14, R15: the engine and the arithmetic asked for (equal bits for
     * engine = fast; validation refused fast with another precision) */
    if (err == FT_OK && scene->engine == FT_ENGINE_FAST)
        err = ft_loads_compute_fast(*cfg, scene->w_c, scene->q, loads);
    else if (err == FT_OK)
        err = ft_loads_compute_in(*cfg, scene->w_c, scene->q, scene->precision, loads);
    if (err != FT_OK) {
        ft_loads_release(loads);
        ft_config_free(*cfg);
        cli_say("error: %s", ft_error_message(err));
        return EXIT_RUNTIME;
    }
    return 0;
}

static int cmd_check(int argc, char **argv)
{
    ft_config *cfg = NULL;
    ft_scene scene;
    ft_loads loads;
    int status = map_command(argc, argv, &cfg, &scene, &loads);
    if (status != 0)
        return status;
    size_t n = ft_config_grain_count(cfg), sites = ft_config_site_count(cfg);
    size_t unstable = ft_config_unstable_count(cfg);
    const ft_totals *t = &loads.totals;
    cli_output out;
    (void)cli_output_open(&out, NULL, NULL);
    fprintf(out.f, "width %ld\nheight %ld\nsites %zu\nN %zu\n", (long)ft_config_width(cfg),
            (long)ft_config_height(cfg), sites, n);
    fprintf(out.f, "fill %.17g\nrho %.17g\n", (double)n / (double)sites,
            ft_config_bottom_density(cfg));
    fprintf(out.f, "relaxed %s\nunstable %zu\n", unstable == 0 ? "yes" : "no", unstable);
    if (isinf(scene.w_c))
        fprintf(out.f, "w_c inf\n");
    else
        fprintf(out.f, "w_c %.17g\n", scene.w_c);
    fprintf(out.f, "q %.17g\nfrozen %zu\nR %.17g\nphi %.17g\n", scene.q, t->n_frozen,
            n ? (t->WL + t->WR) / (double)n : 0.0, n ? (double)t->n_frozen / (double)n : 0.0);
    fprintf(out.f, "F %.17g\nWL %.17g\nWR %.17g\nU %.17g\n", t->F, t->WL, t->WR, t->U);
    ft_loads_release(&loads);
    ft_config_free(cfg);
    return cli_output_close(&out, true);
}

static int cmd_loads(int argc, char **argv)
{
    ft_config *cfg = NULL;
    ft_scene scene;
    ft_loads loads;
    int status = map_command(argc, argv, &cfg, &scene, &loads);
    if (status != 0)
        return status;
    cli_output out;
    (void)cli_output_open(&out, NULL, NULL);
    (void)ft_loads_write(cfg, &loads, out.f);
    ft_loads_release(&loads);
    ft_config_free(cfg);
    return cli_output_close(&out, true);
}

int ft_cli_main(int argc, char **argv)
{
    cli_install_signal_cleanup();
    if (argc < 2)
        return cli_usage_error("no command given");
    const char *cmd = argv[1];
    if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
        cli_output out; /* stdout, so that a write error is reported */
        (void)cli_output_open(&out, NULL, NULL);
        fputs(usage_text, out.f);
        return cli_output_close(&out, true);
    }
    if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "version") == 0) {
        cli_output out;
        (void)cli_output_open(&out, NULL, NULL);
        fprintf(out.f, "frictris %s (spec %s)\n", FT_VERSION, FT_SPEC_VERSION);
        return cli_output_close(&out, true);
    }
    if (strcmp(cmd, "run") == 0)
        return cmd_run(argc, argv);
    if (strcmp(cmd, "scene") == 0)
        return cmd_scene(argc, argv);
    if (strcmp(cmd, "check") == 0)
        return cmd_check(argc, argv);
    if (strcmp(cmd, "loads") == 0)
        return cmd_loads(argc, argv);
    if (strcmp(cmd, "vectors") == 0)
        return cmd_vectors(argc, argv);
    if (strcmp(cmd, "sweep") == 0)
        return ft_cli_sweep(argc, argv);
    if (strcmp(cmd, "fit") == 0)
        return ft_cli_fit(argc, argv);
    if (strcmp(cmd, "paper") == 0)
        return ft_cli_paper(argc, argv);
    if (strcmp(cmd, "render") == 0)
        return ft_cli_render(argc, argv);
    if (strcmp(cmd, "merge") == 0)
        return ft_cli_merge(argc, argv);
    if (strcmp(cmd, "verify") == 0)
        return cmd_verify(argc, argv);
    return cli_usage_error("unknown command '%s'", cmd);
}
