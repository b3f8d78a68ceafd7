/* fuzz_data_producer.c - see fuzz_data_producer.h. */
#include "fuzz_data_producer.h"

#include <stdlib.h>

static uint64_t take(fdp *p, size_t bytes)
{
    uint64_t v = 0;
    for (size_t i = 0; i < bytes && p->size > 0; i++) {
        v = (v << 8) | p->data[0];
        p->data++;
        p->size--;
    }
    return v;
}

uint32_t fdp_u32(fdp *p, uint32_t min, uint32_t max)
{
    uint64_t range = (uint64_t)max - min;
    if (range == 0)
        return min;
    size_t bytes = range < 0x100 ? 1 : range < 0x10000 ? 2 : range < 0x1000000 ? 3 : 4;
    return (uint32_t)(min + take(p, bytes) % (range + 1));
}

double fdp_unit(fdp *p) { return (double)(take(p, 7) & ((1ull << 53) - 1)) * 0x1p-53; }

bool fdp_bool(fdp *p) { return take(p, 1) & 1; }

double fdp_pick(fdp *p, const double *values, size_t n)
{
    return values[fdp_u32(p, 0, (uint32_t)(n - 1))];
}

size_t fdp_remaining(const fdp *p) { return p->size; }

ft_config *fdp_config(fdp *p, int32_t L, int32_t H)
{
    ft_config *cfg = NULL;
    if (ft_config_new(L, H, &cfg) != FT_OK)
        abort();
    for (int32_t y = 0; y < H; y++)
        for (int32_t x = y & 1; x <= 2 * L - 2; x += 2) {
            uint32_t c = fdp_u32(p, 0, 2);
            if (c != 0)
                (void)ft_config_place(cfg, x, y, c == 1 ? FT_A : FT_B);
        }
    ft_config_renumber(cfg);
    return cfg;
}

char *fuzz_written(fuzz_writer write, const void *obj, size_t *len)
{
    char *text = NULL;
    FILE *f = open_memstream(&text, len);
    FUZZ_ASSERT(f != NULL, "open_memstream");
    FUZZ_ASSERT(write(obj, f) == FT_OK, "write");
    fclose(f);
    return text;
}
