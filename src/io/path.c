/* path.c - the paths that files name, relative to the file's folder
 * (io_internal.h): joined once, the same way for every format. */
#include "io_internal.h"

#include <stdio.h>
#include <string.h>

size_t ft_io_join_path(char *dst, size_t size, const char *base_dir, const char *path)
{
    int k;
    if (path[0] != '/' && base_dir != NULL && base_dir[0] != '\0' && strcmp(base_dir, ".") != 0) {
        const char *sep = base_dir[strlen(base_dir) - 1] == '/' ? "" : "/";
        k = snprintf(dst, size, "%s%s%s", base_dir, sep, path);
    } else {
        k = snprintf(dst, size, "%s", path);
    }
    return k < 0 ? size : (size_t)k;
}

ft_error ft_io_join_checked(char *dst, const char *base_dir, const char *path, const char *what,
                            const char *file, size_t line, size_t column, ft_diag *diag)
{
    if (ft_io_join_path(dst, FT_PATH_MAX, base_dir, path) < FT_PATH_MAX)
        return FT_OK;
    ft_diag_set(diag, FT_ERR_RANGE, file, line, column, "%s: path longer than %d bytes", what,
                FT_PATH_MAX - 1);
    return FT_ERR_RANGE;
}
