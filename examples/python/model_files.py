"""Five model files of the kinds public ones come as, each rendered alone, with no scene
(`splat render MODEL`): framed by splat's camera (or the file's own), in both mappings. Writes the
files to FOLDER, prints each one's covered share of the image, and draws the montage of
docs/scene-format.md ("Model files alone").

  - bunny.obj: the Stanford bunny of glmark2-data (no UVs, no materials: splat's checker);
  - box.gltf: a textured box whose sampler mirrors S and clamps T, as Khronos's BoxTextured;
  - colored.ply: a torus of vertex colours (red green blue bytes) and no texture;
  - part.stl: a machined-looking part (a cylinder with a torus round it), no UVs;
  - strip.glb: a binary glTF of one triangle strip with COLOR_0 and a camera node of its own.

    PYTHONPATH=build/python python3 examples/python/model_files.py FOLDER OUT.png [--quick]
"""

import json
import math
import os
import struct
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import splat

BUNNY = "/usr/share/glmark2/models/bunny.obj"


def torus(major, minor, nu, nv):
    """Vertices and triangles of a torus around +y."""
    verts, faces = [], []
    for i in range(nu):
        for j in range(nv):
            a, b = 2 * math.pi * i / nu, 2 * math.pi * j / nv
            r = major + minor * math.cos(b)
            verts.append((r * math.cos(a), minor * math.sin(b), r * math.sin(a)))
    for i in range(nu):
        for j in range(nv):
            p, q = i * nv + j, ((i + 1) % nu) * nv + j
            p1, q1 = i * nv + (j + 1) % nv, ((i + 1) % nu) * nv + (j + 1) % nv
            faces += [(p, p1, q), (q, p1, q1)]
    return verts, faces


def write_ply(path, verts, faces, colors):
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\ncomment made by splat's examples/python/model_files.py\n")
        f.write(f"element vertex {len(verts)}\nproperty float x\nproperty float y\nproperty float z\n")
        f.write("property uchar red\nproperty uchar green\nproperty uchar blue\n")
        f.write(f"element face {len(faces)}\nproperty list uchar int vertex_indices\nend_header\n")
        for v, c in zip(verts, colors):
            f.write("%g %g %g %d %d %d\n" % (*v, *c))
        for t in faces:
            f.write("3 %d %d %d\n" % t)


def write_stl(path, verts, faces):
    with open(path, "w") as f:
        f.write("solid part\n")
        for t in faces:
            f.write("facet normal 0 0 0\nouter loop\n")
            for k in t:
                f.write("vertex %g %g %g\n" % verts[k])
            f.write("endloop\nendfacet\n")
        f.write("endsolid part\n")


def cylinder(radius, height, n):
    verts, faces = [], []
    for i in range(n):
        a = 2 * math.pi * i / n
        verts += [(radius * math.cos(a), -height / 2, radius * math.sin(a)),
                  (radius * math.cos(a), height / 2, radius * math.sin(a))]
    for i in range(n):
        a, b, c, d = 2 * i, 2 * i + 1, (2 * i + 2) % (2 * n), (2 * i + 3) % (2 * n)
        faces += [(a, b, c), (b, d, c)]  # wound outwards
    # caps: fans round a centre vertex each
    bottom, top = len(verts), len(verts) + 1
    verts += [(0, -height / 2, 0), (0, height / 2, 0)]
    for i in range(n):
        a, c = 2 * i, (2 * i + 2) % (2 * n)
        faces += [(bottom, a, c), (top, c + 1, a + 1)]
    return verts, faces


def gltf_buffer(chunks):
    """(bytes, bufferViews) of chunks laid out one after the other, each 4-aligned."""
    data, views = b"", []
    for c in chunks:
        views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(c)})
        data += c + b"\0" * (-len(c) % 4)
    return data, views


def write_box(folder):
    """A unit box, 24 corners (each face its own UVs, u running 0 to 2 so its right half is the
    mirrored copy), a texture of an F (whose mirror image shows), sampler MIRRORED_REPEAT /
    CLAMP_TO_EDGE."""
    texture = os.path.join(folder, "box-texture.png")
    n = 128
    y, x = np.mgrid[0:n, 0:n] / n
    image = np.stack([0.95 - 0.4 * x, 0.75 + 0.2 * y, 0.35 + 0.3 * x * y], axis=-1)
    ink = np.zeros((n, n), bool)
    ink[int(0.2 * n):int(0.85 * n), int(0.25 * n):int(0.4 * n)] = True  # the F's stem
    ink[int(0.2 * n):int(0.32 * n), int(0.25 * n):int(0.78 * n)] = True  # its top bar
    ink[int(0.48 * n):int(0.58 * n), int(0.25 * n):int(0.65 * n)] = True  # its middle bar
    image[ink] = (0.1, 0.15, 0.45)
    plt.imsave(texture, np.clip(image, 0, 1))
    pos, uv, idx = [], [], []
    for axis in range(3):
        for sign in (-1, 1):
            u, v = [(axis + 1) % 3, (axis + 2) % 3]
            base = len(pos) // 3
            for (a, b), (s, t) in zip([(-1, -1), (1, -1), (1, 1), (-1, 1)], [(0, 1), (2, 1), (2, 0), (0, 0)]):
                p = [0.0, 0.0, 0.0]
                p[axis], p[u], p[v] = 0.5 * sign, 0.5 * a * sign, 0.5 * b
                pos += p
                uv += [s, t]
            idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    data, views = gltf_buffer([struct.pack(f"<{len(pos)}f", *pos), struct.pack(f"<{len(uv)}f", *uv),
                               struct.pack(f"<{len(idx)}H", *idx)])
    with open(os.path.join(folder, "box.bin"), "wb") as f:
        f.write(data)
    g = {"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}],
         "nodes": [{"mesh": 0, "rotation": [0.1, 0.3, 0.0, 0.95]}],
         "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 1}, "indices": 2, "material": 0}]}],
         "accessors": [{"bufferView": 0, "componentType": 5126, "count": 24, "type": "VEC3",
                        "min": [-0.5] * 3, "max": [0.5] * 3},
                       {"bufferView": 1, "componentType": 5126, "count": 24, "type": "VEC2"},
                       {"bufferView": 2, "componentType": 5123, "count": 36, "type": "SCALAR"}],
         "bufferViews": views, "buffers": [{"byteLength": len(data), "uri": "box.bin"}],
         "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
         "textures": [{"source": 0, "sampler": 0}], "images": [{"uri": "box-texture.png"}],
         "samplers": [{"wrapS": 33648, "wrapT": 33071}]}
    with open(os.path.join(folder, "box.gltf"), "w") as f:
        json.dump(g, f)


