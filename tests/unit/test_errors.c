/* test_errors.c - the error paths: every error code has a message and an
 * exit status, diagnostics format as FORMATS.md says, and every allocation
 * failure is handled: FT_ERR_NOMEM (exit status 1 for the program), no
 * crash, no leak.
 *
 * The test binary is linked with -Wl,--wrap for malloc, calloc, realloc,
 * free (tests/support/failalloc.c), so that every allocation the libraries
 * make passes through a wrapper.  For each operation, the k-th allocation is
 * made to fail for k = 0, 1, 2, ... until the operation succeeds; each
 * failure must be reported as FT_ERR_NOMEM and must leave no allocation
 * behind (the wrappers count live blocks). */
#include "failalloc.h"
#include "support.h"

#include "cli.h"
#include "cli/util.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Runs op with the k-th allocation failing until op succeeds, for every k
 * up to `every` and then every 97th (operations with thousands of
 * allocations); returns the last k.  Each failure must be reported as
 * FT_ERR_NOMEM and leave no block behind. */
typedef ft_error (*operation)(void *ctx);
static long exhaust_from(operation op, void *ctx, const char *name, long every)
{
    for (long k = 0;; k = k < every ? k + 1 : k + 97) {
        long before = ts_fail_live();
        ts_fail_arm(k);
        ft_error err = op(ctx);
        int injected = ts_fail_disarm();
        if (err == FT_OK) {
            ck_assert_msg(!injected, "%s: allocation %ld failed but the call reported success",
                          name, k);
            return k;
        }
        ck_assert_msg(injected && err == FT_ERR_NOMEM, "%s: allocation %ld: error %d", name, k,
                      err);
        ck_assert_msg(ts_fail_live() == before, "%s: allocation %ld failed and %ld blocks leaked",
                      name, k, ts_fail_live() - before);
    }
}

static long exhaust(operation op, void *ctx, const char *name)
{
    return exhaust_from(op, ctx, name, LONG_MAX);
}

static ft_error op_vectors(void *ctx)
{
    ft_diag d;
    return ft_vectors_generate((const char *)ctx, &d);
}

static ft_error op_drawlog(void *ctx)
{
    (void)ctx;
    ft_params sc;
    ft_params_init(&sc);
    sc.width = 4;
    sc.height = 4;
    sc.taps = 2;
    FILE *f = fopen("/dev/null", "w");
    ft_drawlog *log = NULL;
    ft_error err = ft_drawlog_new(f, &sc, &log);
    ft_sim *sim = NULL;
    if (err == FT_OK) {
        ft_sim_options opt;
        memset(&opt, 0, sizeof opt);
        ft_drawlog_attach(log, &opt);
        err = ft_sim_new(&sc, NULL, &opt, &sim);
    }
    if (err == FT_OK)
        ft_sim_tap(sim);
    ft_sim_free(sim);
    ft_drawlog_free(log);
    fclose(f);
    return err;
}

static ft_error op_config(void *ctx)
{
    (void)ctx;
    ft_config *c = NULL, *d = NULL, *m = NULL;
    ft_error err = ft_config_new_ground(5, 5, &c);
    if (err == FT_OK)
        err = ft_config_copy(c, &d);
    if (err == FT_OK)
        err = ft_config_mirror(c, &m);
    ft_config_free(c);
    ft_config_free(d);
    ft_config_free(m);
    return err;
}

static ft_error op_loads(void *ctx)
{
    (void)ctx;
    ft_config *c = NULL;
    ft_error err = ft_config_new_ground(4, 4, &c);
    ft_loads ld;
    if (err == FT_OK)
        err = ft_loads_init(&ld, c);
    if (err == FT_OK) {
        ft_loads_compute(c, 3.0, 0.5, &ld);
        ft_loads_clear(&ld);
    }
    ft_config_free(c);
    return err;
}

static ft_error op_rng(void *ctx)
{
    (void)ctx;
    ft_rng *r = NULL;
    ft_error err = ft_rng_new(7, &r);
    ft_rng_free(r);
    return err;
}

typedef struct sim_case {
    ft_params scene;
    const ft_config *map; /* for init = map, made outside the counted window */
} sim_case;

static ft_error op_sim(void *ctx)
{
    const sim_case *sc = ctx;
    ft_sim *sim = NULL;
    ft_error err = ft_sim_new(&sc->scene, sc->map, NULL, &sim);
    if (err == FT_OK)
        ft_sim_tap(sim);
    ft_sim_free(sim);
    return err;
}

