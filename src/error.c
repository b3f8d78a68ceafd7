/* error.c - error codes, their messages and diagnostics. */
#include "ft_internal.h"

#include <stdarg.h>
#include <string.h>

const char *ft_error_message(ft_error err)
{
    switch (err) {
    case FT_OK: return "success";
    case FT_ERR_NOMEM: return "out of memory";
    case FT_ERR_IO: return "input/output error";
    case FT_ERR_USAGE: return "bad usage";
    case FT_ERR_SYNTAX: return "syntax error";
    case FT_ERR_RANGE: return "value out of range";
    case FT_ERR_SIZE: return "box too large";
    case FT_ERR_KEY: return "bad key";
    case FT_ERR_EXCLUSION: return "two grains of the same orientation touch along their axis (R3)";
    case FT_ERR_NOT_SITE: return "position is not a site of the box (R1)";
    case FT_ERR_OCCUPIED: return "site already holds a grain (R2)";
    case FT_ERR_EMPTY: return "no grain there";
    case FT_ERR_INADMISSIBLE: return "placement not admissible (R4)";
    }
    return "unknown error";
}

int ft_error_exit_status(ft_error err)
{
    switch (err) {
    case FT_OK: return 0;
    case FT_ERR_NOMEM:
    case FT_ERR_IO: return 1;
    default: return 2;
    }
}

void ft_diag_clear(ft_diag *diag)
{
    if (diag == NULL)
        return;
    memset(diag, 0, sizeof *diag);
}

void ft_diag_format(const ft_diag *diag, char *buf, size_t size)
{
    if (size == 0)
        return;
    buf[0] = '\0';
    size_t used = 0;
    /* Appends with truncation; snprintf returns the length it wanted. */
#define FT_APPEND(...)                                                     \
    do {                                                                   \
        if (used < size) {                                                 \
            int k_ = snprintf(buf + used, size - used, __VA_ARGS__);       \
            if (k_ > 0)                                                    \
                used += (size_t)k_ < size - used ? (size_t)k_ : size - used; \
        }                                                                  \
    } while (0)
    if (diag->file[0] != '\0') {
        FT_APPEND("%s:", diag->file);
        if (diag->line > 0) {
            FT_APPEND("%zu:", diag->line);
            if (diag->column > 0)
                FT_APPEND("%zu:", diag->column);
        }
        FT_APPEND(" ");
    }
    FT_APPEND("error: %s", diag->text[0] ? diag->text : ft_error_message(diag->code));
#undef FT_APPEND
}

void ft_diag_set(ft_diag *diag, ft_error code, const char *file, size_t line, size_t column,
                 const char *fmt, ...)
{
    if (diag == NULL)
        return;
    diag->code = code;
    snprintf(diag->file, sizeof diag->file, "%s", file ? file : "");
    diag->line = line;
    diag->column = column;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(diag->text, sizeof diag->text, fmt, ap);
    va_end(ap);
}
