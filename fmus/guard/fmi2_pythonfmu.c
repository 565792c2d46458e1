/*
 * fmi2_pythonfmu.c - the FMI 2.0 shell's backend in a guarded pythonfmu FMU: pythonfmu 0.7's export library,
 * renamed to <id>_pythonfmu.so ("inner") and dlopen'ed (RTLD_NOW | RTLD_LOCAL) from the folder of the guard
 * itself in the first fmi2Instantiate, and the libpython it needs.
 *
 * The inner library takes Python's C API from the process.  If the process has none (a host without
 * Python), the guard first dlopens (RTLD_NOW | RTLD_GLOBAL) a libpython: $HERS_FMU_LIBPYTHON, else the
 * path of the building interpreter recorded in the header, else its soname on the loader's path; if
 * none loads, fmi2Instantiate fails with one message naming each and its dlerror.  Before pythonfmu
 * starts the interpreter, its home is set to that libpython's prefix (load_python, set_python_home).
 * A header without that record (the fuzz stub) loads no Python.
 *
 * The inner library is never dlclose'd: pythonfmu's library owns a Python worker thread and Python
 * objects whose code lives in it; unloading it while the interpreter runs is unsafe, and a host that
 * reloads the guard (fmpy dlcloses the FMU library in freeInstance) simply gets the same handle back
 * from dlopen.  The only global mutable state is that handle plus the resolved function table,
 * initialised once under a mutex.
 */
#define _GNU_SOURCE /* dladdr, RTLD_DEFAULT, realpath */
#include <dlfcn.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "fmi2_api.h"

#ifndef GUARD_TABLES_HEADER
#define GUARD_TABLES_HEADER "guard_tables.h"
#endif
#define GUARD_NO_VARIABLES /* only the defines of the header */
#include GUARD_TABLES_HEADER

#define GUARD_INNER_WHAT "the pythonfmu library (" GUARD_INNER_LIB ")"
const char *const backend_what = GUARD_INNER_WHAT;
const char *const backend_sync_note = "pythonfmu steps synchronously";

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static void *g_handle = NULL; /* never dlclose'd, see top of file */
static Fmi2Api g_api;

static void guard_anchor(void) {}

#ifdef GUARD_LIBPYTHON_SONAME
/* pythonfmu's library does not link libpython: it takes Py* from the process (a Python host has them).
 * In a host without Python the guard loads the libpython of the interpreter that built the FMU first,
 * RTLD_GLOBAL so that the inner library binds to it.  The generated header records that interpreter:
 * GUARD_PYTHON_VERSION, GUARD_PYTHON_EXECUTABLE, GUARD_PYTHON_SHARED (Py_ENABLE_SHARED),
 * GUARD_LIBPYTHON_PATH (LIBDIR/INSTSONAME, "" for a static build) and GUARD_LIBPYTHON_SONAME. */
#define GUARD_LIBPYTHON_ENV "HERS_FMU_LIBPYTHON"

static void append(char *buf, size_t len, const char *fmt, ...) {
    size_t used = strlen(buf);
    va_list ap;
    if (used + 1 >= len) return;
    va_start(ap, fmt);
    vsnprintf(buf + used, len - used, fmt, ap);
    va_end(ap);
}

/* dlopen RTLD_GLOBAL; on failure the dlerror goes to why */
static void *open_python(const char *what, char *why, size_t whylen) {
    void *h = dlopen(what, RTLD_NOW | RTLD_GLOBAL);
    if (h == NULL) {
        const char *e = dlerror();
        snprintf(why, whylen, "%s", e ? e : "unknown dlopen error");
    }
    return h;
}

