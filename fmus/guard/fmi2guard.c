/*
 * fmi2guard.c - native FMI 2.0 Co-Simulation guard layer for pythonfmu 0.7.0 FMUs.
 *
 * The guard is compiled by fmus/guard/guard.py into binaries/linux64/<id>.so; the original pythonfmu
 * library is renamed to <id>_pythonfmu.so ("inner") and dlopen'ed (RTLD_NOW | RTLD_LOCAL) from the
 * directory of the guard itself in the first fmi2Instantiate.  The per-FMU tables (value references,
 * causality, variability, initial, names, capability flags, GUID) come from the generated header
 * GUARD_TABLES_HEADER (default "guard_tables.h"), written from modelDescription.xml.
 *
 * The inner library takes Python's C API from the process.  If the process has none (a host without
 * Python), the guard first dlopens (RTLD_NOW | RTLD_GLOBAL) a libpython: $HERS_FMU_LIBPYTHON, else the
 * path of the building interpreter recorded in the header, else its soname on the loader's path; if
 * none loads, fmi2Instantiate fails with one message naming each and its dlerror.  Before pythonfmu
 * starts the interpreter, its home is set to that libpython's prefix (load_python, set_python_home).
 * A header without that record (the fuzz stub) loads no Python.
 *
 * What the guard adds on top of pythonfmu:
 *  - an FMI 2.0 CS state machine (table below); calls not allowed in the current state, unknown value
 *    references, wrong-type value references, non-settable variables, NULL arrays, non-finite Reals,
 *    non-positive / non-finite step sizes are rejected with fmi2Error and a logged message, without
 *    reaching Python;
 *  - status mapping: result = max(inner status, worst status logged by the inner during the call) if
 *    the logged status is >= fmi2Discard, so Python code can make a call fail with
 *    self.log(msg, Fmi2Status.error) (or .discard in do_step).  fmi2Discard is only legal for the
 *    setters, fmi2DoStep and fmi2GetXXXStatus; anywhere else it is promoted to fmi2Error;
 *  - after fmi2Fatal nothing reaches the inner library, fmi2FreeInstance included: pythonfmu releases its
 *    Python object on every Python exception, and its fmi2FreeInstance would release it a second time
 *    (a later garbage collection in the host segfaults); the guard frees only its own part and leaks
 *    the inner instance;
 *  - logging: the inner is always instantiated with loggingOn = fmi2True (pythonfmu drops *all*
 *    messages, errors included, when loggingOn = fmi2False) and fmi2SetDebugLogging is not forwarded;
 *    the guard filters instead: messages with status >= fmi2Warning are always forwarded to the host,
 *    fmi2OK messages only if the host enabled logging (and the category, if categories were given).
 *    pythonfmu passes its message text as the logger's *format* argument with no variadic arguments
 *    (measured: disassembly of PyLogger::log / Fmi2Logger::debugLog, and a Python message containing
 *    "%s" segfaults fmpy's formatting logger proxy), so the guard treats the inner's message as
 *    literal text and forwards it to the host as the format argument with every '%' doubled and no
 *    variadic arguments, so hosts need no varargs formatting (fmpy's addLoggerProxy keeps ONE
 *    process-global Python callback, which dangles once that callback is freed: a heap corruption
 *    measured at exit when several hosts registered it).
 *    A NULL category from the inner (pythonfmu does that for its own C++ messages) is replaced by a
 *    category from modelDescription.xml.
 *  - FMU states are wrapped: the wrapper remembers the FMI state in which it was taken, so
 *    fmi2SetFMUstate also restores the state-machine state (e.g. error -> stepComplete).  Serialized
 *    states get an 8-byte header (magic "HGS1" + FMI state) in front of pythonfmu's bytes and an 8-byte
 *    trailer behind them (FNV-1a hash of the GUID + CRC-32 of everything before it, both big-endian):
 *    fmi2DeSerializeFMUstate refuses a truncated or corrupted state, or one of another FMU, with
 *    fmi2Error before pythonfmu sees it (pythonfmu answers bytes it cannot parse with fmi2Fatal, after
 *    which a later garbage collection in the host can segfault - measured);
 *  - stopTime (FMI 2.0 section 2.1.6): after fmi2SetupExperiment with stopTimeDefined, a doStep that
 *    would end past stopTime (by more than 1e-9 relative, for hosts that sum the step sizes) returns
 *    fmi2Error; fmi2Reset forgets the stop time;
 *  - what pythonfmu crashes on is refused: strings and an instanceName that are not UTF-8, a NULL
 *    fmuResourceLocation or one without pythonfmu's slavemodule.txt, a serialization buffer of another
 *    size than fmi2SerializedFMUstateSize gave (pythonfmu copies `size` bytes whatever its state's length);
 *  - each FMU state is on its instance's list; fmi2FreeInstance frees those the host did not free.
 *  Each of these rules came from fuzz/ (the C host under the sanitizers; docs/robustness.md, D11-D21).
 *
 * Built with -DGUARD_STATIC_INNER=<prefix> (the native FMUs, fmus/native/src/fmi2_native.c), the inner is
 * not pythonfmu's library but FMI 2.0 functions named <prefix>fmi2... linked into the same binary: the same
 * state machine, checks and messages in front of a C model, with no dlopen.
 *
 * The inner library is never dlclose'd: pythonfmu's library owns a Python worker thread and Python
 * objects whose code lives in it; unloading it while the interpreter runs is unsafe, and a host that
 * reloads the guard (fmpy dlcloses the FMU library in freeInstance) simply gets the same handle back
 * from dlopen.  The only global mutable state is that handle plus the resolved function table,
 * initialised once under a mutex.
 *
 * ---------------------------------------------------------------------------------------------------
 * Implemented state table (FMI 2.0.x, section 4.2.4 "state machine of calling sequence from master to
 * slave"; x = allowed).  Columns: Inst = instantiated, Init = initializationMode, SC = stepComplete,
 * SiP = stepInProgress (never reached: pythonfmu is synchronous), SF = stepFailed (doStep returned
 * fmi2Discard), SCa = stepCanceled (never reached), Term = terminated, Err = error, Fat = fatal.
 *
 *   function                         Inst Init SC  SiP SF  SCa Term Err Fat
 *   fmi2GetTypesPlatform/GetVersion   x    x   x   x   x   x   x    x   x   (no instance needed)
 *   fmi2SetDebugLogging               x    x   x   x   x   x   x    x   -
 *   fmi2FreeInstance                  x    x   x   -   x   x   x    x   x*  (*guard extension)
 *   fmi2SetupExperiment               x    -   -   -   -   -   -    -   -
 *   fmi2EnterInitializationMode       x    -   -   -   -   -   -    -   -
 *   fmi2ExitInitializationMode        -    x   -   -   -   -   -    -   -
 *   fmi2Terminate                     -    -   x   -   x   -   -    -   -
 *   fmi2Reset                         x    x   x   -   x   x   x    x   -
 *   fmi2GetReal/Integer/Boolean/String -   x   x   -   x   x   x    x   -
 *   fmi2SetReal/Integer/Boolean/String x   x   x   -   -   -   -    -   -   (per variable, see below)
 *   fmi2Get/Set/FreeFMUstate,
 *   fmi2SerializedFMUstateSize,
 *   fmi2(De)SerializeFMUstate         x    x   x   -   x   x   x    x   -   (+ canGetAndSetFMUstate /
 *                                                                             canSerializeFMUstate)
 *   fmi2GetDirectionalDerivative      -    x   x   -   x   x   x    x   -   (+ providesDirectionalDerivative)
 *   fmi2SetRealInputDerivatives       x    x   x   -   -   -   -    -   -   (+ canInterpolateInputs)
 *   fmi2GetRealOutputDerivatives      -    -   x   -   x   x   x    x   -   (+ maxOutputDerivativeOrder)
 *   fmi2DoStep                        -    -   x   -   -   -   -    -   -
 *   fmi2CancelStep                    -    -   -   x   -   -   -    -   -
 *   fmi2GetStatus/Real/Integer/
 *        Boolean/StringStatus         -    -   x   x   x   -   x    -   -
 *
 * Per-variable rule for fmi2SetXXX (footnotes of the same table; constants are never settable):
 *   instantiated:        variability != constant and initial in {exact, approx}, or causality = input
 *   initializationMode:  variability != constant and initial = exact, or causality = input
 *   stepComplete:        causality = input, or causality = parameter and variability = tunable
 * (initial defaults from causality/variability as in FMI 2.0 section 2.2.7 when the attribute is absent;
 * inputs are accepted in instantiated as fmpy and FMI 3.0 do.)
 *
 * Transitions: Instantiate -> Inst; EnterInit ok -> Init; ExitInit ok -> SC; DoStep ok/warning -> SC,
 * discard -> SF; Terminate ok -> Term; Reset ok -> Inst; SetFMUstate ok -> state stored in the FMU
 * state; every fmi2Error returned (inner or guard rejection) -> Err; every fmi2Fatal -> Fat.  In Err and
 * Fat a rejected call leaves the state unchanged (Fat is never left).
 * fmi2GetStatus, fmi2GetIntegerStatus, fmi2GetStringStatus, and fmi2GetReal/BooleanStatus with a kind
 * other than fmi2LastSuccessfulTime / fmi2Terminated answer fmi2Discard in the guard ("slave is not able
 * to return the required status information"): there is never an asynchronous step in progress.
 * ---------------------------------------------------------------------------------------------------
 */
