#include "daemon.h"

#include <cstdio>

#include "belt_watch.h"
#include "sov/belt_link/factory.h"
#include "sov/camera/factory.h"
#include "sov/gpio/gpio_devices.h"
#include "sov/imu/factory.h"

namespace sov::daemon {
namespace {

constexpr int kPollMs = 20;  // the supervisor's loop

std::string fmt_ms(double ms) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f ms", ms);
  return buf;
}

double total_budget_ms(const config::PipelineBudgets& b) {
  return b.rectify_ms + b.disparity_ms + b.egomotion_ms + b.dynamics_ms + b.fusion_ms + b.segmentation_ms;
}

}  // namespace

Daemon::Daemon(RunOptions options, DaemonLog& log) : options_(std::move(options)), log_(log) {}

Daemon::~Daemon() {
  stop_threads();
}

void Daemon::set_phase(const std::string& phase) {
  {
    const std::lock_guard lock(phase_mutex_);
    phase_ = phase;
  }
  notifier_.status(phase);
}

void Daemon::fault(const std::string& message) {
  log_.error(message);
  if (audio_) audio_->speak(audio::Prompt::kFault);
}

double Daemon::running_s() const {
  const TimestampNs since = running_since_ns_.load();
  return since == 0 ? -1.0 : static_cast<double>(monotonic_now_ns() - since) / 1e9;
}

Status Daemon::boot() {
  set_phase("starting: configuration");
  boot_ = load_config_or_defaults(options_.config_file);
  const config::DaemonConfig& c = boot_.config;
  {
    const std::lock_guard lock(wearer_mutex_);
    wearer_ = {c.mode, c.audio.volume, c.range_m, false};
  }
  auto inject = supervisor::fault_injection_from_env();
  if (!inject) return inject.error();
  inject_ = *inject;
  if (inject_.stall)
    log_.warn("fault injection: " + inject_.stall->thread + " stalls after " +
              std::to_string(inject_.stall->after_s) + " s");
  if (inject_.overrun)
    log_.warn("fault injection: " + inject_.overrun->thread + " overruns after " +
              std::to_string(inject_.overrun->after_s) + " s");

  // The voice first, so that every later fault is spoken.
  std::string notes;
  auto audio = AudioOutput::create(c.audio, c.mode, notes);
  if (audio) {
    audio_ = std::move(*audio);
  } else {
    log_.error("audio: " + audio.error().message + "; no sound, no spoken prompts");
  }
  for (std::size_t p = 0; p < notes.size();) {
    const std::size_t nl = notes.find('\n', p);
    log_.warn(notes.substr(p, nl - p));
    p = nl + 1;
  }
  for (const std::string& f : boot_.faults) fault(f);

  calib_ = choose_calibration(c);
  if (calib_.fault) fault(*calib_.fault);
  if (calib_.calib) log_.info("calibration: " + calib_.source);

  if (options_.scene_log) {
    scene_log_.open(*options_.scene_log, std::ios::out | std::ios::trunc);
    if (!scene_log_)
      return make_error(ErrorCode::kInvalidInput, options_.scene_log->string() + ": cannot write");
  }

  // Devices: a spec that cannot be parsed is a fault; the daemon still runs what it can.
  camera::CameraSettings cs{c.camera.width, c.camera.height, c.camera.fps, c.camera.paced};
  if (auto cam = camera::make_camera_source(c.camera.source, cs)) {
    camera_ = std::move(*cam);
  } else {
    fault("camera: " + cam.error().message);
  }
  std::string imu_spec = c.imu.source;
  if (imu_spec == "playback") imu_spec = c.camera.source;  // the camera's recording
  if (imu_spec != "none") {
    if (auto imu = imu::make_imu_source(imu_spec, {c.imu.rate_hz})) {
      imu_ = std::move(*imu);
    } else {
      fault("imu: " + imu.error().message);
    }
  }
  if (c.belt.spec != "none") {
    if (auto t = belt_link::make_transport(c.belt.spec)) {
      belt_ =
          std::make_unique<belt_output::LinkRunner>(std::make_unique<belt_output::BeltLink>(std::move(*t)));
      update_host_state();  // Starting, from the first heartbeat
    } else {
      fault("belt: " + t.error().message);
    }
  }

  if (!c.gpio.chip.empty() && !buttons_) {
    const config::GpioConfig& g = c.gpio;
    auto b = gpio::make_gpio_buttons(
        {g.chip, g.mode_line, g.volume_up_line, g.volume_down_line, g.pause_line, true},
        {g.debounce_ms, g.long_press_ms, g.repeat_ms}, gpio::make_libgpiod_chip());
    if (auto s = b->start(); !s) {
      log_.warn("buttons: " + s.error().message + "; running without them");
    } else {
      buttons_ = std::move(b);
    }
  }
  const TimestampNs deadline = static_cast<TimestampNs>(c.supervision.stage_stall_ms) * 1'000'000;
  capture_beat_ = &board_.add("capture", deadline);
  if (imu_) imu_beat_ = &board_.add("imu", deadline);
  pipeline_beat_ = &board_.add("pipeline", deadline);
  outputs_beat_ = &board_.add("outputs", deadline);
  const auto failures = static_cast<std::uint32_t>(c.supervision.failures_before_reset);
  pipeline_guard_ = std::make_unique<supervisor::StageGuard>("pipeline", total_budget_ms(c.budgets),
                                                             supervisor::OverrunPolicy::kSkip, failures);
  outputs_guard_ = std::make_unique<supervisor::StageGuard>("outputs", kOutputsBudgetMs,
                                                            supervisor::OverrunPolicy::kReuseLast, failures);
  if (calib_.calib) rebuild_pipeline();
  store_ = std::make_unique<config::ConfigStore>(c, options_.config_file.value_or("/etc/sovd/sovd.toml"));
  if (!c.console.port.empty()) {
    console_ = std::make_unique<console::Console>(*this, console::console_options(c.console));
    if (auto s = console_->start(); !s) log_.error("console: " + s.error().message);
  }
  return {};
}

