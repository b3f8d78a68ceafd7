/* cmd.h - the frictris program's commands, each a thin function over the
 * libraries: argv as main() received it (argv[1] is the command), the exit
 * status returned (0 success, 1 runtime failure, 2 bad usage or bad
 * input); data to stdout or to files, messages to stderr. */
#ifndef FT_CLI_CMD_H
#define FT_CLI_CMD_H

int cmd_run(int argc, char **argv);     /* cmd_run.c */
int cmd_scene(int argc, char **argv);   /* cmd_map.c */
int cmd_check(int argc, char **argv);   /* cmd_map.c */
int cmd_loads(int argc, char **argv);   /* cmd_map.c */
int cmd_render(int argc, char **argv);  /* cmd_render.c */
int cmd_verify(int argc, char **argv);  /* cmd_verify.c */
int cmd_vectors(int argc, char **argv); /* cmd_verify.c */
int cmd_conform(int argc, char **argv); /* cmd_conform.c */
int cmd_sweep(int argc, char **argv);   /* cmd_sweep.c */
int cmd_merge(int argc, char **argv);   /* cmd_merge.c */
int cmd_fit(int argc, char **argv);     /* cmd_fit.c */
int cmd_paper(int argc, char **argv);   /* cmd_paper.c */
int cmd_plan(int argc, char **argv);    /* cmd_plan.c */

#endif /* FT_CLI_CMD_H */
