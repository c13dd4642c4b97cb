// The C API from C++17: a small RAII wrapper that owns the tracker's storage, and a short
// survey on the same synthetic input as survey.c (a straight cable along north at east 0,
// the prior 7.5 m east of it), which must end in Done with the route corrected. Frames carry
// their image time and the navigation covariance (below the 3 m floor: no change); a
// navigation reset is passed through the step input; the vehicle flies the speed the
// command asks for.
#include "cable_tracking.h"

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cable {

// A failed call, with the status's name.
class Error : public std::runtime_error {
  public:
    Error(const char *what, ct_status status)
        : std::runtime_error(std::string(what) + ": " + ct_status_name(status)),
          status_(status) {}
    ct_status status() const { return status_; }

  private:
    ct_status status_;
};

inline void check(ct_status status, const char *what) {
    if (status != CT_OK) {
        throw Error(what, status);
    }
}

// Owns the storage (here on the heap; firmware would use a static buffer) and the tracker
// that lives in it. Neither copyable nor movable: the tracker points into its storage.
class Tracker {
  public:
    static_assert(CT_TRACKER_ALIGN <= alignof(std::max_align_t),
                  "operator new[] aligns to max_align_t");

    Tracker(const ct_settings &settings, const std::vector<ct_point> &route,
            std::size_t observations)
        : size_(ct_tracker_storage_size(route.size(), observations)) {
        if (size_ == 0) {
            throw Error("storage size", CT_BAD_LENGTH);
        }
        storage_.reset(new std::max_align_t[(size_ + sizeof(std::max_align_t) - 1) /
                                            sizeof(std::max_align_t)]);
        check(ct_tracker_new(storage_.get(), size_, &settings, route.data(), route.size(),
                             observations, &handle_),
              "ct_tracker_new");
    }
    Tracker(const Tracker &) = delete;
    Tracker &operator=(const Tracker &) = delete;
    Tracker(Tracker &&) = delete;
    Tracker &operator=(Tracker &&) = delete;
    // The storage is released with the wrapper; the tracker holds nothing else.
    ~Tracker() = default;

    // One step; `nav_reset`: the navigation filter reported a reset at this step.
    ct_command step(double time_s, const ct_pose &pose, const std::optional<ct_frame> &frame,
                    bool nav_reset = false) {
        ct_step_input input{};
        input.time_s = time_s;
        input.pose = pose;
        input.nav_reset = nav_reset ? 1 : 0;
        ct_command command{};
        check(ct_tracker_step_input(handle_, &input, frame ? &*frame : nullptr, &command),
              "ct_tracker_step_input");
        return command;
    }

    ct_report last_report() const {
        ct_report report{};
        check(ct_tracker_last_report(handle_, &report), "ct_tracker_last_report");
        return report;
    }

    std::uint32_t mode() const {
        std::uint32_t mode = 0;
        check(ct_tracker_mode(handle_, &mode), "ct_tracker_mode");
        return mode;
    }

    void start_follow_up() { check(ct_tracker_start_follow_up(handle_), "follow-up"); }

    std::vector<ct_route_node> route() const {
        std::size_t n = 0;
        check(ct_tracker_route_len(handle_, &n), "ct_tracker_route_len");
        std::vector<ct_route_node> nodes(n);
        check(ct_tracker_route(handle_, nodes.data(), nodes.size(), &n), "ct_tracker_route");
        return nodes;
    }

    std::size_t storage_size() const { return size_; }

  private:
    std::size_t size_;
    std::unique_ptr<std::max_align_t[]> storage_;
    ct_tracker *handle_ = nullptr;
};

} // namespace cable

