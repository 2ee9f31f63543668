#pragma once
// RGB-D capture folders, written by the simulation and read the same way from a real rig.
// Per camera NAME: NAME.json (intrinsics, extrinsics, depth scale), NAME_color.png (RGB8)
// and NAME_depth.png (16-bit grey, depth_m = value * depth_scale, 0 = no return).
// Format of NAME.json (docs/simulation.md):
//   {"format": "inkstudio-camera", "version": 1, "name": "front", "width": 640,
//    "height": 480, "fx": .., "fy": .., "cx": .., "cy": .., "depth_scale": 0.0001,
//    "world_from_camera": [16 numbers, row-major 4x4, camera x right, y down, z forward]}

#include <string>
#include <vector>

#include "core/perception/camera.h"
#include "core/perception/rgbd_image.h"

namespace ink {

/// Default depth scale of written captures: 0.1 mm per unit (range up to 6.5 m). RealSense
/// devices use 0.001 by default; the loader honours whatever the JSON says.
constexpr double kCaptureDepthScale = 0.0001;

/// The cameras and images of one capture, in the same order (sorted by camera name).
struct RgbdCapture {
  std::vector<Camera> cameras;    ///< calibration of each view
  std::vector<RgbdImage> images;  ///< colour + depth (meters) of each view
};

/// Camera description as JSON text (the NAME.json format above).
std::string camera_to_json(const Camera& camera, double depth_scale);
/// Parses NAME.json text; `file` names it in errors. Throws ink::Error.
Camera camera_from_json(const std::string& text, const std::string& file, double* depth_scale);

/// Writes one camera's files into `dir` (created if missing). Throws ink::Error.
void save_capture_view(const std::string& dir, const Camera& camera, const RgbdImage& image,
                       double depth_scale = kCaptureDepthScale);
/// Writes all views of a capture.
void save_capture(const std::string& dir, const RgbdCapture& capture,
                  double depth_scale = kCaptureDepthScale);
/// Reads every camera of a capture folder. Throws ink::Error naming the file and field.
RgbdCapture load_capture(const std::string& dir);

}  // namespace ink
