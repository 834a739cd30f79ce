#pragma once
// Synthetic identification data with known parameters: the devices' discrete laws of
// eq. (2) and (3) at the sample rate (see identify.hpp) driven by a multisine on every axis,
// held over each sample interval, then corrupted with white noise at a chosen SNR on the output and/or the input,
// and optionally with outliers. Used by the identify tests and benchmark.

#include <limits>

#include "identify/identify.hpp"

namespace teleop::identify::synthetic {

struct Spec {
  double dt = 1e-3;             // sample period [s]
  double duration = 60.0;       // [s]
  double f_min_hz = 0.05;       // multisine band [Hz]
  double f_max_hz = 5.0;
  int components = 16;          // sines per axis, log-spaced, random phases
  Vec6 input_rms = (Vec6() << 10, 10, 10, 1, 1, 1).finished();  // [N; N m]; 0 = unexcited
  double output_snr_db = std::numeric_limits<double>::infinity();  // on the fitted output(s)
  double input_snr_db = std::numeric_limits<double>::infinity();   // on the logged input(s)
  double outlier_fraction = 0.0;  // of output samples replaced by a spike
  double outlier_scale = 10.0;    // spike size in output rms
  unsigned seed = 1;
};

// Defaults: the paper's Table I for the haptic device.
struct AdmittanceTruth {
  Vec6 M = (Vec6() << 10, 10, 10, 1, 1, 1).finished();  // [kg; kg m^2]
  Vec6 D = (Vec6() << 5, 5, 5, 1, 1, 1).finished();     // [N s/m; N m s/rad]
};

// The vehicle service defaults (deploy/config/vehicle.yaml): critically damped, ~0.5 Hz.
struct ImpedanceTruth {
  Vec6 M = (Vec6() << 4.5, 4.5, 4.5, 0.3, 0.3, 0.3).finished();                  // [kg; kg m^2]
  Vec6 D = (Vec6() << 26.833, 26.833, 26.833, 2.1909, 2.1909, 2.1909).finished();  // [N s/m; N m s/rad]
  Vec6 K = (Vec6() << 40, 40, 40, 4, 4, 4).finished();                             // [N/m; N m/rad]
};

// tau_H carries the multisine, tau_fb a smaller independent one (as the rendered feedback
// would); both are logged with input noise.
AdmittanceData make_admittance(const Spec& spec, const AdmittanceTruth& truth = {});
// tau_ext is the multisine; e_pose and e_twist are both logged with output noise.
ImpedanceData make_impedance(const Spec& spec, const ImpedanceTruth& truth = {});

}  // namespace teleop::identify::synthetic
