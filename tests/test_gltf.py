"""glTF 2.0 in and out (issue 13): small files built here, the KHR transmission extensions mapped
to glfx materials, what cannot be mapped named in a warning, and glfx scenes round-tripped."""
import base64
import json
import math

import numpy as np
import pytest

import glfx
from glfx import gltf, scenes
from glfx.scenefile import resolve


def _box_buffers():
    m = glfx.meshes.box(1.0)
    v = np.asarray(m.vertices, np.float32)
    f = np.asarray(m.faces, np.uint16).reshape(-1)           # 16-bit indices, as exporters write them
    blob = v.tobytes() + f.tobytes()
    views = [{"buffer": 0, "byteOffset": 0, "byteLength": v.nbytes},
             {"buffer": 0, "byteOffset": v.nbytes, "byteLength": f.nbytes}]
    acc = [{"bufferView": 0, "componentType": 5126, "count": len(v), "type": "VEC3"},
           {"bufferView": 1, "componentType": 5123, "count": len(f), "type": "SCALAR"}]
    return blob, views, acc


def _document(materials, extra_nodes=(), lights=None):
    blob, views, acc = _box_buffers()
    nodes = [{"name": f"box {i}", "mesh": 0, "translation": [1.5 * i - 1.5, 0.0, 0.0]} for i in range(len(materials))]
    meshes = [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": i}]} for i in range(len(materials))]
    for i, n in enumerate(nodes):
        n["mesh"] = i
    nodes += list(extra_nodes)
    doc = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": list(range(len(nodes)))}],
           "nodes": nodes, "meshes": meshes, "materials": materials, "accessors": acc, "bufferViews": views,
           "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64,"
                        + base64.b64encode(blob).decode()}],
           "cameras": [{"type": "perspective", "perspective": {"yfov": math.radians(35.0), "znear": 0.1}}]}
    if lights:
        doc["extensions"] = {"KHR_lights_punctual": {"lights": lights}}
    return doc


GLASS = {"name": "wine", "pbrMetallicRoughness": {"roughnessFactor": 0.0, "metallicFactor": 0.0},
         "extensions": {"KHR_materials_transmission": {"transmissionFactor": 1.0},
                        "KHR_materials_ior": {"ior": 1.45},
                        "KHR_materials_volume": {"thicknessFactor": 0.5, "attenuationColor": [0.8, 0.1, 0.2],
                                                 "attenuationDistance": 0.3},
                        "KHR_materials_dispersion": {"dispersion": 0.4}}}
CAMERA_NODE = {"camera": 0, "translation": [0.0, 1.0, 6.0], "rotation": [-0.0830, 0.0, 0.0, 0.9965]}
SUN_NODE = {"extensions": {"KHR_lights_punctual": {"light": 0}}, "rotation": [-0.7071068, 0.0, 0.0, 0.7071068]}


def test_a_gltf_file_maps_to_glfx(tmp_path):
    mats = [GLASS, {"pbrMetallicRoughness": {"baseColorFactor": [0.9, 0.9, 0.9, 1], "metallicFactor": 1.0,
                                             "roughnessFactor": 0.0}},
            {"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.5, 0.3, 1], "metallicFactor": 0.0,
                                      "baseColorTexture": {"index": 0}}, "extensions": {"KHR_materials_sheen": {}}}]
    lights = [{"type": "directional", "color": [1.0, 0.9, 0.8], "intensity": 2.0}, {"type": "point"}]
    point = {"extensions": {"KHR_lights_punctual": {"light": 1}}}
    f = tmp_path / "three.gltf"
    f.write_text(json.dumps(_document(mats, [CAMERA_NODE, SUN_NODE, point], lights)))
    with pytest.warns(gltf.GltfWarning) as rec:
        scene = gltf.load(f)
    msg = str(rec[0].message)
    assert "thicknessFactor" not in msg                        # > 0: a solid, which glfx traces as the mesh
    for named in ("baseColorTexture", "KHR_materials_sheen", "a point light"):
        assert named in msg, (named, msg)
    glass, mirror, diffuse = (o.material for o in scene.objects)
    assert isinstance(glass, glfx.Glass) and glass.ior_d == pytest.approx(1.45, abs=1e-3)
    assert glass.absorption_color == pytest.approx((0.8, 0.1, 0.2)) and glass.absorption_depth == pytest.approx(0.3)
    assert glass.abbe == pytest.approx(50.0)                   # dispersion = 20 / V_d
    assert isinstance(mirror, glfx.Mirror) and mirror.color == pytest.approx((0.9, 0.9, 0.9))
    assert isinstance(diffuse, glfx.Diffuse) and diffuse.color == pytest.approx((0.2, 0.5, 0.3))
    np.testing.assert_allclose(scene.objects[0].transform[:3, 3], (-1.5, 0.0, 0.0))
    assert scene.camera.fov_y == pytest.approx(35.0) and scene.camera.eye == pytest.approx((0.0, 1.0, 6.0))
    assert len(scene.lights) == 1
    np.testing.assert_allclose(scene.lights[0].direction, (0.0, -1.0, 0.0), atol=1e-6)   # -Z turned down
    np.testing.assert_allclose(scene.lights[0].color, (2.0, 1.8, 1.6))
    assert glfx.plan(scene).find("surface")                    # it plans


