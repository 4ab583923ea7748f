/*
 * torque_cycle.c: frenet's controller in a 1 kHz torque cycle, in the shape of Kinova's Kortex
 * low-level torque-control examples (read the feedback, compute the torques, write the command,
 * once per period), against `frenet arm-sim --udp` standing in for the arm's BaseCyclic client.
 *
 *   frenet arm-sim --udp 127.0.0.1:PORT --scenario SCENARIO &
 *   torque_cycle SCENARIO 127.0.0.1:PORT [DURATION_S [TORQUE_RATE]]
 *
 * Ticks at absolute deadlines t0 + k*T (clock_nanosleep, TIMER_ABSTIME), T the scenario's
 * control period. Each tick: the newest state (stale and sequence-gap checks), the state guards,
 * frenet_controller_tick at the measured time, the command guards, the command. Any end (the
 * duration, a guard, a singular task Jacobian) is followed by the bounded stop (gravity
 * compensation minus joint damping within the torque and rate limits) until the arm is still,
 * then the arm's own hold. Prints the path error ‖e_d‖ (peak, and max after the first second).
 * Exit status: 0 completed, 3 a guard tripped, 2 an error (frenet_last_error() printed).
 *
 * Build (docs/realtime.md):
 *   cargo build -p frenet-capi
 *   cc -std=c11 -O2 -I crates/frenet-capi/include crates/frenet-capi/examples/torque_cycle.c \
 *      target/debug/libfrenet_capi.a -lm -lpthread -ldl -o torque_cycle
 */
#define _POSIX_C_SOURCE 200809L

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "frenet.h"

#define MAX_JOINTS 64

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void sleep_until(double t) {
    struct timespec ts;
    ts.tv_sec = (time_t)t;
    long ns = (long)((t - (double)ts.tv_sec) * 1e9);
    ts.tv_nsec = ns < 0 ? 0 : (ns > 999999999L ? 999999999L : ns);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) != 0) {
        /* EINTR: sleep on to the same deadline. */
    }
}

