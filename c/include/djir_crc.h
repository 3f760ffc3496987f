/*
 * djir_crc.h: the protocol's CRC16 and CRC32.
 *
 * CRC16: poly 0x8005, init 0xC55C, reflected in/out, xorout 0.
 * CRC32: poly 0x04C11DB7, init 0xC55C0000, reflected in/out, xorout 0.
 * The init values are given before reflection; this reflected implementation starts both
 * from 0x3AA3 (starting from 0xC55C gives CRCs a gimbal silently drops).
 *
 * Table-driven. DJIR_CRC_SMALL_TABLES=1 selects 16-entry nibble tables (96 bytes of const
 * data instead of 1536) at about twice the cost per byte; it is the default on ARMv6-M and
 * ARMv8-M Baseline (Cortex-M0, M0+, M23), where flash is tightest; define it to 0 to get the
 * 256-entry tables there too. DJIR_CRC_FAST=1 adds slicing tables (3.5 KiB) for about half
 * the time per byte; it is the default where pointers are 64-bit (hosts), 0 elsewhere.
 * Results are identical in every configuration.
 */
#ifndef DJIR_CRC_H
#define DJIR_CRC_H

#include "djir_common.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef DJIR_CRC_SMALL_TABLES
#if defined(__ARM_ARCH_6M__) || defined(__ARM_ARCH_8M_BASE__)
#define DJIR_CRC_SMALL_TABLES 1
#else
#define DJIR_CRC_SMALL_TABLES 0
#endif
#endif

/* Slicing tables by default where pointers are 64-bit (hosts and application processors,
   never a flash-constrained microcontroller); define DJIR_CRC_FAST to 0 or 1 to choose. */
#ifndef DJIR_CRC_FAST
#if !DJIR_CRC_SMALL_TABLES && defined(UINTPTR_MAX) && UINTPTR_MAX > 0xFFFFFFFFu
#define DJIR_CRC_FAST 1
#else
#define DJIR_CRC_FAST 0
#endif
#endif

/** Reflected start value of the CRC16. */
#define DJIR_CRC16_INIT 0x3AA3u
/** Reflected start value of the CRC32. */
#define DJIR_CRC32_INIT 0x00003AA3uL

/**
 * Continue a CRC16 over len bytes at data (data may be NULL when len is 0).
 * Start with crc = DJIR_CRC16_INIT; the result of one call can be passed to the next, so
 * djir_crc16_update(djir_crc16_update(I, a, n), b, m) equals the CRC of a then b.
 * Cost: O(len), one table lookup per byte (two with small tables).
 */
uint16_t djir_crc16_update(uint16_t crc, const uint8_t *data, size_t len);

/** djir_crc16_update(DJIR_CRC16_INIT, data, len). */
uint16_t djir_crc16(const uint8_t *data, size_t len);

/** djir_crc16(header, 10), unrolled: the header check every packet needs. Cost: O(1). */
uint16_t djir_crc16_header(const uint8_t header[10]);

/** As djir_crc16_update, for the CRC32 (start with DJIR_CRC32_INIT). */
uint32_t djir_crc32_update(uint32_t crc, const uint8_t *data, size_t len);

/** djir_crc32_update(DJIR_CRC32_INIT, data, len). */
uint32_t djir_crc32(const uint8_t *data, size_t len);

#ifdef __cplusplus
}
#endif
#endif /* DJIR_CRC_H */
