// The gait layer over the TRON1 controller, compiled under the firmware flags (-fno-exceptions
// -fno-rtti -Werror): the check that wbc/gait compiles as firmware. Linked into the gait tests.
#include <keel/wbc/gait/gait.hpp>

#include "controllers.hpp"

template class keel::wbc::gait::Gait<keel::test::Tron1Controller<double>>;
template class keel::wbc::gait::Gait<keel::test::Tron1Controller<float>>;
template struct keel::wbc::gait::PeriodicContactSchedule<float>;
template struct keel::wbc::gait::CapturePointFootstep<float>;
template struct keel::wbc::gait::SwingTrajectory<float>;
