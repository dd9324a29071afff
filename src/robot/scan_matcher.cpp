#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <ctxsar/core/error.hpp>
#include <ctxsar/robot/scan_matcher.hpp>
#include <deque>
#include <string>
#include <vector>

namespace ctxsar::robot {
namespace {

struct RefPoint {
  Eigen::Vector2d p;
  Eigen::Vector2d n;  // unit normal of the local line through p
};

void require(bool ok, const char* field, double value, const char* expected) {
  if (!ok) {
    throw LogicError("ScanMatcherOptions." + std::string(field) + " = " + std::to_string(value) +
                     ": expected " + expected);
  }
}

bool finitePose(const Pose2D& p) {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.yaw_rad);
}

void validateInputs(const LaserScan& scan, const Pose2D& pose) {
  if (!scan.valid()) {
    throw InputError("", 0,
                     "laser scan: expected finite angles and 0 <= range_min_m < range_max_m, got "
                     "range_min_m = " +
                         std::to_string(scan.range_min_m) +
                         ", range_max_m = " + std::to_string(scan.range_max_m));
  }
  if (!finitePose(pose) || !finitePose(scan.sensor_in_robot)) {
    throw InputError("", 0, "scan matcher: expected a finite pose and sensor mounting");
  }
}

// The returns of a scan in the robot frame, in beam order; `beam` keeps the beam index so
// that neighbours along the sweep can be found.
struct ScanPoints {
  std::vector<Eigen::Vector2d> points;
  std::vector<std::size_t> beam;
};

ScanPoints robotFramePoints(const LaserScan& scan) {
  ScanPoints out;
  const Pose2D& m = scan.sensor_in_robot;
  const double c = std::cos(m.yaw_rad), s = std::sin(m.yaw_rad);
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    if (!scan.isHit(i)) continue;
    const double r = scan.ranges_m[i], a = scan.angleOf(i);
    const double sx = r * std::cos(a), sy = r * std::sin(a);
    out.points.emplace_back(m.x_m + c * sx - s * sy, m.y_m + s * sx + c * sy);
    out.beam.push_back(i);
  }
  return out;
}

double angleDiff(double a, double b) { return std::remainder(a - b, 2.0 * M_PI); }

/// static_cast<int>(std::floor(v)) without libm's call: truncation, less one below zero. The
/// same value for every v of magnitude below 1e9 (far beyond any map); others take std::floor.
int floorToInt(double v) {
  if (!(std::fabs(v) < 1e9)) return static_cast<int>(std::floor(v));
  const int i = static_cast<int>(v);
  return i - (v < static_cast<double>(i) ? 1 : 0);
}

}  // namespace

/// Keyframes in the world frame and a dense grid over their points (cells of kCellM, the
/// points of each cell stored contiguously, cells in row-major order). A query reads the cells
/// within its gate: 5 x 5 cells for the wide gate, 3 x 3 for the final one. The answer is the
/// nearest point within the gate, exactly as the hash grid of gate-sized cells that this
/// replaces gave it (which read 3 x 3 half-metre cells, ~200 points near a wall, through a hash
/// lookup each: 60 % of a match).
struct ScanMatcher::LocalMap {
  static constexpr double kCellM = 0.25;
  std::deque<std::vector<RefPoint>> keyframes;
  std::vector<RefPoint> points;  // sorted by cell
  double x0_m = 0.0, y0_m = 0.0;
  int width = 0, height = 0;
  std::vector<std::uint32_t> cell_start;  // points of cell k: [cell_start[k], cell_start[k + 1])

