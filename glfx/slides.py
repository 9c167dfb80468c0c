"""The lecture as data: for each slide, where its code lives in every layer of glfx.

A slide's stem names its code everywhere: ``glfx/<stem>.py`` (float64 twins),
``glfx/passes/<stem>*.py`` (the effect, its options and its GPU passes), ``shaders/<folder>/``
(the chunks), ``glfx/reference/<stem>.py`` (the exact oracle), ``glfx/ladders/<stem>.py``,
``glfx/figures/<stem>.py``, ``tests/test_<stem>.py``; the notebook and the assignment are named
in the record. ``glfx slides`` prints the map; tests/test_slides.py holds it to the files on disk
(every path exists, and every chunk, twin module, effect, option, ladder, lesson and assignment
appears under some slide, or under :data:`SHARED` when it serves them all).

Paths are relative to the repository's root; ``glfx/shaders`` is a link to ``shaders``, so an
installed copy has every path but the lessons and the tests.
"""
from __future__ import annotations

import textwrap
from dataclasses import dataclass
from pathlib import Path

def find_root() -> Path:
    """The checkout the map's paths are relative to: the one holding this package when it has the
    lessons (an editable install), else the nearest checkout at or above the working directory
    (glfx installed from a wheel, run inside its repository), else the folder holding the package
    (an installed wheel alone: lessons, tests and shader sources are then reported missing)."""
    here = Path(__file__).resolve().parent.parent
    if (here / "lessons").is_dir():
        return here
    cwd = Path.cwd().resolve()
    for d in (cwd, *cwd.parents):
        if (d / "lessons").is_dir() and (d / "glfx" / "slides.py").is_file():
            return d
    return here


ROOT = find_root()
"""The repository (see :func:`find_root`)."""


@dataclass(frozen=True)
class Slide:
    """One slide (or slide group) of the lecture and its code.

    Attributes
    ----------
    key : str
        The stem its modules are named by.
    title : str
    physics : str
        The PHYSICS.md section.
    lesson : str
        Notebook under ``lessons/`` (without ``.ipynb``).
    assignment : str or None
        Folder under ``lessons/assignments/``.
    chunks : tuple of str
        Shader files under ``shaders/`` (chunks, and the programs only this slide runs).
    twins : tuple of str
        Modules of float64 twins (``glfx.<stem>``).
    passes : tuple of str
        Modules under ``glfx/passes/``.
    effects : tuple of str
        Effect classes registered with the planner (``glfx.planner.EFFECTS``).
    options : tuple of str
        The render options those effects declare.
    reference : tuple of str
        Modules of the exact oracle its ladder and tests compare with.
    ladders : tuple of str
        ``glfx bench`` names.
    figures : tuple of str
        Modules under ``glfx/figures/``.
    tests : tuple of str
        Test files (besides tests/test_twins.py, which runs every twin).
    """
    key: str
    title: str
    physics: str
    lesson: str
    assignment: str | None
    chunks: tuple = ()
    twins: tuple = ()
    passes: tuple = ()
    effects: tuple = ()
    options: tuple = ()
    reference: tuple = ()
    ladders: tuple = ()
    figures: tuple = ()
    tests: tuple = ()
    note: str = ""

    def paths(self) -> list:
        """Every file and folder this record names, relative to :data:`ROOT`."""
        out = [f"lessons/{self.lesson}.ipynb"]
        if self.assignment:
            out.append(f"lessons/assignments/{self.assignment}")
        out += [f"shaders/{c}" for c in self.chunks]
        out += [module_path(m) for m in self.twins + self.passes + self.reference + self.figures]
        out += list(self.tests)
        return out


def module_path(name: str) -> str:
    """``"glfx.passes.sss"`` -> ``"glfx/passes/sss.py"`` (a package's ``__init__.py``)."""
    p = name.replace(".", "/")
    return f"{p}/__init__.py" if (ROOT / p).is_dir() else f"{p}.py"


