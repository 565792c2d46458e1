/*
 * pyfmt.c - CPython's repr(float), str(int) and repr(str), in C99 with libc only.
 *
 * repr(float) is the shortest decimal that reads back as the same double; where two such decimals
 * of that length exist, the nearer one (CPython's dtoa, mode 0).  Found here by trying 1..17
 * significant digits with the correctly rounded "%.*e" of the C library and reading each back with
 * strtod; when the nearest p-digit decimal does not read back, its neighbour on the other side of x
 * can (at a power of two the interval of x is lopsided), so it is tried too.  The digits are then
 * laid out with CPython's rules (float_repr_style 'short', Py_DTSF_ADD_DOT_0): exponent form when
 * the decimal point position is <= -4 or > 16, otherwise fixed with at least one fractional digit.
 */
#include "strict_fp.h"
#include "pyfmt.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void ps_init(PyStr *s, char *buf, size_t cap) {
    s->buf = buf;
    s->cap = cap;
    s->len = 0;
    if (cap > 0) buf[0] = '\0';
}

void ps_catn(PyStr *s, const char *text, size_t n) {
    size_t room;
    if (s->cap == 0) return;
    room = s->cap - 1 - s->len;
    if (n > room) n = room;
    memcpy(s->buf + s->len, text, n);
    s->len += n;
    s->buf[s->len] = '\0';
}

void ps_cat(PyStr *s, const char *text) { ps_catn(s, text, strlen(text)); }
void ps_cats(PyStr *s, const char *const *texts) {
    while (*texts != NULL) ps_cat(s, *texts++);
}

/* Digits d[0..n-1] (no leading zero) and exponent e: x = d[0].d[1]... * 10^e.  Writes "%.*e" form. */
static void to_e_string(const char *d, int n, int e, int negative, char *out, size_t cap) {
    char mant[24];
    int i, k = 0;
    mant[k++] = d[0];
    if (n > 1) {
        mant[k++] = '.';
        for (i = 1; i < n; i++) mant[k++] = d[i];
    }
    mant[k] = '\0';
    snprintf(out, cap, "%s%se%d", negative ? "-" : "", mant, e);
}

/* Add (+1) or subtract (-1) one unit in the last digit of d[0..*n-1] * 10^*e (p digits kept). */
static void step_last_digit(char *d, int *n, int *e, int dir) {
    int i = *n - 1;
    if (dir > 0) {
        while (i >= 0 && d[i] == '9') d[i--] = '0';
        if (i >= 0) {
            d[i]++;
        } else { /* 99..9 + 1 = 100..0: one more power of ten */
            memmove(d + 1, d, (size_t)*n);
            d[0] = '1';
            d[*n] = '\0';
            (*e)++;
        }
    } else {
        while (i >= 0 && d[i] == '0') d[i--] = '9';
        if (i >= 0) d[i]--;
        if (d[0] == '0') { /* 100..0 - 1 = 099..9: drop the leading zero */
            memmove(d, d + 1, (size_t)*n - 1);
            (*n)--;
            (*e)--;
            if (*n == 0) { /* cannot happen for p >= 1 and x != 0 */
                d[0] = '0';
                *n = 1;
            }
        }
    }
}

/* Shortest round-trip digits of finite x != 0: fills d (NUL-terminated), returns the exponent e with
 * |x| ~ d[0].d[1..] * 10^e. */
static int shortest_digits(double x, char *d, int *nd) {
    char buf[48], cand[48];
    int p;
    double ax = fabs(x);
    for (p = 1; p <= 17; p++) {
        const char *m;
        int n = 0, e;
        snprintf(buf, sizeof buf, "%.*e", p - 1, ax);
        for (m = buf; *m && *m != 'e'; m++)
            if (*m >= '0' && *m <= '9') d[n++] = *m;
        d[n] = '\0';
        e = atoi(m + 1);
        if (strtod(buf, NULL) == ax) {
            *nd = n;
            return e;
        }
        /* the nearest p-digit decimal is outside the interval of x: try the one across x */
        step_last_digit(d, &n, &e, strtod(buf, NULL) < ax ? +1 : -1);
        to_e_string(d, n, e, 0, cand, sizeof cand);
        if (strtod(cand, NULL) == ax) {
            *nd = n;
            return e;
        }
    }
    /* unreachable: 17 significant digits always round-trip */
    snprintf(buf, sizeof buf, "%.16e", ax);
    {
        const char *m;
        int n = 0;
        for (m = buf; *m && *m != 'e'; m++)
            if (*m >= '0' && *m <= '9') d[n++] = *m;
        d[n] = '\0';
        *nd = n;
        return atoi(m + 1);
    }
}

size_t py_repr(double x, char *out) {
    char d[24];
    int nd, e, decpt, i, k = 0;
    if (isnan(x)) return (size_t)sprintf(out, "nan");
    if (isinf(x)) return (size_t)sprintf(out, x > 0 ? "inf" : "-inf");
    if (x == 0.0) return (size_t)sprintf(out, signbit(x) ? "-0.0" : "0.0");
    e = shortest_digits(x, d, &nd);
    while (nd > 1 && d[nd - 1] == '0') nd--; /* the shortest form has no trailing zeros */
    d[nd] = '\0';
    decpt = e + 1; /* x = 0.d1d2... * 10^decpt */
    if (x < 0) out[k++] = '-';
    if (decpt <= -4 || decpt > 16) {
        out[k++] = d[0];
        if (nd > 1) {
            out[k++] = '.';
            for (i = 1; i < nd; i++) out[k++] = d[i];
        }
        k += sprintf(out + k, "e%c%02d", e < 0 ? '-' : '+', e < 0 ? -e : e);
    } else if (decpt <= 0) {
        out[k++] = '0';
        out[k++] = '.';
        for (i = 0; i < -decpt; i++) out[k++] = '0';
        for (i = 0; i < nd; i++) out[k++] = d[i];
        out[k] = '\0';
    } else {
        for (i = 0; i < decpt; i++) out[k++] = i < nd ? d[i] : '0';
        out[k++] = '.';
        if (decpt < nd) {
            for (i = decpt; i < nd; i++) out[k++] = d[i];
        } else {
            out[k++] = '0';
        }
        out[k] = '\0';
    }
    return (size_t)k;
}

