"""Visual gear geometry with trimesh: involute spur and helical gears, face
gears with straight radial teeth on one face, and plain cylinders for shafts
and rotors. Each mesh is in the body's own frame: axis along local z, centre
at the origin (a face gear's pitch plane at z = 0, its teeth pointing to +z).
Physics never reads these meshes."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fgmbs.physics.involute import ADDENDUM, DEDENDUM, half_thickness_angle, radii


def transverse_outline(gear, points_per_flank: int = 6) -> np.ndarray:
    """Closed outline of the transverse section [m], (N, 2), angles strictly
    increasing: per tooth the right flank root to tip, the tip land, the left
    flank tip to root and a point mid-way along the root; tooth thickness half
    the circular pitch at the pitch circle (no backlash)."""
    r = radii(gear)
    # below the base circle the flank runs to the root through one fillet point, a fifth of the way into the
    # tooth space (a radial flank would repeat an angle, which the ring triangulation cannot take)
    start = max(r.root, r.base)
    radius = np.linspace(start, r.tip, points_per_flank)
    psi = half_thickness_angle(gear, radius)
    if r.root < start:
        radius = np.concatenate([[r.root], radius])
        psi = np.concatenate([[psi[0] + 0.2 * (np.pi / gear.teeth - psi[0])], psi])
    points = []
    for k in range(gear.teeth):
        centre = 2 * np.pi * k / gear.teeth
        right = [(rad, centre - a) for rad, a in zip(radius, psi)]
        left = [(rad, centre + a) for rad, a in zip(radius[::-1], psi[::-1])]
        points += right + left + [(r.root, centre + np.pi / gear.teeth)]
    rad, ang = np.array(points).T
    return np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])


def _ring_mesh(outer_layers: list[np.ndarray], inner_layers: list[np.ndarray], heights: np.ndarray):
    """Watertight mesh between an outer and an inner closed outline (same
    point count, matching angles) stacked at `heights`."""
    import trimesh

    n = len(outer_layers[0])
    vertices, faces = [], []
    for outer, inner, z in zip(outer_layers, inner_layers, heights):
        vertices.append(np.column_stack([outer, np.full(n, z)]))
        vertices.append(np.column_stack([inner, np.full(n, z)]))
    vertices = np.concatenate(vertices)
    i = np.arange(n)
    j = (i + 1) % n
    for layer in range(len(heights) - 1):
        o0, i0, o1, i1 = 2 * layer * n, (2 * layer + 1) * n, (2 * layer + 2) * n, (2 * layer + 3) * n
        faces += [np.column_stack([o0 + i, o0 + j, o1 + j]), np.column_stack([o0 + i, o1 + j, o1 + i])]  # outer wall
        faces += [np.column_stack([i0 + i, i1 + j, i0 + j]), np.column_stack([i0 + i, i1 + i, i1 + j])]  # bore
    bottom_o, bottom_i = 0, n
    top_o, top_i = 2 * (len(heights) - 1) * n, (2 * len(heights) - 1) * n
    faces += [
        np.column_stack([bottom_o + i, bottom_i + j, bottom_o + j]),
        np.column_stack([bottom_o + i, bottom_i + i, bottom_i + j]),
    ]
    faces += [np.column_stack([top_o + i, top_o + j, top_i + j]), np.column_stack([top_o + i, top_i + j, top_i + i])]
    mesh = trimesh.Trimesh(vertices, np.concatenate(faces), process=True)
    mesh.fix_normals()
    return mesh


def cylindrical_gear_mesh(gear, layers: int = 9):
    """Spur (layers are equal) or helical gear (each layer turned by
    z tan(beta) / r_p, positive about z for a right hand: a right-handed screw
    in any right-handed frame) of the gear's face width, centred on z = 0."""
    outline = transverse_outline(gear)
    angle = np.arctan2(outline[:, 1], outline[:, 0])
    bore = radii(gear).bore * np.column_stack([np.cos(angle), np.sin(angle)])
    heights = np.linspace(-gear.face_width / 2, gear.face_width / 2, layers if gear.helix_angle else 2)
    hand = -1.0 if gear.helix_hand == "left" else 1.0
    outer, inner = [], []
    for z in heights:
        twist = hand * z * np.tan(gear.helix_angle) / gear.pitch_radius
        c, s = np.cos(twist), np.sin(twist)
        turn = np.array([[c, -s], [s, c]])
        outer.append(outline @ turn.T)
        inner.append(bore @ turn.T)
    return _ring_mesh(outer, inner, heights)


