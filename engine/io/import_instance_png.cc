#include "engine/io/import_instance_png.h"

#include <algorithm>
#include <map>

#include <opencv2/imgcodecs.hpp>

#include "engine/core/error.h"
#include "engine/io/import_keypoints.h"

namespace panopose {

cv::Mat1i InstanceIdImage(const cv::Mat& image) {
  cv::Mat1i ids;
  switch (image.type()) {
    case CV_8UC1:
    case CV_16UC1: image.convertTo(ids, CV_32S); break;
    case CV_8UC3:
    case CV_8UC4: {
      ids.create(image.rows, image.cols);
      const int ch = image.channels();
      for (int y = 0; y < image.rows; ++y) {
        const uchar* p = image.ptr<uchar>(y);
        for (int x = 0; x < image.cols; ++x, p += ch) ids(y, x) = (p[2] << 16) | (p[1] << 8) | p[0];
      }
      break;
    }
    default: throw Error("instance PNG: unsupported pixel type (need 8/16-bit grey or 8-bit colour)");
  }
  return ids;
}

InstanceFrame InstancesFromIdImage(const cv::Mat1i& ids, const InstancePngOptions& options) {
  std::map<int, int> area;
  for (int y = 0; y < ids.rows; ++y)
    for (int x = 0; x < ids.cols; ++x)
      if (ids(y, x) != 0) ++area[ids(y, x)];
  InstanceFrame out;
  for (const auto& [id, a] : area) {
    if (a < options.min_area_px) continue;
    if (std::find(options.ignore_ids.begin(), options.ignore_ids.end(), id) != options.ignore_ids.end())
      continue;
    const cv::Mat1b full = ids == id;
    Segment s;
    s.mask = WrappedMask::FromFullImage(full, options.wrap_horizontal);
    out.detections.segments.push_back(std::move(s));
    out.ids.push_back(id);
  }
  return out;
}

InstanceFrame ImportInstancePngFile(const std::filesystem::path& file, const InstancePngOptions& options) {
  const cv::Mat image = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
  if (image.empty()) throw Error(file.string() + ": cannot read this instance-id PNG (missing or not an image)");
  if ((options.image_width > 0 && image.cols != options.image_width) ||
      (options.image_height > 0 && image.rows != options.image_height))
    throw Error(file.string() + ": instance PNG is " + std::to_string(image.cols) + "x" +
                std::to_string(image.rows) + ", expected " + std::to_string(options.image_width) + "x" +
                std::to_string(options.image_height));
  try {
    return InstancesFromIdImage(InstanceIdImage(image), options);
  } catch (const Error& e) {
    throw Error(file.string() + ": " + e.what());
  }
}

CameraDetections ImportInstancePngs(const std::filesystem::path& path, const std::string& camera,
                                    const InstancePngOptions& options, int frame_offset,
                                    std::vector<std::vector<int>>* ids_per_frame) {
  const FrameFiles files = ListFrameFiles(path, {".png"}, "instance-id *.png");
  CameraDetections out;
  out.camera = camera;
  for (size_t i = 0; i < files.files.size(); ++i) {
    const int frame = files.frame_numbers[i] + frame_offset;
    if (frame < 0) continue;
    InstanceFrame f = ImportInstancePngFile(files.files[i], options);
    if (static_cast<int>(out.frames.size()) <= frame) out.frames.resize(frame + 1);
    out.frames[frame] = std::move(f.detections);
    if (ids_per_frame) {
      if (static_cast<int>(ids_per_frame->size()) <= frame) ids_per_frame->resize(frame + 1);
      (*ids_per_frame)[frame] = std::move(f.ids);
    }
  }
  if (ids_per_frame) ids_per_frame->resize(out.frames.size());
  return out;
}

void WriteInstancePng(const std::filesystem::path& file, const FrameDetections& frame, int width, int height) {
  cv::Mat1w ids(height, width, ushort(0));
  for (size_t i = 0; i < frame.segments.size(); ++i) {
    const WrappedMask& m = frame.segments[i].mask;
    for (int v = 0; v < m.crop.rows; ++v) {
      const int y = m.y0 + v;
      if (y < 0 || y >= height) continue;
      for (int u = 0; u < m.crop.cols; ++u)
        if (m.crop(v, u)) ids(y, (m.x0 + u) % width) = static_cast<ushort>(i + 1);
    }
  }
  std::filesystem::path tmp = file;
  tmp += ".tmp.png";
  if (!cv::imwrite(tmp.string(), ids)) throw Error(file.string() + ": cannot write instance PNG");
  std::filesystem::rename(tmp, file);
}

}  // namespace panopose
