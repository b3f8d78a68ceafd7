/* test_render.c - pictures of configurations (frictris/render.h): the lattice of
 * R1 and the grains of R2 at the pixels render.h promises (site centres,
 * and an independent floating-point model of the rotated rectangles); the
 * grains of every pair that R3 allows never share a pixel while the pairs
 * it forbids always would; the frozen view shows exactly the frozen grains
 * of R10 and the loads view colours them monotonically in their load; the
 * frame; PNG files that decode (with libpng's reader) to the same pixels,
 * byte-identical from one run to the next; the refusals (options, caps),
 * write failures and every allocation failure (FT_ERR_NOMEM, no leak).
 *
 * The binary is linked with tests/support/failalloc.c and -Wl,--wrap for malloc,
 * calloc, realloc and free, so that every allocation of render.c, including
 * libpng's and zlib's (which go through render.c's allocator), can be made
 * to fail. */
#include "failalloc.h"
#include "support.h"

#include "support.h"

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Assertions for the pixel loops: Check's ck_assert marks a point (a write
 * to a pipe) on every call, which is too slow for millions of pixels. */
#define require(cond)                                                                              \
    do {                                                                                           \
        if (!(cond))                                                                               \
            ck_abort_msg("assertion '%s' failed", #cond);                                          \
    } while (0)
#define require_msg(cond, ...)                                                                     \
    do {                                                                                           \
        if (!(cond))                                                                               \
            ck_abort_msg(__VA_ARGS__);                                                             \
    } while (0)

/* ------------------------------------------------------------- helpers */

static ft_render_options opts(ft_render_view view, int cell, double w_c, double q)
{
    ft_render_options o;
    ft_render_options_init(&o);
    o.view = view;
    o.cell = cell;
    o.w_c = w_c;
    o.q = q;
    return o;
}

typedef struct image {
    uint8_t *px;
    uint32_t w, h;
} image;

static image render(const ft_config *cfg, ft_render_view view, int cell, double w_c, double q)
{
    ft_render_options o = opts(view, cell, w_c, q);
    image im;
    ck_assert_int_eq(ft_render_rgb(cfg, &o, &im.px, &im.w, &im.h), FT_OK);
    ck_assert_ptr_nonnull(im.px);
    return im;
}

static const uint8_t *pixel(const image *im, int64_t i, int64_t j)
{
    require(i >= 0 && j >= 0 && i < (int64_t)im->w && j < (int64_t)im->h);
    return im->px + ((size_t)j * im->w + (size_t)i) * 3;
}

static int is_grey(const uint8_t *p, uint8_t g) { return p[0] == g && p[1] == g && p[2] == g; }

/* Pixel (i, j) lies in the wall or floor lines. */
static int in_frame(const image *im, int cell, int64_t i, int64_t j)
{
    int64_t f = FT_RENDER_FRAME_PX(cell);
    return i < f || i >= (int64_t)im->w - f || j >= (int64_t)im->h - f;
}

/* The pixel whose top-left corner is the centre of site (x, y). */
static int64_t centre_i(int cell, int32_t x) { return ((int64_t)x + 1) * cell; }
static int64_t centre_j(const ft_config *cfg, int cell, int32_t y)
{
    return ((int64_t)ft_config_height(cfg) - y) * cell;
}

/* A configuration with one grain. */
static ft_config *single(int32_t L, int32_t H, int32_t x, int32_t y, ft_orient o)
{
    ft_config *c = NULL;
    ck_assert_int_eq(ft_config_new(L, H, &c), FT_OK);
    ck_assert_int_eq(ft_config_place(c, x, y, o), FT_OK);
    return c;
}

/* A rained pile, relaxed (R8), numbered in site order. */
static ft_config *rained(int32_t L, int32_t H, uint32_t seed)
{
    ft_config *c = NULL;
    ft_rng *rng = NULL;
    ck_assert_int_eq(ft_config_new(L, H, &c), FT_OK);
    ck_assert_int_eq(ft_rng_new(seed, &rng), FT_OK);
    ck_assert_int_eq(ft_deposit_rain(c, FT_NO_CAP, rng, NULL, NULL), FT_OK);
    ft_rng_free(rng);
    ft_config_renumber(c);
    return c;
}

/* A small map with both orientations and empty sites, satisfying R3. */
static ft_config *drawn(void)
{
    return ts_rows(4, 4, " . \\ /", "/ \\ . \\", " \\ . /", "/ / \\ \\");
}

/* A PNG in memory (open_memstream). */
typedef struct png_bytes {
    char *data;
    size_t len;
} png_bytes;

static png_bytes render_png(const ft_config *cfg, const ft_render_options *o)
{
    png_bytes b = {NULL, 0};
    FILE *f = open_memstream(&b.data, &b.len);
    ck_assert_ptr_nonnull(f);
    ck_assert_int_eq(ft_render_png(cfg, o, f), FT_OK);
    ck_assert_int_eq(fclose(f), 0);
    return b;
}

typedef struct png_reader {
    const png_bytes *in;
    size_t pos;
} png_reader;

static void read_from_memory(png_structp png, png_bytep out, size_t n)
{
    png_reader *r = png_get_io_ptr(png);
    if (n > r->in->len - r->pos)
        png_error(png, "read past the end");
    memcpy(out, r->in->data + r->pos, n);
    r->pos += n;
}

/* Decodes an 8-bit RGB PNG with libpng's reader; checks the chunks that
 * render.h promises (no tIME, one tEXt "Software"). */
static image decode_png(const png_bytes *b)
{
    static const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    ck_assert_uint_ge(b->len, 8);
    ck_assert_int_eq(memcmp(b->data, sig, 8), 0);
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    ck_assert_ptr_nonnull(png);
    png_infop info = png_create_info_struct(png);
    png_infop end = png_create_info_struct(png);
    require(info != NULL && end != NULL);
    png_reader r = {b, 0};
    image im = {NULL, 0, 0};
    if (setjmp(png_jmpbuf(png)))
        ck_abort_msg("libpng could not read the PNG");
    png_set_read_fn(png, &r, read_from_memory);
    png_read_info(png, info);
    im.w = png_get_image_width(png, info);
    im.h = png_get_image_height(png, info);
    ck_assert_int_eq(png_get_bit_depth(png, info), 8);
    ck_assert_int_eq(png_get_color_type(png, info), PNG_COLOR_TYPE_RGB);
    ck_assert_int_eq(png_get_interlace_type(png, info), PNG_INTERLACE_NONE);
    im.px = __real_malloc((size_t)im.w * im.h * 3);
    ck_assert_ptr_nonnull(im.px);
    for (uint32_t j = 0; j < im.h; j++)
        png_read_row(png, im.px + (size_t)j * im.w * 3, NULL);
    png_read_end(png, end);
    ck_assert_uint_eq(r.pos, b->len); /* nothing after IEND */
    ck_assert_uint_eq(png_get_valid(png, info, PNG_INFO_tIME), 0);
    ck_assert_uint_eq(png_get_valid(png, end, PNG_INFO_tIME), 0);
    png_textp text = NULL;
    int n_text = 0;
    png_get_text(png, info, &text, &n_text);
    ck_assert_int_eq(n_text, 1);
    ck_assert_str_eq(text[0].key, "Software");
    ck_assert_str_eq(text[0].text, "frictris " FT_VERSION);
    n_text = 0;
    png_get_text(png, end, &text, &n_text);
    ck_assert_int_eq(n_text, 0);
    png_destroy_read_struct(&png, &info, &end);
    return im;
}

/* --------------------------------------------------------- geometry */

/* R1, R2: the image size, the frame and, at every site centre, the grey of
 * the grain's orientation or white. */
START_TEST(R1_R2_site_centres_and_size)
{
    ft_config *c = drawn();
    const int cells[] = {2, 3, 4, 5, 7, 8, 13, 16, 33, 64};
    for (size_t k = 0; k < sizeof cells / sizeof cells[0]; k++) {
        int cell = cells[k];
        image im = render(c, FT_VIEW_GRAINS, cell, 12, 0.5);
        ck_assert_uint_eq(im.w, 2 * 4 * (uint32_t)cell);
        ck_assert_uint_eq(im.h, 5 * (uint32_t)cell);
        size_t a = 0, b = 0, e = 0;
        for (int32_t y = 0; y < 4; y++)
            for (int32_t x = y & 1; x <= 6; x += 2) {
                const uint8_t *p = pixel(&im, centre_i(cell, x), centre_j(c, cell, y));
                switch (ft_config_cell(c, x, y)) {
                case FT_CELL_A:
                    require(is_grey(p, FT_RENDER_GREY_A));
                    a++;
                    break;
                case FT_CELL_B:
                    require(is_grey(p, FT_RENDER_GREY_B));
                    b++;
                    break;
                default:
                    require(is_grey(p, FT_RENDER_WHITE));
                    e++;
                    break;
                }
            }
        require(a == 5 && b == 6 && e == 3); /* the 14 sites of drawn() */
        /* the frame: walls the whole height, the floor the whole width */
        int f = FT_RENDER_FRAME_PX(cell);
        for (uint32_t j = 0; j < im.h; j++)
            for (int d = 0; d < f; d++) {
                require(is_grey(pixel(&im, d, j), FT_RENDER_GREY_FRAME));
                require(is_grey(pixel(&im, im.w - 1 - (uint32_t)d, j), FT_RENDER_GREY_FRAME));
            }
        for (uint32_t i = 0; i < im.w; i++)
            for (int d = 0; d < f; d++)
                require(is_grey(pixel(&im, i, im.h - 1 - (uint32_t)d), FT_RENDER_GREY_FRAME));
        /* the line just inside each wall is not black: thin lines */
        require(!is_grey(pixel(&im, f, 0), FT_RENDER_GREY_FRAME));
        require(!is_grey(pixel(&im, im.w - 1 - (uint32_t)f, 0), FT_RENDER_GREY_FRAME));
        free(im.px);
    }
    ft_config_free(c);
}
END_TEST

/* At cell 1 a grain is two pixels on its diagonal: A "/" the pixels up-right
 * and down-left of the centre corner, B "\" the two others. */
START_TEST(R2_cell_one_diagonals)
{
    ft_config *a = single(4, 4, 3, 1, FT_A), *b = single(4, 4, 3, 1, FT_B);
    image ia = render(a, FT_VIEW_GRAINS, 1, 12, 0.5), ib = render(b, FT_VIEW_GRAINS, 1, 12, 0.5);
    int64_t X = 4, Y = 3; /* ((3 + 1) * 1, (4 - 1) * 1) */
    size_t na = 0, nb = 0;
    for (uint32_t j = 0; j < ia.h; j++)
        for (uint32_t i = 0; i < ia.w; i++) {
            int in_a = (i == X && j == Y - 1) || (i == X - 1 && j == Y);
            int in_b = (i == X && j == Y) || (i == X - 1 && j == Y - 1);
            if (!in_frame(&ia, 1, i, j)) {
                require(is_grey(pixel(&ia, i, j), in_a ? FT_RENDER_GREY_A : FT_RENDER_WHITE));
                require(is_grey(pixel(&ib, i, j), in_b ? FT_RENDER_GREY_B : FT_RENDER_WHITE));
            }
            na += (size_t)in_a;
            nb += (size_t)in_b;
        }
    require(na == 2 && nb == 2);
    free(ia.px);
    free(ib.px);
    ft_config_free(a);
    ft_config_free(b);
}
END_TEST

/* R2: every pixel against an independent model: the rectangle of half-length
 * 0.6 d and half-width 0.3 d (d = c sqrt 2), rotated by 45 degrees in
 * floating point; pixels within 1e-9 of an edge are skipped (the renderer
 * decides them exactly, the model cannot).  For c >= 5 no grain reaches the
 * frame. */
START_TEST(R2_independent_rectangle_model)
{
    ts_rand r = {0x5eed};
    ft_config *cfgs[3] = {drawn(), ts_rows(3, 3, ". / /", " . \\", "/ / /"),
                          ts_random_config(&r, 5, 6, 0.8)};
    const double root2 = sqrt(2.0);
    size_t skipped = 0, compared = 0;
    for (int n = 0; n < 3; n++) {
        const ft_config *c = cfgs[n];
        int32_t L = ft_config_width(c), H = ft_config_height(c);
        for (int cell = 1; cell <= 64; cell += cell < 12 ? 1 : 13) {
            image im = render(c, FT_VIEW_GRAINS, cell, 12, 0.5);
            double d = cell * root2, half_len = 0.6 * d, half_wid = 0.3 * d, eps = 1e-9 * d;
            for (uint32_t j = 0; j < im.h; j++)
                for (uint32_t i = 0; i < im.w; i++) {
                    int covering = 0, ambiguous = 0;
                    uint8_t grey = FT_RENDER_WHITE;
                    for (int32_t y = 0; y < H; y++)
                        for (int32_t x = y & 1; x <= 2 * L - 2; x += 2) {
                            ft_cell k = ft_config_cell(c, x, y);
                            if (k != FT_CELL_A && k != FT_CELL_B)
                                continue;
                            double dx = i + 0.5 - (double)((x + 1) * cell);
                            double dy = j + 0.5 - (double)((H - y) * cell);
                            /* coordinates along "/" (pixel (1, -1)) and "\" (1, 1) */
                            double u = fabs((dx - dy) / root2), v = fabs((dx + dy) / root2);
                            double along = k == FT_CELL_A ? u : v, across = k == FT_CELL_A ? v : u;
                            if (fabs(along - half_len) < eps || fabs(across - half_wid) < eps)
                                ambiguous = 1;
                            else if (along < half_len && across < half_wid) {
                                covering++;
                                grey = k == FT_CELL_A ? FT_RENDER_GREY_A : FT_RENDER_GREY_B;
                            }
                        }
                    if (ambiguous) {
                        skipped++;
                        continue;
                    }
                    compared++;
                    require(covering <= 1); /* R3 holds: no overlap */
                    if (in_frame(&im, cell, i, j)) {
                        require(is_grey(pixel(&im, i, j), FT_RENDER_GREY_FRAME));
                        if (cell >= 5)
                            require_msg(covering == 0,
                                        "cell %d: a grain under the frame at (%u, %u)", cell, i, j);
                    } else {
                        require_msg(is_grey(pixel(&im, i, j), grey),
                                    "map %d, cell %d, pixel (%u, %u)", n, cell, i, j);
                    }
                }
            free(im.px);
        }
    }
    ck_assert_uint_gt(compared, 50 * skipped); /* edges fall on pixel centres when 5 | c */
    for (int n = 0; n < 3; n++)
        ft_config_free(cfgs[n]);
}
END_TEST

/* R3: around a grain, every position of a second grain that R3 (as
 * ft_config_place applies it) allows shares no pixel with it, at every cell
 * size tried; the positions it forbids (the same orientation one step along
 * the axis) share at least one.  Only neighbours can touch at all: grains
 * fit in +-0.9 c around their centres. */
START_TEST(R3_allowed_pairs_never_overlap)
{
    const int32_t L = 4, H = 5, cx = 4, cy = 2;
    const int cells[] = {1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11,
                         12, 13, 14, 15, 16, 24, 31, 32, 47, 63, 64};
    for (size_t kc = 0; kc < sizeof cells / sizeof cells[0]; kc++) {
        int cell = cells[kc];
        for (int o1 = 0; o1 < 2; o1++) {
            ft_config *c1 = single(L, H, cx, cy, (ft_orient)o1);
            image i1 = render(c1, FT_VIEW_GRAINS, cell, 12, 0.5);
            size_t forbidden = 0, allowed = 0;
            for (int32_t y = 0; y < H; y++)
                for (int32_t x = y & 1; x <= 2 * L - 2; x += 2)
                    for (int o2 = 0; o2 < 2; o2++) {
                        if (x == cx && y == cy)
                            continue;
                        ft_config *pair = NULL;
                        ck_assert_int_eq(ft_config_copy(c1, &pair), FT_OK);
                        ft_error e = ft_config_place(pair, x, y, (ft_orient)o2);
                        require(e == FT_OK || e == FT_ERR_INADMISSIBLE);
                        ft_config_free(pair);
                        ft_config *c2 = single(L, H, x, y, (ft_orient)o2);
                        image i2 = render(c2, FT_VIEW_GRAINS, cell, 12, 0.5);
                        size_t shared = 0;
                        for (uint32_t j = 0; j < i1.h; j++)
                            for (uint32_t i = 0; i < i1.w; i++)
                                if (!in_frame(&i1, cell, i, j) &&
                                    !is_grey(pixel(&i1, i, j), FT_RENDER_WHITE) &&
                                    !is_grey(pixel(&i2, i, j), FT_RENDER_WHITE))
                                    shared++;
                        int along_axis = o1 == o2 && abs(x - cx) == 1 && abs(y - cy) == 1 &&
                                         ((o1 == FT_A) == ((x - cx) == (y - cy)));
                        ck_assert_int_eq(e == FT_ERR_INADMISSIBLE, along_axis);
                        if (e == FT_OK) {
                            require_msg(shared == 0,
                                        "cell %d: %c at (%d,%d) and %c at (%d,%d) share %zu pixels",
                                        cell, "AB"[o1], cx, cy, "AB"[o2], x, y, shared);
                            allowed++;
                        } else {
                            require_msg(
                                shared > 0,
                                "cell %d: the forbidden pair %c (%d,%d), (%d,%d) does not overlap",
                                cell, "AB"[o1], cx, cy, x, y);
                            forbidden++;
                        }
                        free(i2.px);
                        ft_config_free(c2);
                    }
            ck_assert_uint_eq(forbidden, 2);
            ck_assert_uint_eq(allowed, 2 * (ft_config_site_count(c1) - 1) - 2);
            free(i1.px);
            ft_config_free(c1);
        }
    }
}
END_TEST

/* R1: the mirror image x -> 2L-2-x with A <-> B renders as the picture
 * flipped left to right with the two greys exchanged. */
START_TEST(R1_mirror_is_the_flipped_picture)
{
    ts_rand r = {77};
    for (int n = 0; n < 4; n++) {
        ft_config *c = ts_random_config(&r, 3 + n, 4 + n, 0.7), *m = NULL;
        ck_assert_int_eq(ft_config_mirror(c, &m), FT_OK);
        int cell = 3 + 5 * n;
        image ic = render(c, FT_VIEW_GRAINS, cell, 12, 0.5);
        image im = render(m, FT_VIEW_GRAINS, cell, 12, 0.5);
        for (uint32_t j = 0; j < ic.h; j++)
            for (uint32_t i = 0; i < ic.w; i++) {
                uint8_t g = pixel(&ic, i, j)[0];
                uint8_t want = g == FT_RENDER_GREY_A   ? FT_RENDER_GREY_B
                               : g == FT_RENDER_GREY_B ? FT_RENDER_GREY_A
                                                       : g;
                require(is_grey(pixel(&im, ic.w - 1 - i, j), want));
            }
        free(ic.px);
        free(im.px);
        ft_config_free(c);
        ft_config_free(m);
    }
}
END_TEST

/* ------------------------------------------------------------ views */

/* R10: the frozen view is the grains view of the frozen grains alone, in
 * black: the same pixels, grain for grain, as ft_loads_compute decides. */
START_TEST(R10_frozen_view_is_the_frozen_grains)
{
    ts_rand r = {4242};
    const double wcs[] = {0.0, 1.0, 3.0, 4.5, 12.0, INFINITY};
    const double qs[] = {0.0, 0.3, 0.5, 1.0};
    int some_partial = 0;
    for (int n = 0; n < 6; n++) {
        ft_config *c = n == 0   ? ts_rows(3, 3, ". / /", " . \\", "/ / /")
                       : n == 1 ? rained(12, 12, 1)
                       : n < 4  ? ts_random_relaxed(&r, 6 + n, 8)
                                : ts_random_config(&r, 5 + n, 6, 0.75);
        int32_t L = ft_config_width(c), H = ft_config_height(c);
        ft_loads ld;
        ck_assert_int_eq(ft_loads_init(&ld, c), FT_OK);
        for (size_t kw = 0; kw < sizeof wcs / sizeof wcs[0]; kw++)
            for (size_t kq = 0; kq < sizeof qs / sizeof qs[0]; kq++) {
                double w_c = wcs[kw], q = qs[kq];
                ft_loads_compute(c, w_c, q, &ld);
                ft_config *frozen = NULL;
                ck_assert_int_eq(ft_config_new(L, H, &frozen), FT_OK);
                size_t nf = 0;
                for (int32_t y = 0; y < H; y++)
                    for (int32_t x = y & 1; x <= 2 * L - 2; x += 2) {
                        ft_cell k = ft_config_cell(c, x, y);
                        if ((k == FT_CELL_A || k == FT_CELL_B) &&
                            ld.frozen[ft_config_site_index(c, x, y)]) {
                            ck_assert_int_eq(ft_config_place_unchecked(
                                                 frozen, x, y, k == FT_CELL_A ? FT_A : FT_B),
                                             FT_OK);
                            nf++;
                        }
                    }
                ck_assert_uint_eq(nf, ld.totals.n_frozen);
                some_partial |= nf > 0 && nf < ft_config_grain_count(c);
                int cell = 2 + (int)((kw + kq) % 7);
                image fz = render(c, FT_VIEW_FROZEN, cell, w_c, q);
                image gr = render(frozen, FT_VIEW_GRAINS, cell, w_c, q);
                require(fz.w == gr.w && fz.h == gr.h);
                for (uint32_t j = 0; j < fz.h; j++)
                    for (uint32_t i = 0; i < fz.w; i++) {
                        const uint8_t *g = pixel(&gr, i, j);
                        int grain = !in_frame(&gr, cell, i, j) && !is_grey(g, FT_RENDER_WHITE);
                        require(is_grey(pixel(&fz, i, j), grain ? FT_RENDER_GREY_FROZEN : g[0]));
                    }
                /* and at the site centres: black exactly where frozen */
                for (int32_t y = 0; y < H; y++)
                    for (int32_t x = y & 1; x <= 2 * L - 2; x += 2) {
                        int fr = ft_config_cell(c, x, y) > FT_CELL_EMPTY &&
                                 ld.frozen[ft_config_site_index(c, x, y)];
                        require(is_grey(pixel(&fz, centre_i(cell, x), centre_j(c, cell, y)),
                                        fr ? FT_RENDER_GREY_FROZEN : FT_RENDER_WHITE));
                    }
                free(fz.px);
                free(gr.px);
                ft_config_free(frozen);
            }
        ft_loads_clear(&ld);
        ft_config_free(c);
    }
    require(some_partial);
}
END_TEST

static long luma(const uint8_t rgb[3]) { return 2126L * rgb[0] + 7152L * rgb[1] + 722L * rgb[2]; }

/* The ramp: 129 levels from viridis' dark violet to its yellow, luma
 * strictly increasing level by level; out-of-range t clamps. */
START_TEST(ramp_is_monotone)
{
    uint8_t prev[3], cur[3];
    ft_render_ramp(0.0, prev);
    require(prev[0] == 68 && prev[1] == 1 && prev[2] == 84);
    for (int level = 1; level <= 128; level++) {
        ft_render_ramp(level / 128.0, cur);
        require_msg(luma(cur) > luma(prev), "level %d", level);
        memcpy(prev, cur, 3);
    }
    require(prev[0] == 253 && prev[1] == 231 && prev[2] == 37);
    /* between levels: non-decreasing */
    ft_render_ramp(0.0, prev);
    for (int k = 1; k <= 100000; k++) {
        ft_render_ramp(k / 100000.0, cur);
        require(luma(cur) >= luma(prev));
        memcpy(prev, cur, 3);
    }
    uint8_t lo[3], hi[3], x[3];
    ft_render_ramp(0.0, lo);
    ft_render_ramp(1.0, hi);
    ft_render_ramp(-1.0, x);
    ck_assert_int_eq(memcmp(x, lo, 3), 0);
    ft_render_ramp(NAN, x);
    ck_assert_int_eq(memcmp(x, lo, 3), 0);
    ft_render_ramp(7.0, x);
    ck_assert_int_eq(memcmp(x, hi, 3), 0);
}
END_TEST

/* R10: the loads view colours every grain, all of its pixels, by
 * ft_render_ramp(log(load) / log(max load)): the darkest grain carries 1,
 * the brightest the most, and luma never decreases with the load. */
START_TEST(R10_loads_view_is_monotone_in_load)
{
    for (int n = 0; n < 4; n++) {
        ft_config *c = NULL;
        if (n == 1)
            ck_assert_int_eq(ft_config_new_ground(4, 6, &c), FT_OK);
        else
            c = rained(5 + 2 * n, 9, (uint32_t)(3 + n));
        int32_t L = ft_config_width(c), H = ft_config_height(c);
        double w_c = n == 3 ? 4.0 : 12.0, q = n == 2 ? 0.25 : 0.5;
        ft_loads ld;
        ck_assert_int_eq(ft_loads_init(&ld, c), FT_OK);
        ft_loads_compute(c, w_c, q, &ld);
        double maxl = 1.0;
        for (size_t k = 0; k < ld.n_sites; k++)
            maxl = ld.load[k] > maxl ? ld.load[k] : maxl;
        require(maxl > 1.0);
        const int cell = 6;
        image im = render(c, FT_VIEW_LOADS, cell, w_c, q);
        size_t n_grains = ft_config_grain_count(c);
        double *loads = __real_malloc(n_grains * sizeof *loads);
        long *lumas = __real_malloc(n_grains * sizeof *lumas);
        size_t g = 0;
        for (int32_t y = 0; y < H; y++)
            for (int32_t x = y & 1; x <= 2 * L - 2; x += 2) {
                if (ft_config_cell(c, x, y) <= FT_CELL_EMPTY) {
                    require(is_grey(pixel(&im, centre_i(cell, x), centre_j(c, cell, y)),
                                    FT_RENDER_WHITE));
                    continue;
                }
                double l = ld.load[ft_config_site_index(c, x, y)];
                uint8_t want[3];
                ft_render_ramp(log(l) / log(maxl), want);
                /* every pixel of this grain (as it is drawn alone) */
                ft_orient o = ft_config_cell(c, x, y) == FT_CELL_A ? FT_A : FT_B;
                ft_config *one = single(L, H, x, y, o);
                image io = render(one, FT_VIEW_GRAINS, cell, w_c, q);
                size_t npx = 0;
                for (uint32_t j = 0; j < io.h; j++)
                    for (uint32_t i = 0; i < io.w; i++)
                        if (!in_frame(&io, cell, i, j) &&
                            !is_grey(pixel(&io, i, j), FT_RENDER_WHITE)) {
                            require(memcmp(pixel(&im, i, j), want, 3) == 0);
                            npx++;
                        }
                ck_assert_uint_gt(npx, 0);
                free(io.px);
                ft_config_free(one);
                loads[g] = l;
                lumas[g] = luma(pixel(&im, centre_i(cell, x), centre_j(c, cell, y)));
                g++;
            }
        ck_assert_uint_eq(g, n_grains);
        for (size_t a = 0; a < g; a++)
            for (size_t b = 0; b < g; b++)
                if (loads[a] < loads[b])
                    require(lumas[a] <= lumas[b]);
        /* the extremes of the ramp */
        uint8_t lo[3], hi[3];
        ft_render_ramp(0.0, lo);
        ft_render_ramp(1.0, hi);
        int seen_lo = 0, seen_hi = 0;
        for (size_t a = 0; a < g; a++) {
            seen_lo |= loads[a] == 1.0 && lumas[a] == luma(lo);
            seen_hi |= loads[a] == maxl && lumas[a] == luma(hi);
        }
        require(seen_lo && seen_hi);
        __real_free(loads);
        __real_free(lumas);
        free(im.px);
        ft_loads_clear(&ld);
        ft_config_free(c);
    }
    /* one row only: every load is 1, every grain the ramp's start */
    ft_config *row = ts_rows(3, 1, "/ \\ /");
    image im = render(row, FT_VIEW_LOADS, 8, 12, 0.5);
    uint8_t lo[3];
    ft_render_ramp(0.0, lo);
    for (int32_t x = 0; x <= 4; x += 2)
        ck_assert_int_eq(memcmp(pixel(&im, centre_i(8, x), centre_j(row, 8, 0)), lo, 3), 0);
    free(im.px);
    ft_config_free(row);
}
END_TEST

/* -------------------------------------------------------------- PNG */

/* The PNG decodes to exactly the RGB pixels, for every view. */
START_TEST(png_round_trip)
{
    ft_config *cfgs[2] = {drawn(), rained(9, 7, 5)};
    for (int n = 0; n < 2; n++)
        for (int v = 0; v < 3; v++) {
            int cell = n == 0 ? 8 : 5;
            ft_render_options o = opts((ft_render_view)v, cell, 3.0, 0.5);
            image want;
            ck_assert_int_eq(ft_render_rgb(cfgs[n], &o, &want.px, &want.w, &want.h), FT_OK);
            png_bytes b = render_png(cfgs[n], &o);
            image got = decode_png(&b);
            require(got.w == want.w && got.h == want.h);
            ck_assert_int_eq(memcmp(got.px, want.px, (size_t)want.w * want.h * 3), 0);
            __real_free(got.px);
            free(want.px);
            free(b.data);
        }
    for (int n = 0; n < 2; n++)
        ft_config_free(cfgs[n]);
}
END_TEST

/* Two renders give the same bytes, and so does the same configuration with
 * its grains numbered otherwise. */
START_TEST(png_byte_identical)
{
    ft_config *c = rained(14, 10, 8);
    /* the same grains placed in reverse site order */
    ft_config *d = NULL;
    ck_assert_int_eq(ft_config_new(14, 10, &d), FT_OK);
    for (size_t i = ft_config_grain_count(c); i-- > 0;) {
        ft_grain gr = ft_config_grain(c, i);
        ck_assert_int_eq(ft_config_place_unchecked(d, gr.x, gr.y, gr.o), FT_OK);
    }
    require(ft_config_equal(c, d));
    for (int v = 0; v < 3; v++) {
        ft_render_options o = opts((ft_render_view)v, 7, 4.0, 0.5);
        png_bytes a = render_png(c, &o), b = render_png(c, &o), e = render_png(d, &o);
        ck_assert_uint_eq(a.len, b.len);
        ck_assert_int_eq(memcmp(a.data, b.data, a.len), 0);
        ck_assert_uint_eq(a.len, e.len);
        ck_assert_int_eq(memcmp(a.data, e.data, a.len), 0);
        free(a.data);
        free(b.data);
        free(e.data);
    }
    ft_config_free(c);
    ft_config_free(d);
}
END_TEST

/* ----------------------------------------------------------- errors */

START_TEST(bad_options_refused)
{
    ft_config *c = drawn();
    const ft_render_options bad[] = {
        opts(FT_VIEW_GRAINS, 0, 12, 0.5),     opts(FT_VIEW_GRAINS, 65, 12, 0.5),
        opts(FT_VIEW_GRAINS, -8, 12, 0.5),    opts((ft_render_view)3, 8, 12, 0.5),
        opts((ft_render_view)-1, 8, 12, 0.5), opts(FT_VIEW_FROZEN, 8, -1, 0.5),
        opts(FT_VIEW_FROZEN, 8, NAN, 0.5),    opts(FT_VIEW_LOADS, 8, 12, -0.1),
        opts(FT_VIEW_LOADS, 8, 12, 1.5),      opts(FT_VIEW_GRAINS, 8, 12, NAN)};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        uint8_t sentinel = 0, *px = &sentinel; /* must become NULL */
        uint32_t w, h;
        ck_assert_int_eq(ft_render_rgb(c, &bad[k], &px, &w, &h), FT_ERR_RANGE);
        ck_assert_ptr_null(px);
        ck_assert_int_eq(ft_render_size(c, &bad[k], &w, &h), FT_ERR_RANGE);
        FILE *f = tmpfile();
        ck_assert_int_eq(ft_render_png(c, &bad[k], f), FT_ERR_RANGE);
        ck_assert_int_eq(ftell(f), 0); /* nothing written */
        fclose(f);
    }
    /* the edges of the ranges are accepted */
    const ft_render_options good[] = {opts(FT_VIEW_FROZEN, 1, 0, 0),
                                      opts(FT_VIEW_LOADS, 64, INFINITY, 1)};
    for (size_t k = 0; k < 2; k++) {
        image im;
        ck_assert_int_eq(ft_render_rgb(c, &good[k], &im.px, &im.w, &im.h), FT_OK);
        free(im.px);
    }
    /* view names */
    ft_render_view v = FT_VIEW_GRAINS;
    ck_assert_int_eq(ft_render_view_parse("loads", &v), FT_OK);
    ck_assert_int_eq(v, FT_VIEW_LOADS);
    ck_assert_int_eq(ft_render_view_parse("frozen", &v), FT_OK);
    ck_assert_int_eq(v, FT_VIEW_FROZEN);
    ck_assert_int_eq(ft_render_view_parse("Grains", &v), FT_ERR_RANGE);
    ck_assert_int_eq(ft_render_view_parse("", &v), FT_ERR_RANGE);
    ck_assert_int_eq(v, FT_VIEW_FROZEN);
    ck_assert_str_eq(ft_render_view_name(FT_VIEW_GRAINS), "grains");
    ck_assert_str_eq(ft_render_view_name((ft_render_view)9), "?");
    ft_config_free(c);
}
END_TEST

