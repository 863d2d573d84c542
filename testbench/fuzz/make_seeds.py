#!/usr/bin/env python3
"""Writes the seed corpora of testbench/fuzz/corpus/<target>/ (docs/fuzzing.md, "Seeds").

The seeds are the project's own test inputs (data/, testbench/sweeps/*.json, docs/data/, the
examples inline in testbench/unit/) and a few valid and invalid variants of each format, small
enough (each under 64 KiB) that the GCC replay tests run in seconds. Run from anywhere:
`python3 testbench/fuzz/make_seeds.py`; it rewrites the seed files it names and leaves other
files in the corpus folders (crash regressions, libFuzzer's additions) alone. Standard library
only: PNG chunks are built with zlib, .npy headers by hand (numpy.lib.format).
"""
import pathlib
import re
import struct
import zlib

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "testbench" / "fuzz" / "corpus"


def put(target, name, data):
    if isinstance(data, str):
        data = data.encode()
    assert len(data) < 64 * 1024, (target, name, len(data))
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    (d / name).write_bytes(data)


# ---- MovingAI .map (testbench/unit/test_map_io.cpp, data/maps) ----
def movingai(rows, extra=""):
    return "type octile\nheight %d\nwidth %d\nmap\n%s" % (len(rows), len(rows[0]), extra) + "".join(
        r + "\n" for r in rows)


def berlin_crop(n):
    lines = (ROOT / "data" / "maps" / "Berlin_1_256.map").read_text().splitlines()
    rows = lines[4:4 + n]
    return movingai([r[:n] for r in rows])


m = "fuzz_movingai_map"
put(m, "valid_3x5", movingai(["@....", ".....", "....@"]))
put(m, "valid_all_chars", movingai([".GS@", "OTW."]))
put(m, "valid_crlf", movingai(["@.", ".@"]).replace("\n", "\r\n"))
put(m, "valid_width_first", "type octile\nwidth 2\nheight 1\nmap\n.@")
put(m, "valid_trailing_blank", "type octile\nheight 1\nwidth 2\nmap\n@.\n\n\n")
put(m, "valid_berlin_64", berlin_crop(64))
put(m, "bad_no_height", "type octile\nwidth 1\nmap\n.\n")
put(m, "bad_unknown_header", "type octile\nheight 1\nsize 3\nmap\n")
put(m, "bad_float", "type octile\nheight 2.5\nwidth 1\nmap\n")
put(m, "bad_overflow", "type octile\nheight 99999999999999999999\nwidth 3\nmap\n")
put(m, "bad_huge", "type octile\nheight 1000000000\nwidth 1000000000\nmap\n")
put(m, "bad_short_row", "type octile\nheight 2\nwidth 3\nmap\n...\n..\n")
put(m, "bad_char", "type octile\nheight 2\nwidth 3\nmap\n...\n.x.\n")
put(m, "bad_truncated", "type octile\nheight 3\nwidth 3\nmap\n...\n...\n")
put(m, "bad_extra_rows", "type octile\nheight 1\nwidth 3\nmap\n...\n...\n")

# ---- MovingAI .scen ----
s = "fuzz_scen"
ok = "0\tm.map\t5\t3\t0\t0\t4\t2\t4.82842712\n"
put(s, "valid_two_maps", "version 1\n" + ok + "1\tother.map\t5\t3\t4\t0\t0\t0\t4\n")
put(s, "valid_one", "version 1\n" + ok)
put(s, "valid_v10", "version 1.0\n1\tx.map\t2\t2\t0\t0\t1\t1\t1.41421356\n")
put(s, "valid_paths", "version 1\n0\tmaps/m.map\t5\t3\t0\t0\t4\t2\t4.8\n2\t../m.map\t5\t3\t1\t1\t2\t2\t1.4\n")
berlin_scen = (ROOT / "data" / "maps" / "Berlin_1_256.map.scen").read_text().splitlines(True)
put(s, "valid_berlin_head", "".join(berlin_scen[:40]))
put(s, "bad_version", "version 2\n" + ok)
put(s, "bad_no_version", ok)
put(s, "bad_fields", "version 1\n" + ok + "0\tm.map\t5\t3\t0\t0\t4\t2\n")
put(s, "bad_spaces", "version 1\n0 m.map 5 3 0 0 4 2 4.8\n")
put(s, "bad_blank_between", "version 1\n" + ok + "\n" + ok)
put(s, "bad_negative", "version 1\n0\tm.map\t5\t3\t-1\t0\t4\t2\t4.8\n")
put(s, "bad_length", "version 1\n0\tm.map\t5\t3\t0\t0\t4\t2\tabc\n")
put(s, "bad_outside", "version 1\n0\tm.map\t5\t3\t0\t0\t5\t2\t4.8\n")


