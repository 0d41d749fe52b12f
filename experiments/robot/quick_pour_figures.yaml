# The figures of the main job's pour (scripts/main.sh): where the 100 balls ended for the
# demonstration and the two networks, and the six pose dimensions of the demonstration against
# the constrained network's motion (the paper's Fig. 8 for this one scene).
#   ltldmp figures experiments/robot/quick_pour_figures.yaml --out results/quick_pour
# The pour itself runs first (resuming) into results/quick_pour/results/quick_pour/.
name: quick_pour_figures
formats: [png, svg]
figures:
  - name: pour_spill_chart
    type: spill_chart
    experiment: quick_pour.yaml
    modes: [demo, unconstrained, constrained]
    title: "Simulated pour (seed 0): where the 100 balls ended"
  - name: pour_pose
    type: pose_dimensions
    experiment: quick_pour.yaml
    task: pour
    seed: 0
    learned_mode: constrained
