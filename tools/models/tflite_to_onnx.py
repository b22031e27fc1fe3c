#!/usr/bin/env python3
"""Converts a TFLite float model (the MediaPipe BlazePose landmark models) to ONNX
that OpenCV 4.6's cv::dnn can run. Written for panopose; see docs/detection.md.

Layout: TFLite is NHWC; the ONNX graph is NCHW throughout. The image input becomes
[1, C, H, W]; 4-D outputs are NCHW too ([1, 39, 64, 64] for the heatmap); 2-D
outputs keep their TFLite shape. Constant weights stored as FP16 behind DEQUANTIZE
are folded to FP32 (OpenCV rejects FP16 initialisers); sparse constants behind
DENSIFY are expanded. Clip uses the old attribute form (min/max attributes) that
OpenCV 4.6 reads.

Supported operators: ADD, CONCATENATION, CONV_2D, DEPTHWISE_CONV_2D,
DEPTH_TO_SPACE, DEQUANTIZE, DENSIFY, LOGISTIC, MAX_POOL_2D, AVERAGE_POOL_2D, PAD,
RELU, RELU6, RESHAPE, RESIZE_BILINEAR (each with its fused activation).

Usage: tflite_to_onnx.py input.tflite output.onnx
"""
import math
import os
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from tflite_reader import Model  # noqa: E402

# NHWC axis -> NCHW axis
NHWC_TO_NCHW_AXIS = {0: 0, 1: 2, 2: 3, 3: 1}


class ConversionError(Exception):
    pass


def same_pads(in_size, kernel, stride, dilation=1):
    """TensorFlow SAME padding: (begin, end), the extra pixel at the end."""
    out = math.ceil(in_size / stride)
    eff = (kernel - 1) * dilation + 1
    total = max((out - 1) * stride + eff - in_size, 0)
    return total // 2, total - total // 2


def densify(model, index):
    """Expands a sparse constant (TFLite SparsityParameters) to a dense array."""
    t = model.tensors[index]
    sp = t.sparsity
    values = np.frombuffer(model.buffers[t.buffer], dtype=np.float16 if t.type == 1 else np.float32)
    order = sp.vector(0, "i")
    block_map = sp.vector(1, "i")
    if block_map:
        raise ConversionError("tensor %s: block-sparse constants are not supported" % t.name)
    dims = sp.tables(2)
    rank = len(order)
    dense = np.zeros(t.shape, dtype=values.dtype)
    traversal_shape = [t.shape[order[i]] for i in range(rank)]

    def vec(dm, type_index, value_index):
        kind = dm.scalar(type_index, "B", 0)
        table = dm.table(value_index)
        fmt = {1: "i", 2: "H", 3: "B"}.get(kind)
        if table is None or fmt is None:
            raise ConversionError("tensor %s: bad sparse index vector" % t.name)
        return table.vector(0, fmt)

    meta = []
    for d, dm in enumerate(dims):
        fmt = dm.scalar(0, "b", 0)
        if fmt == 0:
            meta.append(("dense", dm.scalar(1, "i", 0) or traversal_shape[d]))
        else:
            meta.append(("csr", vec(dm, 2, 3), vec(dm, 4, 5)))
    counter = [0]

    def walk(level, prev_pos, coord):
        if level == rank:
            idx = [0] * rank
            for i in range(rank):
                idx[order[i]] = coord[i]
            dense[tuple(idx)] = values[counter[0]]
            counter[0] += 1
            return
        m = meta[level]
        if m[0] == "dense":
            for i in range(m[1]):
                walk(level + 1, prev_pos * m[1] + i, coord + [i])
        else:
            segments, indices = m[1], m[2]
            for p in range(segments[prev_pos], segments[prev_pos + 1]):
                walk(level + 1, p, coord + [indices[p]])

    walk(0, 0, [])
    return dense


