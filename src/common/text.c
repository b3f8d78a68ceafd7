/* text.c - the text conventions of the formats (spec/FORMATS.md section 0)
 * and the one lexer of `key = value` lines (sections 1 and 8), shared by
 * every reader so that a rule of the text is written once. */
#include "frictris/common.h"

#include <stdbool.h>
#include <string.h>

int ft_text_next_line(const char *text, size_t len, size_t *pos, size_t *number, ft_text_line *out)
{
    if (text == NULL || pos == NULL || number == NULL || out == NULL || *pos >= len)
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
    if (text == NULL || file == NULL)
        return FT_ERR_ARG;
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

/* Whether the '"' at ln[j] opens a quoted string: at the start of a word
 * (after a space or an '=') or of a map path (after "map:"'s ':').  A '"'
 * inside an unquoted word is an ordinary character. */
static bool opens_quote(const char *ln, size_t j)
{
    return ln[j] == '"' && (j == 0 || ln[j - 1] == ' ' || ln[j - 1] == '=' || ln[j - 1] == ':');
}

/* The index just past the quoted string that opens at ln[j] (its closing
 * '"'), or len when it is not closed. */
static size_t skip_quoted(const char *ln, size_t len, size_t j)
{
    for (size_t k = j + 1; k < len; k++) {
        if (ln[k] == '\\')
            k++;
        else if (ln[k] == '"')
            return k + 1;
    }
    return len;
}

size_t ft_text_word_end(const char *s, size_t len, size_t i)
{
    if (s == NULL)
        return 0;
    while (i < len && s[i] != ' ')
        i = opens_quote(s, i) ? skip_quoted(s, len, i) : i + 1;
    return i;
}

static int hex_value(char c)
{
    return c >= '0' && c <= '9'   ? c - '0'
           : c >= 'a' && c <= 'f' ? c - 'a' + 10
           : c >= 'A' && c <= 'F' ? c - 'A' + 10
                                  : -1;
}

long ft_text_unquote(const char *s, size_t len, char *out, size_t size, size_t *stop,
                     const char **why)
{
    if (s == NULL || out == NULL)
        return -1;
    size_t n = 0, k = 1;
    *why = NULL;
    for (; k < len && s[k] != '"'; k++) {
        int c = (unsigned char)s[k];
        if (c == '\\') {
            int hi = k + 3 < len ? hex_value(s[k + 2]) : -1,
                lo = hi >= 0 ? hex_value(s[k + 3]) : -1;
            if (k + 1 < len && (s[k + 1] == '"' || s[k + 1] == '\\')) {
                c = (unsigned char)s[++k];
            } else if (k + 1 < len && s[k + 1] == 'x' && lo >= 0 && (hi | lo) != 0) {
                c = hi * 16 + lo;
                k += 3;
            } else {
                *stop = k;
                *why = "unknown escape: a quoted path knows \\\\, \\\" and \\xNN (NN not 00)";
                return -1;
            }
        }
        if (n + 1 >= size) {
            *stop = k;
            *why = "too long";
            return -1;
        }
        out[n++] = (char)c;
    }
    if (k >= len) {
        *stop = len;
        *why = "the quoted path has no closing '\"'";
        return -1;
    }
    if (k + 1 != len) {
        *stop = k + 1;
        *why = "unexpected characters after the closing '\"'";
        return -1;
    }
    out[n] = '\0';
    return (long)n;
}

bool ft_text_needs_quotes(const char *s)
{
    if (s == NULL)
        return 0;
    size_t n = strlen(s);
    if (n == 0 || s[0] == '"' || s[n - 1] == ' ' || strstr(s, " #") != NULL)
        return true;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (c < 0x20 || c > 0x7e || (c == '"' && opens_quote(s, i)))
            return true;
    }
    return false;
}

size_t ft_text_quote(const char *s, char *out, size_t size)
{
    if (s == NULL)
        return 0;
    static const char hex[] = "0123456789abcdef";
    size_t n = 0;
#define PUT(ch)                                                                                    \
    do {                                                                                           \
        if (n + 1 < size)                                                                          \
            out[n] = (ch);                                                                         \
        n++;                                                                                       \
    } while (0)
    PUT('"');
    for (const unsigned char *c = (const unsigned char *)s; *c; c++) {
        if (*c == '"' || *c == '\\') {
            PUT('\\');
            PUT((char)*c);
        } else if (*c < 0x20 || *c > 0x7e) {
            PUT('\\');
            PUT('x');
            PUT(hex[*c >> 4]);
            PUT(hex[*c & 15]);
        } else {
            PUT((char)*c);
        }
    }
    PUT('"');
#undef PUT
    if (size > 0)
        out[n < size ? n : size - 1] = '\0';
    return n;
}

void ft_text_kv_lex(const char *ln, size_t len, ft_text_kv *out)
{
    if (ln == NULL || out == NULL)
        return;
    memset(out, 0, sizeof *out);
    size_t i = 0;
    while (i < len && ln[i] == ' ')
        i++;
    if (i == len || ln[i] == '#') {
        out->blank = 1;
        return;
    }
    /* A '#' after a space ends the content (a trailing comment), unless it
     * is inside a quoted string. */
    size_t end = len;
    for (size_t j = i + 1; j < len; j++) {
        if (opens_quote(ln, j)) {
            j = skip_quoted(ln, len, j) - 1;
        } else if (ln[j] == '#' && ln[j - 1] == ' ') {
            end = j;
            break;
        }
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