#ifndef GUARD_STATIC_INNER
#define _GNU_SOURCE /* dladdr, RTLD_DEFAULT, realpath */
#include <dlfcn.h>
#include <pthread.h>
#include <sys/stat.h>
#endif
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"

/* ------------------------------------------------------------------ variable table types */
enum { T_REAL = 0, T_INTEGER = 1, T_BOOLEAN = 2, T_STRING = 3 };
enum { C_PARAMETER = 0, C_CALCULATED_PARAMETER, C_INPUT, C_OUTPUT, C_LOCAL, C_INDEPENDENT };
enum { V_CONSTANT = 0, V_FIXED, V_TUNABLE, V_DISCRETE, V_CONTINUOUS };
enum { I_NONE = 0, I_EXACT, I_APPROX, I_CALCULATED };

typedef struct {
    fmi2ValueReference vr;
    unsigned char causality, variability, initial;
    const char *name;
} GuardVar;

#ifndef GUARD_TABLES_HEADER
#define GUARD_TABLES_HEADER "guard_tables.h"
#endif
#include GUARD_TABLES_HEADER
/* The generated header defines:
 *   GUARD_MODEL_IDENTIFIER, GUARD_GUID, GUARD_INNER_LIB (file name of the renamed pythonfmu library),
 *   GUARD_CAN_GET_AND_SET_FMU_STATE, GUARD_CAN_SERIALIZE_FMU_STATE, GUARD_PROVIDES_DIRECTIONAL_DERIVATIVE,
 *   GUARD_CAN_INTERPOLATE_INPUTS, GUARD_MAX_OUTPUT_DERIVATIVE_ORDER,
 *   guard_vars[4][], guard_nvars[4]  (per type, sorted by value reference),
 *   guard_default_category[5]  (category used for messages without one, per status),
 *   guard_log_categories[], GUARD_N_LOG_CATEGORIES */

static const char *const type_names[4] = {"Real", "Integer", "Boolean", "String"};
static const char *const causality_names[6] = {"parameter", "calculatedParameter", "input",
                                               "output", "local", "independent"};
static const char *const variability_names[5] = {"constant", "fixed", "tunable", "discrete",
                                                 "continuous"};
/* ------------------------------------------------------------------ inner library */
typedef struct {
    fmi2InstantiateTYPE *Instantiate;
    fmi2FreeInstanceTYPE *FreeInstance;
    fmi2SetupExperimentTYPE *SetupExperiment;
    fmi2EnterInitializationModeTYPE *EnterInitializationMode;
    fmi2ExitInitializationModeTYPE *ExitInitializationMode;
    fmi2TerminateTYPE *Terminate;
    fmi2ResetTYPE *Reset;
    fmi2GetRealTYPE *GetReal;
    fmi2GetIntegerTYPE *GetInteger;
    fmi2GetBooleanTYPE *GetBoolean;
    fmi2GetStringTYPE *GetString;
    fmi2SetRealTYPE *SetReal;
    fmi2SetIntegerTYPE *SetInteger;
    fmi2SetBooleanTYPE *SetBoolean;
    fmi2SetStringTYPE *SetString;
    fmi2GetFMUstateTYPE *GetFMUstate;
    fmi2SetFMUstateTYPE *SetFMUstate;
    fmi2FreeFMUstateTYPE *FreeFMUstate;
    fmi2SerializedFMUstateSizeTYPE *SerializedFMUstateSize;
    fmi2SerializeFMUstateTYPE *SerializeFMUstate;
    fmi2DeSerializeFMUstateTYPE *DeSerializeFMUstate;
    fmi2GetDirectionalDerivativeTYPE *GetDirectionalDerivative;
    fmi2SetRealInputDerivativesTYPE *SetRealInputDerivatives;
    fmi2GetRealOutputDerivativesTYPE *GetRealOutputDerivatives;
    fmi2DoStepTYPE *DoStep;
    fmi2CancelStepTYPE *CancelStep;
    fmi2GetStatusTYPE *GetStatus;
    fmi2GetRealStatusTYPE *GetRealStatus;
    fmi2GetIntegerStatusTYPE *GetIntegerStatus;
    fmi2GetBooleanStatusTYPE *GetBooleanStatus;
    fmi2GetStringStatusTYPE *GetStringStatus;
} InnerApi;

#ifdef GUARD_STATIC_INNER
/* The inner FMI 2.0 functions are linked into this library under the prefix GUARD_STATIC_INNER (the native
 * FMUs of fmus/native: the guard's state machine, checks and messages around a C model), so there is no
 * dlopen, no libdl and no libpthread.  The messages that name pythonfmu say what the inner is instead. */
#define GUARD_PASTE2(a, b) a##b
#define GUARD_PASTE(a, b) GUARD_PASTE2(a, b)
#define GUARD_INNER(f) GUARD_PASTE(GUARD_STATIC_INNER, fmi2##f)
#define GUARD_DECLARE_INNER(f) extern fmi2##f##TYPE GUARD_INNER(f);
GUARD_DECLARE_INNER(Instantiate) GUARD_DECLARE_INNER(FreeInstance) GUARD_DECLARE_INNER(SetupExperiment)
GUARD_DECLARE_INNER(EnterInitializationMode) GUARD_DECLARE_INNER(ExitInitializationMode)
GUARD_DECLARE_INNER(Terminate) GUARD_DECLARE_INNER(Reset) GUARD_DECLARE_INNER(GetReal)
GUARD_DECLARE_INNER(GetInteger) GUARD_DECLARE_INNER(GetBoolean) GUARD_DECLARE_INNER(GetString)
GUARD_DECLARE_INNER(SetReal) GUARD_DECLARE_INNER(SetInteger) GUARD_DECLARE_INNER(SetBoolean)
GUARD_DECLARE_INNER(SetString) GUARD_DECLARE_INNER(GetFMUstate) GUARD_DECLARE_INNER(SetFMUstate)
GUARD_DECLARE_INNER(FreeFMUstate) GUARD_DECLARE_INNER(SerializedFMUstateSize)
GUARD_DECLARE_INNER(SerializeFMUstate) GUARD_DECLARE_INNER(DeSerializeFMUstate)
GUARD_DECLARE_INNER(GetDirectionalDerivative) GUARD_DECLARE_INNER(SetRealInputDerivatives)
GUARD_DECLARE_INNER(GetRealOutputDerivatives) GUARD_DECLARE_INNER(DoStep) GUARD_DECLARE_INNER(CancelStep)
GUARD_DECLARE_INNER(GetStatus) GUARD_DECLARE_INNER(GetRealStatus) GUARD_DECLARE_INNER(GetIntegerStatus)
GUARD_DECLARE_INNER(GetBooleanStatus) GUARD_DECLARE_INNER(GetStringStatus)
static InnerApi g_api = {
    GUARD_INNER(Instantiate), GUARD_INNER(FreeInstance), GUARD_INNER(SetupExperiment),
    GUARD_INNER(EnterInitializationMode), GUARD_INNER(ExitInitializationMode), GUARD_INNER(Terminate),
    GUARD_INNER(Reset), GUARD_INNER(GetReal), GUARD_INNER(GetInteger), GUARD_INNER(GetBoolean),
    GUARD_INNER(GetString), GUARD_INNER(SetReal), GUARD_INNER(SetInteger), GUARD_INNER(SetBoolean),
    GUARD_INNER(SetString), GUARD_INNER(GetFMUstate), GUARD_INNER(SetFMUstate), GUARD_INNER(FreeFMUstate),
    GUARD_INNER(SerializedFMUstateSize), GUARD_INNER(SerializeFMUstate), GUARD_INNER(DeSerializeFMUstate),
    GUARD_INNER(GetDirectionalDerivative), GUARD_INNER(SetRealInputDerivatives),
    GUARD_INNER(GetRealOutputDerivatives), GUARD_INNER(DoStep), GUARD_INNER(CancelStep), GUARD_INNER(GetStatus),
    GUARD_INNER(GetRealStatus), GUARD_INNER(GetIntegerStatus), GUARD_INNER(GetBooleanStatus),
    GUARD_INNER(GetStringStatus)};
#ifndef GUARD_INNER_WHAT
#define GUARD_INNER_WHAT "the model"
#endif
#ifndef GUARD_SYNC_NOTE
#define GUARD_SYNC_NOTE "the model steps synchronously"
#endif

