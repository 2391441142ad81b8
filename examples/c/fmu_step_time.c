/* The exported FMU's doStep timed from C, as a real-time target calls it, beside the C API's step
 * on the same scenario in the same process: loads the FMU's binary with dlopen through the
 * standard's function types (fmi3FunctionTypes.h, FMI 3.0), instantiates it from the unzipped
 * FMU, and times each period (set the force, doStep of one internal step, get the contact point's
 * height, velocity and acceleration) against the C API's period (catenary_set_contact_force,
 * catenary_step, catenary_observe) on the scenario in the FMU's resources. The two alternate in
 * blocks of 500 periods so that a shared machine's drift falls on both.
 *
 *   cc -std=c11 -D_POSIX_C_SOURCE=200809L -O2 examples/c/fmu_step_time.c -I FMI3_HEADERS \
 *      -I crates/catenary-capi/include target/release/libcatenary.a -lm -lpthread -ldl -o fmu_step_time
 *   ./fmu_step_time UNZIPPED_FMU [periods]
 *
 * (FMI3_HEADERS: the standard's headers, for example FMPy's c-code directory; tools/fmu_step_time.py
 * does all of this.) Prints one JSON object: median and p99.9 of both periods (us), and the checks
 * that both runs gave the same heights bit for bit. Exit status 0 when they did. */
#include <catenary.h>
#include "timing.h"
#include <fmi3FunctionTypes.h>

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define BLOCK 500

static double quantile(double *sorted, long n, double p) { return sorted[(long)((n - 1) * p + 0.5)]; }

/* The whole of a small text file, NUL-terminated (NULL if unreadable). */
static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc(n + 1);
    if (text && fread(text, 1, n, f) == (size_t)n) {
        text[n] = '\0';
    } else {
        free(text);
        text = NULL;
    }
    fclose(f);
    return text;
}

/* The value of attribute `name` in the XML text (a copy), or NULL. */
static char *attribute(const char *xml, const char *name) {
    char key[64];
    snprintf(key, sizeof key, " %s=\"", name);
    const char *start = strstr(xml, key);
    if (!start) return NULL;
    start += strlen(key);
    const char *end = strchr(start, '"');
    char *value = malloc(end - start + 1);
    memcpy(value, start, end - start);
    value[end - start] = '\0';
    return value;
}

