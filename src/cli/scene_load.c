/* scene_load.c - scenes as the program reads them: a scene file (or the
 * embedded defaults), the places where its width, height and init are set
 * (for the messages about the map of init = map:PATH, which defines the
 * box), and that map. */
#include "util.h"

#include <stdlib.h>
#include <string.h>

/* ft_scene_parse as a cli_parser: out is a scene_read. */
typedef struct scene_read {
    ft_scene *scene;
    ft_scene_keys keys;
} scene_read;

static ft_error parse_scene(const char *text, size_t len, const char *file, const char *base_dir,
                            void *out, ft_diag *diag)
{
    scene_read *r = out;
    return ft_scene_parse(r->scene, text, len, file, base_dir, &r->keys, diag);
}

int cli_load_scene(const char *path, ft_scene *scene, cli_scene_origin *origin)
{
    ft_scene_init(scene);
    memset(origin, 0, sizeof *origin);
    if (path == NULL)
        return 0; /* the embedded default scene */
    scene_read r = {scene, {0, {0}, {0}}};
    int status = cli_parse_file(path, FT_SCENE_MAX_BYTES, NULL, parse_scene, &r);
    if (status != 0)
        return status;
    const ft_scene_keys keys = r.keys;
    origin->given = keys.given;
    static const size_t key_of[4] = {0, 1, 7, 12}; /* width, height, init, precision */
    for (int k = 0; k < 4; k++)
        if (keys.given & (1u << key_of[k]))
            ft_diag_set(&origin->at[k], FT_OK, path, keys.line[key_of[k]], keys.column[key_of[k]],
                        "%s", "");
    return 0;
}

int cli_scene_of_args(int argc, char **argv, const char *allowed, cli_options *op, ft_scene *scene,
                      cli_scene_origin *origin)
{
    int status = cli_parse_options(argc, argv, 2, allowed, op);
    if (status != 0) {
        ft_scene_init(scene);
        return status;
    }
    status = cli_load_scene(op->positional, scene, origin);
    return status != 0 ? status : cli_apply_sets(op, scene, 0, origin);
}

int cli_load_initial(ft_scene *scene, const cli_scene_origin *origin, ft_config **initial)
{
    *initial = NULL;
    if (scene->params.init != FT_INIT_MAP)
        return 0;
    int status = cli_load_map(scene->init_map, &origin->at[2], initial);
    if (status != 0)
        return status;
    int32_t w = ft_config_width(*initial), h = ft_config_height(*initial);
    bool bad_w = (origin->given & FT_KEY_WIDTH) && scene->params.width != w;
    bool bad_h = (origin->given & FT_KEY_HEIGHT) && scene->params.height != h;
    if (bad_w || bad_h) {
        /* reported where the scene sets the value that disagrees */
        ft_diag diag = origin->at[bad_w ? 0 : 1];
        diag.code = FT_ERR_RANGE;
        snprintf(diag.text, sizeof diag.text,
                 "%s = %ld disagrees with the map %.300s, which is width %ld x height %ld (leave "
                 "width and height out to take the map's)",
                 bad_w ? "width" : "height",
                 (long)(bad_w ? scene->params.width : scene->params.height), scene->init_map,
                 (long)w, (long)h);
        ft_config_free(*initial);
        *initial = NULL;
        return cli_report(&diag);
    }
    scene->params.width = w;
    scene->params.height = h;
    return 0;
}
