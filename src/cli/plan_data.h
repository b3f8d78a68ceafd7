/* plan_data.h - the accuracy measurements `frictris plan` rests on, embedded
 * at build time from spec/reports/bench/accuracy-DATE.csv (embed_accuracy.cmake;
 * the columns are tests/accuracy.sh's). */
#ifndef FT_CLI_PLAN_DATA_H
#define FT_CLI_PLAN_DATA_H

#include <stddef.h>

typedef struct plan_data_row {
    double width;                 /* L = H */
    const char *quantity, *point; /* rho_inf or wc_star; near, below, inf or star */
    double taps, seeds;           /* T and S of each group */
    double groups;                /* n: the groups whose fit gave a value */
    double sd;                    /* their scatter (0: none, n < 2) */
    double core_seconds;          /* one run of run_taps taps at width */
    double run_taps;
    double bias;  /* the estimate at taps minus the same groups' at the longest T */
    double pairs; /* the groups the bias rests on (0: not measured) */
} plan_data_row;

extern const char plan_data_file[]; /* the CSV, as the repository names it */
extern const plan_data_row plan_data_rows[];
extern const size_t plan_data_count;

#endif /* FT_CLI_PLAN_DATA_H */
