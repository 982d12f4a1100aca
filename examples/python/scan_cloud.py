"""A scan-like surfel cloud with its own normals and point sizes, for the point-cloud path that
reads them instead of estimating (docs/points.md). No Debian package ships a scanned PLY, so this
makes one: N points uniformly at random over the bunny's surface (glmark2-data), each moved
along its normal by Gaussian noise (a scanner's range error), its normal the face's turned by a
few degrees, a size `psz` from the local sampling density, and a color from a procedural
pattern, written as a binary PLY of x y z nx ny nz red green blue psz.

    python3 examples/python/scan_cloud.py OUT.ply [N] [NOISE]

N defaults to 120000 points, NOISE to 0.2 of the mean spacing. numpy only.
"""

import sys

import numpy as np


def main():
    out = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 120000
    noise = float(sys.argv[3]) if len(sys.argv) > 3 else 0.2
    rng = np.random.default_rng(2002)
    v, f = [], []
    for line in open("/usr/share/glmark2/models/bunny.obj"):
        w = line.split()
        if w and w[0] == "v":
            v.append([float(x) for x in w[1:4]])
        elif w and w[0] == "f":
            f.append([int(x.split("/")[0]) - 1 for x in w[1:4]])
    v, f = np.array(v), np.array(f)
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    cross = np.cross(b - a, c - a)
    area = 0.5 * np.linalg.norm(cross, axis=1)
    face = rng.choice(len(f), size=n, p=area / area.sum())
    r1, r2 = rng.random(n), rng.random(n)
    s = np.sqrt(r1)
    p = (1 - s)[:, None] * a[face] + (s * (1 - r2))[:, None] * b[face] + (s * r2)[:, None] * c[face]
    normal = cross[face] / np.linalg.norm(cross[face], axis=1, keepdims=True)
    spacing = np.sqrt(area.sum() / n)
    p += normal * rng.normal(0, noise * spacing, n)[:, None]
    normal += rng.normal(0, 0.05, (n, 3))  # about 3 degrees
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    # Bands of color, sRGB-encoded as a scanner's camera would give them.
    band = (np.floor((p[:, 1] + 1) * 6) % 2)[:, None]
    color = np.where(band > 0, [[230, 120, 40]], [[60, 140, 220]]).astype(np.uint8)
    psz = np.full(n, 2.0 * spacing, dtype=np.float32)  # discs two spacings wide, as the reader's
    rec = np.dtype([("p", "<f4", 3), ("n", "<f4", 3), ("c", "u1", 3), ("psz", "<f4")])
    data = np.empty(n, rec)
    data["p"], data["n"], data["c"], data["psz"] = p, normal, color, psz
    header = (
        "ply\nformat binary_little_endian 1.0\ncomment a scan-like bunny (examples/python/scan_cloud.py)\n"
        f"element vertex {n}\nproperty float x\nproperty float y\nproperty float z\nproperty float nx\n"
        "property float ny\nproperty float nz\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
        "property float psz\nend_header\n"
    )
    with open(out, "wb") as fh:
        fh.write(header.encode() + data.tobytes())
    print(f"{n} points, spacing {spacing:.4g}, noise {noise * spacing:.3g}, psz {2 * spacing:.4g}: {out}")


if __name__ == "__main__":
    main()
