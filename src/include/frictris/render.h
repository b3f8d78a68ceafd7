/* render.h - pictures of a configuration: RGB pixels and PNG files
 * (libfrictris_render, libpng).  The conventions are common.h's.
 *
 * Draws the tilted lattice of spec/MODEL.md R1 with every grain (R2) as a
 * rectangle along its long axis, in one of three views: the grains grey by
 * orientation, the frozen grains of R10 in black (the paper's figure 1,
 * bottom), or every grain coloured by its R10 load.  The walls and the
 * floor are thin black lines.
 *
 * Geometry (all lengths in pixels; c is the cell size, options.cell):
 *  - The centre of site (x, y) is the pixel corner ((x + 1) c, (H - y) c):
 *    image x grows to the right, image y downwards.  The four neighbours of
 *    a site are at (+-c, +-c), a distance d = c sqrt(2) away.
 *  - The image is 2 L c pixels wide and (H + 1) c high.  The left wall
 *    (x = -1) runs along pixel column 0, the right wall (x = 2L-1) along the
 *    last column and the floor (y = -1) along the last row, each
 *    FT_RENDER_FRAME_PX(c) pixels thick, drawn over everything else.
 *  - A grain is the rectangle centred on its site with half-length 3/5 d
 *    along its long axis ("/", pixel direction (+1, -1), for A; "\" for B)
 *    and half-width 3/10 d across it.  A pixel belongs to it when the
 *    pixel's centre lies strictly inside; this is decided in integers
 *    (no rounding, no anti-aliasing).  With s = dx - dy and t = dx + dy
 *    (dx, dy: the pixel centre minus the site centre, integers as s and t
 *    always are), an A covers 5|s| < 6c and 5|t| < 3c, a B 5|t| < 6c and
 *    5|s| < 3c.
 *  - Exactness: in units of d along the two diagonals the sites form the
 *    integer square lattice, an A grain is [-0.6, 0.6] x [-0.3, 0.3] and a
 *    B grain [-0.3, 0.3] x [-0.6, 0.6].  Two grains of one orientation one
 *    step apart along their axis overlap (0.6 + 0.6 > 1): the pair that R3
 *    forbids.  Every pair that R3 allows is disjoint: same orientation one
 *    step across the axis (0.3 + 0.3 < 1), different orientations one step
 *    apart (0.6 + 0.3 < 1), and any two grains further apart (their
 *    bounding boxes, +-0.9 c around the centres, are 2 c or more apart).
 *    No pixel centre can lie in two disjoint rectangles, whatever c.
 *  - For c >= 5 no grain reaches the walls' or the floor's line; below
 *    that the frame may hide a pixel of a grain next to a wall.
 *
 * Colours (RGB): background and empty sites white; the grains view draws A
 * grains FT_RENDER_GREY_A and B grains FT_RENDER_GREY_B (R = G = B); the
 * frozen view draws the grains with load >= w_c (R10) FT_RENDER_GREY_FROZEN
 * and leaves the others out; the loads view colours every grain by
 * ft_render_ramp(log(load) / log(max load)) (t = 0 when the largest load is
 * 1).  Grains are drawn in site order, so that the picture depends only on
 * the configuration, not on the grains' numbering.  A configuration that
 * violates R3 (ft_config_place_unchecked) is drawn too, a later grain over
 * an earlier one.
 *
 * Loads are those of the configuration as it stands (not relaxed again),
 * as `frictris loads` prints them.
 */
#ifndef FRICTRIS_RENDER_H
#define FRICTRIS_RENDER_H

#include "frictris/model.h"

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* What the picture shows. */
typedef enum ft_render_view {
    FT_VIEW_GRAINS = 0, /* every grain, grey by orientation */
    FT_VIEW_FROZEN,     /* only the frozen grains (load >= w_c), black */
    FT_VIEW_LOADS       /* every grain coloured by its load */
} ft_render_view;

typedef struct ft_render_options {
    ft_render_view view;
    int cell;   /* c, pixels between a site and its neighbours along x and
                   along y: FT_RENDER_CELL_MIN..FT_RENDER_CELL_MAX */
    double w_c; /* R10 threshold, >= 0, may be +inf (frozen and loads views) */
    double q;   /* R10 axis share, in [0, 1] (frozen and loads views) */
} ft_render_options;

