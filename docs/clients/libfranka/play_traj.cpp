// play_traj: plays a carvec `.traj` compiled with `--rate 1000` on a Franka Research 3,
// one sample per 1 kHz control cycle. See docs/clients/libfranka.md for the procedure.
//
//   play_traj <robot-hostname> <file.traj> [--limit-rate] [--force-limit N]
//
// What it does, in order:
//  1. Reads the file: the header (period, f_t_ee, load_mass, load_com, robot and joint
//     columns) and every sample. Refuses a file whose period is not 1 ms.
//  2. Sets the end effector (setEE, the header's f_t_ee, column-major), the load (setLoad,
//     load_mass and load_com) and the collision thresholds (setCollisionBehavior).
//  3. Reads the current state and refuses to start unless the arm stands at the file's
//     first sample: every joint within kJointTolerance of q1..q7 (files with joint
//     columns), or the end effector within kPositionTolerance and kAngleTolerance of the
//     first pose (files without).
//  4. Streams: joint position control with the joint columns, or Cartesian pose control
//     with the poses when the file has no joints. Sample n is commanded in the cycle at
//     n ms; the last sample is sent with motion_finished.
//
// The commands are relative to where the arm stood at the start (the first sample is
// the current commanded state exactly), so the program is shifted by the start offset,
// at most the tolerances above.

#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <franka/exception.h>
#include <franka/robot.h>

namespace {

constexpr double kJointTolerance = 1e-3;     // rad, per joint
constexpr double kPositionTolerance = 5e-4;  // m
constexpr double kAngleTolerance = 0.2 * M_PI / 180.0;  // rad
constexpr double kPeriod = 1e-3;             // s: one sample per control cycle

struct Sample {
  std::array<double, 3> p{};
  std::array<double, 4> q{};  // x y z w
  std::array<double, 7> joints{};
};

struct Traj {
  std::map<std::string, std::string> header;
  bool has_joints = false;
  std::vector<Sample> samples;
};

std::vector<double> numbers(const std::string& text, size_t n, const std::string& key) {
  std::istringstream in(text);
  std::vector<double> v;
  double x;
  while (v.size() < n && in >> x) {
    v.push_back(x);
  }
  if (v.size() != n) {
    throw std::runtime_error("header `" + key + "` needs " + std::to_string(n) + " numbers");
  }
  return v;
}

Traj read_traj(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw std::runtime_error("cannot open " + path);
  }
  Traj traj;
  std::string line;
  std::getline(file, line);
  if (line != "# carvec-traj 1") {
    throw std::runtime_error(path + " is not a carvec-traj 1 file");
  }
  size_t columns = 0;
  while (std::getline(file, line)) {
    if (line.empty()) {
      continue;
    }
    if (line[0] == '#') {
      auto colon = line.find(':');
      if (colon != std::string::npos) {
        std::string key = line.substr(2, colon - 2);
        std::string value = line.substr(colon + 1);
        value.erase(0, value.find_first_not_of(' '));
        traj.header[key] = value;
        if (key == "columns") {
          std::istringstream in(value);
          std::string name;
          while (in >> name) {
            columns++;
          }
          traj.has_joints = columns == 17;
          if (columns != 10 && columns != 17) {
            throw std::runtime_error("expected 10 columns, or 17 with the FR3's joints");
          }
        }
      }
      continue;
    }
    std::istringstream in(line);
    double t;
    Sample s;
    std::string kind, cut;
    in >> t >> s.p[0] >> s.p[1] >> s.p[2] >> s.q[0] >> s.q[1] >> s.q[2] >> s.q[3] >> kind >> cut;
    for (size_t k = 0; traj.has_joints && k < 7; k++) {
      in >> s.joints[k];
    }
    if (!in) {
      throw std::runtime_error("unreadable sample line: " + line);
    }
    traj.samples.push_back(s);
  }
  if (traj.samples.size() < 2) {
    throw std::runtime_error("the file has fewer than two samples");
  }
  if (traj.has_joints && traj.header["robot"].rfind("fr3", 0) != 0) {
    throw std::runtime_error("the joint columns are not for an FR3: " + traj.header["robot"]);
  }
  double period = numbers(traj.header.at("period"), 1, "period")[0];
  if (std::abs(period - kPeriod) > 1e-9) {
    throw std::runtime_error("the file's period is " + std::to_string(period) +
                             " s: compile it with `--rate 1000`");
  }
  return traj;
}

// A 4x4 homogeneous transform, column-major (libfranka's layout).
using Matrix = std::array<double, 16>;

Matrix pose_matrix(const Sample& s) {
  double x = s.q[0], y = s.q[1], z = s.q[2], w = s.q[3];
  double n = std::sqrt(x * x + y * y + z * z + w * w);
  x /= n, y /= n, z /= n, w /= n;
  return {1 - 2 * (y * y + z * z), 2 * (x * y + z * w),     2 * (x * z - y * w),     0,
          2 * (x * y - z * w),     1 - 2 * (x * x + z * z), 2 * (y * z + x * w),     0,
          2 * (x * z + y * w),     2 * (y * z - x * w),     1 - 2 * (x * x + y * y), 0,
          s.p[0],                  s.p[1],                  s.p[2],                  1};
}

Matrix multiply(const Matrix& a, const Matrix& b) {
  Matrix c{};
  for (int col = 0; col < 4; col++) {
    for (int row = 0; row < 4; row++) {
      double v = 0;
      for (int k = 0; k < 4; k++) {
        v += a[k * 4 + row] * b[col * 4 + k];
      }
      c[col * 4 + row] = v;
    }
  }
  return c;
}

