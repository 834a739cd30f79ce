// Acceptance of the offline identification on synthetic data with known parameters.

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "identify/test/synthetic.hpp"

using namespace teleop::identify;
namespace syn = teleop::identify::synthetic;

namespace {

const syn::AdmittanceTruth kAdm;
const syn::ImpedanceTruth kImp;

// Relative errors of every identified parameter (12 for admittance, 18 for impedance).
std::vector<double> rel_errors(const IdentificationResult& r) {
  std::vector<double> e;
  for (int i = 0; i < 6; ++i) {
    EXPECT_TRUE(r.axes[i].identifiable) << "axis " << i << ": " << r.axes[i].reason;
    if (r.side == Side::kAdmittance) {
      e.push_back(std::abs(r.axes[i].M.value / kAdm.M(i) - 1));
      e.push_back(std::abs(r.axes[i].D.value / kAdm.D(i) - 1));
    } else {
      e.push_back(std::abs(r.axes[i].M.value / kImp.M(i) - 1));
      e.push_back(std::abs(r.axes[i].D.value / kImp.D(i) - 1));
      e.push_back(std::abs(r.axes[i].K.value / kImp.K(i) - 1));
    }
  }
  return e;
}

double max_of(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

Options fast_options() {
  Options o;
  o.bootstrap_samples = 0;
  o.num_threads = 2;
  return o;
}

std::string what_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Identify, NoiseFreeRecoversParametersWithin0p01Percent) {
  syn::Spec spec;
  spec.duration = 30.0;
  const auto ra = identify_admittance(syn::make_admittance(spec, kAdm), fast_options());
  const auto ri = identify_impedance(syn::make_impedance(spec, kImp), fast_options());
  EXPECT_LT(max_of(rel_errors(ra)), 1e-4) << ra.summary();
  EXPECT_LT(max_of(rel_errors(ri)), 1e-4) << ri.summary();
  for (int i = 0; i < 6; ++i) {
    EXPECT_LT(ra.axes[i].nrmse, 1e-4);
    EXPECT_LT(ri.axes[i].nrmse, 1e-4);
  }
}

// A jittering loop: each tick 1 ms plus up to 0.3 ms late (uniform), the device stepping
// backward Euler in 1 ms sub-steps plus the remainder with the tick's input held (as
// SimulatedHapticDevice::write does). Fitted on the logged intervals (AdmittanceData::h) the
// noise-free fit is exact again; on the nominal dt it is biased (the bias the real services'
// logs showed before the fit knew the ticks).
TEST(Identify, AdmittanceFitOnTheTickIntervalsIsExactUnderJitter) {
  syn::Spec spec;
  spec.duration = 30.0;
  AdmittanceData data = syn::make_admittance(spec, kAdm);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> late(0.0, 3e-4);
  data.h.resize(data.V_H.size());
  for (double& h : data.h) h = 1e-3 + late(rng);
  for (std::size_t k = 0; k + 1 < data.V_H.size(); ++k) {
    const Vec6 u = data.tau_H[k] + data.tau_fb[k];
    Vec6 v = data.V_H[k];
    for (double left = data.h[k]; left > 1e-9;) {
      const double s = std::min(left, 1e-3);
      v = (kAdm.M.cwiseProduct(v) + s * u).cwiseQuotient(kAdm.M + s * kAdm.D);
      left -= s;
    }
    data.V_H[k + 1] = v;
  }
  const auto on_ticks = identify_admittance(data, fast_options());
  EXPECT_LT(max_of(rel_errors(on_ticks)), 1e-6) << on_ticks.summary();
  data.h.clear();
  const auto uniform = identify_admittance(data, fast_options());
  EXPECT_GT(max_of(rel_errors(uniform)), 100 * max_of(rel_errors(on_ticks))) << uniform.summary();
}

TEST(Identify, At40dBWithin0p1Percent) {
  syn::Spec spec;
  spec.duration = 30.0;
  spec.output_snr_db = 40.0;
  spec.seed = 7;
  const auto ra = identify_admittance(syn::make_admittance(spec, kAdm), fast_options());
  const auto ri = identify_impedance(syn::make_impedance(spec, kImp), fast_options());
  EXPECT_LT(max_of(rel_errors(ra)), 1e-3) << ra.summary();
  EXPECT_LT(max_of(rel_errors(ri)), 1e-3) << ri.summary();
  // White output noise at 40 dB: the fit explains everything but the noise (1 % rms).
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(ra.axes[i].nrmse, 0.01, 0.002);
    EXPECT_NEAR(ri.axes[i].nrmse, 0.01, 0.002);
  }
}