# ---- PGM ----
def pgm5(w, h, maxval, samples):
    head = b"P5\n%d %d\n%d\n" % (w, h, maxval)
    if maxval > 255:
        return head + b"".join(struct.pack(">H", v) for v in samples)
    return head + bytes(samples)


def pgm2(w, h, maxval, samples, comment=""):
    return ("P2\n%s%d %d\n%d\n" % (comment, w, h, maxval) + " ".join(map(str, samples)) + "\n").encode()


p = "fuzz_pgm"
ros_rows = [0, 254, 128, 90, 89, 205, 206, 255]  # test_map_io.cpp: the trinary thresholds
put(p, "valid_p5_4x2", pgm5(4, 2, 255, ros_rows))
put(p, "valid_p5_16bit", pgm5(3, 2, 1000, [0, 1, 500, 999, 1000, 7]))
put(p, "valid_p2_comment", pgm2(4, 2, 255, ros_rows, "# a comment\n"))
put(p, "valid_p2_maxval1", pgm2(3, 1, 1, [0, 1, 0]))
put(p, "valid_p5_65535", pgm5(2, 1, 65535, [65535, 0]))
put(p, "bad_truncated", b"P5\n2 2\n255\n\x01")
put(p, "bad_maxval0", b"P5\n1 1\n0\n\x00")
put(p, "bad_above_maxval", pgm5(2, 1, 10, [5, 11]))
put(p, "bad_p2_above", pgm2(2, 1, 10, [5, 11]))
put(p, "bad_huge", b"P5\n100000 100000\n255\n\x00")
put(p, "bad_magic", b"P6\n1 1\n255\n\x00\x00\x00")
put(p, "bad_negative", b"P2\n2 1\n255\n-1 3\n")


# ---- PNG (PNG spec, ISO/IEC 15948: chunks of length, type, data, CRC-32) ----
def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def png(w, h, depth, colour, rows, plte=None, trns=None, interlace=0, crc_ok=True, iend=True):
    ihdr = struct.pack(">IIBBBBB", w, h, depth, colour, 0, 0, interlace)
    raw = b"".join(b"\x00" + r for r in rows)  # filter type 0 (None) on every row
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr)
    if plte is not None:
        out += chunk(b"PLTE", plte)
    if trns is not None:
        out += chunk(b"tRNS", trns)
    idat = chunk(b"IDAT", zlib.compress(raw))
    if not crc_ok:
        idat = idat[:-1] + bytes([idat[-1] ^ 1])
    out += idat
    if iend:
        out += chunk(b"IEND", b"")
    return out


g = "fuzz_png"
put(g, "valid_grey8", png(4, 2, 8, 0, [bytes([0, 254, 128, 90]), bytes([89, 205, 206, 255])]))
put(g, "valid_grey1", png(8, 2, 1, 0, [b"\xa5", b"\x0f"]))
put(g, "valid_grey4", png(4, 1, 4, 0, [b"\x0f\xa5"]))
put(g, "valid_grey16", png(2, 1, 16, 0, [b"\xff\xff\x00\x01"]))
put(g, "valid_rgb8", png(2, 1, 8, 2, [b"\xff\x00\x00\x00\xff\x00"]))
put(g, "valid_rgba8", png(3, 1, 8, 6, [bytes([255, 255, 255, 0, 255, 255, 255, 255, 150, 150, 150, 255])]))
put(g, "valid_grey_alpha16", png(1, 1, 16, 4, [b"\x12\x34\xff\xff"]))
put(g, "valid_palette_trns", png(3, 1, 8, 3, [b"\x00\x01\x02"], plte=b"\x00\x00\x00\xff\xff\xff\x80\x80\x80",
                                 trns=b"\xff\x00"))
