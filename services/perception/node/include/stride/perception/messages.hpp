// Perception's side of the message seam. The TerrainEstimate message is written and read by the
// interface's one conversion (stride/interface/terrain.hpp: writeTerrainEstimate,
// readTerrainEstimate); here are the HeightScan view and the estimator's results in the
// interface's neutral TerrainEstimate (tests/services/perception/test_perception_node.cpp checks
// them through the message and back).
#pragma once

#include <array>

#include "stride/interface/terrain.hpp"
#include "stride/msg/messages.hpp"
#include "stride/perception/terrain_estimator.hpp"

namespace stride::perception {

msg::TerrainRegionRole toMsg(RegionRole role);
msg::TerrainRegionSource toMsg(RegionSource source);
msg::TerrainFitModel toMsg(FitModel model, bool ground_truth);

/// The scan's samples into `buffer` (at most kMaxScanSamples) and a view on them.
ScanView readHeightScan(const msg::HeightScan& in, std::array<ScanSample, kMaxScanSamples>& buffer);

/// One fitted region as a plane of the estimate (the fit must be valid).
interface::TerrainPlane toTerrainPlane(const RegionPlane& plane);
/// The grid fields of the estimate.
void writeHeightGrid(const HeightGrid& grid, interface::TerrainEstimate& out);

}  // namespace stride::perception