// 1 % of the output samples are spikes of 10x the signal rms: the Huber loss keeps the
// estimate at the 30 dB accuracy, where plain least squares degrades.
TEST(Identify, HuberLossRejectsOutliers) {
  syn::Spec spec;
  spec.dt = 2e-3;
  spec.duration = 30.0;
  spec.output_snr_db = 30.0;
  spec.outlier_fraction = 0.01;
  spec.outlier_scale = 10.0;
  spec.seed = 300;
  const auto ad = syn::make_admittance(spec, kAdm);
  const auto id = syn::make_impedance(spec, kImp);
  const double robust =
      std::max(max_of(rel_errors(identify_admittance(ad, fast_options()))),
               max_of(rel_errors(identify_impedance(id, fast_options()))));
  Options plain = fast_options();
  plain.huber_k = std::numeric_limits<double>::infinity();
  const double ls = std::max(max_of(rel_errors(identify_admittance(ad, plain))),
                             max_of(rel_errors(identify_impedance(id, plain))));
  std::printf("1 %% outliers: max |error| Huber %.3f %%, least squares %.3f %%\n", 100 * robust,
              100 * ls);
  EXPECT_LT(robust, 0.01);
  EXPECT_LT(robust, ls);
}

// Why the output-error fit exists: on the same noisy series the equation-error estimate
// (differentiated velocities) is biased far beyond the output-error one.
TEST(Identify, OutputErrorBeatsEquationErrorAt30dB) {
  syn::Spec spec;
  spec.dt = 2e-3;
  spec.duration = 30.0;
  spec.output_snr_db = 30.0;
  spec.seed = 400;
  const auto id = syn::make_impedance(spec, kImp);
  const auto ad = syn::make_admittance(spec, kAdm);
  Options ee = fast_options();
  ee.equation_error_only = true;
  const auto ri_ee = identify_impedance(id, ee);
  const auto ra_ee = identify_admittance(ad, ee);
  const auto ri = identify_impedance(id, fast_options());
  const auto ra = identify_admittance(ad, fast_options());
  double mass_ee = 0.0, mass_oe = 0.0;  // mean relative mass error over the 12 axes
  for (int i = 0; i < 6; ++i) {
    mass_ee += (std::abs(ri_ee.axes[i].M.value / kImp.M(i) - 1) +
                std::abs(ra_ee.axes[i].M.value / kAdm.M(i) - 1)) / 12;
    mass_oe += (std::abs(ri.axes[i].M.value / kImp.M(i) - 1) +
                std::abs(ra.axes[i].M.value / kAdm.M(i) - 1)) / 12;
  }
  std::printf("30 dB mean |mass error|: equation error %.2f %%, output error %.3f %%\n",
              100 * mass_ee, 100 * mass_oe);
  EXPECT_LT(mass_oe, 0.01);
  EXPECT_GT(mass_ee, 5 * mass_oe);
}

