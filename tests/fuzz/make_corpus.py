#!/usr/bin/env python3
"""Writes the fuzz targets' fixed data directory (tests/fuzz/data) and their seed corpora
(tests/fuzz/corpus/<target>): small valid inputs, generated here or copied from ../shared/scenes
and CPython's imghdr test images. Re-running it rewrites the seeds it owns and leaves inputs added
by hand or by a fuzzing campaign alone. The EXR seeds are written by a nearfar build
(--nearfar, default build/apps/nearfar); without one they are skipped.

Usage: tests/fuzz/make_corpus.py [--nearfar PATH]
"""
import argparse
import base64
import glob
import json
import lzma
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SHARED = os.path.join(os.path.dirname(ROOT), "shared", "scenes")


def write(path, data):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def seed(target, name, data):
    write(os.path.join(HERE, "corpus", target, name), data)


def copy_seed(target, src, name=None, rewrite=None):
    """Copies `src` as a seed; `rewrite(text) -> text` first, for text seeds whose file references
    must point into the fixed data directory."""
    if not os.path.exists(src):
        print(f"make_corpus: skipped missing {src}", file=sys.stderr)
        return
    data = open(src, "rb").read()
    if rewrite:
        data = rewrite(data.decode()).encode()
    seed(target, name or os.path.basename(src), data)


def to_data_meshes(text):
    """Points every mesh a shared scene names (models/*.ply, the bunny) at the data directory's."""
    text = re.sub(r'"models/[^"]*\.ply"', '"mesh_bin.ply"', text)
    return re.sub(r'"[^"]*bun[^"]*\.ply\.xz"', '"mesh.ply.xz"', text)


# --- meshes -----------------------------------------------------------------------------------
QUAD_P = [(-1, 0, -1), (1, 0, -1), (1, 0, 1), (-1, 0, 1)]
QUAD_F = [(0, 1, 2), (0, 2, 3)]

OBJ_PLAIN = "# a quad\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nf 1 2 3 4\n"
OBJ_FULL = ("o quad\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
            "vn 0 1 0\ng a\nusemtl m\nf 1/1/1 2/2/1 3/3/1\nf -4/-4/-1 -2/-2/-1 -1/-1/-1\n")
OBJ_NORMALS = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nl 1 2\np 3\n"


def ply_ascii(normals=False, uvs=False, extra=False):
    props = ["x", "y", "z"] + (["nx", "ny", "nz"] if normals else []) + (["u", "v"] if uvs else [])
    head = ["ply", "format ascii 1.0", "comment fuzz seed", f"element vertex {len(QUAD_P)}"]
    head += [f"property float {p}" for p in props]
    if extra:
        head += ["property uchar red"]
    head += [f"element face {len(QUAD_F)}", "property list uchar int vertex_indices"]
    if extra:
        head += ["property int flags", "element edge 1", "property int vertex1", "property int vertex2"]
    head.append("end_header")
    body = []
    for i, p in enumerate(QUAD_P):
        row = list(p) + ([0, 1, 0] if normals else []) + ([i % 2, i // 2] if uvs else [])
        body.append(" ".join(str(v) for v in row) + (" 200" if extra else ""))
    for f in QUAD_F:
        body.append("3 " + " ".join(map(str, f)) + (" 7" if extra else ""))
    if extra:
        body.append("0 1")
    return "\n".join(head + body) + "\n"


def ply_binary(big_endian, normals=True, quad_faces=False):
    e = ">" if big_endian else "<"
    props = ["x", "y", "z"] + (["nx", "ny", "nz"] if normals else [])
    faces = [(0, 1, 2, 3)] if quad_faces else QUAD_F
    head = ["ply", f"format binary_{'big' if big_endian else 'little'}_endian 1.0",
            f"element vertex {len(QUAD_P)}"] + [f"property float {p}" for p in props]
    head += [f"element face {len(faces)}", "property list uint8 uint32 vertex_index", "end_header"]
    out = ("\n".join(head) + "\n").encode()
    for p in QUAD_P:
        out += struct.pack(e + "fff", *p) + (struct.pack(e + "fff", 0, 1, 0) if normals else b"")
    for f in faces:
        out += struct.pack(e + "B", len(f)) + struct.pack(e + f"{len(f)}I", *f)
    return out


def ply_binary_double_short():
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\n"
            "property double y\nproperty double z\nproperty short s\nelement face 1\n"
            "property list uchar ushort vertex_indices\nend_header\n").encode()
    body = b"".join(struct.pack("<dddh", *p, 5) for p in [(0, 0, 0), (1, 0, 0), (0, 1, 0)])
    return head + body + struct.pack("<B3H", 3, 0, 1, 2)


# --- images -----------------------------------------------------------------------------------
def png(width, height, channels, bit_depth=8):
    colour_type = {1: 0, 2: 4, 3: 2, 4: 6}[channels]
    raw = b""
    for y in range(height):
        raw += b"\0"
        for x in range(width):
            for c in range(channels):
                v = (x * 37 + y * 91 + c * 53) % 256
                raw += bytes([v]) if bit_depth == 8 else struct.pack(">H", v * 257)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw))
            + chunk(b"IEND", b""))


