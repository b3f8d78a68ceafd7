/* sweepdir.c - a sweep's folder as the program handles it (sweepdir.h). */
#define _GNU_SOURCE /* renameat2 (Linux): a folder replaced atomically */
#include "sweepdir.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static ft_error parse_sweep(const char *text, size_t len, const char *file, const char *base_dir,
                            void *out, ft_diag *diag)
{
    return ft_sweep_parse(text, len, file, base_dir, out, diag);
}

int sweepdir_load(const char *path, ft_sweep **sw)
{
    return cli_parse_file(path, FT_SCENE_MAX_BYTES, NULL, parse_sweep, sw);
}

void sweepdir_run_path(const ft_sweep *sw, const char *dir, size_t i, const char *ext, char *buf,
                       size_t size)
{
    char name[1024];
    ft_sweep_name(sw, i, name, sizeof name);
    snprintf(buf, size, "%s/runs/%s.%s", dir, name, ext);
}

bool sweepdir_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The text a writer gives, in memory (malloc'ed). */
typedef ft_error (*text_writer)(const void *obj, FILE *f);

static int text_of(text_writer write, const void *obj, char **text, size_t *len)
{
    *text = NULL;
    size_t n = 0;
    FILE *f = open_memstream(text, &n);
    if (f == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    ft_error err = write(obj, f);
    if (fclose(f) != 0 || err != FT_OK) {
        free(*text);
        *text = NULL;
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    if (len != NULL)
        *len = n;
    return 0;
}

static ft_error write_index(const void *sw, FILE *f) { return ft_sweep_index_write(sw, f); }
static ft_error write_sweep(const void *sw, FILE *f) { return ft_sweep_write(sw, f); }
static ft_error write_scene(const void *sc, FILE *f) { return ft_scene_write(sc, f); }

int sweepdir_write_index(const ft_sweep *sw, const char *dir, ft_manifest_file *index)
{
    char *text;
    size_t len;
    int status = text_of(write_index, sw, &text, &len);
    if (status != 0)
        return status;
    if (index != NULL) {
        index->size = len;
        index->sum = ft_checksum(FT_CHECKSUM_INIT, text, len);
    }
    cli_output o;
    status = cli_output_open_in(&o, dir, "index.csv", "the index");
    if (status == 0) {
        fwrite(text, 1, len, o.f); /* a write error is reported when closing */
        status = cli_output_close(&o, true);
    }
    free(text);
    return status;
}

int sweepdir_canon(const ft_sweep *sw, const ft_scene *base, char **sweep_text, char **scene_text)
{
    *scene_text = NULL;
    int st = text_of(write_sweep, sw, sweep_text, NULL);
    if (st == 0 && (st = text_of(write_scene, base, scene_text, NULL)) != 0) {
        free(*sweep_text);
        *sweep_text = NULL;
    }
    return st;
}

static ft_error parse_manifest(const char *text, size_t len, const char *file, const char *base_dir,
                               void *out, ft_diag *diag)
{
    (void)base_dir;
    return ft_manifest_parse(text, len, file, out, diag);
}

int sweepdir_read_manifest(const char *dir, ft_manifest **m)
{
    *m = NULL;
    char path[PATH_MAX + 16];
    snprintf(path, sizeof path, "%s/manifest", dir);
    struct stat st;
    if (lstat(path, &st) != 0 && errno == ENOENT)
        return 0;
    return cli_parse_file(path, (size_t)1 << 30, NULL, parse_manifest, m);
}

/* The line of text (LF-ended lines) whose key (before " = ") is key[0 ..
 * klen), or NULL; *len its length. */
static const char *line_of(const char *text, const char *key, size_t klen, size_t *len)
{
    for (const char *p = text; *p;) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        if (n > klen + 2 && strncmp(p, key, klen) == 0 && strncmp(p + klen, " = ", 3) == 0) {
            *len = n;
            return p;
        }
        p += n + (nl != NULL);
    }
    return NULL;
}

/* The first key whose line differs between texts a and b, said as "(LINE
 * there, LINE now)" into buf; false if they have the same lines. */
static bool first_difference(const char *a, const char *b, char *buf, size_t size)
{
    for (int pass = 0; pass < 2; pass++) {
        const char *x = pass == 0 ? a : b, *y = pass == 0 ? b : a;
        for (const char *p = x; *p;) {
            const char *nl = strchr(p, '\n');
            size_t n = nl ? (size_t)(nl - p) : strlen(p);
            const char *eq = strstr(p, " = ");
            size_t klen = eq != NULL && eq < p + n ? (size_t)(eq - p) : n, m = 0;
            const char *q = line_of(y, p, klen, &m);
            if (q == NULL || m != n || strncmp(p, q, n) != 0) {
                char mine[300], other[300];
                snprintf(mine, sizeof mine, "%.*s", (int)(n > 200 ? 200 : n), p);
                if (q != NULL)
                    snprintf(other, sizeof other, "%.*s", (int)(m > 200 ? 200 : m), q);
                else
                    snprintf(other, sizeof other, "no %.*s", (int)(klen > 60 ? 60 : klen), p);
                snprintf(buf, size, "%s there, %s now", pass == 0 ? mine : other,
                         pass == 0 ? other : mine);
                return true;
            }
            p += n + (nl != NULL);
        }
    }
    return false;
}

int sweepdir_check_origin(const char *where, const ft_manifest *m, const char *sweep_text,
                          const char *scene_text, const char *hint)
{
    char diff[700];
    if (first_difference(ft_manifest_sweep(m), sweep_text, diff, sizeof diff)) {
        cli_say("%s: error: made from another sweep (%s)%s", where, diff, hint);
        return EXIT_INPUT;
    }
    if (first_difference(ft_manifest_scene(m), scene_text, diff, sizeof diff)) {
        cli_say("%s: error: made from another base scene (%s)%s", where, diff, hint);
        return EXIT_INPUT;
    }
    return 0;
}

int sweepdir_file_sum(const char *path, ft_manifest_file *f)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        return -1;
    struct stat st;
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        close(fd);
        errno = EISDIR;
        return -1;
    }
    f->size = 0;
    f->sum = FT_CHECKSUM_INIT;
    char buf[65536];
    for (;;) {
        ssize_t n = read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR)
            continue;
        if (n < 0) {
            int saved = errno;
            close(fd);
            errno = saved;
            return -1;
        }
        if (n == 0)
            break;
        f->size += (uint64_t)n;
        f->sum = ft_checksum(f->sum, buf, (size_t)n);
    }
    close(fd);
    return 0;
}

