/*
 * native_host.c - a co-simulation host with no Python in it: it dlopens FMI 2.0 co-simulation FMUs, wires
 * them as a plan file says and runs them with cosim's Gauss-Seidel scheme (cosim/master.py): at each
 * communication point t_k = t0 + k h every FMU with inputs, in plan order, gets its inputs from the present
 * outputs, steps and is read; the FMUs without inputs (the road) go last, so everyone samples them at the
 * step start.  Initialization follows cosim too: setupExperiment (stop time defined), values,
 * enterInitializationMode for all, then per FMU in stepping order: inputs, exitInitializationMode, read.
 *
 *     native_host PLAN    -> prints one line per communication point: t and the recorded values (%.17g)
 *
 * PLAN, one directive per line (names are FMU names, vr value references):
 *     fmu NAME LIBRARY GUID [URI]      a component (binaries/linux64/<id>.so of the unpacked FMU); URI is the
 *                                      fmuResourceLocation (default file:///nonexistent: a C model reads none)
 *     real NAME VR VALUE | int NAME VR VALUE     a value set before initialization
 *     link TO VR_IN FROM VR_OUT        a connection (Real)
 *     record NAME VR                   a Real output to print
 *     run T0 H N
 *     time                             also print the wall time per communication step to stderr
 * C99, POSIX dlopen and clock_gettime; compiled by tests/support/native.py (compile_host) and
 * benchmarks/bench_native.py.  It runs pythonfmu FMUs too (URI = their resources folder): their guard
 * loads libpython, the host links none.
 */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fmi2Functions.h"

#define MAX_FMUS 8
#define MAX_LINKS 128
#define MAX_VALUES 64
#define MAX_RECORD 32

typedef struct {
    char name[64];
    void *lib;
    fmi2Component c;
    fmi2InstantiateTYPE *instantiate;
    fmi2FreeInstanceTYPE *free_instance;
    fmi2SetupExperimentTYPE *setup;
    fmi2EnterInitializationModeTYPE *enter;
    fmi2ExitInitializationModeTYPE *exit_init;
    fmi2TerminateTYPE *terminate;
    fmi2GetRealTYPE *get_real;
    fmi2SetRealTYPE *set_real;
    fmi2SetIntegerTYPE *set_integer;
    fmi2DoStepTYPE *do_step;
    int n_links; /* inputs of this FMU */
} Fmu;

typedef struct {
    int to, from;
    fmi2ValueReference vr_in, vr_out;
} Link;

static Fmu fmus[MAX_FMUS];
static int n_fmus;
static Link links[MAX_LINKS];
static int n_links;

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category,
                   fmi2String message, ...) {
    (void)env;
    (void)category;
    fprintf(stderr, "[%s status %d] %s\n", name, (int)status, message);
}

static void die(const char *what, const char *detail) {
    fprintf(stderr, "native_host: %s: %s\n", what, detail);
    exit(2);
}

static int find(const char *name) {
    int i;
    for (i = 0; i < n_fmus; i++)
        if (strcmp(fmus[i].name, name) == 0) return i;
    die("unknown FMU in plan", name);
    return -1;
}

static void *sym(Fmu *f, const char *s) {
    void *p = dlsym(f->lib, s);
    if (p == NULL) die("missing symbol", s);
    return p;
}

static void check(fmi2Status st, const Fmu *f, const char *what) {
    if (st > fmi2Warning) {
        fprintf(stderr, "native_host: %s of %s returned %d\n", what, f->name, (int)st);
        exit(1);
    }
}

/* inputs of FMU i from the present outputs of its sources */
static void exchange(int i) {
    int k;
    for (k = 0; k < n_links; k++) {
        double x;
        if (links[k].to != i) continue;
        check(fmus[links[k].from].get_real(fmus[links[k].from].c, &links[k].vr_out, 1, &x), &fmus[links[k].from],
              "fmi2GetReal");
        check(fmus[i].set_real(fmus[i].c, &links[k].vr_in, 1, &x), &fmus[i], "fmi2SetReal");
    }
}

