/* cli.c - the frictris program: its commands (one table), their help, and
 * the version.
 *
 * Data goes to stdout or to files; messages go to stderr.  Output files are
 * written through a temporary file in the same directory and renamed into
 * place only when complete, so that a failed run never leaves a truncated
 * file where a good one stood.  Exit status: 0 success, 1 runtime failure
 * (an output device that fails, no memory), 2 bad usage or bad input. */
#include "cli.h"

#include "cmd.h"
#include "util.h"

#include <string.h>

/* A command: its usage (the synopsis, continued on lines indented by six
 * spaces) and what it does (lines indented by eight). */
typedef struct command {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *usage, *text;
} command;

static int cmd_help(int argc, char **argv);
static int cmd_version(int argc, char **argv);
static const command *command_of(const char *name);

static const command commands[] = {
    {"run", cmd_run,
     "run [SCENE] [--set KEY=VALUE]... [--trace FILE] [--final-map FILE]\n"
     "      [--final-loads FILE] [--draws FILE] [--progress]\n"
     "      [--checkpoint FILE [--checkpoint-every TAPS] [--checkpoint-seconds S]]\n"
     "      [--resume FILE]\n",
     "        Run a scene (default: the embedded default scene) and write its\n"
     "        trace (CSV, stdout by default) and, if asked, the final map and\n"
     "        the final configuration's loads, and a log of every draw.\n"
     "        --progress: progress lines on stderr for logs (every 10 s).\n"
     "        --checkpoint: the trace written in place and the run's state\n"
     "        saved in FILE after tap 0, every TAPS taps or S seconds, on\n"
     "        SIGUSR1, and on SIGTERM/INT/HUP/XCPU (then exit 3); --resume\n"
     "        FILE continues it, byte for byte (spec/FORMATS.md section 11).\n"},
    {"scene", cmd_scene, "scene [SCENE] [--set KEY=VALUE]...\n",
     "        Print the scene as it will run, every key spelled out.\n"},
    {"check", cmd_check,
     "check MAP [--set w_c=W] [--set q=Q] [--set engine=E] [--set precision=P]\n",
     "        Check a map file and print its statistics.\n"},
    {"loads", cmd_loads,
     "loads MAP [--set w_c=W] [--set q=Q] [--set engine=E] [--set precision=P]\n",
     "        Print the R10 loads of a map as it stands, exactly (\"%a\").\n"},
    {"render", cmd_render,
     "render MAP --png FILE [--view grains|frozen|loads] [--set w_c=W] [--set q=Q]\n"
     "      [--cell PX]\n",
     "        Draw a map as a PNG picture: grains grey by orientation, the\n"
     "        frozen grains (load >= w_c), or grains coloured by load.\n"},
    {"verify", cmd_verify,
     "verify VECTOR [--trace F] [--map F] [--loads F] [--draws F] [--vectors DIR]\n",
     "        Compare another implementation's outputs with a test vector of\n"
     "        spec/vectors/ (e.g. trajectories/tap-wc12): PASS, or the first\n"
     "        divergence and the rule that governs it (exit 1).  The vectors\n"
     "        are found in --vectors DIR, $FRICTRIS_VECTORS, or beside the\n"
     "        program (share/frictris/vectors).\n"},
    {"conform", cmd_conform,
     "conform --run 'CMD {scene} {trace} {map} [{draws}]' [--loads 'CMD {map} {w_c} {q}\n"
     "      {loads}'] [--random N] [--seed S] [--timeout SECONDS] [--junit FILE]\n"
     "      [--keep DIR] [--vectors DIR] [--no-vectors]\n",
     "        Run another implementation through every trajectory (and loads\n"
     "        case) of the vectors and N random scenes; compare with frictris,\n"
     "        shrink the first divergence to a small scene and name its first\n"
     "        differing draw and rules.  Exit 0 if all conform, 1 if not.\n"},
    {"sweep", cmd_sweep,
     "sweep SWEEP [-j N] [--shard I/N] [--out DIR] [--status] [--wait]\n"
     "      | sweep SWEEP [--out DIR] --slurm TASKS [SBATCH-OPTION...]\n",
     "        Run every unfinished run of a sweep (a grid of scenes), N at a\n"
     "        time; resumable, runs continued from their checkpoints; --shard\n"
     "        runs every N-th run from the I-th.  --slurm writes DIR.slurm/:\n"
     "        a SLURM job array of TASKS shards and the merge (README).\n"},
    {"fit", cmd_fit,
     "fit TRACE... | fit --sweep DIR [--out DIR] [--seeds FIRST:COUNT] [--taps T]\n"
     "    [--bootstrap B [--bootstrap-seed SEED]] [--mobility-study RESAMPLES [-j N]]\n",
     "        The paper's fits (spec/ANALYSIS.md): F1 on traces, or every point\n"
     "        of a sweep with F1-F8, tables in DIR/analysis; --seeds and\n"
     "        --taps take some replicates and the first T taps only;\n"
     "        --bootstrap redoes the sweep's analysis on B resamples of the\n"
     "        seeds (A6) for the reported errors;\n"
     "        --mobility-study adds F6, beta measured nine ways with a\n"
     "        bootstrap over seeds, in N processes.\n"},
    {"plan", cmd_plan,
     "plan --target rho_inf:E|wc_star:E --width L [--wc W|inf] [--taps T]\n"
     "      [--fit-alpha]\n",
     "        The seeds x taps that reach a standard error E of rho_inf (at\n"
     "        w_c = W; default near w_c*, round(0.5 L)) or of w_c*, and the CPU\n"
     "        time on this machine, from the accuracy measurements built in\n"
     "        (spec/ANALYSIS.md, \"Planning\"); --taps fixes T, --fit-alpha\n"
     "        fits the exponent of S (default 1/2).\n"},
    {"paper", cmd_paper, "paper [--quick | --full] [--out DIR] [-j N] [--report-only]\n",
     "        Reproduce the paper's figures and numbers for both readings of\n"
     "        the rain: sweeps, fits, pictures, plots and DIR/report.md\n"
     "        (spec/ANALYSIS.md); --report-only redraws them from the fits.\n"},
    {"merge", cmd_merge, "merge SWEEP OUT DIR...\n",
     "        Check that shards' folders hold every run once; copy into OUT.\n"},
    {"vectors", cmd_vectors, "vectors DIR\n",
     "        Write every test vector into DIR (what spec/vectors/ holds).\n"},
    {"help", cmd_help, "help [COMMAND]\n",
     "        This text, or one command's (also COMMAND --help, and --help).\n"},
    {"version", cmd_version, "version\n",
     "        The program's version and the spec's (also --version).\n"},
};
#define N_COMMANDS (sizeof commands / sizeof commands[0])

