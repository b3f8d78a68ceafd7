/* test_cli.c - the frictris program, run in-process through ft_cli_main
 * (src/cli/cli.h): commands and options, exit statuses (spec/FORMATS.md
 * section 6), `scene` (FORMATS 1), `check` (FORMATS 5), `loads` (FORMATS 4)
 * on the worked example of spec/MODEL.md, init = map:PATH and its box, and
 * output files written through a temporary and renamed (FORMATS 6).
 *
 * stdout and stderr are redirected to files (dup2) around each call, so the
 * tests work with and without Check's fork mode.  Every test gets its own
 * scratch directory, removed afterwards. */
#include "cli.h"
#include "support.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define WORKED_MAP FT_TEST_DATA "/worked-example.map"
#define WORKED_TEXT "frictris-map 1\nwidth 3\nheight 3\n. / /\n . \\\n/ / /\n"

/* ------------------------------------------------------- scratch space */

static char root[600];    /* the suite's directory, removed at the end */
static char scratch[700]; /* the test's directory in root; files go in scratch/w */
static char workdir[800];

static void rm_rf(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return;
    if (S_ISDIR(st.st_mode)) {
        chmod(path, 0700);
        DIR *d = opendir(path);
        if (d != NULL) {
            struct dirent *e;
            while ((e = readdir(d)) != NULL) {
                if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
                    continue;
                char child[2048];
                snprintf(child, sizeof child, "%s/%s", path, e->d_name);
                rm_rf(child);
            }
            closedir(d);
        }
        rmdir(path);
    } else
        unlink(path);
}

/* Unchecked fixture (runs in the runner's process, also after a failed
 * test): the root directory. */
static void root_setup(void)
{
    const char *base = getenv("TMPDIR");
    if (base == NULL || base[0] != '/')
        base = "/tmp";
    snprintf(root, sizeof root, "%s/frictris-cli-XXXXXX", base);
    if (mkdtemp(root) == NULL) {
        perror("mkdtemp");
        exit(1);
    }
}

static void root_teardown(void) { rm_rf(root); }

/* Checked fixture: a fresh directory for each test. */
static void setup(void)
{
    snprintf(scratch, sizeof scratch, "%s/test-XXXXXX", root);
    ck_assert_ptr_nonnull(mkdtemp(scratch));
    snprintf(workdir, sizeof workdir, "%s/w", scratch);
    ck_assert_int_eq(mkdir(workdir, 0700), 0);
}

static void teardown(void) { rm_rf(scratch); }

/* A path in the work directory (static buffers, 8 in rotation). */
static const char *W(const char *name)
{
    static char bufs[8][900];
    static int next;
    char *b = bufs[next++ % 8];
    snprintf(b, sizeof bufs[0], "%s/%s", workdir, name);
    return b;
}

static void write_file(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    ck_assert_msg(f != NULL, "cannot create %s", path);
    ck_assert_uint_eq(fwrite(text, 1, strlen(text), f), strlen(text));
    ck_assert_int_eq(fclose(f), 0);
}

/* Number of entries of dir whose name contains ".tmp." (leftover
 * temporaries of the write-and-rename scheme). */
static int count_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    ck_assert_ptr_nonnull(d);
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL)
        n += strstr(e->d_name, ".tmp.") != NULL;
    closedir(d);
    return n;
}

static size_t count_lines(const char *s)
{
    size_t n = 0;
    for (; *s; s++)
        n += *s == '\n';
    return n;
}

/* ----------------------------------------------------- running the CLI */

typedef struct cli_result {
    int status;
    char *out, *err;
} cli_result;

static void cli_free(cli_result *r)
{
    free(r->out);
    free(r->err);
    r->out = r->err = NULL;
}

static int open_capture(const char *name, char *path, size_t size)
{
    snprintf(path, size, "%s/%s", scratch, name);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ck_assert_msg(fd >= 0, "cannot create %s", path);
    return fd;
}

/* Runs ft_cli_main on args (NULL-terminated, args[0] the program name)
 * with stdout and stderr captured. */
static cli_result run_cli(const char *const *args)
{
    int argc = 0;
    char *argv[128];
    while (args[argc] != NULL) {
        ck_assert_int_lt(argc, 127);
        argv[argc] = strdup(args[argc]);
        argc++;
    }
    argv[argc] = NULL;
    char op[1024], ep[1024];
    fflush(stdout);
    fflush(stderr);
    int ofd = open_capture("stdout.txt", op, sizeof op);
    int efd = open_capture("stderr.txt", ep, sizeof ep);
    int s1 = dup(STDOUT_FILENO), s2 = dup(STDERR_FILENO);
    ck_assert(s1 >= 0 && s2 >= 0);
    dup2(ofd, STDOUT_FILENO);
    dup2(efd, STDERR_FILENO);
    close(ofd);
    close(efd);
    cli_result r;
    r.status = ft_cli_main(argc, argv);
    fflush(stdout);
    fflush(stderr);
    dup2(s1, STDOUT_FILENO);
    dup2(s2, STDERR_FILENO);
    close(s1);
    close(s2);
    clearerr(stdout);
    clearerr(stderr);
    for (int i = 0; i < argc; i++)
        free(argv[i]);
    r.out = ts_read_file(op, NULL);
    r.err = ts_read_file(ep, NULL);
    return r;
}
#define CLI(...) run_cli((const char *const[]){"frictris", __VA_ARGS__, NULL})