  void rebuild() {
    std::vector<RefPoint> all;
    for (const auto& kf : keyframes) all.insert(all.end(), kf.begin(), kf.end());
    points.clear();
    cell_start.clear();
    width = height = 0;
    if (all.empty()) return;
    double lo_x = all[0].p.x(), hi_x = lo_x, lo_y = all[0].p.y(), hi_y = lo_y;
    for (const auto& r : all) {
      lo_x = std::min(lo_x, r.p.x());
      hi_x = std::max(hi_x, r.p.x());
      lo_y = std::min(lo_y, r.p.y());
      hi_y = std::max(hi_y, r.p.y());
    }
    x0_m = lo_x;
    y0_m = lo_y;
    width = static_cast<int>(std::floor((hi_x - lo_x) / kCellM)) + 1;
    height = static_cast<int>(std::floor((hi_y - lo_y) / kCellM)) + 1;
    const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    std::vector<std::uint32_t> cell_of(all.size());
    cell_start.assign(n + 1, 0);
    for (std::size_t i = 0; i < all.size(); ++i) {
      const int cx = std::min(width - 1, static_cast<int>((all[i].p.x() - x0_m) / kCellM));
      const int cy = std::min(height - 1, static_cast<int>((all[i].p.y() - y0_m) / kCellM));
      cell_of[i] = static_cast<std::uint32_t>(static_cast<std::size_t>(cy) * width + cx);
      ++cell_start[cell_of[i] + 1];
    }
    for (std::size_t k = 0; k < n; ++k) cell_start[k + 1] += cell_start[k];
    points.resize(all.size());
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < all.size(); ++i) points[fill[cell_of[i]]++] = all[i];
  }
  /// The nearest reference point within `gate` of q, or nullptr.
  const RefPoint* nearest(const Eigen::Vector2d& q, double gate, bool exhaustive) const {
    if (width == 0) return nullptr;
    const int x_lo = std::max(0, floorToInt((q.x() - gate - x0_m) / kCellM));
    const int x_hi = std::min(width - 1, floorToInt((q.x() + gate - x0_m) / kCellM));
    const int y_lo = std::max(0, floorToInt((q.y() - gate - y0_m) / kCellM));
    const int y_hi = std::min(height - 1, floorToInt((q.y() + gate - y0_m) / kCellM));
    if (x_lo > x_hi || y_lo > y_hi) return nullptr;  // the gate misses the map's box
    // The answer is the point of least (d2, index) with d2 < gate^2: the first nearest point
    // of a row-major scan of the cells (points are stored in that order). The cell of q (when
    // in the box) is read first; every other cell only if the nearest point of its square could
    // still be at least as near as the best so far (the bound is shrunk by a relative 1e-9 and
    // 1e-12 m^2 so that rounding never prunes a cell holding a tie). Ties go to the lower index, so
    // the order of the reads does not change the answer.
    if (exhaustive) {  // the reference: every cell of the gate, rows in order
      const RefPoint* best = nullptr;
      double best_d2 = gate * gate;
      for (int cy = y_lo; cy <= y_hi; ++cy) {
        const std::size_t row = static_cast<std::size_t>(cy) * width;
        for (std::uint32_t i = cell_start[row + x_lo]; i < cell_start[row + x_hi + 1]; ++i) {
          const double d2 = (points[i].p - q).squaredNorm();
          if (d2 < best_d2) {
            best_d2 = d2;
            best = &points[i];
          }
        }
      }
      return best;
    }
    std::uint32_t best_i = 0;
    double best_d2 = gate * gate;
    bool found = false;
    const auto scanCell = [&](std::size_t k) {
      for (std::uint32_t i = cell_start[k]; i < cell_start[k + 1]; ++i) {
        const double d2 = (points[i].p - q).squaredNorm();
        if (d2 < best_d2 || (found && d2 == best_d2 && i < best_i)) {
          best_d2 = d2;
          best_i = i;
          found = true;
        }
      }
    };
    const double fx = (q.x() - x0_m) / kCellM, fy = (q.y() - y0_m) / kCellM;
    const int qx = floorToInt(fx), qy = floorToInt(fy);
    const bool q_inside = qx >= x_lo && qx <= x_hi && qy >= y_lo && qy <= y_hi;
    int wx_lo = x_lo, wx_hi = x_hi, wy_lo = y_lo, wy_hi = y_hi;
    if (q_inside) {
      scanCell(static_cast<std::size_t>(qy) * width + qx);
      if (found) {  // only the cells within the best distance (and a margin) are left
        const double r = std::sqrt(best_d2) * (1.0 + 1e-9) + 1e-6;
        wx_lo = std::max(x_lo, floorToInt((q.x() - r - x0_m) / kCellM));
        wx_hi = std::min(x_hi, floorToInt((q.x() + r - x0_m) / kCellM));
        wy_lo = std::max(y_lo, floorToInt((q.y() - r - y0_m) / kCellM));
        wy_hi = std::min(y_hi, floorToInt((q.y() + r - y0_m) / kCellM));
      }
    }
    for (int cy = wy_lo; cy <= wy_hi; ++cy) {
      // Distance from q to the cell row's band, then to each cell's square.
      const double by0 = y0_m + cy * kCellM;
      const double dy = std::max({by0 - q.y(), 0.0, q.y() - (by0 + kCellM)});
      const double dy2 = dy * dy;
      if (dy2 * (1.0 - 1e-9) > best_d2 + 1e-12) continue;
      const std::size_t row = static_cast<std::size_t>(cy) * width;
      for (int cx = wx_lo; cx <= wx_hi; ++cx) {
        if (q_inside && cx == qx && cy == qy) continue;
        const double bx0 = x0_m + cx * kCellM;
        const double dx = std::max({bx0 - q.x(), 0.0, q.x() - (bx0 + kCellM)});
        if ((dx * dx + dy2) * (1.0 - 1e-9) > best_d2 + 1e-12) continue;
        scanCell(row + cx);
      }
    }
    const RefPoint* best = found ? &points[best_i] : nullptr;
    return best;
  }
};

