/* main.c - the frictris program (cli.c). */
#include "cli.h"

int main(int argc, char **argv) { return ft_cli_main(argc, argv); }
