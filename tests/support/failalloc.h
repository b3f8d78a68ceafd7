/* failalloc.h - allocation failures injected through link-time wrappers,
 * for the tests of the error paths (test_errors.c, test_render.c,
 * test_fit_nomem.c).
 *
 * A test binary that links failalloc.c must be linked with
 * -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free: every malloc,
 * calloc and realloc of
 * the code under test then passes through failalloc.c, which can make the
 * k-th one fail and counts the blocks allocated and not freed.  Only the
 * operation under test is counted: Check itself allocates and frees across
 * assertions, so no assertion may run between ts_fail_arm and
 * ts_fail_disarm. */
#ifndef FRICTRIS_TESTS_FAILALLOC_H
#define FRICTRIS_TESTS_FAILALLOC_H

#include <stddef.h>

/* The allocator itself, for a test's own buffers (never failed, never
 * counted). */
void *__real_malloc(size_t n);
void __real_free(void *p);

/* Starts counting live blocks; the k-th allocation from now fails (k = 0:
 * the next one), and only that one; k < 0: none fails. */
void ts_fail_arm(long k);

/* Stops counting and failing; returns 1 when the armed failure happened. */
int ts_fail_disarm(void);

/* Blocks allocated and not freed while counting, since the program began. */
long ts_fail_live(void);

/* For a test's wrapper of another allocator: 1 when this allocation is the
 * one to fail. */
int ts_fail_now(void);

/* For a test's wrapper of a constructor in a library it links statically:
 * ts_fail_mark() forgets, ts_fail_first_since_mark() returns the first
 * block allocated (and not reallocated) since the mark, or NULL. */
void ts_fail_mark(void);
/* 1 once the armed failure has happened (before ts_fail_disarm). */
int ts_fail_fired(void);
void *ts_fail_first_since_mark(void);

#endif
