#pragma once
/// The training cameras of a 3D Gaussian Splatting capture, its output's `cameras.json`
/// (docs/gaussians.md, "A capture as a model"): a JSON array of cameras, each with `position` and
/// `rotation` (camera-to-world, rows, in COLMAP's frame: x right, y down, z forward), `fx`, `fy`
/// (pixels), `width`, `height`, and `img_name`.

#include <string>

#include "mesh/camera/camera.hpp"

namespace splat {

struct CaptureCamera {
  CameraSpec spec;   ///< eye, a target along +z, up along -y, fx and fy (fov_y from fy), the size, near 0.2
  std::string name;  ///< img_name, "" if none
  size_t count = 0;  ///< cameras in the file
};

/// Camera `index` of the file, or the one whose img_name is `name` where that is not empty. An
/// InputError names the file and the camera of anything that is not a 3DGS camera.
CaptureCamera read_capture_camera(const std::string& path, int index, const std::string& name = "");

/// A capture's cameras.json for the Gaussians at `path`: beside it, or two folders up (3DGS's
/// output layout, MODEL/point_cloud/iteration_N/point_cloud.ply beside MODEL/cameras.json); ""
/// if neither.
std::string find_cameras_json(const std::string& path);

}  // namespace splat
