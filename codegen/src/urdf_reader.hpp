// Reads and validates a URDF: TinyXML (urdfdom's own XML dependency) for well-formedness, file
// order and topology; urdfdom for the numbers. Every refusal names the file, the element, the
// reason.
#pragma once

#include <string>

#include "robot_description.hpp"

namespace keel::codegen {

/// Parse `path`. Throws Refusal on malformed XML, no or several roots, a loop, floating or
/// planar joints, mimic joints, a zero or non-finite axis on a moving joint, or anything urdfdom
/// rejects. Mass-property validation needs the merged tree and is done by buildModel().
UrdfRobot readUrdf(const std::string& path);

}  // namespace keel::codegen
