"""What is drawn: ``Scene``, ``Camera``, ``Object`` and ``Environment``.

A scene declares geometry and physics only. How it is approximated is chosen by the render
options; :func:`glfx.plan` turns both into passes. Conventions (CONVENTIONS.md) are fixed:
right-handed world, +Y up, the camera looks down -Z of view space, row 0 of an image is the top.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

_ids = itertools.count(1)

MAX_COORDINATE = 1e15
"""Largest world coordinate accepted (vertices after the transform, the camera): the GPU computes
in float32, whose squares of lengths overflow beyond about 1.8e19."""


def _vec3(name, v):
    try:
        a = np.asarray(v, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be 3 numbers (x, y, z); got {v!r}") from None
    if a.shape != (3,):
        raise ValueError(f"{name} must be 3 numbers (x, y, z); got {v!r}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite; got {v!r}")
    if np.abs(a).max() > MAX_COORDINATE:
        raise ValueError(f"{name} {tuple(float(x) for x in a)} is beyond +-{MAX_COORDINATE:g}: the GPU computes in float32, "
                         "whose squared lengths overflow there; scale the scene down")
    return a


# ----------------------------------------------------------------------------- camera

@dataclass(frozen=True, eq=False)
class Camera:
    """A pinhole camera.

    Parameters
    ----------
    eye : (3,) float, default (0, 0, 4)
        Position, world units.
    target : (3,) float, default (0, 0, 0)
        Point looked at; must differ from ``eye``.
    up : (3,) float, default (0, 1, 0)
        Up hint; must not be parallel to ``target - eye``.
    fov_y : float, default 40.0
        Vertical field of view in degrees, in (0, 180).
    """
    eye: tuple = (0.0, 0.0, 4.0)
    target: tuple = (0.0, 0.0, 0.0)
    up: tuple = (0.0, 1.0, 0.0)
    fov_y: float = 40.0

    def __post_init__(self):
        eye, target, up = _vec3("Camera eye", self.eye), _vec3("Camera target", self.target), _vec3("Camera up", self.up)
        f = target - eye
        if np.linalg.norm(f) < 1e-12:
            raise ValueError(f"Camera eye and target are the same point {tuple(float(x) for x in eye)}: the view direction is undefined")
        f = f / np.linalg.norm(f)
        if np.linalg.norm(up) < 1e-12:
            raise ValueError("Camera up is the zero vector")
        if np.linalg.norm(np.cross(f, up / np.linalg.norm(up))) < 1e-9:
            raise ValueError(f"Camera up {tuple(float(x) for x in up)} is parallel to the view direction {tuple(float(x) for x in f)}: "
                             "the image's horizontal axis is undefined; pick another up vector")
        if isinstance(self.fov_y, bool):
            raise ValueError(f"Camera fov_y must be a number of degrees in (0, 180); got {self.fov_y!r}")
        try:
            fov = float(self.fov_y)
        except (TypeError, ValueError):
            raise ValueError(f"Camera fov_y must be a number of degrees in (0, 180); got {self.fov_y!r}") from None
        if not (0.0 < fov < 180.0) or not math.isfinite(fov):
            raise ValueError(f"Camera fov_y must be in (0, 180) degrees; got {self.fov_y!r}")
        object.__setattr__(self, "eye", tuple(eye))
        object.__setattr__(self, "target", tuple(target))
        object.__setattr__(self, "up", tuple(up))
        object.__setattr__(self, "fov_y", fov)

    def basis(self):
        """``(right, up_cam, forward)`` unit vectors, exactly as CONVENTIONS.md defines them."""
        eye, target, up = (np.asarray(x, float) for x in (self.eye, self.target, self.up))
        f = (target - eye) / np.linalg.norm(target - eye)
        r = np.cross(f, up)
        r /= np.linalg.norm(r)
        u = np.cross(r, f)
        return r, u, f

    def view_matrix(self) -> np.ndarray:
        """World to view (camera looks down -Z), float64 4x4, column vectors."""
        r, u, f = self.basis()
        e = np.asarray(self.eye, float)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = r, u, -f
        m[:3, 3] = -m[:3, :3] @ e
        return m

    def projection(self, aspect: float, near: float, far: float) -> np.ndarray:
        """OpenGL perspective matrix for this camera's ``fov_y``."""
        t = 1.0 / math.tan(math.radians(self.fov_y) / 2)
        m = np.zeros((4, 4))
        m[0, 0], m[1, 1] = t / aspect, t
        m[2, 2] = (far + near) / (near - far)
        m[2, 3] = 2 * far * near / (near - far)
        m[3, 2] = -1.0
        return m

    def rays(self, width: int, height: int) -> np.ndarray:
        """(H, W, 3) float64 unit directions of the pixel centres (the reference camera model,
        :func:`glfx.reference.camera_rays`)."""
        from .reference.rays import camera_rays
        return camera_rays(self.eye, self.target, self.up, self.fov_y, width, height)


