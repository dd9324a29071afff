#pragma once
/// @file
/// How likely a photo of a victim is to show it to the human operator (DESIGN §4, paper §5.2:
/// "the photo did not allow any detection, because the victim was occluded or elevated over the
/// ground"). Pure function of the geometry; docs/simulation.md gives the formula and the
/// rationale of every constant.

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

/// Success probability of one photo given everything photographed of the victim so far.
/// Immutable; thread-safe.
///
///   p = max_success · p_res(d) · p_elev(z, d) · (1 − occlusion^k)
///   p_res(d)     = 1 / (1 + (d / half_resolution_range_m)^resolution_exponent)
///   angle        = atan2(z − camera_height_m, d)   (how far above the camera's axis it is)
///   p_elev       = 1 if |angle| <= vertical_half_fov_rad,
///                  else exp(−(|angle| − vertical_half_fov_rad) / elevation_falloff_rad)
///
/// with d the horizontal distance (m), z the victim's height above the ground (m), k >= 1 the
/// number of distinct viewpoints (this photo included): each viewpoint is occluded
/// independently with probability `occlusion`, and the operator looks at all the photos.
class PhotoModel {
 public:
  /// Throws ctxsar::LogicError naming the first option that is not finite or out of range.
  explicit PhotoModel(PhotoModelOptions options = {});

  /// In [0, 1]. occlusion is clamped to [0, 1], distance_m to >= 0, distinct_viewpoints to >= 1.
  double successProbability(double occlusion, double victim_z_m, double distance_m,
                            int distinct_viewpoints) const;

  const PhotoModelOptions& options() const { return options_; }

 private:
  PhotoModelOptions options_;
};

}  // namespace ctxsar::sim
