/* fuzz_map.c - the map reader (spec/FORMATS.md section 2) on any bytes.
 *
 * Properties: never crashes, leaks or reads out of bounds; a refusal has a
 * code and a message; an accepted map satisfies R1-R3 (one grain per site
 * on sites, list and map in agreement, the exclusion rule); read -> write
 * -> read is the identity, and writing twice gives the same text. */
#include "fuzz_data_producer.h"

#include <stdlib.h>
#include <string.h>

static ft_error map_writer(const void *cfg, FILE *out) { return ft_map_write(cfg, out); }
static char *write_map(const ft_config *cfg, size_t *len)
{
    return fuzz_written(map_writer, cfg, len);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    ft_config *cfg = NULL;
    ft_diag diag;
    ft_error err = ft_map_parse((const char *)data, size, "fuzz.map", &cfg, &diag);
    if (err != FT_OK) {
        FUZZ_ASSERT(cfg == NULL && diag.code == err && diag.text[0] != '\0', "refusal");
        FUZZ_ASSERT(err != FT_ERR_NOMEM && err != FT_ERR_IO, "a refusal is an input error");
        return 0;
    }
    const char *why = NULL;
    FUZZ_ASSERT(ft_config_check(cfg, &why) == FT_OK, "%s", why);
    size_t len1 = 0, len2 = 0;
    char *text1 = write_map(cfg, &len1);
    ft_config *back = NULL;
    err = ft_map_parse(text1, len1, "written", &back, &diag);
    FUZZ_ASSERT(err == FT_OK, "the written map is refused: %s", diag.text);
    FUZZ_ASSERT(ft_config_equal(cfg, back), "read(write(map)) differs");
    char *text2 = write_map(back, &len2);
    FUZZ_ASSERT(len1 == len2 && memcmp(text1, text2, len1) == 0, "write is not stable");
    free(text1);
    free(text2);
    ft_config_free(back);
    ft_config_free(cfg);
    return 0;
}
