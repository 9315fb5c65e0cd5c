"""ISO 6336-1's resonance speed n_E1 and the command line of `fgmbs speeds`
(issue 20, item 4); the sweep's physics is tests/validation/test_speed_sweep.py."""

import json

import numpy as np
import pytest

from fgmbs.cli import main
from fgmbs.load_sharing import ESTIMATOR
from fgmbs.modelfile import load_model
from fgmbs.modes import modes
from fgmbs.physics.assembly import assemble
from fgmbs.physics.iso6336 import reduced_mass, resonance_speed
from fgmbs.speed_sweep import find_resonances, pair_resonances
from tests.conftest import MODELS

# A KISSsoft rating report (KISSsoft 03/2017, ISO 6336:2006 method B) of the third stage of the NREL 5 MW
# gearbox, github.com/gfsReboucas/Drivetrain @NREL_5MW/stage_03.rtf: z = 24 / 95, m_n = 14 mm, beta = 10 deg,
# b = 360 mm, alpha_n = 20 deg, x = 0.48 / 0.6691, a = 861 mm, n1 = 1165.9 rpm; it prints c_gamma_alpha = 18.632
# N/(mm um), m_red = 0.36503 kg/mm, n_E1 = 2843 1/min and N = 0.410
KISSSOFT = {"c_gamma_alpha": 18.632, "m_red": 0.36503, "n_E1": 2843.0, "N": 0.410, "n1": 1165.9}
# the report's tip, root and inner diameters [mm] (d_m = (d_a + d_f) / 2, the solid disc ISO 6336-1 6.5.9 takes)
BLANKS = {"pinion": (380.747, 319.623, 179.10), "gear": (1395.376, 1334.252, 1193.32)}


def test_n_E1_formula_gives_the_kisssoft_reports_figure():
    # c_gamma_alpha [N/(mm um)] = 1e9 N/m^2, m_red [kg/mm] = 1e3 kg/m
    n_e1 = resonance_speed(KISSSOFT["c_gamma_alpha"] * 1e9, KISSSOFT["m_red"] * 1e3, 24)
    assert n_e1 == pytest.approx(KISSSOFT["n_E1"], abs=0.5)  # 2842.66: the report rounds to the rpm
    assert KISSSOFT["n1"] / n_e1 == pytest.approx(KISSSOFT["N"], abs=5e-4)


def kisssoft_pair(spur_pair_path):
    """The report's pair as an fgmbs model (models/spur_pair.toml changed): each gear's inertia that of its solid
    disc of the mean diameter with its bore, density 7830 kg/m^3 (ISO 6336-1's steel), and the report's
    c_gamma_alpha b as a constant normal mesh stiffness, c_gamma_alpha b / cos^2(beta_b)."""
    b, rho, beta_b = 0.360, 7830.0, np.radians(9.391)  # the report's base helix angle
    change = {
        "operating.input_speed_rpm": KISSSOFT["n1"],
        "operating.input_power_W": 5.0e6,
        "gear.gear.centre_mm": [861.0, 0.0, 0.0],
        "mesh.12.stiffness": {
            "kind": "constant",
            "value_N_per_mm": KISSSOFT["c_gamma_alpha"] * 1e3 * 360.0 / np.cos(beta_b) ** 2,
        },
    }
    for gear, teeth, shift, hand in (("pinion", 24, 0.48, "right"), ("gear", 95, 0.6691, "left")):
        tip, root, bore = (d / 1e3 for d in BLANKS[gear])
        mean = (tip + root) / 2
        change.update(
            {
                f"gear.{gear}.kind": "helical",
                f"gear.{gear}.helix_angle_deg": 10.0,
                f"gear.{gear}.helix_hand": hand,
                f"gear.{gear}.teeth": teeth,
                f"gear.{gear}.module_mm": 14.0,
                f"gear.{gear}.profile_shift": shift,
                f"gear.{gear}.face_width_mm": 360.0,
                f"gear.{gear}.inertia_kg_m2": rho * np.pi * b * (mean**4 - bore**4) / 32,
                f"gear.{gear}.mass_kg": rho * np.pi * b * (mean**2 - bore**2) / 4,
            }
        )
    return load_model(spur_pair_path, change)


def test_fgmbs_computes_the_kisssoft_pairs_n_E1_from_its_own_bodies_and_stiffness(spur_pair_path):
    asm = assemble(kisssoft_pair(spur_pair_path))
    pair = pair_resonances(asm)["12"]
    # m_red from fgmbs's base radii (d_b 320.026 / 1266.770 mm in the report) and the discs' inertias
    assert pair.reduced_mass / 360.0 == pytest.approx(KISSSOFT["m_red"], rel=2e-5)
    assert pair.mesh_stiffness / 360e6 == pytest.approx(KISSSOFT["c_gamma_alpha"], rel=1e-4)
    assert pair.n_E1_rpm == pytest.approx(KISSSOFT["n_E1"], abs=1.0)  # measured 2842.7
    assert pair.pinion == "pinion"
    assert pair.input_rpm == pytest.approx(pair.n_E1_rpm, rel=1e-12)  # the pinion is the input


