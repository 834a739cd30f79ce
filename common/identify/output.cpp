// The human-readable summary and the YAML overlay of an IdentificationResult.
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "identify/identify.hpp"

namespace teleop::identify {
namespace {

constexpr const char* kAxisNames[6] = {"x", "y", "z", "roll", "pitch", "yaw"};

}  // namespace

std::string IdentificationResult::summary() const {
  std::ostringstream os;
  const bool imp = side == Side::kImpedance;
  os << (imp ? "vehicle impedance (eq. 3)" : "haptic admittance (eq. 2)") << ", 95 % interval from "
     << (bootstrap_used ? "segment bootstrap" : "covariance") << "\n";
  os << std::setprecision(5);
  for (int i = 0; i < 6; ++i) {
    const AxisResult& a = axes[i];
    os << "  " << std::setw(5) << kAxisNames[i] << ": ";
    if (!a.identifiable) {
      os << a.reason << "\n";
      continue;
    }
    auto put = [&](const char* n, const ParameterEstimate& e) {
      os << n << " = " << e.value << " +- " << e.std_error << " [" << e.ci95_low << ", "
         << e.ci95_high << "]  ";
    };
    put("M", a.M);
    put("D", a.D);
    if (imp) put("K", a.K);
    os << "nrmse " << a.nrmse << "\n";
  }
  return os.str();
}

std::string to_yaml(const IdentificationResult& result, const YamlFallback* fallback) {
  const bool imp = result.side == Side::kImpedance;
  std::string missing;
  for (int i = 0; i < 6; ++i)
    if (!result.axes[i].identifiable) missing += std::string(missing.empty() ? "" : ", ") + kAxisNames[i];
  if (!missing.empty() && fallback == nullptr)
    throw std::runtime_error(std::string("to_yaml: refusing to write ") +
                             (imp ? "vehicle.impedance" : "haptic.admittance") +
                             ": axes not identifiable: " + missing +
                             " (pass a YamlFallback to write defaults for them)");
  auto values = [&](int which) {
    std::vector<double> v(6);
    for (int i = 0; i < 6; ++i) {
      const AxisResult& a = result.axes[i];
      const ParameterEstimate& e = which == 0 ? a.M : which == 1 ? a.D : a.K;
      const Vec6& fb = which == 0 ? fallback->M : which == 1 ? fallback->D : fallback->K;
      v[i] = a.identifiable ? e.value : fb(i);
    }
    return v;
  };
  YAML::Emitter em;
  em.SetDoublePrecision(10);
  em << YAML::Comment(std::string("identified offline (teleop_identify, output error); ") +
                      (missing.empty() ? "all axes identified"
                                       : "FALLBACK values for axes: " + missing));
  em << YAML::BeginMap << YAML::Key << (imp ? "vehicle" : "haptic") << YAML::Value
     << YAML::BeginMap << YAML::Key << (imp ? "impedance" : "admittance") << YAML::Value
     << YAML::BeginMap;
  const char* keys[3] = {"M", "D", "K"};
  for (int w = 0; w < (imp ? 3 : 2); ++w)
    em << YAML::Key << keys[w] << YAML::Value << YAML::Flow << values(w);
  em << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  if (!em.good()) throw std::runtime_error("to_yaml: emitter error: " + em.GetLastError());
  return std::string(em.c_str()) + "\n";
}

void write_yaml(const IdentificationResult& result, const std::string& path,
                const YamlFallback* fallback) {
  const std::string text = to_yaml(result, fallback);
  std::ofstream f(path);
  if (!f) throw std::runtime_error("write_yaml: cannot open '" + path + "' for writing");
  f << text;
  if (!f) throw std::runtime_error("write_yaml: write to '" + path + "' failed");
}

}  // namespace teleop::identify