void Daemon::start_threads() {
  board_.start(monotonic_now_ns());  // a thread that has not beaten yet counts from here
  threads_.emplace_back([this] { capture_loop(); });
  if (imu_) threads_.emplace_back([this] { imu_loop(); });
  threads_.emplace_back([this] { pipeline_loop(); });
  threads_.emplace_back([this] { outputs_loop(); });
}

void Daemon::stop_threads() {
  stop_ = true;
  frames_.close();
  scenes_.close();
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
  if (console_) console_->stop();
  if (belt_) belt_->stop();
  if (camera_) camera_->stop();
  if (imu_) imu_->stop();
}

bool Daemon::wait_for(const std::atomic<bool>& stop, const std::function<bool()>& done, int timeout_ms) {
  const TimestampNs until = monotonic_now_ns() + static_cast<TimestampNs>(timeout_ms) * 1'000'000;
  while (!halted(stop) && !done()) {
    const TimestampNs now = monotonic_now_ns();
    if (now >= until) return false;
    supervise(now);
    std::this_thread::sleep_for(std::chrono::milliseconds(kPollMs));
  }
  return done();
}

bool Daemon::self_test(const std::atomic<bool>& stop) {
  const config::DaemonConfig& c = boot_.config;
  const int wait_ms = c.supervision.device_wait_ms;
  set_phase("self-test: waiting for the camera");
  const bool frames = camera_ ? wait_for(
                                    stop, [&] { return frames_captured_ > 0; }, wait_ms)
                              : wait_for(
                                    stop, [] { return false; }, wait_ms);  // paces the retries
  if (!frames) {
    if (!halted(stop)) {
      log_.error("self-test: no frames from the camera within " + std::to_string(wait_ms) + " ms" +
                 (camera_ ? " (" + camera_->status().last_error + ")" : ""));
      if (audio_) audio_->speak(audio::Prompt::kCameraLost);
    }
    return false;
  }
  if (imu_) {
    set_phase("self-test: waiting for the IMU");
    if (!wait_for(
            stop, [&] { return imu_samples_ > 0; }, wait_ms)) {
      log_.warn("self-test: no IMU samples within " + std::to_string(wait_ms) +
                " ms; running without the gyro (" + imu_->status().last_error + ")");
      if (audio_) audio_->speak(audio::Prompt::kImuLost);
      imu_lost_ = true;
    }
  }
  if (belt_) {
    set_phase("self-test: waiting for the belt");
    if (!wait_for(
            stop, [&] { return belt_->counters().statuses_received > 0; }, wait_ms)) {
      log_.warn("self-test: the belt did not answer within " + std::to_string(wait_ms) + " ms; sound only (" +
                belt_->status() + ")");
      if (audio_) audio_->speak(audio::Prompt::kBeltDisconnected);
    }
  }
  if (calib_.calib) {
    if (auto s = recording::validate_calibration(*calib_.calib, calib_.source); !s) {
      fault("self-test: " + s.error().message + "; obstacle detection is off");
      calib_.calib.reset();
    } else if (calib_.calib->image_width != frame_width_ || calib_.calib->image_height != frame_height_) {
      fault("self-test: the calibration is for " + std::to_string(calib_.calib->image_width) + "x" +
            std::to_string(calib_.calib->image_height) + ", the camera delivers " +
            std::to_string(frame_width_) + "x" + std::to_string(frame_height_) +
            "; obstacle detection is off");
      calib_.calib.reset();
    }
  }
  return !halted(stop);
}