/* The caps: 256 MiB of pixels and 1000000 pixels a side, FT_ERR_SIZE
 * before anything is allocated or written. */
START_TEST(too_large_images_refused)
{
    ft_config *c = NULL;
    uint32_t w = 0, h = 0;
    /* 131072 x 640 x 3 = 251658240 bytes: within the cap */
    ck_assert_int_eq(ft_config_new(1024, 9, &c), FT_OK);
    ft_render_options o = opts(FT_VIEW_GRAINS, 64, 12, 0.5);
    ck_assert_int_eq(ft_render_size(c, &o, &w, &h), FT_OK);
    require(w == 131072 && h == 640);
    ft_config_free(c);
    /* 131072 x 704 x 3 = 276824064 bytes: over */
    ck_assert_int_eq(ft_config_new(1024, 10, &c), FT_OK);
    ck_assert_int_eq(ft_render_size(c, &o, &w, &h), FT_ERR_SIZE);
    require(w == 131072 && h == 704);
    uint8_t sentinel = 0, *px = &sentinel; /* must become NULL */
    long before = ts_fail_live();
    ts_fail_arm(-1); /* count, fail nothing; no assertion inside: Check allocates too */
    ft_error err = ft_render_rgb(c, &o, &px, &w, &h);
    (void)ts_fail_disarm();
    ck_assert_int_eq(err, FT_ERR_SIZE);
    ck_assert_int_eq(ts_fail_live(), before);
    ck_assert_ptr_null(px);
    FILE *f = tmpfile();
    ck_assert_int_eq(ft_render_png(c, &o, f), FT_ERR_SIZE);
    ck_assert_int_eq(ftell(f), 0);
    fclose(f);
    ft_config_free(c);
    /* a whole box at the largest cell */
    ck_assert_int_eq(ft_config_new(1000, 1000, &c), FT_OK);
    ck_assert_int_eq(ft_render_size(c, &o, &w, &h), FT_ERR_SIZE);
    o.cell = 4; /* 8000 x 4004 x 3 = 96096000 bytes */
    ck_assert_int_eq(ft_render_size(c, &o, &w, &h), FT_OK);
    ft_config_free(c);
    /* a side of 1000000 pixels is accepted, one of 1000002 is not */
    o.cell = 1;
    ck_assert_int_eq(ft_config_new(500000, 1, &c), FT_OK);
    ck_assert_int_eq(ft_render_size(c, &o, &w, &h), FT_OK);
    ck_assert_uint_eq(w, 1000000);
    ft_config_free(c);
    ck_assert_int_eq(ft_config_new(500001, 1, &c), FT_OK);
    ck_assert_int_eq(ft_render_size(c, &o, &w, &h), FT_ERR_SIZE);
    ft_config_free(c);
    /* the writer checks its sizes too */
    uint8_t one[3] = {0, 0, 0};
    f = tmpfile();
    ck_assert_int_eq(ft_render_write_png(one, 0, 1, f), FT_ERR_SIZE);
    ck_assert_int_eq(ft_render_write_png(one, 1, 1000001, f), FT_ERR_SIZE);
    ck_assert_int_eq(ftell(f), 0);
    fclose(f);
}
END_TEST

