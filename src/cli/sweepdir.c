/* sweepdir.c - a sweep's folder as the program handles it (sweepdir.h). */
#include "sweepdir.h"

#include <stdlib.h>
#include <sys/stat.h>

static ft_error parse_sweep(const char *text, size_t len, const char *file, const char *base_dir,
                            void *out, ft_diag *diag)
{
    return ft_sweep_parse(text, len, file, base_dir, out, diag);
}

int sweepdir_load(const char *path, ft_sweep **sw)
{
    return cli_parse_file(path, FT_SCENE_MAX_BYTES, NULL, parse_sweep, sw);
}

void sweepdir_run_path(const ft_sweep *sw, const char *dir, size_t i, const char *ext, char *buf,
                       size_t size)
{
    char name[1024];
    ft_sweep_name(sw, i, name, sizeof name);
    snprintf(buf, size, "%s/runs/%s.%s", dir, name, ext);
}

bool sweepdir_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

int sweepdir_write_index(const ft_sweep *sw, const char *dir)
{
    cli_output o;
    int status = cli_output_open_in(&o, dir, "index.csv", "the index");
    if (status != 0)
        return status;
    (void)ft_sweep_index_write(sw, o.f); /* a write error is reported when closing */
    return cli_output_close(&o, true);
}