SLIDES = (
    Slide("envmap", "Environment maps: lat-long, sphere map, cube map, dynamic cube maps", "9",
          "01_environment_maps", "envmap",
          chunks=("envmap/latlong.glsl", "envmap/latlong_sample.glsl", "envmap/sphere.glsl", "envmap/sphere_sample.glsl",
                  "envmap/cube.glsl", "envmap/cube_local.glsl", "envmap/procedural.glsl", "envmap/environment.glsl", "surface/opaque.glsl",
                  "surface/diffuse_lit.glsl",
                  "programs/background.frag", "programs/bake_latlong.frag", "programs/bake_sphere.frag",
                  "programs/bake_cube.frag", "programs/copy_to_cube.comp", "programs/env_lookup.frag"),
          twins=("glfx.envmap", "glfx.envmap_irradiance"),
          passes=("glfx.passes.envmap", "glfx.passes.envmap_bake", "glfx.passes.envmap_dynamic", "glfx.passes.envmap_irradiance"),
          effects=("EnvironmentEffect", "DynamicCubeEffect", "DiffuseLightingEffect"),
          options=("envmap", "envmap_size", "cube_size", "dynamic_cube", "cube_parallax"),
          reference=("glfx.envmap",), ladders=("envmap",), figures=("glfx.figures.envmap",),
          tests=("tests/test_envmap.py", "tests/test_scenes_opaque.py"),
          note="reference: the procedural environments evaluated exactly (glfx.envmap.evaluate)"),
    Slide("refraction", "Refraction: Snell's law, refract(), the slide's shader per vertex and per fragment", "2",
          "02_refraction", "refract",
          chunks=("optics/refract_bec97.glsl", "surface/glass.glsl", "surface/vertex_shading.glsl"),
          twins=("glfx.refraction",), passes=("glfx.passes.refraction",), effects=("RefractionEffect",),
          options=("shading",), reference=("glfx.reference.sphere", "glfx.reference.rays"), ladders=("fresnel",),
          figures=("glfx.figures.refraction",), tests=("tests/test_refraction.py", "tests/test_camera.py"),
          note="the fresnel ladder also times shading='vertex' against 'fragment'; the medium around an object "
               "is glfx.Scene.outside_ior"),
    Slide("fresnel", "Fresnel reflectance: exact, Schlick, Brewster and critical angles", "3",
          "03_fresnel", "fresnel",
          chunks=("optics/fresnel.glsl", "optics/fresnel_amplitudes.glsl", "optics/fresnel_select.glsl", "optics/fresnel_polarised.glsl",
                  "optics/fresnel_slide.glsl", "optics/transmitted_radiance.glsl"),
          twins=("glfx.fresnel",), passes=("glfx.passes.fresnel",), effects=("FresnelEffect",), options=("fresnel",),
          reference=("glfx.reference.rays", "glfx.ladders.fresnel"), ladders=("fresnel",),
          figures=("glfx.figures.fresnel",), tests=("tests/test_fresnel.py", "tests/test_optics.py"),
          note="reference: the float64 shader twin on an exact sphere (glfx.ladders.fresnel.sphere_shader_twin); "
               "glfx.reference.rays.fresnel_exact is written apart from glfx.fresnel on purpose"),
    Slide("dispersion", "Dispersion: Sellmeier, Cauchy, Abbe; one, three and N wavelengths", "4",
          "04_dispersion", None, twins=("glfx.dispersion",), passes=("glfx.passes.dispersion",),
          effects=("DispersionEffect",), options=("dispersion", "wavelengths"), ladders=("dispersion",),
          figures=("glfx.figures.dispersion",), tests=("tests/test_dispersion.py",),
          note="no chunk of its own: the surface program loops over the samples; reference: 64 wavelengths"),
    Slide("absorption", "Beer-Lambert absorption with a colour at depth", "5",
          "05_transmittance", "beer_lambert", chunks=("optics/beer_lambert.glsl",),
          twins=("glfx.absorption", "glfx.colour"), passes=("glfx.passes.absorption",), effects=("AbsorptionEffect",),
          reference=("glfx.reference.thickness",), ladders=("transmittance",), figures=("glfx.figures.absorption",),
          tests=("tests/test_optics.py", "tests/test_thickness.py"),
          note="reference: the render with the ray-cast thickness uploaded (glfx.passes.thickness.render_with_thickness)"),
    Slide("thickness", "Thickness: two passes, depth peeling, additive depth, the k-buffer", "5",
          "05_transmittance", "thickness",
          chunks=("thickness/thickness.glsl", "thickness/two_pass.glsl", "thickness/layers.glsl",
                  "thickness/additive.glsl", "thickness/kbuffer.glsl", "thickness/kbuffer_key.glsl",
                  "programs/thickness.vert", "programs/thickness_front.frag", "programs/thickness_back.frag",
                  "programs/thickness_peel.frag", "programs/thickness_peel_resolve.frag",
                  "programs/thickness_additive.frag", "programs/thickness_additive_resolve.frag",
                  "programs/thickness_kbuffer.frag", "programs/thickness_kbuffer_resolve.frag"),
          twins=("glfx.thickness",), passes=("glfx.passes.thickness",), effects=("ThicknessEffect",),
          options=("thickness", "peel_layers"), reference=("glfx.reference.thickness",), ladders=("thickness",),
          figures=("glfx.figures.thickness",), tests=("tests/test_thickness.py",)),
    Slide("multiple_refraction", "Multiple refractions: two interfaces in image space, TIR, a traced reference", "6",
          "06_multiple_refractions", None,
          chunks=("multiple_refraction/transmission.glsl", "multiple_refraction/exit_interface.glsl",
                  "multiple_refraction/heightfield.glsl", "multiple_refraction/wyman.glsl",
                  "multiple_refraction/wyman_distance.glsl", "multiple_refraction/wyman_vertex.glsl",
                  "multiple_refraction/oliveira_brauwers.glsl", "multiple_refraction/davis_wyman.glsl",
                  "multiple_refraction/traced.glsl", "multiple_refraction/bvh.glsl",
                  "multiple_refraction/trace_opaque.glsl",
                  "multiple_refraction/layered.glsl", "multiple_refraction/layered_step.glsl",
                  "programs/layered_capture.frag", "programs/layered_resolve.comp",
                  "multiple_refraction/ray_triangle.glsl", "programs/heightfield.frag", "programs/normal_distance.vert",
                  "programs/normal_distance.comp", "programs/refraction_probe.frag"),
          twins=("glfx.multiple_refraction",),
          passes=("glfx.passes.multiple_refraction", "glfx.passes.multiple_refraction_traced",
                  "glfx.passes.multiple_refraction_layered"),
          effects=("MultipleRefractionEffect", "TracedEffect", "LayeredEffect"),
          options=("refraction", "march_steps", "tir_bounces", "trace_depth", "trace_prune", "layered_layers", "layered_depth",
                   "layered_pixels"),
          reference=("glfx.reference.multiple_refraction", "glfx.reference.sphere"), ladders=("refraction",),
          figures=("glfx.figures.multiple_refraction", "glfx.figures.multiple_refraction_scenes"),
          tests=("tests/test_multiple_refraction.py", "tests/test_layered.py", "tests/test_visibility.py"),
          note="refraction='traced' is the in-GPU reference; glfx.reference.multiple_refraction.trace_glass its twin"),
    Slide("caustics", "Caustics: water caustics on a pool floor (GSC, the forward mesh, photons)", "7",
          "07_caustics", "caustics",
          chunks=("caustics/water_surface.glsl", "caustics/refract_to_floor.glsl", "caustics/caustic_irradiance.glsl",
                  "caustics/area_ratio.glsl", "caustics/pixel_coverage.glsl", "caustics/gsc_sun.glsl", "caustics/caustic_light.glsl",
                  "programs/caustics_gsc.vert", "programs/caustics_gsc.frag", "programs/caustics_mesh.vert",
                  "programs/caustics_mesh.geom", "programs/caustics_mesh.frag"),
          twins=("glfx.caustics",), passes=("glfx.passes.caustics",), effects=("CausticsEffect",),
          options=("caustics", "caustics_grid", "caustics_area", "caustics_photons", "caustics_seed",
                   "caustics_map_size"),
          reference=("glfx.reference.caustics",), ladders=("caustics",), figures=("glfx.figures.caustics",),
          tests=("tests/test_caustics.py",),
          note="a scene asks for caustics with glfx.Water and an object inside it; glfx.caustics.WaterCaustics "
               "is the facade that reads the floor's map"),
    Slide("sss", "Subsurface scattering: wrap, Frostbite, Green's depth map, the dipole", "8",
          "08_subsurface_scattering", "subsurface",
          chunks=("optics/wrap_diffuse.glsl", "optics/dipole.glsl", "sss/scatter_band.glsl", "sss/wrap_lighting.glsl",
                  "sss/frostbite.glsl", "sss/frostbite_lighting.glsl", "sss/local_thickness_vertex.glsl",
                  "sss/light_space.glsl", "sss/depth_map_lighting.glsl", "sss/dipole_profile.glsl",
                  "sss/dipole_lighting.glsl", "sss/slab_transmittance.glsl", "sss/thin_path.glsl", "sss/slab_table.glsl", "sss/random_walk.glsl", "sss/traced.glsl", "surface/translucent.glsl", "programs/light_map.vert",
                  "programs/light_map.frag", "programs/local_thickness.comp", "programs/sss_path_probe.frag"),
          twins=("glfx.sss",), passes=("glfx.passes.sss", "glfx.passes.sss_draws"), effects=("SssEffect",),
          options=("sss", "sss_attenuation", "sss_path", "sss_wrap", "sss_map_size", "sss_samples", "sss_seed"), reference=("glfx.reference.sss",), ladders=("sss", "sss-torus"),
          figures=("glfx.figures.sss",), tests=("tests/test_sss.py", "tests/test_sss_traced.py", "tests/test_sss_thin.py", "tests/test_sss_walk_table.py"),
          note="the material is glfx.Translucent; the assignment is named subsurface"),
)
"""The slides, in lecture order."""

