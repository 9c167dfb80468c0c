"""Run one GLSL function over numpy arrays, so every chunk can be held to its float64 twin.

``evaluate("fresnel_exact", cos_i=c, n1=1.0, n2=1.5)`` finds the chunk that defines
``fresnel_exact`` (or a GLSL built-in such as ``refract``), writes a tiny vertex shader that
calls it once per element, runs it with transform feedback on the glfx context and returns
float32 results shaped like the broadcast inputs.
"""
from __future__ import annotations

import numpy as np

from . import context, shaderlib

_SIZES = {"float": 1, "vec2": 2, "vec3": 3, "vec4": 4, "int": 1, "uint": 1, "bool": 1,
          "ivec2": 2, "ivec3": 3, "ivec4": 4}
_FLOAT_OUT = {1: "float", 2: "vec2", 3: "vec3", 4: "vec4"}

#: GLSL built-ins that have float64 twins in :mod:`glfx.optics`.
BUILTINS = {
    "refract": shaderlib.FunctionSig("refract", "<builtin>", "vec3", (("vec3", "I"), ("vec3", "N"), ("float", "eta"))),
    "reflect": shaderlib.FunctionSig("reflect", "<builtin>", "vec3", (("vec3", "I"), ("vec3", "N"))),
    "faceforward": shaderlib.FunctionSig("faceforward", "<builtin>", "vec3",
                                         (("vec3", "N"), ("vec3", "I"), ("vec3", "Nref"))),
    "normalize": shaderlib.FunctionSig("normalize", "<builtin>", "vec3", (("vec3", "x"),)),
}

#: The modules that hold the float64 twins, one per slide (``glfx.optics`` gathers the first five).
#: How each twin is compared with its GLSL function: :mod:`glfx.twin_specs` (tests/test_twins.py).
TWIN_MODULES = ("glfx.refraction", "glfx.fresnel", "glfx.dispersion", "glfx.absorption", "glfx.sss", "glfx.envmap",
                "glfx.thickness", "glfx.multiple_refraction", "glfx.caustics", "glfx.envmap_irradiance")

#: GLSL dispatchers: functions that forward to one twinned function chosen by a compile-time
#: define (``{dispatcher: {define: target}}``). They have no twin of their own; the
#: cross-language test checks that each define routes to its target.
DISPATCHERS = {
    "fresnel": {"FRESNEL_EXACT": "fresnel_exact", "FRESNEL_SCHLICK": "fresnel_schlick"},
}

