#include "core/perception/heightmap_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/util/atomic_file.h"
#include "core/util/error.h"

namespace ink {

void save_height_png16(const std::string& path, const FusedHeightmap& m) {
  cv::Mat img(m.rows, m.cols, CV_16UC1);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      img.at<std::uint16_t>(m.rows - 1 - r, c) = static_cast<std::uint16_t>(
          std::clamp(std::lround(m.at(c, r) / kHeightPngScale), 0L, 65535L));
  std::vector<uchar> buf;
  if (!cv::imencode(".png", img, buf)) throw Error(path, "", "PNG encoding failed");
  write_file_atomic(path, std::string(buf.begin(), buf.end()));
}

std::vector<float> load_height_png16(const std::string& path, int* cols, int* rows) {
  const cv::Mat img = cv::imread(path, cv::IMREAD_ANYDEPTH);
  if (img.empty()) throw Error(path, "", "missing or unreadable PNG");
  if (img.type() != CV_16UC1) throw Error(path, "", "height PNG must be 16-bit single channel");
  *cols = img.cols;
  *rows = img.rows;
  std::vector<float> h(static_cast<std::size_t>(img.cols) * img.rows);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c)
      h[static_cast<std::size_t>(r) * img.cols + c] =
          static_cast<float>(img.at<std::uint16_t>(img.rows - 1 - r, c) * kHeightPngScale);
  return h;
}

}  // namespace ink
