#include "vehicle/vehicle.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "core/check.hpp"
#include "core/units.hpp"

namespace pav::vehicle {
namespace {

using core::kPi;

// sphere-plane and sphere-box produce one contact point each; a few spare
// slots cost nothing and keep any future geom pair from being truncated.
constexpr int kMaxContactsPerPair = 4;

// Contact surface. mu 0.5 is a plastic/composite frame on concrete; the small
// bounce with a threshold keeps resting contact from chattering. ERP 0.2 per
// 1 ms step removes penetration in ~5 ms without visible popping; CFM 1e-5
// adds a little compliance so the direct solver stays well conditioned.
constexpr double kFrictionMu = 0.5;
constexpr double kBounce = 0.1;
constexpr double kBounceVelocityMps = 0.2;
constexpr double kSoftErp = 0.2;
constexpr double kSoftCfm = 1e-5;
// Caps how fast ODE pushes a penetrating body out, so a deep hit is resolved
// over a few steps instead of launching the vehicle.
constexpr double kMaxCorrectingVelocityMps = 1.0;
constexpr double kSurfaceLayerM = 0.001;
// How far around the vehicle the static geoms are fetched from the tree: at 10 m/s, a fetch every 100 steps.
constexpr double kNearMarginM = 1.0;
// Kinematic bodies kept for reuse when their obstacles are parked; past these they are destroyed, so the
// world holds about one body per obstacle near the vehicle.
constexpr std::size_t kSpareBodies = 16;

// Quad-X rotor layout (body FLU): 0 front-left, 1 rear-left, 2 rear-right,
// 3 front-right. spin = +1 means the rotor's drag torque on the body is +z.
// Diagonal rotors spin the same way so yaw is decoupled from roll and pitch.
constexpr std::array<double, 4> kRotorSx{+1.0, -1.0, -1.0, +1.0};
constexpr std::array<double, 4> kRotorSy{+1.0, +1.0, -1.0, -1.0};
constexpr std::array<double, 4> kRotorSpin{+1.0, -1.0, +1.0, -1.0};

std::string describe(double value) {
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

// The simulation's own checks of what it is given (a scenario's file ranges were checked before, naming the
// file): "pav::vehicle::Simulation: FIELD = VALUE: must be RULE", the value with every digit.
[[noreturn]] void reject(const std::string& field, double value, const char* requirement) {
  core::rejectField("pav::vehicle::Simulation: " + field, describe(value),
                    std::string("must be ") + requirement);
}

void requirePositive(const std::string& field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    reject(field, value, "finite and > 0");
  }
}

void requireNonNegative(const std::string& field, double value) {
  if (!(std::isfinite(value) && value >= 0.0)) {
    reject(field, value, "finite and >= 0");
  }
}

void requireFinite(const std::string& field, double value) {
  if (!std::isfinite(value)) {
    reject(field, value, "finite");
  }
}

void requireFinite(const std::string& field, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    requireFinite(field + "[" + std::to_string(i) + "]", v[i]);
  }
}

void validateBoxes(const std::vector<Box>& obstacles, const std::string& list) {
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Box& b = obstacles[i];
    // The message is built only for a bad box: a city has 10 000 good ones.
    if (b.id != Contact::kGroundId && b.center_W.allFinite() && b.size_m.allFinite() &&
        (b.size_m.array() > 0.0).all()) {
      continue;
    }
    const std::string name = list + "[" + std::to_string(i) + "] (id " + std::to_string(b.id) + ")";
    if (b.id == Contact::kGroundId) {
      reject(name + ".id", b.id, "different from Contact::kGroundId");
    }
    requireFinite(name + ".center_W", b.center_W);
    for (int k = 0; k < 3; ++k) {
      requirePositive(name + ".size_m[" + std::to_string(k) + "]", b.size_m[k]);
    }
  }
}

