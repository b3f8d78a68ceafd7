/* checkpoint.c - a run's checkpoints as the program handles them
 * (spec/FORMATS.md section 11): read and checked before a resume, the
 * scene compared, written atomically (temporary, fsync, rename, fsync of
 * the folder).  The run loop that writes them is cmd_run.c's. */
#include "util.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static ft_error parse_checkpoint(const char *text, size_t len, const char *file,
                                 const char *base_dir, void *out, ft_diag *diag)
{
    (void)base_dir; /* a checkpoint's scene keeps its map path as it was run */
    return ft_checkpoint_parse(text, len, file, out, diag);
}

/* The major version of a "MAJOR.MINOR.PATCH" string. */
static long major_of(const char *version) { return strtol(version, NULL, 10); }

int cli_checkpoint_load(const char *path, const ft_diag *ref, ft_checkpoint *c)
{
    ft_checkpoint_init(c);
    int st = cli_parse_file(path, FT_CHECKPOINT_MAX_BYTES, ref, parse_checkpoint, c);
    if (st != 0)
        return st;
    /* Within a major version of spec/MODEL.md no scene's results change
     * (its change log): a checkpoint of another major version would go on
     * by other rules. */
    if (major_of(c->spec) != major_of(FT_SPEC_VERSION)) {
        cli_say("%s:3:6: error: written by frictris %s for spec/MODEL.md %s; this frictris (%s) "
                "implements spec/MODEL.md %s, whose rules differ: resume it with frictris %s",
                path, c->program, c->spec, FT_VERSION, FT_SPEC_VERSION, c->program);
        return EXIT_INPUT;
    }
    return 0;
}

int cli_checkpoint_scene(const ft_checkpoint *c, const char *path, const ft_scene *given)
{
    /* R14: the engine is not part of the result, so it is not compared */
    ft_scene a, b;
    ft_scene_init(&a);
    ft_scene_init(&b);
    int st = ft_scene_copy(&a, &c->scene) == FT_OK && ft_scene_copy(&b, given) == FT_OK
                 ? 0
                 : EXIT_RUNTIME;
    a.params.engine = b.params.engine = FT_ENGINE_REF;
    /* init = map: the map is not read again (the checkpoint holds the
     * configuration), so neither its path's spelling nor the box a scene
     * file may leave to the map is compared */
    if (st == 0 && a.params.init == FT_INIT_MAP && b.params.init == FT_INIT_MAP) {
        b.params.width = a.params.width;
        b.params.height = a.params.height;
        if (ft_scene_set_map(&b, a.init_map) != FT_OK)
            st = EXIT_RUNTIME;
    }
    char *ta = NULL, *tb = NULL, diff[700];
    if (st == 0)
        st = cli_scene_text(&a, &ta);
    if (st == 0)
        st = cli_scene_text(&b, &tb);
    if (st == EXIT_RUNTIME)
        cli_say("error: out of memory");
    if (st == 0 && cli_text_difference(ta, tb, diff, sizeof diff)) {
        cli_say("%s: error: the scene is not the checkpoint's (%s): resume with the scene it "
                "was written for (its engine may differ)",
                path, diff);
        st = EXIT_INPUT;
    }
    free(ta);
    free(tb);
    ft_scene_clear(&a);
    ft_scene_clear(&b);
    return st;
}

/* The first n bytes of a trace as prefix_sum reads them: their checksum,
 * their first and last lines (without their LF, each cut to the first
 * FT_TRACE_LINE_MAX bytes), how many lines they hold (the last one counted
 * though it lacks its LF) and whether they end with an LF. */
typedef struct trace_prefix {
    uint64_t sum, lines;
    char first[FT_TRACE_LINE_MAX + 1], last[FT_TRACE_LINE_MAX + 1];
    bool ends_lf;
    size_t commas;       /* the header's: every line has as many */
    uint64_t bad;        /* the first line that is not a tap's line (0: none) */
    const char *bad_why; /* what is wrong with it */
} trace_prefix;

/* Whether line (its length n, or more than FT_TRACE_LINE_MAX bytes) can be
 * tap t's line of section 3: printable ASCII only, t first, as many fields
 * as the header.  NULL, or what is wrong. */
