/* cli_sweep.h - the sweep and merge commands of the frictris program. */
#ifndef FT_CLI_SWEEP_H
#define FT_CLI_SWEEP_H

/* frictris sweep FILE [-j N] [--shard I/N] [--out DIR] [--status]: runs the
 * sweep's unfinished runs (of the shard), or reports them.  argv[1] is
 * "sweep".  Returns the exit status: 0 when every run of the shard is
 * finished, 1 when some failed or the sweep was stopped, 2 bad usage. */
int ft_cli_sweep(int argc, char **argv);

/* frictris merge FILE OUT DIR...: checks that the folders hold every run of
 * the sweep exactly once and copies them into OUT with an index. */
int ft_cli_merge(int argc, char **argv);

#endif
