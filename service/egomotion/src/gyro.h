#pragma once
// Internal: gyro integration between two frame times.

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "sov/common/time.h"
#include "sov/recording/recording.h"

namespace sov::egomotion::detail {

/// Rotation R_prev_curr of the IMU frame from t_prev to t_curr (columns: the current frame's axes
/// in the previous frame), bias removed. `before` is the last sample at or before t_prev, when
/// known; `samples` are those in (t_prev, t_curr], in time order. Between samples the rate is the
/// mean of the two neighbours (trapezoid); beyond the last sample it is held. nullopt when there
/// is no sample to integrate or the samples leave a gap longer than `max_gap_ns`.
std::optional<Eigen::Matrix3d> integrate_gyro(const std::optional<recording::ImuSample>& before,
                                              const std::vector<recording::ImuSample>& samples,
                                              TimestampNs t_prev, TimestampNs t_curr,
                                              const Eigen::Vector3d& bias, TimestampNs max_gap_ns);

/// exp of a rotation vector (rad).
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w);
/// log of a rotation matrix: the rotation vector (rad).
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);

}  // namespace sov::egomotion::detail