#define FT_RENDER_CELL_MIN 1
#define FT_RENDER_CELL_MAX 64
#define FT_RENDER_CELL_DEFAULT 8

/* Caps: an image side at most 1000000 pixels (the limit of a default
 * libpng reader), and at most 256 MiB of RGB pixels (3 bytes each). */
#define FT_RENDER_MAX_SIDE 1000000u
#define FT_RENDER_MAX_BYTES ((uint64_t)256 << 20)

/* The grey levels (R = G = B) of the views and the frame. */
#define FT_RENDER_WHITE 0xFF
#define FT_RENDER_GREY_A 0x50
#define FT_RENDER_GREY_B 0xA8
#define FT_RENDER_GREY_FROZEN 0x00
#define FT_RENDER_GREY_FRAME 0x00

/* Thickness of the wall and floor lines for cell size c, in pixels. */
#define FT_RENDER_FRAME_PX(c) ((c) < 16 ? 1 : (c) / 16)

/* The defaults: grains view, cell 8, w_c = 12, q = 0.5 (spec/MODEL.md). */
FT_EXPORT void ft_render_options_init(ft_render_options *opt);

/* "grains", "frozen", "loads"; "?" for a value outside the enum. */
FT_EXPORT const char *ft_render_view_name(ft_render_view view);
/* The view named name (as ft_render_view_name spells it): FT_OK, or
 * FT_ERR_RANGE for any other string (*view unchanged). */
FT_EXPORT ft_error ft_render_view_parse(const char *name, ft_render_view *view);

/* The colour of position t in [0, 1] on the loads view's ramp: 129 levels
 * (t rounded to a multiple of 1/128) interpolated between 9 stops of the
 * viridis colour map, dark violet (t = 0) to yellow (t = 1), in integer
 * arithmetic.  Its luma 0.2126 R + 0.7152 G + 0.0722 B increases strictly
 * with the level.  t below 0 or NaN counts as 0, above 1 as 1. */
FT_EXPORT void ft_render_ramp(double t, uint8_t rgb[3]);

/* The image size for cfg at opt->cell: *width = 2 L c, *height = (H + 1) c.
 * FT_ERR_RANGE for options outside their ranges (any view: cell, view,
 * w_c, q), FT_ERR_SIZE for an image over the caps above (the sizes are
 * still stored). */
FT_EXPORT ft_error ft_render_size(const ft_config *cfg, const ft_render_options *opt,
                                  uint32_t *width, uint32_t *height);

/* Renders cfg into a new buffer of *width x *height RGB pixels, 3 bytes
 * each (R, G, B), rows top to bottom without padding.  *pixels is
 * owned by the caller, who releases it with ft_buffer_free().  Errors
 * as ft_render_size, or FT_ERR_NOMEM; on error *pixels is NULL. */
FT_EXPORT ft_error ft_render_rgb(const ft_config *cfg, const ft_render_options *opt,
                                 uint8_t **pixels, uint32_t *width, uint32_t *height);

/* Writes width x height RGB pixels (as ft_render_rgb makes them) to out as
 * an 8-bit RGB, non-interlaced PNG: compression level 6, filter "none",
 * IDAT chunks of 8192 bytes, no time chunk, one tEXt "Software" =
 * "frictris FT_VERSION".  The same pixels give the same bytes (for one
 * build of libpng and zlib).  The stream is flushed.  FT_ERR_SIZE for
 * sizes over the caps (or 0), FT_ERR_NOMEM, FT_ERR_IO when writing fails
 * (libpng's errors are caught; nothing aborts).  out is not closed; after
 * an error it holds a partial file. */
FT_EXPORT ft_error ft_render_write_png(const uint8_t *pixels, uint32_t width, uint32_t height,
                                       FILE *out);

/* ft_render_rgb, then ft_render_write_png: errors of both. */
FT_EXPORT ft_error ft_render_png(const ft_config *cfg, const ft_render_options *opt, FILE *out);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_RENDER_H */