def tga(width, height, rle):
    header = struct.pack("<BBBHHBHHHHBB", 0, 0, 10 if rle else 2, 0, 0, 0, 0, 0, width, height, 24, 0)
    pixels = [bytes([(x * 40) % 256, (y * 60) % 256, 128]) for y in range(height) for x in range(width)]
    if not rle:
        return header + b"".join(pixels)
    body = b""
    for i in range(0, len(pixels), 2):  # alternate a run packet and a raw packet
        body += bytes([0x80 | 1]) + pixels[i] if i % 4 == 0 else bytes([1]) + pixels[i] + pixels[min(i + 1, len(pixels) - 1)]
    return header + body


def pfm(width, height, grey, big_endian):
    e = ">" if big_endian else "<"
    n = 1 if grey else 3
    header = f"{'Pf' if grey else 'PF'}\n{width} {height}\n{1.0 if big_endian else -1.0}\n".encode()
    values = [(i % 7) * 0.25 for i in range(width * height * n)]
    return header + struct.pack(e + f"{len(values)}f", *values)


# --- scenes -----------------------------------------------------------------------------------
CAMERA = {"origin": [0, 1, 3.5], "target": [0, 1, 0], "up": [0, 1, 0], "fov": 40, "resolution": [8, 6]}


def json_scenes():
    yield "example.json", {
        "camera": CAMERA,
        "materials": {"white": {"albedo": 0.75}, "red": {"albedo": [0.7, 0.1, 0.1]}},
        "shapes": [
            {"type": "box", "inward": True, "material": "white", "transform": {"translate": [0, 1, 0]}},
            {"type": "mesh", "file": "mesh.ply", "material": "red",
             "transform": [{"scale": 0.5}, {"rotate": [30, 0, 1, 0]}, {"translate": [0, -0.2, 0]}]},
            {"type": "rectangle", "emission": 10, "two_sided": True,
             "transform": [{"scale": 0.25}, {"rotate": [90, 1, 0, 0]}, {"translate": [0, 1.99, 0]}]}],
        "lights": [{"type": "directional", "direction": [0.3, -1, -0.2], "irradiance": 3}],
        "environment": {"radiance": [0.2, 0.25, 0.3]},
        "render": {"spp": 4, "integrator": "path"}}
    yield "all_shapes.json", {
        "camera": CAMERA,
        "shapes": [
            {"type": "triangles", "name": "tri", "positions": [0, 0, 0, 1, 0, 0, 0, 1, 0],
             "indices": [0, 1, 2], "normals": [0, 0, 1, 0, 0, 1, 0, 0, 1], "uvs": [0, 0, 1, 0, 0, 1],
             "material": {"albedo": 0.4, "albedo_texture": "tex.png"}},
            {"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "subdivisions": 1, "inward": False},
            {"type": "disk", "segments": 8, "transform": {"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}},
            {"type": "mesh", "file": "mesh.obj", "transform": {"scale": [1, 2, 3]}},
            {"type": "mesh", "file": "mesh_bin.ply"}],
        "lights": [{"type": "point", "position": [0, 2, 0], "intensity": [1, 2, 3]},
                   {"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "intensity": 5,
                    "cone_angle": 40, "cone_delta": 10},
                   {"type": "directional", "direction": [0, -1, 0], "angular_diameter": 0.53}],
        "environment": {"radiance": 1, "scale": 2, "file": "env.pfm", "mapping": "equal_area",
                        "transform": {"rotate": [90, 0, 1, 0]}}}
    yield "minimal.json", {"camera": {"origin": [0, 0, 5], "target": [0, 0, 0]},
                           "shapes": [{"type": "rectangle"}]}


PBRT_SMALL = """# a small pbrt-v4 scene that uses the fixed data directory
LookAt 0 1 4  0 1 0  0 1 0
Camera "perspective" "float fov" [45]
Film "rgb" "integer xresolution" [8] "integer yresolution" [6] "string filename" "out.exr"
Sampler "zsobol" "integer pixelsamples" 4
Integrator "volpath" "integer maxdepth" [5]
WorldBegin
LightSource "infinite" "rgb L" [0.1 0.1 0.1]
LightSource "distant" "point3 from" [0 5 0] "point3 to" [0 0 0] "blackbody L" 5500 "float scale" 2
LightSource "point" "point3 from" [1 2 1] "spectrum I" [400 1 700 2]
LightSource "spot" "point3 from" [0 3 0] "point3 to" [0 0 0] "float coneangle" 30 "float conedelta" 5
Texture "checks" "spectrum" "checkerboard" "float uscale" 4 "float vscale" 4
Texture "img" "spectrum" "imagemap" "string filename" "tex.png"
MakeNamedMaterial "white" "string type" "diffuse" "rgb reflectance" [0.7 0.7 0.7]
Material "diffuse" "texture reflectance" "checks"
AttributeBegin
  Translate 0 0 0
  Rotate 30 0 1 0
  Scale 2 2 2
  Shape "trianglemesh" "point3 P" [-1 0 -1 1 0 -1 1 0 1 -1 0 1] "integer indices" [0 1 2 0 2 3]
    "point2 uv" [0 0 1 0 1 1 0 1] "normal N" [0 1 0 0 1 0 0 1 0 0 1 0]
AttributeEnd
AttributeBegin
  NamedMaterial "white"
  AreaLightSource "diffuse" "rgb L" [4 4 4] "bool twosided" true
  Transform [1 0 0 0  0 1 0 0  0 0 1 0  0 2 0 1]
  Shape "bilinearmesh" "point3 P" [-0.2 0 -0.2 0.2 0 -0.2 -0.2 0 0.2 0.2 0 0.2]
AttributeEnd
ObjectBegin "thing"
  Material "diffuse" "texture reflectance" "img"
  Shape "sphere" "float radius" 0.3
  Shape "plymesh" "string filename" "mesh.ply"
ObjectEnd
ObjectInstance "thing"
AttributeBegin
  ConcatTransform [1 0 0 0 0 1 0 0 0 0 1 0 1 0 0 1]
  ReverseOrientation
  Shape "disk" "float radius" 0.5
  Shape "cylinder" "float radius" 0.1 "float zmin" 0 "float zmax" 1
AttributeEnd
Include "include.pbrt"
"""

PBRT_INCLUDE = 'AttributeBegin\n  Shape "plymesh" "string filename" "mesh_bin.ply"\nAttributeEnd\n'

PBRT_ENV = """LookAt 0 0 0  0 0 -1  0 1 0
Camera "perspective" "float fov" 60
WorldBegin
AttributeBegin
  Rotate -90 1 0 0
  LightSource "infinite" "string filename" "env.pfm" "float scale" 1.5
AttributeEnd
CoordinateSystem "here"
CoordSysTransform "here"
Material "coateddiffuse" "float roughness" 0.1 "string normalmap" "tex.png"
Shape "trianglemesh" "point3 P" [0 0 -2 1 0 -2 0 1 -2] "integer indices" [0 1 2]
"""


def gltf_scene(uri_buffer):
    positions = struct.pack("<9f", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    normals = struct.pack("<9f", 0, 0, 1, 0, 0, 1, 0, 0, 1)
    uvs = struct.pack("<6f", 0, 0, 1, 0, 0, 1)
    indices = struct.pack("<3H", 0, 1, 2) + b"\0\0"
    blob = positions + normals + uvs + indices
    doc = {
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0, 1, 2]}],
        "nodes": [
            {"mesh": 0, "translation": [0, 0, -3], "rotation": [0, 0, 0, 1], "scale": [1, 1, 1], "children": [3]},
            {"camera": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 2, 1]},
            {"extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"mesh": 0, "extensions": {"KHR_lights_punctual": {"light": 1}}}],
        "cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "aspectRatio": 1.5, "znear": 0.01}}],
        "extensionsUsed": ["KHR_lights_punctual", "KHR_materials_emissive_strength"],
        "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "directional", "intensity": 3, "color": [1, 1, 1]},
            {"type": "spot", "intensity": 10, "spot": {"innerConeAngle": 0.3, "outerConeAngle": 0.6}}]}},
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                    "indices": 3, "material": 0, "mode": 4}]}],
        "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.5, 0.3, 1],
                                                "baseColorTexture": {"index": 0}},
                       "emissiveFactor": [0.1, 0.1, 0.1], "doubleSided": True,
                       "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 2}}}],
        "textures": [{"source": 0}],
        "images": [{"uri": "tex.png"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": 3, "type": "SCALAR"}],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 36},
            {"buffer": 0, "byteOffset": 72, "byteLength": 24},
            {"buffer": 0, "byteOffset": 96, "byteLength": 6}],
        "buffers": [{"byteLength": len(blob)}],
    }
    if uri_buffer == "embedded":
        doc["buffers"][0]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(blob).decode()
    elif uri_buffer == "external":
        doc["buffers"][0]["uri"] = "buffer.bin"
    return doc, blob


