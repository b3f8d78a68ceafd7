/* cmd_map.c - frictris scene, check and loads: a scene as it will run
 * (spec/FORMATS.md section 1), a map's statistics (section 5) and its loads
 * as it stands (section 4). */
#include "cmd.h"
#include "util.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

int cmd_scene(int argc, char **argv)
{
    cli_options op;
    ft_scene scene;
    cli_scene_origin origin;
    int status = cli_scene_of_args(argc, argv, "set", &op, &scene, &origin);
    /* The scene that would run: with init = map, the map's box. */
    ft_config *initial = NULL;
    if (status == 0)
        status = cli_load_initial(&scene, &origin, &initial);
    ft_config_free(initial);
    /* An absolute map path, so that the printed scene runs from anywhere. */
    char absolute[PATH_MAX];
    if (status == 0 && scene.params.init == FT_INIT_MAP &&
        realpath(scene.init_map, absolute) != NULL && ft_scene_set_map(&scene, absolute) != FT_OK) {
        cli_say("error: %s", ft_error_message(FT_ERR_NOMEM));
        status = EXIT_RUNTIME;
    }
    if (status == 0) {
        cli_output out;
        (void)cli_output_open(&out, NULL, NULL);
        (void)ft_scene_write(&scene, out.f);
        status = cli_output_close(&out, true);
    }
    ft_scene_clear(&scene);
    return status;
}

/* The common part of check and loads: the map, and its loads as it stands
 * (R10) for the w_c, q, engine and precision set.  On success the caller
 * releases both. */
static int map_command(int argc, char **argv, ft_config **cfg, ft_scene *scene, ft_loads *loads)
{
    cli_options op;
    ft_scene_init(scene);
    int status = cli_parse_options(argc, argv, 2, "set", &op);
    if (status != 0)
        return status;
    if (op.positional == NULL)
        return cli_usage_error("%s needs a map file", argv[1]);
    cli_scene_origin origin;
    memset(&origin, 0, sizeof origin);
    status = cli_apply_sets(&op, scene, FT_KEY_W_C | FT_KEY_Q | FT_KEY_ENGINE | FT_KEY_PRECISION,
                            &origin);
    if (status == 0)
        status = cli_load_map(op.positional, NULL, cfg);
    if (status == 0 &&
        (status = cli_exact_guard(&scene->params, *cfg, op.positional, &origin.at[3])) != 0)
        ft_config_free(*cfg); /* R15: exact's memory bounded first */
    if (status != 0)
        return status;
    /* R14, R15: the engine and the arithmetic asked for (the same bits for
     * engine = fast; the check refused fast with another precision) */
    ft_sim_options options;
    memset(&options, 0, sizeof options);
    options.exact = ft_exact_backend();
    ft_error err = ft_loads_init(loads, *cfg);
    if (err == FT_OK)
        err = ft_sim_loads_of(&scene->params, &options, *cfg, loads);
    if (err != FT_OK) {
        ft_loads_clear(loads);
        ft_config_free(*cfg);
        cli_say("error: %s", ft_error_message(err));
        return EXIT_RUNTIME;
    }
    return 0;
}

/* check's statistics (FORMATS.md section 5). */
static void print_check(FILE *f, const ft_config *cfg, const ft_scene *scene, const ft_loads *loads)
{
    size_t n = ft_config_grain_count(cfg), sites = ft_config_site_count(cfg);
    size_t unstable = ft_config_unstable_count(cfg);
    const ft_totals *t = &loads->totals;
    fprintf(f, "width %ld\nheight %ld\nsites %zu\nN %zu\n", (long)ft_config_width(cfg),
            (long)ft_config_height(cfg), sites, n);
    fprintf(f, "fill %.17g\nrho %.17g\n", (double)n / (double)sites, ft_config_bottom_density(cfg));
    fprintf(f, "relaxed %s\nunstable %zu\n", unstable == 0 ? "yes" : "no", unstable);
    if (isinf(scene->params.w_c))
        fprintf(f, "w_c inf\n");
    else
        fprintf(f, "w_c %.17g\n", scene->params.w_c);
    fprintf(f, "q %.17g\nfrozen %zu\nR %.17g\nphi %.17g\n", scene->params.q, t->n_frozen,
            n ? (t->WL + t->WR) / (double)n : 0.0, n ? (double)t->n_frozen / (double)n : 0.0);
    fprintf(f, "F %.17g\nWL %.17g\nWR %.17g\nU %.17g\n", t->F, t->WL, t->WR, t->U);
}

/* loads's dump (FORMATS.md section 4). */
static void print_loads(FILE *f, const ft_config *cfg, const ft_scene *scene, const ft_loads *loads)
{
    (void)scene;
    (void)ft_loads_dump_write(cfg, loads, f);
}

/* check and loads: the map and its loads, printed by print on stdout. */
static int map_output(int argc, char **argv,
                      void (*print)(FILE *, const ft_config *, const ft_scene *, const ft_loads *))
{
    ft_config *cfg = NULL;
    ft_scene scene;
    ft_loads loads;
    int status = map_command(argc, argv, &cfg, &scene, &loads);
    if (status == 0) {
        cli_output out;
        (void)cli_output_open(&out, NULL, NULL);
        print(out.f, cfg, &scene, &loads);
        ft_loads_clear(&loads);
        ft_config_free(cfg);
        status = cli_output_close(&out, true);
    }
    ft_scene_clear(&scene);
    return status;
}

int cmd_check(int argc, char **argv) { return map_output(argc, argv, print_check); }

int cmd_loads(int argc, char **argv) { return map_output(argc, argv, print_loads); }
