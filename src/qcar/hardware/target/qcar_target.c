/*
 * qcar rig protocol reference target (PROTOCOL.md 1.1) in portable C99 over POSIX UDP sockets.
 *
 * Build and run (loopback only unless --bind says otherwise):
 *
 *     cc -std=c99 -O2 -Wall -o qcar_target qcar_target.c -lm
 *     ./qcar_target --port 47601 --watchdog 0.05
 *
 * Options: --bind ADDR (default 127.0.0.1), --port N (default 47601),
 * --watchdog S (target watchdog, default 0.05 s), --force-limit N (default
 * 100 N), --max-rate HZ (highest sample rate accepted, default 10000 Hz).
 * Test plant only: --fault-at-tick K and --fault BITS (status bits 0-2: 1 drive
 * fault, 2 limit switch, 4 e-stop button) make every session's rig report
 * that fault at its tick K (momentary; the target latches it; a host's fault handling is tested with it).
 * It serves sessions until SIGINT or SIGTERM and prints one line per session
 * on stderr (how it ended, and its packet counters).
 *
 * See qcar_target.h for the hardware interface (qcar_hw_*) and the signs.
 */
#define _POSIX_C_SOURCE 200809L

#include "qcar_target.h"

#include <arpa/inet.h>
#include <errno.h>
#include <math.h>
#include <netinet/in.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <time.h>
#include <unistd.h>

#define TARGET_NAME "qcar-c-target"

/* ------------------------------------------------------------------ little-endian field access
 * Fields are not aligned (HELLO's u64 seed sits at datagram offset 36): every field is assembled from its bytes,
 * never read through a cast pointer. This is also correct on a big-endian CPU. */
static uint32_t get_u32(const uint8_t *p) {
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}
static uint64_t get_u64(const uint8_t *p) { return (uint64_t)get_u32(p) | (uint64_t)get_u32(p + 4) << 32; }
static double bits_to_f64(uint64_t u) { double d; memcpy(&d, &u, sizeof d); return d; }
static uint64_t f64_to_bits(double d) { uint64_t u; memcpy(&u, &d, sizeof u); return u; }
static double get_f64(const uint8_t *p) { return bits_to_f64(get_u64(p)); }
static void put_u16(uint8_t *p, uint32_t v) { p[0] = (uint8_t)v; p[1] = (uint8_t)(v >> 8); }
static void put_u32(uint8_t *p, uint32_t v) {
    p[0] = (uint8_t)v; p[1] = (uint8_t)(v >> 8); p[2] = (uint8_t)(v >> 16); p[3] = (uint8_t)(v >> 24);
}
static void put_u64(uint8_t *p, uint64_t v) { put_u32(p, (uint32_t)v); put_u32(p + 4, (uint32_t)(v >> 32)); }
static void put_f64(uint8_t *p, double d) { put_u64(p, f64_to_bits(d)); }
static void put_text(uint8_t *p, const char *s) {
    size_t n = strlen(s);
    memset(p, 0, QCAR_NAME_BYTES);
    memcpy(p, s, n < QCAR_NAME_BYTES ? n : QCAR_NAME_BYTES);
}

int qcar_f64_bits_finite(uint64_t bits) { return ((bits >> 52) & 0x7FFu) != 0x7FFu; }