namespace {

constexpr std::size_t kNodes = 100;
constexpr double kPi = 3.14159265358979323846;
constexpr double kSpacingM = 1.2;
constexpr double kPriorOffsetM = 7.5;
constexpr double kDtS = 0.1;
constexpr double kSpeedMps = 1.0;
constexpr unsigned kStepsPerImage = 5;
constexpr unsigned kMaxSteps = 6000;

constexpr ct_camera kCamera{1.04719755f, 0.80285146f, 2.0f, 0.0f, 0.0f};

// Tiles whose centres lie within half a tile width of the cable (east = 0).
ct_frame classify(const ct_pose &pose, double time_s) {
    const double width = 2.0 * kCamera.altitude_m * std::tan(0.5 * kCamera.hfov_rad);
    const double height = 2.0 * kCamera.altitude_m * std::tan(0.5 * kCamera.vfov_rad);
    const double n = CT_TILE_GRID_SIZE;
    ct_frame frame{}; // zero-initialised: the optional fields are off until set
    frame.pose_at_image = pose;
    frame.has_image_time = 1;
    frame.image_time_s = time_s;
    frame.has_nav_covariance = 1;
    frame.nav_covariance_m2[0][0] = 1.0;
    frame.nav_covariance_m2[1][1] = 1.0;
    for (int row = 0; row < CT_TILE_GRID_SIZE; ++row) {
        for (int col = 0; col < CT_TILE_GRID_SIZE; ++col) {
            const double forward = (0.5 * n - row - 0.5) * (height / n);
            const double starboard = (col - 0.5 * n + 0.5) * (width / n);
            const double east = pose.east_m + forward * std::sin(pose.heading_rad) +
                                starboard * std::cos(pose.heading_rad);
            frame.tiles[row][col] = std::fabs(east) < 0.5 * (width / n) ? 1 : 0;
        }
    }
    return frame;
}

// Flies one survey; returns its end time, or nothing if it did not finish.
std::optional<double> survey(cable::Tracker &tracker, double start_s, bool northwards) {
    ct_pose pose{northwards ? -2.0 : kSpacingM * (kNodes - 1) + 2.0, kPriorOffsetM,
                 northwards ? 0.0 : kPi};
    std::optional<ct_frame> pending;
    for (unsigned step = 0; step < kMaxSteps; ++step) {
        const double time_s = start_s + step * kDtS;
        std::optional<ct_frame> arrived;
        if (step % kStepsPerImage == 0) {
            arrived = pending;
            pending = classify(pose, time_s);
        }
        // The survey starts where the vehicle was put, not where the last one ended: the
        // first step says the navigation was reset, so the jump is trusted at once.
        const ct_command command = tracker.step(time_s, pose, arrived, step == 0);
        if (tracker.last_report().pose_held != 0) {
            throw std::runtime_error("a good pose was held");
        }
        if (command.mode == CT_MODE_DONE) {
            return time_s;
        }
        const double speed = command.speed == CT_SPEED_HOLD   ? 0.0
                             : command.speed == CT_SPEED_SLOW ? 0.5 * kSpeedMps
                                                              : kSpeedMps;
        pose.heading_rad = command.heading_rad;
        pose.north_m += speed * kDtS * std::cos(command.heading_rad);
        pose.east_m += speed * kDtS * std::sin(command.heading_rad);
    }
    return std::nullopt;
}

double middle_east(const cable::Tracker &tracker) {
    const auto nodes = tracker.route();
    return nodes.at(nodes.size() / 2).estimate.east_m;
}

} // namespace

int main() {
    try {
        ct_settings settings{};
        cable::check(ct_settings_paper_trial(&kCamera, &settings), "settings");
        std::vector<ct_point> prior;
        for (std::size_t i = 0; i < kNodes; ++i) {
            prior.push_back({kSpacingM * static_cast<double>(i), kPriorOffsetM});
        }
        // A refused setting surfaces as an exception naming the field.
        try {
            ct_settings bad = settings;
            bad.beta_max_rad = 2.0;
            cable::Tracker refused(bad, prior, 256);
            std::puts("FAIL: beta_max_rad = 2 was accepted");
            return 1;
        } catch (const cable::Error &e) {
            std::printf("refused as expected: %s\n", e.what());
            if (e.status() != CT_INVALID_BETA_MAX) {
                return 1;
            }
        }
        cable::Tracker tracker(settings, prior, 256);
        std::printf("C++ tracker: %zu bytes of storage\n", tracker.storage_size());
        const auto first = survey(tracker, 0.0, true);
        const double first_east = middle_east(tracker);
        std::printf("initial survey: done %s, route at mid-route %.3f m east (prior %.3f m)\n",
                    first ? "yes" : "no", first_east, kPriorOffsetM);
        if (!first) {
            return 1;
        }
        tracker.start_follow_up();
        const auto second = survey(tracker, *first + kDtS, false);
        const double second_east = middle_east(tracker);
        std::printf("follow-up survey: done %s, route at mid-route %.3f m east\n",
                    second ? "yes" : "no", second_east);
        const bool pass = second && tracker.mode() == CT_MODE_DONE &&
                          std::fabs(first_east) < 1.0 && std::fabs(second_east) < 1.0;
        std::printf("C++ survey: %s\n", pass ? "PASS" : "FAIL");
        return pass ? 0 : 1;
    } catch (const std::exception &e) {
        std::printf("C++ survey: FAIL (%s)\n", e.what());
        return 1;
    }
}
