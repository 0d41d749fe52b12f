# Tests of sim/robot/.
