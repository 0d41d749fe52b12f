# A sweep of the built-in `demo` kind (fit y = 2x + 1 by gradient descent), to try the runner:
#   ltldmp run experiments/runner/examples/demo.yaml --out /tmp/demo
# 2 optimizers x 3 learning rates x 4 seeds = 24 runs. learning_rate 1.5 makes plain gradient
# descent diverge, so those 4 runs are recorded as failed, with the reason, and counted in the
# table's `failed` column.
name: demo
description: Gradient descent vs momentum on a line fit, 4 seeds per cell.
kind: demo
settings:
  epochs: 60
  noise: 0.2
grid:
  optimizer: [gd, momentum]
  learning_rate: [0.05, 0.3, 1.5]
  seed: {from: 1, count: 4}
table:
  group_by: [optimizer, learning_rate]
  columns: [final_loss, slope_error]
  # Reference values are printed beside ours; here the loss of the exact fit, the noise floor
  # noise^2 / 3 = 0.0133 of uniform noise in [-0.2, 0.2].
  reference:
    - {optimizer: gd, learning_rate: 0.3, final_loss: 0.0133}
    - {optimizer: momentum, learning_rate: 0.05, final_loss: 0.0133}
