#include "sim/reference.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace quadsim::sim {
namespace {

using controllers::Setpoint;

class Hold final : public Reference {
 public:
  Hold(const Eigen::Vector3d& p, double yaw, double duration) : duration_(duration) {
    setpoint_.position = p;
    setpoint_.yaw = yaw;
  }
  Setpoint sample(double) const override { return setpoint_; }
  double duration() const override { return duration_; }

 private:
  Setpoint setpoint_;
  double duration_;
};

class RestToRest final : public Reference {
 public:
  RestToRest(std::vector<Eigen::Vector3d> points, double yaw, double vmax, double amax)
      : points_(std::move(points)), yaw_(yaw) {
    if (points_.size() < 2) throw std::invalid_argument("rest-to-rest reference needs 2 points");
    if (!(vmax > 0) || !(amax > 0)) throw std::invalid_argument("limits must be positive");
    starts_.push_back(0.0);
    for (size_t i = 0; i + 1 < points_.size(); ++i) {
      const double length = (points_[i + 1] - points_[i]).norm();
      const double t = std::max({1.875 * length / vmax, std::sqrt(5.7735 * length / amax), 1e-3});
      durations_.push_back(t);
      starts_.push_back(starts_.back() + t);
    }
  }

  Setpoint sample(double t) const override {
    Setpoint sp;
    sp.yaw = yaw_;
    if (t >= starts_.back()) {
      sp.position = points_.back();
      return sp;
    }
    t = std::max(t, 0.0);
    const size_t i = std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin() - 1;
    const double T = durations_[i];
    const double u = (t - starts_[i]) / T;
    const Eigen::Vector3d d = points_[i + 1] - points_[i];
    // quintic s(u) = 10u³ - 15u⁴ + 6u⁵ and its derivatives
    const double s = u * u * u * (10 - 15 * u + 6 * u * u);
    const double s1 = 30 * u * u * (1 - u) * (1 - u) / T;
    const double s2 = 60 * u * (1 - 3 * u + 2 * u * u) / (T * T);
    const double s3 = 60 * (1 - 6 * u + 6 * u * u) / (T * T * T);
    sp.position = points_[i] + s * d;
    sp.velocity = s1 * d;
    sp.acceleration = s2 * d;
    sp.jerk = s3 * d;
    return sp;
  }
  double duration() const override { return starts_.back(); }

 private:
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> starts_, durations_;
  double yaw_;
};

class Figure8 final : public Reference {
 public:
  Figure8(const Eigen::Vector3d& c, double a, double b, double vmax, int loops, double ramp,
          double yaw)
      : center_(c), a_(a), b_(b), ramp_(ramp), yaw_(yaw) {
    if (!(a > 0) || !(b > 0) || !(vmax > 0) || loops < 1 || !(ramp > 0))
      throw std::invalid_argument("figure-8: sizes, speed, loops and ramp must be positive");
    omega_ = vmax / std::hypot(a, b);
    total_angle_ = 2 * std::numbers::pi * loops;
    cruise_ = total_angle_ / omega_ - ramp_;  // ramps cover half their length in angle each
    if (cruise_ < 0) throw std::invalid_argument("figure-8: ramp too long for the loops flown");
  }

  double duration() const override { return 2 * ramp_ + cruise_; }

  Setpoint sample(double t) const override {
    t = std::clamp(t, 0.0, duration());
    // phase s(t) and its derivatives from the speed profile r(t) in [0, 1]
    double s, s1, s2, s3;
    const double T = ramp_, w = omega_;
    auto integral = [](double u) { return u * u * u * u * (2.5 - 3 * u + u * u); };
    auto r0 = [](double u) { return u * u * u * (10 - 15 * u + 6 * u * u); };
    auto r1 = [](double u) { return 30 * u * u * (1 - u) * (1 - u); };
    auto r2 = [](double u) { return 60 * u * (1 - 3 * u + 2 * u * u); };
    if (t < T) {
      const double u = t / T;
      s = w * T * integral(u);
      s1 = w * r0(u);
      s2 = w * r1(u) / T;
      s3 = w * r2(u) / (T * T);
    } else if (t <= T + cruise_) {
      s = w * T * 0.5 + w * (t - T);
      s1 = w;
      s2 = s3 = 0;
    } else {
      const double u = (duration() - t) / T;
      s = total_angle_ - w * T * integral(u);
      s1 = w * r0(u);
      s2 = -w * r1(u) / T;
      s3 = w * r2(u) / (T * T);
    }
    // curve f(s) = (A sin s, B/2 sin 2s, 0) and the chain rule
    const Eigen::Vector3d f(a_ * std::sin(s), 0.5 * b_ * std::sin(2 * s), 0);
    const Eigen::Vector3d f1(a_ * std::cos(s), b_ * std::cos(2 * s), 0);
    const Eigen::Vector3d f2(-a_ * std::sin(s), -2 * b_ * std::sin(2 * s), 0);
    const Eigen::Vector3d f3(-a_ * std::cos(s), -4 * b_ * std::cos(2 * s), 0);
    Setpoint sp;
    sp.position = center_ + f;
    sp.velocity = f1 * s1;
    sp.acceleration = f2 * s1 * s1 + f1 * s2;
    sp.jerk = f3 * s1 * s1 * s1 + 3 * f2 * s1 * s2 + f1 * s3;
    sp.yaw = yaw_;
    return sp;
  }

 private:
  Eigen::Vector3d center_;
  double a_, b_, ramp_, yaw_, omega_, total_angle_, cruise_;
};

}  // namespace

std::unique_ptr<Reference> makeHold(const Eigen::Vector3d& point, double yaw, double duration) {
  return std::make_unique<Hold>(point, yaw, duration);
}

std::unique_ptr<Reference> makeRestToRest(const std::vector<Eigen::Vector3d>& points, double yaw,
                                          double max_speed, double max_accel) {
  return std::make_unique<RestToRest>(points, yaw, max_speed, max_accel);
}

std::unique_ptr<Reference> makeFigure8(const Eigen::Vector3d& center, double half_length,
                                       double half_width, double max_speed, int loops, double ramp,
                                       double yaw) {
  return std::make_unique<Figure8>(center, half_length, half_width, max_speed, loops, ramp, yaw);
}

}  // namespace quadsim::sim
