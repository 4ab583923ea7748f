/* The machine's own timing, without frenet: a bare 1 kHz loop sleeping to absolute deadlines
 * with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) and doing nothing else, to compare with
 * `frenet live`'s period jitter (docs/realtime.md, "Timing on this machine"). Prints one line:
 * period jitter |Δwake − T| and wake-up lateness p50 / p99 / max [µs], the wake-ups more than
 * 1 ms late, the longest gap between two wake-ups, and (pinned) the steal time of its CPU in
 * /proc/stat over the run: time the hypervisor ran something else on that virtual CPU.
 *
 *   cc -O2 -o sleep-jitter tools/sleep-jitter.c
 *   ./sleep-jitter SECONDS [FIFO_PRIORITY|0] [CPU|-1] [abs|rel] [TIMERSLACK_NS|-1]
 *
 * rel: a relative nanosleep of (deadline − now), as std::thread::sleep does. */
#define _GNU_SOURCE
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>
#include <unistd.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The steal time of CPU `cpu` so far [s] (the 8th number of its /proc/stat line), −1 if unknown. */
static double steal(int cpu) {
  FILE *f = fopen("/proc/stat", "r");
  char line[512], name[16];
  double v = -1;
  if (!f) return -1;
  snprintf(name, sizeof name, "cpu%d ", cpu);
  while (fgets(line, sizeof line, f))
    if (strncmp(line, name, strlen(name)) == 0) {
      unsigned long long x[8];
      if (sscanf(line + strlen(name), "%llu %llu %llu %llu %llu %llu %llu %llu", &x[0], &x[1],
                 &x[2], &x[3], &x[4], &x[5], &x[6], &x[7]) == 8)
        v = x[7] / (double)sysconf(_SC_CLK_TCK);
    }
  fclose(f);
  return v;
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double pct(double *v, long n, double p) {
  long i = (long)(p * n + 0.999999);
  if (i < 1) i = 1;
  if (i > n) i = n;
  return v[i - 1];
}

int main(int argc, char **argv) {
  double secs = argc > 1 ? atof(argv[1]) : 5;
  int prio = argc > 2 ? atoi(argv[2]) : 0;
  int cpu = argc > 3 ? atoi(argv[3]) : -1;
  int rel = argc > 4 && strcmp(argv[4], "rel") == 0;
  long slack = argc > 5 ? atol(argv[5]) : -1;
  const double T = 1e-3;
  long n = (long)(secs / T);
  double *late = malloc(n * sizeof *late), *jit = malloc(n * sizeof *jit);
  if (!late || !jit) return 1;
  char what[160] = "";
  if (prio > 0) {
    struct sched_param sp = {.sched_priority = prio};
    strcat(what, sched_setscheduler(0, SCHED_FIFO, &sp) == 0 ? "SCHED_FIFO " : "(no FIFO) ");
    mlockall(MCL_CURRENT | MCL_FUTURE);
  }
  if (cpu >= 0) {
    cpu_set_t s;
    CPU_ZERO(&s);
    CPU_SET(cpu, &s);
    strcat(what, sched_setaffinity(0, sizeof s, &s) == 0 ? "pinned " : "(not pinned) ");
  }
  if (slack >= 0) prctl(PR_SET_TIMERSLACK, slack > 0 ? slack : 1);
  double steal0 = cpu >= 0 ? steal(cpu) : -1;
  struct timespec t0;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  double start = t0.tv_sec + 1e-9 * t0.tv_nsec, prev = start;
  long over = 0;
  double gap = 0;
  for (long k = 1; k <= n; k++) {
    double d = start + k * T;
    if (rel) {
      double w = d - now();
      if (w > 0) {
        struct timespec ts = {(time_t)w, (long)((w - (time_t)w) * 1e9)};
        nanosleep(&ts, NULL);
      }
    } else {
      long ns = t0.tv_nsec + (long)(k * 1000000L);
      struct timespec ts = {t0.tv_sec + ns / 1000000000L, ns % 1000000000L};
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL);
    }
    double w = now();
    late[k - 1] = w - d;
    jit[k - 1] = w - prev - T < 0 ? prev + T - w : w - prev - T;
    if (w - prev > gap) gap = w - prev;
    if (w - d > T) over++;
    prev = w;
  }
  double stolen = steal0 >= 0 ? steal(cpu) - steal0 : -1;
  qsort(late, n, sizeof *late, cmp);
  qsort(jit, n, sizeof *jit, cmp);
  printf("sleep-jitter %s%s, %.0f s: period jitter p50 %.1f p99 %.1f max %.1f us; late p50 %.1f "
         "p99 %.1f max %.1f us; %ld wake-ups > 1 ms late; longest period %.2f ms",
         what, rel ? "relative nanosleep" : "clock_nanosleep TIMER_ABSTIME", secs,
         1e6 * pct(jit, n, .5), 1e6 * pct(jit, n, .99), 1e6 * jit[n - 1], 1e6 * pct(late, n, .5),
         1e6 * pct(late, n, .99), 1e6 * late[n - 1], over, 1e3 * gap);
  if (stolen >= 0) printf("; CPU %d steal %.0f ms", cpu, 1e3 * stolen);
  printf("\n");
  return 0;
}
