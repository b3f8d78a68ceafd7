/* format.c - the one formatter of every library writer and message
 * (common.h, "Locale-free formatting"; spec/FORMATS.md section 0,
 * "Numbers"): printf's conversions into a buffer or a caller's sink, with
 * every real ("%.17g", "%g", "%e", "%f", "%a") written here from the exact
 * binary value, digit by digit, so that no writer follows LC_NUMERIC and
 * the bytes are those of printf in the C locale (ties of decimal rounding
 * to even, as glibc in the default rounding mode).  No global state, no
 * allocation, no locale: thread-safe. */
#include "frictris/common.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/types.h>

/* ------------------------------------------------- exact decimal digits */

/* A big natural number in 32-bit limbs, least significant first: m * 5^1074
 * (53 + 2494 bits, the scale of the smallest subnormal) and m * 2^971
 * (DBL_MAX) both fit. */
#define LIMBS 82
typedef struct big {
    uint32_t w[LIMBS];
    size_t n;
} big;

/* The decimal digits of a double: m * 5^1074 has 767 of them.  The real
 * conversions' precision is at most FT_FORMAT_PRECISION_MAX. */
#define DIGITS_MAX 800

static void big_mul(big *b, uint32_t m)
{
    uint64_t carry = 0;
    for (size_t i = 0; i < b->n; i++) {
        uint64_t p = (uint64_t)b->w[i] * m + carry;
        b->w[i] = (uint32_t)p;
        carry = p >> 32;
    }
    if (carry != 0)
        b->w[b->n++] = (uint32_t)carry;
}

/* b /= d; returns the remainder. */
static uint32_t big_div(big *b, uint32_t d)
{
    uint64_t rem = 0;
    for (size_t i = b->n; i-- > 0;) {
        uint64_t cur = rem << 32 | b->w[i];
        b->w[i] = (uint32_t)(cur / d);
        rem = cur % d;
    }
    while (b->n > 0 && b->w[b->n - 1] == 0)
        b->n--;
    return (uint32_t)rem;
}

/* The exact decimal digits of the finite a > 0 into dig ('0'-'9', the first
 * not 0), their count returned; a = 0.dig * 10^*point. */
static size_t exact_digits(double a, char *dig, int *point)
{
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    int e = (int)(bits >> 52 & 0x7ff);
    uint64_t m = bits & ((UINT64_C(1) << 52) - 1);
    if (e == 0)
        e = 1; /* subnormal */
    else
        m |= UINT64_C(1) << 52;
    e -= 1075; /* a = m * 2^e */
    while (e < 0 && (m & 1) == 0) {
        m >>= 1;
        e++;
    }
    big b = {{(uint32_t)m, (uint32_t)(m >> 32)}, m >> 32 ? 2 : 1};
    for (int k = e; k > 0; k -= 31) /* a = b */
        big_mul(&b, UINT32_C(1) << (k < 31 ? k : 31));
    static const uint32_t pow5[14] = {1,       5,        25,        125,       625,
                                      3125,    15625,    78125,     390625,    1953125,
                                      9765625, 48828125, 244140625, 1220703125};
    for (int k = -e; k > 0; k -= 13) /* a = b * 10^e */
        big_mul(&b, pow5[k < 13 ? k : 13]);
    uint32_t chunk[DIGITS_MAX / 9 + 2]; /* 9 digits each, least significant first */
    size_t nc = 0;
    while (b.n > 0)
        chunk[nc++] = big_div(&b, 1000000000u);
    size_t n = 0;
    for (size_t c = nc; c-- > 0;) {
        char nine[9];
        for (int i = 8; i >= 0; i--, chunk[c] /= 10)
            nine[i] = (char)('0' + chunk[c] % 10);
        size_t skip = 0;
        while (n == 0 && skip < 8 && nine[skip] == '0') /* the leading chunk's zeros */
            skip++;
        memcpy(dig + n, nine + skip, 9 - skip);
        n += 9 - skip;
    }
    *point = (int)n + (e < 0 ? e : 0);
    return n;
}

/* dig[0 .. n) rounded to sig >= 1 digits, ties to even, padded with zeros;
 * *point moves up when 9...9 rounds to 10...0. */
