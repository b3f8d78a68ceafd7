/* cli.h - the frictris program's entry point, callable from tests. */
#ifndef FT_CLI_H
#define FT_CLI_H

/* Runs the program with argv as main() received it; returns the exit
 * status (0 success, 1 runtime failure, 2 bad usage or bad input).  Writes
 * data to stdout or to files and messages to stderr. */
int ft_cli_main(int argc, char **argv);

#endif /* FT_CLI_H */