# ----------------------------------------------------------------------------- environment

PROCEDURAL = ("studio", "white", "sky")
ENV_KINDS = ("latlong", "cube", "sphere", "procedural")


def _check_image(name, a, *, square=False, cube=False):
    a = np.asarray(a)
    if a.dtype.kind not in "fui":
        raise ValueError(f"{name}: expected a numeric image array, got dtype {a.dtype}")
    if a.dtype.kind in "ui":
        raise ValueError(f"{name}: got integer dtype {a.dtype}; environment maps hold linear float radiance. "
                         "Load 8-bit pictures with glfx.Environment.load (it decodes sRGB) or divide by 255 and "
                         "linearise yourself")
    want = "(6, N, N, 3)" if cube else "(N, N, 3)" if square else "(H, W, 3)"
    nd = 4 if cube else 3
    if a.ndim != nd or a.shape[-1] not in (3, 4):
        raise ValueError(f"{name}: expected shape {want} (RGB, or RGBA whose alpha is dropped); got {a.shape}")
    a = np.ascontiguousarray(a[..., :3], dtype=np.float32)
    if cube and (a.shape[0] != 6 or a.shape[1] != a.shape[2]):
        raise ValueError(f"{name}: a cube map is 6 square faces in GL order +X, -X, +Y, -Y, +Z, -Z; got {a.shape}")
    if square and a.shape[0] != a.shape[1]:
        raise ValueError(f"{name}: a sphere map must be square; got {a.shape[:2]}")
    if min(a.shape[-3:-1]) < 2:
        raise ValueError(f"{name}: image too small {a.shape[:-1]}; need at least 2x2 texels")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: contains {int(np.sum(~np.isfinite(a)))} NaN or infinite values; "
                         "radiance must be finite")
    if np.any(a < 0):
        raise ValueError(f"{name}: contains negative values (min {a.min():.3g}); radiance cannot be negative")
    return a


@dataclass(frozen=True, eq=False)
class Environment:
    """Distant incoming radiance, as a map or an analytic function of direction.

    Build one with :meth:`latlong`, :meth:`cube`, :meth:`sphere`, :meth:`procedural` or
    :meth:`load`. Arrays are linear float RGB; they are validated (shape, dtype, finite,
    non-negative) and copied to float32.
    """
    kind: str
    data: np.ndarray | None = None
    name: str = ""
    uid: int = field(default_factory=lambda: next(_ids))

    @classmethod
    def latlong(cls, array, name="latlong"):
        """Blinn & Newell lat-long map, (H, W, 3): row 0 straight up, the centre column looks down -Z."""
        return cls("latlong", _check_image("Environment.latlong", array), name)

    @classmethod
    def cube(cls, faces, name="cube"):
        """Greene cube map, (6, N, N, 3) in OpenGL face order +X, -X, +Y, -Y, +Z, -Z, each face
        stored row 0 first as OpenGL's table orients it (t = 0 in row 0)."""
        return cls("cube", _check_image("Environment.cube", faces, cube=True), name)

    @classmethod
    def sphere(cls, array, name="sphere"):
        """Miller & Hoffman sphere map (GL_SPHERE_MAP), (N, N, 3), in view space, viewer on +Z."""
        return cls("sphere", _check_image("Environment.sphere", array, square=True), name)

    @classmethod
    def procedural(cls, name="studio"):
        """An analytic HDR environment evaluated exactly per direction, on the GPU and in numpy.

        ``"studio"`` (sky, sun, ground, coloured panels), ``"sky"`` (sky and sun only) or
        ``"white"`` (uniform radiance 1, the white furnace).
        """
        if name not in PROCEDURAL:
            raise ValueError(f"unknown procedural environment {name!r}; known: {', '.join(PROCEDURAL)}")
        return cls("procedural", None, name)

    @classmethod
    def load(cls, path, kind="latlong"):
        """Read ``.hdr``, ``.exr``, ``.npy`` or ``.png``/``.jpg`` (sRGB decoded) into a map.

        ``kind`` is ``"latlong"`` or ``"sphere"``; a cube map's six faces are one (6, N, N, 3)
        array: ``Environment.cube(numpy.load(path))``.
        """
        from .imageio import read_image
        if kind not in ("latlong", "sphere"):
            raise ValueError(f"Environment.load reads one image, a lat-long or sphere map; got kind {kind!r} "
                             "(a cube map is six faces: Environment.cube(numpy.load(path)))")
        img = read_image(path)
        return getattr(cls, kind)(img, name=Path(path).stem)

    def evaluate(self, dirs) -> np.ndarray:
        """Float64 radiance along unit world directions ``(..., 3)``: exact for procedural maps,
        the bilinear lat-long twin for lat-long maps."""
        from . import envmap
        return envmap.evaluate(self, np.asarray(dirs, np.float64))


