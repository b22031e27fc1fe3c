#include "engine/io/import_instance_png.h"

#include <algorithm>
#include <map>
#include <unordered_map>
#include <vector>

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
  // Two passes over the image for all instances together (not a full-size mask and
  // scan per instance): first each id's area, rows and columns, then its crop.
  struct Acc {
    int id = 0, area = 0, ymin = 0, ymax = -1;
    std::vector<char> columns;
    int kept = -1;  // index into out.detections.segments
  };
  const int w = ids.cols;
  std::unordered_map<int, int> slot_of;
  std::vector<Acc> acc;
  auto slot = [&](int id, int* last_id, int* last_slot) {
    if (id != *last_id) {
      auto it = slot_of.find(id);
      if (it == slot_of.end()) {
        it = slot_of.emplace(id, static_cast<int>(acc.size())).first;
        Acc a;
        a.id = id;
        a.columns.assign(static_cast<size_t>(w), 0);
        acc.push_back(std::move(a));
      }
      *last_id = id;
      *last_slot = it->second;
    }
    return *last_slot;
  };
  int last_id = 0, last_slot = -1;
  for (int y = 0; y < ids.rows; ++y) {
    const int* row = ids.ptr<int>(y);
    for (int x = 0; x < w; ++x) {
      if (row[x] == 0) continue;
      Acc& a = acc[slot(row[x], &last_id, &last_slot)];
      if (a.ymax < 0) a.ymin = y;
      a.ymax = y;
      ++a.area;
      a.columns[static_cast<size_t>(x)] = 1;
    }
  }
  std::vector<int> order(acc.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return acc[a].id < acc[b].id; });
  InstanceFrame out;
  for (const int k : order) {
    Acc& a = acc[k];
    if (a.area < options.min_area_px) continue;
    if (std::find(options.ignore_ids.begin(), options.ignore_ids.end(), a.id) != options.ignore_ids.end())
      continue;
    Segment s;
    s.mask.image_width = w;
    s.mask.image_height = ids.rows;
    int count = 0;
    WrappedMaskColumns(a.columns, options.wrap_horizontal, &s.mask.x0, &count);
    s.mask.y0 = a.ymin;
    s.mask.crop = cv::Mat1b(a.ymax - a.ymin + 1, count, uchar(0));
    a.kept = static_cast<int>(out.detections.segments.size());
    out.detections.segments.push_back(std::move(s));
    out.ids.push_back(a.id);
  }
  last_id = 0;
  last_slot = -1;
  for (int y = 0; y < ids.rows; ++y) {
    const int* row = ids.ptr<int>(y);
    for (int x = 0; x < w; ++x) {
      if (row[x] == 0) continue;
      const Acc& a = acc[slot(row[x], &last_id, &last_slot)];
      if (a.kept < 0) continue;
      WrappedMask& m = out.detections.segments[a.kept].mask;
      const int u = ((x - m.x0) % w + w) % w;
      if (u < m.crop.cols) m.crop(y - m.y0, u) = 255;
    }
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
