// Pinocchio's C++ algorithms timed on a model rebuilt from plain numbers (no library of the wheel linked: its
// precompiled parts and a -march=native build disagree on Eigen's alignment). Built header-only at -O3
// -march=native by bench/pinocchio_peers.py, which writes the model file from the URDF with Python Pinocchio.
//
// Model file: a line "n", then per joint "axis parent r00 … r22 px py pz mass cx cy cz Ixx Ixy Ixz Iyy Iyz Izz",
// axis one of RX RY RZ PX PY PZ; then "tool parent r00 … r22 px py pz".
// Output: one JSON object of medians in ns per call over 64 random states (seeded). "crba" is pin::crba alone
// (the upper triangle of M); "mass_matrix" adds the copy to the lower triangle, for M whole.
#include <pinocchio/multibody.hpp>
#include <pinocchio/spatial.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/aba.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

namespace pin = pinocchio;

static pin::SE3 placement(std::istream& in) {
  Eigen::Matrix3d r;
  Eigen::Vector3d p;
  for (int k = 0; k < 9; ++k) in >> r(k / 3, k % 3);
  for (int k = 0; k < 3; ++k) in >> p(k);
  return pin::SE3(r, p);
}

static pin::JointIndex add(pin::Model& m, const std::string& axis, int parent, const pin::SE3& at, int i) {
  const std::string name = "joint" + std::to_string(i);
  if (axis == "RX") return m.addJoint(parent, pin::JointModelRX(), at, name);
  if (axis == "RY") return m.addJoint(parent, pin::JointModelRY(), at, name);
  if (axis == "RZ") return m.addJoint(parent, pin::JointModelRZ(), at, name);
  if (axis == "PX") return m.addJoint(parent, pin::JointModelPX(), at, name);
  if (axis == "PY") return m.addJoint(parent, pin::JointModelPY(), at, name);
  return m.addJoint(parent, pin::JointModelPZ(), at, name);
}

// The median over 11 rounds of the mean time of `calls` calls, the state cycling through 64.
template <class F> static double median_ns(F&& f, int calls) {
  std::vector<double> rounds;
  for (int r = 0; r < 11; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) f(i % 64);
    const auto t1 = std::chrono::steady_clock::now();
    rounds.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / calls);
  }
  std::nth_element(rounds.begin(), rounds.begin() + 5, rounds.end());
  return rounds[5];
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: timing MODEL_FILE\n");
    return 2;
  }
  std::ifstream in(argv[1]);
  int n = 0;
  in >> n;
  pin::Model model;
  for (int i = 1; i <= n; ++i) {
    std::string axis;
    int parent;
    in >> axis >> parent;
    const pin::SE3 at = placement(in);
    double mass, c[3], I[6];
    in >> mass >> c[0] >> c[1] >> c[2];
    for (double& x : I) in >> x;
    Eigen::Matrix3d inertia;
    inertia << I[0], I[1], I[2], I[1], I[3], I[4], I[2], I[4], I[5];
    const auto id = add(model, axis, parent, at, i);
    model.appendBodyToJoint(id, pin::Inertia(mass, Eigen::Vector3d(c[0], c[1], c[2]), inertia), pin::SE3::Identity());
  }
  std::string word;
  int parent;
  in >> word >> parent;
  const pin::SE3 tool = placement(in);
  const auto frame = model.addFrame(pin::Frame("tool", parent, tool, pin::OP_FRAME));
  pin::Data data(model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto vec = [&](double scale) {
    Eigen::VectorXd v(model.nv);
    for (int k = 0; k < model.nv; ++k) v(k) = scale * u(rng);
    return v;
  };
  std::vector<Eigen::VectorXd> q, v, a, tau;
  for (int k = 0; k < 64; ++k) {
    q.push_back(vec(3.0));
    v.push_back(vec(1.0));
    a.push_back(vec(1.0));
    tau.push_back(vec(1.0));
  }
  pin::Data::Matrix6x jac = pin::Data::Matrix6x::Zero(6, model.nv);
  // fewer calls for long chains: about the same time per round
  const int calls = std::max(2000, 200000 / std::max(1, n));
  const double fk = median_ns([&](int k) { pin::forwardKinematics(model, data, q[k]); }, calls);
  const double fkj = median_ns(
      [&](int k) { pin::computeFrameJacobian(model, data, q[k], frame, pin::LOCAL_WORLD_ALIGNED, jac); }, calls);
  const double rnea = median_ns([&](int k) { pin::rnea(model, data, q[k], v[k], a[k]); }, calls);
  const double crba = median_ns([&](int k) { pin::crba(model, data, q[k]); }, calls);
  // crba fills the upper triangle only; M whole, as robo's mass matrix is, by the copy crba.hpp documents
  const double mass = median_ns(
      [&](int k) {
        pin::crba(model, data, q[k]);
        data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose().triangularView<Eigen::StrictlyLower>();
      },
      calls);
  const double aba = median_ns([&](int k) { pin::aba(model, data, q[k], v[k], tau[k]); }, calls);
  std::printf("{\"n\": %d, \"fk\": %.1f, \"fk_jacobian\": %.1f, \"rnea\": %.1f, \"crba\": %.1f, \"mass_matrix\": %.1f, "
              "\"aba\": %.1f}\n",
              n, fk, fkj, rnea, crba, mass, aba);
  return 0;
}