void validate(const VehicleModel& m, const std::vector<Box>& obstacles, const std::vector<Box>& moving,
              const VehicleState& s, double dt_s) {
  requirePositive("dt_s", dt_s);
  requirePositive("VehicleModel.mass_kg", m.mass_kg);
  for (int i = 0; i < 3; ++i) {
    requirePositive("VehicleModel.inertia_kgm2[" + std::to_string(i) + "]", m.inertia_kgm2[i]);
  }
  requirePositive("VehicleModel.arm_radius_m", m.arm_radius_m);
  requireNonNegative("VehicleModel.gravity_mps2", m.gravity_mps2);
  requireNonNegative("VehicleModel.drag_linear_nspm", m.drag_linear_nspm);
  requireNonNegative("VehicleModel.drag_quadratic_ns2pm2", m.drag_quadratic_ns2pm2);
  requireNonNegative("VehicleModel.rotor_time_constant_s", m.rotor_time_constant_s);
  requirePositive("VehicleModel.yaw_moment_per_thrust_m", m.yaw_moment_per_thrust_m);
  requireNonNegative("VehicleModel.limits.max_tilt_rad", m.limits.max_tilt_rad);
  if (m.limits.max_tilt_rad >= 0.5 * kPi) {
    reject("VehicleModel.limits.max_tilt_rad", m.limits.max_tilt_rad, "< pi/2");
  }
  requireNonNegative("VehicleModel.limits.max_yaw_rate_radps", m.limits.max_yaw_rate_radps);
  requirePositive("VehicleModel.limits.max_thrust_n", m.limits.max_thrust_n);
  requireNonNegative("VehicleModel.gains.kp_tilt_nm_per_rad", m.gains.kp_tilt_nm_per_rad);
  requireNonNegative("VehicleModel.gains.kd_tilt_nms_per_rad", m.gains.kd_tilt_nms_per_rad);
  requireNonNegative("VehicleModel.gains.kp_yaw_rate_nms_per_rad", m.gains.kp_yaw_rate_nms_per_rad);

  validateBoxes(obstacles, "obstacles");
  validateBoxes(moving, "moving");

  requireFinite("initial.p_WB", s.p_WB);
  requireFinite("initial.v_WB_W", s.v_WB_W);
  requireFinite("initial.w_WB_B", s.w_WB_B);
  const Eigen::Vector4d q = s.q_WB.coeffs();
  for (int i = 0; i < 4; ++i) {
    requireFinite("initial.q_WB.coeffs()[" + std::to_string(i) + "]", q[i]);
  }
  if (!(q.norm() > 1e-9)) {
    reject("initial.q_WB norm", q.norm(), "> 0");
  }
  for (std::size_t i = 0; i < s.rotor_thrust_n.size(); ++i) {
    requireNonNegative("initial.rotor_thrust_n[" + std::to_string(i) + "]", s.rotor_thrust_n[i]);
  }
}

double wrapAngle(double a) {
  return std::remainder(a, 2.0 * kPi);
}

// Library lifetime for one Simulation. ODE counts nested dInitODE2/dCloseODE
// calls, so several Simulations may coexist (created on one thread: the
// counter is not atomic).
struct OdeLibrary {
  OdeLibrary() {
    if (dInitODE2(0) == 0) {
      throw std::runtime_error("pav::vehicle::Simulation: dInitODE2 failed");
    }
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0) {
      dCloseODE();
      throw std::runtime_error("pav::vehicle::Simulation: dAllocateODEDataForThread failed");
    }
  }
  ~OdeLibrary() { dCloseODE(); }
  OdeLibrary(const OdeLibrary&) = delete;
  OdeLibrary& operator=(const OdeLibrary&) = delete;
};

// A quadtree over the boxes' footprint (x-y; ODE's quadtree splits axes 0 and 1), deep enough for a few boxes
// a leaf. Geoms outside it (the ground plane) live in the root block.
dSpaceID makeStaticSpace(const std::vector<Box>& boxes) {
  Eigen::Vector2d lo(-1.0, -1.0), hi(1.0, 1.0);
  if (!boxes.empty()) {
    lo = (boxes.front().center_W - 0.5 * boxes.front().size_m).head<2>();
    hi = (boxes.front().center_W + 0.5 * boxes.front().size_m).head<2>();
  }
  for (const Box& b : boxes) {
    lo = lo.cwiseMin((b.center_W - 0.5 * b.size_m).head<2>());
    hi = hi.cwiseMax((b.center_W + 0.5 * b.size_m).head<2>());
  }
  const Eigen::Vector2d c = 0.5 * (lo + hi), e = 0.5 * (hi - lo) + Eigen::Vector2d::Constant(1.0);
  int depth = 1;
  while (depth < 8 && (std::size_t{1} << (2 * depth)) * 4 < boxes.size()) ++depth;
  const dVector3 center{c.x(), c.y(), 0.0, 0.0}, extents{e.x(), e.y(), 1.0, 0.0};
  return dQuadTreeSpaceCreate(nullptr, center, extents, depth);
}

