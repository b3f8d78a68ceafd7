/* cmd_render.c - `frictris render`: a map drawn as a PNG (render.h).
 *
 * The conventions are cli.c's (spec/FORMATS.md section 6): one-line
 * messages "frictris: ..." on stderr, exit status 0 success, 1 runtime
 * failure, 2 bad usage or bad input, and the output written to a temporary
 * file beside the destination and renamed into place only when complete.
 * The helpers are the program's shared ones (cli_util.h). */
#include "cmd.h"
#include "util.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------- options */

typedef struct render_args {
    const char *map, *png, *view, *cell;
    const char *sets[256];
    size_t n_sets;
} render_args;

static int parse_args(int argc, char **argv, render_args *ra)
{
    static const char *const names[] = {"png", "view", "set", "cell"};
    memset(ra, 0, sizeof *ra);
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        if (strncmp(a, "--", 2) == 0 && a[2] != '\0') {
            const char *name = a + 2, *eq = strchr(name, '='), *value = NULL;
            size_t nlen = eq ? (size_t)(eq - name) : strlen(name);
            int k = -1;
            for (int j = 0; j < 4; j++)
                if (strlen(names[j]) == nlen && strncmp(names[j], name, nlen) == 0)
                    k = j;
            if (k < 0) {
                static const char *const keys[] = {"w_c", "q"};
                for (int j = 0; j < 2; j++)
                    if (strlen(keys[j]) == nlen && strncmp(keys[j], name, nlen) == 0)
                        return cli_usage_error("unknown option '%s': did you mean --set %s=%s?", a,
                                               keys[j], eq ? eq + 1 : "VALUE");
                return cli_usage_error("unknown option '%s' for this command: render takes --png, "
                                       "--view, --set, --cell",
                                       a);
            }
            if (eq != NULL)
                value = eq + 1;
            else if (i + 1 < argc)
                value = argv[++i];
            else
                return cli_usage_error("option '--%s' needs a value", names[k]);
            const char **slot = k == 0 ? &ra->png : k == 1 ? &ra->view : k == 3 ? &ra->cell : NULL;
            if (slot != NULL && *slot != NULL)
                return cli_usage_error("option '--%s' given twice ('%s' and '%s')", names[k], *slot,
                                       value);
            if (k == 0 && cli_path_check(value, "option '--png'") != 0)
                return EXIT_INPUT;
            switch (k) {
            case 0: ra->png = value; break;
            case 1: ra->view = value; break;
            case 3: ra->cell = value; break;
            default:
                if (ra->n_sets == sizeof ra->sets / sizeof ra->sets[0])
                    return cli_usage_error("too many --set options");
                ra->sets[ra->n_sets++] = value;
                break;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            return cli_usage_error("unknown option '%s'", a);
        } else if (ra->map == NULL) {
            if (cli_path_check(a, "the map file of render") != 0)
                return EXIT_INPUT;
            ra->map = a;
        } else {
            return cli_usage_error(
                "unexpected argument '%s': render takes one map file, and '%s' is already given", a,
                ra->map);
        }
    }
    if (ra->map == NULL)
        return cli_usage_error("render needs a map file");
    if (ra->png == NULL)
        return cli_usage_error("render needs --png FILE (the image to write)");
    return 0;
}

/* The options of ra as render options: --view, --cell, and the --set of
 * w_c and q in order (a later one wins). */