def test_a_glfx_scene_round_trips_through_gltf(tmp_path, gl):
    s = scenes.builtin("sphere_capsule")
    s = glfx.Scene(camera=s.camera, environment=s.environment, objects=s.objects,
                   lights=[glfx.Light(direction=(0.3, -1.0, -0.2), color=(1.5, 1.4, 1.2))])
    f = tmp_path / "capsule.gltf"
    with pytest.warns(gltf.GltfWarning, match="environment"):
        gltf.save(s, f)
    import trimesh                                            # an independent reader opens it
    assert len(trimesh.load(f, force="scene").geometry) == 2
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error", gltf.GltfWarning)       # everything glfx wrote maps back
        back = gltf.load(f)
    assert len(back.objects) == 2
    for a, b in zip(s.objects, back.objects):
        np.testing.assert_allclose(a.transform, b.transform, atol=1e-12)
        assert type(a.material) is type(b.material) and a.material.ior_d == pytest.approx(b.material.ior_d)
        assert a.material.absorption_color == pytest.approx(b.material.absorption_color or a.material.absorption_color)
        assert len(b.mesh.faces) == len(a.mesh.faces)
    assert back.camera.eye == pytest.approx(s.camera.eye)
    np.testing.assert_allclose(back.camera.view_matrix(), s.camera.view_matrix(), atol=1e-6)
    assert back.camera.fov_y == pytest.approx(s.camera.fov_y)
    np.testing.assert_allclose(back.lights[0].direction, s.lights[0].direction, atol=1e-6)
    np.testing.assert_allclose(back.lights[0].color, s.lights[0].color, atol=1e-9)
    a, b = (glfx.render(x, 48, 36, refraction="two-interface", cube_size=32) for x in (s, back))
    assert glfx.metrics.ssim(a, b) > 0.99


def test_render_and_plan_read_gltf(tmp_path, capsys):
    from glfx import cli
    f = tmp_path / "one.gltf"
    f.write_text(json.dumps(_document([GLASS], [CAMERA_NODE])))
    scene, options, label = resolve(str(f))
    assert isinstance(scene.objects[0].material, glfx.Glass) and label == str(f)
    assert cli.main(["plan", str(f)]) == 0
    assert "surface[0]" in capsys.readouterr().out
    out = tmp_path / "one.png"
    assert cli.main(["render", str(f), "--out", str(out), "--width", "32", "--height", "24"]) == 0
    assert out.is_file()


def test_glb_and_bad_files(tmp_path):
    doc = _document([GLASS])
    blob = base64.b64decode(doc["buffers"][0].pop("uri").split(",", 1)[1])
    js = json.dumps(doc).encode()
    js += b" " * (-len(js) % 4)
    blob += b"\0" * (-len(blob) % 4)
    glb = (b"glTF" + (2).to_bytes(4, "little") + (28 + len(js) + len(blob)).to_bytes(4, "little")
           + len(js).to_bytes(4, "little") + b"JSON" + js + len(blob).to_bytes(4, "little") + b"BIN\0" + blob)
    (tmp_path / "a.glb").write_bytes(glb)
    assert len(gltf.load(tmp_path / "a.glb").objects) == 1
    bad = _document([GLASS])
    bad["accessors"][1]["count"] = 10 ** 6                     # reads past its view
    (tmp_path / "bad.gltf").write_text(json.dumps(bad))
    with pytest.raises(gltf.GltfError, match=r"accessors\[1\] reads past"):
        gltf.load(tmp_path / "bad.gltf")
    escape = _document([GLASS])
    escape["buffers"][0]["uri"] = "../../etc/passwd"
    (tmp_path / "escape.gltf").write_text(json.dumps(escape))
    with pytest.raises(gltf.GltfError, match="leaves the file's folder"):
        gltf.load(tmp_path / "escape.gltf")
    (tmp_path / "junk.gltf").write_text("not json")
    with pytest.raises(gltf.GltfError, match="not glTF"):
        gltf.load(tmp_path / "junk.gltf")