/* Runs ft_cli_main in a child whose stdout is /dev/full; returns the exit
 * status, or -1 when there is no /dev/full. */
static int run_cli_stdout_full(const char *const *args)
{
    int full = open("/dev/full", O_WRONLY);
    if (full < 0)
        return -1;
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    ck_assert_int_ge(pid, 0);
    if (pid == 0) {
        char ep[1024];
        int efd = open_capture("stderr-full.txt", ep, sizeof ep);
        dup2(full, STDOUT_FILENO);
        dup2(efd, STDERR_FILENO);
        int argc = 0;
        char *argv[64];
        while (args[argc] != NULL) {
            argv[argc] = strdup(args[argc]);
            argc++;
        }
        argv[argc] = NULL;
        exit(ft_cli_main(argc, argv));
    }
    close(full);
    int st = 0;
    ck_assert_int_eq(waitpid(pid, &st, 0), pid);
    ck_assert(WIFEXITED(st));
    return WEXITSTATUS(st);
}
#define CLI_FULL(...) run_cli_stdout_full((const char *const[]){"frictris", __VA_ARGS__, NULL})

/* The scene the defaults and these --set assignments give (NULL-ended). */
static void scene_from_sets(ft_scene *sc, const char *first, ...)
{
    ts_scene_reset(sc);
    va_list ap;
    va_start(ap, first);
    for (const char *a = first; a != NULL; a = va_arg(ap, const char *)) {
        ft_diag diag;
        ck_assert_msg(ft_scene_set(sc, a, "--set", NULL, &diag) == FT_OK, "--set %s: %s", a,
                      diag.text);
    }
    va_end(ap);
}

#define ASSERT_STATUS(r, expect)                                                                   \
    ck_assert_msg((r).status == (expect), "exit status %d, expected %d; stderr:\n%s", (r).status,  \
                  (expect), (r).err)
#define ASSERT_ERR_HAS(r, needle)                                                                  \
    ck_assert_msg(strstr((r).err, (needle)) != NULL, "stderr lacks '%s':\n%s", (needle), (r).err)

/* ------------------------------------------------ commands and options */

START_TEST(formats6_help_and_version)
{
    static const char *const helps[] = {"--help", "help", "-h"};
    for (size_t k = 0; k < 3; k++) {
        cli_result r = CLI(helps[k]);
        ASSERT_STATUS(r, 0);
        ck_assert_msg(strncmp(r.out, "usage: frictris COMMAND", 23) == 0, "%s", r.out);
        ck_assert_ptr_nonnull(strstr(r.out, "  run [SCENE]"));
        ck_assert_ptr_nonnull(strstr(r.out, "  scene [SCENE]"));
        ck_assert_ptr_nonnull(strstr(r.out, "  check MAP"));
        ck_assert_ptr_nonnull(strstr(r.out, "  loads MAP"));
        ck_assert_str_eq(r.err, "");
        cli_free(&r);
    }
    static const char *const versions[] = {"--version", "version"};
    for (size_t k = 0; k < 2; k++) {
        cli_result r = CLI(versions[k]);
        ASSERT_STATUS(r, 0);
        ck_assert_str_eq(r.out, "frictris " FT_VERSION " (spec " FT_SPEC_VERSION ")\n");
        ck_assert_str_eq(r.err, "");
        cli_free(&r);
    }
}
END_TEST

/* The help's list of scene keys is the library's key table, in order: the
 * words after "scene keys (spec/FORMATS.md):" up to the blank line, in
 * `help`, `help run` and `help scene`. */
static void check_keys_listed(const char *help)
{
    const char *lead = "scene keys (spec/FORMATS.md):";
    const char *p = strstr(help, lead);
    ck_assert_ptr_nonnull(p);
    p += strlen(lead);
    const char *end = strstr(p, "\n\n");
    ck_assert_ptr_nonnull(end);
    char listed[512] = "", want[512] = "";
    size_t n = 0;
    for (; p < end && n + 1 < sizeof listed; p++)
        listed[n++] = *p == '\n' ? ' ' : *p;
    listed[n] = '\0';
    for (size_t k = 0; k < FT_SCENE_KEY_COUNT; k++) {
        strcat(want, " ");
        strcat(want, ft_scene_key_name(k));
    }
    ck_assert_str_eq(listed, want);
}

START_TEST(formats1_help_lists_the_key_table)
{
    static const char *const pages[][2] = {{"help", NULL}, {"help", "run"}, {"help", "scene"}};
    for (size_t k = 0; k < 3; k++) {
        cli_result r = pages[k][1] ? CLI(pages[k][0], pages[k][1]) : CLI(pages[k][0]);
        ASSERT_STATUS(r, 0);
        check_keys_listed(r.out);
        cli_free(&r);
    }
    /* COMMAND --help is help COMMAND, wherever --help stands */
    cli_result a = CLI("help", "check"), b = CLI("check", "x.map", "--help");
    ASSERT_STATUS(b, 0);
    ck_assert_str_eq(a.out, b.out);
    ck_assert_ptr_nonnull(strstr(a.out, "usage: frictris check MAP"));
    cli_free(&a);
    cli_free(&b);
}
END_TEST

