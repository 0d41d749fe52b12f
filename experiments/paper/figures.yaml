# The paper's figures regenerated from our own runs:
#   ltldmp figures experiments/paper/figures.yaml --out results/figures --jobs 2
# Each figure's experiment runs first (resuming), into results/figures/results/<experiment>/.
name: paper_figures
formats: [png, svg]
figures:
  - name: fig3_one_shot
    type: one_shot
    experiment: figures/fig3_one_shot.yaml
    seed: 0
    learned_mode: constrained
  - name: fig5_elaboration
    type: elaboration
    experiment: figures/fig5_elaboration.yaml
    seed: 0
    learned_mode: refined
    title: "steady + avoid o1 + visit o2"
    draw: ["avoid:o1:0.1", "patrol:o2", "steady:0.25:0.75"]
  - name: fig6_avoid_loss
    type: loss_curve
    experiment: figures/fig6_avoid_loss.yaml
    task: avoid
    metric: test_constraint_soft
    modes: [constrained, adversarial]
    title: "Avoid: test constraint loss"
  - name: fig8_pour_pose
    type: pose_dimensions
    experiment: figures/robot_pour.yaml
    task: pour
    seed: 0
    learned_mode: constrained
  - name: pour_spill_chart
    type: spill_chart
    experiment: figures/robot_pour.yaml
    modes: [demo, unconstrained, constrained, refined]
    title: "Simulated pour (5 seeds): where the 100 balls ended"