// The inverse of a rigid transform.
Matrix inverse(const Matrix& a) {
  Matrix r{};
  for (int row = 0; row < 3; row++) {
    for (int col = 0; col < 3; col++) {
      r[col * 4 + row] = a[row * 4 + col];
    }
  }
  for (int row = 0; row < 3; row++) {
    r[12 + row] = -(r[row] * a[12] + r[4 + row] * a[13] + r[8 + row] * a[14]);
  }
  r[15] = 1;
  return r;
}

// Distance (m) and rotation angle (rad) between two transforms.
std::pair<double, double> difference(const Matrix& a, const Matrix& b) {
  Matrix d = multiply(inverse(a), b);
  double dp = std::sqrt(d[12] * d[12] + d[13] * d[13] + d[14] * d[14]);
  double c = std::max(-1.0, std::min(1.0, (d[0] + d[5] + d[10] - 1) / 2));
  return {dp, std::acos(c)};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: " << argv[0] << " <robot-hostname> <file.traj> [--limit-rate]"
              << " [--force-limit N]\n";
    return 2;
  }
  bool limit_rate = false;
  double force_limit = 60.0;  // N: the collision threshold of the Cartesian forces
  for (int i = 3; i < argc; i++) {
    std::string arg = argv[i];
    if (arg == "--limit-rate") {
      limit_rate = true;
    } else if (arg == "--force-limit" && i + 1 < argc) {
      force_limit = std::atof(argv[++i]);
    } else {
      std::cerr << "unknown argument " << arg << "\n";
      return 2;
    }
  }
  try {
    const Traj traj = read_traj(argv[2]);
    const auto& header = traj.header;
    const auto f_t_ee = numbers(header.at("f_t_ee"), 16, "f_t_ee");
    const double mass = numbers(header.at("load_mass"), 1, "load_mass")[0];
    const auto com = numbers(header.at("load_com"), 3, "load_com");
    std::cout << "source: " << header.at("source") << ", " << traj.samples.size()
              << " samples, " << (traj.has_joints ? "joint" : "Cartesian pose")
              << " position control\n";

    franka::Robot robot(argv[1]);
    // Desk's end effector must be "none", so that NE is the flange and EE the TCP.
    Matrix ne_t_ee;
    std::copy(f_t_ee.begin(), f_t_ee.end(), ne_t_ee.begin());
    robot.setEE(ne_t_ee);
    // The header gives no inertia: a small one about the centre of mass.
    robot.setLoad(mass, {{com[0], com[1], com[2]}},
                  {{1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 1e-3}});
    // Contact (lower) and collision (upper) thresholds: joint torques (N·m), then Cartesian
    // forces (N) and torques (N·m). Above an upper threshold the arm stops (a reflex).
    const std::array<double, 7> contact_torques{{20, 20, 18, 18, 16, 14, 12}};
    const std::array<double, 7> collision_torques{{40, 40, 36, 36, 32, 28, 24}};
    const std::array<double, 6> contact_forces{{20, 20, 20, 20, 20, 20}};
    const std::array<double, 6> collision_forces{
        {force_limit, force_limit, force_limit, 25, 25, 25}};
    robot.setCollisionBehavior(contact_torques, collision_torques, contact_forces,
                               collision_forces);

    // The arm must stand at the first sample.
    const franka::RobotState state = robot.readOnce();
    const Sample& first = traj.samples.front();
    if (traj.has_joints) {
      for (size_t k = 0; k < 7; k++) {
        double off = std::abs(state.q[k] - first.joints[k]);
        if (off > kJointTolerance) {
          std::cerr << "joint " << k + 1 << " is " << off << " rad from the first sample"
                    << " (tolerance " << kJointTolerance << " rad): move the arm to the"
                    << " file's home_joints first\n";
          return 1;
        }
      }
    } else {
      auto [dp, da] = difference(state.O_T_EE, pose_matrix(first));
      if (dp > kPositionTolerance || da > kAngleTolerance) {
        std::cerr << "the TCP is " << dp * 1e3 << " mm and " << da * 180 / M_PI
                  << " deg from the first pose (tolerance " << kPositionTolerance * 1e3
                  << " mm, " << kAngleTolerance * 180 / M_PI
                  << " deg): move the arm to the file's home pose first\n";
        return 1;
      }
    }

    const size_t last = traj.samples.size() - 1;
    size_t n = 0;
    if (traj.has_joints) {
      std::array<double, 7> start{};
      robot.control(
          [&](const franka::RobotState& s, franka::Duration period) -> franka::JointPositions {
            if (n == 0 && period.toMSec() == 0) {
              start = s.q_d;
            }
            n = std::min(last, n + period.toMSec());
            std::array<double, 7> q{};
            for (size_t k = 0; k < 7; k++) {
              q[k] = start[k] + traj.samples[n].joints[k] - first.joints[k];
            }
            franka::JointPositions out(q);
            out.motion_finished = n == last;
            return out;
          },
          franka::ControllerMode::kJointImpedance, limit_rate, franka::kMaxCutoffFrequency);
    } else {
      Matrix start{};
      const Matrix first_inverse = inverse(pose_matrix(first));
      robot.control(
          [&](const franka::RobotState& s, franka::Duration period) -> franka::CartesianPose {
            if (n == 0 && period.toMSec() == 0) {
              start = s.O_T_EE_c;
            }
            n = std::min(last, n + period.toMSec());
            Matrix relative = multiply(first_inverse, pose_matrix(traj.samples[n]));
            franka::CartesianPose out(multiply(start, relative));
            out.motion_finished = n == last;
            return out;
          },
          franka::ControllerMode::kJointImpedance, limit_rate, franka::kMaxCutoffFrequency);
    }
    std::cout << "done: " << n + 1 << " samples played\n";
  } catch (const franka::Exception& e) {
    std::cerr << "libfranka: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