static void round_digits(char *dig, size_t n, size_t sig, int *point)
{
    if (n <= sig) {
        memset(dig + n, '0', sig - n);
        return;
    }
    bool up = dig[sig] > '5';
    if (dig[sig] == '5') {
        bool rest = false;
        for (size_t i = sig + 1; i < n && !rest; i++)
            rest = dig[i] != '0';
        up = rest || (dig[sig - 1] - '0') % 2 == 1;
    }
    if (!up)
        return;
    size_t i = sig;
    while (i > 0 && dig[i - 1] == '9')
        dig[--i] = '0';
    if (i > 0) {
        dig[i - 1]++;
    } else {
        dig[0] = '1';
        ++*point;
    }
}

/* ---------------------------------------------------------- conversions */

/* One conversion specification. */
typedef struct spec {
    bool minus, plus, space, zero, hash;
    int width;     /* 0: none */
    int precision; /* -1: none */
    char length[3];
    char conv;
} spec;

/* The text of one conversion, in a piece that is padded to the width. */
#define PIECE_MAX (DIGITS_MAX + FT_FORMAT_PRECISION_MAX + 40) /* %f of DBL_MAX: 309 digits */
typedef struct piece {
    char text[PIECE_MAX];
    size_t len;
    size_t prefix; /* the sign (and 0x) before which no zero is padded */
} piece;

static void put_char(piece *p, char c)
{
    if (p->len < PIECE_MAX)
        p->text[p->len++] = c;
}

static void put_text(piece *p, const char *s, size_t n)
{
    for (size_t i = 0; i < n; i++)
        put_char(p, s[i]);
}

/* "e+XX", at least min digits. */
static void put_exponent(piece *p, char e, int x, int min)
{
    char d[8];
    int n = 0;
    put_char(p, e);
    put_char(p, x < 0 ? '-' : '+');
    for (unsigned u = (unsigned)(x < 0 ? -x : x); u > 0 || n < min; u /= 10)
        d[n++] = (char)('0' + u % 10);
    while (n > 0)
        put_char(p, d[--n]);
}

/* The digits of a fraction, trailing zeros dropped when strip; the point
 * only before a digit (or always with '#'). */
static void put_fraction(piece *p, const char *d, size_t n, bool strip, bool hash)
{
    while (strip && n > 0 && d[n - 1] == '0')
        n--;
    if (n > 0 || hash)
        put_char(p, '.');
    put_text(p, d, n);
}

/* %e, %g of |v| (finite) at precision prec, ISO C 7.21.6.1. */
static void put_decimal(piece *p, double a, char conv, int prec, bool hash)
{
    char dig[DIGITS_MAX + FT_FORMAT_PRECISION_MAX + 2];
    bool g = conv == 'g' || conv == 'G';
    if (prec < 0)
        prec = 6;
    if (g && prec == 0)
        prec = 1;
    size_t sig = (size_t)prec + (g ? 0 : 1);
    int point = 1;
    size_t n = 0;
    if (a != 0.0)
        n = exact_digits(a, dig, &point);
    round_digits(dig, n, sig, &point); /* zero: sig zeros, point 1 */
    int x = point - 1;                 /* the exponent of style e */
    char e = conv == 'E' || conv == 'G' ? 'E' : 'e';
    if (!g || x < -4 || x >= prec) {
        put_char(p, dig[0]);
        put_fraction(p, dig + 1, sig - 1, g && !hash, hash);
        put_exponent(p, e, x, 2);
    } else if (point > 0) {
        put_text(p, dig, (size_t)point);
        put_fraction(p, dig + point, sig - (size_t)point, !hash, hash);
    } else {
        put_char(p, '0');
        put_char(p, '.');
        for (int i = point; i < 0; i++)
            put_char(p, '0');
        size_t k = sig;
        while (!hash && k > 1 && dig[k - 1] == '0')
            k--;
        put_text(p, dig, k);
    }
}

/* %f of |v| (finite) at precision prec: the digits rounded at the
 * prec-th place after the point, ties to even. */
