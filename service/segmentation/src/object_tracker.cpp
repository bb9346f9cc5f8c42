#include "object_tracker.h"

#include <algorithm>
#include <limits>
#include <numeric>

namespace sov::segmentation {
namespace {

constexpr float kMinTrackIou = 0.1f;
constexpr float kMinCrossKindIou = 0.3f;
constexpr float kReachGrowthPerMissedFrame = 0.2f;
constexpr float kMaxSpeedPerFrame_m = 0.3f;  // 4.5 m/s at 15 fps: faster is a wrong match

/// The axis-aligned box around `b` moved by T.
ObjectBox moved_box(const ObjectBox& b, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f c = R * (0.5f * (b.lo + b.hi)) + T.translation().cast<float>();
  const Eigen::Vector3f half = R.cwiseAbs() * (0.5f * (b.hi - b.lo));
  return {c - half, c + half};
}

Eigen::Vector3f centre_of(const ObjectBox& b) {
  return 0.5f * (b.lo + b.hi);
}
float volume_of(const ObjectBox& b) {
  return (b.hi - b.lo).cwiseMax(0.0f).prod();
}

/// The volume of the intersection of two boxes.
float intersection_volume(const ObjectBox& a, const ObjectBox& b) {
  return (a.hi.cwiseMin(b.hi) - a.lo.cwiseMax(b.lo)).cwiseMax(0.0f).prod();
}

}  // namespace

float box_corner_distance(const ObjectBox& a, const ObjectBox& b) {
  return 0.5f * ((a.lo - b.lo).norm() + (a.hi - b.hi).norm());
}

bool is_partial_view(const ObjectBox& part, const ObjectBox& whole, float max_volume_share) {
  const float v = volume_of(part);
  return v < max_volume_share * volume_of(whole) && 2.0f * intersection_volume(part, whole) >= v;
}

float box_iou_3d(const ObjectBox& a, const ObjectBox& b) {
  const Eigen::Vector3f lo = a.lo.cwiseMax(b.lo), hi = a.hi.cwiseMin(b.hi);
  if ((hi.array() <= lo.array()).any()) return 0.0f;
  const float inter = (hi - lo).prod();
  const float va = (a.hi - a.lo).prod(), vb = (b.hi - b.lo).prod();
  return inter / std::max(1e-9f, va + vb - inter);
}

bool ObjectTracker::seen_before(int id) const {
  return std::find(new_ids_.begin(), new_ids_.end(), id) == new_ids_.end();
}

std::vector<int> ObjectTracker::assign(const std::vector<TrackCandidate>& candidates,
                                       const Eigen::Isometry3d& T_curr_prev, IdAllocator& ids) {
  // Where the previous objects are now: moved by the camera's motion (kept for the velocity) and
  // by their own.
  std::vector<Eigen::Vector3f> moved_centre(tracks_.size());
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    Track& track = tracks_[t];
    track.box = moved_box(track.box, T_curr_prev);
    moved_centre[t] = 0.5f * (track.box.lo + track.box.hi);
    track.box.lo += track.velocity;
    track.box.hi += track.velocity;
  }
  // The 3-D IoU, but an object that keeps its box for its parts overlaps each part enough: a wall
  // coming back into view a strip at a time is that wall.
  const auto overlap = [&](const ObjectBox& b, const Track& track) {
    const float iou = box_iou_3d(b, track.box);
    return track.partial_views > 0 && is_partial_view(b, track.box, config_.track_partial_volume_share)
               ? std::max(iou, kMinTrackIou)
               : iou;
  };
  std::vector<int> out(candidates.size(), 0);
  std::vector<std::uint8_t> track_used(tracks_.size(), 0);
  std::vector<std::size_t> order(candidates.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return candidates[a].points > candidates[b].points; });
  // Each track's best match by geometry alone (most 3-D overlap, else the nearest centre).
  std::vector<int> geometric(tracks_.size(), -1);
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    float best_iou = kMinTrackIou, best_dist = std::numeric_limits<float>::max();
    const Eigen::Vector3f track_centre = 0.5f * (tracks_[t].box.lo + tracks_[t].box.hi);
    const float reach =
        config_.track_match_distance_m * (1.0f + kReachGrowthPerMissedFrame * tracks_[t].missed);
    bool by_overlap = false;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (candidates[k].wall != tracks_[t].wall) continue;
      const ObjectBox& b = candidates[k].box;
      const float iou = overlap(b, tracks_[t]);
      if (iou >= best_iou) {
        best_iou = iou;
        geometric[t] = static_cast<int>(k);
        by_overlap = true;
        continue;
      }
      if (by_overlap) continue;
      const float dist = box_corner_distance(b, tracks_[t].box);
      if ((centre_of(b) - track_centre).norm() < reach && dist < best_dist) {
        best_dist = dist;
        geometric[t] = static_cast<int>(k);
      }
    }
  }
  // 1. The labels the points carried, the regions with more points carrying theirs first; but a
  // region does not take an id that a larger region carrying no labels matches better by geometry
  // (the trail a person crossing leaves in the labels is smaller than the person, whose re-created
  // points carry none).
  const auto carries_labels = [&](const TrackCandidate& c) {
    return c.previous_id > 0 &&
           static_cast<float>(c.previous_votes) >=
               config_.id_vote * static_cast<float>(std::max(c.carried, c.previous_votes));
  };
  // Of the regions carrying an object's labels (a cluster that split), the one with most votes
  // takes its id; the one nearest the object's box when the object kept its box through a merge
  // (the branch that joined the trunk's top for two frames is the branch, not the trunk).
  std::vector<float> vote_rank(candidates.size(), 0.0f);
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    vote_rank[k] = static_cast<float>(candidates[k].previous_votes);
    for (const Track& track : tracks_) {
      if (track.id == candidates[k].previous_id && track.merged_views > 0)
        vote_rank[k] = -box_corner_distance(candidates[k].box, track.box);
    }
  }
  std::vector<std::size_t> by_votes = order;
  std::stable_sort(by_votes.begin(), by_votes.end(),
                   [&](std::size_t a, std::size_t b) { return vote_rank[a] > vote_rank[b]; });
  for (std::size_t k : by_votes) {
    const TrackCandidate& c = candidates[k];
    if (!carries_labels(c)) continue;
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      if (tracks_[t].id == c.previous_id && track_used[t] == 0) {
        const int g = geometric[t];
        if (g >= 0 && static_cast<std::size_t>(g) != k &&
            candidates[static_cast<std::size_t>(g)].points > c.points &&
            !carries_labels(candidates[static_cast<std::size_t>(g)])) {
          break;
        }
        track_used[t] = 1;
        out[k] = c.previous_id;
        break;
      }
    }
  }
  // 2. The previous objects by 3-D overlap, else by the nearest centre.
  for (std::size_t k : order) {
    if (out[k] != 0) continue;
    const ObjectBox& b = candidates[k].box;
    const Eigen::Vector3f centre = 0.5f * (b.lo + b.hi);
    int best = -1;
    float best_iou = kMinTrackIou, best_dist = std::numeric_limits<float>::max();
    bool by_overlap = false;
    for (std::size_t t = 0; t < tracks_.size(); ++t) {
      if (track_used[t] != 0) continue;
      const float iou = overlap(b, tracks_[t]);
      // The other kind only by a large overlap: an object whose class flips (two people side by
      // side, merged, fit a plane like a wall) is still the same object.
      if (tracks_[t].wall != candidates[k].wall) {
        if (iou >= kMinCrossKindIou && iou >= best_iou)
          best_iou = iou, best = static_cast<int>(t), by_overlap = true;
        continue;
      }
      if (iou >= best_iou) {
        best_iou = iou;
        best = static_cast<int>(t);
        by_overlap = true;
        continue;
      }
      if (by_overlap) continue;
      const float dist = box_corner_distance(b, tracks_[t].box);
      // The longer unseen, the less certain where it is.
      const float reach =
          config_.track_match_distance_m * (1.0f + kReachGrowthPerMissedFrame * tracks_[t].missed);
      if ((centre - centre_of(tracks_[t].box)).norm() < reach && dist < best_dist) {
        best_dist = dist;
        best = static_cast<int>(t);
      }
    }
    if (best >= 0) {
      track_used[static_cast<std::size_t>(best)] = 1;
      out[k] = tracks_[static_cast<std::size_t>(best)].id;
    }
  }
  // 3. New ids; then this frame's objects, with the recently missed ones kept for a while.
  new_ids_.clear();
  std::vector<Track> next;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    Track track;
    track.id = out[k];
    track.box = candidates[k].box;
    track.wall = candidates[k].wall;
    if (out[k] == 0) {
      track.id = out[k] = ids.next();
      new_ids_.push_back(track.id);
    } else {
      for (std::size_t t = 0; t < tracks_.size(); ++t) {
        if (tracks_[t].id != out[k]) continue;
        // A part of the object (the legs of a person walking behind another, a fragment left when
        // a merged cluster splits) keeps the object's own box and motion for a while: its box
        // would put the object where it is not, and its centre's step is no motion.
        const Track& prev = tracks_[t];
        const bool may_keep_box = prev.partial_views + prev.merged_views < config_.track_max_partial_frames;
        // Likewise an object seen whole for a few frames that merged with a neighbour (the region
        // holds it as a part) keeps its box, for the region's split.
        const float share = config_.track_partial_volume_share;
        const bool merge = may_keep_box && prev.whole_views >= config_.track_min_whole_frames &&
                           is_partial_view(prev.box, candidates[k].box, share);
        const bool part = may_keep_box && !merge && is_partial_view(candidates[k].box, prev.box, share);
        if (merge || part) {
          track.box = prev.box;
          track.velocity = prev.velocity;
          track.whole_views = prev.whole_views;
          track.merged_views = merge ? prev.merged_views + 1 : 0;
          track.partial_views = part ? prev.partial_views + 1 : 0;
        } else {
          track.whole_views = prev.whole_views + 1;
        }
        if (track.partial_views + track.merged_views == 0 && prev.missed == 0) {
          const Eigen::Vector3f step = centre_of(track.box) - moved_centre[t];
          track.velocity = 0.5f * (tracks_[t].velocity + step);
          if (track.velocity.norm() > kMaxSpeedPerFrame_m)
            track.velocity *= kMaxSpeedPerFrame_m / track.velocity.norm();
        }
        break;
      }
    }
    next.push_back(track);
  }
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    if (track_used[t] == 0 && tracks_[t].missed < config_.track_max_missed_frames) {
      Track kept = tracks_[t];
      ++kept.missed;
      next.push_back(kept);
    }
  }
  tracks_ = std::move(next);
  return out;
}

}  // namespace sov::segmentation
