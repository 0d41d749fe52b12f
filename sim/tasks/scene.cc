#include "sim/tasks/scene.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "sim/data_dir.h"
#include "sim/robot/execute.h"
#include "sim/robot/pose.h"
#include "sim/robot/pr2_mjcf.h"

namespace ltldmp::sim {
namespace {

int Id(const mjModel& m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw MujocoError("scene: generated model lacks '" + name + "'");
  return id;
}

}  // namespace

void Scene::ToolPoseInWorld(const XyzRpy& pose_torso, double position[3], double quat[4]) const {
  const Eigen::Vector3d p = layout_.world_from_torso + pose_torso.head<3>();
  const Eigen::Quaterniond q = QuatFromRpy(pose_torso[3], pose_torso[4], pose_torso[5]);
  for (int i = 0; i < 3; ++i) position[i] = p[i];
  quat[0] = q.w();
  quat[1] = q.x();
  quat[2] = q.y();
  quat[3] = q.z();
}

Scene::Scene(const SceneSpec& spec, const SceneLayout& layout, Carrier carrier)
    : spec_(spec), layout_(layout), carrier_(carrier) {
  spec_.Validate();
  const bool pour = spec_.task == Task::kPour;
  const PourSpec& p = spec_.pour;
  mjcf_ = SceneMjcf(spec_, layout_, carrier_);
  model_ = LoadMjcfString(mjcf_, "scene " + TaskName(spec_.task), ScenesDir().string());
  // Room for contacts and constraint rows (the document has scene_mjcf.h's tiny compile-time
  // sizes). The scripted pours (20 seeds, both carriers, tip-early and careful) peaked at 2.85
  // contacts per ball (285 with 100 balls), a fast learned pour at over 4 per ball (it
  // overflowed 1600 rows = 400 contacts), hence 4 N + 100 contacts. A condim-3 contact takes 4
  // pyramid rows and the rest is small (6 weld rows, at most 14 arm joint limits), so 4 rows per
  // contact + 50 is all the rows the contacts can ever need: contacts run out first, and running
  // out of either is a MuJoCo warning that stops an episode. Tight on purpose: mjData holds
  // njmax x njmax and njmax x nv arrays (24 N + 400 rows would make ~135 MB per mjData with
  // 100 balls).
  const int nconmax = pour ? 4 * p.ball_count + 100 : 100;
  model_->nconmax = nconmax;
  model_->njmax = pour ? 4 * nconmax + 50 : 400;
  // The CG solver's stack: every pour step used exactly 25 doubles per dof (maxuse_stack 15350
  // with the PR-2 and 100 balls, 15150 / 30150 with floating hands and 100 / 200 balls, all
  // 20 scripted seeds), so twice that plus some. Newton would need ~3 nv^2 (1.9 M doubles with
  // 100 balls) and stops with MuJoCo's "Stack overflow" error, not silently.
  model_->nstack = 50 * model_->nv + 10000;

  const mjModel& m = *model_;
  tool_site_ = Id(m, mjOBJ_SITE, "l_tool");
  if (carrier_ == Carrier::kFloatingHands) {
    hand_mocap_ = m.body_mocapid[Id(m, mjOBJ_BODY, "left_hand")];
  } else {
    torso_body_ = Id(m, mjOBJ_BODY, kTorsoBody);
    for (Arm arm : {Arm::kLeft, Arm::kRight}) arm_controllers_.emplace_back(m, arm);
  }
  if (pour) {
    cup_body_ = Id(m, mjOBJ_BODY, "cup");
    if (carrier_ == Carrier::kFloatingHands) cup_offset_ = p.cup_in_tool;
    container_body_ = Id(m, mjOBJ_BODY, "container");
    for (int i = 0; i < p.ball_count; ++i) {
      ball_bodies_.push_back(Id(m, mjOBJ_BODY, "ball_" + std::to_string(i)));
    }
  } else {
    red_cube_body_ = Id(m, mjOBJ_BODY, "red_cube");
    bowl_body_ = Id(m, mjOBJ_BODY, "bowl");
    green_cube_body_ = Id(m, mjOBJ_BODY, "green_cube");
  }
}

void Scene::CupFrame(const mjData& data, Eigen::Vector3d& position,
                     Eigen::Matrix3d& rotation) const {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> xmat(data.xmat +
                                                                            9 * cup_body_);
  rotation = xmat;
  position = Eigen::Map<const Eigen::Vector3d>(data.xpos + 3 * cup_body_) + rotation * cup_offset_;
}

void Scene::MoveArmsToStart(mjData* data) const {
  ExecutionOptions options;
  options.arm = Arm::kLeft;
  if (const auto issue = MoveArmTo(*model_, *data, layout_.left_start, options)) {
    throw MujocoError("scene " + TaskName(spec_.task) +
                      ": left arm cannot reach the start pose: " + issue->what);
  }
  if (spec_.task == Task::kPour) {
    options.arm = Arm::kRight;
    if (const auto issue = MoveArmTo(*model_, *data, layout_.right_hold, options)) {
      throw MujocoError("scene " + TaskName(spec_.task) +
                        ": right arm cannot reach the container pose: " + issue->what);
    }
  }
}

XyzRpy Scene::ToolPoseInTorso(const mjData& data) const {
  const Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(data.site_xpos + 3 * tool_site_);
  const Eigen::Matrix3d r = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      data.site_xmat + 9 * tool_site_);
  XyzRpy pose;
  pose.head<3>() = p - layout_.world_from_torso;
  pose.tail<3>() = RpyFromRotation(r);
  return pose;
}

