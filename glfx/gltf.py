"""glTF 2.0 in and out: meshes, node transforms, the camera, punctual lights, transmission materials.

:func:`load` reads a ``.gltf`` (JSON, buffers embedded as data URIs or in ``.bin`` files beside
it) or ``.glb`` file into a :class:`glfx.Scene`; :func:`save` writes a scene as a ``.gltf`` with
its buffer embedded, so a glfx scene opens in any glTF viewer. Only the standard library and
numpy are used (the format is JSON plus little-endian arrays).

Materials (glTF -> glfx):

==================================================  ============================================
glTF                                                glfx
==================================================  ============================================
``KHR_materials_transmission`` (factor > 0)         :class:`glfx.Glass` (fully transmissive)
``KHR_materials_ior.ior``                           ``Glass(ior=...)`` (default 1.5)
``KHR_materials_volume``: attenuationColor c,       ``absorption_color=c, absorption_depth=d``:
attenuationDistance d                               exactly glfx's colour at depth, T = c^(x/d)
``KHR_materials_dispersion.dispersion`` D            ``abbe = 20 / D`` (the extension's definition)
metallicFactor 1, roughnessFactor 0                 :class:`glfx.Mirror` (colour: baseColorFactor)
anything else                                       :class:`glfx.Diffuse` (albedo: baseColorFactor)
==================================================  ============================================

What glfx cannot map is named in one :class:`GltfWarning` per file (never dropped silently):
textures, rough or partly transmissive glass (glfx glass is smooth and fully transmissive),
thin-walled volumes (``thicknessFactor`` 0; a thickness > 0 marks a solid, and glfx follows the
mesh's own thickness, so its value is not needed), point and spot lights, orthographic
cameras, non-triangle primitives, sparse accessors, unknown extensions. On the way out, the
environment (glTF has none) and translucent materials are named the same way.

Conventions agree: glTF is right-handed, +Y up, a camera looks down its -Z, metres (world units).
"""
from __future__ import annotations

import base64
import json
import math
import struct
import warnings
from pathlib import Path

import numpy as np

from .errors import GlfxError

COMPONENTS = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
TYPE_SIZES = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4, "MAT2": 4, "MAT3": 9, "MAT4": 16}
MAPPED_EXTENSIONS = {"KHR_materials_transmission", "KHR_materials_volume", "KHR_materials_ior",
                     "KHR_materials_dispersion", "KHR_lights_punctual"}
MAX_BYTES = 1 << 30
"""Largest buffer read (1 GiB): a file that claims more is an error, not an allocation."""


class GltfError(GlfxError, ValueError):
    """A glTF file is malformed or uses what this reader cannot read; the message says what and where."""


class GltfWarning(UserWarning):
    """Something in a glTF file (or a scene written to one) has no glfx counterpart."""


# ----------------------------------------------------------------------------- reading

def _read_document(path: Path):
    data = path.read_bytes()
    if data[:4] == b"glTF":
        if len(data) < 20:
            raise GltfError(f"{path}: truncated GLB header")
        _, version, length = struct.unpack_from("<4sII", data, 0)
        if version != 2:
            raise GltfError(f"{path}: GLB version {version}; only glTF 2.0 is read")
        off, doc, blob = 12, None, None
        while off + 8 <= min(length, len(data)):
            n, kind = struct.unpack_from("<II", data, off)
            chunk = data[off + 8:off + 8 + n]
            if kind == 0x4E4F534A:
                doc = json.loads(chunk.decode("utf-8"))
            elif kind == 0x004E4942:
                blob = chunk
            off += 8 + n + (-n % 4)
        if doc is None:
            raise GltfError(f"{path}: GLB without a JSON chunk")
        return doc, blob
    try:
        return json.loads(data.decode("utf-8")), None
    except (UnicodeDecodeError, json.JSONDecodeError) as e:
        raise GltfError(f"{path}: not glTF JSON or GLB ({e})") from None


def _buffers(doc, path: Path, blob):
    out = []
    for i, b in enumerate(doc.get("buffers", [])):
        n = int(b.get("byteLength", 0))
        if not 0 <= n <= MAX_BYTES:
            raise GltfError(f"{path}: buffers[{i}].byteLength {n} is out of range")
        uri = b.get("uri")
        if uri is None:
            if blob is None:
                raise GltfError(f"{path}: buffers[{i}] has no uri and the file has no GLB binary chunk")
            data = blob
        elif uri.startswith("data:"):
            data = base64.b64decode(uri.split(",", 1)[1])
        else:
            f = (path.parent / uri).resolve()
            if path.parent.resolve() not in f.parents:
                raise GltfError(f"{path}: buffers[{i}].uri {uri!r} leaves the file's folder")
            if not f.is_file():
                raise GltfError(f"{path}: buffers[{i}].uri {uri!r}: no such file beside the glTF")
            data = f.read_bytes()
        if len(data) < n:
            raise GltfError(f"{path}: buffers[{i}] holds {len(data)} bytes, byteLength says {n}")
        out.append(memoryview(data)[:n])
    return out


