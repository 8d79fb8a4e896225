/* tree_bus.h — bit fields of the tree harness's port buses (tb/tree_tb.h's layout:
 * little-endian arrays of 32-bit words, bit i of a bus is bit i%32 of word i/32), for
 * the harness (tb/tree_tb.c) and the soak (tb/reliab/soak_tb.c) alike.
 *
 * put_bits/get_bits move n <= 32 bits at bit offset off, a word at a time; the second
 * word is touched only when the field crosses into it (m_tdata has exactly the words
 * it needs). */
#ifndef TREE_BUS_H
#define TREE_BUS_H

#include <stdint.h>

static inline void put_bit(uint32_t *v, int i, int b)
{
    if (b)
        v[i >> 5] |= 1u << (i & 31);
    else
        v[i >> 5] &= ~(1u << (i & 31));
}

static inline int get_bit(const uint32_t *v, int i) { return (int)((v[i >> 5] >> (i & 31)) & 1u); }

static inline void put_bits(uint32_t *v, unsigned off, unsigned n, uint32_t x)
{
    unsigned k = off >> 5, b = off & 31;
    uint64_t m = (n == 32 ? 0xffffffffull : ((1ull << n) - 1)) << b;
    uint64_t y = (uint64_t)x << b;
    v[k] = (v[k] & ~(uint32_t)m) | ((uint32_t)y & (uint32_t)m);
    if (b + n > 32)
        v[k + 1] = (v[k + 1] & ~(uint32_t)(m >> 32)) | ((uint32_t)(y >> 32) & (uint32_t)(m >> 32));
}

static inline uint32_t get_bits(const uint32_t *v, unsigned off, unsigned n)
{
    unsigned k = off >> 5, b = off & 31;
    uint64_t cur = v[k];
    if (b + n > 32)
        cur |= (uint64_t)v[k + 1] << 32;
    return (uint32_t)((cur >> b) & (n == 32 ? 0xffffffffull : ((1ull << n) - 1)));
}

#endif
