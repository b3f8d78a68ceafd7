/* main.c - the frictris program. */
#include "cli.h"

#include <gsl/gsl_errno.h>

int main(int argc, char **argv)
{
    /* The library never calls GSL in a way that fails, but GSL's default
     * handler aborts: a program must never abort on a user's input. */
    gsl_set_error_handler_off();
    return ft_cli_main(argc, argv);
}
