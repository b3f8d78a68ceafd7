/* fuzz_scene.c - the scene parser (spec/FORMATS.md section 1) on any bytes.
 *
 * Properties: never crashes, leaks or reads out of bounds (sanitizers); a
 * refusal carries an error code and a message; an accepted scene satisfies
 * every documented range; parse -> write -> parse is the identity.  The
 * first byte chooses between a whole scene file and one --set argument. */
#include "fuzz_data_producer.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void check_ranges(const ft_scene *scene)
{
    const ft_params *sc = &scene->params;
    size_t sites = 0;
    FUZZ_ASSERT(sc->width >= 2 && sc->width <= FT_MAX_WIDTH, "width %d", sc->width);
    FUZZ_ASSERT(sc->height >= 1 && sc->height <= FT_MAX_HEIGHT, "height %d", sc->height);
    FUZZ_ASSERT(ft_config_check_box(sc->width, sc->height, &sites) == FT_OK &&
                    sites <= FT_MAX_SITES,
                "box %d x %d", sc->width, sc->height);
    FUZZ_ASSERT(!isnan(sc->w_c) && sc->w_c >= 0.0, "w_c %g", sc->w_c);
    FUZZ_ASSERT(sc->p_up >= 0.0 && sc->p_up <= 1.0, "p_up %g", sc->p_up);
    FUZZ_ASSERT(sc->q >= 0.0 && sc->q <= 1.0, "q %g", sc->q);
    FUZZ_ASSERT(!signbit(sc->w_c) && !signbit(sc->p_up) && !signbit(sc->q), "negative zero");
    FUZZ_ASSERT(sc->seed >= 1, "seed 0");
    FUZZ_ASSERT(sc->taps <= FT_MAX_TAPS, "taps %llu", (unsigned long long)sc->taps);
    FUZZ_ASSERT(sc->max_grains == FT_NO_CAP || sc->max_grains <= FT_MAX_SITES, "max_grains");
    FUZZ_ASSERT((sc->record & ~(unsigned)FT_REC_KNOWN) == 0, "record %u", sc->record);
    FUZZ_ASSERT(sc->init == FT_INIT_RAIN || sc->init == FT_INIT_GROUND || sc->init == FT_INIT_MAP,
                "init");
    FUZZ_ASSERT(sc->schedule == FT_SCHEDULE_TAP || sc->schedule == FT_SCHEDULE_MOVE, "schedule");
    if (sc->init == FT_INIT_MAP)
        FUZZ_ASSERT(scene->init_map != NULL && scene->init_map[0] != '\0' &&
                        strlen(scene->init_map) < FT_PATH_MAX,
                    "map path");
}

static void check_refusal(ft_error err, const ft_diag *diag)
{
    FUZZ_ASSERT(diag->code == err && err != FT_OK, "code %d vs %d", diag->code, err);
    FUZZ_ASSERT(diag->text[0] != '\0', "empty message");
    FUZZ_ASSERT(err != FT_ERR_NOMEM && err != FT_ERR_IO, "a refusal is an input error");
    char buf[1200];
    ft_diag_format(diag, buf, sizeof buf);
    FUZZ_ASSERT(strstr(buf, "error: ") != NULL, "formatted: %s", buf);
}

static ft_error scene_writer(const void *sc, FILE *out) { return ft_scene_write(sc, out); }

/* Writes sc and reads it back: the same scene. */
static void check_round_trip(const ft_scene *sc)
{
    size_t len = 0;
    char *text = fuzz_written(scene_writer, sc, &len);
    ft_scene back;
    ft_scene_init(&back);
    ft_diag diag;
    ft_error err = ft_scene_parse(&back, text, len, "written", NULL, NULL, &diag);
    FUZZ_ASSERT(err == FT_OK, "the written scene is refused: %s\n%s", diag.text, text);
    FUZZ_ASSERT(ft_scene_equal(sc, &back), "parse(write(scene)) differs:\n%s", text);
    ft_scene_clear(&back);
    free(text);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    ft_scene sc;
    ft_scene_init(&sc);
    ft_diag diag;
    ft_error err;
    if (data[0] & 1) {
        err = ft_scene_parse(&sc, (const char *)data + 1, size - 1, "fuzz.scene", NULL, NULL,
                             &diag);
    } else {
        /* One --set argument: the bytes up to the first NUL. */
        char *arg = malloc(size);
        if (arg == NULL) {
            ft_scene_clear(&sc);
            return 0;
        }
        memcpy(arg, data + 1, size - 1);
        arg[size - 1] = '\0';
        err = ft_scene_set(&sc, arg, "--set", NULL, &diag);
        if (err == FT_OK)
            err = ft_scene_check(&sc, &diag);
        free(arg);
    }
    if (err != FT_OK)
        check_refusal(err, &diag);
    else {
        check_ranges(&sc);
        check_round_trip(&sc);
    }
    ft_scene_clear(&sc);
    return 0;
}