ScanMatcher::ScanMatcher(ScanMatcherOptions options)
    : options_(options), map_(std::make_unique<LocalMap>()) {
  const auto& o = options_;
  require(o.max_iterations >= 1 && o.max_iterations <= 1000, "max_iterations", o.max_iterations,
          "in [1, 1000]");
  require(std::isfinite(o.convergence_translation_m) && o.convergence_translation_m > 0.0,
          "convergence_translation_m", o.convergence_translation_m, "a finite value > 0");
  require(std::isfinite(o.convergence_rotation_rad) && o.convergence_rotation_rad > 0.0,
          "convergence_rotation_rad", o.convergence_rotation_rad, "a finite value > 0");
  require(std::isfinite(o.max_correspondence_distance_m) && o.max_correspondence_distance_m > 0.0,
          "max_correspondence_distance_m", o.max_correspondence_distance_m, "a finite value > 0");
  require(std::isfinite(o.final_correspondence_distance_m) &&
              o.final_correspondence_distance_m > 0.0 &&
              o.final_correspondence_distance_m <= o.max_correspondence_distance_m,
          "final_correspondence_distance_m", o.final_correspondence_distance_m,
          "in (0, max_correspondence_distance_m]");
  require(o.min_correspondences >= 3, "min_correspondences", o.min_correspondences, ">= 3");
  require(
      std::isfinite(o.min_inlier_ratio) && o.min_inlier_ratio >= 0.0 && o.min_inlier_ratio <= 1.0,
      "min_inlier_ratio", o.min_inlier_ratio, "in [0, 1]");
  require(std::isfinite(o.max_correction_translation_m) && o.max_correction_translation_m > 0.0,
          "max_correction_translation_m", o.max_correction_translation_m, "a finite value > 0");
  require(std::isfinite(o.max_correction_rotation_rad) && o.max_correction_rotation_rad > 0.0,
          "max_correction_rotation_rad", o.max_correction_rotation_rad, "a finite value > 0");
  require(std::isfinite(o.degeneracy_eigenvalue) && o.degeneracy_eigenvalue >= 0.0 &&
              o.degeneracy_eigenvalue < 1.0,
          "degeneracy_eigenvalue", o.degeneracy_eigenvalue, "in [0, 1)");
  require(std::isfinite(o.keyframe_translation_m) && o.keyframe_translation_m >= 0.0,
          "keyframe_translation_m", o.keyframe_translation_m, "a finite value >= 0");
  require(std::isfinite(o.keyframe_rotation_rad) && o.keyframe_rotation_rad >= 0.0,
          "keyframe_rotation_rad", o.keyframe_rotation_rad, "a finite value >= 0");
  require(o.max_keyframes >= 1 && o.max_keyframes <= 1000, "max_keyframes", o.max_keyframes,
          "in [1, 1000]");
  require(std::isfinite(o.normal_neighbour_max_m) && o.normal_neighbour_max_m > 0.0,
          "normal_neighbour_max_m", o.normal_neighbour_max_m, "a finite value > 0");
}