/* Whether the file at path matches f; why if not. */
static bool file_ok(const char *path, const char *what, const ft_manifest_file *f, char *why,
                    size_t size)
{
    ft_manifest_file now;
    if (sweepdir_file_sum(path, &now) != 0) {
        snprintf(why, size, "its %s %s", what, errno == ENOENT ? "is missing" : strerror(errno));
        return false;
    }
    if (now.size != f->size) {
        snprintf(why, size, "its %s has %llu bytes, the manifest says %llu", what,
                 (unsigned long long)now.size, (unsigned long long)f->size);
        return false;
    }
    if (now.sum != f->sum) {
        snprintf(why, size, "its %s differs from the manifest (checksum %016llx, not %016llx)",
                 what, (unsigned long long)now.sum, (unsigned long long)f->sum);
        return false;
    }
    return true;
}

bool sweepdir_run_ok(const ft_sweep *sw, const char *dir, size_t i, const ft_manifest_run *entry,
                     char *why, size_t size)
{
    why[0] = '\0';
    if (entry == NULL)
        return false;
    char path[PATH_MAX + 1100];
    sweepdir_run_path(sw, dir, i, "csv", path, sizeof path);
    if (!file_ok(path, "trace", &entry->trace, why, size))
        return false;
    if (ft_sweep_maps(sw) && !entry->has_map) {
        snprintf(why, size, "the manifest lists no map");
        return false;
    }
    sweepdir_run_path(sw, dir, i, "map", path, sizeof path);
    return !ft_sweep_maps(sw) || file_ok(path, "map", &entry->map, why, size);
}

