#include "twintag/sim/trajectory_generator.h"

#include <algorithm>
#include <cmath>

#include "twintag/common/angles.h"
#include "twintag/common/errors.h"

namespace twintag::sim {

namespace {

constexpr double kMaxDurationS = 6.0 * 3600.0;

double Clamp(double v, double limit) { return std::max(-limit, std::min(limit, v)); }

// Moves `current` toward `target` by at most `step`.
double Approach(double current, double target, double step) {
  return current + Clamp(target - current, step);
}

class Controller {
 public:
  Controller(const RobotSpec& robot, const std::string& world_file, double dt)
      : robot_(robot), world_file_(world_file), dt_(dt) {
    state_.map_from_base = robot.start;
    out_.dt_s = dt;
    out_.samples.push_back(state_);
  }

  TruthTrajectory Run() {
    for (int round = 0; round < robot_.repeat; ++round) {
      for (size_t i = 0; i < robot_.path.size(); ++i) {
        const Waypoint& w = robot_.path[i];
        const bool last = round == robot_.repeat - 1 && i + 1 == robot_.path.size();
        waypoint_ = static_cast<int>(i);
        switch (w.kind) {
          case Waypoint::Kind::kKidnap:
            Kidnap(w);
            break;
          case Waypoint::Kind::kStop:
            Drive(w, /*stop=*/true);
            break;
          case Waypoint::Kind::kPass:
            Drive(w, /*stop=*/last);
            break;
        }
      }
    }
    // Come to rest so the last samples are not mid-motion.
    Hold(0.5);
    return std::move(out_);
  }

 private:
  void Step(double forward, double lateral, double yaw_rate) {
    if (static_cast<double>(out_.samples.size()) * dt_ > kMaxDurationS) {
      throw InputError({world_file_, 0, "robot.path"},
                       "the run would last more than 6 hours of simulated time");
    }
    // Exact integration of a constant twist over dt.
    const Pose2& p = state_.map_from_base;
    const double dyaw = yaw_rate * dt_;
    double dx = forward * dt_, dy = lateral * dt_;
    if (std::abs(dyaw) > 1e-9) {
      const double s = std::sin(dyaw) / dyaw, c = (1.0 - std::cos(dyaw)) / dyaw;
      const double fx = s * dx - c * dy, fy = c * dx + s * dy;
      dx = fx;
      dy = fy;
    }
    state_.map_from_base = p * Pose2(dx, dy, dyaw);
    state_.t = static_cast<double>(out_.samples.size()) * dt_;
    state_.forward_mps = forward;
    state_.lateral_mps = lateral;
    state_.yaw_rate_radps = yaw_rate;
    state_.teleported = false;
    out_.samples.push_back(state_);
  }

  void Hold(double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / dt_));
    // Brake to zero first, within the acceleration limits.
    while (std::abs(v_) > 1e-6 || std::abs(vy_) > 1e-6 || std::abs(w_) > 1e-6) {
      v_ = Approach(v_, 0.0, robot_.max_accel_mps2 * dt_);
      vy_ = Approach(vy_, 0.0, robot_.max_accel_mps2 * dt_);
      w_ = Approach(w_, 0.0, robot_.max_yaw_accel_radps2 * dt_);
      Step(v_, vy_, w_);
    }
    for (int i = 0; i < steps; ++i) Step(0.0, 0.0, 0.0);
  }

  void Fail(const Waypoint& w, const std::string& why) const {
    throw InputError({world_file_, 0, "robot.path[" + std::to_string(w.source_index) + "]"}, why);
  }

  double TimeBudget(double distance) const {
    return 60.0 + 10.0 * distance / robot_.max_speed_mps + 10.0 * kPi / robot_.max_yaw_rate_radps;
  }

