/* buffer.c - the release of buffers the libraries return (common.h): one
 * function, so that a caller never has to know which allocator made them. */
#include "frictris/common.h"

#include <stdlib.h>

void ft_buffer_free(void *buffer) { free(buffer); }
