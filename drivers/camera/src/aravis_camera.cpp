#include "aravis_camera.h"

#include <algorithm>
#include <mutex>
#include <vector>

#include <arv.h>

#include "aravis_pixels.h"

namespace sov::camera {
namespace {

// Aravis's device list and interfaces are process-wide and not documented as thread-safe: one
// open or close at a time, whichever AravisSource's background job does it.
std::mutex& aravis_mutex() {
  static std::mutex m;
  return m;
}

// Takes ownership of `error` (may be null) and turns it into an Error.
Error take_error(ErrorCode code, const std::string& what, GError* error) {
  std::string message = what;
  if (error != nullptr) {
    message += ": ";
    message += error->message;
    g_error_free(error);
  }
  return make_error(code, message);
}

struct DeviceEntry {
  std::string id;
  std::string serial;
  std::string address;
  std::string physical_id;
};

std::string str_or_empty(const char* s) {
  return s != nullptr ? std::string(s) : std::string();
}

// Discovery on every interface (GigE Vision broadcasts and waits about a second for answers).
std::vector<DeviceEntry> discover() {
  arv_update_device_list();
  std::vector<DeviceEntry> found;
  const unsigned n = arv_get_n_devices();
  for (unsigned i = 0; i < n; ++i) {
    found.push_back(
        DeviceEntry{str_or_empty(arv_get_device_id(i)), str_or_empty(arv_get_device_serial_nbr(i)),
                    str_or_empty(arv_get_device_address(i)), str_or_empty(arv_get_device_physical_id(i))});
  }
  return found;
}

// The Aravis device id of the camera the user named by id, serial number or address.
Result<std::string> resolve(const std::string& wanted, const std::vector<DeviceEntry>& found) {
  for (const DeviceEntry& d : found) {
    if (wanted.empty()
            ? d.id.rfind("Fake_", 0) != 0
            : (d.id == wanted || d.serial == wanted || d.address == wanted || d.physical_id == wanted)) {
      return d.id;
    }
  }
  std::string names;
  for (const DeviceEntry& d : found) names += (names.empty() ? "" : ", ") + d.id;
  if (wanted.empty()) {
    return make_error(ErrorCode::kNotFound,
                      "no Aravis camera found" + (names.empty() ? "" : " (only " + names + ")"));
  }
  return make_error(ErrorCode::kNotFound, "no Aravis camera '" + wanted + "' (found: " +
                                              (names.empty() ? std::string("none") : names) + ")");
}

}  // namespace

struct AravisCamera::Handles {
  ArvCamera* camera = nullptr;
  ArvStream* stream = nullptr;
  ~Handles() {
    if (stream != nullptr) g_object_unref(stream);
    if (camera != nullptr) g_object_unref(camera);
  }
};

AravisCamera::AravisCamera(std::unique_ptr<Handles> handles) : h_(std::move(handles)) {}

AravisCamera::~AravisCamera() {
  const std::lock_guard<std::mutex> lock(aravis_mutex());
  if (acquiring_ && !lost_) arv_camera_stop_acquisition(h_->camera, nullptr);
  h_.reset();
}

Result<std::unique_ptr<AravisCamera>> AravisCamera::open(const AravisRequest& request) {
  const std::lock_guard<std::mutex> lock(aravis_mutex());
  if (request.device_id.rfind("Fake_", 0) == 0) arv_enable_interface("Fake");
  Result<std::string> id = resolve(request.device_id, discover());
  if (!id) return id.error();
  GError* error = nullptr;
  auto handles = std::make_unique<Handles>();
  handles->camera = arv_camera_new(id->c_str(), &error);
  if (handles->camera == nullptr)
    return take_error(ErrorCode::kIo, "cannot open Aravis camera '" + *id + "'", error);
  std::unique_ptr<AravisCamera> cam(new AravisCamera(std::move(handles)));
  cam->device_id_ = *id;
  if (Status s = cam->configure(request); !s) return s.error();
  return cam;
}

Status AravisCamera::configure(const AravisRequest& request) {
  ArvCamera* camera = h_->camera;
  GError* error = nullptr;
  const std::string where = "Aravis camera '" + device_id_ + "': ";

  // Pixel format: the first of ours the camera offers.
  guint n_formats = 0;
  gint64* formats = arv_camera_dup_available_pixel_formats(camera, &n_formats, &error);
  if (formats == nullptr) return take_error(ErrorCode::kIo, where + "cannot list pixel formats", error);
  const std::vector<gint64> offered(formats, formats + n_formats);
  g_free(formats);
  const auto preferred = preferred_pixel_formats();
  const auto chosen = std::find_if(preferred.begin(), preferred.end(), [&](std::uint32_t f) {
    return std::find(offered.begin(), offered.end(), static_cast<gint64>(f)) != offered.end();
  });
  if (chosen == preferred.end()) {
    return make_error(ErrorCode::kUnsupported, where + "offers none of Mono8, BGR8, RGB8, Bayer*8");
  }
  arv_camera_set_pixel_format(camera, *chosen, &error);
  if (error != nullptr) return take_error(ErrorCode::kUnsupported, where + "pixel format refused", error);
  pixel_format_ = *chosen;
  pixel_format_name_ = str_or_empty(arv_camera_get_pixel_format_as_string(camera, nullptr));

  // Region: the size asked for, within what the sensor allows.
  gint wmin = 0, wmax = 0, hmin = 0, hmax = 0;
  arv_camera_get_width_bounds(camera, &wmin, &wmax, nullptr);
  arv_camera_get_height_bounds(camera, &hmin, &hmax, nullptr);
  const int w = wmax > 0 ? std::clamp(request.width, wmin, wmax) : request.width;
  const int h = hmax > 0 ? std::clamp(request.height, hmin, hmax) : request.height;
  arv_camera_set_region(camera, 0, 0, w, h, &error);
  if (error != nullptr) {
    return take_error(ErrorCode::kUnsupported,
                      where + "region " + std::to_string(w) + "x" + std::to_string(h) + " refused", error);
  }
  gint x = 0, y = 0;
  arv_camera_get_region(camera, &x, &y, &width_, &height_, &error);
  if (error != nullptr) return take_error(ErrorCode::kIo, where + "cannot read the region back", error);

  // Frame rate, where the camera lets it be set (a triggered camera may not).
  fps_ = request.fps;
  if (arv_camera_is_frame_rate_available(camera, nullptr)) {
    double fmin = 0.0, fmax = 0.0;
    arv_camera_get_frame_rate_bounds(camera, &fmin, &fmax, nullptr);
    arv_camera_set_frame_rate(camera, fmax > 0.0 ? std::clamp(request.fps, fmin, fmax) : request.fps, &error);
    if (error != nullptr) return take_error(ErrorCode::kUnsupported, where + "frame rate refused", error);
    const double read_back = arv_camera_get_frame_rate(camera, nullptr);
    if (read_back > 0.0) fps_ = read_back;
  }

  arv_camera_set_acquisition_mode(camera, ARV_ACQUISITION_MODE_CONTINUOUS, &error);
  if (error != nullptr)
    return take_error(ErrorCode::kUnsupported, where + "continuous acquisition refused", error);
  const guint payload = arv_camera_get_payload(camera, &error);
  if (error != nullptr || payload == 0) return take_error(ErrorCode::kIo, where + "no payload size", error);

  if (!request.packet_socket && arv_camera_is_gv_device(camera))
    arv_camera_gv_set_stream_options(camera, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
  h_->stream = arv_camera_create_stream(camera, nullptr, nullptr, &error);
  if (h_->stream == nullptr) return take_error(ErrorCode::kIo, where + "cannot create the stream", error);
  for (int i = 0; i < std::max(2, request.buffer_count); ++i) {
    arv_stream_push_buffer(h_->stream, arv_buffer_new(payload, nullptr));
  }
  return {};
}

Status AravisCamera::start_acquisition() {
  GError* error = nullptr;
  arv_camera_start_acquisition(h_->camera, &error);
  if (error != nullptr)
    return take_error(ErrorCode::kIo, "Aravis camera '" + device_id_ + "': cannot start", error);
  acquiring_ = true;
  return {};
}

Result<AravisFrame> AravisCamera::pop(std::chrono::microseconds timeout) {
  ArvBuffer* buffer = timeout.count() <= 0
                          ? arv_stream_try_pop_buffer(h_->stream)
                          : arv_stream_timeout_pop_buffer(h_->stream, static_cast<guint64>(timeout.count()));
  if (buffer == nullptr) return make_error(ErrorCode::kTimeout, "no buffer from '" + device_id_ + "'");
  // The host received the buffer at its system timestamp (real-time clock, ns): the same moment
  // on the daemon's monotonic clock.
  const TimestampNs mono_now = monotonic_now_ns();
  const auto real_now = static_cast<TimestampNs>(g_get_real_time()) * 1000;
  const auto system_ns = static_cast<TimestampNs>(arv_buffer_get_system_timestamp(buffer));
  AravisFrame frame;
  frame.frame_id = arv_buffer_get_frame_id(buffer);
  frame.device_ns = static_cast<TimestampNs>(arv_buffer_get_timestamp(buffer));
  frame.arrival_ns = system_ns > 0 && system_ns <= real_now ? mono_now - (real_now - system_ns) : mono_now;
  frame.complete = arv_buffer_get_status(buffer) == ARV_BUFFER_STATUS_SUCCESS;
  Status converted;
  if (frame.complete) {
    std::size_t size = 0;
    const void* data = arv_buffer_get_image_data(buffer, &size);
    Result<cv::Mat> image =
        image_from_pixels(arv_buffer_get_image_pixel_format(buffer), arv_buffer_get_image_width(buffer),
                          arv_buffer_get_image_height(buffer), data, size);
    if (image) {
      frame.image = std::move(*image);
    } else {
      converted = image.error();
    }
  }
  arv_stream_push_buffer(h_->stream, buffer);
  if (!converted) return converted.error();
  return frame;
}

bool AravisCamera::packets_arrived() {
  const guint64 received = arv_stream_get_info_uint64_by_name(h_->stream, "n_received_packets");
  const bool more = received > packets_seen_;
  packets_seen_ = received;
  return more;
}

std::string AravisCamera::details() const {
  char fps[32];
  std::snprintf(fps, sizeof fps, "%.4gfps", fps_);
  return device_id_ + ' ' + pixel_format_name_ + ' ' + std::to_string(width_) + 'x' +
         std::to_string(height_) + ' ' + fps;
}

namespace {

struct ControlCalls {
  const char* name;
  void (*set)(ArvCamera*, double, GError**);
  double (*get)(ArvCamera*, GError**);
};

ControlCalls calls_for(CameraControl control) {
  if (control == CameraControl::kExposureUs) {
    return {"exposure time", arv_camera_set_exposure_time, arv_camera_get_exposure_time};
  }
  return {"gain", arv_camera_set_gain, arv_camera_get_gain};
}

}  // namespace

Status AravisCamera::set(CameraControl control, double value) {
  const ControlCalls c = calls_for(control);
  GError* error = nullptr;
  c.set(h_->camera, value, &error);
  if (error != nullptr) {
    return take_error(ErrorCode::kUnsupported,
                      "'" + device_id_ + "': " + c.name + " " + std::to_string(value) + " refused", error);
  }
  return {};
}

Result<double> AravisCamera::get(CameraControl control) const {
  const ControlCalls c = calls_for(control);
  GError* error = nullptr;
  const double value = c.get(h_->camera, &error);
  if (error != nullptr)
    return take_error(ErrorCode::kIo, "'" + device_id_ + "': cannot read the " + c.name, error);
  return value;
}

}  // namespace sov::camera
