/* message.c - the program's messages and exit statuses (spec/FORMATS.md
 * section 6): every message one line on stderr, "frictris: ..."; exit
 * status 0 success, 1 runtime failure, 2 bad usage or bad input. */
#include "util.h"

#include <stdlib.h>
#include <string.h>

/* Writes "frictris: " and the message as one line on stderr.  A control
 * character (one that came with a file name or a --set argument, e.g. a
 * newline or a tab) or a byte outside ASCII (0x80 and above: whatever a
 * terminal would make of it) is shown as \xNN, so that every message stays
 * one line of visible ASCII text. */
void cli_say_v(const char *fmt, va_list ap)
{
    char small[2048];
    va_list copy;
    va_copy(copy, ap);
    int need = vsnprintf(small, sizeof small, fmt, copy);
    va_end(copy);
    char *msg = small;
    if (need >= (int)sizeof small && (msg = malloc((size_t)need + 1)) != NULL)
        vsnprintf(msg, (size_t)need + 1, fmt, ap);
    if (msg == NULL)
        msg = small; /* no memory: the message cut short */
    /* The line built whole, then written in one write: stderr is unbuffered,
     * and the runs of a sweep write to it at once (one line each, never
     * interleaved byte by byte). */
    size_t n = strlen(msg), len = 0;
    char line_small[4096];
    char *line = 10 + 4 * n + 2 <= sizeof line_small ? line_small : malloc(10 + 4 * n + 2);
    if (line == NULL) {
        line = line_small;
        n = (sizeof line_small - 12) / 4; /* no memory: the message cut short */
    }
    memcpy(line, "frictris: ", 10);
    len = 10;
    for (size_t k = 0; k < n; k++) {
        unsigned char c = (unsigned char)msg[k];
        if (c < 0x20 || c >= 0x7f) /* a control byte, or one outside ASCII */
            len += (size_t)snprintf(line + len, 5, "\\x%02x", (unsigned)c);
        else
            line[len++] = (char)c;
    }
    line[len++] = '\n';
    fwrite(line, 1, len, stderr);
    if (line != line_small)
        free(line);
    if (msg != small)
        free(msg);
}

void cli_say(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cli_say_v(fmt, ap);
    va_end(ap);
}

int cli_usage_error(const char *fmt, ...)
{
    char text[1200];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text, sizeof text, fmt, ap);
    va_end(ap);
    cli_say("error: %s (see frictris --help)", text);
    return EXIT_INPUT;
}

int cli_exit_status(ft_error err)
{
    switch (err) {
    case FT_OK: return 0;
    case FT_ERR_NOMEM:
    case FT_ERR_IO: return EXIT_RUNTIME;
    default: return EXIT_INPUT;
    }
}

int cli_errno_status(int e) { return cli_exit_status(ft_error_of_errno(e)); }

int cli_report(const ft_diag *diag)
{
    char buf[1200];
    ft_diag_format(diag, buf, sizeof buf);
    cli_say("%s", buf);
    return cli_exit_status(diag->code);
}