int main(int argc, char **argv) {
    static fmi2CallbackFunctions cb = {logger, calloc, free, NULL, NULL};
    char line[4096], a[1024], b[1024], c[1024], d[1024];
    int rec_fmu[MAX_RECORD], n_rec = 0, order[MAX_FMUS], n_order = 0, i, k;
    fmi2ValueReference rec_vr[MAX_RECORD];
    struct {
        int fmu, is_int;
        fmi2ValueReference vr;
        double value;
    } values[MAX_VALUES];
    int n_values = 0;
    double t0 = 0.0, h = 1e-3;
    long n = 0;
    int timed = 0;
    struct timespec w0, w1;
    char guids[MAX_FMUS][128], uris[MAX_FMUS][1024];
    FILE *plan;
    if (argc != 2) die("usage", "native_host PLAN");
    plan = fopen(argv[1], "r");
    if (plan == NULL) die("cannot open plan", argv[1]);
    while (fgets(line, sizeof line, plan)) {
        int nf = sscanf(line, "fmu %63s %1023s %127s %1023s", a, b, c, d);
        if (nf >= 3) {
            Fmu *f = &fmus[n_fmus];
            if (n_fmus == MAX_FMUS) die("too many FMUs in plan", a);
            strcpy(f->name, a);
            strcpy(guids[n_fmus], c);
            strcpy(uris[n_fmus], nf == 4 ? d : "file:///nonexistent");
            f->lib = dlopen(b, RTLD_NOW | RTLD_LOCAL);
            if (f->lib == NULL) die("dlopen failed", dlerror());
            f->instantiate = (fmi2InstantiateTYPE *)sym(f, "fmi2Instantiate");
            f->free_instance = (fmi2FreeInstanceTYPE *)sym(f, "fmi2FreeInstance");
            f->setup = (fmi2SetupExperimentTYPE *)sym(f, "fmi2SetupExperiment");
            f->enter = (fmi2EnterInitializationModeTYPE *)sym(f, "fmi2EnterInitializationMode");
            f->exit_init = (fmi2ExitInitializationModeTYPE *)sym(f, "fmi2ExitInitializationMode");
            f->terminate = (fmi2TerminateTYPE *)sym(f, "fmi2Terminate");
            f->get_real = (fmi2GetRealTYPE *)sym(f, "fmi2GetReal");
            f->set_real = (fmi2SetRealTYPE *)sym(f, "fmi2SetReal");
            f->set_integer = (fmi2SetIntegerTYPE *)sym(f, "fmi2SetInteger");
            f->do_step = (fmi2DoStepTYPE *)sym(f, "fmi2DoStep");
            n_fmus++;
        } else if (sscanf(line, "real %63s %1023s %1023s", a, b, c) == 3 ||
                   sscanf(line, "int %63s %1023s %1023s", a, b, c) == 3) {
            values[n_values].fmu = find(a);
            values[n_values].is_int = line[0] == 'i';
            values[n_values].vr = (fmi2ValueReference)strtoul(b, NULL, 10);
            values[n_values].value = strtod(c, NULL);
            n_values++;
        } else if (sscanf(line, "link %63s %1023s %1023s %1023s", a, b, c, d) == 4) {
            links[n_links].to = find(a);
            links[n_links].vr_in = (fmi2ValueReference)strtoul(b, NULL, 10);
            links[n_links].from = find(c);
            links[n_links].vr_out = (fmi2ValueReference)strtoul(d, NULL, 10);
            fmus[links[n_links].to].n_links++;
            n_links++;
        } else if (sscanf(line, "record %63s %1023s", a, b) == 2) {
            rec_fmu[n_rec] = find(a);
            rec_vr[n_rec++] = (fmi2ValueReference)strtoul(b, NULL, 10);
        } else if (strncmp(line, "time", 4) == 0) {
            timed = 1;
        } else if (sscanf(line, "run %1023s %1023s %1023s", a, b, c) == 3) {
            t0 = strtod(a, NULL);
            h = strtod(b, NULL);
            n = strtol(c, NULL, 10);
        }
    }
    fclose(plan);
    /* Gauss-Seidel order: FMUs with inputs in plan order, then the sources */
    for (i = 0; i < n_fmus; i++)
        if (fmus[i].n_links) order[n_order++] = i;
    for (i = 0; i < n_fmus; i++)
        if (!fmus[i].n_links) order[n_order++] = i;
    for (i = 0; i < n_fmus; i++) {
        Fmu *f = &fmus[i];
        f->c = f->instantiate(f->name, fmi2CoSimulation, guids[i], uris[i], &cb, fmi2False, fmi2False);
        if (f->c == NULL) die("fmi2Instantiate failed", f->name);
        check(f->setup(f->c, fmi2False, 0.0, t0, fmi2True, t0 + (double)n * h), f, "fmi2SetupExperiment");
        for (k = 0; k < n_values; k++) {
            if (values[k].fmu != i) continue;
            if (values[k].is_int) {
                fmi2Integer v = (fmi2Integer)values[k].value;
                check(f->set_integer(f->c, &values[k].vr, 1, &v), f, "fmi2SetInteger");
            } else {
                check(f->set_real(f->c, &values[k].vr, 1, &values[k].value), f, "fmi2SetReal");
            }
        }
        check(f->enter(f->c), f, "fmi2EnterInitializationMode");
    }
    for (i = 0; i < n_order; i++) {
        exchange(order[i]);
        check(fmus[order[i]].exit_init(fmus[order[i]].c), &fmus[order[i]], "fmi2ExitInitializationMode");
    }
    clock_gettime(CLOCK_MONOTONIC, &w0);
    for (k = 0; k <= n; k++) {
        double t = t0 + (double)k * h;
        if (k > 0) {
            double tk = t0 + (double)(k - 1) * h;
            for (i = 0; i < n_order; i++) {
                exchange(order[i]);
                check(fmus[order[i]].do_step(fmus[order[i]].c, tk, h, fmi2True), &fmus[order[i]], "fmi2DoStep");
            }
        }
        printf("%.17g", t);
        for (i = 0; i < n_rec; i++) {
            double x;
            check(fmus[rec_fmu[i]].get_real(fmus[rec_fmu[i]].c, &rec_vr[i], 1, &x), &fmus[rec_fmu[i]], "fmi2GetReal");
            printf(" %.17g", x);
        }
        printf("\n");
    }
    clock_gettime(CLOCK_MONOTONIC, &w1);
    if (timed && n > 0)
        fprintf(stderr, "us_per_step %.4f\n",
                ((double)(w1.tv_sec - w0.tv_sec) * 1e6 + (double)(w1.tv_nsec - w0.tv_nsec) * 1e-3) / (double)n);
    for (i = 0; i < n_fmus; i++) {
        fmus[i].terminate(fmus[i].c);
        fmus[i].free_instance(fmus[i].c);
    }
    return 0;
}
