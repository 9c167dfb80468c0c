"""Float64 numpy twins of the glfx GLSL optics functions, under the one name CONVENTIONS.md gives them.

Every function here has the same name and argument order as the GLSL function it mirrors, so a
chunk can be checked against its twin with ``glfx.glsl.evaluate(name, **arrays)``. The twins
live in one module per slide and are gathered here:

==============================  ==========================================================
:mod:`glfx.refraction`          ``reflect``, ``refract``, ``faceforward``, ``refract_bec97`` (+ ``_slide``)
:mod:`glfx.fresnel`             ``fresnel_exact``, ``fresnel_schlick``, ``fresnel_s``/``_p``, ``fresnel_r0``,
                                the slide's forms, ``transmitted_radiance_scale``, critical and Brewster angles
:mod:`glfx.dispersion`          Sellmeier, Cauchy, Abbe, spectral samples and weights
:mod:`glfx.absorption`          ``absorption_sigma``, ``beer_lambert``
:mod:`glfx.colour`              ``srgb_to_linear``, ``linear_to_srgb``, ``hex_to_linear``
:mod:`glfx.sss`                 ``scattering_albedo``, ``reduced_albedo``, ``wrap_diffuse``, ``jensen_fdr``,
                                ``dipole_rd``, ``dipole_total_reflectance``
==============================  ==========================================================

Conventions (CONVENTIONS.md, PHYSICS.md section 0): ``I`` points toward the surface, ``N`` is the
unit normal on the incident side, ``eta = n1 / n2`` as in GLSL ``refract``, ``cos_i = -dot(N, I)``.
The lecture slides use ``L = -I`` and ``n`` for the relative index; the ``*_slide`` functions
reproduce the slides as printed, errors included, so a lesson can show them next to the
corrected form. The cross-language test's inputs and tolerances: :mod:`glfx.twin_specs`.
"""
from __future__ import annotations

from .absorption import ABSORPTION_COLOR_MIN, BEER_LAMBERT_MAX_EXPONENT, absorption_sigma, beer_lambert
from .colour import hex_to_linear, linear_to_srgb, srgb_to_linear
from .dispersion import (LAMBDA_C_NM, LAMBDA_D_NM, LAMBDA_F_NM, XYZ_TO_SRGB, abbe_from_gltf_dispersion,
                         abbe_number, cauchy_ior, cie_xyz_wyman, ior_from_abbe, rgb_wavelengths,
                         sellmeier_ior, spectral_wavelengths, spectral_weights)
from .fresnel import (brewster_angle, critical_angle, fresnel_exact, fresnel_p, fresnel_r0, fresnel_s,
                      fresnel_schlick, fresnel_schlick_slide, fresnel_sin_tan, fresnel_sin_tan_slide,
                      transmitted_radiance_scale)
from .refraction import faceforward, reflect, refract, refract_bec97, refract_bec97_slide
from .sss import (dipole_rd, dipole_total_reflectance, jensen_fdr, reduced_albedo, scattering_albedo,
                  wrap_diffuse)

__all__ = [
    # refraction directions
    "reflect", "refract", "faceforward", "refract_bec97", "refract_bec97_slide",
    # Fresnel
    "fresnel_exact", "fresnel_schlick", "fresnel_s", "fresnel_p", "fresnel_r0",
    "fresnel_sin_tan", "fresnel_sin_tan_slide", "fresnel_schlick_slide",
    "transmitted_radiance_scale", "critical_angle", "brewster_angle",
    # dispersion
    "LAMBDA_D_NM", "LAMBDA_F_NM", "LAMBDA_C_NM",
    "sellmeier_ior", "cauchy_ior", "abbe_number", "ior_from_abbe",
    "abbe_from_gltf_dispersion", "cie_xyz_wyman", "XYZ_TO_SRGB",
    "spectral_weights", "spectral_wavelengths", "rgb_wavelengths",
    # colour and absorption
    "srgb_to_linear", "linear_to_srgb", "hex_to_linear",
    "ABSORPTION_COLOR_MIN", "BEER_LAMBERT_MAX_EXPONENT",
    "absorption_sigma", "beer_lambert",
    # subsurface
    "scattering_albedo", "reduced_albedo", "wrap_diffuse", "jensen_fdr",
    "dipole_rd", "dipole_total_reflectance",
]
