/*
 * fmi_host.c - the version-independent parts of the FMI 2.0 and FMI 3.0 hosts (fmi_host.h), compiled into
 * fmi2_harness, fmi2_fuzz, fmi3_harness and fmi3_fuzz by fuzz/build.py.
 */
#define _GNU_SOURCE
#include "fmi_host.h"
#include "hers_hash.h"

#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define HAVE_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define HAVE_ASAN 1
#endif
#ifdef HAVE_ASAN
#include <sanitizer/allocator_interface.h>
#else
#include <malloc.h>
#endif

unsigned long host_calls, host_by_status[5];

unsigned long engine_calls(unsigned long by_status[5]) {
    memcpy(by_status, host_by_status, sizeof host_by_status);
    return host_calls;
}

/* ================================================================ failures */
static char g_trace[64][200]; /* the last calls, printed with a failure */
static unsigned g_ntrace;
static int g_verbose = -1; /* HERS_FUZZ_VERBOSE=1: print every call */

void host_trace(const char *fmt, ...) {
    va_list ap;
    char *line = g_trace[g_ntrace++ % 64];
    va_start(ap, fmt);
    vsnprintf(line, sizeof g_trace[0], fmt, ap);
    va_end(ap);
    if (g_verbose < 0) g_verbose = getenv("HERS_FUZZ_VERBOSE") && getenv("HERS_FUZZ_VERBOSE")[0] == '1';
    if (g_verbose) fprintf(stderr, "%s\n", line);
}

void host_trace_reset(void) { g_ntrace = 0; }

void host_die(const char *fmt, ...) {
    va_list ap;
    unsigned i, first = g_ntrace > 64 ? g_ntrace - 64 : 0;
    fprintf(stderr, "\n==%s-oracle== %s: the last calls were:\n", engine_tag, M.identifier);
    for (i = first; i < g_ntrace; i++) fprintf(stderr, "  %s\n", g_trace[i % 64]);
    fprintf(stderr, "==%s-oracle== VIOLATION: ", engine_tag);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n");
    fflush(stderr);
    abort();
}

void host_fail_setup(const char *fmt, ...) {
    va_list ap;
    fprintf(stderr, "%s engine: ", engine_tag);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, "\n");
    exit(2);
}

/* ================================================================ what the host set last */
Known *host_known_new(int nvars) {
    Known *k = (Known *)calloc((size_t)(nvars ? nvars : 1), sizeof *k);
    if (k == NULL) host_fail_setup("out of memory");
    return k;
}

void host_known_clear(Known *k, int nvars) {
    int i;
    if (k == NULL) return;
    for (i = 0; i < nvars; i++) {
        free(k[i].s);
        memset(&k[i], 0, sizeof k[i]);
    }
}

void host_known_free(Known *k, int nvars) {
    host_known_clear(k, nvars);
    free(k);
}

Known *host_known_copy(const Known *src, int nvars) {
    Known *k = host_known_new(nvars);
    int i;
    if (src == NULL) return k;
    for (i = 0; i < nvars; i++) {
        k[i] = src[i];
        k[i].s = NULL;
        if (src[i].s) {
            k[i].s = strdup(src[i].s);
            if (k[i].s == NULL) host_fail_setup("out of memory");
        }
    }
    return k;
}

/* ================================================================ target.tbl */
/* Decodes the hex text of target.tbl into out (at most cap - 1 bytes); "-" is the empty string. */
static void unhex(const char *hex, char *out, size_t cap) {
    size_t i = 0;
    if (strcmp(hex, "-") == 0) {
        out[0] = '\0';
        return;
    }
    while (hex[0] && hex[1] && i + 1 < cap) {
        unsigned v;
        if (sscanf(hex, "%2x", &v) != 1) break;
        out[i++] = (char)v;
        hex += 2;
    }
    out[i] = '\0';
}

/* Index of s in names[0..n), or -1. */
static int lookup(const char *s, const char *const *names, int n) {
    int i;
    for (i = 0; i < n; i++)
        if (strcmp(s, names[i]) == 0) return i;
    return -1;
}

Model M;

static const char *const CAUS_NAMES[7] = {"parameter", "calculatedParameter", "input", "output", "local",
                                          "independent", "structuralParameter"};
static const char *const VARIABILITY_NAMES[5] = {"constant", "fixed", "tunable", "discrete", "continuous"};
static const char *const INITIAL_NAMES[4] = {"-", "exact", "approx", "calculated"}; /* "-": none */