def write_strip(folder):
    """A ribbon as one TRIANGLE_STRIP with COLOR_0 along it, and a camera node looking at it."""
    n = 40
    pos, col = [], []
    for i in range(n):
        x = 2.0 * i / (n - 1) - 1
        for side in (-0.25, 0.25):
            pos += [x, side + 0.3 * math.sin(3 * x), 0.2 * math.cos(2 * x)]
            t = i / (n - 1)
            col += [t, 0.3, 1 - t]
    data, views = gltf_buffer([struct.pack(f"<{len(pos)}f", *pos), struct.pack(f"<{len(col)}f", *col)])
    g = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0, 1]}],
         "nodes": [{"mesh": 0}, {"camera": 0, "translation": [0.3, 0.4, 3.2]}],
         "cameras": [{"type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": 1.0, "znear": 0.05}}],
         "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "COLOR_0": 1}, "mode": 5}]}],
         "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2 * n, "type": "VEC3",
                        "min": [-1, -0.6, -0.2], "max": [1, 0.6, 0.2]},
                       {"bufferView": 1, "componentType": 5126, "count": 2 * n, "type": "VEC3"}],
         "bufferViews": views, "buffers": [{"byteLength": len(data)}]}
    js = json.dumps(g).encode()
    js += b" " * (-len(js) % 4)
    glb = struct.pack("<III", 0x46546C67, 2, 12 + 8 + len(js) + 8 + len(data))
    glb += struct.pack("<II", len(js), 0x4E4F534A) + js + struct.pack("<II", len(data), 0x004E4942) + data
    with open(os.path.join(folder, "strip.glb"), "wb") as f:
        f.write(glb)


def write_models(folder):
    os.makedirs(folder, exist_ok=True)
    models = []
    if os.path.exists(BUNNY):
        models.append(BUNNY)
    write_box(folder)
    models.append(os.path.join(folder, "box.gltf"))
    verts, faces = torus(1.0, 0.4, 64, 24)
    colors = [(int(127.5 + 127.5 * math.cos(math.atan2(z, x))), int(127.5 + 127.5 * math.sin(3 * math.atan2(z, x))),
               int(127.5 + 127.5 * y / 0.4)) for x, y, z in verts]
    write_ply(os.path.join(folder, "colored.ply"), verts, faces, colors)
    models.append(os.path.join(folder, "colored.ply"))
    cv, cf = cylinder(0.5, 1.6, 48)
    tv, tf = torus(0.75, 0.15, 48, 16)
    write_stl(os.path.join(folder, "part.stl"), cv + tv, cf + [(a + len(cv), b + len(cv), c + len(cv)) for a, b, c in tf])
    models.append(os.path.join(folder, "part.stl"))
    write_strip(folder)
    models.append(os.path.join(folder, "strip.glb"))
    return models


def main(folder, path, quick):
    models = write_models(folder)
    size = 160 if quick else 320
    sets = [f"camera.height={size}", f"camera.width={size}"]
    fig, axes = plt.subplots(2, len(models), figsize=(3.2 * len(models), 6.6))
    print("| model | mapping | covered share |")
    print("|---|---|---:|")
    for col, model in enumerate(models):
        for row, mapping in enumerate(("backward", "forward")):
            r = splat.render(model, mapping=mapping, set=sets)
            covered = float((r["alpha"] > 0).mean())
            print(f"| {os.path.basename(model)} | {mapping} | {100 * covered:.1f}% |")
            ax = axes[row][col]
            ax.imshow(np.clip(r["color"], 0, 1) ** (1 / 2.2))
            ax.set_title(f"{os.path.basename(model)}, {mapping}", fontsize=9)
            ax.axis("off")
    fig.tight_layout()
    fig.savefig(path, dpi=80)


if __name__ == "__main__":
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], "--quick" in sys.argv[3:])
