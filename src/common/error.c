/* error.c - error codes, their messages, and diagnostics (common.h). */
#include "frictris/common.h"

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *ft_error_message(ft_error err)
{
    switch (err) {
    case FT_OK: return "success";
    case FT_ERR_NOMEM: return "out of memory";
    case FT_ERR_IO: return "input/output error";
    case FT_ERR_ARG: return "invalid arguments";
    case FT_ERR_STATE: return "object not in a state that allows this";
    case FT_ERR_UNSUPPORTED: return "not supported here";
    case FT_ERR_SYNTAX: return "syntax error";
    case FT_ERR_RANGE: return "value out of range";
    case FT_ERR_SIZE: return "box too large";
    case FT_ERR_KEY: return "bad key";
    case FT_ERR_EXCLUSION: return "two grains of the same orientation touch along their axis (R3)";
    case FT_ERR_NOT_SITE: return "position is not a site of the box (R1)";
    case FT_ERR_OCCUPIED: return "site already holds a grain (R2)";
    case FT_ERR_EMPTY: return "no grain there";
    case FT_ERR_INADMISSIBLE: return "placement not admissible (R4)";
    case FT_ERR_CONVERGE: return "the fit did not converge";
    case FT_ERR_PATH: return "a path that cannot be opened or created";
    }
    return "unknown error";
}

void ft_diag_clear(ft_diag *diag)
{
    if (diag != NULL)
        memset(diag, 0, sizeof *diag);
}

void ft_diag_set(ft_diag *diag, ft_error code, const char *file, size_t line, size_t column,
                 const char *fmt, ...)
{
    if (fmt == NULL || diag == NULL)
        return;
    diag->code = code;
    snprintf(diag->file, sizeof diag->file, "%s", file ? file : "");
    diag->line = line;
    diag->column = column;
    va_list ap;
    va_start(ap, fmt);
    ft_vsnprintf(diag->text, sizeof diag->text, fmt, ap);
    va_end(ap);
}

/* Appends to buf[*used .. size) with truncation; snprintf returns the length
 * it wanted, so *used stops at size. */
static void append(char *buf, size_t size, size_t *used, const char *fmt, ...) FT_PRINTF(4, 5);
static void append(char *buf, size_t size, size_t *used, const char *fmt, ...)
{
    if (*used >= size)
        return;
    va_list ap;
    va_start(ap, fmt);
    int k = ft_vsnprintf(buf + *used, size - *used, fmt, ap);
    va_end(ap);
    if (k > 0)
        *used += (size_t)k < size - *used ? (size_t)k : size - *used;
}

void ft_diag_format(const ft_diag *diag, char *buf, size_t size)
{
    if (buf == NULL || size == 0)
        return;
    buf[0] = '\0';
    size_t used = 0;
    if (diag->file[0] != '\0') {
        append(buf, size, &used, "%s:", diag->file);
        if (diag->line > 0) {
            append(buf, size, &used, "%zu:", diag->line);
            if (diag->column > 0)
                append(buf, size, &used, "%zu:", diag->column);
        }
        append(buf, size, &used, " ");
    }
    append(buf, size, &used, "error: %s",
           diag->text[0] ? diag->text : ft_error_message(diag->code));
}

ft_error ft_error_of_errno(int e)
{
    switch (e) {
    case ENOSPC:
    case EIO:
    case EDQUOT:
    case EFBIG:
    case EMFILE:
    case ENFILE:
    case ENOBUFS: return FT_ERR_IO;
    case ENOMEM: return FT_ERR_NOMEM;
    default: return FT_ERR_PATH;
    }
}