#: GLSL functions that read textures, uniforms or whole-pass state, so ``evaluate`` cannot feed
#: them from numpy arrays: each is held to a float64 reference at image level instead, in the
#: named test. tests/test_twins.py requires every chunk function to be in :func:`glfx.twin_specs.registry`,
#: in DISPATCHERS, or here.
CHECKED_BY_IMAGE = {
    "camera_ray": "tests/test_camera.py: background rays against the CONVENTIONS ray generator",
    "environment": "tests/test_envmap.py: direction maps through the background pass",
    "environment_lod": "tests/test_envmap.py: evaluate every kind at explicit levels",
    "latlong_sample": "tests/test_envmap.py: latlong twin (latlong_bilinear) against the GPU",
    "latlong_sample_lod": "tests/test_envmap.py: latlong twin (latlong_bilinear) against the GPU",
    "sphere_sample": "tests/test_envmap.py: sphere twin (sphere_sample_bilinear) against the GPU",
    "sphere_sample_lod": "tests/test_envmap.py: sphere twin (sphere_sample_bilinear) against the GPU",
    "view_thickness": "tests/test_thickness.py: every mode against the ray-cast oracle",
    "shade_glass": "tests/test_refraction.py: single interface against the float64 shader twin",
    "shade_glass_vertex": "tests/test_refraction.py: per vertex against per fragment",
    "shade_mirror": "tests/test_envmap.py: dynamic cube map in a mirror; tests/test_planner.py",
    "shade_diffuse": "tests/test_envmap.py: dynamic cube map sees a diffuse box",
    "caustic_irradiance": "tests/test_caustics.py: a pool floor rendered through the planner is lit by its map",
    "shade_translucent": "tests/test_sss.py: rungs against their float64 twins",
    "light_depth_in": "tests/test_sss.py: depth-map path is the sphere chord",
    "light_path": "tests/test_sss.py: depth-map path is the sphere chord",
    "body_exit_distance": "tests/test_sss.py: the traced paths are the sphere's and the torus's chords and thicknesses",
    "sss_light": "tests/test_sss.py: lights add up",
    **{name: "tests/test_sss_traced.py: the half space against Chandrasekhar's H, the slab against the float64 walk"
       # (sss_random, sss_light_connection and sss_walk take inout/out parameters: shaderlib.functions
       # leaves such functions out, and the same image test checks them)
       for name in ("sss_geometric_normal", "sss_shading_normal",
                    "sss_refract_in", "pcg_hash", "sss_turn", "sss_traced")},
    "heightfield_sample": "tests/test_multiple_refraction.py: back-face layer against the analytic sphere",
    "heightfield_state": "tests/test_multiple_refraction.py: exit directions against the analytic deviation",
    "heightfield_pixel_size": "tests/test_multiple_refraction.py: exit directions against the analytic deviation",
    "heightfield_view_thickness": "tests/test_multiple_refraction.py: absorption follows the refracted path",
    "exit_radiance": "tests/test_multiple_refraction.py: modes against traced",
    **{name: "tests/test_scenes_dynamic_cube.py: an index-1 ball on a table shows the table as seen directly "
             "(parallax-corrected cube; its pieces cube_local_hit/_direction have twins)"
       for name in ("env_local_direction", "environment_at", "environment_lod_at")},
    "reflected_radiance": "tests/test_multiple_refraction.py: traced matches the analytic sphere",
    "refraction_coverage": "tests/test_multiple_refraction.py: exits off screen fall back and are flagged",
    **{name: "tests/test_multiple_refraction.py: the packed BVH's boxes hold their triangles; GPU ray casts "
             "through it against trimesh; traced vs reference.trace_glass"
       for name in ("trace_words", "trace_tri_e1", "trace_tri_e2",
                    "trace_tri_object", "trace_tri_face", "trace_tri_shading")},
    "trace_max": "tests/test_multiple_refraction.py: traced vs reference.trace_glass",
    **{name: "tests/test_multiple_refraction.py: traced matches the analytic sphere; white furnace"
       for name in ("trace_refracted_importance", "trace_reflected_importance", "trace_table_ior")},
    "trace_sample_ior": "tests/test_refraction.py: an index-matched ball inside water vanishes when traced",
    "trace_environment": "tests/test_multiple_refraction.py: traced matches the analytic sphere",
    "trace_paths": "tests/test_multiple_refraction.py: traced matches the analytic sphere",
    "trace_eye_segment": "tests/test_multiple_refraction.py: camera inside absorbing glass",
    "trace_eye_weight": "tests/test_multiple_refraction.py: camera inside absorbing glass",
    "diffuse_irradiance": "tests/test_scenes_opaque.py: a diffuse sphere against glfx.envmap_irradiance.diffuse_radiance",
    "diffuse_lit": "tests/test_scenes_opaque.py: a checker plane against glfx.envmap_irradiance.diffuse_radiance",
    "trace_diffuse": "tests/test_scenes_opaque.py: through index-matched traced glass, the plane as drawn directly",
    "layered_ior": "tests/test_layered.py: glass seen through glass against traced",
    "layered_normal": "tests/test_layered.py: layered against traced",
    "layered_sample_ior": "tests/test_layered.py: layered against traced",
    "layered_environment": "tests/test_layered.py: white furnace",
    "layered_hidden": "tests/test_layered.py: layered against traced (an occluded fragment skips its march)",
    **{name: "tests/test_layered.py: nested media (a bubble in glass, an index-matched ball in water) against traced"
       for name in ("layered_medium", "layered_changed", "layered_rank_ior", "layered_rank_sigma",
                    "layered_start_medium")},
    "trace_medium": "tests/test_nested_media.py: sphere in sphere against the analytic concentric cast",
    "trace_medium_bit": "tests/test_nested_media.py: sphere in sphere against the analytic concentric cast",
    "trace_medium_row": "tests/test_nested_media.py: sphere in sphere against the analytic concentric cast",
    "trace_medium_ior": "tests/test_nested_media.py: air bubble in glass; index-matched sphere vanishes",
    "trace_medium_sigma": "tests/test_nested_media.py: sphere in sphere (each medium absorbs with its sigma)",
    "trace_eye_media": "tests/test_multiple_refraction.py: camera inside absorbing glass",
    "trace_through_media": "tests/test_nested_media.py: sphere in sphere against the analytic concentric cast",
}