START_TEST(formats6_no_or_unknown_command)
{
    cli_result r = run_cli((const char *const[]){"frictris", NULL});
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "no command given");
    ck_assert_str_eq(r.out, "");
    cli_free(&r);
    r = CLI("frobnicate");
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "unknown command 'frobnicate'");
    ck_assert_str_eq(r.out, "");
    cli_free(&r);
    r = CLI("RUN");
    ASSERT_STATUS(r, 2);
    cli_free(&r);
}
END_TEST

START_TEST(formats6_unknown_options_and_arguments)
{
    static const struct {
        const char *args[6];
        const char *needle;
    } cases[] = {
        {{"run", "--frob", NULL}, "unknown option '--frob'"},
        {{"run", "-x", NULL}, "unknown option '-x'"},
        {{"run", "--", NULL}, "unknown option '--'"},
        {{"run", "--set", NULL}, "option '--set' needs a value"},
        {{"run", "--trace", NULL}, "option '--trace' needs a value"},
        {{"run", "a.scene", "b.scene", NULL}, "unexpected argument 'b.scene'"},
        {{"scene", "--trace", "x.csv", NULL}, "unknown option '--trace' for this command"},
        {{"check", WORKED_MAP, "--final-map", "x.map", NULL}, "for this command"},
        {{"loads", WORKED_MAP, "--trace=x", NULL}, "for this command"},
        {{"check", NULL}, "check needs a map file"},
        {{"loads", "--set", "w_c=3", NULL}, "loads needs a map file"},
        {{"check", WORKED_MAP, WORKED_MAP, NULL}, "unexpected argument"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        const char *argv[8] = {"frictris"};
        for (size_t i = 0; cases[k].args[i] != NULL; i++)
            argv[i + 1] = cases[k].args[i];
        cli_result r = run_cli(argv);
        ck_assert_msg(r.status == 2, "case %zu: status %d", k, r.status);
        ck_assert_msg(strstr(r.err, cases[k].needle) != NULL, "case %zu: stderr:\n%s", k, r.err);
        ck_assert_msg(count_lines(r.err) == 1 && r.err[strlen(r.err) - 1] == '\n',
                      "case %zu: stderr is not one line:\n%s", k, r.err);
        ck_assert_msg(r.out[0] == '\0', "case %zu: stdout not empty", k);
        cli_free(&r);
    }
    ck_assert_int_eq(count_temporaries(workdir), 0);
}
END_TEST

/* ------------------------------------------------------------ run */

START_TEST(formats3_run_with_set_overrides)
{
    cli_result r = CLI("run", "--set", "width=6", "--set", "height=5", "--set", "taps=9", "--set",
                       "seed=3", "--set=w_c=4");
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.err, "");
    ck_assert_uint_eq(count_lines(r.out), 11); /* header + t = 0..9 */
    ck_assert(strncmp(r.out, "t,rho,mu,R,phi,N\n", 17) == 0);
    /* t runs 0..9, every line has 6 fields */
    const char *p = strchr(r.out, '\n') + 1;
    for (unsigned t = 0; t <= 9; t++) {
        char *end = NULL;
        ck_assert_uint_eq(strtoul(p, &end, 10), t);
        ck_assert_int_eq(*end, ',');
        const char *nl = strchr(p, '\n');
        int commas = 0;
        for (const char *c = p; c < nl; c++)
            commas += *c == ',';
        ck_assert_int_eq(commas, 5);
        p = nl + 1;
    }
    /* the program writes what the library computes for that scene */
    SCENE(sc);
    scene_from_sets(&sc, "width=6", "height=5", "taps=9", "seed=3", "w_c=4", NULL);
    char *expect = ts_run_scene(&sc.params, NULL, NULL);
    ck_assert_str_eq(r.out, expect);
    free(expect);
    cli_free(&r);

    r = CLI("run", "--set", "width=4", "--set", "height=4", "--set", "taps=3", "--set",
            "record=N, rho");
    ASSERT_STATUS(r, 0);
    ck_assert_uint_eq(count_lines(r.out), 5);
    ck_assert(strncmp(r.out, "t,rho,N\n0,", 10) == 0);
    cli_free(&r);

    r = CLI("run", "--set", "width=4", "--set", "height=4", "--set", "taps=0", "--set",
            "record=none");
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.out, "t\n0\n");
    cli_free(&r);

    /* later --set wins */
    r = CLI("run", "--set", "width=4", "--set", "height=3", "--set", "taps=8", "--set", "taps=2");
    ASSERT_STATUS(r, 0);
    ck_assert_uint_eq(count_lines(r.out), 4);
    cli_free(&r);
}
END_TEST

START_TEST(formats1_run_scene_file_then_set)
{
    write_file(W("a.scene"), "# test\nwidth = 5\nheight = 4\nseed = 9\ntaps = 5\nw_c = 3\n");
    cli_result r = CLI("run", W("a.scene"), "--set", "taps=2");
    ASSERT_STATUS(r, 0);
    SCENE(sc);
    scene_from_sets(&sc, "width=5", "height=4", "seed=9", "taps=2", "w_c=3", NULL);
    char *expect = ts_run_scene(&sc.params, NULL, NULL);
    ck_assert_str_eq(r.out, expect);
    ck_assert_uint_eq(count_lines(r.out), 4);
    free(expect);
    cli_free(&r);
}
END_TEST