def _accessor(doc, buffers, index, path, notes):
    try:
        a = doc["accessors"][index]
        dtype = np.dtype(COMPONENTS[a["componentType"]]).newbyteorder("<")
        k = TYPE_SIZES[a["type"]]
        count = int(a["count"])
    except (KeyError, IndexError, TypeError) as e:
        raise GltfError(f"{path}: accessors[{index}] is malformed ({e!r})") from None
    if "sparse" in a:
        notes.add(f"accessors[{index}] is sparse (read as its dense base only)")
    if "bufferView" not in a:
        return np.zeros((count, k), dtype)
    v = doc["bufferViews"][a["bufferView"]]
    buf = buffers[v["buffer"]]
    start = int(v.get("byteOffset", 0)) + int(a.get("byteOffset", 0))
    item = dtype.itemsize * k
    stride = int(v.get("byteStride", 0)) or item
    end = start + stride * (count - 1) + item if count else start
    if start < 0 or end > int(v.get("byteOffset", 0)) + int(v["byteLength"]) or end > len(buf):
        raise GltfError(f"{path}: accessors[{index}] reads past its buffer view")
    raw = np.frombuffer(buf, np.uint8, count=end - start, offset=start) if count else np.zeros(0, np.uint8)
    if stride == item:
        return raw.view(dtype).reshape(count, k).copy()
    rows = np.lib.stride_tricks.as_strided(raw, (count, item), (stride, 1))
    return np.ascontiguousarray(rows).view(dtype).reshape(count, k)


def _local_matrix(node):
    if "matrix" in node:
        return np.asarray(node["matrix"], np.float64).reshape(4, 4).T          # column-major
    t = np.asarray(node.get("translation", (0, 0, 0)), np.float64)
    x, y, z, w = node.get("rotation", (0, 0, 0, 1))
    r = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = r * np.asarray(node.get("scale", (1, 1, 1)), np.float64)
    m[:3, 3] = t
    return m


def _material(doc, index, notes):
    from .materials import Diffuse, Glass, Mirror
    if index is None:
        return Diffuse()
    m = doc["materials"][index]
    label = f"materials[{index}] ({m.get('name', 'unnamed')})"
    pbr = m.get("pbrMetallicRoughness", {})
    ext = m.get("extensions", {})
    for name in sorted(set(ext) - MAPPED_EXTENSIONS):
        notes.add(f"{label}: extension {name}")
    for tex in ("baseColorTexture", "metallicRoughnessTexture"):
        if tex in pbr:
            notes.add(f"{label}: {tex} (textures are not read)")
    for tex in ("normalTexture", "occlusionTexture", "emissiveTexture"):
        if tex in m:
            notes.add(f"{label}: {tex} (textures are not read)")
    if any(m.get("emissiveFactor", (0, 0, 0))):
        notes.add(f"{label}: emissiveFactor")
    base = [float(c) for c in pbr.get("baseColorFactor", (1, 1, 1, 1))[:3]]
    tr = ext.get("KHR_materials_transmission", {})
    factor = float(tr.get("transmissionFactor", 0.0))
    if factor > 0:
        if factor < 1:
            notes.add(f"{label}: transmissionFactor {factor:g} (glfx glass transmits fully: read as 1)")
        if "transmissionTexture" in tr:
            notes.add(f"{label}: transmissionTexture")
        if float(pbr.get("roughnessFactor", 1.0)) > 0:
            notes.add(f"{label}: roughnessFactor {float(pbr.get('roughnessFactor', 1.0)):g} on glass "
                      "(glfx glass is smooth)")
        if any(c < 1 for c in base):
            notes.add(f"{label}: baseColorFactor {base} tints the transmission (not mapped; use attenuationColor)")
        ior = float(ext.get("KHR_materials_ior", {}).get("ior", 1.5))
        kw = {}
        vol = ext.get("KHR_materials_volume", {})
        if vol:
            if float(vol.get("thicknessFactor", 0.0)) == 0.0:
                notes.add(f"{label}: KHR_materials_volume with thicknessFactor 0 is thin-walled (glfx refracts "
                          "through the mesh as a solid)")
            if "thicknessTexture" in vol:
                notes.add(f"{label}: thicknessTexture (glfx follows the mesh's own thickness)")
            color = [float(c) for c in vol.get("attenuationColor", (1, 1, 1))]
            dist = vol.get("attenuationDistance")
            if dist is not None and any(c < 1 for c in color):
                kw.update(absorption_color=tuple(color), absorption_depth=float(dist))
        disp = float(ext.get("KHR_materials_dispersion", {}).get("dispersion", 0.0))
        if disp > 0:
            kw["abbe"] = 20.0 / disp
        return Glass(ior=ior, name=m.get("name"), **kw)
    metal, rough = float(pbr.get("metallicFactor", 1.0)), float(pbr.get("roughnessFactor", 1.0))
    if metal >= 1.0 and rough == 0.0:
        return Mirror(tuple(min(max(c, 0.0), 1.0) for c in base))
    if metal > 0:
        notes.add(f"{label}: metallicFactor {metal:g} with roughnessFactor {rough:g} (read as diffuse)")
    return Diffuse(tuple(min(max(c, 0.0), 1.0) for c in base))


