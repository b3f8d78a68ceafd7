/* render.c - pictures of a configuration (render.h): the tilted lattice of
 * R1, grains (R2) as rectangles along their axes, the frozen grains and the
 * loads of R10; RGB pixels and PNG files through libpng.
 *
 * Every coverage test is in integers (render.h, "Geometry"), so the pixels
 * are exact, and the PNG writer fixes every setting that shapes its bytes. */
#include "frictris/render.h"
#include "frictris/version.h"

#include <math.h>
#include <png.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

void ft_render_options_init(ft_render_options *opt)
{
    if (opt == NULL)
        return;
    opt->view = FT_VIEW_GRAINS;
    opt->cell = FT_RENDER_CELL_DEFAULT;
    opt->w_c = 12.0;
    opt->q = 0.5;
}

static const char *const view_names[3] = {"grains", "frozen", "loads"};

const char *ft_render_view_name(ft_render_view view)
{
    return (unsigned)view < 3u ? view_names[view] : "?";
}

ft_error ft_render_view_parse(const char *name, ft_render_view *view)
{
    if (name == NULL || view == NULL)
        return FT_ERR_ARG;
    for (unsigned k = 0; k < 3u; k++)
        if (strcmp(name, view_names[k]) == 0) {
            *view = (ft_render_view)k;
            return FT_OK;
        }
    return FT_ERR_RANGE;
}

/* ------------------------------------------------------------- colours */

/* viridis at t = 0, 1/8, ..., 1 (the 9-colour viridis palette). */
static const uint8_t ramp_stops[9][3] = {{68, 1, 84},    {71, 45, 123},  {59, 82, 139},
                                         {44, 114, 142}, {33, 144, 140}, {39, 173, 129},
                                         {93, 200, 99},  {170, 220, 50}, {253, 231, 37}};
#define RAMP_STEPS 16 /* levels between two stops: 8 * 16 + 1 = 129 levels */

void ft_render_ramp(double t, uint8_t rgb[3])
{
    if (rgb == NULL)
        return;
    if (!(t > 0.0)) /* also NaN */
        t = 0.0;
    if (t > 1.0)
        t = 1.0;
    unsigned level = (unsigned)floor(t * (8.0 * RAMP_STEPS) + 0.5);
    unsigned seg = level / RAMP_STEPS, r = level % RAMP_STEPS;
    if (seg >= 8) {
        memcpy(rgb, ramp_stops[8], 3);
        return;
    }
    for (int k = 0; k < 3; k++)
        rgb[k] = (uint8_t)(((unsigned)ramp_stops[seg][k] * (RAMP_STEPS - r) +
                            (unsigned)ramp_stops[seg + 1][k] * r + RAMP_STEPS / 2) /
                           RAMP_STEPS);
}

/* ---------------------------------------------------------------- size */

static ft_error check_options(const ft_render_options *opt)
{
    if (opt->cell < FT_RENDER_CELL_MIN || opt->cell > FT_RENDER_CELL_MAX)
        return FT_ERR_RANGE;
    if ((unsigned)opt->view > (unsigned)FT_VIEW_LOADS)
        return FT_ERR_RANGE;
    if (!(opt->w_c >= 0.0) || !(opt->q >= 0.0 && opt->q <= 1.0)) /* NaN too */
        return FT_ERR_RANGE;
    return FT_OK;
}

/* The sizes of an image and whether they are within the caps. */
static ft_error size_check(uint64_t w, uint64_t h)
{
    if (w == 0 || h == 0 || w > FT_RENDER_MAX_SIDE || h > FT_RENDER_MAX_SIDE ||
        3 * w * h > FT_RENDER_MAX_BYTES)
        return FT_ERR_SIZE;
    return FT_OK;
}

ft_error ft_render_size(const ft_config *cfg, const ft_render_options *opt, uint32_t *width,
                        uint32_t *height)
{
    if (cfg == NULL || opt == NULL || width == NULL || height == NULL)
        return FT_ERR_ARG;
    ft_error err = check_options(opt);
    if (err != FT_OK)
        return err;
    /* L, H <= 2^20 and c <= 64: both fit in 28 bits. */
    uint64_t c = (uint64_t)opt->cell;
    uint64_t w = 2 * (uint64_t)ft_config_width(cfg) * c;
    uint64_t h = ((uint64_t)ft_config_height(cfg) + 1) * c;
    *width = (uint32_t)w;
    *height = (uint32_t)h;
    return size_check(w, h);
}

/* --------------------------------------------------------------- pixels */

static void fill_rect(uint8_t *px, uint32_t w, uint32_t x0, uint32_t y0, uint32_t x1, uint32_t y1,
                      uint8_t grey)
{
    for (uint32_t j = y0; j < y1; j++)
        memset(px + ((size_t)j * w + x0) * 3, grey, (size_t)(x1 - x0) * 3);
}