static int make_options(const render_args *ra, ft_render_options *opt)
{
    ft_render_options_init(opt);
    if (ra->view != NULL && ft_render_view_parse(ra->view, &opt->view) != FT_OK) {
        cli_say("--view %s: error: unknown view '%s', must be grains, frozen or loads", ra->view,
                ra->view);
        return EXIT_INPUT;
    }
    if (ra->cell != NULL) {
        const char *c = ra->cell;
        uint64_t v = 0;
        if (!cli_parse_uint(c, strlen(c), FT_RENDER_CELL_MIN, FT_RENDER_CELL_MAX, &v)) {
            cli_say("--cell %s: error: expected an integer in [%d, %d] (the cell size in "
                    "pixels)",
                    c, FT_RENDER_CELL_MIN, FT_RENDER_CELL_MAX);
            return EXIT_INPUT;
        }
        opt->cell = (int)v;
    }
    ft_scene scene;
    ft_scene_init(&scene);
    int status = 0;
    for (size_t i = 0; i < ra->n_sets && status == 0; i++) {
        ft_diag diag;
        unsigned bit = 0;
        if (ft_scene_set(&scene, ra->sets[i], "--set", &bit, &diag) != FT_OK)
            status = cli_report(&diag);
        else if ((bit & ~(unsigned)(FT_KEY_W_C | FT_KEY_Q)) != 0)
            status = cli_usage_error("--set %s: this command takes only w_c and q", ra->sets[i]);
    }
    opt->w_c = scene.params.w_c;
    opt->q = scene.params.q;
    ft_scene_clear(&scene);
    return status;
}

/* -------------------------------------------------------------- render */

int cmd_render(int argc, char **argv)
{
    render_args ra;
    ft_render_options opt;
    int status = parse_args(argc, argv, &ra);
    if (status == 0)
        status = make_options(&ra, &opt);
    ft_config *cfg = NULL;
    if (status == 0)
        status = cli_load_map(ra.map, NULL, &cfg);
    if (status != 0)
        return status;

    uint32_t w = 0, h = 0;
    ft_error err = ft_render_size(cfg, &opt, &w, &h);
    if (err != FT_OK) { /* the options were checked: the image is too large */
        ft_render_options smaller = opt;
        uint32_t sw = 0, sh = 0;
        do /* the largest cell that fits, if one does */
            smaller.cell--;
        while (smaller.cell >= FT_RENDER_CELL_MIN &&
               ft_render_size(cfg, &smaller, &sw, &sh) != FT_OK);
        char advice[96];
        if (smaller.cell > FT_RENDER_CELL_MIN)
            snprintf(advice, sizeof advice, "choose --cell %d or smaller", smaller.cell);
        else if (smaller.cell == FT_RENDER_CELL_MIN) /* none smaller is taken */
            snprintf(advice, sizeof advice, "choose --cell %d, the smallest", smaller.cell);
        else
            snprintf(advice, sizeof advice, "the map is too large to draw whole, even at --cell %d",
                     FT_RENDER_CELL_MIN);
        cli_say("%s: error: the image would be %lu x %lu pixels at --cell %d, over the caps of %lu "
                "pixels a side and %llu bytes; %s",
                ra.map, (unsigned long)w, (unsigned long)h, opt.cell,
                (unsigned long)FT_RENDER_MAX_SIDE, (unsigned long long)FT_RENDER_MAX_BYTES, advice);
        ft_config_free(cfg);
        return cli_exit_status(err);
    }

    cli_output out;
    const char *files[2] = {ra.map, ra.png}, *labels[2] = {"the map", "--png"};
    status = cli_outputs_distinct(files, labels, 2, 3u, 1u); /* not over the map it draws */
    if (status == 0)
        status = cli_output_open(&out, ra.png, "--png");
    if (status != 0) {
        ft_config_free(cfg);
        return status;
    }
    errno = 0;
    err = ft_render_png(cfg, &opt, out.f);
    int saved = errno;
    ft_config_free(cfg);
    if (err != FT_OK) {
        if (err == FT_ERR_IO)
            cli_say("%s: error: write failed: %s", out.path ? out.path : "standard output",
                    strerror(saved ? saved : EIO));
        else
            cli_say("error: %s", ft_error_message(err));
        if (out.path != NULL)
            fclose(out.f);
        out.f = NULL;
        cli_output_commit(&out, false);
        return cli_exit_status(err);
    }
    status = cli_output_finish(&out);
    int committed = cli_output_commit(&out, status == 0);
    return status != 0 ? status : committed;
}