  void Drive(const Waypoint& w, bool stop) {
    const double start_t = state_.t;
    const double budget = TimeBudget((w.position - state_.map_from_base.translation()).norm());
    const double a = robot_.max_accel_mps2 * dt_;
    const double alpha = robot_.max_yaw_accel_radps2 * dt_;
    constexpr double kArrival = 0.01;
    while (true) {
      if (state_.t - start_t > budget) Fail(w, "the robot cannot reach this waypoint");
      const Pose2& p = state_.map_from_base;
      const Eigen::Vector2d to_target = w.position - p.translation();
      const double distance = to_target.norm();
      if (!stop && distance < robot_.corner_radius_m) break;
      if (stop && distance < kArrival) break;
      // A differential robot that overshot by a hair is there; do not orbit.
      if (stop && robot_.drive == DriveType::kDiff && distance < 0.05 &&
          std::abs(NormalizeAngle(std::atan2(to_target.y(), to_target.x()) - p.yaw)) > 0.5 * kPi) {
        break;
      }
      // Speed that still allows stopping at the target.
      const double stopping_speed =
          stop ? std::sqrt(2.0 * robot_.max_accel_mps2 * std::max(0.0, distance - 0.5 * kArrival)) : 1e9;
      const double speed = std::min(robot_.max_speed_mps, stopping_speed);
      const double bearing = std::atan2(to_target.y(), to_target.x());
      if (robot_.drive == DriveType::kDiff) {
        const double heading_error = NormalizeAngle(bearing - p.yaw);
        const double w_target = Clamp(2.5 * heading_error, robot_.max_yaw_rate_radps);
        const double c = std::cos(heading_error);
        const double v_target = std::abs(heading_error) > 0.7 ? 0.0 : speed * c * c;
        v_ = Approach(v_, v_target, a);
        w_ = Approach(w_, w_target, alpha);
        // Keep turning rate and curvature compatible when close to a stop.
        if (stop && distance < 0.2 && std::abs(heading_error) > 0.5) v_ = Approach(v_, 0.0, a);
        Step(v_, 0.0, w_);
      } else {
        const Eigen::Vector2d velocity_in_map = to_target / std::max(distance, 1e-9) * speed;
        const Eigen::Vector2d velocity_in_base = p.rotation().transpose() * velocity_in_map;
        v_ = Approach(v_, velocity_in_base.x(), a);
        vy_ = Approach(vy_, velocity_in_base.y(), a);
        const double yaw_target = w.yaw_rad ? *w.yaw_rad : bearing;
        const double w_target = Clamp(2.5 * NormalizeAngle(yaw_target - p.yaw), robot_.max_yaw_rate_radps);
        w_ = Approach(w_, w_target, alpha);
        Step(v_, vy_, w_);
      }
    }
    if (!stop) return;
    // Settle, then turn in place to the requested heading, then wait.
    Hold(0.0);
    if (w.yaw_rad) {
      const double turn_start = state_.t;
      while (true) {
        if (state_.t - turn_start > budget) Fail(w, "the robot cannot turn to the requested heading");
        const double error = NormalizeAngle(*w.yaw_rad - state_.map_from_base.yaw);
        if (std::abs(error) < 0.002 && std::abs(w_) < 0.01) break;
        // Largest rate from which we can still brake before the target.
        const double braking = std::sqrt(2.0 * robot_.max_yaw_accel_radps2 * std::abs(error));
        const double w_target =
            std::copysign(std::min({robot_.max_yaw_rate_radps, braking, 3.0 * std::abs(error)}), error);
        w_ = Approach(w_, w_target, alpha);
        Step(0.0, 0.0, w_);
      }
      w_ = 0.0;
    }
    const double t_arrive = state_.t;
    Hold(w.stop_s);
    if (w.stop_s > 0.0) out_.stops.push_back({waypoint_, t_arrive, state_.t, state_.map_from_base});
  }

  void Kidnap(const Waypoint& w) {
    Hold(0.0);
    twintag::sim::Kidnap k;
    k.t_start = state_.t;
    k.from = state_.map_from_base;
    k.to = w.kidnap_to;
    // The robot is carried: the truth jumps, the wheels do not turn.
    state_.map_from_base = w.kidnap_to;
    state_.t = static_cast<double>(out_.samples.size()) * dt_;
    state_.teleported = true;
    state_.forward_mps = state_.lateral_mps = state_.yaw_rate_radps = 0.0;
    out_.samples.push_back(state_);
    state_.teleported = false;
    const int steps = static_cast<int>(std::lround(w.carried_s / dt_));
    for (int i = 0; i < steps; ++i) Step(0.0, 0.0, 0.0);
    k.t_end = state_.t;
    out_.kidnaps.push_back(k);
  }

  const RobotSpec& robot_;
  const std::string& world_file_;
  double dt_;
  TruthSample state_;
  double v_ = 0.0, vy_ = 0.0, w_ = 0.0;
  int waypoint_ = 0;
  TruthTrajectory out_;
};

}  // namespace

const TruthSample& TruthTrajectory::SampleAt(double t) const {
  const long i = std::lround(t / dt_s);
  return samples[static_cast<size_t>(std::clamp<long>(i, 0, static_cast<long>(samples.size()) - 1))];
}

Pose2 TruthTrajectory::PoseAt(double t) const {
  const double position = t / dt_s;
  const long i = static_cast<long>(std::floor(position));
  if (i < 0) return samples.front().map_from_base;
  if (i + 1 >= static_cast<long>(samples.size())) return samples.back().map_from_base;
  const TruthSample& a = samples[i];
  const TruthSample& b = samples[i + 1];
  if (b.teleported) return a.map_from_base;
  return Interpolate(a.map_from_base, b.map_from_base, position - static_cast<double>(i));
}

TruthTrajectory GenerateTrajectory(const RobotSpec& robot, const std::string& world_file, double dt_s) {
  return Controller(robot, world_file, dt_s).Run();
}

}  // namespace twintag::sim
