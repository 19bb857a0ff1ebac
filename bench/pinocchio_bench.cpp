// Pinocchio side of the dexhand race (bench/race.sh builds and runs it).
//
//   pinocchio_bench <model.urdf> <states.txt> <repeats> [row]
//
// Reads the URDF with Pinocchio's own parser and the states written by
// `cargo run --release -p hand-dynamics --example race` (coordinates and
// fingertip frames by name, then 256 rows q v a tau in dexhand's coordinate
// order, mapped here to Pinocchio's idx_q by joint name). For every
// algorithm it prints one line
//   <row> <best ns per call> <checksum>
// where the time is the best of <repeats> loops over all states divided by
// the number of states, and the checksum is the sum of |entries| of the
// result over all states (invariant under the joint order, so dexhand can
// check it computed the same thing; the derivative rows sum the
// derivative matrices, ABA's with M⁻¹ in both triangles). With a fifth argument <row> only that
// row is timed (for instruction counts: run under `perf stat` or callgrind
// with two repeat counts and divide the difference by 256 × their difference).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "pinocchio/parsers/urdf.hpp"

#include "pinocchio/algorithm/aba-derivatives.hpp"
#include "pinocchio/algorithm/aba.hpp"
#include "pinocchio/algorithm/crba.hpp"
#include "pinocchio/algorithm/frames.hpp"
#include "pinocchio/algorithm/jacobian.hpp"
#include "pinocchio/algorithm/kinematics.hpp"
#include "pinocchio/algorithm/rnea-derivatives.hpp"
#include "pinocchio/algorithm/rnea.hpp"

namespace pin = pinocchio;
using Vec = Eigen::VectorXd;

struct States {
  std::vector<pin::FrameIndex> tips;
  std::vector<Vec> q, v, a, tau;
};

static void fail(const std::string &message) {
  std::cerr << "pinocchio_bench: " << message << std::endl;
  std::exit(2);
}

static States read_states(const pin::Model &model, const std::string &path) {
  std::ifstream in(path);
  if (!in) fail("cannot read " + path);
  std::string word;
  int nq = 0, ntips = 0, n = 0;
  in >> word;
  if (word != "dexhand-race-states-v1") fail(path + ": not a race state file");
  in >> word >> nq;
  if (word != "coordinates" || nq != model.nq || nq != model.nv)
    fail(path + ": coordinate count does not match the Pinocchio model");
  std::vector<int> index(nq);
  for (int i = 0; i < nq; ++i) {
    in >> word;
    if (!model.existJointName(word)) fail("no joint " + word);
    const auto &joint = model.joints[model.getJointId(word)];
    if (joint.nq() != 1) fail("joint " + word + " has nq != 1");
    index[i] = joint.idx_q();
  }
  States s;
  in >> word >> ntips;
  if (word != "tips") fail(path + ": expected tips");
  for (int i = 0; i < ntips; ++i) {
    in >> word;
    if (!model.existFrame(word)) fail("no frame " + word);
    s.tips.push_back(model.getFrameId(word));
  }
  in >> word >> n;
  if (word != "states") fail(path + ": expected states");
  auto row = [&]() {
    Vec x(nq);
    for (int i = 0; i < nq; ++i) {
      double value;
      in >> value;
      x[index[i]] = value;
    }
    return x;
  };
  for (int k = 0; k < n; ++k) {
    s.q.push_back(row());
    s.v.push_back(row());
    s.a.push_back(row());
    s.tau.push_back(row());
  }
  if (!in) fail(path + ": truncated");
  return s;
}

static double abs_sum(const Eigen::Ref<const Eigen::MatrixXd> &m) { return m.cwiseAbs().sum(); }

// Best of `repeats` loops over the states, in ns per call; `body(k)` returns
// a value of the result that is accumulated so the work cannot be elided.
template <typename F>
static double best_ns(int repeats, size_t n, F &body) {
  double best = std::numeric_limits<double>::infinity();
  volatile double sink = 0.0;
  for (int r = 0; r < repeats; ++r) {
    double acc = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    for (size_t k = 0; k < n; ++k) acc += body(k);
    const auto t1 = std::chrono::steady_clock::now();
    sink = sink + acc;
    best = std::min(best, std::chrono::duration<double, std::nano>(t1 - t0).count());
  }
  return best / double(n);
}