void Scene::Step(mjData* data) const {
  if (carrier_ == Carrier::kFloatingHands) {
    mj_step(model_.get(), data);
    return;
  }
  // The arm controllers hold the arms where MoveArmsToStart or the executor left them; their
  // integral terms take up the balls' weight while they settle.
  mj_step1(model_.get(), data);
  for (const ArmController& controller : arm_controllers_) controller.Hold(*data);
  mj_step2(model_.get(), data);
}

MjDataPtr Scene::MakeStartPose() const {
  const mjModel& m = *model_;
  MjDataPtr data = MakeData(m);
  mjData* d = data.get();
  double pos[3], quat[4];
  ToolPoseInWorld(layout_.left_start, pos, quat);
  if (carrier_ == Carrier::kFloatingHands) {
    mju_copy3(d->mocap_pos + 3 * hand_mocap_, pos);
    mju_copy4(d->mocap_quat + 4 * hand_mocap_, quat);
    if (cup_body_ >= 0) {
      const int adr = m.jnt_qposadr[m.body_jntadr[cup_body_]];
      mju_copy3(d->qpos + adr, pos);
      mju_copy4(d->qpos + adr + 3, quat);
    }
  } else {
    MoveArmsToStart(d);
  }
  mj_forward(&m, d);
  return data;
}

MjDataPtr Scene::MakeInitialState() const {
  const mjModel& m = *model_;
  MjDataPtr data = MakeStartPose();
  mjData* d = data.get();
  if (spec_.task != Task::kPour) return data;

  Eigen::Vector3d cup_origin;
  Eigen::Matrix3d cup_rotation;
  CupFrame(*d, cup_origin, cup_rotation);
  const std::vector<Eigen::Vector3d> lattice = BallLattice(spec_.pour, layout_.seed);
  for (size_t i = 0; i < ball_bodies_.size(); ++i) {
    const int adr = m.jnt_qposadr[m.body_jntadr[ball_bodies_[i]]];
    const Eigen::Vector3d c = cup_origin + cup_rotation * lattice[i];
    for (int k = 0; k < 3; ++k) d->qpos[adr + k] = c[k];
    d->qpos[adr + 3] = 1;
    d->qpos[adr + 4] = d->qpos[adr + 5] = d->qpos[adr + 6] = 0;
  }
  mju_zero(d->qvel, m.nv);
  const int steps = static_cast<int>(std::lround(spec_.pour.settle_s / m.opt.timestep));
  for (int s = 0; s < steps; ++s) {
    Step(d);
    const std::string warnings = DescribeWarnings(*d);
    if (!warnings.empty()) {
      throw MujocoError("scene " + TaskName(spec_.task) +
                        ": MuJoCo warned while the balls settled (step " + std::to_string(s) +
                        "): " + warnings);
    }
  }
  d->time = 0;
  return data;
}

}  // namespace ltldmp::sim