void Daemon::supervise(TimestampNs now) {
  std::vector<std::string> stalled = board_.stalled(now);
  if (stalled != stalled_) {
    for (const std::string& s : stalled)
      log_.error("supervisor: thread " + s + " stalled (no heartbeat within " +
                 std::to_string(boot_.config.supervision.stage_stall_ms) + " ms): watchdog pings stop");
    stalled_ = stalled;
  }
  if (stalled.empty()) {
    (void)notifier_.ping_if_due(now);
  } else {
    notifier_.flush();
    std::string names;
    for (const auto& s : stalled) names += (names.empty() ? "" : ", ") + s;
    set_phase("stalled: " + names);
  }
  if (notifier_.busy() > 0 && !notify_busy_logged_) {
    log_.warn("systemd's notify queue is full: READY/STATUS/STOPPING wait and watchdog pings are retried");
    notify_busy_logged_ = true;
  }
  if (ready_) {
    watch_devices(now);
    watch_belt(now);
  }
  update_host_state();
  poll_buttons();
}

void Daemon::watch_devices(TimestampNs now) {
  const bool camera_lost = now - last_frame_ns_.load() > kDeviceLostNs;
  if (camera_lost != camera_lost_) {
    camera_lost_ = camera_lost;
    if (camera_lost) {
      log_.warn("camera lost: no frame for " + fmt_ms(kDeviceLostNs / 1e6) + " (" +
                camera_->status().last_error + ")");
    } else {
      log_.info("camera back");
    }
    if (audio_) audio_->speak(camera_lost ? audio::Prompt::kCameraLost : audio::Prompt::kCameraRegained);
  }
  if (imu_) {
    const bool imu_lost = now - last_imu_ns_.load() > kDeviceLostNs;
    if (imu_lost != imu_lost_) {
      imu_lost_ = imu_lost;
      log_.warn(imu_lost ? "IMU lost: running on vision alone" : "IMU back");
      if (audio_) audio_->speak(imu_lost ? audio::Prompt::kImuLost : audio::Prompt::kImuRegained);
    }
  }
  degraded_ =
      camera_lost_ || imu_lost_ || !stalled_.empty() || pipeline_guard_->snapshot().health != Health::kOk;
  if (stalled_.empty()) {
    const Health h = worst(pipeline_guard_->snapshot().health, camera_lost_ ? Health::kFault : Health::kOk);
    // No counters in it: a STATUS= line goes out only when the words change (systemd keeps the last).
    set_phase(std::string(h == Health::kOk ? "running" : "degraded") +
              (calib_.calib ? "" : ": no calibration, obstacle detection off") +
              (camera_lost_ ? ": camera lost" : "") + (imu_lost_ ? ": IMU lost" : ""));
  }
}

void Daemon::watch_belt(TimestampNs now) {
  if (!belt_) return;
  const belt_output::LinkRunner::Snapshot s = belt_->snapshot();
  if (s.counters.statuses_received != belt_statuses_) {
    belt_statuses_ = s.counters.statuses_received;
    last_belt_ns_ = now;
  }
  const bool connected = belt_connected(s);
  if (connected == belt_connected_) return;
  belt_connected_ = connected;
  if (connected) {
    // The heartbeats at link-up already carry the current host state.
    log_.info("belt connected (" + s.transport + ")");
    if (audio_) audio_->speak(audio::Prompt::kBeltConnected);
  } else {
    log_.warn("belt disconnected: " + std::string(s.health.reason) + " (" + s.transport +
              "); sound only until it is back");
    if (audio_) audio_->speak(audio::Prompt::kBeltDisconnected);
  }
}

