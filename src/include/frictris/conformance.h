/* conformance.h - the test vectors of spec/vectors/ and the checker that
 * compares another implementation's outputs with them
 * (libfrictris_conformance).  No other library depends on this one.  The
 * conventions are common.h's. */
#ifndef FRICTRIS_CONFORMANCE_H
#define FRICTRIS_CONFORMANCE_H

#include "frictris/io.h"

#include <stdio.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Writes every test vector of spec/vectors/ (spec/vectors/README.md) into
 * dir, creating it and its subfolders; SHA256SUMS and README.md are not
 * written here.  FT_ERR_IO with diag naming a file that cannot be written,
 * FT_ERR_NOMEM. */
FT_EXPORT ft_error ft_vectors_generate(const char *dir, ft_diag *diag);

/* A file to compare, in memory: its name (for the verdict and messages),
 * its bytes. */
typedef struct ft_verify_file {
    const char *name;
    const char *text;
    size_t len;
} ft_verify_file;

/* The outcome of comparing an output with a vector's. */
typedef struct ft_verdict {
    int pass;        /* 1: identical */
    char file[512];  /* the compared (actual) file */
    size_t line;     /* its line of the first divergence, 0 if none */
    char where[160]; /* "t = 6, column mu", "site (x = 4, y = 2)", ... */
    char expected[640], actual[640];
    char rule[320]; /* the rules that govern the step that diverged */
    char note[64];  /* "format only" when every value agrees */
} ft_verdict;

/* Each compares the actual file with the expected one (a vector's) in the
 * format named and fills v: the first divergence of the model's values
 * (doubles bit for bit), or, where every value agrees, the first difference
 * of spelling (a "format only" failure).  FT_OK whether or not they agree;
 * FT_ERR_NOMEM; ft_verify_map also refuses an expected map that does not
 * read (its error, with diag).  rule (maps only) names what produced the
 * configuration. */
FT_EXPORT ft_error ft_verify_trace(const ft_verify_file *expected, const ft_verify_file *actual,
                                   ft_verdict *v);
FT_EXPORT ft_error ft_verify_map(const ft_verify_file *expected, const ft_verify_file *actual,
                                 const char *rule, ft_verdict *v, ft_diag *diag);
FT_EXPORT ft_error ft_verify_loads(const ft_verify_file *expected, const ft_verify_file *actual,
                                   ft_verdict *v);
FT_EXPORT ft_error ft_verify_draws(const ft_verify_file *expected, const ft_verify_file *actual,
                                   ft_verdict *v);

/* "PASS what FILE", or "FAIL what FILE:LINE: ..." with the expected value,
 * the actual one and the governing rule on three more lines. */
FT_EXPORT void ft_verdict_print(const ft_verdict *v, const char *what, FILE *out);

#ifdef __cplusplus
}
#endif

#endif /* FRICTRIS_CONFORMANCE_H */
