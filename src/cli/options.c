/* options.c - the options of the commands that take a scene or a map:
 * one positional argument, named options (--trace FILE or --trace=FILE),
 * and --set KEY=VALUE applied in order over the scene. */
#include "util.h"

#include <string.h>

/* The options that take a value, and where cli_parse_options stores it. */
static const char *const option_names[] = {"set",
                                           "trace",
                                           "final-map",
                                           "final-loads",
                                           "draws",
                                           "map",
                                           "loads",
                                           "vectors",
                                           "checkpoint",
                                           "resume",
                                           "checkpoint-every",
                                           "checkpoint-seconds"};
/* The options from "checkpoint-every" on take numbers, not paths. */
#define FIRST_NUMBER_OPTION 10
#define N_OPTIONS (sizeof option_names / sizeof option_names[0])

static const char **cli_option_slot(cli_options *op, size_t k)
{
    const char **slots[N_OPTIONS] = {
        NULL,          &op->trace,     &op->final_map, &op->final_loads, &op->draws,
        &op->map,      &op->loads,     &op->vectors,   &op->checkpoint,  &op->resume,
        &op->ck_every, &op->ck_seconds};
    return slots[k];
}

/* "set" -> "set"; "set trace" -> "set, --trace": the options a command takes, for
 * messages. */
static const char *cli_allowed_list(const char *allowed)
{
    static char buf[256];
    size_t n = 0;
    for (const char *p = allowed; *p && n + 4 < sizeof buf; p++) {
        if (*p == ' ') {
            memcpy(buf + n, ", --", 4);
            n += 4;
        } else {
            buf[n++] = *p;
        }
    }
    buf[n] = '\0';
    return buf;
}

bool cli_parse_uint(const char *text, size_t len, uint64_t lo, uint64_t hi, uint64_t *out)
{
    uint64_t v = 0;
    size_t stop = 0;
    if (text == NULL || ft_number_uint(text, len, &v, &stop) != FT_NUMBER_OK || v < lo || v > hi)
        return false;
    *out = v;
    return true;
}

bool cli_parse_real(const char *text, size_t len, double lo, double hi, double *out)
{
    double v = 0.0;
    size_t stop = 0;
    if (text == NULL || ft_number_real(text, len, &v, &stop) != FT_NUMBER_OK || v < lo || v > hi)
        return false;
    *out = v;
    return true;
}

const char *cli_bound_text(uint64_t v, char *buf, size_t size)
{
    int k = 0;
    uint64_t p = 1;
    while (p < v && p <= UINT64_MAX / 10) {
        p *= 10;
        k++;
    }
    if (p == v && k >= 6)
        snprintf(buf, size, "10^%d", k);
    else
        snprintf(buf, size, "%llu", (unsigned long long)v);
    return buf;
}

int cli_option_uint(const char *opt, const char *v, uint64_t lo, uint64_t hi, const char *what,
                    uint64_t *out)
{
    if (cli_parse_uint(v, v != NULL ? strlen(v) : 0, lo, hi, out))
        return 0;
    char a[24], b[24];
    return cli_usage_error("%s %s: expected %s in [%s, %s]", opt, v != NULL ? v : "", what,
                           cli_bound_text(lo, a, sizeof a), cli_bound_text(hi, b, sizeof b));
}

/* "option '--trace'", for messages. */
static const char *option_label(const char *name)
{
    static char buf[48];
    snprintf(buf, sizeof buf, "option '--%s'", name);
    return buf;
}

/* Parses argv[first..]: one optional positional argument and the options
 * named in allowed (space-separated words of option_names). */
