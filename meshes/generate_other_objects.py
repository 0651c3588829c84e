#!/usr/bin/env python3
"""Generates the second validation scene's objects (config/scenes/other_objects.yaml): three
objects of about the built-in ones' size but other shapes, so the validation can show that
nothing is tuned to the built-in three. Uses generate_builtin.py's mesh writers; pure Python,
deterministic. Run from the repository root: python3 meshes/generate_other_objects.py

- carton: a drink carton, 7 x 9 x 22 cm, with a gable top (binary STL)
- bottle: a water bottle, r = 3.5 cm, 23 cm tall, rounded shoulder and a neck (OBJ)
- prism: a hexagonal tin, circumradius 5 cm, 15 cm tall (ASCII STL)
Each has its origin at the centre of its base, z up.
"""
import os

from generate_builtin import ROOT, box_mesh, frustum_mesh, merge, write_obj, write_stl_ascii, write_stl_binary


def carton():
    body = box_mesh((-0.035, -0.045, 0.0), (0.035, 0.045, 0.20))
    # the gable: a ridge along y, 2 cm high, as a triangular prism
    v = [(-0.035, -0.045, 0.20), (0.035, -0.045, 0.20), (0.0, -0.045, 0.22),
         (-0.035, 0.045, 0.20), (0.035, 0.045, 0.20), (0.0, 0.045, 0.22)]
    f = [(0, 1, 2), (3, 5, 4), (0, 4, 1), (0, 3, 4), (1, 5, 2), (1, 4, 5), (2, 3, 0), (2, 5, 3)]  # outward
    return merge(body, (v, f))


def bottle():
    body = frustum_mesh(0.035, 0.035, 0.0, 0.16, n=48)
    shoulder1 = frustum_mesh(0.035, 0.030, 0.16, 0.18, n=48)
    shoulder2 = frustum_mesh(0.030, 0.015, 0.18, 0.20, n=48)
    neck = frustum_mesh(0.014, 0.014, 0.20, 0.23, n=32)
    return merge(body, shoulder1, shoulder2, neck)


def main():
    d = os.path.join(ROOT, "meshes")
    v, f = carton()
    write_stl_binary(os.path.join(d, "carton.stl"), v, f, "carton")
    v, f = bottle()
    write_obj(os.path.join(d, "bottle.obj"), v, f, "bottle")
    v, f = frustum_mesh(0.05, 0.05, 0.0, 0.15, n=6)
    write_stl_ascii(os.path.join(d, "prism.stl"), v, f, "prism")
    print("wrote meshes/{carton.stl,bottle.obj,prism.stl}")


if __name__ == "__main__":
    main()
