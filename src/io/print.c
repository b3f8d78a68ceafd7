/* print.c - ft_fprintf (io.h): common's locale-free formatter, written to
 * a stream, for every writer of io, analysis and conformance. */
#include "frictris/io.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>

static int put_stream(void *ctx, const char *text, size_t len)
{
    return fwrite(text, 1, len, (FILE *)ctx) == len ? 0 : -1;
}

int ft_vfprintf(FILE *out, const char *fmt, va_list ap)
{
    if (out == NULL) {
        errno = EINVAL;
        return -1;
    }
    return ft_format_to(put_stream, out, fmt, ap);
}

int ft_fprintf(FILE *out, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = ft_vfprintf(out, fmt, ap);
    va_end(ap);
    return n;
}
