#pragma once
// `sovd run`: the device. Boot (configuration, calibration, devices with timeouts, self-test,
// spoken "ready"), then four supervised threads, each with a heartbeat and a deadline:
//   capture   camera -> the frame slot (policy: skip; only the newest pair waits for the pipeline)
//   imu       IMU -> the IMU buffer (bounded; the oldest samples go)
//   pipeline  the frame slot -> Pipeline -> the scene slot and the scene log (policy: skip; frames
//             that came while it overran are never processed; repeated failures reset it)
//   outputs   the scene slot -> audio and belt (policy: reuse the last scene up to 500 ms, then
//             silence rather than an old world)
// and the main thread supervising them: heartbeats, systemd notify and watchdog, device loss and
// recovery (spoken), the wearer's buttons. docs/daemon.md describes it.

#include <atomic>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "audio_output.h"
#include "boot.h"
#include "daemon_log.h"
#include "recorder.h"
#include "sov/belt_output/link_runner.h"
#include "sov/belt_output/scene_encoder.h"
#include "sov/camera/camera_source.h"
#include "sov/config/config_store.h"
#include "sov/console/console.h"
#include "sov/console/daemon_view.h"
#include "sov/gpio/buttons.h"
#include "sov/imu/imu_source.h"
#include "sov/pipeline/pipeline.h"
#include "sov/supervisor/fault_injection.h"
#include "sov/supervisor/heartbeat.h"
#include "sov/supervisor/imu_buffer.h"
#include "sov/supervisor/latest_slot.h"
#include "sov/supervisor/stage_guard.h"
#include "sov/supervisor/systemd_notifier.h"
#include "sov/supervisor/wearer_controls.h"

namespace sov::daemon {

struct RunOptions {
  std::optional<std::filesystem::path> config_file;
  std::optional<std::filesystem::path> scene_log;
  TimestampNs started_ns = 0;  ///< when the process started (for the time to READY)
};

/// The daemon is also what the technician console sees of it (console::DaemonView, daemon_view.cpp).
class Daemon final : public console::DaemonView {
 public:
  Daemon(RunOptions options, DaemonLog& log);
  ~Daemon() override;

  // console::DaemonView (daemon_view.cpp); called from the console's thread.
  console::DaemonSnapshot snapshot() const override;
  std::vector<device::DeviceStatus> devices() const override;
  std::vector<console::StageView> stages() const override;
  std::string belt_status() const override;
  std::vector<std::string> recent_log(std::size_t max_lines) const override;
  std::string calibration_summary() const override;
  Result<std::string> check_calibration() override;
  Result<std::filesystem::path> start_recording() override;
  Result<std::string> stop_recording() override;
  Result<std::string> get_setting(const std::string& key) const override;
  Status set_setting(const std::string& key, const std::string& value) override;
  Result<std::string> run_selftest() override;
  Status request_restart() override;

  /// The exit code after a console `restart`: non-zero, so that systemd's Restart=on-failure starts
  /// the daemon again (systemd/sovd.service; not in RestartPreventExitStatus).
  static constexpr int kRestartExit = 75;  // EX_TEMPFAIL

  /// Runs until `stop` is set (SIGTERM); the process exit code (2: bad command-line input).
  int run(const std::atomic<bool>& stop);

  /// The buttons (none by default: no GPIO backend in this build, or gpio.chip = "").
  void set_buttons(std::unique_ptr<gpio::ButtonInput> buttons) { buttons_ = std::move(buttons); }

 private:
  static constexpr double kOutputsBudgetMs = 10.0;             ///< encode + hand-off of one scene
  static constexpr TimestampNs kDeviceLostNs = 1'000'000'000;  ///< no data this long: the device is lost

  struct Scene {
    scene::SceneFrame frame;
    belt_output::Clock::time_point capture;
  };

  Status boot();
  void start_threads();
  void stop_threads();
  bool wait_for(const std::atomic<bool>& stop, const std::function<bool()>& done, int timeout_ms);
  /// Runs the self-test; true when the daemon can announce itself ready.
  bool self_test(const std::atomic<bool>& stop);
  void supervise(TimestampNs now);
  void watch_devices(TimestampNs now);
  /// Belt loss and recovery (logged and spoken), after READY.
  void watch_belt(TimestampNs now);
  /// The host state the belt's heartbeats announce, from ready_ and degraded_.
  void update_host_state();
  /// The external stop (SIGTERM) or a console `restart`.
  bool halted(const std::atomic<bool>& stop) const { return stop || restart_requested_; }
  void poll_buttons();
  void fault(const std::string& message);
  /// The phase the console shows and the STATUS= line (sent only when it changes).
  void set_phase(const std::string& phase);