static const char *tap_line_fault(const char *line, size_t n, uint64_t t, size_t commas)
{
    if (n > FT_TRACE_LINE_MAX)
        return "longer than a line of a trace can be";
    size_t c = 0;
    for (size_t k = 0; k < n; k++) {
        if ((unsigned char)line[k] < 0x20 || (unsigned char)line[k] > 0x7e)
            return "with a byte that is not printable ASCII";
        c += line[k] == ',';
    }
    char want[24];
    int w = snprintf(want, sizeof want, "%llu", (unsigned long long)t);
    if (n < (size_t)w || memcmp(line, want, (size_t)w) != 0 || (n > (size_t)w && line[w] != ','))
        return "whose first field is not its t (one line per tap, from t = 0)";
    return c != commas ? "with another number of fields than the header" : NULL;
}

/* The line just ended at an LF (used its length, more when cut): the
 * header's fields counted, a tap's line checked. */
static void prefix_line_end(trace_prefix *p, size_t used)
{
    size_t kept = used < FT_TRACE_LINE_MAX ? used : FT_TRACE_LINE_MAX; /* in last */
    if (p->lines == 1) {
        memcpy(p->first, p->last, kept);
        p->first[kept] = '\0'; /* a header cut is refused as not the header */
        p->commas = 0;
        for (size_t k = 0; k < kept; k++)
            p->commas += p->last[k] == ',';
    } else if (p->bad == 0 &&
               (p->bad_why = tap_line_fault(p->last, used, p->lines - 2, p->commas)) != NULL) {
        p->bad = p->lines;
    }
}

/* Reads the first n bytes of the file fd into *p: 0, or -1 when the file
 * has fewer (errno 0) or cannot be read. */
static int prefix_sum(int fd, uint64_t n, trace_prefix *p)
{
    static char buf[1 << 16];
    p->sum = FT_CHECKSUM_INIT;
    p->lines = 1;
    p->ends_lf = false;
    p->first[0] = p->last[0] = '\0';
    p->bad = 0;
    p->bad_why = NULL;
    uint64_t done = 0;
    size_t used = 0; /* bytes of the line under way kept in last */
    while (done < n) {
        size_t want = n - done < sizeof buf ? (size_t)(n - done) : sizeof buf;
        ssize_t got = read(fd, buf, want);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0) {
            if (got == 0)
                errno = 0;
            return -1;
        }
        p->sum = ft_checksum(p->sum, buf, (size_t)got);
        for (ssize_t k = 0; k < got; k++) { /* the last complete line */
            if (buf[k] == '\n')
                prefix_line_end(p, used);
            if (buf[k] == '\n' && done + (uint64_t)k + 1 < n) {
                used = 0;
                p->lines++;
            } else if (buf[k] != '\n' && used + 1 < sizeof p->last) {
                p->last[used++] = buf[k];
            } else if (buf[k] != '\n') {
                used = sizeof p->last; /* too long: cut, and refused as such */
                continue;
            }
            p->last[used < sizeof p->last ? used : sizeof p->last - 1] = '\0';
        }
        done += (uint64_t)got;
        p->ends_lf = buf[got - 1] == '\n';
    }
    return 0;
}

/* The bytes a checkpoint continues are a trace of taps 0 to T as section 3
 * writes it (FORMATS.md section 11, rule 10): whole lines, the header of
 * the scene's record first, T + 2 lines in all.  0, or EXIT_INPUT after
 * the message. */