# ----------------------------------------------------------------------------- objects

@dataclass(eq=False)
class Object:
    """A mesh with a material and a placement.

    Parameters
    ----------
    mesh : trimesh.Trimesh
        Triangles; validated (non-empty, finite); zero-area faces are dropped with a warning.
    material : Glass, Mirror, Diffuse or Translucent
    transform : (4, 4) float, default identity
        Object to world.
    name : str, optional
    inside : Object, optional
        The object whose medium surrounds this one (a liquid inside a glass, a bubble inside a
        paperweight, a pool floor under water); ``None``: the scene's medium, air with n = 1.
        Nesting is containment: this object lies within the one it is inside, which must be a
        transmissive object of the same scene (checked by :class:`Scene`).
    """
    mesh: object
    material: object
    transform: np.ndarray = None
    name: str = ""
    inside: object = None

    def __post_init__(self):
        from .materials import Material
        from .meshes import validate_mesh
        if not isinstance(self.material, Material):
            raise TypeError(f"Object material must be a glfx material (Glass, Mirror, Diffuse); got {type(self.material).__name__}")
        if self.inside is not None and not isinstance(self.inside, Object):
            raise TypeError(f"Object inside must be the glfx.Object that surrounds this one, or None (air); "
                            f"got {type(self.inside).__name__}")
        if self.inside is self:
            raise ValueError("an Object cannot be inside itself")
        self.mesh = validate_mesh(self.mesh)
        self.transform = _check_transform(self.transform)
        _check_extent(self.mesh, self.transform, "Object")
        self.uid = next(_ids)
        self._checked = (hash(self.mesh), self.transform.tobytes())

    def world_vertices(self) -> np.ndarray:
        v = np.asarray(self.mesh.vertices, np.float64)
        return v @ self.transform[:3, :3].T + self.transform[:3, 3]

    def bounds(self):
        """World box (lo, hi) of the transformed vertices; remembered by the mesh's content hash
        (trimesh's, which follows in-place edits) and the transform: a frame asks for it several
        times (planner, clip planes), and at 20-40 k triangles each costs about 1.5 ms."""
        t = self.transform
        key = (hash(self.mesh), t.tobytes()) if isinstance(t, np.ndarray) and t.dtype == np.float64 else None
        box = self.__dict__.get("_bounds")
        if key is None or box is None or box[0] != key:
            v = self.world_vertices()
            box = (key, v.min(0), v.max(0))
            if key is not None:
                self.__dict__["_bounds"] = box
        return box[1].copy(), box[2].copy()

    def centre(self) -> np.ndarray:
        lo, hi = self.bounds()
        return (lo + hi) / 2


