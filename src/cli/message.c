/* message.c - the program's messages and exit statuses (spec/FORMATS.md
 * section 6): every message one line on stderr, "frictris: ..."; exit
 * status 0 success, 1 runtime failure, 2 bad usage or bad input. */
#include "util.h"

#include <stdlib.h>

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
    fputs("frictris: ", stderr);
    for (const unsigned char *c = (const unsigned char *)msg; *c; c++) {
        if (*c < 0x20 || *c >= 0x7f) /* a control byte, or one outside ASCII */
            fprintf(stderr, "\\x%02x", (unsigned)*c);
        else
            fputc(*c, stderr);
    }
    fputc('\n', stderr);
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

int cli_report(const ft_diag *diag)
{
    char buf[1200];
    ft_diag_format(diag, buf, sizeof buf);
    cli_say("%s", buf);
    return cli_exit_status(diag->code);
}
