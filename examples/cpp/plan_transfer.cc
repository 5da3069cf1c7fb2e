// An OMPL program that plans with tetherplan's validity checker: the left arm of the paper's
// dual-arm UR3 carries the screwdriver, which hangs from a tool balancer, from where it hangs
// to the goal with the grasp "front", never bending the cable past θ and never touching it.
//
// It is an ordinary OMPL program: its own RealVectorStateSpace, SimpleSetup, planner and
// goal; tetherplan gives the state validity checker (and certifies the path at the end).
//
//   plan_transfer SCENE.toml
//
// Exit code 0 when the path is found and certified, 1 when not, 2 on an error.
#include <iomanip>
#include <iostream>
#include <memory>
#include <vector>

#include <ompl/base/goals/GoalStates.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "tetherplan/ompl.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

int main(int argc, char **argv) {
  if (argc != 2) {
    std::cerr << "usage: plan_transfer SCENE.toml\n";
    return 2;
  }
  ompl::RNG::setSeed(1);
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  try {
    const tetherplan::Scene scene = tetherplan::Scene::load(argv[1]);
    const std::string arm = "left_arm";
    const std::vector<double> home = scene.home();
    const tetherplan::Pose grasp = scene.grasp("front");

    // The arm's joint space, bounded by its joint limits.
    og::SimpleSetup setup(scene.make_space(arm));
    auto checker = std::make_shared<tetherplan::ValidityChecker>(setup.getSpaceInformation(), scene, arm, home,
                                                                 tetherplan::Motion::held(grasp));
    setup.setStateValidityChecker(checker);
    setup.getSpaceInformation()->setStateValidityCheckingResolution(0.002);

    // Start: holding the tool where it hangs; goal: every IK branch holding it at the goal.
    auto valid_branches = [&](const tetherplan::Pose &tool) {
      std::vector<std::vector<double>> valid;
      for (const auto &q : scene.ik(arm, home, tetherplan::compose(tool, grasp))) {
        if (checker->explain(q).empty()) valid.push_back(q);
      }
      return valid;
    };
    const auto starts = valid_branches(scene.tool_start());
    const auto goals = valid_branches(scene.goal());
    if (starts.empty() || goals.empty()) {
      std::cerr << "no valid IK branch at the " << (starts.empty() ? "start" : "goal") << "\n";
      return 1;
    }
    ob::ScopedState<> start(setup.getStateSpace());
    for (std::size_t i = 0; i < starts[0].size(); ++i) start[i] = starts[0][i];
    setup.setStartState(start);
    auto goal_states = std::make_shared<ob::GoalStates>(setup.getSpaceInformation());
    for (const auto &q : goals) {
      ob::ScopedState<> g(setup.getStateSpace());
      for (std::size_t i = 0; i < q.size(); ++i) g[i] = q[i];
      goal_states->addState(g);
    }
    setup.setGoal(goal_states);
    setup.setPlanner(std::make_shared<og::RRTConnect>(setup.getSpaceInformation()));

    const ob::PlannerStatus status = setup.solve(5.0);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      std::cerr << "no exact solution: " << status.asString() << "\n";
      return 1;
    }
    setup.simplifySolution();
    og::PathGeometric &path = setup.getSolutionPath();

    // Every state of the path passes the plugged-in checker, and tetherplan's independent
    // certifier proves every motion between them.
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      if (!checker->isValid(path.getState(i))) {
        std::cerr << "state " << i << " of the path is invalid\n";
        return 1;
      }
    }
    const tetherplan::Certificate certificate = checker->certify(path);
    std::cout << std::fixed << std::setprecision(1) << "transfer: " << path.getStateCount() << " states, " << starts.size() << " start and "
              << goals.size() << " goal branches, max θ " << certificate.max_theta_deg << "° (threshold "
              << scene.threshold_deg() << "°), " << certificate.states_checked << " states certified\n";
    if (!certificate.certified) {
      std::cout << "certified: no (" << certificate.failure << ")\n";
      return 1;
    }
    std::cout << "certified: yes\n";
    return 0;
  } catch (const tetherplan::Error &e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}