ScanMatcher::~ScanMatcher() = default;
ScanMatcher::ScanMatcher(ScanMatcher&&) noexcept = default;
ScanMatcher& ScanMatcher::operator=(ScanMatcher&&) noexcept = default;

std::size_t ScanMatcher::keyframeCount() const { return map_->keyframes.size(); }

void ScanMatcher::reset() {
  map_->keyframes.clear();
  map_->rebuild();
  correction_ = {};
  last_keyframe_pose_ = {};
  last_match_odometry_.reset();
}

void ScanMatcher::addKeyframe(const LaserScan& scan, const Pose2D& pose) {
  validateInputs(scan, pose);
  const ScanPoints sp = robotFramePoints(scan);
  const Eigen::Matrix2d rot = Eigen::Rotation2Dd(pose.yaw_rad).toRotationMatrix();
  const Eigen::Vector2d t(pose.x_m, pose.y_m);
  std::vector<Eigen::Vector2d> world(sp.points.size());
  for (std::size_t i = 0; i < sp.points.size(); ++i) world[i] = rot * sp.points[i] + t;

  // Normal of each point from a line fitted (PCA) to it and its sweep neighbours within
  // ±2 beams that lie on the same surface (closer than normal_neighbour_max_m per beam step).
  std::vector<RefPoint> kf;
  kf.reserve(world.size());
  const double link = options_.normal_neighbour_max_m;
  for (std::size_t i = 0; i < world.size(); ++i) {
    Eigen::Vector2d sum = world[i];
    std::array<std::size_t, 5> members{i};  // i and at most four neighbours: no allocation
    std::size_t count = 1;
    for (std::size_t j = (i >= 2 ? i - 2 : 0); j < std::min(world.size(), i + 3); ++j) {
      if (j == i) continue;
      const double steps =
          std::abs(static_cast<double>(sp.beam[j]) - static_cast<double>(sp.beam[i]));
      if (steps > 2.0 || (world[j] - world[i]).norm() > link * steps) continue;
      members[count++] = j;
      sum += world[j];
    }
    if (count < 2) continue;  // an isolated return defines no line
    const Eigen::Vector2d mean = sum / static_cast<double>(count);
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (std::size_t m = 0; m < count; ++m)
      cov += (world[members[m]] - mean) * (world[members[m]] - mean).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(cov);
    kf.push_back({world[i], es.eigenvectors().col(0).normalized()});
  }
  map_->keyframes.push_back(std::move(kf));
  while (map_->keyframes.size() > static_cast<std::size_t>(options_.max_keyframes))
    map_->keyframes.pop_front();
  map_->rebuild();
  last_keyframe_pose_ = pose;
}

