/* The seed paper's real-time case through the C API: build the moving-frame model from a built-in
 * scenario, drive it with a force, read the contact point, snapshot and restore its state (the
 * continuation repeats bit for bit), time the step, and show an error message.
 *
 *   cc examples/c/paper_case.c -I crates/catenary-capi/include target/release/libcatenary.a -lm -lpthread -ldl -o paper_case
 *   ./paper_case [steps]
 *
 * Prints one JSON object on stdout. Exit status 0 when every check held. */
#include <catenary.h>
#include "timing.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* pi to double precision (M_PI is not ISO C). */
static const double PI = 3.14159265358979323846;

static int check(CatenaryStatus status, const char *what) {
    if (status != CATENARY_STATUS_OK) {
        fprintf(stderr, "%s failed (status %d): %s\n", what, (int)status, catenary_last_error());
        return 0;
    }
    return 1;
}

int main(int argc, char **argv) {
    long steps = argc > 1 ? atol(argv[1]) : 2000;
    const char *toml = NULL;
    CatenarySimulation *sim = NULL;
    if (!check(catenary_builtin_scenario("paper-linear", &toml), "catenary_builtin_scenario")) return 1;
    if (!check(catenary_create(toml, &sim), "catenary_create")) return 1;
    double dt = catenary_time_step(sim);

    /* A force varying with time, set before every step: the rig's input. */
    CatenaryOutputs out;
    double *heights = malloc(sizeof(double) * steps);
    double *times = malloc(sizeof(double) * steps);
    CatenaryState *half = NULL;
    for (long k = 0; k < steps; k++) {
        if (k == steps / 2 && !check(catenary_snapshot(sim, &half), "catenary_snapshot")) return 1;
        double force = 100.0 + 10.0 * sin(2.0 * PI * 2.0 * k * dt);
        double t0 = now_us();
        if (!check(catenary_set_contact_force(sim, force), "catenary_set_contact_force")) return 1;
        if (!check(catenary_step(sim, 1), "catenary_step")) return 1;
        if (!check(catenary_observe(sim, &out), "catenary_observe")) return 1;
        times[k] = now_us() - t0;
        heights[k] = out.height;
    }

    /* Back to the middle through the byte encoding, and on again: the same heights, bit for bit. */
    size_t length = 0;
    CatenaryStatus sized = catenary_state_to_bytes(half, NULL, 0, &length);
    unsigned char *bytes = malloc(length);
    CatenaryState *decoded = NULL;
    if (sized != CATENARY_STATUS_BUFFER_TOO_SMALL || !check(catenary_state_to_bytes(half, bytes, length, &length), "to_bytes") ||
        !check(catenary_state_from_bytes(bytes, length, &decoded), "from_bytes") ||
        !check(catenary_restore(sim, decoded), "catenary_restore"))
        return 1;
    int identical = catenary_step_index(sim) == (uint64_t)(steps / 2);
    for (long k = steps / 2; k < steps; k++) {
        double force = 100.0 + 10.0 * sin(2.0 * PI * 2.0 * k * dt);
        catenary_set_contact_force(sim, force);
        if (!check(catenary_step(sim, 1), "catenary_step") || !check(catenary_observe(sim, &out), "observe")) return 1;
        identical &= memcmp(&out.height, &heights[k], sizeof(double)) == 0;
    }

    /* Errors come back as codes with the scenario's named message. */
    CatenarySimulation *bad = NULL;
    CatenaryStatus refused = catenary_create("[catenary]\nspan_length = -60.0\n", &bad);
    const char *message = catenary_last_error();
    int named = refused == CATENARY_STATUS_SCENARIO_ERROR && bad == NULL && strstr(message, "catenary") != NULL;
    int nan_refused = catenary_set_contact_force(sim, NAN) == CATENARY_STATUS_INVALID_ARGUMENT;

    qsort(times, steps, sizeof(double), compare_doubles);
    uint64_t bits;
    memcpy(&bits, &heights[steps - 1], sizeof bits);
    printf("{\"steps\": %ld, \"time_step_s\": %g, \"final_height_m\": %.17g, \"final_height_bits\": \"%016llx\", "
           "\"restored_bit_identical\": %s, "
           "\"scenario_error_named\": %s, \"nan_refused\": %s, \"step_median_us\": %.2f, \"step_p999_us\": %.2f}\n",
           steps, dt, heights[steps - 1], (unsigned long long)bits, identical ? "true" : "false", named ? "true" : "false",
           nan_refused ? "true" : "false", times[steps / 2], times[(long)((steps - 1) * 0.999)]);
    catenary_state_free(half);
    catenary_state_free(decoded);
    catenary_free(sim);
    free(bytes);
    free(heights);
    free(times);
    return identical && named && nan_refused ? 0 : 1;
}
