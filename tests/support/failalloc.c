/* failalloc.c - the wrappers of failalloc.h. */
#include "failalloc.h"

void *__real_calloc(size_t k, size_t n);
void *__real_realloc(void *p, size_t n);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t k, size_t n);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);

static long countdown = -1; /* allocations left before one fails; -1: never */
static long live = 0;       /* blocks allocated and not freed while counting */
static int counting = 0;
static int armed = 0;      /* a failure was asked for */
static void *first = NULL; /* the first block since ts_fail_mark */
static int marked = 0;

void ts_fail_mark(void)
{
    first = NULL;
    marked = 1;
}

void *ts_fail_first_since_mark(void)
{
    marked = 0;
    return first;
}

/* Counts a new block p (may be NULL: a failed allocation). */
static void *born(void *p)
{
    live += counting && p != NULL;
    if (marked && first == NULL)
        first = p;
    return p;
}

int ts_fail_now(void)
{
    if (countdown < 0)
        return 0;
    if (countdown == 0) {
        countdown = -1; /* one failure per run: later cleanup may allocate */
        return 1;
    }
    countdown--;
    return 0;
}

void ts_fail_arm(long k)
{
    countdown = k < 0 ? -1 : k;
    armed = k >= 0;
    counting = 1;
}

int ts_fail_fired(void) { return armed && countdown == -1; }

int ts_fail_disarm(void)
{
    counting = 0;
    /* armed with k >= 0, the countdown ends at -1 exactly when it fired */
    int injected = armed && countdown == -1;
    countdown = -1;
    armed = 0;
    return injected;
}

long ts_fail_live(void) { return live; }

void *__wrap_malloc(size_t n)
{
    if (ts_fail_now())
        return NULL;
    return born(__real_malloc(n));
}

void *__wrap_calloc(size_t k, size_t n)
{
    if (ts_fail_now())
        return NULL;
    return born(__real_calloc(k, n));
}

void *__wrap_realloc(void *p, size_t n)
{
    if (ts_fail_now())
        return NULL;
    void *q = __real_realloc(p, n);
    if (p == NULL)
        return born(q); /* a new block only when p is NULL */
    return q;
}

void __wrap_free(void *p)
{
    live -= counting && p != NULL;
    __real_free(p);
}