START_TEST(formats6_run_refusals_exit_2)
{
    cli_result r = CLI("run", "--set", "seed=0", "--set", "taps=1");
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "seed");
    ASSERT_ERR_HAS(r, "4357");
    ck_assert_str_eq(r.out, "");
    cli_free(&r);

    r = CLI("run", "--set", "foo=1");
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "unknown key 'foo'");
    cli_free(&r);

    r = CLI("run", "--set", "width=1048576", "--set", "height=1048576");
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "16777216");
    cli_free(&r);

    /* a scene file's refusal names FILE:LINE:COLUMN (FORMATS 0) */
    write_file(W("bad.scene"), "width = 20\nheight = 20\n\nseed = 0\n");
    r = CLI("run", W("bad.scene"));
    ASSERT_STATUS(r, 2);
    char want[1200];
    snprintf(want, sizeof want, "%s:4:8: error: seed = 0: out of range", W("bad.scene"));
    ASSERT_ERR_HAS(r, want);
    ck_assert_str_eq(r.out, "");
    cli_free(&r);

    write_file(W("crlf.scene"), "width = 20\r\n");
    r = CLI("scene", W("crlf.scene"));
    ASSERT_STATUS(r, 2);
    snprintf(want, sizeof want, "%s:1:11: error: carriage return", W("crlf.scene"));
    ASSERT_ERR_HAS(r, want);
    cli_free(&r);

    r = CLI("run", W("missing.scene"));
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "cannot read");
    cli_free(&r);

    r = CLI("run", workdir); /* a directory as scene */
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "is a directory");
    cli_free(&r);
    ck_assert_int_eq(count_temporaries(workdir), 0);
}
END_TEST

START_TEST(formats1_scene_file_size_limit_in_program)
{
    /* 16 MiB is accepted, one byte more refused (exit 2). */
    size_t max = (size_t)16 << 20;
    char *t = malloc(max + 1);
    ck_assert_ptr_nonnull(t);
    memset(t, ' ', max + 1);
    for (size_t i = 0; i < max; i += 4096) {
        t[i] = '#';
        t[i + 4095] = '\n';
    }
    FILE *f = fopen(W("big.scene"), "wb");
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(fwrite(t, 1, max, f), max);
    ck_assert_int_eq(fclose(f), 0);
    cli_result r = CLI("scene", W("big.scene"));
    ASSERT_STATUS(r, 0);
    cli_free(&r);
    f = fopen(W("big.scene"), "ab");
    ck_assert_ptr_nonnull(f);
    fputc('\n', f);
    ck_assert_int_eq(fclose(f), 0);
    r = CLI("scene", W("big.scene"));
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "larger than");
    ck_assert_str_eq(r.out, "");
    cli_free(&r);
    free(t);
}
END_TEST

/* ------------------------------------------------------------ scene */

static void parse_scene_text(const char *text, ft_scene *sc)
{
    ft_diag diag;
    ts_scene_reset(sc);
    ck_assert_msg(ft_scene_parse(sc, text, strlen(text), "out", NULL, NULL, &diag) == FT_OK,
                  "printed scene refused: %s\n%s", diag.text, text);
}

START_TEST(formats1_scene_command_reads_back)
{
    cli_result r = CLI("scene", "--set", "w_c=0x1p-1074", "--set", "seed=99", "--set", "record=mu",
                       "--set", "p_up=0x1.fffffffffffffp-1", "--set", "q=0.1", "--set",
                       "max_grains=17", "--set", "schedule=move");
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.err, "");
    ck_assert_uint_eq(count_lines(r.out), 11); /* every key spelled out */
    SCENE(got);
    SCENE(expect);
    parse_scene_text(r.out, &got);
    scene_from_sets(&expect, "w_c=0x1p-1074", "seed=99", "record=mu", "p_up=0x1.fffffffffffffp-1",
                    "q=0.1", "max_grains=17", "schedule=move", NULL);
    ck_assert(ft_scene_equal(&got, &expect));
    cli_free(&r);

    /* from a file, with w_c = inf */
    const char *text = "width = 9\nheight = 11\nw_c = inf\ntaps = 0\ninit = ground\n";
    write_file(W("s.scene"), text);
    r = CLI("scene", W("s.scene"));
    ASSERT_STATUS(r, 0);
    parse_scene_text(r.out, &got);
    parse_scene_text(text, &expect);
    ck_assert(ft_scene_equal(&got, &expect));
    ck_assert_ptr_nonnull(strstr(r.out, "w_c = inf\n"));
    cli_free(&r);

    /* the default scene */
    r = CLI("scene");
    ASSERT_STATUS(r, 0);
    parse_scene_text(r.out, &got);
    ts_scene_reset(&expect);
    ck_assert(ft_scene_equal(&got, &expect));
    cli_free(&r);
}
END_TEST

START_TEST(formats1_scene_command_with_map_is_runnable)
{
    /* "frictris scene prints the scene that would run": with init = map the
     * box is the map's (FORMATS 1, map:PATH), so the printed scene must
     * carry the map's width and height and run as it is. */
    cli_result r = CLI("scene", "--set", "init=map:" WORKED_MAP, "--set", "taps=2");
    ASSERT_STATUS(r, 0);
    ck_assert_ptr_nonnull(strstr(r.out, "width = 3\nheight = 3\n"));
    ck_assert_ptr_nonnull(strstr(r.out, "init = map:" WORKED_MAP "\n"));
    write_file(W("printed.scene"), r.out);
    cli_free(&r);
    r = CLI("run", W("printed.scene"));
    ASSERT_STATUS(r, 0);
    ck_assert_uint_eq(count_lines(r.out), 4);
    cli_free(&r);
    /* a box that disagrees with the map is refused by scene as by run */
    r = CLI("scene", "--set", "init=map:" WORKED_MAP, "--set", "width=4");
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "width 3 x height 3");
    ck_assert_str_eq(r.out, "");
    cli_free(&r);
    r = CLI("scene", "--set", "init=map:" FT_TEST_DATA "/no-such.map");
    ASSERT_STATUS(r, 2);
    cli_free(&r);
}
END_TEST