static void put_fixed(piece *p, double a, int prec, bool hash)
{
    char dig[DIGITS_MAX + FT_FORMAT_PRECISION_MAX + 2];
    if (prec < 0)
        prec = 6;
    int point = 1;
    size_t n = 0;
    if (a != 0.0)
        n = exact_digits(a, dig, &point);
    long sig = (long)point + prec; /* the digits kept */
    if (sig >= 1) {
        int before = point;
        round_digits(dig, n, (size_t)sig, &point);
        if (point != before) /* 9...9 became 10...0: one more integer digit */
            dig[sig++] = '0';
    } else {
        bool up = false;
        for (size_t i = 1; sig == 0 && i < n && !up; i++)
            up = dig[i] != '0';
        up = sig == 0 && n > 0 && (dig[0] > '5' || (dig[0] == '5' && up));
        dig[0] = up ? '1' : '0'; /* 10^-prec, or 0 */
        point = up ? 1 - prec : 1;
        sig = up ? 1 : 1 + prec;
        memset(dig + 1, '0', (size_t)sig - 1);
    }
    if (point > 0) {
        put_text(p, dig, (size_t)point);
    } else {
        put_char(p, '0');
    }
    if (prec > 0 || hash)
        put_char(p, '.');
    for (int i = point; i < 0 && i - point < prec; i++)
        put_char(p, '0');
    size_t from = point > 0 ? (size_t)point : 0;
    put_text(p, dig + from, (size_t)sig - from);
}

/* %a of |v| (finite): glibc's spelling, exact (0x1.8p+1, 0x0.0000000000001p-1022,
 * 0x0p+0). */
static void put_hex(piece *p, double a, bool upper)
{
    uint64_t bits;
    memcpy(&bits, &a, sizeof bits);
    int e = (int)(bits >> 52 & 0x7ff);
    uint64_t m = bits & ((UINT64_C(1) << 52) - 1);
    const char *hex = upper ? "0123456789ABCDEF" : "0123456789abcdef";
    put_text(p, upper ? "0X" : "0x", 2);
    p->prefix += 2;
    put_char(p, e == 0 ? '0' : '1');
    char d[13];
    size_t n = 0;
    for (int shift = 48; shift >= 0; shift -= 4)
        d[n++] = hex[m >> shift & 0xf];
    put_fraction(p, d, n, true, false);
    put_exponent(p, upper ? 'P' : 'p', e == 0 ? (m == 0 ? 0 : -1022) : e - 1023, 1);
}

static ft_error real_conversion(const spec *s, va_list *ap, piece *p)
{
    if (strcmp(s->length, "") != 0 && strcmp(s->length, "l") != 0)
        return FT_ERR_ARG; /* long double: not written by any format */
    double v = va_arg(*ap, double);
    bool upper = s->conv == 'A' || s->conv == 'E' || s->conv == 'F' || s->conv == 'G';
    if (signbit(v))
        put_char(p, '-');
    else if (s->plus || s->space)
        put_char(p, s->plus ? '+' : ' ');
    p->prefix = p->len;
    if (isinf(v) || isnan(v)) {
        put_text(p, isinf(v) ? (upper ? "INF" : "inf") : (upper ? "NAN" : "nan"), 3);
        p->prefix = p->len; /* no zero padding */
    } else if (s->conv == 'a' || s->conv == 'A') {
        if (s->precision >= 0 || s->hash)
            return FT_ERR_ARG;
        put_hex(p, fabs(v), upper);
    } else if (s->conv == 'f' || s->conv == 'F') {
        put_fixed(p, fabs(v), s->precision, s->hash);
    } else {
        put_decimal(p, fabs(v), s->conv, s->precision, s->hash);
    }
    return FT_OK;
}

/* An integer or pointer conversion: printf's own, which no locale changes
 * without the ' flag (refused by the parser). */