static int fail(const char *what) {
    fprintf(stderr, "torque_cycle: %s: %s\n", what, frenet_last_error());
    return 2;
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

int main(int argc, char **argv) {
    if (argc < 3 || argc > 5) {
        fprintf(stderr, "usage: %s SCENARIO 127.0.0.1:PORT [DURATION_S [TORQUE_RATE]]\n", argv[0]);
        return 2;
    }
    const char *scenario = argv[1];
    const char *address = argv[2];
    double duration = argc > 3 ? atof(argv[3]) : 3.0;
    if (!(duration > 0.0)) {
        fprintf(stderr, "torque_cycle: DURATION_S: expected a positive number, found %s\n", argv[3]);
        return 2;
    }

    /* Set-up, before the cycle: nothing in the cycle allocates. */
    FrenetController *ctrl = NULL;
    FrenetGuards *guards = NULL;
    FrenetUdpRobot *robot = NULL;
    if (frenet_controller_create(scenario, &ctrl) != FRENET_STATUS_OK) return fail("controller");
    if (frenet_guards_create(scenario, &guards) != FRENET_STATUS_OK) return fail("guards");
    if (argc > 4 && frenet_guards_set_torque_rate(guards, atof(argv[4])) != FRENET_STATUS_OK)
        return fail("TORQUE_RATE");
    size_t n = 0;
    double period = 0.0;
    FrenetGuardLimits lim;
    if (frenet_controller_joints(ctrl, &n) != FRENET_STATUS_OK ||
        frenet_controller_period(ctrl, &period) != FRENET_STATUS_OK ||
        frenet_guards_limits(guards, &lim) != FRENET_STATUS_OK)
        return fail("controller");
    if (n > MAX_JOINTS) {
        fprintf(stderr, "torque_cycle: %zu joints, at most %d\n", n, MAX_JOINTS);
        return 2;
    }
    if (frenet_udp_robot_connect(address, n, &robot) != FRENET_STATUS_OK) return fail("robot");

    double q[MAX_JOINTS], q_dot[MAX_JOINTS], tau[MAX_JOINTS];
    double u[MAX_JOINTS], u_last[MAX_JOINTS], g[MAX_JOINTS];
    double e_d[3], t_arm = 0.0;
    uint64_t seq = 0, last_seq = 0;

    /* As Kinova's examples do: the first feedback before the cycle (here: wait up to 2 s). */
    double start = now_s();
    for (;;) {
        FrenetStatus s = frenet_udp_robot_read(robot, &seq, &t_arm, q, n, q_dot, n, tau, n);
        if (s == FRENET_STATUS_OK) break;
        if (s != FRENET_STATUS_NO_STATE) return fail("feedback");
        if (now_s() - start > 2.0) {
            fprintf(stderr, "torque_cycle: no state from the arm at %s within 2 s\n", address);
            return 2;
        }
        sleep_until(now_s() + 1e-3);
    }
    last_seq = seq;

    FrenetStopReason reason = FRENET_STOP_REASON_COMPLETED;
    FrenetTrip trip = {FRENET_STOP_REASON_COMPLETED, -1, NAN, NAN};
    int tripped = 0, have_last = 0;
    unsigned stale = 0;
    long missed = 0, ticks = 0;
    double t_sent = 0.0, t = 0.0, e_peak = 0.0, e_tail = 0.0;
    const long total = lround(duration / period);
    const double t0 = now_s();

    /* The cycle. */
    for (long k = 0;; k++) {
        const double deadline = t0 + (double)k * period;
        sleep_until(deadline);
        t = now_s() - t0;

        /* 1. Feedback: the newest state, if a new one came. */
        FrenetStatus s = frenet_udp_robot_read(robot, &seq, &t_arm, q, n, q_dot, n, tau, n);
        if (s == FRENET_STATUS_OK) {
            if (seq - last_seq - 1 > lim.max_seq_gap) {
                reason = FRENET_STOP_REASON_SEQUENCE_GAP;
                tripped = 1;
                break;
            }
            last_seq = seq;
            stale = 0;
        } else if (s == FRENET_STATUS_NO_STATE) {
            if (++stale >= lim.stale_periods) {
                reason = FRENET_STOP_REASON_STALE_STATE;
                tripped = 1;
                break;
            }
        } else {
            return fail("feedback");
        }
        if (k >= total) break; /* completed */

        /* 2. The state guards. */
        if (frenet_guards_check_state(guards, q, n, q_dot, n, tau, n, &trip) == FRENET_STATUS_TRIPPED) {
            reason = trip.reason;
            tripped = 1;
            break;
        }

        /* 3. The controller at the measured time (it advances by the measured step). */
        s = frenet_controller_tick(ctrl, t, q, n, q_dot, n, u, n);
        if (s == FRENET_STATUS_SINGULAR || s == FRENET_STATUS_PROJECTION_FAILED) {
            reason = FRENET_STOP_REASON_SINGULAR;
            tripped = 1;
            break;
        }
        if (s != FRENET_STATUS_OK) return fail("tick");
        ticks++;
        if (frenet_controller_path_error(ctrl, e_d, 3) != FRENET_STATUS_OK) return fail("e_d");
        const double e = norm3(e_d);
        if (e > e_peak) e_peak = e;
        if (t >= 1.0 && e > e_tail) e_tail = e;
        double k_gain = 0.0;
        s = frenet_controller_gain_k(ctrl, &k_gain);
        const double *k_ptr = s == FRENET_STATUS_OK ? &k_gain : NULL;

        /* 4. The command guards (u is clamped to the torque limit in place). */
        s = frenet_guards_check_command(guards, u, n, have_last ? u_last : NULL, n, t - t_sent, e,
                                        k_ptr, &trip);
        if (s == FRENET_STATUS_TRIPPED) {
            reason = trip.reason;
            tripped = 1;
            break;
        }
        if (s != FRENET_STATUS_OK) return fail("command guards");

        /* 5. The command. */
        if (frenet_udp_robot_send_torque(robot, (uint64_t)k, u, n) != FRENET_STATUS_OK)
            return fail("command");
        memcpy(u_last, u, n * sizeof(double));
        have_last = 1;
        t_sent = t;

        const double end = now_s();
        if (end > deadline + period) missed++;
        /* Woken more than a period late: skip the deadlines already past (each missed). */
        const long behind = (long)floor((end - t0) / period);
        if (behind > k + 1) {
            missed += behind - k - 1;
            k = behind - 1;
        }
    }
    if (tripped) {
        fprintf(stderr, "torque_cycle: %s at t = %.6f s", frenet_stop_reason_name(reason), t);
        if (trip.reason == reason && trip.joint >= 0) fprintf(stderr, ", joint %d", trip.joint + 1);
        if (trip.reason == reason && !isnan(trip.value))
            fprintf(stderr, ": %g against the limit %g", trip.value, trip.limit);
        fprintf(stderr, "\n");
    }

    /* The bounded stop: ĝ(q) − D q̇ within the limits until the arm is still, then its hold. */
    long stop_ticks = 0;
    int at_rest = 0;
    int usable = stale < lim.stale_periods && reason != FRENET_STOP_REASON_NON_FINITE_STATE;
    if (usable) {
        if (!have_last) memcpy(u_last, tau, n * sizeof(double));
        const double t_stop = now_s();
        double still_since = -1.0;
        for (long j = 0;; j++) {
            sleep_until(t_stop + (double)j * period);
            const double ts = now_s() - t_stop;
            FrenetStatus s = frenet_udp_robot_read(robot, &seq, &t_arm, q, n, q_dot, n, tau, n);
            if (s != FRENET_STATUS_OK && s != FRENET_STATUS_NO_STATE) return fail("feedback");
            if (frenet_controller_gravity(ctrl, q, n, g, n) != FRENET_STATUS_OK ||
                frenet_guards_stop_command(guards, g, n, q_dot, n, u_last, n, period, u, n) !=
                    FRENET_STATUS_OK) {
                fprintf(stderr, "torque_cycle: no usable state for the stop (%s)\n", frenet_last_error());
                break;
            }
            if (frenet_udp_robot_send_torque(robot, (uint64_t)(total + j), u, n) != FRENET_STATUS_OK)
                return fail("command");
            memcpy(u_last, u, n * sizeof(double));
            stop_ticks++;
            int still = 1;
            for (size_t i = 0; i < n; i++)
                if (fabs(q_dot[i]) >= lim.still_q_dot) still = 0;
            if (!still) still_since = -1.0;
            else if (still_since < 0.0) still_since = ts;
            if (still_since >= 0.0 && ts - still_since >= lim.still_time) {
                at_rest = 1;
                break;
            }
            if (ts >= lim.stop_timeout) break;
        }
    }
    if (frenet_udp_robot_hold(robot) != FRENET_STATUS_OK) return fail("hold");

    printf("torque_cycle: %s after %ld ticks at %g Hz (%ld missed deadlines); "
           "bounded stop %ld ticks, %s; then the arm's hold\n",
           frenet_stop_reason_name(reason), ticks, 1.0 / period, missed, stop_ticks,
           at_rest ? "came to rest" : "did not come to rest");
    printf("path error |e_d| [mm]: peak %.4f, max for t >= 1 s %.4f\n", 1e3 * e_peak, 1e3 * e_tail);

    frenet_udp_robot_destroy(robot); /* says bye: the arm-sim ends */
    frenet_guards_destroy(guards);
    frenet_controller_destroy(ctrl);
    return tripped ? 3 : 0;
}
