#!/usr/bin/env python3
"""Writes the .mat seeds of the fuzz corpus (model_mat, run_mat, gain_file): small MATLAB v5
files, uncompressed so that mutations reach the tags and data, written by hand (no scipy) from
the format (MATLAB "MAT-File Format", level 5). Run from this folder; the output is committed."""
import math
import struct
import zlib

MI_INT8, MI_INT32, MI_UINT32, MI_DOUBLE, MI_MATRIX, MI_COMPRESSED, MI_UTF8 = 1, 5, 6, 9, 14, 15, 16
CLASS = {"cell": 1, "struct": 2, "char": 4, "double": 6, "int32": 12}


def element(kind, payload):
    pad = (-len(payload)) % 8
    return struct.pack("<II", kind, len(payload)) + payload + b"\0" * pad


def matrix(name, cls, dims, body, complex_=False):
    flags = CLASS[cls] | (0x800 if complex_ else 0)
    out = element(MI_UINT32, struct.pack("<II", flags, 0))
    out += element(MI_INT32, struct.pack("<%di" % len(dims), *dims))
    out += element(MI_INT8, name.encode())
    return element(MI_MATRIX, out + body)


def doubles(name, rows, complex_=False):
    """rows: list of lists (row major, as written); stored column major."""
    r, c = len(rows), (len(rows[0]) if rows else 0)
    data = [rows[i][j] for j in range(c) for i in range(r)]
    body = element(MI_DOUBLE, struct.pack("<%dd" % len(data), *data))
    if complex_:
        body += body
    return matrix(name, "double", [r, c], body, complex_)


def int32s(name, rows):
    r, c = len(rows), len(rows[0])
    data = [rows[i][j] for j in range(c) for i in range(r)]
    return matrix(name, "int32", [r, c], element(MI_INT32, struct.pack("<%di" % len(data), *data)))


def chars(name, text):
    return matrix(name, "char", [1, len(text)], element(MI_UTF8, text.encode()))


def cell(name, texts):
    return matrix(name, "cell", [1, len(texts)], b"".join(chars("", t) for t in texts))


def struct_(name):
    fields = element(MI_INT32, struct.pack("<i", 8)) + element(MI_INT8, b"A".ljust(8, b"\0"))
    return matrix(name, "struct", [1, 1], fields + doubles("", [[1.0]]))


def mat_file(*variables, compressed=False):
    header = b"MATLAB 5.0 MAT-file, fuzz corpus seed".ljust(116, b" ")
    header += b"\0" * 8 + struct.pack("<H", 0x0100) + b"IM"
    body = b"".join(variables)
    if compressed:
        # miCOMPRESSED elements are not padded to 8 bytes.
        body = b"".join(struct.pack("<II", MI_COMPRESSED, len(z)) + z
                        for z in map(zlib.compress, variables))
    return header + body


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


A = [[0.0, 1.0], [-4.0, -0.4]]
B = [[0.0], [1.0]]
C = [[1.0, 0.0], [0.0, 1.0]]
D = [[0.0], [0.0]]
model = [doubles("A", A), doubles("B", B), doubles("C", C), doubles("D", D)]
write("model_mat/valid_continuous.mat", mat_file(*model))
write("model_mat/valid_named_discrete.mat",
      mat_file(*model, doubles("Ts", [[0.004]]), cell("input_names", ["u"]),
               cell("output_names", ["y1", "y2"]), cell("state_names", ["x", "v"])))
write("model_mat/valid_disturbance_rigid.mat",
      mat_file(*model, doubles("Bw", [[0.0], [0.5]]), doubles("Dw", [[0.0], [0.0]]),
               cell("disturbance_names", ["gust"]), doubles("rigid_outputs", [[1.0], [0.0]])))
write("model_mat/valid_compressed.mat", mat_file(*model, compressed=True))
write("model_mat/broken_not_square.mat",
      mat_file(doubles("A", [[0.0, 1.0]]), doubles("B", B), doubles("C", C), doubles("D", D)))
write("model_mat/broken_nan.mat",
      mat_file(doubles("A", [[math.nan, 1.0], [0.0, 0.0]]), *model[1:]))
write("model_mat/broken_struct_object.mat", mat_file(struct_("sys")))
write("model_mat/broken_int32_a.mat", mat_file(int32s("A", [[0, 1], [2, 3]]), *model[1:]))
write("model_mat/broken_complex_b.mat",
      mat_file(model[0], doubles("B", B, complex_=True), *model[2:]))
write("model_mat/regress_rigid_outputs_empty.mat",
      mat_file(*model, matrix("rigid_outputs", "double", [2, 0], element(MI_DOUBLE, b""))))
write("model_mat/broken_truncated.mat", mat_file(*model)[:200])

N = 8
u = [[math.sin(0.7 * k)] for k in range(N)]
y = [[math.cos(0.3 * k), 0.1 * k] for k in range(N)]
run = [doubles("u", u), doubles("y", y), doubles("Ts", [[0.01]])]
write("run_mat/valid.mat", mat_file(*run))
write("run_mat/valid_named.mat",
      mat_file(*run, cell("input_names", ["aileron_cmd"]), cell("output_names", ["p", "q"])))
write("run_mat/broken_lengths.mat", mat_file(doubles("u", u[:5]), *run[1:]))
write("run_mat/broken_ts_negative.mat", mat_file(*run[:2], doubles("Ts", [[-0.01]])))
write("run_mat/broken_inf_sample.mat", mat_file(run[0], doubles("y", [[math.inf, 0.0]] + y[1:]),
                                                run[2]))
write("run_mat/broken_names.mat", mat_file(*run, cell("output_names", ["p"])))

G = [[0.01 * (i + 1) * (j + 1) for j in range(4)] for i in range(4)]
side = (b'\n--G.json--\n{"valid": true, "input_names": ["stabilator_cmd", "aileron_cmd", '
        b'"rudder_cmd", "throttle_cmd"], "output_names": ["a", "b", "c", "d"], '
        b'"modes": [{"frequency_hz": 5.6}]}')
write("gain_file/valid_with_side_file.mat", mat_file(doubles("G", G)) + side)
write("gain_file/valid_surfaces_only.mat", mat_file(doubles("G", G[:3])))
write("gain_file/broken_not_validated.mat",
      mat_file(doubles("G", G)) + b'\n--G.json--\n{"valid": false}')
write("gain_file/broken_shape.mat", mat_file(doubles("G", [row[:3] for row in G])))
write("gain_file/broken_nan.mat", mat_file(doubles("G", [[math.nan] * 4] + G[1:])))