def load(path, *, environment=None):
    """A glTF 2.0 file as a :class:`glfx.Scene`.

    Parameters
    ----------
    path : str or Path
        ``.gltf`` or ``.glb``. Buffers are data URIs, the GLB binary chunk, or files beside it.
    environment : glfx.Environment, optional
        glTF holds no environment; default the procedural ``studio``.

    Returns
    -------
    Scene
        One object per triangle primitive of each node's mesh (world transform of the node);
        the first camera of the scene (or the default camera, framing the objects); the
        directional lights of ``KHR_lights_punctual`` (colour x intensity). What is not mapped
        is named in one :class:`GltfWarning`.

    Raises
    ------
    GltfError
        A malformed file (the message names the entry).
    """
    import trimesh

    from .scene import Camera, Environment, Light, Object, Scene
    path = Path(path)
    doc, blob = _read_document(path)
    if not str(doc.get("asset", {}).get("version", "")).startswith("2"):
        raise GltfError(f"{path}: asset.version {doc.get('asset', {}).get('version')!r}; only glTF 2.0 is read")
    for name in doc.get("extensionsRequired", []):
        if name not in MAPPED_EXTENSIONS:
            raise GltfError(f"{path}: requires extension {name}, which glfx cannot read")
    buffers = _buffers(doc, path, blob)
    notes: set = set()
    nodes = doc.get("nodes", [])
    scene_index = doc.get("scene", 0)
    roots = doc["scenes"][scene_index]["nodes"] if doc.get("scenes") else list(range(len(nodes)))
    objects, lights, cameras = [], [], []
    lights_ext = doc.get("extensions", {}).get("KHR_lights_punctual", {}).get("lights", [])
    stack = [(i, np.eye(4)) for i in roots]
    seen = 0
    while stack:
        i, parent = stack.pop(0)
        seen += 1
        if seen > 100000:
            raise GltfError(f"{path}: the node hierarchy is cyclic or too large")
        node = nodes[i]
        world = parent @ _local_matrix(node)
        stack += [(c, world) for c in node.get("children", [])]
        if "mesh" in node:
            mesh = doc["meshes"][node["mesh"]]
            for k, prim in enumerate(mesh.get("primitives", [])):
                if prim.get("mode", 4) != 4:
                    notes.add(f"meshes[{node['mesh']}].primitives[{k}]: mode {prim.get('mode')} (only triangles)")
                    continue
                if "targets" in prim:
                    notes.add(f"meshes[{node['mesh']}].primitives[{k}]: morph targets")
                v = _accessor(doc, buffers, prim["attributes"]["POSITION"], path, notes).astype(np.float64)
                f = (_accessor(doc, buffers, prim["indices"], path, notes).reshape(-1, 3) if "indices" in prim
                     else np.arange(len(v)).reshape(-1, 3)).astype(np.int64)
                if f.size and (f.min() < 0 or f.max() >= len(v)):
                    raise GltfError(f"{path}: meshes[{node['mesh']}].primitives[{k}] indexes past its vertices")
                tm = trimesh.Trimesh(v, f, process=True)
                name = node.get("name") or mesh.get("name")
                objects.append(Object(tm, _material(doc, prim.get("material"), notes), world,
                                      name=name if len(mesh["primitives"]) == 1 else f"{name or 'mesh'}[{k}]"))
        if "camera" in node:
            cameras.append((doc["cameras"][node["camera"]], world))
        li = node.get("extensions", {}).get("KHR_lights_punctual", {}).get("light")
        if li is not None:
            spec = lights_ext[li]
            if spec.get("type") != "directional":
                notes.add(f"KHR_lights_punctual lights[{li}]: a {spec.get('type')} light (only directional)")
            else:
                d = -world[:3, 2]
                c = np.asarray(spec.get("color", (1, 1, 1)), np.float64) * float(spec.get("intensity", 1.0))
                lights.append(Light(direction=tuple(d / np.linalg.norm(d)), color=tuple(c)))
    if len(doc.get("skins", [])) or len(doc.get("animations", [])):
        notes.add("skins and animations (the first frame's rest pose is read)")
    camera = None
    if cameras:
        cam, world = cameras[0]
        if len(cameras) > 1:
            notes.add(f"{len(cameras)} cameras (the first is used)")
        if cam.get("type") != "perspective":
            notes.add(f"a {cam.get('type')} camera (read as a 40 degree perspective one)")
            fov = 40.0
        else:
            fov = math.degrees(float(cam["perspective"]["yfov"]))
        eye = world[:3, 3]
        fwd = -world[:3, 2] / np.linalg.norm(world[:3, 2])
        up = world[:3, 1] / np.linalg.norm(world[:3, 1])
        camera = Camera(eye=tuple(eye), target=tuple(eye + fwd), up=tuple(up), fov_y=fov)
    if notes:
        warnings.warn(f"{path.name}: glfx cannot map: " + "; ".join(sorted(notes)), GltfWarning, stacklevel=2)
    env = environment or Environment.procedural("studio")
    return Scene(camera=camera or Camera(), environment=env, objects=objects, lights=lights)