static ft_error int_conversion(const spec *s, va_list *ap, piece *p)
{
    char f[32];
    snprintf(f, sizeof f, "%%%s%s%s%s%s%.0d%s%.0d%s%c", s->minus ? "-" : "", s->plus ? "+" : "",
             s->space ? " " : "", s->zero ? "0" : "", s->hash ? "#" : "", s->width,
             s->precision >= 0 ? "." : "", s->precision > 0 ? s->precision : 0, s->length, s->conv);
    const char *l = s->length;
    bool sig = s->conv == 'd' || s->conv == 'i';
    char *t = p->text;
    int n;
    if (s->conv == 'p')
        n = snprintf(t, PIECE_MAX, f, va_arg(*ap, void *));
    else if (strcmp(l, "l") == 0)
        n = sig ? snprintf(t, PIECE_MAX, f, va_arg(*ap, long))
                : snprintf(t, PIECE_MAX, f, va_arg(*ap, unsigned long));
    else if (strcmp(l, "ll") == 0)
        n = sig ? snprintf(t, PIECE_MAX, f, va_arg(*ap, long long))
                : snprintf(t, PIECE_MAX, f, va_arg(*ap, unsigned long long));
    else if (strcmp(l, "z") == 0)
        n = sig ? snprintf(t, PIECE_MAX, f, va_arg(*ap, ssize_t))
                : snprintf(t, PIECE_MAX, f, va_arg(*ap, size_t));
    else if (strcmp(l, "j") == 0)
        n = sig ? snprintf(t, PIECE_MAX, f, va_arg(*ap, intmax_t))
                : snprintf(t, PIECE_MAX, f, va_arg(*ap, uintmax_t));
    else if (strcmp(l, "t") == 0)
        n = snprintf(t, PIECE_MAX, f, va_arg(*ap, ptrdiff_t));
    else if (strcmp(l, "L") == 0)
        return FT_ERR_ARG;
    else /* "", "h", "hh": promoted to int */
        n = sig ? snprintf(t, PIECE_MAX, f, va_arg(*ap, int))
                : snprintf(t, PIECE_MAX, f, va_arg(*ap, unsigned));
    if (n < 0 || n >= PIECE_MAX)
        return FT_ERR_ARG;
    p->len = (size_t)n;
    return FT_OK;
}

/* Reads the specification after a '%' at *fmt (advanced past it); the
 * width and precision '*' from ap.  FT_ERR_ARG for what printf does not
 * define or what depends on the locale (the ' and I flags). */
static ft_error parse_spec(const char **fmt, va_list *ap, spec *s)
{
    const char *f = *fmt;
    memset(s, 0, sizeof *s);
    s->precision = -1;
    for (;; f++) {
        if (*f == '-')
            s->minus = true;
        else if (*f == '+')
            s->plus = true;
        else if (*f == ' ')
            s->space = true;
        else if (*f == '0')
            s->zero = true;
        else if (*f == '#')
            s->hash = true;
        else
            break;
    }
    long w = 0, prec = -1;
    if (*f == '*') {
        w = va_arg(*ap, int);
        f++;
        s->minus |= w < 0;
        w = w < 0 ? -w : w;
    } else {
        for (; *f >= '0' && *f <= '9' && w <= FT_FORMAT_PRECISION_MAX; f++)
            w = w * 10 + (*f - '0');
    }
    if (*f == '.') {
        f++;
        prec = 0;
        if (*f == '*') {
            prec = va_arg(*ap, int);
            f++;
            prec = prec < 0 ? -1 : prec;
        } else {
            for (; *f >= '0' && *f <= '9' && prec <= INT_MAX / 10; f++)
                prec = prec * 10 + (*f - '0');
        }
    }
    size_t nl = 0;
    if (*f != '\0' && strchr("hlzjtL", *f) != NULL) {
        s->length[nl++] = *f++;
        if ((*f == 'h' || *f == 'l') && *f == f[-1]) /* hh, ll */
            s->length[nl++] = *f++;
    }
    s->conv = *f;
    *fmt = *f != '\0' ? f + 1 : f;
    if (w > FT_FORMAT_PRECISION_MAX || *f == '\0' || strchr("diouxXpcsaAeEfFgG%", *f) == NULL)
        return FT_ERR_ARG;
    if (strchr("sc%", *f) == NULL && prec > FT_FORMAT_PRECISION_MAX)
        return FT_ERR_ARG;
    s->width = (int)w;
    s->precision = prec > INT_MAX ? INT_MAX : (int)prec;
    return FT_OK;
}

/* ------------------------------------------------------------ the sinks */

typedef struct out {
    ft_format_put put;
    void *ctx;
    size_t total;
    bool failed;
} out;

static void emit(out *o, const char *s, size_t n)
{
    if (n == 0 || o->failed)
        return;
    o->total += n;
    if (o->put(o->ctx, s, n) != 0)
        o->failed = true;
}

static void emit_repeat(out *o, char c, size_t n)
{
    char block[64];
    memset(block, c, sizeof block);
    for (; n > 0 && !o->failed; n -= n < sizeof block ? n : sizeof block)
        emit(o, block, n < sizeof block ? n : sizeof block);
}