class Converter:
    def __init__(self, model):
        self.m = model
        self.nodes = []
        self.initializers = []
        self.consts = {}  # tflite tensor index -> numpy value (folded constants)
        self.count = 0

    def name(self, index):
        return "t%d_%s" % (index, self.m.tensors[index].name.replace("/", "_").replace(":", "_"))

    def fresh(self, hint):
        self.count += 1
        return "%s__%d" % (hint, self.count)

    def init(self, array, hint):
        n = self.fresh(hint)
        self.initializers.append(numpy_helper.from_array(np.ascontiguousarray(array), n))
        return n

    def const(self, index):
        if index in self.consts:
            return self.consts[index]
        t = self.m.tensors[index]
        if t.sparsity is not None:
            return None
        return self.m.constant(index)

    def shape(self, index):
        return self.m.tensors[index].shape

    def node(self, op, inputs, outputs, **attrs):
        self.nodes.append(helper.make_node(op, inputs, outputs, name=self.fresh(op), **attrs))

    def activation(self, out_index, pre_name, fused):
        """Appends the fused activation; returns nothing (writes the tensor's name)."""
        out = self.name(out_index)
        if fused == 0:
            self.node("Identity", [pre_name], [out])
        elif fused == 1:
            self.node("Relu", [pre_name], [out])
        elif fused == 2:
            self.node("Clip", [pre_name], [out], min=-1.0, max=1.0)
        elif fused == 3:
            self.node("Clip", [pre_name], [out], min=0.0, max=6.0)
        elif fused == 4:
            self.node("Tanh", [pre_name], [out])
        else:
            raise ConversionError("unsupported fused activation %d" % fused)

    def act_input(self, index):
        """ONNX name of an activation (or constant) input, in NCHW for 4-D tensors."""
        c = self.const(index)
        if c is None:
            return self.name(index)
        c = c.astype(np.float32) if c.dtype == np.float16 else c
        if c.ndim == 4:
            c = c.transpose(0, 3, 1, 2)
        return self.init(c, "const")

    def convert(self):
        for op in self.m.operators:
            handler = getattr(self, "op_" + op.name, None)
            if handler is None:
                raise ConversionError("unsupported TFLite operator %s" % op.name)
            handler(op)
        return self.graph()

    # --- operators -------------------------------------------------------
    def op_DEQUANTIZE(self, op):
        src = op.inputs[0]
        c = self.const(src)
        if c is None and self.m.tensors[src].sparsity is not None:
            c = densify(self.m, src)
        if c is None:
            raise ConversionError("DEQUANTIZE of a non-constant tensor")
        self.consts[op.outputs[0]] = c.astype(np.float32)

    def op_DENSIFY(self, op):
        self.consts[op.outputs[0]] = densify(self.m, op.inputs[0])

    def conv_common(self, op, depthwise):
        o = op.options
        padding = o.scalar(0, "b", 0)
        stride_w, stride_h = o.scalar(1, "i", 1), o.scalar(2, "i", 1)
        if depthwise:
            fused = o.scalar(4, "b", 0)
            dil_w, dil_h = o.scalar(5, "i", 1), o.scalar(6, "i", 1)
        else:
            fused = o.scalar(3, "b", 0)
            dil_w, dil_h = o.scalar(4, "i", 1), o.scalar(5, "i", 1)
        w = self.const(op.inputs[1])
        if w is None:
            raise ConversionError("convolution weights must be constant")
        w = w.astype(np.float32)
        in_shape = self.shape(op.inputs[0])  # NHWC
        if depthwise:
            # [1, kh, kw, C * mult] -> [C * mult, 1, kh, kw]
            kh, kw = w.shape[1], w.shape[2]
            w_onnx = w.reshape(kh, kw, -1).transpose(2, 0, 1)[:, None, :, :]
            group = in_shape[3]
        else:
            kh, kw = w.shape[1], w.shape[2]
            w_onnx = w.transpose(0, 3, 1, 2)  # OHWI -> OIHW
            group = 1
        inputs = [self.name(op.inputs[0]), self.init(w_onnx, "w")]
        if len(op.inputs) > 2 and op.inputs[2] >= 0:
            b = self.const(op.inputs[2])
            inputs.append(self.init(b.astype(np.float32), "b"))
        if padding == 0:
            ph = same_pads(in_shape[1], kh, stride_h, dil_h)
            pw = same_pads(in_shape[2], kw, stride_w, dil_w)
            pads = [ph[0], pw[0], ph[1], pw[1]]
        else:
            pads = [0, 0, 0, 0]
        pre = self.fresh("conv")
        self.node("Conv", inputs, [pre], kernel_shape=[kh, kw], strides=[stride_h, stride_w],
                  dilations=[dil_h, dil_w], pads=pads, group=group)
        self.activation(op.outputs[0], pre, fused)

    def op_CONV_2D(self, op):
        self.conv_common(op, False)

    def op_DEPTHWISE_CONV_2D(self, op):
        self.conv_common(op, True)

    def pool(self, op, onnx_op):
        o = op.options
        padding = o.scalar(0, "b", 0)
        sw, sh, fw, fh = o.scalar(1, "i", 1), o.scalar(2, "i", 1), o.scalar(3, "i", 1), o.scalar(4, "i", 1)
        fused = o.scalar(5, "b", 0)
        in_shape = self.shape(op.inputs[0])
        if padding == 0:
            ph, pw = same_pads(in_shape[1], fh, sh), same_pads(in_shape[2], fw, sw)
            pads = [ph[0], pw[0], ph[1], pw[1]]
        else:
            pads = [0, 0, 0, 0]
        pre = self.fresh("pool")
        extra = {"count_include_pad": 0} if onnx_op == "AveragePool" else {}
        self.node(onnx_op, [self.name(op.inputs[0])], [pre], kernel_shape=[fh, fw],
                  strides=[sh, sw], pads=pads, **extra)
        self.activation(op.outputs[0], pre, fused)

    def op_MAX_POOL_2D(self, op):
        self.pool(op, "MaxPool")

    def op_AVERAGE_POOL_2D(self, op):
        self.pool(op, "AveragePool")

    def op_ADD(self, op):
        fused = op.options.scalar(0, "b", 0) if op.options is not None else 0
        pre = self.fresh("add")
        self.node("Add", [self.act_input(op.inputs[0]), self.act_input(op.inputs[1])], [pre])
        self.activation(op.outputs[0], pre, fused)

    def op_CONCATENATION(self, op):
        axis = op.options.scalar(0, "i", 0)
        fused = op.options.scalar(1, "b", 0)
        rank = len(self.shape(op.outputs[0]))
        if axis < 0:
            axis += rank
        if rank == 4:
            axis = NHWC_TO_NCHW_AXIS[axis]
        pre = self.fresh("concat")
        self.node("Concat", [self.act_input(i) for i in op.inputs], [pre], axis=axis)
        self.activation(op.outputs[0], pre, fused)

    def op_LOGISTIC(self, op):
        self.node("Sigmoid", [self.name(op.inputs[0])], [self.name(op.outputs[0])])

    def op_RELU(self, op):
        self.node("Relu", [self.name(op.inputs[0])], [self.name(op.outputs[0])])

    def op_RELU6(self, op):
        self.node("Clip", [self.name(op.inputs[0])], [self.name(op.outputs[0])], min=0.0, max=6.0)

    def op_PAD(self, op):
        p = self.const(op.inputs[1])
        if p is None or p.shape != (4, 2):
            raise ConversionError("PAD needs constant [4, 2] paddings")
        n, h, w, c = p[:, 0].tolist(), None, None, None
        begin = [int(p[0, 0]), int(p[3, 0]), int(p[1, 0]), int(p[2, 0])]
        end = [int(p[0, 1]), int(p[3, 1]), int(p[1, 1]), int(p[2, 1])]
        pads = self.init(np.array(begin + end, dtype=np.int64), "pads")
        self.node("Pad", [self.name(op.inputs[0]), pads], [self.name(op.outputs[0])], mode="constant")

    def op_RESHAPE(self, op):
        src = self.name(op.inputs[0])
        in_rank = len(self.shape(op.inputs[0]))
        out_shape = self.shape(op.outputs[0])
        if in_rank == 4:
            nhwc = self.fresh("to_nhwc")
            self.node("Transpose", [src], [nhwc], perm=[0, 2, 3, 1])
            src = nhwc
        shape = self.init(np.array(out_shape, dtype=np.int64), "shape")
        if len(out_shape) == 4:
            tmp = self.fresh("reshaped")
            self.node("Reshape", [src, shape], [tmp])
            self.node("Transpose", [tmp], [self.name(op.outputs[0])], perm=[0, 3, 1, 2])
        else:
            self.node("Reshape", [src, shape], [self.name(op.outputs[0])])

    def op_RESIZE_BILINEAR(self, op):
        o = op.options
        align = bool(o.scalar(2, "B", 0)) if o is not None else False
        half = bool(o.scalar(3, "B", 0)) if o is not None else False
        mode = "align_corners" if align else ("half_pixel" if half else "asymmetric")
        in_shape = self.shape(op.inputs[0])
        out_shape = self.shape(op.outputs[0])
        roi = self.init(np.array([], dtype=np.float32), "roi")
        scales = self.init(np.array([1.0, 1.0, out_shape[1] / in_shape[1], out_shape[2] / in_shape[2]],
                                    dtype=np.float32), "scales")
        self.node("Resize", [self.name(op.inputs[0]), roi, scales], [self.name(op.outputs[0])],
                  mode="linear", coordinate_transformation_mode=mode)

    def op_DEPTH_TO_SPACE(self, op):
        # TensorFlow's NHWC DepthToSpace is ONNX's DCR mode.
        block = op.options.scalar(0, "i", 1)
        self.node("DepthToSpace", [self.name(op.inputs[0])], [self.name(op.outputs[0])],
                  blocksize=block, mode="DCR")

    # --- graph -------------------------------------------------------------
    def graph(self):
        inputs = []
        for i in self.m.inputs:
            s = self.shape(i)
            nchw = [s[0], s[3], s[1], s[2]] if len(s) == 4 else s
            inputs.append(helper.make_tensor_value_info(self.name(i), TensorProto.FLOAT, nchw))
        outputs = []
        for i in self.m.outputs:
            s = self.shape(i)
            nchw = [s[0], s[3], s[1], s[2]] if len(s) == 4 else s
            final = self.m.tensors[i].name
            self.node("Identity", [self.name(i)], [final])
            outputs.append(helper.make_tensor_value_info(final, TensorProto.FLOAT, nchw))
        # Rename the graph input to the TFLite name (input_1) for readability.
        g = helper.make_graph(self.nodes, "panopose_converted", inputs, outputs, self.initializers)
        model = helper.make_model(g, producer_name="panopose tools/models/tflite_to_onnx.py",
                                  opset_imports=[helper.make_opsetid("", 11)])
        model.ir_version = 6
        return model


def main(argv):
    if len(argv) != 3:
        print(__doc__.strip().splitlines()[-1], file=sys.stderr)
        return 2
    with open(argv[1], "rb") as f:
        data = f.read()
    try:
        model = Converter(Model(data)).convert()
    except (ConversionError, ValueError) as e:
        print("tflite_to_onnx: %s: %s" % (argv[1], e), file=sys.stderr)
        return 1
    model.doc_string = ("Converted from %s by panopose (tools/models/tflite_to_onnx.py); "
                        "original model (c) Google LLC, Apache License 2.0." % os.path.basename(argv[1]))
    tmp = argv[2] + ".tmp"
    onnx.save(model, tmp)
    os.replace(tmp, argv[2])
    print("tflite_to_onnx: wrote %s (%d nodes, %d initialisers)"
          % (argv[2], len(model.graph.node), len(model.graph.initializer)))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
