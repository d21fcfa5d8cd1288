// Pinocchio's RNEA, CRBA and ABA timed on the states mmgen's side draws (states.csv), for the
// UR5 on its omnidirectional platform as robots/ur5_ridgeback.toml describes it: three
// platform joints PX, PY, RZ (not Pinocchio's planar joint), the platform's box body on RZ,
// the UR5 of robots/urdf/ur5_robot.urdf mounted 0.32 m up. Prints ns per call and the
// torques of the first state, for the cross-check.
//
// Built and run by bench/pinocchio/run.sh; not part of .ci/run.
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <stdexcept>
#include <vector>

namespace pin = pinocchio;

static pin::SE3 se3(const urdf::Pose &p) {
  const auto &r = p.rotation;
  const auto &t = p.position;
  return pin::SE3(Eigen::Quaterniond(r.w, r.x, r.y, r.z).toRotationMatrix(), Eigen::Vector3d(t.x, t.y, t.z));
}

static pin::Inertia inertia_of(const urdf::LinkConstSharedPtr &link) {
  if (!link->inertial) return pin::Inertia::Zero();
  const auto &i = *link->inertial;
  Eigen::Matrix3d m;
  m << i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz;
  const pin::SE3 c = se3(i.origin);
  // About the centre of mass in the inertial frame, moved into the link frame.
  return c.act(pin::Inertia(i.mass, Eigen::Vector3d::Zero(), m));
}

// The URDF's tree below `link`, its joints added to `model` under `parent` at `placement` (the
// fixed transforms since `parent`'s frame), fixed joints merged into the body they hang from,
// as Pinocchio's own URDF reader does; revolute joints about a coordinate axis as RX/RY/RZ
// and otherwise unaligned, as it does. Built here, from urdfdom's parse, so that every Eigen
// object is compiled with this file's flags (the library's own parser, built for the baseline
// target, hands a native build a Model of another layout).
static void add_tree(pin::Model &model, pin::JointIndex parent, const pin::SE3 &placement,
                     const urdf::ModelInterface &urdf, const urdf::LinkConstSharedPtr &link) {
  for (const auto &joint : link->child_joints) {
    const auto child = urdf.getLink(joint->child_link_name);
    const pin::SE3 origin = placement * se3(joint->parent_to_joint_origin_transform);
    if (joint->type == urdf::Joint::FIXED) {
      model.appendBodyToJoint(parent, inertia_of(child), origin);
      add_tree(model, parent, origin, urdf, child);
      continue;
    }
    if (joint->type != urdf::Joint::REVOLUTE && joint->type != urdf::Joint::CONTINUOUS) {
      throw std::runtime_error("only revolute and fixed joints: " + joint->name);
    }
    const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    pin::JointIndex j;
    if (axis == Eigen::Vector3d::UnitX()) j = model.addJoint(parent, pin::JointModelRX(), origin, joint->name);
    else if (axis == Eigen::Vector3d::UnitY()) j = model.addJoint(parent, pin::JointModelRY(), origin, joint->name);
    else if (axis == Eigen::Vector3d::UnitZ()) j = model.addJoint(parent, pin::JointModelRZ(), origin, joint->name);
    else j = model.addJoint(parent, pin::JointModelRevoluteUnaligned(axis), origin, joint->name);
    model.appendBodyToJoint(j, inertia_of(child), pin::SE3::Identity());
    add_tree(model, j, pin::SE3::Identity(), urdf, child);
  }
}

static pin::Model platform_with_arm(const std::string &path) {
  pin::Model model;
  const pin::SE3 id = pin::SE3::Identity();
  auto px = model.addJoint(0, pin::JointModelPX(), id, "x");
  auto py = model.addJoint(px, pin::JointModelPY(), id, "y");
  auto rz = model.addJoint(py, pin::JointModelRZ(), id, "yaw");
  // 135 kg box 0.96 × 0.79 × 0.32 m, centre 0.16 m up (ur5_ridgeback.toml).
  const double m = 135.0;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  inertia(0, 0) = m * (0.79 * 0.79 + 0.32 * 0.32) / 12.0;
  inertia(1, 1) = m * (0.96 * 0.96 + 0.32 * 0.32) / 12.0;
  inertia(2, 2) = m * (0.96 * 0.96 + 0.79 * 0.79) / 12.0;
  model.appendBodyToJoint(rz, pin::Inertia(m, Eigen::Vector3d(0, 0, 0.16), inertia), id);
  const auto urdf = urdf::parseURDFFile(path);
  if (!urdf) throw std::runtime_error("cannot read " + path);
  // The root link `world` sits on the platform's top plate, 0.32 m up.
  const pin::SE3 mount(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.32));
  model.appendBodyToJoint(rz, inertia_of(urdf->getRoot()), mount);
  add_tree(model, rz, mount, *urdf, urdf->getRoot());
  return model;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    std::cerr << "usage: harness ROBOT.urdf STATES.csv\n";
    return 2;
  }
  pin::Model model = platform_with_arm(argv[1]);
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
  time("rnea", [&](size_t i) { sink += pin::rnea(model, data, q[i], v[i], a[i])[nv - 1]; });
  time("crba", [&](size_t i) { sink += pin::crba(model, data, q[i])(nv - 1, nv - 1); });
  time("aba", [&](size_t i) { sink += pin::aba(model, data, q[i], v[i], tau[i])[nv - 1]; });
  Eigen::VectorXd t0 = pin::rnea(model, data, q[0], v[0], a[0]);
  std::printf("pinocchio tau0");
  for (int i = 0; i < nv; ++i) std::printf(" %.17g", t0[i]);
  std::printf("\n(sink %g)\n", sink);
  return 0;
}
