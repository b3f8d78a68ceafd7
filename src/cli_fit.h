/* cli_fit.h - the fit command of the frictris program. */
#ifndef FT_CLI_FIT_H
#define FT_CLI_FIT_H

/* frictris fit TRACE... | fit --sweep DIR [--out DIR] (spec/ANALYSIS.md).
 * argv[1] is "fit".  Returns the exit status. */
int ft_cli_fit(int argc, char **argv);

#endif