static const command *find_command(const char *name)
{
    for (size_t k = 0; k < N_COMMANDS; k++)
        if (strcmp(commands[k].name, name) == 0)
            return &commands[k];
    return NULL;
}

/* "scene keys (spec/FORMATS.md): width height ...", from the library's key
 * table, wrapped before 72 columns. */
static void print_keys(FILE *out)
{
    const char *lead = "scene keys (spec/FORMATS.md):";
    fputs(lead, out);
    size_t col = strlen(lead);
    for (size_t k = 0; k < FT_SCENE_KEY_COUNT; k++) {
        const char *key = ft_scene_key_name(k);
        if (col + 1 + strlen(key) > 72) {
            fputc('\n', out);
            col = 0;
        } else {
            fputc(' ', out);
            col++;
        }
        fputs(key, out);
        col += strlen(key);
    }
    fputc('\n', out);
}

/* spec/FORMATS.md section 6. */
#define EXIT_STATUSES                                                                              \
    "\nexit status: 0 success, 1 runtime failure, 2 bad usage or bad input, 3 a run\n"             \
    "stopped by a signal after its checkpoint\n"

static void print_usage(FILE *out)
{
    fputs("usage: frictris COMMAND [ARGS]\n\nThe friction Tetris model of granular compaction "
          "(spec/MODEL.md " FT_SPEC_VERSION ").\n\ncommands:\n",
          out);
    for (size_t k = 0; k < N_COMMANDS; k++)
        fprintf(out, "  %s%s", commands[k].usage, commands[k].text);
    fputc('\n', out);
    print_keys(out);
    fputs(EXIT_STATUSES, out);
}

/* One command's help: its usage, what it does, and the scene keys for the
 * commands that take a scene. */
static void print_command(FILE *out, const command *c)
{
    fprintf(out, "usage: frictris %s\n", c->usage);
    for (const char *p = c->text; *p;) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        size_t skip = n >= 8 ? 8 : n;
        fprintf(out, "%.*s\n", (int)(n - skip), p + skip);
        p += n + (nl ? 1 : 0);
    }
    if (strcmp(c->name, "run") == 0 || strcmp(c->name, "scene") == 0) {
        fputc('\n', out);
        print_keys(out);
    }
    fputs(EXIT_STATUSES, out);
}

/* frictris help [COMMAND] */
static int cmd_help(int argc, char **argv)
{
    if (argc > 3)
        return cli_usage_error("help takes one command at most");
    const command *c = NULL;
    if (argc == 3 && (c = command_of(argv[2])) == NULL)
        return cli_usage_error("help: unknown command '%s'", argv[2]);
    cli_output out; /* stdout, so that a write error is reported */
    (void)cli_output_open(&out, NULL, NULL);
    if (c != NULL)
        print_command(out.f, c);
    else
        print_usage(out.f);
    return cli_output_close(&out, true);
}

/* frictris version */
static int cmd_version(int argc, char **argv)
{
    (void)argv;
    if (argc > 2)
        return cli_usage_error("version takes no arguments");
    cli_output out;
    (void)cli_output_open(&out, NULL, NULL);
    fprintf(out.f, "frictris %s (spec %s)\n", ft_version(), ft_spec_version());
    return cli_output_close(&out, true);
}

/* The command argv[1] names, aliases included. */
static const command *command_of(const char *name)
{
    if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0)
        name = "help";
    else if (strcmp(name, "--version") == 0)
        name = "version";
    return find_command(name);
}

int ft_cli_main(int argc, char **argv)
{
    cli_install_signal_cleanup();
    if (argc < 2)
        return cli_usage_error("no command given");
    const command *c = command_of(argv[1]);
    if (c == NULL)
        return cli_usage_error("unknown command '%s'", argv[1]);
    /* COMMAND --help, anywhere after the command (not help's own) */
    for (int i = 2; i < argc && c->run != cmd_help; i++)
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            char *help_argv[3] = {argv[0], (char *)"help", (char *)c->name};
            return cmd_help(3, help_argv);
        }
    int status = c->run(argc, argv);
    return cli_stdout_finish(status);
}
