// --connect: a sim running in another process, over DDS (dds/remote_vehicle.hpp). Samples come
// from the subscriber's ring and carry the remote session's status; commands go out on
// sightline/command and their acknowledgements come back asynchronously. Built only with
// SIGHTLINE_WITH_DDS.
#pragma once

#include <chrono>
#include <memory>

#include "app/gui/vehicle_link.hpp"
#include "dds/remote_vehicle.hpp"

namespace sightline::gui {

class RemoteLink final : public VehicleLink {
 public:
  explicit RemoteLink(const net::DdsOptions& options);

  std::optional<Sample> poll(std::vector<Sample>& fresh) override;
  LinkStatus status() const override;
  std::uint64_t submit(const CommandBody& body) override;
  std::vector<CommandAck> take_acks() override;
  std::vector<FleetEntry> fleet() override;
  std::string followed() const override { return options_.vehicle_id; }
  void follow(const std::string& vehicle_id) override;

 private:
  net::DdsOptions options_;
  std::unique_ptr<net::RemoteVehicle> remote_;
  SampleRing::Cursor cursor_;
  std::optional<Sample> latest_;
  // Silence detection: a running sim publishes every step, so a gap far longer than usual
  // means it is gone, long before DDS's 10 s lease says so.
  std::chrono::steady_clock::time_point last_fresh_ = std::chrono::steady_clock::now();
  double usual_gap_ = 0.0;  // s, a moving average of the time between polls that brought samples
};

}  // namespace sightline::gui
