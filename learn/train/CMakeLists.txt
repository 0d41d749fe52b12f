target_sources(ltldmp_learn PRIVATE
  input_layout.cc
  model.cc
  motion_loss.cc
  refine.cc
  refine_signed.cc
  trainer.cc
)