int sweepdir_run_entry(const ft_sweep *sw, const char *dir, size_t i, ft_manifest_run *entry,
                       char *name, size_t name_size, char *why, size_t size)
{
    memset(entry, 0, sizeof *entry);
    ft_sweep_name(sw, i, name, name_size);
    entry->name = name;
    char path[PATH_MAX + 1100];
    sweepdir_run_path(sw, dir, i, "csv", path, sizeof path);
    if (sweepdir_file_sum(path, &entry->trace) != 0) {
        snprintf(why, size, "%s: %s", path, strerror(errno));
        return -1;
    }
    if (ft_sweep_maps(sw)) {
        entry->has_map = 1;
        sweepdir_run_path(sw, dir, i, "map", path, sizeof path);
        if (sweepdir_file_sum(path, &entry->map) != 0) {
            snprintf(why, size, "%s: %s", path, strerror(errno));
            return -1;
        }
    }
    return 0;
}

/* The manifest, written to f. */
static ft_error manifest_to(FILE *f, const ft_sweep *sw, const char *sweep_text,
                            const char *scene_text, ft_manifest_file index,
                            const ft_manifest_run *entry, const bool *ok)
{
    ft_error err = ft_manifest_write_head(sweep_text, scene_text, index, f);
    for (size_t i = 0; i < ft_sweep_runs(sw) && err == FT_OK; i++) {
        if (!ok[i])
            continue;
        ft_manifest_run e = entry[i];
        char name[FT_SWEEP_NAME_MAX + 1];
        ft_sweep_name(sw, i, name, sizeof name);
        e.name = name;
        err = ft_manifest_write_run(&e, f);
    }
    return err;
}

int sweepdir_write_manifest(const ft_sweep *sw, const char *dir, const char *sweep_text,
                            const char *scene_text, ft_manifest_file index,
                            const ft_manifest_run *entry, const bool *ok)
{
    cli_output o;
    int st = cli_output_open_in(&o, dir, "manifest", "the manifest");
    if (st != 0)
        return st;
    (void)manifest_to(o.f, sw, sweep_text, scene_text, index, entry, ok);
    return cli_output_close(&o, true);
}

int sweepdir_manifest_text(const ft_sweep *sw, const char *sweep_text, const char *scene_text,
                           ft_manifest_file index, const ft_manifest_run *entry, const bool *ok,
                           char **text, size_t *len)
{
    *text = NULL;
    FILE *f = open_memstream(text, len);
    ft_error err = f ? manifest_to(f, sw, sweep_text, scene_text, index, entry, ok) : FT_ERR_NOMEM;
    if (f == NULL || fclose(f) != 0 || err != FT_OK) {
        free(*text);
        *text = NULL;
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    return 0;
}

int sweepdir_append_run(const char *dir, const ft_manifest_run *entry)
{
    char path[PATH_MAX + 16], line[FT_SWEEP_NAME_MAX + 200];
    snprintf(path, sizeof path, "%s/manifest", dir);
    FILE *mem = fmemopen(line, sizeof line, "w");
    if (mem == NULL) {
        cli_say("error: out of memory");
        return EXIT_RUNTIME;
    }
    (void)ft_manifest_write_run(entry, mem);
    long n = ftell(mem);
    fclose(mem);
    int fd = open(path, O_WRONLY | O_APPEND | O_CLOEXEC);
    ssize_t w = fd >= 0 ? write(fd, line, (size_t)n) : -1;
    int saved = errno;
    if (fd >= 0 && close(fd) != 0 && w == n) {
        saved = errno;
        w = -1;
    }
    if (w != n) {
        cli_say("%s: error: write failed: %s", path, strerror(w < 0 ? saved : ENOSPC));
        return EXIT_RUNTIME;
    }
    return 0;
}

/* --------------------------------------------- folders built aside */

void sweepdir_remove_folder(const char *path)
{
    DIR *d = opendir(path);
    if (d == NULL) {
        (void)unlink(path);
        return;
    }
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char sub[PATH_MAX + 300];
        snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
        struct stat st;
        if (lstat(sub, &st) == 0 && S_ISDIR(st.st_mode)) {
            DIR *d2 = opendir(sub);
            struct dirent *e2;
            while (d2 != NULL && (e2 = readdir(d2)) != NULL) {
                char leaf[2 * PATH_MAX];
                snprintf(leaf, sizeof leaf, "%s/%s", sub, e2->d_name);
                if (strcmp(e2->d_name, ".") != 0 && strcmp(e2->d_name, "..") != 0)
                    (void)unlink(leaf);
            }
            if (d2 != NULL)
                closedir(d2);
            (void)rmdir(sub);
        } else {
            (void)unlink(sub);
        }
    }
    closedir(d);
    (void)rmdir(path);
}

