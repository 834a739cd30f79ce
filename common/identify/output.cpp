// The human-readable summary and the YAML overlay of an IdentificationResult.
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "control/impedance_fields.hpp"
#include "identify/identify.hpp"
#include "sim/haptic_arm_fields.hpp"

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

namespace {

// The identified value of each parameter class (0: M, 1: D, 2: K), fallback for the axes
// that were not identifiable.
Vec6 values_of(const IdentificationResult& result, int which, const YamlFallback* fallback) {
  Vec6 v;
  for (int i = 0; i < 6; ++i) {
    const AxisResult& a = result.axes[i];
    const ParameterEstimate& e = which == 0 ? a.M : which == 1 ? a.D : a.K;
    v(i) = a.identifiable ? e.value : (which == 0 ? fallback->M : which == 1 ? fallback->D : fallback->K)(i);
  }
  return v;
}

// The (key, values) pairs under the section the loader reads them from, from its field list.
std::vector<std::pair<std::string, std::vector<double>>> keyed_values(const IdentificationResult& result,
                                                                      const YamlFallback* fallback) {
  std::vector<std::pair<std::string, std::vector<double>>> out;
  config::Collector collect(out);
  if (result.side == Side::kImpedance) {
    control::ImpedanceParams p;
    p.M_v = values_of(result, 0, fallback);
    p.D_v = values_of(result, 1, fallback);
    p.K_v = values_of(result, 2, fallback);
    control::impedance_fields(collect, p);
  } else {
    sim::AdmittanceParams p;
    p.M_adm = values_of(result, 0, fallback);
    p.D_adm = values_of(result, 1, fallback);
    sim::fields(collect, p);
  }
  return out;
}

}  // namespace

std::string to_yaml(const IdentificationResult& result, const YamlFallback* fallback) {
  const bool imp = result.side == Side::kImpedance;
  const char* const* section = imp ? control::kImpedanceSection : sim::kAdmittanceSection;
  std::string missing;
  for (int i = 0; i < 6; ++i)
    if (!result.axes[i].identifiable) missing += std::string(missing.empty() ? "" : ", ") + kAxisNames[i];
  if (!missing.empty() && fallback == nullptr)
    throw std::runtime_error(std::string("to_yaml: refusing to write ") + section[0] + "." + section[1] +
                             ": axes not identifiable: " + missing +
                             " (pass a YamlFallback to write defaults for them)");
  YAML::Emitter em;
  em.SetDoublePrecision(10);
  em << YAML::Comment(std::string("identified offline (teleop_identify, output error); ") +
                      (missing.empty() ? "all axes identified"
                                       : "FALLBACK values for axes: " + missing));
  em << YAML::BeginMap << YAML::Key << section[0] << YAML::Value << YAML::BeginMap << YAML::Key << section[1]
     << YAML::Value << YAML::BeginMap;
  for (const auto& [key, values] : keyed_values(result, fallback))
    em << YAML::Key << key << YAML::Value << YAML::Flow << values;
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
