"""A minimal reader of TFLite model files (FlatBuffers), written for panopose.

Reads tables by field index (vtable slot = 4 + 2 * index) without generated code;
only what the MediaPipe pose models need: operator codes, one subgraph's tensors
and operators with their builtin options, buffers, and sparsity metadata.
"""
import struct

import numpy as np

# TensorType -> numpy dtype
TENSOR_TYPES = {0: np.float32, 1: np.float16, 2: np.int32, 3: np.uint8, 4: np.int64,
                6: np.bool_, 7: np.int16, 9: np.int8}

# BuiltinOperator codes used by the pose models (and a few neighbours, for messages).
OPS = {0: "ADD", 1: "AVERAGE_POOL_2D", 2: "CONCATENATION", 3: "CONV_2D",
       4: "DEPTHWISE_CONV_2D", 5: "DEPTH_TO_SPACE", 6: "DEQUANTIZE", 9: "FULLY_CONNECTED",
       14: "LOGISTIC", 17: "MAX_POOL_2D", 18: "MUL", 19: "RELU", 21: "RELU6",
       22: "RESHAPE", 23: "RESIZE_BILINEAR", 25: "SOFTMAX", 28: "TANH", 34: "PAD",
       39: "TRANSPOSE", 40: "MEAN", 41: "SUB", 54: "PRELU", 97: "RESIZE_NEAREST_NEIGHBOR",
       117: "HARD_SWISH", 124: "DENSIFY"}


class Table:
    """One FlatBuffers table at byte position `pos` of `buf`."""

    def __init__(self, buf, pos):
        self.buf = buf
        self.pos = pos
        vt = pos - struct.unpack_from("<i", buf, pos)[0]
        self.vt = vt
        self.vt_size = struct.unpack_from("<H", buf, vt)[0]

    def _field(self, index):
        slot = 4 + 2 * index
        if slot >= self.vt_size:
            return 0
        return struct.unpack_from("<H", self.buf, self.vt + slot)[0]

    def has(self, index):
        return self._field(index) != 0

    def scalar(self, index, fmt, default=0):
        off = self._field(index)
        if not off:
            return default
        return struct.unpack_from("<" + fmt, self.buf, self.pos + off)[0]

    def _indirect(self, index):
        off = self._field(index)
        if not off:
            return None
        p = self.pos + off
        return p + struct.unpack_from("<I", self.buf, p)[0]

    def table(self, index):
        p = self._indirect(index)
        return None if p is None else Table(self.buf, p)

    def string(self, index):
        p = self._indirect(index)
        if p is None:
            return ""
        n = struct.unpack_from("<I", self.buf, p)[0]
        return bytes(self.buf[p + 4:p + 4 + n]).decode("utf-8", "replace")

    def vector_raw(self, index):
        """(position of the first element, length) or (None, 0)."""
        p = self._indirect(index)
        if p is None:
            return None, 0
        return p + 4, struct.unpack_from("<I", self.buf, p)[0]

    def vector(self, index, fmt):
        p, n = self.vector_raw(index)
        if p is None:
            return []
        size = struct.calcsize("<" + fmt)
        return [struct.unpack_from("<" + fmt, self.buf, p + i * size)[0] for i in range(n)]

    def bytes_vector(self, index):
        p, n = self.vector_raw(index)
        if p is None:
            return b""
        return bytes(self.buf[p:p + n])

    def tables(self, index):
        p, n = self.vector_raw(index)
        if p is None:
            return []
        out = []
        for i in range(n):
            e = p + 4 * i
            out.append(Table(self.buf, e + struct.unpack_from("<I", self.buf, e)[0]))
        return out


class Tensor:
    def __init__(self, t):
        self.shape = t.vector(0, "i")
        self.type = t.scalar(1, "b", 0)
        self.buffer = t.scalar(2, "I", 0)
        self.name = t.string(3)
        self.sparsity = t.table(6)


class Operator:
    def __init__(self, t, opcodes):
        self.opcode_index = t.scalar(0, "I", 0)
        self.code = opcodes[self.opcode_index]
        self.name = OPS.get(self.code, "BUILTIN_%d" % self.code)
        self.inputs = t.vector(1, "i")
        self.outputs = t.vector(2, "i")
        self.options = t.table(4)  # the builtin options union value (or None)


class Model:
    """The first subgraph of a .tflite file."""

    def __init__(self, data):
        if len(data) < 8 or data[4:8] != b"TFL3":
            raise ValueError("not a TFLite file (no TFL3 identifier)")
        self.buf = memoryview(data)
        root = Table(self.buf, struct.unpack_from("<I", self.buf, 0)[0])
        opcodes = []
        for oc in root.tables(1):
            deprecated = oc.scalar(0, "b", 0)
            builtin = oc.scalar(3, "i", 0)
            if oc.string(1):
                raise ValueError("custom operator '%s' is not supported" % oc.string(1))
            opcodes.append(max(deprecated, builtin))
        self.buffers = [b.bytes_vector(0) for b in root.tables(4)]
        subgraphs = root.tables(2)
        if not subgraphs:
            raise ValueError("no subgraph")
        g = subgraphs[0]
        self.tensors = [Tensor(t) for t in g.tables(0)]
        self.inputs = g.vector(1, "i")
        self.outputs = g.vector(2, "i")
        self.operators = [Operator(o, opcodes) for o in g.tables(3)]

    def constant(self, index):
        """The tensor's constant data as a numpy array, or None when it has none."""
        t = self.tensors[index]
        data = self.buffers[t.buffer] if t.buffer < len(self.buffers) else b""
        if not data:
            return None
        dtype = TENSOR_TYPES.get(t.type)
        if dtype is None:
            raise ValueError("tensor %s: unsupported type %d" % (t.name, t.type))
        a = np.frombuffer(data, dtype=dtype)
        if t.sparsity is None:
            a = a.reshape(t.shape)
        return a.copy()
