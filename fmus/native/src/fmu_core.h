/*
 * fmu_core.h - the co-simulation core under the FMI 2.0 and FMI 3.0 shells; it knows no FMI version.
 *
 * It holds an instance's FMI state (one bit per state, numbered by the shell), the logging switch, the
 * worst status the model logged during the present call and the stop time, and it writes the rules the
 * two versions share with the same words: a call not allowed in the present state, the checks of the
 * experiment and of a step, reject (log at error, enter the error state), the status of a call, the FMU
 * states an instance made (freed with it) and the serialized-state envelope (magic, FMI state, payload,
 * FNV-1a of the GUID or instantiation token, CRC-32).  Function and type names come from the shell.
 * Statuses are the FMI numbers, equal in both versions (HS_OK ... HS_FATAL).
 */
#ifndef FMU_CORE_H
#define FMU_CORE_H

#include <stddef.h>
#include <stdint.h>

enum { CORE_OK = 0, CORE_WARNING = 1, CORE_DISCARD = 2, CORE_ERROR = 3, CORE_FATAL = 4 };

typedef struct FmuCore FmuCore;
typedef struct FmuStateLink FmuStateLink;

/* What a shell tells the core about its version. */
typedef struct {
    const char *const *state_names; /* by bit number of the state */
    unsigned error, fatal;          /* the bits of the error and fatal states */
    const char *fatal_rule;         /* why nothing but freeing is possible in state fatal */
    size_t log_max, reject_max;     /* the longest message of core_log and core_reject, NUL included */
    /* forwards one message (literal text) to the host, filtered by the version's rules */
    void (*emit)(const FmuCore *core, int status, const char *category, const char *text);
} FmuVersion;

/* an FMU state on the list of the instance that made it (or last overwrote it); first in the shell's
 * struct, which is allocated with malloc */
struct FmuStateLink {
    uint32_t magic; /* the shell's, 0 once freed; first, as in FmuCore */
    unsigned state; /* FMI state of the instance when the FMU state was taken */
    FmuStateLink *prev, *next;
    FmuCore *owner;
};

struct FmuCore {
    uint32_t magic; /* the shell's, 0 once freed; first, so that an FMU state passed as an instance is told apart */
    const FmuVersion *ver;
    unsigned state;
    int worst;        /* worst status the model logged during the present call */
    int logging_on;
    int stop_defined; /* stopTimeDefined and stopTime of the experiment */
    double stop_time;
    FmuStateLink *states;
};

void core_init(FmuCore *core, const FmuVersion *ver, unsigned state, int logging_on);
const char *core_state_name(const FmuCore *core, unsigned state);

/* printf-style messages: core_log only logs, core_reject also enters the error state (returns CORE_ERROR) */
#if defined(__GNUC__)
#define CORE_PRINTF(i, j) __attribute__((format(printf, i, j)))
#else
#define CORE_PRINTF(i, j)
#endif
void core_log(const FmuCore *core, int status, const char *fmt, ...) CORE_PRINTF(3, 4);
int core_reject(FmuCore *core, const char *fmt, ...) CORE_PRINTF(2, 3);
void core_set_error(FmuCore *core);

/* 1 if the present state is in mask, else logs why not (and enters the error state unless fatal) */
int core_allowed(FmuCore *core, const char *fname, unsigned mask);
/* records a status the model logged during the present call */
static inline void core_logged(FmuCore *core, int status) {
    if (status > core->worst) core->worst = status;
}
/* the status of a call: at least the worst the model logged (from discard on); error and fatal enter their
 * states */
int core_finish(FmuCore *core, int status);

/* fmi2SetupExperiment / fmi3EnterInitializationMode: CORE_OK, or the rejection */
int core_check_experiment(FmuCore *core, const char *fname, int tolerance_defined, double tolerance,
                          double start_time, int stop_time_defined, double stop_time);
/* the arguments of a step; `stop_from` names the function that set the stop time */
int core_check_step(FmuCore *core, const char *fname, double t, double h, const char *stop_from);
/* fmi*SetDebugLogging: categories NULL or holding NULL */
int core_check_categories(FmuCore *core, const char *fname, size_t n, const char *const categories[]);

/* ---- FMU states --------------------------------------------------------------------------------- */
void core_own_state(FmuCore *core, FmuStateLink *link);
/* p if the instance or FMU state at p (both begin with their magic) has this magic, else NULL */
void *core_checked(void *p, uint32_t magic);
/* off its owner's list and freed */
void core_drop_state(FmuStateLink *link);
/* drops every state of the instance, after `release` (if not NULL) on each (fmiXFreeInstance frees those the
 * host did not free) */
void core_free_states(FmuCore *core, void (*release)(FmuCore *core, FmuStateLink *link));

/* ---- serialized states: header (magic, FMI state, the shell's words), payload, trailer ------------ */
#define CORE_SER_TRAILER 8 /* FNV-1a of the token, CRC-32 of everything before it */
void core_seal_header(unsigned char *out, uint32_t magic, unsigned state);
void core_seal(unsigned char *out, size_t size, const char *token); /* the trailer, once the rest is written */
/* checks the envelope of `size` bytes with a header of `header` bytes; allowed: the states a state can
 * be taken in.  Returns CORE_OK and the state, or the rejection.  what: "GUID", "instantiationToken" */
int core_open(FmuCore *core, const char *fname, const unsigned char *in, size_t size, size_t header,
              uint32_t magic, const char *token, const char *what, unsigned allowed, unsigned *state);

#endif