static ft_error op_map(void *ctx)
{
    (void)ctx;
    static const char text[] = "frictris-map 1\nwidth 3\nheight 3\n. / /\n . \\\n/ / /\n";
    ft_config *c = NULL;
    ft_diag diag;
    ft_error err = ft_map_parse(text, strlen(text), "m", &c, &diag);
    if (err == FT_OK) {
        FILE *f = fopen("/dev/null", "w");
        err = ft_map_write(c, f);
        fclose(f);
    }
    ft_config_free(c);
    return err;
}

START_TEST(R1_allocation_failures_in_the_library)
{
    ck_assert_int_gt(exhaust(op_config, NULL, "configurations"), 3);
    ck_assert_int_gt(exhaust(op_loads, NULL, "loads"), 2);
    ck_assert_int_eq(exhaust(op_rng, NULL, "rng"), 1); /* one block: struct ft_rng */
    ck_assert_int_gt(exhaust(op_map, NULL, "map"), 2);
    sim_case sc;
    ft_params_init(&sc.scene);
    sc.scene.width = 6;
    sc.scene.height = 5;
    ft_config *m = ts_rows(3, 3, ". / .", " . .", "/ . .");
    sc.map = m;
    ck_assert_int_gt(exhaust(op_sim, &sc, "sim (rain)"), 5);
    sc.scene.init = FT_INIT_GROUND;
    ck_assert_int_gt(exhaust(op_sim, &sc, "sim (ground)"), 5);
    sc.scene.init = FT_INIT_MAP;
    ck_assert_int_gt(exhaust(op_sim, &sc, "sim (map)"), 5);
    /* the fast engine under schedule = move keeps its links (issue 13) */
    sc.scene.init = FT_INIT_RAIN;
    sc.scene.engine = FT_ENGINE_FAST;
    sc.scene.schedule = FT_SCHEDULE_MOVE;
    sc.scene.w_c = 3.0;
    ck_assert_int_gt(exhaust(op_sim, &sc, "sim (fast, move)"), 12);
    ft_config_free(m);
    ck_assert_int_gt(exhaust(op_drawlog, NULL, "draw log"), 5);
    char dir[] = "/tmp/frictris-nomem-vectors.XXXXXX";
    ck_assert_ptr_nonnull(mkdtemp(dir));
    ck_assert_int_gt(exhaust_from(op_vectors, dir, "vectors", 40), 100);
    char cmd[96];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    ck_assert_int_eq(system(cmd), 0);
}
END_TEST

/* The program under allocation failure: every run ends with status 0 (it
 * got what it needed) or 1 (runtime failure), never 2 or a crash, and leaks
 * nothing. */
static void silence(void)
{
    /* The program's output is not the point here; the test runs in its own
     * (forked) process, so stdout and stderr go to /dev/null for good. */
    fflush(stdout);
    fflush(stderr);
    FILE *out = freopen("/dev/null", "w", stdout);
    FILE *err = freopen("/dev/null", "w", stderr);
    ck_assert(out != NULL && err != NULL);
}

START_TEST(R1_allocation_failures_in_the_program)
{
    char scene[] = FT_TEST_DATA "/../reference/corner-L2-H1.scene";
    char map[] = FT_TEST_DATA "/worked-example.map";
    char run[] = "run", check[] = "check", loads[] = "loads", prog[] = "frictris";
    char *runs[][3] = {{prog, run, scene}, {prog, check, map}, {prog, loads, map}};
    silence();
    for (size_t r = 0; r < 3; r++) {
        for (long k = 0;; k++) {
            long before = ts_fail_live();
            ts_fail_arm(k);
            int status = ft_cli_main(3, runs[r]);
            int injected = ts_fail_disarm();
            ck_assert_msg(ts_fail_live() == before, "%s: allocation %ld: %ld blocks leaked",
                          runs[r][1], k, ts_fail_live() - before);
            if (!injected) {
                ck_assert_int_eq(status, 0);
                break;
            }
            ck_assert_msg(status == 1, "%s: allocation %ld failed: exit %d, expected 1", runs[r][1],
                          k, status);
        }
    }
}
END_TEST