def _check_transform(transform) -> np.ndarray:
    """A finite, affine, invertible 4x4 object-to-world matrix (float64)."""
    try:
        t = np.eye(4) if transform is None else np.asarray(transform, np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"Object transform must be a finite 4x4 matrix of numbers; got {transform!r}") from None
    if t.shape != (4, 4) or not np.all(np.isfinite(t)):
        raise ValueError(f"Object transform must be a finite 4x4 matrix; got shape {t.shape}")
    if not np.array_equal(t[3], [0.0, 0.0, 0.0, 1.0]):
        raise ValueError(f"Object transform must be affine (bottom row 0, 0, 0, 1); got bottom row {tuple(float(x) for x in t[3])}: "
                         "a projective matrix would bend the object's planes through w and divide by it")
    sv = np.linalg.svd(t[:3, :3], compute_uv=False)
    if sv[0] == 0.0 or sv[-1] <= sv[0] * 1e-9:
        raise ValueError("Object transform is singular (zero scale along some axis): the object would have no "
                         f"volume (singular values {', '.join(f'{x:.3g}' for x in sv)})")
    return t


def _check_extent(mesh, t, what):
    v = np.asarray(mesh.vertices, np.float64)
    lo, hi = v.min(0), v.max(0)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    w = corners @ t[:3, :3].T + t[:3, 3]
    big = float(np.abs(w).max()) if np.all(np.isfinite(w)) else math.inf
    if big > MAX_COORDINATE:
        raise ValueError(f"{what} reaches world coordinate {big:.3g}, beyond +-{MAX_COORDINATE:g}: the GPU computes "
                         "in float32, whose squared lengths overflow there; scale the scene down")


def check_object(obj, index=0) -> None:
    """Check, at render time, what may have changed since ``obj`` was made: a mesh edited in place
    (vertices set to NaN, faces out of range) or a transform replaced. Cheap when nothing changed."""
    from .meshes import validate_mesh
    key = (hash(obj.mesh), np.asarray(obj.transform).tobytes() if obj.transform is not None else b"")
    if getattr(obj, "_checked", None) == key:
        return
    label = f"object {index}" + (f" ({obj.name})" if obj.name else "")
    try:
        mesh = validate_mesh(obj.mesh)
        t = _check_transform(obj.transform)
        _check_extent(mesh, t, "Object")
    except (TypeError, ValueError) as e:
        raise type(e)(f"{label} was changed after it was made, and is no longer valid: {e}") from None
    obj.mesh, obj.transform = mesh, t
    obj._checked = (hash(obj.mesh), obj.transform.tobytes())


@dataclass(frozen=True, eq=False)
class Light:
    """A directional light (the sun), for effects lit by a light rather than the environment
    (caustics, subsurface scattering).

    Parameters
    ----------
    direction : (3,) float, default (0, -1, 0)
        Direction the light travels (toward the scene), normalised; must be non-zero.
    color : (3,) float, default (1, 1, 1)
        Linear RGB irradiance on a surface facing the light, >= 0.
    """
    direction: tuple = (0.0, -1.0, 0.0)
    color: tuple = (1.0, 1.0, 1.0)

    def __post_init__(self):
        d = _vec3("Light direction", self.direction)
        if np.linalg.norm(d) < 1e-12:
            raise ValueError("Light direction is the zero vector")
        c = _vec3("Light color", self.color)
        if np.any(c < 0):
            raise ValueError(f"Light color must be >= 0; got {self.color!r}")
        object.__setattr__(self, "direction", tuple(float(x) for x in d / np.linalg.norm(d)))
        object.__setattr__(self, "color", tuple(float(x) for x in c))


AIR_IOR = 1.0
"""The scene's own medium (CONVENTIONS.md: air, n = 1)."""


def _containers(objects) -> list:
    """Each object's container index (``Object.inside``), validated: an object of the same scene,
    a transmissive one, no cycles, and containment (its bounds within the container's)."""
    index = {id(o): i for i, o in enumerate(objects)}
    out = []
    for i, o in enumerate(objects):
        if o.inside is None:
            out.append(None)
            continue
        if id(o.inside) not in index:
            raise ValueError(f"object {i}{' (' + o.name + ')' if o.name else ''} is inside an Object that is not "
                             "in this scene: add the container to Scene(objects=[...]) too")
        c = index[id(o.inside)]
        if not getattr(o.inside.material, "transmissive", False):
            raise ValueError(f"object {i} is inside object {c}, a {type(o.inside.material).__name__}: only a "
                             "transmissive object (Glass, Translucent) has a medium to be inside of")
        seen, k = {i}, c
        while k is not None:
            if k in seen:
                raise ValueError(f"object {i} is inside object {c}, which is (through its containers) inside "
                                 "object " f"{i}: nesting must not form a cycle")
            seen.add(k)
            nxt = objects[k].inside
            k = None if nxt is None else index.get(id(nxt))
        lo, hi = o.bounds()
        clo, chi = o.inside.bounds()
        tol = 1e-6 * max(float(np.max(chi - clo)), 1.0)
        if np.any(lo < clo - tol) or np.any(hi > chi + tol):
            raise ValueError(f"object {i} is inside object {c} but reaches out of its bounds: nesting is "
                             "containment (a liquid within its glass, a floor within the water)")
        out.append(c)
    return out


