#include "core/perception/rgbd_capture.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/json_text.h"

namespace ink {
namespace fs = std::filesystem;
using nlohmann::json;

std::string camera_to_json(const Camera& cam, double depth_scale) {
  const CameraIntrinsics& k = cam.intrinsics();
  json j;
  j["format"] = "inkstudio-camera";
  j["version"] = 1;
  j["name"] = cam.name();
  j["width"] = k.width;
  j["height"] = k.height;
  j["fx"] = k.fx;
  j["fy"] = k.fy;
  j["cx"] = k.cx;
  j["cy"] = k.cy;
  j["depth_scale"] = depth_scale;
  json m = json::array();
  const Eigen::Matrix4d T = cam.world_from_camera().matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m.push_back(T(r, c));
  j["world_from_camera"] = m;
  return j.dump(2) + "\n";
}

Camera camera_from_json(const std::string& text, const std::string& file, double* depth_scale) {
  json j;
  // The project's JSON checks (clean UTF-8 to the last byte, reasons in our words).
  const std::string bad = parse_json_text(text, &j);
  if (!bad.empty()) throw Error(file, "", bad);
  if (!j.is_object()) throw Error(file, "", "expected a JSON object");
  if (j.value("format", std::string()) != "inkstudio-camera")
    throw Error(file, "format", "expected \"inkstudio-camera\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != 1)
    throw Error(file, "version", "unsupported version (expected 1)");
  auto num = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw Error(file, key, "missing or not a number");
    return j[key].get<double>();
  };
  CameraIntrinsics k;
  const double w = num("width"), h = num("height");
  if (w < 1 || h < 1 || w > 8192 || h > 8192 || w != std::floor(w) || h != std::floor(h))
    throw Error(file, "width", "image size must be whole pixels in 1..8192");
  k.width = static_cast<int>(w);
  k.height = static_cast<int>(h);
  k.fx = num("fx");
  k.fy = num("fy");
  if (!(k.fx > 0)) throw Error(file, "fx", "must be > 0");
  if (!(k.fy > 0)) throw Error(file, "fy", "must be > 0");
  k.cx = num("cx");
  k.cy = num("cy");
  const double ds = num("depth_scale");
  if (!(ds > 0)) throw Error(file, "depth_scale", "must be > 0");
  if (depth_scale) *depth_scale = ds;
  const json& m = j.contains("world_from_camera") ? j["world_from_camera"] : json();
  if (!m.is_array() || m.size() != 16)
    throw Error(file, "world_from_camera", "expected 16 numbers");
  Eigen::Matrix4d T;
  for (int i = 0; i < 16; ++i) {
    if (!m[i].is_number())
      throw Error(file, "world_from_camera[" + std::to_string(i) + "]", "not a number");
    T(i / 4, i % 4) = m[i].get<double>();
  }
  const Eigen::Matrix3d R = T.block<3, 3>(0, 0);
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() < 0 ||
      (T.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9)
    throw Error(file, "world_from_camera", "not a rigid transform");
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = R;
  iso.translation() = T.block<3, 1>(0, 3);
  return Camera(j.value("name", fs::path(file).stem().string()), k, iso);
}

void save_capture_view(const std::string& dir, const Camera& cam, const RgbdImage& img, double ds) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw Error(dir, "", "cannot create folder: " + ec.message());
  const fs::path base = fs::path(dir) / cam.name();
  cv::Mat rgb(img.height, img.width, CV_8UC3, const_cast<std::uint8_t*>(img.rgb.data()));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::Mat depth(img.height, img.width, CV_16UC1);
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const double z = img.depth[static_cast<std::size_t>(v) * img.width + u];
      depth.at<std::uint16_t>(v, u) =
          static_cast<std::uint16_t>(std::clamp(std::lround(z / ds), 0L, 65535L));
    }
  auto write = [](const fs::path& p, const cv::Mat& m) {
    std::vector<uchar> buf;
    if (!cv::imencode(".png", m, buf)) throw Error(p.string(), "", "PNG encoding failed");
    write_file_atomic(p.string(), std::string(buf.begin(), buf.end()));
  };
  write(base.string() + "_color.png", bgr);
  write(base.string() + "_depth.png", depth);
  write_file_atomic(base.string() + ".json", camera_to_json(cam, ds));
}

void save_capture(const std::string& dir, const RgbdCapture& cap, double ds) {
  for (std::size_t i = 0; i < cap.cameras.size() && i < cap.images.size(); ++i)
    save_capture_view(dir, cap.cameras[i], cap.images[i], ds);
}

RgbdCapture load_capture(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw Error(dir, "", "not a folder");
  std::vector<fs::path> jsons;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".json") jsons.push_back(e.path());
  std::sort(jsons.begin(), jsons.end());
  RgbdCapture cap;
  for (const auto& jp : jsons) {
    const std::string text = read_file(jp.string(), 1 << 20);
    double ds = 0;
    Camera cam = camera_from_json(text, jp.string(), &ds);
    const std::string stem = (jp.parent_path() / jp.stem()).string();
    const std::string cpath = stem + "_color.png", dpath = stem + "_depth.png";
    cv::Mat bgr = cv::imread(cpath, cv::IMREAD_COLOR);
    if (bgr.empty()) throw Error(cpath, "", "missing or unreadable colour PNG");
    cv::Mat depth = cv::imread(dpath, cv::IMREAD_ANYDEPTH);
    if (depth.empty()) throw Error(dpath, "", "missing or unreadable depth PNG");
    if (depth.type() != CV_16UC1) throw Error(dpath, "", "depth PNG must be 16-bit single channel");
    const CameraIntrinsics& k = cam.intrinsics();
    if (bgr.cols != k.width || bgr.rows != k.height)
      throw Error(cpath, "", "size differs from " + jp.filename().string());
    if (depth.cols != k.width || depth.rows != k.height)
      throw Error(dpath, "", "size differs from " + jp.filename().string());
    RgbdImage img;
    img.resize(k.width, k.height);
    cv::Mat rgb;
    cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
    for (int v = 0; v < k.height; ++v) {
      std::memcpy(img.rgb.data() + static_cast<std::size_t>(v) * k.width * 3, rgb.ptr(v),
                  static_cast<std::size_t>(k.width) * 3);
      for (int u = 0; u < k.width; ++u)
        img.depth[static_cast<std::size_t>(v) * k.width + u] =
            static_cast<float>(depth.at<std::uint16_t>(v, u) * ds);
    }
    cap.cameras.push_back(std::move(cam));
    cap.images.push_back(std::move(img));
  }
  if (cap.cameras.empty()) throw Error(dir, "", "no camera JSON files in the folder");
  return cap;
}

}  // namespace ink