BATCH = 1 << 20


def signature(name: str) -> shaderlib.FunctionSig:
    """The signature of GLSL function ``name`` (a chunk function or a listed built-in)."""
    funcs = shaderlib.functions()
    if name in funcs:
        return funcs[name]
    if name in BUILTINS:
        return BUILTINS[name]
    raise KeyError(f"no GLSL function named {name!r} in shaders/ (known: {', '.join(sorted(funcs)[:40])}"
                   f"{', ...' if len(funcs) > 40 else ''}; built-ins: {', '.join(BUILTINS)})")


def _prepare(sig, arrays):
    missing = [p for _, p in sig.params if p not in arrays]
    extra = [k for k in arrays if k not in {p for _, p in sig.params}]
    if missing or extra:
        raise TypeError(f"{sig.name}({', '.join(t + ' ' + p for t, p in sig.params)}): "
                        f"missing {missing}, unexpected {extra}")
    vals, leads = {}, []
    for typ, p in sig.params:
        if typ not in _SIZES:
            raise TypeError(f"{sig.name}: parameter {p} of type {typ} cannot be fed from numpy")
        k = _SIZES[typ]
        a = np.asarray(arrays[p], dtype=np.int32 if typ in ("int", "bool") or typ.startswith("ivec")
                       else np.uint32 if typ == "uint" else np.float32)
        if k > 1:
            if a.shape[-1:] != (k,):
                raise ValueError(f"{sig.name}: {p} is {'an' if str(typ)[:1] in 'aeiou' else 'a'} {typ}, so its last axis must be {k}; got shape {a.shape}")
            leads.append(a.shape[:-1])
        else:
            leads.append(a.shape)
        vals[p] = a
    lead = np.broadcast_shapes(*leads) if leads else ()
    flat = {}
    for typ, p in sig.params:
        k = _SIZES[typ]
        a = np.broadcast_to(vals[p], lead + ((k,) if k > 1 else ()))
        flat[p] = np.ascontiguousarray(a.reshape(-1, k))
    return lead, flat


def _vertex_source(sig, defines):
    k_out = _SIZES[sig.ret]
    out_t = _FLOAT_OUT[k_out]
    head = ["#version 430 core"] + shaderlib.format_defines(defines)
    if sig.chunk != "<builtin>":
        head.append(f'#include "{sig.chunk}"')
    decl, args = [], []
    for i, (typ, p) in enumerate(sig.params):
        if typ == "bool":
            decl.append(f"in int in_{p};")
            args.append(f"bool(in_{p})")
        else:
            decl.append(f"in {typ} in_{p};")
            args.append(f"in_{p}")
    body = [f"out {out_t} result;", "void main() {",
            f"    result = {out_t}({sig.name}({', '.join(args)}));",
            "    gl_Position = vec4(0.0);", "}"]
    return "\n".join(head + decl + body) + "\n"


_fbos: dict = {}


def _dummy_fbo(ctx):
    if id(ctx) not in _fbos:
        _fbos[id(ctx)] = ctx.simple_framebuffer((1, 1))
    return _fbos[id(ctx)]


