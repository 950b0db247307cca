// Simbody plant; the modelling is documented in plant.hpp.
#include "keel_sim/plant.hpp"

#include <urdf_parser/urdf_parser.h>

#include <stdexcept>

namespace keel::sim {

using SimTK::ContactGeometry;
using SimTK::ContactMaterial;
using SimTK::ContactSurface;
using SimTK::ContactSurfaceIndex;
using SimTK::MobilizedBody;
using SimTK::MobilizedBodyIndex;
using SimTK::Rotation;
using SimTK::SpatialVec;
using SimTK::Stage;
using SimTK::State;
using SimTK::Transform;
using SimTK::Vec3;
using simbody::toEigen;
using simbody::toSimTK;

void CompositeMassMatrix::compute(const State& s, Eigen::MatrixXd& M) {
  const int nb = matter_.getNumBodies(), nu = s.getNU();
  M.setZero(nu, nu);
  matter_.calcCompositeBodyInertias(s, R_);
  H_.resize(static_cast<size_t>(nu));
  p_.resize(static_cast<size_t>(nb));
  for (int b = 1; b < nb; ++b) {
    const MobilizedBody& mb = matter_.getMobilizedBody(MobilizedBodyIndex(b));
    p_[static_cast<size_t>(b)] = mb.getBodyOriginLocation(s);
    const int u0 = mb.getFirstUIndex(s), nub = mb.getNumU(s);
    for (int k = 0; k < nub; ++k) H_[static_cast<size_t>(u0 + k)] = mb.getHCol(s, SimTK::MobilizerUIndex(k));
  }
  auto dot6 = [](const SpatialVec& h, const SpatialVec& f) { return SimTK::dot(h[0], f[0]) + SimTK::dot(h[1], f[1]); };
  for (int b = 1; b < nb; ++b) {
    const MobilizedBody& mb = matter_.getMobilizedBody(MobilizedBodyIndex(b));
    const int u0 = mb.getFirstUIndex(s), nub = mb.getNumU(s);
    for (int k = 0; k < nub; ++k) {
      const int col = u0 + k;
      SpatialVec F = R_[MobilizedBodyIndex(b)] * H_[static_cast<size_t>(col)];  // [moment at Bo_b; force], G
      for (int j = 0; j <= k; ++j) M(u0 + j, col) = M(col, u0 + j) = dot6(H_[static_cast<size_t>(u0 + j)], F);
      Vec3 p = p_[static_cast<size_t>(b)];
      for (MobilizedBodyIndex a = mb.getParentMobilizedBody().getMobilizedBodyIndex(); a != SimTK::GroundIndex;
           a = matter_.getMobilizedBody(a).getParentMobilizedBody().getMobilizedBodyIndex()) {
        const MobilizedBody& ma = matter_.getMobilizedBody(a);
        const Vec3& pa = p_[static_cast<size_t>(int(a))];
        F[0] += (p - pa) % F[1];
        p = pa;
        const int a0 = ma.getFirstUIndex(s), nua = ma.getNumU(s);
        for (int j = 0; j < nua; ++j) M(a0 + j, col) = M(col, a0 + j) = dot6(H_[static_cast<size_t>(a0 + j)], F);
      }
    }
  }
}

namespace {

/// Gravity and (kExactForce) the exact armature force; see plant.hpp.
class GravityAndArmature : public SimTK::Force::Custom::Implementation {
 public:
  GravityAndArmature(const simbody::UrdfSimbodyModel& model, const SimTK::ContactTrackerSubsystem& tracker,
                     const SimTK::CompliantContactSubsystem& contact,
                     const SimTK::Force::DiscreteForces& discrete, std::vector<double> armature)
      : model_(model),
        tracker_(tracker),
        contact_(contact),
        discrete_(discrete),
        armature_(std::move(armature)),
        crba_(model.matter()) {}

