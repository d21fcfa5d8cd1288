// Pinocchio's RNEA, CRBA and ABA timed on the states mmgen's side draws (states.csv), for any
// robot of robots/: its Pinocchio model is built from the kinematic tree mmgen writes from the
// parsed description (tests/examples/kinematic_tree.rs; its header says the format): one
// Pinocchio joint per joint of the description, in order, each a revolute or prismatic joint
// about a coordinate axis where the tree gives one (the platform's x, y, yaw become PX, PY, RZ,
// never Pinocchio's planar joint), its body (mass, centre of mass, inertia about it) on it.
// Prints ns per call and, for the cross-check, the first state's torques (RNEA), mass matrix
// (CRBA) and forward dynamics (ABA at τ = 0.5).
//
// The tree is in relative coordinates, the states in the description's: for a description with
// absolute arm angles (P ≠ I of thesis 2.25/2.32) every call maps, and the mapping is timed as
// part of it: q_r = P q (and q̇, q̈ alike), τ = Pᵀ τ_r (RNEA); H = Pᵀ H_r P (CRBA); τ_r = P⁻ᵀ τ,
// q̈ = P⁻¹ q̈_r (ABA). CRBA fills only the upper triangle: the lower is copied in (timed), as
// mmgen returns the whole matrix.
//
// Pinocchio is header-only here: every algorithm is compiled with this file's flags (a Model
// built by the packaged library, for the baseline target, has another layout than a native
// build expects, and crashes it). Built and run by bench/pinocchio/run.sh; not part of .ci/run.
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pin = pinocchio;

// A sparse integer matrix, as (row, column, value) entries: P, Pᵀ, P⁻¹ or P⁻ᵀ.
struct Sparse {
  struct Entry {
    int row, col;
    double value;
  };
  std::vector<Entry> entries;
  // y = A x.
  void apply(const Eigen::VectorXd &x, Eigen::VectorXd &y) const {
    y.setZero();
    for (const auto &e : entries) y[e.row] += e.value * x[e.col];
  }
};

struct Tree {
  pin::Model model;
  bool relative = true;  // P = I: no mapping
  Sparse p, pt, p_inv, p_inv_t;
};

static void expect(std::istream &in, const char *word) {
  std::string w;
  if (!(in >> w) || w != word) throw std::runtime_error(std::string("tree: expected ") + word + ", read " + w);
}