uint32_t qcar_crc32(const uint8_t *data, uint32_t n) {
    uint32_t crc = 0xFFFFFFFFu;
    uint32_t i;
    int b;
    for (i = 0; i < n; i++) {
        crc ^= data[i];
        for (b = 0; b < 8; b++) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return crc ^ 0xFFFFFFFFu;
}

static uint32_t payload_size(uint32_t type) {
    switch (type) {
    case QCAR_HELLO: return QCAR_HELLO_PAYLOAD;
    case QCAR_HELLO_ACK: return QCAR_HELLO_ACK_PAYLOAD;
    case QCAR_COMMAND: return QCAR_COMMAND_PAYLOAD;
    case QCAR_MEASUREMENT: return QCAR_MEASUREMENT_PAYLOAD;
    case QCAR_STOP: return QCAR_STOP_PAYLOAD;
    default: return 0;
    }
}

/* Header, payload of n bytes already at buf+24, CRC: returns the datagram length. */
static uint32_t finish_packet(uint8_t *buf, uint32_t type, uint32_t n, uint32_t session, uint32_t seq, uint64_t ts) {
    memcpy(buf, "QCAR", 4);
    buf[4] = QCAR_VERSION;
    buf[5] = (uint8_t)type;
    put_u16(buf + 6, n);
    put_u32(buf + 8, session);
    put_u32(buf + 12, seq);
    put_u64(buf + 16, ts);
    put_u32(buf + QCAR_HEADER_BYTES + n, qcar_crc32(buf, QCAR_HEADER_BYTES + n));
    return QCAR_HEADER_BYTES + n + QCAR_CRC_BYTES;
}

struct packet {
    uint32_t type, session, seq;
    uint64_t ts;
    const uint8_t *payload;
};

/* The checks of PROTOCOL.md in their order; 0 if the datagram is a valid packet. Reals must be finite (by bits). */
static int parse(const uint8_t *d, uint32_t len, struct packet *pk) {
    uint32_t n, i;
    if (len < QCAR_HEADER_BYTES + QCAR_CRC_BYTES || len > QCAR_MAX_DATAGRAM) return -1;
    if (memcmp(d, "QCAR", 4) != 0 || d[4] != QCAR_VERSION) return -1;
    n = payload_size(d[5]);
    if (n == 0 || ((uint32_t)d[6] | (uint32_t)d[7] << 8) != n || len != QCAR_HEADER_BYTES + n + QCAR_CRC_BYTES)
        return -1;
    if (get_u32(d + QCAR_HEADER_BYTES + n) != qcar_crc32(d, QCAR_HEADER_BYTES + n)) return -1;
    pk->type = d[5];
    pk->session = get_u32(d + 8);
    pk->seq = get_u32(d + 12);
    pk->ts = get_u64(d + 16);
    pk->payload = d + QCAR_HEADER_BYTES;
    if (pk->type == QCAR_HELLO) {
        static const uint32_t reals[] = {0, 20, 28};
        for (i = 0; i < 3; i++)
            if (!qcar_f64_bits_finite(get_u64(pk->payload + reals[i]))) return -1;
    } else if (pk->type == QCAR_COMMAND) {
        for (i = 0; i < 3; i++)
            if (!qcar_f64_bits_finite(get_u64(pk->payload + 8 * i))) return -1;
    }
    return 0;
}

/* ------------------------------------------------------------------ the simulated plant (replace for a rig) */
#ifndef QCAR_TARGET_NO_SIM_PLANT
/* A linear quarter car: body m_s on spring k_s and damper c_s over the unsprung mass m_u on tyre stiffness k_t,
 * the road position an ideal servo, the upper force between the masses. RK4, 10 steps per tick. */
static const double MS = 20.0, MU = 5.0, KS = 2000.0, CS = 40.0, KT = 20000.0;
static struct { double x[4]; double road, force, dt; int enabled; long ticks, fault_at_tick; uint32_t fault; } sim;

static void sim_deriv(const double *x, double *dx) {
    double defl = x[0] - x[2], rate = x[1] - x[3];
    double u = sim.enabled ? sim.force : 0.0;
    double fs = -KS * defl - CS * rate + u;
    dx[0] = x[1];
    dx[1] = fs / MS;
    dx[2] = x[3];
    dx[3] = (-fs - KT * (x[2] - sim.road)) / MU;
}

int qcar_hw_open(double sample_rate_Hz) {
    memset(sim.x, 0, sizeof sim.x);
    sim.road = sim.force = 0.0;
    sim.enabled = 0;
    sim.dt = 1.0 / sample_rate_Hz;
    sim.ticks = 0;
    return 0;
}

void qcar_hw_at_tick(void) {
    int s, i;
    double h = sim.dt / 10.0, k1[4], k2[4], k3[4], k4[4], t[4];
    sim.ticks++;
    for (s = 0; s < 10; s++) {
        sim_deriv(sim.x, k1);
        for (i = 0; i < 4; i++) t[i] = sim.x[i] + 0.5 * h * k1[i];
        sim_deriv(t, k2);
        for (i = 0; i < 4; i++) t[i] = sim.x[i] + 0.5 * h * k2[i];
        sim_deriv(t, k3);
        for (i = 0; i < 4; i++) t[i] = sim.x[i] + h * k3[i];
        sim_deriv(t, k4);
        for (i = 0; i < 4; i++) sim.x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

void qcar_hw_read(struct qcar_sensors *out) {
    double dx[4];
    sim_deriv(sim.x, dx);
    out->road_position_m = sim.road;
    out->deflection_m = sim.x[0] - sim.x[2];
    out->body_acceleration_m_s2 = dx[1];   /* with the direct term of the force now applied */
    out->body_position_m = sim.x[0];
    out->unsprung_position_m = sim.x[2];
}

void qcar_hw_write(double road_position_m, double upper_force_N) { sim.road = road_position_m; sim.force = upper_force_N; }
void qcar_hw_enable(int on) { sim.enabled = on; }
uint32_t qcar_hw_faults(void) { return sim.fault && sim.ticks == sim.fault_at_tick ? sim.fault : 0;   /* momentary: the target latches it */ }
uint32_t qcar_hw_capabilities(void) { return QCAR_CAP_EMULATED; }
uint64_t qcar_hw_clock_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (uint64_t)t.tv_sec * 1000000000u + (uint64_t)t.tv_nsec;
}
#endif

/* ------------------------------------------------------------------ network (replace on a microcontroller) */
static int net_fd = -1;
static struct sockaddr_in net_from;   /* sender of the last datagram received */

static int net_open(const char *addr, int port) {
    struct sockaddr_in a;
    net_fd = socket(AF_INET, SOCK_DGRAM, 0);
    if (net_fd < 0) return -1;
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_port = htons((uint16_t)port);
    if (inet_pton(AF_INET, addr, &a.sin_addr) != 1) return -1;
    return bind(net_fd, (struct sockaddr *)&a, sizeof a);
}

/* One datagram within timeout_ns (0: poll): its length, or 0 if none. */
static uint32_t net_recv(uint8_t *buf, uint64_t timeout_ns) {
    fd_set fds;
    struct timeval tv;
    socklen_t alen = sizeof net_from;
    ssize_t n;
    FD_ZERO(&fds);
    FD_SET(net_fd, &fds);
    tv.tv_sec = (time_t)(timeout_ns / 1000000000u);
    tv.tv_usec = (suseconds_t)(timeout_ns % 1000000000u / 1000u);
    if (select(net_fd + 1, &fds, NULL, NULL, &tv) <= 0) return 0;
    n = recvfrom(net_fd, buf, QCAR_MAX_DATAGRAM + 1, 0, (struct sockaddr *)&net_from, &alen);
    return n > 0 ? (uint32_t)n : 0;
}

static void net_send(const struct sockaddr_in *to, const uint8_t *buf, uint32_t n) {
    (void)sendto(net_fd, buf, n, 0, (const struct sockaddr *)to, sizeof *to);   /* UDP: a failure is a lost packet */
}

static int same_addr(const struct sockaddr_in *a, const struct sockaddr_in *b) {
    return a->sin_addr.s_addr == b->sin_addr.s_addr && a->sin_port == b->sin_port;
}

/* ------------------------------------------------------------------ the target */
enum state { IDLE, RUNNING, ENDED };

static struct {
    /* settings */
    double watchdog_s, force_limit_N, max_rate_Hz;
    /* state machine */
    enum state state;
    uint32_t session;
    struct sockaddr_in host;
    uint8_t ack[QCAR_MAX_DATAGRAM]; uint32_t ack_len;     /* resent to a repeated HELLO */
    uint8_t stop[QCAR_MAX_DATAGRAM]; uint32_t stop_len;   /* resent to a repeated STOP once ENDED */
    int refused;                                          /* the ENDED session was a refusal */
    /* the running session */
    double fs, limit_N;
    uint64_t t0, period_ns, last_valid_ns, max_ticks;
    uint32_t k;                 /* the tick whose command is awaited (k-th MEASUREMENT already sent) */
    int applied;                /* command k has taken effect */
    int estopped;               /* ESTOP latched */
    uint32_t faults;            /* latched fault bits */
    uint32_t status;            /* status bits for the next MEASUREMENT */
    double road, force;         /* what is held */
    double group[3][6];         /* sample groups j % 3: road, deflection, acceleration, force, x_s, x_u */
    /* counters */
    unsigned malformed, foreign, missed, late, future, duplicate, unexpected, repeated_hello, repeated_stop;
} T;

static volatile sig_atomic_t quit = 0;
static void on_signal(int sig) { (void)sig; quit = 1; }

static void send_stop(uint32_t session, const struct sockaddr_in *to, uint32_t reason, const char *text) {
    uint8_t *p = T.stop + QCAR_HEADER_BYTES;
    put_u32(p, reason);
    put_text(p + 4, text);
    T.stop_len = finish_packet(T.stop, QCAR_STOP, QCAR_STOP_PAYLOAD, session, 0, qcar_hw_clock_ns());
    net_send(to, T.stop, T.stop_len);
}

/* One line per session on stderr: how it ended and its packet counters. */
static void report(const char *why) {
    fprintf(stderr, "session %08x ended after %u ticks: %s; malformed %u, foreign %u, missed ticks %u, "
            "late %u, future %u, duplicate %u, unexpected %u, repeated HELLO %u\n", (unsigned)T.session,
            (unsigned)T.k, why, T.malformed, T.foreign, T.missed, T.late, T.future, T.duplicate, T.unexpected,
            T.repeated_hello);
}

static void end_session(uint32_t reason, const char *text, const char *why) {
    qcar_hw_write(T.road, 0.0);   /* zero force, the road held where it is */
    qcar_hw_enable(0);
    T.force = 0.0;
    send_stop(T.session, &T.host, reason, text);
    T.state = ENDED;
    T.refused = 0;
    report(why);
}

static void take_group(uint32_t j) {
    struct qcar_sensors s;
    double *g = T.group[j % 3];
    qcar_hw_read(&s);
    g[0] = s.road_position_m; g[1] = s.deflection_m; g[2] = s.body_acceleration_m_s2;
    g[3] = T.force; g[4] = s.body_position_m; g[5] = s.unsprung_position_m;
}

static void apply(double road, double force, uint32_t flags) {
    int enabled;
    if (flags & QCAR_CMD_ESTOP) T.estopped = 1;
    enabled = (flags & QCAR_CMD_ENABLE) && !T.estopped && !T.faults;
    if (enabled) {
        T.road = road;
        if (fabs(force) > T.limit_N) {
            force = force > 0 ? T.limit_N : -T.limit_N;
            T.status |= QCAR_ST_FORCE_CLAMPED;
        }
        T.force = force;
    } else {
        T.force = 0.0;   /* the road stays where it is */
    }
    qcar_hw_enable(enabled);
    qcar_hw_write(T.road, T.force);
}

static void send_measurement(uint64_t t_tick) {
    uint8_t buf[QCAR_MAX_DATAGRAM], *p = buf + QCAR_HEADER_BYTES;
    struct qcar_sensors s;
    uint32_t valid = QCAR_VALID_BODY | QCAR_VALID_UNSPRUNG, i;
    qcar_hw_read(&s);
    memset(p, 0, QCAR_MEASUREMENT_PAYLOAD);
    put_f64(p + 0, s.road_position_m);
    put_f64(p + 8, s.deflection_m);
    put_f64(p + 16, s.body_position_m);
    put_f64(p + 24, s.unsprung_position_m);
    if (T.k >= 1) {
        valid |= QCAR_VALID_PREV;
        for (i = 0; i < 6; i++) put_f64(p + 32 + 8 * i, T.group[(T.k - 1) % 3][i]);
    }
    if (T.k >= 2) {
        valid |= QCAR_VALID_PREV2;
        for (i = 0; i < 6; i++) put_f64(p + 80 + 8 * i, T.group[(T.k - 2) % 3][i]);
    }
    put_u32(p + 128, T.status | T.faults);
    put_u32(p + 132, valid);
    net_send(&T.host, buf, finish_packet(buf, QCAR_MEASUREMENT, QCAR_MEASUREMENT_PAYLOAD, T.session, T.k,
                                         t_tick - T.t0));
    T.status &= ~(QCAR_ST_COMMAND_LATE | QCAR_ST_FORCE_CLAMPED);
}

/* Tick k+1 is due: close tick k, check the watchdog and the rig, then sample and send MEASUREMENT k+1. */
static void tick(uint64_t now) {
    uint32_t hw;
    if (!T.applied) {   /* command k never took effect: the held force stays, sample group k at the deadline */
        T.missed++;
        T.status |= QCAR_ST_COMMAND_LATE;
        take_group(T.k);
    }
    T.k++;
    T.applied = 0;
    qcar_hw_at_tick();
    if ((double)(now - T.last_valid_ns) >= T.watchdog_s * 1e9) {
        qcar_hw_write(T.road, 0.0);
        qcar_hw_enable(0);
        T.force = 0.0;
        T.faults |= QCAR_ST_WATCHDOG_TRIPPED;
        send_measurement(now);   /* the fault bit travels once before the STOP */
        end_session(QCAR_WATCHDOG, "target watchdog", "target watchdog");
        return;
    }
    hw = qcar_hw_faults() & (QCAR_ST_DRIVE_FAULT | QCAR_ST_LIMIT_SWITCH | QCAR_ST_ESTOP);
    if (hw) {
        qcar_hw_write(T.road, 0.0);
        qcar_hw_enable(0);
        T.force = 0.0;
        T.faults |= hw;
        send_measurement(now);
        end_session(hw & QCAR_ST_ESTOP ? QCAR_EMERGENCY_STOP : QCAR_FAULT, "rig fault", "rig fault");
        return;
    }
    if (T.k >= T.max_ticks) {
        end_session(QCAR_FAULT, "session too long", "session bound reached");
        return;
    }
    send_measurement(now);
}

static void send_ack(uint32_t session, const struct sockaddr_in *to, uint32_t status, double fs, uint32_t caps) {
    uint8_t *p = T.ack + QCAR_HEADER_BYTES;
    memset(p, 0, QCAR_HELLO_ACK_PAYLOAD);
    put_u32(p, status);
    put_u32(p + 4, caps);
    put_f64(p + 8, fs);
    put_f64(p + 16, status ? 0.0 : T.force_limit_N);
    put_f64(p + 24, status ? 0.0 : 0.05);    /* the simulated stroke limit (informational) */
    put_f64(p + 32, 0.0);                    /* no road travel limit to state */
    put_f64(p + 40, T.watchdog_s);
    put_text(p + 48, TARGET_NAME);
    T.ack_len = finish_packet(T.ack, QCAR_HELLO_ACK, QCAR_HELLO_ACK_PAYLOAD, session, 0, qcar_hw_clock_ns());
    net_send(to, T.ack, T.ack_len);
}

static void on_hello(const struct packet *pk) {
    double fs = get_f64(pk->payload), host_limit = get_f64(pk->payload + 28);
    uint32_t n = get_u32(pk->payload + 8), flags = get_u32(pk->payload + 36);
    const char *why = NULL;
    uint64_t ticks;
    if (!(fs >= 1.0 && fs <= T.max_rate_Hz)) why = "sample rate not supported";
    else if (flags & QCAR_CMD_ROAD_FORCE) why = "no road force control";
    else if (qcar_hw_faults()) why = "fault: rig not ready";
    ticks = (uint64_t)n + (uint64_t)ceil(QCAR_TAIL_LIMIT_S * fs);
    if (!why && ticks >= 0xFFFFFFFFull) why = "session too long";
    if (!why && qcar_hw_open(fs) != 0) why = "sample rate not supported";
    T.session = pk->session;
    T.host = net_from;
    if (why) {
        send_ack(pk->session, &net_from, QCAR_REFUSED, fs, 0);
        send_stop(pk->session, &net_from, QCAR_REFUSED, why);
        T.state = ENDED;
        T.refused = 1;
        fprintf(stderr, "session %08x refused: %s\n", (unsigned)pk->session, why);
        return;
    }
    T.fs = fs;
    T.limit_N = host_limit > 0 && host_limit < T.force_limit_N ? host_limit : T.force_limit_N;
    T.period_ns = (uint64_t)llround(1e9 / fs);
    T.max_ticks = ticks;
    T.k = 0;
    T.applied = 0;
    T.estopped = 0;
    T.faults = 0;
    T.status = 0;
    T.road = T.force = 0.0;
    T.malformed = T.foreign = T.missed = T.late = T.future = T.duplicate = T.unexpected = T.repeated_hello = 0;
    qcar_hw_enable(0);
    qcar_hw_write(0.0, 0.0);
    send_ack(pk->session, &net_from, 0, fs,
             QCAR_CAP_POST_COMMAND_SAMPLE | QCAR_CAP_BODY_POSITION | QCAR_CAP_UNSPRUNG_POSITION |
             (qcar_hw_capabilities() & QCAR_CAP_EMULATED));
    T.state = RUNNING;
    T.t0 = T.last_valid_ns = qcar_hw_clock_ns();
    send_measurement(T.t0);   /* MEASUREMENT 0, at rest */
}

static void on_command(const struct packet *pk) {
    const uint8_t *p = pk->payload;
    uint32_t flags = get_u32(p + 24);
    if (flags & QCAR_CMD_ESTOP) {   /* obeyed whatever the sequence; latched; it does not feed the watchdog */
        apply(0.0, 0.0, flags);
        if (pk->seq == T.k && !T.applied) {
            T.applied = 1;
            take_group(T.k);
        }
        return;
    }
    if (pk->seq < T.k) { T.late++; return; }      /* its tick is past */
    if (pk->seq > T.k) { T.future++; return; }    /* not buffered */
    if (T.applied) { T.duplicate++; return; }
    apply(get_f64(p), get_f64(p + 16), flags);
    T.applied = 1;
    T.last_valid_ns = qcar_hw_clock_ns();
    take_group(T.k);   /* sample group k, right after command k took effect */
}

static void on_packet(const uint8_t *buf, uint32_t len) {
    struct packet pk;
    if (parse(buf, len, &pk) != 0) { T.malformed++; return; }
    if (T.state == RUNNING) {
        if (!same_addr(&net_from, &T.host) || pk.session != T.session) { T.foreign++; return; }
        if (pk.type == QCAR_HELLO) { T.repeated_hello++; net_send(&T.host, T.ack, T.ack_len); return; }
        if (pk.type == QCAR_COMMAND) { on_command(&pk); return; }
        if (pk.type == QCAR_STOP) {
            send_stop(T.session, &T.host, get_u32(pk.payload), "ack");
            qcar_hw_write(T.road, 0.0);
            qcar_hw_enable(0);
            T.force = 0.0;
            T.state = ENDED;
            T.refused = 0;
            report("STOP from the host");
            return;
        }
        T.unexpected++;
        return;
    }
    if (T.state == ENDED && pk.session == T.session && same_addr(&net_from, &T.host)) {
        if (pk.type == QCAR_STOP) { T.repeated_stop++; net_send(&T.host, T.stop, T.stop_len); return; }
        if (pk.type == QCAR_HELLO && !T.refused) return;   /* a late resend of a session that ran */
    }
    if (pk.type == QCAR_HELLO) { on_hello(&pk); return; }
    T.unexpected++;   /* IDLE or ENDED: commands and STOPs of no running session */
}

static double arg_double(const char *name, const char *v) {
    char *end;
    double d = strtod(v, &end);
    if (*end != '\0' || !(d > 0) || d != d || d > 1e12) {
        fprintf(stderr, "qcar_target: %s: expected a number > 0, got '%s'\n", name, v);
        exit(2);
    }
    return d;
}

int main(int argc, char **argv) {
    const char *bind_addr = "127.0.0.1";
    int port = QCAR_DEFAULT_PORT, i;
    uint8_t buf[QCAR_MAX_DATAGRAM + 1];
    T.watchdog_s = 0.05;
    T.force_limit_N = 100.0;
    T.max_rate_Hz = 10000.0;
    for (i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--bind") == 0) bind_addr = argv[i + 1];
        else if (strcmp(argv[i], "--port") == 0) port = (int)arg_double("--port", argv[i + 1]);
        else if (strcmp(argv[i], "--watchdog") == 0) T.watchdog_s = arg_double("--watchdog", argv[i + 1]);
        else if (strcmp(argv[i], "--force-limit") == 0) T.force_limit_N = arg_double("--force-limit", argv[i + 1]);
        else if (strcmp(argv[i], "--max-rate") == 0) T.max_rate_Hz = arg_double("--max-rate", argv[i + 1]);
#ifndef QCAR_TARGET_NO_SIM_PLANT
        else if (strcmp(argv[i], "--fault-at-tick") == 0)
            sim.fault_at_tick = (long)arg_double("--fault-at-tick", argv[i + 1]);
        else if (strcmp(argv[i], "--fault") == 0)
            sim.fault = (uint32_t)arg_double("--fault", argv[i + 1]) & (QCAR_ST_DRIVE_FAULT | QCAR_ST_LIMIT_SWITCH | QCAR_ST_ESTOP);
#endif
        else { fprintf(stderr, "qcar_target: unknown option '%s'\n", argv[i]); return 2; }
    }
    if (i < argc) { fprintf(stderr, "qcar_target: option '%s' needs a value\n", argv[i]); return 2; }
    if (qcar_crc32((const uint8_t *)"123456789", 9) != 0xCBF43926u) {
        fprintf(stderr, "qcar_target: CRC-32 self-test failed\n");
        return 1;
    }
    if (port < 1 || port > 65535 || net_open(bind_addr, port) != 0) {
        fprintf(stderr, "qcar_target: cannot bind UDP %s:%d (%s)\n", bind_addr, port, strerror(errno));
        return 1;
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    T.state = IDLE;
    fprintf(stderr, "qcar_target: %s on udp://%s:%d, watchdog %g s, force limit %g N\n", TARGET_NAME, bind_addr,
            port, T.watchdog_s, T.force_limit_N);
    while (!quit) {
        uint64_t now = qcar_hw_clock_ns(), wait = 50000000u;   /* idle: look at quit every 50 ms */
        uint32_t n;
        if (T.state == RUNNING) {
            /* Absolute deadlines t_k = t0 + k T: a late tick does not shift the ones after it. */
            uint64_t due = T.t0 + (uint64_t)(T.k + 1) * T.period_ns;
            if (now >= due) { tick(now); continue; }
            wait = due - now;
        }
        n = net_recv(buf, wait);
        if (n > 0) on_packet(buf, n);
    }
    qcar_hw_write(T.road, 0.0);
    qcar_hw_enable(0);
    close(net_fd);
    return 0;
}