static int load_inner(char *err, size_t errlen, char *warn, size_t warnlen) {
    (void)err;
    (void)errlen;
    (void)warn;
    (void)warnlen;
    return 1;
}
#else
#define GUARD_INNER_WHAT "the pythonfmu library (" GUARD_INNER_LIB ")"
#define GUARD_SYNC_NOTE "pythonfmu steps synchronously"

static pthread_mutex_t g_lock = PTHREAD_MUTEX_INITIALIZER;
static void *g_handle = NULL; /* never dlclose'd, see top of file */
static InnerApi g_api;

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

/* Returns 1 on success; on failure writes a message to err.  warn gets what the host should know even
 * though the load succeeded. */
static int load_inner(char *err, size_t errlen, char *warn, size_t warnlen) {
    int ok = 1;
    pthread_mutex_lock(&g_lock);
    if (g_handle == NULL) {
        Dl_info info;
        char path[4096];
        const char *slash;
        size_t dirlen;
        void *h;
        InnerApi api;
        memset(&api, 0, sizeof api);
#ifdef GUARD_LIBPYTHON_SONAME
        if (!load_python(err, errlen, warn, warnlen)) {
            ok = 0;
            goto done;
        }
#else
        (void)warn;
        (void)warnlen;
#endif
        if (!dladdr((void *)(size_t)&guard_anchor, &info) || info.dli_fname == NULL) {
            snprintf(err, errlen, "dladdr failed to locate the guard library");
            ok = 0;
            goto done;
        }
        slash = strrchr(info.dli_fname, '/');
        dirlen = slash ? (size_t)(slash - info.dli_fname) : 0;
        if (dirlen + 2 + strlen(GUARD_INNER_LIB) > sizeof path) {
            snprintf(err, errlen, "path of the guard library is too long");
            ok = 0;
            goto done;
        }
        if (slash)
            snprintf(path, sizeof path, "%.*s/%s", (int)dirlen, info.dli_fname, GUARD_INNER_LIB);
        else
            snprintf(path, sizeof path, "./%s", GUARD_INNER_LIB);
        h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
        if (h == NULL) {
            const char *e = dlerror();
            snprintf(err, errlen, "cannot load %s: %s", path, e ? e : "unknown dlopen error");
            ok = 0;
            goto done;
        }
#define LOAD(field)                                                                                \
    do {                                                                                           \
        void *sym = dlsym(h, "fmi2" #field);                                                       \
        if (sym == NULL) {                                                                         \
            snprintf(err, errlen, "%s does not export fmi2" #field, path);                         \
            ok = 0;                                                                                \
            goto done; /* handle is leaked on purpose (never dlclose) */                           \
        }                                                                                          \
        memcpy(&api.field, &sym, sizeof sym);                                                      \
    } while (0)
        LOAD(Instantiate); LOAD(FreeInstance); LOAD(SetupExperiment); LOAD(EnterInitializationMode);
        LOAD(ExitInitializationMode); LOAD(Terminate); LOAD(Reset);
        LOAD(GetReal); LOAD(GetInteger); LOAD(GetBoolean); LOAD(GetString);
        LOAD(SetReal); LOAD(SetInteger); LOAD(SetBoolean); LOAD(SetString);
        LOAD(GetFMUstate); LOAD(SetFMUstate); LOAD(FreeFMUstate); LOAD(SerializedFMUstateSize);
        LOAD(SerializeFMUstate); LOAD(DeSerializeFMUstate); LOAD(GetDirectionalDerivative);
        LOAD(SetRealInputDerivatives); LOAD(GetRealOutputDerivatives); LOAD(DoStep); LOAD(CancelStep);
        LOAD(GetStatus); LOAD(GetRealStatus); LOAD(GetIntegerStatus); LOAD(GetBooleanStatus);
        LOAD(GetStringStatus);
#undef LOAD
        g_api = api;
        g_handle = h;
    }
done:
    pthread_mutex_unlock(&g_lock);
    return ok;
}

#endif

/* ------------------------------------------------------------------ instance */
enum {
    S_INSTANTIATED = 1 << 0,
    S_INIT = 1 << 1,
    S_STEP_COMPLETE = 1 << 2,
    S_STEP_IN_PROGRESS = 1 << 3,
    S_STEP_FAILED = 1 << 4,
    S_STEP_CANCELED = 1 << 5,
    S_TERMINATED = 1 << 6,
    S_ERROR = 1 << 7,
    S_FATAL = 1 << 8
};

#define M_SET_DEBUG_LOGGING (S_INSTANTIATED | S_INIT | S_STEP_COMPLETE | S_STEP_IN_PROGRESS |        \
                             S_STEP_FAILED | S_STEP_CANCELED | S_TERMINATED | S_ERROR)
#define M_RESET (S_INSTANTIATED | S_INIT | S_STEP_COMPLETE | S_STEP_FAILED | S_STEP_CANCELED |       \
                 S_TERMINATED | S_ERROR)
#define M_FREE_INSTANCE (M_RESET | S_FATAL)
#define M_SETUP_EXPERIMENT S_INSTANTIATED
#define M_ENTER_INIT S_INSTANTIATED
#define M_EXIT_INIT S_INIT
#define M_TERMINATE (S_STEP_COMPLETE | S_STEP_FAILED)
#define M_GET (S_INIT | S_STEP_COMPLETE | S_STEP_FAILED | S_STEP_CANCELED | S_TERMINATED | S_ERROR)
#define M_SET (S_INSTANTIATED | S_INIT | S_STEP_COMPLETE)
#define M_FMU_STATE M_RESET
#define M_DIR_DER M_GET
#define M_SET_INPUT_DER (S_INSTANTIATED | S_INIT | S_STEP_COMPLETE)
#define M_GET_OUTPUT_DER (S_STEP_COMPLETE | S_STEP_FAILED | S_STEP_CANCELED | S_TERMINATED | S_ERROR)
#define M_DO_STEP S_STEP_COMPLETE
#define M_CANCEL_STEP S_STEP_IN_PROGRESS
#define M_GET_STATUS (S_STEP_COMPLETE | S_STEP_IN_PROGRESS | S_STEP_FAILED | S_TERMINATED)

#define GUARD_MAGIC 0x48475244u /* "HGRD" */
#define STATE_MAGIC 0x48475331u /* "HGS1" */

typedef struct {
    unsigned magic;
    fmi2Component inner;
    fmi2CallbackFunctions host;    /* copy of the host's callbacks */
    fmi2CallbackFunctions innercb; /* what the inner library gets; componentEnvironment = this */
    char *name;
    fmi2Boolean loggingOn;
    size_t ncat;
    char **cats;
    unsigned state;
    int worst; /* worst status logged by the inner during the current call */
    int stop_defined; /* fmi2SetupExperiment: stopTimeDefined, stopTime */
    double stop_time;
    struct GuardFMUstate *states; /* FMU states made by this instance and not freed yet */
} Guard;

typedef struct GuardFMUstate {
    unsigned magic;
    fmi2FMUstate inner;
    unsigned state; /* FMI state of the instance when the FMU state was taken */
    Guard *owner;   /* the instance whose inner library made `inner` */
    struct GuardFMUstate *next;
} GuardFMUstate;

/* Each FMU state is on its owner's list, so that fmi2FreeInstance can free the ones the host did not
 * (FMI 2.0 section 2.1.5: fmi2FreeInstance frees all memory allocated by the FMU's functions). */
static void unlink_state(GuardFMUstate *w) {
    GuardFMUstate **pp;
    if (w->owner == NULL) return;
    for (pp = &w->owner->states; *pp; pp = &(*pp)->next)
        if (*pp == w) {
            *pp = w->next;
            break;
        }
    w->owner = NULL;
    w->next = NULL;
}

static void link_state(Guard *g, GuardFMUstate *w) {
    unlink_state(w);
    w->owner = g;
    w->next = g->states;
    g->states = w;
}

static fmi2Status free_inner(Guard *g, const char *fname, fmi2FMUstate *inner);

static void drop_state(GuardFMUstate *w) {
    unlink_state(w);
    w->magic = 0;
    free(w);
}

static const char *state_name(unsigned s) {
    switch (s) {
    case S_INSTANTIATED: return "instantiated";
    case S_INIT: return "initializationMode";
    case S_STEP_COMPLETE: return "stepComplete";
    case S_STEP_IN_PROGRESS: return "stepInProgress";
    case S_STEP_FAILED: return "stepFailed";
    case S_STEP_CANCELED: return "stepCanceled";
    case S_TERMINATED: return "terminated";
    case S_ERROR: return "error";
    case S_FATAL: return "fatal";
    default: return "unknown";
    }
}

static char *dup_string(const char *s) {
    size_t n = strlen(s) + 1;
    char *d = (char *)malloc(n);
    if (d) memcpy(d, s, n);
    return d;
}

static int category_enabled(const Guard *g, const char *category) {
    size_t i;
    if (g->ncat == 0) return 1;
    for (i = 0; i < g->ncat; i++)
        if (strcmp(g->cats[i], category) == 0 || strcmp(g->cats[i], "logAll") == 0) return 1;
    return 0;
}

