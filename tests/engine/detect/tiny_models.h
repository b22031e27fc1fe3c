// Tiny real model files written by the tests: protobuf wire format by hand, so no
// protobuf compiler or python package is needed. Caffe: a text prototxt + a binary
// NetParameter (.caffemodel) with the weights; ONNX: a ModelProto (opset 11).
#pragma once

#include <cstdint>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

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

}  // namespace panopose::tiny
