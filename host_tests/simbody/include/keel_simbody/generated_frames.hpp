// The generated model's operational frames as Simbody FrameDefs (parent link + fixed offset).
// Include only from parity_sweep.hpp (needs KEEL_ROBOT_NS and the generated headers).
//
// Needs from the generated model (codegen/README.md), per op frame f:
//   kOpFrameNames[f], kOpFrameLink[f] (Link::Id of the URDF link it is attached to),
//   kOpFrameXyz[f][3] (p_LF_L [m]) and kOpFrameRpy[f][3] (URDF rpy of R_LF [rad]) — the spec's
//   own numbers. R_LF = Rz(yaw) Ry(pitch) Rx(roll) (URDF fixed-axis convention) is formed here.
// Only the frame *definition* (input data: link name and offset, as written in the spec) is
// taken from the generated model; every computed quantity of the frame comes from Simbody.
#pragma once

#include <vector>

#include "keel_simbody/simbody_reference.hpp"

namespace keel::simbody {

inline std::vector<FrameDef> generatedOpFrames(const UrdfSimbodyModel& model) {
  namespace robot = KEEL_ROBOT_NS;
  std::vector<FrameDef> frames;
  for (int f = 0; f < robot::OpFrame::kCount; ++f) {
    FrameDef d;
    d.name = robot::kOpFrameNames[f];
    d.link = robot::kLinkNames[robot::kOpFrameLink[f]];
    for (int k = 0; k < 3; ++k) d.p_LF_L[k] = robot::kOpFrameXyz[f][k];
    const double* rpy = robot::kOpFrameRpy[f];
    d.R_LF = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
              Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
              Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                 .toRotationMatrix();
    (void)model.link(d.link);  // throws for a link Simbody does not know
    frames.push_back(d);
  }
  return frames;
}

}  // namespace keel::simbody