/* Forward one message (literal text) to the host, filtered. */
static void emit(const Guard *g, int status, const char *category, const char *text) {
    const char *cat = category;
    int sidx = status < 0 ? 0 : (status > 4 ? 4 : status);
    if (g->host.logger == NULL) return;
    if (cat == NULL || cat[0] == '\0') cat = guard_default_category[sidx];
    if (status < fmi2Warning && !(g->loggingOn && category_enabled(g, cat))) return;
    {
        /* The text goes out as the format with every '%' doubled and no variadic arguments:
         * a formatting host prints the text, and a host that cannot format varargs (ctypes,
         * so no process-global proxy such as fmpy's addLoggerProxy is needed) reads it as is. */
        char esc[8192];
        size_t i = 0;
        const char *p;
        for (p = text; *p != '\0' && i + 2 < sizeof esc; p++) {
            if (*p == '%') esc[i++] = '%';
            esc[i++] = *p;
        }
        esc[i] = '\0';
        g->host.logger(g->host.componentEnvironment, g->name, (fmi2Status)status, cat, esc);
    }
}

/* The guard's own messages (printf-style, formatted here). */
static void glog(const Guard *g, int status, const char *fmt, ...) {
    char buf[5120]; /* fmi2Instantiate's libpython error names every path tried */
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    emit(g, status, NULL, buf);
}

/* Logger handed to the inner library.  pythonfmu passes the message as 'format' without arguments,
 * so it is forwarded verbatim (never interpreted as a format). */
static void inner_logger(fmi2ComponentEnvironment env, fmi2String instanceName, fmi2Status status,
                         fmi2String category, fmi2String message, ...) {
    Guard *g = (Guard *)env;
    int st = (int)status;
    (void)instanceName;
    if (g == NULL || g->magic != GUARD_MAGIC) return;
    if (st < fmi2OK || st > fmi2Fatal) {
        /* hosts index tables by the status: it must be one of the five; the call fails */
        if (g->worst < fmi2Error) g->worst = fmi2Error;
        glog(g, fmi2Error, "the inner library logged a message with the invalid status %d: %s", st,
             message ? message : "");
        return;
    }
    if (st > g->worst) g->worst = st;
    emit(g, st, category, message ? message : "");
}

static void set_error(Guard *g) {
    if (g->state != S_FATAL) g->state = S_ERROR;
}

/* Reject a call: log an error, enter the error state, return fmi2Error. */
static fmi2Status reject(Guard *g, const char *fmt, ...) {
    char buf[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    emit(g, fmi2Error, NULL, buf);
    set_error(g);
    return fmi2Error;
}

static Guard *as_guard(fmi2Component c) {
    Guard *g = (Guard *)c;
    if (g == NULL || g->magic != GUARD_MAGIC) return NULL;
    return g;
}

static int allowed(Guard *g, const char *fname, unsigned mask) {
    if (g->state & mask) return 1;
    if (g->state == S_FATAL)
        glog(g, fmi2Error, "%s is not allowed in state fatal (an earlier call returned fmi2Fatal; only "
                           "fmi2FreeInstance is possible)", fname);
    else
        reject(g, "%s is not allowed in state %s", fname, state_name(g->state));
    return 0;
}

/* Null component or foreign pointer: cannot log (no callbacks), just fail. */
#define ENTER(fname, mask)                                                                         \
    Guard *g = as_guard(c);                                                                        \
    if (g == NULL) return fmi2Error;                                                               \
    if (!allowed(g, fname, mask)) return fmi2Error

/* Combine the inner status with what the inner logged during the call and update the state. */
static fmi2Status finish(Guard *g, const char *fname, fmi2Status inner_status, int discard_ok) {
    static const char *const names[5] = {"fmi2OK", "fmi2Warning", "fmi2Discard", "fmi2Error", "fmi2Fatal"};
    int r = (int)inner_status, said = 0;
    if (r < fmi2OK || r > fmi2Pending) {
        glog(g, fmi2Error, "%s: inner library returned the invalid status %d", fname, r);
        r = fmi2Error, said = 1;
    }
    if (r == fmi2Pending) {
        glog(g, fmi2Error, "%s: inner library returned fmi2Pending (asynchronous steps are not "
                           "supported by the guard)", fname);
        r = fmi2Error, said = 1;
    }
    if (g->worst >= fmi2Discard && g->worst > r) r = g->worst;
    if (r == fmi2Discard && !discard_ok) {
        glog(g, fmi2Error, "%s: the slave reported fmi2Discard, which %s cannot return; treated as "
                           "fmi2Error", fname, fname);
        r = fmi2Error, said = 1;
    }
    /* a failure always reaches the host with a reason */
    if (r >= fmi2Discard && g->worst < fmi2Warning && !said)
        glog(g, r, "%s: the inner library returned %s without a message", fname, names[r]);
    if (r == fmi2Error) set_error(g);
    if (r == fmi2Fatal) g->state = S_FATAL;
    return (fmi2Status)r;
}

#define BEGIN_INNER(g) ((g)->worst = fmi2OK)

/* ------------------------------------------------------------------ variable lookup */
static const GuardVar *find_var(int type, fmi2ValueReference vr) {
    size_t lo = 0, hi = guard_nvars[type];
    const GuardVar *tab = guard_vars[type];
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (tab[mid].vr == vr) return &tab[mid];
        if (tab[mid].vr < vr) lo = mid + 1;
        else hi = mid;
    }
    return NULL;
}

static fmi2Status unknown_vr(Guard *g, const char *fname, int type, fmi2ValueReference vr) {
    int t;
    for (t = 0; t < 4; t++) {
        const GuardVar *v;
        if (t == type) continue;
        v = find_var(t, vr);
        if (v)
            return reject(g, "%s: unknown value reference %u (vr %u is the %s variable %s, not %s %s)",
                          fname, (unsigned)vr, (unsigned)vr, type_names[t], v->name,
                          type == T_INTEGER ? "an" : "a", type_names[type]);
    }
    return reject(g, "%s: unknown value reference %u", fname, (unsigned)vr);
}

/* Validate value references for a getter. Returns fmi2OK or the rejection status. */
static fmi2Status check_get(Guard *g, const char *fname, int type, const fmi2ValueReference vr[],
                            size_t nvr, const void *value) {
    size_t i;
    if (vr == NULL) return reject(g, "%s: vr is NULL but nvr = %lu", fname, (unsigned long)nvr);
    if (value == NULL) return reject(g, "%s: value is NULL but nvr = %lu", fname, (unsigned long)nvr);
    for (i = 0; i < nvr; i++)
        if (find_var(type, vr[i]) == NULL) return unknown_vr(g, fname, type, vr[i]);
    return fmi2OK;
}

static int settable(const GuardVar *v, unsigned state) {
    if (v->variability == V_CONSTANT) return 0;
    switch (state) {
    case S_INSTANTIATED:
        return v->causality == C_INPUT || v->initial == I_EXACT || v->initial == I_APPROX;
    case S_INIT:
        return v->causality == C_INPUT || v->initial == I_EXACT;
    case S_STEP_COMPLETE:
        return v->causality == C_INPUT ||
               (v->causality == C_PARAMETER && v->variability == V_TUNABLE);
    default:
        return 0;
    }
}

static const char *settable_rule(const GuardVar *v, unsigned state) {
    if (v->variability == V_CONSTANT) return "constants cannot be set";
    switch (state) {
    case S_INSTANTIATED:
        return "before initialization only inputs and variables with initial=exact or approx can be set";
    case S_INIT:
        return "in initialization mode only inputs and variables with initial=exact can be set";
    case S_STEP_COMPLETE:
        return "after initialization only inputs and tunable parameters can be set";
    default: return "no variable can be set in this state";
    }
}

/* 1 if s is UTF-8 as Python's strict decoder takes it (RFC 3629: no overlong forms, no surrogates, at
 * most U+10FFFF).  FMI 2.0 strings are UTF-8; pythonfmu answers anything else with fmi2Fatal. */
static int valid_utf8(const char *s) {
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        unsigned c = *p++, n, cp, k;
        if (c < 0x80) continue;
        if (c >= 0xC2 && c <= 0xDF) n = 1, cp = c & 0x1Fu;
        else if (c >= 0xE0 && c <= 0xEF) n = 2, cp = c & 0x0Fu;
        else if (c >= 0xF0 && c <= 0xF4) n = 3, cp = c & 0x07u;
        else return 0;
        for (k = 0; k < n; k++) {
            if ((*p & 0xC0) != 0x80) return 0; /* also stops at the terminating NUL */
            cp = (cp << 6) | (*p++ & 0x3Fu);
        }
        if (n == 2 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) return 0;
        if (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)) return 0;
    }
    return 1;
}

