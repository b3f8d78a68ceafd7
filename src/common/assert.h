/* assert.h - FT_ASSERT, the libraries' debug-build invariant checks (not
 * installed).
 *
 * FT_ASSERT(cond) checks an invariant that no input can break (the grain
 * list and the site map agree, R3 holds after a move): compiled in Debug
 * builds (NDEBUG undefined: the sanitizer and coverage builds), where a
 * broken invariant stops the process at once with the place it broke; in
 * release builds it is nothing.  Never for user input: that is refused with
 * an ft_error and a diagnostic. */
#ifndef FT_COMMON_ASSERT_H
#define FT_COMMON_ASSERT_H

#include "frictris/export.h"

#ifdef NDEBUG
#define FT_ASSERT(cond) ((void)0)
#else
/* Prints "FILE:LINE: frictris invariant broken: EXPR" on stderr and aborts:
 * the one place of the libraries that may (src/common/assert.c), so that
 * the layer test (tests/layers.sh) can hold every other object to "never
 * prints, never aborts". */
FT_EXPORT void ft_assert_fail(const char *file, int line, const char *expr);
#define FT_ASSERT(cond) ((cond) ? (void)0 : ft_assert_fail(__FILE__, __LINE__, #cond))
#endif

#endif /* FT_COMMON_ASSERT_H */