TEST(Identify, UnexcitedAxisIsReportedNotIdentifiable) {
  syn::Spec spec;
  spec.dt = 2e-3;
  spec.duration = 20.0;
  spec.output_snr_db = 40.0;
  spec.input_rms(2) = 0.0;  // z never pushed
  const auto ra = identify_admittance(syn::make_admittance(spec, kAdm), fast_options());
  EXPECT_FALSE(ra.axes[2].identifiable);
  EXPECT_NE(ra.axes[2].reason.find("not identifiable"), std::string::npos) << ra.axes[2].reason;
  EXPECT_NE(ra.axes[2].reason.find("input standard deviation"), std::string::npos);
  EXPECT_TRUE(std::isnan(ra.axes[2].M.value));
  for (int i : {0, 1, 3, 4, 5}) EXPECT_TRUE(ra.axes[i].identifiable) << ra.axes[i].reason;
  EXPECT_FALSE(ra.all_identifiable());
  EXPECT_NE(ra.summary().find("not identifiable"), std::string::npos);

  // Roll carries only sensor noise: the input varies, but it does not drive the output, so
  // the Fisher information of the model parameters is tiny.
  auto id = syn::make_impedance(spec, kImp);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (std::size_t k = 0; k < id.e_pose.size(); ++k) {
    id.tau_ext[k](3) = 0.01 * n01(rng);
    id.e_pose[k](3) = 1e-3 * n01(rng);
    id.e_twist[k](3) = 1e-2 * n01(rng);
  }
  const auto ri = identify_impedance(id, fast_options());
  EXPECT_FALSE(ri.axes[3].identifiable) << ri.summary();
  EXPECT_NE(ri.axes[3].reason.find("not identifiable"), std::string::npos) << ri.axes[3].reason;
  EXPECT_FALSE(ri.axes[2].identifiable);
  EXPECT_TRUE(ri.axes[0].identifiable) << ri.axes[0].reason;
}

TEST(Identify, BadSeriesAreRejectedWithClearMessages) {
  syn::Spec spec;
  spec.duration = 1.0;  // less than two 3 s segments
  const auto short_adm = syn::make_admittance(spec, kAdm);
  std::string msg = what_of([&] { identify_admittance(short_adm, fast_options()); });
  EXPECT_NE(msg.find("series too short"), std::string::npos) << msg;
  EXPECT_NE(msg.find("1000 samples"), std::string::npos) << msg;
  EXPECT_NE(msg.find("min_segments"), std::string::npos) << msg;
  const auto short_imp = syn::make_impedance(spec, kImp);
  msg = what_of([&] { identify_impedance(short_imp, fast_options()); });
  EXPECT_NE(msg.find("identify_impedance: series too short"), std::string::npos) << msg;

  spec.duration = 10.0;
  auto bad = syn::make_admittance(spec, kAdm);
  bad.tau_fb.pop_back();
  msg = what_of([&] { identify_admittance(bad, fast_options()); });
  EXPECT_NE(msg.find("'tau_fb' has 9999 samples, expected 10000"), std::string::npos) << msg;

  bad = syn::make_admittance(spec, kAdm);
  bad.V_H[1234](4) = std::nan("");
  msg = what_of([&] { identify_admittance(bad, fast_options()); });
  EXPECT_NE(msg.find("'V_H'[1234](4)"), std::string::npos) << msg;

  bad = syn::make_admittance(spec, kAdm);
  bad.dt = 0.0;
  msg = what_of([&] { identify_admittance(bad, fast_options()); });
  EXPECT_NE(msg.find("'dt' = 0 must be > 0"), std::string::npos) << msg;
}

// Two recordings with different initial states, concatenated: with the break declared, no
// segment straddles the jump and the fit stays exact.
TEST(Identify, BreaksSeparateConcatenatedRecordings) {
  syn::Spec spec;
  spec.duration = 12.0;
  auto a = syn::make_impedance(spec, kImp);
  spec.seed = 2;
  const auto b = syn::make_impedance(spec, kImp);
  const std::size_t n = a.e_pose.size();
  for (std::size_t k = 1000; k < b.e_pose.size(); ++k) {  // b starts mid-motion
    a.e_pose.push_back(b.e_pose[k]);
    a.e_twist.push_back(b.e_twist[k]);
    a.tau_ext.push_back(b.tau_ext[k]);
  }
  a.breaks = {n};
  EXPECT_LT(max_of(rel_errors(identify_impedance(a, fast_options()))), 1e-4);
  a.breaks = {a.e_pose.size() + 1};
  const std::string msg = what_of([&] { identify_impedance(a, fast_options()); });
  EXPECT_NE(msg.find("'breaks'"), std::string::npos) << msg;
}

