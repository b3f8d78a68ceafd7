/* conform_case.c - one case of frictris conform: the template filled, the
 * other implementation run, its outputs compared with frictris's by
 * frictris/conformance.h's checkers (the same verdicts as verify). */
#include "conform.h"
#include "util.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define CONFORM_KEEP_BYTES ((size_t)64 << 20) /* a larger file is not copied by --keep */

/* The placeholder at tpl[i] ('{'): the length of its name, letters,
 * digits and '_' closed by '}', or 0 when the brace is not one (the
 * shell's `${VAR}`, `{ cmd; }`, awk's `{print $1}` pass as they are). */
static bool name_char(char c)
{
    return c == '_' || (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

static size_t placeholder(const char *tpl, size_t i, const char **name)
{
    if (i > 0 && tpl[i - 1] == '$')
        return 0;
    *name = tpl + i + 1;
    size_t n = 0;
    while (name_char((*name)[n]))
        n++;
    return (*name)[n] == '}' ? n : 0;
}

/* 1 if the word of length len is in the space-separated list. */
static int in_list(const char *list, const char *word, size_t len)
{
    for (const char *p = list; *p;) {
        size_t n = strcspn(p, " ");
        if (n == len && strncmp(p, word, len) == 0)
            return 1;
        p += n + (p[n] == ' ');
    }
    return 0;
}

int conform_template_has(const char *tpl, const char *name)
{
    for (size_t i = 0; tpl[i]; i++) {
        const char *p = NULL;
        size_t len = tpl[i] == '{' ? placeholder(tpl, i, &p) : 0;
        if (len > 0 && len == strlen(name) && strncmp(p, name, len) == 0)
            return 1;
    }
    return 0;
}

int conform_template_check(const char *tpl, const char *option, const char *allowed,
                           const char *required)
{
    for (size_t i = 0; tpl[i]; i++) {
        const char *name = NULL;
        size_t len = tpl[i] == '{' ? placeholder(tpl, i, &name) : 0;
        if (len > 0 && !in_list(allowed, name, len)) {
            char list[128];
            size_t n = 0;
            for (const char *p = allowed; *p && n < sizeof list;) {
                size_t w = strcspn(p, " ");
                n += (size_t)snprintf(list + n, sizeof list - n, "%s{%.*s}", n ? ", " : "", (int)w,
                                      p);
                p += w + (p[w] == ' ');
            }
            return cli_usage_error("%s: unknown placeholder {%.*s} (this template takes %s)",
                                   option, (int)len, name, list);
        }
    }
    for (const char *p = required; *p;) {
        size_t n = strcspn(p, " ");
        char word[32];
        snprintf(word, sizeof word, "%.*s", (int)n, p);
        if (!conform_template_has(tpl, word))
            return cli_usage_error("%s: the template has no {%s}: the command must be told where "
                                   "%s",
                                   option, word,
                                   strcmp(word, "scene") == 0   ? "the scene file is"
                                   : strcmp(word, "map") == 0   ? "the map is"
                                   : strcmp(word, "trace") == 0 ? "to write the trace"
                                                                : "its value or output is");
        p += n + (p[n] == ' ');
    }
    return 0;
}

char *conform_template_fill(const char *tpl, const char *const *names, const char *const *values,
                            size_t n)
{
    /* every placeholder may take the longest value, each quote as '\'' */
    size_t occurrences = 0, longest = 0, len = 0;
    for (const char *p = tpl; (p = strchr(p, '{')) != NULL; p++)
        occurrences++;
    for (size_t k = 0; k < n; k++)
        longest = strlen(values[k]) > longest ? strlen(values[k]) : longest;
    size_t cap = strlen(tpl) + 1 + occurrences * (4 * longest + 3);
    char *out = malloc(cap);
    if (out == NULL)
        return NULL;
    for (size_t i = 0; tpl[i];) {
        const char *name = NULL;
        size_t nl = tpl[i] == '{' ? placeholder(tpl, i, &name) : 0;
        size_t k = n;
        for (size_t j = 0; nl > 0 && j < n; j++)
            if (strlen(names[j]) == nl && strncmp(names[j], name, nl) == 0)
                k = j;
        if (k == n) {
            out[len++] = tpl[i++];
            continue;
        }
        if (cli_shell_quote(values[k], out + len, cap - len) != 0) {
            free(out);
            return NULL;
        }
        len += strlen(out + len);
        i += nl + 2;
    }
    out[len] = '\0';
    return out;
}

int conform_read(const char *path, size_t cap, char **text, size_t *len)
{
    *text = NULL;
    *len = 0;
    /* a FIFO in place of an output must not hang conform: refused, as
     * everything but a regular file is */
    struct stat st;
    int fd = cli_open_regular(path, 0, &st, NULL, 0);
    if (fd < 0)
        return errno;
    if ((uint64_t)st.st_size > cap) {
        close(fd);
        return EFBIG;
    }
    char *buf = malloc((size_t)st.st_size + 1);
    size_t n = 0;
    ssize_t got = 1;
    while (buf != NULL && n < (size_t)st.st_size &&
           ((got = read(fd, buf + n, (size_t)st.st_size - n)) > 0 || (got < 0 && errno == EINTR)))
        n += got > 0 ? (size_t)got : 0;
    int e = buf == NULL ? ENOMEM : got < 0 ? errno : 0;
    close(fd);
    if (e != 0) {
        free(buf);
        return e;
    }
    buf[n] = '\0';
    *text = buf;
    *len = n;
    return 0;
}

int conform_write(const char *path, const char *text, size_t len)
{
    /* through a temporary: a kept case's file in --keep's folder replaces
     * one only when complete (FORMATS.md section 6, no destructive opens) */
    cli_output o;
    int st = cli_output_open(&o, path, "--keep");
    if (st == 0) {
        (void)fwrite(text, 1, len, o.f); /* a failure shows in ferror, said by close */
        st = cli_output_close(&o, true);
    }
    return st;
}

int conform_copy_folder(const char *from, const char *to)
{
    int st = cli_mkdirs(to);
    DIR *d = st == 0 ? opendir(from) : NULL;
    if (st == 0 && d == NULL) {
        cli_say("%s: error: cannot read the folder: %s", from, strerror(errno));
        return EXIT_RUNTIME;
    }
    for (struct dirent *e; st == 0 && (e = readdir(d)) != NULL;) {
        char a[2 * PATH_MAX], b[2 * PATH_MAX];
        snprintf(a, sizeof a, "%s/%s", from, e->d_name);
        snprintf(b, sizeof b, "%s/%s", to, e->d_name);
        struct stat s;
        if (lstat(a, &s) != 0 || !S_ISREG(s.st_mode))
            continue;
        char *text = NULL;
        size_t len = 0;
        int e2 = conform_read(a, CONFORM_KEEP_BYTES, &text, &len);
        if (e2 == 0)
            st = conform_write(b, text, len);
        else
            printf("  not kept: %s (%s)\n", a, e2 == EFBIG ? "larger than 64 MiB" : strerror(e2));
        free(text);
    }
    if (d != NULL)
        closedir(d);
    return st;
}

/* The last lines of the command's standard error (its last 800 bytes, at
 * most 8 lines), bytes outside printable ASCII shown as '?'.  Only the
 * tail is read: a command may write gigabytes there. */
static void stderr_tail(const char *dir, FILE *out)
{
    char path[2 * PATH_MAX], text[801];
    snprintf(path, sizeof path, "%s/impl.stderr", dir);
    struct stat st;
    int fd = cli_open_regular(path, 0, &st, NULL, 0);
    ssize_t len = 0;
    off_t from = 0;
    if (fd >= 0) {
        from = st.st_size > 800 ? st.st_size - 800 : 0;
        if (lseek(fd, from, SEEK_SET) == from)
            len = read(fd, text, 800);
    }
    if (fd >= 0)
        close(fd);
    if (len <= 0) {
        fprintf(out, "  its standard error is empty\n");
        return;
    }
    size_t start = (size_t)len, lines = 0;
    while (start > 0 && lines <= 8)
        lines += text[--start] == '\n' && start + 1 < (size_t)len;
    if (lines > 8 || (from > 0 && start == 0)) /* from a line's start */
        while (start < (size_t)len && text[start++] != '\n') {
        }
    fprintf(out, "  its standard error%s:\n    ", from > 0 || start > 0 ? " ends" : "");
    for (size_t i = start; i < (size_t)len; i++) {
        char ch = text[i];
        if (ch == '\n' && i + 1 < (size_t)len)
            fputs("\n    ", out);
        else if (ch != '\n')
            fputc(ch >= 0x20 && ch < 0x7f ? ch : '?', out);
    }
    fputc('\n', out);
}

/* The check of one output: kind 't', 'm', 'l' or 'd'. */
static ft_error verify_one(char kind, const ft_verify_file *e, const ft_verify_file *a,
                           ft_verdict *v, ft_diag *diag)
{
    switch (kind) {
    case 't': return ft_verify_trace(e, a, v);
    case 'm': return ft_verify_map(e, a, FT_VERIFY_RULE_FINAL_MAP, v, diag);
    case 'l': return ft_verify_loads(e, a, v);
    default: return ft_verify_draws(e, a, v);
    }
}

static const char *kind_name(char kind)
{
    return kind == 't' ? "trace" : kind == 'm' ? "map" : kind == 'l' ? "loads" : "draws";
}

/* Compares output k; updates c (the worst class, the first divergence's
 * area and tap) and writes its verdict to out. */
static void compare_one(const char *dir, const char *actual, const char *expected,
                        const char *etext, size_t elen, char kind, conform_case *c, FILE *out)
{
    char path[2 * PATH_MAX], *atext = NULL;
    size_t alen = 0;
    snprintf(path, sizeof path, "%s/%s", dir, actual);
    int ea = conform_read(path, CLI_VERIFY_MAX_BYTES, &atext, &alen);
    if (ea != 0) {
        fprintf(out, "FAIL %s %s: %s: %s\n", kind_name(kind), actual,
                ea == ENOENT ? "not written" : "cannot be read", strerror(ea));
        if (c->cls < CONFORM_MISSING)
            c->cls = CONFORM_MISSING;
        return;
    }
    ft_verify_file e = {expected, etext, elen}, a = {actual, atext, alen};
    ft_verdict v;
    ft_diag diag;
    ft_diag_clear(&diag);
    memset(&v, 0, sizeof v);
    if (verify_one(kind, &e, &a, &v, &diag) != FT_OK) {
        fprintf(out, "FAIL %s %s: the expected file does not read (%s)\n", kind_name(kind),
                expected, diag.text);
        c->cls = c->cls < CONFORM_MISSING ? CONFORM_MISSING : c->cls;
    } else {
        ft_verdict_print(&v, kind_name(kind), out);
        conform_class cls = v.pass ? CONFORM_PASS : v.note[0] ? CONFORM_FORMAT : CONFORM_VALUES;
        if (cls == CONFORM_VALUES && kind == 'd') {
            char what[1600];
            uint64_t tap = ft_conform_first_draw(&e, &a, what, sizeof what);
            fprintf(out, "  first differing draw: %s\n", what);
            c->tap = tap < c->tap ? tap : c->tap;
        } else if (cls == CONFORM_VALUES && kind == 't') {
            uint64_t tap = ft_verdict_tap(&v);
            c->tap = tap < c->tap ? tap : c->tap;
        }
        if (cls > c->cls) {
            if (c->cls < CONFORM_FORMAT || cls == CONFORM_VALUES)
                c->area = ft_area_of_verdict(&v);
            c->cls = cls;
        }
    }
    free(atext);
}

/* The program could not start a command (no process: fork failed): its
 * own runtime failure, never the implementation's. */
static int not_started(const cli_spawned *r)
{
    cli_say("error: cannot start a command: %s", strerror(r->code));
    return EXIT_RUNTIME;
}

int conform_evaluate(const conform *cf, const char *command, const char *dir,
                     const char *const *actual, const char *const *expected, const char *kinds,
                     size_t n, conform_case *c)
{
    c->cls = CONFORM_PASS;
    c->area = FT_AREA_FORMATS;
    c->tap = UINT64_MAX;
    c->report = NULL;
    char out[2 * PATH_MAX], err[2 * PATH_MAX];
    snprintf(out, sizeof out, "%s/impl.stdout", dir);
    snprintf(err, sizeof err, "%s/impl.stderr", dir);
    for (size_t k = 0; k < n; k++) {
        char path[2 * PATH_MAX];
        snprintf(path, sizeof path, "%s/%s", dir, actual[k]);
        (void)unlink(path); /* what the command writes, not a stale file */
    }
    /* The expected outputs are read before the command runs: whatever it
     * writes, it cannot change what it is compared with. */
    char *etext[4] = {NULL};
    size_t elen[4] = {0};
    int ee = 0;
    for (size_t k = 0; k < n && k < 4 && ee == 0; k++)
        if ((ee = conform_read(expected[k], CLI_VERIFY_MAX_BYTES, &etext[k], &elen[k])) != 0)
            cli_say("%s: error: cannot read the expected output: %s", expected[k], strerror(ee));
    cli_spawned r;
    memset(&r, 0, sizeof r);
    if (ee == 0)
        cli_spawn(command, dir, out, err, cf->timeout, &r);
    c->seconds = r.seconds;
    size_t len = 0;
    FILE *f = ee == 0 && r.started ? open_memstream(&c->report, &len) : NULL;
    if (f == NULL) {
        c->cls = CONFORM_MISSING;
        for (size_t k = 0; k < 4; k++)
            free(etext[k]);
        return ee == 0 && !r.started ? not_started(&r) : 0;
    }
    if (!r.started || r.timed_out || !r.exited || r.code != 0) {
        char why[160];
        cli_spawned_text(&r, cf->timeout, why, sizeof why);
        c->cls = r.timed_out ? CONFORM_TIMEOUT : CONFORM_FAILED;
        fprintf(f, "FAIL the command: %s\n", why);
        stderr_tail(dir, f);
    } else {
        for (size_t k = 0; k < n && k < 4; k++)
            compare_one(dir, actual[k], expected[k], etext[k], elen[k], kinds[k], c, f);
    }
    for (size_t k = 0; k < 4; k++)
        free(etext[k]);
    if (c->cls != CONFORM_PASS)
        fprintf(f, "  the command: %s\n", command);
    fclose(f);
    return 0;
}

int conform_expected(const conform *cf, const char *dir, bool draws)
{
    char exe[PATH_MAX + 8];
    if (cli_shell_quote(cf->self, exe, sizeof exe) != 0)
        return EXIT_RUNTIME;
    char command[PATH_MAX + 128];
    snprintf(command, sizeof command,
             "%s run scene --trace frictris.csv --final-map frictris.map%s", exe,
             draws ? " --draws frictris.draws" : "");
    char out[2 * PATH_MAX], err[2 * PATH_MAX];
    snprintf(out, sizeof out, "%s/frictris.stdout", dir);
    snprintf(err, sizeof err, "%s/frictris.stderr", dir);
    cli_spawned r;
    cli_spawn(command, dir, out, err, 3600, &r);
    if (r.started && r.exited && r.code == 0)
        return 0;
    if (!r.started)
        return not_started(&r);
    char why[160], *text = NULL;
    size_t len = 0;
    cli_spawned_text(&r, 3600, why, sizeof why);
    (void)conform_read(err, 4096, &text, &len);
    cli_say("%s/scene: error: frictris itself failed on this scene (%s)%s%s", dir, why,
            text != NULL ? ": " : "", text != NULL ? text : "");
    free(text);
    return EXIT_RUNTIME;
}

int conform_add_case(conform *cf, conform_case *c)
{
    if (cf->n_cases == cf->cap_cases) {
        size_t cap = cf->cap_cases ? 2 * cf->cap_cases : 64;
        conform_case *grown = realloc(cf->cases, cap * sizeof *grown);
        if (grown == NULL) {
            cli_say("error: out of memory");
            return EXIT_RUNTIME;
        }
        cf->cases = grown;
        cf->cap_cases = cap;
    }
    cf->cases[cf->n_cases++] = *c;
    c->report = NULL;
    return 0;
}