static int is_file(const char *path) {
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

/* The prefix whose lib/pythonX.Y holds the standard library of the libpython at lib_path: searched
 * upwards from the library's directory (as CPython searches from its executable's), so that a
 * non-Python host finds the stdlib that belongs to this libpython.  0 if none is found. */
static int find_python_home(const char *lib_path, const char *xy, char *home, size_t homelen) {
    static const char *const landmarks[] = {"lib/python%s/os.py", "lib64/python%s/os.py"};
    char dir[4096], probe[4300], rel[64];
    char *slash;
    size_t i;
    if (realpath(lib_path, dir) == NULL) return 0;
    while ((slash = strrchr(dir, '/')) != NULL) {
        *slash = '\0'; /* dir = its parent; "" is the root */
        for (i = 0; i < sizeof landmarks / sizeof landmarks[0]; i++) {
            snprintf(rel, sizeof rel, landmarks[i], xy);
            snprintf(probe, sizeof probe, "%s/%s", dir, rel);
            if (is_file(probe)) {
                snprintf(home, homelen, "%s", dir[0] ? dir : "/");
                return 1;
            }
        }
    }
    return 0;
}

/* pythonfmu 0.7 starts the interpreter with a bare Py_Initialize, so CPython takes its standard library
 * from the first `python3` on the host's PATH (or, with none, from the working directory upwards), not
 * from the libpython it runs in.  Measured with pyenv's 3.11.7 and PATH=/usr/bin:/bin: Debian's
 * /usr/lib/python3.11, and "No module named 'math'".  So while the interpreter is not running yet, the
 * guard sets its home to the prefix of the libpython in the process (unless the user set PYTHONHOME). */
static void set_python_home(void *is_initialized_sym, char *warn, size_t warnlen) {
    static wchar_t whome[4096]; /* static storage, as the C API asks */
    int (*is_initialized)(void);
    const char *(*get_version)(void);
    void (*set_home)(const wchar_t *);
    void *s;
    Dl_info info;
    char xy[16], home[4096];
    const char *v, *dot;
    size_t n;
    memset(&info, 0, sizeof info);
    memcpy(&is_initialized, &is_initialized_sym, sizeof is_initialized);
    if (is_initialized()) return; /* a Python host: its interpreter is running */
    s = dlsym(RTLD_DEFAULT, "Py_GetVersion");
    if (s == NULL) return;
    memcpy(&get_version, &s, sizeof get_version);
    s = dlsym(RTLD_DEFAULT, "Py_SetPythonHome");
    if (s == NULL) return;
    memcpy(&set_home, &s, sizeof set_home);
    v = get_version(); /* "3.11.7 (main, ...": safe before Py_Initialize */
    dot = v ? strchr(v, '.') : NULL;
    if (dot == NULL) return;
    n = (size_t)(dot - v) + 1 + strspn(dot + 1, "0123456789");
    if (n >= sizeof xy) return;
    snprintf(xy, sizeof xy, "%.*s", (int)n, v);
    if (strncmp(GUARD_PYTHON_VERSION, xy, n) != 0 ||
        (GUARD_PYTHON_VERSION[n] != '\0' && GUARD_PYTHON_VERSION[n] != '.')) /* another X.Y */
        append(warn, warnlen, "%sthe libpython in the process is Python %.*s, this FMU was built by Python %s",
               warn[0] ? "; " : "", (int)strcspn(v, " "), v, GUARD_PYTHON_VERSION);
    {
        const char *ph = getenv("PYTHONHOME");
        if (ph != NULL && ph[0] != '\0') return; /* the user's choice */
    }
    if (!dladdr(is_initialized_sym, &info) || info.dli_fname == NULL ||
        !find_python_home(info.dli_fname, xy, home, sizeof home)) {
        append(warn, warnlen, "%sno standard library (lib/python%s/os.py) found above %s, so the interpreter "
               "looks for it from the first python3 on PATH", warn[0] ? "; " : "", xy,
               info.dli_fname ? info.dli_fname : "the libpython in the process");
        return;
    }
    if (mbstowcs(whome, home, sizeof whome / sizeof whome[0]) >= sizeof whome / sizeof whome[0]) {
        append(warn, warnlen, "%scannot pass %s to Py_SetPythonHome (not in the host's locale)",
               warn[0] ? "; " : "", home);
        return;
    }
    set_home(whome);
}

/* Python's C API in the process: there already (a Python host, LD_PRELOAD, an earlier FMU) or loaded
 * here; the interpreter itself is started by pythonfmu.  Returns 1 on success; on failure writes ONE
 * message naming everything tried to err.  Called under g_lock, which is per FMU library: two FMUs
 * instantiated at the same time from two threads can both get here (dlopen is thread-safe;
 * pythonfmu's own interpreter start is not safe against that either). */
static int load_python(char *err, size_t errlen, char *warn, size_t warnlen) {
    void *sym = dlsym(RTLD_DEFAULT, "Py_IsInitialized");
    if (sym == NULL) {
        const char *env = getenv(GUARD_LIBPYTHON_ENV);
        const char *loaded = NULL;
        char tried[3072] = "", why[1024], env_why[1024] = "";
        void *h = NULL;
        if (env != NULL && env[0] != '\0') {
            h = open_python(env, env_why, sizeof env_why);
            if (h) loaded = env;
            else append(tried, sizeof tried, "%s=%s (%s)", GUARD_LIBPYTHON_ENV, env, env_why);
        } else {
            append(tried, sizeof tried, "%s (not set)", GUARD_LIBPYTHON_ENV);
        }
        if (h == NULL && GUARD_PYTHON_SHARED) {
            h = open_python(GUARD_LIBPYTHON_PATH, why, sizeof why);
            if (h) loaded = GUARD_LIBPYTHON_PATH;
            else append(tried, sizeof tried, "; %s, recorded at build time (%s)", GUARD_LIBPYTHON_PATH, why);
        } else if (h == NULL) {
            append(tried, sizeof tried, "; no path recorded at build time: the Python that built this FMU "
                   "is not a shared build (Py_ENABLE_SHARED=0)");
        }
        if (h == NULL) {
            h = open_python(GUARD_LIBPYTHON_SONAME, why, sizeof why);
            if (h) loaded = GUARD_LIBPYTHON_SONAME;
            else append(tried, sizeof tried, "; %s on the dynamic loader's search path (%s)",
                        GUARD_LIBPYTHON_SONAME, why);
        }
        if (h == NULL) {
            /* the recorded strings go in as arguments: a path may hold a '%' */
            snprintf(err, errlen, "cannot load libpython, which %s needs in a host without Python. Tried: %s. "
                     "This FMU was built by Python %s (%s): the host machine needs the shared library of that "
                     "Python version (%s); set %s to its path, or preload it with LD_PRELOAD", GUARD_INNER_WHAT,
                     tried, GUARD_PYTHON_VERSION, GUARD_PYTHON_EXECUTABLE, GUARD_LIBPYTHON_SONAME,
                     GUARD_LIBPYTHON_ENV);
            return 0;
        }
        if (env_why[0] != '\0') /* the override did not load: say so, or a typo goes unnoticed */
            snprintf(warn, warnlen, "%s=%s does not load (%s); loaded %s instead", GUARD_LIBPYTHON_ENV, env,
                     env_why, loaded);
        sym = dlsym(h, "Py_IsInitialized");
        if (sym == NULL) {
            snprintf(err, errlen, "%s is not a libpython (it has no Py_IsInitialized); %s needs the shared "
                     "library of Python %s (%s)", loaded, GUARD_INNER_WHAT, GUARD_PYTHON_VERSION,
                     GUARD_LIBPYTHON_SONAME);
            return 0; /* the handle stays open: never dlclose, see top of file */
        }
    }
    set_python_home(sym, warn, warnlen);
    return 1;
}
#endif

/* The inner library, dlopen'ed from the folder of the guard, with its functions in api: its handle, or NULL
 * with the reason in err (a handle is never dlclose'd, see top of file). */
static void *open_inner(Fmi2Api *api, char *err, size_t errlen) {
    Dl_info info;
    char path[4096];
    const char *slash;
    size_t dirlen;
    void *h, *sym;
    if (!dladdr((void *)(size_t)&guard_anchor, &info) || info.dli_fname == NULL) {
        snprintf(err, errlen, "dladdr failed to locate the guard library");
        return NULL;
    }
    slash = strrchr(info.dli_fname, '/');
    dirlen = slash ? (size_t)(slash - info.dli_fname) : 0;
    if (dirlen + 2 + strlen(GUARD_INNER_LIB) > sizeof path) {
        snprintf(err, errlen, "path of the guard library is too long");
        return NULL;
    }
    if (slash)
        snprintf(path, sizeof path, "%.*s/%s", (int)dirlen, info.dli_fname, GUARD_INNER_LIB);
    else
        snprintf(path, sizeof path, "./%s", GUARD_INNER_LIB);
    h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (h == NULL) {
        const char *e = dlerror();
        snprintf(err, errlen, "cannot load %s: %s", path, e ? e : "unknown dlopen error");
        return NULL;
    }
#define LOAD(field, mask)                                                                          \
    if ((sym = dlsym(h, "fmi2" #field)) == NULL) {                                                 \
        snprintf(err, errlen, "%s does not export fmi2" #field, path);                             \
        return NULL; /* the handle is leaked on purpose (never dlclose) */                         \
    }                                                                                              \
    memcpy(&api->field, &sym, sizeof sym);
    FMI2_FUNCTIONS(LOAD)
#undef LOAD
    return h;
}

/* Returns 1 on success; on failure writes a message to err.  warn gets what the host should know even
 * though the load succeeded. */
int backend_load(Fmi2Api *out, char *err, size_t errlen, char *warn, size_t warnlen) {
    int ok = 1;
    pthread_mutex_lock(&g_lock);
    if (g_handle == NULL) {
        Fmi2Api api;
        void *h = NULL;
        memset(&api, 0, sizeof api);
#ifdef GUARD_LIBPYTHON_SONAME
        ok = load_python(err, errlen, warn, warnlen);
#else
        (void)warn;
        (void)warnlen;
#endif
        if (ok) ok = (h = open_inner(&api, err, errlen)) != NULL;
        if (ok) g_api = api, g_handle = h;
    }
    pthread_mutex_unlock(&g_lock);
    if (ok) *out = g_api;
    return ok;
}

/* pythonfmu 0.7 reads <resources>/slavemodule.txt, <resources> being fmuResourceLocation with every "%20"
 * made a space and the first "file://" removed, and without that file it calls a NULL class object (the
 * host segfaulted).  1 if the file is readable. */
static int slavemodule_found(const char *uri) {
    char path[4096];
    const char *p;
    char *f;
    size_t n = 0;
    FILE *fh;
    for (p = uri; *p && n + 1 < sizeof path; n++) {
        if (strncmp(p, "%20", 3) == 0) path[n] = ' ', p += 3;
        else path[n] = *p++;
    }
    if (*p) return 0;
    path[n] = '\0';
    if ((f = strstr(path, "file://")) != NULL) memmove(f, f + 7, strlen(f + 7) + 1);
    if (strlen(path) + sizeof "/slavemodule.txt" > sizeof path) return 0;
    strcat(path, "/slavemodule.txt");
    fh = fopen(path, "r");
    if (fh == NULL) return 0;
    fclose(fh);
    return 1;
}

int backend_resources_ok(const char *uri, char *why, size_t whylen) {
    if (slavemodule_found(uri)) return 1;
    snprintf(why, whylen, "fmuResourceLocation %s is not the resources folder of %s (it has no slavemodule.txt)",
             uri, GUARD_MODEL_IDENTIFIER);
    return 0;
}