  void calcForce(const State& s, SimTK::Vector_<SpatialVec>& bodyForces, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const SimTK::Vector_<SpatialVec> Fg = simbody::gravityBodyForces(model_, s);
    bodyForces += Fg;
    if (armature_.empty()) return;
    const SimTK::SimbodyMatterSubsystem& matter = model_.matter();
    // Every applied force except the armature's.
    SimTK::Vector_<SpatialVec> F = Fg;
    const SimTK::Vector_<SpatialVec>& Fd = discrete_.getAllBodyForces(s);
    if (Fd.size() == F.size()) F += Fd;
    SimTK::Vector fm(s.getNU(), 0.0);
    const SimTK::Vector& fd = discrete_.getAllMobilityForces(s);
    if (fd.size() == fm.size()) fm += fd;
    const int n = contact_.getNumContactForces(s);
    const SimTK::ContactSnapshot& snap = tracker_.getActiveContacts(s);
    for (int k = 0; k < n; ++k) {
      const SimTK::ContactForce& cf = contact_.getContactForce(s, k);
      const SimTK::Contact& c = snap.getContactById(cf.getContactId());
      const ContactSurfaceIndex surf[2] = {c.getSurface1(), c.getSurface2()};
      for (int side = 0; side < 2; ++side) {
        const MobilizedBody& b = tracker_.getMobilizedBody(surf[side]);
        if (b.getMobilizedBodyIndex() == SimTK::GroundIndex) continue;
        const double sign = side == 1 ? 1.0 : -1.0;
        const Vec3 f = sign * cf.getForceOnSurface2()[1];
        const Vec3 m = sign * cf.getForceOnSurface2()[0];
        const Vec3 r = cf.getContactPoint() - b.getBodyOriginLocation(s);
        F[b.getMobilizedBodyIndex()] += SpatialVec(m + r % f, f);
      }
    }
    SimTK::Vector r;  // C u − f_applied
    matter.calcResidualForceIgnoringConstraints(s, fm, F, SimTK::Vector(), r);
    crba_.compute(s, MD_);  // M by CRBA on Simbody's kinematics (= calcM to 1e-16; 4.7x cheaper on the G1)
    for (int j = 0; j < model_.nj(); ++j) MD_(model_.simbodyUIndexOfJoint(j), model_.simbodyUIndexOfJoint(j)) += armature_[j];
    ldlt_.compute(MD_);
    const Eigen::VectorXd udot = ldlt_.solve(-simbody::toEigen(r));
    for (int j = 0; j < model_.nj(); ++j) {
      const int iu = model_.simbodyUIndexOfJoint(j);
      mobilityForces[iu] -= armature_[j] * udot[iu];
    }
  }
  SimTK::Real calcPotentialEnergy(const State&) const override { return 0; }  // gravity PE not tracked
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  const simbody::UrdfSimbodyModel& model_;
  const SimTK::ContactTrackerSubsystem& tracker_;
  const SimTK::CompliantContactSubsystem& contact_;
  const SimTK::Force::DiscreteForces& discrete_;
  std::vector<double> armature_;
  // per-evaluation workspace (one plant per thread)
  mutable CompositeMassMatrix crba_;
  mutable Eigen::MatrixXd MD_;
  mutable Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

}  // namespace

struct Plant::Impl {
  Impl(SimTK::MultibodySystem& system, SimTK::SimbodyMatterSubsystem& matter,
       SimTK::GeneralForceSubsystem& forces)
      : tracker(system), contact(system, tracker), discrete(forces, matter) {}
  SimTK::ContactTrackerSubsystem tracker;
  SimTK::CompliantContactSubsystem contact;
  SimTK::Force::DiscreteForces discrete;
  std::unique_ptr<SimTK::Integrator> integ;
  std::vector<MobilizedBodyIndex> sphere_mobod;
  std::vector<int> sphere_ordinal;
  std::vector<ContactSurfaceIndex> sphere_surface;
  std::vector<MobilizedBodyIndex> rotor;  // per joint (invalid when armature is 0)
};

Plant::Plant(const PlantOptions& opt) {
  simbody::ModelOptions mo;
  mo.joint_order = opt.joint_order;
  mo.floating_base = true;
  mo.mass_scale = opt.mass_scale;
  mo.add_gravity_force = false;  // applied by GravityAndArmature
  model_ = std::make_unique<simbody::UrdfSimbodyModel>(opt.urdf, mo);
  SimTK::SimbodyMatterSubsystem& matter = model_->matter();
  impl_ = std::make_unique<Impl>(model_->system(), matter, model_->forces());
  const ContactParams& cp = opt.contact;
  impl_->contact.setTransitionVelocity(cp.transition_velocity);
  const ContactMaterial material(cp.plane_strain_modulus, cp.dissipation, cp.mu_static,
                                 cp.mu_dynamic, cp.mu_viscous);

  // Ground: a HalfSpace occupies x > 0 of its frame; rotate +x onto −z so the solid is z < 0.
  matter.Ground().updBody().addContactSurface(
      Transform(Rotation(SimTK::Pi / 2, SimTK::YAxis), Vec3(0)),
      ContactSurface(ContactGeometry::HalfSpace(), material));

  // Foot spheres from the URDF's collision geometry.
  const urdf::ModelInterfaceSharedPtr urdf_model = urdf::parseURDFFile(opt.urdf);
  if (!urdf_model) throw std::runtime_error(opt.urdf + ": urdfdom could not parse the file");
  const SimTK::ContactCliqueId clique = ContactSurface::createNewContactClique();
  for (const std::string& name : opt.contact_links) {
    const urdf::LinkConstSharedPtr link = urdf_model->getLink(name);
    if (!link) throw std::runtime_error(opt.urdf + ": contact link '" + name + "' not found");
    int found = 0;
    for (const urdf::CollisionSharedPtr& c : link->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::SPHERE) continue;
      const double r = static_cast<const urdf::Sphere&>(*c->geometry).radius;
      const Vec3 p(c->origin.position.x, c->origin.position.y, c->origin.position.z);
      const MobilizedBodyIndex mobod = model_->link(name).mobod;
      const int ordinal = matter.updMobilizedBody(mobod).updBody().addContactSurface(
          Transform(p), ContactSurface(ContactGeometry::Sphere(r), material).joinClique(clique));
      impl_->sphere_mobod.push_back(mobod);
      impl_->sphere_ordinal.push_back(ordinal);
      SphereContact sc;
      sc.link = name;
      sc.center_L = toEigen(p);
      sc.radius = r;
      sc.center_W.setZero();
      sc.force_W.setZero();
      sc.point_W.setZero();
      contacts_.push_back(sc);
      ++found;
    }
    if (found == 0) throw std::runtime_error(opt.urdf + ": link '" + name + "' has no collision sphere");
  }

