#pragma once
// Eigen vectors from strict config lists, so every loader reads gains the same way.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "config/yaml_map.hpp"

namespace teleop::config {

template <int N>
Eigen::Matrix<double, N, 1> get_vec(const Map& m, const std::string& key, const Eigen::Matrix<double, N, 1>& def) {
  std::vector<double> d(def.data(), def.data() + N);
  const auto v = m.get_vector(key, d);
  return Eigen::Map<const Eigen::Matrix<double, N, 1>>(v.data());
}

// Same, every entry > 0 (gains, masses, limits).
template <int N>
Eigen::Matrix<double, N, 1> get_positive_vec(const Map& m, const std::string& key,
                                             const Eigen::Matrix<double, N, 1>& def) {
  const auto v = get_vec<N>(m, key, def);
  for (int i = 0; i < N; ++i) m.check(key, v[i] > 0, v[i], "must be > 0 (entry " + std::to_string(i) + ")");
  return v;
}

}  // namespace teleop::config