def glb(doc, blob):
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    blob += b"\0" * (-len(blob) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(blob), 0x004E4942) + blob
    return struct.pack("<III", 0x46546C67, 2, 12 + len(chunks)) + chunks


def set_seed(integrator_index, lines):
    return bytes([integrator_index]) + "\n".join(lines).encode()


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--nearfar", default=os.path.join(ROOT, "build", "apps", "nearfar"))
    args = parser.parse_args()
    data = os.path.join(HERE, "data")

    # The fixed directory the loaders see.
    write(os.path.join(data, "mesh.obj"), OBJ_FULL)
    write(os.path.join(data, "mesh.ply"), ply_ascii(normals=True, uvs=True))
    write(os.path.join(data, "mesh_bin.ply"), ply_binary(big_endian=False))
    write(os.path.join(data, "mesh.ply.xz"), lzma.compress(ply_ascii().encode()))
    write(os.path.join(data, "tex.png"), png(4, 4, 3))
    write(os.path.join(data, "env.pfm"), pfm(8, 8, grey=False, big_endian=False))
    write(os.path.join(data, "include.pbrt"), PBRT_INCLUDE)
    _, blob = gltf_scene("external")
    write(os.path.join(data, "buffer.bin"), blob)

    for name, scene in json_scenes():
        seed("json_scene", name, json.dumps(scene, indent=1))
    copy_seed("json_scene", os.path.join(ROOT, "data", "default", "scene.json"), "default.json",
              to_data_meshes)

    for target in ("pbrt_scene", "pbrt_tokenizer"):
        seed(target, "small.pbrt", PBRT_SMALL)
        seed(target, "env.pbrt", PBRT_ENV)
        for name in ("cornell-box/bitterli-pbrt-v4", "veach-ajar", "living-room", "breakfast-room"):
            copy_seed(target, os.path.join(SHARED, name, "scene-v4.pbrt"), name.split("/")[0] + ".pbrt",
                      to_data_meshes)
    seed("pbrt_tokenizer", "escapes.pbrt", '"a\\n\\t\\"b\\\\" [ 1 -2.5e3 .5 +7 ] true false # c\n"\\101"\n')

    seed("obj", "plain.obj", OBJ_PLAIN)
    seed("obj", "full.obj", OBJ_FULL)
    seed("obj", "normals.obj", OBJ_NORMALS)
    for f in ("cbox_largebox.obj", "cbox_luminaire.obj"):
        copy_seed("obj", os.path.join(SHARED, "cornell-box", "mitsuba-cbox", "meshes", f))
    copy_seed("obj", os.path.join(SHARED, "cornell-box", "mcguire", "CornellBox-Original.obj"))

    seed("ply", "ascii.ply", ply_ascii())
    seed("ply", "ascii_normals_uvs.ply", ply_ascii(normals=True, uvs=True))
    seed("ply", "ascii_extra.ply", ply_ascii(extra=True))
    seed("ply", "binary_le.ply", ply_binary(big_endian=False))
    seed("ply", "binary_be_quad.ply", ply_binary(big_endian=True, normals=False, quad_faces=True))
    seed("ply", "binary_double_short.ply", ply_binary_double_short())
    for f in ("light.ply", "Mesh008.ply", "Mesh007.ply"):
        copy_seed("ply", os.path.join(SHARED, "veach-ajar", "models", f))

    for kind in ("embedded", "external"):
        doc, _ = gltf_scene(kind)
        seed("gltf", f"{kind}.gltf", json.dumps(doc, indent=1))
    doc, blob = gltf_scene("glb")
    seed("gltf", "binary.glb", glb(doc, blob))

    seed("pfm", "rgb_le.pfm", pfm(3, 2, grey=False, big_endian=False))
    seed("pfm", "rgb_be.pfm", pfm(2, 3, grey=False, big_endian=True))
    seed("pfm", "grey_le.pfm", pfm(4, 1, grey=True, big_endian=False))
    seed("pfm", "grey_be.pfm", pfm(1, 4, grey=True, big_endian=True))

    cpython = sorted(glob.glob("/root/.pyenv/versions/3.12*/lib/python3.12/test/imghdrdata")
                     + glob.glob("/usr/lib/python3*/test/imghdrdata"))
    if cpython:
        copy_seed("exr", os.path.join(cpython[0], "python.exr"), "cpython.exr")
        for f in ("python.png", "python.jpg", "python-raw.jpg", "python.bmp", "python.gif", "python.ppm"):
            copy_seed("ldr", os.path.join(cpython[0], f), "cpython_" + f.replace("python", "").lstrip("-."))
    seed("ldr", "rgb.png", png(5, 3, 3))
    seed("ldr", "grey_alpha.png", png(3, 3, 2))
    seed("ldr", "rgba16.png", png(2, 2, 4, bit_depth=16))
    seed("ldr", "grey16.png", png(3, 2, 1, bit_depth=16))
    seed("ldr", "raw.tga", tga(3, 2, rle=False))
    seed("ldr", "rle.tga", tga(4, 3, rle=True))

    if os.access(args.nearfar, os.X_OK):
        with tempfile.TemporaryDirectory() as tmp:
            scene = os.path.join(tmp, "scene.json")
            doc = dict(json_scenes().__next__()[1])
            doc["camera"] = dict(CAMERA, resolution=[4, 3])
            doc["shapes"] = [s for s in doc["shapes"] if s["type"] != "mesh"]
            write(scene, json.dumps(doc))
            out = os.path.join(tmp, "render.exr")
            subprocess.run([args.nearfar, "render", scene, "-o", out, "--spp", "1", "--threads", "1"],
                           check=True, capture_output=True)
            # RGB plus the albedo, normal and depth (one channel) AOV layers, ZIP-compressed.
            copy_seed("exr", out, "nearfar_aovs.exr")
    else:
        print(f"make_corpus: no {args.nearfar}; EXR seeds from nearfar skipped", file=sys.stderr)

    sets = [
        (0, ["max_depth=8", "light_samples=2"]),
        (1, ["rays=16", "secondary=path"]),
        (2, ["accuracy=0.2", "gradients=both", "prime_stride=4", "neighbour_clamp=true"]),
        (3, ["accuracy=0.3"]),
        (4, ["alpha=0.5", "near_solid_angle=0.01", "view=far", "far_directions=map",
             "record_max_radius=2"]),
        (5, ["near_resolution=32"]),
        (6, ["photons=[1,2]", "max_dpth=3"]),
        (4, ["visibility=raster", "hierarchy=true", "key=\"quoted\""]),
    ]
    for i, (index, lines) in enumerate(sets):
        seed("set_params", f"set_{i}", set_seed(index, lines))


if __name__ == "__main__":
    main()
