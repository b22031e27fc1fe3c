// Tiny real model files written by the tests: protobuf wire format by hand, so no
// protobuf compiler or python package is needed. Caffe: a text prototxt + a binary
// NetParameter (.caffemodel) with the weights; ONNX: a ModelProto (opset 11).
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/data/pose2d.h"
#include "engine/detect/crop_view.h"
#include "engine/detect/openpose_decoder.h"

namespace panopose::tiny {

class Proto {
 public:
  Proto& Varint(int field, uint64_t v) {
    Key(field, 0);
    Raw(v);
    return *this;
  }
  Proto& Bytes(int field, const std::string& s) {
    Key(field, 2);
    Raw(s.size());
    out_ += s;
    return *this;
  }
  Proto& Message(int field, const Proto& m) { return Bytes(field, m.out_); }
  Proto& Fixed32Float(int field, float f) {
    Key(field, 5);
    char b[4];
    std::memcpy(b, &f, 4);
    out_.append(b, 4);
    return *this;
  }
  Proto& PackedFloats(int field, const std::vector<float>& v) {
    std::string s(v.size() * 4, '\0');
    if (!v.empty()) std::memcpy(&s[0], v.data(), s.size());
    return Bytes(field, s);
  }
  Proto& PackedVarints(int field, const std::vector<int64_t>& v) {
    Proto p;
    for (int64_t x : v) p.Raw(static_cast<uint64_t>(x));
    return Bytes(field, p.out_);
  }
  const std::string& str() const { return out_; }