ScanMatchResult ScanMatcher::align(const LaserScan& scan, const Pose2D& initial_guess) const {
  validateInputs(scan, initial_guess);
  ScanMatchResult result;
  result.pose = initial_guess;
  if (map_->points.empty()) {
    result.status = ScanMatchStatus::NoReference;
    return result;
  }
  const ScanPoints sp = robotFramePoints(scan);
  const std::size_t usable = sp.points.size();
  if (usable < static_cast<std::size_t>(options_.min_correspondences)) {
    result.status = ScanMatchStatus::NotEnoughPoints;
    return result;
  }

  Eigen::Vector3d x(initial_guess.x_m, initial_guess.y_m, initial_guess.yaw_rad);
  double gate = options_.max_correspondence_distance_m;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  double sum_e2 = 0.0, scale_m = 1.0;
  std::size_t count = 0;
  bool converged = false, degenerate = false;
  Eigen::Matrix3d eigvecs = Eigen::Matrix3d::Identity();
  Eigen::Vector3d eigvals = Eigen::Vector3d::Zero();
  int iter = 0;
  for (iter = 1; iter <= options_.max_iterations; ++iter) {
    // Rotation2D's operator* rebuilds the matrix (a sin and a cos) for every point: build it
    // once (the same matrix, the same products).
    const Eigen::Matrix2d rot = Eigen::Rotation2Dd(x.z()).toRotationMatrix();
    const Eigen::Vector2d t(x.x(), x.y());
    H.setZero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    sum_e2 = 0.0;
    count = 0;
    double sum_range = 0.0;
    for (const Eigen::Vector2d& q : sp.points) {
      const Eigen::Vector2d rq = rot * q;
      const Eigen::Vector2d w = rq + t;
      const RefPoint* ref = map_->nearest(w, gate, options_.exhaustive_nearest);
      if (ref == nullptr) continue;
      const double e = ref->n.dot(w - ref->p);
      // d(w)/d(yaw) = perp(R q) = (-rq.y, rq.x).
      const Eigen::Vector3d J(ref->n.x(), ref->n.y(), ref->n.x() * -rq.y() + ref->n.y() * rq.x());
      H += J * J.transpose();
      g += J * e;
      sum_e2 += e * e;
      sum_range += rq.norm();
      ++count;
    }
    if (count < static_cast<std::size_t>(options_.min_correspondences)) break;
    // Heading scaled by the mean range makes the three directions commensurable (metres), so
    // one eigenvalue threshold per correspondence detects a corridor.
    scale_m = std::max(sum_range / static_cast<double>(count), 0.1);
    const Eigen::Vector3d d(1.0, 1.0, 1.0 / scale_m);
    const Eigen::Matrix3d Hs = d.asDiagonal() * H * d.asDiagonal();
    const Eigen::Vector3d gs = d.asDiagonal() * g;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(Hs / static_cast<double>(count));
    eigvecs = es.eigenvectors();
    eigvals = es.eigenvalues();
    // Solution remapping (Zhang et al., ICRA 2016): solve only in the observable subspace, so
    // an unobservable direction keeps the prediction instead of drifting on noise.
    Eigen::Vector3d step_s = Eigen::Vector3d::Zero();
    degenerate = false;
    for (int k = 0; k < 3; ++k) {
      if (eigvals(k) < options_.degeneracy_eigenvalue) {
        degenerate = true;
        continue;
      }
      const Eigen::Vector3d v = eigvecs.col(k);
      step_s -= v * (v.dot(gs) / (eigvals(k) * static_cast<double>(count)));
    }
    const Eigen::Vector3d step = d.asDiagonal() * step_s;
    x += step;
    x.z() = std::remainder(x.z(), 2.0 * M_PI);
    if (std::hypot(step.x(), step.y()) < options_.convergence_translation_m &&
        std::abs(step.z()) < options_.convergence_rotation_rad) {
      if (gate <= options_.final_correspondence_distance_m) {
        converged = true;
        break;
      }
      gate = options_.final_correspondence_distance_m;  // refine with the tight gate
    } else if (iter > options_.max_iterations / 2) {
      gate = std::max(options_.final_correspondence_distance_m, gate * 0.7);
    }
  }
  result.iterations = std::min(iter, options_.max_iterations);
  result.correspondences = count;
  result.inlier_ratio = static_cast<double>(count) / static_cast<double>(usable);
  if (count < static_cast<std::size_t>(options_.min_correspondences) ||
      result.inlier_ratio < options_.min_inlier_ratio) {
    result.status = ScanMatchStatus::NotEnoughPoints;
    return result;
  }
  const Pose2D found{x.x(), x.y(), x.z()};
  if (std::hypot(found.x_m - initial_guess.x_m, found.y_m - initial_guess.y_m) >
          options_.max_correction_translation_m ||
      std::abs(angleDiff(found.yaw_rad, initial_guess.yaw_rad)) >
          options_.max_correction_rotation_rad) {
    result.status = ScanMatchStatus::CorrectionTooLarge;
    return result;
  }
  result.pose = found;
  result.accepted = true;
  result.degenerate = degenerate;
  result.status = converged ? ScanMatchStatus::Converged : ScanMatchStatus::MaxIterations;
  result.rms_residual_m = std::sqrt(sum_e2 / static_cast<double>(count));
  // σ² floored at (5 mm)²: a noise-free synthetic scan must not claim a zero covariance.
  const double sigma2 =
      std::max(sum_e2 / std::max<double>(1.0, static_cast<double>(count) - 3.0), 0.005 * 0.005);
  Eigen::Matrix3d cov_s = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const double var = eigvals(k) < options_.degeneracy_eigenvalue
                           ? 1e6
                           : sigma2 / (eigvals(k) * static_cast<double>(count));
    cov_s += var * eigvecs.col(k) * eigvecs.col(k).transpose();
  }
  const Eigen::Vector3d d(1.0, 1.0, 1.0 / scale_m);
  const Eigen::Matrix3d cov = d.asDiagonal() * cov_s * d.asDiagonal();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) result.covariance[static_cast<std::size_t>(3 * r + c)] = cov(r, c);
  return result;
}

