/*
 * rt_probe.c - a shared library that calls, once each, every libc function hosts/rt_host.c counts.
 *
 * rt_host dlopens it like an FMU (RTLD_LOCAL) and calls rt_probe() in its "probe" phase: a count of 0 there
 * would mean a wrapper is not what a loaded library's reference resolves to, so a 0 in the step phase of an
 * FMU would prove nothing.  Compile with -O0 -fno-builtin (and link -lm), so that each call stays the call it is
 * written as.
 */
#define _GNU_SOURCE
#include <fcntl.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <pthread.h>
#include <semaphore.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int __snprintf_chk(char *, size_t, int, size_t, const char *, ...);
int __vsnprintf_chk(char *, size_t, int, size_t, const char *, va_list);
int __sprintf_chk(char *, int, size_t, const char *, ...);
int __vsprintf_chk(char *, int, size_t, const char *, va_list);

static void once(void) {}
static volatile double sink;

static void formats(char *buf, size_t n, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, n, fmt, ap);
    va_end(ap);
    va_start(ap, fmt);
    vsprintf(buf, fmt, ap);
    va_end(ap);
    va_start(ap, fmt);
    __vsnprintf_chk(buf, n, 1, n, fmt, ap);
    va_end(ap);
    va_start(ap, fmt);
    __vsprintf_chk(buf, 1, n, fmt, ap);
    va_end(ap);
    va_start(ap, fmt);
    vfprintf(stdout, fmt, ap);
    va_end(ap);
    va_start(ap, fmt);
    vprintf(fmt, ap);
    va_end(ap);
}

void rt_probe(void) {
    static pthread_mutex_t mutex = PTHREAD_MUTEX_INITIALIZER;
    static pthread_rwlock_t rw = PTHREAD_RWLOCK_INITIALIZER;
    static pthread_once_t flag = PTHREAD_ONCE_INIT;
    pthread_spinlock_t spin;
    sem_t sem;
    char buf[64];
    void *p, *q;
    FILE *f;
    int fd;
    locale_t loc;

    p = malloc(16);
    p = realloc(p, 32);
    free(p);
    free(calloc(1, 8));
    if (posix_memalign(&q, 64, 64) == 0) free(q);
    free(aligned_alloc(64, 64));

    f = fopen("/dev/null", "r+");
    if (f != NULL) {
        fputs("x", f);
        fputc('x', f);
        fwrite("x", 1, 1, f);
        fprintf(f, "%d", 1);
        fflush(f);
        fseek(f, 0L, SEEK_SET);
        (void)ftell(f);
        (void)fread(buf, 1, 1, f);
        (void)fgets(buf, sizeof buf, f);
        f = freopen("/dev/null", "r", f);
        if (f != NULL) fclose(f);
    }
    fd = open("/dev/null", O_RDWR);
    if (fd >= 0) {
        f = fdopen(fd, "r+");
        if (f != NULL) fclose(f);
    }
    fd = open64("/dev/null", O_RDWR);
    if (fd >= 0) {
        (void)write(fd, "x", 1);
        (void)lseek(fd, 0, SEEK_SET);
        (void)read(fd, buf, 1);
        close(fd);
    }
    fd = openat(AT_FDCWD, "/dev/null", O_RDONLY);
    if (fd >= 0) close(fd);
    printf("probe printf\n");
    puts("probe puts");
    putchar('\n');
    fflush(stdout);
    perror("probe perror");

    pthread_mutex_lock(&mutex);
    pthread_mutex_unlock(&mutex);
    if (pthread_mutex_trylock(&mutex) == 0) pthread_mutex_unlock(&mutex);
    pthread_rwlock_rdlock(&rw);
    pthread_rwlock_unlock(&rw);
    pthread_rwlock_wrlock(&rw);
    pthread_rwlock_unlock(&rw);
    pthread_spin_init(&spin, PTHREAD_PROCESS_PRIVATE);
    pthread_spin_lock(&spin);
    pthread_spin_unlock(&spin);
    pthread_spin_destroy(&spin);
    pthread_once(&flag, once);
    sem_init(&sem, 0, 1);
    sem_wait(&sem);
    sem_destroy(&sem);

    (void)setlocale(LC_NUMERIC, NULL); /* a query: the host's locale is left as it is */
    (void)localeconv();
    loc = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    (void)uselocale((locale_t)0);
    if (loc != (locale_t)0) freelocale(loc);
    (void)nl_langinfo(CODESET);
    (void)getenv("HOME");
    (void)secure_getenv("HOME");

    snprintf(buf, sizeof buf, "%g", 1.5);
    sprintf(buf, "%g", 1.5);
    __snprintf_chk(buf, sizeof buf, 1, sizeof buf, "%g", 1.5);
    __sprintf_chk(buf, 1, sizeof buf, "%g", 1.5);
    formats(buf, sizeof buf, "%s\n", "probe vprintf");
    memcpy(buf, "abc", 4);
    memmove(buf + 1, buf, 3);
    memset(buf, 'x', 4);
    buf[4] = '\0';
    sink += memchr(buf, 'x', 4) != NULL;
    sink += (double)strlen(buf);
    sink += strchr(buf, 'x') != NULL;
    sink += strcmp(buf, "xxxx");
    sink += cos(sink) + sin(sink) + exp(1.0) + log(2.0) + sqrt(2.0) + pow(2.0, 0.5) + floor(1.5) + ceil(1.5);
    sink += fabs(-1.5) + ldexp(frexp(3.0, &fd), fd);
    sink += strtod("1.5", NULL);
    sink += (double)strtol("15", NULL, 10);
    sink += atoi("15"); /* pure: an unused result would let the compiler drop the call */
    sink += atof("1.5");
}
