/* csv.c - CSV fields written (io.h; the reader is common's ft_csv_split). */
#include "frictris/io.h"

#include <string.h>

ft_error ft_csv_write_field(const char *value, FILE *out)
{
    if (value == NULL || out == NULL)
        return FT_ERR_ARG;
    int bad = 0;
    if (strpbrk(value, ",\"") == NULL) {
        bad = fputs(value, out) == EOF;
        return bad ? FT_ERR_IO : FT_OK;
    }
    bad |= fputc('"', out) == EOF;
    for (const char *c = value; *c; c++) {
        if (*c == '"')
            bad |= fputc('"', out) == EOF;
        bad |= fputc(*c, out) == EOF;
    }
    bad |= fputc('"', out) == EOF;
    return bad ? FT_ERR_IO : FT_OK;
}