/* A stream that cannot be written gives FT_ERR_IO through libpng's error
 * handler (longjmp), never an abort. */
START_TEST(write_failures_are_io_errors)
{
    ft_config *c = rained(20, 20, 1);
    ft_render_options o = opts(FT_VIEW_GRAINS, 8, 12, 0.5);
    FILE *ro = fopen(FT_TEST_DATA "/worked-example.map", "rb"); /* read-only */
    ck_assert_ptr_nonnull(ro);
    long before = ts_fail_live();
    ts_fail_arm(-1); /* count, fail nothing; no assertion inside: Check allocates too */
    ft_error err = ft_render_png(c, &o, ro);
    (void)ts_fail_disarm();
    ck_assert_int_eq(err, FT_ERR_IO);
    ck_assert_int_eq(ts_fail_live(), before);
    fclose(ro);
    FILE *full = fopen("/dev/full", "wb");
    if (full != NULL) {
        ck_assert_int_eq(ft_render_png(c, &o, full), FT_ERR_IO);
        fclose(full);
    }
    ft_config_free(c);
}
END_TEST

/* Every allocation of ft_render_png (the pixels, the loads, libpng's and
 * zlib's) failing in turn: FT_ERR_NOMEM each time, nothing leaked, and then
 * success with the same bytes as usual. */
