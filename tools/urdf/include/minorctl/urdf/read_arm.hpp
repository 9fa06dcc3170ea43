#pragma once
// --urdf FILE --base LINK --tip LINK at run time: the 7-joint chain of a URDF read into an
// ArmChoice when a program starts, so minorctl-sim, minorctl-plant and minorctl-ctrl run a user's
// arm as the compiled SerialArm<7, M> types with no code written. What is read: the chain with
// its joint limits (urdf_chain.hpp), the minors zero by its structure for M = 3 and M = 6
// (find_structural_zeros), and the file's text for the MuJoCo engine. A build without urdfdom
// (cross builds) links read_arm_absent.cpp instead, which says so.
#include <string>

#include "minorctl/tools/arm_choice.hpp"

namespace minorctl::tools {

// Nothing to do (true) unless choice.from_urdf(). False with a one-line message naming the link or
// joint: no such file or link, a path base -> tip without exactly 7 moving joints, a joint that is
// neither revolute nor continuous, a bad mass or inertia (urdf_chain.hpp), a lower limit above the
// upper one.
bool read_urdf_arm(ArmChoice& choice, std::string& error);

}  // namespace minorctl::tools