def _on_close(ctx, release):
    fbo = _fbos.pop(id(ctx), None)
    if fbo is not None and release:
        fbo.release()


context.on_close(_on_close)


def evaluate(name: str, *, ctx=None, defines=None, textures=None, **arrays) -> np.ndarray:
    """Evaluate GLSL function ``name`` element-wise over numpy arrays.

    Parameters
    ----------
    name : str
        A function defined in a chunk under ``shaders/`` (chunk overrides apply) or a
        built-in listed in :data:`BUILTINS`.
    ctx : moderngl.Context, optional
        Defaults to glfx's context.
    defines : dict, optional
        Compile-time defines for the chunk.
    textures : dict, optional
        ``{sampler uniform: ndarray (H, W, C) float}`` for a chunk that reads a ``sampler2D`` uniform: each is
        uploaded as a float32 texture of C (1-4) components, nearest filtering, row 0 at texel y = 0, and bound.
    **arrays : array_like
        One per GLSL parameter, by name. Scalars have any shape; vectors end in an axis of
        their size. Inputs broadcast against each other.

    Returns
    -------
    numpy.ndarray
        float32 (int32 for integer or bool results), shaped like the broadcast inputs, with a
        trailing axis for vector results.
    """
    import moderngl

    sig = signature(name)
    lead, flat = _prepare(sig, arrays)
    n = int(np.prod(lead)) if lead else 1
    k_out = _SIZES[sig.ret]
    text = _vertex_source(sig, defines)
    stage = shaderlib.expand(f"<evaluate {name}>", text=text)
    ctx = context.get(ctx)
    out = np.empty((n, k_out), np.float32)
    with context.use(ctx):
        prog = shaderlib.compile_stages(ctx, {"vertex": stage}, varyings=("result",))
        # Surfaceless EGL has no default framebuffer: without one bound, draw calls (transform
        # feedback included) fail with GL_INVALID_FRAMEBUFFER_OPERATION and write nothing.
        fbo = _dummy_fbo(ctx)
        fbo.use()
        texs = []
        for unit, (uniform, data) in enumerate((textures or {}).items()):
            a = np.ascontiguousarray(np.asarray(data, np.float32))
            if a.ndim != 3 or not 1 <= a.shape[2] <= 4:
                raise ValueError(f"evaluate({name}): texture {uniform} must be (H, W, 1..4); got {a.shape}")
            if uniform not in prog:
                raise ValueError(f"evaluate({name}): the program declares no sampler {uniform}")
            tex = ctx.texture((a.shape[1], a.shape[0]), a.shape[2], a.tobytes(), dtype="f4")
            tex.filter = (ctx.NEAREST, ctx.NEAREST)
            tex.use(unit)
            prog[uniform].value = unit
            texs.append(tex)
        for s in range(0, n, BATCH):
            e = min(n, s + BATCH)
            bufs, content = [], []
            for typ, p in sig.params:
                a = flat[p][s:e] if flat[p].shape[0] == n else np.broadcast_to(flat[p], (n, flat[p].shape[1]))[s:e]
                b = ctx.buffer(np.ascontiguousarray(a).tobytes())
                bufs.append(b)
                fmt = "i" if a.dtype == np.int32 else "u" if a.dtype == np.uint32 else "f"
                content.append((b, f"{a.shape[1]}{fmt}", f"in_{p}"))
            res = ctx.buffer(reserve=(e - s) * k_out * 4)
            vao = ctx.vertex_array(prog, content, skip_errors=True) if content else ctx.vertex_array(prog, [])
            vao.transform(res, mode=moderngl.POINTS, vertices=e - s)
            out[s:e] = np.frombuffer(res.read(), np.float32).reshape(-1, k_out)
            for obj in [vao, res, *bufs]:
                obj.release()
        for tex in texs:
            tex.release()
    if sig.ret in ("int", "bool", "uint") or sig.ret.startswith(("ivec", "bvec")):
        out = out.astype(np.int32)
    return out.reshape(lead + ((k_out,) if k_out > 1 else ()))
