// tetherplan for OMPL programs: tetherplan's state validity checker (collisions with the
// robot, the obstacles, the tool and the tool balancer's cable, and the cable's bending angle
// θ) as an ompl::base::StateValidityChecker, to plug into your own SimpleSetup.
//
//   tetherplan::Scene scene = tetherplan::Scene::load("assets/scenes/paper.toml");
//   auto space = scene.make_space("left_arm");   // or your own RealVectorStateSpace
//   ompl::geometric::SimpleSetup setup(space);
//   auto grasp = scene.grasp("top");
//   setup.setStateValidityChecker(std::make_shared<tetherplan::ValidityChecker>(
//       setup.getSpaceInformation(), scene, "left_arm", scene.home(),
//       tetherplan::Motion::held(grasp)));
//
// Link with libtetherplan_ompl.a (built by `cargo build -p tetherplan-ompl`), -lompl,
// -lpthread and -ldl. Errors are thrown as tetherplan::Error with the library's messages.
#pragma once

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>

namespace tetherplan {

// Every error of tetherplan; what() is the library's message.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A rigid pose: position (m) and unit quaternion (x, y, z, w).
struct Pose {
  std::array<double, 3> position{0.0, 0.0, 0.0};
  std::array<double, 4> quaternion_xyzw{0.0, 0.0, 0.0, 1.0};
};

// `b` given in frame `a`, expressed in the frame `a` is given in (a * b).
Pose compose(const Pose &a, const Pose &b);

// Which part of the tool balancer's cable is an obstacle.
enum class CableRule {
  Ignore,      // not checked (the unconstrained baseline)
  Whole,       // the whole cable, anchor to tool: before the tool is grasped
  AfterGrasp,  // all but the grasp clearance next to the tool: once it is grasped
};

// What one arm motion checks besides collisions between the robot and the obstacles.
struct Motion {
  enum class Carry { Resting, Held };
  Carry carry = Carry::Resting;
  // Resting: the tool's world pose. Held: the grasp, the TCP pose in the tool frame.
  Pose pose;
  CableRule cable = CableRule::Whole;
  // Whether θ must stay within the scene's threshold (meaningful while the tool is held).
  bool check_theta = false;

  // The arm moves with an open gripper; the tool rests at `tool_pose`, the whole cable is an
  // obstacle (before the grasp).
  static Motion resting(const Pose &tool_pose, CableRule cable = CableRule::Whole);
  // The arm carries the tool with `grasp`; θ is checked and the cable is an obstacle except
  // next to the tool (after the grasp).
  static Motion held(const Pose &grasp, CableRule cable = CableRule::AfterGrasp, bool check_theta = true);
};

// A tetherplan scene file, loaded and built (robot, arms, tool, balancer, obstacles, task).
// Copies share the same scene; it is immutable and may be used from several threads.
class Scene {
 public:
  static Scene load(const std::string &path);

  std::vector<std::string> arms() const;
  // The robot's joint names: the order of a full configuration.
  std::vector<std::string> joint_names() const;
  // Every arm at home (a full configuration, rad).
  std::vector<double> home() const;
  // The scene task's tool pose at the start (hanging) and at the goal (world).
  Pose tool_start() const;
  Pose goal() const;
  std::vector<std::string> grasp_names() const;
  // The grasp `name`: the TCP pose in the tool frame.
  Pose grasp(const std::string &name) const;
  double threshold_deg() const;

  // The arm's joint count and limits (rad).
  std::size_t arm_dof(const std::string &arm) const;
  std::vector<double> arm_lower(const std::string &arm) const;
  std::vector<double> arm_upper(const std::string &arm) const;
  // The arm's values within the full configuration `robot_q`.
  std::vector<double> arm_values(const std::string &arm, const std::vector<double> &robot_q) const;
  // Every IK branch (within the joint limits) putting the arm's TCP at `tcp` (world), the rest
  // of the robot at `robot_q`, nearest first; empty when out of reach.
  std::vector<std::vector<double>> ik(const std::string &arm, const std::vector<double> &robot_q,
                                      const Pose &tcp) const;
  // A RealVectorStateSpace with the arm's joint limits as bounds.
  ompl::base::StateSpacePtr make_space(const std::string &arm) const;

  struct Handle;

 private:
  explicit Scene(std::shared_ptr<const Handle> handle);
  std::shared_ptr<const Handle> handle_;
  friend class ValidityChecker;
};

// The independent certifier's verdict on a path.
struct Certificate {
  bool certified = false;
  std::string failure;  // the first failed check and where; empty when certified
  double max_theta_deg = 0.0;
  std::size_t states_checked = 0;
};

// tetherplan's validity checker for motions of `arm` with the rest of the robot at `robot_q`
// (a full configuration; as everywhere here, one value per joint within its limits, or
// tetherplan::Error names the first joint that is not). The space must be a RealVectorStateSpace with one dimension per arm
// joint; a state is valid when it is within the arm's joint limits and passes the motion's
// checks. Thread-safe: multi-threaded planners may call it from several threads.
class ValidityChecker : public ompl::base::StateValidityChecker {
 public:
  ValidityChecker(const ompl::base::SpaceInformationPtr &si, const Scene &scene, const std::string &arm,
                  const std::vector<double> &robot_q, const Motion &motion);
  ~ValidityChecker() override;

  bool isValid(const ompl::base::State *state) const override;
  // Why the arm configuration is invalid, in words; empty when it is valid.
  std::string explain(const std::vector<double> &arm_q) const;
  // tetherplan's independent certifier on `path` (a path of this checker's space): every state
  // and every motion between consecutive states, proven at the scene's certifier step.
  Certificate certify(const ompl::geometric::PathGeometric &path) const;

  struct Handle;

 private:
  std::unique_ptr<Handle> handle_;
  std::size_t dof_;
};

}  // namespace tetherplan
