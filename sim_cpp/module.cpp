// xabsl.sim._kernels: the simulation's per-frame kernels, whole teams per call.
#include "kernels.h"

namespace xabsl_sim {

void check_robots(const CI64& robots, std::size_t rows) {
  for (std::size_t i = 0; i < robots.size(); ++i)
    if (robots.data()[i] < 0 || static_cast<std::size_t>(robots.data()[i]) >= rows)
      throw nb::value_error("robot index out of range");
}

void check_columns(const CI64& cols, std::size_t expected, const Matrix& matrix) {
  if (cols.size() != expected) throw nb::value_error("wrong number of representation columns");
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols.data()[i] < 0 || static_cast<std::size_t>(cols.data()[i]) >= matrix.shape(1))
      throw nb::value_error("representation column out of range");
}

}  // namespace xabsl_sim

NB_MODULE(_kernels, m) {
  m.doc() = "The simulation's compiled per-frame kernels (perception, modeling, motion, physics).";
  xabsl_sim::bind_perception(m);
  xabsl_sim::bind_modeling(m);
  xabsl_sim::bind_rbpf(m);
  xabsl_sim::bind_motion(m);
  xabsl_sim::bind_physics(m);
}