/* Paints the pixels whose centres lie strictly inside the rectangle of a
 * grain of orientation o centred on the pixel corner (cx, cy) (render.h,
 * "Geometry"): with s = dx - dy and t = dx + dy, along = s for A and t for
 * B, 5|along| < 6c and 5|across| < 3c.  The rectangle lies within
 * +-0.9 c of the centre in both pixel directions. */
static void paint_grain(uint8_t *px, uint32_t w, uint32_t h, int64_t c, int64_t cx, int64_t cy,
                        ft_orient o, const uint8_t rgb[3])
{
    int64_t i0 = cx - c, i1 = cx + c, j0 = cy - c, j1 = cy + c;
    if (i0 < 0)
        i0 = 0;
    if (j0 < 0)
        j0 = 0;
    if (i1 > (int64_t)w)
        i1 = (int64_t)w;
    if (j1 > (int64_t)h)
        j1 = (int64_t)h;
    for (int64_t j = j0; j < j1; j++) {
        uint8_t *row = px + (size_t)j * w * 3;
        for (int64_t i = i0; i < i1; i++) {
            /* pixel centre (i + 1/2, j + 1/2) minus the site centre */
            int64_t s = (i - cx) - (j - cy);
            int64_t t = (i - cx) + (j - cy) + 1;
            int64_t along = o == FT_A ? s : t, across = o == FT_A ? t : s;
            if (along < 0)
                along = -along;
            if (across < 0)
                across = -across;
            if (5 * along < 6 * c && 5 * across < 3 * c)
                memcpy(row + (size_t)i * 3, rgb, 3);
        }
    }
}

/* Every grain in site order, coloured as the view says. */
static void paint_grains(const ft_config *cfg, const ft_render_options *opt, const ft_loads *loads,
                         double max_load, uint8_t *px, uint32_t w, uint32_t h)
{
    const int64_t c = opt->cell;
    const double log_max = log(max_load);
    int32_t L = ft_config_width(cfg), H = ft_config_height(cfg);
    size_t k = 0; /* site index: the loop visits the sites in site order */
    for (int32_t y = 0; y < H; y++)
        for (int32_t x = y & 1; x <= 2 * L - 2; x += 2, k++) {
            ft_cell cell = ft_config_cell(cfg, x, y);
            if (cell == FT_CELL_EMPTY)
                continue;
            ft_orient o = cell == FT_CELL_A ? FT_A : FT_B;
            uint8_t rgb[3];
            switch (opt->view) {
            case FT_VIEW_GRAINS:
                memset(rgb, o == FT_A ? FT_RENDER_GREY_A : FT_RENDER_GREY_B, 3);
                break;
            case FT_VIEW_FROZEN:
                if (!loads->frozen[k])
                    continue;
                memset(rgb, FT_RENDER_GREY_FROZEN, 3);
                break;
            default:
                ft_render_ramp(max_load > 1.0 ? log(loads->load[k]) / log_max : 0.0, rgb);
                break;
            }
            paint_grain(px, w, h, c, ((int64_t)x + 1) * c, ((int64_t)H - y) * c, o, rgb);
        }
}

ft_error ft_render_rgb(const ft_config *cfg, const ft_render_options *opt, uint8_t **pixels,
                       uint32_t *width, uint32_t *height)
{
    if (pixels != NULL)
        *pixels = NULL;
    if (cfg == NULL || opt == NULL || pixels == NULL || width == NULL || height == NULL)
        return FT_ERR_ARG;
    *pixels = NULL;
    uint32_t w = 0, h = 0;
    ft_error err = ft_render_size(cfg, opt, &w, &h);
    *width = w;
    *height = h;
    if (err != FT_OK)
        return err;
    ft_loads loads;
    memset(&loads, 0, sizeof loads);
    double max_load = 1.0;
    if (opt->view != FT_VIEW_GRAINS) {
        err = ft_loads_init(&loads, cfg);
        if (err != FT_OK)
            return err;
        (void)ft_loads_compute(cfg, opt->w_c, opt->q, &loads);
        for (size_t k = 0; k < loads.n_sites; k++)
            if (loads.load[k] > max_load)
                max_load = loads.load[k];
    }
    size_t bytes = (size_t)w * h * 3;
    uint8_t *px = malloc(bytes);
    if (px == NULL) {
        ft_loads_clear(&loads);
        return FT_ERR_NOMEM;
    }
    memset(px, FT_RENDER_WHITE, bytes);
    paint_grains(cfg, opt, &loads, max_load, px, w, h);
    ft_loads_clear(&loads);

    /* The frame, over everything: left wall, right wall, floor. */
    uint32_t f = (uint32_t)FT_RENDER_FRAME_PX(opt->cell);
    fill_rect(px, w, 0, 0, f, h, FT_RENDER_GREY_FRAME);
    fill_rect(px, w, w - f, 0, w, h, FT_RENDER_GREY_FRAME);
    fill_rect(px, w, 0, h - f, w, h, FT_RENDER_GREY_FRAME);
    *pixels = px;
    return FT_OK;
}