# ----------------------------------------------------------------------------- writing

def _material_doc(m, notes, i):
    from .materials import Diffuse, Glass, Mirror
    if isinstance(m, Glass):
        ext = {"KHR_materials_transmission": {"transmissionFactor": 1.0},
               "KHR_materials_ior": {"ior": float(m.ior_d)},
               "KHR_materials_volume": {"thicknessFactor": 1.0}}
        if not isinstance(m.ior, (int, float)) and m.abbe is None:
            notes.add(f"object {i}: per-channel or catalogue ior {m.ior!r} (written as n_d and its Abbe number)")
        if m.absorption_color is not None:
            ext["KHR_materials_volume"].update(attenuationColor=list(m.absorption_color),
                                               attenuationDistance=float(m.absorption_depth))
        if m.dispersive:
            n_f, n_d, n_c = (float(np.mean(m.ior_at(w))) for w in (486.13, 587.56, 656.27))
            abbe = m.abbe or ((n_d - 1.0) / (n_f - n_c) if n_f > n_c else None)
            if abbe:
                ext["KHR_materials_dispersion"] = {"dispersion": 20.0 / float(abbe)}
        d = {"pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1], "metallicFactor": 0.0, "roughnessFactor": 0.0},
             "extensions": ext}
    elif isinstance(m, Mirror):
        d = {"pbrMetallicRoughness": {"baseColorFactor": [*m.color, 1.0], "metallicFactor": 1.0, "roughnessFactor": 0.0}}
    elif isinstance(m, Diffuse):
        d = {"pbrMetallicRoughness": {"baseColorFactor": [*m.color, 1.0], "metallicFactor": 0.0, "roughnessFactor": 1.0}}
        if m.checker is not None:
            notes.add(f"object {i}: the checker (written as its first albedo)")
    else:
        notes.add(f"object {i}: a {type(m).__name__} material (written as grey diffuse)")
        d = {"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.8, 0.8, 1.0], "metallicFactor": 0.0}}
    if getattr(m, "name", None):
        d["name"] = m.name
    return d


def _look_rotation(forward, up):
    """Unit quaternion (x, y, z, w) of the rotation whose -Z is ``forward`` and Y is toward ``up``."""
    z = -np.asarray(forward, np.float64)
    z /= np.linalg.norm(z)
    u = np.asarray(up, np.float64)
    x = np.cross(u, z)
    if np.linalg.norm(x) < 1e-12:
        x = np.cross((1.0, 0.0, 0.0) if abs(z[0]) < 0.9 else (0.0, 1.0, 0.0), z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    r = np.stack([x, y, z], 1)
    w = math.sqrt(max(0.0, 1.0 + r[0, 0] + r[1, 1] + r[2, 2])) / 2.0
    if w > 1e-6:
        q = ((r[2, 1] - r[1, 2]) / (4 * w), (r[0, 2] - r[2, 0]) / (4 * w), (r[1, 0] - r[0, 1]) / (4 * w), w)
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = math.sqrt(max(0.0, 1.0 + r[i, i] - r[j, j] - r[k, k])) * 2.0
        q = [0.0, 0.0, 0.0, (r[k, j] - r[j, k]) / s]
        q[i], q[j], q[k] = s / 4.0, (r[j, i] + r[i, j]) / s, (r[k, i] + r[i, k]) / s
    return [float(c) for c in q]


def save(scene, path, *, aspect: float = 4.0 / 3.0) -> Path:
    """Write ``scene`` as glTF 2.0 (``.gltf``, one embedded buffer).

    Parameters
    ----------
    scene : Scene
    path : str or Path
        Written as ``.gltf`` JSON (the suffix is not changed).
    aspect : float, default 4/3
        The camera's aspectRatio (glfx chooses it per render).

    Returns
    -------
    Path
        ``path``. What glTF cannot hold (the environment, checkers, translucent materials) is
        named in one :class:`GltfWarning`.
    """
    path = Path(path)
    notes = {f"the {scene.environment.kind} environment {scene.environment.name!r} (glTF has none)"}
    blob, views, accessors, meshes, nodes, materials = bytearray(), [], [], [], [], []

    def add(array, target, kind):
        a = np.ascontiguousarray(array)
        while len(blob) % 4:
            blob.append(0)
        views.append({"buffer": 0, "byteOffset": len(blob), "byteLength": a.nbytes, "target": target})
        blob.extend(a.tobytes())
        acc = {"bufferView": len(views) - 1, "componentType": 5126 if a.dtype == np.float32 else 5125,
               "count": len(a), "type": kind}
        if kind == "VEC3":
            acc.update(min=a.min(0).tolist(), max=a.max(0).tolist())
        accessors.append(acc)
        return len(accessors) - 1

    for i, o in enumerate(scene.objects):
        pos = add(np.asarray(o.mesh.vertices, np.float32), 34962, "VEC3")
        nrm = add(np.asarray(o.mesh.vertex_normals, np.float32), 34962, "VEC3")
        idx = add(np.asarray(o.mesh.faces, np.uint32).reshape(-1), 34963, "SCALAR")
        materials.append(_material_doc(o.material, notes, i))
        meshes.append({"primitives": [{"attributes": {"POSITION": pos, "NORMAL": nrm}, "indices": idx,
                                       "material": len(materials) - 1, "mode": 4}]})
        node = {"mesh": i, "matrix": np.asarray(o.transform, np.float64).T.reshape(-1).tolist()}
        if o.name:
            node["name"] = o.name
        if getattr(o, "inside", None) is not None:
            notes.add(f"object {i}: inside another object (glTF has no nesting of media)")
        nodes.append(node)
    cam = scene.camera
    right, up, fwd = cam.basis()
    nodes.append({"name": "camera", "camera": 0, "translation": [float(x) for x in cam.eye],
                  "rotation": _look_rotation(fwd, up)})
    doc = {"asset": {"version": "2.0", "generator": "glfx"},
           "cameras": [{"type": "perspective", "perspective": {"yfov": math.radians(cam.fov_y), "aspectRatio": aspect,
                                                                "znear": 0.01}}]}
    used = {e for m in materials for e in m.get("extensions", {})}
    if scene.lights:
        doc.setdefault("extensions", {})["KHR_lights_punctual"] = {"lights": []}
        for k, li in enumerate(scene.lights):
            c = np.asarray(li.color, np.float64)
            peak = float(c.max()) or 1.0
            doc["extensions"]["KHR_lights_punctual"]["lights"].append(
                {"type": "directional", "color": (c / peak).tolist(), "intensity": peak})
            nodes.append({"name": f"light {k}", "rotation": _look_rotation(li.direction, (0.0, 1.0, 0.0)),
                          "extensions": {"KHR_lights_punctual": {"light": k}}})
        used.add("KHR_lights_punctual")
    doc.update(scene=0, scenes=[{"nodes": list(range(len(nodes)))}], nodes=nodes, meshes=meshes,
               materials=materials, accessors=accessors, bufferViews=views,
               buffers=[{"byteLength": len(blob),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(blob)).decode()}])
    if used:
        doc["extensionsUsed"] = sorted(used)
    path.write_text(json.dumps(doc))
    warnings.warn(f"{path.name}: glTF cannot hold: " + "; ".join(sorted(notes)), GltfWarning, stacklevel=2)
    return path
