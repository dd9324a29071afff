#pragma once
/// @file
/// How likely a photo of a victim is to show it to the human operator (DESIGN §4, paper §5.2:
/// "the photo did not allow any detection, because the victim was occluded or elevated over the
/// ground"). docs/simulation.md gives the model and the rationale of every constant.

#include <vector>

namespace ctxsar::sim {

/// Constants of the photo model. Validated by PhotoModel's constructor.
struct PhotoModelOptions {
  double max_success = 0.95;     ///< best case (visible, in frame, close): a blurred shot remains
  double camera_height_m = 0.5;  ///< camera above the ground the robot stands on
  double vertical_half_fov_rad = 0.35;  ///< half the camera's vertical field of view (~20 deg)
  /// Beyond the field of view, success falls as exp(-excess / this) (the victim leaves the frame).
  double elevation_falloff_rad = 0.08;
  double half_resolution_range_m = 7.0;  ///< distance at which resolution halves success
  double resolution_exponent = 4.0;      ///< sharpness of the resolution fall-off
};

/// The chance that photos show a victim to the operator. Immutable; thread-safe.
///
/// Two things must hold for a photo to show a victim:
///  - its **viewpoint sees past the occlusion**: each distinct viewpoint of a victim is drawn once,
///    and for good, with chance 1 − occlusion (the rubble in the way does not move between shots);
///  - the **shot** itself works, with chance q = shotProbability(z, d):
///
///   q        = max_success · p_res(d) · p_elev(z, d)
///   p_res(d) = 1 / (1 + (d / half_resolution_range_m)^resolution_exponent)
///   angle    = atan2(z − camera_height_m, d)   (how far above the camera's axis it is)
///   p_elev   = 1 if |angle| <= vertical_half_fov_rad,
///              else exp(−(|angle| − vertical_half_fov_rad) / elevation_falloff_rad)
///
/// with d the horizontal distance (m) and z the victim's height above the ground (m). So one shot
/// from each of k distinct viewpoints at equal q photographs the victim with chance
/// expectedSuccess(q, o, k) = 1 − (1 − q(1 − o))^k; a repeated viewpoint gives a new chance only
/// at q, never past the occlusion (VictimPhotos draws exactly this).
class PhotoModel {
 public:
  /// Throws ctxsar::LogicError naming the first option that is not finite or out of range.
  explicit PhotoModel(PhotoModelOptions options = {});

  /// q in [0, 1]: resolution, elevation and framing of one shot. distance_m is clamped to >= 0;
  /// a non-finite argument gives 0.
  double shotProbability(double victim_z_m, double distance_m) const;

  /// 1 − (1 − q(1 − occlusion))^k: the chance that one shot from each of k distinct viewpoints,
  /// each at shot chance q, shows the victim. occlusion and q are clamped to [0, 1], k to >= 0.
  static double expectedSuccess(double q, double occlusion, int distinct_viewpoints);

  const PhotoModelOptions& options() const { return options_; }

 private:
  PhotoModelOptions options_;
};

/// One shot's outcome (VictimPhotos::shoot).
struct PhotoShot {
  bool shows_victim = false;
  /// The chance this shot had: q where its viewpoint sees past the occlusion, else 0.
  double probability = 0.0;
  int distinct_viewpoints = 0;  ///< of this target so far, this shot's included
  bool new_viewpoint = false;   ///< this shot opened a viewpoint
};

/// The viewpoints a target has been photographed from, each with its once-and-for-all draw of
/// whether it sees past the occlusion. A value type, one per target; not thread-safe.
class VictimPhotos {
 public:
  /// A shot from `bearing_rad` (target to camera) at shot chance q of a target with `occlusion`.
  /// A bearing within `separation_rad` of earlier viewpoints is the nearest of them again; otherwise
  /// a new viewpoint is opened and draws, once, whether it sees past the occlusion (chance
  /// 1 − occlusion). The shot then succeeds with chance q if its viewpoint sees past. Draws
  /// `u01()` (uniform in [0, 1)) once for a new viewpoint, then once for the shot.
  template <class Uniform01>
  PhotoShot shoot(double bearing_rad, double q, double occlusion, double separation_rad,
                  Uniform01&& u01) {
    PhotoShot r;
    const Viewpoint* at = nullptr;  // the nearest earlier viewpoint within separation_rad
    double nearest = separation_rad;
    for (const auto& v : views_) {
      const double a = angleBetween(v.bearing_rad, bearing_rad);
      if (a < nearest) nearest = a, at = &v;
    }
    if (!at) {
      const bool clear = u01() >= occlusion;
      views_.push_back({bearing_rad, clear});
      at = &views_.back();
      r.new_viewpoint = true;
    }
    r.distinct_viewpoints = static_cast<int>(views_.size());
    r.probability = at->sees_past_occlusion ? q : 0.0;
    r.shows_victim = u01() < r.probability;
    return r;
  }

  int distinctViewpoints() const { return static_cast<int>(views_.size()); }

 private:
  struct Viewpoint {
    double bearing_rad;
    bool sees_past_occlusion;
  };
  /// |a − b| wrapped to [0, π].
  static double angleBetween(double a, double b);
  std::vector<Viewpoint> views_;
};

}  // namespace ctxsar::sim