static fmi2Status check_set(Guard *g, const char *fname, int type, const fmi2ValueReference vr[],
                            size_t nvr, const void *value) {
    size_t i;
    if (vr == NULL) return reject(g, "%s: vr is NULL but nvr = %lu", fname, (unsigned long)nvr);
    if (value == NULL) return reject(g, "%s: value is NULL but nvr = %lu", fname, (unsigned long)nvr);
    for (i = 0; i < nvr; i++) {
        const GuardVar *v = find_var(type, vr[i]);
        if (v == NULL) return unknown_vr(g, fname, type, vr[i]);
        if (!settable(v, g->state))
            return reject(g, "%s: %s (vr %u, causality=%s, variability=%s) cannot be set in state "
                             "%s: %s", fname, v->name, (unsigned)v->vr, causality_names[v->causality],
                          variability_names[v->variability], state_name(g->state),
                          settable_rule(v, g->state));
        if (type == T_REAL) {
            double x = ((const fmi2Real *)value)[i];
            if (!isfinite(x))
                return reject(g, "%s: %s (vr %u) must be finite but was %g", fname, v->name,
                              (unsigned)v->vr, x);
        } else if (type == T_STRING) {
            if (((const fmi2String *)value)[i] == NULL)
                return reject(g, "%s: value[%lu] for %s (vr %u) is NULL", fname, (unsigned long)i,
                              v->name, (unsigned)v->vr);
            if (!valid_utf8(((const fmi2String *)value)[i]))
                return reject(g, "%s: value[%lu] for %s (vr %u) is not UTF-8 (FMI 2.0 strings are UTF-8)",
                              fname, (unsigned long)i, v->name, (unsigned)v->vr);
        }
    }
    return fmi2OK;
}

/* ------------------------------------------------------------------ common functions */
FMI2_Export const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
FMI2_Export const char *fmi2GetVersion(void) { return fmi2Version; }

FMI2_Export fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                                           const fmi2String categories[]) {
    size_t i, j;
    char **cats = NULL;
    fmi2Status result = fmi2OK;
    ENTER("fmi2SetDebugLogging", M_SET_DEBUG_LOGGING);
    if (nCategories > 0 && categories == NULL)
        return reject(g, "fmi2SetDebugLogging: categories is NULL but nCategories = %lu",
                      (unsigned long)nCategories);
    for (i = 0; i < nCategories; i++)
        if (categories[i] == NULL)
            return reject(g, "fmi2SetDebugLogging: categories[%lu] is NULL", (unsigned long)i);
    if (nCategories > 0) {
        cats = (char **)calloc(nCategories, sizeof *cats);
        if (cats == NULL) return reject(g, "fmi2SetDebugLogging: out of memory");
        for (i = 0; i < nCategories; i++) {
            int known = 0;
            cats[i] = dup_string(categories[i]);
            if (cats[i] == NULL) {
                for (j = 0; j < i; j++) free(cats[j]);
                free(cats);
                return reject(g, "fmi2SetDebugLogging: out of memory");
            }
            for (j = 0; j < GUARD_N_LOG_CATEGORIES; j++)
                if (strcmp(guard_log_categories[j], categories[i]) == 0) known = 1;
            if (!known) {
                glog(g, fmi2Warning, "fmi2SetDebugLogging: log category '%s' is not defined in "
                                     "modelDescription.xml", categories[i]);
                result = fmi2Warning;
            }
        }
    }
    for (i = 0; i < g->ncat; i++) free(g->cats[i]);
    free(g->cats);
    g->cats = cats;
    g->ncat = nCategories;
    g->loggingOn = loggingOn ? fmi2True : fmi2False;
    /* not forwarded: the inner must keep reporting everything to the guard */
    return result;
}

#ifndef GUARD_STATIC_INNER
/* pythonfmu 0.7 reads <resources>/slavemodule.txt, <resources> being fmuResourceLocation with every "%20"
 * made a space and the first "file://" removed, and without that file it calls a NULL class object (the
 * host segfaulted).  1 if the file is readable. */
static int pythonfmu_resources_ok(const char *uri) {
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
#endif

static void *default_alloc(size_t nobj, size_t size) { return calloc(nobj, size); }
static void default_free(void *obj) { free(obj); }

FMI2_Export fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType,
                                          fmi2String fmuGUID, fmi2String fmuResourceLocation,
                                          const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                                          fmi2Boolean loggingOn) {
    Guard tmp, *g;
    char err[4600], warn[1200];
    if (functions == NULL) return NULL;
    memset(&tmp, 0, sizeof tmp);
    tmp.host = *functions;
    tmp.name = (char *)(instanceName ? instanceName : "?");
    tmp.loggingOn = loggingOn;
    if (instanceName == NULL || instanceName[0] == '\0') {
        glog(&tmp, fmi2Error, "fmi2Instantiate: instanceName must be a non-empty string");
        return NULL;
    }
    if (!valid_utf8(instanceName)) { /* pythonfmu dereferences the NULL str it makes of it */
        tmp.name = (char *)"?";
        glog(&tmp, fmi2Error, "fmi2Instantiate: instanceName is not UTF-8 (FMI 2.0 strings are UTF-8)");
        return NULL;
    }
    if (fmuType != fmi2CoSimulation) {
        glog(&tmp, fmi2Error, "fmi2Instantiate: %s only supports fmi2CoSimulation (fmuType = %d)",
             GUARD_MODEL_IDENTIFIER, (int)fmuType);
        return NULL;
    }
    if (fmuResourceLocation == NULL || !valid_utf8(fmuResourceLocation)) {
        /* pythonfmu makes a std::string of it: NULL aborted the host process (uncaught logic_error) */
        glog(&tmp, fmi2Error, "fmi2Instantiate: fmuResourceLocation must be the UTF-8 URI of the FMU's "
                              "resources folder but was %s", fmuResourceLocation ? "not UTF-8" : "NULL");
        return NULL;
    }
#ifndef GUARD_STATIC_INNER /* a C model reads no resources */
    if (!pythonfmu_resources_ok(fmuResourceLocation)) {
        glog(&tmp, fmi2Error, "fmi2Instantiate: fmuResourceLocation %s is not the resources folder of %s "
                              "(it has no slavemodule.txt)", fmuResourceLocation, GUARD_MODEL_IDENTIFIER);
        return NULL;
    }
#endif
    if (fmuGUID == NULL || strcmp(fmuGUID, GUARD_GUID) != 0) {
        glog(&tmp, fmi2Error, "fmi2Instantiate: GUID mismatch: expected %s but got %s", GUARD_GUID,
             fmuGUID ? fmuGUID : "NULL");
        return NULL;
    }
    warn[0] = '\0';
    if (!load_inner(err, sizeof err, warn, sizeof warn)) {
        glog(&tmp, fmi2Error, "fmi2Instantiate: %s", err);
        return NULL;
    }
    if (warn[0] != '\0') glog(&tmp, fmi2Warning, "fmi2Instantiate: %s", warn);
    g = (Guard *)calloc(1, sizeof *g);
    if (g == NULL) {
        glog(&tmp, fmi2Error, "fmi2Instantiate: out of memory");
        return NULL;
    }
    g->host = *functions;
    g->name = dup_string(instanceName);
    if (g->name == NULL) {
        free(g);
        glog(&tmp, fmi2Error, "fmi2Instantiate: out of memory");
        return NULL;
    }
    g->magic = GUARD_MAGIC;
    g->loggingOn = loggingOn ? fmi2True : fmi2False;
    g->state = S_INSTANTIATED;
    g->innercb.logger = inner_logger;
    g->innercb.allocateMemory = functions->allocateMemory ? functions->allocateMemory : default_alloc;
    g->innercb.freeMemory = functions->freeMemory ? functions->freeMemory : default_free;
    g->innercb.stepFinished = NULL;
    g->innercb.componentEnvironment = g;
    BEGIN_INNER(g);
    g->inner = g_api.Instantiate(instanceName, fmuType, fmuGUID, fmuResourceLocation, &g->innercb,
                                 visible, fmi2True /* always: pythonfmu drops all messages otherwise */);
    if (g->inner == NULL) {
        glog(g, fmi2Error, "fmi2Instantiate: " GUARD_INNER_WHAT " failed to instantiate %s", instanceName);
        g->magic = 0;
        free(g->name);
        free(g);
        return NULL;
    }
    return g;
}

FMI2_Export void fmi2FreeInstance(fmi2Component c) {
    size_t i;
    Guard *g = as_guard(c);
    if (g == NULL) return;
    if (!(g->state & M_FREE_INSTANCE)) {
        /* stepInProgress only; cannot happen with pythonfmu */
        glog(g, fmi2Error, "fmi2FreeInstance is not allowed in state %s", state_name(g->state));
        return;
    }
    /* Not after fmi2Fatal: pythonfmu has already released its Python object then, and its
     * fmi2FreeInstance releases it again; the host's next garbage collection segfaulted (measured,
     * pythonfmu 0.7.0, every time within 6 fatal instances).  The inner instance is leaked instead,
     * and so are the inner parts of its FMU states. */
    while (g->states) {
        GuardFMUstate *w = g->states;
        free_inner(g, "fmi2FreeInstance", &w->inner);
        drop_state(w);
    }
    if (g->inner && g->state != S_FATAL) g_api.FreeInstance(g->inner);
    g->inner = NULL;
    g->magic = 0;
    for (i = 0; i < g->ncat; i++) free(g->cats[i]);
    free(g->cats);
    free(g->name);
    free(g);
}