static void log_message(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {
    (void)env;
    fprintf(stderr, "[FMU status %d, %s] %s\n", (int)status, category, message);
}

#define LOAD(type, name) type *name = (type *)dlsym(library, #name)

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s UNZIPPED_FMU [periods]\n", argv[0]);
        return 2;
    }
    const char *fmu = argv[1];
    long periods = argc > 2 ? atol(argv[2]) : 20000;
    periods = (periods + BLOCK - 1) / BLOCK * BLOCK;
    char path[4096];

    snprintf(path, sizeof path, "%s/modelDescription.xml", fmu);
    char *description = read_file(path);
    snprintf(path, sizeof path, "%s/resources/scenario.toml", fmu);
    char *scenario = read_file(path);
    if (!description || !scenario) {
        fprintf(stderr, "cannot read %s/modelDescription.xml or its resources/scenario.toml\n", fmu);
        return 2;
    }
    char *token = attribute(description, "instantiationToken");
    double dt = atof(attribute(description, "fixedInternalStepSize"));

    snprintf(path, sizeof path, "%s/binaries/x86_64-linux/catenary_rt.so", fmu);
    void *library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!library) {
        fprintf(stderr, "dlopen: %s\n", dlerror());
        return 2;
    }
    LOAD(fmi3InstantiateCoSimulationTYPE, fmi3InstantiateCoSimulation);
    LOAD(fmi3EnterInitializationModeTYPE, fmi3EnterInitializationMode);
    LOAD(fmi3ExitInitializationModeTYPE, fmi3ExitInitializationMode);
    LOAD(fmi3SetFloat64TYPE, fmi3SetFloat64);
    LOAD(fmi3GetFloat64TYPE, fmi3GetFloat64);
    LOAD(fmi3DoStepTYPE, fmi3DoStep);
    LOAD(fmi3TerminateTYPE, fmi3Terminate);
    LOAD(fmi3FreeInstanceTYPE, fmi3FreeInstance);

    snprintf(path, sizeof path, "%s/resources/", fmu);
    fmi3Instance instance = fmi3InstantiateCoSimulation("timed", token, path, fmi3False, fmi3False, fmi3False,
                                                        fmi3False, NULL, 0, NULL, log_message, NULL);
    if (!instance || fmi3EnterInitializationMode(instance, fmi3False, 0.0, 0.0, fmi3False, 0.0) != fmi3OK ||
        fmi3ExitInitializationMode(instance) != fmi3OK) {
        fprintf(stderr, "the FMU did not initialise\n");
        return 1;
    }
    CatenarySimulation *sim = NULL;
    if (catenary_create(scenario, &sim) != CATENARY_STATUS_OK) {
        fprintf(stderr, "catenary_create: %s\n", catenary_last_error());
        return 1;
    }

    const fmi3ValueReference force_ref[1] = {10}, output_refs[3] = {20, 21, 22};
    double *fmu_us = malloc(periods * sizeof(double)), *capi_us = malloc(periods * sizeof(double));
    long same = 0;
    double fmu_time = 0.0;
    for (long block = 0; block < periods / BLOCK; block++) {
        double fmu_heights[BLOCK], capi_heights[BLOCK];
        for (long k = 0; k < BLOCK; k++) {
            long n = block * BLOCK + k;
            double force = 100.0 + 20.0 * (n % 400 < 200 ? 1.0 : -1.0), outputs[3];
            fmi3Boolean event, terminate, early;
            fmi3Float64 last;
            double t0 = now_us();
            fmi3SetFloat64(instance, force_ref, 1, &force, 1);
            fmi3Status status = fmi3DoStep(instance, fmu_time, dt, fmi3True, &event, &terminate, &early, &last);
            fmi3GetFloat64(instance, output_refs, 3, outputs, 3);
            fmu_us[n] = now_us() - t0;
            if (status != fmi3OK) return 1;
            fmu_time = (n + 1) * dt;
            fmu_heights[k] = outputs[0];
        }
        for (long k = 0; k < BLOCK; k++) {
            long n = block * BLOCK + k;
            double force = 100.0 + 20.0 * (n % 400 < 200 ? 1.0 : -1.0);
            CatenaryOutputs out;
            double t0 = now_us();
            catenary_set_contact_force(sim, force);
            CatenaryStatus status = catenary_step(sim, 1);
            catenary_observe(sim, &out);
            capi_us[n] = now_us() - t0;
            if (status != CATENARY_STATUS_OK) return 1;
            capi_heights[k] = out.height;
        }
        for (long k = 0; k < BLOCK; k++) same += memcmp(&fmu_heights[k], &capi_heights[k], sizeof(double)) == 0;
    }
    fmi3Terminate(instance);
    fmi3FreeInstance(instance);
    catenary_free(sim);

    /* The first tenth is warm-up (caches, page faults), as in the Rust benchmarks. */
    long warm = periods / 10, n = periods - warm;
    qsort(fmu_us + warm, n, sizeof(double), compare_doubles);
    qsort(capi_us + warm, n, sizeof(double), compare_doubles);
    printf("{\"periods\": %ld, \"time_step\": %.17g, \"fmu_median_us\": %.3f, \"fmu_p999_us\": %.3f, "
           "\"capi_median_us\": %.3f, \"capi_p999_us\": %.3f, \"same_heights\": %s}\n",
           n, dt, quantile(fmu_us + warm, n, 0.5), quantile(fmu_us + warm, n, 0.999), quantile(capi_us + warm, n, 0.5),
           quantile(capi_us + warm, n, 0.999), same == periods ? "true" : "false");
    return same == periods ? 0 : 1;
}
