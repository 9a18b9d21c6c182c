#!/usr/bin/env python3
"""Check binary STL files: format, size, welding, watertightness, winding, slivers.

Usage: python3 check_stl.py [--table] FILE.stl [FILE.stl ...]

Standard library only. For each file:
  - format: 80-byte header, little-endian u32 triangle count, 50 bytes per
    triangle; the file size must be exactly 84 + 50 * count.
  - vertices are welded only when their three float32 coordinates are bitwise
    equal (the raw 12 bytes), so nothing is merged by tolerance.
  - every undirected edge must be used by exactly two triangles, once in each
    direction (closed, manifold at edges, consistently wound).
  - every vertex must have a single fan of triangles (no pinched vertices).
  - the signed volume must be positive (outward-facing winding).
  - reports the bounding box, the smallest triangle area and the smallest
    triangle height (2 * area / longest edge; small values are slivers).
  - counts planar faces: groups of edge-adjacent triangles whose normals agree
    (dot > 0.999) and whose far corners lie within 1e-4 mm of each other's plane.
  - counts vertices that are equal in value but not bitwise (e.g. 0.0 and
    -0.0), which a bitwise weld would leave apart.
Exit status is 1 if any file fails a check.
"""

import math
import struct
import sys


def read_binary_stl(path):
    with open(path, "rb") as f:
        data = f.read()
    problems = []
    if len(data) < 84:
        raise ValueError(f"{path}: {len(data)} bytes, too short for a binary STL")
    header = data[:80]
    (count,) = struct.unpack_from("<I", data, 80)
    expected = 84 + 50 * count
    if len(data) != expected:
        raise ValueError(
            f"{path}: size {len(data)} bytes, expected 84 + 50 * {count} = {expected}"
        )
    if header.lstrip().startswith(b"solid"):
        problems.append('header starts with "solid" (ambiguous with ASCII STL)')
    tris = []
    for i in range(count):
        rec = struct.unpack_from("<12fH", data, 84 + 50 * i)
        raw = data[84 + 50 * i + 12 : 84 + 50 * i + 48]
        corners = [raw[0:12], raw[12:24], raw[24:36]]
        tris.append((rec[0:3], corners, rec[12]))
    return header, count, len(data), tris, problems


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def cross(a, b):
    return (
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a):
    return math.sqrt(dot(a, a))


def check(path):
    header, count, size, tris, problems = read_binary_stl(path)
    index = {}
    points = []
    faces = []
    negzero = 0
    for _normal, corners, _attr in tris:
        face = []
        for c in corners:
            k = index.get(c)
            if k is None:
                k = len(points)
                index[c] = k
                p = struct.unpack("<3f", c)
                if any(v == 0.0 and math.copysign(1.0, v) < 0 for v in p):
                    negzero += 1
                points.append(p)
            face.append(k)
        faces.append(face)

    # Value-equal but bitwise-different positions (e.g. -0.0 vs 0.0).
    by_value = {}
    for p in points:
        by_value[p] = by_value.get(p, 0) + 1
    value_dupes = sum(n - 1 for n in by_value.values() if n > 1)

    # Degenerate index triangles (two corners welded together).
    degenerate = sum(1 for f in faces if len(set(f)) < 3)

    # Edge use: directed edge -> count.
    directed = {}
    for f in faces:
        for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])):
            directed[(a, b)] = directed.get((a, b), 0) + 1
    undirected = {}
    for (a, b), n in directed.items():
        key = (a, b) if a < b else (b, a)
        undirected[key] = undirected.get(key, 0) + n
    bad_edges = 0
    for (a, b), n in undirected.items():
        if not (n == 2 and directed.get((a, b), 0) == 1 and directed.get((b, a), 0) == 1):
            bad_edges += 1
    # Vertex manifoldness: the triangles round each vertex must form one fan,
    # i.e. the link edges (the opposite edge of each incident triangle) must
    # close into a single cycle. Only meaningful once the edges are manifold.
    link = {}
    for a, b, c in faces:
        link.setdefault(a, {})[b] = c
        link.setdefault(b, {})[c] = a
        link.setdefault(c, {})[a] = b
    pinched = 0
    if bad_edges == 0:
        for v, nxt in link.items():
            start = next(iter(nxt))
            k, steps = start, 0
            while True:
                k = nxt.get(k)
                steps += 1
                if k is None or k == start or steps > len(nxt):
                    break
            if k != start or steps != len(nxt):
                pinched += 1
    watertight = bad_edges == 0 and degenerate == 0 and pinched == 0

    # Geometry: bbox, areas, heights, volume, stored-normal agreement.
    lo = [min(p[i] for p in points) for i in range(3)]
    hi = [max(p[i] for p in points) for i in range(3)]
    min_area = math.inf
    min_height = math.inf
    min_tri = None
    volume6 = 0.0
    normal_disagree = 0
    for (normal, _c, _attr), f in zip(tris, faces):
        p0, p1, p2 = (points[k] for k in f)
        n = cross(sub(p1, p0), sub(p2, p0))
        area = 0.5 * norm(n)
        longest = max(norm(sub(p1, p0)), norm(sub(p2, p1)), norm(sub(p0, p2)))
        height = 2.0 * area / longest if longest > 0 else 0.0
        min_area = min(min_area, area)
        if height < min_height:
            min_height = height
            min_tri = (p0, p1, p2)
        volume6 += dot(p0, cross(p1, p2))
        if norm(normal) > 0 and norm(n) > 0 and dot(normal, n) <= 0:
            normal_disagree += 1
    volume = volume6 / 6.0

    planar = count_planar_faces(points, faces, undirected_pairs(faces))

    v = len(points)
    e = len(undirected)
    euler = v - e + count
    return {
        "file": path,
        "header": header.split(b"\0", 1)[0].decode("latin-1").strip(),
        "triangles": count,
        "size": size,
        "vertices": v,
        "edges": e,
        "euler": euler,
        "degenerate": degenerate,
        "bad_edges": bad_edges,
        "pinched": pinched,
        "watertight": watertight,
        "bbox_lo": lo,
        "bbox_hi": hi,
        "volume": volume,
        "min_area": min_area,
        "min_height": min_height,
        "normal_disagree": normal_disagree,
        "negzero_vertices": negzero,
        "value_dupes": value_dupes,
        "planar_faces": planar,
        "min_height_tri": min_tri,
        "problems": problems,
    }


