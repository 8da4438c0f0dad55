// Shared pieces of the simulation's compiled kernels: array views, angle wrapping, and draws
// from numpy's own random generators.
//
// The kernels work on whole teams at once. Python keeps every array (the representations'
// matrix, the world's truth, the filters' state); a kernel object is made once with views of
// them (so a call converts no arrays: `run(robots, ...)` takes only what changes per frame) and
// writes in place. Python therefore never replaces those arrays, it only assigns into them. Random numbers come from the same numpy generators the Python code uses, through
// numpy's public bitgen_t interface, so there is one set of random streams and a snapshot of
// the generators' states covers the kernels' draws too.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

namespace xabsl_sim {

namespace nb = nanobind;

using F64 = nb::ndarray<double, nb::c_contig, nb::device::cpu>;
using Matrix = nb::ndarray<double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using CF64 = nb::ndarray<const double, nb::c_contig, nb::device::cpu>;
using CI64 = nb::ndarray<const std::int64_t, nb::c_contig, nb::device::cpu>;
using I64 = nb::ndarray<std::int64_t, nb::c_contig, nb::device::cpu>;
using CU64 = nb::ndarray<const std::uint64_t, nb::c_contig, nb::device::cpu>;
using CBool = nb::ndarray<const bool, nb::c_contig, nb::device::cpu>;
using Bool = nb::ndarray<bool, nb::c_contig, nb::device::cpu>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2.0 * kPi;

// Angles to (-pi, pi], exactly as the Python side's wrap(): pi - ((pi - a) mod 2 pi).
inline double wrap(double a) {
  double m = std::fmod(kPi - a, kTwoPi);
  if (m < 0) m += kTwoPi;
  return kPi - m;
}

inline double clip(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

// numpy/random/bitgen.h: the layout numpy documents for C access to its bit generators.
struct BitGen {
  void* state;
  std::uint64_t (*next_uint64)(void*);
  std::uint32_t (*next_uint32)(void*);
  double (*next_double)(void*);
  std::uint64_t (*next_raw)(void*);
};

// One robot's generator for one stream (the address of its bitgen_t, from Python).
class Stream {
 public:
  explicit Stream(std::uint64_t address) : g_(reinterpret_cast<BitGen*>(address)) {}
  double uniform() { return g_->next_double(g_->state); }          // [0, 1), as Generator.random()
  // Two independent standard normals (Box-Muller: two uniforms).
  void normal_pair(double& a, double& b) {
    double u1 = 1.0 - uniform(), u2 = uniform();
    double r = std::sqrt(-2.0 * std::log(u1));
    a = r * std::cos(kTwoPi * u2);
    b = r * std::sin(kTwoPi * u2);
  }
  // `count` standard normals: a fixed number of draws per call.
  void normals(double* out, std::size_t count) {
    for (std::size_t i = 0; i < count; i += 2) {
      double second;
      normal_pair(out[i], i + 1 < count ? out[i + 1] : second);
    }
  }

 private:
  BitGen* g_;
};

// The representations' matrix (a row per robot) and the columns a kernel uses, in the order of
// the kernel's published column list.
struct Board {
  double* m;
  std::size_t stride;
  const std::int64_t* col;
  Board(Matrix& matrix, const CI64& cols)
      : m(matrix.data()), stride(matrix.shape(1)), col(cols.data()) {}
  double& operator()(std::int64_t robot, int k) const { return m[robot * stride + col[k]]; }
};

// A published name list (columns, parameters) as a Python list.
template <std::size_t N>
nb::list names(const char* const (&list)[N]) {
  nb::list out;
  for (const char* s : list) out.append(s);
  return out;
}

// Throws a ValueError unless every robot index is a row of an array with `rows` rows.
void check_robots(const CI64& robots, std::size_t rows);
void check_columns(const CI64& cols, std::size_t expected, const Matrix& matrix);

// What every ball model publishes (modeling.cpp): the BallModel row of robot r from a
// robot-relative estimate, on a board of BALL_MODEL_COLUMNS with the values of
// BALL_MODEL_PARAMS; mode < 0 for a filter without modes; seen_flag < 0 when a percept means seen,
// else whether the filter took this frame's percept. check_ball validates both lists.
void publish_ball(const Board& b, std::int64_t r, double x, double y, double vx, double vy,
                  double variance, double mode, bool kicked, double now, const double* params,
                  int seen_flag = -1);
void check_ball(const Matrix& matrix, const CI64& cols, const CF64& params);

// Registration of each kernel group with the module (one function per source file).
void bind_perception(nb::module_& m);
void bind_modeling(nb::module_& m);
void bind_rbpf(nb::module_& m);
void bind_motion(nb::module_& m);
void bind_physics(nb::module_& m);

}  // namespace xabsl_sim
