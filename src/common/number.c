/* number.c - the one number grammar of every format and every option
 * (spec/FORMATS.md section 0, "Numbers"): scene and sweep values, map
 * headers, traces, loads dumps, indexes and the program's numeric options
 * all read their numbers here, so that "4.0", "0x4", " 4", "+4", "nan",
 * "inf" and "1e999" mean the same thing (a refusal) wherever they appear. */
#include "frictris/common.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static bool is_digit(char c) { return c >= '0' && c <= '9'; }

static bool is_hex(char c)
{
    return is_digit(c) || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
}

ft_number_verdict ft_number_uint(const char *s, size_t len, uint64_t *out, size_t *stop)
{
    if (out == NULL || s == NULL)
        return FT_NUMBER_NONE;
    *stop = 0;
    if (len > 0 && (s[0] == '-' || s[0] == '+'))
        return FT_NUMBER_SIGN;
    size_t i = 0;
    uint64_t n = 0;
    bool overflow = false;
    for (; i < len && is_digit(s[i]); i++) {
        unsigned d = (unsigned)(s[i] - '0');
        if (n > (UINT64_MAX - d) / 10)
            overflow = true;
        else
            n = n * 10 + d;
    }
    *stop = i;
    if (i == 0)
        return FT_NUMBER_NONE;
    if (i < len)
        return FT_NUMBER_TRAILING;
    if (overflow)
        return FT_NUMBER_OVERFLOW;
    *out = n;
    return FT_NUMBER_OK;
}

/* The end of the digits of s[i .. len) (hexadecimal ones when hex); counts
 * them into *digits and notes a non-zero one. */
static size_t scan_digits(const char *s, size_t len, size_t i, bool hex, size_t *digits,
                          bool *nonzero)
{
    for (; i < len && (hex ? is_hex(s[i]) : is_digit(s[i])); i++, ++*digits)
        *nonzero |= s[i] != '0';
    return i;
}

size_t ft_number_real_prefix(const char *s, size_t len, bool *nonzero)
{
    if (s == NULL)
        return 0;
    size_t digits = 0;
    bool nz = false;
    bool hex = len >= 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
    size_t i = scan_digits(s, len, hex ? 2 : 0, hex, &digits, &nz);
    if (i < len && s[i] == '.')
        i = scan_digits(s, len, i + 1, hex, &digits, &nz);
    if (nonzero != NULL)
        *nonzero = nz;
    if (digits == 0)
        return 0;
    /* an exponent (decimal digits after e or E, or p or P for hex) counts
     * only when it has digits */
    if (i < len && (hex ? (s[i] == 'p' || s[i] == 'P') : (s[i] == 'e' || s[i] == 'E'))) {
        size_t j = i + 1;
        if (j < len && (s[j] == '+' || s[j] == '-'))
            j++;
        size_t exp_digits = 0;
        bool unused = false;
        size_t end = scan_digits(s, len, j, false, &exp_digits, &unused);
        if (exp_digits > 0)
            i = end;
    }
    return i;
}

ft_number_verdict ft_number_real(const char *s, size_t len, double *out, size_t *stop)
{
    if (out == NULL || s == NULL)
        return FT_NUMBER_NONE;
    bool nonzero = false;
    *stop = 0;
    if (len > 0 && (s[0] == '-' || s[0] == '+'))
        return FT_NUMBER_SIGN;
    size_t n = ft_number_real_prefix(s, len, &nonzero);
    *stop = n;
    if (n == 0)
        return FT_NUMBER_NONE;
    if (n < len)
        return FT_NUMBER_TRAILING;
    /* strtod needs a terminated string: a copy, on the stack when short */
    char small[128], *buf = n < sizeof small ? small : malloc(n + 1);
    if (buf == NULL)
        return FT_NUMBER_NOMEM;
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *end = NULL;
    errno = 0;
    double d = strtod(buf, &end);
    size_t read = (size_t)(end - buf);
    if (buf != small)
        free(buf);
    if (read != n)
        return FT_NUMBER_LOCALE; /* a locale whose decimal point is not '.' */
    if (isinf(d))
        return FT_NUMBER_OVERFLOW;
    if (d == 0.0 && nonzero)
        return FT_NUMBER_UNDERFLOW;
    *out = d;
    return FT_NUMBER_OK;
}

const char *ft_number_verdict_text(ft_number_verdict v)
{
    switch (v) {
    case FT_NUMBER_OK: return "a number";
    case FT_NUMBER_NONE: return "not a number";
    case FT_NUMBER_TRAILING: return "unexpected characters after the number";
    case FT_NUMBER_OVERFLOW: return "too large";
    case FT_NUMBER_UNDERFLOW: return "underflows to 0 in binary64";
    case FT_NUMBER_LOCALE: return "not read as a number (is LC_NUMERIC the C locale?)";
    case FT_NUMBER_NOMEM: return "out of memory";
    case FT_NUMBER_SIGN: return "a sign is not allowed (every value is non-negative)";
    }
    return "not a number";
}
