#pragma once
// \brief Parameters of the scene segmentation (the paper's section 3.3; its values are the
// defaults where it gives them).

#include "sov/scene/volume_of_interest.h"

namespace sov::segmentation {

/// \brief The volume of interest in the heading frame at the camera's foot point: the one the
/// simulator's ground truth and the evaluation use (5 m ahead by default, 10 m the other common
/// setting).
using SceneVolume = scene::VolumeOfInterest;

struct GroundConfig {
  /// Points within this of the plane are ground (the paper: 0.15 m).
  float inlier_m = 0.15f;
  /// Ground grows over superpixels with at least this share of ground points (the paper: 50 %),
  /// counting the points that were ground in the previous frame too.
  float superpixel_vote = 0.5f;
  /// ... but only to points within this of the plane: the growth catches uneven and sloping ground,
  /// never the foot of a pole that shares a superpixel with the pavement.
  float grow_max_m = 0.30f;
  /// The label image's ground is narrower than inlier_m: a point (or pixel) is painted ground when
  /// it lies at most label_above_m above the plane and label_below_m below it, each widened by the
  /// height error of label_above_px (label_below_px) of disparity at its range, camera height * z /
  /// (f * baseline) a pixel (1.5 cm a metre at 1280 px, four times that at 320 px). The 15 cm band
  /// paints the foot of every box, pole and wall and the floor of a kerb's road or a shallow
  /// pothole as ground (the points in it still stay out of the obstacles). On seed 11 the ground's
  /// own pixels lie within +-5 cm of the fitted plane at 2-4 m, the objects' feet spread evenly
  /// over 5-30 cm above it.
  float label_above_m = 0.03f, label_above_px = 1.0f;
  float label_below_m = 0.08f, label_below_px = 1.3f;
  /// The feet of standing obstacles (object_feet.h): below a column's lowest obstacle pixel the
  /// vertical face goes on down at its disparity (the median of its last feet_face_rows) to its
  /// contact with the plane. Those pixels are the object's when the face at its lowest pixel is at
  /// most feet_max_height_m above the plane (its points start 0.15 m up,
  /// ObstacleConfig::min_height_m; the fused model's 2x2 blocks and a stereo dip at a wall's foot
  /// leave it up to 0.24 m on the dev seeds) and at least feet_min_share of them with a disparity
  /// are within feet_tolerance_px of the face's (the disparity's noise, about a pixel: a foot
  /// walk that stopped at 0.4 px left 0.25-0.47 M pixels of the dev runs' feet ground). The
  /// ground seen under an object that does not reach the ground has the plane's disparity, more
  /// than a pixel under the face's but in the last rows above the contact.
  int feet_face_rows = 8;
  float feet_max_height_m = 0.30f;
  float feet_tolerance_px = 1.0f;
  float feet_min_share = 0.5f;
  /// A superpixel is a lower surface, no ground, when at least lower_surface_share of its points
  /// (the fused model's) lie more than lower_surface_m below the plane (their median does): a
  /// kerb's road 12-16 cm down, the floor of a shallow pothole. Their pixels are within the label
  /// band far ahead (16 cm below at 4 m) and their points within inlier_m, so pixel by pixel they
  /// are ground; a superpixel's median is not (on dev seed 32 of street the road's pixels lie a
  /// median 6.5-8 cm under the fitted plane at 2-5 m, the ground's -0.5 to +1 cm, 10 % of them
  /// 3-4 cm under it). The fused points, not the current disparity: one frame's disparity has
  /// patches of ground 5-15 cm low, which the model's points, confirmed over frames, do not have
  /// (with the disparity, boxes_and_poles s31 lost 0.7 % of its ground IoU).
  float lower_surface_m = 0.05f;
  float lower_surface_share = 0.5f;
  /// ... counting only points of at least this confidence (frames tracked: the fusion's
  /// min_confidence): in the cold start the points are one frame's disparity, and its noise put a
  /// fifth of the ground of the first frames of dev seed 32 of people_crossing under the margin.
  float lower_surface_min_confidence = 5.0f;
  /// Every this-th pixel in both directions feeds the V-disparity histogram.
  int histogram_step = 4;
  /// Bin size of the V-disparity's disparity axis (px at input resolution).
  float disparity_bin_px = 0.5f;
  /// Camera heights searched (m).
  float min_height_m = 0.5f, max_height_m = 2.5f;
  /// The plane of a frame is accepted when it moved from the prediction (the last plane moved by
  /// the camera's motion) by at most these; otherwise the prediction is kept.
  float max_height_change_m = 0.10f;
  float max_angle_change_deg = 5.0f;
  /// With the IMU: a plane further than this from level (the gravity direction) is no ground to
  /// walk on (a 10 deg ramp is steep).
  float max_gravity_angle_deg = 10.0f;
  /// Frames the prediction may stand in for a missing or rejected measurement.
  int max_predicted_frames = 15;
  /// A fit needs this many pixels within inlier_m of it.
  int min_inliers = 300;
  /// Complementary filter of the gravity direction: the accelerometer's weight is dt / this (s).
  float gravity_time_constant_s = 1.0f;
};

struct NegativeConfig {
  /// Ground falling away more than this below the plane is a negative obstacle (the paper: 0.20 m).
  float below_m = 0.20f;
  /// Bird's-eye grid cell (m) of the candidate map on the ground plane.
  float cell_m = 0.10f;
  /// A candidate cell needs this many pixels (of the subsampled grid) below the plane.
  int min_cell_pixels = 2;
  /// ... and at least this share of its deep and ground samples deep (negative_obstacles.h).
  float min_deep_share = 0.5f;
  /// A candidate region needs this many cells.
  int min_region_cells = 3;
  /// A hole seen from range shows only the top of its far wall: the line of sight over its near
  /// rim meets the far wall length * camera height / range down (a 0.5 m hole 4-5 m ahead from
  /// 1.6 m: 0.20-0.16 m). Beyond the range where a hole possible_hole_width_m long shows below_m
  /// (possible_from_m: 4 m from 1.6 m), ground more than possible_below_m under the plane is a
  /// possible hole: tracked like a deep one, but reported only once it is seen deep (as the
  /// wearer nears it), with the frames it was possible in counting towards its confirmation, and
  /// a free-space blocker before (tentative_blockers). possible_below_m is below_m less about
  /// twice the error of a ground point's height there: a 0.25 px disparity error is 5 cm of depth
  /// at 4.5 m (z^2 / (f b), f b = 105 px m), 2 cm of height along the ray; the plane's angle error
  /// (0.2-0.8 deg mean on the development seeds) 2-6 cm more. The development seeds' 0.5-0.6 m
  /// holes 4.3-5 m ahead read 0.13-0.20 m down.
  float possible_below_m = 0.12f;
  /// The shortest hole (along the line of sight) the range rules are for: a foot's length and
  /// more (potholes, missing covers). Beyond possible_from_m a sample is also deep when it lies
  /// more than this * camera height / range under the plane (deep_below_m): all such a hole shows.
  float possible_hole_width_m = 0.5f;
  /// Frames a candidate must be seen deep in (nearer than possible_from_m) before it is reported;
  /// or seen in as many frames in a row, deep in two of them; or in confirm_run_frames in a row,
  /// deep for its range in one of them (negative_obstacles.cpp) ...
  int confirm_frames = 3;
  /// The development seeds' 0.5-0.6 m holes approached from 5 m were possible in 6-11 frames in a
  /// row before they were first deep; stereo flicker 4.5-5 m ahead beside boxes (seed 31 of
  /// boxes_and_poles) ran 3-4 frames with one of them deep.
  int confirm_run_frames = 6;
  /// ... with gaps of at most this many frames between them: a hole seen at the edge of the image
  /// or only just deeper than below_m flickers in and out of the candidates; a stereo outlier does
  /// not come back at the same place. A 0.6 m hole 4-4.5 m ahead shows its far wall down to only
  /// about 0.23 m under the plane (the line of sight over its near rim), and was a candidate in 7
  /// of 12 frames with gaps of up to two on development seed 31.
  int max_confirm_gap_frames = 2;
  /// Frames a reported negative obstacle may go unseen before it is dropped. Meanwhile it is
  /// still reported where the camera's motion moved it.
  int max_missed_frames = 3;
  /// A reported hazard unseen while less than this share of its points projects into the image
  /// is leaving the view (a hole passing under the image's bottom edge as the wearer nears it,
  /// still listed while part of it is seen): it stays reported, and a free-space blocker when
  /// wholly out of view, for up to max_leaving_frames frames.
  float leaving_view_share = 0.5f;
  int max_leaving_frames = 60;
  /// A hazard's points that left the image are kept while they are less than this behind the
  /// foot point: a corridor turned to the side starts beside them.
  float keep_behind_m = 1.0f;
  /// Candidates of two frames are the same when their ground-plane boxes, moved by the camera's
  /// motion, are nearer than this (m).
  float match_distance_m = 0.4f;
  int pixel_step = 4;  ///< every this-th pixel in both directions
  /// A confirmed hazard's image box and label pixels also take the pixels of its cells (and their
  /// neighbours) that are more than this below the plane: the upper part of a pit's walls.
  float extent_below_m = 0.05f;
  /// A candidate region grows by up to this many cells over the cells next to it whose samples
  /// mostly lie between extent_below_m and below_m under the plane (negative_obstacles.cpp).
  int grow_cells = 3;
  /// A pixel under the plane counts only when no sampled pixel within occluder_margin_px of it (a
  /// square, in the image) stands more than occluder_height_m above the plane: stereo matching
  /// spreads disparity across an obstacle's edge, and the ground just behind it is hidden. On the
  /// development seeds 31-33 the false holes 3-5 m ahead beside boxes, walls and a sign had 30-100 %
  /// of their deep pixels within 24 px of such a pixel, the true holes, drop-offs and stairs none.
  int occluder_margin_px = 24;
  float occluder_height_m = 0.15f;
  /// A pixel counts only when its match in the right image (u - disparity) is at least this far
  /// inside it: nearer the border the match is made against the padded border (a guess), and the
  /// bottom-left corner of the ground then falls away by 0.2-0.4 m in a few frames of a walk.
  float min_match_column_px = 16.0f;
};

struct ObstacleConfig {
  /// Points up to this above the ground are left out of the U-disparity (the ground's tolerance).
  float min_height_m = 0.15f;
  /// U-disparity: image columns per bin, and disparity bin size (px at input resolution).
  int columns_per_bin = 4;
  float disparity_bin_px = 1.0f;
  /// A U-disparity cell with fewer points is empty.
  int min_cell_points = 2;
  /// Morphology on the occupancy (square kernel sizes, cells).
  int dilate = 3, erode = 3;
  /// Regions are merged when their 3-D boxes are nearer than merge_gap_m + merge_gap_per_m * z in
  /// every direction (the paper's deliberate under-segmentation: a far cluster is one obstacle).
  float merge_gap_m = 0.10f;
  float merge_gap_per_m = 0.06f;
  /// Each superpixel takes the dominant id of its obstacle points (the paper's refinement).
  bool superpixel_refine = true;
  /// An object needs this many points.
  int min_points = 40;
  /// ... and fills at least this share of its image box with them (each point the fused model's
  /// 2x2 block): a surface seen is dense where it is, while a few scattered points that a merge,
  /// a wall's depth fringe or a streak joined span a large box with next to nothing in it (on the
  /// dev seeds 31-33, 20 false obstacles and walls filled under 0.03 of their box, a median 0.01,
  /// no true one under 0.04; true objects a median 0.6). head_height_min_fill is the hanging
  /// objects' stricter bar.
  float min_fill = 0.03f;
  /// An object at the VOI's far bound is out of it when more than this share of its surface's
  /// points lie past the bound (obstacles.h, mostly_past_far_bound): the points are selected one
  /// by one, so the stereo depth noise of a surface just beyond 5 m leaves a fringe of it inside
  /// (on the dev seeds 31-33, 61 of the 330 false obstacles: boxes and poles 5.0-5.3 m ahead seen
  /// 4.9-5.0 m ahead). Half: the surface's median depth decides.
  float far_bound_max_share = 0.5f;
  /// Centre and size from the points' extent between these percentiles (a stray point does not
  /// inflate the box); distance from the nearest points at this percentile.
  float extent_percentile = 0.01f;
  float distance_percentile = 0.02f;
  /// A standing obstacle's image box (one not merged from several regions) ends at its first and
  /// last 2 px column (the fused model's
  /// block) holding at least this share of the points of its box_column_reference-quantile column:
  /// stereo fattening leaves a halo of points at a pole's depth beside it, dense next to it and
  /// thinning out over some tens of pixels against a far background, which the points' 1 %
  /// percentiles keep (a 20 px pole 4.6 m ahead on development seed 32 of cluttered had its
  /// box 95 px wide: halo columns of 2-160 points beside its own of 190-340). The quantile, not
  /// the maximum, so a few columns doubled by a feature on the object do not set the bar.
  float box_min_column_share = 0.3f;
  float box_column_reference = 0.9f;
  /// Lower edge above the ground at which a white cane passes under an object.
  float head_height_lower_m = 0.9f;
  /// A hanging region joins a standing one under it (region_merge.h) only when it sits on it:
  /// their vertical gap under this (m; a head on its torso, a neck's few centimetres), not the
  /// general merge gap (0.28 m at 3 m), which joins a sign to the crate or bin under it with free
  /// air between them and loses the sign as a head-height object (alone, on the dev seeds 31-33:
  /// one head-height object-frame more on head_height 33; the signs over crates of cluttered 31
  /// and street 31 were joined to them in the U-disparity, u_disparity.h).
  float head_height_sit_gap_m = 0.10f;
  /// A head-height object covers at least this share of its image box with its points (each the
  /// fused model's 2x2 block): a sign or a branch is a surface seen whole; the sparse halo of
  /// stereo fattening beside a pole or a person's head, hanging in the air, is not (on seed 11
  /// true head-height detections fill a median 0.57 of their box, 90 % over 0.32; the false ones a
  /// median 0.11).
  float head_height_min_fill = 0.2f;
  /// ... and is at least this tall as it is seen (its image box's rows at its depth; not its
  /// camera-frame y extent, which a deep object under a pitched head inflates): stereo leaves
  /// streaks a few rows tall along the horizon and the edge of the sky, hanging in the air (on the
  /// dev seeds 31 and 32, 35 of 197 false head-height detections were under 0.06 m by the y
  /// extent, no true one under 0.09 m; on seeds 31-33 with the rows trimmed, 35 of 271 false ones
  /// were seen under 0.06 m tall, no true one under 0.067 m).
  float head_height_min_height_m = 0.06f;
  /// ... and at least this wide as it is seen (its image box's columns at its depth), unless its
  /// box reaches the image's left or right side (cut by it, it is seen narrower than it is): the
  /// dense core of a small blob of stereo noise hanging near a person or a trunk is a few
  /// centimetres wide (on the dev seeds 31-33, 43 of 260 false head-height detections were seen
  /// under 0.10 m wide away from the image's sides, no true one; the 3 true ones that narrow were
  /// cut by a side, under 1.4 m away).
  float head_height_min_width_m = 0.10f;
  /// A hanging region's first and last image rows go while they fill less than
  /// head_height_min_fill of its width, each row's fill taken over this many of the fused
  /// model's block rows (2 px) around it: stereo leaves a sparse halo at a branch's depth under
  /// it where the background is far, and a thin branch far away leaves single rows with holes.
  int head_height_fill_rows = 3;
  /// A wall: its best-fit plane within this of vertical, at least this wide and this tall.
  float wall_max_tilt_deg = 20.0f;
  float wall_min_width_m = 1.5f;
  float wall_min_height_m = 1.0f;
  /// ... and flat: the points' RMS distance to that plane at most this (a cluster is no wall).
  float wall_max_thickness_m = 0.15f;
  /// ... and seen across the line of sight over at least this (its ends' separation across the
  /// mean viewing ray, m): stereo noise smears a pole's depth along its ray into a "wall".
  float wall_min_view_width_m = 0.3f;
  /// Points within this of a wall's plane are the wall's (wall_planes.h): the strip of a box
  /// standing against it goes with the wall.
  float wall_inlier_m = 0.10f;
  /// A wall is opaque: a point behind a wall's plane where the camera sees the wall (its viewing
  /// ray crosses the wall where it stands at least as high as the point) and less
  /// than this beyond the plane is stereo's depth noise of the wall, no object's (nor a second
  /// wall's); 0 turns the rule off. A wall seen across the view at 2-4 m in one frame's disparity (the cold
  /// start) has a fringe of its points 0.1-0.8 m behind its plane, outside wall_inlier_m, which became an
  /// obstacle inside the wall (on the dev seeds 31-33 of main, 24 of the 73 false obstacles of the
  /// first four frames: a median 0.32-0.36 m behind, 90 % under 0.84 m).
  float wall_occluded_depth_m = 1.0f;
  /// A wall plane that reaches the image's left or right side (a point within wall_cut_side_px
  /// of it) is cut by it and goes on out of view: the wall beside the path, seen from its near
  /// end at the image's side to where a box before it or its end hides it, shows 1.0-1.2 m of
  /// full-height slices (wall_shoreline, street, stairs_down on the dev seeds: 37 of 56 walls
  /// classed obstacle). Such a one needs only wall_cut_min_width_m of adjacent slices (one
  /// surface, not two trunks a gap apart on one line) at least wall_cut_min_height_m tall: taller
  /// than a box or a bin (at most 1.2 m) can be. Only where the image cuts the run's end nearer the
  /// camera: a face across the path that leaves the image far off is no wall going on out of view.
  int wall_cut_side_px = 16;
  float wall_cut_min_width_m = 0.8f;
  float wall_cut_min_height_m = 1.5f;
  /// An object (object_properties.h) is such a cut wall also where an end of its run of tall
  /// slices lies within this of the VOI's side or far end: the wall beside the path 2.6-3.0 m to
  /// the side (people_crossing, wall_shoreline) is in the VOI only where the heading brings it
  /// within its 2.5 m half width, a strip 0.8-1.0 m long 4-5 m ahead (9 of the 38 GT walls not
  /// classed wall on the dev seeds 31-33 of main, all detected one-to-one as obstacles).
  float wall_view_margin_m = 0.2f;
  /// ... its tall slices each holding at least this share of the points of its fullest one: a
  /// wall's strip 4-5 m ahead is about evenly dense along it, the stereo halo at a trunk's depth
  /// beside it is tall but sparse (trees 3.5-3.7 m ahead on dev seed 32 of head_height were
  /// "walls" with their halo counted).
  float wall_cut_min_slice_share = 0.3f;
  /// A cut wall within wall_cut_apart_deg of the direction of a wall found before it and its
  /// middle within wall_cut_apart_m of that wall's line is that wall (the near strip its line
  /// missed, stereo's depth smear behind it: stairs_down seed 31 had two such false walls).
  float wall_cut_apart_deg = 15.0f;
  float wall_cut_apart_m = 0.5f;
  /// Dynamic when at least this share of the object's points are dynamic.
  float dynamic_share = 0.3f;
  /// A head-height object with more than this share of dynamic points is none: nothing hangs in
  /// the air and moves (what moves is people and what they carry, standing on the ground; a head
  /// sits on its torso, region_merge.h). Such a region is the fusion's re-created points of
  /// something else: a fragment of a person passing near the image's side, the noise of points
  /// made anew each frame (on the dev seeds 31-33, 53 of 54 such head-height detections were
  /// false). Not dynamic_share: a branch entering the view at the image's side is 30 % dynamic
  /// for a few frames (points made anew there).
  float hanging_max_dynamic_share = 0.5f;
  /// A hanging object of unconfirmed points (more than half of them static with a confidence, the
  /// frames the fusion tracked them, under this: one frame's disparity, the cold start's) is
  /// reported only from the second frame its track is seen in: the fused model confirms a point
  /// over frames, one frame's disparity has streaks and blobs of mismatches hanging in the air
  /// (on the dev seeds 31-33 of main, 38 of the 54 head-height detections of the first four
  /// frames were false; 26 of them, and 3 true ones, had no track in the frame before).
  float unconfirmed_confidence = 2.0f;
  /// An object keeps the previous id most of its points had when at least this share of its
  /// points that were in the previous frame's label image had it (a person's points are mostly
  /// re-created every frame: they carry no label and do not count).
  float id_vote = 0.3f;
  /// Otherwise it takes the id of a previous object (moved by the camera's motion) whose 3-D box
  /// overlaps its box or whose centre is within this (m; a fifth more for every frame it went
  /// unseen): the dynamic points of people are re-created every frame and carry no previous label.
  float track_match_distance_m = 0.5f;
  /// Frames an object may go undetected and still give its id back when it is found again.
  int track_max_missed_frames = 8;
  /// A region that takes an object's id but whose 3-D box is less than this share of the object's
  /// (moved) box and lies mostly inside it is a part of it: the legs of a person passing behind
  /// another, a fragment left when a merged cluster splits. The object keeps its own box and motion
  /// (for the geometric match of the next frames) for up to track_max_partial_frames frames in a
  /// row; after that the part is what there is of it.
  /// (On development seed 31 of people_crossing the legs of the one behind, 0.55 x 0.24 x 0.60 m,
  /// were 0.22 of its box.)
  float track_partial_volume_share = 0.33f;
  int track_max_partial_frames = 8;
  /// Likewise an object seen whole in at least track_min_whole_frames frames that merges with a
  /// neighbour into a region holding it as such a part keeps its box (for up to
  /// track_max_partial_frames frames), and when the region splits the part nearest that box takes
  /// its id: a branch that joined the top of its trunk. (Not a track of one frame: a fragment's box.)
  int track_min_whole_frames = 2;
};

struct FreeSpaceConfig {
  float min_width_m = 0.9f;  ///< a standard door opening (the paper)
  float max_azimuth_deg = 40.0f;
  float azimuth_step_deg = 1.0f;
  float max_width_m = 5.0f;
  /// Among corridors at most this shallower than the deepest, the one nearest the heading wins ...
  float depth_tolerance_m = 0.25f;
  /// ... of those that stay as deep with this much more room on either side, when any does (the
  /// edge of an obstacle's points is some centimetres off its surface, and the answer moves by
  /// azimuth steps: one is 8.7 cm at the VOI's 5 m. With 0.05 m, 1 deg short of the truth's, 7 cm
  /// at 4 m, sent the corridor into the tips of branches on development seed 31 of head_height).
  float clearance_m = 0.10f;
  /// A blocker is anything this high above the ground or more (up to the VOI's top).
  float min_blocker_height_m = 0.15f;
  /// The theta-disparity map around the foot point: azimuth bins (deg) and range bins (m).
  float theta_bin_deg = 1.0f;
  float range_bin_m = 0.10f;
  /// A map cell with points blocks when the obstacle surface its points and its 3x3 neighbours'
  /// stand for is at least this (m^2): each point weighs its footprint (z * model_pixel_px / f)^2,
  /// so the threshold means the same at any range (a lone stereo outlier far away weighs as little
  /// as one near). The fused set holds only the confident points, about 40 % of one per 2x2 block
  /// on a thin branch 3.7 m ahead: 0.002 is about a 7 x 7 cm patch of it.
  float min_cell_area_m2 = 0.002f;
  /// A corridor keeps this clear of a negative obstacle's crossing points on every side (its start
  /// too): a hole's
  /// rim is where the ground ends, and a hazard tracked out of view by the camera's motion drifts
  /// by some centimetres.
  float negative_margin_m = 0.10f;
  /// Input pixels a point of the segmentation set stands for along each axis (the fused model
  /// holds one point per 2x2 block).
  float model_pixel_px = 2.0f;
  /// Obstacle points out of view are remembered, moved by the camera's motion, for at most this
  /// many frames (2 s at 15 fps: a box passing under the image's bottom edge 2 m ahead reaches
  /// the foot point in about that) while less than keep_behind_m behind the foot point.
  int memory_frames = 30;
  float keep_behind_m = 0.5f;
  /// Only static points of at least this confidence (frames tracked by the fusion: its
  /// min_confidence) are remembered: the cold start's points, one frame's disparity, are not
  /// (a mismatch at the image's bottom edge in the first frame of held-out seed 101 of
  /// wall_shoreline and stairs_down, remembered, blocked the path for 20 frames as it neared).
  float memory_min_confidence = 5.0f;
};

struct SegmentationConfig {
  SceneVolume voi;
  GroundConfig ground;
  NegativeConfig negative;
  ObstacleConfig obstacles;
  FreeSpaceConfig free_space;
  /// Until the fused model has confident points (the first frames, or after a model reset), the
  /// current frame's disparity stands in for the segmentation set, so the wearer is not left
  /// without obstacles while the model confirms its points.
  bool cold_start_from_disparity = true;
  /// ... for this many frames after the model started (or restarted): the fusion's min_confidence,
  /// the frames a point needs before it is confident (the paper: 5).
  int cold_start_frames = 5;
};

}  // namespace sov::segmentation
