// Problems the evolution tests search.
#pragma once

#include <pagmo/problem.hpp>
#include <pagmo/threading.hpp>
#include <pagmo/types.hpp>

namespace ris::evolution {

// Sphere in `dim` dimensions on [-5, 5], minimum 0 at the origin.
struct Sphere {
  unsigned dim = 5;
  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    double s = 0.0;
    for (double v : x) s += v * v;
    return {s};
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(dim, -5.0), pagmo::vector_double(dim, 5.0)};
  }
  pagmo::thread_safety get_thread_safety() const { return pagmo::thread_safety::constant; }
};

}  // namespace ris::evolution