static int trace_shape(const char *path, const ft_checkpoint *from, const trace_prefix *p)
{
    char header[FT_TRACE_LINE_MAX];
    size_t hlen = ft_trace_format_header(from->record, header) - 1;
    unsigned long long bytes = (unsigned long long)from->trace_bytes;
    if (!p->ends_lf) {
        cli_say("%s:%llu:%zu: error: the checkpoint's %llu bytes of the trace end inside a line "
                "(no LF after it): the checkpoint does not describe its trace",
                path, (unsigned long long)p->lines, strlen(p->last) + 1, bytes);
        return EXIT_INPUT;
    }
    if (strlen(p->first) != hlen || memcmp(p->first, header, hlen) != 0) {
        cli_say("%s:1:1: error: the checkpoint's %llu bytes of the trace start with the line "
                "'%.24s', not the header '%.*s' of its scene's record: the checkpoint does not "
                "describe its trace",
                path, bytes, p->first, (int)hlen, header);
        return EXIT_INPUT;
    }
    if (p->bad != 0) {
        cli_say("%s:%llu:1: error: the checkpoint's %llu bytes of the trace hold a line that is "
                "not tap %llu's, %s: the checkpoint does not describe its trace",
                path, (unsigned long long)p->bad, bytes, (unsigned long long)p->bad - 2,
                p->bad_why);
        return EXIT_INPUT;
    }
    if (p->lines != from->last.t + 2) {
        cli_say("%s:%llu:1: error: the checkpoint's %llu bytes of the trace hold %llu lines, not "
                "the %llu of the header and taps 0 to %llu: the checkpoint does not describe its "
                "trace",
                path, (unsigned long long)p->lines, bytes, (unsigned long long)p->lines,
                (unsigned long long)from->last.t + 2, (unsigned long long)from->last.t);
        return EXIT_INPUT;
    }
    return 0;
}

/* A resumed trace: the bytes the checkpoint continues, checked (their
 * checksum, whole lines, the header first, their last line the
 * checkpoint's last observation field by field, one line a tap;
 * FORMATS.md section 11). */
static int trace_continue(int fd, const char *path, const ft_checkpoint *from)
{
    struct stat st;
    static trace_prefix p;
    if (fstat(fd, &st) != 0 || prefix_sum(fd, from->trace_bytes, &p) != 0) {
        if (errno != 0) {
            cli_say("%s: error: cannot read: %s", path, strerror(errno));
            return EXIT_INPUT;
        }
        cli_say("%s: error: the trace has %llu bytes, fewer than the %llu its checkpoint "
                "continues: not the trace of this checkpoint",
                path, (unsigned long long)st.st_size, (unsigned long long)from->trace_bytes);
        return EXIT_INPUT;
    }
    if (p.sum != from->trace_sum) {
        cli_say("%s: error: not the trace this checkpoint continues: its first %llu bytes "
                "have the checksum %016llx, the checkpoint's trace %016llx",
                path, (unsigned long long)from->trace_bytes, (unsigned long long)p.sum,
                (unsigned long long)from->trace_sum);
        return EXIT_INPUT;
    }
    ft_diag d; /* the line field by field (an earlier tap's, or edited, is refused) */
    if (ft_trace_line_check(from->record, &from->last, p.last, strlen(p.last), &d) != FT_OK) {
        cli_say("%s:%llu:%zu: error: the checkpoint's %llu bytes of the trace end with %s: the "
                "checkpoint does not describe its trace",
                path, (unsigned long long)p.lines, d.column, (unsigned long long)from->trace_bytes,
                d.text);
        return EXIT_INPUT;
    }
    return trace_shape(path, from, &p); /* cut when the run goes on (cli_trace_begin), not before */
}

/* The trace of a checkpointed run is a regular file (or absent): not a
 * descriptor, a device or a pipe, which cannot be cut back. */
static int trace_is_regular(const char *path)
{
    struct stat st;
    if (cli_descriptor_of(path) >= 0 || (stat(path, &st) == 0 && !S_ISREG(st.st_mode))) {
        cli_say("%s: error: not a regular file: a checkpointed run writes its trace in place, "
                "to be continued",
                path);
        return EXIT_INPUT;
    }
    return 0;
}

/* The lock of the trace: the file it is (a link's target, a hard link's
 * inode), created if a new run's is absent, never the checkpoint's lock
 * file. */
static int lock_trace(cli_run_lock *rl, const char *trace, bool create, const cli_lock_use *use)
{
    char target[PATH_MAX];
    int st = trace_is_regular(trace);
    if (st == 0)
        st = cli_output_target(trace, target, sizeof target);
    const char *file = st == 0 && target[0] != '\0' ? target : trace;
    struct stat a, b;
    if (st == 0 && stat(file, &a) == 0 && fstat(rl->ckpt.fd, &b) == 0 && a.st_dev == b.st_dev &&
        a.st_ino == b.st_ino)
        return cli_usage_error("--trace %s and the checkpoint's lock %s are the same file: one "
                               "would be lost",
                               trace, rl->ckpt.path);
    return st != 0 ? st : cli_lock_in_place(&rl->trace, file, create, use);
}

