#include "engine/io/coco_rle.h"

#include <algorithm>

#include "engine/core/error.h"

namespace panopose {

uint64_t CocoRle::Area() const {
  uint64_t a = 0;
  for (size_t i = 1; i < counts.size(); i += 2) a += counts[i];
  return a;
}

CocoRle EncodeRle(const cv::Mat& mask, int value, int row_begin, int row_end,
                  const std::vector<uint8_t>* columns) {
  CV_Assert(mask.type() == CV_8UC1);
  CocoRle rle;
  rle.height = mask.rows;
  rle.width = mask.cols;
  if (row_end < 0 || row_end > mask.rows) row_end = mask.rows;
  row_begin = std::max(0, std::min(row_begin, row_end));
  // Find the occupied columns quickly by scanning only the given rows.
  uint32_t run = 0;
  bool current = false;  // the value of the current run
  const auto push = [&](bool v) {
    if (v == current) {
      ++run;
    } else {
      rle.counts.push_back(run);
      run = 1;
      current = v;
    }
  };
  const uint32_t above = static_cast<uint32_t>(row_begin);
  const uint32_t below = static_cast<uint32_t>(mask.rows - row_end);
  const uint32_t h = static_cast<uint32_t>(mask.rows);
  for (int x = 0; x < mask.cols; ++x) {
    if (columns && !(*columns)[x]) {  // a whole background column
      if (current) {
        rle.counts.push_back(run);
        run = h;
        current = false;
      } else {
        run += h;
      }
      continue;
    }
    // Rows above row_begin: background.
    if (above) {
      if (current) {
        rle.counts.push_back(run);
        run = above;
        current = false;
      } else {
        run += above;
      }
    }
    for (int y = row_begin; y < row_end; ++y) {
      const uint8_t p = mask.ptr<uint8_t>(y)[x];
      push(value < 0 ? p != 0 : p == value);
    }
    if (below) {
      if (current) {
        rle.counts.push_back(run);
        run = below;
        current = false;
      } else {
        run += below;
      }
    }
  }
  rle.counts.push_back(run);
  return rle;
}

cv::Mat DecodeRle(const CocoRle& rle) {
  cv::Mat col_major(rle.width, rle.height, CV_8UC1, cv::Scalar(0));  // transposed
  uint8_t* p = col_major.ptr<uint8_t>(0);
  const size_t total = static_cast<size_t>(rle.width) * rle.height;
  size_t pos = 0;
  bool v = false;
  for (uint32_t c : rle.counts) {
    if (pos + c > total) throw Error("RLE: counts exceed the mask size");
    if (v) std::fill(p + pos, p + pos + c, uint8_t(1));
    pos += c;
    v = !v;
  }
  if (pos != total) throw Error("RLE: counts do not cover the mask");
  cv::Mat out;
  cv::transpose(col_major, out);
  return out;
}

std::string RleToString(const CocoRle& rle) {
  std::string s;
  for (size_t i = 0; i < rle.counts.size(); ++i) {
    long long x = rle.counts[i];
    if (i > 2) x -= static_cast<long long>(rle.counts[i - 2]);
    bool more = true;
    while (more) {
      long long c = x & 0x1f;
      x >>= 5;  // arithmetic shift keeps the sign
      more = (c & 0x10) ? x != -1 : x != 0;
      if (more) c |= 0x20;
      s.push_back(static_cast<char>(c + 48));
    }
  }
  return s;
}

CocoRle RleFromString(const std::string& str, int height, int width) {
  CocoRle rle;
  rle.height = height;
  rle.width = width;
  size_t p = 0;
  while (p < str.size()) {
    long long x = 0;
    int k = 0;
    bool more = true;
    while (more) {
      if (p >= str.size()) throw Error("RLE: truncated counts string");
      const long long c = static_cast<long long>(str[p]) - 48;
      if (c < 0 || c > 63) throw Error("RLE: invalid character in counts string");
      x |= (c & 0x1f) << (5 * k);
      more = (c & 0x20) != 0;
      ++p;
      ++k;
      if (!more && (c & 0x10)) x |= static_cast<long long>(~0ULL << (5 * k));  // sign-extend
    }
    const size_t m = rle.counts.size();
    if (m > 2) x += rle.counts[m - 2];
    if (x < 0) throw Error("RLE: negative run length");
    rle.counts.push_back(static_cast<uint32_t>(x));
  }
  return rle;
}

Json RleToJson(const CocoRle& rle) {
  return Json{{"size", {rle.height, rle.width}}, {"counts", RleToString(rle)}};
}

CocoRle RleFromJson(const JsonCursor& c) {
  const auto size = c["size"].AsFixed<2>();
  const int h = static_cast<int>(size[0]), w = static_cast<int>(size[1]);
  const JsonCursor counts = c["counts"];
  CocoRle rle;
  if (counts.raw().is_string()) {
    try {
      rle = RleFromString(counts.AsString(), h, w);
    } catch (const Error& e) {
      counts.Fail(e.what());
    }
  } else {
    rle.height = h;
    rle.width = w;
    for (double v : counts.AsDoubles()) rle.counts.push_back(static_cast<uint32_t>(v));
  }
  return rle;
}

WrappedMask RleToWrappedMask(const CocoRle& rle, bool wrap_horizontal) {
  WrappedMask m;
  m.image_width = rle.width;
  m.image_height = rle.height;
  const int64_t h = rle.height, w = rle.width;
  if (h <= 0 || w <= 0) return m;
  // Pass 1: the used columns and rows. Runs are column-major: pixel i is at column
  // i / h, row i % h; a run that reaches into the next column covers a column end
  // and a column start, so all rows.
  std::vector<char> used(static_cast<size_t>(w), 0);
  int64_t ymin = h, ymax = -1, pos = 0;
  for (size_t k = 0; k < rle.counts.size(); ++k) {
    const int64_t len = rle.counts[k];
    if (k % 2 == 1 && len > 0) {
      const int64_t a = pos, b = pos + len - 1;  // inclusive
      const int64_t ca = a / h, cb = std::min(b / h, w - 1);
      for (int64_t c = ca; c <= cb; ++c) used[static_cast<size_t>(c)] = 1;
      if (ca == cb) {
        ymin = std::min(ymin, a % h);
        ymax = std::max(ymax, b % h);
      } else {
        ymin = 0;
        ymax = h - 1;
      }
    }
    pos += len;
  }
  if (ymax < 0) return m;
  int start = 0, count = 0;
  WrappedMaskColumns(used, wrap_horizontal, &start, &count);
  m.x0 = start;
  m.y0 = static_cast<int>(ymin);
  m.crop = cv::Mat1b(static_cast<int>(ymax - ymin + 1), count, uchar(0));
  // Pass 2: fill the crop, column piece by column piece.
  pos = 0;
  for (size_t k = 0; k < rle.counts.size(); ++k) {
    const int64_t len = rle.counts[k];
    if (k % 2 == 1 && len > 0) {
      for (int64_t i = pos, end = std::min(pos + len, h * w); i < end;) {
        const int64_t c = i / h, r0 = i % h;
        const int64_t r1 = std::min(h, r0 + (end - i));  // exclusive, within column c
        const int64_t u = ((c - start) % w + w) % w;
        if (u < count)
          for (int64_t r = r0; r < r1; ++r) m.crop(static_cast<int>(r - ymin), static_cast<int>(u)) = 255;
        i += r1 - r0;
      }
    }
    pos += len;
  }
  return m;
}

}  // namespace panopose
