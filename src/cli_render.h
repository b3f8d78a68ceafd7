/* cli_render.h - the frictris program's render command (not part of the
 * library). */
#ifndef FT_CLI_RENDER_H
#define FT_CLI_RENDER_H

/* `frictris render MAP --png FILE [--view grains|frozen|loads]
 * [--set w_c=W] [--set q=Q] [--cell PX]`, with argv as main() received it
 * (argv[1] is "render").  Draws the map as it stands (render.h) and writes
 * the PNG through a temporary file beside FILE, renamed into place only
 * when complete ("-" writes to stdout).  Defaults: --view grains, w_c = 12,
 * q = 0.5, --cell 8.  Returns the exit status: 0 success, 1 runtime
 * failure (a write error, no memory), 2 bad usage or bad input (with one
 * "frictris: ..." line on stderr, as spec/FORMATS.md section 6). */
int ft_cli_render(int argc, char **argv);

#endif /* FT_CLI_RENDER_H */
