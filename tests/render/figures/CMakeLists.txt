# Tests of render/figures/ (issue 5): cairo figures in the paper's style.
