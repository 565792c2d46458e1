/*
 * pyfmt.h - text exactly as CPython writes it, for messages that must match the Python build.
 *
 * PyStr is a bounded string builder (text beyond its capacity is dropped, never overrun).  The
 * formatters reproduce repr(float) (shortest round-trip digits, exponent form below 1e-4 and from
 * 1e16 on, '1e-06', '100.0', 'nan', 'inf', '-0.0'), str(int) of any integer-valued double (exact, as
 * Python's int(x) prints it), and repr(str).
 */
#ifndef HERS_PYFMT_H
#define HERS_PYFMT_H

#include <stddef.h>

typedef struct {
    char *buf;
    size_t cap; /* bytes available, including the terminating NUL */
    size_t len;
} PyStr;

/* Maximum length of repr(float) plus its NUL ('-2.2250738585072014e-308' is 24 characters). */
#define PY_REPR_MAX 32

void ps_init(PyStr *s, char *buf, size_t cap);
void ps_cat(PyStr *s, const char *text);
void ps_catn(PyStr *s, const char *text, size_t n);
/* PS_CATS(s, a, b, ...): the texts one after the other */
#define PS_CATS(s, ...) ps_cats((s), (const char *const[]){__VA_ARGS__, NULL})
void ps_cats(PyStr *s, const char *const *texts);
/* repr(x) of a Python float */
void ps_repr(PyStr *s, double x);
/* str(n) of a Python int */
void ps_long(PyStr *s, long long n);
/* str(int(k) - n) for an integer-valued finite double k, exact for any magnitude */
void ps_intdiff(PyStr *s, double k, unsigned long long n);
/* repr(text) of a Python str (ASCII and UTF-8 bytes >= 0x80 pass through) */
void ps_repr_str(PyStr *s, const char *text);

/* repr(x) into out (at least PY_REPR_MAX bytes); returns the length */
size_t py_repr(double x, char *out);

#endif