static Tree read_tree(const std::string &path) {
  std::ifstream file(path);
  if (!file) throw std::runtime_error("cannot read " + path);
  Tree t;
  std::vector<std::vector<int>> p, p_inv;
  std::string line;
  int n = 0;
  while (std::getline(file, line)) {
    std::istringstream in(line);
    std::string kind;
    if (!(in >> kind) || kind[0] == '#') continue;
    if (kind == "gravity") {
      Eigen::Vector3d g;
      in >> g[0] >> g[1] >> g[2];
      t.model.gravity.linear(g);
    } else if (kind == "joint") {
      std::string name, type;
      int parent;
      Eigen::Vector3d axis, translation, com;
      Eigen::Matrix3d rotation, inertia;
      double mass, ixx, ixy, ixz, iyy, iyz, izz;
      in >> name >> type >> parent;
      expect(in, "axis");
      in >> axis[0] >> axis[1] >> axis[2];
      expect(in, "rotation");
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) in >> rotation(r, c);
      expect(in, "translation");
      in >> translation[0] >> translation[1] >> translation[2];
      expect(in, "mass");
      in >> mass;
      expect(in, "com");
      in >> com[0] >> com[1] >> com[2];
      expect(in, "inertia");
      in >> ixx >> ixy >> ixz >> iyy >> iyz >> izz;
      if (!in) throw std::runtime_error("tree: a short joint record: " + name);
      inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      const pin::SE3 placement(rotation, translation);
      const pin::JointIndex up = parent < 0 ? 0 : pin::JointIndex(parent + 1);
      const bool revolute = type == "revolute";
      if (!revolute && type != "prismatic") throw std::runtime_error("tree: joint type " + type);
      pin::JointIndex j;
      if (axis == Eigen::Vector3d::UnitX())
        j = revolute ? t.model.addJoint(up, pin::JointModelRX(), placement, name)
                     : t.model.addJoint(up, pin::JointModelPX(), placement, name);
      else if (axis == Eigen::Vector3d::UnitY())
        j = revolute ? t.model.addJoint(up, pin::JointModelRY(), placement, name)
                     : t.model.addJoint(up, pin::JointModelPY(), placement, name);
      else if (axis == Eigen::Vector3d::UnitZ())
        j = revolute ? t.model.addJoint(up, pin::JointModelRZ(), placement, name)
                     : t.model.addJoint(up, pin::JointModelPZ(), placement, name);
      else
        j = revolute ? t.model.addJoint(up, pin::JointModelRevoluteUnaligned(axis), placement, name)
                     : t.model.addJoint(up, pin::JointModelPrismaticUnaligned(axis), placement, name);
      t.model.appendBodyToJoint(j, pin::Inertia(mass, com, inertia), pin::SE3::Identity());
      ++n;
    } else if (kind == "p" || kind == "p_inverse") {
      auto &m = kind == "p" ? p : p_inv;
      for (int r = 0; r < n; ++r) {
        std::getline(file, line);
        std::istringstream row(line);
        m.emplace_back(n);
        for (int c = 0; c < n; ++c) row >> m[r][c];
        if (!row) throw std::runtime_error("tree: a short row of " + kind);
      }
    } else {
      throw std::runtime_error("tree: unknown record " + kind);
    }
  }
  if ((int)p.size() != n || (int)p_inv.size() != n) throw std::runtime_error("tree: no p or p_inverse");
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      if (p[r][c] != (r == c)) t.relative = false;
      if (p[r][c]) {
        t.p.entries.push_back({r, c, double(p[r][c])});
        t.pt.entries.push_back({c, r, double(p[r][c])});
      }
      if (p_inv[r][c]) {
        t.p_inv.entries.push_back({r, c, double(p_inv[r][c])});
        t.p_inv_t.entries.push_back({c, r, double(p_inv[r][c])});
      }
    }
  return t;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    std::cerr << "usage: harness ROBOT.tree STATES.csv\n";
    return 2;
  }
  Tree tree = read_tree(argv[1]);
  const pin::Model &model = tree.model;
  pin::Data data(model);
  const int nv = model.nv;
  std::vector<Eigen::VectorXd> q, v, a, tau;
  std::ifstream in(argv[2]);
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> x;
    for (std::string cell; std::getline(ss, cell, ',');) x.push_back(std::stod(cell));
    if ((int)x.size() != 3 * nv) {
      std::cerr << "a state of " << x.size() << " numbers, expected " << 3 * nv << "\n";
      return 2;
    }
    q.push_back(Eigen::Map<Eigen::VectorXd>(x.data(), nv));
    v.push_back(Eigen::Map<Eigen::VectorXd>(x.data() + nv, nv));
    a.push_back(Eigen::Map<Eigen::VectorXd>(x.data() + 2 * nv, nv));
    tau.push_back(Eigen::VectorXd::Constant(nv, 0.5));
  }
  // The three algorithms on the description's coordinates, mapping where P ≠ I.
  Eigen::VectorXd qr(nv), vr(nv), ar(nv), tr(nv), out(nv);
  Eigen::MatrixXd h(nv, nv);
  auto rnea = [&](size_t i) -> const Eigen::VectorXd & {
    if (tree.relative) return pin::rnea(model, data, q[i], v[i], a[i]);
    tree.p.apply(q[i], qr);
    tree.p.apply(v[i], vr);
    tree.p.apply(a[i], ar);
    tree.pt.apply(pin::rnea(model, data, qr, vr, ar), out);
    return out;
  };
  auto crba = [&](size_t i) -> const Eigen::MatrixXd & {
    if (tree.relative) {
      pin::crba(model, data, q[i]);
      data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose();
      return data.M;
    }
    tree.p.apply(q[i], qr);
    pin::crba(model, data, qr);
    data.M.triangularView<Eigen::StrictlyLower>() = data.M.transpose();
    // H = Pᵀ H_r P, entry by entry over P's nonzeros.
    h.setZero();
    for (const auto &e : tree.p.entries)
      for (const auto &f : tree.p.entries) h(e.col, f.col) += e.value * f.value * data.M(e.row, f.row);
    return h;
  };
  auto aba = [&](size_t i) -> const Eigen::VectorXd & {
    if (tree.relative) return pin::aba(model, data, q[i], v[i], tau[i]);
    tree.p.apply(q[i], qr);
    tree.p.apply(v[i], vr);
    tree.p_inv_t.apply(tau[i], tr);
    tree.p_inv.apply(pin::aba(model, data, qr, vr, tr), out);
    return out;
  };
  const size_t n = q.size();
  double sink = 0.0;
  auto time = [&](const char *name, auto &&call) {
    // Warm up, then the median of 15 rounds over every state.
    for (size_t i = 0; i < n; ++i) call(i);
    std::vector<double> rounds;
    for (int r = 0; r < 15; ++r) {
      auto t0 = std::chrono::steady_clock::now();
      for (size_t i = 0; i < n; ++i) call(i);
      auto t1 = std::chrono::steady_clock::now();
      rounds.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / n);
    }
    std::sort(rounds.begin(), rounds.end());
    std::printf("pinocchio %-6s %9.1f ns\n", name, rounds[rounds.size() / 2]);
  };
  time("rnea", [&](size_t i) { sink += rnea(i)[nv - 1]; });
  time("crba", [&](size_t i) { sink += crba(i)(nv - 1, 0); });
  time("aba", [&](size_t i) { sink += aba(i)[nv - 1]; });
  std::printf("pinocchio coordinates %s\n",
              tree.relative ? "relative (P = I, no mapping)"
                            : "absolute arm angles: P mapped in every call, timed with it");
  auto print = [](const char *name, const double *x, int count) {
    std::printf("pinocchio %s", name);
    for (int i = 0; i < count; ++i) std::printf(" %.17e", x[i]);
    std::printf("\n");
  };
  const Eigen::VectorXd t0 = rnea(0);
  print("tau0", t0.data(), nv);
  // Row-major, as mmgen prints it (the matrix is symmetric anyway).
  const Eigen::MatrixXd h0 = crba(0).transpose();
  print("h0", h0.data(), nv * nv);
  const Eigen::VectorXd qdd0 = aba(0);
  print("qdd0", qdd0.data(), nv);
  std::printf("(sink %g)\n", sink);
  return 0;
}
