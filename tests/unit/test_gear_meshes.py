"""Visual gear meshes: watertight, the model's tooth count and pitch radius, in sync with meshes/, and no two
gear bodies interpenetrating beyond their tooth zones at the model's layout."""

import numpy as np
import pytest
import trimesh

from fgmbs.model import load_model
from fgmbs.physics.assembly import assemble
from fgmbs.physics.face_gear import face_gear_geometry
from fgmbs.physics.involute import ADDENDUM, DEDENDUM, radii
from fgmbs.viz.gear_meshes import gear_mesh, load_or_make, mesh_folder
from fgmbs.viz.playback import Layout
from tests.conftest import MODELS

MODEL_FILES = sorted(MODELS.glob("*.toml"))
GEARS = [(path, name) for path in MODEL_FILES for name in load_model(path).gears]


@pytest.fixture(scope="module")
def models():
    return {path: load_model(path) for path in MODEL_FILES}


def tips(angles: np.ndarray) -> int:
    """Number of tooth tips among the angles of tip vertices: runs separated by the large gaps between teeth
    (a tip land's own gap is much smaller than the space between two tips)."""
    a = np.sort(np.mod(angles, 2 * np.pi))
    gaps = np.diff(np.concatenate([a, a[:1] + 2 * np.pi]))
    threshold = 0.5 * (gaps.min() + gaps.max())
    return int(np.sum(gaps > threshold))


@pytest.mark.parametrize("path,name", GEARS, ids=[f"{p.stem}-{n}" for p, n in GEARS])
def test_mesh_is_a_watertight_gear_of_the_model(models, path, name):
    gear = models[path].gears[name]
    mesh = load_or_make(gear, models[path])
    assert mesh.is_watertight and mesh.is_volume
    v = mesh.vertices
    radius, angle = np.hypot(v[:, 0], v[:, 1]), np.arctan2(v[:, 1], v[:, 0])
    if gear.kind == "face":
        top = v[:, 2] > v[:, 2].max() - 1e-6  # 1 um: the float32 of the PLY file
        outer = top & (radius > radius.max() - 1e-6)
        assert tips(angle[outer]) == gear.teeth
        face = face_radii(models[path], gear)  # the teeth span the face width between Litvin's limits
        assert radius[top].min() == pytest.approx(face.inner_radius, abs=1e-5)
        assert radius[top].max() == pytest.approx(face.outer_radius, abs=1e-5)
        assert face.inner_radius < gear.pitch_radius < face.outer_radius
        return
    else:
        bottom = v[:, 2] < v[:, 2].min() + 1e-6  # one transverse section (helical tips turn along the face)
        tip = bottom & (radius > radius.max() - 1e-6)
        assert tips(angle[tip]) == gear.teeth
        pitch = radius.max() - ADDENDUM * gear.module
    assert pitch == pytest.approx(gear.pitch_radius, rel=0.01)  # issue: within 1 %


@pytest.mark.parametrize("path,name", GEARS, ids=[f"{p.stem}-{n}" for p, n in GEARS])
def test_committed_meshes_match_the_model(models, path, name):
    # meshes/ must be what scripts/make_meshes.py makes from the model file today
    gear = models[path].gears[name]
    stored = trimesh.load(mesh_folder(models[path]) / f"{name}.ply", process=False)
    fresh = gear_mesh(gear, models[path])
    assert stored.vertices.shape == fresh.vertices.shape
    assert np.abs(stored.vertices - fresh.vertices).max() < 1e-6  # PLY keeps float32: 1e-7 relative


def face_radii(t, gear):
    pinion = next(t.gears[m.driver] for m in t.meshes.values() if m.driven == gear.name)
    return face_gear_geometry(pinion, gear)


def solid_below_tooth_zone(t, gear, local: np.ndarray) -> np.ndarray:
    """Which points (gear frame) lie inside the gear body proper, not its tooth zone."""
    r = np.hypot(local[:, 0], local[:, 1])
    if gear.kind == "face":
        face = face_radii(t, gear)
        inside_ring = (r > face.inner_radius) & (r < face.outer_radius)
        return (
            inside_ring
            & (local[:, 2] < -DEDENDUM * gear.module - 1e-9)
            & (local[:, 2] > -DEDENDUM * gear.module - 4 * gear.module)
        )
    return (r < radii(gear).root - 1e-9) & (np.abs(local[:, 2]) < gear.face_width / 2)


@pytest.mark.parametrize("path", MODEL_FILES, ids=[p.stem for p in MODEL_FILES])
def test_no_two_gears_interpenetrate_beyond_their_tooth_zones(models, path):
    t = models[path]
    layout = Layout(assemble(t))
    world = {}
    for name, gear in t.gears.items():
        mesh = gear_mesh(gear, t)
        world[name] = mesh.vertices @ layout.rotation0[name].T + layout.position[name]
    for a in t.gears:
        for b, gear in t.gears.items():
            if a == b:
                continue
            local = (world[a] - layout.position[b]) @ layout.rotation0[b]
            assert not solid_below_tooth_zone(t, gear, local).any(), f"{a} enters the body of {b}"


def test_a_left_hand_helical_gear_is_the_mirror_image_of_a_right_hand_one():
    # handedness is what a mirror changes: the left-hand mesh is the right-hand one with z -> -z, and not itself
    import dataclasses

    from fgmbs.viz.gear_meshes import cylindrical_gear_mesh

    gear = load_model(MODELS / "fgdpsts.toml").gears["O6"]
    right = cylindrical_gear_mesh(dataclasses.replace(gear, helix_hand="right")).vertices
    left = cylindrical_gear_mesh(dataclasses.replace(gear, helix_hand="left")).vertices
    ordered = lambda v: v[np.lexsort(np.round(v, 9).T)]
    np.testing.assert_allclose(ordered(left), ordered(right * [1.0, 1.0, -1.0]), atol=1e-9)
    assert not np.allclose(ordered(left), ordered(right), atol=1e-6)
