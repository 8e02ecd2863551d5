#!/usr/bin/env python3
"""Renders the preview's sphere scene with Mitsuba 3 (variant scalar_rgb), the
reference of preview/tests/mitsuba.rs.

    mitsuba_reference.py MATERIAL OUT.bin [--size N] [--spp N] [--max-depth N]
                         [--ground | --no-ground] [--seed N] [--time]

The scene is the one `Shape::Sphere` renders (preview/src/render.rs): the unit
sphere at the origin, seen from (0, 0.35, 3.4) looking at the origin, up +y,
a vertical field of view of 40 degrees, a box pixel filter (the preview
jitters uniformly within each pixel); optionally the grey (albedo 0.5)
Lambertian ground at y = -1 (a 2000 x 2000 square: the preview's plane is
infinite, and the directions that miss the square lie within 0.04 degrees of
the horizon, where both see radiance 1 anyway); a uniform environment of
radiance 1 that the camera sees too. `--max-depth N` is the preview's depth
(scattering events); Mitsuba's `max_depth` counts the camera segment, so it
gets N + 1.

OUT.bin holds width, height (two little-endian u32) and then width * height * 3
little-endian f32: linear RGB, row by row from the top (the preview's pixel
(0, 0) is the top-left one, as Mitsuba's).

Materials (each mapped exactly onto a preview material, see docs/preview.md):
  diffuse       Lambert, reflectance (0.8, 0.4, 0.2)
  ggx           roughconductor, GGX, alpha 0.3, material "none" (eta 0, k 1:
                Fresnel 1 at every angle), specular_reflectance
                (0.95, 0.64, 0.54): the preview's microfacet_ggx_smith with that
                tint (no Fresnel loss, separable Smith G, VNDF sampling)
  glass         smooth dielectric, int_ior 1.5, ext_ior 1
  rough-glass   roughdielectric, GGX, alpha 0.2, int_ior 1.5: the preview's
                microfacet_ggx_smith in scatter_reflect_transmit with ior 1.5
  medium        smooth dielectric (int_ior 1.5) around a homogeneous medium of
                absorption (0.05, 0.1, 0.2) and scattering (0.4, 0.8, 1.6) per
                unit length with a Henyey-Greenstein phase function of g 0.4,
                rendered by the volpath integrator: the preview's specular
                scatter_reflect_transmit with that material_volume and an
                anisotropic_vdf of directional_bias 0.4
"""

import argparse
import struct
import sys
import time

import mitsuba as mi
import numpy as np

mi.set_variant("scalar_rgb")

MATERIALS = {
    "diffuse": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.8, 0.4, 0.2]}},
    "ggx": {
        "type": "roughconductor",
        "distribution": "ggx",
        "alpha": 0.3,
        "material": "none",
        "specular_reflectance": {"type": "rgb", "value": [0.95, 0.64, 0.54]},
    },
    "glass": {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0},
    "rough-glass": {
        "type": "roughdielectric",
        "distribution": "ggx",
        "alpha": 0.2,
        "int_ior": 1.5,
        "ext_ior": 1.0,
    },
    "medium": {"type": "dielectric", "int_ior": 1.5, "ext_ior": 1.0},
}

ABSORPTION = np.array([0.05, 0.1, 0.2])
SCATTERING = np.array([0.4, 0.8, 1.6])
# The media inside the sphere, by material.
MEDIA = {
    "medium": {
        "type": "homogeneous",
        # Mitsuba reads an RGB within [0, 1]: the extinction is that times
        # `scale`.
        "sigma_t": {"type": "rgb", "value": list((ABSORPTION + SCATTERING) / (ABSORPTION + SCATTERING).max())},
        "scale": float((ABSORPTION + SCATTERING).max()),
        "albedo": {"type": "rgb", "value": list(SCATTERING / (ABSORPTION + SCATTERING))},
        "phase": {"type": "hg", "g": 0.4},
    }
}


def scene(material, size, spp, max_depth, ground, seed):
    description = {
        "type": "scene",
        "integrator": {
            "type": "volpath" if material in MEDIA else "path",
            "max_depth": max_depth + 1,
            "hide_emitters": False,
        },
        "sensor": {
            "type": "perspective",
            "fov_axis": "y",
            "fov": 40.0,
            "near_clip": 0.001,
            "far_clip": 10000.0,
            "to_world": mi.ScalarTransform4f().look_at(
                origin=[0.0, 0.35, 3.4], target=[0.0, 0.0, 0.0], up=[0.0, 1.0, 0.0]
            ),
            "sampler": {"type": "independent", "sample_count": spp, "seed": seed},
            "film": {
                "type": "hdrfilm",
                "width": size,
                "height": size,
                "pixel_format": "rgb",
                "component_format": "float32",
                "rfilter": {"type": "box"},
            },
        },
        "environment": {"type": "constant", "radiance": {"type": "rgb", "value": [1.0, 1.0, 1.0]}},
        "sphere": {"type": "sphere", "center": [0.0, 0.0, 0.0], "radius": 1.0, "bsdf": MATERIALS[material]},
    }
    if material in MEDIA:
        description["sphere"]["interior"] = MEDIA[material]
    if ground:
        # A rectangle spans [-1, 1]^2 in its xy plane with normal +z; turned
        # so that the normal is +y, scaled and lowered to y = -1.
        description["ground"] = {
            "type": "rectangle",
            "to_world": mi.ScalarTransform4f()
            .translate([0.0, -1.0, 0.0])
            .rotate([1.0, 0.0, 0.0], -90.0)
            .scale([1000.0, 1000.0, 1.0]),
            "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.5, 0.5, 0.5]}},
        }
    return mi.load_dict(description)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("material", choices=sorted(MATERIALS))
    parser.add_argument("out")
    parser.add_argument("--size", type=int, default=64)
    parser.add_argument("--spp", type=int, default=256)
    parser.add_argument("--max-depth", type=int, default=64)
    parser.add_argument("--ground", action=argparse.BooleanOptionalAction, default=True)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--time", action="store_true", help="print the render's seconds (scene loaded) on standard output")
    args = parser.parse_args()

    loaded = scene(args.material, args.size, args.spp, args.max_depth, args.ground, args.seed)
    started = time.perf_counter()
    image = mi.render(loaded)
    if args.time:
        print(f"{time.perf_counter() - started:.4f}")
    pixels = np.asarray(image, dtype="<f4")
    if pixels.ndim != 3 or pixels.shape[2] != 3:
        sys.exit(f"unexpected image shape {pixels.shape}")
    height, width = pixels.shape[0], pixels.shape[1]
    with open(args.out, "wb") as out:
        out.write(struct.pack("<II", width, height))
        out.write(np.ascontiguousarray(pixels).tobytes())


if __name__ == "__main__":
    main()