def test_n_E1_of_the_spur_pair_by_hand_and_against_its_torsional_mode(spur_pair_path):
    # by hand: r_b = 30 and 60 mm x cos 20 deg, m* = I / r_b^2: 0.3775 and 1.5083 kg, m_red = 0.3019 kg,
    # n_E1 = 30 / (pi 20) sqrt(5e7 / 0.3019) = 6144 rpm
    r1, r2 = 0.030 * np.cos(np.radians(20)), 0.060 * np.cos(np.radians(20))
    m_red = 1 / (r1**2 / 3.0e-4 + r2**2 / 4.795e-3)
    by_hand = 30 / (np.pi * 20) * np.sqrt(5e7 / m_red)
    pair = pair_resonances(assemble(load_model(spur_pair_path)))["12"]
    assert pair.reduced_mass == pytest.approx(m_red, rel=1e-9)
    assert pair.n_E1_rpm == pytest.approx(by_hand, rel=1e-9)
    assert by_hand == pytest.approx(6144.3, abs=0.1)
    # on supports a million times stiffer than the model's, the torsional mode is ISO's pair on rigid supports: its
    # mesh frequency meets the mode at n_E1 (60 f / z1)
    rigid = modes(assemble(load_model(spur_pair_path, {"bearing_stiffness_factor": 1e6})))
    torsional = next(m for m in rigid if m.kind == "torsional")
    assert 60 * torsional.undamped_frequency_Hz / 20 == pytest.approx(by_hand, rel=1e-5)
    # with the input geared down the pinion's n_E1 is met at the input speed that gives its mesh frequency
    assert resonance_speed(5e7, m_red, 20) == pytest.approx(by_hand, rel=1e-12)
    assert reduced_mass(3.0e-4, r1, 4.795e-3, r2) == pytest.approx(m_red, rel=1e-12)


def test_find_resonances_puts_a_sampled_peak_at_its_parabolas_vertex():
    speeds = np.linspace(5000.0, 7000.0, 21)
    k_v = 1.0 + 0.1 / np.sqrt((1 - (speeds / 6130.0) ** 2) ** 2 + (0.1 * speeds / 6130.0) ** 2)
    (peak,) = find_resonances(speeds, k_v)
    assert peak == pytest.approx(6130.0 * np.sqrt(1 - 2 * 0.05**2), rel=2e-3)  # the amplitude's peak, between samples
    assert find_resonances(speeds, 1.0 + 0.01 * speeds / 7000.0) == []  # rising to the range's end: no peak in it


@pytest.mark.parametrize(
    "options, message",
    [
        (["--rpm", "6000:5000"], "argument --rpm: expected input speeds [rpm] A:B with 0 < A < B"),
        (["--rpm", "6000:6000"], "argument --rpm: expected input speeds [rpm] A:B with 0 < A < B"),
        (["--rpm", "0:6000"], "argument --rpm: expected input speeds [rpm] A:B with 0 < A < B"),
        (["--rpm=-100:6000"], "argument --rpm: expected input speeds [rpm] A:B with 0 < A < B"),
        (["--rpm", "5000:6000", "--points", "1"], "argument --points: expected a number of speeds >= 2"),
    ],
)
def test_bad_speed_ranges_get_one_sentence(spur_pair_path, capsys, options, message):
    argv = ["speeds", str(spur_pair_path), *options]
    if "--points" not in options:
        argv += ["--points", "5"]
    with pytest.raises(SystemExit) as exit_:
        main(argv)
    err = capsys.readouterr().err
    assert exit_.value.code == 2
    assert message in err and len(err.strip().splitlines()) == 1


def test_speeds_json_has_the_issues_keys(spur_pair_path, tmp_path):
    # two speeds of the spur pair at constant stiffness: perfect gears stay in their static state, K_v = 1
    path = tmp_path / "s.json"
    argv = ["speeds", str(spur_pair_path), "--rpm", "20000:30000", "--points", "2", "--quiet", "--scheduler"]
    code = main([*argv, "serial", "--out", str(tmp_path / "out"), "--json", str(path)])
    data = json.loads(path.read_text())
    assert code == 0 and data["speeds_rpm"] == [20000.0, 30000.0]
    assert set(data) >= {"speeds_rpm", "meshes", "n_E1_rpm", "resonances_rpm"}
    assert set(data["meshes"]["12"]) >= {"dynamic_factor", "force_amplitude_N"}
    assert data["meshes"]["12"]["dynamic_factor"] == pytest.approx([1.0, 1.0], abs=1e-6)
    assert data["n_E1_rpm"]["12"] == pytest.approx(6144.3, abs=0.1)
    assert data["resonances_rpm"] == []
    assert (tmp_path / "out" / "speeds.png").stat().st_size > 10_000


def test_a_time_sweep_states_each_coefficients_error(tmp_path):
    # the planetary stage's coefficients at two speeds, each with its stated 90 % error and the estimator named:
    # its response is periodic in the mesh cycle (hunting period 1), so every window's mean is the same and the
    # error is rounding; and its planets share exactly, Omega = 1
    path = tmp_path / "s.json"
    argv = ["speeds", str(MODELS / "planetary.toml"), "--rpm", "900:1000", "--points", "2", "--method", "time"]
    assert main([*argv, "--quiet", "--scheduler", "serial", "--out", str(tmp_path / "out"), "--json", str(path)]) == 0
    data = json.loads(path.read_text())
    assert data["estimator"] == ESTIMATOR and data["coefficients"]
    for key, values in data["coefficients"].items():
        assert values == pytest.approx([1.0, 1.0], abs=1e-9), key
        assert all(0 <= e < 1e-9 for e in data["coefficient_errors"][key]), key