 private:
  void Key(int field, int wire) { Raw((static_cast<uint64_t>(field) << 3) | wire); }
  void Raw(uint64_t v) {
    while (v >= 0x80) {
      out_.push_back(static_cast<char>((v & 0x7f) | 0x80));
      v >>= 7;
    }
    out_.push_back(static_cast<char>(v));
  }
  std::string out_;
};

inline void WriteFile(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// ---- Caffe (caffe.proto: NetParameter.layer = 100; LayerParameter name = 1,
// blobs = 7; BlobProto data = 5 (packed), shape = 7; BlobShape dim = 1).
struct CaffeBlob {
  std::vector<int64_t> shape;
  std::vector<float> data;
};
inline std::string CaffeModel(const std::vector<std::pair<std::string, std::vector<CaffeBlob>>>& layers) {
  Proto net;
  for (const auto& [name, blobs] : layers) {
    Proto layer;
    layer.Bytes(1, name);
    for (const CaffeBlob& b : blobs) {
      Proto shape;
      shape.PackedVarints(1, b.shape);
      Proto blob;
      blob.PackedFloats(5, b.data);
      blob.Message(7, shape);
      layer.Message(7, blob);
    }
    net.Message(100, layer);
  }
  return net.str();
}

// ---- ONNX (onnx.proto3).
struct OnnxNode {
  std::string op;
  std::vector<std::string> inputs, outputs;
  std::vector<std::pair<std::string, std::vector<int64_t>>> ints;  // INTS attributes
  std::vector<std::pair<std::string, int64_t>> int_attrs;          // INT attributes
};
struct OnnxTensor {
  std::string name;
  std::vector<int64_t> dims;
  std::vector<float> data;
};
inline Proto OnnxValueInfo(const std::string& name, const std::vector<int64_t>& dims) {
  Proto shape;
  for (int64_t d : dims) shape.Message(1, Proto().Varint(1, static_cast<uint64_t>(d)));
  Proto tensor;
  tensor.Varint(1, 1);  // FLOAT
  tensor.Message(2, shape);
  Proto type;
  type.Message(1, tensor);
  Proto vi;
  vi.Bytes(1, name);
  vi.Message(2, type);
  return vi;
}
inline std::string OnnxModel(const std::vector<OnnxNode>& nodes, const std::vector<OnnxTensor>& initializers,
                             const std::string& input, const std::vector<int64_t>& input_dims,
                             const std::string& output, const std::vector<int64_t>& output_dims) {
  Proto graph;
  int n = 0;
  for (const OnnxNode& node : nodes) {
    Proto p;
    for (const auto& i : node.inputs) p.Bytes(1, i);
    for (const auto& o : node.outputs) p.Bytes(2, o);
    p.Bytes(3, node.op + std::to_string(n++));
    p.Bytes(4, node.op);
    for (const auto& [name, v] : node.ints) {
      Proto a;
      a.Bytes(1, name);
      a.PackedVarints(8, v);
      a.Varint(20, 7);  // INTS
      p.Message(5, a);
    }
    for (const auto& [name, v] : node.int_attrs) {
      Proto a;
      a.Bytes(1, name);
      a.Varint(3, static_cast<uint64_t>(v));
      a.Varint(20, 2);  // INT
      p.Message(5, a);
    }
    graph.Message(1, p);
  }
  graph.Bytes(2, "tiny");
  for (const OnnxTensor& t : initializers) {
    Proto p;
    for (int64_t d : t.dims) p.Varint(1, static_cast<uint64_t>(d));
    p.Varint(2, 1);  // FLOAT
    p.PackedFloats(4, t.data);
    p.Bytes(8, t.name);
    graph.Message(5, p);
  }
  graph.Message(11, OnnxValueInfo(input, input_dims));
  graph.Message(12, OnnxValueInfo(output, output_dims));
  Proto model;
  model.Varint(1, 6);  // ir_version
  model.Bytes(2, "panopose-tests");
  Proto opset;
  opset.Bytes(1, "");
  opset.Varint(2, 11);
  model.Message(8, opset);
  model.Message(7, graph);
  return model.str();
}

// ---- TensorFlow GraphDef (graph.proto: node = 1; node_def.proto: name = 1, op = 2,
// input = 3, attr = 5 as map entries key = 1, value = 2; attr_value.proto: list = 1
// (ListValue.i = 3), s = 2, i = 3, type = 6, shape = 7, tensor = 8; tensor.proto:
// dtype = 1, tensor_shape = 2 (TensorShapeProto.dim = 2, Dim.size = 1),
// tensor_content = 4; DataType DT_FLOAT = 1, DT_INT32 = 3).
struct TfNode {
  std::string name, op;
  std::vector<std::string> inputs;
  std::vector<std::pair<std::string, Proto>> attrs;  // name -> AttrValue
};
inline Proto TfShape(const std::vector<int64_t>& dims) {
  Proto shape;
  for (int64_t d : dims) shape.Message(2, Proto().Varint(1, static_cast<uint64_t>(d)));
  return shape;
}
inline Proto TfInts(const std::vector<int64_t>& v) { return Proto().Message(1, Proto().PackedVarints(3, v)); }
inline Proto TfString(const std::string& s) { return Proto().Bytes(2, s); }
inline Proto TfType(int dtype) { return Proto().Varint(6, static_cast<uint64_t>(dtype)); }
inline Proto TfFloatTensor(const std::vector<int64_t>& dims, const std::vector<float>& data) {
  std::string bytes(data.size() * 4, '\0');
  if (!data.empty()) std::memcpy(&bytes[0], data.data(), bytes.size());
  Proto t;
  t.Varint(1, 1).Message(2, TfShape(dims)).Bytes(4, bytes);
  return Proto().Message(8, t);
}
inline Proto TfIntTensor(const std::vector<int32_t>& data) {
  std::string bytes(data.size() * 4, '\0');
  if (!data.empty()) std::memcpy(&bytes[0], data.data(), bytes.size());
  Proto t;
  t.Varint(1, 3).Message(2, TfShape({static_cast<int64_t>(data.size())})).Bytes(4, bytes);
  return Proto().Message(8, t);
}
// A scalar int32 in int_val (tensor.proto field 7), as TF writes small constants;
// OpenCV reads e.g. ConcatV2's axis from int_val only.
inline TfNode TfScalarIntConst(const std::string& name, int32_t v) {
  Proto t;
  t.Varint(1, 3).Message(2, TfShape({})).PackedVarints(7, {v});
  return {name, "Const", {}, {{"dtype", TfType(3)}, {"value", Proto().Message(8, t)}}};
}
inline TfNode TfConst(const std::string& name, const std::vector<int64_t>& dims, const std::vector<float>& data) {
  return {name, "Const", {}, {{"dtype", TfType(1)}, {"value", TfFloatTensor(dims, data)}}};
}
inline TfNode TfIntConst(const std::string& name, const std::vector<int32_t>& data) {
  return {name, "Const", {}, {{"dtype", TfType(3)}, {"value", TfIntTensor(data)}}};
}
inline std::string TfGraph(const std::vector<TfNode>& nodes) {
  Proto graph;
  for (const TfNode& n : nodes) {
    Proto p;
    p.Bytes(1, n.name).Bytes(2, n.op);
    for (const auto& i : n.inputs) p.Bytes(3, i);
    for (const auto& [key, value] : n.attrs) p.Message(5, Proto().Bytes(1, key).Message(2, value));
    graph.Message(1, p);
  }
  return graph.str();
}

// ---- A tiny "Mask R-CNN" TF graph with the real one's two outputs, for a square
// input of kMaskRcnnInput pixels (RGB, 0..255):
//  - detection_out_final: two rows (image, class, score, left, top, right, bottom);
//    row 0 is class 0 (person) in `box` (normalised) with score
//    0.1 + 0.8 (max pixel brightness - 128) / 127 (a MaxPool over the whole input:
//    0.9 with a white pixel, 0.1 on grey 128, below 0 on black); row 1 is class 1
//    over the whole image, score 0.9;
//  - detection_masks: 2 x 2 x h x w (one row per detection, both the same) over the box (the input average-pooled 4x4 and
//    sliced to the box's cells): class 0 = sigmoid(mask_gain (mean brightness -
//    mask_level) + mask_logit), class 1 = its complement.
// `box` is in 4-pixel cells of the input: (x0, y0, x1, y1).
inline constexpr int kMaskRcnnInput = 64;
struct TinyMaskRcnnOptions {
  int box[4] = {4, 2, 12, 14};  // cells of the 16 x 16 pooled input
  float mask_gain = 0.1f, mask_level = 150.0f;
  float mask_logit = 0.0f;  // added to class 0's logit (and taken from class 1's)
  bool with_outputs = true;  // false: a valid graph without the two outputs
};
inline void WriteTinyMaskRcnn(const std::filesystem::path& file, const TinyMaskRcnnOptions& o = {}) {
  const int S = kMaskRcnnInput, cells = S / 4;
  auto pool = [](const std::string& name, const std::string& op, const std::string& in, int k) {
    return TfNode{name, op, {in}, {{"ksize", TfInts({1, k, k, 1})}, {"strides", TfInts({1, k, k, 1})},
                                   {"padding", TfString("VALID")}, {"data_format", TfString("NHWC")}, {"T", TfType(1)}}};
  };
  auto conv = [](const std::string& name, const std::string& in, const std::string& w) {
    return TfNode{name, "Conv2D", {in, w}, {{"strides", TfInts({1, 1, 1, 1})}, {"padding", TfString("VALID")},
                                            {"data_format", TfString("NHWC")}, {"T", TfType(1)}}};
  };
  auto bias = [](const std::string& name, const std::string& in, const std::string& b) {
    return TfNode{name, "BiasAdd", {in, b}, {{"T", TfType(1)}, {"data_format", TfString("NHWC")}}};
  };
  // Box rows: 1 x 1 x 3 x 14 kernel (HWIO) on the max-pooled pixel.
  std::vector<float> bw(3 * 14, 0.0f), bb(14, 0.0f);
  for (int c = 0; c < 3; ++c) bw[c * 14 + 2] = 0.8f / 127.0f / 3.0f;
  const float row0[7] = {0, 0, 0.1f - 0.8f * 128.0f / 127.0f, o.box[0] / float(cells), o.box[1] / float(cells),
                         o.box[2] / float(cells), o.box[3] / float(cells)};
  const float row1[7] = {0, 1, 0.9f, 0, 0, 1, 1};
  for (int i = 0; i < 7; ++i) bb[i] = row0[i], bb[7 + i] = row1[i];
  std::vector<float> mw, mb = {-o.mask_gain * o.mask_level + o.mask_logit, o.mask_gain * o.mask_level - o.mask_logit};
  for (int c = 0; c < 3; ++c) mw.push_back(o.mask_gain / 3), mw.push_back(-o.mask_gain / 3);
  std::vector<TfNode> nodes = {
      {"image_tensor", "Placeholder", {}, {{"dtype", TfType(1)}, {"shape", Proto().Message(7, TfShape({1, S, S, 3}))}}},
      pool("pool_all", "MaxPool", "image_tensor", S),
      TfConst("box_w", {1, 1, 3, 14}, bw),
      TfConst("box_b", {14}, bb),
      conv("box_conv", "pool_all", "box_w"),
      bias("box_bias", "box_conv", "box_b"),
      TfIntConst("box_shape", {1, 1, 2, 7}),
      {o.with_outputs ? "detection_out_final" : "boxes", "Reshape", {"box_bias", "box_shape"},
       {{"T", TfType(1)}, {"Tshape", TfType(3)}}},
      pool("pool", "AvgPool", "image_tensor", 4),
      TfIntConst("roi_begin", {0, o.box[1], o.box[0], 0}),
      TfIntConst("roi_size", {1, o.box[3] - o.box[1], o.box[2] - o.box[0], 3}),
      {"roi", "Slice", {"pool", "roi_begin", "roi_size"}, {{"T", TfType(1)}, {"Index", TfType(3)}}},
      TfConst("mask_w", {1, 1, 3, 2}, mw),
      TfConst("mask_b", {2}, mb),
      conv("mask_conv", "roi", "mask_w"),
      bias("mask_bias", "mask_conv", "mask_b"),
      TfScalarIntConst("batch_axis", 0),
      {"mask_rows", "ConcatV2", {"mask_bias", "mask_bias", "batch_axis"}, {{"T", TfType(1)}, {"N", Proto().Varint(3, 2)}, {"Tidx", TfType(3)}}},
      {o.with_outputs ? "detection_masks" : "masks", "Sigmoid", {"mask_rows"}, {{"T", TfType(1)}}},
  };
  WriteFile(file.string(), TfGraph(nodes));
}

// ---- The painter: an average pool (stride 4) and a convolution whose kernel paints
// a whole skeleton (Gaussian heatmaps, PAF unit vectors along the limbs) around every
// bright spot, so a white 4x4 block on grey 128 becomes a person with known joints.
inline constexpr int kInput = 96, kStride = 4, kMap = kInput / kStride, kKernel = 17, kPad = 8;
// Map-pixel offsets of the painted person's joints from its spot (COCO-18 order).
inline const int kTemplate[kNumJoints][2] = {{0, -6}, {0, -4}, {-2, -4}, {-3, -2}, {-3, 0}, {2, -4}, {3, -2}, {3, 0}, {-1, 0},
                                      {-1, 3}, {-1, 6}, {1, 0},   {1, 3},   {1, 6},  {-1, -7}, {1, -7}, {-2, -6}, {2, -6}};
// A white spot on grey 128 is (255 - 128) / 256 after OpenPose's input scaling.
inline constexpr float kGain = 256.0f / 127.0f;

// Conv weights [out][3][K][K] (only input channel 0 used) painting `channels` maps:
// heatmaps for joints (Gaussian, sigma 1 map pixel) and, when `pafs`, the 38 PAFs.
inline std::vector<float> PainterWeights(int out_channels, const std::vector<int>& heat_joint, bool pafs) {
  std::vector<float> w(static_cast<size_t>(out_channels) * 3 * kKernel * kKernel, 0.0f);
  auto at = [&](int oc, int ky, int kx) -> float& {
    return w[((static_cast<size_t>(oc) * 3 + 0) * kKernel + ky) * kKernel + kx];
  };
  // out(p) = sum_k w(k) in(p + k - pad): a tap at k = pad - d puts the spot at p = spot + d.
  for (size_t c = 0; c < heat_joint.size(); ++c) {
    const int j = heat_joint[c];
    if (j < 0) continue;
    for (int u = -2; u <= 2; ++u)
      for (int v = -2; v <= 2; ++v)
        at(static_cast<int>(c), kPad - kTemplate[j][1] + u, kPad - kTemplate[j][0] + v) =
            kGain * std::exp(-0.5f * (u * u + v * v));
  }
  if (pafs)
    for (const OpenPoseLimb& l : kOpenPoseCocoLimbs) {
      const Eigen::Vector2d a(kTemplate[l.a][0], kTemplate[l.a][1]), b(kTemplate[l.b][0], kTemplate[l.b][1]);
      const Eigen::Vector2d u = (b - a).normalized();
      for (double t = 0; t <= 1.0; t += 0.05) {
        const Eigen::Vector2d p = a + t * (b - a);
        const int kx = kPad - static_cast<int>(std::lround(p.x())), ky = kPad - static_cast<int>(std::lround(p.y()));
        at(kOpenPoseHeatmaps + l.paf_x, ky, kx) = kGain * static_cast<float>(u.x());
        at(kOpenPoseHeatmaps + l.paf_y, ky, kx) = kGain * static_cast<float>(u.y());
      }
    }
  return w;
}

inline std::vector<int> OpenPoseHeatJoints() {
  std::vector<int> h(kOpenPoseHeatmaps, -1);
  for (int j = 0; j < kNumJoints; ++j) h[j] = j;
  return h;
}

inline void WriteOpenPoseCaffe(const std::filesystem::path& dir) {
  tiny::WriteFile((dir / "pose_deploy_linevec.prototxt").string(), R"(name: "tiny_openpose"
input: "image"
input_dim: 1
input_dim: 3
input_dim: 96
input_dim: 96
layer { name: "pool" type: "Pooling" bottom: "image" top: "pool"
        pooling_param { pool: AVE kernel_size: 4 stride: 4 } }
layer { name: "paint" type: "Convolution" bottom: "pool" top: "net_output"
        convolution_param { num_output: 57 kernel_size: 17 pad: 8 } }
)");
  tiny::CaffeBlob weights{{kOpenPoseChannels, 3, kKernel, kKernel}, PainterWeights(kOpenPoseChannels, OpenPoseHeatJoints(), true)};
  tiny::CaffeBlob bias{{kOpenPoseChannels}, std::vector<float>(kOpenPoseChannels, 0.0f)};
  tiny::WriteFile((dir / "pose_iter_440000.caffemodel").string(), tiny::CaffeModel({{"paint", {weights, bias}}}));
}

// Where the painter puts `joint` of the person whose spot fills map cell (cx, cy), in
// crop pixels.
inline Eigen::Vector2d PaintedJointCropPx(int cx, int cy, int joint) {
  return {(cx + kTemplate[joint][0] + 0.5) * kStride - 0.5, (cy + kTemplate[joint][1] + 0.5) * kStride - 0.5};
}

// Paints white (on `frame`, BGR) every source pixel that `view` shows inside map cell
// (cx, cy) of a kInput crop.
inline void PaintSpotThroughView(const CropView& view, int cx, int cy, cv::Mat3b* frame) {
  for (int y = 0; y < frame->rows; ++y)
    for (int x = 0; x < frame->cols; ++x) {
      const auto c = view.FromSource({x, y});
      if (!c) continue;
      const double mx = (c->x() + 0.5) / kStride, my = (c->y() + 0.5) / kStride;
      if (mx >= cx && mx < cx + 1 && my >= cy && my < cy + 1) (*frame)(y, x) = cv::Vec3b(255, 255, 255);
    }
}

}  // namespace panopose::tiny
