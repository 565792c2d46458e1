/*
 * fmi_host.h - what the FMI 2.0 host (fmi2_engine.c) and the FMI 3.0 host (fmi3_engine.c) share: the
 * engine interface the harness and the libFuzzer target call, the variable record of target.tbl, the
 * call-history ring and the violation report, target.tbl text helpers, the record of values set last, the
 * envelope of serialized states and their mutations, the hostile value lists, the byte reader of the fuzz
 * input and the heap and RSS probes.
 *
 * Everything here is independent of the FMI version: the oracle's verdict, the calls on instances, FMU
 * states and serialized states, the decoder and the battery's frame; each engine gives its API table (api_*),
 * the calls only its version has and the rules where the versions differ (R).  The byte reader and the value lists define the encoding of the committed corpora
 * (fuzz/corpus/, mirrored by fuzz/seeds.py): changing them changes what every corpus input means.
 */
#ifndef FMI_HOST_H
#define FMI_HOST_H

#include <stddef.h>
#include <stdint.h>

/* ---------------------------------------------------------------- the engine (fmi2_engine.c, fmi3_engine.c) */
/* "fmi2" or "fmi3": names the engine in messages and the tools in their usage lines. */
extern const char engine_tag[];

/* Loads target_dir (target.tbl, the binary, whatever the engine needs first).  Exits with a message on
 * failure. */
void engine_load(const char *target_dir);

/* The modelIdentifier of the loaded target (for the summary). */
const char *engine_identifier(void);

/* Decodes bytes into a sequence of FMI calls and runs it (at most max_ops calls), then frees everything
 * and checks the accounting.  Aborts on a violation. */
void engine_run(const uint8_t *data, size_t size, int max_ops);

/* Runs what the first instance loads, before fuzzing, so that coverage counters and one-time allocations
 * are not attributed to the first input. */
void engine_warm_up(void);

/* Before exit: lets pythonfmu finalize Python while its globals are alive (see fmi2_engine.c). */
void engine_shutdown(void);

/* The deterministic battery of the harness (prints nothing; the harness prints the summary line). */
void engine_battery(void);

/* Instantiate/free cycles (battery_cycle): returns live heap bytes grown per cycle after warm-up cycles (and
 * the RSS bytes in *rss_per_cycle unless NULL). */
double engine_cycles(int warmup, int cycles, double *rss_per_cycle);

/* Number of FMI calls made so far and of calls per status (0..4) (for the summary). */
unsigned long engine_calls(unsigned long by_status[5]);

/* ---------------------------------------------------------------- the FMU as target.tbl describes it */
#define MAX_VARS_PER_TYPE 1024 /* more is refused at setup, never dropped: a dropped variable reads as unknown */
#define MAX_TYPES 14           /* FMI 3.0 has 14 variable types, FMI 2.0 four */

/* the four types the engines set and read back, the same index in both versions (the FMI 3.0 engine calls
 * the others, from T_MAIN on, as "other types") */
enum { T_REAL = 0, T_INTEGER, T_BOOLEAN, T_STRING, T_MAIN };
/* causality (FMI 3.0 adds structuralParameter), variability and initial are spelled alike in both */
enum { CA_PARAMETER = 0, CA_CALCULATED, CA_INPUT, CA_OUTPUT, CA_LOCAL, CA_INDEPENDENT, CA_STRUCTURAL };
enum { VA_CONSTANT = 0, VA_FIXED, VA_TUNABLE, VA_DISCRETE, VA_CONTINUOUS };
enum { IN_NONE = 0, IN_EXACT, IN_APPROX, IN_CALCULATED };

typedef struct {
    int type, causality, variability, initial;
    uint32_t vr; /* fmi2ValueReference / fmi3ValueReference */
    int has_start, has_min, has_max;
    double start, min, max; /* numbers (Integer/Boolean as double) */
    char *start_str;        /* String (and FMI 3.0 Binary) start */
    char name[128];
} EVar;

#define HGS1_MAGIC 0x48475331u /* the guard's serialized states */
#define HGS3_MAGIC 0x48475333u /* fmus/native's FMI 3.0 states */

