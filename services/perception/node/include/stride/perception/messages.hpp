// Pure conversions between stride::msg perception messages and the estimator's neutral types
// (tests/services/perception/test_perception_messages.cpp round-trips each one).
#pragma once

#include <array>

#include "stride/msg/messages.hpp"
#include "stride/perception/terrain_estimator.hpp"
#include "stride/perception/terrain_planes.hpp"

namespace stride::perception {

msg::TerrainRegionRole toMsg(RegionRole role);
msg::TerrainRegionSource toMsg(RegionSource source);
msg::TerrainFitModel toMsg(FitModel model, bool ground_truth);
RegionRole fromMsg(msg::TerrainRegionRole role);
RegionSource fromMsg(msg::TerrainRegionSource source);

/// The scan's samples into `buffer` (at most kMaxScanSamples) and a view on them.
ScanView readHeightScan(const msg::HeightScan& in, std::array<ScanSample, kMaxScanSamples>& buffer);

/// One fitted region into a TerrainPlane (the fit must be valid).
void writeTerrainPlane(const RegionPlane& plane, msg::TerrainPlane& out);
/// The grid fields of a TerrainEstimate.
void writeHeightGrid(const HeightGrid& grid, msg::TerrainEstimate& out);

/// A received TerrainEstimate in neutral form for a consumer (the MPC). Planes whose normal is
/// not unit with z > 0, or whose foot or enums are out of range, are dropped (count says how many
/// remain); valid is set.
TerrainSnapshot readTerrainEstimate(const msg::TerrainEstimate& in);

}  // namespace stride::perception