@dataclass(eq=False)
class Scene:
    """A camera, an environment and objects.

    Parameters
    ----------
    camera : Camera
    environment : Environment, default ``Environment.procedural("studio")``
    objects : list of Object
    lights : list of Light, optional
        Only effects lit by a light (caustics, subsurface scattering) read them.
    """
    camera: Camera = field(default_factory=Camera)
    environment: Environment = field(default_factory=lambda: Environment.procedural("studio"))
    objects: list = field(default_factory=list)
    lights: list = field(default_factory=list)

    def __post_init__(self):
        if not isinstance(self.camera, Camera):
            raise TypeError(f"Scene camera must be a glfx.Camera; got {type(self.camera).__name__}")
        if not isinstance(self.environment, Environment):
            raise TypeError(f"Scene environment must be a glfx.Environment; got {type(self.environment).__name__}")
        if isinstance(self.objects, (str, bytes)) or not hasattr(self.objects, "__iter__"):
            raise TypeError(f"Scene objects must be a list of glfx.Object; got {type(self.objects).__name__}")
        if isinstance(self.lights, (str, bytes)) or not hasattr(self.lights, "__iter__"):
            raise TypeError(f"Scene lights must be a list of glfx.Light; got {type(self.lights).__name__}")
        self.objects = list(self.objects)
        for o in self.objects:
            if not isinstance(o, Object):
                raise TypeError(f"Scene objects must be glfx.Object; got {type(o).__name__}")
        self.lights = list(self.lights)
        for li in self.lights:
            if not isinstance(li, Light):
                raise TypeError(f"Scene lights must be glfx.Light; got {type(li).__name__}")
        self._containers = _containers(self.objects)

    def container(self, index: int):
        """Index of the object whose medium surrounds object ``index``, or None (the scene's air)."""
        return self._containers[index]

    def outside_ior(self, index: int) -> float:
        """Refractive index of the medium around object ``index``: 1.0 (air) unless it is
        ``inside`` another object, then that object's index (its ``ior_d`` for a dispersive
        glass). Every interface refracts with the ratio of the indices on its two sides."""
        c = self._containers[index]
        if c is None:
            return AIR_IOR
        m = self.objects[c].material
        return float(m.ior_d if hasattr(m, "ior_d") else m.ior)

    def bounds(self):
        """World-space bounding box of all objects, or ``None`` for an empty scene."""
        if not self.objects:
            return None
        lo = np.min([o.bounds()[0] for o in self.objects], axis=0)
        hi = np.max([o.bounds()[1] for o in self.objects], axis=0)
        return lo, hi

    def clip_planes(self):
        """Near and far distances that enclose every object (with margin).

        The near plane is the nearest object's, not the whole scene's: an object 10^4 times
        nearer than another stays inside the view volume (each object alone would get
        ``max(0.9 (d - r), 1e-4 far)`` of its own bounding sphere)."""
        b = self.bounds()
        eye = np.asarray(self.camera.eye)
        if b is None:
            return 0.05, 100.0
        c = (b[0] + b[1]) / 2
        r = np.linalg.norm(b[1] - b[0]) / 2 + 1e-6
        d = np.linalg.norm(c - eye)
        far = (d + r) * 1.05 + 1e-3
        near = max((d - r) * 0.9, min([far * 1e-4] + [self._object_near(o, eye) for o in self.objects]))
        return float(near), float(far)

    @staticmethod
    def _object_near(obj, eye):
        lo, hi = obj.bounds()
        c = (lo + hi) / 2
        r = np.linalg.norm(hi - lo) / 2 + 1e-6
        d = np.linalg.norm(c - eye)
        return max((d - r) * 0.9, ((d + r) * 1.05 + 1e-3) * 1e-4)
