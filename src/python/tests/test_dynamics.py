"""The dynamics on NumPy states: equal to `bipedsim dynamics --json` (the same library code on
the same doubles), physically consistent, and careful about shapes."""
import numpy as np
import pytest

import bipedsim
from conftest import PAPER_BIPED, cli_json

# A state away from every symmetry of the paper's biped: leaning, knees bent, moving.
Q = np.array([0.12, 0.83, 0.07, 0.31, -0.52, 0.14, -0.27, -0.18, 0.09])
QD = np.array([0.4, -0.2, 0.3, 1.1, -0.7, 0.5, -0.9, 0.6, -0.3])
TAU_ACTUATED = np.array([12.0, -7.5, 3.25, -4.0, 9.0, -1.5])


def listed(values):
    # repr() is the shortest text that reads back as the same double, as the CLI's strtod reads it.
    return ",".join(repr(float(v)) for v in values)


@pytest.fixture(scope="module")
def model():
    return bipedsim.load_model(PAPER_BIPED)


@pytest.fixture(scope="module")
def cli_state():
    return cli_json("dynamics", PAPER_BIPED, f"--q={listed(Q)}", f"--qd={listed(QD)}",
                    f"--tau={listed(TAU_ACTUATED)}", "--json")


def generalized(model, tau_actuated):
    tau = np.zeros(model.nq)
    tau[model.actuated_coordinates] = tau_actuated
    return tau


def test_model_properties(model):
    assert model.name == "paper_biped"
    assert model.nq == 9
    assert model.coordinate_names[:3] == ["x_hip", "z_hip", "pitch"]
    assert model.actuated_joint_names == ["hip_l", "knee_l", "ankle_l",
                                          "hip_r", "knee_r", "ankle_r"]
    assert model.actuated_coordinates == [3, 4, 5, 6, 7, 8]
    assert model.gravity_mps2 == 9.81


def test_mass_matrix_symmetric_positive_definite(model):
    m = bipedsim.mass_matrix(model, Q)
    assert m.shape == (9, 9) and m.dtype == np.float64
    # CRBA fills one triangle and mirrors it: exactly symmetric.
    assert np.array_equal(m, m.T)
    assert np.linalg.eigvalsh(m).min() > 0.0
    # The floating base's translational block carries the whole mass.
    assert m[0, 0] == pytest.approx(model.total_mass_kg, rel=1e-12)
    assert m[1, 1] == pytest.approx(model.total_mass_kg, rel=1e-12)


def test_same_numbers_as_the_cli(model, cli_state):
    # Same code, same input doubles: the same results, to the last bit.
    assert np.array_equal(bipedsim.mass_matrix(model, Q), np.array(cli_state["mass_matrix"]))
    assert np.array_equal(bipedsim.bias_forces(model, Q, QD), np.array(cli_state["bias"]))
    qdd = bipedsim.forward_dynamics(model, Q, QD, generalized(model, TAU_ACTUATED))
    assert np.array_equal(qdd, np.array(cli_state["qdd"]))


def test_forward_then_inverse_round_trip(model):
    tau = generalized(model, TAU_ACTUATED)
    qdd = bipedsim.forward_dynamics(model, Q, QD, tau)
    back = bipedsim.inverse_dynamics(model, Q, QD, qdd)
    # ABA and RNEA are different algorithms: they agree to round-off, which grows with the mass
    # matrix's conditioning (~1e3 here) times the size of the terms (M qdd and h, ~1e3 N).
    scale = np.abs(bipedsim.mass_matrix(model, Q) @ qdd).max() + np.abs(
        bipedsim.bias_forces(model, Q, QD)).max()
    assert np.abs(back - tau).max() <= 1e-9 * scale


def test_inverse_dynamics_is_mass_times_acceleration_plus_bias(model):
    qdd = np.linspace(-2.0, 2.0, model.nq)
    tau = bipedsim.inverse_dynamics(model, Q, QD, qdd)
    expected = bipedsim.mass_matrix(model, Q) @ qdd + bipedsim.bias_forces(model, Q, QD)
    assert np.abs(tau - expected).max() <= 1e-9 * np.abs(expected).max()


def test_lists_and_integers_convert(model):
    q = [0, 1, 0, 0, 0, 0, 0, 0, 0]
    assert np.array_equal(bipedsim.mass_matrix(model, q),
                          bipedsim.mass_matrix(model, np.array(q, dtype=float)))


def test_a_wrong_size_names_the_argument_and_the_coordinates(model):
    with pytest.raises(ValueError, match=r"qd has shape \(5,\); expected \(9,\).*x_hip, z_hip"):
        bipedsim.bias_forces(model, Q, np.zeros(5))
    with pytest.raises(ValueError, match=r"q has shape \(3, 3\); expected \(9,\)"):
        bipedsim.mass_matrix(model, np.zeros((3, 3)))
    with pytest.raises(ValueError, match=r"tau has shape \(6,\).*actuated_coordinates"):
        bipedsim.forward_dynamics(model, Q, QD, TAU_ACTUATED)
    with pytest.raises(TypeError, match="q is a str"):
        bipedsim.mass_matrix(model, "0,0,0")


def test_a_bad_model_file_raises_input_error_with_the_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\nbodies:\n  - {name: b, mass_kg: -1}\n")
    with pytest.raises(bipedsim.InputError, match="bad.yaml:") as caught:
        bipedsim.load_model(bad)
    assert isinstance(caught.value, ValueError)
    with pytest.raises(bipedsim.InputError, match="missing.yaml"):
        bipedsim.load_model(tmp_path / "missing.yaml")