def face_gear_mesh(gear, r_in: float, r_out: float, base_thickness: float | None = None):
    """Face gear: an annulus from r_in to r_out [m] (the face width between
    Litvin's limits, fgmbs.physics.face_gear) with straight radial teeth on its
    +z face (a trapezoid per pitch: root, flank, tip, flank in equal quarters),
    pitch plane at z = 0."""
    import trimesh

    m, z = gear.module, gear.teeth
    base = base_thickness or 4 * m
    bottom = -DEDENDUM * m - base
    profile_angle = (np.arange(4 * z) + 0.5) * 2 * np.pi / (4 * z)
    profile_height = np.tile([-DEDENDUM * m, -DEDENDUM * m, ADDENDUM * m, ADDENDUM * m], z)  # root, root, tip, tip
    n = len(profile_angle)
    c, s = np.cos(profile_angle), np.sin(profile_angle)
    rings = [(r_out, profile_height), (r_in, profile_height), (r_in, np.full(n, bottom)), (r_out, np.full(n, bottom))]
    vertices = np.concatenate([np.column_stack([r * c, r * s, h]) for r, h in rings])
    i = np.arange(n)
    j = (i + 1) % n
    faces = []
    for a in range(4):  # top, inner wall, bottom, outer wall: four strips round the ring
        b = (a + 1) % 4
        faces += [
            np.column_stack([a * n + i, b * n + i, b * n + j]),
            np.column_stack([a * n + i, b * n + j, a * n + j]),
        ]
    mesh = trimesh.Trimesh(vertices, np.concatenate(faces), process=True)
    mesh.fix_normals()
    return mesh


def gear_mesh(gear, transmission):
    """The gear's mesh; a face gear takes its radii from the pinion it meshes with."""
    if gear.kind != "face":
        return cylindrical_gear_mesh(gear)
    from fgmbs.physics.face_gear import face_gear_geometry

    mesh = next(m for m in transmission.meshes.values() if gear.name in (m.driver, m.driven))
    pinion = transmission.gears[mesh.driven if mesh.driver == gear.name else mesh.driver]
    geometry = face_gear_geometry(pinion, gear)
    return face_gear_mesh(gear, geometry.inner_radius, geometry.outer_radius)


def cylinder_mesh(radius: float, length: float):
    """A shaft or rotor along local z, centred on the origin."""
    import trimesh

    return trimesh.creation.cylinder(radius=radius, height=length, sections=32)


def mesh_folder(transmission) -> Path:
    """meshes/MODEL beside the models/ folder the model file came from."""
    return Path(transmission.source).resolve().parents[1] / "meshes" / transmission.name


def load_or_make(gear, transmission):
    """The gear's mesh from meshes/ when it is there (scripts/make_meshes.py writes it), else made now."""
    import trimesh

    path = mesh_folder(transmission) / f"{gear.name}.ply"
    return trimesh.load(path, process=False) if path.exists() else gear_mesh(gear, transmission)


def write_meshes(transmission, folder: str | Path) -> list[Path]:
    """One binary PLY per gear: meshes/MODEL/GEAR.ply."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for gear in transmission.gears.values():
        path = folder / f"{gear.name}.ply"
        gear_mesh(gear, transmission).export(path)
        paths.append(path)
    return paths