struct WorldDeleter {
  void operator()(dWorldID w) const { dWorldDestroy(w); }
};
struct SpaceDeleter {
  // Spaces clean up by default: destroying it destroys every geom in it.
  void operator()(dSpaceID s) const { dSpaceDestroy(s); }
};
struct GeomDeleter {
  void operator()(dGeomID g) const { dGeomDestroy(g); }
};
struct JointGroupDeleter {
  void operator()(dJointGroupID g) const { dJointGroupDestroy(g); }
};

}  // namespace

Eigen::Vector3d eulerRpy(const Eigen::Quaterniond& q_WB) {
  const Eigen::Matrix3d R = q_WB.normalized().toRotationMatrix();
  // R = Rz(yaw) Ry(pitch) Rx(roll); the bottom row is (-sp, sr cp, cr cp).
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Quaterniond fromEulerRpy(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

struct Simulation::Impl {
  Impl(const VehicleModel& m, std::vector<Box> boxes, std::vector<Box> moving_boxes,
       const VehicleState& initial, double dt, std::vector<Mesh> mesh_list)
      : model(m), obstacles(std::move(boxes)), moving(std::move(moving_boxes)), dt_s(dt) {
    n_boxes = obstacles.size();
    addMeshes(mesh_list);
    const double tau = model.rotor_time_constant_s;
    // Exact discretisation of dT/dt = (T_cmd - T) / tau over a zero-order-hold step.
    rotor_alpha = tau > 0.0 ? 1.0 - std::exp(-dt_s / tau) : 1.0;
    half_arm_m = model.arm_radius_m / std::sqrt(2.0);
    createWorld();
    addStaticGeoms();
    addMovingBodies();
    createVehicle(initial);
    contacts.reserve((obstacles.size() + moving.size() + 1) * static_cast<std::size_t>(kMaxContactsPerPair));
  }

  // A mesh joins the obstacles as its bounding box (its id, the tree's extent, the order of contacts); its
  // geom is a trimesh.
  void addMeshes(const std::vector<Mesh>& mesh_list) {
    for (const Mesh& mesh : mesh_list) {
      Eigen::Vector3d lo = mesh.vertices_W.front(), hi = lo;
      for (const auto& v : mesh.vertices_W) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      obstacles.push_back({mesh.id, 0.5 * (lo + hi), hi - lo});
      MeshData d;
      for (const auto& v : mesh.vertices_W) d.vertices.insert(d.vertices.end(), {v.x(), v.y(), v.z()});
      for (const auto& t : mesh.triangles)
        for (const int k : t) d.indices.push_back(static_cast<dTriIndex>(k));
      mesh_data.push_back(std::move(d));
    }
  }

  void createWorld() {
    world.reset(dWorldCreate());
    dWorldSetGravity(world.get(), 0.0, 0.0, -model.gravity_mps2);
    dWorldSetContactMaxCorrectingVel(world.get(), kMaxCorrectingVelocityMps);
    dWorldSetContactSurfaceLayer(world.get(), kSurfaceLayerM);

    // The ground and the boxes never act on each other (static ones do not move; kinematic ones are moved by
    // their script, not by contacts), so only the vehicle is tested against them. The static boxes and the
    // ground sit in a quadtree over the boxes' footprint (a hash space's dSpaceCollide2 walks every geom, as
    // a simple space does). The tree is asked for the geoms near the vehicle, within kNearMarginM, and only
    // when the vehicle leaves that neighbourhood; each step tests the vehicle's AABB against those few as the
    // tree would (see step()). A city of 10 000 buildings then costs a step what a street does. The moving
    // boxes, dirty every step, keep a simple space of their own.
    static_space.reset(makeStaticSpace(obstacles));
    moving_space.reset(dSimpleSpaceCreate(nullptr));
    contact_group.reset(dJointGroupCreate(0));

    ground_geom = dCreatePlane(static_space.get(), 0.0, 0.0, 1.0, 0.0);
    dGeomSetData(ground_geom, nullptr);
  }

  void addStaticGeoms() {
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      Box& b = obstacles[i];
      // Placed before it joins the tree, so the tree files it in its own block at once: filed by a stale
      // AABB it would be moved on the first collision test, a search through the root's list each (n^2).
      dGeomID g = nullptr;
      if (i < n_boxes) {
        g = dCreateBox(nullptr, b.size_m.x(), b.size_m.y(), b.size_m.z());
        dGeomSetPosition(g, b.center_W.x(), b.center_W.y(), b.center_W.z());
      } else {
        MeshData& d = mesh_data[i - n_boxes];
        d.data = dGeomTriMeshDataCreate();
        dGeomTriMeshDataBuildDouble(d.data, d.vertices.data(), 3 * sizeof(double),
                                    static_cast<int>(d.vertices.size() / 3), d.indices.data(),
                                    static_cast<int>(d.indices.size()), 3 * sizeof(dTriIndex));
        g = dCreateTriMesh(nullptr, d.data, nullptr, nullptr, nullptr);
      }
      dReal aabb[6];
      dGeomGetAABB(g, aabb);
      dSpaceAdd(static_space.get(), g);
      // obstacles is never resized after this point, so the pointer stays valid.
      dGeomSetData(g, &b);
    }
  }

  // Moving obstacles: kinematic bodies (infinite mass, not moved by forces or contacts) with a box each.
  void addMovingBodies() {
    for (Box& b : moving) {
      dBodyID kb = newKinematicBody();
      dBodySetPosition(kb, b.center_W.x(), b.center_W.y(), b.center_W.z());
      dGeomID g = dCreateBox(moving_space.get(), b.size_m.x(), b.size_m.y(), b.size_m.z());
      dGeomSetBody(g, kb);
      dGeomSetData(g, &b);  // moving is never resized either
      moving_bodies.push_back(kb);
      moving_geoms.push_back(g);
    }
    parked.assign(moving.size(), 0);
    proxy_geom.reset(dCreateBox(nullptr, 1.0, 1.0, 1.0));  // the neighbourhood, in no space, on no body
  }

  void createVehicle(const VehicleState& initial) {
    body = dBodyCreate(world.get());
    dMass mass;
    dMassSetZero(&mass);
    dMassSetParameters(&mass, model.mass_kg, 0.0, 0.0, 0.0, model.inertia_kgm2.x(), model.inertia_kgm2.y(),
                       model.inertia_kgm2.z(), 0.0, 0.0, 0.0);
    dBodySetMass(body, &mass);

    vehicle_geom.reset(dCreateSphere(nullptr, model.arm_radius_m));
    dGeomSetBody(vehicle_geom.get(), body);
    placeVehicle(initial);
  }

  // The vehicle's body at the state, which becomes the state (the quaternion normalised).
  void placeVehicle(const VehicleState& initial) {
    const Eigen::Quaterniond q = initial.q_WB.normalized();
    dBodySetPosition(body, initial.p_WB.x(), initial.p_WB.y(), initial.p_WB.z());
    const dQuaternion q_ode{q.w(), q.x(), q.y(), q.z()};
    dBodySetQuaternion(body, q_ode);
    dBodySetLinearVel(body, initial.v_WB_W.x(), initial.v_WB_W.y(), initial.v_WB_W.z());
    const Eigen::Vector3d w_W = q * initial.w_WB_B;
    dBodySetAngularVel(body, w_W.x(), w_W.y(), w_W.z());
    state = initial;
    state.q_WB = q;
  }

  Eigen::Vector3d wind_W = Eigen::Vector3d::Zero();

  // Every kinematic body is kept disabled between steps: ODE starts its islands only from enabled bodies, so
  // it steps the vehicle's island alone, and a body in contact with the vehicle joins it there (ODE enables
  // it on the way, as it enables any disabled body a joint reaches), in the order it always had. The rest
  // step() moves on itself. A body's place in ODE's list of bodies then shapes nothing.
  dBodyID newKinematicBody() {
    dBodyID b = dBodyCreate(world.get());
    dBodySetKinematic(b);
    dBodyDisable(b);
    return b;
  }

  void moveObstacle(std::size_t i, const Eigen::Vector3d& c, const Eigen::Vector3d& v) {
    if (i >= moving.size()) return;
    if (parked[i]) {
      // A body again, where the obstacle was left, at rest, as a fresh one: spare bodies are only ever at
      // rest with no rotation (a kinematic body's spin stays what it is set to, here 0).
      parked[i] = 0;
      dBodyID b = nullptr;
      if (spare_bodies.empty()) {
        b = newKinematicBody();
      } else {
        b = spare_bodies.back();
        spare_bodies.pop_back();
      }
      const Eigen::Vector3d& at = moving[i].center_W;
      dBodySetPosition(b, at.x(), at.y(), at.z());
      dBodySetLinearVel(b, 0.0, 0.0, 0.0);
      dSpaceAdd(moving_space.get(), moving_geoms[i]);
      dGeomSetBody(moving_geoms[i], b);
      moving_bodies[i] = b;
    }
    if (!c.allFinite() || !v.allFinite()) {
      dBodySetLinearVel(moving_bodies[i], 0.0, 0.0, 0.0);
      return;
    }
    moving[i].center_W = c;
    dBodySetPosition(moving_bodies[i], c.x(), c.y(), c.z());
    dBodySetLinearVel(moving_bodies[i], v.x(), v.y(), v.z());
  }

  void parkObstacle(std::size_t i) {
    if (i >= moving.size() || parked[i]) return;
    parked[i] = 1;
    // Its box keeps the body's last place; the body goes back to the spares or away: ODE walks every body
    // of its world each step, disabled ones too. Out of the space too: its collide2 walks every geom in it.
    dBodyID b = moving_bodies[i];
    moving_bodies[i] = nullptr;
    dGeomSetBody(moving_geoms[i], nullptr);
    dSpaceRemove(moving_space.get(), moving_geoms[i]);
    if (spare_bodies.size() < kSpareBodies) {
      dBodySetLinearVel(b, 0.0, 0.0, 0.0);
      dBodySetAngularVel(b, 0.0, 0.0, 0.0);
      const dQuaternion level{1.0, 0.0, 0.0, 0.0};
      dBodySetQuaternion(b, level);
      spare_bodies.push_back(b);
    } else {
      dBodyDestroy(b);
    }
  }

  // After dWorldStep: the bodies not in contact, which ODE did not step, move on as its step would have moved
  // them (position += dt velocity, nothing else changes for a body at rest in rotation), in the order it
  // stepped them, each its own island in the order of its list of bodies: the last created, the highest
  // index, first. Moving a box puts it at the front of the moving space's list, so this also gives that
  // list, and with it the next step's contacts, the order it had. Those ODE stepped are disabled again.
  void advanceKinematicBodies() {
    for (std::size_t k = moving.size(); k-- > 0;) {
      if (parked[k]) continue;
      dBodyID b = moving_bodies[k];
      if (dBodyIsEnabled(b)) {
        dBodyDisable(b);
      } else {
        const dReal* p = dBodyGetPosition(b);
        const dReal* v = dBodyGetLinearVel(b);
        dBodySetPosition(b, p[0] + dt_s * v[0], p[1] + dt_s * v[1], p[2] + dt_s * v[2]);
      }
      const dReal* p = dBodyGetPosition(b);
      moving[k].center_W = Eigen::Vector3d(p[0], p[1], p[2]);
    }
  }

  ~Impl() {
    // A parked box is in no space: back into its space, which destroys it with the rest.
    for (std::size_t i = 0; i < parked.size(); ++i) {
      if (parked[i]) dSpaceAdd(moving_space.get(), moving_geoms[i]);
    }
  }

  void step(const Command& raw) {
    const Command c = clampCommand(raw, model.limits);
    const AttitudeGains& k = model.gains;

    // PD on the Euler-angle error with the body rates as the derivative (no
    // derivative kick on setpoint steps); P on body yaw rate, which equals
    // the Euler yaw rate near level flight.
    const Eigen::Vector3d rpy = eulerRpy(state.q_WB);
    const Eigen::Vector3d& w_B = state.w_WB_B;
    const double tau_x =
        k.kp_tilt_nm_per_rad * wrapAngle(c.roll_rad - rpy.x()) - k.kd_tilt_nms_per_rad * w_B.x();
    const double tau_y =
        k.kp_tilt_nm_per_rad * wrapAngle(c.pitch_rad - rpy.y()) - k.kd_tilt_nms_per_rad * w_B.y();
    const double tau_z = k.kp_yaw_rate_nms_per_rad * (c.yaw_rate_radps - w_B.z());

    // Quad-X mixer: invert [T; tau] = M * rotor thrusts, then clamp each
    // rotor to what it can produce. Clamping can trade attitude authority
    // for thrust near the limits; the gains leave headroom at hover.
    const double max_rotor_n = 0.25 * model.limits.max_thrust_n;
    const double per_roll = 0.25 * tau_x / half_arm_m;
    const double per_pitch = 0.25 * tau_y / half_arm_m;
    const double per_yaw = 0.25 * tau_z / model.yaw_moment_per_thrust_m;
    double total_n = 0.0;
    Eigen::Vector3d tau_B = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < 4; ++i) {
      const double wanted =
          0.25 * c.thrust_n + kRotorSy[i] * per_roll - kRotorSx[i] * per_pitch + kRotorSpin[i] * per_yaw;
      const double commanded = std::clamp(wanted, 0.0, max_rotor_n);
      double& actual = state.rotor_thrust_n[i];
      actual += rotor_alpha * (commanded - actual);
      total_n += actual;
      tau_B.x() += kRotorSy[i] * half_arm_m * actual;
      tau_B.y() -= kRotorSx[i] * half_arm_m * actual;
      tau_B.z() += kRotorSpin[i] * model.yaw_moment_per_thrust_m * actual;
    }

    dBodyAddRelForce(body, 0.0, 0.0, total_n);
    dBodyAddRelTorque(body, tau_B.x(), tau_B.y(), tau_B.z());
    // Drag from the velocity relative to the air (no wind: the ground velocity, bit for bit).
    const Eigen::Vector3d v = state.v_WB_W - wind_W;
    const Eigen::Vector3d drag_W = -(model.drag_linear_nspm + model.drag_quadratic_ns2pm2 * v.norm()) * v;
    dBodyAddForce(body, drag_W.x(), drag_W.y(), drag_W.z());

    contacts.clear();
    // Contacts are made in the order one simple space holding everything gave (the order of the joints is
    // the order of the solver's rows, so it shapes the bits of the step): the moving boxes (each dirtied to
    // the front of that space's list), then the static boxes last added first, then the ground, added first.
    dSpaceCollide2(vehicle_geom.get(), reinterpret_cast<dGeomID>(moving_space.get()), this,
                   &Impl::nearCallback);
    collideStatic();
    // dWorldStep (direct LCP) rather than dWorldQuickStep: exact and repeatable.
    dWorldStep(world.get(), dt_s);
    dJointGroupEmpty(contact_group.get());

    ++tick;
    readState();
    advanceKinematicBodies();
  }

  void readState() {
    const dReal* p = dBodyGetPosition(body);
    const dReal* q = dBodyGetQuaternion(body);  // w, x, y, z
    const dReal* v = dBodyGetLinearVel(body);
    const dReal* w = dBodyGetAngularVel(body);  // world frame
    state.p_WB = Eigen::Vector3d(p[0], p[1], p[2]);
    state.q_WB = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    state.v_WB_W = Eigen::Vector3d(v[0], v[1], v[2]);
    state.w_WB_B = state.q_WB.conjugate() * Eigen::Vector3d(w[0], w[1], w[2]);
  }

  // The vehicle against the static geoms near it, in canonical order, each pair through the test ODE's
  // collideAABBs applies (the geoms carry no body and every category bit, so their AABBs alone decide).
  void collideStatic() {
    dReal v[6];
    dGeomGetAABB(vehicle_geom.get(), v);
    const bool finite = std::all_of(v, v + 6, [](dReal x) { return std::isfinite(x); });
    if (!finite) {
      // A vehicle gone to NaN or infinity: ask the tree with its own AABB, as one space would have.
      near_valid = false;
      gather(vehicle_geom.get());
      for (const Near& n : near) nearCallback(this, vehicle_geom.get(), n.geom);
      return;
    }
    const bool inside = v[0] >= near_box[0] && v[1] <= near_box[1] && v[2] >= near_box[2] &&
                        v[3] <= near_box[3] && v[4] >= near_box[4] && v[5] <= near_box[5];
    if (!near_valid || !inside) {
      // Every geom whose AABB meets the vehicle's while that stays inside near_box meets near_box.
      dGeomBoxSetLengths(proxy_geom.get(), v[1] - v[0] + 2.0 * kNearMarginM, v[3] - v[2] + 2.0 * kNearMarginM,
                         v[5] - v[4] + 2.0 * kNearMarginM);
      dGeomSetPosition(proxy_geom.get(), 0.5 * (v[0] + v[1]), 0.5 * (v[2] + v[3]), 0.5 * (v[4] + v[5]));
      dGeomGetAABB(proxy_geom.get(), near_box);
      gather(proxy_geom.get());
      near_valid = true;
    }
    for (const Near& n : near) {
      const dReal* g = n.aabb;
      if (g[0] > v[1] || g[1] < v[0] || g[2] > v[3] || g[3] < v[2] || g[4] > v[5] || g[5] < v[4]) continue;
      nearCallback(this, vehicle_geom.get(), n.geom);
    }
  }

  // The static geoms whose AABB meets probe's, in the order one simple space holding everything gave (the
  // order of the contact joints is the order of the solver's rows, so it shapes the bits of a step): the
  // boxes last added first, then the ground, added before them. (The moving boxes came before all of them:
  // each step dirties them to the front of that space's list; step() collides them first.)
  void gather(dGeomID probe) {
    near.clear();
    dSpaceCollide2(probe, reinterpret_cast<dGeomID>(static_space.get()), this, &Impl::nearHit);
    std::sort(near.begin(), near.end(),
              [&](const Near& a, const Near& b) { return addedAfter(a.geom, b.geom); });
  }

  static void nearHit(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Impl*>(data);
    Near n;
    n.geom = dGeomGetSpace(a) == self->static_space.get() ? a : b;
    dGeomGetAABB(n.geom, n.aabb);
    self->near.push_back(n);
  }

  // Static geoms in the order of addition, the ground (no data) first, then obstacles[0], [1], ...
  bool addedAfter(dGeomID a, dGeomID b) const {
    const auto rank = [&](dGeomID g) -> std::ptrdiff_t {
      const auto* box = static_cast<const Box*>(dGeomGetData(g));
      return box != nullptr ? box - obstacles.data() : -1;
    };
    return rank(a) > rank(b);
  }

  static void nearCallback(void* data, dGeomID a, dGeomID b) {
    auto* self = static_cast<Impl*>(data);
    dGeomID other = nullptr;
    if (a == self->vehicle_geom.get()) {
      other = b;
    } else if (b == self->vehicle_geom.get()) {
      other = a;
    } else {
      return;  // not reachable with dSpaceCollide2(vehicle, statics)
    }

    std::array<dContact, kMaxContactsPerPair> found{};
    const int n = dCollide(a, b, kMaxContactsPerPair, &found[0].geom, sizeof(dContact));
    const auto* box = static_cast<const Box*>(dGeomGetData(other));
    const int id = box != nullptr ? box->id : Contact::kGroundId;
    for (int i = 0; i < n; ++i) {
      dContact& ct = found[static_cast<std::size_t>(i)];
      ct.surface.mode = dContactBounce | dContactSoftERP | dContactSoftCFM | dContactApprox1;
      ct.surface.mu = kFrictionMu;
      ct.surface.bounce = kBounce;
      ct.surface.bounce_vel = kBounceVelocityMps;
      ct.surface.soft_erp = kSoftErp;
      ct.surface.soft_cfm = kSoftCfm;
      dJointID joint = dJointCreateContact(self->world.get(), self->contact_group.get(), &ct);
      dJointAttach(joint, dGeomGetBody(a), dGeomGetBody(b));

      Contact reported;
      reported.obstacle_id = id;
      reported.p_W = Eigen::Vector3d(ct.geom.pos[0], ct.geom.pos[1], ct.geom.pos[2]);
      reported.depth_m = ct.geom.depth;
      // ODE's normal points into geom a (moving a along it by depth separates the pair); ours points from
      // the obstacle into the vehicle whichever side the vehicle was on.
      const Eigen::Vector3d normal(ct.geom.normal[0], ct.geom.normal[1], ct.geom.normal[2]);
      reported.n_W = a == self->vehicle_geom.get() ? normal : Eigen::Vector3d(-normal);
      // Velocities before dWorldStep: what the bodies carried into the contact. The vehicle is a sphere, so
      // its spin adds nothing along the normal at the contact point.
      const dReal* v_vehicle = dBodyGetLinearVel(self->body);
      Eigen::Vector3d v_rel(v_vehicle[0], v_vehicle[1], v_vehicle[2]);
      if (dBodyID other_body = dGeomGetBody(other)) {
        const dReal* v_other = dBodyGetLinearVel(other_body);
        v_rel -= Eigen::Vector3d(v_other[0], v_other[1], v_other[2]);
      }
      reported.closing_speed_mps = -v_rel.dot(reported.n_W);
      // Capacity was reserved for the worst case, so this never allocates.
      self->contacts.push_back(reported);
    }
  }

  VehicleModel model;
  std::vector<Box> obstacles;  // the boxes, then the meshes' bounding boxes
  std::vector<Box> moving;
  std::size_t n_boxes = 0;
  // A mesh's vertices and triangles (ODE keeps pointers to them) and its trimesh data, freed after the spaces
  // (declared before them: destroyed after).
  struct MeshData {
    std::vector<double> vertices;
    std::vector<dTriIndex> indices;
    dTriMeshDataID data = nullptr;
    MeshData() = default;
    MeshData(MeshData&& o) noexcept
        : vertices(std::move(o.vertices)),
          indices(std::move(o.indices)),
          data(std::exchange(o.data, nullptr)) {}
    MeshData& operator=(MeshData&&) = delete;
    MeshData(const MeshData&) = delete;
    ~MeshData() {
      if (data) dGeomTriMeshDataDestroy(data);
    }
  };
  std::vector<MeshData> mesh_data;
  double dt_s;
  double rotor_alpha = 1.0;
  double half_arm_m = 0.0;  // rotor offset along body x and y: arm / sqrt(2)
  std::uint64_t tick = 0;
  VehicleState state;
  std::vector<Contact> contacts;
  // The static geoms near the vehicle (meeting near_box, the vehicle's AABB grown by kNearMarginM when last
  // asked), with their AABBs, in canonical order.
  struct Near {
    dGeomID geom = nullptr;
    dReal aabb[6] = {0, 0, 0, 0, 0, 0};
  };
  std::vector<Near> near;
  dReal near_box[6] = {0, 0, 0, 0, 0, 0};
  bool near_valid = false;

  // Declaration order is teardown order reversed: vehicle geom, joints,
  // the spaces (and their geoms), world (and the bodies), then the library.
  OdeLibrary library;
  std::unique_ptr<dxWorld, WorldDeleter> world;
  std::unique_ptr<dxSpace, SpaceDeleter> static_space;
  std::unique_ptr<dxSpace, SpaceDeleter> moving_space;
  std::unique_ptr<dxJointGroup, JointGroupDeleter> contact_group;
  std::unique_ptr<dxGeom, GeomDeleter> vehicle_geom;
  std::unique_ptr<dxGeom, GeomDeleter> proxy_geom;
  dBodyID body = nullptr;
  std::vector<dBodyID> moving_bodies;  // kinematic, disabled, owned by world; none for a parked box
  std::vector<dBodyID> spare_bodies;   // kinematic, disabled, at rest, owned by world: for the next unparked
  std::vector<dGeomID> moving_geoms;   // owned by moving_space (parked ones taken out; ~Impl puts them back)
  std::vector<char> parked;            // per moving box: no body, box out of the space until moved
  dGeomID ground_geom = nullptr;       // owned by static_space
};