/* ---------------------------------------------- check and loads (FORMATS 4, 5) */

START_TEST(formats5_check_worked_example)
{
    /* MODEL.md "Worked example": N = 6 of 8 sites; the bottom region is row 0
     * (max(1, floor(3/4)) rows), 3 grains on 3 sites; relaxed. */
    cli_result r = CLI("check", WORKED_MAP);
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.out, "width 3\nheight 3\nsites 8\nN 6\nfill 0.75\nrho 1\n"
                            "relaxed yes\nunstable 0\nw_c 12\nq 0.5\nfrozen 0\nR 0\nphi 0\n"
                            "F 6\nWL 0\nWR 0\nU 0\n");
    ck_assert_str_eq(r.err, "");
    cli_free(&r);
    /* w_c = 1: everything frozen, WR = 0.5, F = 5.5, R = 0.5 / 6 */
    r = CLI("check", WORKED_MAP, "--set", "w_c=1");
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.out, "width 3\nheight 3\nsites 8\nN 6\nfill 0.75\nrho 1\n"
                            "relaxed yes\nunstable 0\nw_c 1\nq 0.5\nfrozen 6\n"
                            "R 0.083333333333333329\nphi 1\nF 5.5\nWL 0\nWR 0.5\nU 0\n");
    cli_free(&r);
    r = CLI("check", "--set", "w_c=inf", WORKED_MAP, "--set", "q=1");
    ASSERT_STATUS(r, 0);
    ck_assert_ptr_nonnull(strstr(r.out, "\nw_c inf\nq 1\nfrozen 0\nR 0\nphi 0\nF 6\n"));
    cli_free(&r);
}
END_TEST

START_TEST(formats5_check_unrelaxed_map_exits_0)
{
    /* one A grain at (1,1) over an empty row: both obstacles NONE (R9), so
     * it is unstable, and its load is unsupported (R10: U = 1) */
    write_file(W("hang.map"), "frictris-map 1\nwidth 2\nheight 2\n /\n. .\n");
    cli_result r = CLI("check", W("hang.map"));
    ASSERT_STATUS(r, 0);
    ck_assert_ptr_nonnull(strstr(r.out, "\nN 1\n"));
    ck_assert_ptr_nonnull(strstr(r.out, "\nrho 0\nrelaxed no\nunstable 1\n"));
    ck_assert_ptr_nonnull(strstr(r.out, "\nF 0\nWL 0\nWR 0\nU 1\n"));
    cli_free(&r);
}
END_TEST

START_TEST(formats4_loads_worked_example)
{
    /* MODEL.md "Worked example", site order (0,0) (2,0) (4,0) (3,1) (2,2) (4,2). */
    cli_result r = CLI("loads", WORKED_MAP, "--set", "w_c=3", "--set", "q=0.5");
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.out, "N 6\nF 0x1.8p+2\nWL 0x0p+0\nWR 0x0p+0\nU 0x0p+0\n"
                            "0 0 A 0x1.8p+0\n2 0 A 0x1.2p+1\n4 0 A 0x1.2p+1\n"
                            "3 1 B 0x1.4p+1\n2 2 A 0x1p+0\n4 2 A 0x1p+0\n");
    ck_assert_str_eq(r.err, "");
    cli_free(&r);
    r = CLI("loads", WORKED_MAP, "--set", "w_c=1");
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.out, "N 6\nF 0x1.6p+2\nWL 0x0p+0\nWR 0x1p-1\nU 0x0p+0\n"
                            "0 0 A 0x1.8p+0\n2 0 A 0x1p+1\n4 0 A 0x1p+1\n"
                            "3 1 B 0x1p+1\n2 2 A 0x1p+0\n4 2 A 0x1p+0\n");
    cli_free(&r);
}
END_TEST

START_TEST(formats5_map_commands_take_only_w_c_q_engine_precision)
{
    static const char *const sets[] = {"seed=5", "width=3", "taps=1", "init=ground", "record=rho"};
    static const char *const cmds[] = {"check", "loads"};
    for (size_t c = 0; c < 2; c++)
        for (size_t k = 0; k < sizeof sets / sizeof sets[0]; k++) {
            cli_result r = CLI(cmds[c], WORKED_MAP, "--set", sets[k]);
            ck_assert_msg(r.status == 2, "%s --set %s: status %d", cmds[c], sets[k], r.status);
            ck_assert_msg(strstr(r.err, "only w_c, q, engine, and precision") != NULL, "%s", r.err);
            ck_assert_str_eq(r.out, "");
            cli_free(&r);
        }
    /* bad values of w_c and q are refused too */
    cli_result r = CLI("check", WORKED_MAP, "--set", "w_c=-1");
    ASSERT_STATUS(r, 2);
    cli_free(&r);
    r = CLI("loads", WORKED_MAP, "--set", "q=1.5");
    ASSERT_STATUS(r, 2);
    cli_free(&r);
}
END_TEST