int cli_parse_options(int argc, char **argv, int first, const char *allowed, cli_options *op)
{
    memset(op, 0, sizeof *op);
    for (int i = first; i < argc; i++) {
        const char *a = argv[i];
        const char *name = NULL, *value = NULL;
        if (strcmp(a, "--progress") == 0 && strstr(allowed, "progress") != NULL) {
            if (op->progress)
                return cli_usage_error("option '--progress' given twice");
            op->progress = true;
        } else if (strncmp(a, "--", 2) == 0 && a[2] != '\0') {
            name = a + 2;
            const char *eq = strchr(name, '=');
            size_t nlen = eq ? (size_t)(eq - name) : strlen(name);
            const char *matched = NULL;
            size_t slot = 0;
            for (size_t k = 0; k < N_OPTIONS; k++)
                if (strlen(option_names[k]) == nlen && strncmp(option_names[k], name, nlen) == 0) {
                    matched = option_names[k];
                    slot = k;
                }
            if (matched == NULL) {
                /* "--seed=3" for "--set seed=3": a scene key as an option */
                for (size_t k = 0; k < FT_SCENE_KEY_COUNT; k++) {
                    const char *key = ft_scene_key_name(k);
                    if (strlen(key) == nlen && strncmp(key, name, nlen) == 0)
                        return cli_usage_error("unknown option '%s': did you mean --set %s=%s?", a,
                                               key, eq ? eq + 1 : "VALUE");
                }
                return cli_usage_error("unknown option '%s'", a);
            }
            char word[32];
            snprintf(word, sizeof word, " %s ", matched);
            char padded[192];
            snprintf(padded, sizeof padded, " %s ", allowed);
            if (strstr(padded, word) == NULL)
                return cli_usage_error("unknown option '%s' for this command: %s takes --%s", a,
                                       argv[1], cli_allowed_list(allowed));
            if (eq != NULL)
                value = eq + 1;
            else if (i + 1 < argc)
                value = argv[++i];
            else
                return cli_usage_error("option '--%s' needs a value", matched);
            if (slot == 0) {
                if (op->n_sets == sizeof op->sets / sizeof op->sets[0])
                    return cli_usage_error("too many --set options");
                op->sets[op->n_sets++] = value;
            } else if (slot < FIRST_NUMBER_OPTION &&
                       cli_path_check(value, option_label(matched)) != 0) {
                return EXIT_INPUT;
            } else if (*cli_option_slot(op, slot) != NULL) {
                /* Last-wins would silently drop the first: refuse. */
                return cli_usage_error("option '--%s' given twice ('%s' and '%s')", matched,
                                       *cli_option_slot(op, slot), value);
            } else {
                *cli_option_slot(op, slot) = value;
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            return cli_usage_error("unknown option '%s'", a);
        } else if (op->positional == NULL) {
            char what[64];
            snprintf(what, sizeof what, "the file argument of %s", argv[1]);
            if (cli_path_check(a, what) != 0)
                return EXIT_INPUT;
            op->positional = a;
        } else {
            return cli_usage_error(
                "unexpected argument '%s': %s takes one %s file, and '%s' is already given", a,
                argv[1],
                strcmp(argv[1], "check") == 0 || strcmp(argv[1], "loads") == 0 ? "map" : "scene",
                op->positional);
        }
    }
    return 0;
}

/* "w_c and q", "w_c, q, engine and precision": the keys of only. */
static void key_list(unsigned only, char *names, size_t size)
{
    size_t count = 0, total = 0;
    names[0] = '\0';
    for (size_t k = 0; k < FT_SCENE_KEY_COUNT; k++)
        total += (only >> k) & 1u;
    for (size_t k = 0; k < FT_SCENE_KEY_COUNT; k++)
        if ((only >> k) & 1u) {
            size_t len = strlen(names);
            snprintf(names + len, size - len, "%s%s",
                     count == 0           ? ""
                     : count + 1 == total ? (total > 2 ? ", and " : " and ")
                                          : ", ",
                     ft_scene_key_name(k));
            count++;
        }
}

/* origin learns that the --set `arg` set the key `bit`. */
static void note_origin(cli_scene_origin *origin, unsigned bit, const char *arg)
{
    static const unsigned bits[4] = {FT_KEY_WIDTH, FT_KEY_HEIGHT, FT_KEY_INIT, FT_KEY_PRECISION};
    origin->given |= bit;
    for (int k = 0; k < 4; k++)
        if (bit == bits[k]) {
            ft_diag_clear(&origin->at[k]);
            snprintf(origin->at[k].file, sizeof origin->at[k].file, "--set %s", arg);
        }
}

int cli_apply_sets(const cli_options *op, ft_scene *scene, unsigned only, cli_scene_origin *origin)
{
    unsigned set_bits[sizeof op->sets / sizeof op->sets[0]]; /* each --set's key */
    for (size_t i = 0; i < op->n_sets; i++) {
        ft_diag diag;
        unsigned bit = 0;
        if (ft_scene_set(scene, op->sets[i], "--set", &bit, &diag) != FT_OK)
            return cli_report(&diag);
        if (only != 0 && (bit & ~only) != 0) {
            char names[128];
            key_list(only, names, sizeof names);
            return cli_usage_error("--set %s: this command takes only %s", op->sets[i], names);
        }
        set_bits[i] = bit;
        if (origin != NULL)
            note_origin(origin, bit, op->sets[i]);
    }
    ft_diag diag;
    ft_diag_clear(&diag);
    if (ft_scene_check(scene, &diag) != FT_OK) {
        /* Every value passed alone: a combination fails.  The file's own
         * scene was valid, so the last --set of one of its keys made it
         * fail: the message names that --set. */
        unsigned keys = ft_scene_conflict(scene);
        for (size_t i = op->n_sets; i-- > 0;)
            if (set_bits[i] & keys) {
                snprintf(diag.file, sizeof diag.file, "--set %s", op->sets[i]);
                break;
            }
        return cli_report(&diag);
    }
    return 0;
}