static void read_flag(const char *line) {
    static const char *const names[8] = {"canGetAndSetFMUstate", "canSerializeFMUstate",
                                         "providesDirectionalDerivative", "canInterpolateInputs",
                                         "maxOutputDerivativeOrder", "hasEventMode", "modelExchange",
                                         "scheduledExecution"};
    int *const flags[8] = {&M.can_get_set, &M.can_serialize, &M.provides_dd, &M.can_interpolate, &M.max_out_der,
                           &M.has_event_mode, &M.has_me, &M.has_se};
    char a[64];
    int v = 0, i;
    sscanf(line, "%*s %63s %d", a, &v);
    if ((i = lookup(a, names, 8)) >= 0) *flags[i] = v;
}

static void read_option(const char *line) {
    char b[64], a[4096];
    if (sscanf(line, "%*s %63s %4095s", b, a) != 2) return;
    if (strcmp(b, "libpython") == 0) snprintf(M.libpython, sizeof M.libpython, "%s", a);
    else if (strcmp(b, "stateformat") == 0)
        M.state_magic = strcmp(a, "hgs1") == 0 ? HGS1_MAGIC : strcmp(a, "hgs3") == 0 ? HGS3_MAGIC : 0u;
    else if (strcmp(b, "stub") == 0) M.stub = atoi(a);
    else if (strcmp(b, "literallog") == 0) M.literal_log = atoi(a);
    else if (strcmp(b, "foreign") == 0) M.foreign = atoi(a);
    else if (strcmp(b, "utf8") == 0) M.utf8 = atoi(a);
}

static void read_var(const char *path, const char *line, const char *const *type_names, int ntypes, int ncaus,
                     int skip_unknown, int *cap) {
    char a[4096], b[64], c[64], d[64], e[64], g[4096], h[64], i2[64], n[4096];
    EVar *v;
    if (sscanf(line, "%*s %63s %4095s %63s %63s %63s %4095s %63s %63s %4095s", b, a, c, d, e, g, h, i2, n) != 9)
        host_fail_setup("%s: bad line: %s", path, line);
    if (M.nvars == *cap) {
        *cap = *cap ? 2 * *cap : 64;
        M.vars = (EVar *)realloc(M.vars, (size_t)*cap * sizeof *M.vars);
        if (M.vars == NULL) host_fail_setup("out of memory");
    }
    v = &M.vars[M.nvars];
    memset(v, 0, sizeof *v);
    v->type = lookup(b, type_names, ntypes);
    v->causality = lookup(c, CAUS_NAMES, ncaus);
    v->variability = lookup(d, VARIABILITY_NAMES, 5);
    v->initial = lookup(e, INITIAL_NAMES, 4);
    if (v->type < 0 && skip_unknown) return; /* Enumeration (an Int64 in FMI 3.0) and others: not driven */
    if (v->type < 0 || v->causality < 0 || v->variability < 0 || v->initial < 0)
        host_fail_setup("%s: bad line: %s", path, line);
    v->vr = (uint32_t)strtoul(a, NULL, 10);
    if (strcmp(g, "-") != 0) {
        v->has_start = 1;
        if (v->type == T_STRING || strcmp(b, "Binary") == 0) {
            v->start_str = (char *)malloc(strlen(g) / 2 + 2);
            if (v->start_str == NULL) host_fail_setup("out of memory");
            unhex(g, v->start_str, strlen(g) / 2 + 2);
        } else {
            v->start = strtod(g, NULL);
        }
    }
    if (strcmp(h, "-") != 0) v->has_min = 1, v->min = strtod(h, NULL);
    if (strcmp(i2, "-") != 0) v->has_max = 1, v->max = strtod(i2, NULL);
    unhex(n, v->name, sizeof v->name);
    if (v->causality == CA_INDEPENDENT) M.time_index = M.nvars;
    if (v->causality == CA_STRUCTURAL) M.n_structural++;
    if (M.n_by_type[v->type] == MAX_VARS_PER_TYPE)
        host_fail_setup("%s: more than %d variables of type %s", path, MAX_VARS_PER_TYPE, b);
    M.by_type[v->type][M.n_by_type[v->type]++] = M.nvars;
    M.nvars++;
}