typedef struct {
    char dir[2048], so_path[2400], resource[2600];
    char identifier[256], id[256]; /* modelIdentifier, GUID / instantiation token */
    int can_get_set, can_serialize, provides_dd, can_interpolate, max_out_der, has_event_mode, has_me, has_se;
    int ncat;
    char cats[16][64];
    int nvars, time_index, n_structural;
    EVar *vars;
    int by_type[MAX_TYPES][MAX_VARS_PER_TYPE]; /* indices into vars, per type */
    int n_by_type[MAX_TYPES];
    /* options (fuzz/build.py) */
    char libpython[2048]; /* dlopen'ed RTLD_GLOBAL before the FMU (pythonfmu needs it) */
    unsigned state_magic; /* serialized states: magic, FMI state word, ..., id hash, CRC-32 (0: unknown) */
    int stub;             /* the inner library is fuzz/stub_fmi2.c (fault injection, accounting) */
    int literal_log;      /* messages are literal text with every '%' doubled (the guard) */
    int foreign;          /* the FMU recognises foreign instance / FMU state pointers */
    int utf8;             /* the FMU refuses strings that are not UTF-8 with an error */
} Model;

extern Model M;

/* Reads dir/target.tbl into M for an engine of FMI major version `major` whose variable types target.tbl
 * names type_names[0..ntypes) and whose causalities are the first ncaus; a variable of another type is
 * skipped if skip_unknown, else refused.  Exits with a message on failure. */
void host_read_table(const char *dir, int major, const char *const *type_names, int ntypes, int ncaus,
                     int skip_unknown);

/* The variable of type `type` with value reference vr (and its index in M.vars), or NULL. */
const EVar *host_var_of(int type, uint32_t vr, int *index);

/* An input or a parameter that is not constant: the host knows what it was set to last. */
int host_tracked(const EVar *v);

/* ---------------------------------------------------------------- what the host set last */
/* Per variable (an array of nvars, indexed like the model's variables): the value last set successfully,
 * which a get must read back bit for bit. */
typedef struct {
    unsigned char known;
    double r;  /* Real / Float64 */
    int32_t i; /* Integer / Int32 */
    int b;     /* Boolean */
    char *s;   /* String (owned) */
} Known;

Known *host_known_new(int nvars);                  /* nothing known; exits on out of memory */
void host_known_clear(Known *k, int nvars);        /* forget every value (k may be NULL) */
void host_known_free(Known *k, int nvars);         /* k may be NULL */
Known *host_known_copy(const Known *src, int nvars); /* a deep copy (src NULL: nothing known) */

/* ---------------------------------------------------------------- calls counted by status */
extern unsigned long host_calls, host_by_status[5];

