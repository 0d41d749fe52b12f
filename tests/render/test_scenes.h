#pragma once
// Small inline MJCF scenes shared by the render tests: a grey floor, a red and a green cube of
// known size and position, a yellow ball, and cameras whose poses the tests use to compute where
// the cubes must appear.

#include <Eigen/Core>
#include <string>

namespace ltldmp::render::testing {

// Cube half-size (m) and centres (world frame, m).
inline constexpr double kCubeHalf = 0.05;
inline const Eigen::Vector3d kRedCenter(0.10, 0.20, 0.05);
inline const Eigen::Vector3d kGreenCenter(-0.20, 0.05, 0.05);
// A yellow ball.
inline constexpr double kBallRadius = 0.04;
inline const Eigen::Vector3d kBallCenter(0.25, -0.10, 0.04);

// "front": at (0, -1, 0.05) looking along +y, horizontal, image up = +z.
// "overhead": at (0, 0.1, 1.2) looking straight down, image up = +y.
// "oblique": a head-camera-like view from (0.8, -0.7, 0.8) towards (0, 0.1, 0).
inline std::string CubesScene(int offwidth = 640, int offheight = 480) {
  return R"(<mujoco model="cubes">
  <visual>
    <global offwidth=")" +
         std::to_string(offwidth) + R"(" offheight=")" + std::to_string(offheight) + R"("/>
  </visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="1 1 0.1" rgba="0.6 0.6 0.6 1"/>
    <geom name="red" type="box" size="0.05 0.05 0.05" pos="0.10 0.20 0.05" rgba="1 0 0 1"/>
    <geom name="green" type="box" size="0.05 0.05 0.05" pos="-0.20 0.05 0.05" rgba="0 1 0 1"/>
    <geom name="ball" type="sphere" size="0.04" pos="0.25 -0.10 0.04" rgba="1 1 0 1"/>
    <camera name="front" pos="0 -1 0.05" xyaxes="1 0 0 0 0 1" fovy="45"/>
    <camera name="overhead" pos="0 0.1 1.2" xyaxes="1 0 0 0 1 0" fovy="45"/>
    <camera name="oblique" pos="0.8 -0.7 0.8" xyaxes="0.707 0.707 0 -0.408 0.408 0.816" fovy="50"/>
  </worldbody>
</mujoco>)";
}

// `count` free spheres (radius 2 cm) dropped into an open box, for speed measurements: with the
// floor, walls and a light this is count + 6 geoms. `offsamples` is MuJoCo's multisampling.
inline std::string SpheresInABox(int count, int offsamples = 4) {
  std::string mjcf = R"(<mujoco model="spheres">
  <option timestep="0.002"/>
  <size njmax="1500" nconmax="400"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality offsamples=")" +
                     std::to_string(offsamples) + R"("/>
  </visual>
  <worldbody>
    <light pos="0 0 2" dir="0 0 -1" directional="true"/>
    <geom type="plane" size="1 1 0.1" rgba="0.6 0.6 0.6 1"/>
    <geom type="box" size="0.3 0.01 0.1" pos="0 0.3 0.1" rgba="0.3 0.3 0.8 1"/>
    <geom type="box" size="0.3 0.01 0.1" pos="0 -0.3 0.1" rgba="0.3 0.3 0.8 1"/>
    <geom type="box" size="0.01 0.3 0.1" pos="0.3 0 0.1" rgba="0.3 0.3 0.8 1"/>
    <geom type="box" size="0.01 0.3 0.1" pos="-0.3 0 0.1" rgba="0.3 0.3 0.8 1"/>
    <camera name="view" pos="0.9 -0.9 0.9" xyaxes="0.707 0.707 0 -0.408 0.408 0.816"/>
)";
  for (int i = 0; i < count; ++i) {
    const double x = -0.2 + 0.1 * (i % 5);
    const double y = -0.2 + 0.1 * ((i / 5) % 5);
    const double z = 0.05 + 0.05 * (i / 25);
    mjcf += "    <body pos=\"" + std::to_string(x) + " " + std::to_string(y) + " " +
            std::to_string(z) + "\"><freejoint/><geom type=\"sphere\" size=\"0.02\" rgba=\"" +
            std::to_string(0.2 + 0.8 * (i % 3 == 0)) + " " +
            std::to_string(0.2 + 0.8 * (i % 3 == 1)) + " 0.2 1\"/></body>\n";
  }
  mjcf += "  </worldbody>\n</mujoco>\n";
  return mjcf;
}

}  // namespace ltldmp::render::testing
