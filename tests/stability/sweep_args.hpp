#pragma once
// Command-line values of the sweep programs (stability_sweep, stability_dds_sweep): comma
// lists and numbers, refused with the flag named.

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace teleop::stability::args {

// "a,b,,c" -> {a, b, c}.
inline std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

inline double number(const std::string& flag, const std::string& v) {
  try {
    std::size_t used = 0;
    const double x = std::stod(v, &used);
    if (used == v.size()) return x;
  } catch (const std::exception&) {
  }
  throw std::invalid_argument(flag + ": '" + v + "' is not a number");
}

inline std::vector<double> numbers(const std::string& flag, const std::string& v) {
  std::vector<double> out;
  for (const auto& x : split(v)) out.push_back(number(flag, x));
  return out;
}

}  // namespace teleop::stability::args