/* s[0 .. n) padded to the width: spaces before (after with '-'), or with
 * '0' zeros after the prefix (a number's sign and 0x). */
static void emit_padded(out *o, const spec *sp, const char *s, size_t n, size_t prefix, bool zeros)
{
    size_t pad = (size_t)sp->width > n ? (size_t)sp->width - n : 0;
    if (sp->minus) {
        emit(o, s, n);
        emit_repeat(o, ' ', pad);
    } else if (zeros) {
        emit(o, s, prefix);
        emit_repeat(o, '0', pad);
        emit(o, s + prefix, n - prefix);
    } else {
        emit_repeat(o, ' ', pad);
        emit(o, s, n);
    }
}

static ft_error conversion(out *o, const spec *s, va_list *ap)
{
    if (s->conv == '%') {
        emit(o, "%", 1);
        return FT_OK;
    }
    if (s->conv == 's' || s->conv == 'c') {
        if (s->length[0] != '\0')
            return FT_ERR_ARG; /* wide characters: LC_CTYPE's */
        char c = s->conv == 'c' ? (char)va_arg(*ap, int) : '\0';
        const char *str = s->conv == 'c' ? &c : va_arg(*ap, const char *);
        if (str == NULL)
            str = "(null)";
        size_t n = s->conv == 'c'     ? 1
                   : s->precision < 0 ? strlen(str)
                                      : strnlen(str, (size_t)s->precision);
        emit_padded(o, s, str, n, 0, false);
        return FT_OK;
    }
    piece p = {{0}, 0, 0};
    bool real = strchr("aAeEfFgG", s->conv) != NULL;
    ft_error err = real ? real_conversion(s, ap, &p) : int_conversion(s, ap, &p);
    if (err != FT_OK)
        return err;
    bool finite = p.prefix < p.len && p.text[p.prefix] >= '0' && p.text[p.prefix] <= '9';
    emit_padded(o, s, p.text, p.len, p.prefix, real && s->zero && !s->minus && finite);
    return FT_OK;
}

int ft_format_to(ft_format_put put, void *ctx, const char *fmt, va_list ap)
{
    if (put == NULL || fmt == NULL) {
        errno = EINVAL;
        return -1;
    }
    out o = {put, ctx, 0, false};
    va_list args;
    va_copy(args, ap);
    ft_error err = FT_OK;
    while (*fmt != '\0' && err == FT_OK && !o.failed) {
        const char *pc = strchr(fmt, '%');
        size_t n = pc != NULL ? (size_t)(pc - fmt) : strlen(fmt);
        emit(&o, fmt, n);
        fmt += n;
        if (*fmt != '%')
            break;
        fmt++;
        spec s;
        err = parse_spec(&fmt, &args, &s);
        if (err == FT_OK)
            err = conversion(&o, &s, &args);
    }
    va_end(args);
    if (err != FT_OK) {
        errno = EINVAL;
        return -1;
    }
    if (o.failed)
        return -1; /* errno: the sink's */
    if (o.total > INT_MAX) {
        errno = EOVERFLOW;
        return -1;
    }
    return (int)o.total;
}

/* The buffer of ft_vsnprintf: what fits, NUL-terminated. */
typedef struct buffer_sink {
    char *buf;
    size_t size, used;
} buffer_sink;

static int put_buffer(void *ctx, const char *text, size_t len)
{
    buffer_sink *b = ctx;
    size_t room = b->size > b->used + 1 ? b->size - b->used - 1 : 0;
    size_t n = len < room ? len : room;
    if (n > 0) /* buf may be NULL when size is 0 */
        memcpy(b->buf + b->used, text, n);
    b->used += n;
    return 0;
}

int ft_vsnprintf(char *buf, size_t size, const char *fmt, va_list ap)
{
    if ((buf == NULL && size > 0) || fmt == NULL) {
        if (buf != NULL && size > 0)
            buf[0] = '\0';
        errno = EINVAL;
        return -1;
    }
    buffer_sink b = {buf, size, 0};
    int n = ft_format_to(put_buffer, &b, fmt, ap);
    if (size > 0)
        buf[b.used] = '\0';
    return n;
}

int ft_snprintf(char *buf, size_t size, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int n = ft_vsnprintf(buf, size, fmt, ap);
    va_end(ap);
    return n;
}