put(g, "valid_palette2", png(4, 1, 2, 3, [b"\x1b"], plte=b"\x00\x00\x00\x55\x55\x55\xaa\xaa\xaa\xff\xff\xff"))
put(g, "valid_grey_trns", png(2, 1, 8, 0, [b"\x00\x07"], trns=b"\x00\x07"))
put(g, "valid_interlaced_1x1", png(1, 1, 8, 0, [b"\x42"], interlace=1))
put(g, "bad_crc", png(2, 1, 8, 0, [b"\x00\x07"], crc_ok=False))
put(g, "bad_no_iend", png(2, 1, 8, 0, [b"\x00\x07"], iend=False))
put(g, "bad_short_idat", png(4, 4, 8, 0, [b"\x00\x07"]))
put(g, "bad_huge", png(100000, 100000, 8, 0, [b"\x00"]))
put(g, "bad_zero_width", png(0, 1, 8, 0, [b""]))
put(g, "bad_depth", png(1, 1, 3, 0, [b"\x00"]))
put(g, "bad_palette_missing", png(1, 1, 8, 3, [b"\x00"]))
put(g, "bad_signature", b"\x89PNG\r\n\x1a\x00" + chunk(b"IHDR", b"\x00" * 13))


# ---- .npy (numpy.lib.format: magic, version, header length, padded dict, data) ----
def npy(descr, shape, data, major=1, fortran=False, align=64):
    shape_text = "(" + ", ".join(str(e) for e in shape) + ("," if len(shape) == 1 else "") + ")"
    d = "{'descr': '%s', 'fortran_order': %s, 'shape': %s, }" % (descr, "True" if fortran else "False", shape_text)
    prefix = 10 if major == 1 else 12
    pad = (-(prefix + len(d) + 1)) % align
    header = (d + " " * pad + "\n").encode("utf-8")
    size = struct.pack("<H", len(header)) if major == 1 else struct.pack("<I", len(header))
    return b"\x93NUMPY" + bytes([major, 0]) + size + header + data


n = "fuzz_npy"
put(n, "valid_grid_2d", npy("|u1", (3, 4), bytes([0, 1, 2, 3, 4, 0, 0, 1, 1, 0, 0, 0])))
put(n, "valid_grid_3d", npy("|u1", (2, 2, 2), bytes([0, 1, 0, 3, 0, 0, 2, 4])))
put(n, "valid_grid_1d", npy("|u1", (5,), bytes([0, 0, 3, 1, 0])))
put(n, "valid_field_le", npy("<f8", (2, 2), struct.pack("<4d", 0.0, 0.5, 1.0, float("nan"))))
put(n, "valid_field_be", npy(">f8", (3,), struct.pack(">3d", 1e-300, -0.0, float("inf"))))
put(n, "valid_v2", npy("|u1", (1, 2), b"\x00\x01", major=2))
put(n, "valid_v3", npy("<f8", (1,), struct.pack("<d", 2.0), major=3))
put(n, "valid_align16", npy("|u1", (2, 1), b"\x00\x03", align=16))
put(n, "bad_fortran", npy("|u1", (2, 2), b"\x00" * 4, fortran=True))
put(n, "bad_code", npy("|u1", (2,), b"\x00\x07"))
put(n, "bad_descr", npy("<i4", (1,), b"\x00" * 4))
put(n, "bad_truncated", npy("<f8", (4,), b"\x00" * 9))
put(n, "bad_scalar", npy("|u1", (), b"\x00"))
put(n, "bad_zero_extent", npy("|u1", (0, 3), b""))
put(n, "bad_huge", npy("|u1", (100000, 100000), b"\x00"))
put(n, "bad_version", b"\x93NUMPY\x04\x00\x10\x00{}              \n")
put(n, "bad_header_len", b"\x93NUMPY\x02\x00\xff\xff\xff\x7f{")

