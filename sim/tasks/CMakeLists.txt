# sim/tasks/: scenes, execution, metrics, demonstrator; sources join ltldmp_sim.