START_TEST(formats2_map_commands_refuse_bad_maps)
{
    /* R3 violation: lower grain (0,0), line 5, column 1 */
    write_file(W("bad.map"), "frictris-map 1\nwidth 2\nheight 2\n /\n/ .\n");
    cli_result r = CLI("check", W("bad.map"));
    ASSERT_STATUS(r, 2);
    char want[1200];
    snprintf(want, sizeof want, "%s:5:1: error: R3", W("bad.map"));
    ASSERT_ERR_HAS(r, want);
    ck_assert_str_eq(r.out, "");
    cli_free(&r);
    r = CLI("loads", W("bad.map"));
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, want);
    cli_free(&r);
    r = CLI("check", W("no-such.map"));
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "cannot read");
    cli_free(&r);
    r = CLI("loads", workdir);
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "is a directory");
    cli_free(&r);
}
END_TEST

/* ------------------------------------------------ init = map:PATH */

static void worked_scene(ft_scene *sc, const char *taps)
{
    char t[64];
    snprintf(t, sizeof t, "taps=%s", taps);
    scene_from_sets(sc, "init=map:x", t, "seed=5", NULL);
}

START_TEST(formats1_init_map_relative_to_scene_directory)
{
    ck_assert_int_eq(mkdir(W("sub"), 0700), 0);
    write_file(W("sub/m.map"), WORKED_TEXT);
    write_file(W("sub/a.scene"), "init = map:m.map\ntaps = 3\nseed = 5\n");
    SCENE(sc);
    worked_scene(&sc, "3");
    ft_config *initial = ts_map(WORKED_TEXT);
    char *expect = ts_run_scene(&sc.params, initial, NULL);

    /* the working directory has no m.map: the path is the scene's */
    cli_result r = CLI("run", W("sub/a.scene"));
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.out, expect);
    ck_assert_uint_eq(count_lines(r.out), 5);
    cli_free(&r);

    int here = open(".", O_RDONLY);
    ck_assert_int_ge(here, 0);
    ck_assert_int_eq(chdir(workdir), 0);
    r = CLI("run", "sub/a.scene"); /* relative scene path */
    int status1 = r.status;
    char *out1 = strdup(r.out);
    cli_free(&r);
    /* --set map paths are relative to the working directory */
    r = CLI("run", "--set", "init=map:sub/m.map", "--set", "taps=3", "--set", "seed=5");
    int status2 = r.status;
    char *out2 = strdup(r.out);
    cli_free(&r);
    r = CLI("run", "--set", "init=map:m.map", "--set", "taps=3");
    int status3 = r.status;
    char *err3 = strdup(r.err);
    cli_free(&r);
    ck_assert_int_eq(fchdir(here), 0);
    close(here);

    ck_assert_int_eq(status1, 0);
    ck_assert_str_eq(out1, expect);
    ck_assert_int_eq(status2, 0);
    ck_assert_str_eq(out2, expect);
    ck_assert_int_eq(status3, 2);
    ck_assert_ptr_nonnull(strstr(err3, "m.map"));
    free(out1);
    free(out2);
    free(err3);

    /* an absolute path in a scene file is kept */
    write_file(W("abs.scene"), "init = map:" WORKED_MAP "\ntaps = 3\nseed = 5\n");
    r = CLI("run", W("abs.scene"));
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.out, expect);
    cli_free(&r);
    free(expect);
    ft_config_free(initial);
}
END_TEST

START_TEST(formats1_init_map_box_must_agree)
{
    write_file(W("m.map"), WORKED_TEXT);
    static const struct {
        const char *text;
        int status;
    } cases[] = {
        {"init = map:m.map\nwidth = 4\ntaps = 1\n", 2},
        {"init = map:m.map\nheight = 5\ntaps = 1\n", 2},
        {"init = map:m.map\nwidth = 3\nheight = 4\ntaps = 1\n", 2},
        {"init = map:m.map\nwidth = 3\nheight = 3\ntaps = 1\n", 0},
        {"init = map:m.map\nwidth = 3\ntaps = 1\n", 0},
        {"init = map:m.map\ntaps = 1\n", 0},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        write_file(W("b.scene"), cases[k].text);
        cli_result r = CLI("run", W("b.scene"));
        ck_assert_msg(r.status == cases[k].status, "case %zu: status %d\n%s", k, r.status, r.err);
        if (cases[k].status == 2) {
            ck_assert_msg(strstr(r.err, "width 3 x height 3") != NULL, "case %zu: %s", k, r.err);
            ck_assert_str_eq(r.out, "");
        } else
            ck_assert_uint_eq(count_lines(r.out), 3);
        cli_free(&r);
    }
    /* --set width disagreeing with the scene's map */
    write_file(W("c.scene"), "init = map:m.map\ntaps = 1\n");
    cli_result r = CLI("run", W("c.scene"), "--set", "width=40");
    ASSERT_STATUS(r, 2);
    cli_free(&r);
    /* a bad map named by the scene: its own FILE:LINE:COLUMN */
    write_file(W("bad.map"), "frictris-map 1\nwidth 2\nheight 2\n /\n/ .\n");
    write_file(W("d.scene"), "init = map:bad.map\n");
    r = CLI("run", W("d.scene"));
    ASSERT_STATUS(r, 2);
    char want[1200];
    snprintf(want, sizeof want, "%s:5:1: error:", W("bad.map"));
    ASSERT_ERR_HAS(r, want);
    cli_free(&r);
}
END_TEST

