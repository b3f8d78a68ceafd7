/* io_internal.h - what the format modules of io share (not installed). */
#ifndef FT_IO_INTERNAL_H
#define FT_IO_INTERNAL_H

#include "frictris/io.h"

#include <stddef.h>

/* A path named in a file is relative to the file's folder: joins path to
 * base_dir into dst (size bytes, always NUL-terminated).  An absolute path,
 * or a base_dir that is NULL, "" or ".", leaves path as it is; no second
 * slash follows a base_dir ending in one (POSIX leaves a leading "//"
 * implementation-defined).  Returns the length the result needs: size or
 * more means it was cut. */
size_t ft_io_join_path(char *dst, size_t size, const char *base_dir, const char *path);

/* ft_io_join_path into dst (FT_PATH_MAX bytes), refusing a result that does
 * not fit: FT_ERR_RANGE with diag at file:line:column, "WHAT: path longer
 * than 4095 bytes". */
ft_error ft_io_join_checked(char *dst, const char *base_dir, const char *path, const char *what,
                            const char *file, size_t line, size_t column, ft_diag *diag);

/* Where a writer puts its bytes: returns non-zero when they could not be
 * written (the writer goes on, and reports FT_ERR_IO at the end). */
typedef int (*ft_io_sink)(void *ctx, const char *bytes, size_t n);

/* The map format's bytes of cfg (FORMATS.md section 2) into sink: the one
 * map writer, for ft_map_write and the checkpoints' maps.  FT_OK,
 * FT_ERR_IO or FT_ERR_NOMEM. */
ft_error ft_io_map_emit(const ft_config *cfg, ft_io_sink sink, void *ctx);

#endif /* FT_IO_INTERNAL_H */
