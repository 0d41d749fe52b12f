# sim/robot/: the PR-2 generated from models/pr2 and its IK; sources join ltldmp_sim.