ScanMatchResult ScanMatcher::update(const LaserScan& scan, const Pose2D& odometry_pose) {
  validateInputs(scan, odometry_pose);
  const Pose2D prediction = compose(correction_, odometry_pose);
  if (!params_.scan_match) {
    ScanMatchResult r;
    r.pose = prediction;
    r.status = ScanMatchStatus::Disabled;
    return r;
  }
  const bool moved =
      std::hypot(prediction.x_m - last_keyframe_pose_.x_m,
                 prediction.y_m - last_keyframe_pose_.y_m) > options_.keyframe_translation_m ||
      std::abs(angleDiff(prediction.yaw_rad, last_keyframe_pose_.yaw_rad)) >
          options_.keyframe_rotation_rad;
  if (map_->keyframes.empty()) {
    ScanMatchResult r;
    r.pose = prediction;
    r.status = ScanMatchStatus::NoReference;
    if (robotFramePoints(scan).points.size() >=
        static_cast<std::size_t>(options_.min_correspondences)) {
      addKeyframe(scan, prediction);
    }
    return r;
  }
  if (last_match_odometry_ &&
      std::hypot(odometry_pose.x_m - last_match_odometry_->x_m,
                 odometry_pose.y_m - last_match_odometry_->y_m) < options_.match_translation_m &&
      std::abs(angleDiff(odometry_pose.yaw_rad, last_match_odometry_->yaw_rad)) <
          options_.match_rotation_rad) {
    ScanMatchResult r;
    r.pose = prediction;
    r.status = ScanMatchStatus::Skipped;
    return r;
  }
  last_match_odometry_ = odometry_pose;
  ScanMatchResult r = align(scan, prediction);
  if (r.accepted) {
    correction_ = compose(r.pose, inverse(odometry_pose));
    const bool kf_moved =
        std::hypot(r.pose.x_m - last_keyframe_pose_.x_m, r.pose.y_m - last_keyframe_pose_.y_m) >
            options_.keyframe_translation_m ||
        std::abs(angleDiff(r.pose.yaw_rad, last_keyframe_pose_.yaw_rad)) >
            options_.keyframe_rotation_rad;
    if (kf_moved) addKeyframe(scan, r.pose);
  } else if (r.status == ScanMatchStatus::NotEnoughPoints && moved &&
             robotFramePoints(scan).points.size() >=
                 static_cast<std::size_t>(options_.min_correspondences)) {
    // Plenty of returns but little overlap: the robot left the local map. Restart the local
    // map from the prediction rather than never matching again.
    addKeyframe(scan, prediction);
  }
  return r;
}

}  // namespace ctxsar::robot