int main(int argc, char **argv) {
  if (argc != 4 && argc != 5) fail("usage: pinocchio_bench <model.urdf> <states.txt> <repeats> [row]");
  const std::string only = argc == 5 ? argv[4] : "";
  auto timed = [&](const char *row) { return only.empty() || only == row; };
  pin::Model model;
  pin::urdf::buildModel(argv[1], model);
  pin::Data data(model);
  const States s = read_states(model, argv[2]);
  const int repeats = std::atoi(argv[3]);
  const size_t n = s.q.size();
  const pin::FrameIndex tip = s.tips.front();
  Eigen::Matrix<double, 6, Eigen::Dynamic> jac = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, model.nv);

  auto fk = [&](size_t k) {
    pin::forwardKinematics(model, data, s.q[k]);
    pin::updateFramePlacements(model, data);
    return data.oMf[tip].translation()[0];
  };
  auto one_jacobian = [&](size_t k) {
    pin::computeFrameJacobian(model, data, s.q[k], tip, pin::LOCAL_WORLD_ALIGNED, jac);
    return jac(0, 0);
  };
  auto all_jacobians = [&](size_t k) {
    pin::computeJointJacobians(model, data, s.q[k]);
    double x = 0.0;
    for (const auto f : s.tips) {
      pin::getFrameJacobian(model, data, f, pin::LOCAL_WORLD_ALIGNED, jac);
      x += jac(0, 0);
    }
    return x;
  };
  auto rnea = [&](size_t k) { return pin::rnea(model, data, s.q[k], s.v[k], s.a[k])[0]; };
  auto crba = [&](size_t k) {
    pin::crba(model, data, s.q[k]);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
    return data.M(0, 0);
  };
  auto aba = [&](size_t k) { return pin::aba(model, data, s.q[k], s.v[k], s.tau[k])[0]; };
  auto coriolis = [&](size_t k) { return pin::computeCoriolisMatrix(model, data, s.q[k], s.v[k])(0, 0); };
  auto gravity = [&](size_t k) { return pin::computeGeneralizedGravity(model, data, s.q[k])[0]; };
  auto rnea_derivatives = [&](size_t k) {
    pin::computeRNEADerivatives(model, data, s.q[k], s.v[k], s.a[k]);
    return data.dtau_dq(0, 0) + data.dtau_dv(0, 0);
  };
  // M⁻¹ with both triangles, as dexhand returns it.
  auto aba_derivatives = [&](size_t k) {
    pin::computeABADerivatives(model, data, s.q[k], s.v[k], s.tau[k]);
    data.Minv.triangularView<Eigen::StrictlyLower>() = data.Minv.transpose().triangularView<Eigen::StrictlyLower>();
    return data.ddq_dq(0, 0) + data.ddq_dv(0, 0) + data.Minv(0, 0);
  };

  // Checksums (untimed): sum of |entries| over all states.
  double c_fk = 0, c_j1 = 0, c_jall = 0, c_rnea = 0, c_crba = 0, c_aba = 0, c_c = 0, c_g = 0, c_drnea = 0, c_daba = 0;
  for (size_t k = 0; k < n; ++k) {
    fk(k);
    for (const auto f : s.tips) c_fk += abs_sum(data.oMf[f].translation());
    jac.setZero();
    one_jacobian(k);
    c_j1 += abs_sum(jac);
    all_jacobians(k);
    for (const auto f : s.tips) {
      jac.setZero();
      pin::getFrameJacobian(model, data, f, pin::LOCAL_WORLD_ALIGNED, jac);
      c_jall += abs_sum(jac);
    }
    c_rnea += abs_sum(pin::rnea(model, data, s.q[k], s.v[k], s.a[k]));
    crba(k);
    c_crba += abs_sum(data.M);
    c_aba += abs_sum(pin::aba(model, data, s.q[k], s.v[k], s.tau[k]));
    c_c += abs_sum(pin::computeCoriolisMatrix(model, data, s.q[k], s.v[k]));
    c_g += abs_sum(pin::computeGeneralizedGravity(model, data, s.q[k]));
    rnea_derivatives(k);
    c_drnea += abs_sum(data.dtau_dq) + abs_sum(data.dtau_dv);
    aba_derivatives(k);
    c_daba += abs_sum(data.ddq_dq) + abs_sum(data.ddq_dv) + abs_sum(data.Minv);
  }
  jac.setZero();

  if (timed("fk")) std::printf("fk %.3f %.17g\n", best_ns(repeats, n, fk), c_fk);
  if (timed("jacobian")) std::printf("jacobian %.3f %.17g\n", best_ns(repeats, n, one_jacobian), c_j1);
  if (timed("jacobians")) std::printf("jacobians %.3f %.17g\n", best_ns(repeats, n, all_jacobians), c_jall);
  if (timed("rnea")) std::printf("rnea %.3f %.17g\n", best_ns(repeats, n, rnea), c_rnea);
  if (timed("crba")) std::printf("crba %.3f %.17g\n", best_ns(repeats, n, crba), c_crba);
  if (timed("aba")) std::printf("aba %.3f %.17g\n", best_ns(repeats, n, aba), c_aba);
  if (timed("coriolis")) std::printf("coriolis %.3f %.17g\n", best_ns(repeats, n, coriolis), c_c);
  if (timed("gravity")) std::printf("gravity %.3f %.17g\n", best_ns(repeats, n, gravity), c_g);
  if (timed("rnea_derivatives"))
    std::printf("rnea_derivatives %.3f %.17g\n", best_ns(repeats, n, rnea_derivatives), c_drnea);
  if (timed("aba_derivatives"))
    std::printf("aba_derivatives %.3f %.17g\n", best_ns(repeats, n, aba_derivatives), c_daba);
  return 0;
}
