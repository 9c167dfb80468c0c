"""The assignments: which chunk a student rewrites, which functions, and the known mistakes.

Each :class:`Assignment` names a glfx chunk (the reference solution), the student's file that
replaces it, and the functions in it the student writes. Public material (scaffold, README,
public tests) lives in ``lessons/assignments/<name>/``, shipped in the package as
``glfx/grading/assignments`` (a link); hidden tests live in ``grading/hidden/<name>/`` at the
top of a checkout and nowhere in the package.
"""
from __future__ import annotations

import importlib
import os
from dataclasses import dataclass, field
from pathlib import Path


_HERE = Path(__file__).resolve().parent


@dataclass(frozen=True)
class Mistake:
    """A known wrong version of an assigned function, recognised to give a helpful hint.

    Parameters
    ----------
    function : str
        The assigned GLSL function it imitates.
    twin : str
        Name of the float64 numpy function in :mod:`glfx.grading.mistakes` with the same
        arguments as ``function``. Its outputs over each test's inputs are computed when the
        expected results are (so a student edition needs no mistake code, only their values).
    message : str
        What the student most likely did and how to fix it.
    """
    function: str
    twin: str
    message: str

    def fn(self):
        """The float64 function itself (not available in a student edition)."""
        from . import mistakes
        f = getattr(mistakes, self.twin, None)
        if f is None:
            raise LookupError(f"no mistake twin {self.twin!r} in glfx.grading.mistakes (a student edition has none)")
        return f


@dataclass(frozen=True)
class Assignment:
    """One assignment.

    Parameters
    ----------
    name : str
        Short name (``"fresnel"``): the folder and the ``--assignment`` value.
    title : str
        One line for listings.
    chunk : str
        The glfx chunk the student's file replaces (``"optics/fresnel.glsl"``).
    student_file : str
        File name the student edits and submits (``"fresnel.glsl"``).
    functions : tuple of str
        The functions the student writes; the rest of the chunk is kept from glfx.
    lesson : str
        The lesson notebook that teaches it.
    mistakes : tuple of Mistake
        Known wrong versions, recognised in the output of a failing test.
    includes : tuple of str
        The chunks the student's file may ``#include`` (enforced where includes are resolved).
    standins : dict
        ``{function: GLSL body}``: what each assigned function does while ANOTHER assignment is
        graded or checked. A scene test renders its own assignment's chunk inside glfx's programs
        with every other assignment's functions replaced by these simple, documented stand-ins,
        in the expected render and in the student's alike: a scene scores one assignment, the
        student edition reproduces it exactly, and no other assignment's answer is compiled in
        the process that runs a submission.
    derived : dict
        ``{function: GLSL definition}``: functions of the chunk that are not assigned but are one
        edit from the answer (the slide's formula as printed), redefined in terms of the
        assigned functions so that composing a submission (or a student edition) never needs
        glfx's own definition.
    withhold : tuple of str
        Other glfx functions (GLSL and their float64 twins) that contain this assignment's answer
        and are withheld from a student edition (:mod:`glfx.grading.edition`).
    """
    name: str
    title: str
    chunk: str
    student_file: str
    functions: tuple
    lesson: str = ""
    mistakes: tuple = field(default_factory=tuple)
    includes: tuple = ("common/constants.glsl",)
    standins: dict = field(default_factory=dict)
    derived: dict = field(default_factory=dict)
    withhold: tuple = ()

    @property
    def folder(self) -> Path:
        """The public assignment folder (scaffold, README, public tests)."""
        return assignments_root() / self.name

    @property
    def public_tests(self) -> Path:
        return self.folder / "tests.toml"

    @property
    def scaffold(self) -> Path:
        return self.folder / self.student_file

    def hidden_tests(self, hidden_root=None) -> Path | None:
        """The hidden test file, when this is a checkout or a grading bundle provides one."""
        root = Path(hidden_root) if hidden_root else hidden_root_default()
        p = root / self.name / "tests.toml" if root else None
        return p if p is not None and p.is_file() else None

    def mistakes_of(self, function: str) -> list:
        return [m for m in self.mistakes if m.function == function]

    def settings(self):
        """The ``[grading]`` table of the public test file (:class:`glfx.grading.spec.Settings`)."""
        from . import spec
        return spec.load_settings(self.public_tests)


