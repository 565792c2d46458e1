/*
 * hers_hash.h - CRC-32 (IEEE 802.3, reflected, as zlib's crc32) and FNV-1a (32 bit), and big-endian words:
 * the checks of the serialized FMU-state envelopes.  One definition for every binary that writes or reads
 * an envelope: the FMI 2.0 guard, the native FMI 2.0 and 3.0 FMUs and the fuzz hosts.
 */
#ifndef HERS_HASH_H
#define HERS_HASH_H

#include <stddef.h>
#include <stdint.h>

static inline uint32_t hers_crc32(const unsigned char *data, size_t n) {
    uint32_t crc = 0xFFFFFFFFu;
    size_t i;
    int k;
    for (i = 0; i < n; i++) {
        crc ^= data[i];
        for (k = 0; k < 8; k++) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xFFFFFFFFu;
}

/* FNV-1a of a NUL-terminated string (the GUID or instantiation token) */
static inline uint32_t hers_fnv1a(const char *text) {
    const unsigned char *p = (const unsigned char *)text;
    uint32_t h = 2166136261u;
    while (*p) {
        h ^= *p++;
        h *= 16777619u;
    }
    return h;
}

static inline void hers_put_be32(unsigned char *p, uint32_t v) {
    p[0] = (unsigned char)(v >> 24), p[1] = (unsigned char)(v >> 16), p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

static inline uint32_t hers_get_be32(const unsigned char *p) {
    return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) | ((uint32_t)p[2] << 8) | (uint32_t)p[3];
}

#endif
