#include "albedo/reflectance_grid.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/units.h"

namespace stray::albedo {

ReflectanceGrid::ReflectanceGrid(std::size_t n_lat, std::size_t n_lon, std::vector<double> values,
                                 std::vector<bool> missing, std::string source, std::size_t clamped_negative_cells)
    : n_lat_(n_lat), n_lon_(n_lon), values_(std::move(values)), missing_(std::move(missing)),
      clamped_count_(clamped_negative_cells), source_(std::move(source)) {
  STRAY_CHECK(n_lat_ > 0 && n_lon_ > 0);
  STRAY_CHECK(values_.size() == n_lat_ * n_lon_);
  STRAY_CHECK(missing_.empty() || missing_.size() == values_.size());
  sin_lat_edges_.resize(n_lat_ + 1);
  for (std::size_t i = 0; i <= n_lat_; ++i)
    sin_lat_edges_[i] = std::sin(deg_to_rad(-90.0 + lat_step_deg() * static_cast<double>(i)));
  sin_lat_edges_.front() = -1.0;
  sin_lat_edges_.back() = 1.0;
  fill_missing_cells();
}

ReflectanceGrid ReflectanceGrid::constant(double reflectance, std::string source) {
  return ReflectanceGrid(1, 1, {reflectance}, {}, std::move(source));
}

double ReflectanceGrid::cell_centre_lat_deg(std::size_t row) const {
  return -90.0 + lat_step_deg() * (static_cast<double>(row) + 0.5);
}
double ReflectanceGrid::cell_centre_lon_deg(std::size_t column) const {
  return -180.0 + lon_step_deg() * (static_cast<double>(column) + 0.5);
}

void ReflectanceGrid::fill_missing_cells() {
  missing_count_ = 0;
  if (missing_.empty()) return;
  missing_count_ = static_cast<std::size_t>(std::count(missing_.begin(), missing_.end(), true));
  if (missing_count_ == 0) return;
  if (missing_count_ == values_.size())
    throw_input_error("{}: every cell is a fill value (no data)", source_);
  // 1. Zonal mean of the valid cells of each row.
  std::vector<bool> row_has_data(n_lat_, false);
  for (std::size_t r = 0; r < n_lat_; ++r) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t c = 0; c < n_lon_; ++c)
      if (!missing_[r * n_lon_ + c]) sum += values_[r * n_lon_ + c], ++n;
    if (n == 0) continue;
    row_has_data[r] = true;
    for (std::size_t c = 0; c < n_lon_; ++c)
      if (missing_[r * n_lon_ + c]) values_[r * n_lon_ + c] = sum / static_cast<double>(n);
  }
  // 2. Rows without data copy the nearest row with data (mean of both when equidistant).
  const std::vector<double> filled = values_;
  for (std::size_t r = 0; r < n_lat_; ++r) {
    if (row_has_data[r]) continue;
    for (std::size_t d = 1; d < n_lat_; ++d) {
      const bool south = r >= d && row_has_data[r - d];
      const bool north = r + d < n_lat_ && row_has_data[r + d];
      if (!south && !north) continue;
      for (std::size_t c = 0; c < n_lon_; ++c) {
        double sum = 0.0;
        int n = 0;
        if (south) sum += filled[(r - d) * n_lon_ + c], ++n;
        if (north) sum += filled[(r + d) * n_lon_ + c], ++n;
        values_[r * n_lon_ + c] = sum / n;
      }
      break;
    }
  }
}

double ReflectanceGrid::at(double lat_rad, double lon_rad) const {
  if (is_constant()) return values_[0];
  const double lat_deg = rad_to_deg(lat_rad);
  double lon_deg = std::fmod(rad_to_deg(lon_rad) + 180.0, 360.0);
  if (lon_deg < 0.0) lon_deg += 360.0;
  auto row = static_cast<long>(std::floor((lat_deg + 90.0) / lat_step_deg()));
  auto col = static_cast<long>(std::floor(lon_deg / lon_step_deg()));
  row = std::clamp(row, 0L, static_cast<long>(n_lat_) - 1);
  col = std::clamp(col, 0L, static_cast<long>(n_lon_) - 1);
  return values_[static_cast<std::size_t>(row) * n_lon_ + static_cast<std::size_t>(col)];
}

double ReflectanceGrid::at_direction(double x, double y, double z) const {
  if (is_constant()) return values_[0];
  // Row from sin(latitude) = z by binary search on the precomputed row-edge sines (no asin).
  const auto it = std::upper_bound(sin_lat_edges_.begin() + 1, sin_lat_edges_.end() - 1, z);
  const auto row = static_cast<std::size_t>(it - sin_lat_edges_.begin() - 1);
  double lon_turns = std::atan2(y, x) * (0.5 / kPi) + 0.5;  // 0 at 180° W, 1 at 180° E
  auto col = static_cast<long>(lon_turns * static_cast<double>(n_lon_));
  col = std::clamp(col, 0L, static_cast<long>(n_lon_) - 1);
  return values_[row * n_lon_ + static_cast<std::size_t>(col)];
}

double ReflectanceGrid::mean_value() const {
  double sum = 0.0;
  for (double v : values_) sum += v;
  return sum / static_cast<double>(values_.size());
}

double ReflectanceGrid::area_weighted_mean() const {
  double sum = 0.0;
  for (std::size_t r = 0; r < n_lat_; ++r) {
    const double w = sin_lat_edges_[r + 1] - sin_lat_edges_[r];  // band area / (2π R²)
    double row_sum = 0.0;
    for (std::size_t c = 0; c < n_lon_; ++c) row_sum += values_[r * n_lon_ + c];
    sum += w * row_sum / static_cast<double>(n_lon_);
  }
  return sum / 2.0;
}

}  // namespace stray::albedo