def assignments_root() -> Path:
    """``glfx/grading/assignments`` (installed) or ``lessons/assignments`` (checkout)."""
    for p in (_HERE / "assignments", _HERE.parent.parent / "lessons" / "assignments"):
        if p.is_dir():
            return p
    raise FileNotFoundError("the assignment folders are missing from this glfx installation "
                            "(expected glfx/grading/assignments or lessons/assignments)")


def hidden_root_default() -> Path | None:
    """Hidden tests: ``$GLFX_HIDDEN_TESTS``, or ``grading/hidden`` of the checkout beside the package
    (an editable install) or of the checkout in the current directory (``pip install .`` from it)."""
    env = os.environ.get("GLFX_HIDDEN_TESTS")
    if env:
        return Path(env)
    for root in (_HERE.parent.parent, Path.cwd()):
        p = root / "grading" / "hidden"
        if p.is_dir() and _is_checkout(root):
            return p
    return None


def _is_checkout(root) -> bool:
    """A glfx source checkout: ``pyproject.toml`` beside the ``glfx`` package."""
    root = Path(root)
    return (root / "pyproject.toml").is_file() and (root / "glfx" / "__init__.py").is_file()


def source_root() -> Path | None:
    """The glfx checkout (a folder with ``pyproject.toml`` and ``glfx/``) that grading bundles are
    built from: ``$GLFX_SOURCE_ROOT``, the folder above the imported package (an editable install),
    or the checkout that holds the hidden tests (a lecturer's checkout beside an installed glfx)."""
    cands = [os.environ.get("GLFX_SOURCE_ROOT"), _HERE.parent.parent]
    hidden = hidden_root_default()
    if hidden is not None:
        cands.append(hidden.resolve().parent.parent)
    for c in cands:
        if c and _is_checkout(c):
            return Path(c)
    return None


def twin(function: str):
    """The float64 twin of GLSL function ``function`` (same name, same arguments)."""
    from ..glsl import TWIN_MODULES   # the modules the cross-language test walks
    for mod in TWIN_MODULES:
        try:
            m = importlib.import_module(mod)
        except ImportError:
            continue
        if callable(getattr(m, function, None)):
            return getattr(m, function)
    raise LookupError(f"no float64 twin named {function!r} in {', '.join(TWIN_MODULES)}")


def _mk(function, twin, message):
    return Mistake(function, twin, message)


