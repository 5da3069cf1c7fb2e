// The C++ side of tetherplan's OMPL plugin (include/tetherplan/ompl.hpp): each call goes
// through the cxx bridge of src/lib.rs to the Rust scene and checker; Rust errors
// (rust::Error) are rethrown as tetherplan::Error with the same message.
#include "tetherplan/ompl.hpp"

#include <utility>

#include "rust/cxx.h"
#include "tetherplan-ompl/src/lib.rs.h"

namespace tetherplan {

namespace ffi = plugin_ffi;

struct Scene::Handle {
  rust::Box<ffi::SceneHandle> scene;
};

struct ValidityChecker::Handle {
  rust::Box<ffi::ArmValidity> checker;
};

namespace {

// Runs `f`, turning a Rust error into a tetherplan::Error.
template <typename F>
auto rethrow(F &&f) -> decltype(f()) {
  try {
    return f();
  } catch (const rust::Error &e) {
    throw Error(e.what());
  }
}

ffi::Pose to_ffi(const Pose &p) {
  ffi::Pose out;
  for (std::size_t i = 0; i < 3; ++i) out.position[i] = p.position[i];
  for (std::size_t i = 0; i < 4; ++i) out.quaternion_xyzw[i] = p.quaternion_xyzw[i];
  return out;
}

Pose from_ffi(const ffi::Pose &p) {
  Pose out;
  for (std::size_t i = 0; i < 3; ++i) out.position[i] = p.position[i];
  for (std::size_t i = 0; i < 4; ++i) out.quaternion_xyzw[i] = p.quaternion_xyzw[i];
  return out;
}

std::vector<std::string> strings(const rust::Vec<rust::String> &values) {
  std::vector<std::string> out;
  out.reserve(values.size());
  for (const auto &v : values) out.emplace_back(std::string(v));
  return out;
}

std::vector<double> doubles(const rust::Vec<double> &values) { return {values.begin(), values.end()}; }

rust::Slice<const double> slice(const std::vector<double> &values) { return {values.data(), values.size()}; }

}  // namespace

Pose compose(const Pose &a, const Pose &b) {
  return rethrow([&] { return from_ffi(ffi::compose(to_ffi(a), to_ffi(b))); });
}

Motion Motion::resting(const Pose &tool_pose, CableRule cable) {
  Motion m;
  m.carry = Carry::Resting;
  m.pose = tool_pose;
  m.cable = cable;
  m.check_theta = false;
  return m;
}

Motion Motion::held(const Pose &grasp, CableRule cable, bool check_theta) {
  Motion m;
  m.carry = Carry::Held;
  m.pose = grasp;
  m.cable = cable;
  m.check_theta = check_theta;
  return m;
}

Scene::Scene(std::shared_ptr<const Handle> handle) : handle_(std::move(handle)) {}

Scene Scene::load(const std::string &path) {
  return rethrow([&] { return Scene(std::make_shared<const Handle>(Handle{ffi::load_scene(path)})); });
}

std::vector<std::string> Scene::arms() const { return strings(handle_->scene->arms()); }
std::vector<std::string> Scene::joint_names() const { return strings(handle_->scene->joint_names()); }
std::vector<double> Scene::home() const { return doubles(handle_->scene->home()); }
Pose Scene::tool_start() const { return from_ffi(handle_->scene->tool_start()); }
Pose Scene::goal() const { return from_ffi(handle_->scene->goal()); }
std::vector<std::string> Scene::grasp_names() const { return strings(handle_->scene->grasp_names()); }
double Scene::threshold_deg() const { return handle_->scene->threshold_deg(); }

Pose Scene::grasp(const std::string &name) const {
  return rethrow([&] { return from_ffi(handle_->scene->grasp(name)); });
}

std::size_t Scene::arm_dof(const std::string &arm) const {
  return rethrow([&] { return handle_->scene->arm_dof(arm); });
}

std::vector<double> Scene::arm_lower(const std::string &arm) const {
  return rethrow([&] { return doubles(handle_->scene->arm_lower(arm)); });
}

std::vector<double> Scene::arm_upper(const std::string &arm) const {
  return rethrow([&] { return doubles(handle_->scene->arm_upper(arm)); });
}

std::vector<double> Scene::arm_values(const std::string &arm, const std::vector<double> &robot_q) const {
  return rethrow([&] { return doubles(handle_->scene->arm_values(arm, slice(robot_q))); });
}

std::vector<std::vector<double>> Scene::ik(const std::string &arm, const std::vector<double> &robot_q,
                                           const Pose &tcp) const {
  return rethrow([&] {
    const std::size_t dof = handle_->scene->arm_dof(arm);
    const rust::Vec<double> flat = handle_->scene->ik(arm, slice(robot_q), to_ffi(tcp));
    std::vector<std::vector<double>> branches;
    for (std::size_t i = 0; i + dof <= flat.size(); i += dof) {
      branches.emplace_back(flat.begin() + i, flat.begin() + i + dof);
    }
    return branches;
  });
}

ompl::base::StateSpacePtr Scene::make_space(const std::string &arm) const {
  const std::vector<double> lower = arm_lower(arm);
  const std::vector<double> upper = arm_upper(arm);
  auto space = std::make_shared<ompl::base::RealVectorStateSpace>(lower.size());
  ompl::base::RealVectorBounds bounds(lower.size());
  bounds.low = lower;
  bounds.high = upper;
  space->setBounds(bounds);
  return space;
}

ValidityChecker::ValidityChecker(const ompl::base::SpaceInformationPtr &si, const Scene &scene,
                                 const std::string &arm, const std::vector<double> &robot_q,
                                 const Motion &motion)
    : ompl::base::StateValidityChecker(si) {
  ffi::Motion m;
  m.carry = motion.carry == Motion::Carry::Held ? ffi::Carry::Held : ffi::Carry::Resting;
  m.pose = to_ffi(motion.pose);
  switch (motion.cable) {
    case CableRule::Ignore: m.cable = ffi::Cable::Ignore; break;
    case CableRule::Whole: m.cable = ffi::Cable::Whole; break;
    case CableRule::AfterGrasp: m.cable = ffi::Cable::AfterGrasp; break;
  }
  m.check_theta = motion.check_theta;
  handle_ = rethrow([&] {
    return std::make_unique<Handle>(Handle{ffi::make_validity(*scene.handle_->scene, arm, slice(robot_q), m)});
  });
  dof_ = handle_->checker->dof();
  const auto &space = si->getStateSpace();
  if (space->getType() != ompl::base::STATE_SPACE_REAL_VECTOR || space->getDimension() != dof_) {
    throw Error("the space of a tetherplan::ValidityChecker for `" + arm + "` must be a RealVectorStateSpace of " +
                std::to_string(dof_) + " dimensions (one per joint), not `" + space->getName() + "` of " +
                std::to_string(space->getDimension()));
  }
}

ValidityChecker::~ValidityChecker() = default;

bool ValidityChecker::isValid(const ompl::base::State *state) const {
  const double *values = state->as<ompl::base::RealVectorStateSpace::StateType>()->values;
  return handle_->checker->is_valid(rust::Slice<const double>(values, dof_));
}

std::string ValidityChecker::explain(const std::vector<double> &arm_q) const {
  return std::string(handle_->checker->explain(slice(arm_q)));
}

Certificate ValidityChecker::certify(const ompl::geometric::PathGeometric &path) const {
  std::vector<double> flat;
  flat.reserve(path.getStateCount() * dof_);
  for (std::size_t i = 0; i < path.getStateCount(); ++i) {
    const double *values = path.getState(i)->as<ompl::base::RealVectorStateSpace::StateType>()->values;
    flat.insert(flat.end(), values, values + dof_);
  }
  return rethrow([&] {
    const ffi::Verdict verdict = handle_->checker->certify(slice(flat));
    return Certificate{verdict.certified, std::string(verdict.failure), verdict.max_theta_deg, verdict.states_checked};
  });
}

}  // namespace tetherplan
