/* assert.c - the failure of a debug-build invariant check (assert.h). */
#include "common/assert.h"

#include <stdio.h>
#include <stdlib.h>

#ifndef NDEBUG
void ft_assert_fail(const char *file, int line, const char *expr)
{
    fprintf(stderr, "%s:%d: frictris invariant broken: %s\n", file, line, expr);
    abort();
}
#else
/* ISO C forbids an empty translation unit. */
typedef int ft_assert_unused;
#endif