ASSIGNMENTS: dict[str, Assignment] = {a.name: a for a in (
    Assignment(
        "envmap", "Lat-long environment lookup (Blinn & Newell 1976)", "envmap/latlong.glsl", "latlong.glsl",
        ("latlong_uv", "latlong_dir"), lesson="lessons/01_environment_maps.ipynb",
        mistakes=(
            _mk("latlong_uv", "latlong_uv_v_flipped",
                "v looks flipped: v = 0 is straight UP (+Y), v = 1 straight down; use "
                "v = atan(length(d.xz), d.y) / pi."),
            _mk("latlong_uv", "latlong_uv_no_offset",
                "u is off by half a turn: the centre column (u = 0.5) looks down -Z, so "
                "u = 0.5 + atan(d.x, -d.z) / (2 pi)."),
            _mk("latlong_uv", "latlong_uv_mirrored",
                "u runs the wrong way round: u = 0.75 must look toward +X; check the signs in "
                "atan(d.x, -d.z)."),
            _mk("latlong_uv", "latlong_uv_atan_swapped",
                "atan's arguments look swapped: GLSL atan(y, x) is atan2; the azimuth is "
                "atan(d.x, -d.z)."),
            _mk("latlong_dir", "latlong_dir_theta_from_bottom",
                "theta is measured from the wrong pole: theta = pi v is 0 straight up, so "
                "d.y = cos(theta)."),
            _mk("latlong_dir", "latlong_dir_no_offset",
                "phi is off by half a turn: phi = 2 pi (u - 0.5)."),
            _mk("latlong_uv", "latlong_uv_degrees",
                "Your angles look like degrees: GLSL's atan() returns radians, so divide by 2 pi (u) and pi (v), "
                "not by 360 and 180."),
            _mk("latlong_dir", "latlong_dir_degrees",
                "Your angles look like degrees: GLSL's sin() and cos() take radians, so phi = 2 pi (u - 0.5) and "
                "theta = pi v, not 360 (u - 0.5) and 180 v."),
        ),
        standins={"latlong_uv": "return vec2(0.5, 0.5);", "latlong_dir": "return vec3(0.0, 1.0, 0.0);"}),
    Assignment(
        "refract", "Refraction direction, Bec 1997 corrected", "optics/refract_bec97.glsl", "refract_bec97.glsl",
        ("refract_bec97",), lesson="lessons/02_refraction.ipynb",
        mistakes=(
            _mk("refract_bec97", "refract_bec97_slide_k",
                "This is the slide's k = n sqrt(1 + (w - n)(w + n)) with the extra factor n (an "
                "erratum): k must be sqrt(1 + (w - n)(w + n)), which is cos(theta_t); with the "
                "extra n the result is not unit length and bends the wrong amount."),
            _mk("refract_bec97", "refract_bec97_eta_inverted",
                "Your directions match n inverted: n is n1/n2 (incident side over far side, GLSL's "
                "eta), not the slide's IOR n2/n1."),
            _mk("refract_bec97", "refract_bec97_l_as_i",
                "L points AWAY from the surface (L = -I, toward the viewer): your result matches "
                "the formula applied to -L."),
            _mk("refract_bec97", "refract_bec97_no_tir",
                "Total internal reflection: when 1 + (w - n)(w + n) < 0 there is no refracted ray; "
                "return vec3(0.0) as GLSL refract() does (sqrt of a negative number is undefined)."),
            _mk("refract_bec97", "refract_bec97_tir_clamped",
                "Total internal reflection clamped away: with k = sqrt(max(1 + (w - n)(w + n), 0)) a ray that "
                "cannot refract still gets a direction; when the radicand is negative return vec3(0.0)."),
            _mk("refract_bec97", "refract_bec97_slide_normalised",
                "This is the slide's k (with the extra factor n) followed by normalize(): the result is a unit "
                "vector but points the wrong way; remove the factor n from k and nothing needs normalising."),
        ),
        standins={"refract_bec97": "return refract(-L, N, n);"},
        derived={"refract_bec97_slide": (
            "vec3 refract_bec97_slide(vec3 L, vec3 N, float n) {\n"
            "    vec3 t = refract_bec97(L, N, n);\n"
            "    return t + (n - 1.0) * dot(t, N) * N;\n"
            "}\n")}),
    Assignment(
        "fresnel", "Fresnel reflectance: Schlick and exact", "optics/fresnel.glsl", "fresnel.glsl",
        ("fresnel_schlick", "fresnel_exact"), lesson="lessons/03_fresnel.ipynb",
        mistakes=(
            _mk("fresnel_schlick", "fresnel_schlick_slide_exponent",
                "This is the slide's R0 + (1 - R0)^5 cos^5 (an erratum): the fifth power belongs "
                "on (1 - cos): R0 + (1 - R0)(1 - cos)^5. At normal incidence the slide's form "
                "gives 0.86 for glass instead of 0.04."),
            _mk("fresnel_schlick", "fresnel_schlick_theta_i_inside",
                "Leaving the denser medium (n1 > n2) Schlick must use cos(theta_t), and return 1 "
                "beyond the critical angle (total internal reflection)."),
            _mk("fresnel_schlick", "fresnel_schlick_r0_not_squared",
                "R0 = ((n1 - n2) / (n1 + n2))^2: the ratio must be squared."),
            _mk("fresnel_exact", "fresnel_exact_minus",
                "R = (rs^2 + rp^2) / 2: the s and p reflectances are averaged (the slide's minus "
                "sign and its 1/2 on one term only are errata)."),
            _mk("fresnel_exact", "fresnel_exact_no_half",
                "R is the AVERAGE of rs^2 and rp^2: multiply their sum by 1/2."),
            _mk("fresnel_exact", "fresnel_exact_n_swapped",
                "n1 and n2 look swapped: n1 is the index on the incident side, and "
                "cos(theta_t) = sqrt(1 - (n1/n2)^2 (1 - cos_i^2))."),
            _mk("fresnel_schlick", "fresnel_schlick_theta_t_entering",
                "cos(theta_t) belongs to the way OUT of the denser medium (n1 > n2) only: entering it (n1 < n2) "
                "Schlick uses cos(theta_i), the cosine you are given."),
            _mk("fresnel_schlick", "fresnel_schlick_no_matched_case",
                "Equal indices (n1 == n2) mean no interface and R = 0, but Schlick's formula gives (1 - c)^5 "
                "there: return 0 when abs(n1 - n2) < 1e-6, before the formula."),
        ),
        standins={"fresnel_exact": "return 0.0;", "fresnel_schlick": "return 0.0;"},
        withhold=("fresnel_s", "fresnel_p", "fresnel_sin_tan", "fresnel_sin_tan_slide", "fresnel_schlick_slide")),
    Assignment(
        "beer_lambert", "Beer-Lambert absorption from a colour at a depth", "optics/beer_lambert.glsl",
        "beer_lambert.glsl", ("absorption_sigma", "beer_lambert"), lesson="lessons/05_transmittance.ipynb",
        mistakes=(
            _mk("absorption_sigma", "absorption_sigma_log10",
                "Use the natural logarithm: GLSL log() is ln, so sigma = -log(color) / depth "
                "(a base-10 absorbance needs a factor ln 10)."),
            _mk("absorption_sigma", "absorption_sigma_positive_log",
                "sigma must be positive: ln(color) < 0 for a colour below 1, so sigma = -ln(color) / depth."),
            _mk("absorption_sigma", "absorption_sigma_times_depth",
                "Divide by the depth: T(depth) = color means exp(-sigma depth) = color, so "
                "sigma = -ln(color) / depth."),
            _mk("absorption_sigma", "absorption_sigma_unclamped",
                "A black channel gives ln(0) = -inf: clamp the colour to at least 1e-4 first, so "
                "sigma stays finite (sigma = inf times d = 0 is NaN)."),
            _mk("beer_lambert", "beer_lambert_no_minus",
                "Transmittance falls with distance: T = exp(-sigma d), with the minus sign."),
            _mk("beer_lambert", "beer_lambert_negative_d",
                "A negative thickness (depth precision) must count as 0: use max(d, 0.0), or T "
                "exceeds 1."),
        ),
        standins={"absorption_sigma": "return vec3(1.0) - clamp(color, vec3(0.0), vec3(1.0));",
                  "beer_lambert": "return vec3(1.0) / (vec3(1.0) + sigma * max(d, 0.0));"}),
    Assignment(
        "thickness", "Two-pass thickness of a convex object", "thickness/two_pass.glsl", "two_pass.glsl",
        ("two_pass_thickness",), lesson="lessons/05_transmittance.ipynb",
        mistakes=(
            _mk("two_pass_thickness", "two_pass_thickness_signed",
                "Front and back silhouettes rasterise slightly differently, so t_back - t_front can come "
                "out negative, and a pass that drew nothing leaves t = 0: clamp the thickness to 0 and "
                "handle the missing faces."),
            _mk("two_pass_thickness", "two_pass_thickness_swapped",
                "The ray enters at the front face and leaves at the back face: the thickness is "
                "t_back - t_front, not the other way round."),
            _mk("two_pass_thickness", "two_pass_thickness_sum",
                "The thickness is the DIFFERENCE of the two distances along the ray, not their sum."),
            _mk("two_pass_thickness", "two_pass_thickness_no_missing_front",
                "t_front = 0 means the front pass drew nothing there: with the camera outside "
                "(start_inside = 0) the ray never entered the object, so the thickness is 0."),
            _mk("two_pass_thickness", "two_pass_thickness_no_inside",
                "With the camera inside the object (start_inside = 1) there is no front face in "
                "front of the eye: the segment starts at the eye, so the thickness is t_back."),
        ),
        standins={"two_pass_thickness": "return 0.5;"}),
    Assignment(
        "subsurface", "Wrap lighting (Green 2004) and its energy-conserving form", "optics/wrap_diffuse.glsl",
        "wrap_diffuse.glsl", ("wrap_diffuse", "wrap_diffuse_normalised"),
        lesson="lessons/08_subsurface_scattering.ipynb",
        mistakes=(
            _mk("wrap_diffuse", "wrap_diffuse_not_normalised",
                "Divide by (1 + w): D = max(0, (N.L + w) / (1 + w)), so a surface facing the light (N.L = 1) "
                "still gets exactly 1, as with Lambert; without it the lit side is 1 + w times too bright."),
            _mk("wrap_diffuse", "wrap_diffuse_unclamped",
                "Clamp at 0: past the wrapped terminator (N.L < -w) (N.L + w) / (1 + w) is negative, and "
                "negative light darkens what other lights add; use max(..., 0.0)."),
            _mk("wrap_diffuse", "wrap_diffuse_clamped_first",
                "Wrap the SIGNED N.L: clamping N.L to 0 first makes the whole dark side glow w / (1 + w); "
                "the clamp belongs on the result, max((N.L + w) / (1 + w), 0)."),
            _mk("wrap_diffuse", "wrap_diffuse_hill",
                "This is Hill's energy-conserving form, (N.L + w) / (1 + w)^2: wrap_diffuse is Green's, "
                "divided by (1 + w) once; the second division belongs in wrap_diffuse_normalised."),
            _mk("wrap_diffuse_normalised", "wrap_diffuse_normalised_once",
                "Green's wrap integrates to pi (1 + w) over the sphere of directions, Lambert's cosine to pi: "
                "divide by (1 + w) once more, D / (1 + w) = max(0, N.L + w) / (1 + w)^2."),
        ),
        standins={"wrap_diffuse": "return max(n_dot_l, 0.0);", "wrap_diffuse_normalised": "return max(n_dot_l, 0.0);"}),
    Assignment(
        "caustics", "Water caustics: refract the sunlight and land it on the floor", "caustics/refract_to_floor.glsl",
        "refract_to_floor.glsl", ("refract_to_floor",), lesson="lessons/07_caustics.ipynb",
        mistakes=(
            _mk("refract_to_floor", "refract_to_floor_eta_inverted",
                "eta looks inverted: the caller passes eta = n_air / n_water = 1/1.333 (GLSL refract's "
                "incident-over-far ratio); use it as it is, refract(light_dir, N, eta), not 1/eta."),
            _mk("refract_to_floor", "refract_to_floor_normal_flipped",
                "The normal looks flipped, or the light is not refracted at all: N points UP, out of the water, "
                "toward the incoming light, which is what GLSL refract(I, N, eta) wants (dot(N, I) < 0); pass N, "
                "not -N, and follow T = refract(light_dir, N, eta) to the floor."),
            _mk("refract_to_floor", "refract_to_floor_unbent",
                "The light was not refracted: it bends toward the normal entering the water, "
                "T = refract(light_dir, N, eta), and it is T, not light_dir, that you follow to the floor."),
            _mk("refract_to_floor", "refract_to_floor_unguarded",
                "A facet facing away from the light (dot(light_dir, N) >= 0), or a T that does not go down "
                "(T.y > -1e-6), never reaches the floor: return the point straight below S, "
                "vec3(S.x, floor_y, S.z), instead of dividing by T.y."),
        ),
        standins={"refract_to_floor": "return vec3(S.x, floor_y, S.z);"}),
)}


def get(name: str) -> Assignment:
    """The assignment called ``name``; a ValueError lists the known ones."""
    try:
        return ASSIGNMENTS[name]
    except KeyError:
        raise ValueError(f"no assignment named {name!r}; known: {', '.join(ASSIGNMENTS)}") from None
