# Tests of render/ (issue 5): off-screen context, MuJoCo renders, video, PNG, perception.