/* ------------------------------------------------------------------ PNG */

/* What went wrong inside libpng.  It lives in the caller of the function
 * that calls setjmp, so that its value survives the longjmp. */
typedef struct png_state {
    FILE *out;
    ft_error err; /* set before png_error, or by the callbacks */
} png_state;

static void on_png_error(png_structp png, png_const_charp msg)
{
    png_state *st = png_get_error_ptr(png);
    if (st->err == FT_OK)
        st->err = (msg != NULL && (strstr(msg, "memory") || strstr(msg, "Memory"))) ? FT_ERR_NOMEM
                                                                                    : FT_ERR_IO;
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg; /* the library never prints */
}

static png_voidp on_png_malloc(png_structp png, png_alloc_size_t size)
{
    void *p = malloc(size);
    if (p == NULL) {
        png_state *st = png_get_error_ptr(png);
        if (st != NULL && st->err == FT_OK)
            st->err = FT_ERR_NOMEM;
    }
    return p;
}

static void on_png_free(png_structp png, png_voidp p)
{
    (void)png;
    free(p);
}

static void on_png_write(png_structp png, png_bytep data, size_t len)
{
    png_state *st = png_get_io_ptr(png);
    if (fwrite(data, 1, len, st->out) != len) {
        st->err = FT_ERR_IO;
        png_error(png, "write failed");
    }
}

static void on_png_flush(png_structp png)
{
    png_state *st = png_get_io_ptr(png);
    if (fflush(st->out) != 0) {
        st->err = FT_ERR_IO;
        png_error(png, "write failed");
    }
}

/* The libpng part: everything between png_create and png_destroy.  Only
 * png and info are live across the setjmp, and neither changes after it. */
static void write_png(png_state *st, const uint8_t *pixels, uint32_t w, uint32_t h)
{
    png_structp png = png_create_write_struct_2(PNG_LIBPNG_VER_STRING, st, on_png_error,
                                                on_png_warning, st, on_png_malloc, on_png_free);
    if (png == NULL) {
        st->err = FT_ERR_NOMEM;
        return;
    }
    png_infop info = png_create_info_struct(png);
    if (info == NULL) {
        st->err = FT_ERR_NOMEM;
        png_destroy_write_struct(&png, NULL);
        return;
    }
    if (setjmp(png_jmpbuf(png))) {
        if (st->err == FT_OK)
            st->err = FT_ERR_IO;
        png_destroy_write_struct(&png, &info);
        return;
    }
    png_set_write_fn(png, st, on_png_write, on_png_flush);
    /* Everything that shapes the bytes, fixed. */
    png_set_compression_level(png, 6); /* level 9: 4 times slower, a few per cent smaller */
    png_set_compression_mem_level(png, 8);
    png_set_compression_strategy(png, Z_DEFAULT_STRATEGY);
    png_set_compression_window_bits(png, 15);
    png_set_compression_method(png, 8);
    png_set_compression_buffer_size(png, 8192);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_set_IHDR(png, info, w, h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_text text;
    memset(&text, 0, sizeof text);
    text.compression = PNG_TEXT_COMPRESSION_NONE;
    text.key = (png_charp) "Software";
    text.text = (png_charp) "frictris " FT_VERSION;
    text.text_length = strlen(text.text);
    png_set_text(png, info, &text, 1);
    png_write_info(png, info);
    for (uint32_t j = 0; j < h; j++)
        png_write_row(png, pixels + (size_t)j * w * 3);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
}

ft_error ft_render_write_png(const uint8_t *pixels, uint32_t width, uint32_t height, FILE *out)
{
    if (pixels == NULL || out == NULL)
        return FT_ERR_ARG;
    ft_error err = size_check(width, height);
    if (err != FT_OK)
        return err;
    png_state st = {out, FT_OK};
    write_png(&st, pixels, width, height);
    if (st.err != FT_OK)
        return st.err;
    if (fflush(out) != 0 || ferror(out))
        return FT_ERR_IO;
    return FT_OK;
}

ft_error ft_render_png(const ft_config *cfg, const ft_render_options *opt, FILE *out)
{
    if (cfg == NULL || opt == NULL || out == NULL)
        return FT_ERR_ARG;
    uint8_t *px = NULL;
    uint32_t w = 0, h = 0;
    ft_error err = ft_render_rgb(cfg, opt, &px, &w, &h);
    if (err != FT_OK)
        return err;
    err = ft_render_write_png(px, w, h, out);
    ft_buffer_free(px);
    return err;
}