int sweepdir_is_empty(const char *path)
{
    DIR *d = opendir(path);
    if (d == NULL)
        return errno == ENOENT ? -1 : 0;
    struct dirent *e;
    int empty = 1;
    while (empty && (e = readdir(d)) != NULL)
        empty = strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0;
    closedir(d);
    return empty;
}

int sweepdir_temp_folder(const char *out, char *tmp, size_t size)
{
    char dir[PATH_MAX], base[PATH_MAX];
    cli_dirname(out, dir, sizeof dir);
    const char *slash = strrchr(out, '/');
    snprintf(base, sizeof base, "%s.tmp.", slash ? slash + 1 : out);
    /* the temporaries of processes that died (their lock is ours now) */
    DIR *d = opendir(dir);
    struct dirent *e;
    while (d != NULL && (e = readdir(d)) != NULL) {
        if (strncmp(e->d_name, base, strlen(base)) == 0 && strlen(e->d_name) == strlen(base) + 6) {
            char p[2 * PATH_MAX];
            snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
            sweepdir_remove_folder(p);
        }
    }
    if (d != NULL)
        closedir(d);
    if (snprintf(tmp, size, "%s.tmp.XXXXXX", out) >= (int)size) {
        cli_say("%s: error: path too long", out);
        return EXIT_INPUT;
    }
    if (mkdtemp(tmp) == NULL) {
        int saved = errno;
        struct stat st;
        if (saved == ENOENT && stat(dir, &st) != 0)
            cli_say("%s: error: cannot create: the directory %s does not exist", out, dir);
        else
            cli_say("%s: error: cannot create a folder beside it: %s", out, strerror(saved));
        return EXIT_INPUT;
    }
    mode_t mask = umask(0);
    umask(mask);
    (void)chmod(tmp, 0777 & ~mask);
    return 0;
}

int sweepdir_install_folder(const char *tmp, const char *out)
{
    if (rename(tmp, out) == 0) /* out absent, or an empty folder */
        return 0;
    if (errno != ENOTEMPTY && errno != EEXIST) {
        cli_say("%s: error: cannot rename the finished folder into place: %s", out,
                strerror(errno));
        sweepdir_remove_folder(tmp);
        return EXIT_RUNTIME;
    }
    /* out holds an earlier result: swapped whole, then removed */
    if (renameat2(AT_FDCWD, tmp, AT_FDCWD, out, RENAME_EXCHANGE) == 0) {
        sweepdir_remove_folder(tmp);
        return 0;
    }
    char old[PATH_MAX + 32];
    snprintf(old, sizeof old, "%s.tmp.XXXXXX", out);
    int fd = mkstemp(old); /* a name the next attempt removes */
    if (fd >= 0) {
        close(fd);
        unlink(old);
    }
    if (fd < 0 || rename(out, old) != 0 || rename(tmp, out) != 0) {
        cli_say("%s: error: cannot rename the finished folder into place: %s", out,
                strerror(errno));
        sweepdir_remove_folder(tmp);
        return EXIT_RUNTIME;
    }
    sweepdir_remove_folder(old);
    return 0;
}