  void capture_loop();
  void imu_loop();
  void pipeline_loop();
  void outputs_loop();
  /// One turn of a supervised loop: the heartbeat, an injected stall, a pause when `idle`; false
  /// when idle (nothing to do this turn).
  bool begin_turn(supervisor::Heartbeat& beat, const char* thread, bool idle);
  /// An injected stall: stops beating until shutdown.
  void stall_if_injected(const char* thread);
  /// An injected overrun: 1.5 x the budget more.
  void overrun_if_injected(const char* thread, double budget_ms);
  double running_s() const;
  void rebuild_pipeline();

  RunOptions options_;
  DaemonLog& log_;
  BootConfig boot_;
  CalibrationChoice calib_;
  supervisor::FaultInjection inject_;
  supervisor::SystemdNotifier notifier_;
  supervisor::HeartbeatBoard board_;
  supervisor::Heartbeat* capture_beat_ = nullptr;
  supervisor::Heartbeat* imu_beat_ = nullptr;
  supervisor::Heartbeat* pipeline_beat_ = nullptr;
  supervisor::Heartbeat* outputs_beat_ = nullptr;

  std::unique_ptr<camera::CameraSource> camera_;
  std::unique_ptr<imu::ImuSource> imu_;
  std::unique_ptr<belt_output::LinkRunner> belt_;
  belt_output::SceneEncoder belt_encoder_;
  std::unique_ptr<AudioOutput> audio_;
  std::unique_ptr<gpio::ButtonInput> buttons_;
  std::unique_ptr<config::ConfigStore> store_;
  std::unique_ptr<console::Console> console_;
  Recorder recorder_;

  supervisor::LatestSlot<camera::CapturedPair> frames_;
  supervisor::LatestSlot<Scene> scenes_;
  supervisor::ImuBuffer imu_buffer_;
  std::unique_ptr<supervisor::StageGuard> pipeline_guard_;
  std::unique_ptr<supervisor::StageGuard> outputs_guard_;
  std::unique_ptr<pipeline::Pipeline> pipeline_;
  std::ofstream scene_log_;

  std::atomic<bool> stop_{false};
  std::atomic<bool> ready_{false};
  std::atomic<TimestampNs> running_since_ns_{0};
  std::atomic<std::uint64_t> frames_captured_{0};
  std::atomic<std::uint64_t> imu_samples_{0};
  std::atomic<std::uint64_t> scenes_processed_{0};
  std::atomic<std::uint64_t> pipeline_resets_{0};
  std::atomic<TimestampNs> last_frame_ns_{0};
  std::atomic<TimestampNs> last_imu_ns_{0};
  std::atomic<int> frame_width_{0}, frame_height_{0};
  std::atomic<bool> range_changed_{false};
  TimestampNs booted_ns_ = monotonic_now_ns();
  mutable std::mutex phase_mutex_;
  std::string phase_ = "starting";

  mutable std::mutex wearer_mutex_;
  supervisor::WearerSettings wearer_;

  /// A few recent raw pairs, one every kCheckSampleNs, for the console's `calib check` on live frames.
  static constexpr std::size_t kCheckPairs = 4;
  static constexpr TimestampNs kCheckSampleNs = 250'000'000;
  void keep_for_check(const camera::CapturedPair& pair);
  mutable std::mutex check_mutex_;
  std::deque<recording::StereoImages> check_pairs_;
  TimestampNs last_check_sample_ns_ = 0;

  std::atomic<bool> restart_requested_{false};
  std::atomic<bool> degraded_{false};  ///< a device lost or a stage degraded/stalled (scenes carry the alert)
  std::optional<belt::HostState> host_state_;  ///< the last one handed to the belt
  bool belt_connected_ = false;
  std::uint64_t belt_statuses_ = 0;
  std::atomic<TimestampNs> last_belt_ns_{0};

  /// The buttons' status, taken by the main thread after each poll (the driver is not thread-safe).
  mutable std::mutex buttons_status_mutex_;
  std::optional<device::DeviceStatus> buttons_status_;

  bool camera_lost_ = false;
  bool imu_lost_ = false;
  std::vector<std::string> stalled_;
  bool notify_busy_logged_ = false;  // the first full notify queue is logged, once
  std::vector<std::thread> threads_;
};

}  // namespace sov::daemon
