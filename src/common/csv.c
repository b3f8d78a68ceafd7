/* csv.c - CSV fields read back (common.h; the writer is io's
 * ft_csv_write_field): RFC 4180 quoting, unquoted in place. */
#include "frictris/common.h"

size_t ft_csv_split(char *line, char **cell, size_t max)
{
    if (line == NULL || cell == NULL)
        return 0;
    size_t n = 0;
    char *r = line;
    for (;;) {
        if (n == max)
            return max + 1; /* more fields than cell holds */
        char *w = r;        /* unquoting shortens the field: write behind the reader */
        cell[n++] = w;
        if (*r == '"') {
            r++;
            for (;;) {
                if (*r == '\0')
                    return 0; /* not closed */
                if (*r == '"' && r[1] == '"') {
                    *w++ = '"';
                    r += 2;
                } else if (*r == '"') {
                    r++;
                    break;
                } else {
                    *w++ = *r++;
                }
            }
            if (*r != ',' && *r != '\0')
                return 0;
        } else {
            while (*r != ',' && *r != '\0')
                *w++ = *r++;
        }
        char end = *r;
        *w = '\0';
        if (end == '\0')
            return n;
        r++;
    }
}