/* ------------------------------------------------------------------ initialization, termination */
FMI2_Export fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined,
                                           fmi2Real tolerance, fmi2Real startTime,
                                           fmi2Boolean stopTimeDefined, fmi2Real stopTime) {
    fmi2Status r;
    ENTER("fmi2SetupExperiment", M_SETUP_EXPERIMENT);
    if (!isfinite(startTime))
        return reject(g, "fmi2SetupExperiment: startTime must be finite but was %g", startTime);
    if (toleranceDefined && !isfinite(tolerance))
        return reject(g, "fmi2SetupExperiment: tolerance must be finite but was %g", tolerance);
    if (stopTimeDefined && !(isfinite(stopTime) && stopTime >= startTime))
        return reject(g, "fmi2SetupExperiment: stopTime must be finite and >= startTime = %g but was "
                         "%g", startTime, stopTime);
    BEGIN_INNER(g);
    r = finish(g, "fmi2SetupExperiment",
               g_api.SetupExperiment(g->inner, toleranceDefined, tolerance, startTime, stopTimeDefined,
                                     stopTime), 0);
    if (r <= fmi2Warning) {
        g->stop_defined = stopTimeDefined ? 1 : 0;
        g->stop_time = stopTime;
    }
    return r;
}

FMI2_Export fmi2Status fmi2EnterInitializationMode(fmi2Component c) {
    fmi2Status r;
    ENTER("fmi2EnterInitializationMode", M_ENTER_INIT);
    BEGIN_INNER(g);
    r = finish(g, "fmi2EnterInitializationMode", g_api.EnterInitializationMode(g->inner), 0);
    if (r <= fmi2Warning) g->state = S_INIT;
    return r;
}

FMI2_Export fmi2Status fmi2ExitInitializationMode(fmi2Component c) {
    fmi2Status r;
    ENTER("fmi2ExitInitializationMode", M_EXIT_INIT);
    BEGIN_INNER(g);
    r = finish(g, "fmi2ExitInitializationMode", g_api.ExitInitializationMode(g->inner), 0);
    if (r <= fmi2Warning) g->state = S_STEP_COMPLETE;
    return r;
}

FMI2_Export fmi2Status fmi2Terminate(fmi2Component c) {
    fmi2Status r;
    ENTER("fmi2Terminate", M_TERMINATE);
    BEGIN_INNER(g);
    r = finish(g, "fmi2Terminate", g_api.Terminate(g->inner), 0);
    if (r <= fmi2Warning) g->state = S_TERMINATED;
    return r;
}

FMI2_Export fmi2Status fmi2Reset(fmi2Component c) {
    fmi2Status r;
    ENTER("fmi2Reset", M_RESET);
    BEGIN_INNER(g);
    r = finish(g, "fmi2Reset", g_api.Reset(g->inner), 0);
    if (r <= fmi2Warning) {
        g->state = S_INSTANTIATED;
        g->stop_defined = 0;
    }
    return r;
}

