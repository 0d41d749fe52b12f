#include "sim/robot/dynamics_scratch.h"

#include <algorithm>

namespace ltldmp::sim {

DynamicsScratch::DynamicsScratch(const mjModel& model) {
  InstallMujocoHandlers();
  model_.reset(mj_copyModel(nullptr, &model));
  if (!model_) throw MujocoError("DynamicsScratch: MuJoCo could not copy the model");
  mjModel& m = *model_;
  // Inverse dynamics must see no constraint force (mj_inverse subtracts qfrc_constraint) and IK
  // only needs positions: no solver, no collision, no limits, so no rows to make room for.
  m.opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_EQUALITY;
  m.njmax = 0;
  m.nconmax = 0;
  // mj_inverse, mj_jacSite and the IK's solves take a few vectors of length nv from the stack.
  m.nstack = std::min(m.nstack, 50 * m.nv + 10000);
  data_ = MakeData(m);
}

void DynamicsScratch::CopyPositions(const mjData& source) {
  mju_copy(data_->qpos, source.qpos, model_->nq);
  mju_zero(data_->qvel, model_->nv);
  mju_zero(data_->qacc, model_->nv);
}

}  // namespace ltldmp::sim