Simulation::Simulation(const VehicleModel& model, std::vector<Box> obstacles, const VehicleState& initial,
                       double dt_s, std::vector<Box> moving, std::vector<Mesh> meshes) {
  // Validate before touching ODE so a bad config leaves nothing to clean up.
  validate(model, obstacles, moving, initial, dt_s);
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const Mesh& m = meshes[i];
    const std::string f = "meshes[" + std::to_string(i) + "]";
    if (m.vertices_W.size() < 4 || m.triangles.size() < 4)
      reject(f, static_cast<double>(m.triangles.size()), "a closed mesh");
    for (const auto& v : m.vertices_W)
      if (!v.allFinite()) reject(f + ".vertices", 0.0, "finite");
    for (const auto& t : m.triangles)
      for (const int k : t)
        if (k < 0 || static_cast<std::size_t>(k) >= m.vertices_W.size())
          reject(f + ".triangles", k, "vertex indices");
  }
  impl_ = std::make_unique<Impl>(model, std::move(obstacles), std::move(moving), initial, dt_s,
                                 std::move(meshes));
}

void Simulation::setWind(const Eigen::Vector3d& wind_W) {
  if (wind_W.allFinite()) impl_->wind_W = wind_W;
}

const Eigen::Vector3d& Simulation::wind() const {
  return impl_->wind_W;
}