/* ------------------------------------------------ outputs (FORMATS 6) */

static const char *const small_run[] = {"--set",  "width=6", "--set",   "height=6", "--set",
                                        "taps=4", "--set",   "seed=11", "--set",    "w_c=3"};

START_TEST(formats6_output_files)
{
    cli_result r = CLI("run", "--set", "width=6", "--set", "height=6", "--set", "taps=4", "--set",
                       "seed=11", "--set", "w_c=3", "--trace", W("t.csv"), "--final-map",
                       W("f.map"), "--final-loads", W("f.loads"));
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.out, ""); /* the trace went to the file */
    ck_assert_str_eq(r.err, "");
    cli_free(&r);
    SCENE(sc);
    scene_from_sets(&sc, "width=6", "height=6", "taps=4", "seed=11", "w_c=3", NULL);
    char *final_map = NULL;
    char *expect = ts_run_scene(&sc.params, NULL, &final_map);
    char *trace = ts_read_file(W("t.csv"), NULL);
    ck_assert_str_eq(trace, expect);
    char *map = ts_read_file(W("f.map"), NULL);
    ck_assert_str_eq(map, final_map);
    ft_config *cfg = ts_map(map);
    char *loads = ts_read_file(W("f.loads"), NULL);
    char nline[64];
    snprintf(nline, sizeof nline, "N %zu\nF 0x", ft_config_grain_count(cfg));
    ck_assert_msg(strncmp(loads, nline, strlen(nline)) == 0, "%s", loads);
    ck_assert_uint_eq(count_lines(loads), 5 + ft_config_grain_count(cfg));
    /* the final map reads back with check, relaxed */
    r = CLI("check", W("f.map"));
    ASSERT_STATUS(r, 0);
    ck_assert_ptr_nonnull(strstr(r.out, "width 6\nheight 6\n"));
    ck_assert_ptr_nonnull(strstr(r.out, "\nrelaxed yes\n"));
    cli_free(&r);
    /* --trace - is stdout */
    r = CLI("run", small_run[0], small_run[1], small_run[2], small_run[3], small_run[4],
            small_run[5], small_run[6], small_run[7], small_run[8], small_run[9], "--trace", "-");
    ASSERT_STATUS(r, 0);
    ck_assert_str_eq(r.out, expect);
    cli_free(&r);
    ck_assert_int_eq(count_temporaries(workdir), 0);
    free(expect);
    free(final_map);
    free(trace);
    free(map);
    free(loads);
    ft_config_free(cfg);
}
END_TEST

START_TEST(formats6_device_that_fails_exits_1)
{
    if (access("/dev/full", W_OK) != 0)
        return; /* no /dev/full here */
    cli_result r = CLI("run", "--set", "width=6", "--set", "height=6", "--set", "taps=4", "--trace",
                       "/dev/full");
    ASSERT_STATUS(r, 1);
    ASSERT_ERR_HAS(r, "write failed");
    cli_free(&r);
    r = CLI("run", "--set", "width=6", "--set", "height=6", "--set", "taps=4", "--final-loads",
            "/dev/full");
    ASSERT_STATUS(r, 1);
    cli_free(&r);
    /* stdout on /dev/full, for every command that prints */
    ck_assert_int_eq(CLI_FULL("run", "--set", "width=6", "--set", "height=6", "--set", "taps=4"),
                     1);
    ck_assert_int_eq(CLI_FULL("--version"), 1);
    ck_assert_int_eq(CLI_FULL("--help"), 1);
    ck_assert_int_eq(CLI_FULL("scene"), 1);
    ck_assert_int_eq(CLI_FULL("check", WORKED_MAP), 1);
    ck_assert_int_eq(CLI_FULL("loads", WORKED_MAP), 1);
    /* bad input still wins over the failing device: 2 */
    ck_assert_int_eq(CLI_FULL("run", "--set", "seed=0"), 2);
}
END_TEST

START_TEST(formats6_output_path_refusals_exit_2)
{
    cli_result r = CLI("run", "--set", "taps=1", "--trace", W("no-dir/t.csv"));
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "cannot create");
    ck_assert_str_eq(r.out, "");
    cli_free(&r);
    r = CLI("run", "--set", "taps=1", "--final-map", W("no-dir/f.map"));
    ASSERT_STATUS(r, 2);
    ck_assert_str_eq(r.out, "");
    cli_free(&r);
    r = CLI("run", "--set", "taps=1", "--trace", workdir);
    ASSERT_STATUS(r, 2);
    ASSERT_ERR_HAS(r, "is a directory");
    cli_free(&r);
    r = CLI("run", "--set", "taps=1", "--trace", "");
    ASSERT_STATUS(r, 2);
    cli_free(&r);
    ck_assert_int_eq(count_temporaries(workdir), 0);
}
END_TEST