int cli_run_lock_take(cli_run_lock *rl, const char *ckpt, const char *resumed, const char *trace)
{
    static const char hint[] = "wait for its run to end, or stop it first";
    rl->ckpt.fd = rl->from.fd = rl->trace.fd = -1;
    char path[PATH_MAX + 8], real[2][PATH_MAX];
    /* a checkpoint named by a symbolic link is locked beside the file it
     * reaches (as its output is written there), so that every name of it
     * takes one lock (FORMATS.md section 6, "Locks") */
    const char *names[2] = {ckpt, resumed};
    for (int k = 0; k < 2; k++) {
        struct stat ls;
        if (names[k] != NULL && lstat(names[k], &ls) == 0 && S_ISLNK(ls.st_mode) &&
            realpath(names[k], real[k]) != NULL)
            names[k] = real[k];
    }
    const char *const files[2] = {
        names[0], names[1] != NULL && strcmp(names[1], names[0]) != 0 ? names[1] : NULL};
    const char *const shown[2] = {ckpt, resumed};
    cli_lock *const locks[2] = {&rl->ckpt, &rl->from};
    int st = 0;
    for (int k = 0; k < 2 && st == 0 && files[k] != NULL; k++) {
        const cli_lock_use use = {shown[k], "checkpoint", hint};
        snprintf(path, sizeof path, "%s.lock", files[k]);
        st = cli_path_check(path, "a checkpoint's lock");
        if (st == 0) /* exclusive for the checkpoint written, shared for one only read */
            st = cli_lock_take(locks[k], path, k == 0, false, &use);
    }
    const cli_lock_use use = {trace, "trace", hint};
    if (st == 0 && trace != NULL && strcmp(trace, "-") != 0)
        st = lock_trace(rl, trace, resumed == NULL, &use);
    if (st != 0)
        cli_run_lock_release(rl);
    return st;
}

void cli_run_lock_release(cli_run_lock *rl)
{
    cli_lock_release(&rl->trace);
    cli_lock_release(&rl->from);
    cli_lock_release(&rl->ckpt);
}

int cli_trace_in_place(cli_output *o, const cli_lock *lock, const char *path,
                       const ft_checkpoint *from, uint64_t *bytes, uint64_t *sum)
{
    memset(o, 0, sizeof *o);
    if (lock->fd < 0) { /* a resume's, absent (a new run's is created by its lock) */
        struct stat st;
        int saved = stat(path, &st) == 0 ? ENOENT : errno;
        cli_say("%s: error: cannot read: %s (the trace its checkpoint continues, %llu bytes)", path,
                strerror(saved), from != NULL ? (unsigned long long)from->trace_bytes : 0ull);
        return EXIT_INPUT;
    }
    int fd = dup(lock->fd); /* the stream's; the lock keeps its own */
    int st_cont = fd >= 0 && from != NULL ? trace_continue(fd, path, from) : 0;
    o->f = fd >= 0 && st_cont == 0 ? fdopen(fd, "wb") : NULL;
    if (o->f == NULL) {
        int saved = errno;
        if (fd >= 0)
            close(fd);
        if (st_cont != 0)
            return st_cont;
        cli_say("%s: error: cannot write: %s", path, strerror(saved));
        return EXIT_RUNTIME;
    }
    snprintf(o->path_copy, sizeof o->path_copy, "%s", path);
    o->path = o->path_copy;
    *bytes = from != NULL ? from->trace_bytes : 0;
    *sum = from != NULL ? from->trace_sum : FT_CHECKSUM_INIT;
    return 0;
}

int cli_trace_begin(cli_output *o, cli_lock *lock, uint64_t bytes)
{
    if (fflush(o->f) != 0 || ftruncate(fileno(o->f), (off_t)bytes) != 0 ||
        fseeko(o->f, (off_t)bytes, SEEK_SET) != 0) {
        int saved = errno;
        if (bytes == 0)
            cli_say("%s: error: cannot empty the trace: %s", o->path, strerror(saved));
        else
            cli_say("%s: error: cannot cut the trace to its checkpoint's %llu bytes: %s", o->path,
                    (unsigned long long)bytes, strerror(saved));
        return EXIT_RUNTIME;
    }
    cli_lock_keep(lock); /* the run's trace now, whatever happens to the run */
    return 0;
}
