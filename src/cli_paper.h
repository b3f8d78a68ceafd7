/* cli_paper.h - the paper command of the frictris program. */
#ifndef FT_CLI_PAPER_H
#define FT_CLI_PAPER_H

/* frictris paper [--quick | --full] [--out DIR] [-j N]: the paper's nine
 * figures and numbers (spec/ANALYSIS.md).  argv[1] is "paper".  Returns the
 * exit status. */
int ft_cli_paper(int argc, char **argv);

#endif
