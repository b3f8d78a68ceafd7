/* consumer.c - a program that uses the model library alone, as another
 * project would (tests/install.sh builds it three ways against an installed
 * frictris: CMake's find_package, pkg-config, plain cc -lfrictris_model -lm).
 *
 *   consumer [ref|fast]
 *
 * It runs the default scene of spec/MODEL.md (the parameters' defaults) with
 * the engine named (ref by default) and prints its trace as FORMATS.md
 * section 3 writes it, which must equal `frictris run`'s byte for byte.  It
 * includes only the installed model header and links only
 * libfrictris_model and libm. */
#include <frictris/model.h>
#include <frictris/version.h>

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

/* One trace line: t, then the recorded observables ("%.17g"; N as an
 * integer), in the order of ft_obs_name. */
static void print_line(const ft_obs *o, unsigned record)
{
    double v[4] = {o->rho, o->mu, o->R, o->phi};
    printf("%" PRIu64, o->t);
    for (int k = 0; k < 4; k++)
        if (record & (1u << k))
            printf(",%.17g", v[k]);
    if (record & FT_REC_N)
        printf(",%zu", o->N);
    putchar('\n');
}

int main(int argc, char **argv)
{
    if (strcmp(ft_version(), FT_VERSION) != 0) {
        fprintf(stderr, "consumer: header %s, library %s\n", FT_VERSION, ft_version());
        return 1;
    }
    ft_params p;
    ft_params_init(&p);
    if (argc > 1 && strcmp(argv[1], "fast") == 0)
        p.engine = FT_ENGINE_FAST;
    ft_sim *sim = NULL;
    ft_error err = ft_sim_new(&p, NULL, NULL, &sim);
    if (err != FT_OK) {
        fprintf(stderr, "consumer: %s\n", ft_error_message(err));
        return 1;
    }
    fputs("t", stdout);
    for (size_t k = 0; k < FT_OBS_COUNT; k++)
        if (p.record & (1u << k))
            printf(",%s", ft_obs_name(k));
    putchar('\n');
    print_line(ft_sim_observe(sim), p.record);
    for (uint64_t t = 0; t < p.taps; t++) {
        ft_sim_tap(sim);
        print_line(ft_sim_observe(sim), p.record);
    }
    ft_sim_free(sim);
    return fflush(stdout) == 0 && !ferror(stdout) ? 0 : 1;
}