SHARED = {
    "chunks": ("common/camera.glsl", "common/constants.glsl", "programs/surface.vert", "programs/surface.frag",
               "programs/fullscreen.vert", "programs/gbuffer.frag", "programs/depth_only.frag"),
    "passes": ("glfx.passes.surface", "glfx.passes.gbuffer", "glfx.passes.antialias"),
    "effects": ("MaterialEffect", "AntiAliasing"),
    "options": ("samples",),          # anti-aliasing serves every slide
    "ladders": ("antialias",),
    "reference": ("glfx.reference.rays", "glfx.reference.sphere"),
    "twins": ("glfx.numerics", "glfx.twin_specs"),
    "figures": ("glfx.figures.common",),
}
"""What serves every slide: the surface program and its pass, the camera, the oracles' rays, the
figures' shared helpers."""


def get(key: str) -> Slide:
    """The slide ``key`` (a stem), or a KeyError naming the known ones."""
    for s in SLIDES:
        if s.key == key:
            return s
    raise KeyError(f"no slide {key!r}; known: {', '.join(s.key for s in SLIDES)}")


def describe(slide: Slide, root: Path = ROOT) -> str:
    """The slide's map in a few lines, paths relative to ``root`` (a missing one is marked)."""
    def mark(p):
        return p if (root / p).exists() else f"{p} (missing)"

    def line(label, items):
        if not items:
            return None
        return textwrap.fill(", ".join(items), width=100, initial_indent=f"  {label:<11}", subsequent_indent=" " * 13,
                             break_on_hyphens=False, break_long_words=False)
    lines = [f"{slide.key}: {slide.title} (PHYSICS.md section {slide.physics})",
             line("lesson", [mark(f"lessons/{slide.lesson}.ipynb")]),
             line("assignment", [mark(f"lessons/assignments/{slide.assignment}/")] if slide.assignment else []),
             line("chunks", [mark(f"shaders/{c}") for c in slide.chunks]),
             line("twins", [mark(module_path(m)) for m in slide.twins]),
             line("passes", [mark(module_path(m)) for m in slide.passes]),
             line("effects", list(slide.effects)),
             line("options", list(slide.options)),
             line("reference", [mark(module_path(m)) for m in slide.reference]),
             line("ladders", [f"glfx bench {k}" for k in slide.ladders]),
             line("figures", [mark(module_path(m)) for m in slide.figures]),
             line("tests", [mark(t) for t in slide.tests]),
             line("note", [slide.note] if slide.note else [])]
    return "\n".join(x for x in lines if x)


def missing(root: Path = ROOT) -> list:
    """Every path the map names that does not exist under ``root``."""
    out = [p for s in SLIDES for p in s.paths() if not (root / p).exists()]
    out += [f"shaders/{c}" for c in SHARED["chunks"] if not (root / "shaders" / c).exists()]
    out += [module_path(m) for k in ("passes", "reference", "twins") for m in SHARED[k]
            if not (root / module_path(m)).exists()]
    return out


def text(root: Path = ROOT) -> str:
    """The whole map, as ``glfx slides`` prints it."""
    head = (f"{len(SLIDES)} slides; a slide's stem names its code in every layer "
            "(glfx/<stem>.py, glfx/passes/<stem>*.py, glfx/ladders, glfx/figures, tests/test_<stem>.py)")
    shared = ("shared by every slide: " + ", ".join(f"shaders/{c}" for c in SHARED["chunks"]) + "; "
              + ", ".join(module_path(m) for m in SHARED["passes"]) + " (" + ", ".join(SHARED["effects"]) + ")")
    return "\n\n".join([head] + [describe(s, root) for s in SLIDES] + [shared])