TEST(Identify, ProgressCallbackSeesEveryAxisAndIteration) {
  syn::Spec spec;
  spec.dt = 2e-3;
  spec.duration = 12.0;
  spec.output_snr_db = 40.0;
  Options opt = fast_options();
  std::vector<int> calls(6, 0), max_iteration(6, -1);
  opt.progress = [&](const Progress& p) {
    EXPECT_EQ(p.side, Side::kImpedance);
    ASSERT_GE(p.axis, 0);
    ASSERT_LT(p.axis, 6);
    ++calls[p.axis];
    max_iteration[p.axis] = std::max(max_iteration[p.axis], p.iteration);
  };
  const auto r = identify_impedance(syn::make_impedance(spec, kImp), opt);
  for (int i = 0; i < 6; ++i) {
    EXPECT_GE(calls[i], r.axes[i].iterations) << "axis " << i;
    EXPECT_GT(max_iteration[i], 0);
  }
}

TEST(Identify, YamlMatchesServiceConfigKeys) {
  syn::Spec spec;
  spec.dt = 2e-3;
  spec.duration = 12.0;
  spec.output_snr_db = 40.0;
  const auto ra = identify_admittance(syn::make_admittance(spec, kAdm), fast_options());
  const auto ri = identify_impedance(syn::make_impedance(spec, kImp), fast_options());

  const YAML::Node a = YAML::Load(to_yaml(ra));
  ASSERT_TRUE(a["haptic"]["admittance"]["M"].IsSequence());
  ASSERT_EQ(a["haptic"]["admittance"]["M"].size(), 6u);
  ASSERT_EQ(a["haptic"]["admittance"]["D"].size(), 6u);
  EXPECT_FALSE(a["haptic"]["admittance"]["K"]);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(a["haptic"]["admittance"]["M"][i].as<double>(), ra.axes[i].M.value,
                1e-8 * ra.axes[i].M.value);
    EXPECT_NEAR(a["haptic"]["admittance"]["D"][i].as<double>(), ra.axes[i].D.value,
                1e-8 * ra.axes[i].D.value);
  }
  const std::string path = std::string(::testing::TempDir()) + "/identified_vehicle.yaml";
  write_yaml(ri, path);
  const YAML::Node v = YAML::LoadFile(path);
  for (const char* key : {"M", "D", "K"}) ASSERT_EQ(v["vehicle"]["impedance"][key].size(), 6u);
  EXPECT_NEAR(v["vehicle"]["impedance"]["K"][5].as<double>(), ri.axes[5].K.value, 1e-6);

  // Refuses a partial result unless fallbacks are given, and then writes them.
  spec.input_rms(4) = 0.0;
  const auto partial = identify_admittance(syn::make_admittance(spec, kAdm), fast_options());
  const std::string msg = what_of([&] { to_yaml(partial); });
  EXPECT_NE(msg.find("axes not identifiable: pitch"), std::string::npos) << msg;
  YamlFallback fb;
  fb.M(4) = 1.25;
  fb.D(4) = 0.75;
  const std::string text = to_yaml(partial, &fb);
  const YAML::Node p = YAML::Load(text);
  EXPECT_EQ(p["haptic"]["admittance"]["M"][4].as<double>(), 1.25);
  EXPECT_EQ(p["haptic"]["admittance"]["D"][4].as<double>(), 0.75);
  EXPECT_NE(text.find("FALLBACK values for axes: pitch"), std::string::npos) << text;
}
