# Tests of sim/ (issue 4): model, scenes, IK, execution, metrics, demonstrator.
