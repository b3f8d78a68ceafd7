/* fuzz_data_producer.h - turns a fuzzer's bytes into parameters (after
 * zstd's fuzz_data_producer).  Every consumer takes what it needs from the
 * front and returns its minimum once the bytes run out, so every input,
 * however short, maps to a valid set of parameters. */
#ifndef FUZZ_DATA_PRODUCER_H
#define FUZZ_DATA_PRODUCER_H

#include "frictris/io.h"

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

typedef struct fdp {
    const uint8_t *data;
    size_t size;
} fdp;

/* Uniform-ish in [min, max] from up to 4 bytes. */
uint32_t fdp_u32(fdp *p, uint32_t min, uint32_t max);
/* [0, 1) from 7 bytes (53 bits). */
double fdp_unit(fdp *p);
bool fdp_bool(fdp *p);
/* One of n values. */
double fdp_pick(fdp *p, const double *values, size_t n);
size_t fdp_remaining(const fdp *p);

/* A configuration of an L x H box that satisfies R3 (relaxed or not): one
 * byte per site in site order picks empty, A or B; a grain that R4 would
 * refuse is left out. */
ft_config *fdp_config(fdp *p, int32_t L, int32_t H);

/* A writer of io, as fuzz_written takes it. */
typedef ft_error (*fuzz_writer)(const void *obj, FILE *out);
/* What write writes of obj, in memory (malloc'ed; *len its length): the
 * round trips of the text formats' targets. */
char *fuzz_written(fuzz_writer write, const void *obj, size_t *len);

/* Aborts with a message when a property fails, so that libFuzzer keeps the
 * input (and the replay driver fails its ctest test). */
#define FUZZ_ASSERT(cond, ...)                                                                     \
    do {                                                                                           \
        if (!(cond)) {                                                                             \
            fprintf(stderr, "%s:%d: property failed: %s: ", __FILE__, __LINE__, #cond);            \
            fprintf(stderr, __VA_ARGS__);                                                          \
            fputc('\n', stderr);                                                                   \
            abort();                                                                               \
        }                                                                                          \
    } while (0)

#endif
