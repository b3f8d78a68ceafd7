/* fuzz_checkpoint.c - the checkpoint reader (spec/FORMATS.md section 11) on
 * any bytes, behind its checksum.
 *
 * A checksum line would stop almost every mutation at the first check, so
 * an input that does not end with one is given the right one: the fuzzer
 * explores every field's reader, the embedded scene and map.  Properties:
 * never crashes, leaks or reads out of bounds; a refusal has a code and a
 * message and is an input error; an accepted checkpoint's last observation
 * counts its map's grains, and read -> write -> read gives the same bytes. */
#include "fuzz_data_producer.h"

#include <inttypes.h>
#include <stdlib.h>
#include <string.h>

static ft_error checkpoint_writer(const void *c, FILE *out) { return ft_checkpoint_write(c, out); }
static char *write_checkpoint(const ft_checkpoint *c, size_t *len)
{
    return fuzz_written(checkpoint_writer, c, len);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    /* the bytes, and their checksum line unless they end with one */
    char *text = malloc(size + 32);
    FUZZ_ASSERT(text != NULL, "malloc");
    memcpy(text, data, size);
    size_t len = size;
    if (size < 21 || memcmp(text + size - 21, "sum ", 4) != 0 || text[size - 1] != '\n' ||
        (size > 21 && text[size - 22] != '\n')) {
        uint64_t h = ft_checksum(FT_CHECKSUM_INIT, text, size);
        len += (size_t)snprintf(text + size, 32, "sum %016" PRIx64 "\n", h);
    }
    ft_checkpoint c;
    ft_checkpoint_init(&c);
    ft_diag diag;
    ft_error err = ft_checkpoint_parse(text, len, "fuzz.ckpt", &c, &diag);
    if (err != FT_OK) {
        FUZZ_ASSERT(diag.code == err && diag.text[0] != '\0', "refusal");
        FUZZ_ASSERT(err != FT_ERR_NOMEM && err != FT_ERR_IO, "a refusal is an input error");
    } else {
        FUZZ_ASSERT(c.cfg != NULL && c.scene_text != NULL, "accepted without its map or scene");
        FUZZ_ASSERT(c.last.N == ft_config_grain_count(c.cfg), "N is not the map's");
        size_t len1 = 0, len2 = 0;
        char *text1 = write_checkpoint(&c, &len1);
        ft_checkpoint back;
        ft_checkpoint_init(&back);
        err = ft_checkpoint_parse(text1, len1, "written", &back, &diag);
        FUZZ_ASSERT(err == FT_OK, "the written checkpoint is refused: %s", diag.text);
        char *text2 = write_checkpoint(&back, &len2);
        FUZZ_ASSERT(len1 == len2 && memcmp(text1, text2, len1) == 0, "write is not stable");
        free(text1);
        free(text2);
        ft_checkpoint_clear(&back);
    }
    ft_checkpoint_clear(&c);
    free(text);
    return 0;
}
