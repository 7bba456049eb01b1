// SPDX-License-Identifier: BSD-3-Clause
// Test helpers for the scenes folder: central finite-difference Jacobians of f, f_I and the
// acceleration, and scratch files in a per-process temporary directory.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "ordo/core/ode_system.hpp"

namespace ordo::test {

/// Which function of the system to differentiate.
enum class Part { full, implicit_part };

/// @brief Dense central-difference Jacobian of f (or f_I) at (t, y), step h_j = h max(1, |y_j|).
/// Error per entry: h_j^2 |f'''|/6 (truncation) + eps |f| / h_j (round-off).
inline Eigen::MatrixXd fd_jacobian(const OdeSystem& sys, Real t, const Vector& y, Real h,
                                   Part part = Part::full) {
  const Index n = sys.size();
  Eigen::MatrixXd J(n, n);
  Vector yp = y;
  Vector fp(n);
  Vector fm(n);
  const auto eval = [&](const Vector& x, Vector& f) {
    if (part == Part::full) {
      sys.rhs(t, x, f);
    } else {
      sys.rhs_implicit(t, x, f);
    }
  };
  for (Index j = 0; j < n; ++j) {
    const Real hj = h * std::max(Real(1), std::abs(y[j]));
    yp[j] = y[j] + hj;
    eval(yp, fp);
    yp[j] = y[j] - hj;
    eval(yp, fm);
    yp[j] = y[j];
    J.col(j) = (fp - fm) / (2 * hj);
  }
  return J;
}

/// @brief The analytic Jacobian (or implicit Jacobian) as a dense matrix, through
/// jacobian_pattern() and one refill; also checks that the refill kept the pattern's size.
inline Eigen::MatrixXd analytic_jacobian(const OdeSystem& sys, Real t, const Vector& y,
                                         Part part = Part::full) {
  SparseMatrix J;
  sys.jacobian_pattern(J);
  const Index nnz = J.nonZeros();
  if (part == Part::full) {
    sys.jacobian(t, y, J);
  } else {
    sys.implicit_jacobian(t, y, J);
  }
  if (J.nonZeros() != nnz) throw std::logic_error("jacobian() changed the pattern");
  return Eigen::MatrixXd(J);
}

/// max |A - B| / max(1e-300, max |A|).
inline Real relative_max_difference(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  return (A - B).cwiseAbs().maxCoeff() / std::max(1e-300, A.cwiseAbs().maxCoeff());
}

/// A fresh directory under the system's temporary directory, removed on destruction.
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("ordo-scenes-test-" + std::to_string(rd()) + "-" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  /// Writes text to name in the directory; returns the file's path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace ordo::test