void host_read_table(const char *dir, int major, const char *const *type_names, int ntypes, int ncaus,
                     int skip_unknown) {
    char path[2200], line[8192], k[64], a[4096];
    FILE *f;
    int cap = 0;
    snprintf(path, sizeof path, "%s/target.tbl", dir);
    f = fopen(path, "r");
    if (f == NULL) host_fail_setup("cannot open %s", path);
    memset(&M, 0, sizeof M);
    M.time_index = -1;
    snprintf(M.dir, sizeof M.dir, "%s", dir);
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = '\0';
        if (sscanf(line, "%63s", k) != 1) continue;
        if (strcmp(k, "fmiVersion") == 0) {
            if (sscanf(line, "%*s %63s", a) != 1 || a[0] != '0' + major || a[1] != '.')
                host_fail_setup("%s: this engine drives FMI %d.0 only (fmiVersion %s)", path, major, a);
        } else if (strcmp(k, "modelIdentifier") == 0) {
            sscanf(line, "%*s %255s", M.identifier);
        } else if (strcmp(k, "guid") == 0) {
            sscanf(line, "%*s %4095s", a);
            unhex(a, M.id, sizeof M.id);
        } else if (strcmp(k, "flag") == 0) {
            read_flag(line);
        } else if (strcmp(k, "category") == 0) {
            if (M.ncat < 16 && sscanf(line, "%*s %4095s", a) == 1) unhex(a, M.cats[M.ncat++], sizeof M.cats[0]);
        } else if (strcmp(k, "var") == 0) {
            read_var(path, line, type_names, ntypes, ncaus, skip_unknown, &cap);
        } else if (strcmp(k, "option") == 0) {
            read_option(line);
        }
    }
    fclose(f);
    if (M.identifier[0] == '\0' || M.id[0] == '\0')
        host_fail_setup("%s lacks modelIdentifier or %s", path, major == 2 ? "guid" : "token");
}

const EVar *host_var_of(int type, uint32_t vr, int *index) {
    int j;
    for (j = 0; j < M.n_by_type[type]; j++) {
        const EVar *v = &M.vars[M.by_type[type][j]];
        if (v->vr == vr) {
            if (index) *index = M.by_type[type][j];
            return v;
        }
    }
    return NULL;
}

int host_tracked(const EVar *v) {
    return (v->causality == CA_INPUT || v->causality == CA_PARAMETER) && v->variability != VA_CONSTANT;
}