/* ------------------------------------------------------------------ getters and setters */
#define GETTER(Fn, T, VT)                                                                          \
    FMI2_Export fmi2Status fmi2Get##Fn(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, \
                                       VT value[]) {                                               \
        fmi2Status chk;                                                                            \
        ENTER("fmi2Get" #Fn, M_GET);                                                               \
        if (nvr == 0) return fmi2OK;                                                               \
        chk = check_get(g, "fmi2Get" #Fn, T, vr, nvr, value);                                      \
        if (chk != fmi2OK) return chk;                                                             \
        BEGIN_INNER(g);                                                                            \
        return finish(g, "fmi2Get" #Fn, g_api.Get##Fn(g->inner, vr, nvr, value), 0);              \
    }

#define SETTER(Fn, T, VT)                                                                          \
    FMI2_Export fmi2Status fmi2Set##Fn(fmi2Component c, const fmi2ValueReference vr[], size_t nvr, \
                                       const VT value[]) {                                         \
        fmi2Status chk;                                                                            \
        ENTER("fmi2Set" #Fn, M_SET);                                                               \
        if (nvr == 0) return fmi2OK;                                                               \
        chk = check_set(g, "fmi2Set" #Fn, T, vr, nvr, value);                                      \
        if (chk != fmi2OK) return chk;                                                             \
        BEGIN_INNER(g);                                                                            \
        return finish(g, "fmi2Set" #Fn, g_api.Set##Fn(g->inner, vr, nvr, value), 1);              \
    }

GETTER(Real, T_REAL, fmi2Real)
GETTER(Integer, T_INTEGER, fmi2Integer)
GETTER(Boolean, T_BOOLEAN, fmi2Boolean)
GETTER(String, T_STRING, fmi2String)
SETTER(Real, T_REAL, fmi2Real)
SETTER(Integer, T_INTEGER, fmi2Integer)
SETTER(Boolean, T_BOOLEAN, fmi2Boolean)
SETTER(String, T_STRING, fmi2String)

/* ------------------------------------------------------------------ FMU state */
static GuardFMUstate *as_state(fmi2FMUstate s) {
    GuardFMUstate *w = (GuardFMUstate *)s;
    if (w == NULL || w->magic != STATE_MAGIC) return NULL;
    return w;
}

static int check_can_get_set(Guard *g, const char *fname) {
    if (!GUARD_CAN_GET_AND_SET_FMU_STATE) {
        reject(g, "%s is not supported (canGetAndSetFMUstate is false in modelDescription.xml)", fname);
        return 0;
    }
    return 1;
}

static int check_can_serialize(Guard *g, const char *fname) {
    if (!GUARD_CAN_SERIALIZE_FMU_STATE) {
        reject(g, "%s is not supported (canSerializeFMUstate is false in modelDescription.xml)", fname);
        return 0;
    }
    return 1;
}

/* Free an inner FMU state on the guard's own account (one being replaced, or one the host never got):
 * its status counts like that of any inner call, and after fmi2Fatal nothing reaches the inner library
 * (the state is leaked then). */
static fmi2Status free_inner(Guard *g, const char *fname, fmi2FMUstate *inner) {
    fmi2Status r = fmi2OK;
    if (*inner != NULL && g->state != S_FATAL) {
        BEGIN_INNER(g);
        r = finish(g, fname, g_api.FreeFMUstate(g->inner, inner), 0);
    }
    *inner = NULL;
    return r;
}

FMI2_Export fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    fmi2FMUstate fresh = NULL;
    GuardFMUstate *w = NULL;
    fmi2Status r, r2;
    unsigned taken;
    ENTER("fmi2GetFMUstate", M_FMU_STATE);
    if (!check_can_get_set(g, "fmi2GetFMUstate")) return fmi2Error;
    if (FMUstate == NULL) return reject(g, "fmi2GetFMUstate: FMUstate is NULL");
    if (*FMUstate != NULL) {
        w = as_state(*FMUstate);
        if (w == NULL)
            return reject(g, "fmi2GetFMUstate: *FMUstate is neither NULL nor a state of this FMU");
    }
    BEGIN_INNER(g);
    r = finish(g, "fmi2GetFMUstate", g_api.GetFMUstate(g->inner, &fresh), 0);
    if (r > fmi2Warning) {
        r2 = free_inner(g, "fmi2GetFMUstate", &fresh);
        return r2 > r ? r2 : r;
    }
    if (fresh == NULL) return reject(g, "fmi2GetFMUstate: inner library returned a NULL state");
    taken = g->state;
    if (w == NULL) {
        w = (GuardFMUstate *)calloc(1, sizeof *w);
        if (w == NULL) {
            free_inner(g, "fmi2GetFMUstate", &fresh);
            return reject(g, "fmi2GetFMUstate: out of memory");
        }
        w->magic = STATE_MAGIC;
        *FMUstate = w;
    } else {
        r2 = free_inner(g, "fmi2GetFMUstate", &w->inner); /* overwrite an existing state */
        if (r2 > r) r = r2;
    }
    link_state(g, w);
    w->inner = fresh;
    w->state = taken;
    return r;
}

FMI2_Export fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate FMUstate) {
    GuardFMUstate *w;
    fmi2Status r;
    ENTER("fmi2SetFMUstate", M_FMU_STATE);
    if (!check_can_get_set(g, "fmi2SetFMUstate")) return fmi2Error;
    if (FMUstate == NULL) return reject(g, "fmi2SetFMUstate: FMUstate is NULL");
    w = as_state(FMUstate);
    if (w == NULL || w->inner == NULL)
        return reject(g, "fmi2SetFMUstate: FMUstate is not a valid state of this FMU");
    BEGIN_INNER(g);
    r = finish(g, "fmi2SetFMUstate", g_api.SetFMUstate(g->inner, w->inner), 0);
    if (r <= fmi2Warning) g->state = w->state;
    return r;
}

FMI2_Export fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *FMUstate) {
    GuardFMUstate *w;
    fmi2Status r = fmi2OK;
    Guard *g = as_guard(c);
    if (g == NULL) return fmi2Error;
    if (g->state == S_FATAL) {
        /* Do not touch the inner library; release the wrapper, leak the inner state. */
        if (FMUstate != NULL && (w = as_state(*FMUstate)) != NULL) {
            drop_state(w);
            *FMUstate = NULL;
        }
        glog(g, fmi2Error, "fmi2FreeFMUstate is not allowed in state fatal (the inner FMU state is "
                           "leaked)");
        return fmi2Error;
    }
    if (!allowed(g, "fmi2FreeFMUstate", M_FMU_STATE)) return fmi2Error;
    if (!check_can_get_set(g, "fmi2FreeFMUstate")) return fmi2Error;
    if (FMUstate == NULL) return reject(g, "fmi2FreeFMUstate: FMUstate is NULL");
    if (*FMUstate == NULL) return fmi2OK; /* FMI 2.0: ignored */
    w = as_state(*FMUstate);
    if (w == NULL) return reject(g, "fmi2FreeFMUstate: *FMUstate is not a state of this FMU");
    if (w->inner != NULL) {
        BEGIN_INNER(g);
        r = finish(g, "fmi2FreeFMUstate", g_api.FreeFMUstate(g->inner, &w->inner), 0);
    }
    drop_state(w);
    *FMUstate = NULL;
    return r;
}

#define SER_HEADER 8
#define SER_TRAILER 8

/* FNV-1a of the GUID: tells this FMU's serialized states from those of any other FMU (or build). */
static unsigned guid_hash(void) {
    const unsigned char *p = (const unsigned char *)GUARD_GUID;
    unsigned h = 2166136261u;
    while (*p) {
        h ^= *p++;
        h *= 16777619u;
    }
    return h;
}

/* CRC-32 (IEEE 802.3, reflected, as zlib) */
static unsigned crc32_of(const fmi2Byte *data, size_t n) {
    unsigned crc = 0xFFFFFFFFu;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        crc ^= (unsigned char)data[i];
        for (k = 0; k < 8; k++) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xFFFFFFFFu;
}

FMI2_Export fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate FMUstate,
                                                  size_t *size) {
    GuardFMUstate *w;
    size_t inner_size = 0;
    fmi2Status r;
    ENTER("fmi2SerializedFMUstateSize", M_FMU_STATE);
    if (!check_can_serialize(g, "fmi2SerializedFMUstateSize")) return fmi2Error;
    if (size == NULL) return reject(g, "fmi2SerializedFMUstateSize: size is NULL");
    w = as_state(FMUstate);
    if (w == NULL || w->inner == NULL)
        return reject(g, "fmi2SerializedFMUstateSize: FMUstate is not a valid state of this FMU");
    BEGIN_INNER(g);
    r = finish(g, "fmi2SerializedFMUstateSize",
               g_api.SerializedFMUstateSize(g->inner, w->inner, &inner_size), 0);
    if (r <= fmi2Warning && inner_size > (size_t)-1 - SER_HEADER - SER_TRAILER)
        return reject(g, "fmi2SerializedFMUstateSize: the inner library gave an impossible size %lu",
                      (unsigned long)inner_size);
    if (r <= fmi2Warning) *size = inner_size + SER_HEADER + SER_TRAILER;
    return r;
}

static void put_u32(fmi2Byte *p, unsigned v) {
    p[0] = (fmi2Byte)(v >> 24); p[1] = (fmi2Byte)(v >> 16); p[2] = (fmi2Byte)(v >> 8); p[3] = (fmi2Byte)v;
}
static unsigned get_u32(const fmi2Byte *p) {
    const unsigned char *u = (const unsigned char *)p;
    return ((unsigned)u[0] << 24) | ((unsigned)u[1] << 16) | ((unsigned)u[2] << 8) | (unsigned)u[3];
}

FMI2_Export fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate FMUstate,
                                             fmi2Byte serializedState[], size_t size) {
    GuardFMUstate *w;
    size_t inner_size = 0;
    fmi2Status r;
    ENTER("fmi2SerializeFMUstate", M_FMU_STATE);
    if (!check_can_serialize(g, "fmi2SerializeFMUstate")) return fmi2Error;
    w = as_state(FMUstate);
    if (w == NULL || w->inner == NULL)
        return reject(g, "fmi2SerializeFMUstate: FMUstate is not a valid state of this FMU");
    if (serializedState == NULL) return reject(g, "fmi2SerializeFMUstate: serializedState is NULL");
    if (size < SER_HEADER + SER_TRAILER)
        return reject(g, "fmi2SerializeFMUstate: size %lu is too small", (unsigned long)size);
    /* pythonfmu copies `size` bytes out of its state whatever the state's length: a larger buffer made
     * it read past its heap block (a 1 MiB buffer segfaulted the host), a smaller one gave a blob cut
     * short.  The blob has no length field, so only the exact size round-trips. */
    BEGIN_INNER(g);
    r = finish(g, "fmi2SerializeFMUstate", g_api.SerializedFMUstateSize(g->inner, w->inner, &inner_size), 0);
    if (r > fmi2Warning) return r;
    if (inner_size > (size_t)-1 - SER_HEADER - SER_TRAILER || size != inner_size + SER_HEADER + SER_TRAILER)
        return reject(g, "fmi2SerializeFMUstate: size must be %lu (fmi2SerializedFMUstateSize) but was %lu",
                      (unsigned long)(inner_size + SER_HEADER + SER_TRAILER), (unsigned long)size);
    put_u32(serializedState, STATE_MAGIC);
    put_u32(serializedState + 4, w->state);
    BEGIN_INNER(g);
    r = finish(g, "fmi2SerializeFMUstate",
               g_api.SerializeFMUstate(g->inner, w->inner, serializedState + SER_HEADER,
                                       size - SER_HEADER - SER_TRAILER), 0);
    if (r <= fmi2Warning) {
        put_u32(serializedState + size - SER_TRAILER, guid_hash());
        put_u32(serializedState + size - 4, crc32_of(serializedState, size - 4));
    }
    return r;
}

FMI2_Export fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte serializedState[],
                                               size_t size, fmi2FMUstate *FMUstate) {
    GuardFMUstate *w = NULL;
    fmi2FMUstate fresh = NULL;
    unsigned st;
    fmi2Status r, r2;
    ENTER("fmi2DeSerializeFMUstate", M_FMU_STATE);
    if (!check_can_serialize(g, "fmi2DeSerializeFMUstate")) return fmi2Error;
    if (serializedState == NULL) return reject(g, "fmi2DeSerializeFMUstate: serializedState is NULL");
    if (FMUstate == NULL) return reject(g, "fmi2DeSerializeFMUstate: FMUstate is NULL");
    if (size < SER_HEADER + SER_TRAILER || get_u32(serializedState) != STATE_MAGIC)
        return reject(g, "fmi2DeSerializeFMUstate: not a serialized state of this FMU (bad header)");
    if (get_u32(serializedState + size - SER_TRAILER) != guid_hash())
        return reject(g, "fmi2DeSerializeFMUstate: the serialized state belongs to another FMU (GUID "
                         "differs from %s) or is truncated", GUARD_GUID);
    if (get_u32(serializedState + size - 4) != crc32_of(serializedState, size - 4))
        return reject(g, "fmi2DeSerializeFMUstate: the serialized state is corrupted (CRC-32 mismatch)");
    st = get_u32(serializedState + 4);
    /* one state in which a state can have been taken (stepCanceled is never reached here) */
    if (st == 0 || (st & (st - 1)) != 0 || !(st & M_FMU_STATE & ~(unsigned)S_STEP_CANCELED))
        return reject(g, "fmi2DeSerializeFMUstate: invalid FMI state %u in serialized state", st);
    if (*FMUstate != NULL) {
        w = as_state(*FMUstate);
        if (w == NULL)
            return reject(g, "fmi2DeSerializeFMUstate: *FMUstate is neither NULL nor a state of this "
                             "FMU");
    }
    BEGIN_INNER(g);
    r = finish(g, "fmi2DeSerializeFMUstate",
               g_api.DeSerializeFMUstate(g->inner, serializedState + SER_HEADER,
                                         size - SER_HEADER - SER_TRAILER, &fresh), 0);
    if (r > fmi2Warning) {
        r2 = free_inner(g, "fmi2DeSerializeFMUstate", &fresh);
        return r2 > r ? r2 : r;
    }
    if (fresh == NULL) return reject(g, "fmi2DeSerializeFMUstate: inner library returned NULL");
    if (w == NULL) {
        w = (GuardFMUstate *)calloc(1, sizeof *w);
        if (w == NULL) {
            free_inner(g, "fmi2DeSerializeFMUstate", &fresh);
            return reject(g, "fmi2DeSerializeFMUstate: out of memory");
        }
        w->magic = STATE_MAGIC;
        *FMUstate = w;
    } else {
        r2 = free_inner(g, "fmi2DeSerializeFMUstate", &w->inner);
        if (r2 > r) r = r2;
    }
    link_state(g, w);
    w->inner = fresh;
    w->state = st;
    return r;
}