START_TEST(formats6_failed_run_leaves_existing_file)
{
    const char *precious = "precious, not a trace\n";
    write_file(W("t.csv"), precious);
    write_file(W("f.map"), precious);
    static const struct {
        const char *args[8];
        int status;
    } cases[] = {
        {{"--set", "seed=0", NULL}, 2},          {{"--set", "bogus=1", NULL}, 2},
        {{"--final-map", "NODIR", NULL}, 2},     {{"--final-loads", "NODIR", NULL}, 2},
        {{"--final-map", "/dev/full", NULL}, 1}, {{"--final-loads", "/dev/full", NULL}, 1},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        if (cases[k].status == 1 && access("/dev/full", W_OK) != 0)
            continue;
        const char *argv[32] = {"frictris", "run",   "--set",  "width=5", "--set",
                                "height=5", "--set", "taps=3", "--trace", W("t.csv")};
        size_t n = 10;
        for (size_t i = 0; cases[k].args[i] != NULL; i++)
            argv[n++] = strcmp(cases[k].args[i], "NODIR") == 0 ? W("nodir/x") : cases[k].args[i];
        argv[n] = NULL;
        cli_result r = run_cli(argv);
        ck_assert_msg(r.status == cases[k].status, "case %zu: status %d\n%s", k, r.status, r.err);
        cli_free(&r);
        char *now = ts_read_file(W("t.csv"), NULL);
        ck_assert_msg(strcmp(now, precious) == 0, "case %zu: the trace was replaced", k);
        free(now);
        ck_assert_msg(count_temporaries(workdir) == 0, "case %zu: a temporary is left", k);
    }
    /* the trace is fine but the final map fails: neither file is replaced */
    if (access("/dev/full", W_OK) == 0) {
        cli_result r = CLI("run", "--set", "taps=2", "--set", "width=4", "--set", "height=4",
                           "--final-map", W("f.map"), "--trace", W("t.csv"), "--final-loads",
                           "/dev/full");
        ASSERT_STATUS(r, 1);
        cli_free(&r);
        char *now = ts_read_file(W("f.map"), NULL);
        ck_assert_str_eq(now, precious);
        free(now);
        now = ts_read_file(W("t.csv"), NULL);
        ck_assert_str_eq(now, precious);
        free(now);
    }
    /* a run that succeeds replaces it */
    cli_result r = CLI("run", "--set", "width=5", "--set", "height=5", "--set", "taps=3", "--trace",
                       W("t.csv"));
    ASSERT_STATUS(r, 0);
    cli_free(&r);
    char *now = ts_read_file(W("t.csv"), NULL);
    ck_assert(strncmp(now, "t,rho,mu,R,phi,N\n0,", 19) == 0);
    ck_assert_uint_eq(count_lines(now), 5);
    free(now);
    ck_assert_int_eq(count_temporaries(workdir), 0);
}
END_TEST

START_TEST(formats6_output_file_permissions)
{
    /* A new output file gets the usual 0666 & ~umask, as if created by
     * fopen, not mkstemp's 0600; a replaced file keeps its mode. */
    mode_t old = umask(022);
    cli_result r = CLI("run", "--set", "width=4", "--set", "height=4", "--set", "taps=1", "--trace",
                       W("new.csv"));
    ASSERT_STATUS(r, 0);
    cli_free(&r);
    struct stat st;
    ck_assert_int_eq(stat(W("new.csv"), &st), 0);
    ck_assert_msg((st.st_mode & 07777) == 0644, "mode %o", (unsigned)(st.st_mode & 07777));
    write_file(W("old.csv"), "old\n");
    ck_assert_int_eq(chmod(W("old.csv"), 0640), 0);
    r = CLI("run", "--set", "width=4", "--set", "height=4", "--set", "taps=1", "--trace",
            W("old.csv"));
    ASSERT_STATUS(r, 0);
    cli_free(&r);
    ck_assert_int_eq(stat(W("old.csv"), &st), 0);
    ck_assert_msg((st.st_mode & 07777) == 0640, "mode %o", (unsigned)(st.st_mode & 07777));
    umask(old);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("cli (FORMATS 1-6)");
    TCase *tc = tcase_create("cli");
    tcase_set_timeout(tc, 60);
    tcase_add_unchecked_fixture(tc, root_setup, root_teardown);
    tcase_add_checked_fixture(tc, setup, teardown);
    tcase_add_test(tc, formats6_help_and_version);
    tcase_add_test(tc, formats1_help_lists_the_key_table);
    tcase_add_test(tc, formats6_no_or_unknown_command);
    tcase_add_test(tc, formats6_unknown_options_and_arguments);
    tcase_add_test(tc, formats3_run_with_set_overrides);
    tcase_add_test(tc, formats1_run_scene_file_then_set);
    tcase_add_test(tc, formats6_run_refusals_exit_2);
    tcase_add_test(tc, formats1_scene_file_size_limit_in_program);
    tcase_add_test(tc, formats1_scene_command_reads_back);
    tcase_add_test(tc, formats1_scene_command_with_map_is_runnable);
    tcase_add_test(tc, formats5_check_worked_example);
    tcase_add_test(tc, formats5_check_unrelaxed_map_exits_0);
    tcase_add_test(tc, formats4_loads_worked_example);
    tcase_add_test(tc, formats5_map_commands_take_only_w_c_q_engine_precision);
    tcase_add_test(tc, formats2_map_commands_refuse_bad_maps);
    tcase_add_test(tc, formats1_init_map_relative_to_scene_directory);
    tcase_add_test(tc, formats1_init_map_box_must_agree);
    tcase_add_test(tc, formats6_output_files);
    tcase_add_test(tc, formats6_device_that_fails_exits_1);
    tcase_add_test(tc, formats6_output_path_refusals_exit_2);
    tcase_add_test(tc, formats6_failed_run_leaves_existing_file);
    tcase_add_test(tc, formats6_output_file_permissions);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