void ps_repr(PyStr *s, double x) {
    char tmp[PY_REPR_MAX];
    ps_catn(s, tmp, py_repr(x, tmp));
}

void ps_long(PyStr *s, long long n) {
    char tmp[32];
    snprintf(tmp, sizeof tmp, "%lld", n);
    ps_cat(s, tmp);
}

/* Little-endian base-1e9 big integer, enough for 2^1024 (309 digits). */
#define BIG_LIMBS 40
typedef struct {
    unsigned long limb[BIG_LIMBS];
    int n;
} Big;

static void big_mul_add(Big *b, unsigned long mul, unsigned long add) {
    int i;
    unsigned long long carry = add;
    for (i = 0; i < b->n; i++) {
        unsigned long long v = (unsigned long long)b->limb[i] * mul + carry;
        b->limb[i] = (unsigned long)(v % 1000000000ull);
        carry = v / 1000000000ull;
    }
    while (carry && b->n < BIG_LIMBS) {
        b->limb[b->n++] = (unsigned long)(carry % 1000000000ull);
        carry /= 1000000000ull;
    }
}

void ps_intdiff(PyStr *s, double k, unsigned long long n) {
    Big b;
    int neg = 0, i, exp2;
    double m;
    char tmp[16];

    if (!isfinite(k)) { /* not reachable from the models: Python would have raised before */
        ps_repr(s, k);
        return;
    }
    if (fabs(k) < 9007199254740992.0 && n < 4611686018427387904ull) { /* 2^53, 2^62: long long is exact */
        ps_long(s, (long long)k - (long long)n);
        return;
    }
    if (k < 0) {
        neg = 1;
        k = -k;
    }
    /* k = m * 2^exp2 with m an integer below 2^53 */
    m = frexp(k, &exp2);
    m = ldexp(m, 53);
    exp2 -= 53;
    b.n = 0;
    {
        unsigned long long mi = (unsigned long long)m;
        while (mi) {
            b.limb[b.n++] = (unsigned long)(mi % 1000000000ull);
            mi /= 1000000000ull;
        }
    }
    for (i = 0; i < exp2; i++) big_mul_add(&b, 2, 0);
    /* subtract n (|k| >= 2^53 > n for every count the models keep; sign of k - n is that of k) */
    {
        unsigned long long borrow = n;
        int j = 0;
        if (neg) { /* -(|k|) - n = -(|k| + n) */
            while (borrow && j < BIG_LIMBS) {
                unsigned long long v;
                if (j == b.n) b.limb[b.n++] = 0;
                v = (unsigned long long)b.limb[j] + borrow % 1000000000ull;
                borrow /= 1000000000ull;
                if (v >= 1000000000ull) {
                    v -= 1000000000ull;
                    borrow++;
                }
                b.limb[j++] = (unsigned long)v;
            }
        } else {
            while (borrow && j < b.n) {
                unsigned long long sub = borrow % 1000000000ull;
                borrow /= 1000000000ull;
                if (b.limb[j] >= sub) {
                    b.limb[j] -= (unsigned long)sub;
                } else {
                    b.limb[j] = (unsigned long)(b.limb[j] + 1000000000ull - sub);
                    borrow++;
                }
                j++;
            }
            while (b.n > 1 && b.limb[b.n - 1] == 0) b.n--;
        }
    }
    if (neg) ps_cat(s, "-");
    snprintf(tmp, sizeof tmp, "%lu", b.limb[b.n - 1]);
    ps_cat(s, tmp);
    for (i = b.n - 2; i >= 0; i--) {
        snprintf(tmp, sizeof tmp, "%09lu", b.limb[i]);
        ps_cat(s, tmp);
    }
}

void ps_repr_str(PyStr *s, const char *text) {
    const unsigned char *p;
    char quote = '\'';
    char tmp[8];
    if (strchr(text, '\'') && !strchr(text, '"')) quote = '"';
    ps_catn(s, &quote, 1);
    for (p = (const unsigned char *)text; *p; p++) {
        if (*p == (unsigned char)quote || *p == '\\') {
            tmp[0] = '\\';
            tmp[1] = (char)*p;
            ps_catn(s, tmp, 2);
        } else if (*p == '\n') {
            ps_cat(s, "\\n");
        } else if (*p == '\r') {
            ps_cat(s, "\\r");
        } else if (*p == '\t') {
            ps_cat(s, "\\t");
        } else if (*p < 0x20 || *p == 0x7f) {
            snprintf(tmp, sizeof tmp, "\\x%02x", *p);
            ps_cat(s, tmp);
        } else {
            ps_catn(s, (const char *)p, 1);
        }
    }
    ps_catn(s, &quote, 1);
}