# ---- ROS map: YAML, the separator of fuzz_ros_map.cpp, then the image ----
SEP = b"\n#--image--\n"
r = "fuzz_ros_map"
img = pgm5(4, 2, 255, ros_rows)
yaml_full = ("# a ROS map\nimage: map.pgm   # relative to this file\nresolution: 0.050000\n"
             "origin: [-10.0, 2.5, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
put(r, "valid_trinary", yaml_full.encode() + SEP + img)
put(r, "valid_negate", b"image: map.pgm\nresolution: 1\norigin: [0, 0, 0]\nnegate: 1\n"
                       b"occupied_thresh: 0.65\nfree_thresh: 0.196\n" + SEP + img)
keys = ("resolution: 0.1\norigin: [1.0, 2.0, 1.5707963267948966]\nnegate: false\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.25\n")
rgba = png(3, 1, 8, 6, [bytes([255, 255, 255, 0, 255, 255, 255, 255, 150, 150, 150, 255])])
put(r, "valid_png_trinary", ("image: map.png\n" + keys).encode() + SEP + rgba)
put(r, "valid_png_scale", ("image: map.png\nmode: scale\n" + keys).encode() + SEP + rgba)
put(r, "valid_raw", ("image: map.pgm\nmode: raw\n" + keys).encode() + SEP + img)
put(r, "valid_quoted_doc", ("---\n# saved by a script\nfree_thresh: 0.196\nimage: 'map.pgm'\nmode: \"trinary\"\n"
                            "negate: 0\noccupied_thresh: 0.65\norigin: [0.0, 0.0, 0.0]\nresolution: 0.05\n").encode()
    + SEP + img)
put(r, "valid_block_list", ("image: map.pgm\nresolution: 0.05\norigin:\n  - 1\n  - 2\n  - 0\nnegate: 0\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n").encode() + SEP + img)
put(r, "bad_no_image_file", yaml_full.replace("map.pgm", "nothere.pgm").encode() + SEP + img)
put(r, "bad_no_separator", yaml_full)
put(r, "bad_unknown_key", ("Mode: raw\n" + yaml_full).encode() + SEP + img)
put(r, "bad_duplicate_key", (yaml_full + "negate: 1\n").encode() + SEP + img)
put(r, "bad_threshold", yaml_full.replace("0.65", "1.5").encode() + SEP + img)
put(r, "bad_syntax", b"image: [map.pgm\nresolution: {\n" + SEP + img)
put(r, "bad_truncated_image", yaml_full.encode() + SEP + b"P5\n2 2\n255\n\x01")
put(r, "bad_extension", yaml_full.replace("map.pgm", "map.bmp").encode() + SEP + img)
put(r, "bad_mapping_value", (yaml_full + "mode: {a: 1}\n").encode() + SEP + img)

# ---- sweep configs (testbench/sweeps/*.json; street maps point at the target's street.map) ----
c = "fuzz_sweep_config"
for f in sorted((ROOT / "testbench" / "sweeps").glob("*.json")):
    text = f.read_text()
    # Street maps resolve against the fuzz target's folder, which holds street.map.
    text = re.sub(r'"file": "[^"]*\.map"', '"file": "street.map"', text)
    put(c, "valid_" + f.stem, text)
put(c, "valid_minimal", '{"sweep": {"n": [16]}}')
put(c, "valid_street", '{"sweep": {"n": [8, 12], "map": [{"family": "street", "file": "street.map"}],'
                       ' "goal": ["corner"], "adc": ["ideal"]}}')
put(c, "valid_maze_closed", '{"sweep": {"n": [16], "map": [{"family": "maze", "corridor_width": [1, 2], '
                            '"closed": true}], "boundary": ["mixed(0.5)"]}}')
put(c, "bad_unknown_key", '{"sweep": {"n": [16], "nn": 3}}')
put(c, "bad_n_range", '{"sweep": {"n": [2, 2000]}}')
put(c, "bad_duplicate_key", '{"sweep": {"n": [16], "n": [32]}}')
put(c, "bad_too_many_runs", '{"sweep": {"n": [3,4,5,6,7,8,9,10,11,12], "adc_bits": [6,7,8,9,10,11,12,13,14],'
                            ' "mismatch_seed": [1,2,3,4,5,6,7,8,9,10], "a_vt_volt_um": [1,2,3,4,5,6,7,8,9,10],'
                            ' "v_gate_volt": [1,2,3,4,5,6,7,8,9,10], "c_node_farad": [1e-15, 2e-15]}}')
put(c, "bad_number_range", '{"sweep": {"n": [16]}, "settings": {"t_max_s": 1e999}}')
put(c, "bad_utf8", b'{"description": "\xff\xfe", "sweep": {"n": [16]}}')
put(c, "bad_no_map_file", '{"sweep": {"n": [16], "map": [{"family": "street", "file": "nothere.map"}]}}')
put(c, "bad_plots_empty", '{"sweep": {"n": [16]}, "plots": []}')
put(c, "bad_not_json", '{"sweep": {"n": [16]')

# ---- arm boxes (docs/data/arm_boxes.json, test_arm_model.cpp) ----
a = "fuzz_arm_boxes"
put(a, "valid_docs_boxes", (ROOT / "docs" / "data" / "arm_boxes.json").read_bytes())
put(a, "valid_list", '[{"min": [0, 0, 0], "max": [1, 1, 1]}, {"min": [-2, -2, -0.2], "max": [2, 2, -0.06]}]')
put(a, "valid_empty", '{"boxes": []}')
put(a, "valid_extreme", '[{"min": [-1.7e308, -1e-308, 0], "max": [1.7e308, 1e-308, 5e-324]}]')
put(a, "bad_two_coords", '{"boxes": [{"min": [0, 0, 0], "max": [1, 1, 1]}, {"min": [0, 0], "max": [1, 1, 1]}]}')
put(a, "bad_duplicate_min", '{"boxes": [{"min": [0, 0, 0], "max": [1, 1, 1], "min": [5, 5, 5]}]}')
put(a, "bad_min_above_max", '[{"min": [1, 0, 0], "max": [0, 1, 1]}]')
put(a, "bad_string", '[{"min": ["0", 0, 0], "max": [1, 1, 1]}]')
put(a, "bad_not_list", '{"boxes": 3}')
put(a, "bad_huge_number", '[{"min": [0, 0, 0], "max": [1e400, 1, 1]}]')
put(a, "bad_deep", "[" * 4000 + "]" * 4000)

# ---- sweep CSV: the header of this version (sweep_csv.cpp), rows, partial lines, legacy ----
COLUMNS = ["run_key", "group_key", "n", "boundary", "k", "map_family", "map", "goal", "process", "model",
           "v_gate_volt", "c_node_farad", "r_on_ohm", "adc_bits", "adc", "lsb_volt", "a_vt_volt_um",
           "mismatch_seed", "leakage", "status", "settled", "settle_tol_volt", "settling_time_s", "tau1_theory_s",
           "settle_theory_s", "settle_ratio", "steps", "free_cells", "reachable_cells", "valid_cells",
           "stuck_cells", "validity_percent", "min_drop_volt", "min_drop_lsb", "drop_p10_volt", "wall_s"]
header = ",".join(COLUMNS) + "\n"


def row(key, group, n, status="ok", adc=True, map_label="empty", settled="1", t="1e-05"):
    f = [key, group, str(n), "dirichlet", "", "empty", map_label, "center", "2um", "linear", "5", "1e-13",
         "1000", "10", "ideal", "0.001", "0", "", "0", status, settled, "0.0005", t, "1e-06", "2e-06", "5",
         "100", str(n * n), str(n * n), str(n * n), "0", "100", "0.001", "1", "0.002", "0.5"]
    if not adc:
        del f[COLUMNS.index("adc")]
    return ",".join(('"%s"' % x.replace('"', '""')) if ("," in x or '"' in x) else x for x in f) + "\n"


legacy_header = ",".join(col for col in COLUMNS if col != "adc") + "\n"
v = "fuzz_sweep_csv"
rows = row("a1", "g1", 16) + row("a2", "g1", 32, t="4e-05") + row("a3", "g1", 64, t="1.6e-04")
put(v, "valid_rows", header + rows)
put(v, "valid_header_only", header)
put(v, "valid_partial_last", header + rows + "a4,g1,128,dir")
put(v, "valid_partial_header", header[:40])
put(v, "valid_empty", "")
put(v, "valid_legacy", legacy_header + row("b1", "g2", 16, adc=False) + row("b2", "g2", 32, adc=False))
put(v, "valid_quoted", header + row("q1", "g3", 16, map_label="random(0.2,seed=1)", status='error: "x", y'))
put(v, "valid_not_settled", header + row("n1", "g4", 16, status="not_settled", settled="0", t=""))
put(v, "bad_other_header", "a,b,c\n1,2,3\n")
put(v, "bad_short_row", header + "a1,g1,16\n")
put(v, "bad_partial_too_wide", header + rows + ",".join(["x"] * 40))
put(v, "bad_binary", b"\x00\xff\n\x01")
put(v, "bad_crlf", (header + rows).replace("\n", "\r\n"))

# ---- APB bus: operation streams (the decoder is Driver::step in fuzz_apb_bus.cpp) ----
REG = {name: i for i, name in enumerate(
    ["ID", "VERSION", "CAPS_ARRAY", "CAPS_ADC", "CAPS_FEATURES", "CTRL", "STATUS", "ERROR", "ERROR_ADDR",
     "IRQ_ENABLE", "IRQ_STATUS", "GATE_DAC", "CLAMP_DAC", "SETTLE_CYCLES", "CELL_ADDR", "CELL_DATA", "ADC_NODE",
     "ADC_DATA", "BURST_ORIGIN", "BURST_END", "FIFO_DATA", "DESC_NODE", "DESC_RESULT", "DESC_CODES"])}


def xfer(write, reg, data_mode=3, data=b"", variant=None, addr=None):
    """A transfer: op 0, flags (bit 0 write, bits 1-2 address mode, bits 3-5 data mode, bit 6 variant)."""
    mode = 0 if addr is None else 3
    flags = int(write) | mode << 1 | data_mode << 3 | (0x40 if variant is not None else 0)
    where = bytes([REG[reg]]) if addr is None else struct.pack(">I", addr)
    return bytes([0, flags]) + where + (data if write else b"") + (b"" if variant is None else bytes([variant]))


def rd(reg, variant=None):
    return xfer(False, reg, variant=variant)


def node(v):  # data mode 7: a node index from two bytes
    return dict(data_mode=7, data=struct.pack(">H", v))


def cells(*codes):  # data mode 5: eight cell codes
    return dict(data_mode=5, data=bytes(codes + (0,) * (8 - len(codes))))


def bit(b):  # data mode 6: one bit
    return dict(data_mode=6, data=bytes([b]))


b = "fuzz_apb_bus"
put(b, "empty", b"")
put(b, "read_all", b"".join(rd(name) for name in REG))
put(b, "write_readback",
    xfer(True, "GATE_DAC", data_mode=1, data=b"\x0c") + rd("GATE_DAC")  # a small code, read back
    + xfer(True, "ID", data_mode=2, data=b"\x00\x00\x00\x01") + rd("ERROR") + rd("ERROR_ADDR")  # RO write
    + xfer(True, None, addr=0x1234567, data_mode=3) + rd("ERROR_ADDR") + rd("IRQ_STATUS")  # unmapped
    + xfer(True, "ERROR", data_mode=2, data=b"\x00\x00\x00\x7f") + rd("STATUS"))  # W1C
put(b, "cells_settle",
    xfer(True, "CELL_ADDR") + xfer(True, "CELL_DATA", **cells(3, 0, 1, 2, 4)) + rd("STATUS")
    + xfer(True, "SETTLE_CYCLES", data_mode=1, data=b"\x08") + xfer(True, "IRQ_ENABLE", **bit(0))
    + xfer(True, "CTRL", **bit(1)) + bytes([9, 5]) + rd("STATUS") + rd("IRQ_STATUS")
    + xfer(True, "CELL_ADDR") + rd("CELL_DATA") + xfer(True, "CTRL", **bit(0)) + rd("STATUS"))
put(b, "adc_burst",
    xfer(True, "ADC_NODE", **node(5)) + rd("ADC_DATA") + rd("ADC_NODE")
    + xfer(True, "BURST_ORIGIN", data_mode=1, data=b"\x01\x02") + xfer(True, "BURST_END", data_mode=1,
                                                                      data=b"\x03\x04")
    + xfer(True, "CTRL", **bit(2)) + rd("STATUS") + b"".join(rd("FIFO_DATA") for _ in range(13)))
put(b, "descent",
    xfer(True, "CELL_ADDR") + xfer(True, "CELL_DATA", **cells(3, 0, 0, 1)) + xfer(True, "DESC_NODE", **node(1))
    + rd("DESC_RESULT", variant=0x30) + rd("DESC_RESULT") + rd("DESC_CODES") + rd("DESC_NODE"))
put(b, "protocol",
    bytes([10, 1, 11, 0, 0, 0, 0])  # a setup phase (a write of GATE_DAC), then PSEL dropped
    + bytes([11, 0, 0, 0, 2])  # PENABLE without PSEL
    + bytes([12, 1, 11, 3, 1])  # an access phase without a setup phase
    + rd("GATE_DAC", variant=0x04 | 0x08) + bytes([REG["ID"]])  # PWRITE and PADDR changed in access
    + bytes([14, 4 | 1]) + rd("CELL_ADDR")  # PRESETn with a setup phase held
    + bytes([13]) + xfer(True, "ADC_NODE", **node(7)) + rd("ADC_DATA", variant=0x20))  # abandoned waits