void Daemon::update_host_state() {
  if (!belt_) return;
  const belt::HostState h = host_state_for(ready_, degraded_);
  if (host_state_ == h) return;
  host_state_ = h;
  belt_->set_host_state(h);
}

void Daemon::poll_buttons() {
  if (!buttons_) return;
  auto events = buttons_->poll(std::chrono::milliseconds(0));
  {
    const std::lock_guard lock(buttons_status_mutex_);
    buttons_status_ = buttons_->status();
  }
  if (!events) return;
  for (const gpio::ButtonEvent& e : *events) {
    supervisor::ControlEffect fx;
    supervisor::WearerSettings now;
    {
      const std::lock_guard lock(wearer_mutex_);
      fx = supervisor::apply_button(e, wearer_);
      now = wearer_;
    }
    if (fx.mode_changed && audio_) {
      if (auto s = audio_->set_mode(now.mode); !s) log_.error("audio mode: " + s.error().message);
    }
    if (fx.volume_changed && audio_) audio_->set_volume(now.volume);
    if (fx.range_changed) {
      log_.info("range " + std::to_string(static_cast<int>(now.range_m)) + " m");
      range_changed_ = true;
    }
    if (fx.pause_changed) log_.info(now.paused ? "outputs paused" : "outputs resumed");
    if (fx.prompt && audio_) audio_->speak(*fx.prompt);
  }
}

int Daemon::run(const std::atomic<bool>& stop) {
  log_.info("starting");
  if (auto s = boot(); !s) {
    log_.error(s.error().message);
    return 2;
  }
  if (camera_) {
    if (auto s = camera_->start(); !s) log_.warn("camera: " + s.error().message + " (retrying)");
  }
  if (imu_) {
    if (auto s = imu_->start(); !s) log_.warn("imu: " + s.error().message + " (retrying)");
  }
  start_threads();
  while (!halted(stop) && !self_test(stop)) {
    set_phase("waiting for the camera");
  }
  if (!halted(stop)) {
    const double to_ready_ms = static_cast<double>(monotonic_now_ns() - options_.started_ns) / 1e6;
    running_since_ns_ = monotonic_now_ns();
    ready_ = true;
    last_frame_ns_ = monotonic_now_ns();
    last_imu_ns_ = imu_lost_ ? 0 : monotonic_now_ns();
    if (audio_) audio_->speak(audio::Prompt::kReady);
    const std::string status = calib_.calib ? "running" : "degraded: no calibration, obstacle detection off";
    {
      const std::lock_guard lock(phase_mutex_);
      phase_ = status;
    }
    notifier_.ready(status);
    update_host_state();  // Running (the belt plays its ready pattern), or Degraded
    if (belt_) {
      belt_connected_ = belt_connected(belt_->snapshot());  // the self-test already said when not
      belt_statuses_ = belt_->counters().statuses_received;
    }
    log_.info("ready after " + fmt_ms(to_ready_ms) + " (" + status + ")" +
              (notifier_.ping_interval()
                   ? ", watchdog ping every " +
                         fmt_ms(static_cast<double>(notifier_.ping_interval()->count()) / 1e3)
                   : ""));
  }
  while (!halted(stop)) {
    supervise(monotonic_now_ns());
    std::this_thread::sleep_for(std::chrono::milliseconds(kPollMs));
  }
  notifier_.stopping();
  log_.info(restart_requested_ ? "stopping for a restart (exit code " + std::to_string(kRestartExit) + ")"
                               : "stopping");
  stop_threads();  // the belt's last heartbeat says Stopping
  const auto p = pipeline_guard_->snapshot();
  std::fprintf(stderr,
               "sovd run: %llu frames captured, %llu scenes, pipeline median %.1f ms p95 %.1f ms "
               "overruns %llu failures %llu resets %llu, %llu watchdog pings\n",
               static_cast<unsigned long long>(frames_captured_.load()),
               static_cast<unsigned long long>(scenes_processed_.load()), p.median_ms, p.p95_ms,
               static_cast<unsigned long long>(p.overruns), static_cast<unsigned long long>(p.failures),
               static_cast<unsigned long long>(p.resets), static_cast<unsigned long long>(notifier_.pings()));
  return restart_requested_ ? kRestartExit : 0;
}

}  // namespace sov::daemon
