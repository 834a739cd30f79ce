/* teleop driver plugin ABI, version 1: how a haptic device driver or a flight-controller bridge
 * plugs into teleop-station / teleop-vehicle without forking the project.
 *
 * A plugin is a shared library (C or C++, any compiler) exporting the C symbols below; the
 * service dlopen()s it when its config says
 *
 *   haptic:                               # station; the vehicle's `platform:` has the same shape
 *     backend: plugin
 *     plugin:
 *       path: /usr/lib/my_driver.so       # relative paths resolve against the working directory
 *       call_budget_us: 200               # budget of each read()/write() call [us]
 *       overrun_limit: 3                  # this many consecutive calls over budget = device fault
 *       config: {any: yaml}               # passed to create() as YAML text, untouched
 *
 * Contract
 * - Version: export teleop_driver_abi_version() returning TELEOP_DRIVER_ABI_VERSION of the
 *   header you built against; the host refuses any other value (exit code 2 at start-up).
 * - Threads: create() and destroy() run once, on the service's main thread, before and after
 *   the loop. read() and write() run on the service's 1 kHz real-time thread, never
 *   concurrently with each other: each cycle read() first, write() last. They must not block,
 *   sleep or wait on I/O: a driver that talks to hardware does so on its own thread and hands
 *   the latest state over (e.g. a lock-free buffer); read()/write() only copy.
 * - Budget: the host times every read()/write() call. After `overrun_limit` consecutive calls
 *   longer than `call_budget_us`, the device is faulted for the rest of the run: the host stops
 *   calling read()/write() and reports ok = 0 (hold). A call cannot be interrupted, so one call
 *   that never returns does stall the loop; the other side's watchdog then holds (the vehicle
 *   holds 100 ms after its last reference, the station fades feedback 100 ms after its last
 *   feedback). Keep calls short; the host reports their p50 / p99.9 at exit.
 * - Errors: create() returns NULL and writes a message (NUL-terminated, at most error_size
 *   bytes) on failure: the service exits with code 2 naming the device, the file and the message.
 *   read()/write() return TELEOP_DRIVER_OK or any other value for an error; an error (or a C++
 *   exception escaping a call) makes that cycle's reading not ok. Set ok = 0 yourself for a
 *   device fault (sensor timeout, e-stop, lost link). ok = 0 means: the station sends hold
 *   references and renders nothing / the vehicle holds its pose; tracking resumes only after the
 *   operator re-arms.
 * - Time: t is the service's steady clock [s] (monotonic, arbitrary origin), rate_hz the loop
 *   rate read()/write() are called at.
 * - Units SI. Twists and wrenches are [linear; angular]; quaternions w, x, y, z. Frames: M the
 *   handle's idle pose, H the handle, W the world (z up), S the vehicle body at its CoM (x along
 *   the tool), Sref the reference.
 */
#ifndef TELEOP_DRIVER_ABI_H_
#define TELEOP_DRIVER_ABI_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TELEOP_DRIVER_ABI_VERSION 1u
#define TELEOP_DRIVER_OK 0

enum teleop_button { TELEOP_BUTTON_NONE = 0, TELEOP_BUTTON_ARM = 1, TELEOP_BUTTON_DISARM = 2 };

/* ---- haptic device (station) ---- */
typedef struct teleop_haptic_info {
  int32_t renders_force; /* 0: unilateral (no interaction feedback rendered); host default 1 */
} teleop_haptic_info;

typedef struct teleop_haptic_reading {
  double p_MH[3];       /* handle position in M [m] */
  double q_MH[4];       /* handle orientation, M -> H, unit quaternion w, x, y, z */
  double V_H[6];        /* handle twist relative to M, in H [m/s; rad/s] */
  double tau_H[6];      /* human wrench on the handle, in H [N; N m] (0 if not sensed) */
  int32_t button;       /* enum teleop_button pressed since the last read */
  int32_t ok;           /* 0: device fault -> hold */
} teleop_haptic_reading;

/* The host fills *out with the idle pose, zero twist and wrench, no button, ok = 1 before each
 * read(). tau_fb_M: the wrench to render on the handle, in M [N; N m], until the next write(). */
void* teleop_haptic_create(const char* config_yaml, double rate_hz, teleop_haptic_info* info, char* error,
                           size_t error_size);
int teleop_haptic_read(void* driver, double t, teleop_haptic_reading* out);
int teleop_haptic_write(void* driver, double t, const double tau_fb_M[6]);
void teleop_haptic_destroy(void* driver);

/* ---- vehicle platform (vehicle) ---- */
typedef struct teleop_platform_reading {
  double p_WS[3];          /* CoM position in W [m] */
  double q_WS[4];          /* orientation W -> S, unit quaternion w, x, y, z */
  double v_W[3];           /* CoM velocity in W [m/s] */
  double w_S[3];           /* angular rate in S [rad/s] */
  double wrench_ext_S[6];  /* F/T reading moved to the CoM, in S [N; N m] */
  int32_t in_contact;      /* contact detector */
  int32_t ok;              /* 0: state estimate or F/T faulty -> hold */
} teleop_platform_reading;

typedef struct teleop_platform_command {
  double u_S[6];           /* control wrench at the CoM, in S [N; N m] */
  double p_WSref[3];       /* reference position in W [m] (for an onboard impedance controller) */
  double q_WSref[4];       /* reference orientation W -> Sref, w, x, y, z */
  double v_ref_W[3];       /* reference velocity in W [m/s] */
  double w_ref_Sref[3];       /* reference angular rate in Sref [rad/s] */
} teleop_platform_command;

/* The host fills *out with the identity pose, zeros, ok = 1 before each read(). */
void* teleop_platform_create(const char* config_yaml, double rate_hz, char* error, size_t error_size);
int teleop_platform_read(void* driver, double t, teleop_platform_reading* out);
int teleop_platform_write(void* driver, double t, const teleop_platform_command* command);
void teleop_platform_destroy(void* driver);

/* ---- both ---- */
uint32_t teleop_driver_abi_version(void);

#ifdef __cplusplus
}
#endif

#endif /* TELEOP_DRIVER_ABI_H_ */