START_TEST(every_allocation_failure_is_nomem)
{
    ft_config *c = rained(6, 6, 2);
    for (int v = 0; v < 3; v++) {
        ft_render_options o = opts((ft_render_view)v, 4, 5.0, 0.5);
        png_bytes ref = render_png(c, &o);
        for (long k = 0;; k++) {
            png_bytes b = {NULL, 0};
            FILE *f = open_memstream(&b.data, &b.len);
            ck_assert_ptr_nonnull(f);
            long before = ts_fail_live();
            ts_fail_arm(k);
            ft_error err = ft_render_png(c, &o, f);
            int injected = ts_fail_disarm();
            ck_assert_int_eq(fclose(f), 0);
            require_msg(ts_fail_live() == before, "view %d, allocation %ld: %ld blocks leaked", v,
                        k, ts_fail_live() - before);
            if (!injected) {
                ck_assert_int_eq(err, FT_OK);
                require(b.len == ref.len && memcmp(b.data, ref.data, b.len) == 0);
                ck_assert_int_gt(k, 3); /* pixels, png, info, zlib at least */
                free(b.data);
                break;
            }
            require_msg(err == FT_ERR_NOMEM, "view %d, allocation %ld: error %d", v, k, err);
            free(b.data);
        }
        free(ref.data);
    }
    ft_config_free(c);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("render");
    TCase *tc = tcase_create("render");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, R1_R2_site_centres_and_size);
    tcase_add_test(tc, R2_cell_one_diagonals);
    tcase_add_test(tc, R2_independent_rectangle_model);
    tcase_add_test(tc, R3_allowed_pairs_never_overlap);
    tcase_add_test(tc, R1_mirror_is_the_flipped_picture);
    tcase_add_test(tc, R10_frozen_view_is_the_frozen_grains);
    tcase_add_test(tc, ramp_is_monotone);
    tcase_add_test(tc, R10_loads_view_is_monotone_in_load);
    tcase_add_test(tc, png_round_trip);
    tcase_add_test(tc, png_byte_identical);
    tcase_add_test(tc, bad_options_refused);
    tcase_add_test(tc, too_large_images_refused);
    tcase_add_test(tc, write_failures_are_io_errors);
    tcase_add_test(tc, every_allocation_failure_is_nomem);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