int host_is_utf8(const char *s) {
    const unsigned char *p = (const unsigned char *)s;
    while (*p) {
        unsigned c = *p++, n, cp, k;
        if (c < 0x80) continue;
        n = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : 1;
        if (c < 0xC2 || c > 0xF4) return 0;
        cp = c & (0x3Fu >> n);
        for (k = 0; k < n; k++, p++) {
            if ((*p & 0xC0) != 0x80) return 0;
            cp = cp << 6 | (*p & 0x3Fu);
        }
        if ((n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
            return 0;
    }
    return 1;
}

/* ================================================================ serialized states */
/* Recomputes the trailer of d (n >= 8 bytes) for id. */
static void seal(uint8_t *d, size_t n, const char *id) {
    hers_put_be32(d + n - 8, hers_fnv1a(id));
    hers_put_be32(d + n - 4, hers_crc32(d, n - 4));
}

int host_sealed(const Envelope *e, const uint8_t *d, size_t n) {
    return e->magic && n >= e->header + HOST_ENVELOPE_TRAILER && hers_get_be32(d) == e->magic &&
           hers_get_be32(d + n - 8) == hers_fnv1a(e->id) && hers_get_be32(d + n - 4) == hers_crc32(d, n - 4);
}

int host_state_of_word(unsigned w, const int *of_bit, int nbits) {
    int i;
    for (i = 0; i < nbits; i++)
        if (w == 1u << i) return of_bit[i];
    return 0;
}

static uint8_t *alloc_bytes(size_t n) {
    uint8_t *d = (uint8_t *)malloc(n ? n : 1);
    if (d == NULL) host_fail_setup("out of memory");
    return d;
}

void host_mutate(const Envelope *e, int m, const uint8_t *blob, size_t blob_n, int blob_taken, unsigned arg,
                 unsigned x, const uint8_t *raw, size_t nraw, Mutant *out) {
    const size_t hd = e->header, tr = HOST_ENVELOPE_TRAILER;
    uint8_t *buf;
    size_t n;
    memset(out, 0, sizeof *out);
    if (m == 3 || (m == 6 && blob == NULL)) {
        out->d = alloc_bytes(nraw);
        out->n = nraw;
        if (nraw) memcpy(out->d, raw, nraw);
        out->corrupt = 1;
        if (host_sealed(e, out->d, nraw)) { /* a valid envelope by chance (or a fuzzer that learnt the CRC) */
            out->corrupt = 0, out->forged = 1, out->taken = e->state_of(hers_get_be32(out->d + 4));
            out->bad_word = out->taken == 0;
        }
        return;
    }
    if (m == 7 || m == 8) {
        out->d = alloc_bytes(1);
        out->corrupt = 1;
        out->null_ptr = m == 8;
        return;
    }
    n = blob_n;
    if (m == 10) n += 1 + arg % 64;
    buf = alloc_bytes(n);
    memset(buf, (int)(x & 0xFF), n ? n : 1);
    memcpy(buf, blob, blob_n);
    out->d = buf;
    out->taken = blob_taken;
    switch (m) {
    case 1: n = blob_n ? arg % blob_n : 0; out->corrupt = 1; break;
    case 4:
        if (e->magic && n > hd + tr) {
            buf[hd + arg % (n - hd - tr)] ^= (uint8_t)(x | 1u);
            seal(buf, n, e->id);
            out->forged = 1;
            break;
        }
        /* fall through: without an envelope, a byte flipped as by mutation 2 */
    case 2:
        if (n) {
            buf[arg % n] ^= (uint8_t)(x | 1u);
            out->corrupt = 1;
        }
        break;
    case 5:
        if (e->magic && n >= hd + tr) {
            unsigned w = (x & 0x80u) ? (1u << (arg % 10)) : arg;
            hers_put_be32(buf + 4, w);
            seal(buf, n, e->id);
            out->forged = 1;
            out->taken = e->state_of(w);
            out->bad_word = out->taken == 0;
        } else if (n) {
            buf[0] ^= 0x5A;
            out->corrupt = 1;
        }
        break;
    case 6:
        if (e->magic && n >= hd + tr) seal(buf, n, e->other_id);
        else if (n) buf[n - 1] ^= 0x01;
        out->corrupt = 1;
        break;
    case 9:
        if (e->magic && n >= hd + tr) {
            memmove(buf + hd, buf + n - tr, tr);
            n = hd + tr;
            seal(buf, n, e->id);
            out->forged = 1;
        } else {
            n = n / 2;
            out->corrupt = 1;
        }
        break;
    case 10: out->corrupt = 1; break;
    case 13: /* the time of an FMI 3.0 envelope (bytes 8-15) NaN, inf or huge, resealed */
        if (e->magic && hd >= 16 && n >= hd + tr) {
            static const double odd[4] = {NAN, INFINITY, -INFINITY, 1e300};
            memcpy(buf + 8, &odd[arg % 4], 8);
            seal(buf, n, e->id);
            out->forged = 1;
        }
        break;
    default: break;
    }
    out->n = n;
}

/* ================================================================ hostile values */
double host_real_value(unsigned sel, const EVar *v, const uint8_t raw[8]) {
    static const double fixed[] = {0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 1e-300, 5e-324, DBL_MIN, DBL_MAX, -DBL_MAX,
                                   1e300, -1e300, 1e6, 2e6, -2e6, -2e9, 12345.0, 1e-9, 1e-3, 42.0, 1e15,
                                   9007199254740993.0, 0.1, NAN, -NAN, INFINITY, -INFINITY};
    const size_t nf = sizeof fixed / sizeof fixed[0];
    double x;
    sel %= (unsigned)(nf + 6); /* 34: host_read_real reads the raw bytes for the last */
    if (sel < nf) return fixed[sel];
    switch (sel - nf) {
    case 0: return v && v->has_start ? v->start : 0.0;
    case 1: return v && v->has_min ? v->min : -1.0;
    case 2: return v && v->has_max ? v->max : 1.0;
    case 3: return v && v->has_min ? nextafter(v->min, -INFINITY) : -0.5;
    case 4: return v && v->has_max ? nextafter(v->max, INFINITY) : 0.75;
    default: memcpy(&x, raw, 8); return x;
    }
}

int32_t host_int_value(unsigned sel, const EVar *v, const uint8_t raw[4]) {
    static const int32_t fixed[7] = {0, 1, -1, 2, 42, INT32_MAX, INT32_MIN};
    int32_t x;
    if (sel % 12 < 7) return fixed[sel % 12];
    switch (sel % 12) {
    case 7: return v && v->has_start ? (int32_t)v->start : 3;
    case 8: return v && v->has_min && v->min > INT32_MIN ? (int32_t)v->min - 1 : -7;
    case 9: return v && v->has_max && v->max < INT32_MAX ? (int32_t)v->max + 1 : 7;
    default: memcpy(&x, raw, 4); return x;
    }
}

static char g_long_string[1500];

const char *host_string_value(unsigned sel, const EVar *v) {
    if (g_long_string[0] == '\0') {
        memset(g_long_string, 'x', sizeof g_long_string - 1);
        memcpy(g_long_string + 100, "%s%n%d", 6);
    }
    switch (sel % 8) {
    case 0: return "";
    case 1: return "x";
    case 2: return v && v->start_str ? v->start_str : "start";
    case 3: return g_long_string;
    case 4: return "100% %s %n %d";
    case 5: return "\xff\xfe not utf-8 \xc3";
    case 6: return "caf\xc3\xa9 \xe2\x82\xac";
    default: return NULL;
    }
}

/* ================================================================ the fuzz input */
unsigned host_u8(Reader *r) { return r->i < r->n ? r->p[r->i++] : 0u; }

void host_raw(Reader *r, uint8_t *out, size_t n) {
    size_t i;
    for (i = 0; i < n; i++) out[i] = (uint8_t)host_u8(r);
}

double host_pick_time(Reader *r, double t_next) {
    static const double odd[5] = {0.0, -1.0, 1e300, NAN, INFINITY};
    unsigned b = host_u8(r) % 12;
    uint8_t x[8] = {0};
    double t;
    if (b < 5) return isnan(t_next) ? 0.0 : t_next;
    if (b < 10) return odd[b - 5];
    if (b == 10) return isnan(t_next) ? 0.0 : t_next + 0.5;
    host_raw(r, x, 8);
    memcpy(&t, x, 8);
    return t;
}

double host_pick_step(Reader *r) {
    static const double hs[] = {1e-3, 1e-3, 0.01, 0.1, 1.0, 0.0, -0.0, -1e-3, 1e-300, 5e-324, DBL_MIN, 1e-9,
                                1e3, 1e300, INFINITY, -INFINITY, NAN};
    unsigned b = host_u8(r);
    uint8_t x[8] = {0};
    double h;
    if (b < 240) return hs[b % (sizeof hs / sizeof hs[0])];
    host_raw(r, x, 8);
    memcpy(&h, x, 8);
    return h;
}

/* A selector byte, then 8 (Real) or 4 (Integer) raw bytes if it selects "raw". */
double host_read_real(Reader *r, const EVar *v) {
    unsigned sel = host_u8(r);
    uint8_t x[8] = {0};
    if (sel % 34 == 33) host_raw(r, x, 8);
    return host_real_value(sel, v, x);
}

int32_t host_read_int(Reader *r, const EVar *v) {
    unsigned sel = host_u8(r);
    uint8_t x[4] = {0};
    if (sel % 12 >= 10) host_raw(r, x, 4);
    return host_int_value(sel, v, x);
}

/* ================================================================ leak per instantiate/free cycle */
static size_t heap_in_use(void) { /* live heap bytes (ASan's allocator, else mallinfo2) */
#ifdef HAVE_ASAN
    return __sanitizer_get_current_allocated_bytes();
#else
    struct mallinfo2 mi = mallinfo2();
    return mi.uordblks + mi.hblkhd;
#endif
}

static long rss_kb(void) { /* resident set size */
    FILE *f = fopen("/proc/self/statm", "r");
    long pages = 0, resident = 0;
    if (f == NULL) return 0;
    if (fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    fclose(f);
    return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

double engine_cycles(int warmup, int cycles, double *rss_per_cycle) {
    int i;
    size_t h0, h1;
    long r0, r1;
    for (i = 0; i < warmup; i++) battery_cycle();
    h0 = heap_in_use();
    r0 = rss_kb();
    for (i = 0; i < cycles; i++) battery_cycle();
    h1 = heap_in_use();
    r1 = rss_kb();
    if (rss_per_cycle) *rss_per_cycle = (double)(r1 - r0) * 1024.0 / cycles;
    return ((double)h1 - (double)h0) / cycles;
}
