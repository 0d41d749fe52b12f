# Tests of sim/tasks/.
