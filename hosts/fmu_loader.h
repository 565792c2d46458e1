/*
 * fmu_loader.h - what the C hosts platform_host.c and rt_host.c share: an FMU's library opened the platform's way
 * (dlopen on POSIX, LoadLibraryA on Windows) and the FMI 2.0 and FMI 3.0 co-simulation functions they call, each
 * list written once and bound by name.  Include it after fmi2FunctionTypes.h and fmi3FunctionTypes.h; the host
 * defines die(what, detail), which reports and exits.  C99; static inline, so a host that leaves one unused is
 * not warned.
 */
#ifndef HOSTS_FMU_LOADER_H
#define HOSTS_FMU_LOADER_H

#include <stdio.h>
#include <string.h>
#if defined(_WIN32)
#include <windows.h>
#else
#include <dlfcn.h>
#endif

static void die(const char *what, const char *detail);

#if defined(_WIN32)
typedef HMODULE Lib;
static inline Lib lib_open(const char *path) { return LoadLibraryA(path); }
static inline void *lib_sym(Lib lib, const char *name) {
    FARPROC f = GetProcAddress(lib, name);
    void *p;
    memcpy(&p, &f, sizeof p); /* FARPROC to a generic pointer, without a cast between function types */
    return p;
}
static inline void lib_close(Lib lib) { FreeLibrary(lib); }
static inline const char *lib_error(void) {
    static char buf[64];
    snprintf(buf, sizeof buf, "LoadLibraryA error %lu", (unsigned long)GetLastError());
    return buf;
}
#else
typedef void *Lib;
static inline Lib lib_open(const char *path) { return dlopen(path, RTLD_NOW | RTLD_LOCAL); }
static inline void *lib_sym(Lib lib, const char *name) { return dlsym(lib, name); }
static inline void lib_close(Lib lib) { dlclose(lib); }
static inline const char *lib_error(void) { return dlerror(); }
#endif

/* the co-simulation calls both hosts make: instantiate, initialize, set, step, get, terminate */
#define FMI2_CALLS(X)                                                                                            \
    X(fmi2Instantiate) X(fmi2FreeInstance) X(fmi2SetupExperiment) X(fmi2EnterInitializationMode)                \
    X(fmi2ExitInitializationMode) X(fmi2Terminate) X(fmi2GetReal) X(fmi2GetInteger) X(fmi2GetBoolean)           \
    X(fmi2SetReal) X(fmi2SetInteger) X(fmi2SetBoolean) X(fmi2DoStep)
#define FMI3_CALLS(X)                                                                                            \
    X(fmi3InstantiateCoSimulation) X(fmi3FreeInstance) X(fmi3EnterInitializationMode)                           \
    X(fmi3ExitInitializationMode) X(fmi3Terminate) X(fmi3GetFloat64) X(fmi3GetInt32) X(fmi3GetBoolean)          \
    X(fmi3SetFloat64) X(fmi3SetInt32) X(fmi3SetBoolean) X(fmi3DoStep)

#define FMU_LOADER_FIELD(f) f##TYPE *f;
typedef struct {
    FMI2_CALLS(FMU_LOADER_FIELD)
} Fmi2Calls;
typedef struct {
    FMI3_CALLS(FMU_LOADER_FIELD)
} Fmi3Calls;

/* the function `name` of `lib`; a missing one stops the host */
static inline void *lib_need(Lib lib, const char *name) {
    void *p = lib_sym(lib, name);
    if (p == NULL) die("missing symbol", name);
    return p;
}

/* a data pointer into a function pointer field, without a cast between object and function pointers */
#define FMU_BIND(lib, field, name) memcpy(&(field), &(void *){lib_need((lib), (name))}, sizeof(field))
#define FMU_LOADER_BIND(f) FMU_BIND(fmu_loader_lib_, calls->f, #f);

static inline void bind_fmi2(Lib fmu_loader_lib_, Fmi2Calls *calls) { FMI2_CALLS(FMU_LOADER_BIND) }
static inline void bind_fmi3(Lib fmu_loader_lib_, Fmi3Calls *calls) { FMI3_CALLS(FMU_LOADER_BIND) }

/* one value set by the call of its type, 0 Real (Float64), 1 Integer (Int32) or 2 Boolean, of FMI `version`
 * (the calls of f2 or of f3): the status, and in *call the name of the function called */
static inline int fmu_set_value(int version, const Fmi2Calls *f2, const Fmi3Calls *f3, void *c, int type,
                                unsigned vr, double v, const char **call) {
    if (version == 2) {
        fmi2Integer i = (fmi2Integer)v;
        fmi2Boolean b = v != 0.0 ? fmi2True : fmi2False;
        if (type == 1) { *call = "fmi2SetInteger"; return (int)f2->fmi2SetInteger(c, &vr, 1, &i); }
        if (type == 2) { *call = "fmi2SetBoolean"; return (int)f2->fmi2SetBoolean(c, &vr, 1, &b); }
        *call = "fmi2SetReal";
        return (int)f2->fmi2SetReal(c, &vr, 1, &v);
    } else {
        fmi3Int32 i = (fmi3Int32)v;
        fmi3Boolean b = v != 0.0;
        if (type == 1) { *call = "fmi3SetInt32"; return (int)f3->fmi3SetInt32(c, &vr, 1, &i, 1); }
        if (type == 2) { *call = "fmi3SetBoolean"; return (int)f3->fmi3SetBoolean(c, &vr, 1, &b, 1); }
        *call = "fmi3SetFloat64";
        return (int)f3->fmi3SetFloat64(c, &vr, 1, &v, 1);
    }
}

/* the library at `path`, opened; one that does not load stops the host */
static inline Lib lib_load(const char *path) {
    Lib lib = lib_open(path);
    if (lib == NULL) die("cannot load library", lib_error());
    return lib;
}

#endif /* HOSTS_FMU_LOADER_H */