/* ---------------------------------------------------------------- failures */
/* Records a call in the ring of the last 64 calls (HERS_FUZZ_VERBOSE=1 also prints it). */
void host_trace(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Empties the ring (a new call sequence). */
void host_trace_reset(void);

/* An oracle violation: prints the last calls and the violation, then aborts. */
void host_die(const char *fmt, ...) __attribute__((format(printf, 1, 2), noreturn));

/* A setup failure (bad target, out of memory): prints the message and exits with status 2. */
void host_fail_setup(const char *fmt, ...) __attribute__((format(printf, 1, 2), noreturn));

/* RFC 3629 UTF-8 (no overlong forms, no surrogates, at most U+10FFFF): what FMI strings are. */
int host_is_utf8(const char *s);

/* ---------------------------------------------------------------- serialized states */
/* The envelope of a serialized state, as the guard (HGS1) and fmus/native's fmi3_api.c write it: magic (4
 * bytes, big endian), FMI state word (4), header - 8 more bytes, the payload, then the trailer: FNV-1a of
 * the GUID / instantiation token (4) and CRC-32 of everything before it (4). */
#define HOST_ENVELOPE_TRAILER 8
typedef struct {
    unsigned magic;                 /* 0: the FMU's states are opaque, every mutation is a plain corruption */
    size_t header;                  /* bytes before the payload (>= 8) */
    const char *id;                 /* the GUID / instantiation token the trailer hashes */
    const char *other_id;           /* another FMU's, for a state sealed for the wrong FMU */
    int (*state_of)(unsigned word); /* the oracle state of an FMI state word (0: none the FMU can be in) */
} Envelope;

/* An envelope's FMI state word -> oracle state: of_bit[i] if w is bit i (i < nbits), else 0 */
int host_state_of_word(unsigned w, const int *of_bit, int nbits);

/* 1 if d is a state in a valid envelope for e->id (never if e->magic is 0). */
int host_sealed(const Envelope *e, const uint8_t *d, size_t n);

/* A serialized state offered to fmi2DeSerializeFMUstate / fmi3DeserializeFMUState. */
typedef struct {
    uint8_t *d;   /* malloc'ed (at least 1 byte), the caller frees it */
    size_t n;
    int corrupt;  /* not a state the FMU wrote, nor a valid envelope */
    int forged;   /* a valid envelope around bytes the FMU did not write */
    int taken;    /* the oracle state the bytes are of (0: none the FMU can be in) */
    int bad_word; /* a valid envelope whose FMI state word is none the FMU can be in */
    int null_ptr; /* offer NULL instead of d */
} Mutant;

/* Mutation m of a serialized state (the fuzz input's OP_DESERIALIZE): 3 the raw bytes raw[0..nraw) (or
 * 6 without a blob, blob NULL); 7 an empty buffer, 8 a NULL pointer; of the blob (blob_n bytes of state
 * blob_taken): 1 truncated, 2 a byte flipped, 4 a payload byte flipped and resealed, 5 another FMI state
 * word, resealed, 6 sealed for another FMU, 9 the payload cut out, resealed, 10 grown by 1-64 bytes of x,
 * 13 the time of an FMI 3.0 envelope (bytes 8-15) NaN, inf or huge, resealed; any other m: the blob as it
 * is (11 and 12 are h_deserialize's).  Without an envelope the resealing mutations corrupt the bytes. */
void host_mutate(const Envelope *e, int m, const uint8_t *blob, size_t blob_n, int blob_taken, unsigned arg,
                 unsigned x, const uint8_t *raw, size_t nraw, Mutant *out);

/* ---------------------------------------------------------------- hostile values */
/* A Float64/Real by selector: fixed values, NaN, infinities, the variable's start, min, max and the
 * numbers just outside them, or the 8 raw bytes. */
double host_real_value(unsigned sel, const EVar *v, const uint8_t raw[8]);

/* An Int32/Integer by selector: fixed values, the limits, the variable's start and just outside its
 * range, or the 4 raw bytes. */
int32_t host_int_value(unsigned sel, const EVar *v, const uint8_t raw[4]);

/* A string by selector: empty, long, format directives, not UTF-8, UTF-8, NULL, the start. */
const char *host_string_value(unsigned sel, const EVar *v);

/* ---------------------------------------------------------------- the fuzz input */
typedef struct {
    const uint8_t *p;
    size_t n, i;
} Reader;

/* The next byte, 0 past the end (so every input decodes to a whole call sequence). */
unsigned host_u8(Reader *r);
void host_raw(Reader *r, uint8_t *out, size_t n);

/* A communication point near t_next (NaN: none yet) or a hostile one. */
double host_pick_time(Reader *r, double t_next);

/* A step size, legal or hostile. */
double host_pick_step(Reader *r);

/* A Real value: a selector byte, then 8 raw bytes if it selects "raw" (every read is sequenced, so the
 * encoding does not depend on the compiler's order of evaluation; fuzz/seeds.py mirrors it). */
double host_read_real(Reader *r, const EVar *v);
int32_t host_read_int(Reader *r, const EVar *v);

/* ---------------------------------------------------------------- what the host holds */
#define NSLOTS 3  /* instances alive at once */
#define NSTATES 4 /* FMU states held by the host */
#define NBLOBS 3  /* serialized states held by the host */
#define MAXN 8    /* value references per get/set call */

/* the oracle states both versions have (bits); each engine adds its two others (4 and 8) */
enum { ST_INST = 1, ST_INIT = 2, ST_TERM = 16, ST_ERR = 32, ST_FATAL = 64 };

typedef struct {
    int live, state, cbmode, event_mode, early_return, stop_defined, time_known;
    double stop, t_next, time; /* time: what the independent variable reads (FMI 3.0) */
    void *c;                   /* fmi2Component / fmi3Instance */
    char name[64];
    int msgs, worst_msg; /* messages of the current call */
    Known *known;        /* per variable: the value last set successfully */
} Slot;

typedef struct {
    int used, owner, taken, tainted, time_known;
    double time;
    void *s; /* fmi2FMUstate / fmi3FMUState */
    Known *snap;
} HState;

typedef struct {
    int used, taken, time_known;
    double time;
    uint8_t *d;
    size_t n;
    Known *snap;
} Blob;

extern Slot g_slot[NSLOTS];
extern HState g_state[NSTATES];
extern Blob g_blob[NBLOBS];

/* ---------------------------------------------------------------- what an engine gives the host */
/* The functions both versions have, first in each engine's list of functions (Fn). */
enum { F_INSTANTIATE, F_FREE, F_DEBUG, F_EXIT, F_TERMINATE, F_RESET, F_GET_STATE, F_SET_STATE, F_FREE_STATE,
       F_SER_SIZE, F_SER, F_DESER, F_DO_STEP, F_HOST_N };

/* How the versions' rules differ where the host applies them. */
typedef struct {
    int step;              /* the oracle state of stepping (stepComplete / stepMode) */
    Envelope env;          /* of serialized states (env.magic 0: opaque) */
    const char *env_words; /* "the HGS1 header and trailer": named when a size is below them */
    int size_twice;        /* ask the serialized size twice: an exact-size rule needs one answer */
    int small_refused;     /* a buffer smaller than the size must be refused */
    int sealed_written;    /* every blob written must be in a valid envelope */
    int null_buf;          /* serializedState NULL (and the size's NULL) is among the serialize cases */
    int bad_word_any;      /* a resealed state with no valid FMI state word is refused, whatever made it */
    int taint_forged;      /* an accepted forged state is unpredictable too */
    int mutations;         /* OP_DESERIALIZE: mutations 0 .. mutations - 1 */
    int vr_time;           /* pick_vr can pick the independent variable */
    void (*unpredictable)(int k); /* after an accepted tainted state: checks and frees the instance;
                                   * NULL: the instance is freed before the state is applied */
    int battery_calls;     /* battery_call(f) for f < battery_calls */
    int bool_values;       /* the battery sets Booleans to the first bool_values of their values */
    int setup_cases;       /* the bad arguments of h_setup the battery tries */
    int cycle_state;       /* the leak cycle gets an FMU state and leaves it to the FMU's free instance */
    int event;             /* the oracle state of event mode (0: none), where the step mode's setters apply */
    const char *st4, *st8; /* the names of the engine's own states 4 and 8 */
    int discard_state;     /* the state a discarded step leaves (0: the state before the call) */
    const char *sm_ref;    /* the section a state machine violation cites */
    const char *instance;  /* "component" (FMI 2.0) or "instance" (FMI 3.0), in messages */
    int bad_calls;         /* h_bad's calls: api_bad(c, fn) for fn < bad_calls */
    int set_fn[4], get_fn[4];               /* Fn of the setter and getter of each main type */
    const char *set_name[4], *get_name[4];  /* their names */
    int n_values;                           /* the getters and setters take nValues (FMI 3.0) */
    int setup_fn, setup_state;              /* h_setup's Fn and the state it leads to (0: the same) */
    size_t bool_size;                       /* of fmi2Boolean / fmi3Boolean */
    int (*bool_of)(unsigned byte);          /* the Boolean a selector byte gives (a hostile one in FMI 2.0) */
    /* a getter's extra check of a value (NULL: none) */
    void (*check_read)(const Slot *s, const EVar *v, int idx, const Known *got, const char *what);
} Rules;

extern Rules R;

/* Per function of the engine (Fn): its name, the states where FMI allows it, and whether it may return
 * fmi2Discard / fmi3Discard (FMI 3.0: every function). */
typedef struct {
    const char *name;
    int mask, discard_ok;
} FnInfo;
extern FnInfo FN[];
extern int host_any_fatal; /* an instance returned fmi2Fatal / fmi3Fatal in this sequence */

/* Each engine defines these: the FMU's functions with the host's types (status as int), the name of
 * function f, and the oracle's verdict on one call (1: allowed and OK or Warning). */
const char *status_name(int st);
void api_free_instance(void *c);
int api_set_debug(void *c, int on, size_t n, const char *const *cats);
int api_get_state(void *c, void **st);
int api_set_state(void *c, void *st);
int api_free_state(void *c, void **st);
int api_ser_size(void *c, void *st, size_t *size);
int api_serialize(void *c, void *st, uint8_t *buf, size_t n);
int api_deserialize(void *c, const uint8_t *buf, size_t n, void **st);
int h_do_step(int k, double t, double h, int no_prior, int null_mode);
void h_version(void);
int h_instantiate_default(int k, int logging); /* a co-simulation instance, valid arguments */
int h_init(int k, int tol_def, double tol, double start, int stop_def, double stop); /* to initializationMode */
int engine_op(Reader *r, unsigned op, int k); /* the engine's own ops (0: not one) */
void battery_call(int f, int si, const uint32_t vr[2]); /* call f in battery_state(si) (vr: of type f % 4) */
void battery_blobs(void);     /* every mutation of the serialized state in blob 0 of state 0 */
void battery_instances(void); /* several instances, instantiate variants, NULL and foreign instances */
void end_sequence(void);                       /* frees everything, checks the accounting */

/* ---------------------------------------------------------------- the calls the host makes itself */
int h_simple(int k, int f);
int h_setup(int k, int tol_def, double tol, double start, int stop_def, double stop);
int host_step_expect(const Slot *s, double t, double h); /* a step from t by h must be refused (bad, past stop) */
void h_bad(int which, int fn);
void h_free_instance(int k);
int h_debug(int k, int on, int ncat_mode);
int h_get_state(int k, int j, int mode);  /* 0 into state j (overwrite if held), 1 NULL, 2 *FMUstate foreign */
int h_set_state(int k, int j, int mode);  /* 0 state j, 1 NULL, 2 foreign */
int h_free_state(int k, int j, int mode); /* 0 state j, 1 NULL, 2 *pointer NULL, 3 foreign */
int h_ser_size(int k, int j, int mode, size_t *out); /* 0 state j, 1 size NULL, 2 state NULL, 3 foreign */
/* delta: buffer = size + delta; TINY + n: n bytes; BAD_STATE + m: state NULL / foreign; NULL_BUF */
#define TINY 100000
#define BAD_STATE 200000
#define NULL_BUF 300000
int h_serialize(int k, int j, int b, int delta);
int h_deserialize(int k, int b, int m, unsigned arg, unsigned x, const uint8_t *raw, size_t nraw);
/* The api_* functions of one instance, its FMU states and the values of the main types, from the engine's API
 * table A (S: "FMUstate" in FMI 2.0, "FMUState" in FMI 3.0; DESER: the deserializer's name; P: the prefix of
 * the C types; R_, I_: the names of the Real / Float64 and Integer / Int32 types); the Booleans and bytes
 * convert alike.  The engine defines VALUES(x, nv): the values argument, and nValues where the version has it. */
#define HOST_API(S, DESER, P, R_, I_)                                                                           \
    HOST_ACCESS(set, Set, const, P, R_, I_)                                                                    \
    HOST_ACCESS(get, Get, , P, R_, I_)                                                                         \
    void api_free_instance(void *c) { A.FreeInstance(c); }                                                     \
    int api_set_debug(void *c, int on, size_t n, const char *const *cats) {                                    \
        return A.SetDebugLogging(c, on != 0, n, cats);                                                         \
    }                                                                                                          \
    int api_get_state(void *c, void **st) { return A.Get##S(c, st); }                                          \
    int api_set_state(void *c, void *st) { return A.Set##S(c, st); }                                           \
    int api_free_state(void *c, void **st) { return A.Free##S(c, st); }                                        \
    int api_ser_size(void *c, void *st, size_t *size) { return A.Serialized##S##Size(c, st, size); }           \
    int api_serialize(void *c, void *st, uint8_t *buf, size_t n) { return A.Serialize##S(c, st, (void *)buf, n); } \
    int api_deserialize(void *c, const uint8_t *buf, size_t n, void **st) {                                    \
        return A.DESER(c, (const void *)buf, n, st);                                                           \
    }
#define HOST_ACCESS(sg, SG, CONST, P, R_, I_)                                                                  \
    int api_##sg(void *c, int type, const uint32_t *vrs, size_t n, CONST void *x, size_t nv) {                 \
        (void)nv;                                                                                              \
        switch (type) {                                                                                        \
        case T_REAL: return A.SG##R_(c, vrs, n, VALUES((CONST P##R_ *)x, nv));                                 \
        case T_INTEGER: return A.SG##I_(c, vrs, n, VALUES((CONST P##I_ *)x, nv));                              \
        case T_BOOLEAN: return A.SG##Boolean(c, vrs, n, VALUES((CONST P##Boolean *)x, nv));                    \
        default: return A.SG##String(c, vrs, n, VALUES((CONST P##String *)x, nv));                             \
        }                                                                                                      \
    }
/* set / get n values of a main type (values: an array of the version's C type; nv: nValues, FMI 3.0) */
int api_set(void *c, int type, const uint32_t *vrs, size_t n, const void *values, size_t nv);
int api_get(void *c, int type, const uint32_t *vrs, size_t n, void *values, size_t nv);
/* set / get with the oracle: null_vr / null_val pass NULL; nvalues_delta: nValues - n (FMI 3.0) */
int h_set(int k, int type, size_t n, const uint32_t *vrs, const void *values, int null_vr, int null_val,
          int nvalues_delta);
int h_get(int k, int type, size_t n, const uint32_t *vrs, int null_vr, int null_val, int nvalues_delta);
void host_put_bool(void *values, size_t i, int b); /* values[i] of the version's Boolean type = b */
void host_op_set(Reader *r, int one, int k);         /* the ops OP_SET (one 0) / OP_SET2 (one 1) */
void host_op_get(Reader *r, int k);                  /* the op OP_GET */
/* OP_INSTANTIATE's first three bytes (mostly valid arguments: what comes after is the interesting part):
 * the modes of name, GUID / token and resources, the callbacks' nibble *cb and the third byte *c */
void host_read_instantiate(Reader *r, int *name_mode, int *id_mode, int *res_mode, unsigned *cb, unsigned *c);
/* OP_DERIV's arguments: bytes a, b, (a >> 2) % nmod value references of Reals (returns how many), a Real */
size_t host_read_deriv(Reader *r, size_t nmod, unsigned *a, unsigned *b, uint32_t *vrs, double *value);
int api_setup(void *c, int tol_def, double tol, double start, int stop_def, double stop);
int api_simple(void *c, int f);  /* the call f of one instance argument (h_simple) */
void api_after(int k, int f);    /* the oracle's transition after api_simple(f) succeeded (not terminate, reset) */
int api_bad(void *c, int fn, void **st); /* call fn of h_bad on c (*st: what fmi2GetFMUstate returned) */
const char *fn_name(int f);
void begin(Slot *s); /* before a call on s: no message yet */
/* The oracle's verdict on one call's status: 1 if it was allowed and OK or Warning.  expect_error: the
 * arguments are invalid by the contract. */
int check(Slot *s, int f, int status, int expect_error, const char *what);
/* A new instance in slot k (the old one freed): its name, callback mode and the instantiate's message
 * count; returns the instanceName to pass (name_mode 0 normal, 1 NULL, 2 empty, 3 long, 4 not UTF-8). */
const char *host_new_instance(int k, int name_mode, int cb_mode, char *name, size_t cap);
int host_instance_up(int k, void *c, int name_mode); /* after instantiate returned c (0: NULL) */
void host_drop_states(int free_odd_only); /* the end of a sequence: states, instances and blobs */

/* ---------------------------------------------------------------- the battery (fmi_battery.c) */
int battery_state(int si);  /* instantiated, initializationMode, stepping, terminated, error (si 0-4) */
int bring_up(int k, int to); /* a new instance in oracle state `to` (0: it did not get there) */
void battery_side_by_side(int t_zero); /* instances side by side (t_zero: the last step at 0, not t_next) */
void battery_main_call(int g, const uint32_t *vr); /* the calls both versions have, g 0-13 */
void battery_bad(void);                /* NULL and foreign instances, fmi*GetVersion */
void battery_serialize_cases(void);    /* serialize and its size with odd buffers and states (battery_blobs) */
void battery_cycle(void);              /* one instantiate/free cycle of engine_cycles */

/* ---------------------------------------------------------------- the decoder */
/* the ops both versions decode alike; an engine lists its ops by these numbers (its own from OP_OWN) */
enum { OP_INSTANTIATE, OP_FREE, OP_DEBUG, OP_SETUP, OP_EXIT, OP_TERMINATE, OP_RESET, OP_GET_STATE,
       OP_SET_STATE, OP_FREE_STATE, OP_SER_SIZE, OP_SERIALIZE, OP_DESERIALIZE, OP_STEP, OP_STEP2, OP_BAD,
       OP_VERSION, OP_FAULT, OP_BRING_UP, OP_OWN };
extern const int engine_ops[];  /* op byte % engine_nops -> op */
extern const int engine_nops;
uint32_t pick_vr(Reader *r, int type);

#endif