  // Armature: rotor bodies on Ground sliders, speed-coupled to their joint (see header).
  const int nj = model_->nj();
  if (!opt.armature.empty() && static_cast<int>(opt.armature.size()) != nj)
    throw std::runtime_error("PlantOptions::armature must have NJ entries");
  impl_->rotor.assign(static_cast<size_t>(nj), MobilizedBodyIndex());
  bool any_armature = false;
  for (double a : opt.armature) any_armature = any_armature || a != 0.0;
  const bool rotors = any_armature && opt.armature_model == ArmatureModel::kRotorConstraint;
  SimTK::Force::Custom gravity_and_armature(model_->forces(),
                           new GravityAndArmature(*model_, impl_->tracker, impl_->contact, impl_->discrete,
                                                  any_armature && !rotors ? opt.armature : std::vector<double>{}));
  for (int j = 0; j < nj && rotors; ++j) {
    const double a = opt.armature[static_cast<size_t>(j)];
    if (a == 0.0) continue;
    if (a < 0.0) throw std::runtime_error("negative armature");
    const SimTK::Body::Rigid body(SimTK::MassProperties(a, Vec3(0), SimTK::Inertia(0)));
    MobilizedBody::Slider rotor(matter.Ground(), Transform(), body, Transform());
    impl_->rotor[static_cast<size_t>(j)] = rotor.getMobilizedBodyIndex();
    SimTK::Vector coeff(3);
    coeff[0] = 1.0;   // u_rotor
    coeff[1] = -1.0;  // − q̇_j
    coeff[2] = 0.0;
    const std::vector<MobilizedBodyIndex> bodies = {rotor.getMobilizedBodyIndex(), model_->joints()[j].mobod};
    const std::vector<SimTK::MobilizerUIndex> which = {SimTK::MobilizerUIndex(0), SimTK::MobilizerUIndex(0)};
    SimTK::Constraint::SpeedCoupler(matter, new SimTK::Function::Linear(coeff), bodies, which);
  }