def undirected_pairs(faces):
    """Map each undirected edge to the list of triangle indices using it."""
    edges = {}
    for t, f in enumerate(faces):
        for a, b in ((f[0], f[1]), (f[1], f[2]), (f[2], f[0])):
            edges.setdefault((a, b) if a < b else (b, a), []).append(t)
    return edges


def count_planar_faces(points, faces, edges, cos_tol=0.999, dist_tol=1e-4):
    parent = list(range(len(faces)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    normals = []
    for f in faces:
        p0, p1, p2 = (points[k] for k in f)
        n = cross(sub(p1, p0), sub(p2, p0))
        length = norm(n)
        normals.append(tuple(c / length for c in n) if length > 0 else None)
    for (a, b), ts in edges.items():
        if len(ts) != 2:
            continue
        s, t = ts
        ns, nt = normals[s], normals[t]
        if ns is None or nt is None or dot(ns, nt) < cos_tol:
            continue
        far_t = [k for k in faces[t] if k not in (a, b)]
        far_s = [k for k in faces[s] if k not in (a, b)]
        if not far_t or not far_s:
            continue
        base = points[a]
        d1 = abs(dot(ns, sub(points[far_t[0]], base)))
        d2 = abs(dot(nt, sub(points[far_s[0]], base)))
        if d1 <= dist_tol and d2 <= dist_tol:
            parent[find(s)] = find(t)
    return len({find(i) for i in range(len(faces))})


def fmt_box(r):
    d = [r["bbox_hi"][i] - r["bbox_lo"][i] for i in range(3)]
    return "%.2f x %.2f x %.2f" % tuple(d)


def main(argv):
    table = "--table" in argv
    files = [a for a in argv if a != "--table"]
    if not files:
        print(__doc__.strip())
        return 2
    failed = False
    results = []
    for path in files:
        try:
            r = check(path)
        except ValueError as err:
            print(f"FAIL {err}")
            failed = True
            continue
        ok = r["watertight"] and r["volume"] > 0 and not r["problems"]
        failed |= not ok
        results.append(r)
        if table:
            continue
        print(f"{r['file']}: {'OK' if ok else 'FAIL'}")
        print(f"  header            : {r['header']!r}")
        print(f"  size              : {r['size']} bytes = 84 + 50 * {r['triangles']}")
        print(f"  triangles         : {r['triangles']}")
        print(f"  vertices (welded) : {r['vertices']}   edges: {r['edges']}   V-E+F: {r['euler']}")
        print(f"  degenerate tris   : {r['degenerate']}")
        print(f"  bad edges         : {r['bad_edges']} (not used exactly twice, opposite directions)")
        print(f"  pinched vertices  : {r['pinched']} (triangles round it not one fan)")
        print(f"  watertight+wound  : {'yes' if r['watertight'] else 'no'}")
        print(
            "  bbox              : (%.3f, %.3f, %.3f) .. (%.3f, %.3f, %.3f)"
            % (*r["bbox_lo"], *r["bbox_hi"])
        )
        print(f"  bbox size         : {fmt_box(r)} mm")
        print(f"  volume            : {r['volume']:.3f} mm^3 ({'outward' if r['volume'] > 0 else 'INWARD or empty'} winding)")
        print(f"  min tri area      : {r['min_area']:.6g} mm^2")
        print(f"  min tri height    : {r['min_height']:.6g} mm")
        print(f"  normals disagree  : {r['normal_disagree']} (stored normal vs winding)")
        print(f"  planar faces      : {r['planar_faces']}")
        print("  thinnest triangle : " + "  ".join("(%.4f, %.4f, %.4f)" % p for p in r["min_height_tri"]))
        print(f"  -0.0 coordinates  : {r['negzero_vertices']} vertices")
        print(f"  value-equal, bitwise-different vertices: {r['value_dupes']}")
        for p in r["problems"]:
            print(f"  problem           : {p}")
    if table:
        print("| part | triangles | vertices | planar faces | bbox (mm) | watertight | min tri height (mm) | min tri area (mm²) | bytes |")
        print("|---|---:|---:|---:|---|---|---:|---:|---:|")
        for r in results:
            name = r["file"].rsplit("/", 1)[-1]
            print(
                f"| {name} | {r['triangles']} | {r['vertices']} | {r['planar_faces']} | {fmt_box(r)} | "
                f"{'yes' if r['watertight'] else 'no'} | {r['min_height']:.4g} | {r['min_area']:.4g} | {r['size']} |"
            )
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
