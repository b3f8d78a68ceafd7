/* number.c - the one number grammar of every format and every option
 * (spec/FORMATS.md section 0, "Numbers"): scene and sweep values, map
 * headers, traces, loads dumps, indexes and the program's numeric options
 * all read their numbers here, so that "4.0", "0x4", " 4", "+4", "nan",
 * "inf" and "1e999" mean the same thing (a refusal) wherever they appear;
 * and the C-locale strtod of every library reader (ft_number_strtod).  No
 * reader depends on the locale. */
#include "frictris/common.h"

#include "common/assert.h"

#include <errno.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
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

/* The significant digits kept of a mantissa: a double and every midpoint
 * between two (the boundaries of rounding) have at most 768 significant
 * decimal digits (15 hexadecimal ones), so that the digits after the
 * first SIG_MAX change the rounding only by being non-zero: they are
 * replaced by one digit 1 when one of them is not 0. */
#define SIG_MAX 800

/* Saturating a + b in [-lim, lim]. */
static int64_t clamp_add(int64_t a, int64_t b, int64_t lim)
{
    int64_t s = a + b; /* |a|, |b| <= 2^40: no overflow */
    return s > lim ? lim : s < -lim ? -lim : s;
}

/* The binary64 of s[0 .. n), a prefix that ft_number_real_prefix reads
 * (n > 0), rounded as strtod in the C locale rounds it.  strtod reads a
 * copy without a radix point: the mantissa's significant digits as an
 * integer and the exponent moved to match ("12.5e-1" as "125e-2",
 * "0x1.8p+1" as "0x18p-3"), so that the locale's decimal point never
 * matters and the value, hence its rounding, is the same. */
static double read_prefix(const char *s, size_t n)
{
    bool hex = n >= 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
    int unit = hex ? 4 : 1; /* a digit's weight: 2^4 or 10^1 */
    char buf[SIG_MAX + 48];
    size_t k = 0, i = hex ? 2 : 0, sig = 0;
    int64_t shift = 0;
    bool frac = false, sticky = false;
    if (hex) {
        buf[k++] = '0';
        buf[k++] = 'x';
    }
    for (; i < n && (hex ? s[i] != 'p' && s[i] != 'P' : s[i] != 'e' && s[i] != 'E'); i++) {
        if (s[i] == '.') {
            frac = true;
        } else if (sig == 0 && s[i] == '0') {
            shift -= frac ? unit : 0; /* a leading zero */
        } else if (sig < SIG_MAX) {
            buf[k++] = s[i];
            sig++;
            shift -= frac ? unit : 0;
        } else {
            sticky |= s[i] != '0';
            shift += frac ? 0 : unit; /* an integer digit dropped */
        }
        if (shift < -(INT64_C(1) << 40) || shift > (INT64_C(1) << 40))
            shift = shift < 0 ? -(INT64_C(1) << 40) : INT64_C(1) << 40;
    }
    if (sig == 0)
        buf[k++] = '0';
    if (sticky) {
        buf[k++] = '1';
        shift -= unit;
    }
    int64_t e = 0;
    if (i < n) { /* the exponent: digits, saturated */
        bool neg = s[++i] == '-';
        i += s[i] == '-' || s[i] == '+';
        for (; i < n; i++)
            e = e < (INT64_C(1) << 40) ? e * 10 + (s[i] - '0') : e;
        e = neg ? -e : e;
    }
    /* M * base^E with M < base^sig overflows for E above 1100 bits (400
     * digits) and is below half the smallest subnormal for E below
     * -(sig + 1100 bits): clamped there, the result is the same */
    int64_t lim = hex ? 1100 + 4 * SIG_MAX : 400 + SIG_MAX;
    e = clamp_add(e, shift, lim);
    k += (size_t)snprintf(buf + k, sizeof buf - k, "%c%lld", hex ? 'p' : 'e', (long long)e);
    char *end = NULL;
    double d = strtod(buf, &end);
    FT_ASSERT(end == buf + k);
    return d;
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
    double d = read_prefix(s, n);
    if (isinf(d))
        return FT_NUMBER_OVERFLOW;
    if (d == 0.0 && nonzero)
        return FT_NUMBER_UNDERFLOW;
    *out = d;
    return FT_NUMBER_OK;
}

/* Whether s starts with the lower-case word w in any case (ASCII: no
 * locale's case mapping). */
static bool starts_with_word(const char *s, const char *w)
{
    for (; *w; s++, w++)
        if (*s != *w && *s != *w - 'a' + 'A')
            return false;
    return true;
}

double ft_number_strtod(const char *s, char **end)
{
    if (s == NULL) {
        if (end != NULL)
            *end = NULL;
        errno = EINVAL;
        return 0;
    }
    const char *p = s;
    while (*p == ' ' || (*p >= '\t' && *p <= '\r'))
        p++;
    bool neg = *p == '-';
    p += *p == '-' || *p == '+';
    double d = 0;
    size_t n = 0;
    if (starts_with_word(p, "inf")) {
        n = starts_with_word(p, "infinity") ? 8 : 3;
        d = INFINITY;
    } else if (starts_with_word(p, "nan")) {
        char *e = NULL;
        d = strtod(p, &e); /* "nan(CHARS)": no radix point, no letter i */
        n = (size_t)(e - p);
    } else {
        n = ft_number_real_prefix(p, strlen(p), NULL);
        if (n == 0 && p[0] == '0')
            n = 1; /* "0x" without a digit: strtod reads the 0 */
        if (n > 0)
            d = read_prefix(p, n);
    }
    if (end != NULL)
        *end = (char *)(n > 0 ? p + n : s);
    return n == 0 ? 0.0 : neg ? -d : d;
}

const char *ft_number_verdict_text(ft_number_verdict v)
{
    switch (v) {
    case FT_NUMBER_OK: return "a number";
    case FT_NUMBER_NONE: return "not a number";
    case FT_NUMBER_TRAILING: return "unexpected characters after the number";
    case FT_NUMBER_OVERFLOW: return "too large";
    case FT_NUMBER_UNDERFLOW: return "underflows to 0 in binary64";
    case FT_NUMBER_LOCALE: return "not a number";
    case FT_NUMBER_NOMEM: return "out of memory";
    case FT_NUMBER_SIGN: return "a sign is not allowed (every value is non-negative)";
    }
    return "not a number";
}
