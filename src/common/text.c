/* text.c - the text conventions of the formats (spec/FORMATS.md section 0)
 * and the one lexer of `key = value` lines (sections 1 and 8), shared by
 * every reader so that a rule of the text is written once. */
#include "frictris/common.h"

#include <string.h>

int ft_text_next_line(const char *text, size_t len, size_t *pos, size_t *number, ft_text_line *out)
{
    if (*pos >= len)
        return 0;
    const char *nl = memchr(text + *pos, '\n', len - *pos);
    size_t ll = nl ? (size_t)(nl - (text + *pos)) : len - *pos;
    out->start = text + *pos;
    out->len = ll;
    out->number = ++*number;
    *pos += ll + (nl ? 1 : 0);
    return 1;
}

/* Refuses a byte that the text formats may not contain. */
static ft_error check_byte(unsigned char c, const char *file, size_t line, size_t column,
                           ft_diag *diag)
{
    if (c >= 0x20 && c <= 0x7e)
        return FT_OK;
    if (c == '\r')
        ft_diag_set(
            diag, FT_ERR_SYNTAX, file, line, column,
            "carriage return: lines must end with LF only (CRLF line endings are not accepted)");
    else if (c == '\t')
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, column, "tab character: use spaces");
    else
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, column,
                    "byte 0x%02x: the format is printable ASCII text", (unsigned)c);
    return FT_ERR_SYNTAX;
}

ft_error ft_text_check_line(const char *text, size_t len, const char *file, size_t line,
                            size_t max_line, ft_diag *diag)
{
    if (line == 1 && len >= 3 && (unsigned char)text[0] == 0xef && (unsigned char)text[1] == 0xbb &&
        (unsigned char)text[2] == 0xbf) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, 1, 1,
                    "UTF-8 byte-order mark at the start of the file: save it without one");
        return FT_ERR_SYNTAX;
    }
    if (len > max_line) {
        ft_diag_set(diag, FT_ERR_SYNTAX, file, line, max_line + 1, "line longer than %zu bytes",
                    max_line);
        return FT_ERR_SYNTAX;
    }
    for (size_t i = 0; i < len; i++)
        if (check_byte((unsigned char)text[i], file, line, i + 1, diag) != FT_OK)
            return FT_ERR_SYNTAX;
    return FT_OK;
}

void ft_text_kv_lex(const char *ln, size_t len, ft_text_kv *out)
{
    memset(out, 0, sizeof *out);
    size_t i = 0;
    while (i < len && ln[i] == ' ')
        i++;
    if (i == len || ln[i] == '#') {
        out->blank = 1;
        return;
    }
    /* A '#' after a space ends the content (a trailing comment). */
    size_t end = len;
    for (size_t j = i + 1; j < len; j++)
        if (ln[j] == '#' && ln[j - 1] == ' ') {
            end = j;
            break;
        }
    while (end > i && ln[end - 1] == ' ')
        end--;
    size_t eq = i;
    while (eq < end && ln[eq] != '=')
        eq++;
    size_t key_end = eq;
    while (key_end > i && ln[key_end - 1] == ' ')
        key_end--;
    size_t v = eq < end ? eq + 1 : end;
    while (v < end && ln[v] == ' ')
        v++;
    out->start = i;
    out->end = end;
    out->eq = eq;
    out->key_end = key_end;
    out->value = v;
}
