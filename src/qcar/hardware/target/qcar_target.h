/*
 * qcar rig protocol (PROTOCOL.md, document 1.1, wire version 1): reference target in portable C99.
 *
 * qcar_target.c is a complete target: the protocol, the state machine
 * (IDLE, RUNNING, ENDED), the tick loop, watchdog, clamping, ESTOP and fault
 * latching, over POSIX UDP sockets. The rig itself is behind the qcar_hw_*
 * functions below; the file ships a simulated linear quarter-car plant for
 * them, so the target runs, and passes the conformance suite
 * (qcar.hardware.conformance), on any POSIX machine.
 *
 * To drive a real rig: compile with -DQCAR_TARGET_NO_SIM_PLANT and link your
 * own definitions of the qcar_hw_* functions (ADC/encoder reads, DAC writes,
 * drive enable, a monotonic clock). On a microcontroller without sockets,
 * replace the net_* functions of qcar_target.c as well (they are the only
 * users of the socket API).
 *
 * Signs (PROTOCOL.md, Sign conventions): every position is a deviation from
 * static equilibrium, positive up; deflection = x_s - x_u; the body
 * acceleration is upward with gravity removed (0 at rest); the upper force
 * pushes the body up and the unsprung mass down.
 */
#ifndef QCAR_TARGET_H
#define QCAR_TARGET_H

#include <stdint.h>

#define QCAR_VERSION 1
#define QCAR_DEFAULT_PORT 47601
#define QCAR_HEADER_BYTES 24
#define QCAR_CRC_BYTES 4
#define QCAR_MAX_DATAGRAM 512
#define QCAR_NAME_BYTES 32
#define QCAR_TAIL_LIMIT_S 5.0   /* ramp-out and STOP fit in this much time after sample n-1 */

enum qcar_type { QCAR_HELLO = 1, QCAR_HELLO_ACK = 2, QCAR_COMMAND = 3, QCAR_MEASUREMENT = 4, QCAR_STOP = 5 };

/* Payload sizes per type (index = type). */
#define QCAR_HELLO_PAYLOAD 72
#define QCAR_HELLO_ACK_PAYLOAD 80
#define QCAR_COMMAND_PAYLOAD 28
#define QCAR_MEASUREMENT_PAYLOAD 136
#define QCAR_STOP_PAYLOAD 36

/* COMMAND.flags */
#define QCAR_CMD_ENABLE     (1u << 0)
#define QCAR_CMD_RAMP       (1u << 1)
#define QCAR_CMD_ESTOP      (1u << 2)
#define QCAR_CMD_ROAD_FORCE (1u << 3)

/* MEASUREMENT.status */
#define QCAR_ST_DRIVE_FAULT      (1u << 0)
#define QCAR_ST_LIMIT_SWITCH     (1u << 1)
#define QCAR_ST_ESTOP            (1u << 2)
#define QCAR_ST_WATCHDOG_TRIPPED (1u << 3)
#define QCAR_ST_COMMAND_LATE     (1u << 4)
#define QCAR_ST_FORCE_CLAMPED    (1u << 5)
#define QCAR_ST_FAULTS           (0x0Fu)

/* MEASUREMENT.valid */
#define QCAR_VALID_BODY     (1u << 0)
#define QCAR_VALID_UNSPRUNG (1u << 1)
#define QCAR_VALID_PREV     (1u << 2)
#define QCAR_VALID_PREV2    (1u << 3)

/* HELLO_ACK.capabilities */
#define QCAR_CAP_POST_COMMAND_SAMPLE (1u << 0)
#define QCAR_CAP_BODY_POSITION       (1u << 1)
#define QCAR_CAP_UNSPRUNG_POSITION   (1u << 2)
#define QCAR_CAP_ROAD_FORCE          (1u << 3)
#define QCAR_CAP_EMULATED            (1u << 4)   /* no physical rig behind the target (a test plant) */

/* STOP.reason (and HELLO_ACK.status 5) */
enum qcar_stop_reason {
    QCAR_COMPLETE = 0, QCAR_HOST_ABORT = 1, QCAR_EMERGENCY_STOP = 2, QCAR_WATCHDOG = 3, QCAR_FAULT = 4,
    QCAR_REFUSED = 5
};

/* One reading of every sensor, SI units, signs as above. */
struct qcar_sensors {
    double road_position_m;
    double deflection_m;            /* upper motor encoder, x_s - x_u */
    double body_acceleration_m_s2;  /* gravity removed */
    double body_position_m;         /* x_s */
    double unsprung_position_m;     /* x_u */
};

/* ---- The hardware interface a lab replaces. ---- */

/* A session at sample_rate_Hz is about to start: zero the outputs, re-arm. Return 0 if the rate can be run. */
int qcar_hw_open(double sample_rate_Hz);
/* Called at each tick t_k before the sensors are read (a rig latches its ADCs; the simulated plant advances). */
void qcar_hw_at_tick(void);
/* Read every sensor now. */
void qcar_hw_read(struct qcar_sensors *out);
/* Set the road position set-point [m] and the upper force [N]; held until the next call. */
void qcar_hw_write(double road_position_m, double upper_force_N);
/* Enable (1) or disable (0) the upper drive; disabled means zero force whatever is written. */
void qcar_hw_enable(int on);
/* The rig's own faults now: QCAR_ST_DRIVE_FAULT | QCAR_ST_LIMIT_SWITCH | QCAR_ST_ESTOP bits. */
uint32_t qcar_hw_faults(void);
/* Capability bits the hardware adds to HELLO_ACK: a real rig returns 0; the built-in test plant QCAR_CAP_EMULATED
 * (so a recording of it is never taken for rig data). */
uint32_t qcar_hw_capabilities(void);
/* A monotonic clock [ns]. */
uint64_t qcar_hw_clock_ns(void);

/* ---- Protocol helpers (used by the target; exposed for a lab's own tests). ---- */

/* CRC-32 (IEEE 802.3 / zlib): qcar_crc32("123456789", 9) == 0xCBF43926. */
uint32_t qcar_crc32(const uint8_t *data, uint32_t n);
/* 1 if the binary64 with these bits is finite (exponent bits not all ones). */
int qcar_f64_bits_finite(uint64_t bits);

#endif /* QCAR_TARGET_H */
