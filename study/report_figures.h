#pragma once
// `stray run`, the pictures: the PST curves, the albedo spectrum, exit irradiance against altitude
// and against mounting elevation with the requirement line, the orbit time series and the
// detection margin — drawn with the plot/ helpers, rendered in memory (PNG bytes), so the
// report can both write them and embed them.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "study/chain.h"

namespace stray::study {

struct RunFigure {
  std::string file;     // "pst.png"
  std::string caption;  // one line
  cv::Mat image;        // CV_8UC3
};

std::vector<RunFigure> run_figures(const RunSetup& setup, const ChainResult& result);

}  // namespace stray::study