START_TEST(errors_every_code_has_a_message_and_status)
{
    /* Each code a distinct, non-empty sentence (the library's); the
     * program maps runtime failures to exit status 1 and everything caused
     * by input or usage to 2 (FORMATS.md section 6). */
    static const ft_error codes[] = {FT_OK,           FT_ERR_NOMEM,     FT_ERR_IO,
                                     FT_ERR_ARG,      FT_ERR_STATE,     FT_ERR_UNSUPPORTED,
                                     FT_ERR_SYNTAX,   FT_ERR_RANGE,     FT_ERR_SIZE,
                                     FT_ERR_KEY,      FT_ERR_EXCLUSION, FT_ERR_NOT_SITE,
                                     FT_ERR_OCCUPIED, FT_ERR_EMPTY,     FT_ERR_INADMISSIBLE,
                                     FT_ERR_CONVERGE, FT_ERR_PATH};
    const size_t n = sizeof codes / sizeof codes[0];
    for (size_t i = 0; i < n; i++) {
        const char *m = ft_error_message(codes[i]);
        ck_assert_ptr_nonnull(m);
        ck_assert_uint_gt(strlen(m), 3);
        for (size_t j = 0; j < i; j++)
            ck_assert_str_ne(m, ft_error_message(codes[j]));
        int want = codes[i] == FT_OK                                     ? 0
                   : (codes[i] == FT_ERR_NOMEM || codes[i] == FT_ERR_IO) ? 1
                                                                         : 2;
        ck_assert_int_eq(cli_exit_status(codes[i]), want);
    }
    ck_assert_str_eq(ft_error_message((ft_error)999), "unknown error");
    ck_assert_int_eq(cli_exit_status((ft_error)999), 2);
}
END_TEST

START_TEST(errors_of_errno_split_device_from_path)
{
    /* FORMATS.md section 6: a failing device or an exhausted resource is a
     * runtime failure (1), a
     * path the user gave that cannot be opened or created is input (2). */
    static const int device[] = {ENOSPC, EIO, EDQUOT, EFBIG, EMFILE, ENFILE, ENOBUFS};
    static const int path[] = {ENOENT, ENOTDIR, EACCES, EISDIR, ENAMETOOLONG, ELOOP, EEXIST, EROFS};
    for (size_t i = 0; i < sizeof device / sizeof device[0]; i++)
        ck_assert_int_eq(cli_exit_status(ft_error_of_errno(device[i])), 1);
    for (size_t i = 0; i < sizeof path / sizeof path[0]; i++) {
        ck_assert_int_eq(ft_error_of_errno(path[i]), FT_ERR_PATH);
        ck_assert_int_eq(cli_exit_status(ft_error_of_errno(path[i])), 2);
    }
    ck_assert_int_eq(ft_error_of_errno(ENOMEM), FT_ERR_NOMEM);
}
END_TEST

START_TEST(errors_diag_format)
{
    ft_diag d;
    ft_diag_clear(&d);
    ft_diag_clear(NULL); /* allowed */
    char buf[64];
    d.code = FT_ERR_RANGE;
    ft_diag_format(&d, buf, sizeof buf); /* no text: the code's message */
    ck_assert_str_eq(buf, "error: value out of range");
    ft_diag_set(&d, FT_ERR_SYNTAX, "a.scene", 3, 9, "bad %s", "thing");
    ft_diag_format(&d, buf, sizeof buf);
    ck_assert_str_eq(buf, "a.scene:3:9: error: bad thing");
    d.column = 0;
    ft_diag_format(&d, buf, sizeof buf);
    ck_assert_str_eq(buf, "a.scene:3: error: bad thing");
    d.line = 0;
    ft_diag_format(&d, buf, sizeof buf);
    ck_assert_str_eq(buf, "a.scene: error: bad thing");
    ft_diag_format(&d, buf, 8); /* truncated, still terminated */
    ck_assert_str_eq(buf, "a.scene");
    buf[0] = 'x';
    ft_diag_format(&d, buf, 0); /* nothing written */
    ck_assert_int_eq(buf[0], 'x');
    ft_diag_set(NULL, FT_ERR_SYNTAX, "f", 1, 1, "ignored"); /* allowed */
    ft_diag_set(&d, FT_ERR_KEY, NULL, 0, 0, "k");
    ck_assert_str_eq(d.file, "");
}
END_TEST

int main(void)
{
    Suite *s = suite_create("error paths");
    TCase *tc = tcase_create("errors");
    tcase_add_test(tc, errors_every_code_has_a_message_and_status);
    tcase_add_test(tc, errors_of_errno_split_device_from_path);
    tcase_add_test(tc, errors_diag_format);
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, R1_allocation_failures_in_the_library);
    tcase_add_test(tc, R1_allocation_failures_in_the_program);
    suite_add_tcase(s, tc);
    return ts_run_suite(s);
}