/* ------------------------------------------------------------------ derivatives */
FMI2_Export fmi2Status fmi2GetDirectionalDerivative(fmi2Component c,
                                                    const fmi2ValueReference vUnknown_ref[],
                                                    size_t nUnknown,
                                                    const fmi2ValueReference vKnown_ref[],
                                                    size_t nKnown, const fmi2Real dvKnown[],
                                                    fmi2Real dvUnknown[]) {
    size_t i;
    ENTER("fmi2GetDirectionalDerivative", M_DIR_DER);
    if (!GUARD_PROVIDES_DIRECTIONAL_DERIVATIVE)
        return reject(g, "fmi2GetDirectionalDerivative is not supported (providesDirectionalDerivative "
                         "is false in modelDescription.xml)");
    if ((nUnknown > 0 && (vUnknown_ref == NULL || dvUnknown == NULL)) ||
        (nKnown > 0 && (vKnown_ref == NULL || dvKnown == NULL)))
        return reject(g, "fmi2GetDirectionalDerivative: NULL array argument");
    for (i = 0; i < nUnknown; i++)
        if (!find_var(T_REAL, vUnknown_ref[i]))
            return unknown_vr(g, "fmi2GetDirectionalDerivative", T_REAL, vUnknown_ref[i]);
    for (i = 0; i < nKnown; i++) {
        if (!find_var(T_REAL, vKnown_ref[i]))
            return unknown_vr(g, "fmi2GetDirectionalDerivative", T_REAL, vKnown_ref[i]);
        if (!isfinite(dvKnown[i]))
            return reject(g, "fmi2GetDirectionalDerivative: dvKnown[%lu] must be finite but was %g",
                          (unsigned long)i, dvKnown[i]);
    }
    BEGIN_INNER(g);
    return finish(g, "fmi2GetDirectionalDerivative",
                  g_api.GetDirectionalDerivative(g->inner, vUnknown_ref, nUnknown, vKnown_ref, nKnown,
                                                 dvKnown, dvUnknown), 0);
}

FMI2_Export fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                                   size_t nvr, const fmi2Integer order[],
                                                   const fmi2Real value[]) {
    size_t i;
    ENTER("fmi2SetRealInputDerivatives", M_SET_INPUT_DER);
    if (!GUARD_CAN_INTERPOLATE_INPUTS)
        return reject(g, "fmi2SetRealInputDerivatives is not supported (canInterpolateInputs is false "
                         "in modelDescription.xml)");
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || order == NULL || value == NULL)
        return reject(g, "fmi2SetRealInputDerivatives: NULL array argument");
    for (i = 0; i < nvr; i++) {
        const GuardVar *v = find_var(T_REAL, vr[i]);
        if (v == NULL) return unknown_vr(g, "fmi2SetRealInputDerivatives", T_REAL, vr[i]);
        if (v->causality != C_INPUT)
            return reject(g, "fmi2SetRealInputDerivatives: %s (vr %u) is not an input", v->name,
                          (unsigned)v->vr);
        if (order[i] < 1)
            return reject(g, "fmi2SetRealInputDerivatives: order must be >= 1 but was %d",
                          (int)order[i]);
        if (!isfinite(value[i]))
            return reject(g, "fmi2SetRealInputDerivatives: derivative of %s must be finite but was %g",
                          v->name, value[i]);
    }
    BEGIN_INNER(g);
    return finish(g, "fmi2SetRealInputDerivatives",
                  g_api.SetRealInputDerivatives(g->inner, vr, nvr, order, value), 0);
}

FMI2_Export fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                                    size_t nvr, const fmi2Integer order[],
                                                    fmi2Real value[]) {
    size_t i;
    ENTER("fmi2GetRealOutputDerivatives", M_GET_OUTPUT_DER);
    if (GUARD_MAX_OUTPUT_DERIVATIVE_ORDER < 1)
        return reject(g, "fmi2GetRealOutputDerivatives is not supported (maxOutputDerivativeOrder is 0 "
                         "in modelDescription.xml)");
    if (nvr == 0) return fmi2OK;
    if (vr == NULL || order == NULL || value == NULL)
        return reject(g, "fmi2GetRealOutputDerivatives: NULL array argument");
    for (i = 0; i < nvr; i++) {
        if (!find_var(T_REAL, vr[i])) return unknown_vr(g, "fmi2GetRealOutputDerivatives", T_REAL, vr[i]);
        if (order[i] < 1 || order[i] > GUARD_MAX_OUTPUT_DERIVATIVE_ORDER)
            return reject(g, "fmi2GetRealOutputDerivatives: order must be in 1..%d but was %d",
                          GUARD_MAX_OUTPUT_DERIVATIVE_ORDER, (int)order[i]);
    }
    BEGIN_INNER(g);
    return finish(g, "fmi2GetRealOutputDerivatives",
                  g_api.GetRealOutputDerivatives(g->inner, vr, nvr, order, value), 0);
}

/* ------------------------------------------------------------------ stepping */
FMI2_Export fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                                  fmi2Real communicationStepSize,
                                  fmi2Boolean noSetFMUStatePriorToCurrentPoint) {
    fmi2Status r;
    ENTER("fmi2DoStep", M_DO_STEP);
    if (!isfinite(currentCommunicationPoint))
        return reject(g, "fmi2DoStep: currentCommunicationPoint must be finite but was %g",
                      currentCommunicationPoint);
    if (!isfinite(communicationStepSize))
        return reject(g, "fmi2DoStep: communicationStepSize must be finite but was %g",
                      communicationStepSize);
    if (!(communicationStepSize > 0.0))
        return reject(g, "fmi2DoStep: communicationStepSize must be > 0 but was %g",
                      communicationStepSize);
    if (g->stop_defined &&
        currentCommunicationPoint + communicationStepSize >
            g->stop_time + 1e-9 * (g->stop_time > 1.0 ? g->stop_time
                                                      : (g->stop_time < -1.0 ? -g->stop_time : 1.0)))
        return reject(g, "fmi2DoStep: currentCommunicationPoint + communicationStepSize = %.17g is past "
                         "stopTime = %.17g (fmi2SetupExperiment)",
                      currentCommunicationPoint + communicationStepSize, g->stop_time);
    BEGIN_INNER(g);
    r = finish(g, "fmi2DoStep",
               g_api.DoStep(g->inner, currentCommunicationPoint, communicationStepSize,
                            noSetFMUStatePriorToCurrentPoint), 1);
    if (r <= fmi2Warning) g->state = S_STEP_COMPLETE;
    else if (r == fmi2Discard) g->state = S_STEP_FAILED;
    return r;
}

FMI2_Export fmi2Status fmi2CancelStep(fmi2Component c) {
    ENTER("fmi2CancelStep", M_CANCEL_STEP);
    BEGIN_INNER(g);
    return finish(g, "fmi2CancelStep", g_api.CancelStep(g->inner), 0);
}

static fmi2Status status_unavailable(Guard *g, const char *fname, int kind) {
    glog(g, fmi2Discard, "%s: status kind %d is not available (" GUARD_SYNC_NOTE ", no "
                         "asynchronous step is pending)", fname, kind);
    return fmi2Discard;
}

#define STATUS_ENTER(fname)                                                                        \
    ENTER(fname, M_GET_STATUS);                                                                    \
    if (value == NULL) return reject(g, fname ": value is NULL")

FMI2_Export fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value) {
    STATUS_ENTER("fmi2GetStatus");
    return status_unavailable(g, "fmi2GetStatus", (int)s);
}

FMI2_Export fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value) {
    STATUS_ENTER("fmi2GetRealStatus");
    if (s != fmi2LastSuccessfulTime) return status_unavailable(g, "fmi2GetRealStatus", (int)s);
    BEGIN_INNER(g);
    return finish(g, "fmi2GetRealStatus", g_api.GetRealStatus(g->inner, s, value), 1);
}

FMI2_Export fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s,
                                            fmi2Integer *value) {
    STATUS_ENTER("fmi2GetIntegerStatus");
    return status_unavailable(g, "fmi2GetIntegerStatus", (int)s);
}

FMI2_Export fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s,
                                            fmi2Boolean *value) {
    STATUS_ENTER("fmi2GetBooleanStatus");
    if (s != fmi2Terminated) return status_unavailable(g, "fmi2GetBooleanStatus", (int)s);
    BEGIN_INNER(g);
    return finish(g, "fmi2GetBooleanStatus", g_api.GetBooleanStatus(g->inner, s, value), 1);
}

FMI2_Export fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s,
                                           fmi2String *value) {
    STATUS_ENTER("fmi2GetStringStatus");
    return status_unavailable(g, "fmi2GetStringStatus", (int)s);
}