  model_->finalize();
  for (size_t i = 0; i < impl_->sphere_mobod.size(); ++i)
    impl_->sphere_surface.push_back(
        impl_->tracker.getContactSurfaceIndex(impl_->sphere_mobod[i], impl_->sphere_ordinal[i]));

  switch (opt.integrator) {
    case IntegratorKind::kRungeKutta3:
      impl_->integ = std::make_unique<SimTK::RungeKutta3Integrator>(model_->system());
      break;
    case IntegratorKind::kSemiExplicitEuler2:
      impl_->integ = std::make_unique<SimTK::SemiExplicitEuler2Integrator>(model_->system());
      break;
    case IntegratorKind::kRungeKuttaMerson:
      impl_->integ = std::make_unique<SimTK::RungeKuttaMersonIntegrator>(model_->system());
      break;
  }
  impl_->integ->setAccuracy(opt.accuracy);
  impl_->integ->setAllowInterpolation(false);
  impl_->integ->setReturnEveryInternalStep(false);
  State s = model_->defaultState();
  impl_->integ->initialize(s);
  anchored_.assign(contacts_.size(), false);
  anchor_.assign(contacts_.size(), Eigen::Vector2d::Zero());
  updateContacts();
}

Plant::~Plant() = default;

void Plant::setState(const VecX& q, const VecX& v) {
  State s = impl_->integ->getState();
  simbody::setKeelState(*model_, s, q, v);
  // Rotor speeds equal their joint rates (the speed constraint holds exactly).
  const int jo = 6;
  for (int j = 0; j < nj(); ++j) {
    const MobilizedBodyIndex r = impl_->rotor[static_cast<size_t>(j)];
    if (r.isValid()) model_->matter().getMobilizedBody(r).setOneU(s, 0, v[jo + j]);
  }
  impl_->integ->initialize(s);
  resetSlip();
  updateContacts();
}

void Plant::state(VecX* q, VecX* v) const {
  simbody::getKeelState(*model_, impl_->integ->getState(), q, v);
  // The integrator keeps Simbody's quaternion unit only to its constraint tolerance; Keel
  // states carry an exactly normalised one (same rotation: Simbody normalises when forming R).
  q->segment<4>(3).normalize();
}

double Plant::time() const { return impl_->integ->getTime(); }

VecX Plant::acceleration() const {
  const State& s = impl_->integ->getState();
  model_->system().realize(s, Stage::Acceleration);
  return simbody::simbodyToKeelAcceleration(*model_, s, s.getUDot());
}

long Plant::integratorSteps() const { return impl_->integ->getNumStepsTaken(); }

void Plant::applyBaseForce(const Eigen::Vector3d& f_W, double duration) {
  push_f_W_ = f_W;
  push_until_ = time() + duration;
}

void Plant::applyLinkForce(const std::string& link, const Eigen::Vector3d& f_W, double duration) {
  model_->link(link);  // throws on an unknown link
  for (LinkForce& lf : link_forces_)
    if (lf.link == link) {
      lf.f_W = f_W;
      lf.until = time() + duration;
      return;
    }
  link_forces_.push_back({link, f_W, time() + duration});
}

void Plant::step(const VecX& tau, double dt) {
  if (tau.size() != nj()) throw std::runtime_error("Plant::step: tau must have NJ entries");
  SimTK::Integrator& integ = *impl_->integ;
  State& s = integ.updAdvancedState();
  SimTK::Vector f(s.getNU(), 0.0);
  for (int j = 0; j < nj(); ++j) f[model_->simbodyUIndexOfJoint(j)] = tau[j];
  impl_->discrete.setAllMobilityForces(s, f);
  SimTK::Vector_<SpatialVec> F(model_->matter().getNumBodies(), SpatialVec(Vec3(0), Vec3(0)));
  const double t0 = integ.getTime();
  if (t0 < push_until_ - 1e-12) F[model_->base().getMobilizedBodyIndex()] = SpatialVec(Vec3(0), toSimTK(push_f_W_));
  for (const LinkForce& lf : link_forces_)
    if (t0 < lf.until - 1e-12) F[model_->link(lf.link).mobod][1] += toSimTK(lf.f_W);
  impl_->discrete.setAllBodyForces(s, F);
  integ.reinitialize(Stage::Dynamics, false);
  const double t_end = t0 + dt;
  for (int guard = 0; guard < 100000 && integ.getTime() < t_end - 1e-12; ++guard) {
    const SimTK::Integrator::SuccessfulStepStatus st = integ.stepTo(t_end);
    if (st == SimTK::Integrator::EndOfSimulation)
      throw std::runtime_error("Plant::step: integrator ended the simulation");
  }
  updateContacts();
}

void Plant::updateContacts() {
  const State& s = impl_->integ->getState();
  model_->system().realize(s, Stage::Dynamics);
  const SimTK::SimbodyMatterSubsystem& matter = model_->matter();
  for (size_t i = 0; i < contacts_.size(); ++i) {
    SphereContact& c = contacts_[i];
    c.center_W = toEigen(matter.getMobilizedBody(impl_->sphere_mobod[i]).findStationLocationInGround(s, toSimTK(c.center_L)));
    c.force_W.setZero();
    c.in_contact = false;
  }
  const int n = impl_->contact.getNumContactForces(s);
  const SimTK::ContactSnapshot& snap = impl_->tracker.getActiveContacts(s);
  for (int k = 0; k < n; ++k) {
    const SimTK::ContactForce& cf = impl_->contact.getContactForce(s, k);
    const SimTK::Contact& contact = snap.getContactById(cf.getContactId());
    for (size_t i = 0; i < contacts_.size(); ++i) {
      double sign = 0;
      if (contact.getSurface2() == impl_->sphere_surface[i]) sign = 1;
      else if (contact.getSurface1() == impl_->sphere_surface[i]) sign = -1;
      if (sign == 0) continue;
      contacts_[i].force_W += sign * toEigen(cf.getForceOnSurface2()[1]);
      contacts_[i].point_W = toEigen(cf.getContactPoint());
      contacts_[i].in_contact = true;
    }
  }
  // Slip: horizontal travel of each sphere centre since its touch-down.
  for (size_t i = 0; i < contacts_.size(); ++i) {
    const SphereContact& c = contacts_[i];
    const bool touching = c.center_W.z() < c.radius;
    if (!touching) {
      anchored_[i] = false;
      continue;
    }
    if (!anchored_[i]) {
      anchored_[i] = true;
      anchor_[i] = c.center_W.head<2>();
    }
    max_slip_ = std::max(max_slip_, (c.center_W.head<2>() - anchor_[i]).norm());
  }
}

void Plant::resetSlip() {
  max_slip_ = 0;
  std::fill(anchored_.begin(), anchored_.end(), false);
}

Eigen::Vector3d Plant::totalContactForce() const {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const SphereContact& c : contacts_) f += c.force_W;
  return f;
}

}  // namespace keel::sim
