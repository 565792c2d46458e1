/*
 * fmu_core.c - the version-independent rules of the FMI shells (see fmu_core.h).
 */
#include "fmu_core.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "hers_hash.h"

#define CORE_MSG_MAX 5120 /* the longest message a version asks for */

void core_init(FmuCore *core, const FmuVersion *ver, unsigned state, int logging_on) {
    core->ver = ver;
    core->state = state;
    core->worst = CORE_OK;
    core->logging_on = logging_on ? 1 : 0;
    core->stop_defined = 0;
    core->stop_time = 0.0;
    core->states = NULL;
}

const char *core_state_name(const FmuCore *core, unsigned state) {
    unsigned bit = 0;
    if (state == 0 || (state & (state - 1)) != 0) return "unknown";
    while (!(state & 1u)) state >>= 1, bit++;
    return core->ver->state_names[bit] ? core->ver->state_names[bit] : "unknown";
}

static void vlog(const FmuCore *core, int status, size_t max, const char *fmt, va_list ap) {
    char buf[CORE_MSG_MAX];
    vsnprintf(buf, max < sizeof buf ? max : sizeof buf, fmt, ap);
    core->ver->emit(core, status, NULL, buf);
}

void core_log(const FmuCore *core, int status, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vlog(core, status, core->ver->log_max, fmt, ap);
    va_end(ap);
}

void core_set_error(FmuCore *core) {
    if (core->state != core->ver->fatal) core->state = core->ver->error;
}

int core_reject(FmuCore *core, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vlog(core, CORE_ERROR, core->ver->reject_max, fmt, ap);
    va_end(ap);
    core_set_error(core);
    return CORE_ERROR;
}

int core_allowed(FmuCore *core, const char *fname, unsigned mask) {
    if (core->state & mask) return 1;
    if (core->state == core->ver->fatal)
        core_log(core, CORE_ERROR, "%s is not allowed in state fatal (%s)", fname, core->ver->fatal_rule);
    else
        core_reject(core, "%s is not allowed in state %s", fname, core_state_name(core, core->state));
    return 0;
}

int core_finish(FmuCore *core, int r) {
    if (core->worst >= CORE_DISCARD && core->worst > r) r = core->worst;
    if (r == CORE_ERROR) core_set_error(core);
    if (r == CORE_FATAL) core->state = core->ver->fatal;
    return r;
}

int core_check_experiment(FmuCore *core, const char *fname, int tolerance_defined, double tolerance,
                          double start_time, int stop_time_defined, double stop_time) {
    if (!isfinite(start_time))
        return core_reject(core, "%s: startTime must be finite but was %g", fname, start_time);
    if (tolerance_defined && !isfinite(tolerance))
        return core_reject(core, "%s: tolerance must be finite but was %g", fname, tolerance);
    if (stop_time_defined && !(isfinite(stop_time) && stop_time >= start_time))
        return core_reject(core, "%s: stopTime must be finite and >= startTime = %g but was %g", fname, start_time,
                           stop_time);
    return CORE_OK;
}

int core_check_step(FmuCore *core, const char *fname, double t, double h, const char *stop_from) {
    double stop = core->stop_time;
    if (!isfinite(t)) return core_reject(core, "%s: currentCommunicationPoint must be finite but was %g", fname, t);
    if (!isfinite(h)) return core_reject(core, "%s: communicationStepSize must be finite but was %g", fname, h);
    if (!(h > 0.0)) return core_reject(core, "%s: communicationStepSize must be > 0 but was %g", fname, h);
    /* relative 1e-9 past the stop time is allowed, for hosts that sum the step sizes */
    if (core->stop_defined && t + h > stop + 1e-9 * (stop > 1.0 ? stop : (stop < -1.0 ? -stop : 1.0)))
        return core_reject(core, "%s: currentCommunicationPoint + communicationStepSize = %.17g is past stopTime = "
                           "%.17g (%s)", fname, t + h, stop, stop_from);
    return CORE_OK;
}

int core_check_categories(FmuCore *core, const char *fname, size_t n, const char *const categories[]) {
    size_t i;
    if (n > 0 && categories == NULL)
        return core_reject(core, "%s: categories is NULL but nCategories = %lu", fname, (unsigned long)n);
    for (i = 0; i < n; i++)
        if (categories[i] == NULL) return core_reject(core, "%s: categories[%lu] is NULL", fname, (unsigned long)i);
    return CORE_OK;
}

/* ------------------------------------------------------------------------------ FMU states */
static void unlink_state(FmuStateLink *w) {
    if (w->owner == NULL) return;
    if (w->prev) w->prev->next = w->next;
    else w->owner->states = w->next;
    if (w->next) w->next->prev = w->prev;
    w->owner = NULL, w->prev = w->next = NULL;
}

/* FMI 2.0 section 2.1.5, FMI 3.0 section 2.3.1: freeing an instance frees all the memory its functions
 * allocated, the FMU states the host did not free included */
void core_own_state(FmuCore *core, FmuStateLink *w) {
    unlink_state(w);
    w->owner = core;
    w->next = core->states;
    if (core->states) core->states->prev = w;
    core->states = w;
}

void *core_checked(void *p, uint32_t magic) {
    return (p != NULL && *(const uint32_t *)p == magic) ? p : NULL;
}

void core_drop_state(FmuStateLink *w) {
    unlink_state(w);
    w->magic = 0;
    free(w);
}

void core_free_states(FmuCore *core, void (*release)(FmuCore *core, FmuStateLink *link)) {
    while (core->states != NULL) {
        FmuStateLink *w = core->states;
        if (release) release(core, w);
        core_drop_state(w);
    }
}

/* ------------------------------------------------------------------------------ serialized states */
void core_seal_header(unsigned char *out, uint32_t magic, unsigned state) {
    hers_put_be32(out, magic);
    hers_put_be32(out + 4, (uint32_t)state);
}

void core_seal(unsigned char *out, size_t size, const char *token) {
    hers_put_be32(out + size - CORE_SER_TRAILER, hers_fnv1a(token));
    hers_put_be32(out + size - 4, hers_crc32(out, size - 4));
}

int core_open(FmuCore *core, const char *fname, const unsigned char *in, size_t size, size_t header,
              uint32_t magic, const char *token, const char *what, unsigned allowed, unsigned *state) {
    uint32_t st;
    if (size < header + CORE_SER_TRAILER || hers_get_be32(in) != magic)
        return core_reject(core, "%s: not a serialized state of this FMU (bad header)", fname);
    if (hers_get_be32(in + size - CORE_SER_TRAILER) != hers_fnv1a(token))
        return core_reject(core, "%s: the serialized state belongs to another FMU (%s differs from %s) or is "
                           "truncated", fname, what, token);
    if (hers_get_be32(in + size - 4) != hers_crc32(in, size - 4))
        return core_reject(core, "%s: the serialized state is corrupted (CRC-32 mismatch)", fname);
    st = hers_get_be32(in + 4);
    /* one state in which a state can have been taken */
    if (st == 0 || (st & (st - 1)) != 0 || !(st & allowed))
        return core_reject(core, "%s: invalid FMI state %u in serialized state", fname, (unsigned)st);
    *state = st;
    return CORE_OK;
}