void Simulation::moveObstacle(std::size_t i, const Eigen::Vector3d& center_W,
                              const Eigen::Vector3d& velocity_W) {
  impl_->moveObstacle(i, center_W, velocity_W);
}

void Simulation::parkObstacle(std::size_t i) {
  impl_->parkObstacle(i);
}

const std::vector<Box>& Simulation::movingObstacles() const {
  return impl_->moving;
}

Simulation::~Simulation() = default;

void Simulation::step(const Command& command) {
  impl_->step(command);
}

void Simulation::reset(const VehicleState& initial) {
  auto& m = *impl_;
  m.placeVehicle(initial);
  dBodySetForce(m.body, 0.0, 0.0, 0.0);
  dBodySetTorque(m.body, 0.0, 0.0, 0.0);
  m.contacts.clear();
  m.near_valid = false;
}

const VehicleState& Simulation::state() const {
  return impl_->state;
}
const std::vector<Contact>& Simulation::contacts() const {
  return impl_->contacts;
}
double Simulation::time_s() const {
  return static_cast<double>(impl_->tick) * impl_->dt_s;
}
double Simulation::dt_s() const {
  return impl_->dt_s;
}
const VehicleModel& Simulation::model() const {
  return impl_->model;
}
const std::vector<Box>& Simulation::obstacles() const {
  return impl_->obstacles;
}

}  // namespace pav::vehicle
